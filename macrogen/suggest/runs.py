"""Runs of one action in a plan, and the spans of whole runs that are mined as windows.

In: the actions of a plan. Out: :func:`runs` (consecutive repeats merged) and
:func:`run_spans`, the spans of a plan made of 1..K whole runs and longer than K steps: the
windows that ``suggest(..., iterated=True)`` mines beside those of 2..K steps, so that a whole
session is a candidate however many rotations it has.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

__all__ = ["MAX_STEPS", "run_spans", "runs"]

# Longest span mined as one window: a session of the articulated domain at 12 angles is 9
# steps (move, take, six rotations, release); beyond this the orientations multiply.
MAX_STEPS = 16


def runs(actions: Sequence[str]) -> list[tuple[str, int]]:
    """``actions`` as (action, repetitions), consecutive repeats merged."""
    out: list[tuple[str, int]] = []
    for a in actions:
        if out and out[-1][0] == a:
            out[-1] = (a, out[-1][1] + 1)
        else:
            out.append((a, 1))
    return out


def run_spans(actions: Sequence[str], max_runs: int) -> Iterator[tuple[int, int]]:
    """(start, steps) of every span of ``actions`` made of 1..``max_runs`` whole runs, longer
    than ``max_runs`` steps and at most :data:`MAX_STEPS` (shorter spans are the ordinary
    windows)."""
    starts: list[int] = []
    pos = 0
    for _, k in runs(actions):
        starts.append(pos)
        pos += k
    starts.append(pos)
    n = len(starts) - 1
    for i in range(n):
        for j in range(i + 1, min(n, i + max_runs) + 1):
            length = starts[j] - starts[i]
            if max_runs < length <= MAX_STEPS:
                yield starts[i], length
