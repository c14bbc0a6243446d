"""Fleet plans by Lagrangian decomposition: station exclusivity relaxed, one program per
satellite, solved in parallel on Dask, a repaired fleet plan and a certified gap.

Station exclusivity (``sum_s w[s, t, g] <= 1`` on every step and station two or more
satellites can use, seed 002 Sec. III-C) is the only constraint that couples the
satellites of the actualized program.  Relaxing it with multipliers
``lambda[t, g] >= 0`` [Mbit per unit of station time share] splits the program:

    L(lambda) = sum_s max_{x_s} (f_s(x_s) - sum_tg lambda[t, g] w[s, t, g]) + sum_tg lambda[t, g]

and every ``L(lambda)`` bounds the fleet optimum from above (weak duality).  Each
satellite's priced program is the LP relaxation of its MILP, built once
(:func:`swarmsched.program.families.build_program` with ``station_price``) and kept in the
worker that owns the satellite, so that a new ``lambda`` only changes the objective and
HiGHS restarts from its last basis.

Multipliers.  Every ``lambda >= 0`` gives a bound, so the method only decides where to
look.  First ``lambda = 0`` (the satellites alone), then the cell duals of a transport
relaxation of the fleet (:func:`aggregate_prices`: each satellite may send what it sends
alone, each cell serves one satellite, timing left out): it prices the cells that are
scarce for the fleet as a whole, and on the shipped fleets it is where the bound falls
most.  Then Dantzig-Wolfe column generation (Dantzig & Wolfe 1960): every priced plan
(and every repaired plan) is a column of a restricted master LP (:class:`Master`), whose
cell duals are the next multipliers, kept inside a box around the best multipliers so
far (box stabilisation, du Merle et al. 1999; the box halves after ``PATIENCE`` rounds
without a better bound), since unstabilised master duals jump between extreme points
and price the satellites far off.  The bound is the best ``L`` seen.

Repair: each contested (t, g) goes to one satellite (the largest share in the master's
solution, or in the transport relaxation's for the first repair), every satellite is
re-solved as a MILP with the others' cells closed (their transmit shares held at 0), and
the union is feasible by construction (one satellite per shared step).  Cells an owner
leaves unused then go to the satellite with the next largest share, which is re-solved
keeping what it used (:func:`_second_chance`, ``SECOND_CHANCES`` rounds).  The fleet
plan is the best repair; its gap is ``(bound - plan value) / bound``.
"""
from __future__ import annotations

import contextlib
import time
from dataclasses import dataclass

import numpy as np

from swarmsched.cluster import dask_client
from swarmsched.judge.status import has_plan
from swarmsched.problem.fidelity import at_fidelity
from swarmsched.problem.problem import ScheduleProblem, link_support
from swarmsched.problem.schedule import Schedule
from swarmsched.progress import progress_line, say_progress
from swarmsched.program.families import MBIT, build_program
from swarmsched.program.model import HighsResult, _highs_lp, _quiet_stdout, solve_highs
from swarmsched.solvers.optimal import _schedule_from, steady_state_energy_j
from swarmsched.solvers.reductions import sustain_end_energy_j

__all__ = ["decompose", "contested_cells", "DualState", "Master", "aggregate_prices"]

#: Half width of the first dual box, as a share of the largest starting price (or, where
#: no cell is scarce at the start, of the most Mbit a unit share of a cell carries).
BOX_START = 0.1
#: Factor on the box's half width after ``PATIENCE`` rounds without a better bound.
BOX_SHRINK = 0.5
PATIENCE = 3
#: Rounds of a repair that hand the cells their owners left unused to the next satellite.
SECOND_CHANCES = 2
#: Priced rounds between two repairs (a repair only where the master has moved).
REPAIR_EVERY = 4


def contested_cells(problem: ScheduleProblem) -> np.ndarray:
    """(T, G) bool: the steps and stations two or more satellites can use (the
    ``station_shared`` rows of the program, :func:`swarmsched.program.families.add_exclusivity`)."""
    return link_support(problem).any(axis=3).sum(axis=0) >= 2


# ---------------------------------------------------------------------- one satellite
class SatelliteProgram:
    """One satellite's MILP and its LP relaxation, built once, re-priced and re-bounded.

    ``cell_id`` maps the flat (t, g) of each contested cell to its index in the
    multiplier vector (-1 where the cell is not contested).
    """

    def __init__(self, problem: ScheduleProblem, cell_id: np.ndarray, perpetual: str, end_energy_j=None,
                 fidelity: str = "actualized"):
        import highspy
        self.p = problem
        t0 = time.perf_counter()
        if perpetual == "sustain":     # the satellite's own steady state, on the worker that holds it
            end_energy_j, perpetual = sustain_levels_j(problem, fidelity, end_energy_j), "off"
        self.end_energy_j = None if end_energy_j is None else np.asarray(end_energy_j, float).reshape(-1)
        self.perpetual = perpetual
        self.fidelity = fidelity
        self.model, self.ix = build_program(problem, "milp", exclusive=False, perpetual=perpetual,
                                            end_energy_j=end_energy_j)
        self.build_s = time.perf_counter() - t0
        w = self.model.blocks.get("w")
        G = problem.n_stations
        if w is None:
            self.w_cols, self.w_cell = np.zeros(0, np.int32), np.zeros(0, np.int64)
        else:
            flat = self.ix.o_t * G + self.ix.o_g
            self.w_cols = w.cols.astype(np.int32)
            self.w_cell = cell_id[flat]
        on = self.w_cell >= 0
        self.priced_cols, self.priced_cell = self.w_cols[on], self.w_cell[on]
        self.base_cost = self.model.objective()[self.priced_cols]
        self.w_bits = self.ix.bits_coef[on] if w is not None else np.zeros(0)
        lp = _highs_lp(self.model, names=False)
        lp.integrality_ = []
        with _quiet_stdout(True):
            self.h = highspy.Highs()
        self.h.setOptionValue("output_flag", False)
        # the first solve from scratch: dual simplex
        self.h.setOptionValue("simplex_strategy", 1)
        with _quiet_stdout(True):
            self.h.passModel(lp)

    def cells(self) -> tuple[np.ndarray, np.ndarray]:
        """``(cell, Mbit per unit share)`` of the contested cells this satellite can use
        (the best link option of each)."""
        if not self.priced_cell.size:
            return self.priced_cell, self.w_bits
        order = np.lexsort((-self.w_bits, self.priced_cell))
        c, b = self.priced_cell[order], self.w_bits[order]
        first = np.r_[True, c[1:] != c[:-1]]
        return c[first], b[first]

    def priced(self, price: np.ndarray) -> dict:
        """The LP relaxation under the multipliers ``price`` (per contested cell):
        ``objective_mbit`` (priced, without the constant sum of prices) and the share of
        each contested cell it uses."""
        t0 = time.perf_counter()
        cost = self.base_cost - np.asarray(price, float)[self.priced_cell]
        if self.priced_cols.size:
            self.h.changeColsCost(self.priced_cols.size, self.priced_cols, cost)
        with _quiet_stdout(True):
            self.h.run()
        # a new price only changes costs: the last basis stays primal feasible
        self.h.setOptionValue("simplex_strategy", 4)
        status = self.h.modelStatusToString(self.h.getModelStatus())
        if status != "Optimal":     # the warm primal simplex gave up: from scratch, dual simplex
            self.h.clearSolver()
            self.h.setOptionValue("simplex_strategy", 1)
            with _quiet_stdout(True):
                self.h.run()
            self.h.setOptionValue("simplex_strategy", 4)
            status = self.h.modelStatusToString(self.h.getModelStatus())
        if status != "Optimal":
            raise RuntimeError(f"satellite {self.p.satellite_names[0]}: priced LP {status}")
        x = np.asarray(self.h.getSolution().col_value)
        use = np.bincount(self.priced_cell, x[self.priced_cols], minlength=0) if self.priced_cell.size else np.zeros(0)
        nz = np.flatnonzero(use > 1e-9)
        return dict(objective_mbit=float(self.h.getInfo().objective_function_value), cells=nz,
                    use=use[nz], seconds=time.perf_counter() - t0)

    def repaired(self, closed_cells: np.ndarray, *, time_limit_s=None, mip_gap=1e-4) -> Schedule:
        """The MILP with the transmit shares of ``closed_cells`` held at 0, as a Schedule.

        First the LP relaxation with its integer columns rounded (each pass at the rate
        option it uses most, or unused) and fixed, the rest re-solved: a MILP plan, the
        MILP's optimum wherever the relaxation is tight; the MILP itself where that
        rounding has no plan."""
        closed = self.priced_cols[np.isin(self.priced_cell, closed_cells)]
        m = _with_closed(self.model, closed)
        res = self._rounded(m, closed)
        if res is None or res.status != "optimal":
            res = solve_highs(m, time_limit_s=time_limit_s, mip_gap=mip_gap)
        sched = _schedule_from(self.p, m, self.ix, res, "milp", self.fidelity, self.perpetual, self.build_s, None)
        sched.end_energy_j = self.end_energy_j
        return sched

    def _rounded(self, m, closed: np.ndarray) -> HighsResult | None:
        """The relaxation with ``closed`` shut, its integer columns rounded and fixed, the
        rest re-solved (in the kept HiGHS model, its bounds restored after)."""
        t0 = time.perf_counter()
        lb0, ub0 = self.model.bounds()
        if self.priced_cols.size:
            self.h.changeColsCost(self.priced_cols.size, self.priced_cols, self.base_cost)
        y = m.blocks.get("y")
        cols = np.concatenate([closed, y.cols if y is not None else []]).astype(np.int32)
        priced_basis = self.h.getBasis()                  # the next priced round starts from it
        self.h.setOptionValue("simplex_strategy", 1)     # bound changes: dual simplex
        try:
            x = self._run_with_ub(closed, np.zeros(closed.size))
            if x is not None and y is not None:
                on = self._round_passes(x[y.cols])
                fixed = np.concatenate([closed, y.cols]).astype(np.int32)
                self.h.changeColsBounds(y.size, y.cols.astype(np.int32), on, on)
                x = self._run_with_ub(fixed, np.concatenate([np.zeros(closed.size), on]))
        finally:
            self.h.changeColsBounds(cols.size, cols, lb0[cols], ub0[cols])
            self.h.setOptionValue("simplex_strategy", 4)
            if priced_basis.valid:
                self.h.setBasis(priced_basis)
        if x is None:
            return None
        obj = float(m.objective() @ x)
        return HighsResult("optimal", x, obj, obj, 0.0, time.perf_counter() - t0, "Optimal")

    def _run_with_ub(self, cols: np.ndarray, ub: np.ndarray):
        lb0, _ = self.model.bounds()
        if cols.size:
            self.h.changeColsBounds(cols.size, cols.astype(np.int32), lb0[cols], ub)
        with _quiet_stdout(True):
            self.h.run()
        if self.h.modelStatusToString(self.h.getModelStatus()) != "Optimal":
            return None
        return np.asarray(self.h.getSolution().col_value)

    def _round_passes(self, yv: np.ndarray) -> np.ndarray:
        """Each (pass, radio) at the rate option with the largest relaxed value, if any."""
        y_k, y_pass = self.ix.y_vars.radio, self.ix.y_vars.pass_id
        group = y_pass * self.p.n_radios + y_k
        order = np.lexsort((-yv, group))
        first = np.r_[True, group[order][1:] != group[order][:-1]]
        on = np.zeros(yv.size)
        pick = order[first]
        on[pick[yv[pick] > 1e-9]] = 1.0
        return on


def _with_closed(model, cols: np.ndarray):
    """A shallow copy of ``model`` with the upper bounds of ``cols`` set to 0."""
    lb, ub = model.bounds()
    ub = ub.copy()
    ub[cols] = 0.0
    return _with_bounds(model, lb, ub)


def _with_bounds(model, lb: np.ndarray, ub: np.ndarray):
    """A shallow copy of ``model`` with the column bounds ``lb``, ``ub`` (full vectors)."""
    import copy
    m = copy.copy(model)
    cut = np.cumsum([b.size for b in model.blocks.values()])[:-1]
    m.lb, m.ub = list(np.split(lb.copy(), cut)), list(np.split(ub.copy(), cut))
    return m


# ---------------------------------------------------------------------- worker side
#: Satellite programs kept in this process, by (run key, satellite index).
_PROGRAMS: dict = {}


def _program(key, s, payload) -> SatelliteProgram:
    prog = _PROGRAMS.get((key, s))
    if prog is None:
        prog = _PROGRAMS[(key, s)] = SatelliteProgram(*payload)
    return prog


def task_cells(key, s, payload):
    """Worker task: build satellite ``s``'s program; its contested cells and their Mbit."""
    return _program(key, s, payload).cells()


def task_priced(key, s, payload, price):
    """Worker task: satellite ``s``'s priced LP (:meth:`SatelliteProgram.priced`)."""
    return _program(key, s, payload).priced(price)


def task_repaired(key, s, payload, closed, time_limit_s, mip_gap):
    """Worker task: satellite ``s``'s MILP with ``closed`` cells shut (:meth:`SatelliteProgram.repaired`)."""
    return _program(key, s, payload).repaired(closed, time_limit_s=time_limit_s, mip_gap=mip_gap)


def task_release(key):
    """Worker task: drop the programs of run ``key``."""
    for k in [k for k in _PROGRAMS if k[0] == key]:
        del _PROGRAMS[k]
    return True


# ---------------------------------------------------------------------- runners
class _Serial:
    """Run the satellite tasks in this process, one after another."""

    n_workers = 1

    def __init__(self, payloads):
        self.payloads = payloads

    def map(self, fn, key, *args, sats=None):
        """``fn`` for every satellite (or those in ``sats``; ``args`` are per listed satellite)."""
        sats = range(len(self.payloads)) if sats is None else sats
        return [fn(key, s, self.payloads[s], *(a[i] for a in args)) for i, s in enumerate(sats)]

    def broadcast(self, fn, *args):
        return [fn(*args)]


class _Dask:
    """Run satellite ``s``'s tasks on one fixed worker (its program stays there)."""

    def __init__(self, client, payloads):
        self.client = client
        workers = sorted(client.scheduler_info()["workers"])
        if not workers:
            raise RuntimeError("the Dask cluster has no workers")
        self.n_workers = len(workers)
        self.home = [workers[s % len(workers)] for s in range(len(payloads))]
        self.payloads = [client.scatter(p, workers=[w]) for p, w in zip(payloads, self.home)]

    def map(self, fn, key, *args, sats=None):
        sats = range(len(self.payloads)) if sats is None else sats
        futures = [self.client.submit(fn, key, s, self.payloads[s], *(a[i] for a in args),
                                      workers=[self.home[s]], allow_other_workers=False, pure=False)
                   for i, s in enumerate(sats)]
        return self.client.gather(futures)

    def broadcast(self, fn, *args):
        return list(self.client.run(fn, *args).values())


@contextlib.contextmanager
def _runner(payloads, scheduler_address, workers):
    if workers == 0 and not scheduler_address:
        yield _Serial(payloads)
        return
    with dask_client(scheduler_address, workers) as client:
        yield _Dask(client, payloads)


# ---------------------------------------------------------------------- the dual
class Master:
    """The restricted master of Dantzig-Wolfe decomposition (Dantzig & Wolfe 1960): the
    fleet LP over convex combinations of the satellite plans seen so far.

        max  sum_k value_k mu_k
        s.t. sum_k use_k[c] mu_k <= 1      every contested cell c     (dual: price[c] >= 0)
             sum_{k of s} mu_k   <= 1      every satellite s          (the idle plan is the rest)
             mu >= 0

    Every column is a plan of one satellite's relaxation (a priced plan or a repaired
    one), so the master's value is a fleet value the relaxation reaches (a lower bound on
    the relaxation's optimum), and its cell prices are the multipliers at which the plans
    seen so far are in balance.
    """

    def __init__(self, n_sat: int, n_cells: int):
        self.n_sat, self.n_cells = n_sat, n_cells
        self.sat: list[int] = []
        self.value: list[float] = []
        self.cells: list[np.ndarray] = []
        self.use: list[np.ndarray] = []

    def add(self, s: int, value_mbit: float, cells: np.ndarray, use: np.ndarray) -> None:
        """A plan of satellite ``s``: its value [Mbit] and its share of each cell it uses."""
        self.sat.append(int(s))
        self.value.append(float(value_mbit))
        self.cells.append(np.asarray(cells, np.int64))
        self.use.append(np.asarray(use, float))

    def solve(self, center: np.ndarray | None = None, delta: float = np.inf) -> tuple[float, np.ndarray, np.ndarray]:
        """``(value [Mbit], price (n_cells,), share (n_sat, n_cells))``: the master's optimum,
        its cell duals and each satellite's share of each cell in it.

        With a stability ``center``, the duals are kept within ``center +- delta`` (box
        stabilisation, du Merle, Villeneuve, Desrosiers & Hansen 1999): a cell may then be
        over-used at a cost of ``center + delta`` per unit share, and under-used at a gain
        of ``center - delta``, so the value is that of the penalised master.
        """
        import scipy.sparse as sp
        from scipy.optimize import linprog
        K, C = len(self.sat), self.n_cells
        col = np.concatenate([np.full(c.size, k) for k, c in enumerate(self.cells)])
        A = sp.csr_matrix((np.concatenate(self.use), (np.concatenate(self.cells), col)), shape=(C, K))
        conv = sp.csr_matrix((np.ones(K), (self.sat, np.arange(K))), shape=(self.n_sat, K))
        cost, blocks = [-np.asarray(self.value)], [sp.vstack([A, conv])]
        if center is not None and np.isfinite(delta):
            eye = sp.vstack([sp.identity(C), sp.csr_matrix((self.n_sat, C))])
            lower = np.maximum(center - delta, 0.0)
            cost += [center + delta, -lower]
            blocks += [-eye, eye]
        res = linprog(np.concatenate(cost), A_ub=sp.hstack(blocks).tocsr(), b_ub=np.ones(C + self.n_sat),
                      bounds=(0, None), method="highs")
        if res.status != 0:
            raise RuntimeError(f"restricted master: {res.message}")
        price = np.maximum(-np.asarray(res.ineqlin.marginals[:C]), 0.0)
        share = (sp.csr_matrix((res.x[:K], (self.sat, np.arange(K))), shape=(self.n_sat, K)) @ A.T).toarray()
        return float(-res.fun), price, share


def aggregate_prices(cell_bits, alone_mbit: np.ndarray, n_cells: int) -> tuple[np.ndarray, np.ndarray]:
    """Starting multipliers and shares from the fleet's transport relaxation.

    Each satellite may send through the contested cells at most what it sends through them
    when it has the stations to itself (``alone_mbit`` [Mbit], its priced plan at price 0),
    at its best rate in each cell, and each cell serves one satellite:

        max sum_sc bits[s, c] x[s, c]   s.t.  sum_s x[s, c] <= 1,  sum_c bits[s, c] x[s, c] <= alone[s],  0 <= x <= 1

    Timing, energy and buffers are left out, so it is not a bound; its cell duals price the
    cells that are scarce for the fleet as a whole, which the priced plans then correct.
    Returns ``(price (n_cells,), share (n_sat, n_cells))``.
    """
    import scipy.sparse as sp
    from scipy.optimize import linprog
    S = len(cell_bits)
    sat = np.concatenate([np.full(c.size, s) for s, (c, _) in enumerate(cell_bits)])
    cell = np.concatenate([c for c, _ in cell_bits]).astype(np.int64)
    bits = np.concatenate([b for _, b in cell_bits])
    K = sat.size
    if not K:
        return np.zeros(n_cells), np.zeros((S, n_cells))
    A = sp.vstack([sp.csr_matrix((np.ones(K), (cell, np.arange(K))), shape=(n_cells, K)),
                   sp.csr_matrix((bits, (sat, np.arange(K))), shape=(S, K))]).tocsr()
    res = linprog(-bits, A_ub=A, b_ub=np.r_[np.ones(n_cells), np.maximum(alone_mbit, 0.0)], bounds=(0, 1),
                  method="highs")
    if res.status != 0:
        return np.zeros(n_cells), np.zeros((S, n_cells))
    share = np.zeros((S, n_cells))
    share[sat, cell] = res.x
    return np.maximum(-np.asarray(res.ineqlin.marginals[:n_cells]), 0.0), share


@dataclass
class DualState:
    """The best Lagrangian bound and its multipliers (the stability centre of the master's
    box) and the box's half width ``delta`` [Mbit per unit share]."""

    best_bound: float = np.inf
    best_price: np.ndarray | None = None
    delta: float = np.inf
    history: list | None = None
    stall: int = 0

    def record(self, bound: float, price: np.ndarray) -> None:
        """Record ``bound`` = L(price).  Once the box is set (``delta`` finite), ``PATIENCE``
        rounds without a better bound shrink it around the best multipliers."""
        if self.history is None:
            self.history = []
        self.history.append(float(bound))
        if bound < self.best_bound:
            self.best_bound, self.best_price, self.stall = float(bound), np.array(price, float), 0
        elif np.isfinite(self.delta):
            self.stall += 1
            if self.stall >= PATIENCE:
                self.delta, self.stall = self.delta * BOX_SHRINK, 0


def _owners(share: np.ndarray, cell_bits, n_cells) -> np.ndarray:
    """The satellite each contested cell goes to: the largest share in ``share`` (S, n_cells),
    then the most Mbit per share."""
    score = np.full(n_cells, -np.inf)
    owner = np.full(n_cells, -1)
    for s, (cells, bits) in enumerate(cell_bits):
        val = share[s, cells] + 1e-6 * bits / max(float(bits.max()) if bits.size else 1.0, 1e-12)
        better = val > score[cells]
        score[cells[better]] = val[better]
        owner[cells[better]] = s
    return owner


def _plan_cells(plan: Schedule, cell_id: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(cells, share)``: the contested cells a one-satellite plan transmits in and its
    share of each (``tx_time``, a fraction of the step)."""
    share = np.asarray(plan.tx_time[0]).sum(axis=-1).ravel()
    on = np.flatnonzero((share > 1e-9) & (cell_id >= 0))
    cells = cell_id[on]
    order = np.argsort(cells)
    return cells[order], share[on][order]


def _repair(run, key, owner, cell_bits, time_limit_s, mip_gap, only=None):
    """Every satellite's MILP (or those in ``only``) with the cells ``owner`` gives to others shut."""
    sats = range(len(cell_bits)) if only is None else only
    closed = [cell_bits[s][0][owner[cell_bits[s][0]] != s] for s in sats]
    return run.map(task_repaired, key, closed, [time_limit_s] * len(closed), [mip_gap] * len(closed),
                   sats=list(sats))


def _second_chance(plans, owner, share, cell_bits, cell_id) -> tuple[np.ndarray, list[int]]:
    """Owners for a second repair and the satellites it re-solves.

    Each satellite keeps the cells its repaired plan transmits in; a cell its owner left
    unused goes to the satellite with the next largest share among those that can use it
    (never back to the one that left it).  Only the satellites given new cells are
    re-solved, each keeping what it used, so none loses value."""
    S, n_cells = share.shape
    used = np.full(n_cells, -1)
    for s, pl in enumerate(plans):
        cells, _ = _plan_cells(pl, cell_id)
        used[cells] = s
    free = np.flatnonzero(used < 0)
    if not free.size:
        return owner, []
    score = np.full((S, free.size), -np.inf)
    for s, (cells, _) in enumerate(cell_bits):
        if not cells.size:
            continue
        pos = np.searchsorted(cells, free)
        ok = (pos < cells.size) & (cells[np.minimum(pos, cells.size - 1)] == free)
        score[s, ok] = share[s, free[ok]] + 1e-6
    had = owner[free] >= 0
    score[owner[free][had], np.flatnonzero(had)] = -np.inf
    new_owner = np.where(np.isfinite(score.max(axis=0)), score.argmax(axis=0), -1)
    give = new_owner >= 0
    out = np.where(used >= 0, used, owner)
    out[free[give]] = new_owner[give]
    return out, sorted(set(int(x) for x in new_owner[give]))


def _plan_mbit(plan: Schedule) -> float:
    """A repaired plan's objective [Mbit] (0 without a plan)."""
    return float(plan.info.get("objective_utility_mbit") or 0.0)


def _value_mbit(plans) -> float:
    return float(sum(_plan_mbit(p) for p in plans))


def _repaired_fleet(run, key, owner, share, cell_bits, cell_id, left, n_sat) -> list:
    """Every satellite repaired under ``owner``, then up to ``SECOND_CHANCES`` rounds of
    :func:`_second_chance` while the clock ``left()`` allows (a re-solved satellite's plan
    is kept where it is worth at least its last)."""
    t0 = time.perf_counter()
    plans = _repair(run, key, owner, cell_bits, _sub_limit(left(), run.n_workers, n_sat), 1e-4)
    for _ in range(SECOND_CHANCES):
        if not all(has_plan(pl) for pl in plans) or left() < 2 * (time.perf_counter() - t0):
            break
        owner, again = _second_chance(plans, owner, share, cell_bits, cell_id)
        if not again:
            break
        limit = _sub_limit(left(), run.n_workers, n_sat)
        for s, pl in zip(again, _repair(run, key, owner, cell_bits, limit, 1e-4, only=again)):
            if has_plan(pl) and _plan_mbit(pl) >= _plan_mbit(plans[s]):
                plans[s] = pl
    return plans


def _priced_round(run, key, price, S, master: Master, state: DualState) -> tuple[float, list]:
    """Every satellite's priced plan at ``price``: L(price) recorded, the plans added to
    the master at their own value."""
    results = run.map(task_priced, key, [price] * S)
    bound = sum(r["objective_mbit"] for r in results) + float(price.sum())
    state.record(bound, price)
    for s, r in enumerate(results):
        master.add(s, r["objective_mbit"] + float(price[r["cells"]] @ r["use"]), r["cells"], r["use"])
    return bound, results


# ---------------------------------------------------------------------- entry point
def sustain_levels_j(problem: ScheduleProblem, fidelity: str, end_energy_j=None) -> np.ndarray:
    """(S,) [J] each satellite of a ``sustain`` fleet plan ends with: the lower of its start
    energy and its steady-state level, the start energy of its own ``cyclic`` LP optimum
    (the satellite alone, no station sharing: one small LP per satellite), at least
    ``end_energy_j``; the start energy where a satellite's cyclic LP has no plan."""
    p = at_fidelity(problem, fidelity)
    start = np.asarray(p.battery_initial_j, float)
    steady = start.copy()
    for s in range(p.n_sat):
        level = steady_state_energy_j(problem.select([s]), "lp", fidelity=fidelity)
        if level is not None:
            steady[s] = float(level[0])
    return sustain_end_energy_j(p, steady, end_energy_j)


def decompose(problem: ScheduleProblem, *, fidelity: str = "actualized", perpetual: str = "cyclic",
              end_energy_j=None, time_limit_s: float | None = None, mip_gap: float = 1e-3,
              iterations: int = 60, scheduler_address: str | None = None, workers: int | None = None,
              verbose: bool = False) -> Schedule:
    """The fleet plan of ``problem`` by Lagrangian decomposition (module docstring).

    Parameters
    ----------
    fidelity : topological | actualized (maximum-model problems go through too);
        exclusivity is what is decomposed, and is enforced at every fidelity
    perpetual : cyclic | from-start | off, or sustain: each satellite ends at least at the
        lower of its start energy and its own steady-state level (:func:`sustain_levels_j`,
        computed where its program is built)
    time_limit_s : wall-clock budget [s] of the whole run (iterations stop early, the
        last repair gets what is left)
    mip_gap : relative gap at which the iterations stop (bound against the best plan)
    iterations : most priced rounds
    scheduler_address : ``tcp://host:port`` of an existing Dask scheduler; default an
        embedded LocalCluster of ``workers`` processes (2); ``workers=0``: serial, here

    Returns a :class:`Schedule` of the whole fleet: ``bound_bits`` the best dual bound,
    ``mip_gap`` = (bound - plan value) / bound, ``info["dual_history_mbit"]`` the bound
    per priced round.
    """
    t0 = time.perf_counter()
    p = at_fidelity(problem, fidelity)
    S = p.n_sat
    contested = contested_cells(p)
    cell_id = np.full(contested.size, -1, np.int64)
    n_cells = int(contested.sum())
    cell_id[np.flatnonzero(contested.ravel())] = np.arange(n_cells)
    end = None if end_energy_j is None else np.broadcast_to(np.asarray(end_energy_j, float), (S,))
    payloads = [(p.select([s]), cell_id, perpetual, None if end is None else end[s:s + 1], fidelity)
                for s in range(S)]
    key = f"decompose-{id(problem)}-{time.time_ns()}"
    left = lambda: np.inf if time_limit_s is None else float(time_limit_s) - (time.perf_counter() - t0)
    state, master = DualState(), Master(S, n_cells)
    best: list = [None, -np.inf]
    clock = {"priced": 0.0, "repair": 0.0}
    n_iter = 0
    with _runner(payloads, scheduler_address, workers) as run:
        try:
            cell_bits = run.map(task_cells, key)
            build_s = time.perf_counter() - t0

            def gap() -> float:
                return (state.best_bound - best[1]) / max(abs(state.best_bound), 1e-12)

            def priced(price):
                ta = time.perf_counter()
                bound, results = _priced_round(run, key, price, S, master, state)
                clock["priced"] = time.perf_counter() - ta
                if verbose:
                    print(f"priced round {len(state.history)}: L {bound:.3f} best bound {state.best_bound:.3f} "
                          f"({clock['priced']:.1f} s)", flush=True)
                say_progress(progress_line(f"decompose round {len(state.history)} "
                                            f"({time.perf_counter() - t0:.0f} s, Mbit)", best[1], state.best_bound))
                return bound, results

            def repair(share):
                tr = time.perf_counter()
                plans = _repaired_fleet(run, key, _owners(share, cell_bits, n_cells), share, cell_bits, cell_id,
                                        left, S)
                if all(has_plan(pl) for pl in plans):
                    for s, pl in enumerate(plans):
                        master.add(s, _plan_mbit(pl), *_plan_cells(pl, cell_id))
                    value = _value_mbit(plans)
                    if value > best[1]:
                        best[:] = [plans, value]
                clock["repair"] = time.perf_counter() - tr
                if verbose:
                    print(f"repair: plan {best[1]:.3f} Mbit ({clock['repair']:.1f} s)", flush=True)

            _, alone = priced(np.zeros(n_cells))
            n_iter = 1
            alone_mbit = np.array([float(r["use"] @ cell_bits[s][1][np.searchsorted(cell_bits[s][0], r["cells"])])
                                   if r["cells"].size else 0.0 for s, r in enumerate(alone)])
            start_price, start_share = aggregate_prices(cell_bits, alone_mbit, n_cells)
            repair(start_share)
            if n_cells and start_price.any() and left() > clock["priced"] + clock["repair"]:
                priced(start_price)
                n_iter += 1
            scale = float(start_price.max(initial=0.0)) or max([float(b.max()) for _, b in cell_bits if b.size],
                                                               default=1.0)
            state.delta = BOX_START * scale
            last_repair_value = -np.inf
            while n_iter < iterations and gap() > mip_gap and n_cells:
                value_m, price_m, share_m = master.solve(state.best_price, state.delta)
                if left() < clock["priced"] + 1.2 * clock["repair"]:
                    break
                if value_m > last_repair_value + 0.5 * mip_gap * abs(state.best_bound) \
                        and n_iter % REPAIR_EVERY == 0 and left() > clock["priced"] + 2.4 * clock["repair"]:
                    repair(share_m)
                    last_repair_value = value_m
                priced(price_m)
                n_iter += 1
            if n_cells and gap() > mip_gap and left() > 1.2 * clock["repair"]:
                repair(master.solve(state.best_price, state.delta)[2])
        finally:
            with contextlib.suppress(Exception):
                run.broadcast(task_release, key)
    return _fleet_schedule(p, best[0], state, best[1], (n_iter, iterations), n_cells, build_s,
                           time.perf_counter() - t0, fidelity, perpetual, run.n_workers, mip_gap)


def _sub_limit(left_s: float, n_workers: int, n_sat: int) -> float | None:
    if not np.isfinite(left_s):
        return None
    return max(left_s / max(np.ceil(n_sat / max(n_workers, 1)), 1.0), 0.5)


def _fleet_schedule(p, plans, state: DualState, value_mbit, rounds, n_cells, build_s, total_s,
                    fidelity, perpetual, n_workers, mip_gap) -> Schedule:
    """The fleet's Schedule; ``rounds`` ``(priced rounds run, the cap)``.  A gap above
    ``mip_gap`` is ``iteration_limit`` where the rounds reached their cap, ``time_limit``
    where the clock stopped them (the reason says which, with the gap)."""
    n_iter, cap = rounds
    stopped = (("iteration_limit", f"stopped at the cap of {cap} priced round(s) ({n_iter} run)") if n_iter >= cap
               else ("time_limit", f"stopped by the time limit after {n_iter} priced round(s)"))
    bound_bits = float(state.best_bound) * MBIT
    info = {"solver": "HIGHS", "method_detail": "Lagrangian decomposition (Dantzig-Wolfe master, Wentges smoothing)",
            "iterations": n_iter, "contested_cells": n_cells, "workers": n_workers,
            "dual_history_mbit": [float(b) for b in (state.history or [])],
            "objective_utility_mbit": float(value_mbit) if plans else None}
    if plans is None:
        return Schedule.idle(p, "decompose", "time_limit", reason="no repaired fleet plan within the time limit",
                             fidelity=fidelity, perpetual=perpetual, bound_bits=bound_bits, info=info,
                             build_seconds=build_s, solve_seconds=total_s - build_s)
    stack = lambda name: None if getattr(plans[0], name) is None else np.concatenate(
        [np.asarray(getattr(pl, name)) for pl in plans], axis=0)
    arrays = {name: stack(name) for name in (
        "duty", "tx_time", "bits", "processed_bits", "collected_bits", "pass_used", "tx_energy_j",
        "mode_processed_bits", "mode_collected_bits", "initial_energy_j", "initial_raw_bits",
        "initial_downlink_bits", "end_energy_j")}
    gap = max(bound_bits - value_mbit * MBIT, 0.0) / max(bound_bits, 1e-12)
    status, reason = ("optimal", "") if gap <= mip_gap else (
        stopped[0], f"{stopped[1]} at a gap of {gap:.3g} (above the mip_gap {mip_gap:g})")
    return Schedule(method="decompose", status=status, reason=reason, objective_bits=float(arrays["bits"].sum()),
                    bound_bits=bound_bits, mip_gap=gap, fidelity=fidelity, perpetual=perpetual, info=info,
                    build_seconds=build_s, solve_seconds=total_s - build_s, **arrays)
