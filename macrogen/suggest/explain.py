"""A ranked candidate as a :class:`~macrogen.suggest.results.Suggestion`: its final name, its
spec, and the reasons of its score in words.

In: a candidate with its figures, the name it is given, the plans' total steps, the simple
actions' ground size, and the plans (``None`` from structure). Out: the Suggestion, whose
``why`` says what the score is made of.
"""

from __future__ import annotations

from collections.abc import Sequence

from macrogen.suggest.candidates import Candidate
from macrogen.suggest.results import PlanTrace, Suggestion

__all__ = ["to_suggestion", "unique_name"]


def unique_name(base: str, taken: set[str]) -> str:
    """``base``, else ``base_2``, ``base_3``, ...: the first not in ``taken`` (then taken).
    Not :func:`macrogen.walk.fresh_name`, which numbers from ``base_1``: the names of the
    suggestions are the documented output."""
    name = base
    k = 2
    while name in taken:
        name = f"{base}_{k}"
        k += 1
    taken.add(name)
    return name


def _why(
    c: Candidate, steps_total: int, base: int | None, plans: Sequence[PlanTrace] | None
) -> str:
    parts: list[str] = []
    if plans is not None:
        share = 100 * c.saved / steps_total if steps_total else 0.0
        part = (
            f"{c.occurrences} occurrences in {c.plans} of {len(plans)} plans, saving {c.saved} "
            f"of {steps_total} steps ({share:.1f}%)"
        )
        if c.gain is not None:
            part += f", {c.gain} on top of the suggestions above"
        parts.append(part)
    else:
        links = c.links or []
        shown = "; ".join(t for _, _, t in links)
        n = len(links)
        parts.append(f"{n} precondition{'s' if n != 1 else ''} achieved within ({shown})")
    parts.append(f"arity {c.arity}")
    if c.ground is None:
        parts.append("ground size not estimated")
    elif base:
        parts.append(f"ground {c.ground} per step ({c.ground / base:.2f}x the simple actions')")
    else:
        parts.append(f"ground {c.ground} per step")
    return "; ".join(parts)


def to_suggestion(
    c: Candidate,
    name: str,
    steps_total: int,
    base: int | None,
    plans: Sequence[PlanTrace] | None,
    spec: str | None = None,
) -> Suggestion:
    """``c`` as a suggestion named ``name``; its spec is ``spec`` when given (the power form
    of an iterated macro), else the candidate's text."""
    assert c.comp is not None
    from_plans = plans is not None
    return Suggestion(
        name=name,
        steps=c.actions,
        spec=spec if spec is not None else c.text.replace(c.spec.name, name, 1),
        score=c.score,
        why=_why(c, steps_total, base, plans),
        arity=c.arity,
        ground=c.ground,
        occurrences=c.occurrences if from_plans else None,
        plans=c.plans if from_plans else None,
        saved=c.saved if from_plans else None,
        gain=c.gain,
        links=len(c.links or []) if not from_plans else None,
        bindings=c.comp.macro.notes if not from_plans else (),
    )
