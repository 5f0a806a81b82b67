"""Malformed hand-written macro encodings: a verdict or one line with its place, never an
exception that escapes. Own encodings in tests/data/check/malformed/, each dial_macros.lp of
tests/data/check/helpers/ with one change."""

from __future__ import annotations

from pathlib import Path

import clingo
import pytest

from macrogen.check import check
from macrogen.check.proof import ProofStatus
from macrogen.check.report import Verdict
from macrogen.cli import main
from macrogen.errors import ClassificationError, MacrogenError
from macrogen.incremental import to_multishot
from macrogen.plan import load_program, plan

DATA = Path(__file__).resolve().parent / "data" / "check"
HELPERS = DATA / "helpers"
BAD = DATA / "malformed"
BASE = str(HELPERS / "dial.lp")
INSTANCE = str(HELPERS / "dial_inst.lp")
SPEC = str(HELPERS / "turn_lock.macros")
READ_NEXT = str(BAD / "helper_read_next.lp")


def _least_horizon(files: list[str], bound: int) -> int | None:
    """clingo itself on the one-shot program: the least timemax with an answer set."""
    for h in range(bound + 1):
        ctl = clingo.Control(["--warn=none", "-c", f"timemax={h}"])
        for f in files:
            ctl.load(f)
        ctl.ground([("base", [])])
        if ctl.solve().satisfiable:
            return h
    return None


def test_a_rule_that_applies_past_the_horizon_has_no_multishot_form() -> None:
    program = load_program([READ_NEXT], [INSTANCE])
    with pytest.raises(ClassificationError) as err:
        to_multishot(program.parsed, program.tm, passing=False)
    assert err.value.location is not None
    assert (err.value.location.file, err.value.location.line) == (READ_NEXT, 31)
    assert "its negative literal of good/3" in err.value.message
    # the base's unbounded `:- time(T), #count{ X : action(T,X) } > 1.` holds on nothing
    # past the horizon (0 > 1 is false): it has its multi-shot form
    base = load_program([BASE], [INSTANCE])
    assert "#program step(t)." in to_multishot(base.parsed, base.tm, passing=False).text()


def test_plan_solves_such_a_program_as_written() -> None:
    # before: the incremental engine dropped the constraint of the last step and its plan of
    # 3 steps did not replay (PlanError)
    found = plan(READ_NEXT, INSTANCE, max_horizon=8)
    assert found.stats["mode"] == "restart"
    assert f"{READ_NEXT}:31:1:" in found.stats["incremental_refused"]
    assert found.length == _least_horizon([READ_NEXT, INSTANCE], 8) == 6


def test_cli_plan_says_why_it_solved_in_restart_mode(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", READ_NEXT, INSTANCE]) == 0
    out, err = capsys.readouterr()
    assert not err
    assert out.startswith(f"restart mode, not incremental: {READ_NEXT}:31:1: ")
    assert "optimal plan of 6 steps" in out


def test_check_of_a_helper_read_at_the_next_step_gives_a_verdict() -> None:
    # before: check() raised PlanError from the plan level
    report = check(BASE, READ_NEXT, [INSTANCE], spec=SPEC, depth=1, plans=2)
    # the macro never applies in one step (its helper at T+1 needs another turn_lock)
    assert report.verdict is Verdict.NOT_EQUIVALENT
    assert report.proof.status is ProofStatus.UNDECIDED
    assert report.instances[0].plan["macro"]["status"] == "solved"


def _cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(["check", *argv])
    out, err = capsys.readouterr()
    return status, out, err


@pytest.mark.parametrize(
    ("name", "spec", "status", "says"),
    [
        # the parser refuses both; the instances decide: the first macro never applies in
        # one step, the second means turn ; lock
        ("helper_read_next.lp", True, 1, "NOT EQUIVALENT"),
        ("helper_at_next.lp", True, 4, "EQUIVALENT ON REACHABLE STATES"),
        ("effect_same_step.lp", True, 2, ":33:1: this effect makes locked/2 true at the step"),
        ("nameless_macro.lp", False, 2, ":27:1: the macro encoding's action 'tl' is not"),
    ],
)
def test_cli_malformed_macro_encodings(
    capsys: pytest.CaptureFixture[str], name: str, spec: bool, status: int, says: str
) -> None:
    argv = [BASE, str(BAD / name), "--instances", INSTANCE, "--depth", "1", "--plans", "2"]
    got, out, err = _cli(capsys, *argv, *(["--spec", SPEC] if spec else []))
    assert got == status, (out, err)
    if status == 2:
        assert out == "" and err.count("\n") == 1
        assert err.startswith(str(BAD / name)) and says in err, err
    else:
        assert not err and says in out


def test_api_malformed_macro_encodings_raise_only_macrogen_errors() -> None:
    for name in ("effect_same_step.lp", "nameless_macro.lp"):
        with pytest.raises(MacrogenError) as err:
            check(BASE, str(BAD / name), [INSTANCE], depth=1, plans=2)
        assert err.value.location is not None and err.value.location.line > 0


# ---------------------------------------------------------------------------------------------
# coverage that is not what it seems: never "exhaustive" on a walk that could not start, or
# that missed a state a plan reached

_VISIT_LINE = """{ go(C,T) : cell(C) } 1 :- time(T), time(T+1).
:- go(C,T), at(D,T), not adj(D,C).
at(C,T+1) :- go(C,T).
at(C,T+1) :- at(C,T), time(T+1), not moved(T).
moved(T) :- go(_,T).
visited(C,T+1) :- go(C,T).
visited(C,T+1) :- visited(C,T), time(T+1).
visited(C,0) :- at(C,0).
last(T) :- time(T), not time(T+1).
:- cell(C), last(T), not visited(C,T).
"""


def test_a_walk_with_no_initial_state_is_never_exhaustive(tmp_path: Path) -> None:
    """The goal through `last(T)` is read at every step of the check's programs, so no
    initial state is found and the walk meets nothing: it was reported closed, "exhaustive:
    every one of the 3 reachable states" (those along the plans), on a macro encoding that
    a wrong constraint kept from ever starting where the walker stands."""
    from macrogen.pipeline import compile_macros

    enc, inst = tmp_path / "visit.lp", tmp_path / "line.lp"
    enc.write_text(_VISIT_LINE)
    inst.write_text("time(0..4).\ncell(1..3).\nadj(1,2). adj(2,1). adj(2,3). adj(3,2).\nat(1,0).\n")
    (tmp_path / "go2.macros").write_text("macro go2(A,B) = go(A) ; go(B).\n")
    out = tmp_path / "go2.lp"
    out.write_text(compile_macros(str(enc), str(tmp_path / "go2.macros")).text())
    report = check(str(enc), str(out), [str(inst)], depth=None)
    (r,) = report.instances
    assert r.states["initial"] == 0
    assert r.coverage.stopped == "no-initial" and not report.exhaustive


def test_a_closed_walk_that_missed_a_plan_state_is_reopened() -> None:
    """Every state along a plan is reachable: a closed walk that did not meet one had
    incomplete successors, and what it left out is not known unreachable."""
    from types import SimpleNamespace

    from macrogen.check.instance import _reopen_if_a_plan_left_the_walk
    from macrogen.check.report import Coverage

    a, b = frozenset({"f(1)"}), frozenset({"f(2)"})
    session = SimpleNamespace(
        closed=True, reachable={a, b}, walked={a}, result=SimpleNamespace(coverage=Coverage())
    )
    _reopen_if_a_plan_left_the_walk(session)  # type: ignore[arg-type]
    assert not session.closed and session.result.coverage.stopped == "open"
    session.closed, session.walked = True, {a, b}
    session.result.coverage.stopped = "closed"
    _reopen_if_a_plan_left_the_walk(session)  # type: ignore[arg-type]
    assert session.closed and session.result.coverage.stopped == "closed"


def test_a_time_out_after_differences_does_not_say_none_were_found() -> None:
    """Found by a probe: a check that listed 24 counterexamples on states not known to be
    reachable ended "TIME OUT ... (no difference found so far ...)"."""
    from types import SimpleNamespace

    from macrogen.check.report import ProofStatus, Verdict
    from macrogen.commands.check import _verdict

    proof = SimpleNamespace(status=ProofStatus.PROVED)
    report = SimpleNamespace(
        verdict=Verdict.TIMEOUT, proof=proof, differences=24, unreachable=24, contradiction=False
    )
    (line,) = _verdict(report)  # type: ignore[arg-type]
    assert "24 differences found so far on states not known to be reachable" in line
    report.differences = report.unreachable = 0
    assert "no difference found so far" in _verdict(report)[0]  # type: ignore[arg-type]
