"""Tests of macrogen.domains.articulated: the instance format, the generator, the simulator,
the optima (checked against exhaustive breadth-first search) and the shipped encodings
(checked against the simulator)."""

from __future__ import annotations

import itertools
import random
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import clingo
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from macrogen.cli import main
from macrogen.domains.articulated import (
    ExtendedInstance,
    ExtendedState,
    IllegalAction,
    Instance,
    SimpleInstance,
    SimpleState,
    applicable,
    apply,
    bfs_angle_distances,
    bfs_optimum,
    extended_lower_bound,
    extended_optimum,
    generate,
    goal_reached,
    initial_state,
    lower_bound,
    optimal_plan,
    optimum,
    parse_instance,
    read_instance,
    simple_optimum,
    successors,
    validate_plan,
    write_instance,
)
from macrogen.errors import InputError

ENCODINGS = Path(__file__).resolve().parent.parent / "encodings" / "base"
ANGLE_COUNTS = [2, 3, 4, 5, 6, 8, 9, 10, 12, 18, 36]

# ---------------------------------------------------------------------------------------------
# helpers


def ext(
    initial: tuple[int, ...], goal: tuple[int | None, ...], n: int = 4, centre: int | None = None
) -> ExtendedInstance:
    """An extended instance from angles in degrees."""
    return ExtendedInstance(len(initial), n, initial, goal, centre)


def simple(initial: tuple[int, ...], goal: tuple[int | None, ...], n: int = 4) -> SimpleInstance:
    return SimpleInstance(len(initial), n, initial, goal)


def state(
    angles: tuple[int, ...],
    centre: int | None = None,
    free: tuple[int, ...] = (0, 1),
    grasped: tuple[tuple[int, int], ...] = (),
    in_hand: tuple[int, ...] = (),
) -> ExtendedState:
    return ExtendedState(angles, centre, frozenset(free), frozenset(grasped), frozenset(in_hand))


def run_plan(inst: Instance, calls: list[tuple[str, tuple[int, ...]]]) -> Any:
    current = initial_state(inst)
    for action, args in calls:
        current = apply(inst, current, action, args)
    return current


def partial_goals(links: int, angles: tuple[int, ...]) -> Iterator[tuple[int | None, ...]]:
    """Every goal: for each link an angle or None."""
    yield from itertools.product((None, *angles), repeat=links)


def bfs_for_goal(distances: dict[tuple[int, ...], int], goal: tuple[int | None, ...]) -> int:
    return min(
        d
        for vector, d in distances.items()
        if all(g is None or v == g for v, g in zip(vector, goal, strict=True))
    )


@st.composite
def instances(draw: st.DrawFn, model: str | None = None, partial: bool = True) -> Instance:
    chosen = model or draw(st.sampled_from(["simple", "extended"]))
    links = draw(st.integers(2, 9))
    n = draw(st.sampled_from(ANGLE_COUNTS))
    g = 360 // n
    angle = st.integers(0, n - 1).map(lambda k: k * g)
    initial = tuple(draw(angle) for _ in range(links))
    wanted = st.none() | angle if partial else angle
    goal = tuple(draw(wanted) for _ in range(links))
    timemax = draw(st.integers(0, 60))
    if chosen == "simple":
        return SimpleInstance(links, n, initial, goal, timemax)
    centre = draw(st.none() | st.integers(1, links - 1))
    return ExtendedInstance(links, n, initial, goal, centre, timemax)


# ---------------------------------------------------------------------------------------------
# reading and writing


@settings(max_examples=80, deadline=None)
@given(instances())
def test_write_then_read_gives_the_instance_back(inst: Instance) -> None:
    assert parse_instance(write_instance(inst), "x.lp") == inst


def test_read_instance_reads_a_written_file(tmp_path: Path) -> None:
    inst = ext((0, 90, 180, 270), (270, None, 0, 90), centre=2)
    path = tmp_path / "i.asp"
    path.write_text(write_instance(inst))
    assert read_instance(path) == inst
    assert read_instance(str(path)) == inst


def test_written_simple_layout_is_the_published_one() -> None:
    inst = SimpleInstance(3, 4, (0, 90, 270), (180, 0, 0))
    assert write_instance(inst) == (
        "angles(0). angles(90). angles(180). angles(270).\n"
        "#const granularity = 90 .\n"
        "#const timemax = 1 .\n"
        "time(0..timemax).\n"
        "joint(1..3).\n"
        "hasAngle(1,0,0).\nhasAngle(2,90,0).\nhasAngle(3,270,0).\n"
        "isLinked(1,2).\nisLinked(2,3).\n"
        "goal(1,180).\ngoal(2,0).\ngoal(3,0).\n"
    )


def test_written_extended_layout_is_the_published_one() -> None:
    inst = ExtendedInstance(3, 2, (0, 180, 0), (180, None, 0), centre=2)
    assert write_instance(inst) == (
        "angles(0). angles(180).\n"
        "#const granularity = 180 .\n"
        "#const timemax = 10 .\n"
        "time(0..timemax).\n"
        "gripper(0). gripper(1).\n"
        "link(1..3).\n"
        "joint(1..2).\n"
        "free(0,0). free(1,0).\n"
        "in_centre(2,0).\n"
        "hasAngle(1,0,0).\nhasAngle(2,180,0).\nhasAngle(3,0,0).\n"
        "connected(1,1). connected(1,2).\nconnected(2,2). connected(2,3).\n"
        "goal(1,180).\ngoal(3,0).\n"
    )


PUBLISHED_SIMPLE = """angles(0).
angles(120).
angles(240).
#const granularity = 120 .
#const maxspan = 50 .
time(0..maxspan).
joint(1..3).
hasAngle(1,120,0).
hasAngle(2,240,0).
hasAngle(3,0,0).
isLinked(1,2).
isLinked(2,3).
:- not hasAngle(1,0,_).
:- not hasAngle(2,240,maxspan).
:- not hasAngle(3,120,timemax).
"""

PUBLISHED_EXTENDED = """angles(0).
angles(90).
angles(180).
angles(270).
#const granularity = 90 .
#const timemax = 1 .
time(0..timemax).
gripper(0).
gripper(1).
link(1..4).
joint(1..3).
free(0,0).
free(1,0).
in_centre(3,0).
hasAngle(1,0,0).
hasAngle(2,0,0).
hasAngle(3,180,0).
hasAngle(4,270,0).
connected(1,1).
connected(1,2).
connected(2,2).
connected(2,3).
connected(3,3).
connected(3,4).
goal(1,0).
goal(2,90).
goal(3,90).
goal(4,180)."""

TERSE_EXTENDED = """% a comment, rules, pools, an expression and odd spacing
angles( 0 ; 120 ; 240 ).   #const granularity=360/3.
#const timemax=4. time(0..timemax).
gripper(0..1). link(1..3). joint(1..2).
free(G,0) :- gripper(G).
hasAngle(L,0,0) :- link(L).
connected(J,(J;J+1)) :- joint(J).
goal(3,240). #show goal/2.
"""


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (PUBLISHED_SIMPLE, SimpleInstance(3, 3, (120, 240, 0), (0, 240, 120), timemax=50)),
        (
            PUBLISHED_EXTENDED,
            ExtendedInstance(4, 4, (0, 0, 180, 270), (0, 90, 90, 180), centre=3, timemax=1),
        ),
        (TERSE_EXTENDED, ExtendedInstance(3, 3, (0, 0, 0), (None, None, 240), timemax=4)),
    ],
    ids=["published-simple-constraint-goals", "published-extended", "terse-extended"],
)
def test_reads_real_format_variants(text: str, expected: Instance, tmp_path: Path) -> None:
    path = tmp_path / "p_4_4-n2.asp"
    path.write_text(text)
    assert read_instance(path) == expected


BASE = write_instance(ExtendedInstance(3, 4, (0, 90, 180), (0, 0, 0), centre=1))
SIMPLE_BASE = write_instance(SimpleInstance(3, 4, (0, 90, 180), (0, 0, None)))


@pytest.mark.parametrize(
    ("text", "message", "line"),
    [
        (BASE.replace("link(1..3).", "link(1..3"), "syntax error", 7),
        (BASE + "hasAngle(2,180,0).\n", "link 2 has two initial angles, 90 and 180", 18),
        (BASE.replace("hasAngle(2,90,0).\n", ""), "link 2 has no initial angle", 0),
        (BASE.replace("hasAngle(2,90,0).", "hasAngle(2,45,0)."), "45 is not an angle", 11),
        (BASE.replace("granularity = 90", "granularity = 60"), "granularity 60 is not 360/n", 2),
        (BASE.replace("#const granularity = 90 .\n", ""), "no #const granularity", 0),
        (BASE.replace(" angles(270).", ""), "angles/1 lacks 270", 2),
        (BASE.replace("angles(0).", "angles(0). angles(45)."), "angle 45 is not one of", 1),
        (BASE.replace("link(1..3).", "link(1..2). link(4)."), "must number the links 1..N", 0),
        (BASE.replace("joint(1..2).", "joint(1..3)."), "joint/1 must be joint(1..2)", 7),
        (BASE + "goal(1,90).\n", "link 1 has two goals, 0 and 90", 18),
        (BASE + "goal(4,90).\n", "4 is not a link", 18),
        (BASE.replace("in_centre(1,0).", "in_centre(1,1)."), "at time 0", 9),
        (BASE.replace("in_centre(1,0).", "in_centre(1,0). in_centre(2,0)."), "two joints", 9),
        (BASE.replace("in_centre(1,0).", "in_centre(3,0)."), "3 is not a joint", 9),
        (BASE.replace("hasAngle(1,0,0).", "hasAngle(1,0,2)."), "angles at time 0", 10),
        (BASE.replace(" connected(2,3).", ""), "connected(2,3) is missing", 0),
        (BASE.replace("free(0,0). ", ""), "free(0,0) is missing", 0),
        (BASE.replace("gripper(1).", "gripper(1). gripper(2)."), "gripper(2) does not belong", 5),
        (BASE.replace("time(0..timemax).", "time(1..timemax)."), "time/1 must be 0..T", 4),
        (BASE + "isLinked(1,2).\n", "mixes the simple model", 0),
        (BASE + "{ goal(3,90) }.\n", "an instance states facts", 18),
        (BASE + ":- link(1).\n", "the only constraints an instance may have are goals", 18),
        (BASE + "p(X).\n", "unsafe variables", 18),
        (BASE + "goal(a,0).\n", "the arguments must be integers", 18),
        (BASE + "#program step(t).\nfoo(t).\n", "no program parts but base", 19),
        (SIMPLE_BASE + "foo(1).\n", "unexpected fact foo/1", 13),
        (SIMPLE_BASE.replace("isLinked(2,3).", "isLinked(1,3)."), "isLinked(1,3) does not", 10),
        (SIMPLE_BASE + "goal(1,90).\n", "link 1 has two goals", 13),
        (
            "angles(0). angles(180).\n#const granularity = 180 .\ntime(0..1).\n",
            "not an articulated-object instance",
            0,
        ),
    ],
)
def test_bad_instances_give_one_line_errors_with_locations(
    text: str, message: str, line: int, tmp_path: Path
) -> None:
    path = tmp_path / "bad.lp"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        read_instance(path)
    err = caught.value
    assert message in err.message
    assert "\n" not in str(err)
    assert err.location is not None and err.location.file == str(path)
    assert err.location.line == line
    assert str(err).startswith(f"{path}:{line}:" if line else f"{path}: ")


def test_missing_file_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such instance file") as caught:
        read_instance(tmp_path / "nope.lp")
    assert caught.value.location is not None
    assert caught.value.location.file == str(tmp_path / "nope.lp")


def test_instances_check_their_fields() -> None:
    with pytest.raises(ValueError, match="at least 2 links"):
        SimpleInstance(1, 4, (0,), (0,))
    with pytest.raises(ValueError, match="do not divide 360"):
        SimpleInstance(2, 7, (0, 0), (0, 0))
    with pytest.raises(ValueError, match="not an angle"):
        ExtendedInstance(2, 4, (0, 45), (0, 0))
    with pytest.raises(ValueError, match="not a joint"):
        ExtendedInstance(2, 4, (0, 0), (0, 0), centre=2)


# ---------------------------------------------------------------------------------------------
# the generator and its command


def test_generator_is_deterministic_and_laid_out_by_class() -> None:
    first = generate("extended", [4, 5], [4, 6], 3, seed=7)
    assert first == generate("extended", [4, 5], [4, 6], 3, seed=7)
    assert first != generate("extended", [4, 5], [4, 6], 3, seed=8)
    assert [path for path, _ in first] == [
        f"{links}_{n}/instance_{k:02d}.lp" for links in (4, 5) for n in (4, 6) for k in (1, 2, 3)
    ]
    for path, inst in first:
        links, n = map(int, path.split("/")[0].split("_"))
        assert (inst.links, inst.angle_count, inst.model) == (links, n, "extended")
        assert inst.initial != inst.goal
        assert None not in inst.goal


def test_generator_classes_do_not_depend_on_each_other() -> None:
    alone = dict(generate("simple", [6], [8], 5, seed=1))
    together = dict(generate("simple", [4, 6], [4, 8], 5, seed=1))
    assert all(together[path] == inst for path, inst in alone.items())


def test_generator_defaults_give_the_study_sizes_and_spread_the_centre() -> None:
    insts = generate("extended", [4, 5, 6, 7, 8, 10, 11, 12], [4, 6, 8, 12], 10, seed=0)
    assert len(insts) == 320
    centres = {inst.centre for _, inst in insts if isinstance(inst, ExtendedInstance)}
    assert None in centres and set(range(1, 12)) <= centres
    assert not any(goal_reached(inst, initial_state(inst)) for _, inst in insts)


@pytest.mark.parametrize(
    ("args", "match"),
    [
        (("extended", [1], [4], 1, 0), "at least 2 links"),
        (("extended", [4], [7], 1, 0), "do not divide 360"),
        (("other", [4], [4], 1, 0), "unknown model"),
    ],
)
def test_generator_rejects_bad_arguments(args: tuple[Any, ...], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        generate(*args)


def test_generate_command_writes_readable_instances(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    argv = ["generate", "--model", "simple", "--links", "3,4", "--angles", "4"]
    assert main([*argv, "--per-class", "2", "--seed", "5", "--out", str(out)]) == 0
    printed = capsys.readouterr().out.strip()
    assert printed.startswith(f"wrote 4 simple instances to {out}")
    assert "\n" not in printed
    expected = dict(generate("simple", [3, 4], [4], 2, seed=5))
    files = sorted(p.relative_to(out).as_posix() for p in out.rglob("*.lp"))
    assert files == sorted(expected)
    for relative, inst in expected.items():
        assert read_instance(out / relative) == inst


@pytest.mark.parametrize(
    "bad",
    [
        ["--model", "simple", "--links", "1,4"],
        ["--model", "simple", "--angles", "7"],
        ["--model", "simple", "--angles", "four"],
        ["--model", "wobbly"],
        ["--model", "simple", "--per-class", "0"],
    ],
)
def test_generate_command_rejects_bad_arguments(
    bad: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as caught:
        main(["generate", *bad, "--out", str(tmp_path)])
    assert caught.value.code == 2
    errors = capsys.readouterr().err.splitlines()
    assert len(errors) == 1 and "error:" in errors[0]


def test_generate_command_reports_an_unusable_output(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    code = main(["generate", "--model", "extended", "--per-class", "1", "--out", str(blocker)])
    assert code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--out is a file: instances are written into a directory" in err


# ---------------------------------------------------------------------------------------------
# the simulator: one test per precondition, then effects

THREE = ext((0, 90, 180), (0, 0, 0))
HELD = state((0, 90, 180), centre=2, free=(), grasped=((0, 3), (1, 2)), in_hand=(2, 3))


@pytest.mark.parametrize(
    ("current", "action", "args", "reason"),
    [
        (state((0, 90, 180)), "fly", (1,), "fly is not an action of the extended model"),
        (state((0, 90, 180)), "move_link_to_central", (1, 1), "takes 3 arguments, not 2"),
        (state((0, 90, 180)), "move_link_to_central", (1, "1", 0), "must be integers"),
        (state((0, 90, 180)), "move_link_to_central", (4, 3, 0), "link 4 does not exist"),
        (state((0, 90, 180)), "move_link_to_central", (1, 3, 0), "joint 3 does not exist"),
        (state((0, 90, 180)), "move_link_to_central", (1, 1, 2), "gripper 2 does not exist"),
        (state((0, 90, 180)), "move_link_to_central", (3, 1, 0), "joint 1 does not connect link 3"),
        (HELD, "move_link_to_central", (1, 1, 0), "gripper 0 is not free"),
        (
            state((0, 90, 180), free=(0,), grasped=((1, 1),), in_hand=(1,)),
            "move_link_to_central",
            (1, 1, 0),
            "link 1 is in hand",
        ),
        (state((0, 90, 180), 1), "move_link_to_central", (2, 1, 0), "joint 1 is already in the"),
        (state((0, 90, 180), 1), "take_links_to_move", (2, 3, 2, 0, 1), "joint 2 is not in the c"),
        (state((0, 90, 180), 1), "take_links_to_move", (1, 3, 1, 0, 1), "does not connect link 3"),
        (state((0, 90, 180), 1), "take_links_to_move", (1, 1, 1, 0, 1), "the same link 1"),
        (state((0, 90, 180), 1), "take_links_to_move", (1, 2, 1, 0, 0), "the same gripper 0"),
        (
            state((0, 90, 180), 1, free=(0,)),
            "take_links_to_move",
            (1, 2, 1, 0, 1),
            "gripper 1 is not free",
        ),
        (
            state((0, 90, 180), 1, in_hand=(2,)),
            "take_links_to_move",
            (1, 2, 1, 0, 1),
            "link 2 is in hand",
        ),
        (HELD, "changeAngle", (3, 2, 2, 270, 180, 0, 1), None),
        (HELD, "changeAngle", (2, 3, 2, 0, 90, 1, 0), None),
        (
            state((0, 90, 180), 1, (), ((0, 3), (1, 2)), (2, 3)),
            "changeAngle",
            (3, 2, 2, 270, 180, 0, 1),
            "joint 2 is not in the centre",
        ),
        (HELD, "changeAngle", (3, 1, 2, 270, 180, 0, 1), "joint 2 does not connect link 1"),
        (HELD, "changeAngle", (3, 2, 2, 270, 180, 1, 0), "gripper 1 does not hold link 3"),
        (HELD, "changeAngle", (3, 2, 2, 270, 180, 0, 0), "the same gripper 0"),
        (HELD, "changeAngle", (3, 2, 2, 180, 90, 0, 1), "link 3 is at angle 180, not 90"),
        (HELD, "changeAngle", (3, 2, 2, 0, 180, 0, 1), "angle 0 is not one step of 90 from 180"),
        (HELD, "changeAngle", (3, 2, 2, 225, 180, 0, 1), "225 is not an angle"),
        (HELD, "release_links", (3, 2, 2, 0, 1), None),
        (HELD, "release_links", (2, 3, 2, 0, 1), "gripper 0 does not hold link 2"),
        (HELD, "release_links", (3, 2, 1, 0, 1), "joint 1 does not connect link 3"),
        (HELD, "release_links", (3, 3, 2, 0, 1), "the same link 3"),
        (
            state((0, 90, 180), 1, (), ((0, 3), (1, 2)), (2, 3)),
            "release_links",
            (3, 2, 2, 0, 1),
            None,
        ),
    ],
)
def test_extended_preconditions_report_their_reason(
    current: ExtendedState, action: str, args: tuple[Any, ...], reason: str | None
) -> None:
    found = applicable(THREE, current, action, args)
    if reason is None:
        assert found is None
        apply(THREE, current, action, args)
    else:
        assert found is not None and reason in found
        with pytest.raises(IllegalAction) as caught:
            apply(THREE, current, action, args)
        assert caught.value.reason == found


@pytest.mark.parametrize(
    ("args", "reason"),
    [
        ((4, 3, 90, 0), "link 4 does not exist"),
        ((2, 0, 0, 90), "link 2 is linked to 1, not to 0"),
        ((2, 1, 180, 0), "link 2 is at angle 90, not 0"),
        ((2, 1, 270, 90), "angle 270 is not one step of 90 from 90"),
        ((1, 0, 90, 0), None),
        ((1, 0, 270, 0), None),
        ((3, 2, 270, 180), None),
    ],
)
def test_simple_preconditions_report_their_reason(
    args: tuple[int, ...], reason: str | None
) -> None:
    inst = simple((0, 90, 180), (0, 0, 0))
    found = applicable(inst, initial_state(inst), "changeAngleF", args)
    assert found == reason if reason is None else (found is not None and reason in found)


def test_extended_effects() -> None:
    inst = ext((0, 90, 180, 270), (0, 0, 0, 0), centre=3)
    start = initial_state(inst)
    assert start == state((0, 90, 180, 270), 3)
    moved = apply(inst, start, "move_link_to_central", (2, 2, 1))
    assert moved == state((0, 90, 180, 270), 2)  # the old centre leaves; the gripper stays free
    held = apply(inst, moved, "take_links_to_move", (3, 2, 2, 1, 0))
    assert held == state((0, 90, 180, 270), 2, (), ((1, 3), (0, 2)), (2, 3))
    upper = apply(inst, held, "changeAngle", (3, 2, 2, 90, 180, 1, 0))
    assert upper.angles == (0, 90, 90, 180)  # links 3 and 4 turn by -90
    lower = apply(inst, upper, "changeAngle", (2, 3, 2, 180, 90, 0, 1))
    assert lower.angles == (90, 180, 90, 180)  # links 1 and 2 turn by +90
    released = apply(inst, lower, "release_links", (2, 3, 2, 0, 1))
    assert released == state((90, 180, 90, 180), 2)


def test_rotations_cross_the_wrap_both_ways() -> None:
    inst = ext((0, 330), (0, 0), n=12, centre=1)
    held = run_plan(inst, [("take_links_to_move", (2, 1, 1, 0, 1))])
    up = apply(inst, held, "changeAngle", (2, 1, 1, 0, 330, 0, 1))
    assert up.angles == (0, 0)
    down = apply(inst, up, "changeAngle", (2, 1, 1, 330, 0, 0, 1))
    assert down.angles == (0, 330)
    assert applicable(inst, up, "changeAngle", (1, 2, 1, 330, 0, 1, 0)) is None
    sim = simple((330, 300), (0, 330), n=12)
    assert apply(sim, initial_state(sim), "changeAngleF", (1, 0, 0, 330)).angles == (0, 330)
    assert extended_optimum(inst) == bfs_optimum(inst, 5) == 2
    assert simple_optimum(sim) == bfs_optimum(sim, 5) == 1


def test_simple_effect_turns_the_links_beyond() -> None:
    inst = simple((0, 90, 180, 270), (0, 0, 0, 0))
    after = apply(inst, initial_state(inst), "changeAngleF", (2, 1, 180, 90))
    assert after == SimpleState((0, 180, 270, 0))


def test_successors_are_exactly_the_applicable_actions() -> None:
    inst = ext((0, 90, 180), (0, 0, 0), n=4, centre=None)
    current = run_plan(
        inst, [("move_link_to_central", (2, 2, 0)), ("take_links_to_move", (2, 3, 2, 1, 0))]
    )
    found = {(a, args) for a, args, _ in successors(inst, current)}
    brute = set()
    for action, arity in (("changeAngle", 7), ("release_links", 5), ("take_links_to_move", 5)):
        ranges = {5: [range(1, 4), range(1, 4), range(1, 3), range(2), range(2)]}
        if arity == 7:
            ranges[7] = [
                range(1, 4),
                range(1, 4),
                range(1, 3),
                inst.angles,
                inst.angles,
                range(2),
                range(2),
            ]
        for args in itertools.product(*ranges[arity]):
            if applicable(inst, current, action, args) is None:
                brute.add((action, args))
    for args in itertools.product(range(1, 4), range(1, 3), range(2)):
        if applicable(inst, current, "move_link_to_central", args) is None:
            brute.add(("move_link_to_central", args))
    assert found == brute
    assert len(found) == 4 + 2  # upper and lower, each way; the release in both orders


# ---------------------------------------------------------------------------------------------
# plans


def test_validate_plan_accepts_a_plan_with_a_macro_and_idle_steps() -> None:
    inst = ext((0, 0, 0), (0, 90, 90))
    plan = [
        {
            "step": 0,
            "action": "linkToCentralTake",
            "args": [1, 2, 1, 0, 1],
            "expands_to": [
                {"action": "move_link_to_central", "args": [1, 1, 0]},
                {"action": "take_links_to_move", "args": [2, 1, 1, 0, 1]},
            ],
        },
        {"step": 3, "action": "changeAngle", "args": [2, 1, 1, 90, 0, 0, 1]},
    ]
    verdict = validate_plan(inst, plan)
    assert verdict.ok and verdict.actions == 3 and str(verdict) == "valid plan (3 actions)"


def test_validate_plan_reports_the_first_illegal_step() -> None:
    inst = ext((0, 0, 0), (0, 90, 90))
    plan = [
        {"step": 0, "action": "move_link_to_central", "args": [1, 1, 0]},
        {
            "step": 1,
            "action": "take_changeAngle_release",
            "args": [],
            "expands_to": [
                {"action": "take_links_to_move", "args": [2, 1, 1, 0, 1]},
                {"action": "changeAngle", "args": [2, 1, 1, 180, 0, 0, 1]},
                {"action": "release_links", "args": [2, 1, 1, 0, 1]},
            ],
        },
    ]
    verdict = validate_plan(inst, plan)
    assert not verdict.ok and verdict.illegal is not None
    illegal = verdict.illegal
    assert (illegal.index, illegal.step, illegal.part) == (1, 1, 1)
    assert (illegal.action, illegal.args) == ("changeAngle", (2, 1, 1, 180, 0, 0, 1))
    assert "not one step" in illegal.reason and "step 1, action 2" in str(verdict)


def test_validate_plan_reports_links_off_their_goal() -> None:
    inst = ext((0, 0, 0), (90, 90, None))
    verdict = validate_plan(
        inst,
        [
            {"step": 0, "action": "move_link_to_central", "args": [2, 2, 1]},
            {"step": 1, "action": "take_links_to_move", "args": [2, 3, 2, 0, 1]},
            {"step": 2, "action": "changeAngle", "args": [2, 3, 2, 90, 0, 0, 1]},
        ],
    )
    assert verdict.illegal is None and verdict.wrong_links == ()
    assert verdict.ok
    short = validate_plan(inst, [{"step": 0, "action": "move_link_to_central", "args": [2, 2, 1]}])
    assert not short.ok and short.wrong_links == (1, 2) and "links 1, 2" in str(short)


@pytest.mark.parametrize(
    ("plan", "reason"),
    [
        ([{"step": 0, "action": "changeAngleF", "args": [1, 0, 90, 0]}] * 2, "two actions"),
        (
            [
                {"step": 2, "action": "changeAngleF", "args": [1, 0, 90, 0]},
                {"step": 1, "action": "changeAngleF", "args": [1, 0, 180, 90]},
            ],
            "comes after 2",
        ),
        ([{"step": -1, "action": "changeAngleF", "args": [1, 0, 90, 0]}], "integer >= 0"),
        ([{"step": 0, "action": "changeAngleF"}], "a list 'args'"),
        ([{"step": 0, "action": "m", "args": [], "expands_to": []}], "non-empty list"),
        (["changeAngleF(1,0,90,0)"], "a step is an object"),
        ([{"step": 0, "action": "changeAngle", "args": [1, 0, 90, 0]}], "not an action of"),
    ],
)
def test_validate_plan_reports_malformed_plans(plan: list[Any], reason: str) -> None:
    verdict = validate_plan(simple((0, 0), (90, 90)), plan)
    assert not verdict.ok and verdict.illegal is not None and reason in verdict.illegal.reason


# ---------------------------------------------------------------------------------------------
# optima against breadth-first search

FAST_SIZES = [(2, 2), (2, 3), (2, 4), (2, 6), (2, 12), (3, 2), (3, 3), (3, 4), (4, 2), (4, 3)]
SLOW_SIZES = [(3, 6, 3), (4, 4, 4), (4, 6, 1), (5, 3, 3)]


def check_extended_against_bfs(
    links: int, n: int, seed: str, partial_share: float, centres: int | None = None
) -> int:
    """Every full goal, and a share of the partial ones, for each centred joint or none.

    ``centres`` limits how many of the choices of centred joint (None first) are tried.
    """
    checked = 0
    g = 360 // n
    rng = random.Random(seed)
    for centre in (None, *range(1, links))[:centres]:
        initial = tuple(rng.randrange(n) * g for _ in range(links))
        distances = bfs_angle_distances(ext(initial, initial, n, centre), 200)
        assert len(distances) == n**links  # every shape is reachable
        for goal in partial_goals(links, tuple(range(0, 360, g))):
            if None in goal and rng.random() > partial_share:
                continue
            inst = ext(initial, goal, n, centre)
            best = bfs_for_goal(distances, goal)
            assert extended_optimum(inst) == best, inst
            assert extended_lower_bound(inst) <= best, inst
            checked += 1
    return checked


@pytest.mark.parametrize(("links", "n"), FAST_SIZES)
def test_extended_optimum_is_the_bfs_optimum(links: int, n: int) -> None:
    assert check_extended_against_bfs(links, n, f"fast:{links}:{n}", 0.5) >= links * n**links


@pytest.mark.slow
@pytest.mark.parametrize(("links", "n", "centres"), SLOW_SIZES)
def test_extended_optimum_is_the_bfs_optimum_on_larger_objects(
    links: int, n: int, centres: int
) -> None:
    checked = check_extended_against_bfs(links, n, f"slow:{links}:{n}", 0.1, centres)
    assert checked >= centres * n**links


@pytest.mark.parametrize(("links", "n"), [(2, 2), (2, 5), (3, 3), (3, 4), (4, 4), (3, 8), (5, 3)])
def test_simple_closed_form_is_the_bfs_optimum(links: int, n: int) -> None:
    g = 360 // n
    rng = random.Random(f"simple:{links}:{n}")
    initial = tuple(rng.randrange(n) * g for _ in range(links))
    distances = bfs_angle_distances(simple(initial, initial, n), 100)
    for goal in partial_goals(links, tuple(range(0, 360, g))):
        if links >= 4 and rng.random() > 0.3:
            continue
        assert simple_optimum(simple(initial, goal, n)) == bfs_for_goal(distances, goal)


def test_bfs_optimum_agrees_with_the_distances_and_its_depth_limit() -> None:
    inst = ext((0, 0, 0), (90, 180, 90), n=4, centre=2)
    best = extended_optimum(inst)
    assert bfs_optimum(inst, 30) == best
    assert bfs_optimum(inst, best - 1) is None
    assert bfs_optimum(ext((0, 0), (0, 0)), 3) == 0


def test_known_optima_by_hand() -> None:
    # one upper turn at the centred joint: take, rotate
    assert extended_optimum(ext((0, 0), (0, 90), centre=1)) == 2
    # the same without a centred joint needs a move first
    assert extended_optimum(ext((0, 0), (0, 90))) == 3
    # two joints: move, take, rotate, release, move, take, rotate
    assert extended_optimum(ext((0, 0, 0), (0, 90, 0))) == 7
    # link 1 alone: a lower turn at joint 1 (links 1..1)
    assert extended_optimum(ext((0, 0, 0), (90, 0, 0))) == 3
    # the whole chain: an upper and a lower turn at one joint
    assert extended_optimum(ext((0, 0, 0), (90, 90, 90))) == 4
    # simple model: relative angles 90,0,0 -> 0,90,0 need two rotations
    assert simple_optimum(simple((90, 90, 90), (0, 90, 90))) == 2


@settings(max_examples=60, deadline=None)
@given(instances())
def test_optimal_plans_are_valid_and_as_long_as_the_optimum(inst: Instance) -> None:
    plan = optimal_plan(inst)
    verdict = validate_plan(inst, plan)
    assert verdict.ok, verdict
    assert len(plan) == optimum(inst)


def test_lower_bound_is_below_the_optimum_on_the_generated_benchmark() -> None:
    insts = generate("extended", [4, 5, 6, 7, 8, 10, 11, 12], [4, 6, 8, 12], 10, seed=3)
    gaps = []
    for _path, inst in insts:
        assert isinstance(inst, ExtendedInstance)
        bound, best = extended_lower_bound(inst), extended_optimum(inst)
        assert 0 < bound <= best
        gaps.append(best - bound)
    assert sum(gaps) < len(gaps)  # close: less than one step on average


@settings(max_examples=100, deadline=None)
@given(instances(model="extended"))
def test_lower_bound_is_below_the_dp_with_partial_goals(inst: Instance) -> None:
    assert isinstance(inst, ExtendedInstance)
    assert extended_lower_bound(inst) <= extended_optimum(inst)


def test_lower_bound_entry_point(tmp_path: Path) -> None:
    inst = ext((0, 90, 180, 270), (90, 90, 0, 0), n=4, centre=1)
    path = tmp_path / "i.lp"
    path.write_text(write_instance(inst))
    assert lower_bound(path) == lower_bound(inst) == extended_lower_bound(inst)
    assert lower_bound(str(path), macro_length=3) == -(-extended_lower_bound(inst) // 3)
    easy = simple((0, 90), (90, 0))
    assert lower_bound(easy) == simple_optimum(easy) == 3  # relative angles 0,90 -> 90,270
    other = tmp_path / "blocks.lp"
    other.write_text("block(a). on(a,table,0).\n")
    assert lower_bound(other) is None
    assert lower_bound(tmp_path / "missing.lp") is None
    broken = tmp_path / "broken.lp"
    broken.write_text(write_instance(inst).replace("hasAngle(1,0,0).", ""))
    assert lower_bound(broken) is None
    with pytest.raises(ValueError):
        lower_bound(inst, macro_length=0)


# ---------------------------------------------------------------------------------------------
# the shipped encodings against the simulator

ACTIONS = {
    "standard": {"changeAngleF"},
    "saes": {"move_link_to_central", "take_links_to_move", "changeAngle", "release_links"},
}


def grounded(encoding: str, inst: Instance, horizon: int) -> clingo.Control:
    ctl = clingo.Control(["-c", f"timemax={horizon}", "--warn=none"])
    ctl.load(str(ENCODINGS / f"{encoding}.lp"))
    ctl.add("base", [], write_instance(inst))
    ctl.ground([("base", [])])
    return ctl


def plan_of(model: clingo.Model, encoding: str) -> list[dict[str, Any]]:
    steps = [
        {
            "step": sym.arguments[-1].number,
            "action": sym.name,
            "args": [a.number for a in sym.arguments[:-1]],
        }
        for sym in model.symbols(atoms=True)
        if sym.name in ACTIONS[encoding]
    ]
    return sorted(steps, key=lambda s: s["step"])


def clingo_plans(
    encoding: str, inst: Instance, horizon: int, limit: int = 1
) -> list[list[dict[str, Any]]]:
    ctl = grounded(encoding, inst, horizon)
    ctl.configuration.solve.models = limit
    plans: list[list[dict[str, Any]]] = []
    ctl.solve(on_model=lambda m: plans.append(plan_of(m, encoding)))
    return plans


def small_instances() -> list[tuple[str, Instance]]:
    chosen = [
        *generate("simple", [3, 4], [4, 6], 2, seed=11),
        *generate("extended", [2, 3], [2, 3, 4, 6], 2, seed=11),
        *generate("extended", [4], [3], 2, seed=11),
        ("wrap-up", ext((0, 330), (0, 0), n=12, centre=1)),
        ("wrap-down", ext((330, 0), (0, 0), n=12)),
        ("wrap-lower", ext((330, 330, 0), (0, 0, 0), n=12, centre=1)),
        ("simple-wrap", simple((330, 330), (0, 0), n=12)),
    ]
    return [(name, inst) for name, inst in chosen if optimum(inst) <= 8]


@pytest.mark.parametrize(("name", "inst"), small_instances(), ids=lambda x: str(x)[:20])
def test_encoding_plans_at_the_optimum_are_valid_and_none_is_shorter(
    name: str, inst: Instance
) -> None:
    encoding = "standard" if isinstance(inst, SimpleInstance) else "saes"
    best = optimum(inst)
    plans = clingo_plans(encoding, inst, best)
    assert plans, f"{encoding} finds no plan of the optimal length {best} for {name}"
    verdict = validate_plan(inst, plans[-1])
    assert verdict.ok, f"{encoding} plan for {name} is invalid: {verdict}"
    assert verdict.actions == best
    assert clingo_plans(encoding, inst, best - 1) == [], f"{encoding} beats the optimum"


@pytest.mark.parametrize(("name", "inst"), small_instances(), ids=lambda x: str(x)[:20])
def test_encodings_accept_the_constructed_optimal_plans(name: str, inst: Instance) -> None:
    encoding = "standard" if isinstance(inst, SimpleInstance) else "saes"
    plan = optimal_plan(inst)
    ctl = grounded(encoding, inst, len(plan))
    wanted = [
        clingo.Function(step["action"], [clingo.Number(a) for a in [*step["args"], step["step"]]])
        for step in plan
    ]
    assert all(ctl.symbolic_atoms[atom] is not None for atom in wanted), name
    assert ctl.solve(assumptions=[(atom, True) for atom in wanted]).satisfiable, name


@pytest.mark.parametrize(
    "inst",
    [ext((0, 90, 180), (90, 90, 0)), simple((0, 90, 180, 0), (90, 90, 0, 270))],
    ids=["saes", "standard"],
)
def test_every_optimal_plan_of_the_encodings_is_valid(inst: Instance) -> None:
    encoding = "standard" if isinstance(inst, SimpleInstance) else "saes"
    plans = clingo_plans(encoding, inst, optimum(inst), limit=0)
    assert len(plans) > 1
    for plan in plans:
        assert validate_plan(inst, plan).ok, plan
