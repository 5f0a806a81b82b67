"""Errors that reach the user as one line: ``file:line:col: what is wrong``.

Every stage raises a subclass of :class:`MacrogenError`; only the command line prints them,
and it prints nothing else (no traceback) before exiting with status 2.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

__all__ = [
    "ClassificationError",
    "Collector",
    "CompositionError",
    "EncodingSyntaxError",
    "InputError",
    "MacrogenError",
    "PlanError",
    "Problems",
    "SourceLocation",
    "SpecError",
]


@dataclass(frozen=True, order=True)
class SourceLocation:
    """A position in a source file (lines and columns count from 1)."""

    file: str
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.column}"


class MacrogenError(Exception):
    """Base of every error macrogen reports to its user."""

    def __init__(self, message: str, location: SourceLocation | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.location = location

    def __str__(self) -> str:
        if self.location is None:
            return self.message
        return f"{self.location}: {self.message}"

    def __reduce__(self) -> tuple[type[MacrogenError], tuple[str, SourceLocation | None]]:
        # so that an error raised in a child process (see macrogen.processes) keeps its place
        return (type(self), (self.message, self.location))

    def to_json(self) -> dict[str, object]:
        """``{"status": "error", "message", "location"}``: what ``--json`` prints on stdout."""
        where = self.location
        location = None
        if where is not None:
            location = {"file": where.file, "line": where.line or None}
            location["column"] = where.column or None
        return {"status": "error", "message": self.message, "location": location}


class InputError(MacrogenError):
    """A file that is missing, unreadable or not of the expected format."""


class EncodingSyntaxError(MacrogenError):
    """clingo rejected an encoding; the location is clingo's own."""


class ClassificationError(MacrogenError):
    """The parser met a rule it cannot classify as part of an action encoding."""


class Problems(ClassificationError):
    """Several problems of one input, found in one reading. As one line it is the first
    with a count of the others; the command line prints each on a line of its own."""

    def __init__(self, problems: tuple[MacrogenError, ...]) -> None:
        first = problems[0]
        more = len(problems) - 1
        message = first.message + (f" (and {more} more problem{'s' * (more > 1)})" * (more > 0))
        super().__init__(message, first.location)
        self.problems = problems

    def __reduce__(self) -> tuple[type[Problems], tuple[tuple[MacrogenError, ...]]]:  # type: ignore[override]
        return (type(self), (self.problems,))

    def to_json(self) -> dict[str, object]:
        out = super().to_json()
        out["problems"] = [p.to_json() for p in self.problems]
        return out


class Collector:
    """Goes on past a problem of one part of an input so that all are reported at once:
    ``with collector.each(): ...`` notes a :class:`ClassificationError` raised inside,
    ``raise_found()`` raises them together (in the order of their places)."""

    def __init__(self) -> None:
        self.found: list[MacrogenError] = []

    @contextmanager
    def each(self) -> Iterator[None]:
        try:
            yield
        except Problems as err:
            self.found.extend(err.problems)
        except ClassificationError as err:
            self.found.append(err)

    def note(self, err: MacrogenError) -> None:
        self.found.append(err)

    def raise_found(self) -> None:
        if not self.found:
            return
        seen: set[str] = set()
        problems = []
        for p in sorted(self.found, key=_place):
            if str(p) not in seen:
                seen.add(str(p))
                problems.append(p)
        if len(problems) == 1:
            raise problems[0]
        raise Problems(tuple(problems))


def _place(err: MacrogenError) -> tuple[str, int, int]:
    where = err.location
    return ("", 0, 0) if where is None else (where.file, where.line, where.column)


class SpecError(MacrogenError):
    """A macro specification that does not parse or does not fit the encoding."""


class CompositionError(MacrogenError):
    """A macro that cannot be composed (for example, one that can never apply)."""


class PlanError(MacrogenError):
    """A plan the solver found that does not replay on the encoding as written: a defect of
    macrogen's reading of the encoding, never reported as a plan."""

    exit_status = 5
