"""The pass-loss budget: plans that keep the most data if any ``G`` of their passes are lost.

A *pass* is a pass of :attr:`~swarmsched.problem.problem.ScheduleProblem.link_passes`
(:func:`station_passes`): the same passes the MILP keys and pays set-up for; a lost pass delivers nothing (weather, a station taken by
another mission, an antenna fault).  The plan is flown open loop: the satellite keys its
radio as planned (the transmit energy and any set-up energy are spent whether or not the
station answers), so the energy law and the battery floor are the nominal ones in every
loss pattern.  The data a lost pass should have carried stays in the downlink buffer,
so the buffer must have room for it.

With ``B_p`` the Mbit the plan sends in pass ``p`` times the utility a lost Mbit costs
(its downlink value less the ``onboard_value`` it keeps in the buffer), the data guaranteed
under a budget of ``G`` losses is (Bertsimas & Sim, "The price of robustness", Oper.
Res. 52(1), 2004, Sec. 2, with the budget over which passes fail)

    sum_p B_p - max { sum_p u_p B_p : 0 <= u_p <= 1, sum_p u_p <= G }.

The inner maximum is an LP whose dual is ``min G lam + sum_p pi_p`` subject to
``pi_p + lam >= B_p``, ``lam, pi >= 0`` (LP duality; the polytope has integral vertices,
so the fractional ``u`` lose exactly ``G`` whole passes).  Maximising the nominal utility
minus ``G lam + sum pi`` over the plan and the duals together keeps the program linear.

The guaranteed data alone does not value the bits of the passes the worst pattern loses:
once a pass is among the ``G`` largest, more data in it changes nothing, and the solver
may leave it out (a day with three data passes and ``G = 2`` guarantees the smallest
one; the other two are free to be anything above it).  A tie-breaker of
:data:`NOMINAL_WEIGHT` per nominal Mbit picks, among the plans with the best guarantee,
one that sends the most: a Mbit of guarantee is given up only for 1 / NOMINAL_WEIGHT
nominal Mbit.  The objective is never below the guaranteed utility, so the solver's
bound stays a bound on it.

The buffer: in loss pattern ``L`` the downlink buffer at the end of step ``t`` is the
nominal ``D_t`` plus the bits of the lost passes sent up to ``t``.  While a lost pass is
in view nothing leaves the buffer for it, so (for a pass that overlaps no other pass of
its satellite) the extra is largest at the pass's last step and stays at its full
``B_p`` after it; a pass that overlaps another counts in full from its first step (safe:
its partial sum is at most its total).  The passes that count at step ``t`` only grow
with ``t``, so the steps of a satellite split into segments with one set of counting
passes each, and one dual pair per segment bounds the worst ``G`` of that set:

    D_t + Z_k <= capacity,  Z_k >= G lam_k + sum_{p in C_k} pi_kp,  pi_kp + lam_k >= B_p  (t in segment k).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from swarmsched.judge.simulate import simulate
from swarmsched.problem.fidelity import at_fidelity
from swarmsched.problem.problem import ScheduleProblem

__all__ = ["station_passes", "pass_bits_matrix", "add_pass_loss_budget", "RobustRows", "counting_segments",
           "NOMINAL_WEIGHT", "guaranteed_utility", "loss_value"]

MBIT = 1e6
#: Weight of the nominal value-weighted Mbit beside the guaranteed ones (the tie-breaker
#: among plans with the same guarantee; see the module docstring).
NOMINAL_WEIGHT = 1e-3


def _csr(rows, cols, vals, shape):
    return sp.csr_matrix((np.broadcast_to(np.asarray(vals, float), np.shape(rows)),
                          (np.asarray(rows), np.asarray(cols))), shape=shape)


def station_passes(p: ScheduleProblem):
    """The passes a loss pattern draws from: :attr:`ScheduleProblem.link_passes`, the passes
    of the program and both judges (a visibility run that link support splits is two passes)."""
    return p.link_passes


def loss_value(p: ScheduleProblem) -> np.ndarray:
    """(S,) utility a lost Mbit costs: its downlink value less the ``onboard_value`` it
    still earns in the downlink buffer, where a lost pass leaves it."""
    return np.maximum(np.asarray(p.downlink_value, float) - np.asarray(p.onboard_value, float), 0.0)


def guaranteed_utility(problem: ScheduleProblem, schedule, budget: int) -> float:
    """The utility [bit] of ``schedule``'s replay less its ``budget`` most valuable passes (the
    bits they bring down times :func:`loss_value`): what the budget's objective guarantees, the
    figure a robust plan is compared by."""
    tr = simulate(problem, schedule)
    p = at_fidelity(problem, schedule.fidelity)
    passes = station_passes(p)
    per = tr.bits.sum(axis=3) * loss_value(p)[:, None, None]
    worth = np.array([per[s, a:b, g].sum() for s, g, a, b in
                      zip(passes.satellite, passes.station, passes.start, passes.stop)])
    g = min(max(int(budget), 0), worth.size)
    return float(tr.utility - (np.sort(worth)[::-1][:g].sum() if g else 0.0))


def _pass_of(passes, s, t, g) -> np.ndarray:
    """The pass of each (satellite, step, station) sample (-1: none)."""
    return passes.index[s, t, g]


@dataclass
class RobustRows:
    """What the budget added: the pass count, the budget and the segments per satellite."""

    n_passes: int
    budget: int
    n_segments: int


def pass_bits_matrix(m, ix, value=None) -> tuple[object, sp.csr_matrix, object]:
    """``(block, A (P, block.size), passes)``: Mbit of each pass as ``A @ block``, times
    ``value`` (S,) per satellite where given."""
    p = ix.p
    passes = station_passes(p)
    P = len(passes)
    pid = _pass_of(passes, ix.o_s, ix.o_t, ix.o_g)
    value = np.ones(ix.o_s.size) if value is None else np.asarray(value, float)[ix.o_s]
    if "b" in m.blocks:
        block, coef = m.blocks["b"], value
    else:
        block, coef = m.blocks["w"], ix.bits_coef * value
    keep = pid >= 0
    A = sp.csr_matrix((coef[keep], (pid[keep], np.flatnonzero(keep))), shape=(P, block.size))
    return block, A, passes


def counting_segments(passes, s: int, T: int) -> list[tuple[int, int, np.ndarray]]:
    """``[(first step, stop step, passes that count)]`` of satellite ``s``'s downlink buffer.

    A pass counts from its last step, or from its first where it overlaps another pass
    of the same satellite (see the module docstring)."""
    mine = np.flatnonzero(passes.satellite == s)
    if not mine.size:
        return []
    a, b = passes.start[mine], passes.stop[mine]
    overlaps = np.array([np.any((a < b[i]) & (b > a[i]) & (np.arange(mine.size) != i)) for i in range(mine.size)])
    since = np.where(overlaps, a, b - 1)
    order = np.argsort(since, kind="stable")
    events = np.unique(since)
    out = []
    for k, e in enumerate(events):
        stop = int(events[k + 1]) if k + 1 < events.size else T
        out.append((int(e), stop, mine[order][since[order] <= e]))
    return out


def _most_on_board_mbit(m, ix) -> np.ndarray:
    """(S,) the most the downlink buffer can ever hold [Mbit]: its largest start plus every
    bit that can flow in (a buffer at least this large always has room for lost data)."""
    p = ix.p
    S, T = p.n_sat, p.n_steps
    d0 = m.blocks["D0"]
    start = m.bounds()[1][d0.start:d0.start + d0.size]
    col_s = ix.x_s[ix.col_x]
    direct = p.collect_to_downlink[col_s]
    proc = np.zeros(S * T, bool)
    proc[ix.x_st[ix.proc_x]] = True
    return (start + np.bincount(col_s[direct], ix.col_ub[direct], minlength=S)
            + proc.reshape(S, T).sum(axis=1) * p.processing_bps * p.step_s / MBIT)


def add_pass_loss_budget(m, ix, budget: int) -> RobustRows:
    """The objective's guaranteed data and the buffer's room under ``budget`` lost passes."""
    if "w" not in m.blocks or budget <= 0:
        return RobustRows(0, int(budget), 0)
    block, A, passes = pass_bits_matrix(m, ix, loss_value(ix.p))
    P = len(passes)
    G = float(budget)
    lam = m.add_var("robust_lam", 1, 0.0, np.inf)
    pi = m.add_var("robust_pi", P, 0.0, np.inf)
    m.add_rows("robust_pass_loss", [(pi, sp.eye(P, format="csr")), (lam, _csr(np.arange(P), np.zeros(P, int), 1.0, (P, 1))),
                                    (block, -A)], lo=0.0)
    m.add_cost(lam, np.array([-G]))
    m.add_cost(pi, -np.ones(P))
    nominal = pass_bits_matrix(m, ix, ix.p.downlink_value)[1]
    m.add_cost(block, NOMINAL_WEIGHT * np.asarray(nominal.sum(axis=0)).ravel())
    n_seg = _add_buffer_room(m, ix, block, pass_bits_matrix(m, ix)[1], passes, G)
    return RobustRows(P, int(budget), n_seg)


def _add_buffer_room(m, ix, block, A, passes, G: float) -> int:
    """The downlink buffer's room for the worst ``G`` lost passes, per counting segment."""
    p = ix.p
    T = p.n_steps
    D = m.blocks["D"]
    cap = np.asarray(p.downlink_capacity_bits, float)
    segs = []
    for s in np.flatnonzero(cap / MBIT < _most_on_board_mbit(m, ix)):
        segs += [(int(s), a, b, c) for a, b, c in counting_segments(passes, int(s), T)]
    if not segs:
        return 0
    n_dual = sum(c.size for *_, c in segs)
    lam = m.add_var("robust_buffer_lam", len(segs), 0.0, np.inf)
    pi = m.add_var("robust_buffer_pi", n_dual, 0.0, np.inf)
    seg_of = np.concatenate([np.full(c.size, k) for k, (*_, c) in enumerate(segs)])
    pass_of = np.concatenate([c for *_, c in segs])
    m.add_rows("robust_buffer_dual", [(pi, sp.eye(n_dual, format="csr")),
                                      (lam, _csr(np.arange(n_dual), seg_of, 1.0, (n_dual, len(segs)))),
                                      (block, -A[pass_of])], lo=0.0)
    # Z_k = G lam_k + sum_p pi_kp: one column per segment keeps the room rows two entries long
    Z = m.add_var("robust_buffer_worst", len(segs), 0.0, np.inf)
    pick_pi = sp.csr_matrix((np.ones(n_dual), (seg_of, np.arange(n_dual))), shape=(len(segs), n_dual))
    m.add_rows("robust_buffer_worst", [(Z, sp.eye(len(segs), format="csr")), (lam, -G * sp.eye(len(segs), format="csr")),
                                       (pi, -pick_pi)], lo=0.0)
    rows_t = np.concatenate([s * T + np.arange(a, b) for s, a, b, _ in segs])
    rows_k = np.concatenate([np.full(b - a, k) for k, (_, a, b, _) in enumerate(segs)])
    n = rows_t.size
    m.add_rows("robust_buffer_room", [(D, _csr(np.arange(n), rows_t, 1.0, (n, D.size))),
                                      (Z, _csr(np.arange(n), rows_k, 1.0, (n, len(segs))))],
               hi=cap[rows_t // T] / MBIT)
    return len(segs)
