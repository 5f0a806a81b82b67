"""Inertia both ways: the frame rule of a strongly negated fluent.

::

    holds(F,T+1)  :- holds(F,T),  not -holds(F,T+1), time(T), T < n.   % f's frame rule
    -holds(F,T+1) :- -holds(F,T), not holds(F,T+1),  time(T), T < n.   % -f's, read here

macrogen reads ``-f`` as the deletes of ``f`` (:mod:`.deletes`). The second rule carries
``-f`` over too; it is idle, and kept as written (role ``unused``), when ``-f`` is read
nowhere but in the exceptions ``not -f(X,T+1)`` of ``f``'s frame rules, each beside the
frame's own ``f(X,T)``. Why: such an exception matters only where ``f(X,T)`` holds, and there
the rule does not fire (its ``-f(X,T)`` and ``f(X,T)`` together make no answer set); where it
fires, ``not f(X,T+1)`` holds, so it makes no answer set inconsistent either. The answer
sets with it and without it are the same on everything but the ``-f`` it adds.

A program that reads ``-f`` anywhere else (a precondition ``-holds(on(B,X),T)``, a goal) is
refused at the reading rule: there ``-f`` is a state of its own, which macrogen does not
compose.
"""

from __future__ import annotations

from macrogen.model import NOT, POS, Atom, Lit, Rule
from macrogen.parse.reading import Reading
from macrogen.walk import atoms_of

__all__ = ["carries_itself", "why_not_idle"]


def carries_itself(rd: Reading, rule: Rule, head: Atom) -> bool:
    """``-f(X,T+1) :- -f(X,T), ...``: the classical negation of a fluent made inertial."""
    return head.neg and any(
        isinstance(b, Lit) and b.sign == POS and _same(rd, b.atom, head, neg=True, offset=0)
        for b in rule.body
    )


def why_not_idle(rd: Reading, rule: Rule, head: Atom) -> str | None:
    """Why the frame rule ``rule`` of ``-f`` is not idle (module doc), or None when it is."""
    if not any(
        isinstance(b, Lit) and b.sign == NOT and _same(rd, b.atom, head, neg=False, offset=1)
        for b in rule.body
    ):
        return f"it does not stop where {head.pred}(..) holds at the next step ('not {head}')"
    for other in rd.rules:
        if other.rule is rule:
            continue
        for a, in_head in atoms_of(other.rule):
            if in_head or not a.neg or a.pred != head.pred or len(a.args) != len(head.args):
                continue
            if not _an_exception_of_a_frame(rd, other.rule, a):
                return f"the rule at {other.location} reads -{a.pred}(..)"
    return None


def _an_exception_of_a_frame(rd: Reading, rule: Rule, neg: Atom) -> bool:
    """``neg`` stands in ``rule`` as ``not -f(X,T+1)`` beside ``f(X,T)``, for its head
    ``f(X,T+1)``: the exception of a frame rule."""
    h = rule.head
    if not isinstance(h, Atom) or h.neg or h.pred != neg.pred or rd.offset(h) != 1:
        return False
    top = [b for b in rule.body if isinstance(b, Lit) and b.atom == neg]
    kept = any(
        isinstance(b, Lit) and b.sign == POS and _same(rd, b.atom, h, neg=False, offset=0)
        for b in rule.body
    )
    return kept and len(top) == 1 and top[0].sign == NOT and _same(rd, neg, h, True, 1)


def _same(rd: Reading, a: Atom, like: Atom, neg: bool, offset: int) -> bool:
    """``a`` is ``like``'s fluent (strongly negated when ``neg``) with the same arguments but
    time, at ``offset`` of the rule's step."""
    return (
        a.neg == neg
        and a.pred == like.pred
        and len(a.args) == len(like.args)
        and rd.offset(a) == offset
        and rd.untime(a).args == rd.untime(like).args
    )
