"""Attitude profiles: invariants fixed by geometry (seed 000 Eq. 5-20) and by TRIAD algebra."""
import numpy as np
import pytest

from swarmsched.errors import InputError
from swarmsched.power.attitude import (BodyFrame, StationView, aligned_constrained, attitude,
                                       clamp_to_cone, psi_cone_vector, unit)
from swarmsched.power.generation import profile_power_w, sun_in_body
from swarmsched.power.solar import SolarArray, make_panel

# Angle bounds to 1e-7 rad: pure float64 geometry, but arccos near 1 resolves only
# sqrt(2 x 1.1e-16) = 1.5e-8 rad.
TOL = 1e-7
MINUS_Z = np.array([0.0, 0.0, -1.0])
MINUS_Y = np.array([0.0, -1.0, 0.0])
PLUS_Y = np.array([0.0, 1.0, 0.0])


def _rng_units(rng, n):
    return unit(rng.normal(size=(n, 3)))


def _angle(a, b):
    return np.arccos(np.clip(np.einsum("ni,ni->n", unit(a), unit(b)), -1, 1))


def _states(rng, n, beta_spread=True):
    """Random circular states r [km], v [km/s] and Sun [km] (1 AU, random direction)."""
    r = 6798.14 * _rng_units(rng, n)
    t = unit(np.cross(r, rng.normal(size=(n, 3))))
    v = 7.657 * t
    sun = 1.496e8 * _rng_units(rng, n)
    return r, v, sun


def test_aligned_constrained_is_a_rotation_with_exact_primary_and_best_secondary():
    rng = np.random.default_rng(1)
    n = 500
    p, s = _rng_units(rng, n), _rng_units(rng, n)
    pb, sb = np.array([0.3, -1.0, 0.2]), np.array([1.0, 0.5, -0.7])
    R = aligned_constrained(pb, p, sb, s)
    assert np.allclose(np.einsum("nji,njk->nik", R, R), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0, atol=1e-12)
    pbu, sbu = pb / np.linalg.norm(pb), sb / np.linalg.norm(sb)
    assert np.allclose(R @ pbu, p, atol=1e-12)                       # primary exactly aligned
    sec = R @ sbu
    normal = unit(np.cross(p, s))
    assert np.max(np.abs(np.einsum("ni,ni->n", sec, normal))) < 1e-12   # secondary in the (p, s) plane
    # and as close as possible: angle(sec, s) = |angle(p, s) - angle(pb, sb)| (the rigid body fixes
    # angle(pb, sb), the primary fixes p; the nearest reachable point lies on that great circle).
    best = np.abs(_angle(p, s) - np.arccos(pbu @ sbu))
    assert np.allclose(_angle(sec, s), best, atol=1e-9)


def test_aligned_constrained_degenerate_secondary_uses_fallback():
    p = np.array([[1.0, 0, 0]])
    R = aligned_constrained(MINUS_Z, p, MINUS_Y, p.copy(), fallback_dir=np.array([[0, 0, 1.0]]))
    assert np.allclose(R @ MINUS_Z, p)
    assert np.allclose(R @ MINUS_Y, [0, 0, 1.0])


def test_parallel_body_axes_rejected():
    with pytest.raises(InputError):
        aligned_constrained(MINUS_Y, np.ones((2, 3)), PLUS_Y, np.ones((2, 3)))


@pytest.mark.parametrize("psi_deg", [0.0, 15.0, 30.0, 45.0, 90.0])
def test_psi_cone_instrument_within_cone_and_incidence_matches_cases(psi_deg):
    rng = np.random.default_rng(int(psi_deg) + 7)
    n = 4000
    r, v, sun = _states(rng, n)
    R = attitude("psi-cone", r, v, sun, np.ones(n), options={"psi_deg": psi_deg})
    minus_z = R @ MINUS_Z
    psi = np.radians(psi_deg)
    assert np.all(_angle(minus_z, v) <= psi + TOL)
    s = unit(sun - r)
    # -Z lies in the Sun-velocity plane.
    assert np.max(np.abs(np.einsum("ni,ni->n", minus_z, unit(np.cross(v, s))))) < 1e-9
    # Array incidence from the case analysis of Eq. 5-16 (derived in attitude.py):
    # theta = (90 - psi) - SV (case I), 0 (II, III), SV - (90 + psi) (IV).
    sv = np.degrees(_angle(s, v))
    expected = np.where(sv < 90 - psi_deg, (90 - psi_deg) - sv,
                        np.where(sv < 90 + psi_deg, 0.0, sv - (90 + psi_deg)))
    incidence = np.degrees(_angle(R @ MINUS_Y, s))
    assert np.allclose(incidence, expected, atol=1e-5)   # deg; arccos resolution near 0 is ~1e-6 deg


def test_psi_cone_matches_eq17_with_signs_corrected():
    """Eq. 17 as L = v - x S with the paper's x in cases I-II and -x in III-IV (see attitude.py).

    The printed signs of cases III-IV give a different vector: that is the ambiguity noted.
    """
    rng = np.random.default_rng(3)
    n = 2000
    v, s = _rng_units(rng, n), _rng_units(rng, n)
    psi = np.radians(30.0)
    sv = _angle(s, v)
    d90 = np.pi / 2
    x = np.select([sv < d90 - psi, sv < d90, sv < d90 + psi],
                  [np.sin(psi) / np.sin(np.pi - psi - sv),            # Eq. 6
                   np.sin(d90 - sv),                                   # Eq. 9
                   -np.sin(sv - d90)],                                 # Eq. 12, sign corrected
                  -np.sin(psi) / np.sin(sv - psi))                     # Eq. 15, sign corrected
    eq17 = unit(v - x[:, None] * s)
    ours = psi_cone_vector(v, s, psi, fallback=np.cross(v, s))
    assert np.allclose(ours, eq17, atol=1e-9)
    printed = unit(v - np.abs(x)[:, None] * s)
    case34 = sv > d90 + 1e-3
    assert np.all(np.linalg.norm(printed[case34] - ours[case34], axis=1) > 1e-6)


def test_psi_cone_equals_sun_pointing_inside_the_band():
    rng = np.random.default_rng(4)
    n = 3000
    r, v, sun = _states(rng, n)
    arr = SolarArray((make_panel("a", MINUS_Y, 10.0),))
    lit = np.ones(n)
    p_psi = profile_power_w("psi-cone", arr, r, v, sun, lit, {"psi_deg": 30})
    p_sun = profile_power_w("sun", arr, r, v, sun, lit)
    sv = np.degrees(_angle(sun - r, v))
    band = (sv >= 60) & (sv <= 120)
    assert band.sum() > 500
    assert np.allclose(p_psi[band], p_sun[band], atol=1e-9)
    assert np.all(p_psi[~band] < p_sun[~band])


def test_phi_cone_equals_sun_pointing_near_zenith_and_stays_in_cone():
    rng = np.random.default_rng(5)
    n = 3000
    r, v, sun = _states(rng, n)
    arr = SolarArray((make_panel("a", MINUS_Y, 10.0),))
    lit = np.ones(n)
    for lp_on in (True, False):
        R = attitude("phi-cone", r, v, sun, lit, options={"phi_deg": 30, "lp_on": lp_on})
        assert np.all(_angle(R @ MINUS_Y, r) <= np.radians(30) + TOL)
        if not lp_on:   # Eq. 20: -Z on z x S
            zs = unit(np.cross(unit(r), unit(sun - r)))
            assert np.allclose(R @ MINUS_Z, zs, atol=1e-9)
        else:           # -Z as close to ram as the primary allows: in the (zeta, v) plane
            zeta = R @ MINUS_Y
            assert np.max(np.abs(np.einsum("ni,ni->n", R @ MINUS_Z, unit(np.cross(zeta, v))))) < 1e-9
    p_phi = profile_power_w("phi-cone", arr, r, v, sun, lit, {"phi_deg": 30})
    p_sun = profile_power_w("sun", arr, r, v, sun, lit)
    sz = np.degrees(_angle(sun - r, r))
    near = sz <= 30
    assert near.sum() > 50
    assert np.allclose(p_phi[near], p_sun[near], atol=1e-9)
    # Outside, incidence = SZ - phi (Eq. 19: the cone edge nearest the Sun).
    inc = np.degrees(_angle(attitude("phi-cone", r, v, sun, lit) @ MINUS_Y, sun - r))
    assert np.allclose(inc[~near], sz[~near] - 30, atol=1e-5)


def test_eq19_and_eq18_are_clamped_vectors():
    rng = np.random.default_rng(6)
    z, s = _rng_units(rng, 2000), _rng_units(rng, 2000)
    sz = _angle(s, z)
    phi = np.radians(30)
    far = sz >= phi
    eq19 = unit(z + (np.sin(phi) / np.sin(sz - phi))[:, None] * s)
    ours = clamp_to_cone(z, s, phi, fallback=np.cross(z, s))
    assert np.allclose(ours[far], eq19[far], atol=1e-9)
    assert np.allclose(ours[~far], s[~far], atol=1e-12)
    sixty = np.radians(60)
    far60 = sz > sixty
    eq18 = unit(s + (np.sin(sz - sixty) / np.sin(sixty))[:, None] * z)
    assert np.allclose(clamp_to_cone(z, s, sixty, np.cross(z, s))[far60], eq18[far60], atol=1e-9)


def _one_station_view(r, station_km):
    d = station_km[None, :] - r
    return StationView(unit(d)[:, None, :], np.full((r.shape[0], 1), 30.0),
                       np.linalg.norm(d, axis=1)[:, None], np.array([10.0]))


def test_sci_eclipse_and_station_pointing():
    rng = np.random.default_rng(8)
    n = 1000
    r, v, sun = _states(rng, n)
    dark = np.zeros(n)
    R = attitude("sci", r, v, sun, dark)
    assert np.allclose(R @ MINUS_Z, unit(v), atol=1e-9)          # Alg. 1 line 5
    assert np.allclose(R @ MINUS_Y, unit(r), atol=1e-9)          # Alg. 2 line 2
    # A station visible (elevation 30 deg > 5): psi-cone with S -> -G: -Z within psi of ram,
    # +Y (X-band) exactly on G whenever angle(-G, v) is within [60, 120].
    station = 0.93 * r[0]
    st = _one_station_view(r, station)
    R = attitude("sci", r, v, sun, np.ones(n), stations=st)
    g = st.direction_eci[:, 0, :]
    assert np.all(_angle(R @ MINUS_Z, v) <= np.radians(30) + TOL)
    gv = np.degrees(_angle(-g, v))
    band = (gv >= 60) & (gv <= 120)
    assert band.sum() > 100
    assert np.allclose(R[band] @ PLUS_Y, g[band], atol=1e-9)
    # gs-track puts the X-band axis on the station exactly, everywhere it is visible.
    Rg = attitude("gs-track", r, v, sun, np.ones(n), stations=st)
    assert np.allclose(Rg @ PLUS_Y, g, atol=1e-9)
    # ... and falls back to Sun pointing when the station is below its mask.
    hidden = StationView(st.direction_eci, np.full((n, 1), 2.0), st.range_km, np.array([10.0]))
    Rh = attitude("gs-track", r, v, sun, np.ones(n), stations=hidden)
    assert np.allclose(Rh @ MINUS_Y, unit(sun - r), atol=1e-9)


def test_tumble_averages_a_quarter_of_peak():
    """Mean of max(0, cos) over uniformly random attitudes is 1/4 (analytic: int_0^{pi/2}
    cos t sin t dt / 2 = 1/4); checked against a Monte Carlo over random rotations."""
    arr = SolarArray((make_panel("flat", [0.3, -0.8, 0.5], 8.0),))
    assert np.allclose(profile_power_w("tumble", arr, *(np.zeros((3, 3)),) * 3, np.ones(3)), 2.0)
    rng = np.random.default_rng(9)
    q = unit(rng.normal(size=(200000, 4)))                      # uniform random rotations
    w, x, y, z = q.T
    R = np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
                  np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
                  np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)], -2)
    sun = np.broadcast_to([1.496e8, 0, 0], (len(q), 3))
    from swarmsched.power.solar import array_power_w
    p = array_power_w(arr, sun_in_body(R, np.zeros((len(q), 3)), sun), np.ones(len(q)))
    # Standard error of the mean: sd(max(0,cos)) ~ 0.32 x 8 W / sqrt(2e5) = 0.006 W; 5 sigma.
    assert abs(p.mean() - 2.0) < 0.03


@pytest.mark.parametrize("profile,options", [("wobble", {}), ("psi-cone", {"psi_deg": 95}),
                                             ("phi-cone", {"phi_deg": -1}), ("sci", {"lambda_deg": 91}),
                                             ("ram", {"bogus": 1})])
def test_bad_profile_input_is_one_input_error(profile, options):
    r = np.array([[6798.14, 0, 0]])
    with pytest.raises(InputError) as err:
        attitude(profile, r, np.array([[0, 7.6, 0]]), np.array([[1.5e8, 0, 0]]), np.ones(1), options=options)
    assert "\n" not in str(err.value)


def test_body_frame_axes_are_used():
    rng = np.random.default_rng(10)
    r, v, sun = _states(rng, 50)
    bf = BodyFrame(instrument_axis=(1, 0, 0), array_normal=(0, 0, 1), gnss_axis=(0, 0, 1), xband_axis=(0, 0, -1))
    R = attitude("sun", r, v, sun, np.ones(50), body_frame=bf)
    assert np.allclose(R @ np.array([0, 0, 1.0]), unit(sun - r), atol=1e-12)


# ----------------------------------------------------------------------------- scenario level
@pytest.fixture(scope="module")
def swarmex_day():
    from pathlib import Path

    from swarmsched.geometry import compute_geometry
    from swarmsched.scenario import load_scenario

    root = Path(__file__).resolve().parents[1]
    sc = load_scenario(root / "instances" / "swarmex-sci.yaml")
    sc = sc.model_copy(update={"duration_s": 86400.0, "step_s": 30.0})
    return sc, compute_geometry(sc, progress=False)


def test_mode_power_shapes_and_closed_forms(swarmex_day):
    from swarmsched.power.generation import mode_power_w
    from swarmsched.power.solar import solar_array_from_model

    sc, geo = swarmex_day
    out = mode_power_w(sc, geo)
    model = sc.spacecraft[0].model
    names = [m.name for m in model.modes]
    assert list(out) == [e.name for e in sc.spacecraft]
    peak = solar_array_from_model(model).peak_w
    for k, (name, p) in enumerate(out.items()):
        assert p.shape == (geo.grid.n_steps, len(names))
        lit = geo.sunlit_fraction[k]
        # Sun pointing: normal incidence whenever lit -> peak x sunlit fraction (to rounding).
        assert np.allclose(p[:, names.index("SAFE")], peak * lit, atol=1e-9)
        assert np.allclose(p[:, names.index("PHX")], peak / 4 * lit, atol=1e-12)
        # Same (profile, options) -> same column.
        assert np.array_equal(p[:, names.index("FPX1")], p[:, names.index("FPX2")])
        assert np.all(p >= 0) and np.all(p <= peak + 1e-9)


def test_station_directions_match_the_geometry_rotation(swarmex_day):
    from swarmsched.geometry.frames import gmst_rad, teme_to_ecef
    from swarmsched.geometry.stations import geodetic_to_ecef_km
    from swarmsched.power.generation import station_view

    sc, geo = swarmex_day
    sv = station_view(geo, 0)
    st = geo.stations[0]
    # Station inertial position = satellite + range x unit direction; rotated to Earth-fixed by
    # the geometry package's own GMST rotation it must be the WGS-84 station to < 1 m.
    st_eci = geo.r_eci_km[0] + geo.range_km[0][:, :1] * sv.direction_eci[:, 0, :]
    from swarmsched.geometry.sun import dut1_s
    dut1 = dut1_s(geo.grid.start_utc, geo.grid.t_s)
    th, thd = gmst_rad(geo.grid.jd, geo.grid.fr + dut1 / 86400.0)
    st_ecef, _ = teme_to_ecef(st_eci, None, th, thd)
    ref = geodetic_to_ecef_km(st.lat_deg, st.lon_deg, st.altitude_m)
    assert np.max(np.linalg.norm(st_ecef - ref, axis=1)) < 1e-3


def test_sci_points_xband_at_boulder_when_above_5_deg(swarmex_day):
    from swarmsched.power.attitude import attitude, body_frame_from
    from swarmsched.power.generation import station_view

    sc, geo = swarmex_day
    sv = station_view(geo, 0)
    el = sv.elevation_deg[:, 0]
    on = el > 5.0
    assert on.sum() > 10                     # Boulder passes over a day
    R = attitude("sci", geo.r_eci_km[0], geo.v_eci_km_s[0], geo.sun_eci_km, geo.sunlit_fraction[0],
                 options={"psi_deg": 30}, stations=sv, body_frame=body_frame_from(sc.spacecraft[0].model.body_frame))
    g = sv.direction_eci[:, 0, :]
    v = geo.v_eci_km_s[0]
    # Instrument within 30 deg of ram at every step; on a pass, the X-band axis (+Y) is at
    # max(0, |angle(-G, v) - 90| - 30) deg from the station (the psi-cone incidence with S -> -G).
    assert np.all(_angle(R @ MINUS_Z, v) <= np.radians(30) + TOL)
    gv = np.degrees(_angle(-g, v))
    expected = np.maximum(0.0, np.abs(gv - 90) - 30)
    got = np.degrees(_angle(R @ PLUS_Y, g))
    assert np.allclose(got[on], expected[on], atol=1e-5)
