"""Seed 000 Table 7 (and the improvement ratios of Tables 3-6) from first principles.

Set-up: the 7-7-6-7-7 co-planar array on -Y, circular orbit a = 6798.14 km, i = 52 deg, one
orbit at 1000 steps with the Sun fixed, conical shadow (swarmsched.power.orbit).

Peak.  Sun-pointing at beta 73.5 deg is never in eclipse and always at normal incidence, so
Table 7's 44.10 W *is* the array peak STK used.  Table 2 gives 34 x 1.18 W = 40.12 W (no
efficiency ratio) or 46.14 W (literal Eq. 4 with the eta/eta_STK = 1.15 factor): neither (see
swarmsched/power/solar.py).  We therefore calibrate one number, the peak = 44.10 W, and test
every other entry - the attitude geometry and the shadow - against the paper.

Profiles as the paper ran them (Sec. V-G: "The first of these improvements [no roll over at
beta < 20 deg] was made prior to the power analysis presented above"): ram and psi-cone with
the Eq. 18 no-roll limit (evidence: Table 7 has psi = phi = 21.95 W at beta 0, which holds only
without the roll; and Ram -> psi = +50.9 % of Table 3, which we reproduce to 0.1 point only
with it); SCI and OGNC with the generation zeroed during the downlink (Sec. V-H, V-L).
"""
import numpy as np
import pytest

from swarmsched.power.generation import profile_power_w
from swarmsched.power.orbit import circular_orbit
from swarmsched.power.solar import SolarArray, make_panel

PEAK_W = 44.10          # seed 000 Table 7, P_Sun at beta ~73.5 deg (100 % sunlit, normal incidence)
A_KM, INC_DEG = 6798.14, 52.0
BETA_MAX = 73.5

# seed 000 Table 7 [W]
TABLE7 = {
    0.0: {"ram": 14.55, "sun": 27.87, "psi": 21.95, "phi": 21.95, "sci": 18.75, "ognc": 18.75},
    BETA_MAX: {"ram": 43.19, "sun": 44.10, "psi": 44.10, "phi": 21.60, "sci": 41.01, "ognc": 19.37},
}
PROFILES = {
    "ram": ("ram", {"no_roll": True}),
    "ram_xband": ("ram", {"no_roll": True, "downlink_zero": True}),
    "sun": ("sun", {}),
    "psi": ("psi-cone", {"psi_deg": 30, "no_roll": True}),
    "phi": ("phi-cone", {"phi_deg": 30}),
    "sci": ("sci", {"downlink_zero": True}),
    "ognc": ("ognc", {"downlink_zero": True}),
}


@pytest.fixture(scope="module")
def means():
    arr = SolarArray((make_panel("7-7-6-7-7", [0, -1, 0], PEAK_W, cells=34),))
    out = {}
    for beta in (0.0, BETA_MAX):
        o = circular_orbit(A_KM, INC_DEG, beta, n_steps=1000)
        out[beta, "lit"] = o.sunlit_fraction.mean()
        for key, (prof, opts) in PROFILES.items():
            for frac in (None, 0.07):
                o2 = dict(opts)
                if frac is not None:
                    if "downlink_zero" not in opts:
                        continue
                    o2["downlink_fraction"] = frac
                p = profile_power_w(prof, arr, o.r_eci_km, o.v_eci_km_s, o.sun_eci_km, o.sunlit_fraction, o2)
                out[beta, key if frac is None else key + "7"] = p.mean()
    return out


def test_sunlit_fraction_table1(means):
    # Table 1: dayside 62 % / 100 %.  Ours 61.25 % at beta 0 (conical, spherical 6378.135 km
    # Earth): the paper rounds to whole percent; 1 point tolerance.
    assert means[0.0, "lit"] == pytest.approx(0.62, abs=0.01)
    assert means[BETA_MAX, "lit"] == 1.0


@pytest.mark.parametrize("key", ["ram", "psi", "phi"])
def test_table7_beta_max_geometry(means, key):
    # All sunlit, so only the attitude geometry and the calibrated peak enter: 0.5 % (0.22 W)
    # covers STK's 0.01 W rounding and its beta of "~73.5" (beta +-0.5 deg moves ram by 0.07 %).
    assert means[BETA_MAX, key] == pytest.approx(TABLE7[BETA_MAX][key], rel=0.005)


@pytest.mark.parametrize("key", ["sun", "ram", "psi", "phi"])
def test_table7_beta_zero(means, key):
    # At beta 0, STK's values are a common 3.1-3.5 % above ours for all four profiles, the
    # Sun-pointing one included (which depends only on peak x sunlit time): a factor outside the
    # attitude geometry (solar flux at the beta-min epoch, +-3.4 % over a year with the Sun
    # distance; or STK's Earth/shadow model), not the profiles.  Tolerance 4 %.
    assert means[0.0, key] == pytest.approx(TABLE7[0.0][key], rel=0.04)


@pytest.mark.parametrize("key", ["ram", "psi", "phi"])
def test_table7_beta_zero_relative_to_sun(means, key):
    # Normalised by the Sun-pointing value, that common factor cancels and the geometry lands
    # within 0.5 % of STK (ours: ram -0.4 %, psi/phi -0.4 %); tolerance 1 %.
    ours = means[0.0, key] / means[0.0, "sun"]
    paper = TABLE7[0.0][key] / TABLE7[0.0]["sun"]
    assert ours == pytest.approx(paper, rel=0.01)


@pytest.mark.parametrize("key", ["sci", "ognc"])
def test_table7_downlink_cases(means, key):
    # SCI/OGNC: the paper zeroes generation during the downlink "(~6 % duty cycle)" at peak
    # generation.  With 6 % we land within 1.1 % (beta 0) and 1.6 % (beta max) of Table 7;
    # tolerance 2 % at beta max and 4 % at beta 0 (plus the beta-0 common factor above).
    assert means[BETA_MAX, key] == pytest.approx(TABLE7[BETA_MAX][key], rel=0.02)
    assert means[0.0, key] == pytest.approx(TABLE7[0.0][key], rel=0.04)


@pytest.mark.parametrize("key,paper", [("sci7", 41.01), ("ognc7", 19.37), ("ram_xband7", 40.11)])
def test_paper_zeroed_seven_percent(means, key, paper):
    # The Table 7 - Table 3 differences say the zeroed window was 7.0 % of the orbit
    # (41.01 = 44.10 x 0.93; 3.09 W = 7.0 % of the 44.10 W peak; Table 4 ram 40.11).  With a 7 %
    # window the beta-max downlink entries land within 0.1 W (0.5 %).
    assert means[BETA_MAX, key] == pytest.approx(paper, rel=0.005)


@pytest.mark.parametrize("num,den,beta,paper,tol", [
    ("psi", "ram", 0.0, 0.509, 0.005),         # Table 3: +50.9 %
    ("psi", "ram", BETA_MAX, 0.021, 0.002),    # Table 3: +2.1 %
    ("sci", "ram_xband", 0.0, 0.632, 0.02),    # Table 4: +63.2 % (6 % window: 62.5 %; 7 %: 64.9 %)
    ("sci", "ram_xband", BETA_MAX, 0.022, 0.002),   # Table 4: +2.2 %
    ("phi", "ram", 0.0, 0.509, 0.005),         # Table 5: +50.9 %
    ("phi", "ram", BETA_MAX, -0.500, 0.003),   # Table 5: -50.0 %
    ("ognc", "ram_xband", 0.0, 0.632, 0.02),   # Table 6: +63.2 %
    ("ognc", "ram_xband", BETA_MAX, -0.517, 0.005),  # Table 6: -51.7 %
])
def test_improvement_ratios_tables_3_to_6(means, num, den, beta, paper, tol):
    # Ratios cancel the peak and the beta-0 common factor.  Tolerances in ratio points:
    # 0.2-0.5 points for the geometry-only ratios (the paper rounds to 0.1 point); 2 points where
    # the downlink window (6 % vs the paper's effective 7 %) enters at beta 0.
    ours = means[beta, num] / means[beta, den] - 1.0
    assert ours == pytest.approx(paper, abs=tol)


def test_psi_cone_without_no_roll_rolls_for_more_power():
    # Analytic beta-0 orbit averages (orbit angle u from the subsolar point, Sun in the plane,
    # cylindrical shadow entry at uc = 90 + acos(R/a) deg, per half orbit / pi):
    # with the roll: incidence 0 on [0, 30], u - 30 on [30, 90], 150 - u on [90, uc] (flipped);
    # with Eq. 18 (no roll): 0 on [0, 30], u - 30 on [30, uc].
    arr = SolarArray((make_panel("a", [0, -1, 0], 1.0),))
    o = circular_orbit(A_KM, INC_DEG, 0.0, n_steps=4000, shadow_model="cylindrical")
    p = profile_power_w("psi-cone", arr, o.r_eci_km, o.v_eci_km_s, o.sun_eci_km, o.sunlit_fraction, {})
    uc = np.pi / 2 + np.arccos(6378.135 / A_KM)          # cylindrical shadow entry
    # u in [0, 30]: 1; [30, 90]: cos(u - 30); [90, uc]: cos(150 - u) (flipped, case IV) - per half orbit.
    half = np.pi / 6 + np.sin(np.pi / 3) + (np.sin(uc - 5 * np.pi / 6) - np.sin(-np.pi / 3))
    assert p.mean() == pytest.approx(half / np.pi, abs=1e-3)   # 4000 steps: ~1e-4 discretisation
    p_nr = profile_power_w("psi-cone", arr, o.r_eci_km, o.v_eci_km_s, o.sun_eci_km, o.sunlit_fraction,
                           {"no_roll": True})
    half_nr = np.pi / 6 + np.sin(uc - np.pi / 6)         # no flip: cos(u - 30) all the way to uc
    assert p_nr.mean() == pytest.approx(half_nr / np.pi, abs=1e-3)
