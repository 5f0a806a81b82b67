"""The roles of the statements that belong to no single action: goals, initial state,
concurrency constraints, shared auxiliaries, derived predicates, statics.

What fits none of them is refused with its place: a rule that derives a fluent at ``T+1``
without an action, a choice over time-indexed atoms whose step cannot be found.
"""

from __future__ import annotations

from macrogen.errors import ClassificationError, SourceLocation
from macrogen.model import Agg, Atom, Choice, Role, Rule
from macrogen.parse.negation import carries_itself, why_not_idle
from macrogen.parse.phases import Phase, rule_phase
from macrogen.parse.reading import TIME, Reading
from macrogen.parse.rules import head_text
from macrogen.timing import ACTION, Key, key
from macrogen.walk import atoms_of, cmp_free

_ROLE_OF_PHASE = {Phase.INITIAL: Role.INITIAL, Phase.GOAL: Role.GOAL}


def classify_rest(rd: Reading) -> None:
    helper_preds = _helper_predicates(rd)
    for r in rd.rules:
        if r.index in rd.roles:
            if rd.roles[r.index] == Role.REGISTRY and isinstance(r.rule.head, Atom):
                if key(r.rule.head) in helper_preds:
                    rd.roles[r.index] = Role.HELPER
            continue
        if any(key(a.atom) in rd.failed for a in rd.action_lits(r.rule)):
            continue  # a rule of an action already refused: its problem is said there
        with rd.problems.each():
            rd.roles[r.index] = _role(rd, r.rule, r.timed, r.location)


def _helper_predicates(rd: Reading) -> set[Key]:
    out: set[Key] = set()
    for r in rd.rules:
        if rd.roles.get(r.index) == Role.LOCAL:
            for a, _ in atoms_of(r.rule):
                if rd.tm.levels.get(key(a)) == ACTION and not rd.is_action(a):
                    out.add(key(a))
    return out


def _role(rd: Reading, rule: Rule, timed: bool, location: SourceLocation) -> Role:
    if not timed:
        return Role.STATIC
    head = rule.head
    phase = rule_phase(rule, TIME, rd.tm)  # the initial state and the goal (.phases)
    if head is None:
        if phase != Phase.CORE:
            return _ROLE_OF_PHASE[phase]
        if lists_actions(rd, rule):
            return Role.CONCURRENCY
        return Role.CONSTRAINT
    if isinstance(head, Choice) and phase == Phase.INITIAL:
        return Role.INITIAL  # the initial state chosen, constraints to pick it
    if isinstance(head, Choice):
        raise ClassificationError(
            f"cannot find the time step of the action {head_text(rule)}: this choice "
            "rule reads time-indexed atoms, but an action takes its step as the last "
            "argument, '{ a(..,T) } :- ..., time(T)'",
            location,
        )
    hk = key(head)
    if hk not in rd.tm.positions:
        raise ClassificationError(
            f"{head} has no time step but is derived from time-indexed atoms", location
        )
    off = rd.offset(head)
    if phase == Phase.INITIAL:
        return Role.INITIAL
    if off == 1:
        if rd.tm.levels.get(hk) == ACTION:
            return Role.AUX
        sign = "-" if head.neg else ""
        if carries_itself(rd, rule, head):
            why = why_not_idle(rd, rule, head)
            if why is None:
                return Role.UNUSED  # idle beside the deletes (.negation): kept as written
            raise ClassificationError(
                f"cannot read the frame rule of -{head.pred}/{hk[1]} (inertia both ways): "
                f"{why}; macrogen reads -{head.pred} as the deletes of {head.pred} and "
                f"composes no state of -{head.pred} of its own (read 'not {head.pred}(..)' "
                f"there, or drop this rule)",
                location,
            )
        raise ClassificationError(
            f"cannot classify this rule: it derives {sign}{head.pred}/{hk[1]} at T+1 without "
            "an action (neither an effect 'f(..,T+1) :- a(..,T)' nor a frame rule "
            "'f(X,T+1) :- f(X,T), ...')",
            location,
        )
    if off == 0:
        return Role.AUX if rd.tm.levels.get(hk) == ACTION else Role.DERIVED
    raise ClassificationError(
        f"cannot classify this rule: {head} is neither at T nor at T+1", location
    )


def lists_actions(rd: Reading, rule: Rule) -> bool:
    """``rule`` has an aggregate over action atoms (a bound on the actions of a step)."""
    for b in rule.body:
        if isinstance(b, Agg) and any(rd.is_action(a) for a, _ in cmp_free(b)):
            return True
    return False
