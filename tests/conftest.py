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
