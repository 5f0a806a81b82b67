"""One section per macro, after the base text.

In: the :class:`~.target.Target` and the :class:`~.deletes.Deletes`. Out: for each macro, a
comment with its sequence, bindings and pre/add/del, its ``%@macro`` directive (how a macro
step expands), then its rules in the encoding's convention: the choice rule, the effects,
the deletes' rules, the counterparts of the steps' registry rules, the composition's own
rules, the constraints, and (when the base lets actions share a step) a constraint that the
macro takes its step alone.
"""

from __future__ import annotations

from collections.abc import Sequence

from macrogen.emit.deletes import Deletes
from macrogen.emit.target import T1, Section, T, Target
from macrogen.model import (
    NOT,
    Agg,
    AggElem,
    Atom,
    Choice,
    CondLit,
    Lit,
    MacroSchema,
    Num,
    Rule,
    Sym,
    Var,
)
from macrogen.walk import fresh_name

__all__ = ["write_sections"]

_ALONE = "Y"  # the variables of the count of a step's actions (none of the macro's own)


def write_sections(target: Target, deletes: Deletes) -> str:
    show = _shown_actions(target)
    return "".join(_section(target, deletes, sec, show) for sec in target.macros)


def _shown_actions(target: Target) -> bool:
    for s in target.d.statements:
        if s.role == "show":
            for a in target.d.actions:
                if f"{a.name}/{a.arity + 1}" in s.text.replace(" ", ""):
                    return True
    return False


def _section(target: Target, deletes: Deletes, sec: Section, show: bool) -> str:
    m = sec.comp.macro
    lines = _comment(m)
    rules = _unique(_rules(target, deletes, sec))
    if target.multishot is None:
        lines.extend(target.text(r) for r in rules)
    else:
        lines.extend(target.parts([p for r in rules for p in target.placed(r)]))
    if show:
        lines.append(f"#show {m.name}/{len(m.schema.params) + 1}.")
    return "\n".join(lines) + "\n"


def _comment(m: MacroSchema) -> list[str]:
    """The section's opening comment and its ``%@macro`` directive."""
    a = m.schema
    lines = [
        "",
        f"% ---- macro {m.name} " + "-" * max(4, 80 - len(m.name) - 13),
        f"% sequence  {' ; '.join(str(s) for s in m.steps)}",
    ]
    for note in m.notes:
        lines.append(f"% binding   {note}")
    rows: list[tuple[str, Sequence[object]]] = [
        ("static", a.static),
        ("pre", a.pre),
        ("pre not", a.pre_neg),
        ("add", a.add),
        ("cond add", a.conditional),
        ("del", a.delete),
    ]
    for label, items in rows:
        if items:
            lines.append(f"% {label:<9} {'; '.join(str(x) for x in items)}")
    lines.append(f"%@macro {m.spec_text().removeprefix('macro ')}")
    return lines


def _rules(target: Target, deletes: Deletes, sec: Section) -> list[Rule]:
    a = sec.comp.macro.schema
    d = target.d
    choice_body = [
        *a.static,
        *target.scaffold(sec),
        *(Lit(d.timed(p, T)) for p in a.pre),
        *(Lit(d.timed(p, T), NOT) for p in a.pre_neg),
        *a.pre_other,
    ]
    rules = [Rule(Choice((CondLit(Lit(sec.atom)),)), tuple(choice_body))]
    for e in (*a.add, *a.conditional):
        head = d.timed(e.atom, T1)
        rules.append(Rule(head, (Lit(sec.atom), *(target.timed(c) for c in e.condition))))
    rules.extend(deletes.rules[sec.name])
    for r in a.registry:
        rules.append(Rule(r.head, (Lit(sec.atom), *r.body)))
    rules.extend(sec.comp.rules)
    for c in a.constraints:
        rules.append(Rule(None, (Lit(sec.atom), *(target.timed(b) for b in c.body))))
    if not d.one_action_per_step:
        rules.append(_alone(target, sec))
    return rules


def _alone(target: Target, sec: Section) -> Rule:
    """The macro takes its step alone. The base lets several actions share a step (a
    bound per agent, or none); a macro is its sequence only when nothing else happens
    between its steps: another agent's action beside it would skip the sequence's
    intermediate states, the constraints on them, and the constraints that relate two
    actions of a step (an edge collision)."""
    elements = []
    named = [(a.name, a.arity) for a in target.d.actions]
    named += [(m.name, len(m.comp.macro.schema.params)) for m in target.macros]
    taken = set(sec.atom.vars())
    for name, arity in named:
        vs = tuple(Var(fresh_name(f"{_ALONE}{j + 1}", taken)) for j in range(arity))
        elements.append(AggElem((Sym(name), *vs), (Lit(Atom(name, (*vs, T))),)))
    step = Agg("#count", tuple(elements), right=(">", Num(1)))
    return Rule(None, (Lit(sec.atom), step))


def _unique(rules: list[Rule]) -> list[Rule]:
    out: list[Rule] = []
    for r in rules:
        if r not in out:
            out.append(r)
    return out
