"""The default configuration of ``macrogen plan``: the shipped models recognised by content,
their knowledge files added, the lower bound as start; optimal lengths checked against the
domain's exact optimum (macrogen.domains.articulated), which shares no code with the planner."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from macrogen.cli import main
from macrogen.domains import articulated as A
from macrogen.plan.knowledge import DATA, GUIDANCE, MODELS, select

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "encodings/base"
SAES, STANDARD = str(BASE / "saes.lp"), str(BASE / "standard.lp")


def write(tmp_path: Path, inst: A.Instance, name: str) -> str:
    path = tmp_path / name
    path.write_text(A.write_instance(inst))
    return str(path)


def plan_json(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, dict]:  # type: ignore[type-arg]
    capsys.readouterr()
    code = main(["plan", *args, "--json"])
    return code, json.loads(capsys.readouterr().out)


def test_the_shipped_copies_are_the_checkout_s() -> None:
    shipped = {p.name for p in DATA.iterdir()}
    knowledge = {n for names in MODELS.values() for n in names}
    assert shipped == set(MODELS) | knowledge | set(GUIDANCE.values())
    for name in shipped:
        assert (DATA / name).read_bytes() == (BASE / name).read_bytes(), name


def test_only_the_shipped_saes_model_gets_the_satisficing_guidance(tmp_path: Path) -> None:
    assert select([SAES]).guidance == str(DATA / "saes_heuristic.lp")
    assert select([STANDARD]).guidance is None
    copy = tmp_path / "renamed.lp"
    copy.write_text((BASE / "saes.lp").read_text() + "\n:- move_link_to_central(_,_,_,0).\n")
    assert select([str(copy)]).guidance is None


@pytest.mark.parametrize(("links", "angles", "seed"), [(4, 4, 1), (5, 4, 2), (4, 6, 3), (6, 6, 4)])
def test_the_default_is_optimal_with_the_saes_knowledge(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], links: int, angles: int, seed: int
) -> None:
    for k, (_, inst) in enumerate(A.generate("extended", [links], [angles], 2, seed)):
        code, data = plan_json(
            [SAES, write(tmp_path, inst, f"i{k}.lp"), "--timeout", "120"], capsys
        )
        stats = data["stats"]
        assert code == 0 and data["optimal"]
        assert data["length"] == A.extended_optimum(inst)
        assert stats["knowledge"]["added"] == ["saes_symmetry.lp", "saes_bound.lp"]
        assert stats["knowledge"]["solved_as"] == "saes_compact.lp"
        assert data["lower_bound"] == A.extended_lower_bound(inst)
        # the stages may win the race with a plan at the bound (each stage starts its own)
        if stats.get("race", {}).get("won") != "stages":
            assert stats["start_horizon"] == data["lower_bound"]
        assert A.validate_plan(inst, data["plan"]).ok


def test_the_default_is_optimal_with_the_standard_knowledge(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for k, (_, inst) in enumerate(A.generate("simple", [6, 9], [4, 6], 1, 7)):
        code, data = plan_json([STANDARD, write(tmp_path, inst, f"i{k}.lp")], capsys)
        assert code == 0 and data["optimal"]
        assert data["length"] == A.simple_optimum(inst)
        assert data["stats"]["knowledge"]["added"] == ["standard_bound.lp"]


def test_a_copy_is_recognised_by_content_not_by_name(tmp_path: Path) -> None:
    # another name, other comments and layout, the statements in another order
    lines = Path(SAES).read_text().split("\n\n")
    copy = tmp_path / "my_model.lp"
    copy.write_text("% mine\n" + "\n\n".join(reversed(lines)).replace(":- ", ":-\n    "))
    assert select([copy]).model == "saes.lp"
    assert select([copy]).files == tuple(str(DATA / n) for n in MODELS["saes.lp"])


def test_a_file_that_includes_a_shipped_model_is_that_model(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # the user's own file name over the shipped model (the `#include`d variant): its one
    # statement of its own, `#program base.`, once kept it from being recognised
    mine = tmp_path / "mine.lp"
    mine.write_text(f'#include "{SAES}".\n')
    assert select([mine]).model == "saes.lp"
    ((_, inst),) = A.generate("extended", [3], [4], 1, 5)
    code, data = plan_json([str(mine), write(tmp_path, inst, "i.lp")], capsys)
    assert code == 0 and data["stats"]["knowledge"]["added"] == list(MODELS["saes.lp"])
    assert data["length"] == A.extended_optimum(inst)
    # with one rule more it is another encoding
    mine.write_text(f'#include "{SAES}".\n:- in_centre(1,0).\n')
    assert select([mine]).model is None


def test_a_modified_model_is_not_recognised(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # one more static condition on a move: no longer the shipped model, so nothing is added
    text = (
        Path(SAES)
        .read_text()
        .replace("connected(J,L), gripper(G),", "connected(J,L), link(L), gripper(G),")
    )
    assert text != Path(SAES).read_text()
    changed = tmp_path / "saes.lp"
    changed.write_text(text)
    known = select([changed])
    assert known.model is None and not known.files
    ((_, inst),) = A.generate("extended", [3], [4], 1, 5)
    code, data = plan_json([str(changed), write(tmp_path, inst, "i.lp")], capsys)
    assert code == 0 and data["stats"]["knowledge"]["added"] == []
    assert "not one of the shipped models" in data["stats"]["knowledge"]["reason"]
    assert data["length"] == A.extended_optimum(inst)


def test_nothing_is_added_beside_other_files_or_to_their_constants(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ((_, inst),) = A.generate("extended", [3], [4], 1, 6)
    path = write(tmp_path, inst, "i.lp")
    extra = tmp_path / "extra.lp"
    extra.write_text("extra(1).\n")
    _, data = plan_json([SAES, path, "--add", str(extra)], capsys)
    assert data["stats"]["knowledge"]["added"] == []
    _, data = plan_json([SAES, path, "--const", "setup=1"], capsys)
    assert data["stats"]["knowledge"]["model"] == "saes.lp"
    assert (
        data["stats"]["knowledge"]["added"] == []
        and "setup" in data["stats"]["knowledge"]["reason"]
    )


def test_plain_is_the_study_procedure(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ((_, inst),) = A.generate("extended", [3], [4], 1, 8)
    path = write(tmp_path, inst, "i.lp")
    code, data = plan_json([SAES, path, "--plain", "--mode", "restart"], capsys)
    assert code == 0 and data["optimal"] and data["length"] == A.extended_optimum(inst)
    assert data["stats"]["start_horizon"] == 0 and data["stats"]["knowledge"]["added"] == []
    assert data["stats"]["horizons"] == data["length"] + 1
    capsys.readouterr()
    assert main(["plan", SAES, path]) == 0
    assert capsys.readouterr().out.startswith(
        "knowledge files added: saes_symmetry.lp, saes_bound.lp"
    )
    assert main(["plan", SAES, path, "--plain", "--start-horizon", "2"]) == 2
    assert "--plain starts at horizon 0" in capsys.readouterr().err


def test_a_maximum_below_the_lower_bound_means_no_plan(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ((_, inst),) = A.generate("extended", [4], [4], 1, 9)
    path = write(tmp_path, inst, "i.lp")
    low = A.extended_lower_bound(inst)
    code, data = plan_json([SAES, path, "--max-horizon", str(low - 1)], capsys)
    assert code == 1 and data["status"] == "no_plan" and data["stats"]["horizons"] == 0
    code, data = plan_json([SAES, path, "--max-horizon", str(A.extended_optimum(inst))], capsys)
    assert code == 0 and data["length"] == A.extended_optimum(inst)


def test_a_plan_of_the_compact_form_is_replayed_on_the_encoding_as_given(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    # the default solves saes.lp as saes_compact.lp; the replay must be on the user's file
    import macrogen.plan as planner

    replayed_on: list[list[str]] = []
    real = planner.replay

    def spy(program, *args, **kwargs):  # type: ignore[no-untyped-def]
        replayed_on.append(program.encoding_files)
        return real(program, *args, **kwargs)

    monkeypatch.setattr(planner, "replay", spy)
    copy = tmp_path / "mine.lp"
    copy.write_text(Path(SAES).read_text())
    ((_, inst),) = A.generate("extended", [4], [6], 1, 5)
    start = A.extended_lower_bound(inst)
    found = planner.plan(copy, write(tmp_path, inst, "i.lp"), knowledge=True, start_horizon=start)
    assert found.solved and found.length == A.extended_optimum(inst)
    assert found.stats["knowledge"]["solved_as"] == "saes_compact.lp"
    assert [Path(f).name for f in replayed_on[0]] == ["mine.lp", *MODELS["saes.lp"]]


def test_a_form_that_is_not_the_model_is_caught_by_the_replay(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    # a "compact form" whose rotations need no grasp: its plans are shorter than the model's
    # and not the model's; the replay on the encoding as given refuses them (exit 5)
    from macrogen.plan import knowledge

    wrong = tmp_path / "wrong.lp"
    text = (BASE / "saes_compact.lp").read_text()
    wrong.write_text(
        text.replace("grasped(G1,L1,T), grasped(G2,L2,T), hasAngle(L1,A2,T)", "hasAngle(L1,A2,T)")
    )
    assert wrong.read_text() != text
    monkeypatch.setitem(knowledge.FORMULATIONS, "saes.lp", str(wrong))
    ((_, inst),) = A.generate("extended", [4], [6], 1, 5)
    capsys.readouterr()
    code = main(["plan", SAES, write(tmp_path, inst, "i.lp"), "--start-horizon", "0"])
    out = capsys.readouterr()
    assert code == 5 and "does not replay" in out.err
