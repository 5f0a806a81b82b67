"""The committed generated encodings are what the shipped sources make (CI fails otherwise),
and the demo runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from macrogen.cli import main
from macrogen.generated import generated_files

ROOT = Path(__file__).resolve().parent.parent


def test_generated_encodings_are_up_to_date() -> None:
    stale = [
        rel
        for rel, text in generated_files(ROOT).items()
        if not (ROOT / rel).exists() or (ROOT / rel).read_text(encoding="utf-8") != text
    ]
    assert not stale, f"stale generated encodings (run `make generated`): {stale}"


def test_regenerate_check_reports_a_stale_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for rel in ("encodings/base", "encodings/macros"):
        (tmp_path / rel).mkdir(parents=True)
        for f in (ROOT / rel).iterdir():
            (tmp_path / rel / f.name).write_text(f.read_text())
    assert main(["regenerate", "--root", str(tmp_path)]) == 0
    assert main(["regenerate", "--root", str(tmp_path), "--check"]) == 0
    maes = tmp_path / "encodings/generated/maes.lp"
    maes.write_text(maes.read_text() + "% edited by hand\n")
    capsys.readouterr()
    assert main(["regenerate", "--root", str(tmp_path), "--check"]) == 1
    assert "encodings/generated/maes.lp: stale" in capsys.readouterr().err


def test_demo_runs_and_both_plans_replay(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["demo", "--root", str(ROOT), "--out", str(tmp_path), "--links", "4"])
    out = capsys.readouterr().out
    assert code == 0
    assert "SAES: valid, reaches the goal" in out and "MAES: valid, reaches the goal" in out
    assert (tmp_path / "maes.lp").exists() and (tmp_path / "instance.lp").exists()
