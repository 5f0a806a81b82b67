"""Where the states of an instance's check come from besides the initial states and the
plans: a breadth-first walk through the base encoding, and perturbed states."""

from __future__ import annotations

import random
from pathlib import Path

import clingo

from macrogen.check.session import Session
from macrogen.check.solver import Key2, State, state_key

__all__ = ["explore", "perturb"]


def _key_order(k: Key2) -> tuple[str, list[str]]:
    return (k[0], [str(a) for a in k[1]])


def explore(s: Session, initial: list[State]) -> None:
    """The breadth-first walk through the base encoding, ``depth`` steps from the initial
    states, at most ``max_states`` states besides them."""
    with s.timing("explore_s"):
        seen = set(initial)
        frontier = list(initial)
        count = 0
        for d in range(1, s.o.depth + 1):
            nxt: list[State] = []
            s.c.prepare(frontier, only="base")
            for state in frontier:
                if count >= s.o.max_states:
                    break
                single, _ = s.base_successors(state)
                for args in sorted(single, key=_key_order):
                    for s2 in sorted(single[args], key=state_key):
                        if s2 in seen or count >= s.o.max_states:
                            continue
                        seen.add(s2)
                        nxt.append(s2)
                        count += 1
                        s.add_state(s2, f"breadth-first walk, depth {d}")
            frontier = nxt
        s.result.states["bfs"] = count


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
        if s.add_state(frozenset(new), f"perturbed ({what}) from: {s.origin[state]}"):
            made += 1
    s.result.states["perturbed"] = made
