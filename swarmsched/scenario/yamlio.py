"""A YAML reader for user files: safe, rejects duplicate keys, turns every
failure into a :class:`~swarmsched.errors.Problem` (never a traceback)."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from swarmsched.errors import NO_VALUE, Problem
from swarmsched.workload import prescreen_text


class _Duplicate(Exception):
    def __init__(self, key: Any, line: int, first_line: int):
        self.key, self.line, self.first_line = key, line, first_line


# The libyaml parser when present (several times faster); constructors stay PyYAML's.
_Base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _StrictLoader(_Base):  # type: ignore[misc, valid-type]
    """SafeLoader that refuses a key given twice in one mapping (PyYAML keeps the last silently)."""


def _construct_mapping(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False):
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue  # '<<: *anchor' merges are meant to be overridden by explicit keys
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            continue
        line = key_node.start_mark.line + 1
        if key in seen:
            raise _Duplicate(key, line, seen[key])
        seen[key] = line
    loader.flatten_mapping(node)
    return loader.construct_mapping(node, deep=deep)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


#: Most nodes that aliases (``*name``) may add to a file beyond the nodes written in it.
#: Anchors and merge keys for shared blocks stay far below; an alias bomb (each level
#: repeating the one before) passes it after a few levels, before anything is built.
ALIAS_EXPANSION_LIMIT = 10_000


class _AliasBomb(Exception):
    def __init__(self, expanded: int):
        self.expanded = expanded


def _check_expansion(root: yaml.Node) -> None:
    """Raise _AliasBomb when the node tree, aliases expanded, exceeds the written nodes by the limit.

    Sizes are memoised per node, so the count costs one visit per written node
    whatever the expansion.
    """
    size: dict[int, int] = {}
    order, stack = [], [root]
    while stack:                       # children before parents, each written node once
        node = stack.pop()
        if id(node) in size:
            continue
        size[id(node)] = 0
        order.append(node)
        if isinstance(node, yaml.SequenceNode):
            stack.extend(node.value)
        elif isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                stack.extend((key, value))
    for node in reversed(order):
        children = (node.value if isinstance(node, yaml.SequenceNode)
                    else [n for kv in node.value for n in kv] if isinstance(node, yaml.MappingNode) else [])
        size[id(node)] = 1 + sum(size[id(c)] for c in children)
    expanded = size[id(root)]
    if expanded - len(order) > ALIAS_EXPANSION_LIMIT:
        raise _AliasBomb(expanded)


def _load(text: str) -> Any:
    loader = _StrictLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_expansion(node)
        return loader.construct_document(node)
    finally:
        loader.dispose()


def read_yaml(path: str | Path) -> tuple[Any, list[Problem]]:
    """Read one YAML file that must hold a mapping.

    Returns ``(data, problems)``; ``data`` is ``None`` when there are problems.
    """
    name = str(path)
    p = Path(path)
    if not p.exists():
        return None, [Problem(name, "", NO_VALUE, "file does not exist")]
    if p.is_dir():
        return None, [Problem(name, "", NO_VALUE, "is a directory; expected a YAML file")]
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        return None, [Problem(name, "", NO_VALUE, "not UTF-8 text; expected a YAML file")]
    except OSError as error:
        return None, [Problem(name, "", NO_VALUE, f"cannot be read ({error.strerror})")]
    if not text.strip():
        return None, [Problem(name, "", NO_VALUE, "file is empty; expected a YAML mapping")]
    too_big = prescreen_text(name, text)      # a run too big to plan is refused before parsing it
    if too_big:
        return None, too_big
    try:
        data = _load(text)
    except _AliasBomb as bomb:
        return None, [Problem(name, "", NO_VALUE,
                              f"aliases expand to {bomb.expanded} nodes; expected at most "
                              f"{ALIAS_EXPANSION_LIMIT} nodes added by aliases (*name)")]
    except RecursionError:
        return None, [Problem(name, "", NO_VALUE, "nested too deeply (or a recursive alias); expected a YAML mapping")]
    except _Duplicate as dup:
        return None, [Problem(name, f"{dup.key}", NO_VALUE,
                              f"key given twice (lines {dup.first_line} and {dup.line}); expected each key once")]
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        what = getattr(error, "problem", None) or "syntax error"
        return None, [Problem(name, "", NO_VALUE, f"not valid YAML ({what}{where}); expected a YAML mapping")]
    if data is None:
        return None, [Problem(name, "", NO_VALUE, "file is empty; expected a YAML mapping")]
    if not isinstance(data, dict):
        return None, [Problem(name, "", type(data).__name__, "a YAML mapping of keys to values at the top level")]
    return data, []
