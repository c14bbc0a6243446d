"""Optimal plans: ``lp``, ``milp`` (HiGHS through highspy) and ``conic`` (Clarabel).

The program is built once by :mod:`swarmsched.program.families` as a solver-neutral
:class:`~swarmsched.program.model.LinearModel`; LP and MILP go straight to HiGHS, the
conic method (Shannon link) through cvxpy to Clarabel.  :func:`solve_optimal` solves one
of them; :func:`swarmsched.solvers.methods.solve` is the one entry point for every method.

A plan's outcome is data (``Schedule.status``, :mod:`swarmsched.judge.status`): an
infeasible problem comes back with its reason, a time limit with the best plan found,
its bound and gap; a MILP starts from a heuristic plan (a MIP start), so a time limit
never returns less than that heuristic.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import replace

import numpy as np

from swarmsched.heuristics.greedy import greedy_keeping
from swarmsched.judge.simulate import simulate
from swarmsched.judge.status import has_plan, map_status
from swarmsched.judge.tolerances import RATE_REL_TOL, TX_USED_SHARE, energy_tol_j
from swarmsched.problem.bound import link_bound_bits
from swarmsched.problem.fidelity import is_exclusive
from swarmsched.problem.infeasibility import infeasibility_reason
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule
from swarmsched.program.model import (
    HighsResult,
    LinearModel,
    _quiet_stdout,
    solve_highs,
    to_cvxpy,
    write_model,
)
from swarmsched.program.families import KJ, MBIT, PERPETUAL, Index, build_program
from swarmsched.solvers.reductions import (
    OPTIMAL_METHODS,
    SolveOptions,
    apply_chain,
    check_options,
    invert_chain,
    steady_state,
)
from swarmsched.program.robust import guaranteed_utility

__all__ = ["solve_optimal", "OPTIMAL_METHODS", "CONIC_ATTEMPTS", "export_model", "PERPETUAL", "program_of",
           "steady_state_energy_j", "mip_start"]

#: The conic method's solver ladder (name, label, settings), tried in order until one
#: returns an optimum.  Shorter interior-point steps (0.9 of the way to the cone
#: boundary) with a firmer line search keep Clarabel's iterates central on multi-day
#: Shannon programs, where most in-view steps sit at the transmitter's power cap.
#: A program that starts from a fixed state (every rule but ``cyclic``) can stall there
#: with Clarabel's default switch to dual-only scaling once a step is shorter than 0.1
#: (InsufficientProgress on rax-1day-fdr4, whose radios run at their one listed rate):
#: keeping the primal-dual scaling down to steps of 1e-3 reaches the optimum.  Without
#: equilibration the steady state of tle-fleet (three satellites) reaches it too, where
#: the other settings end within the reduced tolerances only.  SCS (first order) is the
#: last resort where no Clarabel setting reached even its reduced tolerances, and an
#: inaccurate SCS point is not a plan.
CONIC_ATTEMPTS = (
    ("CLARABEL", "step 0.9", dict(max_step_fraction=0.9, linesearch_backtrack_step=0.5)),
    ("CLARABEL", "step 0.95, primal-dual scaling to step 1e-3",
     dict(max_step_fraction=0.95, min_switch_step_length=1e-3)),
    ("CLARABEL", "step 0.9, no equilibration",
     dict(max_step_fraction=0.9, linesearch_backtrack_step=0.5, equilibrate_enable=False)),
    ("SCS", "eps 1e-8", dict(eps_abs=1e-8, eps_rel=1e-8, max_iters=200_000)),
)
_TIME_OPTION = {"CLARABEL": "time_limit", "SCS": "time_limit_secs"}
#: Clock budget [s] of the SCS last resort when the caller gives no time limit.
SCS_DEFAULT_TIME_S = 60.0
#: Share of a time limit the start heuristic may take (past it, its plan idles to the end).
_HEURISTIC_SHARE = 0.6
#: Seconds the start heuristic may take on top of its share (within the 2 s a limit allows).
_HEURISTIC_GRACE_S = 1.0
#: Share of a time limit that must be left after the start heuristic to build and run the
#: solver at all (below it the heuristic's plan is returned).
_SOLVER_SHARE = 0.3
#: Share of a time limit kept for decoding and the replay after the solver stops.
_REPLAY_SHARE = 0.05


def solve_optimal(problem: ScheduleProblem, method: str = "milp", options: SolveOptions | None = None,
                  **changes) -> Schedule:
    """The optimal plan of ``problem`` by ``method`` (lp | milp | conic) under ``options``
    (:class:`~swarmsched.solvers.reductions.SolveOptions`, with ``changes`` applied).

    The reductions of :func:`~swarmsched.solvers.reductions.apply_chain` (``sustain``: the
    steady state first, with the same options; the fidelity level) give the program that is
    solved (and written to ``options.export_path``); the plan comes back through their
    inverses.

    Returns a :class:`Schedule`; infeasible problems come back with
    ``status == "infeasible"`` and a ``reason``, never an exception.
    """
    if method not in OPTIMAL_METHODS:
        raise ValueError(f"method: got {method!r}; expected one of {', '.join(OPTIMAL_METHODS)}")
    opts = check_options(method, SolveOptions.of(options, **changes))
    p, final, inverse = apply_chain(problem, method, opts, solve_optimal)
    sched = invert_chain(_solve_program(problem, p, method, final), inverse)
    sched.info["exclusivity"] = opts.exclusivity
    return sched


def steady_state_energy_j(problem: ScheduleProblem, method: str = "milp", options: SolveOptions | None = None,
                          **changes) -> np.ndarray | None:
    """(S,) [J]: the steady-state level of ``method`` under ``options``
    (:func:`swarmsched.solvers.reductions.steady_state`)."""
    return steady_state(problem, method, SolveOptions.of(options, **changes), solve_optimal)


def program_of(p: ScheduleProblem, method: str, options: SolveOptions):
    """``(model, index)``: the program of the reduced problem ``p`` under the reduced
    ``options`` (:func:`~swarmsched.solvers.reductions.apply_chain`)."""
    o = options
    return build_program(p, method, exclusive=is_exclusive(o.fidelity), perpetual=o.perpetual,
                         end_energy_j=o.end_energy_j, one_mode_per_step=o.one_mode_per_step,
                         station_price=o.station_price, robust_passes=o.robust_passes, end_raw_bits=o.end_raw_bits,
                         end_downlink_bits=o.end_downlink_bits, exclusivity=o.exclusivity)


def export_model(problem: ScheduleProblem, path: str, method: str = "milp", options: SolveOptions | None = None,
                 **changes) -> LinearModel:
    """Write the LP/MILP that :func:`solve_optimal` solves for ``problem`` under ``options``
    (every reduction applied: under ``sustain`` the plan's program with its end bound, the
    steady state solved for it) to ``path`` (``.mps`` or ``.lp``) with named rows and
    columns (``<family>_<i>``, ``<block>_<i>``), for any other solver.

    Returns the model (its blocks say which columns are which)."""
    if method not in ("lp", "milp"):
        raise ValueError(f"method: got {method!r}; expected lp or milp (the conic program is not linear)")
    opts = check_options(method, SolveOptions.of(options, **changes))
    p, final, _ = apply_chain(problem, method, replace(opts, export_path=None), solve_optimal)
    model, _ = program_of(p, method, final)
    write_model(model, path)
    return model


def _solve_program(problem: ScheduleProblem, p: ScheduleProblem, method: str, o: SolveOptions) -> Schedule:
    """The plan of the reduced problem ``p`` under the reduced options ``o`` (never
    ``sustain``); ``problem`` is the original, against which start plans are judged."""
    t0 = time.perf_counter()
    fidelity, perpetual, end_energy_j, time_limit_s = o.fidelity, o.perpetual, o.end_energy_j, o.time_limit_s
    start, robust_passes = o.start, o.robust_passes
    if method == "conic" and p.shannon_bandwidth_hz is None:
        raise ValueError("method 'conic' needs ScheduleProblem.shannon_bandwidth_hz (the Shannon link)")
    reason = infeasibility_reason(p, end_energy_j, perpetual=perpetual)
    if reason is not None:
        if o.export_path is not None:
            write_model(program_of(p, method, o)[0], o.export_path)
        return Schedule.idle(p, method, "infeasible", reason=reason, fidelity=fidelity, perpetual=perpetual,
                             build_seconds=time.perf_counter() - t0)
    fallback = None
    if method == "milp" and o.station_price is None:
        # the MIP start, and under a time limit the plan returned when the solver is stopped
        # before it does better: a heuristic that keeps the rule
        if start is None or (time_limit_s is not None and not _keeps(problem, start, perpetual, end_energy_j)):
            deadline = None if time_limit_s is None else \
                t0 + _HEURISTIC_SHARE * float(time_limit_s) + _HEURISTIC_GRACE_S
            fallback = greedy_keeping(problem, fidelity=fidelity, perpetual=perpetual, end_energy_j=end_energy_j,
                                      deadline=deadline)
        else:
            fallback = start
        start = fallback if start is None else start
    budget = None if time_limit_s is None else float(time_limit_s) * (1 - _REPLAY_SHARE)
    if budget is not None and fallback is not None and time.perf_counter() - t0 >= budget - _SOLVER_SHARE * time_limit_s:
        return _with_link_bound(problem, p, _out_of_time(fallback, method, fidelity, time.perf_counter() - t0,
                                "its start plan left too little of the budget for the solver"))
    model, ix = program_of(p, method, o)
    if o.export_path is not None:
        write_model(model, o.export_path)
    build_s = time.perf_counter() - t0
    if budget is not None and fallback is not None and build_s >= budget:
        late = _out_of_time(fallback, method, fidelity, build_s, "the program's build took the budget")
        return _with_link_bound(problem, p, late)
    left = None if budget is None else max(budget - build_s, 1e-3)
    if method == "conic" or o.backend == "cvxpy":
        res = _solve_cvxpy(model, method, left, o.mip_gap, o.verbose, ix.bits_ub_mbit)
    else:
        # a MIP start is completed by HiGHS with an LP that its time limit does not stop: under
        # a time limit the start is kept aside instead and returned if the solver does worse
        res = solve_highs(model, time_limit_s=left, mip_gap=o.mip_gap, verbose=o.verbose,
                          start=mip_start(model, ix, start) if method == "milp" and left is None else None)
    sched = _schedule_from(p, model, ix, res, method, fidelity, perpetual, build_s, fallback)
    if end_energy_j is not None:
        sched.end_energy_j = np.asarray(end_energy_j, float).copy()
    if robust_passes:
        sched.info["robust_passes"] = robust_passes
    if method == "milp" and res.status in _STOPPED and fallback is not None and has_plan(fallback) \
            and sched.method == method and sched.info.get("plan_from") is None:
        # a robust plan is worth what it guarantees, not its nominal data
        if _worth(problem, fallback, robust_passes) > _worth(problem, sched, robust_passes):
            bound = sched.bound_bits
            sched = fallback.copy_as(method, res.status, reason=(
                f"{_STOPPED[res.status]}: the MILP's incumbent is below its start plan ({fallback.method}, perpetuity "
                f"{perpetual}): the start plan, {_bound_words(sched.bound_bits)}"), fidelity=fidelity,
                build_seconds=build_s, solve_seconds=res.seconds)
            sched.bound_bits = bound
    if method == "milp" and res.status in _STOPPED:
        sched.mip_gap = _gap(problem, sched if robust_passes else _with_link_bound(problem, p, sched), robust_passes)
        if sched.info.get("cut_at_step") is not None and not np.any(sched.bits):
            return _out_of_time(sched, method, fidelity, time.perf_counter() - t0, "the solver found nothing better")
    return sched


def _with_link_bound(problem: ScheduleProblem, p: ScheduleProblem, sched: Schedule) -> Schedule:
    """A stopped plan without a bound of its own gets the links' (:func:`swarmsched.problem.bound.link_bound_bits`
    of ``p``, the problem at the plan's fidelity) and its gap against it."""
    if has_plan(sched) and sched.bound_bits is None:
        sched.bound_bits = link_bound_bits(p)
        sched.info["bound_from"] = "link capacity (best station's rate cap while in view; no energy or sharing)"
        sched.mip_gap = _gap(problem, sched)
        if sched.reason:
            sched.reason = sched.reason.replace(", no bound", ", bounded by the links' capacity").replace(
                _bound_words(None), "the links' capacity as bound (the solver had not finished its root relaxation)")
    return sched


#: Statuses of a solve stopped before it proved its plan optimal, and how a reason says so.
_STOPPED = {"time_limit": "time limit", "interrupted": "interrupted (Ctrl-C)"}


def _worth(problem: ScheduleProblem, plan: Schedule, robust_passes: int) -> float:
    """The figure a plan is compared by: its replayed utility, or with a pass-loss budget
    the utility it guarantees (:func:`swarmsched.program.robust.guaranteed_utility`)."""
    return guaranteed_utility(problem, plan, robust_passes) if robust_passes else simulate(problem, plan).utility


def _bound_words(bound_bits) -> str:
    return ("with the solver's bound" if bound_bits is not None else
            "no bound (the solver had not finished its root relaxation)")


def _keeps(problem: ScheduleProblem, plan: Schedule, perpetual: str, end_energy_j) -> bool:
    """``plan`` replays without a violation under the perpetuity rule ``perpetual`` and ends
    with at least ``end_energy_j``."""
    if not has_plan(plan):
        return False
    tr = simulate(problem, replace(plan, perpetual=perpetual))
    need = -np.inf if end_energy_j is None else np.asarray(end_energy_j, float)
    tol = energy_tol_j(tr.capacity_j)
    return not tr.violations and bool(np.all(tr.final_energy_j >= need - tol))


def _gap(problem: ScheduleProblem, plan: Schedule, robust_passes: int = 0) -> float | None:
    """Relative gap of a time-limited plan: (bound - replayed bits) / bound, where the bound is
    in downlinked bits (:func:`_bound_bits`); with a pass-loss budget the bound and the
    replay are of the guaranteed data."""
    if plan.bound_bits is None or plan.bound_bits <= 0:
        return None
    got = guaranteed_utility(problem, plan, robust_passes) if robust_passes else simulate(problem, plan).downlinked_bits
    return float(max(plan.bound_bits - got, 0.0) / plan.bound_bits)


def _out_of_time(start: Schedule, method: str, fidelity: str, seconds: float, why: str) -> Schedule:
    """The start plan (it keeps the perpetuity rule), returned when the time limit runs out
    before the solver starts; no plan (status ``error``) when the limit cut the start
    heuristic before it brought anything down."""
    cut = start.info.get("cut_at_step")
    if cut is not None and not np.any(start.bits):
        return start.copy_as(method, "error", reason=(
            f"time limit: {why} ({seconds:.1f} s), and the start heuristic was cut at step {cut} of "
            f"{start.duty.shape[1]} before it brought any data down: no plan (give a longer --time-limit)"),
            fidelity=fidelity, build_seconds=seconds, solve_seconds=0.0, bound_bits=None, mip_gap=None)
    return start.copy_as(method, "time_limit", reason=(
        f"time limit: {why} ({seconds:.1f} s); the start plan ({start.method}, perpetuity "
        f"{start.perpetual}), no bound"),
        fidelity=fidelity, build_seconds=seconds, solve_seconds=0.0, bound_bits=None, mip_gap=None)


# ---------------------------------------------------------------------- solving
def _solve_cvxpy(model: LinearModel, method: str, time_limit_s, mip_gap, verbose, bits_ub_mbit=1.0) -> HighsResult:
    """The model through cvxpy: Clarabel's settings ladder for conic, HiGHS otherwise.

    Clarabel's gap tolerances scale with the most the plan can downlink (1e-9 of it,
    within [1e-10, 1e-8] Mbit): a flat 1e-10 is out of reach in double precision on
    multi-day programs, the 1e-8 default leaves a one-step plan 1e-5 low."""
    import cvxpy as cp
    t0 = time.perf_counter()
    cm = to_cvxpy(model)
    prob = cm.problem
    if method != "conic":
        opts = {"mip_rel_gap": float(mip_gap)} if model.n_integer else {}
        attempts = (("HIGHS", "default", opts),)
    else:
        attempts = CONIC_ATTEMPTS
    tried, kept, status_text = [], None, None
    for i, (name, label, opts) in enumerate(attempts):
        if name == "SCS" and kept is not None:
            # a Clarabel point within its reduced tolerances is already nearer than SCS gets
            break
        opts = dict(opts)
        if name == "CLARABEL":
            tol = float(np.clip(1e-9 * bits_ub_mbit, 1e-10, 1e-8))
            opts.setdefault("tol_gap_abs", tol)
            opts.setdefault("tol_gap_rel", tol)
        if time_limit_s is not None:
            left = float(time_limit_s) - (time.perf_counter() - t0)
            if i and left <= 0:
                break
            opts["time_limit" if name != "SCS" else "time_limit_secs"] = max(left, 1e-3)
        elif name == "SCS":
            opts["time_limit_secs"] = SCS_DEFAULT_TIME_S
        ta = time.perf_counter()
        st = None
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                with _quiet_stdout(not verbose):
                    prob.solve(solver=name, verbose=verbose, ignore_dpp=True, canon_backend="SCIPY", **opts)
            st = prob.status
        except cp.error.SolverError:
            st = None
        tried.append({"solver": name, "settings": label, "cvxpy_status": st,
                      "seconds": round(time.perf_counter() - ta, 3)})
        status_text = st
        if st == "optimal":
            kept = None
            break
        if st in ("infeasible", "unbounded", "infeasible_or_unbounded"):
            break
        if st == "optimal_inaccurate" and name != "SCS" and kept is None:
            kept = (cm.value(), name)
    seconds = time.perf_counter() - t0
    if status_text == "optimal":
        xv = cm.value()
        res = HighsResult("optimal", xv, float(model.objective() @ xv), None, 0.0, seconds, tried[-1]["solver"])
    elif kept is not None:
        xv = kept[0]
        res = HighsResult("optimal", xv, float(model.objective() @ xv), None, 0.0, seconds, kept[1],
                          inaccurate=True)
    else:
        status = map_status(status_text)
        detail = ("no solver setting reached an optimum: " + ", ".join(
            f"{a['solver']} {a['settings']}: {a['cvxpy_status'] or 'solver error'}" for a in tried))
        if status == "optimal":   # an inaccurate first-order point is not a plan
            status = "error"
        res = HighsResult(status, None, float("nan"), None, None, seconds, detail)
    res.attempts = tried
    return res


def mip_start(model: LinearModel, ix: Index, start: Schedule | None) -> dict | None:
    """Integer values of a heuristic plan: the passes it uses at its rates and the
    satellite each shared station serves (HiGHS completes the continuous part)."""
    if start is None or not has_plan(start):
        return None
    out = {}
    tx = np.asarray(start.tx_time, float)
    if ix.y_vars is not None:
        yv = ix.y_vars
        y_s, y_g, y_k, y_pass, y_j = yv.satellite, yv.station, yv.radio, yv.pass_id, yv.rate_option
        passes = ix.p.link_passes
        used = np.array([tx[s, passes.start[i]:passes.stop[i], g, k].sum() > TX_USED_SHARE
                         for s, g, k, i in zip(y_s, y_g, y_k, y_pass)], bool)
        rates = ix.p.rates_bps
        rate_of = np.array([_pass_rate(ix, start, s, passes.start[i], passes.stop[i], g, k)
                            for s, g, k, i in zip(y_s, y_g, y_k, y_pass)])
        chosen = np.array([(rates[k][j] if rates[k] else np.nan) for k, j in zip(y_k, y_j)])
        match = np.where(np.isnan(chosen), True, np.isclose(rate_of, chosen, rtol=RATE_REL_TOL))
        out["y"] = (used & match).astype(float)
    if ix.u_piece is not None:
        ct = ix.contacts
        cells = ct.index(ix.p.n_steps, ix.p.n_stations)
        used_piece = np.zeros(len(ct), bool)
        s_, t_, g_ = np.nonzero(tx.sum(axis=-1) > TX_USED_SHARE)
        pc = cells[s_, t_, g_]
        used_piece[pc[pc >= 0]] = True
        out["u"] = used_piece[ix.u_piece].astype(float)
    if ix.v_vars is not None:
        v_s, v_t, v_g = ix.v_vars.satellite, ix.v_vars.step, ix.v_vars.station
        out["v"] = (tx[v_s, v_t, v_g, :].sum(axis=-1) > TX_USED_SHARE).astype(float)
    if model.blocks["x"].integer:
        duty = np.asarray(start.duty, float).reshape(-1)[ix.ax]
        if np.all(np.isclose(duty, np.round(duty))):
            out["x"] = np.round(duty)
    return out or None


def _pass_rate(ix, sched, s, a, b, g, k) -> float:
    """The rate [bit/s] a plan holds on a pass (bits over eta x transmit time)."""
    tx = sched.tx_time[s, a:b, g, k]
    bits = sched.bits[s, a:b, g, k]
    denom = float((tx * ix.p.eta[s, a:b, g]).sum()) * ix.p.step_s
    return float(bits.sum()) / denom if denom > 0 else 0.0


# ---------------------------------------------------------------------- reading back
def _decode(p: ScheduleProblem, model: LinearModel, ix: Index, xv: np.ndarray) -> dict:
    S, T, M, G, K = p.n_sat, p.n_steps, p.n_modes, p.n_stations, p.n_radios
    val = lambda name: np.clip(model.value(xv, name), 0.0, None)
    duty = np.zeros(S * T * M)
    duty[ix.ax] = np.clip(model.value(xv, "x"), 0.0, 1.0)
    duty = duty.reshape(S, T, M)
    tx = np.zeros((S, T, G, K))
    bits = np.zeros((S, T, G, K))
    tx_e = None
    if "w" in model.blocks:
        w = np.minimum(val("w"), ix.o_vis)
        idx = (ix.o_s, ix.o_t, ix.o_g, ix.o_k)
        np.add.at(tx, idx, w)
        if "b" in model.blocks:
            np.add.at(bits, idx, val("b") * MBIT)
            tx_e = np.zeros((S, T, G, K))
            np.add.at(tx_e, idx, val("en") * KJ)
        else:
            np.add.at(bits, idx, ix.bits_coef * w * MBIT)
    used = np.zeros((S, T, G, K), bool)
    if ix.y_vars is not None:
        yv = ix.y_vars
        on = model.value(xv, "y") > 0.5
        on &= ~yv.paid              # a pass set up before the horizon is not set up again
        used[yv.satellite[on], yv.first_step[on], yv.station[on], yv.radio[on]] = True
    if "z" in model.blocks:
        # a re-acquisition mid-pass: the set-up of each radio that transmits in the piece
        ct, zp = ix.contacts, ix.z_piece
        for j in np.flatnonzero(model.value(xv, "z") > 0.5):
            i = zp[j]
            s_, g_, a, b = ct.satellite[i], ct.station[i], ct.start[i], ct.stop[i]
            used[s_, a, g_, :] |= tx[s_, a:b, g_, :].sum(axis=0) > TX_USED_SHARE
    mode_proc = np.zeros(S * T * M)
    mode_col = np.zeros(S * T * M)
    if "pm" in model.blocks:
        mode_proc[ix.ax[ix.proc_x]] = val("pm") * MBIT
    if "cm" in model.blocks:
        mode_col[ix.ax[ix.col_x]] = val("cm") * MBIT
    mode_proc, mode_col = mode_proc.reshape(S, T, M), mode_col.reshape(S, T, M)
    return dict(duty=duty, tx_time=tx, bits=bits, tx_energy_j=tx_e, pass_used=used,
                mode_processed_bits=mode_proc, mode_collected_bits=mode_col,
                processed_bits=mode_proc.sum(axis=2), collected_bits=mode_col.sum(axis=2),
                initial_energy_j=model.value(xv, "E0") * KJ,
                initial_raw_bits=val("R0") * MBIT, initial_downlink_bits=val("D0") * MBIT)


def _schedule_from(p, model, ix, res: HighsResult, method, fidelity, perpetual, build_s, start) -> Schedule:
    info = {"solver": res.detail if res.detail in ("CLARABEL", "SCS", "HIGHS") else
            ("CLARABEL" if method == "conic" else "HIGHS"), "solver_status": res.detail,
            "n_variables": int(model.n), "n_constraints": model.n_rows, "n_binaries": model.n_integer,
            "objective_utility_mbit": None if res.x is None else float(res.objective)}
    if res.attempts:
        info["attempts"] = res.attempts
    if res.inaccurate:
        info["inaccurate"] = True   # the replay's violations say how much
    if method == "lp":
        # the relaxation of the MILP: a bound, replayed under its own rules (the judges skip
        # the set-up checks for it); it writes no commands
        info["relaxation"] = ("LP relaxation: continuous rates, no pass set-up energy or time, no minimum pass"
                              if p.has_pass_decisions or np.any(p.min_pass_s > 0) else
                              "LP relaxation (no discrete rates or pass overheads here: its value is the MILP's)")
    elif method == "conic" and (any(len(r) > 1 for r in p.rates_bps) or np.any(p.setup_energy_j > 0)
                                or np.any(p.setup_time_s > 0)):
        info["relaxation"] = "no pass set-up energy or time, continuous rates"
    common = dict(fidelity=fidelity, build_seconds=build_s, solve_seconds=res.seconds, info=info,
                  perpetual=perpetual)
    bound_bits = _bound_bits(res, model, ix)
    if res.x is None:
        if res.status in _STOPPED and start is not None and has_plan(start):
            keep = {k: v for k, v in common.items() if k != "perpetual"}   # the start keeps the rule
            kept = start.copy_as(method, res.status, reason=(
                f"{_STOPPED[res.status]} before the MILP improved on its start ({start.method}, perpetuity "
                f"{start.perpetual}): the start plan, {_bound_words(bound_bits)}"), **keep)
            kept.bound_bits = bound_bits
            return kept
        reason = res.detail or f"solver status {res.status}"
        if res.status == "infeasible":
            reason = (infeasibility_reason(p, None, perpetual=perpetual) or
                      "the solver reports infeasible but the energy budget check finds no cause "
                      "(numerical trouble?)")
        if res.status in _STOPPED:
            reason = f"{_STOPPED[res.status]} before a feasible plan; returning the do-nothing plan"
        sched = Schedule.idle(p, method, res.status, reason=reason, **common)
        sched.bound_bits = bound_bits
        return sched
    d = _decode(p, model, ix, res.x)
    objective_bits = float(d["bits"].sum())
    gap = res.gap if method == "milp" else 0.0
    if res.status == "interrupted":
        common["reason"] = ("interrupted (Ctrl-C): the best plan found so far"
                            + (f", MIP gap {gap:.2e}" if gap is not None else ""))
    return Schedule(method=method, status=res.status, link="shannon" if method == "conic" else "linear",
                    objective_bits=objective_bits, bound_bits=bound_bits if bound_bits is not None else objective_bits,
                    mip_gap=gap, **d, **common)


def _bound_bits(res: HighsResult, model: LinearModel, ix: Index) -> float | None:
    """The solver's bound on the objective, in downlinked-bit terms [bit] where the
    objective is downlinked bits only (unit downlink value, no other utility)."""
    if res.bound is None:
        return None
    return float(res.bound) * MBIT
