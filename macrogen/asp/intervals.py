"""How many atoms the intervals of a file make, known before the file is grounded.

clingo grounds ``extra(1..2000000000).`` until memory runs out, and grounding cannot be
interrupted, so no later check (a deadline, a size of the program) could speak. The bounds of
every interval are known without grounding the file: they are evaluated first, in a program of
their own (the files' constants, with the values set from outside, and one fact per
interval), which is cheap whatever the bounds.

In: a file's statements (clingo AST), the definitions in scope and constants set from outside
(``name=value``). Out: the atoms its intervals make and the largest of them
(:class:`IntervalCount`), or :func:`check_intervals`'s :class:`~macrogen.errors.InputError` at
the statement of the largest.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import clingo
import clingo.ast

from macrogen.asp.solving import Messages, control
from macrogen.errors import InputError, SourceLocation

__all__ = [
    "MAX_ATOMS",
    "IntervalCount",
    "TooManyAtoms",
    "check_files",
    "check_intervals",
    "count_intervals",
]

# Far more than a planning task's facts (a grid of a thousand by a thousand cells is a
# million), far less than what fills memory: each ground atom costs clingo some hundred bytes,
# and the rules that join it cost more.
MAX_ATOMS = 10_000_000
_BOUNDS = "__macrogen_interval"


class TooManyAtoms(InputError):
    """Intervals that would fill memory: an input error that a caller which lets the later
    stages report what else is wrong (a pre-check) must not swallow, since no later stage
    gets to speak before memory runs out."""


@dataclass(frozen=True)
class IntervalCount:
    """The atoms that a file's intervals make (each statement counts the product of its
    intervals' sizes), and the largest interval: its text, its size, its statement."""

    atoms: int
    largest: int
    interval: str
    statement: clingo.ast.AST


class _Intervals(clingo.ast.Transformer):
    """The interval terms of one statement, and whether it has a variable (clingo's
    transformer calls ``visit_<ASTType>`` on every node)."""

    def __init__(self) -> None:
        self.found: list[clingo.ast.AST] = []
        self.variable = False

    def visit_Interval(self, node: clingo.ast.AST) -> clingo.ast.AST:
        self.found.append(node)
        return node

    def visit_Variable(self, node: clingo.ast.AST) -> clingo.ast.AST:
        self.variable = True
        return node


def count_intervals(
    statements: Sequence[clingo.ast.AST],
    definitions: Sequence[clingo.ast.AST],
    constants: Sequence[str] = (),
) -> IntervalCount | None:
    """What the statements' intervals make, or None when they have none whose bounds are
    known before grounding (bounds read from a rule's body, or from a program parameter)."""
    by_statement: list[list[clingo.ast.AST]] = []
    for stm in statements:
        finder = _Intervals()
        finder(stm)
        by_statement.append(finder.found)
    if not any(by_statement):
        return None
    sizes = _interval_sizes([iv for ivs in by_statement for iv in ivs], definitions, constants)
    total = 0
    largest: IntervalCount | None = None
    k = 0
    for stm, ivs in zip(statements, by_statement, strict=True):
        if not ivs:
            continue  # its atoms, if any, are not the intervals'
        product = 1
        for iv in ivs:
            size = sizes.get(k, 1)
            product *= size
            if largest is None or size > largest.largest:
                largest = IntervalCount(0, size, _text(iv), stm)
            k += 1
        total += product
    assert largest is not None
    return IntervalCount(total, largest.largest, largest.interval, largest.statement)


def check_intervals(
    statements: Sequence[clingo.ast.AST],
    definitions: Sequence[clingo.ast.AST],
    locate: Callable[[clingo.ast.AST], SourceLocation],
    constants: Sequence[str] = (),
    limit: int = MAX_ATOMS,
    why: str = "more than macrogen grounds",
) -> None:
    """Raise :class:`InputError` at the statement of the largest interval when the
    statements' intervals make more than ``limit`` atoms (``why`` says what the limit is)."""
    count = count_intervals(statements, definitions, constants)
    if count is None or count.atoms <= limit:
        return
    raise TooManyAtoms(
        f"the intervals of this file make {count.atoms:,} atoms (the interval {count.interval} "
        f"alone has {count.largest:,} elements), {why} ({limit:,}); is a constant such as the "
        "horizon meant to be this large?",
        locate(count.statement),
    )


def check_files(
    statements: Mapping[str, Sequence[clingo.ast.AST]], constants: Sequence[str] = ()
) -> None:
    """:func:`check_intervals` on each file of a program (its statements by file name), with
    the definitions of all of them (a constant of the encoding may bound an interval of the
    instance)."""
    definitions = [
        stm
        for stms in statements.values()
        for stm in stms
        if stm.ast_type == clingo.ast.ASTType.Definition
    ]
    for file, stms in statements.items():

        def locate(stm: clingo.ast.AST, file: str = file) -> SourceLocation:
            begin = stm.location.begin
            return SourceLocation(file, begin.line, begin.column)

        check_intervals(stms, definitions, locate, constants)


def _text(interval: clingo.ast.AST) -> str:
    text = str(interval)
    return text[1:-1] if text.startswith("(") and text.endswith(")") else text


def _interval_sizes(
    intervals: Sequence[clingo.ast.AST],
    definitions: Sequence[clingo.ast.AST],
    constants: Sequence[str],
) -> dict[int, int]:
    """The number of elements of each interval whose bounds are ground, by its index."""
    messages = Messages()
    options = ["--warn=none"] + [x for c in constants for x in ("-c", c)]
    try:
        ctl = control(options, messages)
        with clingo.ast.ProgramBuilder(ctl) as builder:
            for definition in definitions:
                builder.add(definition)
            for k, iv in enumerate(intervals):
                if _has_variable(iv):
                    continue  # bounds read from the body: not known before grounding
                loc = iv.location
                head = clingo.ast.Function(
                    loc,
                    _BOUNDS,
                    [clingo.ast.SymbolicTerm(loc, clingo.Number(k)), iv.left, iv.right],
                    False,
                )
                atom = clingo.ast.SymbolicAtom(head)
                literal = clingo.ast.Literal(loc, clingo.ast.Sign.NoSign, atom)
                builder.add(clingo.ast.Rule(loc, literal, []))
        ctl.ground([("base", [])])
    except RuntimeError:
        return {}  # the file's own grounding reports what is wrong, at its place
    sizes: dict[int, int] = {}
    for ground in ctl.symbolic_atoms.by_signature(_BOUNDS, 3):
        index, lo, hi = ground.symbol.arguments
        if lo.type == clingo.SymbolType.Number and hi.type == clingo.SymbolType.Number:
            sizes[index.number] = max(0, hi.number - lo.number + 1)
    return sizes


def _has_variable(node: clingo.ast.AST) -> bool:
    finder = _Intervals()
    finder(node)
    return finder.variable
