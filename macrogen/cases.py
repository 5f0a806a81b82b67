"""A generic action over reified terms split into one schema per function symbol.

``{ occurs(A,T) : action(A) } 1.`` with effects under ``A = move(X,Y)`` is read as one
action ``occurs(A)`` whose effects, deletes, constraints and registries are conditioned on the
function symbol of ``A`` (:mod:`macrogen.parse`). Macros name its cases
(``occurs(move(X,Y))``), so ``macrogen parse`` shows one schema per case: ``A`` replaced by the
case's pattern everywhere, the condition ``A = move(..)`` resolved (its variables renamed onto
the pattern's), the parts of the other symbols left out, and the parts that name no symbol
kept in every case. A value of ``A`` of no symbol met does only what every case does.

>>> from macrogen.parse import read_domain_text
>>> d = read_domain_text(
...     "time(0..n). { occurs(A,T) : action(A) } 1 :- time(T), T < n."
...     " holds(on(X,Y),T+1) :- occurs(move(X,Y),T)."
...     " holds(F,T+1) :- holds(F,T), time(T), T < n, not occurs(clear(F),T).")
>>> [str(c.head) for c in cases(d.actions[0])]
['occurs(clear(F))', 'occurs(move(X,Y))']
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from macrogen.model import (
    ActionSchema,
    Atom,
    BodyLit,
    Cmp,
    Effect,
    Fn,
    LocalConstraint,
    Rule,
    Term,
    Var,
)
from macrogen.walk import fresh_name, rule_vars, subst_rule

__all__ = ["Case", "case_symbols", "cases", "shared_parts"]

Symbol = tuple[str, int]


@dataclass(frozen=True)
class Case:
    """One function symbol of the generic parameter: its head (``occurs(move(X,Y))``) and the
    schema with the parameter replaced by the pattern (its parameters: the pattern's variables,
    then the generic action's other parameters)."""

    head: Atom
    schema: ActionSchema


def _pattern(b: BodyLit, param: str) -> Fn | None:
    if isinstance(b, Cmp) and b.op == "=":
        for x, y in ((b.left, b.right), (b.right, b.left)):
            if x == Var(param) and isinstance(y, Fn):
                return y
    return None


def _parts(a: ActionSchema) -> list[Rule]:
    """Every part of ``a`` whose body may name a case, as a rule."""
    out = [Rule(e.atom, e.condition) for e in (*a.add, *a.delete, *a.conditional)]
    for c in a.constraints:
        out.append(Rule(None, c.body))
        out.extend(c.helpers)
    return out + list(a.registry)


def _symbols(a: ActionSchema, param: str) -> dict[Symbol, Fn]:
    found: dict[Symbol, Fn] = {}
    for r in _parts(a):
        for b in r.body:
            p = _pattern(b, param)
            if p is not None:
                found.setdefault((p.name, len(p.args)), p)
    return found


def _canonical(sample: Fn, taken: set[str]) -> Fn:
    """The case's pattern: the first one met when its arguments are distinct variables,
    else fresh variables."""
    args: list[Term] = []
    names: set[str] = set()
    for i, t in enumerate(sample.args):
        if isinstance(t, Var) and not t.is_wild and t.name not in names | taken:
            names.add(t.name)
            args.append(t)
        else:
            new = fresh_name(f"V{i + 1}", taken | names, plain=True)
            names.add(new)
            args.append(Var(new))
    return Fn(sample.name, tuple(args))


def _resolve(r: Rule, param: str, pattern: Fn, fixed: set[str]) -> Rule | None:
    """``r`` in the case ``pattern``: ``None`` when it belongs to another symbol."""
    body = list(r.body)
    mine = [(i, p) for i, b in enumerate(body) if (p := _pattern(b, param)) is not None]
    if any((p.name, len(p.args)) != (pattern.name, len(pattern.args)) for _, p in mine[:1]):
        return None
    if mine:
        i, p = mine[0]
        del body[i]
        sub: dict[str, Term] = {}
        eqs: list[BodyLit] = []
        targets = {str(v) for v in pattern.args}
        local = rule_vars(r) - fixed
        for mine_t, want in zip(p.args, pattern.args, strict=True):
            if isinstance(mine_t, Var) and mine_t.name in local and mine_t.name not in sub:
                sub[mine_t.name] = want
            else:
                eqs.append(Cmp("=", want, mine_t))
        # the rule's own variables named like the pattern's, renamed apart first
        clash = {v: Var(fresh_name(v, rule_vars(r) | targets)) for v in local & targets}
        clash = {v: t for v, t in clash.items() if v not in sub}
        r = subst_rule(Rule(r.head, tuple(body)), clash)
        r = subst_rule(r, sub)
        r = Rule(r.head, (*r.body, *eqs))
    return subst_rule(r, {param: pattern})


def _case(a: ActionSchema, param: str, pattern: Fn) -> Case | None:
    fixed = set(a.params) | {"T"}
    parts = [_resolve(r, param, pattern, fixed) for r in _parts(a)]

    def eff(e: Effect, r: Rule | None) -> list[Effect]:
        if r is None:
            return []
        assert isinstance(r.head, Atom)
        return [replace(e, atom=r.head, condition=r.body)]

    effects = (*a.add, *a.delete, *a.conditional)
    new = [eff(e, parts[i]) for i, e in enumerate(effects)]
    n_add, n_del = len(a.add), len(a.delete)
    k = len(effects)
    constraints = []
    for c in a.constraints:
        body, helpers = parts[k], parts[k + 1 : k + 1 + len(c.helpers)]
        k += 1 + len(c.helpers)
        if body is not None:
            kept = tuple(h for h in helpers if h is not None)
            constraints.append(LocalConstraint(body.body, kept, c.location))
    registry = tuple(r for r in parts[k:] if r is not None)
    choice = subst_rule(Rule(None, (*a.static, *a.pre_other)), {param: pattern})
    others = tuple(p for p in a.params if p != param)
    schema = replace(
        a,
        params=(*(str(v) for v in pattern.args), *others),
        static=choice.body[: len(a.static)],
        pre_other=choice.body[len(a.static) :],
        add=tuple(x for e in new[:n_add] for x in e),
        delete=tuple(x for e in new[n_add : n_add + n_del] for x in e),
        conditional=tuple(x for e in new[n_add + n_del :] for x in e),
        constraints=tuple(constraints),
        registry=registry,
    )
    args = tuple(pattern if p == param else Var(p) for p in a.params)
    return Case(Atom(a.name, args), schema)


def cases(a: ActionSchema) -> list[Case]:
    """The cases of ``a`` by the function symbol of its first parameter that its parts
    compare with function terms (``A = move(X,Y)``); none when no parameter is so compared,
    or when the choice rule itself (or a fluent precondition) names a case."""
    choice = (*a.static, *a.pre_other)
    for param in a.params:
        symbols = _symbols(a, param)
        if not symbols:
            continue
        if any(_pattern(b, param) is not None for b in choice):
            return []
        if any(param in x.vars() for x in (*a.pre, *a.pre_neg)):
            return []  # a precondition on the term itself: shown generic
        taken = set(a.params) - {param}
        out = []
        for sym in sorted(symbols):
            case = _case(a, param, _canonical(symbols[sym], taken))
            if case is not None:
                out.append(case)
        return out
    return []


def case_symbols(a: ActionSchema, param: str) -> list[str]:
    """The function symbols (``move/2``) that the parts of ``a`` name for ``param``; empty
    when ``param`` is no generic parameter."""
    return [f"{name}/{arity}" for name, arity in sorted(_symbols(a, param))]


def shared_parts(a: ActionSchema) -> bool:
    """Whether ``a`` has parts that name no case (every case has them, and so does a value
    of no symbol met)."""
    for param in a.params:
        if _symbols(a, param):
            return any(all(_pattern(b, param) is None for b in r.body) for r in _parts(a))
    return False
