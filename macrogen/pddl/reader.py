"""Read a PDDL domain into macrogen's action schemas (the same internal form as the ASP parser).

Read with the ``pddl`` package; its fragment here: ``:strips``, ``:typing``,
``:negative-preconditions``, ``:equality``, ``:conditional-effects`` (``when`` and ``forall`` in
effects). Anything else is refused by name at its place (docs/pddl.md).

Names become clingo names: ``-`` is written ``_`` (``at-robby`` is ``at_robby``), a variable
``?from`` is ``From``; the type of a parameter is a static condition ``room(From)``, a subtype
a static rule ``location(X) :- block(X).``; ``(= ?x ?y)`` is ``X = Y``, its negation
``X != Y``; fluents are the predicates some action changes, statics the others.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import lark
from pddl.action import Action
from pddl.core import Domain as PddlDomain
from pddl.exceptions import PDDLError
from pddl.logic.base import And, Not
from pddl.logic.effects import Forall, When
from pddl.logic.predicates import EqualTo, Predicate
from pddl.logic.terms import Constant, Variable

from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import read_text
from macrogen.model import (
    NOT,
    POS,
    ActionSchema,
    Atom,
    BodyLit,
    Cmp,
    Domain,
    Effect,
    Lit,
    Role,
    Rule,
    Signature,
    Statement,
    Sym,
    Term,
    Var,
)
from macrogen.pddl.aspnames import read_names_comment
from macrogen.pddl.parsers import domain_parser
from macrogen.pddl.sexp import SList, SToken, read_sexps

__all__ = [
    "READ_REQUIREMENTS",
    "PddlSource",
    "load_pddl_domain",
    "parse_guarded",
    "read_pddl_text",
]

READ_REQUIREMENTS = (
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":equality",
    ":conditional-effects",
)

# sections of a domain that the reader refuses, with what they are
_REFUSED_SECTIONS = {
    ":functions": ":functions (numeric fluents)",
    ":derived": ":derived (derived predicates)",
    ":constraints": ":constraints",
    ":durative-action": ":durative-action",
    ":process": ":process",
    ":event": ":event",
}
# formula heads that the reader refuses, with the requirement they belong to
_REFUSED_HEADS = {
    "or": "a disjunction 'or' (:disjunctive-preconditions)",
    "imply": "an implication 'imply' (:disjunctive-preconditions)",
    "exists": "an existential 'exists' (:existential-preconditions)",
    "oneof": "a non-deterministic 'oneof' (:non-deterministic)",
    "increase": "a numeric effect 'increase' (:numeric-fluents)",
    "decrease": "a numeric effect 'decrease' (:numeric-fluents)",
    "assign": "a numeric effect 'assign' (:numeric-fluents)",
    "scale-up": "a numeric effect 'scale-up' (:numeric-fluents)",
    "scale-down": "a numeric effect 'scale-down' (:numeric-fluents)",
    "<": "a numeric comparison '<' (:numeric-fluents)",
    "<=": "a numeric comparison '<=' (:numeric-fluents)",
    ">": "a numeric comparison '>' (:numeric-fluents)",
    ">=": "a numeric comparison '>=' (:numeric-fluents)",
    "either": "an 'either' type",
}


@dataclass(frozen=True)
class PddlSource:
    """A PDDL domain as read: the internal form and what writing PDDL back needs."""

    domain: Domain
    pddl: PddlDomain
    # internal name -> PDDL name, for predicates, types, constants and actions
    names: dict[str, str] = field(default_factory=dict)
    # PDDL name -> ASP name, from the comment an exported domain carries (.aspnames)
    asp_names: dict[str, str] = field(default_factory=dict)


def internal_name(name: str) -> str:
    return str(name).replace("-", "_")


def clingo_name(name: str) -> str:
    """A PDDL name as a clingo name: ``-`` written ``_``, in lower case when it starts with a
    capital (``Pick`` is ``pick``: a clingo name starts with a small letter), else as spelt
    (``changeAngle``)."""
    n = internal_name(name)
    return n.lower() if n[:1].isupper() else n


def internal_var(name: str) -> str:
    """``?from`` is ``From``; ``?t`` (``?t2``) is ``Tt`` (``Tt2``): ``T`` is the time step of
    the internal form, and the composer makes fresh variables from a name's letters."""
    n = internal_name(name)
    n = n[:1].upper() + n[1:]
    return "Tt" + n[1:] if n.rstrip("_0123456789") == "T" else n


def load_pddl_domain(path: str) -> PddlSource:
    """Read the PDDL domain file ``path``."""
    return read_pddl_text(read_text(path, "PDDL domain"), path)


def read_pddl_text(text: str, file: str = "<domain.pddl>") -> PddlSource:
    tree = read_sexps(text, file)
    define = _check_structure(tree, file)
    parsed = _parse(text, file, define)
    return _Reader(parsed, define, file, read_names_comment(text, file)).run()


# ---------------------------------------------------------------------------------------------
# what is refused, found on the positioned text


def _check_structure(tree: list[SList], file: str) -> SList:
    if len(tree) != 1 or tree[0].head != "define":
        where = tree[1].location if len(tree) > 1 else SourceLocation(file, 1, 1)
        raise InputError("expected one '(define (domain NAME) ...)'", where)
    define = tree[0]
    kinds = [x for x in define.items[1:] if isinstance(x, SList)]
    if not kinds or kinds[0].head != "domain":
        raise InputError(
            "expected '(define (domain NAME) ...)': this is not a PDDL domain (a problem file?)",
            define.location,
        )
    for section in kinds[1:]:
        head = section.head
        if head in _REFUSED_SECTIONS:
            raise InputError(f"{_REFUSED_SECTIONS[head]} is not read", section.location)
        if head == ":requirements":
            for r in section.items[1:]:
                if isinstance(r, SToken) and r.text.lower() not in READ_REQUIREMENTS:
                    raise InputError(
                        f"{r.text.lower()} is not read (macrogen reads "
                        f"{', '.join(READ_REQUIREMENTS)})",
                        r.location,
                    )
        if head == ":action":
            _check_action(section)
    return define


def _check_action(action: SList) -> None:
    items = action.items
    for i, x in enumerate(items):
        if not isinstance(x, SToken):
            continue
        key = x.text.lower()
        if key in (":precondition", ":effect") and i + 1 < len(items):
            body = items[i + 1]
            if isinstance(body, SList):
                for sub in body.walk():
                    if sub.head in _REFUSED_HEADS:
                        raise InputError(f"{_REFUSED_HEADS[sub.head]} is not read", sub.location)
                    if key == ":precondition" and sub.head == "forall":
                        raise InputError(
                            "a universal precondition 'forall' (:universal-preconditions) is "
                            "not read",
                            sub.location,
                        )
                    if key == ":precondition" and sub.head == "when":
                        raise InputError("'when' is an effect, not a precondition", sub.location)
        if key == ":parameters" and i + 1 < len(items):
            params = items[i + 1]
            if isinstance(params, SList):
                for sub in params.walk():
                    if sub.head == "either":
                        raise InputError(f"{_REFUSED_HEADS['either']} is not read", sub.location)
    _check_variables(action)


def _declared(typed: SList) -> set[str]:
    return {x.text.lower() for x in typed.items if isinstance(x, SToken) and x.text[:1] == "?"}


def _check_variables(action: SList) -> None:
    """Every variable of a precondition or effect is a parameter or bound by a forall."""
    items = action.items
    scope: set[str] = set()
    for i, x in enumerate(items[:-1]):
        nxt = items[i + 1]
        if isinstance(x, SToken) and x.text.lower() == ":parameters" and isinstance(nxt, SList):
            scope = _declared(nxt)

    def walk(node: SList | SToken, bound: set[str]) -> None:
        if isinstance(node, SToken):
            if node.text[:1] == "?" and node.text.lower() not in bound:
                raise InputError(
                    f"the variable {node.text} is not a parameter of the action", node.location
                )
            return
        if node.head in ("forall", "exists") and len(node.items) == 3:
            typed = node.items[1]
            inner = bound | (_declared(typed) if isinstance(typed, SList) else set())
            walk(node.items[2], inner)
            return
        for sub in node.items:
            walk(sub, bound)

    for i, x in enumerate(items[:-1]):
        if isinstance(x, SToken) and x.text.lower() in (":precondition", ":effect"):
            walk(items[i + 1], scope)


def _parse(text: str, file: str, define: SList) -> PddlDomain:
    try:
        result: PddlDomain = parse_guarded(domain_parser(), text, file)
    except InputError as e:
        missing = _missing_requirement(e.message)
        if missing is None:
            raise
        raise InputError(
            f"this needs {missing}: declare it in (:requirements ...)",
            _first_use(define, missing) or e.location,
        ) from None
    return result


# what uses a requirement, to place the pddl package's "missing requirement" errors
_USES = {
    ":equality": ("=",),
    ":negative-preconditions": ("not",),
    ":conditional-effects": ("when", "forall"),
    ":typing": (":types",),
}


def _missing_requirement(message: str) -> str | None:
    for r in _USES:
        if f"{r} not found" in message:
            return r
    return None


def _first_use(define: SList, requirement: str) -> SourceLocation | None:
    heads = _USES[requirement]
    for sub in define.walk():
        if sub.head in heads:
            return sub.location
    return None


def parse_guarded(parser: Any, text: str, file: str) -> Any:
    """``parser(text)`` (a parser of the pddl package), its errors as one-line InputErrors."""
    limit = getattr(sys, "tracebacklimit", None)
    try:
        result = parser(text)
    except lark.exceptions.UnexpectedInput as e:
        line, column = getattr(e, "line", 0), getattr(e, "column", 0)
        word = _word_at(text, line, column)
        what = f"unexpected '{word}'" if word else "unexpected end of the domain"
        raise InputError(
            f"{what}: not PDDL as macrogen reads it", SourceLocation(file, line, column)
        ) from None
    except lark.exceptions.VisitError as e:
        inner = e.orig_exc
        raise InputError(_message(inner), SourceLocation(file, 1, 1)) from None
    except (PDDLError, ValueError, TypeError, AssertionError, lark.exceptions.LarkError) as e:
        # lark's ParseError too: the pddl package raises it from its callbacks ("Constant
        # 'n0' not defined."), which is no UnexpectedInput
        raise InputError(_message(e), SourceLocation(file, 1, 1)) from None
    finally:
        # the pddl package sets sys.tracebacklimit to 0 and may leave it so
        if limit is not None:
            sys.tracebacklimit = limit
        elif hasattr(sys, "tracebacklimit"):
            del sys.tracebacklimit
    return result


def _word_at(text: str, line: int, column: int) -> str:
    lines = text.splitlines()
    if not 0 < line <= len(lines):
        return ""
    rest = lines[line - 1][max(column - 1, 0) :]
    word = ""
    for c in rest:
        if c.isspace() or (c in "()" and word):
            break
        word += c
        if c in "()":
            break
    return word


def _message(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return f"the pddl package refuses the domain: {text[0] if text else type(e).__name__}"


# ---------------------------------------------------------------------------------------------
# the internal form


class _Reader:
    def __init__(
        self, parsed: PddlDomain, define: SList, file: str, asp_names: dict[str, str]
    ) -> None:
        self.asp_names = asp_names
        self.parsed = parsed
        self.define = define
        self.file = file
        self.names: dict[str, str] = {}
        self.action_at: dict[str, SourceLocation] = {}
        self.order: list[str] = []
        for section in define.items:
            if isinstance(section, SList) and section.head == ":action" and len(section.items) > 1:
                tok = section.items[1]
                if isinstance(tok, SToken):
                    self.order.append(tok.text.lower())
                    self.action_at[tok.text.lower()] = section.location

    def name(self, pddl_name: object, kind: str) -> str:
        text = str(pddl_name)
        mine = self.asp_names.get(text.lower()) or clingo_name(text)
        other = self.names.get(mine)
        if other is not None and other != text:
            raise InputError(
                f"the {kind} '{text}' and '{other}' are one name in clingo ('{mine}'): "
                "rename one of them",
                self.define.location,
            )
        self.names[mine] = text
        return mine

    def run(self) -> PddlSource:
        d = self.parsed
        types = {self.name(t, "type"): (None if p is None else str(p)) for t, p in d.types.items()}
        for t in list(types):
            parent = types[t]
            types[t] = None if parent in (None, "object") else self.name(parent, "type")
        for c in d.constants:
            self.name(c.name, "constant")
        preds = {self.name(p.name, "predicate"): p.arity for p in d.predicates}
        clash = set(preds) & set(types)
        if clash:
            raise InputError(
                f"'{sorted(clash)[0]}' is both a type and a predicate", self.define.location
            )
        actions = sorted(d.actions, key=lambda a: self._rank(a))
        schemas = [self._action(a) for a in actions]
        changed = {e.atom.pred for s in schemas for e in (*s.add, *s.delete, *s.conditional)}
        fluents = sorted(Signature(p, n + 1) for p, n in preds.items() if p in changed)
        statics = sorted(
            {Signature(p, n) for p, n in preds.items() if p not in changed}
            | {Signature(t, 1) for t in types if t != "object"}
        )
        schemas = [_settle(s, changed) for s in schemas]
        statements = [
            Statement(
                Role.STATIC,
                f"{parent}(X) :- {t}(X).",
                self.define.location,
                Rule(Atom(parent, (Var("X"),)), (Lit(Atom(t, (Var("X"),))),)),
            )
            for t, parent in sorted(types.items())
            if parent is not None
        ]
        domain = Domain(
            files=(self.file,),
            actions=tuple(schemas),
            fluents=tuple(fluents),
            statics=tuple(statics),
            auxiliaries=(),
            horizon=None,
            statements=tuple(statements),
            time_positions=tuple((f.name, f.arity, f.arity - 1) for f in fluents),
            convention="pddl",
        )
        return PddlSource(domain, d, dict(self.names), dict(self.asp_names))

    def _rank(self, a: Action) -> int:
        key = str(a.name).lower()
        return self.order.index(key) if key in self.order else len(self.order)

    # -- terms and literals -------------------------------------------------------------------

    def term(self, t: object, scope: set[str], where: SourceLocation) -> Term:
        if isinstance(t, Variable):
            name = internal_var(str(t.name))
            if name not in scope:
                raise InputError(f"the variable ?{t.name} is not a parameter", where)
            return Var(name)
        if isinstance(t, Constant):
            return Sym(self.name(t.name, "constant"))
        raise InputError(f"'{t}' is not a term macrogen reads", where)

    def atom(self, p: Predicate, scope: set[str], where: SourceLocation) -> Atom:
        return Atom(
            self.name(p.name, "predicate"), tuple(self.term(t, scope, where) for t in p.terms)
        )

    def literals(self, f: Any, scope: set[str], where: SourceLocation) -> Iterator[Lit | Cmp]:
        """A conjunction of literals and (dis)equalities, flattened."""
        if f is None:
            return
        if isinstance(f, And):
            for x in f.operands:
                yield from self.literals(x, scope, where)
        elif isinstance(f, Predicate):
            yield Lit(self.atom(f, scope, where))
        elif isinstance(f, EqualTo):
            yield Cmp("=", self.term(f.left, scope, where), self.term(f.right, scope, where))
        elif isinstance(f, Not) and isinstance(f.argument, Predicate):
            yield Lit(self.atom(f.argument, scope, where), NOT)
        elif isinstance(f, Not) and isinstance(f.argument, EqualTo):
            a = f.argument
            yield Cmp("!=", self.term(a.left, scope, where), self.term(a.right, scope, where))
        else:
            raise InputError(f"'{f}' is not read (a conjunction of literals is)", where)

    # -- actions ------------------------------------------------------------------------------

    def _action(self, a: Action) -> ActionSchema:
        where = self.action_at.get(str(a.name).lower(), self.define.location)
        params: list[str] = []
        static: list[BodyLit] = []
        for p in a.parameters:
            assert isinstance(p, Variable)
            name = internal_var(str(p.name))
            if name in params:
                raise InputError(f"the parameter ?{p.name} is declared twice", where)
            params.append(name)
            static.extend(self._type_lits(p, name))
        scope = set(params)
        pre: list[Atom] = []
        pre_neg: list[Atom] = []
        for x in self.literals(a.precondition, scope, where):
            if isinstance(x, Cmp):
                static.append(x)
            elif x.sign == POS:
                pre.append(x.atom)
            else:
                pre_neg.append(x.atom)
        add: list[Effect] = []
        delete: list[Effect] = []
        self._effects(a.effect, scope, (), where, add, delete)
        return ActionSchema(
            name=self.name(a.name, "action"),
            params=tuple(params),
            static=tuple(static),
            pre=tuple(pre),
            pre_neg=tuple(pre_neg),
            add=tuple(add),
            delete=tuple(delete),
            location=where,
        )

    def _type_lits(self, v: Variable, name: str) -> list[Lit]:
        return [
            Lit(Atom(self.name(t, "type"), (Var(name),)))
            for t in sorted(str(t) for t in v.type_tags)
            if t != "object"
        ]

    def _effects(
        self,
        f: Any,
        scope: set[str],
        condition: tuple[BodyLit, ...],
        where: SourceLocation,
        add: list[Effect],
        delete: list[Effect],
    ) -> None:
        if f is None:
            return
        if isinstance(f, And):
            for x in f.operands:
                self._effects(x, scope, condition, where, add, delete)
        elif isinstance(f, Predicate):
            add.append(Effect(self.atom(f, scope, where), condition, where))
        elif isinstance(f, Not) and isinstance(f.argument, Predicate):
            delete.append(Effect(self.atom(f.argument, scope, where), condition, where))
        elif isinstance(f, When):
            cond = tuple(self.literals(f.condition, scope, where))
            self._effects(f.effect, scope, (*condition, *cond), where, add, delete)
        elif isinstance(f, Forall):
            inner = set(scope)
            types: list[BodyLit] = []
            for v in f.variables:
                name = internal_var(str(v.name))
                if name in scope:
                    raise InputError(
                        f"the forall variable ?{v.name} has the name of a parameter", where
                    )
                inner.add(name)
                types.extend(self._type_lits(v, name))
            self._effects(f.effect, inner, (*condition, *types), where, add, delete)
        else:
            raise InputError(f"the effect '{f}' is not read", where)


def _settle(s: ActionSchema, changed: set[str]) -> ActionSchema:
    """Preconditions on statics are static conditions; add effects whose condition reads
    a fluent are conditional effects."""

    def reads_state(e: Effect) -> bool:
        return any(isinstance(c, Lit) and c.atom.pred in changed for c in e.condition)

    return ActionSchema(
        name=s.name,
        params=s.params,
        static=(
            *s.static,
            *(Lit(a) for a in s.pre if a.pred not in changed),
            *(Lit(a, NOT) for a in s.pre_neg if a.pred not in changed),
        ),
        pre=tuple(a for a in s.pre if a.pred in changed),
        pre_neg=tuple(a for a in s.pre_neg if a.pred in changed),
        add=tuple(e for e in s.add if not reads_state(e)),
        delete=s.delete,
        conditional=tuple(e for e in s.add if reads_state(e)),
        location=s.location,
    )
