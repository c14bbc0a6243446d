"""One interface over every command: ``-h`` and ``--version`` everywhere, units in the help
of every numeric option (and still there once rich renders it), plain-text help (no RST
markup, no sentence cut by the docstring's line breaks), one ``--year`` spelling,
``--allow-stale`` wherever a scenario is loaded."""
from __future__ import annotations

import re
import typing

import pytest
import typer

from swarmsched import __version__
from swarmsched.cli import app, main

#: A unit in brackets: ``[deg]``, ``[s]``, ``[fraction]``, ``[% of an orbit]``; not a range like ``[0, 30]``.
UNIT = re.compile(r"\[(?![-\d(])[^\]\[]+\]")


def _commands():
    return typer.main.get_command(app).commands


def _numeric(param) -> bool:
    descriptor = getattr(param, "type_descriptor", None)
    if descriptor is None:
        return False
    ann = descriptor.annotation
    types = {ann, *typing.get_args(ann)}
    types |= {t for a in typing.get_args(ann) for t in typing.get_args(a)}
    return bool(types & {int, float})


def _numeric_options():
    return [(name, p) for name, cmd in _commands().items() for p in cmd.params
            if _numeric(p) and getattr(p, "opts", None)]


def _help(capsys, monkeypatch, argv) -> str:
    monkeypatch.setenv("COLUMNS", "400")            # no wrapping inside a unit
    assert main(argv) == 0
    return capsys.readouterr().out


def test_numeric_options_exist():
    assert len(_numeric_options()) > 30


@pytest.mark.parametrize("command", sorted(_commands()))
def test_every_numeric_option_shows_its_unit(command, capsys, monkeypatch):
    rendered = _help(capsys, monkeypatch, [command, "--help"])
    for name, param in _numeric_options():
        if name != command:
            continue
        units = UNIT.findall(param.help or "")
        assert units, f"{command} {param.opts[0]}: no [unit] in {param.help!r}"
        line = next(x for x in rendered.splitlines() if re.match(rf"^[│\s*]*{re.escape(param.opts[0])}\b", x))
        for unit in units:
            assert unit in line, f"{command} {param.opts[0]}: {unit} lost in the rendered help: {line.strip()}"


#: RST a terminal would print as is: ``literal``, :func:`name`, :class:`~a.b`.
RST = re.compile(r"``|:(func|class|meth|mod|data|attr|ref):`")


@pytest.mark.parametrize("command", sorted(_commands()))
def test_help_is_plain_text_one_line_per_paragraph(command, capsys, monkeypatch):
    # 400 columns: nothing wraps, so every line break left is one the help text itself made
    rendered = _help(capsys, monkeypatch, [command, "--help"])
    options = rendered.index("╭")
    text = [line.strip() for line in rendered[:options].splitlines()[1:] if line.strip()]
    doc = typer.main.get_command(app).commands[command].callback.__doc__ or ""
    paragraphs = [p for p in doc.split("\n\n") if p.strip()]
    assert not RST.search(rendered), f"{command}: RST markup in its help"
    assert len(text) == 1 + len(paragraphs), f"{command}: {text}"


@pytest.mark.parametrize("argv", [[]] + [[c] for c in sorted(_commands())], ids=lambda a: a[0] if a else "app")
def test_h_is_help_and_version_everywhere(argv, capsys, monkeypatch):
    long = _help(capsys, monkeypatch, argv + ["--help"])
    assert _help(capsys, monkeypatch, argv + ["-h"]) == long and "Usage:" in long
    assert _help(capsys, monkeypatch, argv + ["--version"]).strip() == f"swarmsched {__version__}"


def test_one_year_spelling_and_allow_stale_on_scenario_commands():
    for name, cmd in _commands().items():
        opts = {o for p in cmd.params for o in getattr(p, "opts", [])}
        assert "--years" not in opts, name
        loads_scenario = any(p.name in ("instance", "files") for p in cmd.params)
        assert ("--allow-stale" in opts) == loads_scenario, name
    assert {"power", "timelines", "budget"} <= {n for n, c in _commands().items()
                                                 if any("--year" in getattr(p, "opts", []) for p in c.params)}


def _scenario_copy(tmp_path, name: str, edit=None):
    from pathlib import Path

    import yaml

    root = Path(__file__).resolve().parents[1]
    data = yaml.safe_load((root / "instances" / "rax-1day.yaml").read_text())
    data["spacecraft"][0]["model"] = str(root / "models" / "rax.yaml")
    if edit:
        edit(data)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


@pytest.mark.parametrize("name, edit, shown", [
    ("my-mission.yaml", None, True),                                     # the paper's case, any file name
    ("rax-copy.yaml", lambda d: d.pop("reference"), False),              # a RAX file name says nothing
    ("rax-other.yaml", lambda d: d["spacecraft"][0].update(model=d["spacecraft"][0]["model"].replace(
        "rax.yaml", "cirbe.yaml")), False),                              # reference, but not the RAX spacecraft
])
def test_bound_shows_seed002_figures_only_for_its_instance(name, edit, shown, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")
    path = _scenario_copy(tmp_path, name, edit)
    code = main(["bound", path])
    out = capsys.readouterr().out
    if code == 2:                  # the CIRBE model has no uhf/sband radios for the RAX stations
        assert not shown
        return
    assert code == 0
    assert ("seed 002 [Mbit/day]" in out) == shown and ("670 / 303" in out) == shown, out
