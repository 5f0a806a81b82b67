"""``macrogen suggest``: macros worth composing, from solved plans or from the encoding alone.

The output is a macro specification (``macrogen compose ENCODING OUT.macros`` reads it as it
is), with a comment per suggestion saying why it is there; ``--json`` prints the suggestions
as a JSON list instead, best first. See docs/suggest.md.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from macrogen.asp import parse_program
from macrogen.asp.intervals import TooManyAtoms
from macrogen.commands._limits import (
    refuse_huge_horizon,
    refuse_huge_intervals,
    refuse_wrapped_integers,
)
from macrogen.commands._options import MAX_HORIZON, integer, seconds
from macrogen.domains import lower_bound
from macrogen.errors import InputError, MacrogenError, SourceLocation
from macrogen.fileio import Named, files_under, refuse_duplicates, refuse_overwriting, write_atomic
from macrogen.model import Domain
from macrogen.parse import load_domain
from macrogen.plan import MODES, load_program
from macrogen.spec import read_spec
from macrogen.suggest import (
    INSTANCE_SUFFIXES,
    PLAN_SUFFIXES,
    RANKINGS,
    PlanTrace,
    Suggestions,
    evaluate,
    instance_files,
    read_plans,
    render_spec,
    solve_plans,
    suggest,
    to_json,
)

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``suggest`` sub-command to ``sub``."""
    p = sub.add_parser(
        "suggest",
        help="suggest macros from solved plans or from the dependency graph",
        description="Suggest macros for ENCODING: sequences of steps frequent in solved plans "
        "(--plans, or --instances solved first), counted with their argument sharing; or, "
        "with neither, chains of the dependency graph with inferred bindings. Each suggestion "
        "is composed, its arity and ground size estimated, and ranked by a score that says "
        "why. The output is a macro specification that `macrogen compose` reads.",
    )
    p.add_argument("encoding", help="the encoding whose actions the macros compose")
    _source_options(p)
    _selection_options(p)
    _output_options(p)
    p.set_defaults(run=run)


def _source_options(p: argparse.ArgumentParser) -> None:
    """Where the plans come from (files, or instances solved first), and how to solve."""
    source = p.add_mutually_exclusive_group()
    source.add_argument(
        "--plans",
        action="append",
        metavar="PATH",
        help="plan JSON files (macrogen plan --json), or directories of them (repeatable)",
    )
    source.add_argument(
        "--instances",
        action="append",
        metavar="PATH",
        help="instance files, or directories of *.lp / *.asp, to solve first (repeatable)",
    )
    p.add_argument(
        "--add",
        action="append",
        default=[],
        metavar="FILE",
        help="one more encoding file for the planner, e.g. symmetry breaking (repeatable); "
        "the macros are composed over ENCODING alone",
    )
    p.add_argument(
        "--timeout",
        type=seconds,
        default=60.0,
        metavar="S",
        help="seconds per instance when solving (default 60)",
    )
    p.add_argument(
        "--start-horizon",
        default="auto",
        metavar="N|auto",
        help="the planner's first horizon (default auto: the domain's lower bound, else 0)",
    )
    p.add_argument("--mode", choices=MODES, default="incremental", help="the planner's mode")
    p.add_argument(
        "--save-plans",
        metavar="DIR",
        help="keep the plans found, one JSON file per instance, for --plans later",
    )


def _selection_options(p: argparse.ArgumentParser) -> None:
    """Which macros are kept and how they are ranked."""
    p.add_argument(
        "--max-length",
        type=integer(2, 16, "steps of one macro"),
        default=3,
        metavar="K",
        help="longest macro, in steps (default 3; at least 2)",
    )
    p.add_argument(
        "--iterated",
        action="store_true",
        help="also mine spans of up to K runs of one action each (a run: the action in "
        "consecutive steps), however long, and write a suggestion's runs as powers "
        "(changeAngle^3) when that form composes to the same macro",
    )
    p.add_argument(
        "--max-arity",
        type=integer(0, 10_000),
        default=None,
        metavar="A",
        help="leave out macros with more than A parameters after composition",
    )
    p.add_argument(
        "--min-count",
        type=integer(1, 10**9),
        default=2,
        metavar="N",
        help="leave out sequences occurring fewer than N times in the plans (default 2)",
    )
    p.add_argument(
        "--top", type=integer(1, 10_000), default=10, metavar="N", help="suggestions shown (10)"
    )
    p.add_argument(
        "--rank",
        choices=RANKINGS,
        default="alone",
        help="'alone': each by what it saves by itself (default); 'together': each by what it "
        "saves on top of those ranked above it, so that the top N make a set",
    )
    p.add_argument(
        "--ground-on",
        metavar="INSTANCE",
        help="the instance that ground sizes are estimated on (default with --instances: the "
        "largest instance file)",
    )
    p.add_argument(
        "--evaluate",
        metavar="SPEC",
        help="score the macros of SPEC on the plans instead (in its order), e.g. to compare "
        "them with the suggestions",
    )


def _output_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="a JSON list of suggestions, best first")
    p.add_argument("-o", "--out", metavar="FILE", help="write the specification (or JSON) here")
    p.add_argument(
        "--verbose",
        action="store_true",
        help="say on stderr what was left out and why, and how each instance went",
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


def _saved(args: argparse.Namespace) -> list[Named]:
    """The plan files that --save-plans will write (named as :func:`solve_plans` names them:
    like the instance, relative to the directory it was found in)."""
    if not args.save_plans or not args.instances:
        return []
    roots = [Path(p) for p in args.instances]
    out = []
    for inst in instance_files(args.instances):
        root = next((r for r in roots if r.is_dir() and inst.is_relative_to(r)), None)
        rel = inst.relative_to(root) if root is not None else Path(inst.name)
        out.append(Named("--save-plans", Path(args.save_plans) / rel.with_suffix(".json")))
    return out


def _refuse_aliases(args: argparse.Namespace) -> None:
    """Before any work: no input twice, no output over an input."""
    encodings = [Named.of("the encoding", args.encoding)]
    encodings += [Named.of("--add", f) for f in args.add]
    refuse_duplicates(encodings)
    inputs = [*encodings]
    inputs += files_under("a plan file (--plans)", args.plans or [], PLAN_SUFFIXES)
    inputs += files_under("an instance (--instances)", args.instances or [], INSTANCE_SUFFIXES)
    for option, value in (("--ground-on", args.ground_on), ("--evaluate", args.evaluate)):
        if value:
            inputs.append(Named.of(option, value))
    outputs = [Named.of("--out", args.out)] if args.out else []
    refuse_overwriting([*outputs, *_saved(args)], inputs)


def _ground_on(path: str, encodings: list[str]) -> str:
    """The instance of --ground-on, refused here if clingo could not read it."""
    if not Path(path).is_file():
        what = (
            "a directory, not an instance file" if Path(path).is_dir() else "no such instance file"
        )
        raise InputError(f"{what} (--ground-on)", SourceLocation(path))
    parse_program([path])  # unreadable, not text, not ASCII or not ASP: one located line
    _refuse_misread_instances(encodings, [path])
    return path


def _refuse_misread_instances(encodings: list[str], files: list[str]) -> None:
    """Instances to solve or ground on: integers clingo would wrap, a horizon constant that
    would ground without end (both run clingo in this process)."""
    refuse_wrapped_integers(files)
    try:
        horizon = load_program(encodings, files[:1]).tm.horizon
    except TooManyAtoms:
        raise
    except MacrogenError:
        return  # solving them says what is wrong
    if horizon is not None:
        refuse_huge_horizon(files, [horizon])
        refuse_huge_intervals([*encodings, *files], horizon)


def _plans(
    args: argparse.Namespace, domain: Domain, ground_on: str | None
) -> tuple[list[PlanTrace] | None, list[str], str | None]:
    """The plans to learn from (read, or solved first; ``None``: neither was given), the
    notes on them, and the instance ground sizes are estimated on."""
    if args.plans:
        plans, notes = read_plans(args.plans, domain)
        if not plans:
            raise InputError(f"{', '.join(args.plans)}: no solved plan in the plan files")
        return plans, notes, ground_on
    if not args.instances:
        return None, [], ground_on
    files = instance_files(args.instances)
    if ground_on is None:
        ground_on = _ground_on(str(max(files, key=lambda f: f.stat().st_size)), [args.encoding])

    def progress(instance: str, status: str) -> None:
        if args.verbose:
            print(f"% {instance}: {status}", file=sys.stderr)

    plans, notes = solve_plans(
        [args.encoding, *args.add],
        args.instances,
        timeout=args.timeout,
        start_horizon=_start(args.start_horizon),
        mode=args.mode,
        save_dir=args.save_plans,
        on_result=progress,
        lower_bound=lower_bound,
    )
    if not plans:
        raise InputError(
            f"{', '.join(args.instances)}: no instance was solved within {args.timeout:g} s, "
            "so there are no plans to learn from"
        )
    return plans, notes, ground_on


def run(args: argparse.Namespace) -> int:
    if args.evaluate is not None and not (args.plans or args.instances):
        raise InputError("--evaluate scores macros on plans: give --plans or --instances")
    if args.iterated and not (args.plans or args.instances):
        raise InputError("--iterated mines the runs of plans: give --plans or --instances")
    if args.iterated and args.evaluate is not None:
        raise InputError("--iterated suggests macros; --evaluate scores a given spec: use one")
    _refuse_aliases(args)
    refuse_wrapped_integers([args.encoding, *args.add])
    if args.instances:
        paths = [str(f) for f in instance_files(args.instances)]
        _refuse_misread_instances([args.encoding, *args.add], paths)
    domain = load_domain([args.encoding])
    ground_on: str | None = args.ground_on
    if ground_on is not None:
        ground_on = _ground_on(ground_on, [args.encoding])
    plans, notes, ground_on = _plans(args, domain, ground_on)
    if args.evaluate is not None:
        assert plans is not None  # --evaluate needs --plans or --instances, checked above
        result = evaluate(domain, plans, read_spec(args.evaluate), ground_on=ground_on)
    else:
        result = suggest(
            domain,
            plans,
            max_length=args.max_length,
            max_arity=args.max_arity,
            min_count=args.min_count,
            top=args.top,
            ground_on=ground_on,
            rank=args.rank,
            iterated=args.iterated,
        )
    for note in notes:
        print(f"macrogen suggest: {note}", file=sys.stderr)
    if args.verbose:
        _report_dropped(result)
    text = json.dumps(to_json(result), indent=1) + "\n" if args.json else render_spec(result)
    if args.out:
        write_atomic(args.out, text)
        n = len(result.suggestions)
        print(f"wrote {args.out}: {n} suggestion{'s' if n != 1 else ''}")
    else:
        sys.stdout.write(text)
    return 0


def _report_dropped(result: Suggestions) -> None:
    for d in result.dropped:
        print(f"% left out {' ; '.join(d.steps)}: {d.reason}\n%   {d.spec}", file=sys.stderr)
