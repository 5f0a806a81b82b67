"""ASP encodings exported to PDDL (macrogen export), plan files both ways, Fast Downward.

Oracles: the PDDL reader of macrogen.pddl (the exported domain reads back into the schemas it
came from), clingo (the exported task, translated back into ASP by macrogen.pddl.asp, has the
encoding's optimal plan lengths), the replay of plans on the encoding as written, and Fast
Downward's optimal search (when the optional extra is installed).
"""

from __future__ import annotations

import importlib.util
import json
import random
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from macrogen.cli import main
from macrogen.errors import InputError
from macrogen.model import ActionSchema, Effect, Var
from macrogen.parse import load_domain
from macrogen.pddl import load_pddl_domain, read_pddl_text
from macrogen.pddl.asp import domain_asp, problem_asp
from macrogen.pddl.export import export_encoding
from macrogen.plan import plan

ROOT = Path(__file__).parent.parent
DATA = Path(__file__).parent / "data" / "export"
GRIPPER = str(DATA / "gripper.lp")
BLOCKS = str(DATA / "blocks.lp")
STUDY_GRIPPER = str(Path(__file__).parent / "data" / "dialects" / "study_style" / "gripper.lp")
SAES = str(ROOT / "encodings" / "base" / "saes.lp")
STANDARD = str(ROOT / "encodings" / "base" / "standard.lp")
MAES = str(ROOT / "encodings" / "generated" / "maes.lp")

HAS_FD = importlib.util.find_spec("up_fast_downward") is not None
needs_fd = pytest.mark.skipif(not HAS_FD, reason="Fast Downward (the extra macrogen[fd]) absent")


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def generated(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """One small generated object of each articulated model (3 links, 4 angles)."""
    out = tmp_path_factory.mktemp("generated")
    found = {}
    for model in ("extended", "simple"):
        code = main(
            [
                *("generate", "--model", model, "--links", "3", "--angles", "4"),
                *("--per-class", "1", "--seed", "3", "--out", str(out / model)),
            ]
        )
        assert code == 0
        found[model] = str(next((out / model).rglob("*.lp")))
    return found


# ---------------------------------------------------------------------------------------------
# the domain reads back into the same schemas


def _local_wild(e: Effect, params: set[str]) -> str:
    """An effect as text, lower case, a variable of its own that nothing else reads as '_'
    (the export writes a wildcard as a forall variable)."""
    cond_vars = {v for c in e.condition for v in c.vars()}
    args = [
        "_" if isinstance(a, Var) and a.name not in params and a.name not in cond_vars else str(a)
        for a in e.atom.args
    ]
    atom = f"{e.atom.pred}({','.join(args)})" if args else e.atom.pred
    return " : ".join([atom, *(str(c) for c in e.condition)]).lower()


def _normal(s: ActionSchema) -> dict[str, object]:
    ps = set(s.params)
    return {
        "name": s.name.lower(),
        "params": tuple(p.lower() for p in s.params),
        "static": sorted(str(b).lower() for b in s.static),
        "pre": sorted(str(a).lower() for a in s.pre),
        "pre_neg": sorted(str(a).lower() for a in s.pre_neg),
        "add": sorted(_local_wild(e, ps) for e in s.add),
        "delete": sorted(_local_wild(e, ps) for e in s.delete),
        "conditional": sorted(_local_wild(e, ps) for e in s.conditional),
    }


@pytest.mark.parametrize("encoding", [GRIPPER, BLOCKS, STUDY_GRIPPER])
def test_domain_reads_back_into_the_same_schemas(encoding: str) -> None:
    original = load_domain([encoding])
    back = read_pddl_text(export_encoding([encoding]).domain_text, "exported.pddl").domain
    assert sorted(map(_normal, back.actions), key=str) == sorted(
        map(_normal, original.actions), key=str
    )


def test_arithmetic_becomes_a_static_relation(generated: dict[str, str]) -> None:
    x = export_encoding([STANDARD], [generated["simple"]])
    text = x.domain_text
    # the angle sum and J > J1: two relations (their product would be far larger)
    assert "(changeanglef_eff1 ?j ?j1)" in text
    assert "(changeanglef_eff2 ?v1 ?b ?a ?ai)" in text
    assert x.problem_text is not None
    # (90 + 90 - 0 + 360) \ 360 = 180, for every link beyond the rotated one
    assert "(changeanglef_eff2 n180 n90 n90 n0)" in x.problem_text
    assert "(changeanglef_eff2 n180 n90 n0 n90)" not in x.problem_text


# ---------------------------------------------------------------------------------------------
# the exported task has the encoding's optimal lengths (clingo on the PDDL translated back)


def _lengths(tmp: Path, encoding: str, instance: str) -> tuple[int | None, int | None]:
    x = export_encoding([encoding], [instance])
    assert x.problem_text is not None
    (tmp / "domain.pddl").write_text(x.domain_text)
    (tmp / "problem.pddl").write_text(x.problem_text)
    source = load_pddl_domain(str(tmp / "domain.pddl"))
    (tmp / "back.lp").write_text(domain_asp(source))
    (tmp / "facts.lp").write_text(problem_asp(source, str(tmp / "problem.pddl")))
    original = plan([encoding], [instance], knowledge=True, start_horizon=0)
    back = plan([str(tmp / "back.lp")], [str(tmp / "facts.lp")], start_horizon=0)
    assert original.optimal and back.optimal
    return original.length, back.length


@pytest.mark.parametrize(
    ("encoding", "instance", "length"),
    [
        (GRIPPER, str(DATA / "gripper-2.lp"), 5),
        (BLOCKS, str(DATA / "sussman.lp"), 6),
        (STUDY_GRIPPER, str(Path(STUDY_GRIPPER).with_name("two_balls.lp")), 5),
    ],
)
def test_round_trip_keeps_the_optimal_length(
    tmp_path: Path, encoding: str, instance: str, length: int
) -> None:
    assert _lengths(tmp_path, encoding, instance) == (length, length)


@pytest.mark.parametrize("model", ["extended", "simple"])
def test_round_trip_of_the_articulated_models(
    tmp_path: Path, generated: dict[str, str], model: str
) -> None:
    encoding = SAES if model == "extended" else STANDARD
    a, b = _lengths(tmp_path, encoding, generated[model])
    assert a == b and a is not None and a > 0


def _gripper_instance(balls: int, rooms: int, grippers: int, seed: int) -> str:
    rng = random.Random(seed)
    names = [f"r{i}" for i in range(rooms)]
    lines = ["#const timemax = 12.", "time(0..timemax)."]
    lines += [f"room({r})." for r in names] + [
        f"gripper(g{i}). free(g{i},0)." for i in range(grippers)
    ]
    lines.append(f"at_robby({rng.choice(names)},0).")
    for b in range(balls):
        lines += [
            f"ball(b{b}).",
            f"at(b{b},{rng.choice(names)},0).",
            f"goal_at(b{b},{rng.choice(names)}).",
        ]
    return "\n".join(lines) + "\n"


@settings(
    max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    balls=st.integers(1, 3),
    rooms=st.integers(2, 3),
    grippers=st.integers(1, 2),
    seed=st.integers(0, 1000),
)
def test_random_gripper_instances_keep_their_optimal_length(
    tmp_path: Path, balls: int, rooms: int, grippers: int, seed: int
) -> None:
    instance = tmp_path / f"g{balls}{rooms}{grippers}_{seed}.lp"
    instance.write_text(_gripper_instance(balls, rooms, grippers, seed))
    sub = tmp_path / instance.stem
    sub.mkdir(exist_ok=True)
    a, b = _lengths(sub, GRIPPER, str(instance))
    assert a == b


# ---------------------------------------------------------------------------------------------
# what has no PDDL form is refused at its place, and nothing is written

_PARALLEL = """\
{ a(X,T) } :- p(X), time(T), T < timemax, not f(X,T).
f(X,T+1) :- a(X,T).
f(X,T+1) :- f(X,T), time(T), T < timemax.
:- p(X), not f(X,timemax).
"""
_ONE = ":- time(T), #count{ X : a(X,T) } > 1.\n"
_COUNTER = """\
{ inc(T) } :- time(T), T < timemax.
c(M,T+1) :- inc(T), c(N,T), M = N+1.
c(N,T+1) :- c(N,T), time(T), T < timemax, not inc(T).
:- time(T), #count{ X : inc(T), X = 1 } > 1.
:- not c(3,timemax).
"""
_CASES = {
    "parallel": (_PARALLEL, "several actions share a step", "1:1"),
    "guard": (
        _PARALLEL.replace("T < timemax,", "T < timemax, T \\ 2 = 0,", 1) + _ONE,
        "the step condition 'T\\2 = 0' of a has no PDDL form",
        "1:1",
    ),
    "derived": (
        _PARALLEL + _ONE + "g(X,T) :- f(X,T), time(T).\n:- a(X,T), g(X,T).\n",
        "a predicate derived from the state",
        "6:1",
    ),
    "state constraint": (
        _PARALLEL + _ONE + ":- f(X,T), f(Y,T), X != Y.\n",
        "a constraint over the states",
        "6:1",
    ),
    "aggregate": (
        _PARALLEL.replace("not f(X,T).", "not f(X,T), #count{ Y : f(Y,T) } < 2.") + _ONE,
        "an aggregate or a conditional literal",
        "1:1",
    ),
    "disjunctive goal": (
        _PARALLEL.replace(":- p(X), not f(X,timemax).", ":- not f(1,timemax), not f(2,timemax).")
        + _ONE,
        "a PDDL goal is a conjunction of literals",
        "4:1",
    ),
    "minimize": (_PARALLEL + _ONE + "#minimize{ 1,X,T : a(X,T) }.\n", "has no PDDL form", "6:12"),
}


@pytest.mark.parametrize("case", sorted(_CASES))
def test_refused_by_name_with_its_place(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str
) -> None:
    text, message, place = _CASES[case]
    enc = tmp_path / "enc.lp"
    enc.write_text(text)
    inst = tmp_path / "inst.lp"
    inst.write_text("#const timemax = 3. time(0..timemax). p(1). p(2).\n")
    out = tmp_path / "out"
    code, stdout, err = run(capsys, "export", str(enc), str(inst), "--pddl", str(out))
    assert code == 2 and stdout == ""
    assert err.startswith(f"{enc}:{place}: ") and message in err and err.count("\n") == 1
    assert not out.exists() or not any(out.iterdir())


def test_a_value_outside_the_instance_is_refused_and_nothing_is_replaced(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    enc = tmp_path / "counter.lp"
    enc.write_text(_COUNTER)
    inst = tmp_path / "inst.lp"
    inst.write_text("#const timemax = 5. time(0..timemax). c(0,0).\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "domain.pddl").write_text("old\n")
    code, _, err = run(capsys, "export", str(enc), str(inst), "--pddl", str(out))
    assert code == 2
    assert err.startswith(f"{enc}:2:1: this effect computes the value 1, which is no value")
    assert (out / "domain.pddl").read_text() == "old\n"
    assert not (out / "problem.pddl").exists()
    # without an instance the domain alone is in the fragment
    assert run(capsys, "export", str(enc), "--pddl", str(out), "--quiet")[0] == 0
    assert "(:action inc" in (out / "domain.pddl").read_text()


def test_shipped_dialect_encodings_outside_the_fragment(capsys: pytest.CaptureFixture[str]) -> None:
    dialects = Path(__file__).parent / "data" / "dialects"
    with pytest.raises(InputError, match="derived from the state"):
        export_encoding([str(dialects / "incmode" / "hanoi.lp")])
    with pytest.raises(InputError, match="local constraint"):
        export_encoding([str(dialects / "reified" / "blocks.lp")])


def test_export_writes_domain_and_problem(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "pddl"
    code, stdout, err = run(
        capsys, "export", GRIPPER, str(DATA / "gripper-2.lp"), "--pddl", str(out)
    )
    assert (code, err) == (0, "")
    assert stdout == f"wrote {out / 'domain.pddl'}\nwrote {out / 'problem.pddl'}\n"
    problem = (out / "problem.pddl").read_text()
    assert "(:goal (and (at b1 b) (at b2 b)))" in problem
    assert "(at_robby a)" in problem and "(ball b1)" in problem
    code, _, err = run(capsys, "export", GRIPPER, "--pddl", GRIPPER)
    assert code == 2 and "names a directory" in err


# ---------------------------------------------------------------------------------------------
# plan files both ways


def test_plan_file_round_trip(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    inst = str(DATA / "gripper-2.lp")
    code, out, _ = run(capsys, "plan", GRIPPER, inst, "--json")
    assert code == 0
    (tmp_path / "plan.json").write_text(out)
    pddl_plan = tmp_path / "plan.pddl"
    code, out, err = run(
        capsys,
        "planfile",
        GRIPPER,
        inst,
        "--plan",
        str(tmp_path / "plan.json"),
        "--out",
        str(pddl_plan),
    )
    assert (code, err) == (0, "")
    lines = pddl_plan.read_text().splitlines()
    assert len(lines) == 6 and lines[-1] == "; cost = 5 (unit cost)"
    assert all(x.startswith(("(pick ", "(move ", "(drop ")) for x in lines[:-1])
    back = tmp_path / "back.json"
    code, _, err = run(
        capsys, "planfile", GRIPPER, inst, "--plan", str(pddl_plan), "--out", str(back)
    )
    assert (code, err) == (0, "")
    first = json.loads((tmp_path / "plan.json").read_text())["plan"]
    again = json.loads(back.read_text())["plan"]
    assert again == first


@pytest.mark.parametrize(
    ("plan", "message"),
    [
        ('{"plan": [null]}', "step 1 of the plan is not a step"),
        ('[{"step": 0}]', "step 1 of the plan is not a step"),
        ('[{"action": "pick", "args": [99999999999999999999]}]', "32-bit"),
        ('[{"action": "pick", "args": "b1"}]', "its args must be a list"),
        ('[{"action": "pick", "args": [true]}]', "its args must be a list"),
    ],
)
def test_a_malformed_json_step_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], plan: str, message: str
) -> None:
    """Found by a probe: a null step, a step without "action" and a number past clingo's
    range were a TypeError, a KeyError and an OverflowError with their tracebacks."""
    (tmp_path / "p.json").write_text(plan)
    out = tmp_path / "p.pddl"
    inst = str(DATA / "gripper-2.lp")
    code, _, err = run(
        capsys, "planfile", GRIPPER, inst, "--plan", str(tmp_path / "p.json"), "--out", str(out)
    )
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists()


def test_macro_plan_expanded_to_the_base_domain(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], generated: dict[str, str]
) -> None:
    inst = generated["extended"]
    code, out, _ = run(capsys, "plan", MAES, inst, "--json")
    assert code == 0
    (tmp_path / "p.json").write_text(out)
    steps = json.loads(out)["plan"]
    expanded = sum(len(s.get("expands_to", [None])) for s in steps)
    flat = tmp_path / "flat.plan"
    args = ["--plan", str(tmp_path / "p.json"), "--out", str(flat), "--expand"]
    assert run(capsys, "planfile", MAES, inst, *args)[0] == 0
    assert len(flat.read_text().splitlines()) == expanded + 1
    # the expansion is a plan of the base encoding: it replays there
    code, out, err = run(
        capsys, "planfile", SAES, inst, "--plan", str(flat), "--out", str(tmp_path / "b.json")
    )
    assert (code, err) == (0, "")
    assert json.loads((tmp_path / "b.json").read_text())["length"] == expanded


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("(fly a b)", "1:1: 'fly' is no action of the exported domain"),
        ("(move a)", "1:1: move takes 2 objects, the step gives 1"),
        ("(move a zz)", "1:1: 'zz' is no object of the exported problem"),
        ("  move a b", "1:3: expected a step '(action object ...)'"),
    ],
)
def test_pddl_plan_lines_refused_with_their_place(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], line: str, message: str
) -> None:
    f = tmp_path / "p.plan"
    f.write_text(f"; a comment\n{line}\n".replace("; a comment\n", ""))
    code, _, err = run(
        capsys,
        "planfile",
        GRIPPER,
        str(DATA / "gripper-2.lp"),
        "--plan",
        str(f),
        "--out",
        str(tmp_path / "o.json"),
    )
    assert code == 2 and err == f"{f}:{message}\n"
    assert not (tmp_path / "o.json").exists()


def test_a_pddl_plan_that_does_not_replay_is_a_plan_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "p.plan"
    f.write_text("(move a b)\n")  # legal, but it does not reach the goal
    code, _, err = run(
        capsys,
        "planfile",
        GRIPPER,
        str(DATA / "gripper-2.lp"),
        "--plan",
        str(f),
        "--out",
        str(tmp_path / "o.json"),
    )
    assert code == 5 and "does not replay on the encoding" in err
    assert not (tmp_path / "o.json").exists()


# ---------------------------------------------------------------------------------------------
# Fast Downward as a backend


@needs_fd
@pytest.mark.parametrize(
    ("encoding", "instance", "length"),
    [(GRIPPER, str(DATA / "gripper-2.lp"), 5), (BLOCKS, str(DATA / "sussman.lp"), 6)],
)
def test_fd_optimal_plans_replay_at_the_optimal_length(
    capsys: pytest.CaptureFixture[str], encoding: str, instance: str, length: int
) -> None:
    code, out, err = run(capsys, "plan", encoding, instance, "--backend", "fd", "--json")
    assert (code, err) == (0, "")
    result = json.loads(out)
    assert result["optimal"] and result["length"] == length
    assert result["stats"]["backend"] == "fd" and result["stats"]["fd_config"] == "hmax"


@needs_fd
@pytest.mark.parametrize("model", ["extended", "simple"])
def test_fd_on_generated_objects_matches_clingo(
    capsys: pytest.CaptureFixture[str], generated: dict[str, str], model: str
) -> None:
    encoding = SAES if model == "extended" else STANDARD
    inst = generated[model]
    clingo_plan = plan([encoding], [inst], knowledge=True, start_horizon=0)
    code, out, _ = run(capsys, "plan", encoding, inst, "--backend", "fd", "--json")
    assert code == 0
    assert json.loads(out)["length"] == clingo_plan.length
    code, out, _ = run(capsys, "plan", encoding, inst, "--backend", "fd", "--satisficing", "--json")
    result = json.loads(out)
    assert code == 0 and not result["optimal"] and result["length"] >= clingo_plan.length


@needs_fd
@pytest.mark.parametrize("model", ["extended", "simple"])
def test_pddl_of_the_articulated_models_round_trips_under_fd(
    generated: dict[str, str], model: str
) -> None:
    """PDDL -> schemas -> PDDL: the exported domain read into schemas and written again plans
    the exported problem at the same optimal length under Fast Downward as the export itself,
    and as clingo on the encoding."""
    from macrogen.pddl.fd import config, run_fd
    from macrogen.pddl.writer import schemas_domain_text

    encoding = SAES if model == "extended" else STANDARD
    x = export_encoding([encoding], [generated[model]])
    assert x.problem_text is not None
    source = read_pddl_text(x.domain_text, "exported.pddl")
    again = schemas_domain_text(source, source.domain.actions)
    assert read_pddl_text(again, "again.pddl").domain.actions == source.domain.actions
    lengths = []
    for domain in (x.domain_text, again):
        done = run_fd(domain, x.problem_text, config("hmax"), timeout=120)
        assert done.status == "solved" and done.plan is not None
        lengths.append(sum(1 for line in done.plan.splitlines() if line.startswith("(")))
    clingo_plan = plan([encoding], [generated[model]], knowledge=True, start_horizon=0)
    assert lengths == [clingo_plan.length] * 2


@needs_fd
def test_fd_macro_plan_expands_and_replays(
    capsys: pytest.CaptureFixture[str], generated: dict[str, str]
) -> None:
    inst = generated["extended"]
    clingo_plan = plan([MAES], [inst], start_horizon=0)
    code, out, _ = run(capsys, "plan", MAES, inst, "--backend", "fd", "--json")
    result = json.loads(out)
    assert code == 0 and result["length"] == clingo_plan.length
    assert result["stats"]["expansion_replayed"] is True


@needs_fd
def test_fd_configuration_refusals(
    capsys: pytest.CaptureFixture[str], generated: dict[str, str]
) -> None:
    inst = generated["extended"]
    code, _, err = run(capsys, "plan", SAES, inst, "--backend", "fd", "--fd-config", "lmcut")
    assert code == 2 and "does not support conditional effects" in err
    code, _, err = run(capsys, "plan", SAES, inst, "--backend", "fd", "--fd-config", "astar")
    assert code == 2 and "unknown Fast Downward configuration 'astar'" in err


def test_fd_options_refused_without_fd(capsys: pytest.CaptureFixture[str]) -> None:
    inst = str(DATA / "gripper-2.lp")
    code, _, err = run(capsys, "plan", GRIPPER, inst, "--fd-config", "blind")
    assert code == 2 and "--fd-config is for --backend fd" in err
    code, _, err = run(capsys, "plan", GRIPPER, inst, "--backend", "fd", "--threads", "2")
    assert code == 2 and "--threads is an option of the clingo planner" in err


def test_fd_missing_says_how_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    from macrogen.pddl import fd

    monkeypatch.setattr(fd.importlib.util, "find_spec", lambda _name: None)
    with pytest.raises(InputError, match=r"pip install 'macrogen\[fd\]'"):
        fd.fd_driver()


def test_a_local_constraint_on_one_literal_is_a_precondition(tmp_path: Path) -> None:
    enc = tmp_path / "enc.lp"
    enc.write_text(_PARALLEL + _ONE + ":- a(X,T), X = 2.\n:- a(X,T), not q(X).\n")
    text = export_encoding([str(enc)]).domain_text
    assert "(not (= ?x n2))" in text and "(q ?x)" in text
    enc.write_text(_PARALLEL + _ONE + ":- a(X,T), f(Y,T), Y != X.\n")
    with pytest.raises(InputError, match="the local constraint"):
        export_encoding([str(enc)])


# ---------------------------------------------------------------------------------------------
# parameters of the export's own

LINE = str(DATA / "line.lp")
LINE_4 = str(DATA / "line-4.lp")


def test_a_precondition_variable_is_a_parameter_of_the_exports_own() -> None:
    """``right``'s ``Y`` (the cell it leaves) is no parameter of the encoding: PDDL has no
    other variables in a precondition, so the export adds it (and reads back)."""
    x = export_encoding([LINE], [LINE_4])
    right = next(a for a in x.actions if a.name == "right")
    assert right.arity == 1 and len(right.params) == 2
    assert "(at ?v1) (right_pre1 ?x ?v1)" in x.domain_text
    read_pddl_text(x.domain_text, "domain.pddl")  # a PDDL domain the reader accepts


def test_a_plan_gets_the_values_of_the_exports_own_parameters(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, "plan", LINE, LINE_4, "--json")
    assert code == 0 and json.loads(out)["length"] == 2
    (tmp_path / "p.json").write_text(out)
    target = tmp_path / "p.plan"
    args = ["--plan", str(tmp_path / "p.json"), "--out", str(target)]
    code, _, err = run(capsys, "planfile", LINE, LINE_4, *args)
    assert (code, err) == (0, "")
    # the cells it leaves, by hand: hop from 1 to 3, right from 3 to 4
    assert target.read_text().splitlines()[:2] == ["(hop n3 n1)", "(right n4 n3)"]
    back = tmp_path / "back.json"
    code, _, err = run(capsys, "planfile", LINE, LINE_4, "--plan", str(target), "--out", str(back))
    assert (code, err) == (0, "")
    assert json.loads(back.read_text())["plan"] == json.loads(out)["plan"]
    if HAS_FD:  # Fast Downward's optimal plan of the exported task is this plan
        from macrogen.pddl.fd import config, run_fd

        x = export_encoding([LINE], [LINE_4])
        assert x.problem_text is not None
        fd = run_fd(x.domain_text, x.problem_text, config("hmax"), timeout=60)
        assert fd.plan == target.read_text()
