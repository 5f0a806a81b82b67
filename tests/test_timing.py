"""Tests of :mod:`macrogen.timing`: the time predicate, the horizon, the time argument of each
predicate and the level (state or action) of each, found by structure."""

from __future__ import annotations

import pytest

from macrogen.asp import parse_sources
from macrogen.timing import ACTION, STATE, TimeModel, analyse


def time_model(
    text: str,
    actions: set[tuple[str, int]] | None = None,
    *,
    fluents: set[tuple[str, int]] | None = None,
    statics: set[tuple[str, int]] | None = None,
) -> TimeModel:
    return analyse(parse_sources([("t.lp", text)]), actions, fluents=fluents, statics=statics)


FRAME = "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n"


def test_the_shipped_encodings_time_model() -> None:
    tm = time_model("time(0..timemax).\n{ a(X,T) } :- p(X), time(T), T < timemax.\n" + FRAME)
    assert (tm.time_pred, tm.horizon) == ("time", "timemax")
    assert tm.positions == {("a", 2): 1, ("f", 2): 1}
    assert list(tm.actions) == [("a", 2)]
    assert tm.levels == {("a", 2): ACTION, ("f", 2): STATE}


def test_unary_time_indexed_predicates_are_not_the_time_predicate() -> None:
    # a0(T) and g(T+1) read like time(T) next to T+1; they are an action and a 0-ary fluent
    tm = time_model(
        "time(0..timemax).\n"
        "{ a0(T) } :- timemax > T.\n"
        "g(T+1) :- a0(T).\n"
        "g(T+1) :- g(T), a0(T).\n"
        "occ(T) :- a0(T).\n"
        "h(T+1) :- h(T), occ(T), time(T).\n"
    )
    assert tm.time_pred == "time"
    assert tm.horizon == "timemax"
    assert ("a0", 1) in tm.actions
    assert tm.positions[("g", 1)] == 0


def test_interval_facts_of_an_instance_are_not_time() -> None:
    tm = time_model(
        "floor(1..n).\nfloor(1..3).\n"
        "{ up(F,T) } :- floor(F), step(T), T < last.\n"
        "at(F,T+1) :- at(F,T), step(T), T < last, not up(_,T).\n"
        "step(0..last).\n"
    )
    assert (tm.time_pred, tm.horizon) == ("step", "last")


def test_time_facts_with_a_number_and_no_bound() -> None:
    tm = time_model("time(0..5).\n{ a(X,T) } :- p(X), time(T).\nf(X,T+1) :- f(X,T), time(T).\n")
    assert tm.time_pred == "time"
    assert tm.horizon is None
    assert ("a", 2) in tm.actions


@pytest.mark.parametrize(
    ("text", "horizon"),
    [
        ("{ a(T) } :- time(T), T < n.\nf(T+1) :- f(T), time(T).\n", "n"),
        ("{ a(T) } :- time(T), n > T.\nf(T+1) :- f(T), time(T).\n", "n"),
        ("{ a(T) } :- time(T).\nf(T+1) :- f(T), time(T).\ntime(0..h).\n", "h"),
        ("{ a(T) } :- time(T).\nf(T+1) :- f(T), time(T).\ntime(0..h-1).\n", "h"),
        ("#const k = 2.\n{ a(T) } :- time(T), T < k, T < m.\nf(T+1) :- f(T), time(T).\n", "k"),
    ],
)
def test_horizon(text: str, horizon: str) -> None:
    assert time_model(text).horizon == horizon


def test_declared_predicates() -> None:
    text = (
        "{ a(X,T) } :- p(X), time(T), T < timemax, cost(X,T).\n"
        "g(X,T+1) :- a(X,T).\n" + FRAME + "seen(X,S) :- q(X,S).\n"
    )
    plain = time_model(text)
    assert ("cost", 2) in plain.positions
    assert ("seen", 2) not in plain.positions
    declared = time_model(text, statics={("cost", 2)}, fluents={("seen", 2)})
    assert ("cost", 2) not in declared.positions
    assert declared.positions[("seen", 2)] == 1
    # a declared action takes its step last, even where no rule says so
    tm = time_model("{ b(X,S) } :- p(X), step(S).\n", {("b", 2)})
    assert (tm.positions, list(tm.actions), tm.time_pred) == ({("b", 2): 1}, [("b", 2)], "step")


def test_levels_follow_derivations() -> None:
    tm = time_model(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "gone(X,T) :- a(X,T).\n"
        "later(X,T) :- gone(X,T).\n"
        "blocked(X,T) :- f(X,T), time(T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not later(X,T).\n"
    )
    assert tm.levels[("gone", 2)] == ACTION
    assert tm.levels[("later", 2)] == ACTION
    assert tm.levels[("blocked", 2)] == STATE
    assert tm.levels[("f", 2)] == STATE


def test_multishot_parts() -> None:
    tm = time_model(
        "#program base.\nf(1,0).\n#program step(t).\n{ a(X,t-1) } :- p(X).\n"
        "f(X,t) :- f(X,t-1), not a(X,t-1).\n#program check(t).\n#external query(t).\n"
    )
    assert tm.multishot and tm.step_param == "t"
    assert tm.positions == {("a", 2): 1, ("f", 2): 1}


def test_a_recursive_time_predicate_needs_its_directive() -> None:
    text = (
        "time(0).\ntime(T+1) :- time(T), T < n.\n"
        "{ a(X,T) } :- p(X), time(T), T < n.\n" + FRAME.replace("timemax", "n")
    )
    # time(T+1) :- time(T) reads like the frame of a 0-ary fluent
    assert time_model(text).time_pred != "time"
    declared = time_model(text, statics={("time", 1)})
    assert (declared.time_pred, declared.horizon) == ("time", "n")
    assert declared.positions == {("a", 2): 1, ("f", 2): 1}


ROBOT_1D = [
    "#const horizon=2.\n",
    "time(0..horizon).\ncell(0..4). lane(X,z) :- cell(X). robot(r).\nat(r,0,0).\n",
    "{ right(R,T) : robot(R) } 1 :- time(T), T < horizon.\n",
    ":- right(R,T), at(R,X,T), not lane(X+1,z).\n",
    "at(R,X+1,T+1) :- right(R,T), at(R,X,T).\n",
    "at(R,X,T+1) :- at(R,X,T), time(T), T < horizon, not right(R,T).\n",
]


@pytest.mark.parametrize("first", range(len(ROBOT_1D)))
def test_arithmetic_in_a_static_is_not_a_time_shift_in_any_order(first: int) -> None:
    """Found by a probe: `not lane(X+1,z)` beside `at(R,X,T)` made X a second time variable
    (the constraint was dropped from the schema), or, read before the rules that show where
    at/3 keeps its time, the step of the rule (at/3's time taken at X)."""
    lines = [ROBOT_1D[first], *ROBOT_1D[:first], *ROBOT_1D[first + 1 :]]
    parsed = parse_sources([("t.lp", "".join(lines))])
    tm = analyse(parsed)
    assert tm.positions == {("at", 3): 2, ("right", 2): 1}
    (bound,) = [i for i, s in enumerate(parsed.statements) if "lane(X+1" in s.text]
    assert tm.rule_var[bound] == "T"


@pytest.mark.parametrize(
    "adjacency",
    [
        # both ends of a step over one domain, the instance not given (docs' "no sign")
        "adj(L,L+1) :- cell(L), cell(L+1).\nadj(L+1,L) :- cell(L), cell(L+1).\n",
        # a grid from the instance's rows and columns
        "col(1..3). row(1..2).\ncell(X,Y) :- col(X), row(Y).\n"
        "adj((X,Y),(X+1,Y)) :- cell(X,Y), col(X+1).\nadj((X,Y),(X,Y+1)) :- cell(X,Y), row(Y+1).\n",
    ],
)
def test_grid_adjacency_is_not_time(adjacency: str) -> None:
    """Found by a probe: `adj(L,L+1) :- cell(L), cell(L+1).` (and visit-all's grid) was
    refused as "cannot read the time steps consistently", L taken for a step."""
    text = (
        "#const horizon=3.\ntime(0..horizon).\n" + adjacency + "{ go(A,B,T) : adj(A,B) } 1 :- "
        "time(T), T < horizon.\n:- go(A,B,T), not at(A,T).\nat(B,T+1) :- go(A,B,T).\n"
        "at(A,T+1) :- at(A,T), time(T), T < horizon, not go(A,_,T).\n"
    )
    tm = time_model(text)
    assert tm.positions == {("go", 3): 2, ("at", 2): 1}
