"""Every ``--json`` document carries ``schema_version`` and matches its JSON Schema in
docs/json-schema/ (validated by the ``jsonschema`` package on real command output)."""
from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import jsonschema
import pytest
import typer

from swarmsched.cli import app, main
from swarmsched.jsonout import SCHEMA_VERSION

ROOT = Path(__file__).resolve().parents[1]
SCHEMAS = ROOT / "docs" / "json-schema"
RAX = str(ROOT / "instances" / "rax-1day.yaml")
FLEET = str(ROOT / "instances" / "tle-fleet.yaml")
SWARMEX = str(ROOT / "instances" / "swarmex-sci.yaml")

#: (schema file, command line) -- one real run per documented shape.
RUNS = [
    ("access", ["access", FLEET, "--json"]),
    ("power", ["power", SWARMEX, "--beta", "0", "--json"]),
    ("beta", ["beta", RAX, "--days", "2", "--json"]),
    ("modes", ["modes", str(ROOT / "models" / "rax.yaml"), "--json"]),
    ("budget", ["budget", SWARMEX, "--timelines", "SCI Orbit w/ X-Band (GS dayside)", "--json"]),
    ("budget-worst-case", ["budget", str(ROOT / "models" / "cirbe.yaml"), "--worst-case", "--json"]),
    ("solve", ["solve", FLEET, "--method", "greedy", "--json"]),
    ("compare", ["compare", FLEET, "--step", "120", "--json"]),
    ("bound", ["bound", RAX, "--json"]),
    ("check", ["check", "PLAN_DIR", "--json"]),
    ("drag", ["drag", SWARMEX, "--json"]),
    ("conops", ["conops", SWARMEX, "--days", "1", "--method", "greedy", "--json"]),
    ("montecarlo", ["montecarlo", FLEET, "--runs", "3", "--json"]),
    ("montecarlo", ["montecarlo", FLEET, "--runs", "2", "--mean-efficiency", "0.5,0.9", "--json"]),
    ("montecarlo", ["montecarlo", RAX, "--pass-loss", "0.2", "--plans", "milp,robust", "--runs", "5", "--json"]),
    ("solve", ["solve", RAX, "--method", "milp", "--robust-passes", "2", "--json"]),
]


def _schema(name: str) -> dict:
    schema = json.loads((SCHEMAS / f"{name}.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    return schema


def _run_json(argv: list[str]) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0

    def refuse(constant):      # NaN / Infinity: no JSON parser outside Python reads them
        raise ValueError(f"{argv[0]} --json writes {constant}")
    return json.loads(out.getvalue(), parse_constant=refuse)


@pytest.fixture(scope="module")
def plan_dir(tmp_path_factory):
    """A plan folder written by ``solve --out`` (what ``check`` reads)."""
    out = tmp_path_factory.mktemp("schema") / "plan"
    assert main(["solve", RAX, "--method", "milp", "--horizon", "6h", "--out", str(out)]) == 0
    return str(out)


@pytest.mark.parametrize("name, argv", RUNS, ids=[f"{n}-{k}" for k, (n, _) in enumerate(RUNS)])
def test_json_output_matches_its_schema(name, argv, request):
    if "PLAN_DIR" in argv:
        argv = [request.getfixturevalue("plan_dir") if a == "PLAN_DIR" else a for a in argv]
    document = _run_json(argv)
    assert document["schema_version"] == SCHEMA_VERSION
    schema = _schema(name)
    jsonschema.validate(document, schema)
    # The schema is not vacuous: the same document without its version, or with a
    # required key removed, is refused.
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({k: v for k, v in document.items() if k != "schema_version"}, schema)
    required = [k for k in schema.get("required", []) if k != "schema_version"]
    if required:
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate({k: v for k, v in document.items() if k != required[0]}, schema)


def test_every_json_command_has_a_schema_and_one_version():
    command = typer.main.get_command(app)
    with_json = {name for name, cmd in command.commands.items() if any(p.name in ("as_json", "json_out")
                 or "--json" in getattr(p, "opts", []) for p in cmd.params)}
    # replay reads a plan folder: tests/test_ops_loop.py validates its document against replay.json;
    # network builds its own instance: tests/test_network.py validates network.json against network.json
    documented = {n.split("-")[0] for n, _ in RUNS} | {"replay", "network"}
    assert with_json <= documented, with_json - documented
    for path in SCHEMAS.glob("*.json"):
        assert json.loads(path.read_text())["properties"]["schema_version"]["const"] == SCHEMA_VERSION, path
