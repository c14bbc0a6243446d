"""Geometry against skyfield (an independent implementation of frames, topocentric
look angles, Sun/shadow and pass finding) on the ISS TLE from skyfield's documentation."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

from swarmsched.geometry import Station, TimeGrid, compute_geometry_for
from swarmsched.geometry.orbits import satrec_from_tle
from swarmsched.geometry.sun import (SunInterpolator, skyfield_context, skyfield_times,
                                     sun_teme_exact_km)

# skyfield docs, "Earth Satellites" (ISS, epoch 2014-01-20), station "Bluffton, Ohio".
ISS_L1 = "1 25544U 98067A   14020.93268519  .00009878  00000-0  18200-3 0  5082"
ISS_L2 = "2 25544  51.6498 109.4756 0003572  55.9686 274.8005 15.49815350868473"
BLUFFTON = Station("bluffton", 40.8939, -83.8917, 0.0, 10.0)
# A second station with another mask, so multi-station indexing is exercised.
BOULDER = Station("boulder", 40.015, -105.27, 1655.0, 5.0)
STATIONS = [BLUFFTON, BOULDER]


@pytest.fixture(scope="module")
def case():
    warnings.simplefilter("ignore")
    from skyfield.api import EarthSatellite

    ts, eph = skyfield_context()
    grid = TimeGrid.from_horizon("2014-01-21T00:00:00Z", 86400.0, 30.0)
    geo = compute_geometry_for([satrec_from_tle(ISS_L1, ISS_L2)], grid, STATIONS, names=["ISS"])
    sat = EarthSatellite(ISS_L1, ISS_L2, "ISS", ts)
    t = skyfield_times(grid.start_utc, grid.t_s)
    return geo, sat, t, ts, eph


def test_teme_identical_to_skyfield(case):
    geo, sat, t, _, _ = case
    r, v, _ = sat._position_and_velocity_TEME_km(t)
    # Same sgp4 code on the same times: identical to rounding (1 mm).
    assert np.max(np.abs(r.T - geo.r_eci_km[0])) < 1e-6
    assert np.max(np.abs(v.T - geo.v_eci_km_s[0])) < 1e-9


def test_ecef_matches_skyfield_itrs(case):
    from skyfield.framelib import itrs

    geo, sat, t, _, _ = case
    d = np.linalg.norm(sat.at(t).frame_xyz(itrs).km.T - geo.r_ecef_km[0], axis=1)
    # We rotate by GMST (IAU 1982) in UT1 and ignore polar motion (< 0.5 arcsec -> < 17 m at
    # LEO); skyfield goes TEME->GCRS->ITRS with its full model.  Allow 50 m.
    assert np.max(d) < 0.05


@pytest.mark.parametrize("j", [0, 1])
def test_look_angles_match_skyfield_altaz(case, j):
    from skyfield.api import wgs84

    geo, sat, t, _, _ = case
    st = STATIONS[j]
    top = wgs84.latlon(st.lat_deg, st.lon_deg, st.altitude_m)
    alt, az, dist = (sat - top).at(t).altaz()
    # 0.01 deg elevation and 0.1 km range: a 50 m position difference seen from >= 400 km.
    assert np.max(np.abs(alt.degrees - geo.elevation_deg[0, :, j])) < 0.01
    assert np.max(np.abs(dist.km - geo.range_km[0, :, j])) < 0.1
    above = alt.degrees > 5  # azimuth is well defined away from the zenith/horizon noise
    daz = (az.degrees - geo.azimuth_deg[0, :, j] + 180.0) % 360.0 - 180.0
    assert np.max(np.abs(daz[above])) < 0.05


def test_sunlit_matches_skyfield_is_sunlit(case):
    geo, sat, t, _, eph = case
    theirs = sat.at(t).is_sunlit(eph)
    assert theirs.any() and (~theirs).any()
    frac = geo.sunlit_fraction[0]
    # skyfield: sunlit iff the line to the Sun's centre misses the Earth = our mid-penumbra
    # (fraction 0.5).  Compare outside 10 s of our refined eclipse edges (the penumbra of
    # a LEO lasts ~8 s; the Sun in skyfield is not precessed into TEME the same way).
    edges = np.array([(e.entry_utc - geo.grid.start_utc).total_seconds() for e in geo.eclipses]
                     + [(e.exit_utc - geo.grid.start_utc).total_seconds() for e in geo.eclipses])
    far = np.min(np.abs(geo.grid.t_s[:, None] - edges[None, :]), axis=1) > 10.0
    assert np.array_equal(theirs[far], (frac >= 0.5)[far])
    # Umbra is always shadow, full Sun always sunlit.
    assert not theirs[frac == 0.0].any()
    assert theirs[frac == 1.0].all()


@pytest.mark.parametrize("j", [0, 1])
def test_windows_match_find_events(case, j):
    geo, sat, _, ts, _ = case
    from skyfield.api import wgs84

    st = STATIONS[j]
    top = wgs84.latlon(st.lat_deg, st.lon_deg, st.altitude_m)
    t0 = ts.from_datetime(geo.grid.start_utc)
    t1 = ts.from_datetime(geo.grid.end_utc)
    times, events = sat.find_events(top, t0, t1, altitude_degrees=st.min_elevation_deg)
    when = np.array([x.timestamp() for x in times.utc_datetime()])
    aos = when[events == 0]
    los = when[events == 2]
    culm = times[events == 1]
    ours = [w for w in geo.windows if w.station == st.name]
    assert len(ours) == len(aos) == len(los) >= 4
    alt_culm = (sat - top).at(culm).altaz()[0].degrees
    for w, a, b, m in zip(ours, aos, los, alt_culm):
        # windows equal to skyfield's find_events within 2 s.
        assert abs(w.aos_utc.timestamp() - a) < 2.0
        assert abs(w.los_utc.timestamp() - b) < 2.0
        assert abs(w.duration_s - (b - a)) < 2.0
        # Our golden-section maximum vs skyfield's culmination: 0.01 deg.
        assert abs(w.max_elevation_deg - m) < 0.01


def test_sun_interpolation_matches_full_evaluation():
    grid = TimeGrid.from_horizon("2009-05-28T00:00:00Z", 2 * 86400.0, 97.0)
    interp = SunInterpolator(grid.start_utc, 0.0, grid.duration_s)
    exact = sun_teme_exact_km(grid.start_utc, grid.t_s)
    approx = interp(grid.t_s)
    cosang = np.sum(exact * approx, axis=1) / (
        np.linalg.norm(exact, axis=1) * np.linalg.norm(approx, axis=1))
    ang = np.arccos(np.clip(cosang, -1, 1))
    # interpolation error of the Sun direction < 1e-6 rad (0.2 arcsec).
    assert np.max(ang) < 1e-6
    assert np.max(np.abs(np.linalg.norm(exact, axis=1) - np.linalg.norm(approx, axis=1))) < 1.0
