"""The JSON documents the command line prints (``--json``): one schema version for all.

Every document is a JSON object with a ``schema_version`` key (first unless keys are sorted); the shape of each is
documented by a JSON Schema file in ``docs/json-schema/`` (one per command), and a test
validates real outputs against them.  Change :data:`SCHEMA_VERSION` with any change of
those shapes that can break a reader (a removed or renamed key, a changed unit).
"""
from __future__ import annotations

import json
from typing import Any

#: Version of the shapes of every ``--json`` document (docs/json-schema/*.json).
SCHEMA_VERSION = "2.0"


def versioned(document: dict[str, Any]) -> dict[str, Any]:
    """``document`` with ``schema_version`` as its first key."""
    return {"schema_version": SCHEMA_VERSION, **{k: v for k, v in document.items() if k != "schema_version"}}


def strict(value: Any) -> Any:
    """``value`` as strict JSON values: NaN and infinities become null (a reader outside
    Python cannot parse them), NumPy scalars and arrays plain numbers and lists, tuples lists."""
    import math

    if isinstance(value, dict):
        return {str(k): strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):   # NumPy scalar or array
        return strict(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps(document: dict[str, Any], **kwargs: Any) -> str:
    """The strict JSON text of a versioned document (``json.dumps`` keywords; never NaN or
    Infinity: :func:`strict`)."""
    kwargs["allow_nan"] = False
    return json.dumps(strict(versioned(document)), **kwargs)
