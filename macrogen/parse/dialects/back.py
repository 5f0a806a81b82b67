"""Rules of the internal form written back in the user's convention.

The inverse of the dialects' rewrites, rule by rule, for what macrogen adds to a user's
program (a macro's choice rule, effects, registries, helpers) and for the statements it
changes (a frame rule that a macro must name): the horizon constant ``H + offset`` again,
step-level atoms ``tau + shift`` again, the time argument back where the user writes it.
Predicates the user's program does not have (the macros and their helpers) are written the
way its actions are: at the step they lead to when its actions are, time first when its
actions have it first.

For a multi-shot program the one-shot rule is first placed into ``base``, ``step(t)`` or
``check(t)`` (:func:`macrogen.incremental.place_rule`), then its atoms are written back.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass

from macrogen.model import Atom, BinOp, Num, Rule, Sym, Term, Var, map_rule, map_terms, simplify
from macrogen.parse.dialects.timearg import back as timearg_back
from macrogen.walk import atoms_of, map_atoms, subst_rule

Key = tuple[str, int]


@dataclass(frozen=True)
class Back:
    """What writing back needs: the convention, the program's time-indexed predicates (keys
    of the internal form, time last), and the horizon constant."""

    time_args: tuple[tuple[str, int, int], ...]
    horizon_offset: int
    action_shift: int
    shifted: frozenset[Key]
    timed: frozenset[Key]
    horizon: str | None
    new_time_first: bool

    @property
    def identity(self) -> bool:
        return not (self.time_args or self.horizon_offset or self.action_shift)

    def atom(self, a: Atom, new: Collection[Key] = ()) -> Atom:
        k = (a.pred, len(a.args))
        is_new = k in new
        if not (is_new or k in self.timed):
            return a
        if self.action_shift and (is_new or k in self.shifted):
            args = list(a.args)
            args[-1] = simplify(BinOp("+", args[-1], Num(self.action_shift)))
            a = a.with_args(args)
        if is_new:
            if self.new_time_first:
                a = a.with_args((a.args[-1], *a.args[:-1]))
            return a
        return timearg_back(a, self.time_args)

    def rule(self, r: Rule, new: Collection[Key] = ()) -> Rule:
        """One one-shot rule (time variable ``T``) in the user's convention."""
        if self.identity:
            return r
        out = map_atoms(r, lambda a: self.atom(a, new))
        if self.horizon_offset and self.horizon is not None:
            h = self.horizon

            def term(t: Term) -> Term:
                plus_k = BinOp("+", Sym(h), Num(self.horizon_offset))
                return simplify(map_terms(t, lambda x: plus_k if x == Sym(h) else None))

            out = map_rule(out, term)
        return self._styled(out, frozenset(new))

    def _styled(self, rule: Rule, new: frozenset[Key]) -> Rule:
        """``rule`` with its time variable renamed the way the user writes: the latest atom
        at ``T`` when actions read ``t-1`` (``on(X,T) :- on(X,T-1), move(X,T)``), the
        earliest at ``T`` otherwise (``on(X,T+1) :- on(X,T), move(X,T)``)."""
        positions = {(n, a): i for n, a, i in self.time_args}
        offsets: list[int] = []
        for a, _ in atoms_of(rule):
            k = (a.pred, len(a.args))
            if k not in self.timed and k not in new:
                continue
            index = 0 if (k in new and self.new_time_first) else len(a.args) - 1
            off = _offset(a.args[positions.get(k, index)])
            if off is None:
                return rule
            offsets.append(off)
        if not offsets:
            return rule
        by = max(offsets) if self.action_shift else min(offsets)
        if by == 0:
            return rule
        return map_rule(subst_rule(rule, {"T": BinOp("-", Var("T"), Num(by))}), simplify)


def _offset(t: Term) -> int | None:
    if t == Var("T"):
        return 0
    if isinstance(t, BinOp) and t.op in "+-" and t.left == Var("T") and isinstance(t.right, Num):
        return t.right.value if t.op == "+" else -t.right.value
    return None
