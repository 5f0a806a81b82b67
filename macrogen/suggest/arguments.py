"""Argument types and symmetries of the actions: which arguments can hold one object, and
which orders of an action's arguments are the same transition.

In: the parsed :class:`~macrogen.model.Domain` (its statements' rules) and its action schemas.
Out: :func:`argument_types`, a small integer per action argument ``(action, index)``; and
:func:`action_symmetries`, the permutations of an action's arguments that leave it the same
action.
"""

from __future__ import annotations

import itertools
import math
from collections import defaultdict
from collections.abc import Iterable, Iterator, Mapping

from macrogen.asp import parse_sources
from macrogen.model import ActionSchema, Atom, BodyLit, Cmp, Domain, Role, Rule, Term, Var
from macrogen.suggest.partition import UnionFind
from macrogen.walk import atoms_of, subst_rule

__all__ = ["action_symmetries", "argument_types"]

Position = tuple[str, int, int]  # (predicate, arity, index of the argument)

# roles of the statements that the Domain keeps as text only (rules the model does not
# represent, such as pooled ones, and constraints across several steps): clingo's parser
# reads their rules from that text
_TEXT_ONLY = (Role.STATIC, Role.INITIAL, Role.GOAL, Role.CONSTRAINT)


def _rules(domain: Domain) -> Iterator[Rule]:
    """Every rule of the encoding, in its internal form."""
    text: list[str] = []
    for stm in domain.statements:
        if stm.rule is not None:
            yield stm.rule
            yield from stm.extra
        elif stm.role in _TEXT_ONLY:
            text.append(stm.internal_text)
    if text:
        for s in parse_sources([("<encoding>", "\n".join(text))]).statements:
            yield from [s.rule] if s.rule is not None else s.alternatives


def _action_positions(domain: Domain, action: ActionSchema) -> list[Position]:
    """The argument position of each parameter of ``action`` in its time-indexed atom."""
    arity = action.arity + 1
    t = domain.time_index(action.name, arity)
    t = action.arity if t is None else t
    return [(action.name, arity, j) for j in range(arity) if j != t]


def argument_types(domain: Domain) -> dict[tuple[str, int], int]:
    """The type of each action argument ``(action, index)``, as a small integer.

    Argument positions of predicates (``connected/2`` first, ``hasAngle/3`` second, ...) are
    joined whenever one rule has one variable at both; two action arguments have one type when
    their positions end up joined. Comparisons and arithmetic join nothing, so that link 1 and
    joint 1 stay apart in the articulated domain.
    """
    uf = UnionFind()
    for rule in _rules(domain):
        at: dict[str, list[Position]] = defaultdict(list)
        for atom, _ in atoms_of(rule):
            for j, arg in enumerate(atom.args):
                if isinstance(arg, Var) and not arg.is_wild:
                    at[arg.name].append((atom.pred, len(atom.args), j))
        for positions in at.values():
            for p in positions[1:]:
                uf.union(positions[0], p)
    roots: dict[Position, int] = {}
    out: dict[tuple[str, int], int] = {}
    for action in domain.actions:
        for i, pos in enumerate(_action_positions(domain, action)):
            out[(action.name, i)] = roots.setdefault(uf.find(pos), len(roots))
    return out


def _schema_key(action: ActionSchema, names: Mapping[str, Term]) -> frozenset[str]:
    """What ``action`` requires and does, with its parameters renamed by ``names``."""

    def text(head: Atom | None, body: Iterable[BodyLit]) -> str:
        rule = subst_rule(Rule(head, tuple(body)), names)
        return str(Rule(rule.head, tuple(_oriented(b) for b in rule.body)))

    items: set[str] = set()
    items.update("s " + text(None, (s,)) for s in action.static)
    items.update("p " + text(p, ()) for p in action.pre)
    items.update("n " + text(p, ()) for p in action.pre_neg)
    items.update("o " + text(None, (b,)) for b in action.pre_other)
    for tag, effects in (("a", action.add), ("d", action.delete), ("c", action.conditional)):
        items.update(f"{tag} " + text(e.atom, e.condition) for e in effects)
    for c in action.constraints:
        items.add("k " + text(None, c.body))
        items.update("h " + str(subst_rule(h, names)) for h in c.helpers)
    return frozenset(items)


_FLIPPED = {">": "<", ">=": "<="}


def _oriented(b: BodyLit) -> BodyLit:
    """A comparison written one way: ``X != Y`` and ``Y != X`` alike, ``>`` as ``<``."""
    if not isinstance(b, Cmp):
        return b
    if b.op in _FLIPPED:
        return Cmp(_FLIPPED[b.op], b.right, b.left)
    if b.op in ("=", "!=") and str(b.right) < str(b.left):
        return Cmp(b.op, b.right, b.left)
    return b


def action_symmetries(
    action: ActionSchema, types: dict[tuple[str, int], int] | None = None
) -> tuple[tuple[int, ...], ...]:
    """The permutations of ``action``'s arguments that leave it the same action.

    A permutation ``s`` is a symmetry when renaming parameter ``i`` to parameter ``s[i]``
    gives the same static conditions, preconditions, effects and constraints (registries
    aside); then ``a(v)`` and ``a(w)`` with ``w[i] = v[s[i]]`` are one transition. Only
    permutations within argument types are tried; the identity comes first.
    """
    n = action.arity
    identity = tuple(range(n))
    classes: dict[int, list[int]] = defaultdict(list)
    for i in range(n):
        classes[types.get((action.name, i), i) if types else 0].append(i)
    groups = [c for c in classes.values() if len(c) > 1]
    if not groups or math.prod(math.factorial(len(c)) for c in groups) > 5040:
        return (identity,)
    # names no encoding can use, so that they never meet an effect's own variables
    base = {p: Var(f"@{i}") for i, p in enumerate(action.params)}
    reference = _schema_key(action, base)
    found = [identity]
    for choice in itertools.product(*(itertools.permutations(c) for c in groups)):
        perm = list(identity)
        for cls, image in zip(groups, choice, strict=True):
            for src, dst in zip(cls, image, strict=True):
                perm[src] = dst
        if tuple(perm) == identity:
            continue
        names = {p: Var(f"@{perm[i]}") for i, p in enumerate(action.params)}
        if _schema_key(action, names) == reference:
            found.append(tuple(perm))
    return tuple(found)
