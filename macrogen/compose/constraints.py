"""The steps' local constraints in the macro.

In: a step's local constraint (``:- a(..), body``, with the helper rules of the auxiliaries it
reads), the macro's frame and its intermediate states. Out: either a static condition of the
macro (a constraint on one static literal or comparison is its negation, which grounding the
macro's choice rule uses), or the constraint with its reads placed on the state of its step and
its helpers renamed for this macro (``m__helper_k``, written into the frame).
"""

from __future__ import annotations

from collections.abc import Collection

from macrogen.compose.macro import Bound, Frame
from macrogen.compose.stages import Stages
from macrogen.compose.states import StateModel
from macrogen.compose.terms import TIME
from macrogen.model import NOT, POS, Atom, BodyLit, Cmp, Lit, LocalConstraint, Rule, Signature


def as_static(
    c: LocalConstraint, model: StateModel, params: Collection[str] = ()
) -> BodyLit | None:
    """The negation of a local constraint that reads one static literal over the macro's
    ``params``, else None (`:- a(W,T), seat(S,W).` says no S: folded into the choice rule,
    `not seat(S,W)` would leave S unsafe)."""
    if c.helpers or len(c.body) != 1:
        return None
    (b,) = c.body
    if set(b.vars()) - {TIME.name, *params}:
        return None
    if isinstance(b, Cmp):
        return b.negated()
    if isinstance(b, Lit) and not model.state_atom(b.atom):
        if Signature(b.atom.pred, len(b.atom.args) + 1) in model.domain.auxiliaries:
            return None  # an auxiliary of the step, read without its time argument
        return Lit(b.atom, POS if b.sign == NOT else NOT)
    return None


def local(c: LocalConstraint, b: Bound, frame: Frame, stages: Stages) -> LocalConstraint:
    """A step's local constraint, its helpers renamed for this macro and its reads placed
    on the state of the step."""
    rename: dict[str, str] = {}
    params = frame.param_vars()
    heads = [_head(h) for h in c.helpers]
    for head in heads:
        rename.setdefault(head.pred, f"{frame.name}__{head.pred}_{b.index}")
    for h, head in zip(c.helpers, heads, strict=True):
        renamed = Atom(rename[head.pred], (*params, *head.args))
        frame.declare(renamed.pred, len(renamed.args))
        helper_body: list[BodyLit] = [Lit(frame.macro_atom())]
        for lit in h.body:
            helper_body.append(stages.rule_lit_at(lit, b.index))
        frame.write(Rule(renamed, tuple(helper_body)))
    body: list[BodyLit] = []
    for lit in c.body:
        if isinstance(lit, Lit) and lit.atom.pred in rename:
            a = lit.atom
            body.append(Lit(Atom(rename[a.pred], (*params, *a.args, TIME)), lit.sign))
        else:
            body.append(stages.at(lit, b.index))
    return LocalConstraint(tuple(body), (), c.location)


def _head(h: Rule) -> Atom:
    # the parser attaches a helper only for a rule that derives an atom
    assert isinstance(h.head, Atom)
    return h.head
