"""Breadth-first search over the simulator's states (the oracle of the optima).

In: an instance and a depth. Out: the fewest actions to the goal, or to every angle vector.
"""

from __future__ import annotations

from macrogen.domains.articulated.instance import Instance
from macrogen.domains.articulated.simulator import successors
from macrogen.domains.articulated.states import State, goal_reached, initial_state


def bfs_angle_distances(inst: Instance, max_depth: int) -> dict[tuple[int, ...], int]:
    """The fewest actions that reach each vector of link angles, within ``max_depth``.

    An exhaustive breadth-first search over the simulator's states from the initial state
    (goals are ignored): the optimum for any goal, full or partial, is the least distance of
    a vector that satisfies it.
    """
    start = initial_state(inst)
    seen = {start}
    frontier = [start]
    distances: dict[tuple[int, ...], int] = {start.angles: 0}
    for depth in range(1, max_depth + 1):
        following: list[State] = []
        for state in frontier:
            for _action, _args, nxt in successors(inst, state):
                if nxt not in seen:
                    seen.add(nxt)
                    following.append(nxt)
                    distances.setdefault(nxt.angles, depth)
        if not following:
            break
        frontier = following
    return distances


def bfs_optimum(inst: Instance, max_depth: int) -> int | None:
    """The fewest actions that reach the goal, by breadth-first search; None past ``max_depth``."""
    start = initial_state(inst)
    if goal_reached(inst, start):
        return 0
    seen = {start}
    frontier = [start]
    for depth in range(1, max_depth + 1):
        following: list[State] = []
        for state in frontier:
            for _action, _args, nxt in successors(inst, state):
                if nxt in seen:
                    continue
                if goal_reached(inst, nxt):
                    return depth
                seen.add(nxt)
                following.append(nxt)
        if not following:
            return None
        frontier = following
    return None
