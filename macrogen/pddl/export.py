"""``macrogen export``: the PDDL domain (and problem) of an ASP encoding (docs/pddl.md).

The encoding is read by :func:`macrogen.parse.load_domain` (any dialect); the program must
be a sequential planning task (:mod:`.fragment`), each action in PDDL's fragment
(:mod:`.lifted`). The domain is untyped: the statics carry what the encoding's conditions say.
With an instance, clingo grounds the statics, the relations, the initial state and the goal
(:mod:`.grounding`) into the problem. :class:`Export` keeps the names both ways, which is how a
PDDL plan maps back to the encoding's actions (:mod:`.plans`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

from pddl.action import Action
from pddl.core import Domain as PddlDomain
from pddl.core import Problem
from pddl.formatter import domain_to_string, problem_to_string
from pddl.logic.base import And, Formula, Not
from pddl.logic.effects import Forall, When
from pddl.logic.predicates import EqualTo, Predicate
from pddl.logic.terms import Constant, Variable
from pddl.requirements import Requirements

from macrogen.model import Atom, Domain, Term, Var
from macrogen.pddl.aspnames import names_comment
from macrogen.pddl.fragment import check_fragment, const_names
from macrogen.pddl.grounding import Facts, ground_facts
from macrogen.pddl.lifted import LiftedAction, LiftedEffect, PLit, constants_of, lift_action
from macrogen.pddl.names import Namer, word

__all__ = ["Export", "export_encoding"]


@dataclass
class Export:
    """The PDDL texts of an encoding (and instance), and the names both ways."""

    domain: Domain
    actions: list[LiftedAction]
    domain_text: str
    problem_text: str | None = None
    preds: Namer = field(default_factory=Namer)
    objects: Namer = field(default_factory=Namer)

    def action_of(self, pddl_name: str) -> LiftedAction | None:
        key = self.preds.back.get(pddl_name.lower())
        if not (isinstance(key, tuple) and key[0] == "action"):
            return None
        return next(a for a in self.actions if a.name == key[1])

    def value_of(self, pddl_name: str) -> Term | None:
        v = self.objects.back.get(pddl_name.lower())
        return None if v is None else cast(Term, v)


class _Writer:
    def __init__(self, export: Export) -> None:
        self.x = export
        self.used: set[Requirements] = {Requirements.STRIPS}

    def pred(self, p: PLit) -> str:
        d = self.x.domain
        if d.is_fluent(Atom(p.pred, p.args)):
            return self.x.preds.name(("fluent", p.pred, len(p.args)), p.pred)
        if any(r.name == p.pred for a in self.x.actions for r in a.relations):
            return self.x.preds.name(("rel", p.pred), f"{p.pred}")
        return self.x.preds.name(("static", p.pred, len(p.args)), p.pred)

    def term(self, t: Term, names: Namer) -> Variable | Constant:
        if isinstance(t, Var):
            return Variable(names.name(t.name, t.name))
        return Constant(self.x.objects.value(t))

    def lit(self, p: PLit, names: Namer) -> Formula:
        if p.pred == "=":
            self.used.add(Requirements.EQUALITY)
            f: Formula = EqualTo(*(self.term(a, names) for a in p.args))
        else:
            f = Predicate(self.pred(p), *(self.term(a, names) for a in p.args))
        if p.positive:
            return f
        self.used.add(Requirements.NEG_PRECONDITION)
        return Not(f)

    def effect(self, e: LiftedEffect, names: Namer) -> Formula:
        lit = e.literal
        body: Formula = Predicate(self.pred(lit), *(self.term(a, names) for a in lit.args))
        if not lit.positive:
            body = Not(body)
        if e.condition:
            self.used.add(Requirements.CONDITIONAL_EFFECTS)
            body = When(_conj([self.lit(c, names) for c in e.condition]), body)
        if e.variables:
            self.used.add(Requirements.CONDITIONAL_EFFECTS)
            body = Forall(body, [Variable(names.name(v, v)) for v in e.variables])
        return body

    def action(self, a: LiftedAction) -> Action:
        names = Namer()
        params = [Variable(names.name(p, p)) for p in a.params]
        pre = [self.lit(p, names) for p in a.pre]
        effects = [self.effect(e, names) for e in a.effects]
        return Action(
            self.x.preds.name(("action", a.name), a.name),
            params,
            precondition=_conj(pre) if pre else And(),
            effect=_conj(effects) if effects else And(),
        )


def _conj(parts: Sequence[Formula]) -> Formula:
    return parts[0] if len(parts) == 1 else And(*parts)


def export_encoding(
    encoding: Sequence[str],
    instances: Sequence[str] = (),
    dialects: Sequence[str] | None = None,
) -> Export:
    """The PDDL domain of ``encoding`` (and the problem of ``instances``, one instance in
    one or several files); :class:`~macrogen.errors.InputError` at the place of what has
    no PDDL form."""
    from macrogen.parse import load_domain

    domain = load_domain(list(encoding), dialects)
    check_fragment(domain)
    consts = const_names(domain)
    actions = [lift_action(domain, consts, a) for a in domain.actions]
    x = Export(domain, actions, "")
    constants = constants_of(actions)
    for c in sorted(constants, key=_order):
        x.objects.value(c)
    for a in actions:
        x.preds.name(("action", a.name), a.name)
    w = _Writer(x)
    pddl_actions = [w.action(a) for a in actions]
    name = word(Path(encoding[0]).stem)
    facts = None
    if instances:
        from macrogen.plan.program import load_program

        program = load_program(list(encoding), list(instances), dialects)
        facts = ground_facts(domain, program, actions, consts, constants)
        if any(not positive for _, _, positive in facts.goals):
            w.used.add(Requirements.NEG_PRECONDITION)
    pd = PddlDomain(
        name,
        requirements=w.used,
        constants=[Constant(x.objects.value(c)) for c in constants],
        predicates=_predicates(x),
        actions=pddl_actions,
    )
    asp = {pddl: str(key[1]) for key, pddl in x.preds.forward.items() if isinstance(key, tuple)}
    x.domain_text = _header(encoding) + names_comment(asp) + domain_to_string(pd) + "\n"
    if facts is not None:
        x.problem_text = _header([*encoding, *instances]) + _problem(x, pd, facts, constants)
    return x


def _order(t: Term) -> tuple[str, str]:
    return (type(t).__name__, str(t))


def _predicates(x: Export) -> list[Predicate]:
    arity: dict[str, int] = {}
    for a in x.actions:
        lits = [*a.pre]
        for e in a.effects:
            lits += [*e.condition, e.literal]
        for p in lits:
            if p.pred != "=":
                arity[_Writer(x).pred(p)] = len(p.args)
    return [
        Predicate(n, *(Variable(f"x{i + 1}") for i in range(k))) for n, k in sorted(arity.items())
    ]


def _problem(x: Export, pd: PddlDomain, facts: Facts, constants: Sequence[Term]) -> str:
    goal_terms = {t for _, args, _ in facts.goals for t in args}
    objects = sorted((facts.objects | goal_terms) - set(constants), key=_order)
    names = [x.objects.value(o) for o in objects]  # named first: the names do not depend on
    # the order the facts are written in
    init: list[Formula] = []
    w = _Writer(x)
    for (pred, _k), tuples in sorted(facts.statics.items()):
        init += [_ground(x, w.pred(PLit(pred, t)), t) for t in sorted(tuples, key=_key)]
    for rel, tuples in sorted(facts.relations.items()):
        init += [_ground(x, w.pred(PLit(rel, t)), t) for t in sorted(tuples, key=_key)]
    for pred, t in sorted(facts.init, key=lambda f: (f[0], _key(f[1]))):
        init.append(_ground(x, w.pred(PLit(pred, t)), t))
    goals: list[Formula] = []
    for pred, t, positive in facts.goals:
        g = _ground(x, w.pred(PLit(pred, t)), t)
        goals.append(g if positive else Not(g))
    problem = Problem(
        f"{pd.name}-problem",
        domain=pd,
        objects=[Constant(n) for n in names],
        init=init,
        goal=_conj(goals) if goals else And(),
    )
    return problem_to_string(problem) + "\n"


def _key(t: tuple[Term, ...]) -> tuple[tuple[str, str], ...]:
    return tuple(_order(v) for v in t)


def _ground(x: Export, pred: str, args: tuple[Term, ...]) -> Predicate:
    return Predicate(pred, *(Constant(x.objects.value(a)) for a in args))


def _header(files: Sequence[str]) -> str:
    return f"; Exported by macrogen (macrogen export) from {' '.join(files)}.\n"
