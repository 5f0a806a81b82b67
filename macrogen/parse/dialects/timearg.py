"""The time step as another argument than the last: ``at(T,X)``, ``move(T,D)``, the
registry ``action(T, a(X))``.

The rewrite moves it to the end of every atom of the predicate (``at(X,T)``), everywhere it
occurs; the inverse moves it back. Both are renamings of argument positions, so the answer
sets correspond atom for atom.
"""

from __future__ import annotations

from macrogen.asp import Parsed
from macrogen.model import Atom, Term
from macrogen.parse.dialects.common import rewritten
from macrogen.timing import TimeModel
from macrogen.walk import map_atoms

Moved = tuple[tuple[str, int, int], ...]  # (name, arity, index of the time argument)


def moved_predicates(tm: TimeModel) -> Moved:
    """The time-indexed predicates whose time argument is not the last."""
    return tuple(sorted((n, a, i) for (n, a), i in tm.positions.items() if i != a - 1))


def to_last(parsed: Parsed, moved: Moved) -> Parsed:
    table = {(n, a): i for n, a, i in moved}

    def atom(x: Atom) -> Atom:
        i = table.get((x.pred, len(x.args)))
        if i is None:
            return x
        return x.with_args(_move(x.args, i, len(x.args) - 1))

    return rewritten(parsed, lambda _i, _s, r: map_atoms(r, atom))


def back(x: Atom, moved: Moved) -> Atom:
    """The inverse for one atom: its time argument back where the user writes it."""
    for n, a, i in moved:
        if x.pred == n and len(x.args) == a:
            return x.with_args(_move(x.args, a - 1, i))
    return x


def _move(args: tuple[Term, ...], src: int, dst: int) -> tuple[Term, ...]:
    items = list(args)
    t = items.pop(src)
    items.insert(dst, t)
    return tuple(items)
