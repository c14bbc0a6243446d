"""``swarmsched replay``: a plan's predicted state of charge and buffers beside telemetry
(:mod:`swarmsched.ops.replay`).  Exit 0 within the threshold, 1 beyond it, 2 bad input."""
from __future__ import annotations

from typing import Optional

import typer

from swarmsched.cli.app import app
from swarmsched.cli.solve import _console, parse_duration
from swarmsched.errors import InputError
from swarmsched.files import check_output_path
from swarmsched.jsonout import dumps


@app.command()
def replay(
    plan_dir: str = typer.Argument(..., help="a folder written by solve --out"),
    telemetry: Optional[str] = typer.Option(None, "--telemetry", help="telemetry CSV / JSON records (satellite,utc,soc[,raw_bits,processed_bits])"),
    threshold: float = typer.Option(5.0, "--threshold", help="SoC difference beyond which the plan has drifted [points]"),
    plot: Optional[str] = typer.Option(None, "--plot", help="also a PNG: predicted and measured SoC, their difference"),
    as_json: bool = typer.Option(False, "--json", help="print the comparison as JSON (docs/json-schema/replay.json)"),
    export_telemetry: Optional[str] = typer.Option(None, "--export-telemetry", help="write the plan's own prediction as a telemetry CSV instead (rehearsals, tests)"),
    every: str = typer.Option("10m", "--every", help="--export-telemetry: sample interval (90s, 10m)"),
    soc_offset: float = typer.Option(0.0, "--soc-offset", help="--export-telemetry: SoC moved by this [points]"),
    soc_drift: float = typer.Option(0.0, "--soc-drift", help="--export-telemetry: and by this per day from the start [points/day]"),
    span: Optional[str] = typer.Option(None, "--span", help="--export-telemetry: only the plan's first span (1d; default: all of it)"),
) -> None:
    """Compare a plan's predicted SoC and buffers with telemetry: max, RMS, bias, first excess."""
    from swarmsched.ops import replay as rp
    if export_telemetry is not None:
        check_output_path("--export-telemetry", export_telemetry)
        n = rp.export_telemetry(plan_dir, export_telemetry, parse_duration(every, "--every"), soc_offset, soc_drift,
                                parse_duration(span, "--span") if span else None)
        print(f"written: {export_telemetry} ({n} rows; SoC {soc_offset:+g} points {soc_drift:+g} points/day "
              "from the plan's replay)")
        return
    if telemetry is None:
        raise InputError.one("--telemetry", "telemetry file", None, "--telemetry FILE (or --export-telemetry FILE)")
    if not (threshold > 0):
        raise InputError.one("--threshold", "threshold", threshold, "SoC points > 0")
    if plot is not None:
        check_output_path("--plot", plot)
    doc, series = rp.compare_telemetry(plan_dir, telemetry, threshold)
    if plot is not None:
        rp.replay_figure(doc, series, plot)
    if as_json:
        print(dumps(doc, allow_nan=False))
    else:
        _print(doc, _console())
    if not doc["within_threshold"]:
        raise typer.Exit(code=1)


def _print(doc: dict, con) -> None:
    from rich.markup import escape
    from rich.table import Table
    t = Table(title=escape(f"{doc['plan']} against {doc['telemetry']['file']} (threshold {doc['threshold_points']:g} "
                           "SoC points)"))
    for c in ("satellite", "rows", "max |diff| [pt]", "RMS [pt]", "bias [pt]", "first beyond threshold",
              "raw max |diff| [Mbit]", "processed max |diff| [Mbit]"):
        t.add_column(escape(c), justify="left" if c == "satellite" else "right")
    f = lambda x, k=1.0, fmt=".2f": "-" if x is None else format(x / k, fmt)
    for name, v in doc["satellites"].items():
        s = v["soc_points"]
        t.add_row(name, str(v["rows"]), f(s["max_abs"]), f(s["rms"]), f(s["bias"], fmt="+.2f"),
                  v["first_exceeds_utc"] or "-", f((v["raw_bits"] or {}).get("max_abs"), 1e6, ".3f"),
                  f((v["processed_bits"] or {}).get("max_abs"), 1e6, ".3f"))
    con.print(t)
    skipped = doc["skipped_rows"]
    if any(skipped.values()):
        con.print(f"rows not compared: {skipped['outside_plan']} outside the plan's span, "
                  f"{skipped['unknown_satellite']} of satellites it does not fly")
    if doc["reason"]:
        con.print(escape(f"reason: {doc['reason']}"))
    con.print("within the threshold" if doc["within_threshold"] else "BEYOND the threshold: the prediction drifts")
