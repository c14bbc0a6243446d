"""One error type for bad input, with a message that teaches.

Every problem a user can fix (a file, a field, a command-line option) is an
:class:`InputError`: it names where (file and field path), what was found and
what was expected.  The command line prints ``str(error)`` as one line and
exits with code 2; nothing else is printed and nothing is written.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable


def _plain(value: Any) -> Any:
    """NumPy scalars and arrays as plain numbers and lists (a message says ``1e+15``, not
    ``np.float64(1e+15)``), inside lists, tuples and dicts too."""
    if type(value).__module__ == "numpy" and hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return type(value)(_plain(v) for v in value)
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def _show(value: Any) -> str:
    text = repr(_plain(value))
    return text if len(text) <= 80 else text[:77] + "..."


@dataclass
class Problem:
    """One problem in one input: ``file: field: got VALUE; expected WHAT``."""

    file: str
    field: str
    value: Any
    expected: str

    def __str__(self) -> str:
        where = f"{self.file}: {self.field}" if self.field else self.file
        if self.value is _NO_VALUE:
            return f"{where}: {self.expected}"
        return f"{where}: got {_show(self.value)}; expected {self.expected}"


class _NoValue:
    def __repr__(self) -> str:  # pragma: no cover - never shown
        return "<no value>"


#: Marker for problems with no offending value (a missing field, an empty file).
_NO_VALUE = _NoValue()
NO_VALUE = _NO_VALUE


class InputError(Exception):
    """Bad input: one or more :class:`Problem` s.

    ``str(error)`` is the first problem on one line; ``error.problems`` holds
    all of them (``swarmsched validate`` prints every one).
    """

    def __init__(self, problems: Iterable[Problem] | Problem):
        if isinstance(problems, Problem):
            problems = [problems]
        self.problems = list(problems)
        if not self.problems:
            raise ValueError("InputError needs at least one problem")
        super().__init__(str(self.problems[0]))

    @classmethod
    def one(cls, file: str, field: str, value: Any, expected: str) -> "InputError":
        """Shorthand for an error with a single problem."""
        return cls(Problem(file, field, value, expected))

    def lines(self) -> list[str]:
        return [str(p) for p in self.problems]


class Interrupted(Exception):
    """A run stopped by Ctrl-C that has said what it kept: ``str(error)`` is its one line (exit 130)."""
