"""What a plan assumed, carried with it: ``summary.json`` (``assumptions``), ``report.html``
and the console summary.

* the element sets: per spacecraft its kind (TLE, OMM, mean elements), where it was read
  from, its epoch and its age at the start and at the end of the horizon, and whether the
  horizon ends past :data:`PROPAGATION_SPAN_DAYS` from the epoch (a warning);
* ``--allow-stale``, the start state (the scenario's, a telemetry file with its age, or the
  kept plan's prediction), the frozen span, the perpetuity rule and the judge.
"""
from __future__ import annotations

import os
from datetime import timedelta

from swarmsched.geometry.timegrid import iso_utc
from swarmsched.scenario.orbit_spec import (
    ALLOW_STALE_ENV,
    ELEMENT_SET_MAX_AGE_DAYS,
    element_set_epoch,
)

__all__ = ["PROPAGATION_SPAN_DAYS", "PERPETUITY_MEANING", "FLEET_LINES", "element_set_ages", "plan_assumptions",
           "assumption_lines"]

#: Span from the epoch over which an SGP4 element set of a LEO satellite is trusted [day]:
#: the limit at which loading refuses an element set (two weeks; the along-track error then
#: reaches tens to hundreds of km, see ``ELEMENT_SET_MAX_AGE_DAYS``).  A horizon that ends
#: further from the epoch propagates the orbit past what the element set can say, however
#: fresh it was at the start.
PROPAGATION_SPAN_DAYS = ELEMENT_SET_MAX_AGE_DAYS

#: What each perpetuity rule asks of the plan's end.
PERPETUITY_MEANING = {
    "sustain": "starts as given; ends with at least the lower of its start energy and the steady-state level "
               "(the start energy of the cyclic optimum)",
    "cyclic": "the start energy and buffers are chosen unless the start is given (scenario, telemetry or a kept "
              "plan); the horizon ends with at least them",
    "from-start": "starts as given; ends with at least the start energy",
    "off": "no condition on the end state",
    "per row": "each row's own rule, stated beside it",
}


def element_set_ages(scenario) -> list[dict]:
    """Per spacecraft: element-set kind, source, epoch, age at start and end [day], past the span."""
    start = scenario.start_utc
    end = start + timedelta(seconds=float(scenario.duration_s))
    out = []
    for sc in scenario.spacecraft:
        o = sc.orbit
        epoch = element_set_epoch(o)
        row = {"satellite": sc.name, "kind": o.kind, "source": o.from_file or "inline", "epoch_utc": None,
               "age_at_start_days": None, "age_at_end_days": None, "beyond_propagation_span": False}
        if o.kind == "elements":
            epoch = getattr(o.elements, "epoch_utc", None)
        if epoch is not None:
            row["epoch_utc"] = iso_utc(epoch)
            row["age_at_start_days"] = (start - epoch).total_seconds() / 86400.0
            row["age_at_end_days"] = (end - epoch).total_seconds() / 86400.0
            worst = max(abs(row["age_at_start_days"]), abs(row["age_at_end_days"]))
            row["beyond_propagation_span"] = bool(o.kind != "elements" and worst > PROPAGATION_SPAN_DAYS)
        out.append(row)
    return out


def plan_assumptions(scenario, *, perpetual: str, judge: str, state=None, frozen=None,
                     allow_stale: bool | None = None) -> dict:
    """The ``assumptions`` block of a plan (plain JSON) with its ``warnings``."""
    if allow_stale is None:
        allow_stale = os.environ.get(ALLOW_STALE_ENV, "") not in ("", "0")
    sets = element_set_ages(scenario)
    warnings = []
    for r in sets:
        if r["beyond_propagation_span"]:
            warnings.append(f"{r['satellite']}: the {r['kind'].upper()} of epoch {r['epoch_utc']} is "
                            f"{r['age_at_start_days']:.1f} days old at the start and {r['age_at_end_days']:.1f} at the "
                            f"end of the horizon, past the {PROPAGATION_SPAN_DAYS:g}-day propagation span: "
                            "the passes planned may not be the ones flown")
    if state is not None:
        start_state = {"source": "telemetry", **state.as_dict()}
    elif frozen is not None:
        start_state = {"source": "kept plan's prediction", "file": frozen.previous.folder}
    else:
        fixed = [sc.name for sc in scenario.spacecraft if sc.initial_soc is not None]
        start_state = {"source": "scenario" if fixed else "model (battery initial_soc)",
                       "initial_soc": {sc.name: float(sc.soc0) for sc in scenario.spacecraft}}
    return {"element_sets": sets, "propagation_span_days": PROPAGATION_SPAN_DAYS, "allow_stale": bool(allow_stale),
            "start_state": start_state, "frozen": None if frozen is None else frozen.as_dict(),
            "perpetuity": {"rule": perpetual, "meaning": PERPETUITY_MEANING.get(perpetual, "")},
            "judge": judge, "warnings": warnings}


#: A fleet of more satellites than this is summarised on the console: counts and ranges,
#: each satellite's line in ``summary.json``.
FLEET_LINES = 6


def _element_set_lines(sets: list[dict]) -> list[str]:
    lines = []
    for r in sets:
        if r["age_at_start_days"] is None:
            lines.append(f"{r['satellite']}: {r['kind']} ({r['source']})")
        else:
            lines.append(f"{r['satellite']}: {r['kind']} ({r['source']}), epoch {r['epoch_utc']}, age "
                         f"{r['age_at_start_days']:.2f} d at start, {r['age_at_end_days']:.2f} d at end"
                         + (" - PAST THE PROPAGATION SPAN" if r["beyond_propagation_span"] else ""))
    return lines


def _fleet_element_set_lines(sets: list[dict]) -> list[str]:
    """One line per kind and source of element set: how many, their ages, how many past the span."""
    groups: dict = {}
    for r in sets:
        groups.setdefault((r["kind"], r["source"]), []).append(r)
    lines = []
    for (kind, source), rows in groups.items():
        ages = [(r["age_at_start_days"], r["age_at_end_days"]) for r in rows if r["age_at_start_days"] is not None]
        text = f"element sets: {len(rows)} satellites, {kind} ({source})"
        if ages:
            text += (f", age {min(a for a, _ in ages):.2f}-{max(a for a, _ in ages):.2f} d at start, "
                     f"up to {max(b for _, b in ages):.2f} d at end")
        past = sum(r["beyond_propagation_span"] for r in rows)
        lines.append(text + (f" - {past} PAST THE PROPAGATION SPAN" if past else "") + " (each in summary.json)")
    return lines


def assumption_lines(a: dict, *, per_satellite: bool | None = None) -> list[str]:
    """The assumptions as short lines for the console and the report; ``per_satellite``
    (default: at most :data:`FLEET_LINES` satellites) gives a line per satellite, else a
    fleet's counts and ranges."""
    sets = a["element_sets"]
    if per_satellite is None:
        per_satellite = len(sets) <= FLEET_LINES
    lines = _element_set_lines(sets) if per_satellite else _fleet_element_set_lines(sets)
    if a["allow_stale"]:
        lines.append("--allow-stale: element sets past the age limit were accepted")
    st = a["start_state"]
    if st["source"] == "telemetry":
        lines.append(f"start state: {st['file']} (oldest row taken {st['max_state_age_s'] / 3600:.2f} h before "
                     f"the start; limit {st['max_age_s'] / 3600:g} h)")
    elif st["source"] == "kept plan's prediction":
        lines.append(f"start state: the prediction of the kept plan {st['file']}")
    elif per_satellite or not st["initial_soc"]:
        lines.append("start state: " + ", ".join(f"{k} SoC {100 * v:.1f} %" for k, v in st["initial_soc"].items())
                     + f" ({st['source']})")
    else:
        soc = list(st["initial_soc"].values())
        lines.append(f"start state: {len(soc)} satellites, SoC {100 * min(soc):.1f}-{100 * max(soc):.1f} % "
                     f"({st['source']}; each in summary.json)")
    if a["frozen"]:
        f = a["frozen"]
        lines.append(f"frozen span: {f['start_utc']} to {f['end_utc']} ({f['steps']} steps) flies the commands of "
                     f"{f['from']} unchanged (hatched in the report's figures)")
    lines.append(f"perpetuity: {a['perpetuity']['rule']} ({a['perpetuity']['meaning']}); judge: {a['judge']} replay")
    warnings = a["warnings"]
    if per_satellite or len(warnings) <= FLEET_LINES:
        lines += [f"WARNING: {w}" for w in warnings]
    else:
        lines += [f"WARNING: {w}" for w in warnings[:FLEET_LINES]]
        lines.append(f"WARNING: and {len(warnings) - FLEET_LINES} more (each in summary.json)")
    return lines
