"""``plan --satisficing`` races the search against planning in stages: the children run at
once, and the answer follows the policy of macrogen/commands/_race.py. The policy is tested
with stand-in planners (each a function run in a forked child, its timing set by a sleep);
one end-to-end run on the articulated object checks the plan against the domain's optimum."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any

import pytest

from macrogen.cli import main
from macrogen.commands import _race
from macrogen.domains import articulated as A
from macrogen.errors import InputError
from macrogen.plan import Plan, PlanStatus
from macrogen.processes import Children

ROOT = Path(__file__).resolve().parent.parent
SAES = str(ROOT / "encodings/base/saes.lp")


def _sleep_then(seconds: float, value: Any) -> Any:
    time.sleep(seconds)
    if isinstance(value, BaseException):
        raise value
    return value


def test_children_end_in_the_order_they_finish_and_the_rest_are_killed() -> None:
    calls = [(_sleep_then, (30.0, "slow"), {}), (_sleep_then, (0.1, "fast"), {})]
    with Children(calls, timeout=60) as children:
        assert children.next(until=time.monotonic() + 0.01) is None  # nothing ended yet
        got = children.next()
        assert got is not None and got[0] == 1 and got[1].value == "fast"
        (slow,) = [c.pid for c in children.live.values()]
    with pytest.raises(ChildProcessError):
        os.waitpid(slow, os.WNOHANG)  # killed and reaped when the block was left


def test_children_past_the_deadline_are_deadline_outcomes() -> None:
    with Children([(_sleep_then, (30.0, None), {})], timeout=0.3) as children:
        got = children.next()
    assert got is not None and got[1].kind == "deadline" and got[1].seconds < 30


def _plan(length: int, optimal: bool, who: str) -> Plan:
    return Plan(PlanStatus.SOLVED, optimal, length, (), {"who": who}, lower_bound=10)


TIMEOUT = Plan(PlanStatus.TIMEOUT, False, None, (), {"who": "search"})


def _stand_in(timings: dict[str, tuple[float, Any]]):  # type: ignore[no-untyped-def]
    """A planner whose answer depends on whether it plans in stages (the race's second)."""

    def plan_checked(_enc: list[str], _inst: list[str], options: dict[str, Any]) -> Plan:
        seconds, value = timings["stages" if "stages" in options else "search"]
        result: Plan = _sleep_then(seconds, value)
        return result

    return plan_checked


def _race_of(timings: dict[str, tuple[float, Any]], exact: bool = False) -> Plan | None:
    options = {} if exact else {"satisficing": True}
    raced, _ = _race.race(_stand_in(timings), ["e.lp"], ["i.lp"], options, 60.0, None)
    return raced


@pytest.mark.parametrize(
    ("timings", "who", "length"),
    [
        # a proven optimal plan answers at once, whoever finds it
        ({"search": (30.0, TIMEOUT), "stages": (0.1, _plan(10, True, "stages"))}, "stages", 10),
        # the search's plan first: it answers
        ({"search": (0.1, _plan(11, False, "search")), "stages": (30.0, None)}, "search", 11),
        # the stages' plan first; the search finds a shorter one in its time after it
        (
            {"search": (0.6, _plan(11, False, "search")), "stages": (0.1, _plan(14, False, "s"))},
            "search",
            11,
        ),
        # ... or a longer one: the shorter answers
        (
            {"search": (0.6, _plan(15, False, "search")), "stages": (0.1, _plan(14, False, "s"))},
            "s",
            14,
        ),
        # the search fails on its own (a time-out) while the stages plan
        ({"search": (0.1, TIMEOUT), "stages": (0.4, _plan(13, False, "s"))}, "s", 13),
        # a stage the domain cannot plan: the search answers
        (
            {"search": (0.4, _plan(12, False, "search")), "stages": (0.1, InputError("x"))},
            "search",
            12,
        ),
    ],
)
def test_the_race_answers_by_its_policy(
    timings: dict[str, tuple[float, Any]], who: str, length: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(_race, "PATIENCE_S", 1.0)
    raced = _race_of(timings)
    assert raced is not None and raced.stats["who"] == who and raced.length == length
    assert raced.stats["race"]["won"] == ("stages" if who != "search" else "search")


def test_the_search_gets_as_long_again_after_the_stages_plan_and_no_longer(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(_race, "PATIENCE_S", 0.3)
    began = time.monotonic()
    raced = _race_of({"search": (30.0, TIMEOUT), "stages": (0.2, _plan(14, False, "s"))})
    assert raced is not None and raced.stats["race"]["won"] == "stages"
    assert raced.stats["race"]["search"].startswith("stopped")
    assert time.monotonic() - began < 10  # not the search's 30 s


def test_bad_input_that_the_search_raises_is_raised() -> None:
    with pytest.raises(InputError, match="bad"):
        _race_of({"search": (0.1, InputError("bad")), "stages": (30.0, None)})


def test_satisficing_races_on_the_articulated_object_and_keeps_the_plan_honest(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """End to end: whichever answers, its plan was replayed on saes.lp in its child, is no
    shorter than the domain's exact optimum, and is called optimal only at the lower bound;
    ``--no-race`` is the search alone."""
    ((_, inst),) = A.generate("extended", [4], [6], 1, 11)
    path = tmp_path / "i.lp"
    path.write_text(A.write_instance(inst))
    optimum = A.extended_optimum(inst)
    for extra in ([], ["--no-race"]):
        code = main(["plan", SAES, str(path), "--satisficing", "--timeout", "60", "--json", *extra])
        data = json.loads(capsys.readouterr().out)
        assert code == 0 and data["status"] == "solved" and data["length"] >= optimum
        assert data["optimal"] == (data["length"] == data["lower_bound"])
        assert data["stats"]["replayed"] is True or data["stats"].get("stages") is not None
        assert ("race" in data["stats"]) == (not extra)


def test_a_proven_optimal_plan_ends_the_race_at_once(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_race, "PATIENCE_S", 30.0)
    raced = _race_of({"search": (30.0, TIMEOUT), "stages": (0.1, _plan(10, True, "stages"))})
    assert raced is not None and raced.stats["race"]["won"] == "stages"
    assert raced.stats["race"]["search"] == "stopped: the other answered"  # not waited for


def test_the_exact_race_takes_the_stages_plan_only_at_the_lower_bound() -> None:
    """Exact: a plan in stages at the lower bound is optimal and answers at once; one above
    it is no exact answer, and the search answers (its own plan, or its time-out)."""
    raced = _race_of(
        {"search": (30.0, TIMEOUT), "stages": (0.1, _plan(10, True, "stages"))}, exact=True
    )
    assert raced is not None and raced.stats["race"]["won"] == "stages" and raced.optimal
    raced = _race_of(
        {"search": (0.5, _plan(11, True, "search")), "stages": (0.1, _plan(12, False, "s"))},
        exact=True,
    )
    assert raced is not None and raced.stats["who"] == "search" and raced.length == 11
    assert "not proven optimal, not reported" in raced.stats["race"]["stages"]
    raced = _race_of({"search": (0.5, TIMEOUT), "stages": (0.1, _plan(12, False, "s"))}, exact=True)
    assert (
        raced is not None
        and raced.status is PlanStatus.TIMEOUT
        and raced.stats["race"]["won"] is None
    )


def test_the_exact_default_races_on_the_simple_model_and_reports_the_closed_form(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """End to end, the shortest command: whichever answers, the plan has the closed form's
    length and is called optimal; --plain never races."""
    ((_, inst),) = A.generate("simple", [5], [6], 1, 3)
    path = tmp_path / "i.lp"
    path.write_text(A.write_instance(inst))
    standard = str(ROOT / "encodings/base/standard.lp")
    for extra in ([], ["--plain"]):
        code = main(["plan", standard, str(path), "--timeout", "60", "--json", *extra])
        data = json.loads(capsys.readouterr().out)
        assert code == 0 and data["optimal"] and data["length"] == A.simple_optimum(inst)
        assert ("race" in data["stats"]) == (not extra)


def test_no_plan_up_to_the_maximum_horizon_is_the_answer_the_stages_cannot_overrule() -> None:
    """Found by the suite (a bench run with --max-horizon 1): the search refuted every horizon
    up to the bound, and the stages, each within it, found 2 steps, past it. The search's "no
    plan" ends the race, and a plan of the stages longer than the maximum is no answer."""
    no_plan = Plan(PlanStatus.NO_PLAN, False, None, (), {"who": "search"})
    raced = _race_of({"search": (0.3, no_plan), "stages": (30.0, None)}, exact=True)
    assert raced is not None and raced.status is PlanStatus.NO_PLAN
    assert raced.stats["race"]["stages"] == "stopped: the other answered"
    options = {"max_horizon": 11}
    raced, _ = _race.race(
        _stand_in({"search": (0.5, TIMEOUT), "stages": (0.1, _plan(12, True, "s"))}),
        ["e.lp"],
        ["i.lp"],
        options,
        60.0,
        None,
    )
    assert raced is not None and raced.status is PlanStatus.TIMEOUT
    assert "longer than the maximum horizon 11" in raced.stats["race"]["stages"]
