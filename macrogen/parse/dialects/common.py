"""What the dialects share: rewriting a program's rules, keeping every statement's place and
text as written (the rewritten form goes into ``internal``)."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import replace

from macrogen.asp import Parsed, SourceStatement
from macrogen.model import Rule

__all__ = ["rewritten", "with_rule", "without_statements"]


def with_rule(s: SourceStatement, rule: Rule | None) -> SourceStatement:
    """``s`` with another rule; its internal text follows unless the rule is unchanged."""
    if rule == s.rule:
        return s
    return replace(s, rule=rule, internal=None if rule is None else str(rule))


def without_statements(parsed: Parsed) -> Parsed:
    """A program with ``parsed``'s files, texts and directives and no statements yet."""
    return Parsed(
        directives=parsed.directives,
        texts=parsed.texts,
        raw=parsed.raw,
        files=parsed.files,
        includes=parsed.includes,
        incmode=parsed.incmode,
        include_parts=parsed.include_parts,
    )


def rewritten(
    parsed: Parsed,
    fn: Callable[[int, SourceStatement, Rule], Rule],
    statements: Iterable[SourceStatement] | None = None,
) -> Parsed:
    """``parsed`` with ``fn(index, statement, rule)`` applied to every represented rule."""
    out = without_statements(parsed)
    for i, s in enumerate(parsed.statements if statements is None else statements):
        if s.rule is None:
            out.statements.append(s)
        else:
            out.statements.append(with_rule(s, fn(i, s, s.rule)))
    return out
