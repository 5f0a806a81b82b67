"""ASP action schemas in PDDL's fragment: parameters, literals, quantified conditional effects.

An action schema of an encoding becomes a :class:`LiftedAction`: its preconditions and the
conditions of its effects are PDDL literals over fluents and statics, and (in)equalities of
variables and constants. What PDDL cannot state directly, but what only reads statics, is
gathered per scope (the action, or one effect) into a :class:`Relation`, a new static whose
tuples clingo enumerates from the instance (:mod:`macrogen.pddl.grounding`): comparisons
(``J > J1``), arithmetic (``hasAngle(L,(A+A1-A2+360)\\360)`` reads a fresh variable ``B`` and
the relation ``B = (A+A1-A2+360)\\360``), negated statics with a wildcard. A wildcard in a
positive condition is a fresh variable (an extra parameter of the action, or one more
``forall`` variable of the effect); the variables of an effect that are not parameters are
its ``forall`` variables. What reads the state in another way is refused at its place.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

from macrogen.compose.terms import subst_atom, subst_lit
from macrogen.errors import InputError, SourceLocation
from macrogen.model import (
    NOT,
    POS,
    ActionSchema,
    Atom,
    BodyLit,
    Cmp,
    Domain,
    Effect,
    Fn,
    Lit,
    Num,
    Str,
    Sym,
    Term,
    Var,
)
from macrogen.walk import lit_vars

__all__ = ["LiftedAction", "LiftedEffect", "PLit", "Relation", "is_simple", "lift_action"]


@dataclass(frozen=True)
class PLit:
    """A PDDL literal: ``(pred args)``, negated unless ``positive``; ``pred`` ``=`` is
    equality. ``pred`` is the ASP name (or a relation's), the args variables or constants."""

    pred: str
    args: tuple[Term, ...]
    positive: bool = True

    def vars(self) -> list[str]:
        return [a.name for a in self.args if isinstance(a, Var)]


@dataclass(frozen=True)
class Relation:
    """A static of the export's own: ``name(variables)`` holds for the tuples of the clingo
    ``body`` (``conditions`` the constructs it stands for, ``binding`` the atoms that bind
    their variables; fluent atoms there are read in the relaxed reachable state)."""

    name: str
    variables: tuple[str, ...]
    conditions: tuple[BodyLit, ...]
    binding: tuple[Lit, ...]
    location: SourceLocation | None


@dataclass(frozen=True)
class LiftedEffect:
    variables: tuple[str, ...]  # forall
    condition: tuple[PLit, ...]  # when
    literal: PLit  # the add (positive) or delete (negative)


@dataclass(frozen=True)
class LiftedAction:
    name: str
    params: tuple[str, ...]  # the schema's parameters, then the fresh ones
    arity: int  # the schema's parameters: a plan step's arguments
    pre: tuple[PLit, ...]
    effects: tuple[LiftedEffect, ...]
    relations: tuple[Relation, ...]
    location: SourceLocation | None


def is_simple(t: Term, consts: frozenset[str]) -> bool:
    """``t`` is a PDDL variable or object: a variable, or a ground term that is no
    ``#const`` name (a ``#const`` is evaluated by clingo, so it goes to a relation)."""
    if isinstance(t, Var):
        return not t.is_wild
    if isinstance(t, Sym):
        return t.name not in consts
    if isinstance(t, Num | Str):
        return True
    if isinstance(t, Fn):
        return all(not isinstance(a, Var) and is_simple(a, consts) for a in t.args)
    return False


@dataclass
class _Scope:
    """The PDDL literals of one scope and what goes to its relation."""

    plain: list[PLit] = field(default_factory=list)
    complex: list[BodyLit] = field(default_factory=list)
    binding: list[Lit] = field(default_factory=list)  # positive atoms, fluents relaxed
    fresh: list[str] = field(default_factory=list)


class _Lifter:
    def __init__(self, domain: Domain, consts: frozenset[str], schema: ActionSchema) -> None:
        self.domain = domain
        self.consts = consts
        self.schema = schema
        self.where = schema.location
        self.taken = set(schema.params)
        for e in (*schema.add, *schema.delete, *schema.conditional):
            self.taken |= set(e.atom.vars())
        self.count = 0
        self.relations: list[Relation] = []

    def refuse(self, what: str, where: SourceLocation | None = None) -> InputError:
        return InputError(
            f"{what} has no PDDL form here (action {self.schema.name}; docs/pddl.md)",
            where or self.where,
        )

    def fresh(self) -> str:
        while True:
            self.count += 1
            name = f"V{self.count}"
            if name not in self.taken:
                self.taken.add(name)
                return name

    def fluent(self, a: Atom) -> bool:
        return self.domain.is_fluent(a)

    def args(self, a: Atom, scope: _Scope, allow_wild: bool) -> tuple[Term, ...] | None:
        """``a``'s arguments as PDDL terms (fresh variables for wildcards and computed
        terms, their equations to the scope's relation); None for a wildcard not allowed."""
        out: list[Term] = []
        for t in a.args:
            if isinstance(t, Var) and t.is_wild:
                if not allow_wild:
                    return None
                v = self.fresh()
                scope.fresh.append(v)
                out.append(Var(v))
            elif is_simple(t, self.consts):
                out.append(t)
            else:
                v = self.fresh()
                scope.fresh.append(v)
                scope.complex.append(Cmp("=", Var(v), t))
                out.append(Var(v))
        return tuple(out)

    def condition(self, b: BodyLit, scope: _Scope, where: SourceLocation | None) -> None:
        if isinstance(b, Cmp):
            simple = is_simple(b.left, self.consts) and is_simple(b.right, self.consts)
            if b.op in ("=", "!=") and simple:
                scope.plain.append(PLit("=", (b.left, b.right), b.op == "="))
            else:
                scope.complex.append(b)
            return
        if not isinstance(b, Lit) or b.sign not in (POS, NOT):
            raise self.refuse(f"the condition '{b}' (an aggregate or a double negation)", where)
        if b.atom.neg:
            raise self.refuse(f"the classically negated atom '{b.atom}'", where)
        fluent = self.fluent(b.atom)
        if b.sign == NOT and not fluent:
            args = self.args(b.atom, _Scope(), allow_wild=False)
            if args is None or args != b.atom.args:
                scope.complex.append(b)  # a negated static with a wildcard: a relation
            else:
                scope.plain.append(PLit(b.atom.pred, args, False))
            return
        args = self.args(b.atom, scope, allow_wild=b.sign == POS)
        if args is None:
            raise self.refuse(
                f"'{b}' (a negated fluent with a wildcard: a universal condition)", where
            )
        scope.plain.append(PLit(b.atom.pred, args, b.sign == POS))
        if b.sign == POS:
            scope.binding.append(Lit(Atom(b.atom.pred, args)))

    def relations_of(self, scope: _Scope, where: SourceLocation | None, kind: str) -> list[PLit]:
        """One relation per group of the scope's complex conditions that share variables
        (``J > J1`` and ``B = (A+1)\\4`` are two: their product would be far larger)."""
        out = []
        for group in _groups(scope.complex):
            names: list[str] = []
            for c in group:
                names.extend(v for v in c.vars() if v not in names)
            binding = tuple(b for b in scope.binding if set(b.vars()) & set(names))
            name = f"{self.schema.name}_{kind}{len(self.relations) + 1}"
            self.relations.append(Relation(name, tuple(names), tuple(group), binding, where))
            out.append(PLit(name, tuple(Var(v) for v in names)))
        return out


def _groups(conditions: Sequence[BodyLit]) -> list[list[BodyLit]]:
    """``conditions`` in groups connected by shared variables, in order."""
    groups: list[tuple[set[str], list[BodyLit]]] = []
    for c in conditions:
        vs = set(c.vars())
        joined = [g for g in groups if g[0] & vs]
        merged: tuple[set[str], list[BodyLit]] = (vs, [])
        for g in joined:
            merged[0].update(g[0])
            merged[1].extend(g[1])
            groups.remove(g)
        merged[1].append(c)
        groups.append(merged)
    return [sorted(g[1], key=conditions.index) for g in groups]


def lift_action(domain: Domain, consts: frozenset[str], schema: ActionSchema) -> LiftedAction:
    """``schema`` in PDDL's fragment, or :class:`InputError` at the place of what is not."""
    lf = _Lifter(domain, consts, schema)
    _refuse_state_readers(lf, schema)
    schema, own = _precondition_variables(lf, schema)
    for b in schema.static:
        if domain.time_var in set(b.vars()):
            raise InputError(
                f"the step condition '{b}' of {schema.name} has no PDDL form (a PDDL action "
                "may occur at any step)",
                schema.location,
            )
    top = _Scope(fresh=own)
    for b in schema.static:
        lf.condition(b, top, schema.location)
    for a in schema.pre:
        lf.condition(Lit(a), top, schema.location)
    for a in schema.pre_neg:
        lf.condition(Lit(a, NOT), top, schema.location)
    for b, where in _constraint_conditions(lf, schema):
        lf.condition(b, top, where)
    pre = [*top.plain, *lf.relations_of(top, schema.location, "pre")]
    effects = [
        _effect(lf, e, top, add)
        for e, add in (
            *((e, True) for e in (*schema.add, *schema.conditional)),
            *((e, False) for e in schema.delete),
        )
    ]
    return LiftedAction(
        schema.name,
        (*schema.params, *top.fresh),
        len(schema.params),
        tuple(_dedup(pre)),
        tuple(effects),
        tuple(lf.relations),
        schema.location,
    )


def _precondition_variables(lf: _Lifter, s: ActionSchema) -> tuple[ActionSchema, list[str]]:
    """The precondition's variables that are no parameters (``Y`` in ``{ right(X,T) } :-
    at(Y,T), X = Y+1``: some cell) renamed apart, as parameters of the export's own: PDDL has
    no other variables in a precondition, and the effects' rules have their own ``Y``."""
    body = [*s.static, *(Lit(a) for a in s.pre), *(Lit(a, NOT) for a in s.pre_neg)]
    seen: list[str] = []
    for b in body:
        seen.extend(v for v in sorted(lit_vars(b)) if v not in s.params and v not in seen)
    seen = [v for v in seen if v != lf.domain.time_var]
    if not seen:
        return s, []
    for b in body:
        lf.taken |= lit_vars(b)
    for e in (*s.add, *s.delete, *s.conditional):
        for c in e.condition:
            lf.taken |= lit_vars(c)
    names = {v: lf.fresh() for v in seen}
    sub: dict[str, Term] = {v: Var(n) for v, n in names.items()}
    renamed = replace(
        s,
        static=tuple(subst_lit(b, sub) for b in s.static),
        pre=tuple(subst_atom(a, sub) for a in s.pre),
        pre_neg=tuple(subst_atom(a, sub) for a in s.pre_neg),
    )
    return renamed, list(names.values())


def _refuse_state_readers(lf: _Lifter, s: ActionSchema) -> None:
    if s.pre_other:
        raise lf.refuse(f"the condition '{s.pre_other[0]}' (an aggregate or a conditional literal)")


def _constraint_conditions(
    lf: _Lifter, s: ActionSchema
) -> list[tuple[BodyLit, SourceLocation | None]]:
    """A local constraint ``:- a(X), l(X)`` on one literal over the action's parameters is
    the precondition ``not l(X)``; one over more literals, an auxiliary or another variable
    (a condition on every value) is refused."""
    out: list[tuple[BodyLit, SourceLocation | None]] = []
    for c in s.constraints:
        (b, *more) = c.body or (None,)
        ok = b is not None and not more and not c.helpers and isinstance(b, Lit | Cmp)
        if ok and isinstance(b, Lit):
            ok = b.sign in (POS, NOT) and not any(
                isinstance(t, Var) and t.is_wild for t in b.atom.args
            )
        if not ok or b is None or not set(b.vars()) <= set(s.params):
            raise lf.refuse(
                f"the local constraint '{c}' (a precondition over several literals, an "
                "auxiliary or a variable that is no parameter)",
                c.location,
            )
        if isinstance(b, Cmp):
            out.append((b.negated(), c.location))
        elif isinstance(b, Lit):
            out.append((Lit(b.atom, NOT if b.sign == POS else POS), c.location))
    return out


def _effect(lf: _Lifter, e: Effect, top: _Scope, add: bool) -> LiftedEffect:
    where = e.location or lf.where
    scope = _Scope(binding=list(top.binding))
    for c in e.condition:
        lf.condition(c, scope, where)
    args = lf.args(e.atom, scope, allow_wild=not add)
    assert args is not None  # an add has no wildcard (clingo would call the rule unsafe)
    if e.atom.neg:
        raise lf.refuse(f"the classically negated effect '{e.atom}'", where)
    condition = [*scope.plain, *lf.relations_of(scope, where, "eff")]
    params = set(lf.schema.params) | set(top.fresh)
    local: list[str] = []
    for p in (*condition, PLit(e.atom.pred, args)):
        local.extend(v for v in p.vars() if v not in params and v not in local)
    return LiftedEffect(tuple(local), tuple(_dedup(condition)), PLit(e.atom.pred, args, add))


def _dedup(items: Iterable[PLit]) -> list[PLit]:
    return list(dict.fromkeys(items))


def constants_of(actions: Sequence[LiftedAction]) -> list[Term]:
    """The ground terms the actions name (the domain's ``:constants``)."""
    out: dict[Term, None] = {}
    for a in actions:
        lits = [*a.pre]
        for e in a.effects:
            lits += [*e.condition, e.literal]
        for p in lits:
            for t in p.args:
                if not isinstance(t, Var):
                    out[t] = None
    return list(out)
