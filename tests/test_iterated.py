"""Iterated macros (``a^k``, ``(a ; b)^k``): expanded by the macro language into the plain
sequence, composed by the same formulas, and, in clingo, the transitions of ``k`` applications.

Oracles: the written-out sequence (parsed and composed), the Python simulator of the domain
(every sequence of simple actions it allows, from a random state), and ``macrogen check``.
"""

from __future__ import annotations

import functools
import itertools
from pathlib import Path

import clingo
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from macrogen.check import check
from macrogen.check.report import Verdict
from macrogen.compose import compose_all
from macrogen.domains.articulated import ExtendedInstance, initial_state, successors, write_instance
from macrogen.domains.articulated.states import ExtendedState
from macrogen.emit import emit
from macrogen.errors import CompositionError, SpecError
from macrogen.parse import load_domain
from macrogen.pipeline import compile_macros
from macrogen.spec import parse_spec

ROOT = Path(__file__).resolve().parent.parent
SAES = str(ROOT / "encodings" / "base" / "saes.lp")
ACTIONS = ("move_link_to_central", "take_links_to_move", "changeAngle", "release_links")
SESSION = "(move_link_to_central ; take_links_to_move ; changeAngle^{k} ; release_links)"


@pytest.fixture(scope="module")
def saes():  # type: ignore[no-untyped-def]
    return _saes()


@functools.cache
def _saes():  # type: ignore[no-untyped-def]
    return load_domain(SAES)


def _steps(text: str) -> list[tuple[str, object]]:
    (spec,) = parse_spec(text, "t.macros")
    return [(s.action, s.args) for s in spec.steps]


# ---------------------------------------------------------------------------------------------
# the language: a^k is the sequence written out


# a sequence of the macro language and its written-out form, nested groups and powers included
_leaf = st.sampled_from(["a", "b(X)", "c(X,_)", "d(1,Y)"]).map(lambda s: (s, [s]))


def _combine(children: st.SearchStrategy) -> st.SearchStrategy:  # type: ignore[type-arg]
    def group(items: list[tuple[str, list[str]]], k: int) -> tuple[str, list[str]]:
        text = "(" + " ; ".join(t for t, _ in items) + ")"
        flat = [s for _, f in items for s in f]
        return (f"{text}^{k}", flat * k) if k > 1 else (text, flat)

    def power(item: tuple[str, list[str]], k: int) -> tuple[str, list[str]]:
        text, flat = item  # a power of a power is written with parentheses: (a^2)^3
        return (f"({text})^{k}" if "^" in text else f"{text}^{k}", flat * k)

    return st.one_of(
        st.builds(group, st.lists(children, min_size=1, max_size=3), st.integers(1, 3)),
        st.builds(power, children, st.integers(1, 3)),
    )


@settings(max_examples=150, deadline=None)
@given(st.lists(st.recursive(_leaf, _combine, max_leaves=6), min_size=1, max_size=3))
def test_an_iteration_reads_as_the_sequence_written_out(items: list[tuple[str, list[str]]]) -> None:
    iterated = "macro m = " + " ; ".join(t for t, _ in items) + "."
    flat = [s for _, f in items for s in f]
    if len(flat) > 100:
        with pytest.raises(SpecError, match="at most 100"):
            parse_spec(iterated, "t.macros")
        return
    written = "macro m = " + " ; ".join(flat) + "."
    assert _steps(iterated) == _steps(written)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("macro m = changeAngle^0.", "1:22: an iteration repeats at least once, not 0 times"),
        ("macro m = changeAngle^-2.", "an iteration repeats at least once, not -2 times"),
        ("macro m = changeAngle^.", "syntax error: unexpected '.', expected a number"),
        ("macro m = (changeAngle ; release_links.", "syntax error: unexpected '.'"),
        ("macro m = ().", "syntax error: unexpected ')'"),
        ("macro m = changeAngle^101.", "1:11: this iteration makes 101 steps; a macro has at most"),
        ("macro m = (a ; b)^99999999999.", "this iteration makes 199999999998 steps"),
        ("macro m = a^60 ; b^41.", "1:1: macro 'm' has 101 steps once its iterations are expanded"),
    ],
)
def test_iterations_that_cannot_be_read_are_refused_at_their_place(text: str, message: str) -> None:
    with pytest.raises(SpecError) as err:
        parse_spec(text, "t.macros")
    assert str(err.value).startswith("t.macros:1:") and message in str(err.value)


# ---------------------------------------------------------------------------------------------
# the composer: a^k composed is the k-fold sequence composed


def _composed(domain, text: str) -> str:  # type: ignore[no-untyped-def]
    """The emitted macro encoding, every rule and comment, or the refusal."""
    try:
        comps = compose_all(domain, parse_spec(text, "t.macros"))
    except (SpecError, CompositionError) as err:
        return f"refused: {err}"
    return emit(domain, comps, name="t.lp")


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.sampled_from(ACTIONS), min_size=1, max_size=2),
    st.integers(1, 3),
    st.sampled_from((*ACTIONS, "")),
)
def test_a_power_composes_as_its_sequence_written_out(
    group: list[str],
    k: int,
    before: str,
) -> None:
    head = f"{before} ; " if before else ""
    iterated = f"macro m = {head}({' ; '.join(group)})^{k}."
    written = f"macro m = {head}{' ; '.join(group * k)}."
    assert _composed(_saes(), iterated) == _composed(_saes(), written)


def test_changeangle_cubed_chains_its_rotations(saes) -> None:  # type: ignore[no-untyped-def]
    (c,) = compose_all(saes, parse_spec("macro r = changeAngle^3.", "t.macros"))
    steps = c.macro.steps
    assert [s.action for s in steps] == ["changeAngle"] * 3
    # each rotation starts at the angle the one before it reached (a causal link), on the
    # same link, joint and grippers
    for prev, this in itertools.pairwise(steps):
        assert this.args[4] == prev.args[3]
        assert (this.args[0], this.args[1], this.args[2], this.args[5], this.args[6]) == (
            prev.args[0],
            prev.args[1],
            prev.args[2],
            prev.args[5],
            prev.args[6],
        )


# ---------------------------------------------------------------------------------------------
# clingo: one step of the emitted macro is k steps of the simple actions (the simulator)


def _macro_text(saes, spec: str) -> str:  # type: ignore[no-untyped-def]
    comps = compose_all(saes, parse_spec(spec, "t.macros"))
    return emit(saes, comps, only_macros=True, name="t.lp")


_FLUENTS = ("hasAngle", "free", "in_centre", "grasped", "in_hand")


def _clingo_successors(program: str, inst: ExtendedInstance, name: str) -> set[object]:
    """Every (macro arguments, state at step 1) of the macro encoding from ``inst``'s start."""
    facts = [line for line in write_instance(inst).splitlines() if not line.startswith("goal(")]
    ctl = clingo.Control(["-c", "timemax=1", "0"], logger=lambda _c, _m: None)
    ctl.add("base", [], program + "\n" + "\n".join(facts))
    ctl.add("base", [], "occurs :- action(0,_). :- not occurs.")
    ctl.ground([("base", [])])
    out: set[object] = set()
    with ctl.solve(yield_=True) as models:
        for model in models:
            atoms = model.symbols(atoms=True)
            (macro,) = [a for a in atoms if a.name == name and a.arguments[-1].number == 0]
            args = tuple(x.number for x in macro.arguments[:-1])
            out.add((args, _state_at(atoms, inst.links, 1)))
    return out


def _state_at(atoms: list[clingo.Symbol], links: int, t: int) -> ExtendedState:
    now = [a for a in atoms if a.name in _FLUENTS and a.arguments[-1].number == t]

    def args(name: str) -> list[tuple[int, ...]]:
        return [tuple(x.number for x in a.arguments[:-1]) for a in now if a.name == name]

    angles = dict(args("hasAngle"))
    centre = [j for (j,) in args("in_centre")]
    return ExtendedState(
        tuple(angles[link] for link in range(1, links + 1)),
        centre[0] if centre else None,
        frozenset(g for (g,) in args("free")),
        frozenset((g, link) for g, link in args("grasped")),
        frozenset(link for (link,) in args("in_hand")),
    )


def _simulated(
    inst: ExtendedInstance, pattern: list[str]
) -> set[tuple[tuple[object, ...], ExtendedState]]:
    """Every sequence of simple actions named by ``pattern`` from the start: its arguments,
    step after step, and the state it ends in."""
    frontier = [((), initial_state(inst))]
    for action in pattern:
        frontier = [
            ((*done, args), after)
            for done, state in frontier
            for name, args, after in successors(inst, state)
            if name == action
        ]
    return {(done, state) for done, state in frontier}  # type: ignore[misc]


def _expansions(saes, spec: str):  # type: ignore[no-untyped-def]
    (c,) = compose_all(saes, parse_spec(spec, "t.macros"))
    params = list(c.macro.schema.params)
    steps = [(s.action, [str(a) for a in s.args]) for s in c.macro.steps]
    return c.macro.name, params, steps


_instances = st.builds(
    lambda links, n, seed_angles, centre: ExtendedInstance(
        links,
        n,
        tuple((a % n) * (360 // n) for a in seed_angles[:links]),
        (None,) * links,
        centre if centre < links else None,
    ),
    st.integers(3, 4),
    st.sampled_from([4, 6]),
    st.lists(st.integers(0, 11), min_size=4, max_size=4),
    st.integers(1, 4),
)


@settings(max_examples=12, deadline=None)
@given(_instances, st.integers(1, 3))
def test_a_session_macro_steps_as_its_k_rotations_in_the_simulator(
    inst: ExtendedInstance,
    k: int,
) -> None:
    spec = f"macro s = {SESSION.format(k=k)}."
    name, params, steps = _expansions(_saes(), spec)
    found = _clingo_successors(_macro_text(_saes(), spec), inst, name)
    pattern = ["move_link_to_central", "take_links_to_move", *["changeAngle"] * k, "release_links"]
    assert [a for a, _ in steps] == pattern
    # the macro's arguments, spread over its steps, must be the simulated actions' arguments,
    # for every sequence of simple actions bound as the macro binds them (a variable shared
    # by two steps is one value)
    expanded = set()
    for values, state in found:
        binding = dict(zip(params, values, strict=True))
        expanded.add((tuple(tuple(binding[v] for v in args) for _, args in steps), state))
    shaped = {
        (done, state)
        for done, state in _simulated(inst, pattern)
        if _bindable([args for _, args in steps], done)
    }
    assert expanded == shaped
    assert found  # a session is always possible from a start with both grippers free


def _bindable(variables: list[list[str]], values: tuple[tuple[object, ...], ...]) -> bool:
    """Whether one value per variable gives ``values``, step for step."""
    binding: dict[str, object] = {}
    for names, vals in zip(variables, values, strict=True):
        for name, value in zip(names, vals, strict=True):
            if binding.setdefault(name, value) != value:
                return False
    return True


def test_check_finds_iterated_rotations_equivalent(tmp_path: Path) -> None:
    spec = tmp_path / "iterated.macros"
    spec.write_text(f"macro rotate2 = changeAngle^2.\nmacro session = {SESSION.format(k=2)}.\n")
    out = tmp_path / "iterated.lp"
    out.write_text(compile_macros(SAES, str(spec)).text())
    inst = ROOT / "tests" / "data" / "check" / "bench" / "4_4" / "instance_04.lp"
    report = check(SAES, str(out), [str(inst)], depth=2, plan_level=False)
    # every state met, one macro step has the successors of its k simple steps, argument for
    # argument; the symbolic proof does not read the frame rule of a macro that deletes through
    # an auxiliary of its own (`rotate2__del_hasAngle`), so it may stop at reachable states
    assert report.status == "equivalent" and report.differences == 0
    assert report.verdict in (Verdict.PROVED, Verdict.REACHABLE)
    assert all(s.transitions > 0 for s in report.summaries if s.kind == "macro")
    assert {s.name for s in report.summaries if s.kind == "macro"} == {"rotate2", "session"}
