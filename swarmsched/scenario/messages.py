"""pydantic's validation errors in the words of the files: a field path with list items by
name, and what was expected (``a number > 0.0``, ``one of ...``, ``did you mean ...``)."""
from __future__ import annotations

import difflib
from typing import Any

from pydantic import BaseModel

from swarmsched.scenario import schema as S

__all__ = ["_expected", "_path", "_FIELD_NAMES"]


def _all_field_names() -> set[str]:
    names: set[str] = set()
    for obj in vars(S).values():
        if isinstance(obj, type) and issubclass(obj, BaseModel) and obj is not BaseModel:
            names |= set(obj.model_fields)
    return names


_FIELD_NAMES = _all_field_names()


def _path(loc: tuple, raw: Any) -> str:
    """('modes', 3, 'components', 2) -> 'modes[FPX9].components[2]' (list items by name when they have one)."""
    out = ""
    node = raw
    for part in loc:
        if isinstance(part, int):
            item = node[part] if isinstance(node, list) and 0 <= part < len(node) else None
            name = item.get("name") if isinstance(item, dict) else None
            out += f"[{name}]" if isinstance(name, str) and name else f"[{part}]"
            node = item
        else:
            out += f".{part}" if out else str(part)
            node = node.get(part) if isinstance(node, dict) else None
    return out


def _bound(ctx: dict) -> str:
    for key, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
        if key in ctx:
            return f"{sym} {ctx[key]}"
    return ""


def _expected(err: dict) -> str:
    kind = err["type"]
    ctx = err.get("ctx") or {}
    if kind == "missing":
        return "this required field"
    if kind == "extra_forbidden":
        key = str(err["loc"][-1])
        near = difflib.get_close_matches(key, _FIELD_NAMES, n=1, cutoff=0.6)
        return f"a known field (did you mean {near[0]!r}?)" if near else "a known field (this one is not in the schema)"
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        return f"a number {_bound(ctx)}"
    if kind == "finite_number":
        return "a finite number (not .nan or .inf)"
    if kind == "bool_not_number":
        return "a number, not true/false"
    if kind in ("float_parsing", "float_type", "int_parsing", "int_type", "int_from_float"):
        return "an integer" if kind.startswith("int") else "a number"
    if kind in ("string_type", "string_too_short"):
        return "a non-empty string" if kind == "string_too_short" else "a string"
    if kind in ("bool_parsing", "bool_type"):
        return "true or false"
    if kind in ("list_type", "tuple_type"):
        return "a list"
    if kind in ("too_short", "too_long"):
        lo, hi = ctx.get("min_length"), ctx.get("max_length")
        if kind == "too_short":
            return f"at least {lo} item(s)"
        return f"at most {hi} item(s)"
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        return "a mapping"
    if kind == "literal_error":
        return f"one of {ctx.get('expected', '')}"
    if kind in ("timezone_aware", "datetime_parsing", "datetime_type", "datetime_from_date_parsing", "timezone_naive"):
        return "an ISO 8601 UTC time with its zone, e.g. \"2009-05-28T00:00:00Z\""
    msg = str(err.get("msg", "a valid value"))
    return msg.removeprefix("Value error, ")
