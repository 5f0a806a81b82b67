"""Scores and ranking: the documented score of each candidate, dominated candidates left out,
the best first (alone, or each on top of those above it), and the plans rewritten with them.

In: candidates with their occurrences or causal links and ground sizes, the plans' total
steps and the simple actions' ground size. Out: :func:`score`; :func:`undominated` and
:func:`together` (the kept candidates, the others dropped with the reason); :func:`order`,
the sort key, best first; :func:`rewritten`, the plans' steps with every chosen macro used.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence

from macrogen.suggest.candidates import Candidate
from macrogen.suggest.results import Dropped, PlanTrace

__all__ = ["order", "rewritten", "score", "together", "undominated"]


def _divisor(ground: int | None, base: int | None) -> float:
    if ground is None or not base:
        return 1.0
    return math.log2(2 + ground / base)


def _link_weight(c: Candidate) -> float:
    """Causal links, those between two steps of one action (``go ; go``) counting half: a
    repetition often does what one step could, or is better left to the planner's search."""
    assert c.comp is not None
    actions = [s.action for s in c.comp.macro.steps]
    return sum(1.0 if actions[j] != actions[k] else 0.5 for j, k, _ in c.links or ())


def score(c: Candidate, saved: int, steps_total: int, base: int | None) -> float:
    if c.links is not None:
        return round(_link_weight(c) / _divisor(c.ground, base), 3)
    if not steps_total:
        return 0.0
    return round(100 * saved / steps_total / _divisor(c.ground, base), 3)


def undominated(
    candidates: list[Candidate], from_plans: bool, dropped: list[Dropped]
) -> list[Candidate]:
    """Candidates that no other of the same steps beats on gain, ground size and arity."""

    def merit(c: Candidate) -> tuple[float, float, float]:
        gain = c.occurrences if from_plans else len(c.links or ())
        ground = math.inf if c.ground is None else c.ground
        return (gain, -ground, -c.arity)

    by_actions: dict[tuple[str, ...], list[Candidate]] = defaultdict(list)
    for c in candidates:
        by_actions[c.actions].append(c)
    kept: list[Candidate] = []
    for c in candidates:
        mine = merit(c)
        better = next(
            (
                d
                for d in by_actions[c.actions]
                if d is not c
                and merit(d) != mine
                and all(x >= y for x, y in zip(merit(d), mine, strict=True))
            ),
            None,
        )
        if better is not None:
            dropped.append(Dropped(c.actions, c.shown, f"dominated by {better.shown}"))
            continue
        kept.append(c)
    return kept


def _compressed(n: int, macros: Sequence[tuple[int, set[int]]]) -> int:
    """The fewest steps of a plan of ``n`` steps with macros ``(length, starts)`` replacing
    the windows where they occur."""
    f = [0] * (n + 1)
    for i in range(n - 1, -1, -1):
        best = f[i + 1] + 1
        for k, starts in macros:
            if i in starts and f[i + k] + 1 < best:
                best = f[i + k] + 1
        f[i] = best
    return f[0]


def together(
    candidates: list[Candidate],
    plans: Sequence[PlanTrace],
    steps_total: int,
    base: int | None,
    top: int | None,
    dropped: list[Dropped],
) -> list[Candidate]:
    """Rank greedily by what each candidate saves on top of those ranked above it."""
    chosen: list[Candidate] = []
    current = [len(p.steps) for p in plans]
    remaining = list(candidates)
    while remaining and (top is None or len(chosen) < top):
        best: tuple[tuple[float, int, int, str], Candidate, dict[int, int]] | None = None
        for c in remaining:
            lengths = _lengths_with(c, chosen, plans)
            c.gain = sum(current[pi] - n for pi, n in lengths.items())
            key = (-score(c, c.gain, steps_total, base), len(c.actions), c.arity, c.text)
            if best is None or key < best[0]:
                best = (key, c, lengths)
        assert best is not None
        _, pick, lengths = best
        if pick.gain is None or pick.gain <= 0:
            break
        remaining.remove(pick)
        pick.score = score(pick, pick.gain, steps_total, base)
        for pi, n in lengths.items():
            current[pi] = n
        chosen.append(pick)
    for c in remaining:
        if c.gain is not None and c.gain <= 0:
            reason = "saves no step on top of the suggestions ranked above it"
            dropped.append(Dropped(c.actions, c.shown, reason))
    return chosen


def _lengths_with(
    c: Candidate, chosen: Sequence[Candidate], plans: Sequence[PlanTrace]
) -> dict[int, int]:
    """The length of each plan where ``c`` occurs, rewritten with ``chosen`` and ``c``."""
    lengths: dict[int, int] = {}
    for pi, starts in c.starts.items():
        macros = [(len(d.actions), d.starts.get(pi, set())) for d in chosen]
        macros.append((len(c.actions), starts))
        lengths[pi] = _compressed(len(plans[pi].steps), macros)
    return lengths


def rewritten(plans: Sequence[PlanTrace], chosen: Sequence[Candidate]) -> int:
    """The steps of ``plans`` rewritten in the fewest steps with every one of ``chosen``."""
    return sum(
        _compressed(len(p.steps), [(len(c.actions), c.starts.get(pi, set())) for c in chosen])
        for pi, p in enumerate(plans)
    )


def order(c: Candidate) -> tuple[float, int, int, str]:
    return (-c.score, len(c.actions), c.arity, c.text)
