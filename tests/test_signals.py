"""Signals and children: spawn a command, signal it, assert no live child and no leftover.

SIGTERM is handled like Ctrl-C (clean-up, then exit 143; Ctrl-C 130), children die with
their parent even when it is killed with SIGKILL, a command busy in a long clingo call is
stopped from a watching thread, and no temporary file of an atomic write survives. The
timeouts below only keep a broken build from hanging the suite; no test asserts a duration.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from macrogen.domains import articulated

ROOT = Path(__file__).resolve().parents[1]
SAES = str(ROOT / "encodings" / "base" / "saes.lp")
MAES = str(ROOT / "encodings" / "generated" / "maes.lp")

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="needs /proc")


def children(pid: int) -> list[int]:
    """The live (not zombie) children of ``pid``."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid and fields[0] not in ("Z", "X"):
            found.append(int(entry.name))
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


def eventually(check: Callable[[], bool], seconds: float = 30.0) -> bool:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if check():
            return True
        time.sleep(0.05)
    return check()


def instances(tmp_path: Path, links: int, angles: int, count: int) -> list[str]:
    paths = []
    for rel, inst in articulated.generate("extended", [links], [angles], count, seed=5):
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(articulated.write_instance(inst))
        paths.append(str(path))
    return paths


class Spawned:
    """A command in its own process, its output in files (a pipe held by a surviving child
    would hang the reader)."""

    def __init__(self, tmp_path: Path, *argv: str) -> None:
        n = len(list(tmp_path.glob("stdout-*")))
        self.out, self.err = tmp_path / f"stdout-{n}", tmp_path / f"stderr-{n}"
        with self.out.open("w") as out, self.err.open("w") as err:
            self.process = subprocess.Popen(
                [sys.executable, "-m", "macrogen", *argv], cwd=ROOT, stdout=out, stderr=err
            )
        self.pid = self.process.pid

    def send_signal(self, sig: int) -> None:
        self.process.send_signal(sig)

    def finish(self) -> tuple[int, str, str]:
        try:
            self.process.wait(timeout=60)
        finally:
            if self.process.poll() is None:
                self.process.kill()
                self.process.wait()
        return self.process.returncode, self.out.read_text(), self.err.read_text()


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_check_with_two_workers_leaves_none_alive(tmp_path: Path, sig: signal.Signals) -> None:
    files = instances(tmp_path, 7, 8, 2)
    check = Spawned(tmp_path, "check", SAES, MAES, "--instances", *files, "--jobs", "2")
    assert eventually(lambda: len(children(check.pid)) >= 2)
    workers = children(check.pid)
    time.sleep(0.5)  # into the work
    check.send_signal(sig)
    code, _, err = check.finish()
    assert code == 128 + sig, err
    assert "Traceback" not in err
    assert eventually(lambda: not any(alive(w) for w in workers), 10.0)


def test_plan_under_sigterm_and_sigkill_takes_its_planning_child(tmp_path: Path) -> None:
    (big,) = instances(tmp_path, 3000, 4, 1)  # grounds for long
    for sig in (signal.SIGTERM, signal.SIGKILL):
        plan = Spawned(tmp_path, "plan", SAES, big, "--timeout", "120")
        # the search and the stages race, each in a child (one, with --no-race)
        assert eventually(lambda plan=plan: len(children(plan.pid)) == 2)
        kids = children(plan.pid)
        plan.send_signal(sig)
        code, _, err = plan.finish()
        assert code == (143 if sig == signal.SIGTERM else -signal.SIGKILL), err
        for child in kids:
            assert eventually(lambda child=child: not alive(child), 10.0)  # PR_SET_PDEATHSIG


def test_a_plan_still_grounding_at_its_time_limit_is_killed(tmp_path: Path) -> None:
    (big,) = instances(tmp_path, 3000, 4, 1)
    code, out, err = Spawned(tmp_path, "plan", SAES, big, "--timeout", "1", "--json").finish()
    answer = json.loads(out)
    assert code == 3 and answer["status"] == "timeout", err
    assert answer["stats"]["killed"] is True  # killed in grounding, not stopped by its clock


def test_plan_memory_limit_is_a_memout(tmp_path: Path) -> None:
    (big,) = instances(tmp_path, 300, 36, 1)  # many angles: memory grows fast
    plan = Spawned(
        tmp_path,
        "plan",
        SAES,
        big,
        "--plain",
        "--timeout",
        "120",
        "--memory-limit",
        "150",
        "--json",
    )
    code, out, err = plan.finish()
    assert code == 4 and json.loads(out)["status"] == "memout", (out, err)


ATOMIC = textwrap.dedent(
    """
    import os, signal, sys
    from pathlib import Path
    from macrogen.fileio import atomic_output
    from macrogen.processes import exit_status, signals_interrupt

    target, how = Path(sys.argv[1]), sys.argv[2]
    with signals_interrupt():
        try:
            with atomic_output(target) as handle:
                handle.write("half")
                handle.flush()
                if how == "python":  # the main thread runs Python: the handler raises
                    import time
                    print("solving", flush=True)
                    time.sleep(60)
                else:  # the main thread is inside a long clingo call
                    import clingo
                    ctl = clingo.Control()
                    # the pigeonhole problem: no model, so no callback into Python for long
                    ctl.add("base", [], "p(1..14). h(1..13). 1 {at(P,H): h(H)} 1 :- p(P). "
                                        ":- at(P,H), at(Q,H), P < Q.")
                    ctl.ground([("base", [])])
                    print("solving", flush=True)
                    ctl.solve()
        except KeyboardInterrupt as stop:
            sys.exit(exit_status(stop))
    """
)


@pytest.mark.parametrize("how", ["python", "clingo"])
def test_sigterm_during_an_atomic_write_leaves_no_temporary_file(tmp_path: Path, how: str) -> None:
    script = tmp_path / "atomic.py"
    script.write_text(ATOMIC)
    target = tmp_path / "out" / "result.txt"
    target.parent.mkdir()
    writer = subprocess.Popen(
        [sys.executable, str(script), str(target), how],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert writer.stdout is not None and writer.stdout.readline() == "solving\n"
        assert list(target.parent.glob(".result.txt.*.tmp"))  # the write is under way
        time.sleep(0.5)  # well into the call
        writer.send_signal(signal.SIGTERM)
        _, err = writer.communicate(timeout=60)
    finally:
        if writer.poll() is None:
            writer.kill()
            writer.communicate()
    assert writer.returncode == 143, err
    assert list(target.parent.iterdir()) == []  # neither the result nor a temporary file
    if how == "clingo":
        assert "stopped while busy in clingo" in err


def test_a_worker_pool_dies_with_its_parent_killed_by_sigkill(tmp_path: Path) -> None:
    files = instances(tmp_path, 7, 8, 2)
    check = Spawned(tmp_path, "check", SAES, MAES, "--instances", *files, "--jobs", "2")
    assert eventually(lambda: len(children(check.pid)) >= 2)
    workers = children(check.pid)
    os.kill(check.pid, signal.SIGKILL)
    check.finish()
    assert eventually(lambda: not any(alive(w) for w in workers), 10.0)


def _raises_system_error() -> None:
    raise SystemError("error return without exception set")  # what clingo's binding gave


def test_a_system_error_under_a_memory_limit_is_a_memout() -> None:
    """Under `--memory-limit 1` clingo's binding once failed without an exception object
    (CPython's SystemError) and the plan ended in a traceback (the fuzzer, on a loaded
    machine); under a limit that is memory running out, without one a defect."""
    from macrogen.processes import ChildError, run_in_child

    outcome = run_in_child(_raises_system_error, timeout=30, memory_mb=4096)
    assert outcome.kind == "memout" and "SystemError" in (outcome.detail or "")
    with pytest.raises(ChildError, match="SystemError"):
        run_in_child(_raises_system_error, timeout=30)


def test_a_defect_in_a_child_is_one_line_with_its_own_status(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from macrogen.cli import INTERNAL_ERROR, main
    from macrogen.commands import plan as plan_command
    from macrogen.processes import ChildError

    def crash(*args: object, **kwargs: object) -> None:
        raise ChildError("the child process failed:\nTraceback ...\nKeyError: 'x'\n")

    monkeypatch.setattr(plan_command, "plan_bounded", crash)
    enc = str(Path(__file__).resolve().parents[1] / "encodings" / "base" / "saes.lp")
    inst = str(Path(__file__).resolve().parent / "data" / "check" / "three_links.lp")
    assert main(["plan", enc, inst]) == INTERNAL_ERROR
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("macrogen plan: internal error")
    assert err[0].endswith("KeyError: 'x'") and "Traceback" not in err[0]


def test_an_interrupt_while_the_command_loads_is_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: Ctrl-C in the first tenths of a second (the command's modules
    loading) printed a KeyboardInterrupt traceback."""
    import macrogen.cli as cli

    def loading(*_args: object, **_kw: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "build_parser", loading)
    assert cli.main(["plan", "x.lp"]) == 130
    assert capsys.readouterr().err == "macrogen: interrupted\n"
