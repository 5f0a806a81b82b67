"""PDDL as a front end: reading domains into schemas, refusals, macro domains written back."""

from __future__ import annotations

import json
import re
from pathlib import Path

import clingo
import pytest
import strips
from hypothesis import HealthCheck, assume, given, settings

from macrogen.cli import main
from macrogen.compose import compose_all
from macrogen.describe import domain_text
from macrogen.errors import InputError
from macrogen.model import NOT, Atom, Cmp, Effect, Lit, Sym, Var
from macrogen.parse import read_domain_text
from macrogen.pddl import asp_outputs, load_pddl_domain, read_pddl_text
from macrogen.pddl.asp import domain_asp, problem_asp
from macrogen.pddl.writer import macro_domain_text, schemas_domain_text
from macrogen.spec import parse_spec

DATA = Path(__file__).parent / "data" / "pddl"
GRIPPER = str(DATA / "gripper.pddl")
BLOCKS = str(DATA / "blocks.pddl")
BRIEFCASE = str(DATA / "briefcase.pddl")


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


# ---------------------------------------------------------------------------------------------
# reading

GRIPPER_TABLE = """\
move(From,To)    {f}:7:3
  static     room(From); room(To); From != To
  pre        at_robby(From)
  add        at_robby(To)
  del        at_robby(From)

pick(B,R,G)    {f}:11:3
  static     ball(B); room(R); gripper(G)
  pre        at(B,R); at_robby(R); free(G)
  add        carry(B,G)
  del        at(B,R); free(G)

drop(B,R,G)    {f}:15:3
  static     ball(B); room(R); gripper(G)
  pre        carry(B,G); at_robby(R)
  add        at(B,R); free(G)
  del        carry(B,G)

fluents      at/3, at_robby/2, carry/3, free/2
statics      ball/1, gripper/1, room/1
auxiliaries  -
horizon      -
convention   pddl
"""


def test_parse_gripper_table(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "parse", GRIPPER)
    assert (code, err) == (0, "")
    assert out == GRIPPER_TABLE.format(f=GRIPPER)


def test_blocks_schemas() -> None:
    d = load_pddl_domain(BLOCKS).domain
    assert [a.name for a in d.actions] == ["pick_up", "put_down", "stack", "unstack"]
    unstack = d.actions[3]
    assert unstack.params == ("X", "Y")
    assert [str(a) for a in unstack.pre] == ["on(X,Y)", "clear(X)", "handempty"]
    assert [str(e) for e in unstack.add] == ["holding(X)", "clear(Y)"]
    assert [str(e) for e in unstack.delete] == ["on(X,Y)", "clear(X)", "handempty"]
    assert [str(f) for f in d.fluents] == [
        "clear/2",
        "handempty/1",
        "holding/2",
        "on/3",
        "ontable/2",
    ]
    assert [str(s) for s in d.statics] == ["block/1"]


def test_briefcase_conditional_forall_negative_constants() -> None:
    d = load_pddl_domain(BRIEFCASE).domain
    move = d.action("move")
    assert move is not None
    x, to, frm = Var("X"), Var("To"), Var("From")
    case = Sym("case")
    assert move.static[-1] == Cmp("!=", frm, to)
    assert move.pre == (Atom("at", (case, frm)),)
    assert move.add == (Effect(Atom("at", (case, to))),)
    cond = (Lit(Atom("portable", (x,))), Lit(Atom("in", (x,))))
    assert move.conditional == (Effect(Atom("at", (x, to)), cond),)
    assert move.delete == (Effect(Atom("at", (case, frm))), Effect(Atom("at", (x, frm)), cond))
    put_in = d.action("put_in")
    assert put_in is not None
    assert put_in.pre_neg == (Atom("in", (x,)), Atom("locked"))
    # the subtype is a static rule, as in an ASP encoding (`thing(X) :- portable(X).`)
    assert [s.text for s in d.statements] == ["thing(X) :- portable(X)."]


def test_static_preconditions_are_static() -> None:
    text = """(define (domain d) (:requirements :strips :negative-preconditions)
      (:predicates (link ?a ?b) (at ?a) (bad ?a))
      (:action go :parameters (?a ?b)
        :precondition (and (at ?a) (link ?a ?b) (not (bad ?b)))
        :effect (and (at ?b) (not (at ?a)))))"""
    go = read_pddl_text(text, "d.pddl").domain.actions[0]
    assert go.static == (
        Lit(Atom("link", (Var("A"), Var("B")))),
        Lit(Atom("bad", (Var("B"),)), NOT),
    )
    assert go.pre == (Atom("at", (Var("A"),)),)


# ---------------------------------------------------------------------------------------------
# refusals: one line, file:line:col, exit 2, nothing written

HEAD = "(define (domain d)\n"


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        (
            HEAD + " (:requirements :strips :durative-actions))",
            "2:25",
            ":durative-actions is not read",
        ),
        (HEAD + " (:requirements :adl))", "2:17", ":adl is not read"),
        (HEAD + " (:requirements :numeric-fluents))", "2:17", ":numeric-fluents is not read"),
        (HEAD + " (:requirements :derived-predicates))", "2:17", ":derived-predicates is not"),
        (HEAD + " (:requirements :action-costs))", "2:17", ":action-costs is not read"),
        (HEAD + " (:functions (f)))", "2:2", ":functions (numeric fluents) is not read"),
        (HEAD + " (:derived (p) (q)))", "2:2", ":derived (derived predicates) is not read"),
        (HEAD + " (:durative-action a))", "2:2", ":durative-action is not read"),
        (
            HEAD + " (:predicates (p) (q))\n (:action a :parameters ()\n"
            "  :precondition (or (p) (q)) :effect (p)))",
            "4:17",
            "a disjunction 'or' (:disjunctive-preconditions) is not read",
        ),
        (
            HEAD + " (:predicates (p ?x))\n (:action a :parameters ()\n"
            "  :precondition (exists (?x) (p ?x)) :effect (p ?x)))",
            "4:17",
            "an existential 'exists' (:existential-preconditions) is not read",
        ),
        (
            HEAD + " (:predicates (p ?x))\n (:action a :parameters ()\n"
            "  :precondition (forall (?x) (p ?x)) :effect (p ?x)))",
            "4:17",
            "a universal precondition 'forall' (:universal-preconditions) is not read",
        ),
        (
            HEAD + " (:predicates (p))\n (:action a :parameters ()\n"
            "  :effect (increase (total-cost) 1)))",
            "4:11",
            "a numeric effect 'increase' (:numeric-fluents) is not read",
        ),
        (
            HEAD + " (:types a b)\n (:predicates (p))\n (:action x :parameters (?v - (either a b))"
            "\n  :effect (p)))",
            "4:31",
            "an 'either' type is not read",
        ),
        (
            HEAD + " (:predicates (p))\n (:action a :parameters () :effect (p))",
            "1:1",
            "never closed",
        ),
        (
            HEAD + " (:predicates (p))\n (:action a :parameters () :effekt (p)))",
            "3:28",
            "unexpected ':effekt'",
        ),
        ("(define (problem p) (:domain d))", "1:1", "not a PDDL domain (a problem file?)"),
        (
            HEAD + " (:predicates (p ?x))\n (:action a :parameters (?x ?y)\n"
            "  :precondition (and (p ?x) (not (= ?x ?y))) :effect (p ?y)))",
            "4:34",
            "this needs :equality: declare it in (:requirements ...)",
        ),
    ],
)
def test_refusals(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, where: str, message: str
) -> None:
    path = tmp_path / "d.pddl"
    path.write_text(text)
    code, out, err = run(capsys, "parse", str(path))
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"{path}:{where}: ")
    assert message in err


def test_undeclared_variable_refused() -> None:
    text = HEAD + " (:predicates (p ?x))\n (:action a :parameters () :effect (p ?y)))"
    with pytest.raises(InputError, match=r"d.pddl:3:39: the variable \?y is not a parameter"):
        read_pddl_text(text, "d.pddl")


# ---------------------------------------------------------------------------------------------
# writing


@pytest.mark.parametrize("path", [GRIPPER, BLOCKS, BRIEFCASE])
def test_round_trip_schemas(path: str) -> None:
    """PDDL -> schemas -> PDDL -> schemas gives the same schemas."""
    source = load_pddl_domain(path)
    again = read_pddl_text(schemas_domain_text(source, source.domain.actions), "again.pddl")

    assert {a.name: a for a in again.domain.actions} == {a.name: a for a in source.domain.actions}
    assert again.domain.fluents == source.domain.fluents
    assert again.domain.statics == source.domain.statics


def test_compose_pick_move_gripper(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "g.macros"
    spec.write_text("macro pick_move = pick ; move.\n")
    out = tmp_path / "macro-domain.pddl"
    code, _, err = run(capsys, "compose", GRIPPER, str(spec), "--out", str(out))
    assert (code, err) == (0, "")
    back = load_pddl_domain(str(out)).domain
    assert [a.name for a in back.actions] == ["drop", "move", "pick", "pick_move"]
    m = back.action("pick_move")
    assert m is not None
    # by hand: pick(B,R,G) ; move(R,To)
    #   pre = pre(pick) ∪ (pre(move) \ add(pick)) = {at(B,R), at_robby(R), free(G)}
    #   add = (add(pick) \ del(move)) ∪ add(move) = {carry(B,G), at_robby(To)}
    #   del = (del(pick) \ add(move)) ∪ del(move) = {at(B,R), free(G), at_robby(R)}
    #   static: the four parameters typed, and move's From != To with From = R
    assert m.params == ("B", "R", "G", "To")
    assert set(map(str, m.pre)) == {"at(B,R)", "at_robby(R)", "free(G)"}
    assert m.pre_neg == ()
    assert {str(e) for e in m.add} == {"carry(B,G)", "at_robby(To)"}
    assert {str(e) for e in m.delete} == {"at(B,R)", "free(G)", "at_robby(R)"}
    assert set(map(str, m.static)) == {"ball(B)", "room(R)", "gripper(G)", "room(To)", "R != To"}
    # the simple actions are written as they were
    base = load_pddl_domain(GRIPPER).domain
    for a in base.actions:
        assert back.action(a.name) == a


def test_compose_round_trip_macros_briefcase(tmp_path: Path) -> None:
    """Macros with conditional effects under forall, written and read back, are the composed
    schemas (literal order aside)."""
    source = load_pddl_domain(BRIEFCASE)
    specs = parse_spec("macro out_move = move ; take_out.\nmacro go = unlock ; move.\n", "b.macros")
    comps = compose_all(source.domain, specs)
    assert all(not c.rules for c in comps)
    assert all(c.macro.schema.conditional for c in comps)
    back = read_pddl_text(macro_domain_text(source, comps), "m.pddl").domain
    for c in comps:
        m, b = c.macro.schema, back.action(c.macro.name)
        assert b is not None
        assert b.params == m.params
        for part in ("static", "pre", "pre_neg", "add", "delete", "conditional"):
            assert set(getattr(b, part)) == set(getattr(m, part)), part


def test_compose_refuses_intermediate_states(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """put_in ; move: move's conditional effect reads in(X) after put_in changed it, which the
    composer states with rules of the macro's own: PDDL cannot, and the command says so."""
    spec = tmp_path / "b.macros"
    spec.write_text("macro load_go = put_in ; move.\n")
    out = tmp_path / "m.pddl"
    code, _, err = run(capsys, "compose", BRIEFCASE, str(spec), "--out", str(out))
    assert code == 2 and not out.exists()
    assert "macro 'load_go' cannot be written in PDDL: its composition needs rules" in err
    assert err.count("\n") == 1


def test_compose_only_macros_and_refusals(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "g.macros"
    spec.write_text("macro pick_move = pick ; move.\n")
    out = tmp_path / "m.pddl"
    code, _, _ = run(capsys, "compose", GRIPPER, str(spec), "--out", str(out), "--only-macros")
    assert code == 0
    assert [a.name for a in load_pddl_domain(str(out)).domain.actions] == ["pick_move"]
    lp = tmp_path / "m.lp"
    code, _, err = run(capsys, "compose", GRIPPER, str(spec), "--out", str(lp), "--to", "pddl")
    assert code == 2 and "give --out FILE.pddl" in err and not lp.exists()
    code, _, err = run(capsys, "compose", GRIPPER, str(spec), "--out", str(out), "--to", "asp")
    assert code == 2 and "give --out FILE.lp" in err
    code, _, err = run(
        capsys, "compose", GRIPPER, str(spec), "--out", str(tmp_path / "i.pddl"), "--incremental"
    )
    assert code == 2 and "are for --to asp" in err and not (tmp_path / "i.pddl").exists()


def test_domain_text_of_pddl_is_the_same_table_as_asp() -> None:
    """The table of a PDDL domain is the one `macrogen parse` prints for an ASP encoding."""
    d = load_pddl_domain(GRIPPER).domain
    assert domain_text(d).startswith("move(From,To)")


# ---------------------------------------------------------------------------------------------
# properties on random STRIPS domains (tests/strips.py): the PDDL reading is the ASP reading


def _pddl_arg(a: object) -> str:
    return f"?{str(a).lower()}" if isinstance(a, str) else f"o{a}"


def _pddl_lit(f: str, args: tuple[object, ...], neg: bool = False) -> str:
    text = f"({' '.join([f, *map(_pddl_arg, args)])})"
    return f"(not {text})" if neg else text


def render_pddl(dom: strips.Dom) -> str:
    """The random domain as PDDL (objects o1..o3 as constants of type obj)."""
    preds = " ".join(
        f"({f} {' '.join(f'?v{i} - obj' for i in range(n))})" for f, n in strips.FLUENTS.items()
    )
    out = [
        "(define (domain random)",
        "(:requirements :strips :typing :negative-preconditions :equality)",
        "(:types obj) (:constants o1 o2 o3 - obj)",
        f"(:predicates {preds})",
    ]
    for a in dom.actions:
        params = " ".join(f"?{p.lower()} - obj" for p in a.params)
        pre = [_pddl_lit(f, args) for f, args in a.pre]
        pre += [f"(not (= ?{x.lower()} ?{y.lower()}))" for x, y in a.differ]
        pre += [_pddl_lit(f, args, True) for f, args in a.pre_neg]
        eff = [_pddl_lit(f, args) for f, args in a.add]
        eff += [_pddl_lit(f, args, True) for f, args in a.delete]
        out.append(
            f"(:action {a.name} :parameters ({params}) :precondition (and {' '.join(pre)}) "
            f":effect (and {' '.join(eff)}))"
        )
    return "\n".join(out) + ")\n"


def _strings(xs: object) -> set[str]:
    """Literals as text, ASP's numbers written as the PDDL constants (1 is o1)."""
    return {re.sub(r"\b([123])\b", r"o\1", str(x)) for x in xs}  # type: ignore[attr-defined]


@settings(
    deadline=None,
    max_examples=40,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(dom=strips.domain(plain=True))
def test_pddl_reading_is_the_asp_reading(dom: strips.Dom) -> None:
    assume(all("_" not in args for a in dom.actions for _, args in a.delete))
    asp = read_domain_text(strips.render(dom), "random.lp")
    pddl = read_pddl_text(render_pddl(dom), "random.pddl")
    for a in dom.actions:
        x, y = asp.action(a.name), pddl.domain.action(a.name)
        assert x is not None and y is not None
        assert x.params == y.params
        # a predicate no action changes is static in PDDL (ASP: a fluent by its frame rule)
        fixed = {s.name for s in pddl.domain.statics}
        static = [*x.static, *(Lit(p) for p in x.pre if p.pred in fixed)]
        static += [Lit(p, NOT) for p in x.pre_neg if p.pred in fixed]
        assert _strings(static) == _strings(y.static)
        assert _strings(p for p in x.pre if p.pred not in fixed) == _strings(y.pre)
        assert _strings(p for p in x.pre_neg if p.pred not in fixed) == _strings(y.pre_neg)
        for part in ("add", "delete", "conditional"):
            assert _strings(e.atom for e in getattr(x, part)) == _strings(
                e.atom for e in getattr(y, part)
            ), part
    # and back: the schemas written as PDDL read as the same schemas
    again = read_pddl_text(schemas_domain_text(pddl, pddl.domain.actions), "again.pddl")
    assert {a.name: a for a in again.domain.actions} == {a.name: a for a in pddl.domain.actions}


# ---------------------------------------------------------------------------------------------
# PDDL to ASP: clingo plans the translated problems at the optimal lengths computed by hand


def _solvable(program: str, horizon: int) -> bool:
    ctl = clingo.Control(["-c", f"timemax={horizon}", "--warn=none"])
    ctl.add("base", [], program)
    ctl.ground([("base", [])])
    return bool(ctl.solve().satisfiable)


def test_to_asp_gripper_plans_at_the_optimal_length(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Two balls from rooma to roomb: pick, pick, move, drop, drop (5 steps; 4 cannot: two
    picks, two drops and a move). With pick_move the pick before the move and the move are one
    step: 4 (3 cannot: only one move to merge)."""
    problem = str(DATA / "gripper-2balls.pddl")
    spec = str(DATA / "gripper.macros")
    out = tmp_path / "g.lp"
    code, _, err = run(
        capsys, "compose", GRIPPER, spec, "--to", "asp", "--out", str(out), "--problem", problem
    )
    assert (code, err) == (0, "")
    facts = (tmp_path / "gripper-2balls.lp").read_text()
    macros = out.read_text() + facts
    simple = load_pddl_domain(GRIPPER)
    plain = domain_asp(simple) + facts
    assert (_solvable(plain, 4), _solvable(plain, 5)) == (False, True)
    assert (_solvable(macros, 3), _solvable(macros, 4)) == (False, True)
    # the translated encoding reads back as the PDDL schemas (the ASP parser as the oracle)
    asp = read_domain_text(domain_asp(simple), "g.lp")
    for a in simple.domain.actions:
        b = asp.action(a.name)
        assert b is not None
        assert (b.params, b.static, b.pre, b.pre_neg) == (a.params, a.static, a.pre, a.pre_neg)
        assert [e.atom for e in b.add] == [e.atom for e in a.add]
        assert {e.atom for e in b.delete} == {e.atom for e in a.delete}


def test_to_asp_briefcase_conditional_effects(tmp_path: Path) -> None:
    """The case carries the paper (a conditional effect under forall): 3 steps, not 2."""
    problem = str(DATA / "briefcase-1.pddl")
    (_, encoding), (_, facts) = asp_outputs(
        BRIEFCASE, str(DATA / "briefcase.macros"), str(tmp_path / "b.lp"), [problem]
    )
    plain = domain_asp(load_pddl_domain(BRIEFCASE)) + facts
    assert (_solvable(plain, 2), _solvable(plain, 3)) == (False, True)
    # go_out = move ; take_out: the last two steps in one
    assert (_solvable(encoding + facts, 1), _solvable(encoding + facts, 2)) == (False, True)


def test_to_asp_blocks_sussman() -> None:
    facts = problem_asp(load_pddl_domain(BLOCKS), str(DATA / "blocks-sussman.pddl"))
    plain = domain_asp(load_pddl_domain(BLOCKS)) + facts
    assert (_solvable(plain, 5), _solvable(plain, 6)) == (False, True)


def test_macrogen_plan_on_the_translation(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """macrogen's planner on the translated gripper: optimal 4 steps with pick_move, whose
    expansion (5 simple steps) replays on the simple actions."""
    out = tmp_path / "g.lp"
    problem = str(DATA / "gripper-2balls.pddl")
    spec = str(DATA / "gripper.macros")
    assert run(capsys, "compose", GRIPPER, spec, "--out", str(out), "--problem", problem)[0] == 0
    code, text, _ = run(capsys, "plan", str(out), str(tmp_path / "gripper-2balls.lp"), "--json")
    data = json.loads(text)
    assert code == 0 and data["optimal"] and data["length"] == 4
    assert data["stats"]["expansion_replayed"] and data["stats"]["expanded_length"] == 5
    assert [s["action"] for s in data["plan"]].count("pick_move") == 1


def test_variable_t_is_not_the_time_step() -> None:
    text = """(define (domain d) (:requirements :strips)
      (:predicates (at ?a ?b))
      (:action go :parameters (?t ?t2) :precondition (at ?t ?t2) :effect (not (at ?t ?t2))))"""
    source = read_pddl_text(text, "d.pddl")
    go = source.domain.actions[0]
    assert go.params == ("Tt", "Tt2")
    again = read_pddl_text(schemas_domain_text(source, source.domain.actions), "again.pddl")
    assert again.domain.actions == source.domain.actions


def test_to_asp_refuses_its_own_names() -> None:
    text = """(define (domain d) (:requirements :strips)
      (:predicates (time ?a) (p ?a))
      (:action go :parameters (?a) :precondition (time ?a) :effect (p ?a)))"""
    with pytest.raises(InputError, match="'time' is one the ASP translation uses"):
        domain_asp(read_pddl_text(text, "d.pddl"))


def test_macro_with_a_constant_argument(tmp_path: Path) -> None:
    """A step bound to the domain's constant home: its type condition place(home) is met by
    the constant's declared type and is not written as a predicate."""
    source = load_pddl_domain(BRIEFCASE)
    comps = compose_all(source.domain, parse_spec("macro home_lock = move(F,home) ; lock.", "h"))
    m = read_pddl_text(macro_domain_text(source, comps), "m.pddl").domain.action("home_lock")
    assert m is not None
    assert m.params == ("F",)
    assert {str(b) for b in m.static} == {"place(F)", "F != home"}
    assert {str(e) for e in m.add} == {"at(case,home)", "locked"}
    assert {str(e) for e in m.conditional} == {"at(X_s1,home) : portable(X_s1), in(X_s1)"}


def test_written_macro_domain_plans_at_the_optimal_length(tmp_path: Path) -> None:
    """The PDDL macro domain, read back and translated (the macro as a PDDL action, not as the
    ASP emitter writes it), plans gripper in 4 steps (see above) and the Sussman anomaly in 5:
    unstack ; put_down moves C in one step, A and B still need two each (no macro stacks)."""
    for domain, spec, problem, lengths in (
        (GRIPPER, "macro pick_move = pick ; move.", "gripper-2balls.pddl", (3, 4)),
        (BLOCKS, "macro clear_it = unstack ; put_down.", "blocks-sussman.pddl", (4, 5)),
    ):
        source = load_pddl_domain(domain)
        comps = compose_all(source.domain, parse_spec(spec, "s.macros"))
        written = tmp_path / "m.pddl"
        written.write_text(macro_domain_text(source, comps))
        back = load_pddl_domain(str(written))
        program = domain_asp(back) + problem_asp(back, str(DATA / problem))
        assert (_solvable(program, lengths[0]), _solvable(program, lengths[1])) == (False, True)
