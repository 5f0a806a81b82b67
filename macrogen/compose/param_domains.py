"""A domain for each macro parameter that the macro's first state leaves unbound.

In: the macro's frame (its rules so far), its static conditions, its preconditions and its
local constraints. Out: the static atoms to add to the macro's choice rule, one per parameter
that no positive condition of the first state binds. ``push2 = push ; push`` in a
Sokoban-like encoding: step 2's direction ``D2`` is read only by step 2's conditions, which
read the intermediate state and are checked by a constraint; the choice rule itself needs
``D2`` bound (clingo refuses an unsafe head). The domain added is the projection of a static
atom that names the parameter (``adj(_,_,D2)``): weaker than the condition, which still holds
through the constraint, so the macro allows exactly what it allowed before. A parameter that
no static atom names is refused at the macro's place rather than written unsafe.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from macrogen.compose.macro import Frame
from macrogen.errors import CompositionError, SourceLocation
from macrogen.model import (
    POS,
    WILD,
    Atom,
    BodyLit,
    Cmp,
    Domain,
    Lit,
    LocalConstraint,
    Signature,
    Var,
    term_vars,
)


def param_domains(
    domain: Domain,
    frame: Frame,
    conditions: Sequence[BodyLit],
    pre: Sequence[Atom],
    constraints: Sequence[LocalConstraint],
    where: SourceLocation | None,
) -> list[Lit]:
    """Static atoms that bind the parameters ``conditions`` and ``pre`` leave unbound."""
    bound = _bound(conditions, pre)
    out: list[Lit] = []
    for p in frame.params:
        if p in bound:
            continue
        lit = _projection(domain, p, _candidates(frame, constraints))
        if lit is None:
            raise CompositionError(
                f"macro '{frame.name}': no condition of its first state binds the "
                f"parameter {p}, and no static atom of its steps names it to give it a "
                "domain: its choice rule would be unsafe",
                where,
            )
        out.append(lit)
        bound.add(p)
    return out


def _bound(conditions: Sequence[BodyLit], pre: Sequence[Atom]) -> set[str]:
    """The variables that a positive condition or precondition binds (to a fixpoint, those
    of an equality's side when the other side is bound: ``move(X,Y) = move(B,L)``)."""
    out = {v for a in pre for v in a.vars()}
    out.update(v for b in conditions if isinstance(b, Lit) and b.sign == POS for v in b.vars())
    changed = True
    while changed:
        changed = False
        for c in conditions:
            if not (isinstance(c, Cmp) and c.op == "="):
                continue
            for side, other in ((c.left, c.right), (c.right, c.left)):
                new = set(term_vars(side)) - out
                if new and set(term_vars(other)) <= out:
                    out |= new
                    changed = True
    return out


def _candidates(frame: Frame, constraints: Sequence[LocalConstraint]) -> Iterable[BodyLit]:
    for c in constraints:
        yield from c.body
        for h in c.helpers:
            yield from h.body
    for r in frame.rules:
        yield from r.body


def _projection(domain: Domain, param: str, lits: Iterable[BodyLit]) -> Lit | None:
    """``adj(_,_,D2)`` from the first positive static atom with ``D2`` as an argument:
    every argument that reads another variable is left out, constants are kept."""
    statics = set(domain.statics)
    for b in lits:
        if not (isinstance(b, Lit) and b.sign == POS):
            continue
        a = b.atom
        if Signature(a.pred, len(a.args)) not in statics or Var(param) not in a.args:
            continue
        args = tuple(t if t == Var(param) or not any(term_vars(t)) else WILD for t in a.args)
        return Lit(a.with_args(args), POS)
    return None
