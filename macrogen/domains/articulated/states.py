"""The states of the simulator, the actions of each model, and the goal test.

In: an instance. Out: its initial state; whether a state satisfies its goal.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TypeAlias

from macrogen.domains.articulated.instance import GRIPPERS, Instance, SimpleInstance

SIMPLE_ACTIONS: Mapping[str, int] = {"changeAngleF": 4}
"""The simple model's action and its number of arguments."""

EXTENDED_ACTIONS: Mapping[str, int] = {
    "move_link_to_central": 3,
    "take_links_to_move": 5,
    "changeAngle": 7,
    "release_links": 5,
}
"""The extended model's actions and their numbers of arguments."""


@dataclass(frozen=True)
class SimpleState:
    """A state of the simple model: the absolute angle of every link (link 1 first)."""

    angles: tuple[int, ...]


@dataclass(frozen=True)
class ExtendedState:
    """A state of the extended model: the fluents of docs/domain.md.

    ``grasped`` holds pairs ``(gripper, link)``; ``centre`` is the joint in the centre or None.
    """

    angles: tuple[int, ...]
    centre: int | None
    free: frozenset[int]
    grasped: frozenset[tuple[int, int]]
    in_hand: frozenset[int]


State: TypeAlias = SimpleState | ExtendedState


class IllegalAction(Exception):
    """An action that is not applicable in a state; ``reason`` says which precondition fails."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


def initial_state(inst: Instance) -> State:
    """The state at time 0."""
    if isinstance(inst, SimpleInstance):
        return SimpleState(inst.initial)
    holding = {gripper for gripper, _ in inst.grasped}
    return ExtendedState(
        inst.initial,
        inst.centre,
        frozenset(GRIPPERS) - holding,
        frozenset(inst.grasped),
        frozenset(link for _, link in inst.grasped),
    )


def goal_reached(inst: Instance, state: State) -> bool:
    """Whether every goal of the instance holds in ``state``."""
    return not _wrong_links(inst, state)


def _wrong_links(inst: Instance, state: State) -> tuple[int, ...]:
    return tuple(
        link
        for link, wanted in enumerate(inst.goal, start=1)
        if wanted is not None and state.angles[link - 1] != wanted
    )


def _one_step(inst: Instance, new: int, old: int) -> bool:
    """``new`` is one rotation from ``old``: ``(new - old) mod 360`` is ``g`` or ``360 - g``."""
    return (new - old) % 360 in (inst.granularity, 360 - inst.granularity)


def _angle_reason(inst: Instance, state: State, link: int, new: int, old: int) -> str | None:
    for angle in (new, old):
        if angle not in inst.angles:
            return f"{angle} is not an angle of the instance"
    current = state.angles[link - 1]
    if current != old:
        return f"link {link} is at angle {current}, not {old}"
    if not _one_step(inst, new, old):
        return f"angle {new} is not one step of {inst.granularity} from {old}"
    return None


def _turn(angles: tuple[int, ...], links: Iterable[int], by: int) -> tuple[int, ...]:
    moved = set(links)
    return tuple((a + by) % 360 if link in moved else a for link, a in enumerate(angles, start=1))
