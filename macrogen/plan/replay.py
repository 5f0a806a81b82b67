"""Every plan is replayed on the encoding as written before it is reported.

The planner solves macrogen's internal form of an encoding; the replay solves the user's own
program (its files, its horizon constant or its incremental parts, its own spelling of the
actions) with exactly the plan's actions and no others. That it has an answer set shows that
the plan is one of the encoding's, the goal included, whatever the dialects did. A macro
plan's expansion into simple actions is replayed too, when the encoding has them.
"""

from __future__ import annotations

from collections.abc import Sequence

import clingo

from macrogen.asp.solving import Deadline, Messages, control, ground, solve, term_of
from macrogen.errors import PlanError, SourceLocation
from macrogen.incremental import QUERY
from macrogen.model import Atom, Num
from macrogen.plan.program import Program
from macrogen.plan.result import PlanStep, Value

__all__ = ["replay", "replay_expansion"]

_P = "macrogen_replay__"  # the names of the rules the replay adds
_GRACE = 30.0  # seconds a replay may take beyond the planner's deadline


def replay(
    program: Program,
    atoms: Sequence[tuple[str, tuple[clingo.Symbol, ...], int]],
    horizon: int,
    constants: Sequence[str] = (),
) -> None:
    """Raise :class:`PlanError` unless the user's program at ``horizon`` (steps, internal
    count) has an answer set with exactly the actions ``(name, args, step)``; ``constants``
    are the planner's ``-c`` options."""
    back = program.back()
    planned = []
    for name, args, step in atoms:
        internal = Atom(name, (*map(term_of, args), Num(step)))
        planned.append(str(back.atom(internal)))
    outcome = _solve(program, planned, horizon, constants)
    if outcome != "sat":
        why = "has no answer set" if outcome == "unsat" else "could not be decided in time"
        raise PlanError(
            f"the plan of {horizon} steps found on macrogen's reading of the encoding does "
            f"not replay on the encoding as written: with exactly its actions the program "
            f"{why} (the dialects read: {program.convention}); this is a defect of macrogen's "
            "reading, please report it",
            SourceLocation(program.encoding_files[0]) if program.encoding_files else None,
        )


def replay_expansion(
    program: Program, steps: Sequence[PlanStep], constants: Sequence[str] = ()
) -> bool:
    """Replay a macro plan's expansion into simple actions on the same encoding: a macro's
    simple actions one per step, the simple actions of a step together (where the encoding
    lets several share a step). False when the encoding has no choice rules for the simple
    actions (macros only): nothing to replay on."""
    simple = {n for n, _ in program.actions if n not in program.macros}
    expanded: list[tuple[str, tuple[clingo.Symbol, ...], int]] = []
    t = 0
    by_step: dict[int, list[PlanStep]] = {}
    for step in steps:
        by_step.setdefault(step.step, []).append(step)
    for k in sorted(by_step):
        together = False
        for step in by_step[k]:
            if step.expands_to is None:
                if step.action not in simple:
                    return False
                expanded.append((step.action, tuple(_symbol(a) for a in step.args), t))
                together = True
                continue
            for action, args in step.expands_to:
                if action not in simple:
                    return False
                expanded.append((action, tuple(_symbol(a) for a in args), t))
                t += 1
        t += together
    replay(program, expanded, t, constants)
    return True


def _solve(program: Program, planned: list[str], horizon: int, constants: Sequence[str]) -> str:
    deadline = Deadline(_GRACE)
    messages = Messages()
    conv = program.convention
    ms = conv.multishot
    options = ["--warn=none", *constants]
    user_h = horizon - conv.horizon_offset
    if ms is None and conv.time_facts is None:
        options += ["-c", f"{program.horizon}={user_h}"]
    ctl = control(options, messages)
    if conv.time_facts is not None:
        ctl.add("base", [], _with_time_facts(program, user_h))
    else:
        for f in program.original.given:
            ctl.load(f)
    parts: list[tuple[str, list[clingo.Symbol]]] = [("base", [])]
    if ms is not None:
        if not ms.query_declared:
            ctl.add(
                "check", [ms.check_param or "t"], f"#external {QUERY}({ms.check_param or 't'})."
            )
        parts += [("step", [clingo.Number(k)]) for k in range(1, horizon + 1)]
        parts += [("check", [clingo.Number(k)]) for k in range(0, horizon + 1)]
    ground(ctl, parts, deadline, messages)
    if ms is not None:
        ctl.assign_external(clingo.Function(QUERY, [clingo.Number(horizon)]), True)
    ctl.add(_P + "part", [], _fixing_rules(program, planned))
    ground(ctl, [(_P + "part", [])], deadline, messages)
    return solve(ctl, deadline).status


def _fixing_rules(program: Program, planned: list[str]) -> str:
    """Exactly the planned actions: each one holds, no other atom of an action does."""
    lines = [f"{_P}plan({a})." for a in planned]
    lines.append(f":- {_P}plan(A), not {_P}did(A).")
    for name, arity in sorted(program.actions):
        xs = ",".join(f"X{i}" for i in range(arity))
        lines.append(f"{_P}did({name}({xs})) :- {name}({xs}).")
        lines.append(f":- {name}({xs}), not {_P}plan({name}({xs})).")
    return "\n".join(lines) + "\n"


def _with_time_facts(program: Program, steps: int) -> str:
    """The user's program, its time-step facts replaced by those of ``steps`` steps."""
    facts = program.convention.time_facts
    assert facts is not None
    out = []
    for s in program.parsed.statements:
        if s.kind in ("program", "dropped") or (s.kind == "const" and s.name == facts.horizon):
            continue
        if str(s.location) == facts.locations[0] and s.rule is not None:
            out.append(f"{facts.pred}({facts.lo}..{steps}).")
        else:
            out.append(s.text)
    return "\n".join(out) + "\n"


def _symbol(v: Value) -> clingo.Symbol:
    if isinstance(v, int):
        return clingo.Number(v)
    try:
        return clingo.parse_term(v)
    except RuntimeError:
        return clingo.String(v)
