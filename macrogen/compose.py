"""Compose a sequence of actions into one macro action, with the published formulas.

For a macro ``ri ; rj`` (folded left for longer sequences)::

    pre(ri,j) = pre(ri) ∪ (pre(rj) \\ add(ri))
    del(ri,j) = (del(ri) \\ add(rj)) ∪ del(rj)
    add(ri,j) = (add(ri) \\ del(rj)) ∪ add(rj)
    pre⁻(ri,j) = pre⁻(ri) ∪ (pre⁻(rj) \\ del(ri))

The sets hold lifted literals, so ``\\`` works modulo the bindings: two literals of one fluent
*meet* exactly when their arguments are equal. Where that is decided by the terms (identical, or
distinct constants), the formula applies as written; where it is not, it becomes a condition
of the macro: a precondition of a later step that an earlier step may delete adds a
disequality (``take ; take`` needs its second pair of grippers to differ from the first), an add
that a later step may delete survives only where the two differ. ASP semantics decide the rest:
a delete only stops a fluent from persisting and an effect makes it true, so an atom that one
step both adds and deletes ends true.

What is not STRIPS is carried over exactly. Conditional effects, deletes with conditions, local
constraints, auxiliaries and preconditions that no formula can decide read the state *at their
step*: on the macro's start state when no earlier step changes what they read, otherwise on
the intermediate state, computed by rules of the macro's own (``m__f_k`` is fluent ``f``
before step ``k`` of macro ``m``). Auxiliaries of local constraints are renamed per macro.

A macro that can never apply (a step needs what an earlier one deletes, or needs absent what
an earlier one adds, under every binding) is refused with the reason.
"""

from __future__ import annotations

import difflib
import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

from macrogen.errors import CompositionError, SourceLocation, SpecError
from macrogen.model import (
    NOT,
    POS,
    WILD,
    ActionSchema,
    Agg,
    AggElem,
    Atom,
    BodyLit,
    Cmp,
    CondLit,
    Domain,
    Effect,
    Fn,
    Lit,
    LocalConstraint,
    MacroSchema,
    Num,
    Role,
    Rule,
    Signature,
    Statement,
    Step,
    Str,
    Sym,
    Term,
    Var,
    Via,
    map_terms,
    term_vars,
)
from macrogen.spec import MacroSpec, SpecStep
from macrogen.walk import atoms_of, fresh_name, rename_rule, rule_vars, subst_rule

__all__ = ["Composition", "compose", "compose_all"]

TIME = Var("T")


@dataclass(frozen=True)
class Composition:
    """A composed macro and the rules it needs beyond its schema.

    ``macro.schema`` holds the macro as one action (schema-level literals, no time);
    ``rules`` are complete rules (time variable ``T``) for what the schema cannot say: the
    intermediate states, the renamed helpers of local constraints, checks on intermediate
    states; ``aux`` names the predicates those rules define (their time is the last argument).
    """

    macro: MacroSchema
    rules: tuple[Rule, ...] = ()
    aux: tuple[Signature, ...] = ()
    location: SourceLocation | None = None


# ---------------------------------------------------------------------------------------------
# the sequence of a spec


@dataclass
class _Bound:
    """One step: the action's schema with its variables replaced by the macro's terms."""

    index: int  # 1-based
    action: ActionSchema
    args: tuple[Term, ...]
    schema: ActionSchema  # renamed
    location: SourceLocation


def compose_all(domain: Domain, specs: Sequence[MacroSpec]) -> list[Composition]:
    """Compose every macro of a specification (macros may use macros defined in it)."""
    table = {s.name: s for s in specs}
    for s in specs:
        if domain.action(s.name) is not None:
            raise SpecError(f"the macro '{s.name}' has the name of an action", s.location)
    return [compose(domain, s, table) for s in specs]


def compose(
    domain: Domain, spec: MacroSpec, macros: dict[str, MacroSpec] | None = None
) -> Composition:
    """Compose one macro of ``domain`` as ``spec`` says."""
    steps = _flatten(domain, spec, macros or {spec.name: spec}, [])
    return _Composer(domain, spec, steps).run()


def _flatten(
    domain: Domain, spec: MacroSpec, macros: dict[str, MacroSpec], stack: list[str]
) -> list[tuple[ActionSchema, SpecStep]]:
    """The simple actions of ``spec``, macros used as steps expanded in place."""
    if spec.name in stack:
        chain = " -> ".join([*stack, spec.name])
        raise SpecError(f"the macro '{spec.name}' is cyclic ({chain})", spec.location)
    out: list[tuple[ActionSchema, SpecStep]] = []
    for step in spec.steps:
        action = domain.action(step.action)
        if action is not None:
            if step.args is not None and len(step.args) != action.arity:
                raise SpecError(
                    f"{step.action} takes {action.arity} argument"
                    f"{'s' if action.arity != 1 else ''} ({','.join(action.params)}), "
                    f"not {len(step.args)}",
                    step.location,
                )
            out.append((action, step))
            continue
        inner = macros.get(step.action)
        if inner is None:
            known = [a.name for a in domain.actions] + list(macros)
            close = difflib.get_close_matches(step.action, known, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise SpecError(f"unknown action '{step.action}'{hint}", step.location)
        if step.args is not None:
            raise SpecError(
                f"the macro '{step.action}' is used as a step: write it without arguments",
                step.location,
            )
        out.extend(_flatten(domain, inner, macros, [*stack, spec.name]))
    if not out:
        raise SpecError(f"the macro '{spec.name}' has no steps", spec.location)
    return out


# ---------------------------------------------------------------------------------------------
# terms


def _ground(t: Term) -> bool:
    return isinstance(t, Num | Sym | Str) or (isinstance(t, Fn) and all(_ground(a) for a in t.args))


def _meet(a: Sequence[Term], b: Sequence[Term]) -> list[tuple[Term, Term]] | None:
    """Equalities under which argument lists ``a`` and ``b`` are equal (wildcards match all);
    ``[]`` when they are identical, ``None`` when they never are."""
    eqs: list[tuple[Term, Term]] = []
    for x, y in zip(a, b, strict=True):
        if WILD in (x, y) or x == y:
            continue
        if _ground(x) and _ground(y):
            return None
        eqs.append((x, y))
    return eqs


def _subst(t: Term, sub: dict[str, Term]) -> Term:
    return map_terms(t, lambda x: sub.get(x.name) if isinstance(x, Var) else None)


def _subst_atom(a: Atom, sub: dict[str, Term]) -> Atom:
    return Atom(a.pred, tuple(_subst(x, sub) for x in a.args), a.neg)


def _subst_lit(b: BodyLit, sub: dict[str, Term]) -> BodyLit:
    if isinstance(b, Lit):
        return Lit(_subst_atom(b.atom, sub), b.sign)
    if isinstance(b, Cmp):
        return Cmp(b.op, _subst(b.left, sub), _subst(b.right, sub))
    if isinstance(b, CondLit):
        inner = _subst_lit(b.lit, sub)
        assert isinstance(inner, Lit)
        return CondLit(inner, tuple(_subst_lit(c, sub) for c in b.condition))  # type: ignore[misc]
    elements: list[AggElem | CondLit] = []
    for e in b.elements:
        if isinstance(e, CondLit):
            ce = _subst_lit(e, sub)
            assert isinstance(ce, CondLit)
            elements.append(ce)
        else:
            elements.append(
                AggElem(
                    tuple(_subst(x, sub) for x in e.terms),
                    tuple(_subst_lit(c, sub) for c in e.condition),  # type: ignore[misc]
                )
            )
    left = None if b.left is None else (_subst(b.left[0], sub), b.left[1])
    right = None if b.right is None else (b.right[0], _subst(b.right[1], sub))
    return Agg(b.function, tuple(elements), left, right, b.sign)


def _subst_rule(r: Rule, sub: dict[str, Term]) -> Rule:
    head = r.head
    if isinstance(head, Atom):
        head = _subst_atom(head, sub)
    return Rule(head, tuple(_subst_lit(b, sub) for b in r.body), r.location)


def _lit_vars(b: BodyLit) -> set[str]:
    return set(b.all_vars() if isinstance(b, Agg) else b.vars())


def _schema_vars(a: ActionSchema) -> set[str]:
    out = set(a.params)
    for x in (*a.pre, *a.pre_neg):
        out.update(x.vars())
    for b in (*a.static, *a.pre_other):
        out.update(_lit_vars(b))
    for e in (*a.add, *a.delete, *a.conditional):
        out.update(e.atom.vars())
        for c in e.condition:
            out.update(_lit_vars(c))
    for c in a.constraints:
        for b in c.body:
            out.update(_lit_vars(b))
        for h in c.helpers:
            out.update(_rule_vars(h))
    for r in a.registry:
        out.update(_rule_vars(r))
    out.discard(TIME.name)
    return out


def _rule_vars(r: Rule) -> set[str]:
    out: set[str] = set()
    if isinstance(r.head, Atom):
        out.update(r.head.vars())
    for b in r.body:
        out.update(_lit_vars(b))
    return out


def _rename_schema(a: ActionSchema, sub: dict[str, Term]) -> ActionSchema:
    def eff(e: Effect) -> Effect:
        return replace(
            e,
            atom=_subst_atom(e.atom, sub),
            condition=tuple(_subst_lit(c, sub) for c in e.condition),
        )

    return replace(
        a,
        static=tuple(_subst_lit(b, sub) for b in a.static),
        pre=tuple(_subst_atom(x, sub) for x in a.pre),
        pre_neg=tuple(_subst_atom(x, sub) for x in a.pre_neg),
        pre_other=tuple(_subst_lit(b, sub) for b in a.pre_other),
        add=tuple(eff(e) for e in a.add),
        delete=tuple(eff(e) for e in a.delete),
        conditional=tuple(eff(e) for e in a.conditional),
        constraints=tuple(
            LocalConstraint(
                tuple(_subst_lit(b, sub) for b in c.body),
                tuple(_subst_rule(h, sub) for h in c.helpers),
                c.location,
            )
            for c in a.constraints
        ),
        registry=tuple(_subst_rule(r, sub) for r in a.registry),
    )


# ---------------------------------------------------------------------------------------------


@dataclass
class _Outcome:
    """What regressing one precondition through the earlier steps gave."""

    kind: str  # start (holds at the start, under `conditions`), done, stage
    conditions: list[Cmp] = field(default_factory=list)


class _Composer:
    def __init__(
        self, domain: Domain, spec: MacroSpec, steps: list[tuple[ActionSchema, SpecStep]]
    ) -> None:
        self.domain = domain
        self.spec = spec
        self.raw = steps
        self.name = spec.name
        self.notes: list[str] = []
        self.taken: set[str] = {TIME.name}  # T is the time step of every emitted rule
        self.rules: list[Rule] = []
        self.aux: dict[str, Signature] = {}
        self.stage_defined: set[tuple[str, int, int]] = set()
        self.params: tuple[str, ...] = ()
        self.counter = 0

    # -- bindings -----------------------------------------------------------------------------

    def _fresh_var(self, base: str) -> str:
        base = base.rstrip("_0123456789") or "X"
        if base not in self.taken:
            self.taken.add(base)
            return base
        for i in itertools.count(2):
            name = f"{base}{i}"
            if name not in self.taken:
                self.taken.add(name)
                return name
        raise AssertionError  # unreachable

    def _bind_all(self) -> list[_Bound]:
        bound: list[_Bound] = []
        for spec_var in self._spec_vars():
            self.taken.add(spec_var)
        for i, (action, step) in enumerate(self.raw, start=1):
            if step.args is not None:
                args = tuple(Var(self._fresh_var("X")) if a == WILD else a for a in step.args)
            else:
                args = self._infer(action, bound, step)
            bound.append(self._instantiate(i, action, args, step.location))
        return bound

    def _spec_vars(self) -> list[str]:
        out: list[str] = []
        for _, step in self.raw:
            for a in step.args or ():
                for v in term_vars(a):
                    if v not in out:
                        out.append(v)
        return out

    def _instantiate(
        self, index: int, action: ActionSchema, args: tuple[Term, ...], loc: SourceLocation
    ) -> _Bound:
        sub: dict[str, Term] = dict(zip(action.params, args, strict=True))
        # the step's own variables (existential, effect-local) are named apart per step
        for v in sorted(_schema_vars(action) - set(action.params)):
            sub[v] = Var(f"{v}_s{index}")
        return _Bound(index, action, args, _rename_schema(action, sub), loc)

    def _infer(self, action: ActionSchema, bound: list[_Bound], step: SpecStep) -> tuple[Term, ...]:
        """Bindings from causal links first (an earlier step adds what this one needs), then
        from shared persistent preconditions; what stays unbound is fresh."""
        binding: dict[str, Term] = {}
        why: dict[str, str] = {}
        diseq = [
            (c.left.name, c.right.name)
            for c in action.static
            if isinstance(c, Cmp)
            and c.op == "!="
            and isinstance(c.left, Var)
            and isinstance(c.right, Var)
        ]

        strict = [
            (c.left.name, c.right.name)
            for c in action.static
            if isinstance(c, Cmp)
            and c.op in ("<", ">")
            and isinstance(c.left, Var)
            and isinstance(c.right, Var)
        ]

        def consistent(trial: dict[str, Term]) -> bool:
            """No binding may make two arguments that must differ one term."""
            return not any(
                x in trial and y in trial and trial[x] == trial[y] for x, y in (*diseq, *strict)
            )

        def unify(need: Atom, have: Atom, reason: str) -> None:
            if need.pred != have.pred or len(need.args) != len(have.args) or need.neg != have.neg:
                return
            trial = dict(binding)
            for n, h in zip(need.args, have.args, strict=True):
                if h == WILD:
                    return
                if isinstance(n, Var) and n.name in action.params:
                    if n.name in trial and trial[n.name] != h:
                        return
                    trial[n.name] = h
                elif n != h:
                    return
            if trial != binding and consistent(trial):
                for k in trial.keys() - binding.keys():
                    why[k] = reason
                binding.update(trial)

        # causal links: latest achiever first
        for need in action.pre:
            for b in reversed(bound):
                for e in b.schema.add:
                    if not e.condition:
                        unify(need, e.atom, f"{b.action.name} adds {e.atom}")
        # shared persistent preconditions (positive, then negative)
        for needs, kind in ((action.pre, "pre"), (action.pre_neg, "pre_neg")):
            for need in needs:
                for j, b in enumerate(bound):
                    theirs = b.schema.pre if kind == "pre" else b.schema.pre_neg
                    for have in theirs:
                        if not self._persists(have, bound[j:], kind):
                            continue
                        shown = have if kind == "pre" else f"not {have}"
                        unify(need, have, f"shares {shown} with {b.action.name}")
        # static relations persist too: connected(J,L1) ties the joint to a link already
        # bound (a type such as floor(F) ties nothing)
        for need in _static_atoms(action.static):
            if len(need.args) < 2:
                continue
            for b in bound:
                for have in _static_atoms(b.schema.static):
                    anchored = any(
                        isinstance(n, Var) and binding.get(n.name) == h
                        for n, h in zip(need.args, have.args, strict=False)
                    )
                    if anchored:
                        unify(need, have, f"shares {have} with {b.action.name}")
        args: list[Term] = []
        chosen: list[str] = []
        for p in action.params:
            if p in binding:
                args.append(binding[p])
                chosen.append(f"{p}={binding[p]} ({why[p]})")
            else:
                v = Var(self._fresh_var(p))
                args.append(v)
                chosen.append(f"{p}={v} (fresh)")
        self.notes.append(f"{action.name}: " + ", ".join(chosen))
        return tuple(args)

    def _persists(self, atom: Atom, steps: list[_Bound], kind: str) -> bool:
        """No step of ``steps`` may change ``atom`` (delete it, or add it when it is needed
        absent); a derived atom persists only if no step changes what it reads."""
        if self._is_derived(atom.pred, len(atom.args)):
            return not self._derived_changes_in(atom.pred, len(atom.args), steps, set())
        for b in steps:
            effects = b.schema.delete if kind == "pre" else (*b.schema.add, *b.schema.conditional)
            for e in effects:
                if e.atom.pred == atom.pred and len(e.atom.args) == len(atom.args):
                    if _meet(e.atom.args, atom.args) is not None:
                        return False
        return True

    # -- the composition ----------------------------------------------------------------------

    def run(self) -> Composition:
        steps = self._bind_all()
        self.steps = steps
        self.params = self._head(steps)
        self._check_types(steps)
        # X != Y that a step requires: two literals that would meet only there never meet
        self.static_diseq = {
            frozenset((str(c.left), str(c.right)))
            for c in self._statics(steps)
            if isinstance(c, Cmp) and c.op == "!="
        }
        static: list[BodyLit] = []
        pre: list[Atom] = []
        pre_neg: list[Atom] = []
        extra: list[BodyLit] = []
        constraints: list[LocalConstraint] = []
        for b in steps:
            self._preconditions(b, static, pre, pre_neg, extra, constraints)
            # what earlier steps require (X != Y) is known when regressing later ones
            self.static_diseq |= {
                frozenset((str(c.left), str(c.right)))
                for c in extra
                if isinstance(c, Cmp) and c.op == "!="
            }
            for c in b.schema.constraints:
                folded = self._as_static(c)
                if folded is not None:
                    # `:- a(..), L != J.` is the condition L = J of the choice: grounding the
                    # macro's choice rule then skips what the constraint would throw away
                    if folded not in static:
                        static.append(folded)
                    continue
                constraints.append(self._local(c, b))
        constraints.extend(self._state_constraints(len(steps)))
        for p in pre:
            if p in pre_neg:
                raise CompositionError(
                    f"macro '{self.name}' can never apply: it needs {p} both true and false at "
                    "its start",
                    self.spec.location,
                )
        self._check_static(static + extra)
        adds, conditional, deletes = self._effects(steps)
        registry = self._registry(steps)
        schema = ActionSchema(
            name=self.name,
            params=self.params,
            static=tuple(_dedup(static + extra)),
            pre=tuple(pre),
            pre_neg=tuple(pre_neg),
            add=tuple(adds),
            delete=tuple(deletes),
            conditional=tuple(conditional),
            constraints=tuple(constraints),
            location=self.spec.location,
            registry=tuple(registry),
        )
        macro = MacroSchema(
            schema=schema,
            steps=tuple(Step(b.action.name, b.args) for b in steps),
            equalities=tuple(c for c in extra if isinstance(c, Cmp)),
            notes=tuple(self.notes),
        )
        return Composition(macro, tuple(self.rules), tuple(self.aux.values()), self.spec.location)

    def _preconditions(
        self,
        b: _Bound,
        static: list[BodyLit],
        pre: list[Atom],
        pre_neg: list[Atom],
        extra: list[BodyLit],
        constraints: list[LocalConstraint],
    ) -> None:
        """Step ``b``'s conditions: regressed to the macro's start where the formulas decide
        them, checked on the intermediate state where they do not. A condition checked there
        takes along every condition of the step that shares an existential variable with it
        (``on(B2,L0)`` with ``L0 != L``), in one auxiliary of its own."""
        # (literal as written for the start, literal at the step's stage, needs the stage)
        items: list[tuple[BodyLit, BodyLit, bool, list[Cmp]]] = []
        for s_ in b.schema.static:
            items.append((s_, s_, False, []))
        for p in b.schema.pre:
            out = self._regress(p, b.index, positive=True)
            if out.kind != "done":
                items.append(
                    (Lit(p), self._at_stage(Lit(p), b.index), out.kind == "stage", out.conditions)
                )
            else:
                extra.extend(c for c in out.conditions if c not in extra)
        for p in b.schema.pre_neg:
            out = self._regress(p, b.index, positive=False)
            lit = Lit(p, NOT)
            if out.kind != "done":
                items.append(
                    (lit, self._at_stage(lit, b.index), out.kind == "stage", out.conditions)
                )
            else:
                extra.extend(c for c in out.conditions if c not in extra)
        for o in b.schema.pre_other:
            changed = b.index > 1 and self._reads_changed([o], b.index)
            items.append((o, self._at_stage(o, b.index) if changed else o, changed, []))
        head = set(self.params)

        def existential(lit: BodyLit) -> set[str]:
            return _lit_vars(lit) - head - {TIME.name}

        group = [i for i, it in enumerate(items) if it[2]]
        # close the checked ones under shared existential variables
        changed = True
        while changed:
            changed = False
            ev = set().union(*(existential(items[i][0]) for i in group)) if group else set()
            for i, it in enumerate(items):
                if i not in group and existential(it[0]) & ev:
                    group.append(i)
                    changed = True
        for i, (start, _, _, conds) in enumerate(items):
            if i in group:
                continue
            if isinstance(start, Lit) and start.sign == POS and self._state_atom(start.atom):
                _add(pre, start.atom)
            elif isinstance(start, Lit) and start.sign == NOT and self._state_atom(start.atom):
                _add(pre_neg, start.atom)
            elif start in b.schema.static:
                if start not in static:
                    static.append(start)
            elif start not in extra:
                extra.append(start)
            extra.extend(c for c in conds if c not in extra)
        if not group:
            return
        lone = [i for i in group if not existential(items[i][0])]
        for i in lone:
            staged = items[i][1]
            constraints.append(LocalConstraint((self._negate(staged), *items[i][3]), ()))
        rest = [i for i in group if i not in lone]
        if rest:
            name = f"{self.name}__ok_{b.index}"
            head_atom = Atom(name, (*(Var(p) for p in self.params), TIME))
            self.aux[name] = Signature(name, len(head_atom.args))
            body: list[BodyLit] = [Lit(self._macro_atom())]
            for i in rest:
                body.append(items[i][1])
                body.extend(items[i][3])
            self.rules.append(Rule(head_atom, tuple(body)))
            constraints.append(LocalConstraint((Lit(head_atom, NOT),), ()))

    def _head(self, steps: list[_Bound]) -> tuple[str, ...]:
        used: list[str] = []
        for b in steps:
            for a in b.args:
                for v in term_vars(a):
                    if v not in used:
                        used.append(v)
        if self.spec.params is None:
            return tuple(used)
        missing = [v for v in used if v not in self.spec.params]
        if missing:
            raise SpecError(
                f"macro '{self.name}': {', '.join(missing)} "
                f"{'is' if len(missing) == 1 else 'are'} used by its steps but not among its "
                f"parameters ({','.join(self.spec.params)})",
                self.spec.location,
            )
        unused = [v for v in self.spec.params if v not in used]
        if unused:
            raise SpecError(
                f"macro '{self.name}': the parameter {unused[0]} occurs in no step",
                self.spec.location,
            )
        return self.spec.params

    def _subtypes(self) -> set[tuple[str, str]]:
        """(sub, super) pairs of unary static predicates, from rules such as
        ``location(B) :- block(B).`` (closed transitively)."""
        pairs: set[tuple[str, str]] = set()
        for st in self.domain.statements:
            r = st.rule
            if r is None or not isinstance(r.head, Atom) or len(r.head.args) != 1:
                continue
            lits = [b for b in r.body if isinstance(b, Lit) and b.sign == POS]
            if len(lits) == 1 and len(lits[0].atom.args) == 1 and lits[0].atom.args == r.head.args:
                pairs.add((lits[0].atom.pred, r.head.pred))
        changed = True
        while changed:
            changed = False
            for a, b in list(pairs):
                for c, d in list(pairs):
                    if b == c and (a, d) not in pairs:
                        pairs.add((a, d))
                        changed = True
        return pairs

    def _check_types(self, steps: list[_Bound]) -> None:
        """A macro variable bound to parameters of two unrelated unary static types (a gripper
        in one step, a ball in another) is a binding mistake; a block that is also a location
        (``location(B) :- block(B).``) is not."""
        related = self._subtypes()
        types: dict[str, tuple[str, str]] = {}
        for b in steps:
            for p, a in zip(b.action.params, b.args, strict=True):
                if not isinstance(a, Var):
                    continue
                for s in b.action.static:
                    if (
                        isinstance(s, Lit)
                        and s.sign == POS
                        and len(s.atom.args) == 1
                        and s.atom.args[0] == Var(p)
                    ):
                        seen = types.get(a.name)
                        kinds = (seen[0], s.atom.pred) if seen is not None else None
                        if (
                            kinds is not None
                            and kinds[0] != kinds[1]
                            and kinds not in related
                            and kinds[::-1] not in related
                        ):
                            raise SpecError(
                                f"macro '{self.name}': {a.name} is a {seen[0]} in {seen[1]} "
                                f"and a {s.atom.pred} in {b.action.name}",
                                self.raw[b.index - 1][1].location,
                            )
                        types.setdefault(a.name, (s.atom.pred, b.action.name))

    def _statics(self, steps: list[_Bound]) -> list[BodyLit]:
        out: list[BodyLit] = []
        for b in steps:
            for s in b.schema.static:
                if s not in out:
                    out.append(s)
        return out

    def _check_static(self, statics: list[BodyLit]) -> None:
        for s in statics:
            if isinstance(s, Cmp):
                if s.op == "!=" and s.left == s.right:
                    raise CompositionError(
                        f"macro '{self.name}' can never apply: its bindings make {s.left} != "
                        f"{s.right} (two arguments that must differ are one variable)",
                        self.spec.location,
                    )
                if s.op in ("=", "!=") and _ground(s.left) and _ground(s.right):
                    holds = (s.left == s.right) == (s.op == "=")
                    if not holds and isinstance(s.left, Num | Sym | Str):
                        raise CompositionError(
                            f"macro '{self.name}' can never apply: {s} is false",
                            self.spec.location,
                        )

    # -- regression of preconditions -----------------------------------------------------------

    def _known_different(self, eqs: list[tuple[Term, Term]]) -> bool:
        return any(frozenset((str(x), str(y))) in self.static_diseq for x, y in eqs)

    def _regress(self, p: Atom, k: int, positive: bool) -> _Outcome:
        if self._is_derived(p.pred, len(p.args)):
            # a derived predicate follows the fluents it reads: check it where they changed
            changed = self._derived_changes(p.pred, len(p.args), k, set())
            return _Outcome("stage" if changed else "start")
        conditions: list[Cmp] = []
        for b in reversed(self.steps[: k - 1]):
            adds = [e for e in (*b.schema.add, *b.schema.conditional) if _same_pred(e.atom, p)]
            dels = [e for e in b.schema.delete if _same_pred(e.atom, p)]
            add_meets = [(e, m) for e in adds if (m := _meet(p.args, e.atom.args)) is not None]
            add_meets = [(e, m) for e, m in add_meets if not self._known_different(m)]
            del_meets = [(e, m) for e in dels if (m := _meet(p.args, e.atom.args)) is not None]
            del_meets = [(e, m) for e, m in del_meets if not self._known_different(m)]
            if positive:
                if any(not m and not e.condition for e, m in add_meets):
                    return _Outcome("done", conditions)  # what later steps required still holds
                if add_meets:
                    return _Outcome("stage")
                for e, m in del_meets:
                    if e.condition:
                        return _Outcome("stage")
                    if not m:
                        raise CompositionError(
                            f"macro '{self.name}' can never apply: step {k} "
                            f"({self.steps[k - 1].action.name}) needs {p}, which step "
                            f"{b.index} ({b.action.name}) deletes",
                            self.spec.location,
                        )
                    conditions.append(_differ(m))
            else:
                for e, m in add_meets:
                    if e.condition:
                        return _Outcome("stage")
                    if not m:
                        raise CompositionError(
                            f"macro '{self.name}' can never apply: step {k} "
                            f"({self.steps[k - 1].action.name}) needs {p} to be false, which "
                            f"step {b.index} ({b.action.name}) makes true",
                            self.spec.location,
                        )
                    conditions.append(_differ(m))
                if any(not m and not e.condition for e, m in del_meets):
                    return _Outcome("done", conditions)
                if del_meets:
                    return _Outcome("stage")
        return _Outcome("start", conditions)

    # -- intermediate states ------------------------------------------------------------------

    def _changes(self, pred: str, arity: int, before: int) -> bool:
        """Some step before ``before`` adds or deletes an atom of ``pred/arity``."""
        for b in self.steps[: before - 1]:
            for e in (*b.schema.add, *b.schema.conditional, *b.schema.delete):
                if e.atom.pred == pred and len(e.atom.args) == arity:
                    return True
        return False

    def _derived_rules(self, pred: str, arity: int) -> list[Rule]:
        out = []
        for s in self.domain.statements:
            if s.role == "derived" and s.rule is not None and isinstance(s.rule.head, Atom):
                h = s.rule.head
                if h.pred == pred and len(h.args) == arity + 1:
                    out.append(s.rule)
        return out

    def _is_derived(self, pred: str, arity: int) -> bool:
        return Signature(pred, arity + 1) in self.domain.derived

    def _derived_changes(self, pred: str, arity: int, before: int, seen: set[str]) -> bool:
        if pred in seen:
            return False
        seen.add(pred)
        for r in self._derived_rules(pred, arity):
            for b in r.body:
                for a in _atoms_in(b):
                    n = len(a.args) - 1
                    if self.domain.is_fluent(Atom(a.pred, a.args[:-1])) and self._changes(
                        a.pred, n, before
                    ):
                        return True
                    if self._is_derived(a.pred, n) and self._derived_changes(
                        a.pred, n, before, seen
                    ):
                        return True
        return False

    def _derived_changes_in(
        self, pred: str, arity: int, steps: list[_Bound], seen: set[str]
    ) -> bool:
        touched = {
            (e.atom.pred, len(e.atom.args))
            for b in steps
            for e in (*b.schema.add, *b.schema.conditional, *b.schema.delete)
        }
        if pred in seen:
            return False
        seen.add(pred)
        for r in self._derived_rules(pred, arity):
            for lit in r.body:
                for a in _atoms_in(lit):
                    n = len(a.args) - 1
                    if (a.pred, n) in touched:
                        return True
                    if self._is_derived(a.pred, n) and self._derived_changes_in(
                        a.pred, n, steps, seen
                    ):
                        return True
        return False

    def _reads_changed(self, lits: Iterable[BodyLit], k: int) -> bool:
        return any(self._changed_at(a, k) for b in lits for a in self._state_atoms(b))

    def _state_atom(self, a: Atom) -> bool:
        return self.domain.is_fluent(a) or self._is_derived(a.pred, len(a.args))

    def _changed_at(self, a: Atom, k: int) -> bool:
        n = len(a.args)
        if self.domain.is_fluent(a):
            return self._changes(a.pred, n, k)
        return self._derived_changes(a.pred, n, k, set())

    def _stage_name(self, pred: str, k: int) -> str:
        return f"{self.name}__{pred}_{k}"

    def _macro_atom(self) -> Atom:
        return Atom(self.name, (*(Var(p) for p in self.params), TIME))

    def _stage_atom(self, a: Atom, k: int) -> Atom:
        """Atom ``a`` (no time) read before step ``k``: the fluent itself when nothing before
        ``k`` changes it, else the macro's copy of the intermediate state."""
        if k == 1 or not self._changed_at(a, k):
            return self.domain.timed(a, TIME) if self._state_atom(a) else a
        self._define_stage(a.pred, len(a.args), k)
        name = self._stage_name(a.pred, k)
        return Atom(name, (*(Var(p) for p in self.params), *a.args, TIME))

    def _at_stage(self, b: BodyLit, k: int) -> BodyLit:
        """A schema-level literal (no time) as a rule literal read before step ``k``."""
        if isinstance(b, Lit):
            if self._state_atom(b.atom):
                return Lit(self._stage_atom(b.atom, k), b.sign)
            return b
        if isinstance(b, Cmp):
            return b
        return self._map_atoms(b, k)

    def _map_atoms(self, b: BodyLit, k: int) -> BodyLit:
        """Aggregates and conditional literals keep their time arguments; read them at
        stage ``k`` by replacing their state atoms."""

        def one(lit: Lit | Cmp) -> Lit | Cmp:
            if isinstance(lit, Lit) and self._timed_state(lit.atom):
                untimed = Atom(lit.atom.pred, lit.atom.args[:-1], lit.atom.neg)
                return Lit(self._stage_atom(untimed, k), lit.sign)
            return lit

        if isinstance(b, CondLit):
            inner = one(b.lit)
            assert isinstance(inner, Lit)
            return CondLit(inner, tuple(one(c) for c in b.condition))
        if isinstance(b, Agg):
            elements: list[AggElem | CondLit] = []
            for e in b.elements:
                if isinstance(e, CondLit):
                    ce = self._map_atoms(e, k)
                    assert isinstance(ce, CondLit)
                    elements.append(ce)
                else:
                    elements.append(AggElem(e.terms, tuple(one(c) for c in e.condition)))
            return Agg(b.function, tuple(elements), b.left, b.right, b.sign)
        return b

    def _timed_state(self, a: Atom) -> bool:
        if not a.args:
            return False
        untimed = Atom(a.pred, a.args[:-1], a.neg)
        return self._state_atom(untimed) and a.args[-1] == TIME

    def _negate(self, b: BodyLit) -> BodyLit:
        if isinstance(b, Lit):
            return Lit(b.atom, POS if b.sign != POS else NOT)
        if isinstance(b, Cmp):
            return b.negated()
        if isinstance(b, Agg):
            return replace(b, sign=POS if b.sign != POS else NOT)
        raise CompositionError(f"cannot negate {b}", self.spec.location)

    def _define_stage(self, pred: str, arity: int, k: int) -> None:
        """Rules for ``pred`` before step ``k`` (k >= 2), from its value before step k-1."""
        key = (pred, arity, k)
        if key in self.stage_defined:
            return
        self.stage_defined.add(key)
        name = self._stage_name(pred, k)
        params = tuple(Var(p) for p in self.params)
        xs = tuple(Var(f"X{i + 1}_") for i in range(arity))
        head = Atom(name, (*params, *xs, TIME))
        self.aux[name] = Signature(name, len(params) + arity + 1)
        m = Lit(self._macro_atom())
        if self._is_derived(pred, arity):
            for r in self._derived_rules(pred, arity):
                self._copy_derived(r, k, name)
            return
        prev = self._stage_atom(Atom(pred, xs), k - 1)
        b = self.steps[k - 2]  # the step between the two states
        dels = [e for e in b.schema.delete if _same_pred(e.atom, Atom(pred, xs))]
        killed = None
        if dels:
            killed = Atom(f"{name}_del", (*params, *xs, TIME))
            self.aux[killed.pred] = Signature(killed.pred, len(params) + arity + 1)
            for e in dels:
                eq = [Cmp("=", x, t) for x, t in zip(xs, e.atom.args, strict=True) if t != WILD]
                cond = [self._at_stage(c, k - 1) for c in e.condition]
                # a strong-negation delete is derived whether or not its atom holds (so it
                # clashes with an add of the same step); only a wildcard needs the atom
                held = [] if e.via == Via.STRONGNEG and WILD not in e.atom.args else [Lit(prev)]
                self.rules.append(Rule(killed, (m, *held, *eq, *cond)))
        body: list[BodyLit] = [m, Lit(prev)]
        if killed is not None:
            body.append(Lit(killed, NOT))
        self.rules.append(Rule(head, tuple(body)))
        strong = killed is not None and any(e.via == "strongneg" for e in dels)
        added = Atom(f"{name}_add", (*params, *xs, TIME))
        for e in (*b.schema.add, *b.schema.conditional):
            if not _same_pred(e.atom, Atom(pred, xs)):
                continue
            cond = [self._at_stage(c, k - 1) for c in e.condition]
            self.rules.append(Rule(Atom(name, (*params, *e.atom.args, TIME)), (m, *cond)))
            if strong:
                self.aux[added.pred] = Signature(added.pred, len(added.args))
                self.rules.append(Rule(Atom(added.pred, (*params, *e.atom.args, TIME)), (m, *cond)))
        if strong and added.pred in self.aux:
            # an encoding that deletes by strong negation cannot derive f and -f at once: a
            # step whose add meets its own delete does not apply (a hidden precondition)
            assert killed is not None
            self.rules.append(Rule(None, (m, Lit(added), Lit(killed))))

    def _copy_derived(self, r: Rule, k: int, name: str) -> None:
        """A derived predicate's rule, read on the state before step ``k``."""
        assert isinstance(r.head, Atom)
        # the rule's own variables must not meet the macro's parameters
        r = _subst_rule(r, {v: Var(f"{v}_d{k}") for v in _rule_vars(r) if v != TIME.name})
        assert isinstance(r.head, Atom)
        params = tuple(Var(p) for p in self.params)
        head = Atom(name, (*params, *r.head.args[:-1], TIME))
        body: list[BodyLit] = [Lit(self._macro_atom())]
        for lit in r.body:
            if isinstance(lit, Lit) and lit.atom.pred == self.domain.time_pred:
                continue
            if isinstance(lit, Cmp) and TIME.name in set(lit.vars()):
                continue  # the time bound
            if isinstance(lit, Lit) and self._timed_state(lit.atom):
                untimed = Atom(lit.atom.pred, lit.atom.args[:-1], lit.atom.neg)
                body.append(Lit(self._stage_atom(untimed, k), lit.sign))
            else:
                body.append(lit)
        self.rules.append(Rule(head, tuple(body)))

    def _state_constraints(self, n: int) -> list[LocalConstraint]:
        """The encoding's constraints on a state, checked on each intermediate state too:
        the base checks them between the steps of the sequence (a vertex collision of two
        agents, two values of one fluent). The first and the last state are states of the
        macro encoding, where the constraints themselves apply."""
        out: list[LocalConstraint] = []
        for s in self.domain.statements:
            if s.role != Role.CONSTRAINT or s.rule is None:
                continue
            rule = self._state_constraint(s)
            if rule is None:
                continue
            for k in range(2, n + 1):
                body = tuple(self._rule_lit_at_stage(lit, k) for lit in rule.body)
                out.append(LocalConstraint(body, (), s.location))
        return out

    def _state_constraint(self, s: Statement) -> Rule | None:
        """Statement ``s`` as a constraint on the state at ``T`` (its variables apart from
        the macro's), None when it reads actions or what they register (a constraint on the
        actions of a step: none beside the macro's own); refused when it reads two steps."""
        assert s.rule is not None
        times: set[Term] = set()
        for a, _ in atoms_of(s.rule):
            if self.domain.action(a.pred) is not None or self._action_level(a):
                return None
            if a.args and self._state_atom(Atom(a.pred, a.args[:-1], a.neg)):
                times.add(a.args[-1])
        if not times:
            return None
        (t, *more) = times
        if more or not isinstance(t, Var):
            raise CompositionError(
                f"macro '{self.name}': the constraint at {s.location} relates the states of "
                "two steps; a macro skips the pairs of its intermediate states, so it cannot "
                "carry it",
                self.spec.location,
            )
        taken = set(self.params) | {TIME.name}
        names = {v: fresh_name(f"{v}_c", taken) for v in rule_vars(s.rule) if v != t.name}
        return subst_rule(rename_rule(s.rule, names), {t.name: TIME})

    def _action_level(self, a: Atom) -> bool:
        sig = Signature(a.pred, len(a.args))
        return sig in self.domain.auxiliaries and sig not in self.domain.derived

    def _stage_check(self, violated: Lit, k: int) -> LocalConstraint:
        """A precondition of step ``k`` checked on the intermediate state: the constraint
        ``:- m(..), <violated at stage k>``."""
        return LocalConstraint((self._at_stage(violated, k),), ())

    # -- local constraints, effects, registries -----------------------------------------------

    def _local(self, c: LocalConstraint, b: _Bound) -> LocalConstraint:
        """A step's local constraint, its helpers renamed for this macro and its reads placed
        on the state of the step."""
        rename: dict[str, str] = {}
        params = tuple(Var(p) for p in self.params)
        for h in c.helpers:
            assert isinstance(h.head, Atom)
            rename.setdefault(h.head.pred, f"{self.name}__{h.head.pred}_{b.index}")
        for h in c.helpers:
            assert isinstance(h.head, Atom)
            name = rename[h.head.pred]
            head = Atom(name, (*params, *h.head.args))
            self.aux[name] = Signature(name, len(head.args))
            body = [Lit(self._macro_atom())]
            for lit in h.body:
                body.append(self._rule_lit_at_stage(lit, b.index))
            self.rules.append(Rule(head, tuple(body)))
        body: list[BodyLit] = []
        for lit in c.body:
            if isinstance(lit, Lit) and lit.atom.pred in rename:
                a = lit.atom
                body.append(Lit(Atom(rename[a.pred], (*params, *a.args, TIME)), lit.sign))
            else:
                body.append(self._at_stage(lit, b.index))
        return LocalConstraint(tuple(body), (), c.location)

    def _as_static(self, c: LocalConstraint) -> BodyLit | None:
        """The negation of a local constraint that reads one static literal, else None."""
        if c.helpers or len(c.body) != 1:
            return None
        (b,) = c.body
        if isinstance(b, Cmp):
            return b.negated()
        if isinstance(b, Lit) and not self._state_atom(b.atom):
            if Signature(b.atom.pred, len(b.atom.args) + 1) in self.domain.auxiliaries:
                return None  # an auxiliary of the step, read without its time argument
            return Lit(b.atom, POS if b.sign == NOT else NOT)
        return None

    def _rule_lit_at_stage(self, lit: BodyLit, k: int) -> BodyLit:
        if isinstance(lit, Lit) and self._timed_state(lit.atom):
            untimed = Atom(lit.atom.pred, lit.atom.args[:-1], lit.atom.neg)
            return Lit(self._stage_atom(untimed, k), lit.sign)
        if isinstance(lit, Agg | CondLit):
            return self._map_atoms(lit, k)
        return lit

    def _effects(self, steps: list[_Bound]) -> tuple[list[Effect], list[Effect], list[Effect]]:
        adds: list[Effect] = []
        conditional: list[Effect] = []
        deletes: list[Effect] = []
        preds = _dedup(
            (e.atom.pred, len(e.atom.args))
            for b in steps
            for e in (*b.schema.add, *b.schema.conditional, *b.schema.delete)
        )
        n = len(steps)
        for pred, arity in preds:
            touching = [
                b
                for b in steps
                if any(
                    e.atom.pred == pred and len(e.atom.args) == arity
                    for e in (*b.schema.add, *b.schema.conditional, *b.schema.delete)
                )
            ]
            strong = any(
                e.via == "strongneg"
                for b in touching
                for e in b.schema.delete
                if e.atom.pred == pred and len(e.atom.args) == arity
            )
            if strong and (len(touching) > 1 or _meets_own_delete(touching[0], pred, arity)):
                # a delete by strong negation must match the state at its own step exactly
                # (f and -f cannot both hold): follow the intermediate states
                a, c, d = self._simulated_effects(pred, arity, n)
            else:
                # the formulas where they decide every meeting, else the intermediate states
                a, c, d = self._strips_effects(pred, arity, steps)
                if a is None:
                    a, c, d = self._simulated_effects(pred, arity, n)
            adds.extend(x for x in a if x not in adds)
            conditional.extend(x for x in c if x not in conditional)
            deletes.extend(x for x in d if x not in deletes)
        return adds, conditional, deletes

    def _strips_effects(
        self, pred: str, arity: int, steps: list[_Bound]
    ) -> tuple[list[Effect] | None, list[Effect], list[Effect]]:
        """The formulas: add = (add_i \\ del_j) ∪ add_j, del = (del_i \\ add_j) ∪ del_j, for
        one fluent; ``None`` when a meeting cannot be decided that way."""
        adds: list[Effect] = []
        conditional: list[Effect] = []
        deletes: list[Effect] = []
        for b in steps:
            later = steps[b.index :]
            for e in (*b.schema.add, *b.schema.conditional):
                if e.atom.pred != pred or len(e.atom.args) != arity:
                    continue
                if e.condition and self._reads_changed(e.condition, b.index):
                    return None, [], []
                cond = list(e.condition)
                alive = True
                for lb in later:
                    for d in lb.schema.delete:
                        if not _same_pred(d.atom, e.atom):
                            continue
                        m = _meet(e.atom.args, d.atom.args)
                        if m is None or self._known_different(m):
                            continue
                        if d.condition:
                            return None, [], []
                        if not m:
                            alive = False
                        else:
                            cond.append(_differ(m))
                    # a later add of the same atom makes this one redundant, not wrong
                if alive:
                    target = conditional if any(self._state_reading(c) for c in cond) else adds
                    target.append(Effect(e.atom, tuple(cond), e.location, e.via))
            for d in b.schema.delete:
                if d.atom.pred != pred or len(d.atom.args) != arity:
                    continue
                if d.condition and self._reads_changed(d.condition, b.index):
                    return None, [], []
                kept = self._delete_minus_adds(d, later)
                if kept is None:
                    return None, [], []
                if kept is not False:
                    deletes.append(kept)
        return adds, conditional, deletes

    def _delete_minus_adds(self, d: Effect, later: list[_Bound]) -> Effect | bool | None:
        """``del(ri) \\ add(rj)``: the delete less what later steps add back. ``False`` when
        it is all added back, ``None`` when a conditional add may meet it.

        Under ASP's reading an atom both deleted and added ends true, so keeping more of the
        delete would do no harm there; but an encoding that deletes by strong negation
        (``-f(..,T+1)``) cannot derive ``f`` and ``-f`` at once, so the macro's deletes must
        leave out exactly what it adds back. A wildcard meeting an added atom becomes a
        variable that differs from it: ``in_centre(_)`` less ``in_centre(J)`` is
        ``in_centre(D) : D != J``."""
        atom, cond = d.atom, list(d.condition)
        for lb in later:
            for a in (*lb.schema.add, *lb.schema.conditional):
                if not _same_pred(a.atom, atom):
                    continue
                m = _meet(atom.args, a.atom.args)
                if m is None or self._known_different(m):
                    continue
                if a.condition:
                    return None
                if atom.args == a.atom.args:
                    return False  # added back exactly
                args = list(atom.args)
                for i, x in enumerate(args):
                    if x == WILD:
                        args[i] = Var(f"D{i + 1}_{self._next_fresh()}")
                atom = Atom(atom.pred, tuple(args), atom.neg)
                eqs = _meet(atom.args, a.atom.args)
                assert eqs
                cond.append(_differ(eqs))
        if atom == d.atom:
            return d
        return Effect(atom, tuple(cond), d.location, d.via)

    def _next_fresh(self) -> int:
        self.counter += 1
        return self.counter

    def _state_reading(self, b: BodyLit) -> bool:
        return bool(self._state_atoms(b))

    def _state_atoms(self, b: BodyLit) -> list[Atom]:
        """The state atoms ``b`` reads, without time. Plain literals of a schema carry no time;
        aggregates and conditional literals keep theirs (see the parser)."""
        if isinstance(b, Lit):
            return [b.atom] if self._state_atom(b.atom) else []
        out = []
        for a in _atoms_in(b):
            if self._timed_state(a):
                out.append(Atom(a.pred, a.args[:-1], a.neg))
        return out

    def _simulated_effects(
        self, pred: str, arity: int, n: int
    ) -> tuple[list[Effect], list[Effect], list[Effect]]:
        """The fluent after the last step, from the macro's own intermediate states: it holds
        where the final copy says, and is deleted where the final copy lost it."""
        xs = tuple(Var(f"X{i + 1}_") for i in range(arity))
        final = self._final_stage(pred, arity, n)
        atom = Atom(pred, xs)
        add = Effect(atom, (Lit(final),), self.spec.location, "effect")
        gone = Effect(
            atom,
            (Lit(self.domain.timed(atom, TIME)), Lit(final, NOT)),
            self.spec.location,
            "simulated",
        )
        return [], [add], [gone]

    def _final_stage(self, pred: str, arity: int, n: int) -> Atom:
        xs = tuple(Var(f"X{i + 1}_") for i in range(arity))
        self._define_stage(pred, arity, n + 1)
        return Atom(self._stage_name(pred, n + 1), (*(Var(p) for p in self.params), *xs, TIME))

    def _registry(self, steps: list[_Bound]) -> list[Rule]:
        """Counterparts of the steps' registry rules: the step's action term becomes the
        macro's, reads go to the state at the step."""
        mterm = Fn(self.name, tuple(Var(p) for p in self.params))
        # the study registers `action(T, a(X,T))`: the step inside the term too
        mterm_t = Fn(self.name, (*mterm.args, TIME))
        out: list[Rule] = []
        for b in steps:
            aterm = Fn(b.action.name, b.args)
            aterm_t = Fn(b.action.name, (*b.args, TIME))

            def to_macro(x: Term, aterm: Term = aterm, aterm_t: Term = aterm_t) -> Term | None:
                if x == aterm:
                    return mterm
                return mterm_t if x == aterm_t else None

            for r in b.schema.registry:
                assert isinstance(r.head, Atom)
                head = Atom(
                    r.head.pred, tuple(map_terms(t, to_macro) for t in r.head.args), r.head.neg
                )
                body = tuple(self._rule_lit_at_stage(lit, b.index) for lit in r.body)
                rule = Rule(head, body, r.location)
                if rule not in out:
                    out.append(rule)
        return out


# ---------------------------------------------------------------------------------------------


def _meets_own_delete(b: _Bound, pred: str, arity: int) -> bool:
    """A step that may add what it deletes by strong negation (then it does not apply)."""
    mine = [e for e in (*b.schema.add, *b.schema.conditional) if _same(e.atom, pred, arity)]
    dels = [e for e in b.schema.delete if _same(e.atom, pred, arity)]
    return any(_meet(a.atom.args, d.atom.args) is not None for a in mine for d in dels)


def _same(a: Atom, pred: str, arity: int) -> bool:
    return a.pred == pred and len(a.args) == arity


def _static_atoms(static: Sequence[BodyLit]) -> list[Atom]:
    return [s.atom for s in static if isinstance(s, Lit) and s.sign == POS]


def _same_pred(a: Atom, b: Atom) -> bool:
    return a.pred == b.pred and len(a.args) == len(b.args) and a.neg == b.neg


def _differ(eqs: list[tuple[Term, Term]]) -> Cmp:
    """The condition that the equalities ``eqs`` do not all hold."""
    if len(eqs) == 1:
        return Cmp("!=", eqs[0][0], eqs[0][1])
    return Cmp("!=", Fn("", tuple(x for x, _ in eqs)), Fn("", tuple(y for _, y in eqs)))


def _add(items: list[Atom], a: Atom) -> None:
    if a not in items:
        items.append(a)


def _dedup(items: Iterable) -> list:  # type: ignore[type-arg]
    out: list = []  # type: ignore[type-arg]
    for x in items:
        if x not in out:
            out.append(x)
    return out


def _atoms_in(b: BodyLit) -> list[Atom]:
    if isinstance(b, Lit):
        return [b.atom]
    if isinstance(b, Cmp):
        return []
    if isinstance(b, CondLit):
        return [b.lit.atom, *(c.atom for c in b.condition if isinstance(c, Lit))]
    out: list[Atom] = []
    for e in b.elements:
        if isinstance(e, CondLit):
            out.extend(_atoms_in(e))
        else:
            out.extend(c.atom for c in e.condition if isinstance(c, Lit))
    return out
