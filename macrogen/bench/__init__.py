"""Benchmarks: every (encoding, instance) pair planned in its own process, results in SQLite.

- :mod:`macrogen.bench.tasks`: encodings (``NAME=PATH[+PATH],...``), instances
  (``DIR/<links>_<angles>/*.lp``), settings and the pairs;
- :mod:`macrogen.bench.runner`: the planner's command line, one run under limits, a pool;
- :mod:`macrogen.bench.store`: the SQLite store, one row per finished run;
- :mod:`macrogen.bench.slurm`: a Slurm job array and the merge of its results.

:func:`run_benchmark` is what ``macrogen bench`` does on one machine.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass

from macrogen.bench.runner import (
    DEFAULT_PLANNER,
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
)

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


@dataclass(frozen=True)
class BenchSummary:
    """What one benchmark invocation did: pairs in all, pairs skipped, statuses of the runs."""

    pairs: int
    skipped: int
    statuses: dict[str, int]

    @property
    def ran(self) -> int:
        return sum(self.statuses.values())

    def __str__(self) -> str:
        counts = ", ".join(f"{self.statuses.get(s, 0)} {s}" for s in STATUSES)
        return f"{self.pairs} pairs, {self.skipped} already stored, {self.ran} run: {counts}"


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
    """Run every pair not in ``store`` yet, writing each row as its run ends."""
    store.register_encodings(e.name for e in encodings)
    tasks = make_tasks(encodings, instances, settings)
    stored = store.statuses()
    todo = pending_tasks(tasks, stored, retry)
    env = current_environment()
    statuses: Counter[str] = Counter()

    def keep(task: Task, result: RunResult) -> None:
        record = record_for(task, result, env)
        store.put(record, replace=task.key in stored)
        statuses[record.status] += 1
        if on_record is not None:
            on_record(record)

    skipped = len(tasks) - len(todo)
    run_tasks(todo, keep, jobs=jobs, planner=planner, progress=progress, skipped=skipped)
    return BenchSummary(len(tasks), skipped, dict(statuses))
