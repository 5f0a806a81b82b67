"""``macrogen report --scatter A,B``: two configurations instance by instance, times on a
scatter plot and the plan-length ratios, on a hand-made store."""

from __future__ import annotations

import json
import statistics
from dataclasses import replace
from pathlib import Path

import pytest
from test_report import record  # the store's rows, built where the report's tests build them

from macrogen.bench import Record, Store
from macrogen.cli import main
from macrogen.report_plots import pairs, render_pairs, scatter_figure


def solved(encoding: str, instance: str, wall: float, length: int, actions: list[int]) -> Record:
    """A solved run whose plan has one step per entry of ``actions`` (its simple actions)."""
    steps = []
    for k, n in enumerate(actions):
        step = {"step": k, "action": "m" if n > 1 else "a", "args": []}
        if n > 1:
            step["expands_to"] = [{"action": "a", "args": []}] * n
        steps.append(step)
    return replace(
        record(encoding, instance, "solved", wall), length=length, plan=json.dumps(steps)
    )


RUNS = [
    solved("saes", "4_4/a.lp", 2.0, 6, [1] * 6),
    solved("maes", "4_4/a.lp", 1.0, 3, [3, 2, 2]),
    solved("saes", "4_4/b.lp", 8.0, 8, [1] * 8),
    solved("maes", "4_4/b.lp", 4.0, 5, [1, 3, 1, 3, 1]),
    record("saes", "5_4/c.lp", "timeout", 10.4),
    solved("maes", "5_4/c.lp", 3.0, 4, [3, 3, 3, 1]),
    record("saes", "5_4/d.lp", "solved", 1.0),  # run by A only
]


def test_pairs_and_ratios() -> None:
    found, notes = pairs(RUNS, "saes", "maes")
    assert [p.instance for p in found] == ["4_4/a.lp", "4_4/b.lp", "5_4/c.lp"]
    assert notes == ["1 instances run by saes only, left out"]
    a, b, c = found
    assert (a.length_ratio, a.expanded_ratio) == (0.5, 7 / 6)
    assert (b.length_ratio, b.expanded_ratio) == (5 / 8, 9 / 8)
    assert not c.solved_a and c.length_ratio is None and c.expanded_b == 10
    text = render_pairs(found, "saes", "maes", "markdown")
    median = statistics.median([0.5, 5 / 8])
    assert f"Plan length B / A in steps: 2 instances: median {median:.3f}" in text
    assert "| 5_4/c.lp | 10.400 (unsolved) | 3.000 | – | 4 | – | – |" in text
    rows = json.loads(render_pairs(found, "saes", "maes", "json"))
    assert rows[0]["length_ratio"] == 0.5 and rows[2]["solved_a"] is False
    with pytest.raises(Exception, match="markdown, csv or json"):
        render_pairs(found, "saes", "maes", "latex")


def test_scatter_puts_the_unsolved_on_the_border() -> None:
    pytest.importorskip("matplotlib")
    found, _ = pairs(RUNS, "saes", "maes")
    figure = scatter_figure(found, "saes", "maes", [10.0])
    axes = figure.axes[0]
    assert axes.get_xscale() == axes.get_yscale() == "log"
    points = [tuple(xy) for c in axes.collections for xy in c.get_offsets()]
    border = 2 * 10.4  # twice the longest time or timeout
    assert (border, 3.0) in points and (2.0, 1.0) in points and (8.0, 4.0) in points
    assert axes.get_xlim()[1] > border


def test_report_scatter_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    db = tmp_path / "r.sqlite"
    with Store.create_or_open(db) as store:
        store.register_encodings(["saes", "maes"])
        for r in RUNS:
            store.put(r)
    plot = tmp_path / "scatter.svg"
    status = main(["report", "--db", str(db), "--scatter", "saes,maes", "--plot", str(plot)])
    out, err = capsys.readouterr()
    assert status == 0 and out.startswith("## saes (A) against maes (B)")
    assert "note: 1 instances run by saes only" in err
    assert plot.read_text().startswith("<?xml")
    status = main(["report", "--db", str(db), "--scatter", "saes", "--format", "csv"])
    _, err = capsys.readouterr()
    assert status == 2 and "--scatter takes two encodings A,B, not 'saes'" in err
    status = main(["report", "--db", str(db), "--scatter", "saes,nope"])
    _, err = capsys.readouterr()
    assert status == 2 and "no results for encoding nope" in err
