"""Planning in stages (macrogen.plan.stages, `macrogen plan --stages K`): goal serialisation.

Oracles: the articulated simulator replays every plan; the simple model's closed-form optimum
(planning one link at a time from the base out is optimal there: a rotation at joint j changes
no relative angle but joint j's); the extended model's dynamic programme bounds the length.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from macrogen.cli import main
from macrogen.domains import articulated as A
from macrogen.domains import lower_bound
from macrogen.domains.articulated.plugin import PLUGIN
from macrogen.errors import InputError, PlanError
from macrogen.plan.stages import plan_in_stages

ROOT = Path(__file__).resolve().parent.parent
SAES = str(ROOT / "encodings/base/saes.lp")
STANDARD = str(ROOT / "encodings/base/standard.lp")


def _written(tmp_path: Path, model: str, links: int, angles: int, seed: int) -> list:
    out = []
    for rel, inst in A.generate(model, [links], [angles], 2, seed):
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(A.write_instance(inst))
        out.append((inst, str(path)))
    return out


def _options() -> dict:
    return {"start_horizon": "auto", "lower_bound": lower_bound, "knowledge": True}


@pytest.mark.parametrize(("links", "angles", "per_stage"), [(4, 4, 1), (5, 6, 2)])
def test_stages_replay_and_never_beat_the_optimum(
    tmp_path: Path, links: int, angles: int, per_stage: int
) -> None:
    for inst, path in _written(tmp_path, "extended", links, angles, links + angles):
        result = plan_in_stages([SAES], path, PLUGIN, per_stage, timeout=120, **_options())
        assert result.solved
        assert A.validate_plan(inst, [s.to_json() for s in result.steps]).ok
        assert result.length is not None and result.length >= A.extended_optimum(inst)
        assert result.lower_bound == A.extended_lower_bound(inst)
        assert result.optimal == (result.length == result.lower_bound)
        stages = result.stats["stages"]
        assert [s["goals"] for s in stages][-1] == links
        assert sum(s["length"] for s in stages) == result.length


def test_one_link_a_stage_is_optimal_in_the_simple_model(tmp_path: Path) -> None:
    for inst, path in _written(tmp_path, "simple", 6, 8, 3):
        result = plan_in_stages([STANDARD], path, PLUGIN, 1, timeout=120, **_options())
        assert result.solved and A.validate_plan(inst, [s.to_json() for s in result.steps]).ok
        assert result.length == A.simple_optimum(inst)
        assert len(result.stats["stages"]) == 6


def test_a_stage_the_simulator_refuses_is_a_plan_error(tmp_path: Path) -> None:
    ((_, path),) = _written(tmp_path, "extended", 4, 4, 1)[:1]
    with pytest.raises(PlanError, match="does not apply in the articulated simulator"):
        PLUGIN.stage(path, [("changeAngle", (1, 2, 1, 90, 0, 0, 1))], 2)
    with pytest.raises(InputError, match="at least one goal entry"):
        plan_in_stages([SAES], path, PLUGIN, 0)


def test_cli_stages(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (_, path), _ = _written(tmp_path, "extended", 5, 4, 2)
    assert main(["plan", SAES, path, "--stages", "2"]) == 0
    out = capsys.readouterr().out
    assert ", in 3 stages (steps " in out and "lower bound" in out
    other = tmp_path / "other.lp"
    other.write_text("p(1).\n")
    assert main(["plan", SAES, str(other), "--stages", "2"]) == 2
    assert "--stages: no domain plugin knows the instance" in capsys.readouterr().err
    assert main(["plan", SAES, path, "--stages", "2", "--backend", "fd"]) == 2
    assert "--stages plans with clingo" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["plan", SAES, path, "--stages", "0"])


def test_the_final_replay_refuses_what_a_stage_replay_would_have(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The stages' plans are not replayed one by one: the replay of the whole plan on the
    original instance is what refuses a stage's plan that is not the encoding's. Here the last
    stage (whose plan no simulator applies: no stage comes after it) loses its last step, so
    the plan misses the goal."""
    import macrogen.plan as planning
    from macrogen.plan.result import Plan

    ((_, path),) = _written(tmp_path, "extended", 4, 4, 5)[:1]
    real = planning.plan
    calls: list[dict] = []

    def last_step_dropped(*args: object, **kwargs: object) -> Plan:
        calls.append(dict(kwargs))
        part = real(*args, **kwargs)  # type: ignore[arg-type]
        if len(calls) < 2 or not part.steps:
            return part
        kept = part.steps[:-1]
        return Plan(part.status, False, len(kept), kept, part.stats, part.lower_bound, len(kept))

    monkeypatch.setattr(planning, "plan", last_step_dropped)
    with pytest.raises(PlanError, match="does not replay on the encoding as written"):
        plan_in_stages([SAES], path, PLUGIN, 2, timeout=120, **_options())
    assert len(calls) == 2 and all(c["replay_plan"] is False for c in calls)


def test_the_knowledge_files_are_selected_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import macrogen.plan as planning
    from macrogen.plan import knowledge

    ((inst, path),) = _written(tmp_path, "extended", 4, 4, 6)[:1]
    original = knowledge.select
    selected: list[knowledge.Knowledge] = []

    def counted(*args: object, **kwargs: object) -> knowledge.Knowledge:
        chosen = original(*args, **kwargs)  # type: ignore[arg-type]
        selected.append(chosen)
        return chosen

    monkeypatch.setattr(knowledge, "select", counted)
    monkeypatch.setattr(planning, "select", counted)
    result = plan_in_stages([SAES], path, PLUGIN, 1, timeout=120, **_options())
    assert result.solved and A.validate_plan(inst, [s.to_json() for s in result.steps]).ok
    assert len(result.stats["stages"]) == 4 and len(selected) == 1
    assert selected[0].model is not None  # saes.lp recognised: its files load in every stage


def test_a_macros_only_encoding_is_refused_before_any_stage(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: the stages were planned, then the whole plan could not be replayed
    (exit 5, "a defect of macrogen's") for want of simple actions to choose."""
    maes_only = str(ROOT / "encodings/generated/maes_only.lp")
    ((_, inst),) = A.generate("extended", [3], [4], 1, 5)
    path = tmp_path / "i.lp"
    path.write_text(A.write_instance(inst))
    assert main(["plan", maes_only, str(path), "--stages", "2"]) == 2
    err = capsys.readouterr().err
    assert "macros-only encoding cannot choose" in err and len(err.strip().splitlines()) == 1
