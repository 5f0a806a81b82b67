"""What the check returns: options, counterexamples, per-macro and per-instance results, the
report. Plain values (the worker processes send them back pickled); only the command line
prints them (:mod:`macrogen.commands.check`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Union

from macrogen.check.macromaps import MacroMap

__all__ = [
    "CheckOptions",
    "Counterexample",
    "EquivalenceReport",
    "InstanceResult",
    "MacroSummary",
    "PlanCounterexample",
    "TransitionCounterexample",
    "Value",
]

Value = int | str


@dataclass(frozen=True)
class CheckOptions:
    """What to explore and how long to try.

    ``depth``/``max_states``: the breadth-first walk through the base encoding from each
    initial state. ``perturb``: states one fluent atom away from the explored ones, per
    instance. ``plans``: how many optimal plans of the macro encoding are validated.
    ``max_horizon``: the bound of the plan level (default: the instance's horizon constant,
    else 16). ``timeout``: seconds for the whole check. ``max_counterexamples``: how many are
    explained in full per macro (all differences are counted). ``fail_fast``: stop at the
    first difference. ``plan_level``: run the plan-level check at all.
    """

    depth: int = 2
    max_states: int = 300
    perturb: int = 0
    plans: int = 10
    max_horizon: int | None = None
    timeout: float | None = None
    jobs: int = 1
    max_counterexamples: int = 3
    fail_fast: bool = False
    plan_level: bool = True


@dataclass(frozen=True)
class TransitionCounterexample:
    """A difference of one step from one state. ``kind``: ``transition`` (a macro or a kept
    action against its sequence) or ``concurrency`` (a step of the macro encoding with two
    actions where the base allows one). ``state`` is the start state as facts at time 0;
    successors are dicts with ``added``/``removed`` atoms relative to it (and the full
    ``state``); ``parted`` says in words where the sequence parts from the macro, at step
    ``parted_step`` (1-based) when there is one."""

    kind: str
    instance: str
    macro: str
    args: tuple[Value, ...] = ()
    state: tuple[str, ...] = ()
    origin: str = ""
    only_macro: tuple[dict[str, Any], ...] = ()
    only_sequence: tuple[dict[str, Any], ...] = ()
    parted: str = ""
    parted_step: int | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "instance": self.instance,
            "macro": self.macro,
            "args": list(self.args),
            "state": list(self.state),
            "origin": self.origin,
            "only_macro": list(self.only_macro),
            "only_sequence": list(self.only_sequence),
            "parted": self.parted,
            "parted_step": self.parted_step,
        }


@dataclass(frozen=True)
class PlanCounterexample:
    """A plan-level difference: ``reason`` in words, the ``plan`` concerned (steps as
    ``{"step", "action", "args"}``, possibly none), the macro it blames (``(plan)`` when no
    macro is to blame) and, for a rejected expanded plan, the ``state`` before the rejected
    simple ``step`` (1-based)."""

    instance: str
    macro: str
    reason: str
    plan: tuple[dict[str, Any], ...] = ()
    state: tuple[str, ...] = ()
    origin: str = "plan level"
    step: int | None = None

    kind = "plan"

    # the transition's names, for readers of the single type this one replaces
    @property
    def only_macro(self) -> tuple[dict[str, Any], ...]:
        return self.plan

    @property
    def parted(self) -> str:
        return self.reason

    @property
    def parted_step(self) -> int | None:
        return self.step

    def to_json(self) -> dict[str, Any]:
        """The same keys as a transition's (the plan under ``only_macro``, the reason under
        ``parted``), so that readers of the JSON need one shape."""
        return {
            "kind": self.kind,
            "instance": self.instance,
            "macro": self.macro,
            "args": [],
            "state": list(self.state),
            "origin": self.origin,
            "only_macro": list(self.plan),
            "only_sequence": [],
            "parted": self.reason,
            "parted_step": self.step,
        }


Counterexample = Union[TransitionCounterexample, PlanCounterexample]  # noqa: UP007


@dataclass
class MacroSummary:
    """Per macro (or kept simple action): states compared, pairs compared, differences."""

    name: str
    sequence: str
    source: str
    kind: str = "macro"  # or "kept" (a simple action the macro encoding keeps)
    states: int = 0
    transitions: int = 0
    differences: int = 0

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "kind": self.kind,
            "sequence": self.sequence,
            "source": self.source,
            "states": self.states,
            "transitions": self.transitions,
            "differences": self.differences,
        }


@dataclass
class InstanceResult:
    """What was checked on one instance; ``status`` is ``ok``, ``different`` or ``timeout``."""

    file: str
    status: str = "ok"
    states: dict[str, int] = field(default_factory=dict)
    plan: dict[str, Any] = field(default_factory=dict)
    summaries: dict[str, MacroSummary] = field(default_factory=dict)
    counterexamples: list[Counterexample] = field(default_factory=list)
    differences: int = 0
    stats: dict[str, float] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "file": self.file,
            "status": self.status,
            "states": self.states,
            "plan": self.plan,
            "differences": self.differences,
            "stats": {k: round(v, 3) if isinstance(v, float) else v for k, v in self.stats.items()},
        }


@dataclass
class EquivalenceReport:
    """The answer of :func:`macrogen.check.check`. ``status`` is ``equivalent``,
    ``different`` or ``timeout`` (no difference found before the time ran out)."""

    base: tuple[str, ...]
    macro: tuple[str, ...]
    macros: tuple[MacroMap, ...]
    instances: list[InstanceResult]
    summaries: list[MacroSummary]
    counterexamples: list[Counterexample]
    options: CheckOptions
    seconds: float

    @property
    def differences(self) -> int:
        return sum(r.differences for r in self.instances)

    @property
    def status(self) -> str:
        if self.differences:
            return "different"
        if any(r.status == "timeout" for r in self.instances):
            return "timeout"
        return "equivalent"

    @property
    def exit_status(self) -> int:
        return {"equivalent": 0, "different": 1, "timeout": 3}[self.status]

    def stats(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for r in self.instances:
            for k, v in r.stats.items():
                out[k] = out.get(k, 0) + v
        return out

    def to_json(self) -> dict[str, Any]:
        o = self.options
        return {
            "status": self.status,
            "exit_status": self.exit_status,
            "base": list(self.base),
            "macro": list(self.macro),
            "options": {
                "depth": o.depth,
                "states": o.max_states,
                "perturb": o.perturb,
                "plans": o.plans,
                "max_horizon": o.max_horizon,
                "timeout": o.timeout,
                "plan_level": o.plan_level,
            },
            "macros": [s.to_json() for s in self.summaries],
            "instances": [r.to_json() for r in self.instances],
            "differences": self.differences,
            "counterexamples": [c.to_json() for c in self.counterexamples],
            "seconds": round(self.seconds, 3),
            "stats": {k: round(v, 3) for k, v in self.stats().items()},
        }
