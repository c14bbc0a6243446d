"""The seed 000 Sec. VII power budget on the SWARM-EX model."""
from pathlib import Path

import pytest

from swarmsched.errors import InputError
from swarmsched.power.budget import BudgetSettings, array_for, budget, check_year, orbit_power, verdict
from swarmsched.power.battery import Battery
from swarmsched.power.loads import mode_loads, orbit_average_load_w
from swarmsched.power.timelines import timelines_from_model
from swarmsched.scenario import load_model

MODELS = Path(__file__).resolve().parents[1] / "models"
BETA_MIN, BETA_MAX = 0.0, 73.5  # seed 000 Sec. V-A, Fig. 5

# Seed 000 Sec. VII: "the SWARM-EX spacecraft will remain power-positive during all thirteen
# orbital timelines".  Our figure differs for one case, asserted here with the reason:
# UHF Commissioning at beta 0.  The model file assumes (it is not in the paper) that the UHF
# commissioning modes fly uncontrolled ("tumble": a flat one-sided array averages a quarter of
# its peak) while drawing the ADCS's 5.45 W; 0.25 x 46.14 W x 62 % sunlit = 7.1 W cannot carry
# the 8.8 W orbit-average load.  At beta 73.5 (no eclipse, 11.5 W) it can.
NOT_POWER_POSITIVE = {("UHF Commissioning Orbit", BETA_MIN)}


@pytest.fixture(scope="module")
def swarmex():
    model = load_model(MODELS / "swarm-ex.yaml")
    return model, timelines_from_model(model)


@pytest.mark.parametrize("beta", [BETA_MIN, BETA_MAX])
def test_thirteen_timelines_power_positive_at_bol(swarmex, beta):
    model, tls = swarmex
    # the 13 of Fig. 4, plus the model's pass-free variants for orbits without a ground pass
    assert sum("Fig. 4" in (t.source or "") for t in model.timelines) == 13
    s = BudgetSettings(beta_deg=beta)
    for name in tls:
        run = budget(model, [name], s, tls, n_orbits=1)
        expected = (name, beta) not in NOT_POWER_POSITIVE
        assert run.verdict.power_positive is expected, (name, beta, run.verdict)
        if not expected:
            # The reason, computed outside the budget: tumble generation = peak/4 x sunlit
            # fraction (orbit mean), below the duty-weighted load.
            op = orbit_power(model, {name: tls[name]}, s)
            peak = array_for(model, s).peak_w
            gen_avg = op.by_timeline[name][0].mean()
            assert gen_avg == pytest.approx(0.25 * peak * op.sunlit_fraction.mean(), rel=1e-9)
            load_avg = orbit_average_load_w(mode_loads(model), tls[name].duty_by_mode_pct)
            assert gen_avg < load_avg
            assert run.verdict.hours_to_depletion is not None and run.verdict.hours_to_depletion > 0


def test_depletion_time_simulated_agrees_with_slope(swarmex):
    # Two methods for the one depleting case: stepping until the floor, and extrapolating the
    # per-orbit deficit after 3 orbits.  They must agree within one orbit (93 min): the first
    # orbit starts full and curtails, so the slope is not exactly constant from the start.
    model, tls = swarmex
    s = BudgetSettings(beta_deg=BETA_MIN)
    name = "UHF Commissioning Orbit"
    op = orbit_power(model, {name: tls[name]}, s)
    b = model.battery
    bat = Battery(b.capacity_wh, b.min_soc * b.capacity_wh, b.charge_efficiency, b.discharge_efficiency)
    sim = verdict(op.by_timeline, [name], op.step_s, bat, bat.capacity_wh)
    ext = verdict(op.by_timeline, [name], op.step_s, bat, bat.capacity_wh, max_repeats=3)
    assert sim.depletion_basis == "simulated" and ext.depletion_basis == "extrapolated"
    assert sim.hours_to_depletion == pytest.approx(ext.hours_to_depletion, abs=op.period_s / 3600.0)


def test_safe_mode_at_beta_max_generates_the_peak_all_orbit(swarmex):
    # Analytic: at beta 73.5 the orbit never enters eclipse (seed 000 Table 1) and Safe Mode is
    # Sun-pointing (SAFE, SP4, SP5 all "sun"; its UHF pass needs no pointing), so the orbit
    # energy is the array peak x period.  The peak by hand, seed 000 Eq. 4 with Table 2:
    # 34 cells x 1.18 W x (0.322 / 0.28) = 46.138 W.
    model, tls = swarmex
    s = BudgetSettings(beta_deg=BETA_MAX)
    run = budget(model, ["Safe Mode Orbit"], s, tls, n_orbits=1)
    peak = 34 * 1.18 * 0.322 / 0.28
    hours = run.settings["period_s"] / 3600.0
    # 1e-6 relative: the orbit's sunlit fraction is exactly 1 at this beta.
    assert run.orbits[0].generated_wh == pytest.approx(peak * hours, rel=1e-6)
    # Configurable array (Sec. VII): the STK reference array of Table 2 (2 wings x 7, 1 body
    # x 7 cells of 1.03 W, 28 %) makes every Eq. 4 ratio 1: 21 x 1.03 W = 21.63 W.
    s_ref = BudgetSettings(beta_deg=BETA_MAX, wing_panels=2, cells_per_wing=7, body_panels=1,
                           cells_per_body=7, cell_peak_power_w=1.03, cell_efficiency=0.28)
    run_ref = budget(model, ["Safe Mode Orbit"], s_ref, tls, n_orbits=1)
    assert run_ref.orbits[0].generated_wh == pytest.approx(21 * 1.03 * hours, rel=1e-6)
    # Cell temperature 20 C above the reference with the model's -0.22 %/C: factor 0.956.
    s_hot = BudgetSettings(beta_deg=BETA_MAX, cell_temperature_c=48.0)
    run_hot = budget(model, ["Safe Mode Orbit"], s_hot, tls, n_orbits=1)
    assert run_hot.orbits[0].generated_wh == pytest.approx(peak * 0.956 * hours, rel=1e-6)


def test_mixed_sequence_bookkeeping_and_bounds(swarmex):
    # Three different timelines (Sec. VII: orbits 1, 2, 3), EOL year 5, 10 % contingency.
    model, tls = swarmex
    s = BudgetSettings(beta_deg=30.0, year=5.0, contingency=0.1)
    seq = ["SCI Orbit w/ X-Band (GS dayside)", "OGNC Orbit w/ X-Band", "Safe Mode Orbit"]
    run = budget(model, seq, s, tls, n_orbits=9)
    tr = run.trace
    assert tr.bookkeeping_residual_wh() <= 1e-9 * (tr.generated_wh.sum() + tr.demand_wh.sum())
    assert tr.stored_wh.max() <= tr.capacity_wh * (1 + 1e-12)
    # Capacity after 5 years of compound 3 %/yr fade (the model's rate).
    assert tr.capacity_wh == pytest.approx(77.0 * 0.97 ** 5, rel=1e-12)
    assert [o.timeline for o in run.orbits] == seq * 3
    # Demand of an orbit = the duty-weighted load x period, with contingency.
    loads = mode_loads(model, 0.1)
    hours = run.settings["period_s"] / 3600.0
    for o in run.orbits[:3]:
        assert o.demand_wh == pytest.approx(orbit_average_load_w(loads, tls[o.timeline].duty_by_mode_pct) * hours,
                                            rel=1e-12)


def test_year_range_and_contingency_errors(swarmex):
    with pytest.raises(InputError, match="--year.*31.*0, 30"):
        check_year(31)
    with pytest.raises(InputError, match="--year"):
        check_year(-1)
    model, tls = swarmex
    with pytest.raises(InputError, match="contingency"):
        budget(model, ["Safe Mode Orbit"], BudgetSettings(contingency=-0.05), tls)
