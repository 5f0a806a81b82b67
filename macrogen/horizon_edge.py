"""Does a rule still apply past the horizon? The multi-shot form needs it not to.

The multi-shot form (:mod:`macrogen.incremental`) grounds a rule whose latest time point is
``T+k`` in ``step(t)`` with ``T := t-k``: at the horizon ``h`` it has the instances whose
latest point is at most ``h``. The one-shot program at ``h`` has the others too, those that
read a point past the horizon (an action at ``h``, the state at ``h+1``, a helper derived
from an action at ``h``), where no atom holds. Leaving them out means the same only when they
are void there: a positive literal at the latest point (false past the horizon), or a head
there (an atom past the horizon that nothing at or before the horizon reads). A rule that
reads its latest point only under negation, in a conditional literal or in an aggregate that
holds on no elements (``#count{..} != 1``) applies in the one-shot program at the last step
and not in the multi-shot form: a hand-written ``:- m(X,T), not ok(X,T+1).`` forbids ``m``
at the last step in one and allows it in the other. Such a rule is named, never placed.

In: a rule, its time variable, the time model, its latest point (state ``T+k`` as ``k``, an
action at ``T+k`` as ``k + 1/2``). Out: ``None`` when its instances past the horizon are
void, else what makes them apply, in words (its aggregate over action/2).
"""

from __future__ import annotations

from macrogen.model import POS, Agg, AggElem, Atom, BodyLit, Lit, Num, Rule, simplify
from macrogen.timing import ACTION, TimeModel, key, offset_in
from macrogen.walk import atoms_of, body_atoms

__all__ = ["applies_past_horizon"]


def applies_past_horizon(rule: Rule, tvar: str, tm: TimeModel, top: float) -> str | None:
    """What makes the instances of ``rule`` whose latest point ``top`` lies past the horizon
    apply (see the module's docstring), or ``None`` when they are void."""
    at_top = [a for a, in_head in atoms_of(rule) if in_head and _point(a, tvar, tm) == top]
    if at_top:
        return None  # derives past the horizon only
    reads: list[str] = []
    for b in rule.body:
        if not any(_point(a, tvar, tm) == top for a, _ in body_atoms(b)):
            continue
        if isinstance(b, Lit) and b.sign == POS:
            return None  # false past the horizon: the instance is void
        if isinstance(b, Agg) and _false_on_nothing(b, tvar, tm, top):
            return None
        reads.append(_described(b))
    return ", ".join(reads) if reads else None


def _described(b: BodyLit) -> str:
    """A literal in words the user's own text shows (the rule is in the internal form, its
    time argument moved and its comparisons turned: its own text would not be theirs)."""
    if isinstance(b, Agg):
        return f"its {b.function or 'set'} aggregate over {_preds(b)}"
    if isinstance(b, Lit):
        return f"its negative literal of {b.atom.pred}/{len(b.atom.args)}"
    return f"its conditional literal over {_preds(b)}"


def _preds(b: BodyLit) -> str:
    return ", ".join(dict.fromkeys(f"{a.pred}/{len(a.args)}" for a, _ in body_atoms(b)))


def _point(atom: Atom, tvar: str, tm: TimeModel) -> float | None:
    pos = tm.positions.get(key(atom))
    if pos is None:
        return None
    ref = offset_in(atom.args[pos], tvar, tm)
    if ref is None or ref.offset is None:
        return None
    return ref.offset + (0.5 if tm.levels.get(key(atom)) == ACTION else 0.0)


def _false_on_nothing(agg: Agg, tvar: str, tm: TimeModel, top: float) -> bool:
    """Every element of ``agg`` needs an atom at the latest point (so it has none past the
    horizon), and its guards are false on no elements: ``#count{..} > 1`` (0 > 1)."""
    if agg.function not in ("", "#count", "#sum", "#sum+"):
        return False  # #min/#max of nothing are #sup/#inf: not worth reading
    for e in agg.elements:
        conds = e.condition if isinstance(e, AggElem) else (e.lit, *e.condition)
        if not any(
            isinstance(c, Lit) and c.sign == POS and _point(c.atom, tvar, tm) == top for c in conds
        ):
            return False
    holds = _guards_hold(agg, 0)
    if holds is None:
        return False
    return holds if agg.sign != POS else not holds


def _guards_hold(agg: Agg, value: int) -> bool | None:
    """Whether ``agg``'s guards hold of ``value``; None when a guard is not a number."""
    checks: list[tuple[int, str, int]] = []
    if agg.left is not None:
        term, op = agg.left
        bound = simplify(term)
        if not isinstance(bound, Num):
            return None
        checks.append((bound.value, op, value))
    if agg.right is not None:
        op, term = agg.right
        bound = simplify(term)
        if not isinstance(bound, Num):
            return None
        checks.append((value, op, bound.value))
    if not checks:
        return True  # an aggregate without guards holds
    return all(_compare(a, op, b) for a, op, b in checks)


def _compare(a: int, op: str, b: int) -> bool:
    return {
        "<": a < b,
        "<=": a <= b,
        ">": a > b,
        ">=": a >= b,
        "=": a == b,
        "==": a == b,
        "!=": a != b,
    }[op]
