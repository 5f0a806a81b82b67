"""The suggestions as output: a macro specification with a comment per suggestion, or JSON.

In: a :class:`~macrogen.suggest.results.Suggestions`. Out: :func:`render_spec`, the text of
a spec file that ``macrogen compose`` reads (a header saying how the suggestions were found
and scored, then each macro after a comment saying why); :func:`to_json`, the suggestions
best first as JSON values.
"""

from __future__ import annotations

from typing import Any

from macrogen.suggest.results import Suggestions

__all__ = ["render_spec", "to_json"]


def _wrapped(spec: str, width: int = 100) -> str:
    if len(spec) <= width:
        return spec
    head, _, body = spec.partition(" = ")
    steps = body.split(" ; ")
    lines = [f"{head} ="]
    for i, s in enumerate(steps):
        lines.append(f"    {s}{' ;' if i < len(steps) - 1 else ''}")
    return "\n".join(lines)


def _source(result: Suggestions) -> list[str]:
    """Where the candidates came from and how they are scored."""
    if result.mode in ("plans", "evaluate"):
        what = "on top of the suggestions above" if result.rank == "together" else "alone"
        spans = f"windows of 2 to {result.max_length} steps"
        if result.iterated:
            spans += f" and of up to {result.max_length} runs of one action each"
        return [
            f"% from {result.plans} plan{'s' if result.plans != 1 else ''} ({result.steps} "
            f"steps): {spans}, counted with their argument sharing",
            f"% score = 100 * steps saved ({what}) / all steps / log2(2 + ground / simple ground)",
        ]
    return [
        f"% from the dependency graph: chains of 2 to {result.max_length} steps connected "
        "by causal links, bindings inferred",
        "% score = preconditions achieved within / log2(2 + ground / simple ground)",
    ]


def _ground(result: Suggestions) -> str:
    if result.ground_on is not None and result.base_ground is not None:
        return (
            f"% ground: parameter tuples meeting the static conditions on {result.ground_on} "
            f"(the simple actions: {result.base_ground})"
        )
    if result.ground_on is not None:
        return (
            f"% ground size not estimated on {result.ground_on}: a simple action has a "
            "parameter that no static atom bounds"
        )
    return "% ground size not estimated (no instance to ground on: --ground-on)"


def _counts(result: Suggestions) -> list[str]:
    if result.mode == "evaluate":
        lines = [f"% {len(result.suggestions)} of {result.candidates} macros scored"]
    else:
        lines = [
            f"% {len(result.suggestions)} suggested of {result.candidates} candidates "
            f"({len(result.dropped)} dropped)"
        ]
    if result.rewritten is not None and result.steps:
        n = len(result.suggestions)
        lines.append(
            f"% with {'these' if n != 1 else 'this'} {n} macro{'s' if n != 1 else ''} the plans "
            f"take {result.rewritten} steps instead of {result.steps} "
            f"({100 * result.rewritten / result.steps:.1f}%)"
        )
    return lines


def render_spec(result: Suggestions) -> str:
    """The suggestions as a spec file: a comment per suggestion saying why, then its macro."""
    if result.mode == "evaluate":
        lines = [f"% Macros scored by `macrogen suggest --evaluate` for {result.encoding}"]
    else:
        lines = [f"% Macros suggested by `macrogen suggest` for {result.encoding}"]
    lines += [*_source(result), _ground(result), *_counts(result)]
    for i, s in enumerate(result.suggestions, start=1):
        lines.append("")
        lines.append(f"% {i}. score {s.score:g}: {s.why}")
        lines.extend(_wrapped(s.spec).splitlines())
    return "\n".join(lines) + "\n"


def to_json(result: Suggestions) -> list[dict[str, Any]]:
    """The suggestions, best first, as JSON values."""
    return [s.to_json() for s in result.suggestions]
