"""The articulated-object domain in plain Python: instances, a generator, a simulator, optima.

Everything here follows ``docs/domain.md`` (the domain as macrogen implements it) and never
reads the ASP encodings, so that it can serve as an independent oracle for them:

>>> inst = ExtendedInstance(links=3, angle_count=4, initial=(0, 0, 0), goal=(0, 90, 90))
>>> extended_optimum(inst)
3
>>> plan = optimal_plan(inst)
>>> [(step["action"], step["args"]) for step in plan]  # doctest: +NORMALIZE_WHITESPACE
[('move_link_to_central', [1, 1, 0]), ('take_links_to_move', [2, 1, 1, 0, 1]),
 ('changeAngle', [2, 1, 1, 90, 0, 0, 1])]
>>> validate_plan(inst, plan).ok
True

This package is the one entry point; what comes in and goes out:

- instance files (paths or text) in, :data:`Instance` values out (:mod:`.io`, read by clingo:
  :mod:`.program` grounds the file, :mod:`.reader` checks its facts); and back to text;
- a model, class sizes and a seed in, random instances out (:mod:`.generator`);
- an instance, a state and an action in, the next state or the reason it does not apply out
  (:mod:`.states`, :mod:`.rules`, :mod:`.simulator`); plans as data in, a verdict out
  (:mod:`.plans`); breadth-first search over the states (:mod:`.search`);
- an instance in, its optimum, an optimal plan and an admissible lower bound out
  (:mod:`.optima`);
- instance files and plan files in, every problem of an instance (:func:`check_instance`),
  a plan's verdict (:mod:`.replay`), pictures (:mod:`.pictures`) and execution with faults
  and re-planning (:mod:`.execution`) out; :data:`PLUGIN` is all of it behind
  :class:`macrogen.domains.DomainPlugin`.
"""

from __future__ import annotations

from macrogen.domains.articulated.generator import generate
from macrogen.domains.articulated.instance import (
    ExtendedInstance,
    Instance,
    Model,
    SimpleInstance,
)
from macrogen.domains.articulated.io import (
    check_text,
    parse_instance,
    read_instance,
    write_instance,
)
from macrogen.domains.articulated.optima import (
    extended_lower_bound,
    extended_optimum,
    instance_lower_bound,
    optimal_plan,
    optimum,
    simple_optimum,
)
from macrogen.domains.articulated.plans import IllegalStep, Validation, validate_plan
from macrogen.domains.articulated.plugin import PLUGIN, check_instance, lower_bound
from macrogen.domains.articulated.search import bfs_angle_distances, bfs_optimum
from macrogen.domains.articulated.simulator import applicable, apply, successors
from macrogen.domains.articulated.states import (
    EXTENDED_ACTIONS,
    GRIPPERS,
    SIMPLE_ACTIONS,
    ExtendedState,
    IllegalAction,
    SimpleState,
    State,
    goal_reached,
    initial_state,
)

__all__ = [
    "EXTENDED_ACTIONS",
    "GRIPPERS",
    "PLUGIN",
    "SIMPLE_ACTIONS",
    "ExtendedInstance",
    "ExtendedState",
    "IllegalAction",
    "IllegalStep",
    "Instance",
    "Model",
    "SimpleInstance",
    "SimpleState",
    "State",
    "Validation",
    "applicable",
    "apply",
    "bfs_angle_distances",
    "bfs_optimum",
    "check_instance",
    "check_text",
    "extended_lower_bound",
    "extended_optimum",
    "generate",
    "goal_reached",
    "initial_state",
    "instance_lower_bound",
    "lower_bound",
    "optimal_plan",
    "optimum",
    "parse_instance",
    "read_instance",
    "simple_optimum",
    "successors",
    "validate_plan",
    "write_instance",
]
