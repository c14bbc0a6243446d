"""Models any solver can read: the exported MPS/LP solved by a second solver, and the
cvxpy route against HiGHS direct on every shipped instance."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from swarmsched.solvers import export_model, solve
from swarmsched.problem.build import build
from swarmsched.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
#: Every shipped scenario, over a short horizon [s] (the QB50 day on a few satellites).
SHIPPED = ("rax-1day.yaml", "rax-1day-fdr4.yaml", "cirbe.yaml", "swarmex-sci.yaml", "tle-fleet.yaml",
           "qb50-1day.yaml")
HORIZON_S = 3 * 3600.0


def _problem(name, horizon_s=HORIZON_S, sats=None):
    sc = load_scenario(ROOT / "instances" / name)
    if sats is not None:
        sc = sc.model_copy(update={"spacecraft": [sc.spacecraft[i] for i in sats]})
    return build(sc, fidelity="actualized", horizon_s=horizon_s).problem


def _scipy_milp_of(path):
    """Read a model file with HiGHS and solve it with scipy's ``milp`` (HiGHS' reader,
    scipy's own branch and bound driver): the optimum in the file's own sense."""
    import highspy
    from scipy.optimize import Bounds, LinearConstraint, milp
    from scipy.sparse import csc_matrix
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    assert h.readModel(str(path)) == highspy.HighsStatus.kOk
    lp = h.getLp()
    n, m = lp.num_col_, lp.num_row_
    a = lp.a_matrix_
    A = csc_matrix((np.asarray(a.value_), np.asarray(a.index_), np.asarray(a.start_)), shape=(m, n))
    sign = -1.0 if lp.sense_ == highspy.ObjSense.kMaximize else 1.0
    integ = np.array([int(v == highspy.HighsVarType.kInteger) for v in lp.integrality_] or [0] * n)
    res = milp(sign * np.asarray(lp.col_cost_), integrality=integ,
               bounds=Bounds(np.asarray(lp.col_lower_), np.asarray(lp.col_upper_)),
               constraints=LinearConstraint(A, np.asarray(lp.row_lower_), np.asarray(lp.row_upper_)),
               options={"mip_rel_gap": 1e-6})
    assert res.success, res.message
    return sign * res.fun + lp.offset_, list(lp.col_names_), list(lp.row_names_)


@pytest.mark.parametrize("suffix", [".mps", pytest.param(".lp", marks=pytest.mark.slow)])
def test_exported_milp_solved_by_scipy_gives_the_same_optimum(tmp_path, suffix):
    p = _problem("qb50-1day.yaml", horizon_s=2 * 3600.0, sats=(0, 1))     # two satellites that share passes
    path = tmp_path / f"fleet{suffix}"
    model = export_model(p, str(path), "milp", fidelity="actualized", perpetual="off")
    ours = solve(p, "milp", fidelity="actualized", perpetual="off", mip_gap=1e-6)
    theirs, cols, rows = _scipy_milp_of(path)
    gap = max(ours.mip_gap or 0.0, 1e-6)
    assert theirs == pytest.approx(ours.info["objective_utility_mbit"], rel=2 * gap, abs=1e-6)
    # the LP format lists columns in the order they first appear
    assert sorted(cols) == sorted(model.column_names()) and rows == model.row_names()
    assert any(r.startswith("station_shared_") for r in rows)     # the exclusivity rows are in the file


@pytest.mark.parametrize("name", [n if n not in ("qb50-1day.yaml", "swarmex-sci.yaml")
                                  else pytest.param(n, marks=pytest.mark.slow) for n in SHIPPED])
@pytest.mark.parametrize("method", ["lp", "milp"])
def test_cvxpy_and_highs_builds_give_the_same_objective(name, method):
    p = _problem(name, sats=(0, 1, 3) if name.startswith("qb50") else None)
    a = solve(p, method, fidelity="actualized", backend="highs", mip_gap=1e-7)
    b = solve(p, method, fidelity="actualized", backend="cvxpy", mip_gap=1e-7)
    assert a.status == b.status == "optimal"
    assert b.info["objective_utility_mbit"] == pytest.approx(a.info["objective_utility_mbit"], rel=1e-6, abs=1e-6)
