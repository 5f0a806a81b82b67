"""``macrogen planfile``: a plan between macrogen's JSON and a PDDL plan file, either way."""

from __future__ import annotations

import argparse
import json
import sys

from macrogen.commands._options import add_dialect_option
from macrogen.errors import InputError
from macrogen.fileio import Named, read_text, refuse_duplicates, refuse_overwriting, write_atomic
from macrogen.parse import dialect_names


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "planfile",
        help="map a plan between macrogen's JSON and a PDDL plan file (either way)",
        description="Read PLAN, a PDDL plan file '(action obj ...)' over the domain that "
        "'macrogen export ENCODING INSTANCE' writes, or a plan in macrogen's JSON (macrogen "
        "plan --json), replay it on the encoding, and write it the other way to OUT: JSON for "
        "a PDDL plan (macro steps expanded by their %%@macro comments), a PDDL plan for JSON.",
    )
    p.add_argument("encoding", help="the encoding the plan is of")
    p.add_argument("instance", nargs="+", help="the instance file(s)")
    p.add_argument("--plan", required=True, metavar="PLAN", help="the plan to map")
    p.add_argument("--out", required=True, metavar="OUT", help="where to write the other form")
    p.add_argument(
        "--expand",
        action="store_true",
        help="to PDDL: write a macro step as its simple steps (a plan of the base domain)",
    )
    add_dialect_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from macrogen.domains.planfile import read_plan_file
    from macrogen.pddl.export import export_encoding
    from macrogen.pddl.plans import (
        first_step,
        pddl_plan_text,
        read_pddl_plan,
        replay_steps,
        steps_of,
    )
    from macrogen.plan.program import load_program
    from macrogen.plan.result import Plan, PlanStatus

    inputs = [Named.of("the encoding", args.encoding), Named.of("--plan", args.plan)]
    inputs += [Named.of("an instance", f) for f in args.instance]
    refuse_duplicates(inputs)
    refuse_overwriting([Named.of("--out", args.out)], inputs)
    dialects = dialect_names(args.dialect)
    export = export_encoding([args.encoding], args.instance, dialects)
    program = load_program([args.encoding], args.instance, dialects)
    offset = first_step(export.domain)
    is_json = read_text(args.plan, "plan file").lstrip()[:1] in ("[", "{")
    if is_json:
        actions = {name: arity - 1 for (name, arity) in program.actions}
        steps = steps_of(read_plan_file(args.plan, actions).steps, program)
        replay_steps(program, steps, offset)
        write_atomic(args.out, pddl_plan_text(steps, export, expand=args.expand))
        sys.stdout.write(f"{len(steps)} steps replayed on {args.encoding}; wrote {args.out}\n")
        return 0
    if args.expand:
        raise InputError("--expand is for a JSON plan written as PDDL (JSON keeps both forms)")
    steps = read_pddl_plan(args.plan, export, program)
    replayed = replay_steps(program, steps, offset)
    stats = {"from": args.plan, "expansion_replayed": replayed}
    plan = Plan(
        PlanStatus.SOLVED, False, len(steps), tuple(steps), stats, None, offset + len(steps)
    )
    write_atomic(args.out, json.dumps(plan.to_json(), indent=1) + "\n")
    sys.stdout.write(f"{len(steps)} steps replayed on {args.encoding}; wrote {args.out}\n")
    return 0
