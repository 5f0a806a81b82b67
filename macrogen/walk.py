"""Walks over the data model: the atoms of a rule, its variables, substitution, fresh names.

One place for what every stage needs when it rewrites rules, so that they agree (choice heads
included everywhere):

>>> from macrogen.model import Atom, Lit, Rule, Var
>>> r = Rule(Atom("p", (Var("X"),)), (Lit(Atom("q", (Var("X"), Var("Y")))),))
>>> sorted(rule_vars(r))
['X', 'Y']
>>> str(rename_rule(r, {"X": "Z"}))
'p(Z) :- q(Z,Y).'
>>> fresh_name("X", {"X", "X_1"})
'X_2'
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Hashable, Iterable, Iterator, Mapping
from typing import TypeVar

from macrogen.model import (
    Agg,
    AggElem,
    Atom,
    BodyLit,
    Choice,
    Cmp,
    CondLit,
    Lit,
    Rule,
    Term,
    Var,
    map_rule,
    map_terms,
)

__all__ = [
    "atoms_of",
    "body_atoms",
    "dedup",
    "fresh_name",
    "lit_vars",
    "map_atoms",
    "rename_rule",
    "rename_term",
    "rule_vars",
    "subst_rule",
    "subst_term",
]

H = TypeVar("H", bound=Hashable)


def atoms_of(rule: Rule) -> Iterator[tuple[Atom, bool]]:
    """Every atom of a rule with whether it is in the head (choice elements are; their
    conditions are not)."""
    head = rule.head
    if isinstance(head, Atom):
        yield head, True
    elif isinstance(head, Choice):
        for e in head.elements:
            yield e.lit.atom, True
            for c in e.condition:
                if isinstance(c, Lit):
                    yield c.atom, False
    for b in rule.body:
        yield from body_atoms(b)


def body_atoms(b: BodyLit) -> Iterator[tuple[Atom, bool]]:
    """The atoms of a body literal (inside conditional literals and aggregates too)."""
    if isinstance(b, Lit):
        yield b.atom, False
    elif isinstance(b, CondLit):
        yield b.lit.atom, False
        for c in b.condition:
            if isinstance(c, Lit):
                yield c.atom, False
    elif isinstance(b, Agg):
        for e in b.elements:
            if isinstance(e, CondLit):
                yield from body_atoms(e)
            else:
                for c in e.condition:
                    if isinstance(c, Lit):
                        yield c.atom, False


def lit_vars(b: BodyLit | AggElem) -> set[str]:
    """Every variable of a body literal, the local ones of aggregates included."""
    if isinstance(b, Agg):
        return set(b.all_vars())
    return set(b.vars())


def rule_vars(rule: Rule) -> set[str]:
    """Every variable of ``rule``: head (choice elements and their conditions), body,
    aggregate elements, choice bounds."""
    out: set[str] = set()
    head = rule.head
    if isinstance(head, Atom):
        out.update(head.vars())
    elif isinstance(head, Choice):
        for e in head.elements:
            out.update(e.vars())
        for bound in (head.lower, head.upper):
            if bound is not None:
                out.update(_term_vars(bound))
    for b in rule.body:
        out.update(lit_vars(b))
    return out


def _term_vars(t: Term) -> set[str]:
    from macrogen.model import term_vars

    return set(term_vars(t))


def subst_term(t: Term, sub: Mapping[str, Term]) -> Term:
    """``t`` with the variables named in ``sub`` replaced."""
    if not sub:
        return t
    return map_terms(t, lambda x: sub.get(x.name) if isinstance(x, Var) else None)


def rename_term(t: Term, names: Mapping[str, str]) -> Term:
    return subst_term(t, {k: Var(v) for k, v in names.items()})


def subst_rule(rule: Rule, sub: Mapping[str, Term]) -> Rule:
    """``rule`` with the variables named in ``sub`` replaced everywhere (choice heads,
    conditions, aggregates and bounds included)."""
    if not sub:
        return rule
    return map_rule(rule, lambda t: subst_term(t, sub))


def rename_rule(rule: Rule, names: Mapping[str, str]) -> Rule:
    if not names:
        return rule
    return subst_rule(rule, {k: Var(v) for k, v in names.items()})


def fresh_name(
    base: str, taken: Iterable[str], *, plain: bool = False, sep: str = "_", start: int = 1
) -> str:
    """``base`` itself (when ``plain`` and free) or ``base_1``, ``base_2``, ...: the first
    name not in ``taken``. Numbering per base keeps one rule's names independent of others.
    ``sep`` and ``start`` give other spellings (the composer's ``X``, ``X2``, ``X3``, ...).

    >>> fresh_name("X", {"X"}, plain=True, sep="", start=2)
    'X2'
    """
    used = set(taken)
    if plain and base not in used:
        return base
    for k in itertools.count(start):
        name = f"{base}{sep}{k}"
        if name not in used:
            return name
    raise AssertionError("unreachable")


def dedup(items: Iterable[H]) -> list[H]:
    """``items`` without repetitions, in their first order."""
    return list(dict.fromkeys(items))


def cmp_free(b: BodyLit) -> Iterator[tuple[Atom, bool]]:
    """:func:`body_atoms`, empty for a comparison."""
    if isinstance(b, Cmp):
        return iter(())
    return body_atoms(b)


def map_atoms(rule: Rule, fn: Callable[[Atom], Atom]) -> Rule:
    """``rule`` with ``fn`` applied to every atom: the head (choice elements and their
    conditions too), body literals, conditional literals, aggregate elements."""

    def lit(x: Lit | Cmp) -> Lit | Cmp:
        return Lit(fn(x.atom), x.sign) if isinstance(x, Lit) else x

    def cond(c: CondLit) -> CondLit:
        return CondLit(Lit(fn(c.lit.atom), c.lit.sign), tuple(map(lit, c.condition)))

    def body(b: BodyLit) -> BodyLit:
        if isinstance(b, Lit | Cmp):
            return lit(b)
        if isinstance(b, CondLit):
            return cond(b)
        elements = tuple(
            cond(e) if isinstance(e, CondLit) else AggElem(e.terms, tuple(map(lit, e.condition)))
            for e in b.elements
        )
        return Agg(b.function, elements, b.left, b.right, b.sign)

    head = rule.head
    if isinstance(head, Atom):
        head = fn(head)
    elif isinstance(head, Choice):
        head = Choice(tuple(map(cond, head.elements)), head.lower, head.upper)
    return Rule(head, tuple(map(body, rule.body)), rule.location)
