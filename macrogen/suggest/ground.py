"""Ground sizes: how many parameter tuples of a schema meet its static conditions on an
instance, found by grounding with clingo (through :mod:`macrogen.asp.solving`).

In: the :class:`~macrogen.model.Domain`, action or macro schemas, and an instance file. Out:
:func:`static_matches`, the count per schema (``None`` when a parameter is bound by no static
atom); :func:`ground_sizes` sets each candidate's ``ground`` and returns the simple actions'
total.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from macrogen.asp.solving import Deadline, Messages, clingo_error, control, ground
from macrogen.errors import EncodingSyntaxError, InputError, MacrogenError
from macrogen.model import (
    POS,
    ActionSchema,
    Atom,
    BodyLit,
    Cmp,
    CondLit,
    Domain,
    Lit,
    Rule,
    Var,
    term_vars,
)
from macrogen.suggest.candidates import TEMP, Candidate
from macrogen.suggest.plans import location

__all__ = ["ground_sizes", "static_matches"]


def _bound_vars(items: Sequence[BodyLit]) -> tuple[list[BodyLit], set[str]]:
    """The literals of ``items`` that a rule body may hold safely, and the variables bound."""
    bound: set[str] = set()
    for b in items:
        if isinstance(b, Lit) and b.sign == POS:
            bound.update(b.vars())
    keep: list[BodyLit] = [b for b in items if isinstance(b, Lit) and b.sign == POS]
    rest = [b for b in items if not (isinstance(b, Lit) and b.sign == POS)]
    changed = True
    while changed:
        changed = False
        for b in list(rest):
            if isinstance(b, Cmp) and b.op == "=":
                sides = ((b.left, b.right), (b.right, b.left))
                for var, other in sides:
                    if isinstance(var, Var) and set(term_vars(other)) <= bound:
                        bound.add(var.name)
                        keep.append(b)
                        rest.remove(b)
                        changed = True
                        break
    for b in rest:
        if isinstance(b, CondLit):
            continue  # dropped: the count is then an upper bound
        if set(b.vars()) <= bound:
            keep.append(b)
    return keep, bound


def static_matches(
    domain: Domain, schemas: Sequence[ActionSchema], instance: str | Path
) -> dict[str, int | None]:
    """Per schema, the number of its parameter tuples that satisfy its static conditions on
    ``instance``: what its choice rule grounds to at a time step where every fluent may hold.

    ``None`` for a schema with a parameter that no static atom bounds. The program grounded is
    the encoding and the instance (its time-indexed part at horizon 1) and one counting rule
    per schema.
    """
    rules: list[str] = []
    counted: dict[str, list[tuple[str, int]]] = {}
    out: dict[str, int | None] = {}
    for k, schema in enumerate(schemas):
        keep, bound = _bound_vars(list(schema.static))
        if not set(schema.params) <= bound:
            out[schema.name] = None
            continue
        # one counting rule per group of conditions that share variables: the count is their
        # product, and parameters that nothing relates are never grounded together (a long
        # macro's tuples would otherwise be the product of every parameter's values)
        counted[schema.name] = []
        for j, (params, lits) in enumerate(_independent(schema.params, keep)):
            pred = f"{TEMP}count_{k}_{j}"
            rules.append(str(Rule(Atom(pred, tuple(Var(p) for p in params)), tuple(lits))))
            counted[schema.name].append((pred, len(params)))
    if not counted:
        return out
    messages = Messages()
    options = ["-c", f"{domain.horizon}=1"] if domain.horizon else []
    ctl = control(options, messages)
    try:
        for f in domain.files:
            if f not in domain.included:  # clingo reads those through the include
                ctl.load(f)
        ctl.load(str(instance))
        ctl.add("base", [], "\n".join(rules))
        ground(ctl, [("base", [])], Deadline(None), messages)
    except (RuntimeError, EncodingSyntaxError):  # loading fails in clingo, grounding in ground
        raise _failure(messages, instance) from None
    for name, parts in counted.items():
        total = 1
        for pred, arity in parts:
            total *= sum(1 for _ in ctl.symbolic_atoms.by_signature(pred, arity))
        out[name] = total
    return out


def _independent(
    params: Sequence[str], lits: Sequence[BodyLit]
) -> list[tuple[list[str], list[BodyLit]]]:
    """``lits`` in groups that share no variable, each with the parameters it holds (in
    ``params``' order); a literal without variables is a group of its own."""
    parent: dict[str, str] = {}

    def root(v: str) -> str:
        while parent.setdefault(v, v) != v:
            v = parent[v]
        return v

    for b in lits:
        vs = sorted(b.vars())
        for v in vs[1:]:
            parent[root(v)] = root(vs[0])
    groups: dict[str, list[BodyLit]] = {}
    for i, b in enumerate(lits):
        vs = sorted(b.vars())
        groups.setdefault(root(vs[0]) if vs else f" {i}", []).append(b)
    out = []
    for r, group in groups.items():
        held = [p for p in params if p in parent and root(p) == r]
        out.append((held, group))
    return out


def _failure(messages: Messages, instance: str | Path) -> MacrogenError:
    """clingo's first error, placed where clingo says; else the instance that failed."""
    if messages.errors:
        return clingo_error(messages.errors[0])
    return InputError("clingo failed to ground the instance", location(instance))


def ground_sizes(
    domain: Domain, candidates: list[Candidate], ground_on: str | Path | None
) -> int | None:
    """Set each candidate's ground size on ``ground_on``; the simple actions' total."""
    if ground_on is None:
        return None
    schemas = [c.comp.macro.schema for c in candidates if c.comp is not None]
    sizes = static_matches(domain, [*domain.actions, *schemas], ground_on)
    for c in candidates:
        assert c.comp is not None
        c.ground = sizes.get(c.comp.macro.name)
    simple = [sizes.get(a.name) for a in domain.actions]
    if any(s is None for s in simple):
        return None
    return sum(s for s in simple if s is not None)
