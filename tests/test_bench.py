"""Tests of ``macrogen bench``: inputs, the runner's limits and statuses, the store, Slurm.

The runner is tested with a small fake planner written into tmp_path: it behaves as the
directives in the instance file say (answer, sleep, exhaust memory, crash ...), and logs its
command line, so that status mapping, limits, resumption and interruption are deterministic.
One test runs the real planner (``macrogen plan``) on two tiny instances.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shlex
import signal
import socket
import sqlite3
import subprocess
import sys
import textwrap
import threading
import time
from collections.abc import Callable
from dataclasses import fields
from pathlib import Path

import pytest

from macrogen.bench import (
    Record,
    RunResult,
    Settings,
    Store,
    Task,
    current_environment,
    discover_instances,
    make_tasks,
    parse_encodings,
    planner_command,
    record_for,
    run_benchmark,
    run_task,
    run_tasks,
)
from macrogen.bench.runner import classify
from macrogen.bench.slurm import collect, emit_slurm, load_tasks, result_path, slurm_time
from macrogen.cli import main
from macrogen.errors import InputError

REPO = Path(__file__).resolve().parents[1]

FAKE_PLANNER = textwrap.dedent(
    '''
    """A stand-in for `macrogen plan`: does what the instance's `%fake` lines say."""
    import json, os, signal, subprocess, sys, time
    from pathlib import Path

    args = sys.argv[1:]
    with open(Path(__file__).with_name("calls.jsonl"), "a") as log:
        log.write(json.dumps(args) + "\\n")
    encoding, instance = Path(args[0]), Path(args[1])
    timeout = float(args[args.index("--timeout") + 1])


    def peak():  # as the real planner reports it: its own high-water mark
        for line in open("/proc/self/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1])


    def answer(status, code, length=None):
        stats = {"ground_s": 0.01, "solve_s": 0.02, "total_s": 0.03, "horizons": 4,
                 "peak_rss_kib": peak()}
        plan = [{"step": 0, "action": "a", "args": [1]}] if status == "solved" else []
        out = {"status": status, "optimal": status == "solved", "length": length,
               "plan": plan, "stats": stats}
        print(json.dumps(out))
        sys.exit(code)


    def wait_for(path):
        for _ in range(1000):
            if Path(path).exists():
                return True
            time.sleep(0.01)
        return False


    for line in instance.read_text().splitlines():
        words = line.split()
        if not words or words[0] != "%fake":
            continue
        words = words[1:]
        if words[0].startswith("enc="):  # a directive for one encoding only
            if words[0][4:] != encoding.name:
                continue
            words = words[1:]
        op, rest = words[0], words[1:]
        if op == "solve":
            answer("solved", 0, int(rest[0]))
        elif op == "noplan":
            answer("no_plan", 1)
        elif op == "nap":
            time.sleep(float(rest[0]))
            answer("solved", 0, int(rest[1]))
        elif op == "edit":  # the instance edited while it runs
            with open(instance, "a") as f:
                f.write("% edited\\n")
            answer("solved", 0, 1)
        elif op == "selftimeout":
            answer("timeout", 3)
        elif op == "late":
            time.sleep(timeout * 2)
            answer("solved", 0, 1)
        elif op == "hang":
            Path(rest[0]).write_text(str(os.getpid()))
            time.sleep(600)
        elif op == "hang_unless":
            if not Path(rest[0]).exists():
                Path(rest[1]).write_text(str(os.getpid()))
                time.sleep(600)
            answer("solved", 0, 2)
        elif op == "spawn":
            child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)"])
            Path(rest[0]).write_text(str(child.pid))
            time.sleep(600)
        elif op == "meet":
            Path(rest[0]).write_text("here")
            answer("solved", 0, 1) if wait_for(rest[1]) else answer("no_plan", 1)
        elif op == "memory":
            hog = bytearray(int(rest[0]) * 1024 * 1024)
            answer("solved", 0, len(hog))
        elif op == "touch":
            hog = b"x" * (int(rest[0]) * 1024 * 1024)
            answer("solved", 0, 1 + len(hog) % 2)
        elif op == "badalloc":
            sys.stderr.write("terminate called after throwing an instance of 'std::bad_alloc'\\n")
            sys.stderr.flush()
            os.abort()
        elif op == "segv":
            os.kill(os.getpid(), signal.SIGSEGV)
        elif op == "badinput":
            sys.stderr.write("instance.lp:1:1: error: syntax error\\n")
            sys.exit(2)
        elif op == "garbage":
            print("this is not JSON")
            sys.exit(0)
        elif op == "mismatch":
            answer("solved", 1, 3)
    sys.stderr.write("fake planner: no directive\\n")
    sys.exit(2)
    '''
)


# ---------------------------------------------------------------------------------------------
# helpers


@pytest.fixture
def fake(tmp_path: Path) -> list[str]:
    """The fake planner's command prefix."""
    script = tmp_path / "fake_planner.py"
    script.write_text(FAKE_PLANNER)
    return [sys.executable, str(script)]


def calls(tmp_path: Path) -> list[list[str]]:
    log = tmp_path / "calls.jsonl"
    if not log.exists():
        return []
    return [json.loads(line) for line in log.read_text().splitlines()]


def write_instances(root: Path, spec: dict[str, str]) -> Path:
    """``spec`` maps ``"<links>_<angles>/<file>"`` to the file's text."""
    for name, text in spec.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


def encoding_file(tmp_path: Path, name: str = "std.lp") -> Path:
    tmp_path.mkdir(parents=True, exist_ok=True)
    path = tmp_path / name
    path.write_text(f"% encoding {name}\n")
    return path


def one_task(tmp_path: Path, directive: str, **settings: object) -> Task:
    enc = parse_encodings([f"std={encoding_file(tmp_path)}"])
    inst = discover_instances(write_instances(tmp_path / "inst", {"2_4/i.lp": directive}))
    options: dict[str, object] = {"timeout": 5.0, "memory_mb": 1024, "mode": "restart"}
    options.update(settings)
    return make_tasks(enc, inst, Settings(**options))[0]  # type: ignore[arg-type]


def alive(pid: int) -> bool:
    """Whether ``pid`` is a live process (a zombie does not count)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return False
    return stat.rsplit(")", 1)[1].split()[0] not in ("Z", "X")


def eventually(check: Callable[[], bool], seconds: float = 20.0) -> bool:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if check():
            return True
        time.sleep(0.02)
    return check()


# ---------------------------------------------------------------------------------------------
# inputs


def test_encodings_are_read_in_order_with_parts(tmp_path: Path) -> None:
    a, b, c = (encoding_file(tmp_path, n) for n in ("a.lp", "b.lp", "c.lp"))
    encs = parse_encodings([f"maes={a}+{b}, std={c}"])
    assert [e.name for e in encs] == ["maes", "std"]
    assert encs[0].files == (a, b)
    assert len(set(encs[0].file_hashes)) == 2
    b.write_text("% changed\n")
    assert parse_encodings([f"maes={a}+{b}"])[0].sha256 != encs[0].sha256


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("std", "malformed --encodings item 'std'"),
        ("=x.lp", "malformed"),
        ("std=", "malformed"),
        ("std=x.lp+", "an empty file name"),
        ("bad name=x.lp", "bad encoding name"),
        ("a=x.lp,a=x.lp", "given twice"),
        (",", "no encoding given"),
    ],
)
def test_malformed_encodings_are_input_errors(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, spec: str, message: str
) -> None:
    encoding_file(tmp_path, "x.lp")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError, match=message):
        parse_encodings([spec])


def test_missing_encoding_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such encoding file") as info:
        parse_encodings([f"std={tmp_path / 'nope.lp'}"])
    assert "nope.lp" in str(info.value)


def test_instances_in_the_published_layout(tmp_path: Path) -> None:
    root = write_instances(
        tmp_path / "set",
        {
            "10_4/i10.lp": "a.",
            "10_4/i9.asp": "b.",
            "2_4/x.lp": "c.",
            "2_6/x.lp": "d.",
            "2_4/notes.txt": "not an instance",
            "misc/y.lp": "a family of another name",
            "misc/deeper/z.lp": "not in a family directory",
            "bad name!/w.lp": "not a family's name",
        },
    )
    found = discover_instances(root)
    # articulated classes by (links, angles), then the other families by name
    assert [(i.family, i.links, i.angles, i.name) for i in found] == [
        ("2_4", 2, 4, "2_4/x.lp"),
        ("2_6", 2, 6, "2_6/x.lp"),
        ("10_4", 10, 4, "10_4/i9.asp"),
        ("10_4", 10, 4, "10_4/i10.lp"),
        ("misc", None, None, "misc/y.lp"),
    ]
    assert [i.name for i in discover_instances(root / "10_4")] == ["10_4/i9.asp", "10_4/i10.lp"]


def test_no_instances_or_no_directory_are_input_errors(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such instance directory"):
        discover_instances(tmp_path / "absent")
    write_instances(tmp_path / "empty", {"x/readme.txt": ".", "y/z/deep.lp": "."})
    with pytest.raises(InputError, match="no instances found"):
        discover_instances(tmp_path / "empty")


def test_the_command_line_is_built_in_one_place(tmp_path: Path) -> None:
    a, b = encoding_file(tmp_path, "a.lp"), encoding_file(tmp_path, "b.lp")
    enc = parse_encodings([f"m={a}+{b}"])
    inst = discover_instances(write_instances(tmp_path / "i", {"3_4/i.lp": "."}))
    settings = Settings(300, None, "incremental", ("--start-horizon", "auto"))
    cmd = planner_command(make_tasks(enc, inst, settings)[0], ["PLAN"])
    assert cmd == [
        "PLAN",
        str(a),
        str(inst[0].path),
        "--json",
        "--timeout",
        "300",
        "--mode",
        "incremental",
        "--add",
        str(b),
        "--start-horizon",
        "auto",
    ]
    default = planner_command(make_tasks(enc, inst, Settings(2.5, None, "restart"))[0])
    assert default[:4] == [sys.executable, "-m", "macrogen", "plan"]
    assert default[default.index("--timeout") + 1] == "2.5"


# ---------------------------------------------------------------------------------------------
# what a finished child means (pure)


def _json(status: str, length: int | None = None) -> str:
    return json.dumps({"status": status, "length": length, "optimal": True, "stats": {}})


@pytest.mark.parametrize(
    ("exit_code", "killed", "stdout", "stderr", "wall", "limited", "status"),
    [
        (0, False, _json("solved", 4), "", 1.0, True, "solved"),
        (1, False, _json("no_plan"), "", 1.0, True, "no_plan"),
        (3, False, _json("timeout"), "", 10.0, True, "timeout"),
        (0, False, "log line\n" + _json("solved", 2), "", 1.0, True, "solved"),
        (0, False, _json("solved", 4), "", 10.5, True, "timeout"),  # answered too late
        (0, False, _json("solved"), "", 1.0, True, "error"),  # no length
        (-9, True, "", "", 15.0, True, "timeout"),  # killed by the runner
        (1, False, "", "Traceback ...\nMemoryError\n", 1.0, True, "memout"),
        (-6, False, "", "what():  std::bad_alloc\n", 1.0, True, "memout"),
        (-9, False, "", "", 1.0, True, "memout"),  # SIGKILL under the limit
        (-9, False, "", "", 1.0, False, "error"),  # SIGKILL, no limit: someone killed it
        (-11, False, "", "", 1.0, True, "error"),
        (2, False, "", "bad input", 1.0, True, "error"),
        (0, False, "hello", "", 1.0, True, "error"),
        (1, False, _json("solved", 3), "", 1.0, True, "error"),  # status and exit disagree
    ],
)
def test_classify(
    exit_code: int, killed: bool, stdout: str, stderr: str, wall: float, limited: bool, status: str
) -> None:
    verdict = classify(
        exit_code=exit_code,
        killed=killed,
        stdout=stdout,
        stderr=stderr,
        wall_s=wall,
        timeout=10.0,
        memory_limited=limited,
    )
    assert verdict.status == status
    assert (verdict.message == "") == (status in ("solved", "no_plan") or exit_code == 3)


# ---------------------------------------------------------------------------------------------
# one run under limits


def test_solved_run_keeps_the_planners_answer(tmp_path: Path, fake: list[str]) -> None:
    result = run_task(one_task(tmp_path, "%fake solve 7\n"), fake)
    assert result is not None
    assert (result.status, result.length, result.optimal, result.exit_code) == (
        "solved",
        7,
        True,
        0,
    )
    assert (result.ground_s, result.solve_s, result.planner_total_s, result.horizons) == (
        0.01,
        0.02,
        0.03,
        4,
    )
    assert json.loads(result.plan or "null") == [{"step": 0, "action": "a", "args": [1]}]
    assert result.peak_rss_kib > 0 and result.wall_s > 0


@pytest.mark.parametrize(
    ("directive", "status", "exit_code"),
    [
        ("noplan", "no_plan", 1),
        ("selftimeout", "timeout", 3),
        ("memory 4096", "memout", 1),
        ("badalloc", "memout", -signal.SIGABRT),
        ("segv", "error", -signal.SIGSEGV),
        ("badinput", "error", 2),
        ("garbage", "error", 0),
        ("mismatch", "error", 1),
    ],
)
def test_statuses(
    tmp_path: Path, fake: list[str], directive: str, status: str, exit_code: int
) -> None:
    result = run_task(one_task(tmp_path, f"%fake {directive}\n", memory_mb=256), fake)
    assert result is not None
    assert (result.status, result.exit_code) == (status, exit_code)
    if status == "error" and directive == "badinput":
        assert "syntax error" in result.stderr_tail


def test_memory_limit_is_what_stops_the_hog(tmp_path: Path, fake: list[str]) -> None:
    result = run_task(one_task(tmp_path, "%fake memory 300\n", memory_mb=None), fake)
    assert result is not None and result.status == "solved"


def test_peak_memory_comes_from_the_child(tmp_path: Path, fake: list[str]) -> None:
    small = run_task(one_task(tmp_path / "a", "%fake solve 1\n"), fake)
    big = run_task(one_task(tmp_path / "b", "%fake touch 200\n"), fake)
    assert small is not None and big is not None and big.status == "solved"
    assert big.peak_rss_kib - small.peak_rss_kib > 150 * 1024


def test_a_planner_past_its_limit_is_killed_with_its_group(tmp_path: Path, fake: list[str]) -> None:
    pidfile = tmp_path / "grandchild.pid"
    task = one_task(tmp_path, f"%fake spawn {pidfile}\n", timeout=0.3, grace=0.2)
    result = run_task(task, fake)
    assert result is not None
    assert result.status == "timeout" and "killed by the runner" in result.message
    assert result.exit_code == -signal.SIGKILL
    assert eventually(lambda: not alive(int(pidfile.read_text())), 5.0)


def test_an_answer_after_the_limit_is_a_timeout(tmp_path: Path, fake: list[str]) -> None:
    result = run_task(one_task(tmp_path, "%fake late\n", timeout=0.2, grace=10.0), fake)
    assert result is not None
    assert (result.status, result.planner_status, result.length) == ("timeout", "solved", 1)


def test_stop_kills_the_child_and_keeps_no_result(tmp_path: Path, fake: list[str]) -> None:
    pidfile = tmp_path / "child.pid"
    stop = threading.Event()
    outcome: list[RunResult | None] = []
    thread = threading.Thread(
        target=lambda: outcome.append(
            run_task(one_task(tmp_path, f"%fake hang {pidfile}\n"), fake, stop)
        )
    )
    thread.start()
    assert eventually(pidfile.exists)
    stop.set()
    thread.join(10)
    assert outcome == [None]
    assert not alive(int(pidfile.read_text()))


def test_a_missing_planner_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot start the planner"):
        run_task(one_task(tmp_path, "%fake solve 1\n"), [str(tmp_path / "no-such-planner")])


def test_jobs_run_at_the_same_time(tmp_path: Path, fake: list[str]) -> None:
    a, b = tmp_path / "a.flag", tmp_path / "b.flag"
    root = write_instances(
        tmp_path / "inst",
        {"2_4/a.lp": f"%fake meet {a} {b}\n", "2_4/b.lp": f"%fake meet {b} {a}\n"},
    )
    tasks = make_tasks(
        parse_encodings([f"std={encoding_file(tmp_path)}"]),
        discover_instances(root),
        Settings(30, None, "restart"),
    )
    got: list[str] = []
    run_tasks(tasks, lambda task, result: got.append(result.status), jobs=2, planner=fake)
    assert got == ["solved", "solved"]  # each waited for the other: they ran together


# ---------------------------------------------------------------------------------------------
# the store and resumption


def test_store_schema_matches_the_record(tmp_path: Path) -> None:
    with Store.create_or_open(tmp_path / "r.sqlite"):
        pass
    db = sqlite3.connect(tmp_path / "r.sqlite")
    columns = [row[1] for row in db.execute("PRAGMA table_info(runs)")]
    assert columns == ["id"] + [f.name for f in fields(Record)]
    assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"


def test_what_is_not_a_store_is_refused(tmp_path: Path) -> None:
    text = tmp_path / "notes.sqlite"
    text.write_text("not a database at all, just some text that is long enough" * 20)
    other = tmp_path / "other.sqlite"
    sqlite3.connect(other).execute("CREATE TABLE t (x)").connection.commit()
    for path in (text, other):
        with pytest.raises(InputError, match="not a macrogen results store"):
            Store.create_or_open(path)
        with pytest.raises(InputError, match="not a macrogen results store"):
            Store.open_existing(path)
    with pytest.raises(InputError, match="no such results store"):
        Store.open_existing(tmp_path / "absent.sqlite")


def bench_setup(tmp_path: Path, spec: dict[str, str]) -> tuple[list[str], Path]:
    std, maes = encoding_file(tmp_path, "std.lp"), encoding_file(tmp_path, "maes.lp")
    root = write_instances(tmp_path / "inst", spec)
    return [f"std={std},maes={maes}"], root


def test_bench_stores_every_pair_and_resumes(tmp_path: Path, fake: list[str]) -> None:
    specs, root = bench_setup(
        tmp_path,
        {
            "2_4/a.lp": "%fake solve 3\n",
            "2_4/b.lp": "%fake enc=std.lp noplan\n%fake solve 2\n",
            "3_4/c.lp": "%fake enc=maes.lp badinput\n%fake solve 5\n",
        },
    )
    settings = Settings(10, 512, "restart", ("--start-horizon", "auto"))
    encodings, instances = parse_encodings(specs), discover_instances(root)
    with Store.create_or_open(tmp_path / "r.sqlite") as store:
        first = run_benchmark(store, encodings, instances, settings, planner=fake, jobs=2)
        again = run_benchmark(store, encodings, instances, settings, planner=fake, jobs=2)
        records = store.records()
        order = store.encoding_order()
    assert (first.pairs, first.skipped, first.statuses) == (
        6,
        0,
        {"solved": 4, "no_plan": 1, "error": 1},
    )
    assert (again.skipped, again.ran) == (6, 0)
    assert len(calls(tmp_path)) == 6
    assert order == ["std", "maes"]
    by_pair = {(r.encoding, r.instance): r for r in records}
    assert by_pair[("std", "2_4/b.lp")].status == "no_plan"
    assert by_pair[("maes", "3_4/c.lp")].status == "error"
    assert "syntax error" in by_pair[("maes", "3_4/c.lp")].stderr_tail
    row = by_pair[("maes", "2_4/b.lp")]
    assert (row.length, row.links, row.angles, row.mode) == (2, 2, 4, "restart")
    assert (row.timeout_s, row.memory_limit_mb, json.loads(row.planner_args)) == (
        10.0,
        512,
        ["--start-horizon", "auto"],
    )
    env = current_environment()
    assert (row.solver_version, row.machine, row.cpus) == (
        env.solver_version,
        env.machine,
        env.cpus,
    )
    assert row.encoding_hash == encodings[1].sha256
    assert row.instance_hash == instances[1].sha256
    assert row.started_at <= row.finished_at


def test_changed_inputs_or_settings_run_again(tmp_path: Path, fake: list[str]) -> None:
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": "%fake solve 3\n"})
    encodings, instances = parse_encodings(specs), discover_instances(root)
    with Store.create_or_open(tmp_path / "r.sqlite") as store:
        run_benchmark(store, encodings, instances, Settings(10, None, "restart"), planner=fake)
        ran = [
            run_benchmark(store, encodings, instances, s, planner=fake).ran
            for s in (
                Settings(10, None, "incremental"),
                Settings(20, None, "restart"),
                Settings(10, None, "restart", ("--threads", "2")),
                Settings(10, 64, "restart"),  # the memory limit is not part of the key
            )
        ]
        (tmp_path / "std.lp").write_text("% edited\n")
        edited = parse_encodings(specs)
        ran.append(
            run_benchmark(store, edited, instances, Settings(10, None, "restart"), planner=fake).ran
        )
    assert ran == [2, 2, 2, 0, 1]


def test_retry_replaces_rows_of_a_status(tmp_path: Path, fake: list[str]) -> None:
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": "%fake enc=std.lp badinput\n%fake solve 1\n"})
    encodings, instances = parse_encodings(specs), discover_instances(root)
    settings = Settings(10, None, "restart")
    with Store.create_or_open(tmp_path / "r.sqlite") as store:
        run_benchmark(store, encodings, instances, settings, planner=fake)
        again = run_benchmark(store, encodings, instances, settings, planner=fake, retry=["error"])
        assert again.ran == 1 and len(store.records()) == 2


def test_identical_instance_files_are_two_instances(tmp_path: Path, fake: list[str]) -> None:
    specs, root = bench_setup(
        tmp_path, {"2_4/a.lp": "%fake solve 1\n", "2_4/b.lp": "%fake solve 1\n"}
    )
    with Store.create_or_open(tmp_path / "r.sqlite") as store:
        summary = run_benchmark(
            store,
            parse_encodings(specs),
            discover_instances(root),
            Settings(5, None, "restart"),
            planner=fake,
        )
    assert summary.ran == 4


# ---------------------------------------------------------------------------------------------
# the command line


def run_cli(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    try:
        code = main(args)
    except SystemExit as stop:  # a usage error (argparse)
        code = int(stop.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_bench_and_exit_status(
    tmp_path: Path, fake: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": "%fake solve 1\n"})
    db = tmp_path / "r.sqlite"
    base = ["bench", "--encodings", specs[0], "--instances", str(root), "--db", str(db)]
    planner = ["--planner", shlex.join(fake), "--timeout", "5", "--no-progress"]
    code, out, _ = run_cli([*base, *planner, "--jobs", "2"], capsys)
    assert code == 0 and "2 pairs, 0 already stored, 2 run: 2 solved" in out
    (root / "2_4" / "b.lp").write_text("%fake segv\n")
    code, out, err = run_cli([*base, *planner], capsys)
    assert code == 1 and "1 already stored" not in out and "2 runs ended in error" in err
    assert "3 pairs" not in out and "4 pairs, 2 already stored, 2 run" in out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--instances", "{tmp}/absent"], "no such instance directory"),
        (["--instances", "{tmp}/empty"], "no instances found"),
        (["--encodings", "std"], "malformed --encodings"),
        (["--encodings", "std={tmp}/missing.lp"], "no such encoding file"),
        (["--mode", "sideways"], "unknown mode"),
        (["--db", "{tmp}/notes.txt"], "not a macrogen results store"),
        (["--retry", "lost"], "unknown status"),
        (["--timeout", "0"], "--timeout: expected a positive, finite number"),
        (["--timeout", "nan"], "--timeout: expected a positive, finite number"),
        (["--memory-limit", "lots"], "--memory-limit: expected megabytes"),
        (["--jobs", "0"], "--jobs: expected an integer from 1"),
        (["--db", "{enc}"], "refusing to overwrite an input"),
        (["--plan-args", '"unclosed'], "cannot read --plan-args"),
        (["--plan-args", "--timeout 1000"], "--timeout is the benchmark's own option"),
        (["--encodings", "std={enc}+{enc}"], "twice"),
    ],
)
def test_cli_bad_input_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": "%fake solve 1\n"})
    (tmp_path / "empty").mkdir()
    (tmp_path / "notes.txt").write_text("hello " * 200)
    args = {"--encodings": specs[0], "--instances": str(root), "--db": str(tmp_path / "r.sqlite")}
    for key, value in zip(extra[::2], extra[1::2], strict=True):
        args[key] = value.replace("{tmp}", str(tmp_path))
        args[key] = args[key].replace("{enc}", specs[0].split(",")[0].split("=")[1])
    code, out, err = run_cli(["bench", *[w for kv in args.items() for w in kv]], capsys)
    assert code == 2 and out == ""
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupt_stops_children_keeps_results_and_resumes(
    tmp_path: Path, fake: list[str], sig: signal.Signals
) -> None:
    flag, pidfile = tmp_path / "go.flag", tmp_path / "hang.pid"
    specs, root = bench_setup(
        tmp_path,
        {"2_4/a.lp": "%fake solve 1\n", "2_4/b.lp": f"%fake hang_unless {flag} {pidfile}\n"},
    )
    db = tmp_path / "r.sqlite"
    command = [sys.executable, "-m", "macrogen", "bench", "--encodings", specs[0].split(",")[0]]
    command += ["--instances", str(root), "--db", str(db), "--jobs", "2", "--timeout", "60"]
    command += ["--planner", shlex.join(fake), "--no-progress"]

    def stored() -> int:
        if not db.exists():
            return 0
        try:
            with Store.open_existing(db) as store:
                return len(store.records())
        except InputError:  # the store is being created
            return 0

    bench = subprocess.Popen(
        command, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert eventually(lambda: pidfile.exists() and stored() == 1)
        bench.send_signal(sig)
        _, err = bench.communicate(timeout=20)
    finally:
        if bench.poll() is None:
            bench.kill()
    assert bench.returncode == 128 + sig and "kept 1 finished runs" in err
    assert eventually(lambda: not alive(int(pidfile.read_text())), 5.0)
    assert stored() == 1
    flag.write_text("go")
    done = subprocess.run(command, cwd=REPO, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and "2 pairs, 1 already stored, 1 run: 1 solved" in done.stdout
    assert stored() == 2
    assert sorted(Path(c[1]).name for c in calls(tmp_path)) == ["a.lp", "b.lp", "b.lp"]


# ---------------------------------------------------------------------------------------------
# several processes on one store, claims, the schema


def test_two_benchmarks_on_one_store_run_every_pair_once(tmp_path: Path, fake: list[str]) -> None:
    spec = {
        f"{f}/i{k}.lp": f"%fake nap 0.1 {k + 1}\n" for f in ("2_4", "3_4", "lift") for k in range(3)
    }
    specs, root = bench_setup(tmp_path, spec)
    db = tmp_path / "shared.sqlite"  # new: both processes create it at once
    command = [sys.executable, "-m", "macrogen", "bench", "--encodings", specs[0]]
    command += ["--instances", str(root), "--db", str(db), "--no-progress", "--timeout", "30"]
    command += ["--planner", shlex.join(fake)]
    benches = [
        subprocess.Popen(
            command, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        for _ in range(2)
    ]
    outs = [b.communicate(timeout=120) for b in benches]
    assert [b.returncode for b in benches] == [0, 0], outs
    with Store.open_existing(db) as store:
        rows = [(r.encoding, r.instance) for r in store.records()]
        assert store.claims() == {}  # released on exit
    pairs = {(e, name) for e in ("std", "maes") for name in spec}
    assert sorted(rows) == sorted(pairs)  # every pair, each once
    planned = [
        (Path(c[0]).stem, f"{Path(c[1]).parent.name}/{Path(c[1]).name}") for c in calls(tmp_path)
    ]
    assert sorted(planned) == sorted(pairs)  # and each planned once
    ran = [int(out.split(" run: ")[0].rsplit(", ", 1)[1]) for out, _ in outs]
    assert sum(ran) == 18


def test_claims_are_exclusive_released_and_taken_over_when_stale(tmp_path: Path) -> None:
    db = tmp_path / "r.sqlite"
    key = ("std", "h", "2_4/a.lp", "i", "restart", 5.0, "[]")
    with Store.create_or_open(db) as first, Store.create_or_open(db) as second:
        assert first.claim(key, stale_after=60)
        assert first.claim(key, stale_after=60)  # its own claim again
        assert not second.claim(key, stale_after=60)  # a live process holds it
        (claim,) = second.claims().values()
        assert claim.claimed_by == f"{os.getpid()}@{claim.host}" and claim.claimed_at
        assert first.release_claims() == 1 and second.claim(key, stale_after=60)
        # a claim of a process that is gone (this host) is taken over at once
        gone = subprocess.Popen([sys.executable, "-c", "pass"])
        gone.wait()
        sql = sqlite3.connect(db)
        with sql:
            sql.execute("UPDATE claims SET pid = ?", (gone.pid,))
        assert first.claim(key, stale_after=60)
        # one of another host is honoured until it is older than the grace period
        with sql:
            sql.execute("UPDATE claims SET host = 'elsewhere', token = 'x', pid = 1")
        assert not second.claim(key, stale_after=60)
        with sql:
            sql.execute("UPDATE claims SET stale_at = ?", (time.time() - 1,))
        assert second.claim(key, stale_after=60)
        sql.close()


def test_a_killed_benchmark_takes_its_planner_and_a_resumed_one_takes_its_claim(
    tmp_path: Path, fake: list[str]
) -> None:
    flag, pidfile = tmp_path / "go.flag", tmp_path / "hang.pid"
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": f"%fake hang_unless {flag} {pidfile}\n"})
    db = tmp_path / "r.sqlite"
    command = [sys.executable, "-m", "macrogen", "bench", "--encodings", specs[0].split(",")[0]]
    command += ["--instances", str(root), "--db", str(db), "--timeout", "60", "--no-progress"]
    command += ["--planner", shlex.join(fake)]
    bench = subprocess.Popen(
        command, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    try:
        assert eventually(pidfile.exists)
        bench.kill()  # kill -9: no clean-up at all
        bench.wait(timeout=20)
    finally:
        if bench.poll() is None:
            bench.kill()
    assert eventually(lambda: not alive(int(pidfile.read_text())), 5.0)  # PR_SET_PDEATHSIG
    with Store.open_existing(db) as store:
        assert len(store.claims()) == 1 and not store.records()  # the claim of a dead process
    flag.write_text("go")
    done = subprocess.run(command, cwd=REPO, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and "1 pairs, 0 already stored, 1 run: 1 solved" in done.stdout


def test_a_new_store_is_created_by_many_at_once(tmp_path: Path) -> None:
    for round_ in range(8):
        path = tmp_path / f"new{round_}.sqlite"
        failures: list[BaseException] = []

        def open_it(target: Path = path, failures: list[BaseException] = failures) -> None:
            try:
                with Store.create_or_open(target) as store:
                    store.register_encodings(["a"])
            except BaseException as exc:  # collected for the assertion below
                failures.append(exc)

        threads = [threading.Thread(target=open_it) for _ in range(6)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert not failures
        with Store.open_existing(path) as store:
            assert store.version == 2 and store.encoding_order() == ["a"]


V1_SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE encoding_order (name TEXT PRIMARY KEY, position INTEGER NOT NULL);
CREATE TABLE runs (id INTEGER PRIMARY KEY, {columns},
    UNIQUE (encoding, encoding_hash, instance, instance_hash, mode, timeout_s, planner_args));
INSERT INTO meta VALUES ('application', 'macrogen-bench'), ('schema_version', '1'),
    ('created', '2024-01-01T00:00:00+00:00');
"""


def test_a_version_1_store_is_read_and_migrated(tmp_path: Path, fake: list[str]) -> None:
    task = one_task(tmp_path, "%fake solve 2\n")
    result = run_task(task, fake)
    assert result is not None
    record = record_for(task, result, current_environment())
    old = {k: v for k, v in record.to_json().items() if k != "family"}
    db = tmp_path / "v1.sqlite"
    sql = sqlite3.connect(db)
    sql.executescript(V1_SCHEMA.format(columns=", ".join(old)))
    with sql:
        sql.execute(
            f"INSERT INTO runs ({', '.join(old)}) VALUES ({', '.join('?' * len(old))})",
            [int(v) if isinstance(v, bool) else v for v in old.values()],
        )
    sql.close()
    with Store.open_existing(db) as store:  # read as it is
        assert store.version == 1 and store.records() == [record]
    assert sqlite3.connect(db).execute(
        "SELECT value FROM meta WHERE key = 'schema_version'"
    ).fetchone() == ("1",)
    with Store.create_or_open(db) as store:  # migrated for writing
        assert store.version == 2 and store.records() == [record] and store.claims() == {}
    with Store.open_existing(db) as store:
        assert store.version == 2 and store.records()[0].family == "2_4"


@pytest.mark.parametrize("section", ["study", "planner", "macros"])
def test_the_committed_stores_report_as_committed(section: str) -> None:
    db = REPO / "benchmarks" / "results" / f"{section}.sqlite"
    committed = REPO / "benchmarks" / "results" / f"{section}-report.md"
    if not db.exists() or not committed.exists():
        pytest.skip("no committed benchmark store")
    done = subprocess.run(
        [sys.executable, "-m", "macrogen", "report", "--db", str(db)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0 and done.stdout == committed.read_text()


def test_a_store_in_a_directory_that_cannot_be_written_is_read(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    db = tmp_path / "r.sqlite"
    with Store.create_or_open(db) as store:
        store.register_encodings(["std"])
    real = os.access

    def access(path: object, mode: int) -> bool:  # as for a user who cannot write tmp_path
        return False if Path(str(path)) == tmp_path and mode & os.W_OK else real(path, mode)

    monkeypatch.setattr(os, "access", access)
    with Store.open_existing(db) as store:
        assert store.encoding_order() == ["std"]


# ---------------------------------------------------------------------------------------------
# Slurm


def test_slurm_time() -> None:
    assert slurm_time(1) == "0-00:01:00"
    assert slurm_time(430) == "0-00:08:00"
    assert slurm_time(2 * 86400 + 61) == "2-00:02:00"


def test_slurm_job_runs_and_collects(
    tmp_path: Path, fake: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    specs, root = bench_setup(
        tmp_path,
        {"2_4/a.lp": "%fake solve 1\n", "3_4/b.lp": "%fake enc=maes.lp noplan\n%fake solve 2\n"},
    )
    job, db = tmp_path / "job", tmp_path / "r.sqlite"
    code, out, _ = run_cli(
        [
            "bench", "--encodings", specs[0], "--instances", str(root), "--emit-slurm", str(job),
            "--timeout", "300", "--memory-limit", "16384", "--planner", shlex.join(fake),
            "--db", str(db), "--sbatch=--partition=long",
        ],
        capsys,
    )  # fmt: skip
    assert code == 0 and "4 tasks" in out
    script = (job / "job.sbatch").read_text()
    assert "#SBATCH --array=1-4\n" in script
    assert "#SBATCH --time=0-00:08:00\n" in script  # 300 + 10 grace + 120 headroom
    assert "#SBATCH --mem=17408M\n" in script
    assert "#SBATCH --partition=long\n" in script
    assert len(load_tasks(job)) == 4
    # Slurm runs the script once per index; here, bash does (task 4 through the offset).
    for index, offset in ((1, 0), (2, 0), (3, 1)):
        env = {**os.environ, "SLURM_ARRAY_TASK_ID": str(index), "MACROGEN_TASK_OFFSET": str(offset)}
        subprocess.run(["bash", str(job / "job.sbatch")], env=env, check=True, capture_output=True)
    assert [result_path(job, i).exists() for i in (1, 2, 3, 4)] == [True, True, False, True]
    code, out, err = run_cli(["bench", "--collect", str(job), "--db", str(db)], capsys)
    assert code == 0 and "3 rows added" in out and "1 task has no result yet: 3" in err
    with Store.create_or_open(db) as store:
        assert collect(job, store).added == 0
        statuses = sorted((r.encoding, r.instance, r.status) for r in store.records())
        assert store.encoding_order() == ["std", "maes"]
    assert statuses == [
        ("maes", "2_4/a.lp", "solved"),
        ("maes", "3_4/b.lp", "no_plan"),
        ("std", "2_4/a.lp", "solved"),
    ]
    # Emitting again skips what the store holds.
    code, out, _ = run_cli(
        ["bench", "--encodings", specs[0], "--instances", str(root), "--emit-slurm",
         str(tmp_path / "job2"), "--planner", shlex.join(fake), "--db", str(db)],
        capsys,
    )  # fmt: skip
    assert code == 0 and "1 task (3 already in" in out


def test_slurm_refuses_a_used_directory_and_changed_files(tmp_path: Path, fake: list[str]) -> None:
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": "%fake solve 1\n"})
    tasks = make_tasks(
        parse_encodings(specs), discover_instances(root), Settings(5, None, "restart")
    )
    emit_slurm(tasks, tmp_path / "job", fake)
    with pytest.raises(InputError, match="new or empty"):
        emit_slurm(tasks, tmp_path / "job", fake)
    (root / "2_4" / "a.lp").write_text("%fake solve 2\n")
    with pytest.raises(InputError, match="changed since"):
        load_tasks(tmp_path / "job")


def test_a_cancelled_array_task_stops_its_planner(tmp_path: Path, fake: list[str]) -> None:
    pidfile = tmp_path / "hang.pid"
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": f"%fake hang {pidfile}\n"})
    tasks = make_tasks(
        parse_encodings(specs), discover_instances(root), Settings(60, None, "restart")
    )
    emit_slurm(tasks, tmp_path / "job", fake)
    command = [sys.executable, "-m", "macrogen", "bench", "--run-task", str(tmp_path / "job")]
    task = subprocess.Popen([*command, "--task-index", "2"], cwd=REPO, stderr=subprocess.PIPE)
    try:
        assert eventually(pidfile.exists)
        task.send_signal(signal.SIGTERM)  # what scancel does
        task.communicate(timeout=20)
    finally:
        if task.poll() is None:
            task.kill()
    assert task.returncode == 143  # SIGTERM: stopped, cleaned up, 128 + 15
    assert eventually(lambda: not alive(int(pidfile.read_text())), 5.0)
    assert not result_path(tmp_path / "job", 2).exists()


def test_a_result_file_that_is_not_a_record_is_refused(tmp_path: Path, fake: list[str]) -> None:
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": "%fake solve 1\n"})
    tasks = make_tasks(
        parse_encodings(specs), discover_instances(root), Settings(5, None, "restart")
    )
    emit_slurm(tasks, tmp_path / "job", fake)
    task = tasks[0]
    result = run_task(task, fake)
    assert result is not None
    good = record_for(task, result, current_environment()).to_json()
    for bad, message in (
        ({"status": "solved"}, "missing"),
        ({**good, "wall_s": "fast"}, "bad value for wall_s"),
        ({**good, "status": "lost"}, "unknown status"),
        ({**good, "instance": "2_4/other.lp"}, "not that of task 1"),
    ):
        result_path(tmp_path / "job", 1).write_text(json.dumps(bad))
        with (
            Store.create_or_open(tmp_path / "r.sqlite") as store,
            pytest.raises(InputError, match=message),
        ):
            collect(tmp_path / "job", store)


def test_records_round_trip_through_json(tmp_path: Path, fake: list[str]) -> None:
    task = one_task(tmp_path, "%fake solve 2\n")
    result = run_task(task, fake)
    assert result is not None
    record = record_for(task, result, current_environment())
    assert Record.from_mapping(json.loads(json.dumps(record.to_json())), "x") == record


# ---------------------------------------------------------------------------------------------
# the real planner


@pytest.mark.skipif(
    importlib.util.find_spec("macrogen.commands.plan") is None, reason="macrogen plan not there"
)
def test_bench_with_the_real_planner(tmp_path: Path) -> None:
    def instance(goals: list[int]) -> str:
        n = len(goals)
        facts = [
            "angles(0). angles(90). angles(180). angles(270).",
            "#const granularity = 90 .",
            "#const timemax = 1 .",
            "time(0..timemax).",
            f"joint(1..{n}).",
            *(f"hasAngle({j},0,0)." for j in range(1, n + 1)),
            *(f"isLinked({j},{j + 1})." for j in range(1, n)),
            *(f"goal({j},{a})." for j, a in enumerate(goals, start=1)),
        ]
        return "\n".join(facts) + "\n"

    # Optimal lengths: the circular distances of the relative angles (1, and 1 + 0 + 1).
    root = write_instances(
        tmp_path / "inst", {"2_4/a.lp": instance([90, 90]), "3_4/b.lp": instance([90, 90, 180])}
    )
    standard = REPO / "encodings" / "base" / "standard.lp"
    encodings, instances = parse_encodings([f"std={standard}"]), discover_instances(root)
    bounded = Settings(60, 4096, "incremental", ("--max-horizon", "1"))
    with Store.create_or_open(tmp_path / "r.sqlite") as store:
        summary = run_benchmark(store, encodings, instances, Settings(60, 4096, "restart"), jobs=2)
        capped = run_benchmark(store, encodings, instances, bounded, jobs=2)
        found = {(r.mode, r.instance): (r.status, r.length) for r in store.records()}
    assert summary.statuses == {"solved": 2} and capped.statuses == {"solved": 1, "no_plan": 1}
    assert found == {
        ("restart", "2_4/a.lp"): ("solved", 1),
        ("restart", "3_4/b.lp"): ("solved", 2),
        ("incremental", "2_4/a.lp"): ("solved", 1),
        ("incremental", "3_4/b.lp"): ("no_plan", None),
    }


def test_a_zombie_holds_no_claim(tmp_path: Path) -> None:
    """Found by a probe: a benchmark killed with -9 and not yet reaped by its parent still
    answered signal 0, so a resumed benchmark left its pair to it and the pair was lost."""
    db = tmp_path / "r.sqlite"
    key = ("std", "h", "2_4/a.lp", "i", "restart", 5.0, "[]")
    zombie = subprocess.Popen([sys.executable, "-c", "pass"])
    try:
        assert eventually(lambda: not alive(zombie.pid), 10.0)  # exited, never waited for
        with Store.create_or_open(db) as first, Store.create_or_open(db) as second:
            assert first.claim(key, stale_after=60)
            sql = sqlite3.connect(db)
            with sql:
                sql.execute("UPDATE claims SET pid = ?", (zombie.pid,))
            sql.close()
            assert second.claim(key, stale_after=60)
    finally:
        zombie.wait()


def test_a_pair_claimed_elsewhere_is_waited_for_and_taken_over(
    tmp_path: Path, fake: list[str]
) -> None:
    """A benchmark does not end while another process holds a claim on one of its pairs:
    it waits, and runs the pair itself once that process stops without storing it."""
    specs, root = bench_setup(
        tmp_path, {"2_4/a.lp": "%fake solve 1\n", "2_4/b.lp": "%fake solve 2\n"}
    )
    settings = Settings(10, 512, "restart", ())
    encodings, instances = parse_encodings(specs[0].split(",")[:1]), discover_instances(root)
    db = tmp_path / "r.sqlite"
    with Store.create_or_open(db) as store:
        run_benchmark(store, encodings, instances, settings, planner=fake)
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(1.5)"])
    sql = sqlite3.connect(db)
    with sql:  # b's row gone, its pair claimed by a live process that will store nothing
        row = sql.execute(
            "SELECT encoding, encoding_hash, instance, instance_hash, mode, timeout_s, "
            "planner_args FROM runs WHERE instance LIKE '%b.lp'"
        ).fetchone()
        sql.execute("DELETE FROM runs WHERE instance LIKE '%b.lp'")
        sql.execute(
            "INSERT INTO claims VALUES (?, ?, ?, ?, ?, ?, ?, 'x', ?, ?, 'other', 'now', ?)",
            (*row, holder.pid, socket.gethostname(), time.time() + 600),
        )
    sql.close()
    try:
        with Store.create_or_open(db) as store:
            summary = run_benchmark(store, encodings, instances, settings, planner=fake)
            assert len(store.records()) == 2 and store.claims() == {}
    finally:
        holder.wait()
    assert summary.skipped == 1 and summary.statuses == {"solved": 1}


def test_a_pair_whose_file_changes_while_it_runs_is_not_stored(
    tmp_path: Path, fake: list[str]
) -> None:
    """Found by a probe: the digests were taken when the benchmark began and each run read
    the files when it ran, so a row could name files it did not plan on (and a later run on
    the original files took it for done)."""
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": "%fake solve 1\n", "2_4/b.lp": "%fake edit\n"})
    settings = Settings(10, 512, "restart", ())
    encodings, instances = parse_encodings(specs[0].split(",")[:1]), discover_instances(root)
    with Store.create_or_open(tmp_path / "r.sqlite") as store:
        summary = run_benchmark(store, encodings, instances, settings, planner=fake)
        assert [Path(r.instance).name for r in store.records()] == ["a.lp"]
    assert summary.changed == 1 and "1 not stored: a file changed" in str(summary)


def test_instances_given_twice_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: a second --instances silently replaced the first."""
    specs, root = bench_setup(tmp_path, {"2_4/a.lp": "%fake solve 1\n"})
    args = ["bench", "--encodings", specs[0], "--instances", str(root), "--instances", str(root)]
    code, _, err = run_cli([*args, "--db", str(tmp_path / "r.sqlite")], capsys)
    assert (
        code == 2 and "--instances is given twice" in err and not (tmp_path / "r.sqlite").exists()
    )
