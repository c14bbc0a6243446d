"""Tables of a replayed plan: schedule.csv, passes.csv, timeline.csv and the summary dict.

Every number comes from the replay (:func:`swarmsched.judge.simulate` -> ``Trace``), except
the decisions themselves (duty per mode, transmit time), which are the schedule's, and
the solver's bound and gap, which are labelled as such.
"""
from __future__ import annotations

import csv
import io
import json
from datetime import timedelta

import numpy as np

from swarmsched.constants import J_PER_WH
from swarmsched.geometry.timegrid import iso_utc, iso_utc_ms
from swarmsched.jsonout import SCHEMA_VERSION, strict
from swarmsched.judge.status import relaxation_of
from swarmsched.problem.fidelity import at_fidelity
from swarmsched.report.passes import pass_margin_db, window_look_angles
from swarmsched.program.families import PERPETUAL_LABELS

__all__ = ["SCHEMA_VERSION", "summary", "schedule_rows", "schedule_csv", "pass_rows", "timeline_rows", "ascending_node_orbits",
           "rows_to_csv", "SUMMARY_KEYS"]

#: Keys of a plan's summary (``solve --json``, ``summary.json``), in order.
SUMMARY_KEYS = ("schema_version", "instance", "method", "fidelity", "perpetual", "perpetual_label", "exclusivity",
                "status", "reason", "relaxation", "judge",
                "downlinked_bits", "utility", "bound_bits", "mip_gap", "data", "per_satellite", "initial_soc",
                "min_soc", "final_soc", "violations", "violation_list", "build_seconds", "solve_seconds", "notes")


#: The note a plan of the Shannon link (``conic``) carries: a different link law, not a bound.
SHANNON_NOTE = ("link law: Shannon (B log2(1 + c P / B), transmit power a decision; fixed-rate stations get the "
                "curve through their operating point): a different link law from the linear link of lp and milp, "
                "not a bound on them")


def _iso(dt) -> str:
    return iso_utc(dt)


def _iso_ms(dt) -> str:
    return iso_utc_ms(dt)


def _seen(built, schedule):
    """The problem as the schedule's fidelity sees it (the maximum model averages power)."""
    return at_fidelity(built.problem, schedule.fidelity)


def _num(x):
    if x is None:
        return None
    x = float(x)
    return x if np.isfinite(x) else None


def exclusivity_of(schedule) -> str:
    """How the plan shared stations: ``none`` below the actualized fidelity (no station
    exclusivity), else ``step`` or ``contact`` (:data:`swarmsched.program.families.EXCLUSIVITY`;
    the fleet decomposition always shares per contact, the heuristics per step)."""
    if schedule.fidelity != "actualized":
        return "none"
    return (schedule.info or {}).get("exclusivity") or ("contact" if schedule.method == "decompose" else "step")


def summary(instance: str, built, schedule, trace, *, judge: str = "step", fine=None) -> dict:
    """The summary of a plan (keys :data:`SUMMARY_KEYS`; figures from the replay).

    Overall ``initial_soc``, ``min_soc`` and ``final_soc`` are the lowest over the
    satellites (the binding spacecraft); per-satellite values are in ``per_satellite``.
    ``min_soc`` includes the lowest point inside each step.  ``data`` is the data balance
    (collected, processed, downlinked, on board at start and end).  ``fine`` is the fine
    replay's summary, when it ran (``judge`` says which replay the headline figures
    come from).
    """
    p = _seen(built, schedule)
    cap = p.battery_capacity_j
    per = {}
    for s, name in enumerate(p.satellite_names):
        per[name] = {"downlinked_bits": float(trace.bits[s].sum()), "min_soc": float(trace.min_soc[s]),
                     "final_soc": float(trace.soc[s, -1]), "initial_soc": float(trace.soc[s, 0]),
                     "collected_bits": float(trace.collected_bits[s].sum()),
                     "processed_bits": float(trace.processed_bits[s].sum()),
                     "onboard_end_bits": float(trace.raw_bits[s, -1] + trace.downlink_buffer_bits[s, -1])}
    out = {
        "schema_version": SCHEMA_VERSION,
        "instance": instance,
        "method": schedule.method,
        "fidelity": schedule.fidelity,
        "perpetual": schedule.perpetual,
        "perpetual_label": PERPETUAL_LABELS.get(schedule.perpetual, schedule.perpetual),
        "exclusivity": exclusivity_of(schedule),
        "status": schedule.status,
        "reason": schedule.reason,
        "relaxation": relaxation_of(schedule),
        "judge": judge,
        "downlinked_bits": float(trace.downlinked_bits),
        "utility": float(trace.utility),
        "bound_bits": _num(schedule.bound_bits),
        "mip_gap": _num(schedule.mip_gap),
        "data": trace.data_balance(),
        "per_satellite": per,
        "initial_soc": float((trace.energy_j[:, 0] / cap).min()),
        "min_soc": float(trace.min_soc.min()),
        "final_soc": float(trace.soc[:, -1].min()),
        "violations": int(len(trace.violations)),
        "violation_list": list(schedule.violations),
        "build_seconds": float(built.build_seconds + schedule.build_seconds),
        "solve_seconds": float(schedule.solve_seconds),
        "notes": list(built.notes) + ([SHANNON_NOTE] if getattr(schedule, "link", "linear") == "shannon" else []),
    }
    if fine is not None:
        # the fine replay (1 s, geometry recomputed) is the judge: its figures are the
        # headline, the step replay's stay beside them
        out["step"] = {k: out[k] for k in ("downlinked_bits", "min_soc", "final_soc", "violations")}
        out["fine"] = fine
        out["downlinked_bits"] = float(fine["downlinked_bits"])
        out["min_soc"] = float(min(fine["min_soc"]))
        out["final_soc"] = float(min(fine["final_soc"]))
        out["violations"] = int(fine["violations"]) + out["step"]["violations"]
    return out


def schedule_columns(built, schedule, trace) -> dict[str, np.ndarray]:
    """The columns of :func:`schedule_rows`, as arrays of S x T values (satellite-major)."""
    p = _seen(built, schedule)
    S, T = p.n_sat, p.n_steps
    per_station = trace.bits.sum(axis=3)                   # (S, T, G)
    flat = lambda a: np.asarray(a, float).reshape(S * T)   # noqa: E731
    cols: dict[str, np.ndarray] = {
        "satellite": np.repeat(np.asarray(p.satellite_names, dtype=object), T),
        "step": np.tile(np.arange(T), S),
        "time_utc": np.tile(np.asarray([_iso(t) for t in built.times_utc[:T]], dtype=object), S),
        "end_utc": np.tile(np.asarray([_iso(t + timedelta(seconds=p.step_s)) for t in built.times_utc[:T]],
                                      dtype=object), S)}
    for m, mode in enumerate(p.mode_names):
        cols[f"duty.{mode}"] = np.round(flat(schedule.duty[:, :T, m]), 9) + 0.0   # + 0.0: no -0.0
    for g, st in enumerate(p.station_names):
        cols[f"bits.{st}"] = flat(per_station[:, :T, g])
    cols.update({"solar_w": flat((schedule.duty * p.solar_w).sum(axis=2)[:, :T]),
                 "load_w": flat((schedule.duty * p.load_stm_w).sum(axis=2)[:, :T]),
                 "processed_bits": flat(trace.processed_bits[:, :T]),
                 "collected_bits": flat(trace.collected_bits[:, :T]),
                 "net_energy_j": flat(trace.net_energy_j[:, :T]), "curtailed_j": flat(trace.curtailed_j[:, :T]),
                 "energy_end_j": flat(trace.energy_j[:, 1:T + 1]), "soc_end": flat(trace.soc[:, 1:T + 1]),
                 "raw_end_bits": flat(trace.raw_bits[:, 1:T + 1]),
                 "downlink_buffer_end_bits": flat(trace.downlink_buffer_bits[:, 1:T + 1])})
    return cols


def schedule_rows(built, schedule, trace) -> list[dict]:
    """One row per satellite and step: time, duty per mode, bits per station, energy, SoC, buffers.

    ``time_utc`` is the step's start, ``end_utc`` its end; ``energy_end_j``, ``soc_end``,
    ``raw_end_bits`` and ``downlink_buffer_end_bits`` are at the end of the step.
    """
    cols = schedule_columns(built, schedule, trace)
    names = list(cols)
    lists = [cols[n].tolist() for n in names]
    return [dict(zip(names, values)) for values in zip(*lists)]


def schedule_csv(built, schedule, trace) -> str:
    """:func:`schedule_rows` as CSV text, written column-wise (the same text as ``rows_to_csv``)."""
    cols = schedule_columns(built, schedule, trace)
    lists = [cols[n].tolist() for n in cols]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(list(cols))
    w.writerows(zip(*lists))
    return buf.getvalue()


def listed_rates(problem) -> list[float]:
    """Every discrete rate any radio lists [bit/s] (empty for continuous-rate radios)."""
    return sorted({float(r) for rates in (problem.rates_bps or []) for r in rates})


def clean_rate(rate_bps: float, listed: list[float] = ()) -> float:
    """A rate [bit/s] as a table gives it: the listed rate it equals to 1e-9 relative, else 9
    significant figures (``2000000.0``, not the ``1999999.9999999998`` of bits / seconds)."""
    rate_bps = float(rate_bps)
    for r in listed:
        if abs(rate_bps - r) <= 1e-9 * abs(r):
            return r
    return float(f"{rate_bps:.9g}") + 0.0


def whole_bits(bits: float) -> int:
    """A number of bits as a whole number of bits (``218994140``, not ``218994140.0000025``)."""
    return int(round(float(bits)))


def _fixed_rate(built, problem) -> np.ndarray:
    """(G, K) bool: the station receives the radio at a fixed rate (no link budget)."""
    out = np.zeros((problem.n_stations, problem.n_radios), bool)
    for g, st in enumerate(built.scenario.ground_stations):
        for k, radio in enumerate(problem.radio_names):
            out[g, k] = radio in st.fixed_rate_bps
    return out


def pass_rows(built, schedule, trace) -> list[dict]:
    """One row per access window: where to point, whether it is used, what it carries.

    Columns: ``satellite, station, aos_utc, los_utc, duration_s``; antenna pointing
    ``aos_azimuth_deg, aos_elevation_deg, max_utc, max_azimuth_deg, max_elevation_deg,
    los_azimuth_deg, los_elevation_deg`` (:func:`swarmsched.report.passes.window_look_angles`);
    ``used`` (more than one bit carried), ``radio`` (the radios that carried bits), ``tx_s``
    (transmit time), ``rate_bps`` (bits over transmit time, 0 if unused), ``bits``,
    ``energy_j`` (the transmitters' draw over the transmit time) and ``margin_db`` (the lowest
    Eb/N0 margin at the rate flown, :func:`swarmsched.report.passes.pass_margin_db`; empty
    for an unused pass or a fixed-rate station).
    """
    p = _seen(built, schedule)
    dt = p.step_s
    listed = listed_rates(p)
    start = built.times_utc[0]
    sat_i = {n: i for i, n in enumerate(p.satellite_names)}
    st_i = {n: i for i, n in enumerate(p.station_names)}
    tx = np.minimum(np.clip(schedule.tx_time, 0, None), p.visible[..., None])
    fixed = _fixed_rate(built, p)
    rows = []
    for w in built.windows:
        s, g = sat_i[w.satellite], st_i[w.station]
        a = (w.aos_utc - start).total_seconds()
        b = (w.los_utc - start).total_seconds()
        k0 = max(int(np.floor(a / dt)), 0)
        k1 = min(int(np.ceil(b / dt)), p.n_steps)
        bits_k = trace.bits[s, k0:k1, g, :].sum(axis=0)          # (K,)
        tx_s = tx[s, k0:k1, g, :].sum(axis=0) * dt                # (K,)
        energy = float((tx_s * p.tx_power_w[s]).sum())
        bits = float(bits_k.sum())
        used = bits > 1.0  # more than one bit: solver round-off is not a pass
        t_on = float(tx_s.sum())
        look = window_look_angles(built.geometry, w)
        margin = pass_margin_db(p, s, g, slice(k0, k1), trace.bits[s, :, g, :], tx[s, :, g, :], fixed[g])
        rows.append({"satellite": w.satellite, "station": w.station, "aos_utc": _iso_ms(w.aos_utc),
                     "los_utc": _iso_ms(w.los_utc), "duration_s": float(w.duration_s),
                     "aos_azimuth_deg": look.aos_azimuth_deg, "aos_elevation_deg": look.aos_elevation_deg,
                     "max_utc": _iso_ms(look.max_utc), "max_azimuth_deg": look.max_azimuth_deg,
                     "max_elevation_deg": float(w.max_elevation_deg),
                     "los_azimuth_deg": look.los_azimuth_deg, "los_elevation_deg": look.los_elevation_deg,
                     "used": used,
                     "radio": "+".join(p.radio_names[k] for k in range(p.n_radios) if bits_k[k] > 1.0),
                     "tx_s": t_on, "rate_bps": clean_rate(bits / t_on, listed) if used and t_on > 0 else 0.0,
                     "bits": whole_bits(bits), "energy_j": energy if used else 0.0,
                     "margin_db": margin if used else None})
    return rows


def ascending_node_orbits(r_eci_km: np.ndarray) -> np.ndarray:
    """Orbit number of every step (S, T): +1 at each ascending node (z from < 0 to >= 0).

    Orbit 0 is the part before the first node in the horizon.
    """
    z = np.asarray(r_eci_km)[..., 2]
    up = (z[:, 1:] >= 0) & (z[:, :-1] < 0)
    return np.concatenate([np.zeros((z.shape[0], 1), int), np.cumsum(up, axis=1)], axis=1)


def timeline_rows(built, schedule, trace) -> list[dict]:
    """The orbital timeline of a plan: per satellite and orbit (from the ascending node),
    duty % per mode, generated / used / curtailed Wh, bits, SoC at the orbit's end."""
    p = _seen(built, schedule)
    dt = p.step_s
    orbit = ascending_node_orbits(built.geometry.r_eci_km)
    gen = (schedule.duty * p.solar_w).sum(axis=2) * dt
    use = (schedule.duty * p.load_stm_w).sum(axis=2) * dt + p.processing_j_per_bit[:, None] * trace.processed_bits
    use = use + (np.asarray(schedule.pass_used, bool) * p.setup_energy_j[:, None, None, :]).sum(axis=(2, 3))
    bits = trace.bits.sum(axis=(2, 3))
    rows = []
    for s, sat in enumerate(p.satellite_names):
        for o in np.unique(orbit[s]):
            k = np.flatnonzero(orbit[s] == o)
            a, b = int(k[0]), int(k[-1]) + 1
            n = b - a
            row = {"satellite": sat, "orbit": int(o), "start_utc": _iso(built.times_utc[a]),
                   "duration_s": n * dt, "full_orbit": bool(0 < o < orbit[s, -1])}
            for m, mode in enumerate(p.mode_names):
                row[f"duty_pct.{mode}"] = round(100.0 * float(schedule.duty[s, a:b, m].sum()) / n, 6)
            row.update({"generated_wh": float(gen[s, a:b].sum()) / J_PER_WH,
                        "used_wh": float(use[s, a:b].sum()) / J_PER_WH,
                        "curtailed_wh": float(trace.curtailed_j[s, a:b].sum()) / J_PER_WH,
                        "bits": float(bits[s, a:b].sum()), "soc_end": float(trace.soc[s, b])})
            rows.append(row)
    return rows


def rows_to_csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    if not rows:
        return ""
    w = csv.DictWriter(buf, fieldnames=list(rows[0].keys()), lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def dumps(obj) -> str:
    return json.dumps(strict(obj), indent=2, allow_nan=False)
