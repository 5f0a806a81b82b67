"""``macrogen plan --backend fd``: a plan from Fast Downward, as a :class:`~macrogen.plan.Plan`.

The encoding and instance are exported to PDDL (:mod:`.export`), Fast Downward plans
(:mod:`.fd`), its plan maps back to the encoding's actions (:mod:`.plans`) and is replayed on
the encoding as written before it is reported, as clingo's plans are: a plan that does not
replay is a :class:`~macrogen.errors.PlanError`. An optimal configuration's plan is optimal
in the number of actions, which is the length ``macrogen plan`` reports for a sequential
encoding.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

from macrogen.memory import peak_rss_kib
from macrogen.pddl.export import export_encoding
from macrogen.pddl.fd import FdConfig, FdRun, run_fd
from macrogen.pddl.plans import first_step, read_pddl_plan_text, replay_steps
from macrogen.plan.program import load_program
from macrogen.plan.result import Plan, PlanStatus

__all__ = ["plan_fd"]

_STATUS = {"solved": PlanStatus.SOLVED, "no_plan": PlanStatus.NO_PLAN}


def plan_fd(
    encoding: Sequence[str],
    instances: Sequence[str],
    conf: FdConfig,
    *,
    timeout: float | None = None,
    memory_mb: int | None = None,
    dialects: Sequence[str] | None = None,
) -> Plan | FdRun:
    """Fast Downward's plan of the instance, replayed; its run when out of memory."""
    start = time.monotonic()
    export = export_encoding(encoding, instances, dialects)
    assert export.problem_text is not None
    export_s = time.monotonic() - start
    left = None if timeout is None else max(timeout - export_s, 1.0)
    run = run_fd(export.domain_text, export.problem_text, conf, timeout=left, memory_mb=memory_mb)
    stats: dict[str, Any] = {
        "backend": "fd",
        "fd_config": conf.name,
        "fd_options": list(conf.options),
        "fd_exit_code": run.exit_code,
        "export_s": round(export_s, 4),
        "fd_s": round(run.seconds, 4),
        "mode": f"fd {conf.name}",
    }
    if run.status == "memout":
        return run
    if run.status != "solved" or run.plan is None:
        status = _STATUS.get(run.status, PlanStatus.TIMEOUT)
        stats["total_s"] = round(time.monotonic() - start, 4)
        stats["peak_rss_kib"] = peak_rss_kib()
        return Plan(status, False, None, (), stats)
    program = load_program(list(encoding), list(instances), dialects)
    steps = read_pddl_plan_text(run.plan, "<Fast Downward's plan>", export, program)
    offset = first_step(export.domain)
    stats["expansion_replayed"] = replay_steps(program, steps, offset)
    stats["expanded_length"] = sum(1 if s.expands_to is None else len(s.expands_to) for s in steps)
    stats["total_s"] = round(time.monotonic() - start, 4)
    stats["peak_rss_kib"] = peak_rss_kib()
    return Plan(
        PlanStatus.SOLVED, conf.optimal, len(steps), tuple(steps), stats, None, offset + len(steps)
    )
