"""swarmsched.heuristics: the baselines a competent operator would run.

``greedy`` (seed 002 Sec. IV-A: downlink at every opportunity) and ``energy_aware`` (the
greedy loop keying radios only on passes cheap in energy per bit).  The rolling horizon,
made of optimal solves, is :mod:`swarmsched.solvers.rolling`.
"""
from swarmsched.heuristics.energy_aware import energy_aware
from swarmsched.heuristics.greedy import Greedy, greedy

__all__ = ["greedy", "Greedy", "energy_aware"]
