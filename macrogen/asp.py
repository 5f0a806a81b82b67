"""The clingo edge of the reader: clingo's own parser, and its AST turned into model objects.

clingo's parser is the grammar of record; this module calls it, turns its errors into
:class:`~macrogen.errors.EncodingSyntaxError` with clingo's location, and converts the parts of
its AST that action encodings use into the plain objects of :mod:`macrogen.model`. Anything it
cannot represent (theory atoms, disjunctive heads, pools) is kept as source text with the
``raw`` flag so that later stages copy it unchanged and never misread it.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import clingo
import clingo.ast as A

from macrogen.errors import EncodingSyntaxError, SourceLocation
from macrogen.fileio import read_text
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
    simplify,
)

__all__ = [
    "Directive",
    "Parsed",
    "SourceStatement",
    "Unsupported",
    "location_of",
    "parse_program",
    "parse_sources",
]

_CMP = {
    A.ComparisonOperator.Equal: "=",
    A.ComparisonOperator.NotEqual: "!=",
    A.ComparisonOperator.LessThan: "<",
    A.ComparisonOperator.LessEqual: "<=",
    A.ComparisonOperator.GreaterThan: ">",
    A.ComparisonOperator.GreaterEqual: ">=",
}
_BIN = {
    A.BinaryOperator.Plus: "+",
    A.BinaryOperator.Minus: "-",
    A.BinaryOperator.Multiplication: "*",
    A.BinaryOperator.Division: "/",
    A.BinaryOperator.Modulo: "\\",
    A.BinaryOperator.Power: "**",
    A.BinaryOperator.And: "&",
    A.BinaryOperator.Or: "?",
    A.BinaryOperator.XOr: "^",
}
_UN = {A.UnaryOperator.Minus: "-", A.UnaryOperator.Negation: "~", A.UnaryOperator.Absolute: "|"}
_AGG = {
    A.AggregateFunction.Count: "#count",
    A.AggregateFunction.Sum: "#sum",
    A.AggregateFunction.SumPlus: "#sum+",
    A.AggregateFunction.Min: "#min",
    A.AggregateFunction.Max: "#max",
}
_SIGN = {A.Sign.NoSign: POS, A.Sign.Negation: NOT, A.Sign.DoubleNegation: NOTNOT}

# A comment directive: %@action name/arity (also %@fluent, %@static; %@macro holds a spec).
_DIRECTIVE = re.compile(r"^[ \t]*%@(?P<kind>[a-z_]+)[ \t]+(?P<body>.*?)[ \t]*$", re.MULTILINE)


class Unsupported(Exception):
    """A construct the model does not represent; the statement is then kept as raw text."""


def location_of(loc: A.Location) -> SourceLocation:
    return SourceLocation(loc.begin.filename, loc.begin.line, loc.begin.column)


@dataclass(frozen=True)
class Directive:
    """A ``%@kind body`` comment directive."""

    kind: str
    body: str
    location: SourceLocation


@dataclass
class SourceStatement:
    """One statement as clingo parsed it, with its text and (when representable) its rule."""

    kind: str  # rule, const, show, program, external, defined, other
    text: str
    location: SourceLocation
    program: tuple[str, tuple[str, ...]]  # the #program part it belongs to
    rule: Rule | None = None
    raw: bool = False  # kept as text only: a construct the model does not represent
    name: str = ""  # for #const: the constant; for #program: the part's name
    value: Term | None = None  # for #const: its value
    params: tuple[str, ...] = ()  # for #program: its parameters
    external: Atom | None = None  # for #external
    # for a raw rule: what the model could not represent, and the predicates (name, arity) of
    # its atoms, so that the reader can tell whether it touches the time-indexed part
    unsupported: str = ""
    predicates: tuple[tuple[str, int], ...] = ()
    # for a raw rule with pools: the rules it stands for, when the model represents them
    alternatives: tuple[Rule, ...] = ()


@dataclass
class Parsed:
    """A parsed program: statements in order, directives, and the files' texts."""

    statements: list[SourceStatement] = field(default_factory=list)
    directives: list[Directive] = field(default_factory=list)
    texts: dict[str, str] = field(default_factory=dict)
    raw: dict[str, list[A.AST]] = field(default_factory=dict)  # clingo's statements, per file


def parse_sources(sources: Sequence[tuple[str, str]]) -> Parsed:
    """Parse ``(name, text)`` pairs with clingo's parser, in order."""
    parsed = Parsed()
    for name, text in sources:
        parsed.texts[name] = text
        _parse_one(name, text, parsed)
    return parsed


def parse_program(paths: Iterable[str]) -> Parsed:
    """Read and parse files (raising :class:`~macrogen.errors.InputError` when unreadable)."""
    return parse_sources([(str(p), read_text(p, "encoding")) for p in paths])


def _check_characters(name: str, text: str) -> None:
    """Refuse a character outside ASCII in the program text proper (strings and comments may
    hold any): clingo reports it with a message cut inside the character's UTF-8 bytes, which
    its Python binding cannot decode, and the process aborts."""
    i, n = 0, len(text)
    line, start = 1, 0  # line number and the index where it starts
    while i < n:
        c = text[i]
        if c == "\n":
            line, start = line + 1, i + 1
        elif c == "%":
            if text.startswith("%*", i):
                end, depth = i + 2, 1  # block comments nest
                while depth and end < n:
                    if text.startswith("%*", end):
                        depth, end = depth + 1, end + 2
                    elif text.startswith("*%", end):
                        depth, end = depth - 1, end + 2
                    else:
                        end += 1
            else:
                end = text.find("\n", i)
                end = n if end < 0 else end
            line += text.count("\n", i, end)
            nl = text.rfind("\n", i, end)
            start = start if nl < 0 else nl + 1
            i = end
            continue
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"' and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            i = min(j + 1, n)
            continue
        elif ord(c) > 127:
            raise EncodingSyntaxError(
                f"unexpected character {c!r}: outside strings and comments a clingo program "
                "is ASCII",
                SourceLocation(name, line, i - start + 1),
            )
        i += 1


def _parse_one(name: str, text: str, parsed: Parsed) -> None:
    _check_characters(name, text)
    messages: list[str] = []
    lines = text.encode("utf-8").split(b"\n")
    lines = [ln + b"\n" for ln in lines[:-1]] + lines[-1:]
    program: list[tuple[str, tuple[str, ...]]] = [("base", ())]

    raw: list[A.AST] = []

    def on_statement(stm: A.AST) -> None:
        if stm.ast_type == A.ASTType.Comment:
            return
        raw.append(stm)
        parsed.statements.append(_statement(stm, lines, program))

    try:
        A.parse_string(
            text,
            on_statement,
            logger=lambda _code, msg: messages.append(msg),
            message_limit=1,
        )
    except RuntimeError:
        raise _syntax_error(name, messages) from None
    parsed.raw[name] = raw
    for m in _DIRECTIVE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        column = m.start("kind") - text.rfind("\n", 0, m.start()) - 1
        parsed.directives.append(
            Directive(m.group("kind"), m.group("body"), SourceLocation(name, line, column))
        )
    # clingo names the file "<string>"; put the real name in every location.
    for stm in parsed.statements:
        if stm.location.file == "<string>":
            stm.location = SourceLocation(name, stm.location.line, stm.location.column)
            if stm.rule is not None:
                stm.rule = Rule(stm.rule.head, stm.rule.body, stm.location)


def check_safety(parsed: Parsed, files: Iterable[str] | None = None) -> None:
    """Let clingo refuse unsafe variables now, with their place, rather than at planning time
    (or, for a macro encoding, in the encoding written from them). ``files``: only these
    (the encoding's, not the instances' facts); all by default."""
    for name in parsed.raw if files is None else files:
        _check_safety(name, parsed.raw[name])


def _check_safety(name: str, statements: list[A.AST]) -> None:
    """One file's rules, each with a body atom that nothing defines, are grounded: clingo
    checks safety before it instantiates anything, and derives nothing here.
    """
    messages: list[str] = []
    ctl = clingo.Control(["--warn=none"], logger=lambda _c, m: messages.append(m), message_limit=1)
    parts: list[tuple[str, list[clingo.Symbol]]] = [("base", [])]
    if not statements:
        return
    loc = statements[0].location  # clingo never reports the added atom: any place will do
    never = A.Literal(loc, A.Sign.NoSign, A.SymbolicAtom(A.Function(loc, _NEVER, [], False)))
    try:
        # adding may fail too (a constant defined twice): clingo's first message says why
        with A.ProgramBuilder(ctl) as builder:
            for stm in statements:
                if stm.ast_type == A.ASTType.Rule:
                    stm = stm.update(body=[*stm.body, never])
                elif stm.ast_type == A.ASTType.Program and stm.name != "base":
                    parts.append((stm.name, [clingo.Number(1)] * len(stm.parameters)))
                builder.add(stm)
        ctl.ground(parts)
    except RuntimeError:
        error = _syntax_error(name, messages)
        unsafe = re.findall(r"note: '([^']+)' is unsafe", messages[0] if messages else "")
        if unsafe:
            names = ", ".join(dict.fromkeys(unsafe))
            error = EncodingSyntaxError(
                f"unsafe variables in the rule: {names} (a variable must occur in a positive "
                "body atom or be assigned)",
                error.location,
            )
        raise error from None


_NEVER = "macrogen__never"  # an atom no rule defines: it keeps the safety check's grounding empty


_CLINGO_MSG = re.compile(
    r"^<(?:string|block)>:(\d+):(\d+)(?:-\d+(?::\d+)?)?:\s*(?:error:\s*)?(.*)$", re.S
)


def _syntax_error(name: str, messages: list[str]) -> EncodingSyntaxError:
    first = messages[0].strip() if messages else "syntax error"
    m = _CLINGO_MSG.match(first)
    if m:
        detail = m.group(3).splitlines()[0].strip()
        return EncodingSyntaxError(detail, SourceLocation(name, int(m.group(1)), int(m.group(2))))
    return EncodingSyntaxError(first.splitlines()[0], SourceLocation(name))


def _slice(lines: list[bytes], loc: A.Location) -> str:
    """The text between two clingo positions (clingo counts columns in bytes)."""
    b, e = loc.begin, loc.end
    if b.line == e.line:
        part = lines[b.line - 1][b.column - 1 : e.column - 1]
    else:
        parts = [lines[b.line - 1][b.column - 1 :]]
        parts.extend(lines[b.line : e.line - 1])
        parts.append(lines[e.line - 1][: e.column - 1])
        part = b"".join(parts)
    return part.decode("utf-8", errors="replace")


def _statement(
    stm: A.AST, lines: list[bytes], program: list[tuple[str, tuple[str, ...]]]
) -> SourceStatement:
    loc = location_of(stm.location)
    text = _slice(lines, stm.location) if stm.location.begin.line > 0 else str(stm)
    t = stm.ast_type
    if t == A.ASTType.Program:
        params = tuple(p.name for p in stm.parameters)
        program[0] = (stm.name, params)
        return SourceStatement("program", text, loc, program[0], name=stm.name, params=params)
    part = program[0]
    if t == A.ASTType.Rule:
        try:
            return SourceStatement("rule", text, loc, part, rule=rule_from_ast(stm, loc))
        except Unsupported as what:
            return SourceStatement(
                "rule",
                text,
                loc,
                part,
                raw=True,
                unsupported=str(what),
                predicates=tuple(sorted(_predicates(stm))),
                alternatives=_unpooled(stm, loc),
            )
    if t == A.ASTType.Definition:
        try:
            value = term_from_ast(stm.value)
        except Unsupported:
            value = None
        return SourceStatement("const", text, loc, part, name=stm.name, value=value)
    if t in (A.ASTType.ShowSignature, A.ASTType.ShowTerm):
        return SourceStatement("show", text, loc, part)
    if t == A.ASTType.External:
        try:
            atom = _atom(stm.atom.symbol)
        except Unsupported:
            atom = None
        return SourceStatement("external", text, loc, part, external=atom)
    if t == A.ASTType.Defined:
        return SourceStatement("defined", text, loc, part)
    return SourceStatement(
        "other", text, loc, part, raw=True, predicates=tuple(sorted(_predicates(stm)))
    )


def _unpooled(stm: A.AST, loc: SourceLocation) -> tuple[Rule, ...]:
    """The rules a rule with pools stands for (``p(a;b)``: ``p(a)`` and ``p(b)``), or ``()``
    when it has none or one of them is beyond the model too."""
    parts = stm.unpool()
    if len(parts) < 2:
        return ()
    try:
        return tuple(rule_from_ast(p, loc) for p in parts)
    except Unsupported:
        return ()


def _predicates(node: object) -> set[tuple[str, int]]:
    """Name and arity of every atom in a clingo AST (pools and strong negation looked into)."""
    out: set[tuple[str, int]] = set()

    def symbol(t: A.AST) -> None:
        if t.ast_type == A.ASTType.Pool:
            for x in t.arguments:
                symbol(x)
        elif t.ast_type == A.ASTType.UnaryOperation:
            symbol(t.argument)
        elif t.ast_type == A.ASTType.Function:
            out.add((t.name, len(t.arguments)))
        elif t.ast_type == A.ASTType.SymbolicTerm and t.symbol.type == clingo.SymbolType.Function:
            out.add((t.symbol.name, len(t.symbol.arguments)))

    def walk(n: object) -> None:
        if isinstance(n, A.AST):
            if n.ast_type in (A.ASTType.SymbolicAtom, A.ASTType.TheoryAtom):
                symbol(n.symbol if n.ast_type == A.ASTType.SymbolicAtom else n.term)
            for k in n.child_keys:
                walk(getattr(n, k))
        elif isinstance(n, Iterable) and not isinstance(n, str):
            for x in n:
                walk(x)

    walk(node)
    return out


# ---------------------------------------------------------------------------------------------
# AST -> model


def term_from_ast(node: A.AST) -> Term:
    t = node.ast_type
    if t == A.ASTType.Variable:
        return Var(node.name)
    if t == A.ASTType.SymbolicTerm:
        return _symbol(node.symbol)
    if t == A.ASTType.Function:
        if node.external:
            raise Unsupported("an external function (@f)")
        return Fn(node.name, tuple(term_from_ast(a) for a in node.arguments))
    if t == A.ASTType.BinaryOperation:
        return BinOp(_BIN[node.operator_type], term_from_ast(node.left), term_from_ast(node.right))
    if t == A.ASTType.UnaryOperation:
        arg = term_from_ast(node.argument)
        op = _UN[node.operator_type]
        # a negative number is written -1; --1 stays what it is, so that printing round-trips
        if op == "-" and isinstance(arg, Num) and node.argument.ast_type == A.ASTType.SymbolicTerm:
            return Num(-arg.value)
        return UnOp(op, arg)
    if t == A.ASTType.Interval:
        return Interval(term_from_ast(node.left), term_from_ast(node.right))
    raise Unsupported(_construct(t))


_CONSTRUCTS = {
    A.ASTType.Pool: "a pool (;)",
    A.ASTType.Disjunction: "a disjunctive head",
    A.ASTType.HeadAggregate: "an aggregate in a head (#count, #sum)",
    A.ASTType.TheoryAtom: "a theory atom",
    A.ASTType.BooleanConstant: "#true or #false",
}


def _construct(t: A.ASTType, what: str = "the construct") -> str:
    """A name for the user of a construct the model does not represent."""
    return _CONSTRUCTS.get(t, f"{what} {str(t).rsplit('.', 1)[-1]}")


def _symbol(sym: clingo.Symbol) -> Term:
    if sym.type == clingo.SymbolType.Number:
        return Num(sym.number)
    if sym.type == clingo.SymbolType.String:
        return Str(sym.string)
    if sym.type == clingo.SymbolType.Function:
        if sym.negative:
            raise Unsupported("a negative constant")
        if not sym.arguments:
            return Sym(sym.name)
        return Fn(sym.name, tuple(_symbol(a) for a in sym.arguments))
    raise Unsupported("#inf or #sup")


def _atom(node: A.AST) -> Atom:
    """A symbolic atom's term: ``p(..)``, ``-p(..)`` or a constant ``p``."""
    neg = False
    if node.ast_type == A.ASTType.UnaryOperation and node.operator_type == A.UnaryOperator.Minus:
        neg, node = True, node.argument
    if node.ast_type == A.ASTType.Function and not node.external:
        return Atom(node.name, tuple(term_from_ast(a) for a in node.arguments), neg)
    if node.ast_type == A.ASTType.SymbolicTerm:
        sym = node.symbol
        if sym.type == clingo.SymbolType.Function:
            args = tuple(_symbol(a) for a in sym.arguments)
            return Atom(sym.name, args, neg or sym.negative)
    raise Unsupported(_construct(node.ast_type, "the atom"))


def _literal(node: A.AST) -> Lit | Cmp:
    sign = _SIGN[node.sign]
    atom = node.atom
    if atom.ast_type == A.ASTType.SymbolicAtom:
        return Lit(_atom(atom.symbol), sign)
    if atom.ast_type == A.ASTType.Comparison:
        if len(atom.guards) != 1:
            raise Unsupported("a chained comparison (a < X < b)")
        guard = atom.guards[0]
        cmp = Cmp(_CMP[guard.comparison], term_from_ast(atom.term), term_from_ast(guard.term))
        if sign == NOT:
            return cmp.negated()
        if sign == NOTNOT:
            return cmp
        return cmp
    raise Unsupported(_construct(atom.ast_type))


def _condition(nodes: Iterable[A.AST]) -> tuple[Lit | Cmp, ...]:
    return tuple(_literal(n) for n in nodes)


def _guard_left(g: A.AST | None) -> tuple[Term, str] | None:
    if g is None:
        return None
    # clingo stores a left guard "t op AGG" with op as written between t and the aggregate
    return (term_from_ast(g.term), _CMP[g.comparison])


def _guard_right(g: A.AST | None) -> tuple[str, Term] | None:
    if g is None:
        return None
    return (_CMP[g.comparison], term_from_ast(g.term))


def _body_literal(node: A.AST) -> BodyLit:
    if node.ast_type == A.ASTType.ConditionalLiteral:
        return CondLit(_plain_lit(node.literal), _condition(node.condition))
    if node.ast_type != A.ASTType.Literal:
        raise Unsupported(_construct(node.ast_type))
    atom = node.atom
    sign = _SIGN[node.sign]
    if atom.ast_type == A.ASTType.BodyAggregate:
        elements = tuple(
            AggElem(tuple(term_from_ast(t) for t in e.terms), _condition(e.condition))
            for e in atom.elements
        )
        return Agg(
            _AGG[atom.function],
            elements,
            _guard_left(atom.left_guard),
            _guard_right(atom.right_guard),
            sign,
        )
    if atom.ast_type == A.ASTType.Aggregate:
        elements_c = tuple(
            CondLit(_plain_lit(e.literal), _condition(e.condition)) for e in atom.elements
        )
        return Agg(
            "", elements_c, _guard_left(atom.left_guard), _guard_right(atom.right_guard), sign
        )
    if atom.ast_type == A.ASTType.BooleanConstant:
        raise Unsupported("#true or #false in a body")
    return _literal(node)


def _plain_lit(node: A.AST) -> Lit:
    lit = _literal(node)
    if not isinstance(lit, Lit):
        raise Unsupported("a comparison as a conditional literal")
    return lit


def rule_from_ast(stm: A.AST, loc: SourceLocation) -> Rule:
    head = stm.head
    body = tuple(_body_literal(b) for b in stm.body)
    if head.ast_type == A.ASTType.Literal:
        if head.atom.ast_type == A.ASTType.BooleanConstant and not head.atom.value:
            return Rule(None, body, loc)
        lit = _literal(head)
        if not isinstance(lit, Lit) or lit.sign != POS:
            raise Unsupported("a negated head")
        return Rule(lit.atom, body, loc)
    if head.ast_type == A.ASTType.Aggregate:
        elements = tuple(
            CondLit(_plain_lit(e.literal), _condition(e.condition)) for e in head.elements
        )
        lower, upper = _choice_bounds(head.left_guard, head.right_guard)
        return Rule(Choice(elements, lower, upper), body, loc)
    raise Unsupported(_construct(head.ast_type))


def _choice_bounds(left: A.AST | None, right: A.AST | None) -> tuple[Term | None, Term | None]:
    """The bounds ``lo { .. } hi`` of a choice head, whichever side clingo put them on."""
    lower: Term | None = None
    upper: Term | None = None
    for guard, on_left in ((left, True), (right, False)):
        if guard is None:
            continue
        op = _CMP[guard.comparison]
        bound = term_from_ast(guard.term)
        if not on_left:  # "AGG op t" reads as "t op' AGG"
            op = {"<=": ">=", "<": ">", ">=": "<=", ">": "<", "=": "=", "!=": "!="}[op]
        if op == "<=":
            lower = bound
        elif op == "<":
            lower = simplify(BinOp("+", bound, Num(1)))
        elif op == ">=":
            upper = bound
        elif op == ">":
            upper = simplify(BinOp("-", bound, Num(1)))
        elif op == "=":
            lower = upper = bound
        else:
            raise Unsupported("a choice bound with !=")
    return lower, upper
