"""Plan files as the domain plugins read them: macrogen's JSON, or a clingo answer.

In: a path and the domain's actions (name -> number of arguments without the time step).
Out: a :class:`PlanFile`, the steps in the JSON shape of docs/domain.md with the place of each.

Three forms are read:

- JSON: a list of steps ``{"step", "action", "args"[, "expands_to"]}``, or the object that
  ``macrogen plan --json`` prints (its ``plan``);
- clingo's output: the atoms of the last ``Answer: N`` line (``clingo enc.lp inst.lp``, as the
  study kept its solutions);
- facts, ``changeAngle(2,1,1,90,0,0,1,0).`` one or more per line.

In the last two, an atom is a step when its name is one of the domain's actions with one more
argument, the time step, last. Every other atom (fluents, statics, actions of other encodings)
is left aside and named in ``notes``, never silently.
"""

from __future__ import annotations

import json
import os
import re
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import clingo
import clingo.ast

from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import read_text

__all__ = ["PlanFile", "read_plan_file"]

_ANSWER = re.compile(r"^Answer:\s*(\d+)")


@dataclass(frozen=True)
class PlanFile:
    """The steps of a plan file, the place of each (the file alone when unknown), and notes."""

    file: str
    steps: tuple[dict[str, Any], ...]
    places: tuple[SourceLocation, ...]
    notes: tuple[str, ...] = ()


def read_plan_file(path: str | os.PathLike[str], actions: Mapping[str, int]) -> PlanFile:
    """Read a plan file of any of the three forms; :class:`InputError` at the place of what
    cannot be read."""
    file = os.fspath(path)
    text = read_text(file, "plan file")
    if text.lstrip()[:1] in ("[", "{"):
        return _json_plan(file, text)
    lines = text.splitlines()
    answers = [i for i, line in enumerate(lines) if _ANSWER.match(line)]
    if answers:
        last = answers[-1]
        if last + 1 >= len(lines):
            raise InputError("an 'Answer:' line without atoms after it", SourceLocation(file))
        atoms = _answer_atoms(file, last + 2, lines[last + 1])
        number = lines[last].split(":", 1)[1].strip()
        note = f"answer {number} read (the last that clingo printed)"
        return _from_atoms(file, atoms, actions, (note,) if len(answers) > 1 else ())
    if re.search(r"^\s*(UNSATISFIABLE|UNKNOWN)\s*$", text, re.M):
        where = SourceLocation(file)
        raise InputError("clingo's output holds no answer (no 'Answer:' line)", where)
    return _from_atoms(file, _fact_atoms(file, text), actions, ())


def _json_plan(file: str, text: str) -> PlanFile:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        where = SourceLocation(file, err.lineno, err.colno)
        raise InputError(f"not JSON: {err.msg}", where) from None
    if isinstance(data, dict):
        if "plan" not in data:
            raise InputError(
                "a JSON object with no 'plan' (expected macrogen plan --json output)",
                SourceLocation(file),
            )
        if data.get("status", "solved") != "solved":
            message = f"the planner found no plan (status {data['status']})"
            raise InputError(message, SourceLocation(file))
        data = data["plan"]
    if not isinstance(data, list):
        raise InputError("the plan must be a list of steps", SourceLocation(file))
    notes: tuple[str, ...] = ()
    if any(isinstance(s, dict) and s.get("expands_to") is not None for s in data):
        # the simulator knows the simple actions, not the macros: only the expansion is
        # replayed, whatever the macro step is called
        notes = (
            "macro steps are replayed through their expansion (the simple actions); a "
            "macro's name and arguments are not checked against it here",
        )
    return PlanFile(file, tuple(data), tuple(SourceLocation(file) for _ in data), notes)


_Atom = tuple[clingo.Symbol, SourceLocation]


def _answer_atoms(file: str, line: int, text: str) -> list[_Atom]:
    atoms: list[_Atom] = []
    for match in re.finditer(r"\S+", text):
        where = SourceLocation(file, line, match.start() + 1)
        try:
            atoms.append((clingo.parse_term(match.group()), where))
        except RuntimeError:
            raise InputError(f"not an atom: {match.group()}", where) from None
    return atoms


def _fact_atoms(file: str, text: str) -> list[_Atom]:
    statements: list[clingo.ast.AST] = []
    try:
        clingo.ast.parse_string(text, statements.append, logger=lambda _code, _msg: None)
    except RuntimeError:
        raise InputError(
            "neither JSON, nor clingo's output (no 'Answer:' line), nor facts that clingo parses",
            SourceLocation(file),
        ) from None
    atoms: list[_Atom] = []
    for stm in statements:
        begin = stm.location.begin
        where = SourceLocation(file, begin.line, begin.column)
        if stm.ast_type == clingo.ast.ASTType.Program:
            continue
        if (
            stm.ast_type != clingo.ast.ASTType.Rule
            or stm.body
            or stm.head.ast_type != clingo.ast.ASTType.Literal
            or stm.head.atom.ast_type != clingo.ast.ASTType.SymbolicAtom
        ):
            raise InputError(f"a plan file of facts holds facts only, not {stm}", where)
        try:
            atoms.append((clingo.parse_term(str(stm.head.atom)), where))
        except RuntimeError:
            raise InputError(f"not a ground fact: {stm}", where) from None
    return atoms


def _value(sym: clingo.Symbol) -> Any:
    if sym.type == clingo.SymbolType.Number:
        return sym.number
    return str(sym)


def _from_atoms(
    file: str, atoms: list[_Atom], actions: Mapping[str, int], notes: tuple[str, ...]
) -> PlanFile:
    found: list[tuple[int, str, list[Any], SourceLocation]] = []
    aside: Counter[str] = Counter()
    for sym, where in atoms:
        if sym.type != clingo.SymbolType.Function:
            aside[str(sym)] += 1
            continue
        args = sym.arguments
        time = args[-1] if args else None
        if (
            actions.get(sym.name) == len(args) - 1
            and time is not None
            and time.type == clingo.SymbolType.Number
        ):
            found.append((time.number, sym.name, [_value(a) for a in args[:-1]], where))
        else:
            aside[f"{sym.name}/{len(args)}"] += 1
    if aside:
        listed = ", ".join(f"{name} ({n})" for name, n in sorted(aside.items()))
        notes += (f"left aside, not actions of the domain with the time step last: {listed}",)
    if not found and atoms:
        notes += ("no action atoms: the plan is empty",)
    found.sort(key=lambda f: (f[0], f[3]))
    steps = tuple({"step": t, "action": name, "args": args} for t, name, args, _ in found)
    return PlanFile(file, steps, tuple(where for *_, where in found), notes)
