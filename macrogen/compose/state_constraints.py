"""The encoding's constraints on a state, checked on the macro's intermediate states too.

In: the domain's constraints over the state of one step (``Role.CONSTRAINT``: a vertex
collision of two agents, two values of one fluent), the macro's frame and its intermediate
states. Out: one local constraint per constraint and intermediate state (the base checks them
between the steps of the sequence; the macro's first and last states are states of the macro
encoding, where the constraints themselves apply). A constraint over the states of two steps
cannot be carried (a macro skips the pairs of its intermediate states): refused by name.
"""

from __future__ import annotations

from macrogen.compose.macro import Frame
from macrogen.compose.stages import Stages
from macrogen.compose.step_constraints import (
    action_level,
    check_step_constraint,
    check_step_count,
    check_unread_constraint,
)
from macrogen.compose.terms import TIME
from macrogen.errors import CompositionError, SourceLocation
from macrogen.model import (
    Atom,
    Domain,
    LocalConstraint,
    Role,
    Rule,
    Statement,
    Term,
    Var,
)
from macrogen.walk import atoms_of, fresh_name, rename_rule, rule_vars, subst_rule


def state_constraints(
    domain: Domain, frame: Frame, stages: Stages, n: int, where: SourceLocation
) -> list[LocalConstraint]:
    """The state constraints on the states before steps 2..n of the macro."""
    out: list[LocalConstraint] = []
    for s in domain.statements:
        if s.role == Role.CONCURRENCY and s.rule is not None:
            check_step_count(s, domain, frame, where)
        if s.role == Role.CONSTRAINT and s.rule is None:
            check_unread_constraint(s, domain, frame, where)
        if s.role != Role.CONSTRAINT or s.rule is None:
            continue
        rule = _on_one_state(s, domain, frame, stages, where)
        if rule is None:
            continue
        for k in range(2, n + 1):
            body = tuple(stages.rule_lit_at(lit, k) for lit in rule.body)
            out.append(LocalConstraint(body, (), s.location))
    return out


def _on_one_state(
    s: Statement, domain: Domain, frame: Frame, stages: Stages, where: SourceLocation
) -> Rule | None:
    """Statement ``s`` as a constraint on the state at ``T`` (its variables apart from
    the macro's), None when it reads actions or what they register (a constraint on the
    actions of a step: none beside the macro's own)."""
    assert s.rule is not None
    times: set[Term] = set()
    acts: list[Atom] = []
    for a, _ in atoms_of(s.rule):
        if action_level(domain, a.pred, len(a.args)):
            acts.append(a)
        elif a.args and stages.model.state_atom(Atom(a.pred, a.args[:-1], a.neg)):
            times.add(a.args[-1])
    if acts:
        check_step_constraint(s, domain, acts, times, frame, where)
        return None
    if not times:
        return None
    (t, *more) = times
    if more or not isinstance(t, Var):
        raise CompositionError(
            f"macro '{frame.name}': the constraint at {s.location} relates the states of "
            "two steps; a macro skips the pairs of its intermediate states, so it cannot "
            "carry it",
            where,
        )
    taken = set(frame.params) | {TIME.name}
    names = {v: fresh_name(f"{v}_c", taken) for v in rule_vars(s.rule) if v != t.name}
    return subst_rule(rename_rule(s.rule, names), {t.name: TIME})
