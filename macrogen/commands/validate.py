"""``macrogen validate``: the knowledge-base check of instances, and plans replayed on one.

Every inconsistency of each instance, each with its place, all at once (exit 1 when there is
any); for a consistent instance, whether its goal already holds ("nothing to do"). With
``--plan``, the plan is replayed in the domain's simulator from the instance's initial state
(macro steps through their expansion): valid, or the step that fails and why. See docs/cli.md.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from macrogen.domains import DomainPlugin, InstanceCheck, PlanCheck, plugin_for, plugins
from macrogen.errors import InputError

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "validate",
        help="check instances (every inconsistency, with its place), or replay a plan on one",
        description="Check instance files as knowledge bases: every inconsistency with its "
        "place (file:line:col), and whether the goal already holds. With --plan, replay a "
        "plan (JSON, macrogen plan --json output, or clingo's printed answer) in the "
        "simulator. Exit status: 0 consistent (and the plan valid), 1 inconsistent (or the "
        "plan fails), 2 bad input (a syntax error too).",
    )
    p.add_argument("instance", nargs="+", help="the instance file(s)")
    p.add_argument(
        "--model",
        metavar="simple|extended",
        help="check as an instance of this model (default: the model its facts show)",
    )
    p.add_argument(
        "--plan",
        metavar="PLAN",
        help="replay this plan on the (one) instance: JSON or a clingo answer",
    )
    p.add_argument("--json", action="store_true", help="one JSON value on stdout")
    p.set_defaults(run=run)


def _plugin(path: str, model: str | None) -> DomainPlugin:
    if model is None:
        return plugin_for(path)
    for plugin in plugins():
        if model in plugin.variants:
            return plugin
    known = ", ".join(v for p in plugins() for v in p.variants)
    raise InputError(f"--model: unknown model '{model}' (one of {known})")


def run(args: argparse.Namespace) -> int:
    if args.plan is not None and len(args.instance) != 1:
        raise InputError("--plan replays a plan on one instance, not on several")
    resolved = [(path, _plugin(path, args.model)) for path in args.instance]
    checks = [plugin.check(path, args.model) for path, plugin in resolved]
    replayed: PlanCheck | None = None
    if args.plan is not None and checks[0].ok:
        path, plugin = resolved[0]
        replayed = plugin.replay(path, args.plan)
    if args.json:
        out: Any = [c.to_json() for c in checks]
        if args.plan is not None:
            out = {
                "instance": out[0],
                "plan": None if replayed is None else replayed.to_json(),
            }
        json.dump(out, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        sys.stdout.write("".join(render(c) for c in checks))
        if replayed is not None:
            sys.stdout.write(render_plan(replayed))
    if any(p.unreadable for c in checks for p in c.problems):
        return 2  # a file clingo cannot read is bad input (docs/cli.md), not inconsistent
    ok = all(c.ok for c in checks) and (replayed is None or replayed.ok)
    return 0 if ok else 1


def render(check: InstanceCheck) -> str:
    """The problems of an instance, one line each, then a verdict line."""
    lines = [str(p) for p in check.problems]
    if check.problems:
        count = len(check.problems)
        lines.append(f"{check.file}: {count} problem{'s' if count != 1 else ''}")
    elif check.goal_holds:
        lines.append(
            f"{check.file}: consistent ({check.summary}); the goal already holds: nothing to do"
        )
    else:
        lines.append(f"{check.file}: consistent ({check.summary}); the goal does not hold yet")
    return "\n".join(lines) + "\n"


def render_plan(check: PlanCheck) -> str:
    lines = [f"{check.plan_file}: note: {note}" for note in check.notes]
    counts = f"{check.steps} step{'s' * (check.steps != 1)}"
    if check.ok:
        lines.append(
            f"{check.plan_file}: valid plan of {counts} ({check.actions} actions): "
            "the goal holds at the end"
        )
    else:
        where = check.location or check.plan_file
        lines.append(f"{where}: {check.failure}")
        lines.append(f"{check.plan_file}: the plan fails ({counts}, {check.actions} applied)")
    return "\n".join(lines) + "\n"
