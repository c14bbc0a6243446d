"""The selection MILP: which candidate stations and providers to contract, on top of the
plan program (docs/network.md).

:func:`select_network` builds the scheduling program of the problem with every station,
owned and candidate (:func:`swarmsched.program.families.build_program`: energy, buffers,
discrete rates, set-up, exclusivity), and adds

* ``o`` one binary per candidate (all its antennas), ``q`` per provider, ``l`` per
  (candidate, satellite) that can meet (its licence);
* ``network_licence``: a candidate's transmit shares ``w <= visible * l``;
  ``network_open``: ``l <= o``; ``network_provider``: ``o <= q``; ``network_pass_open``
  and ``network_owner_open``: a candidate's pass and owner binaries ``y, v <= o``;
* the cost [USD] over the period (:mod:`swarmsched.network.costs`): integration on ``q``,
  set-up and monthly on ``o``, per satellite on ``l``, per pass on the pass binaries ``y``,
  per minute on ``w``; ``network_budget``: cost <= budget;
* ``network_min_data``: data over the period (the horizon's, scaled) >= ``--min-data``;
* caps (``network_max_stations``, ``network_max_providers``, per provider) and required
  stations and providers (lower bounds of 1);
* the objective: ``max-data`` the plan's utility (less 1e-3 Mbit per all-in network cost, a
  tie-breaker toward the cheaper of equal networks); ``min-cost`` the cost; ``min-gap`` the
  longest time without a contact [h] (:func:`add_gap`), less the same tie-breaker.

HiGHS starts from the greedy plan on the owned and required stations (a MIP start), so a
selection stopped at its time limit has a network and a gap against the full problem's bound.
Before the branch and bound (:func:`_solve`): the relaxation's bound by interior point (a
Lagrangian bound, valid on the full problem) and a second start from the relaxation rounded;
a start within the gap of that bound is optimal at that gap without the MILP's root.

Scaled units: data in Mbit (the program's), cost in kUSD where it is the objective.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from swarmsched.network.catalogue import Candidate, antenna_name
from swarmsched.network.costs import Costs, period_factors
from swarmsched.problem.fidelity import at_fidelity, is_exclusive
from swarmsched.problem.infeasibility import infeasibility_reason
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.heuristics.greedy import greedy_keeping
from swarmsched.program.families import MBIT, Index, build_program
from swarmsched.program.model import HighsResult, LinearModel, fixed_integers, relaxation_bound, solve_highs
from swarmsched.solvers.optimal import mip_start

__all__ = ["NetworkOptions", "Selection", "OBJECTIVES", "select_network", "station_candidates", "add_gap",
           "shut_others", "COST_ITEMS", "TIE_BREAK_MBIT"]

#: Share of the selection's time limit the greedy plan of its MIP start may take.
START_SHARE = 0.1
#: What a network design optimises.
OBJECTIVES = ("max-data", "min-cost", "min-gap")
#: The parts of a network's cost, in the order they are reported.
COST_ITEMS = ("integration_usd", "setup_usd", "monthly_usd", "per_satellite_usd", "per_pass_usd", "per_minute_usd")
#: Weight [Mbit] of the whole all-in network's cost in the max-data and min-gap objectives:
#: among networks with the same data (gap), the cheaper; never worth a bit.
TIE_BREAK_MBIT = 1e-3


@dataclass(frozen=True)
class NetworkOptions:
    """One network design's options.

    ``budget_usd`` None: no budget; ``min_data_bits`` over the period (None: none);
    ``period_s`` the contract period the costs and data are counted over; ``perpetual`` the
    plan's end rule (``from-start``, ``cyclic`` or ``off``: the selection and the flown plan
    keep the same one); ``time_limit_s`` and ``mip_gap`` of the selection MILP (the time
    limit includes the greedy plan of its MIP start); ``mip_start`` False: no MIP start."""

    objective: str = "max-data"
    budget_usd: float | None = None
    min_data_bits: float | None = None
    period_s: float = 30 * 86400.0
    fidelity: str = "topological"
    perpetual: str = "from-start"
    time_limit_s: float | None = None
    mip_gap: float = 1e-4
    mip_start: bool = True


@dataclass
class Selection:
    """The chosen network: candidate indices, providers, the solver's status, bound and gap.

    ``bound`` is in the objective's unit: bits of utility (max-data), USD (min-cost, a lower
    bound) or hours (min-gap, a lower bound); ``planned_cost_usd`` the cost the MILP's own
    plan carries; ``bound_bits`` the bound on the downlinked bits where the utility is the
    downlinked data alone (no science or on-board value), else None."""

    status: str
    chosen: list = field(default_factory=list)
    providers: list = field(default_factory=list)
    bound: float | None = None
    mip_gap: float | None = None
    objective: float | None = None
    planned_cost_usd: float | None = None
    planned_bits: float | None = None
    bound_bits: float | None = None
    seconds: float = 0.0
    n_binaries: int = 0
    reason: str = ""
    fallback: bool = False      # no incumbent when the solver stopped: the owned (and required) stations


def station_candidates(station_names, candidates: list[Candidate]) -> np.ndarray:
    """(G,) int: the candidate each station (or antenna) belongs to, -1 for an owned one."""
    of = {}
    for i, c in enumerate(candidates):
        of[c.name] = i
        for j in range(2, c.antennas + 1):
            of[antenna_name(c.name, j)] = i
    return np.array([of.get(n, -1) for n in station_names], int)


def shut_others(problem: ScheduleProblem, candidates: list[Candidate], chosen) -> ScheduleProblem:
    """The problem with every candidate station not in ``chosen`` out of view."""
    cand_of = station_candidates(problem.station_names, candidates)
    keep = {i for i, c in enumerate(candidates) if c.name in set(chosen)}
    shut = np.array([c >= 0 and c not in keep for c in cand_of], bool)
    vis = problem.visible.copy()
    vis[:, :, shut] = 0.0
    return problem.copy(visible=vis)


def _csr(rows, cols, vals, shape):
    return sp.csr_matrix((np.broadcast_to(np.asarray(vals, float), np.shape(rows)),
                          (np.asarray(rows), np.asarray(cols))), shape=shape)


@dataclass
class _Vars:
    """The network blocks and the cost terms [(block, USD per unit, item)]."""

    o: object
    q: object
    l: object
    terms: list
    l_cand: np.ndarray       # the candidate of each licence binary
    c_prov: np.ndarray       # the provider of each candidate


def _add_network(m: LinearModel, ix: Index, cand_of: np.ndarray, candidates, costs: Costs, opts) -> _Vars:
    """Station, provider and licence binaries with their rows, and the cost terms."""
    p = ix.p
    n_c, S = len(candidates), p.n_sat
    opt_c = cand_of[ix.o_g] if ix.o_g.size else np.zeros(0, int)
    on_cand = np.flatnonzero(opt_c >= 0)
    seen = np.zeros(n_c, bool)
    seen[opt_c[on_cand]] = True
    req = np.array([c.name in costs.require_stations for c in candidates], bool)
    o = m.add_var("o", n_c, np.where(req, 1.0, 0.0), np.where(seen | req, 1.0, 0.0), integer=True)
    prov = {name: j for j, name in enumerate(costs.providers)}
    c_prov = np.array([prov[c.provider] for c in candidates], int)
    p_req = np.array([name in costs.require_providers for name in costs.providers], bool)
    q = m.add_var("q", len(prov), np.where(p_req, 1.0, 0.0), 1.0, integer=True)
    pair = opt_c[on_cand] * S + ix.o_s[on_cand]
    keys, inv = np.unique(pair, return_inverse=True)
    l = m.add_var("l", keys.size, 0.0, 1.0, integer=True)
    if on_cand.size:
        m.add_rows("network_licence", [(m.blocks["w"], _csr(np.arange(on_cand.size), on_cand, 1.0, (on_cand.size, ix.o_s.size))),
                                       (l, -_csr(np.arange(on_cand.size), inv, ix.o_vis[on_cand], (on_cand.size, keys.size)))], hi=0.0)
        m.add_rows("network_open", [(l, sp.identity(keys.size, format="csr")),
                                    (o, -_csr(np.arange(keys.size), keys // S, 1.0, (keys.size, n_c)))], hi=0.0)
    m.add_rows("network_provider", [(o, sp.identity(n_c, format="csr")), (q, -_csr(np.arange(n_c), c_prov, 1.0, (n_c, q.size)))], hi=0.0)
    _link_binaries(m, ix, cand_of, o)
    fee = lambda key: np.array([f[key] for f in costs.fees])
    months, usage = period_factors(opts.period_s, p.horizon_s)
    terms = [(q, np.array([costs.integration_usd.get(n, 0.0) for n in costs.providers]), "integration_usd"),
             (o, fee("setup_usd"), "setup_usd"), (o, fee("monthly_usd") * months, "monthly_usd"),
             (l, fee("per_satellite_usd")[keys // S], "per_satellite_usd")]
    w_cost = np.zeros(ix.o_s.size)
    w_cost[on_cand] = fee("per_minute_usd")[opt_c[on_cand]] * usage * p.step_s / 60.0
    terms.append((m.blocks.get("w"), w_cost, "per_minute_usd"))
    if ix.y_vars is not None:
        yc = cand_of[ix.y_vars.station]
        terms.append((m.blocks["y"], np.where(yc >= 0, fee("per_pass_usd")[np.maximum(yc, 0)], 0.0) * usage, "per_pass_usd"))
    _add_caps(m, o, q, c_prov, candidates, costs)
    return _Vars(o=o, q=q, l=l, terms=[t for t in terms if t[0] is not None and t[0].size], l_cand=keys // S,
                 c_prov=c_prov)


def _link_binaries(m: LinearModel, ix: Index, cand_of: np.ndarray, o) -> None:
    """``network_pass_open`` ``y <= o`` and ``network_owner_open`` ``v <= o``: a candidate's
    pass and owner binaries only where it is contracted (implied through ``w``, but the
    relaxation is tighter with the binaries linked directly)."""
    for row, name, found in (("network_pass_open", "y", ix.y_vars), ("network_owner_open", "v", ix.v_vars)):
        if found is None or name not in m.blocks:
            continue
        c = cand_of[found.station]
        sel = np.flatnonzero(c >= 0)
        if sel.size:
            b = m.blocks[name]
            n = np.arange(sel.size)
            m.add_rows(row, [(b, _csr(n, sel, 1.0, (sel.size, b.size))), (o, -_csr(n, c[sel], 1.0, (sel.size, o.size)))],
                       hi=0.0)


def _network_start(problem: ScheduleProblem, m: LinearModel, ix: Index, v: _Vars, candidates, costs: Costs,
                   opts, names) -> dict | None:
    """A MIP start on the network of the owned stations and the candidates ``names``: the
    greedy plan through it, its pass choices as the plan's binaries, those candidates with
    the required providers and their own open, a licence for every satellite the plan sends
    through one (:func:`_owned_start`: the required stations alone)."""
    deadline = None if opts.time_limit_s is None else time.perf_counter() + START_SHARE * float(opts.time_limit_s)
    network = shut_others(problem, candidates, names)
    plan = greedy_keeping(network, fidelity=opts.fidelity, perpetual=opts.perpetual, deadline=deadline)
    start = mip_start(m, ix, plan) or {}
    names = set(names)
    open_ = np.array([c.name in names for c in candidates], float)
    start["o"] = open_
    start["l"] = open_[v.l_cand]
    q = np.array([name in costs.require_providers for name in costs.providers], float)
    q[v.c_prov[open_ > 0]] = 1.0
    start["q"] = q
    return start


def _owned_start(problem: ScheduleProblem, m: LinearModel, ix: Index, v: _Vars, candidates, costs: Costs,
                 opts) -> dict | None:
    """The MIP start on the network that needs no decision: the owned and required stations,
    every other candidate closed."""
    return _network_start(problem, m, ix, v, candidates, costs, opts, list(costs.require_stations))


def _add_caps(m: LinearModel, o, q, c_prov, candidates, costs: Costs) -> None:
    if costs.max_stations is not None:
        m.add_rows("network_max_stations", [(o, np.ones((1, o.size)))], hi=float(costs.max_stations))
    if costs.max_providers is not None:
        m.add_rows("network_max_providers", [(q, np.ones((1, q.size)))], hi=float(costs.max_providers))
    for j, name in enumerate(costs.providers):
        cap = costs.provider_max.get(name)
        if cap is not None:
            m.add_rows(f"network_provider_cap_{j}", [(o, (c_prov == j).astype(float)[None, :])], hi=float(cap))


def add_gap(m: LinearModel, ix: Index, o, cand_of: np.ndarray):
    """The longest time without a contact [h], over every satellite: ``G >= r[s, t]`` where
    ``r`` is the time since the last step with a contact (a station of the network in view
    whose link can carry data), ``r[s, t] >= r[s, t-1] + dt - M a[s, t]``, and the contact
    indicator ``a[s, t] <= sum of the open candidates in view`` (1 where an owned station is).
    The horizon's edges count: the time before the first and after the last contact is a gap."""
    p = ix.p
    S, T, ST = p.n_sat, p.n_steps, p.n_sat * p.n_steps
    cover = ix.support.any(axis=3)                                    # (S, T, G)
    owned = cover[:, :, cand_of < 0].any(axis=2).ravel()
    cand_cols = np.flatnonzero(cand_of >= 0)
    s_, t_, gi = np.nonzero(cover[:, :, cand_cols])
    cell = s_ * T + t_
    reach = np.zeros(ST, bool)
    reach[cell] = True
    a = m.add_var("gap_contact", ST, np.where(owned, 1.0, 0.0), np.where(owned | reach, 1.0, 0.0))
    rows = np.flatnonzero(reach & ~owned)
    if rows.size:
        row_of = np.full(ST, -1)
        row_of[rows] = np.arange(rows.size)
        keep = row_of[cell] >= 0
        m.add_rows("gap_contact_open", [(a, _csr(np.arange(rows.size), rows, 1.0, (rows.size, ST))),
                                        (o, -_csr(row_of[cell[keep]], cand_of[cand_cols[gi[keep]]], 1.0, (rows.size, o.size)))],
                   hi=0.0)
    dt_h = p.step_s / 3600.0
    big = p.horizon_s / 3600.0 + dt_h
    r = m.add_var("gap_run", ST, 0.0, big)
    first = (np.arange(ST) % T) == 0
    prev = sp.diags([np.where(first[1:], 0.0, 1.0)], [-1], shape=(ST, ST), format="csr")
    m.add_rows("gap_run_step", [(r, sp.identity(ST, format="csr") - prev), (a, sp.identity(ST, format="csr") * big)], lo=dt_h)
    g = m.add_var("gap_max", 1, 0.0, big)
    m.add_rows("gap_longest", [(g, np.ones((ST, 1))), (r, -sp.identity(ST, format="csr"))], lo=0.0)
    return g


def _cost_rows(terms):
    return [(b, np.asarray(c, float)[None, :]) for b, c, _ in terms]



def _limits(opts: NetworkOptions, costs: Costs) -> list[str]:
    """The budget, data floor, caps and requirements a network must meet, for a reason."""
    out = [f"budget {opts.budget_usd:g} USD" if opts.budget_usd is not None else "",
           f"min data {opts.min_data_bits / 1e6:g} Mbit over the period" if opts.min_data_bits is not None else "",
           f"max_stations {costs.max_stations}" if costs.max_stations is not None else "",
           f"max_providers {costs.max_providers}" if costs.max_providers is not None else "",
           ", ".join(f"{p} max_stations {n}" for p, n in costs.provider_max.items()),
           "require " + ", ".join(costs.require_stations + costs.require_providers)
           if costs.require_stations or costs.require_providers else ""]
    return [x for x in out if x] or ["the orbit brings no usable pass over a candidate"]

def select_network(problem: ScheduleProblem, candidates: list[Candidate], costs: Costs,
                   opts: NetworkOptions) -> Selection:
    """The network that ``opts.objective`` prefers, within the budget and caps, for the
    problem with every station (owned and candidate; antennas as stations of their own)."""
    p = at_fidelity(problem, opts.fidelity)
    cand_of = station_candidates(p.station_names, candidates)
    m, ix = build_program(p, "milp", exclusive=is_exclusive(opts.fidelity), perpetual=opts.perpetual)
    if "w" not in m.blocks:
        return Selection(status="infeasible", reason="no station, owned or candidate, can receive the spacecraft "
                         "over the horizon")
    v = _add_network(m, ix, cand_of, candidates, costs, opts)
    all_in = float(sum(np.sum(np.clip(c, 0.0, None)) for _, c, _ in v.terms))   # every variable is <= 1
    if opts.budget_usd is not None:
        m.add_rows("network_budget", _cost_rows(v.terms), hi=float(opts.budget_usd))
    w = m.blocks["w"]
    _, usage = period_factors(opts.period_s, p.horizon_s)
    if opts.min_data_bits is not None:
        m.add_rows("network_min_data", [(w, (ix.bits_coef * usage)[None, :])], lo=float(opts.min_data_bits) / MBIT)
    eps = TIE_BREAK_MBIT / max(all_in, 1.0)
    if opts.objective == "min-cost":
        m.cost = {}
        for b, c, _ in v.terms:
            m.add_cost(b, -np.asarray(c) / 1e3)
    elif opts.objective == "min-gap":
        m.cost = {}
        m.add_cost(add_gap(m, ix, v.o, cand_of), -1.0)
    if opts.objective != "min-cost":
        for b, c, _ in v.terms:
            m.add_cost(b, -eps * np.asarray(c))
    t0 = time.perf_counter()
    start = _owned_start(problem, m, ix, v, candidates, costs, opts) if opts.mip_start else None
    names = lambda o: sorted(set(costs.require_stations) | {c.name for c, on in zip(candidates, o) if on})
    res = _solve(m, start, opts, t0, lambda o: _network_start(problem, m, ix, v, candidates, costs, opts, names(o)))
    res.seconds = time.perf_counter() - t0          # the start's greedy plan included
    return _read(m, ix, v, res, candidates, costs, opts, eps)


def _left_s(opts, t0: float) -> float | None:
    return None if opts.time_limit_s is None else max(float(opts.time_limit_s) - (time.perf_counter() - t0), 1e-3)


def _gap(bound: float, objective: float) -> float:
    """HiGHS's relative gap of a maximisation: (bound - incumbent) / |incumbent|."""
    return max(bound - objective, 0.0) / max(abs(objective), 1e-9)


def _complete(m: LinearModel, start: dict | None, opts, t0: float) -> tuple[HighsResult, dict] | None:
    """A MIP start's completion: one LP with its integers fixed; None if it is not feasible."""
    fixed = None if start is None else fixed_integers(m, start)
    done = None if fixed is None else solve_highs(fixed, time_limit_s=_left_s(opts, t0))
    return (done, start) if done is not None and done.status == "optimal" and done.x is not None else None


def _solve(m: LinearModel, start: dict | None, opts, t0: float, start_on) -> HighsResult:
    """The selection MILP, its bound certified first where that is cheaper.

    With a MIP start: the start's completion (one LP, its integers fixed) and the bound of the
    relaxation (:func:`~swarmsched.program.model.relaxation_bound`, interior point without
    crossover: on a week of steps it finishes where HiGHS's dual simplex root does not); the
    relaxation rounded (the candidates it opens at least half, ``start_on(o)``) is a second
    start, completed the same way.  The better start within ``opts.mip_gap`` of the bound is
    optimal at that gap (the bound is on the full problem, every candidate); else HiGHS's
    branch and bound from it, and its bound is the lower of its own and the relaxation's
    (both valid)."""
    best, relaxed = None, None
    if start is not None:
        best = _complete(m, start, opts, t0)
        relaxed = relaxation_bound(m, time_limit_s=_left_s(opts, t0)) if best is not None else None
    if relaxed is not None:
        o = m.value(relaxed.x, "o") >= 0.5
        if np.any(o & (start["o"] < 0.5)):
            other = _complete(m, start_on(o), opts, t0)
            if other is not None and other[0].objective > best[0].objective:
                best = other
        if _gap(relaxed.bound, best[0].objective) <= opts.mip_gap:
            done = best[0]
            return HighsResult(status="optimal", x=done.x, objective=done.objective, bound=relaxed.bound,
                               gap=_gap(relaxed.bound, done.objective), seconds=0.0,
                               detail="a start within the gap of the relaxation's bound")
    res = solve_highs(m, time_limit_s=_left_s(opts, t0), mip_gap=opts.mip_gap,
                      start=start if best is None else best[1])
    if res.x is None and res.status in ("time_limit", "interrupted") and best is not None:
        res.x, res.objective = best[0].x, best[0].objective     # stopped before it took the start: the start
    if relaxed is not None and (res.bound is None or relaxed.bound < res.bound):
        res.bound = relaxed.bound
        res.gap = None if res.x is None else _gap(relaxed.bound, res.objective)
    return res


def _read(m, ix, v: _Vars, res, candidates, costs: Costs, opts, eps) -> Selection:
    out = Selection(status=res.status, seconds=res.seconds, n_binaries=m.n_integer, reason=res.detail)
    scale = {"max-data": MBIT, "min-cost": -1e3, "min-gap": -1.0}[opts.objective]
    if res.bound is not None:
        out.bound = float(res.bound) * scale
        pure = not (np.any(ix.p.collect_value > 0) or np.any(ix.p.onboard_value > 0)
                    or np.any(ix.p.onboard_raw_value > 0) or np.any(ix.p.downlink_value != 1.0))
        if opts.objective == "max-data" and pure:   # the utility is the downlinked data alone
            # the tie-breaker takes at most TIE_BREAK_MBIT off the objective: add it back for a bound on data
            out.bound_bits = out.bound + TIE_BREAK_MBIT * MBIT
    if res.x is None and res.status in ("time_limit", "interrupted"):
        # no incumbent yet: the network that needs no decision, the owned and required stations
        out.chosen = [c.name for c in candidates if c.name in costs.require_stations]
        out.providers = list(dict.fromkeys(c.provider for c in candidates if c.name in out.chosen))
        out.fallback = True
        out.reason = ("stopped before the MILP found a network: the owned and required stations only"
                      + ("" if out.bound is None else ", with the solver's bound"))
        return out
    if res.x is None:
        energy = infeasibility_reason(ix.p, None, perpetual=opts.perpetual) if res.status == "infeasible" else None
        if energy is not None:
            out.reason = f"no plan with any network: {energy}"
        elif res.status == "infeasible":
            out.reason = "no network within the budget, caps and requirements meets them (" + "; ".join(
                _limits(opts, costs)) + ")"
        return out
    x = res.x
    chosen = np.flatnonzero(m.value(x, "o") > 0.5)
    out.chosen = [candidates[i].name for i in chosen]
    out.providers = list(dict.fromkeys(candidates[i].provider for i in chosen))
    out.mip_gap = res.gap
    out.planned_cost_usd = float(sum(np.dot(c, m.value(x, b.name)) for b, c, _ in v.terms))
    out.planned_bits = float(np.dot(ix.bits_coef, m.value(x, "w"))) * MBIT
    out.objective = float(res.objective) * scale
    return out
