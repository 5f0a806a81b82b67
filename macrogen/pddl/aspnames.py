"""The ASP spelling of an exported domain's names, carried by a comment of the domain.

PDDL names are case-insensitive, and ``macrogen export`` writes them in lower case
(``changeAngle`` is ``changeangle``); a macro spec written for the encoding names the actions
as the encoding does. The export writes the names that differ as one comment line in the
domain's header, ``; ASP names: changeangle=changeAngle hasangle=hasAngle``; the PDDL reader
reads them back as the internal names, so that the exported domain reads into the encoding's
schemas, names and all, and the PDDL writer carries the line on to a macro domain.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

from macrogen.errors import InputError, SourceLocation

__all__ = ["PREFIX", "names_comment", "read_names_comment"]

PREFIX = "; ASP names:"
_PAIR = re.compile(r"([a-z][a-z0-9_-]*)=([a-z_][A-Za-z0-9_']*)")


def names_comment(names: Mapping[str, str]) -> str:
    """The comment line of ``names`` (PDDL name -> ASP name), empty when none differs."""
    pairs = sorted((p, a) for p, a in names.items() if p != a)
    if not pairs:
        return ""
    return f"{PREFIX} {' '.join(f'{p}={a}' for p, a in pairs)}\n"


def read_names_comment(text: str, file: str) -> dict[str, str]:
    """The names (PDDL name in lower case -> ASP name) of the comment line in the header of
    ``text`` (the comments before the first form), if any."""
    out: dict[str, str] = {}
    for n, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if stripped and not stripped.startswith(";"):
            break
        if not stripped.startswith(PREFIX):
            continue
        for word in stripped[len(PREFIX) :].split():
            m = _PAIR.fullmatch(word)
            if m is None:
                col = line.index(word) + 1
                raise InputError(
                    f"'{word}' is not a pair 'pddl_name=AspName' of the ASP names",
                    SourceLocation(file, n, col),
                )
            out[m.group(1)] = m.group(2)
    return out
