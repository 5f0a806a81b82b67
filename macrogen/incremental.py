"""Derive clingo's multi-shot form of a one-shot time-indexed encoding.

The result has the parts of clingo's incremental mode: ``#program base.`` (statics and the
state at time 0), ``#program step(t).`` (what happens between states ``t-1`` and ``t``) and
``#program check(t).`` with ``#external query(t).`` (the goal at the horizon ``t``).

Each rule is placed by its time points (see :mod:`macrogen.timing`): with the state at ``T``
as point ``T`` and an action at ``T`` as point ``T + 1/2``, a rule whose latest point is the
action at ``T+k`` goes to ``step(t)`` with ``T := t-1-k``; one whose latest point is the state
at ``T+k`` goes to ``step(t)`` with ``T := t-k`` (and to ``base`` with ``T := 0`` when ``k`` is
0); a rule bounded by ``T < horizon`` exists for ``T`` in ``0..h-1`` and so takes
``T := t-1``. ``time(T)`` and the bound itself are dropped; a constraint on the state at the
horizon (the goal) goes to ``check(t)`` with ``query(t)`` added. What cannot be placed so is
refused with the rule's location, never guessed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from macrogen.asp import PASSING_KINDS, Parsed, SourceStatement
from macrogen.errors import ClassificationError, SourceLocation
from macrogen.horizon_edge import applies_past_horizon
from macrogen.model import (
    POS,
    Agg,
    AggElem,
    Atom,
    BinOp,
    BodyLit,
    Cmp,
    CondLit,
    Interval,
    Lit,
    Num,
    Rule,
    Sym,
    Term,
    Var,
    map_rule,
    map_terms,
    plus,
    simplify,
)
from macrogen.timing import ACTION, TimeModel, atoms_of, interval_var, key, offset_in

__all__ = ["MultiShot", "to_multishot"]

PARAM = "t"
QUERY = "query"


Line = tuple[str, SourceLocation | None]  # a statement's text and the rule it came from


@dataclass(frozen=True)
class MultiShot:
    """The three parts of a derived multi-shot program, as clingo text."""

    base: tuple[Line, ...]
    step: tuple[Line, ...]
    check: tuple[Line, ...]

    def text(self, header: str = "") -> str:
        return self.text_with_origins(header)[0]

    def text_with_origins(self, header: str = "") -> tuple[str, dict[int, SourceLocation]]:
        """The program text, and for each of its lines the source rule it was derived from."""
        out: list[Line] = []
        if header:
            out.extend((ln, None) for ln in header.rstrip("\n").split("\n"))
        out.append(("#program base.", None))
        out.extend(self.base)
        out.append(("", None))
        out.append((f"#program step({PARAM}).", None))
        out.extend(self.step)
        out.append(("", None))
        out.append((f"#program check({PARAM}).", None))
        out.append((f"#external {QUERY}({PARAM}).", None))
        out.extend(self.check)
        origins: dict[int, SourceLocation] = {}
        lines: list[str] = []
        for text, loc in out:
            for part in text.split("\n"):
                lines.append(part)
                if loc is not None:
                    origins[len(lines)] = loc
        return "\n".join(lines) + "\n", origins


def to_multishot(
    parsed: Parsed,
    tm: TimeModel,
    files: Sequence[str] | None = None,
    *,
    passing: bool = True,
) -> MultiShot:
    """The multi-shot form of the statements of ``parsed`` that come from ``files``
    (all of them when ``files`` is None); ``tm`` is the time model of the whole program.
    ``passing``: keep the statements that only show or choose among answer sets (#show,
    #minimize, #heuristic) in the base part; the planner leaves them out."""
    if tm.multishot:
        raise ClassificationError("the program is already in multi-shot form")
    base: list[Line] = []
    step: list[Line] = []
    check: list[Line] = []
    wanted = None if files is None else set(files)
    for idx, stm in enumerate(parsed.statements):
        if wanted is not None and stm.location.file not in wanted:
            continue
        if stm.kind == "program":
            if stm.name != "base" or stm.params:
                raise ClassificationError(
                    f"'#program {stm.name}' in a one-shot program: cannot derive its "
                    "multi-shot form",
                    stm.location,
                )
            continue
        if stm.kind == "dropped" or (stm.kind in PASSING_KINDS and not passing):
            continue
        if stm.kind != "rule":
            if stm.internal_text.strip():
                base.append((stm.internal_text.strip(), stm.location))
            continue
        if stm.raw or stm.rule is None:
            if _mentions(stm, tm):
                raise ClassificationError(
                    "cannot derive the multi-shot form of a rule macrogen does not read",
                    stm.location,
                )
            base.append((stm.internal_text.strip(), stm.location))
            continue
        placed = place_rule(stm.rule, tm.rule_var.get(idx), tm, stm)
        for part, rule in placed:
            {"base": base, "step": step, "check": check}[part].append((str(rule), stm.location))
    return MultiShot(tuple(base), tuple(step), tuple(check))


def _mentions(stm: SourceStatement, tm: TimeModel) -> bool:
    """A statement the model does not represent uses a time-indexed predicate."""
    return any(k in tm.positions for k in stm.predicates)


# ---------------------------------------------------------------------------------------------


def place_rule(
    rule: Rule, tvar: str | None, tm: TimeModel, stm: SourceStatement
) -> list[tuple[str, Rule]]:
    """Where a rule goes in the multi-shot program, with its time variable replaced."""
    points: list[float] = []
    at_horizon = False
    for atom, _ in atoms_of(rule):
        k = key(atom)
        if k not in tm.positions:
            continue
        ref = offset_in(atom.args[tm.positions[k]], tvar, tm)
        if ref is None:
            raise ClassificationError(
                f"cannot read the time argument of {atom} in this rule", stm.location
            )
        if ref.horizon and ref.horizon_offset:
            raise ClassificationError(
                f"{atom} is read {ref.horizon_offset:+d} steps from the horizon: cannot "
                "place it in a multi-shot program",
                stm.location,
            )
        if ref.horizon:
            at_horizon = True
        elif ref.offset is not None:
            points.append(ref.offset + (0.5 if tm.levels.get(k) == ACTION else 0.0))
        elif ref.absolute is not None and ref.absolute != 0:
            raise ClassificationError(
                f"{atom} names the time step {ref.absolute}: only 0, the time variable "
                "and the horizon can be placed in a multi-shot program",
                stm.location,
            )
    body, bounded, relative = _strip_time_guards(rule, tvar, tm, stm)
    if (relative or at_horizon) and tvar is not None:
        return [("check", _relative_to_horizon(rule, body, tvar, bounded, tm, stm))]
    if relative or at_horizon:
        if rule.head is not None:
            raise ClassificationError(
                "a rule that derives an atom from the state at the horizon cannot be placed "
                "in a multi-shot program: write the goal as an integrity constraint",
                stm.location,
            )
        new = _substitute_horizon(Rule(None, body, rule.location), tm.horizon)
        query = Lit(Atom(QUERY, (Sym(PARAM),)))
        return [("check", Rule(None, (*new.body, query), rule.location))]
    if tvar is None:  # static, or only the absolute time 0
        return [("base", Rule(rule.head, body, rule.location))]
    placed = _place_by_points(rule, body, tvar, bounded, points, stm)
    if not bounded and points and max(points) > 0:
        _refuse_past_horizon(rule, tvar, tm, max(points), stm)
    return placed


def _relative_to_horizon(
    rule: Rule,
    body: tuple[BodyLit, ...],
    tvar: str,
    bounded: bool,
    tm: TimeModel,
    stm: SourceStatement,
) -> Rule:
    """A constraint that reads the horizon beside the time variable (`f(T) > timemax - T`):
    checked once the horizon is known, in check(t), for every T of 0..t (0..t-1 when bounded
    by the horizon)."""
    if rule.head is not None:
        raise ClassificationError(
            "a rule that derives an atom from the horizon and the time variable cannot be "
            "placed in a multi-shot program: only integrity constraints can read the horizon",
            stm.location,
        )
    new = _substitute_horizon(Rule(None, body, rule.location), tm.horizon)
    last: Term = plus(Sym(PARAM), -1) if bounded else Sym(PARAM)
    domain = Cmp("=", Var(tvar), Interval(Num(0), last))
    query = Lit(Atom(QUERY, (Sym(PARAM),)))
    return Rule(None, (domain, *new.body, query), rule.location)


def _refuse_past_horizon(
    rule: Rule, tvar: str, tm: TimeModel, top: float, stm: SourceStatement
) -> None:
    """A rule whose last instance reads past the horizon and still applies there (see
    :mod:`macrogen.horizon_edge`) has no multi-shot form that means the same."""
    reads = applies_past_horizon(rule, tvar, tm, top)
    if reads is None:
        return
    raise ClassificationError(
        f"this rule reads its latest time point only in {reads}, which holds past the "
        "horizon, where no atom does: the one-shot program applies the rule at the last "
        "step, a multi-shot program (it grounds no step past the horizon) cannot; bound the "
        "rule by the horizon (T < horizon) or read that point in a positive literal",
        stm.location,
    )


def _place_by_points(
    rule: Rule,
    body: tuple[BodyLit, ...],
    tvar: str,
    bounded: bool,
    points: list[float],
    stm: SourceStatement,
) -> list[tuple[str, Rule]]:
    if not points:
        points = [0.0]
    top = max(points)
    if bounded:
        # T ranges over 0..h-1: step(t) grounds T = t-1, and the latest point must be known.
        if top > 1.0:
            raise ClassificationError(
                "a rule bounded by the horizon reads a time point after T+1: cannot place it",
                stm.location,
            )
        return [("step", _shift(Rule(rule.head, body, rule.location), tvar, -1))]
    if top == int(top):
        k = int(top)
        placed = [("step", _shift(Rule(rule.head, body, rule.location), tvar, -k))]
        if k == 0:
            placed.insert(0, ("base", _shift(Rule(rule.head, body, rule.location), tvar, None)))
        return placed
    k = int(top - 0.5)
    return [("step", _shift(Rule(rule.head, body, rule.location), tvar, -1 - k))]


def _is_bound(c: Cmp, tvar: str, horizon: str | None) -> bool | None:
    """True for ``T < H`` (in any spelling), False for ``T <= H``, None for neither."""
    if horizon is None:
        return None
    left, op, right = c.left, c.op, c.right
    if isinstance(left, Sym) and left.name == horizon:  # H > T  ->  T < H
        left, right = right, left
        op = {"<": ">", ">": "<", "<=": ">=", ">=": "<=", "=": "=", "!=": "!="}[op]
    if not (isinstance(right, Sym) and right.name == horizon):
        if isinstance(right, BinOp) and right.op == "-" and isinstance(right.left, Sym):
            if right.left.name == horizon and right.right == Num(1) and op == "<=":
                return _plain_var(left, tvar) or None  # T <= H-1
        return None
    if _plain_var(left, tvar):
        if op == "<":
            return True
        if op == "<=":
            return False
    if (
        isinstance(left, BinOp)
        and left.op == "+"
        and _plain_var(left.left, tvar)
        and left.right == Num(1)
        and op == "<="
    ):
        return True  # T+1 <= H
    return None


def _interval_bound(c: Cmp, tvar: str, horizon: str) -> bool | None:
    """For ``T = 0..H-1``: True (like ``T < H``); ``T = 0..H``: False (like ``T <= H``);
    None for anything else."""
    iv = interval_var(c)
    if iv is None or iv[0] != tvar or iv[1].lo != Num(0):
        return None
    hi = simplify(iv[1].hi)
    if hi == Sym(horizon):
        return False
    if hi == simplify(plus(Sym(horizon), -1)):
        return True
    return None


def _asks_for_a_later_step(b: Lit, tvar: str, tm: TimeModel) -> bool:
    """``not time(..)`` of any step, or ``time(T+k)`` with ``k > 0``."""
    if b.sign != POS:
        return True
    ref = offset_in(b.atom.args[0], tvar, tm)
    return ref is not None and ref.offset is not None and ref.offset > 0


def _plain_var(t: Term, tvar: str) -> bool:
    return isinstance(t, Var) and t.name == tvar


def _strip_time_guards(
    rule: Rule, tvar: str | None, tm: TimeModel, stm: SourceStatement
) -> tuple[tuple[BodyLit, ...], bool, bool]:
    """The body without ``time(T)`` and the bound, whether it had the bound, and whether it
    reads the horizon otherwise (in a comparison, an aggregate's guard)."""
    body: list[BodyLit] = []
    bounded = False
    relative = False
    for b in rule.body:
        if isinstance(b, Lit) and b.atom.pred == tm.time_pred and len(b.atom.args) == 1:
            if b.sign == POS and isinstance(b.atom.args[0], Var) and b.atom.args[0].name == tvar:
                continue
            if tvar is not None and _asks_for_a_later_step(b, tvar, tm):
                # `not time(T+1)`: "T is the last step". The one-shot program at the horizon
                # knows its last step; the multi-shot form has the time facts of the whole
                # range while it grounds one step at a time, so it cannot tell
                raise ClassificationError(
                    f"{b} asks whether a later time step exists, which the multi-shot form "
                    "cannot tell (it grounds the steps one at a time)",
                    stm.location,
                )
        if isinstance(b, Cmp) and tvar is not None and tm.horizon is not None:
            span = _interval_bound(b, tvar, tm.horizon)
            if span is not None:
                bounded = bounded or span
                continue
        if isinstance(b, Cmp) and tvar is not None:
            bound = _is_bound(b, tvar, tm.horizon)
            if bound is True:
                bounded = True
                continue
            if bound is False:
                continue
        if tm.horizon and _uses_const(b, tm.horizon) and not _time_position_only(b, tm):
            relative = True
        body.append(b)
    return tuple(body), bounded, relative


def _uses_const(b: BodyLit, name: str) -> bool:
    return name in {s for s in _syms(b)}


def _syms(b: object) -> list[str]:
    out: list[str] = []

    def visit(t: Term) -> Term | None:
        if isinstance(t, Sym):
            out.append(t.name)
        return None

    for t in _terms(b):
        map_terms(t, visit)
    return out


def _terms(b: object) -> list[Term]:
    if isinstance(b, Lit):
        return list(b.atom.args)
    if isinstance(b, Cmp):
        return [b.left, b.right]
    if isinstance(b, CondLit):
        return [*_terms(b.lit), *(t for c in b.condition for t in _terms(c))]
    if isinstance(b, Agg):
        out: list[Term] = []
        if b.left:
            out.append(b.left[0])
        if b.right:
            out.append(b.right[1])
        for e in b.elements:
            if isinstance(e, AggElem):
                out.extend(e.terms)
                out.extend(t for c in e.condition for t in _terms(c))
            else:
                out.extend(_terms(e))
        return out
    return []


def _time_position_only(b: BodyLit, tm: TimeModel) -> bool:
    """The horizon occurs in ``b`` only as the time argument of atoms."""
    atoms: list[Atom] = []
    if isinstance(b, Lit):
        atoms = [b.atom]
    elif isinstance(b, CondLit):
        atoms = [b.lit.atom] + [c.atom for c in b.condition if isinstance(c, Lit)]
    else:
        return False
    for a in atoms:
        pos = tm.positions.get(key(a))
        for i, t in enumerate(a.args):
            if i != pos and tm.horizon in _syms(Lit(Atom("x", (t,)))):
                return False
    return True


# ---------------------------------------------------------------------------------------------
# substitution


def _shift(rule: Rule, tvar: str, delta: int | None) -> Rule:
    """Replace ``tvar`` by ``t + delta`` (by 0 when ``delta`` is None), simplifying."""

    def repl(t: Term) -> Term | None:
        if isinstance(t, Var) and t.name == tvar:
            return Num(0) if delta is None else plus(Sym(PARAM), delta)
        return None

    return map_rule(rule, lambda t: simplify(map_terms(t, repl)))


def _substitute_horizon(rule: Rule, horizon: str | None) -> Rule:
    def repl(t: Term) -> Term | None:
        if isinstance(t, Sym) and t.name == horizon:
            return Sym(PARAM)
        return None

    return map_rule(rule, lambda t: map_terms(t, repl))
