"""The ground facts of an instance file, with the place each comes from.

In: a parsed :class:`~.program._Program` and its ground atoms. Out: the facts by signature (all
arguments integers) and, for any of them, the statement of the file that gives it; problems
(non-facts, non-integer arguments) go to the shared list and the atom is left out.
"""

from __future__ import annotations

from collections.abc import Set as AbstractSet

import clingo

from macrogen.domains import Problem
from macrogen.domains.articulated.instance import _Args
from macrogen.domains.articulated.program import _CONST_ATOM, _CONSTANTS, _call, _Program
from macrogen.errors import SourceLocation

Atoms = dict[tuple[str, int], list[tuple[clingo.Symbol, bool]]]


class Facts:
    """The facts of one instance file, their places, and the problems found so far."""

    def __init__(self, program: _Program, atoms: Atoms, problems: list[Problem]) -> None:
        self.program = program
        self.file = program.file
        self.problems = problems
        self.constants: dict[str, clingo.Symbol] = {}
        self.facts: dict[tuple[str, int], list[_Args]] = {}
        self.symbols: dict[tuple[str, _Args], clingo.Symbol] = {}
        self.goal_locations: dict[_Args, SourceLocation] = {}
        for (name, arity), found in atoms.items():
            if name == _CONST_ATOM:
                self.constants = dict(zip(_CONSTANTS, found[0][0].arguments, strict=True))
                continue
            for sym, is_fact in found:
                self._add(name, arity, sym, is_fact)
        for link, angle, where in program.goals:
            self.facts.setdefault(("goal", 2), []).append((link, angle))
            self.goal_locations.setdefault((link, angle), where)

    def _add(self, name: str, arity: int, sym: clingo.Symbol, is_fact: bool) -> None:
        if not is_fact:
            self.problems.append(
                Problem(self.at(sym), f"{sym} is not a fact (an instance is a set of facts)")
            )
            return
        args = []
        for arg in sym.arguments:
            if arg.type != clingo.SymbolType.Number:
                self.problems.append(
                    Problem(self.at(sym), f"{sym}: the arguments must be integers")
                )
                return
            args.append(int(arg.number))
        self.facts.setdefault((name, arity), []).append(tuple(args))
        self.symbols[(name, tuple(args))] = sym

    def at(self, sym: clingo.Symbol) -> SourceLocation:
        return self.program.locate(sym)

    def at_fact(self, name: str, args: _Args) -> SourceLocation:
        if name == "goal" and args in self.goal_locations:
            return self.goal_locations[args]
        sym = self.symbols.get((name, args))
        return self.at(sym) if sym is not None else SourceLocation(self.file)

    def problem(self, message: str, name: str | None = None, args: _Args = ()) -> None:
        """Record a problem at the fact ``name(args)``, or at the file when ``name`` is None."""
        where = SourceLocation(self.file) if name is None else self.at_fact(name, args)
        self.problems.append(Problem(where, message))

    def problem_at(self, message: str, where: SourceLocation) -> None:
        self.problems.append(Problem(where, message))

    def get(self, name: str, arity: int) -> list[_Args]:
        return sorted(set(self.facts.get((name, arity), [])))

    def in_file_order(self, name: str, facts: list[_Args]) -> list[_Args]:
        """``facts`` in the order of the file, so that a duplicate is the later one."""
        return sorted(facts, key=lambda args: (self.at_fact(name, args), args))

    def definition(self, name: str) -> SourceLocation:
        return self.program.definition(name)


def exact(facts: Facts, name: str, expected: AbstractSet[_Args], what: str, arity: int = 0) -> None:
    """A problem for every fact of ``name`` outside ``expected`` and every one missing."""
    found = set(facts.get(name, arity or len(next(iter(expected)))))
    for args in sorted(found - expected):
        facts.problem(f"{_call(name, args)} does not belong here (expected {what})", name, args)
    for args in sorted(expected - found):
        facts.problem(f"{_call(name, args)} is missing (expected {what})")
