"""What ``macrogen suggest`` returns: plans in simple actions, suggestions, dropped candidates.

In: nothing (the data types of the package). Out: :class:`PlanTrace` (a plan to mine),
:class:`Suggestion` (one suggested macro with its figures), :class:`Dropped` (a candidate
left out, and why) and :class:`Suggestions` (all of one run).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["Dropped", "PlanTrace", "SimpleStep", "Suggestion", "Suggestions", "Value"]

Value = int | str
SimpleStep = tuple[str, tuple[Value, ...]]


@dataclass(frozen=True)
class PlanTrace:
    """One plan in simple actions (macro steps expanded), and where it came from."""

    source: str
    steps: tuple[SimpleStep, ...]


@dataclass(frozen=True)
class Suggestion:
    """A suggested macro. ``spec`` is one ``macro ... .`` statement of the macro language.

    From plans, ``occurrences`` counts the non-overlapping windows of the plans that the macro
    can replace, ``plans`` the plans holding one, and ``saved`` the steps that replacing them
    would save. From structure, ``links`` counts the preconditions that earlier steps achieve.
    ``ground`` is the estimated number of ground atoms of the macro per time step.
    """

    name: str
    steps: tuple[str, ...]
    spec: str
    score: float
    why: str
    arity: int
    ground: int | None
    occurrences: int | None = None
    plans: int | None = None
    saved: int | None = None
    gain: int | None = None
    links: int | None = None
    bindings: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "steps": list(self.steps),
            "spec": self.spec,
            "score": self.score,
            "why": self.why,
            "name": self.name,
            "arity": self.arity,
            "ground": self.ground,
        }
        for key in ("occurrences", "plans", "saved", "gain", "links"):
            value = getattr(self, key)
            if value is not None:
                out[key] = value
        if self.bindings:
            out["bindings"] = list(self.bindings)
        return out


@dataclass(frozen=True)
class Dropped:
    """A candidate that is not suggested, and why."""

    steps: tuple[str, ...]
    spec: str
    reason: str


@dataclass(frozen=True)
class Suggestions:
    """What :func:`~macrogen.suggest.suggest` found: the suggestions best first, and what it
    dropped.

    ``mode`` is ``plans``, ``structure`` or ``evaluate`` (the macros of a specification scored,
    :func:`~macrogen.suggest.evaluate`); ``plans`` and ``steps`` count the plans read and
    their steps; ``base_ground`` is the simple actions' ground size on ``ground_on``.
    """

    mode: str
    encoding: str
    suggestions: tuple[Suggestion, ...]
    dropped: tuple[Dropped, ...]
    max_length: int
    plans: int = 0
    steps: int = 0
    base_ground: int | None = None
    ground_on: str | None = None
    candidates: int = 0
    rank: str = "alone"
    # the steps of the plans rewritten with the suggestions (all of them at once)
    rewritten: int | None = None
    # spans of up to max_length runs of one action were mined too (suggest --iterated)
    iterated: bool = False
