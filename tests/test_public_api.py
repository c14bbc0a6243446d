"""The top-level API: every public name resolves, from a library module (not the CLI), and the
walkthrough notebooks import nothing else."""
from __future__ import annotations

import ast
import inspect
from pathlib import Path

import jupytext

import swarmsched

ROOT = Path(__file__).resolve().parents[1]


def test_every_public_name_resolves_outside_the_cli():
    assert len(set(swarmsched.__all__)) == len(swarmsched.__all__)
    for name in swarmsched.__all__:
        obj = getattr(swarmsched, name)
        module = inspect.getmodule(obj)
        if module is not None and name != "__version__":
            assert not module.__name__.startswith("swarmsched.cli"), (name, module.__name__)


def test_notebooks_use_only_the_top_level_api():
    scripts = sorted((ROOT / "notebooks").glob("*.py"))
    assert len(scripts) >= 3
    for script in scripts:
        stem, nb = script.stem, jupytext.read(script)
        for cell in nb.cells:
            if cell.cell_type != "code":
                continue
            source = "\n".join(ln for ln in cell.source.splitlines() if not ln.startswith("%"))
            for node in ast.walk(ast.parse(source)):
                if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("swarmsched"):
                    assert node.module == "swarmsched", f"{stem}: from {node.module} import ..."
                    assert {a.name for a in node.names} <= set(swarmsched.__all__), stem
                if isinstance(node, ast.Import):
                    assert not any(a.name.startswith("swarmsched.") for a in node.names), stem
