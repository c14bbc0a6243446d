"""Property test: mutated shipped files never make validate or solve print a traceback.

Every numeric field of the shipped RAX and CIRBE scenario and model files may become NaN,
+-inf, 0, a negative number, a huge number, a boolean or a string, and keys may be dropped
or renamed.  ``swarmsched validate`` and, when validate accepts the file,
``swarmsched solve --horizon 1h`` must end with an exit code and at most clear lines:
never an exception, and never a plan from a file validate should have refused.
"""
from __future__ import annotations

import copy
import io
import math
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import swarmsched.cli

ROOT = Path(__file__).resolve().parent.parent
PAIRS = [(yaml.safe_load((ROOT / f"instances/{s}.yaml").read_text()),
          yaml.safe_load((ROOT / f"models/{m}.yaml").read_text())) for s, m in (("rax-1day", "rax"), ("cirbe", "cirbe"))]
VALUES = [math.nan, math.inf, -math.inf, 0, -1.0, 1e300, True, False, "abc"]


def _paths(node, path=(), numeric=True):
    if isinstance(node, dict):
        for k, v in node.items():
            if not numeric:
                yield path + (k,)
            yield from _paths(v, path + (k,), numeric)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, path + (i,), numeric)
    elif numeric and isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path


def _mutate(doc, path, how, value):
    doc = copy.deepcopy(doc)
    node = doc
    for key in path[:-1]:
        node = node[key]
    if how == "set":
        node[path[-1]] = value
    else:
        old = node.pop(path[-1])
        if how == "rename":
            node[f"{path[-1]}x"] = old
    return doc


@st.composite
def mutated(draw):
    pair = draw(st.sampled_from(range(len(PAIRS))))
    docs = list(copy.deepcopy(PAIRS[pair]))
    which = draw(st.sampled_from([0, 1]))                 # the scenario or the model
    for _ in range(draw(st.integers(1, 2))):
        how = draw(st.sampled_from(["set", "set", "set", "drop", "rename"]))
        if how == "set":
            path = draw(st.sampled_from(list(_paths(docs[which]))))
            docs[which] = _mutate(docs[which], path, how, draw(st.sampled_from(VALUES)))
        else:
            path = draw(st.sampled_from(list(_paths(docs[which], numeric=False))))
            docs[which] = _mutate(docs[which], path, how, None)
    return docs


def _main(argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = swarmsched.cli.main(argv)          # an exception here fails the test
    return code, err.getvalue()


@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_files_never_traceback(docs):
    scenario, model = docs
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp)
        (base / "instances").mkdir()
        (base / "models").mkdir()
        if isinstance(scenario.get("spacecraft"), list):
            for entry in scenario["spacecraft"]:
                if isinstance(entry, dict) and "model" in entry:
                    entry["model"] = "../models/m.yaml"
        (base / "models" / "m.yaml").write_text(yaml.safe_dump(model, sort_keys=False))
        path = base / "instances" / "s.yaml"
        path.write_text(yaml.safe_dump(scenario, sort_keys=False))
        code, err = _main(["validate", str(path)])
        assert code in (0, 2) and "Traceback" not in err
        if code == 2:
            assert all(line.startswith(str(path.parent)) or line.startswith(str(base)) for line in err.splitlines())
            return
        code, err = _main(["solve", str(path), "--horizon", "1h", "--method", "greedy"])
        assert code == 0, f"validate accepted what solve refuses: {err}"


def test_solve_without_ground_stations(tmp_path):
    scenario = copy.deepcopy(PAIRS[0][0])
    scenario.pop("ground_stations")
    scenario["spacecraft"][0]["model"] = str(ROOT / "models" / "rax.yaml")
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(scenario, sort_keys=False))
    assert _main(["validate", str(path)])[0] == 0
    assert _main(["solve", str(path), "--horizon", "1h", "--method", "greedy"])[0] == 0


@st.composite
def orbits(draw):
    """The RAX scenario with an orbit and a start a hostile user might write: low or decaying
    orbits, large drag terms, eccentric orbits, and dates on both sides of the ephemeris."""
    scenario = copy.deepcopy(PAIRS[0][0])
    el = scenario["spacecraft"][0]["orbit"]["elements"]
    el["semi_major_axis_km"] = 6378.135 + draw(st.sampled_from([-10.0, 0.5, 1.0, 90.0, 150.0, 250.0, 675.0, 36000.0]))
    el["eccentricity"] = draw(st.sampled_from([0.0, 0.003545, 0.1, 0.7, 0.99]))
    el["bstar"] = draw(st.sampled_from([0.0, 1e-4, 0.05, 0.9, -0.9, 1000.0]))
    year = draw(st.sampled_from([1880, 1899, 1900, 2009, 2053, 2057]))
    start = f"{year}-{draw(st.sampled_from(['01-01', '07-30', '10-08', '12-31']))}T00:00:00Z"
    scenario["start_utc"] = el["epoch_utc"] = start
    scenario["duration_s"] = draw(st.sampled_from([3600.0, 86400.0, 30 * 86400.0]))
    return scenario


@settings(max_examples=30, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(orbits())
def test_orbits_and_dates_validate_refuses_are_never_planned(scenario):
    scenario["spacecraft"][0]["model"] = str(ROOT / "models" / "rax.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "s.yaml"
        path.write_text(yaml.safe_dump(scenario, sort_keys=False))
        code, err = _main(["validate", str(path)])
        assert code in (0, 2) and "Traceback" not in err
        code_s, err_s = _main(["solve", str(path), "--horizon", "1h", "--method", "greedy", "--json"])
        assert "Traceback" not in err_s and (code_s == 0 or len(err_s.strip().splitlines()) == 1), err_s
        if code == 0:
            assert code_s == 0, f"validate accepted what solve refuses: {err_s}"


@st.composite
def station_rows(draw):
    """A stations CSV row with cells added, dropped or replaced."""
    cells = ["extra", "10", "10", "0", "10", "uhf", "9600", "", "a source"]
    how = draw(st.sampled_from(["surplus", "short", "text", "nan", "quoted comma", "ok"]))
    if how == "surplus":
        cells += draw(st.lists(st.sampled_from(["", "x", "1"]), min_size=1, max_size=3))
    elif how == "short":
        cells = cells[:draw(st.integers(1, 4))]
    elif how == "text":
        cells[draw(st.integers(1, 4))] = "north"
    elif how == "nan":
        cells[draw(st.integers(1, 4))] = draw(st.sampled_from(["nan", "inf", "1e400"]))
    elif how == "quoted comma":
        cells[-1] = '"a source, with a comma"'
    return how, ",".join(cells)


@settings(max_examples=20, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(station_rows())
def test_stations_csv_rows_are_read_or_refused_with_their_row(row):
    how, line = row
    scenario = copy.deepcopy(PAIRS[0][0])
    scenario["spacecraft"][0]["model"] = str(ROOT / "models" / "rax.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        csv_path = Path(tmp) / "st.csv"
        csv_path.write_text((ROOT / "instances/stations-example.csv").read_text() + line + "\n")
        scenario.pop("ground_stations")          # the CSV's ann-arbor replaces the file's own
        scenario["ground_stations_file"] = str(csv_path)
        path = Path(tmp) / "s.yaml"
        path.write_text(yaml.safe_dump(scenario, sort_keys=False))
        code, err = _main(["validate", str(path)])
        if how in ("ok", "quoted comma"):
            assert code == 0, err
        else:
            assert code == 2 and "st.csv: row 4" in err and "Traceback" not in err, err
