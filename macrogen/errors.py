"""Errors that reach the user as one line: ``file:line:col: what is wrong``.

Every stage raises a subclass of :class:`MacrogenError`; only the command line prints them,
and it prints nothing else (no traceback) before exiting with status 2.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "ClassificationError",
    "CompositionError",
    "EncodingSyntaxError",
    "InputError",
    "MacrogenError",
    "PlanError",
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


class SpecError(MacrogenError):
    """A macro specification that does not parse or does not fit the encoding."""


class CompositionError(MacrogenError):
    """A macro that cannot be composed (for example, one that can never apply)."""


class PlanError(MacrogenError):
    """A plan the solver found that does not replay on the encoding as written: a defect of
    macrogen's reading of the encoding, never reported as a plan."""

    exit_status = 5
