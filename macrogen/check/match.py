"""Literals equal up to a renaming of variables.

Two sets of literals of one *scope* (the body of one rule: a choice rule, an effect rule, a
constraint) are compared with the scope's *fixed* variables (the macro's parameters and the
time ``T``) kept and its other variables renamed: :func:`match_scope` finds the renaming of
the first side's local variables onto the second's that matches the most literals, *hard*
ones first (fluents, comparisons), *soft* ones (static atoms, whose difference may still be
an entailment) next.

>>> from macrogen.model import Atom, Lit, Var
>>> a = [("pre", Lit(Atom("on", (Var("B"), Var("X")))))]
>>> b = [("pre", Lit(Atom("on", (Var("B"), Var("Y")))))]
>>> match_scope(a, b, frozenset({"B"})).sigma
{'X': 'Y'}
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from macrogen.model import BodyLit, Rule, Term, Var, map_rule, map_terms, term_vars

__all__ = ["Item", "ScopeMatch", "lit_vars", "match_scope", "rename_lit", "skeleton"]

Item = tuple[str, BodyLit]  # a tag (what the literal is: pre, static, head, ...) and the literal

_ANY = Var("?")
_BUDGET = 20000  # search nodes per scope; beyond it the best renaming found so far is kept


def _walk(lit: BodyLit, f: Callable[[Term], Term]) -> BodyLit:
    (out,) = map_rule(Rule(None, (lit,)), f).body
    return out


def lit_vars(lit: BodyLit) -> list[str]:
    """The variables of ``lit`` in the order of a fixed walk, repeats kept."""
    found: list[str] = []

    def record(t: Term) -> Term:
        found.extend(term_vars(t))
        return t

    _walk(lit, record)
    return found


def rename_lit(lit: BodyLit, sub: dict[str, str]) -> BodyLit:
    """``lit`` with its variables renamed by ``sub`` (others kept)."""

    def one(t: Term) -> Term | None:
        return Var(sub[t.name]) if isinstance(t, Var) and t.name in sub else None

    return _walk(lit, lambda t: map_terms(t, one))


def skeleton(lit: BodyLit) -> str:
    """``lit`` printed with every variable as ``?`` (wildcards stay ``_``)."""

    def one(t: Term) -> Term | None:
        return _ANY if isinstance(t, Var) and not t.is_wild else None

    return str(_walk(lit, lambda t: map_terms(t, one)))


@dataclass
class ScopeMatch:
    """The renaming found (``sigma``: first side's local variable -> second's), the pairs of
    matched items and the items left over on each side (indices)."""

    sigma: dict[str, str] = field(default_factory=dict)
    pairs: list[tuple[int, int]] = field(default_factory=list)
    only_mine: list[int] = field(default_factory=list)
    only_theirs: list[int] = field(default_factory=list)


@dataclass
class _Search:
    mine: Sequence[Item]
    theirs: Sequence[Item]
    fixed: frozenset[str]
    soft: Callable[[str], bool]
    vars_m: list[list[str]]
    vars_t: list[list[str]]
    cands: list[list[int]]
    order: list[int]
    nodes: int = 0
    best: tuple[int, int] = (-1, -1)
    best_pairs: list[tuple[int, int]] = field(default_factory=list)
    best_sigma: dict[str, str] = field(default_factory=dict)

    def extend(
        self, i: int, j: int, sigma: dict[str, str], inv: dict[str, str]
    ) -> tuple[dict[str, str], dict[str, str]] | None:
        sigma, inv = dict(sigma), dict(inv)
        for a, b in zip(self.vars_m[i], self.vars_t[j], strict=True):
            if a in self.fixed or b in self.fixed:
                if a != b:
                    return None
                continue
            if sigma.get(a, b) != b or inv.get(b, a) != a:
                return None
            sigma[a], inv[b] = b, a
        return sigma, inv

    def score(self, i: int) -> tuple[int, int]:
        return (0, 1) if self.soft(self.mine[i][0]) else (1, 0)

    def run(
        self,
        k: int,
        sigma: dict[str, str],
        inv: dict[str, str],
        used: set[int],
        pairs: list[tuple[int, int]],
        got: tuple[int, int],
    ) -> None:
        self.nodes += 1
        if got > self.best:
            self.best, self.best_pairs, self.best_sigma = got, list(pairs), dict(sigma)
        if k == len(self.order) or self.nodes > _BUDGET:
            return
        rest = [self.score(i) for i in self.order[k:]]
        bound = (got[0] + sum(r[0] for r in rest), got[1] + sum(r[1] for r in rest))
        if bound <= self.best:
            return
        i = self.order[k]
        gain = self.score(i)
        for j in self.cands[i]:
            if j in used:
                continue
            ext = self.extend(i, j, sigma, inv)
            if ext is None:
                continue
            pairs.append((i, j))
            used.add(j)
            self.run(k + 1, ext[0], ext[1], used, pairs, (got[0] + gain[0], got[1] + gain[1]))
            used.discard(j)
            pairs.pop()
        self.run(k + 1, sigma, inv, used, pairs, got)


def match_scope(
    mine: Sequence[Item],
    theirs: Sequence[Item],
    fixed: frozenset[str],
    soft: Callable[[str], bool] = lambda _tag: False,
) -> ScopeMatch:
    """The renaming of ``mine``'s local variables (those not in ``fixed``) onto ``theirs``'
    under which the most items are equal (same tag, same literal); one local variable of
    each side is renamed to one of the other at most."""
    sk_m = [(tag, skeleton(lit)) for tag, lit in mine]
    sk_t = [(tag, skeleton(lit)) for tag, lit in theirs]
    cands = [[j for j, t in enumerate(sk_t) if t == m] for m in sk_m]
    search = _Search(
        mine,
        theirs,
        fixed,
        soft,
        [lit_vars(lit) for _, lit in mine],
        [lit_vars(lit) for _, lit in theirs],
        cands,
        sorted(range(len(mine)), key=lambda i: (soft(mine[i][0]), len(cands[i]))),
    )
    search.run(0, {}, {}, set(), [], (0, 0))
    pairs = sorted(search.best_pairs)
    matched_m = {i for i, _ in pairs}
    matched_t = {j for _, j in pairs}
    return ScopeMatch(
        search.best_sigma,
        pairs,
        [i for i in range(len(mine)) if i not in matched_m],
        [j for j in range(len(theirs)) if j not in matched_t],
    )
