"""macrogen suggest: candidates from plans and from structure, ranking, output, bad input.

The plans under tests/data/suggest/plans are the planner's (saes.lp with the symmetry breaking
and the bound, start horizon auto) on the generated instances next to them;
``test_plan_fixtures_are_the_planners`` solves one again and compares.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from macrogen.cli import main
from macrogen.compose import compose
from macrogen.domains import lower_bound
from macrogen.errors import InputError
from macrogen.model import Var
from macrogen.parse import load_domain
from macrogen.plan import plan
from macrogen.spec import parse_spec, read_spec
from macrogen.suggest import (
    PlanTrace,
    Suggestions,
    action_symmetries,
    argument_types,
    evaluate,
    read_plans,
    render_spec,
    solve_plans,
    static_matches,
    suggest,
)
from macrogen.suggest.candidates import Candidate, temp_spec
from macrogen.suggest.iterated import iterated_text
from macrogen.suggest.runs import run_spans

ROOT = Path(__file__).resolve().parent.parent
SAES = str(ROOT / "encodings/base/saes.lp")
SYMMETRY = str(ROOT / "encodings/base/saes_symmetry.lp")
BOUND = str(ROOT / "encodings/base/saes_bound.lp")
PAPER = str(ROOT / "encodings/macros/paper.macros")
DATA = ROOT / "tests/data/suggest"
PLANS = DATA / "plans"
INSTANCES = DATA / "instances" / "4_4"
CORPUS = ROOT / "tests/data/corpus"
GRIPPER = str(CORPUS / "gripper_exceptions.lp")
LIFT = str(CORPUS / "lift_aggregate.lp")
BLOCKS = str(CORPUS / "blocks_strongneg.lp")


def cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["suggest", *args])
    out, err = capsys.readouterr()
    return code, out, err


def shape(steps: object) -> tuple[tuple[str, tuple[int, ...]], ...]:
    """Steps with their variables numbered by first occurrence: the argument sharing."""
    ids: dict[str, int] = {}
    out = []
    for s in steps:  # type: ignore[attr-defined]
        args = []
        for a in s.args:
            assert isinstance(a, Var)
            args.append(ids.setdefault(a.name, len(ids)))
        out.append((s.action, tuple(args)))
    return tuple(out)


def spec_shape(text: str) -> tuple[tuple[str, tuple[int, ...]], ...]:
    (spec,) = parse_spec(text)
    return shape(spec.steps)


@pytest.fixture(scope="module")
def saes():
    return load_domain([SAES])


@pytest.fixture(scope="module")
def saes_plans(saes) -> list[PlanTrace]:
    plans, notes = read_plans([PLANS], saes)
    assert not notes
    return plans


@pytest.fixture(scope="module")
def saes_result(saes, saes_plans) -> Suggestions:
    return suggest(saes, saes_plans, top=None, ground_on=INSTANCES / "instance_03.lp")


# ---------------------------------------------------------------------------------------------
# the must-shows


def test_published_macros_rank_among_the_top_ten(saes, saes_result: Suggestions) -> None:
    published = {shape(compose(saes, spec).macro.steps): spec.name for spec in read_spec(PAPER)}
    ranks = {}
    for i, s in enumerate(saes_result.suggestions, start=1):
        name = published.get(spec_shape(s.spec))
        if name is not None:
            ranks[name] = i
            # named by its steps, not by the study
            assert s.name == "_".join(s.steps)
    assert set(ranks) == set(published.values()), ranks
    assert max(ranks.values()) <= 10, ranks


def test_plan_fixtures_are_the_planners(saes, tmp_path: Path) -> None:
    instance = INSTANCES / "instance_02.lp"
    plans, notes = solve_plans(
        [SAES, SYMMETRY, BOUND], [instance], timeout=60, save_dir=tmp_path, lower_bound=lower_bound
    )
    assert not notes
    stored = json.loads((PLANS / "4_4" / "instance_02.json").read_text())
    again = json.loads((tmp_path / "instance_02.json").read_text())
    assert again["plan"] == stored["plan"]
    assert plans[0].steps == tuple((s["action"], tuple(s["args"])) for s in stored["plan"])


def test_gripper_structure_suggests_pick_go_drop() -> None:
    domain = load_domain([GRIPPER])
    result = suggest(domain, None, ground_on=CORPUS / "gripper_instance.lp")
    top = result.suggestions[0]
    assert top.steps == ("pick", "go", "drop")
    # the ball and the hand picked are dropped, in the room gone to
    assert spec_shape(top.spec) == (("pick", (0, 1, 2)), ("go", (1, 3)), ("drop", (0, 3, 2)))
    reasons = {" ; ".join(d.steps): d.reason for d in result.dropped}
    assert "drop undoes pick" in reasons["pick ; drop"]


def test_gripper_plans_suggest_pick_go_drop(capsys, tmp_path: Path) -> None:
    out = tmp_path / "gripper.macros"
    code, _, _ = cli(
        capsys, GRIPPER, "--instances", str(DATA / "gripper"), "--top", "3", "--out", str(out)
    )
    assert code == 0
    specs = read_spec(str(out))
    assert shape(specs[0].steps) == (("pick", (0, 1, 2)), ("go", (1, 3)), ("drop", (0, 3, 2)))
    # the macros pay: the composed encoding plans in fewer steps
    encoding = tmp_path / "gripper_macros.lp"
    assert main(["compose", GRIPPER, str(out), "--out", str(encoding), "--quiet"]) == 0
    instance = DATA / "gripper" / "three_rooms.lp"
    with_macros = plan([str(encoding)], [str(instance)])
    without = plan([GRIPPER], [str(instance)])
    assert with_macros.solved and without.solved
    assert with_macros.length is not None and without.length is not None
    assert with_macros.length < without.length
    assert len(with_macros.expanded) == without.length


def test_lift_plans_suggest_the_corpus_macros() -> None:
    domain = load_domain([LIFT])
    plans, _ = solve_plans([LIFT], [DATA / "lift"], timeout=60)
    result = suggest(domain, plans, top=3, ground_on=DATA / "lift" / "three.lp")
    steps = {s.steps for s in result.suggestions}
    assert {("board", "up"), ("up", "leave")} <= steps


# ---------------------------------------------------------------------------------------------
# every suggestion composes


@pytest.mark.parametrize(
    ("encoding", "source"),
    [
        (SAES, ["--plans", str(PLANS), "--ground-on", str(INSTANCES / "instance_01.lp")]),
        (SAES, ["--ground-on", str(INSTANCES / "instance_01.lp")]),
        (GRIPPER, ["--ground-on", str(CORPUS / "gripper_instance.lp")]),
        (GRIPPER, ["--instances", str(DATA / "gripper"), "--max-length", "4"]),
        (LIFT, ["--ground-on", str(CORPUS / "lift_instance.lp")]),
        (BLOCKS, ["--instances", str(DATA / "blocks")]),
    ],
    ids=["saes-plans", "saes-structure", "gripper", "gripper-plans", "lift", "blocks-plans"],
)
def test_every_suggestion_composes(capsys, tmp_path: Path, encoding: str, source: list[str]):
    spec = tmp_path / "top.macros"
    code, _, _ = cli(capsys, encoding, *source, "--top", "25", "--out", str(spec))
    assert code == 0
    n = len(read_spec(str(spec)))
    assert n > 0
    out = tmp_path / "top.lp"
    assert main(["compose", encoding, str(spec), "--out", str(out)]) == 0
    assert f"wrote {out}: {n} macro" in capsys.readouterr().out


# ---------------------------------------------------------------------------------------------
# output


def test_json_output(capsys) -> None:
    code, out, _ = cli(
        capsys,
        SAES,
        "--plans",
        str(PLANS),
        "--json",
        "--top",
        "5",
        "--ground-on",
        str(INSTANCES / "instance_01.lp"),
    )
    assert code == 0
    data = json.loads(out)
    assert isinstance(data, list) and len(data) == 5
    for item in data:
        assert {"steps", "spec", "score", "why"} <= set(item)
        assert isinstance(item["score"], int | float) and isinstance(item["why"], str)
        (spec,) = parse_spec(item["spec"])
        assert [s.action for s in spec.steps] == item["steps"]
        assert item["arity"] == len(spec.params or ())
        assert f"arity {item['arity']}" in item["why"]
    scores = [item["score"] for item in data]
    assert scores == sorted(scores, reverse=True)


def test_instances_are_solved_and_saved(capsys, tmp_path: Path) -> None:
    instances = tmp_path / "instances" / "4_4"
    instances.mkdir(parents=True)
    for name in ("instance_01.lp", "instance_04.lp"):
        shutil.copy(INSTANCES / name, instances / name)
    saved = tmp_path / "plans"
    code, out, _ = cli(
        capsys,
        SAES,
        "--instances",
        str(tmp_path / "instances"),
        "--add",
        SYMMETRY,
        "--add",
        BOUND,
        "--save-plans",
        str(saved),
        "--top",
        "4",
    )
    assert code == 0
    assert "from 2 plans" in out
    assert len(parse_spec(out)) == 4
    for name in ("instance_01", "instance_04"):
        mine = json.loads((saved / "4_4" / f"{name}.json").read_text())
        stored = json.loads((PLANS / "4_4" / f"{name}.json").read_text())
        assert mine["plan"] == stored["plan"]


def test_render_spec_says_why(saes_result: Suggestions) -> None:
    text = render_spec(saes_result)
    specs = parse_spec(text)
    assert [s.name for s in specs] == [s.name for s in saes_result.suggestions]
    assert "% 1. score" in text and "occurrences in" in text
    assert f"from 6 plans ({saes_result.steps} steps)" in text


def test_together_ranks_a_set(saes, saes_plans) -> None:
    result = suggest(
        saes, saes_plans, top=None, rank="together", ground_on=INSTANCES / "instance_03.lp"
    )
    gains = [s.gain for s in result.suggestions]
    assert all(g is not None and g > 0 for g in gains)
    assert result.rewritten is not None
    assert sum(g for g in gains if g is not None) == result.steps - result.rewritten
    assert any("on top of the suggestions ranked above" in d.reason for d in result.dropped)


def test_evaluate_scores_a_spec(capsys, saes_result: Suggestions) -> None:
    code, out, _ = cli(
        capsys,
        SAES,
        "--plans",
        str(PLANS),
        "--evaluate",
        PAPER,
        "--json",
        "--ground-on",
        str(INSTANCES / "instance_03.lp"),
    )
    assert code == 0
    data = json.loads(out)
    names = ["linkToCentralTake", "changeAngle_release", "take_changeAngle_release"]
    assert [item["name"] for item in data] == names
    # scored as the same macros are when suggested
    suggested = {spec_shape(s.spec): s for s in saes_result.suggestions}
    for item in data:
        mine = suggested[spec_shape(item["spec"])]
        assert (item["score"], item["occurrences"], item["ground"]) == (
            mine.score,
            mine.occurrences,
            mine.ground,
        )
    code, _, err = cli(capsys, SAES, "--evaluate", PAPER)
    assert code == 2 and "--evaluate scores macros on plans" in err


# ---------------------------------------------------------------------------------------------
# how candidates are read


def test_argument_types_and_symmetries(saes) -> None:
    types = argument_types(saes)
    take = saes.action("take_links_to_move")
    change = saes.action("changeAngle")
    release = saes.action("release_links")
    link, joint, gripper = (types[("take_links_to_move", i)] for i in (0, 2, 3))
    assert len({link, joint, gripper}) == 3
    assert types[("take_links_to_move", 1)] == link
    angle = types[("changeAngle", 3)]
    assert angle not in {link, joint, gripper} and types[("changeAngle", 4)] == angle
    swap = (1, 0, 2, 4, 3)
    assert action_symmetries(release, types) == ((0, 1, 2, 3, 4), swap)
    assert action_symmetries(take, types) == ((0, 1, 2, 3, 4), swap)
    assert action_symmetries(change, types) == (tuple(range(7)),)


POOLED = """#const timemax=3.
time(0..timemax).
obj(a;b). place(p;q). pair(a). pair(p).
{ put(O,P,T) } :- obj(O), place(P), time(T), T < timemax.
{ go(P,T) } :- place(P), time(T), T < timemax.
at(O,P,T+1) :- put(O,P,T).
at(O,P,T+1) :- at(O,P,T), not moved(O,T), time(T), T < timemax.
moved(O,T) :- put(O,_,T).
here(P,T+1) :- go(P,T).
here(P,T+1) :- here(P,T), not left(T), time(T), T < timemax.
left(T) :- go(_,T).
:- put(O,P,T), not here(P,T).
"""


@pytest.mark.parametrize(
    ("extra", "joined"),
    [
        ("", False),
        # a pooled rule, which the Domain keeps as text: one variable at obj/1 and place/1
        ("near(X,Y) :- obj(X), place(Y), pair((X;Y)).\n", True),
        # a constraint across two steps, also kept as text: O at obj/1 and at at/3
        (":- at(O,P,T1), at(O,Q,T2), T1 < T2, P != Q, obj(O), place(O).\n", True),
    ],
)
def test_argument_types_come_from_the_parsed_domain(
    tmp_path: Path, extra: str, joined: bool
) -> None:
    path = tmp_path / "pool.lp"
    path.write_text(POOLED + extra)
    domain = load_domain([str(path)])
    path.unlink()  # the types are the Domain's: the file is not read again
    types = argument_types(domain)
    assert types[("put", 1)] == types[("go", 0)]  # P at place/1 in both choice rules
    assert (types[("put", 0)] == types[("put", 1)]) is joined


def test_orientation_and_types_in_patterns(saes) -> None:
    # the rotation of the upper link, then the release naming the lower link first, is the
    # same pattern as changeAngle ; release_links of one order; link 1 is not joint 1
    lower = (("changeAngle", (1, 2, 1, 90, 0, 0, 1)), ("release_links", (1, 2, 1, 0, 1)))
    upper = (("changeAngle", (4, 3, 3, 180, 270, 1, 0)), ("release_links", (3, 4, 3, 0, 1)))
    plans = [PlanTrace("a", lower), PlanTrace("b", upper)]
    result = suggest(saes, plans)
    (s,) = result.suggestions
    assert s.occurrences == 2 and s.plans == 2
    assert spec_shape(s.spec) == (
        ("changeAngle", (0, 1, 2, 3, 4, 5, 6)),
        ("release_links", (0, 1, 2, 5, 6)),
    )
    assert s.spec.startswith("macro changeAngle_release_links(L1,L2,J,A1,A2,G1,G2) =")
    # one plan alone: its link 1, joint 1 and gripper 1 are still three objects
    (alone,) = suggest(saes, plans[:1], min_count=1).suggestions
    assert spec_shape(alone.spec) == spec_shape(s.spec)


def test_static_matches(saes) -> None:
    instance = INSTANCES / "instance_01.lp"  # 4 links, 4 angles
    sizes = static_matches(saes, saes.actions, instance)
    # 3 joints x 2 orders of the links (x 2 of the grippers) x 8 pairs of next angles
    assert sizes == {
        "move_link_to_central": 12,
        "take_links_to_move": 12,
        "changeAngle": 96,
        "release_links": 12,
    }


def test_static_matches_of_unrelated_parameters_multiply(saes) -> None:
    # two sessions at joints that nothing relates: counted per group of related parameters,
    # the product is the count of one rule over all of them (clingo, grounded here)
    import clingo

    instance = INSTANCES / "instance_01.lp"
    (spec,) = parse_spec(
        "macro m = take_links_to_move ; changeAngle ; release_links ; move_link_to_central ; "
        "take_links_to_move(L3,L4,J3,G3,G4)."
    )
    schema = compose(saes, spec).macro.schema
    (size,) = static_matches(saes, [schema], instance).values()
    ctl = clingo.Control(["-c", "timemax=1", "--warn=none"])
    ctl.load(SAES)
    ctl.load(str(instance))
    statics = ", ".join(str(s) for s in schema.static)
    ctl.add("base", [], f"joint_count({','.join(schema.params)}) :- {statics}.")
    ctl.ground([("base", [])])
    joint = sum(1 for _ in ctl.symbolic_atoms.by_signature("joint_count", len(schema.params)))
    assert size == joint > 0


def test_min_count_and_max_arity(saes, saes_plans) -> None:
    none = suggest(saes, saes_plans, min_count=1000)
    assert not none.suggestions
    assert all("fewer than --min-count 1000" in d.reason for d in none.dropped)
    small = suggest(saes, saes_plans, max_arity=5, top=None)
    assert small.suggestions and all(s.arity <= 5 for s in small.suggestions)
    assert any("above --max-arity 5" in d.reason for d in small.dropped)


def test_structure_drops_what_never_applies() -> None:
    domain = load_domain([LIFT])
    result = suggest(domain, None, top=None, ground_on=CORPUS / "lift_instance.lp")
    reasons = {" ; ".join(d.steps): d.reason for d in result.dropped}
    assert "grounds to nothing" in reasons["up ; up ; up"]  # four floors up, of three
    assert "can never apply" in reasons["board ; leave ; leave"]


def test_plan_formats(saes, tmp_path: Path) -> None:
    stored = json.loads((PLANS / "4_4" / "instance_01.json").read_text())
    expected = tuple((s["action"], tuple(s["args"])) for s in stored["plan"])
    (tmp_path / "list.json").write_text(json.dumps(stored["plan"]))
    (tmp_path / "many.json").write_text(json.dumps([stored, {"status": "timeout", "plan": []}]))
    (tmp_path / "lines.jsonl").write_text(json.dumps(stored) + "\n\n" + json.dumps(stored) + "\n")
    # a macro step counts as its expansion
    macro = {
        "step": 0,
        "action": "take_changeAngle_release",
        "args": [],
        "expands_to": [{"action": a, "args": list(args)} for a, args in expected[:3]],
    }
    rest = [
        {"step": i + 1, "action": a, "args": list(args)} for i, (a, args) in enumerate(expected[3:])
    ]
    (tmp_path / "macro.json").write_text(json.dumps({"status": "solved", "plan": [macro, *rest]}))
    plans, notes = read_plans([tmp_path], saes)
    assert [p.steps for p in plans] == [expected] * 5
    assert notes == [f"{tmp_path / 'many.json'}[1]: skipped, its status is timeout"]


# ---------------------------------------------------------------------------------------------
# bad input


def bad_plan(tmp_path: Path, text: str) -> str:
    (tmp_path / "p.json").write_text(text)
    return str(tmp_path / "p.json")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('[{"action": "fly", "args": []}]', "p.json: step 1: unknown action 'fly'"),
        (
            '[{"action": "release_link", "args": [1,2,1,0,1]}]',
            "step 1: unknown action 'release_link' (did you mean 'release_links'?)",
        ),
        (
            '[{"action": "release_links", "args": [1, 2]}]',
            "step 1: release_links takes 5 arguments (L1,L2,J,G1,G2), not 2",
        ),
        ('[{"action": "release_links", "args": [1, [2]]}]', "not a list of numbers and strings"),
        ('{"plan": [\n  {"action": }]}', "p.json:2:14: not JSON: Expecting value"),
        ('{"steps": []}', 'p.json: expected a plan: a list of steps {"step", "action", "args"}'),
        ('{"status": "timeout", "plan": []}', "no solved plan in the plan files"),
    ],
)
def test_bad_plans(capsys, tmp_path: Path, text: str, message: str) -> None:
    code, out, err = cli(capsys, SAES, "--plans", bad_plan(tmp_path, text))
    assert code == 2 and not out
    assert message in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_bad_arguments(capsys, tmp_path: Path) -> None:
    code, _, err = cli(capsys, SAES, "--plans", str(tmp_path / "nope"))
    assert code == 2 and f"{tmp_path / 'nope'}: no such file or directory" in err
    code, _, err = cli(capsys, SAES, "--plans", str(tmp_path))
    assert code == 2 and "no plan files (*.json, *.jsonl) in this directory" in err
    code, _, err = cli(capsys, SAES, "--instances", str(tmp_path))
    assert code == 2 and "no instance files (*.lp, *.asp) in this directory" in err
    with pytest.raises(SystemExit) as exit_:
        main(["suggest", SAES, "--plans", str(PLANS), "--max-length", "1"])
    assert exit_.value.code == 2
    assert "--max-length: expected an integer from 2 to 16" in capsys.readouterr().err
    binary = tmp_path / "binary.lp"
    binary.write_bytes(bytes(range(256)) * 8)
    code, _, err = cli(capsys, SAES, "--ground-on", str(binary))
    assert code == 2 and err.startswith(f"{binary}: not a text file")
    code, _, err = cli(capsys, SAES, "--plans", str(PLANS), "--ground-on", "no.lp")
    assert code == 2 and "no.lp: no such instance file (--ground-on)" in err
    code, _, err = cli(capsys, str(tmp_path / "none.lp"))
    assert code == 2 and "none.lp: no such encoding" in err
    with pytest.raises(SystemExit) as exit_:
        main(["suggest", SAES, "--max-length", "three"])
    assert exit_.value.code == 2
    with pytest.raises(SystemExit) as exit_:
        main(["suggest", SAES, "--plans", str(PLANS), "--instances", str(INSTANCES)])
    assert exit_.value.code == 2
    assert "not allowed with argument" in capsys.readouterr().err


def test_bad_values_in_the_api(saes, saes_plans) -> None:
    with pytest.raises(InputError, match="no plans to learn from"):
        suggest(saes, [])
    with pytest.raises(InputError, match="unknown ranking"):
        suggest(saes, saes_plans, rank="best")
    with pytest.raises(InputError, match="--top must be at least 1"):
        suggest(saes, saes_plans, top=0)


# ---------------------------------------------------------------------------------------------
# iterated macros: runs of one action (suggest --iterated)

LINE = DATA / "line"


@pytest.fixture(scope="module")
def line_plans() -> list[PlanTrace]:
    plans, notes = solve_plans(
        [str(LINE / "line.lp")], [LINE / f"{n}.lp" for n in "abc"], timeout=60
    )
    assert not notes and len(plans) == 3
    return plans


def _deliveries(plans: list[PlanTrace], drives: int) -> int:
    """load ; drive x ``drives`` ; unload of one package along one way, counted by hand."""
    n = 0
    for p in plans:
        steps = p.steps
        for i, (a, args) in enumerate(steps):
            window = steps[i : i + drives + 2]
            if a != "load" or len(window) < drives + 2:
                continue
            cells = [args[1]] + [s[1][1] for s in window[1:-1]]
            chained = all(s[0] == "drive" for s in window[1:-1]) and all(
                s[1][0] == c for s, c in zip(window[1:-1], cells, strict=False)
            )
            last = window[-1]
            if chained and last[0] == "unload" and last[1] == (args[0], cells[-1]):
                n += 1
    return n


def test_iterated_suggests_a_whole_delivery(line_plans: list[PlanTrace]) -> None:
    domain = load_domain([str(LINE / "line.lp")])
    result = suggest(domain, line_plans, iterated=True, top=None)
    best = result.suggestions[0]
    assert best.spec == "macro load_drive_x3_unload = load ; drive^3 ; unload."
    assert best.steps == ("load", "drive", "drive", "drive", "unload")
    assert best.occurrences == _deliveries(line_plans, 3) == 5
    # the power form is the macro that was counted: scored on its own, the same occurrences
    for s in result.suggestions:
        if "^" in s.spec:
            (spec,) = parse_spec(s.spec)
            again = evaluate(domain, line_plans, [spec]).suggestions
            assert [x.occurrences for x in again] == [s.occurrences], s.spec
    assert "of up to 3 runs of one action each" in render_spec(result)


def test_without_iterated_no_power_and_no_long_window(line_plans: list[PlanTrace]) -> None:
    domain = load_domain([str(LINE / "line.lp")])
    result = suggest(domain, line_plans, top=None)
    assert all("^" not in s.spec and len(s.steps) <= 3 for s in result.suggestions)
    # a run within K steps is written out with its arguments without --iterated
    assert any(s.steps == ("drive", "drive", "drive") for s in result.suggestions)


@pytest.mark.parametrize(
    ("text", "power"),
    [
        ("macro m(C1,C2,C3) = drive(C1,C2) ; drive(C2,C3).", "macro n = drive^2."),
        # there and back: drive^2 infers a drive on from where the first ended, another macro
        ("macro m(C1,C2) = drive(C1,C2) ; drive(C2,C1).", None),
        ("macro m(C1,C2,C3,C4) = drive(C1,C2) ; drive(C3,C4).", None),
        ("macro m(P,C,C2) = load(P,C) ; drive(C,C2).", None),  # no run
    ],
)
def test_power_form_only_for_the_same_macro(text: str, power: str | None) -> None:
    domain = load_domain([str(LINE / "line.lp")])
    spec = temp_spec(text)
    comp = compose(domain, spec)
    c = Candidate(tuple(s.action for s in comp.macro.steps), spec, text, comp=comp)
    assert iterated_text(domain, c, "n") == power


def test_iterated_needs_plans(capsys) -> None:
    code, _, err = cli(capsys, SAES, "--iterated")
    assert code == 2 and "--iterated mines the runs of plans" in err
    code, _, err = cli(capsys, SAES, "--plans", str(PLANS), "--iterated", "--evaluate", PAPER)
    assert code == 2 and "--iterated suggests macros" in err


def test_run_spans() -> None:
    actions = ["m", "t", "c", "c", "c", "r", "m"]
    # spans of whole runs: 1..2 runs and longer than 2 steps
    assert sorted(run_spans(actions, 2)) == [(1, 4), (2, 3), (2, 4)]
    assert list(run_spans(["a"] * 20, 3)) == []  # longer than MAX_STEPS
