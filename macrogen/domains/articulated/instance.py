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
    """An instance of the extended model: joints ``1..links-1``, two grippers free at time 0.

    ``centre`` is the joint in the centre of the workspace at time 0, or ``None``.
    """

    centre: int | None = None
    timemax: int = 10
    model: ClassVar[Model] = "extended"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.centre is not None and not 1 <= self.centre < self.links:
            raise ValueError(f"the centred joint {self.centre} is not a joint 1..{self.links - 1}")
        if self.timemax < 0:
            raise ValueError(f"timemax must not be negative, not {self.timemax}")

    @property
    def joints(self) -> tuple[int, ...]:
        """Joint ``J`` joins links ``J`` and ``J + 1``."""
        return tuple(range(1, self.links))


Instance: TypeAlias = SimpleInstance | ExtendedInstance


def _steps(inst: Instance, link: int, angle: int) -> int:
    """The goal turn of ``link`` in steps (mod n), from its initial angle to ``angle``."""
    return ((angle - inst.initial[link - 1]) // inst.granularity) % inst.angle_count


def _goal_turns(inst: Instance) -> tuple[int | None, ...]:
    """Per link: how many steps (mod n) its absolute angle must turn, or ``None``."""
    return tuple(
        None if wanted is None else _steps(inst, link, wanted)
        for link, wanted in enumerate(inst.goal, start=1)
    )
