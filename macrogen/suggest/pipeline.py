"""The two runs of the suggester: :func:`suggest` (candidates from plans or from structure,
composed, sized, ranked) and :func:`evaluate` (the macros of a specification scored on plans).

In: the parsed :class:`~macrogen.model.Domain`, the plans to mine (``None``: from structure)
or a specification, the options and an instance to ground on. Out: a
:class:`~macrogen.suggest.results.Suggestions` with the suggestions best first and the
candidates dropped, each with its reason.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from macrogen.compose import compose
from macrogen.errors import InputError
from macrogen.model import Domain, Var
from macrogen.spec import MacroSpec
from macrogen.suggest.candidates import TEMP, Candidate
from macrogen.suggest.composing import composed
from macrogen.suggest.explain import to_suggestion, unique_name
from macrogen.suggest.ground import ground_sizes
from macrogen.suggest.iterated import iterated_name, iterated_text
from macrogen.suggest.occurrences import frequent
from macrogen.suggest.patterns import Pattern, plan_candidates, windows
from macrogen.suggest.ranking import order, rewritten, score, together, undominated
from macrogen.suggest.results import Dropped, PlanTrace, Suggestion, Suggestions
from macrogen.suggest.structure import linked, structure_candidates

__all__ = ["RANKINGS", "evaluate", "suggest"]

RANKINGS = ("alone", "together")


def suggest(
    domain: Domain,
    plans: Sequence[PlanTrace] | None,
    *,
    max_length: int = 3,
    max_arity: int | None = None,
    min_count: int = 2,
    top: int | None = 10,
    ground_on: str | Path | None = None,
    rank: str = "alone",
    iterated: bool = False,
) -> Suggestions:
    """Suggest macros for ``domain``: from ``plans`` when given, else from its structure.

    From plans, ``score = 100 * saved / steps / log2(2 + ground / base)``: ``saved`` is what
    replacing the candidate's non-overlapping occurrences by one step each saves, ``steps``
    all steps of the plans, ``ground`` the candidate's static matches and ``base`` those of
    all simple actions together on ``ground_on`` (without an instance the divisor is 1).
    With ``rank="together"``, ``saved`` is what the candidate saves on top of the
    suggestions ranked above it (plans rewritten with the fewest steps), so that the top N
    form a set. Candidates occurring fewer than ``min_count`` times are left out.

    From structure, ``score = links / log2(2 + ground / base)``, ``links`` the preconditions
    of its steps that earlier steps achieve; a chain whose steps are not all connected by
    such links after binding, or with a step undone by the next one, is left out.

    Either way a candidate with more than ``max_arity`` parameters, refused by the composer,
    or dominated (same steps, no more occurrences or links, no smaller ground size or arity
    than another) is dropped, with the reason in :attr:`Suggestions.dropped`.

    With ``iterated``, spans of up to ``max_length`` runs of one action are candidates too,
    written with powers when that composes the same (:mod:`macrogen.suggest.iterated`).
    """
    _check_options(plans, max_length, max_arity, min_count, top, rank)
    dropped: list[Dropped] = []
    candidates, n_candidates = _candidates(
        domain, plans, max_length, max_arity, min_count, dropped, iterated
    )
    base_ground = ground_sizes(domain, candidates, ground_on)
    if ground_on is not None and plans is None:
        candidates = _applicable(candidates, ground_on, dropped)
    steps_total = sum(len(p.steps) for p in plans) if plans is not None else 0
    chosen = _ranked(candidates, plans, rank, top, steps_total, base_ground, dropped)
    out = _named(domain, chosen, steps_total, base_ground, plans, iterated and plans is not None)
    return Suggestions(
        mode="structure" if plans is None else "plans",
        encoding=", ".join(domain.files),
        suggestions=tuple(out),
        dropped=tuple(dropped),
        max_length=max_length,
        plans=len(plans) if plans is not None else 0,
        steps=steps_total,
        base_ground=base_ground,
        ground_on=None if ground_on is None else str(ground_on),
        candidates=n_candidates,
        rank=rank if plans is not None else "alone",
        rewritten=rewritten(plans, chosen) if plans is not None else None,
        iterated=iterated and plans is not None,
    )


def _named(
    domain: Domain,
    chosen: Sequence[Candidate],
    steps_total: int,
    base_ground: int | None,
    plans: Sequence[PlanTrace] | None,
    iterated: bool,
) -> list[Suggestion]:
    """The suggestions with their final names (by their steps; with ``iterated``, a macro with
    a run is named and written by its runs when the power form is the same macro)."""
    taken: set[str] = {a.name for a in domain.actions}
    out: list[Suggestion] = []
    for c in chosen:
        text = iterated_text(domain, c, TEMP) if iterated else None
        base = iterated_name(c.actions) if text is not None else "_".join(c.actions)
        name = unique_name(base, taken)
        spec = None if text is None else text.replace(TEMP, name, 1)
        out.append(to_suggestion(c, name, steps_total, base_ground, plans, spec))
    return out


def _candidates(
    domain: Domain,
    plans: Sequence[PlanTrace] | None,
    max_length: int,
    max_arity: int | None,
    min_count: int,
    dropped: list[Dropped],
    iterated: bool = False,
) -> tuple[list[Candidate], int]:
    """The candidates that compose (from plans: that occur often enough), and how many there
    were before any was dropped."""
    if plans is None:
        candidates = structure_candidates(domain, max_length)
        n_candidates = len(candidates)
        candidates = composed(domain, candidates, max_arity, dropped)
        return linked(domain, candidates, dropped), n_candidates
    ws = windows(domain, plans, max_length, iterated)
    candidates = plan_candidates(domain, ws)
    n_candidates = len(candidates)
    candidates = frequent(candidates, ws, min_count, [], dropped)
    candidates = composed(domain, candidates, max_arity, dropped)
    # again with the comparisons of the composed macros (take ; take: other grippers)
    return frequent(candidates, ws, min_count, None, dropped), n_candidates


def _ranked(
    candidates: list[Candidate],
    plans: Sequence[PlanTrace] | None,
    rank: str,
    top: int | None,
    steps_total: int,
    base_ground: int | None,
    dropped: list[Dropped],
) -> list[Candidate]:
    """The candidates scored, the dominated dropped, the best ``top`` first (with
    ``rank="together"``, each by what it saves on top of those above it)."""
    for c in candidates:
        c.score = score(c, c.saved if plans is not None else 0, steps_total, base_ground)
    candidates = undominated(candidates, plans is not None, dropped)
    candidates.sort(key=order)
    if plans is not None and rank == "together":
        return together(candidates, plans, steps_total, base_ground, top, dropped)
    return candidates if top is None else candidates[:top]


def _check_options(
    plans: Sequence[PlanTrace] | None,
    max_length: int,
    max_arity: int | None,
    min_count: int,
    top: int | None,
    rank: str,
) -> None:
    if max_length < 2:
        raise InputError(f"--max-length must be at least 2, not {max_length}")
    if max_arity is not None and max_arity < 0:
        raise InputError(f"--max-arity must not be negative, not {max_arity}")
    if min_count < 1:
        raise InputError(f"--min-count must be at least 1, not {min_count}")
    if top is not None and top < 1:
        raise InputError(f"--top must be at least 1, not {top}")
    if rank not in RANKINGS:
        raise InputError(f"unknown ranking '{rank}' (expected one of {', '.join(RANKINGS)})")
    if plans is not None and not plans:
        raise InputError("no plans to learn from")


def _applicable(
    candidates: list[Candidate], ground_on: str | Path, dropped: list[Dropped]
) -> list[Candidate]:
    """The chains that ground to something on ``ground_on``: one that grounds to nothing
    never applies there (a pattern seen in plans does apply, only on other instances)."""
    for c in candidates:
        if c.ground == 0:
            reason = f"grounds to nothing on {ground_on} (its static conditions never hold)"
            dropped.append(Dropped(c.actions, c.shown, reason))
    return [c for c in candidates if c.ground != 0]


def evaluate(
    domain: Domain,
    plans: Sequence[PlanTrace],
    specs: Sequence[MacroSpec],
    *,
    ground_on: str | Path | None = None,
) -> Suggestions:
    """Score the macros of a specification on ``plans`` as :func:`suggest` scores its
    candidates (``rank="alone"``), in the specification's order, with the plans' rewritten
    length when all of them are used. A macro whose steps have arguments other than variables
    is not matched against plans, and is left out."""
    if not plans:
        raise InputError("no plans to learn from")
    dropped: list[Dropped] = []
    candidates = _spec_candidates(domain, specs, dropped)
    longest = max((len(c.actions) for c in candidates), default=2)
    ws = windows(domain, plans, max(2, longest))
    candidates = frequent(candidates, ws, 0, None, dropped)
    base_ground = ground_sizes(domain, candidates, ground_on)
    steps_total = sum(len(p.steps) for p in plans)
    for c in candidates:
        c.score = score(c, c.saved, steps_total, base_ground)
    out = [to_suggestion(c, c.spec.name, steps_total, base_ground, plans) for c in candidates]
    return Suggestions(
        mode="evaluate",
        encoding=", ".join(domain.files),
        suggestions=tuple(out),
        dropped=tuple(dropped),
        max_length=max(2, longest),
        plans=len(plans),
        steps=steps_total,
        base_ground=base_ground,
        ground_on=None if ground_on is None else str(ground_on),
        candidates=len(specs),
        rewritten=rewritten(plans, candidates),
    )


def _spec_candidates(
    domain: Domain, specs: Sequence[MacroSpec], dropped: list[Dropped]
) -> list[Candidate]:
    """The macros of a specification, composed, with the argument sharing of their steps;
    one with a constant argument is dropped."""
    table = {s.name: s for s in specs}
    candidates: list[Candidate] = []
    for spec in specs:
        comp = compose(domain, spec, table)
        steps = comp.macro.steps
        text = comp.macro.spec_text()
        actions = tuple(s.action for s in steps)
        if not all(isinstance(a, Var) for s in steps for a in s.args):
            reason = "its steps have constant arguments, which are not matched against plans"
            dropped.append(Dropped(actions, text, reason))
            continue
        ids: dict[str, int] = {}
        args = tuple(
            tuple(ids.setdefault(a.name, len(ids)) for a in s.args if isinstance(a, Var))
            for s in steps
        )
        candidates.append(Candidate(actions, spec, text, Pattern(actions, args), list(ids), comp))
    return candidates
