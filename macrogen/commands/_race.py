"""``plan`` on an instance that a domain can stage: the search and the stages raced.

**Exact (the default).** A plan in stages whose length is the domain's lower bound is
optimal however it was found (no plan is shorter than an admissible bound). In the simple
model every plan in stages is (each stage fixes relative angles that no other joint's turn
changes, and the bound is the closed form); in the extended model some are (on the 32
objects of 8-11 links of docs/benchmarks.md, 3: found in 5-9 s, where the exact search took
30-41 s). So the exact
search and the stages run at once: the search's answer, or a plan of the stages at the lower
bound, whichever comes first; a plan of the stages above the bound is no answer of an exact
planner and is dropped (``stats.race`` says so).

**Satisficing** (``--satisficing``).

Measured on the articulated object (docs/benchmarks.md, "Satisficing, raced"): the
satisficing search (with the shipped model's guidance) finds a plan at the lower bound, so a
proven optimal one, within seconds on most objects up to 8 links, and times out on others of
any size; planning in stages (``--stages 2``) solves every object from 8 to 11 links within
2 minutes but with plans up to half again as long on small ones. Neither is the better
satisficing planner alone, and a machine has two cores: both run at once, in children of
their own (each under half of ``--memory-limit``), and the answer is

- the first plan that is proven optimal (its length is the lower bound), at once, and the
  search's "no plan up to the maximum horizon" too (a plan of the stages longer than that
  maximum is no answer either);
- the search's plan when it comes first: its schedule keeps it within about a tenth of the
  bound, and the stages' would rarely be shorter;
- once the stages have a plan, the search gets as long again (at least
  :data:`PATIENCE_S`) to find a shorter one, and the shorter of the two is the answer.

Each child replays its plan on the encoding as written before it returns it, as ``plan``
always does. What the search raises is raised (bad input fails both, and the search says it
as a plan without the race would); what the stages raise (a stage that the domain cannot
write, a stage without a plan) leaves the search to answer. ``stats.race`` says which
answered and how the other ended.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from macrogen.plan import DEFAULT_BOUND, Plan, PlanStatus
from macrogen.processes import ChildOutcome, Children, answer

__all__ = ["PATIENCE_S", "STAGES", "race"]

PATIENCE_S = 2.0  # the least time the search gets past the stages' plan
STAGES = 2  # goal entries a stage adds: with 3, 8_12 did not finish (docs/benchmarks.md)
_NAMES = ("search", "stages")


def race(
    plan_checked: Callable[[list[str], list[str], dict[str, Any]], Plan],
    encoding_files: list[str],
    instances: list[str],
    options: dict[str, Any],
    deadline: float | None,
    memory_limit: int | None,
) -> tuple[Plan | None, ChildOutcome | None]:
    """The answer of the race: a plan (its ``stats["race"]`` filled in), or, when neither
    child returned one, None and the search's outcome (a memout, a deadline). Without
    ``satisficing`` in ``options`` the search is the exact planner, and a plan of the stages
    counts only when it is proven optimal (its length is the lower bound)."""
    exact = not options.get("satisficing")
    bound = options.get("max_horizon") or DEFAULT_BOUND
    staged = {**options, "stages": STAGES, "satisficing": False}
    calls: list[tuple[Callable[..., Any], tuple[Any, ...], dict[str, Any]]] = [
        (plan_checked, (encoding_files, instances, options), {}),
        (plan_checked, (encoding_files, instances, staged), {}),
    ]
    half = None if memory_limit is None else max(1, memory_limit // 2)
    held: dict[str, Plan] = {}
    ended: dict[str, str] = {}
    outcome_of_search: ChildOutcome | None = None
    until: float | None = None
    with Children(calls, timeout=deadline, memory_mb=half) as children:
        while len(ended) < 2:
            got = children.next(until)
            if got is None:  # the search's time past the stages' plan is up
                ended["search"] = f"stopped {children.elapsed():.1f} s in, after the stages' plan"
                break
            k, outcome = got
            name = _NAMES[k]
            ended[name] = _summary(outcome)
            if name == "search":
                outcome_of_search = outcome
            result = _plan_of(outcome, name)
            if name == "search" and result is not None and result.status is PlanStatus.NO_PLAN:
                break  # every horizon up to the bound refuted: no stages can beat that
            if result is None or not result.solved:
                continue
            if name == "stages" and (result.length or 0) > bound:
                ended[name] += f", longer than the maximum horizon {bound}: not reported"
                continue
            if exact and not result.optimal:  # the stages' plan, above the lower bound
                ended[name] += " above the lower bound: not proven optimal, not reported"
                continue
            held[name] = result
            if result.optimal or name == "search":
                break
            until = time.monotonic() + max(children.elapsed(), PATIENCE_S)
    for name in _NAMES:
        ended.setdefault(name, "stopped: the other answered")
    if not held:
        search = outcome_of_search
        if search is not None and search.kind == "returned":
            return _with_race(search.value, None, ended), None
        return None, search
    won = min(held, key=lambda n: (held[n].length or 0, n != "search"))
    return _with_race(held[won], won, ended), None


def _plan_of(outcome: ChildOutcome, name: str) -> Plan | None:
    """What a child returned. What the search raised is raised (bad input fails both, and
    the search says it as a plan without stages would); what the stages raised is theirs
    (a stage that the domain cannot write or plan), and ``stats.race`` says it."""
    if outcome.kind in ("raised", "crash"):
        if name == "search":
            answer(outcome)
        return None
    if outcome.kind != "returned":
        return None
    value: Plan = outcome.value
    return value


def _summary(outcome: ChildOutcome) -> str:
    if outcome.kind == "returned":
        p: Plan = outcome.value
        if p.status is PlanStatus.SOLVED:
            return f"a plan of {p.length} steps in {outcome.seconds:.1f} s"
        return f"{p.status.value} after {outcome.seconds:.1f} s"
    if outcome.kind == "raised":
        return f"failed after {outcome.seconds:.1f} s: {outcome.value}"
    if outcome.kind == "crash":  # a defect of the stages: its traceback's last line
        return (
            f"crashed after {outcome.seconds:.1f} s: {str(outcome.value).strip().splitlines()[-1]}"
        )
    return f"{outcome.kind} after {outcome.seconds:.1f} s"


def _with_race(result: Plan, won: str | None, ended: dict[str, str]) -> Plan:
    result.stats["race"] = {"won": won, **{n: ended[n] for n in _NAMES}}
    return result
