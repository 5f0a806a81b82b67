"""Planning in stages (goal serialisation): a satisficing planner that grounds small horizons.

The horizon of a plan is what grounding pays for: at the study's larger sizes the optimal
planner spends its time grounding 40 to 70 steps. Planning the goal a few entries at a time,
each stage from the state the plans before it reached, grounds only the horizon of one stage.
Each stage is planned as :func:`macrogen.plan.plan` plans (optimal for its part of the goal by
default), so a stage never undoes a goal entry of the stages before it for nothing; the whole
plan need not be optimal, and is reported with its gap to the lower bound (``optimal`` only
when its length is that bound).

In: the encoding, one instance, a :class:`Stager` (a domain plugin that can write the state a
plan reaches as an instance with part of the goal) and how many goal entries a stage adds.
Out: a :class:`~macrogen.plan.result.Plan` whose steps are the stages' plans one after
another, **replayed on the encoding with the original instance** before it is returned (a plan
that does not replay is a :class:`~macrogen.errors.PlanError`), with ``stats["stages"]``.

The stages' own plans are not replayed (``plan(..., replay_plan=False)``): the final replay
fixes exactly the actions of every stage, one after another, on the user's encoding with the
original instance and its whole goal, so a stage's plan that is not one of the encoding's
makes that replay fail and nothing is reported; the simulator, which writes each next stage's
state, also applies every stage's plan. Replaying each stage as well would check nothing more
and costs a grounding of the stage's horizon each time. For the same reason the knowledge files
are selected once (their selection reads the encoding, which the stages share).
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Protocol

from macrogen.asp.solving import Deadline
from macrogen.errors import InputError, PlanError
from macrogen.plan.result import Plan, PlanStatus, PlanStep, Value

__all__ = ["Stager", "plan_in_stages"]


class Stager(Protocol):
    """What a domain offers for goal serialisation (the articulated plugin does)."""

    def goal_count(self, path: str) -> int:
        """How many goal entries the instance has (a stage adds some of them, in order)."""
        ...

    def stage(self, path: str, steps: Sequence[tuple[str, tuple[Value, ...]]], goals: int) -> str:
        """The text of an instance: the state that ``steps`` (simple actions, one a step)
        reach from the instance's initial state, with the first ``goals`` goal entries."""
        ...


def plan_in_stages(
    encoding: Sequence[str],
    instance: str,
    stager: Stager,
    per_stage: int,
    *,
    timeout: float | None = None,
    **options: Any,
) -> Plan:
    """Plan ``instance`` ``per_stage`` goal entries at a time (see the module's docstring);
    ``options`` are :func:`macrogen.plan.plan`'s, for every stage."""
    from macrogen.plan import plan

    if per_stage < 1:
        raise InputError(f"a stage adds at least one goal entry, not {per_stage}")
    _check_simple_actions(encoding, instance, options)
    deadline = Deadline(timeout)
    options = _selected(encoding, options)
    total = stager.goal_count(instance)
    steps: list[PlanStep] = []
    simple: list[tuple[str, tuple[Value, ...]]] = []
    stages: list[dict[str, Any]] = []
    goals = 0
    with tempfile.TemporaryDirectory(prefix="macrogen-stages-") as tmp:
        while not stages or goals < total:
            goals = min(total, goals + per_stage)
            path = Path(tmp) / f"stage_{len(stages) + 1}.lp"
            path.write_text(stager.stage(instance, simple, goals), encoding="utf-8")
            left = deadline.left()
            if left is not None and left <= 0:
                return _timed_out(deadline, stages, options)
            part = plan(list(encoding), str(path), timeout=left, replay_plan=False, **options)
            stages.append(_stage_stats(part, goals))
            if part.status == PlanStatus.TIMEOUT:
                return _timed_out(deadline, stages, options)
            if not part.solved:
                raise PlanError(
                    f"stage {len(stages)} (goal entries 1..{goals}) has no plan from the state "
                    "the stages before it reached: planning in stages is incomplete where a "
                    "stage can lead into a dead end; plan without --stages"
                )
            offset = 1 + max((s.step for s in steps), default=-1)
            steps += [PlanStep(offset + s.step, s.action, s.args, s.expands_to) for s in part.steps]
            simple += part.expanded
    return _whole(encoding, instance, steps, stages, deadline, options)


def _check_simple_actions(encoding: Sequence[str], instance: str, options: dict[str, Any]) -> None:
    """The stages' plans are put together and replayed as simple actions: an encoding that
    cannot choose them (macros only) is refused before any stage is planned."""
    from macrogen.plan import load_program

    program = load_program(
        list(encoding), [instance], options.get("dialects"), options.get("constants")
    )
    if program.macros and all(n in program.macros for n, _ in program.actions):
        raise InputError(
            "--stages replays the stages' plans as simple actions, which this macros-only "
            "encoding cannot choose: plan it without --stages, or use the encoding with the "
            "simple actions too"
        )


def _selected(encoding: Sequence[str], options: dict[str, Any]) -> dict[str, Any]:
    """``options`` with the knowledge files selected, once for every stage."""
    if options.get("knowledge") is not True:
        return options
    from macrogen.plan.knowledge import select

    chosen = select(list(encoding), list(options.get("constants") or {}))
    return {**options, "knowledge": chosen}


def _stage_stats(part: Plan, goals: int) -> dict[str, Any]:
    return {
        "goals": goals,
        "status": str(part.status),
        "length": part.length,
        "optimal": part.optimal,
        "total_s": part.stats.get("total_s"),
        "ground_s": part.stats.get("ground_s"),
        "solve_s": part.stats.get("solve_s"),
        "horizons": part.stats.get("horizons"),
    }


def _timed_out(deadline: Deadline, stages: list[dict[str, Any]], options: dict[str, Any]) -> Plan:
    stats = _stats(deadline, stages, options)
    return Plan(PlanStatus.TIMEOUT, False, None, (), stats)


def _stats(deadline: Deadline, stages: list[dict[str, Any]], options: dict[str, Any]) -> dict:
    seconds = [s["total_s"] or 0.0 for s in stages]
    return {
        "ground_s": None,
        "solve_s": None,
        "total_s": round(deadline.elapsed(), 4),
        "horizons": len(stages),
        "trace": [],
        "mode": f"{options.get('mode', 'incremental')}, in {len(stages)} stages",
        "start_horizon": options.get("start_horizon", 0),
        "stages": stages,
        "stages_s": round(sum(seconds), 4),
        "satisficing": True,
        "knowledge": _knowledge_stats(options.get("knowledge")),
    }


def _knowledge_stats(known: Any) -> dict[str, Any]:
    """What every stage loaded besides the encoding (the selection made once), as a plan
    says it (``stats["knowledge"]``)."""
    if hasattr(known, "to_json"):
        out: dict[str, Any] = known.to_json()
        return out
    return {"model": None, "added": [], "reason": "none added: not asked for"}


def _whole(
    encoding: Sequence[str],
    instance: str,
    steps: list[PlanStep],
    stages: list[dict[str, Any]],
    deadline: Deadline,
    options: dict[str, Any],
) -> Plan:
    """The stages' plans as one plan, replayed on the encoding with the original instance."""
    from macrogen.plan import _lower_bound, load_program
    from macrogen.plan.replay import replay_expansion

    began = deadline.elapsed()
    program = load_program(
        list(encoding), [instance], options.get("dialects"), options.get("constants")
    )
    constants = [x for k, v in (options.get("constants") or {}).items() for x in ("-c", f"{k}={v}")]
    if not replay_expansion(program, steps, constants):
        raise PlanError(
            "the plan in stages cannot be replayed: the encoding has no choice rules for its "
            "simple actions"
        )
    lower = _lower_bound(program, options.get("lower_bound"))
    length = len({s.step for s in steps})
    optimal = lower is not None and length == lower
    stats = {**_stats(deadline, stages, options), "replay_s": round(deadline.elapsed() - began, 4)}
    return Plan(
        PlanStatus.SOLVED,
        optimal,
        length,
        tuple(steps),
        stats,
        lower_bound=lower,
        horizon=length,
    )
