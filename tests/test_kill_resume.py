"""Kill a sweep or a Monte Carlo mid-run (SIGINT, SIGKILL) and run it again.

The reference is the same run done in one go: the resumed table must equal it byte for
byte, SIGINT must end in one line and exit 130, and no temporary file may remain.
"""
from __future__ import annotations

import csv
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
INSTANCE = ROOT / "instances" / "rax-1day.yaml"
DURATIONS = ",".join(str(3600 * k) for k in range(1, 9))
SWEEP = ["sweep", str(INSTANCE), "--param", f"duration_s={DURATIONS}", "--workers", "0", "--no-progress",
         "--evaluator", "swarmsched.uncertainty.sweep:evaluate_access"]
MONTECARLO = ["montecarlo", str(INSTANCE), "--runs", "24", "--replan", "--seed", "7"]


def _command(args, out):
    return [sys.executable, "-m", "swarmsched", *args, "--out", str(out)]


def _rows(path: Path) -> int:
    if not path.exists():
        return 0
    with open(path, newline="", encoding="utf-8") as f:
        return max(sum(1 for _ in csv.reader(f)) - 1, 0)


def _kill_after_rows(args, out: Path, journal: Path, sig: int, rows: int = 2, timeout_s: float = 240.0):
    """Start the command, wait until its journal holds ``rows`` finished rows, send ``sig``.

    The command starts as from a shell, with SIGINT at its default disposition: a test
    process may have inherited it ignored (a parallel runner's worker, a Dask cluster
    started in it), and an ignored SIGINT would stay ignored in the command."""
    proc = subprocess.Popen(_command(args, out), cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    t0 = time.monotonic()
    while _rows(journal) < rows:
        if proc.poll() is not None:
            pytest.fail(f"finished before it could be interrupted: {proc.stderr.read()}")
        if time.monotonic() - t0 > timeout_s:
            proc.kill()
            pytest.fail("no journal rows in time")
        time.sleep(0.05)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, err, _rows(journal)


def _finish(args, out: Path) -> subprocess.CompletedProcess:
    done = subprocess.run(_command(args, out), cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done


def _no_temporaries(folder: Path) -> None:
    left = [p.name for p in folder.iterdir() if ".tmp" in p.name]
    assert left == [], left


@pytest.fixture(scope="module")
def sweep_reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "sweep.csv"
    _finish(SWEEP, out)
    return out.read_bytes()


@pytest.fixture(scope="module")
def montecarlo_reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "mc.csv"
    _finish(MONTECARLO, out)
    return out.read_bytes()


@pytest.mark.parametrize("sig", [signal.SIGINT, pytest.param(signal.SIGKILL, marks=pytest.mark.slow)],
                         ids=["SIGINT", "SIGKILL"])
def test_sweep_killed_then_resumed_equals_one_run(tmp_path, sweep_reference, sig):
    out = tmp_path / "sweep.csv"
    journal = tmp_path / "sweep.csv.partial.csv"
    code, err, kept = _kill_after_rows(SWEEP, out, journal, sig)
    if sig == signal.SIGINT:
        assert code == 130 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    else:
        assert code == -signal.SIGKILL
    assert kept >= 2 and not out.exists()    # under its own name the table is only ever whole
    _finish(SWEEP, out)
    assert out.read_bytes() == sweep_reference and not journal.exists()
    _no_temporaries(tmp_path)


@pytest.mark.slow     # the sweep's kill-and-resume keeps the same resume path in the default run
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL], ids=["SIGINT", "SIGKILL"])
def test_montecarlo_killed_then_resumed_equals_one_run(tmp_path, montecarlo_reference, sig):
    out = tmp_path / "mc.csv"
    journal = tmp_path / "mc.csv.mean0.7.partial.csv"
    code, err, kept = _kill_after_rows(MONTECARLO, out, journal, sig, rows=3)
    if sig == signal.SIGINT:
        assert code == 130 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    else:
        assert code == -signal.SIGKILL
    assert kept >= 3 and not out.exists()
    _finish(MONTECARLO, out)
    assert out.read_bytes() == montecarlo_reference
    assert not journal.exists()
    _no_temporaries(tmp_path)


def test_rerun_with_other_options_is_refused(tmp_path):
    out = tmp_path / "sweep.csv"
    _kill_after_rows(SWEEP, out, tmp_path / "sweep.csv.partial.csv", signal.SIGKILL, rows=1)
    other = SWEEP[:-1] + ["swarmsched.uncertainty.sweep:evaluate_battery_reserve"]
    done = subprocess.run(_command(other, out), cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 2 and "written by another run (evaluator" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_dask_sweep_interrupted_prints_one_line(tmp_path):
    out = tmp_path / "sweep.csv"
    args = [a if a != "0" else "2" for a in SWEEP]
    code, err, _ = _kill_after_rows(args, out, tmp_path / "sweep.csv.partial.csv", signal.SIGINT, rows=1)
    assert code == 130 and "Traceback" not in err and len(err.strip().splitlines()) <= 2, err
