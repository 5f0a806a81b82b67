"""An action's choice rule: its parameters, static conditions and preconditions.

``{ a(X,Y,T) : c(X) } 1 :- s(Y), f(X,T), not g(Y,T), time(T).`` gives the schema ``a(X,Y)``
with static ``c(X), s(Y)``, precondition ``f(X)`` and negative precondition ``g(Y)``; its
effects and deletes are read by :mod:`macrogen.parse.effects`.
"""

from __future__ import annotations

from macrogen.errors import ClassificationError, SourceLocation
from macrogen.model import (
    POS,
    ActionSchema,
    Atom,
    BodyLit,
    Choice,
    Cmp,
    CondLit,
    Lit,
    Role,
    Rule,
    Var,
    plus,
    simplify,
)
from macrogen.parse.reading import Reading, Rul
from macrogen.parse.rules import head_text
from macrogen.timing import Key, key
from macrogen.walk import cmp_free, dedup, fresh_name, rule_vars


def choice_rules(rd: Reading, k: Key) -> list[tuple[Rul, CondLit]]:
    out = []
    for r in rd.rules:
        if isinstance(r.rule.head, Choice):
            for e in r.rule.head.elements:
                if key(e.lit.atom) == k:
                    out.append((r, e))
    return out


def action_schema(rd: Reading, k: Key) -> ActionSchema:
    """The schema of action ``k`` from its choice rule (effects not yet read)."""
    r, element = _the_choice(rd, k)
    assert isinstance(r.rule.head, Choice)
    head = element.lit.atom
    rd.set_role(r, Role.ACTION, k[0])
    params, eqs = _params(rd, head, r)
    body = (*element.condition, *r.rule.body)
    static: list[BodyLit] = list(eqs)
    pre: list[Atom] = []
    pre_neg: list[Atom] = []
    other: list[BodyLit] = []
    guard: list[BodyLit] = []
    for b in body:
        if rd.is_scaffolding(b):
            guard.append(b)
            continue
        kind = rd.literal_kind(b)
        if kind == "static":
            static.append(b)
        elif kind == "state" and isinstance(b, Lit):
            if rd.offset(b.atom) != 0:
                raise ClassificationError(
                    f"the precondition {b} of {head.pred} must read the state at T", r.location
                )
            (pre if b.sign == POS else pre_neg).append(rd.untime(b.atom))
        elif kind in ("state", "mixed"):
            other.append(b)
        else:
            raise _reads_the_step(rd, head, b, r)
    return ActionSchema(
        name=k[0],
        params=params,
        static=tuple(dedup(static)),
        pre=tuple(dedup(pre)),
        pre_neg=tuple(dedup(pre_neg)),
        location=r.location,
        pre_other=tuple(other),
        choice_upper=r.rule.head.upper,
        time_guard=tuple(guard),
    )


def inertia_choice(rule: Rule, positions: dict[Key, int]) -> Atom | None:
    """The atom of the step before that ``rule`` keeps, when ``rule`` is inertia written as
    a choice rule (``{ f(X,T) } :- f(X,T-1), ..``: the fluent kept or dropped freely); time
    arguments at ``positions``."""
    head = rule.head
    if not isinstance(head, Choice) or len(head.elements) != 1 or head.elements[0].condition:
        return None
    h = head.elements[0].lit.atom
    i = positions.get(key(h))
    if i is None:
        return None
    for b in rule.body:
        if not (isinstance(b, Lit) and b.sign == POS and key(b.atom) == key(h)):
            continue
        a = b.atom
        same = a.args[:i] + a.args[i + 1 :] == h.args[:i] + h.args[i + 1 :]
        if same and simplify(plus(a.args[i], 1)) == simplify(h.args[i]):
            return a
    return None


def inertia_error(rule: Rule, text: str, location: SourceLocation) -> ClassificationError:
    """The refusal of inertia written as a choice rule (see :func:`inertia_choice`)."""
    assert isinstance(rule.head, Choice)
    h = rule.head.elements[0].lit.atom
    return ClassificationError(
        f"inertia written as a choice rule ({' '.join(text.split())}) is not read: the "
        f"choice may drop {h.pred}/{len(h.args)} in any step, and macrogen does not show that "
        "the effects and constraints pin it; write the frame axiom as a rule that keeps it "
        "unless an action changes it",
        location,
    )


def _the_choice(rd: Reading, k: Key) -> tuple[Rul, CondLit]:
    """The one choice rule of action ``k`` and its element, when it is one the parser reads
    (one atom chosen at the step of the state it reads)."""
    choices = choice_rules(rd, k)
    if not choices:
        raise ClassificationError(
            f"%@action {k[0]}/{k[1]}: no choice rule chooses it (an action is chosen by "
            f"'{{ {k[0]}(..,T) }} :- ...')",
            rd.declared_at.get(k) or rd.first_location(),
        )
    if len(choices) > 1:
        raise ClassificationError(
            f"the action {k[0]}/{k[1]} is chosen by more than one choice rule (first at "
            f"{choices[0][0].location}): write one choice rule per action",
            choices[1][0].location,
        )
    r, element = choices[0]
    head = element.lit.atom
    if rd.offset(head) != 0:
        if inertia_choice(r.rule, rd.tm.positions) is not None:
            raise inertia_error(r.rule, rd.parsed.statements[r.index].text, r.location)
        raise ClassificationError(
            f"the action {head} is chosen at another step than the state its choice rule "
            "reads: macrogen reads an action at T from the state at T, with its effects "
            "at T+1",
            r.location,
        )
    assert isinstance(r.rule.head, Choice)
    if len(r.rule.head.elements) > 1:
        raise ClassificationError(
            f"the choice rule of {k[0]} chooses several atoms ({head_text(r.rule)}): "
            "write one choice rule per action, and a constraint for how many may occur",
            r.location,
        )
    return r, element


def _params(rd: Reading, head: Atom, r: Rul) -> tuple[tuple[str, ...], list[Cmp]]:
    """Parameter names from the choice head: its variables, fresh names for other terms."""
    args = rd.untime(head).args
    names: list[str] = []
    eqs: list[Cmp] = []
    taken = rule_vars(r.rule)
    for i, a in enumerate(args):
        if isinstance(a, Var) and not a.is_wild and a.name not in names:
            names.append(a.name)
        else:
            fresh = fresh_name(f"P{i + 1}", taken | set(names), plain=True)
            names.append(fresh)
            if not (isinstance(a, Var) and a.is_wild):
                eqs.append(Cmp("=", Var(fresh), a))
    return tuple(names), eqs


def _reads_the_step(rd: Reading, head: Atom, b: BodyLit, r: Rul) -> ClassificationError:
    """The refusal of a choice rule that reads what an action of its step derives: named at
    the rule that derives it when that is an effect written at its action's own step."""
    for a, _ in cmp_free(b):
        for other in rd.rules:
            oh = other.rule.head
            if isinstance(oh, Atom) and key(oh) == key(a) and rd.action_lits(other.rule):
                act = rd.action_lits(other.rule)[0].atom
                if rd.offset(oh) == rd.offset(act):
                    return ClassificationError(
                        f"this rule makes {oh.pred}/{len(oh.args)} true at the step of "
                        f"{act.pred} itself, and the choice rule of {head.pred} at "
                        f"{r.location} reads it at that step: an effect holds at the next "
                        "step (the samestep dialect reads such effects under one action per "
                        "step)",
                        other.location,
                    )
    return ClassificationError(
        f"the choice rule of {head.pred} reads {b}, which depends on actions of "
        "the same step: write it as a constraint",
        r.location,
    )
