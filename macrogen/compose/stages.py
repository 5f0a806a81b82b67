"""Intermediate states: a macro's own copies of the state between its steps.

In: the macro's frame (name, head, bound steps), the state model and the steps' changes.
Out: literals read before step ``k`` (the fluent itself where nothing earlier changes it, else
``m__f_k``) and, written into the frame on first use, the rules that define each copy from
the one before it: what the step between them deletes (``m__f_k_del``), what it adds, and for
deletes by strong negation the clash of an add with a delete (``m__f_k_add``). A derived
predicate's copy is its rules read on the copies of what it reads.
"""

from __future__ import annotations

from macrogen.compose.macro import Bound, Frame
from macrogen.compose.states import Changes, StateModel, untimed
from macrogen.compose.terms import TIME, same_pred
from macrogen.model import NOT, WILD, Agg, Atom, BodyLit, Cmp, CondLit, Effect, Lit, Rule, Var, Via
from macrogen.walk import map_atoms, rename_rule, rule_vars


class Stages:
    """Reads on the state before each step of one macro, defining the copies it needs."""

    def __init__(self, frame: Frame, model: StateModel, changes: Changes) -> None:
        self.frame = frame
        self.model = model
        self.changes = changes
        self.defined: set[tuple[str, int, int]] = set()

    def name(self, pred: str, k: int) -> str:
        return f"{self.frame.name}__{pred}_{k}"

    def atom(self, a: Atom, k: int) -> Atom:
        """Atom ``a`` (no time) read before step ``k``: the fluent itself when nothing before
        ``k`` changes it, else the macro's copy of the intermediate state."""
        if k == 1 or not self.changes.changed_at(a, k):
            return self.model.domain.timed(a, TIME) if self.model.state_atom(a) else a
        self.define(a.pred, len(a.args), k)
        return Atom(self.name(a.pred, k), (*self.frame.param_vars(), *a.args, TIME))

    def at(self, b: BodyLit, k: int) -> BodyLit:
        """A schema-level literal (no time) as a rule literal read before step ``k``."""
        if isinstance(b, Lit):
            if self.model.state_atom(b.atom):
                return Lit(self.atom(b.atom, k), b.sign)
            return b
        if isinstance(b, Cmp):
            return b
        return self.timed_at(b, k)

    def rule_lit_at(self, lit: BodyLit, k: int) -> BodyLit:
        """A literal of a rule (state atoms with time ``T``) read before step ``k``."""
        if isinstance(lit, Lit) and self.model.timed_state(lit.atom):
            return Lit(self.atom(untimed(lit.atom), k), lit.sign)
        if isinstance(lit, Agg | CondLit):
            return self.timed_at(lit, k)
        return lit

    def timed_at(self, b: BodyLit, k: int) -> BodyLit:
        """Aggregates and conditional literals keep their time arguments; read them at
        stage ``k`` by replacing their state atoms."""

        def one(a: Atom) -> Atom:
            return self.atom(untimed(a), k) if self.model.timed_state(a) else a

        if isinstance(b, Agg | CondLit):
            return map_atoms(Rule(None, (b,)), one).body[0]
        return b

    def final(self, pred: str, arity: int, n: int) -> Atom:
        """``pred`` after the last (``n``-th) step, on the variables ``X1_, X2_, ...``."""
        xs = tuple(Var(f"X{i + 1}_") for i in range(arity))
        self.define(pred, arity, n + 1)
        return Atom(self.name(pred, n + 1), (*self.frame.param_vars(), *xs, TIME))

    def define(self, pred: str, arity: int, k: int) -> None:
        """Rules for ``pred`` before step ``k`` (k >= 2), from its value before step k-1."""
        key = (pred, arity, k)
        if key in self.defined:
            return
        self.defined.add(key)
        name = self.name(pred, k)
        self.frame.declare(name, len(self.frame.params) + arity + 1)
        if self.model.is_derived(pred, arity):
            for r in self.model.derived_rules(pred, arity):
                self._copy_derived(r, k, name)
            return
        fluent = Atom(pred, tuple(Var(f"X{i + 1}_") for i in range(arity)))
        prev = self.atom(fluent, k - 1)
        b = self.frame.steps[k - 2]  # the step between the two states
        dels = [e for e in b.schema.delete if same_pred(e.atom, fluent)]
        killed = self._deletes(name, fluent, prev, dels, k) if dels else None
        m = Lit(self.frame.macro_atom())
        body: list[BodyLit] = [m, Lit(prev)]
        if killed is not None:
            body.append(Lit(killed, NOT))
        self.frame.write(
            Rule(Atom(name, (*self.frame.param_vars(), *fluent.args, TIME)), tuple(body))
        )
        strong = killed is not None and any(e.via == Via.STRONGNEG for e in dels)
        self._adds(name, fluent, b, k, killed if strong else None)

    def _deletes(self, name: str, fluent: Atom, prev: Atom, dels: list[Effect], k: int) -> Atom:
        """``m__f_k_del``: what step ``k-1`` deletes of the fluent."""
        params = self.frame.param_vars()
        killed = Atom(f"{name}_del", (*params, *fluent.args, TIME))
        self.frame.declare(killed.pred, len(killed.args))
        m = Lit(self.frame.macro_atom())
        for e in dels:
            eq = [
                Cmp("=", x, t) for x, t in zip(fluent.args, e.atom.args, strict=True) if t != WILD
            ]
            cond = [self.at(c, k - 1) for c in e.condition]
            # a strong-negation delete is derived whether or not its atom holds (so it
            # clashes with an add of the same step); only a wildcard needs the atom
            held = [] if e.via == Via.STRONGNEG and WILD not in e.atom.args else [Lit(prev)]
            self.frame.write(Rule(killed, (m, *held, *eq, *cond)))
        return killed

    def _adds(self, name: str, fluent: Atom, b: Bound, k: int, strong: Atom | None) -> None:
        """What step ``k-1`` adds of the fluent; ``strong`` is the delete atom when the
        encoding deletes by strong negation."""
        params = self.frame.param_vars()
        m = Lit(self.frame.macro_atom())
        added = Atom(f"{name}_add", (*params, *fluent.args, TIME))
        for e in (*b.schema.add, *b.schema.conditional):
            if not same_pred(e.atom, fluent):
                continue
            cond = [self.at(c, k - 1) for c in e.condition]
            self.frame.write(Rule(Atom(name, (*params, *e.atom.args, TIME)), (m, *cond)))
            if strong is not None:
                self.frame.declare(added.pred, len(added.args))
                self.frame.write(Rule(Atom(added.pred, (*params, *e.atom.args, TIME)), (m, *cond)))
        if strong is not None and added.pred in self.frame.aux:
            # an encoding that deletes by strong negation cannot derive f and -f at once: a
            # step whose add meets its own delete does not apply (a hidden precondition)
            self.frame.write(Rule(None, (m, Lit(added), Lit(strong))))

    def _copy_derived(self, r: Rule, k: int, name: str) -> None:
        """A derived predicate's rule, read on the state before step ``k``."""
        # the rule's own variables must not meet the macro's parameters
        r = rename_rule(r, {v: f"{v}_d{k}" for v in rule_vars(r) if v != TIME.name})
        assert isinstance(r.head, Atom)  # derived_rules gives rules with atom heads
        head = Atom(name, (*self.frame.param_vars(), *r.head.args[:-1], TIME))
        body: list[BodyLit] = [Lit(self.frame.macro_atom())]
        for lit in r.body:
            if isinstance(lit, Lit) and lit.atom.pred == self.model.domain.time_pred:
                continue
            if isinstance(lit, Cmp) and TIME.name in set(lit.vars()):
                continue  # the time bound
            # state atoms inside a conditional literal or an aggregate are read at k too
            # (`allon(T) :- lit(L,T) : lamp(L).` after a step that turns a lamp off)
            body.append(self.rule_lit_at(lit, k))
        self.frame.write(Rule(head, tuple(body)))
