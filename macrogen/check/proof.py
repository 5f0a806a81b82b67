"""The symbolic check: each macro against the composition of its sequence, for all instances.

For every macro (its sequence from a ``%@macro`` directive, a spec, or its name), the
sequence is composed over the base's schemas (:func:`macrogen.compose.compose`) and the
result is compared with the macro's own rule as the parser reads it: static conditions,
preconditions, negative preconditions, other conditions, the choice bound, adds, deletes,
conditional effects, local constraints and auxiliary rules, equal up to a renaming of the
variables that are not the macro's parameters and up to entailment of static conditions
(:mod:`macrogen.check.entail`). The simple actions that the macro encoding keeps are compared
with the base's the same way, and the rest of the program (static rules, constraints, goal,
frame rules less the exceptions that name actions) statement by statement.

Where all match, the macro encoding is *proved*: every macro step has, on every state of
every instance, the successors of its sequence, as far as the parser's reading of the two
encodings goes (the parser is the semantics here; the instance checks test it). Where they
differ, each difference is a literal in clingo syntax and the step it comes from.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, replace
from enum import Enum
from typing import Any

from macrogen.check.compare import KINDS, Found, compare_sides
from macrogen.check.entail import static_rules
from macrogen.check.helpers import match_helpers
from macrogen.check.macromaps import MacroMap
from macrogen.check.match import rename_lit
from macrogen.check.sides import Side, side_of
from macrogen.errors import MacrogenError, SourceLocation
from macrogen.model import (
    NOT,
    ActionSchema,
    Agg,
    AggElem,
    Atom,
    BodyLit,
    CondLit,
    Domain,
    Effect,
    Fn,
    Lit,
    LocalConstraint,
    Rule,
    Statement,
    Term,
    Var,
    map_rule,
    map_terms,
    term_vars,
)
from macrogen.spec import MacroSpec, SpecStep

__all__ = ["Difference", "MacroProof", "ProofReport", "ProofStatus", "prove"]


class ProofStatus(Enum):
    PROVED = "proved"
    NOT_PROVED = "not proved"  # the rules differ: the differences say where
    UNDECIDED = "undecided"  # the comparison could not be made: the notes say why


@dataclass(frozen=True)
class Difference:
    """One literal that one side has and the other lacks, in clingo syntax, with the step
    of the sequence it comes from (``origin``) and, for fluents, the fluent atom and how a
    state must hold it for the difference to show (``want``: ``present`` or ``absent``)."""

    side: str  # lacks (the macro lacks it) or has (the macro has it besides)
    kind: str
    literal: str
    text: str
    origin: str = ""
    fluent: Atom | None = None
    want: str | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "side": self.side,
            "kind": KINDS.get(self.kind, self.kind),
            "literal": self.literal,
            "origin": self.origin,
            "text": self.text,
        }


@dataclass(frozen=True)
class MacroProof:
    """The symbolic check of one macro (``kind`` ``macro``) or kept simple action
    (``kept``)."""

    name: str
    kind: str
    status: ProofStatus
    differences: tuple[Difference, ...] = ()
    notes: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "kind": self.kind,
            "status": self.status.value,
            "differences": [d.to_json() for d in self.differences],
            "notes": list(self.notes),
        }


@dataclass(frozen=True)
class ProofReport:
    """Every macro's and kept action's symbolic check, and the statements of the macro
    encoding's other rules that differ from the base's."""

    macros: tuple[MacroProof, ...]
    program: tuple[Difference, ...] = ()
    error: str | None = None  # why there is no symbolic check at all

    @property
    def status(self) -> ProofStatus:
        if self.error is not None:
            return ProofStatus.UNDECIDED
        statuses = {m.status for m in self.macros}
        if ProofStatus.NOT_PROVED in statuses or self.program:
            return ProofStatus.NOT_PROVED
        if ProofStatus.UNDECIDED in statuses:
            return ProofStatus.UNDECIDED
        return ProofStatus.PROVED

    def differences(self) -> list[Difference]:
        return [d for m in self.macros for d in m.differences] + list(self.program)

    def of(self, name: str) -> MacroProof | None:
        return next((m for m in self.macros if m.name == name), None)

    def to_json(self) -> dict[str, Any]:
        return {
            "status": self.status.value,
            "macros": [m.to_json() for m in self.macros],
            "program": [d.to_json() for d in self.program],
            "error": self.error,
        }


def _text(f: Found, subject: str, reference: str) -> str:
    what = f"the {KINDS.get(f.kind, f.kind)} {f.literal}"
    if f.side == "lacks":
        return f"{subject} lacks {what}" + (f" of {f.origin}" if f.origin else f" of {reference}")
    return f"{subject} has {what}, which {reference} does not have"


def _difference(f: Found, subject: str, reference: str) -> Difference:
    return Difference(
        f.side, f.kind, f.literal, _text(f, subject, reference), f.origin, f.fluent, f.want
    )


# ---------------------------------------------------------------------------------------------
# renaming a schema


def _term_sub(sub: dict[str, Term]) -> Any:
    def one(t: Term) -> Term | None:
        return sub.get(t.name) if isinstance(t, Var) else None

    return lambda t: map_terms(t, one)


def _rename_schema(a: ActionSchema, sub: dict[str, Term], name: str | None = None) -> ActionSchema:
    """``a`` with its variables replaced as ``sub`` says (parameters included)."""
    f = _term_sub(sub)
    names = {k: str(v) for k, v in sub.items()}

    def lit(b: BodyLit) -> BodyLit:
        return rename_lit(b, names)

    def atom(x: Atom) -> Atom:
        out = lit(Lit(x))
        assert isinstance(out, Lit)
        return out.atom

    def eff(e: Effect) -> Effect:
        return replace(e, atom=atom(e.atom), condition=tuple(lit(c) for c in e.condition))

    params = tuple(str(sub.get(p, Var(p))) for p in a.params)
    return replace(
        a,
        name=name or a.name,
        params=params,
        static=tuple(lit(b) for b in a.static),
        pre=tuple(atom(x) for x in a.pre),
        pre_neg=tuple(atom(x) for x in a.pre_neg),
        pre_other=tuple(lit(b) for b in a.pre_other),
        add=tuple(eff(e) for e in a.add),
        delete=tuple(eff(e) for e in a.delete),
        conditional=tuple(eff(e) for e in a.conditional),
        constraints=tuple(
            LocalConstraint(tuple(lit(b) for b in c.body), tuple(map_rule(h, f) for h in c.helpers))
            for c in a.constraints
        ),
        registry=tuple(map_rule(r, f) for r in a.registry),
        choice_upper=None if a.choice_upper is None else f(a.choice_upper),
    )


def _schema_vars(a: ActionSchema) -> set[str]:
    out = set(a.params)
    for r in _rules_of(a):
        for x in (r.head,) if isinstance(r.head, Atom) else ():
            out.update(x.vars())
        for b in r.body:
            out.update(_vars(b))
    return out


def _rules_of(a: ActionSchema) -> list[Rule]:
    """Every literal of ``a`` as the bodies of a few rules (to collect its variables)."""
    rules = [Rule(None, (*a.static, *a.pre_other, *map(Lit, (*a.pre, *a.pre_neg))))]
    for e in (*a.add, *a.delete, *a.conditional):
        rules.append(Rule(e.atom, e.condition))
    for c in a.constraints:
        rules.append(Rule(None, c.body))
        rules.extend(c.helpers)
    rules.extend(a.registry)
    return rules


def _vars(b: BodyLit) -> set[str]:
    out: set[str] = set()

    def record(t: Term) -> Term:
        out.update(term_vars(t))
        return t

    map_rule(Rule(None, (b,)), record)
    return out


def _onto(mine: ActionSchema, params: Sequence[str]) -> ActionSchema:
    """``mine`` with its parameters renamed positionally onto ``params`` and its other
    variables renamed apart from them."""
    sub: dict[str, Term] = {p: Var(q) for p, q in zip(mine.params, params, strict=True)}
    taken = set(params)
    for v in sorted(_schema_vars(mine) - set(mine.params) - {"T"}):
        new = v
        while new in taken:
            new += "_m"
        taken.add(new)
        if new != v:
            sub[v] = Var(new)
    return _rename_schema(mine, sub)


# ---------------------------------------------------------------------------------------------
# one macro


def _timed(*domains: Domain) -> set[tuple[str, int]]:
    return {(n, a) for d in domains for n, a, _ in d.time_positions}


def _flat_spec(m: MacroMap) -> MacroSpec:
    """The macro's sequence as a spec with every binding explicit; the head is the
    parameters that the steps use, then the steps' other (existential) variables."""
    used: list[str] = []
    for _, args in m.steps:
        for a in args:
            used.extend(v for v in term_vars(a) if v not in used)
    params = [p for p in m.params if p in used] + [v for v in used if v not in m.params]
    where = m.location or SourceLocation("<check>")
    steps = tuple(SpecStep(a, tuple(args), where) for a, args in m.steps)
    return MacroSpec(m.name, tuple(params), steps, where)


class _Origins:
    """Which step of the composition a literal of the composed macro comes from: the first
    step whose schema, instantiated as the composer instantiates it, has the literal."""

    def __init__(self, base: Domain, steps: Sequence[tuple[str, tuple[Term, ...]]]) -> None:
        self.steps: list[tuple[str, ActionSchema]] = []
        for k, (action, args) in enumerate(steps, start=1):
            a = base.action(action)
            if a is None:
                continue
            sub: dict[str, Term] = dict(zip(a.params, args, strict=True))
            for v in sorted(_schema_vars(a) - set(a.params) - {"T"}):
                sub[v] = Var(f"{v}_s{k}")
            self.steps.append((f"{action} (step {k})", _rename_schema(a, sub)))

    def __call__(self, tag: str, b: BodyLit | Effect) -> str:
        for where, a in self.steps:
            if isinstance(b, Effect):
                if any(e.atom == b.atom for e in (*a.add, *a.delete, *a.conditional)):
                    return where
            elif _has(a, tag, b):
                return where
        return ""


def _has(a: ActionSchema, tag: str, b: BodyLit) -> bool:
    if tag == "static":
        return b in a.static
    if tag == "pre_other":
        return b in a.pre_other
    if isinstance(b, Lit):
        return b.atom in (a.pre if tag == "pre" else a.pre_neg)
    return False


def _own_term(schema: ActionSchema, params: Sequence[str]) -> ActionSchema:
    """The composed ``schema`` with its registries naming the macro by its own parameters:
    the composer's head has the steps' existential variables too (and lacks parameters that
    no step uses), the macro's term does not."""
    theirs = Fn(schema.name, tuple(Var(p) for p in schema.params))
    ours = Fn(schema.name, tuple(Var(p) for p in params))
    if theirs == ours:
        return schema

    def one(t: Term) -> Term | None:
        return ours if t == theirs else None

    registry = tuple(map_rule(r, lambda t: map_terms(t, one)) for r in schema.registry)
    return replace(schema, registry=registry)


def prove_macro(
    base: Domain, macro: Domain, m: MacroMap, timed: set[tuple[str, int]], rules: str
) -> MacroProof:
    """One macro against the composition of its sequence over ``base``."""
    from macrogen.compose import compose

    def undecided(why: str) -> MacroProof:
        return MacroProof(m.name, "macro", ProofStatus.UNDECIDED, notes=(why,))

    mine = macro.action(m.name)
    if mine is None:
        return undecided(f"the parser reads no action {m.name} in the macro encoding")
    if len(mine.params) != len(m.params) or len(set(mine.params)) != len(mine.params):
        return undecided(f"the arguments of {m.name} are not {len(m.params)} distinct variables")
    try:
        comp = compose(base, _flat_spec(m))
    except MacrogenError as err:
        return undecided(f"the composition of its sequence is refused: {err.message}")
    timed = timed | {(s.name, s.arity) for s in comp.aux}
    composed = _own_term(comp.macro.schema, m.params)
    theirs = side_of(composed, timed, _Origins(base, m.steps), comp.rules)
    fixed = frozenset({*m.params, "T"})

    def side(a: ActionSchema) -> Side:
        return side_of(a, timed, lambda _t, _b: "")

    mine = replace(mine, registry=_without_delete_rules(mine.registry, macro, base))
    helpers = match_helpers(_onto(mine, m.params), base, macro, theirs, side, fixed, rules)
    found = compare_sides(side(helpers.schema), theirs, fixed, rules)
    diffs = tuple(_difference(f, "the macro", "the composition") for f in found.found)
    status = ProofStatus.NOT_PROVED if diffs else ProofStatus.PROVED
    return MacroProof(m.name, "macro", status, diffs, (*helpers.notes, *found.notes))


def _without_delete_rules(registry: Sequence[Rule], d: Domain, base: Domain) -> tuple[Rule, ...]:
    """``registry`` less the rules of auxiliaries of the macro encoding's own (not the
    base's) that only frame exceptions read: the emitter's ``m__del_f(X,T)``, which the parser
    reads as a delete of the action, compared as such (the composition has no such rule)."""
    excepted = {
        b.atom.pred
        for s in d.statements
        if s.role == "frame" and s.rule is not None
        for b in s.rule.body
        if isinstance(b, Lit) and b.sign == NOT
    }
    read = {r.name for s in d.statements if s.role != "frame" for r in s.reads}
    own = excepted - read - {a.name for a in base.auxiliaries}
    return tuple(r for r in registry if not (isinstance(r.head, Atom) and r.head.pred in own))


def prove_kept(
    base: Domain, macro: Domain, name: str, timed: set[tuple[str, int]], rules: str
) -> MacroProof:
    """A simple action of the macro encoding against the base's."""
    mine, theirs = macro.action(name), base.action(name)
    if mine is None or theirs is None or len(mine.params) != len(theirs.params):
        why = f"the parser does not read {name} alike in both encodings"
        return MacroProof(name, "kept", ProofStatus.UNDECIDED, notes=(why,))
    ours = side_of(_onto(mine, theirs.params), timed, lambda _t, _b: "")
    side = side_of(theirs, timed, lambda _t, _b: "")
    found = compare_sides(ours, side, frozenset({*theirs.params, "T"}), rules)
    subject, reference = f"the macro encoding's {name}", f"the base's {name}"
    diffs = tuple(_difference(f, subject, reference) for f in found.found)
    status = ProofStatus.NOT_PROVED if diffs else ProofStatus.PROVED
    return MacroProof(name, "kept", status, diffs, tuple(found.notes))


# ---------------------------------------------------------------------------------------------
# the rest of the program


def _named(e: AggElem | CondLit) -> set[str]:
    """The predicates an aggregate element reads."""
    lits = [e.lit, *e.condition] if isinstance(e, CondLit) else list(e.condition)
    return {b.atom.pred for b in lits if isinstance(b, Lit)}


_FLIPPED = {">": "<", "<": ">", ">=": "<=", "<=": ">=", "=": "=", "!=": "!="}


def _normal(
    s: Statement, rule: Rule | None, actions: set[str], macros: set[str]
) -> tuple[str, set[str]]:
    """A statement that belongs to no action as a text to compare, and the actions its
    aggregates count: frame rules lose their exceptions that name actions or what actions
    derive (those are the actions' deletes, ``not m__del_f(X,T)`` a macro's), aggregates lose
    their elements that read a macro (the macros count like the actions of their sequences,
    checked apart) and read their guard from the left (``#count{..} > 1`` is ``1 <
    #count{..}``, as clingo reads the one written back)."""
    if rule is None:
        return " ".join(s.text.split()), set()
    body: list[BodyLit] = []
    counted: set[str] = set()
    for b in rule.body:
        if s.role == "frame" and isinstance(b, Lit) and b.sign == NOT and b.atom.pred in actions:
            continue
        if isinstance(b, Agg):
            elements = tuple(e for e in b.elements if not _named(e) & macros)
            counted.update(p for e in b.elements for p in _named(e) & actions)
            b = replace(b, elements=elements)
            if b.left is None and b.right is not None and b.right[0] in _FLIPPED:
                b = replace(b, left=(b.right[1], _FLIPPED[b.right[0]]), right=None)
        body.append(b)
    return str(Rule(rule.head, tuple(body))), counted


def _rest(d: Domain, actions: set[str], macros: set[str]) -> dict[str, list[tuple[Any, ...]]]:
    """The statements of ``d`` that belong to no action, by their compared text; the bounds
    of a choice over several actions are among them (the emitter writes them apart)."""
    owned = actions | {a.name for a in d.auxiliaries}  # m__del_f: derived from one action
    out: dict[str, list[tuple[Any, ...]]] = {}
    for s in d.statements:
        rules = [s.rule] if not s.actions else [r for r in s.extra if r.head is None]
        if s.role in ("show", "program") or (s.actions and not rules):
            continue
        for rule in rules:
            text, counted = _normal(s, rule, owned, macros)
            out.setdefault(text, []).append((counted, s.location))
    return out


def program_differences(base: Domain, macro: Domain, maps: Sequence[MacroMap]) -> list[Difference]:
    """Statements of the macro encoding outside its actions that differ from the base's, and
    aggregates that count the steps of a macro but not the macro."""
    actions = {a.name for a in (*base.actions, *macro.actions)}
    macros = {m.name for m in maps}
    theirs, mine = _rest(base, actions, macros), _rest(macro, actions, macros)
    out = []
    for text, found in theirs.items():
        ours = mine.get(text, [])
        for (counted, where), pair in itertools.zip_longest(found, ours):
            if pair is None:
                f = Found("lacks", "statement", text, f"the base ({where})")
                out.append(_difference(f, "the macro encoding", "the base"))
                continue
            for m in maps:
                if {a for a, _ in m.steps} & counted and m.name not in pair[0]:
                    why = (
                        f"the macro encoding's statement at {pair[1]} counts the steps of "
                        f"{m.name} but not {m.name}: {text}"
                    )
                    out.append(Difference("lacks", "statement", text, why, str(pair[1])))
    for text, found in mine.items():
        for _, where in found[len(theirs.get(text, [])) :]:
            f = Found("has", "statement", f"{text} ({where})")
            out.append(_difference(f, "the macro encoding", "the base"))
    return out


def prove(
    base: Domain, macro: Domain, maps: Sequence[MacroMap], kept: Sequence[str]
) -> ProofReport:
    """The symbolic check of every macro of ``maps``, of the ``kept`` simple actions and of
    the rest of the macro encoding ``macro`` against ``base``."""
    timed = _timed(base, macro)
    rules = static_rules(base)
    proofs = [prove_macro(base, macro, m, timed, rules) for m in maps]
    proofs += [prove_kept(base, macro, a, timed, rules) for a in kept]
    return ProofReport(tuple(proofs), tuple(program_differences(base, macro, maps)))
