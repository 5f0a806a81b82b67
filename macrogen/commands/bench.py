"""``macrogen bench``: plan every (encoding, instance) pair under limits, rows into SQLite.

Four forms: a local run (``--jobs`` cores), ``--emit-slurm DIR`` (a job array instead),
``--collect DIR`` (merge a job's results into the store), and ``--run-task DIR`` (what each
array task runs). See docs/cli-bench.md.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path

from macrogen.bench import (
    DEFAULT_PLANNER,
    STATUSES,
    BenchSummary,
    Encoding,
    Instance,
    Record,
    Settings,
    Store,
    discover_instances,
    make_tasks,
    parse_encodings,
    pending_tasks,
    run_benchmark,
)
from macrogen.bench.slurm import (
    RESULTS_DIR,
    SCRIPT_FILE,
    TASKS_FILE,
    collect,
    emit_slurm,
    run_array_task,
)
from macrogen.bench.tasks import MODES, RunKey
from macrogen.commands._options import integer, memory_mb, non_negative_seconds, seconds
from macrogen.errors import InputError
from macrogen.fileio import Named, files_under, refuse_overwriting, store_files

__all__ = ["register", "run"]

DEFAULT_DB = "results.sqlite"


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "bench",
        help="benchmark encodings on instances (time and memory limits, SQLite store)",
        description="Plan every (encoding, instance) pair in its own process under time and "
        "memory limits and store each result in SQLite as it finishes; an interrupted run "
        "resumes where it stopped. Exit status 1 when a run ended in error.",
    )
    what = parser.add_argument_group("what to run")
    what.add_argument(
        "--encodings",
        action="append",
        metavar="NAME=PATH[+PATH],...",
        help="named encodings; '+' joins files into one encoding (the first is the main one)",
    )
    what.add_argument(
        "--instances",
        action=_Once,
        metavar="DIR",
        help="DIR/<links>_<angles>/*.lp or *.asp",
    )
    _how_options(parser.add_argument_group("how"))
    _slurm_options(parser.add_argument_group("Slurm"))
    parser.set_defaults(run=run)


def _how_options(how: argparse._ArgumentGroup) -> None:
    """The limits and the planner of each run, and the store."""
    how.add_argument("--timeout", type=seconds, default=300.0, metavar="S", help="default 300")
    how.add_argument(
        "--memory-limit",
        type=memory_mb,
        default="16384",
        metavar="MB",
        help="address-space limit per run (16384, 512MB, 16GB), default 16384; 0 for none",
    )
    how.add_argument(
        "--grace",
        type=non_negative_seconds,
        default=10.0,
        metavar="S",
        help="the runner kills a planner still running at timeout + S (default 10)",
    )
    how.add_argument(
        "--jobs", type=integer(1, 1024), default=1, metavar="N", help="runs at a time (default 1)"
    )
    how.add_argument("--mode", default="restart", help=f"{' | '.join(MODES)} (default restart)")
    how.add_argument(
        "--plan-args",
        default="",
        metavar="ARGS",
        help='extra planner options, one string: --plan-args "--start-horizon auto"',
    )
    how.add_argument(
        "--planner",
        metavar="CMD",
        help="planner command (default: this Python's `-m macrogen plan`)",
    )
    how.add_argument(
        "--retry",
        default="",
        metavar="STATUS,...",
        help="run again the stored pairs with these statuses (e.g. error,memout)",
    )
    how.add_argument("--db", default=DEFAULT_DB, metavar="FILE", help=f"default {DEFAULT_DB}")
    how.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bar (default: when stderr is a terminal)",
    )


def _slurm_options(slurm: argparse._ArgumentGroup) -> None:
    """A run as a Slurm job array."""
    forms = slurm.add_mutually_exclusive_group()
    forms.add_argument("--emit-slurm", metavar="DIR", help="write a job array instead of running")
    forms.add_argument("--collect", metavar="DIR", help="merge a job's results into --db")
    forms.add_argument("--run-task", metavar="DIR", help="run one array task (the job does this)")
    slurm.add_argument(
        "--task-index",
        type=integer(1, 10**9),
        metavar="I",
        help="with --run-task (default: $SLURM_ARRAY_TASK_ID + $MACROGEN_TASK_OFFSET)",
    )
    slurm.add_argument(
        "--sbatch",
        action="append",
        default=[],
        metavar="OPTION",
        help="with --emit-slurm: an extra #SBATCH line, e.g. --sbatch=--partition=long",
    )


# ---------------------------------------------------------------------------------------------


class _Once(argparse.Action):
    """An option given at most once: a second --instances would silently replace the
    first."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: object,
        option_string: str | None = None,
    ) -> None:
        if getattr(namespace, self.dest, None) is not None:
            parser.error(f"{option_string} is given twice: give one directory")
        setattr(namespace, self.dest, values)


def _split(text: str, what: str) -> list[str]:
    try:
        return shlex.split(text)
    except ValueError as exc:
        raise InputError(f"cannot read {what} {text!r}: {exc}") from None


# the benchmark's own options: a --plan-args copy would override them in the planner while
# the store records the benchmark's (a row that says 300 s of a run limited to 1000 s)
_OWN_OPTIONS = ("--timeout", "--memory-limit", "--mode", "--json")


def _settings(args: argparse.Namespace) -> Settings:
    planner_args = tuple(_split(args.plan_args, "--plan-args"))
    for word in planner_args:
        if word.split("=", 1)[0] in _OWN_OPTIONS:
            raise InputError(
                f"--plan-args: {word.split('=', 1)[0]} is the benchmark's own option: "
                "give it to bench itself"
            )
    return Settings(args.timeout, args.memory_limit, args.mode, planner_args, args.grace)


def _planner(args: argparse.Namespace) -> list[str]:
    if args.planner is None:
        return list(DEFAULT_PLANNER)
    words = _split(args.planner, "--planner")
    if not words:
        raise InputError("--planner is empty")
    return words


def _retry(text: str) -> list[str]:
    statuses = [s.strip() for s in text.split(",") if s.strip()]
    unknown = [s for s in statuses if s not in STATUSES]
    if unknown:
        raise InputError(f"unknown status {', '.join(unknown)} (statuses: {', '.join(STATUSES)})")
    return statuses


def _require(args: argparse.Namespace) -> None:
    if not args.encodings:
        raise InputError("--encodings NAME=PATH,... is required")
    if not args.instances:
        raise InputError("--instances DIR is required")


def _inputs(encodings: Sequence[Encoding], instances: Sequence[Instance]) -> list[Named]:
    files = [Named(f"encoding {e.name}", f) for e in encodings for f in e.files]
    return files + [Named("an instance", i.path) for i in instances]


def _first_error(summary: BenchSummary) -> str:
    record = summary.first_error
    if record is None:
        return ""
    return f"; the first, {record.encoding} on {record.instance}: {record.message}"


def _run_local(args: argparse.Namespace) -> int:
    _require(args)
    settings = _settings(args)
    encodings = parse_encodings(args.encodings)
    instances = discover_instances(args.instances)
    refuse_overwriting(
        store_files("the results store (--db)", args.db), _inputs(encodings, instances)
    )
    planner = _planner(args)
    retry = _retry(args.retry)
    kept: list[Record] = []
    with Store.create_or_open(args.db) as store:
        try:
            summary = run_benchmark(
                store,
                encodings,
                instances,
                settings,
                jobs=args.jobs,
                planner=planner,
                retry=retry,
                progress=args.progress,
                on_record=kept.append,
            )
        except KeyboardInterrupt:
            print(
                f"macrogen bench: kept {len(kept)} finished runs in {args.db}; "
                "the same command resumes",
                file=sys.stderr,
            )
            raise
    print(f"{summary} -> {args.db}")
    errors = summary.statuses.get("error", 0)
    if errors:
        runs = "run" if errors == 1 else "runs"
        print(
            f"macrogen bench: {errors} {runs} ended in error{_first_error(summary)} (every "
            "message and stderr_tail is in the store)",
            file=sys.stderr,
        )
    return 1 if errors else 0


def _emit(args: argparse.Namespace) -> int:
    _require(args)
    settings = _settings(args)
    encodings = parse_encodings(args.encodings)
    instances = discover_instances(args.instances)
    job = Path(args.emit_slurm)
    written = [Named.of("--emit-slurm", job / name) for name in (TASKS_FILE, SCRIPT_FILE)]
    refuse_overwriting(
        written, [*_inputs(encodings, instances), *store_files("the results store (--db)", args.db)]
    )
    tasks = make_tasks(encodings, instances, settings)
    stored: dict[RunKey, str] = {}
    if Path(args.db).exists():
        with Store.open_existing(args.db) as store:
            stored = dict(store.statuses())
    todo = pending_tasks(tasks, stored, _retry(args.retry))
    script = emit_slurm(todo, args.emit_slurm, _planner(args), sbatch_options=args.sbatch)
    skipped = len(tasks) - len(todo)
    noun = "task" if len(todo) == 1 else "tasks"
    print(f"{len(todo)} {noun} ({skipped} already in {args.db}) -> sbatch {script}")
    return 0


def _collect(args: argparse.Namespace) -> int:
    job = Path(args.collect)
    results = files_under("a result of --collect", [job / RESULTS_DIR], (".json",))
    read = [Named.of("the tasks of --collect", job / TASKS_FILE), *results]
    refuse_overwriting(store_files("the results store (--db)", args.db), read)
    with Store.create_or_open(args.db) as store:
        summary = collect(args.collect, store)
    print(f"{summary.added} rows added, {summary.present} already stored -> {args.db}")
    if summary.missing:
        shown = ", ".join(map(str, summary.missing[:20]))
        more = " ..." if len(summary.missing) > 20 else ""
        print(
            f"macrogen bench: {len(summary.missing)} "
            f"{'task has' if len(summary.missing) == 1 else 'tasks have'} no result yet: "
            f"{shown}{more}",
            file=sys.stderr,
        )
    return 0


def _task_index(args: argparse.Namespace) -> int:
    if args.task_index is not None:
        return int(args.task_index)
    try:
        index = int(os.environ["SLURM_ARRAY_TASK_ID"])
        offset = int(os.environ.get("MACROGEN_TASK_OFFSET", "0") or "0")
    except KeyError:
        raise InputError("--run-task needs --task-index or $SLURM_ARRAY_TASK_ID") from None
    except ValueError:
        raise InputError(
            "$SLURM_ARRAY_TASK_ID and $MACROGEN_TASK_OFFSET must be integers"
        ) from None
    return index + offset


def _run_task(args: argparse.Namespace) -> int:
    index = _task_index(args)
    written = run_array_task(args.run_task, index)
    print(f"task {index}: " + (f"-> {written}" if written else "result already there"))
    return 0


def run(args: argparse.Namespace) -> int:
    if args.collect:
        return _collect(args)
    if args.run_task:
        return _run_task(args)
    if args.emit_slurm:
        return _emit(args)
    return _run_local(args)
