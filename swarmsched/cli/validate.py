"""``swarmsched validate FILE...`` and ``swarmsched schema``."""
from __future__ import annotations

import json
import sys
from typing import List, Optional

import typer

from swarmsched.cli.app import app
from swarmsched.errors import NO_VALUE, InputError, Problem
from swarmsched.scenario.load import validate_file
from swarmsched.scenario.schema import json_schemas


@app.command()
def validate(files: Optional[List[str]] = typer.Argument(None, help="scenario or model YAML files")) -> None:
    """Check scenario and model files; print every problem, one line each (exit 2 if any)."""
    if not files:  # checked here: a missing argument would escape main() as a vendored-click error
        raise InputError(Problem("validate", "FILE", NO_VALUE, "missing; expected one or more YAML files"))

    bad = False
    for file in files:
        kind, problems = validate_file(file)
        if problems:
            bad = True
            for p in problems:
                print(str(p), file=sys.stderr)
        else:
            print(f"{file}: ok ({kind})")
    if bad:
        raise typer.Exit(code=2)


@app.command()
def schema(kind: Optional[str] = typer.Option(None, "--kind", help="only this file kind: scenario or model")) -> None:
    """Print the JSON Schema of scenario and model files (for editors)."""
    schemas = json_schemas()
    if kind is not None and kind not in schemas:
        raise InputError.one("--kind", "", kind, "scenario or model")
    out = schemas[kind] if kind is not None else schemas
    print(json.dumps(out, indent=2))
