"""What makes a macro wrong whatever the state: its head, its types, its conditions.

In: the spec, the domain and the bound steps (then the macro's conditions). Out: the macro's
head variables (the spec's, checked against what the steps use, or the steps' own in their
first order), or a :class:`SpecError` / :class:`CompositionError` at the spec's place: a
variable of two unrelated types, a disequality the bindings make false, a precondition
needed both true and false.
"""

from __future__ import annotations

from collections.abc import Sequence

from macrogen.cases import case_symbols
from macrogen.compose.macro import Bound
from macrogen.compose.terms import ground
from macrogen.errors import CompositionError, SpecError
from macrogen.model import (
    POS,
    Atom,
    BodyLit,
    Cmp,
    Domain,
    Fn,
    Lit,
    Num,
    Str,
    Sym,
    Var,
    term_vars,
)
from macrogen.spec import MacroSpec
from macrogen.walk import dedup


def head(spec: MacroSpec, steps: Sequence[Bound]) -> tuple[str, ...]:
    """The macro's parameters: the spec's when it writes them, else the steps' variables."""
    used = dedup(v for b in steps for a in b.args for v in term_vars(a))
    if spec.params is None:
        return tuple(used)
    missing = [v for v in used if v not in spec.params]
    written = {v for s in spec.steps for a in s.args or () for v in term_vars(a)}
    free = [
        b
        for b in steps
        if any(v in missing and v not in written for a in b.args for v in term_vars(a))
    ]
    if free:
        # a `_` or a step without arguments: its variable is one the user never wrote
        b = free[0]
        written_out = spec.steps[b.index - 1].args is not None
        how = "a `_` at" if written_out else "the inferred bindings of"
        verb = "leaves" if written_out else "leave"
        raise SpecError(
            f"macro '{spec.name}': {how} step {b.index} ({b.action.name}) {verb} an argument "
            f"free, but a macro with its parameters written ({','.join(spec.params)}) needs "
            "every argument among them: name it as a variable in the step and the "
            "parameters, or leave the parameter list out to have it inferred",
            b.location,
        )
    if missing:
        raise SpecError(
            f"macro '{spec.name}': {', '.join(missing)} "
            f"{'is' if len(missing) == 1 else 'are'} used by its steps but not among its "
            f"parameters ({','.join(spec.params)})",
            spec.location,
        )
    unused = [v for v in spec.params if v not in used]
    if unused:
        raise SpecError(
            f"macro '{spec.name}': the parameter {unused[0]} occurs in no step", spec.location
        )
    return spec.params


def subtypes(domain: Domain) -> set[tuple[str, str]]:
    """(sub, super) pairs of unary static predicates, from rules such as
    ``location(B) :- block(B).`` (closed transitively)."""
    pairs: set[tuple[str, str]] = set()
    for st in domain.statements:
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


def check_types(name: str, domain: Domain, steps: Sequence[Bound]) -> None:
    """A macro variable bound to parameters of two unrelated unary static types (a gripper
    in one step, a ball in another) is a binding mistake; a block that is also a location
    (``location(B) :- block(B).``) is not."""
    related = subtypes(domain)
    types: dict[str, tuple[str, str]] = {}  # variable -> (its first type, the action saying so)
    for b in steps:
        for p, a in zip(b.action.params, b.args, strict=True):
            if not isinstance(a, Var):
                continue
            for kind in _unary_types(b.action.static, p):
                seen = types.setdefault(a.name, (kind, b.action.name))
                pair = (seen[0], kind)
                if pair[0] != pair[1] and pair not in related and pair[::-1] not in related:
                    raise SpecError(
                        f"macro '{name}': {a.name} is a {seen[0]} in {seen[1]} "
                        f"and a {kind} in {b.action.name}",
                        b.location,
                    )


def check_cases(name: str, steps: Sequence[Bound]) -> None:
    """A step that writes a function term for a reified parameter must name one of the
    action's cases: ``occurs(pik(B))`` where the encoding has ``pick/1`` is a typo whose
    macro would never apply, in silence (the static ``action(pik(B))`` is never true)."""
    for b in steps:
        for p, a in zip(b.action.params, b.args, strict=True):
            if not isinstance(a, Fn):
                continue
            known = case_symbols(b.action, p)
            if known and f"{a.name}/{len(a.args)}" not in known:
                raise SpecError(
                    f"macro '{name}': step {b.index} ({b.action.name}) names the case "
                    f"{a.name}/{len(a.args)}, which no rule of the action names "
                    f"(its cases: {', '.join(known)})",
                    b.location,
                )


def _unary_types(static: Sequence[BodyLit], param: str) -> list[str]:
    """The unary static predicates that an action's condition puts on ``param``."""
    return [
        s.atom.pred
        for s in static
        if isinstance(s, Lit)
        and s.sign == POS
        and len(s.atom.args) == 1
        and s.atom.args[0] == Var(param)
    ]


def check_static(spec: MacroSpec, statics: Sequence[BodyLit]) -> None:
    """Disequalities that the bindings make false."""
    for s in statics:
        if not isinstance(s, Cmp):
            continue
        if s.op == "!=" and s.left == s.right:
            raise CompositionError(
                f"macro '{spec.name}' can never apply: its bindings make {s.left} != "
                f"{s.right} (two arguments that must differ are one variable)",
                spec.location,
            )
        if s.op in ("=", "!=") and ground(s.left) and ground(s.right):
            holds = (s.left == s.right) == (s.op == "=")
            if not holds and isinstance(s.left, Num | Sym | Str):
                raise CompositionError(
                    f"macro '{spec.name}' can never apply: {s} is false", spec.location
                )


def check_consistent(spec: MacroSpec, pre: Sequence[Atom], pre_neg: Sequence[Atom]) -> None:
    """No precondition needed both true and false at the start."""
    for p in pre:
        if p in pre_neg:
            raise CompositionError(
                f"macro '{spec.name}' can never apply: it needs {p} both true and false at "
                "its start",
                spec.location,
            )


def check_frameless(spec: MacroSpec, domain: Domain, steps: Sequence[Bound]) -> None:
    """A fluent without a frame rule (``%@fluent flash/2``: true only the step after an
    effect) does not persist, which the composition's formulas assume of every fluent: a
    macro whose inner steps add or read one is refused at its step, not composed wrong."""
    frameless = {f.name for f in domain.pulse_fluents}
    if not frameless:
        return
    last = len(steps)
    for b in steps:
        a = b.schema
        added = [e.atom for e in (*a.add, *a.conditional) if e.atom.pred in frameless]
        reads = [x for x in (*a.pre, *a.pre_neg) if x.pred in frameless]
        reads += [
            x
            for e in (*a.add, *a.conditional, *a.delete)
            for c in e.condition
            if isinstance(c, Lit) and (x := c.atom).pred in frameless
        ]
        reads += [
            x
            for c in a.constraints
            for lit in c.body
            if isinstance(lit, Lit) and (x := lit.atom).pred in frameless
        ]
        what = (f"adds {added[0]}" if added and b.index < last else "") or (
            f"reads {reads[0]}" if reads and b.index > 1 else ""
        )
        if what:
            raise CompositionError(
                f"macro '{spec.name}': step {b.index} ({b.action.name}) {what}, a fluent "
                "with no frame rule (true only the step after its effect): the macro's "
                "inner states would carry it on, so the macro cannot be composed",
                b.location,
            )
