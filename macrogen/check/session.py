"""The mutable state of one instance's check: the states met and where each came from, the
base's successors found so far, the differences recorded and how many were explained."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from macrogen.asp.solving import Deadline
from macrogen.check.programs import Context, Setup
from macrogen.check.report import Counterexample, InstanceResult, MacroSummary
from macrogen.check.solver import Key2, State, Stop

__all__ = ["Session"]


class Session:
    """One instance's check in progress (see :mod:`macrogen.check.instance`)."""

    def __init__(self, setup: Setup, instance: str, deadline: Deadline) -> None:
        self.c = Context(setup, instance, deadline)
        self.o = setup.options
        self.result = InstanceResult(instance)
        self.origin: dict[State, str] = {}
        self.reachable: set[State] = set()  # the states met from an initial state
        self.closed = False  # the walk met every reachable state
        self.walked: set[State] = set()  # the states the walk met (the initial ones too)
        self.compared: set[State] = set()
        self.base_step: dict[State, tuple[dict[Key2, set[State]], list[Any]]] = {}
        self.detailed: dict[tuple[str, str], int] = {}
        self.schemas = {a.name: a for a in setup.schemas}
        for m in self.c.maps:
            self.result.summaries[m.name] = MacroSummary(m.name, m.text(), m.source)
        for a in self.c.kept:
            self.result.summaries[a] = MacroSummary(
                a, f"{a} of the base encoding", "kept simple action", kind="kept"
            )

    def add_state(self, s: State, origin: str, reachable: bool = True) -> bool:
        """Remember ``s`` (where it came from, and whether it was reached from an initial
        state) unless it is known; True if it was new."""
        if s in self.origin:
            return False
        self.origin[s] = origin
        if reachable:
            self.reachable.add(s)
        return True

    def reachability(self, s: State) -> bool | None:
        """True: ``s`` is reachable; False: it is not (the walk met every reachable state);
        None: not known."""
        if s in self.reachable:
            return True
        return False if self.closed else None

    def count_difference(self, s: State | None) -> None:
        """One more difference, at state ``s`` (None: at the plan level)."""
        self.result.differences += 1
        if s is not None and self.reachability(s) is not True:
            self.result.unreachable += 1

    def base_successors(self, s: State) -> tuple[dict[Key2, set[State]], list[Any]]:
        if s not in self.base_step:
            self.base_step[s] = self.c.one_step(self.c.base, s)
        return self.base_step[s]

    def quota_left(self, kind: str, name: str) -> bool:
        """Whether one more counterexample of ``kind`` for ``name`` is explained in full (and
        count it when it is)."""
        quota = (kind, name)
        if self.detailed.get(quota, 0) >= self.o.max_counterexamples:
            return False
        self.detailed[quota] = self.detailed.get(quota, 0) + 1
        return True

    def difference(self, cx: Counterexample, name: str, state: State | None = None) -> None:
        """Count one difference (at ``state``, None at the plan level) and keep ``cx`` if
        the quota allows."""
        self.count_difference(state)
        if cx.kind != "plan" and name in self.result.summaries:
            self.result.summaries[name].differences += 1
        if self.quota_left(cx.kind, name):
            self.result.counterexamples.append(cx)
        if self.o.fail_fast:
            raise Stop

    @contextmanager
    def timing(self, key: str) -> Iterator[None]:
        """Add the seconds of the block to ``stats[key]``."""
        t0 = time.monotonic()
        try:
            yield
        finally:
            self.c.stats[key] = self.c.stats.get(key, 0.0) + time.monotonic() - t0
