"""The check of one instance: initial states, the walk, the plan level and the states along
its plans, perturbed states, targeted states; transitions compared at every state met."""

from __future__ import annotations

from macrogen.asp.solving import Deadline
from macrogen.check.planlevel import plan_level
from macrogen.check.programs import Setup
from macrogen.check.report import InstanceResult
from macrogen.check.session import Session
from macrogen.check.solver import Stop, Timeout
from macrogen.check.transitions import transitions
from macrogen.check.walk import explore, perturb, target

__all__ = ["check_instance"]


def check_instance(setup: Setup, instance: str, deadline_left: float | None) -> InstanceResult:
    """Check ``instance`` within ``deadline_left`` seconds (a worker process runs this)."""
    return _run(Session(setup, instance, Deadline(deadline_left)))


def _reopen_if_a_plan_left_the_walk(s: Session) -> None:
    """A walk that closed must have met every state along the plans (each is reachable): one
    it did not meet means that its successors missed some (a constraint of the last step
    read at every step, say), and nothing it left out is known unreachable."""
    if s.closed and not s.reachable <= s.walked:
        s.closed = False
        s.result.coverage.stopped = "open"


def _run(s: Session) -> InstanceResult:
    """Initial states and the walk first (cheap), then the plan level and the states along
    its plans, then the perturbed states."""
    r = s.result
    try:
        initial = s.c.initial_states()
        r.states["initial"] = len(initial)
        for state in initial:
            s.add_state(state, "initial state")
        explore(s, initial)
        transitions(s)
        if s.o.plan_level:
            before = len(s.origin)
            plan_level(s)
            r.states["plans"] = len(s.origin) - before
            _reopen_if_a_plan_left_the_walk(s)
            transitions(s)
        perturb(s)
        transitions(s)
        target(s)
        transitions(s)
    except Timeout:
        r.status = "timeout"
        if not s.closed:
            r.coverage.stopped = "timeout"
    except Stop:
        pass
    r.states["total"] = len(s.origin)
    r.states["compared"] = len(s.compared)
    r.coverage.visited = len(s.reachable & s.compared)
    r.coverage.reachable = len(s.reachable) if s.closed else None
    if r.differences > r.unreachable:
        r.status = "different"
    r.stats = dict(s.c.stats)
    return r
