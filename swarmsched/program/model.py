"""A solver-neutral linear (mixed-integer) model: named variable blocks and row blocks.

The scheduling program (:mod:`swarmsched.program.families`) is written once, as blocks of
sparse rows ``lo <= A x <= hi`` over named variable blocks with bounds; backends hand
it to a solver:

* :func:`solve_highs`: HiGHS through highspy, directly (LP and MILP): no modelling
  layer between the sparse matrix and the solver, a MIP start, a time limit, the dual
  bound and gap;
* :func:`to_cvxpy`: the same rows as cvxpy constraints, for the conic method (the
  exponential cones of the Shannon link are added there) and as a second route to a
  solver;
* :func:`write_model`: MPS or LP files with a name for every row and column, for any
  other solver.

Scaled units (solver conditioning) are chosen by the program; this module does not
know them.
"""
from __future__ import annotations

import contextlib
import os
import sys
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp

from swarmsched.judge.status import map_highs_status
from swarmsched.progress import watch_mip

__all__ = ["VarBlock", "LinearModel", "HighsResult", "solve_highs", "keep_interrupted", "to_cvxpy", "write_model",
           "lagrangian_bound", "relaxation_bound", "fixed_integers"]


@dataclass
class VarBlock:
    """A block of ``size`` variables starting at column ``start``."""

    name: str
    start: int
    size: int
    integer: bool = False

    @property
    def cols(self) -> np.ndarray:
        return np.arange(self.start, self.start + self.size)


@dataclass
class _RowBlock:
    name: str
    terms: list            # [(VarBlock, csr matrix (m, block.size))]
    lo: np.ndarray
    hi: np.ndarray


@dataclass
class ExpCone:
    """``b <= coef * w * ln(1 + kappa * en / w)`` elementwise (perspective of the log)."""

    b: VarBlock
    w: VarBlock
    en: VarBlock
    coef: np.ndarray
    kappa: np.ndarray


@dataclass
class LinearModel:
    """Variables (blocks with bounds), rows (blocks), a linear objective to maximise."""

    blocks: dict = field(default_factory=dict)
    rows: list = field(default_factory=list)
    lb: list = field(default_factory=list)
    ub: list = field(default_factory=list)
    cost: dict = field(default_factory=dict)
    cones: list = field(default_factory=list)
    n: int = 0

    def add_var(self, name: str, size: int, lb=0.0, ub=np.inf, integer: bool = False) -> VarBlock:
        """A new block of ``size`` variables with bounds (scalars or (size,) arrays)."""
        if name in self.blocks:
            raise ValueError(f"variable block {name!r} exists")
        blk = VarBlock(name, self.n, int(size), integer)
        self.blocks[name] = blk
        self.lb.append(np.broadcast_to(np.asarray(lb, float), (size,)).copy())
        self.ub.append(np.broadcast_to(np.asarray(ub, float), (size,)).copy())
        self.n += int(size)
        return blk

    def add_rows(self, name: str, terms, lo=-np.inf, hi=np.inf) -> None:
        """Rows ``lo <= sum_j A_j x_j <= hi``; ``terms`` is [(block, matrix (m, block.size))]."""
        terms = [(b, sp.csr_matrix(a)) for b, a in terms if b is not None and b.size]
        if not terms:
            return
        m = terms[0][1].shape[0]
        if m == 0:
            return
        for b, a in terms:
            if a.shape != (m, b.size):
                raise ValueError(f"rows {name!r}: block {b.name} matrix {a.shape}; expected ({m}, {b.size})")
        self.rows.append(_RowBlock(name, terms, np.broadcast_to(np.asarray(lo, float), (m,)).copy(),
                                   np.broadcast_to(np.asarray(hi, float), (m,)).copy()))

    def add_cost(self, block: VarBlock, coef) -> None:
        """Add ``coef . block`` to the objective (maximised)."""
        if block is None or not block.size:
            return
        c = np.broadcast_to(np.asarray(coef, float), (block.size,))
        self.cost[block.name] = self.cost.get(block.name, 0.0) + c

    # ------------------------------------------------------------------ assembly
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return (np.concatenate(self.lb) if self.lb else np.zeros(0),
                np.concatenate(self.ub) if self.ub else np.zeros(0))

    def objective(self) -> np.ndarray:
        c = np.zeros(self.n)
        for name, coef in self.cost.items():
            b = self.blocks[name]
            c[b.start:b.start + b.size] += coef
        return c

    def matrix(self) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray]:
        """``(A, lo, hi)`` of all rows, A (m, n) CSR."""
        mats, los, his = [], [], []
        for r in self.rows:
            m = r.lo.size
            coo = [sp.coo_matrix(a) for _, a in r.terms]
            rows = np.concatenate([c.row for c in coo])
            cols = np.concatenate([c.col + b.start for (b, _), c in zip(r.terms, coo)])
            vals = np.concatenate([c.data for c in coo])
            mats.append(sp.csr_matrix((vals, (rows, cols)), shape=(m, self.n)))
            los.append(r.lo)
            his.append(r.hi)
        if not mats:
            return sp.csr_matrix((0, self.n)), np.zeros(0), np.zeros(0)
        return sp.vstack(mats, format="csr"), np.concatenate(los), np.concatenate(his)

    def integrality(self) -> np.ndarray:
        out = np.zeros(self.n, bool)
        for b in self.blocks.values():
            if b.integer:
                out[b.start:b.start + b.size] = True
        return out

    @property
    def n_integer(self) -> int:
        return int(sum(b.size for b in self.blocks.values() if b.integer))

    @property
    def n_rows(self) -> int:
        return int(sum(r.lo.size for r in self.rows))

    def column_names(self) -> list[str]:
        names = []
        for b in self.blocks.values():
            names.extend(f"{b.name}_{i}" for i in range(b.size))
        return names

    def row_names(self) -> list[str]:
        names = []
        for r in self.rows:
            names.extend(f"{r.name}_{i}" for i in range(r.lo.size))
        return names

    def value(self, x: np.ndarray, name: str) -> np.ndarray:
        """The values of block ``name`` in a full solution vector (empty if absent)."""
        b = self.blocks.get(name)
        if b is None:
            return np.zeros(0)
        return np.asarray(x[b.start:b.start + b.size], float)


# ---------------------------------------------------------------------- HiGHS
@dataclass
class HighsResult:
    """What HiGHS returned: model status text, primal vector, objective, bound, gap."""

    status: str                 # optimal | time_limit | interrupted | infeasible | unbounded | error
    x: np.ndarray | None
    objective: float
    bound: float | None
    gap: float | None
    seconds: float
    detail: str = ""
    attempts: list = field(default_factory=list)   # conic ladder: every setting tried
    inaccurate: bool = False


def _highs_lp(model: LinearModel, names: bool):
    import highspy
    A, lo, hi = model.matrix()
    A = A.tocsc()
    lb, ub = model.bounds()
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = model.n, A.shape[0]
    lp.col_cost_ = model.objective()
    lp.col_lower_, lp.col_upper_ = lb, ub
    lp.row_lower_, lp.row_upper_ = lo, hi
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = A.indptr
    lp.a_matrix_.index_ = A.indices
    lp.a_matrix_.value_ = A.data
    lp.a_matrix_.num_col_, lp.a_matrix_.num_row_ = model.n, A.shape[0]
    lp.sense_ = highspy.ObjSense.kMaximize
    integ = model.integrality()
    if integ.any():
        lp.integrality_ = [highspy.HighsVarType.kInteger if i else highspy.HighsVarType.kContinuous
                           for i in integ]
    if names:
        lp.col_names_ = model.column_names()
        lp.row_names_ = model.row_names()
    return lp


#: Depth of :func:`keep_interrupted` blocks: inside one, Ctrl-C during a HiGHS solve returns
#: its best solution so far (status ``interrupted``) instead of raising KeyboardInterrupt.
_KEEP_INTERRUPTED = 0
#: Set by a Ctrl-C inside a :func:`keep_interrupted` block: the solves after it in the same
#: block (a plan made of several solves, such as the steady state before the plan) return
#: ``interrupted`` at once instead of starting.
_INTERRUPT_REQUESTED = False


@contextlib.contextmanager
def keep_interrupted():
    """Within this block a Ctrl-C stops HiGHS and :func:`solve_highs` returns what it has
    (status ``interrupted``, with its incumbent, bound and gap); elsewhere it raises
    KeyboardInterrupt once the solver has stopped."""
    global _KEEP_INTERRUPTED, _INTERRUPT_REQUESTED
    if not _KEEP_INTERRUPTED:
        _INTERRUPT_REQUESTED = False
    _KEEP_INTERRUPTED += 1
    try:
        yield
    finally:
        _KEEP_INTERRUPTED -= 1
        if not _KEEP_INTERRUPTED:
            _INTERRUPT_REQUESTED = False


def _run_interruptible(h) -> bool:
    """Run HiGHS in its own thread and wait in this one, so that Ctrl-C reaches Python at once;
    on Ctrl-C ask the solver to stop (its interrupt callbacks, polled within a fraction of a
    second) and wait for it.  Returns whether it was interrupted."""
    import threading

    if threading.current_thread() is not threading.main_thread() or not hasattr(h, "startSolve"):
        h.run()          # signals only reach the main thread: nothing to wait for elsewhere
        return False
    h.HandleUserInterrupt = True
    h.startSolve()
    interrupted = False
    while True:
        # wait on highspy's own lock: an interrupted Thread.join can leave a live thread
        # marked as finished
        try:
            while not h.wait(0.05)[0]:
                pass
            break
        except KeyboardInterrupt:
            interrupted = True
            h.cancelSolve()       # a second Ctrl-C while it stops is the same request
            # presolve polls no interrupt callback but does read the time limit: end it too
            h.setOptionValue("time_limit", 1e-6)
    h.HandleUserInterrupt = False
    return interrupted


def solve_highs(model: LinearModel, *, time_limit_s: float | None = None, mip_gap: float = 1e-4,
                start: dict | None = None, verbose: bool = False) -> HighsResult:
    """Solve with HiGHS.

    ``start`` maps block names to full value arrays of a known feasible plan (a MIP
    start): the integer blocks given are passed as a partial solution, which HiGHS
    completes by solving the LP with them fixed, so the search begins from at least
    that plan.
    """
    import time as _time

    import highspy
    global _INTERRUPT_REQUESTED
    if _KEEP_INTERRUPTED and _INTERRUPT_REQUESTED:
        return HighsResult(status="interrupted", x=None, objective=float("nan"), bound=None, gap=None,
                           seconds=0.0, detail="not started: interrupted")
    with _quiet_stdout(not verbose):
        h = highspy.Highs()
    h.setOptionValue("output_flag", bool(verbose))
    if time_limit_s is not None:
        h.setOptionValue("time_limit", float(max(time_limit_s, 1e-3)))
    is_mip = model.n_integer > 0
    if is_mip:
        h.setOptionValue("mip_rel_gap", float(mip_gap))
    t0 = _time.perf_counter()
    with _quiet_stdout(not verbose):
        h.passModel(_highs_lp(model, names=False))
        if is_mip and start:
            idx, val = [], []
            for name, values in start.items():
                b = model.blocks.get(name)
                if b is None or not b.size:
                    continue
                idx.append(b.cols)
                val.append(np.asarray(values, float))
            if idx:
                h.setSolution(int(sum(i.size for i in idx)), np.concatenate(idx).astype(np.int32),
                              np.concatenate(val))
        if is_mip:
            watch_mip(h)
        interrupted = _run_interruptible(h)
    seconds = _time.perf_counter() - t0
    text = h.modelStatusToString(h.getModelStatus())
    status = "interrupted" if interrupted else map_highs_status(text)
    if interrupted and not _KEEP_INTERRUPTED:
        raise KeyboardInterrupt
    _INTERRUPT_REQUESTED = _INTERRUPT_REQUESTED or interrupted
    info = h.getInfo()
    sol = h.getSolution()
    # a time-limited LP has no plan to stand behind; a MIP has its incumbent (2 = feasible)
    has_x = bool(sol.value_valid) and (status == "optimal" or (is_mip and int(info.primal_solution_status) == 2))
    if status == "interrupted" and not is_mip:
        has_x = False      # an interrupted simplex holds no plan to stand behind
    x = np.asarray(sol.col_value, float) if has_x else None
    obj = float(info.objective_function_value) if has_x else float("nan")
    if is_mip:
        bound = float(info.mip_dual_bound) if np.isfinite(info.mip_dual_bound) else None
        gap = float(info.mip_gap) if has_x and np.isfinite(info.mip_gap) else None
    else:
        bound, gap = (obj, 0.0) if status == "optimal" else (None, None)
    if status == "interrupted" and bound is not None and (not has_x or bound < obj - 1e-9 * max(1.0, abs(obj))):
        bound, gap = None, None     # stopped before the search had a bound (HiGHS reports 0)
    return HighsResult(status=status, x=x, objective=obj, bound=bound, gap=gap, seconds=seconds, detail=text)


def lagrangian_bound(model: LinearModel, row_dual: np.ndarray) -> float:
    """The Lagrangian value of row duals ``row_dual``: an upper bound on the maximum of the
    model's relaxation for any duals (weak duality; a dual of the wrong sign on a side without
    a finite limit, or a reduced cost pushing a column toward an infinite bound, gives
    ``inf``).  ``row_dual[i] > 0`` prices the upper side of row ``i``, ``< 0`` the lower side
    (HiGHS's convention when maximising)."""
    A, lo, hi = model.matrix()
    lb, ub = model.bounds()
    y = np.asarray(row_dual, float)
    d = model.objective() - A.T @ y
    with np.errstate(invalid="ignore"):
        rows = np.where(y > 0, y * hi, 0.0) + np.where(y < 0, y * lo, 0.0)
        cols = np.where(d > 0, d * ub, 0.0) + np.where(d < 0, d * lb, 0.0)
    total = float(np.sum(rows) + np.sum(cols))
    return total if np.isfinite(total) else float("inf")


def relaxation_bound(model: LinearModel, *, time_limit_s: float | None = None) -> HighsResult | None:
    """An upper bound on the model's maximum with its integers relaxed (so on the MILP's too),
    from HiGHS's interior point method without crossover (the LP's root, fast on long
    horizons where the MILP's dual simplex root is not): ``bound`` the Lagrangian value of
    the duals it stops with (:func:`lagrangian_bound`), valid whatever their accuracy; ``x``
    its relaxed (fractional) primal point.  None when the solve stops without duals (time
    limit, infeasible)."""
    import highspy
    global _INTERRUPT_REQUESTED
    with _quiet_stdout(True):
        h = highspy.Highs()
        h.setOptionValue("output_flag", False)
        h.setOptionValue("solver", "ipm")
        h.setOptionValue("run_crossover", "off")
        if time_limit_s is not None:
            h.setOptionValue("time_limit", float(max(time_limit_s, 1e-3)))
        lp = _highs_lp(model, names=False)
        lp.integrality_ = []
        h.passModel(lp)
        interrupted = _run_interruptible(h)
    if interrupted:
        if not _KEEP_INTERRUPTED:
            raise KeyboardInterrupt
        _INTERRUPT_REQUESTED = True
        return None
    sol = h.getSolution()
    text = h.modelStatusToString(h.getModelStatus())
    if map_highs_status(text) != "optimal" or not sol.dual_valid:
        return None
    bound = lagrangian_bound(model, np.asarray(sol.row_dual, float))
    if not np.isfinite(bound):
        return None
    x = np.asarray(sol.col_value, float)
    return HighsResult(status="optimal", x=x, objective=float(model.objective() @ x), bound=bound, gap=None,
                       seconds=float(h.getRunTime()), detail=text)


def fixed_integers(model: LinearModel, values: dict) -> LinearModel | None:
    """The model with every integer block fixed at ``values[name]`` (as continuous columns
    with both bounds at those values), so a MIP start's completion is one LP; None when
    ``values`` misses an integer block."""
    if any(b.integer and b.size and b.name not in values for b in model.blocks.values()):
        return None
    lb, ub = list(model.lb), list(model.ub)
    blocks = {}
    for i, (name, b) in enumerate(model.blocks.items()):
        blocks[name] = VarBlock(b.name, b.start, b.size, False)
        if b.integer and b.size:
            lb[i] = np.asarray(values[name], float).copy()
            ub[i] = lb[i].copy()
    return replace(model, blocks=blocks, lb=lb, ub=ub)


def write_model(model: LinearModel, path: str) -> None:
    """Write the model as MPS (``.mps``) or CPLEX LP (``.lp``), every row and column named."""
    import highspy
    with _quiet_stdout(True):
        h = highspy.Highs()
        h.setOptionValue("output_flag", False)
        h.passModel(_highs_lp(model, names=True))
        status = h.writeModel(str(path))
    if status != highspy.HighsStatus.kOk:
        raise OSError(f"{path}: HiGHS could not write the model")


# ---------------------------------------------------------------------- cvxpy
class CvxpyModel:
    """A :class:`LinearModel` as a cvxpy problem over its free columns (fixed columns,
    ``lb == ub``, are constants: a bound without interior stalls interior-point and
    first-order solvers alike)."""

    def __init__(self, model: LinearModel):
        import cvxpy as cp
        lb, ub = model.bounds()
        fixed = lb == ub
        self.free = np.flatnonzero(~fixed)
        self.const = np.where(fixed, lb, 0.0)
        self.n = model.n
        integ = model.integrality()[self.free]
        nf = self.free.size
        if integ.any():
            # cvxpy takes the integer entries of a vector as one tuple of indices
            xf = cp.Variable(nf, integer=[tuple(int(i) for i in np.flatnonzero(integ))])
            cons = [xf >= lb[self.free], xf <= ub[self.free]]
        else:
            xf = cp.Variable(nf, bounds=[lb[self.free], ub[self.free]])
            cons = []
        self.xf = xf
        A, lo, hi = model.matrix()
        A = A.tocsc()
        Af = A[:, self.free]
        off = A @ self.const
        eq = np.isfinite(lo) & (lo == hi)
        up = np.isfinite(hi) & ~eq
        dn = np.isfinite(lo) & ~eq
        if eq.any():
            cons.append(Af[eq] @ xf == lo[eq] - off[eq])
        if up.any():
            cons.append(Af[up] @ xf <= hi[up] - off[up])
        if dn.any():
            cons.append(Af[dn] @ xf >= lo[dn] - off[dn])
        pos = np.full(model.n, -1)
        pos[self.free] = np.arange(nf)
        for c in model.cones:
            b, w, en = (xf[pos[blk.cols]] for blk in (c.b, c.w, c.en))
            cons.append(b <= cp.multiply(c.coef, -cp.rel_entr(w, w + cp.multiply(c.kappa, en))))
        cost = model.objective()
        self.problem = cp.Problem(cp.Maximize(cost[self.free] @ xf + float(cost @ self.const)), cons)

    def value(self) -> np.ndarray | None:
        """The full solution vector (fixed columns included), or None."""
        if self.xf.value is None:
            return None
        x = self.const.copy()
        x[self.free] = self.xf.value
        return x


def to_cvxpy(model: LinearModel) -> CvxpyModel:
    """The model as a cvxpy problem (:class:`CvxpyModel`: ``.problem``, ``.value()``)."""
    return CvxpyModel(model)


@contextlib.contextmanager
def _quiet_stdout(enabled: bool):
    """Silence a solver's C-level stdout so ``--json`` output stays clean."""
    if not enabled:
        yield
        return
    try:
        sys.stdout.flush()
        fd = sys.__stdout__.fileno() if sys.__stdout__ is not None else 1
        saved = os.dup(fd)
    except (OSError, ValueError, AttributeError):
        yield
        return
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)
