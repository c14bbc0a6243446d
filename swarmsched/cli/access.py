"""``swarmsched access INSTANCE`` (windows, eclipses, beta) and ``swarmsched geometry INSTANCE``."""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer

from swarmsched.cli.app import app
from swarmsched.errors import InputError
from swarmsched.files import check_output_path, write_atomic
from swarmsched.geometry import compute_geometry, geometry_frame
from swarmsched.geometry.timegrid import iso_utc
from swarmsched.jsonout import dumps, versioned
from swarmsched.scenario import load_scenario


def _load_geometry(instance: str):
    scenario = load_scenario(instance)
    return scenario, compute_geometry(scenario, progress=True)


#: Columns of ``access --csv`` (the windows of ``--json``, in this order).
WINDOW_COLUMNS = ("satellite", "station", "aos_utc", "los_utc", "duration_s", "max_elevation_deg",
                  "max_elevation_utc", "aos_azimuth_deg", "max_elevation_azimuth_deg", "los_azimuth_deg",
                  "sunlit", "sunlit_fraction")


def _window_row(w) -> dict:
    return {"satellite": w.satellite, "station": w.station, "aos_utc": iso_utc(w.aos_utc),
            "los_utc": iso_utc(w.los_utc), "duration_s": round(w.duration_s, 1),
            "max_elevation_deg": round(w.max_elevation_deg, 3),
            "max_elevation_utc": iso_utc(w.max_elevation_utc) if w.max_elevation_utc else None,
            "aos_azimuth_deg": round(w.aos_azimuth_deg, 2),
            "max_elevation_azimuth_deg": round(w.max_elevation_azimuth_deg, 2),
            "los_azimuth_deg": round(w.los_azimuth_deg, 2), "sunlit": bool(w.sunlit),
            "sunlit_fraction": round(w.sunlit_fraction, 4)}


def access_report(geo) -> dict:
    """The ``--json`` document of ``swarmsched access`` (docs/json-schema/access.json)."""
    beta = {}
    for i, name in enumerate(geo.satellite_names):
        b = geo.beta_deg[i]
        ok = b[~(b != b)]
        beta[name] = ({"min": round(float(ok.min()), 3), "max": round(float(ok.max()), 3)}
                      if ok.size else {"min": None, "max": None})
    return versioned({
        "start_utc": iso_utc(geo.grid.start_utc),
        "end_utc": iso_utc(geo.grid.end_utc),
        "satellites": [{"name": n, "tle": list(t)} for n, t in zip(geo.satellite_names, geo.tles)],
        "stations": [{"name": s.name, "lat_deg": s.lat_deg, "lon_deg": s.lon_deg,
                      "altitude_m": s.altitude_m, "min_elevation_deg": s.min_elevation_deg}
                     for s in geo.stations],
        "windows": [_window_row(w) for w in geo.windows],
        "eclipses": [{"satellite": e.satellite, "entry_utc": iso_utc(e.entry_utc),
                      "exit_utc": iso_utc(e.exit_utc), "duration_s": round(e.duration_s, 1)}
                     for e in geo.eclipses],
        "target_passes": [{"satellite": p.satellite, "target": p.target, "entry_utc": iso_utc(p.entry_utc),
                           "exit_utc": iso_utc(p.exit_utc), "duration_s": round(p.duration_s, 1)}
                          for p in geo.target_passes],
        "beta_deg": beta,
    })


def _print_tables(geo, report: dict) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    console = Console()
    if console.width < 140:          # pipes and CI get 80 columns: keep the times whole
        console = Console(width=140)
    t = Table(title=f"Access windows {report['start_utc']} .. {report['end_utc']}")
    for col in ("satellite", "station", "AOS (UTC)", "LOS (UTC)", "duration [s]", "max el [deg]",
                "az AOS/max/LOS [deg]", "sunlit"):
        t.add_column(escape(col), justify="right" if "[" in col else "left")
    for w in report["windows"]:
        t.add_row(w["satellite"], w["station"], w["aos_utc"], w["los_utc"],
                  f"{w['duration_s']:.0f}", f"{w['max_elevation_deg']:.1f}",
                  f"{w['aos_azimuth_deg']:.0f} / {w['max_elevation_azimuth_deg']:.0f} / {w['los_azimuth_deg']:.0f}",
                  "yes" if w["sunlit"] else "no")
    console.print(t)
    e = Table(title=f"Eclipses ({geo.shadow_model} shadow; edge = Sun centre on the Earth's limb)")
    for col in ("satellite", "entry (UTC)", "exit (UTC)", "duration [s]"):
        e.add_column(escape(col), justify="right" if "[" in col else "left")
    for row in report["eclipses"]:
        e.add_row(row["satellite"], row["entry_utc"], row["exit_utc"], f"{row['duration_s']:.0f}")
    console.print(e)
    b = Table(title="Beta angle over the horizon")
    for col in ("satellite", "min [deg]", "max [deg]"):
        b.add_column(escape(col), justify="right" if "[" in col else "left")
    for name, r in report["beta_deg"].items():
        b.add_row(name, *("-" if r[k] is None else f"{r[k]:.2f}" for k in ("min", "max")))
    console.print(b)
    if report["target_passes"]:
        z = Table(title="Target-zone passes (sub-satellite point inside the zone)")
        for col in ("satellite", "target", "entry (UTC)", "exit (UTC)", "duration [s]"):
            z.add_column(escape(col), justify="right" if "[" in col else "left")
        for p in report["target_passes"]:
            z.add_row(p["satellite"], p["target"], p["entry_utc"], p["exit_utc"], f"{p['duration_s']:.0f}")
        console.print(z)
    bad = (geo.error_code != 0).any(axis=1)
    for name, flag in zip(geo.satellite_names, bad):
        if flag:
            console.print(f"[yellow]warning[/]: {name}: sgp4 failed on some samples "
                          "(decayed or invalid orbit); they are treated as no access")


@app.command()
def access(
    instance: str = typer.Argument(..., help="scenario file (instances/*.yaml)"),
    as_json: bool = typer.Option(False, "--json", help="print one JSON document on stdout (docs/json-schema/access.json)"),
    csv: Optional[Path] = typer.Option(None, "--csv", help="also write the windows table to this CSV file"),
) -> None:
    """Access windows (AOS, LOS, max elevation, azimuths, sunlight), eclipses, target passes, beta.

    --json prints one document {schema_version, start_utc, end_utc, satellites: [{name, tle}],
    stations, windows, eclipses, target_passes, beta_deg: {SAT: {min, max}}}; each TLE is
    the one propagated. A window's azimuths are from North through East at AOS, maximum
    elevation and LOS; sunlit says whether the satellite is in sunlight at the maximum.
    """
    if as_json and csv is not None:
        raise InputError.one("--csv", "", str(csv), "either --json or --csv, not both")
    if csv is not None:
        if csv.suffix.lower() != ".csv":
            raise InputError.one("--csv", "", str(csv), "a file name ending in .csv")
        check_output_path("--csv", csv)
    _, geo = _load_geometry(instance)
    report = access_report(geo)
    if as_json:
        sys.stdout.write(dumps(report, indent=2) + "\n")
        return
    if csv is not None:
        import pandas as pd

        frame = pd.DataFrame(report["windows"], columns=list(WINDOW_COLUMNS))
        write_atomic(csv, writer=lambda tmp: frame.to_csv(tmp, index=False))
    _print_tables(geo, report)
    if csv is not None:
        print(f"wrote {len(report['windows'])} windows to {csv}", file=sys.stderr)


@app.command()
def geometry(
    instance: str = typer.Argument(..., help="scenario file (instances/*.yaml)"),
    out: Path = typer.Option(..., "--out", help="output file: .csv or .parquet"),
) -> None:
    """Write the per-step geometry (states, ground track, Sun, shadow, beta, look angles, zones).

    One row per satellite and step; time_utc is ISO 8601 UTC with Z; the ground track is
    lat_deg, lon_deg, alt_km (WGS-84 geodetic); per-station and per-target columns are
    suffixed with the name (elevation_deg.ann-arbor).
    """
    kind = out.suffix.lower()
    if kind not in (".csv", ".parquet"):
        raise InputError.one("--out", "", str(out), "a file name ending in .csv or .parquet")
    check_output_path("--out", out)

    _, geo = _load_geometry(instance)
    frame = geometry_frame(geo)
    if kind == ".csv":
        write_atomic(out, writer=lambda tmp: frame.to_csv(tmp, index=False))
    else:
        write_atomic(out, writer=lambda tmp: frame.to_parquet(tmp, index=False))
    print(f"wrote {len(frame)} rows x {frame.shape[1]} columns to {out}", file=sys.stderr)
