"""Counterexamples in words: where a macro's sequence parts from the macro, and which fluent
preconditions of a simple step fail."""

from __future__ import annotations

from collections.abc import Sequence

import clingo

from macrogen.check.macromaps import MacroMap, call
from macrogen.check.report import TransitionCounterexample
from macrogen.check.session import Session
from macrogen.check.solver import (
    State,
    change,
    facts_of,
    ground_atom,
    state_key,
    symbol_of_text,
    value,
)

__all__ = ["explain", "why_not"]


def explain(
    s: Session,
    state: State,
    name: str,
    args: tuple[clingo.Symbol, ...],
    mine: set[State],
    theirs: set[State],
    m: MacroMap | None,
) -> TransitionCounterexample:
    """The counterexample of a macro (``m``) or kept action (``m`` is None) at ``state``:
    ``mine`` are the macro encoding's successors, ``theirs`` the sequence's or the base's."""
    only_m = sorted(mine - theirs, key=state_key)
    only_s = sorted(theirs - mine, key=state_key)
    if m is None:
        # a simple action that the macro encoding keeps, compared with the base's
        if not theirs:
            parted = f"the base's {name} does not apply with these arguments"
        elif not mine:
            parted = f"the macro encoding's {name} does not apply with these arguments"
        else:
            parted = "both apply with these arguments and reach different states"
        step: int | None = 1
    else:
        parted, step = _part(s, state, m, args, mine, theirs)
    return TransitionCounterexample(
        "transition",
        s.c.inst.path,
        name if m is not None else f"{name} (kept action)",
        tuple(value(a) for a in args),
        facts_of(state),
        s.origin[state],
        tuple(change(state, x) for x in only_m),
        tuple(change(state, x) for x in only_s),
        parted,
        step,
        s.reachability(state),
    )


def _part(
    s: Session,
    state: State,
    m: MacroMap,
    args: tuple[clingo.Symbol, ...],
    mine: set[State],
    theirs: set[State],
) -> tuple[str, int | None]:
    """Where the sequence parts from the macro, in words, and the step (1-based)."""
    steps = m.expand(args)
    shown = [call(a, vs) for a, vs in steps]
    if not mine:
        return (
            f"the sequence applies ({' ; '.join(shown)}), the macro does not apply with "
            "these arguments",
            None,
        )
    if not theirs:
        return _first_failing_step(s, state, steps, shown)
    # both apply with these arguments: which step made the states differ
    runs = s.c.run(s.c.base, steps, state=state, limit=0)
    diff_atoms: set[clingo.Symbol] = set()
    for x in mine:
        for y in theirs:
            diff_atoms |= x ^ y
    if not runs:
        return ("both apply with these arguments and reach different states", None)
    traj = runs[0]
    last: dict[clingo.Symbol, int] = {}
    for atom in diff_atoms:
        for k in range(1, len(traj)):
            if (atom in traj[k]) != (atom in traj[k - 1]):
                last[atom] = k
    if not last:
        listing = ", ".join(str(a) for a in sorted(diff_atoms, key=str))
        return (f"the macro changes {listing}, which no step of the sequence changes", None)
    k = min(last.values())
    atoms = ", ".join(str(a) for a, v in sorted(last.items(), key=lambda x: str(x[0])) if v == k)
    return (
        f"the states part at step {k}, {shown[k - 1]}: it sets {atoms} as the macro does not",
        k,
    )


def _first_failing_step(
    s: Session, state: State, steps: list[tuple[str, list[str]]], shown: list[str]
) -> tuple[str, int | None]:
    """The macro applies, its sequence does not: the first step that does not apply."""
    prev = [state]
    for k in range(1, len(steps) + 1):
        runs = s.c.run(s.c.base, steps[:k], state=state, limit=0)
        if not runs:
            reason = why_not(s, steps[k - 1], prev)
            return (
                f"step {k} of the sequence, {shown[k - 1]}, does not apply"
                + (f" after {' ; '.join(shown[: k - 1])}" if k > 1 else "")
                + (f": {reason}" if reason else ""),
                k,
            )
        prev = [r[-1] for r in runs]
    return ("the sequence applies but reaches no state", None)


def why_not(s: Session, step: tuple[str, Sequence[str]], before: list[State]) -> str:
    """The fluent preconditions of a simple step (its arguments as clingo text) that fail
    in the state before it."""
    schema = s.schemas.get(step[0])
    if schema is None or len(before) != 1:
        return ""
    state = before[0]
    binding = {p: v for p, v in zip(schema.params, map(symbol_of_text, step[1]), strict=False) if v}
    failed = []
    checks = [(a, True) for a in schema.pre] + [(a, False) for a in schema.pre_neg]
    for atom, positive in checks:
        sym = ground_atom(atom, binding)
        if sym is None:
            continue
        held = sym in state
        if positive and not held:
            failed.append(f"{sym} does not hold")
        elif not positive and held:
            failed.append(f"{sym} holds")
    if not failed:
        return (
            "its fluent preconditions hold: a static condition, a constraint or "
            "contradicting effects (f and -f) forbid it"
        )
    return "; ".join(failed)
