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
    counted: dict[str, tuple[str, int]] = {}
    out: dict[str, int | None] = {}
    for k, schema in enumerate(schemas):
        keep, bound = _bound_vars(list(schema.static))
        if not set(schema.params) <= bound:
            out[schema.name] = None
            continue
        pred = f"{TEMP}count_{k}"
        head = Atom(pred, tuple(Var(p) for p in schema.params))
        rules.append(str(Rule(head, tuple(keep))))
        counted[schema.name] = (pred, len(schema.params))
    if not counted:
        return out
    messages = Messages()
    options = ["-c", f"{domain.horizon}=1"] if domain.horizon else []
    ctl = control(options, messages)
    try:
        for f in domain.files:
            ctl.load(f)
        ctl.load(str(instance))
        ctl.add("base", [], "\n".join(rules))
        ground(ctl, [("base", [])], Deadline(None), messages)
    except (RuntimeError, EncodingSyntaxError):  # loading fails in clingo, grounding in ground
        raise _failure(messages, instance) from None
    for name, (pred, arity) in counted.items():
        out[name] = sum(1 for _ in ctl.symbolic_atoms.by_signature(pred, arity))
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
