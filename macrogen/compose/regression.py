"""Regression of a step's precondition through the earlier steps of the macro.

In: the bound steps, what the steps change, and the disequalities known so far. Out, for one
precondition of step ``k``: it holds at the macro's start (under disequalities that keep it
apart from what earlier steps delete, or add when it is needed absent), it is ``done`` (an
earlier step makes it so; what later steps required still holds), or it can only be read on
the intermediate state (``stage``). A precondition that no binding can satisfy is refused::

    pre(ri,j) = pre(ri) ∪ (pre(rj) \\ add(ri))
    pre⁻(ri,j) = pre⁻(ri) ∪ (pre⁻(rj) \\ del(ri))
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import Enum

from macrogen.compose.macro import Bound, Frame
from macrogen.compose.states import Changes
from macrogen.compose.terms import covers, differ, meet, same_pred
from macrogen.errors import CompositionError
from macrogen.model import WILD, Atom, BodyLit, Cmp, Effect, Term


class Where(Enum):
    """Where a regressed precondition is read."""

    START = "start"  # at the macro's start, under the outcome's conditions
    DONE = "done"  # an earlier step establishes it
    STAGE = "stage"  # on the intermediate state before its step


@dataclass
class Outcome:
    """What regressing one precondition through the earlier steps gave."""

    where: Where
    conditions: list[Cmp] = field(default_factory=list)


class Disequalities:
    """``X != Y`` that a step requires: two literals that would meet only where X = Y never
    meet. It grows as the steps' conditions are regressed."""

    def __init__(self) -> None:
        self.pairs: set[frozenset[str]] = set()

    def add(self, lits: Iterable[BodyLit]) -> None:
        self.pairs |= {
            frozenset((str(c.left), str(c.right)))
            for c in lits
            if isinstance(c, Cmp) and c.op == "!="
        }

    def known_different(self, eqs: list[tuple[Term, Term]]) -> bool:
        return any(frozenset((str(x), str(y))) in self.pairs for x, y in eqs)


Meetings = list[tuple[Effect, list[tuple[Term, Term]]]]


class Regression:
    """Regresses the preconditions of one macro's steps."""

    def __init__(self, frame: Frame, changes: Changes, diseq: Disequalities) -> None:
        self.frame = frame
        self.changes = changes
        self.diseq = diseq

    def meetings(self, p: Atom, effects: Iterable[Effect]) -> Meetings:
        """The effects that may meet ``p``, with the equalities under which they do."""
        out: Meetings = []
        for e in effects:
            m = meet(p.args, e.atom.args)
            if m is not None and not self.diseq.known_different(m):
                out.append((e, m))
        return out

    def regress(self, p: Atom, k: int, positive: bool) -> Outcome:
        """Precondition ``p`` of step ``k`` (``positive`` or needed absent)."""
        model = self.changes.model
        if model.is_derived(p.pred, len(p.args)):
            # a derived predicate follows the fluents it reads: check it where they changed
            changed = self.changes.derived_changes(p.pred, len(p.args), k, set())
            return Outcome(Where.STAGE if changed else Where.START)
        conditions: list[Cmp] = []
        for b in reversed(self.frame.steps[: k - 1]):
            adds = [e for e in (*b.schema.add, *b.schema.conditional) if same_pred(e.atom, p)]
            dels = [e for e in b.schema.delete if same_pred(e.atom, p)]
            if positive:
                # needed true: an earlier add decides it, an earlier delete must miss it
                made, undone = self.meetings(p, adds), self.meetings(p, dels)
            else:
                # needed false: the same with adds and deletes swapped
                made, undone = self.meetings(p, dels), self.meetings(p, adds)
            outcome = self._through(p, k, b, positive, made, undone, conditions)
            if outcome is not None:
                return outcome
        return Outcome(Where.START, conditions)

    def _through(
        self,
        p: Atom,
        k: int,
        b: Bound,
        positive: bool,
        made: Meetings,
        undone: Meetings,
        conditions: list[Cmp],
    ) -> Outcome | None:
        """``p`` through step ``b``: an outcome, or None to go on to the step before it (with
        ``conditions`` extended by what keeps ``p`` apart from ``b``'s undoing effects)."""
        if positive:
            if any(not m and not e.condition for e, m in made):
                return Outcome(Where.DONE, conditions)  # what later steps required still holds
            if made:
                return Outcome(Where.STAGE)
        for e, m in undone:
            if e.condition:
                return Outcome(Where.STAGE)
            if positive and WILD in p.args and not covers(e.atom, p):
                # `on(_,B)` needed true, `on(B1,_)` deleted: some witnesses go, others may stay
                return Outcome(Where.STAGE)
            if not m:
                raise self._never(p, k, b, positive)
            conditions.append(differ(m))
        if not positive:
            # needed false: only a delete of every instance makes it so (deleting `on(B1,_)`
            # leaves `on(Y,B)` for Y != B1, so `not on(_,B)` is still to be read)
            if any(not m and not e.condition and covers(e.atom, p) for e, m in made):
                return Outcome(Where.DONE, conditions)
            if made:
                return Outcome(Where.STAGE)
        return None

    def _never(self, p: Atom, k: int, b: Bound, positive: bool) -> CompositionError:
        what = f"{p}, which" if positive else f"{p} to be false, which"
        does = "deletes" if positive else "makes true"
        return CompositionError(
            f"macro '{self.frame.name}' can never apply: step {k} "
            f"({self.frame.steps[k - 1].action.name}) needs {what} step "
            f"{b.index} ({b.action.name}) {does}",
            self.frame.location,
        )
