"""``swarmsched power`` and ``swarmsched beta``: output contract, physics checks, bad input."""
import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

from swarmsched.cli import main
from swarmsched.constants import EARTH_MU_KM3_S2, EARTH_RADIUS_KM

ROOT = Path(__file__).resolve().parents[1]
SWARMEX = str(ROOT / "instances" / "swarmex-sci.yaml")
A_KM = 6798.14   # seed 000 Eq. 2, the instance's first spacecraft


def _run_json(capsys, args):
    code = main(args)
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def test_power_json_contract_and_physics(capsys):
    d = _run_json(capsys, ["power", SWARMEX, "--beta", "73.5", "--json", "--profile", "sun",
                           "--profile", "phi-cone", "--profile", "tumble"])
    assert set(d) == {"schema_version", "beta_deg", "sunlit_fraction", "peak_w", "period_s", "profiles"}
    assert set(d["profiles"]) == {"sun", "phi-cone", "tumble"}
    for v in d["profiles"].values():
        assert set(v) == {"mean_w", "energy_wh", "min_w", "max_w"}
        assert all(isinstance(x, float) for x in v.values())
    # Kepler: T = 2 pi sqrt(a^3 / mu); the synthetic orbit is exactly circular.
    assert d["period_s"] == pytest.approx(2 * math.pi * math.sqrt(A_KM**3 / EARTH_MU_KM3_S2), rel=1e-12)
    assert d["sunlit_fraction"] == 1.0                      # beta 73.5 > 69.7 deg: never in shadow
    # Literal Eq. 4 from Table 2: 34 cells x 1.18 W x 0.322/0.28 (see power/solar.py).
    assert d["peak_w"] == pytest.approx(46.138, abs=1e-6)
    sun = d["profiles"]["sun"]
    assert sun["mean_w"] == pytest.approx(d["peak_w"], rel=1e-12)
    assert sun["energy_wh"] == pytest.approx(sun["mean_w"] * d["period_s"] / 3600, rel=1e-12)
    # phi-cone / sun = Table 7's 21.60 / 44.10 (independent of the peak); 0.5 % as in the reference tests.
    assert d["profiles"]["phi-cone"]["mean_w"] / d["peak_w"] == pytest.approx(21.60 / 44.10, rel=0.005)
    assert d["profiles"]["tumble"]["mean_w"] == pytest.approx(d["peak_w"] / 4, rel=1e-12)


def test_power_beta_zero_sunlit_fraction_and_defaults(capsys):
    d = _run_json(capsys, ["power", SWARMEX, "--beta", "0", "--json"])
    # Cylindrical-shadow value 1 - asin(R/a)/pi = 0.6128; the conical umbra/penumbra model lands
    # within 0.002 of it (penumbra ~8 s each side of a 93-min orbit); 0.003 tolerance.
    assert d["sunlit_fraction"] == pytest.approx(1 - math.asin(EARTH_RADIUS_KM / A_KM) / math.pi, abs=0.003)
    # Default profiles: sun, ram and every (profile, options) the model's modes use.
    model = yaml.safe_load((ROOT / "models" / "swarm-ex.yaml").read_text())
    names = {k.split(":")[0] for k in d["profiles"]}
    assert {"sun", "ram"} <= names
    assert {m["attitude"] for m in model["modes"]} <= names


def test_power_profile_options_syntax(capsys):
    d = _run_json(capsys, ["power", SWARMEX, "--beta", "0", "--json", "--profile", "psi-cone:psi_deg=30,no_roll=true",
                           "--profile", "phi-cone"])
    # Table 7 at beta 0: psi-cone (with the paper's no-roll limit) = phi-cone (21.95 W both).
    keys = list(d["profiles"])
    assert d["profiles"][keys[0]]["mean_w"] == pytest.approx(d["profiles"][keys[1]]["mean_w"], rel=1e-6)


def test_power_plot_written_atomically(tmp_path, capsys):
    out = tmp_path / "power.png"
    assert main(["power", SWARMEX, "--beta", "0", "--profile", "ram", "--profile", "psi-cone", "--plot", str(out)]) == 0
    capsys.readouterr()
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["power.png"]


@pytest.mark.parametrize("args,needle", [
    (["--beta", "95"], "beta"),
    (["--beta", "-90.5"], "beta"),
    (["--beta", "0", "--profile", "wobble"], "wobble"),
    (["--beta", "0", "--profile", "psi-cone:psi_deg=95"], "psi_deg"),
    (["--beta", "0", "--profile", "phi-cone:phi_deg=-5"], "phi_deg"),
    (["--beta", "0", "--plot", "/nonexistent-dir/x.png"], "--plot"),
])
def test_power_bad_input_one_line_exit_2(capsys, args, needle):
    assert main(["power", SWARMEX] + args) == 2
    out, err = capsys.readouterr()
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in err
    assert out == ""


def test_power_zero_panel_normal_is_bad_input(tmp_path, capsys):
    model = yaml.safe_load((ROOT / "models" / "swarm-ex.yaml").read_text())
    model["solar_array"]["panels"][0]["normal_body"] = [0, 0, 0]
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(model))
    sc = yaml.safe_load(Path(SWARMEX).read_text())
    sc["spacecraft"] = sc["spacecraft"][:1]
    sc["spacecraft"][0]["model"] = "m.yaml"
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(sc))
    assert main(["power", str(tmp_path / "s.yaml"), "--beta", "0"]) == 2
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "normal_body" in lines[0]


def test_beta_history_matches_skyfield_and_paper(capsys):
    from skyfield.api import EarthSatellite

    from swarmsched.geometry.history import beta_history
    from swarmsched.geometry.orbits import satrec_from_orbit, tle_lines
    from swarmsched.geometry.sun import skyfield_context
    from swarmsched.scenario import load_scenario

    d = _run_json(capsys, ["beta", SWARMEX, "--days", "62", "--json"])
    sat = d["satellites"]["SWARM-EX-1"]
    # Seed 000 Sec. V-A / Fig. 5: beta oscillates between ~0 and ~73.5 deg with a period of ~30 days.
    # Over 62 days from the instance epoch (2024-03-20) the extremes reached depend on the season;
    # the hard bounds are |beta| <= i + obliquity = 52 + 23.44 deg, and |beta| crosses zero.
    assert sat["min_abs_deg"] < 0.5
    assert sat["max_abs_deg"] <= 52.0 + 23.44 + 0.1
    # |beta| period = half the synodic period of the node w.r.t. the Sun,
    # 180 / (|dOmega/dt| + dRA_sun/dt); sgp4's secular J2 node rate for this orbit is 4.91 deg/day,
    # the Sun's mean 0.9856 deg/day (its RA rate varies 0.90-1.09 deg/day over the year: 3 %).
    sc = load_scenario(SWARMEX)
    rec = satrec_from_orbit(sc.spacecraft[0].orbit)
    node_deg_day = abs(rec.nodedot) * 1440 * 180 / math.pi
    assert sat["abs_period_days"] == pytest.approx(180 / (node_deg_day + 0.9856), rel=0.03)
    assert 25 < sat["abs_period_days"] < 35              # seed 000: "a period of around 30 days"
    # Sample values against skyfield directly (EarthSatellite GCRS state + DE421 Sun): 0.02 deg
    # (light-time / aberration of the Sun, ~0.006 deg, are in neither or one of the two).
    t_s, names, b, _ = beta_history(sc, 3.0)
    ts, eph = skyfield_context()
    l1, l2 = tle_lines(rec)
    es = EarthSatellite(l1, l2, ts=ts)
    pick = np.arange(0, len(t_s), 97)
    start = sc.start_utc
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t = ts.utc(start.year, start.month, start.day, start.hour, start.minute, start.second + t_s[pick])
        geo = es.at(t)
        r, v = geo.position.km.T, geo.velocity.km_per_s.T
        s = (eph["sun"] - eph["earth"]).at(t).position.km.T
    h = np.cross(r, v)
    ref = np.degrees(np.arcsin(np.einsum("ni,ni->n", h / np.linalg.norm(h, axis=1)[:, None],
                                         s / np.linalg.norm(s, axis=1)[:, None])))
    assert np.max(np.abs(b[0][pick] - ref)) < 0.02


def test_beta_bad_days(capsys):
    assert main(["beta", SWARMEX, "--days", "0"]) == 2
    assert "--days" in capsys.readouterr().err


def test_power_eol_degrades_the_peak(capsys):
    bol = _run_json(capsys, ["power", SWARMEX, "--beta", "0", "--json", "--profile", "sun"])
    eol = _run_json(capsys, ["power", SWARMEX, "--beta", "0", "--json", "--profile", "sun", "--eol", "--year", "2"])
    d = yaml.safe_load((ROOT / "models" / "swarm-ex.yaml").read_text())["solar_array"]["degradation_per_year"]
    assert eol["peak_w"] == pytest.approx(bol["peak_w"] * (1 - d) ** 2, rel=1e-12)
    assert eol["profiles"]["sun"]["mean_w"] == pytest.approx(bol["profiles"]["sun"]["mean_w"] * (1 - d) ** 2, rel=1e-12)
