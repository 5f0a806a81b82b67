"""Where each macro names itself in the base encoding's frame rules.

In: the :class:`~.target.Target` (the domain and its macros). Out: :class:`Deletes`: the
exceptions to add to each frame rule (``not m(.., X, ..)``, or ``not m__del_f(X.., T)`` with the
auxiliary's defining rule when the delete is conditional or binds what the macro does not), and
for a fluent deleted by strong negation the macro's ``-f(.., T+1)`` rules. The auxiliaries'
predicates are added to the target's :attr:`~.target.Target.new`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from macrogen.emit.target import T1, Section, T, Target
from macrogen.errors import CompositionError
from macrogen.model import (
    NOT,
    POS,
    WILD,
    Atom,
    BodyLit,
    Cmp,
    Effect,
    Lit,
    Rule,
    Statement,
    Term,
    Var,
)

__all__ = ["Deletes", "plan_deletes"]


@dataclass
class Deletes:
    """What the macros' deletes write: frame exceptions by statement index, rules by macro."""

    frame_extra: dict[int, list[BodyLit]] = field(default_factory=dict)
    rules: dict[str, list[Rule]] = field(default_factory=dict)


def plan_deletes(target: Target) -> Deletes:
    out = Deletes()
    for sec in target.macros:
        rules: list[Rule] = []
        for k, e in enumerate(sec.comp.macro.schema.delete):
            if e.via == "aux":
                continue  # the registry counterpart of the auxiliary names the macro
            pred, arity = e.atom.pred, len(e.atom.args)
            frames = _frames_of(target, pred, arity)
            if not frames:
                raise CompositionError(
                    f"macro '{sec.name}' deletes {e.atom}, but {pred}/{arity + 1} has no "
                    "frame rule to stop",
                    sec.comp.location,
                )
            if _strong_negation(frames, pred):
                rules.append(_strongneg_rule(target, sec, e))
                continue
            for i, s in frames:
                lit = _frame_literal(sec, e, s)
                if lit is None:
                    aux, defining = _delete_aux(target, sec, e, s, k)
                    rules.extend(r for r in defining if r not in rules)
                    lit = aux
                extra = out.frame_extra.setdefault(i, [])
                if lit not in extra:
                    extra.append(lit)
        out.rules[sec.name] = rules
    return out


def _frames_of(target: Target, pred: str, arity: int) -> list[tuple[int, Statement]]:
    return [
        (i, s)
        for i, s in enumerate(target.d.statements)
        if s.role == "frame"
        and s.fluent is not None
        and s.fluent.name == pred
        and s.fluent.arity == arity + 1
    ]


def _strong_negation(frames: list[tuple[int, Statement]], pred: str) -> bool:
    for _, s in frames:
        assert s.rule is not None
        for b in s.rule.body:
            if isinstance(b, Lit) and b.sign == NOT and b.atom.neg and b.atom.pred == pred:
                return True
    return False


def _frame_literal(sec: Section, e: Effect, frame: Statement) -> Lit | None:
    """``not m(.., X, ..)`` for an unconditional delete whose arguments are the macro's
    parameters or wildcards, ``None`` when the delete needs an auxiliary."""
    if e.condition:
        return None
    rule = frame.rule
    assert rule is not None and isinstance(rule.head, Atom)
    head_args = rule.head.args[:-1]
    params = sec.comp.macro.schema.params
    fill: dict[int, Term] = {}
    for arg, frame_arg in zip(e.atom.args, head_args, strict=True):
        if arg == WILD:
            continue
        if not isinstance(arg, Var) or arg.name not in params:
            return None
        pos = params.index(arg.name)
        if pos in fill and fill[pos] != frame_arg:
            return None
        fill[pos] = frame_arg
    return Lit(sec.pattern(fill), NOT)


def _delete_aux(
    target: Target, sec: Section, e: Effect, frame: Statement, k: int
) -> tuple[Lit, list[Rule]]:
    """``not m__del_f(X..,T)`` in the frame, and the rule saying when the macro deletes."""
    rule = frame.rule
    assert rule is not None and isinstance(rule.head, Atom)
    head_args = rule.head.args[:-1]
    name = f"{sec.name}__del_{e.atom.pred}"
    n = len(head_args)
    fresh = [Var(f"D{i + 1}_") for i in range(n)]
    args = tuple(fresh[i] if a == WILD else a for i, a in enumerate(e.atom.args))
    # only atoms that hold need stopping: the fluent itself binds what the delete leaves
    # open (a quantified delete's wildcards, a variable that differs from an added atom)
    body: list[BodyLit] = [Lit(sec.atom), Lit(target.d.timed(Atom(e.atom.pred, args), T))]
    # the condition may hold the atom already (``val(X) : val(X), not ..``): once is enough
    body.extend(b for c in e.condition if (b := target.timed(c)) not in body)
    defining = Rule(Atom(name, (*args, T)), tuple(body))
    target.new.add((name, len(args) + 1))
    return Lit(Atom(name, (*head_args, T)), NOT), [defining]


def _strongneg_rule(target: Target, sec: Section, e: Effect) -> Rule:
    args = tuple(Var(f"D{i + 1}_") if a == WILD else a for i, a in enumerate(e.atom.args))
    # unlike a frame exception, -f is not harmless where f does not hold (f and -f cannot
    # both be derived): guard by f only what the delete leaves open, as the base does
    body: list[BodyLit] = [Lit(sec.atom)]
    if _open_vars(Atom(e.atom.pred, args), e.condition, sec.comp.macro.schema.params):
        body.append(Lit(target.d.timed(Atom(e.atom.pred, args), T)))
    body.extend(target.timed(c) for c in e.condition)
    head = target.d.timed(Atom(e.atom.pred, args, neg=True), T1)
    return Rule(head, tuple(body))


def _open_vars(atom: Atom, condition: Sequence[BodyLit], params: Sequence[str]) -> set[str]:
    """Variables of ``atom`` that neither the macro's parameters nor a positive literal of
    ``condition`` binds."""
    bound = set(params)
    for c in condition:
        if isinstance(c, Lit) and c.sign == POS:
            bound.update(c.atom.vars())
        elif isinstance(c, Cmp) and c.op == "=" and isinstance(c.left, Var):
            bound.add(c.left.name)
    return set(atom.vars()) - bound
