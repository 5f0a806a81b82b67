"""Fuzzing every command: wrong kinds of files, outputs aliased to inputs, bad numbers.

Hypothesis draws command lines from slots (an input file, an output path, a number) each of
which is good or bad: the encoding, instance, spec, plan and store of a small workspace, or
a binary file, an empty one, a directory, a missing file, a symbolic or hard link to an
input, a file with an integer clingo would wrap or a horizon of two billion; an output that
is new, or one of the inputs, or in a missing directory; numbers such as ``nan``, ``inf``,
``-1`` and ``99999999999999999999``. Each command line runs in-process through
``macrogen.cli.main`` and must:

- end with one of the command's exit statuses, without a traceback;
- for bad input (status 2), print one line on stderr, naming a file of the command line
  (``file:line:col: ...``) or the command (``macrogen CMD: ...``), or one such line per
  problem when the encoding reader finds several in a file, and with ``--json`` a JSON error
  object on stdout;
- change no file that was there before (every input is hashed before and after);
- leave no temporary file (``.NAME.*.tmp``) behind.

The ``ci`` profile keeps it small; ``HYPOTHESIS_PROFILE=thorough`` draws twenty times as
many, and ``MACROGEN_FUZZ_LOG=FILE`` appends each command line's exit status to FILE (one
JSON object a line: the probes and their totals).
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import os
import re
import shutil
import sqlite3
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from macrogen.bench import Record, Store
from macrogen.cli import main

ROOT = Path(__file__).resolve().parents[1]
SAES = ROOT / "encodings" / "base" / "saes.lp"
MAES = ROOT / "encodings" / "generated" / "maes.lp"
SPEC = ROOT / "encodings" / "macros" / "paper.macros"
INSTANCE = Path(__file__).resolve().parent / "data" / "check" / "three_links.lp"
PLAN = Path(__file__).resolve().parent / "data" / "suggest" / "plans" / "4_4" / "instance_01.json"

EXIT = {
    "parse": {0, 2},
    "compose": {0, 2},
    "plan": {0, 1, 2, 3, 4},
    "check": {0, 1, 2, 3},
    "suggest": {0, 2},
    "report": {0, 2},
    "generate": {0, 2},
    "demo": {0, 1, 2},
    "regenerate": {0, 1, 2},
    "bench": {0, 1, 2},
}

FAKE_PLANNER = """import json, sys
print(json.dumps({"status": "solved", "optimal": True, "length": 1, "plan": [], "stats": {}}))
"""


def _record(instance: str) -> Record:
    return Record(
        encoding="std", encoding_hash="h", encoding_files="[]", instance=instance,
        instance_path=f"/x/{instance}", instance_hash="i", family=instance.split("/")[0],
        links=2, angles=4, mode="restart", timeout_s=10.0, memory_limit_mb=None, grace_s=1.0,
        planner_args="[]", status="solved", planner_status="solved", optimal=True, length=1,
        wall_s=1.0, user_s=1.0, sys_s=0.0, peak_rss_kib=1, ground_s=None, solve_s=None,
        planner_total_s=None, horizons=None, exit_code=0, message="", stderr_tail="",
        plan=None, solver_version="5", machine="m", cpus=1, platform="p", python="3",
        started_at="2024-01-01T00:00:00+00:00", finished_at="2024-01-01T00:00:00+00:00",
    )  # fmt: skip


def _workspace(root: Path) -> None:
    """The inputs every command line draws from (good ones and wrong kinds of files)."""
    text = INSTANCE.read_text()
    files = {
        "enc.lp": SAES.read_text(),
        "maes.lp": MAES.read_text(),
        "inst.lp": text,
        "spec.macros": SPEC.read_text(),
        "plan.json": PLAN.read_text(),
        "empty.lp": "",
        "text.txt": "hello, this is not ASP\n",
        "data.json": '{"a": 1}\n',
        "bigint.lp": text + "extra(4294967297).\n",
        "hugeh.lp": text.replace("#const timemax = 10 .", "#const timemax = 2147483647 ."),
        "unicode.lp": "p(é).\n",
        "syntax.lp": "p(X :- q.\n",
        "fake.py": FAKE_PLANNER,
    }
    for name, content in files.items():
        (root / name).write_text(content)
    (root / "binary.bin").write_bytes(bytes(range(256)) * 4)
    (root / "nul.lp").write_bytes(b"p(1).\x00\xff\n")
    (root / "dir").mkdir()
    (root / "link.lp").symlink_to(root / "enc.lp")
    os.link(root / "spec.macros", root / "hard.macros")
    family = root / "insts" / "2_4"
    family.mkdir(parents=True)
    (family / "a.lp").write_text(text)
    with Store.create_or_open(root / "store.sqlite") as store:
        store.register_encodings(["std"])
        store.put(_record("2_4/a.lp"))
    sql = sqlite3.connect(root / "store.sqlite")  # no WAL: reading leaves no -wal/-shm
    sql.execute("PRAGMA journal_mode=DELETE")
    sql.close()
    checkout = root / "checkout"
    for part in ("base", "macros", "generated"):
        shutil.copytree(ROOT / "encodings" / part, checkout / "encodings" / part)
    # regenerate also remakes the package's copies of the knowledge files
    shutil.copytree(ROOT / "macrogen" / "data", checkout / "macrogen" / "data")
    (root / "out").mkdir()


@pytest.fixture(scope="module")
def ws(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("fuzz")
    _workspace(root)
    return root


INPUTS = [
    "enc.lp", "maes.lp", "inst.lp", "spec.macros", "plan.json", "store.sqlite", "empty.lp",
    "text.txt", "data.json", "bigint.lp", "hugeh.lp", "unicode.lp", "syntax.lp", "binary.bin",
    "nul.lp", "dir", "link.lp", "hard.macros", "missing.lp", "insts",
]  # fmt: skip
BAD_NUMBERS = [
    "nan", "inf", "-inf", "-1", "0", "1e400", "99999999999999999999", "-99999999999999999999",
    "2147483648", "x", "", "1.5e", "0x10",
]  # fmt: skip


@dataclass(frozen=True)
class Slot:
    """A word of a command line: ``kind`` is ``in`` (a workspace path), ``out`` (an output
    path under ``out/``), ``outdir`` (an existing directory under ``out/``), ``alias`` (an
    output that is an input of the line: ``same`` path, or a ``symlink`` or ``hardlink`` to
    it made under ``out/``) or ``word`` (as it is)."""

    kind: str
    value: str


def _in(*good: str) -> st.SearchStrategy[Slot]:
    """An input: mostly one of ``good``, else any path of the workspace (wrong kinds too)."""
    return st.one_of(
        st.sampled_from(good).map(lambda v: Slot("in", v)),
        st.sampled_from(INPUTS).map(lambda v: Slot("in", v)),
    )


def _out(suffix: str) -> st.SearchStrategy[Slot]:
    """An output: new, in a missing directory, an existing directory, or one of the line's
    inputs (the same path, or a symbolic or hard link to it)."""
    return st.one_of(
        st.just(Slot("out", f"new{suffix}")),
        st.just(Slot("out", f"missing/dir/new{suffix}")),
        st.just(Slot("outdir", "existing")),
        st.sampled_from(["same", "symlink", "hardlink"]).map(lambda v: Slot("alias", v)),
    )


def _number(*good: str) -> st.SearchStrategy[Slot]:
    return st.sampled_from([*good, *good, *BAD_NUMBERS]).map(lambda v: Slot("word", v))


def _word(*values: str) -> st.SearchStrategy[Slot]:
    return st.sampled_from(values).map(lambda v: Slot("word", v))


def _option(name: str, value: st.SearchStrategy[Slot]) -> st.SearchStrategy[list[Slot]]:
    return st.one_of(st.just([]), value.map(lambda v: [Slot("word", name), v]))


def _flag(name: str) -> st.SearchStrategy[list[Slot]]:
    return st.sampled_from([[], [Slot("word", name)]])


def _line(*parts: st.SearchStrategy[list[Slot]]) -> st.SearchStrategy[list[Slot]]:
    return st.tuples(*parts).map(lambda groups: [s for g in groups for s in g])


def _one(slot: st.SearchStrategy[Slot]) -> st.SearchStrategy[list[Slot]]:
    return slot.map(lambda s: [s])


LINES: dict[str, st.SearchStrategy[list[Slot]]] = {
    "parse": _line(
        st.lists(_in("enc.lp", "maes.lp"), min_size=1, max_size=2),
        _flag("--json"),
        _flag("--graph"),
        _option("--dot", _out(".dot")),
    ),
    "compose": _line(
        st.lists(_in("enc.lp"), min_size=1, max_size=2),
        _one(_in("spec.macros", "hard.macros")),
        _one(st.just(Slot("word", "--out"))),
        _one(_out(".lp")),
        _flag("--only-macros"),
        _flag("--quiet"),
    ),
    "plan": _line(
        _one(_in("enc.lp", "maes.lp")),
        st.lists(_in("inst.lp"), min_size=1, max_size=2),
        _option("--add", _in("inst.lp", "enc.lp")),
        _option("--timeout", _number("5", "0.5")),
        _option("--memory-limit", _number("4096", "4GB", "1")),
        _option("--max-horizon", _number("12", "3")),
        _option("--start-horizon", _number("auto", "0", "2")),
        _option("--mode", _word("restart", "incremental", "sometimes")),
        _option("--const", _word("n=3", "n=4294967297", "span", "timemax=3")),
        _flag("--json"),
    ),
    "check": _line(
        _one(_in("enc.lp")),
        _one(_in("maes.lp")),
        _one(st.just(Slot("word", "--instances"))),
        st.lists(_in("inst.lp"), min_size=1, max_size=2),
        _option("--spec", _in("spec.macros", "empty.lp")),
        _option("--timeout", _number("20")),
        _option("--depth", _number("0", "1")),
        _option("--jobs", _number("1", "2")),
        _option("--max-horizon", _number("6")),
        _one(st.just(Slot("word", "--states"))),
        _one(st.just(Slot("word", "3"))),
        _one(st.just(Slot("word", "--no-plan-level"))),
        _flag("--json"),
    ),
    "suggest": _line(
        _one(_in("enc.lp")),
        st.one_of(
            st.just([]),
            _in("plan.json").map(lambda v: [Slot("word", "--plans"), v]),
            _in("inst.lp").map(lambda v: [Slot("word", "--instances"), v]),
        ),
        _option("--ground-on", _in("inst.lp")),
        _option("--top", _number("3")),
        _option("--max-length", _number("2", "3")),
        _option("--timeout", _number("10")),
        _option("--out", _out(".macros")),
        _flag("--json"),
    ),
    "report": _line(
        _one(st.just(Slot("word", "--db"))),
        _one(_in("store.sqlite")),
        _option("--output", _out(".md")),
        _option("--plot", _out(".png")),
        _option("--format", _word("markdown", "csv", "latex", "json", "yaml")),
        _option("--timeout", _number("10")),
    ),
    "generate": _line(
        _one(st.just(Slot("word", "--model"))),
        _one(_word("simple", "extended", "other")),
        _option("--links", _number("3", "2,3")),
        _option("--angles", _number("4", "7")),
        _option("--per-class", _number("1", "2")),
        _option("--seed", _number("1")),
        _one(st.just(Slot("word", "--out"))),
        _one(_out("")),
    ),
    "demo": _line(
        _option("--root", st.sampled_from([Slot("word", str(ROOT)), Slot("in", "checkout")])),
        _one(st.just(Slot("word", "--out"))),
        _one(st.one_of(_out(""), st.just(Slot("word", "@generated")))),
        _option("--links", _number("3")),
        _option("--angles", _number("4", "7")),
        _option("--timeout", _number("30")),
    ),
    "regenerate": _line(
        _one(st.just(Slot("word", "--root"))),
        _one(_in("checkout", "checkout")),
        _flag("--check"),
    ),
    "bench": _line(
        _one(st.just(Slot("word", "--encodings"))),
        _one(_in("enc.lp")),
        _one(st.just(Slot("word", "--instances"))),
        _one(_in("insts")),
        _one(st.just(Slot("word", "--db"))),
        _one(_out(".sqlite")),
        _option("--timeout", _number("10")),
        _option("--memory-limit", _number("4096", "1MB")),
        _option("--jobs", _number("1", "2")),
        _option("--grace", _number("1")),
        _option("--emit-slurm", _out("")),
    ),
}


def _alias(how: str, inputs: list[Path], ws: Path, n: int) -> Path:
    files = [p for p in inputs if p.is_file()]
    target = files[0] if files else ws / "enc.lp"
    link = ws / "out" / f"alias{n}{target.suffix}"
    if how == "symlink":
        link.symlink_to(target)
        return link
    if how == "hardlink" and target.is_file():
        os.link(target, link)
        return link
    return target


def _argv(command: str, slots: list[Slot], ws: Path) -> list[str]:
    inputs = [ws / s.value for s in slots if s.kind == "in"]
    words = [command]
    for i, slot in enumerate(slots):
        if slot.kind == "in":
            value = str(ws / slot.value)
        elif slot.kind == "out":
            value = str(ws / "out" / slot.value)
        elif slot.kind == "alias":
            value = str(_alias(slot.value, inputs, ws, i))
        elif slot.kind == "outdir":  # an existing directory (empty) where an output goes
            (ws / "out" / slot.value).mkdir(exist_ok=True)
            value = str(ws / "out" / slot.value)
        else:
            value = slot.value
        if value == "@generated":  # the committed files of the demo's own checkout
            root = words[words.index("--root") + 1] if "--root" in words else "."
            value = str(Path(root) / "encodings" / "generated")
        if command == "bench" and i > 0 and slots[i - 1].value == "--encodings":
            value = f"std={value}"
        words.append(value)
    if command == "bench":
        words += ["--planner", f"{sys.executable} {ws / 'fake.py'}", "--no-progress"]
    return words


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _snapshot(*roots: Path) -> dict[Path, str]:
    """Every file under ``roots`` (links not followed) and its content's digest."""
    out: dict[Path, str] = {}
    for root in roots:
        for p in root.rglob("*"):
            if p.is_file() and not p.is_symlink():
                out[p] = _digest(p)
    return out


@contextlib.contextmanager
def _captured() -> Iterator[tuple[io.StringIO, io.StringIO]]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        yield out, err


def run(argv: list[str]) -> tuple[int, str, str]:
    with _captured() as (out, err):
        try:
            code = main(argv)
        except SystemExit as stop:  # a usage error (argparse)
            code = int(stop.code or 0)
    return code, out.getvalue(), err.getvalue()


_PLACE = re.compile(r"^(?P<file>.+?)(?::\d+:\d+)?: ")


def located(line: str, command: str, argv: list[str]) -> bool:
    """The line names the command, or a file: one of the command line (or a directory of
    one), or one that exists, or one in a directory that exists (a missing file)."""
    if line.startswith("macrogen "):
        return line.startswith(f"macrogen {command}: ")
    m = _PLACE.match(line)
    if m is None:
        return False
    name = m["file"]
    given = [Path(w) for w in argv]
    return (
        name in argv
        or Path(name).exists()
        or Path(name).parent.is_dir()
        # the missing directory of an output, or a file under a directory given
        or any(Path(name) in g.parents or g in Path(name).parents for g in given if g.name)
    )


SCALE = max(1, settings.default.max_examples // 50)  # 1 in the ci profile, 20 when thorough


def _log(command: str, argv: list[str], code: int, err: str) -> None:
    log = os.environ.get("MACROGEN_FUZZ_LOG")
    if log:
        with open(log, "a", encoding="utf-8") as handle:
            line = err.strip().splitlines()[-1:] or [""]
            handle.write(
                json.dumps({"command": command, "code": code, "argv": argv[1:], "err": line[0]})
                + "\n"
            )


def check_invariants(command: str, argv: list[str], ws: Path) -> None:
    watched = (ws, ROOT / "encodings")
    before = _snapshot(*watched)  # the inputs: no file there before may change
    try:
        code, out, err = run(argv)
        _log(command, argv, code, err)
        assert code in EXIT[command], (argv, code, err)
        assert "Traceback" not in err and "Traceback" not in out, (argv, err)
        if code == 2:
            lines = err.strip().splitlines()
            # one line; a reader that finds several problems in a file gives each its own
            # (issue 10: every problem at once), and each line is located
            assert lines and all(located(ln, command, argv) for ln in lines), (argv, err)
            assert len(lines) == 1 or command in ("parse", "compose", "plan", "check"), (argv, err)
            if "--json" in argv:
                data = json.loads(out.strip().splitlines()[-1])
                assert data["status"] == "error" and data["message"], (argv, out)
        after = _snapshot(*watched)
        changed = [p for p, digest in before.items() if after.get(p) != digest]
        assert not changed, (argv, changed, err)
        leftovers = [p for p in after if re.match(r"\..*\.tmp\Z", p.name)]
        assert not leftovers, (argv, leftovers)
        added = [p for p in after if p not in before and ws / "out" not in p.parents]
        assert not added, (argv, added)  # nothing written outside the outputs
    finally:
        for p in (ws / "out").iterdir():
            shutil.rmtree(p) if p.is_dir() and not p.is_symlink() else p.unlink()


def _fuzz(command: str, examples: int):  # type: ignore[no-untyped-def]
    @settings(
        max_examples=examples * SCALE,
        deadline=None,
        suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    )
    @given(slots=LINES[command])
    def test(ws: Path, slots: list[Slot]) -> None:
        check_invariants(command, _argv(command, slots, ws), ws)

    test.__name__ = f"test_fuzz_{command}"
    return test


test_fuzz_parse = _fuzz("parse", 25)
test_fuzz_compose = _fuzz("compose", 20)
test_fuzz_plan = _fuzz("plan", 25)
test_fuzz_check = _fuzz("check", 10)
test_fuzz_suggest = _fuzz("suggest", 12)
test_fuzz_report = _fuzz("report", 20)
test_fuzz_generate = _fuzz("generate", 20)
test_fuzz_demo = _fuzz("demo", 5)  # each runs the whole pipeline: 3 s
test_fuzz_regenerate = _fuzz("regenerate", 6)
test_fuzz_bench = _fuzz("bench", 10)


# ---------------------------------------------------------------------------------------------
# file contents


SNIPPETS = [
    "p(1).", "p(X) :- q(X).", "{ a(X,T) } :- b(X), time(T).", "#const timemax = 3.",
    "#const timemax = 2147483647.", "p(99999999999999999999).", "q(-4294967297).", "p(X :- q.",
    ":- not p.", "#program step(t).", "#include \"nowhere.lp\".", "%* unclosed", "p(\"é\").",
    "p(é).", "time(0..timemax).", "hasAngle(1,0,0).", "#show p/1.", "a :- b, not c.",
]  # fmt: skip


@settings(
    max_examples=30 * SCALE,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(
    content=st.one_of(
        st.lists(st.sampled_from(SNIPPETS), max_size=6).map("\n".join),
        st.binary(max_size=120).map(lambda b: b.decode("latin-1")),
        st.text(max_size=120),
    ),
    command=st.sampled_from(["parse", "plan-instance", "plan-encoding", "compose-spec", "check"]),
)
def test_fuzz_file_contents(ws: Path, content: str, command: str) -> None:
    target = ws / "out" / "fuzzed.lp"
    target.write_bytes(content.encode("utf-8", errors="surrogateescape"))
    argv = {
        "parse": ["parse", str(target)],
        "plan-instance": ["plan", str(ws / "enc.lp"), str(target), "--timeout", "5"],
        "plan-encoding": ["plan", str(target), str(ws / "inst.lp"), "--timeout", "5"],
        "compose-spec": ["compose", str(ws / "enc.lp"), str(target), "--out", str(ws / "out/o.lp")],
        "check": [
            "check", str(ws / "enc.lp"), str(ws / "maes.lp"), "--instances", str(target),
            "--depth", "0", "--states", "2", "--no-plan-level", "--timeout", "10",
        ],
    }[command]  # fmt: skip
    check_invariants(argv[0], argv, ws)
