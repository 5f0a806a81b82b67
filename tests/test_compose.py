"""The composer: the published macros, ASP's reading of effects, refusals, and properties
checked against the tests' own interpreter (tests/strips.py) and against clingo."""

from __future__ import annotations

import itertools
from pathlib import Path

import clingo
import pytest
import strips
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from macrogen.compose import compose_all
from macrogen.emit import emit
from macrogen.errors import CompositionError, SpecError
from macrogen.model import Cmp, Lit, Num, Var
from macrogen.parse import load_domain, read_domain_text
from macrogen.spec import parse_spec

ROOT = Path(__file__).resolve().parent.parent
SAES = str(ROOT / "encodings/base/saes.lp")
PAPER = ROOT / "encodings/macros/paper.macros"


def _compose(domain, text):  # type: ignore[no-untyped-def]
    return compose_all(domain, parse_spec(text, "test.macros"))


@pytest.fixture(scope="module")
def saes():  # type: ignore[no-untyped-def]
    return load_domain([SAES])


def strs(items) -> list[str]:  # type: ignore[no-untyped-def]
    return [str(x) for x in items]


# ---------------------------------------------------------------------------------------------
# the published macros, by the formulas


def test_take_change_release_follows_the_formulas(saes) -> None:  # type: ignore[no-untyped-def]
    (c,) = _compose(
        saes,
        "macro tcr(L1,L2,J,A1,A2,G1,G2) = take_links_to_move(L1,L2,J,G1,G2) ; "
        "changeAngle(L1,L2,J,A1,A2,G1,G2) ; release_links(L1,L2,J,G1,G2).",
    )
    a = c.macro.schema
    # pre = pre(take) ∪ (pre(change) \ add(take)) ∪ (pre(release) \ add(take;change))
    assert set(strs(a.pre)) == {"in_centre(J)", "free(G1)", "free(G2)", "hasAngle(L1,A2)"}
    assert set(strs(a.pre_neg)) == {"in_hand(L1)", "in_hand(L2)"}
    # add: what take adds is deleted again by release; free comes back with release
    assert set(strs(a.add)) == {"free(G1)", "free(G2)", "hasAngle(L1,A1)"}
    assert len(a.conditional) == 1 and "far_side" in str(a.conditional[0])
    # del = (del(take) \ add(release)) ∪ del(change) ∪ del(release): free is added back
    dels = set(strs(a.delete))
    assert "free(G1)" not in dels and "free(G2)" not in dels
    assert {"grasped(G1,L1)", "in_hand(L1)", "hasAngle(L1,_)"} <= dels
    assert c.rules == ()  # nothing needed an intermediate state


def test_link_to_central_take_infers_its_bindings(saes) -> None:  # type: ignore[no-untyped-def]
    (c,) = _compose(saes, "macro ltct = move_link_to_central ; take_links_to_move.")
    take = c.macro.steps[1]
    move = c.macro.steps[0]
    assert take.action == "take_links_to_move"
    assert take.args[2] == move.args[1]  # the joint, by the causal link in_centre(J)
    assert any("adds in_centre" in n for n in c.macro.notes)
    a = c.macro.schema
    assert "in_centre(J)" not in strs(a.pre)  # achieved by the move
    assert "in_centre(J)" in strs(a.pre_neg)  # the move still needs it false
    assert "in_centre(_)" in strs(a.delete) and "in_centre(J)" in strs(a.add)


def test_take_take_needs_other_grippers(saes) -> None:  # type: ignore[no-untyped-def]
    (c,) = _compose(
        saes,
        "macro tt = take_links_to_move(L1,L2,J,G1,G2) ; take_links_to_move(L3,L4,J,G3,G4).",
    )
    static = strs(c.macro.schema.static)
    for x, y in itertools.product(("G3", "G4"), ("G1", "G2")):
        assert f"{x} != {y}" in static


def test_paper_macros_compose(saes) -> None:  # type: ignore[no-untyped-def]
    comps = compose_all(saes, parse_spec(PAPER.read_text(), str(PAPER)))
    assert [c.macro.name for c in comps] == [
        "linkToCentralTake",
        "changeAngle_release",
        "take_changeAngle_release",
    ]


# ---------------------------------------------------------------------------------------------
# ASP's reading: an atom both added and deleted ends true

CORNER = """
obj(1..2).
{ a(X,T) } :- obj(X), time(T), T < timemax, s(X,T).
p(X,T+1) :- a(X,T).
{ b(Y,T) } :- obj(Y), time(T), T < timemax, s(Y,T).
p(Y,T+1) :- b(Y,T).
p(X,T+1) :- p(X,T), time(T), T < timemax, not b(_,T).
s(X,T+1) :- s(X,T), time(T), T < timemax.
"""


def test_an_atom_added_and_deleted_by_the_last_step_ends_true() -> None:
    # b adds p(Y) and deletes every p: after a(X) ; b(Y), p(Y) holds and p(X) does not
    # (unless X = Y). The formula add = (add_a \\ del_b) ∪ add_b keeps p(Y); the PDDL
    # variant (add_a ∪ add_b) \\ del_b would lose it.
    domain = read_domain_text(CORNER, "corner.lp")
    (c,) = _compose(domain, "macro ab = a(X) ; b(Y).")
    adds = strs(c.macro.schema.add)
    assert adds == ["p(Y)"]
    assert "p(_)" in strs(c.macro.schema.delete)
    successors = _clingo_successors(CORNER, c, {("s", (1,)), ("s", (2,))}, "ab", ("X", "Y"))
    assert successors[(1, 2)] == {("p", (2,)), ("s", (1,)), ("s", (2,))}
    assert successors[(1, 1)] == {("p", (1,)), ("s", (1,)), ("s", (2,))}


# ---------------------------------------------------------------------------------------------
# refusals and spec errors


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        (
            "macro m = take_links_to_move(L1,L2,J,G1,G2) ; take_links_to_move(L1,L2,J,G1,G2).",
            "never apply: step 2 (take_links_to_move) needs free(G1), which step 1",
        ),
        (
            "macro m = move_link_to_central(L,J,G) ; move_link_to_central(L2,J,G2).",
            "needs in_centre(J) to be false, which step 1 (move_link_to_central) makes true",
        ),
        ("macro m = take_links_to_move(L,L,J,G1,G2).", "two arguments that must differ"),
    ],
)
def test_a_macro_that_can_never_apply_is_refused(saes, spec: str, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(CompositionError) as err:
        _compose(saes, spec)
    assert message in str(err.value)
    assert str(err.value).startswith("test.macros:1:1:")


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        (
            "macro m = take_link_to_move ; release_links.",
            "test.macros:1:11: unknown action 'take_link_to_move' "
            "(did you mean 'take_links_to_move'?)",
        ),
        (
            "macro m = release_links(L1,L2,J).",
            "test.macros:1:11: release_links takes 5 arguments (L1,L2,J,G1,G2), not 3",
        ),
        ("macro m(A) = release_links(L1,L2,J,G1,G2).", "are used by its steps but not among"),
        (
            # the fresh variable of `_` is not the user's: the step is named, not "X2"
            "macro m(L1,L2,J,G1) = release_links(L1,L2,J,G1,_).",
            "test.macros:1:23: macro 'm': a `_` at step 1 (release_links) leaves an argument "
            "free, but a macro with its parameters written (L1,L2,J,G1) needs every argument",
        ),
        (
            "macro m(L1,L2,J,G1,G2) = release_links(L1,L2,J,G1,G2) ; move_link_to_central.",
            "the inferred bindings of step 2 (move_link_to_central) leave an argument free",
        ),
        ("macro m = n.\nmacro n = m.", "is cyclic"),
        ("macro release_links = take_links_to_move.", "has the name of an action"),
        ("macro m = a ; $b.", "test.macros:1:15: syntax error: unexpected character '$'"),
        ("macro m = a ; ;", "test.macros:1:15: syntax error: unexpected ';', expected '(' or a"),
        ("macro m = ( a", "test.macros:1:13: syntax error: unexpected end of file, expected"),
    ],
)
def test_spec_errors_name_the_place(saes, spec: str, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(SpecError) as err:
        _compose(saes, spec)
    assert message in str(err.value)


GRIPPER = """
{ pick(B,R,H,T) } :- ball(B), room(R), hand(H), time(T), T < timemax, at_ball(B,R,T), at_robby(R,T).
{ go(R1,R2,T) } :- room(R1), room(R2), R1 != R2, time(T), T < timemax, at_robby(R1,T).
carry(B,H,T+1) :- pick(B,_,H,T).
at_robby(R2,T+1) :- go(_,R2,T).
at_ball(B,R,T+1) :- at_ball(B,R,T), time(T), T < timemax, not pick(B,R,_,T).
at_robby(R,T+1) :- at_robby(R,T), time(T), T < timemax, not go(R,_,T).
carry(B,H,T+1) :- carry(B,H,T), time(T), T < timemax.
"""


def test_a_variable_typed_two_ways_is_a_spec_error() -> None:
    domain = read_domain_text(GRIPPER, "gripper.lp")
    with pytest.raises(SpecError) as err:
        _compose(domain, "macro m = pick(B,R,H) ; go(B,R2).")
    assert str(err.value) == "test.macros:1:25: macro 'm': B is a ball in pick and a room in go"


def test_nested_macros_expand_in_place(saes) -> None:  # type: ignore[no-untyped-def]
    comps = _compose(
        saes,
        "macro ct = changeAngle(L1,L2,J,A1,A2,G1,G2) ; release_links(L1,L2,J,G1,G2).\n"
        "macro tct = take_links_to_move(L1,L2,J,G1,G2) ; ct.",
    )
    assert [s.action for s in comps[1].macro.steps] == [
        "take_links_to_move",
        "changeAngle",
        "release_links",
    ]


# ---------------------------------------------------------------------------------------------
# properties: the macro is its sequence


def _term_value(t, binding):  # type: ignore[no-untyped-def]
    if isinstance(t, Var):
        return "_" if t.is_wild else binding[t.name]
    if isinstance(t, Num):
        return t.value
    raise AssertionError(f"unexpected term {t}")


def _holds(c, binding) -> bool:  # type: ignore[no-untyped-def]
    from macrogen.model import Fn

    if isinstance(c, Lit):  # the only static of the random domains: obj/1
        assert c.atom.pred == "obj", c
        inside = _term_value(c.atom.args[0], binding) in strips.OBJECTS
        return inside if c.sign == 0 else not inside

    def val(t):  # type: ignore[no-untyped-def]
        if isinstance(t, Fn) and t.name == "":
            return tuple(val(a) for a in t.args)
        return _term_value(t, binding)

    left, right = val(c.left), val(c.right)
    return {"!=": left != right, "=": left == right}[c.op]


def _apply_schema(schema, binding, state):  # type: ignore[no-untyped-def]
    for s in schema.static:
        if isinstance(s, Cmp):
            if not _holds(s, binding):
                return None
        elif isinstance(s, Lit) and s.atom.pred == "obj":
            continue
        else:
            raise AssertionError(f"unexpected static {s}")
    for p in schema.pre:
        if (p.pred, tuple(_term_value(a, binding) for a in p.args)) not in state:
            return None
    for p in schema.pre_neg:  # "_": no atom of the pattern at all
        pattern = tuple(_term_value(a, binding) for a in p.args)
        if any(
            f == p.pred and all(x in ("_", v) for x, v in zip(pattern, vals, strict=True))
            for f, vals in state
        ):
            return None
    deleted = set()
    for d in schema.delete:
        for atom in state:
            if atom[0] != d.atom.pred:
                continue
            local = dict(binding)
            ok = True
            for t, v in zip(d.atom.args, atom[1], strict=True):
                if isinstance(t, Var) and not t.is_wild and t.name not in binding:
                    local[t.name] = v
                elif _term_value(t, local) not in ("_", v):
                    ok = False
            if ok and all(_holds(c, local) for c in d.condition):
                deleted.add(atom)
    added = set()
    for e in schema.add:
        if all(_holds(c, binding) for c in e.condition):
            added.add((e.atom.pred, tuple(_term_value(a, binding) for a in e.atom.args)))
    return frozenset((state - deleted) | added)


def _sequence(dom, comp):  # type: ignore[no-untyped-def]
    def arg(t):  # type: ignore[no-untyped-def]
        return t.name if isinstance(t, Var) else t.value

    return [(s.action, tuple(arg(a) for a in s.args)) for s in comp.macro.steps]


def _tier_one(comp) -> bool:  # type: ignore[no-untyped-def]
    a = comp.macro.schema
    return not comp.rules and not a.constraints and not a.conditional


@settings(
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(data=st.data())
def test_macro_schema_equals_its_steps_on_random_states(data: st.DataObject) -> None:
    dom = data.draw(strips.domain())
    steps = data.draw(strips.macro_steps(dom, data.draw(st.integers(2, 3))))
    domain = read_domain_text(strips.render(dom), "random.lp")
    spec = "macro m = " + " ; ".join(f"{a}({','.join(map(str, args))})" for a, args in steps) + "."
    try:
        (comp,) = _compose(domain, spec)
    except CompositionError:
        # refused: then no binding may make the sequence applicable anywhere
        for binding in strips.bindings(
            sorted({x for _, a in steps for x in a if isinstance(x, str)})
        ):
            for s in (data.draw(strips.state()),):
                assert strips.run_sequence(dom, steps, binding, s) is None
        return
    assume(_tier_one(comp))
    names = comp.macro.schema.params
    for _ in range(3):
        state = data.draw(strips.state())
        for binding in strips.bindings(names):
            want = strips.run_sequence(dom, _sequence(dom, comp), binding, state)
            got = _apply_schema(comp.macro.schema, binding, state)
            assert got == want, (spec, binding, sorted(state))


@settings(
    deadline=None,
    # a third of the profile's examples (ci: 10, thorough: 333): each one runs clingo on
    # three emitted encodings, and the suite's budget on 2 cores is 10 minutes
    max_examples=max(10, settings().max_examples // 3),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(data=st.data())
def test_composition_is_associative(data: st.DataObject) -> None:
    """(a;b);c, a;(b;c) and a;b;c reach the same successors from random states (clingo on
    the emitted encodings): the two-step macro is composed first and then used as an
    action of the domain."""
    from dataclasses import replace

    dom = data.draw(strips.domain(plain=True))
    steps = data.draw(strips.macro_steps(dom, 3))
    text = strips.render(dom)
    domain = read_domain_text(text, "base.lp")

    def spec(part):  # type: ignore[no-untyped-def]
        return " ; ".join(f"{a}({','.join(map(str, args))})" for a, args in part)

    try:
        (left,) = _compose(domain, f"macro ab = {spec(steps[:2])}.")
        (right,) = _compose(domain, f"macro bc = {spec(steps[1:])}.")
    except CompositionError:
        assume(False)
        return
    # a macro used as an action brings only its schema, not the rules of its own
    # intermediate states: nest the ones that need none
    assume(not left.rules and not right.rules)
    d_left = replace(domain, actions=(*domain.actions, left.macro.schema))
    d_right = replace(domain, actions=(*domain.actions, right.macro.schema))
    lvars = ",".join(left.macro.schema.params)
    rvars = ",".join(right.macro.schema.params)
    state = data.draw(strips.state())
    results = []
    for dom_, text_ in (
        (domain, f"macro m = {spec(steps)}."),
        (d_left, f"macro m = ab({lvars}) ; {spec(steps[2:])}."),
        (d_right, f"macro m = {spec(steps[:1])} ; bc({rvars})."),
    ):
        try:
            (comp,) = _compose(dom_, text_)
        except CompositionError:
            results.append({})  # refused: it can never apply, so it has no successors
            continue
        results.append(_clingo_successors(text, comp, state, "m", comp.macro.schema.params, dom_))
    assert results[1] == results[0]
    assert results[2] == results[0]


def _show_at_one(f: str, k: int) -> str:
    xs = ",".join([*(f"A{i}" for i in range(k)), "1"])
    return f"#show {f}({xs}) : {f}({xs}).\n"


def _clingo_successors(base_text, comp, state, name, params, domain=None):  # type: ignore[no-untyped-def]
    """Successors of ``state`` by one step of macro ``name`` in the emitted encoding, by
    clingo: {macro arguments: successor state}."""
    domain = domain or read_domain_text(base_text, "base.lp")
    text = emit(domain, [comp], sources={"base.lp": base_text})
    facts = "".join(f"{f}({','.join(map(str, args))},0). " for f, args in state)
    # no simple action at the step (a macro used as an action of `domain` is not in the text)
    base_actions = read_domain_text(base_text, "base.lp").actions
    others = "".join(
        f":- {a.name}({','.join(['_' for _ in a.params] + ['0'])}). " for a in base_actions
    )
    n = len(params)
    vs = ",".join(f"V{i}" for i in range(n))
    ctl = clingo.Control(["-c", "timemax=1", "--models=0", "--project=show", "--warn=none"])
    ctl.add("base", [], text + "time(0..timemax). " + facts + others)
    ctl.add(
        "base",
        [],
        f":- #count{{ {vs or '1'} : {name}({','.join([*vs.split(',')[:n], '0'])}) }} != 1.\n"
        f"#show.\n#show {name}/{n + 1}.\n"
        + "".join(_show_at_one(f.name, f.arity - 1) for f in domain.fluents),
    )
    ctl.ground([("base", [])])
    out: dict[tuple, frozenset] = {}  # type: ignore[type-arg]
    with ctl.solve(yield_=True) as handle:  # type: ignore[union-attr]
        for model in handle:
            args = None
            succ = set()
            for sym in model.symbols(shown=True):
                values = tuple(a.number for a in sym.arguments[:-1])
                if sym.name == name:
                    args = values
                else:
                    succ.add((sym.name, values))
            assert args is not None and args not in out
            out[args] = frozenset(succ)
    return out


@settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_emitted_macro_equals_its_steps_under_clingo(data: st.DataObject) -> None:
    """All of the composer (intermediate states included) and the emitter, against the
    tests' own interpreter: every successor clingo finds for the macro is one the sequence
    reaches with the same arguments, and the other way round."""
    dom = data.draw(strips.domain())
    steps = data.draw(strips.macro_steps(dom, data.draw(st.integers(2, 3))))
    text = strips.render(dom)
    domain = read_domain_text(text, "base.lp")
    spec = "macro m = " + " ; ".join(f"{a}({','.join(map(str, args))})" for a, args in steps) + "."
    state = data.draw(strips.state())
    try:
        (comp,) = _compose(domain, spec)
    except CompositionError:
        # refusing is sound: the sequence applies nowhere, whatever the arguments
        names = sorted({x for _, a in steps for x in a if isinstance(x, str)})
        for binding in strips.bindings(names):
            assert strips.run_sequence(dom, steps, binding, state) is None, spec
        return
    params = comp.macro.schema.params
    got = _clingo_successors(text, comp, state, "m", params)
    want = {}
    for binding in strips.bindings(params):
        result = strips.run_sequence(dom, _sequence(dom, comp), binding, state)
        if result is not None:
            want[tuple(binding[p] for p in params)] = result
    assert got == want, spec


def test_a_step_that_adds_what_it_deletes_by_strong_negation_never_applies() -> None:
    """Found by the property above: `b` derives q(X,X) and -q(X,X), so it never applies,
    and neither does a macro that ends with it, even when no other step touches q."""
    text = (
        "obj(1..3).\n"
        "{ a(X,T) } :- obj(X), time(T), T < timemax, p(X,T).\n"
        "p(X,T+1) :- a(X,T).\n"
        "{ b(X,T) } :- obj(X), time(T), T < timemax, p(X,T).\n"
        "q(X,X,T+1) :- b(X,T).\n"
        "-q(X,X,T+1) :- b(X,T).\n"
        "p(V1,T+1) :- p(V1,T), time(T), T < timemax.\n"
        "q(V1,V2,T+1) :- q(V1,V2,T), time(T), T < timemax, not -q(V1,V2,T+1).\n"
    )
    domain = read_domain_text(text, "strong.lp")
    (comp,) = _compose(domain, "macro m = a(A) ; b(A).")
    program = emit(domain, [comp], sources={"strong.lp": text})
    for step in ("a(1,0)", "m(1,0)"):
        ctl = clingo.Control(["--warn=none", "-c", "timemax=1"])
        ctl.add("base", [], program + f"time(0..timemax). p(1,0).\n:- not {step}.\n")
        ctl.ground([("base", [])])
        assert ctl.solve().satisfiable == (step == "a(1,0)"), step


def test_a_fresh_parameter_is_never_the_time_variable() -> None:
    """Found with the PDDL front end: an action whose argument is written T2 gave the macro
    `a ; a` a parameter T, the time step of every emitted rule."""
    text = (
        "obj(1..2).\n"
        "{ a(T2,T) } :- obj(T2), time(T), T < timemax, p(T2,T).\n"
        "q(T2,T+1) :- a(T2,T).\n"
        "p(V,T+1) :- p(V,T), time(T), T < timemax.\n"
        "q(V,T+1) :- q(V,T), time(T), T < timemax.\n"
    )
    domain = read_domain_text(text, "t.lp")
    (comp,) = _compose(domain, "macro m = a ; a.")
    assert "T" not in comp.macro.schema.params


BLOCKS_FRAME = """\
time(0..horizon).
{ move(B,X,T) : block(B), place(X) } 1 :- time(T), T > 0.
:- move(B,X,T), on(_,B,T-1).
:- move(B,X,T), on(_,X,T-1), block(X).
:- move(B,B,T).
on(B,X,T) :- move(B,X,T).
on(B,X,T) :- on(B,X,T-1), time(T), T > 0, not moved(B,T).
moved(B,T) :- move(B,X,T).
:- goal(B,X), not on(B,X,horizon).
"""


def test_a_partial_delete_does_not_make_a_wildcard_false(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a review: step 2 needs `not on(_,B2)` (nothing on B2); step 1 deletes
    `on(B1,_)`, which takes one block off B2 at most. The composer took the delete for making
    the wildcard false and dropped the condition; `check` found 36 reachable differences."""
    from macrogen.cli import main

    base = tmp_path / "blocks.lp"
    base.write_text(BLOCKS_FRAME)
    spec = tmp_path / "two.macros"
    spec.write_text("macro two(B1,X1,B2,X2) = move(B1,X1) ; move(B2,X2).\n")
    inst = tmp_path / "inst.lp"
    inst.write_text(
        "#const horizon=4.\nblock(a;b;c). place(a;b;c;table).\n"
        "on(a,table,0). on(b,a,0). on(c,table,0).\ngoal(a,b). goal(b,c).\n"
    )
    out = tmp_path / "two.lp"
    assert main(["compose", str(base), str(spec), "--out", str(out)]) == 0
    capsys.readouterr()
    code = main(["check", str(base), str(out), "--instances", str(inst), "--spec", str(spec)])
    text = capsys.readouterr().out
    assert code in (0, 4) and "NOT EQUIVALENT" not in text, text
    # the condition is read on the state between the steps: nothing on B2 there
    (comp,) = compose_all(load_domain([str(base)]), parse_spec(spec.read_text()))
    assert any("B2" in str(c) for c in comp.macro.schema.constraints)


GRID_OCCURS = """#const horizon=3.
time(1..horizon).
{ occurs(object(robot,R),action(move,D),T) : dir(D) } 1 :- robot(R), time(T).
move(R,D,T) :- occurs(object(robot,R),action(move,D),T).
at(R,C+D,T) :- move(R,D,T), at(R,C,T-1).
:- move(R,D,T), at(R,C,T-1), not cell(C+D).
at(R,C,T) :- at(R,C,T-1), not move(R,_,T), robot(R), time(T).
at(R,C,0) :- start(R,C).
:- goal(R,C), not at(R,C,horizon).
"""


def test_a_rule_over_a_registered_auxiliary_and_the_state_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe in asprilo's style: `move/3` is derived from the action `occurs/3`,
    and the base's effect and constraint read it with the state at T-1. A macro applied them
    only through its copy of the registry rule, at the state of its start: the copy of step 1
    was left out (a later step moves the same robot), so the macro walked off the grid, and
    the copy of step 2 moved the robot from where it started (`check` found both). Refused at
    the rule; written over the action itself, the macro composes and checks equivalent."""
    from macrogen.cli import main

    spec = tmp_path / "two.macros"
    spec.write_text(
        "macro two(R,D1,D2) = occurs(object(robot,R),action(move,D1)) ; "
        "occurs(object(robot,R),action(move,D2)).\n"
    )
    base = tmp_path / "grid.lp"
    base.write_text(GRID_OCCURS)
    out = tmp_path / "two.lp"
    assert main(["compose", str(base), str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{base}:6:1: this rule reads move/3, which occurs derives")
    assert "its step 1" in err and not out.exists()
    # the constraint over the action: the effect rule is still refused, for step 2
    on_action = ":- occurs(object(robot,R),action(move,D),T), at(R,C,T-1), not cell"
    base.write_text(GRID_OCCURS.replace(":- move(R,D,T), at(R,C,T-1), not cell", on_action))
    assert main(["compose", str(base), str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{base}:5:1: this rule reads move/3") and "its step 2" in err
    # both over the action: composed, and clingo finds no difference from the two steps
    direct = GRID_OCCURS.replace(
        "move(R,D,T), at(", "occurs(object(robot,R),action(move,D),T), at("
    )
    base.write_text(direct)
    assert main(["compose", str(base), str(spec), "--out", str(out)]) == 0
    inst = tmp_path / "inst.lp"
    inst.write_text("robot(1). dir(-1;1). cell(1..3). start(1,1). goal(1,3).\n")
    capsys.readouterr()
    code = main(["check", str(base), str(out), "--instances", str(inst), "--spec", str(spec)])
    text = capsys.readouterr().out
    assert code in (0, 4) and "NOT EQUIVALENT" not in text, text


COUNTER = """#const horizon=3.
time(1..horizon).
{ inc(T) ; dbl(T) } 1 :- time(T).
val(V+1,T) :- inc(T), val(V,T-1).
val(2*V,T) :- dbl(T), val(V,T-1).
val(V,T) :- val(V,T-1), time(T), not inc(T), not dbl(T).
val(1,0).
:- goal(G), not val(G,horizon).
"""


def test_a_macro_without_parameters_plans_and_maps_back(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: `macro inc_dbl = inc ; dbl.` over actions without arguments was
    composed with a `%@macro inc_dbl = inc() ; dbl()` line, which reads as bindings left to
    inference, and `plan` refused the macro encoding compose had just written."""
    from macrogen.cli import main

    base = tmp_path / "counter.lp"
    base.write_text(COUNTER)
    spec = tmp_path / "counter.macros"
    spec.write_text("macro inc_dbl = inc ; dbl.\n")
    inst = tmp_path / "goal.lp"
    inst.write_text("goal(4).\n")
    out = tmp_path / "macros.lp"
    assert main(["compose", str(base), str(spec), "--out", str(out)]) == 0
    assert "%@macro inc_dbl() = inc() ; dbl()" in out.read_text()
    capsys.readouterr()
    assert main(["plan", str(out), str(inst)]) == 0
    text = capsys.readouterr().out
    # 1 -> 2 -> 4 is inc ; dbl, one macro step; expanded, the simple plan replays
    # written as clingo writes atoms without arguments: `inc`, not `inc()`
    assert "inc_dbl  =  inc ; dbl" in text and "()" not in text, text
    capsys.readouterr()
    code = main(["check", str(base), str(out), "--instances", str(inst), "--spec", str(spec)])
    assert code in (0, 4) and "NOT EQUIVALENT" not in capsys.readouterr().out


BOUNDED_COUNTER = """:- inc(T), val(V,T), not num(V+1).
#const h=1.
time(0..h).
num(0..6).
{ inc(T) ; dbl(T) } 1 :- time(T), T < h.
val(V+1,T+1) :- inc(T), val(V,T).
val(2*V,T+1) :- dbl(T), val(V,T).
val(V,T+1) :- val(V,T), time(T), T < h, not inc(T), not dbl(T).
:- goal(G), not val(G,h).
"""


def _models(text: str, facts: str) -> int:
    ctl = clingo.Control(["0"])
    ctl.add("base", [], text + facts)
    ctl.ground([("base", [])])
    count = 0
    with ctl.solve(yield_=True) as handle:
        for _ in handle:
            count += 1
    return count


@pytest.mark.parametrize(("start", "goal", "plans"), [(4, 6, 1), (5, 7, 0), (3, 5, 1)])
def test_a_bound_on_an_arithmetic_static_holds_inside_the_macro(
    start: int, goal: int, plans: int
) -> None:
    """Found by a probe: `not num(V+1)` was read as a second time variable, the constraint
    left out of inc's schema and of every macro, and `check` then proved the macro
    encoding, in which inc2 steps past the bound. Oracle: clingo on the written encoding."""
    domain = read_domain_text(BOUNDED_COUNTER, "base.lp")
    (inc,) = [a for a in domain.actions if a.name == "inc"]
    assert any("num(V+1)" in str(c) for c in inc.constraints)
    comp = _compose(domain, "macro inc2 = inc ; inc.\n")
    text = emit(domain, comp, sources={"base.lp": BOUNDED_COUNTER})
    facts = f"val({start},0). goal({goal}).\n:- inc(T). :- dbl(T).\n"  # the macro alone
    assert _models(text, facts) == plans


def test_a_constraint_over_the_actions_of_two_steps_is_refused_not_dropped() -> None:
    """`:- inc(T), inc(T+1).` forbids inc2 = inc ; inc; the macro encoding cannot say so (its
    atom is one step), so compose refuses where it used to write inc2 without it."""
    text = BOUNDED_COUNTER.replace("#const h=1.", "#const h=1.\n:- inc(T), inc(T+1).")
    domain = read_domain_text(text, "base.lp")
    with pytest.raises(CompositionError, match=r"base\.lp:3:1 relates the actions of several"):
        _compose(domain, "macro inc2 = inc ; inc.\n")
    # a macro without inc: its neighbours are the base's, the constraint holds as written
    assert _compose(domain, "macro dbl2 = dbl ; dbl.\n")
    # but two steps apart, a macro of two steps between them would bring them nearer
    apart = read_domain_text(text.replace("inc(T+1)", "inc(T+2)"), "base.lp")
    with pytest.raises(CompositionError, match="relates the actions of several"):
        _compose(apart, "macro dbl2 = dbl ; dbl.\n")
    count = text.replace(":- inc(T), inc(T+1).", ":- #count{ T : inc(T) } > 2.")
    with pytest.raises(CompositionError, match="counts the actions of every step"):
        _compose(read_domain_text(count, "base.lp"), "macro inc2 = inc ; inc.\n")
    assert _compose(read_domain_text(count, "base.lp"), "macro dbl2 = dbl ; dbl.\n")
    # the same through what the action registers
    reg = count.replace(
        ":- #count{ T : inc(T) } > 2.", "up(T) :- inc(T).\n:- #count{ T : up(T) } > 2."
    )
    with pytest.raises(CompositionError, match="counts the actions of every step"):
        _compose(read_domain_text(reg, "base.lp"), "macro inc2 = inc ; inc.\n")
    # the same with a second step variable, which the reader keeps only as written
    two_vars = text.replace(":- inc(T), inc(T+1).", ":- inc(T), inc(S), S = T+1.")
    with pytest.raises(CompositionError, match="reads inc/1 at several time points"):
        _compose(read_domain_text(two_vars, "base.lp"), "macro inc2 = inc ; inc.\n")
    # "something happened at T-1" holds inside a macro whose every step registers it...
    gap = text.replace(
        ":- inc(T), inc(T+1).",
        "did(T) :- inc(T).\ndid(T) :- dbl(T).\n:- inc(T), T > 0, not did(T-1).",
    )
    assert _compose(read_domain_text(gap, "base.lp"), "macro inc2 = inc ; inc.\n")
    # ... but not what only some actions register: dbl only right after an inc
    after = gap.replace("did(T) :- dbl(T).\n", "").replace(":- inc(T), T > 0", ":- dbl(T), T > 0")
    with pytest.raises(CompositionError, match="relates the actions of several steps"):
        _compose(read_domain_text(after, "base.lp"), "macro dd = dbl ; dbl.\n")


SOKOBAN_1D = """#const h=3.
time(0..h).
cell(0..5).
adj(X,Y,r) :- cell(X), cell(Y), Y = X+1.
adj(X,Y,l) :- cell(X), cell(Y), Y = X-1.
{ walk(D,T) : adj(X,Y,D), robot(X,T), not box(Y,T) ;
  push(D,T) : adj(X,Y,D), adj(Y,Z,D), robot(X,T), box(Y,T), not box(Z,T) } 1 :- time(T), T < h.
dest(Y,T) :- walk(D,T), robot(X,T), adj(X,Y,D).
dest(Y,T) :- push(D,T), robot(X,T), adj(X,Y,D).
moved(T) :- walk(_,T).
moved(T) :- push(_,T).
robot(Y,T+1) :- dest(Y,T).
robot(X,T+1) :- robot(X,T), time(T), T < h, not moved(T).
boxmoved(Y,T) :- push(D,T), robot(X,T), adj(X,Y,D).
box(Z,T+1) :- push(D,T), robot(X,T), adj(X,Y,D), adj(Y,Z,D).
box(X,T+1) :- box(X,T), time(T), T < h, not boxmoved(X,T).
:- goalbox(X), not box(X,h).
"""


def test_a_parameter_of_a_later_step_gets_a_domain_in_the_choice_rule() -> None:
    """Found by a probe: push2 = push ; push wrote `{ push2(D,D2,T) } :- ...` with D2 read
    only by step 2's conditions on the intermediate state (a constraint), an unsafe rule
    that clingo refuses; D2 now ranges over adj(_,_,D2). Oracle: clingo on the written
    encoding, with the simple actions off, finds the two pushes exactly."""
    domain = read_domain_text(SOKOBAN_1D, "sok.lp")
    (comp,) = _compose(domain, "macro push2 = push ; push.\n")
    assert "adj(_,_,D2)" in strs(comp.macro.schema.static)
    text = emit(domain, [comp], sources={"sok.lp": SOKOBAN_1D})
    facts = "robot(1,0). box(2,0). goalbox(4).\n:- walk(D,T). :- push(D,T).\n"
    ctl = clingo.Control(["0", "-c", "h=1"])
    ctl.add("base", [], text + facts)
    ctl.ground([("base", [])])
    found: list[list[str]] = []
    with ctl.solve(yield_=True) as handle:
        for m in handle:
            found.append(sorted(str(s) for s in m.symbols(atoms=True) if s.name == "push2"))
    assert found == [["push2(r,r,0)"]]


PARTY = """#const h=1.
time(0..h).
{ on(L,T) } :- lamp(L), time(T), T < h, not lit(L,T).
{ off(L,T) } :- lamp(L), time(T), T < h, lit(L,T).
{ party(T) } :- time(T), T < h, allon(T), not partied(T).
allon(T) :- time(T), lit(L,T) : lamp(L).
lit(L,T+1) :- on(L,T).
lit(L,T+1) :- lit(L,T), time(T), T < h, not off(L,T).
partied(T+1) :- party(T).
partied(T+1) :- partied(T), time(T), T < h.
:- time(T), #count{ L : on(L,T); L : off(L,T); 0 : party(T) } > 1.
:- not partied(h).
"""


@pytest.mark.parametrize(
    ("spec", "lit", "plans"),
    [
        ("macro onparty = on ; party.", "lit(1,0).", 1),
        ("macro offparty = off ; party.", "lit(1,0). lit(2,0).", 0),
    ],
)
def test_a_derived_predicate_with_a_conditional_literal_is_read_at_the_inner_state(
    spec: str, lit: str, plans: int
) -> None:
    """Found by a probe: `allon(T) :- lit(L,T) : lamp(L).` was copied to the state between
    the macro's steps with its conditional literal still reading the first state, so
    off ; party applied (the plan's expansion did not replay) and on ; party never did.
    Oracle: clingo on the written encoding, the macro alone in one step."""
    domain = read_domain_text(PARTY, "party.lp")
    comp = _compose(domain, spec + "\n")
    text = emit(domain, comp, sources={"party.lp": PARTY})
    facts = f"lamp(1..2). {lit}\n:- on(L,T). :- off(L,T). :- party(T).\n"
    assert _models(text, facts) == plans


BLOCKS_VIA_AUX = """#const horizon=1.
time(0..horizon).
loc(table).
loc(B) :- block(B).
{ move(B,L,T) : block(B), loc(L), B != L } 1 :- time(T), T < horizon.
moved(B,L,T) :- move(B,L,T).
lifted(B,T) :- moved(B,L,T).
:- move(B,L,T), on(C,B,T).
:- move(B,L,T), block(L), on(C,L,T).
on(B,L,T+1) :- moved(B,L,T).
on(B,L,T+1) :- on(B,L,T), time(T), T < horizon, not lifted(B,T).
:- goal(B,L), not on(B,L,horizon).
"""


@pytest.mark.parametrize(
    ("goal", "plans"), [("goal(b,table). goal(a,b).", 1), ("goal(b,c). goal(b,a).", 0)]
)
def test_a_step_whose_effect_auxiliary_is_left_out_still_deletes(goal: str, plans: int) -> None:
    """Found by a probe: `moved/3` feeds both the effect and, through `lifted/2`, the frame's
    exception; the macro left step 1's copy of it out (step 2 changes on/2 too), so step 1's
    delete was lost and b stood on c and on a at once. The macro now registers `lifted(B1)`
    for step 1. Oracle: clingo on the written encoding, the macro alone."""
    domain = read_domain_text(BLOCKS_VIA_AUX, "bw.lp")
    comp = _compose(domain, "macro two(B1,L1,B2,L2) = move(B1,L1) ; move(B2,L2).\n")
    text = emit(domain, comp, sources={"bw.lp": BLOCKS_VIA_AUX})
    facts = f"block(a;b;c). on(a,table,0). on(b,a,0). on(c,table,0). {goal}\n:- move(B,L,T).\n"
    assert _models(text, facts) == plans


WALLS = """#const h=1.
step(0..h).
num(0..6).
{ east(X,S) } :- val(X,S), num(X+1), not wall(X+1,S), step(S), S < h.
val(X+1,S+1) :- east(X,S).
val(V,S+1) :- val(V,S), not east(V,S), step(S), S < h.
wall(X,S+1) :- wall(X,S), not east(X-2,S), step(S), S < h.
:- goal(V), not val(V,h).
"""


@pytest.mark.parametrize(("keep", "plans"), [("", 1), (":- not wall(3,h).", 0)])
def test_a_frame_exception_over_a_term_of_the_fluent_deletes_the_right_atom(
    keep: str, plans: int
) -> None:
    """Found by a probe: `not east(X-2,S)` in the frame of wall(X) was read as the delete
    `wall(_) : X = X-2` (the action's X captured): the macro deleted every wall or none.
    east(X) deletes wall(X+2). Oracle: clingo on the written encoding, the macro alone."""
    domain = read_domain_text(WALLS, "walls.lp")
    (east,) = domain.actions
    (wall,) = [e for e in east.delete if e.atom.pred == "wall"]
    (var,) = [a.name for a in wall.atom.args if isinstance(a, Var)]
    assert var != "X" and strs(wall.condition) == [f"X = {var}-2"]
    comp = _compose(domain, "macro ee(X,Y) = east(X) ; east(Y).\n")
    text = emit(domain, comp, sources={"walls.lp": WALLS})
    facts = f"val(0,0). wall(2,0). wall(3,0). goal(2).\n{keep}\n:- east(X,S).\n"
    assert _models(text, facts) == plans


PULSE = """#const n=4.
time(0..n).
{ a(X,T) } :- p(X), f(X,T), time(T), T < n.
{ b(X,T) } :- p(X), not f(X,T), time(T), T < n.
f(X,T+1) :- b(X,T).
f(X,T+1) :- f(X,T), not a(X,T), time(T), T < n.
:- time(T), #count{ a(X) : a(X,T); b(X) : b(X,T) } > 1.
%@fluent flash/2
flash(X,T+1) :- a(X,T).
:- flash(X,T), b(X,T).
"""


def test_a_fluent_without_a_frame_rule_is_not_carried_through_a_macro() -> None:
    """Found by a probe: `%@fluent flash/2` holds only the step after an `a`; the macro
    `a ; a` kept step 1's flash to its end, and forbade the `b` that the base allows there.
    Refused when an inner step adds or reads it; a last step may add it."""
    domain = read_domain_text(PULSE, "pulse.lp")
    with pytest.raises(
        CompositionError, match="step 1 \\(a\\) adds flash\\(X\\), a fluent with no frame"
    ):
        _compose(domain, "macro aa(X,Y) = a(X) ; a(Y).\n")
    with pytest.raises(CompositionError, match="step 2 \\(b\\) reads flash\\(Y\\)"):
        _compose(domain, "macro xb(X,Y) = b(X) ; b(Y).\n")
    assert _compose(domain, "macro ba(X) = b(X) ; a(X).\n")


def test_an_inferred_binding_with_arithmetic_is_written_as_the_macro_language_reads_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: `macro ee = east ; east.` was written `%@macro ee(X) = east(X) ;
    east(X+1).`, which `plan` and `check` then refused ("unexpected character '+'")."""
    from macrogen.cli import main

    base, spec, out = tmp_path / "walls.lp", tmp_path / "ee.macros", tmp_path / "ee.lp"
    base.write_text(WALLS)
    spec.write_text("macro ee = east ; east.\n")
    inst = tmp_path / "i.lp"
    inst.write_text("val(0,0). wall(3,0). goal(2).\n")
    assert main(["compose", str(base), str(spec), "--out", str(out)]) == 0
    assert "east(X+1)" in out.read_text()
    capsys.readouterr()
    assert main(["plan", str(out), str(inst)]) == 0
    assert "ee(0)  =  east(0) ; east(1)" in capsys.readouterr().out
