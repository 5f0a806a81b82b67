"""Write a PDDL domain with composed macros added (or alone), by the composer's formulas.

A macro's schema goes back to a PDDL action literal for literal: its parameters typed by their
unary type conditions, its preconditions (static conditions, fluents true and false,
``=``/``!=``) a conjunction, its effects add and delete effects, ``when`` for a conditional
one, ``forall`` for an effect's own variables. What PDDL cannot say is refused with the
reason: a composition that needed rules of its own (the state between two steps, read by a
later step's conditional effect or constraint), a constant that is not the domain's.
"""

from __future__ import annotations

from collections.abc import Sequence

from pddl.action import Action
from pddl.core import Domain as PddlDomain
from pddl.formatter import domain_to_string
from pddl.logic.base import And, Formula, Not
from pddl.logic.effects import Forall, When
from pddl.logic.predicates import EqualTo, Predicate
from pddl.logic.terms import Constant, Variable
from pddl.requirements import Requirements

from macrogen.compose import Composition
from macrogen.errors import CompositionError
from macrogen.model import NOT, POS, ActionSchema, Atom, BodyLit, Cmp, Effect, Lit, Sym, Term, Var
from macrogen.pddl.aspnames import names_comment
from macrogen.pddl.reader import PddlSource

__all__ = ["macro_domain_text", "schema_action", "schemas_domain_text"]


class _Writer:
    def __init__(self, source: PddlSource, macro: str) -> None:
        self.source = source
        self.macro = macro
        self.types = {str(t).replace("-", "_"): str(t) for t in source.pddl.types}
        self.constants = {str(c.name).replace("-", "_"): c for c in source.pddl.constants}
        self.used: set[Requirements] = set()

    def refuse(self, why: str) -> CompositionError:
        return CompositionError(f"macro '{self.macro}' cannot be written in PDDL: {why}")

    def pname(self, name: str) -> str:
        return self.source.names.get(name, name.replace("_", "-"))

    def var(self, name: str, types: dict[str, list[str]]) -> Variable:
        tags = [self.types[t] for t in types.get(name, [])]
        return Variable(name[:1].lower() + name[1:], tags or None)

    def term(self, t: Term) -> Variable | Constant:
        if isinstance(t, Var):
            if t.is_wild:
                raise self.refuse("an effect on every value '_' has no type to range over")
            return Variable(t.name[:1].lower() + t.name[1:])
        if isinstance(t, Sym) and t.name in self.constants:
            return self.constants[t.name]
        raise self.refuse(f"the term '{t}' is not a variable or a constant of the domain")

    def atom(self, a: Atom) -> Predicate:
        return Predicate(self.pname(a.pred), *(self.term(x) for x in a.args))

    def constant_typed(self, b: BodyLit) -> bool:
        """``b`` is a type condition on a constant (a step bound to ``home``: ``place(home)``)
        that the constant's declared type meets; one it does not meet is refused."""
        if not (isinstance(b, Lit) and b.atom.pred in self.types and len(b.atom.args) == 1):
            return False
        (c,) = b.atom.args
        if not isinstance(c, Sym) or c.name not in self.constants:
            return False
        tags = [str(t).replace("-", "_") for t in self.constants[c.name].type_tags] or ["object"]
        if b.sign == POS and any(b.atom.pred in self.ancestors(t) for t in tags):
            return True
        raise self.refuse(f"the constant {c.name} is not of the type {b.atom.pred}")

    def lit(self, b: BodyLit) -> Formula:
        if isinstance(b, Lit) and b.sign in (POS, NOT) and not b.atom.neg:
            p = self.atom(b.atom)
            if b.sign == NOT:
                self.used.add(Requirements.NEG_PRECONDITION)
                return Not(p)
            return p
        if isinstance(b, Cmp) and b.op in ("=", "!="):
            self.used.add(Requirements.EQUALITY)
            eq = EqualTo(self.term(b.left), self.term(b.right))
            return eq if b.op == "=" else Not(eq)
        raise self.refuse(f"the condition '{b}' is not a PDDL literal")

    def ancestors(self, t: str) -> set[str]:
        out: set[str] = set()
        parents = {k.replace("-", "_"): v for k, v in self.source.pddl.types.items()}
        while t in parents and parents[t] is not None and t not in out:
            out.add(t)
            t = str(parents[t]).replace("-", "_")
        return out | {t}

    def most_specific(self, var: str, types: list[str]) -> str:
        """The type of a parameter that several steps type: the one below all the others."""
        for t in types:
            if all(u in self.ancestors(t) for u in types):
                return t
        raise self.refuse(f"its parameter {var} has unrelated types ({', '.join(types)})")

    def is_type(self, b: BodyLit) -> bool:
        return (
            isinstance(b, Lit)
            and b.sign == POS
            and b.atom.pred in self.types
            and len(b.atom.args) == 1
            and isinstance(b.atom.args[0], Var)
        )

    def effect(self, e: Effect, delete: bool, params: set[str]) -> Formula:
        body: Formula = self.atom(e.atom)
        if delete:
            body = Not(body)
        local = [v for v in dict.fromkeys([*e.atom.vars(), *_cond_vars(e)]) if v not in params]
        types: dict[str, list[str]] = {}
        cond: list[Formula] = []
        for c in e.condition:
            if self.is_type(c) and isinstance(c, Lit):
                v = c.atom.args[0]
                assert isinstance(v, Var)
                if v.name in local:
                    types.setdefault(v.name, []).append(c.atom.pred)
                    continue
            if not self.constant_typed(c):
                cond.append(self.lit(c))
        if cond:
            self.used.add(Requirements.CONDITIONAL_EFFECTS)
            body = When(cond[0] if len(cond) == 1 else And(*cond), body)
        if local:
            self.used.add(Requirements.CONDITIONAL_EFFECTS)
            body = Forall(body, [self.var(v, types) for v in local])
        return body

    def action(self, s: ActionSchema, name: str) -> Action:
        if s.pre_other or s.constraints or s.registry:
            raise self.refuse(
                "it reads the state in a way PDDL preconditions cannot say "
                "(an aggregate, a local constraint or an auxiliary)"
            )
        seen: dict[str, list[str]] = {}
        pre: list[Formula] = []
        for b in s.static:
            if self.is_type(b) and isinstance(b, Lit):
                v = b.atom.args[0]
                assert isinstance(v, Var)
                if v.name in s.params:
                    seen.setdefault(v.name, []).append(b.atom.pred)
                    continue
            if not self.constant_typed(b):
                pre.append(self.lit(b))
        types = {v: [self.most_specific(v, ts)] for v, ts in seen.items()}
        pre.extend(self.atom(a) for a in s.pre)
        if s.pre_neg:
            self.used.add(Requirements.NEG_PRECONDITION)
        pre.extend(Not(self.atom(a)) for a in s.pre_neg)
        params = set(s.params)
        eff = [self.effect(e, False, params) for e in (*s.add, *s.conditional)]
        eff += [self.effect(e, True, params) for e in s.delete]
        return Action(
            name,
            [self.var(p, types) for p in s.params],
            precondition=_conj(pre),
            effect=_conj(eff),
        )


def _cond_vars(e: Effect) -> list[str]:
    out: list[str] = []
    for c in e.condition:
        if isinstance(c, Lit | Cmp):
            out.extend(c.vars())
    return out


def _conj(parts: Sequence[Formula]) -> Formula | None:
    if not parts:
        return None
    return parts[0] if len(parts) == 1 else And(*parts)


def schema_action(source: PddlSource, schema: ActionSchema) -> tuple[Action, set[Requirements]]:
    """``schema`` as a PDDL action, and the requirements it uses."""
    w = _Writer(source, schema.name)
    return w.action(schema, w.pname(schema.name)), w.used


def macro_domain_text(
    source: PddlSource, compositions: Sequence[Composition], *, only_macros: bool = False
) -> str:
    """The PDDL domain of ``source`` with the macros of ``compositions`` added (or alone)."""
    actions: list[Action] = [] if only_macros else _ordered(source)
    requirements = set(source.pddl.requirements)
    for c in compositions:
        if c.rules or c.aux:
            raise CompositionError(
                f"macro '{c.macro.name}' cannot be written in PDDL: its composition needs "
                "rules of its own (the state between two of its steps, read by a later step), "
                "which a PDDL action cannot state",
                c.location,
            )
        action, used = schema_action(source, c.macro.schema)
        actions.append(action)
        requirements |= used
    return (
        _header(compositions)
        + names_comment(source.asp_names)
        + _text(source, requirements, actions)
    )


def schemas_domain_text(source: PddlSource, schemas: Sequence[ActionSchema]) -> str:
    """The PDDL domain of ``source`` with its actions written from ``schemas`` (the internal
    form back to PDDL: reading the text gives ``schemas`` again)."""
    requirements = set(source.pddl.requirements)
    actions = []
    for s in schemas:
        action, used = schema_action(source, s)
        actions.append(action)
        requirements |= used
    return names_comment(source.asp_names) + _text(source, requirements, actions)


def _text(source: PddlSource, requirements: set[Requirements], actions: list[Action]) -> str:
    d = source.pddl
    domain = PddlDomain(
        d.name,
        requirements=requirements,
        types=dict(d.types),
        constants=d.constants,
        predicates=d.predicates,
        actions=actions,
    )
    return domain_to_string(domain) + "\n"


def _ordered(source: PddlSource) -> list[Action]:
    internal = {pddl.lower(): mine for mine, pddl in source.names.items()}
    by_name = {internal.get(str(a.name).lower(), str(a.name)): a for a in source.pddl.actions}
    return [by_name[s.name] for s in source.domain.actions]


def _header(compositions: Sequence[Composition]) -> str:
    lines = ["; Macros composed by macrogen (macrogen compose):"]
    lines += [f";   {c.macro.spec_text()}" for c in compositions]
    return "\n".join(lines) + "\n"
