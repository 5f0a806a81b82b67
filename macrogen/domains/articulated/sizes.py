"""How many atoms the intervals of an instance file make, known before the file is grounded.

An instance is grounded whole to be read (it may use intervals, pools and ``#const``), so a
``time(0..timemax).`` with ``#const timemax = 2147483647.`` would take every gigabyte of the
machine before any check could speak. The bounds of every interval are evaluated first, in a
program of their own (the file's constants, one fact per interval), and a file whose
intervals would make more atoms than any instance of the model needs is refused at the place
of the largest one.

In: the file's statements (clingo AST) and definitions. Out: nothing, or an
:class:`~macrogen.errors.InputError` at the statement.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import clingo
import clingo.ast

from macrogen.asp.solving import Messages, control
from macrogen.errors import InputError, SourceLocation

# Far more than an instance of the model needs (a few hundred links, angles and time steps),
# far less than what would exhaust memory (each atom costs clingo some hundred bytes).
MAX_ATOMS = 1_000_000
_BOUNDS = "__macrogen_interval"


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


def check_sizes(
    statements: Sequence[clingo.ast.AST],
    definitions: Sequence[clingo.ast.AST],
    locate: Callable[[clingo.ast.AST], SourceLocation],
) -> None:
    """Raise :class:`InputError` when the statements' intervals make more than
    :data:`MAX_ATOMS` atoms: each statement counts the product of its intervals' sizes."""
    by_statement: list[list[clingo.ast.AST]] = []
    for stm in statements:
        finder = _Intervals()
        finder(stm)
        by_statement.append(finder.found)
    if not any(by_statement):
        return
    sizes = _interval_sizes([iv for ivs in by_statement for iv in ivs], definitions)
    total = 0
    largest: tuple[int, clingo.ast.AST, str] | None = None
    k = 0
    for stm, ivs in zip(statements, by_statement, strict=True):
        product = 1
        for iv in ivs:
            product *= sizes.get(k, 1)
            if largest is None or sizes.get(k, 1) > largest[0]:
                largest = (sizes.get(k, 1), stm, str(iv))
            k += 1
        total += product
    if total > MAX_ATOMS and largest is not None:
        size, stm, text = largest
        text = text[1:-1] if text.startswith("(") and text.endswith(")") else text
        raise InputError(
            f"the intervals of this file make {total:,} atoms (the interval {text} alone has "
            f"{size:,} elements), more than an instance of the model can need "
            f"({MAX_ATOMS:,}); is a constant such as the horizon meant to be this large?",
            locate(stm),
        )


def _interval_sizes(
    intervals: Sequence[clingo.ast.AST], definitions: Sequence[clingo.ast.AST]
) -> dict[int, int]:
    """The number of elements of each interval whose bounds are ground, by its index (one
    fact per interval, grounded with the file's constants: cheap whatever the bounds)."""
    messages = Messages()
    ctl = control(["--warn=none"], messages)
    try:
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
