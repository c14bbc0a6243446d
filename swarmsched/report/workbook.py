"""The power budget as the team's spreadsheet (seed 000 Sec. VII, Fig. 18), with openpyxl.

Sheets:

* ``Loads``     components x modes: each component's power and voltage line, a cell per mode
                with the power drawn there (blank when off); per mode the load per voltage
                line, the subtotal, the contingency and the total.
* ``Timelines`` every timeline of the sequence: its segments (mode, duty %, load), the
                orbit-average load, and the duty cycle per mode.
* ``SoC``       per step of the run: time, orbit, timeline, generation, demand, stored energy
                and SoC, with a line chart of the SoC.
* ``Verdict``   the run's settings and verdict (power-positive, reason, min/final SoC,
                time to depletion).

The numbers are those of the budget run (:func:`swarmsched.power.budget.budget`); the
workbook holds values, not formulas, so it shows what the program computed.
:func:`real_budget_workbook` writes the same sheets for a sequence flown on the real orbit
(``budget --orbit real``, :func:`swarmsched.conops.planner.real_budget`): the ``SoC`` and
``Verdict`` sheets then come from the simulator's replay, step by step and orbit by orbit
(UTC of each step and ascending node, eclipse and pass minutes).
"""
from __future__ import annotations

from swarmsched.conops.table import orbit_rows
from swarmsched.constants import J_PER_WH
from swarmsched.files import write_atomic
from swarmsched.power.loads import mode_loads, orbit_average_load_w
from swarmsched.power.timelines import timelines_from_model

__all__ = ["budget_workbook", "real_budget_workbook"]


def _bold_last_row(ws) -> None:
    from openpyxl.styles import Font
    for cell in ws[ws.max_row]:
        cell.font = Font(bold=True)


def _key_values(ws, rows) -> None:
    """``(key, value)`` rows, keys in bold."""
    from openpyxl.styles import Font
    for key, value in rows:
        ws.append([key, value])
        ws[ws.max_row][0].font = Font(bold=True)


def _soc_chart(ws, title: str) -> None:
    """A line chart of the SoC column (9) against the time column (2), beside the table."""
    from openpyxl.chart import LineChart, Reference
    chart = LineChart()
    chart.title = title
    chart.y_axis.title = "SoC [%]"
    chart.x_axis.title = "time [min]"
    chart.y_axis.scaling.min, chart.y_axis.scaling.max = 0, 100
    chart.add_data(Reference(ws, min_col=9, min_row=1, max_row=ws.max_row), titles_from_data=True)
    chart.set_categories(Reference(ws, min_col=2, min_row=2, max_row=ws.max_row))
    chart.width, chart.height = 24, 10
    ws.add_chart(chart, "K2")


def _loads_sheet(ws, model, loads, contingency: float) -> None:
    modes = list(loads)
    ws.append(["component", "voltage line", "power [W]"] + modes)
    _bold_last_row(ws)
    for comp in model.components:
        row = [comp.name, "unspecified" if comp.voltage_v is None else f"{comp.voltage_v:g} V", comp.power_w]
        row += [comp.power_w if comp.name in loads[m].components else None for m in modes]
        ws.append(row)
    ws.append([])
    lines = sorted({line for ml in loads.values() for line in ml.by_voltage_w})
    for line in lines:
        ws.append([f"load on {line} [W]", line, None]
                  + [loads[m].by_voltage_w.get(line, 0.0) / (1.0 + contingency) for m in modes])
    ws.append(["subtotal [W]", None, None] + [loads[m].load_w / (1.0 + contingency) for m in modes])
    ws.append(["contingency [fraction]", None, None] + [contingency] * len(modes))
    ws.append(["total with contingency [W]", None, None] + [loads[m].load_w for m in modes])
    _bold_last_row(ws)
    ws.column_dimensions["A"].width = 30


def _timelines_sheet(ws, sequence, timelines, loads) -> None:
    from openpyxl.styles import Font

    ws.append(["timeline", "segment", "mode", "duty [%]", "load [W]", "attitude"])
    _bold_last_row(ws)
    for name in dict.fromkeys(sequence):
        tl = timelines[name]
        for j, seg in enumerate(tl.segments):
            ws.append([name, j + 1, seg.mode, seg.duty_pct, loads[seg.mode].load_w,
                       seg.attitude or loads[seg.mode].profile])
        ws.append([name, "orbit average", None, 100.0, orbit_average_load_w(loads, tl.duty_by_mode_pct), None])
        ws[ws.max_row][1].font = Font(bold=True)
        for mode, pct in tl.duty_by_mode_pct.items():
            ws.append([name, "duty cycle", mode, pct, loads[mode].load_w, None])
        ws.append([])
    ws.column_dimensions["A"].width = 42


def _soc_sheet(ws, run) -> None:
    tr = run.trace
    n = run.steps_per_orbit
    ws.append(["step", "time [min]", "orbit", "timeline", "generation [Wh]", "demand [Wh]", "used [Wh]",
               "stored at end [Wh]", "SoC at end [%]"])
    _bold_last_row(ws)
    ws.append([0, 0.0, None, None, None, None, None, float(tr.stored_wh[0]), float(100 * tr.soc[0])])
    for k in range(tr.generated_wh.size):
        orbit = k // n
        ws.append([k + 1, (k + 1) * run.step_s / 60.0, orbit + 1, run.orbits[orbit].timeline,
                   float(tr.generated_wh[k]), float(tr.demand_wh[k]), float(tr.used_wh[k]),
                   float(tr.stored_wh[k + 1]), float(100 * tr.soc[k + 1])])
    _soc_chart(ws, "Battery state of charge")


def _verdict_sheet(ws, run, title: str, settings) -> None:
    v = run.verdict
    rows = [
        ("spacecraft", title), ("beta [deg]", settings.beta_deg), ("mission year", settings.year),
        ("battery capacity [Wh]", run.settings["capacity_wh"]), ("battery floor [Wh]", run.settings["floor_wh"]),
        ("array peak [W]", run.settings["array_peak_w"]), ("orbit period [min]", run.settings["period_s"] / 60.0),
        ("steps per orbit", run.steps_per_orbit), ("sequence", ", ".join(run.timelines)),
        ("min SoC [%]", 100 * run.min_soc), ("final SoC [%]", 100 * run.final_soc),
        ("depth of discharge [%]", 100 * run.trace.depth_of_discharge),
        ("power-positive", "yes" if v.power_positive else "no"), ("reason", v.reason),
        ("hours to depletion", v.hours_to_depletion), ("depletion basis", v.depletion_basis),
        ("steady-state min SoC [%]", 100 * v.steady_min_soc),
    ]
    _key_values(ws, rows)
    ws.append([])
    ws.append(["orbit", "timeline", "generated [Wh]", "used [Wh]", "margin [Wh]", "min SoC [%]", "end SoC [%]"])
    _bold_last_row(ws)
    for o in run.orbits:
        ws.append([o.orbit, o.timeline, o.generated_wh, o.used_wh, o.margin_wh, 100 * o.min_soc, 100 * o.end_soc])
    ws.column_dimensions["A"].width = 26
    ws.column_dimensions["B"].width = 42


#: Number formats by the unit a column's header names (first match), for float cells.
_FORMATS = (("[%]", "0.00"), ("[fraction]", "0.000"), ("[min]", "0.0"), ("[station min]", "0.0"),
            ("[wh]", "0.000"), ("[w]", "0.000"), ("[s]", "0.0"))


def _format_numbers(wb) -> None:
    """Give every numeric cell a number format by its column's unit, and float cells their value
    to 12 significant figures (7.92, not the 7.920000000000001 of float arithmetic).

    A row whose filled cells are all text is a header row: it names the units of the rows
    below it, column by column, until the next header row.
    """
    for ws in wb.worksheets:
        units: dict[int, str] = {}
        for row in ws.iter_rows():
            filled = [c for c in row if c.value is not None]
            if filled and all(isinstance(c.value, str) for c in filled):
                units = {c.column: str(c.value).lower() for c in filled}
                continue
            for c in filled:
                if isinstance(c.value, bool) or not isinstance(c.value, (int, float)):
                    continue
                if isinstance(c.value, int):
                    c.number_format = "0"
                    continue
                c.value = float(f"{c.value:.12g}") + 0.0
                header = units.get(c.column, "")
                c.number_format = next((f for unit, f in _FORMATS if unit in header), "0.000")


def budget_workbook(path, model, run, timelines: dict, settings, *, title: str = "") -> None:
    """Write the budget workbook of ``run`` to ``path`` (atomically; module docstring).

    Parameters
    ----------
    model : SpacecraftModel
    run : BudgetRun of :func:`swarmsched.power.budget.budget`
    timelines : name -> Timeline (those of the sequence at least)
    settings : the BudgetSettings of the run
    """
    from openpyxl import Workbook

    contingency = float(model.contingency if settings.contingency is None else settings.contingency)
    loads = mode_loads(model, settings.contingency)
    wb = Workbook()
    ws = wb.active
    ws.title = "Verdict"
    _verdict_sheet(ws, run, title or model.name, settings)
    _loads_sheet(wb.create_sheet("Loads"), model, loads, contingency)
    _timelines_sheet(wb.create_sheet("Timelines"), run.timelines, timelines, loads)
    _soc_sheet(wb.create_sheet("SoC"), run)
    _format_numbers(wb)
    write_atomic(path, writer=lambda tmp: wb.save(tmp))


def _real_soc_sheet(ws, cp, result) -> None:
    """Per step of the replay: UTC, orbit, timeline, generation, demand, stored energy, SoC."""
    from datetime import timedelta

    import numpy as np

    p = result.problem or cp.problem
    tr, duty, dt = result.trace, result.schedule.duty, p.step_s
    gen_wh = (duty[0] * p.solar_w[0]).sum(axis=1) * dt / J_PER_WH
    demand_wh = (duty[0] * p.load_stm_w[0]).sum(axis=1) * dt / J_PER_WH
    orb = cp.orbits[0]
    orbit_of = np.full(gen_wh.size, -1)
    for o in range(len(orb)):
        orbit_of[int(orb.start[o]):int(orb.stop[o])] = o
    ws.append(["step", "time [min]", "UTC at end", "orbit", "timeline", "generation [Wh]", "demand [Wh]",
               "stored at end [Wh]", "SoC at end [%]"])
    _bold_last_row(ws)
    ws.append([0, 0.0, cp.start_utc.strftime("%Y-%m-%dT%H:%M:%SZ"), None, None, None, None,
               float(tr.energy_j[0, 0] / J_PER_WH), float(100 * tr.soc[0, 0])])
    for k in range(gen_wh.size):
        o = int(orbit_of[k])
        ws.append([k + 1, (k + 1) * dt / 60.0, (cp.start_utc + timedelta(seconds=(k + 1) * dt)).strftime("%Y-%m-%dT%H:%M:%SZ"),
                   o if o >= 0 else None, result.plan[0][o] if o >= 0 else None,
                   float(gen_wh[k]), float(demand_wh[k]), float(tr.energy_j[0, k + 1] / J_PER_WH),
                   float(100 * tr.soc[0, k + 1])])
    _soc_chart(ws, "Battery state of charge (replay on the real orbit)")


def _real_verdict_sheet(ws, cp, result, title: str) -> None:
    """The run's settings and verdict, then one row per orbit (the orbital timeline table)."""
    p = result.problem or cp.problem
    f = result.figures
    rows = [
        ("spacecraft", title), ("orbit", "real (the scenario's orbit, dates and passes)"),
        ("start (UTC)", cp.start_utc.strftime("%Y-%m-%dT%H:%M:%SZ")),
        ("battery capacity [Wh]", float(p.battery_capacity_j[0] / J_PER_WH)),
        ("battery floor [Wh]", float(p.battery_min_j[0] / J_PER_WH)), ("step [s]", float(p.step_s)),
        ("sequence", ", ".join(result.plan[0])),
        ("min SoC [%]", 100 * f["min_soc"][0]), ("final SoC [%]", 100 * f["end_soc"][0]),
        ("violations in the replay", f["violations"]),
        ("power-positive", "yes" if f.get("power_positive") else "no"),
    ]
    _key_values(ws, rows)
    ws.append([])
    ws.append(["orbit", "timeline", "node (UTC)", "eclipse [min]", "passes [station min]", "generated [Wh]",
               "used [Wh]", "min SoC [%]", "end SoC [%]", "science [Mbit]", "downlinked [Mbit]"])
    _bold_last_row(ws)
    for r in orbit_rows(cp, result):
        passes = ", ".join(f"{x['station']} {x['minutes']:.1f}" for x in r["passes"]) or "-"
        ws.append([r["orbit"], r["timeline"], r["node_utc"], r["eclipse_min"], passes, r["generated_wh"],
                   r["used_wh"], r["min_soc_pct"], r["end_soc_pct"], r["science_mbit"], r["downlinked_mbit"]])
    ws.column_dimensions["A"].width = 26
    ws.column_dimensions["B"].width = 42


def real_budget_workbook(path, cp, result, *, title: str = "") -> None:
    """Write the budget workbook of a sequence replayed on the real orbit to ``path`` (atomically).

    Parameters
    ----------
    cp : ConopsProblem of :func:`swarmsched.conops.planner.real_budget` (one satellite)
    result : its replayed PlanResult (``trace``, ``schedule`` and ``figures`` set)
    """
    from openpyxl import Workbook

    model = cp.built.scenario.spacecraft[0].model
    loads = mode_loads(model, None)
    wb = Workbook()
    ws = wb.active
    ws.title = "Verdict"
    _real_verdict_sheet(ws, cp, result, title or cp.problem.satellite_names[0])
    _loads_sheet(wb.create_sheet("Loads"), model, loads, float(model.contingency))
    _timelines_sheet(wb.create_sheet("Timelines"), result.plan[0], timelines_from_model(model), loads)
    _real_soc_sheet(wb.create_sheet("SoC"), cp, result)
    _format_numbers(wb)
    write_atomic(path, writer=lambda tmp: wb.save(tmp))
