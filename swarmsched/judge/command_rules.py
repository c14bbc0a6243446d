"""The rules of a command sequence a spacecraft can fly: dwell, slews, one set-up per keyed block.

Each rule takes one satellite's commands (:mod:`swarmsched.problem.commands`) and returns its
violations as data (:func:`~swarmsched.judge.command_replay.violation`, with the csv line):

* ``min_dwell``: a mode block (the maximal run of consecutive rows of one mode) lasts less
  than the mode's ``min_dwell_s``, unless it touches the start or the end of the horizon;
* ``slew``: the attitude changes between two rows without a ``slew`` row between them; a slew
  row is shorter than the model's slew time for its pair, or its ``FROM->TO`` is not the
  attitudes of the rows either side, or it carries payload or link (radios, stations,
  transmit time, bits, processing);
* ``setup_time``: a keyed block (:func:`~swarmsched.judge.command_replay.keyed_blocks`) sends
  data in its first ``setup_time_s`` (its set-up row is missing or too short).  A block that
  begins the horizon with data was set up before it.

Times are compared to :data:`TIME_TOL_S`, the millisecond of the file.
"""
from __future__ import annotations

from swarmsched.judge.command_replay import keyed_blocks, violation
from swarmsched.problem.commands import Command, Transitions
from swarmsched.judge.tolerances import FILE_TIME_S

__all__ = ["min_dwell", "slew", "setup_time", "TRANSITION_RULES", "TIME_TOL_S"]

#: Time tolerance of the transition rules [s]: the file's millisecond.
TIME_TOL_S = FILE_TIME_S

#: Rule name -> what it checks.
TRANSITION_RULES = {
    "min_dwell": "a mode block shorter than the mode's min_dwell_s (not at the horizon's edges)",
    "slew": "an attitude change without a slew row, or a slew row too short, mislabelled or with payload or link",
    "setup_time": "data inside the radio's set-up time at the start of a keyed block",
}


def _ordered(cmds: list[Command]) -> list[Command]:
    return sorted(cmds, key=lambda c: (c.start_s, c.end_s))


def _adjacent(a: Command, b: Command) -> bool:
    return abs(b.start_s - a.end_s) <= TIME_TOL_S


def min_dwell(cmds: list[Command], trans: Transitions, horizon_s: float) -> list[dict]:
    """``min_dwell`` of one satellite (module docstring)."""
    out = []
    ordered = _ordered(cmds)
    i = 0
    while i < len(ordered):
        j = i
        while j + 1 < len(ordered) and ordered[j + 1].mode == ordered[i].mode and _adjacent(ordered[j], ordered[j + 1]):
            j += 1
        first, last = ordered[i], ordered[j]
        length = last.end_s - first.start_s
        need = trans.dwell_s(first.mode)
        edge = first.start_s <= TIME_TOL_S or last.end_s >= horizon_s - TIME_TOL_S
        if not first.is_slew and not edge and length < need - TIME_TOL_S:
            lines = f"line {first.line}" if i == j else f"lines {first.line}-{last.line}"
            out.append(violation(first, "min_dwell", f"mode {first.mode} flown {length:.3f} s ({lines}); its "
                                 f"min_dwell_s is {need:g} s", need - length, "s"))
        i = j + 1
    return out


def _slew_row(prev: Command | None, c: Command, nxt: Command | None, trans: Transitions,
              horizon_s: float) -> list[dict]:
    out = []
    a, b = c.slew_attitudes
    before = None if prev is None else (prev.slew_attitudes[1] if prev.is_slew else prev.attitude)
    after = None if nxt is None else (nxt.slew_attitudes[0] if nxt.is_slew else nxt.attitude)
    if (before is not None and before != a) or (after is not None and after != b):
        out.append(violation(c, "slew", f"slews {c.attitude} between attitudes {before or '(start)'} and "
                             f"{after or '(end)'}"))
    need = trans.slew_time_s(a, b)
    edge = c.start_s <= TIME_TOL_S or c.end_s >= horizon_s - TIME_TOL_S
    if not edge and c.duration_s < need - TIME_TOL_S:
        out.append(violation(c, "slew", f"slew {c.attitude} takes {c.duration_s:.3f} s; the model's slew time "
                             f"is {need:g} s", need - c.duration_s, "s"))
    payload = [n for n, v in (("radios", c.radios), ("stations", c.stations), ("tx_s", c.tx_s > FILE_TIME_S),
                              ("bits", c.bits > 1.0), ("processed_bits", (c.processed_bits or 0.0) > 1.0)) if v]
    if payload:
        out.append(violation(c, "slew", f"slew row with payload or link ({', '.join(payload)})"))
    return out


def slew(cmds: list[Command], trans: Transitions, horizon_s: float) -> list[dict]:
    """``slew`` of one satellite (module docstring)."""
    out = []
    ordered = _ordered(cmds)
    for i, c in enumerate(ordered):
        prev = ordered[i - 1] if i > 0 and _adjacent(ordered[i - 1], c) else None
        nxt = ordered[i + 1] if i + 1 < len(ordered) and _adjacent(c, ordered[i + 1]) else None
        if c.is_slew:
            out += _slew_row(prev, c, nxt, trans, horizon_s)
        elif prev is not None and not prev.is_slew and prev.attitude != c.attitude:
            out.append(violation(c, "slew", f"attitude changes from {prev.attitude} (line {prev.line}) to "
                                 f"{c.attitude} without a slew row"))
    return out


def setup_time(cmds: list[Command], p) -> list[dict]:
    """``setup_time`` of one satellite (module docstring); ``p`` its problem (radio set-up times,
    names)."""
    out = []
    for block in keyed_blocks(cmds, p):
        setup = float(p.setup_time_s[0, block.radio])
        if setup <= 0 or not any(c.sends for c in block.rows):
            continue
        if block.start_s <= TIME_TOL_S and block.rows[0].sends:
            continue                                  # set up before the horizon
        end = block.start_s + setup
        for c in block.rows:
            if c.start_s >= end - TIME_TOL_S:
                break
            if c.sends:
                inside = min(c.end_s, end) - c.start_s
                out.append(violation(c, "setup_time", f"sends in the first {setup:g} s of the keyed block of "
                                     f"{p.radio_names[block.radio]} to {p.station_names[block.station]} from line "
                                     f"{block.rows[0].line} (its set-up: no data)", inside, "s"))
                break
    return out
