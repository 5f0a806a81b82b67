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


def satisficing(engine: Engine, start: int, bound: int, deadline: Deadline) -> Found:
    """Rintanen's algorithm B, in rounds: up to ``_OPEN`` horizons of a geometric schedule are
    open at once; in each round the i-th open horizon gets a slice ``gamma**i`` of the first's,
    and the slices grow from round to round. So the horizon just above the refuted ones keeps
    most of the time (as the optimal procedure would), while longer horizons, often easier,
    get a chance early. A timed-out horizon is resumed in the next round (in incremental mode
    its learnt nogoods are kept); a refuted one is dropped and the next of the schedule opens.
    """
    schedule = _geometric(start, bound)
    open_: list[int] = []
    first_slice = _FIRST_SLICE
    trace: list[list[Any]] = []
    while True:
        while len(open_) < _OPEN and (h := next(schedule, None)) is not None:
            open_.append(h)
        if not open_:
            return Found("unsat", trace=trace)  # every horizon of the schedule refuted
        for i, h in enumerate(list(open_)):
            if deadline.expired():
                return Found("timeout", trace=trace)
            t0 = time.monotonic()
            outcome = engine.solve(h, first_slice * _GAMMA**i)
            trace.append([h, outcome.status, round(time.monotonic() - t0, 4)])
            if outcome.status == "sat":
                return Found("sat", h, outcome.atoms, trace)
            if outcome.status == "unsat":
                open_.remove(h)
        first_slice *= 1.5


_FIRST_SLICE = 0.5  # seconds, for the first open horizon in the first round
_OPEN = 4  # horizons open at once in the satisficing mode
_GAMMA = 0.5  # the share of each open horizon relative to the one before it


def _geometric(start: int, bound: int) -> Iterator[int]:
    """start, then each horizon a quarter longer (at least one more), ending with the bound."""
    h = start
    while h < bound:
        yield h
        h = min(bound, max(h + 1, math.ceil(h * 1.25)))
    yield bound
