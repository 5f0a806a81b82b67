"""``macrogen plan --backend fd``: Fast Downward on the exported encoding (docs/pddl.md)."""

from __future__ import annotations

import argparse
import json
import sys

from macrogen.commands.plan import checked_instances, print_memout, step_lines
from macrogen.errors import InputError
from macrogen.fileio import Named, refuse_duplicates
from macrogen.parse import dialect_names
from macrogen.plan.result import Plan

__all__ = ["render_fd", "run_fd_backend"]

# the options of the clingo planner that have no meaning for Fast Downward, with their defaults
_CLINGO_ONLY: dict[str, tuple[str, object]] = {
    "mode": ("--mode", "incremental"),
    "max_horizon": ("--max-horizon", None),
    "start_horizon": ("--start-horizon", None),
    "plain": ("--plain", False),
    "threads": ("--threads", 1),
    "config": ("--config", None),
    "const": ("--const", []),
    "show": ("--show", None),
}


def run_fd_backend(args: argparse.Namespace) -> int:
    from macrogen.commands.plan import Memout
    from macrogen.pddl.backend import plan_fd
    from macrogen.pddl.fd import DEFAULT_OPTIMAL, DEFAULT_SATISFICING, config

    for attr, (option, default) in _CLINGO_ONLY.items():
        if getattr(args, attr) != default:
            raise InputError(f"{option} is an option of the clingo planner, not of --backend fd")
    files = [Named.of("the encoding", args.encoding)]
    files += [Named.of("--add", f) for f in args.add]
    files += [Named.of("an instance", f) for f in args.instance]
    refuse_duplicates(files)
    checked_instances(args.instance)  # an inconsistent instance is refused as by clingo's
    name = args.fd_config or (DEFAULT_SATISFICING if args.satisficing else DEFAULT_OPTIMAL)
    conf = config(name)
    if args.satisficing and conf.optimal and args.fd_config is not None:
        raise InputError(f"--satisficing with the optimal configuration {name}: give one of them")
    result = plan_fd(
        [args.encoding, *args.add],
        list(args.instance),
        conf,
        timeout=args.timeout,
        memory_mb=args.memory_limit,
        dialects=dialect_names(args.dialect),
    )
    if not isinstance(result, Plan):
        memout = Memout("Fast Downward ran out of memory", result.seconds, None)
        return print_memout(memout, args.json)
    if args.json:
        json.dump(result.to_json(), sys.stdout)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(render_fd(result))
    return result.exit_status


def render_fd(result: Plan) -> str:
    s = result.stats
    timing = (
        f"{s['total_s']:.2f} s (export {s['export_s']:.2f} s, Fast Downward {s['fd_s']:.2f} s), "
        f"{s['mode']}"
    )
    if result.status == "no_plan":
        return f"no plan (Fast Downward, exit code {s['fd_exit_code']}): {timing}\n"
    if result.status == "timeout":
        return f"time out before a plan was found: {timing}\n"
    kind = "optimal plan" if result.optimal else "plan"
    lines = [f"{kind} of {result.length} steps: {timing}, replayed on the encoding"]
    return "\n".join([*lines, *step_lines(result)]) + "\n"
