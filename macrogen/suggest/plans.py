"""Plans to mine, read from plan files.

In: paths of plan files (``macrogen plan --json`` output, lists of steps, ``.jsonl``), or
directories of them, and the :class:`~macrogen.model.Domain` whose actions they use. Out:
:class:`~macrogen.suggest.results.PlanTrace` per solved plan, in simple actions (macro steps
replaced by their ``expands_to``), and notes on the plans skipped; a malformed file is refused
with its place.
"""

from __future__ import annotations

import difflib
import json
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import read_text
from macrogen.model import Domain
from macrogen.suggest.results import PlanTrace, SimpleStep

__all__ = ["PLAN_SUFFIXES", "files_under", "location", "read_plans"]

PLAN_SUFFIXES = (".json", ".jsonl")


def _natural(text: str) -> list[tuple[int, int | str]]:
    return [(0, int(tok)) if tok.isdigit() else (1, tok) for tok in re.split(r"(\d+)", text) if tok]


def files_under(paths: Sequence[str | Path], suffixes: tuple[str, ...], what: str) -> list[Path]:
    """Each path a file, or a directory searched for files with ``suffixes`` (in natural
    order: ``instance_2`` before ``instance_10``); refused when a directory holds none."""
    out: list[Path] = []
    for p in paths:
        path = Path(p)
        if path.is_dir():
            found = [f for f in path.rglob("*") if f.suffix in suffixes and f.is_file()]
            if not found:
                kinds = ", ".join(f"*{s}" for s in suffixes)
                raise InputError(f"no {what} files ({kinds}) in this directory", location(path))
            out.extend(sorted(found, key=lambda f: _natural(str(f.relative_to(path)))))
        elif path.is_file():
            out.append(path)
        else:
            raise InputError("no such file or directory", location(path))
    return out


def location(p: Path | str, line: int = 0, column: int = 0) -> SourceLocation:
    return SourceLocation(str(p), line, column)


def read_plans(paths: Sequence[str | Path], domain: Domain) -> tuple[list[PlanTrace], list[str]]:
    """The plans of plan files (or directories of them), and notes on what was skipped.

    A file holds ``macrogen plan --json`` output (an object with ``plan``; one that is not
    ``solved`` is skipped), or a plan as a list of steps ``{"step", "action", "args"}``, or a
    list of either; a ``.jsonl`` file holds one per line. Macro steps are replaced by their
    ``expands_to``. Every action must be one of ``domain``'s, with its arity.
    """
    plans: list[PlanTrace] = []
    notes: list[str] = []
    for path in files_under(paths, PLAN_SUFFIXES, "plan"):
        text = read_text(path, "plan file")
        docs: list[tuple[str, int, Any]] = []
        if path.suffix == ".jsonl":
            for n, row in enumerate(text.splitlines(), start=1):
                if row.strip():
                    docs.append((f"{path}:{n}", n, _json(row, path, n)))
        else:
            docs.append((str(path), 0, _json(text, path, 0)))
        for source, line, data in docs:
            where = location(path, line)
            for name, items in _plan_documents(data, source, where, notes):
                plans.append(PlanTrace(name, _read_steps(items, domain, where)))
    return plans, notes


def _json(text: str, path: Path, line: int) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        where = location(path, line or err.lineno, err.colno)
        raise InputError(f"not JSON: {err.msg}", where) from None


def _plan_documents(
    data: Any, source: str, where: SourceLocation, notes: list[str]
) -> list[tuple[str, list[Any]]]:
    """The plans of one JSON document, as (name, list of steps)."""
    if (
        isinstance(data, list)
        and data
        and all(isinstance(x, list) or (isinstance(x, dict) and "plan" in x) for x in data)
    ):
        out: list[tuple[str, list[Any]]] = []
        for i, item in enumerate(data):
            out.extend(_one_plan(item, f"{source}[{i}]", where, notes))
        return out
    return _one_plan(data, source, where, notes)


def _one_plan(
    item: Any, name: str, where: SourceLocation, notes: list[str]
) -> list[tuple[str, list[Any]]]:
    """One plan object or list of steps: itself, or nothing when it was not solved."""
    if isinstance(item, dict) and "plan" in item:
        status = item.get("status", "solved")
        if status != "solved":
            notes.append(f"{name}: skipped, its status is {status}")
            return []
        if not isinstance(item["plan"], list):
            raise InputError(f"{name}: 'plan' is not a list of steps", where)
        return [(name, item["plan"])]
    if isinstance(item, list) and all(isinstance(x, dict) and "plan" not in x for x in item):
        return [(name, item)]
    raise InputError(
        'expected a plan: a list of steps {"step", "action", "args"}, or an object '
        'with "plan" (macrogen plan --json)',
        where,
    )


def _read_steps(items: list[Any], domain: Domain, where: SourceLocation) -> tuple[SimpleStep, ...]:
    rows: list[tuple[int, int, list[SimpleStep]]] = []
    for i, item in enumerate(items, start=1):
        if not isinstance(item, dict) or not isinstance(item.get("action"), str):
            raise InputError(f'step {i}: expected {{"action": NAME, "args": [...]}}', where)
        when = item.get("step", i - 1)
        if not isinstance(when, int) or isinstance(when, bool):
            raise InputError(f"step {i}: 'step' is not an integer", where)
        expands = item.get("expands_to")
        if expands is None:
            simple = [_simple(item, domain, where, f"step {i}")]
        else:
            if not isinstance(expands, list) or not expands:
                raise InputError(f"step {i}: 'expands_to' is not a list of steps", where)
            simple = [
                _simple(x, domain, where, f"step {i} ({item['action']}), part {j}")
                for j, x in enumerate(expands, start=1)
            ]
        rows.append((when, i, simple))
    rows.sort(key=lambda r: (r[0], r[1]))
    return tuple(s for _, _, simple in rows for s in simple)


def _simple(item: Any, domain: Domain, where: SourceLocation, label: str) -> SimpleStep:
    if not isinstance(item, dict) or not isinstance(item.get("action"), str):
        raise InputError(f'{label}: expected {{"action": NAME, "args": [...]}}', where)
    name = item["action"]
    args = item.get("args", [])
    if not isinstance(args, list) or not all(
        isinstance(a, int | str) and not isinstance(a, bool) for a in args
    ):
        raise InputError(f"{label}: 'args' is not a list of numbers and strings", where)
    action = domain.action(name)
    if action is None:
        known = [a.name for a in domain.actions]
        close = difflib.get_close_matches(name, known, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else f" (its actions: {', '.join(known)})"
        raise InputError(f"{label}: unknown action '{name}'{hint}", where)
    if len(args) != action.arity:
        raise InputError(
            f"{label}: {name} takes {action.arity} argument{'s' if action.arity != 1 else ''} "
            f"({','.join(action.params)}), not {len(args)}",
            where,
        )
    return name, tuple(args)
