"""How many atoms the intervals of an instance file make, known before the file is grounded.

An instance is grounded whole to be read (it may use intervals, pools and ``#const``), so a
``time(0..timemax).`` with ``#const timemax = 2147483647.`` would take every gigabyte of the
machine before any check could speak. A file whose intervals make more atoms than any
instance of the model needs is refused at the place of the largest one
(:mod:`macrogen.asp.intervals` counts them without grounding the file).

In: the file's statements (clingo AST) and definitions. Out: nothing, or an
:class:`~macrogen.errors.InputError` at the statement.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import clingo.ast

from macrogen.asp.intervals import check_intervals
from macrogen.errors import SourceLocation

# Far more than an instance of the model needs (a few hundred links, angles and time steps),
# far less than what would exhaust memory (each atom costs clingo some hundred bytes).
MAX_ATOMS = 1_000_000


def check_sizes(
    statements: Sequence[clingo.ast.AST],
    definitions: Sequence[clingo.ast.AST],
    locate: Callable[[clingo.ast.AST], SourceLocation],
) -> None:
    """Raise :class:`~macrogen.errors.InputError` when the statements' intervals make more
    than :data:`MAX_ATOMS` atoms."""
    check_intervals(
        statements,
        definitions,
        locate,
        limit=MAX_ATOMS,
        why="more than an instance of the model can need",
    )
