"""What one action does: the rules that read it.

A rule whose body holds the action atom (at its step ``T``) and no other action is the
action's: an effect when it derives a fluent at ``T+1`` (conditional when it also reads the
state), a strong-negation delete for ``-f(..,T+1)``, a registry or helper when it derives an
auxiliary at ``T``, a local constraint when it has no head. Deletes written in frame rules are
read by :mod:`macrogen.parse.deletes`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from macrogen.errors import ClassificationError
from macrogen.model import (
    NOT,
    POS,
    WILD,
    ActionSchema,
    Atom,
    BodyLit,
    Cmp,
    Effect,
    Lit,
    LocalConstraint,
    Role,
    Rule,
    Var,
    Via,
    term_vars,
)
from macrogen.parse.binding import bind, condition
from macrogen.parse.deletes import frame_deletes, quantified
from macrogen.parse.frames import Frame
from macrogen.parse.reading import Reading, Rul
from macrogen.timing import ACTION, Key, key
from macrogen.walk import cmp_free, dedup


@dataclass
class _Found:
    pre: list[Atom] = field(default_factory=list)
    pre_neg: list[Atom] = field(default_factory=list)
    add: list[Effect] = field(default_factory=list)
    delete: list[Effect] = field(default_factory=list)
    conditional: list[Effect] = field(default_factory=list)
    registry: list[Rule] = field(default_factory=list)
    constraints: list[LocalConstraint] = field(default_factory=list)


def with_effects(rd: Reading, schema: ActionSchema, k: Key, frames: list[Frame]) -> ActionSchema:
    """``schema`` with the effects, deletes, registries and local constraints of action ``k``."""
    found = _Found()
    before = len(rd.problems.found)
    for r in rd.rules:
        if rd.roles.get(r.index) in (Role.ACTION, Role.FRAME):
            continue
        acts = [a for a in rd.action_lits(r.rule) if key(a.atom) == k]
        if not acts:
            continue
        others = [a for a in rd.action_lits(r.rule) if a not in acts]
        if len(acts) > 1 or others:
            if r.rule.head is None:
                continue  # a constraint between actions: global
            read = ", ".join(str(a) for a in rd.action_lits(r.rule))  # as written
            rd.problems.note(
                ClassificationError(
                    f"this rule reads several actions at once ({read}): an effect or "
                    "auxiliary belongs to one action",
                    r.location,
                )
            )
            continue
        if any(rd.offset(a.atom) != 0 for a in acts):
            continue  # reads the action at another step: a global rule
        with rd.problems.each():  # every rule of the action that cannot be read, at once
            _read_rule(rd, schema, k, r, acts[0].atom, found)
    if len(rd.problems.found) > before:
        return schema  # its rules' problems are noted; its frames would only echo them
    for f in frames:
        found.delete.extend(frame_deletes(rd, schema, k, f))
    constraints, registry = _attach_helpers(rd, found.constraints, found.registry)
    return replace(
        schema,
        pre=tuple(dedup((*schema.pre, *found.pre))),
        pre_neg=tuple(dedup((*schema.pre_neg, *found.pre_neg))),
        add=tuple(found.add),
        delete=tuple(dedup(found.delete)),
        conditional=tuple(found.conditional),
        constraints=tuple(constraints),
        registry=tuple(registry),
    )


def _read_rule(
    rd: Reading, schema: ActionSchema, k: Key, r: Rul, atom: Atom, found: _Found
) -> None:
    rule, eqs = bind(rd, atom, schema, r.rule)
    body = [b for b in rule.body if not (isinstance(b, Lit) and b.sign == POS and key(b.atom) == k)]
    head = rule.head
    if head is None:
        cond = tuple(eqs) + tuple(condition(rd, body, r))
        pre = _as_precondition(rd, schema, cond)
        if pre is not None:
            rd.set_role(r, Role.PRECONDITION, k[0])
            (found.pre if pre.sign == NOT else found.pre_neg).append(pre.atom)
            return
        rd.set_role(r, Role.LOCAL, k[0])
        found.constraints.append(LocalConstraint(cond, (), r.location))
        return
    if not isinstance(head, Atom):
        raise ClassificationError("an effect must have a single atom as head", r.location)
    hk = key(head)
    off = rd.offset(head)
    if (
        hk not in rd.fluents
        and not head.neg
        and off == 1
        and rd.tm.levels.get(hk) != ACTION
        and not rd.is_read(hk)
    ):
        rd.set_role(r, Role.UNUSED, k[0])  # the study's has_angle: derived, never read
        return
    if hk in rd.fluents or (head.neg and rd.is_timed(head) and off == 1):
        _effect(rd, schema, k, r, head, body, eqs, found)
        return
    if rd.is_timed(head):
        if off is None:
            raise ClassificationError(
                f"cannot read the time step of {head} in a rule of {k[0]}", r.location
            )
        if off == 1 and rd.tm.levels.get(hk) != ACTION:
            raise ClassificationError(
                f"{head.pred}/{hk[1]} is derived at T+1 from {k[0]} but has no frame "
                "rule: a fluent needs 'f(X,T+1) :- f(X,T), not ...', or declare "
                f"it with %@fluent {head.pred}/{hk[1]} (true only the step after an "
                "effect)",
                r.location,
            )
        if off != 0:
            raise ClassificationError(
                f"the auxiliary {head} of {k[0]} must be derived at T", r.location
            )
        rd.set_role(r, Role.REGISTRY, k[0])
        kept = tuple(b for b in body if not rd.is_scaffolding(b))  # the action bounds time
        found.registry.append(Rule(head, tuple(eqs) + kept, r.location))
        return
    raise ClassificationError(
        f"the rule derives {head}, which has no time step, from the action {k[0]}: "
        "a static predicate cannot depend on actions",
        r.location,
    )


def _effect(
    rd: Reading,
    schema: ActionSchema,
    k: Key,
    r: Rul,
    head: Atom,
    body: list[BodyLit],
    eqs: list[Cmp],
    found: _Found,
) -> None:
    hk = key(head)
    if rd.offset(head) != 1:
        raise ClassificationError(
            f"the effect {head} of {k[0]} must hold at T+1: an action at T reads "
            "the state at T and changes it at T+1",
            r.location,
        )
    if hk not in rd.fluents:
        raise ClassificationError(
            f"{head.pred}/{hk[1]} is changed by {k[0]} but never persists: a "
            "fluent needs a frame rule 'f(X,T+1) :- f(X,T), not ...'",
            r.location,
        )
    reads_state = any(rd.reads_state(b) for b in body)
    cond = tuple(eqs) + tuple(condition(rd, body, r))
    atom = rd.untime(head)
    if head.neg:
        plain = Effect(Atom(head.pred, atom.args), cond, r.location, Via.STRONGNEG)
        found.delete.append(quantified(plain, schema.params))
        rd.set_role(r, Role.DELETE, k[0], fluent=hk)
        return
    (found.conditional if reads_state else found.add).append(Effect(atom, cond, r.location))
    rd.set_role(r, Role.EFFECT, k[0], fluent=hk)


def _as_precondition(rd: Reading, schema: ActionSchema, cond: tuple[BodyLit, ...]) -> Lit | None:
    """A constraint ``:- a(X,T), not f(X,T).`` is the precondition ``f(X)`` of ``a``;
    ``:- a(X,T), f(Y,X,T).`` the negative precondition ``f(_,X)`` (no ``Y`` at all)."""
    if len(cond) != 1 or not isinstance(cond[0], Lit):
        return None
    lit = cond[0]
    if lit.sign not in (POS, NOT) or (key(lit.atom) not in _fluent_keys(rd)):
        return None
    params = set(schema.params)
    own = [v for v in lit.atom.vars() if v not in params]
    if lit.sign == NOT:
        return lit if not own else None
    args = tuple(WILD if isinstance(a, Var) and a.name in own else a for a in lit.atom.args)
    if any(v not in params for a in args for v in term_vars(a)):
        return None  # a local variable inside a term: keep the constraint
    return Lit(lit.atom.with_args(args), POS)


def _fluent_keys(rd: Reading) -> set[Key]:
    """Fluents as written in schema literals (without the time argument)."""
    return {(n, a - 1) for n, a in rd.fluents}


def _attach_helpers(
    rd: Reading, constraints: list[LocalConstraint], registry: list[Rule]
) -> tuple[list[LocalConstraint], list[Rule]]:
    """Registry rules whose auxiliary a local constraint reads are that constraint's
    helpers (a macro renames them); the others stay registries (a macro shares them)."""
    out: list[LocalConstraint] = []
    used: set[int] = set()
    for c in constraints:
        read = {
            a.pred
            for b in c.body
            for a, _ in cmp_free(b)
            if rd.tm.levels.get((a.pred, len(a.args) + 1)) == ACTION
            or rd.tm.levels.get(key(a)) == ACTION
        }
        helpers = [
            (i, h)
            for i, h in enumerate(registry)
            if isinstance(h.head, Atom) and h.head.pred in read
        ]
        used.update(i for i, _ in helpers)
        out.append(LocalConstraint(c.body, tuple(h for _, h in helpers), c.location))
    return out, [h for i, h in enumerate(registry) if i not in used]
