"""The plan level of one instance: optimal plans of both encodings, the macro encoding's
plans expanded and validated on the base, solvability within the bound."""

from __future__ import annotations

import time
from typing import Any

import clingo

from macrogen.check.explain import why_not
from macrogen.check.macromaps import call
from macrogen.check.report import PlanCounterexample
from macrogen.check.session import Session
from macrogen.check.solver import State, Timeout, facts_of, value
from macrogen.errors import PlanError
from macrogen.plan import Plan
from macrogen.plan import plan as find_plan

__all__ = ["plan_level"]

PlanSteps = list[tuple[int, clingo.Symbol]]
# the steps of a plan in simple actions: each the actions taken together, as (simple action,
# argument texts, the plan step it comes from)
Expanded = list[list[tuple[str, list[str], str]]]


def _plan_info(status: str, length: int | None, expanded: int | None) -> dict[str, Any]:
    return {"status": status, "length": length, "expanded": expanded}


def _plan_step(x: tuple[int, clingo.Symbol]) -> dict[str, Any]:
    k, a = x
    return {"step": k, "action": a.name, "args": [value(v) for v in a.arguments]}


def plan_level(s: Session) -> None:
    c = s.c
    with s.timing("plan_s"):
        bound = s.o.max_horizon
        if bound is None:
            bound = c.inst.bound if c.inst.bound is not None else 16
        info: dict[str, Any] = {"bound": bound}
        s.result.plan = info
        base, mac = _optimal_plans(s, bound, info)
        if base.solved:
            assert base.length is not None
            _check_base_plan(s, base.length, info)
        if not mac.solved:
            info["macro"] = _plan_info(mac.status, None, None)
            if base.solved:
                plan_difference(
                    s,
                    f"the base has a plan of {base.length} steps, the macro encoding none "
                    f"of at most {bound} steps",
                    [],
                )
            return
        assert mac.length is not None
        _check_macro_plans(s, mac.length, base.solved, bound, info)


def _optimal_plans(s: Session, bound: int, info: dict[str, Any]) -> tuple[Plan, Plan]:
    """The optimal plans of the base and of the macro encoding within ``bound``."""
    c = s.c
    left = c.solver.left()
    if left is not None and left <= 0:
        raise Timeout
    t1 = time.monotonic()
    base = find_plan(list(c.base.files), [c.inst.path], max_horizon=bound, timeout=left)
    c.stats["plan_base_s"] = time.monotonic() - t1
    info["base"] = _plan_info(base.status, base.length, base.length)
    if base.status == "timeout":
        raise Timeout
    t1 = time.monotonic()
    mac = _macro_plan(s, bound)
    c.stats["plan_macro_s"] = time.monotonic() - t1
    if mac.status == "timeout":
        info["macro"] = _plan_info("timeout", None, None)
        raise Timeout
    return base, mac


def _macro_plan(s: Session, bound: int) -> Plan:
    """The macro encoding's optimal plan. A plan of the incremental engine that does not
    replay on the encoding as written (a reading of a hand-written encoding that the
    multi-shot form gets wrong) is sought again in the restart mode, which solves the one-shot
    program itself; a plan that fails there too is macrogen's defect, raised with its file."""
    c = s.c
    files = list(c.macro.files)
    try:
        return find_plan(
            files, [c.inst.path], max_horizon=bound, timeout=c.solver.left(), replay_macros=False
        )
    except PlanError as first:
        s.result.plan["macro_replanned_in_restart_mode"] = first.message
    return find_plan(
        files,
        [c.inst.path],
        mode="restart",
        max_horizon=bound,
        timeout=c.solver.left(),
        replay_macros=False,
    )


def _check_base_plan(s: Session, length: int, info: dict[str, Any]) -> None:
    """The states along the base's optimal plan; the plan in the macro encoding when that
    keeps every simple action."""
    c = s.c
    for found in c.plans(c.base, length, 1):
        # the actions of each step taken together: in a parallel base (several robots a
        # step) one after another they could collide where the plan has them move at once
        groups: dict[int, list[tuple[str, list[str]]]] = {}
        for k, a in found:
            groups.setdefault(k, []).append((a.name, [str(x) for x in a.arguments]))
        steps = [groups[k] for k in sorted(groups)]
        for traj in c.run_steps(c.base, steps, goal=True, kind="validate", limit=1):
            for st in traj:
                s.add_state(st, "state along the base's plan")
        if set(c.kept) == set(c.base.actions):
            ok = c.run_steps(c.macro, steps, goal=True, kind="validate", limit=1)
            info["base_plan_in_macro_encoding"] = bool(ok)
            if not ok:
                plan_difference(
                    s,
                    "the macro encoding rejects the base's optimal plan, although "
                    "it keeps every simple action",
                    found,
                )


def _check_macro_plans(
    s: Session, length: int, base_solved: bool, bound: int, info: dict[str, Any]
) -> None:
    """Up to ``plans`` optimal macro plans, expanded and validated on the base."""
    c = s.c
    plans = c.plans(c.macro, length, s.o.plans)
    expanded_lengths = []
    for p in plans:
        expanded = _expand(s, p)
        if expanded is None:
            continue
        expanded_lengths.append(len(expanded))
        runs = c.run_steps(c.base, _actions(expanded), goal=True, kind="validate", limit=1)
        if runs:
            for st in runs[0]:
                s.add_state(st, "state along an expanded macro plan")
            continue
        _plan_failure(s, expanded, p)
    info["macro"] = _plan_info("solved", length, min(expanded_lengths, default=None))
    info["plans_validated"] = len(plans)
    info["expanded_lengths"] = sorted(set(expanded_lengths))
    if not base_solved and expanded_lengths and min(expanded_lengths) <= bound:
        plan_difference(
            s,
            f"the macro encoding has a plan of {min(expanded_lengths)} simple steps, "
            f"the base none of at most {bound} steps",
            [],
        )
    info["agree"] = not any(cx.kind == "plan" for cx in s.result.counterexamples)


def _actions(expanded: Expanded) -> list[list[tuple[str, list[str]]]]:
    return [[(a, args) for a, args, _ in group] for group in expanded]


def _expand(s: Session, p: PlanSteps) -> Expanded | None:
    """The plan in simple steps (each the actions taken together, with the plan step they
    come from): a macro's steps follow one another, alone in their steps."""
    maps = {m.name: m for m in s.c.maps}
    by_time: dict[int, list[clingo.Symbol]] = {}
    for k, a in p:
        by_time.setdefault(k, []).append(a)
    out: Expanded = []
    for k in sorted(by_time):
        actions = by_time[k]
        if len(actions) > 1 and (not s.c.setup.parallel or any(a.name in maps for a in actions)):
            what = "a macro beside another action" if s.c.setup.parallel else "two actions"
            plan_difference(s, f"the macro encoding's plan takes {what} at step {k}", p)
            return None
        group = []
        for a in actions:
            m = maps.get(a.name)
            origin = f"step {k}, {a}"
            if m is None:
                group.append((a.name, [str(x) for x in a.arguments], origin))
            else:
                out.extend([(b, args, origin)] for b, args in m.expand(a.arguments))
        if group:
            out.append(group)
    return out


def _plan_failure(s: Session, expanded: Expanded, p: PlanSteps) -> None:
    """Find the first simple step that the base rejects and report it."""
    c = s.c
    steps = _actions(expanded)
    before = [r[0] for r in c.run_steps(c.base, [], kind="validate", limit=1)]
    for k in range(1, len(steps) + 1):
        runs = c.run_steps(c.base, steps[:k], kind="validate", limit=1)
        if not runs:
            group = expanded[k - 1]
            a, args, origin = group[0]
            macro = origin.split(", ", 1)[1].split("(", 1)[0]
            reason = why_not(s, (a, args), before[-1:]) if before and len(group) == 1 else ""
            taken = " and ".join(call(x, xs) for x, xs, _ in group)
            plan_difference(
                s,
                f"the base rejects the expanded macro plan at simple step {k}, "
                f"{taken} (from plan {origin})" + (f": {reason}" if reason else ""),
                p,
                macro,
                before[-1] if before else None,
                k,
            )
            return
        before = [runs[0][-1]]
    plan_difference(
        s,
        "the expanded macro plan does not reach the goal in the base encoding",
        p,
        "(plan)",
        before[-1] if before else None,
    )


def plan_difference(
    s: Session,
    reason: str,
    p: PlanSteps,
    macro: str = "(plan)",
    state: State | None = None,
    step: int | None = None,
) -> None:
    cx = PlanCounterexample(
        s.c.inst.path,
        macro,
        reason,
        tuple(_plan_step(x) for x in p),
        facts_of(state) if state is not None else (),
        "plan level" + (", the state before the rejected step" if state is not None else ""),
        step,
    )
    s.difference(cx, macro)
