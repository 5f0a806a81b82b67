"""Where a candidate occurs in the plans: the windows it can replace, and how many at once.

In: candidates with their patterns, the plans' windows
(:func:`~macrogen.suggest.patterns.windows`) and the comparisons to check (those of the
composed macro: ``take ; take`` needs two grippers). Out: :func:`frequent` sets each
candidate's ``starts`` and ``occurrences`` (non-overlapping windows) and keeps those that
occur often enough, the others dropped with the reason.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

from macrogen.model import Cmp, Num, Str, Sym, Term, Var
from macrogen.suggest.candidates import Candidate
from macrogen.suggest.patterns import Pattern, Window
from macrogen.suggest.results import Dropped, Value

__all__ = ["Matcher", "frequent", "non_overlapping"]


def _order_key(v: Value) -> tuple[int, int | str]:
    return (0, v) if isinstance(v, int) else (1, v)


def _term_value(t: Term, binding: dict[str, Value]) -> Value | None:
    if isinstance(t, Var):
        return binding.get(t.name)
    if isinstance(t, Num):
        return t.value
    if isinstance(t, Sym):
        return t.name
    if isinstance(t, Str):
        return t.value
    return None


def _holds(c: Cmp, binding: dict[str, Value]) -> bool:
    """Whether comparison ``c`` holds under ``binding`` (True when it cannot be evaluated)."""
    x, y = _term_value(c.left, binding), _term_value(c.right, binding)
    if x is None or y is None:
        return True
    kx, ky = _order_key(x), _order_key(y)
    return {
        "=": kx == ky,
        "!=": kx != ky,
        "<": kx < ky,
        "<=": kx <= ky,
        ">": kx > ky,
        ">=": kx >= ky,
    }[c.op]


class Matcher:
    """Which windows a candidate can replace: its sharing holds in some orientation, and so do
    the comparisons of the composed macro (``take ; take`` needs other grippers)."""

    def __init__(self, pattern: Pattern, names: list[str], checks: Sequence[Cmp]) -> None:
        self.positions = pattern.positions()
        self.names = names
        self.checks = list(checks)

    def __call__(self, window: Window) -> bool:
        for o in window.orientations:
            binding: dict[str, Value] = {}
            ok = True
            for name, positions in zip(self.names, self.positions, strict=True):
                s, j = positions[0]
                value = o[s][j]
                if any(o[s2][j2] != value for s2, j2 in positions[1:]):
                    ok = False
                    break
                binding[name] = value
            if ok and all(_holds(c, binding) for c in self.checks):
                return True
        return False


def frequent(
    candidates: list[Candidate],
    windows: dict[tuple[str, ...], list[Window]],
    min_count: int,
    checks: list[Cmp] | None,
    dropped: list[Dropped],
) -> list[Candidate]:
    """Find where each candidate occurs (with ``checks``, or the comparisons of its composed
    macro when None); keep those occurring at least ``min_count`` times."""
    kept: list[Candidate] = []
    for c in candidates:
        assert c.pattern is not None and c.names is not None
        if checks is None:
            assert c.comp is not None
            mine = [s for s in c.comp.macro.schema.static if isinstance(s, Cmp)]
        else:
            mine = checks
        match = Matcher(c.pattern, c.names, mine)
        starts: dict[int, set[int]] = defaultdict(set)
        for w in windows[c.actions]:
            if match(w):
                starts[w.plan].add(w.start)
        c.starts = dict(starts)
        c.occurrences = sum(non_overlapping(s, len(c.actions)) for s in c.starts.values())
        if c.occurrences < min_count:
            n = c.occurrences
            reason = f"{n} occurrence{'s' if n != 1 else ''}, fewer than --min-count {min_count}"
            dropped.append(Dropped(c.actions, c.shown, reason))
            continue
        kept.append(c)
    return kept


def non_overlapping(starts: set[int], k: int) -> int:
    """Windows of ``k`` steps at ``starts`` that can be replaced at once (greedily from the
    left, which is optimal for windows of one length)."""
    n, end = 0, -1
    for s in sorted(starts):
        if s >= end:
            n, end = n + 1, s + k
    return n
