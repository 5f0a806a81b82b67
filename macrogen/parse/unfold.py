"""Effects written through an auxiliary of the step, read as effects of the actions.

The study writes a rotation's effect on the links beyond the rotated one as::

    affected(L,An,Ac,T) :- changeAngle(L1,L2,J,A,Ap,_,_,T), hasAngle(L,Ac,T), An = ..., L > L1.
    hasAngle(L,A,T+1) :- affected(L,A,_,T).

The second rule has no action in its body; put the first in place of ``affected(L,A,_,T)``
and it is a conditional effect of ``changeAngle``. :func:`unfold_effects` does that for every
rule that derives a fluent at ``T+1`` from such auxiliaries (each defined only by rules that
read one action), one rule per defining rule: the same atoms are derived, so nothing else
changes. The auxiliary's own rules stay (a frame rule may read them as deletes).
"""

from __future__ import annotations

from macrogen.model import POS, Atom, BodyLit, Cmp, Lit, Rule, Term, Var
from macrogen.parse.reading import TIME, Reading, Rul
from macrogen.timing import ACTION, Key, key
from macrogen.walk import fresh_name, rule_vars, subst_rule, subst_term

_MAX_RULES = 64  # an unfolding that grows past this is left alone (and refused later)


def unfold_effects(rd: Reading) -> None:
    """Replace, in ``rd.rules``, each effect through step auxiliaries by its unfoldings."""
    defs = _definitions(rd)
    out: list[Rul] = []
    for r in rd.rules:
        unfolded = _unfold(rd, r, defs)
        out.extend(unfolded if unfolded is not None else [r])
    rd.rules = out


def _definitions(rd: Reading) -> dict[Key, list[Rule]]:
    """The rules of each auxiliary of the action level whose every rule reads one action."""
    out: dict[Key, list[Rule]] = {}
    bad: set[Key] = set()
    for r in rd.rules:
        head = r.rule.head
        if not isinstance(head, Atom) or head.neg or not rd.is_timed(head):
            continue
        k = key(head)
        if rd.is_action(head) or rd.tm.levels.get(k) != ACTION:
            continue
        acts = rd.action_lits(r.rule)
        if len(acts) != 1 or rd.offset(acts[0].atom) != rd.offset(head):
            bad.add(k)
            continue
        out.setdefault(k, []).append(r.rule)
    return {k: v for k, v in out.items() if k not in bad}


def _unfold(rd: Reading, r: Rul, defs: dict[Key, list[Rule]]) -> list[Rul] | None:
    head = r.rule.head
    if not isinstance(head, Atom) or not rd.is_timed(head) or rd.offset(head) != 1:
        return None
    if rd.action_lits(r.rule):
        return None  # an effect of its own action
    rules = [r.rule]
    for _ in range(4):  # auxiliaries of auxiliaries, a few levels deep
        step: list[Rule] = []
        changed = False
        for rule in rules:
            lit = next((b for b in rule.body if _unfoldable(rd, b, defs)), None)
            if lit is None:
                step.append(rule)
                continue
            assert isinstance(lit, Lit)
            changed = True
            for d in defs[key(lit.atom)]:
                new = resolve(rule, lit, d)
                if new is not None:
                    step.append(new)
        rules = step
        if not changed or len(rules) > _MAX_RULES:
            break
    if rules == [r.rule] or not rules or len(rules) > _MAX_RULES:
        return None
    return [Rul(r.index, rule, r.location, r.timed) for rule in rules]


def _unfoldable(rd: Reading, b: BodyLit, defs: dict[Key, list[Rule]]) -> bool:
    return isinstance(b, Lit) and b.sign == POS and key(b.atom) in defs and rd.offset(b.atom) == 0


def resolve(rule: Rule, lit: Lit, definition: Rule) -> Rule | None:
    """``rule`` with ``lit`` replaced by the body of ``definition`` (its head unified with
    ``lit``): variables of the definition renamed apart, terms that differ as equalities."""
    taken = rule_vars(rule)
    ren = {
        v: fresh_name(v, taken | rule_vars(definition)) for v in rule_vars(definition) if v != TIME
    }
    d = subst_rule(definition, {k: Var(v) for k, v in ren.items()})
    assert isinstance(d.head, Atom)
    sub: dict[str, Term] = {}
    eqs: list[BodyLit] = []
    for want, have in zip(lit.atom.args, d.head.args, strict=True):
        want_t, have_t = subst_term(want, sub), subst_term(have, sub)
        if isinstance(want_t, Var) and want_t.is_wild:
            continue
        if want_t == have_t:
            continue
        if isinstance(have_t, Var) and not have_t.is_wild and have_t.name != TIME:
            sub[have_t.name] = want_t
        elif isinstance(want_t, Var) and not want_t.is_wild and want_t.name != TIME:
            sub[want_t.name] = have_t
        else:
            eqs.append(Cmp("=", want_t, have_t))
    body: list[BodyLit] = []
    for b in rule.body:
        if b is lit:
            body.extend(d.body)
            body.extend(eqs)
        else:
            body.append(b)
    return subst_rule(Rule(rule.head, tuple(body), rule.location), sub)
