"""Running the planner on one pair in its own process, under time and memory limits.

The planner is a command (by default ``python -m macrogen plan``) that prints one JSON object
and exits 0 (solved), 1 (no plan up to the bound), 2 (bad input) or 3 (time out). The command
line is built by :func:`planner_command` only. Limits are enforced in the parent as well:

- time: the child gets ``--timeout S``; at ``S + grace`` the parent kills its process group
  (the child runs in a session of its own) and records ``timeout``;
- memory: ``RLIMIT_AS`` is set in the child before it starts (``preexec_fn``); a child that
  says ``memout``, dies of ``MemoryError`` or ``std::bad_alloc``, of ``SIGKILL`` under the
  limit, or cannot even load its program under the limit, is recorded as ``memout``;
- the child dies with the parent (``PR_SET_PDEATHSIG``, see :mod:`macrogen.processes`): a
  benchmark killed with ``kill -9`` takes its running planners with it;
- peak memory is the planner's own high-water mark (``VmHWM``, see :mod:`macrogen.memory`):
  the larger of what the planner reports in its stats and what the parent samples from
  ``/proc`` while it runs (None when the planner ended before either); ``wait4``'s
  ``ru_maxrss`` is used only where there is no ``/proc`` (it includes the parent's size at
  the fork). CPU times come from ``os.wait4``.

:func:`run_tasks` runs pairs on a thread pool (each thread waits on one subprocess) and hands
each result to a callback in the calling thread, which is the store's only writer in this
process; a ``claim`` callback, also called in that thread just before a pair starts, lets
the store hand each pair to one process only. On Ctrl-C or SIGTERM it stops the running
children (SIGTERM, then SIGKILL) and keeps what finished.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import platform
import re
import resource
import select
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections import deque
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass
from datetime import UTC, datetime
from enum import Enum
from typing import IO, Any

from tqdm import tqdm

from macrogen.bench.store import Record
from macrogen.bench.tasks import Task
from macrogen.errors import InputError
from macrogen.memory import peak_rss_kib
from macrogen.processes import die_with_parent

__all__ = [
    "DEFAULT_PLANNER",
    "EXIT_CODES",
    "STDERR_TAIL",
    "TERM_GRACE_S",
    "Environment",
    "RunResult",
    "Verdict",
    "classify",
    "current_environment",
    "planner_command",
    "record_for",
    "run_task",
    "run_tasks",
]

DEFAULT_PLANNER: tuple[str, ...] = (sys.executable, "-m", "macrogen", "plan")
# The planner's exit status for each status it prints (2, bad input, prints status "error").
EXIT_CODES = {"solved": 0, "no_plan": 1, "timeout": 3, "memout": 4}
STDERR_TAIL = 4000  # characters of stderr kept with each run
_TICK = 0.1  # how often a waiting thread looks at the stop flag (seconds)
TERM_GRACE_S = 2.0  # after SIGTERM, seconds before SIGKILL when stopping on Ctrl-C
_MEMORY_SIGNS = ("MemoryError", "bad_alloc")
# what a program says when it cannot even start under an address-space limit
_LOADER_SIGNS = ("failed to map segment", "annot allocate memory", "out of memory")
_LOCATED = re.compile(r"^\S+:\d+:\d+: ")


def planner_command(task: Task, planner: Sequence[str] = DEFAULT_PLANNER) -> list[str]:
    """The command line that plans ``task``: the one place where it is built."""
    enc = task.encoding
    cmd = [*planner, str(enc.files[0]), str(task.instance.path), "--json"]
    cmd += ["--timeout", _number(task.settings.timeout)]
    if enc.backend:
        cmd += ["--backend", "fd", "--fd-config", enc.backend]
    else:
        cmd += ["--mode", task.settings.mode]
    for extra in enc.files[1:]:
        cmd += ["--add", str(extra)]
    return [*cmd, *task.planner_args]


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else repr(float(value))


@dataclass(frozen=True)
class Environment:
    """Where runs happen: recorded with every row."""

    solver_version: str
    machine: str
    cpus: int
    platform: str
    python: str


def current_environment() -> Environment:
    import clingo

    return Environment(
        solver_version=str(clingo.__version__),
        machine=platform.node(),
        cpus=os.cpu_count() or 1,
        platform=platform.platform(),
        python=platform.python_version(),
    )


@dataclass(frozen=True)
class RunResult:
    """What one run of the planner gave, before it is tied to its task in a :class:`Record`."""

    status: str
    planner_status: str | None
    optimal: bool | None
    length: int | None
    plan: str | None
    ground_s: float | None
    solve_s: float | None
    planner_total_s: float | None
    horizons: int | None
    wall_s: float
    user_s: float
    sys_s: float
    peak_rss_kib: int | None
    exit_code: int | None
    message: str
    stderr_tail: str
    started_at: str
    finished_at: str


def record_for(task: Task, result: RunResult, env: Environment) -> Record:
    """The store row of ``task`` run with ``result`` on ``env``."""
    s = task.settings
    return Record(
        encoding=task.encoding.name,
        encoding_hash=task.encoding.sha256,
        encoding_files=task.encoding.files_json(),
        instance=task.instance.name,
        instance_path=str(task.instance.path),
        instance_hash=task.instance.sha256,
        family=task.instance.family,
        links=task.instance.links,
        angles=task.instance.angles,
        mode=task.mode,
        timeout_s=float(s.timeout),
        memory_limit_mb=s.memory_mb,
        grace_s=float(s.grace),
        planner_args=json.dumps(list(task.planner_args)),
        status=result.status,
        planner_status=result.planner_status,
        optimal=result.optimal,
        length=result.length,
        wall_s=result.wall_s,
        user_s=result.user_s,
        sys_s=result.sys_s,
        peak_rss_kib=result.peak_rss_kib,
        ground_s=result.ground_s,
        solve_s=result.solve_s,
        planner_total_s=result.planner_total_s,
        horizons=result.horizons,
        exit_code=result.exit_code,
        message=result.message,
        stderr_tail=result.stderr_tail,
        plan=result.plan,
        solver_version=env.solver_version,
        machine=env.machine,
        cpus=env.cpus,
        platform=env.platform,
        python=env.python,
        started_at=result.started_at,
        finished_at=result.finished_at,
    )


# ---------------------------------------------------------------------------------------------
# What a finished child means


@dataclass(frozen=True)
class Verdict:
    """A stored status, why (empty for a planner's own answer), and the planner's JSON."""

    status: str
    message: str
    payload: dict[str, Any] | None


def _payload(stdout: str) -> dict[str, Any] | None:
    """The planner's JSON object: all of stdout, or else its last non-empty line."""
    text = stdout.strip()
    lines = [line for line in text.splitlines() if line.strip()]
    candidates = [text, *lines[-1:]]
    for candidate in candidates:
        try:
            value = json.loads(candidate)
        except ValueError:
            continue
        if isinstance(value, dict) and isinstance(value.get("status"), str):
            return value
    return None


def _signal_name(code: int) -> str:
    try:
        return signal.Signals(-code).name
    except ValueError:
        return f"signal {-code}"


def classify(
    *,
    exit_code: int,
    killed: bool,
    stdout: str,
    stderr: str,
    wall_s: float,
    timeout: float,
    memory_limited: bool,
) -> Verdict:
    """The stored status of a finished child (``exit_code`` < 0: killed by that signal).

    ``killed`` says the parent killed it at the hard time limit. A planner's answer counts
    when its JSON status agrees with its exit status; an answer that came after the time limit
    is a time out.
    """
    payload = _payload(stdout)
    if killed:
        return Verdict("timeout", f"killed by the runner after {wall_s:.1f} s", payload)
    said = payload["status"] if payload else None
    if payload is not None and EXIT_CODES.get(str(said)) == exit_code:
        return _answer(payload, wall_s, timeout)
    if any(sign in stderr for sign in _MEMORY_SIGNS):
        return Verdict("memout", "out of memory (the planner reported it)", payload)
    if exit_code == -signal.SIGKILL and memory_limited:
        return Verdict("memout", "killed by SIGKILL under the memory limit", payload)
    if memory_limited and exit_code > 0 and any(sign in stderr for sign in _LOADER_SIGNS):
        return Verdict("memout", "the planner could not start under the memory limit", payload)
    if exit_code == 2:
        why = _reason(payload, stderr)
        return Verdict(
            "error", "the planner rejected its input" + (f": {why}" if why else ""), payload
        )
    if exit_code < 0:
        return Verdict("error", f"the planner died of {_signal_name(exit_code)}", payload)
    if payload is None:
        return Verdict("error", f"exit status {exit_code} without a JSON result", None)
    return Verdict(
        "error", f"the planner printed status {said!r} but exited with {exit_code}", payload
    )


def _reason(payload: dict[str, Any] | None, stderr: str) -> str:
    """The planner's own account of an error: the line of its JSON error, else the first
    ``file:line:col:`` line of its stderr, else its last line."""
    if payload is not None and payload.get("status") == "error":
        message = str(payload.get("message", ""))
        where = payload.get("location")
        if isinstance(where, dict) and where.get("file"):
            place = ":".join(str(where[k]) for k in ("file", "line", "column") if where.get(k))
            return f"{place}: {message}"
        if message:
            return message
    lines = [line.strip() for line in stderr.splitlines() if line.strip()]
    located = [line for line in lines if _LOCATED.match(line)]
    return (located or lines[-1:] or [""])[0]


def _answer(payload: dict[str, Any], wall_s: float, timeout: float) -> Verdict:
    status = str(payload["status"])
    if status == "memout":
        return Verdict("memout", str(payload.get("message") or "out of memory"), payload)
    if status == "solved" and not _is_int(payload.get("length")):
        return Verdict("error", "the planner said solved but gave no integer length", payload)
    if status in ("solved", "no_plan") and wall_s > timeout:
        return Verdict("timeout", f"answered {status} after the time limit", payload)
    return Verdict(status, "", payload)


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _float_or_none(value: object) -> float | None:
    if isinstance(value, int | float) and not isinstance(value, bool):
        return float(value)
    return None


# ---------------------------------------------------------------------------------------------
# Running one child


class _End(Enum):
    EXITED = "exited"
    DEADLINE = "deadline"
    STOPPED = "stopped"


def _child_limits(memory_mb: int | None) -> Callable[[], None]:
    """What the child runs before the planner: death with this process, the memory limit,
    and no core dumps."""
    parent = os.getpid()
    limit: int | None = None
    if memory_mb is not None:
        limit = memory_mb * 1024 * 1024
        _soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        if hard != resource.RLIM_INFINITY:
            limit = min(limit, hard)
    _soft_core, hard_core = resource.getrlimit(resource.RLIMIT_CORE)

    def set_limits() -> None:
        die_with_parent(parent)
        resource.setrlimit(resource.RLIMIT_CORE, (0, hard_core))
        if limit is not None:
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    return set_limits


def _pidfd(pid: int) -> int | None:
    try:
        return os.pidfd_open(pid)
    except (AttributeError, OSError):
        return None


def _exited_within(pid: int, fd: int | None, seconds: float) -> bool:
    """Whether the child has exited, waiting up to ``seconds``; it is not reaped."""
    if fd is not None:
        ready, _, _ = select.select([fd], [], [], max(seconds, 0.0))
        return bool(ready)
    if os.waitid(os.P_PID, pid, os.WEXITED | os.WNOHANG | os.WNOWAIT) is not None:
        return True
    time.sleep(min(max(seconds, 0.0), 0.01))
    return False


def _await_exit(
    pid: int, deadline: float, stop: threading.Event, peak: list[int] | None = None
) -> _End:
    """Wait for the child; ``peak`` (one number) keeps the largest ``VmHWM`` sampled."""
    fd = _pidfd(pid)
    try:
        while True:
            if peak is not None:
                sampled = peak_rss_kib(pid)
                if sampled is not None and sampled > peak[0]:
                    peak[0] = sampled
            left = deadline - time.monotonic()
            if _exited_within(pid, fd, min(left, _TICK)):
                return _End.EXITED
            if stop.is_set():
                return _End.STOPPED
            if time.monotonic() >= deadline:
                return _End.DEADLINE
    finally:
        if fd is not None:
            os.close(fd)


def _signal_group(pid: int, sig: int) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pid, sig)


def _stop_gently(pid: int) -> None:
    _signal_group(pid, signal.SIGTERM)
    if _await_exit(pid, time.monotonic() + TERM_GRACE_S, threading.Event()) is not _End.EXITED:
        _signal_group(pid, signal.SIGKILL)


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="milliseconds")


def _read_all(handle: IO[bytes]) -> str:
    handle.seek(0)
    return handle.read().decode("utf-8", errors="replace")


class _NoMemory(Exception):
    """The planner could not be started under the memory limit."""


def _spawn(
    cmd: Sequence[str], memory_mb: int | None, out: IO[bytes], err: IO[bytes]
) -> subprocess.Popen[bytes]:
    try:
        return subprocess.Popen(
            cmd,
            stdin=subprocess.DEVNULL,
            stdout=out,
            stderr=err,
            start_new_session=True,
            preexec_fn=_child_limits(memory_mb),
        )
    except OSError as exc:
        if memory_mb is not None and exc.errno in (errno.ENOMEM, errno.E2BIG):
            raise _NoMemory(str(exc.strerror)) from None
        raise InputError(f"cannot start the planner {cmd[0]!r}: {exc.strerror}") from None


def run_task(
    task: Task,
    planner: Sequence[str] = DEFAULT_PLANNER,
    stop: threading.Event | None = None,
) -> RunResult | None:
    """Plan ``task`` in a child process; ``None`` if ``stop`` was set while it ran.

    Raises :class:`InputError` if the planner cannot be started.
    """
    stop = stop or threading.Event()
    s = task.settings
    started = _now()
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        t0 = time.monotonic()
        try:
            child = _spawn(planner_command(task, planner), s.memory_mb, out, err)
        except _NoMemory as exc:
            return _unstarted(f"the planner could not start under the memory limit: {exc}", t0)
        sampled = [0]
        try:
            end = _await_exit(child.pid, t0 + s.timeout + s.grace, stop, sampled)
            wall = time.monotonic() - t0
        except BaseException:
            _stop_gently(child.pid)
            child.returncode = os.waitstatus_to_exitcode(os.wait4(child.pid, 0)[1])
            raise
        if end is _End.STOPPED:
            _stop_gently(child.pid)
        else:
            # At the deadline the planner is killed; after a normal exit, its stragglers are.
            _signal_group(child.pid, signal.SIGKILL)
        _, wait_status, usage = os.wait4(child.pid, 0)
        child.returncode = os.waitstatus_to_exitcode(wait_status)
        if end is _End.STOPPED:
            return None
        stdout, stderr = _read_all(out), _read_all(err)
    verdict = classify(
        exit_code=child.returncode,
        killed=end is _End.DEADLINE,
        stdout=stdout,
        stderr=stderr,
        wall_s=wall,
        timeout=s.timeout,
        memory_limited=s.memory_mb is not None,
    )
    return _result(verdict, child.returncode, wall, usage, stderr, started, sampled[0])


def _unstarted(message: str, t0: float) -> RunResult:
    now = _now()
    return RunResult(
        status="memout",
        planner_status=None,
        optimal=None,
        length=None,
        plan=None,
        ground_s=None,
        solve_s=None,
        planner_total_s=None,
        horizons=None,
        wall_s=time.monotonic() - t0,
        user_s=0.0,
        sys_s=0.0,
        peak_rss_kib=None,
        exit_code=None,
        message=message,
        stderr_tail="",
        started_at=now,
        finished_at=now,
    )


_HAVE_PROC = os.path.exists("/proc/self/status")


def _result(
    verdict: Verdict,
    exit_code: int,
    wall: float,
    usage: resource.struct_rusage,
    stderr: str,
    started: str,
    sampled_peak: int = 0,
) -> RunResult:
    payload = verdict.payload or {}
    raw_stats = payload.get("stats")
    stats: dict[str, Any] = raw_stats if isinstance(raw_stats, dict) else {}
    reported = stats.get("peak_rss_kib")
    peak = max(sampled_peak, reported if isinstance(reported, int) else 0)
    optimal = payload.get("optimal")
    length = payload.get("length")
    horizons = stats.get("horizons")
    return RunResult(
        status=verdict.status,
        planner_status=str(payload["status"]) if "status" in payload else None,
        optimal=optimal if isinstance(optimal, bool) else None,
        length=length if _is_int(length) else None,
        plan=json.dumps(payload["plan"]) if "plan" in payload else None,
        ground_s=_float_or_none(stats.get("ground_s")),
        solve_s=_float_or_none(stats.get("solve_s")),
        planner_total_s=_float_or_none(stats.get("total_s")),
        horizons=horizons if _is_int(horizons) else None,
        wall_s=wall,
        user_s=usage.ru_utime,
        sys_s=usage.ru_stime,
        # ru_maxrss counts this process's size at the fork: only where /proc cannot do better
        peak_rss_kib=peak or (None if _HAVE_PROC else int(usage.ru_maxrss)),
        exit_code=exit_code,
        message=verdict.message,
        stderr_tail=stderr[-STDERR_TAIL:],
        started_at=started,
        finished_at=_now(),
    )


# ---------------------------------------------------------------------------------------------
# Running many


class _Progress:
    """A tqdm bar: runs done of all, then how many solved, queued, and which are running."""

    def __init__(self, total: int, enabled: bool | None, skipped: int) -> None:
        shown = sys.stderr.isatty() if enabled is None else enabled
        desc = f"bench ({skipped} stored)" if skipped else "bench"
        self._bar = tqdm(total=total, desc=desc, unit="run", disable=not shown, file=sys.stderr)
        self._lock = threading.Lock()
        self._total = total
        self._running: list[str] = []
        self._done = 0
        self._solved = 0

    def started(self, task: Task) -> None:
        with self._lock:
            self._running.append(task.label)
            self._bar.set_postfix_str(self._postfix())

    def finished(self, task: Task, result: RunResult | None) -> None:
        with self._lock:
            if task.label in self._running:
                self._running.remove(task.label)
            if result is None:
                self._bar.set_postfix_str(self._postfix())
                return
            self._done += 1
            self._solved += result.status == "solved"
            self._bar.set_postfix_str(self._postfix(), refresh=False)
            self._bar.update(1)

    def elsewhere(self) -> None:
        """A task that another process runs or ran: it leaves this bar's total."""
        with self._lock:
            self._total -= 1
            self._bar.total = self._total
            self._bar.set_postfix_str(self._postfix())

    def _postfix(self) -> str:
        queued = self._total - self._done - len(self._running)
        shown = ", ".join(self._running[:3])
        more = len(self._running) - 3
        running = f"{shown} +{more}" if more > 0 else shown or "-"
        return f"solved {self._solved} | queued {queued} | running {running}"

    def close(self) -> None:
        self._bar.close()


def run_tasks(
    tasks: Sequence[Task],
    on_result: Callable[[Task, RunResult], None],
    *,
    jobs: int = 1,
    planner: Sequence[str] = DEFAULT_PLANNER,
    progress: bool | None = None,
    skipped: int = 0,
    claim: Callable[[Task], bool] | None = None,
) -> None:
    """Run every task, ``jobs`` at a time, calling ``on_result`` in this thread as each ends.

    ``claim`` (called in this thread just before a task would start) may refuse it: another
    process runs it or ran it. ``progress``: True shows the bar, False hides it, None shows
    it when stderr is a terminal. On KeyboardInterrupt (or SIGTERM's
    :class:`~macrogen.processes.Terminated`) the running children are stopped, the results
    that finished are still handed to ``on_result``, and the interrupt is raised again.
    """
    stop = threading.Event()
    bar = _Progress(len(tasks), progress, skipped)

    def work(task: Task) -> RunResult | None:
        if stop.is_set():
            return None
        bar.started(task)
        result = None
        try:
            result = run_task(task, planner, stop)
        finally:
            bar.finished(task, result)
        return result

    queue = deque(tasks)
    pool = ThreadPoolExecutor(max_workers=max(1, jobs), thread_name_prefix="bench")
    pending: dict[Future[RunResult | None], Task] = {}

    def start_more() -> None:
        while len(pending) < max(1, jobs) and queue:
            task = queue.popleft()
            if claim is not None and not claim(task):
                bar.elsewhere()
                continue
            pending[pool.submit(work, task)] = task

    try:
        start_more()
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                _deliver(pending.pop(future), future, on_result)
            start_more()
    except BaseException:
        _stop(stop, pool, pending, on_result)
        raise
    finally:
        pool.shutdown(wait=True)
        bar.close()


def _stop(
    stop: threading.Event,
    pool: ThreadPoolExecutor,
    pending: dict[Future[RunResult | None], Task],
    on_result: Callable[[Task, RunResult], None],
) -> None:
    """Stop the running children, and hand over the results that finished meanwhile."""
    stop.set()
    pool.shutdown(wait=True, cancel_futures=True)
    for future, task in pending.items():
        if future.done() and not future.cancelled() and future.exception() is None:
            _deliver(task, future, on_result)


def _deliver(
    task: Task, future: Future[RunResult | None], on_result: Callable[[Task, RunResult], None]
) -> None:
    result = future.result()
    if result is not None:
        on_result(task, result)
