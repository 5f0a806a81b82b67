"""Iterated macros from plans: windows counted in runs of one action, and the ``^k`` form.

A *run* is one action repeated in consecutive steps of a plan (the rotations of a session,
``changeAngle ; changeAngle ; changeAngle``). In: the actions of a plan, or a composed
candidate. Out: :func:`run_spans`, the spans of a plan made of 1..K whole runs and longer
than K steps (the windows that ``suggest(..., iterated=True)`` mines beside those of 2..K
steps, so that a whole session is a candidate however many rotations it has);
:func:`iterated_text`, a candidate's spec written with powers (``take_links_to_move ;
changeAngle^3 ; release_links``) when that spec, its bindings inferred by the composer, gives
the very steps (the same argument sharing) as the candidate's own spec, else ``None``: the
power form is only shown when it stands for the same macro.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from macrogen.compose import compose
from macrogen.errors import MacrogenError
from macrogen.model import Domain, Step, term_vars
from macrogen.suggest.candidates import Candidate, temp_spec
from macrogen.walk import rename_term

__all__ = ["MAX_STEPS", "iterated_name", "iterated_text", "run_spans", "runs"]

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


def _has_run(actions: Sequence[str]) -> bool:
    return any(k > 1 for _, k in runs(actions))


def iterated_name(actions: Sequence[str]) -> str:
    """A name by the runs: ``take_links_to_move_changeAngle_x3_release_links``."""
    return "_".join(a if k == 1 else f"{a}_x{k}" for a, k in runs(actions))


def _shape(steps: Sequence[Step]) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """The steps with their variables renamed by first occurrence: the argument sharing."""
    names: dict[str, str] = {}
    for s in steps:
        for a in s.args:
            for v in term_vars(a):
                names.setdefault(v, f"V{len(names)}")
    return tuple((s.action, tuple(str(rename_term(a, names)) for a in s.args)) for s in steps)


def iterated_text(domain: Domain, c: Candidate, name: str) -> str | None:
    """The spec of ``c`` named ``name`` with its runs as powers, or ``None`` when ``c`` has no
    run or the power form (bindings inferred) composes to another macro than ``c``'s."""
    if c.comp is None or not _has_run(c.actions):
        return None
    steps = " ; ".join(a if k == 1 else f"{a}^{k}" for a, k in runs(c.actions))
    text = f"macro {name} = {steps}."
    try:
        comp = compose(domain, temp_spec(text))
    except MacrogenError:
        return None
    if _shape(comp.macro.steps) != _shape(c.comp.macro.steps):
        return None
    return text
