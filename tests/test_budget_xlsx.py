"""`budget --xlsx`: the workbook read back with openpyxl against the budget's own JSON."""
import json

import pytest

openpyxl = pytest.importorskip("openpyxl")

from swarmsched.cli import main

MODEL = "models/swarm-ex.yaml"
SEQ = "SCI Orbit w/ X-Band (GS dayside),OGNC Orbit w/ X-Band,Safe Mode Orbit"


@pytest.fixture(scope="module")
def book_and_json(tmp_path_factory):
    path = tmp_path_factory.mktemp("xlsx") / "budget.xlsx"
    assert main(["budget", MODEL, "--timelines", SEQ, "--beta", "0", "--xlsx", str(path)]) == 0
    import io
    from contextlib import redirect_stdout
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(["budget", MODEL, "--timelines", SEQ, "--beta", "0", "--json"]) == 0
    return openpyxl.load_workbook(path), json.loads(buf.getvalue())


def test_sheets(book_and_json):
    wb, _ = book_and_json
    assert wb.sheetnames == ["Verdict", "Loads", "Timelines", "SoC"]
    assert wb["SoC"]._charts, "the SoC sheet carries its chart"


def test_soc_column_matches_the_json(book_and_json):
    wb, data = book_and_json
    ws = wb["SoC"]
    soc = [r[8] for r in ws.iter_rows(min_row=2, values_only=True)]
    assert min(soc) == pytest.approx(100 * data["min_soc"], abs=1e-9)
    assert soc[-1] == pytest.approx(100 * data["final_soc"], abs=1e-9)
    gen = [r[4] for r in ws.iter_rows(min_row=3, values_only=True)]
    assert sum(gen) == pytest.approx(sum(o["generated_wh"] for o in data["orbits"]), rel=1e-12)


def test_verdict_and_orbit_rows_match_the_json(book_and_json):
    wb, data = book_and_json
    kv = {r[0]: r[1] for r in wb["Verdict"].iter_rows(values_only=True) if r and r[0]}
    assert kv["power-positive"] == ("yes" if data["power_positive"] else "no")
    assert kv["battery capacity [Wh]"] == pytest.approx(data["capacity_wh"])
    assert kv["min SoC [%]"] == pytest.approx(100 * data["min_soc"])


def test_mode_totals_are_seed000_fig3(book_and_json):
    # Fig. 3 mode totals: FPX1 25.51 W, FPX2 40.49 W, FPX3 56.24 W (the printed table rounds
    # each component to 0.01 W, so the sums agree to 0.01 W)
    wb, _ = book_and_json
    ws = wb["Loads"]
    head = [c.value for c in ws[1]]
    total = {r[0]: r for r in ws.iter_rows(values_only=True)}["total with contingency [W]"]
    for mode, watts in (("FPX1", 25.51), ("FPX2", 40.49), ("FPX3", 56.24)):
        assert total[head.index(mode)] == pytest.approx(watts, abs=0.011)


INSTANCE = "instances/swarmex-sci.yaml"


@pytest.fixture(scope="module")
def real_book_and_json(tmp_path_factory):
    import io
    from contextlib import redirect_stdout
    path = tmp_path_factory.mktemp("xlsx") / "real.xlsx"
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(["budget", INSTANCE, "--orbit", "real", "--timelines", SEQ, "--xlsx", str(path)]) == 0
    assert f"wrote {path}" in buf.getvalue()
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(["budget", INSTANCE, "--orbit", "real", "--timelines", SEQ, "--json"]) == 0
    return openpyxl.load_workbook(path), json.loads(buf.getvalue())


def test_real_orbit_workbook_is_the_replay(real_book_and_json):
    # every number of the real-orbit workbook is the simulator's replay, as the JSON reports it
    wb, data = real_book_and_json
    assert wb.sheetnames == ["Verdict", "Loads", "Timelines", "SoC"]
    assert wb["SoC"]._charts
    kv = {r[0]: r[1] for r in wb["Verdict"].iter_rows(values_only=True) if r and r[0]}
    assert kv["min SoC [%]"] == pytest.approx(100 * data["figures"]["min_soc"][0], abs=1e-9)
    assert kv["power-positive"] == ("yes" if data["power_positive"] else "no")
    assert kv["start (UTC)"] == data["orbits"][0]["node_utc"]
    soc = [r for r in wb["SoC"].iter_rows(min_row=2, values_only=True)]
    assert soc[-1][8] == pytest.approx(100 * data["figures"]["end_soc"][0], abs=1e-9)
    assert min(r[8] for r in soc) >= 100 * data["figures"]["min_soc"][0] - 1e-9   # step ends >= the in-step low
    for o, row in enumerate(data["orbits"]):
        gen_wh = sum(r[5] for r in soc[1:] if r[3] == o)
        assert gen_wh == pytest.approx(row["generated_wh"], rel=1e-12)
        assert {r[4] for r in soc[1:] if r[3] == o} == {row["timeline"]}
