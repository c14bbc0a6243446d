"""The JSON documents the command line prints (``--json``): one schema version for all.

Every document is a JSON object with a ``schema_version`` key (first unless keys are sorted); the shape of each is
documented by a JSON Schema file in ``docs/json-schema/`` (one per command), and a test
validates real outputs against them.  Change :data:`SCHEMA_VERSION` with any change of
those shapes that can break a reader (a removed or renamed key, a changed unit).
"""
from __future__ import annotations

import json
import math
from typing import Any

#: Version of the shapes of every ``--json`` document (docs/json-schema/*.json).
SCHEMA_VERSION = "2.0"


def versioned(document: dict[str, Any]) -> dict[str, Any]:
    """``document`` with ``schema_version`` as its first key."""
    return {"schema_version": SCHEMA_VERSION, **{k: v for k, v in document.items() if k != "schema_version"}}


#: Significant digits of every float written: the last one or two of a double's 17 are
#: round-off (0.1 + 0.2 = 0.30000000000000004); 15 keep every figure to 1e-14 of itself.
SIGNIFICANT_DIGITS = 15
#: Keys of a number of bits: their floats are rounded to a millionth of a bit (a bit count
#: below that is the solvers' round-off, so ``-2.5e-07`` bits left on board is 0).
BIT_SUFFIXES = ("_bits", "_bit")
BIT_DECIMALS = 6


def _number(x: float, bits: bool) -> float | None:
    if not math.isfinite(x):
        return None
    if bits:
        x = round(x, BIT_DECIMALS)
    x = float(f"{x:.{SIGNIFICANT_DIGITS}g}")
    return x + 0.0          # -0.0 -> 0.0


def strict(value: Any, _bits: bool = False) -> Any:
    """``value`` as strict JSON values: NaN and infinities become null (a reader outside
    Python cannot parse them), NumPy scalars and arrays plain numbers and lists, tuples lists;
    every float to :data:`SIGNIFICANT_DIGITS` significant digits, under a key of bits
    (:data:`BIT_SUFFIXES`) also to a millionth of a bit, and never ``-0.0``."""
    if isinstance(value, dict):
        return {str(k): strict(v, str(k).lower().endswith(BIT_SUFFIXES)) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict(v, _bits) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):   # NumPy scalar or array
        return strict(value.tolist(), _bits)
    if isinstance(value, float):
        return _number(value, _bits)
    return value


def dumps(document: dict[str, Any], **kwargs: Any) -> str:
    """The strict JSON text of a versioned document (``json.dumps`` keywords; never NaN or
    Infinity: :func:`strict`)."""
    kwargs["allow_nan"] = False
    return json.dumps(strict(versioned(document)), **kwargs)
