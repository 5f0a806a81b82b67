"""Plan, act, observe, re-plan: the study's architecture closed in a loop.

In: the encoding files, an instance, a :class:`~.world.World` (the simulated one by default,
with faults) and the planner's options. Out: an :class:`Execution` report: the executed
actions, the faults, the plans made (the first and the re-plans) with their time, and the
final state (goal reached, or why not).

The loop: the observed state becomes a knowledge base (an instance file in a temporary
directory: the observed angles, centre and grasps, the instance's goal), which is validated
and given to the goal checker; when the goal holds the run ends. Otherwise the next action of
the current plan (macro steps expanded into their simple actions) is executed, and the state
observed after it is compared with the one the plan expected (the simulator applied to the
previous observation). When they differ the run re-plans from the new knowledge base, with
:func:`macrogen.plan.plan` from the domain's lower bound.
"""

from __future__ import annotations

import random
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from macrogen.domains.articulated.instance import ExtendedInstance, Instance, SimpleInstance
from macrogen.domains.articulated.io import write_instance
from macrogen.domains.articulated.optima import optimum
from macrogen.domains.articulated.plugin import check_instance, lower_bound
from macrogen.domains.articulated.simulator import apply
from macrogen.domains.articulated.states import (
    ExtendedState,
    IllegalAction,
    State,
    goal_reached,
)
from macrogen.domains.articulated.world import (
    FaultEvent,
    SimulatedWorld,
    World,
    schedule,
)
from macrogen.errors import InputError

__all__ = ["Execution", "PlanMade", "Step", "execute", "execute_files", "state_instance"]

Call = tuple[str, tuple[int, ...]]


@dataclass(frozen=True)
class Step:
    """One executed action, the state the plan expected after it and the one observed."""

    index: int
    action: str
    args: tuple[int, ...]
    expected: State
    observed: State

    @property
    def departed(self) -> bool:
        return self.expected != self.observed


@dataclass(frozen=True)
class PlanMade:
    """A plan made from the knowledge base observed after ``after`` actions (-1: at the start)."""

    after: int
    status: str
    length: int | None
    actions: int
    seconds: float
    optimal: bool


@dataclass
class Execution:
    """What happened: the steps, the faults, the plans, and how it ended."""

    inst: Instance
    steps: list[Step] = field(default_factory=list)
    faults: list[FaultEvent] = field(default_factory=list)
    plans: list[PlanMade] = field(default_factory=list)
    final: State | None = None
    goal_reached: bool = False
    reason: str = ""

    @property
    def planning_s(self) -> float:
        return sum(p.seconds for p in self.plans)

    def to_json(self) -> dict[str, Any]:
        return {
            "goal_reached": self.goal_reached,
            "reason": self.reason,
            "executed": [
                {"index": s.index, "action": s.action, "args": list(s.args), "departed": s.departed}
                for s in self.steps
            ],
            "faults": [{"after": f.after, "kind": f.kind, "detail": f.detail} for f in self.faults],
            "plans": [vars(p) for p in self.plans],
            "replans": max(0, len(self.plans) - 1),
            "planning_s": round(self.planning_s, 4),
            "final_state": None if self.final is None else state_json(self.final),
        }


def state_json(state: State) -> dict[str, Any]:
    out: dict[str, Any] = {"angles": list(state.angles)}
    if isinstance(state, ExtendedState):
        out["centre"] = state.centre
        out["grasped"] = [list(pair) for pair in sorted(state.grasped)]
    return out


def state_instance(inst: Instance, state: State) -> Instance:
    """The knowledge base of an observed state: the state at time 0, the instance's goal."""
    if isinstance(inst, SimpleInstance):
        return SimpleInstance(inst.links, inst.angle_count, state.angles, inst.goal, inst.timemax)
    assert isinstance(state, ExtendedState)
    return ExtendedInstance(
        inst.links,
        inst.angle_count,
        state.angles,
        inst.goal,
        state.centre,
        inst.timemax,
        tuple(sorted(state.grasped)),
    )


def _plan(
    encoding: Sequence[str], kb: Path, after: int, options: dict[str, Any], run: Execution
) -> list[Call] | None:
    from macrogen.plan import plan

    result = plan(list(encoding), [str(kb)], lower_bound=lower_bound, **options)
    calls = [(a, tuple(int(x) for x in xs)) for a, xs in result.expanded]
    seconds = float(result.stats["total_s"])
    run.plans.append(
        PlanMade(after, result.status, result.length, len(calls), seconds, result.optimal)
    )
    if not result.solved:
        why = "no plan up to the maximum horizon" if result.status == "no_plan" else "time out"
        run.reason = f"planning from the state after {after + 1} actions failed: {why}"
        return None
    return calls


def _knowledge(inst: Instance, state: State, directory: Path, count: int) -> Path:
    """Write the observed state as an instance file and validate it with the plugin."""
    path = directory / f"kb_{count:04d}.lp"
    path.write_text(write_instance(state_instance(inst, state)), encoding="utf-8")
    _, verdict = check_instance(str(path))
    if not verdict.ok:
        first = verdict.problems[0]
        raise InputError(f"the observed state is not a consistent knowledge base: {first}")
    return path


def execute(
    encoding: Sequence[str],
    inst: Instance,
    world: World,
    plan_options: dict[str, Any] | None = None,
    max_actions: int | None = None,
) -> Execution:
    """Run the loop of the module's docstring until the goal holds or planning fails."""
    options = {"start_horizon": "auto", "timeout": 60.0, **(plan_options or {})}
    limit = max_actions if max_actions is not None else 20 * (optimum(inst) + 5)
    run = Execution(inst)
    with tempfile.TemporaryDirectory(prefix="macrogen-execute-") as tmp:
        observed = world.observe()
        kb = _knowledge(inst, observed, Path(tmp), 0)
        queue: list[Call] | None = None
        while not goal_reached(inst, observed):
            if queue is None or not queue:
                queue = _plan(encoding, kb, len(run.steps) - 1, options, run)
                if queue is None:
                    break
            if len(run.steps) >= limit:
                run.reason = f"stopped after {limit} actions without reaching the goal"
                break
            action, args = queue.pop(0)
            expected = apply(inst, observed, action, args)
            try:
                world.execute(action, args)
            except IllegalAction as err:
                run.reason = f"the world refused {action}({','.join(map(str, args))}): {err}"
                break
            observed = world.observe()
            run.steps.append(Step(len(run.steps), action, args, expected, observed))
            kb = _knowledge(inst, observed, Path(tmp), len(run.steps))
            if expected != observed:
                queue = None  # the world departed from the plan: re-plan from what is observed
    if isinstance(world, SimulatedWorld):
        run.faults = list(world.events)
    run.final = observed
    run.goal_reached = goal_reached(inst, observed)
    if run.goal_reached:
        run.reason = "the goal holds"
    return run


def execute_files(
    encoding: list[str],
    inst: Instance,
    *,
    faults: int,
    seed: int,
    plan_options: dict[str, Any],
) -> Execution:
    """:func:`execute` in a simulated world with ``faults`` faults drawn with ``seed``."""
    rng = random.Random(seed)
    world = SimulatedWorld(inst, schedule(faults, optimum(inst), rng), rng)
    return execute(encoding, inst, world, plan_options)
