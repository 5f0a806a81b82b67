"""Tests of :mod:`macrogen.asp`: clingo's AST into model objects and back to clingo text.

The printing of every rule of every encoding the project reads round-trips through clingo's
parser (``str(rule)`` parsed again gives the same clingo AST string), and so do random rules
built from the model. What the model does not represent is kept as raw text with the reason.
Characters clingo's Python binding cannot report are refused before clingo sees them.
"""

from __future__ import annotations

from pathlib import Path

import clingo.ast as A
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from macrogen.asp import parse_program, parse_sources, rule_from_ast, term_from_ast
from macrogen.errors import EncodingSyntaxError, SourceLocation
from macrogen.incremental import to_multishot
from macrogen.model import (
    NOT,
    NOTNOT,
    POS,
    Agg,
    AggElem,
    Atom,
    BinOp,
    BodyLit,
    Choice,
    Cmp,
    CondLit,
    Fn,
    Interval,
    Lit,
    Num,
    Rule,
    Str,
    Sym,
    Term,
    UnOp,
    Var,
)
from macrogen.timing import analyse

REPO = Path(__file__).resolve().parent.parent
FILES = sorted((REPO / "encodings" / "base").glob("*.lp")) + sorted(
    (REPO / "tests" / "data" / "corpus").glob("*.lp")
)
ENCODINGS = [p for p in FILES if "instance" not in p.name]


def clingo_rules(text: str) -> list[str]:
    """clingo's own printing of the rules of ``text``."""
    out: list[str] = []

    def keep(stm: A.AST) -> None:
        if stm.ast_type == A.ASTType.Rule:
            out.append(str(stm))

    A.parse_string(text, keep)
    return out


def statements(text: str) -> list:  # type: ignore[type-arg]
    return [s for s in parse_sources([("t.lp", text)]).statements if s.kind != "program"]


def one_rule(text: str) -> Rule:
    (stm,) = statements(text)
    assert stm.rule is not None, stm.unsupported
    return stm.rule


def _multishot(path: Path) -> str:
    parsed = parse_program([str(path)])
    return to_multishot(parsed, analyse(parsed)).text()


SOURCES = [(p.name, p.read_text()) for p in FILES] + [
    (f"{p.name} (multi-shot)", _multishot(p)) for p in ENCODINGS
]


@pytest.mark.parametrize(("name", "text"), SOURCES, ids=[n for n, _ in SOURCES])
def test_every_rule_prints_back_to_the_same_clingo_ast(name: str, text: str) -> None:
    rules = [s for s in statements(text) if s.kind == "rule"]
    assert rules
    for s in rules:
        assert s.rule is not None, f"{name}: {s.text} kept raw ({s.unsupported})"
        assert clingo_rules(str(s.rule)) == clingo_rules(s.text), s.text


EXACT = [
    "p(-1) :- q(X - -1).",
    "p(X) :- q(X), X = Y ** 2 ** 3, Y = (1 - 2) - 3, Z = 1 - (2 - 3).",
    "p(|X|) :- q(X), Y = ~X, Z = -X, W = -(X+1), V = -(-X).",
    "p(--1).",
    "p(X) :- q(X), X = -(-1).",
    "p((1,2)) :- q((1,)), r(()).",
    'p("a\\"b\\\\c").',
    "p(X) :- q(X) : r(X), s(X).",
    "p :- #count{ X : q(X) } = 0.",
    "p :- 0 = #count{ X : q(X) }.",
    "p :- not #count{ X : q(X) } > 1.",
    "p :- 1 < #sum{ X,Y : q(X,Y); Z : r(Z) } < 4.",
    "p :- #min{ X : q(X) } = 2.",
    "p :- #sum+{ X : q(X) } >= 2.",
    "p :- { q(X) : r(X) } > 1.",
    "1 { a; b } 2.",
    "{ a(X) : b(X) } :- c.",
    "p(X) :- X = 1..3.",
    "p(1..3).",
    ":- a, b.",
    "-p(X) :- q(X).",
    "p :- not -q(X), r(X).",
    "p :- not not q.",
    "p :- X = a ^ b ? c & d, q(X).",
    "p :- X = (a ? b) & c, q(X).",
    "p :- X = 1 + 2 * 3 \\ 4 / 5, q(X).",
    "p :- X = (1 + 2) * 3, q(X).",
    "p :- X = 2 * (3 * 4), q(X).",
    "p :- X = 2 - (3 + 4), q(X).",
    "p :- X = -2 ** 2, q(X).",
    "p :- X = - (2 ** 2), q(X).",
    "p :- X = f(-a), q(X).",
    "p(X,Y) :- q(X), Y = X / 2, Z = X \\ -2.",
    'p(c) :- q("\u00e9").',
]


@pytest.mark.parametrize("text", EXACT)
def test_constructs_print_back_exactly(text: str) -> None:
    assert clingo_rules(str(one_rule(text))) == clingo_rules(text)


# The model has no sign on comparisons and no guard operators on choices: these are read into
# an equivalent normal form, which is what prints.
NORMAL_FORMS = [
    ("p :- not q < r.", "p :- q >= r."),
    ("p :- q(X), not X = 1.", "p :- q(X), X != 1."),
    ("p :- q(X), not not X = 1.", "p :- q(X), X = 1."),
    ("{ a } = 1.", "1 { a } 1."),
    ("{ a } < 3.", "{ a } 2."),
    ("2 < { a : b }.", "3 { a : b }."),
    ("{ a } > n.", "n+1 { a }."),
    ("3 >= { a }.", "{ a } 3."),
]


@pytest.mark.parametrize(("text", "normal"), NORMAL_FORMS)
def test_normal_forms(text: str, normal: str) -> None:
    assert str(one_rule(text)) == normal


def test_conditional_literal_followed_by_another_literal() -> None:
    text = "p :- q(X) : r(X); s."
    assert clingo_rules(str(one_rule(text))) == clingo_rules(text)


def test_interval_inside_an_operation() -> None:
    text = "p(X) :- X = (1..2)+1."
    assert clingo_rules(str(one_rule(text))) == clingo_rules(text)


def test_xor_binds_loosest() -> None:
    text = "p(1?(2^3))."
    assert clingo_rules(str(one_rule(text))) == clingo_rules(text)


def test_lone_right_guards_are_left_guards() -> None:
    # clingo's own reading, not the model's
    assert str(one_rule("p :- #count{ X : q(X) } < 2.")) == "p :- 2 > #count{ X : q(X) }."


RAW = [
    ("f(1;2,T+1) :- a(T).", "a pool (;)", {("f", 1), ("f", 2), ("a", 1)}),
    ("p(T) ; q(T) :- a(T).", "a disjunctive head", {("p", 1), ("q", 1), ("a", 1)}),
    ("p :- #true.", "#true or #false in a body", {("p", 0)}),
    ("p :- 1 < X < 3, q(X).", "a chained comparison (a < X < b)", {("p", 0), ("q", 1)}),
    ("#sum{ X : p(X) } > 2 :- q.", "an aggregate in a head (#count, #sum)", {("p", 1), ("q", 0)}),
    ("p(@f(1)).", "an external function (@f)", {("p", 1)}),
    ("p :- X = #inf, q(X).", "#inf or #sup", {("p", 0), ("q", 1)}),
    ("&diff{ x-y } <= 3 :- p(Q).", "a theory atom", {("diff", 0), ("p", 1)}),
    ("{ a } != 1.", "a choice bound with !=", {("a", 0)}),
]


@pytest.mark.parametrize(("text", "why", "predicates"), RAW)
def test_what_the_model_cannot_represent_is_kept_raw(
    text: str, why: str, predicates: set[tuple[str, int]]
) -> None:
    (stm,) = statements(text)
    assert stm.raw and stm.rule is None
    assert stm.text == text
    assert stm.unsupported == why
    assert set(stm.predicates) == predicates


def test_pooled_rules_keep_their_alternatives() -> None:
    (stm,) = statements("at((a;b),0).")
    assert stm.raw
    assert [str(r) for r in stm.alternatives] == ["at(a,0).", "at(b,0)."]


# ---------------------------------------------------------------------------------------------
# text and locations


def test_statement_text_and_location_after_multibyte_characters() -> None:
    # clingo counts columns in bytes; the statements' texts are cut where clingo says
    text = 'p("\u00e9\u00e9"). q :- r. %* \u00e9 *% s.\nt.'
    got = [(s.text, str(s.location)) for s in statements(text)]
    assert got == [
        ('p("\u00e9\u00e9").', "t.lp:1:1"),
        ("q :- r.", "t.lp:1:12"),
        ("s.", "t.lp:1:29"),
        ("t.", "t.lp:2:1"),
    ]


@pytest.mark.parametrize(
    ("text", "line", "column"),
    [
        ("p :- q(\u00e9).", 1, 8),
        ("p.\n  \u00e9", 2, 3),
        ('p("\u00e9") :- q. r(\u00e4).', 1, 16),
        ("%* \u00e9 %* nested *% \u00e9 *% p. \u00e9", 1, 27),
        ("% \u00e9\n\u00e9", 2, 1),
    ],
)
def test_characters_clingo_cannot_report_are_refused(text: str, line: int, column: int) -> None:
    with pytest.raises(EncodingSyntaxError) as info:
        parse_sources([("u.lp", text)])
    assert info.value.location == SourceLocation("u.lp", line, column)
    assert "unexpected character" in str(info.value)


@pytest.mark.parametrize(
    "text",
    ['p("\u00e9").', "p. % \u00e9", "p. %* \u00e9 *%", '%* "\u00e9 *% p.', 'p("\\"\u00e9").'],
)
def test_any_character_in_strings_and_comments(text: str) -> None:
    assert [s.kind for s in statements(text)] == ["rule"]


def test_syntax_errors_carry_clingos_location() -> None:
    with pytest.raises(EncodingSyntaxError) as info:
        parse_sources([("s.lp", "p.\nq :- r s.\n")])
    assert info.value.location == SourceLocation("s.lp", 2, 8)
    assert str(info.value).startswith("s.lp:2:8: syntax error, unexpected <IDENTIFIER>")


# ---------------------------------------------------------------------------------------------
# property: random rules of the model print as clingo text that reads back into them

NAMES = st.sampled_from(["a", "b", "p", "q", "ok"])
VARS = st.sampled_from(["X", "Y", "T", "_"])


def _terms() -> st.SearchStrategy[Term]:
    leaves = st.one_of(
        VARS.map(Var),
        st.integers(-20, 20).map(Num),
        NAMES.map(Sym),
        st.text(alphabet='ab"\\\n\u00e9', max_size=4).map(Str),
    )

    def extend(inner: st.SearchStrategy[Term]) -> st.SearchStrategy[Term]:
        ops = st.sampled_from(["+", "-", "*", "/", "\\", "**", "&", "?", "^"])
        return st.one_of(
            st.builds(BinOp, ops, inner, inner),
            st.builds(UnOp, st.sampled_from(["-", "~", "|"]), inner).filter(
                lambda u: not (u.op == "-" and isinstance(u.arg, Num))  # that is a number
            ),
            st.builds(Fn, NAMES, st.lists(inner, min_size=1, max_size=3).map(tuple)),
            st.builds(Fn, st.just(""), st.lists(inner, max_size=3).map(tuple)),
        )

    return st.recursive(leaves, extend, max_leaves=6)


TERMS = _terms()
TOP_TERMS = TERMS | st.builds(Interval, TERMS, TERMS)
ATOMS = st.builds(Atom, NAMES, st.lists(TOP_TERMS, max_size=3).map(tuple), st.booleans())
CMP_OPS = st.sampled_from(["<", "<=", ">", ">=", "=", "!="])
LITS = st.builds(Lit, ATOMS, st.sampled_from([POS, NOT, NOTNOT]))
CMPS = st.builds(Cmp, CMP_OPS, TERMS, TERMS)
CONDITION = st.lists(LITS | CMPS, max_size=2).map(tuple)
# clingo itself reads a lone right guard `AGG < t` as the left guard `t > AGG`: the model
# holds a right guard only next to a left one
GUARDS = st.one_of(
    st.tuples(st.none(), st.none()),
    st.tuples(st.tuples(TERMS, CMP_OPS), st.none() | st.tuples(CMP_OPS, TERMS)),
)
AGGS = st.builds(
    lambda f, e, g, s: Agg(f, e, g[0], g[1], s),
    st.sampled_from(["#count", "#sum", "#sum+", "#min", "#max"]),
    st.lists(
        st.builds(AggElem, st.lists(TERMS, min_size=1, max_size=2).map(tuple), CONDITION),
        min_size=1,
        max_size=2,
    ).map(tuple),
    GUARDS,
    st.sampled_from([POS, NOT, NOTNOT]),
) | st.builds(
    lambda f, e, g, s: Agg(f, e, g[0], g[1], s),
    st.just(""),
    st.lists(st.builds(CondLit, LITS, CONDITION), min_size=1, max_size=2).map(tuple),
    GUARDS,
    st.sampled_from([POS, NOT]),
)
COND_LITS = st.builds(CondLit, LITS, st.lists(LITS | CMPS, min_size=1, max_size=2).map(tuple))


@st.composite
def rules(draw: st.DrawFn) -> Rule:
    body: list[BodyLit] = draw(st.lists(LITS | CMPS | AGGS, max_size=3))
    if draw(st.booleans()):
        body.append(draw(COND_LITS))  # last: a ',' after it would extend its condition (xfail)
    kind = draw(st.sampled_from(["atom", "choice", "constraint"]))
    head: Atom | Choice | None = None
    if kind == "atom":
        head = draw(ATOMS)
    elif kind == "choice":
        elements = draw(
            st.lists(st.builds(CondLit, st.builds(Lit, ATOMS), CONDITION), min_size=1, max_size=2)
        )
        lower = draw(st.none() | TERMS)
        upper = draw(st.none() | TERMS)
        head = Choice(tuple(elements), lower, upper)
    elif not body:
        body.append(draw(LITS))
    return Rule(head, tuple(body))


@settings(deadline=None, max_examples=200, suppress_health_check=[HealthCheck.too_slow])
@given(rules())
def test_random_rules_print_as_clingo_text_that_reads_back_into_them(rule: Rule) -> None:
    text = str(rule)
    parsed: list[A.AST] = []
    A.parse_string(text, lambda s: parsed.append(s) if s.ast_type == A.ASTType.Rule else None)
    assert len(parsed) == 1, text
    again = rule_from_ast(parsed[0], SourceLocation("t.lp", 1, 1))
    assert again == rule, text
    assert clingo_rules(str(again)) == clingo_rules(text)


@settings(deadline=None, max_examples=200)
@given(TOP_TERMS)
def test_random_terms_round_trip(term: Term) -> None:
    seen: list[Term] = []

    def keep(stm: A.AST) -> None:
        if stm.ast_type == A.ASTType.Rule:
            seen.append(term_from_ast(stm.head.atom.symbol.arguments[0]))

    A.parse_string(f"p({term}).", keep)
    assert seen == [term]
