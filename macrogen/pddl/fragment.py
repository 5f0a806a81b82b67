"""Whether an encoding's program as a whole is a PDDL planning task: sequential, its goal a
conjunction of literals, no state constraints or derived predicates, time only as steps.

Each refusal names the construct and its place (``file:line:col``): a program part that the
export would otherwise leave out would give a PDDL task with other plans than the encoding.
"""

from __future__ import annotations

from collections.abc import Iterable

from macrogen.errors import InputError, SourceLocation
from macrogen.model import (
    Agg,
    AggElem,
    Atom,
    BinOp,
    BodyLit,
    Cmp,
    CondLit,
    Domain,
    Interval,
    Lit,
    Num,
    Role,
    Rule,
    Sym,
    Term,
    Var,
    term_vars,
)

__all__ = ["check_fragment", "const_names"]

# the roles that the action schemas, the initial state or the goal already hold
_FOLDED = {
    Role.ACTION,
    Role.FRAME,
    Role.EFFECT,
    Role.DELETE,
    Role.REGISTRY,
    Role.PRECONDITION,
    Role.GOAL,
    Role.INITIAL,
    Role.AUX,
    Role.STATIC,
    Role.PROGRAM,
    Role.CONST,
    Role.SHOW,
    Role.EXTERNAL,
    Role.DEFINED,
    Role.UNUSED,
    Role.LOCAL,  # a precondition when it is on one literal (macrogen.pddl.lifted)
}
_WHAT = {
    Role.DERIVED: "a predicate derived from the state within a step (PDDL's :derived-predicates)",
    Role.HELPER: "an auxiliary of a local constraint",
    Role.CONSTRAINT: "a constraint over the states (PDDL has no state constraints)",
}


# what clingo reads that the model does not: #minimize, #heuristic, #project, theory atoms
_RAW = (Role.PASSING, Role.OTHER)


def const_names(domain: Domain) -> frozenset[str]:
    """The ``#const`` names of the encoding (clingo evaluates them: they are no objects)."""
    names: set[str] = set()
    for s in domain.statements:
        if s.role == Role.CONST:
            text = s.internal_text.strip().removeprefix("#const").strip()
            names.add(text.split("=", 1)[0].strip())
    if domain.horizon:
        names.add(domain.horizon)
    return frozenset(names)


def check_fragment(domain: Domain) -> None:
    """Raise :class:`InputError` at the first part of the program outside the fragment."""
    one_per_step = False
    for s in domain.statements:
        # a choice over several actions with the bound 1 stands for a constraint (its extra)
        if any(_one_per_step(domain, r) for r in s.extra):
            one_per_step = True
        if s.role in (Role.CONCURRENCY, Role.CONSTRAINT) and _one_per_step(domain, s.rule):
            one_per_step = True
            continue
        if s.role in _RAW and s.internal_text.lstrip().startswith(("#heuristic", "#show")):
            continue
        if s.role in _RAW:
            raise InputError(
                f"'{_short(s.text)}' has no PDDL form (it changes which plans clingo "
                "returns); docs/pddl.md",
                s.location,
            )
        if s.role not in _FOLDED:
            what = _WHAT.get(s.role, str(s.role))
            raise InputError(f"'{_short(s.text)}': {what} has no PDDL form", s.location)
    if not one_per_step and len(domain.actions) > 0:
        raise InputError(
            "the encoding lets several actions share a step (no constraint of at most one "
            "action per step over every action, e.g. ':- time(T), #count{ X : action(T,X) } "
            "> 1.'): a PDDL plan is sequential, its optimal length another",
            domain.actions[0].location,
        )
    for a in domain.actions:
        _check_time_guard(domain, a.name, a.time_guard, a.location)


def _short(text: str) -> str:
    one = " ".join(text.split())
    return one if len(one) <= 60 else one[:57] + "..."


def _one_per_step(domain: Domain, rule: Rule | None) -> bool:
    """``rule`` forbids two actions in one step and allows one, over every action (directly
    or through their registries)."""
    if rule is None or rule.head is not None:
        return False
    aggs = [b for b in rule.body if isinstance(b, Agg)]
    rest = [b for b in rule.body if not isinstance(b, Agg)]
    if len(aggs) != 1 or aggs[0].function != "#count" or not all(_timeish(domain, b) for b in rest):
        return False
    agg = aggs[0]
    if not (_forbids(agg, 2) and _forbids(agg, 3) and not _forbids(agg, 1)):
        return False
    counted = {a.pred for e in agg.elements for a in _element_atoms(e)}
    for action in domain.actions:
        heads = {r.head.pred for r in action.registry if isinstance(r.head, Atom)}
        if action.name not in counted and not heads & counted:
            return False
    return True


def _element_atoms(e: AggElem | CondLit) -> list[Atom]:
    conditions = [*e.condition, *([e.lit] if isinstance(e, CondLit) else [])]
    return [c.atom for c in conditions if isinstance(c, Lit)]


def _timeish(domain: Domain, b: BodyLit) -> bool:
    if isinstance(b, Lit):
        return b.atom.pred == domain.time_pred and b.sign == 0
    if isinstance(b, Cmp):
        return set(b.vars()) <= {domain.time_var}
    return False


def _forbids(agg: Agg, k: int) -> bool:
    """The aggregate's guards hold for a count of ``k`` (the constraint forbids it)."""
    ok = True
    if agg.left is not None:
        ok &= _holds(agg.left[0], agg.left[1], Num(k))
    if agg.right is not None:
        ok &= _holds(Num(k), agg.right[0], agg.right[1])
    return ok if agg.sign == 0 else not ok


def _holds(left: object, op: str, right: object) -> bool:
    if not (isinstance(left, Num) and isinstance(right, Num)):
        return False
    a, b = left.value, right.value
    return {
        "<": a < b,
        "<=": a <= b,
        ">": a > b,
        ">=": a >= b,
        "=": a == b,
        "!=": a != b,
    }[op]


def _check_time_guard(
    domain: Domain, action: str, guard: Iterable[BodyLit], where: SourceLocation | None
) -> None:
    """The steps at which an action may occur are bounds on ``T`` only (a PDDL action may
    occur at any step); ``T \\ 2 = 0`` and the like are refused."""
    for b in guard:
        if isinstance(b, Lit) and b.atom.pred == domain.time_pred and b.sign == 0:
            continue
        if isinstance(b, Cmp) and b.op in ("<", "<=", ">", ">=") and _bound(domain, b):
            continue
        if isinstance(b, Cmp) and b.op == "=" and _bound(domain, b, interval=True):
            continue  # T = 0..horizon-1, in a multi-shot program's internal form
        raise InputError(
            f"the step condition '{b}' of {action} has no PDDL form (a PDDL action may "
            "occur at any step)",
            where,
        )


def _bound(domain: Domain, b: Cmp, interval: bool = False) -> bool:
    t = domain.time_var
    sides = [b.left, b.right]
    if Var(t) not in sides:
        return False
    other = b.right if b.left == Var(t) else b.left
    if interval:
        if not isinstance(other, Interval):
            return False
        return all(_bounding(domain, x) for x in (other.lo, other.hi))
    return _bounding(domain, other)


def _bounding(domain: Domain, term: Term) -> bool:
    """``term`` is a number or the horizon constant, with arithmetic."""
    return set(_names(term)) <= {domain.horizon} and not list(_vars(term))


def _names(term: Term) -> list[str]:
    if isinstance(term, Sym):
        return [term.name]
    if isinstance(term, BinOp):
        return _names(term.left) + _names(term.right)
    return []


def _vars(term: Term) -> list[str]:
    return list(term_vars(term))
