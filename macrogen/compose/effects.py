"""The macro's effects, fluent by fluent.

In: the bound steps, what they change, their intermediate states and the known
disequalities. Out: the macro's add, conditional and delete effects. Where every meeting of
two literals is decided by the terms, the formulas apply as written::

    add(ri,j) = (add(ri) \\ del(rj)) ∪ add(rj)
    del(ri,j) = (del(ri) \\ add(rj)) ∪ del(rj)

(an add that a later step may delete survives only where the two differ). Where they are
not, and for a fluent that the encoding deletes by strong negation across steps, the fluent
after the last step is read off the macro's own intermediate states.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

from macrogen.compose.macro import Bound
from macrogen.compose.regression import Disequalities
from macrogen.compose.stages import Stages
from macrogen.compose.terms import TIME, add_new, differ, meet, of_fluent, same_pred
from macrogen.errors import SourceLocation
from macrogen.model import NOT, WILD, Atom, Effect, Lit, Var, Via
from macrogen.walk import dedup

Three = tuple[list[Effect], list[Effect], list[Effect]]  # adds, conditional, deletes


class _Undecided(Exception):
    """A meeting the formulas cannot decide (a conditional effect on the other side, or a
    condition that reads a changed state): the fluent follows the intermediate states."""


class Effects:
    """Composes the effects of one macro's steps."""

    def __init__(
        self, stages: Stages, diseq: Disequalities, location: SourceLocation | None
    ) -> None:
        self.stages = stages
        self.diseq = diseq
        self.location = location
        self.fresh = itertools.count(1)  # numbers the variables that replace wildcards

    def compose(self, steps: Sequence[Bound]) -> Three:
        adds: list[Effect] = []
        conditional: list[Effect] = []
        deletes: list[Effect] = []
        preds = dedup(
            (e.atom.pred, len(e.atom.args))
            for b in steps
            for e in (*b.schema.add, *b.schema.conditional, *b.schema.delete)
        )
        for pred, arity in preds:
            a, c, d = self._fluent(pred, arity, steps)
            add_new(adds, a)
            add_new(conditional, c)
            add_new(deletes, d)
        return adds, conditional, deletes

    def _fluent(self, pred: str, arity: int, steps: Sequence[Bound]) -> Three:
        touching = [
            b
            for b in steps
            if any(
                of_fluent(e.atom, pred, arity)
                for e in (*b.schema.add, *b.schema.conditional, *b.schema.delete)
            )
        ]
        strong = any(
            e.via == Via.STRONGNEG
            for b in touching
            for e in b.schema.delete
            if of_fluent(e.atom, pred, arity)
        )
        if strong and (len(touching) > 1 or meets_own_delete(touching[0], pred, arity)):
            # a delete by strong negation must match the state at its own step exactly
            # (f and -f cannot both hold): follow the intermediate states
            return self._simulated(pred, arity, len(steps))
        # the formulas where they decide every meeting, else the intermediate states
        try:
            return self._strips(pred, arity, steps)
        except _Undecided:
            return self._simulated(pred, arity, len(steps))

    def _strips(self, pred: str, arity: int, steps: Sequence[Bound]) -> Three:
        """The formulas for one fluent; :class:`_Undecided` when a meeting cannot be
        decided that way."""
        adds: list[Effect] = []
        conditional: list[Effect] = []
        deletes: list[Effect] = []
        changes = self.stages.changes
        for b in steps:
            later = steps[b.index :]
            for e in (*b.schema.add, *b.schema.conditional):
                if not of_fluent(e.atom, pred, arity):
                    continue
                if e.condition and changes.reads_changed(e.condition, b.index):
                    raise _Undecided
                kept = self._add_minus_deletes(e, later)
                if kept is not None:
                    reads = any(changes.model.state_reading(c) for c in kept.condition)
                    (conditional if reads else adds).append(kept)
            for d in b.schema.delete:
                if not of_fluent(d.atom, pred, arity):
                    continue
                if d.condition and changes.reads_changed(d.condition, b.index):
                    raise _Undecided
                gone = self._delete_minus_adds(d, later)
                if gone is not None:
                    deletes.append(gone)
        return adds, conditional, deletes

    def _add_minus_deletes(self, e: Effect, later: Sequence[Bound]) -> Effect | None:
        """``add(ri) \\ del(rj)``: the add where no later step deletes it (under the
        disequalities that keep them apart); None when a later step deletes it exactly."""
        cond = list(e.condition)
        alive = True
        for lb in later:
            for d in lb.schema.delete:
                if not same_pred(d.atom, e.atom):
                    continue
                m = meet(e.atom.args, d.atom.args)
                if m is None or self.diseq.known_different(m):
                    continue
                if d.condition:
                    raise _Undecided
                if not m:
                    alive = False
                else:
                    cond.append(differ(m))
            # a later add of the same atom makes this one redundant, not wrong
        return Effect(e.atom, tuple(cond), e.location, e.via) if alive else None

    def _delete_minus_adds(self, d: Effect, later: Sequence[Bound]) -> Effect | None:
        """``del(ri) \\ add(rj)``: the delete less what later steps add back; None when it
        is all added back, :class:`_Undecided` when a conditional add may meet it.

        Under ASP's reading an atom both deleted and added ends true, so keeping more of the
        delete would do no harm there; but an encoding that deletes by strong negation
        (``-f(..,T+1)``) cannot derive ``f`` and ``-f`` at once, so the macro's deletes must
        leave out exactly what it adds back. A wildcard meeting an added atom becomes a
        variable that differs from it: ``in_centre(_)`` less ``in_centre(J)`` is
        ``in_centre(D) : D != J``."""
        atom, cond = d.atom, list(d.condition)
        for lb in later:
            for a in (*lb.schema.add, *lb.schema.conditional):
                if not same_pred(a.atom, atom):
                    continue
                m = meet(atom.args, a.atom.args)
                if m is None or self.diseq.known_different(m):
                    continue
                if a.condition:
                    raise _Undecided
                if atom.args == a.atom.args:
                    return None  # added back exactly
                args = [
                    Var(f"D{i + 1}_{next(self.fresh)}") if x == WILD else x
                    for i, x in enumerate(atom.args)
                ]
                atom = Atom(atom.pred, tuple(args), atom.neg)
                eqs = meet(atom.args, a.atom.args)
                assert eqs  # the wildcards are variables now, and the atoms were not equal
                cond.append(differ(eqs))
        if atom == d.atom:
            return d
        return Effect(atom, tuple(cond), d.location, d.via)

    def _simulated(self, pred: str, arity: int, n: int) -> Three:
        """The fluent after the last step, from the macro's own intermediate states: it holds
        where the final copy says, and is deleted where the final copy lost it."""
        xs = tuple(Var(f"X{i + 1}_") for i in range(arity))
        final = self.stages.final(pred, arity, n)
        atom = Atom(pred, xs)
        add = Effect(atom, (Lit(final),), self.location, Via.EFFECT)
        timed = self.stages.model.domain.timed(atom, TIME)
        gone = Effect(atom, (Lit(timed), Lit(final, NOT)), self.location, Via.SIMULATED)
        return [], [add], [gone]


def meets_own_delete(b: Bound, pred: str, arity: int) -> bool:
    """A step that may add what it deletes by strong negation (then it does not apply)."""
    mine = [e for e in (*b.schema.add, *b.schema.conditional) if of_fluent(e.atom, pred, arity)]
    dels = [e for e in b.schema.delete if of_fluent(e.atom, pred, arity)]
    return any(meet(a.atom.args, d.atom.args) is not None for a in mine for d in dels)
