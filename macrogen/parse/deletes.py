"""Deletes, in the idioms people write them.

1. An exception of the frame rule names the action: ``f(X,T+1) :- f(X,T), not a(_,X,T).``
2. It names an auxiliary derived from actions, or an aggregate over one: ``not moved(X,T)``,
   ``#count{ Z : test(T,Z) } = 0`` (every instance of ``f`` it covers is deleted).
3. Strong negation: ``-f(X,T+1) :- a(X,T).`` with ``f(X,T+1) :- f(X,T), not -f(X,T+1).``
   (read in :mod:`macrogen.parse.effects`, made quantified here by :func:`quantified`).

Each delete is renamed to the action's own parameters; a variable it leaves open is a
wildcard (a quantified delete such as ``in_centre(_)``).
"""

from __future__ import annotations

from collections.abc import Sequence

from macrogen.errors import ClassificationError
from macrogen.model import (
    NOT,
    POS,
    WILD,
    ActionSchema,
    Agg,
    AggElem,
    Atom,
    BodyLit,
    Cmp,
    Effect,
    Lit,
    Num,
    Rule,
    Term,
    Var,
    Via,
    term_vars,
)
from macrogen.parse.binding import bind, condition
from macrogen.parse.frames import Frame
from macrogen.parse.reading import Reading, Rul
from macrogen.parse.unfold import resolve
from macrogen.timing import ACTION, Key, key
from macrogen.walk import fresh_name, lit_vars, subst_term

_MAX_NESTING = 8


def frame_deletes(rd: Reading, schema: ActionSchema, k: Key, frame: Frame) -> list[Effect]:
    """The deletes of action ``k`` written in the exceptions of ``frame``."""
    out: list[Effect] = []
    fvars = [a.name if isinstance(a, Var) else None for a in frame.args]
    for exc in frame.exceptions:
        if isinstance(exc, Lit) and exc.sign == NOT and key(exc.atom) == k:
            out.append(_direct_delete(rd, schema, frame, fvars, exc.atom))
        elif isinstance(exc, Lit) and exc.sign == NOT and exc.atom.neg:
            continue  # strong negation: deletes come from the rules for -f
        elif isinstance(exc, Lit) and exc.sign == NOT and rd.is_timed(exc.atom):
            out.extend(_aux_deletes(rd, schema, k, frame, fvars, exc.atom, frame.rule, 0))
        elif isinstance(exc, Agg):
            pattern = empty_aggregate_pattern(exc)
            if pattern is None:
                raise ClassificationError(
                    f"cannot read the frame exception {exc}: expected an aggregate that "
                    "says no element holds (#count{...} = 0)",
                    frame.rule.location,
                )
            if key(pattern) == k:
                out.append(_direct_delete(rd, schema, frame, fvars, pattern))
            elif rd.is_timed(pattern):
                out.extend(_aux_deletes(rd, schema, k, frame, fvars, pattern, frame.rule, 0))
        elif rd.literal_kind(exc) != "static":
            raise ClassificationError(
                f"cannot read the frame condition {exc}: a frame rule's exceptions are "
                "'not a(..)' for actions, 'not aux(..)' for auxiliaries derived from actions, "
                "an aggregate over those, or 'not -f(..,T+1)'",
                frame.rule.location,
            )
    return out


def _direct_delete(
    rd: Reading, schema: ActionSchema, frame: Frame, fvars: list[str | None], pattern: Atom
) -> Effect:
    if rd.offset(pattern) != 0:
        raise ClassificationError(
            f"the frame of {frame.fluent[0]} waits on {pattern}: its exceptions are the "
            "actions of the step T, which change the state at T+1",
            frame.rule.location,
        )
    args = rd.untime(pattern).args
    fmap: dict[str, str] = {}
    cond: list[BodyLit] = []
    for p, a in zip(schema.params, args, strict=True):
        if isinstance(a, Var) and not a.is_wild and a.name in fvars:
            if a.name in fmap:
                cond.append(Cmp("=", Var(p), Var(fmap[a.name])))
            else:
                fmap[a.name] = p
    # a term over the fluent's variables (`not east(X-2,S)` in the frame of wall(X)): those
    # variables stay the delete's own, named apart from the action's (east(X) deletes the
    # wall(W) with X = W-2, not "X = X-2")
    taken = set(schema.params) | {v for v in fvars if v is not None}
    names = dict(fmap)
    for p, a in zip(schema.params, args, strict=True):
        if isinstance(a, Var):
            continue
        for v in term_vars(a):
            if v in fvars and v not in names:
                names[v] = fresh_name(f"{v}_f", taken)
                taken.add(names[v])
        cond.append(Cmp("=", Var(p), subst_term(a, {v: Var(n) for v, n in names.items()})))
    atom_args = tuple(
        Var(names[v]) if v is not None and v in names else _frame_const(frame, i)
        for i, v in enumerate(fvars)
    )
    return Effect(Atom(frame.fluent[0], atom_args), tuple(cond), frame.rule.location, Via.FRAME)


def _frame_const(frame: Frame, i: int) -> Term:
    a = frame.args[i]
    return a if not isinstance(a, Var) else WILD


def _aux_deletes(
    rd: Reading,
    schema: ActionSchema,
    k: Key,
    frame: Frame,
    fvars: list[str | None],
    pattern: Atom,
    where: Rul,
    depth: int,
) -> list[Effect]:
    if rd.tm.levels.get(key(pattern)) != ACTION:
        raise ClassificationError(
            f"the frame of {frame.fluent[0]} waits on {pattern}, which is derived from the "
            "state, not from actions: cannot tell which actions delete it",
            where.location,
        )
    if depth > _MAX_NESTING:
        raise ClassificationError("auxiliaries nest too deeply", where.location)
    out: list[Effect] = []
    for r in rd.rules:
        head = r.rule.head
        if not isinstance(head, Atom) or key(head) != key(pattern) or head.neg:
            continue
        for rule in _through_auxiliaries(rd, r.rule, where, depth):
            acts = [a for a in rd.action_lits(rule) if key(a.atom) == k]
            if acts:
                resolved = Rul(r.index, rule, r.location, r.timed)
                out.append(_aux_delete(rd, schema, frame, fvars, pattern, resolved, acts[0].atom))
    return out


def _through_auxiliaries(rd: Reading, rule: Rule, where: Rul, depth: int) -> list[Rule]:
    """``rule`` with each auxiliary of the step in its body (``moved(X,T)`` of
    ``ab(on(X,Y),T) :- moved(X,T), holds(on(X,Y),T).``) put in place by each of its own rules
    (resolution, :func:`macrogen.parse.unfold.resolve`), until the body reads actions: the
    head's terms and the body's conditions are kept as they are, so the delete is that of
    ``ab(on(X,Y),T) :- move(X,_,T), holds(on(X,Y),T).``"""
    lit = next(
        (
            b
            for b in rule.body
            if isinstance(b, Lit)
            and b.sign == POS
            and rd.tm.levels.get(key(b.atom)) == ACTION
            and not rd.is_action(b.atom)
        ),
        None,
    )
    if lit is None:
        return [rule]
    if depth > _MAX_NESTING:
        raise ClassificationError("auxiliaries nest too deeply", where.location)
    out: list[Rule] = []
    for d in rd.rules:
        head = d.rule.head
        if isinstance(head, Atom) and not head.neg and key(head) == key(lit.atom):
            new = resolve(rule, lit, d.rule)
            if new is not None:
                out.extend(_through_auxiliaries(rd, new, where, depth + 1))
    return out


def _aux_delete(
    rd: Reading,
    schema: ActionSchema,
    frame: Frame,
    fvars: list[str | None],
    pattern: Atom,
    r: Rul,
    act: Atom,
) -> Effect:
    """The delete of ``frame``'s fluent by the action ``act`` of rule ``r``, which derives
    the auxiliary ``pattern`` that the frame waits on."""
    k = key(act)
    rule, eqs = bind(rd, act, schema, r.rule)
    rhead = rule.head
    assert isinstance(rhead, Atom)
    fmap: dict[str, Term] = {}
    cond: list[BodyLit] = list(eqs)
    for pa, ra in zip(pattern.args, rhead.args, strict=True):
        if isinstance(pa, Var) and not pa.is_wild and pa.name in fvars:
            if pa.name in fmap:
                cond.append(Cmp("=", fmap[pa.name], ra))
            else:
                fmap[pa.name] = ra
        elif isinstance(pa, Var):
            continue
        elif pa != ra:
            cond.append(Cmp("=", ra, pa))
    body = [b for b in rule.body if not (isinstance(b, Lit) and b.sign == POS and key(b.atom) == k)]
    cond.extend(condition(rd, body, r))
    args = tuple(fmap[v] if v is not None and v in fmap else WILD for v in fvars)
    eff = Effect(Atom(frame.fluent[0], args), tuple(cond), r.location, Via.AUX)
    return quantified(eff, schema.params)


def quantified(eff: Effect, params: Sequence[str]) -> Effect:
    """A delete that only applies where its atom holds is a quantified delete.

    ``-on(B,L0,T+1) :- move(B,L,T), on(B,L0,T).`` deletes ``on(B,L0)`` for the ``L0`` with
    ``on(B,L0)`` true; deleting an atom that is false changes nothing, so this is the delete
    ``on(B,_)``. The variables that become wildcards are the effect's own (not parameters)
    that occur once in the atom and nowhere else in the condition.
    """
    for i, c in enumerate(eff.condition):
        if not (isinstance(c, Lit) and c.sign == POS and c.atom == eff.atom):
            continue
        rest = [b for j, b in enumerate(eff.condition) if j != i]
        elsewhere: set[str] = set()
        for b in rest:
            elsewhere.update(lit_vars(b))
        counts: dict[str, int] = {}
        for a in eff.atom.args:
            for v in term_vars(a):
                counts[v] = counts.get(v, 0) + 1
        local = {
            a.name
            for a in eff.atom.args
            if isinstance(a, Var)
            and not a.is_wild
            and a.name not in params
            and counts[a.name] == 1
            and a.name not in elsewhere
        }
        if not local:
            continue
        bound = {v for v in counts if v not in local}
        if not bound <= set(params) | elsewhere:
            continue  # a variable of the atom inside a term: keep the condition
        args = tuple(WILD if isinstance(a, Var) and a.name in local else a for a in eff.atom.args)
        return Effect(eff.atom.with_args(args), tuple(rest), eff.location, eff.via)
    return eff


def empty_aggregate_pattern(agg: Agg) -> Atom | None:
    """For ``#count{ X : p(..X..) } = 0`` (and spellings), the atom ``p(..)`` with the
    element's own variables as wildcards."""
    if agg.sign != POS or len(agg.elements) != 1:
        return None
    zero = False
    if agg.left is not None and agg.right is None:
        t, op = agg.left  # t op AGG
        zero = (
            (op == "=" and t == Num(0))
            or (op == ">" and t == Num(1))
            or (op == ">=" and t == Num(0))
        )
    elif agg.right is not None and agg.left is None:
        op, t = agg.right
        zero = (
            (op == "=" and t == Num(0))
            or (op == "<" and t == Num(1))
            or (op == "<=" and t == Num(0))
        )
    if not zero:
        return None
    e = agg.elements[0]
    cond = e.condition if isinstance(e, AggElem) else (e.lit, *e.condition)
    lits = [c for c in cond if isinstance(c, Lit)]
    if len(lits) != 1 or lits[0].sign != POS or len(cond) != 1:
        return None
    local = {v for t in (e.terms if isinstance(e, AggElem) else ()) for v in term_vars(t)}
    atom = lits[0].atom
    return Atom(
        atom.pred,
        tuple(WILD if isinstance(a, Var) and a.name in local else a for a in atom.args),
        atom.neg,
    )
