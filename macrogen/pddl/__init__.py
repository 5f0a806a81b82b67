"""PDDL as one more front end of macrogen's internal form (docs/pddl.md).

In: a PDDL domain file (``:strips``, ``:typing``, ``:negative-preconditions``, ``:equality``,
``:conditional-effects``). Out: a :class:`~macrogen.model.Domain` of action schemas, as the
ASP parser gives; and back: a PDDL domain with composed macros added.
"""

from __future__ import annotations

from argparse import Namespace
from collections.abc import Sequence

from macrogen.compose import Composition
from macrogen.errors import InputError, SourceLocation
from macrogen.model import Domain
from macrogen.pddl.reader import READ_REQUIREMENTS, PddlSource, load_pddl_domain, read_pddl_text

__all__ = [
    "READ_REQUIREMENTS",
    "PddlSource",
    "is_pddl",
    "load_pddl_domain",
    "load_pddl_files",
    "macro_domain",
    "read_pddl_text",
]


def is_pddl(paths: str | Sequence[str]) -> bool:
    """``paths`` name a PDDL domain (by the ``.pddl`` suffix)."""
    files = [paths] if isinstance(paths, str) else list(paths)
    return any(f.lower().endswith(".pddl") for f in files)


def load_pddl_files(paths: Sequence[str]) -> Domain:
    """The domain of one PDDL file (the hook of :func:`macrogen.parse.load_domain`)."""
    files = list(paths)
    if len(files) != 1:
        raise InputError(
            "a PDDL domain is one file: give the domain alone (problem files are instances)",
            SourceLocation(files[1] if len(files) > 1 else "<none>"),
        )
    return load_pddl_domain(files[0]).domain


def macro_domain(base: str, compositions: Sequence[Composition], *, only_macros: bool) -> str:
    """The PDDL domain ``base`` with the composed macros added (alone with ``only_macros``)."""
    from macrogen.pddl.writer import macro_domain_text

    return macro_domain_text(load_pddl_domain(base), compositions, only_macros=only_macros)


def pddl_text(args: Namespace, compositions: Sequence[Composition]) -> str:
    """What ``macrogen compose`` writes for a PDDL base (the hook of commands/compose.py)."""
    if not is_pddl(args.base):
        raise InputError(
            "writing a PDDL domain from an ASP encoding is not implemented (issue 15): "
            "compose a PDDL base, or write OUT.lp",
            SourceLocation(args.out),
        )
    if not is_pddl(args.out):
        raise InputError(
            "a PDDL base writes a PDDL domain: give --out FILE.pddl (the translation to ASP "
            "is not implemented yet)",
            SourceLocation(args.out),
        )
    if args.incremental:
        raise InputError("--incremental is clingo's multi-shot form: not for PDDL", None)
    (base,) = args.base
    return macro_domain(base, compositions, only_macros=args.only_macros)
