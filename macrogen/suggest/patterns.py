"""Windows of plans and their argument sharing: the candidates that plans suggest.

In: the :class:`~macrogen.model.Domain` and the plans to mine. Out: :func:`windows`, every
window of 2..K consecutive steps by its actions, with its orientations (argument orders
that the actions' symmetries allow) and its canonical :class:`Pattern`; and
:func:`plan_candidates`, a :class:`~macrogen.suggest.candidates.Candidate` per pattern seen
(and per sequence seen with several patterns, the pattern that all of them share).

A pattern numbers the objects of a window by first occurrence, typed (link 1 and joint 1 are
not one object), in the orientation that gives the smallest numbering.
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass

from macrogen.model import Domain
from macrogen.suggest.arguments import action_symmetries, argument_types
from macrogen.suggest.candidates import TEMP, Candidate, temp_spec
from macrogen.suggest.results import PlanTrace, SimpleStep, Value
from macrogen.suggest.runs import run_spans
from macrogen.walk import dedup

__all__ = ["Orientation", "Pattern", "Window", "plan_candidates", "windows"]

Orientation = tuple[tuple[Value, ...], ...]  # the arguments of each step of a window


@dataclass(frozen=True, order=True)
class Pattern:
    """Steps with the variables of their arguments, numbered by first occurrence."""

    actions: tuple[str, ...]
    args: tuple[tuple[int, ...], ...]

    @property
    def variables(self) -> int:
        return 1 + max((v for a in self.args for v in a), default=-1)

    def positions(self) -> list[list[tuple[int, int]]]:
        out: list[list[tuple[int, int]]] = [[] for _ in range(self.variables)]
        for s, args in enumerate(self.args):
            for j, v in enumerate(args):
                out[v].append((s, j))
        return out


@dataclass(frozen=True)
class Window:
    plan: int
    start: int
    orientations: tuple[Orientation, ...]
    pattern: Pattern


def _orientations(
    steps: Sequence[SimpleStep], groups: dict[str, tuple[tuple[int, ...], ...]]
) -> tuple[Orientation, ...]:
    per_step = []
    for action, values in steps:
        identity = (tuple(range(len(values))),)
        per_step.append(
            dedup(
                tuple(values[perm[i]] for i in range(len(values)))
                for perm in groups.get(action, identity)
            )
        )
    return tuple(itertools.product(*per_step))


def _canonical(
    actions: tuple[str, ...],
    orientations: Sequence[Orientation],
    types: dict[tuple[str, int], int],
) -> Pattern:
    best: tuple[tuple[int, ...], ...] | None = None
    for o in orientations:
        ids: dict[tuple[int, Value], int] = {}
        args = tuple(
            tuple(ids.setdefault((types[(actions[s], j)], v), len(ids)) for j, v in enumerate(vals))
            for s, vals in enumerate(o)
        )
        if best is None or args < best:
            best = args
    assert best is not None
    return Pattern(actions, best)


def _meet(patterns: Sequence[Pattern]) -> Pattern:
    """The pattern sharing only what every one of ``patterns`` shares."""
    first = patterns[0]
    ids: dict[tuple[int, ...], int] = {}
    args = tuple(
        tuple(
            ids.setdefault(tuple(p.args[s][j] for p in patterns), len(ids))
            for j in range(len(first.args[s]))
        )
        for s in range(len(first.args))
    )
    return Pattern(first.actions, args)


def _variable_names(pattern: Pattern, domain: Domain) -> list[str]:
    """A name per variable: the parameter name where it first occurs, made unique."""
    names: list[str] = []
    taken: set[str] = set()
    for positions in pattern.positions():
        s, j = positions[0]
        action = domain.action(pattern.actions[s])
        assert action is not None
        base = action.params[j]
        name = base
        if name in taken:
            name = f"{base}_{s + 1}"
        k = 2
        while name in taken:
            name = f"{base}_{s + 1}_{k}"
            k += 1
        taken.add(name)
        names.append(name)
    return names


def _pattern_spec(name: str, pattern: Pattern, names: list[str]) -> str:
    steps = " ; ".join(
        f"{a}({','.join(names[v] for v in args)})" if args else a
        for a, args in zip(pattern.actions, pattern.args, strict=True)
    )
    head = f"{name}({','.join(names)})" if names else name
    return f"macro {head} = {steps}."


def windows(
    domain: Domain, plans: Sequence[PlanTrace], max_length: int, iterated: bool = False
) -> dict[tuple[str, ...], list[Window]]:
    """Every window of 2..max_length steps of the plans, by its actions, in plan order; with
    ``iterated``, also every span of 1..max_length whole runs of one action that is longer
    (:func:`~macrogen.suggest.iterated.run_spans`)."""
    types = argument_types(domain)
    groups = {a.name: action_symmetries(a, types) for a in domain.actions}
    out: dict[tuple[str, ...], list[Window]] = defaultdict(list)
    for pi, p in enumerate(plans):
        spans = [(i, k) for k in range(2, max_length + 1) for i in range(len(p.steps) - k + 1)]
        if iterated:
            spans += run_spans([a for a, _ in p.steps], max_length)
        for i, k in spans:
            steps = p.steps[i : i + k]
            actions = tuple(a for a, _ in steps)
            orientations = _orientations(steps, groups)
            pattern = _canonical(actions, orientations, types)
            out[actions].append(Window(pi, i, orientations, pattern))
    return out


def plan_candidates(
    domain: Domain, windows: dict[tuple[str, ...], list[Window]]
) -> list[Candidate]:
    """A candidate per argument-sharing pattern seen, and per sequence of actions seen with
    several patterns, the pattern sharing only what all of them share."""
    out: list[Candidate] = []
    for actions, ws in windows.items():
        patterns = sorted({w.pattern for w in ws})
        if len(patterns) > 1:
            meet = _meet(patterns)
            if meet not in patterns:
                patterns.append(meet)
        for pattern in patterns:
            names = _variable_names(pattern, domain)
            text = _pattern_spec(f"{TEMP}{len(out)}", pattern, names)
            out.append(Candidate(actions, temp_spec(text), text, pattern, names))
    return out
