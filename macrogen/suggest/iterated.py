"""Iterated macros from plans: windows counted in runs of one action, and the ``^k`` form.

A *run* is one action repeated in consecutive steps of a plan (the rotations of a session,
``changeAngle ; changeAngle ; changeAngle``; :mod:`macrogen.suggest.runs` finds them and the
spans of whole runs that the window miner adds). In: a composed candidate. Out:
:func:`iterated_text`, a candidate's spec written with powers (``take_links_to_move ;
changeAngle^3 ; release_links``) when that spec, its bindings inferred by the composer, gives
the very steps (the same argument sharing) as the candidate's own spec, else ``None``: the
power form is only shown when it stands for the same macro.
"""

from __future__ import annotations

from collections.abc import Sequence

from macrogen.compose import compose
from macrogen.errors import MacrogenError
from macrogen.model import Domain, Step, term_vars
from macrogen.suggest.candidates import Candidate, temp_spec
from macrogen.suggest.runs import runs
from macrogen.walk import rename_term

__all__ = ["iterated_name", "iterated_text"]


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
