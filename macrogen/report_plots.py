"""Two configurations side by side: per-instance times (a scatter plot) and plan lengths.

In: the rows that count of a results store (:func:`macrogen.report.select_records`) and the
names ``A`` and ``B`` of two encodings (configurations). Out: one :class:`Pair` per instance
that both ran, a table of them with the plan-length ratios (markdown, csv or json) and a
scatter plot: the time of A (x) against the time of B (y) on log axes, the diagonal, and the
runs that did not solve (time out, no plan, memory out, error) on the border beyond the
timeout, so that none is hidden.

>>> pair = Pair("4_4/i.lp", 1.0, 4.0, True, True, 10, 5, 10, 12)
>>> (pair.length_ratio, pair.expanded_ratio)
(0.5, 1.2)
"""

from __future__ import annotations

import json
import statistics
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

from macrogen.bench.store import Record
from macrogen.errors import InputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["Pair", "pairs", "render_pairs", "scatter_figure"]


@dataclass(frozen=True)
class Pair:
    """One instance under A and under B: wall times, solved or not, plan lengths (steps of
    each encoding, and simple actions once macro steps are expanded; None when unsolved)."""

    instance: str
    time_a: float
    time_b: float
    solved_a: bool
    solved_b: bool
    length_a: int | None
    length_b: int | None
    expanded_a: int | None
    expanded_b: int | None

    @property
    def length_ratio(self) -> float | None:
        """B's plan length over A's, in steps of each encoding (None unless both solved)."""
        return _ratio(self.length_b, self.length_a)

    @property
    def expanded_ratio(self) -> float | None:
        """The same in simple actions."""
        return _ratio(self.expanded_b, self.expanded_a)


def _ratio(top: int | None, bottom: int | None) -> float | None:
    if top is None or bottom is None or bottom == 0:
        return None
    return top / bottom


def _expanded(record: Record) -> int | None:
    if not record.solved or record.plan is None:
        return None
    steps = json.loads(record.plan)
    return sum(len(s["expands_to"]) if "expands_to" in s else 1 for s in steps)


def pairs(records: Iterable[Record], a: str, b: str) -> tuple[list[Pair], list[str]]:
    """The instances run by both A and B, and notes on those run by one only."""
    runs: dict[str, dict[str, Record]] = {a: {}, b: {}}
    for r in records:
        if r.encoding in runs:
            runs[r.encoding][r.instance] = r
    for name in (a, b):
        if not runs[name]:
            raise InputError(f"no results for encoding {name} in the store")
    both = sorted(set(runs[a]) & set(runs[b]))
    notes = [
        f"{len(set(runs[x]) - set(runs[y]))} instances run by {x} only, left out"
        for x, y in ((a, b), (b, a))
        if set(runs[x]) - set(runs[y])
    ]
    out = []
    for name in both:
        ra, rb = runs[a][name], runs[b][name]
        out.append(
            Pair(
                name,
                ra.wall_s,
                rb.wall_s,
                ra.solved,
                rb.solved,
                ra.length if ra.solved else None,
                rb.length if rb.solved else None,
                _expanded(ra),
                _expanded(rb),
            )
        )
    return out, notes


def _summary(values: Sequence[float]) -> str:
    if not values:
        return "none solved by both"
    geo = statistics.geometric_mean(values) if all(v > 0 for v in values) else float("nan")
    return (
        f"{len(values)} instances: median {statistics.median(values):.3f}, geometric mean "
        f"{geo:.3f}, min {min(values):.3f}, max {max(values):.3f}"
    )


def render_pairs(found: Sequence[Pair], a: str, b: str, fmt: str) -> str:
    """The pairs as a table (markdown or csv) or a json list, with the ratios B / A."""
    if fmt == "json":
        data = [
            asdict(p) | {"length_ratio": p.length_ratio, "expanded_ratio": p.expanded_ratio}
            for p in found
        ]
        return json.dumps(data, indent=2) + "\n"
    if fmt not in ("markdown", "csv"):
        raise InputError(f"--scatter writes markdown, csv or json, not {fmt}")
    head = ["instance", f"{a} s", f"{b} s", f"{a} steps", f"{b} steps", "steps B/A", "actions B/A"]
    rows = [head] + [
        [
            p.instance,
            f"{p.time_a:.3f}" + ("" if p.solved_a else " (unsolved)"),
            f"{p.time_b:.3f}" + ("" if p.solved_b else " (unsolved)"),
            _text(p.length_a),
            _text(p.length_b),
            _text(p.length_ratio),
            _text(p.expanded_ratio),
        ]
        for p in found
    ]
    if fmt == "csv":
        return "".join(",".join(row) + "\n" for row in rows)
    lines = [f"## {a} (A) against {b} (B)", ""]
    lines.append("| " + " | ".join(rows[0]) + " |")
    lines.append("|---|" + "---:|" * (len(head) - 1))
    lines += ["| " + " | ".join(row) + " |" for row in rows[1:]]
    steps = [r for r in (p.length_ratio for p in found) if r is not None]
    actions = [r for r in (p.expanded_ratio for p in found) if r is not None]
    lines += ["", f"Plan length B / A in steps: {_summary(steps)}."]
    lines += [f"Plan length B / A in simple actions: {_summary(actions)}.", ""]
    return "\n".join(lines)


def _text(value: float | int | None) -> str:
    if value is None:
        return "–"
    return f"{value:.3f}" if isinstance(value, float) else str(value)


def scatter_figure(found: Sequence[Pair], a: str, b: str, timeouts: Sequence[float]) -> Figure:
    """Time of A (x) against B (y), log axes; unsolved runs on the border beyond the timeout."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise InputError("the plot needs matplotlib: pip install 'macrogen[plot]'") from None
    if not found:
        raise InputError(f"no instance was run by both {a} and {b}")
    limit = max([*timeouts, *(p.time_a for p in found), *(p.time_b for p in found)])
    border = limit * 2.0
    low = min([p.time_a for p in found] + [p.time_b for p in found] + [limit]) / 2
    low = max(low, 1e-3)
    figure = Figure(figsize=(5.2, 5.0), layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    xs = [p.time_a if p.solved_a else border for p in found]
    ys = [p.time_b if p.solved_b else border for p in found]
    both = [p.solved_a and p.solved_b for p in found]
    kinds = ((True, "o", "solved by both"), (False, "x", "not solved by one or both"))
    for flag, marker, label in kinds:
        chosen = [(x, y) for x, y, f in zip(xs, ys, both, strict=True) if f == flag]
        if chosen:
            cx, cy = [x for x, _ in chosen], [y for _, y in chosen]
            axes.scatter(cx, cy, marker=marker, s=18, label=label)
    axes.plot([low, border], [low, border], color="0.6", linewidth=0.8)  # the diagonal
    for t in timeouts:
        axes.axvline(t, color="0.8", linestyle="--", linewidth=0.8)
        axes.axhline(t, color="0.8", linestyle="--", linewidth=0.8)
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlim(low, border * 1.4)
    axes.set_ylim(low, border * 1.4)
    axes.set_aspect("equal")
    axes.set_xlabel(f"{a}: time (s)")
    axes.set_ylabel(f"{b}: time (s)")
    axes.set_title(f"{b} against {a}, per instance (unsolved: on the border)", fontsize=9)
    axes.legend(fontsize="small", loc="upper left")
    axes.grid(True, which="major", alpha=0.3)
    return figure


def report_hook(records: Sequence[Record], names: str, fmt: str) -> tuple[str, Any, list[str]]:
    """For ``macrogen report --scatter A,B``: the table's text, the figure maker, notes."""
    parts = [n.strip() for n in names.split(",")]
    if len(parts) != 2 or not all(parts) or parts[0] == parts[1]:
        raise InputError(f"--scatter takes two encodings A,B, not '{names}'")
    a, b = parts
    found, notes = pairs(records, a, b)
    timeouts = sorted({r.timeout_s for r in records if r.encoding in (a, b)})
    return render_pairs(found, a, b, fmt), lambda: scatter_figure(found, a, b, timeouts), notes
