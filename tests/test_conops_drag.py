"""Differential drag (seed 000 Sec. VI, Eq. 21) against hand-derived projected areas."""
import numpy as np
import pytest

from swarmsched.cli import main
from swarmsched.conops.drag import ballistic_coefficient_m2_kg, differential_drag, projected_area_m2
from swarmsched.power.timelines import make_timeline, timelines_from_model
from swarmsched.scenario import load_model

MODEL = "models/swarm-ex.yaml"
END_M2, SIDE_M2, WINGS_M2 = 0.01, 0.03405, 0.1362   # 100x100 mm end, 100x340.5 mm side, 4 wings


@pytest.fixture(scope="module")
def model():
    return load_model(MODEL)


def _one_mode(model, mode):
    return make_timeline(mode, [(mode, 100.0)], [m.name for m in model.modes])


def test_projected_area_of_a_unit_cube_along_a_diagonal():
    # a cube of unit faces seen along (1,1,1): the hexagon of area sqrt(3)
    faces = [type("F", (), {"normal_body": n, "area_m2": 1.0}) for n in np.vstack([np.eye(3), -np.eye(3)])]
    assert projected_area_m2(faces, np.array([[1.0, 1.0, 1.0]]))[0] == pytest.approx(np.sqrt(3.0))


def test_ram_pointing_shows_only_the_end_face(model):
    tls = {"ram": _one_mode(model, "PROP OPS"), "safe": _one_mode(model, "SAFE")}
    r = differential_drag(model, tls, "ram", "safe", 30.0)
    assert r.low_area_m2 == pytest.approx(END_M2, rel=1e-9)
    assert r.low_b_m2_kg == pytest.approx(2.2 * END_M2 / 4.0, rel=1e-9)   # Eq. 21 with C_D 2.2, 4 kg


def test_sun_pointing_at_beta_zero_sweeps_the_broad_sides(model):
    # -Y on the Sun, -Z toward nadir (SAFE): at beta 0 the velocity turns once in the Y-Z
    # plane, so the mean area is (2/pi) (side_Y + wings + end)
    tls = {"ram": _one_mode(model, "PROP OPS"), "safe": _one_mode(model, "SAFE")}
    r = differential_drag(model, tls, "ram", "safe", 0.0, steps_per_orbit=200)
    assert r.high_area_m2 == pytest.approx(2.0 / np.pi * (SIDE_M2 + WINGS_M2 + END_M2), rel=2e-3)
    # dB of the orbit averages: Eq. 21
    assert r.delta_b_of_avg_pct == pytest.approx(100 * (r.high_area_m2 - END_M2) / END_M2, rel=1e-9)


def test_table8_at_beta_min(model):
    # seed 000 Table 8: dB_avg 354.3 % for SCI (low drag) vs Safe Mode (high drag) at beta 0.
    # Tolerance 5 %: the paper's STK spacecraft is the scaled cubesat_3u.dae model (Table 2,
    # Eq. 4), whose dimensions it does not give; ours is the box and wings of the model file.
    # At beta 0 both attitudes keep the flow in the body Y-Z plane, where the faces of the box
    # and the co-planar wings never shade one another, so the face sum is the exact silhouette.
    r = differential_drag(model, timelines_from_model(model), "SCI", "SAFE", 0.0)
    assert r.low == "SCI Orbit w/ X-Band (GS dayside)" and r.high == "Safe Mode Orbit"
    assert r.delta_b_avg_pct == pytest.approx(354.3, rel=0.05)
    assert r.meets_requirement


def _beta_max_areas_m2(beta_deg: float, n: int = 20000):
    """Orbit-mean projected areas at a beta without eclipse, derived by hand: both attitudes hold
    -Y (array, wings) exactly on the Sun.  SCI (psi-cone, cases II-III all orbit: |SV - 90| <= 90 -
    beta < psi): -Z is the velocity turned by delta = SV - 90 toward the Sun, so the flow sees
    end * cos(delta) + (side + wings) * |sin(delta)|.  Safe: -Z toward nadir; the flow's part
    across the Sun line falls on the X side and the Z end by the projections below."""
    b = np.radians(beta_deg)
    u = (np.arange(n) + 0.5) * 2 * np.pi / n
    r = np.stack([np.cos(u), np.sin(u), 0 * u], 1)
    v = np.stack([-np.sin(u), np.cos(u), 0 * u], 1)
    s = np.array([np.cos(b), 0.0, np.sin(b)])
    vs = v @ s
    low = END_M2 * np.sqrt(1 - vs**2) + (SIDE_M2 + WINGS_M2) * np.abs(vs)
    v_perp = v - vs[:, None] * s
    z_nadir = -(r - (r @ s)[:, None] * s)
    z_nadir /= np.linalg.norm(z_nadir, axis=1, keepdims=True)
    along_z = np.abs(np.sum(v_perp * z_nadir, axis=1))
    along_x = np.sqrt(np.clip(np.sum(v_perp**2, axis=1) - along_z**2, 0, None))
    high = (SIDE_M2 + WINGS_M2) * np.abs(vs) + SIDE_M2 * along_x + END_M2 * along_z
    return low.mean(), high.mean()


def test_table8_at_beta_max_against_the_hand_geometry(model):
    # At beta_max = 73.5 deg (no eclipse: a sin(beta) > R_E) both SCI and Safe hold the array on
    # the Sun, so only the roll about the Sun line differs: dB is bounded by the box, far below the
    # paper's 200 % (documented in docs/modelling.md).  PROP OPS (1 %, ram) lowers SCI by < 1 %.
    r = differential_drag(model, timelines_from_model(model), "SCI", "SAFE", 73.5, steps_per_orbit=200)
    low_m2, high_m2 = _beta_max_areas_m2(73.5)
    assert r.low_area_m2 == pytest.approx(low_m2, rel=0.01)
    assert r.high_area_m2 == pytest.approx(high_m2, rel=0.005)
    assert r.delta_b_avg_pct < 200.0


def test_b_is_linear_in_cd_and_inverse_in_mass():
    assert ballistic_coefficient_m2_kg(0.05, 2.0, 4.0) == pytest.approx(0.025)


def test_drag_cli_prints_table8_rows(capsys):
    assert main(["drag", MODEL]) == 0
    out = capsys.readouterr().out
    assert "| 0 |" in out and "| 73.5 |" in out and "354.3" in out


def test_drag_cli_refuses_an_unknown_timeline(capsys):
    assert main(["drag", MODEL, "--low", "nope"]) == 2
    err = capsys.readouterr().err
    assert "--low" in err and "nope" in err
