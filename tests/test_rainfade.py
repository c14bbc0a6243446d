"""Rain fade and the link confidence against a hand computation of ITU-R P.618-13
Sec. 2.2.1.1 (steps 1-10), with the recommendation's own inputs: the rain rate exceeded
0.01 % of the year (ITU-R P.837-7), the rain height (ITU-R P.839-4) and the specific
attenuation coefficients k, alpha (ITU-R P.838-3), read through itur's per-recommendation
functions; the steps themselves are written out here."""
import math

import numpy as np
import pytest

from swarmsched.comms.rainfade import exceedance_percent, rain_fade_db

BOULDER = dict(lat=40.01, lon=-105.24, alt_m=1600.0)     # instances/swarmex-sci.yaml
F_HZ = 8.2e9                                               # models/swarm-ex.yaml X band


def p618_by_hand(lat, lon, alt_m, f_ghz, el_deg, p_percent, tau_deg=45.0):
    import itur.models.itu837 as p837
    import itur.models.itu838 as p838
    import itur.models.itu839 as p839

    val = lambda q: float(getattr(q, "value", q))
    hs = alt_m / 1e3
    h_r = val(p839.rain_height(lat, lon))                                   # step 1
    th = math.radians(el_deg)
    ls = (h_r - hs) / math.sin(th)                                          # step 2 (theta >= 5 deg)
    lg = ls * math.cos(th)                                                  # step 3
    r001 = val(p837.rainfall_rate(lat, lon, 0.01))                          # step 4
    k, a = (float(v) for v in np.ravel(p838.rain_specific_attenuation_coefficients(f_ghz, el_deg, tau_deg)))
    gamma = k * r001 ** a                                                   # step 5
    r = 1.0 / (1.0 + 0.78 * math.sqrt(lg * gamma / f_ghz) - 0.38 * (1.0 - math.exp(-2.0 * lg)))   # step 6
    zeta = math.degrees(math.atan2(h_r - hs, lg * r))                       # step 7
    lr = lg * r / math.cos(th) if zeta > el_deg else (h_r - hs) / math.sin(th)
    chi = 36.0 - abs(lat) if abs(lat) < 36.0 else 0.0
    nu = 1.0 / (1.0 + math.sqrt(math.sin(th)) * (31.0 * (1.0 - math.exp(-el_deg / (1.0 + chi)))
                                                  * math.sqrt(lr * gamma) / f_ghz ** 2 - 0.45))
    a001 = gamma * lr * nu                                                  # steps 8-9
    if p_percent >= 1.0 or abs(lat) >= 36.0:                                # step 10
        beta = 0.0
    elif el_deg >= 25.0:
        beta = -0.005 * (abs(lat) - 36.0)
    else:
        beta = -0.005 * (abs(lat) - 36.0) + 1.8 - 4.25 * math.sin(th)
    expo = 0.655 + 0.033 * math.log(p_percent) - 0.045 * math.log(a001) - beta * (1.0 - p_percent) * math.sin(th)
    return a001 * (p_percent / 0.01) ** (-expo)


@pytest.mark.parametrize("confidence", [0.99, 0.999])
@pytest.mark.parametrize("el_deg", [10.0, 30.0, 60.0])
def test_boulder_x_band_fade_matches_p618_by_hand(confidence, el_deg):
    want = p618_by_hand(BOULDER["lat"], BOULDER["lon"], BOULDER["alt_m"], F_HZ / 1e9, el_deg,
                        exceedance_percent(confidence))
    got = float(rain_fade_db(BOULDER["lat"], BOULDER["lon"], BOULDER["alt_m"], F_HZ, el_deg, confidence))
    assert got == pytest.approx(want, rel=1e-3)
    assert want > 0.0


def test_tropical_station_below_one_percent_uses_the_latitude_term():
    # |lat| < 36 deg and p < 1 %: the beta term of step 10 is in play (Singapore, Ka band)
    want = p618_by_hand(1.35, 103.82, 0.0, 26.0, 20.0, 0.1)
    got = float(rain_fade_db(1.35, 103.82, 0.0, 26.0e9, 20.0, 0.999))
    assert got == pytest.approx(want, rel=1e-3)


def test_link_confidence_cuts_the_x_band_bits_per_joule_by_the_fade():
    from swarmsched.problem.build import build
    from swarmsched.scenario import load_scenario

    sc = load_scenario("instances/swarmex-sci.yaml")
    plain = build(sc, horizon_s=6 * 3600.0)
    held = build(sc, geometry=plain.geometry, horizon_s=6 * 3600.0, link_confidence=0.999)
    p, q = plain.problem, held.problem
    k = p.radio_names.index("xband")
    g = p.station_names.index("boulder")
    el = plain.geometry.elevation_deg[:, :, g]
    s, t = np.argwhere((p.alpha_bpj[:, :, g, k] > 0) & (el >= 10.0))[0]
    want_db = p618_by_hand(BOULDER["lat"], BOULDER["lon"], BOULDER["alt_m"], F_HZ / 1e9, float(el[s, t]), 0.1)
    # the build interpolates the fade on a 1 deg elevation grid
    assert q.alpha_bpj[s, t, g, k] / p.alpha_bpj[s, t, g, k] == pytest.approx(10 ** (-want_db / 10), rel=1e-3)
    assert q.alpha_bpj[s, t, g, k] < p.alpha_bpj[s, t, g, k]
    # UHF (below X band) holds no rain margin
    u = p.radio_names.index("uhf")
    np.testing.assert_array_equal(q.alpha_bpj[..., u], p.alpha_bpj[..., u])
    assert held.link_margin["fades"][0]["station"] == "boulder"


def test_confidence_outside_p618_range_is_refused():
    with pytest.raises(ValueError, match="0.001-5 %"):
        exceedance_percent(0.9)
