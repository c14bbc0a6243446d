"""The typer application every command module registers on, the options they share, and
the console they print to (its width, a spinner for a long phase)."""
from __future__ import annotations

import contextlib
import inspect
import os
import re
import sys

import click
import typer

try:  # typer >= 0.25 vendors its own copy of click; its exceptions are not click's.
    from typer import _click as _typer_click
    from typer._click.globals import get_current_context as _typer_context
except ImportError:  # pragma: no cover - older typer runs on click itself
    _typer_click = click
    _typer_context = click.get_current_context


def _both(name: str) -> tuple[type[BaseException], ...]:
    """The exception class ``name`` as click, typer's copy of click and typer define it."""
    homes = (click.exceptions, _typer_click.exceptions, typer)
    return tuple({getattr(home, name) for home in homes if hasattr(home, name)})


_USAGE_ERRORS = _both("UsageError")
_NO_ARGS_HELP = _both("NoArgsIsHelpError")
_EXIT = _both("Exit")
_ABORT = _both("Abort")

from swarmsched import __version__
from swarmsched.scenario.orbit_spec import ALLOW_STALE_ENV, ELEMENT_SET_MAX_AGE_DAYS

#: ``-h`` as well as ``--help``, on the app and (inherited by their contexts) every command.
CONTEXT_SETTINGS = {"help_option_names": ["-h", "--help"]}

#: Parameters that name the scenario a command loads: those commands take ``--allow-stale``.
_SCENARIO_PARAMS = ("instance", "files")


def _print_version(ctx, _param, value: bool) -> None:
    if value and not ctx.resilient_parsing:
        print(f"swarmsched {__version__}")
        ctx.exit(0)


def _allow_stale(ctx, _param, value: bool) -> None:
    """``--allow-stale``: lift the element-set age limit for this run (and its Dask workers)."""
    if not value or ctx.resilient_parsing:
        return
    before = os.environ.get(ALLOW_STALE_ENV)
    os.environ[ALLOW_STALE_ENV] = "1"
    ctx.call_on_close(lambda: os.environ.__setitem__(ALLOW_STALE_ENV, before) if before is not None
                      else os.environ.pop(ALLOW_STALE_ENV, None))


def _reflow(text):
    """Help text as the terminal should wrap it: each paragraph of a docstring on one line
    (typer keeps a docstring's line breaks, which would cut sentences mid-way), list items
    (``* ``, ``- ``, ``1. ``) and indented lines on lines of their own."""
    if not text:
        return text
    paragraphs = []
    for para in inspect.cleandoc(text).split("\n\n"):
        lines: list[str] = []
        for line in para.split("\n"):
            item = re.match(r"([*-]|\d+[.)])\s", line.strip()) or line.startswith(" ")
            if lines and not item and not para.startswith("\b"):
                lines[-1] += " " + line.strip()
            else:
                lines.append(line.rstrip())
        paragraphs.append("\n".join(lines))
    return re.sub(r"(?<=\S)  +(?=\S)", " ", "\n\n".join(paragraphs))


def _escape(text):
    """Help text with its ``[unit]`` brackets kept from rich's markup parser."""
    from rich.markup import escape

    return text if not text or "\\[" in text else escape(text)


def _common_options() -> dict:
    """``--allow-stale`` and ``--version`` as typer builds them, ``{name: param}``, to add to commands."""
    holder = typer.Typer()

    @holder.command()
    def _options(
        allow_stale: bool = typer.Option(
            False, "--allow-stale", expose_value=False, callback=_allow_stale,
            help=f"use TLE / OMM element sets more than {ELEMENT_SET_MAX_AGE_DAYS:g} [day] from the start "
                 "(otherwise refused)"),
        version: bool = typer.Option(False, "--version", expose_value=False, is_eager=True,
                                     callback=_print_version, help="print the swarmsched version and exit"),
    ) -> None:  # pragma: no cover - never invoked, only its parameters are used
        """Holder of the options every command shares."""

    params = typer.main.get_command(holder).params
    for p in params:
        p.help = _escape(p.help)
    return {p.name: p for p in params}


def _finish_command(command, common: dict) -> None:
    """Reflow and escape the help of a command and its parameters; add ``--version`` and,
    where the command loads a scenario, ``--allow-stale``."""
    command.help = _escape(_reflow(command.help))
    command.short_help = _escape(command.short_help)
    for param in command.params:
        if getattr(param, "help", None):
            param.help = _escape(param.help)
        if getattr(param, "is_flag", False) and getattr(param, "metavar", None) is None:
            param.metavar = ""      # a flag takes no value: show none (typer would show <bool>)
    names = {p.name for p in command.params}
    if names & set(_SCENARIO_PARAMS) and "allow_stale" not in names:
        command.params.append(common["allow_stale"])
    if "version" not in names:
        command.params.append(common["version"])


class _Group(typer.core.TyperGroup):
    """The ``swarmsched`` group: every command finished by :func:`_finish_command` when the
    click command is built (``main``, ``typer.testing.CliRunner`` alike)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        common = _common_options()
        for command in self.commands.values():
            _finish_command(command, common)
        self.help = _escape(self.help)


app = typer.Typer(
    name="swarmsched",
    cls=_Group,
    help="Plan the operations of small satellites: geometry, power, ConOps budgets, optimal downlink.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings=CONTEXT_SETTINGS,
)


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", is_eager=True, callback=_print_version,
                                 help="print the swarmsched version and exit"),
) -> None:
    """Plan the operations of small satellites."""


def hold(resource):
    """Enter a context manager (an output lock) until the running command ends, exit or error."""
    ctx = _typer_context(silent=True) or click.get_current_context(silent=True)
    if ctx is None:  # pragma: no cover - only commands call this
        raise RuntimeError("hold() outside a command")
    return ctx.with_resource(resource)


def hold_output(option: str, path) -> None:
    """Hold the advisory lock of an output (:func:`swarmsched.files.output_lock`) for the whole command."""
    from swarmsched.files import output_lock

    hold(output_lock(option, path))


def fail(message: str) -> "typer.Exit":
    """Print one line to stderr and return the exit-2 exception to raise."""
    print(f"error: {message}", file=sys.stderr)
    return typer.Exit(code=2)


@contextlib.contextmanager
def phase(label: str):
    """A spinner with the phase's name on stderr (a terminal only), so that a phase that
    takes more than a moment shows it is working; stdout (tables, ``--json``) is untouched."""
    if not sys.stderr.isatty():
        yield
        return
    from rich.console import Console
    with Console(stderr=True).status(f"{label} ...", spinner="dots") as status:
        yield status


#: Width of piped or captured output when ``COLUMNS`` does not say.
PIPE_WIDTH = 220


def console(piped_width: int = PIPE_WIDTH):
    """A rich console as wide as ``COLUMNS`` (piped or not), else the terminal, else ``piped_width``."""
    from rich.console import Console

    columns = os.environ.get("COLUMNS", "")
    if columns.isdigit() and int(columns) > 0:
        return Console(width=int(columns))
    con = Console()
    return con if con.is_terminal else Console(width=piped_width)
