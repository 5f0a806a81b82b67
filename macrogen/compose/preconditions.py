"""The macro's conditions: its steps' preconditions, statics and local constraints.

In: the bound steps, their regression, the intermediate states and the frame. Out: the
macro's static conditions, positive and negative preconditions on its start state, the
equalities and disequalities its bindings need (``extra``), and local constraints for what can
only be checked on an intermediate state. A condition checked there takes along every
condition of the step that shares an existential variable with it (``on(B2,L0)`` with
``L0 != L``), in one auxiliary of its own (``m__ok_k``, written into the frame).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from macrogen.compose.constraints import as_static, local
from macrogen.compose.macro import Bound, Frame
from macrogen.compose.regression import Disequalities, Regression, Where
from macrogen.compose.stages import Stages
from macrogen.compose.terms import TIME, add_new
from macrogen.errors import CompositionError
from macrogen.model import NOT, POS, Agg, Atom, BodyLit, Cmp, Lit, LocalConstraint, Rule
from macrogen.walk import lit_vars


@dataclass
class Conditions:
    """What the macro requires, gathered step by step."""

    static: list[BodyLit] = field(default_factory=list)
    pre: list[Atom] = field(default_factory=list)
    pre_neg: list[Atom] = field(default_factory=list)
    extra: list[BodyLit] = field(default_factory=list)
    constraints: list[LocalConstraint] = field(default_factory=list)


@dataclass
class _Item:
    """One condition of a step: as written for the start state, as read at the step's
    stage, whether it must be read there, and the disequalities regression added."""

    start: BodyLit
    staged: BodyLit
    at_stage: bool
    conditions: list[Cmp]


class Preconditions:
    """Gathers the conditions of one macro's steps, in order."""

    def __init__(
        self, frame: Frame, stages: Stages, regression: Regression, diseq: Disequalities
    ) -> None:
        self.frame = frame
        self.stages = stages
        self.regression = regression
        self.diseq = diseq
        self.out = Conditions()

    def step(self, b: Bound) -> None:
        """Step ``b``'s preconditions, then its local constraints."""
        self._preconditions(b)
        # what earlier steps require (X != Y) is known when regressing later ones
        self.diseq.add(self.out.extra)
        for c in b.schema.constraints:
            folded = as_static(c, self.stages.model, self.frame.params)
            if folded is not None:
                # `:- a(..), L != J.` is the condition L = J of the choice: grounding the
                # macro's choice rule then skips what the constraint would throw away
                add_new(self.out.static, [folded])
                continue
            self.out.constraints.append(local(c, b, self.frame, self.stages))

    def _preconditions(self, b: Bound) -> None:
        """Step ``b``'s conditions: regressed to the macro's start where the formulas decide
        them, checked on the intermediate state where they do not."""
        items = self._items(b)
        group = self._closed_group(items)
        for i, it in enumerate(items):
            if i not in group:
                self._at_start(it, b)
        if group:
            self._on_stage(items, group, b)

    def _items(self, b: Bound) -> list[_Item]:
        items = [_Item(s, s, False, []) for s in b.schema.static]
        for atoms, sign in ((b.schema.pre, POS), (b.schema.pre_neg, NOT)):
            for p in atoms:
                out = self.regression.regress(p, b.index, positive=sign == POS)
                if out.where == Where.DONE:
                    add_new(self.out.extra, out.conditions)
                    continue
                lit = Lit(p, sign)
                staged = self.stages.at(lit, b.index)
                items.append(_Item(lit, staged, out.where == Where.STAGE, out.conditions))
        for o in b.schema.pre_other:
            changed = b.index > 1 and self.stages.changes.reads_changed([o], b.index)
            items.append(_Item(o, self.stages.at(o, b.index) if changed else o, changed, []))
        return items

    def _existential(self, lit: BodyLit) -> set[str]:
        return lit_vars(lit) - set(self.frame.params) - {TIME.name}

    def _closed_group(self, items: list[_Item]) -> list[int]:
        """The items read on the stage, closed under shared existential variables."""
        group = [i for i, it in enumerate(items) if it.at_stage]
        changed = True
        while changed:
            changed = False
            ev: set[str] = set()
            for i in group:
                ev |= self._existential(items[i].start)
            for i, it in enumerate(items):
                if i not in group and self._existential(it.start) & ev:
                    group.append(i)
                    changed = True
        return group

    def _at_start(self, it: _Item, b: Bound) -> None:
        out, start = self.out, it.start
        state = isinstance(start, Lit) and self.stages.model.state_atom(start.atom)
        if isinstance(start, Lit) and state and start.sign == POS:
            add_new(out.pre, [start.atom])
        elif isinstance(start, Lit) and state and start.sign == NOT:
            add_new(out.pre_neg, [start.atom])
        elif start in b.schema.static:
            add_new(out.static, [start])
        else:
            add_new(out.extra, [start])
        add_new(out.extra, it.conditions)

    def _on_stage(self, items: list[_Item], group: list[int], b: Bound) -> None:
        """Checks on step ``b``'s stage: a condition without existential variables as a
        constraint of its own, the others together in ``m__ok_k``."""
        lone = [i for i in group if not self._existential(items[i].start)]
        for i in lone:
            negated = self._negate(items[i].staged)
            self.out.constraints.append(LocalConstraint((negated, *items[i].conditions), ()))
        rest = [i for i in group if i not in lone]
        if not rest:
            return
        frame = self.frame
        ok = Atom(f"{frame.name}__ok_{b.index}", (*frame.param_vars(), TIME))
        frame.declare(ok.pred, len(ok.args))
        body: list[BodyLit] = [Lit(frame.macro_atom())]
        for i in rest:
            body.append(items[i].staged)
            body.extend(items[i].conditions)
        frame.write(Rule(ok, tuple(body)))
        self.out.constraints.append(LocalConstraint((Lit(ok, NOT),), ()))

    def _negate(self, b: BodyLit) -> BodyLit:
        if isinstance(b, Lit):
            return Lit(b.atom, POS if b.sign != POS else NOT)
        if isinstance(b, Cmp):
            return b.negated()
        if isinstance(b, Agg):
            return replace(b, sign=POS if b.sign != POS else NOT)
        raise CompositionError(f"cannot negate {b}", self.frame.location)
