"""swarmsched.judge: every figure that leaves the program comes from here.

``simulate`` (the step replay, docs/architecture.md Sec. 2), ``fine_replay`` (the plan at
1 s on geometry recomputed at 1 s), the tolerances both share, ``Violation`` and the
status decisions (``swarmsched.judge.status``).
"""
from swarmsched.judge.fine import FineTrace, fine_replay
from swarmsched.judge.simulate import Trace, Violation, simulate
from swarmsched.judge.status import STATUSES, map_status
from swarmsched.judge.verdict import judge

__all__ = ["simulate", "Trace", "Violation", "fine_replay", "FineTrace", "STATUSES", "map_status", "judge"]
