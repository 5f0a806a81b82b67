"""Optimal plan lengths, optimal plans and the admissible lower bound (proofs: docs/domain.md).

In: an instance. Out: the least number of actions, a plan of that many, or a bound below it.
"""

from __future__ import annotations

from itertools import pairwise
from typing import Any

from macrogen.domains.articulated.instance import (
    ExtendedInstance,
    Instance,
    SimpleInstance,
    _Args,
    _goal_turns,
)
from macrogen.domains.articulated.simulator import apply
from macrogen.domains.articulated.states import ExtendedState, State, goal_reached, initial_state

# =============================================================================================
# Optima and lower bounds (the proofs are in docs/domain.md)


def _circular(steps: int, n: int) -> int:
    """The circular distance of ``steps`` from 0 on a circle of ``n`` positions."""
    steps %= n
    return min(steps, n - steps)


def _signed(steps: int, n: int) -> int:
    """The shortest signed turn with ``steps`` mod ``n`` (positive on a tie)."""
    steps %= n
    return steps if steps <= n - steps else steps - n


def _gaps(inst: Instance) -> list[tuple[int, int, int]]:
    """Consecutive goal links ``(L, L', e)``: their angle difference must turn by ``e`` steps.

    The first pair starts at the fixed base ``L = 0`` (turn 0) in the simple model only.
    """
    turns = _goal_turns(inst)
    chain = [(link, turn) for link, turn in enumerate(turns, start=1) if turn is not None]
    if isinstance(inst, SimpleInstance):
        chain.insert(0, (0, 0))
    n = inst.angle_count
    return [(a, b, (tb - ta) % n) for (a, ta), (b, tb) in pairwise(chain)]


def simple_optimum(inst: SimpleInstance) -> int:
    """The least number of actions of the simple model (exact, full or partial goals).

    Each action changes exactly one relative angle ``r_J = angle(J) - angle(J-1)`` by one step;
    between consecutive goal links (and the base) the sum of the relative angles must turn by a
    fixed amount, so the optimum is the sum of those amounts' circular distances. With full
    goals this is the sum over links of the distance between initial and goal ``r_J``.
    """
    return sum(_circular(e, inst.angle_count) for _a, _b, e in _gaps(inst))


_Key = tuple[int, int]
_Mid = tuple[int, int, bool]


def _extended_dp(inst: ExtendedInstance) -> tuple[int, list[tuple[int, int]]]:
    """The least cost and the choice per joint of ``(lower, upper)`` turns (mod n).

    A dynamic programme over the links: the state at link ``L`` is ``(t, lam)``, the net turn
    of link ``L`` and the sum of lower turns at joints ``>= L`` (both mod n). Joint ``J`` with
    lower turns ``x`` and upper turns ``y`` leads to ``(t + y - x, lam - x)`` at link ``J+1``,
    costs ``dist(x) + dist(y)`` rotations plus a session (move, take, release: 3; 2 at the
    initially centred joint) when it turns at all; the chain ends with ``lam = 0``. The plan
    needs one release fewer than sessions: the caller subtracts 1. When the grippers hold the
    centred joint's links at time 0 (``inst.held``), its session has begun: it costs nothing
    more, and every other joint's session costs 3 (the release of the held links included),
    with nothing to subtract. Each joint is taken in two
    halves (first ``x``, then ``y``, remembering whether ``x != 0``), so that a joint costs
    ``O(n^3)`` even when the next link has no goal.
    """
    n = inst.angle_count
    turns = _goal_turns(inst)
    layer: dict[_Key, int] = {
        (lam, lam): 0 for lam in range(n) if turns[0] is None or turns[0] == lam
    }
    backs: list[tuple[dict[_Mid, tuple[_Key, int]], dict[_Key, tuple[_Mid, int]]]] = []
    for joint in inst.joints:
        setup = (0 if inst.held else 2) if joint == inst.centre else 3
        wanted = turns[joint]
        mid: dict[_Mid, int] = {}
        mid_back: dict[_Mid, tuple[_Key, int]] = {}
        for (t, lam), cost in layer.items():
            for x in range(n):
                key = ((t - x) % n, (lam - x) % n, x != 0)
                total = cost + _circular(x, n)
                if key not in mid or total < mid[key]:
                    mid[key], mid_back[key] = total, ((t, lam), x)
        following: dict[_Key, int] = {}
        back: dict[_Key, tuple[_Mid, int]] = {}
        for (t, lam, lowered), cost in mid.items():
            for y in range(n) if wanted is None else ((wanted - t) % n,):
                key2 = ((t + y) % n, lam)
                total = cost + _circular(y, n) + (setup if lowered or y else 0)
                if key2 not in following or total < following[key2]:
                    following[key2], back[key2] = total, ((t, lam, lowered), y)
        layer = following
        backs.append((mid_back, back))
    best, end = min((cost, key) for key, cost in layer.items() if key[1] == 0)
    choices: list[tuple[int, int]] = []
    for mid_back, back in reversed(backs):
        middle, y = back[end]
        end, x = mid_back[middle]
        choices.append((x, y))
    choices.reverse()
    return best, choices


def extended_optimum(inst: ExtendedInstance) -> int:
    """The least number of actions of the extended model (exact; full or partial goals)."""
    if goal_reached(inst, initial_state(inst)):
        return 0
    cost, _choices = _extended_dp(inst)
    return cost if inst.held else cost - 1


def extended_lower_bound(inst: ExtendedInstance) -> int:
    """An admissible lower bound of :func:`extended_optimum`, cheap and valid for any goals.

    With consecutive goal links ``L < L'`` whose angle difference must turn by ``e`` steps:
    only rotations at joints ``L..L'-1`` change that difference, by one step each, so those
    joints take at least ``dist(e)`` rotations and at least one session when ``e != 0``. Each
    rotation turns a link by one step, so there are at least ``max dist(turn of L)``
    rotations. With ``k`` such gaps that need a change, the sessions cost ``3k - 1``, less one
    when the initially centred joint lies in one of those gaps (or when ``k = 0`` and some
    goal link must still turn: then one session of cost at least 2, or 3 without a centred
    joint, is needed).

    From a held state (both grippers on the centred joint's links) a plan costs the rotations
    plus 3 per rotating joint other than the centred one, so the sessions cost ``3k``, less 3
    when the centred joint lies in a needed gap (and nothing more when ``k = 0``).
    """
    turns = [t for t in _goal_turns(inst) if t is not None]
    if not any(turns):
        return 0
    n = inst.angle_count
    needed = [(a, b, e) for a, b, e in _gaps(inst) if e]
    rotations = max(
        sum(_circular(e, n) for _a, _b, e in needed),
        max(_circular(t, n) for t in turns),
    )
    in_gap = inst.centre is not None and any(a <= inst.centre < b for a, b, _e in needed)
    if inst.held:
        return rotations + 3 * (len(needed) - in_gap)
    if not needed:
        return rotations + 3 - 1 - (inst.centre is not None)
    return rotations + 3 * len(needed) - 1 - in_gap


def optimum(inst: Instance) -> int:
    """The least number of actions of either model."""
    if isinstance(inst, SimpleInstance):
        return simple_optimum(inst)
    return extended_optimum(inst)


def instance_lower_bound(inst: Instance) -> int:
    """The admissible bound per model: the simple optimum, or :func:`extended_lower_bound`."""
    if isinstance(inst, SimpleInstance):
        return simple_optimum(inst)
    return extended_lower_bound(inst)


def optimal_plan(inst: Instance) -> list[dict[str, Any]]:
    """A plan of :func:`optimum` actions, one per step, in the JSON shape of docs/domain.md.

    It is the construction of the optimality proof: for the simple model, turn the last link
    of every gap between goal links; for the extended model, one session per joint that turns
    (the initially centred joint first, no release after the last session).
    """
    calls = _simple_plan(inst) if isinstance(inst, SimpleInstance) else _extended_plan(inst)
    return [
        {"step": k, "action": action, "args": list(args)} for k, (action, args) in enumerate(calls)
    ]


def _simple_plan(inst: SimpleInstance) -> list[tuple[str, _Args]]:
    state: State = initial_state(inst)
    calls: list[tuple[str, _Args]] = []
    for _a, link, e in _gaps(inst):
        turn = _signed(e, inst.angle_count)
        for _ in range(abs(turn)):
            old = state.angles[link - 1]
            new = (old + inst.granularity * (1 if turn > 0 else -1)) % 360
            call = ("changeAngleF", (link, link - 1, new, old))
            state = apply(inst, state, *call)
            calls.append(call)
    return calls


def _extended_plan(inst: ExtendedInstance) -> list[tuple[str, _Args]]:
    if goal_reached(inst, initial_state(inst)):
        return []
    _cost, choices = _extended_dp(inst)
    active = [j for j, (x, y) in zip(inst.joints, choices, strict=True) if x or y]
    active.sort(key=lambda j: (j != inst.centre, j))
    state = initial_state(inst)
    assert isinstance(state, ExtendedState)
    calls: list[tuple[str, _Args]] = []

    def do(action: str, *args: int) -> None:
        nonlocal state
        after = apply(inst, state, action, args)
        assert isinstance(after, ExtendedState)
        state = after
        calls.append((action, args))

    def holder(link: int) -> int:
        return next(g for g, held in state.grasped if held == link)

    if inst.held and active[0] != inst.centre:
        c = inst.centre
        assert c is not None
        do("release_links", c + 1, c, c, holder(c + 1), holder(c))
    n = inst.angle_count
    for number, joint in enumerate(active):
        x, y = choices[joint - 1]
        if not state.grasped:
            if state.centre != joint:
                do("move_link_to_central", joint, joint, 0)
            do("take_links_to_move", joint + 1, joint, joint, 0, 1)
        upper, lower = holder(joint + 1), holder(joint)
        for l1, l2, g1, g2, turn in (
            (joint + 1, joint, upper, lower, y),
            (joint, joint + 1, lower, upper, x),
        ):
            signed = _signed(turn, n)
            for _ in range(abs(signed)):
                old = state.angles[l1 - 1]
                new = (old + inst.granularity * (1 if signed > 0 else -1)) % 360
                do("changeAngle", l1, l2, joint, new, old, g1, g2)
        if number < len(active) - 1:
            do("release_links", joint + 1, joint, joint, upper, lower)
    return calls
