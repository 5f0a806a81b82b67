"""Benchmarks on a Slurm cluster: a job array with one task per pair, then a merge.

:func:`emit_slurm` writes, into a directory of its own::

    tasks.jsonl   one JSON task per line; line i is array task i (from 1)
    job.sbatch    the job script (#SBATCH --array=1-N, --time, --mem)
    results/      where task i writes results/<i>.json (one store row as JSON)
    logs/         Slurm's output of each task

Each array task runs ``macrogen bench --run-task DIR --task-index i``
(:func:`run_array_task`), which plans its pair under the same limits as a local run and
writes its row atomically; a task whose result exists does nothing, so a requeued array is
safe. :func:`collect` merges the result files into a store, skipping rows already there.
"""

from __future__ import annotations

import json
import math
import shlex
import sys
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from macrogen.bench.runner import Environment, current_environment, record_for, run_task
from macrogen.bench.store import Record, Store
from macrogen.bench.tasks import Task
from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import read_text, write_atomic

__all__ = [
    "LOGS_DIR",
    "MEMORY_HEADROOM_MB",
    "RESULTS_DIR",
    "SCRIPT_FILE",
    "TASKS_FILE",
    "TIME_HEADROOM_S",
    "CollectSummary",
    "collect",
    "emit_slurm",
    "load_tasks",
    "result_path",
    "run_array_task",
    "slurm_time",
]

TASKS_FILE = "tasks.jsonl"
SCRIPT_FILE = "job.sbatch"
RESULTS_DIR = "results"
LOGS_DIR = "logs"
# Slurm's limits sit above the runner's, so that the runner's own limits are what a run meets.
MEMORY_HEADROOM_MB = 1024
TIME_HEADROOM_S = 120


def slurm_time(seconds: float) -> str:
    """A Slurm ``--time`` of at least ``seconds``, in whole minutes: ``D-HH:MM:SS``.

    >>> slurm_time(430)
    '0-00:08:00'
    """
    minutes = max(1, math.ceil(seconds / 60))
    days, rest = divmod(minutes, 24 * 60)
    return f"{days}-{rest // 60:02d}:{rest % 60:02d}:00"


def result_path(directory: Path, index: int) -> Path:
    return directory / RESULTS_DIR / f"{index}.json"


def _script(
    directory: Path,
    count: int,
    time_limit: str,
    memory_mb: int | None,
    python: str,
    sbatch_options: Sequence[str],
) -> str:
    d = directory.absolute()
    script = d / SCRIPT_FILE
    lines = [
        "#!/bin/bash",
        "# One array task per (encoding, instance) pair; written by `macrogen bench --emit-slurm`.",
        f"#   submit: sbatch {shlex.quote(str(script))}",
        f"#   merge:  macrogen bench --collect {shlex.quote(str(d))} --db results.sqlite",
        "# More tasks than the cluster's MaxArraySize: submit slices, tasks 1001-2000 with",
        "#   sbatch --array=1-1000 --export=ALL,MACROGEN_TASK_OFFSET=1000 job.sbatch",
        "#SBATCH --job-name=macrogen-bench",
        f"#SBATCH --array=1-{count}",
        f"#SBATCH --time={time_limit}",
    ]
    if memory_mb is not None:
        lines.append(f"#SBATCH --mem={memory_mb + MEMORY_HEADROOM_MB}M")
    lines += [
        "#SBATCH --cpus-per-task=1",
        f"#SBATCH --output={d / LOGS_DIR}/%A_%a.log",
        *(f"#SBATCH {option}" for option in sbatch_options),
        "set -euo pipefail",
        "index=$(( SLURM_ARRAY_TASK_ID + ${MACROGEN_TASK_OFFSET:-0} ))",
        f"exec {shlex.quote(python)} -m macrogen bench --run-task {shlex.quote(str(d))} "
        '--task-index "$index"',
    ]
    return "\n".join(lines) + "\n"


def emit_slurm(
    tasks: Sequence[Task],
    directory: str | Path,
    planner: Sequence[str],
    *,
    python: str = sys.executable,
    sbatch_options: Sequence[str] = (),
) -> Path:
    """Write the job for ``tasks`` into ``directory`` (new or empty); return the script."""
    if not tasks:
        raise InputError("nothing to run: every pair is in the store already")
    d = Path(directory)
    if d.exists() and (not d.is_dir() or any(d.iterdir())):
        raise InputError("the Slurm directory must be new or empty", SourceLocation(str(d)))
    for sub in (d, d / RESULTS_DIR, d / LOGS_DIR):
        sub.mkdir(parents=True, exist_ok=True)
    lines = [json.dumps({"planner": list(planner), **t.to_json()}) for t in tasks]
    write_atomic(d / TASKS_FILE, "\n".join(lines) + "\n")
    s = tasks[0].settings
    time_limit = slurm_time(s.timeout + s.grace + TIME_HEADROOM_S)
    text = _script(d, len(tasks), time_limit, s.memory_mb, python, sbatch_options)
    script = d / SCRIPT_FILE
    write_atomic(script, text)
    script.chmod(0o755)
    return script


def _parse_task(line: str, path: Path, number: int) -> tuple[Task, list[str]]:
    try:
        data: dict[str, Any] = json.loads(line)
        planner = [str(word) for word in data.pop("planner")]
    except (ValueError, KeyError, TypeError, AttributeError):
        raise InputError("not a macrogen Slurm task", SourceLocation(str(path), number)) from None
    return Task.from_json(data, f"{path}:{number}"), planner


def _task_lines(directory: Path) -> tuple[Path, list[str]]:
    path = directory / TASKS_FILE
    return path, read_text(path, "Slurm tasks file").splitlines()


def load_tasks(directory: str | Path) -> list[tuple[Task, list[str]]]:
    """The tasks of a job directory with their planner commands, in index order (from 1)."""
    path, lines = _task_lines(Path(directory))
    return [_parse_task(line, path, n) for n, line in enumerate(lines, start=1)]


def _one_task(directory: Path, index: int) -> tuple[Task, list[str]]:
    path, lines = _task_lines(directory)
    if not 1 <= index <= len(lines):
        raise InputError(f"no task {index} (the job has {len(lines)})", SourceLocation(str(path)))
    return _parse_task(lines[index - 1], path, index)


def run_array_task(
    directory: str | Path, index: int, env: Environment | None = None
) -> Path | None:
    """Run task ``index`` of a job and write its row; None if its result was there already."""
    d = Path(directory)
    target = result_path(d, index)
    if target.exists():
        return None
    task, planner = _one_task(d, index)
    result = run_task(task, planner, threading.Event())
    if result is None:
        return None
    record = record_for(task, result, env or current_environment())
    write_atomic(target, json.dumps(record.to_json(), indent=1) + "\n")
    return target


@dataclass(frozen=True)
class CollectSummary:
    """What :func:`collect` did: rows added, rows already stored, tasks with no result yet."""

    added: int
    present: int
    missing: tuple[int, ...]


def _read_record(path: Path) -> Record:
    try:
        data = json.loads(read_text(path, "result file"))
    except ValueError:
        raise InputError("not a JSON result file", SourceLocation(str(path))) from None
    if not isinstance(data, dict):
        raise InputError("not a macrogen result", SourceLocation(str(path)))
    return Record.from_mapping(data, str(path))


def collect(directory: str | Path, store: Store) -> CollectSummary:
    """Merge the result files of a job into ``store`` (each new row in its own transaction)."""
    d = Path(directory)
    tasks = load_tasks(d)
    order = dict.fromkeys(task.encoding.name for task, _ in tasks)
    store.register_encodings(order)
    added = present = 0
    missing = []
    for index, (task, _) in enumerate(tasks, start=1):
        path = result_path(d, index)
        if not path.exists():
            missing.append(index)
            continue
        record = _read_record(path)
        if record.key != task.key:
            raise InputError(f"the result is not that of task {index}", SourceLocation(str(path)))
        if store.put(record):
            added += 1
        else:
            present += 1
    return CollectSummary(added, present, tuple(missing))
