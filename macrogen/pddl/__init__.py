"""PDDL as one more front end of macrogen's internal form (docs/pddl.md).

In: a PDDL domain file (``:strips``, ``:typing``, ``:negative-preconditions``, ``:equality``,
``:conditional-effects``). Out: a :class:`~macrogen.model.Domain` of action schemas, as the
ASP parser gives; and back: a PDDL domain with composed macros added.
"""

from __future__ import annotations

from argparse import Namespace
from collections.abc import Sequence
from pathlib import Path

from macrogen.compose import Composition, compose_all
from macrogen.errors import InputError, SourceLocation
from macrogen.model import Domain
from macrogen.pddl.reader import READ_REQUIREMENTS, PddlSource, load_pddl_domain, read_pddl_text

__all__ = [
    "READ_REQUIREMENTS",
    "PddlSource",
    "asp_outputs",
    "is_pddl",
    "load_pddl_domain",
    "load_pddl_files",
    "macro_domain",
    "pddl_outputs",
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


def pddl_outputs(args: Namespace, compositions: Sequence[Composition]) -> list[tuple[str, str]]:
    """What ``macrogen compose`` writes for a PDDL base (the hook of commands/compose.py):
    ``(path, text)`` pairs, all made before anything is written."""
    to = getattr(args, "to", None) or ("pddl" if is_pddl(args.out) else "asp")
    problems: list[str] = list(getattr(args, "problem", None) or [])
    if not is_pddl(args.base):
        raise InputError(
            "compose writes an ASP encoding for an ASP base: write OUT.lp, then "
            "'macrogen export OUT.lp --pddl DIR' writes its PDDL domain (docs/pddl.md)",
            SourceLocation(args.out),
        )
    if to == "pddl" and not is_pddl(args.out):
        raise InputError("--to pddl writes a PDDL domain: give --out FILE.pddl", None)
    if to == "asp" and is_pddl(args.out):
        raise InputError("--to asp writes an ASP encoding: give --out FILE.lp", None)
    if to == "pddl" and (args.incremental or problems):
        raise InputError("--incremental and --problem are for --to asp", None)
    (base,) = args.base
    if to == "pddl":
        return [(args.out, macro_domain(base, compositions, only_macros=args.only_macros))]
    return asp_outputs(
        base,
        args.spec,
        args.out,
        problems,
        only_macros=args.only_macros,
        incremental=args.incremental,
    )


def asp_outputs(
    base: str,
    spec: str,
    out: str,
    problems: Sequence[str],
    *,
    only_macros: bool = False,
    incremental: bool = False,
) -> list[tuple[str, str]]:
    """The ASP macro encoding of the PDDL domain ``base`` (its actions in the internal form,
    read by the ASP parser, composed and emitted as for any encoding), and the facts of each
    problem, written beside ``out`` as ``PROBLEM.lp``."""
    from macrogen.emit import emit
    from macrogen.parse import read_domain_text
    from macrogen.pddl.asp import domain_asp, problem_asp
    from macrogen.spec import read_spec

    source = load_pddl_domain(base)
    name = str(Path(base).with_suffix(".lp"))
    text = domain_asp(source)
    domain = read_domain_text(text, name)
    comps = compose_all(domain, read_spec(spec))
    encoding = emit(
        domain,
        comps,
        only_macros=only_macros,
        incremental=incremental,
        sources={name: text},
        header=f"Macros from {spec} over the PDDL domain {base}; run `macrogen compose`.",
        name=out,
    )
    outputs = [(out, encoding)]
    for p in problems:
        target = str(Path(out).parent / Path(p).with_suffix(".lp").name)
        outputs.append((target, problem_asp(source, p)))
    return outputs
