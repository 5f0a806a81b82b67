"""The conventions people write encodings in (macrogen.parse.dialects): each read unchanged,
composed, written back in its own convention, planned and checked.

Every style has an encoding of the tests' own in tests/data/dialects/ (none is a published
file): clingo's incremental mode (Towers of Hanoi), the published study's conventions (a
gripper), and the study's own files read from ../shared/study/ when they are there. The
oracles are clingo on the encoding as written (every plan is replayed there by the planner
itself) and the known optima of the puzzles."""

from __future__ import annotations

import re
from pathlib import Path

import clingo
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from macrogen.asp import parse_program
from macrogen.check import check
from macrogen.cli import main
from macrogen.domains import lower_bound
from macrogen.errors import ClassificationError, CompositionError, InputError, SpecError
from macrogen.model import (
    BinOp,
    Expansion,
    Fn,
    Num,
    Role,
    Step,
    Sym,
    Term,
    Var,
    simplify,
    term_vars,
)
from macrogen.parse import load_domain, read_domain_text
from macrogen.pipeline import compile_macros
from macrogen.plan import load_program, plan
from macrogen.plan.program import internal_text
from macrogen.plan.result import action_text
from macrogen.walk import subst_term

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "dialects"
HANOI = str(DATA / "incmode" / "hanoi.lp")
HANOI3 = str(DATA / "incmode" / "hanoi3.lp")
GRIPPER = str(DATA / "study_style" / "gripper.lp")
BALLS = str(DATA / "study_style" / "two_balls.lp")
STUDY = ROOT.parent / "shared" / "study"
needs_study = pytest.mark.skipif(not STUDY.is_dir(), reason="../shared/study is not there")


def _schemas(path: str) -> dict[str, tuple[list[str], list[str], list[str], list[str]]]:
    d = load_domain(path)
    return {
        a.name: (
            sorted(map(str, a.pre)),
            sorted(map(str, a.pre_neg)),
            sorted(str(e.atom) for e in (*a.add, *a.conditional)),
            sorted(str(e.atom) for e in a.delete),
        )
        for a in d.actions
    }


# ---------------------------------------------------------------------------------------------
# clingo's incremental mode: #include <incmode>, base/step(t)/check(t), query(t) undeclared,
# the move at t reading t-1, preconditions as constraints, a bound on the moves of a step


def test_incmode_hanoi_reads_into_one_action() -> None:
    domain = load_domain(HANOI)
    assert str(domain.convention) == "incmode, shift"
    (move,) = domain.actions
    assert _schemas(HANOI)["move"] == ([], ["on(D,P)"], ["on(D,P)"], ["on(D,_)"])
    # the constraints that are not one literal stay the action's local constraints
    assert len(move.constraints) == 2


@pytest.mark.parametrize("mode", ["incremental", "restart"])
def test_incmode_hanoi_plans_its_optimum(mode: str) -> None:
    """The planner declares query(t) as incmode does: the optimum 2^3 - 1, never 0 steps."""
    result = plan(HANOI, HANOI3, mode=mode, timeout=120)
    assert result.solved and result.optimal and result.length == 7


def test_incmode_macro_encoding_comes_back_in_parts_and_plans(tmp_path: Path) -> None:
    spec = tmp_path / "two.macros"
    spec.write_text("macro two(D1,P1,D2,P2) = move(D1,P1) ; move(D2,P2).\n")
    text = compile_macros(HANOI, str(spec)).text()
    assert "#include <incmode>." in text and "#program step(t).\n{ two(D1,P1,D2,P2,t) }" in text
    out = tmp_path / "hanoi_two.lp"
    out.write_text(text)
    result = plan(str(out), HANOI3, timeout=120)
    # four macro steps, seven moves: the planner replayed both on the encoding as written
    assert result.solved and result.length == 4 and len(result.expanded) == 7
    assert result.stats["expansion_replayed"] is True
    report = check(HANOI, str(out), [HANOI3], depth=2)
    assert report.exit_status in (0, 4), report.status


def test_incmode_wrong_macro_is_a_counterexample(tmp_path: Path) -> None:
    spec = tmp_path / "two.macros"
    spec.write_text("macro two(D1,P1,D2,P2) = move(D1,P1) ; move(D2,P2).\n")
    text = compile_macros(HANOI, str(spec)).text()
    # drop the macro's own precondition: it may now put a disk where it already lies
    wrong = text.replace(", not on(D1,P1,t-1).", ".", 1)
    assert wrong != text
    out = tmp_path / "wrong.lp"
    out.write_text(wrong)
    report = check(HANOI, str(out), [HANOI3], depth=2)
    assert report.exit_status == 1


def test_incmode_internal_form_has_the_same_plans() -> None:
    """Round trip: the internal one-shot form and clingo's incmode agree plan for plan."""
    program = load_program(HANOI, [HANOI3])
    internal, _ = internal_text(program.parsed)
    for h in (3, 7):
        ctl = clingo.Control(["0", "--warn=none", "-c", f"horizon={h}"])
        ctl.add("base", [], internal + "#show move/3.")
        ctl.ground([("base", [])])
        mine = set()
        with ctl.solve(yield_=True) as handle:
            for m in handle:
                # internal step T is the user's step T+1
                mine.add(
                    frozenset(
                        (str(s.arguments[0]), str(s.arguments[1]), s.arguments[2].number + 1)
                        for s in m.symbols(shown=True)
                    )
                )
        theirs = set()
        ctl = clingo.Control(["0", "--warn=none"])
        ctl.load(HANOI)
        ctl.load(HANOI3)
        ctl.add("check", ["t"], "#external query(t).")
        parts = [("base", []), *[("step", [clingo.Number(k)]) for k in range(1, h + 1)]]
        parts += [("check", [clingo.Number(k)]) for k in range(h + 1)]
        ctl.ground(parts)
        ctl.assign_external(clingo.Function("query", [clingo.Number(h)]), True)
        with ctl.solve(yield_=True) as handle:
            for m in handle:
                theirs.add(
                    frozenset(
                        (str(s.arguments[0]), str(s.arguments[1]), s.arguments[2].number)
                        for s in m.symbols(shown=True)
                        if s.name == "move"
                    )
                )
        assert mine == theirs, h
        assert (h == 7) == bool(mine)


# ---------------------------------------------------------------------------------------------
# the published study's conventions: an effect at the action's own step, the goal at
# timemax+1, registries with the step inside the term, exactly one action per step


def test_study_style_reads_the_same_step_effect_as_the_next_steps() -> None:
    domain = load_domain(GRIPPER)
    assert set(domain.convention.names) == {"timearg", "horizon", "samestep"}
    drop = domain.action("drop")
    assert drop is not None and "free(G)" in [str(e.atom) for e in drop.add]


def test_study_style_plans_and_its_macros_count_once(tmp_path: Path) -> None:
    result = plan(GRIPPER, BALLS, timeout=60)
    assert result.solved and result.optimal and result.length == 5
    spec = tmp_path / "pp.macros"
    spec.write_text("macro pick_move(B,R,G,R2) = pick(B,R,G) ; move(R,R2).\n")
    text = compile_macros(GRIPPER, str(spec)).text()
    # one registry atom per macro step, in the study's own spelling
    assert "action(T,pick_move(B,R,G,R2,T)) :- pick_move(B,R,G,R2,T)." in text
    out = tmp_path / "gripper_pm.lp"
    out.write_text(text)
    macro = plan(str(out), BALLS, timeout=60)
    assert macro.solved and macro.length == 4 and len(macro.expanded) == 5
    assert check(GRIPPER, str(out), [BALLS], depth=2).exit_status in (0, 4)


def test_a_same_step_effect_that_a_state_constraint_sees_is_refused() -> None:
    text = (
        "{ a(X,T) } :- p(X), f(X,T), time(T), T < timemax+1.\n"
        "g(X,T) :- a(X,T), T < timemax+1.\n"
        "g(X,T+1) :- g(X,T), T < timemax+1.\n"
        "f(X,T+1) :- f(X,T), not a(X,T), T < timemax+1.\n"
        ":- g(X,T), f(X,T).\n"
        ":- time(T), #count{ X : a(X,T) } > 1.\n"
        ":- goal(X), not g(X,timemax+1).\n"
    )
    with pytest.raises(ClassificationError, match="at the step of a instead of the next one"):
        read_domain_text(text, "same.lp")


def test_include_is_read_relative_to_the_including_file(tmp_path: Path) -> None:
    sub = tmp_path / "parts"
    sub.mkdir()
    (sub / "frame.lp").write_text("f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n")
    (tmp_path / "enc.lp").write_text(
        '{ a(X,T) } :- p(X), f(X,T), time(T), T < timemax.\n#include "parts/frame.lp".\n'
    )
    domain = load_domain(str(tmp_path / "enc.lp"))
    assert [str(e.atom) for e in domain.actions[0].delete] == ["f(X)"]
    parsed = parse_program([str(tmp_path / "enc.lp")])
    assert parsed.files[-1].endswith("frame.lp")


_INCLUDED_RULES = """#const k = 3.
item(1..k).
{ a(X,T) } :- item(X), not on(X,T), time(T), T < timemax.
on(X,T+1) :- a(X,T), time(T), T < timemax.
on(X,T+1) :- on(X,T), time(T), T < timemax.
:- a(X,T), a(Y,T), X != Y.
"""


def test_an_encoding_that_only_includes_its_rules_plans_composes_and_checks(
    tmp_path: Path,
) -> None:
    """`#include "parts/rules.lp".` alone, the included file with a #const of its own: plan
    refused it ("holds no rules"), and the macro encoding wrote the included rules out and
    kept the include, so clingo read the #const twice (an error)."""
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "rules.lp").write_text(_INCLUDED_RULES)
    enc = tmp_path / "enc.lp"
    enc.write_text('#include "parts/rules.lp".\n')
    inst = tmp_path / "inst.lp"
    inst.write_text("#const timemax = 5.\ntime(0..timemax).\n:- item(X), not on(X,timemax).\n")
    result = plan(str(enc), str(inst))
    assert result.solved and result.optimal and result.length == 3  # one item a step
    (tmp_path / "two.macros").write_text("macro two(X,Y) = a(X) ; a(Y).\n")
    out = tmp_path / "maes.lp"
    out.write_text(compile_macros(str(enc), str(tmp_path / "two.macros")).text())
    macro_plan = plan(str(out), str(inst))
    assert macro_plan.solved and macro_plan.length == 2  # two items, then one
    assert macro_plan.stats["expansion_replayed"] is True
    assert check(str(enc), str(out), [str(inst)]).exit_status in (0, 4)


_STEPS_BELOW_N = """#const n = 4.
step(0..n-1).
location(B) :- block(B).
location(table).
{ move(B,L,T) } :- block(B), location(L), B != L, step(T), clear(B,T), on(B,L0,T), L0 != L.
on(B,L,T+1) :- move(B,L,T).
moved(B,T) :- move(B,_,T).
on(B,L,T+1) :- on(B,L,T), step(T), not moved(B,T).
clear(L,T) :- location(L), L != table, step(T), not covered(L,T).
clear(table,T) :- step(T).
covered(L,T) :- on(_,L,T).
:- step(T), #count{ B,L : move(B,L,T) } > 1.
:- goal_on(B,L), not on(B,L,n).
"""

_SUSSMAN = (
    "block(a). block(b). block(c).\non(a,table,0). on(c,a,0). on(b,table,0).\n"
    "goal_on(a,b). goal_on(b,c). goal_on(c,table).\n"
)


def test_steps_written_as_facts_up_to_the_constant_minus_one(tmp_path: Path) -> None:
    """`step(0..n-1).` with the goal at `n`: the steps end at the constant (it was refused:
    "cannot read the time steps 0..n-1")."""
    enc = tmp_path / "blocks.lp"
    enc.write_text(_STEPS_BELOW_N)
    inst = tmp_path / "sussman.lp"
    inst.write_text(_SUSSMAN)
    assert load_domain(str(enc)).horizon == "n"
    result = plan(str(enc), str(inst))
    assert result.solved and result.optimal and result.length == 3  # the Sussman anomaly
    (tmp_path / "two.macros").write_text("macro two(B1,L1,B2,L2) = move(B1,L1) ; move(B2,L2).\n")
    out = tmp_path / "two.lp"
    out.write_text(compile_macros(str(enc), str(tmp_path / "two.macros")).text())
    macro_plan = plan(str(out), str(inst))
    # two macro steps: a macro and a move, or two macros (optimal in steps, not in moves)
    assert macro_plan.solved and macro_plan.length == 2 and len(macro_plan.expanded) in (3, 4)
    assert macro_plan.stats["expansion_replayed"] is True


def test_a_missing_include_is_one_located_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "enc.lp").write_text('p(1).\n#include "nowhere.lp".\n')
    assert main(["parse", str(tmp_path / "enc.lp")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{tmp_path / 'enc.lp'}:2:1: cannot read the included" in err


@pytest.mark.parametrize(
    ("before", "refused"),
    [
        ("p(1)", True),  # the period forgotten: the included text would continue p(1)
        ('p("a.")', True),  # a period inside a string ends nothing
        ("p(1). % a comment.", False),
        ("p(1). %* a block\ncomment *%", False),
        ('#include "inc.lp".', False),
        ("", False),
    ],
)
def test_an_include_after_an_open_statement_is_refused_at_the_include(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], before: str, refused: bool
) -> None:
    """Found by a probe: with the period before `#include` missing, clingo's error came at
    the end of the file (`unexpected EOF`), far from the cause."""
    (tmp_path / "inc.lp").write_text("q(2).\n")
    (tmp_path / "enc.lp").write_text(f'{before}\n#include "inc.lp".\n')
    code = main(["parse", str(tmp_path / "enc.lp")])
    err = capsys.readouterr().err
    where = before.count("\n") + 2
    expected = f"{tmp_path / 'enc.lp'}:{where}:1: syntax error, unexpected #include: the "
    assert (expected in err and err.count("\n") == 1 and code == 2) is refused, err


def test_minimize_and_heuristic_pass_through(tmp_path: Path) -> None:
    enc = tmp_path / "opt.lp"
    enc.write_text(
        Path(GRIPPER).read_text()
        + "#minimize{ 1,T : move(R1,R2,T) }.\n#heuristic pick(B,R,G,T). [1,sign]\n"
    )
    spec = tmp_path / "pp.macros"
    spec.write_text("macro pick_move(B,R,G,R2) = pick(B,R,G) ; move(R,R2).\n")
    text = compile_macros(str(enc), str(spec)).text()
    assert "#minimize{ 1,T : move(R1,R2,T) }." in text
    out = tmp_path / "m.lp"
    out.write_text(text)
    assert check(str(enc), str(out), [BALLS], depth=1).exit_status in (0, 4)
    roles = {s.role for s in load_domain(str(enc)).statements}
    assert Role.PASSING in roles  # they choose among answer sets: no part of the dynamics


def test_an_unknown_dialect_is_refused() -> None:
    with pytest.raises(InputError, match="unknown dialect 'plasp'"):
        load_program(GRIPPER, [BALLS], dialects=["plasp"])


# ---------------------------------------------------------------------------------------------
# the study's own files, read unchanged from ../shared/study/


@needs_study
def test_the_studys_four_encodings_parse_unchanged() -> None:
    enc = STUDY / "encodings"
    saes = _schemas(str(enc / "saes_encoding_only_single.asp"))
    assert sorted(saes) == [
        "changeAngle",
        "move_link_to_central",
        "release_links",
        "take_links_to_move",
    ]
    assert saes["release_links"][2] == [
        "free(G1)",
        "free(G2)",
    ] or sorted(saes["release_links"][2]) == ["free(G1)", "free(G2)"]
    assert saes["take_links_to_move"][3] == ["free(G1)", "free(G2)"]
    assert saes["move_link_to_central"] == (
        ["free(G2)"],
        ["in_centre(J1)", "in_hand(L1)"],
        ["in_centre(J1)"],
        ["in_centre(_)"],
    )
    maes = _schemas(str(enc / "maes_encoding_only_macros.asp"))
    assert sorted(maes) == [
        "changeAngle_release",
        "grasp_changeAngle_release",
        "linkToCentral_Grasp",
    ]
    # the hand-written macro tests one joint and centres another
    assert maes["linkToCentral_Grasp"][1] == ["in_centre(J1)"]
    assert "in_centre(J2)" in maes["linkToCentral_Grasp"][2]
    for name in ("standard_encoding_clingo.asp", "standard_encoding_bckwrd_frwrd.asp"):
        standard = load_domain(str(enc / name))
        assert {a.name for a in standard.actions} <= {"changeAngleF", "changeAngleD"}
        assert all("T > 0" in map(str, a.time_guard) for a in standard.actions)


@needs_study
def test_the_studys_saes_plans_its_instances_at_the_optimum(tmp_path: Path) -> None:
    from macrogen.domains.articulated import extended_optimum, read_instance

    enc = str(STUDY / "encodings" / "saes_encoding_only_single.asp")
    inst = str(STUDY / "instances" / "extended" / "4_4" / "p_4_4-n1.asp")
    # from the model's lower bound: admissible for the study's encoding too, whose rotation
    # check forbids 360-g -> 0, so that its optimum may exceed the model's, never undercut it
    result = plan(enc, inst, start_horizon="auto", lower_bound=lower_bound, timeout=240)
    assert result.solved and result.optimal
    assert result.length >= extended_optimum(read_instance(inst))


@needs_study
def test_the_published_macros_compose_over_the_studys_saes_and_plan(tmp_path: Path) -> None:
    enc = str(STUDY / "encodings" / "saes_encoding_only_single.asp")
    inst = str(STUDY / "instances" / "extended" / "4_4" / "p_4_4-n1.asp")
    text = compile_macros(enc, str(ROOT / "encodings" / "macros" / "paper.macros")).text()
    out = tmp_path / "maes.lp"
    out.write_text(text)
    # from horizon 6 (the macro plan has 7 steps): the study's SAES is one-shot only, so
    # each horizon below is solved afresh, and what is tested is that the macros fire
    result = plan(str(out), inst, timeout=240, start_horizon=6)
    assert result.solved and any(s.expands_to for s in result.steps)
    assert result.stats["expansion_replayed"] is True
    report = check(enc, str(out), [inst], depth=1, plan_level=False)
    assert report.exit_status in (0, 4)


@needs_study
def test_the_studys_hand_written_maes_is_not_its_sequences(tmp_path: Path) -> None:
    enc = STUDY / "encodings"
    spec = Path(__file__).parent / "data" / "dialects" / "study.macros"
    report = check(
        str(enc / "saes_encoding_only_single.asp"),
        str(enc / "maes_encoding_only_macros.asp"),
        [str(STUDY / "instances" / "extended" / "4_4")],
        spec=str(spec),
        depth=1,
        plan_level=False,
    )
    assert report.exit_status == 1
    grasp = [c for c in report.counterexamples if c.macro == "linkToCentral_Grasp"]
    assert grasp and any("in_centre(3) holds" in (c.parted or "") for c in grasp)


@needs_study
def test_check_on_the_command_line_takes_the_studys_spec_with_its_unused_joint(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """`compose` refuses a parameter that no step uses; `check` compares it over all of its
    values, so the command's own look at the spec must not refuse it."""
    enc = STUDY / "encodings"
    spec = Path(__file__).parent / "data" / "dialects" / "study.macros"
    words = [
        "check",
        str(enc / "saes_encoding_only_single.asp"),
        str(enc / "maes_encoding_only_macros.asp"),
        "--instances",
        str(STUDY / "instances" / "extended" / "4_4" / "p_4_4-n1.asp"),
        "--spec",
        str(spec),
        "--depth",
        "1",
        "--no-plan-level",
    ]
    assert main(words) == 1
    out = capsys.readouterr().out
    assert "NOT EQUIVALENT" in out and "linkToCentral_Grasp(3,4,chk__any,3," in out


# ---------------------------------------------------------------------------------------------
# reified fluents and actions (holds(on(X,Y),T), occurs(move(X,Y),T)), the action at t
# reading t-1, one generic choice over action/1, deletes through del/2


REIFIED = str(DATA / "reified" / "blocks.lp")
THREE = str(DATA / "reified" / "three.lp")


def test_reified_actions_read_as_one_action_whose_cases_are_its_terms() -> None:
    domain = load_domain(REIFIED)
    (occurs,) = domain.actions
    assert str(domain.convention) == "shift"
    # the fluent is the inner term: the delete is of holds(on(X,Z)), never of every holds(_)
    assert [str(e.atom) for e in occurs.delete] == ["holds(on(X,Z))"]
    assert [str(e.atom) for e in occurs.add] == ["holds(on(X,Y))"]
    assert "A = move(X,Y)" in map(str, occurs.add[0].condition)


def test_reified_plans_and_a_macro_of_two_moves_checks(tmp_path: Path) -> None:
    result = plan(REIFIED, THREE, timeout=60)
    assert result.solved and result.optimal and result.length == 2
    spec = tmp_path / "two.macros"
    spec.write_text("macro two(A1,A2) = occurs(A1) ; occurs(A2).\n")
    out = tmp_path / "two.lp"
    out.write_text(compile_macros(REIFIED, str(spec)).text())
    macro = plan(str(out), THREE, timeout=60)
    assert macro.solved and macro.length == 1 and len(macro.expanded) == 2
    assert check(REIFIED, str(out), [THREE], depth=2).exit_status in (0, 4)


def test_a_meta_encoding_deletes_every_value_of_a_modified_variable() -> None:
    """plasp's meta-encoding style: `modified(V,T) :- caused(V,X,T)` stops holds(V,_) for
    every value, not only the caused one (the variable X of caused/3 is its own)."""
    text = (
        "#const horizon=3.\ntime(0..horizon).\n"
        "1 { occurs(A,T) : action(A) } 1 :- time(T), T > 0.\n"
        ":- occurs(A,T), precondition(A,V,X), not holds(V,X,T-1).\n"
        "caused(V,X,T) :- occurs(A,T), postcondition(A,V,X).\n"
        "modified(V,T) :- caused(V,X,T).\n"
        "holds(V,X,T) :- caused(V,X,T).\n"
        "holds(V,X,T) :- holds(V,X,T-1), not modified(V,T), time(T).\n"
    )
    (occurs,) = read_domain_text(text, "meta.lp").actions
    assert [str(e.atom) for e in occurs.delete] == ["holds(V,_)"]


def test_a_macro_over_reified_actions_names_its_cases_by_their_terms(tmp_path: Path) -> None:
    """`occurs(move(X,Y))` in a spec binds the generic action to its case `move`: the macro
    takes the blocks as parameters, plans in one step, expands to the two moves, and is
    equivalent to its sequence; with one of its preconditions dropped, it is not."""
    spec = tmp_path / "tower.macros"
    spec.write_text("macro tower(X,Y,Z) = occurs(move(X,Y)) ; occurs(move(Z,X)).\n")
    out = tmp_path / "tower.lp"
    text = compile_macros(REIFIED, str(spec)).text()
    out.write_text(text)
    result = plan(str(out), THREE, timeout=60)
    assert result.solved and result.length == 1
    (step,) = result.steps
    assert (step.action, step.args) == ("tower", ("b", "c", "a"))
    assert step.expands_to == (("occurs", ("move(b,c)",)), ("occurs", ("move(a,b)",)))
    assert check(REIFIED, str(out), [THREE], depth=2).exit_status in (0, 4)
    # the second move's "nothing on the block moved" dropped: the macro may move a covered
    # block (the first move's is implied by the second's: moving X leaves what is on X)
    rule = next(
        ln
        for ln in text.splitlines()
        if ln.startswith(":- tower(") and "tower__holds_2(X,Y,Z,on(Z_s2,X_s2),T)" in ln
    )
    wrong = tmp_path / "wrong.lp"
    wrong.write_text(text.replace(rule + "\n", ""))
    assert check(REIFIED, str(wrong), [THREE], depth=2).exit_status == 1


@pytest.mark.parametrize("case", ["mov(X,Y)", "move(X,Y,Y)"])
def test_a_case_the_action_does_not_name_is_refused_at_its_step(tmp_path: Path, case: str) -> None:
    """A misspelt case (or one of another arity) would make a macro whose static
    `action(mov(X,Y))` never holds: it would never apply, and nothing would say so."""
    spec = tmp_path / "typo.macros"
    spec.write_text(f"macro t(X,Y,Z) = occurs(move(Z,X)) ;\n  occurs({case}).\n")
    with pytest.raises(SpecError, match=r"step 2 \(occurs\) names the case .*cases: move/2") as e:
        compile_macros(REIFIED, str(spec))
    assert e.value.location is not None and e.value.location.line == 2


# ---------------------------------------------------------------------------------------------
# inertia both ways (Lifschitz's style): -holds carried over as holds is, read as one way


_TWO_WAY = """#const n = 4.
time(0..n).
fluent(on(B,L)) :- block(B), location(L), B != L.
location(B) :- block(B).
location(table).
{ occurs(move(B,L),T) } :- block(B), location(L), B != L, time(T), T < n.
:- occurs(move(B,L),T), holds(on(B2,B),T).
:- occurs(move(B,L),T), holds(on(B2,L),T), L != table.
holds(on(B,L),T+1) :- occurs(move(B,L),T).
-holds(on(B,L0),T+1) :- occurs(move(B,L),T), holds(on(B,L0),T), L0 != L.
holds(F,T+1) :- holds(F,T), not -holds(F,T+1), time(T), T < n.
-holds(F,T+1) :- -holds(F,T), not holds(F,T+1), time(T), T < n.
-holds(F,0) :- fluent(F), not holds(F,0).
:- time(T), #count{ A : occurs(A,T) } > 1.
:- goal(F), not holds(F,n).
"""
_TWO_WAY_FRAME = "-holds(F,T+1) :- -holds(F,T), not holds(F,T+1), time(T), T < n.\n"
_SUSSMAN_HOLDS = (
    "block(a). block(b). block(c).\n"
    "holds(on(a,table),0). holds(on(c,a),0). holds(on(b,table),0).\n"
    "goal(on(a,b)). goal(on(b,c)). goal(on(c,table)).\n"
)


def _least_horizon_by_clingo(files: list[Path], most: int) -> int | None:
    """The oracle: the least ``n`` at which clingo finds an answer set of the files."""
    text = "".join(f.read_text() for f in files)
    for h in range(most + 1):
        ctl = clingo.Control(["--warn=none", "-c", f"n={h}"])
        ctl.add("base", [], text)
        ctl.ground([("base", [])])
        if ctl.solve().satisfiable:
            return h
    return None


def test_inertia_both_ways_reads_plans_composes_and_is_proved(tmp_path: Path) -> None:
    """The frame rule of -holds is idle beside the deletes (macrogen.parse.negation): kept as
    written, the rest read as the one-way program (it was refused: "derives holds/2 at T+1
    without an action")."""
    enc, inst = tmp_path / "two_way.lp", tmp_path / "sussman.lp"
    enc.write_text(_TWO_WAY)
    inst.write_text(_SUSSMAN_HOLDS)
    domain = load_domain(str(enc))
    assert [a.name for a in domain.actions] == ["occurs"]
    (idle,) = [st for st in domain.statements if st.text == _TWO_WAY_FRAME.strip()]
    assert idle.role == Role.UNUSED
    result = plan(str(enc), str(inst))
    assert result.solved and result.optimal
    assert result.length == _least_horizon_by_clingo([enc, inst], 6) == 3
    (tmp_path / "two.macros").write_text(
        "macro two(X,Y,Z,W) = occurs(move(X,Y)) ; occurs(move(Z,W)).\n"
    )
    out = tmp_path / "two.lp"
    out.write_text(compile_macros(str(enc), str(tmp_path / "two.macros")).text())
    assert _TWO_WAY_FRAME in out.read_text()  # the user's rule, as written
    macro_plan = plan(str(out), str(inst))
    assert macro_plan.solved and macro_plan.length == 2 and len(macro_plan.expanded) == 3
    assert macro_plan.stats["expansion_replayed"] is True
    assert check(str(enc), str(out), [str(inst)], depth=2).exit_status == 0


_TWO_WAY_SHIFT = """#const n = 4.
step(1..n).
fluent(on(B,L)) :- block(B), location(L), B != L.
location(B) :- block(B).
location(table).
{ occurs(move(B,L),T) } :- block(B), location(L), B != L, step(T).
:- occurs(move(B,L),T), holds(on(B2,B),T-1).
:- occurs(move(B,L),T), holds(on(B2,L),T-1), L != table.
holds(on(B,L),T) :- occurs(move(B,L),T).
-holds(on(B,L0),T) :- occurs(move(B,L),T), holds(on(B,L0),T-1), L0 != L.
holds(F,T) :- holds(F,T-1), not -holds(F,T), step(T).
-holds(F,T) :- -holds(F,T-1), not holds(F,T), step(T).
-holds(F,0) :- fluent(F), not holds(F,0).
:- step(T), #count{ A : occurs(A,T) } > 1.
:- goal(F), not holds(F,n).
"""


def _towers(blocks: list[str], cuts: list[bool]) -> list[tuple[str, str]]:
    """``on`` pairs of the blocks stacked in this order, a new tower where ``cuts`` says."""
    out, below = [], "table"
    for b, cut in zip(blocks, cuts, strict=True):
        out.append((b, "table" if cut else below))
        below = b
    return out


@settings(max_examples=8, deadline=None)
@given(
    start=st.permutations(["a", "b", "c", "d"]),
    goal=st.permutations(["a", "b", "c", "d"]),
    start_cuts=st.lists(st.booleans(), min_size=4, max_size=4),
    goal_cuts=st.lists(st.booleans(), min_size=4, max_size=4),
)
def test_inertia_both_ways_plans_at_clingos_optimum(
    start: list[str], goal: list[str], start_cuts: list[bool], goal_cuts: list[bool]
) -> None:
    """Random towers of four blocks: the optimum read through the idle frame of -holds is
    the least horizon clingo finds on the encoding as written."""
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        enc, inst = Path(d) / "two_way.lp", Path(d) / "towers.lp"
        enc.write_text(_TWO_WAY.replace("#const n = 4.", "#const n = 8."))
        facts = ["block(a). block(b). block(c). block(d)."]
        facts += [f"holds(on({b},{u}),0)." for b, u in _towers(start, [True, *start_cuts[1:]])]
        facts += [f"goal(on({b},{u}))." for b, u in _towers(goal, [True, *goal_cuts[1:]])]
        inst.write_text("\n".join(facts) + "\n")
        result = plan(str(enc), str(inst))
        assert result.solved and result.optimal
        assert result.length == _least_horizon_by_clingo([enc, inst], 8)


def test_inertia_both_ways_with_the_action_at_t_reading_t_minus_1(tmp_path: Path) -> None:
    """The same in the shift convention (`step(1..n)`): the multi-shot form's first step
    reads `-holds(F,-1)`, which clingo names in parentheses; it was taken for a static
    predicate "/1" defined nowhere, and the instance refused."""
    enc, inst = tmp_path / "shift.lp", tmp_path / "sussman.lp"
    text = _TWO_WAY_SHIFT
    enc.write_text(text)
    inst.write_text(_SUSSMAN_HOLDS)
    assert str(load_domain(str(enc)).convention) == "shift"
    result = plan(str(enc), str(inst))
    assert result.solved and result.optimal
    assert result.length == _least_horizon_by_clingo([enc, inst], 6) == 3


@pytest.mark.parametrize(
    ("change", "cause"),
    [
        # -holds read as a state of its own: a goal that a block is not somewhere
        (":- goal(F), not holds(F,n).\n", r"the rule at two_way.lp:16:1 reads -holds"),
        # the frame of -holds that does not stop where holds comes back
        (_TWO_WAY_FRAME, r"it does not stop where holds\(..\) holds at the next step"),
    ],
)
def test_inertia_both_ways_that_is_not_idle_is_refused_with_its_cause(
    change: str, cause: str
) -> None:
    if change == _TWO_WAY_FRAME:
        text = _TWO_WAY.replace(change, "-holds(F,T+1) :- -holds(F,T), time(T), T < n.\n")
    else:
        text = _TWO_WAY + ":- away(F), not -holds(F,n).\n"
    with pytest.raises(ClassificationError, match=r"frame rule of -holds/2 \(inertia both") as e:
        read_domain_text(text, "two_way.lp")
    assert e.value.location is not None and e.value.location.line == 12
    assert re.search(cause, e.value.message)


def test_a_spec_step_may_bind_a_parameter_to_a_function_term() -> None:
    from macrogen.spec import parse_spec

    (m,) = parse_spec('macro t(X,Y) = occurs(move(X,f(Y,1))) ; occurs(stack("s",_)).')
    assert str(m) == 'macro t(X,Y) = occurs(move(X,f(Y,1))) ; occurs(stack("s",_)).'


# ---------------------------------------------------------------------------------------------
# every problem of a file at once


TWO_PROBLEMS = """\
#const timemax = 3.
time(0..timemax).
{ a(X,T) } :- item(X), time(T), T < timemax.
{ b(X,T) } :- item(X), time(T), T < timemax.
p(X,T+1) :- a(X,T).
q(X,T+1) :- a(X,T), b(X,T).
p(X,T+1) :- p(X,T), not a(X,T), time(T), T < timemax.
r(X,T+1) :- b(X,T), a(Y,T).
"""


def test_the_reader_reports_every_problem_of_a_file_at_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "two.lp"
    path.write_text(TWO_PROBLEMS)
    with pytest.raises(ClassificationError) as err:
        load_domain(str(path))
    problems = getattr(err.value, "problems", ())
    assert [(p.location.line if p.location else 0) for p in problems] == [6, 8]
    assert "(and 1 more problem)" in err.value.message
    assert main(["parse", str(path)]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert [ln.split(": ")[0] for ln in lines] == [f"{path}:6:1", f"{path}:8:1"]
    assert all("reads several actions at once" in ln for ln in lines)


# ---------------------------------------------------------------------------------------------
# several agents in one step (asprilo's style): a macro is one agent's sequence, alone in its
# step, its intermediate states under the encoding's state constraints


ROBOTS = str(DATA / "agents" / "robots.lp")
SWAP = str(DATA / "agents" / "swap.lp")
TWO_MOVES = "macro two(R,A,B,C,D) = move(R,A,B) ; move(R,C,D).\n"


def test_a_bound_per_agent_is_not_one_action_per_step() -> None:
    assert not load_domain(ROBOTS).one_action_per_step
    assert load_domain(GRIPPER).one_action_per_step
    assert load_domain(REIFIED).one_action_per_step
    assert load_domain(HANOI).one_action_per_step


def _robots_macro(tmp_path: Path) -> tuple[Path, str]:
    spec = tmp_path / "two.macros"
    spec.write_text(TWO_MOVES)
    out = tmp_path / "two.lp"
    text = compile_macros(ROBOTS, str(spec)).text()
    out.write_text(text)
    return out, text


def test_a_macro_of_one_robot_takes_its_step_alone_and_checks(tmp_path: Path) -> None:
    out, _ = _robots_macro(tmp_path)
    result = plan(str(out), SWAP, timeout=60)  # its expansion is replayed by plan itself
    base = plan(ROBOTS, SWAP, timeout=60)
    assert result.solved and base.solved
    macro_steps = {s.step for s in result.steps if s.expands_to is not None}
    assert macro_steps and result.length < base.length  # the macro saves a step
    for s in result.steps:
        assert s.step not in macro_steps or s.expands_to is not None  # alone in its step
    assert check(ROBOTS, str(out), [SWAP], depth=2).exit_status in (0, 4)


def test_without_the_collisions_on_its_intermediate_state_the_macro_is_caught(
    tmp_path: Path,
) -> None:
    """The composer writes the vertex collision for the state between the macro's two
    moves; without it one robot passes through the other, which the checker finds."""
    out, text = _robots_macro(tmp_path)
    collision = [ln for ln in text.splitlines() if ln.startswith(":- two(") and " < " in ln]
    assert len(collision) == 1 and "two__position_2" in collision[0]
    out.write_text(text.replace(collision[0] + "\n", ""))
    assert check(ROBOTS, str(out), [SWAP], depth=2).exit_status == 1


def test_a_constraint_over_two_states_is_refused_for_a_macro(tmp_path: Path) -> None:
    text = (
        Path(ROBOTS)
        .read_text()
        .replace(
            ":- position(R1,X,Y,T), position(R2,X,Y,T), R1 < R2.",
            ":- position(R,X,Y,T), position(R,X,Y,T-1), lazy(R).",
        )
    )
    enc = tmp_path / "lazy.lp"
    enc.write_text(text)
    spec = tmp_path / "two.macros"
    spec.write_text(TWO_MOVES)
    with pytest.raises(CompositionError, match="relates the states of two steps"):
        compile_macros(str(enc), str(spec))


# the macro language round trip with term arguments, and the map back of an expansion

_NAMES = st.sampled_from(["a", "move", "on", "f", "go_2", "t1"])
_VARS = st.sampled_from(["X", "Y", "Z1", "A"])
_LEAVES = st.one_of(
    _VARS.map(Var),
    st.integers(-5, 50).map(Num),
    _NAMES.map(Sym),
    st.just(Var("_")),
    # X+1, X-2: what the composer writes for an inferred binding of arithmetic
    st.builds(
        lambda v, op, n: BinOp(op, Var(v), Num(n)), _VARS, st.sampled_from("+-"), st.integers(1, 9)
    ),
)
_TERMS = st.recursive(
    _LEAVES,
    lambda inner: st.one_of(
        st.builds(lambda n, a: Fn(n, tuple(a)), _NAMES, st.lists(inner, min_size=1, max_size=3)),
        st.lists(inner, min_size=2, max_size=3).map(lambda a: Fn("", tuple(a))),  # (1,0)
    ),
    max_leaves=6,
)


@settings(deadline=None, max_examples=60)  # the first example builds the lark parser
@given(
    name=_NAMES,
    steps=st.lists(st.tuples(_NAMES, st.lists(_TERMS, max_size=3)), min_size=1, max_size=3),
)
def test_a_spec_with_term_arguments_reads_back_what_it_prints(
    name: str, steps: list[tuple[str, list[Term]]]
) -> None:
    from macrogen.spec import parse_spec

    params = sorted({v for _, args in steps for a in args for v in term_vars(a)})
    head = f"{name}({','.join(params)})" if params else name
    body = " ; ".join(f"{a}({','.join(map(str, args))})" if args else a for a, args in steps)
    (m,) = parse_spec(f"macro {head} = {body}.")
    assert [(s.action, list(s.args or [])) for s in m.steps] == [
        (a, list(args)) if args else (a, []) for a, args in steps
    ]
    # the map back puts each value where its parameter is, inside terms too
    values = [Num(i) for i in range(len(params))]
    expansion = Expansion(name, tuple(params), tuple(Step(a, tuple(args)) for a, args in steps))
    back = expansion.map_back(values)
    binding = dict(zip(params, values, strict=True))
    for s, (_, args) in zip(back, steps, strict=True):
        assert not {v for t in s.args for v in term_vars(t)} - {"_"}
        assert list(s.args) == [simplify(subst_term(a, binding)) for a in args]


# ---------------------------------------------------------------------------------------------
# inertia written as a choice rule (the Potassco guide's style), pinned by "exactly one place
# per block at every step": read as its frame axiom; the variants that are not, refused


CHOICE_INERTIA = str(DATA / "guide" / "choice_inertia.lp")
CHOICE_INST = str(DATA / "guide" / "choice_inertia_inst.lp")


def _clingo_optimum(encoding: str, instance: str, most: int = 10) -> int | None:
    """The least horizon at which clingo finds a model of the encoding as written."""
    for h in range(most + 1):
        ctl = clingo.Control(["-c", f"horizon={h}"])
        ctl.load(encoding)
        ctl.load(instance)
        ctl.ground([("base", [])])
        if ctl.solve().satisfiable:
            return h
    return None


def test_inertia_as_a_choice_rule_reads_as_its_frame_axiom() -> None:
    domain = load_domain(CHOICE_INERTIA)
    assert "inertia" in str(domain.convention) and "shift" in str(domain.convention)
    assert _schemas(CHOICE_INERTIA) == {"move": ([], ["on(_,B)"], ["on(B,X)"], ["on(B,_)"])}
    (move,) = domain.actions
    assert sorted(map(str, move.static)) == ["block(B)", "place(X)"]


TOWERS = [
    # (blocks, initial state, goal): own small instances
    ("a;b;c", "on(a,table,0). on(b,a,0). on(c,table,0).", "goal(a,b). goal(b,c). goal(c,table)."),
    ("a;b;c", "on(a,b,0). on(b,c,0). on(c,table,0).", "goal(c,b). goal(b,a). goal(a,table)."),
    ("a;b;c;d", "on(a,table,0). on(b,table,0). on(c,a,0). on(d,c,0).", "goal(a,b). goal(b,c)."),
    ("a;b", "on(a,table,0). on(b,table,0).", "goal(a,table). goal(b,table)."),
]


@pytest.mark.parametrize(("blocks", "init", "goal"), TOWERS)
def test_inertia_as_a_choice_rule_plans_at_clingos_optimum(
    tmp_path: Path, blocks: str, init: str, goal: str
) -> None:
    inst = tmp_path / "inst.lp"
    inst.write_text(f"#const horizon=8.\nblock({blocks}). place({blocks};table).\n{init}\n{goal}\n")
    want = _clingo_optimum(CHOICE_INERTIA, str(inst), 8)
    result = plan(CHOICE_INERTIA, str(inst), timeout=120)
    assert want is not None and result.solved and result.optimal
    assert result.length == want  # the plan is replayed on the encoding as written, too


def test_a_macro_over_choice_inertia_composes_plans_and_checks(tmp_path: Path) -> None:
    spec = tmp_path / "hop.macros"
    spec.write_text("macro hop(B,X,Y) = move(B,X) ; move(B,Y).\n")
    out = tmp_path / "hop.lp"
    text = compile_macros(CHOICE_INERTIA, str(spec)).text()
    assert "{ on(B,X,T) } :- on(B,X,T-1), time(T), T > 0." in text  # the user's own rule
    out.write_text(text)
    result = plan(str(out), CHOICE_INST, timeout=120)
    assert result.solved and result.stats["expansion_replayed"] is True
    assert len(result.expanded) == _clingo_optimum(CHOICE_INERTIA, CHOICE_INST)
    assert check(CHOICE_INERTIA, str(out), [CHOICE_INST], depth=2).exit_status in (0, 4)


@pytest.mark.parametrize(
    ("old", "new", "line", "why"),
    [
        # the pin does not hold at time 0
        (
            ":- block(B), time(T), not 1",
            ":- block(B), time(T), T > 0, not 1",
            12,
            "the constraint that pins on/3 must hold at every step",
        ),
        # no pin at all: the choice may drop a block's place
        (":- block(B), time(T), not 1 { on(B,X,T) : place(X) } 1.\n", "", 11, "no constraint pins"),
        # the choice reads more than the atom it keeps
        (
            "{ on(B,X,T) } :- on(B,X,T-1), time(T), T > 0.",
            "{ on(B,X,T) } :- on(B,X,T-1), time(T), T > 0, block(X).",
            11,
            "must read only the atom it keeps",
        ),
        # the pin ranges over more than the fluent's key
        (
            ":- block(B), time(T), not 1",
            ":- block(B), size(N), time(T), not 1",
            12,
            "the pin's static atoms must range over the fluent's key",
        ),
        # the pin counts under a condition on the state
        (
            "not 1 { on(B,X,T) : place(X) } 1.",
            "not 1 { on(B,X,T) : place(X), on(X,_,T) } 1.",
            12,
            "under static conditions only",
        ),
        # the pin counts something else than the values
        (
            "not 1 { on(B,X,T) : place(X) } 1.",
            "1 != #count{ 1 : on(B,X,T), place(X) }.",
            12,
            "under static conditions only",
        ),
        # another choice rule makes the fluent true at a step
        (
            "on(B,X,T) :- move(B,X,T).",
            "on(B,X,T) :- move(B,X,T).\n{ on(B,table,T) } :- block(B), time(T).",
            10,
            "another choice rule chooses on at a step",
        ),
        # an effect whose key the pin may not cover
        (
            "on(B,X,T) :- move(B,X,T).",
            "on(B,X,T) :- move(B,X,T).\non(X,B,T) :- move(B,X,T), place(X).",
            10,
            "is not stated by it or by its action's choice rule",
        ),
    ],
)
def test_choice_inertia_that_is_not_a_frame_axiom_is_refused_at_its_place(
    tmp_path: Path, old: str, new: str, line: int, why: str
) -> None:
    text = Path(CHOICE_INERTIA).read_text()
    assert old in text
    enc = tmp_path / "enc.lp"
    enc.write_text(text.replace(old, new))
    with pytest.raises(ClassificationError) as err:
        load_domain(str(enc))
    assert err.value.location is not None and err.value.location.line >= line
    assert why in err.value.message, err.value.message
    assert main(["plan", str(enc), CHOICE_INST]) == 2


def test_choice_inertia_pinned_by_a_count_reads_the_same(tmp_path: Path) -> None:
    text = Path(CHOICE_INERTIA).read_text()
    old = "not 1 { on(B,X,T) : place(X) } 1."
    enc = tmp_path / "count.lp"
    enc.write_text(text.replace(old, "#count{ X : on(B,X,T), place(X) } != 1."))
    assert _schemas(str(enc)) == _schemas(CHOICE_INERTIA)
    result = plan(str(enc), CHOICE_INST, timeout=60)
    assert result.optimal and result.length == _clingo_optimum(str(enc), CHOICE_INST) == 2


def test_an_initial_atom_the_pin_does_not_cover_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    inst = tmp_path / "inst.lp"
    inst.write_text(Path(CHOICE_INST).read_text() + "on(table,a,0).\n")
    assert main(["plan", CHOICE_INERTIA, str(inst)]) == 2
    err = capsys.readouterr().err
    assert "the constraint that pins it does not cover (block(K0), place(K1))" in err
    # without the inertia dialect, the choice rule is refused as before
    assert main(["plan", CHOICE_INERTIA, CHOICE_INST, "--dialect", "shift"]) == 2
    assert "inertia written as a choice rule" in capsys.readouterr().err


# the pin written as two constraints, at most one place and at least one place per block:
# read as the one pin; either alone is refused at its place

PIN = ":- block(B), time(T), not 1 { on(B,X,T) : place(X) } 1."
PIN_PAIRS = {
    "set aggregates": ":- 2 { on(B,X,T) : place(X) }, block(B), time(T).\n"
    ":- not 1 { on(B,X,T) : place(X) }, block(B), time(T).",
    "pairwise and = 0": ":- on(B,X,T), on(B,Y,T), X != Y.\n"
    ":- #count{ X : on(B,X,T), place(X) } = 0, block(B), time(T).",
    # the second constraint says at most one block on each block: over another key, no half
    "counts beside another key": ":- #count{ X : on(B,X,T) } > 1, block(B), time(T).\n"
    ":- on(B,X,T), on(C,X,T), B != C, block(X).\n"
    ":- #count{ X : on(B,X,T), place(X) } < 1, block(B), time(T).",
}


def _pinned(tmp_path: Path, pin: str, name: str = "pair.lp") -> str:
    text = Path(CHOICE_INERTIA).read_text()
    assert PIN in text
    enc = tmp_path / name
    enc.write_text(text.replace(PIN, pin))
    return str(enc)


@pytest.mark.parametrize("case", sorted(PIN_PAIRS))
def test_choice_inertia_pinned_by_two_constraints_plans_at_clingos_optimum(
    tmp_path: Path, case: str
) -> None:
    enc = _pinned(tmp_path, PIN_PAIRS[case])
    domain = load_domain(enc)
    assert "inertia" in str(domain.convention)
    assert _schemas(enc) == _schemas(CHOICE_INERTIA)
    for k, (blocks, init, goal) in enumerate(TOWERS[:3]):
        inst = tmp_path / f"inst{k}.lp"
        inst.write_text(
            f"#const horizon=8.\nblock({blocks}). place({blocks};table).\n{init}\n{goal}\n"
        )
        want = _clingo_optimum(enc, str(inst), 8)  # clingo on the encoding as written
        result = plan(enc, str(inst), timeout=120)
        assert want is not None and result.solved and result.optimal
        assert result.length == want


def test_a_macro_over_choice_inertia_pinned_by_two_constraints_plans_and_checks(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    enc = _pinned(tmp_path, PIN_PAIRS["pairwise and = 0"])
    spec = tmp_path / "hop.macros"
    spec.write_text("macro hop(B,X,Y) = move(B,X) ; move(B,Y).\n")
    out = tmp_path / "hop.lp"
    out.write_text(compile_macros(enc, str(spec)).text())
    result = plan(str(out), CHOICE_INST, timeout=120)
    assert result.solved and result.stats["expansion_replayed"] is True
    assert len(result.expanded) == _clingo_optimum(enc, CHOICE_INST)
    report = check(enc, str(out), [CHOICE_INST], depth=2)
    assert report.differences == 0 and report.exit_status in (0, 4)
    assert any(m.name == "hop" and m.transitions > 0 for m in report.summaries)
    # the pair's static atoms are the pin's: an initial atom outside them is refused
    inst = tmp_path / "inst.lp"
    inst.write_text(Path(CHOICE_INST).read_text() + "on(table,a,0).\n")
    assert main(["plan", enc, str(inst)]) == 2
    assert "does not cover (block(K0), place(K1))" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("pin", "line", "why"),
    [
        (":- 2 { on(B,X,T) : place(X) }, block(B), time(T).", 12, "says at most one value"),
        (":- #count{ X : on(B,X,T) } > 1, block(B), time(T).", 12, "says at most one value"),
        (":- on(B,X,T), on(B,Y,T), X != Y.", 12, "says at most one value"),
        (":- not 1 { on(B,X,T) : place(X) }, block(B), time(T).", 12, "says at least one"),
        (":- #count{ X : on(B,X,T), place(X) } = 0, block(B), time(T).", 12, "at least one"),
        # two halves over different keys: at most one block on each X, at least one place
        (
            ":- on(B,X,T), on(C,X,T), B != C, block(X).\n"
            + PIN_PAIRS["set aggregates"].split("\n")[1],
            13,
            "a pin needs both over the same key",
        ),
        # a half that does not hold at time 0
        (
            PIN_PAIRS["set aggregates"].replace("block(B), time(T).", "block(B), time(T), T > 0."),
            12,
            "must hold at every step",
        ),
    ],
)
def test_half_a_pin_is_refused_at_its_place(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], pin: str, line: int, why: str
) -> None:
    enc = _pinned(tmp_path, pin, "half.lp")
    with pytest.raises(ClassificationError) as err:
        load_domain(enc)
    assert err.value.location is not None and err.value.location.line == line
    assert why in err.value.message, err.value.message
    assert main(["plan", enc, CHOICE_INST]) == 2
    assert f"half.lp:{line}:1: inertia written as a choice rule is not read" in (
        capsys.readouterr().err
    )


# ---------------------------------------------------------------------------------------------
# macrogen parse over reified actions: one table per function symbol, the same in JSON

PAINTED = """\
#const n = 2.
time(1..n).
action(move(X,Y)) :- block(X), location(Y), X != Y.
action(paint(X,C)) :- block(X), colour(C).
{ occurs(A,T) : action(A) } 1 :- time(T).
:- occurs(move(X,Y),T), holds(on(Z,X),T-1).
holds(on(X,Y),T) :- occurs(move(X,Y),T).
del(on(X,Z),T) :- occurs(move(X,Y),T), holds(on(X,Z),T-1).
holds(colour(B,C),T) :- occurs(paint(B,C),T).
del(colour(B,D),T) :- occurs(paint(B,C),T), holds(colour(B,D),T-1), D != C.
holds(F,T) :- holds(F,T-1), not del(F,T), time(T).
"""


def test_parse_prints_one_schema_per_case_of_a_reified_action(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    enc = tmp_path / "painted.lp"
    enc.write_text(PAINTED)
    assert main(["parse", str(enc)]) == 0
    text = capsys.readouterr().out
    heads = [ln.split()[0] for ln in text.splitlines() if ln.startswith("occurs(")]
    assert heads[:2] == ["occurs(move(X,Y))", "occurs(paint(B,C))"]
    assert "A = move" not in text and "A = paint" not in text
    assert "occurs(A) of any other term (action(A)): nothing" in text
    assert main(["parse", str(enc), "--json"]) == 0
    (occurs,) = json.loads(capsys.readouterr().out)["actions"]
    assert occurs["params"] == ["A"]  # the generic action as before, its cases beside it
    cases = {c["case"]: c for c in occurs["cases"]}
    assert list(cases) == heads[:2]
    move, paint = cases["occurs(move(X,Y))"], cases["occurs(paint(B,C))"]
    assert move["params"] == ["X", "Y"] and paint["params"] == ["B", "C"]
    assert move["static"] == ["action(move(X,Y))"]
    assert (move["add"], move["del"]) == (["holds(on(X,Y))"], ["holds(on(X,Z)) : holds(on(X,Z))"])
    assert [c["constraint"] for c in move["constraints"]] == [
        ":- occurs(move(X,Y)), holds(on(Z,X))."
    ]
    assert paint["add"] == ["holds(colour(B,C))"] and paint["constraints"] == []
    assert paint["del"] == ["holds(colour(B,D)) : holds(colour(B,D)), D != C"]
    # each case's table in the text is its JSON
    assert "  add        holds(colour(B,C))" in text
    # an action with no cases keeps the JSON it had: no "cases" key
    assert main(["parse", GRIPPER, "--json"]) == 0
    assert all("cases" not in a for a in json.loads(capsys.readouterr().out)["actions"])


GRID_TUPLES = """#const horizon=2.
time(1..horizon).
dir((1,0);(-1,0);(0,1);(0,-1)).
position(R,C,0) :- init(R,C).
{ occurs(object(robot,R),action(move,D),T) : dir(D) } 1 :- robot(R), time(T).
position(R,(X+DX,Y+DY),T) :- occurs(object(robot,R),action(move,(DX,DY)),T),
    position(R,(X,Y),T-1).
:- occurs(object(robot,R),action(move,(DX,DY)),T), position(R,(X,Y),T-1),
    not node((X+DX,Y+DY)).
moved(R,T) :- occurs(object(robot,R),action(move,_),T).
position(R,C,T) :- position(R,C,T-1), not moved(R,T), time(T).
:- goal(R,C), not position(R,C,horizon).
"""


def test_a_macro_names_tuple_arguments_as_asprilo_writes_them(tmp_path: Path) -> None:
    """Found by a probe: `action(move,(0,1))` was a syntax error in the macro language, so
    no macro over one move of asprilo's could be written."""
    enc, inst = tmp_path / "grid.lp", tmp_path / "inst.lp"
    enc.write_text(GRID_TUPLES)
    inst.write_text("node((1..3,1..3)).\nrobot(1).\ninit(1,(1,1)).\ngoal(1,(1,3)).\n")
    spec = tmp_path / "up.macros"
    up = "occurs(object(robot,R),action(move,(0,1)))"
    spec.write_text(f"macro up2(R) = {up} ; {up}.\n")
    out = tmp_path / "up.lp"
    out.write_text(compile_macros(str(enc), str(spec)).text())
    base, macro = plan(str(enc), str(inst)), plan(str(out), str(inst))
    assert base.solved and base.length == _clingo_optimum(str(enc), str(inst)) == 2
    assert macro.solved and macro.length == 1 and macro.stats["expansion_replayed"] is True
    assert [action_text(*s) for s in macro.expanded] == [
        "occurs(object(robot,1),action(move,(0,1)))",
        "occurs(object(robot,1),action(move,(0,1)))",
    ]
