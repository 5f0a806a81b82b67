"""``macrogen bench`` with Fast Downward configurations beside the clingo planner.

Oracles: clingo's optimum (the clingo rows) for Fast Downward's optimal configuration's
length, which must equal it, and its satisficing one's, which may not be shorter; the plans
themselves are replayed on the encoding by ``plan --backend fd`` before it reports them.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from macrogen.bench import Settings, make_tasks, parse_encodings
from macrogen.bench.runner import planner_command
from macrogen.bench.store import Store
from macrogen.bench.tasks import discover_instances
from macrogen.cli import main
from macrogen.errors import InputError

ROOT = Path(__file__).parent.parent
GRIPPER = ROOT / "tests" / "data" / "export" / "gripper.lp"
HAS_FD = importlib.util.find_spec("up_fast_downward") is not None
needs_fd = pytest.mark.skipif(not HAS_FD, reason="Fast Downward (the extra macrogen[fd]) absent")


def _instances(tmp: Path) -> Path:
    family = tmp / "instances" / "gripper"
    family.mkdir(parents=True)
    (family / "two.lp").write_text((GRIPPER.parent / "gripper-2.lp").read_text())
    return tmp / "instances"


def test_an_fd_encoding_is_planned_by_fast_downward(tmp_path: Path) -> None:
    encs = parse_encodings([f"clingo={GRIPPER},hmax={GRIPPER}@fd:hmax"])
    assert [e.backend for e in encs] == [None, "hmax"]
    assert encs[0].sha256 != encs[1].sha256  # another planner: another run
    inst = discover_instances(_instances(tmp_path))
    settings = Settings(60, None, "restart", ("--start-horizon", "auto"))
    clingo, fd = make_tasks(encs, inst, settings)
    assert planner_command(clingo, ["P"])[-4:] == ["--mode", "restart", "--start-horizon", "auto"]
    cmd = planner_command(fd, ["P"])
    assert cmd[4:] == ["--timeout", "60", "--backend", "fd", "--fd-config", "hmax"]
    assert fd.mode == "fd:hmax" and fd.key[4:] == ("fd:hmax", 60.0, "[]")


@pytest.mark.parametrize(
    ("item", "message"),
    [
        ("x={f}@fd:astar", "unknown Fast Downward configuration 'fd:astar'"),
        ("x={f}@lama", r"expected NAME=PATH@fd:CONFIG"),
        ("x={f}@fd:", r"expected NAME=PATH@fd:CONFIG"),
    ],
)
def test_a_malformed_fd_encoding_is_refused(item: str, message: str) -> None:
    with pytest.raises(InputError, match=message):
        parse_encodings([item.format(f=GRIPPER)])


@needs_fd
def test_a_bench_run_compares_clingo_and_fast_downward(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db = tmp_path / "r.sqlite"
    encodings = f"clingo={GRIPPER},hmax={GRIPPER}@fd:hmax,lama={GRIPPER}@fd:lama-first"
    args = ["bench", "--encodings", encodings, "--instances", str(_instances(tmp_path))]
    assert main([*args, "--db", str(db), "--timeout", "120", "--no-progress"]) == 0
    with Store.open_existing(db) as store:
        rows = {r.encoding: r for r in store.records()}
    assert {r.status for r in rows.values()} == {"solved"}
    assert [rows[n].mode for n in ("clingo", "hmax", "lama")] == [
        "restart",
        "fd:hmax",
        "fd:lama-first",
    ]
    optimum = rows["clingo"].length
    assert optimum == 5 and rows["hmax"].length == optimum and rows["hmax"].optimal
    lama = rows["lama"].length
    assert lama is not None and lama >= optimum and not rows["lama"].optimal
    capsys.readouterr()
    assert main(["report", "--db", str(db)]) == 0
    table = capsys.readouterr().out
    assert all(name in table for name in ("clingo", "hmax", "lama"))
