"""What the steps of a macro read and change: fluents, derived predicates, their changes.

In: the domain (its fluents, derived predicates and their rules) and the bound steps. Out:
answers to "is this a state atom", "which state atoms does this literal read" and "does some
step before step k change what this atom depends on", which decide where a condition of a
step can be read: on the macro's start state or only on an intermediate state.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from macrogen.compose.macro import Bound
from macrogen.compose.terms import TIME, of_fluent
from macrogen.model import Atom, BodyLit, Domain, Lit, Role, Rule, Signature
from macrogen.walk import body_atoms


def untimed(a: Atom) -> Atom:
    """``a`` without its last (time) argument."""
    return Atom(a.pred, a.args[:-1], a.neg)


def touched(steps: Iterable[Bound]) -> set[tuple[str, int]]:
    """The fluents (pred, arity) that some step of ``steps`` adds or deletes."""
    return {
        (e.atom.pred, len(e.atom.args))
        for b in steps
        for e in (*b.schema.add, *b.schema.conditional, *b.schema.delete)
    }


class StateModel:
    """The domain's state: which atoms are fluents or derived, and what derived ones read."""

    def __init__(self, domain: Domain) -> None:
        self.domain = domain

    def is_derived(self, pred: str, arity: int) -> bool:
        return Signature(pred, arity + 1) in self.domain.derived

    def derived_rules(self, pred: str, arity: int) -> list[Rule]:
        out = []
        for s in self.domain.statements:
            if s.role == Role.DERIVED and s.rule is not None and isinstance(s.rule.head, Atom):
                h = s.rule.head
                if h.pred == pred and len(h.args) == arity + 1:
                    out.append(s.rule)
        return out

    def state_atom(self, a: Atom) -> bool:
        """``a`` (no time) is a fluent or a derived predicate."""
        return self.domain.is_fluent(a) or self.is_derived(a.pred, len(a.args))

    def timed_state(self, a: Atom) -> bool:
        """``a`` is a state atom at time ``T`` (as aggregates and rules write them)."""
        if not a.args:
            return False
        return self.state_atom(untimed(a)) and a.args[-1] == TIME

    def state_atoms(self, b: BodyLit) -> list[Atom]:
        """The state atoms ``b`` reads, without time. Plain literals of a schema carry no time;
        aggregates and conditional literals keep theirs (see the parser)."""
        if isinstance(b, Lit):
            return [b.atom] if self.state_atom(b.atom) else []
        return [untimed(a) for a, _ in body_atoms(b) if self.timed_state(a)]

    def state_reading(self, b: BodyLit) -> bool:
        return bool(self.state_atoms(b))

    def derived_changes_in(
        self, pred: str, arity: int, steps: Sequence[Bound], seen: set[str]
    ) -> bool:
        """Some step of ``steps`` changes a fluent that derived ``pred/arity`` reads."""
        changed = touched(steps)
        if pred in seen:
            return False
        seen.add(pred)
        for r in self.derived_rules(pred, arity):
            for lit in r.body:
                for a, _ in body_atoms(lit):
                    n = len(a.args) - 1
                    if (a.pred, n) in changed:
                        return True
                    if self.is_derived(a.pred, n) and self.derived_changes_in(
                        a.pred, n, steps, seen
                    ):
                        return True
        return False


class Changes:
    """What the steps of one macro change, by the step before which it is read."""

    def __init__(self, model: StateModel, steps: Sequence[Bound]) -> None:
        self.model = model
        self.steps = steps

    def changes(self, pred: str, arity: int, before: int) -> bool:
        """Some step before ``before`` adds or deletes an atom of ``pred/arity``."""
        for b in self.steps[: before - 1]:
            for e in (*b.schema.add, *b.schema.conditional, *b.schema.delete):
                if of_fluent(e.atom, pred, arity):
                    return True
        return False

    def derived_changes(self, pred: str, arity: int, before: int, seen: set[str]) -> bool:
        """Some step before ``before`` changes what derived ``pred/arity`` reads."""
        if pred in seen:
            return False
        seen.add(pred)
        model = self.model
        for r in model.derived_rules(pred, arity):
            for b in r.body:
                for a, _ in body_atoms(b):
                    n = len(a.args) - 1
                    if model.domain.is_fluent(Atom(a.pred, a.args[:-1])) and self.changes(
                        a.pred, n, before
                    ):
                        return True
                    if model.is_derived(a.pred, n) and self.derived_changes(
                        a.pred, n, before, seen
                    ):
                        return True
        return False

    def changed_at(self, a: Atom, k: int) -> bool:
        """Some step before ``k`` changes state atom ``a`` (no time) or what it reads."""
        n = len(a.args)
        if self.model.domain.is_fluent(a):
            return self.changes(a.pred, n, k)
        return self.derived_changes(a.pred, n, k, set())

    def reads_changed(self, lits: Iterable[BodyLit], k: int) -> bool:
        return any(self.changed_at(a, k) for b in lits for a in self.model.state_atoms(b))
