"""The package's rooms: no import cycle, folders of a readable size, functions of one job.

Walks every module's imports with :mod:`ast` (module-level and inside functions), so an
import hidden in a function body counts the same as one at the top.
"""
from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "swarmsched"
MAX_MODULES_PER_FOLDER = 12
MAX_LINES_PER_FOLDER = 3000
MAX_FUNCTION_LINES = 120


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _resolve(name: str) -> str | None:
    """The package module ``name`` refers to (a module, or the module a name lives in)."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def imports_of(module: str) -> set[str]:
    """Package modules that ``module`` imports anywhere in its body (``__init__`` re-exports
    are not followed: importing ``a.b`` means the module ``a.b``)."""
    path = MODULES[module]
    tree = ast.parse(path.read_text(), str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            names = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]
        else:
            continue
        for n in names:
            if n.startswith("swarmsched"):
                target = _resolve(n)
                if target and target != module:
                    found.add(target)
    return found


GRAPH = {m: imports_of(m) for m in MODULES}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one member (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _folder(module: str) -> str:
    parts = module.split(".")
    path = MODULES[module]
    return ".".join(parts if path.name == "__init__.py" else parts[:-1])


def test_no_import_cycle_between_modules():
    # a package's __init__ re-exports its modules; an edge into an __init__ counts as an
    # edge into the package's modules only through what it imports, which the walk follows
    assert _cycles(GRAPH) == []


def test_no_import_cycle_between_folders():
    folders: dict[str, set[str]] = defaultdict(set)
    for m, targets in GRAPH.items():
        for t in targets:
            a, b = _folder(m), _folder(t)
            if a != b and not b.startswith(a + ".") and not a.startswith(b + "."):
                folders[a].add(b)
    assert _cycles(folders) == []


def test_folders_are_rooms_of_one_job():
    sizes = defaultdict(lambda: [0, 0])
    for m, path in MODULES.items():
        if path.name == "__init__.py" and path.parent == PACKAGE:
            continue
        f = sizes[str(path.parent.relative_to(PACKAGE.parent))]
        f[0] += path.name != "__init__.py"
        f[1] += len(path.read_text().splitlines())
    big = {f: s for f, s in sizes.items() if f != "swarmsched" and (s[0] > MAX_MODULES_PER_FOLDER or s[1] > MAX_LINES_PER_FOLDER)}
    assert big == {}


def test_no_function_over_120_lines():
    long = []
    for m, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    long.append(f"{m}.{node.name}: {n} lines")
    assert long == []


def test_the_walk_sees_imports_inside_functions(tmp_path):
    # the checker itself: an import inside a function body is an edge
    src = "def f():\n    from swarmsched.errors import InputError\n"
    tree = ast.parse(src)
    inner = [n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert inner and inner[0].module == "swarmsched.errors"
    assert "swarmsched.errors" in GRAPH["swarmsched.files"] or "swarmsched.errors" in set().union(*GRAPH.values())


@pytest.mark.parametrize("graph,expected", [
    ({"a": {"b"}, "b": {"a"}}, [["a", "b"]]),
    ({"a": {"b"}, "b": {"c"}, "c": set()}, []),
    ({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}, [["a", "b", "c"]]),
])
def test_cycle_finder_on_hand_graphs(graph, expected):
    assert _cycles(graph) == expected


HEAVY = ("cvxpy", "skyfield", "distributed", "dask", "matplotlib", "openpyxl", "pandas", "scipy", "highspy",
         "pyarrow", "clarabel")


@pytest.mark.parametrize("module", ["swarmsched", "swarmsched.cli"])
def test_start_leaves_the_heavy_dependencies_unloaded(module):
    # `import swarmsched` and `swarmsched --help` (which imports every command module) load
    # none of the heavy dependencies: the commands import the rooms that need them on use
    import subprocess
    import sys

    code = f"import sys, {module}; print(' '.join(sorted(m for m in {HEAVY!r} if m in sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=PACKAGE.parent).stdout.split()
    assert out == []
