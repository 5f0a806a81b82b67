"""``macrogen export``: the PDDL domain (and problem) of an ASP encoding (docs/pddl.md)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from macrogen.commands._options import add_dialect_option
from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import Named, refuse_duplicates, refuse_overwriting, write_atomic
from macrogen.parse import dialect_names


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "export",
        help="write the PDDL domain (and problem) of an encoding",
        description="Write DIR/domain.pddl, the PDDL domain of ENCODING, and with an instance "
        "DIR/problem.pddl: statics, comparisons and arithmetic of the encoding become static "
        "relations ground by clingo from the instance. What has no PDDL form is refused with "
        "its place, and nothing is written (docs/pddl.md).",
    )
    p.add_argument("encoding", help="the encoding")
    p.add_argument("instance", nargs="*", help="the instance file(s): one problem")
    p.add_argument(
        "--add",
        action="append",
        default=[],
        metavar="FILE",
        help="one more encoding file, read with the encoding (repeatable)",
    )
    p.add_argument("--pddl", required=True, metavar="DIR", help="where to write (made if missing)")
    add_dialect_option(p)
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from macrogen.pddl.export import export_encoding

    encoding = [args.encoding, *args.add]
    inputs = [Named.of("the encoding", f) for f in encoding]
    inputs += [Named.of("an instance", f) for f in args.instance]
    refuse_duplicates(inputs)
    out = Path(args.pddl)
    if out.exists() and not out.is_dir():
        raise InputError(
            "--pddl names a directory to write into, not a file", SourceLocation(args.pddl)
        )
    targets = [out / "domain.pddl", *([out / "problem.pddl"] if args.instance else [])]
    refuse_overwriting([Named.of("--pddl", t) for t in targets], inputs)
    from macrogen.commands.plan import checked_instances

    checked_instances(args.instance)  # an instance the domain refuses makes no problem
    export = export_encoding(encoding, args.instance, dialect_names(args.dialect))
    texts = [export.domain_text, *([export.problem_text or ""] if args.instance else [])]
    out.mkdir(parents=True, exist_ok=True)
    for target, text in zip(targets, texts, strict=True):
        write_atomic(target, text)
    if not args.quiet:
        for target in targets:
            sys.stdout.write(f"wrote {target}\n")
    return 0
