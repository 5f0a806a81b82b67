"""Rules of one action written in the action's own parameters.

An effect rule names its action with its own variables (``in_hand(L,T+1) :- take(L,_,_,_,_,T)``);
:func:`bind` renames the rule so that the action atom uses the schema's parameters (``L1``),
and keeps apart the rule's other variables that happen to share a parameter's name.
"""

from __future__ import annotations

from collections.abc import Iterable

from macrogen.errors import ClassificationError
from macrogen.model import ActionSchema, Atom, BodyLit, Cmp, Lit, Rule, Term, Var
from macrogen.parse.reading import TIME, Reading, Rul
from macrogen.walk import fresh_name, lit_vars, rename_rule, rename_term, rule_vars


def bind(rd: Reading, atom: Atom, schema: ActionSchema, rule: Rule) -> tuple[Rule, list[Cmp]]:
    """Rename ``rule`` so that ``atom`` (an occurrence of the action) uses its parameters;
    the equalities that an occurrence with repeated variables or terms implies."""
    args = rd.untime(atom).args
    subst: dict[str, str] = {}
    eqs: list[Cmp] = []
    pending: list[tuple[str, Term]] = []
    for p, a in zip(schema.params, args, strict=True):
        if isinstance(a, Var) and a.is_wild:
            continue
        if isinstance(a, Var):
            if a.name in subst:
                eqs.append(Cmp("=", Var(p), Var(subst[a.name])))
            else:
                subst[a.name] = p
        else:
            pending.append((p, a))
    names = rule_vars(rule)
    used = set(subst.values())
    # the action's own variables: its parameters and the choice rule's existential ones
    own = set(schema.params) | schema_vars(schema)
    for v in sorted(names - set(subst)):
        if v == TIME:
            continue
        if v in own:
            subst[v] = fresh_name(v, names | own | used)
            used.add(subst[v])
    renamed = rename_rule(rule, subst)
    for p, a in pending:
        eqs.append(Cmp("=", Var(p), rename_term(a, subst)))
    return renamed, eqs


def schema_vars(schema: ActionSchema) -> set[str]:
    """The variables of a schema's choice rule (preconditions and static conditions)."""
    out: set[str] = set()
    for a in (*schema.pre, *schema.pre_neg):
        out.update(a.vars())
    for b in (*schema.static, *schema.pre_other):
        out.update(lit_vars(b))
    return out


def condition(rd: Reading, body: Iterable[BodyLit], r: Rul) -> list[BodyLit]:
    """An effect's condition: the body without time scaffolding, atoms without time."""
    out: list[BodyLit] = []
    for b in body:
        if rd.is_scaffolding(b):
            continue
        if isinstance(b, Lit) and rd.is_timed(b.atom):
            if rd.offset(b.atom) != 0:
                what = "a constraint of the action" if r.rule.head is None else "an effect"
                raise ClassificationError(
                    f"{what} reads {b}, another step than the action's: an action's "
                    "conditions read the state at its own step; say what must hold after it "
                    "with its preconditions and effects, or in a constraint over the state "
                    "alone",
                    r.location,
                )
            out.append(Lit(rd.untime(b.atom), b.sign))
        else:
            out.append(b)  # statics, comparisons; aggregates keep their time arguments
    return out
