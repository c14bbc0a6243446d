"""`Schedule`: the decisions of a plan, per satellite and step (dense arrays)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Schedule"]


@dataclass
class Schedule:
    """Decisions per step, as produced by any method, replayed by `simulate`.

    Attributes
    ----------
    duty : (S, T, M) fraction of each step spent in each mode [-]
    tx_time : (S, T, G, K) fraction of the step radio k transmits to station g [-]
    bits : (S, T, G, K) bits sent to station g over radio k in the step [bit]
    tx_energy_j : (S, T, G, K) transmit energy [J], only for ``link == "shannon"``
    processed_bits, collected_bits : (S, T) [bit]
    mode_processed_bits, mode_collected_bits : (S, T, M) [bit] or None: the same per
        mode slice (the slice that spends the processing energy); None spreads the
        step's total over the processing (collecting) modes in proportion to duty
    initial_energy_j, initial_raw_bits, initial_downlink_bits : (S,) or None: where
        the plan starts (a cyclic plan chooses them); None: the problem's
    perpetual : "sustain" | "cyclic" | "from-start" | "off", the perpetuity rule it was made under
    end_energy_j : (S,) [J] or None: energy each battery must end with (the ``sustain``
        level, or a caller's end energy); the judges check it
    pass_used : (S, T, G, K) bool, True at the first step of each pass used
        (pays the radio's set-up energy there)
    link : "linear" (Eq. 9) or "shannon" (conic)
    status : one of swarmsched.judge.status.STATUSES (``has_plan`` there: whether it comes with a plan)
    objective_bits : the method's own count of downlinked bits (the simulator's
        replay is what gets reported)
    bound_bits : an upper bound on the optimum (LP: its objective; MILP: HiGHS's
        dual bound), None for greedy
    """

    duty: np.ndarray
    tx_time: np.ndarray
    bits: np.ndarray
    processed_bits: np.ndarray
    collected_bits: np.ndarray
    pass_used: np.ndarray
    method: str
    status: str = "optimal"
    link: str = "linear"
    tx_energy_j: np.ndarray | None = None
    objective_bits: float = float("nan")
    bound_bits: float | None = None
    mip_gap: float | None = None
    build_seconds: float = 0.0
    solve_seconds: float = 0.0
    fidelity: str = "topological"
    reason: str = ""
    info: dict = field(default_factory=dict)
    mode_processed_bits: np.ndarray | None = None
    mode_collected_bits: np.ndarray | None = None
    initial_energy_j: np.ndarray | None = None
    initial_raw_bits: np.ndarray | None = None
    initial_downlink_bits: np.ndarray | None = None
    perpetual: str = "off"
    violations: list = field(default_factory=list)
    end_energy_j: np.ndarray | None = None

    def copy_as(self, method: str, status: str, reason: str = "", **changes) -> "Schedule":
        """The same decisions under another method name and status (e.g. a MILP that
        kept its start plan at a time limit)."""
        from dataclasses import replace
        info = dict(self.info)
        info.update(changes.pop("info", {}))
        info["plan_from"] = self.method
        return replace(self, method=method, status=status, reason=reason, info=info, **changes)

    def start_state(self, problem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(energy_j, raw_bits, downlink_bits)`` (S,) the plan starts from."""
        pick = lambda mine, theirs: np.asarray(theirs if mine is None else mine, float).copy()
        return (pick(self.initial_energy_j, problem.battery_initial_j),
                pick(self.initial_raw_bits, problem.raw_initial_bits),
                pick(self.initial_downlink_bits, problem.downlink_initial_bits))

    def slice_bits(self, problem, which: str) -> np.ndarray:
        """Processed or collected bits per mode slice (S, T, M) [bit] (``which``: processed | collected)."""
        per_mode = self.mode_processed_bits if which == "processed" else self.mode_collected_bits
        if per_mode is not None:
            return np.asarray(per_mode, float)
        total = np.asarray(self.processed_bits if which == "processed" else self.collected_bits, float)
        flag = problem.mode_processes if which == "processed" else problem.mode_collects
        w = np.asarray(self.duty, float) * flag[:, None, :]
        sw = w.sum(axis=2, keepdims=True)
        share = np.where(sw > 0, w / np.where(sw > 0, sw, 1.0), 0.0)
        return total[..., None] * share

    @classmethod
    def idle(cls, problem, method: str, status: str, reason: str = "", **kw) -> "Schedule":
        """A plan that does nothing but sit in the best-net-power allowed mode."""
        S, T, M, G, K = (problem.n_sat, problem.n_steps, problem.n_modes,
                         problem.n_stations, problem.n_radios)
        net = np.where(problem.mode_allowed, problem.net_power_w, -np.inf)
        best = np.argmax(net, axis=2)
        duty = np.zeros((S, T, M))
        np.put_along_axis(duty, best[..., None], 1.0, axis=2)
        z4 = np.zeros((S, T, G, K))
        return cls(duty=duty, tx_time=z4, bits=z4.copy(), processed_bits=np.zeros((S, T)),
                   collected_bits=np.zeros((S, T)), pass_used=np.zeros((S, T, G, K), bool),
                   method=method, status=status, reason=reason, objective_bits=0.0, **kw)

    #: Decision arrays written by :meth:`to_npz_bytes` (None ones are left out).
    _ARRAYS = ("duty", "tx_time", "bits", "processed_bits", "collected_bits", "pass_used", "tx_energy_j",
               "mode_processed_bits", "mode_collected_bits", "initial_energy_j", "initial_raw_bits",
               "initial_downlink_bits")
    _TEXTS = ("method", "status", "link", "fidelity", "reason", "perpetual")

    def to_npz_bytes(self) -> bytes:
        """The decisions as a NumPy ``.npz`` archive (bytes; ``schedule.npz`` of ``solve --out``),
        re-loadable with :meth:`from_npz` to replay, keep or compare a plan."""
        import io
        arrays = {k: np.asarray(getattr(self, k)) for k in self._ARRAYS if getattr(self, k) is not None}
        arrays.update({k: np.array(str(getattr(self, k))) for k in self._TEXTS})
        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)
        return buf.getvalue()

    @classmethod
    def from_npz(cls, path) -> "Schedule":
        """The schedule written by :meth:`to_npz_bytes`."""
        with np.load(path, allow_pickle=False) as z:
            values = {k: z[k] for k in cls._ARRAYS if k in z.files}
            values.update({k: str(z[k]) for k in cls._TEXTS if k in z.files})
        values["pass_used"] = np.asarray(values["pass_used"], bool)
        return cls(**values)
