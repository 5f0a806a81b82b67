"""Tests of ``macrogen report``: PAR10 and coverage on a hand-made store, the four formats,
which rows count, and the cactus plot."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from macrogen.bench import Record, Store
from macrogen.bench.tasks import class_parameters
from macrogen.cli import main
from macrogen.report import (
    cactus_figure,
    cactus_series,
    render,
    save_cactus,
    select_records,
    summarise,
    summarise_cell,
)

TIMEOUT = 10.0


def record(
    encoding: str,
    instance: str,
    status: str,
    wall: float,
    *,
    timeout: float = TIMEOUT,
    mode: str = "restart",
    encoding_hash: str = "",
    finished: str = "2024-05-01T10:00:00.000+00:00",
) -> Record:
    cls = instance.split("/")[0]
    links, angles = class_parameters(cls)
    return Record(
        encoding=encoding,
        encoding_hash=encoding_hash or f"hash-{encoding}",
        encoding_files="[]",
        instance=instance,
        instance_path=f"/data/{instance}",
        instance_hash=f"hash-{instance}",
        family=cls,
        links=links,
        angles=angles,
        mode=mode,
        timeout_s=timeout,
        memory_limit_mb=16384,
        grace_s=10.0,
        planner_args="[]",
        status=status,
        planner_status=status if status in ("solved", "no_plan", "timeout") else None,
        optimal=status == "solved",
        length=3 if status == "solved" else None,
        wall_s=wall,
        user_s=wall,
        sys_s=0.0,
        peak_rss_kib=1000,
        ground_s=None,
        solve_s=None,
        planner_total_s=None,
        horizons=None,
        exit_code=0,
        message="",
        stderr_tail="",
        plan=None,
        solver_version="5.8.0",
        machine="test",
        cpus=1,
        platform="test",
        python="3.11",
        started_at=finished,
        finished_at=finished,
    )


# The hand-made store: two encodings, classes 2_4, 3_4 and 2_6, every status.
ROWS = [
    record("std", "2_4/a.lp", "solved", 2.0),
    record("std", "2_4/b.lp", "solved", 4.0),
    record("std", "2_4/c.lp", "timeout", 10.4),
    record("maes", "2_4/a.lp", "solved", 1.0),
    record("maes", "2_4/b.lp", "solved", 1.5),
    record("maes", "2_4/c.lp", "solved", 3.5),
    record("std", "3_4/a.lp", "memout", 0.7),
    record("std", "3_4/b.lp", "no_plan", 0.2),
    record("maes", "3_4/a.lp", "solved", 9.0),
    record("maes", "3_4/b.lp", "error", 0.1),
    record("std", "2_6/a.lp", "solved", 0.5),
    record("maes", "2_6/a.lp", "timeout", 11.0),
]


@pytest.fixture
def db(tmp_path: Path) -> Path:
    path = tmp_path / "results.sqlite"
    with Store.create_or_open(path) as store:
        store.register_encodings(["std", "maes"])
        for r in ROWS:
            store.put(r)
    return path


def report(db: Path, capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["report", "--db", str(db), *args])
    out, err = capsys.readouterr()
    return code, out, err


def cells(db: Path, capsys: pytest.CaptureFixture[str], *args: str) -> dict[tuple, dict]:
    code, out, _ = report(db, capsys, "--format", "json", *args)
    assert code == 0
    return {(c["encoding"], c["links"], c["angles"]): c for c in json.loads(out)}


def test_par10_and_coverage_on_a_hand_made_store(
    db: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    got = cells(db, capsys)
    # (encoding, links, angles): instances, solved, coverage %, PAR10 s (unsolved = 100 s)
    expected = {
        ("std", 2, 4): (3, 2, 200 / 3, (2.0 + 4.0 + 100) / 3),
        ("maes", 2, 4): (3, 3, 100.0, (1.0 + 1.5 + 3.5) / 3),
        ("std", 3, 4): (2, 0, 0.0, 100.0),
        ("maes", 3, 4): (2, 1, 50.0, (9.0 + 100) / 2),
        ("std", 2, 6): (1, 1, 100.0, 0.5),
        ("maes", 2, 6): (1, 0, 0.0, 100.0),
    }
    assert set(got) == set(expected)
    for key, (instances, solved, coverage, par10) in expected.items():
        c = got[key]
        assert (c["instances"], c["solved"]) == (instances, solved)
        assert c["coverage"] == pytest.approx(coverage)
        assert c["par10"] == pytest.approx(par10)
    # the median of the solved runs only; none solved gives null
    medians = {key: got[key]["median_s"] for key in expected}
    assert medians == {
        ("std", 2, 4): pytest.approx(3.0),
        ("maes", 2, 4): pytest.approx(1.5),
        ("std", 3, 4): None,
        ("maes", 3, 4): pytest.approx(9.0),
        ("std", 2, 6): pytest.approx(0.5),
        ("maes", 2, 6): None,
    }


def test_json_is_one_flat_list_of_rows(db: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = report(db, capsys, "--format", "json")
    rows = json.loads(out)
    assert all(
        set(r)
        == {
            "encoding",
            "family",
            "links",
            "angles",
            "instances",
            "solved",
            "coverage",
            "par10",
            "median_s",
        }
        for r in rows
    )
    assert [(r["angles"], r["links"], r["encoding"]) for r in rows] == [
        (4, 2, "std"),
        (4, 2, "maes"),
        (4, 3, "std"),
        (4, 3, "maes"),
        (6, 2, "std"),
        (6, 2, "maes"),
    ]


def test_markdown_tables(db: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = report(db, capsys)
    assert code == 0
    coverage, par10 = out.split("## PAR10")
    assert "## Coverage" in coverage and "10 × 10 s" in par10
    four = coverage.split("### 4 angles")[1].split("### 6 angles")[0]
    lines = [line for line in four.splitlines() if line.startswith("|")]
    assert lines[0] == "| links | instances | std | maes |"
    assert lines[2:] == ["| 2 | 3 | 66.7 | 100.0 |", "| 3 | 2 | 0.0 | 50.0 |"]
    assert "| 2 | 3 | 35.3 | 2.0 |" in par10
    assert "| 2 | 1 | 0.5 | 100.0 |" in par10.split("### 6 angles")[1]


def test_csv_tables(db: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = report(db, capsys, "--format", "csv")
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == ["table", "angles", "links", "instances", "std", "maes"]
    assert ["coverage", "4", "3", "2", "0.0", "50.0"] in rows
    assert ["par10", "4", "3", "2", "100.0", "54.5"] in rows
    assert ["median", "4", "3", "2", "", "9.0"] in rows
    assert len(rows) == 1 + 3 * 3


def test_latex_tables(db: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with Store.create_or_open(db) as store:
        store.put(record("with_macros", "2_4/a.lp", "solved", 1.0))
    output = tmp_path / "tables.tex"
    code, out, _ = report(db, capsys, "--format", "latex", "--output", str(output))
    text = output.read_text()
    assert code == 0 and out == ""
    assert text.count("\\begin{tabular}") == 6 and text.count("\\toprule") == 6
    assert "Links & Instances & std & maes & with\\_macros \\\\" in text
    assert "\\caption{Coverage (\\% of instances solved), 6 angles}" in text
    # with_macros ran one instance of three in 2_4, none in 3_4
    assert "2 & 3 & 66.7 & 100.0 & 100.0$^{*}$ \\\\" in text
    assert "3 & 2 & 0.0 & 50.0 & -- \\\\" in text


def test_an_incomplete_cell_is_marked(db: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with Store.create_or_open(db) as store:
        store.put(record("std", "2_4/d.lp", "solved", 1.0))
    _, out, _ = report(db, capsys)
    assert "| 2 | 4 | 75.0 | 100.0\\* |" in out and "\\* fewer runs" in out


def test_only_the_latest_configuration_counts(db: Path, capsys: pytest.CaptureFixture[str]) -> None:
    later = "2024-06-01T00:00:00.000+00:00"
    with Store.create_or_open(db) as store:
        store.put(record("std", "2_4/a.lp", "timeout", 5.2, timeout=5.0, finished=later))
        store.put(record("std", "2_4/b.lp", "solved", 1.0, mode="incremental"))
    got = cells(db, capsys)
    assert got[("std", 2, 4)]["instances"] == 1 and got[("std", 2, 4)]["par10"] == 50.0
    _, _, err = report(db, capsys, "--format", "json")
    assert "std: 7 runs of an older configuration left out" in err
    restart = cells(db, capsys, "--timeout", "10", "--mode", "restart")
    assert restart[("std", 2, 4)]["par10"] == pytest.approx((2.0 + 4.0 + 100) / 3)
    incremental = cells(db, capsys, "--mode", "incremental")
    assert list(incremental) == [("std", 2, 4)]


def test_a_rerun_of_an_instance_replaces_the_older_row(
    db: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with Store.create_or_open(db) as store:
        rerun = record("std", "2_4/c.lp", "solved", 6.0, finished="2024-06-01T00:00:00+00:00")
        store.put(Record(**{**rerun.to_json(), "instance_hash": "edited"}))
    c = cells(db, capsys)[("std", 2, 4)]
    assert (c["instances"], c["solved"], c["par10"]) == (3, 3, 4.0)


def test_encodings_choose_and_order_the_columns(
    db: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _, out, _ = report(db, capsys, "--encodings", "maes,std", "--format", "csv")
    assert out.splitlines()[0] == "table,angles,links,instances,maes,std"
    code, _, err = report(db, capsys, "--encodings", "nope")
    assert code == 2 and "no results for encoding nope" in err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--format", "html"], "unknown format 'html'"),
        (["--mode", "sideways"], "no results in the store match"),
        (["--plot", "{tmp}/cactus.xyz"], "cannot write a plot as 'xyz'"),
        (["--plot", "{tmp}/absent/cactus.png"], "output directory does not exist"),
    ],
)
def test_bad_report_input_is_one_line(
    db: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    args: list[str],
    message: str,
) -> None:
    code, out, err = report(db, capsys, *[a.replace("{tmp}", str(tmp_path)) for a in args])
    assert code == 2 and out == "" and message in err and len(err.strip().splitlines()) == 1


def test_a_db_that_is_not_a_store(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = tmp_path / "x.sqlite"
    text.write_text("hello " * 200)
    for path, message in ((text, "not a macrogen results store"), (tmp_path / "n", "no such")):
        code, _, err = report(path, capsys)
        assert code == 2 and message in err and "Traceback" not in err


def test_empty_store(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with Store.create_or_open(tmp_path / "r.sqlite"):
        pass
    code, _, err = report(tmp_path / "r.sqlite", capsys)
    assert code == 2 and "run `macrogen bench` first" in err


def test_cactus_plot(db: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    columns, chosen, _ = select_records(ROWS, ["std", "maes"])
    series = cactus_series(chosen, columns)
    assert series == {"std": [0.5, 2.0, 4.0], "maes": [1.0, 1.5, 3.5, 9.0]}
    figure = cactus_figure(series, [TIMEOUT], log_y=True)
    axes = figure.axes[0]
    assert [line.get_label() for line in axes.lines] == ["std", "maes"]
    assert list(axes.lines[1].get_xdata()) == [1, 2, 3, 4]
    assert list(axes.lines[1].get_ydata()) == [1.0, 1.5, 3.5, 9.0]
    assert axes.get_yscale() == "log" and "timeout 10 s" in axes.get_title()
    plot = tmp_path / "cactus.png"
    code, _, _ = report(db, capsys, "--plot", str(plot))
    assert code == 0 and plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    save_cactus(figure, tmp_path / "cactus.svg")
    assert "<svg" in (tmp_path / "cactus.svg").read_text()


@given(
    st.lists(
        st.tuples(st.booleans(), st.floats(min_value=0.0, max_value=TIMEOUT)),
        min_size=1,
        max_size=30,
    )
)
def test_summaries_agree_with_the_definitions(runs: list[tuple[bool, float]]) -> None:
    rows = [
        record("e", f"2_4/i{n}.lp", "solved" if ok else "timeout", t)
        for n, (ok, t) in enumerate(runs)
    ]
    (cell,) = summarise(rows, ["e"]).cells
    solved = [t for ok, t in runs if ok]
    assert cell.solved == len(solved)
    assert cell.coverage == pytest.approx(100 * len(solved) / len(runs))
    assert cell.par10 == pytest.approx(
        (sum(solved) + 10 * TIMEOUT * (len(runs) - len(solved))) / len(runs)
    )
    # Solving one more run never raises PAR10.
    if len(solved) < len(runs):
        better = summarise_cell(
            "e", "2_4", [*solved, TIMEOUT], [100.0] * (len(runs) - len(solved) - 1)
        )
        assert better.par10 <= cell.par10
    assert len(json.loads(render(summarise(rows, ["e"]), "json"))) == 1


def test_families_of_another_layout_make_a_table_of_their_own(tmp_path: Path) -> None:
    rows = [
        record("std", "2_4/a.lp", "solved", 2.0),
        record("std", "lift/a.lp", "solved", 1.0),
        record("maes", "lift/b.lp", "timeout", 10.0),
        record("maes", "blocks10/x.lp", "solved", 3.0),
        record("maes", "blocks9/x.lp", "solved", 4.0),
    ]
    assert (rows[1].family, rows[1].links, rows[1].angles) == ("lift", None, None)
    summary = summarise(rows, ["std", "maes"])
    text = render(summary, "markdown")
    coverage = text.split("## PAR10")[0]
    assert "### 4 angles" in coverage and "| 2 | 1 | 100.0 | – |" in coverage
    others = coverage.split("### other families")[1]
    lines = [line for line in others.splitlines() if line.startswith("|")]
    assert lines[0] == "| family | instances | std | maes |"
    # by name, numbers in order; lift has two instances, each encoding ran on one
    assert lines[2:] == [
        "| blocks9 | 1 | – | 100.0 |",
        "| blocks10 | 1 | – | 100.0 |",
        "| lift | 2 | 100.0\\* | 0.0\\* |",
    ]
    rows_csv = list(csv.reader(io.StringIO(render(summary, "csv"))))
    assert rows_csv[0] == ["table", "family", "angles", "links", "instances", "std", "maes"]
    assert ["coverage", "2_4", "4", "2", "1", "100.0", ""] in rows_csv
    assert ["par10", "lift", "", "", "2", "1.0", "100.0"] in rows_csv
    cells = json.loads(render(summary, "json"))
    assert [c["family"] for c in cells] == ["2_4", "blocks9", "blocks10", "lift", "lift"]
    assert "\\caption{Coverage (\\% of instances solved), other families}" in render(
        summary, "latex"
    )
