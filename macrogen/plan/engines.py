"""Two ways to solve one horizon: ``restart`` (a fresh one-shot program per horizon, the
study's procedure) and ``incremental`` (one ``clingo.Control``, one more step per horizon,
the goal switched on by the external ``query(h)``). Both solve the internal program."""

from __future__ import annotations

from typing import Protocol

import clingo

from macrogen.asp.solving import Deadline, Expired, Messages, Outcome, control, ground, solve
from macrogen.errors import InputError, SourceLocation
from macrogen.incremental import QUERY, to_multishot
from macrogen.plan.program import Program, internal_text

__all__ = ["Engine", "Expired", "Incremental", "Restart", "check_defined", "signature_of"]


class Engine(Protocol):
    """Solve the program at horizon ``h`` within ``budget`` seconds (and the deadline)."""

    def solve(self, h: int, budget: float | None) -> Outcome: ...


class Incremental:
    """One Control; each horizon grounds one more step and switches the goal on."""

    def __init__(self, program: Program, options: list[str], deadline: Deadline) -> None:
        self.program = program
        self.deadline = deadline
        derived = to_multishot(program.parsed, program.tm, passing=False)
        text, origins = derived.text_with_origins()
        self.messages = Messages(origins)
        self.ctl = control(options, self.messages)
        self.ctl.add("base", [], text)
        self.grounded = 0
        self.checked: set[int] = set()  # a program part grounded twice would redefine atoms
        ground(self.ctl, [("base", [])], deadline, self.messages)
        check_defined(self.messages, program)

    def solve(self, h: int, budget: float | None) -> Outcome:
        parts: list[tuple[str, list[clingo.Symbol]]] = []
        while self.grounded < h:
            self.grounded += 1
            parts.append(("step", [clingo.Number(self.grounded)]))
        if h not in self.checked:
            self.checked.add(h)
            parts.append(("check", [clingo.Number(h)]))
        ground(self.ctl, parts, self.deadline, self.messages)
        check_defined(self.messages, self.program)  # the steps read statics too
        self.deadline.check()  # grounding cannot be interrupted; do not start to solve
        query = clingo.Function(QUERY, [clingo.Number(h)])
        self.ctl.assign_external(query, True)
        outcome = solve(self.ctl, self.deadline, budget)
        if outcome.status == "timeout":
            # the satisficing mode may come back to this horizon: keep its goal switchable
            self.ctl.assign_external(query, False)
        else:
            self.ctl.release_external(query)  # for good: a released external stays false
        return outcome


class Restart:
    """A fresh Control per horizon: the study's procedure.

    ``guidance``: more one-shot clingo text added as written, the satisficing mode's
    ``#heuristic`` directives, which the internal program leaves out (see :mod:`.knowledge`).
    """

    def __init__(
        self, program: Program, options: list[str], deadline: Deadline, guidance: str = ""
    ) -> None:
        self.program = program
        self.options = options
        self.deadline = deadline
        self.text, self.origins = internal_text(program.parsed)
        self.guidance = guidance

    def solve(self, h: int, budget: float | None) -> Outcome:
        messages = Messages(self.origins)
        ctl = control([*self.options, "-c", f"{self.program.horizon}={h}"], messages)
        ctl.add("base", [], self.text)
        if self.guidance:
            ctl.add("base", [], self.guidance)
        ground(ctl, [("base", [])], self.deadline, messages)
        check_defined(messages, self.program)
        self.deadline.check()
        return solve(ctl, self.deadline, budget)


def check_defined(messages: Messages, program: Program) -> None:
    """A static predicate read by the encoding but defined nowhere means a wrong instance."""
    missing: list[str] = []
    for msg in messages.undefined:
        atom = msg.rsplit(":", 1)[-1].strip()
        name, arity = signature_of(atom)
        if (name, arity) not in program.tm.positions and f"{name}/{arity}" not in missing:
            missing.append(f"{name}/{arity}")
    messages.undefined.clear()
    if missing:
        where = program.instance_files[0] if program.instance_files else program.files[0]
        raise InputError(
            f"the encoding reads {', '.join(missing)}, defined neither by it nor by the "
            f"instance (an instance of another format? declare '#defined {missing[0]}.' if "
            "it may be empty)",
            SourceLocation(where),
        )


def signature_of(atom: str) -> tuple[str, int]:
    """Name and arity of an atom as clingo prints it (commas inside terms do not count; a
    strongly negated atom comes in parentheses, ``(-holds(F,-1))``)."""
    atom = atom.strip()
    if atom.startswith("(") and atom.endswith(")"):
        atom = atom[1:-1]
    name, paren, rest = atom.lstrip("-").partition("(")
    if not paren:
        return name, 0
    depth, arity = 0, 1
    for ch in rest:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == "," and depth == 0:
            arity += 1
    return name, arity
