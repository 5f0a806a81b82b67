"""A positioned reading of PDDL text as s-expressions, for the places of what is refused.

The ``pddl`` package builds formulas without source positions; this reader gives every list
and token its line and column, so that a refusal can say where the construct is.
"""

from __future__ import annotations

from dataclasses import dataclass

from macrogen.errors import InputError, SourceLocation

__all__ = ["SList", "SToken", "read_sexps"]


@dataclass(frozen=True)
class SToken:
    text: str
    location: SourceLocation


@dataclass(frozen=True)
class SList:
    items: list[SList | SToken]
    location: SourceLocation

    @property
    def head(self) -> str:
        """The first item's text, lower case (``""`` when it is a list or absent)."""
        if self.items and isinstance(self.items[0], SToken):
            return self.items[0].text.lower()
        return ""

    def walk(self) -> list[SList]:
        """This list and every list inside it, in reading order."""
        out: list[SList] = [self]
        for x in self.items:
            if isinstance(x, SList):
                out.extend(x.walk())
        return out


def read_sexps(text: str, file: str) -> list[SList]:
    """The top-level lists of ``text`` (comments ``;`` to the end of the line skipped)."""
    stack: list[SList] = []
    top: list[SList] = []
    line, col = 1, 1
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "\n":
            line, col, i = line + 1, 1, i + 1
            continue
        if c.isspace():
            i, col = i + 1, col + 1
            continue
        if c == ";":
            while i < n and text[i] != "\n":
                i += 1
            continue
        here = SourceLocation(file, line, col)
        if c == "(":
            stack.append(SList([], here))
            i, col = i + 1, col + 1
            continue
        if c == ")":
            if not stack:
                raise InputError("unbalanced ')'", here)
            done = stack.pop()
            if stack:
                stack[-1].items.append(done)
            else:
                top.append(done)
            i, col = i + 1, col + 1
            continue
        j = i
        while j < n and not text[j].isspace() and text[j] not in "();":
            j += 1
        token = SToken(text[i:j], here)
        if not stack:
            raise InputError(f"'{token.text}' outside of any list", here)
        stack[-1].items.append(token)
        col += j - i
        i = j
    if stack:
        raise InputError("unbalanced '(': this list is never closed", stack[-1].location)
    return top
