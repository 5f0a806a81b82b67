"""The planner, against oracles that share none of its code: the simple model's closed-form
optimum, the extended model's dynamic-programming optimum and the reference simulator
(macrogen.domains.articulated), and the two solving modes against each other."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from macrogen.cli import main
from macrogen.domains import articulated as A
from macrogen.domains import lower_bound
from macrogen.errors import InputError
from macrogen.plan import plan

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "encodings/base"
GEN = ROOT / "encodings/generated"
CORPUS = ROOT / "tests/data/corpus"
SAES, STANDARD = str(BASE / "saes.lp"), str(BASE / "standard.lp")
KNOWLEDGE = [str(BASE / "saes_symmetry.lp"), str(BASE / "saes_bound.lp")]


def write(tmp_path: Path, inst: A.Instance, name: str = "inst.lp") -> str:
    path = tmp_path / name
    path.write_text(A.write_instance(inst))
    return str(path)


def simple_instances(links: int, angles: int, count: int, seed: int) -> list[A.Instance]:
    return [i for _, i in A.generate("simple", [links], [angles], count, seed)]


def extended_instances(links: int, angles: int, count: int, seed: int) -> list[A.Instance]:
    return [i for _, i in A.generate("extended", [links], [angles], count, seed)]


def replay(inst: A.Instance, result) -> A.Validation:  # type: ignore[no-untyped-def]
    return A.validate_plan(inst, [s.to_json() for s in result.steps])


# ---------------------------------------------------------------------------------------------
# optimal lengths against the closed form and the dynamic program


@settings(
    max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    # four links at six angles (optima up to 12) can take minutes from horizon 0 on a loaded
    # machine: the plain encoding is slow there (docs/benchmarks.md); the property is the
    # same on the smaller objects, and the default configuration is tested at the optimum on
    # larger ones (tests/test_knowledge.py)
    links=st.integers(2, 4),
    angles=st.sampled_from([2, 3, 4, 6]),
    seed=st.integers(0, 10_000),
)
def test_standard_optimum_is_the_closed_form(
    tmp_path: Path, links: int, angles: int, seed: int
) -> None:
    assume(links <= 3 or angles <= 4)
    (inst,) = simple_instances(links, angles, 1, seed)
    result = plan(STANDARD, write(tmp_path, inst), mode="incremental", timeout=60)
    assert result.solved and result.optimal
    assert result.length == A.simple_optimum(inst)
    assert replay(inst, result).ok


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_saes_optimum_is_the_dynamic_program(tmp_path: Path, seed: int) -> None:
    for inst in extended_instances(3, 4, 2, seed):
        result = plan(SAES, write(tmp_path, inst), mode="incremental", timeout=60)
        assert result.solved and result.optimal
        assert result.length == A.extended_optimum(inst)
        assert replay(inst, result).ok


def test_restart_and_incremental_agree(tmp_path: Path) -> None:
    for inst in extended_instances(3, 4, 3, 11) + extended_instances(3, 6, 2, 11):
        path = write(tmp_path, inst)
        lengths = {
            mode: plan(SAES, path, mode=mode, timeout=60).length
            for mode in ("restart", "incremental")
        }
        assert lengths["restart"] == lengths["incremental"] == A.extended_optimum(inst)


def test_knowledge_files_keep_the_optimum(tmp_path: Path) -> None:
    """Symmetry breaking and the bound on the steps left keep every optimal plan length."""
    for inst in extended_instances(5, 4, 4, 5) + extended_instances(4, 6, 2, 5):
        path = write(tmp_path, inst)
        result = plan([SAES, *KNOWLEDGE], path, start_horizon=0, timeout=120)
        assert result.solved and result.optimal
        assert result.length == A.extended_optimum(inst)
        assert replay(inst, result).ok


def test_standard_bound_keeps_the_optimum(tmp_path: Path) -> None:
    for inst in simple_instances(8, 6, 3, 4):
        path = write(tmp_path, inst)
        result = plan([STANDARD, str(BASE / "standard_bound.lp")], path, timeout=60)
        assert result.length == A.simple_optimum(inst)


def test_auto_start_is_the_lower_bound_and_stays_optimal(tmp_path: Path) -> None:
    for inst in extended_instances(4, 4, 4, 21):
        path = write(tmp_path, inst)
        result = plan(
            [SAES, *KNOWLEDGE], path, start_horizon="auto", lower_bound=lower_bound, timeout=60
        )
        assert result.lower_bound == A.extended_lower_bound(inst)
        assert result.stats["start_horizon"] == result.lower_bound
        assert result.length == A.extended_optimum(inst) and result.optimal


def test_no_lower_bound_for_actions_the_domain_does_not_know(tmp_path: Path) -> None:
    # a macro encoding without the emitter's %@macro comments (as if written by hand): its
    # macros are unknown actions, a step may do several simple actions, so no bound applies
    hand_written = tmp_path / "maes_by_hand.lp"
    text = (GEN / "maes.lp").read_text()
    hand_written.write_text("".join(x for x in text.splitlines(True) if "%@macro" not in x))
    (inst,) = extended_instances(4, 4, 1, 3)
    path = write(tmp_path, inst)
    declared = plan(
        str(GEN / "maes.lp"), path, start_horizon="auto", lower_bound=lower_bound, timeout=60
    )
    by_hand = plan(
        str(hand_written), path, start_horizon="auto", lower_bound=lower_bound, timeout=60
    )
    assert declared.lower_bound == -(-A.extended_lower_bound(inst) // 3)
    assert by_hand.lower_bound is None and by_hand.stats["start_horizon"] == 0
    assert by_hand.length == declared.length and by_hand.optimal


def test_a_user_start_horizon_is_not_called_optimal(tmp_path: Path) -> None:
    (inst,) = extended_instances(3, 4, 1, 8)
    opt = A.extended_optimum(inst)
    result = plan(SAES, write(tmp_path, inst), start_horizon=opt)
    assert result.solved and result.length == opt and not result.optimal


def test_maes_plans_expand_to_valid_plans_of_at_most_as_many_steps(tmp_path: Path) -> None:
    """The generated encodings on a test set: MAES plans, expanded, are valid plans of the
    simulator and no longer (in steps) than SAES's; MAES-only may find none (it has no simple
    actions), and its plans are valid too."""
    found_only = 0
    # small objects: the plain encodings refute horizons slowly from 4 links on (the
    # benchmark runs the large sets)
    for inst in extended_instances(3, 4, 3, 17) + extended_instances(3, 6, 2, 17):
        path = write(tmp_path, inst)
        base = plan(SAES, path, start_horizon="auto", lower_bound=lower_bound, timeout=60)
        macro = plan(
            str(GEN / "maes.lp"), path, start_horizon="auto", lower_bound=lower_bound, timeout=60
        )
        assert base.solved and macro.solved and macro.optimal
        assert macro.length <= base.length == A.extended_optimum(inst)
        assert replay(inst, macro).ok, replay(inst, macro)
        # a macro-only plan, when there is one, takes no more steps than the simple one
        only = plan(
            str(GEN / "maes_only.lp"),
            path,
            start_horizon="auto",
            lower_bound=lower_bound,
            max_horizon=base.length,
        )
        if only.solved:
            found_only += 1
            assert replay(inst, only).ok
            assert all(s.expands_to for s in only.steps)
    assert found_only > 0


def test_satisficing_returns_a_valid_plan_and_its_gap(tmp_path: Path) -> None:
    (inst,) = extended_instances(4, 4, 1, 2)
    result = plan(
        SAES,
        write(tmp_path, inst),
        satisficing=True,
        start_horizon="auto",
        lower_bound=lower_bound,
        timeout=60,
    )
    assert result.solved and replay(inst, result).ok
    assert result.length >= A.extended_optimum(inst)
    assert result.lower_bound == A.extended_lower_bound(inst)
    steps = [s.step for s in result.steps]
    assert steps == list(range(len(steps)))  # idle steps dropped


def test_satisficing_resumes_timed_out_horizons_with_their_goal(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # slices far too short to finish: every horizon times out, is resumed in later rounds, and
    # the plan finally found must still reach the goal (a released external would not)
    planner = importlib.import_module("macrogen.plan.search")
    monkeypatch.setattr(planner, "_FIRST_SLICE", 0.002)
    (inst,) = extended_instances(6, 4, 1, 5)
    result = plan(
        [SAES, *KNOWLEDGE],
        write(tmp_path, inst),
        satisficing=True,
        start_horizon="auto",
        lower_bound=lower_bound,
        timeout=120,
    )
    assert result.solved and replay(inst, result).ok
    assert result.length >= A.extended_optimum(inst)
    visited = [h for h, _, _ in result.stats["trace"]]
    assert len(visited) > len(set(visited))  # some horizon was solved again


def test_satisficing_schedule_is_geometric_and_ends_at_the_bound() -> None:
    _geometric = importlib.import_module("macrogen.plan.search")._geometric
    assert list(_geometric(8, 20)) == [8, 10, 13, 17, 20]
    assert list(_geometric(0, 3)) == [0, 1, 2, 3]
    assert list(_geometric(5, 5)) == [5]
    # the guided mode's: every horizon up to a tenth above the start (at least two more) first
    assert list(_geometric(8, 20, 0.1)) == [8, 9, 10, 13, 17, 20]
    assert list(_geometric(20, 40, 0.1)) == [20, 21, 22, 28, 35, 40]
    assert list(_geometric(0, 3, 0.1)) == [0, 1, 2, 3]


def test_satisficing_with_the_shipped_guidance_reports_its_gap_against_the_optimum(
    tmp_path: Path,
) -> None:
    # the shipped saes.lp alone: its knowledge files and the satisficing guidance are loaded
    for k, inst in enumerate(extended_instances(5, 4, 2, 31) + extended_instances(4, 6, 2, 31)):
        result = plan(
            SAES,
            write(tmp_path, inst, f"i{k}.lp"),
            satisficing=True,
            start_horizon="auto",
            lower_bound=lower_bound,
            knowledge=True,
            timeout=120,
        )
        assert result.solved and replay(inst, result).ok
        assert result.stats["knowledge"]["guidance"] == "saes_heuristic.lp"
        assert result.stats["mode"] == "restart" and result.stats["satisficing"] is True
        best, lower = A.extended_optimum(inst), A.extended_lower_bound(inst)
        assert result.lower_bound == lower and result.length is not None
        assert result.length >= best
        assert result.gap == pytest.approx((result.length - lower) / lower)
        # optimal is claimed only when proven: the plan's length is the lower bound
        assert result.optimal == (result.length == lower)
        if result.optimal:
            assert result.length == best
        assert result.to_json()["gap"] == round(result.gap, 4)


def test_the_guided_portfolio_on_two_threads_plans_within_the_domain(tmp_path: Path) -> None:
    (inst,) = extended_instances(5, 6, 1, 34)
    common = {"satisficing": True, "knowledge": True, "timeout": 120, "threads": 2}
    result = plan(SAES, write(tmp_path, inst), lower_bound=lower_bound, **common)  # type: ignore[arg-type]
    assert result.solved and replay(inst, result).ok
    assert result.length is not None and result.length >= A.extended_optimum(inst)
    assert result.optimal == (result.length == A.extended_lower_bound(inst))
    assert result.stats["knowledge"]["guidance"] == "saes_heuristic.lp"


def test_the_satisficing_guidance_keeps_every_plan_length(tmp_path: Path) -> None:
    # a #heuristic orders clingo's decisions only: with the guidance, there is a plan at the
    # exact optimum and none below it (the domain's dynamic programme as the oracle)
    for k, inst in enumerate(extended_instances(5, 6, 2, 32)):
        path = write(tmp_path, inst, f"i{k}.lp")
        best = A.extended_optimum(inst)
        common = {"satisficing": True, "knowledge": True, "timeout": 120}
        at = plan(SAES, path, start_horizon=best, max_horizon=best, **common)  # type: ignore[arg-type]
        assert at.solved and at.length == best and replay(inst, at).ok
        assert at.stats["knowledge"]["guidance"] == "saes_heuristic.lp"
        below = plan(SAES, path, start_horizon=0, max_horizon=best - 1, **common)  # type: ignore[arg-type]
        assert below.status == "no_plan"


def test_cli_satisficing_prints_the_gap(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (inst,) = extended_instances(4, 4, 1, 33)
    path = write(tmp_path, inst)
    assert main(["plan", SAES, path, "--satisficing", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    lower = A.extended_lower_bound(inst)
    assert out["lower_bound"] == lower
    assert out["gap"] == round((out["length"] - lower) / lower, 4)
    assert main(["plan", SAES, path, "--satisficing"]) == 0
    text = capsys.readouterr().out
    assert f"lower bound {lower}, gap {100 * out['gap']:.1f}%" in text
    assert "saes_bound.lp, search guidance saes_heuristic.lp (" in text
    if out["length"] == lower:
        assert "optimal plan (proven: its length is the lower bound)" in text
    else:
        assert not text.lstrip().startswith("optimal")


def test_no_plan_up_to_the_bound(tmp_path: Path) -> None:
    (inst,) = extended_instances(4, 4, 1, 3)
    opt = A.extended_optimum(inst)
    result = plan(SAES, write(tmp_path, inst), max_horizon=opt - 1)
    assert result.status == "no_plan" and result.exit_status == 1
    assert result.stats["horizons"] == opt  # 0 .. opt-1, each refuted


_LAMP = """#const n = 3.
time(0..n).
{ switch(L,T) } :- lamp(L), time(T), T < n, {read}(L,T).
on(L,T+1) :- switch(L,T).
off(L,T) :- lamp(L), time(T), not on(L,T).
on(L,T+1) :- on(L,T), time(T), T < n.
:- time(T), #count{ L : switch(L,T) } > 1.
:- lamp(L), not on(L,n).
"""


@pytest.mark.parametrize(("read", "underived"), [("off", []), ("of", ["of/2 (lamp.lp:3:1)"])])
def test_no_plan_names_what_is_read_and_never_derived(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], read: str, underived: list[str]
) -> None:
    """A misspelt precondition (`of(L,T)` for `off(L,T)`) leaves no plan at any horizon;
    the answer names the predicate and its rule, and says nothing when the names are right
    (two lamps, one switched a step: no plan in one step either way)."""
    enc = tmp_path / "lamp.lp"
    enc.write_text(_LAMP.replace("{read}", read))
    inst = tmp_path / "two.lp"
    inst.write_text("lamp(a). lamp(b).\n")
    result = plan(str(enc), str(inst), max_horizon=1)
    named = [u.replace(f"{tmp_path}/", "") for u in result.stats["underived"]]
    assert result.status == "no_plan" and named == underived
    assert main(["plan", str(enc), str(inst), "--max-horizon", "1"]) == 1
    out = capsys.readouterr().out
    assert ("note: no rule derives and no fact gives of/2" in out) == bool(underived)


_COUNTER = """#const n = 4.
time(1..n).
{ inc(T) ; dbl(T) } 1 :- time(T).
val(V+1,T) :- inc(T), val(V,T-1).
val(2*V,T) :- dbl(T), val(V,T-1), {read}(T-1).
val(V,T) :- val(V,T-1), time(T), not inc(T), not dbl(T).
armed(T) :- time(T).
armed(0).
val(1,0).
:- goal(G), not val(G,n).
"""


@pytest.mark.parametrize(("read", "length"), [("armed", 2), ("armd", 3)])
def test_a_plan_found_still_names_what_is_read_and_never_derived(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], read: str, length: int
) -> None:
    """A misspelt precondition of one action may leave a plan of the others (1 -> 4 by
    three inc, not inc ; dbl): the plan is right for the program as written, and the note
    says why it is longer than the user expects."""
    enc = tmp_path / "counter.lp"
    enc.write_text(_COUNTER.replace("{read}", read))
    inst = tmp_path / "goal.lp"
    inst.write_text("goal(4).\n")
    result = plan(str(enc), str(inst))
    assert result.solved and result.length == length
    named = [u.replace(f"{tmp_path}/", "") for u in result.stats["underived"]]
    assert named == ([] if read == "armed" else ["armd/1 (counter.lp:5:1)"])
    assert main(["plan", str(enc), str(inst)]) == 0
    out = capsys.readouterr().out
    assert ("note: no rule derives and no fact gives armd/1" in out) == (read == "armd")


_RINGS = """1 { shift(R,P,T) : ring(R), rod(P) } 1 :- steps(N), T = 1..N.
shift(R,T) :- shift(R,_,T).
at(R,P,0) :- start(R,P).
at(R,P,T) :- shift(R,P,T).
at(R,P,T+1) :- at(R,P,T), not shift(R,T+1), not steps(T).
covered(R-1,P,T+1) :- at(R,P,T), not steps(T).
covered(R-1,P,T) :- covered(R,P,T), ring(R).
:- shift(R,P,T), covered(R-1,P,T).
:- shift(R,T), at(R,P,T-1), covered(R,P,T).
:- target(R,P), not at(R,P,N), steps(N).
:- not 1 { at(R,P,T) } 1, ring(R), steps(N), T = 1..N.
"""


def test_a_domain_counted_with_minus_one_is_not_taken_for_time(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rings counted with `R-1` beside `ring(1..2)`, the steps from a fact `steps(3)` (the
    Potassco guide's way with Hanoi): the rings were read as the time steps, and the three
    moves of two rings came out as an "optimal plan of 2 steps". Time read two ways is
    refused, with the predicate whose time argument disagrees, or (time found from the
    sure marks first) the two conventions it makes, with ring/1 named as the steps."""
    enc, inst = tmp_path / "rings.lp", tmp_path / "two.lp"
    enc.write_text(_RINGS)
    inst.write_text("rod(l;m;r).\nring(1..2).\nstart(1..2,l).\ntarget(1..2,r).\nsteps(3).\n")
    assert main(["plan", str(enc), str(inst)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") <= 1 and "ring/1 taken for the time steps" in err
    assert f"{enc}:" in err


def test_time_out_is_a_status(tmp_path: Path) -> None:
    (inst,) = extended_instances(8, 12, 1, 1)
    result = plan(SAES, write(tmp_path, inst), timeout=0.5)
    assert result.status == "timeout" and result.exit_status == 3


# ---------------------------------------------------------------------------------------------
# other people's encodings, one-shot and multi-shot


@pytest.mark.parametrize(
    ("encoding", "instance", "length"),
    [
        ("gripper_exceptions.lp", "gripper_instance.lp", 5),
        ("blocks_strongneg.lp", "blocks_instance.lp", 2),
        ("lift_aggregate.lp", "lift_instance.lp", 6),
    ],
)
@pytest.mark.parametrize("mode", ["restart", "incremental"])
def test_corpus_encodings_plan(encoding: str, instance: str, length: int, mode: str) -> None:
    result = plan(str(CORPUS / encoding), str(CORPUS / instance), mode=mode)
    assert result.solved and result.optimal and result.length == length


def test_a_multishot_encoding_plans_as_written(tmp_path: Path) -> None:
    for inst in extended_instances(3, 4, 3, 31):
        path = write(tmp_path, inst)
        one = plan(SAES, path)
        for mode in ("incremental", "restart"):
            multi = plan(str(GEN / "saes.incremental.lp"), path, mode=mode)
            assert multi.length == one.length
            assert replay(inst, multi).ok


# ---------------------------------------------------------------------------------------------
# the command line


def run_cli(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_json_output_and_exit_status(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (inst,) = extended_instances(3, 4, 1, 4)
    code, out, _ = run_cli(["plan", SAES, write(tmp_path, inst), "--json"], capsys)
    data = json.loads(out)
    assert code == 0
    assert set(data) >= {"status", "optimal", "length", "plan", "stats"}
    assert set(data["stats"]) >= {"ground_s", "solve_s", "total_s", "horizons"}
    assert data["status"] == "solved" and data["length"] == A.extended_optimum(inst)
    step = data["plan"][0]
    assert set(step) == {"step", "action", "args"} and all(isinstance(a, int) for a in step["args"])


def test_macro_steps_carry_their_expansion_in_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (inst,) = extended_instances(4, 4, 1, 9)
    code, out, _ = run_cli(["plan", str(GEN / "maes.lp"), write(tmp_path, inst), "--json"], capsys)
    steps = json.loads(out)["plan"]
    macros = [s for s in steps if "expands_to" in s]
    assert code == 0 and macros
    assert all({"action", "args"} == set(e) for s in macros for e in s["expands_to"])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["plan", "nope.lp", "x.lp"], "nope.lp: no such encoding"),
        (["plan", SAES, str(CORPUS / "gripper_instance.lp")], "the encoding reads"),
        (["plan", STANDARD, str(CORPUS / "blocks_instance.lp")], "the encoding reads"),
        (["plan", SAES, "x.lp", "--start-horizon", "soon"], "--start-horizon takes a number"),
        (["plan", SAES, "x.lp", "--const", "span"], "--const takes NAME=VALUE"),
    ],
)
def test_bad_input_is_one_line(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    (tmp_path / "x.lp").write_text("time(0..timemax). #const timemax = 1.")
    args = [str(tmp_path / a) if a == "x.lp" else a for a in args]
    code, _, err = run_cli(args, capsys)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_an_unknown_option_names_the_command(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as caught:
        main(["plan", SAES, "x.lp", "--bogus"])
    err = capsys.readouterr().err.splitlines()
    assert caught.value.code == 2
    assert err == [
        "macrogen plan: error: unrecognized arguments: --bogus (see macrogen plan --help)"
    ]


def test_syntax_error_gives_clingo_location(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.lp"
    bad.write_text("p(X :- q.\n")
    code, _, err = run_cli(["plan", str(bad), str(CORPUS / "gripper_instance.lp")], capsys)
    assert code == 2 and err.startswith(f"{bad}:1:5: syntax error")


def test_unknown_mode_is_a_usage_error() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "macrogen", "plan", SAES, "x.lp", "--mode", "sometimes"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2 and "invalid choice: 'sometimes'" in done.stderr
    assert "Traceback" not in done.stderr


def test_a_constant_for_the_horizon_is_refused(tmp_path: Path) -> None:
    (inst,) = extended_instances(3, 4, 1, 4)
    with pytest.raises(InputError):
        plan(SAES, write(tmp_path, inst), constants={"timemax": "3"})


def test_an_instance_whose_intervals_would_fill_memory_is_refused_before_grounding(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Any domain's instance: `more(1..big, 1..10)` with a large constant is counted from the
    interval bounds (with the values of --const) and refused at its statement, before clingo
    grounds it; the same file with the constant set small plans."""
    text = (CORPUS / "blocks_instance.lp").read_text()
    inst = tmp_path / "wide.lp"
    inst.write_text(text + "\n#const big = 3000000.\n  more(1..big, 1..10).\n")
    line = len(text.splitlines()) + 3
    code, out, err = run_cli(["plan", str(CORPUS / "blocks_strongneg.lp"), str(inst)], capsys)
    assert code == 2 and out == "" and len(err.splitlines()) == 1
    assert err.startswith(f"{inst}:{line}:3: the intervals of this file make 30,000,0")
    assert "(the interval 1..big alone has 3,000,000 elements)" in err
    found = plan(str(CORPUS / "blocks_strongneg.lp"), str(inst), constants={"big": "3"})
    assert found.status.value == "solved"


@settings(max_examples=25, deadline=None)
@given(
    st.lists(
        st.lists(st.tuples(st.integers(-3, 6), st.integers(-3, 6)), min_size=1, max_size=3),
        min_size=1,
        max_size=4,
    )
)
def test_the_count_of_intervals_is_the_atoms_clingo_grounds(
    facts: list[list[tuple[int, int]]],
) -> None:
    """Oracle: clingo's own grounding of the facts (each fact a distinct predicate, so no atom
    is counted twice)."""
    import clingo
    import clingo.ast

    from macrogen.asp.intervals import count_intervals

    text = "".join(
        f"p{k}({','.join(f'{lo}..{hi}' for lo, hi in fact)})." for k, fact in enumerate(facts)
    )
    statements: list[clingo.ast.AST] = []
    clingo.ast.parse_string(text, statements.append)
    count = count_intervals(statements, [])
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], text)
    ctl.ground([("base", [])])
    assert count is not None and count.atoms == len(ctl.symbolic_atoms)


@pytest.mark.parametrize("command", ["check", "suggest"])
def test_check_and_suggest_refuse_intervals_that_would_fill_memory(
    command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The commands that ground instances themselves refuse the same file at the same place,
    before their own reading would have let clingo ground it."""
    text = (CORPUS / "blocks_instance.lp").read_text()
    inst = tmp_path / "wide.lp"
    inst.write_text(text + "\nextra(1..2000000000).\n")
    enc = str(CORPUS / "blocks_strongneg.lp")
    args = {
        "check": ["check", enc, enc, "--instances", str(inst)],
        "suggest": ["suggest", enc, "--ground-on", str(inst)],
    }[command]
    code, _, err = run_cli(args, capsys)
    line = len(text.splitlines()) + 2
    assert code == 2 and len(err.splitlines()) == 1, err
    assert err.startswith(f"{inst}:{line}:1: the intervals of this file make 2,000,000,0")


LAST_STEP = """#const n=6.
time(0..n).
next(1,2). next(2,3). next(3,4). next(4,5).
{ go(P,Q,T) : next(P,Q) } 1 :- time(T), T < n.
:- go(P,Q,T), not at(P,T).
at(Q,T+1) :- go(P,Q,T).
at(P,T+1) :- at(P,T), time(T), T < n, not go(P,_,T).
at(1,0).
:- time(T), not time(T+1), not at(4,T).
"""


def _clingo_least_horizon(text: str, const: str, most: int = 10) -> int:
    """The oracle: clingo alone, one-shot, the horizon constant raised until a model exists."""
    import clingo

    for h in range(most + 1):
        ctl = clingo.Control(["-c", f"{const}={h}", "--warn=none"])
        ctl.add("base", [], text)
        ctl.ground([("base", [])])
        if ctl.solve().satisfiable:
            return h
    raise AssertionError("no model up to the bound")


@pytest.mark.parametrize(
    "text",
    [
        LAST_STEP,  # the goal at the step that has no successor
        LAST_STEP.replace("time(T), T < n.\n:- go", "time(T), time(T+1).\n:- go"),
    ],
)
def test_an_encoding_that_asks_for_the_last_step_is_solved_in_restart_mode(
    text: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: `not time(T+1)` (and `time(T+1)` in a choice rule) means "the last
    step" in the one-shot program; the multi-shot form grounded it with the time facts of the
    whole range, found a plan of 0 steps, and its replay failed (exit 5). The incremental
    engine now refuses such a literal and the restart engine solves it as written."""
    enc = tmp_path / "last.lp"
    enc.write_text(text)
    empty = tmp_path / "i.lp"
    empty.write_text("")
    code, out, _ = run_cli(["plan", str(enc), str(empty)], capsys)
    assert code == 0, out
    first, second = out.splitlines()[:2]
    assert first.startswith(f"restart mode, not incremental: {enc}:")
    assert "asks whether a later time step exists" in first
    assert second.startswith(f"optimal plan of {_clingo_least_horizon(text, 'n')} steps")


def test_an_encoding_that_holds_its_instance_plans_alone(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A probe had to pass an empty instance file: `plan` took one or more. Oracle: the
    counter 1 -> 2 -> 3 needs two increments."""
    from macrogen.cli import main

    enc = tmp_path / "all.lp"
    enc.write_text(
        "#const horizon=3.\ntime(0..horizon).\nval(1,0).\n"
        "{ inc(T) } :- time(T), T < horizon.\n"
        "val(V+1,T+1) :- inc(T), val(V,T).\n"
        "val(V,T+1) :- val(V,T), time(T), T < horizon, not inc(T).\n"
        ":- not val(3,horizon).\n"
    )
    assert main(["plan", str(enc)]) == 0
    assert "optimal plan of 2 steps" in capsys.readouterr().out


def test_an_embedded_script_is_refused_at_its_place(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: `#script (python)` in an encoding gave "syntax error" with no
    place (the safety check grounded it) and `plan` "clingo cannot read this file"."""
    enc = tmp_path / "s.lp"
    enc.write_text(
        "#const horizon=2.\ntime(0..horizon).\nval(1,0).\n"
        "#script (python)\ndef f(): return 1\n#end.\n"
        "{ inc(T) } :- time(T), T < horizon.\n"
        "val(V+1,T+1) :- inc(T), val(V,T).\n"
        "val(V,T+1) :- val(V,T), time(T), T < horizon, not inc(T).\n"
        ":- not val(2,horizon).\n"
    )
    assert main(["parse", str(enc)]) == 0  # the schemas do not need the script
    capsys.readouterr()
    code = main(["plan", str(enc)])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith(f"{enc}:4:") and len(err.strip().splitlines()) == 1, err


def test_idle_steps_between_actions_are_said(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: "optimal plan of 3 steps" listed steps 0, 2 and 3; an idle step
    the encoding asks for (no two incs in a row) took a time point of its own."""
    enc = tmp_path / "gap.lp"
    enc.write_text(
        "#const horizon=3.\ntime(0..horizon).\nval(1,0).\n"
        "{ inc(T) } :- time(T), T < horizon.\n:- inc(T), inc(T+1).\n"
        "val(V+1,T+1) :- inc(T), val(V,T).\n"
        "val(V,T+1) :- val(V,T), time(T), T < horizon, not inc(T).\n"
        ":- not val(3,horizon).\n"
    )
    assert main(["plan", str(enc)]) == 0
    out = capsys.readouterr().out
    assert "optimal plan of 2 steps" in out and "1 idle step between them" in out, out
