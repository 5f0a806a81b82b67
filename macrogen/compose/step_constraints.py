"""The encoding's constraints over the actions of several steps, against a macro.

In: a constraint or a count of the domain that reads actions (or what they register), the
macro's frame. Out: nothing when the macro encoding keeps it as written, a
:class:`CompositionError` at the macro's place otherwise. The macro encoding applies such a
constraint to its own steps, where a macro is one step; the base applies it to the simple
steps inside the macro too, which the macro encoding never sees. So ``:- inc(T), inc(T+1).``
cannot be carried into ``inc2 = inc ; inc`` (it forbids the macro), nor a count over every
step (``#count{ T : inc(T) } > 2``: a macro counts once for several actions). What is kept:
a constraint on one step, and "something happens at T-1 when something happens at T"
(``:- occ(T), T > 0, not occ(T-1).``), which every step inside a macro meets when each of
its steps registers ``occ``.
"""

from __future__ import annotations

from collections import Counter

from macrogen.compose.macro import Frame
from macrogen.errors import CompositionError, SourceLocation
from macrogen.model import (
    NOT,
    POS,
    ActionSchema,
    Agg,
    Atom,
    BinOp,
    Domain,
    Lit,
    Num,
    Role,
    Rule,
    Signature,
    Statement,
    Term,
    Var,
)
from macrogen.walk import cmp_free, lit_vars


def action_level(domain: Domain, name: str, arity: int) -> bool:
    """``name/arity`` (time included) is an action or what an action registers (an
    auxiliary at the step that is not derived from the state)."""
    sig = Signature(name, arity)
    return domain.action(name) is not None or (
        sig in domain.auxiliaries and sig not in domain.derived
    )


def check_step_constraint(
    s: Statement,
    domain: Domain,
    acts: list[Atom],
    times: set[Term],
    frame: Frame,
    where: SourceLocation,
) -> None:
    """``s`` reads the actions and auxiliaries ``acts`` (and state atoms at ``times``):
    refused unless the macro encoding keeps it as written."""
    assert s.rule is not None
    check_step_count(s, domain, frame, where)  # `#count{ T : up(T) } > 2`: every step
    steps = {a.args[-1] if a.args else None for a in acts} | times
    if len(steps) == 1 and all(isinstance(t, Var) for t in steps):
        _read_as_global(s, domain, acts, times, frame, where)
        return  # the actions of one step: the macro is one of them
    if not times and _something_happens(s.rule, {str(a) for a in acts}, domain, frame):
        return
    if not {a.pred for a in acts} & macro_level(domain, frame) and _adjacent(steps):
        # none of its steps is one the constraint names, and it relates neighbouring
        # steps only: the macro encoding's neighbours are the base's
        return
    names = ", ".join(dict.fromkeys(str(a) for a in acts))
    raise CompositionError(
        f"macro '{frame.name}': the constraint at {s.location} relates the actions of "
        f"several steps ({names}); inside a macro those steps are one step of the macro "
        "encoding, so it cannot carry it",
        where,
    )


def macro_level(domain: Domain, frame: Frame) -> set[str]:
    """The predicates that the macro's steps make true: their actions, what they register,
    and the auxiliaries derived from those."""
    out = {b.action.name for b in frame.steps}
    out |= {r.head.pred for b in frame.steps for r in b.action.registry if isinstance(r.head, Atom)}
    changed = True
    while changed:
        changed = False
        for st in domain.statements:
            rule = st.rule
            if st.role != Role.AUX or rule is None or not isinstance(rule.head, Atom):
                continue
            if rule.head.pred not in out and {r.name for r in st.reads} & out:
                out.add(rule.head.pred)
                changed = True
    return out


def _adjacent(steps: set[Term | None]) -> bool:
    """The time terms are ``T`` and ``T+1`` (or ``T-1``): two neighbouring steps."""
    base = {t.name for t in steps if isinstance(t, Var)}
    if len(base) != 1:
        return False
    (v,) = base
    for t in steps:
        if isinstance(t, Var):
            continue
        if not (
            isinstance(t, BinOp)
            and t.op in "+-"
            and t.left == Var(v)
            and isinstance(t.right, Num)
            and t.right.value == 1
        ):
            return False
    return True


def _read_as_global(
    s: Statement,
    domain: Domain,
    acts: list[Atom],
    times: set[Term],
    frame: Frame,
    where: SourceLocation,
) -> None:
    """One action of the macro and the state of its step: the reader makes that a local
    constraint of the action; left global, its reading failed somewhere, and the macro
    would lose it."""
    names = {a.pred for a in acts if domain.action(a.pred) is not None}
    own = {b.action.name for b in frame.steps}
    if times and len(acts) == 1 and names & own:
        raise CompositionError(
            f"macro '{frame.name}': the constraint at {s.location} reads {acts[0]} and the "
            "state, but was not read as a condition of the action, so the macro cannot "
            "carry it",
            where,
        )


def check_unread_constraint(
    s: Statement, domain: Domain, frame: Frame, where: SourceLocation
) -> None:
    """A constraint over several time points that macrogen keeps only as written (``S =
    T+1`` with two step variables): when it reads actions or what they register, a macro
    of them may break it where the base does not, so it is refused."""
    acts = [r for r in s.reads if action_level(domain, r.name, r.arity)]
    if acts:
        names = ", ".join(f"{r.name}/{r.arity}" for r in acts)
        raise CompositionError(
            f"macro '{frame.name}': the constraint at {s.location} reads {names} at several "
            "time points that macrogen does not read apart (write them as T and T+1); a "
            "macro's steps are one step of the macro encoding, so it cannot carry it",
            where,
        )


def check_step_count(s: Statement, domain: Domain, frame: Frame, where: SourceLocation) -> None:
    """A bound on the actions of a step counts the macro as one of them (the emitter adds
    it); a count whose step variable is the aggregate's own bounds every step together."""
    assert s.rule is not None
    outside = {v for b in s.rule.body if not isinstance(b, Agg) for v in lit_vars(b)}
    mine = macro_level(domain, frame)
    for b in s.rule.body:
        if not isinstance(b, Agg):
            continue
        for a, _ in cmp_free(b):
            if not a.args or not action_level(domain, a.pred, len(a.args)):
                continue
            if a.pred not in mine:
                continue  # none of the macro's steps counts here: the count is the base's
            step = a.args[-1]
            if isinstance(step, Var) and step.name not in outside:
                raise CompositionError(
                    f"macro '{frame.name}': the aggregate at {s.location} counts the "
                    f"actions of every step ({a}); a macro is one action of the macro "
                    "encoding for several of them, so it cannot carry the bound",
                    where,
                )


def _something_happens(rule: Rule, acts: set[str], domain: Domain, frame: Frame) -> bool:
    """``rule`` reads action-level atoms positively at one step only, and at every other
    step only that an auxiliary which each step of the macro registers does not hold, with
    no argument of its own (``not occ(T-1)``, ``not action(_,T-1)``)."""
    positive: set[Term] = set()
    negative: list[Atom] = []
    for b in rule.body:
        if isinstance(b, Lit) and str(b.atom) in acts:
            if b.sign == POS:
                positive.add(b.atom.args[-1])
            elif b.sign == NOT:
                negative.append(b.atom)
            else:
                return False
        elif not isinstance(b, Lit) and any(str(a) in acts for a, _ in cmp_free(b)):
            return False  # inside an aggregate or a conditional literal
    if len(positive) != 1:
        return False
    others = [a for a in negative if a.args[-1] not in positive]
    counts = Counter(v for b in rule.body for v in lit_vars(b))
    for a in others:
        if any(not _free(t, counts) for t in a.args[:-1]):
            return False
        if not all(_registers(domain, b.action, a.pred, 3) for b in frame.steps):
            return False
    return len(others) == len(negative) and bool(others)


def _free(t: Term, counts: Counter[str]) -> bool:
    """``_`` or a variable that occurs nowhere else in the rule."""
    return isinstance(t, Var) and (t.is_wild or counts[t.name] == 1)


def _registers(domain: Domain, action: ActionSchema, pred: str, depth: int) -> bool:
    """Every occurrence of ``action`` makes some ``pred`` atom true: a registry rule of its
    own without conditions, or an auxiliary of the domain derived from one alone."""
    own = action.registry
    if any(isinstance(r.head, Atom) and r.head.pred == pred and not r.body for r in own):
        return True
    if depth == 0:
        return False
    for s in domain.statements:
        if s.role != Role.AUX or s.rule is None or not isinstance(s.rule.head, Atom):
            continue
        if s.rule.head.pred != pred or len(s.rule.body) != 1:
            continue
        (b,) = s.rule.body
        if isinstance(b, Lit) and b.sign == POS:
            if _registers(domain, action, b.atom.pred, depth - 1):
                return True
    return False
