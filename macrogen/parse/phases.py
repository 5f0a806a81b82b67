"""The split of an encoding by time: its initial state, its goal, and the rest (its core).

In: a rule and the time model (with the rule's time variable); a parsed
:class:`~macrogen.model.Domain`; or, for an encoding the reader refuses, the parsed program and
its time model alone. Out: a :class:`Phase` per rule, and an encoding's internal text split
into :class:`Parts`.

This is the one classification: the reader gives a statement the role ``INITIAL`` or ``GOAL``
by :func:`rule_phase` and :func:`pooled_phase` (:mod:`.roles`, :mod:`.rules`), so that
:func:`domain_parts` (a Domain's roles) and :func:`program_parts` (the light reading that
needs only the time model, for a hand-written macro encoding the reader cannot read) agree.
The checker runs an encoding from its initial state or from a state it gives, with or
without the goal: these are the parts it puts together.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from macrogen.asp import PASSING_KINDS, Parsed, SourceStatement
from macrogen.model import Atom, Choice, Domain, Role, Rule
from macrogen.timing import TimeModel, key, offset_in
from macrogen.walk import atoms_of

__all__ = ["Parts", "Phase", "domain_parts", "pooled_phase", "program_parts", "rule_phase"]


class Phase(StrEnum):
    CORE = "core"  # the dynamics, and every rule that holds at each step
    INITIAL = "initial"  # the state at time 0: its facts, its choice, constraints on it alone
    GOAL = "goal"  # a constraint on fixed times (the horizon), not all at time 0


@dataclass(frozen=True)
class Parts:
    """An encoding's internal text by phase, one statement a line."""

    core: str
    initial: str
    goal: str


def rule_phase(rule: Rule, tvar: str | None, tm: TimeModel) -> Phase:
    """The phase of a rule whose time variable is ``tvar`` (a rule without time-indexed
    atoms is of the core)."""
    refs = []
    for a, _ in atoms_of(rule):
        pos = tm.positions.get(key(a))
        if pos is not None and pos < len(a.args):
            refs.append(offset_in(a.args[pos], tvar, tm))
    if not refs:
        return Phase.CORE
    at_start = all(r is not None and r.absolute == 0 for r in refs)
    head = rule.head
    if head is None:
        fixed = all(r is not None and (r.horizon or r.absolute is not None) for r in refs)
        if not fixed:
            return Phase.CORE
        return Phase.INITIAL if at_start else Phase.GOAL
    if isinstance(head, Choice):
        return Phase.INITIAL if at_start else Phase.CORE  # the initial state chosen
    pos = tm.positions.get(key(head)) if isinstance(head, Atom) else None
    if isinstance(head, Atom) and pos is not None and pos < len(head.args):
        ref = offset_in(head.args[pos], tvar, tm)
        if ref is not None and ref.absolute == 0:
            return Phase.INITIAL
    return Phase.CORE


def pooled_phase(s: SourceStatement, tm: TimeModel) -> Phase | None:
    """The phase of a raw statement with pools (``at((a;b),0).``) that clingo unpools into
    rules at fixed times only (facts of the initial state, or the goal); None otherwise."""
    timed = [k for k in s.predicates if k in tm.positions]
    if not (timed and s.alternatives):
        return None
    for rule in s.alternatives:
        for a, _ in atoms_of(rule):
            pos = tm.positions.get(key(a))
            if pos is None:
                continue
            ref = offset_in(a.args[pos], None, tm)
            if ref is None or not (ref.horizon or ref.absolute is not None):
                return None
    return Phase.INITIAL if s.alternatives[0].head else Phase.GOAL


_PHASE_OF_ROLE = {Role.INITIAL: Phase.INITIAL, Role.GOAL: Phase.GOAL}
# statements that are no part of the internal program: #program headers, and #show,
# #minimize, #heuristic, #project (they choose among answer sets, never change which exist)
_LEFT_OUT = frozenset({Role.PROGRAM, Role.SHOW, Role.PASSING})


def domain_parts(domain: Domain) -> Parts:
    """A parsed encoding split by the roles the reader gave its statements."""
    parts: dict[Phase, list[str]] = {p: [] for p in Phase}
    for s in domain.statements:
        text = s.internal_text.rstrip()
        if text and s.role not in _LEFT_OUT:
            parts[_PHASE_OF_ROLE.get(s.role, Phase.CORE)].append(text)
    return _joined(parts)


def program_parts(parsed: Parsed, tm: TimeModel, files: set[str]) -> Parts:
    """The statements of ``files`` in ``parsed`` (in the internal form) split with the time
    model alone: for an encoding the reader refuses."""
    parts: dict[Phase, list[str]] = {p: [] for p in Phase}
    for i, s in enumerate(parsed.statements):
        if s.location.file not in files or s.kind in ("program", "dropped"):
            continue
        if s.kind in PASSING_KINDS:
            continue
        text = s.internal_text.rstrip()
        if not text:
            continue
        phase = Phase.CORE
        if s.kind == "rule" and (s.raw or s.rule is None):
            phase = pooled_phase(s, tm) or Phase.CORE
        elif s.kind == "rule" and s.rule is not None:
            phase = rule_phase(s.rule, tm.rule_var.get(i), tm)
        parts[phase].append(text)
    return _joined(parts)


def _joined(parts: dict[Phase, list[str]]) -> Parts:
    core, initial, goal = ("\n".join(parts[p]) + "\n" for p in Phase)
    return Parts(core, initial, goal)
