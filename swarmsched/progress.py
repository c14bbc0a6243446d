"""Progress of long solves on stderr: a MIP's incumbent, bound and gap as HiGHS moves them,
and the rounds of a decomposition (:func:`say_progress`), inside a :func:`progress_lines`
block (the command line opens one unless ``--json``)."""
from __future__ import annotations

import contextlib
import sys

import numpy as np

__all__ = ["progress_lines", "say_progress", "progress_line", "watch_mip", "PROGRESS_AFTER_S"]

#: A solve shows its progress (incumbent, bound, gap) once it has run this long [s], and
#: then at most once per this many seconds.
PROGRESS_AFTER_S = 3.0
#: Where progress lines go inside a :func:`progress_lines` block (None: nowhere).
_PROGRESS_STREAM = None


@contextlib.contextmanager
def progress_lines(enabled: bool = True, stream=None):
    """Within this block a MIP solve longer than :data:`PROGRESS_AFTER_S` writes a line to
    ``stream`` (default stderr) whenever its incumbent or bound moves, and
    :func:`say_progress` lines (the rounds of a decomposition) are written there too."""
    global _PROGRESS_STREAM
    before = _PROGRESS_STREAM
    _PROGRESS_STREAM = (stream or sys.stderr) if enabled else None
    try:
        yield
    finally:
        _PROGRESS_STREAM = before


def say_progress(line: str) -> None:
    """Write ``line`` where progress goes (:func:`progress_lines`); nothing outside one."""
    if _PROGRESS_STREAM is not None:
        print(line, file=_PROGRESS_STREAM, flush=True)


def progress_line(text: str, incumbent: float, bound: float) -> str:
    """``text``: incumbent, bound (in the objective's unit) and their relative gap."""
    known = lambda v: bool(np.isfinite(v) and abs(v) < 1e30)
    gap = f"{100 * (bound - incumbent) / max(abs(bound), 1e-12):.2f} %" if known(incumbent) and known(bound) else "-"
    inc = f"{incumbent:.3f}" if known(incumbent) else "none yet"
    return f"{text}: incumbent {inc}, bound {f'{bound:.3f}' if known(bound) else 'none yet'}, gap {gap}"


def watch_mip(h) -> None:
    """Subscribe a progress line to HiGHS's MIP callback (inside :func:`progress_lines`)."""
    if _PROGRESS_STREAM is None or not hasattr(h, "cbMipInterrupt"):
        return
    last = {"t": 0.0, "seen": None}

    def watch(event):
        out = event.data_out
        t, seen = float(out.running_time), (float(out.mip_primal_bound), float(out.mip_dual_bound))
        if t < PROGRESS_AFTER_S or seen == last["seen"] or t - last["t"] < PROGRESS_AFTER_S / 3:
            return
        last.update(t=t, seen=seen)
        say_progress(progress_line(f"HiGHS {t:.0f} s (objective)", *seen))

    h.cbMipInterrupt.subscribe(watch)
