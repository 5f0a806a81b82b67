"""Lifted literals: when two argument lists meet, and a schema with its variables replaced.

In: terms, atoms and action schemas of the data model. Out: the equalities under which two
literals of one fluent are the same atom (:func:`meet`), the disequality that keeps them apart
(:func:`differ`), and substituted copies (:func:`rename_schema`). Substitution is
:mod:`macrogen.walk`'s, so that the composer renames exactly as every other stage does.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from typing import TypeVar

from macrogen.model import (
    POS,
    WILD,
    ActionSchema,
    Atom,
    BodyLit,
    Cmp,
    Effect,
    Fn,
    Lit,
    LocalConstraint,
    Num,
    Rule,
    Str,
    Sym,
    Term,
    Var,
)
from macrogen.walk import lit_vars, rule_vars, subst_rule, subst_term

TIME = Var("T")  # the time step of every rule the composer writes

X = TypeVar("X")


def add_new(target: list[X], items: Iterable[X]) -> None:
    """Append the items not yet in ``target``, in order, each once (by equality: locations
    do not count)."""
    for x in items:
        if x not in target:
            target.append(x)


def ground(t: Term) -> bool:
    return isinstance(t, Num | Sym | Str) or (isinstance(t, Fn) and all(ground(a) for a in t.args))


def meet(a: Sequence[Term], b: Sequence[Term]) -> list[tuple[Term, Term]] | None:
    """Equalities under which argument lists ``a`` and ``b`` are equal (wildcards match all);
    ``[]`` when they are identical, ``None`` when they never are."""
    eqs: list[tuple[Term, Term]] = []
    for x, y in zip(a, b, strict=True):
        if WILD in (x, y) or x == y:
            continue
        if ground(x) and ground(y):
            return None
        eqs.append((x, y))
    return eqs


def covers(effect: Atom, p: Atom) -> bool:
    """Every instance of ``p`` is one of ``effect``: where ``p`` has a wildcard, so has the
    effect (``on(_,_)`` covers ``on(_,B)``; ``on(B1,_)`` does not)."""
    return all(x != WILD or y == WILD for x, y in zip(p.args, effect.args, strict=True))


def differ(eqs: list[tuple[Term, Term]]) -> Cmp:
    """The condition that the equalities ``eqs`` do not all hold."""
    if len(eqs) == 1:
        return Cmp("!=", eqs[0][0], eqs[0][1])
    return Cmp("!=", Fn("", tuple(x for x, _ in eqs)), Fn("", tuple(y for _, y in eqs)))


def same_pred(a: Atom, b: Atom) -> bool:
    return a.pred == b.pred and len(a.args) == len(b.args) and a.neg == b.neg


def of_fluent(a: Atom, pred: str, arity: int) -> bool:
    """``a`` is an atom of ``pred/arity`` (strong negation aside)."""
    return a.pred == pred and len(a.args) == arity


def static_atoms(static: Sequence[BodyLit]) -> list[Atom]:
    return [s.atom for s in static if isinstance(s, Lit) and s.sign == POS]


def subst_atom(a: Atom, sub: Mapping[str, Term]) -> Atom:
    return Atom(a.pred, tuple(subst_term(x, sub) for x in a.args), a.neg)


def subst_lit(b: BodyLit, sub: Mapping[str, Term]) -> BodyLit:
    """One body literal substituted, by the walk over rules (aggregates and conditions too)."""
    return subst_rule(Rule(None, (b,)), sub).body[0]


def schema_vars(a: ActionSchema) -> set[str]:
    """Every variable of an action schema but time: parameters, conditions, effects and
    their conditions, local constraints and their helpers, registries."""
    out = set(a.params)
    for x in (*a.pre, *a.pre_neg):
        out.update(x.vars())
    for b in (*a.static, *a.pre_other):
        out.update(lit_vars(b))
    for e in (*a.add, *a.delete, *a.conditional):
        out.update(e.atom.vars())
        for cond in e.condition:
            out.update(lit_vars(cond))
    for c in a.constraints:
        for b in c.body:
            out.update(lit_vars(b))
        for h in c.helpers:
            out.update(rule_vars(h))
    for r in a.registry:
        out.update(rule_vars(r))
    out.discard(TIME.name)
    return out


def rename_schema(a: ActionSchema, sub: Mapping[str, Term]) -> ActionSchema:
    """``a`` with ``sub`` applied to its conditions, effects, constraints and registries (the
    choice rule's own bound and time guard stay as the encoding wrote them)."""

    def eff(e: Effect) -> Effect:
        return replace(
            e,
            atom=subst_atom(e.atom, sub),
            condition=tuple(subst_lit(c, sub) for c in e.condition),
        )

    return replace(
        a,
        static=tuple(subst_lit(b, sub) for b in a.static),
        pre=tuple(subst_atom(x, sub) for x in a.pre),
        pre_neg=tuple(subst_atom(x, sub) for x in a.pre_neg),
        pre_other=tuple(subst_lit(b, sub) for b in a.pre_other),
        add=tuple(eff(e) for e in a.add),
        delete=tuple(eff(e) for e in a.delete),
        conditional=tuple(eff(e) for e in a.conditional),
        constraints=tuple(
            LocalConstraint(
                tuple(subst_lit(b, sub) for b in c.body),
                tuple(subst_rule(h, sub) for h in c.helpers),
                c.location,
            )
            for c in a.constraints
        ),
        registry=tuple(subst_rule(r, sub) for r in a.registry),
    )
