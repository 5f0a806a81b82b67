"""Instances of the two models: the links, the angles, the initial state and the goal.

In: numbers (links, angle count, angles in degrees). Out: frozen, checked dataclasses.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Literal, TypeAlias

Model: TypeAlias = Literal["simple", "extended"]
_Args = tuple[int, ...]

# =============================================================================================
# Instances


@dataclass(frozen=True)
class _InstanceBase:
    """What both models share: ``links`` links, ``angle_count`` orientations, angles in degrees.

    ``initial[i]`` is the absolute angle of link ``i + 1`` at time 0 and ``goal[i]`` the wanted
    one, or ``None`` when the instance leaves link ``i + 1`` free (partial goals).
    """

    links: int
    angle_count: int
    initial: tuple[int, ...]
    goal: tuple[int | None, ...]

    model: ClassVar[Model]

    def __post_init__(self) -> None:
        if self.links < 2:
            raise ValueError(f"a chain needs at least 2 links, not {self.links}")
        if self.angle_count < 2 or 360 % self.angle_count:
            raise ValueError(f"{self.angle_count} angles do not divide 360 degrees in steps")
        if len(self.initial) != self.links or len(self.goal) != self.links:
            raise ValueError(f"need one initial angle and one goal entry for each of {self.links}")
        allowed = set(self.angles)
        for link, angle in enumerate(self.initial, start=1):
            if angle not in allowed:
                raise ValueError(f"initial angle {angle} of link {link} is not an angle")
        for link, wanted in enumerate(self.goal, start=1):
            if wanted is not None and wanted not in allowed:
                raise ValueError(f"goal angle {wanted} of link {link} is not an angle")

    @property
    def granularity(self) -> int:
        """The step ``g = 360 / n`` of one rotation, in degrees."""
        return 360 // self.angle_count

    @property
    def angles(self) -> tuple[int, ...]:
        """The allowed orientations ``0, g, ..., 360 - g``."""
        return tuple(range(0, 360, self.granularity))

    @property
    def goal_links(self) -> tuple[int, ...]:
        """The links that have a goal, in increasing order."""
        return tuple(link for link, a in enumerate(self.goal, start=1) if a is not None)


@dataclass(frozen=True)
class SimpleInstance(_InstanceBase):
    """An instance of the simple model (the Standard strategy): links hang from a fixed base."""

    timemax: int = 1
    model: ClassVar[Model] = "simple"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.timemax < 0:
            raise ValueError(f"timemax must not be negative, not {self.timemax}")


@dataclass(frozen=True)
class ExtendedInstance(_InstanceBase):
    """An instance of the extended model: joints ``1..links-1``, two grippers.

    ``centre`` is the joint in the centre of the workspace at time 0, or ``None``.
    ``grasped`` holds the pairs ``(gripper, link)`` held at time 0: none (the published
    format: both grippers free), or both grippers holding the two links of the centred joint
    (a state in the middle of a session, as a robot observes it between two actions).
    """

    centre: int | None = None
    timemax: int = 10
    grasped: tuple[tuple[int, int], ...] = ()
    model: ClassVar[Model] = "extended"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.centre is not None and not 1 <= self.centre < self.links:
            raise ValueError(f"the centred joint {self.centre} is not a joint 1..{self.links - 1}")
        if self.timemax < 0:
            raise ValueError(f"timemax must not be negative, not {self.timemax}")
        if tuple(sorted(self.grasped)) != self.grasped:
            raise ValueError(f"the grasps {self.grasped} must be sorted by gripper")
        reason = grasp_problem(self.links, self.centre, self.grasped)
        if reason is not None:
            raise ValueError(reason)

    @property
    def held(self) -> bool:
        """Whether both grippers hold the links of the centred joint at time 0."""
        return bool(self.grasped)

    @property
    def joints(self) -> tuple[int, ...]:
        """Joint ``J`` joins links ``J`` and ``J + 1``."""
        return tuple(range(1, self.links))


Instance: TypeAlias = SimpleInstance | ExtendedInstance

GRIPPERS = (0, 1)


def grasp_problem(
    links: int, centre: int | None, grasped: tuple[tuple[int, int], ...]
) -> str | None:
    """Why grasps ``(gripper, link)`` at time 0 cannot be a state of the model, or None.

    Only ``take_links_to_move`` grasps, both grippers at once, the two links of the centred
    joint; nothing can move the centre while they hold (a move needs a free gripper), and
    only ``release_links`` lets go, of both at once. So a state holds nothing, or both links
    of the centred joint: one gripper alone could never be freed by any action.
    """
    if not grasped:
        return None
    grippers = [g for g, _ in grasped]
    held = [link for _, link in grasped]
    for gripper, link in grasped:
        if gripper not in GRIPPERS:
            return f"gripper {gripper} does not exist (the grippers are 0 and 1)"
        if not 1 <= link <= links:
            return f"gripper {gripper} holds link {link}, which is not a link 1..{links}"
    if len(set(grippers)) < len(grippers):
        return f"gripper {grippers[0]} holds two links, {held[0]} and {held[1]}"
    if len(set(held)) < len(held):
        return f"link {held[0]} is held by both grippers"
    if len(grasped) != 2:
        gripper, link = grasped[0]
        return (
            f"gripper {gripper} holds link {link} alone: no action frees one gripper "
            "(release_links lets go of two links, both held)"
        )
    low, high = sorted(held)
    if centre is None:
        return (
            f"the grippers hold links {low} and {high}, but no joint is in the centre "
            "(they can only hold the two links of the centred joint)"
        )
    if (low, high) != (centre, centre + 1):
        return (
            f"the grippers hold links {low} and {high}, not the links {centre} and "
            f"{centre + 1} of the centred joint {centre}"
        )
    return None


def _steps(inst: Instance, link: int, angle: int) -> int:
    """The goal turn of ``link`` in steps (mod n), from its initial angle to ``angle``."""
    return ((angle - inst.initial[link - 1]) // inst.granularity) % inst.angle_count


def _goal_turns(inst: Instance) -> tuple[int | None, ...]:
    """Per link: how many steps (mod n) its absolute angle must turn, or ``None``."""
    return tuple(
        None if wanted is None else _steps(inst, link, wanted)
        for link, wanted in enumerate(inst.goal, start=1)
    )
