"""Grounding and solving with clingo under one deadline, and clingo's messages as located
errors.

A :class:`Deadline` is what every stage that solves carries: the seconds left, the time spent
grounding and solving. :func:`control` builds a ``clingo.Control`` whose messages are kept by
a :class:`Messages`; :func:`ground` and :func:`solve` run it and turn clingo's failures into
:class:`~macrogen.errors.EncodingSyntaxError` with the place clingo gives (or, for a derived
program, the place of the rule it was derived from).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import clingo

from macrogen.errors import EncodingSyntaxError, InputError, SourceLocation
from macrogen.model import Fn, Num, Str, Sym, Term, UnOp

__all__ = [
    "Deadline",
    "Expired",
    "Messages",
    "Outcome",
    "clingo_error",
    "control",
    "ground",
    "message_location",
    "models",
    "solve",
    "term_of",
]

Part = tuple[str, list[clingo.Symbol]]


class Expired(Exception):
    """The deadline passed (raised between calls: grounding cannot be interrupted)."""


@dataclass
class Deadline:
    """Seconds from a start, with the time spent in clingo's grounding and solving."""

    timeout: float | None
    start: float = field(default_factory=time.monotonic)
    ground_s: float = 0.0
    solve_s: float = 0.0

    @property
    def at(self) -> float | None:
        return None if self.timeout is None else self.start + self.timeout

    def left(self) -> float | None:
        at = self.at
        return None if at is None else at - time.monotonic()

    def expired(self) -> bool:
        left = self.left()
        return left is not None and left <= 0

    def check(self) -> None:
        if self.expired():
            raise Expired

    def elapsed(self) -> float:
        return time.monotonic() - self.start


class Messages:
    """clingo's messages, so that errors name the file and line as clingo reports them;
    ``origins`` maps lines of a derived program to the rules they came from."""

    def __init__(self, origins: dict[int, SourceLocation] | None = None) -> None:
        self.errors: list[str] = []
        self.undefined: list[str] = []
        self.origins: dict[int, SourceLocation] = dict(origins or {})

    def __call__(self, code: clingo.MessageCode, message: str) -> None:
        if code == clingo.MessageCode.AtomUndefined:
            if "does not occur in any rule head" in message:
                self.undefined.append(message)
        elif code == clingo.MessageCode.RuntimeError or "error:" in message:
            self.errors.append(message)

    def raise_error(self) -> None:
        if not self.errors:
            raise EncodingSyntaxError("clingo failed to ground the program")
        raise clingo_error(self.errors[0], self.origins)


def clingo_error(
    message: str, origins: dict[int, SourceLocation] | None = None
) -> EncodingSyntaxError:
    """One line from a clingo error message: its location, its text and its notes."""
    lines = message.strip().splitlines()
    loc, _, text = lines[0].partition(": error: ")
    notes = [ln.split("note: ", 1)[1] for ln in lines[1:] if "note: " in ln]
    if text.endswith(":") and notes:
        text = text[:-1].removesuffix(" in")
        text = f"{text}: {'; '.join(notes)}"
    elif not text:
        text = lines[0]
    where = message_location(loc, origins)
    if where is not None:
        return EncodingSyntaxError(text.strip(), where)
    return EncodingSyntaxError(text.strip())


def message_location(
    line: str, origins: dict[int, SourceLocation] | None = None
) -> SourceLocation | None:
    """The place a clingo message starts with (``file:line:col-col: ...``); in a derived
    program (``<block>``), the rule it came from."""
    parts = line.split(":")
    if len(parts) >= 3 and parts[1].isdigit() and parts[2].split("-")[0].isdigit():
        if parts[0] == "<block>" and origins and int(parts[1]) in origins:
            return origins[int(parts[1])]
        return SourceLocation(parts[0], int(parts[1]), int(parts[2].split("-")[0]))
    return None


def control(options: Sequence[str], messages: Messages) -> clingo.Control:
    try:
        return clingo.Control(list(options), logger=messages, message_limit=50)
    except RuntimeError as exc:
        raise InputError(f"clingo rejected the options {' '.join(options)}: {exc}") from None


def ground(
    ctl: clingo.Control, parts: Sequence[Part], deadline: Deadline, messages: Messages
) -> None:
    t0 = time.monotonic()
    try:
        ctl.ground(list(parts))
    except RuntimeError:
        messages.raise_error()
    deadline.ground_s += time.monotonic() - t0


@dataclass(frozen=True)
class Outcome:
    """``sat`` with the first model's atoms, ``unsat``, or ``timeout``."""

    status: str
    atoms: tuple[clingo.Symbol, ...] = ()


def solve(ctl: clingo.Control, deadline: Deadline, budget: float | None = None) -> Outcome:
    """Solve for a first model, within the deadline and ``budget`` seconds."""
    found: list[list[clingo.Symbol]] = []

    def on_model(m: clingo.Model) -> bool:
        found.append(list(m.symbols(atoms=True)))
        return False  # the first model is all a plan needs

    left = deadline.left()
    if budget is not None:
        left = budget if left is None else min(left, budget)
    if left is not None and left <= 0:
        return Outcome("timeout")  # clingo would read a negative wait as "wait for ever"
    t0 = time.monotonic()
    with ctl.solve(on_model=on_model, async_=True) as handle:
        done = handle.wait(left) if left is not None else handle.wait()
        if not done:
            handle.cancel()
            deadline.solve_s += time.monotonic() - t0
            return Outcome("timeout")
        result = handle.get()
    deadline.solve_s += time.monotonic() - t0
    if result.satisfiable:
        return Outcome("sat", tuple(found[-1]) if found else ())
    if result.unsatisfiable:
        return Outcome("unsat")
    return Outcome("timeout")


def models(
    ctl: clingo.Control, deadline: Deadline, *, shown: bool = True
) -> list[list[clingo.Symbol]]:
    """Every model's atoms (the shown ones, else all), in clingo's order; :class:`Expired`
    when the deadline passes first."""
    out: list[list[clingo.Symbol]] = []
    t0 = time.monotonic()
    try:
        with ctl.solve(yield_=True, async_=True) as handle:
            while True:
                handle.resume()
                left = deadline.left()
                if (left is not None and left <= 0) or not (
                    handle.wait(left) if left is not None else handle.wait()
                ):
                    handle.cancel()
                    raise Expired
                model = handle.model()
                if model is None:
                    return out
                out.append(model.symbols(shown=True) if shown else model.symbols(atoms=True))
    finally:
        deadline.solve_s += time.monotonic() - t0


def term_of(sym: clingo.Symbol) -> Term:
    """A symbol of an answer set as a term of the model (``-a`` a unary minus)."""
    if sym.type == clingo.SymbolType.Number:
        return Num(sym.number)
    if sym.type == clingo.SymbolType.String:
        return Str(sym.string)
    if sym.type == clingo.SymbolType.Function:
        plain = clingo.Function(sym.name, sym.arguments) if sym.negative else sym
        term = (
            Fn(plain.name, tuple(term_of(a) for a in plain.arguments))
            if plain.arguments
            else Sym(plain.name)
        )
        return UnOp("-", term) if sym.negative else term
    return Sym(str(sym))  # #inf, #sup: clingo's own spelling
