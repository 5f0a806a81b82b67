"""Compare a macro's side with the composition's: the choice rule as one scope (its local
variables renamed onto the composition's, static conditions equal up to entailment), then
every effect, local constraint and auxiliary rule as a unit of its own.

The result lists what the macro lacks and what it has besides, as literals in clingo syntax
with the step of the sequence they come from."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from macrogen.check.entail import entails
from macrogen.check.match import Item, lit_vars, match_scope, rename_lit
from macrogen.check.sides import Side, Unit
from macrogen.model import Atom, BodyLit, Lit

__all__ = ["Comparison", "Found", "compare_sides", "unit_equal"]

KINDS = {
    "static": "static condition",
    "pre": "precondition",
    "pre_neg": "negative precondition",
    "pre_other": "condition",
    "add": "add effect",
    "delete": "delete",
    "conditional": "conditional effect",
    "constraint": "local constraint",
    "rule": "auxiliary rule",
    "upper": "choice bound",
    "statement": "statement",
}
# how a state must hold a fluent of the literal for the difference to show
_WANT = {"pre": "absent", "pre_neg": "present", "delete": "present", "add": "absent"}


@dataclass(frozen=True)
class Found:
    """One literal on one side only: ``lacks`` (the composition's, missing from the macro)
    or ``has`` (the macro's, missing from the composition)."""

    side: str
    kind: str  # a key of KINDS
    literal: str
    origin: str = ""
    fluent: Atom | None = None
    want: str | None = None


@dataclass
class Comparison:
    found: list[Found] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def _soft(tag: str) -> bool:
    return tag == "static"


def _apart(mine: Sequence[Item], sigma: dict[str, str], fixed: frozenset[str]) -> dict[str, str]:
    """``sigma``, and a name of its own for every other local variable of ``mine``."""
    out = dict(sigma)
    for _, lit in mine:
        for v in lit_vars(lit):
            if v not in fixed and v not in out:
                out[v] = f"M_{v}"
    return out


def _statics_equal(
    mine: Sequence[Item],
    theirs: Sequence[Item],
    sigma: dict[str, str],
    fixed: frozenset[str],
    rules: str,
) -> tuple[bool, bool]:
    """Whether the macro's static conditions imply the composition's, and back; the
    variables of the state-reading literals are fixed (they matched, or differ anyway)."""
    ren = _apart(mine, sigma, fixed)
    m_static = [rename_lit(lit, ren) for tag, lit in mine if _soft(tag)]
    t_static = [lit for tag, lit in theirs if _soft(tag)]
    shared = set(fixed)
    for tag, lit in theirs:
        if not _soft(tag):
            shared.update(lit_vars(lit))
    for tag, lit in mine:
        if not _soft(tag):
            shared.update(lit_vars(rename_lit(lit, ren)))
    return entails(m_static, t_static, shared, rules), entails(t_static, m_static, shared, rules)


def _scope(
    mine: Sequence[Item], theirs: Sequence[Item], fixed: frozenset[str], rules: str
) -> tuple[dict[str, str], list[int], list[int], str]:
    """Match one scope; what stays on each side (indices), and a note on entailment."""
    m = match_scope(mine, theirs, fixed, _soft)
    lacks, has = list(m.only_theirs), list(m.only_mine)
    note = ""
    if any(_soft(theirs[j][0]) for j in lacks) or any(_soft(mine[i][0]) for i in has):
        forward, backward = _statics_equal(mine, theirs, m.sigma, fixed, rules)
        if forward:
            lacks = [j for j in lacks if not _soft(theirs[j][0])]
        if backward:
            has = [i for i in has if not _soft(mine[i][0])]
        if forward and backward:
            note = "equal by entailment (clingo)"
    return m.sigma, lacks, has, note


def _show(tag: str, lit: BodyLit) -> str:
    return str(lit.atom) if tag == "pre" and isinstance(lit, Lit) else str(lit)


def compare_sides(mine: Side, theirs: Side, fixed: frozenset[str], rules: str) -> Comparison:
    """The differences between a macro's side (``mine``) and the composition's."""
    out = Comparison()
    sigma, lacks, has, note = _scope(mine.choice, theirs.choice, fixed, rules)
    if note:
        out.notes.append(f"static conditions {note}")
    taken = {v for _, lit in theirs.choice for v in lit_vars(lit)}
    for j in lacks:
        tag, lit = theirs.choice[j]
        atom = lit.atom if isinstance(lit, Lit) else None
        out.found.append(
            Found("lacks", tag, _show(tag, lit), theirs.origins[j], atom, _WANT.get(tag))
        )
    for i in has:
        tag, lit = mine.choice[i]
        names = {
            v: _readable(v, sigma, taken | fixed) if v not in fixed else v for v in lit_vars(lit)
        }
        shown = rename_lit(lit, names)
        atom = shown.atom if isinstance(shown, Lit) else None
        out.found.append(Found("has", tag, _show(tag, shown), "", atom, _WANT.get(tag)))
    if mine.upper != theirs.upper:
        if theirs.upper is not None:
            out.found.append(Found("lacks", "upper", theirs.upper))
        if mine.upper is not None:
            out.found.append(Found("has", "upper", mine.upper))
    _units(mine.units, theirs.units, fixed, rules, out)
    return out


def _readable(v: str, sigma: dict[str, str], taken: set[str]) -> str:
    """How to print the macro's variable ``v`` in what the macro has besides: as the
    composition's variable it matched, else by its own name unless the composition uses it."""
    if v in sigma:
        return sigma[v]
    return f"M_{v}" if v in taken else v


def unit_equal(m: Unit, t: Unit, fixed: frozenset[str], rules: str) -> str | None:
    """``None`` when the units differ, else a note (empty, or how they are equal)."""
    if m.kind != t.kind or (len(m.items) == 0 and len(t.items) != 0):
        return None
    _, lacks, has, note = _scope(m.items, t.items, fixed, rules)
    return None if lacks or has else note


def _distinct(
    units: Sequence[Unit], fixed: frozenset[str], rules: str, whose: str, out: Comparison
) -> list[Unit]:
    """``units`` less those equal to an earlier one (up to their own variables and
    entailment): rules that say the same thing twice say it once."""
    kept: list[Unit] = []
    for u in units:
        if any(unit_equal(u, k, fixed, rules) is not None for k in kept):
            out.notes.append(f"{KINDS[u.kind]} {u.text}: {whose} has it twice (the same rule)")
            continue
        kept.append(u)
    return kept


def _units(
    mine: Sequence[Unit], theirs: Sequence[Unit], fixed: frozenset[str], rules: str, out: Comparison
) -> None:
    # a unit written twice (an effect both directly and through an auxiliary the base's
    # rules read, as the emitter writes the study's `affected`) means it once
    mine = _distinct(mine, fixed, rules, "the macro", out)
    theirs = _distinct(theirs, fixed, rules, "the composition", out)
    used: set[int] = set()
    for m in mine:
        for j, t in enumerate(theirs):
            if j in used:
                continue
            note = unit_equal(m, t, fixed, rules)
            if note is not None:
                used.add(j)
                if note:
                    out.notes.append(f"{KINDS[m.kind]} {m.text}: {note}")
                break
        else:
            out.found.append(Found("has", m.kind, m.text, "", m.fluent, _WANT.get(m.kind)))
    for j, t in enumerate(theirs):
        if j not in used:
            out.found.append(Found("lacks", t.kind, t.text, t.origin, t.fluent, _WANT.get(t.kind)))
