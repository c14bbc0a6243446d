"""Fleet plans by column generation over contacts: per-satellite plans priced by the
clique duals, a restricted master LP for the bound, its integer version for the plan.

Station exclusivity in the contact model (:mod:`swarmsched.solvers.contacts`) is one row
per clique of overlapping contact pieces, ``sum u <= 1``, the only rows that couple the
satellites.  Dantzig-Wolfe reformulation (Dantzig & Wolfe 1960): every column is a plan of
one satellite (its value ``f`` [Mbit] and the cliques whose piece it uses, ``a``); the
restricted master over the columns generated so far is

    max  sum_k f_k lam_k
    s.t. sum_{k of s} lam_k = 1          every satellite s        (dual mu_s)
         sum_k a_k[c] lam_k <= 1         every clique c           (dual pi_c >= 0)

and a satellite's pricing problem is its own program with each shared piece's ``u``
charged ``pi`` of its clique (built once per satellite, kept in the Dask worker that owns
it; a new price only changes costs, and HiGHS restarts from its last basis).

Bound.  For every ``pi >= 0`` the Lagrangian ``L(pi) = sum_s z_s(pi) + sum_c pi_c``
bounds the contact MILP from above, with ``z_s(pi)`` an upper bound of satellite s's
priced program: its LP relaxation's optimum (or the dual bound of its MILP).  The
bound is the least ``L`` seen.

Prices.  Where the fleet's monolithic contact LP fits (``lp_start_sats`` satellites or
fewer), its clique duals are the first prices: at them the bound starts at the LP's
optimum.  Otherwise the first prices are 0 and then the master's.  The duals handed to
pricing are smoothed toward the prices of the best bound (Wentges 1997: ``alpha`` of the
centre), since unstabilised master duals jump between extreme points.

Columns.  A priced LP solution is a satellite plan once its integer columns (pass
rates, piece use) are rounded up, wherever that rounding keeps every row (no set-up
energy or time in the way); elsewhere the satellite's MILP is priced instead.  Each
satellite also starts with its plan without any shared piece (``a = 0``), so the master
is always feasible.

Plan.  Price-and-branch: the master as a MIP over the columns generated (one column per
satellite, each clique used by at most one) is a fleet plan; every chosen satellite is
then re-solved with only its column's cliques open, which is worth at least the column.
Iterations stop when ``(bound - plan) / bound`` reaches ``mip_gap`` or time runs out.
"""
from __future__ import annotations

import contextlib
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from swarmsched.cluster import dask_client
from swarmsched.problem.fidelity import at_fidelity
from swarmsched.problem.problem import ScheduleProblem, link_support
from swarmsched.problem.schedule import Schedule
from swarmsched.solvers.contacts import Contacts, find_contacts
from swarmsched.solvers.model import HighsResult, _highs_lp, _quiet_stdout, solve_highs
from swarmsched.solvers.optimal import _schedule_from
from swarmsched.solvers.program import MBIT, build_program

__all__ = ["decompose", "fleet_contacts", "Master", "lp_clique_prices", "SatelliteProgram"]

#: Share of the best-bound prices in the prices handed to pricing (Wentges smoothing).
ALPHA = 0.5
#: Share of the time left that the monolithic contact LP may take.
LP_SHARE = 0.7
#: Fleets up to this many satellites start from the duals of the monolithic contact LP.
LP_START_SATS = 25
#: Rounds of a repair that hand the cliques their owners left unused to the next satellite.
SECOND_CHANCES = 3
#: Rounds without a better bound or plan after which the iterations stop.
PATIENCE = 8
#: Spread (log-normal sigma) of the prices around optimal duals, cycled over the rounds.
SPREAD = (0.05, 0.1, 0.2, 0.4)
#: Priced rounds between two solves of the master MIP.
MIP_EVERY = 3
#: Cost [Mbit] of a unit of piece use in the satellite programs (a tie-breaker, added
#: back to every bound).
USE_WEIGHT = 1e-7
#: Time limit [s] of a satellite's MILP where its relaxed plan does not round.
MILP_PRICING_S = 5.0
#: Tolerance for an integer column to count as used, and for a rounded plan's rows.
INT_TOL = 1e-7
ROW_TOL = 1e-6


def fleet_contacts(problem: ScheduleProblem) -> Contacts:
    """The contacts and cliques of ``problem`` (already at its fidelity)."""
    return find_contacts(link_support(problem).any(axis=3))


# ---------------------------------------------------------------------- one satellite
class SatelliteProgram:
    """One satellite's contact MILP (no clique rows) and its LP relaxation, built once,
    re-priced, and re-solved with pieces closed.

    ``contacts`` are this satellite's pieces (fleet clique numbers kept)."""

    def __init__(self, problem: ScheduleProblem, contacts: Contacts, perpetual: str, end_energy_j=None,
                 fidelity: str = "actualized"):
        import highspy
        self.p, self.perpetual, self.fidelity = problem, perpetual, fidelity
        t0 = time.perf_counter()
        self.model, self.ix = build_program(problem, "milp", exclusive=False, perpetual=perpetual,
                                            end_energy_j=end_energy_j, exclusivity="contact", contacts=contacts,
                                            cliques=False)
        self.build_s = time.perf_counter() - t0
        u = self.model.blocks.get("u")
        if u is None:
            self.cols, self.clique = np.zeros(0, np.int32), np.zeros(0, np.int64)
        else:
            cl = contacts.clique[self.ix.u_piece]
            on = cl >= 0
            self.cols, self.clique = u.cols[on].astype(np.int32), cl[on]
        self.base = self.model.objective()
        self.lb, self.ub = self.model.bounds()
        self.integer = np.flatnonzero(self.model.integrality())
        self.A, self.row_lo, self.row_hi = self.model.matrix()
        with _quiet_stdout(True):
            self.h = highspy.Highs()
        self.h.setOptionValue("output_flag", False)
        lp = _highs_lp(self.model, names=False)
        lp.integrality_ = []
        with _quiet_stdout(True):
            self.h.passModel(lp)

    def _set(self, price, closed=None):
        # the tie-breaker keeps u at the use of its piece (a piece held unused is not taken)
        cost = self.base[self.cols] - (0.0 if price is None else np.asarray(price, float)[self.clique]) - USE_WEIGHT
        if self.cols.size:
            self.h.changeColsCost(self.cols.size, self.cols, cost)
            ub = self.ub[self.cols].copy()
            if closed is not None:
                ub[closed] = 0.0
            self.h.changeColsBounds(self.cols.size, self.cols, self.lb[self.cols], ub)

    def _run(self) -> np.ndarray | None:
        with _quiet_stdout(True):
            self.h.run()
        if self.h.modelStatusToString(self.h.getModelStatus()) != "Optimal":
            self.h.clearSolver()
            with _quiet_stdout(True):
                self.h.run()
            if self.h.modelStatusToString(self.h.getModelStatus()) != "Optimal":
                return None
        return np.asarray(self.h.getSolution().col_value)

    def rounded(self, x: np.ndarray) -> np.ndarray | None:
        """``x`` with its integer columns rounded up (a used piece or pass counts whole), if
        every row still holds; else None."""
        xr = x.copy()
        xi = xr[self.integer]
        xr[self.integer] = np.where(xi > INT_TOL, 1.0, 0.0) if self.integer.size else xi
        act = self.A @ xr
        tol = ROW_TOL * (1.0 + np.abs(act))
        if np.all(act >= self.row_lo - tol) and np.all(act <= self.row_hi + tol):
            return xr
        return None

    def _milp(self, price, closed=None, time_limit_s=None):
        m = _with_bounds(self.model, self.lb, self._ub(closed))
        if price is not None and self.cols.size:
            m = _with_cost(m, self.cols, -np.asarray(price, float)[self.clique])
        return solve_highs(m, time_limit_s=time_limit_s, mip_gap=1e-6)

    def _ub(self, closed):
        ub = self.ub.copy()
        if closed is not None:
            ub[self.cols[closed]] = 0.0
        return ub

    def column(self, x: np.ndarray) -> dict:
        """A plan as a master column: its value [Mbit], the cliques it uses and its use of
        each (the piece's ``u``)."""
        used = x[self.cols] > INT_TOL
        order = np.argsort(self.clique[used])
        return dict(value=float(self.base @ x), cliques=self.clique[used][order], use=np.minimum(x[self.cols][used][order], 1.0))

    def priced(self, price: np.ndarray) -> dict:
        """The priced program at clique prices ``price``: ``bound`` (an upper bound of its
        optimum, [Mbit], without the prices' constant), its LP plan as a column and, where
        its integer columns round up within every row, that plan as an integer column
        (``integer``; else the priced MILP's plan)."""
        t0 = time.perf_counter()
        self._set(price)
        x = self._run()
        if x is None:
            raise RuntimeError(f"satellite {self.p.satellite_names[0]}: priced LP not optimal")
        bound = float(self.h.getInfo().objective_function_value) + USE_WEIGHT * self.cols.size
        out = self.column(x)
        xr = self.rounded(x)
        if xr is None:          # the rounding breaks a row: the MILP itself
            res = self._milp(price, time_limit_s=MILP_PRICING_S)
            if res.x is not None:
                xr = res.x
                bound = min(bound, float(res.bound if res.bound is not None else bound))
        out.update(bound=bound, integer=None if xr is None else self.column(xr), seconds=time.perf_counter() - t0)
        return out

    def repaired(self, cliques: np.ndarray, time_limit_s=None) -> dict | None:
        """The column of the satellite's best plan with only the shared pieces of ``cliques`` open."""
        x = self._open(cliques, time_limit_s)
        return None if x is None else self.column(x)

    def _open(self, cliques, time_limit_s=None):
        closed = ~np.isin(self.clique, cliques)
        self._set(None, closed)
        try:
            x = self._run()
            xr = None if x is None else self.rounded(x)
            if xr is None:
                xr = self._milp(None, closed, time_limit_s).x
        finally:
            self._set(None)
        return xr

    def plan(self, cliques: np.ndarray, time_limit_s=None) -> Schedule:
        """The satellite's best plan with only the shared pieces of ``cliques`` open."""
        xr = self._open(cliques, time_limit_s)
        if xr is not None:
            obj = float(self.base @ xr)
            res = HighsResult("optimal", xr, obj, obj, 0.0, 0.0, "Optimal")
        else:
            res = HighsResult("error", None, float("nan"), None, None, 0.0, "no plan with these pieces")
        return _schedule_from(self.p, self.model, self.ix, res, "milp", self.fidelity, self.perpetual,
                              self.build_s, None)


def _with_bounds(model, lb: np.ndarray, ub: np.ndarray):
    """A shallow copy of ``model`` with the column bounds ``lb``, ``ub`` (full vectors)."""
    import copy
    m = copy.copy(model)
    cut = np.cumsum([b.size for b in model.blocks.values()])[:-1]
    m.lb, m.ub = list(np.split(lb.copy(), cut)), list(np.split(ub.copy(), cut))
    return m


def _with_cost(model, cols: np.ndarray, delta: np.ndarray):
    """A shallow copy of ``model`` with ``delta`` added to the costs of ``cols``."""
    import copy
    m = copy.copy(model)
    m.cost = dict(model.cost)
    for name, b in model.blocks.items():
        sel = (cols >= b.start) & (cols < b.start + b.size)
        if sel.any():
            c = np.array(m.cost.get(name, np.zeros(b.size)), float, copy=True)
            c = np.broadcast_to(c, (b.size,)).copy()
            np.add.at(c, cols[sel] - b.start, delta[sel])
            m.cost[name] = c
    return m


# ---------------------------------------------------------------------- worker side
#: Satellite programs kept in this process, by (run key, satellite index).
_PROGRAMS: dict = {}


def _program(key, s, payload) -> SatelliteProgram:
    prog = _PROGRAMS.get((key, s))
    if prog is None:
        prog = _PROGRAMS[(key, s)] = SatelliteProgram(*payload)
    return prog


def task_alone(key, s, payload):
    """Worker task: build satellite ``s``'s program; the column of its plan without any
    shared piece (the master's always-feasible column)."""
    return _program(key, s, payload).repaired(np.zeros(0, np.int64))


def task_priced(key, s, payload, price):
    """Worker task: satellite ``s``'s priced program (:meth:`SatelliteProgram.priced`)."""
    return _program(key, s, payload).priced(price)


def task_repaired(key, s, payload, cliques, time_limit_s):
    """Worker task: the column of satellite ``s``'s plan with ``cliques`` open."""
    return _program(key, s, payload).repaired(cliques, time_limit_s)


def task_plan(key, s, payload, cliques, time_limit_s):
    """Worker task: satellite ``s``'s plan with ``cliques`` open (:meth:`SatelliteProgram.plan`)."""
    return _program(key, s, payload).plan(cliques, time_limit_s)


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


# ---------------------------------------------------------------------- the master
@dataclass
class Master:
    """The restricted master over the columns generated so far (module docstring).

    A column is a satellite plan: its value [Mbit], the cliques it uses and its use of
    each (a piece's ``u``, fractional in a relaxed plan).  The LP takes every column at its
    use; the MIP (price-and-branch) only the integer plans, each using its cliques whole."""

    n_sat: int
    n_cliques: int
    sat: list = field(default_factory=list)
    value: list = field(default_factory=list)
    cliques: list = field(default_factory=list)
    use: list = field(default_factory=list)
    integer: list = field(default_factory=list)

    def add(self, s: int, column: dict, integer: bool) -> int:
        """Column ``column`` (``value``, ``cliques``, ``use``) of satellite ``s``; a duplicate
        of one already there is dropped."""
        cl = np.asarray(column["cliques"], np.int64)
        use = np.ones(cl.size) if integer else np.asarray(column["use"], float)
        for k in np.flatnonzero(np.asarray(self.sat, int) == s):
            if self.integer[k] == integer and self.cliques[k].size == cl.size and np.array_equal(self.cliques[k], cl) \
                    and np.allclose(self.use[k], use, atol=1e-9) and self.value[k] >= column["value"] - 1e-9:
                return int(k)
        self.sat.append(int(s))
        self.value.append(float(column["value"]))
        self.cliques.append(cl)
        self.use.append(use)
        self.integer.append(bool(integer))
        return len(self.sat) - 1

    def _rows(self, cols):
        K = cols.size
        col = np.concatenate([np.full(self.cliques[k].size, i) for i, k in enumerate(cols)] + [np.zeros(0, int)])
        cl = np.concatenate([self.cliques[k] for k in cols] + [np.zeros(0, np.int64)])
        use = np.concatenate([self.use[k] for k in cols] + [np.zeros(0)])
        A = sp.csr_matrix((use, (cl, col)), shape=(self.n_cliques, K))
        conv = sp.csr_matrix((np.ones(K), (np.asarray(self.sat)[cols], np.arange(K))), shape=(self.n_sat, K))
        return A, conv

    def solve_lp(self) -> tuple[float, np.ndarray, sp.csr_matrix]:
        """``(value [Mbit], price (n_cliques,), share (n_sat, n_cliques))``: the master LP's
        optimum, its clique duals and each satellite's use of each clique in it."""
        from scipy.optimize import linprog
        cols = np.arange(len(self.sat))
        A, conv = self._rows(cols)
        res = linprog(-np.asarray(self.value), A_ub=A, b_ub=np.ones(self.n_cliques), A_eq=conv,
                      b_eq=np.ones(self.n_sat), bounds=(0, None), method="highs")
        if res.status != 0:
            raise RuntimeError(f"restricted master: {res.message}")
        share = (conv @ sp.diags(res.x) @ A.T).tocsr()
        return float(-res.fun), np.maximum(-np.asarray(res.ineqlin.marginals), 0.0), share

    def solve_mip(self, time_limit_s: float | None = None) -> tuple[float, np.ndarray] | None:
        """``(value [Mbit], column chosen per satellite)``: one integer column per satellite,
        each clique used by at most one, or None without an integer solution in time."""
        from scipy.optimize import LinearConstraint, milp
        cols = np.flatnonzero(self.integer)
        A, conv = self._rows(cols)
        opts = {} if time_limit_s is None else {"time_limit": max(float(time_limit_s), 1.0)}
        res = milp(-np.asarray(self.value)[cols], integrality=np.ones(cols.size), bounds=(0, 1),
                   constraints=[LinearConstraint(A, -np.inf, 1.0), LinearConstraint(conv, 1.0, 1.0)],
                   options=dict(opts, mip_rel_gap=1e-6))
        if res.x is None:
            return None
        pick = cols[np.round(res.x) > 0.5]
        chosen = np.full(self.n_sat, -1)
        chosen[np.asarray(self.sat)[pick]] = pick
        return float(np.asarray(self.value)[pick].sum()), chosen


def lp_clique_prices(p: ScheduleProblem, contacts: Contacts, perpetual: str, end_energy_j=None,
                     solver: str = "simplex", time_limit_s: float | None = None):
    """``(value [Mbit], price (n_cliques,), share (S, n_cliques))``: the monolithic contact
    LP of the fleet, the duals of its clique rows and each satellite's use of each clique
    (None if it does not solve in ``time_limit_s``).

    ``solver`` is HiGHS's LP solver (``simplex``: the parallel dual simplex, which measured
    fastest on these programs, ``benchmarks/fleet.py solvers``; ``ipx``, ``hipo``, ``pdlp``)."""
    import highspy
    model, ix = build_program(p, "lp", exclusive=True, perpetual=perpetual, end_energy_j=end_energy_j,
                              exclusivity="contact", contacts=contacts)
    with _quiet_stdout(True):
        h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("solver", solver)
    if solver == "simplex":
        h.setOptionValue("parallel", "on")
    if time_limit_s is not None:
        h.setOptionValue("time_limit", float(max(time_limit_s, 1.0)))
    with _quiet_stdout(True):
        h.passModel(_highs_lp(model, names=False))
        h.run()
    if h.modelStatusToString(h.getModelStatus()) != "Optimal":
        return None
    value = float(h.getInfo().objective_function_value)
    C = contacts.n_cliques
    first = 0
    for rb in model.rows:
        if rb.name == "contact_clique":
            break
        first += rb.lo.size
    else:
        return value, np.zeros(C), sp.csr_matrix((p.n_sat, C))
    sol = h.getSolution()
    # HiGHS's row duals of a maximisation: a binding <= row has a dual >= 0
    price = np.maximum(np.asarray(sol.row_dual)[first:first + C], 0.0)
    u = model.value(np.asarray(sol.col_value), "u")
    cl = contacts.clique[ix.u_piece]
    on = cl >= 0
    share = sp.csr_matrix((np.clip(u[on], 0.0, 1.0), (contacts.satellite[ix.u_piece][on], cl[on])),
                          shape=(p.n_sat, C))
    return value, price, share


def owners(share: sp.csr_matrix) -> np.ndarray:
    """(n_cliques,) the satellite with the largest use of each clique in ``share`` (S, C), -1
    where none uses it."""
    dense = share.tocsc()
    out = np.full(share.shape[1], -1)
    best = np.zeros(share.shape[1])
    coo = dense.tocoo()
    order = np.lexsort((coo.row, -coo.data, coo.col))
    first = np.r_[True, coo.col[order][1:] != coo.col[order][:-1]] if order.size else np.zeros(0, bool)
    pick = order[first]
    ok = coo.data[pick] > INT_TOL
    out[coo.col[pick][ok]] = coo.row[pick][ok]
    best[coo.col[pick][ok]] = coo.data[pick][ok]
    return out


# ---------------------------------------------------------------------- entry point
@dataclass
class _Run:
    """The iterations' state: best bound and its prices, best plan, clocks."""

    bound: float = np.inf
    center: np.ndarray | None = None
    plan_value: float = -np.inf
    chosen: np.ndarray | None = None
    master_lp: float | None = None
    lp_mbit: float | None = None
    history: list = field(default_factory=list)
    plans: list = field(default_factory=list)
    clock: dict = field(default_factory=lambda: {"priced": 0.0, "mip": 0.0, "lp": 0.0, "repair": 0.0})

    def gap(self) -> float:
        return (self.bound - self.plan_value) / max(abs(self.bound), 1e-12)

    def stalled(self, rounds: int) -> bool:
        """Neither the bound nor the plan has moved in the last ``rounds`` rounds."""
        self.plans.append(float(self.plan_value))
        if len(self.history) <= rounds:
            return False
        return min(self.history[-rounds:]) >= min(self.history[:-rounds]) - 1e-9 \
            and self.plans[-1] <= self.plans[-rounds - 1] + 1e-9


def _priced_round(run, key, price, S, master: Master, st: _Run) -> float:
    t0 = time.perf_counter()
    results = run.map(task_priced, key, [price] * S)
    bound = sum(r["bound"] for r in results) + float(price.sum())
    st.history.append(float(bound))
    if bound < st.bound:
        st.bound, st.center = float(bound), np.array(price, float)
    for s, r in enumerate(results):
        master.add(s, r, integer=False)
        if r["integer"] is not None:
            master.add(s, r["integer"], integer=True)
    st.clock["priced"] = time.perf_counter() - t0
    return bound


def _repair(run, key, share, master: Master, st: _Run, limit_s, rounds: int = SECOND_CHANCES) -> None:
    """Each clique to the satellite with the largest use of it in ``share``; every
    satellite re-solved with only its cliques open: a fleet plan (and integer columns).
    Then cliques no satellite's plan uses go to the satellite with the next largest use
    (never back to one that left it), and only those satellites are re-solved, keeping
    what they used (``rounds`` times)."""
    t0 = time.perf_counter()
    S, C = master.n_sat, master.n_cliques
    share = share.tocsr().copy()
    owner = owners(share)
    sats = list(range(S))
    open_ = [np.flatnonzero(owner == s) for s in range(S)]
    cols: list = [None] * S
    for r in range(rounds + 1):
        got = run.map(task_repaired, key, [open_[s] for s in sats], [limit_s] * len(sats), sats=sats)
        for s, c in zip(sats, got):
            if c is not None and (cols[s] is None or c["value"] >= cols[s]["value"] - 1e-9):
                cols[s] = c
        if any(c is None for c in cols) or r == rounds:
            break
        used = np.zeros(C, bool)
        for c in cols:
            used[c["cliques"]] = True
        left_by = np.flatnonzero(~used & (owner >= 0))
        if not left_by.size:
            break
        # the leaver's use no longer counts; the next largest takes the clique
        share = share.tolil()
        share[owner[left_by], left_by] = 0.0
        share = share.tocsr()
        nxt = owners(share[:, left_by]) if left_by.size else np.zeros(0, int)
        give = nxt >= 0
        owner[left_by] = np.where(give, nxt, -1)
        sats = sorted(set(int(x) for x in nxt[give]))
        if not sats:
            break
        for s in sats:
            open_[s] = np.union1d(cols[s]["cliques"], left_by[give][nxt[give] == s])
    if all(c is not None for c in cols):
        idx = np.array([master.add(s, c, integer=True) for s, c in enumerate(cols)])
        value = float(sum(c["value"] for c in cols))
        if value > st.plan_value:
            st.plan_value, st.chosen = value, idx
    st.clock["repair"] = time.perf_counter() - t0


def _master_mip(master: Master, st: _Run, time_limit_s) -> None:
    t0 = time.perf_counter()
    out = master.solve_mip(time_limit_s)
    if out is not None and out[0] > st.plan_value:
        st.plan_value, st.chosen = out
    st.clock["mip"] = time.perf_counter() - t0


def _iterate(run, key, p, contacts, perpetual, end, master: Master, st: _Run, left, sub_limit, mip_gap,
             iterations, lp_start_sats, lp_solver, rng, verbose) -> int:
    """The priced rounds (module docstring); returns how many ran."""
    S, C = p.n_sat, contacts.n_cliques
    n_iter = 0
    price, share = np.zeros(C), None
    if C and S <= lp_start_sats:
        ta = time.perf_counter()
        lp = lp_clique_prices(p, contacts, perpetual, end, lp_solver,
                              None if not np.isfinite(left()) else LP_SHARE * left())
        st.clock["lp"] = time.perf_counter() - ta
        if lp is not None:
            st.lp_mbit, price, share = lp
    while n_iter < iterations:
        bound = _priced_round(run, key, price, S, master, st)
        n_iter += 1
        if not C:
            break
        st.master_lp, price_m, share_m = master.solve_lp()
        if share is not None or n_iter == 1 or n_iter % MIP_EVERY == 0:
            _repair(run, key, share if share is not None else share_m, master, st, sub_limit())
            share = None
            if st.gap() > mip_gap:
                _master_mip(master, st, min(max(0.25 * left(), 1.0), 60.0))
        if verbose:
            print(f"round {n_iter}: L {bound:.3f} bound {st.bound:.3f} master LP {st.master_lp:.3f} "
                  f"plan {st.plan_value:.3f} ({st.clock['priced']:.1f} s priced, "
                  f"{st.clock['repair']:.1f} s repair)", flush=True)
        if st.gap() <= mip_gap:
            break
        if left() < 2.0 * st.clock["priced"] + st.clock["mip"] + st.clock["repair"] + 5.0:
            break
        if st.stalled(PATIENCE):
            break
        if st.lp_mbit is not None:
            # the duals are optimal: plans at prices scattered around them, for the master MIP
            sigma = SPREAD[(n_iter - 1) % len(SPREAD)]
            price = st.center * rng.lognormal(0.0, sigma, C)
        else:
            price = ALPHA * st.center + (1.0 - ALPHA) * price_m
    return n_iter


def decompose(problem: ScheduleProblem, *, fidelity: str = "actualized", perpetual: str = "cyclic",
              end_energy_j=None, time_limit_s: float | None = None, mip_gap: float = 1e-3,
              iterations: int = 60, scheduler_address: str | None = None, workers: int | None = None,
              lp_start_sats: int = LP_START_SATS, lp_solver: str = "simplex", seed: int = 0,
              verbose: bool = False) -> Schedule:
    """The fleet plan of ``problem`` by column generation over contacts (module docstring).

    Parameters
    ----------
    fidelity : topological | actualized (maximum-model problems go through too);
        exclusivity is what is decomposed, and is enforced at every fidelity
    time_limit_s : wall-clock budget [s] of the whole run
    mip_gap : relative gap (bound against the best plan) at which the iterations stop
    iterations : most priced rounds
    scheduler_address : ``tcp://host:port`` of an existing Dask scheduler; default an
        embedded LocalCluster of ``workers`` processes (2); ``workers=0``: serial, here
    lp_start_sats : fleets of at most this many satellites start from the duals of their
        monolithic contact LP (solved by HiGHS's ``lp_solver``); the later rounds then
        price plans around those duals (log-normal factors of spread :data:`SPREAD`,
        drawn from ``seed``) for the master MIP

    Returns a :class:`Schedule` of the whole fleet: ``bound_bits`` the best Lagrangian bound
    (of the contact MILP), ``mip_gap`` = (bound - plan value) / bound,
    ``info["dual_history_mbit"]`` the bound per priced round, ``info["lp_relaxation_mbit"]``
    the monolithic contact LP where it was solved, ``info["master_lp_mbit"]`` the last
    restricted master LP.
    """
    t0 = time.perf_counter()
    p = at_fidelity(problem, fidelity)
    S = p.n_sat
    contacts = fleet_contacts(p)
    C = contacts.n_cliques
    end = None if end_energy_j is None else np.broadcast_to(np.asarray(end_energy_j, float), (S,))
    payloads = [(p.select([s]), contacts.select([s]), perpetual, None if end is None else end[s:s + 1], fidelity)
                for s in range(S)]
    key = f"decompose-{id(problem)}-{time.time_ns()}"
    left = lambda: np.inf if time_limit_s is None else float(time_limit_s) - (time.perf_counter() - t0)
    master, st = Master(S, C), _Run()
    rng = np.random.default_rng(seed)
    n_iter = 0
    with _runner(payloads, scheduler_address, workers) as run:
        try:
            alone = run.map(task_alone, key)
            if any(a is None for a in alone):
                raise RuntimeError("a satellite has no plan without shared pieces")
            st.chosen = np.array([master.add(s, a, integer=True) for s, a in enumerate(alone)])
            st.plan_value = float(sum(a["value"] for a in alone))
            build_s = time.perf_counter() - t0
            sub_limit = lambda: None if not np.isfinite(left()) else max(left() / max(np.ceil(S / run.n_workers), 1.0), 1.0)
            n_iter = _iterate(run, key, p, contacts, perpetual, end, master, st, left, sub_limit, mip_gap,
                              iterations, lp_start_sats, lp_solver, rng, verbose)
            if C and st.gap() > mip_gap and left() > 5.0:
                _master_mip(master, st, min(max(0.5 * left() - 2.0, 1.0), 120.0))
            cliques = [master.cliques[k] for k in st.chosen]
            plans = run.map(task_plan, key, cliques, [sub_limit()] * S)
        finally:
            with contextlib.suppress(Exception):
                run.broadcast(task_release, key)
    value = float(sum(_plan_mbit(pl) for pl in plans))
    return _fleet_schedule(p, plans if all(pl.has_plan for pl in plans) else None, st, value, n_iter, C, build_s,
                           time.perf_counter() - t0, fidelity, perpetual, run.n_workers, mip_gap)


def _plan_mbit(plan: Schedule) -> float:
    return float(plan.info.get("objective_utility_mbit") or 0.0)


def _fleet_schedule(p, plans, st: _Run, value_mbit, n_iter, n_cliques, build_s, total_s,
                    fidelity, perpetual, n_workers, mip_gap) -> Schedule:
    bound_bits = float(st.bound) * MBIT
    info = {"solver": "HIGHS", "method_detail": "column generation over contacts (Wentges smoothing, "
            "price-and-branch)", "iterations": n_iter, "cliques": n_cliques, "workers": n_workers,
            "dual_history_mbit": [float(b) for b in st.history],
            "lp_relaxation_mbit": st.lp_mbit, "master_lp_mbit": st.master_lp,
            "master_mip_mbit": float(st.plan_value) if np.isfinite(st.plan_value) else None,
            "lp_seconds": round(st.clock["lp"], 3),
            "objective_utility_mbit": float(value_mbit) if plans else None}
    if plans is None:
        return Schedule.idle(p, "decompose", "time_limit", reason="no fleet plan within the time limit",
                             fidelity=fidelity, perpetual=perpetual, bound_bits=bound_bits, info=info,
                             build_seconds=build_s, solve_seconds=total_s - build_s)
    stack = lambda name: None if getattr(plans[0], name) is None else np.concatenate(
        [np.asarray(getattr(pl, name)) for pl in plans], axis=0)
    arrays = {name: stack(name) for name in (
        "duty", "tx_time", "bits", "processed_bits", "collected_bits", "pass_used", "tx_energy_j",
        "mode_processed_bits", "mode_collected_bits", "initial_energy_j", "initial_raw_bits",
        "initial_downlink_bits")}
    gap = max(bound_bits - value_mbit * MBIT, 0.0) / max(bound_bits, 1e-12)
    status = "optimal" if gap <= mip_gap else "time_limit"
    return Schedule(method="decompose", status=status, objective_bits=float(arrays["bits"].sum()),
                    bound_bits=bound_bits, mip_gap=gap, fidelity=fidelity, perpetual=perpetual, info=info,
                    build_seconds=build_s, solve_seconds=total_s - build_s, **arrays)
