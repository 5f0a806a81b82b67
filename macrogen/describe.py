"""Schemas as text and as JSON (``macrogen parse``), literals in clingo syntax without time."""

from __future__ import annotations

from typing import Any

from macrogen.model import ActionSchema, Atom, Domain, Effect, Lit, LocalConstraint, Rule

__all__ = ["action_json", "action_text", "domain_json", "domain_text"]


def _effects(effects: tuple[Effect, ...]) -> list[str]:
    return [str(e) for e in effects]


def _atom_of(a: ActionSchema) -> Atom:
    from macrogen.model import Var

    return Atom(a.name, tuple(Var(p) for p in a.params))


def _untimed_rule(rule: Rule, domain: Domain, action: ActionSchema) -> str:
    """A registry or helper rule with the action atom back in and time arguments left out."""
    head = rule.head
    text_head = str(_strip_time(head, domain)) if isinstance(head, Atom) else ""
    body = [str(_atom_of(action))]
    for b in rule.body:
        body.append(str(Lit(_strip_time(b.atom, domain), b.sign)) if isinstance(b, Lit) else str(b))
    return f"{text_head} :- {', '.join(body)}."


def _strip_time(atom: Atom, domain: Domain) -> Atom:
    i = domain.time_index(atom.pred, len(atom.args))
    if i is None:
        return atom
    return Atom(atom.pred, atom.args[:i] + atom.args[i + 1 :], atom.neg)


def _constraint(c: LocalConstraint, domain: Domain, a: ActionSchema) -> dict[str, Any]:
    body = ", ".join([str(_atom_of(a)), *(str(b) for b in c.body)])
    return {
        "constraint": f":- {body}.",
        "helpers": [_untimed_rule(h, domain, a) for h in c.helpers],
        "location": str(c.location) if c.location else None,
    }


def action_json(a: ActionSchema, domain: Domain) -> dict[str, Any]:
    return {
        "name": a.name,
        "params": list(a.params),
        "static": [str(s) for s in a.static],
        "pre": [str(p) for p in a.pre],
        "pre_neg": [str(p) for p in a.pre_neg],
        "pre_other": [str(p) for p in a.pre_other],
        "add": _effects(a.add),
        "del": _effects(a.delete),
        "conditional": _effects(a.conditional),
        "constraints": [_constraint(c, domain, a) for c in a.constraints],
        "registry": [_untimed_rule(r, domain, a) for r in a.registry],
        "location": str(a.location) if a.location else None,
    }


def domain_json(domain: Domain) -> dict[str, Any]:
    return {
        "actions": [action_json(a, domain) for a in domain.actions],
        "fluents": [str(f) for f in domain.fluents],
        "statics": [str(s) for s in domain.statics],
        "auxiliaries": [str(x) for x in domain.auxiliaries],
        "horizon": domain.horizon,
    }


def action_text(a: ActionSchema, domain: Domain) -> str:
    data = action_json(a, domain)
    lines = [f"{a}    {data['location'] or ''}".rstrip()]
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
        + ", ".join(str(s) for s in domain.statics)
        + "\nauxiliaries  "
        + (", ".join(str(x) for x in domain.auxiliaries) or "-")
        + f"\nhorizon      {domain.horizon}"
    )
    return "\n\n".join(parts) + "\n"
