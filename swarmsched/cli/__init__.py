"""The ``swarmsched`` command.

Each command lives in its own module of this package and registers itself on
:data:`~swarmsched.cli.app.app`.  :func:`main` is the console entry point: it turns every
bad input (an :class:`~swarmsched.errors.InputError` or a usage error) into one line on
stderr and exit code 2, with no traceback.

Start time: ``swarmsched --help`` imports every command module, so those import at the
top only what the app's start loads anyway (the scenario loader, the geometry, the power
helpers, files and JSON).  What a command needs beyond that (the solvers with scipy and
highspy, the judges, the ConOps planner, the report writers, the sweeps with pandas and
Dask) it imports on its first lines: a command pays for its own room only.
"""
from __future__ import annotations

import contextlib
import errno
import signal
import sys
import warnings

import typer

from swarmsched.cli import access as _access  # noqa: F401
from swarmsched.cli import budget as _budget  # noqa: F401
from swarmsched.cli import check as _check  # noqa: F401
from swarmsched.cli import conops as _conops  # noqa: F401
from swarmsched.cli import network as _network  # noqa: F401
from swarmsched.cli import power as _power  # noqa: F401
from swarmsched.cli import replay as _replay  # noqa: F401
from swarmsched.cli import solve as _solve  # noqa: F401
from swarmsched.cli import trade as _trade  # noqa: F401

# Command modules register on `app` when imported.  One module per command family.
from swarmsched.cli import validate as _validate  # noqa: F401
from swarmsched.cli.app import _ABORT, _EXIT, _NO_ARGS_HELP, _USAGE_ERRORS, app, fail  # noqa: F401  (fail: for command modules)
from swarmsched.errors import InputError, Interrupted
from swarmsched.files import OUTPUT_ERRNOS
from swarmsched.scenario.orbit_spec import StaleElementsWarning


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """One ``warning: ...`` line on stderr for our warnings; Python's format for the rest."""
    if issubclass(category, StaleElementsWarning):
        print(f"warning: {message}", file=sys.stderr)
    else:
        sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


#: Commands that journal finished rows and resume from them.
_JOURNALLED = ("sweep", "montecarlo")


def _interrupted(argv: list[str] | None) -> str:
    """The one line of a Ctrl-C: journalled commands keep their rows, the others write nothing."""
    words = [a for a in (sys.argv[1:] if argv is None else argv) if not a.startswith("-")]
    if words and words[0] in _JOURNALLED:
        return "interrupted: every finished row is kept; run the same command again to resume"
    return "interrupted: nothing was written (outputs are renamed into place only when whole)"


def _write_failure(error: OSError) -> str:
    """One true line for a write the machine refused (disk full, file-size limit, read-only)."""
    name = str(error.filename) if error.filename else ""
    what = f"cannot write {name}" if name else "cannot write an output"
    limit = " (the file-size limit, ulimit -f)" if error.errno == errno.EFBIG else ""
    if name.endswith(".partial.csv"):
        return (f"{what}: {error.strerror}{limit}; the journal keeps every finished row (a torn last row "
                f"is redone): {'lift the limit' if limit else 'free space'} and run the same command again to resume")
    return (f"{what}: {error.strerror}{limit}; outputs are written aside and renamed into place, "
            "so none under its own name is partial")


def _ignore_file_size_signal() -> None:
    """A write past ``ulimit -f`` fails with EFBIG (reported in one line) instead of killing the process."""
    if hasattr(signal, "SIGXFSZ"):
        with contextlib.suppress(ValueError, OSError):    # not the main thread: leave it be
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)


def main(argv: list[str] | None = None) -> int:
    """Console entry point; returns the exit code (0 ok, 1 failure, 2 bad input, 130 interrupted).

    Ctrl-C anywhere is one line and exit 130 (journals keep every finished row); a write
    that fails for the machine's reasons (disk full, read-only) is one line and exit 1.
    """
    command = typer.main.get_command(app)
    _ignore_file_size_signal()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", StaleElementsWarning)
            warnings.showwarning = _show_warning
            result = command.main(args=argv, prog_name="swarmsched", standalone_mode=False)
    except InputError as error:
        for line in error.lines()[:1]:
            print(f"error: {line}", file=sys.stderr)
        return 2
    except Interrupted as error:
        print(str(error), file=sys.stderr)
        return 130
    except _NO_ARGS_HELP as error:  # bare `swarmsched` or a group without a command
        print(error.ctx.get_help() if error.ctx else "", file=sys.stderr)
        return 2
    except _USAGE_ERRORS as error:
        where = f"{error.ctx.command_path}: " if getattr(error, "ctx", None) else ""
        print(f"error: {where}{error.format_message()}", file=sys.stderr)
        return 2
    except _EXIT as error:
        if isinstance(error.__cause__, KeyboardInterrupt):   # typer turns Ctrl-C into Exit(130)
            print(_interrupted(argv), file=sys.stderr)
        return error.exit_code
    except _ABORT:
        # click turns Ctrl-C inside its own prompts into Abort
        print(_interrupted(argv), file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print(_interrupted(argv), file=sys.stderr)
        return 130
    except OSError as error:
        if error.errno not in OUTPUT_ERRNOS:
            raise
        print(f"error: {_write_failure(error)}", file=sys.stderr)
        return 1
    if result == 130:   # typer turns Ctrl-C into Exit(130), returned (not raised) outside standalone mode
        print(_interrupted(argv), file=sys.stderr)
    if isinstance(result, int):
        return result
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
