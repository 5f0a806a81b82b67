"""``macrogen report``: the coverage and PAR10 tables and a cactus plot from a results store.

See docs/cli-bench.md.
"""

from __future__ import annotations

import argparse
import sys

from macrogen.bench.store import Record, Store
from macrogen.commands._options import seconds
from macrogen.errors import InputError
from macrogen.fileio import Named, refuse_overwriting, store_files, write_atomic
from macrogen.report import (
    FORMATS,
    cactus_figure,
    cactus_series,
    render,
    save_cactus,
    select_records,
    summarise,
)

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "report",
        help="coverage, PAR10 and median tables, and a cactus plot, from a results store",
        description="The study's two tables (PAR10 with a 10 x timeout penalty, and coverage): "
        "one row per number of links, one column per encoding, one table per number of "
        "angles; a third table of the median time of the solved runs; and a cactus plot. "
        "Every figure is computed from the stored rows.",
    )
    parser.add_argument(
        "--db", default="results.sqlite", metavar="FILE", help="default %(default)s"
    )
    parser.add_argument(
        "--format",
        default="markdown",
        metavar="FORMAT",
        help=" | ".join(FORMATS) + " (default markdown)",
    )
    parser.add_argument("--output", metavar="FILE", help="write the tables here, not stdout")
    parser.add_argument("--plot", metavar="FILE", help="cactus plot (.png, .pdf, .svg, ...)")
    parser.add_argument("--log-y", action="store_true", help="logarithmic time axis")
    parser.add_argument(
        "--encodings",
        metavar="NAME,...",
        help="these encodings, in this order (default: all, in the order first benchmarked)",
    )
    parser.add_argument(
        "--scatter",
        metavar="A,B",
        help="compare two encodings instance by instance: times and plan-length ratios B/A "
        "(markdown, csv, json) instead of the tables; --plot draws the scatter plot",
    )
    parser.add_argument("--mode", help="only runs of this planning mode")
    parser.add_argument("--timeout", type=seconds, metavar="S", help="only runs with this timeout")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.format not in FORMATS:
        raise InputError(f"unknown format {args.format!r} (expected one of {', '.join(FORMATS)})")
    outputs = [
        Named.of(option, path)
        for option, path in (("--output", args.output), ("--plot", args.plot))
        if path
    ]
    refuse_overwriting(outputs, store_files("the results store (--db)", args.db))
    wanted = [n.strip() for n in args.encodings.split(",") if n.strip()] if args.encodings else None
    if args.scatter:
        wanted = [n.strip() for n in args.scatter.split(",") if n.strip()]
    with Store.open_existing(args.db) as store:
        records, order = store.records(), store.encoding_order()
    columns, chosen, notes = select_records(
        records, order, encodings=wanted, mode=args.mode, timeout=args.timeout
    )
    if args.scatter:
        return _scatter(args, chosen, notes)
    summary = summarise(chosen, columns, notes)
    text = render(summary, args.format)
    if args.plot:
        figure = cactus_figure(cactus_series(chosen, columns), summary.timeouts, log_y=args.log_y)
        save_cactus(figure, args.plot)
    for note in summary.notes:
        print(f"macrogen report: note: {note}", file=sys.stderr)
    if args.output:
        write_atomic(args.output, text)
    else:
        sys.stdout.write(text)
    return 0


def _scatter(args: argparse.Namespace, chosen: list[Record], notes: list[str]) -> int:
    from macrogen.report_plots import report_hook

    text, figure, more = report_hook(chosen, args.scatter, args.format)
    if args.plot:
        save_cactus(figure(), args.plot)
    for note in [*notes, *more]:
        print(f"macrogen report: note: {note}", file=sys.stderr)
    if args.output:
        write_atomic(args.output, text)
    else:
        sys.stdout.write(text)
    return 0
