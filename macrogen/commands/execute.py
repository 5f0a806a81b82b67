"""``macrogen execute``: plan, execute step by step in a simulated world with faults, re-plan.

See docs/cli.md. The world is the domain's simulator behind a small ``World`` interface
(observe, execute), where a robot driver would plug in.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from macrogen.commands.plan import _constants
from macrogen.domains import plugin_for
from macrogen.errors import InputError
from macrogen.plan import MODES

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "execute",
        help="plan, execute in a simulated world with faults, observe and re-plan",
        description="Plan, then execute the plan action by action in the domain's simulator. "
        "After every action the observed state becomes a knowledge base (an instance file), "
        "is validated and checked against the goal; when it is not the state the plan "
        "expected (a fault), plan again from it. Exit status: 0 the goal reached, 1 not "
        "reached, 2 bad input.",
    )
    p.add_argument("encoding", help="the encoding")
    p.add_argument("instance", help="the instance file")
    p.add_argument(
        "--add",
        action="append",
        default=[],
        metavar="FILE",
        help="one more encoding file (repeatable)",
    )
    p.add_argument(
        "--faults",
        type=int,
        default=0,
        metavar="K",
        help="faults to inject: a link slips by one angle step, a gripper loses "
        "its link (default 0)",
    )
    p.add_argument(
        "--seed", type=int, default=0, metavar="S", help="the random seed of the faults (default 0)"
    )
    p.add_argument("--mode", choices=MODES, default="incremental")
    p.add_argument(
        "--timeout", type=float, default=60.0, metavar="S", help="seconds per plan (default 60)"
    )
    p.add_argument("--max-horizon", type=int, default=None, metavar="H")
    p.add_argument(
        "--const",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="set a #const of the program (repeatable)",
    )
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.faults < 0:
        raise InputError(f"--faults must not be negative, not {args.faults}")
    plugin = plugin_for(args.instance)
    options: dict[str, Any] = {"mode": args.mode, "timeout": args.timeout}
    if args.max_horizon is not None:
        options["max_horizon"] = args.max_horizon
    constants = _constants(args.const)
    if constants:
        options["constants"] = constants
    report = plugin.execute(
        [args.encoding, *args.add],
        args.instance,
        faults=args.faults,
        seed=args.seed,
        plan_options=options,
    )
    if args.json:
        json.dump(report.to_json(), sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(render(report.to_json()))
    return 0 if report.goal_reached else 1


def render(data: dict[str, Any]) -> str:
    faults: dict[int, list[dict[str, Any]]] = {}  # several may strike after one action
    for f in data["faults"]:
        faults.setdefault(f["after"], []).append(f)
    plans = {p["after"]: p for p in data["plans"]}
    lines = []
    for index in [-1, *(s["index"] for s in data["executed"])]:
        if index >= 0:
            step = data["executed"][index]
            lines.append(f"  {index:>3}  {step['action']}({','.join(map(str, step['args']))})")
        for f in faults.get(index, ()):
            lines.append(f"       fault ({f['kind']}): {f['detail']}")
        made = plans.get(index)
        if made is not None:
            kind = "plan" if index == -1 else "re-plan"
            length = "-" if made["length"] is None else made["length"]
            lines.append(
                f"  {kind}: {made['status']}, {length} steps ({made['actions']} actions), "
                f"{made['seconds']:.2f} s"
            )
    verdict = "goal reached" if data["goal_reached"] else f"goal not reached: {data['reason']}"
    count = len(data["executed"])
    head = (
        f"{verdict}: {count} action{'s' * (count != 1)} executed, {len(data['faults'])} "
        f"fault{'s' * (len(data['faults']) != 1)}, {data['replans']} re-plan"
        f"{'s' * (data['replans'] != 1)}, {data['planning_s']:.2f} s planning"
    )
    final = data["final_state"]
    tail = f"final state: angles {' '.join(map(str, final['angles']))}" if final else ""
    if final and "centre" in final:
        tail += f", joint {final['centre']} in the centre" if final["centre"] else ", none centred"
    return "\n".join([head, *lines, tail]) + "\n"
