"""Benchmarks: every (encoding, instance) pair planned in its own process, results in SQLite.

- :mod:`macrogen.bench.tasks`: encodings (``NAME=PATH[+PATH],...``), instances
  (``DIR/<family>/*.lp``, e.g. ``DIR/<links>_<angles>/*.lp``), settings and the pairs;
- :mod:`macrogen.bench.runner`: the planner's command line, one run under limits, a pool;
- :mod:`macrogen.bench.store`: the SQLite store, one row per finished run, and the claims
  that let several processes share one store;
- :mod:`macrogen.bench.slurm`: a Slurm job array and the merge of its results.

:func:`run_benchmark` is what ``macrogen bench`` does on one machine (several of them may
run on one store at once: they share the pairs).
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass

from macrogen.bench.runner import (
    DEFAULT_PLANNER,
    TERM_GRACE_S,
    Environment,
    RunResult,
    current_environment,
    planner_command,
    record_for,
    run_task,
    run_tasks,
)
from macrogen.bench.store import STATUSES, Record, Store
from macrogen.bench.tasks import (
    Encoding,
    Instance,
    RunKey,
    Settings,
    Task,
    discover_instances,
    make_tasks,
    parse_encodings,
    sha256_file,
)
from macrogen.errors import InputError

__all__ = [
    "DEFAULT_PLANNER",
    "STATUSES",
    "BenchSummary",
    "Encoding",
    "Environment",
    "Instance",
    "Record",
    "RunResult",
    "Settings",
    "Store",
    "Task",
    "current_environment",
    "discover_instances",
    "make_tasks",
    "parse_encodings",
    "pending_tasks",
    "planner_command",
    "record_for",
    "run_benchmark",
    "run_task",
    "run_tasks",
]


# A claim is stale, and another process takes the pair over, this long after the longest
# a run may take (its timeout, the runner's grace, the stop's grace): its process is gone.
CLAIM_MARGIN_S = 60.0


@dataclass(frozen=True)
class BenchSummary:
    """What one benchmark invocation did: pairs in all, pairs skipped (stored before it
    started), pairs that another process ran or runs, statuses of the runs, and the first
    run that ended in error."""

    pairs: int
    skipped: int
    statuses: dict[str, int]
    elsewhere: int = 0
    first_error: Record | None = None
    changed: int = 0  # not stored: a file of the pair changed after the benchmark began

    @property
    def ran(self) -> int:
        return sum(self.statuses.values())

    def __str__(self) -> str:
        counts = ", ".join(f"{self.statuses.get(s, 0)} {s}" for s in STATUSES)
        other = f", {self.elsewhere} run by another process" if self.elsewhere else ""
        changed = (
            f"; {self.changed} not stored: a file changed during the benchmark (run it again)"
            if self.changed
            else ""
        )
        return (
            f"{self.pairs} pairs, {self.skipped} already stored{other}, {self.ran} run: "
            f"{counts}{changed}"
        )


def pending_tasks(
    tasks: Iterable[Task], stored: Mapping[RunKey, str], retry: Iterable[str] = ()
) -> list[Task]:
    """The tasks to run: those not stored, and those stored with a status in ``retry``."""
    again = set(retry)
    return [t for t in tasks if t.key not in stored or stored[t.key] in again]


def run_benchmark(
    store: Store,
    encodings: Sequence[Encoding],
    instances: Sequence[Instance],
    settings: Settings,
    *,
    jobs: int = 1,
    planner: Sequence[str] = DEFAULT_PLANNER,
    retry: Iterable[str] = (),
    progress: bool | None = None,
    on_record: Callable[[Record], None] | None = None,
) -> BenchSummary:
    """Run every pair not in ``store`` yet, writing each row as its run ends.

    Each pair is claimed in the store just before it starts, so that another benchmark on the
    same store (or a resumed one) never runs it too; the claims left when this returns or
    raises are dropped.
    """
    store.register_encodings(e.name for e in encodings)
    tasks = make_tasks(encodings, instances, settings)
    run = _Session(store, settings, on_record)
    todo = pending_tasks(tasks, {k: status for k, (status, _) in run.stored.items()}, retry)
    skipped = len(tasks) - len(todo)
    try:
        run_tasks(
            todo,
            run.keep,
            jobs=jobs,
            planner=planner,
            progress=progress,
            skipped=skipped,
            claim=run.claim,
        )
        # a pair another process claimed is not done until it is stored: wait for it, or
        # run it here when that process has stopped without storing it
        run.elsewhere += _wait_for_others(
            store, run.deferred, run.stored, run.claim, run.keep, planner
        )
    finally:
        store.release_claims()
    first_error = next(iter(run.errors), None)
    return BenchSummary(
        len(tasks), skipped, dict(run.statuses), run.elsewhere, first_error, len(run.changed)
    )


class _Session:
    """One benchmark's bookkeeping: what it claims, what it stores, what it leaves."""

    def __init__(
        self, store: Store, settings: Settings, on_record: Callable[[Record], None] | None
    ) -> None:
        self.store = store
        self.stored = store.stored()
        self.env = current_environment()
        self.on_record = on_record
        self.stale_after = settings.timeout + settings.grace + TERM_GRACE_S + CLAIM_MARGIN_S
        self.statuses: Counter[str] = Counter()
        self.elsewhere = 0
        self.errors: list[Record] = []
        self.deferred: list[Task] = []  # claimed by another process when their turn came
        self.changed: set[RunKey] = set()

    def claim(self, task: Task) -> bool:
        if not _unchanged(task):
            self.changed.add(task.key)  # hashed when the benchmark began: another pair now
            return False
        row = self.stored.get(task.key)
        replaceable = row[1] if row else None
        if self.store.claim(task.key, stale_after=self.stale_after, replaceable=replaceable):
            return True
        self.deferred.append(task)
        return False

    def keep(self, task: Task, result: RunResult) -> None:
        if not _unchanged(task):
            self.changed.add(task.key)  # edited while it ran: the row would name the old files
            return
        record = record_for(task, result, self.env)
        if not self.store.put(record, replace=task.key in self.stored):
            self.elsewhere += 1  # stored meanwhile by another writer (a --collect): theirs kept
            return
        self.statuses[record.status] += 1
        if record.status == "error" and not self.errors:
            self.errors.append(record)
        if self.on_record is not None:
            self.on_record(record)


def _unchanged(task: Task) -> bool:
    """The files of ``task`` still have the digests it was made with."""
    try:
        now = tuple(sha256_file(p) for p in task.encoding.files)
        instance = sha256_file(task.instance.path)
    except InputError:
        return False
    return now == task.encoding.file_hashes and instance == task.instance.sha256


_POLL_S = 0.5


def _wait_for_others(
    store: Store,
    deferred: list[Task],
    stored: dict[RunKey, tuple[str, int]],
    claim: Callable[[Task], bool],
    keep: Callable[[Task, RunResult], None],
    planner: Sequence[str],
) -> int:
    """Wait until every pair of ``deferred`` is stored by the process that claimed it, or
    taken over (its claim stale: that process died or overran) and run here. Returns how
    many the others stored."""
    theirs = 0
    while deferred:
        waiting, deferred[:] = list(deferred), []
        now = store.stored()
        for task in waiting:
            fresh = now.get(task.key)
            if fresh is not None and fresh != stored.get(task.key):
                theirs += 1  # stored (or stored again, for --retry) by its claimant
            elif claim(task):  # appends it to ``deferred`` again when still held
                run_tasks([task], keep, jobs=1, planner=planner, progress=False)
        if deferred:
            time.sleep(_POLL_S)
    return theirs
