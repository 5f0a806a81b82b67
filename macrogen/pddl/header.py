"""The macros a composed PDDL domain stands for, from the ``;`` comments at its top.

``macrogen compose DOMAIN.pddl SPEC --out MACROS.pddl`` writes each macro's spec, bindings
explicit, as a comment before the domain (``;   macro pick_move(B,R,G,To) = pick(B,R,G) ;
move(R,To).``): what ``%@macro`` directives are to an ASP macro encoding. A PDDL action's
parameters are its macro's, in the spec's order.
"""

from __future__ import annotations

from macrogen.errors import SourceLocation, SpecError
from macrogen.fileio import read_text
from macrogen.model import Expansion, Step

__all__ = ["HEADER", "header_expansions", "header_specs", "pddl_key"]

HEADER = "; Macros composed by macrogen"


def header_specs(path: str) -> list[tuple[str, int]]:
    """The specs of the header comment of the PDDL domain ``path``, with their lines (a spec
    continued over several lines is joined)."""
    lines = read_text(path, "PDDL domain").splitlines()
    if not lines or not lines[0].startswith(HEADER):
        return []
    specs: list[tuple[str, int]] = []
    current, first = "", 0
    for n, line in enumerate(lines[1:], 2):
        if not line.startswith(";") or line.startswith("; ASP names:"):
            break
        first = first or n
        current = f"{current} {line[1:].strip()}".strip()
        if current.endswith("."):
            specs.append((current, first))
            current, first = "", 0
    return specs


def pddl_key(name: str) -> str:
    """A name as PDDL compares it: case-insensitive, ``-`` and ``_`` one (the reader writes
    ``-`` as ``_``)."""
    return name.lower().replace("-", "_")


def header_expansions(path: str) -> dict[str, Expansion]:
    """The macros of the header of ``path``, by :func:`pddl_key` of their names."""
    from macrogen.spec import parse_spec

    out: dict[str, Expansion] = {}
    for text, line in header_specs(path):
        where = SourceLocation(path, line, 1)
        try:
            (spec,) = parse_spec(text, path)
        except (SpecError, ValueError) as err:
            message = err.message if isinstance(err, SpecError) else str(err)
            raise SpecError(f"in the macros' header: {message}", where) from None
        if spec.params is None or any(s.args is None for s in spec.steps):
            raise SpecError("a macro of the header gives every binding explicitly", where)
        steps = tuple(Step(s.action, tuple(s.args or ())) for s in spec.steps)
        out[pddl_key(spec.name)] = Expansion(spec.name, spec.params, steps, where)
    return out
