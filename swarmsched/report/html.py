"""``report.html``: one self-contained page a team can show (no network access needed).

Inline CSS, figures as inline base64 PNG (``data:`` URIs), no script, no external link, so
the file opens the same from a laptop, an e-mail attachment or an air-gapped operations
room.  Sections: the summary (per satellite, from the replay), the compare table when one is
given, the four figures of :mod:`swarmsched.report.figures` (mode Gantt with eclipse and
pass shading, SoC, both data buffers, rates), the used passes, the orbital timeline table
and every note and assumption of the plan.
"""
from __future__ import annotations

import base64
import html
import io
from datetime import datetime, timezone

import numpy as np

from swarmsched import __version__
from swarmsched.constants import J_PER_WH
from swarmsched.judge.check import verdict_text
from swarmsched.judge.status import is_clean
from swarmsched.ops.assumptions import assumption_lines
from swarmsched.report.figures import plan_figures

__all__ = ["report_html", "COMMAND_ORDER_NOTE"]

#: The slice order rule in one sentence (:mod:`swarmsched.report.commands`).
COMMAND_ORDER_NOTE = ("commands.csv flies each step's duty cycles as time slices: consuming modes first, "
                      "then charging modes (model order), with the radio modes laid over the station's view; "
                      "consecutive slices of a mode are merged.")

_CSS = """
body{font-family:-apple-system,Segoe UI,Helvetica,Arial,sans-serif;margin:24px auto;padding:0 16px;max-width:1240px;
color:#1b1b1b;line-height:1.4}
h1{font-size:1.6em;margin-bottom:0}h2{font-size:1.25em;border-bottom:1px solid #ccc;padding-bottom:3px;
margin-top:1.6em}.sub{color:#555;margin-top:2px}
table{border-collapse:collapse;margin:8px 0;font-size:0.8em}
th,td{border:1px solid #d0d0d0;padding:3px 5px;text-align:right;white-space:nowrap}th{background:#f1f3f5}
td.l,th.l{text-align:left}tr:nth-child(even) td{background:#fafafa}
.ok{color:#1a7f37;font-weight:600}.bad{color:#b42318;font-weight:600}
img{max-width:100%;border:1px solid #e3e3e3;margin:6px 0}
.kpi{display:inline-block;margin:6px 18px 6px 0}.kpi b{font-size:1.35em;display:block}
ul.notes li{margin:3px 0}.scroll{max-height:520px;overflow:auto;border:1px solid #eee}
"""


def _esc(x) -> str:
    return html.escape(str(x), quote=True)


def _fmt(x, digits: int = 3) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, (float, np.floating)):
        return "-" if not np.isfinite(x) else f"{x:,.{digits}f}"
    return str(x)


def table_html(rows: list[dict], columns: list[tuple], left: tuple[str, ...] = ()) -> str:
    """An HTML table of ``rows`` with ``columns = [(key, header[, decimals]), ...]`` (3 decimals by default)."""
    cols = [(c[0], c[1], c[2] if len(c) > 2 else 3) for c in columns]
    head = "".join(f'<th class="{"l" if k in left else ""}">{_esc(h)}</th>' for k, h, _ in cols)
    body = []
    for r in rows:
        cells = "".join(f'<td class="{"l" if k in left else ""}">{_esc(_fmt(r.get(k), d))}</td>' for k, _, d in cols)
        body.append(f"<tr>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def figure_png_base64(fig, dpi: int = 100) -> str:
    """A matplotlib figure as a base64 PNG (the figure is closed)."""
    import matplotlib.pyplot as plt
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=dpi)
    finally:
        plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _summary_section(summ: dict, trace, pass_rows: list[dict]) -> str:
    status = summ["status"]
    cls = "ok" if is_clean(status) and summ["violations"] == 0 and not summ.get("relaxation") else "bad"
    kpis = [("downlinked", f"{summ['downlinked_bits'] / 1e6:,.3f} Mbit"),
            ("status", f'<span class="{cls}">{_esc(status)}</span>'),
            ("min SoC", f"{100 * summ['min_soc']:.2f} %"), ("final SoC", f"{100 * summ['final_soc']:.2f} %"),
            ("violations", str(summ["violations"])),
            ("passes used", f"{sum(r['used'] for r in pass_rows)} / {len(pass_rows)}")]
    if summ.get("bound_bits") is not None:
        kpis.insert(1, ("solver bound" + (" (guaranteed)" if summ.get("robust") else ""),
                        f"{summ['bound_bits'] / 1e6:,.3f} Mbit"))
    rob = summ.get("robust")
    if rob:
        kpis.insert(1, (f"guaranteed if any {rob['budget']} passes are lost",
                        f"{rob['guaranteed_bits'] / 1e6:,.3f} Mbit"))
        kpis.insert(1, ("nominal", f"{rob['nominal_bits'] / 1e6:,.3f} Mbit"))
    if summ.get("relaxation"):
        kpis.insert(1, ("plan", '<span class="bad">relaxation: a bound, not a plan to fly</span>'))
    top = "".join(f'<div class="kpi">{_esc(k)}<b>{v}</b></div>' for k, v in kpis)
    rows = []
    for name, v in summ["per_satellite"].items():
        rows.append({"satellite": name, "mbit": v["downlinked_bits"] / 1e6, "soc0": 100 * v["initial_soc"],
                     "socmin": 100 * v["min_soc"], "soc1": 100 * v["final_soc"],
                     "passes": f"{sum(r['used'] for r in pass_rows if r['satellite'] == name)}"
                               f" / {sum(1 for r in pass_rows if r['satellite'] == name)}"})
    cols = [("satellite", "satellite"), ("mbit", "downlinked [Mbit]"), ("soc0", "initial SoC [%]", 2),
            ("socmin", "min SoC [%]", 2), ("soc1", "final SoC [%]", 2), ("passes", "passes used")]
    timing = (f"<p class='sub'>build {summ['build_seconds']:.2f} s, solve {summ['solve_seconds']:.2f} s; "
              "every figure on this page comes from the simulator's replay of the plan.</p>")
    return f"<h2>Summary</h2>{top}{table_html(rows, cols, left=('satellite',))}{timing}"


def _compare_section(compare_rows: list[dict] | None) -> str:
    if not compare_rows:
        return ""
    keys = list(compare_rows[0].keys())
    cols = [(k, k) for k in keys]
    return f"<h2>Plans compared</h2>{table_html(compare_rows, cols, left=tuple(k for k in keys if k in ('plan', 'status')))}"


def _assumptions_section(summ: dict) -> str:
    """What the plan assumed (element-set ages, start state, frozen span, rule, judge);
    a warning stands out."""
    a = summ.get("assumptions")
    if not a:
        return ""
    items = "".join((f"<li><strong>{_esc(x)}</strong></li>" if x.startswith("WARNING") or "PAST THE" in x
                     else f"<li>{_esc(x)}</li>") for x in assumption_lines(a, per_satellite=True))
    return f"<h2>What this plan assumed</h2><ul class='notes'>{items}</ul>"


def _figures_section(built, schedule, trace) -> str:
    titles = {"modes.png": "Modes flown (UTC), eclipses and passes shaded",
              "energy.png": "Battery: energy [Wh] and state of charge [%]",
              "data.png": "Data: raw and downlink buffers, downlinked [Mbit]",
              "rates.png": "Collection, processing and downlink rates [bit/s]"}
    figs = plan_figures(built, schedule, trace)
    parts = ["<h2>Timeline</h2>"]
    for name in ("modes.png", "energy.png", "data.png", "rates.png"):
        data = figure_png_base64(figs[name])
        parts.append(f"<h3>{_esc(titles[name])}</h3><img alt='{_esc(name)}' src='data:image/png;base64,{data}'>")
    return "".join(parts)


def _passes_section(pass_rows: list[dict]) -> str:
    used = [r | {"mbit": r["bits"] / 1e6, "wh": r["energy_j"] / J_PER_WH} for r in pass_rows if r["used"]]
    cols = [("satellite", "satellite"), ("station", "station"), ("aos_utc", "AOS (UTC)"), ("los_utc", "LOS (UTC)"),
            ("aos_azimuth_deg", "AOS az [deg]", 1), ("max_azimuth_deg", "max az [deg]", 1),
            ("max_elevation_deg", "max el [deg]", 1), ("los_azimuth_deg", "LOS az [deg]", 1), ("radio", "radio"),
            ("rate_bps", "rate [bit/s]", 0), ("mbit", "data [Mbit]"), ("wh", "energy [Wh]"),
            ("margin_db", "margin [dB]", 1)]
    table = table_html(used, cols, left=("satellite", "station", "aos_utc", "los_utc", "radio"))
    return (f"<h2>Passes used ({len(used)} of {len(pass_rows)})</h2>"
            f"<p class='sub'>all passes with look angles: passes.csv; calendar: passes.ics</p>"
            f"<div class='scroll'>{table}</div>")


def _timeline_section(timeline_rows: list[dict]) -> str:
    if not timeline_rows:
        return ""
    duty = [k for k in timeline_rows[0] if k.startswith("duty_pct.")
            and max(r[k] for r in timeline_rows) > 0.05]
    cols = ([("satellite", "satellite"), ("orbit", "orbit"), ("start_utc", "start (UTC)"), ("duration_s", "length [s]", 0)]
            + [(k, f"{k.split('.', 1)[1]} [%]", 1) for k in duty]
            + [("generated_wh", "generated [Wh]", 2), ("used_wh", "used [Wh]", 2), ("curtailed_wh", "curtailed [Wh]", 2),
               ("mbit", "downlinked [Mbit]"), ("soc_pct", "SoC at end [%]", 2)])
    rows = [r | {"mbit": r["bits"] / 1e6, "soc_pct": 100 * r["soc_end"]} for r in timeline_rows]
    return ("<h2>Orbital timeline</h2><p class='sub'>per orbit from the ascending node; duty of the modes flown "
            "(the others are 0); timeline.csv has every mode</p>"
            f"<div class='scroll'>{table_html(rows, cols, left=('satellite', 'start_utc'))}</div>")


def _flyable_note(check, checked: bool) -> str:
    """The flyable verdict of ``swarmsched check`` (:mod:`swarmsched.judge.check`)."""
    if not checked:
        return ""
    return verdict_text(check)


def plan_notes(built, schedule, trace, summ: dict, command_rows: list[dict] | None = None,
               check=None) -> list[str]:
    """Every note and assumption that qualifies the plan's figures, one sentence each."""
    sc = built.scenario
    p = built.problem
    notes = [f"scenario {sc.name}: {getattr(sc, 'description', '') or ''}".rstrip(": "),
             f"horizon {p.horizon_s / 3600:g} h from {built.times_utc[0]:%Y-%m-%d %H:%M:%S} UTC in {p.n_steps} steps "
             f"of {p.step_s:g} s",
             f"method {schedule.method}, fidelity {schedule.fidelity}, status {summ['status']}",
             f"perpetuity: {summ.get('perpetual_label', schedule.perpetual)}"]
    if summ.get("relaxation"):
        notes.append(f"relaxation: {summ['relaxation']}; a bound, not a plan to fly (no commands.csv or passes.ics)")
    if getattr(schedule, "end_energy_j", None) is not None:
        need = np.asarray(schedule.end_energy_j, float) / built.problem.battery_capacity_j
        steady = (getattr(schedule, "info", {}) or {}).get("steady_state_energy_j")
        notes.append("end energy at least " + ", ".join(f"{100 * x:.1f} %" for x in need) + " SoC"
                     + ("" if steady is None else " (the lower of the start and the steady-state level "
                        + ", ".join(f"{100 * e / c:.1f} %" for e, c in zip(steady, built.problem.battery_capacity_j))
                        + ")"))
    start_soc = trace.energy_j[:, 0] / built.problem.battery_capacity_j
    for s, e in enumerate(sc.spacecraft):
        given = f"; the scenario's state is {100 * e.soc0:.1f} %" if abs(start_soc[s] - e.soc0) > 5e-4 else ""
        notes.append(f"{e.name}: model {e.model.name} ({e.model_path}), initial SoC {100 * start_soc[s]:.1f} %"
                     + (f" (the {summ.get('perpetual_label')} start{given})" if given else ""))
    notes.append("data-rate factor per radio: " + ", ".join(f"{k} {v:g}" for k, v in built.f_dr.items()))
    notes += list(built.notes)
    notes += [n for n in summ.get("notes", []) if n.startswith("link law:")]
    if schedule.reason:
        notes.append(f"solver: {schedule.reason}")
    info = getattr(schedule, "info", {}) or {}
    for k in ("perpetuity", "perpetual", "end_energy_j"):
        if k in info:
            notes.append(f"{k}: {info[k]}")
    notes.append(COMMAND_ORDER_NOTE)
    notes.append(_flyable_note(check, bool(command_rows)))
    kinds: dict[str, int] = {}
    for v in trace.violations:
        kinds[v.kind] = kinds.get(v.kind, 0) + 1
    if kinds:
        notes.append("replay violations: " + ", ".join(f"{k} x{n}" for k, n in sorted(kinds.items())))
    return [n for n in notes if n]


def report_html(built, schedule, trace, summ: dict, pass_rows: list[dict], timeline_rows: list[dict],
                compare_rows: list[dict] | None = None, generated_utc: datetime | None = None,
                command_rows: list[dict] | None = None, check=None) -> str:
    """The whole page (see the module docstring).

    Parameters
    ----------
    built, schedule, trace : the plan (``swarmsched.problem.build.build``, ``solve``, ``simulate``)
    summ : :func:`swarmsched.report.tables.summary` of the plan
    pass_rows, timeline_rows : :func:`~swarmsched.report.tables.pass_rows`,
        :func:`~swarmsched.report.tables.timeline_rows` of the plan
    compare_rows : optional rows of a comparison of plans (one dict per plan, shown as given)
    generated_utc : the time printed in the header (now when None)
    command_rows : :func:`~swarmsched.report.commands.command_rows` of the plan
    check : :func:`swarmsched.judge.check.check_built_plan` of those commands: the flyable verdict
        (None with command rows: not checked, the horizon is too long for the 1 s check)
    """
    when = (generated_utc or datetime.now(timezone.utc)).strftime("%Y-%m-%d %H:%M UTC")
    title = f"{summ['instance']}: {summ['method']} / {summ['fidelity']}"
    notes = "".join(f"<li>{_esc(n)}</li>" for n in plan_notes(built, schedule, trace, summ, command_rows, check))
    verdict = _flyable_note(check, bool(command_rows))
    css = "sub" if check is None else ("ok" if check.flyable else "bad")
    verdict_html = f"<p class='{css}'>{_esc(verdict)}</p>" if verdict else ""
    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>{_esc(title)}</title><style>{_CSS}</style></head><body>"
            f"<h1>{_esc(title)}</h1><p class='sub'>swarmsched {__version__}, generated {when}</p>{verdict_html}"
            f"{_summary_section(summ, trace, pass_rows)}{_assumptions_section(summ)}{_compare_section(compare_rows)}"
            f"{_figures_section(built, schedule, trace)}{_passes_section(pass_rows)}"
            f"{_timeline_section(timeline_rows)}<h2>Notes and assumptions</h2><ul class='notes'>{notes}</ul>"
            "</body></html>\n")
