"""Beta angle and eclipse geometry against analytic results and the seed papers."""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from swarmsched.constants import EARTH_RADIUS_KM
from swarmsched.geometry import TimeGrid, compute_geometry_for
from swarmsched.geometry.orbits import satrec_from_elements
from swarmsched.geometry.sun import (skyfield_context, skyfield_times, sun_teme_exact_km,
                                     visible_disk_fraction)

#: WGS-72 J2 (the value sgp4 uses; Vallado, getgravconst('wgs72')).
J2_WGS72 = 0.001082616
EPOCH = "2024-01-01T00:00:00Z"


def swarmex():
    # seed 000 Eq. 2: a = 6798.14 km, e = 0.001, i = 52, RAAN 45, argp 90, M 0.
    return satrec_from_elements(EPOCH, 0.001, 52.0, 45.0, 90.0, 0.0, semi_major_axis_km=6798.14)


def cirbe():
    """seed 000 Sec. VIII: 500 km, 97 deg, circular; the node is put where beta = 0 at the
    epoch ("rotating the Sun"): sin(RAAN - ra_sun) = -cot(i) tan(dec_sun) makes n . s = 0."""
    sun = sun_teme_exact_km(TimeGrid.from_horizon(EPOCH, 1.0, 1.0).start_utc, np.array([0.0]))[0]
    ra, dec = math.atan2(sun[1], sun[0]), math.asin(sun[2] / np.linalg.norm(sun))
    i = math.radians(97.0)
    raan = ra + math.asin(-math.tan(dec) / math.tan(i))
    return satrec_from_elements(EPOCH, 0.0, 97.0, math.degrees(raan) % 360, 0.0, 0.0,
                                altitude_km=500.0)


def _beta_search(sat, days=365, step_s=6 * 3600.0):
    """Beta every 6 h over ``days`` from the epoch (to pick the epochs of the seed's cases)."""
    grid = TimeGrid.from_horizon(EPOCH, days * 86400.0, step_s)
    return grid, compute_geometry_for([sat], grid).beta_deg[0]


def _one_orbit(sat, t_start_s, step_s=5.0):
    grid0 = TimeGrid.from_horizon(EPOCH, 1.0, 1.0)
    start = grid0.utc_at(t_start_s)
    period_s = 2 * math.pi / sat.no_kozai * 60.0
    grid = TimeGrid.from_horizon(start, period_s, step_s)
    return compute_geometry_for([sat], grid), period_s


def test_visible_disk_fraction_hand_solved():
    # Equal disks (radius 1) at distance 1: lens area 2*pi/3 - sqrt(3)/2 (hand-solved).
    lens = 2 * math.pi / 3 - math.sqrt(3) / 2
    assert visible_disk_fraction(1.0, 1.0, 1.0) == pytest.approx(1 - lens / math.pi, rel=1e-12)
    assert visible_disk_fraction(0.01, 1.0, 0.5) == 0.0          # umbra
    assert visible_disk_fraction(0.01, 1.0, 1.5) == 1.0          # full Sun
    # Sun's centre exactly on a (locally straight) limb: half the disk, to curvature order a/b.
    assert visible_disk_fraction(0.0046, 1.2, 1.2) == pytest.approx(0.5, abs=2e-3)


def test_beta_matches_analytic_orbit_normal_and_skyfield_sun():
    warnings.simplefilter("ignore")
    from skyfield.sgp4lib import TEME

    sat = swarmex()
    grid = TimeGrid.from_horizon(EPOCH, 86400.0, 60.0)
    geo = compute_geometry_for([sat], grid)
    ts, eph = skyfield_context()
    sun = (eph["sun"] - eph["earth"]).at(skyfield_times(grid.start_utc, grid.t_s)).frame_xyz(TEME).km.T
    s_hat = sun / np.linalg.norm(sun, axis=1, keepdims=True)
    # Mean orbit normal with the secular J2 nodal regression (Vallado Eq. 9-41).
    n = sat.no_kozai / 60.0
    p = sat.a * EARTH_RADIUS_KM * (1 - sat.ecco**2)
    raan_dot = -1.5 * n * J2_WGS72 * (EARTH_RADIUS_KM / p) ** 2 * math.cos(sat.inclo)
    raan = sat.nodeo + raan_dot * (grid.t_s + (grid.jd[0] + grid.fr[0] - sat.jdsatepoch - sat.jdsatepochF) * 86400)
    i = sat.inclo
    normal = np.stack([np.sin(i) * np.sin(raan), -np.sin(i) * np.cos(raan),
                       np.full_like(raan, np.cos(i))], axis=1)
    beta_analytic = np.degrees(np.arcsin(np.sum(normal * s_hat, axis=1)))
    # 0.1 deg: ours is the osculating normal r x v, whose J2 short-period wobble of the node and
    # inclination is ~0.05 deg; the mean-element normal ignores it.
    assert np.max(np.abs(geo.beta_deg[0] - beta_analytic)) < 0.1


def test_swarmex_dayside_fraction_seed000_table1():
    sat = swarmex()
    grid, beta = _beta_search(sat)
    # seed 000 Fig. 5: beta swings between ~0 and ~73.5 deg.
    assert beta.min() < 1.0 or np.abs(beta).min() < 1.0
    assert np.abs(beta).max() > 73.5
    k0 = int(np.argmin(np.abs(beta)))
    geo0, _ = _one_orbit(sat, grid.t_s[k0])
    assert abs(geo0.beta_deg[0]).max() < 1.5
    day0 = float(np.mean(geo0.sunlit_fraction[0]))
    # seed 000 Table 1: 62 % dayside at beta 0 (STK).  Analytic cylinder at a = 6798.14 km:
    # 1 - asin(R/a)/pi = 61.3 %.  Tolerance 1.5 points: Table 1 is rounded to 1 %, e = 0.001
    # moves the altitude by +-7 km (0.3 points), our beta is within 1.5 deg of 0 (0.1 point),
    # and STK's Earth shape/shadow model differs from our spherical conical one.
    assert day0 == pytest.approx(0.62, abs=0.015)
    assert day0 == pytest.approx(1 - math.asin(EARTH_RADIUS_KM / 6798.14) / math.pi, abs=0.005)
    k1 = int(np.argmin(np.abs(np.abs(beta) - 73.5)))
    geo1, _ = _one_orbit(sat, grid.t_s[k1])
    # beta 73.5 > critical beta asin(R/a) = 69.8 deg: never in shadow -> exactly 100 %.
    assert np.abs(geo1.beta_deg[0]).min() > 70.0
    assert float(np.mean(geo1.sunlit_fraction[0])) == 1.0
    assert geo1.eclipses == []


def test_cirbe_period_and_eclipse_at_beta_zero():
    sat = cirbe()
    grid, beta = _beta_search(sat, days=1, step_s=600.0)
    k0 = int(np.argmin(np.abs(beta)))
    assert abs(beta[k0]) < 1.0
    # Three orbits from there: measure the nodal period and an eclipse.
    grid3 = TimeGrid.from_horizon(grid.utc_at(grid.t_s[k0]), 3 * 95 * 60.0, 5.0)
    geo = compute_geometry_for([sat], grid3)
    z = geo.r_eci_km[0, :, 2]
    up = np.nonzero((z[:-1] < 0) & (z[1:] >= 0))[0]
    t_up = grid3.t_s[up] - z[up] * 5.0 / (z[up + 1] - z[up])   # linear interpolation
    period_min = np.diff(t_up).mean() / 60.0
    # seed 000 Sec. VIII: a "94-minute orbit"; Kepler at a = 6878.1 km: 94.6 min; the J2
    # nodal period differs from the Keplerian one by < 0.2 min.
    assert period_min == pytest.approx(94.6, abs=0.3)
    full = [e for e in geo.eclipses if e.entry_utc > grid3.start_utc and e.exit_utc < grid3.end_utc]
    assert full
    # ~35-36 min eclipse at beta 0 (cylinder: asin(R/a)/pi * 94.6 min = 35.7 min).
    for e in full:
        assert 35.0 * 60 <= e.duration_s <= 36.5 * 60


def test_cylindrical_eclipse_and_conical_penumbra_match_analytic():
    sat = cirbe()
    a_km = 6378.135 + 500.0
    n_rad_s = sat.no_kozai / 60.0
    grid = TimeGrid.from_horizon(EPOCH, 2 * 95 * 60.0, 10.0)
    cyl = compute_geometry_for([sat], grid, shadow_model="cylindrical")
    assert set(np.unique(cyl.sunlit_fraction)) <= {0.0, 1.0}
    full = [e for e in cyl.eclipses if e.entry_utc > grid.start_utc and e.exit_utc < grid.end_utc]
    # Circular orbit, beta = 0, Sun at infinity: shadow arc 2 asin(R/a) at rate n.  3 s covers
    # the residual beta (< 0.4 deg), J2 (sgp4's mean motion vs the true angular rate) and e = 0.
    expected = 2 * math.asin(EARTH_RADIUS_KM / a_km) / n_rad_s
    assert full and all(abs(e.duration_s - expected) < 3.0 for e in full)
    # Conical: at beta = 0 the angle between the Sun and the Earth's limb changes at the orbital
    # rate, so the penumbra lasts 2 * (Sun apparent radius) / n = 8.4 s (Sun radius 695700 km
    # at 1 AU, 0.99 AU in January).
    entry = (full[0].entry_utc - grid.start_utc).total_seconds()
    fine = TimeGrid.from_horizon(grid.utc_at(entry - 30.0), 60.0, 0.1)
    con = compute_geometry_for([sat], fine)
    f = con.sunlit_fraction[0]
    penumbra_s = np.count_nonzero((f > 0) & (f < 1)) * 0.1
    sun_radius_rad = 695700.0 / float(np.linalg.norm(con.sun_eci_km[0]))
    assert penumbra_s == pytest.approx(2 * sun_radius_rad / n_rad_s, abs=0.5)
    assert f[0] == 1.0 and f[-1] == 0.0 and np.all(np.diff(f) <= 1e-12)   # monotone entry
