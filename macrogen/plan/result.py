"""What the planner answers: a :class:`Plan` of :class:`PlanStep`, and its status."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any

__all__ = ["EXIT_STATUS", "Plan", "PlanStatus", "PlanStep", "Value", "action_text"]

Value = int | str


class PlanStatus(StrEnum):
    SOLVED = "solved"
    NO_PLAN = "no_plan"  # none up to the bound
    TIMEOUT = "timeout"


# The exit status of each outcome, shared by the command and the benchmark runner; a plan
# that does not replay on the encoding is an error of its own (macrogen.errors.PlanError: 4).
EXIT_STATUS = {PlanStatus.SOLVED: 0, PlanStatus.NO_PLAN: 1, PlanStatus.TIMEOUT: 3}


@dataclass(frozen=True)
class PlanStep:
    step: int
    action: str
    args: tuple[Value, ...]
    expands_to: tuple[tuple[str, tuple[Value, ...]], ...] | None = None

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"step": self.step, "action": self.action, "args": list(self.args)}
        if self.expands_to is not None:
            out["expands_to"] = [{"action": a, "args": list(args)} for a, args in self.expands_to]
        return out

    def __str__(self) -> str:
        return action_text(self.action, self.args)


def action_text(name: str, args: tuple[Value, ...]) -> str:
    """An action as clingo writes it: ``inc`` with no argument, not ``inc()``."""
    return f"{name}({','.join(map(str, args))})" if args else name


@dataclass(frozen=True)
class Plan:
    """The planner's answer. ``length`` is the number of steps of the plan that hold an
    action (the horizon's, for an optimal plan of an encoding without idle steps)."""

    status: PlanStatus
    optimal: bool
    length: int | None
    steps: tuple[PlanStep, ...]
    stats: dict[str, Any]
    lower_bound: int | None = None
    horizon: int | None = None

    @property
    def solved(self) -> bool:
        return self.status == PlanStatus.SOLVED

    @property
    def gap(self) -> float | None:
        """How far the plan's length is above the lower bound, as a fraction of the bound
        (0.0 at the bound, where the plan is proven optimal), or None without either."""
        if self.length is None or self.lower_bound is None:
            return None
        if self.lower_bound == 0:
            return 0.0 if self.length == 0 else None
        return (self.length - self.lower_bound) / self.lower_bound

    @property
    def expanded(self) -> list[tuple[str, tuple[Value, ...]]]:
        """The plan in simple actions: macro steps replaced by their expansion."""
        out: list[tuple[str, tuple[Value, ...]]] = []
        for s in self.steps:
            if s.expands_to is None:
                out.append((s.action, s.args))
            else:
                out.extend(s.expands_to)
        return out

    def to_json(self) -> dict[str, Any]:
        return {
            "status": str(self.status),
            "optimal": self.optimal,
            "length": self.length,
            "plan": [s.to_json() for s in self.steps],
            "stats": self.stats,
            "lower_bound": self.lower_bound,
            "gap": None if self.gap is None else round(self.gap, 4),
            "horizon": self.horizon,
        }

    @property
    def exit_status(self) -> int:
        return EXIT_STATUS[self.status]
