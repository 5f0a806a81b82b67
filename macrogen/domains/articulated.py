"""The articulated-object domain in plain Python: instances, a generator, a simulator, optima.

Everything here follows ``docs/domain.md`` (the domain as macrogen implements it) and never
reads the ASP encodings, so that it can serve as an independent oracle for them:

>>> inst = ExtendedInstance(links=3, angle_count=4, initial=(0, 0, 0), goal=(0, 90, 90))
>>> extended_optimum(inst)
3
>>> plan = optimal_plan(inst)
>>> [(step["action"], step["args"]) for step in plan]  # doctest: +NORMALIZE_WHITESPACE
[('move_link_to_central', [1, 1, 0]), ('take_links_to_move', [2, 1, 1, 0, 1]),
 ('changeAngle', [2, 1, 1, 90, 0, 0, 1])]
>>> validate_plan(inst, plan).ok
True

Sections: instances; reading (clingo grounds the file, so intervals, pools and ``#const`` work
as in the encodings); writing (the published layout); the generator; the simulator (states,
``applicable``/``apply``, plan validation, breadth-first search); optima and lower bounds.
"""

from __future__ import annotations

import random
import re
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from itertools import pairwise
from pathlib import Path
from typing import Any, ClassVar, Literal, TypeAlias

import clingo
import clingo.ast

from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import read_text

__all__ = [
    "EXTENDED_ACTIONS",
    "SIMPLE_ACTIONS",
    "ExtendedInstance",
    "ExtendedState",
    "IllegalAction",
    "IllegalStep",
    "Instance",
    "Model",
    "SimpleInstance",
    "SimpleState",
    "State",
    "Validation",
    "applicable",
    "apply",
    "bfs_angle_distances",
    "bfs_optimum",
    "extended_lower_bound",
    "extended_optimum",
    "generate",
    "goal_reached",
    "initial_state",
    "instance_lower_bound",
    "optimal_plan",
    "optimum",
    "parse_instance",
    "read_instance",
    "simple_optimum",
    "successors",
    "validate_plan",
    "write_instance",
]

Model: TypeAlias = Literal["simple", "extended"]

# =============================================================================================
# Instances


@dataclass(frozen=True)
class _InstanceBase:
    """What both models share: ``links`` links, ``angle_count`` orientations, angles in degrees.

    ``initial[i]`` is the absolute angle of link ``i + 1`` at time 0 and ``goal[i]`` the wanted
    one, or ``None`` when the instance leaves link ``i + 1`` free (partial goals).
    """

    links: int
    angle_count: int
    initial: tuple[int, ...]
    goal: tuple[int | None, ...]

    model: ClassVar[Model]

    def __post_init__(self) -> None:
        if self.links < 2:
            raise ValueError(f"a chain needs at least 2 links, not {self.links}")
        if self.angle_count < 2 or 360 % self.angle_count:
            raise ValueError(f"{self.angle_count} angles do not divide 360 degrees in steps")
        if len(self.initial) != self.links or len(self.goal) != self.links:
            raise ValueError(f"need one initial angle and one goal entry for each of {self.links}")
        allowed = set(self.angles)
        for link, angle in enumerate(self.initial, start=1):
            if angle not in allowed:
                raise ValueError(f"initial angle {angle} of link {link} is not an angle")
        for link, wanted in enumerate(self.goal, start=1):
            if wanted is not None and wanted not in allowed:
                raise ValueError(f"goal angle {wanted} of link {link} is not an angle")

    @property
    def granularity(self) -> int:
        """The step ``g = 360 / n`` of one rotation, in degrees."""
        return 360 // self.angle_count

    @property
    def angles(self) -> tuple[int, ...]:
        """The allowed orientations ``0, g, ..., 360 - g``."""
        return tuple(range(0, 360, self.granularity))

    @property
    def goal_links(self) -> tuple[int, ...]:
        """The links that have a goal, in increasing order."""
        return tuple(link for link, a in enumerate(self.goal, start=1) if a is not None)


@dataclass(frozen=True)
class SimpleInstance(_InstanceBase):
    """An instance of the simple model (the Standard strategy): links hang from a fixed base."""

    timemax: int = 1
    model: ClassVar[Model] = "simple"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.timemax < 0:
            raise ValueError(f"timemax must not be negative, not {self.timemax}")


@dataclass(frozen=True)
class ExtendedInstance(_InstanceBase):
    """An instance of the extended model: joints ``1..links-1``, two grippers free at time 0.

    ``centre`` is the joint in the centre of the workspace at time 0, or ``None``.
    """

    centre: int | None = None
    timemax: int = 10
    model: ClassVar[Model] = "extended"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.centre is not None and not 1 <= self.centre < self.links:
            raise ValueError(f"the centred joint {self.centre} is not a joint 1..{self.links - 1}")
        if self.timemax < 0:
            raise ValueError(f"timemax must not be negative, not {self.timemax}")

    @property
    def joints(self) -> tuple[int, ...]:
        """Joint ``J`` joins links ``J`` and ``J + 1``."""
        return tuple(range(1, self.links))


Instance: TypeAlias = SimpleInstance | ExtendedInstance


def _steps(inst: Instance, link: int, angle: int) -> int:
    """The goal turn of ``link`` in steps (mod n), from its initial angle to ``angle``."""
    return ((angle - inst.initial[link - 1]) // inst.granularity) % inst.angle_count


def _goal_turns(inst: Instance) -> tuple[int | None, ...]:
    """Per link: how many steps (mod n) its absolute angle must turn, or ``None``."""
    return tuple(
        None if wanted is None else _steps(inst, link, wanted)
        for link, wanted in enumerate(inst.goal, start=1)
    )


# =============================================================================================
# Reading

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
_CONSTANTS = ("granularity", "timemax")
_CONST_ATOM = "__macrogen_const"
_MESSAGE = re.compile(r"^(?P<file>.*?):(?P<line>\d+):(?P<col>\d+)(?:-[\d:]+)?: (?P<text>.*)$")
_Args = tuple[int, ...]


def read_instance(path: str | Path) -> Instance:
    """Read an instance file of either model; raise :class:`InputError` with a location.

    The file is grounded by clingo, so it may use anything clingo reads in facts (intervals,
    pools, ``#const``). Goals may be ``goal(L,A).`` facts or, as in some published files,
    constraints ``:- not hasAngle(L,A,timemax).``.
    """
    text = read_text(path, "instance file")
    return parse_instance(text, str(path))


def parse_instance(text: str, file: str = "<string>") -> Instance:
    """Read the text of an instance; ``file`` names it in error messages."""
    program = _Program.parse(text, file)
    facts = program.ground()
    return _Reader(program, facts).instance()


@dataclass
class _Program:
    """The statements of an instance file, sorted by what the reader does with them."""

    file: str
    definitions: list[clingo.ast.AST] = field(default_factory=list)
    rules: list[clingo.ast.AST] = field(default_factory=list)
    goals: list[tuple[int, int, SourceLocation]] = field(default_factory=list)

    @classmethod
    def parse(cls, text: str, file: str) -> _Program:
        statements: list[clingo.ast.AST] = []
        messages: list[str] = []
        try:
            clingo.ast.parse_string(text, statements.append, logger=_collect(messages))
        except RuntimeError:
            raise _clingo_error(messages, file, "clingo cannot parse the file") from None
        program = cls(file)
        base = True
        for stm in statements:
            kind = stm.ast_type
            if kind == clingo.ast.ASTType.Program:
                base = stm.name == "base"
            elif not base:
                raise InputError("an instance has no program parts but base", program.loc(stm))
            elif kind == clingo.ast.ASTType.Definition:
                program.definitions.append(stm)
            elif kind == clingo.ast.ASTType.Rule:
                program._add_rule(stm)
            elif kind not in (
                clingo.ast.ASTType.ShowSignature,
                clingo.ast.ASTType.ShowTerm,
                clingo.ast.ASTType.Comment,
            ):
                raise InputError(f"unexpected statement in an instance: {stm}", program.loc(stm))
        return program

    def loc(self, node: clingo.ast.AST) -> SourceLocation:
        begin = node.location.begin
        return SourceLocation(self.file, begin.line, begin.column)

    def _add_rule(self, stm: clingo.ast.AST) -> None:
        if stm.head.ast_type != clingo.ast.ASTType.Literal or stm.head.atom.ast_type not in (
            clingo.ast.ASTType.BooleanConstant,
            clingo.ast.ASTType.SymbolicAtom,
        ):
            raise InputError(f"an instance states facts, not {stm}", self.loc(stm))
        if stm.head.atom.ast_type == clingo.ast.ASTType.BooleanConstant:
            self.goals.append(self._goal_constraint(stm))
        else:
            self.rules.append(stm)

    def _goal_constraint(self, stm: clingo.ast.AST) -> tuple[int, int, SourceLocation]:
        """``:- not hasAngle(L,A,T).`` with numbers ``L``, ``A`` (the published goal form)."""
        where = self.loc(stm)
        body = stm.body
        if len(body) == 1 and body[0].ast_type == clingo.ast.ASTType.Literal:
            lit = body[0]
            atom = lit.atom
            if (
                lit.sign == clingo.ast.Sign.Negation
                and atom.ast_type == clingo.ast.ASTType.SymbolicAtom
                and atom.symbol.ast_type == clingo.ast.ASTType.Function
                and atom.symbol.name == "hasAngle"
                and len(atom.symbol.arguments) == 3
            ):
                link, angle, _time = atom.symbol.arguments
                numbers = [_number_term(link), _number_term(angle)]
                if numbers[0] is not None and numbers[1] is not None:
                    return numbers[0], numbers[1], where
        raise InputError(
            "the only constraints an instance may have are goals "
            f"':- not hasAngle(L,A,timemax).', not {str(stm).replace('#false :-', ':-')}",
            where,
        )

    def ground(self) -> dict[tuple[str, int], list[tuple[clingo.Symbol, bool]]]:
        """Ground the facts and rules; return the atoms by signature, each with ``is_fact``."""
        messages: list[str] = []
        ctl = clingo.Control(["--warn=none"], logger=_collect(messages))
        try:
            with clingo.ast.ProgramBuilder(ctl) as builder:
                for stm in [*self.definitions, *self.rules]:
                    builder.add(stm)
            ctl.add("base", [], f"{_CONST_ATOM}({','.join(_CONSTANTS)}).")
            ctl.ground([("base", [])])
        except RuntimeError:
            raise _clingo_error(messages, self.file, "clingo cannot ground the file") from None
        atoms: dict[tuple[str, int], list[tuple[clingo.Symbol, bool]]] = {}
        for atom in ctl.symbolic_atoms:
            sym = atom.symbol
            atoms.setdefault((sym.name, len(sym.arguments)), []).append((sym, atom.is_fact))
        return atoms

    def locate(self, symbol: clingo.Symbol) -> SourceLocation:
        """The statement that gives ``symbol``: grounded alone, else the first of its name."""
        same_name = [
            stm
            for stm in self.rules
            if stm.head.atom.symbol.ast_type == clingo.ast.ASTType.Function
            and stm.head.atom.symbol.name == symbol.name
            and len(stm.head.atom.symbol.arguments) == len(symbol.arguments)
        ]
        for stm in same_name:
            ctl = clingo.Control(["--warn=none"], logger=_collect([]))
            try:
                with clingo.ast.ProgramBuilder(ctl) as builder:
                    for definition in self.definitions:
                        builder.add(definition)
                    builder.add(stm)
                ctl.ground([("base", [])])
            except RuntimeError:
                continue
            if ctl.symbolic_atoms[symbol] is not None:
                return self.loc(stm)
        if same_name:
            return self.loc(same_name[0])
        return SourceLocation(self.file)

    def definition(self, name: str) -> SourceLocation:
        for stm in self.definitions:
            if stm.name == name:
                return self.loc(stm)
        return SourceLocation(self.file)


def _collect(messages: list[str]) -> Callable[[clingo.MessageCode, str], None]:
    def logger(_code: clingo.MessageCode, message: str) -> None:
        messages.append(message)

    return logger


def _clingo_error(messages: list[str], file: str, fallback: str) -> InputError:
    """clingo's first error message as an :class:`InputError` at clingo's own location."""
    for message in messages:
        lines = message.strip().splitlines()
        match = _MESSAGE.match(lines[0]) if lines else None
        if match and match["text"].startswith("error: "):
            text = match["text"].removeprefix("error: ")
            if text.endswith(":") and len(lines) > 1:
                text = f"{text} {lines[1].strip()}"
            where = SourceLocation(file, int(match["line"]), int(match["col"]))
            return InputError(text, where)
    return InputError(fallback, SourceLocation(file))


def _call(name: str, args: _Args) -> str:
    return f"{name}({','.join(map(str, args))})"


def _number_term(term: clingo.ast.AST) -> int | None:
    if term.ast_type == clingo.ast.ASTType.SymbolicTerm:
        sym = term.symbol
        if sym.type == clingo.SymbolType.Number:
            return int(sym.number)
    if (
        term.ast_type == clingo.ast.ASTType.UnaryOperation
        and term.operator_type == clingo.ast.UnaryOperator.Minus
    ):
        inner = _number_term(term.argument)
        return None if inner is None else -inner
    return None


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


# =============================================================================================
# Writing


def write_instance(inst: Instance) -> str:
    """The instance in the published layout (the fact order and spelling of docs/domain.md)."""
    lines = [
        " ".join(f"angles({a})." for a in inst.angles),
        f"#const granularity = {inst.granularity} .",
        f"#const timemax = {inst.timemax} .",
        "time(0..timemax).",
    ]
    initial = [f"hasAngle({link},{a},0)." for link, a in enumerate(inst.initial, start=1)]
    goals = [f"goal({link},{a})." for link, a in enumerate(inst.goal, start=1) if a is not None]
    if isinstance(inst, SimpleInstance):
        lines.append(f"joint(1..{inst.links}).")
        lines += initial
        lines += [f"isLinked({j},{j + 1})." for j in range(1, inst.links)]
    else:
        lines += [
            "gripper(0). gripper(1).",
            f"link(1..{inst.links}).",
            f"joint(1..{inst.links - 1}).",
            "free(0,0). free(1,0).",
        ]
        if inst.centre is not None:
            lines.append(f"in_centre({inst.centre},0).")
        lines += initial
        lines += [f"connected({j},{j}). connected({j},{j + 1})." for j in inst.joints]
    lines += goals
    return "\n".join(lines) + "\n"


# =============================================================================================
# Generating


def generate(
    model: Model, links: Sequence[int], angles: Sequence[int], per_class: int, seed: int
) -> list[tuple[str, Instance]]:
    """``per_class`` random instances for each class (links, angles), with relative paths.

    Each instance has its own random stream, seeded by ``seed``, the model, the class and its
    index, so that a class's instances do not change when other classes are added. Every link
    gets a uniform initial and a uniform goal angle; in the extended model the centred joint is
    uniform over the ``N - 1`` joints and "none" (each with probability ``1/N``). An instance
    whose initial state already satisfies its goal is drawn again from the same stream.
    """
    if model not in ("simple", "extended"):
        raise ValueError(f"unknown model {model!r} (simple or extended)")
    for count in links:
        if count < 2:
            raise ValueError(f"a chain needs at least 2 links, not {count}")
    for count in angles:
        if count < 2 or 360 % count:
            raise ValueError(f"{count} angles do not divide 360 degrees (need n >= 2, 360 % n = 0)")
    if per_class < 0:
        raise ValueError(f"the number of instances per class must not be negative: {per_class}")
    width = max(2, len(str(per_class)))
    out: list[tuple[str, Instance]] = []
    for n_links in dict.fromkeys(links):
        for n_angles in dict.fromkeys(angles):
            for index in range(per_class):
                rng = random.Random(f"{seed}:{model}:{n_links}:{n_angles}:{index}")
                inst = _draw(model, n_links, n_angles, rng)
                out.append((f"{n_links}_{n_angles}/instance_{index + 1:0{width}d}.lp", inst))
    return out


def _draw(model: Model, links: int, angle_count: int, rng: random.Random) -> Instance:
    granularity = 360 // angle_count
    while True:
        initial = tuple(rng.randrange(angle_count) * granularity for _ in range(links))
        goal = tuple(rng.randrange(angle_count) * granularity for _ in range(links))
        if model == "simple":
            inst: Instance = SimpleInstance(links, angle_count, initial, goal)
        else:
            centre = rng.choice([None, *range(1, links)])
            inst = ExtendedInstance(links, angle_count, initial, goal, centre)
        if goal != initial:
            return inst


# =============================================================================================
# The simulator

SIMPLE_ACTIONS: Mapping[str, int] = {"changeAngleF": 4}
"""The simple model's action and its number of arguments."""

EXTENDED_ACTIONS: Mapping[str, int] = {
    "move_link_to_central": 3,
    "take_links_to_move": 5,
    "changeAngle": 7,
    "release_links": 5,
}
"""The extended model's actions and their numbers of arguments."""

GRIPPERS = (0, 1)


@dataclass(frozen=True)
class SimpleState:
    """A state of the simple model: the absolute angle of every link (link 1 first)."""

    angles: tuple[int, ...]


@dataclass(frozen=True)
class ExtendedState:
    """A state of the extended model: the fluents of docs/domain.md.

    ``grasped`` holds pairs ``(gripper, link)``; ``centre`` is the joint in the centre or None.
    """

    angles: tuple[int, ...]
    centre: int | None
    free: frozenset[int]
    grasped: frozenset[tuple[int, int]]
    in_hand: frozenset[int]


State: TypeAlias = SimpleState | ExtendedState


class IllegalAction(Exception):
    """An action that is not applicable in a state; ``reason`` says which precondition fails."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


def initial_state(inst: Instance) -> State:
    """The state at time 0."""
    if isinstance(inst, SimpleInstance):
        return SimpleState(inst.initial)
    return ExtendedState(inst.initial, inst.centre, frozenset(GRIPPERS), frozenset(), frozenset())


def goal_reached(inst: Instance, state: State) -> bool:
    """Whether every goal of the instance holds in ``state``."""
    return not _wrong_links(inst, state)


def _wrong_links(inst: Instance, state: State) -> tuple[int, ...]:
    return tuple(
        link
        for link, wanted in enumerate(inst.goal, start=1)
        if wanted is not None and state.angles[link - 1] != wanted
    )


def applicable(inst: Instance, state: State, action: str, args: Sequence[Any]) -> str | None:
    """``None`` when ``action(args)`` can be applied in ``state``, else the reason in words."""
    table = SIMPLE_ACTIONS if isinstance(inst, SimpleInstance) else EXTENDED_ACTIONS
    if action not in table:
        return f"{action} is not an action of the {inst.model} model"
    if len(args) != table[action]:
        return f"{action} takes {table[action]} arguments, not {len(args)}"
    for arg in args:
        if not isinstance(arg, int) or isinstance(arg, bool):
            return f"the arguments of {action} must be integers, not {arg!r}"
    return _reason(inst, state, action, tuple(args))


def _reason(inst: Instance, state: State, action: str, args: _Args) -> str | None:
    """The failing precondition of an action whose name and arguments are well formed."""
    if isinstance(inst, SimpleInstance):
        assert isinstance(state, SimpleState)
        return _simple_reason(inst, state, args)
    assert isinstance(state, ExtendedState)
    return _EXTENDED_REASONS[action](inst, state, args)


def apply(inst: Instance, state: State, action: str, args: Sequence[Any]) -> State:
    """The state after ``action(args)``; raise :class:`IllegalAction` when it is not applicable."""
    reason = applicable(inst, state, action, args)
    if reason is not None:
        raise IllegalAction(reason)
    return _effect(inst, state, action, tuple(args))


def _effect(inst: Instance, state: State, action: str, args: _Args) -> State:
    """The effect of an action already known to be applicable."""
    if isinstance(inst, SimpleInstance):
        assert isinstance(state, SimpleState)
        return _simple_effect(inst, state, args)
    assert isinstance(state, ExtendedState)
    return _EXTENDED_EFFECTS[action](inst, state, args)


def _one_step(inst: Instance, new: int, old: int) -> bool:
    """``new`` is one rotation from ``old``: ``(new - old) mod 360`` is ``g`` or ``360 - g``."""
    return (new - old) % 360 in (inst.granularity, 360 - inst.granularity)


def _angle_reason(inst: Instance, state: State, link: int, new: int, old: int) -> str | None:
    for angle in (new, old):
        if angle not in inst.angles:
            return f"{angle} is not an angle of the instance"
    current = state.angles[link - 1]
    if current != old:
        return f"link {link} is at angle {current}, not {old}"
    if not _one_step(inst, new, old):
        return f"angle {new} is not one step of {inst.granularity} from {old}"
    return None


def _turn(angles: tuple[int, ...], links: Iterable[int], by: int) -> tuple[int, ...]:
    moved = set(links)
    return tuple((a + by) % 360 if link in moved else a for link, a in enumerate(angles, start=1))


# -- the simple model -------------------------------------------------------------------------


def _simple_reason(inst: SimpleInstance, state: SimpleState, args: _Args) -> str | None:
    j1, j2, new, old = args
    if not 1 <= j1 <= inst.links:
        return f"link {j1} does not exist"
    if j2 != j1 - 1:
        return f"link {j1} is linked to {j1 - 1}, not to {j2}"
    return _angle_reason(inst, state, j1, new, old)


def _simple_effect(inst: SimpleInstance, state: SimpleState, args: _Args) -> SimpleState:
    j1, _j2, new, old = args
    return SimpleState(_turn(state.angles, range(j1, inst.links + 1), new - old))


# -- the extended model -----------------------------------------------------------------------


def _connected(inst: ExtendedInstance, joint: int, link: int) -> bool:
    return 1 <= joint < inst.links and link in (joint, joint + 1)


def _objects_reason(
    inst: ExtendedInstance, links: Sequence[int], joint: int, grippers: Sequence[int]
) -> str | None:
    for link in links:
        if not 1 <= link <= inst.links:
            return f"link {link} does not exist"
    if not 1 <= joint < inst.links:
        return f"joint {joint} does not exist"
    for gripper in grippers:
        if gripper not in GRIPPERS:
            return f"gripper {gripper} does not exist"
    for link in links:
        if not _connected(inst, joint, link):
            return f"joint {joint} does not connect link {link}"
    if len(links) == 2 and links[0] == links[1]:
        return f"the two links are the same link {links[0]}"
    if len(grippers) == 2 and grippers[0] == grippers[1]:
        return f"the two grippers are the same gripper {grippers[0]}"
    return None


def _move_reason(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> str | None:
    link, joint, gripper = args
    reason = _objects_reason(inst, (link,), joint, (gripper,))
    if reason is not None:
        return reason
    if gripper not in state.free:
        return f"gripper {gripper} is not free"
    if link in state.in_hand:
        return f"link {link} is in hand"
    if state.centre == joint:
        return f"joint {joint} is already in the centre"
    return None


def _centre_reason(state: ExtendedState, joint: int) -> str | None:
    if state.centre != joint:
        return f"joint {joint} is not in the centre"
    return None


def _take_reason(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> str | None:
    l1, l2, joint, g1, g2 = args
    reason = _objects_reason(inst, (l1, l2), joint, (g1, g2)) or _centre_reason(state, joint)
    if reason is not None:
        return reason
    for gripper in (g1, g2):
        if gripper not in state.free:
            return f"gripper {gripper} is not free"
    for link in (l1, l2):
        if link in state.in_hand:
            return f"link {link} is in hand"
    return None


def _grasp_reason(
    state: ExtendedState, links: Sequence[int], grippers: Sequence[int]
) -> str | None:
    for gripper, link in zip(grippers, links, strict=True):
        if (gripper, link) not in state.grasped:
            return f"gripper {gripper} does not hold link {link}"
    return None


def _change_reason(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> str | None:
    l1, l2, joint, new, old, g1, g2 = args
    return (
        _objects_reason(inst, (l1, l2), joint, (g1, g2))
        or _centre_reason(state, joint)
        or _grasp_reason(state, (l1, l2), (g1, g2))
        or _angle_reason(inst, state, l1, new, old)
    )


def _release_reason(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> str | None:
    l1, l2, joint, g1, g2 = args
    return _objects_reason(inst, (l1, l2), joint, (g1, g2)) or _grasp_reason(
        state, (l1, l2), (g1, g2)
    )


def _move_effect(_inst: ExtendedInstance, state: ExtendedState, args: _Args) -> ExtendedState:
    _link, joint, _gripper = args
    return ExtendedState(state.angles, joint, state.free, state.grasped, state.in_hand)


def _take_effect(_inst: ExtendedInstance, state: ExtendedState, args: _Args) -> ExtendedState:
    l1, l2, _joint, g1, g2 = args
    return ExtendedState(
        state.angles,
        state.centre,
        state.free - {g1, g2},
        state.grasped | {(g1, l1), (g2, l2)},
        state.in_hand | {l1, l2},
    )


def _far_side(inst: ExtendedInstance, l1: int, l2: int) -> range:
    """The links that turn with ``l1`` when it is rotated against ``l2`` (``l1`` included)."""
    return range(l1, inst.links + 1) if l1 > l2 else range(1, l1 + 1)


def _change_effect(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> ExtendedState:
    l1, l2, _joint, new, old, _g1, _g2 = args
    angles = _turn(state.angles, _far_side(inst, l1, l2), new - old)
    return ExtendedState(angles, state.centre, state.free, state.grasped, state.in_hand)


def _release_effect(_inst: ExtendedInstance, state: ExtendedState, args: _Args) -> ExtendedState:
    l1, l2, _joint, g1, g2 = args
    return ExtendedState(
        state.angles,
        state.centre,
        state.free | {g1, g2},
        state.grasped - {(g1, l1), (g2, l2)},
        state.in_hand - {l1, l2},
    )


_Reason = Callable[[ExtendedInstance, ExtendedState, _Args], str | None]
_Effect = Callable[[ExtendedInstance, ExtendedState, _Args], ExtendedState]
_EXTENDED_REASONS: Mapping[str, _Reason] = {
    "move_link_to_central": _move_reason,
    "take_links_to_move": _take_reason,
    "changeAngle": _change_reason,
    "release_links": _release_reason,
}
_EXTENDED_EFFECTS: Mapping[str, _Effect] = {
    "move_link_to_central": _move_effect,
    "take_links_to_move": _take_effect,
    "changeAngle": _change_effect,
    "release_links": _release_effect,
}


# -- plans ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class IllegalStep:
    """The first action of a plan that cannot be applied (or a step that is malformed).

    ``index`` is the position in the plan list, ``step`` the step number ``k``; for a macro
    step, ``part`` is the position of the failing action in its expansion.
    """

    index: int
    step: int | None
    action: str
    args: tuple[Any, ...]
    reason: str
    part: int | None = None

    def __str__(self) -> str:
        where = f"step {self.step}" if self.step is not None else f"entry {self.index}"
        if self.part is not None:
            where += f", action {self.part + 1} of its expansion"
        call = f"{self.action}({','.join(map(str, self.args))})"
        return f"{where}: {call} is not applicable: {self.reason}"


@dataclass(frozen=True)
class Validation:
    """The verdict on a plan: ``ok``, or the first illegal step, or the links left wrong."""

    illegal: IllegalStep | None
    wrong_links: tuple[int, ...]
    final_state: State | None
    actions: int

    @property
    def ok(self) -> bool:
        return self.illegal is None and not self.wrong_links

    def __str__(self) -> str:
        if self.illegal is not None:
            return str(self.illegal)
        if self.wrong_links:
            links = ", ".join(map(str, self.wrong_links))
            return f"the plan ends before the goal: links {links} are not at their goal angles"
        return f"valid plan ({self.actions} actions)"


def validate_plan(inst: Instance, steps: Sequence[Mapping[str, Any]]) -> Validation:
    """Apply a plan in the JSON shape of docs/domain.md from the initial state and judge it.

    Steps must have strictly increasing step numbers (at most one action per step, idle
    steps allowed); a step with ``expands_to`` is a macro, whose expansion is applied in order.
    """
    state = initial_state(inst)
    previous = -1
    actions = 0
    for index, entry in enumerate(steps):
        shape = _step_shape(entry, previous)
        if isinstance(shape, IllegalStep):
            return Validation(_at(shape, index), (), state, actions)
        step, parts, macro = shape
        for part, (action, args) in enumerate(parts):
            try:
                state = apply(inst, state, action, args)
            except IllegalAction as err:
                illegal = IllegalStep(
                    index, step, action, tuple(args), err.reason, part if macro else None
                )
                return Validation(illegal, (), state, actions)
            actions += 1
        previous = step
    return Validation(None, _wrong_links(inst, state), state, actions)


def _at(illegal: IllegalStep, index: int) -> IllegalStep:
    return IllegalStep(index, illegal.step, illegal.action, illegal.args, illegal.reason)


def _step_shape(
    entry: Any, previous: int
) -> tuple[int, list[tuple[str, Sequence[Any]]], bool] | IllegalStep:
    """Check the shape of one plan entry; return (step, [(action, args)], is_macro)."""

    def bad(reason: str, step: int | None = None) -> IllegalStep:
        name = entry.get("action", "?") if isinstance(entry, Mapping) else "?"
        args = entry.get("args", ()) if isinstance(entry, Mapping) else ()
        if not isinstance(args, Sequence) or isinstance(args, str):
            args = ()
        return IllegalStep(0, step, str(name), tuple(args), f"malformed step: {reason}")

    if not isinstance(entry, Mapping):
        return bad("a step is an object with 'step', 'action' and 'args'")
    step = entry.get("step")
    if not isinstance(step, int) or isinstance(step, bool) or step < 0:
        return bad(f"the step number must be an integer >= 0, not {step!r}")
    if step <= previous:
        reason = "two actions at one step" if step == previous else f"it comes after {previous}"
        return bad(reason, step)
    if "expands_to" not in entry:
        parts = [entry]
    else:
        parts = entry["expands_to"]
        if not isinstance(parts, Sequence) or not parts:
            return bad("'expands_to' must be a non-empty list of actions", step)
    out: list[tuple[str, Sequence[Any]]] = []
    for part in parts:
        if not isinstance(part, Mapping):
            return bad("an action is an object with 'action' and 'args'", step)
        action, args = part.get("action"), part.get("args")
        if not isinstance(action, str) or not isinstance(args, Sequence) or isinstance(args, str):
            return bad("an action needs a name 'action' and a list 'args'", step)
        out.append((action, args))
    return step, out, "expands_to" in entry


# -- search -----------------------------------------------------------------------------------


def successors(inst: Instance, state: State) -> Iterator[tuple[str, _Args, State]]:
    """Every applicable action in ``state`` with the state it leads to.

    Candidates are enumerated from the static preconditions alone (``J2 = J1 - 1``; joint J
    connects links J and J+1; the old angle is the current one, the new one a neighbour), a
    superset of the applicable actions; the preconditions of :func:`applicable` then decide.
    """
    for action, args in _candidates(inst, state):
        if _reason(inst, state, action, args) is None:
            yield action, args, _effect(inst, state, action, args)


def _candidates(inst: Instance, state: State) -> Iterator[tuple[str, _Args]]:
    g = inst.granularity
    if isinstance(inst, SimpleInstance):
        for j1 in range(1, inst.links + 1):
            old = state.angles[j1 - 1]
            for new in dict.fromkeys(((old + g) % 360, (old - g) % 360)):
                yield "changeAngleF", (j1, j1 - 1, new, old)
        return
    for joint in inst.joints:
        for link in (joint, joint + 1):
            for gripper in GRIPPERS:
                yield "move_link_to_central", (link, joint, gripper)
        for l1, l2 in ((joint, joint + 1), (joint + 1, joint)):
            for g1, g2 in ((0, 1), (1, 0)):
                yield "take_links_to_move", (l1, l2, joint, g1, g2)
                yield "release_links", (l1, l2, joint, g1, g2)
                old = state.angles[l1 - 1]
                for new in dict.fromkeys(((old + g) % 360, (old - g) % 360)):
                    yield "changeAngle", (l1, l2, joint, new, old, g1, g2)


def bfs_angle_distances(inst: Instance, max_depth: int) -> dict[tuple[int, ...], int]:
    """The fewest actions that reach each vector of link angles, within ``max_depth``.

    An exhaustive breadth-first search over the simulator's states from the initial state
    (goals are ignored): the optimum for any goal, full or partial, is the least distance of
    a vector that satisfies it.
    """
    start = initial_state(inst)
    seen = {start}
    frontier = [start]
    distances: dict[tuple[int, ...], int] = {start.angles: 0}
    for depth in range(1, max_depth + 1):
        following: list[State] = []
        for state in frontier:
            for _action, _args, nxt in successors(inst, state):
                if nxt not in seen:
                    seen.add(nxt)
                    following.append(nxt)
                    distances.setdefault(nxt.angles, depth)
        if not following:
            break
        frontier = following
    return distances


def bfs_optimum(inst: Instance, max_depth: int) -> int | None:
    """The fewest actions that reach the goal, by breadth-first search; None past ``max_depth``."""
    start = initial_state(inst)
    if goal_reached(inst, start):
        return 0
    seen = {start}
    frontier = [start]
    for depth in range(1, max_depth + 1):
        following: list[State] = []
        for state in frontier:
            for _action, _args, nxt in successors(inst, state):
                if nxt in seen:
                    continue
                if goal_reached(inst, nxt):
                    return depth
                seen.add(nxt)
                following.append(nxt)
        if not following:
            return None
        frontier = following
    return None


# =============================================================================================
# Optima and lower bounds (the proofs are in docs/domain.md)


def _circular(steps: int, n: int) -> int:
    """The circular distance of ``steps`` from 0 on a circle of ``n`` positions."""
    steps %= n
    return min(steps, n - steps)


def _signed(steps: int, n: int) -> int:
    """The shortest signed turn with ``steps`` mod ``n`` (positive on a tie)."""
    steps %= n
    return steps if steps <= n - steps else steps - n


def _gaps(inst: Instance) -> list[tuple[int, int, int]]:
    """Consecutive goal links ``(L, L', e)``: their angle difference must turn by ``e`` steps.

    The first pair starts at the fixed base ``L = 0`` (turn 0) in the simple model only.
    """
    turns = _goal_turns(inst)
    chain = [(link, turn) for link, turn in enumerate(turns, start=1) if turn is not None]
    if isinstance(inst, SimpleInstance):
        chain.insert(0, (0, 0))
    n = inst.angle_count
    return [(a, b, (tb - ta) % n) for (a, ta), (b, tb) in pairwise(chain)]


def simple_optimum(inst: SimpleInstance) -> int:
    """The least number of actions of the simple model (exact, full or partial goals).

    Each action changes exactly one relative angle ``r_J = angle(J) - angle(J-1)`` by one step;
    between consecutive goal links (and the base) the sum of the relative angles must turn by a
    fixed amount, so the optimum is the sum of those amounts' circular distances. With full
    goals this is the sum over links of the distance between initial and goal ``r_J``.
    """
    return sum(_circular(e, inst.angle_count) for _a, _b, e in _gaps(inst))


_Key = tuple[int, int]
_Mid = tuple[int, int, bool]


def _extended_dp(inst: ExtendedInstance) -> tuple[int, list[tuple[int, int]]]:
    """The least cost and the choice per joint of ``(lower, upper)`` turns (mod n).

    A dynamic programme over the links: the state at link ``L`` is ``(t, lam)``, the net turn
    of link ``L`` and the sum of lower turns at joints ``>= L`` (both mod n). Joint ``J`` with
    lower turns ``x`` and upper turns ``y`` leads to ``(t + y - x, lam - x)`` at link ``J+1``,
    costs ``dist(x) + dist(y)`` rotations plus a session (move, take, release: 3; 2 at the
    initially centred joint) when it turns at all; the chain ends with ``lam = 0``. The plan
    needs one release fewer than sessions: the caller subtracts 1. Each joint is taken in two
    halves (first ``x``, then ``y``, remembering whether ``x != 0``), so that a joint costs
    ``O(n^3)`` even when the next link has no goal.
    """
    n = inst.angle_count
    turns = _goal_turns(inst)
    layer: dict[_Key, int] = {
        (lam, lam): 0 for lam in range(n) if turns[0] is None or turns[0] == lam
    }
    backs: list[tuple[dict[_Mid, tuple[_Key, int]], dict[_Key, tuple[_Mid, int]]]] = []
    for joint in inst.joints:
        setup = 2 if joint == inst.centre else 3
        wanted = turns[joint]
        mid: dict[_Mid, int] = {}
        mid_back: dict[_Mid, tuple[_Key, int]] = {}
        for (t, lam), cost in layer.items():
            for x in range(n):
                key = ((t - x) % n, (lam - x) % n, x != 0)
                total = cost + _circular(x, n)
                if key not in mid or total < mid[key]:
                    mid[key], mid_back[key] = total, ((t, lam), x)
        following: dict[_Key, int] = {}
        back: dict[_Key, tuple[_Mid, int]] = {}
        for (t, lam, lowered), cost in mid.items():
            for y in range(n) if wanted is None else ((wanted - t) % n,):
                key2 = ((t + y) % n, lam)
                total = cost + _circular(y, n) + (setup if lowered or y else 0)
                if key2 not in following or total < following[key2]:
                    following[key2], back[key2] = total, ((t, lam, lowered), y)
        layer = following
        backs.append((mid_back, back))
    best, end = min((cost, key) for key, cost in layer.items() if key[1] == 0)
    choices: list[tuple[int, int]] = []
    for mid_back, back in reversed(backs):
        middle, y = back[end]
        end, x = mid_back[middle]
        choices.append((x, y))
    choices.reverse()
    return best, choices


def extended_optimum(inst: ExtendedInstance) -> int:
    """The least number of actions of the extended model (exact; full or partial goals)."""
    if goal_reached(inst, initial_state(inst)):
        return 0
    cost, _choices = _extended_dp(inst)
    return cost - 1


def extended_lower_bound(inst: ExtendedInstance) -> int:
    """An admissible lower bound of :func:`extended_optimum`, cheap and valid for any goals.

    With consecutive goal links ``L < L'`` whose angle difference must turn by ``e`` steps:
    only rotations at joints ``L..L'-1`` change that difference, by one step each, so those
    joints take at least ``dist(e)`` rotations and at least one session when ``e != 0``. Each
    rotation turns a link by one step, so there are at least ``max dist(turn of L)``
    rotations. With ``k`` such gaps that need a change, the sessions cost ``3k - 1``, less one
    when the initially centred joint lies in one of those gaps (or when ``k = 0`` and some
    goal link must still turn: then one session of cost at least 2, or 3 without a centred
    joint, is needed).
    """
    turns = [t for t in _goal_turns(inst) if t is not None]
    if not any(turns):
        return 0
    n = inst.angle_count
    needed = [(a, b, e) for a, b, e in _gaps(inst) if e]
    rotations = max(
        sum(_circular(e, n) for _a, _b, e in needed),
        max(_circular(t, n) for t in turns),
    )
    if not needed:
        return rotations + 3 - 1 - (inst.centre is not None)
    in_gap = inst.centre is not None and any(a <= inst.centre < b for a, b, _e in needed)
    return rotations + 3 * len(needed) - 1 - in_gap


def optimum(inst: Instance) -> int:
    """The least number of actions of either model."""
    if isinstance(inst, SimpleInstance):
        return simple_optimum(inst)
    return extended_optimum(inst)


def instance_lower_bound(inst: Instance) -> int:
    """The admissible bound per model: the simple optimum, or :func:`extended_lower_bound`."""
    if isinstance(inst, SimpleInstance):
        return simple_optimum(inst)
    return extended_lower_bound(inst)


def optimal_plan(inst: Instance) -> list[dict[str, Any]]:
    """A plan of :func:`optimum` actions, one per step, in the JSON shape of docs/domain.md.

    It is the construction of the optimality proof: for the simple model, turn the last link
    of every gap between goal links; for the extended model, one session per joint that turns
    (the initially centred joint first, no release after the last session).
    """
    calls = _simple_plan(inst) if isinstance(inst, SimpleInstance) else _extended_plan(inst)
    return [
        {"step": k, "action": action, "args": list(args)} for k, (action, args) in enumerate(calls)
    ]


def _simple_plan(inst: SimpleInstance) -> list[tuple[str, _Args]]:
    state: State = initial_state(inst)
    calls: list[tuple[str, _Args]] = []
    for _a, link, e in _gaps(inst):
        turn = _signed(e, inst.angle_count)
        for _ in range(abs(turn)):
            old = state.angles[link - 1]
            new = (old + inst.granularity * (1 if turn > 0 else -1)) % 360
            call = ("changeAngleF", (link, link - 1, new, old))
            state = apply(inst, state, *call)
            calls.append(call)
    return calls


def _extended_plan(inst: ExtendedInstance) -> list[tuple[str, _Args]]:
    if goal_reached(inst, initial_state(inst)):
        return []
    _cost, choices = _extended_dp(inst)
    active = [j for j, (x, y) in zip(inst.joints, choices, strict=True) if x or y]
    active.sort(key=lambda j: (j != inst.centre, j))
    state: State = initial_state(inst)
    calls: list[tuple[str, _Args]] = []

    def do(action: str, *args: int) -> None:
        nonlocal state
        state = apply(inst, state, action, args)
        calls.append((action, args))

    n = inst.angle_count
    for number, joint in enumerate(active):
        x, y = choices[joint - 1]
        assert isinstance(state, ExtendedState)
        if state.centre != joint:
            do("move_link_to_central", joint, joint, 0)
        do("take_links_to_move", joint + 1, joint, joint, 0, 1)
        for l1, l2, g1, g2, turn in ((joint + 1, joint, 0, 1, y), (joint, joint + 1, 1, 0, x)):
            signed = _signed(turn, n)
            for _ in range(abs(signed)):
                old = state.angles[l1 - 1]
                new = (old + inst.granularity * (1 if signed > 0 else -1)) % 360
                do("changeAngle", l1, l2, joint, new, old, g1, g2)
        if number < len(active) - 1:
            do("release_links", joint + 1, joint, joint, 0, 1)
    return calls
