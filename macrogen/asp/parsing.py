"""The clingo edge of the reader: clingo's own parser, and its AST turned into model objects.

clingo's parser is the grammar of record; this module calls it, turns its errors into
:class:`~macrogen.errors.EncodingSyntaxError` with clingo's location, and converts the parts of
its AST that action encodings use into the plain objects of :mod:`macrogen.model`. Anything it
cannot represent (theory atoms, disjunctive heads, pools) is kept as source text with the
``raw`` flag so that later stages copy it unchanged and never misread it.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import clingo
import clingo.ast as A

from macrogen.errors import EncodingSyntaxError, InputError, SourceLocation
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
    "file_includes",
    "include_path",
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

    # rule, const, show, program, external, defined, minimize, heuristic, project, other
    kind: str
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
    # the statement in macrogen's internal form, when a dialect rewrote it (``text`` and
    # ``location`` stay as written, for messages and for editing the file in place)
    internal: str | None = None

    @property
    def internal_text(self) -> str:
        return self.text if self.internal is None else self.internal


@dataclass
class Parsed:
    """A parsed program: statements in order, directives, and the files' texts."""

    statements: list[SourceStatement] = field(default_factory=list)
    directives: list[Directive] = field(default_factory=list)
    texts: dict[str, str] = field(default_factory=dict)
    raw: dict[str, list[A.AST]] = field(default_factory=dict)  # clingo's statements, per file
    files: list[str] = field(default_factory=list)  # every file read, included ones too
    includes: list[tuple[str, SourceLocation, str]] = field(default_factory=list)  # by, where, file
    incmode: SourceLocation | None = None  # where `#include <incmode>.` stands, if it does
    # the program part each included file is read in: its includer's at the #include
    include_parts: dict[str, tuple[str, tuple[str, ...]]] = field(default_factory=dict)

    @property
    def given(self) -> list[str]:
        """The files read as given, without those they include: what clingo is to load (it
        reads the includes itself, and a file loaded twice redefines its constants)."""
        included = {f for _, _, f in self.includes}
        return [f for f in self.files if f not in included]


def parse_sources(sources: Sequence[tuple[str, str]]) -> Parsed:
    """Parse ``(name, text)`` pairs with clingo's parser, in order; ``#include "file".`` is
    read relative to the including file (relative to the working directory for a text that
    is not a file), each file once, as clingo does."""
    parsed = Parsed()
    seen: set[str] = set()
    for name, text in sources:
        _read_source(name, text, parsed, seen, ("base", ()), [])
    return parsed


def parse_program(paths: Iterable[str]) -> Parsed:
    """Read and parse files (raising :class:`~macrogen.errors.InputError` when unreadable)."""
    return parse_sources([(str(p), read_text(p, "encoding")) for p in paths])


Part = tuple[str, tuple[str, ...]]


@dataclass(frozen=True)
class _Include:
    """An ``#include`` directive: where it stands in its file and what it names."""

    start: int  # offset of '#' in the text
    end: int  # offset after the closing '.'
    location: SourceLocation
    target: str
    system: bool  # <incmode> rather than "file"


def _read_source(
    name: str, text: str, parsed: Parsed, seen: set[str], part: Part, stack: list[str]
) -> None:
    """Parse one file into ``parsed``, its includes read where they stand."""
    key = os.path.normpath(os.path.abspath(name)) if os.path.isfile(name) else name
    if key in seen:
        return  # clingo reads a file once
    seen.add(key)
    parsed.texts[name] = text
    parsed.files.append(name)
    includes = _lex(name, text)
    blanked = text
    for inc in reversed(includes):  # clingo must not resolve them relative to the cwd
        span = re.sub(r"[^\n]", " ", blanked[inc.start : inc.end])
        blanked = blanked[: inc.start] + span + blanked[inc.end :]
    statements = _parse_one(name, blanked, parsed)
    starts = _line_starts(text)
    pending = list(includes)
    current = part
    for stm in statements:
        here = _offset_of(text, starts, stm.location)
        while pending and pending[0].start < here:
            current = _include(pending.pop(0), name, parsed, seen, current, stack)
        if stm.kind == "program" and not stm.text.strip():
            if stack or part != ("base", ()):
                continue  # the implicit `#program base.` of an included file: not clingo's
        if stm.kind == "program":
            current = stm.program
        else:
            # an included file starts in its includer's part; after an include clingo
            # continues the including file in the base part
            stm.program = current
        parsed.statements.append(stm)
    for inc in pending:
        current = _include(inc, name, parsed, seen, current, stack)


def _line_starts(text: str) -> list[int]:
    out = [0]
    for i, c in enumerate(text):
        if c == "\n":
            out.append(i + 1)
    return out


def _offset_of(text: str, starts: list[int], loc: SourceLocation) -> int:
    """Where a clingo location (columns in bytes) falls in ``text``."""
    if not 0 < loc.line <= len(starts):
        return len(text)
    begin = starts[loc.line - 1]
    line = text[begin : starts[loc.line] if loc.line < len(starts) else len(text)]
    col = len(line.encode("utf-8")[: max(loc.column - 1, 0)].decode("utf-8", "ignore"))
    return begin + col


def _include(
    inc: _Include, includer: str, parsed: Parsed, seen: set[str], part: Part, stack: list[str]
) -> Part:
    """Read one include; return the part the including file continues in."""
    if inc.system:
        if inc.target != "incmode":
            raise EncodingSyntaxError(
                f"#include <{inc.target}>: the only clingo library macrogen reads is <incmode>",
                inc.location,
            )
        if parsed.incmode is None:
            parsed.incmode = inc.location
        return part
    path = include_path(includer, inc.target)
    if path in stack or path == includer:
        return ("base", ())
    try:
        text = read_text(path, "included file")
    except InputError as exc:
        raise InputError(
            f"cannot read the included file '{inc.target}' ({path}): {exc.message}",
            inc.location,
        ) from None
    parsed.includes.append((includer, inc.location, path))
    parsed.include_parts.setdefault(path, part)
    _read_source(path, text, parsed, seen, part, [*stack, includer])
    return ("base", ())


_INCLUDE = re.compile(r'#include\s*(?:"((?:[^"\\\n]|\\.)*)"|<([A-Za-z_][A-Za-z0-9_]*)>)\s*\.')


def _lex(name: str, text: str) -> list[_Include]:
    """The ``#include`` directives of a program text, outside comments and strings.

    Also refuses a character outside ASCII in the program text proper (strings and comments
    may hold any): clingo reports it with a message cut inside the character's UTF-8 bytes,
    which its Python binding cannot decode, and the process aborts."""
    found: list[_Include] = []
    i, n = 0, len(text)
    line, start = 1, 0  # line number and the index where it starts
    last = "."  # the last character of the program proper: a statement ends at "."
    while i < n:
        c = text[i]
        end = i + 1
        if c == "\n":
            line, start = line + 1, i + 1
        elif c == "%":
            end = _comment_end(text, i)
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"' and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            end = min(j + 1, n)
        elif c == "#" and text.startswith("#include", i):
            m = _INCLUDE.match(text, i)
            where = SourceLocation(name, line, i - start + 1)
            if m is None:
                raise EncodingSyntaxError('expected #include "file". or #include <incmode>.', where)
            if last != ".":
                # the included text would be read as the rest of the open statement
                raise EncodingSyntaxError(
                    "syntax error, unexpected #include: the statement before it does not "
                    "end with a period",
                    where,
                )
            target = m.group(1) if m.group(1) is not None else m.group(2)
            found.append(_Include(i, m.end(), where, target, m.group(1) is None))
            end = m.end()
            c = "."  # ends like a statement
        elif ord(c) > 127:
            raise EncodingSyntaxError(
                f"unexpected character {c!r}: outside strings and comments a clingo program "
                "is ASCII",
                SourceLocation(name, line, i - start + 1),
            )
        if end > i + 1:
            line += text.count("\n", i, end)
            nl = text.rfind("\n", i, end)
            start = start if nl < 0 else nl + 1
        if not c.isspace() and c != "%":
            last = c
        i = end
    return found


def file_includes(name: str, text: str) -> list[tuple[int, int, str]]:
    """The spans (start, end) of the ``#include "file".`` directives of a program text,
    outside comments and strings (``#include <incmode>.`` is not one: clingo supplies it),
    each with the path of the file it reads (as :func:`include_path` makes it)."""
    return [
        (inc.start, inc.end, include_path(name, inc.target))
        for inc in _lex(name, text)
        if not inc.system
    ]


def include_path(includer: str, target: str) -> str:
    """The file that ``#include "target".`` in ``includer`` reads: relative to the
    including file (to the working directory for a text that is not a file)."""
    base = os.path.dirname(includer) if os.path.isfile(includer) else ""
    return os.path.normpath(os.path.join(base, target))


def _comment_end(text: str, i: int) -> int:
    """The end of the comment that starts at ``i`` (block comments nest)."""
    n = len(text)
    if not text.startswith("%*", i):
        end = text.find("\n", i)
        return n if end < 0 else end
    end, depth = i + 2, 1
    while depth and end < n:
        if text.startswith("%*", end):
            depth, end = depth + 1, end + 2
        elif text.startswith("*%", end):
            depth, end = depth - 1, end + 2
        else:
            end += 1
    return end


def _parse_one(name: str, text: str, parsed: Parsed) -> list[SourceStatement]:
    """The statements of one text (includes already blanked out)."""
    messages: list[str] = []
    lines = text.encode("utf-8").split(b"\n")
    lines = [ln + b"\n" for ln in lines[:-1]] + lines[-1:]
    program: list[tuple[str, tuple[str, ...]]] = [("base", ())]

    raw: list[A.AST] = []
    statements: list[SourceStatement] = []

    def on_statement(stm: A.AST) -> None:
        if stm.ast_type == A.ASTType.Comment:
            return
        raw.append(stm)
        statements.append(_statement(stm, lines, program))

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
    for stm in statements:
        if stm.location.file == "<string>":
            stm.location = SourceLocation(name, stm.location.line, stm.location.column)
            if stm.rule is not None:
                stm.rule = Rule(stm.rule.head, stm.rule.body, stm.location)
    return statements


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
                if stm.ast_type == A.ASTType.Script:
                    continue  # not a rule: nothing to check, and not to be run here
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
    if t in _PASSING:
        return SourceStatement(
            _PASSING[t], text, loc, part, raw=True, predicates=tuple(sorted(_predicates(stm)))
        )
    return SourceStatement(
        "other", text, loc, part, raw=True, predicates=tuple(sorted(_predicates(stm)))
    )


# Statements that choose among answer sets or only show them, never change which exist: they
# pass through to the macro encoding as written and stay out of macrogen's internal program.
_PASSING = {
    A.ASTType.Minimize: "minimize",
    A.ASTType.Heuristic: "heuristic",
    A.ASTType.ProjectAtom: "project",
    A.ASTType.ProjectSignature: "project",
}
PASSING_KINDS = frozenset(_PASSING.values()) | {"show"}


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
