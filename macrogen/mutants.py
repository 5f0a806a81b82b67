"""Mutants of a macro encoding, made by code, to show that :func:`macrogen.check.check` catches
what it is for.

>>> ms = mutants("encodings/generated/maes.lp")                     # doctest: +SKIP
>>> sorted({m.operator for m in ms})                                # doctest: +SKIP
['drop-add', 'drop-constraint', 'drop-del', 'drop-pre', 'swap-args']
>>> result = sweep("saes.lp", "maes.lp", ["inst.lp"], perturb=30)   # doctest: +SKIP
>>> result.kill_rate, len(result.proved)                            # doctest: +SKIP
(1.0, 4)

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
*stillborn* and left out of the kill rate. A mutant is *killed* by the symbolic check (its
rule is not proved to be the composition of its sequence) or by the instances (a state or a
plan shows a difference, reachable or not); one that the symbolic check proves is
*equivalent* (it differs in a literal that changes nothing, such as the delete of an atom
that the macro needs false) and is left out of the kill rate too.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from macrogen.asp import parse_sources
from macrogen.check import Counterexample, EquivalenceReport, PlanCounterexample, check
from macrogen.errors import InputError, MacrogenError, SourceLocation
from macrogen.fileio import read_text
from macrogen.model import NOT, Atom, Cmp, Domain, Lit, Rule, Statement, Sym, Var
from macrogen.parse import read_domain_text
from macrogen.processes import worker_pool
from macrogen.spec import macro_directives
from macrogen.timing import body_atoms

__all__ = [
    "OPERATORS",
    "Mutant",
    "MutantResult",
    "OperatorCounts",
    "SweepResult",
    "mutants",
    "sweep",
]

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
    """``status``: ``killed`` (the symbolic check does not prove it, or the instances show a
    difference), ``proved`` (the symbolic check proves it equivalent: no check can kill
    it), ``survived`` (neither), ``stillborn`` (the mutant is not a valid encoding) or
    ``timeout``. ``symbolic`` is the symbolic check's status and ``by_symbolic`` its first
    difference; ``by_instances`` says whether the instances showed a difference, and
    ``killed_by`` names the check, the macro and the state of the first."""

    mutant: Mutant
    status: str
    killed_by: str = ""
    seconds: float = 0.0
    symbolic: str = ""
    by_symbolic: str = ""
    by_instances: bool = False

    def to_json(self) -> dict[str, Any]:
        m = self.mutant
        return {
            "index": m.index,
            "operator": m.operator,
            "macro": m.macro,
            "site": m.site,
            "line": m.location.line,
            "status": self.status,
            "symbolic": self.symbolic,
            "by_symbolic": self.by_symbolic,
            "by_instances": self.by_instances,
            "killed_by": self.killed_by,
            "seconds": round(self.seconds, 3),
        }


@dataclass(frozen=True)
class OperatorCounts:
    """The mutants of one operator: ``valid`` (not stillborn), killed by the symbolic check,
    by the instances, by either (``killed``), proved equivalent, surviving."""

    valid: int
    stillborn: int
    symbolic: int
    instances: int
    killed: int
    proved: int
    survived: int

    def to_json(self) -> dict[str, int]:
        return dict(self.__dict__)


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
    def proved(self) -> list[MutantResult]:
        """The mutants that the symbolic check proves equivalent to their macro's sequence."""
        return [r for r in self.results if r.status == "proved"]

    @property
    def kill_rate(self) -> float:
        """Killed mutants among the valid ones that are not proved equivalent."""
        killable = len(self.valid) - len(self.proved)
        return len(self.killed) / killable if killable else 1.0

    def by_operator(self) -> dict[str, OperatorCounts]:
        out: dict[str, OperatorCounts] = {}
        for op in OPERATORS:
            rs = [r for r in self.results if r.mutant.operator == op]
            if not rs:
                continue
            stillborn = sum(r.status == "stillborn" for r in rs)
            out[op] = OperatorCounts(
                len(rs) - stillborn,
                stillborn,
                sum(r.symbolic == "not proved" for r in rs),
                sum(r.by_instances for r in rs),
                sum(r.status == "killed" for r in rs),
                sum(r.status == "proved" for r in rs),
                sum(r.status == "survived" for r in rs),
            )
        return out

    @property
    def exit_status(self) -> int:
        """0: the original is not NOT EQUIVALENT and every valid mutant was killed or proved
        equivalent; 1: the original is NOT EQUIVALENT or a mutant survived; 3: a run timed
        out before anything failed."""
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
                "verdict": self.original.verdict.value,
                "status": self.original.status,
                "exit_status": self.original.exit_status,
            },
            "mutants": [r.to_json() for r in self.results],
            "by_operator": {op: c.to_json() for op, c in self.by_operator().items()},
            "killed": len(self.killed),
            "proved": len(self.proved),
            "valid": len(self.valid),
            "kill_rate": round(self.kill_rate, 4),
            "exit_status": self.exit_status,
        }


# ---------------------------------------------------------------------------------------------
# making mutants


Edit = tuple[str, str, Statement, str | None, str]  # operator, macro, statement, new text, site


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
    preds = (
        _preds_read_by(statements, {"frame"}),
        _preds_read_by(statements, {"constraint", "concurrency", "aux"}),
    )
    edits: list[Edit] = []
    for s in statements:
        rule = s.rule
        if rule is None:
            continue
        owner = next((m for m in names if m in s.actions), None)
        if s.role == "frame":
            edits.extend(_frame_edits(s, rule, names))
        elif owner is not None:
            edits.extend(_own_edits(s, rule, owner, domain, preds))
    out: list[Mutant] = []
    for k, (op, macro, s, edited, site) in enumerate(edits, start=1):
        start = _offset(text, s)
        replacement = edited if edited is not None else f"% (mutant: dropped) {_one_line(s.text)}"
        mutated = text[:start] + replacement + text[start + len(s.text) :]
        out.append(Mutant(k, op, macro, site, s.location, mutated))
    return out


def _without(rule: Rule, i: int) -> str:
    return str(Rule(rule.head, rule.body[:i] + rule.body[i + 1 :], rule.location))


def _frame_edits(s: Statement, rule: Rule, names: Sequence[str]) -> list[Edit]:
    """drop-del: each ``not m(..)`` exception of a frame rule that names a macro."""
    return [
        ("drop-del", b.atom.pred, s, _without(rule, i), f"drop '{b}' from the frame of {s.fluent}")
        for i, b in enumerate(rule.body)
        if isinstance(b, Lit) and b.sign == NOT and b.atom.pred in names
    ]


def _own_edits(
    s: Statement, rule: Rule, owner: str, domain: Domain, preds: tuple[set[str], set[str]]
) -> list[Edit]:
    """The edits of a statement of the macro ``owner``, by its role."""
    brief = _brief(rule)
    if s.role == "action":
        return [
            ("drop-pre", owner, s, _without(rule, i), f"drop '{b}' from its choice rule")
            for i, b in enumerate(rule.body)
            if not _is_guard(b, domain.time_pred, domain.horizon)
        ]
    if s.role == "effect":
        return [("drop-add", owner, s, None, f"drop the effect '{brief}'"), *_swaps(s, rule, owner)]
    if s.role == "delete":
        return [("drop-del", owner, s, None, f"drop the delete '{brief}'")]
    if s.role == "registry" and isinstance(rule.head, Atom):
        frame_preds, constraint_preds = preds
        if rule.head.pred in frame_preds:
            return [("drop-del", owner, s, None, f"drop the delete auxiliary '{brief}'")]
        if rule.head.pred in constraint_preds:
            return [("drop-constraint", owner, s, None, f"drop the registration '{brief}'")]
    if s.role == "local":
        return [("drop-constraint", owner, s, None, f"drop the constraint '{brief}'")]
    return []


def _swaps(s: Statement, rule: Rule, owner: str) -> list[Edit]:
    """swap-args: two different arguments (time excluded) of an effect rule's head."""
    head = rule.head
    if not isinstance(head, Atom):
        return []
    out: list[Edit] = []
    args = head.args[:-1]
    for i in range(len(args)):
        for j in range(i + 1, len(args)):
            if args[i] == args[j]:
                continue
            swapped = list(head.args)
            swapped[i], swapped[j] = swapped[j], swapped[i]
            new = Rule(head.with_args(swapped), rule.body, rule.location)
            site = f"swap {args[i]} and {args[j]} in the effect '{_brief(rule)}'"
            out.append(("swap-args", owner, s, str(new), site))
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
    symbolic = report.proof.status.value
    first = report.proof.differences()
    by_symbolic = first[0].text if first else ""
    cx = report.counterexamples[0] if report.counterexamples else None
    by_instances = report.differences > 0
    killed_by = "" if not by_instances else "a difference" if cx is None else _killed_by(cx)
    if by_instances or symbolic == "not proved":
        status = "killed"
    elif symbolic == "proved":
        status = "proved"
    elif report.status == "timeout":
        status = "timeout"
    else:
        status = "survived"
    return MutantResult(mutant, status, killed_by, seconds, symbolic, by_symbolic, by_instances)


def _killed_by(cx: Counterexample) -> str:
    name = Path(cx.instance).name
    if isinstance(cx, PlanCounterexample):
        return f"plan level on {name}: {cx.reason}"
    args = ",".join(str(a) for a in cx.args)
    where = f"{cx.macro}({args})" if args else cx.macro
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
