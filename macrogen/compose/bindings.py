"""Bindings: the macro's terms for the parameters of each step.

In: the flattened spec (each step's action and its written arguments, if any) and the
domain's state model. Out: the bound steps (each action's schema renamed to the macro's
terms, its own variables named apart per step) and one note per inferred step saying why
each parameter got its term. Steps written without arguments are unified with the earlier
ones: causal links first (an earlier step adds what this one needs), then shared persistent
preconditions, then static relations anchored on something already bound; what stays
unbound is a fresh variable.
"""

from __future__ import annotations

from collections.abc import Sequence

from macrogen.compose.flatten import Steps
from macrogen.compose.macro import Bound
from macrogen.compose.states import StateModel
from macrogen.compose.terms import TIME, meet, of_fluent, rename_schema, schema_vars, static_atoms
from macrogen.errors import SourceLocation
from macrogen.model import WILD, ActionSchema, Atom, Cmp, Term, Var, term_vars
from macrogen.walk import dedup, fresh_name


class Binder:
    """Binds the steps of one macro in order; ``notes`` says what it inferred."""

    def __init__(self, raw: Steps, model: StateModel) -> None:
        self.raw = raw
        self.model = model
        self.notes: list[str] = []
        self.taken: set[str] = {TIME.name}  # T is the time step of every emitted rule

    def fresh_var(self, base: str) -> str:
        """A new variable named after ``base``: ``L``, then ``L2``, ``L3``, ..."""
        stem = base.rstrip("_0123456789") or "X"
        name = fresh_name(stem, self.taken, plain=True, sep="", start=2)
        self.taken.add(name)
        return name

    def bind_all(self) -> list[Bound]:
        bound: list[Bound] = []
        self.taken.update(self.spec_vars())
        for i, (action, step) in enumerate(self.raw, start=1):
            if step.args is not None:
                args = tuple(Var(self.fresh_var("X")) if a == WILD else a for a in step.args)
            else:
                args = self.infer(action, bound)
            bound.append(instantiate(i, action, args, step.location))
        return bound

    def spec_vars(self) -> list[str]:
        """The variables the spec writes, in their first order."""
        return dedup(v for _, step in self.raw for a in step.args or () for v in term_vars(a))

    def infer(self, action: ActionSchema, bound: list[Bound]) -> tuple[Term, ...]:
        """Bindings from causal links first, then from shared persistent preconditions and
        anchored static relations; what stays unbound is fresh."""
        u = _Unifier(action)
        for need in action.pre:  # causal links: latest achiever first
            for b in reversed(bound):
                for e in b.schema.add:
                    if not e.condition:
                        u.unify(need, e.atom, f"{b.action.name} adds {e.atom}")
        self._shared(u, action, bound)
        _anchored_statics(u, action, bound)
        args: list[Term] = []
        chosen: list[str] = []
        for p in action.params:
            if p in u.binding:
                args.append(u.binding[p])
                chosen.append(f"{p}={u.binding[p]} ({u.why[p]})")
            else:
                v = Var(self.fresh_var(p))
                args.append(v)
                chosen.append(f"{p}={v} (fresh)")
        if chosen:  # an action without parameters has nothing to bind
            self.notes.append(f"{action.name}: " + ", ".join(chosen))
        return tuple(args)

    def _shared(self, u: _Unifier, action: ActionSchema, bound: list[Bound]) -> None:
        """Shared persistent preconditions (positive, then negative)."""
        for needs, kind in ((action.pre, "pre"), (action.pre_neg, "pre_neg")):
            for need in needs:
                for j, b in enumerate(bound):
                    theirs = b.schema.pre if kind == "pre" else b.schema.pre_neg
                    for have in theirs:
                        if not persists(self.model, have, bound[j:], kind):
                            continue
                        shown = have if kind == "pre" else f"not {have}"
                        u.unify(need, have, f"shares {shown} with {b.action.name}")


def _anchored_statics(u: _Unifier, action: ActionSchema, bound: list[Bound]) -> None:
    """Static relations persist too: connected(J,L1) ties the joint to a link already bound
    (a type such as floor(F) ties nothing)."""
    for need in static_atoms(action.static):
        if len(need.args) < 2:
            continue
        for b in bound:
            for have in static_atoms(b.schema.static):
                anchored = any(
                    isinstance(n, Var) and u.binding.get(n.name) == h
                    for n, h in zip(need.args, have.args, strict=False)
                )
                if anchored:
                    u.unify(need, have, f"shares {have} with {b.action.name}")


class _Unifier:
    """The bindings of one step's parameters so far, with the reason for each."""

    def __init__(self, action: ActionSchema) -> None:
        self.action = action
        self.binding: dict[str, Term] = {}
        self.why: dict[str, str] = {}
        # pairs of parameters that must differ: X != Y, and X < Y or X > Y
        self.apart = [
            (c.left.name, c.right.name)
            for ops in (("!=",), ("<", ">"))
            for c in action.static
            if isinstance(c, Cmp)
            and c.op in ops
            and isinstance(c.left, Var)
            and isinstance(c.right, Var)
        ]

    def consistent(self, trial: dict[str, Term]) -> bool:
        """No binding may make two arguments that must differ one term."""
        return not any(x in trial and y in trial and trial[x] == trial[y] for x, y in self.apart)

    def unify(self, need: Atom, have: Atom, reason: str) -> None:
        """Bind the parameters in ``need`` so that it is ``have``, where that is consistent."""
        if need.pred != have.pred or len(need.args) != len(have.args) or need.neg != have.neg:
            return
        trial = dict(self.binding)
        for n, h in zip(need.args, have.args, strict=True):
            if h == WILD:
                return
            if isinstance(n, Var) and n.name in self.action.params:
                if n.name in trial and trial[n.name] != h:
                    return
                trial[n.name] = h
            elif n != h:
                return
        if trial != self.binding and self.consistent(trial):
            for k in trial.keys() - self.binding.keys():
                self.why[k] = reason
            self.binding.update(trial)


def instantiate(
    index: int, action: ActionSchema, args: tuple[Term, ...], loc: SourceLocation
) -> Bound:
    """Step ``index``: ``action`` with its parameters replaced by ``args``."""
    sub: dict[str, Term] = dict(zip(action.params, args, strict=True))
    # the step's own variables (existential, effect-local) are named apart per step
    for v in sorted(schema_vars(action) - set(action.params)):
        sub[v] = Var(f"{v}_s{index}")
    return Bound(index, action, args, rename_schema(action, sub), loc)


def persists(model: StateModel, atom: Atom, steps: Sequence[Bound], kind: str) -> bool:
    """No step of ``steps`` may change ``atom`` (delete it, or add it when it is needed
    absent); a derived atom persists only if no step changes what it reads."""
    if model.is_derived(atom.pred, len(atom.args)):
        return not model.derived_changes_in(atom.pred, len(atom.args), steps, set())
    for b in steps:
        effects = b.schema.delete if kind == "pre" else (*b.schema.add, *b.schema.conditional)
        for e in effects:
            if of_fluent(e.atom, atom.pred, len(atom.args)):
                if meet(e.atom.args, atom.args) is not None:
                    return False
    return True
