"""The preconditions (as reasons in words) and effects of every action of both models.

In: an instance, a state and well-formed arguments. Out: the failing precondition or None;
the next state.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

from macrogen.domains.articulated.instance import ExtendedInstance, SimpleInstance, _Args
from macrogen.domains.articulated.states import (
    GRIPPERS,
    ExtendedState,
    SimpleState,
    _angle_reason,
    _turn,
)

# -- the simple model -------------------------------------------------------------------------


def _simple_reason(inst: SimpleInstance, state: SimpleState, args: _Args) -> str | None:
    j1, j2, new, old = args
    if not 1 <= j1 <= inst.links:
        return f"link {j1} does not exist"
    if j2 != j1 - 1:
        return f"link {j1} is linked to {j1 - 1}, not to {j2}"
    return _angle_reason(inst, state, j1, new, old)


def _simple_effect(inst: SimpleInstance, state: SimpleState, args: _Args) -> SimpleState:
    j1, _j2, new, old = args
    return SimpleState(_turn(state.angles, range(j1, inst.links + 1), new - old))


# -- the extended model -----------------------------------------------------------------------


def _connected(inst: ExtendedInstance, joint: int, link: int) -> bool:
    return 1 <= joint < inst.links and link in (joint, joint + 1)


def _objects_reason(
    inst: ExtendedInstance, links: Sequence[int], joint: int, grippers: Sequence[int]
) -> str | None:
    for link in links:
        if not 1 <= link <= inst.links:
            return f"link {link} does not exist"
    if not 1 <= joint < inst.links:
        return f"joint {joint} does not exist"
    for gripper in grippers:
        if gripper not in GRIPPERS:
            return f"gripper {gripper} does not exist"
    for link in links:
        if not _connected(inst, joint, link):
            return f"joint {joint} does not connect link {link}"
    if len(links) == 2 and links[0] == links[1]:
        return f"the two links are the same link {links[0]}"
    if len(grippers) == 2 and grippers[0] == grippers[1]:
        return f"the two grippers are the same gripper {grippers[0]}"
    return None


def _move_reason(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> str | None:
    link, joint, gripper = args
    reason = _objects_reason(inst, (link,), joint, (gripper,))
    if reason is not None:
        return reason
    if gripper not in state.free:
        return f"gripper {gripper} is not free"
    if link in state.in_hand:
        return f"link {link} is in hand"
    if state.centre == joint:
        return f"joint {joint} is already in the centre"
    return None


def _centre_reason(state: ExtendedState, joint: int) -> str | None:
    if state.centre != joint:
        return f"joint {joint} is not in the centre"
    return None


def _take_reason(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> str | None:
    l1, l2, joint, g1, g2 = args
    reason = _objects_reason(inst, (l1, l2), joint, (g1, g2)) or _centre_reason(state, joint)
    if reason is not None:
        return reason
    for gripper in (g1, g2):
        if gripper not in state.free:
            return f"gripper {gripper} is not free"
    for link in (l1, l2):
        if link in state.in_hand:
            return f"link {link} is in hand"
    return None


def _grasp_reason(
    state: ExtendedState, links: Sequence[int], grippers: Sequence[int]
) -> str | None:
    for gripper, link in zip(grippers, links, strict=True):
        if (gripper, link) not in state.grasped:
            return f"gripper {gripper} does not hold link {link}"
    return None


def _change_reason(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> str | None:
    l1, l2, joint, new, old, g1, g2 = args
    return (
        _objects_reason(inst, (l1, l2), joint, (g1, g2))
        or _centre_reason(state, joint)
        or _grasp_reason(state, (l1, l2), (g1, g2))
        or _angle_reason(inst, state, l1, new, old)
    )


def _release_reason(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> str | None:
    l1, l2, joint, g1, g2 = args
    return _objects_reason(inst, (l1, l2), joint, (g1, g2)) or _grasp_reason(
        state, (l1, l2), (g1, g2)
    )


def _move_effect(_inst: ExtendedInstance, state: ExtendedState, args: _Args) -> ExtendedState:
    _link, joint, _gripper = args
    return ExtendedState(state.angles, joint, state.free, state.grasped, state.in_hand)


def _take_effect(_inst: ExtendedInstance, state: ExtendedState, args: _Args) -> ExtendedState:
    l1, l2, _joint, g1, g2 = args
    return ExtendedState(
        state.angles,
        state.centre,
        state.free - {g1, g2},
        state.grasped | {(g1, l1), (g2, l2)},
        state.in_hand | {l1, l2},
    )


def _far_side(inst: ExtendedInstance, l1: int, l2: int) -> range:
    """The links that turn with ``l1`` when it is rotated against ``l2`` (``l1`` included)."""
    return range(l1, inst.links + 1) if l1 > l2 else range(1, l1 + 1)


def _change_effect(inst: ExtendedInstance, state: ExtendedState, args: _Args) -> ExtendedState:
    l1, l2, _joint, new, old, _g1, _g2 = args
    angles = _turn(state.angles, _far_side(inst, l1, l2), new - old)
    return ExtendedState(angles, state.centre, state.free, state.grasped, state.in_hand)


def _release_effect(_inst: ExtendedInstance, state: ExtendedState, args: _Args) -> ExtendedState:
    l1, l2, _joint, g1, g2 = args
    return ExtendedState(
        state.angles,
        state.centre,
        state.free | {g1, g2},
        state.grasped - {(g1, l1), (g2, l2)},
        state.in_hand - {l1, l2},
    )


_Reason = Callable[[ExtendedInstance, ExtendedState, _Args], str | None]
_Effect = Callable[[ExtendedInstance, ExtendedState, _Args], ExtendedState]
_EXTENDED_REASONS: Mapping[str, _Reason] = {
    "move_link_to_central": _move_reason,
    "take_links_to_move": _take_reason,
    "changeAngle": _change_reason,
    "release_links": _release_reason,
}
_EXTENDED_EFFECTS: Mapping[str, _Effect] = {
    "move_link_to_central": _move_effect,
    "take_links_to_move": _take_effect,
    "changeAngle": _change_effect,
    "release_links": _release_effect,
}
