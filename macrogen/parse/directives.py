"""Comment directives that settle what structure cannot: ``%@action name/arity``,
``%@fluent name/arity``, ``%@static name/arity`` (arity with the time argument).

``%@macro`` lines are the emitter's and are read by :mod:`macrogen.spec`; any other ``%@kind``
is refused, so that a typo is not ignored.
"""

from __future__ import annotations

import re

from macrogen.asp import Parsed
from macrogen.errors import ClassificationError, SourceLocation
from macrogen.timing import Key

KINDS = ("action", "fluent", "static")
_ITEM = re.compile(r"(-?[a-z_][A-Za-z0-9_']*)/(\d+)")


def read_directives(parsed: Parsed) -> tuple[dict[str, set[Key]], dict[Key, SourceLocation]]:
    """The declared predicates per kind, and where each was declared first."""
    declared: dict[str, set[Key]] = {k: set() for k in KINDS}
    declared_at: dict[Key, SourceLocation] = {}
    for d in parsed.directives:
        if d.kind == "macro":
            continue
        if d.kind not in KINDS:
            raise ClassificationError(
                f"unknown directive %@{d.kind} (expected %@action, %@fluent or %@static)",
                d.location,
            )
        for item in re.split(r"[,\s]+", d.body.strip()):
            m = _ITEM.fullmatch(item)
            if not m:
                raise ClassificationError(
                    f"%@{d.kind} takes name/arity (the arity with the time argument), not '{item}'",
                    d.location,
                )
            k = (m.group(1).lstrip("-"), int(m.group(2)))
            for other, keys in declared.items():
                if other != d.kind and k in keys:
                    raise ClassificationError(
                        f"%@{d.kind} {k[0]}/{k[1]}: it is declared %@{other} already",
                        d.location,
                    )
            if d.kind in ("action", "fluent") and k[1] == 0:
                raise ClassificationError(
                    f"%@{d.kind} {k[0]}/0: an {d.kind} has a time argument, so its "
                    "arity is at least 1 (the arity counts the time argument)",
                    d.location,
                )
            declared[d.kind].add(k)
            declared_at.setdefault(k, d.location)
    return declared, declared_at
