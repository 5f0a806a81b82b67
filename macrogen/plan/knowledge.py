"""The planner's knowledge files for the shipped models, chosen by the encoding's content.

In: the encoding files of a plan. Out: a :class:`Knowledge` (the files to load beside them,
and why, or why none). The shipped models (``encodings/base/saes.lp``, its compact form
``saes_compact.lp`` and ``standard.lp``) come with knowledge files that keep every optimal
plan length and cut the search: symmetry breaking
(``saes_symmetry.lp``) and a bound on the steps left (``saes_bound.lp``,
``standard_bound.lp``), see docs/domain.md, "Planner knowledge".

An encoding is one of the shipped models when its statements, in clingo's normal form
(comments, layout and order aside; ``#include``\\ d files read in), are exactly the model's. Its
file name plays no part: a renamed copy is recognised, a model with one more condition is not
(its knowledge files might cut its plans). Knowledge is added only to the model alone: with
other files loaded beside it (``--add``), or a constant of a knowledge file set from outside
(``--const setup=1``), none is added, since the files were written for the model as shipped.

The copies used here are package data (``macrogen/data/knowledge/``), made from
``encodings/base/`` by ``macrogen regenerate`` (and checked by ``--check``), so that the
installed product needs no checkout.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

__all__ = ["DATA", "FORMULATIONS", "GUIDANCE", "MODELS", "Knowledge", "normal_form", "select"]

DATA = Path(__file__).resolve().parent.parent / "data" / "knowledge"
"""Where the shipped models and their knowledge files are, as package data."""

MODELS: dict[str, tuple[str, ...]] = {
    "saes.lp": ("saes_symmetry.lp", "saes_bound.lp"),
    # the same model written to ground less: its knowledge files are saes.lp's (they read the
    # actions and fluents, which are the same)
    "saes_compact.lp": ("saes_symmetry.lp", "saes_bound.lp"),
    "standard.lp": ("standard_bound.lp",),
}
"""Each shipped model (a file of :data:`DATA`) and its knowledge files, in loading order."""

GUIDANCE: dict[str, str] = {
    "saes.lp": "saes_heuristic.lp",
    "saes_compact.lp": "saes_heuristic.lp",
}
"""Each shipped model's search guidance for the satisficing mode: one-shot ``#heuristic``
directives, loaded with ``--heuristic=Domain``. They order clingo's decisions and keep every
answer set."""


FORMULATIONS: dict[str, str] = {"saes.lp": "saes_compact.lp"}
"""Each shipped model that the planner solves in another form of the same model, one that
grounds less (same actions, fluents and transitions: tests/test_compact.py). Every plan found
on it is replayed on the encoding as given, with the same knowledge files, before it is
reported."""


@dataclass(frozen=True)
class Knowledge:
    """The knowledge files chosen for an encoding: ``files`` (absolute paths; empty when none
    applies), ``model`` (the shipped model recognised, or None) and ``reason`` (one line)."""

    files: tuple[str, ...]
    model: str | None
    reason: str
    names: tuple[str, ...] = field(default=())
    guidance: str | None = None  # the model's satisficing guidance file (absolute), if any
    formulation: str | None = None  # the form of the model that is solved (absolute), if any

    def to_json(self) -> dict[str, Any]:
        out = {"model": self.model, "added": list(self.names), "reason": self.reason}
        if self.formulation is not None:
            out["solved_as"] = Path(self.formulation).name
        return out


def normal_form(files: Sequence[str | Path]) -> tuple[str, ...]:
    """The program's statements in clingo's normal form, sorted (a multiset: order aside)."""
    from macrogen.asp import parse_program

    parsed = parse_program([str(f) for f in files])
    statements = (str(s) for f in parsed.files for s in parsed.raw.get(f, []))
    # `#program base.` says nothing in a multiset of one part's statements: a file that
    # only includes a shipped model (`#include "saes.lp".`) has one of its own
    return tuple(sorted(s for s in statements if s != "#program base."))


@cache
def _shipped() -> dict[tuple[str, ...], str]:
    """Normal form -> name of each shipped model."""
    return {normal_form([DATA / name]): name for name in MODELS}


def _constants(path: Path) -> set[str]:
    from macrogen.asp import parse_program

    parsed = parse_program([str(path)])
    return {s.name for s in parsed.statements if s.kind == "const"}


def select(encoding: Sequence[str | Path], constants: Collection[str] = ()) -> Knowledge:
    """The knowledge files for ``encoding`` (the files loaded as the encoding) planned with
    ``constants`` set from outside (their names)."""
    if len(encoding) != 1:
        return Knowledge((), None, "none added: other encoding files are loaded beside it")
    if not DATA.is_dir():  # pragma: no cover - a broken installation
        return Knowledge((), None, f"none added: the package data {DATA} is missing")
    model = _shipped().get(normal_form(encoding))
    if model is None:
        return Knowledge((), None, "none added: the encoding is not one of the shipped models")
    names = MODELS[model]
    paths = [DATA / n for n in names]
    clash = sorted({c for p in paths for c in _constants(p)} & set(constants))
    if clash:
        return Knowledge(
            (),
            model,
            f"none added: the encoding is the shipped {model}, but --const sets "
            f"{', '.join(clash)}, a constant of its knowledge files",
        )
    guidance = GUIDANCE.get(model)
    formulation = FORMULATIONS.get(model)
    solved_as = (
        f"; solved as {formulation} (the same model, less grounding), each plan replayed on "
        "the encoding as given"
        if formulation
        else ""
    )
    return Knowledge(
        tuple(str(p) for p in paths),
        model,
        f"the encoding is the shipped model {model}, recognised by its content; its knowledge "
        f"files keep every optimal plan length{solved_as}",
        names,
        str(DATA / guidance) if guidance else None,
        str(DATA / formulation) if formulation else None,
    )
