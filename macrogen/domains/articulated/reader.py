"""The checks of an instance's ground facts, and the instance they describe.

In: a grounded :class:`~.program._Program`. Out: an :data:`~.instance.Instance`, or an
:class:`~macrogen.errors.InputError` at the place of the first problem.
"""

from __future__ import annotations

import clingo
import clingo.ast

from macrogen.domains.articulated.instance import (
    ExtendedInstance,
    Instance,
    Model,
    SimpleInstance,
    _Args,
)
from macrogen.domains.articulated.program import _CONST_ATOM, _CONSTANTS, _call, _Program
from macrogen.errors import InputError, SourceLocation

_SIMPLE_PREDICATES = {
    ("angles", 1),
    ("time", 1),
    ("joint", 1),
    ("hasAngle", 3),
    ("isLinked", 2),
    ("goal", 2),
}
_EXTENDED_PREDICATES = {
    ("angles", 1),
    ("time", 1),
    ("gripper", 1),
    ("link", 1),
    ("joint", 1),
    ("free", 2),
    ("in_centre", 2),
    ("hasAngle", 3),
    ("connected", 2),
    ("goal", 2),
}


class _Reader:
    """Checks the ground atoms of an instance and builds it; every error names its location."""

    def __init__(
        self, program: _Program, atoms: dict[tuple[str, int], list[tuple[clingo.Symbol, bool]]]
    ) -> None:
        self.program = program
        self.file = program.file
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
            raise InputError(f"{sym} is not a fact (an instance is a set of facts)", self.at(sym))
        args = []
        for arg in sym.arguments:
            if arg.type != clingo.SymbolType.Number:
                raise InputError(f"{sym}: the arguments must be integers", self.at(sym))
            args.append(int(arg.number))
        self.facts.setdefault((name, arity), []).append(tuple(args))
        self.symbols[(name, tuple(args))] = sym

    # -- locations ----------------------------------------------------------------------------

    def at(self, sym: clingo.Symbol) -> SourceLocation:
        return self.program.locate(sym)

    def at_fact(self, name: str, args: _Args) -> SourceLocation:
        if name == "goal" and args in self.goal_locations:
            return self.goal_locations[args]
        sym = self.symbols.get((name, args))
        return self.at(sym) if sym is not None else SourceLocation(self.file)

    def error(self, message: str, name: str | None = None, args: _Args = ()) -> InputError:
        where = SourceLocation(self.file) if name is None else self.at_fact(name, args)
        return InputError(message, where)

    def get(self, name: str, arity: int) -> list[_Args]:
        return sorted(set(self.facts.get((name, arity), [])))

    # -- the checks ---------------------------------------------------------------------------

    def instance(self) -> Instance:
        model = self.model()
        known = _SIMPLE_PREDICATES if model == "simple" else _EXTENDED_PREDICATES
        for (name, arity), found in sorted(self.facts.items()):
            if (name, arity) not in known:
                args = sorted(found)[0]
                raise self.error(
                    f"unexpected fact {name}/{arity} in an instance of the {model} model",
                    name,
                    args,
                )
        angles = self.angles()
        timemax = self.timemax()
        if model == "simple":
            links = self.numbered("joint", 1, "links")
            self.exact("isLinked", {(j, j + 1) for j in range(1, links)}, "isLinked(J,J+1), J < N")
        else:
            links = self.numbered("link", 1, "links")
            if self.get("joint", 1) != [(j,) for j in range(1, links)]:
                raise self.error(f"joint/1 must be joint(1..{links - 1}) for {links} links")
            pairs = {(j, j) for j in range(1, links)} | {(j, j + 1) for j in range(1, links)}
            self.exact("connected", pairs, "connected(J,J) and connected(J,J+1)")
            self.exact("gripper", {(0,), (1,)}, "the grippers 0 and 1")
            self.exact("free", {(0, 0), (1, 0)}, "both grippers free at time 0")
        initial = self.initial(links, angles)
        goal = self.goal(links, angles)
        if model == "simple":
            return SimpleInstance(links, len(angles), initial, goal, timemax)
        centre = self.centre(links)
        return ExtendedInstance(links, len(angles), initial, goal, centre, timemax)

    def model(self) -> Model:
        simple = bool(self.get("isLinked", 2))
        extended = bool(self.get("gripper", 1) or self.get("connected", 2))
        if simple and extended:
            raise self.error(
                "the file mixes the simple model (isLinked/2) and the extended one "
                "(gripper/1, connected/2)"
            )
        if not simple and not extended:
            raise self.error(
                "not an articulated-object instance: no isLinked/2 facts (simple model) and "
                "no gripper/1 or connected/2 facts (extended model)"
            )
        return "simple" if simple else "extended"

    def constant(self, name: str) -> int:
        sym = self.constants.get(name)
        if sym is None or (sym.type == clingo.SymbolType.Function and sym.name == name):
            raise self.error(f"no #const {name} (the published format has '#const {name} = ...')")
        if sym.type != clingo.SymbolType.Number:
            raise InputError(
                f"#const {name} must be an integer, not {sym}", self.program.definition(name)
            )
        return int(sym.number)

    def angles(self) -> list[int]:
        found = [a for (a,) in self.get("angles", 1)]
        if not found:
            raise self.error("no angles/1 facts")
        granularity = self.constant("granularity")
        where = self.program.definition("granularity")
        if granularity <= 0 or 360 % granularity or granularity > 180:
            raise InputError(
                f"granularity {granularity} is not 360/n for a number of angles n >= 2", where
            )
        n = len(found)
        if n >= 2 and 360 % n == 0 and found == list(range(0, 360, 360 // n)):
            if granularity != 360 // n:
                raise InputError(
                    f"granularity {granularity} is not 360/n = {360 // n} for the {n} angles "
                    "of angles/1",
                    where,
                )
        expected = list(range(0, 360, granularity))
        for angle in found:
            if angle not in expected:
                raise self.error(
                    f"angle {angle} is not one of 0, {granularity}, ..., {360 - granularity} "
                    f"(granularity {granularity})",
                    "angles",
                    (angle,),
                )
        if found != expected:
            missing = ", ".join(str(a) for a in expected if a not in found)
            raise InputError(
                f"granularity {granularity} is not 360/n for the {len(found)} angles given "
                f"(angles/1 lacks {missing})",
                where,
            )
        return found

    def timemax(self) -> int:
        times = [t for (t,) in self.get("time", 1)]
        if not times:
            raise self.error("no time/1 facts (the published format has 'time(0..timemax).')")
        if times != list(range(len(times))):
            raise self.error(
                f"time/1 must be 0..T, found {', '.join(str(t) for t in times)}",
                "time",
                (times[0],),
            )
        return times[-1]

    def numbered(self, name: str, arity: int, what: str) -> int:
        found = [x for (x,) in self.get(name, arity)]
        if not found or found != list(range(1, len(found) + 1)):
            listing = ", ".join(str(x) for x in found) or "none"
            raise self.error(f"{name}/1 must number the {what} 1..N, found {listing}")
        if len(found) < 2:
            raise self.error(f"a chain needs at least 2 {what}, found {len(found)}")
        return len(found)

    def exact(self, name: str, expected: set[_Args], what: str) -> None:
        found = set(self.get(name, len(next(iter(expected)))))
        for args in sorted(found - expected):
            raise self.error(
                f"{_call(name, args)} does not belong here (expected {what})", name, args
            )
        for args in sorted(expected - found):
            raise self.error(f"{_call(name, args)} is missing (expected {what})")

    def initial(self, links: int, angles: list[int]) -> tuple[int, ...]:
        per_link: dict[int, list[_Args]] = {}
        for fact in self.get("hasAngle", 3):
            link, angle, time = fact
            if time != 0:
                raise self.error(
                    f"hasAngle({link},{angle},{time}): an instance gives the angles at time 0",
                    "hasAngle",
                    fact,
                )
            self.check_link(link, links, "hasAngle", fact)
            self.check_angle(angle, angles, "hasAngle", fact)
            per_link.setdefault(link, []).append(fact)
        for link in range(1, links + 1):
            if link not in per_link:
                raise self.error(f"link {link} has no initial angle (hasAngle({link},A,0))")
            if len(per_link[link]) > 1:
                first, second = self.in_file_order("hasAngle", per_link[link])[:2]
                raise self.error(
                    f"link {link} has two initial angles, {first[1]} and {second[1]}",
                    "hasAngle",
                    second,
                )
        return tuple(per_link[link][0][1] for link in range(1, links + 1))

    def goal(self, links: int, angles: list[int]) -> tuple[int | None, ...]:
        per_link: dict[int, list[_Args]] = {}
        for fact in self.get("goal", 2):
            link, angle = fact
            self.check_link(link, links, "goal", fact)
            self.check_angle(angle, angles, "goal", fact)
            per_link.setdefault(link, []).append(fact)
        for link, found in sorted(per_link.items()):
            if len(found) > 1:
                first, second = self.in_file_order("goal", found)[:2]
                raise self.error(
                    f"link {link} has two goals, {first[1]} and {second[1]}", "goal", second
                )
        return tuple(
            per_link[link][0][1] if link in per_link else None for link in range(1, links + 1)
        )

    def centre(self, links: int) -> int | None:
        found = self.get("in_centre", 2)
        for fact in found:
            joint, time = fact
            if time != 0:
                raise self.error(
                    f"in_centre({joint},{time}): an instance gives the state at time 0",
                    "in_centre",
                    fact,
                )
            if not 1 <= joint < links:
                raise self.error(f"in_centre({joint},0): {joint} is not a joint", "in_centre", fact)
        if len(found) > 1:
            first, second = self.in_file_order("in_centre", found)[:2]
            raise self.error(
                f"two joints in the centre at time 0, {first[0]} and {second[0]}",
                "in_centre",
                second,
            )
        return found[0][0] if found else None

    def in_file_order(self, name: str, facts: list[_Args]) -> list[_Args]:
        """``facts`` in the order of the file, so that a duplicate is the later one."""
        return sorted(facts, key=lambda args: (self.at_fact(name, args), args))

    def check_link(self, link: int, links: int, name: str, fact: _Args) -> None:
        if not 1 <= link <= links:
            raise self.error(f"{_call(name, fact)}: {link} is not a link 1..{links}", name, fact)

    def check_angle(self, angle: int, angles: list[int], name: str, fact: _Args) -> None:
        if angle not in angles:
            raise self.error(
                f"{_call(name, fact)}: {angle} is not an angle of angles/1", name, fact
            )
