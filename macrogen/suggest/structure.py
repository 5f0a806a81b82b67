"""Candidates from the encoding alone: chains of the dependency graph, and the causal links
of a composed chain.

In: the :class:`~macrogen.model.Domain` (its dependency graph, :mod:`macrogen.graph`) and the
longest chain. Out: :func:`structure_candidates`, a
:class:`~macrogen.suggest.candidates.Candidate` per sequence of 2..K actions that the graph
connects; and :func:`linked`, the composed candidates whose steps, once bound, are connected
by causal links (set as their ``links``) with no step undone by the next, the others dropped
with the reason.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from macrogen.graph import dependency_graph
from macrogen.model import WILD, ActionSchema, Atom, Domain, Effect, Term, Var
from macrogen.suggest.candidates import TEMP, Candidate, Link, temp_spec
from macrogen.suggest.partition import UnionFind, classes
from macrogen.suggest.results import Dropped
from macrogen.walk import subst_term

__all__ = ["linked", "structure_candidates"]


@dataclass(frozen=True)
class _BoundStep:
    """One step of a composed macro: its atoms with the macro's arguments, and the step's own
    variables renamed apart from the other steps'."""

    action: str
    pre: tuple[Atom, ...]
    pre_neg: tuple[Atom, ...]
    add: tuple[Atom, ...]
    delete: tuple[Atom, ...]


def _bind_step(action: ActionSchema, args: Sequence[Term], index: int) -> _BoundStep:
    sub: dict[str, Term] = dict(zip(action.params, args, strict=True))

    def local(a: Atom) -> Atom:
        inner: dict[str, Term] = {v: Var(f"{v}_s{index}") for v in a.vars() if v not in sub}
        both = {**sub, **inner}
        return a.with_args(subst_term(t, both) for t in a.args)

    def plain(effects: Iterable[Effect]) -> tuple[Atom, ...]:
        return tuple(local(e.atom) for e in effects if not e.condition)

    return _BoundStep(
        action.name,
        tuple(local(a) for a in action.pre),
        tuple(local(a) for a in action.pre_neg),
        plain(action.add),
        plain(action.delete),
    )


def _covers(general: Atom, atom: Atom) -> bool:
    """``general`` is certainly ``atom`` (or stands for it with wildcards)."""
    if (general.pred, len(general.args), general.neg) != (atom.pred, len(atom.args), atom.neg):
        return False
    return all(x == y or WILD in (x, y) for x, y in zip(general.args, atom.args, strict=True))


def _causal_links(steps: Sequence[_BoundStep]) -> list[Link]:
    """(earlier, later, text): a precondition of a later step that an earlier one achieves
    (adds it, or deletes what it needs absent) and no step in between undoes."""
    links: list[Link] = []
    for k, step in enumerate(steps):
        for p in step.pre:
            for j in range(k - 1, -1, -1):
                if p in steps[j].add:
                    links.append((j, k, f"{steps[j].action} adds {p} for {step.action}"))
                    break
                if any(_covers(d, p) for d in steps[j].delete):
                    break
        for p in step.pre_neg:
            for j in range(k - 1, -1, -1):
                if p in steps[j].add:
                    break
                if any(_covers(d, p) for d in steps[j].delete):
                    text = f"{steps[j].action} deletes {p} for {step.action}"
                    links.append((j, k, text))
                    break
    return links


def _undoes(first: _BoundStep, second: _BoundStep) -> bool:
    """``second`` restores the state before ``first``: it adds back every precondition that
    ``first`` deletes and deletes every atom ``first`` adds."""
    consumed = [p for p in first.pre if any(_covers(d, p) for d in first.delete)]
    if not consumed and not first.add:
        return False
    return all(p in second.add for p in consumed) and all(
        any(_covers(d, a) for d in second.delete) for a in first.add
    )


def _connected(n: int, links: Iterable[Link]) -> bool:
    uf = UnionFind()
    for j, k, _ in links:
        uf.union(j, k)
    return classes(uf, range(n)) == 1


def _graph_chains(domain: Domain, max_length: int) -> list[tuple[str, ...]]:
    """Sequences of 2..max_length actions whose steps the dependency graph connects: joined
    into one by the pairs of steps where the earlier one adds what the later one needs."""
    graph = dependency_graph(domain)
    names = [a.name for a in domain.actions]

    def achieves(a: str, b: str) -> bool:
        return graph.has_edge(a, b) and bool(graph.edges[a, b].get("achieves"))

    out: list[tuple[str, ...]] = []

    def components(seq: list[str]) -> int:
        uf = UnionFind()
        for j, k in itertools.combinations(range(len(seq)), 2):
            if achieves(seq[j], seq[k]):
                uf.union(j, k)
        return classes(uf, range(len(seq)))

    def extend(seq: list[str]) -> None:
        if len(seq) >= 2 and components(seq) == 1:
            out.append(tuple(seq))
        if len(seq) == max_length:
            return
        for n in names:
            nxt = [*seq, n]
            # each step left to add can join at most one component to the rest
            if components(nxt) - 1 <= max_length - len(nxt):
                extend(nxt)

    extend([])
    return out


def structure_candidates(domain: Domain, max_length: int) -> list[Candidate]:
    out: list[Candidate] = []
    for actions in _graph_chains(domain, max_length):
        text = f"macro {TEMP}{len(out)} = {' ; '.join(actions)}."
        out.append(Candidate(actions, temp_spec(text), text))
    return out


def linked(domain: Domain, candidates: list[Candidate], dropped: list[Dropped]) -> list[Candidate]:
    """The composed candidates whose bound steps are connected by causal links, none undoing
    what the one before it did."""
    kept: list[Candidate] = []
    for c in candidates:
        assert c.comp is not None
        bound = []
        for i, s in enumerate(c.comp.macro.steps, start=1):
            action = domain.action(s.action)
            assert action is not None
            bound.append(_bind_step(action, s.args, i))
        undo = next(((a, b) for a, b in itertools.pairwise(bound) if _undoes(a, b)), None)
        if undo is not None:
            reason = f"{undo[1].action} undoes {undo[0].action} (it restores what that changes)"
            dropped.append(Dropped(c.actions, c.shown, reason))
            continue
        links = _causal_links(bound)
        if not _connected(len(bound), links):
            reason = "after binding, its steps are not all connected by causal links"
            dropped.append(Dropped(c.actions, c.shown, reason))
            continue
        c.links = links
        kept.append(c)
    return kept
