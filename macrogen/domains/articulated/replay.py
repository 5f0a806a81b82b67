"""A plan file replayed in the simulator: at which step and why it fails, or that it works.

In: an instance and a :class:`~macrogen.domains.planfile.PlanFile` (macro steps carry their
``expands_to``). Out: a :class:`~macrogen.domains.PlanCheck`.
"""

from __future__ import annotations

from macrogen.domains import PlanCheck
from macrogen.domains.articulated.instance import Instance, SimpleInstance
from macrogen.domains.articulated.plans import validate_plan
from macrogen.domains.articulated.states import EXTENDED_ACTIONS, SIMPLE_ACTIONS
from macrogen.domains.planfile import PlanFile, read_plan_file


def actions_of(inst: Instance) -> dict[str, int]:
    """The model's actions and their numbers of arguments (the time step not counted)."""
    return dict(SIMPLE_ACTIONS if isinstance(inst, SimpleInstance) else EXTENDED_ACTIONS)


def replay_file(inst: Instance, plan_path: str) -> PlanCheck:
    """Read ``plan_path`` (JSON, clingo's output or facts) and replay it on ``inst``."""
    return replay(inst, read_plan_file(plan_path, actions_of(inst)))


def replay(inst: Instance, plan: PlanFile) -> PlanCheck:
    """Apply the plan from the initial state; the first illegal step, or the goal's verdict."""
    verdict = validate_plan(inst, list(plan.steps))
    steps = len(plan.steps)
    if verdict.illegal is not None:
        index = verdict.illegal.index
        where = plan.places[index] if index < len(plan.places) else None
        return PlanCheck(plan.file, steps, verdict.actions, str(verdict.illegal), where, plan.notes)
    if verdict.wrong_links:
        assert verdict.final_state is not None
        angles = verdict.final_state.angles
        wrong = ", ".join(
            f"link {link} at {angles[link - 1]}, not {inst.goal[link - 1]}"
            for link in verdict.wrong_links
        )
        failure = f"every step applies, but the goal does not hold at the end: {wrong}"
        return PlanCheck(plan.file, steps, verdict.actions, failure, None, plan.notes)
    return PlanCheck(plan.file, steps, verdict.actions, None, None, plan.notes)
