"""Plans to mine, found by solving instances with the planner.

In: encoding files, instance files (or directories of ``*.lp`` / ``*.asp``) and the planner's
options. Out: :class:`~macrogen.suggest.results.PlanTrace` per solved instance, notes on the
others, and (with ``save_dir``) each plan kept as a ``macrogen plan --json`` file for
``--plans`` later.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from macrogen.errors import InputError
from macrogen.fileio import write_atomic
from macrogen.plan import LowerBound, plan
from macrogen.suggest.plans import files_under, location
from macrogen.suggest.results import PlanTrace

__all__ = ["INSTANCE_SUFFIXES", "instance_files", "solve_plans"]

INSTANCE_SUFFIXES = (".lp", ".asp")


def instance_files(paths: Sequence[str | Path]) -> list[Path]:
    """Instance files: each path a file, or a directory searched for ``*.lp`` and ``*.asp``."""
    return files_under(paths, INSTANCE_SUFFIXES, "instance")


def solve_plans(
    encoding_files: Sequence[str],
    instances: Sequence[str | Path],
    *,
    timeout: float | None = 60.0,
    start_horizon: int | str = "auto",
    mode: str = "incremental",
    save_dir: str | Path | None = None,
    on_result: Callable[[str, str], None] | None = None,
    lower_bound: LowerBound | None = None,
    knowledge: bool = True,
) -> tuple[list[PlanTrace], list[str]]:
    """Plan every instance with the encoding (its files read as one program); the solved plans
    and notes on the others. ``save_dir`` keeps each plan as ``macrogen plan --json`` output
    (with the instance and encoding added), named like the instance, for ``--plans`` later.
    ``knowledge``: as ``macrogen plan`` does by default, load the knowledge files of a shipped
    model beside an encoding that is one (none when other files come with it)."""
    plans: list[PlanTrace] = []
    notes: list[str] = []
    roots = [Path(p) for p in instances]
    for inst in instance_files(instances):
        result = plan(
            list(encoding_files),
            [str(inst)],
            mode=mode,
            timeout=timeout,
            start_horizon=start_horizon,
            lower_bound=lower_bound,
            knowledge=knowledge,
        )
        if on_result is not None:
            on_result(str(inst), result.status)
        if not result.solved:
            why = "no plan up to the bound" if result.status == "no_plan" else "time out"
            notes.append(f"{inst}: not solved ({why})")
            continue
        plans.append(PlanTrace(str(inst), tuple(result.expanded)))
        if save_dir is not None:
            out = Path(save_dir) / _relative(inst, roots).with_suffix(".json")
            data = {"instance": str(inst), "encoding": list(encoding_files), **result.to_json()}
            _save(out, data)
    return plans, notes


def _save(out: Path, data: dict[str, Any]) -> None:
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(
            f"cannot create the directory: {exc.strerror}", location(out.parent)
        ) from None
    write_atomic(out, _plan_json(data))


def _plan_json(data: dict[str, Any]) -> str:
    """A plan object as JSON with one step per line."""
    lines = []
    for key, value in data.items():
        if key == "plan":
            steps = ",\n".join(f"  {json.dumps(step)}" for step in value)
            lines.append(f' "plan": [\n{steps}\n ]' if value else ' "plan": []')
        else:
            lines.append(f" {json.dumps(key)}: {json.dumps(value)}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


def _relative(inst: Path, roots: list[Path]) -> Path:
    for root in roots:
        if root.is_dir() and inst.is_relative_to(root):
            return inst.relative_to(root)
    return Path(inst.name)
