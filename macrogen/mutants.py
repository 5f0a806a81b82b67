"""Mutants of a macro encoding, made by code, to show that :func:`macrogen.check.check` catches
what it is for.

>>> ms = mutants("encodings/generated/maes.lp")                     # doctest: +SKIP
>>> sorted({m.operator for m in ms})                                # doctest: +SKIP
['drop-add', 'drop-constraint', 'drop-del', 'drop-pre', 'swap-args']
>>> result = sweep("saes.lp", "maes.lp", ["inst.lp"], perturb=30)   # doctest: +SKIP
>>> result.kill_rate                                                # doctest: +SKIP
1.0

The mutants work on the encoding's structure (the parser's roles of its statements), one
mutant per (operator, site), each changing one statement of one macro:

- ``drop-pre``: drop one condition of the macro's choice rule (a fluent precondition, a
  static condition or a comparison; the time guard stays);
- ``drop-del``: drop one delete: a ``not m(..)`` exception of a frame rule, a rule deriving
  a delete auxiliary from the macro (``turned(L,T) :- m(..)``, read by a frame rule), or a
  strong-negation rule ``-f(..,T+1) :- m(..)``;
- ``drop-add``: drop one effect rule of the macro (conditional effects included);
- ``swap-args``: swap two different arguments of the head of one effect rule;
- ``drop-constraint``: drop one integrity constraint of the macro, or one rule through which
  a constraint counts the macro (``action(T, m(..)) :- m(..)`` for one action per step).

A mutant that clingo cannot ground (a variable left unsafe by a dropped condition) is
*stillborn* and left out of the kill rate.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from macrogen.asp import parse_sources
from macrogen.check import EquivalenceReport, check
from macrogen.errors import InputError, MacrogenError, SourceLocation
from macrogen.fileio import read_text
from macrogen.model import NOT, Atom, Cmp, Lit, Rule, Statement, Sym, Var
from macrogen.parse import read_domain_text
from macrogen.processes import worker_pool
from macrogen.spec import macro_directives
from macrogen.timing import body_atoms

__all__ = ["OPERATORS", "Mutant", "MutantResult", "SweepResult", "mutants", "sweep"]

OPERATORS = ("drop-pre", "drop-del", "drop-add", "swap-args", "drop-constraint")


@dataclass(frozen=True)
class Mutant:
    """One mutant: which operator, on which macro, where, and the whole mutated text."""

    index: int
    operator: str
    macro: str
    site: str
    location: SourceLocation
    text: str


@dataclass(frozen=True)
class MutantResult:
    """``status``: ``killed`` (the check found a difference), ``survived``, ``stillborn``
    (the mutant is not a valid encoding) or ``timeout``; ``killed_by`` names the check, the
    macro and the state of the first difference."""

    mutant: Mutant
    status: str
    killed_by: str = ""
    seconds: float = 0.0

    def to_json(self) -> dict[str, Any]:
        m = self.mutant
        return {
            "index": m.index,
            "operator": m.operator,
            "macro": m.macro,
            "site": m.site,
            "line": m.location.line,
            "status": self.status,
            "killed_by": self.killed_by,
            "seconds": round(self.seconds, 3),
        }


@dataclass(frozen=True)
class SweepResult:
    original: EquivalenceReport
    results: tuple[MutantResult, ...]

    @property
    def valid(self) -> list[MutantResult]:
        return [r for r in self.results if r.status != "stillborn"]

    @property
    def killed(self) -> list[MutantResult]:
        return [r for r in self.results if r.status == "killed"]

    @property
    def kill_rate(self) -> float:
        valid = self.valid
        return len(self.killed) / len(valid) if valid else 1.0

    def by_operator(self) -> dict[str, tuple[int, int, int]]:
        """operator -> (killed, valid, stillborn)."""
        out: dict[str, tuple[int, int, int]] = {}
        for op in OPERATORS:
            rs = [r for r in self.results if r.mutant.operator == op]
            if not rs:
                continue
            killed = sum(r.status == "killed" for r in rs)
            stillborn = sum(r.status == "stillborn" for r in rs)
            out[op] = (killed, len(rs) - stillborn, stillborn)
        return out

    @property
    def exit_status(self) -> int:
        """0: the original passed and every valid mutant was killed; 1: the original failed
        or a mutant survived; 3: a run timed out before anything failed."""
        if self.original.exit_status == 1:
            return 1
        if any(r.status == "survived" for r in self.results):
            return 1
        if self.original.exit_status == 3 or any(r.status == "timeout" for r in self.results):
            return 3
        return 0

    def to_json(self) -> dict[str, Any]:
        return {
            "original": {
                "status": self.original.status,
                "exit_status": self.original.exit_status,
            },
            "mutants": [r.to_json() for r in self.results],
            "by_operator": {
                op: {"killed": k, "valid": v, "stillborn": s}
                for op, (k, v, s) in self.by_operator().items()
            },
            "killed": len(self.killed),
            "valid": len(self.valid),
            "kill_rate": round(self.kill_rate, 4),
            "exit_status": self.exit_status,
        }


# ---------------------------------------------------------------------------------------------
# making mutants


def mutants(path: str, macros: Sequence[str] | None = None) -> list[Mutant]:
    """Every mutant of the macro encoding at ``path``. ``macros`` names the macro actions
    (default: those of its ``%@macro`` directives)."""
    text = read_text(path, "macro encoding")
    names = list(macros) if macros is not None else _directive_macros(text, path)
    if not names:
        raise InputError(
            "no macros to mutate: the encoding has no %@macro directive", SourceLocation(path)
        )
    domain = read_domain_text(text, path)
    statements = list(domain.statements)
    frame_preds = _preds_read_by(statements, {"frame"})
    constraint_preds = _preds_read_by(statements, {"constraint", "concurrency", "aux"})
    edits: list[tuple[str, str, Statement, str | None, str]] = []
    for s in statements:
        rule = s.rule
        if rule is None:
            continue
        owner = next((m for m in names if m in s.actions), None)
        if s.role == "frame":
            for i, b in enumerate(rule.body):
                if isinstance(b, Lit) and b.sign == NOT and b.atom.pred in names:
                    new = Rule(rule.head, rule.body[:i] + rule.body[i + 1 :], rule.location)
                    edits.append(
                        (
                            "drop-del",
                            b.atom.pred,
                            s,
                            str(new),
                            f"drop '{b}' from the frame of {s.fluent}",
                        )
                    )
            continue
        if owner is None:
            continue
        if s.role == "action":
            for i, b in enumerate(rule.body):
                if _is_guard(b, domain.time_pred, domain.horizon):
                    continue
                new = Rule(rule.head, rule.body[:i] + rule.body[i + 1 :], rule.location)
                edits.append(("drop-pre", owner, s, str(new), f"drop '{b}' from its choice rule"))
        elif s.role == "effect":
            edits.append(("drop-add", owner, s, None, f"drop the effect '{_brief(rule)}'"))
            head = rule.head
            if isinstance(head, Atom):
                args = head.args[:-1]
                for i in range(len(args)):
                    for j in range(i + 1, len(args)):
                        if args[i] == args[j]:
                            continue
                        swapped = list(head.args)
                        swapped[i], swapped[j] = swapped[j], swapped[i]
                        new = Rule(head.with_args(swapped), rule.body, rule.location)
                        edits.append(
                            (
                                "swap-args",
                                owner,
                                s,
                                str(new),
                                f"swap {args[i]} and {args[j]} in the effect '{_brief(rule)}'",
                            )
                        )
        elif s.role == "delete":
            edits.append(("drop-del", owner, s, None, f"drop the delete '{_brief(rule)}'"))
        elif s.role == "registry" and isinstance(rule.head, Atom):
            pred = rule.head.pred
            if pred in frame_preds:
                edits.append(
                    ("drop-del", owner, s, None, f"drop the delete auxiliary '{_brief(rule)}'")
                )
            elif pred in constraint_preds:
                edits.append(
                    ("drop-constraint", owner, s, None, f"drop the registration '{_brief(rule)}'")
                )
        elif s.role == "local":
            edits.append(
                ("drop-constraint", owner, s, None, f"drop the constraint '{_brief(rule)}'")
            )
    out: list[Mutant] = []
    for k, (op, macro, s, new, site) in enumerate(edits, start=1):
        start = _offset(text, s)
        replacement = new if new is not None else f"% (mutant: dropped) {_one_line(s.text)}"
        mutated = text[:start] + replacement + text[start + len(s.text) :]
        out.append(Mutant(k, op, macro, site, s.location, mutated))
    return out


def _directive_macros(text: str, path: str) -> list[str]:
    return list(macro_directives(parse_sources([(path, text)])))


def _preds_read_by(statements: Sequence[Statement], roles: set[str]) -> set[str]:
    out: set[str] = set()
    for s in statements:
        if s.role in roles and s.rule is not None:
            for b in s.rule.body:
                for atom, _ in body_atoms(b):
                    out.add(atom.pred)
    return out


def _is_guard(b: object, time_pred: str | None, horizon: str | None) -> bool:
    """``time(T)`` or ``T < timemax``: the time scaffold of a choice rule stays."""
    if isinstance(b, Lit) and b.sign != NOT and time_pred is not None:
        return b.atom.pred == time_pred and len(b.atom.args) == 1
    if isinstance(b, Cmp) and horizon is not None:
        return isinstance(b.left, Var) and isinstance(b.right, Sym) and b.right.name == horizon
    return False


def _brief(rule: Rule) -> str:
    return _one_line(str(rule))


def _one_line(text: str) -> str:
    return " ".join(text.split())


def _offset(text: str, s: Statement) -> int:
    lines = text.split("\n")
    start = sum(len(ln) + 1 for ln in lines[: s.location.line - 1]) + s.location.column - 1
    if text[start : start + len(s.text)] == s.text:
        return start
    found = text.find(s.text)
    if found < 0:
        raise InputError("cannot find a statement in its file", s.location)
    return found


# ---------------------------------------------------------------------------------------------
# the sweep


def _run_mutant(
    base: tuple[str, ...],
    mutant: Mutant,
    directory: str,
    instances: tuple[str, ...],
    spec: str | None,
    kwargs: dict[str, Any],
) -> MutantResult:
    import time

    t0 = time.monotonic()
    path = os.path.join(directory, f"mutant_{mutant.index:03d}.lp")
    Path(path).write_text(mutant.text, encoding="utf-8")
    try:
        report = check(base, path, instances, spec=spec, fail_fast=True, **kwargs)
    except MacrogenError as err:
        return MutantResult(mutant, "stillborn", str(err), time.monotonic() - t0)
    seconds = time.monotonic() - t0
    if report.status == "different":
        cx = report.counterexamples[0] if report.counterexamples else None
        by = "a difference" if cx is None else _killed_by(cx)
        return MutantResult(mutant, "killed", by, seconds)
    if report.status == "timeout":
        return MutantResult(mutant, "timeout", "", seconds)
    return MutantResult(mutant, "survived", "", seconds)


def _killed_by(cx: Any) -> str:
    args = ",".join(str(a) for a in cx.args)
    where = f"{cx.macro}({args})" if args else cx.macro
    name = Path(cx.instance).name
    if cx.kind == "plan":
        return f"plan level on {name}: {cx.parted}"
    return f"{cx.kind} {where} on {name}, {cx.origin}"


def sweep(
    base: str | Sequence[str],
    macro: str,
    instances: Sequence[str],
    *,
    spec: str | None = None,
    macros: Sequence[str] | None = None,
    operators: Sequence[str] = OPERATORS,
    jobs: int = 1,
    progress: Callable[[MutantResult], None] | None = None,
    **check_options: Any,
) -> SweepResult:
    """Check the unmutated encoding, then every mutant (each stops at its first difference).

    ``check_options`` go to :func:`macrogen.check.check` (depth, perturb, ...)."""
    base_files = (base,) if isinstance(base, str) else tuple(base)
    for op in operators:
        if op not in OPERATORS:
            raise InputError(f"unknown mutation operator '{op}' ({', '.join(OPERATORS)})")
    original = check(base_files, macro, list(instances), spec=spec, **check_options)
    chosen = [m for m in mutants(macro, macros) if m.operator in operators]
    options = dict(check_options)
    options.pop("jobs", None)
    results: list[MutantResult] = []
    with tempfile.TemporaryDirectory(prefix="macrogen-mutants-") as directory:
        args = (directory, tuple(instances), spec, options)
        if jobs <= 1:
            for m in chosen:
                r = _run_mutant(base_files, m, *args)
                results.append(r)
                if progress is not None:
                    progress(r)
        else:
            # workers that die with this process and are killed, not awaited, on an interrupt
            with worker_pool(jobs) as pool:
                futures = [pool.submit(_run_mutant, base_files, m, *args) for m in chosen]
                for fut in futures:
                    r = fut.result()
                    results.append(r)
                    if progress is not None:
                        progress(r)
    return SweepResult(original, tuple(results))
