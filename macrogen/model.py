"""The data model in the middle of macrogen: terms, literals, rules, action schemas, domains.

Plain frozen dataclasses with no clingo objects inside, so that every stage (composition above
all) can be tested without a solver. Printing any of them gives clingo syntax:

>>> str(Atom("free", (Var("G1"),)))
'free(G1)'
>>> str(Lit(Atom("in_hand", (Var("L"), Var("T"))), NOT))
'not in_hand(L,T)'

Schema-level literals (``ActionSchema.pre``, ``add``...) carry no time argument; rule-level
objects (:class:`Rule`) keep the time term where the encoding wrote it, because the emitter
writes them back out.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Union

from macrogen.errors import SourceLocation

__all__ = [
    "NOT",
    "NOTNOT",
    "POS",
    "WILD",
    "ActionSchema",
    "Agg",
    "AggElem",
    "Atom",
    "BinOp",
    "BodyLit",
    "Choice",
    "Cmp",
    "CondLit",
    "Domain",
    "Effect",
    "Expansion",
    "Fn",
    "Interval",
    "Lit",
    "LocalConstraint",
    "MacroSchema",
    "Num",
    "Role",
    "Rule",
    "Signature",
    "Statement",
    "Step",
    "Str",
    "Sym",
    "Term",
    "UnOp",
    "Var",
    "Via",
    "map_rule",
    "map_terms",
    "plus",
    "simplify",
    "term_vars",
]

# ---------------------------------------------------------------------------------------------
# Terms


@dataclass(frozen=True, order=True)
class Var:
    """A variable; the name ``_`` is clingo's anonymous variable (a wildcard)."""

    name: str

    def __str__(self) -> str:
        return self.name

    @property
    def is_wild(self) -> bool:
        return self.name == "_"


WILD = Var("_")


@dataclass(frozen=True, order=True)
class Num:
    value: int

    def __str__(self) -> str:
        return str(self.value)


@dataclass(frozen=True, order=True)
class Sym:
    """A symbolic constant (``a``, ``left``) or a ``#const`` name such as ``timemax``."""

    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True, order=True)
class Str:
    value: str

    def __str__(self) -> str:
        escaped = self.value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
        return f'"{escaped}"'


@dataclass(frozen=True, order=True)
class Fn:
    """A function term ``f(t1,..,tn)``; the empty name is a tuple ``(t1,..,tn)``."""

    name: str
    args: tuple[Term, ...]

    def __str__(self) -> str:
        inner = ",".join(str(a) for a in self.args)
        if self.name == "":
            return f"({inner},)" if len(self.args) == 1 else f"({inner})"
        return f"{self.name}({inner})" if self.args else self.name


# Binding strength of clingo's binary operators (higher binds tighter): ^ binds loosest.
_PRECEDENCE = {"^": 1, "?": 2, "&": 3, "+": 4, "-": 4, "*": 5, "/": 5, "\\": 5, "**": 6}


@dataclass(frozen=True, order=True)
class BinOp:
    op: str
    left: Term
    right: Term

    def __str__(self) -> str:
        mine = _PRECEDENCE[self.op]

        def side(t: Term, right: bool) -> str:
            text = str(t)
            if isinstance(t, Interval):
                return f"({text})"
            if isinstance(t, BinOp):
                theirs = _PRECEDENCE[t.op]
                # ** is right-associative, everything else left-associative
                weaker = theirs < mine or (
                    theirs == mine and (right if self.op != "**" else not right)
                )
                if weaker:
                    return f"({text})"
            return text

        return f"{side(self.left, False)}{self.op}{side(self.right, True)}"


@dataclass(frozen=True, order=True)
class UnOp:
    """Unary minus ``-t``, bitwise negation ``~t`` or absolute value ``|t|``."""

    op: str
    arg: Term

    def __str__(self) -> str:
        if self.op == "|":
            return f"|{self.arg}|"
        text = str(self.arg)
        if isinstance(self.arg, BinOp | Interval):
            text = f"({text})"
        return f"{self.op}{text}"


@dataclass(frozen=True, order=True)
class Interval:
    lo: Term
    hi: Term

    def __str__(self) -> str:
        return f"{self.lo}..{self.hi}"


Term = Union[Var, Num, Sym, Str, Fn, BinOp, UnOp, Interval]  # noqa: UP007


def term_vars(term: Term) -> Iterator[str]:
    """Names of the variables of ``term`` (wildcards excluded), in order of occurrence."""
    if isinstance(term, Var):
        if not term.is_wild:
            yield term.name
    elif isinstance(term, Fn):
        for a in term.args:
            yield from term_vars(a)
    elif isinstance(term, BinOp):
        yield from term_vars(term.left)
        yield from term_vars(term.right)
    elif isinstance(term, UnOp):
        yield from term_vars(term.arg)
    elif isinstance(term, Interval):
        yield from term_vars(term.lo)
        yield from term_vars(term.hi)


def map_terms(term: Term, fn: Callable[[Term], Term | None]) -> Term:
    """Rebuild ``term`` bottom-up; ``fn`` may replace a node (return ``None`` to keep it)."""
    if isinstance(term, Fn):
        term = Fn(term.name, tuple(map_terms(a, fn) for a in term.args))
    elif isinstance(term, BinOp):
        term = BinOp(term.op, map_terms(term.left, fn), map_terms(term.right, fn))
    elif isinstance(term, UnOp):
        term = UnOp(term.op, map_terms(term.arg, fn))
    elif isinstance(term, Interval):
        term = Interval(map_terms(term.lo, fn), map_terms(term.hi, fn))
    replaced = fn(term)
    return term if replaced is None else replaced


# ---------------------------------------------------------------------------------------------
# Atoms and literals

POS, NOT, NOTNOT = 0, 1, 2
_SIGN_TEXT = {POS: "", NOT: "not ", NOTNOT: "not not "}


@dataclass(frozen=True, order=True)
class Signature:
    name: str
    arity: int
    negated: bool = False

    def __str__(self) -> str:
        return f"{'-' if self.negated else ''}{self.name}/{self.arity}"


@dataclass(frozen=True, order=True)
class Atom:
    """``pred(args)``, or ``-pred(args)`` when ``neg`` (clingo's strong negation)."""

    pred: str
    args: tuple[Term, ...] = ()
    neg: bool = False

    def __str__(self) -> str:
        head = f"-{self.pred}" if self.neg else self.pred
        if not self.args:
            return head
        return f"{head}({','.join(str(a) for a in self.args)})"

    @property
    def signature(self) -> Signature:
        return Signature(self.pred, len(self.args), self.neg)

    def vars(self) -> Iterator[str]:
        for a in self.args:
            yield from term_vars(a)

    def with_args(self, args: Iterable[Term]) -> Atom:
        return Atom(self.pred, tuple(args), self.neg)


@dataclass(frozen=True, order=True)
class Lit:
    atom: Atom
    sign: int = POS

    def __str__(self) -> str:
        return f"{_SIGN_TEXT[self.sign]}{self.atom}"

    def vars(self) -> Iterator[str]:
        return self.atom.vars()


_NEGATED_OP = {"<": ">=", "<=": ">", ">": "<=", ">=": "<", "=": "!=", "!=": "="}


@dataclass(frozen=True, order=True)
class Cmp:
    """A comparison ``left op right`` (op one of ``< <= > >= = !=``)."""

    op: str
    left: Term
    right: Term

    def __str__(self) -> str:
        return f"{self.left} {self.op} {self.right}"

    def negated(self) -> Cmp:
        return Cmp(_NEGATED_OP[self.op], self.left, self.right)

    def vars(self) -> Iterator[str]:
        yield from term_vars(self.left)
        yield from term_vars(self.right)


@dataclass(frozen=True, order=True)
class CondLit:
    """A conditional literal ``lit : cond1, cond2`` (in choice heads and set aggregates)."""

    lit: Lit
    condition: tuple[Lit | Cmp, ...] = ()

    def __str__(self) -> str:
        if not self.condition:
            return str(self.lit)
        return f"{self.lit} : {', '.join(str(c) for c in self.condition)}"

    def vars(self) -> Iterator[str]:
        yield from self.lit.vars()
        for c in self.condition:
            yield from c.vars()


@dataclass(frozen=True, order=True)
class AggElem:
    """An element ``t1,..,tn : cond`` of a ``#count``/``#sum``/... aggregate."""

    terms: tuple[Term, ...]
    condition: tuple[Lit | Cmp, ...] = ()

    def __str__(self) -> str:
        head = ",".join(str(t) for t in self.terms)
        if not self.condition:
            return head
        return f"{head} : {', '.join(str(c) for c in self.condition)}"

    def vars(self) -> Iterator[str]:
        for t in self.terms:
            yield from term_vars(t)
        for c in self.condition:
            yield from c.vars()


@dataclass(frozen=True, order=True)
class Agg:
    """A body aggregate. ``function`` is ``#count``, ``#sum``, ... or ``""`` for a set
    aggregate ``{ l1; l2 }`` whose elements are :class:`CondLit`. Guards read
    ``left lop AGG rop right``."""

    function: str
    elements: tuple[AggElem | CondLit, ...]
    left: tuple[Term, str] | None = None
    right: tuple[str, Term] | None = None
    sign: int = POS

    def __str__(self) -> str:
        sep = "; "
        body = f"{{ {sep.join(str(e) for e in self.elements)} }}"
        if self.function:
            body = f"{self.function}{body}"
        if self.left is not None:
            body = f"{self.left[0]} {self.left[1]} {body}"
        if self.right is not None:
            body = f"{body} {self.right[0]} {self.right[1]}"
        return f"{_SIGN_TEXT[self.sign]}{body}"

    def vars(self) -> Iterator[str]:
        """Global variables only: those in the guards (element variables are local)."""
        if self.left is not None:
            yield from term_vars(self.left[0])
        if self.right is not None:
            yield from term_vars(self.right[1])

    def all_vars(self) -> Iterator[str]:
        yield from self.vars()
        for e in self.elements:
            yield from e.vars()


BodyLit = Union[Lit, Cmp, Agg, CondLit]  # noqa: UP007


@dataclass(frozen=True, order=True)
class Choice:
    """A choice head ``lo { e1; e2 } hi`` (bounds optional)."""

    elements: tuple[CondLit, ...]
    lower: Term | None = None
    upper: Term | None = None

    def __str__(self) -> str:
        text = f"{{ {'; '.join(str(e) for e in self.elements)} }}"
        if self.lower is not None:
            text = f"{self.lower} {text}"
        if self.upper is not None:
            text = f"{text} {self.upper}"
        return text


@dataclass(frozen=True)
class Rule:
    """``head :- body.``; ``head`` is ``None`` for an integrity constraint."""

    head: Atom | Choice | None
    body: tuple[BodyLit, ...] = ()
    location: SourceLocation | None = field(default=None, compare=False)

    def __str__(self) -> str:
        head = "" if self.head is None else str(self.head)
        if not self.body:
            return f"{head}." if head else ":- #true."
        # after a conditional literal a comma would extend its condition: use ';' then
        sep = "; " if any(isinstance(b, CondLit) for b in self.body) else ", "
        body = sep.join(str(b) for b in self.body)
        return f"{head} :- {body}." if head else f":- {body}."


# ---------------------------------------------------------------------------------------------
# Action schemas


class Via(StrEnum):
    """How an encoding states an effect; the emitter names a macro's effects the same way."""

    EFFECT = "effect"  # an effect rule `f(X,T+1) :- a(X,T)`
    FRAME = "frame"  # a `not a(..)` exception of the fluent's frame rule
    AUX = "aux"  # an exception through an auxiliary or an aggregate over one
    STRONGNEG = "strongneg"  # a rule for `-f(..,T+1)`
    # a macro's delete read off its own intermediate states (the composer's, never parsed)
    SIMULATED = "simulated"


@dataclass(frozen=True)
class Effect:
    """An add or delete effect: ``atom`` (no time argument) under ``condition``.

    ``condition`` holds what the effect's rule reads besides the action atom: static atoms and
    comparisons only for a plain effect, fluent literals too for a conditional one. Variables of
    ``atom`` that are not action parameters are local to the effect; a wildcard ``_`` in a delete
    stands for every value (a quantified delete such as ``in_centre(_)``).
    """

    atom: Atom
    condition: tuple[BodyLit, ...] = ()
    location: SourceLocation | None = field(default=None, compare=False)
    via: Via = field(default=Via.EFFECT, compare=False)

    def __str__(self) -> str:
        if not self.condition:
            return str(self.atom)
        return f"{self.atom} : {', '.join(str(c) for c in self.condition)}"


@dataclass(frozen=True)
class LocalConstraint:
    """An integrity constraint on one action (``:- a(..), not ok(..)``) and its helper rules.

    ``body`` is the constraint without the action atom (atoms without time); ``helpers`` are
    the rules of the auxiliaries it reads, written like :attr:`ActionSchema.registry`.
    """

    body: tuple[BodyLit, ...]
    helpers: tuple[Rule, ...] = ()
    location: SourceLocation | None = field(default=None, compare=False)

    def __str__(self) -> str:
        return f":- {', '.join(str(b) for b in self.body)}"


@dataclass(frozen=True)
class ActionSchema:
    """One action of an encoding, as the parser read it.

    ``params`` are the variable names of the choice head, time excluded; ``static`` the
    static atoms and comparisons of the choice rule; ``pre``/``pre_neg`` the fluent atoms it
    needs true/false at its step; ``add``/``delete`` its unconditional (or statically
    conditioned) effects; ``conditional`` the add effects whose condition reads the state.
    """

    name: str
    params: tuple[str, ...]
    static: tuple[BodyLit, ...] = ()
    pre: tuple[Atom, ...] = ()
    pre_neg: tuple[Atom, ...] = ()
    add: tuple[Effect, ...] = ()
    delete: tuple[Effect, ...] = ()
    conditional: tuple[Effect, ...] = ()
    constraints: tuple[LocalConstraint, ...] = ()
    location: SourceLocation | None = field(default=None, compare=False)
    # Rules of auxiliaries derived from this action alone (registries such as
    # `action(T,a(X))`, delete auxiliaries such as `turned(L,T)`): time variable `T`, variables
    # named by the action's parameters, the action's own atom left out of the body (it is
    # implied). A macro gets a counterpart of each, with its own atom in the body.
    registry: tuple[Rule, ...] = ()
    # State-reading conditions of the choice rule that are not plain atoms (aggregates,
    # conditional literals), time argument kept.
    pre_other: tuple[BodyLit, ...] = ()
    # Upper bound of the action's choice rule, when it has one: `{ a(X,T) : c(X) } 1`.
    choice_upper: Term | None = None
    # The time scaffolding of the choice rule (`time(T), T < timemax`), time argument kept:
    # the steps at which the action may occur. A macro takes its first step's.
    time_guard: tuple[BodyLit, ...] = ()

    @property
    def arity(self) -> int:
        return len(self.params)

    @property
    def signature(self) -> Signature:
        return Signature(self.name, len(self.params))

    def __str__(self) -> str:
        return f"{self.name}({','.join(self.params)})"


@dataclass(frozen=True)
class Step:
    """One step of a macro: an action with its arguments written in the macro's variables."""

    action: str
    args: tuple[Term, ...]

    def __str__(self) -> str:
        return f"{self.action}({','.join(str(a) for a in self.args)})"


@dataclass(frozen=True)
class Expansion:
    """What a macro action stands for, and the map back from it to the simple actions: its
    parameters (the macro atom's argument order, time excluded) and its steps, whose
    arguments are written in those parameters (another variable is existential; ``_`` is a
    fresh one). The ``%@macro`` comments of a macro encoding are its serialised form."""

    name: str
    params: tuple[str, ...]
    steps: tuple[Step, ...]
    location: SourceLocation | None = field(default=None, compare=False)

    def map_back(self, values: Sequence[Term]) -> tuple[Step, ...]:
        """The simple steps of one occurrence of the macro with arguments ``values``."""
        binding = dict(zip(self.params, values, strict=True))

        def bound(t: Term) -> Term | None:
            return binding.get(t.name) if isinstance(t, Var) and not t.is_wild else None

        return tuple(
            Step(s.action, tuple(simplify(map_terms(a, bound)) for a in s.args)) for s in self.steps
        )

    @property
    def unused(self) -> tuple[int, ...]:
        """Positions of the parameters that no step uses (the sequence leaves them free)."""
        seen = {v for s in self.steps for a in s.args for v in term_vars(a)}
        return tuple(i for i, p in enumerate(self.params) if p not in seen)

    def text(self) -> str:
        """``name(P,..) = a(..) ; b(..)``: the macro language, bindings explicit (``name()``
        for a macro without parameters: without parentheses its bindings would be inferred)."""
        head = f"{self.name}({','.join(self.params)})"
        return f"{head} = {' ; '.join(str(s) for s in self.steps)}"


@dataclass(frozen=True)
class MacroSchema:
    """A composed macro: an action schema plus where it came from.

    ``schema`` is the macro as one action (its params are the macro's head variables);
    ``steps`` give, for each simple action of the sequence, its arguments in terms of the
    macro's variables (projected variables included, see ``projected``), which is how a macro
    step in a plan expands into simple steps.
    """

    schema: ActionSchema
    steps: tuple[Step, ...]
    projected: tuple[str, ...] = ()
    equalities: tuple[Cmp, ...] = ()
    notes: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        return self.schema.name

    @property
    def expansion(self) -> Expansion:
        return Expansion(self.name, self.schema.params, self.steps, self.schema.location)

    def spec_text(self) -> str:
        """The macro in the macro language, bindings explicit (used in emitted comments)."""
        return f"macro {self.expansion.text()}."


# ---------------------------------------------------------------------------------------------
# The domain


@dataclass(frozen=True)
class Domain:
    """What the parser extracted from an encoding.

    ``horizon`` is the name of the constant bounding time (``timemax``), or ``None`` for a
    multi-shot program; ``statements`` is every statement of the program in order, with its
    role, its source text and (for the roles the later stages rewrite) its structured rule.
    """

    files: tuple[str, ...]
    actions: tuple[ActionSchema, ...]
    fluents: tuple[Signature, ...]
    statics: tuple[Signature, ...]
    auxiliaries: tuple[Signature, ...]
    horizon: str | None
    statements: tuple[Statement, ...] = ()
    time_var: str = "T"
    # (name, arity with time, index of the time argument) of every time-indexed predicate
    time_positions: tuple[tuple[str, int, int], ...] = ()
    # auxiliaries derived from the state within a step (`blocked(L,T)`), as name/arity
    derived: tuple[Signature, ...] = ()
    # the unary predicate of the time steps (`time/1`), when the encoding has one
    time_pred: str | None = None
    # how the encoding as written differs from the internal form (a Convention of
    # macrogen.parse.dialects; typed loosely here, the model imports no stage)
    convention: object = None
    # at most one action in any step (a bound over every action, not per agent): a macro
    # then takes its step alone; otherwise the emitter makes it so
    one_action_per_step: bool = True
    # the files of ``files`` that another one includes: clingo reads them through the
    # include, so a program is loaded from the others (loaded twice, a #const clashes)
    included: tuple[str, ...] = ()
    # the program part each file of ``included`` is read in (``#program step(t).``): its
    # includer's where the #include stands, whose own text goes on in the base part
    include_parts: tuple[tuple[str, str], ...] = ()
    # fluents declared (%@fluent) with no frame rule: true only the step after an effect
    pulse_fluents: tuple[Signature, ...] = ()

    def action(self, name: str) -> ActionSchema | None:
        for a in self.actions:
            if a.name == name:
                return a
        return None

    def time_index(self, name: str, arity: int) -> int | None:
        """Index of the time argument of ``name/arity`` (arity with time), if it has one."""
        for n, a, i in self.time_positions:
            if n == name and a == arity:
                return i
        return None

    def is_fluent(self, atom: Atom) -> bool:
        """``atom`` is a fluent atom written without its time argument."""
        return Signature(atom.pred, len(atom.args) + 1) in self.fluents

    def timed(self, atom: Atom, time: Term) -> Atom:
        """``atom`` (written without time) with ``time`` put back at its time argument."""
        i = self.time_index(atom.pred, len(atom.args) + 1)
        if i is None:
            return atom
        return Atom(atom.pred, (*atom.args[:i], time, *atom.args[i:]), atom.neg)


class Role(StrEnum):
    """What a statement of the encoding is, for the parser (and what later stages rewrite)."""

    ACTION = "action"  # the choice rule of an action
    FRAME = "frame"  # the frame rule of a fluent
    EFFECT = "effect"  # an add effect (plain or conditional) of one action
    DELETE = "delete"  # a strong-negation delete of one action
    REGISTRY = "registry"  # an auxiliary derived from one action (`action(T,a(..))`)
    HELPER = "helper"  # an auxiliary of an action's local constraint
    LOCAL = "local"  # an integrity constraint on one action
    PRECONDITION = "precondition"  # a constraint that is a precondition of one action
    CONCURRENCY = "concurrency"  # a constraint that counts the actions of a step
    CONSTRAINT = "constraint"  # another constraint over time-indexed atoms
    GOAL = "goal"  # a constraint on the state at the horizon only
    INITIAL = "initial"  # a rule for the state at a fixed time
    AUX = "aux"  # an auxiliary of the action level shared by several actions
    DERIVED = "derived"  # a predicate derived from the state within a step
    STATIC = "static"  # a rule without time
    PROGRAM = "program"  # a #program directive
    CONST = "const"
    SHOW = "show"
    EXTERNAL = "external"
    DEFINED = "defined"
    UNUSED = "unused"  # derives a predicate that nothing reads: no part of any action
    # #minimize, #heuristic, #project: they choose among answer sets, never change which exist
    PASSING = "passing"
    OTHER = "other"  # anything else clingo reads (#edge, theory atoms, ...): kept as written


@dataclass(frozen=True)
class Statement:
    """A statement of the encoding: its role for the parser and its text as written."""

    role: Role
    text: str
    location: SourceLocation
    rule: Rule | None = None
    actions: tuple[str, ...] = ()
    fluent: Signature | None = None
    # the statement in the internal form (``text`` is as written); empty for a statement that
    # is not part of the internal program (#minimize, #heuristic, #show: they pass through)
    internal: str | None = None
    # further rules the statement stands for (a choice over several actions is read as one
    # choice rule per action and a constraint for its bounds)
    extra: tuple[Rule, ...] = ()
    # the predicates (name, arity with time, strong negation) its rule reads in its body, as
    # written in the internal form: ``rule`` may be an unfolding that no longer names them
    # (the study's `hasAngle(L,A,T+1) :- affected(L,A,_,T)` becomes a rule of changeAngle)
    reads: tuple[Signature, ...] = ()

    @property
    def internal_text(self) -> str:
        return self.text if self.internal is None else self.internal


# ---------------------------------------------------------------------------------------------
# rewriting


def plus(t: Term, k: int) -> Term:
    """``t + k`` written the way people write it (``t``, ``t+1``, ``t-1``)."""
    if k == 0:
        return t
    return BinOp("+", t, Num(k)) if k > 0 else BinOp("-", t, Num(-k))


def _linear(t: Term) -> tuple[Term, int] | None:
    """``(base, k)`` for ``base + k`` built from + and - of numbers."""
    if isinstance(t, BinOp) and t.op in "+-" and isinstance(t.right, Num):
        inner = _linear(t.left)
        sign = 1 if t.op == "+" else -1
        if inner is not None:
            return inner[0], inner[1] + sign * t.right.value
        return t.left, sign * t.right.value
    return None


def simplify(t: Term) -> Term:
    """Fold ``(x + a) - b`` into ``x + (a-b)`` and number arithmetic, bottom-up."""

    def fold(node: Term) -> Term | None:
        lin = _linear(node)
        if lin is not None and isinstance(lin[0], Sym | Var):
            return plus(lin[0], lin[1])
        if isinstance(node, BinOp) and isinstance(node.left, Num) and isinstance(node.right, Num):
            if node.op == "+":
                return Num(node.left.value + node.right.value)
            if node.op == "-":
                return Num(node.left.value - node.right.value)
        return None

    return map_terms(t, fold)


def map_rule(rule: Rule, f: Callable[[Term], Term]) -> Rule:
    """``rule`` with ``f`` applied to every top-level term (atom arguments, comparison sides,
    aggregate terms and guards, choice bounds)."""

    def atom(a: Atom) -> Atom:
        return Atom(a.pred, tuple(f(x) for x in a.args), a.neg)

    def lit(x: Lit | Cmp) -> Lit | Cmp:
        if isinstance(x, Lit):
            return Lit(atom(x.atom), x.sign)
        return Cmp(x.op, f(x.left), f(x.right))

    def cond(c: CondLit) -> CondLit:
        inner = lit(c.lit)
        assert isinstance(inner, Lit)
        return CondLit(inner, tuple(lit(y) for y in c.condition))

    def body(b: BodyLit) -> BodyLit:
        if isinstance(b, Lit | Cmp):
            return lit(b)
        if isinstance(b, CondLit):
            return cond(b)
        elements = tuple(
            cond(e)
            if isinstance(e, CondLit)
            else AggElem(tuple(f(x) for x in e.terms), tuple(lit(y) for y in e.condition))
            for e in b.elements
        )
        left = None if b.left is None else (f(b.left[0]), b.left[1])
        right = None if b.right is None else (b.right[0], f(b.right[1]))
        return Agg(b.function, elements, left, right, b.sign)

    head = rule.head
    if isinstance(head, Atom):
        head = atom(head)
    elif isinstance(head, Choice):
        head = Choice(
            tuple(cond(e) for e in head.elements),
            None if head.lower is None else f(head.lower),
            None if head.upper is None else f(head.upper),
        )
    return Rule(head, tuple(body(b) for b in rule.body), rule.location)
