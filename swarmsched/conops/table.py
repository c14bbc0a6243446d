"""The orbital timeline table of a plan (the design-review table), from the replay.

One row per satellite and orbit: orbit number, satellite, UTC of the ascending node, timeline,
eclipse minutes, passes (station, minutes in view), generated and used energy [Wh], lowest and
end SoC [%], science measured and downlinked [Mbit], utility [value-Mbit]; then a summary row
per satellite and one for the swarm.  Every number is the replay's
(:func:`swarmsched.judge.simulate`) or the geometry's.
"""
from __future__ import annotations

import csv
import io

import numpy as np

from swarmsched.constants import J_PER_WH
from swarmsched.jsonout import SCHEMA_VERSION

__all__ = ["orbit_rows", "summary_rows", "to_markdown", "to_csv", "plan_document", "COLUMNS"]

COLUMNS = ["orbit", "satellite", "node_utc", "timeline", "eclipse_min", "passes", "generated_wh", "used_wh",
           "min_soc_pct", "end_soc_pct", "science_mbit", "downlinked_mbit", "utility"]


def _passes(p, s, a, b) -> list:
    out = []
    for g in range(p.n_stations):
        minutes = float(p.visible[s, a:b, g].sum()) * p.step_s / 60.0
        if minutes > 0:
            out.append({"station": p.station_names[g], "minutes": round(minutes, 2)})
    return out


def orbit_rows(cp, result) -> list[dict]:
    """The per-orbit rows of a replayed plan (``result.trace`` set by ``planner.evaluate``)."""
    p = result.problem or cp.problem
    sched, tr = result.schedule, result.trace
    dt = p.step_s
    gen_j = (sched.duty * p.solar_w).sum(axis=2) * dt
    use_j = (sched.duty * p.load_stm_w).sum(axis=2) * dt
    want = (sched.duty * cp.science_bps).sum(axis=2) * dt
    want_v = (sched.duty * cp.science_bps * cp.value_per_bit[:, None, :]).sum(axis=2) * dt
    ratio = np.divide(tr.collected_bits, want, out=np.zeros_like(want), where=want > 0)
    value = want_v * ratio
    down = tr.bits.sum(axis=(2, 3))
    share = np.minimum(1.0, np.divide(down.sum(axis=1), tr.collected_bits.sum(axis=1),
                                      out=np.zeros(p.n_sat), where=tr.collected_bits.sum(axis=1) > 0))
    rows = []
    for s in range(p.n_sat):
        orb = cp.orbits[s]
        for o in range(len(orb)):
            a, b = int(orb.start[o]), int(orb.stop[o])
            rows.append({
                "orbit": o, "satellite": p.satellite_names[s],
                "node_utc": cp.node_utc(s, o).strftime("%Y-%m-%dT%H:%M:%SZ"),
                "timeline": result.plan[s][o],
                "eclipse_min": round(float((1.0 - cp.sunlit[s, a:b]).sum()) * dt / 60.0, 2),
                "passes": _passes(p, s, a, b),
                "generated_wh": float(gen_j[s, a:b].sum() / J_PER_WH),
                "used_wh": float(use_j[s, a:b].sum() / J_PER_WH),
                "min_soc_pct": float(100.0 * tr.soc[s, a:b + 1].min()),
                "end_soc_pct": float(100.0 * tr.soc[s, b]),
                "science_mbit": float(tr.collected_bits[s, a:b].sum() / 1e6),
                "downlinked_mbit": float(down[s, a:b].sum() / 1e6),
                "utility": float(value[s, a:b].sum() * share[s] / 1e6),
            })
    return rows


def _total(rows: list[dict], label: str, satellite: str) -> dict:
    return {
        "orbit": label, "satellite": satellite, "node_utc": "", "timeline": f"{len(rows)} orbits",
        "eclipse_min": round(sum(r["eclipse_min"] for r in rows), 2),
        "passes": [{"station": "all", "minutes": round(sum(x["minutes"] for r in rows for x in r["passes"]), 2)}],
        "generated_wh": sum(r["generated_wh"] for r in rows), "used_wh": sum(r["used_wh"] for r in rows),
        "min_soc_pct": min(r["min_soc_pct"] for r in rows), "end_soc_pct": float("nan") if satellite == "swarm"
        else rows[-1]["end_soc_pct"],
        "science_mbit": sum(r["science_mbit"] for r in rows), "downlinked_mbit": sum(r["downlinked_mbit"] for r in rows),
        "utility": sum(r["utility"] for r in rows),
    }


def summary_rows(rows: list[dict]) -> list[dict]:
    """A total row per satellite and one for the swarm."""
    sats = list(dict.fromkeys(r["satellite"] for r in rows))
    out = [_total([r for r in rows if r["satellite"] == s], "total", s) for s in sats]
    out.append(_total(rows, "total", "swarm"))
    return out


def _cell(key, value) -> str:
    if key == "passes":
        return "; ".join(f"{x['station']} {x['minutes']:.1f}" for x in value) or "-"
    if isinstance(value, float):
        if np.isnan(value):
            return ""
        return f"{value:.1f}" if key.endswith("_min") or key.endswith("_pct") else f"{value:.2f}"
    return str(value)


_HEAD = {"orbit": "orbit", "satellite": "satellite", "node_utc": "node (UTC)", "timeline": "timeline",
         "eclipse_min": "eclipse [min]", "passes": "passes [station min]", "generated_wh": "generated [Wh]",
         "used_wh": "used [Wh]", "min_soc_pct": "min SoC [%]", "end_soc_pct": "end SoC [%]",
         "science_mbit": "science [Mbit]", "downlinked_mbit": "downlinked [Mbit]", "utility": "utility [value-Mbit]"}


def to_markdown(rows: list[dict], totals: list[dict]) -> str:
    """The table as GitHub Markdown (the summary rows in bold)."""
    lines = ["| " + " | ".join(_HEAD[c] for c in COLUMNS) + " |",
             "|" + "|".join("---:" if c not in ("satellite", "node_utc", "timeline", "passes") else "---"
                            for c in COLUMNS) + "|"]
    for r in rows:
        lines.append("| " + " | ".join(_cell(c, r[c]) for c in COLUMNS) + " |")
    for r in totals:
        lines.append("| " + " | ".join(f"**{_cell(c, r[c])}**" if _cell(c, r[c]) else "" for c in COLUMNS) + " |")
    return "\n".join(lines) + "\n"


def to_csv(rows: list[dict], totals: list[dict]) -> str:
    """The table as CSV (passes as ``station minutes; ...``)."""
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(COLUMNS)
    for r in rows + totals:
        w.writerow([_cell(c, r[c]) if c == "passes" else r[c] for c in COLUMNS])
    return buf.getvalue()


def plan_document(cp, result, rows: list[dict], totals: list[dict], assumptions: dict) -> dict:
    """The JSON of a replayed plan (``conops --json``, ``conops.json``): method, status and
    reason, seconds, the MILP's objective and bound [value-bits] and gap, the replay's
    figures, the orbit and total rows, what it assumed and the notes of the build."""
    return {"schema_version": SCHEMA_VERSION, "method": result.method, "status": result.status, "reason": result.reason,
            "build_seconds": result.build_seconds, "solve_seconds": result.solve_seconds,
            "objective": result.objective, "bound": result.bound, "mip_gap": result.mip_gap,
            "figures": result.figures, "orbits": rows, "totals": totals, "assumptions": assumptions,
            "notes": list(cp.notes)}
