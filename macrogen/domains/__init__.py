"""Domain plugins: what macrogen knows about a planning domain besides its encodings.

The generic stages (``plan``, ``bench``, ``report``, ``check``, ``suggest``) never import a
domain. A command finds the plugin of an instance file with :func:`find_plugin` and hands the
stage what it needs from it: ``plan()`` takes a lower-bound provider (a plugin's
:meth:`DomainPlugin.lower_bound`), and ``macrogen plan`` refuses an instance whose plugin finds
it inconsistent.

A plugin (the :class:`DomainPlugin` protocol) offers, for instance files of its domain:

- ``recognises(text)``: whether a file's text is an instance of the domain (cheap, no solving);
- ``read(path)``: the instance, or :class:`~macrogen.errors.InputError` at its first problem;
- ``check(path, variant)``: every inconsistency of the instance, each with its place, and
  whether its goal already holds (an :class:`InstanceCheck`);
- ``lower_bound(path, macro_length, actions)``: an admissible bound on the plan length;
- ``optimum(path)``: the exact optimum in simple actions, where the domain knows it;
- ``replay(path, plan_path)``: a plan file replayed in the domain's simulator (a
  :class:`PlanCheck`);
- ``draw(path, plan_path, out)``: a picture of the instance, or one frame per plan step;
- ``execute(...)``: plan, act in a simulated world with faults, observe, re-plan;
- ``goal_count(path)`` and ``stage(path, steps, goals)``: the instance of the state a plan
  reaches with part of the goal, for planning in stages (:mod:`macrogen.plan.stages`).

The one plugin so far is the articulated object (:mod:`macrogen.domains.articulated`).
Plugins are imported only when an instance file is looked at:

>>> [p.name for p in plugins()]
['articulated']
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Collection, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import read_text

__all__ = [
    "PLUGINS",
    "DomainPlugin",
    "InstanceCheck",
    "PlanCheck",
    "Problem",
    "find_plugin",
    "lower_bound",
    "plugin_for",
    "plugins",
]

PLUGINS: tuple[str, ...] = ("macrogen.domains.articulated.plugin:PLUGIN",)
"""Where the plugins are, as ``module:attribute``; the first that recognises a file is its."""


@dataclass(frozen=True)
class Problem:
    """One inconsistency of an input, at its place (the file alone when it is a lack)."""

    location: SourceLocation
    message: str
    # clingo could not read the file (a syntax error): bad input, not an inconsistency
    unreadable: bool = False

    def __str__(self) -> str:
        return f"{self.location}: {self.message}"

    def to_json(self) -> dict[str, Any]:
        loc = self.location
        return {"file": loc.file, "line": loc.line, "column": loc.column, "message": self.message}


@dataclass(frozen=True)
class InstanceCheck:
    """The verdict on one instance: its problems, and whether there is anything to do.

    ``goal_holds`` is None when the instance has problems (its state is not known then);
    ``summary`` describes a consistent instance in a few words.
    """

    file: str
    domain: str
    variant: str | None
    problems: tuple[Problem, ...]
    goal_holds: bool | None = None
    summary: str = ""

    @property
    def ok(self) -> bool:
        return not self.problems

    def to_json(self) -> dict[str, Any]:
        return {
            "file": self.file,
            "domain": self.domain,
            "model": self.variant,
            "consistent": self.ok,
            "goal_holds": self.goal_holds,
            "summary": self.summary,
            "problems": [p.to_json() for p in self.problems],
        }


@dataclass(frozen=True)
class PlanCheck:
    """A plan replayed from an instance's initial state.

    ``failure`` is None for a plan that applies and reaches the goal; otherwise it says at
    which step and why (``location`` is the plan file, at the step's place when known).
    """

    plan_file: str
    steps: int
    actions: int
    failure: str | None = None
    location: SourceLocation | None = None
    notes: tuple[str, ...] = field(default=())

    @property
    def ok(self) -> bool:
        return self.failure is None

    def to_json(self) -> dict[str, Any]:
        return {
            "plan": self.plan_file,
            "valid": self.ok,
            "steps": self.steps,
            "actions": self.actions,
            "failure": self.failure,
            "where": None if self.location is None else str(self.location),
            "notes": list(self.notes),
        }


class DomainPlugin(Protocol):
    """What a domain offers macrogen (see the module's docstring)."""

    name: str
    variants: tuple[str, ...]

    def recognises(self, text: str) -> bool: ...

    def read(self, path: str) -> Any: ...

    def check(self, path: str, variant: str | None = None) -> InstanceCheck: ...

    def lower_bound(
        self, path: str, macro_length: int, actions: Collection[tuple[str, int]] | None
    ) -> int | None: ...

    def optimum(self, path: str) -> int | None: ...

    def replay(self, path: str, plan_path: str) -> PlanCheck: ...

    def draw(self, path: str, plan_path: str | None, out: str) -> int: ...

    def execute(
        self,
        encoding: Sequence[str],
        path: str,
        *,
        faults: int,
        seed: int,
        plan_options: dict[str, Any],
    ) -> Any: ...

    def goal_count(self, path: str) -> int: ...

    def stage(self, path: str, steps: Sequence[tuple[str, tuple[Any, ...]]], goals: int) -> str: ...


def plugins() -> list[DomainPlugin]:
    """The plugins of :data:`PLUGINS`, imported on first use."""
    found: list[DomainPlugin] = []
    for ref in PLUGINS:
        module, _, attribute = ref.partition(":")
        found.append(getattr(importlib.import_module(module), attribute))
    return found


def find_plugin(path: str | os.PathLike[str]) -> DomainPlugin | None:
    """The plugin whose domain the instance file belongs to, or None.

    Raises :class:`InputError` when the file cannot be read (missing, a directory, not text).
    """
    text = read_text(path, "instance file")
    for plugin in plugins():
        if plugin.recognises(text):
            return plugin
    return None


def plugin_for(path: str | os.PathLike[str]) -> DomainPlugin:
    """:func:`find_plugin`, refusing a file that no plugin recognises."""
    plugin = find_plugin(path)
    if plugin is None:
        known = ", ".join(p.name for p in plugins())
        raise InputError(
            f"not an instance of a domain macrogen knows ({known})", SourceLocation(str(path))
        )
    return plugin


def lower_bound(
    path: str | os.PathLike[str],
    macro_length: int = 1,
    actions: Collection[tuple[str, int]] | None = None,
) -> int | None:
    """An admissible lower bound of the optimal horizon for an instance file, or None.

    None when no plugin knows the file, or its plugin has no bound for it (an inconsistent
    instance, actions the domain does not know). This is a lower-bound provider for
    :func:`macrogen.plan.plan`. ``macro_length`` and ``actions``: see
    :meth:`DomainPlugin.lower_bound`.
    """
    if macro_length < 1:
        raise ValueError(f"a step performs at least one action, not {macro_length}")
    try:
        plugin = find_plugin(path)
    except InputError:
        return None
    if plugin is None:
        return None
    return plugin.lower_bound(os.fspath(path), macro_length, actions)
