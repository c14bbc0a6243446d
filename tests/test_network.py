"""Ground-network design (swarmsched network): the selection against every affordable
network solved one by one with the ordinary MILP, the cost model by hand, and the one-line
refusal of bad catalogues and cost files.

The instance: RAX (seed 002's model) owning one UHF station (ann-arbor, out of view over these
6 h), 2 Gbit of processed data on board, and six S-band candidates with monthly fees; two of
them never see the orbit (wallops over these hours, and a station with an 89.5 deg mask).
"""
from __future__ import annotations

import itertools
import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from swarmsched.cli import main
from swarmsched.errors import InputError
from swarmsched.network.catalogue import load_catalogue
from swarmsched.network.costs import load_costs
from swarmsched.network.design import build_all, load_network, plan_cost, shut_others
from swarmsched.network.select import NetworkOptions, select_network
from swarmsched.scenario import load_scenario
from swarmsched.solvers.compare import plan

ROOT = Path(__file__).resolve().parents[1]
#: name, lat_deg, lon_deg, monthly_usd, provider
SITES = (("sri", 37.25, -122.9, 1000, "b"), ("wallops", 37.94, -75.46, 2500, "a"),
         ("svalbard", 78.23, 15.39, 3000, "a"), ("fairbanks", 64.86, -147.85, 2000, "a"),
         ("hawaii", 19.82, -155.47, 1500, "b"), ("never", -45.0, 100.0, 100, "b"))
BUDGET = 6000.0


def _feature(name, lat, lon, fee, provider, **extra):
    props = {"name": name, "provider": provider, "radios": ["sband"], "fixed_rate_bps": {"sband": 115200},
             "min_elevation_deg": 89.5 if name == "never" else 10.0, "monthly_usd": fee, **extra}
    return {"type": "Feature", "geometry": {"type": "Point", "coordinates": [lon, lat, 0.0]}, "properties": props}


def _write(folder: Path, features=None, costs=None) -> tuple[str, str, str]:
    d = yaml.safe_load((ROOT / "instances/rax-1day.yaml").read_text())
    d["spacecraft"][0]["model"] = str(ROOT / "models/rax.yaml")
    d["spacecraft"][0]["backlog_processed_bits"] = 2.0e9
    d["ground_stations"] = [d["ground_stations"][0]]
    d["duration_s"] = 6 * 3600.0
    d.pop("reference")
    (folder / "sat.yaml").write_text(yaml.safe_dump(d, sort_keys=False))
    feats = features if features is not None else [_feature(*s) for s in SITES]
    (folder / "cat.geojson").write_text(json.dumps({"type": "FeatureCollection", "features": feats}))
    (folder / "costs.yaml").write_text(yaml.safe_dump(costs if costs is not None else
                                                      {"providers": {"a": {"integration_usd": 0}, "b": {}}}))
    return str(folder / "sat.yaml"), str(folder / "cat.geojson"), str(folder / "costs.yaml")


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    files = _write(tmp_path_factory.mktemp("network"))
    inputs = load_network(*files)
    built = build_all(inputs)
    return inputs, built


def _data(problem, inputs, subset) -> float:
    _, trace = plan(shut_others(problem, inputs.candidates, subset), "milp", perpetual="from-start")
    return float(trace.downlinked_bits)


def test_max_data_is_the_best_affordable_network(design):
    """The chosen network brings down (replayed) at least 99.5 % of the best affordable
    network, each solved on its own with the ordinary MILP; it costs at most the budget and
    holds no station the orbit never sees (no access window in the geometry).  Adding a
    station never lowers an optimum, so the best affordable network is among the maximal
    affordable sets of the stations with a window."""
    inputs, built = design
    p = built.problem
    fee = {c.name: inputs.costs.fees[i]["monthly_usd"] for i, c in enumerate(inputs.candidates)}
    seen = sorted({w.station for w in built.geometry.windows} & set(fee))
    assert set(seen) == {"sri", "svalbard", "fairbanks", "hawaii"}
    sel = select_network(p, inputs.candidates, inputs.costs, NetworkOptions(budget_usd=BUDGET))
    assert sel.status == "optimal" and set(sel.chosen) <= set(seen)
    affordable = [set(s) for r in range(len(seen) + 1) for s in itertools.combinations(seen, r)
                  if sum(fee[x] for x in s) <= BUDGET]
    maximal = [s for s in affordable if not any(s < t for t in affordable)]
    plans = {frozenset(s): plan(shut_others(p, inputs.candidates, s), "milp", perpetual="from-start")
             for s in maximal + [set(sel.chosen)]}
    best = max(float(tr.downlinked_bits) for _, tr in plans.values())
    sched, trace = plans[frozenset(sel.chosen)]
    assert trace.downlinked_bits >= 0.995 * best and best > 0
    cost = plan_cost(p, inputs.candidates, inputs.costs, sel.chosen, sched, 30 * 86400.0)
    assert cost["cost_usd"] == pytest.approx(sum(fee[x] for x in sel.chosen)) and cost["cost_usd"] <= BUDGET


@pytest.mark.slow
def test_min_cost_is_the_cheapest_network_that_meets_the_data(design):
    """min-cost with a data floor: the cheapest network whose own plan meets it, found by
    trying the networks of stations with a window cheapest first."""
    inputs, built = design
    p = built.problem
    fee = {c.name: inputs.costs.fees[i]["monthly_usd"] for i, c in enumerate(inputs.candidates)}
    seen = sorted({w.station for w in built.geometry.windows} & set(fee))
    need_bits = 100e6 * 120        # 100 Mbit over the 6 h horizon, 30 d period = 120 horizons
    sel = select_network(p, inputs.candidates, inputs.costs,
                         NetworkOptions(objective="min-cost", min_data_bits=need_bits))
    assert sel.status == "optimal"
    subsets = sorted((set(s) for r in range(len(seen) + 1) for s in itertools.combinations(seen, r)),
                     key=lambda s: sum(fee[x] for x in s))
    cheapest = next(sum(fee[x] for x in s) for s in subsets if _data(p, inputs, s) * 120 >= need_bits * (1 - 1e-6))
    assert sum(fee[x] for x in sel.chosen) == pytest.approx(cheapest)
    assert _data(p, inputs, sel.chosen) * 120 >= need_bits * (1 - 1e-6)


def _longest_uncovered_s(built, stations) -> float:
    """The longest span of the horizon outside every access window of ``stations``."""
    t0, h = built.scenario.start_utc, built.problem.horizon_s
    spans = sorted(((w.aos_utc - t0).total_seconds(), (w.los_utc - t0).total_seconds())
                   for w in built.geometry.windows if w.station in stations)
    best, edge = 0.0, 0.0
    for a, b in spans:
        best = max(best, a - edge)
        edge = max(edge, b)
    return max(best, h - edge)


def test_min_gap_within_the_budget(design):
    """min-gap: no affordable network of stations with a window leaves a shorter longest
    time without a station in view (access windows, to within two steps of the plan's grid)."""
    inputs, built = design
    fee = {c.name: inputs.costs.fees[i]["monthly_usd"] for i, c in enumerate(inputs.candidates)}
    seen = sorted({w.station for w in built.geometry.windows} & set(fee))
    budget = 3500.0
    sel = select_network(built.problem, inputs.candidates, inputs.costs,
                         NetworkOptions(objective="min-gap", budget_usd=budget))
    assert sel.status == "optimal" and sum(fee[x] for x in sel.chosen) <= budget
    best = min(_longest_uncovered_s(built, set(s)) for r in range(len(seen) + 1)
               for s in itertools.combinations(seen, r) if sum(fee[x] for x in s) <= budget)
    assert abs(_longest_uncovered_s(built, set(sel.chosen)) - best) <= 2 * built.problem.step_s
    assert abs(sel.objective * 3600 - best) <= 2 * built.problem.step_s


def test_fees_by_hand(design):
    """Provider integration once, set-up once, monthly x period / 30 d, a licence per
    satellite that uses the station, pass and minute fees as used x period / horizon."""
    inputs, built = design
    p = built.problem
    costs = inputs.costs
    fees = list(costs.fees)
    i = [c.name for c in inputs.candidates].index("fairbanks")
    fees[i] = dict(fees[i], setup_usd=500.0, per_satellite_usd=70.0, per_pass_usd=11.0, per_minute_usd=2.0)
    costs = type(costs)(**{**costs.__dict__, "fees": tuple(fees), "integration_usd": {"a": 900.0, "b": 0.0}})
    sched, _ = plan(shut_others(p, inputs.candidates, ["fairbanks"]), "milp", perpetual="from-start")
    period = 60 * 86400.0
    cost = plan_cost(p, inputs.candidates, costs, ["fairbanks"], sched, period)["cost_breakdown_usd"]
    g = p.station_names.index("fairbanks")
    minutes = float(sched.tx_time[:, :, g, :].sum()) * p.step_s / 60.0
    used = {w.aos_utc for w in built.geometry.windows if w.station == "fairbanks"}
    scale = period / p.horizon_s
    assert cost["integration_usd"] == 900.0 and cost["setup_usd"] == 500.0
    assert cost["monthly_usd"] == pytest.approx(2000.0 * 2) and cost["per_satellite_usd"] == 70.0
    assert cost["per_minute_usd"] == pytest.approx(2.0 * minutes * scale)
    assert cost["per_pass_usd"] == pytest.approx(11.0 * len(used) * scale)   # both passes carry data
    assert minutes > 0


def _run(argv, capsys):
    code = main(argv)
    return code, capsys.readouterr().err.strip().splitlines()


@pytest.mark.parametrize("case, words", [
    ("missing coordinates", ("geometry.coordinates", "Point")),
    ("negative fee", ("monthly_usd", ">= 0")),
    ("unknown provider", ("providers", "nowhere")),
    ("duplicate name", ("sri", "not already used")),
    ("no radio in common", ("frequency_bands", "band of the spacecraft")),
    ("negative fee in the costs", ("providers.a.integration_usd", "USD >= 0")),
    ("latitude 95", ("geometry.coordinates[1]", "95.0", "[-90, 90]")),
    ("longitude 400", ("geometry.coordinates[0]", "400.0", "[-180, 360]")),
    ("provider without a price", ("providers.b", "missing b")),
    ("require a mapping", ("require[0]", "a string")),
    ("catalogue of 17 MB", ("17.0 MB", "at most 16 MB")),
    ("binary catalogue", ("not UTF-8", "FeatureCollection")),
    ("a front of 1000 points", ("--pareto", "1000", "from 2 to 50")),
])
def test_bad_catalogue_or_costs_is_one_line_exit_2(case, words, tmp_path, capsys):
    feats = [_feature(*s) for s in SITES[:3]]
    costs = {"providers": {"a": {}, "b": {}}}
    if case == "missing coordinates":
        feats[1]["geometry"] = {"type": "Point", "coordinates": []}
    elif case == "negative fee":
        feats[0]["properties"]["monthly_usd"] = -5
    elif case == "unknown provider":
        costs["providers"]["nowhere"] = {"integration_usd": 10}
    elif case == "duplicate name":
        feats.append(_feature("sri", 10.0, 10.0, 10, "a"))
    elif case == "no radio in common":
        del feats[2]["properties"]["radios"]
        feats[2]["properties"]["frequency_bands"] = ["X", "Ka"]
    elif case == "latitude 95":
        feats[0]["geometry"]["coordinates"] = [15.0, 95.0]
    elif case == "longitude 400":
        feats[0]["geometry"]["coordinates"] = [400.0, 40.0]
    elif case == "provider without a price":
        del costs["providers"]["b"]
    elif case == "require a mapping":
        costs["require"] = [{"sri": 1}]
    elif case == "negative fee in the costs":
        costs["providers"]["a"]["integration_usd"] = -1
    scen, cat, cost = _write(tmp_path, feats, costs)
    if case == "catalogue of 17 MB":
        with open(cat, "r+b") as f:
            f.truncate(17 * 2**20)
    elif case == "binary catalogue":
        Path(cat).write_bytes(bytes(range(128, 256)) * 8)
    extra = ["--pareto", "1000"] if case == "a front of 1000 points" else []
    out = tmp_path / "out"
    code, err = _run(["network", scen, "--catalogue", cat, "--costs", cost, "--out", str(out)] + extra, capsys)
    assert code == 2 and len(err) == 1 and err[0].startswith("error: ")
    assert all(w in err[0] for w in words), err[0]
    assert not out.exists() or not any(out.iterdir())


def test_gsopt_station_list_loads_as_it_is(tmp_path):
    """gsopt's KSAT list format (name, provider, frequency_bands; [lon, lat]): S-band picks
    RAX's sband radio at its highest rate, the mask is 10 deg."""
    feats = [{"type": "Feature", "geometry": {"type": "Point", "coordinates": [-148.47, 70.2]},
              "properties": {"name": "Prudhoe Bay", "provider": "KSAT", "frequency_bands": ["S", "X"]}}]
    scen, cat, cost = _write(tmp_path, feats, {"providers": {"KSAT": {"monthly_usd": 10}}})
    cands = load_catalogue(cat, load_scenario(scen))
    st = cands[0].station
    assert (st.radios, st.fixed_rate_bps, st.min_elevation_deg, st.altitude_m) == (["sband"], {"sband": 115200.0}, 10.0, 0.0)
    assert load_costs(cost, cands).fees[0]["monthly_usd"] == 10.0
    with pytest.raises(InputError, match="stations: got 'Nowhere'; expected a station of the catalogue"):
        Path(cost).write_text(yaml.safe_dump({"providers": {"KSAT": {}}, "stations": {"Nowhere": {}}}))
        load_costs(cost, cands)


@pytest.mark.slow
def test_cli_writes_a_checkable_plan(tmp_path, capsys):
    """The command end to end: network.json, the plan folder, and `check` finds it flyable."""
    scen, cat, cost = _write(tmp_path)
    out = tmp_path / "out"
    code, _ = _run(["network", scen, "--catalogue", cat, "--costs", cost, "--budget", "6000", "--out", str(out),
                    "--judge", "step", "--pareto", "3"], capsys)
    doc = json.loads((out / "network.json").read_text())
    assert code == 0 and doc["cost_usd"] <= 6000 and doc["chosen"] and len(doc["pareto"]) == 3
    assert (out / "network-pareto.csv").is_file() and (out / "network-pareto.png").is_file()
    schema = json.loads((ROOT / "docs/json-schema/network.json").read_text())
    jsonschema.Draft202012Validator(schema).validate(doc)
    assert main(["check", str(out / "plan")]) == 0


def test_caps_and_required_stations(design):
    """A required station is bought even when another network would bring more; the station
    and provider caps hold; the provider of every chosen station is bought."""
    from dataclasses import replace
    inputs, built = design
    costs = replace(inputs.costs, require_stations=("svalbard",), max_stations=2, max_providers=1)
    sel = select_network(built.problem, inputs.candidates, costs, NetworkOptions(budget_usd=BUDGET))
    assert sel.status == "optimal" and "svalbard" in sel.chosen and len(sel.chosen) <= 2
    assert sel.providers == ["a"]          # svalbard's provider; with one provider allowed, none of b's stations
    assert set(sel.chosen) <= {c.name for c in inputs.candidates if c.provider == "a"}


def test_antennas_are_stations_of_their_own(tmp_path):
    """A station with two antennas is two scenario stations (the second named NAME#2) under
    one contract; a name that clashes with an antenna's is refused."""
    feats = [_feature("sri", 37.25, -122.9, 1000, "b", antennas=2)]
    scen, cat, _ = _write(tmp_path, feats)
    (c,) = load_catalogue(cat, load_scenario(scen))
    assert [st.name for st in c.antenna_stations()] == ["sri", "sri#2"]
    feats.append(_feature("sri#2", 10.0, 10.0, 10, "b"))
    scen, cat, _ = _write(tmp_path, feats)
    with pytest.raises(InputError, match="not already used"):
        load_catalogue(cat, load_scenario(scen))


def test_contradicting_caps_are_infeasible_with_their_reason(tmp_path, capsys):
    """A required station with max_stations 0 admits no network: status infeasible, the
    reason names both, exit 1 and nothing written."""
    costs = {"providers": {"a": {}, "b": {}}, "max_stations": 0, "require": ["sri"]}
    scen, cat, cost = _write(tmp_path, [_feature(*s) for s in SITES[:3]], costs)
    out = tmp_path / "out"
    code, err = _run(["network", scen, "--catalogue", cat, "--costs", cost, "--out", str(out)], capsys)
    assert code == 1 and len(err) == 1 and err[0].startswith("status infeasible:"), err
    assert "max_stations 0" in err[0] and "require sri" in err[0]
    assert not out.exists() or not any(out.iterdir())


def _knapsack():
    """max 3 a + 2 b, a + b <= 1.5, a, b binary: relaxed optimum 4 (a = 1, b = 0.5, by hand),
    integer optimum 3 (a = 1)."""
    from swarmsched.program.model import LinearModel
    m = LinearModel()
    x = m.add_var("x", 2, 0.0, 1.0, integer=True)
    m.add_rows("cap", [(x, [[1.0, 1.0]])], hi=1.5)
    m.add_cost(x, [3.0, 2.0])
    return m


def test_lagrangian_bound_is_weak_duality_by_hand():
    from swarmsched.program.model import lagrangian_bound
    m = _knapsack()
    assert lagrangian_bound(m, [0.0]) == pytest.approx(5.0)     # every column at its upper bound
    assert lagrangian_bound(m, [2.0]) == pytest.approx(4.0)     # 1.5 x 2 + (3 - 2) x 1: the LP optimum
    assert lagrangian_bound(m, [-1.0]) == float("inf")          # the row has no lower side to price


def test_relaxation_bound_and_fixed_start_by_hand():
    from swarmsched.program.model import fixed_integers, relaxation_bound, solve_highs
    m = _knapsack()
    relaxed = relaxation_bound(m)
    assert relaxed.bound == pytest.approx(4.0, abs=1e-6) and relaxed.bound >= 4.0 - 1e-9
    assert relaxed.x == pytest.approx([1.0, 0.5], abs=1e-6)
    assert fixed_integers(m, {}) is None
    done = solve_highs(fixed_integers(m, {"x": [1.0, 0.0]}))
    assert done.status == "optimal" and done.objective == pytest.approx(3.0)
