"""Plans as data (docs/domain.md) replayed in the simulator: the verdict on a plan.

In: an instance and a list of steps (macro steps with ``expands_to``). Out: a
:class:`Validation`: ok, the first illegal step, or the links left off their goal.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from macrogen.domains.articulated.instance import Instance
from macrogen.domains.articulated.simulator import apply
from macrogen.domains.articulated.states import IllegalAction, State, _wrong_links, initial_state

# -- plans ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class IllegalStep:
    """The first action of a plan that cannot be applied (or a step that is malformed).

    ``index`` is the position in the plan list, ``step`` the step number ``k``; for a macro
    step, ``part`` is the position of the failing action in its expansion.
    """

    index: int
    step: int | None
    action: str
    args: tuple[Any, ...]
    reason: str
    part: int | None = None

    def __str__(self) -> str:
        where = f"step {self.step}" if self.step is not None else f"entry {self.index}"
        if self.part is not None:
            where += f", action {self.part + 1} of its expansion"
        call = f"{self.action}({','.join(map(str, self.args))})"
        return f"{where}: {call} is not applicable: {self.reason}"


@dataclass(frozen=True)
class Validation:
    """The verdict on a plan: ``ok``, or the first illegal step, or the links left wrong."""

    illegal: IllegalStep | None
    wrong_links: tuple[int, ...]
    final_state: State | None
    actions: int

    @property
    def ok(self) -> bool:
        return self.illegal is None and not self.wrong_links

    def __str__(self) -> str:
        if self.illegal is not None:
            return str(self.illegal)
        if self.wrong_links:
            links = ", ".join(map(str, self.wrong_links))
            return f"the plan ends before the goal: links {links} are not at their goal angles"
        return f"valid plan ({self.actions} actions)"


def validate_plan(inst: Instance, steps: Sequence[Mapping[str, Any]]) -> Validation:
    """Apply a plan in the JSON shape of docs/domain.md from the initial state and judge it.

    Steps must have strictly increasing step numbers (at most one action per step, idle
    steps allowed); a step with ``expands_to`` is a macro, whose expansion is applied in order.
    """
    state = initial_state(inst)
    previous = -1
    actions = 0
    for index, entry in enumerate(steps):
        shape = _step_shape(entry, previous)
        if isinstance(shape, IllegalStep):
            return Validation(_at(shape, index), (), state, actions)
        step, parts, macro = shape
        for part, (action, args) in enumerate(parts):
            try:
                state = apply(inst, state, action, args)
            except IllegalAction as err:
                illegal = IllegalStep(
                    index, step, action, tuple(args), err.reason, part if macro else None
                )
                return Validation(illegal, (), state, actions)
            actions += 1
        previous = step
    return Validation(None, _wrong_links(inst, state), state, actions)


def _at(illegal: IllegalStep, index: int) -> IllegalStep:
    return IllegalStep(index, illegal.step, illegal.action, illegal.args, illegal.reason)


def _step_shape(
    entry: Any, previous: int
) -> tuple[int, list[tuple[str, Sequence[Any]]], bool] | IllegalStep:
    """Check the shape of one plan entry; return (step, [(action, args)], is_macro)."""

    def bad(reason: str, step: int | None = None) -> IllegalStep:
        name = entry.get("action", "?") if isinstance(entry, Mapping) else "?"
        args = entry.get("args", ()) if isinstance(entry, Mapping) else ()
        if not isinstance(args, Sequence) or isinstance(args, str):
            args = ()
        return IllegalStep(0, step, str(name), tuple(args), f"malformed step: {reason}")

    if not isinstance(entry, Mapping):
        return bad("a step is an object with 'step', 'action' and 'args'")
    step = entry.get("step")
    if not isinstance(step, int) or isinstance(step, bool) or step < 0:
        return bad(f"the step number must be an integer >= 0, not {step!r}")
    if step <= previous:
        reason = "two actions at one step" if step == previous else f"it comes after {previous}"
        return bad(reason, step)
    if "expands_to" not in entry:
        parts = [entry]
    else:
        parts = entry["expands_to"]
        if not isinstance(parts, Sequence) or not parts:
            return bad("'expands_to' must be a non-empty list of actions", step)
    out: list[tuple[str, Sequence[Any]]] = []
    for part in parts:
        if not isinstance(part, Mapping):
            return bad("an action is an object with 'action' and 'args'", step)
        action, args = part.get("action"), part.get("args")
        if not isinstance(action, str) or not isinstance(args, Sequence) or isinstance(args, str):
            return bad("an action needs a name 'action' and a list 'args'", step)
        out.append((action, args))
    return step, out, "expands_to" in entry
