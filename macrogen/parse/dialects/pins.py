"""What a constraint says of how many values one key of a fluent has at a step: exactly one,
at most one, or at least one (the pins of inertia written as a choice rule,
:mod:`macrogen.parse.dialects.inertia`).

A count is read off when the constraint fires, for every count: ``not 1 { f(K,V,T) : d(V) }
1`` and ``#count{ V : f(K,V,T) } != 1`` fire for every count but one (exactly one);
``2 { .. }``, ``{ .. } >= 2`` and ``#count{..} > 1`` from two on (at most one); ``not 1 { .. }``,
``#count{..} < 1`` and ``#count{..} = 0`` at none (at least one). The pairwise form
``:- f(K,V,T), f(K,W,T), V != W.`` (or ``V < W``) says at most one too. Only ``#count`` and set
aggregates with number guards are read; anything else is no pin.
"""

from __future__ import annotations

import operator
from collections.abc import Callable

from macrogen.model import NOT, POS, Agg, AggElem, Atom, BodyLit, Cmp, CondLit, Lit, Num, Rule, Var
from macrogen.timing import Key, key

__all__ = ["AT_LEAST", "AT_MOST", "EXACTLY", "count_kind", "pairwise", "pin_aggregate"]

EXACTLY = "exactly one"
AT_MOST = "at most one"
AT_LEAST = "at least one"

# when the constraint fires, as a function of the count of the key's values
_FIRES: dict[str, Callable[[int], bool]] = {
    EXACTLY: lambda n: n != 1,
    AT_MOST: lambda n: n >= 2,
    AT_LEAST: lambda n: n == 0,
}
_OPS: dict[str, Callable[[int, int], bool]] = {
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
    "=": operator.eq,
    "!=": operator.ne,
}


def count_kind(b: Agg) -> str | None:
    """Which of the three ``b`` says, as the body of a constraint, or None."""
    if b.function not in ("", "#count") or b.sign not in (POS, NOT):
        return None
    sides = [(*b.left, True)] if b.left is not None else []  # `c op AGG`
    if b.right is not None:  # `AGG op c`
        sides.append((b.right[1], b.right[0], False))
    guards: list[tuple[int, str, bool]] = []  # (bound, op, the bound on the left)
    for c, op, left in sides:
        if not isinstance(c, Num) or op not in _OPS:
            return None
        guards.append((c.value, op, left))
    if not guards:
        return None

    def fires(n: int) -> bool:
        holds = all(_OPS[op](c, n) if left else _OPS[op](n, c) for c, op, left in guards)
        return holds if b.sign == POS else not holds

    # past the largest bound every comparison keeps its truth: the counts up to it decide
    top = max(2, max(c for c, _, _ in guards) + 1)
    for kind, want in _FIRES.items():
        if all(fires(n) == want(n) for n in range(top + 1)):
            return kind
    return None


def pin_aggregate(b: BodyLit, f: Key) -> tuple[Atom, tuple[BodyLit, ...], str] | None:
    """The atom of ``f`` that ``b`` counts, its element's conditions, and what ``b`` says of
    the count (:func:`count_kind`)."""
    if not isinstance(b, Agg) or len(b.elements) != 1:
        return None
    kind = count_kind(b)
    if kind is None:
        return None
    e = b.elements[0]
    lits: tuple[BodyLit, ...]
    if isinstance(e, CondLit):
        atom, lits = e.lit.atom, e.condition
        if e.lit.sign != POS:
            return None
    elif isinstance(e, AggElem) and b.function == "#count":
        found = [c for c in e.condition if isinstance(c, Lit) and key(c.atom) == f]
        if len(found) != 1 or found[0].sign != POS:
            return None
        atom = found[0].atom
        lits = tuple(c for c in e.condition if c is not found[0])
    else:
        return None
    return (atom, lits, kind) if key(atom) == f else None


def pairwise(r: Rule, f: Key, i: int) -> tuple[Atom, Cmp] | None:
    """``:- f(K,V,T), f(K,W,T), V != W.``: the first atom and the comparison, when ``r``'s body
    has two positive atoms of ``f`` (time argument ``i``) at one step that differ in one
    argument only, two variables that one comparison (``!=``, ``<`` or ``>``) tells apart."""
    lits = [b for b in r.body if isinstance(b, Lit) and key(b.atom) == f]
    cmps = [b for b in r.body if isinstance(b, Cmp)]
    if len(lits) != 2 or any(x.sign != POS for x in lits) or len(cmps) != 1:
        return None
    a, other = lits[0].atom, lits[1].atom
    if a.neg or other.neg or a.args[i] != other.args[i]:
        return None
    differ = [j for j, (x, y) in enumerate(zip(a.args, other.args, strict=True)) if x != y]
    if len(differ) != 1:
        return None
    v, w = a.args[differ[0]], other.args[differ[0]]
    c = cmps[0]
    if not (isinstance(v, Var) and isinstance(w, Var)) or v.is_wild or w.is_wild:
        return None
    if c.op not in ("!=", "<", ">") or {c.left, c.right} != {v, w}:
        return None
    if w in a.args:
        return None  # `f(K,V,T), f(K,K,T), V != K`: the second atom is no other value
    return a, c
