"""``macrogen planfile``: a plan between macrogen's JSON and a PDDL plan file, either way."""

from __future__ import annotations

import argparse
import json
import sys

from macrogen.commands._options import add_dialect_option
from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import Named, read_text, refuse_duplicates, refuse_overwriting, write_atomic
from macrogen.model import Expansion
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
    p.add_argument(
        "-o", "--out", required=True, metavar="OUT", help="where to write the other form"
    )
    p.add_argument(
        "--expand",
        action="store_true",
        help="to PDDL: write a macro step as its simple steps (a plan of the base domain)",
    )
    p.add_argument(
        "--domain",
        metavar="MACROS.pddl",
        help="from PDDL: the plan is over MACROS.pddl, a domain that 'macrogen compose' "
        "composed on the export of ENCODING; its macro steps are their steps (by the specs at "
        "the top of MACROS.pddl), and OUT is a plan of ENCODING",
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
    inputs += [Named.of("--domain", args.domain)] if args.domain is not None else []
    inputs += [Named.of("an instance", f) for f in args.instance]
    refuse_duplicates(inputs)
    refuse_overwriting([Named.of("--out", args.out)], inputs)
    dialects = dialect_names(args.dialect)
    export = export_encoding([args.encoding], args.instance, dialects)
    program = load_program([args.encoding], args.instance, dialects)
    offset = first_step(export.domain)
    is_json = read_text(args.plan, "plan file").lstrip()[:1] in ("[", "{")
    if is_json:
        if args.domain is not None:
            raise InputError("--domain is for a PDDL plan over a composed domain")
        actions = {name: arity - 1 for (name, arity) in program.actions}
        steps = steps_of(read_plan_file(args.plan, actions).steps, program, args.plan)
        replay_steps(program, steps, offset)
        write_atomic(args.out, pddl_plan_text(steps, export, expand=args.expand))
        sys.stdout.write(f"{len(steps)} steps replayed on {args.encoding}; wrote {args.out}\n")
        return 0
    if args.expand:
        raise InputError("--expand is for a JSON plan written as PDDL (JSON keeps both forms)")
    macros = _macros(args.domain)
    steps = read_pddl_plan(args.plan, export, program, macros)
    replayed = replay_steps(program, steps, offset)
    stats: dict[str, object] = {"from": args.plan, "expansion_replayed": replayed}
    if args.domain is not None:
        stats["macro_domain"] = args.domain
        lines = read_text(args.plan, "PDDL plan").splitlines()
        stats["pddl_length"] = sum(1 for x in lines if x.split(";", 1)[0].strip())
    plan = Plan(
        PlanStatus.SOLVED, False, len(steps), tuple(steps), stats, None, offset + len(steps)
    )
    write_atomic(args.out, json.dumps(plan.to_json(), indent=1) + "\n")
    sys.stdout.write(f"{len(steps)} steps replayed on {args.encoding}; wrote {args.out}\n")
    return 0


def _macros(domain: str | None) -> dict[str, Expansion] | None:
    """The macros of the composed PDDL domain ``domain`` (None without one)."""
    from macrogen.pddl.header import header_expansions

    if domain is None:
        return None
    macros = header_expansions(domain)
    if not macros:
        raise InputError(
            "no macros at the top of this domain: --domain takes a PDDL domain that "
            "'macrogen compose' wrote (its macros' specs as ';' comments)",
            SourceLocation(domain, 1, 1),
        )
    return macros
