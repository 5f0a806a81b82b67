"""Entailment of static conditions, decided by clingo on a canonical database.

``premise ⊨ conclusion`` (for the *fixed* variables, on every instance) holds when the
conclusion is derived from the premise *frozen*: every variable of the premise becomes a
constant of its own (``chk__v("X")``), its static atoms become facts, the encoding's
positive static rules derive what they derive from them, and clingo looks for values of the
conclusion's other variables that make it true (Chandra and Merlin's containment of
conjunctive queries, with the encoding's rules as views). This is sound on every instance:
whatever values an instance gives the premise's variables, the frozen derivation maps onto
that instance's. It is not complete (rules with comparisons, negation or arithmetic are left
out, and comparisons count only when the premise states them), so "not entailed" means "not
shown", and the macro is then reported as not proved, never as different.

Comparisons of the premise are facts (``X != Y`` gives ``chk__neq(x,y)`` both ways, ``X < Y``
gives ``chk__lt(x,y)``); an equality ``X = Y`` of two variables makes them one.
"""

from __future__ import annotations

from collections.abc import Sequence

import clingo

from macrogen.asp.solving import Deadline, Messages, control, ground, models
from macrogen.errors import EncodingSyntaxError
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
    Term,
    Var,
    term_vars,
)

__all__ = ["entails", "static_rules"]

_FLIP = {">": "<", ">=": "<="}
_FACT = {"!=": "neq", "<": "lt", "<=": "le"}


def static_rules(domain: Domain) -> str:
    """The encoding's static rules that a canonical database can use: a head atom and a body
    of positive atoms only."""
    out = []
    for s in domain.statements:
        r = s.rule
        if s.role != "static" or r is None or not isinstance(r.head, Atom):
            continue
        if all(isinstance(b, Lit) and b.sign == POS and not b.atom.neg for b in r.body):
            out.append(str(r))
    return "\n".join(out) + "\n"


def _frozen(t: Term) -> str | None:
    if isinstance(t, Var):
        return None if t.is_wild else f'chk__v("{t.name}")'
    if isinstance(t, Num | Sym | Str):
        return str(t)
    if isinstance(t, Fn):
        args = [_frozen(a) for a in t.args]
        if any(a is None for a in args):
            return None
        inner = ",".join(a for a in args if a is not None)
        return f"{t.name}({inner})" if t.args else t.name
    return None  # arithmetic on frozen constants means nothing


def _open(t: Term, fixed: set[str]) -> str | None:
    """A term of the conclusion: fixed variables frozen, the others clingo variables."""
    if isinstance(t, Var):
        if t.is_wild:
            return "_"
        return f'chk__v("{t.name}")' if t.name in fixed else f"V_{t.name}"
    if isinstance(t, Fn):
        args = [_open(a, fixed) for a in t.args]
        if any(a is None for a in args):
            return None
        inner = ",".join(a for a in args if a is not None)
        return f"{t.name}({inner})" if t.args else t.name
    if not list(term_vars(t)):
        return str(t)  # ground arithmetic: clingo evaluates it
    return _frozen(t)


def _unify(premise: Sequence[BodyLit]) -> dict[str, Term]:
    """Variables that the premise's equalities make one (``X = Y``, ``X = 3``)."""
    sub: dict[str, Term] = {}
    for b in premise:
        if isinstance(b, Cmp) and b.op == "=":
            left, right = (_apply(b.left, sub), _apply(b.right, sub))
            if isinstance(left, Var) and not left.is_wild and left != right:
                sub[left.name] = right
            elif isinstance(right, Var) and not right.is_wild:
                sub[right.name] = left
    return sub


def _apply(t: Term, sub: dict[str, Term]) -> Term:
    for _ in range(len(sub) + 1):
        if isinstance(t, Var) and t.name in sub:
            t = sub[t.name]
    return t


def _subst(b: BodyLit, sub: dict[str, Term]) -> BodyLit:
    if not sub:
        return b
    if isinstance(b, Lit):
        return Lit(
            Atom(b.atom.pred, tuple(_apply(a, sub) for a in b.atom.args), b.atom.neg), b.sign
        )
    if isinstance(b, Cmp):
        return Cmp(b.op, _apply(b.left, sub), _apply(b.right, sub))
    return b


def _premise_facts(premise: Sequence[BodyLit]) -> list[str]:
    facts = []
    for b in premise:
        if isinstance(b, Lit) and b.sign == POS:
            args = [_frozen(a) for a in b.atom.args]
            if any(a is None for a in args):
                continue
            name = f"-{b.atom.pred}" if b.atom.neg else b.atom.pred
            inner = ",".join(a for a in args if a is not None)
            facts.append(f"{name}({inner})." if args else f"{name}.")
        elif isinstance(b, Cmp) and b.op in ("!=", "<", "<=", ">", ">="):
            op = _FLIP.get(b.op, b.op)
            left, right = (b.right, b.left) if b.op in _FLIP else (b.left, b.right)
            x, y = _frozen(left), _frozen(right)
            if x is None or y is None:
                continue
            facts.append(f"chk__{_FACT[op]}({x},{y}).")
            if op != "<=":
                facts.append(f"chk__neq({x},{y}). chk__neq({y},{x}).")
    return facts


def _conclusion_body(
    conclusion: Sequence[BodyLit], premise: Sequence[BodyLit], fixed: set[str]
) -> list[str] | None:
    """The conclusion as a clingo rule body; ``None`` when a literal of it can be shown only
    by being a literal of the premise, and is not."""
    body = []
    for b in conclusion:
        if b in premise:
            continue  # syntactically a premise literal
        if isinstance(b, Lit) and b.sign == POS:
            args = [_open(a, fixed) for a in b.atom.args]
            if any(a is None for a in args):
                return None
            name = f"-{b.atom.pred}" if b.atom.neg else b.atom.pred
            body.append(f"{name}({','.join(a for a in args if a is not None)})" if args else name)
        elif isinstance(b, Cmp):
            x, y = _open(b.left, fixed), _open(b.right, fixed)
            if x is None or y is None:
                return None
            if not list(b.vars()) or b.op == "=":
                body.append(f"{x} {b.op} {y}")  # ground, or equal frozen constants: exact
            else:
                op = _FLIP.get(b.op, b.op)
                if op not in _FACT:
                    return None
                x, y = (y, x) if b.op in _FLIP else (x, y)
                body.append(f"chk__{_FACT[op]}({x},{y})")
        else:
            return None  # negation and aggregates: only as a literal of the premise
    return body


def entails(
    premise: Sequence[BodyLit], conclusion: Sequence[BodyLit], fixed: set[str], rules: str
) -> bool:
    """Whether ``premise`` implies ``conclusion`` on every instance, for every value of the
    ``fixed`` variables (the other variables of each side are existential)."""
    sub = _unify(premise)
    premise = [_subst(b, sub) for b in premise]
    conclusion = [_subst(b, sub) for b in conclusion]
    fixed = {v for v in fixed if v not in sub} | {v for t in sub.values() for v in term_vars(t)}
    body = _conclusion_body(conclusion, premise, fixed)
    if body is None:
        return False
    if not body:
        return True
    program = (
        rules
        + "\n".join(_premise_facts(premise))
        + f"\nchk__ok :- {', '.join(body)}.\n#show chk__ok/0.\n"
    )
    messages = Messages()
    deadline = Deadline(None)  # a program of a few rules and facts, solved at once
    ctl = control(["--models=1"], messages)
    try:
        ctl.add("base", [], program)
        ground(ctl, [("base", [])], deadline, messages)
    except (RuntimeError, EncodingSyntaxError):
        return False  # a premise clingo cannot ground proves nothing
    found = models(ctl, deadline)
    return bool(found) and clingo.Function("chk__ok") in found[0]
