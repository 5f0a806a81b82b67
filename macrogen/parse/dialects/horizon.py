"""The horizon: which constant bounds time, and what it counts.

In the internal form the horizon constant ``H`` counts the steps: the goal is read at ``H``.
A program whose goal is read at ``timemax+1`` (the published study: actions at
``time(0..timemax)``, the goal after the last of them) counts one step less: ``timemax`` is
``H-1``. The rewrite puts ``H - offset`` for every occurrence of the constant and ``value +
offset`` in its ``#const``; the inverse puts ``H + offset`` back. The answer sets of the
user's program at ``timemax = h - offset`` are those of the internal one at ``H = h``.

A program without a horizon constant whose time steps are facts (``step(0..12).`` or
``step(0). step(1). ...`` in the instance) gets one: the facts become ``step(0..H)`` with
``#const H = 12.``, so that the planner can set the horizon.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from macrogen.asp import Parsed, SourceStatement
from macrogen.errors import ClassificationError
from macrogen.model import (
    Atom,
    BinOp,
    Interval,
    Num,
    Rule,
    Sym,
    Term,
    map_rule,
    map_terms,
    simplify,
)
from macrogen.parse.dialects.common import rewritten, with_rule, without_statements
from macrogen.timing import ACTION, TimeModel, key, offset_in
from macrogen.walk import atoms_of, fresh_name


def goal_offset(parsed: Parsed, tm: TimeModel) -> int:
    """How far past the horizon constant the last state is read (``timemax+1``: 1)."""
    if tm.horizon is None:
        return 0
    found: list[int] = []
    for i, s in enumerate(parsed.statements):
        if s.rule is None:
            continue
        for a, _ in atoms_of(s.rule):
            k = key(a)
            pos = tm.positions.get(k)
            if pos is None or tm.levels.get(k) == ACTION:
                continue
            ref = offset_in(a.args[pos], tm.rule_var.get(i), tm)
            if ref is not None and ref.horizon:
                found.append(ref.horizon_offset)
    return max(found, default=0)


def shifted(parsed: Parsed, horizon: str, offset: int) -> Parsed:
    """Every ``horizon`` read as ``horizon - offset``; its ``#const`` value ``+ offset``."""

    def term(t: Term) -> Term:
        return simplify(
            map_terms(t, lambda x: BinOp("-", x, Num(offset)) if x == Sym(horizon) else None)
        )

    out = rewritten(parsed, lambda _i, _s, r: map_rule(r, term))
    for i, s in enumerate(out.statements):
        if s.kind == "const" and s.name == horizon and s.value is not None:
            value = simplify(BinOp("+", s.value, Num(offset)))
            out.statements[i] = replace(s, value=value, internal=f"#const {horizon} = {value}.")
    return out


@dataclass(frozen=True)
class TimeFacts:
    """Time steps written as facts ``pred(lo..hi)``: the constant macrogen gave them, and
    where the facts stood (the first of them holds ``pred(lo..H)`` in the internal form)."""

    horizon: str
    pred: str
    lo: int
    locations: tuple[str, ...]


def constant_for_facts(
    parsed: Parsed, tm: TimeModel, name: str | None = None
) -> tuple[Parsed, TimeFacts | None]:
    """Time steps given as facts and no constant: the facts as ``p(lo..H)``, ``#const H``
    (``H`` is ``name``, or a fresh one)."""
    if tm.horizon is not None or tm.time_pred is None:
        return parsed, None
    facts = [
        (i, s)
        for i, s in enumerate(parsed.statements)
        if s.rule is not None
        and isinstance(s.rule.head, Atom)
        and not s.rule.body
        and s.rule.head.pred == tm.time_pred
        and len(s.rule.head.args) == 1
    ]
    values: set[int] = set()
    for _, s in facts:
        assert s.rule is not None and isinstance(s.rule.head, Atom)
        values |= _numbers(s.rule.head.args[0], s)
    if not values:
        return parsed, None
    lo, hi = min(values), max(values)
    if values != set(range(lo, hi + 1)):
        raise ClassificationError(
            f"the time steps {tm.time_pred}/1 are not one range {lo}..{hi}: macrogen plans "
            "over consecutive steps",
            facts[0][1].location,
        )
    names = {s.name for s in parsed.statements if s.name}
    horizon = name or fresh_name("horizon", names, plain=True)
    out = without_statements(parsed)
    first = facts[0][0]
    skip = {i for i, _ in facts}
    for i, s in enumerate(parsed.statements):
        if i == first:
            fact = Rule(Atom(tm.time_pred, (Interval(Num(lo), Sym(horizon)),)), (), s.location)
            out.statements.append(
                SourceStatement(
                    "const",
                    "",
                    s.location,
                    ("base", ()),
                    name=horizon,
                    value=Num(hi),
                    internal=f"#const {horizon} = {hi}.",
                )
            )
            out.statements.append(with_rule(s, fact))
        elif i not in skip:
            out.statements.append(s)
        else:
            out.statements.append(replace(s, kind="dropped", rule=None, internal=""))
    return out, TimeFacts(horizon, tm.time_pred, lo, tuple(str(s.location) for _, s in facts))


def _numbers(t: Term, s: SourceStatement) -> set[int]:
    if isinstance(t, Num):
        return {t.value}
    if isinstance(t, Interval) and isinstance(t.lo, Num) and isinstance(t.hi, Num):
        return set(range(t.lo.value, t.hi.value + 1))
    raise ClassificationError(
        f"cannot read the time steps {t}: expected numbers or a range lo..hi", s.location
    )
