"""Execute every walkthrough notebook from a clean kernel; fail on any error.

Each notebook is a jupytext pair: ``notebooks/NAME.py`` (percent format, the reviewable
source) and ``notebooks/NAME.ipynb`` (committed without outputs, so what a reader sees is
always what this run produces, never a stale copy).  Each notebook is meant to
run in under 60 s on 2 cores; the kernel timeout of 600 s per cell only catches hangs.
"""
from __future__ import annotations

from pathlib import Path

import jupytext
import nbclient
import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def test_notebooks_exist():
    # the three walkthroughs of notebooks/README.md; a rename must be deliberate
    names = {p.name for p in NOTEBOOKS}
    assert {"swarm-ex-power.ipynb", "rax-data-and-energy.ipynb", "swarm-scheduling.ipynb"} <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_committed_without_outputs(path):
    nb = nbformat.read(str(path), as_version=4)
    for k, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name}: cell {k} has stored outputs (clear them before committing)"
            assert cell.execution_count is None, f"{path.name}: cell {k} has an execution count"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_matches_its_paired_script(path):
    # the percent script is the source a reviewer reads; the notebook must hold exactly its
    # cells (an edit on one side only would be lost or unreviewed), paired both ways
    script = path.with_suffix(".py")
    assert script.is_file(), f"{path.name}: no paired script (jupytext --set-formats ipynb,py:percent)"
    text = jupytext.read(script)
    committed = nbformat.read(str(path), as_version=4)
    assert committed.metadata.get("jupytext", {}).get("formats") == "ipynb,py:percent"
    assert [(c.cell_type, c.source) for c in committed.cells] == \
           [(c.cell_type, c.source) for c in text.cells], f"{path.name}: run jupytext --sync {script.name}"


#: Walkthroughs that take 15-20 s of CPU each (the RAX day's plans and the two-day swarm):
#: run with ``pytest -m slow``; the default run executes the others and checks every pair.
SLOW_NOTEBOOKS = {"rax-data-and-energy", "swarm-scheduling"}


@pytest.mark.parametrize("path", [pytest.param(p, marks=pytest.mark.slow) if p.stem in SLOW_NOTEBOOKS else p
                                  for p in NOTEBOOKS], ids=lambda p: p.stem)
def test_notebook_executes(path, monkeypatch):
    # The kernel inherits this environment: no GUI backend, and the repo root as cwd.
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = nbformat.read(str(path), as_version=4)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(ROOT)}})
    client.execute()          # raises CellExecutionError on the first failing cell
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors, [f"{e.ename}: {e.evalue}" for e in errors]
