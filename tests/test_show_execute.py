"""Pictures of plans (``macrogen show``, ``plan --show``) and execution with faults and
re-planning (``macrogen execute``), against the simulator."""

from __future__ import annotations

import json
import random
import sys
from pathlib import Path

import pytest

from macrogen.cli import main
from macrogen.domains import lower_bound
from macrogen.domains.articulated import (
    ExtendedInstance,
    ExtendedState,
    IllegalAction,
    SimpleInstance,
    apply,
    generate,
    goal_reached,
    initial_state,
    write_instance,
)
from macrogen.domains.articulated.execution import Execution, execute
from macrogen.domains.articulated.world import Fault, SimulatedWorld
from macrogen.plan import plan

pytest.importorskip("matplotlib")

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "encodings/base"
SAES = [str(BASE / "saes.lp"), str(BASE / "saes_symmetry.lp"), str(BASE / "saes_bound.lp")]
MAES = str(ROOT / "encodings/generated/maes.lp")


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    status = main(argv)
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture(scope="module")
def macro_plan(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, int]:
    """A 4-link instance and a MAES plan of it (with macro steps), as plan --json writes."""
    tmp = tmp_path_factory.mktemp("show")
    ((_, inst),) = generate("extended", [4], [4], 1, 3)
    path = tmp / "i.lp"
    path.write_text(write_instance(inst))
    result = plan(MAES, str(path), start_horizon="auto", lower_bound=lower_bound, timeout=60)
    assert result.solved and any(s.expands_to for s in result.steps)
    plan_file = tmp / "plan.json"
    plan_file.write_text(json.dumps(result.to_json()))
    assert result.length is not None
    return path, plan_file, result.length


def test_show_draws_one_frame_per_step_as_a_grid_or_an_animation(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], macro_plan: tuple[Path, Path, int]
) -> None:
    instance, plan_file, length = macro_plan
    svg = tmp_path / "plan.svg"
    shown = ["show", str(instance), "--plan", str(plan_file), "--out"]
    status, out, _ = run([*shown, str(svg)], capsys)
    assert status == 0 and out == f"wrote {svg}: {length + 1} frames\n"
    text = svg.read_text()
    assert text.count('<g id="axes_') == length + 1
    # the captions: a macro step with its expansion
    assert "initial state" in text and "linkToCentralTake(" in text
    assert "move_link_to_central(" in text
    png = tmp_path / "plan.png"
    status, out, _ = run([*shown, str(png)], capsys)
    assert status == 0 and f"{length + 1} frames" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    from PIL import Image

    gif = tmp_path / "plan.gif"
    status, _, _ = run([*shown, str(gif)], capsys)
    assert status == 0
    with Image.open(gif) as image:
        assert image.n_frames == length + 1
    alone = tmp_path / "instance.svg"
    status, out, _ = run(["show", str(instance), "--out", str(alone)], capsys)
    assert status == 0 and alone.read_text().count('<g id="axes_') == 1


def test_plan_show_draws_the_plan_it_found(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], macro_plan: tuple[Path, Path, int]
) -> None:
    instance, _, length = macro_plan
    svg = tmp_path / "found.svg"
    status, out, _ = run(
        ["plan", MAES, str(instance), "--start-horizon", "auto", "--show", str(svg)], capsys
    )
    # the first line says how the race ended, the next what was found
    found = [ln for ln in out.splitlines() if not ln.startswith("the search and the stages")]
    assert status == 0 and found[0].startswith(f"optimal plan of {length} steps")
    assert svg.read_text().count('<g id="axes_') == length + 1


def test_show_refuses_clearly(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    macro_plan: tuple[Path, Path, int],
) -> None:
    instance, plan_file, _ = macro_plan
    status, _, err = run(["show", str(instance), "--out", str(tmp_path / "x.pdf")], capsys)
    assert status == 2 and "written as .svg, .png or .gif, not .pdf" in err
    broken = tmp_path / "broken.json"
    steps = json.loads(plan_file.read_text())["plan"]
    for s in steps:
        s["step"] += 1
    release = {"step": 0, "action": "release_links", "args": [1, 2, 1, 0, 1]}  # nothing held
    broken.write_text(json.dumps([release, *steps]))
    out = tmp_path / "broken.svg"
    status, _, err = run(["show", str(instance), "--plan", str(broken), "--out", str(out)], capsys)
    assert (
        status == 2
        and "the plan cannot be drawn: step 0: release_links" in err
        and not out.exists()
    )
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # as if it were not installed
    status, _, err = run(["show", str(instance), "--out", str(tmp_path / "y.svg")], capsys)
    assert status == 2
    assert err == "macrogen show: pictures need matplotlib: pip install 'macrogen[plot]'\n"
    status, out, err = run(["plan", MAES, str(instance), "--show", str(tmp_path / "z.svg")], capsys)
    assert status == 2 and out == "" and "pictures need matplotlib" in err


# ---------------------------------------------------------------------------------------------
# execution


def replays_from_the_faulted_states(run: Execution) -> None:
    """The executed actions, applied by the simulator, with each fault's state put in where it
    happened, give exactly the observed states, and end at the goal."""
    inst = run.inst
    state = initial_state(inst)
    for step in run.steps:
        state = apply(inst, state, step.action, step.args)
        assert state == step.expected  # what the plan expected: the simulator's own step
        for fault in (f for f in run.faults if f.after == step.index):
            before, state = state, fault.state
            if fault.kind == "slip":
                pairs = enumerate(zip(before.angles, state.angles, strict=True))
                (moved,) = [i for i, (a, b) in pairs if a != b]
                turn = (state.angles[moved] - before.angles[moved]) % 360
                assert turn in (inst.granularity, 360 - inst.granularity)
            else:
                assert isinstance(state, ExtendedState) and isinstance(before, ExtendedState)
                assert before.grasped and not state.grasped and state.angles == before.angles
        assert state == step.observed
    assert goal_reached(inst, state)


@pytest.mark.parametrize("links", [4, 5, 6])
def test_execution_with_every_fault_kind_reaches_the_goal(links: int) -> None:
    ((_, inst),) = generate("extended", [links], [4], 1, 40 + links)
    assert isinstance(inst, ExtendedInstance)
    faults = [Fault(0, "drop"), Fault(1, "slip"), Fault(3, "drop"), Fault(4, "slip")]
    world = SimulatedWorld(inst, faults, random.Random(links))
    run = execute(SAES, inst, world)
    assert run.goal_reached, run.reason
    assert {f.kind for f in run.faults} == {"slip", "drop"}
    assert len(run.plans) >= 1 + len(run.faults) - 1  # a re-plan after (nearly) every fault
    assert all(p.status == "solved" and p.optimal for p in run.plans)
    replays_from_the_faulted_states(run)


def test_execution_of_the_simple_model_with_slips() -> None:
    inst = SimpleInstance(5, 6, (0, 60, 120, 180, 240), (0, 0, 0, 0, 0))
    world = SimulatedWorld(inst, [Fault(0), Fault(2), Fault(2)], random.Random(2))
    run = execute([str(BASE / "standard.lp"), str(BASE / "standard_bound.lp")], inst, world)
    assert run.goal_reached and [f.kind for f in run.faults] == ["slip"] * 3
    replays_from_the_faulted_states(run)


def test_execute_command_reports_actions_faults_and_replans(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ((_, inst),) = generate("extended", [5], [4], 1, 2)
    path = tmp_path / "i.lp"
    path.write_text(write_instance(inst))
    argv = ["execute", SAES[0], str(path), "--add", SAES[1], "--add", SAES[2]]
    status, out, _ = run([*argv, "--faults", "3", "--seed", "4", "--json"], capsys)
    data = json.loads(out)
    assert status == 0 and data["goal_reached"] and len(data["faults"]) == 3
    assert data["replans"] == len(data["plans"]) - 1 >= 1
    assert data["planning_s"] == pytest.approx(sum(p["seconds"] for p in data["plans"]), abs=1e-3)
    status, out, _ = run([*argv, "--faults", "3", "--seed", "4"], capsys)
    first = out.splitlines()[0]
    assert status == 0 and first.startswith(f"goal reached: {len(data['executed'])} actions")
    assert "fault (" in out and "re-plan: solved" in out
    # the lower bound is above the maximum horizon: no plan up to it, refuted by the bound
    status, out, _ = run([*argv, "--max-horizon", "1"], capsys)
    assert status == 1 and "no plan up to the maximum horizon" in out


class Blocked(SimulatedWorld):
    """A world (a robot) that refuses its third action: where a driver plugs in."""

    def execute(self, action: str, args: tuple[int, ...]) -> None:
        if self.executed == 2:
            raise IllegalAction("the gripper is blocked")
        super().execute(action, args)


def test_a_world_that_refuses_an_action_ends_the_run_with_the_reason() -> None:
    ((_, inst),) = generate("extended", [4], [4], 1, 9)
    run = execute(SAES, inst, Blocked(inst, [], random.Random(0)))
    assert not run.goal_reached and len(run.steps) == 2
    assert run.reason.startswith("the world refused ") and "the gripper is blocked" in run.reason
    assert run.final == run.steps[-1].observed


def test_every_fault_is_listed_in_the_text() -> None:
    """Found by a probe: two faults after one action showed as one (the text kept the last
    of each action), so "4 faults" listed 3."""
    from macrogen.commands.execute import render

    data = {
        "faults": [
            {"after": 0, "kind": "slip", "detail": "link 3 slipped from 0 to 90"},
            {"after": 0, "kind": "drop", "detail": "gripper 1 lost link 2"},
        ],
        "plans": [],
        "executed": [{"index": 0, "action": "a", "args": [1]}],
        "goal_reached": True,
        "replans": 0,
        "planning_s": 0.0,
        "final_state": None,
    }
    text = render(data)
    assert "slipped from 0 to 90" in text and "lost link 2" in text and "2 faults" in text
