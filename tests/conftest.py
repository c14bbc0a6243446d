"""What several test modules share: each shipped instance built once per test process.

Building a shipped day (its geometry: propagation, Sun, access windows refined to 0.05 s;
then the power per mode) is the same work in every module that replays it, so
:func:`shipped` caches the :class:`~swarmsched.problem.build.BuiltProblem` for the process
(one per pytest-xdist worker).  It is shared: a test that changes a problem takes a copy
(``built.problem.copy(...)``) and never writes into the cached arrays.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import pytest

from swarmsched.problem import ScheduleProblem
from swarmsched.problem.build import build
from swarmsched.scenario import load_scenario

INSTANCES = Path(__file__).resolve().parents[1] / "instances"


@lru_cache(maxsize=None)
def shipped(name: str):
    """The BuiltProblem of ``instances/NAME`` at its own horizon and step."""
    return build(load_scenario(INSTANCES / name))


@pytest.fixture(scope="session")
def rax_day():
    """``instances/rax-1day.yaml`` built (seed 002's RAX day, f_dr = 1)."""
    return shipped("rax-1day.yaml")


@pytest.fixture
def two_satellites_one_station():
    """Two satellites see one station in both steps of a 60 s-step, two-step horizon:
    satellite 0 sends 1000 bit/s, satellite 1 2000 bit/s, with energy to spare.

    By hand: the station can serve one satellite at a time, so the optimum (LP and
    MILP alike) gives both steps to satellite 1: 2 x 60 s x 2000 bit/s = 240 kbit.
    """
    sats = [ScheduleProblem.tiny([5.0, 5.0], [1.0, 1.0], rate_bps=r, satellite_names=[f"sat{i}"])
            for i, r in enumerate((1000.0, 2000.0))]
    return ScheduleProblem.concat(sats)
