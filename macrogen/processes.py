"""Child processes that never outlive their parent, and signals that stop a command cleanly.

- :class:`Terminated` is SIGTERM raised as an exception, like Ctrl-C's KeyboardInterrupt (it
  is one), so that every clean-up written for an interrupt runs for ``kill`` and ``scancel``
  too; :func:`exit_status` gives 130 for Ctrl-C and 143 for SIGTERM, as a shell would.
  Python runs a signal handler only between two bytecodes of the main thread, so a command
  busy in one long clingo call would not stop until clingo returns: :func:`signals_interrupt`
  also watches for signals from a thread of its own (``signal.set_wakeup_fd``), and when the
  main thread has not begun to handle one within :data:`HARD_STOP_S`, it removes the files
  being written (:func:`at_hard_stop`) and exits with the same status; children die with it.
- :func:`die_with_parent` asks Linux to kill a child when its parent dies, even by SIGKILL
  (``prctl(PR_SET_PDEATHSIG)``); elsewhere it does nothing, and the parent's own clean-up is
  what stops its children.
- :func:`worker_pool` is a process pool whose workers die with their parent and are killed,
  not waited for, when the parent stops on an interrupt or an error.
- :func:`run_in_child` runs one function in a forked child under a deadline and an
  address-space limit, and hands back what it returned or raised: the limits hold even while
  the child is in a long C call (clingo grounding) that no Python-level timer can interrupt.
  :class:`Children` runs several at once (a race) and hands over each outcome as it comes.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import pickle
import resource
import select
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from types import FrameType
from typing import TYPE_CHECKING, Any

from macrogen.errors import MacrogenError
from macrogen.memory import peak_rss_kib

if TYPE_CHECKING:  # imported where a pool is made: a plan never needs multiprocessing
    from concurrent.futures import ProcessPoolExecutor

__all__ = [
    "HARD_STOP_S",
    "ChildOutcome",
    "Children",
    "Terminated",
    "answer",
    "at_hard_stop",
    "die_with_parent",
    "exit_status",
    "run_in_child",
    "signals_interrupt",
    "worker_pool",
]

_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>
HARD_STOP_S = 1.0  # after a signal, seconds the main thread has to begin its clean-up
_TICK = 0.05  # seconds between looks at a child while waiting for it
_MEMORY_SIGNS = ("bad_alloc", "MemoryError", "std::bad_alloc")


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived: stop, clean up, exit with 143."""


def exit_status(interrupt: KeyboardInterrupt) -> int:
    """The exit status of a command stopped by ``interrupt``: 143 for SIGTERM, 130 for SIGINT."""
    return 128 + signal.SIGTERM if isinstance(interrupt, Terminated) else 128 + signal.SIGINT


_handled = [0]  # signals whose Python handler has run (in the main thread)
_hard_stops: list[Callable[[], None]] = []


def at_hard_stop(action: Callable[[], None]) -> None:
    """Run ``action`` (from the watching thread) before a hard stop exits the process."""
    _hard_stops.append(action)


def _on_signal(signum: int, frame: FrameType | None) -> None:
    _handled[0] += 1
    if signum == signal.SIGTERM:
        raise Terminated
    raise KeyboardInterrupt


def _watch(read_fd: int, grace: float) -> None:
    """The watching thread: for each SIGINT or SIGTERM written to the wakeup pipe, give the
    main thread ``grace`` seconds to run its handler, else stop the process here."""
    seen = 0
    while True:
        try:
            data = os.read(read_fd, 64)
        except OSError:
            return
        if not data:
            return  # the pipe was closed: the block ended
        for signum in data:
            if signum not in (signal.SIGINT, signal.SIGTERM):
                continue
            seen += 1
            end = time.monotonic() + grace
            while _handled[0] < seen and time.monotonic() < end:
                time.sleep(0.02)
            if _handled[0] < seen:
                _hard_stop(signum)


def _hard_stop(signum: int) -> None:
    for action in _hard_stops:
        with contextlib.suppress(Exception):
            action()
    name = "terminated" if signum == signal.SIGTERM else "interrupted"
    with contextlib.suppress(OSError):
        os.write(2, f"macrogen: {name} (stopped while busy in clingo)\n".encode())
    os._exit(128 + signum)


@contextlib.contextmanager
def signals_interrupt(grace: float = HARD_STOP_S) -> Iterator[None]:
    """Within the block, SIGTERM raises :class:`Terminated` and SIGINT KeyboardInterrupt, and a
    signal that the main thread cannot handle within ``grace`` seconds (it is inside a long
    C call) stops the process from a watching thread. Outside the main thread, where no
    handler can be set, it does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    read_fd, write_fd = os.pipe()
    os.set_blocking(write_fd, False)
    previous_fd = signal.set_wakeup_fd(write_fd, warn_on_full_buffer=False)
    previous = {sig: signal.signal(sig, _on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    watcher = threading.Thread(
        target=_watch, args=(read_fd, grace), name="macrogen-signals", daemon=True
    )
    watcher.start()
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, signal.SIG_DFL if handler is None else handler)
        signal.set_wakeup_fd(previous_fd)
        os.close(write_fd)  # the watcher reads the end of the pipe and returns
        watcher.join(5.0)
        os.close(read_fd)


def _child_signals() -> None:
    """In a child: no wakeup pipe of the parent's, Ctrl-C left to the parent, SIGTERM fatal."""
    with contextlib.suppress(ValueError):
        signal.set_wakeup_fd(-1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


# ---------------------------------------------------------------------------------------------
# children that die with their parent


def _load_prctl() -> Callable[..., int] | None:
    if not sys.platform.startswith("linux"):
        return None
    try:
        # the process's own symbols (libc's among them): no ctypes.util.find_library, whose
        # import and ldconfig call cost more than the rest of a plan's start-up
        libc = ctypes.CDLL(None, use_errno=True)
        prctl: Callable[..., int] = libc.prctl
    except (OSError, AttributeError):
        return None
    return prctl


_PRCTL = _load_prctl()  # loaded in the parent: a child after fork only calls it


def die_with_parent(parent: int, sig: int = signal.SIGKILL) -> None:
    """Call in a child: the kernel sends ``sig`` to it when its parent ends (Linux; elsewhere
    nothing). ``parent`` is the parent's pid as the parent saw it before the fork: if the
    parent has died already, the child kills itself at once.

    Linux ties the signal to the parent *thread* that forked the child, so fork from a thread
    that outlives the child (the main thread, or a pool thread that waits for the child).
    """
    if _PRCTL is not None:
        _PRCTL(_PR_SET_PDEATHSIG, int(sig), 0, 0, 0)
    if os.getppid() != parent:
        os.kill(os.getpid(), sig)


def _worker_start(parent: int) -> None:
    die_with_parent(parent)
    # The parent handles Ctrl-C and SIGTERM and kills its workers; a worker that caught the
    # terminal's SIGINT itself would only print a traceback.
    _child_signals()


@contextlib.contextmanager
def worker_pool(max_workers: int) -> Iterator[ProcessPoolExecutor]:
    """A :class:`ProcessPoolExecutor` whose workers die with this process; when the block
    raises (an error, Ctrl-C, SIGTERM), the queued calls are cancelled and the workers killed
    at once rather than waited for."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    before = set(multiprocessing.active_children())
    pool = ProcessPoolExecutor(
        max_workers=max_workers, initializer=_worker_start, initargs=(os.getpid(),)
    )
    try:
        yield pool
    except BaseException:
        workers = set(multiprocessing.active_children()) - before
        pool.shutdown(wait=False, cancel_futures=True)
        for worker in workers:
            with contextlib.suppress(OSError):
                worker.kill()
        for worker in workers:
            worker.join(5.0)
        raise
    pool.shutdown(wait=True)


# ---------------------------------------------------------------------------------------------
# one call in a child, under limits


@dataclass(frozen=True)
class ChildOutcome:
    """How a call in a child ended.

    ``kind``: ``returned`` (``value`` is what the function returned), ``deadline`` (killed at
    the deadline), ``memout`` (out of memory under the limit, or died without an answer
    under it: ``detail`` says how), ``died`` (killed by a signal or exited without an answer,
    with no memory limit: ``detail``). A :class:`MacrogenError`
    raised in the child is raised again in the parent; any other exception too, as an error
    that carries the child's traceback (:class:`Children` hands both over instead, as the
    kinds ``raised``, ``value`` the exception, and ``crash``, ``value`` the traceback).
    """

    kind: str
    value: Any
    seconds: float
    peak_rss_kib: int | None
    detail: str = ""


class ChildError(RuntimeError):
    """An unexpected exception in a child (a bug): its traceback is the message."""


def _child_main(
    write_fd: int,
    parent: int,
    memory_mb: int | None,
    fn: Callable[..., Any],
    args: tuple[Any, ...],
    kwargs: dict[str, Any],
) -> None:
    """What the forked child does; it never returns (os._exit)."""
    code = 0
    try:
        die_with_parent(parent)
        _child_signals()  # the parent stops the child
        if memory_mb is not None:
            limit = memory_mb * 1024 * 1024
            _soft, hard = resource.getrlimit(resource.RLIMIT_AS)
            if hard != resource.RLIM_INFINITY:
                limit = min(limit, hard)
            resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
        try:
            answer: tuple[str, Any] = ("returned", fn(*args, **kwargs))
        except MacrogenError as exc:
            answer = ("raised", exc)
        except MemoryError:
            answer = ("memout", "MemoryError")
        except RuntimeError as exc:
            if any(sign in str(exc) for sign in _MEMORY_SIGNS):
                answer = ("memout", str(exc))
            else:
                answer = ("crash", traceback.format_exc())
        except SystemError as exc:
            # CPython's word for a C extension that failed without setting an exception:
            # under an address-space limit, clingo's binding could not allocate even that
            if memory_mb is not None:
                answer = ("memout", f"SystemError: {exc}")
            else:
                answer = ("crash", traceback.format_exc())
        except BaseException:
            answer = ("crash", traceback.format_exc())
        try:
            data = pickle.dumps(answer)
        except MemoryError:
            data = pickle.dumps(("memout", "MemoryError"))
        view = memoryview(data)
        while view:
            written = os.write(write_fd, view)
            view = view[written:]
    except BaseException:
        code = 70
    finally:
        os._exit(code)


def run_in_child(
    fn: Callable[..., Any],
    *args: Any,
    timeout: float | None,
    memory_mb: int | None = None,
    **kwargs: Any,
) -> ChildOutcome:
    """Call ``fn(*args, **kwargs)`` in a forked child with ``RLIMIT_AS`` of ``memory_mb`` and
    kill it (SIGKILL) when ``timeout`` seconds have passed. The child is in this process's
    group and dies with it. An interrupt of the parent (Ctrl-C, SIGTERM) kills the child and
    is raised again.
    """
    with Children([(fn, args, kwargs)], timeout=timeout, memory_mb=memory_mb) as children:
        ended = children.next()
        assert ended is not None  # without a time of its own, next waits for one to end
        return answer(ended[1])


def answer(outcome: ChildOutcome) -> ChildOutcome:
    """The outcome of a child, or what it raised, raised again here."""
    if outcome.kind == "raised":
        raise outcome.value
    if outcome.kind == "crash":
        raise ChildError(f"the child process failed:\n{outcome.value}")
    return outcome


@dataclass
class _Child:
    pid: int
    fd: int
    chunks: list[bytes] = field(default_factory=list)
    peak: int | None = None


class Children:
    """Calls ``(fn, args, kwargs)``, each in a child of its own, all running at once under one
    deadline (``timeout`` seconds from now) and each under ``memory_mb``: :meth:`next` hands
    over each outcome as it comes (``raised`` and ``crash`` outcomes carry the exception and
    the traceback, for :func:`answer`). Leaving the ``with`` block, or an interrupt while
    waiting, kills the children still running."""

    def __init__(
        self,
        calls: Sequence[tuple[Callable[..., Any], tuple[Any, ...], dict[str, Any]]],
        *,
        timeout: float | None,
        memory_mb: int | None = None,
    ) -> None:
        self.start = time.monotonic()
        self.deadline = None if timeout is None else self.start + timeout
        self.memory_mb = memory_mb
        self.live: dict[int, _Child] = {}
        self.ended: list[tuple[int, ChildOutcome]] = []
        try:
            for k, (fn, args, kwargs) in enumerate(calls):
                self.live[k] = _fork(
                    fn, args, kwargs, memory_mb, [c.fd for c in self.live.values()]
                )
        except BaseException:
            self.close()
            raise

    def __enter__(self) -> Children:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def elapsed(self) -> float:
        return time.monotonic() - self.start

    def next(self, until: float | None = None) -> tuple[int, ChildOutcome] | None:
        """The next child to end, as (its index, its outcome); None when none is left or the
        clock passed ``until`` (a ``time.monotonic()`` value) first. At the deadline every
        child still running is killed, each a ``deadline`` outcome."""
        try:
            while not self.ended and self.live:
                self._wait(until)
                if until is not None and time.monotonic() >= until and not self.ended:
                    return None
        except BaseException:
            self.close()
            raise
        return self.ended.pop(0) if self.ended else None

    def _wait(self, until: float | None) -> None:
        for c in self.live.values():
            sampled = peak_rss_kib(c.pid)
            if sampled is not None and (c.peak is None or sampled > c.peak):
                c.peak = sampled
        ends = [t for t in (self.deadline, until) if t is not None]
        wait = _TICK if not ends else max(0.0, min(_TICK, min(ends) - time.monotonic()))
        ready, _, _ = select.select([c.fd for c in self.live.values()], [], [], wait)
        for k, c in list(self.live.items()):
            if c.fd not in ready:
                continue
            chunk = os.read(c.fd, 1 << 16)
            if chunk:
                c.chunks.append(chunk)
                continue
            del self.live[k]
            os.close(c.fd)
            self.ended.append((k, _ended(c, self.memory_mb, self.elapsed())))
        if not ready and self.deadline is not None and time.monotonic() >= self.deadline:
            for k, c in list(self.live.items()):
                del self.live[k]
                os.close(c.fd)
                _kill(c.pid)
                self.ended.append((k, ChildOutcome("deadline", None, self.elapsed(), c.peak)))

    def close(self) -> None:
        """Kill the children still running (each waited for, so none is left a zombie)."""
        for c in self.live.values():
            os.close(c.fd)
            _kill(c.pid)
        self.live.clear()


def _fork(
    fn: Callable[..., Any],
    args: tuple[Any, ...],
    kwargs: dict[str, Any],
    memory_mb: int | None,
    siblings: list[int],
) -> _Child:
    read_fd, write_fd = os.pipe()
    parent = os.getpid()
    pid = os.fork()
    if pid == 0:  # the child: its siblings' pipes are not its to hold open
        os.close(read_fd)
        for fd in siblings:
            os.close(fd)
        _child_main(write_fd, parent, memory_mb, fn, args, kwargs)
    os.close(write_fd)
    return _Child(pid, read_fd)


def _ended(child: _Child, memory_mb: int | None, seconds: float) -> ChildOutcome:
    """The outcome of a child whose pipe is closed: what it sent, or how it died."""
    _, status = os.waitpid(child.pid, 0)
    code = os.waitstatus_to_exitcode(status)
    if not child.chunks or code != 0:
        return _death(code, memory_mb, seconds, child.peak)
    kind, value = pickle.loads(b"".join(child.chunks))
    if kind in ("raised", "crash"):
        return ChildOutcome(kind, value, seconds, child.peak)
    if kind == "memout":
        return ChildOutcome("memout", None, seconds, child.peak, str(value))
    return ChildOutcome("returned", value, seconds, child.peak)


def _death(code: int, memory_mb: int | None, seconds: float, peak: int | None) -> ChildOutcome:
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        detail = f"killed by {name}"
    else:
        detail = f"exit status {code} without an answer"
    if memory_mb is not None:
        # Under the limit, a child that dies without an answer ran out of memory where it
        # could not say so: clingo aborts on std::bad_alloc in code that cannot throw, glibc
        # exits 127 when it cannot allocate a thread, the kernel's OOM killer sends SIGKILL.
        return ChildOutcome("memout", None, seconds, peak, detail)
    return ChildOutcome("died", None, seconds, peak, detail)


def _kill(pid: int) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.kill(pid, signal.SIGKILL)
    with contextlib.suppress(ChildProcessError):
        os.waitpid(pid, 0)
