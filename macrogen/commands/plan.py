"""``macrogen plan``: the least-length plan of an instance with any time-indexed encoding."""

from __future__ import annotations

import argparse
import json
import sys

from macrogen.domains import DomainPlugin, find_plugin, lower_bound
from macrogen.errors import InputError
from macrogen.plan import MODES, Plan, plan


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plan",
        help="find a plan of least length (fewest steps)",
        description="Find a sequential plan of least length with clingo. Exit status: 0 solved, "
        "1 no plan up to the bound, 2 bad input, 3 time out.",
    )
    p.add_argument("encoding", help="the encoding (one-shot or multi-shot)")
    p.add_argument("instance", nargs="+", help="the instance file(s)")
    p.add_argument(
        "--add",
        action="append",
        default=[],
        metavar="FILE",
        help="one more encoding file, loaded with the encoding (repeatable)",
    )
    p.add_argument("--mode", choices=MODES, default="incremental")
    p.add_argument("--timeout", type=float, default=None, metavar="S", help="seconds in all")
    p.add_argument("--max-horizon", type=int, default=None, metavar="H")
    p.add_argument(
        "--start-horizon",
        default=None,
        metavar="N|auto",
        help="first horizon tried; 'auto' (the default) asks the domain for an admissible "
        "lower bound, 0 where no domain plugin knows the instance",
    )
    p.add_argument(
        "--knowledge",
        choices=("auto", "none"),
        default="auto",
        help="'auto' (the default): when the encoding is one of the shipped models (by its "
        "content, not its name) and nothing else is loaded with it, load its knowledge files "
        "(symmetry breaking, a bound on the steps left); 'none': never",
    )
    p.add_argument(
        "--plain",
        action="store_true",
        help="the plain procedure: no knowledge files and start at horizon 0 (the study's, "
        "with --mode restart)",
    )
    p.add_argument(
        "--satisficing",
        action="store_true",
        help="return the first plan of a growing horizon schedule, not the shortest",
    )
    p.add_argument("--threads", type=int, default=1, metavar="K")
    p.add_argument(
        "--config",
        default=None,
        metavar="NAME",
        help="clingo's --configuration (auto, frumpy, jumpy, tweety, handy, crafty, trendy, many)",
    )
    p.add_argument(
        "--const",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="set a #const of the program, like clingo's -c (repeatable)",
    )
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.add_argument(
        "--show",
        metavar="FILE",
        help="draw the plan found, one frame per step (.svg, .png: a grid; .gif: an animation)",
    )
    p.set_defaults(run=run)


def _start(text: str) -> int | str:
    if text == "auto":
        return "auto"
    try:
        value = int(text)
    except ValueError:
        raise InputError(f"--start-horizon takes a number or 'auto', not '{text}'") from None
    if value < 0:
        raise InputError("--start-horizon must not be negative")
    return value


def _constants(items: list[str]) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name or not value:
            raise InputError(f"--const takes NAME=VALUE, not '{item}'")
        out[name] = value
    return out


def _checked(instances: list[str]) -> list[tuple[str, DomainPlugin]]:
    """The instances a domain plugin knows, each checked: an inconsistent one is refused."""
    known = []
    for path in instances:
        plugin = find_plugin(path)
        if plugin is not None:
            plugin.read(path)  # the first problem, with a count of the others
            known.append((path, plugin))
    return known


def run(args: argparse.Namespace) -> int:
    if args.plain and args.start_horizon not in (None, "0"):
        raise InputError(
            f"--plain starts at horizon 0, not at --start-horizon {args.start_horizon}"
        )
    if args.plain and args.knowledge != "auto":
        raise InputError("--plain already loads no knowledge files: leave --knowledge out")
    start = "0" if args.plain else (args.start_horizon or "auto")
    knowledge = not args.plain and args.knowledge == "auto"
    known = _checked(args.instance)
    if args.show:
        if not known:
            raise InputError("--show: no domain plugin knows the instance, so none can draw it")
        from macrogen.domains.pictures import check_output

        check_output(args.show)
    result = plan(
        [args.encoding, *args.add],
        args.instance,
        mode=args.mode,
        timeout=args.timeout,
        max_horizon=args.max_horizon,
        start_horizon=_start(start),
        satisficing=args.satisficing,
        threads=args.threads,
        configuration=args.config,
        constants=_constants(args.const),
        lower_bound=lower_bound if known else None,
        knowledge=knowledge,
    )
    if args.show and result.solved:
        _show(result, *known[0], args.show)
    elif args.show:
        print(f"macrogen plan: no plan, so nothing drawn to {args.show}", file=sys.stderr)
    if args.json:
        json.dump(result.to_json(), sys.stdout)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(render(result))
    return result.exit_status


def _show(result: Plan, instance: str, plugin: DomainPlugin, out: str) -> None:
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory(prefix="macrogen-show-") as tmp:
        plan_file = Path(tmp) / "plan.json"
        plan_file.write_text(json.dumps([s.to_json() for s in result.steps]), encoding="utf-8")
        plugin.draw(instance, str(plan_file), out)


def render(result: Plan) -> str:
    s = result.stats
    timing = (
        f"{s['total_s']:.2f} s (ground {s['ground_s']:.2f} s, solve {s['solve_s']:.2f} s), "
        f"{s['horizons']} horizon{'s' if s['horizons'] != 1 else ''} tried, {s['mode']}"
    )
    head = _knowledge_line(s.get("knowledge") or {})
    if result.status == "no_plan":
        below = "" if result.lower_bound is None else f", lower bound {result.lower_bound}"
        return f"{head}no plan up to the maximum horizon: {timing}{below}\n"
    if result.status == "timeout":
        return f"{head}time out before a plan was found: {timing}\n"
    kind = "optimal plan" if result.optimal else "plan"
    lines = [f"{kind} of {result.length} steps: {timing}"]
    if result.lower_bound is not None:
        lines[0] += f", lower bound {result.lower_bound}"
    lines[0] += f", start {s['start_horizon']}"
    width = len(str(max((st.step for st in result.steps), default=0)))
    for st in result.steps:
        line = f"  {st.step:>{width}}  {st}"
        if st.expands_to is not None:
            inner = " ; ".join(f"{a}({','.join(str(x) for x in xs)})" for a, xs in st.expands_to)
            line += f"  =  {inner}"
        lines.append(line)
    return head + "\n".join(lines) + "\n"


def _knowledge_line(k: dict[str, object]) -> str:
    """What the planner loaded besides the encoding, when it recognised a shipped model."""
    added = k.get("added")
    if added and isinstance(added, list):
        return f"knowledge files added: {', '.join(map(str, added))} ({k['reason']})\n"
    if k.get("model"):
        return f"knowledge files: {k['reason']}\n"
    return ""
