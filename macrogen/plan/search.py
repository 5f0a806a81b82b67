"""Which horizons to try: every one from the start (optimal), or Rintanen's algorithm B
(satisficing)."""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import clingo

from macrogen.asp.solving import Deadline
from macrogen.plan.engines import Engine

__all__ = ["Found", "optimal", "satisficing"]


@dataclass
class Found:
    """How the search ended: ``sat`` at ``horizon`` with the model's atoms, ``unsat`` (no
    plan up to the bound) or ``timeout``; ``trace`` is one ``[h, outcome, seconds]`` per
    call."""

    status: str
    horizon: int | None = None
    atoms: tuple[clingo.Symbol, ...] = ()
    trace: list[list[Any]] = field(default_factory=list)


def optimal(engine: Engine, start: int, bound: int, deadline: Deadline) -> Found:
    found = Found("unsat")
    for h in range(start, bound + 1):
        if deadline.expired():
            found.status = "timeout"
            return found
        t0 = time.monotonic()
        outcome = engine.solve(h, None)
        found.trace.append([h, outcome.status, round(time.monotonic() - t0, 4)])
        if outcome.status == "sat":
            return Found("sat", h, outcome.atoms, found.trace)
        if outcome.status == "timeout":
            found.status = "timeout"
            return found
    return found


def satisficing(
    engine: Engine,
    start: int,
    bound: int,
    deadline: Deadline,
    first_slice: float | None = None,
    open_at_once: int = 0,
    near: float = 0.0,
) -> Found:
    """Rintanen's algorithm B, in rounds: up to ``_OPEN`` horizons of a geometric schedule are
    open at once; in each round the i-th open horizon gets a slice ``gamma**i`` of the first's,
    and the slices grow from round to round. So the horizon just above the refuted ones keeps
    most of the time (as the optimal procedure would), while longer horizons, often easier,
    get a chance early. A timed-out horizon is resumed in the next round (in incremental mode
    its learnt nogoods are kept); a refuted one is dropped and the next of the schedule opens.
    """
    schedule = _geometric(start, bound, near)
    open_: list[int] = []
    slice_ = _FIRST_SLICE if first_slice is None else first_slice
    at_once = open_at_once or _OPEN
    trace: list[list[Any]] = []
    while True:
        while len(open_) < at_once and (h := next(schedule, None)) is not None:
            open_.append(h)
        if not open_:
            return Found("unsat", trace=trace)  # every horizon of the schedule refuted
        for i, h in enumerate(list(open_)):
            if deadline.expired():
                return Found("timeout", trace=trace)
            t0 = time.monotonic()
            outcome = engine.solve(h, slice_ * _GAMMA**i)
            trace.append([h, outcome.status, round(time.monotonic() - t0, 4)])
            if outcome.status == "sat":
                return Found("sat", h, outcome.atoms, trace)
            if outcome.status == "unsat":
                open_.remove(h)
        slice_ *= 1.5


_FIRST_SLICE = 0.5  # seconds, for the first open horizon in the first round
_OPEN = 4  # horizons open at once in the satisficing mode
_GAMMA = 0.5  # the share of each open horizon relative to the one before it


def _geometric(start: int, bound: int, near: float = 0.0) -> Iterator[int]:
    """start, then each horizon a quarter longer (at least one more), ending with the bound.
    With ``near`` > 0, every horizon from start up to that fraction above it (at least two
    more) comes first: with the start at a tight lower bound, a first plan found there is at
    most about that much longer than the bound (the guided mode uses a tenth). Without it,
    the plain encodings get to the longer horizons early, where they find plans sooner."""
    h = start
    fine = max(start + 2, math.ceil(start * (1 + near))) if near > 0 else start
    while h < bound:
        yield h
        h = min(bound, h + 1 if h < fine else max(h + 1, math.ceil(h * 1.25)))
    yield bound
