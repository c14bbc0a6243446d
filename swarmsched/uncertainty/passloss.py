"""Plans flown through lost passes: the guaranteed figures of a plan and the pass-loss
Monte Carlo.

A lost pass (:func:`swarmsched.program.robust.station_passes`) delivers nothing; the
plan is flown as made (the radio is keyed, so its energy is spent) and the data stays in
the downlink buffer.  :func:`lost_schedule` is the plan as flown through a loss pattern;
the judge (:func:`swarmsched.judge.simulate.simulate`) replays it, and every figure here
comes from that replay.

* :func:`guaranteed` replays a plan through every loss pattern of a budget (up to a cap;
  beyond it, the pattern that loses the most data and the patterns of the last passes)
  and reports the nominal and guaranteed data side by side;
* :func:`run_pass_loss` flies several plans through the same drawn loss patterns (run
  ``i`` draws from ``SeedSequence(seed).spawn(N)[i]``, as
  :func:`swarmsched.uncertainty.montecarlo.run_generators`), optionally re-planning the
  rest of the horizon after each loss from the replayed state.
"""
from __future__ import annotations

from dataclasses import replace
from itertools import combinations
from math import comb
from typing import Callable, Mapping

import numpy as np

from swarmsched.judge.simulate import simulate
from swarmsched.judge.status import has_plan
from swarmsched.problem.fidelity import at_fidelity
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule
from swarmsched.solvers.methods import HEURISTIC_METHODS
from swarmsched.solvers.methods import solve as solve_method
from swarmsched.program.families import PERPETUAL, PERPETUAL_LABELS
from swarmsched.program.robust import station_passes
from swarmsched.uncertainty.montecarlo import distribution_summary, run_generators

__all__ = ["lost_schedule", "guaranteed", "pass_loss_probability", "draw_losses", "fly",
           "run_pass_loss", "pass_loss_study", "window_ends", "ROBUST_PLANS", "MAX_PATTERNS", "PLAN_METRICS"]

#: Loss patterns replayed one by one by :func:`guaranteed` before it keeps to the worst few.
MAX_PATTERNS = 5000
#: Metrics per plan of :func:`run_pass_loss` (distribution of each over the runs).
PLAN_METRICS = ("downlinked_bits", "min_soc", "onboard_end_bits", "violations")


def lost_schedule(problem: ScheduleProblem, schedule: Schedule, lost) -> Schedule:
    """``schedule`` as flown when the passes ``lost`` ((P,) bool or pass numbers of
    :func:`station_passes`) deliver nothing: same modes, transmit time and set-ups."""
    passes = station_passes(at_fidelity(problem, schedule.fidelity))
    mask = np.zeros(len(passes), bool)
    mask[np.asarray(lost, dtype=np.int64)] = True
    gone = (passes.index >= 0) & mask[np.maximum(passes.index, 0)]          # (S, T, G)
    bits = np.where(gone[..., None], 0.0, np.asarray(schedule.bits, float))
    return replace(schedule, bits=bits)


def _replay(problem, schedule) -> dict:
    tr = simulate(problem, schedule)
    soc_low = float(np.min(tr.lowest_energy_j / tr.capacity_j[:, None])) if tr.lowest_energy_j.size else 1.0
    return {"downlinked_bits": float(tr.bits.sum()), "min_soc": min(float(tr.soc.min()), soc_low),
            "onboard_end_bits": float(tr.raw_bits[:, -1].sum() + tr.downlink_buffer_bits[:, -1].sum()),
            "violations": len(tr.violations), "kinds": sorted({v.kind for v in tr.violations}), "trace": tr}


def _pass_bits(problem, schedule) -> np.ndarray:
    """Replayed bits of each station pass (P,)."""
    p = at_fidelity(problem, schedule.fidelity)
    passes = station_passes(p)
    per = simulate(problem, schedule).bits.sum(axis=3)
    return np.array([per[s, a:b, g].sum() for s, g, a, b in
                     zip(passes.satellite, passes.station, passes.start, passes.stop)])


def _patterns(used: np.ndarray, bits: np.ndarray, budget: int, cap: int):
    """Loss patterns of at most ``budget`` used passes: all of them, or (over ``cap``) the
    worst for the data and, per satellite, the last passes (the fullest buffer)."""
    g = min(budget, used.size)
    total = sum(comb(used.size, k) for k in range(g + 1))
    if total <= cap:
        return [c for k in range(g + 1) for c in combinations(used.tolist(), k)], total, True
    worst = tuple(used[np.argsort(-bits[used], kind="stable")[:g]].tolist())
    return [(), worst, tuple(used[-g:].tolist())], total, False


def guaranteed(problem: ScheduleProblem, schedule: Schedule, budget: int, *, cap: int = MAX_PATTERNS) -> dict:
    """Nominal and guaranteed figures of ``schedule`` if any ``budget`` passes are lost.

    Returns ``budget``, ``nominal_bits``, ``guaranteed_bits`` (the least any pattern
    replayed delivers), ``worst_pattern`` (its passes: satellite, station, first step),
    ``patterns`` replayed of ``patterns_total``, ``exhaustive``, ``min_soc`` and
    ``max_onboard_end_bits`` over the patterns, ``violating_patterns`` and their
    violation kinds (a robust plan has none within its budget)."""
    bits = _pass_bits(problem, schedule)
    used = np.flatnonzero(bits > 0)
    pats, total, exhaustive = _patterns(used, bits, int(budget), cap)
    passes = station_passes(at_fidelity(problem, schedule.fidelity))
    worst, worst_bits, nominal, low_soc, most_onboard, bad, kinds = (), np.inf, None, np.inf, 0.0, 0, set()
    for pat in pats:
        r = _replay(problem, lost_schedule(problem, schedule, list(pat)) if pat else schedule)
        if not pat:
            nominal = r["downlinked_bits"]
        if r["downlinked_bits"] < worst_bits:
            worst, worst_bits = pat, r["downlinked_bits"]
        low_soc = min(low_soc, r["min_soc"])
        most_onboard = max(most_onboard, r["onboard_end_bits"])
        bad += r["violations"] > 0
        kinds.update(r["kinds"])
    return {"budget": int(budget), "nominal_bits": nominal, "guaranteed_bits": float(worst_bits),
            "worst_pattern": [{"satellite": int(passes.satellite[i]), "station": int(passes.station[i]),
                               "start_step": int(passes.start[i])} for i in worst],
            "patterns": len(pats), "patterns_total": int(total), "exhaustive": bool(exhaustive),
            "min_soc": float(low_soc), "max_onboard_end_bits": float(most_onboard),
            "violating_patterns": int(bad), "violation_kinds": sorted(kinds)}


def pass_loss_probability(problem: ScheduleProblem, loss=None, availability=None) -> np.ndarray:
    """(P,) probability that each station pass is lost: ``loss`` (one probability for
    every pass) or ``1 - availability`` of its station ((G,) or (P,) per pass)."""
    passes = station_passes(problem)
    if loss is not None:
        return np.full(len(passes), float(loss))
    if availability is None:
        return np.zeros(len(passes))
    a = np.asarray(availability, float)
    return 1.0 - (a if a.size == len(passes) and a.size != problem.n_stations else a[passes.station])


def draw_losses(probability: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """(P,) bool: which passes one run loses (one uniform draw per pass, in pass order)."""
    return rng.random(np.asarray(probability).size) < probability


def fly(problem: ScheduleProblem, schedule: Schedule, lost: np.ndarray,
        replan: Callable[[ScheduleProblem, int], Schedule] | None = None) -> dict:
    """Replay ``schedule`` through the loss pattern ``lost`` (P,) bool.

    With ``replan(window_problem, losses_so_far) -> Schedule``: after the last step of
    each lost pass the plan used, the rest of the horizon is planned again from the
    replayed state (the rolling horizon's way), and that plan is flown on."""
    flown = lost_schedule(problem, schedule, np.flatnonzero(lost))
    if replan is None:
        return _replay(problem, flown)
    p = at_fidelity(problem, schedule.fidelity)
    passes = station_passes(p)
    bits = _pass_bits(problem, schedule)
    hit = np.flatnonzero(lost & (bits > 0))
    T = p.n_steps
    for n, i in enumerate(hit[np.argsort(passes.stop[hit], kind="stable")], start=1):
        b = int(passes.stop[i])
        if b >= T:
            continue
        flown = _replan_from(problem, flown, b, replan, n, lost)
    return _replay(problem, flown)


def _replan_from(problem, flown: Schedule, b: int, replan, n_lost: int, lost) -> Schedule:
    """``flown`` with steps ``b..T`` planned again from the replayed state at ``b``."""
    tr = simulate(problem, flown)
    E0, R0, D0 = flown.start_state(at_fidelity(problem, flown.fidelity))
    sub = problem.window(b, problem.n_steps, battery_initial_j=tr.energy_j[:, b].copy(),
                         raw_initial_bits=tr.raw_bits[:, b].copy(),
                         downlink_initial_bits=tr.downlink_buffer_bits[:, b].copy(),
                         fix_initial_energy=True, fix_initial_buffers=True)
    new = replan(sub, n_lost, **window_ends(flown, E0, R0, D0))
    if new is None or not has_plan(new):
        return flown
    out = replace(flown, duty=flown.duty.copy(), tx_time=flown.tx_time.copy(), bits=flown.bits.copy(),
                  pass_used=np.asarray(flown.pass_used, bool).copy(),
                  mode_processed_bits=flown.slice_bits(problem, "processed").copy(),
                  mode_collected_bits=flown.slice_bits(problem, "collected").copy())
    for name in ("duty", "tx_time", "bits", "pass_used"):
        getattr(out, name)[:, b:] = getattr(new, name)
    out.mode_processed_bits[:, b:] = new.slice_bits(sub, "processed")
    out.mode_collected_bits[:, b:] = new.slice_bits(sub, "collected")
    # passes lost later are lost to the new plan too
    later = lost_schedule(problem, out, np.flatnonzero(lost))
    out.bits = later.bits
    out.processed_bits = out.mode_processed_bits.sum(axis=2)
    out.collected_bits = out.mode_collected_bits.sum(axis=2)
    return out


def window_ends(plan: Schedule, E0, R0, D0) -> dict:
    """The end conditions of a window re-planned to the horizon's end: the plan's
    perpetuity rule, held against the state the whole plan started from (``E0``, ``R0``,
    ``D0`` (S,) [J, bit]).  ``cyclic`` ends with at least its start energy and buffers,
    ``from-start`` with its start energy, ``sustain`` with the end energy the plan was
    made to (the lower of its start energy and the steady-state level); ``off`` with none."""
    rule = plan.perpetual
    if rule == "sustain":
        end = plan.end_energy_j if plan.end_energy_j is not None else E0
    else:
        end = E0 if rule in ("cyclic", "from-start") else None
    cyclic = rule == "cyclic"
    return {"end_energy_j": None if end is None else np.asarray(end, float).copy(),
            "end_raw_bits": R0 if cyclic else None, "end_downlink_bits": D0 if cyclic else None}


def run_pass_loss(problem: ScheduleProblem, plans: Mapping[str, Schedule], probability: np.ndarray, *,
                  runs: int, seed: int, replan: Mapping[str, Callable] | None = None) -> dict:
    """Fly each plan of ``plans`` through the same ``runs`` drawn loss patterns.

    Returns ``{"plans": {name: {metric: {mean, p5, p50, p95}, mean_bits, p5_bits,
    p50_bits, lowest_soc (over every run), onboard_end_mean_bits, fraction_clean (runs
    without a violation), violation_kinds}},
    "runs", "seed", "losses": {mean, p5, p50, p95} lost passes per run, "per_run":
    {name: [downlinked bits per run]}}``."""
    draws = [draw_losses(probability, rng) for rng in run_generators(seed, runs)]
    out, per_run = {}, {}
    for name, plan in plans.items():
        rows = [fly(problem, plan, lost, (replan or {}).get(name)) for lost in draws]
        summary = {k: distribution_summary([r[k] for r in rows]) for k in PLAN_METRICS}
        d = summary["downlinked_bits"]
        summary.update(mean_bits=d["mean"], p5_bits=d["p5"], p50_bits=d["p50"],
                       lowest_soc=float(min(r["min_soc"] for r in rows)),
                       onboard_end_mean_bits=summary["onboard_end_bits"]["mean"])
        summary["fraction_clean"] = float(np.mean([r["violations"] == 0 for r in rows]))
        summary["violation_kinds"] = sorted({k for r in rows for k in r["kinds"]})
        out[name] = summary
        per_run[name] = [r["downlinked_bits"] for r in rows]
    return {"plans": out, "runs": int(runs), "seed": int(seed),
            "losses": distribution_summary([float(d.sum()) for d in draws]), "per_run": per_run}


#: Plan names :func:`pass_loss_study` knows: a method of ``solve``, or ``robust`` (the
#: MILP with the pass-loss budget) and ``robust-lp``.
ROBUST_PLANS = {"robust": "milp", "robust-lp": "lp"}


def pass_loss_study(problem: ScheduleProblem, plans, probability: np.ndarray, *, budget: int, runs: int, seed: int,
                    replan: bool = False, solve: Callable | None = None, perpetual: str = "sustain") -> dict:
    """Make each plan of ``plans`` (names: a ``solve`` method or ``robust``) under the one
    perpetuity rule ``perpetual`` (:data:`swarmsched.program.families.PERPETUAL`), then
    fly them through the same drawn loss patterns (:func:`run_pass_loss`).

    ``solve(problem, method, **options) -> Schedule`` (default
    :func:`swarmsched.solvers.methods.solve`).  With ``replan`` the rest of the horizon
    is planned again after each loss, a robust plan with the budget less the losses
    seen, each window ending by its plan's rule (:func:`window_ends`).  Adds per plan
    its ``perpetual`` rule, ``guaranteed`` figures (:func:`guaranteed`) and ``nominal``
    replay; ``price`` compares each robust plan with the first nominal plan; the result
    names the rule (``perpetual``, ``perpetual_label``)."""
    solve = solve_method if solve is None else solve
    if perpetual not in PERPETUAL:
        raise ValueError(f"perpetual: got {perpetual!r}; expected one of {', '.join(PERPETUAL)}")
    made, again = {}, {}
    for name in plans:
        method = ROBUST_PLANS.get(name, name)
        g = int(budget) if name in ROBUST_PLANS else 0
        # a heuristic plans to its own rule (off), said in its row
        made[name] = solve(problem, method, perpetual=None if method in HEURISTIC_METHODS else perpetual,
                           **({"robust_passes": g} if g else {}))
        if replan:
            again[name] = _replanner(solve, method if method != "rolling" else "milp", g)
    out = run_pass_loss(problem, made, probability, runs=runs, seed=seed, replan=again if replan else None)
    for name, sched in made.items():
        out["plans"][name]["status"] = sched.status
        out["plans"][name]["perpetual"] = sched.perpetual
        out["plans"][name]["guaranteed"] = guaranteed(problem, sched, budget) if has_plan(sched) else None
    nominal = next((n for n in plans if n not in ROBUST_PLANS), None)
    out["price"] = {}
    if nominal is not None:
        base = out["plans"][nominal]
        for name in plans:
            if name in ROBUST_PLANS:
                r = out["plans"][name]
                # to the bit (1e-6 Mbit): the solvers' round-off is not a price
                out["price"][name] = {
                    "against": nominal,
                    "nominal_mbit_given_up": round((base["guaranteed"]["nominal_bits"]
                                                    - r["guaranteed"]["nominal_bits"]) / 1e6, 6) + 0.0,
                    "mean_mbit_given_up": round((base["mean_bits"] - r["mean_bits"]) / 1e6, 6) + 0.0,
                    "p5_mbit_gained": round((r["p5_bits"] - base["p5_bits"]) / 1e6, 6) + 0.0,
                    "mean_kept": round(r["mean_bits"] / base["mean_bits"], 6) if base["mean_bits"] > 0 else 1.0}
    out.update(budget=int(budget), replan=bool(replan), perpetual=perpetual, perpetual_label=PERPETUAL_LABELS[perpetual],
               pass_loss_mean=float(np.mean(probability)) if len(probability) else 0.0)
    return out


def _replanner(solve, method: str, budget: int):
    """``replan(window, losses_so_far, **ends)``: the window planned by ``method`` from
    its fixed start, with what is left of the budget."""
    def replan(sub, n_lost, **ends):
        g = max(budget - n_lost, 0)
        return solve(sub, method, perpetual="off", **({"robust_passes": g} if g else {}), **ends)
    return replan
