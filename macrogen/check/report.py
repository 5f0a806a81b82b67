"""What the check returns: options, counterexamples, per-macro and per-instance results, the
report. Plain values (the worker processes send them back pickled); only the command line
prints them (:mod:`macrogen.commands.check`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Union

from macrogen.check.macromaps import MacroMap
from macrogen.check.proof import ProofReport, ProofStatus

__all__ = [
    "EXIT_STATUS",
    "CheckOptions",
    "Counterexample",
    "Coverage",
    "EquivalenceReport",
    "InstanceResult",
    "MacroSummary",
    "PlanCounterexample",
    "TransitionCounterexample",
    "Value",
    "Verdict",
]

Value = int | str


@dataclass(frozen=True)
class CheckOptions:
    """What to explore and how long to try.

    ``depth``/``max_states``: the breadth-first walk through the base encoding from each
    initial state (``depth`` None: no bound but ``max_states``, so that the walk visits every
    reachable state when there are at most that many). ``perturb``: states one fluent atom
    away from the explored ones, per instance. ``targets``: states per literal that the
    symbolic check finds different, made from the explored ones so that the literal differs
    (the atom removed or added). ``plans``: how many optimal plans of the macro encoding are
    validated.
    ``max_horizon``: the bound of the plan level (default: the instance's horizon constant,
    else 16). ``timeout``: seconds for the whole check. ``max_counterexamples``: how many are
    explained in full per macro (all differences are counted). ``fail_fast``: stop at the
    first difference. ``plan_level``: run the plan-level check at all.
    """

    depth: int | None = 2
    max_states: int = 300
    perturb: int = 0
    plans: int = 10
    max_horizon: int | None = None
    timeout: float | None = None
    jobs: int = 1
    max_counterexamples: int = 3
    fail_fast: bool = False
    plan_level: bool = True
    targets: int = 20


@dataclass(frozen=True)
class TransitionCounterexample:
    """A difference of one step from one state. ``kind``: ``transition`` (a macro or a kept
    action against its sequence) or ``concurrency`` (a step of the macro encoding with two
    actions where the base allows one). ``state`` is the start state as facts at time 0;
    successors are dicts with ``added``/``removed`` atoms relative to it (and the full
    ``state``); ``parted`` says in words where the sequence parts from the macro, at step
    ``parted_step`` (1-based) when there is one. ``reachable``: the state is reachable from
    an initial state (True: met on the walk or along a plan; False: the walk met every
    reachable state and not this one; None: not known, a perturbed or targeted state of a
    walk that stopped before the end)."""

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
    reachable: bool | None = True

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
            "reachable": self.reachable,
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
    reachable = True  # a plan runs from an initial state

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
            "reachable": True,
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
class Coverage:
    """The reachable states of one instance that were compared: ``visited`` (initial, walk,
    along plans); ``reachable`` is the number of reachable states when the walk met all of
    them (it stopped because no state was new: ``stopped`` is ``closed``), else None
    (``stopped`` at the ``depth`` or at the ``budget`` of states, or at the ``timeout``).
    ``exhaustive``: every reachable state was compared."""

    visited: int = 0
    reachable: int | None = None
    stopped: str = "depth"

    @property
    def exhaustive(self) -> bool:
        return self.reachable is not None and self.visited == self.reachable

    def to_json(self) -> dict[str, Any]:
        return {
            "visited": self.visited,
            "reachable": self.reachable,
            "exhaustive": self.exhaustive,
            "stopped": self.stopped,
        }


@dataclass
class InstanceResult:
    """What was checked on one instance; ``status`` is ``ok``, ``different`` (a difference
    on a reachable state or at the plan level) or ``timeout``. ``differences`` counts them
    all, ``unreachable`` those on states not known to be reachable."""

    file: str
    status: str = "ok"
    states: dict[str, int] = field(default_factory=dict)
    plan: dict[str, Any] = field(default_factory=dict)
    summaries: dict[str, MacroSummary] = field(default_factory=dict)
    counterexamples: list[Counterexample] = field(default_factory=list)
    differences: int = 0
    unreachable: int = 0
    coverage: Coverage = field(default_factory=Coverage)
    stats: dict[str, float] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "file": self.file,
            "status": self.status,
            "states": self.states,
            "coverage": self.coverage.to_json(),
            "plan": self.plan,
            "differences": self.differences,
            "unreachable": self.unreachable,
            "stats": {k: round(v, 3) if isinstance(v, float) else v for k, v in self.stats.items()},
        }


class Verdict(Enum):
    """The three answers of a check (and a time out). Exit statuses: :data:`EXIT_STATUS`."""

    PROVED = "PROVED"
    REACHABLE = "EQUIVALENT ON REACHABLE STATES"
    NOT_EQUIVALENT = "NOT EQUIVALENT"
    TIMEOUT = "TIME OUT"


# 2 is bad input (every command's)
EXIT_STATUS = {
    Verdict.PROVED: 0,
    Verdict.NOT_EQUIVALENT: 1,
    Verdict.TIMEOUT: 3,
    Verdict.REACHABLE: 4,
}


@dataclass
class EquivalenceReport:
    """The answer of :func:`macrogen.check.check`.

    ``verdict``: ``PROVED`` when the symbolic check proves every macro (and the rest of the
    macro encoding) and the instances show no difference; ``NOT EQUIVALENT`` when a
    reachable state or the plan level shows one; else ``EQUIVALENT ON REACHABLE STATES``
    (``exhaustive`` when every instance's walk visited all its reachable states), or
    ``TIME OUT`` when the time ran out first. ``status`` is the instances' part alone:
    ``equivalent``, ``different`` (on a reachable state or at the plan level) or
    ``timeout``."""

    base: tuple[str, ...]
    macro: tuple[str, ...]
    macros: tuple[MacroMap, ...]
    instances: list[InstanceResult]
    summaries: list[MacroSummary]
    counterexamples: list[Counterexample]
    options: CheckOptions
    seconds: float
    proof: ProofReport = field(default_factory=lambda: ProofReport((), error="not run"))

    @property
    def differences(self) -> int:
        return sum(r.differences for r in self.instances)

    @property
    def unreachable(self) -> int:
        """Differences on states not known to be reachable (perturbed or targeted)."""
        return sum(r.unreachable for r in self.instances)

    @property
    def status(self) -> str:
        if self.differences > self.unreachable:
            return "different"
        if any(r.status == "timeout" for r in self.instances):
            return "timeout"
        return "equivalent"

    @property
    def exhaustive(self) -> bool:
        return all(r.coverage.exhaustive for r in self.instances)

    @property
    def verdict(self) -> Verdict:
        if self.status == "different":
            return Verdict.NOT_EQUIVALENT
        if self.proof.status == ProofStatus.PROVED and not self.differences:
            return Verdict.PROVED
        if self.status == "timeout":
            return Verdict.TIMEOUT
        return Verdict.REACHABLE

    @property
    def contradiction(self) -> bool:
        """The symbolic check proves what a state disproves: a reading of the parser or
        the composer is wrong."""
        return self.proof.status == ProofStatus.PROVED and self.differences > 0

    @property
    def exit_status(self) -> int:
        return EXIT_STATUS[self.verdict]

    def stats(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for r in self.instances:
            for k, v in r.stats.items():
                out[k] = out.get(k, 0) + v
        return out

    def to_json(self) -> dict[str, Any]:
        o = self.options
        return {
            "verdict": self.verdict.value,
            "status": self.status,
            "exit_status": self.exit_status,
            "exhaustive": self.exhaustive,
            "base": list(self.base),
            "macro": list(self.macro),
            "options": {
                "depth": o.depth,
                "states": o.max_states,
                "perturb": o.perturb,
                "targets": o.targets,
                "plans": o.plans,
                "max_horizon": o.max_horizon,
                "timeout": o.timeout,
                "plan_level": o.plan_level,
            },
            "proof": self.proof.to_json(),
            "macros": [s.to_json() for s in self.summaries],
            "instances": [r.to_json() for r in self.instances],
            "differences": self.differences,
            "unreachable": self.unreachable,
            "counterexamples": [c.to_json() for c in self.counterexamples],
            "seconds": round(self.seconds, 3),
            "stats": {k: round(v, 3) for k, v in self.stats().items()},
        }
