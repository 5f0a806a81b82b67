"""What clingo would read wrongly, or without end, refused before it reads it.

- an integer literal beyond clingo's 32 bits: clingo wraps it without a word
  (``p(4294967297).`` is ``p(1)``); refused at its place;
- a horizon constant beyond :data:`~macrogen.commands._options.MAX_HORIZON`
  (``#const timemax=2147483647.`` in an instance): reading such an instance grounds billions
  of time steps; refused at the definition.

Both read the files with clingo's own parser; a file clingo cannot parse is left alone here
(the stage that reads it reports its syntax error).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator

import clingo
import clingo.ast as A

from macrogen.commands._options import CLINGO_MAX, MAX_HORIZON
from macrogen.errors import EncodingSyntaxError, SourceLocation

__all__ = ["refuse_huge_horizon", "refuse_wrapped_integers"]

# 2147483648 has ten digits: a file without a run of ten digits has no literal to wrap
_LONG_DIGITS = re.compile(rb"[0-9]{10,}")


def _read(path: str) -> bytes | None:
    try:
        with open(path, "rb") as handle:
            return handle.read()
    except OSError:
        return None  # the stage that reads it names the problem


def _statements(text: bytes) -> list[A.AST] | None:
    found: list[A.AST] = []
    try:
        A.parse_string(
            text.decode("utf-8"), found.append, logger=lambda _c, _m: None, message_limit=1
        )
    except (RuntimeError, UnicodeDecodeError):
        return None
    return found


def _nodes(node: object) -> Iterator[A.AST]:
    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, A.AST):
            yield n
            stack.extend(getattr(n, key) for key in n.child_keys)
        elif isinstance(n, list | tuple | A.ASTSequence):
            stack.extend(n)


def _slice(lines: list[bytes], loc: A.Location) -> bytes:
    b, e = loc.begin, loc.end
    if b.line != e.line or b.line > len(lines):
        return b""
    return lines[b.line - 1][b.column - 1 : e.column - 1]


def refuse_wrapped_integers(paths: Iterable[str]) -> None:
    """Raise :class:`EncodingSyntaxError` at the first integer literal that clingo wraps."""
    for path in paths:
        text = _read(path)
        if text is None or not _LONG_DIGITS.search(text):
            continue
        statements = _statements(text)
        if statements is None:
            continue
        lines = text.split(b"\n")
        for node in (n for s in statements for n in _nodes(s)):
            if node.ast_type != A.ASTType.SymbolicTerm:
                continue
            if node.symbol.type != clingo.SymbolType.Number:
                continue
            literal = _slice(lines, node.location).strip()
            if literal.isdigit() and int(literal) > CLINGO_MAX:
                raise EncodingSyntaxError(
                    f"the integer {literal.decode()} is beyond clingo's 32-bit integers (at most "
                    f"{CLINGO_MAX}); clingo would read it as {node.symbol.number}",
                    SourceLocation(path, node.location.begin.line, node.location.begin.column),
                )


def refuse_huge_horizon(paths: Iterable[str], names: Iterable[str]) -> None:
    """Raise :class:`EncodingSyntaxError` at a ``#const NAME = N.`` of a horizon constant
    (one of ``names``) with ``N`` above :data:`MAX_HORIZON`."""
    wanted = set(names)
    if not wanted:
        return
    for path in paths:
        text = _read(path)
        if text is None or b"#const" not in text:
            continue
        statements = _statements(text)
        for stm in statements or ():
            if stm.ast_type != A.ASTType.Definition or stm.name not in wanted:
                continue
            value = stm.value
            if value.ast_type != A.ASTType.SymbolicTerm:
                continue
            if value.symbol.type != clingo.SymbolType.Number:
                continue
            if value.symbol.number > MAX_HORIZON:
                raise EncodingSyntaxError(
                    f"the horizon constant {stm.name} is {value.symbol.number}, more steps "
                    f"than the planner tries (at most {MAX_HORIZON}): reading this instance "
                    "would ground that many time steps; give a small value (the planner sets "
                    "the horizon itself, up to --max-horizon)",
                    SourceLocation(path, stm.location.begin.line, stm.location.begin.column),
                )
