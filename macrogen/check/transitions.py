"""Transition equivalence at the states met: one macro step against its sequence of simple
steps, the macro encoding's simple actions against the base's, and steps of the macro
encoding with several actions where the base has one."""

from __future__ import annotations

from typing import Any

import clingo

from macrogen.check.explain import explain
from macrogen.check.macromaps import MacroMap
from macrogen.check.programs import ANY
from macrogen.check.report import MacroSummary, TransitionCounterexample
from macrogen.check.session import Session
from macrogen.check.solver import Key2, State, Stop, change, facts_of, value

__all__ = ["transitions"]

Pairs = dict[tuple[clingo.Symbol, ...], set[State]]


def _only(table: dict[Key2, set[State]], name: str, unused: tuple[int, ...] = ()) -> Pairs:
    """The successors of ``name`` by its arguments; those at ``unused`` positions projected
    away (every value at once, as the sequence leaves them free)."""
    out: Pairs = {}
    for (n, args), v in table.items():
        if n != name:
            continue
        if unused:
            args = tuple(ANY_SYMBOL if i in unused else a for i, a in enumerate(args))
        out.setdefault(args, set()).update(v)
    return out


ANY_SYMBOL = clingo.Function(ANY)


def transitions(s: Session) -> None:
    """Compare the transitions at every state met and not compared yet."""
    with s.timing("transitions_s"):
        s.c.prepare(state for state in s.origin if state not in s.compared)
        for state in list(s.origin):
            if state not in s.compared:
                s.compared.add(state)
                compare_at(s, state)


def compare_at(s: Session, state: State) -> None:
    c = s.c
    base_single, base_multi = s.base_successors(state)
    mac_single, mac_multi = c.one_step(c.macro, state)
    seqs: dict[Key2, set[State]] = {}
    for n in sorted(c.by_length):
        seqs.update(c.sequences(n, state))
    for m in c.maps:
        summary = s.result.summaries[m.name]
        summary.states += 1
        mine = _only(mac_single, m.name, m.unused)
        _compare(s, state, m.name, mine, _only(seqs, m.name), m, summary)
    for a in c.kept:
        summary = s.result.summaries[a]
        summary.states += 1
        _compare(s, state, a, _only(mac_single, a), _only(base_single, a), None, summary)
    if mac_multi and not base_multi:
        _concurrency(s, state, mac_multi)


def _concurrency(s: Session, state: State, mac_multi: list[Any]) -> None:
    """The macro encoding takes several actions in one step where the base takes one: the
    culprit is the action in every such step (it escapes the count)."""
    macros = {m.name for m in s.c.maps}
    common = set.intersection(*({x.name for x in occ} for occ, _ in mac_multi))
    for occ, succ in mac_multi[:1]:
        names = [str(x) for x in occ]
        ranked = sorted(occ, key=lambda x: (x.name not in common, x.name not in macros))
        first = ranked[0]
        s.difference(
            TransitionCounterexample(
                "concurrency",
                s.c.inst.path,
                first.name,
                tuple(value(x) for x in first.arguments),
                facts_of(state),
                s.origin[state],
                only_macro=(change(state, succ),),
                parted=f"the macro encoding takes {' and '.join(names)} in one step; "
                "the base never takes two actions in one step from this state",
                reachable=s.reachability(state),
            ),
            first.name,
            state,
        )


def _compare(
    s: Session,
    state: State,
    name: str,
    mine: Pairs,
    theirs: Pairs,
    m: MacroMap | None,
    summary: MacroSummary,
) -> None:
    for args in sorted(set(mine) | set(theirs), key=lambda a: [str(x) for x in a]):
        a_set = mine.get(args, set())
        b_set = theirs.get(args, set())
        summary.transitions += len(a_set | b_set)
        if a_set == b_set:
            continue
        summary.differences += 1
        s.count_difference(state)
        quota = "transition" if s.reachability(state) else "transition (not reachable)"
        if s.quota_left(quota, name):
            s.result.counterexamples.append(explain(s, state, name, args, a_set, b_set, m))
        if s.o.fail_fast:
            raise Stop
