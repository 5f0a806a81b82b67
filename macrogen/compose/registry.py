"""The macro's registry rules: the steps' registries with the macro in the action's place.

In: the bound steps (each with the registry rules the parser attached to its action, such as
``action(T,a(X))`` or delete auxiliaries) and the intermediate states. Out: one rule per
distinct counterpart: the step's action term becomes the macro's, reads go to the state at
the step.
"""

from __future__ import annotations

from collections.abc import Sequence

from macrogen.compose.macro import Bound, Frame
from macrogen.compose.stages import Stages
from macrogen.compose.states import touched
from macrogen.compose.terms import TIME, add_new
from macrogen.errors import CompositionError, SourceLocation
from macrogen.model import (
    POS,
    Atom,
    BodyLit,
    Domain,
    Fn,
    Lit,
    Role,
    Rule,
    Signature,
    Term,
    Var,
    map_terms,
    term_vars,
)
from macrogen.walk import subst_term


def _feeds(domain: Domain, aux: Signature, action: str | None = None) -> set[tuple[str, int]]:
    """The fluents (name, arity without time) whose effect rules, as written, read the
    auxiliary ``aux`` (name and arity with time) in their bodies: the study's
    `hasAngle(L,A,T+1) :- affected(L,A,_,T)`, or a `#count{ .. : affected(..) }`. The parser
    unfolds the auxiliary out of the rule; :attr:`Statement.reads` keeps what it read. A
    term `p(affected(X))`, a string or a comment that spells the name is no read.

    With ``action``: only the rules that a copy of ``action``'s auxiliary at the macro's step
    can fire, those the parser reads as ``action``'s (it unfolds the auxiliary into them). A
    rule of another action, `stuck(W,T+1) :- lock(W,T), #count{ S : shifted(S,Q,T) } = 0`,
    needs that action at the macro's step too."""
    return {
        (st.fluent.name, st.fluent.arity - 1)
        for st in domain.statements
        if st.role == Role.EFFECT
        and st.fluent is not None
        and aux in st.reads
        and (action is None or action in st.actions)
    }


def shared(domain: Domain | None, b: Bound) -> list[Rule]:
    """Step ``b``'s rules of auxiliaries that a macro copies under their own names: its
    registry, and the helpers of its local constraints that another rule also reads (the
    frame's exception `not shifted(S,_,T)`, an effect rule). A macro renames a helper for its
    constraint; without the copy, the frame would keep what the step moves."""
    out = list(b.schema.registry)
    if domain is None:
        return out
    read = {
        sig
        for st in domain.statements
        if st.role not in (Role.LOCAL, Role.HELPER)
        for sig in st.reads
    }
    for c in b.schema.constraints:
        for h in c.helpers:
            if isinstance(h.head, Atom) and h.head.signature in read:
                add_new(out, [h])
    return out


def copy_dropped(domain: Domain, r: Rule, b: Bound, steps: Sequence[Bound]) -> bool:
    """Step ``b``'s copy of its registry rule ``r`` is left out of the macro: at the macro's
    step it would fire an effect rule of a fluent that a step from ``b`` on changes."""
    assert isinstance(r.head, Atom)  # the parser registers only rules that derive an atom
    fed = _feeds(domain, r.head.signature, b.action.name)
    return bool(fed & touched(steps[b.index :]))


def refuse_misplaced(domain: Domain, r: Rule, b: Bound, dropped: bool) -> None:
    """A rule of the base that reads step ``b``'s registered auxiliary and the state itself
    (asprilo's ``at(R,C+D,T) :- move(R,D,T), at(R,C,T-1).`` or ``:- move(R,D,T),
    at(R,C,T-1), not cell(C+D).`` over ``move/3``, registered from ``occurs/3``) fires for the
    macro through the copy of the registry rule at the macro's step, so it reads the state at
    the macro's start: that is step ``b``'s own state only for the first step. And a
    constraint whose copy is left out (above) holds for no step. Either way the macro would
    differ from its steps; refused, at the rule, rather than composed wrong."""
    assert isinstance(r.head, Atom)
    aux = r.head.signature
    fluents = set(domain.fluents)
    for st in domain.statements:
        if st.role not in (Role.CONSTRAINT, Role.EFFECT) or aux not in st.reads:
            continue
        lost = dropped and st.role == Role.CONSTRAINT
        if not lost and (b.index == 1 or not fluents & set(st.reads)):
            continue
        why = (
            "the macro leaves that step's copy of the rule out, since a later step changes "
            "what it feeds"
            if lost
            else "the copy at the macro's step reads the state at the macro's start"
        )
        raise CompositionError(
            f"this rule reads {aux.name}/{aux.arity}, which {b.action.name} derives "
            f"({r.location}), and the state: a macro cannot apply it to its step {b.index} "
            f"({why}); write it with {b.action.name} in place of {aux.name}",
            st.location,
        )


def frame_exceptions(
    domain: Domain | None, head: Atom, body: tuple[BodyLit, ...], where: SourceLocation | None
) -> list[Rule]:
    """The atoms that a frame rule reads as its exception and that an auxiliary rule derives
    from ``head`` alone, ``lifted(B1) :- m(..)`` for ``head`` ``moved(B1,L1)`` and
    ``lifted(B,T) :- moved(B,L,T).``, when no effect rule reads them: registered in place of
    a copy of ``head`` that the macro leaves out (it would fire an effect), so that the frame
    still stops what the step deletes."""
    if domain is None:
        return []
    frame_reads = {sig for st in domain.statements if st.role == Role.FRAME for sig in st.reads}
    effect_reads = {sig for st in domain.statements if st.role == Role.EFFECT for sig in st.reads}
    out: list[Rule] = []
    for st in domain.statements:
        rule = st.rule
        if st.role != Role.AUX or rule is None or not isinstance(rule.head, Atom):
            continue
        lit = rule.body[0] if len(rule.body) == 1 else None
        if not isinstance(lit, Lit):
            continue
        h, x = rule.head, lit.atom
        if lit.sign != POS or x.pred != head.pred or len(x.args) != len(head.args):
            continue
        if h.signature not in frame_reads or h.signature in effect_reads:
            continue
        sub: dict[str, Term] = {}  # both with their time argument, the macro's step
        if not all(_bind(a, t, sub) for a, t in zip(x.args, head.args, strict=True)):
            continue
        if any(v not in sub for a in h.args for v in term_vars(a)):
            continue  # a variable of the auxiliary's own: not this registration's
        args = tuple(subst_term(a, sub) for a in h.args)
        out.append(Rule(Atom(h.pred, args, h.neg), body, where))
    return out


def _bind(pattern: Term, value: Term, sub: dict[str, Term]) -> bool:
    if isinstance(pattern, Var):
        if pattern.is_wild:
            return True
        if pattern.name in sub:
            return sub[pattern.name] == value
        sub[pattern.name] = value
        return True
    return pattern == value


def registry(
    steps: Sequence[Bound], frame: Frame, stages: Stages, domain: Domain | None = None
) -> list[Rule]:
    mterm = Fn(frame.name, frame.param_vars())
    # the study registers `action(T, a(X,T))`: the step inside the term too
    mterm_t = Fn(frame.name, (*mterm.args, TIME))
    out: list[Rule] = []
    for b in steps:
        aterm = Fn(b.action.name, b.args)
        aterm_t = Fn(b.action.name, (*b.args, TIME))

        def to_macro(x: Term, aterm: Term = aterm, aterm_t: Term = aterm_t) -> Term | None:
            if x == aterm:
                return mterm
            return mterm_t if x == aterm_t else None

        for r in shared(domain, b):
            # the parser registers only rules that derive an atom
            assert isinstance(r.head, Atom)
            dropped = domain is not None and copy_dropped(domain, r, b, steps)
            if domain is not None:
                refuse_misplaced(domain, r, b, dropped)
            if dropped:
                # what the frame reads through it (`lifted(B,T) :- moved(B,L,T).`) still holds
                # for this step: the macro registers that instead
                body = tuple(stages.rule_lit_at(lit, b.index) for lit in r.body)
                mapped = r.head.with_args(map_terms(t, to_macro) for t in r.head.args)
                add_new(out, frame_exceptions(domain, mapped, body, r.location))
                # an auxiliary that the base's effect rules read (the study's `affected`):
                # copied at the macro's step it would add this step's effect at the macro's
                # end, although a later step changes that fluent (the intermediate states
                # carry it there)
                continue
            head = r.head.with_args(map_terms(t, to_macro) for t in r.head.args)
            body = tuple(stages.rule_lit_at(lit, b.index) for lit in r.body)
            add_new(out, [Rule(head, body, r.location)])
    return out
