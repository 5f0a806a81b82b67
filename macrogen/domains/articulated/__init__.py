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

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # what the names are; each module is imported on first use otherwise
    from macrogen.domains.articulated.generator import generate as generate
    from macrogen.domains.articulated.instance import ExtendedInstance as ExtendedInstance
    from macrogen.domains.articulated.instance import Instance as Instance
    from macrogen.domains.articulated.instance import Model as Model
    from macrogen.domains.articulated.instance import SimpleInstance as SimpleInstance
    from macrogen.domains.articulated.io import check_text as check_text
    from macrogen.domains.articulated.io import parse_instance as parse_instance
    from macrogen.domains.articulated.io import read_instance as read_instance
    from macrogen.domains.articulated.io import write_instance as write_instance
    from macrogen.domains.articulated.optima import extended_lower_bound as extended_lower_bound
    from macrogen.domains.articulated.optima import extended_optimum as extended_optimum
    from macrogen.domains.articulated.optima import instance_lower_bound as instance_lower_bound
    from macrogen.domains.articulated.optima import optimal_plan as optimal_plan
    from macrogen.domains.articulated.optima import optimum as optimum
    from macrogen.domains.articulated.optima import simple_optimum as simple_optimum
    from macrogen.domains.articulated.plans import IllegalStep as IllegalStep
    from macrogen.domains.articulated.plans import Validation as Validation
    from macrogen.domains.articulated.plans import validate_plan as validate_plan
    from macrogen.domains.articulated.plugin import PLUGIN as PLUGIN
    from macrogen.domains.articulated.plugin import check_instance as check_instance
    from macrogen.domains.articulated.plugin import lower_bound as lower_bound
    from macrogen.domains.articulated.search import bfs_angle_distances as bfs_angle_distances
    from macrogen.domains.articulated.search import bfs_optimum as bfs_optimum
    from macrogen.domains.articulated.simulator import applicable as applicable
    from macrogen.domains.articulated.simulator import apply as apply
    from macrogen.domains.articulated.simulator import successors as successors
    from macrogen.domains.articulated.states import EXTENDED_ACTIONS as EXTENDED_ACTIONS
    from macrogen.domains.articulated.states import GRIPPERS as GRIPPERS
    from macrogen.domains.articulated.states import SIMPLE_ACTIONS as SIMPLE_ACTIONS
    from macrogen.domains.articulated.states import ExtendedState as ExtendedState
    from macrogen.domains.articulated.states import IllegalAction as IllegalAction
    from macrogen.domains.articulated.states import SimpleState as SimpleState
    from macrogen.domains.articulated.states import State as State
    from macrogen.domains.articulated.states import goal_reached as goal_reached
    from macrogen.domains.articulated.states import initial_state as initial_state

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

# name -> the module of this package that defines it, imported on first use (PEP 562): a plan
# asks the plugin for a lower bound and should not load the generator, search or pictures
_LAZY = {
    "EXTENDED_ACTIONS": "states",
    "ExtendedInstance": "instance",
    "ExtendedState": "states",
    "GRIPPERS": "states",
    "IllegalAction": "states",
    "IllegalStep": "plans",
    "Instance": "instance",
    "Model": "instance",
    "PLUGIN": "plugin",
    "SIMPLE_ACTIONS": "states",
    "SimpleInstance": "instance",
    "SimpleState": "states",
    "State": "states",
    "Validation": "plans",
    "applicable": "simulator",
    "apply": "simulator",
    "bfs_angle_distances": "search",
    "bfs_optimum": "search",
    "check_instance": "plugin",
    "check_text": "io",
    "extended_lower_bound": "optima",
    "extended_optimum": "optima",
    "generate": "generator",
    "goal_reached": "states",
    "initial_state": "states",
    "instance_lower_bound": "optima",
    "lower_bound": "plugin",
    "optimal_plan": "optima",
    "optimum": "optima",
    "parse_instance": "io",
    "read_instance": "io",
    "simple_optimum": "optima",
    "successors": "simulator",
    "validate_plan": "plans",
    "write_instance": "io",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
