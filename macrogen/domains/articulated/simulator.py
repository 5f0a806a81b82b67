"""Applying actions: ``applicable``, ``apply`` and ``successors``.

In: an instance, a state and an action with its arguments. Out: the reason it does not apply,
or the next state; every applicable action with its next state.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

from macrogen.domains.articulated.instance import Instance, SimpleInstance, _Args
from macrogen.domains.articulated.rules import (
    _EXTENDED_EFFECTS,
    _EXTENDED_REASONS,
    _simple_effect,
    _simple_reason,
)
from macrogen.domains.articulated.states import (
    EXTENDED_ACTIONS,
    GRIPPERS,
    SIMPLE_ACTIONS,
    ExtendedState,
    IllegalAction,
    SimpleState,
    State,
)


def applicable(inst: Instance, state: State, action: str, args: Sequence[Any]) -> str | None:
    """``None`` when ``action(args)`` can be applied in ``state``, else the reason in words."""
    table = SIMPLE_ACTIONS if isinstance(inst, SimpleInstance) else EXTENDED_ACTIONS
    if action not in table:
        return f"{action} is not an action of the {inst.model} model"
    if len(args) != table[action]:
        return f"{action} takes {table[action]} arguments, not {len(args)}"
    for arg in args:
        if not isinstance(arg, int) or isinstance(arg, bool):
            return f"the arguments of {action} must be integers, not {arg!r}"
    return _reason(inst, state, action, tuple(args))


def _reason(inst: Instance, state: State, action: str, args: _Args) -> str | None:
    """The failing precondition of an action whose name and arguments are well formed."""
    if isinstance(inst, SimpleInstance):
        assert isinstance(state, SimpleState)
        return _simple_reason(inst, state, args)
    assert isinstance(state, ExtendedState)
    return _EXTENDED_REASONS[action](inst, state, args)


def apply(inst: Instance, state: State, action: str, args: Sequence[Any]) -> State:
    """The state after ``action(args)``; raise :class:`IllegalAction` when it is not applicable."""
    reason = applicable(inst, state, action, args)
    if reason is not None:
        raise IllegalAction(reason)
    return _effect(inst, state, action, tuple(args))


def _effect(inst: Instance, state: State, action: str, args: _Args) -> State:
    """The effect of an action already known to be applicable."""
    if isinstance(inst, SimpleInstance):
        assert isinstance(state, SimpleState)
        return _simple_effect(inst, state, args)
    assert isinstance(state, ExtendedState)
    return _EXTENDED_EFFECTS[action](inst, state, args)


def successors(inst: Instance, state: State) -> Iterator[tuple[str, _Args, State]]:
    """Every applicable action in ``state`` with the state it leads to.

    Candidates are enumerated from the static preconditions alone (``J2 = J1 - 1``; joint J
    connects links J and J+1; the old angle is the current one, the new one a neighbour), a
    superset of the applicable actions; the preconditions of :func:`applicable` then decide.
    """
    for action, args in _candidates(inst, state):
        if _reason(inst, state, action, args) is None:
            yield action, args, _effect(inst, state, action, args)


def _candidates(inst: Instance, state: State) -> Iterator[tuple[str, _Args]]:
    g = inst.granularity
    if isinstance(inst, SimpleInstance):
        for j1 in range(1, inst.links + 1):
            old = state.angles[j1 - 1]
            for new in dict.fromkeys(((old + g) % 360, (old - g) % 360)):
                yield "changeAngleF", (j1, j1 - 1, new, old)
        return
    for joint in inst.joints:
        for link in (joint, joint + 1):
            for gripper in GRIPPERS:
                yield "move_link_to_central", (link, joint, gripper)
        for l1, l2 in ((joint, joint + 1), (joint + 1, joint)):
            for g1, g2 in ((0, 1), (1, 0)):
                yield "take_links_to_move", (l1, l2, joint, g1, g2)
                yield "release_links", (l1, l2, joint, g1, g2)
                old = state.angles[l1 - 1]
                for new in dict.fromkeys(((old + g) % 360, (old - g) % 360)):
                    yield "changeAngle", (l1, l2, joint, new, old, g1, g2)
