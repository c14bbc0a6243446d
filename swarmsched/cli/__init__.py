"""The ``swarmsched`` command.

Each command lives in its own module of this package and registers itself on
:data:`app`.  :func:`main` is the console entry point: it turns every bad input
(an :class:`~swarmsched.errors.InputError` or a usage error) into one line on
stderr and exit code 2, with no traceback.
"""
from __future__ import annotations

import sys

import click
import typer

from swarmsched.errors import InputError

app = typer.Typer(
    name="swarmsched",
    help="Plan the operations of small satellites: geometry, power, ConOps budgets, optimal downlink.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)



@app.callback()
def _root() -> None:
    """Plan the operations of small satellites."""


# Command modules register on `app` when imported.  One module per command family.
from swarmsched.cli import validate as _validate  # noqa: E402,F401
from swarmsched.cli import access as _access  # noqa: E402,F401
from swarmsched.cli import power as _power  # noqa: E402,F401
from swarmsched.cli import budget as _budget  # noqa: E402,F401
from swarmsched.cli import solve as _solve  # noqa: E402,F401


def fail(message: str) -> "typer.Exit":
    """Print one line to stderr and return the exit-2 exception to raise."""
    print(f"error: {message}", file=sys.stderr)
    return typer.Exit(code=2)


def main(argv: list[str] | None = None) -> int:
    """Console entry point; returns the exit code (0 ok, 1 failure, 2 bad input)."""
    command = typer.main.get_command(app)
    try:
        result = command.main(args=argv, prog_name="swarmsched", standalone_mode=False)
    except InputError as error:
        for line in error.lines()[:1]:
            print(f"error: {line}", file=sys.stderr)
        return 2
    except click.exceptions.NoArgsIsHelpError as error:  # bare `swarmsched`
        print(error.ctx.get_help() if error.ctx else "", file=sys.stderr)
        return 2
    except click.UsageError as error:
        print(f"error: {error.format_message()}", file=sys.stderr)
        return 2
    except click.exceptions.Exit as error:
        return error.exit_code
    except click.exceptions.Abort:
        print("error: aborted", file=sys.stderr)
        return 1
    if isinstance(result, int):
        return result
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
