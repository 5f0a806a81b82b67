"""Schemas as text and as JSON (``macrogen parse``), literals in clingo syntax without time.

>>> data = domain_json(load_domain(["encodings/base/saes.lp"]))      # doctest: +SKIP
>>> data["actions"][1]["del"]                                         # doctest: +SKIP
['free(G1)', 'free(G2)']

Every literal is written as clingo writes it, without its time argument and with the
variables of the action's head; a quantified delete has a wildcard (``in_centre(_)``). The
atoms inside aggregates and conditional literals are shown without their time argument too
when it is the action's step ``T``; any other time argument (``T+1``) stays.
"""

from __future__ import annotations

from typing import Any

from macrogen.cases import cases, shared_parts
from macrogen.model import (
    ActionSchema,
    Agg,
    AggElem,
    Atom,
    BodyLit,
    Cmp,
    CondLit,
    Domain,
    Effect,
    Lit,
    LocalConstraint,
    Role,
    Rule,
    Statement,
    Var,
)

__all__ = ["action_json", "action_text", "domain_json", "domain_text"]


def _atom_of(a: ActionSchema) -> Atom:
    return Atom(a.name, tuple(Var(p) for p in a.params))


def _strip_time(atom: Atom, domain: Domain) -> Atom:
    """``atom`` without its time argument, when it has one and it is the step ``T``."""
    i = domain.time_index(atom.pred, len(atom.args))
    if i is None or atom.args[i] != Var(domain.time_var):
        return atom
    return Atom(atom.pred, atom.args[:i] + atom.args[i + 1 :], atom.neg)


def _lit(x: Lit | Cmp, domain: Domain) -> Lit | Cmp:
    return Lit(_strip_time(x.atom, domain), x.sign) if isinstance(x, Lit) else x


def _inner(b: BodyLit, domain: Domain) -> BodyLit:
    """Aggregates and conditional literals keep their time arguments in the model; show
    them without (plain literals of schemas and conditions have none already)."""
    if isinstance(b, CondLit):
        lit = _lit(b.lit, domain)
        assert isinstance(lit, Lit)
        return CondLit(lit, tuple(_lit(c, domain) for c in b.condition))
    if isinstance(b, Agg):
        elements: list[AggElem | CondLit] = []
        for e in b.elements:
            if isinstance(e, CondLit):
                inner = _inner(e, domain)
                assert isinstance(inner, CondLit)
                elements.append(inner)
            else:
                elements.append(AggElem(e.terms, tuple(_lit(c, domain) for c in e.condition)))
        return Agg(b.function, tuple(elements), b.left, b.right, b.sign)
    return b


def _effect(e: Effect, domain: Domain) -> str:
    if not e.condition:
        return str(e.atom)
    return f"{e.atom} : {', '.join(str(_inner(c, domain)) for c in e.condition)}"


def _effects(effects: tuple[Effect, ...], domain: Domain) -> list[str]:
    return [_effect(e, domain) for e in effects]


def _body(b: BodyLit, domain: Domain) -> str:
    """A literal of a rule that keeps its time arguments (registries, helpers)."""
    if isinstance(b, Lit):
        return str(_lit(b, domain))
    return str(_inner(b, domain))


def _untimed_rule(rule: Rule, domain: Domain, action: Atom) -> str:
    """A registry or helper rule with the action atom back in and time arguments left out."""
    head = rule.head
    text_head = str(_strip_time(head, domain)) if isinstance(head, Atom) else ""
    body = [str(action), *(_body(b, domain) for b in rule.body)]
    return f"{text_head} :- {', '.join(body)}."


def _constraint(c: LocalConstraint, domain: Domain, a: Atom) -> dict[str, Any]:
    body = ", ".join([str(a), *(str(_inner(b, domain)) for b in c.body)])
    return {
        "constraint": f":- {body}.",
        "helpers": [_untimed_rule(h, domain, a) for h in c.helpers],
        "location": str(c.location) if c.location else None,
    }


def action_json(a: ActionSchema, domain: Domain, head: Atom | None = None) -> dict[str, Any]:
    """One action as ``macrogen parse --json`` writes it (docs/encoding-conventions.md);
    ``head`` is a case's (``occurs(move(X,Y))``), else the action's own atom. A generic
    action over reified terms has its ``cases`` too, each an action of its own."""
    atom = head or _atom_of(a)
    out = _schema_json(a, domain, atom)
    split = cases(a) if head is None else []
    if split:  # only generic actions have the key: other actions' JSON stays as it was
        out["cases"] = [
            {"case": str(c.head), **_schema_json(c.schema, domain, c.head)} for c in split
        ]
    return out


def _schema_json(a: ActionSchema, domain: Domain, atom: Atom) -> dict[str, Any]:
    return {
        "name": a.name,
        "params": list(a.params),
        "static": [str(s) for s in a.static],
        "pre": [str(p) for p in a.pre],
        "pre_neg": [str(p) for p in a.pre_neg],
        "pre_other": [str(_inner(p, domain)) for p in a.pre_other],
        "add": _effects(a.add, domain),
        "del": _effects(a.delete, domain),
        "conditional": _effects(a.conditional, domain),
        "constraints": [_constraint(c, domain, atom) for c in a.constraints],
        "registry": [_untimed_rule(r, domain, atom) for r in a.registry],
        "steps": [str(g) for g in a.time_guard],
        "location": str(a.location) if a.location else None,
    }


def _unusual_steps(a: ActionSchema, domain: Domain) -> list[str]:
    """The time guard of an action when it says more than ``time(T)`` and the horizon's
    bound (``T > 0``: the action never occurs at the first step)."""
    out = []
    for g in a.time_guard:
        if isinstance(g, Lit) and g.atom.pred == domain.time_pred and g.atom.args == (Var("T"),):
            continue
        if (
            isinstance(g, Cmp)
            and g.op == "<"
            and g.left == Var("T")
            and str(g.right) == str(domain.horizon)
        ):
            continue
        out.append(str(g))
    return out


def domain_json(domain: Domain) -> dict[str, Any]:
    return {
        "actions": [action_json(a, domain) for a in domain.actions],
        "fluents": [str(f) for f in domain.fluents],
        "statics": [str(s) for s in domain.statics],
        "auxiliaries": [str(x) for x in domain.auxiliaries],
        "horizon": domain.horizon,
        "convention": str(domain.convention or "internal"),
        "one_action_per_step": domain.one_action_per_step,
        "constraints": [
            {"constraint": " ".join(s.text.split()), "location": str(s.location)}
            for s in _global_constraints(domain)
        ],
    }


def _global_constraints(domain: Domain) -> list[Statement]:
    """The constraints of no single action: over the state, several steps or what the actions
    register (the planner applies them as written; a macro refuses what it cannot carry)."""
    return [s for s in domain.statements if s.role == Role.CONSTRAINT]


def action_text(a: ActionSchema, domain: Domain) -> str:
    """One action's table; a generic action over reified terms as one table per case."""
    split = cases(a)
    if not split:
        return _table(a, domain, _atom_of(a))
    tables = [_table(c.schema, domain, c.head) for c in split]
    generic = [str(_atom_of(a)), *(str(s) for s in a.static)]
    rest = "the parts that name no case" if shared_parts(a) else "nothing"
    tables.append(f"{generic[0]} of any other term ({', '.join(generic[1:])}): {rest}")
    return "\n\n".join(tables)


def _table(a: ActionSchema, domain: Domain, head: Atom) -> str:
    data = action_json(a, domain, head)
    lines = [f"{head}    {data['location'] or ''}".rstrip()]
    rows = [
        ("static", data["static"]),
        ("pre", data["pre"]),
        ("pre not", data["pre_neg"]),
        ("pre other", data["pre_other"]),
        ("add", data["add"]),
        ("del", data["del"]),
        ("cond add", data["conditional"]),
        ("constraint", [c["constraint"] for c in data["constraints"]]),
        ("registry", data["registry"]),
        ("steps", _unusual_steps(a, domain)),
    ]
    for label, items in rows:
        if not items:
            continue
        if label in ("constraint", "registry"):  # rules: one per line
            lines.extend(f"  {label if i == 0 else '':<10} {x}" for i, x in enumerate(items))
        else:
            lines.append(f"  {label:<10} {'; '.join(items)}")
    return "\n".join(lines)


def domain_text(domain: Domain) -> str:
    parts = [action_text(a, domain) for a in domain.actions]
    parts.append(
        "fluents      "
        + ", ".join(str(f) for f in domain.fluents)
        + "\nstatics      "
        + (", ".join(str(s) for s in domain.statics) or "-")
        + "\nauxiliaries  "
        + (", ".join(str(x) for x in domain.auxiliaries) or "-")
        + f"\nhorizon      {domain.horizon or '-'}"
        + f"\nconvention   {domain.convention or 'internal'}"
        + ("" if domain.one_action_per_step else "\nper step     several actions (a macro alone)")
        + "".join(
            f"\n{'constraints' if i == 0 else '':<12} {' '.join(s.text.split())}  ({s.location})"
            for i, s in enumerate(_global_constraints(domain))
        )
    )
    return "\n\n".join(parts) + "\n"
