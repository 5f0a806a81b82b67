"""``macrogen parse``: the action schemas of an encoding, as a table or as JSON."""

from __future__ import annotations

import argparse
import json
import sys

from macrogen.commands._limits import refuse_wrapped_integers
from macrogen.commands._options import add_dialect_option
from macrogen.describe import domain_json, domain_text
from macrogen.fileio import Named, refuse_duplicates, refuse_overwriting, write_atomic
from macrogen.graph import dependency_graph, to_dot
from macrogen.parse import dialect_names, load_domain


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "parse",
        help="read an encoding into action schemas",
        description="Read a time-indexed clingo encoding into action schemas: preconditions, "
        "add and delete effects, conditional effects, local constraints.",
    )
    p.add_argument("encoding", nargs="+", help="encoding file(s), read as one program")
    add_dialect_option(p)
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.add_argument(
        "--graph",
        action="store_true",
        help="print the dependency graph (which action achieves or clobbers what another needs)",
    )
    p.add_argument("--dot", metavar="FILE", help="write the dependency graph as Graphviz DOT")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    inputs = [Named.of("an encoding", f) for f in args.encoding]
    refuse_duplicates(inputs)
    if args.dot:
        refuse_overwriting([Named.of("--dot", args.dot)], inputs)
    refuse_wrapped_integers(args.encoding)
    domain = load_domain(args.encoding, dialect_names(args.dialect))
    graph = dependency_graph(domain) if (args.graph or args.dot) else None
    if args.dot and graph is not None:
        write_atomic(args.dot, to_dot(graph))
    if args.json:
        data = domain_json(domain)
        if graph is not None:
            data["graph"] = [
                {"from": a, "to": b, "achieves": d["achieves"], "clobbers": d["clobbers"]}
                for a, b, d in graph.edges(data=True)
            ]
        json.dump(data, sys.stdout, indent=1)
        sys.stdout.write("\n")
        return 0
    sys.stdout.write(domain_text(domain))
    if args.graph and graph is not None:
        sys.stdout.write("\ndependency graph (a -> b: a adds / deletes what b needs)\n")
        for a, b, d in sorted(graph.edges(data=True)):
            bits = [f"adds {x}" for x in sorted({x for x, _ in d["achieves"]})]
            bits += [f"deletes {x}" for x in sorted({x for x, _ in d["clobbers"]})]
            sys.stdout.write(f"  {a} -> {b}: {', '.join(bits)}\n")
    return 0
