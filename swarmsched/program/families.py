"""The scheduling program (docs/architecture.md, the scheduling program): one builder
per constraint family over a shared index of the supports.

:func:`build_program` returns a :class:`~swarmsched.program.model.LinearModel` (plus the
exponential cones of the Shannon link for ``conic``) and the :class:`Index` needed to
read a :class:`~swarmsched.problem.schedule.Schedule` back.  Every family is vectorised
over time (sparse matrices, no Python loop per step).

Scaled units (solver conditioning): data in Mbit, energy in kJ; duty cycles and
transmit time shares are fractions of a step.

Variables (on their supports only):

* ``x`` duty of each useful allowed (s, t, m); ``sum_m x = 1`` per (s, t);
* ``w`` transmit share of each (s, t, g, k, rate option) where the link closes,
  ``0 <= w <= visible``; Mbit = eta * rate * dt * w (seed 002 Eq. 9);
* ``pm``, ``cm`` Mbit processed / collected in each slice (s, t, m) that can;
* ``E`` battery kJ at step ends, ``E0`` at the start; ``R``, ``D`` raw and downlink
  buffers (Mbit) at step ends, ``R0``, ``D0`` at the start;
* ``c``, ``d`` the stored change of a slice whose sign depends on the decisions
  (a sunlit slice that processes) and its consuming part;
* MILP: ``y`` a pass used at a rate, ``v`` which satellite a shared station serves;
* conic: ``en`` transmit energy (kJ) and ``b`` Mbit per link option.

The energy law (:mod:`swarmsched.power.battery`) in linear form: each slice's net
energy ``n`` changes the stored energy by ``min(eta_c n, n / eta_d)`` - exact where the
sign of ``n`` is known, a hypograph variable ``c`` where it is not;
``E[t+1] <= E[t] + sum of slices`` (curtailment is free) and
``E[t] + consuming slices >= E_min`` (the floor inside the step).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from swarmsched.problem.problem import ScheduleProblem, link_support
from swarmsched.problem.contacts import Contacts, find_contacts
from swarmsched.program.model import ExpCone, LinearModel
from swarmsched.program.robust import RobustRows, add_pass_loss_budget

__all__ = ["build_program", "Index", "PassVars", "OwnerVars", "PERPETUAL", "PERPETUAL_LABELS", "EXCLUSIVITY",
           "END_ENERGY_WEIGHT", "MBIT", "KJ", "useful_modes"]

MBIT = 1e6
KJ = 1e3
#: Total weight [Mbit of utility] of the end-energy tie-breaker: 1e-7 Mbit = 0.1 bit,
#: so it never outweighs a bit; it only breaks ties toward plans that keep energy.
END_ENERGY_WEIGHT = 1e-7
#: Perpetuity rules (seed 002 Eq. 12).  ``sustain`` (the default of ``solve``): start
#: where the spacecraft is (the problem's start energy and buffers) and end with at
#: least the lower of the start energy and the steady-state level (the start energy of
#: the ``cyclic`` optimum); the solvers pass it to the program as ``off`` with that end
#: energy.  ``cyclic`` (the steady state): the start energy and buffers are decisions
#: (unless the problem fixes them) and the horizon ends with at least them;
#: ``from-start``: start as given, end energy >= start; ``off``: no end condition.
PERPETUAL = ("sustain", "cyclic", "from-start", "off")
#: What each rule is called in tables and reports.
PERPETUAL_LABELS = {"sustain": "from the spacecraft's state, ends sustainably", "cyclic": "steady state",
                    "from-start": "from the spacecraft's state, ends with its start energy", "off": "no end condition"}
#: How station exclusivity is written.  ``step``: one row per shared (step, station) and,
#: in the MILP, an owner binary per satellite in each (hand-over at any step end);
#: ``contact``: one use binary per piece of a contact and one row per clique of
#: overlapping pieces (:mod:`swarmsched.problem.contacts`; hand-over where a pass starts
#: or stops, with the radio's set-up at a re-acquisition).
EXCLUSIVITY = ("step", "contact")


def _csr(rows, cols, vals, shape):
    return sp.csr_matrix((np.broadcast_to(np.asarray(vals, float), np.shape(rows)),
                          (np.asarray(rows), np.asarray(cols))), shape=shape)


def _eye(n, vals=1.0):
    return sp.diags(np.broadcast_to(np.asarray(vals, float), (n,)), format="csr")


@dataclass(frozen=True)
class PassVars:
    """The MILP's pass binaries ``y``, one per (pass, radio, rate option), in column order.

    ``satellite, first_step, station, radio`` (n,) int; ``pass_id`` (n,) the pass in
    :attr:`ScheduleProblem.link_passes`; ``rate_option`` (n,) the index into
    ``rates_bps[radio]`` (0 for a continuous rate); ``paid`` (n,) bool, the pass was set up
    before the horizon (``ScheduleProblem.setup_paid``: no set-up energy or time again)."""

    satellite: np.ndarray
    first_step: np.ndarray
    station: np.ndarray
    radio: np.ndarray
    pass_id: np.ndarray
    rate_option: np.ndarray
    paid: np.ndarray

    @property
    def size(self) -> int:
        return int(self.satellite.size)


@dataclass(frozen=True)
class OwnerVars:
    """The MILP's station owners ``v``, one per (shared step and station, satellite), in
    column order: ``step, station, satellite`` (n,) int."""

    step: np.ndarray
    station: np.ndarray
    satellite: np.ndarray


@dataclass
class Index:
    """The shared index of the supports: which (s, t, m), links and slices have variables."""

    p: ScheduleProblem
    method: str
    ax: np.ndarray          # flat (s, t, m) of each x
    x_st: np.ndarray
    x_s: np.ndarray
    x_m: np.ndarray
    net_kj: np.ndarray      # slice net energy at full duty [kJ]
    proc_x: np.ndarray      # x entries that can process
    col_x: np.ndarray       # x entries that can collect
    col_mbit: np.ndarray    # Mbit a full-duty collecting slice collects
    col_ub: np.ndarray      # upper bound of each cm [Mbit]
    support: np.ndarray     # (S, T, G, K) link support
    o_s: np.ndarray
    o_t: np.ndarray
    o_g: np.ndarray
    o_k: np.ndarray
    o_j: np.ndarray         # rate option (discrete rate index; 0 continuous)
    o_rate: np.ndarray      # rate [bit/s] of each option
    o_vis: np.ndarray
    o_eta: np.ndarray
    bits_coef: np.ndarray   # Mbit per unit w
    y_vars: PassVars | None = None   # the pass binaries (add_passes)
    v_vars: OwnerVars | None = None  # the station owners (add_passes)
    exclusive: bool = False
    bits_ub_mbit: float = 1.0
    contacts: Contacts | None = None    # contact exclusivity: the pieces of this problem's satellites
    u_piece: np.ndarray | None = None   # per u: its piece (index into ``contacts``)
    z_piece: np.ndarray | None = None   # per z: the piece whose re-acquisition it marks
    extra_draws: list | None = None     # [(block, (ST, block.size) kJ drawn per unit)] beyond the slices

    @property
    def S(self):
        return self.p.n_sat

    @property
    def T(self):
        return self.p.n_steps

    @property
    def ST(self):
        return self.p.n_sat * self.p.n_steps

    @property
    def o_st(self):
        return self.o_s * self.p.n_steps + self.o_t


# ---------------------------------------------------------------------- index
def useful_modes(p: ScheduleProblem, conic: bool = False) -> np.ndarray:
    """(S, T, M) allowed modes that no other allowed mode dominates at that step.

    Mode m' dominates m at (s, t) when it has at least m's net power and every
    capability of m that can be used then, at least as much of it (a radio with a link
    that closes, collection rate and value, processing).  Any plan can swap m for m' and
    lose nothing (the energy law is monotone in each slice's net energy), so the
    optimum is unchanged and the program gets fewer columns.  Ties keep the lower index.
    """
    S, T, M, K = p.n_sat, p.n_steps, p.n_modes, p.n_radios
    net = _slice_net_w(p, conic)
    useful_k = link_support(p).any(axis=2) if not conic else np.ones((S, T, K), bool)
    caps = [p.mode_radio[:, None, :, k] & useful_k[:, :, None, k] for k in range(K)]
    caps.append(p.collect_stm_bps)
    caps.append(p.collect_stm_bps * p.collect_value[:, None, :])
    caps.append(p.mode_processes[:, None, :] & (p.processing_bps[:, None, None] > 0))
    caps = np.stack([np.broadcast_to(np.asarray(c, float), (S, T, M)) for c in caps], axis=-1)
    allowed = p.mode_allowed
    keep = allowed.copy()
    lower = np.arange(M)
    for m in range(M):   # every m2 against m at once
        covers = np.all(caps >= caps[:, :, m:m + 1, :], axis=-1)                    # (S, T, M)
        same = np.all(caps == caps[:, :, m:m + 1, :], axis=-1)
        better = net > net[:, :, m:m + 1]
        tie = (net == net[:, :, m:m + 1]) & same & (lower < m)[None, None, :]
        dominated = allowed & covers & (better | tie)
        dominated[:, :, m] = False
        keep[:, :, m] &= ~dominated.any(axis=2)
    return keep


def _slice_net_w(p: ScheduleProblem, conic: bool) -> np.ndarray:
    """Net power of each mode (S, T, M) [W] the plan counts on for its slices
    (:attr:`ScheduleProblem.net_edge_w`: at a step that holds an eclipse entry or exit,
    the sunlit part's, with :attr:`ScheduleProblem.edge_loss_w` charged to the step in
    :func:`add_energy`); conic: without the keyed transmitters' draw (the transmit energy
    is a decision there)."""
    net = p.net_edge_w
    if conic:
        net = net + np.einsum("smk,sk->sm", p.mode_radio.astype(float), p.tx_power_w)[:, None, :]
    return net


def _link_options(p, support, cap, milp):
    """Flat link options: one per (s, t, g, k) where the link closes, one per discrete
    rate the cap allows in the MILP."""
    S, T, G, K = p.n_sat, p.n_steps, p.n_stations, p.n_radios
    e_idx = np.flatnonzero(support.ravel())
    e_s, rem = np.divmod(e_idx, T * G * K)
    e_t, rem = np.divmod(rem, G * K)
    e_g, e_k = np.divmod(rem, K)
    e_cap = cap.ravel()[e_idx]
    parts = []
    for k in range(K):
        sel = np.flatnonzero(e_k == k)
        if not (milp and p.rates_bps[k]):
            parts.append((sel, e_cap[sel], np.zeros(sel.size, int)))
            continue
        for j, r in enumerate(p.rates_bps[k]):
            ok = sel[e_cap[sel] >= r * (1 - 1e-12)]
            parts.append((ok, np.full(ok.size, r), np.full(ok.size, j)))
    o_e = np.concatenate([a for a, _, _ in parts]).astype(np.int64) if parts else np.zeros(0, np.int64)
    o_rate = np.concatenate([b for _, b, _ in parts]) if parts else np.zeros(0)
    o_j = np.concatenate([c for _, _, c in parts]).astype(np.int64) if parts else np.zeros(0, np.int64)
    return e_s[o_e], e_t[o_e], e_g[o_e], e_k[o_e], o_j, o_rate


def build_index(p: ScheduleProblem, method: str) -> Index:
    """The supports of every variable family for ``method`` in {lp, milp, conic}."""
    S, T, M = p.n_sat, p.n_steps, p.n_modes
    dt = p.step_s
    conic = method == "conic"
    ax = np.flatnonzero(useful_modes(p, conic).ravel())
    x_st, x_m = ax // M, ax % M
    x_s = x_st // T
    net_kj = _slice_net_w(p, conic).reshape(S * T, M)[x_st, x_m] * dt / KJ
    proc_x = np.flatnonzero(p.mode_processes[x_s, x_m] & (p.processing_bps[x_s] > 0))
    col_stm = p.collect_stm_bps.reshape(S * T, M)[x_st, x_m]
    col_x = np.flatnonzero(col_stm > 0)
    col_mbit = col_stm[col_x] * dt / MBIT
    col_ub = col_mbit.copy()
    valued = (p.collect_value > 0).any() or (p.onboard_value > 0).any() or (p.onboard_raw_value > 0).any()
    if not valued:
        # collecting more than processing can ever take from then on is pointless
        # (collection is optional, and collected bits are worth nothing on their own);
        # the bound keeps raw-data numbers near the downlink's for the solver
        proc_ok = (p.mode_allowed & p.mode_processes[:, None, :]).any(axis=2) & (p.processing_bps[:, None] > 0)
        proc_ub = np.where(proc_ok, p.processing_bps[:, None] * dt / MBIT, 0.0)
        proc_left = np.cumsum(proc_ub[:, ::-1], axis=1)[:, ::-1].ravel()
        s_c = x_s[col_x]
        direct = p.collect_to_downlink[s_c]
        room = np.where(np.isfinite(p.raw_capacity_bits), p.raw_capacity_bits / MBIT, np.inf)[s_c]
        col_ub = np.where(direct, col_ub, np.minimum(col_ub, np.minimum(proc_left[x_st[col_x]], room)))
    if conic:
        cap = np.where(p.visible[..., None] > 0, p.max_rate_bps, 0.0)
        cap = np.where((p.shannon_snr_per_w > 0) & (p.shannon_bandwidth_hz[:, None, None, :] > 0)
                       & (p.tx_power_w[:, None, None, :] > 0), cap, 0.0)
        support = (cap > 0) & link_support(p)
    else:
        cap = p.rate_cap_bps(with_eta=False)
        support = link_support(p)
    o_s, o_t, o_g, o_k, o_j, o_rate = _link_options(p, support, cap, method == "milp")
    o_vis = p.visible[o_s, o_t, o_g]
    o_eta = p.eta[o_s, o_t, o_g]
    return Index(p=p, method=method, ax=ax, x_st=x_st, x_s=x_s, x_m=x_m, net_kj=net_kj, proc_x=proc_x,
                 col_x=col_x, col_mbit=col_mbit, col_ub=col_ub, support=support, o_s=o_s, o_t=o_t, o_g=o_g,
                 o_k=o_k, o_j=o_j, o_rate=o_rate, o_vis=o_vis, o_eta=o_eta,
                 bits_coef=o_eta * o_rate * dt / MBIT)


# ---------------------------------------------------------------------- families
def add_duty(m: LinearModel, ix: Index, binary: bool) -> None:
    """``x``: the mode mix of each step, ``sum_m x = 1`` (seed 002 Eq. 4)."""
    nx = ix.ax.size
    # conic: x <= 1 is implied by the sum and x >= 0; for an interior-point solver the
    # redundant bound is a degenerate active row that costs accuracy
    x = m.add_var("x", nx, 0.0, np.inf if ix.method == "conic" else 1.0, integer=binary)
    m.add_rows("duty_sum", [(x, _csr(ix.x_st, np.arange(nx), 1.0, (ix.ST, nx)))], 1.0, 1.0)


def add_links(m: LinearModel, ix: Index) -> None:
    """``w``: transmit time per link option, within view, while a mode keys the radio."""
    no = ix.o_s.size
    if not no:
        return
    # conic: w <= 1 is implied by the radio row (transmit time <= duty of keying modes)
    ub = np.where(ix.o_vis < 1.0, ix.o_vis, np.inf) if ix.method == "conic" else ix.o_vis
    w = m.add_var("w", no, 0.0, ub)
    K = ix.p.n_radios
    stk = ix.o_st * K + ix.o_k
    rows, inv = np.unique(stk, return_inverse=True)
    keyed = ix.p.mode_radio[ix.x_s, ix.x_m]                     # (nx, K)
    want = ix.x_st[:, None] * K + np.arange(K)[None, :]
    pos = np.minimum(np.searchsorted(rows, want), rows.size - 1)
    hit = (rows[pos] == want) & keyed
    xi, kk = np.nonzero(hit)
    m.add_rows("radio_time", [(w, _csr(inv, np.arange(no), 1.0, (rows.size, no))),
                              (m.blocks["x"], -_csr(pos[xi, kk], xi, 1.0, (rows.size, ix.ax.size)))], hi=0.0)
    # a satellite sends to a station over one radio at a time: their times share the view
    G = ix.p.n_stations
    stg = ix.o_st * G + ix.o_g
    keys, inv, counts = np.unique(stg, return_inverse=True, return_counts=True)
    multi = np.flatnonzero(counts[inv] > 1)
    if multi.size:
        rk, rinv = np.unique(stg[multi], return_inverse=True)
        vis = ix.p.visible.reshape(-1, G)[rk // G, rk % G]
        m.add_rows("view_shared", [(w, _csr(rinv, multi, 1.0, (rk.size, no)))], hi=vis)


def add_station_radios(m: LinearModel, ix: Index) -> None:
    """A station hears one radio of a satellite at a time: the transmit times of the radios
    that send to station g in a step add up to at most the time the satellite keys any of
    them (the duty of the modes keying one of those radios), so that they can follow one
    another inside the keying slices (two radios keyed by one mode do not send at once)."""
    w = m.blocks.get("w")
    if w is None:
        return
    p = ix.p
    G, K = p.n_stations, p.n_radios
    stg = ix.o_st * G + ix.o_g
    keys, inv = np.unique(stg, return_inverse=True)
    radios = np.zeros((keys.size, K), bool)
    radios[inv, ix.o_k] = True
    if not (radios.sum(axis=1) > 1).any():
        return
    multi = np.flatnonzero(radios.sum(axis=1) > 1)
    row_of = np.full(keys.size, -1)
    row_of[multi] = np.arange(multi.size)
    sel = np.flatnonzero(row_of[inv] >= 0)
    # x entries of the same (s, t) whose mode keys one of the row's radios
    keyed = p.mode_radio[ix.x_s, ix.x_m]                           # (nx, K)
    st_rows = keys[multi] // G
    order = np.argsort(st_rows, kind="stable")
    xs_sorted = np.argsort(ix.x_st, kind="stable")
    lo = np.searchsorted(ix.x_st[xs_sorted], st_rows[order], "left")
    hi = np.searchsorted(ix.x_st[xs_sorted], st_rows[order], "right")
    r_idx, x_idx = [], []
    for r, a, b in zip(order, lo, hi):
        xi = xs_sorted[a:b]
        xi = xi[(keyed[xi] & radios[multi[r]]).any(axis=1)]
        r_idx.append(np.full(xi.size, r))
        x_idx.append(xi)
    r_idx = np.concatenate(r_idx) if r_idx else np.zeros(0, int)
    x_idx = np.concatenate(x_idx) if x_idx else np.zeros(0, int)
    m.add_rows("station_radio_time", [(w, _csr(row_of[inv[sel]], sel, 1.0, (multi.size, w.size))),
                                      (m.blocks["x"], -_csr(r_idx, x_idx, 1.0, (multi.size, ix.ax.size)))], hi=0.0)


def add_exclusivity(m: LinearModel, ix: Index) -> None:
    """A station serves one satellite at a time where two or more can use it
    (actualized fidelity, seed 002 Sec. III-C)."""
    w = m.blocks.get("w")
    if w is None:
        return
    G = ix.p.n_stations
    multi = ix.support.any(axis=3).sum(axis=0) >= 2              # (T, G)
    tg = ix.o_t * G + ix.o_g
    sel = np.flatnonzero(multi.ravel()[tg])
    if sel.size:
        rows, inv = np.unique(tg[sel], return_inverse=True)
        m.add_rows("station_shared", [(w, _csr(inv, sel, 1.0, (rows.size, w.size)))], hi=1.0)


def add_processing(m: LinearModel, ix: Index) -> None:
    """``pm``: Mbit processed in each processing slice, at most rate x its time."""
    n = ix.proc_x.size
    if not n:
        return
    pm = m.add_var("pm", n, 0.0, np.inf)
    rate = ix.p.processing_bps[ix.x_s[ix.proc_x]] * ix.p.step_s / MBIT
    m.add_rows("processing_rate", [(pm, _eye(n)), (m.blocks["x"], -_csr(np.arange(n), ix.proc_x, rate,
                                                                       (n, ix.ax.size)))], hi=0.0)


def add_collection(m: LinearModel, ix: Index) -> None:
    """``cm``: Mbit collected in each collecting slice, at most rate x its time."""
    n = ix.col_x.size
    if not n:
        return
    cm = m.add_var("cm", n, 0.0, ix.col_ub)
    m.add_rows("collection_rate", [(cm, _eye(n)), (m.blocks["x"], -_csr(np.arange(n), ix.col_x, ix.col_mbit,
                                                                       (n, ix.ax.size)))], hi=0.0)


def add_passes(m: LinearModel, ix: Index) -> tuple[PassVars | None, OwnerVars | None]:
    """MILP: a pass is used at one rate or not (set-up energy and time), and a shared
    station serves one satellite in each step it is shared (hand-over at step ends).

    Passes are :attr:`ScheduleProblem.link_passes`.  Set-up time is the first
    ``setup_time_s`` of a used pass's view, from AOS (:attr:`ScheduleProblem.setup_share`):
    a used pass transmits at most ``visible - setup_share`` of each step.  Returns the
    records of the ``y`` and ``v`` columns."""
    w = m.blocks.get("w")
    if w is None:
        return None, None
    p = ix.p
    S, T, K = p.n_sat, p.n_steps, p.n_radios
    passes = p.link_passes
    o_pass = passes.index[ix.o_s, ix.o_t, ix.o_g]
    discrete = np.array([bool(p.rates_bps[k]) for k in range(K)])
    need = discrete[ix.o_k] | (p.setup_energy_j[ix.o_s, ix.o_k] > 0) | (p.setup_time_s[ix.o_s, ix.o_k] > 0)
    sel = np.flatnonzero(need)
    y_vars = v_vars = None
    if sel.size:
        n_opt = max((len(r) for r in p.rates_bps), default=0) + 1
        key = (o_pass[sel] * K + ix.o_k[sel]) * n_opt + ix.o_j[sel]
        ykeys, yinv = np.unique(key, return_inverse=True)
        ny = ykeys.size
        y = m.add_var("y", ny, 0.0, 1.0, integer=True)
        room = np.clip(ix.o_vis[sel] - p.setup_share[ix.o_s[sel], ix.o_t[sel], ix.o_g[sel], ix.o_k[sel]], 0.0, None)
        m.add_rows("pass_rate", [(w, _csr(np.arange(sel.size), sel, 1.0, (sel.size, w.size))),
                                 (y, -_csr(np.arange(sel.size), yinv, room, (sel.size, ny)))], hi=0.0)
        pr = ykeys // n_opt
        prs, prinv = np.unique(pr, return_inverse=True)
        m.add_rows("one_rate_per_pass", [(y, _csr(prinv, np.arange(ny), 1.0, (prs.size, ny)))], hi=1.0)
        y_pass, y_k = pr // K, pr % K
        y_s = passes.satellite[y_pass]
        # a pass in view at step 0 that was set up before the horizon pays nothing again
        paid = (passes.start[y_pass] == 0) & p.setup_paid[y_s, passes.station[y_pass], y_k]
        y_vars = PassVars(satellite=y_s, first_step=passes.start[y_pass], station=passes.station[y_pass],
                          radio=y_k, pass_id=y_pass, rate_option=ykeys % n_opt, paid=paid)
    multi = ix.support.any(axis=3).sum(axis=0) >= 2 if ix.exclusive else None
    if multi is not None:
        G = p.n_stations
        seg = np.where(multi, np.arange(T * G).reshape(T, G), -1)
        o_seg = seg[ix.o_t, ix.o_g]
        sel = np.flatnonzero(o_seg >= 0)
        if sel.size:
            vkeys, vinv = np.unique(o_seg[sel] * S + ix.o_s[sel], return_inverse=True)
            v = m.add_var("v", vkeys.size, 0.0, 1.0, integer=True)
            m.add_rows("station_owner", [(w, _csr(np.arange(sel.size), sel, 1.0, (sel.size, w.size))),
                                         (v, -_csr(np.arange(sel.size), vinv, 1.0, (sel.size, vkeys.size)))], hi=0.0)
            segs, sinv = np.unique(vkeys // S, return_inverse=True)
            m.add_rows("one_owner", [(v, _csr(sinv, np.arange(vkeys.size), 1.0, (segs.size, vkeys.size)))], hi=1.0)
            v_vars = OwnerVars(step=(vkeys // S) // G, station=(vkeys // S) % G, satellite=vkeys % S)
    return y_vars, v_vars


def add_setup_keyed(m: LinearModel, ix: Index) -> None:
    """MILP: a pass's set-up is flown keyed: in the steps that hold the set-up of a used pass
    (:attr:`ScheduleProblem.setup_share`), the radio's modes are on for the set-up and the
    transmit time together (``sum w + share y <= duty of the modes keying the radio``)."""
    yv = ix.y_vars
    if yv is None or "w" not in m.blocks:
        return
    p = ix.p
    share = p.setup_share
    passes = p.link_passes
    keys: dict = {}
    y_cols, y_rows, y_vals = [], [], []
    for j in range(yv.size):
        if yv.paid[j]:
            continue
        s, g, k, i = int(yv.satellite[j]), int(yv.station[j]), int(yv.radio[j]), int(yv.pass_id[j])
        for t in range(int(passes.start[i]), int(passes.stop[i])):
            if share[s, t, g, k] > 0:
                r = keys.setdefault((s, t, k), len(keys))
                y_cols.append(j)
                y_rows.append(r)
                y_vals.append(share[s, t, g, k])
    if not keys:
        return
    n = len(keys)
    w = m.blocks["w"]
    T = p.n_steps
    o_key = {}
    for (s, t, k), r in keys.items():
        o_key[(s * T + t) * p.n_radios + k] = r
    o_code = ix.o_st * p.n_radios + ix.o_k
    w_sel = np.array([o_key.get(int(c), -1) for c in o_code]) if o_code.size else np.zeros(0, int)
    w_cols = np.flatnonzero(w_sel >= 0)
    keyed = p.mode_radio[ix.x_s, ix.x_m]                             # (nx, K)
    x_rows, x_cols = [], []
    for (s, t, k), r in keys.items():
        xi = np.flatnonzero((ix.x_st == s * T + t) & keyed[:, k])
        x_rows += [r] * xi.size
        x_cols += xi.tolist()
    m.add_rows("setup_keyed", [(w, _csr(w_sel[w_cols], w_cols, 1.0, (n, w.size))),
                               (m.blocks["y"], _csr(y_rows, y_cols, y_vals, (n, yv.size))),
                               (m.blocks["x"], -_csr(x_rows, x_cols, 1.0, (n, ix.ax.size)))], hi=0.0)


def add_contacts(m: LinearModel, ix: Index, binary: bool, cliques: bool = True) -> None:
    """Contact exclusivity (:mod:`swarmsched.problem.contacts`): ``u`` the use of each
    piece of a shared contact (binary in the MILP), ``w <= visible * u`` on its steps, one
    row ``sum u <= 1`` per clique of overlapping pieces (``cliques``; a decomposition
    prices them instead); ``z >= u - u_prev`` a re-acquisition after an unused piece of the
    same pass, which carries the radio's set-up energy and time."""
    w = m.blocks.get("w")
    ct = ix.contacts
    if w is None or ct is None or not len(ct):
        return
    p = ix.p
    T = p.n_steps
    shared = np.flatnonzero(ct.shared)
    if not shared.size:
        return
    piece_of = ct.index(T, p.n_stations)[ix.o_s, ix.o_t, ix.o_g]
    local = np.full(len(ct), -1)
    local[shared] = np.arange(shared.size)
    o_u = np.where(piece_of >= 0, local[np.maximum(piece_of, 0)], -1)
    sel = np.flatnonzero(o_u >= 0)
    u = m.add_var("u", shared.size, 0.0, 1.0, integer=binary)
    ix.u_piece = shared
    m.add_rows("contact_use", [(w, _csr(np.arange(sel.size), sel, 1.0, (sel.size, w.size))),
                               (u, -_csr(np.arange(sel.size), o_u[sel], ix.o_vis[sel], (sel.size, u.size)))], hi=0.0)
    if cliques:
        cl, pc = ct.clique_members()
        keys, cinv = np.unique(cl, return_inverse=True)
        m.add_rows("contact_clique", [(u, _csr(cinv, local[pc], 1.0, (keys.size, u.size)))], hi=1.0)
    s_u = ct.satellite[shared]
    setup_e = p.setup_energy_j.sum(axis=1)[s_u]
    setup_t = p.setup_time_s[s_u]                                            # (nu, K)
    later = np.flatnonzero(~ct.first[shared] & ((setup_e > 0) | (setup_t > 0).any(axis=1)))
    if not later.size:
        return
    # the piece before each later piece is the one of the same contact ending at its start
    prev = {(int(c), int(b)): j for j, (c, b) in enumerate(zip(ct.contact[shared], ct.stop[shared]))}
    before = np.array([prev[(int(ct.contact[shared[j]]), int(ct.start[shared[j]]))] for j in later])
    z = m.add_var("z", later.size, 0.0, 1.0)
    ix.z_piece = shared[later]
    n = later.size
    m.add_rows("contact_reacquire", [(z, _eye(n)), (u, -_csr(np.arange(n), later, 1.0, (n, u.size))
                                                   + _csr(np.arange(n), before, 1.0, (n, u.size)))], lo=0.0)
    draw = setup_e[later] / KJ / p.discharge_efficiency[s_u[later]]
    zs, zt = s_u[later], ct.start[shared[later]]
    ix.extra_draws = (ix.extra_draws or []) + [(z, _csr(zs * T + zt, np.arange(n), draw, (ix.ST, n)))]
    for k in range(p.n_radios):
        frac = setup_t[later, k] / p.step_s
        rows = np.flatnonzero(frac > 0)
        if not rows.size:
            continue
        # the transmit time of radio k in the piece leaves room for a re-acquisition
        row_of = np.full(u.size, -1)
        row_of[later[rows]] = np.arange(rows.size)
        pick = sel[(ix.o_k[sel] == k) & (row_of[o_u[sel]] >= 0)]
        span = (ct.stop - ct.start)[shared[later[rows]]].astype(float)
        m.add_rows(f"contact_setup_time_{k}",
                   [(w, _csr(row_of[o_u[pick]], pick, 1.0, (rows.size, w.size))),
                    (z, _csr(np.arange(rows.size), rows, frac[rows], (rows.size, n)))], hi=span)


def add_shannon(m: LinearModel, ix: Index) -> None:
    """Conic: Mbit ``b <= eta B dt/ln2 * w ln(1 + kappa en / w)`` (Shannon, an
    exponential cone) and ``b <= eta * max rate * dt * w``; transmit energy ``en``."""
    w = m.blocks.get("w")
    if w is None:
        return
    p, dt = ix.p, ix.p.step_s
    no = w.size
    en = m.add_var("en", no, 0.0, np.inf)
    b = m.add_var("b", no, 0.0, np.inf)
    ptx = p.tx_power_w[ix.o_s, ix.o_k] * dt / KJ
    m.add_rows("tx_power", [(en, _eye(no)), (w, -_eye(no, ptx))], hi=0.0)
    m.add_rows("max_rate", [(b, _eye(no)), (w, -_eye(no, ix.bits_coef))], hi=0.0)
    B = p.shannon_bandwidth_hz[ix.o_s, ix.o_k]
    c = p.shannon_snr_per_w[ix.o_s, ix.o_t, ix.o_g, ix.o_k]
    kappa = c * KJ / (B * dt)
    coef = ix.o_eta * B * dt / np.log(2.0) / MBIT
    m.cones.append(ExpCone(b=b, w=w, en=en, coef=coef, kappa=kappa))
    ix.bits_ub_mbit = float(np.sum(np.minimum(ix.bits_coef, coef * np.log(2.0) * np.log2(1.0 + kappa * ptx)) * ix.o_vis))


def _bits_rows(m: LinearModel, ix: Index):
    """[(block, matrix (ST, block.size))]: Mbit downlinked per (s, t)."""
    w = m.blocks.get("w")
    if w is None:
        return []
    if "b" in m.blocks:
        return [(m.blocks["b"], _csr(ix.o_st, np.arange(w.size), 1.0, (ix.ST, w.size)))]
    return [(w, _csr(ix.o_st, np.arange(w.size), ix.bits_coef, (ix.ST, w.size)))]


def _first_steps(ix: Index):
    """(shift (ST, ST), first (ST, S)): the previous step's value, or the start's."""
    ST, T, S = ix.ST, ix.T, ix.S
    first = (np.arange(ST) % T) == 0
    shift = sp.diags([np.where(first[1:], 0.0, 1.0)], [-1], shape=(ST, ST), format="csr")
    start = _csr(np.arange(S) * T, np.arange(S), 1.0, (ST, S))
    return shift, start


def _add_edge_cap(m: LinearModel, ix: Index, E, kpr, extra, top) -> None:
    """At the edge steps ``top`` where a slice charges: a full battery spills what the
    sunlit part brings, not what the shadowed part takes, so the step ends at most every
    draw below full, each second's draw at most its slice's at the step's lowest power
    (a draw over ``eta_d``, the processing energy and ``extra`` draws included)."""
    if not top.size:
        return
    p = ix.p
    S, T, ST, nx = ix.S, ix.T, ix.ST, ix.ax.size
    eta_d = p.discharge_efficiency[ix.x_s]
    low_w = (_slice_net_w(p, ix.method == "conic") - p.net_edge_w + p.net_floor_w).reshape(ST, -1)[ix.x_st, ix.x_m]
    draw = np.clip(-low_w, 0.0, None) * p.step_s / KJ / eta_d
    terms = [(m.blocks["x"], _csr(ix.x_st, np.arange(nx), draw, (ST, nx)))]
    pm = m.blocks.get("pm")
    if pm is not None:
        terms.append((pm, _csr(ix.x_st[ix.proc_x], np.arange(pm.size), kpr[ix.proc_x] / eta_d[ix.proc_x], (ST, pm.size))))
    m.add_rows("energy_cap_in_step", [(E, _eye(ST)[top])] + [(b, mat[top]) for b, mat in terms]
               + [(b, -mat[top]) for b, mat in extra], hi=np.repeat(p.battery_capacity_j / KJ, T)[top])


def add_energy(m: LinearModel, ix: Index, perpetual: str, end_energy_j=None) -> None:
    """The energy law per slice, the floor inside each step, the perpetuity rule."""
    p = ix.p
    S, T, ST, nx = ix.S, ix.T, ix.ST, ix.ax.size
    x = m.blocks["x"]
    eta_c = p.charge_efficiency[ix.x_s]
    eta_d = p.discharge_efficiency[ix.x_s]
    a = ix.net_kj
    kpr = np.zeros(nx)
    kpr[ix.proc_x] = p.processing_j_per_bit[ix.x_s[ix.proc_x]] * MBIT / KJ
    unsure = (a > 0) & (kpr > 0)
    neg = a <= 0
    pos = (a > 0) & ~unsure
    pm = m.blocks.get("pm")
    pm_x = ix.proc_x
    lo_j, cap_j = p.battery_min_j / KJ, p.battery_capacity_j / KJ
    E = m.add_var("E", ST, np.repeat(lo_j, T), np.repeat(cap_j, T))
    free0 = (perpetual == "cyclic") & ~p.fix_initial_energy
    e0 = p.battery_initial_j / KJ
    E0 = m.add_var("E0", S, np.where(free0, lo_j, e0), np.where(free0, cap_j, e0))
    shift, start = _first_steps(ix)

    def slice_terms(sel, scale):
        """[(block, (ST, .) matrix)]: scale * (a x - K_pr pm) of the slices ``sel``."""
        terms = [(x, _csr(ix.x_st[sel], sel, (scale * a)[sel], (ST, nx)))]
        if pm is not None:
            j = np.flatnonzero(np.isin(pm_x, sel))
            terms.append((pm, _csr(ix.x_st[pm_x[j]], j, -(scale * kpr)[pm_x[j]], (ST, pm.size))))
        return terms

    neg_terms = slice_terms(np.flatnonzero(neg), 1.0 / eta_d)
    pos_terms = slice_terms(np.flatnonzero(pos), eta_c)
    extra = []      # battery draws outside the mode slices: set-up, conic transmit energy
    if ix.y_vars is not None:
        yv = ix.y_vars
        setup = np.where(yv.paid, 0.0, p.setup_energy_j[yv.satellite, yv.radio] / KJ / p.discharge_efficiency[yv.satellite])
        extra.append((m.blocks["y"], _csr(yv.satellite * T + yv.first_step, np.arange(m.blocks["y"].size), -setup,
                                          (ST, m.blocks["y"].size))))
    for blk, mat in ix.extra_draws or []:
        extra.append((blk, -mat))
    if "en" in m.blocks:
        en = m.blocks["en"]
        extra.append((en, _csr(ix.o_st, np.arange(en.size), -1.0 / p.discharge_efficiency[ix.o_s], (ST, en.size))))
    prev = [(E, shift), (E0, start)]
    unc = np.flatnonzero(unsure)
    unc_terms, unc_neg = [], []
    if unc.size:
        c = m.add_var("c", unc.size, -np.inf, np.inf)
        d = m.add_var("d", unc.size, -np.inf, 0.0)
        j_of = {int(v): j for j, v in enumerate(pm_x)}
        pj = np.array([j_of[int(i)] for i in unc])
        for name, scale in (("slice_charge", eta_c[unc]), ("slice_discharge", 1.0 / eta_d[unc])):
            m.add_rows(name, [(c, _eye(unc.size)), (x, -_csr(np.arange(unc.size), unc, scale * a[unc], (unc.size, nx))),
                              (pm, _csr(np.arange(unc.size), pj, scale * kpr[unc], (unc.size, pm.size)))], hi=0.0)
        m.add_rows("slice_draw", [(d, _eye(unc.size)), (c, -_eye(unc.size))], hi=0.0)
        unc_terms = [(c, _csr(ix.x_st[unc], np.arange(unc.size), 1.0, (ST, unc.size)))]
        unc_neg = [(d, _csr(ix.x_st[unc], np.arange(unc.size), 1.0, (ST, unc.size)))]
    neg_all = neg_terms + extra
    # the shadowed part of an edge step (ScheduleProblem.edge_loss_w, edge_draw_w)
    edge_kj = p.edge_loss_w.ravel() * p.step_s / KJ
    draw_kj = p.edge_draw_w.ravel() * p.step_s / KJ
    m.add_rows("energy_balance", [(E, _eye(ST))] + [(b, -mat) for b, mat in prev]
               + [(b, -mat) for b, mat in neg_all + pos_terms + unc_terms], hi=-edge_kj)
    # the floor inside a step binds only where a slice may charge; elsewhere it is the
    # end-of-step bound E >= E_min (a redundant row costs interior-point accuracy)
    charging = np.zeros(ST, bool)
    charging[ix.x_st[a > 0]] = True
    rows = np.flatnonzero(charging)
    if rows.size:
        m.add_rows("energy_floor_in_step", [(b, mat[rows]) for b, mat in prev + neg_all + unc_neg],
                   lo=np.repeat(lo_j, T)[rows] + draw_kj[rows])
    _add_edge_cap(m, ix, E, kpr, extra, np.flatnonzero(charging & p.edge_steps.ravel()))
    last = np.arange(S) * T + T - 1
    pick_last = _csr(np.arange(S), last, 1.0, (S, ST))
    if perpetual in ("cyclic", "from-start"):
        m.add_rows("perpetual_energy", [(E, pick_last), (E0, -_eye(S))], lo=0.0)
    if end_energy_j is not None:
        need = np.minimum(np.asarray(end_energy_j, float) / KJ, cap_j)
        m.add_rows("end_energy", [(E, pick_last)], lo=need)
    # tie-breakers: keep energy at the end and, where the start is chosen, start high
    w_kj = END_ENERGY_WEIGHT / max(float(cap_j.sum()), 1e-9)
    m.add_cost(E, np.where(np.isin(np.arange(ST), last), w_kj, 0.0))
    m.add_cost(E0, np.where(free0, w_kj, 0.0))


def add_buffers(m: LinearModel, ix: Index, perpetual: str) -> None:
    """Raw and downlink buffers: collected -> raw -> processed -> downlinked (or
    collected -> downlink where there is no processing stage); cyclic: end >= start;
    ``onboard_value`` per processed Mbit added to the downlink buffer over the horizon,
    ``onboard_raw_value`` per raw Mbit added to the raw buffer."""
    p = ix.p
    S, T, ST = ix.S, ix.T, ix.ST
    shift, start = _first_steps(ix)
    cm, pm = m.blocks.get("cm"), m.blocks.get("pm")
    col_s = ix.x_s[ix.col_x]
    direct = p.collect_to_downlink[col_s]

    def per_step(block, x_entries, mask):
        if block is None or not mask.any():
            return []
        cols = np.flatnonzero(mask)
        return [(block, _csr(ix.x_st[x_entries[cols]], cols, 1.0, (ST, block.size)))]

    to_raw = per_step(cm, ix.col_x, ~direct)
    to_dl = per_step(cm, ix.col_x, direct)
    proc = per_step(pm, ix.proc_x, np.ones(ix.proc_x.size, bool))
    bits = _bits_rows(m, ix)
    # the most that can ever flow in, per satellite: bounds an unlimited buffer
    most_raw = np.bincount(col_s[~direct], ix.col_ub[~direct], minlength=S)
    proc_steps = np.zeros(ST, bool)
    proc_steps[ix.x_st[ix.proc_x]] = True
    most_dl = (np.bincount(col_s[direct], ix.col_ub[direct], minlength=S)
               + proc_steps.reshape(S, T).sum(axis=1) * p.processing_bps * p.step_s / MBIT)
    free0 = (perpetual == "cyclic") & ~p.fix_initial_buffers
    last = np.arange(S) * T + T - 1
    pick_last = _csr(np.arange(S), last, 1.0, (S, ST))
    for name, cap, init, inflow, outflow, most in (
            ("R", p.raw_capacity_bits, p.raw_initial_bits, to_raw, proc, most_raw),
            ("D", p.downlink_capacity_bits, p.downlink_initial_bits, to_dl + proc, bits, most_dl)):
        hi = np.where(np.isfinite(cap), cap / MBIT, init / MBIT + most)
        B = m.add_var(name, ST, 0.0, np.repeat(hi, T))
        B0 = m.add_var(name + "0", S, np.where(free0, 0.0, init / MBIT), np.where(free0, hi, init / MBIT))
        m.add_rows(f"buffer_{name}", [(B, _eye(ST) - shift), (B0, -start)]
                   + [(b, -mat) for b, mat in inflow] + list(outflow), 0.0, 0.0)
        if np.any(free0):   # a backlog fixed by the scenario is there to be worked off
            sel = np.flatnonzero(free0)
            m.add_rows(f"perpetual_{name}", [(B, pick_last[sel]), (B0, -_eye(S)[sel])], lo=0.0)
        value = p.onboard_value if name == "D" else p.onboard_raw_value
        if np.any(value > 0):
            m.add_cost(B, np.where(np.isin(np.arange(ST), last), np.repeat(value, T), 0.0))
            m.add_cost(B0, -value)


def add_objective(m: LinearModel, ix: Index, station_price=None) -> None:
    """Mission utility: value-weighted downlinked and collected Mbit (the buffers' end
    value is added by :func:`add_buffers`), minus the station prices of a Lagrangian
    decomposition (``station_price`` (T, G) [Mbit per unit of station time share])."""
    p = ix.p
    for blk, mat in _bits_rows(m, ix):
        coef = np.asarray(mat.T @ np.repeat(p.downlink_value, ix.T)).ravel()
        m.add_cost(blk, coef)
    cm = m.blocks.get("cm")
    if cm is not None:
        m.add_cost(cm, p.collect_value[ix.x_s[ix.col_x], ix.x_m[ix.col_x]])
    if station_price is not None and "w" in m.blocks:
        price = np.asarray(station_price, float)[ix.o_t, ix.o_g]
        m.add_cost(m.blocks["w"], -price)


def add_robust_passes(m: LinearModel, ix: Index, robust_passes: int) -> RobustRows:
    """The pass-loss budget (:mod:`swarmsched.program.robust`): the objective becomes the
    utility guaranteed if any ``robust_passes`` passes are lost, and the downlink buffer
    keeps room for their data."""
    return add_pass_loss_budget(m, ix, int(robust_passes))


def add_end_buffers(m: LinearModel, ix: Index, end_raw_bits=None, end_downlink_bits=None) -> None:
    """The raw and downlink buffers end with at least ``end_raw_bits``,
    ``end_downlink_bits`` (S,) [bit] (a plan re-made mid-horizon keeps the backlog its
    cycle started with)."""
    S, T, p = ix.S, ix.T, ix.p
    pick_last = _csr(np.arange(S), np.arange(S) * T + T - 1, 1.0, (S, ix.ST))
    for name, need, cap in (("R", end_raw_bits, p.raw_capacity_bits), ("D", end_downlink_bits, p.downlink_capacity_bits)):
        if need is not None:
            need = np.minimum(np.broadcast_to(np.asarray(need, float), (S,)), cap) / MBIT
            m.add_rows(f"end_{name}", [(m.blocks[name], pick_last)], lo=need)


def build_program(p: ScheduleProblem, method: str, *, exclusive: bool, perpetual: str = "cyclic",
                  end_energy_j=None, one_mode_per_step: bool = False, station_price=None,
                  robust_passes: int = 0, end_raw_bits=None, end_downlink_bits=None,
                  exclusivity: str = "step", contacts: Contacts | None = None, cliques: bool = True):
    """``(LinearModel, Index)`` of the program for ``method`` in {lp, milp, conic} on ``p``.

    ``p`` is already at its fidelity; ``exclusive`` adds station exclusivity;
    ``perpetual`` one of :data:`PERPETUAL`; ``end_energy_j`` (S,) energy each battery
    must end with (None: none beyond the perpetuity rule); ``robust_passes`` the
    pass-loss budget G (0: the nominal plan); ``end_raw_bits``, ``end_downlink_bits`` (S,)
    [bit] the least each buffer ends with (None: the perpetuity rule's); ``exclusivity`` one
    of :data:`EXCLUSIVITY`; ``contacts`` the pieces of ``p``'s satellites (default: found on
    ``p``; a decomposition passes the fleet's, selected); ``cliques=False`` leaves the
    clique rows out (the pieces' ``u`` are kept, to be priced).
    """
    if exclusivity not in EXCLUSIVITY:
        raise ValueError(f"exclusivity: got {exclusivity!r}; expected one of {', '.join(EXCLUSIVITY)}")
    if perpetual not in PERPETUAL:
        raise ValueError(f"perpetual: got {perpetual!r}; expected one of {', '.join(PERPETUAL)}")
    if perpetual == "sustain":   # the solvers give the end energy; the program sees no rule beyond it
        perpetual = "off"
    milp = method == "milp"
    ix = build_index(p, method)
    by_contact = exclusivity == "contact" and (exclusive or contacts is not None)
    ix.exclusive = bool(exclusive) and not by_contact
    m = LinearModel()
    add_duty(m, ix, binary=milp and one_mode_per_step)
    add_links(m, ix)
    add_station_radios(m, ix)
    if exclusive and not by_contact:
        add_exclusivity(m, ix)
    add_processing(m, ix)
    add_collection(m, ix)
    if milp:
        ix.y_vars, ix.v_vars = add_passes(m, ix)
        add_setup_keyed(m, ix)
    if by_contact:
        ix.contacts = contacts if contacts is not None else find_contacts(ix.support.any(axis=3))
        add_contacts(m, ix, binary=milp, cliques=cliques and exclusive)
    if method == "conic":
        add_shannon(m, ix)
    add_energy(m, ix, perpetual, end_energy_j)
    add_buffers(m, ix, perpetual)
    add_objective(m, ix, station_price)
    if robust_passes:
        add_robust_passes(m, ix, robust_passes)
    if end_raw_bits is not None or end_downlink_bits is not None:
        add_end_buffers(m, ix, end_raw_bits, end_downlink_bits)
    return m, ix
