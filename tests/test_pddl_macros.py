"""The published macros on the PDDL export of the extended model, and names across the bridge.

Oracles: the Python simulator (``macrogen validate --plan``) replays the mapped-back plans on
the instance; clingo's optimum of the shipped macro encoding (``encodings/generated/maes.lp``,
the same macros composed over ``saes.lp``) is the optimal length; Fast Downward's optimal
search when the extra is installed, clingo on the ``--to asp`` translation either way.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from macrogen.cli import main
from macrogen.errors import SpecError
from macrogen.pddl import load_pddl_domain, read_pddl_text
from macrogen.plan import plan

ROOT = Path(__file__).parent.parent
SAES = str(ROOT / "encodings" / "base" / "saes.lp")
MAES = str(ROOT / "encodings" / "generated" / "maes.lp")
PAPER = str(ROOT / "encodings" / "macros" / "paper.macros")
HAS_FD = importlib.util.find_spec("up_fast_downward") is not None
needs_fd = pytest.mark.skipif(not HAS_FD, reason="Fast Downward (the extra macrogen[fd]) absent")


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """A generated object of the extended model (3 links, 4 angles), its export, and the
    published macros composed on the exported domain (PDDL and --to asp)."""
    out = tmp_path_factory.mktemp("exported")
    args = ["--links", "3", "--angles", "4", "--per-class", "1", "--seed", "3"]
    assert main(["generate", "--model", "extended", *args, "--out", str(out / "gen")]) == 0
    inst = str(next((out / "gen").rglob("*.lp")))
    assert main(["export", SAES, inst, "--pddl", str(out), "--quiet"]) == 0
    domain, problem = str(out / "domain.pddl"), str(out / "problem.pddl")
    assert main(["compose", domain, PAPER, "--out", str(out / "macros.pddl")]) == 0
    to_asp = ["--to", "asp", "--out", str(out / "macros.lp"), "--problem", problem]
    assert main(["compose", domain, PAPER, *to_asp]) == 0
    return {
        "instance": inst,
        "domain": domain,
        "problem": problem,
        "macros": str(out / "macros.pddl"),
        "macros_asp": str(out / "macros.lp"),
        "facts": str(out / "problem.lp"),
        "dir": str(out),
    }


def test_the_export_reads_back_with_the_encodings_names(exported: dict[str, str]) -> None:
    names = {a.name for a in load_pddl_domain(exported["domain"]).domain.actions}
    assert "changeAngle" in names  # PDDL's changeangle, spelt as saes.lp spells it
    text = Path(exported["macros"]).read_text()
    assert "macro changeAngle_release(L1,L2,J,A1,A2,G1,G2) = changeAngle(" in text
    # the macro domain carries the names on: it reads back into the same spelling
    macros = load_pddl_domain(exported["macros"]).domain
    assert {"changeAngle", "take_changeAngle_release"} <= {a.name for a in macros.actions}


def _map_back(
    capsys: pytest.CaptureFixture[str], exported: dict[str, str], plan_text: str, name: str
) -> dict[str, object]:
    """The PDDL plan over the macro domain as a plan of saes.lp, replayed by the simulator."""
    d = Path(exported["dir"])
    (d / f"{name}.plan").write_text(plan_text)
    args = ["--plan", str(d / f"{name}.plan"), "--domain", exported["macros"]]
    target = str(d / f"{name}.json")
    code, _, err = run(capsys, "planfile", SAES, exported["instance"], *args, "--out", target)
    assert (code, err) == (0, "")
    code, out, _ = run(capsys, "validate", exported["instance"], "--plan", target)
    assert code == 0 and "valid plan" in out
    result: dict[str, object] = json.loads(Path(target).read_text())
    return result


def _optimum(instance: str) -> int:
    """clingo's optimal length with the same macros composed over saes.lp."""
    length = plan([MAES], [instance], start_horizon=0).length
    assert length is not None
    return length


def test_published_macros_on_the_export_plan_with_clingo(
    capsys: pytest.CaptureFixture[str], exported: dict[str, str]
) -> None:
    code, out, _ = run(capsys, "plan", exported["macros_asp"], exported["facts"], "--json")
    assert code == 0
    found = json.loads(out)
    assert found["optimal"] and found["length"] == _optimum(exported["instance"])
    lines = [f"({s['action']} {' '.join(map(str, s['args']))})" for s in found["plan"]]
    back = _map_back(capsys, exported, "\n".join(lines) + "\n", "clingo")
    expanded = sum(len(s["expands_to"]) for s in found["plan"])
    assert back["length"] == expanded and back["stats"]["pddl_length"] == found["length"]


@needs_fd
def test_published_macros_on_the_export_plan_with_fast_downward(
    capsys: pytest.CaptureFixture[str], exported: dict[str, str]
) -> None:
    from macrogen.pddl.fd import config, run_fd

    domain = Path(exported["macros"]).read_text()
    fd = run_fd(domain, Path(exported["problem"]).read_text(), config("hmax"), timeout=120)
    assert fd.status == "solved" and fd.plan is not None
    steps = [x for x in fd.plan.splitlines() if not x.startswith(";")]
    assert len(steps) == _optimum(exported["instance"])
    back = _map_back(capsys, exported, fd.plan, "fd")
    assert back["stats"]["pddl_length"] == len(steps)
    assert back["length"] >= len(steps)  # macro steps are their simple steps


def test_a_plan_over_the_macro_domain_is_refused_at_its_place(
    capsys: pytest.CaptureFixture[str], exported: dict[str, str]
) -> None:
    d = Path(exported["dir"])
    (d / "bad.plan").write_text("; a comment\n(take-changeangle-release n2 n3)\n")
    args = ["--plan", str(d / "bad.plan"), "--domain", exported["macros"]]
    code, _, err = run(
        capsys, "planfile", SAES, exported["instance"], *args, "--out", str(d / "bad.json")
    )
    message = "take-changeangle-release takes 7 objects, the step gives 2"
    assert code == 2 and err == f"{d / 'bad.plan'}:2:1: {message}\n"
    assert not (d / "bad.json").exists()
    # a domain that compose did not write has no macros to expand
    args = ["--plan", str(d / "bad.plan"), "--domain", exported["domain"]]
    code, _, err = run(
        capsys, "planfile", SAES, exported["instance"], *args, "--out", str(d / "bad.json")
    )
    assert code == 2 and err.startswith(f"{exported['domain']}:1:1: no macros at the top")


_CASED = """(define (domain cased)
  (:requirements :strips)
  (:predicates (at ?x) (done ?x))
  (:action Finish :parameters (?x) :precondition (at ?x) :effect (done ?x))
  (:action goAway :parameters (?x) :precondition (done ?x) :effect (not (at ?x))))
"""


def test_step_names_resolve_case_insensitively(tmp_path: Path) -> None:
    from macrogen.compose import compose_all
    from macrogen.spec import parse_spec

    domain = read_pddl_text(_CASED, "cased.pddl").domain
    assert [a.name for a in domain.actions] == ["finish", "goAway"]  # a clingo name
    (comp,) = compose_all(domain, parse_spec("macro fin_go = finish ; goaway.\n"))
    assert [s.action for s in comp.macro.expansion.steps] == ["finish", "goAway"]
    other = "(:action goaway :parameters (?x) :precondition (done ?x) :effect (at ?x))\n"
    other += "  (:action Finish"
    domain = read_pddl_text(_CASED.replace("(:action Finish", other), "both.pddl").domain
    with pytest.raises(SpecError, match=r"'goAWAY' names several actions .*\(goAway, goaway\)"):
        compose_all(domain, parse_spec("macro m = finish ; goAWAY.\n"))
