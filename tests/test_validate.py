"""``macrogen validate`` and the domain plugin seam: every seeded inconsistency found at its
place, the study's instances accepted, plans replayed (JSON, clingo's own printed answers,
facts), ``plan`` refusing an inconsistent instance, and states held in mid-session."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

from macrogen.cli import main
from macrogen.domains import find_plugin, plugin_for
from macrogen.domains import lower_bound as generic_lower_bound
from macrogen.domains.articulated import (
    ExtendedInstance,
    SimpleInstance,
    bfs_optimum,
    check_instance,
    extended_lower_bound,
    extended_optimum,
    generate,
    optimal_plan,
    read_instance,
    simple_optimum,
    validate_plan,
    write_instance,
)
from macrogen.errors import InputError

ROOT = Path(__file__).resolve().parent.parent
SAES = str(ROOT / "encodings/base/saes.lp")
THREE = ROOT / "tests" / "data" / "check" / "three_links.lp"
STUDY = ROOT.parent / "shared" / "study"
if not STUDY.is_dir():
    STUDY = Path("/work/shared/study")

# Each seeded inconsistency: (its line in SEEDED, a part of its message).
SEEDED_EXPECTED = [
    (5, "gripper(2) does not belong here"),  # a gripper count other than two
    (7, "joint 3 would join links 3 and 4, but there are 3 links"),  # a joint without links
    (8, "free(1,1) does not belong here (expected both grippers free at time 0)"),
    (10, "in_centre(1,1): an instance gives the state at time 0"),
    (12, "hasAngle(2,45,0): 45 is not an angle (not a multiple of the granularity 90)"),
    (13, "link 3 has two initial angles, 180 and 270"),
    (17, "goal(4,90): 4 is not a link 1..3"),  # a goal on a missing link
    (18, "link 1 has two goals, 0 and 90"),
    (0, "free(1,0) is missing"),
]
SEEDED = """angles(0). angles(90). angles(180). angles(270).
#const granularity = 90 .
#const timemax = 10 .
time(0..timemax).
gripper(0). gripper(1). gripper(2).
link(1..3).
joint(1..3).
free(0,0). free(1,1).

in_centre(1,1).
hasAngle(1,0,0).
hasAngle(2,45,0).
hasAngle(3,180,0). hasAngle(3,270,0).
connected(1,1). connected(1,2).
connected(2,2). connected(2,3).
goal(1,0).
goal(4,90).
goal(1,90).
"""


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    status = main(argv)
    out, err = capsys.readouterr()
    return status, out, err


def test_validate_finds_every_seeded_inconsistency_at_its_place(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "p.lp"
    path.write_text(SEEDED)
    status, out, _ = run(["validate", "--json", str(path)], capsys)
    assert status == 1
    (report,) = json.loads(out)
    assert not report["consistent"] and report["goal_holds"] is None
    found = [(p["line"], p["message"]) for p in report["problems"]]
    for line, text in SEEDED_EXPECTED:
        assert any(ln == line and text in msg for ln, msg in found), (line, text, found)
    assert len(found) == len(SEEDED_EXPECTED), found
    # the text form: one `file:line:col: message` per problem, then the count
    status, out, _ = run(["validate", str(path)], capsys)
    lines = out.splitlines()
    assert status == 1 and lines[-1] == f"{path}: {len(SEEDED_EXPECTED)} problems"
    assert f"{path}:17:1: goal(4,90): 4 is not a link 1..3" in lines


SIMPLE_SEEDED = """angles(0). angles(120). angles(240).
#const granularity = 120 .
time(0..1).
joint(1..3).
hasAngle(1,0,0). hasAngle(1,120,0).
hasAngle(2,60,0).
hasAngle(3,0,0).
isLinked(1,2). isLinked(1,3).
goal(5,0).
"""


def test_validate_finds_the_simple_models_inconsistencies_too(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "s.asp"
    path.write_text(SIMPLE_SEEDED)
    status, out, _ = run(["validate", "--json", str(path)], capsys)
    (report,) = json.loads(out)
    messages = [(p["line"], p["message"]) for p in report["problems"]]
    assert status == 1
    assert (5, "link 1 has two initial angles, 0 and 120") in messages
    assert any(ln == 6 and "not a multiple of the granularity 120" in m for ln, m in messages)
    assert any(ln == 8 and "isLinked(1,3) does not belong" in m for ln, m in messages)
    assert any(ln == 0 and "isLinked(2,3) is missing" in m for ln, m in messages)
    assert any(ln == 9 and "5 is not a link 1..3" in m for ln, m in messages)


def test_validate_says_when_there_is_nothing_to_do(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    done = tmp_path / "done.lp"
    done.write_text(write_instance(ExtendedInstance(3, 4, (0, 90, 0), (0, 90, None))))
    todo = tmp_path / "todo.lp"
    todo.write_text(write_instance(ExtendedInstance(3, 4, (0, 90, 0), (0, 0, None))))
    status, out, _ = run(["validate", str(done), str(todo)], capsys)
    assert status == 0
    first, second = out.splitlines()
    assert first.startswith(f"{done}: consistent (extended model, 3 links, 4 angles")
    assert first.endswith("the goal already holds: nothing to do")
    assert second.endswith("the goal does not hold yet")


def test_validate_as_a_given_model_and_refusals(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "e.lp"
    path.write_text(write_instance(ExtendedInstance(3, 4, (0, 90, 0), (0, 0, 0))))
    status, out, _ = run(["validate", "--model", "simple", str(path)], capsys)
    assert status == 1
    assert "the file is an instance of the extended model, not of the simple one" in out
    assert "unexpected fact connected/2 in an instance of the simple model" in out
    other = tmp_path / "blocks.lp"
    other.write_text("block(a). on(a,table,0).\n")
    status, _, err = run(["validate", str(path), str(other)], capsys)
    assert status == 2 and err.startswith(f"{other}: not an instance of a domain macrogen knows")
    status, _, err = run(["validate", "--model", "round", str(path)], capsys)
    assert status == 2 and "unknown model 'round'" in err
    status, _, err = run(["validate", str(tmp_path / "missing.lp")], capsys)
    assert status == 2 and "no such instance file" in err


@pytest.mark.skipif(not (STUDY / "instances").is_dir(), reason="the study's files are absent")
def test_validate_accepts_every_instance_of_the_study(capsys: pytest.CaptureFixture[str]) -> None:
    files = sorted(str(p) for p in (STUDY / "instances").rglob("*.asp"))
    assert files
    status, out, _ = run(["validate", "--json", *files], capsys)
    reports = json.loads(out)
    assert status == 0, [r["problems"] for r in reports if r["problems"]]
    assert all(r["consistent"] and r["goal_holds"] is False for r in reports)
    assert {r["model"] for r in reports} == {"simple", "extended"}


def test_plan_refuses_an_inconsistent_instance(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "p.lp"
    path.write_text(SEEDED)
    status, out, err = run(["plan", SAES, str(path), "--start-horizon", "auto"], capsys)
    assert status == 2 and out == ""
    assert err.startswith(f"{path}:7:1: joint/1 must be joint(1..2) for 3 links")
    assert f"(and {len(SEEDED_EXPECTED) - 1} more problems: macrogen validate {path})" in err


def test_an_instance_whose_intervals_would_fill_memory_is_refused_before_grounding(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`time(0..timemax)` with a horizon of two billion was grounded whole by the instance
    reader (found by the fuzzer: the test process grew past 3 GB); the interval's size is
    known from its bounds, so the file is refused at the interval's statement."""
    (one,) = [p for p in THREE.read_text().splitlines() if p.startswith("#const timemax")]
    text = THREE.read_text().replace(one, "#const timemax = 2147483647 .")
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if ln.startswith("time("))
    path = tmp_path / "huge.lp"
    path.write_text(text)
    status, out, err = run(["plan", SAES, str(path)], capsys)
    assert status == 2 and out == ""
    # 2**31 time steps, 3 links and 2 joints
    assert err.startswith(f"{path}:{line}:1: the intervals of this file make 2,147,483,653 atoms")
    assert "0..timemax alone has 2,147,483,648 elements" in err and len(err.splitlines()) == 1
    # the same instance with its own horizon reads as before
    small = tmp_path / "small.lp"
    small.write_text(text.replace("2147483647", "1000"))
    assert read_instance(small).links == 3


# ---------------------------------------------------------------------------------------------
# plans replayed


@pytest.fixture
def instance(tmp_path: Path) -> tuple[ExtendedInstance, Path]:
    ((_, inst),) = generate("extended", [4], [4], 1, 5)
    assert isinstance(inst, ExtendedInstance)
    path = tmp_path / "i.lp"
    path.write_text(write_instance(inst))
    return inst, path


def test_validate_replays_json_plans(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], instance: tuple[ExtendedInstance, Path]
) -> None:
    inst, path = instance
    steps = optimal_plan(inst)
    good = tmp_path / "good.json"
    good.write_text(json.dumps({"status": "solved", "plan": steps}))
    status, out, _ = run(["validate", "--plan", str(good), str(path)], capsys)
    assert status == 0
    assert out.splitlines()[-1].startswith(f"{good}: valid plan of {len(steps)} steps")
    # the first step (a move or a take) dropped: the next one cannot apply
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps(steps[1:]))
    status, out, _ = run(["validate", "--plan", str(broken), "--json", str(path)], capsys)
    data = json.loads(out)
    assert status == 1 and not data["plan"]["valid"]
    expected = validate_plan(inst, steps[1:])
    assert expected.illegal is not None
    assert data["plan"]["failure"] == str(expected.illegal)
    assert data["plan"]["failure"].startswith(f"step {steps[1]['step']}: ")
    short = tmp_path / "short.json"
    short.write_text(json.dumps(steps[:-1]))
    status, out, _ = run(["validate", "--plan", str(short), str(path)], capsys)
    assert status == 1 and "the goal does not hold at the end: link" in out
    bad = tmp_path / "bad.json"
    bad.write_text('[{"step": 0,\n "action": }]')
    status, _, err = run(["validate", "--plan", str(bad), str(path)], capsys)
    assert status == 2 and err.startswith(f"{bad}:2:12: not JSON")


def clingo_output(encoding: str, instance: Path, horizon: int, *extra: str) -> str:
    """clingo's own printed output (python -m clingo), as the study kept its solutions."""
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "clingo",
            encoding,
            str(instance),
            "-c",
            f"timemax={horizon}",
            *extra,
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert "Answer:" in done.stdout or "UNSATISFIABLE" in done.stdout, done.stderr
    return done.stdout


def test_validate_replays_clingos_printed_answers(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], instance: tuple[ExtendedInstance, Path]
) -> None:
    inst, path = instance
    opt = extended_optimum(inst)
    answer = tmp_path / "solution.asp"
    answer.write_text(clingo_output(SAES, path, opt))
    status, out, _ = run(["validate", "--plan", str(answer), str(path)], capsys)
    assert status == 0, out
    assert f"valid plan of {opt} steps" in out
    # every atom shown (no #show): the fluents are left aside, and named
    everything = tmp_path / "all.asp"
    no_show = tmp_path / "noshow.lp"
    no_show.write_text(Path(SAES).read_text().replace("#show", "% #show"))
    everything.write_text(clingo_output(str(no_show), path, opt))
    status, out, _ = run(["validate", "--plan", str(everything), str(path)], capsys)
    assert status == 0
    assert "note: left aside, not actions of the domain with the time step last:" in out
    assert "hasAngle/3 (" in out
    # facts, one a line, without the first step (a move or a take, so that the next one cannot
    # apply): the place is the fact's
    facts = tmp_path / "plan.lp"
    lines = [
        f"{s['action']}({','.join(map(str, [*s['args'], s['step']]))})."
        for s in optimal_plan(inst)[1:]
    ]
    facts.write_text("\n".join(reversed(lines)) + "\n")
    status, out, _ = run(["validate", "--plan", str(facts), str(path)], capsys)
    assert status == 1 and f"{facts}:{len(lines)}:1: step 1: " in out
    unsat = tmp_path / "unsat.txt"
    assert opt > 2  # one step reaches no goal: clingo says UNSATISFIABLE at once
    unsat.write_text(clingo_output(SAES, path, 1))
    status, _, err = run(["validate", "--plan", str(unsat), str(path)], capsys)
    assert status == 2 and "holds no answer" in err


# ---------------------------------------------------------------------------------------------
# states held in the middle of a session


def test_held_states_are_written_read_and_checked(tmp_path: Path) -> None:
    inst = ExtendedInstance(4, 4, (0, 90, 0, 90), (0, 0, 0, 0), centre=2, grasped=((0, 2), (1, 3)))
    text = write_instance(inst)
    assert "grasped(0,2,0). in_hand(2,0).\n" in text and "free(" not in text
    path = tmp_path / "held.lp"
    path.write_text(text)
    assert read_instance(path) == inst
    _, verdict = check_instance(str(path))
    assert verdict.ok and "links 2 and 3 in hand" in verdict.summary
    alone = tmp_path / "alone.lp"
    alone.write_text(text.replace("grasped(1,3,0). in_hand(3,0).", "free(1,0)."))
    _, verdict = check_instance(str(alone))
    assert [p.message for p in verdict.problems] == [
        "gripper 0 holds link 2 alone: no action frees one gripper (release_links lets go "
        "of two links, both held)"
    ]
    elsewhere = tmp_path / "elsewhere.lp"
    elsewhere.write_text(text.replace("in_centre(2,0).", "in_centre(3,0)."))
    _, verdict = check_instance(str(elsewhere))
    assert "not the links 3 and 4 of the centred joint 3" in verdict.problems[0].message
    loose = tmp_path / "loose.lp"
    loose.write_text(text.replace(" in_hand(3,0).", " in_hand(4,0)."))
    _, verdict = check_instance(str(loose))
    messages = " | ".join(p.message for p in verdict.problems)
    assert "in_hand(4,0), but no grasped(G,4,0)" in messages
    assert "grasped(1,3,0) without in_hand(3,0)" in messages


def held_instances() -> list[ExtendedInstance]:
    out = []
    for links, n in ((2, 4), (3, 3), (3, 4), (4, 3)):
        for _, drawn in generate("extended", [links], [n], 6, 11):
            assert isinstance(drawn, ExtendedInstance)
            for centre in range(1, links):
                for grasped in (((0, centre), (1, centre + 1)), ((0, centre + 1), (1, centre))):
                    fields = (drawn.links, n, drawn.initial, drawn.goal)
                    out.append(ExtendedInstance(*fields, centre=centre, grasped=grasped))
    return out


def test_held_optimum_is_the_bfs_optimum_and_its_plan_and_bound_hold() -> None:
    for inst in held_instances():
        opt = extended_optimum(inst)
        assert bfs_optimum(inst, 14) == opt, inst
        assert extended_lower_bound(inst) <= opt
        plan = optimal_plan(inst)
        assert len(plan) == opt and validate_plan(inst, plan).ok


def test_the_encoding_plans_held_states_at_the_optimum(tmp_path: Path) -> None:
    from macrogen.plan import plan

    for inst in held_instances()[::9]:
        path = tmp_path / "held.lp"
        path.write_text(write_instance(inst))
        result = plan(SAES, str(path), start_horizon="auto", lower_bound=generic_lower_bound)
        assert result.length == extended_optimum(inst) and result.optimal
        assert validate_plan(inst, [s.to_json() for s in result.steps]).ok


# ---------------------------------------------------------------------------------------------
# the seam


def test_plugins_are_found_by_the_instance_and_generic_layers_import_no_domain(
    tmp_path: Path,
) -> None:
    path = tmp_path / "s.lp"
    inst = SimpleInstance(3, 4, (0, 90, 0), (0, 0, 0))
    path.write_text(write_instance(inst))
    assert plugin_for(path).name == "articulated"
    assert generic_lower_bound(path) == simple_optimum(inst) == 2  # two relative angles turn
    other = tmp_path / "blocks.lp"
    other.write_text("block(a).\n")
    assert find_plugin(other) is None and generic_lower_bound(other) is None
    with pytest.raises(InputError, match="not an instance of a domain macrogen knows"):
        plugin_for(other)
    generic = [ROOT / "macrogen" / "report.py"]
    for package in ("plan", "check", "bench", "parse", "asp", "suggest"):
        generic += sorted((ROOT / "macrogen" / package).rglob("*.py"))
    for module in generic:
        tree = ast.parse(module.read_text())
        names = [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)] + [
            a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names
        ]
        assert not [n for n in names if n.startswith("macrogen.domains")], module


def test_a_macro_step_is_replayed_through_its_expansion_and_says_so(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: a step named anything, whose expansion held a whole valid plan,
    passed as "valid plan of 1 step" with no word that its name was never checked."""
    from macrogen.domains import articulated as A

    ((_, inst),) = A.generate("extended", [3], [4], 1, 11)
    path = tmp_path / "i.lp"
    path.write_text(A.write_instance(inst))
    saes = str(Path(__file__).resolve().parent.parent / "encodings/base/saes.lp")
    assert main(["plan", saes, str(path), "--json"]) == 0
    steps = json.loads(capsys.readouterr().out)["plan"]
    inner = [{"action": s["action"], "args": s["args"]} for s in steps]
    fake = [{"step": 0, "action": "anything", "args": [9], "expands_to": inner}]
    plan_file = tmp_path / "p.json"
    plan_file.write_text(json.dumps(fake))
    assert main(["validate", str(path), "--plan", str(plan_file)]) == 0
    out = capsys.readouterr().out
    assert "valid plan of 1 step" in out and "name and arguments are not checked" in out


def test_an_instance_clingo_cannot_read_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: a syntax error was listed as the instance's problem with exit 1
    (inconsistent), where docs/cli.md promises 2 for bad input."""
    bad = tmp_path / "syn.lp"
    bad.write_text("hasAngle(1,0,0).\nfoo(\n")
    assert main(["validate", str(bad)]) == 2
    assert f"{bad}:3:1: syntax error" in capsys.readouterr().out
