"""The articulated object as a domain plugin (:class:`macrogen.domains.DomainPlugin`).

In: instance files (the published format, ``.lp`` or ``.asp``), plan files, options. Out: the
plugin's verdicts (:class:`~macrogen.domains.InstanceCheck`,
:class:`~macrogen.domains.PlanCheck`), bounds, optima, pictures and execution reports.
"""

from __future__ import annotations

import os
import re
from collections.abc import Collection, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any, cast

from macrogen.domains import DomainPlugin, InstanceCheck, PlanCheck, Problem
from macrogen.domains.articulated.instance import (
    ExtendedInstance,
    Instance,
    Model,
    SimpleInstance,
)
from macrogen.domains.articulated.io import check_text, parse_instance
from macrogen.domains.articulated.optima import instance_lower_bound, optimum
from macrogen.domains.articulated.states import (
    EXTENDED_ACTIONS,
    SIMPLE_ACTIONS,
    IllegalAction,
    goal_reached,
    initial_state,
)
from macrogen.errors import InputError, PlanError, SourceLocation
from macrogen.fileio import read_text

__all__ = ["PLUGIN", "ArticulatedPlugin", "check_instance", "describe", "lower_bound"]

# a link is a number (or a variable), never a symbolic constant: the facts of a PDDL problem
# that 'macrogen export' wrote (hasAngle(n1,n270,0), its objects for numbers) are not the
# published format, and no knowledge of the model applies to them
_SNIFF = re.compile(r"\bhasAngle\s*\(\s*(?![a-z])")


def check_instance(path: str, model: Model | None = None) -> tuple[Instance | None, InstanceCheck]:
    """Every problem of an instance file, and whether its goal already holds."""
    text = read_text(path, "instance file")
    inst, problems = check_text(text, path, model)
    if inst is None:
        if not problems:  # cannot happen: no instance means some problem was recorded
            problems = [Problem(SourceLocation(path), "not an instance")]
        return None, InstanceCheck(path, "articulated", model, tuple(problems))
    holds = goal_reached(inst, initial_state(inst))
    return inst, InstanceCheck(path, "articulated", inst.model, (), holds, describe(inst))


def describe(inst: Instance) -> str:
    """An instance in a few words."""
    goals = inst.goal_links
    on = f"all {inst.links} links" if len(goals) == inst.links else f"links {_list(goals)}"
    parts = [f"{inst.model} model", f"{inst.links} links", f"{inst.angle_count} angles"]
    if isinstance(inst, ExtendedInstance):
        centre = "no joint" if inst.centre is None else f"joint {inst.centre}"
        parts.append(f"{centre} in the centre")
        if inst.held:
            held = sorted(link for _, link in inst.grasped)
            parts.append(f"links {held[0]} and {held[1]} in hand")
    tail = f", goals on {on}" if goals else ", no goal"
    return ", ".join(parts) + tail


def _list(values: Sequence[int]) -> str:
    return ", ".join(map(str, values))


def lower_bound(
    source: str | os.PathLike[str] | Instance,
    macro_length: int = 1,
    actions: Collection[tuple[str, int]] | None = None,
) -> int | None:
    """An admissible lower bound of the optimal horizon, or None when it does not apply.

    Parameters
    ----------
    source:
        An instance, or the path of an instance file. A file that is not an articulated-object
        instance (another domain, not readable, or inconsistent) gives None.
    macro_length:
        The most simple actions one step of the encoding can perform (1 for the base
        encodings; the length of the longest macro for a macro encoding). A plan of ``h``
        steps performs at most ``h * macro_length`` actions, so the bound on actions is
        divided by it, rounding up.
    actions:
        The encoding's simple actions as (name, number of arguments without the step), macros
        left out. When given, the bound holds only if they are the model's own actions: an
        encoding with other actions (a macro that is not declared as one, say) gets None,
        since a step of it may do more than one of the model's actions.

    Returns
    -------
    int or None
        Simple model: the exact optimum (the closed form). Extended model: the cheap
        admissible bound :func:`~macrogen.domains.articulated.extended_lower_bound`.
    """
    if macro_length < 1:
        raise ValueError(f"a step performs at least one action, not {macro_length}")
    if isinstance(source, SimpleInstance | ExtendedInstance):
        inst: Instance = source
    else:
        try:
            text = Path(source).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            return None
        if not _SNIFF.search(text):
            return None
        try:
            inst = parse_instance(text, os.fspath(source))
        except InputError:
            return None
    if actions is not None:
        known = SIMPLE_ACTIONS if isinstance(inst, SimpleInstance) else EXTENDED_ACTIONS
        if any(known.get(name) != arity for name, arity in actions):
            return None
    return -(-instance_lower_bound(inst) // macro_length)


class ArticulatedPlugin:
    """The articulated-object domain behind the :class:`~macrogen.domains.DomainPlugin` seam."""

    name = "articulated"
    variants: tuple[str, ...] = ("simple", "extended")

    def recognises(self, text: str) -> bool:
        """Both models state the links' angles with ``hasAngle/3`` (a link a number or a
        variable); nothing else is asked."""
        return _SNIFF.search(text) is not None

    def check(self, path: str, variant: str | None = None) -> InstanceCheck:
        if variant is not None and variant not in self.variants:
            raise InputError(f"unknown model {variant!r} (simple or extended)")
        return check_instance(path, cast(Model | None, variant))[1]

    def read(self, path: str) -> Instance:
        inst, verdict = check_instance(path)
        if inst is None:
            first = verdict.problems[0]
            more = len(verdict.problems) - 1
            tail = f" (and {more} more problem{'s' * (more > 1)}: macrogen validate {path})"
            raise InputError(first.message + (tail if more else ""), first.location)
        return inst

    def lower_bound(
        self, path: str, macro_length: int, actions: Collection[tuple[str, int]] | None
    ) -> int | None:
        return lower_bound(path, macro_length, actions)

    def optimum(self, path: str) -> int | None:
        return optimum(self.read(path))

    def replay(self, path: str, plan_path: str) -> PlanCheck:
        from macrogen.domains.articulated.replay import replay_file  # plan files: not for a plan

        return replay_file(self.read(path), plan_path)

    def draw(self, path: str, plan_path: str | None, out: str) -> int:
        from macrogen.domains.articulated.pictures import draw_files

        return draw_files(self.read(path), plan_path, out)

    def execute(
        self,
        encoding: Sequence[str],
        path: str,
        *,
        faults: int,
        seed: int,
        plan_options: dict[str, Any],
    ) -> Any:
        from macrogen.domains.articulated.execution import execute_files

        return execute_files(
            list(encoding), self.read(path), faults=faults, seed=seed, plan_options=plan_options
        )

    def goal_count(self, path: str) -> int:
        """The links with a goal angle: a stage of goal serialisation adds some of them."""
        return len(self.read(path).goal_links)

    def stage(self, path: str, steps: Sequence[tuple[str, tuple[Any, ...]]], goals: int) -> str:
        """The state that ``steps`` reach (the simulator's; an inapplicable step is an
        error) with the goal angles of the first ``goals`` goal links, from the base out."""
        from macrogen.domains.articulated.execution import state_instance
        from macrogen.domains.articulated.io import write_instance
        from macrogen.domains.articulated.simulator import apply

        inst = self.read(path)
        state = initial_state(inst)
        for i, (action, args) in enumerate(steps):
            try:
                state = apply(inst, state, action, args)
            except IllegalAction as err:
                shown = f"{action}({','.join(map(str, args))})"
                raise PlanError(
                    f"step {i} of the plan so far, {shown}, does not apply in the articulated "
                    f"simulator ({err.reason}): the encoding is not the domain's model"
                ) from None
        kept = set(inst.goal_links[:goals])
        goal = tuple(a if link in kept else None for link, a in enumerate(inst.goal, start=1))
        return write_instance(replace(state_instance(inst, state), goal=goal))


PLUGIN: DomainPlugin = ArticulatedPlugin()  # mypy checks that it is one
