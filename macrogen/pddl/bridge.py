"""``macrogen check`` across the bridge: PDDL domains and problems as the encodings and
instances the checker reads (docs/pddl.md).

The checker compares transitions of ASP programs; a PDDL domain is compared through its ASP
translation, the one ``macrogen compose --to asp`` writes (:mod:`macrogen.pddl.asp`): the
base domain's, the macro domain's (its actions in the base's order, then its macros, each
macro's sequence from the ``;`` comments that ``compose`` writes at the top, as ``%@macro``
directives), each problem's facts over the base domain. A macro encoding in ASP (``compose
--to asp``'s) is read as it is. The translations are written to a directory of the caller's
(a temporary one), and :func:`original_names` puts the user's file names back in the report.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

from macrogen.check.report import EquivalenceReport
from macrogen.errors import InputError, MacrogenError, Problems, SourceLocation
from macrogen.fileio import read_text
from macrogen.pddl import is_pddl, load_pddl_domain
from macrogen.pddl.asp import domain_asp, problem_asp
from macrogen.pddl.header import header_specs
from macrogen.pddl.reader import PddlSource

__all__ = ["Bridged", "bridge", "original_names"]


@dataclass
class Bridged:
    """The checker's inputs, and each translation's original file."""

    base: str
    macro: str
    instances: list[str]
    names: dict[str, str] = field(default_factory=dict)

    def original_place(self, err: MacrogenError) -> MacrogenError:
        """``err`` at the user's file when it is at a translation (its line there said)."""
        where = err.location
        if where is None or where.file not in self.names or isinstance(err, Problems):
            return err
        line = f" (line {where.line} of its ASP translation)" if where.line > 0 else ""
        place = SourceLocation(self.names[where.file], 1, 1)
        return type(err)(f"{err.message}{line}", place)


def bridge(base: str, macro: str, instances: Sequence[str], directory: Path) -> Bridged:
    """The translations of the PDDL files among the inputs, written under ``directory``."""
    if not is_pddl(base):
        where = macro if is_pddl(macro) else next(i for i in instances if is_pddl(i))
        raise InputError(
            "a PDDL macro domain or problem is checked against a PDDL base domain: give the "
            "base as PDDL (or 'macrogen export' the encoding and compose over its domain)",
            SourceLocation(where),
        )
    source = load_pddl_domain(base)
    out = Bridged("", "", [])
    out.base = _write(out, directory / "base" / f"{Path(base).name}.lp", domain_asp(source), base)
    if is_pddl(macro):
        text = _macro_asp(source, macro)
        out.macro = _write(out, directory / "macro" / f"{Path(macro).name}.lp", text, macro)
    else:
        out.macro = macro
    for k, path in enumerate(_problems(instances)):
        if not is_pddl(path):
            out.instances.append(path)
            continue
        target = directory / "instances" / f"{k:03d}-{Path(path).name}.lp"
        out.instances.append(_write(out, target, problem_asp(source, path), path))
    return out


def _write(out: Bridged, target: Path, text: str, original: str) -> str:
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(text, encoding="utf-8")
    out.names[str(target)] = original
    return str(target)


def _macro_asp(base: PddlSource, path: str) -> str:
    """The macro domain's translation: the base's actions first, in the base's order (the
    checker compares the rest of the program, the one-action-a-step constraint among it, as
    written), then the macros; each macro's sequence as a ``%@macro`` directive."""
    source = load_pddl_domain(path)
    order = {a.name: i for i, a in enumerate(base.domain.actions)}
    rank = {a.name: (order.get(a.name, len(order)), i) for i, a in enumerate(source.domain.actions)}
    actions = tuple(sorted(source.domain.actions, key=lambda a: rank[a.name]))
    source = replace(source, domain=replace(source.domain, actions=actions))
    names = {a.name for a in actions}
    directives = [f"%@{m}" for m in _header_specs(path) if _macro_name(m) in names]
    return domain_asp(source) + "".join(f"{d}\n" for d in directives)


def _header_specs(path: str) -> list[str]:
    """The macros' specs from the ``;`` comments that ``macrogen compose`` writes first (in
    the internal names, which the translation keeps)."""
    return [text for text, _ in header_specs(path)]


def _macro_name(spec: str) -> str:
    m = re.match(r"macro\s+([A-Za-z_][A-Za-z0-9_']*)", spec)
    return m.group(1) if m else ""


def _problems(instances: Sequence[str]) -> list[str]:
    """The instance files: a directory gives its PDDL problem files (a domain among them is
    left out), else its ``*.lp`` and ``*.asp`` files as the checker finds them."""
    from macrogen.check import instance_paths

    out: list[str] = []
    for p in instances:
        path = Path(p)
        if not path.is_dir():
            out.append(p)
            continue
        found = [str(f) for f in sorted(path.rglob("*.pddl")) if _is_problem(f)]
        out.extend(found or instance_paths([p]))
    return out


def _is_problem(path: Path) -> bool:
    return re.search(r"\(\s*problem\s", read_text(str(path), "PDDL file")) is not None


def original_names(report: EquivalenceReport, names: dict[str, str]) -> EquivalenceReport:
    """``report`` with the user's files in place of their translations."""

    def back(path: str) -> str:
        return names.get(path, path)

    def source(text: str) -> str:
        for translated, original in names.items():
            text = text.replace(translated, f"{original} (as ASP)")
        return text

    report.base = tuple(map(back, report.base))
    report.macro = tuple(map(back, report.macro))
    report.macros = tuple(replace(m, source=source(m.source)) for m in report.macros)
    for r in report.instances:
        r.file = back(r.file)
        r.counterexamples = [replace(cx, instance=back(cx.instance)) for cx in r.counterexamples]
    report.counterexamples = [
        replace(cx, instance=back(cx.instance)) for cx in report.counterexamples
    ]
    for s in report.summaries:
        s.source = source(s.source)
    return report
