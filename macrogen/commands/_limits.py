"""What clingo would read wrongly, or without end, refused before it reads it.

- an integer literal beyond clingo's 32 bits: clingo wraps it without a word
  (``p(4294967297).`` is ``p(1)``); refused at its place;
- a horizon constant beyond :data:`~macrogen.commands._options.MAX_HORIZON`
  (``#const timemax=2147483647.`` in an instance): reading such an instance grounds billions
  of time steps; refused at the definition;
- intervals that make more atoms than clingo can ground in memory (``extra(1..2000000000).``,
  :mod:`macrogen.asp.intervals`), counted from their bounds; refused at the statement.

All read the files with clingo's own parser, through :func:`macrogen.asp.parse_program`
(which refuses what clingo would choke on, at its place), or take a program already parsed.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator

import clingo
import clingo.ast as A

from macrogen.asp import Parsed, parse_program
from macrogen.commands._options import CLINGO_MAX, MAX_HORIZON
from macrogen.errors import EncodingSyntaxError, SourceLocation
from macrogen.model import Num

__all__ = [
    "huge_horizon",
    "refuse_huge_horizon",
    "refuse_huge_intervals",
    "refuse_wrapped_integers",
    "wrapped_integers",
]

# 2147483648 has ten digits: a file without a run of ten digits has no literal to wrap
_LONG_DIGITS = re.compile(r"[0-9]{10,}")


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


def wrapped_integers(parsed: Parsed) -> None:
    """Raise :class:`EncodingSyntaxError` at the first integer literal of a parsed program
    that clingo wraps."""
    for name, text in parsed.texts.items():
        if not _LONG_DIGITS.search(text):
            continue
        lines = text.encode("utf-8").split(b"\n")
        for node in (n for s in parsed.raw.get(name, []) for n in _nodes(s)):
            if node.ast_type != A.ASTType.SymbolicTerm:
                continue
            if node.symbol.type != clingo.SymbolType.Number:
                continue
            literal = _slice(lines, node.location).strip()
            if literal.isdigit() and int(literal) > CLINGO_MAX:
                raise EncodingSyntaxError(
                    f"the integer {literal.decode()} is beyond clingo's 32-bit integers (at most "
                    f"{CLINGO_MAX}); clingo would read it as {node.symbol.number}",
                    SourceLocation(name, node.location.begin.line, node.location.begin.column),
                )


def refuse_wrapped_integers(paths: Iterable[str]) -> None:
    """:func:`wrapped_integers` of files (read with :func:`macrogen.asp.parse_program`, which
    reports a file it cannot read or parse at its place); only files with a run of ten
    digits are parsed."""
    suspects = []
    for path in paths:
        try:
            with open(path, "rb") as handle:
                if _LONG_DIGITS.search(handle.read().decode("latin-1")):
                    suspects.append(path)
        except OSError:
            continue  # the stage that reads it names the problem
    if suspects:
        wrapped_integers(parse_program(suspects))


def huge_horizon(parsed: Parsed, names: Iterable[str]) -> None:
    """Raise :class:`EncodingSyntaxError` at a ``#const NAME = N.`` of a horizon constant
    (one of ``names``) with ``N`` above :data:`MAX_HORIZON`."""
    wanted = set(names)
    for stm in parsed.statements:
        if stm.kind != "const" or stm.name not in wanted or not isinstance(stm.value, Num):
            continue
        if stm.value.value > MAX_HORIZON:
            raise EncodingSyntaxError(
                f"the horizon constant {stm.name} is {stm.value.value}, more steps than the "
                f"planner tries (at most {MAX_HORIZON}): reading this instance would ground "
                "that many time steps; give a small value (the planner sets the horizon "
                "itself, up to --max-horizon)",
                stm.location,
            )


def refuse_huge_horizon(paths: Iterable[str], names: Iterable[str]) -> None:
    """:func:`huge_horizon` of files that define constants (parsed as above)."""
    defining = []
    for path in paths:
        try:
            with open(path, "rb") as handle:
                if b"#const" in handle.read():
                    defining.append(path)
        except OSError:
            continue
    if defining:
        huge_horizon(parse_program(defining), names)


def refuse_huge_intervals(paths: Iterable[str], horizon: str) -> None:
    """Files (read together, a constant of one bounding an interval of another) whose
    intervals make too many atoms; the horizon constant counts as 0 (the planner sets it)."""
    from macrogen.asp.intervals import check_files

    check_files(parse_program(list(paths)).raw, [f"{horizon}=0"])
