"""The study's tables (coverage and PAR10) and a cactus plot, from a results store's rows.

A run counts as solved only when its status is ``solved``. Its PAR10 time is its wall-clock
time if solved, else ten times its timeout; a cell's PAR10 is the mean over its runs, its
coverage the percentage of its runs solved. A cell is one encoding on one instance family
(the class of an instance: its directory). Tables have one column per encoding; families of
the articulated-object layout (``<links>_<angles>``) make the study's tables, one row per
number of links and one table per number of angles; other families make one table with a
row per family.

>>> cell = summarise_cell("std", "3_4", solved_times=[2.0, 4.0], penalties=[100.0])
>>> (cell.solved, round(cell.coverage, 2), round(cell.par10, 2), cell.links, cell.angles)
(2, 66.67, 35.33, 3, 4)

Which rows count (:func:`select_records`): per encoding, the configuration (encoding hash,
mode, timeout, planner arguments) of its latest run; of that configuration, the latest run
of each instance. Rows of other configurations are left out with a note.
"""

from __future__ import annotations

import csv
import io
import json
import os
import re
import statistics
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

from macrogen.bench.store import Record
from macrogen.bench.tasks import class_parameters
from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import atomic_output

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "FORMATS",
    "PENALTY",
    "Cell",
    "Summary",
    "cactus_figure",
    "cactus_series",
    "par10_time",
    "render",
    "save_cactus",
    "select_records",
    "summarise",
    "summarise_cell",
]

FORMATS = ("markdown", "csv", "latex", "json")
PENALTY = 10  # PAR10: an unsolved run counts PENALTY x its timeout

_MISSING = "–"


def par10_time(record: Record) -> float:
    """The time a run counts for in PAR10."""
    return record.wall_s if record.solved else PENALTY * record.timeout_s


@dataclass(frozen=True)
class Cell:
    """One encoding on one family of instances (``links``/``angles``: the family's
    parameters in the articulated-object layout, else None)."""

    encoding: str
    family: str
    instances: int
    solved: int
    coverage: float  # percent
    par10: float  # seconds
    median: float | None = None  # seconds, of the solved runs; None when none solved

    @property
    def links(self) -> int | None:
        return class_parameters(self.family)[0]

    @property
    def angles(self) -> int | None:
        return class_parameters(self.family)[1]

    def to_json(self) -> dict[str, Any]:
        return {
            "encoding": self.encoding,
            "family": self.family,
            "links": self.links,
            "angles": self.angles,
            "instances": self.instances,
            "solved": self.solved,
            "coverage": self.coverage,
            "par10": self.par10,
            "median_s": self.median,
        }

    def metric(self, name: str) -> float | None:
        return {"coverage": self.coverage, "par10": self.par10, "median": self.median}[name]


def summarise_cell(
    encoding: str,
    family: str,
    solved_times: Sequence[float],
    penalties: Sequence[float],
) -> Cell:
    """A cell from the wall times of its solved runs and the penalties of its unsolved ones."""
    count = len(solved_times) + len(penalties)
    if count == 0:
        raise ValueError("a cell needs at least one run")
    par10 = (sum(solved_times) + sum(penalties)) / count
    median = statistics.median(solved_times) if solved_times else None
    return Cell(
        encoding,
        family,
        count,
        len(solved_times),
        100.0 * len(solved_times) / count,
        par10,
        median,
    )


def _family_key(family: str) -> tuple[int, int, int, list[tuple[int, int | str]]]:
    links, angles = class_parameters(family)
    if links is not None and angles is not None:
        return (0, angles, links, [])
    parts = re.split(r"(\d+)", family)
    return (1, 0, 0, [(0, int(t)) if t.isdigit() else (1, t) for t in parts if t])


@dataclass(frozen=True)
class Summary:
    """The cells of a report, its columns, and the size of each family."""

    encodings: tuple[str, ...]
    cells: tuple[Cell, ...]
    class_sizes: Mapping[str, int]  # family -> distinct instances
    timeouts: tuple[float, ...]
    notes: tuple[str, ...] = ()

    @property
    def angles(self) -> list[int]:
        """The numbers of angles of the articulated-object families."""
        return sorted({a for f in self.class_sizes if (a := class_parameters(f)[1]) is not None})

    def links(self, angles: int) -> list[tuple[int, str]]:
        """(links, family) of the articulated-object families with ``angles`` angles."""
        found = [(class_parameters(f)[0], f) for f in self.class_sizes]
        return sorted(
            (n, f) for n, f in found if n is not None and class_parameters(f)[1] == angles
        )

    @property
    def other_families(self) -> list[str]:
        """The families that are not of the articulated-object layout, by name."""
        others = [f for f in self.class_sizes if class_parameters(f)[0] is None]
        return sorted(others, key=_family_key)

    def cell(self, encoding: str, family: str) -> Cell | None:
        return self._index.get((encoding, family))

    @cached_property
    def _index(self) -> dict[tuple[str, str], Cell]:
        return {(c.encoding, c.family): c for c in self.cells}


# ---------------------------------------------------------------------------------------------
# Which rows count


def _config(record: Record) -> tuple[str, str, float, str]:
    return (record.encoding_hash, record.mode, record.timeout_s, record.planner_args)


def _latest_first(records: Iterable[Record]) -> list[Record]:
    indexed = list(enumerate(records))
    indexed.sort(key=lambda ir: (ir[1].finished_at, ir[0]), reverse=True)
    return [r for _, r in indexed]


def _columns(order: Sequence[str], present: set[str], wanted: Sequence[str] | None) -> list[str]:
    if wanted:
        unknown = [name for name in wanted if name not in present]
        if unknown:
            raise InputError(f"no results for encoding {', '.join(unknown)} in the store")
        return list(dict.fromkeys(wanted))
    known = [name for name in order if name in present]
    return known + sorted(present - set(known))


def select_records(
    records: Iterable[Record],
    order: Sequence[str],
    *,
    encodings: Sequence[str] | None = None,
    mode: str | None = None,
    timeout: float | None = None,
) -> tuple[list[str], list[Record], list[str]]:
    """The report's columns, the rows that count, and notes on rows left out."""
    kept = [
        r
        for r in records
        if (mode is None or r.mode == mode) and (timeout is None or r.timeout_s == timeout)
    ]
    if not kept:
        raise InputError("no results in the store match (run `macrogen bench` first)")
    columns = _columns(order, {r.encoding for r in kept}, encodings)
    chosen: list[Record] = []
    notes: list[str] = []
    for name in columns:
        runs = _latest_first(r for r in kept if r.encoding == name)
        config = _config(runs[0])
        same = [r for r in runs if _config(r) == config]
        if len(same) < len(runs):
            notes.append(
                f"{name}: {len(runs) - len(same)} runs of an older configuration left out "
                "(another encoding version, mode, timeout or planner arguments)"
            )
        latest: dict[str, Record] = {}
        for r in same:
            latest.setdefault(r.instance, r)
        chosen += latest.values()
    return columns, chosen, notes


def summarise(
    records: Iterable[Record], columns: Sequence[str], notes: Sequence[str] = ()
) -> Summary:
    """The cells of ``records`` (one run per encoding and instance, see :func:`select_records`)."""
    groups: dict[tuple[str, str], list[Record]] = defaultdict(list)
    members: dict[str, set[str]] = defaultdict(set)
    timeouts: set[float] = set()
    for r in records:
        groups[(r.encoding, r.family)].append(r)
        members[r.family].add(r.instance)
        timeouts.add(r.timeout_s)
    cells = []
    for name in columns:
        for family in sorted(members, key=_family_key):
            runs = groups.get((name, family))
            if runs:
                solved = [r.wall_s for r in runs if r.solved]
                penalties = [par10_time(r) for r in runs if not r.solved]
                cells.append(summarise_cell(name, family, solved, penalties))
    sizes = {cls: len(names) for cls, names in members.items()}
    return Summary(tuple(columns), tuple(cells), sizes, tuple(sorted(timeouts)), tuple(notes))


# ---------------------------------------------------------------------------------------------
# Tables


@dataclass(frozen=True)
class _Table:
    metric: str  # "coverage", "par10" or "median"
    title: str
    angles: int | None  # None: the table of the other families
    # links (or the family's name), the family, its instances, a cell per encoding
    rows: list[tuple[str, str, int, list[Cell | None]]]

    @property
    def heading(self) -> str:
        return f"{self.angles} angles" if self.angles is not None else "other families"

    @property
    def label(self) -> str:
        return "links" if self.angles is not None else "family"


def _seconds(values: Sequence[float]) -> str:
    return ", ".join(f"{v:g} s" for v in values)


def _titles(summary: Summary) -> dict[str, str]:
    penalty = (
        f"{PENALTY} × {_seconds(summary.timeouts)}"
        if len(summary.timeouts) == 1
        else f"{PENALTY} × the run's timeout ({_seconds(summary.timeouts)})"
    )
    return {
        "coverage": "Coverage (% of instances solved)",
        "par10": f"PAR10 (s; an unsolved instance counts {penalty})",
        "median": "Median time of the solved runs (s)",
    }


def _tables(summary: Summary) -> list[_Table]:
    titles = _titles(summary)
    tables = []
    for metric in ("coverage", "par10", "median"):
        for angles in summary.angles:
            rows = [
                (
                    str(links),
                    family,
                    summary.class_sizes[family],
                    [summary.cell(e, family) for e in summary.encodings],
                )
                for links, family in summary.links(angles)
            ]
            tables.append(_Table(metric, titles[metric], angles, rows))
        others = summary.other_families
        if others:
            rows = [
                (f, f, summary.class_sizes[f], [summary.cell(e, f) for e in summary.encodings])
                for f in others
            ]
            tables.append(_Table(metric, titles[metric], None, rows))
    return tables


def _value(cell: Cell | None, metric: str, size: int, mark: str) -> str:
    if cell is None:
        return _MISSING
    number = cell.metric(metric)
    if number is None:
        return _MISSING
    return f"{number:.1f}{mark if cell.instances < size else ''}"


def _incomplete(summary: Summary) -> bool:
    return any(c.instances < summary.class_sizes[c.family] for c in summary.cells)


_FOOTNOTE = "fewer runs than instances in the class: the figure covers the runs made"


def _markdown(summary: Summary) -> str:
    out: list[str] = []
    metric = None
    for table in _tables(summary):
        if table.metric != metric:
            metric = table.metric
            out += [f"## {table.title}", ""]
        out += [f"### {table.heading}", ""]
        out.append(f"| {table.label} | instances | " + " | ".join(summary.encodings) + " |")
        out.append(
            ("|---:|---:|" if table.angles is not None else "|---|---:|")
            + "---:|" * len(summary.encodings)
        )
        for label, _, size, cells in table.rows:
            values = [_value(c, table.metric, size, "\\*") for c in cells]
            out.append(f"| {label} | {size} | " + " | ".join(values) + " |")
        out.append("")
    if _incomplete(summary):
        out += [f"\\* {_FOOTNOTE}.", ""]
    return "\n".join(out)


def _csv(summary: Summary) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    # the family column only when some family is not <links>_<angles>: the study's CSV as it was
    named = bool(summary.other_families)
    writer.writerow(
        [
            "table",
            *(["family"] if named else []),
            "angles",
            "links",
            "instances",
            *summary.encodings,
        ]
    )
    for table in _tables(summary):
        for label, family, size, cells in table.rows:
            numbers = [None if c is None else c.metric(table.metric) for c in cells]
            values = ["" if n is None else round(n, 3) for n in numbers]
            if table.angles is None:
                where: list[object] = [family, "", ""]
            else:
                where = [*([family] if named else []), table.angles, label]
            writer.writerow([table.metric, *where, size, *values])
    return buffer.getvalue()


_LATEX_SPECIAL = {c: "\\" + c for c in "&%$#_{}"} | {
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "\\": r"\textbackslash{}",
}


def _tex(text: str) -> str:
    return "".join(_LATEX_SPECIAL.get(c, c) for c in text)


def _latex(summary: Summary) -> str:
    out = ["% Written by `macrogen report`; the tables need \\usepackage{booktabs}.", ""]
    for table in _tables(summary):
        first = table.label.capitalize()
        header = " & ".join([first, "Instances", *(_tex(e) for e in summary.encodings)])
        label = table.angles if table.angles is not None else "families"
        first_column = "r" if table.angles is not None else "l"
        out += [
            "\\begin{table}[ht]",
            "  \\centering",
            f"  \\caption{{{_tex(table.title)}, {table.heading}}}",
            f"  \\label{{tab:{table.metric}-{label}}}",
            f"  \\begin{{tabular}}{{{first_column}r{'r' * len(summary.encodings)}}}",
            "    \\toprule",
            f"    {header} \\\\",
            "    \\midrule",
        ]
        for label, _, size, cells in table.rows:
            values = [_value(c, table.metric, size, "$^{*}$") for c in cells]
            out.append(
                "    "
                + " & ".join([_tex(label), str(size), *values]).replace(_MISSING, "--")
                + " \\\\"
            )
        out += ["    \\bottomrule", "  \\end{tabular}", "\\end{table}", ""]
    if _incomplete(summary):
        out += [f"% $^{{*}}$ {_FOOTNOTE}.", ""]
    return "\n".join(out)


def _json(summary: Summary) -> str:
    cells = sorted(
        summary.cells,
        key=lambda c: (_family_key(c.family), summary.encodings.index(c.encoding)),
    )
    return json.dumps([c.to_json() for c in cells], indent=2) + "\n"


_RENDERERS = {"markdown": _markdown, "csv": _csv, "latex": _latex, "json": _json}


def render(summary: Summary, fmt: str) -> str:
    """The tables in ``fmt`` (one of :data:`FORMATS`); ``json`` is one flat list of cells."""
    try:
        renderer = _RENDERERS[fmt]
    except KeyError:
        raise InputError(f"unknown format {fmt!r} (expected one of {', '.join(FORMATS)})") from None
    return renderer(summary)


# ---------------------------------------------------------------------------------------------
# Cactus plot


def cactus_series(records: Iterable[Record], columns: Sequence[str]) -> dict[str, list[float]]:
    """Per encoding, the sorted wall times of its solved runs (the i-th is when i were solved)."""
    series: dict[str, list[float]] = {name: [] for name in columns}
    for r in records:
        if r.solved and r.encoding in series:
            series[r.encoding].append(r.wall_s)
    return {name: sorted(times) for name, times in series.items()}


def cactus_figure(
    series: Mapping[str, Sequence[float]], timeouts: Sequence[float], *, log_y: bool = False
) -> Figure:
    """A cactus plot: x = instances solved, y = time, one line per encoding."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from matplotlib.ticker import MaxNLocator
    except ImportError:
        raise InputError("the plot needs matplotlib: pip install 'macrogen[plot]'") from None
    figure = Figure(figsize=(6.4, 4.8), layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    for index, (name, times) in enumerate(series.items()):
        # ten colours, then the same colours dashed, dotted...: no two lines look alike
        style = ("-", "--", ":", "-.")[(index // 10) % 4]
        axes.plot(range(1, len(times) + 1), list(times), marker=".", linestyle=style, label=name)
    axes.set_xlim(left=0)
    axes.xaxis.set_major_locator(MaxNLocator(integer=True))
    axes.set_xlabel("instances solved")
    axes.set_ylabel("time (s)")
    if log_y:
        axes.set_yscale("log")
    limit = "timeout " + _seconds(timeouts) if timeouts else "no runs"
    axes.set_title(f"Cactus plot: instances solved against time ({limit})")
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small")
    return figure


def save_cactus(figure: Figure, path: str | os.PathLike[str]) -> None:
    """Write ``figure`` to ``path`` atomically, in the format its suffix names."""
    p = Path(path)
    fmt = p.suffix.lstrip(".").lower()
    supported = figure.canvas.get_supported_filetypes()
    if fmt not in supported:
        raise InputError(
            f"cannot write a plot as {fmt or 'a file without suffix'!r} "
            f"(use one of {', '.join(sorted(supported))})",
            SourceLocation(str(p)),
        )
    with atomic_output(p, binary=True) as handle:
        figure.savefig(handle, format=fmt)
