"""Tests of ``macrogen check`` (macrogen.check, macrogen.mutants, macrogen.commands.check)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from macrogen.check import CheckOptions, PlanCounterexample, check, instance_paths
from macrogen.check.programs import Context
from macrogen.check.report import Verdict
from macrogen.check.run import prepare
from macrogen.cli import main
from macrogen.errors import InputError, SpecError
from macrogen.mutants import OPERATORS, mutants, sweep
from macrogen.pipeline import compile_macros

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "check"
SAES = str(ROOT / "encodings" / "base" / "saes.lp")
MAES = str(ROOT / "encodings" / "generated" / "maes.lp")
MAES_ONLY = str(ROOT / "encodings" / "generated" / "maes_only.lp")
GRASP = str(DATA / "linkToCentral_Grasp.lp")
GRASP_SPEC = str(DATA / "linkToCentral_Grasp.macros")
# two instances with short optimal plans (4 and 3 steps): 4 and 5 links, 4 angles
SMALL = [
    str(DATA / "bench" / "4_4" / "instance_04.lp"),
    str(DATA / "bench" / "5_4" / "instance_05.lp"),
]
THREE = str(DATA / "three_links.lp")
CORPUS = DATA / "corpus"
PAPER_MACROS = ("linkToCentralTake", "changeAngle_release", "take_changeAngle_release")
SIMPLE = ("move_link_to_central", "take_links_to_move", "changeAngle", "release_links")


TAKE_RULE = (
    "{ take_changeAngle_release(L1,L2,J,A1,A2,G1,G2,T) } :- connected(J,L1), connected(J,L2), "
    "L1 != L2, gripper(G1), gripper(G2), G1 != G2, next_angle(A1,A2), time(T), T < timemax, "
    "in_centre(J,T), free(G1,T), free(G2,T), hasAngle(L1,A2,T), not in_hand(L1,T), "
    "not in_hand(L2,T)."
)


@pytest.fixture
def dropped_free(tmp_path: Path) -> str:
    """maes.lp with free(G1), free(G2) dropped from take_changeAngle_release's choice rule:
    equivalent on every reachable state (the grippers are free exactly when nothing is in
    hand), not the composition of its steps."""
    text = Path(MAES).read_text()
    assert text.count(TAKE_RULE) == 1
    path = tmp_path / "maes_dropped_free.lp"
    path.write_text(text.replace(TAKE_RULE, TAKE_RULE.replace(" free(G1,T), free(G2,T),", "")))
    return str(path)


# ---------------------------------------------------------------------------------------------
# the generated encodings pass


def test_maes_is_equivalent_on_small_instances() -> None:
    report = check(SAES, MAES, SMALL, depth=2, perturb=40)
    assert report.status == "equivalent" and report.exit_status == 0
    assert report.verdict is Verdict.PROVED and not report.exhaustive
    assert report.differences == 0 and not report.counterexamples
    names = {s.name: s for s in report.summaries}
    assert set(names) == set(PAPER_MACROS) | set(SIMPLE)
    for name in PAPER_MACROS:
        assert names[name].kind == "macro"
        assert names[name].states > 20 and names[name].transitions > 0
    for name in SIMPLE:
        assert names[name].kind == "kept"
    for r in report.instances:
        assert r.states["initial"] == 1 and r.states["bfs"] > 0 and r.states["perturbed"] == 40
        assert r.states["compared"] == r.states["total"]
        plan = r.plan
        assert plan["agree"] is True and plan["base_plan_in_macro_encoding"] is True
        assert plan["macro"]["status"] == "solved" and plan["base"]["status"] == "solved"
        # a macro plan is optimal in macro steps; its expansion is a base plan, so no shorter
        assert plan["macro"]["length"] <= plan["base"]["length"] <= plan["macro"]["expanded"]
        assert plan["plans_validated"] >= 1


def test_maes_only_is_equivalent() -> None:
    report = check(SAES, MAES_ONLY, SMALL[:1], depth=2)
    assert report.status == "equivalent"
    assert {s.kind for s in report.summaries} == {"macro"}
    assert "base_plan_in_macro_encoding" not in report.instances[0].plan
    # the parser does not read the emitted macros-only form back (its frame rules name the
    # simple actions it leaves out): no proof, said so, and the reachable-state verdict
    assert report.proof.error and "the parser cannot read the macro encoding" in report.proof.error
    assert report.verdict is Verdict.REACHABLE and report.exit_status == 4


def test_successors_of_reused_programs_match_fresh_runs() -> None:
    """The state's atoms are externals of a program grounded once; every successor found
    that way must be what a program grounded with the state as facts gives, and no more."""
    setup = prepare((SAES,), (MAES,), SMALL[0], None, CheckOptions())
    ctx = Context(setup, SMALL[0], None)
    start = ctx.initial_states()[0]
    states = [start]
    single, _ = ctx.one_step(ctx.base, start)
    # three states (the initial one and two successors): each is checked four ways
    states += [next(iter(v)) for v in list(single.values())[:2]]
    ctx.prepare(states)
    for state in states:
        for enc in (ctx.base, ctx.macro):
            found, _ = ctx.one_step(enc, state)
            for (name, args), succs in found.items():
                runs = ctx.run(enc, [(name, [str(a) for a in args])], state=state, limit=0)
                assert {r[-1] for r in runs} == succs
        for n in ctx.by_length:
            seqs = ctx.sequences(n, state)
            for (name, args), succs in seqs.items():
                m = next(x for x in ctx.maps if x.name == name)
                steps = [
                    (a, [str(dict(zip(m.params, args, strict=True))[t.name]) for t in ts])
                    for a, ts in m.steps
                ]
                runs = ctx.run(ctx.base, steps, state=state, limit=0)
                assert {r[-1] for r in runs} == succs


def test_successor_counts_agree_with_a_plain_clingo_call() -> None:
    """The number of one-step successors of the initial state, counted independently."""
    import clingo

    setup = prepare((SAES,), (MAES,), SMALL[0], None, CheckOptions())
    ctx = Context(setup, SMALL[0], None)
    start = ctx.initial_states()[0]
    single, multi = ctx.one_step(ctx.macro, start)
    assert not multi
    text = Path(MAES).read_text() + Path(SMALL[0]).read_text()
    text = text.replace(":- goal(L,A), not hasAngle(L,A,timemax).", "")
    ctl = clingo.Control(["-c", "timemax=1", "0"])
    ctl.add("base", [], text + ":- not action(0,_).\n")
    ctl.ground([("base", [])])
    count = 0
    with ctl.solve(yield_=True) as handle:
        for _ in handle:
            count += 1
    assert count == sum(len(v) for v in single.values())


# ---------------------------------------------------------------------------------------------
# what it is for: the hand-written macro of the study


def test_hand_written_linkToCentral_Grasp_is_not_equivalent() -> None:
    report = check(SAES, GRASP, SMALL[:1], spec=GRASP_SPEC, depth=2)
    assert report.status == "different" and report.exit_status == 1
    assert report.verdict is Verdict.NOT_EQUIVALENT
    # not proved, and the literals named: the joint it tests is not the joint it centres
    proof = report.proof.of("linkToCentral_Grasp")
    assert proof is not None and proof.status.value == "not proved"
    assert {d.text for d in proof.differences} == {
        "the macro lacks the negative precondition not in_centre(J) of "
        "move_link_to_central (step 1)",
        "the macro has the negative precondition not in_centre(J1), which the composition "
        "does not have",
        "the macro has the static condition joint(J1), which the composition does not have",
    }
    transitions = [c for c in report.counterexamples if c.kind == "transition"]
    assert transitions
    for cx in transitions:
        assert cx.macro == "linkToCentral_Grasp"
        l1, l2, j, g1, g2 = cx.args
        # the wanted joint is already in the centre, so move_link_to_central cannot apply
        assert f"in_centre({j},0)." in cx.state
        assert cx.only_macro and not cx.only_sequence
        assert cx.parted_step == 1
        assert f"move_link_to_central({l1},{j},{g1})" in cx.parted
        assert f"in_centre({j}) holds" in cx.parted
        added = set(cx.only_macro[0]["added"])
        assert {f"grasped({g1},{l1})", f"grasped({g2},{l2})"} <= added
    summary = next(s for s in report.summaries if s.name == "linkToCentral_Grasp")
    assert summary.differences >= len(transitions)
    # the simple actions of the hand-written encoding are the base's
    assert all(s.differences == 0 for s in report.summaries if s.kind == "kept")


def test_hand_written_macro_is_rejected_at_plan_level_too() -> None:
    report = check(SAES, GRASP, [THREE], spec=GRASP_SPEC, depth=1)
    plans = [c for c in report.counterexamples if c.kind == "plan"]
    assert plans, "an optimal plan of the hand-written encoding uses the slip"
    cx = plans[0]
    assert isinstance(cx, PlanCounterexample)
    assert cx.macro == "linkToCentral_Grasp" and cx.step == 1
    assert "rejects the expanded macro plan at simple step 1" in cx.reason
    assert cx.plan[0]["action"] == "linkToCentral_Grasp"
    assert report.instances[0].plan["agree"] is False


def test_hand_written_macro_needs_a_spec() -> None:
    # its name does not say its sequence: 'grasp' is no action of the base
    with pytest.raises(SpecError, match=r"linkToCentral_Grasp.*'grasp' matches no action.*--spec"):
        check(SAES, GRASP, SMALL[:1])


def test_fail_fast_stops_at_the_first_difference() -> None:
    report = check(SAES, GRASP, SMALL[:1], spec=GRASP_SPEC, fail_fast=True, plan_level=False)
    assert report.differences == 1 and len(report.counterexamples) == 1


def test_a_changed_simple_action_is_not_proved_and_shown(tmp_path: Path) -> None:
    """A kept simple action that lacks a precondition: the symbolic check names it, and a
    state targeted at it (not reachable: a grasped link away from the centre) shows it."""
    text = Path(MAES).read_text()
    old = "in_centre(J,T), grasped(G1,L1,T), grasped(G2,L2,T), hasAngle(L1,A2,T)."
    assert text.count(old) == 2  # changeAngle, and the macro changeAngle_release
    changed = tmp_path / "maes_changed.lp"
    changed.write_text(
        text.replace(old, "grasped(G1,L1,T), grasped(G2,L2,T), hasAngle(L1,A2,T).", 1)
    )
    report = check(SAES, str(changed), SMALL[:1], plan_level=False)
    proof = report.proof.of("changeAngle")
    assert proof is not None and proof.kind == "kept"
    assert [d.text for d in proof.differences] == [
        "the macro encoding's changeAngle lacks the precondition in_centre(J) of the base's "
        "changeAngle"
    ]
    kinds = {(c.kind, c.macro, c.reachable) for c in report.counterexamples}
    assert ("transition", "changeAngle (kept action)", None) in kinds
    assert all(c.origin.startswith("targeted at 'in_centre(J)'") for c in report.counterexamples)
    # equivalent on the reachable states met (in them, grasped links are at the centre)
    assert report.status == "equivalent" and report.verdict is Verdict.REACHABLE
    assert report.exit_status == 4


# ---------------------------------------------------------------------------------------------
# mutants


def test_mutants_cover_every_operator() -> None:
    ms = mutants(MAES)
    assert {m.operator for m in ms} == set(OPERATORS)
    assert {m.macro for m in ms} == set(PAPER_MACROS)
    for m in ms:
        assert m.text != Path(MAES).read_text()
        assert m.text.count("%@macro") == 3  # directives kept: the mutant still says its sequences


# one mutant per operator, and the macro its counterexample must name
SAMPLE = [
    ("drop-pre", "linkToCentralTake", "drop 'not in_centre(J,T)' from its choice rule"),
    ("drop-del", "linkToCentralTake", "drop 'not linkToCentralTake(_,_,_,_,_,T)' from the frame"),
    ("drop-add", "changeAngle_release", "drop the effect 'hasAngle(L1,A1,T+1)"),
    ("swap-args", "linkToCentralTake", "swap G and L in the effect 'grasped(G,L,T+1)"),
    ("drop-constraint", "take_changeAngle_release", "drop the registration"),
    ("drop-del", "take_changeAngle_release", "drop the delete auxiliary 'turned(L1,T)"),
]


@pytest.mark.parametrize(("operator", "macro", "site"), SAMPLE)
def test_sample_mutants_are_rejected(operator: str, macro: str, site: str, tmp_path: Path) -> None:
    chosen = [
        m
        for m in mutants(MAES)
        if m.operator == operator and m.macro == macro and m.site.startswith(site)
    ]
    assert len(chosen) == 1
    path = tmp_path / "mutant.lp"
    path.write_text(chosen[0].text)
    report = check(SAES, str(path), SMALL[:1], fail_fast=True, plan_level=False)
    assert report.status == "different"
    cx = report.counterexamples[0]
    assert cx.macro == macro
    assert cx.state and (cx.only_macro or cx.only_sequence)
    if operator == "drop-constraint":
        assert cx.kind == "concurrency"


def test_a_dropped_local_constraint_is_rejected(tmp_path: Path) -> None:
    compiled = compile_macros(str(CORPUS / "lift_aggregate.lp"), str(CORPUS / "lift.macros"))
    encoding = tmp_path / "lift_macros.lp"
    encoding.write_text(compiled.text())
    chosen = [m for m in mutants(str(encoding)) if m.site.startswith("drop the constraint")]
    assert [m.macro for m in chosen] == ["ul"]
    path = tmp_path / "mutant.lp"
    path.write_text(chosen[0].text)
    base = str(CORPUS / "lift_aggregate.lp")
    report = check(base, str(path), [str(CORPUS / "lift_instance.lp")], fail_fast=True)
    assert report.status == "different"
    cx = report.counterexamples[0]
    assert cx.macro == "ul" and cx.only_macro and not cx.only_sequence


EQUIVALENT_MUTANTS = {
    (
        "take_changeAngle_release",
        "drop 'not take_changeAngle_release(L,_,_,_,_,_,_,T)' from the frame of in_hand/2",
    ),
    (
        "take_changeAngle_release",
        "drop 'not take_changeAngle_release(_,L,_,_,_,_,_,T)' from the frame of in_hand/2",
    ),
    (
        "take_changeAngle_release",
        "drop the effect 'free(G1,T+1) :- take_changeAngle_release(L1,L2,J,A1,A2,G1,G2,T).'",
    ),
    (
        "take_changeAngle_release",
        "drop the effect 'free(G2,T+1) :- take_changeAngle_release(L1,L2,J,A1,A2,G1,G2,T).'",
    ),
}


@pytest.mark.slow
def test_mutant_sweep_kills_every_mutant_that_is_not_equivalent() -> None:
    # one instance kills every mutant that two did, and 50 perturbed states every mutant that
    # 200 did (measured: the same 72 results). The suite sweeps the 26 mutants of one macro,
    # every operator and the four equivalent mutants among them; the whole sweep (72 mutants,
    # 70 s) is the command of docs/checking.md, and test_cli_mutants_json sweeps all three
    # macros with one operator.
    result = sweep(
        SAES,
        MAES,
        SMALL[:1],
        macros=["take_changeAngle_release"],
        jobs=2,
        depth=2,
        perturb=50,
        plan_level=False,
    )
    assert {r.mutant.macro for r in result.results} == {"take_changeAngle_release"}
    assert {r.mutant.operator for r in result.results} == set(OPERATORS)
    assert result.original.status == "equivalent"
    assert result.original.verdict is Verdict.PROVED
    # equivalent on every state (docs/checking.md): the macro's preconditions already make
    # the dropped delete or add a no-op; the symbolic check proves them, and the instances,
    # perturbation included, find no difference either
    proved = {(r.mutant.macro, r.mutant.site) for r in result.results if r.status == "proved"}
    assert proved == EQUIVALENT_MUTANTS
    assert all(not r.by_instances for r in result.results if r.status == "proved")
    # the symbolic check decides every valid mutant, and says where a killed one differs
    # (this sweep is also the proof's done-criterion: no mutant PROVED unless equivalent)
    assert all(r.symbolic in ("proved", "not proved") for r in result.valid)
    killed = [r for r in result.valid if r.symbolic == "not proved"]
    assert killed and all(r.by_symbolic.startswith("the macro ") for r in killed)
    assert not [r for r in result.results if r.status in ("survived", "timeout")]
    stillborn = [r for r in result.results if r.status == "stillborn"]
    assert all("unsafe variables" in r.killed_by for r in stillborn)
    assert all(r.mutant.operator == "drop-pre" for r in stillborn)
    for op, c in result.by_operator().items():
        assert c.killed == c.symbolic == c.valid - c.proved, op
        assert c.instances == c.killed, op  # with perturbation, the instances kill them all
    assert result.kill_rate == 1.0 and len(result.killed) == len(result.valid) - 4
    assert result.exit_status == 0


# ---------------------------------------------------------------------------------------------
# other encodings: the corpus, composed


@pytest.mark.parametrize(
    ("encoding", "instance", "spec"),
    [
        ("gripper_exceptions", "gripper_instance", "gripper"),
        ("lift_aggregate", "lift_instance", "lift"),
        pytest.param(
            "blocks_strongneg",
            "blocks_instance",
            "blocks",
        ),
    ],
)
def test_corpus_macros_are_equivalent(
    encoding: str, instance: str, spec: str, tmp_path: Path
) -> None:
    base = str(CORPUS / f"{encoding}.lp")
    compiled = compile_macros(base, str(CORPUS / f"{spec}.macros"))
    macro = tmp_path / f"{spec}_macros.lp"
    macro.write_text(compiled.text())
    report = check(base, str(macro), [str(CORPUS / f"{instance}.lp")], depth=3, perturb=60)
    assert report.status == "equivalent", [c.to_json() for c in report.counterexamples[:2]]
    assert all(s.transitions > 0 for s in report.summaries if s.kind == "macro")
    # the composer's output is its composition (auxiliary rules and intermediate states too)
    assert report.verdict is Verdict.PROVED, [d.text for d in report.proof.differences()]


def test_existential_step_arguments_in_a_spec(tmp_path: Path) -> None:
    """`_` in a spec step is a fresh value: any floor the passenger boards at."""
    base = str(CORPUS / "lift_aggregate.lp")
    compiled = compile_macros(base, str(CORPUS / "lift.macros"))
    macro = tmp_path / "lift_macros.lp"
    macro.write_text(compiled.text())
    spec = tmp_path / "lift.macros"
    spec.write_text("macro bu(P,F,F2) = board(P,_) ; up(F,F2).\n")
    report = check(base, str(macro), [str(CORPUS / "lift_instance.lp")], spec=str(spec))
    assert report.status == "equivalent"
    bu = next(s for s in report.summaries if s.name == "bu")
    assert bu.transitions > 0 and bu.source.startswith("spec ")
    # the emitted bu boards at the lift's floor F, the spec at any floor: equal where the
    # lift is at one floor, not for all states
    proof = report.proof.of("bu")
    assert proof is not None and proof.status.value == "not proved"
    assert any("waiting(P,F)" in d.text for d in proof.differences)
    assert report.verdict is Verdict.REACHABLE


def test_a_spec_with_inferred_bindings_means_what_the_composer_infers() -> None:
    spec = str(ROOT / "encodings" / "macros" / "paper.macros")
    report = check(SAES, MAES, SMALL[:1], spec=spec, plan_level=False)
    assert report.status == "equivalent" and report.verdict is Verdict.PROVED
    sources = {m.name: m.source for m in report.macros}
    assert sources["linkToCentralTake"].endswith("(bindings inferred)")
    assert not sources["changeAngle_release"].endswith("(bindings inferred)")


# ---------------------------------------------------------------------------------------------
# inputs


def test_instance_directories_are_searched() -> None:
    found = instance_paths([str(DATA / "bench" / "4_4")])
    assert len(found) == 5 and all(f.endswith(".lp") for f in found)
    with pytest.raises(InputError, match="no such instance file"):
        instance_paths([str(DATA / "missing.lp")])


def _cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    try:
        status = main(["check", *argv])
    except SystemExit as stop:  # a usage error (argparse)
        status = int(stop.code or 0)
    out, err = capsys.readouterr()
    return status, out, err


def test_cli_equivalent_and_json(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = _cli(capsys, SAES, MAES, "--instances", SMALL[0], "--json")
    assert status == 0 and not err
    data = json.loads(out)
    assert data["status"] == "equivalent" and data["exit_status"] == 0
    assert data["verdict"] == "PROVED" and data["proof"]["status"] == "proved"
    assert {m["name"]: m["status"] for m in data["proof"]["macros"]} == dict.fromkeys(
        PAPER_MACROS + SIMPLE, "proved"
    )
    assert {m["name"] for m in data["macros"]} == set(PAPER_MACROS) | set(SIMPLE)
    assert set(data["macros"][0]) == {
        "name",
        "kind",
        "sequence",
        "source",
        "states",
        "transitions",
        "differences",
    }
    inst = data["instances"][0]
    assert set(inst) >= {"file", "status", "states", "coverage", "plan", "differences", "stats"}
    assert inst["coverage"]["exhaustive"] is False and inst["coverage"]["stopped"] == "depth"
    assert data["counterexamples"] == [] and data["differences"] == 0
    assert data["options"]["depth"] == 2


def test_cli_difference_text_and_json(capsys: pytest.CaptureFixture[str]) -> None:
    argv = [SAES, GRASP, "--instances", SMALL[0], "--spec", GRASP_SPEC, "--no-plan-level"]
    status, out, _ = _cli(capsys, *argv)
    assert status == 1
    assert "NOT EQUIVALENT" in out and "where they part: step 1 of the sequence" in out
    assert "only the sequence reaches: (nothing)" in out
    status, out, _ = _cli(capsys, *argv, "--json")
    assert status == 1
    data = json.loads(out)
    cx = data["counterexamples"][0]
    assert set(cx) == {
        "kind",
        "instance",
        "macro",
        "args",
        "state",
        "origin",
        "only_macro",
        "only_sequence",
        "parted",
        "parted_step",
        "reachable",
    }
    assert cx["kind"] == "transition" and cx["macro"] == "linkToCentral_Grasp"
    assert cx["reachable"] is True
    assert data["verdict"] == "NOT EQUIVALENT"
    assert data["proof"]["macros"][0]["status"] == "not proved"
    assert set(cx["only_macro"][0]) == {"added", "removed", "state"}


def test_cli_bad_input_is_one_line_with_status_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    unknown_macro = tmp_path / "unknown_macro.macros"
    unknown_macro.write_text("macro foo(L,J,G) = move_link_to_central(L,J,G).\n")
    unknown_step = tmp_path / "unknown_step.macros"
    unknown_step.write_text(
        "macro linkToCentralTake(L,J,G,L2,G2) = move_link(L,J,G) ; "
        "take_links_to_move(L,L2,J,G,G2).\n"
    )
    empty_spec = tmp_path / "empty.macros"
    empty_spec.write_text("% no macro here\n")
    cases = [
        ([SAES, str(tmp_path / "missing.lp"), "--instances", SMALL[0]], "no such encoding"),
        ([SAES, MAES, "--instances", str(tmp_path / "missing.lp")], "no such instance file"),
        (
            [SAES, MAES, "--instances", SMALL[0], "--spec", str(unknown_macro)],
            "the macro 'foo' of the spec is not an action of the macro encoding",
        ),
        (
            # what compose says of the spec, at its place
            [SAES, MAES, "--instances", SMALL[0], "--spec", str(unknown_step)],
            f"{unknown_step}:1:40: unknown action 'move_link'",
        ),
        (
            [SAES, MAES, "--instances", SMALL[0], "--spec", str(empty_spec)],
            f"{empty_spec}: the specification defines no macro",
        ),
        ([SAES, str(tmp_path), "--instances", SMALL[0]], "expected a file (the macro encoding)"),
        ([SAES, GRASP, "--instances", SMALL[0]], "no %@macro directive or --spec"),
        ([SAES, MAES, "--instances", SMALL[0], "--depth", "-1"], "--depth must not be negative"),
        ([SAES, MAES, "--instances", SMALL[0], "--timeout", "nan"], "--timeout: expected a pos"),
    ]
    for argv, message in cases:
        status, out, err = _cli(capsys, *argv)
        assert status == 2, argv
        assert out == ""
        assert err.count("\n") == 1 and message in err, err
        if "--depth" not in argv and "--timeout" not in argv:  # not a usage error
            status, out, _ = _cli(capsys, *argv, "--json")
            assert status == 2 and json.loads(out)["status"] == "error"


def test_cli_time_out_is_status_3(capsys: pytest.CaptureFixture[str], dropped_free: str) -> None:
    hard = str(DATA / "bench" / "5_4" / "instance_02.lp")  # the base needs > 10 steps
    status, out, _ = _cli(capsys, SAES, dropped_free, "--instances", hard, "--timeout", "2")
    assert status == 3 and "TIME OUT" in out


def test_cli_time_out_before_any_transition_is_status_3_not_an_error(
    capsys: pytest.CaptureFixture[str], dropped_free: str
) -> None:
    """A deadline that passes before the first macro transition is compared (a loaded
    machine) is a time out, never "no macro transition could be compared"."""
    hard = str(DATA / "bench" / "5_4" / "instance_02.lp")
    status, out, _ = _cli(capsys, SAES, dropped_free, "--instances", hard, "--timeout", "0.001")
    assert status == 3 and "TIME OUT" in out


def test_cli_a_proof_is_not_undone_by_a_time_out(capsys: pytest.CaptureFixture[str]) -> None:
    hard = str(DATA / "bench" / "5_4" / "instance_02.lp")
    status, out, _ = _cli(capsys, SAES, MAES, "--instances", hard, "--timeout", "2")
    assert status == 0 and "PROVED" in out and "timeout" in out


def test_cli_mutants_json(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = _cli(
        capsys,
        SAES,
        MAES,
        "--instances",
        SMALL[0],
        "--mutants",
        "--operators",
        "swap-args",
        "--no-plan-level",
        "--json",
    )
    data = json.loads(out)
    assert status == 0 and data["exit_status"] == 0
    assert data["original"]["status"] == "equivalent" and data["original"]["verdict"] == "PROVED"
    assert set(data["by_operator"]) == {"swap-args"}
    assert data["killed"] == data["valid"] == 6 and data["kill_rate"] == 1.0
    assert data["by_operator"]["swap-args"] == {
        "valid": 6,
        "stillborn": 0,
        "symbolic": 6,
        "instances": 6,
        "killed": 6,
        "proved": 0,
        "survived": 0,
    }
    for m in data["mutants"]:
        assert m["status"] == "killed" and m["killed_by"] and m["symbolic"] == "not proved"
        assert m["by_symbolic"].startswith("the macro has the ")


def _composed_and_checked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], base_text: str, macro: str, inst: str
) -> tuple[int, str]:
    """``check`` of the base against its macro composed by ``compose``, on one instance."""
    base = tmp_path / "base.lp"
    base.write_text(base_text)
    spec = tmp_path / "two.macros"
    spec.write_text(macro + "\n")
    out = tmp_path / "two.lp"
    assert main(["compose", str(base), str(spec), "--out", str(out)]) == 0
    instance = tmp_path / "inst.lp"
    instance.write_text(inst)
    capsys.readouterr()
    status, text, _ = _cli(capsys, str(base), str(out), "--instances", str(instance))
    return status, text


UNBOUNDED_CHOICE = """#const n=4.
time(0..n).
{ move(B,X,T) : block(B), place(X), B != X } 1 :- time(T).
:- move(B,X,T), on(_,B,T).
:- move(B,X,T), on(_,X,T), block(X).
on(B,X,T+1) :- move(B,X,T).
on(B,X,T+1) :- on(B,X,T), time(T), T < n, not moved(B,T).
moved(B,T) :- move(B,_,T).
:- goal(B,X), not on(B,X,n).
"""


def test_an_action_at_the_horizon_is_no_step_of_a_plan_the_check_compares(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: the choice rule has no `T < n`, so a plan may take an action at the
    horizon, which changes nothing up to it. The plan level expanded it into the base's plan,
    whose last step then undid the goal: NOT EQUIVALENT for a macro equal to its steps."""
    status, text = _composed_and_checked(
        tmp_path,
        capsys,
        UNBOUNDED_CHOICE,
        "macro two(B1,X1,B2,X2) = move(B1,X1) ; move(B2,X2).",
        "block(a;b;c). place(a;b;c;table).\n"
        "on(a,table,0). on(b,a,0). on(c,table,0).\ngoal(a,b). goal(b,c).\n",
    )
    assert status in (0, 4) and "NOT EQUIVALENT" not in text, text
    assert "agree" in text and " no" not in text.split("agree", 1)[1].splitlines()[1]


ROBOTS_IN_A_ROW = """#const horizon=3.
time(1..horizon).
{ move(R,D,T) : dir(D) } 1 :- robot(R), time(T).
at(R,C+D,T) :- move(R,D,T), at(R,C,T-1).
:- move(R,D,T), at(R,C,T-1), not cell(C+D).
at(R,C,T) :- at(R,C,T-1), not move(R,_,T), robot(R), time(T).
:- at(R,C,T), at(R',C,T), R < R'.
:- move(R,D,T), at(R,C,T-1), move(R',D',T), at(R',C+D,T-1), C+D+D' = C, R != R'.
:- goal(R,C), not at(R,C,horizon).
"""


def test_the_base_plan_of_a_parallel_encoding_is_replayed_step_by_step_not_action_by_action(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: robot 1 follows robot 2 in the same step. Replayed one action after
    the other, robot 1 entered robot 2's cell first, and the check said the macro encoding
    rejects the base's optimal plan: NOT EQUIVALENT for a macro equal to its steps."""
    status, text = _composed_and_checked(
        tmp_path,
        capsys,
        ROBOTS_IN_A_ROW,
        "macro two(R,D1,D2) = move(R,D1) ; move(R,D2).",
        "robot(1;2). dir(-1;1). cell(1..4).\nat(1,1,0). at(2,2,0).\ngoal(1,2). goal(2,3).\n",
    )
    assert status in (0, 4) and "NOT EQUIVALENT" not in text, text
