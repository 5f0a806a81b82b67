"""Where the states of an instance's check come from besides the initial states and the
plans: a breadth-first walk through the base encoding (reachable states), perturbed states
and states targeted at the literals that the symbolic check finds different (states not
known to be reachable)."""

from __future__ import annotations

import random
from collections.abc import Iterator
from pathlib import Path

import clingo

from macrogen.check.proof import Difference
from macrogen.check.session import Session
from macrogen.check.solver import Key2, State, state_key
from macrogen.model import Atom, Num, Str, Sym

__all__ = ["explore", "perturb", "target"]


def _key_order(k: Key2) -> tuple[str, list[str]]:
    return (k[0], [str(a) for a in k[1]])


def explore(s: Session, initial: list[State]) -> None:
    """The breadth-first walk through the base encoding, ``depth`` steps from the initial
    states (no bound when ``depth`` is None), at most ``max_states`` states besides them.
    When no state is new before either bound, the walk met every reachable state
    (``s.closed``)."""
    with s.timing("explore_s"):
        seen = set(initial)
        frontier = list(initial)
        count, d, truncated = 0, 0, False
        while frontier and (s.o.depth is None or d < s.o.depth) and not truncated:
            d += 1
            nxt: list[State] = []
            s.c.prepare(frontier, only="base")
            for state in frontier:
                if count >= s.o.max_states:
                    truncated = True
                    break
                single, _ = s.base_successors(state)
                for args in sorted(single, key=_key_order):
                    for s2 in sorted(single[args], key=state_key):
                        if s2 in seen:
                            continue
                        if count >= s.o.max_states:
                            truncated = True
                            continue
                        seen.add(s2)
                        nxt.append(s2)
                        count += 1
                        s.add_state(s2, f"breadth-first walk, depth {d}")
            frontier = nxt
        s.result.states["bfs"] = count
        s.closed = bool(initial) and not frontier and not truncated
        s.walked = seen
        stop = "closed" if s.closed else "budget" if truncated else "depth"
        # no initial state (none could be computed): nothing was walked, nothing is closed
        s.result.coverage.stopped = stop if initial else "no-initial"


def perturb(s: Session) -> None:
    """``perturb`` states one fluent atom away from the explored ones, drawn with a seed
    made from the instance's name: an atom removed, an atom of another explored state
    added, or an atom added whose one argument is replaced by another value met. The
    fluent is drawn first (uniformly), then the atom, so that rare fluents are perturbed
    as often as frequent ones."""
    m = s.o.perturb
    explored = list(s.origin)
    if m <= 0 or not explored:
        s.result.states["perturbed"] = 0
        return
    universe: dict[str, list[clingo.Symbol]] = {}
    for atom in sorted(set().union(*explored), key=str):
        universe.setdefault(atom.name, []).append(atom)
    pool = sorted({v for atoms in universe.values() for a in atoms for v in a.arguments}, key=str)
    preds = sorted(universe)
    rng = random.Random(f"{Path(s.c.inst.path).name}:{m}")
    made = 0
    for _ in range(m * 20):
        if made >= m:
            break
        state = rng.choice(explored)
        kind = rng.choice(("remove", "add", "replace", "replace"))
        pred = rng.choice(preds)
        if kind == "remove":
            held = sorted((a for a in state if a.name == pred), key=str)
            if not held:
                continue
            atom = rng.choice(held)
            new, what = state - {atom}, f"without {atom}"
        else:
            atom = rng.choice(universe[pred])
            if kind == "replace" and atom.arguments:
                args = list(atom.arguments)
                i = rng.randrange(len(args))
                args[i] = rng.choice(pool)
                atom = clingo.Function(atom.name, args, atom.positive)
            if atom in state:
                continue
            new, what = state | {atom}, f"with {atom}"
        if s.add_state(frozenset(new), f"perturbed ({what}) from: {s.origin[state]}", False):
            made += 1
    s.result.states["perturbed"] = made


def _fits(atom: clingo.Symbol, pattern: Atom) -> bool:
    """``atom`` is an instance of ``pattern`` as far as its constants go."""
    if atom.name != pattern.pred or len(atom.arguments) != len(pattern.args):
        return False
    if atom.positive == pattern.neg:
        return False
    for value, term in zip(atom.arguments, pattern.args, strict=True):
        if isinstance(term, Num | Sym | Str) and str(value) != str(term):
            return False
    return True


def _variants(
    state: State, d: Difference, universe: list[clingo.Symbol]
) -> Iterator[tuple[State, str]]:
    """States one atom away from ``state`` where the literal of ``d`` may differ: an atom of
    its fluent removed (``d.want`` absent) or added (present)."""
    assert d.fluent is not None
    if d.want == "absent":
        for atom in sorted(state, key=str):
            if _fits(atom, d.fluent):
                yield state - {atom}, f"without {atom}"
    else:
        for atom in universe:
            if atom not in state and _fits(atom, d.fluent):
                yield state | {atom}, f"with {atom}"


def target(s: Session) -> None:
    """Up to ``targets`` states per literal that the symbolic check finds different, made
    from the states met (reachable ones first) so that the literal's fluent differs: a
    state where the macro and its sequence may part, reachable or not."""
    made = 0
    known = list(s.origin)
    universe: dict[str, list[clingo.Symbol]] = {}
    for atom in sorted(set().union(*known), key=str) if known else ():
        universe.setdefault(atom.name, []).append(atom)
    for d in s.c.setup.targets if s.o.targets > 0 else ():
        assert d.fluent is not None
        here = 0
        for state in known:
            for new, what in _variants(state, d, universe.get(d.fluent.pred, [])):
                if here >= s.o.targets:
                    break
                origin = f"targeted at '{d.literal}' ({what}) from: {s.origin[state]}"
                if s.add_state(new, origin, False):
                    here += 1
            if here >= s.o.targets:
                break
        made += here
    s.result.states["targeted"] = made
