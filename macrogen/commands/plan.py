"""``macrogen plan``: the least-length plan of an instance with any time-indexed encoding.

The planning runs in a child process (:func:`macrogen.processes.run_in_child`) with the
address-space limit of ``--memory-limit``, and is killed at ``--timeout`` plus
:data:`KILL_GRACE_S`: clingo's grounding cannot be interrupted from Python, so a time limit
that only the planner's own clock enforced would not hold while a huge instance grounds.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import dataclass
from typing import Any

from macrogen.asp.solving import Messages, control
from macrogen.commands._limits import huge_horizon, wrapped_integers
from macrogen.commands._options import (
    CLINGO_MAX,
    MAX_HORIZON,
    add_dialect_option,
    integer,
    memory_mb,
    seconds,
)
from macrogen.domains import DomainPlugin, find_plugin, lower_bound
from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import Named, refuse_duplicates
from macrogen.parse import dialect_names
from macrogen.plan import MODES, Plan, PlanStatus, clingo_error, load_program, plan
from macrogen.plan.result import action_text
from macrogen.processes import ChildError, run_in_child

__all__ = [
    "EXIT_MEMOUT",
    "KILL_GRACE_S",
    "Memout",
    "checked_instances",
    "plan_bounded",
    "register",
    "render",
    "run",
]

KILL_GRACE_S = 0.5  # past its --timeout, the planning child is killed after this long
EXIT_MEMOUT = 4  # the exit status of a planner out of memory under --memory-limit


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "plan",
        help="find a plan of least length (fewest steps)",
        description="Find a sequential plan of least length with clingo. Exit status: 0 solved, "
        "1 no plan up to the bound, 2 bad input, 3 time out, 4 out of memory "
        "(--memory-limit), 5 a plan that does not replay on the encoding as written.",
    )
    p.add_argument("encoding", help="the encoding (one-shot or multi-shot)")
    p.add_argument(
        "instance", nargs="*", help="the instance file(s) (none: the encoding holds it all)"
    )
    p.add_argument(
        "--add",
        action="append",
        default=[],
        metavar="FILE",
        help="one more encoding file, loaded with the encoding (repeatable)",
    )
    p.add_argument("--mode", choices=MODES, default="incremental")
    _limit_options(p)
    _search_options(p)
    _backend_options(p)
    add_dialect_option(p)
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.add_argument(
        "--show",
        metavar="FILE",
        help="draw the plan found, one frame per step (.svg, .png: a grid; .gif: an animation)",
    )
    p.set_defaults(run=run)


def _limit_options(p: argparse.ArgumentParser) -> None:
    """The limits: time, memory, horizon."""
    p.add_argument(
        "--timeout",
        type=seconds,
        default=None,
        metavar="S",
        help="seconds in all; the planning is killed at S + 0.5 even while clingo grounds",
    )
    p.add_argument(
        "--memory-limit",
        type=memory_mb,
        default=None,
        metavar="MB",
        help="address-space limit of the planning (e.g. 4096 or 4GB; default none): "
        "past it the answer is memout, exit status 4",
    )
    p.add_argument(
        "--max-horizon",
        type=integer(0, MAX_HORIZON, "the longest horizon the planner tries"),
        default=None,
        metavar="H",
    )


def _search_options(p: argparse.ArgumentParser) -> None:
    """How the least horizon is searched for."""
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
    p.add_argument(
        "--no-race",
        action="store_true",
        help="the search alone, not raced against planning in stages (the default on two "
        "cores or more when a domain plugin knows the instance; --plain never races)",
    )
    p.add_argument(
        "--stages",
        type=integer(1, 10_000),
        default=None,
        metavar="K",
        help="satisficing: plan the goal K entries at a time, each stage from the state the "
        "ones before reached (needs a domain plugin; the whole plan is replayed)",
    )


def _backend_options(p: argparse.ArgumentParser) -> None:
    """The solver and how it is configured."""
    p.add_argument("--threads", type=integer(1, 1024), default=1, metavar="K")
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
    p.add_argument(
        "--backend",
        choices=("clingo", "fd"),
        default="clingo",
        help="the planner: clingo (the default), or Fast Downward on the encoding exported "
        "to PDDL, its plan replayed on the encoding (the optional extra macrogen[fd])",
    )
    p.add_argument(
        "--fd-config",
        default=None,
        metavar="NAME",
        help="with --backend fd: hmax (A* h^max, optimal; the default), blind (optimal), "
        "lmcut (optimal; no conditional effects), lama-first (satisficing; the default "
        "with --satisficing)",
    )


def _start(text: str) -> int | str:
    if text == "auto":
        return "auto"
    try:
        value = int(text)
    except ValueError:
        raise InputError(f"--start-horizon takes a number or 'auto', not '{text}'") from None
    if value < 0:
        raise InputError("--start-horizon must not be negative")
    if value > MAX_HORIZON:
        raise InputError(f"--start-horizon must be at most {MAX_HORIZON}, not {value}")
    return value


def _constants(items: list[str]) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name or not value:
            raise InputError(f"--const takes NAME=VALUE, not '{item}'")
        digits = value.strip().removeprefix("-")
        if digits.isdigit() and int(digits) > CLINGO_MAX:
            raise InputError(
                f"--const {name}={value}: beyond clingo's 32-bit integers (at most "
                f"{CLINGO_MAX}), which clingo would wrap"
            )
        out[name] = value
    return out


def _refuse_unloadable(files: list[str]) -> None:
    """Let clingo read the files together, as the planner will, and say what it refuses
    (two instances that both define ``#const timemax``, say) at its place."""
    messages = Messages()
    ctl = control([], messages)
    for f in files:
        try:
            ctl.load(f)
        except RuntimeError as exc:
            if messages.errors:
                raise clingo_error(messages.errors[0]) from None
            if str(exc).strip():  # some refusals come as the exception alone (a #script)
                raise clingo_error(str(exc).strip()) from None
            raise InputError("clingo cannot read this file", SourceLocation(f)) from None


def _plan_checked(encoding_files: list[str], instances: list[str], options: dict[str, Any]) -> Plan:
    """In the child: refuse what clingo would misread or ground without end, then plan."""
    program = load_program(
        encoding_files, instances, options.get("dialects"), options.get("constants")
    )
    wrapped_integers(program.parsed)
    _refuse_unloadable([*encoding_files, *instances])
    if program.tm.horizon is not None:
        huge_horizon(program.parsed, [program.tm.horizon])
    stages = options.pop("stages", None)
    if stages is not None:
        return _plan_in_stages(encoding_files, instances, stages, options)
    # the knowledge files are chosen from the encoding: let plan() read it with them
    reuse = None if options.get("knowledge") else program
    return plan(encoding_files, instances, program=reuse, **options)


def _plan_in_stages(
    encoding_files: list[str], instances: list[str], stages: int, options: dict[str, Any]
) -> Plan:
    from macrogen.plan.stages import plan_in_stages

    if len(instances) != 1:
        raise InputError("--stages plans one instance file (its goal is split into stages)")
    plugin = find_plugin(instances[0])
    if plugin is None:
        raise InputError(
            "--stages: no domain plugin knows the instance, so none can write the states "
            "that the stages reach",
            SourceLocation(instances[0]),
        )
    return plan_in_stages(encoding_files, instances[0], plugin, stages, **options)


@dataclass(frozen=True)
class Memout:
    """The planning ran out of memory: why, after how long, and its peak (KiB)."""

    message: str
    seconds: float
    peak_rss_kib: int | None

    def to_json(self) -> dict[str, Any]:
        stats = {"peak_rss_kib": self.peak_rss_kib, "total_s": round(self.seconds, 4)}
        return {
            "status": "memout",
            "optimal": False,
            "length": None,
            "plan": [],
            "stats": stats,
            "message": self.message,
        }


def plan_bounded(
    encoding_files: list[str],
    instances: list[str],
    *,
    timeout: float | None,
    memory_limit: int | None = None,
    **options: Any,
) -> Plan | Memout:
    """:func:`macrogen.plan.plan` in a child process killed at ``timeout`` + the grace, under
    ``memory_limit`` MB: the plan (a ``timeout`` plan when killed), or why it ran out of
    memory."""
    deadline = None if timeout is None else timeout + KILL_GRACE_S
    if options.pop("race", True) and _races(instances, options):
        from macrogen.commands._race import race

        raced, outcome_ = race(
            _plan_checked,
            encoding_files,
            instances,
            {**options, "timeout": timeout},
            deadline,
            memory_limit,
        )
        if raced is not None:
            return raced
        assert outcome_ is not None
        outcome = outcome_
    else:
        outcome = run_in_child(
            _plan_checked,
            encoding_files,
            instances,
            {**options, "timeout": timeout},
            timeout=deadline,
            memory_mb=memory_limit,
        )
    if outcome.kind == "returned":
        result: Plan = outcome.value
        return result
    if outcome.kind == "deadline":
        stats = {
            "peak_rss_kib": outcome.peak_rss_kib,
            "ground_s": None,
            "solve_s": None,
            "total_s": round(outcome.seconds, 4),
            "horizons": None,
            "trace": [],
            "mode": options.get("mode", "incremental"),
            "start_horizon": None,
            "killed": True,
        }
        return Plan(PlanStatus.TIMEOUT, False, None, (), stats)
    if outcome.kind == "memout":
        limit = f"{memory_limit} MB" if memory_limit is not None else "the memory available"
        why = f"out of memory under {limit} ({outcome.detail})"
        return Memout(why, outcome.seconds, outcome.peak_rss_kib)
    raise ChildError(f"the planning process ended without an answer ({outcome.detail})")


def _races(instances: list[str], options: dict[str, Any]) -> bool:
    """Whether the search races planning in stages (:mod:`._race`): two cores or more, one
    instance that a domain can stage, one thread for each of the two (``--threads`` asks for
    the search's own portfolio instead), no ``--stages`` or ``--no-race``."""
    return (
        (os.cpu_count() or 1) >= 2
        and "stages" not in options
        and options.get("threads", 1) == 1
        and len(instances) == 1
        and find_plugin(instances[0]) is not None
    )


def checked_instances(instances: list[str]) -> list[tuple[str, DomainPlugin]]:
    """The instances a domain plugin knows, each checked: an inconsistent one is refused."""
    known = []
    for path in instances:
        plugin = find_plugin(path)
        if plugin is not None:
            plugin.read(path)  # the first problem, with a count of the others
            known.append((path, plugin))
    return known


def run(args: argparse.Namespace) -> int:
    if args.backend == "fd" and args.stages is not None:
        raise InputError("--stages plans with clingo: leave out --backend fd")
    if args.backend == "fd":
        from macrogen.commands._fd import run_fd_backend

        return run_fd_backend(args)
    if args.fd_config is not None:
        raise InputError("--fd-config is for --backend fd")
    files = [Named.of("the encoding", args.encoding)]
    files += [Named.of("--add", f) for f in args.add]
    files += [Named.of("an instance", f) for f in args.instance]
    refuse_duplicates(files)
    if args.plain and args.start_horizon not in (None, "0"):
        raise InputError(
            f"--plain starts at horizon 0, not at --start-horizon {args.start_horizon}"
        )
    if args.plain and args.knowledge != "auto":
        raise InputError("--plain already loads no knowledge files: leave --knowledge out")
    start = "0" if args.plain else (args.start_horizon or "auto")
    knowledge = not args.plain and args.knowledge == "auto"
    known = checked_instances(args.instance)
    if args.show:
        if not known:
            raise InputError("--show: no domain plugin knows the instance, so none can draw it")
        from macrogen.domains.pictures import check_output

        check_output(args.show)
    result = plan_bounded(
        [args.encoding, *args.add],
        list(args.instance),
        timeout=args.timeout,
        memory_limit=args.memory_limit,
        mode=args.mode,
        max_horizon=args.max_horizon,
        start_horizon=_start(start),
        satisficing=args.satisficing,
        threads=args.threads,
        configuration=args.config,
        constants=_constants(args.const),
        dialects=dialect_names(args.dialect),
        lower_bound=lower_bound if known else None,
        knowledge=knowledge,
        **({} if args.stages is None else {"stages": args.stages}),
        **({"race": False} if args.no_race or args.plain else {}),
    )
    if isinstance(result, Memout):
        return print_memout(result, args.json)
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


def _seconds(value: object) -> str:
    return f"{value:.2f} s" if isinstance(value, int | float) else "?"


def render(result: Plan) -> str:
    s = result.stats
    if s.get("stages") is not None:
        lengths = ", ".join(
            "?" if st["length"] is None else str(st["length"]) for st in s["stages"]
        )
        timing = f"{s['total_s']:.2f} s, in {len(s['stages'])} stages (steps {lengths})"
    elif s.get("killed"):
        timing = (
            f"{s['total_s']:.2f} s (killed at the time limit while grounding or solving), "
            f"{s['mode']}"
        )
    else:
        timing = (
            f"{s['total_s']:.2f} s (ground {_seconds(s['ground_s'])}, solve "
            f"{_seconds(s['solve_s'])}), {s['horizons']} horizon"
            f"{'s' if s['horizons'] != 1 else ''} tried, {s['mode']}"
        )
    head = _knowledge_line(s.get("knowledge") or {})
    if s.get("race"):
        r = s["race"]
        won = f"{r['won']} answered" if r["won"] else "neither found a plan"
        head += (
            f"the search and the stages raced: {won} "
            f"(search: {r['search']}; stages: {r['stages']})\n"
        )
    if s.get("incremental_refused"):
        head += f"restart mode, not incremental: {s['incremental_refused']}\n"
    notes = "".join(
        f"note: no rule derives and no fact gives {read}, which a rule reads: it never "
        "holds (a misspelt name?)\n"
        for read in s.get("underived") or ()
    )
    if result.status == "no_plan":
        below = "" if result.lower_bound is None else f", lower bound {result.lower_bound}"
        return f"{head}no plan up to the maximum horizon: {timing}{below}\n{notes}"
    if result.status == "timeout":
        return f"{head}time out before a plan was found: {timing}\n"
    kind = "optimal plan" if result.optimal else "plan"
    if result.optimal and s.get("satisficing"):
        kind = "optimal plan (proven: its length is the lower bound)"
    steps = "step" if result.length == 1 else "steps"
    lines = [f"{kind} of {result.length} {steps}: {timing}"]
    if result.lower_bound is not None:
        lines[0] += f", lower bound {result.lower_bound}"
    if result.gap is not None:
        lines[0] += f", gap {100 * result.gap:.1f}%"
    lines[0] += f", start {s['start_horizon']}{_idle_note(result)}"
    lines.extend(step_lines(result))
    if any(st.expands_to is not None for st in result.steps) and not s.get("expansion_replayed"):
        # a macros-only encoding has no choice rules for the simple actions to replay on
        notes += (
            "note: the expansion into simple actions was not replayed (this encoding cannot "
            "choose them); `macrogen validate --plan` on the base, or `macrogen check`, "
            "shows whether it holds\n"
        )
    return head + "\n".join(lines) + "\n" + notes


def _idle_note(result: Plan) -> str:
    """Steps without an action between others (a constraint asks for them): the plan takes
    more time points than it has steps."""
    used = {st.step for st in result.steps}
    if not used or max(used) + 1 == len(used):
        return ""
    idle = max(used) + 1 - len(used)
    return f"; {idle} idle step{'s' * (idle != 1)} between them"


def print_memout(memout: Memout, as_json: bool) -> int:
    """Say that planning ran out of memory, as text or JSON; the exit status for it."""
    if as_json:
        json.dump(memout.to_json(), sys.stdout)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(f"{memout.message}: {memout.seconds:.2f} s\n")
    return EXIT_MEMOUT


def step_lines(result: Plan) -> list[str]:
    """A plan's steps, a line each, a macro step with the simple actions it stands for."""
    lines = []
    width = len(str(max((st.step for st in result.steps), default=0)))
    for st in result.steps:
        line = f"  {st.step:>{width}}  {st}"
        if st.expands_to is not None:
            inner = " ; ".join(action_text(a, xs) for a, xs in st.expands_to)
            line += f"  =  {inner}"
        lines.append(line)
    return lines


def _knowledge_line(k: dict[str, object]) -> str:
    """What the planner loaded besides the encoding, when it recognised a shipped model."""
    added = k.get("added")
    if added and isinstance(added, list):
        guided = f", search guidance {k['guidance']}" if k.get("guidance") else ""
        return f"knowledge files added: {', '.join(map(str, added))}{guided} ({k['reason']})\n"
    if k.get("model"):
        return f"knowledge files: {k['reason']}\n"
    return ""
