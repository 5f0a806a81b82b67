"""``macrogen compose``: compose the macros of a spec and write the macro encoding."""

from __future__ import annotations

import argparse
import sys

from macrogen.commands._limits import refuse_wrapped_integers
from macrogen.describe import action_text
from macrogen.fileio import Named, refuse_duplicates, refuse_overwriting, write_atomic
from macrogen.pddl import is_pddl, pddl_outputs
from macrogen.pipeline import compile_macros


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "compose",
        help="compose macros and write the macro encoding",
        description="Compose the macros of SPEC over the actions of BASE (one or several "
        "files, e.g. saes.lp saes_symmetry.lp) with the published "
        "formulas and write the macro encoding (macros added to the simple actions, or "
        "replacing them with --only-macros), one-shot or multi-shot (--incremental).",
    )
    p.add_argument("base", nargs="+", help="the base encoding (several files: one program)")
    p.add_argument("spec", help="the macro specification")
    p.add_argument(
        "-o", "--out", required=True, metavar="OUT.lp", help="where to write the encoding"
    )
    p.add_argument("--only-macros", action="store_true", help="drop the simple actions")
    p.add_argument("--incremental", action="store_true", help="clingo's multi-shot form")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.add_argument(
        "--to",
        choices=["pddl", "asp"],
        help="for a PDDL base: write PDDL (default for OUT.pddl) or an ASP encoding (docs/pddl.md)",
    )
    p.add_argument(
        "--problem",
        action="append",
        metavar="PROBLEM.pddl",
        help="with --to asp: also write the problem's facts beside OUT as PROBLEM.lp",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    inputs = [Named.of("the base encoding", b) for b in args.base]
    inputs.append(Named.of("the macro specification", args.spec))
    refuse_duplicates(inputs)
    refuse_overwriting([Named.of("--out", args.out)], inputs)
    if not is_pddl(args.base):
        refuse_wrapped_integers(args.base)
    compiled = compile_macros(args.base, args.spec)
    if is_pddl(args.base) or is_pddl(args.out):  # PDDL in, PDDL or ASP out (docs/pddl.md)
        outputs = pddl_outputs(args, compiled.compositions)
    else:
        text = compiled.text(
            only_macros=args.only_macros, incremental=args.incremental, name=args.out
        )
        outputs = [(args.out, text)]
    for path, text in outputs:
        write_atomic(path, text)
    if not args.quiet:
        for c in compiled.compositions:
            sys.stdout.write(c.macro.spec_text() + "\n")
            for note in c.macro.notes:
                sys.stdout.write(f"  binding  {note}\n")
            sys.stdout.write(action_text(c.macro.schema, compiled.domain) + "\n\n")
        kind = "macros only" if args.only_macros else "macros added"
        conv = compiled.domain.convention
        multishot = getattr(conv, "multishot", None) is not None
        form = "multi-shot" if args.incremental or multishot else "one-shot"
        if str(conv) != "internal":
            form += f", in the encoding's convention ({conv})"
        n = len(compiled.compositions)
        sys.stdout.write(f"wrote {args.out}: {n} macro{'s' if n != 1 else ''}, {kind}, {form}\n")
    return 0
