"""A YAML reader for user files: safe, rejects duplicate keys, turns every
failure into a :class:`~swarmsched.errors.Problem` (never a traceback)."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from swarmsched.errors import NO_VALUE, Problem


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
    try:
        data = yaml.load(text, Loader=_StrictLoader)  # noqa: S506 - SafeLoader subclass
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
