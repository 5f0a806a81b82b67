"""PDDL names for clingo's names and values, one to one, and back.

PDDL names are case-insensitive words ``[a-z][a-z0-9_-]*`` (Fast Downward lower-cases its
input): a clingo name is written in lower case (``changeAngle`` is ``changeangle``), a number
``n90`` (``n-5`` for -5), a string or a function term a word made of its parts. Two values
that would get one name are told apart by a suffix ``-2``, ``-3``, in a fixed order, so the
same encoding and instance always give the same names.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from macrogen.model import Fn, Num, Str, Sym, Term

__all__ = ["Namer", "word"]

_BAD = re.compile(r"[^a-z0-9_-]")
# the words of PDDL's syntax, which no name of the export takes
RESERVED = frozenset(
    {
        *("and", "or", "not", "imply", "when", "forall", "exists", "either", "object"),
        *("define", "domain", "problem", "increase", "decrease", "assign"),
    }
)


def word(text: str) -> str:
    """``text`` as a PDDL word: lower case, other characters ``_``, a letter first."""
    w = _BAD.sub("_", text.lower())
    return w if w[:1].isalpha() else f"x{w}"


def _value_word(t: Term) -> str:
    if isinstance(t, Num):
        return f"n{t.value}" if t.value >= 0 else f"n-{-t.value}"
    if isinstance(t, Sym):
        return word(t.name)
    if isinstance(t, Str):
        return word(f"s-{t.value}")
    if isinstance(t, Fn):
        return word("-".join([t.name or "tuple", *(_value_word(a) for a in t.args)]))
    return word(str(t))


class Namer:
    """One namespace of PDDL names (predicates and actions share one, objects another)."""

    def __init__(self, reserved: Iterable[str] = ()) -> None:
        self.forward: dict[object, str] = {}
        self.back: dict[str, object] = {}
        self.taken = set(RESERVED) | set(reserved)

    def name(self, key: object, preferred: str) -> str:
        if key in self.forward:
            return self.forward[key]
        base = word(preferred)
        name, k = base, 1
        while name in self.taken:
            k += 1
            name = f"{base}-{k}"
        self.taken.add(name)
        self.forward[key] = name
        self.back[name] = key
        return name

    def value(self, t: Term) -> str:
        return self.name(t, _value_word(t))
