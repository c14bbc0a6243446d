"""`ScheduleProblem`: everything a scheduler needs, as plain numpy arrays.

Index sets (seed 002 Sec. II, docs/architecture.md Sec. 6): satellites ``s`` (S), steps ``t``
(T, each ``step_s`` long), modes ``m`` (M), ground stations ``g`` (G), radios ``k`` (K).

Conventions the optimiser, the greedy heuristic and the simulator share:

* A mode's load ``load_w`` includes the transmitter of every radio it keys up
  (``mode_radio``); transmitting costs no energy beyond the mode's load in the
  linear link model.  In the Shannon (conic) model the transmitter's draw is
  taken out of the mode load and the transmit energy becomes a decision.
* The link rate a radio can hold to a station is
  ``rate_cap_bps = min(alpha_bpj * tx_power_w, max_rate_bps)`` (seed 002 Eq. 9 and
  the radio's maximum rate); the actualized model multiplies it by the link
  efficiency ``eta`` (Sec. V-B-4: efficiencies reduce data, not energy).
* ``rates_bps[k]`` is radio k's discrete rate set (empty: any rate up to the cap).
  The MILP picks one of them per pass; the LP relaxes it to the cap.
* The data-rate factor f_dr (Sec. V-B-2) is applied when the problem is built:
  :meth:`ScheduleProblem.with_data_rate_factor`.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Sequence

import numpy as np

__all__ = ["ScheduleProblem", "find_passes", "overlap_segments", "Passes", "link_support"]


#: A step whose lowest array power is below this share of its mean holds a jump (an
#: eclipse entry or exit, a downlink that zeroes generation); elsewhere the power varies
#: smoothly over a step and its mean is what the step delivers.
SOLAR_JUMP_SHARE = 0.9


def _shape_error(name: str, got, expected: str) -> ValueError:
    return ValueError(f"ScheduleProblem.{name}: got shape {tuple(got)}; expected {expected}")


@dataclass
class ScheduleProblem:
    """The scheduling problem of seed 002 as arrays (units in the names).

    Per-satellite scalars may be given as scalars; they are broadcast to ``(S,)``.
    ``load_w`` may be ``(S, M)`` (constant) or ``(S, T, M)``; it is stored as given and
    :attr:`load_stm_w` broadcasts it.  Shapes are checked in ``__post_init__``
    (``ValueError`` naming the field and the expected shape).
    """

    step_s: float
    solar_w: np.ndarray            # (S,T,M) [W] array power in each mode's attitude (step mean)
    load_w: np.ndarray             # (S,M) or (S,T,M) [W] incl. transmitters of keyed radios
    mode_allowed: np.ndarray       # (S,T,M) bool
    mode_radio: np.ndarray         # (S,M,K) bool: mode keys up radio k
    visible: np.ndarray            # (S,T,G) [0..1] fraction of the step the station is in view
    alpha_bpj: np.ndarray          # (S,T,G,K) [bit/J]; 0 where g cannot receive k
    max_rate_bps: np.ndarray       # (S,T,G,K) [bit/s]
    tx_power_w: np.ndarray         # (S,K) [W] transmitter draw while keyed
    battery_capacity_j: np.ndarray  # (S,)
    battery_min_j: np.ndarray      # (S,)
    battery_initial_j: np.ndarray  # (S,)
    charge_efficiency: np.ndarray = 1.0      # (S,) eta_s of seed 002 Eq. 4
    discharge_efficiency: np.ndarray = 1.0   # (S,) eta_x of Eq. 4
    rates_bps: Sequence[Sequence[float]] | None = None   # K lists; empty = continuous
    setup_energy_j: np.ndarray | None = None   # (S,K) [J] to start a pass
    setup_time_s: np.ndarray | None = None     # (S,K) [s] at the start of a used pass, no data
    min_pass_s: np.ndarray | None = None       # (S,K) [s] shorter passes are not worth keying
    eta: np.ndarray | None = None              # (S,T,G) link efficiency (actualized)
    collect_bps: np.ndarray | None = None      # (S,T) [bit/s] in collecting modes, or (S,T,M) per mode
    mode_collects: np.ndarray | None = None    # (S,M) bool
    mode_processes: np.ndarray | None = None   # (S,M) bool
    processing_bps: np.ndarray = 0.0           # (S,) [bit/s]
    processing_j_per_bit: np.ndarray = 0.0     # (S,) K_pr [J/bit]
    raw_capacity_bits: np.ndarray = np.inf     # (S,)
    downlink_capacity_bits: np.ndarray = np.inf  # (S,)
    raw_initial_bits: np.ndarray = 0.0         # (S,)
    downlink_initial_bits: np.ndarray = 0.0    # (S,)
    collect_to_downlink: np.ndarray = False    # (S,) collected bits skip processing
    fix_initial_energy: np.ndarray = False     # (S,) cyclic plans keep battery_initial_j
    fix_initial_buffers: np.ndarray = False    # (S,) cyclic plans keep the initial buffers
    downlink_value: np.ndarray = 1.0           # (S,) utility per downlinked bit
    collect_value: np.ndarray | None = None    # (S,M) utility per bit collected in mode m
    onboard_value: np.ndarray = 0.0            # (S,) utility per processed bit added on board
    onboard_raw_value: np.ndarray = 0.0        # (S,) utility per raw bit added on board
    setup_paid: np.ndarray | None = None       # (S,G,K) bool: the pass in view at step 0 was set up before it
    shannon_bandwidth_hz: np.ndarray | None = None  # (S,K) [Hz] for the conic link
    shannon_snr_per_w: np.ndarray | None = None     # (S,T,G,K) c [Hz/W]: SNR = c P / B
    satellite_names: list[str] = field(default_factory=list)
    mode_names: list[str] = field(default_factory=list)
    station_names: list[str] = field(default_factory=list)
    radio_names: list[str] = field(default_factory=list)
    start_utc: object = None
    orbit_period_s: float | None = None        # for orbit-based heuristics (rolling horizon)
    solar_floor_w: np.ndarray | None = None    # (S,T,M) [W] lowest array power inside each step (default solar_w)
    solar_lit_w: np.ndarray | None = None      # (S,T,M) [W] lowest array power over the step's sunlit part (default solar_floor_w)
    lit_share: np.ndarray | None = None        # (S,T) [fraction] the sunlit part's share of the step (default 1)

    # ------------------------------------------------------------------ checks
    def __post_init__(self) -> None:
        solar = np.asarray(self.solar_w, dtype=float)
        if solar.ndim != 3:
            raise _shape_error("solar_w", solar.shape, "(S, T, M)")
        S, T, M = solar.shape
        vis = np.asarray(self.visible, dtype=float)
        if vis.ndim != 3 or vis.shape[:2] != (S, T):
            raise _shape_error("visible", vis.shape, f"({S}, {T}, G)")
        G = vis.shape[2]
        alpha = np.asarray(self.alpha_bpj, dtype=float)
        if alpha.ndim != 4 or alpha.shape[:3] != (S, T, G):
            raise _shape_error("alpha_bpj", alpha.shape, f"({S}, {T}, {G}, K)")
        K = alpha.shape[3]
        if not (np.isfinite(self.step_s) and self.step_s > 0):
            raise ValueError(f"ScheduleProblem.step_s: got {self.step_s!r}; expected a positive number of seconds")

        def arr(name, shape, dtype=float, default=None):
            value = getattr(self, name)
            if value is None:
                value = default
            a = np.asarray(value, dtype=dtype)
            if a.shape != shape:
                try:
                    if a.ndim == 0 or (len(shape) == 1 and a.shape == (1,)):
                        a = np.broadcast_to(a, shape).copy()
                    else:
                        raise ValueError
                except ValueError:
                    raise _shape_error(name, a.shape, str(shape)) from None
            setattr(self, name, a)
            return a

        self.solar_w = solar
        self.visible = vis
        self.alpha_bpj = alpha
        load = np.asarray(self.load_w, dtype=float)
        if load.shape not in ((S, M), (S, T, M)):
            raise _shape_error("load_w", load.shape, f"({S}, {M}) or ({S}, {T}, {M})")
        self.load_w = load
        arr("mode_allowed", (S, T, M), bool)
        arr("mode_radio", (S, M, K), bool)
        arr("max_rate_bps", (S, T, G, K))
        arr("tx_power_w", (S, K))
        for name in ("battery_capacity_j", "battery_min_j", "battery_initial_j",
                     "charge_efficiency", "discharge_efficiency", "processing_bps",
                     "processing_j_per_bit", "raw_capacity_bits", "downlink_capacity_bits",
                     "raw_initial_bits", "downlink_initial_bits"):
            arr(name, (S,))
        arr("setup_energy_j", (S, K), default=0.0)
        arr("setup_time_s", (S, K), default=0.0)
        arr("min_pass_s", (S, K), default=0.0)
        arr("setup_paid", (S, G, K), bool, default=False)
        arr("eta", (S, T, G), default=1.0)
        arr("solar_floor_w", (S, T, M), default=solar)
        self.solar_floor_w = np.minimum(self.solar_floor_w, solar)
        arr("solar_lit_w", (S, T, M), default=self.solar_floor_w)
        arr("lit_share", (S, T), default=1.0)
        self.lit_share = np.clip(self.lit_share, 0.0, 1.0)
        # the sunlit part cannot hold more than the step's mean leaves beside the floor
        f = self.lit_share[..., None]
        most = np.where(f > 0, (solar - (1.0 - f) * self.solar_floor_w) / np.where(f > 0, f, 1.0), self.solar_floor_w)
        self.solar_lit_w = np.clip(self.solar_lit_w, self.solar_floor_w, np.maximum(most, self.solar_floor_w))
        if self.collect_bps is not None and np.ndim(self.collect_bps) == 3:
            arr("collect_bps", (S, T, M))
        else:
            arr("collect_bps", (S, T), default=0.0)
        arr("mode_collects", (S, M), bool, default=False)
        for name in ("collect_to_downlink", "fix_initial_energy", "fix_initial_buffers"):
            arr(name, (S,), bool)
        arr("downlink_value", (S,))
        arr("onboard_value", (S,))
        arr("onboard_raw_value", (S,))
        arr("collect_value", (S, M), default=0.0)
        arr("mode_processes", (S, M), bool, default=False)
        if self.shannon_bandwidth_hz is not None:
            arr("shannon_bandwidth_hz", (S, K))
            # default c: tangent to the linear link at zero power (low-SNR limit
            # B log2(1 + cP/B) -> cP/ln2 = alpha P), see comms.link.shannon_snr_per_w
            arr("shannon_snr_per_w", (S, T, G, K), default=self.alpha_bpj * np.log(2.0))
        if self.rates_bps is None:
            self.rates_bps = [[] for _ in range(K)]
        if len(self.rates_bps) != K:
            raise ValueError(f"ScheduleProblem.rates_bps: got {len(self.rates_bps)} lists; expected {K} (one per radio)")
        self.rates_bps = [sorted(float(r) for r in rs) for rs in self.rates_bps]
        for name, n, prefix in (("satellite_names", S, "sat"), ("mode_names", M, "mode"),
                                ("station_names", G, "gs"), ("radio_names", K, "radio")):
            names = list(getattr(self, name)) or [f"{prefix}{i}" for i in range(n)]
            if len(names) != n:
                raise ValueError(f"ScheduleProblem.{name}: got {len(names)} names; expected {n}")
            setattr(self, name, names)
        # value checks: one line each, naming the field
        checks = [
            ("visible", np.all((vis >= 0) & (vis <= 1)), "values in [0, 1]"),
            ("eta", np.all((self.eta >= 0) & (self.eta <= 1)), "values in [0, 1]"),
            ("alpha_bpj", np.all(alpha >= 0), "values >= 0"),
            ("max_rate_bps", np.all(self.max_rate_bps >= 0), "values >= 0"),
            ("tx_power_w", np.all(self.tx_power_w >= 0), "values >= 0"),
            ("battery_min_j", np.all((0 <= self.battery_min_j) & (self.battery_min_j <= self.battery_capacity_j)),
             "0 <= battery_min_j <= battery_capacity_j"),
            ("battery_initial_j", np.all(self.battery_initial_j <= self.battery_capacity_j + 1e-9)
             & np.all(self.battery_initial_j >= 0), "0 <= battery_initial_j <= battery_capacity_j"),
            ("charge_efficiency", np.all((self.charge_efficiency > 0) & (self.charge_efficiency <= 1)), "values in (0, 1]"),
            ("discharge_efficiency", np.all((self.discharge_efficiency > 0) & (self.discharge_efficiency <= 1)), "values in (0, 1]"),
            ("mode_allowed", np.all(self.mode_allowed.any(axis=2)), "at least one allowed mode per satellite and step"),
            ("collect_bps", np.all(self.collect_bps >= 0), "values >= 0"),
            ("setup_energy_j", np.all(self.setup_energy_j >= 0), "values >= 0"),
            ("setup_time_s", np.all(self.setup_time_s >= 0), "values >= 0"),
            ("min_pass_s", np.all(self.min_pass_s >= 0), "values >= 0"),
            ("downlink_value", np.all(self.downlink_value >= 0), "values >= 0"),
            ("collect_value", np.all(self.collect_value >= 0), "values >= 0"),
            ("onboard_value", np.all(self.onboard_value >= 0), "values >= 0"),
            ("onboard_raw_value", np.all(self.onboard_raw_value >= 0), "values >= 0"),
        ]
        for name, ok, expected in checks:
            if not ok:
                raise ValueError(f"ScheduleProblem.{name}: expected {expected}")

    # ------------------------------------------------------------- shapes
    @property
    def n_sat(self) -> int:
        return self.solar_w.shape[0]

    @property
    def n_steps(self) -> int:
        return self.solar_w.shape[1]

    @property
    def n_modes(self) -> int:
        return self.solar_w.shape[2]

    @property
    def n_stations(self) -> int:
        return self.visible.shape[2]

    @property
    def n_radios(self) -> int:
        return self.alpha_bpj.shape[3]

    @property
    def horizon_s(self) -> float:
        return self.n_steps * self.step_s

    @property
    def load_stm_w(self) -> np.ndarray:
        """Load per mode broadcast to (S, T, M) [W]."""
        if self.load_w.ndim == 2:
            return np.broadcast_to(self.load_w[:, None, :], self.solar_w.shape)
        return self.load_w

    @property
    def has_pass_decisions(self) -> bool:
        """A radio carries a choice per pass: a rate set, set-up energy or set-up time (the
        MILP's pass binaries; the LP relaxes them)."""
        return bool(any(self.rates_bps) or np.any(self.setup_energy_j > 0) or np.any(self.setup_time_s > 0))

    @property
    def collect_stm_bps(self) -> np.ndarray:
        """Collection rate per mode (S, T, M) [bit/s]: zero in modes that do not collect."""
        if self.collect_bps.ndim == 3:
            return self.collect_bps * self.mode_collects[:, None, :]
        return self.collect_bps[:, :, None] * self.mode_collects[:, None, :]

    @property
    def net_power_w(self) -> np.ndarray:
        """Solar minus load per mode (S, T, M) [W]."""
        return self.solar_w - self.load_stm_w

    @property
    def net_floor_w(self) -> np.ndarray:
        """Lowest solar power inside each step minus load, per mode (S, T, M) [W]: what a
        plan may count on at every second of the step."""
        return self.solar_floor_w - self.load_stm_w

    @property
    def net_plan_w(self) -> np.ndarray:
        """Net power per mode the optimiser plans with (S, T, M) [W]: the step's lowest solar
        power where the step holds a jump (lowest below :data:`SOLAR_JUMP_SHARE` of the mean:
        an eclipse entry or exit inside the step) and the mode consumes at some second of it,
        so the battery floor holds at every second whatever seconds the slice flies; the
        step's mean elsewhere (``solar_w`` is the step's mean power as built)."""
        low = self.net_floor_w
        jump = self.solar_floor_w < SOLAR_JUMP_SHARE * self.solar_w
        return np.where((low < 0) & jump, low, self.net_power_w)

    @property
    def edge_steps(self) -> np.ndarray:
        """(S, T) bool: steps that hold a jump in some mode's array power (lowest below
        :data:`SOLAR_JUMP_SHARE` of the mean: an eclipse entry or exit inside the step)."""
        return (self.solar_floor_w < SOLAR_JUMP_SHARE * self.solar_w).any(axis=2)

    @property
    def net_edge_w(self) -> np.ndarray:
        """Net power per mode the program plans with (S, T, M) [W]: at an edge step
        (:attr:`edge_steps`) the lowest power of the step's sunlit part minus load, for
        the whole slice, with :attr:`edge_loss_w` charged to the step; elsewhere
        :attr:`net_plan_w`.

        Whatever seconds of the step each slice flies, at every second each mode's power
        is at least its sunlit-part lowest where the step is sunlit and its step lowest in
        the shadowed part, so the step delivers at least the slices at the sunlit-part
        power less the shadowed share of the step at the largest gap between the two
        (a per-second energy law, charge and discharge alike, loses at most
        ``gap / discharge_efficiency`` per second a slice spends in shadow)."""
        edge = self.edge_steps[..., None]
        return np.where(edge, self.solar_lit_w - self.load_stm_w, self.net_plan_w)

    def _edge_gap(self, low: bool) -> np.ndarray:
        """(S, T) [W] stored-energy cost of one second in the shadowed part against the
        sunlit-part lowest, the worst over the modes allowed in the step: the energy law's
        change (Eq. 4: a charge times ``eta_c``, a draw over ``eta_d``), ``low`` its draws
        only.  The law is concave in the net power, so the cost grows as the net falls: a
        mode that processes counts it at its fastest processing (``processing_bps`` x
        ``processing_j_per_bit`` less net power, the most a slice spends per second)."""
        ec = self.charge_efficiency[:, None, None]
        ed = self.discharge_efficiency[:, None, None]
        proc_w = (self.mode_processes * (self.processing_bps * self.processing_j_per_bit)[:, None])[:, None, :]
        lit = self.solar_lit_w - self.load_stm_w - proc_w
        dark = self.solar_floor_w - self.load_stm_w - proc_w
        if low:
            change = np.clip(-dark, 0.0, None) / ed - np.clip(-lit, 0.0, None) / ed
        else:
            change = np.where(lit > 0, lit * ec, lit / ed) - np.where(dark > 0, dark * ec, dark / ed)
        return np.where(self.mode_allowed, change, 0.0).max(axis=2, initial=0.0)

    @property
    def edge_loss_w(self) -> np.ndarray:
        """(S, T) [W] what the shadowed part of an edge step may cost the stored energy
        against :attr:`net_edge_w`'s slices (after the charge and discharge efficiencies):
        its share of the step times the worst change per second, over the modes allowed in
        the step, from the sunlit-part lowest to the step lowest power; 0 at other steps."""
        return np.where(self.edge_steps, (1.0 - self.lit_share) * self._edge_gap(low=False), 0.0)

    @property
    def edge_draw_w(self) -> np.ndarray:
        """(S, T) [W] what the shadowed part of an edge step may add to the step's draws
        (the lowest point inside it, :attr:`edge_loss_w` for draws only); 0 at other steps."""
        return np.where(self.edge_steps, (1.0 - self.lit_share) * self._edge_gap(low=True), 0.0)

    def rate_cap_bps(self, with_eta: bool = True) -> np.ndarray:
        """Highest bit rate per (S,T,G,K): min(alpha * P_tx, max rate) [bit/s] (Eq. 9).

        Zero where the station is not in view.  ``with_eta`` multiplies by the link
        efficiency (actualized model).
        """
        cap = np.minimum(self.alpha_bpj * self.tx_power_w[:, None, None, :], self.max_rate_bps)
        cap = np.where(self.visible[..., None] > 0, cap, 0.0)
        if with_eta:
            cap = cap * self.eta[..., None]
        return cap

    def planning_view(self) -> "ScheduleProblem":
        """The problem as the planners see it: ``solar_w`` replaced by the power each mode
        may count on (:attr:`net_plan_w` + load), so that a plan that holds here holds at
        every second of each step.  The heuristics plan on it; a replay on it gives the
        energy a planner can promise (``compare``'s end energies).  The view holds no
        jump inside a step (its lowest power is its power), so a program built on it counts
        every slice at that power."""
        if np.array_equal(self.solar_floor_w, self.solar_w):
            return self
        return self.copy(solar_w=self.net_plan_w + self.load_stm_w, solar_floor_w=None, solar_lit_w=None,
                         lit_share=None)

    @property
    def link_passes(self) -> "Passes":
        """The passes: maximal runs of steps in which some radio's link to a station can
        carry bits (runs of ``link_support(p).any(axis=3)``), computed once per problem.

        The one pass definition of the program (pass binaries, set-up), the heuristics
        and both judges (set-up checks, bits per pass); "AOS" of a pass is the start of
        its view in its first step."""
        cached = self.__dict__.get("_link_passes")
        if cached is None:
            cached = find_passes(link_support(self).any(axis=3).astype(float))
            self.__dict__["_link_passes"] = cached
        return cached

    @property
    def setup_share(self) -> np.ndarray:
        """(S, T, G, K) share of each step that a used pass's set-up takes [-].

        Set-up is the first ``setup_time_s`` of radio k's view in each pass of
        :attr:`link_passes` (from AOS): in step t the part of the view between AOS and
        AOS + ``setup_time_s``.  A used pass carries no data there (at most
        ``visible - setup_share`` of each step)."""
        cached = self.__dict__.get("_setup_share")
        if cached is not None:
            return cached
        S, T, G, K = self.n_sat, self.n_steps, self.n_stations, self.n_radios
        out = np.zeros((S, T, G, K))
        if np.any(self.setup_time_s > 0):
            ps = self.link_passes
            inside = ps.index >= 0                                            # (S, T, G)
            view_s = np.where(inside, self.visible, 0.0) * self.step_s
            for i in range(len(ps)):
                s, g, a, b = ps.satellite[i], ps.station[i], ps.start[i], ps.stop[i]
                v = view_s[s, a:b, g]
                before = np.concatenate([[0.0], np.cumsum(v)[:-1]])
                for k in np.flatnonzero(self.setup_time_s[s] > 0):
                    if a == 0 and self.setup_paid[s, g, k]:
                        continue    # set up before the horizon: its set-up time is behind it
                    out[s, a:b, g, k] = np.clip(self.setup_time_s[s, k] - before, 0.0, v) / self.step_s
        self.__dict__["_setup_share"] = out
        return out

    # -------------------------------------------------------------- helpers
    def copy(self, **changes) -> "ScheduleProblem":
        """A new problem with some fields replaced (arrays are copied)."""
        values = {}
        for f in fields(self):
            v = getattr(self, f.name)
            values[f.name] = v.copy() if isinstance(v, np.ndarray) else v
        values.update(changes)
        return ScheduleProblem(**values)

    def to_npz_bytes(self) -> bytes:
        """Every field under its own name as a NumPy ``.npz`` archive (bytes): the plan's
        inputs, re-loadable with :meth:`from_npz` for anyone to re-check a plan."""
        import io
        import json
        arrays = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, np.ndarray):
                arrays[f.name] = v
            elif f.name == "rates_bps":
                arrays[f.name] = np.array(json.dumps(v))
            elif isinstance(v, list):
                arrays[f.name] = np.array(v, dtype=str)
            elif f.name == "start_utc":
                arrays[f.name] = np.array("" if v is None else v.isoformat())
            elif v is not None:
                arrays[f.name] = np.asarray(v)
        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)
        return buf.getvalue()

    @classmethod
    def from_npz(cls, path) -> "ScheduleProblem":
        """The problem written by :meth:`to_npz_bytes`."""
        import json
        from datetime import datetime
        with np.load(path, allow_pickle=False) as z:
            values = {}
            for f in fields(cls):
                if f.name not in z.files:
                    continue
                v = z[f.name]
                if f.name == "rates_bps":
                    v = json.loads(str(v))
                elif f.name.endswith("_names"):
                    v = [str(x) for x in v]
                elif f.name == "start_utc":
                    v = datetime.fromisoformat(str(v)) if str(v) else None
                elif f.name in ("step_s", "orbit_period_s"):
                    v = float(v)
                values[f.name] = v
        return cls(**values)

    #: fields without a leading satellite axis
    _SHARED = ("step_s", "rates_bps", "mode_names", "station_names", "radio_names", "start_utc", "orbit_period_s")

    def select(self, satellites) -> "ScheduleProblem":
        """The problem of some satellites only (indices into the satellite axis)."""
        idx = np.atleast_1d(np.asarray(satellites, dtype=int))
        values = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "satellite_names":
                v = [v[i] for i in idx]
            elif f.name not in self._SHARED and isinstance(v, np.ndarray):
                v = v[idx].copy()
            values[f.name] = v
        return ScheduleProblem(**values)

    #: fields with a time axis (axis 1)
    _TIMED = ("solar_w", "solar_floor_w", "solar_lit_w", "lit_share", "mode_allowed", "visible", "alpha_bpj", "max_rate_bps", "eta", "collect_bps",
              "shannon_snr_per_w")

    def window(self, start: int, stop: int, **changes) -> "ScheduleProblem":
        """The problem over steps ``[start, stop)`` (other fields replaced by ``changes``,
        e.g. the initial state at ``start``)."""
        values = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, np.ndarray) and (f.name in self._TIMED or (f.name == "load_w" and v.ndim == 3)):
                v = v[:, start:stop].copy()
            values[f.name] = v
        if self.start_utc is not None:
            from datetime import timedelta
            values["start_utc"] = self.start_utc + timedelta(seconds=start * self.step_s)
        if start > 0:   # a pass in view at the window's start was not set up before it unless told
            values["setup_paid"] = np.zeros_like(self.setup_paid)
        values.update(changes)
        return ScheduleProblem(**values)

    @classmethod
    def concat(cls, problems: Sequence["ScheduleProblem"]) -> "ScheduleProblem":
        """One problem holding the satellites of several (same steps, modes, stations, radios)."""
        first = problems[0]
        values = {}
        for f in fields(first):
            vs = [getattr(p, f.name) for p in problems]
            if f.name == "satellite_names":
                values[f.name] = [n for v in vs for n in v]
            elif f.name in cls._SHARED or not isinstance(vs[0], np.ndarray):
                values[f.name] = vs[0]
            else:
                values[f.name] = np.concatenate(vs, axis=0)
        return cls(**values)

    def with_data_rate_factor(self, f_dr: float) -> "ScheduleProblem":
        """Scale every radio's rates and transmit power by f_dr (seed 002 Sec. V-B-2).

        Rate and power scale together, so alpha (bits per joule) is unchanged; the loads
        of the modes that key a radio grow by (f_dr - 1) * tx_power_w.
        """
        if not f_dr > 0:
            raise ValueError(f"f_dr: got {f_dr!r}; expected a positive factor")
        extra = np.einsum("smk,sk->sm", self.mode_radio.astype(float), self.tx_power_w) * (f_dr - 1.0)
        load = self.load_w + (extra if self.load_w.ndim == 2 else extra[:, None, :])
        return self.copy(
            load_w=load,
            tx_power_w=self.tx_power_w * f_dr,
            max_rate_bps=self.max_rate_bps * f_dr,
            rates_bps=[[r * f_dr for r in rs] for rs in self.rates_bps],
        )

    @classmethod
    def tiny(
        cls,
        solar_w,
        visible,
        *,
        step_s: float = 60.0,
        idle_load_w: float = 1.0,
        tx_power_w: float = 2.0,
        rate_bps: float = 1000.0,
        capacity_j: float = 1e4,
        min_j: float = 0.0,
        initial_j: float | None = None,
        charge_efficiency: float = 1.0,
        discharge_efficiency: float = 1.0,
        downlink_initial_bits: float = 1e12,
        rates_bps=None,
        setup_energy_j: float = 0.0,
        **kwargs,
    ) -> "ScheduleProblem":
        """One satellite, two modes (``idle``, ``downlink``), one radio, G stations.

        ``solar_w`` is (T,) (same in both modes), ``visible`` (T,) or (T, G).  The
        ``downlink`` mode draws ``idle_load_w + tx_power_w``; the radio holds
        ``rate_bps`` whenever in view (alpha = rate / P_tx).  Data start in the
        downlink buffer.  Other fields go through ``kwargs``.
        """
        solar = np.asarray(solar_w, dtype=float)
        T = solar.shape[0]
        vis = np.asarray(visible, dtype=float).reshape(T, -1)
        G = vis.shape[1]
        alpha = np.full((1, T, G, 1), rate_bps / tx_power_w)
        values = dict(
            step_s=step_s,
            solar_w=np.repeat(solar[None, :, None], 2, axis=2),
            load_w=np.array([[idle_load_w, idle_load_w + tx_power_w]]),
            mode_allowed=np.ones((1, T, 2), bool),
            mode_radio=np.array([[[False], [True]]]),
            visible=vis[None],
            alpha_bpj=alpha,
            max_rate_bps=np.full((1, T, G, 1), rate_bps),
            tx_power_w=np.array([[tx_power_w]]),
            battery_capacity_j=capacity_j,
            battery_min_j=min_j,
            battery_initial_j=capacity_j if initial_j is None else initial_j,
            charge_efficiency=charge_efficiency,
            discharge_efficiency=discharge_efficiency,
            downlink_initial_bits=downlink_initial_bits,
            rates_bps=rates_bps,
            setup_energy_j=np.array([[setup_energy_j]]),
            mode_names=["idle", "downlink"],
        )
        values.update(kwargs)
        return cls(**values)


# ---------------------------------------------------------------------- passes
@dataclass(frozen=True)
class Passes:
    """Maximal runs of steps with a station in view, per (satellite, station).

    ``satellite, station, start, stop`` are (P,) int arrays (``stop`` exclusive);
    ``index`` (S, T, G) gives the pass of each in-view sample, -1 elsewhere.
    """

    satellite: np.ndarray
    station: np.ndarray
    start: np.ndarray
    stop: np.ndarray
    index: np.ndarray

    def __len__(self) -> int:
        return int(self.satellite.size)


def find_passes(visible: np.ndarray) -> Passes:
    """Passes from a visibility array (S, T, G) (vectorised over time)."""
    on = np.asarray(visible) > 0
    S, T, G = on.shape
    # runs along t: pad with False, look for rising and falling edges
    padded = np.zeros((S, T + 2, G), bool)
    padded[:, 1:-1] = on
    diff = np.diff(padded.astype(np.int8), axis=1)  # (S, T+1, G)
    rs, rt, rg = np.nonzero(np.transpose(diff == 1, (0, 2, 1)))   # order: s, g, t
    fs, ft, fg = np.nonzero(np.transpose(diff == -1, (0, 2, 1)))
    # np.nonzero on (S,G,T) returns (s, g, t); rename
    sat, sta, start = rs, rt, rg
    stop = fg
    index = np.full((S, T, G), -1, dtype=np.int64)
    if sat.size:
        lengths = stop - start
        pid = np.repeat(np.arange(sat.size), lengths)
        offs = np.arange(lengths.sum()) - np.repeat(np.cumsum(lengths) - lengths, lengths)
        tt = np.repeat(start, lengths) + offs
        index[np.repeat(sat, lengths), tt, np.repeat(sta, lengths)] = pid
    return Passes(sat.astype(np.int64), sta.astype(np.int64), start.astype(np.int64),
                  stop.astype(np.int64), index)


def overlap_segments(visible: np.ndarray) -> np.ndarray:
    """Segments where two or more satellites see the same station.

    Returns an (T, G) int array: the segment id of each (step, station) where at
    least two satellites are in view, -1 elsewhere (segments are maximal runs in t).
    """
    count = (np.asarray(visible) > 0).sum(axis=0)  # (T, G)
    multi = count >= 2
    T, G = multi.shape
    seg = np.full((T, G), -1, dtype=np.int64)
    padded = np.zeros((T + 1, G), bool)
    padded[1:] = multi
    starts = multi & ~padded[:-1]
    # ids in (g, t) order
    start_id = np.cumsum(starts.T.ravel()).reshape(G, T).T - 1
    seg[multi] = start_id[multi]
    return seg


def link_support(problem: ScheduleProblem) -> np.ndarray:
    """(S, T, G, K) bool: the link to station g over radio k can carry bits at step t.

    The station is in view, alpha * P_tx and the maximum rate are > 0, some allowed
    mode keys radio k, and the pass is long enough to be worth keying the radio
    (in-view time at least ``min_pass_s`` and more than ``setup_time_s``).  Passes
    for set-up energy and time, rate choice and exclusivity are the runs of
    ``link_support(p).any(axis=3)`` (shared by the MILP and the heuristics, so that a
    heuristic plan is a MILP plan).
    """
    p = problem
    radio_allowed = np.einsum("stm,smk->stk", p.mode_allowed.astype(np.int32),
                              p.mode_radio.astype(np.int32)) > 0
    support = (p.rate_cap_bps(with_eta=False) > 0) & radio_allowed[:, :, None, :]
    need_s = np.maximum(p.min_pass_s, p.setup_time_s)            # (S, K)
    if np.any(need_s > 0):
        passes = find_passes(p.visible)
        view_s = np.zeros(len(passes))
        for i in range(len(passes)):
            view_s[i] = p.visible[passes.satellite[i], passes.start[i]:passes.stop[i], passes.station[i]].sum() * p.step_s
        idx = passes.index                                         # (S, T, G)
        pass_view = np.where(idx >= 0, view_s[np.maximum(idx, 0)], 0.0) if len(passes) else np.zeros(idx.shape)
        long_enough = pass_view[..., None] >= need_s[:, None, None, :]
        strictly = pass_view[..., None] > p.setup_time_s[:, None, None, :]
        support &= long_enough & strictly
    return support
