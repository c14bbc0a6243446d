"""Hostile inputs: malformed or extreme files and bad command lines, and how swarmsched takes them.

Generates a set of scenario / model files (every numeric field of the shipped RAX scenario
set to NaN, +inf, a boolean, 1e300, -1 or 0; link-budget and power fields of the CIRBE model;
keys dropped or renamed; broken YAML; an alias bomb; a model path at a scenario; a scenario
too big to plan), of orbits, dates and links (re-entering and sub-surface orbits, drag terms
sgp4 cannot carry, non-ASCII TLEs, starts outside the DE421 ephemeris, model symlink loops,
stations CSV rows with surplus cells, numbers past their physical range) and of command
lines (bad options of solve, sweep, montecarlo, access, geometry, validate), runs each
through the ``swarmsched`` entry point in this process, then the cases that need processes
(two solves into one ``--out``, a stations CSV changed under a sweep, a symlinked ``--out``
on another filesystem, ``ulimit -f``, a stale lock, ``compare`` in a 100-column terminal,
Ctrl-C while HiGHS works) and prints one table:

* refused cleanly: exit 2 (1 for a write the machine refuses), every line ``FILE: field: ...``
  or one ``error:`` line, nothing written;
* traceback: an exception escaped the entry point;
* accepted rightly: exit 0 for an input that is valid;
* accepted wrongly: exit 0 for an input that is not, or ``validate`` passed a file that
  ``solve --horizon 1h`` then refused;
* refused wrongly: a valid input refused.

A file that ``validate`` accepts is also planned (``solve --horizon 1h --method greedy``).
Run from the repository root::

    python benchmarks/hostile.py            # the table
    python benchmarks/hostile.py --verbose  # and every case that is not clean
    python benchmarks/hostile.py --no-runs  # without the process cases
"""
from __future__ import annotations

import argparse
import contextlib
import copy
import io
import math
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import swarmsched.cli  # noqa: E402

OUTCOMES = ("refused cleanly", "traceback", "accepted rightly", "accepted wrongly", "refused wrongly")


@dataclass
class Case:
    """One hostile input: files written into a fresh copy of instances/ and models/, or a command line."""

    name: str
    expect: str                                    # "refuse", "accept" or "either"
    scenario: dict | None = None                   # instances/case.yaml
    model: dict | None = None                      # models/case-model.yaml (scenario points at it)
    text: str | None = None                        # raw file text instead of a dict
    argv: list[str] = field(default_factory=list)  # command line (for CLI cases)
    writes: list[str] = field(default_factory=list)  # paths that must not exist after a refusal
    files: dict = field(default_factory=dict)      # more files: path relative to the work folder -> text
    links: dict = field(default_factory=dict)      # symlinks: path relative to the work folder -> target


# --------------------------------------------------------------------------- files
def _leaves(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, path + (i,))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path


def _set(doc: dict, path: tuple, value) -> dict:
    doc = copy.deepcopy(doc)
    node = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return doc


def _drop(doc: dict, path: tuple, rename: str | None = None) -> dict:
    doc = copy.deepcopy(doc)
    node = doc
    for key in path[:-1]:
        node = node[key]
    value = node.pop(path[-1])
    if rename is not None:
        node[rename] = value
    return doc


def _label(path: tuple) -> str:
    return ".".join(str(p) for p in path)


#: Mutations of a number: the value and whether a valid file can hold it.
_NUMBER_MUTATIONS = (("nan", math.nan, "refuse"), ("+inf", math.inf, "refuse"), ("-inf", -math.inf, "refuse"),
                     ("true", True, "refuse"), ("1e300", 1e300, "refuse"), ("-1", -1, "either"),
                     ("0", 0, "either"), ("text", "abc", "refuse"))


def file_cases() -> list[Case]:
    rax = yaml.safe_load((ROOT / "instances/rax-1day.yaml").read_text())
    rax_model = yaml.safe_load((ROOT / "models/rax.yaml").read_text())
    cirbe = yaml.safe_load((ROOT / "instances/cirbe.yaml").read_text())
    cirbe_model = yaml.safe_load((ROOT / "models/cirbe.yaml").read_text())
    rax["spacecraft"][0]["model"] = "../models/case-model.yaml"
    cirbe["spacecraft"][0]["model"] = "../models/case-model.yaml"
    cases: list[Case] = []
    mutations = {m[0]: m for m in _NUMBER_MUTATIONS}
    for path in _leaves(rax):                               # every number of the scenario
        for tag in ("nan", "+inf", "true", "1e300", "-1", "0"):
            _, value, expect = mutations[tag]
            cases.append(Case(f"scenario {_label(path)} = {tag}", expect, _set(rax, path, value), rax_model))
    model_fields = [p for p in _leaves(cirbe_model)
                    if p[0] in ("components", "solar_array", "battery", "radios", "data") and "normal_body" not in p]
    for path in model_fields[::3]:                          # a third of the CIRBE model's numbers
        for tag in ("nan", "+inf", "true", "text"):
            _, value, expect = mutations[tag]
            cases.append(Case(f"model {_label(path)} = {tag}", expect, cirbe, _set(cirbe_model, path, value)))
    station = ("ground_stations", 0)
    for key in ("rx_gain_dbi", "system_noise_temperature_k"):
        for tag in ("nan", "+inf"):
            cases.append(Case(f"scenario cirbe station {key} = {tag}", "refuse",
                              _set(cirbe, station + (key,), mutations[tag][1]), cirbe_model))
    for path in (("duration_s",), ("step_s",), ("start_utc",), ("spacecraft", 0, "orbit"), ("ground_stations", 0, "lat_deg"),
                 ("spacecraft", 0, "model"), ("targets", 0, "radius_km")):
        cases.append(Case(f"scenario drop {_label(path)}", "refuse", _drop(rax, path), rax_model))
    for path, new in ((("duration_s",), "duration"), (("step_s",), "steps"), (("spacecraft", 0, "orbit", "elements", "eccentricity"), "ecc")):
        cases.append(Case(f"scenario rename {_label(path)} -> {new}", "refuse", _drop(rax, path, new), rax_model))
    for path in (("battery",), ("modes",), ("solar_array", "cell_efficiency")):
        cases.append(Case(f"model drop {_label(path)}", "refuse", rax, _drop(rax_model, path)))
    cases += _structural_cases(rax, rax_model)
    return cases


def _structural_cases(rax: dict, model: dict) -> list[Case]:
    bomb = "\n".join([f'l0: &l0 [{",".join(["x"] * 9)}]'] +
                     [f"l{i}: &l{i} [{','.join([f'*l{i - 1}'] * 9)}]" for i in range(1, 9)]) + "\n"
    station = rax["ground_stations"][0]
    big = copy.deepcopy(rax)
    big["targets"] = [{"name": f"t{i}", "lat_deg": (i % 160) - 80.0, "lon_deg": (i % 360) - 180.0, "radius_km": 100.0}
                      for i in range(150_000)]
    return [
        Case("alias bomb (9 lines)", "refuse", text=bomb),
        Case("duplicate key", "refuse", text="name: a\nname: b\n"),
        Case("tab indentation", "refuse", text="name: a\nspacecraft:\n\t- name: b\n"),
        Case("empty file", "refuse", text=""),
        Case("a list at the top", "refuse", text="- 1\n- 2\n"),
        Case("binary bytes", "refuse", text="\x00\x01\x02name"),
        Case("nested 10000 deep", "refuse", text="[" * 10000 + "]" * 10000 + "\n"),
        Case("model path at a scenario", "refuse",
             _set(rax, ("spacecraft", 0, "model"), "case.yaml"), model),
        Case("unknown radio at a station", "refuse",
             _set(rax, ("ground_stations", 0, "radios"), ["sbnd"]), model),
        Case("unknown attitude option", "refuse", rax,
             _set(model, ("modes", 0, "attitude_options"), {"psi_degs": 10})),
        Case("unknown component in a mode", "refuse", rax,
             _set(model, ("modes", 0, "components"), ["Bus", "Nope"])),
        Case("10-year horizon", "refuse", _set(rax, ("duration_s",), 10 * 365.25 * 86400), model),
        Case("150000 targets", "refuse", big, model),
        Case("numeric strings (PyYAML reads 1e5 as text)", "accept",
             _set(_set(rax, ("duration_s",), "86400"), ("step_s",), "60"), model),
        Case("station fixed rate of a radio it lacks", "refuse",
             _set(rax, ("ground_stations", 0, "fixed_rate_bps"), {**station["fixed_rate_bps"], "sband": 1e6}), model),
        Case("no ground stations", "either", _drop(rax, ("ground_stations",)), model),
        Case("a station's fixed rate dropped, no link budget", "refuse",
             _drop(rax, ("ground_stations", 0, "fixed_rate_bps")), model),
        Case("the shipped RAX scenario", "accept", rax, model),
    ]


def _tle(line1: str, line2: str) -> list[str]:
    from swarmsched.scenario.orbit_spec import tle_checksum
    return [line[:68] + str(tle_checksum(line)) for line in (line1, line2)]


def orbit_cases() -> list[Case]:
    """Orbits that end or cannot be computed, dates outside the ephemeris, files that are not
    what they seem (a symlink loop, a stations CSV with surplus cells), numbers out of range."""
    rax = yaml.safe_load((ROOT / "instances/rax-1day.yaml").read_text())
    model = yaml.safe_load((ROOT / "models/rax.yaml").read_text())
    rax["spacecraft"][0]["model"] = "../models/case-model.yaml"
    el = ("spacecraft", 0, "orbit", "elements")
    orbit = ("spacecraft", 0, "orbit")
    iss = _tle("1 25544U 98067A   09148.00000000  .00016717  00000-0  10270-3 0  9005",
               "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537")
    minus = [iss[0][:33] + "\u2212" + iss[0][34:], iss[1]]
    reentry = _tle("1 25544U 98067A   09148.00000000  .05000000  00000-0  50000-0 0  9005",
                   "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 16.30000000563537")
    omm = {"OBJECT_NAME": "X", "OBJECT_ID": "2009-001A", "EPOCH": "2009-05-28T00:00:00", "MEAN_MOTION": 16.5,
           "ECCENTRICITY": 0.01, "INCLINATION": 72.0, "RA_OF_ASC_NODE": 121.0, "ARG_OF_PERICENTER": 0.0,
           "MEAN_ANOMALY": 180.0, "BSTAR": 0.3}

    def dated(start: str, days: float = 1.0) -> dict:
        return _set(_set(_set(rax, ("start_utc",), start), el + ("epoch_utc",), start), ("duration_s",), days * 86400)

    stations = (ROOT / "instances/stations-example.csv").read_text()
    csv_doc = _set(_drop(rax, ("ground_stations",)), ("ground_stations_file",), "st.csv")
    cases = [
        Case("TLE re-entering within the horizon", "refuse", _set(rax, orbit, {"tle": reentry}), model),
        Case("orbit 1 km up", "refuse", _set(_set(rax, el + ("semi_major_axis_km",), 6379.135), el + ("eccentricity",), 0.0), model),
        Case("orbit 200 km up with drag (decays in hours)", "refuse",
             _set(_set(rax, el + ("semi_major_axis_km",), 6578.135), el + ("bstar",), 0.05), model),
        Case("B* = 1000", "refuse", _set(rax, el + ("bstar",), 1000.0), model),
        Case("B* = -0.9 (in range; sgp4 carries it over a day)", "either", _set(rax, el + ("bstar",), -0.9), model),
        Case("an OMM sgp4 cannot propagate", "refuse", _set(rax, orbit, {"omm": omm}), model),
        Case("an OMM with BSTAR = 1000", "refuse", _set(rax, orbit, {"omm": {**omm, "MEAN_MOTION": 15.0, "BSTAR": 1000.0}}), model),
        Case("TLE with a U+2212 minus sign", "refuse", _set(rax, orbit, {"tle": minus}), model),
        Case("TLE with a tab", "refuse", _set(rax, orbit, {"tle": [iss[0].replace(" ", "\t", 1), iss[1]]}), model),
        Case("a valid TLE of 2009", "accept", _set(rax, orbit, {"tle": iss}), model),
        Case("start in 2057", "refuse", dated("2057-01-01T00:00:00Z"), model),
        Case("start in 1890", "refuse", dated("1890-01-01T00:00:00Z"), model),
        Case("horizon ending after 2053-10-09", "refuse", dated("2053-09-20T00:00:00Z", 30.0), model),
        Case("start 1900-01-01 (inside DE421)", "accept", dated("1900-01-01T00:00:00Z"), model),
        Case("model file a symlink to itself", "refuse", _set(rax, ("spacecraft", 0, "model"), "../models/loop.yaml"),
             model, links={"models/loop.yaml": "loop.yaml"}),
        Case("model file a dangling symlink", "refuse", _set(rax, ("spacecraft", 0, "model"), "../models/gone.yaml"),
             model, links={"models/gone.yaml": "nowhere.yaml"}),
        Case("stations CSV row with surplus cells", "refuse", csv_doc, model,
             files={"instances/st.csv": stations + "extra,10,10,0,10,uhf,9600,,src,SURPLUS\n"}),
        Case("stations CSV row with a quoted comma", "accept", csv_doc, model,
             files={"instances/st.csv": stations + 'extra,10,10,0,10,uhf,9600,,"src, quoted"\n'}),
        Case("stations CSV that is a folder", "refuse", csv_doc, model, files={"instances/st.csv/x": ""}),
        Case("mission_year 1000", "refuse", _set(rax, ("spacecraft", 0, "mission_year"), 1000), model),
        Case("mission_year 30", "accept", _set(rax, ("spacecraft", 0, "mission_year"), 30), model),
        Case("target radius 30000 km", "refuse", _set(rax, ("targets", 0, "radius_km"), 30000.0), model),
        Case("battery of 1e9 Wh", "refuse", rax, _set(model, ("battery", "capacity_wh"), 1e9)),
    ]
    return cases


# --------------------------------------------------------------------------- command lines
def cli_cases(work: Path) -> list[Case]:
    inst = "instances/rax-1day.yaml"
    out = str(work / "out")
    missing = str(work / "no-such-dir" / "t.csv")
    solve = ["solve", inst, "--method", "greedy", "--horizon", "1h"]
    cases = [Case(f"solve {' '.join(extra)}", "refuse", argv=solve + extra, writes=[out]) for extra in (
        ["--horizon", "0"], ["--horizon", "-1h"], ["--horizon", "nan"], ["--horizon", "inf"], ["--horizon", "1y"],
        ["--horizon", "3650d"], ["--step", "0"], ["--step", "-60"], ["--step", "nan"], ["--step", "7200"],
        ["--time-limit", "0"], ["--time-limit", "-1"], ["--time-limit", "nan"], ["--mip-gap", "1"],
        ["--mip-gap", "nan"], ["--f-dr", "0"], ["--f-dr", "nan"], ["--method", "simplex"], ["--fidelity", "best"],
        ["--plot"], ["--out", "/proc/swarmsched-out"], ["--out", inst], ["--one-mode-per-step"],
        ["--horizon"], ["--bogus"])]
    cases += [Case("solve missing instance", "refuse", argv=["solve", "nope.yaml"]),
              Case("solve a folder as instance", "refuse", argv=["solve", "instances"]),
              Case("solve a model as instance", "refuse", argv=["solve", "models/rax.yaml"])]
    sweep = ["sweep", inst, "--workers", "0", "--no-progress", "--out", str(work / "s.csv"),
             "--evaluator", "swarmsched.uncertainty.sweep:evaluate_battery_reserve"]
    cases += [Case(f"sweep {' '.join(extra)}", "refuse", argv=sweep + extra, writes=[str(work / "s.csv")]) for extra in (
        ["--param", "battery.capacity_wh"], ["--param", "battery.capacity_wh="], ["--param", "battery.capacity_wh=1,,2"],
        ["--param", "battery.capacity=10"], ["--param", "battery.capacity_wh=10,nan"],
        ["--param", "battery.capacity_wh=inf"], ["--param", "battery.capacity_wh=-5"],
        ["--param", "battery.capacity_wh=true"],
        ["--param", "duration_s=1", "--param", "duration_s=2"], ["--param", "duration_s=60", "--workers", "-1"],
        ["--param", "duration_s=60", "--out", str(work / "s.txt")], ["--param", "duration_s=60", "--out", missing],
        ["--param", "duration_s=60", "--plot", str(work / "p.jpg")],
        ["--param", "duration_s=60", "--evaluator", "nomodule:f"], ["--param", "duration_s=60", "--evaluator", "x"])]
    mc = ["montecarlo", inst, "--runs", "3"]
    cases += [Case(f"montecarlo {' '.join(extra)}", "refuse", argv=mc + extra) for extra in (
        ["--runs", "0"], ["--runs", "-5"], ["--seed", "-1"], ["--mean-efficiency", "2"], ["--mean-efficiency", "nan"],
        ["--mean-efficiency", "abc"], ["--levels", "0,1,2"], ["--probabilities", "0.9,0.9"], ["--intervals", "0"],
        ["--out", str(work / "m.txt")], ["--out", missing], ["--base-efficiency", "half"], ["--plot", str(work / "m.bmp")])]
    cases += [Case("access --csv not .csv", "refuse", argv=["access", inst, "--csv", str(work / "a.txt")]),
              Case("access --csv missing folder", "refuse", argv=["access", inst, "--csv", missing]),
              Case("geometry --out .txt", "refuse", argv=["geometry", inst, "--out", str(work / "g.txt")]),
              Case("geometry --out missing folder", "refuse", argv=["geometry", inst, "--out", missing]),
              Case("validate without files", "refuse", argv=["validate"]),
              Case("unknown command", "refuse", argv=["plan", inst]),
              Case("solve 1h greedy (valid)", "accept", argv=solve),
              Case("sweep one value (valid)", "accept", argv=sweep + ["--param", "duration_s=3600"]),
              Case("montecarlo 3 runs (valid)", "accept", argv=mc)]
    return cases


# --------------------------------------------------------------------------- running
def _call(argv: list[str]) -> tuple[int | None, str, str]:
    """``(exit code or None on a traceback, stdout, stderr)`` of the entry point in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = swarmsched.cli.main(argv)
        except Exception as error:  # noqa: BLE001 - a traceback is what this counts
            err.write(f"TRACEBACK {type(error).__name__}: {error}\n")
            code = None
    return code, out.getvalue(), err.getvalue()


def _clean_refusal(code: int | None, err: str, one_line: bool) -> bool:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    if code not in (1, 2) or not lines or "Traceback" in err:
        return False
    return len(lines) == 1 if one_line else all(": " in ln for ln in lines)


def _outcome(case: Case, accepted: bool, clean: bool, code) -> str:
    if code is None:
        return "traceback"
    if accepted:
        return "accepted wrongly" if case.expect == "refuse" else "accepted rightly"
    if not clean:
        return "traceback"           # a refusal that is not one clear line counts with the tracebacks
    return "refused wrongly" if case.expect == "accept" else "refused cleanly"


def run_file_case(case: Case, work: Path) -> tuple[str, str]:
    shutil.rmtree(work, ignore_errors=True)
    (work / "instances").mkdir(parents=True)
    (work / "models").mkdir()
    path = work / "instances" / "case.yaml"
    for rel, text in case.files.items():
        (work / rel).parent.mkdir(parents=True, exist_ok=True)
        (work / rel).write_text(text)
    for rel, target in case.links.items():
        (work / rel).symlink_to(target)
    if case.text is not None:
        path.write_text(case.text, encoding="utf-8", errors="surrogateescape")
    else:
        path.write_text(yaml.safe_dump(case.scenario, sort_keys=False))
        (work / "models" / "case-model.yaml").write_text(yaml.safe_dump(case.model, sort_keys=False))
    code, _, err = _call(["validate", str(path)])
    if code != 0:
        return _outcome(case, False, _clean_refusal(code, err, one_line=False), code), err.strip().splitlines()[0] if err.strip() else ""
    code, _, err = _call(["solve", str(path), "--horizon", "1h", "--method", "greedy"])
    if code == 0:
        return _outcome(case, True, True, code), "validate ok, solve ok"
    if code is None:
        return "traceback", err.strip().splitlines()[-1]
    return "accepted wrongly", "validate ok, then solve: " + (err.strip().splitlines() or [""])[0]


def run_cli_case(case: Case, work: Path) -> tuple[str, str]:
    for p in case.writes:
        shutil.rmtree(p, ignore_errors=True) if Path(p).is_dir() else Path(p).unlink(missing_ok=True)
    code, _, err = _call(case.argv)
    written = [p for p in case.writes if Path(p).exists()]
    if code == 0:
        return _outcome(case, True, True, code), "exit 0"
    clean = _clean_refusal(code, err, one_line=True) and not written
    return _outcome(case, False, clean, code), (err.strip().splitlines() or [""])[0] + (f" WROTE {written}" if written else "")


# --------------------------------------------------------------------------- runs (processes)
def _swarmsched(args: list[str], **kw):
    import os
    import subprocess
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return subprocess.Popen([sys.executable, "-m", "swarmsched", *map(str, args)], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def _one_line(err: str) -> bool:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    return len(lines) == 1 and "Traceback" not in err


def _run_concurrent_solves(work: Path) -> tuple[str, str]:
    out = work / "run"
    procs = [_swarmsched(["solve", "instances/swarmex-sci.yaml", "--method", "greedy", "--horizon", "2d", "--out", out])
             for _ in range(2)]
    results = [(p.wait(), p.communicate()[1]) for p in procs]
    codes = sorted(c for c, _ in results)
    if codes == [0, 0]:
        return "accepted wrongly", "both exit 0"
    loser = next((e for c, e in results if c != 0), "")
    return ("refused cleanly" if codes == [0, 2] and _one_line(loser) else "traceback"), loser.strip()[:100]


def _run_stations_changed(work: Path) -> tuple[str, str]:
    for name in ("tle-fleet.yaml", "three-sats.tle", "three-sats.json", "stations-example.csv"):
        shutil.copy(ROOT / "instances" / name, work / name)
    (work / "tle-fleet.yaml").write_text((work / "tle-fleet.yaml").read_text().replace(
        "../models/rax.yaml", str(ROOT / "models/rax.yaml")))
    args = ["sweep", work / "tle-fleet.yaml", "--workers", "0", "--no-progress", "--out", work / "s.csv",
            "--evaluator", "swarmsched.uncertainty.sweep:evaluate_battery_reserve", "--param", "duration_s=3600,7200"]
    first = _swarmsched(args)
    if first.wait() != 0:
        return "refused wrongly", first.communicate()[1].strip()[:100]
    csv_path = work / "stations-example.csv"
    csv_path.write_text(csv_path.read_text().replace("78.23,15.39,500", "78.23,15.39,501"))
    again = _swarmsched(args)
    code, err = again.wait(), again.communicate()[1]
    if code == 0:
        return "accepted wrongly", "resumed with old rows"
    ok = code == 2 and _one_line(err) and "stations-example.csv" in err
    return ("refused cleanly" if ok else "traceback"), err.strip()[:100]


def _run_symlinked_out(work: Path) -> tuple[str, str]:
    import os
    target = Path(tempfile.mkdtemp(prefix="hostile-", dir="/dev/shm" if os.path.isdir("/dev/shm") else None)) / "run"
    link = work / "run"
    link.symlink_to(target)
    try:
        p = _swarmsched(["solve", "instances/rax-1day.yaml", "--method", "greedy", "--horizon", "2h", "--out", link])
        code, err = p.wait(), p.communicate()[1]
        ok = code == 0 and link.is_symlink() and (target / "summary.json").exists()
        return ("accepted rightly" if ok else "traceback" if "Traceback" in err else "refused wrongly"), err.strip()[:100]
    finally:
        shutil.rmtree(target.parent, ignore_errors=True)


def _run_file_size_limit(work: Path) -> tuple[str, str]:
    import resource
    out = work / "run"

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (8192, 8192))

    p = _swarmsched(["solve", "instances/rax-1day.yaml", "--method", "greedy", "--out", out], preexec_fn=limit)
    code, err = p.wait(), p.communicate()[1]
    ok = code == 1 and _one_line(err) and not out.exists() and "half-written" not in err
    return ("refused cleanly" if ok else "traceback"), err.strip()[:100]


def wait_for_highs(pid: int, timeout_s: float = 300.0) -> bool:
    """Wait until process ``pid`` runs HiGHS: its solve runs in threads of their own, so the
    process gains threads (counted in /proc) over those it had once imported."""
    import os

    def threads() -> int:
        try:
            return len(os.listdir(f"/proc/{pid}/task"))
        except FileNotFoundError:
            return 0
    time.sleep(1.5)
    base = threads()
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < timeout_s:
        n = threads()
        if n == 0:
            return False
        if n > base:
            return True
        time.sleep(0.1)
    return False


def _run_ctrl_c_in_highs(work: Path) -> tuple[str, str]:
    import json
    import signal
    out = work / "run"
    p = _swarmsched(["solve", "instances/swarmex-sci.yaml", "--method", "milp", "--fidelity", "actualized",
                     "--mip-gap", "0", "--out", out])
    wait_for_highs(p.pid)
    time.sleep(10.0)                           # HiGHS at work
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    code, err = p.wait(), p.communicate()[1]
    seconds = time.perf_counter() - sent
    try:
        status = json.loads((out / "summary.json").read_text())["status"]
    except (OSError, ValueError, KeyError):
        status = None
    ok = code == 130 and seconds < 5.0 and status == "interrupted" and _one_line(err)
    return ("accepted rightly" if ok else "traceback"), f"exit {code} {seconds:.1f} s after SIGINT, status {status}"


def _run_compare_100_columns(work: Path) -> tuple[str, str]:
    import os
    import pty
    import re
    import subprocess
    master, slave = pty.openpty()
    env = {**os.environ, "COLUMNS": "100", "PYTHONPATH": str(ROOT)}
    p = subprocess.Popen([sys.executable, "-m", "swarmsched", "compare", "instances/rax-1day-fdr4.yaml"], cwd=ROOT,
                         stdout=slave, stderr=slave, env=env)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    code = p.wait()
    # a spinner redraws its line after a carriage return: every stretch between \r and \n is a line
    plain = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", b"".join(chunks).decode("utf-8", "replace"))
    widest = max((len(ln) for ln in re.split(r"[\r\n]", plain)), default=0)
    ok = code == 0 and widest <= 100 and "\u2026" not in plain
    return ("accepted rightly" if ok else "refused wrongly"), f"widest line {widest}"


def _run_stale_lock(work: Path) -> tuple[str, str]:
    (work / ".run.lock").write_text("999999\n")          # left by a killed run: no process holds it
    p = _swarmsched(["solve", "instances/rax-1day.yaml", "--method", "greedy", "--horizon", "1h", "--out", work / "run"])
    code, err = p.wait(), p.communicate()[1]
    return ("accepted rightly" if code == 0 else "refused wrongly"), err.strip()[:100]


#: ``(name, run)``: cases that need processes: concurrency, signals, limits, terminals.
RUN_CASES = (("two concurrent solves into one --out", _run_concurrent_solves),
             ("stations CSV changed, same sweep again", _run_stations_changed),
             ("--out a symlink to another filesystem", _run_symlinked_out),
             ("ulimit -f 8 KB while writing --out", _run_file_size_limit),
             ("stale lock of a dead process", _run_stale_lock),
             ("compare at 100 columns (pty)", _run_compare_100_columns),
             ("Ctrl-C while HiGHS works (swarmex-sci 7 d)", _run_ctrl_c_in_highs))


def _table(counts: dict[str, dict[str, int]]) -> str:
    head = "| set | cases | " + " | ".join(OUTCOMES) + " |"
    rule = "|" + "---|" * (len(OUTCOMES) + 2)
    rows = [f"| {name} | {sum(c.values())} | " + " | ".join(str(c.get(o, 0)) for o in OUTCOMES) + " |"
            for name, c in counts.items()]
    return "\n".join([head, rule, *rows])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--verbose", action="store_true", help="list every case that is not clean")
    parser.add_argument("--no-runs", action="store_true", help="skip the cases that run processes (about 2 min)")
    args = parser.parse_args(argv)
    import os
    os.chdir(ROOT)
    counts: dict[str, dict[str, int]] = {"files": {}, "orbits, dates, links": {}, "command lines": {}, "runs": {}}
    bad: list[str] = []
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="swarmsched-hostile-") as tmp:
        work = Path(tmp)
        for case in file_cases():
            outcome, note = run_file_case(case, work / "files")
            counts["files"][outcome] = counts["files"].get(outcome, 0) + 1
            if outcome not in ("refused cleanly", "accepted rightly") or args.verbose:
                bad.append(f"file  [{outcome}] {case.name}: {note}")
        for case in orbit_cases():
            outcome, note = run_file_case(case, work / "files")
            counts["orbits, dates, links"][outcome] = counts["orbits, dates, links"].get(outcome, 0) + 1
            if outcome not in ("refused cleanly", "accepted rightly") or args.verbose:
                bad.append(f"orbit [{outcome}] {case.name}: {note}")
        (work / "cli").mkdir()
        for case in cli_cases(work / "cli"):
            outcome, note = run_cli_case(case, work / "cli")
            counts["command lines"][outcome] = counts["command lines"].get(outcome, 0) + 1
            if outcome not in ("refused cleanly", "accepted rightly") or args.verbose:
                bad.append(f"cli   [{outcome}] {case.name}: {note}")
        if not args.no_runs:
            for name, run in RUN_CASES:
                place = work / "runs" / name.replace(" ", "-").replace("/", "-")
                place.mkdir(parents=True)
                outcome, note = run(place)
                counts["runs"][outcome] = counts["runs"].get(outcome, 0) + 1
                if outcome not in ("refused cleanly", "accepted rightly") or args.verbose:
                    bad.append(f"run   [{outcome}] {name}: {note}")
    print(_table(counts))
    print(f"\n({time.perf_counter() - t0:.0f} s)")
    for line in bad:
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
