"""``saes_compact.lp`` is saes.lp's model written to ground less: the same transitions, checked
with clingo on both programs (every successor of random states, action and next state), and
optimal plans of the exact length the domain's dynamic programme gives (which shares no code
with the planner or with clingo)."""

from __future__ import annotations

import json
import random
from pathlib import Path

import clingo
import pytest
from hypothesis import given
from hypothesis import strategies as st

from macrogen.cli import main
from macrogen.domains import articulated as A
from macrogen.domains.articulated.plugin import ArticulatedPlugin

ROOT = Path(__file__).resolve().parent.parent
SAES = ROOT / "encodings/base/saes.lp"
COMPACT = ROOT / "encodings/base/saes_compact.lp"
FLUENTS = ("hasAngle/3", "free/2", "in_centre/2", "grasped/3", "in_hand/2")


def transitions(encoding: Path, instance: str) -> set[frozenset[str]]:
    """Every one-step transition from the instance's state: the action (none when the step is
    idle) and the whole state after it, one set of atoms an answer set."""
    ctl = clingo.Control(["0", "-c", "timemax=1", "--warn=none"])
    ctl.load(str(encoding))
    ctl.add("base", [], instance + "".join(f"\n#show {f}." for f in FLUENTS))
    ctl.ground([("base", [])])
    out: set[frozenset[str]] = set()
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            atoms = model.symbols(shown=True)
            out.add(
                frozenset(
                    str(a)
                    for a in atoms
                    if a.arguments[-1] == clingo.Number(1)
                    or a.name not in {f.split("/")[0] for f in FLUENTS}
                )
            )
    return out


@given(
    links=st.integers(2, 5),
    angles=st.sampled_from([4, 6, 8, 12]),
    seed=st.integers(0, 10**6),
    walk=st.integers(0, 12),
)
def test_every_successor_is_the_same_as_saes_s(
    tmp_path_factory: pytest.TempPathFactory, links: int, angles: int, seed: int, walk: int
) -> None:
    # a state reached by a random walk of the domain's simulator (grippers held or free, any
    # joint in the centre), written as an instance; its goal is left out (goals are a
    # constraint at the horizon, the transitions are what the two programs might differ in)
    ((_, inst),) = A.generate("extended", [links], [angles], 1, seed)
    path = tmp_path_factory.mktemp("compact") / "i.lp"
    path.write_text(A.write_instance(inst))
    rng = random.Random(seed)
    state, steps = A.initial_state(inst), []
    for _ in range(walk):
        options = list(A.successors(inst, state))
        action, args, state = options[rng.randrange(len(options))]
        steps.append((action, args))
    text = ArticulatedPlugin().stage(str(path), steps, 0)
    expected = transitions(SAES, text)
    assert len(expected) > 1  # the idle step and at least one action
    assert transitions(COMPACT, text) == expected


def test_the_compact_model_grounds_less() -> None:
    ((_, inst),) = A.generate("extended", [8], [12], 1, 3)
    sizes = []
    for encoding in (SAES, COMPACT):
        ctl = clingo.Control(["-c", "timemax=12", "--warn=none", "--stats"])
        ctl.load(str(encoding))
        ctl.add("base", [], A.write_instance(inst))
        ctl.ground([("base", [])])
        sizes.append(ctl.statistics["problem"]["lpStep"]["rules"])
    assert sizes[1] * 3 < sizes[0]


@pytest.mark.parametrize(("links", "angles", "seed"), [(5, 4, 11), (6, 6, 12), (4, 12, 13)])
def test_the_compact_model_plans_at_the_exact_optimum(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], links: int, angles: int, seed: int
) -> None:
    ((_, inst),) = A.generate("extended", [links], [angles], 1, seed)
    path = tmp_path / "i.lp"
    path.write_text(A.write_instance(inst))
    capsys.readouterr()
    code = main(["plan", str(COMPACT), str(path), "--json", "--timeout", "120"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["optimal"]
    assert data["length"] == A.optimum(inst)
    assert data["stats"]["knowledge"]["added"] == ["saes_symmetry.lp", "saes_bound.lp"]
    assert A.validate_plan(inst, data["plan"]).ok
