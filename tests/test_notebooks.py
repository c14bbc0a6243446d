"""Execute every walkthrough notebook from a clean kernel; fail on any error (issue 7).

The notebooks are committed without outputs (``notebooks/_build.py`` writes them), so what a
reader sees is always what this run produces, never a stale copy.  Each notebook is meant to
run in under 60 s on 2 cores; the kernel timeout of 600 s per cell only catches hangs.
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

import nbclient
import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def test_notebooks_exist():
    # Issue 7 names these three; a rename must be deliberate.
    names = {p.name for p in NOTEBOOKS}
    assert {"swarm-ex-power.ipynb", "rax-data-and-energy.ipynb", "swarm-scheduling.ipynb"} <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_committed_without_outputs(path):
    nb = nbformat.read(str(path), as_version=4)
    for k, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name}: cell {k} has stored outputs (run notebooks/_build.py)"
            assert cell.execution_count is None, f"{path.name}: cell {k} has an execution count"


def test_notebooks_match_their_generator():
    # notebooks/_build.py is the source of the cells; a hand edit of an .ipynb would be lost
    # at the next rebuild, so the committed files must be exactly what it generates.
    spec = importlib.util.spec_from_file_location("_nb_build", ROOT / "notebooks" / "_build.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    built = module.build_notebooks()
    assert sorted(built) == sorted(p.stem for p in NOTEBOOKS)
    for path in NOTEBOOKS:
        committed = nbformat.read(str(path), as_version=4)
        assert [(c.cell_type, c.source) for c in committed.cells] == \
               [(c.cell_type, c.source) for c in built[path.stem].cells], f"{path.name}: run notebooks/_build.py"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_executes(path, monkeypatch):
    # The kernel inherits this environment: no GUI backend, and the repo root as cwd.
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = nbformat.read(str(path), as_version=4)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(ROOT)}})
    client.execute()          # raises CellExecutionError on the first failing cell
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors, [f"{e.ename}: {e.evalue}" for e in errors]
