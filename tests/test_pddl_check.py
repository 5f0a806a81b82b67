"""``macrogen check`` across the PDDL bridge: PDDL base and macro domains, PDDL problems.

Oracle: the checker itself, on the ASP translation of both domains, with macro domains that
are right (composed by macrogen) and wrong (one effect or precondition of a macro mutated by
hand): a right one is PROVED (exit 0), a wrong one NOT EQUIVALENT (exit 1).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from macrogen.cli import main

DATA = Path(__file__).parent / "data" / "pddl"
GRIPPER = str(DATA / "gripper.pddl")
BLOCKS = str(DATA / "blocks.pddl")
GRIPPER_2 = str(DATA / "gripper-2balls.pddl")
SUSSMAN = str(DATA / "blocks-sussman.pddl")


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def _compose(
    capsys: pytest.CaptureFixture[str], tmp: Path, base: str, spec: str, out: str, *more: str
) -> Path:
    (tmp / "m.macros").write_text(spec)
    target = tmp / out
    code, _, err = run(capsys, "compose", base, str(tmp / "m.macros"), "--out", str(target), *more)
    assert (code, err) == (0, "")
    return target


def _check(
    capsys: pytest.CaptureFixture[str], base: str, macro: Path, problem: str, *more: str
) -> tuple[int, dict[str, Any]]:
    code, out, err = run(capsys, "check", base, str(macro), "--instances", problem, "--json", *more)
    assert err == ""
    return code, json.loads(out)


GRIPPER_SPEC = "macro pick_move = pick ; move.\n"
BLOCKS_SPEC = "macro unstack_down = unstack ; put_down.\n"


@pytest.mark.parametrize(
    ("base", "spec", "problem", "verdict"),
    [
        (GRIPPER, GRIPPER_SPEC, GRIPPER_2, "PROVED"),
        # the PDDL macro leaves out the deletes it re-adds (clear(X), handempty), which the
        # symbolic check, comparing rules, does not prove; every reachable state agrees
        (BLOCKS, BLOCKS_SPEC, SUSSMAN, "EQUIVALENT ON REACHABLE STATES"),
    ],
)
def test_a_composed_pddl_macro_domain_is_equivalent(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    base: str,
    spec: str,
    problem: str,
    verdict: str,
) -> None:
    macro = _compose(capsys, tmp_path, base, spec, "macros.pddl")
    code, report = _check(capsys, base, macro, problem, "--depth", "all")
    assert report["verdict"] == verdict and code == (0 if verdict == "PROVED" else 4)
    assert report["differences"] == 0 and report["exhaustive"]
    # the report names the user's files, not their translations
    assert report["base"] == [base] and report["macro"] == [str(macro)]
    assert [r["file"] for r in report["instances"]] == [problem]


@pytest.mark.parametrize(
    ("base", "spec", "problem", "before", "after"),
    [
        # the macro forgets that pick takes the gripper
        (
            GRIPPER,
            GRIPPER_SPEC,
            GRIPPER_2,
            "(not (at ?b ?r)) (not (free ?g))",
            "(not (at ?b ?r))",
        ),
        # the macro puts the wrong block on the table
        (BLOCKS, BLOCKS_SPEC, SUSSMAN, "(ontable ?x)", "(ontable ?y)"),
        # the macro forgets a precondition of unstack
        (BLOCKS, BLOCKS_SPEC, SUSSMAN, "(clear ?x) (handempty)", "(handempty)"),
    ],
)
def test_a_mutated_pddl_macro_domain_is_not_equivalent(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    base: str,
    spec: str,
    problem: str,
    before: str,
    after: str,
) -> None:
    macro = _compose(capsys, tmp_path, base, spec, "macros.pddl")
    text = macro.read_text()
    head, sep, action = text.partition(f"(:action {spec.split()[1].replace('_', '-')}")
    assert sep and before in action, action
    macro.write_text(head + sep + action.replace(before, after, 1))
    code, report = _check(capsys, base, macro, problem)
    assert code == 1 and report["verdict"] == "NOT EQUIVALENT"
    assert report["counterexamples"]


def test_a_pddl_base_against_the_asp_macro_encoding_of_compose(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    macro = _compose(
        capsys, tmp_path, GRIPPER, GRIPPER_SPEC, "macros.lp", "--to", "asp", "--problem", GRIPPER_2
    )
    code, report = _check(capsys, GRIPPER, macro, GRIPPER_2)
    assert code == 0 and report["verdict"] == "PROVED"
    # the same with the facts compose wrote (the goal a constraint of the instance file)
    code, report = _check(capsys, GRIPPER, macro, str(tmp_path / "gripper-2balls.lp"))
    assert code == 0 and report["verdict"] == "PROVED"


def test_problems_found_in_a_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    macro = _compose(capsys, tmp_path, GRIPPER, GRIPPER_SPEC, "macros.pddl")
    problems = tmp_path / "problems"
    problems.mkdir()
    (problems / "two.pddl").write_text(Path(GRIPPER_2).read_text())
    (problems / "domain.pddl").write_text(Path(GRIPPER).read_text())  # a domain is left out
    code, report = _check(capsys, GRIPPER, macro, str(problems))
    assert code == 0
    assert [r["file"] for r in report["instances"]] == [str(problems / "two.pddl")]


def test_refusals_across_the_bridge(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    macro = _compose(capsys, tmp_path, GRIPPER, GRIPPER_SPEC, "macros.pddl")
    asp = str(Path(__file__).parent / "data" / "export" / "gripper.lp")
    code, _, err = run(capsys, "check", asp, str(macro), "--instances", GRIPPER_2)
    assert code == 2 and err.startswith(f"{macro}:") and "a PDDL base domain" in err
    # an instance of another domain: the error is at the user's file, not the translation
    other = str(DATA / "briefcase-1.pddl")
    code, _, err = run(capsys, "check", GRIPPER, str(macro), "--instances", other)
    assert code == 2 and err.startswith(f"{other}:1:1: ") and len(err.splitlines()) == 1
