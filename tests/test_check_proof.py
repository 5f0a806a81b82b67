"""Tests of the symbolic check and the three verdicts (macrogen.check.proof, entail, names,
the exhaustive walk)."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from macrogen.asp import parse_program
from macrogen.check import check
from macrogen.check.entail import entails, static_rules
from macrogen.check.macromaps import macro_maps
from macrogen.check.names import infer_sequence
from macrogen.check.proof import ProofReport, ProofStatus, prove
from macrogen.check.report import Verdict
from macrogen.domains.articulated import initial_state, read_instance, successors
from macrogen.errors import SpecError
from macrogen.model import Atom, BodyLit, Cmp, Domain, Lit, Var
from macrogen.parse import load_domain, read_domain_text
from macrogen.pipeline import compile_macros
from macrogen.spec import macro_directives

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "check"
SAES = str(ROOT / "encodings" / "base" / "saes.lp")
MAES = str(ROOT / "encodings" / "generated" / "maes.lp")
THREE = str(DATA / "three_links.lp")
CORPUS = DATA / "corpus"
STUDY = ROOT.parent / "shared" / "study" / "encodings"
SIMPLE = ["move_link_to_central", "take_links_to_move", "changeAngle", "release_links"]
TAKE_RULE = (
    "{ take_changeAngle_release(L1,L2,J,A1,A2,G1,G2,T) } :- connected(J,L1), connected(J,L2), "
    "L1 != L2, gripper(G1), gripper(G2), G1 != G2, next_angle(A1,A2), time(T), T < timemax, "
    "in_centre(J,T), free(G1,T), free(G2,T), hasAngle(L1,A2,T), not in_hand(L1,T), "
    "not in_hand(L2,T)."
)


def _prove_text(base: Domain, text: str, name: str = "macros.lp") -> ProofReport:
    """The symbolic check of a macro encoding given as text (its %@macro directives, else
    the sequences its macros' names say)."""
    macro = read_domain_text(text, name)
    base_actions = {a.name: a.arity for a in base.actions}
    actions = {a.name: a.arity for a in macro.actions}
    from macrogen.asp import parse_sources

    directives = macro_directives(parse_sources([(name, text)]))
    maps = macro_maps(base, base_actions, actions, directives, None, macro)
    kept = [a for a in base_actions if actions.get(a) == base_actions[a]]
    return prove(base, macro, maps, kept)


@pytest.fixture(scope="module")
def saes() -> Domain:
    return load_domain([SAES])


# ---------------------------------------------------------------------------------------------
# PROVED


def test_the_published_macros_over_saes_are_proved(saes: Domain) -> None:
    report = _prove_text(saes, Path(MAES).read_text())
    assert report.status is ProofStatus.PROVED and not report.program
    assert [(m.name, m.kind, m.status) for m in report.macros] == [
        ("linkToCentralTake", "macro", ProofStatus.PROVED),
        ("changeAngle_release", "macro", ProofStatus.PROVED),
        ("take_changeAngle_release", "macro", ProofStatus.PROVED),
        *((a, "kept", ProofStatus.PROVED) for a in SIMPLE),
    ]


def test_sequences_inferred_from_the_macros_names_are_proved(saes: Domain) -> None:
    """maes.lp without its %@macro directives: a hand-written encoding of the published
    macros; their names say their sequences, the composer the bindings."""
    text = "\n".join(ln for ln in Path(MAES).read_text().splitlines() if "%@macro" not in ln)
    report = _prove_text(saes, text)
    assert report.status is ProofStatus.PROVED


# The done-criterion of the checker (no mutant PROVED unless it is equivalent) is
# tests/test_check.py::test_mutant_sweep_kills_every_mutant_that_is_not_equivalent: the sweep
# proves each of the 26 mutants of one macro with this checker and compares with instances.


@pytest.mark.parametrize(
    ("encoding", "spec"),
    [("gripper_exceptions", "gripper"), ("lift_aggregate", "lift"), ("blocks_strongneg", "blocks")],
)
def test_composed_corpus_macros_are_proved(encoding: str, spec: str) -> None:
    base = str(CORPUS / f"{encoding}.lp")
    text = compile_macros(base, str(CORPUS / f"{spec}.macros")).text()
    report = _prove_text(load_domain([base]), text)
    assert report.status is ProofStatus.PROVED, [d.text for d in report.differences()]


# ---------------------------------------------------------------------------------------------
# differences, named


def test_a_macro_that_escapes_a_concurrency_aggregate_is_not_proved() -> None:
    base = str(CORPUS / "gripper_exceptions.lp")
    text = compile_macros(base, str(CORPUS / "gripper.macros")).text()
    assert text.count("; pgd(_,_,_,_,T) }") == 1
    report = _prove_text(load_domain([base]), text.replace("; pgd(_,_,_,_,T) }", "}"))
    assert report.status is ProofStatus.NOT_PROVED
    (d,) = report.program
    assert "counts the steps of pgd but not pgd" in d.text


_COUNTER = """#const horizon=3.
time(1..horizon).
{ inc(T) ; dbl(T) } 1 :- time(T).
val(V+1,T) :- inc(T), val(V,T-1).
val(2*V,T) :- dbl(T), val(V,T-1).
val(V,T) :- val(V,T-1), time(T), not inc(T), not dbl(T).
val(1,0).
"""

_DELETE_RULE = "inc_dbl__del_val(X1_,T) :- inc_dbl(T), val(X1_,T-1), not inc_dbl__val_3(X1_,T)."


def test_a_delete_through_an_own_auxiliary_and_a_split_choice_are_proved(
    tmp_path: Path,
) -> None:
    """Found by a probe: a choice over two actions is written as one choice rule each and a
    bound (`:- #count{ inc : inc(T); dbl : dbl(T); inc_dbl : .. } > 1`), and the macro deletes
    every value but the one it adds through `inc_dbl__del_val`: the check read the bound, the
    frame's new exception and the auxiliary's rule as differences (NOT PROVED) where there
    were none. Each is read as what it stands for; a changed auxiliary is still found."""
    base = tmp_path / "counter.lp"
    base.write_text(_COUNTER)
    spec = tmp_path / "m.macros"
    spec.write_text("macro inc_dbl = inc ; dbl.\n")
    text = compile_macros(str(base), str(spec)).text()
    assert _DELETE_RULE in text
    report = _prove_text(load_domain([str(base)]), text)
    assert report.status is ProofStatus.PROVED and report.program == (), report.differences()
    # the delete no longer spares the value the macro adds: a difference, named as a delete
    mutant = _prove_text(
        load_domain([str(base)]),
        text.replace(_DELETE_RULE, _DELETE_RULE.replace(", not inc_dbl__val_3(X1_,T)", "")),
    )
    assert mutant.status is ProofStatus.NOT_PROVED
    assert any(d.kind == "delete" for d in mutant.differences()), mutant.differences()


def test_a_changed_static_rule_is_not_proved(saes: Domain) -> None:
    text = Path(MAES).read_text()
    old = "far_side(L,L1,L2) :- connected(J,L1), connected(J,L2), L1 > L2, link(L), L > L1."
    assert text.count(old) == 1
    report = _prove_text(saes, text.replace(old, old.replace("L > L1", "L >= L1")))
    assert report.status is ProofStatus.NOT_PROVED
    assert [d.side for d in report.program] == ["lacks", "has"]
    assert "L > L1" in report.program[0].text and "L >= L1" in report.program[1].text


def test_static_conditions_equal_by_entailment(tmp_path: Path) -> None:
    """A hand-written macro with a redundant static condition (implied through a static rule
    of the encoding) is its composition: clingo decides the entailment."""
    rule = "linked(J,L) :- connected(J,L).\n"
    base = tmp_path / "saes_linked.lp"
    base.write_text(rule + Path(SAES).read_text())
    text = Path(MAES).read_text()
    assert text.count(TAKE_RULE) == 1
    extra = TAKE_RULE.replace(
        "connected(J,L2), L1 != L2", "connected(J,L2), linked(J,L1), L1 != L2"
    )
    report = _prove_text(load_domain([str(base)]), rule + text.replace(TAKE_RULE, extra))
    proof = report.of("take_changeAngle_release")
    assert proof is not None and proof.status is ProofStatus.PROVED
    assert proof.notes == ("static conditions equal by entailment (clingo)",)


# ---------------------------------------------------------------------------------------------
# EQUIVALENT ON REACHABLE STATES, exhaustive


def _reachable(instance: str) -> int:
    """The number of reachable states, by the domain's Python simulator (no clingo)."""
    inst = read_instance(instance)
    seen = {initial_state(inst)}
    frontier = list(seen)
    while frontier:
        frontier = [s2 for s in frontier for _, _, s2 in successors(inst, s) if s2 not in seen]
        frontier = list(dict.fromkeys(frontier))
        seen.update(frontier)
    return len(seen)


def test_dropped_free_mutant_is_equivalent_on_reachable_states(tmp_path: Path) -> None:
    """take_changeAngle_release without free(G1), free(G2): not the composition of its steps,
    but no reachable state tells (the grippers are free exactly when nothing is in hand); a
    state targeted at the missing literal does."""
    text = Path(MAES).read_text()
    mutant = tmp_path / "dropped_free.lp"
    mutant.write_text(text.replace(TAKE_RULE, TAKE_RULE.replace(" free(G1,T), free(G2,T),", "")))
    report = check(SAES, str(mutant), [THREE], depth=None, max_states=1000, plan_level=False)
    assert report.verdict is Verdict.REACHABLE and report.exit_status == 4
    assert report.exhaustive and report.status == "equivalent"
    cov = report.instances[0].coverage
    assert cov.visited == cov.reachable == _reachable(THREE) == 384
    proof = report.proof.of("take_changeAngle_release")
    assert proof is not None and proof.status is ProofStatus.NOT_PROVED
    texts = [d.text for d in proof.differences]
    for g in ("G1", "G2"):
        assert f"the macro lacks the precondition free({g}) of take_links_to_move (step 1)" in texts
    assert report.differences == report.unreachable > 0
    witness = report.counterexamples[0]
    assert witness.reachable is False and witness.origin.startswith("targeted at 'free(G")
    assert "free(0) does not hold" in witness.parted or "free(1) does not hold" in witness.parted


def test_the_budget_makes_a_sample_and_says_so() -> None:
    report = check(SAES, MAES, [THREE], depth=None, max_states=50, plan_level=False)
    cov = report.instances[0].coverage
    assert cov.stopped == "budget" and cov.reachable is None and cov.visited == 51
    assert not report.exhaustive and report.verdict is Verdict.PROVED


# ---------------------------------------------------------------------------------------------
# sequences from names


ACTIONS = ["move_link_to_central", "take_links_to_move", "changeAngle", "release_links"]


@pytest.mark.parametrize(
    ("name", "sequence"),
    [
        ("take_changeAngle_release", ["take_links_to_move", "changeAngle", "release_links"]),
        ("linkToCentralTake", ["move_link_to_central", "take_links_to_move"]),
        ("changeAngle_release", ["changeAngle", "release_links"]),
        ("changeAngle_changeAngle", ["changeAngle", "changeAngle"]),
    ],
)
def test_sequences_from_names(name: str, sequence: list[str]) -> None:
    assert infer_sequence(name, ACTIONS) == sequence


@pytest.mark.parametrize(
    ("name", "why"),
    [
        ("linkToCentral_Grasp", "'grasp' matches no action of the base"),
        ("to_release", "'to' matches several actions (move_link_to_central, take_links_to_move)"),
        ("changeAngle", "it names one action only"),
    ],
)
def test_names_that_say_no_sequence(name: str, why: str) -> None:
    with pytest.raises(SpecError, match=why.replace("(", r"\(").replace(")", r"\)")):
        infer_sequence(name, ACTIONS)


# ---------------------------------------------------------------------------------------------
# entailment: sound on every instance (brute force over small fact bases)

RULES = "r(X,Y) :- p(X,Z), p(Z,Y).\n"
V = ["A", "B", "C"]


def _lits() -> st.SearchStrategy[list[BodyLit]]:
    var = st.sampled_from(V).map(Var)
    atom = st.one_of(
        st.builds(lambda x, y: Lit(Atom("p", (x, y))), var, var),
        st.builds(lambda x, y: Lit(Atom("r", (x, y))), var, var),
        st.builds(lambda x: Lit(Atom("q", (x,))), var),
        st.builds(lambda x, y: Cmp("!=", x, y), var, var),
    )
    return st.lists(atom, max_size=3)


def _holds(
    lits: list[BodyLit], facts: set[tuple[str, tuple[int, ...]]], env: dict[str, int]
) -> bool:
    for b in lits:
        if isinstance(b, Cmp):
            if env[b.left.name] == env[b.right.name]:  # type: ignore[union-attr]
                return False
        else:
            assert isinstance(b, Lit)
            key = (b.atom.pred, tuple(env[a.name] for a in b.atom.args))  # type: ignore[union-attr]
            if key not in facts:
                return False
    return True


def _closure(p: set[tuple[int, int]], q: set[int]) -> set[tuple[str, tuple[int, ...]]]:
    facts = {("p", t) for t in p} | {("q", (x,)) for x in q}
    facts |= {("r", (x, y)) for x, z in p for z2, y in p if z == z2}
    return facts


@given(
    premise=_lits(),
    conclusion=_lits(),
    fixed=st.sets(st.sampled_from(V)),
    p=st.sets(st.tuples(st.integers(0, 2), st.integers(0, 2)), max_size=6),
    q=st.sets(st.integers(0, 2), max_size=3),
)
def test_entailment_is_sound(
    premise: list[BodyLit],
    conclusion: list[BodyLit],
    fixed: set[str],
    p: set[tuple[int, int]],
    q: set[int],
) -> None:
    """When clingo says the premise entails the conclusion, then on this fact base every
    value of the fixed variables that satisfies the premise (for some value of its other
    variables) satisfies the conclusion (for some value of its own)."""
    # the premise's and the conclusion's other variables are their own
    conclusion = [_rename_free(b, fixed) for b in conclusion]
    if not entails(premise, conclusion, fixed, RULES):
        return
    facts = _closure(p, q)
    names = sorted(fixed | {v for b in premise for v in _vars(b)})
    own = sorted({v for b in conclusion for v in _vars(b)} - fixed)
    for values in itertools.product(range(3), repeat=len(names)):
        env = dict(zip(names, values, strict=True))
        if not _holds(premise, facts, env):
            continue
        assert any(
            _holds(conclusion, facts, {**env, **dict(zip(own, more, strict=True))})
            for more in itertools.product(range(3), repeat=len(own))
        ), (premise, conclusion, fixed, env)


def _vars(b: BodyLit) -> list[str]:
    if isinstance(b, Cmp):
        return [b.left.name, b.right.name]  # type: ignore[union-attr]
    assert isinstance(b, Lit)
    return [a.name for a in b.atom.args]  # type: ignore[union-attr]


def _rename_free(b: BodyLit, fixed: set[str]) -> BodyLit:
    def one(v: Var) -> Var:
        return v if v.name in fixed else Var(f"{v.name}2")

    if isinstance(b, Cmp):
        return Cmp(b.op, one(b.left), one(b.right))  # type: ignore[arg-type]
    assert isinstance(b, Lit)
    return Lit(Atom(b.atom.pred, tuple(one(a) for a in b.atom.args)))  # type: ignore[arg-type]


def test_entailment_through_a_rule() -> None:
    a, b, c = Var("A"), Var("B"), Var("C")
    chain = [Lit(Atom("p", (a, b))), Lit(Atom("p", (b, c)))]
    assert entails(chain, [Lit(Atom("r", (a, c)))], {"A", "C"}, RULES)
    assert not entails([Lit(Atom("r", (a, c)))], chain, {"A", "B", "C"}, RULES)
    assert entails([*chain, Cmp("!=", a, c)], [Cmp("!=", c, a)], {"A", "C"}, RULES)
    assert not entails(chain, [Cmp("!=", a, c)], {"A", "C"}, RULES)


def test_static_rules_are_the_positive_ones() -> None:
    domain = read_domain_text(
        "t(X) :- u(X), v(X).\nw(X) :- u(X), not v(X).\nz(X) :- u(X), X > 1.\n"
        "{ a(X,T) } :- u(X), time(T), T < n, f(X,T).\nf(X,T+1) :- a(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < n.\n",
        "enc.lp",
    )
    assert static_rules(domain) == "t(X) :- u(X), v(X).\n"


# ---------------------------------------------------------------------------------------------
# the study's own files


@pytest.mark.skipif(not STUDY.is_dir(), reason="the study's files are not in ../shared/study")
def test_the_studys_linkToCentral_Grasp_is_not_proved(tmp_path: Path) -> None:
    """The study's hand-written MAES against its SAES: linkToCentral_Grasp tests
    ``not in_centre(J1)`` on a joint that it does not centre (J2)."""
    base_file = str(STUDY / "saes_encoding_only_single.asp")
    macro_file = str(STUDY / "maes_encoding_only_macros.asp")
    spec = Path(__file__).parent / "data" / "dialects" / "study.macros"
    base, macro = load_domain([base_file]), load_domain([macro_file])
    actions = {a.name: a.arity for a in macro.actions}
    directives = macro_directives(parse_program([macro_file]))
    base_actions = {a.name: a.arity for a in base.actions}
    maps = macro_maps(base, base_actions, actions, directives, str(spec), macro, True)
    report = prove(base, macro, maps, [])
    proof = report.of("linkToCentral_Grasp")
    assert proof is not None and proof.status is ProofStatus.NOT_PROVED
    texts = [d.text for d in proof.differences]
    assert any(
        "lacks the negative precondition not in_centre(J2) of move_link_to_central" in t
        for t in texts
    ), texts
    assert any("has the negative precondition not in_centre(J1)" in t for t in texts), texts


# ---------------------------------------------------------------------------------------------
# a hand-written macro's own helpers (renamed, fewer arguments) against the composition's

HELPERS = DATA / "helpers"
DIAL = str(HELPERS / "dial.lp")
DIAL_SPEC = str(HELPERS / "turn_lock.macros")


def _dial_check(macro_file: str) -> tuple[int, list[str]]:
    report = check(DIAL, macro_file, [str(HELPERS / "dial_inst.lp")], spec=DIAL_SPEC, depth=3)
    proof = report.proof.of("turn_lock")
    assert proof is not None
    return report.exit_status, list(proof.notes) + [d.text for d in proof.differences]


def test_a_renamed_projected_helper_is_proved() -> None:
    """good(A,B,T) for the composition's turn_lock__ok_1(D,A,B,A,B,T): PROVED, and the
    instances (clingo on both encodings) agree."""
    status, texts = _dial_check(str(HELPERS / "dial_macros.lp"))
    assert status == 0, texts
    assert any("helper good/3 read as turn_lock__ok_1/6" in t for t in texts), texts


def test_a_renamed_helper_with_another_body_is_not_proved_and_found_different() -> None:
    status, texts = _dial_check(str(HELPERS / "dial_macros_skip.lp"))
    assert status == 1, texts  # a reachable state shows it: 0 -> 2 in one turn
    assert not any("read as" in t for t in texts)
    assert any("has the auxiliary rule good(A,B,T)" in t and "B = A+2" in t for t in texts)


@pytest.mark.parametrize(
    "change",
    [
        # a rule that is not the macro's derives the helper too: it may not be read as one
        ("", "good(0,2,T) :- time(T).\n"),
        # the constraint reads the helper's arguments the other way round
        (":- turn_lock(D,A,B,T), not good(A,B,T).", ":- turn_lock(D,A,B,T), not good(B,A,T)."),
        # the helper is another arity's too
        ("", "good(0,T) :- time(T).\n"),
    ],
)
def test_a_helper_that_is_not_the_compositions_is_not_read_as_it(
    tmp_path: Path, change: tuple[str, str]
) -> None:
    text = Path(HELPERS / "dial_macros.lp").read_text()
    old, new = change
    assert old in text
    text = text.replace(old, new) if old else text + new
    out = tmp_path / "macros.lp"
    out.write_text(text)
    status, texts = _dial_check(str(out))
    assert status != 0 and not any("read as" in t for t in texts), texts


@pytest.mark.skipif(not STUDY.is_dir(), reason="the study's files are not in ../shared/study")
def test_the_studys_rotation_macro_with_its_own_helper_name_reads_as_composed(
    tmp_path: Path,
) -> None:
    """changeAngle ; release composed over the study's SAES, then written as by hand: the
    composition's changeAngle_release__ok_1/12 as rot_ok/5 (without the macro's arguments).
    The renamed helper changes nothing in the symbolic check (the composed text itself is not
    proved: the study's `affected` helper of the far side is read as a conditional effect of
    the macro, not of the composition); a helper with another body differs."""
    import re

    base_file = str(STUDY / "saes_encoding_only_single.asp")
    spec = tmp_path / "one.macros"
    spec.write_text(
        "macro changeAngle_release(L1,L2,J,G1,G2,A1,A2) =\n"
        "    changeAngle(L1,L2,J,A1,A2,G1,G2) ; release_links(L1,L2,J,G1,G2).\n"
    )
    text = compile_macros(base_file, str(spec)).text()
    pattern = r"changeAngle_release__ok_1\(L1,L2,J,G1,G2,A1,A2,([^,]+),([^,]+),([^,]+),([^,]+),T\)"
    renamed, count = re.subn(pattern, r"rot_ok(\1,\2,\3,\4,T)", text)
    assert count >= 5 and "__ok_" not in renamed

    def proof_of(name: str, body: str) -> tuple[list[str], list[str]]:
        out = tmp_path / name
        out.write_text(body)
        macro = load_domain([str(out)])
        base = load_domain([base_file])
        directives = macro_directives(parse_program([str(out)]))
        actions = {a.name: a.arity for a in macro.actions}
        base_actions = {a.name: a.arity for a in base.actions}
        maps = macro_maps(base, base_actions, actions, directives, None, macro)
        proof = prove(base, macro, maps, []).of("changeAngle_release")
        assert proof is not None
        return [d.text for d in proof.differences], list(proof.notes)

    composed, _ = proof_of("composed.lp", text)
    same, notes = proof_of("same.lp", renamed)
    assert same == composed and any("helper rot_ok/5 read as" in n for n in notes), notes
    other, notes = proof_of("other.lp", renamed.replace("A1 < A2.", "A1 < A2, A1 > 0."))
    assert not any("read as" in n for n in notes)
    assert any("rot_ok" in t for t in other) and set(composed) < set(other)


# ---------------------------------------------------------------------------------------------
# an effect written twice: directly and through the base's auxiliary (the study's `affected`)

WHEEL = DATA / "aux_effects"


def test_an_effect_written_twice_is_proved(tmp_path: Path) -> None:
    """The emitter writes spin_jam's conditional add `at(S,Q,T+1)` itself and, for the frame,
    the spin's `shifted(S,Q,T)`, which the base's `at(S,Q,T+1) :- shifted(S,Q,T)` reads as
    the same add: the macro has it twice. Before, NOT PROVED ("the macro has the conditional
    effect ... which the composition does not have"); the instances (every reachable state,
    clingo on both encodings) agree."""
    base = str(WHEEL / "wheel.lp")
    out = tmp_path / "wheel_macros.lp"
    out.write_text(compile_macros(base, str(WHEEL / "wheel.macros")).text())
    inst = [str(WHEEL / "wheel_inst.lp")]
    report = check(base, str(out), inst, depth=None, max_states=2000)
    proof = report.proof.of("spin_jam")
    assert proof is not None and proof.status is ProofStatus.PROVED, proof
    assert any("the macro has it twice" in n for n in proof.notes)
    assert report.verdict is Verdict.PROVED
    assert report.instances[0].coverage.exhaustive


@pytest.mark.skipif(not STUDY.is_dir(), reason="../shared/study is not there")
def test_the_published_rotation_macros_over_the_studys_saes_are_proved(tmp_path: Path) -> None:
    saes = str(STUDY / "saes_encoding_only_single.asp")
    out = tmp_path / "maes.lp"
    out.write_text(compile_macros(saes, str(ROOT / "encodings" / "macros" / "paper.macros")).text())
    inst = [str(STUDY.parent / "instances" / "extended" / "4_4" / "p_4_4-n1.asp")]
    report = check(saes, str(out), inst, depth=1, plan_level=False)
    assert report.proof.status is ProofStatus.PROVED
    assert report.verdict is Verdict.PROVED


def test_two_steps_through_an_effect_auxiliary_are_composed_right(tmp_path: Path) -> None:
    """spin2 = spin ; spin: the first spin's `shifted/3` copied at the macro's step made the
    base's `at(S,Q,T+1) :- shifted(S,Q,T)` add the intermediate place too (before: 36
    differences on the 36 reachable states, a seat in two places). Now only the last step
    that changes `at` keeps its copy; clingo on both encodings agrees on every reachable state
    and on perturbed ones."""
    base = str(WHEEL / "wheel.lp")
    out = tmp_path / "spin2.lp"
    out.write_text(compile_macros(base, str(WHEEL / "spin2.macros")).text())
    inst = [str(WHEEL / "wheel_inst.lp")]
    report = check(base, str(out), inst, depth=None, max_states=2000, perturb=50)
    assert report.differences == 0, report.counterexamples[:1]
    assert report.instances[0].coverage.exhaustive
    assert report.verdict in (Verdict.PROVED, Verdict.REACHABLE)


@pytest.mark.skipif(not STUDY.is_dir(), reason="../shared/study is not there")
def test_two_rotations_over_the_studys_saes_are_composed_right(tmp_path: Path) -> None:
    """The same through the study's `affected`: changeAngle ; changeAngle gave 78
    differences at depth 3 (the first rotation's angles added at the end)."""
    saes = str(STUDY / "saes_encoding_only_single.asp")
    spec = tmp_path / "cc.macros"
    spec.write_text(
        "macro cc(L1,L2,J,A1,A2,A3,G1,G2) = changeAngle(L1,L2,J,A1,A2,G1,G2) ; "
        "changeAngle(L1,L2,J,A3,A1,G1,G2).\n"
    )
    out = tmp_path / "cc.lp"
    out.write_text(compile_macros(saes, str(spec)).text())
    inst = [str(STUDY.parent / "instances" / "extended" / "4_4" / "p_4_4-n1.asp")]
    report = check(saes, str(out), inst, depth=3, perturb=30, plan_level=False)
    assert report.differences == 0, report.counterexamples[:1]
    assert any(m.name == "cc" and m.transitions > 0 for m in report.summaries)


# ---------------------------------------------------------------------------------------------
# a delete that another of the action's deletes covers (`hop = move(B,X) ; move(B,Y)`: the
# composer writes the first move's delete `on(B,D) : D != Y` beside the second's `on(B,_)`)

MOVED_BLOCKS = """\
% Blocks where a move frees the block's old place through moved/2 (own test encoding).
time(0..timemax).
{ move(B,X,T) } :- block(B), place(X), B != X, time(T), T < timemax, not on(_,B,T).
:- move(B,X,T), on(_,X,T), block(X).
on(B,X,T+1) :- move(B,X,T).
moved(B,T) :- move(B,X,T).
on(B,X,T+1) :- on(B,X,T), not moved(B,T), time(T), T < timemax.
:- time(T), #count{ move(B,X) : move(B,X,T) } > 1.
:- goal(B,X), not on(B,X,timemax).
"""
MOVED_INST = """\
#const timemax = 3.
block(a;b;c). place(a;b;c;table).
on(a,table,0). on(b,a,0). on(c,table,0).
goal(a,b). goal(b,c). goal(c,table).
"""


def test_a_delete_covered_by_another_is_proved(tmp_path: Path) -> None:
    """Before, NOT PROVED: "the macro lacks the delete on(B,D2_1) : D2_1 != Y of the
    composition", which the composition's `on(B,_)` deletes too (the same atoms go, as a
    frame exception or a strong negation alike). clingo on both encodings agrees on every
    reachable state."""
    base = tmp_path / "blocks.lp"
    base.write_text(MOVED_BLOCKS)
    inst = tmp_path / "inst.lp"
    inst.write_text(MOVED_INST)
    spec = tmp_path / "hop.macros"
    spec.write_text("macro hop(B,X,Y) = move(B,X) ; move(B,Y).\n")
    out = tmp_path / "hop.lp"
    out.write_text(compile_macros(str(base), str(spec)).text())
    report = check(str(base), str(out), [str(inst)], depth=None, max_states=2000, perturb=30)
    proof = report.proof.of("hop")
    assert proof is not None and proof.status is ProofStatus.PROVED, proof
    assert report.differences == 0 and report.instances[0].coverage.exhaustive
    assert report.verdict is Verdict.PROVED
    # over the guide-style blocks with choice inertia, the delete is no difference either
    guide = ROOT / "tests" / "data" / "dialects" / "guide"
    out.write_text(compile_macros(str(guide / "choice_inertia.lp"), str(spec)).text())
    base_d = load_domain([str(guide / "choice_inertia.lp")])
    texts = [d.text for d in _prove_text(base_d, out.read_text(), str(out)).of("hop").differences]
    assert texts and not any("delete" in t for t in texts), texts


def test_a_delete_is_covered_only_by_one_without_condition_over_the_same_atoms() -> None:
    from macrogen.check.sides import _subsumed
    from macrogen.model import WILD, ActionSchema, Effect

    b, d, y = Var("B"), Var("D"), Var("Y")

    def deletes(*effects: Effect) -> set[int]:
        return _subsumed(ActionSchema("hop", ("B", "X", "Y"), delete=effects))

    narrow = Effect(Atom("on", (b, d)), (Cmp("!=", d, y),))
    assert deletes(narrow, Effect(Atom("on", (b, WILD)))) == {0}
    assert deletes(Effect(Atom("on", (b, Var("Z")))), narrow) == {1}  # its own variable
    # a condition, another key, a parameter where the other has its own, another predicate
    assert deletes(narrow, Effect(Atom("on", (b, WILD)), (Lit(Atom("p", (b,))),))) == set()
    assert deletes(narrow, Effect(Atom("on", (y, WILD)))) == set()
    assert deletes(narrow, Effect(Atom("on", (b, y)))) == set()
    assert deletes(narrow, Effect(Atom("on", (b, WILD), neg=True))) == set()
    # two that cover each other: the later goes, one stays
    assert deletes(Effect(Atom("on", (b, WILD))), Effect(Atom("on", (b, Var("Z"))))) == {1}
