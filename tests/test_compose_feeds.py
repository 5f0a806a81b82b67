"""Which fluents' effect rules read an auxiliary of a step (the study's `affected`): the
composer keeps a step's copy of the auxiliary at the macro's step unless a later step changes
a fluent that the auxiliary feeds. The reading is structural (the body's predicates, name and
arity, as the parser read them), never the rule's text: a name inside a string, a comment or
a function term is no read, `shifted (S,Q,T)` with a space is one.

The encodings are tests/data/check/aux_effects/wheel.lp with one rule rewritten; each macro is
checked against its sequence by clingo on both encodings, on every reachable state."""

from __future__ import annotations

from pathlib import Path

import clingo
import pytest

from macrogen.check import check
from macrogen.check.report import Verdict
from macrogen.compose.registry import _feeds
from macrogen.errors import CompositionError
from macrogen.model import Signature
from macrogen.parse import read_domain_text
from macrogen.pipeline import compile_macros

WHEEL = Path(__file__).resolve().parent / "data" / "check" / "aux_effects"
JAM = "stuck(W,T+1) :- jam(W,T)."
EFFECT = "at(S,Q,T+1) :- shifted(S,Q,T), T < timemax."
SHIFTED = Signature("shifted", 3)

# jam's effect on stuck/2 spells `shifted(` but reads no shifted/3: before, the composer took
# it for a read and dropped spin's copy of shifted/3 from spin ; jam, whose frame of at/3 then
# kept every seat where it was (36 differences on the 36 reachable states)
NOT_READS = {
    "function term": f"{JAM[:-1]}, cause(W,shifted(W)).\ncause(W,shifted(W)) :- wheel(W).",
    "other arity": f"{JAM[:-1]}, shifted(W).\nshifted(W) :- wheel(W).",
    "string": f'{JAM[:-1]}, label(W,"shifted(").\nlabel(W,"shifted(") :- wheel(W).',
    "comment": f"{JAM[:-1]} % unlike shifted(S,Q,T)\n    .",
}


def _wheel(old: str, new: str) -> str:
    text = (WHEEL / "wheel.lp").read_text()
    assert old in text
    return text.replace(old, new)


def _differences(tmp_path: Path, text: str, macros: str) -> int:
    base = tmp_path / "wheel.lp"
    base.write_text(text)
    out = tmp_path / "macros.lp"
    out.write_text(compile_macros(str(base), str(WHEEL / macros)).text())
    inst = [str(WHEEL / "wheel_inst.lp")]
    report = check(str(base), str(out), inst, depth=None, max_states=2000)
    assert report.instances[0].coverage.exhaustive
    assert any(m.transitions > 0 for m in report.summaries)
    if report.differences == 0:
        assert report.verdict in (Verdict.PROVED, Verdict.REACHABLE)
    return report.differences


@pytest.mark.parametrize("case", sorted(NOT_READS))
def test_a_name_that_is_no_read_keeps_the_copy(tmp_path: Path, case: str) -> None:
    text = _wheel(JAM, NOT_READS[case])
    assert _feeds(read_domain_text(text, "wheel.lp"), SHIFTED) == {("at", 2)}
    assert _differences(tmp_path, text, "wheel.macros") == 0


def test_a_read_spelt_with_a_space_drops_the_copy(tmp_path: Path) -> None:
    """`shifted (S,Q,T)` is what clingo reads as shifted/3: before, spin ; spin kept the first
    spin's copy and added the intermediate place at the end (39 differences)."""
    text = _wheel(EFFECT, EFFECT.replace("shifted(", "shifted ("))
    assert _feeds(read_domain_text(text, "wheel.lp"), SHIFTED) == {("at", 2)}
    assert _differences(tmp_path, text, "spin2.macros") == 0


def test_reads_in_an_aggregate_count_and_arity_and_negation_tell() -> None:
    count = f"{JAM[:-1]}, #count{{ S : shifted(S,Q,T) }} = 0."
    domain = read_domain_text(_wheel(JAM, count), "wheel.lp")
    assert _feeds(domain, SHIFTED) == {("at", 2), ("stuck", 1)}
    assert _feeds(domain, Signature("shifted", 2)) == set()
    assert _feeds(domain, Signature("shifted", 3, negated=True)) == set()
    plain = read_domain_text((WHEEL / "wheel.lp").read_text(), "wheel.lp")
    assert _feeds(plain, SHIFTED) == {("at", 2)}


# Aggregates over a step auxiliary. At the macro's step the auxiliary holds the copies the
# macro keeps; a step of the sequence sees only its own action's atoms (one action a step).
# `spin ; jam` with jam's count over shifted/3 was composed without a word and checked NOT
# EQUIVALENT (36 differences, the effect and the precondition alike): jam defines no shifted/3,
# so its count is over no atom (`0 = #count{ }`), `not shifted(..)` holds, `shifted(..)` not.
COUNTED = "#count{ S : shifted(S,Q,T) }"
CARRIED = {
    "effect": f"{JAM[:-1]}, {COUNTED} = 0.",
    "precondition": f"{JAM}\n:- jam(W,T), {COUNTED} > 0.",
    # a plain literal is no better: 36, 18 and 36 differences before
    "literal, negative": f"{JAM[:-1]}, not shifted(S,_,T), seat(S,W).",
    "literal, positive": f"{JAM[:-1]}, seat(S,W), shifted(S,Q,T).",
    "literal, precondition": f"{JAM}\n:- jam(W,T), shifted(S,Q,T), seat(S,W).",
    "conditional literal": f"{JAM[:-1]}, seat(S,W) : shifted(S,Q,T).",
}
# spin's own count over shifted/3: crowded(W) when two seats of W move
CROWDED = (
    f"{JAM}\ncrowded(W,T+1) :- spin(W,T), #count{{ S : shifted(S,Q,T), seat(S,W) }} > 1.\n"
    "crowded(W,T+1) :- crowded(W,T), time(T), T < timemax."
)


@pytest.mark.parametrize("case", sorted(CARRIED))
def test_a_read_of_an_auxiliary_its_step_does_not_define(tmp_path: Path, case: str) -> None:
    assert _differences(tmp_path, _wheel(JAM, CARRIED[case]), "wheel.macros") == 0


# spin's own constraints over shifted/3: the parser makes it the constraint's helper, which
# the macro renames for the constraint; before, the macro then had no copy of shifted/3 for
# the frame of at/3 (36, 12 and 12 differences)
OWN = {
    "literal": ":- spin(W,T), seat(S,W), not shifted(S,_,T).",
    "aggregate": ":- spin(W,T), #count{ S : shifted(S,Q,T), seat(S,W) } > 1.",
    "aggregate, compared": ":- spin(W,T), #count{ S : shifted(S,Q,T), seat(S,W), Q = 0 } > 0.",
}


@pytest.mark.parametrize("case", sorted(OWN))
def test_a_constraint_over_the_own_auxiliary_keeps_the_copy(tmp_path: Path, case: str) -> None:
    assert _differences(tmp_path, _wheel(JAM, f"{JAM}\n{OWN[case]}"), "wheel.macros") == 0


def test_a_constraint_on_a_static_with_an_own_variable_is_no_static_condition(
    tmp_path: Path,
) -> None:
    """`:- jam(W,T), seat(S,W).` (no seat on W) after a rewrite or as written: folded into
    the choice rule it was `not seat(S_s2,W)`, which clingo refused as unsafe."""
    base = tmp_path / "wheel.lp"
    base.write_text(_wheel(JAM, f"{JAM}\n:- jam(W,T), seat(S,W)."))
    text = compile_macros(str(base), str(WHEEL / "wheel.macros")).text()
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], text + (WHEEL / "wheel_inst.lp").read_text())
    ctl.ground([("base", [])])  # raised on the unsafe rule before
    assert "not seat(" not in text.split("%@macro spin_jam")[1]


@pytest.mark.parametrize("spec", ["sj(W,V) = spin(W) ; jam(V)", "js(V,W) = jam(V) ; spin(W)"])
def test_an_aggregate_over_the_own_auxiliary_of_the_only_step_defining_it(
    tmp_path: Path, spec: str
) -> None:
    """spin's count reads the macro's shifted/3, which is spin's copy on spin's state."""
    macros = tmp_path / "m.macros"
    macros.write_text(f"macro {spec}.\n")
    assert _differences(tmp_path, _wheel(JAM, CROWDED), str(macros)) == 0


def test_an_aggregate_over_an_auxiliary_two_steps_define_is_refused(tmp_path: Path) -> None:
    """spin ; spin: the macro's shifted/3 is the second spin's, the first one's count would
    read it (the copies of both would be no better)."""
    base = tmp_path / "wheel.lp"
    base.write_text(_wheel(JAM, CROWDED))
    with pytest.raises(CompositionError) as err:
        compile_macros(str(base), str(WHEEL / "spin2.macros"))
    assert err.value.location is not None
    assert (err.value.location.file, err.value.location.line) == (str(base), 14)
    message = str(err.value)
    assert message.startswith(f"{base}:14:1: macro 'spin2' (")
    assert (
        "the aggregate in this effect rule of step 1 (spin) reads the auxiliary shifted/3"
        in message
    )
    assert "step 2 (spin) defines it too" in message


def test_an_aggregate_over_an_auxiliary_whose_copy_goes_is_refused(tmp_path: Path) -> None:
    """spin ; calm, calm deleting crowded/1: the macro leaves spin's copy of shifted/3 out
    (it would fire spin's effect on crowded/1 at the macro's end), so spin's count would
    read no atom of it."""
    calm = (
        f"{CROWDED.rsplit(chr(10), 1)[0]}\n"
        "{ calm(W,T) } :- wheel(W), time(T), T < timemax, not stuck(W,T).\n"
        "crowded(W,T+1) :- crowded(W,T), not calm(W,T), time(T), T < timemax."
    )
    base = tmp_path / "wheel.lp"
    base.write_text(_wheel(JAM, calm))
    macros = tmp_path / "m.macros"
    macros.write_text("macro sc(W) = spin(W) ; calm(W).\n")
    with pytest.raises(CompositionError) as err:
        compile_macros(str(base), str(macros))
    assert str(err.value).startswith(f"{base}:14:1: macro 'sc' (")
    assert "step 1 (spin) reads the auxiliary shifted/3" in str(err.value)
    assert "the macro leaves out the step's copy" in str(err.value)


def test_an_aggregate_over_an_auxiliary_no_step_defines_composes(tmp_path: Path) -> None:
    """jam ; jam: no step defines shifted/3, so at the macro's step it is as empty as each
    jam sees it (one action a step) and the count carries over exactly."""
    text = _wheel(JAM, CARRIED["effect"])
    macros = tmp_path / "jj.macros"
    macros.write_text("macro jj(W,V) = jam(W) ; jam(V).\n")
    assert _differences(tmp_path, text, str(macros)) == 0


def test_an_aggregate_of_another_action_keeps_the_copy(tmp_path: Path) -> None:
    """lock's count over shifted/3 is no effect that spin's copy can fire at the macro's step
    (lock(W,T) must hold too): before, spin ; jam dropped the copy, and with it the frame's
    exception of at/3 (36 differences)."""
    lock = (
        f"{JAM}\n{{ lock(W,T) }} :- wheel(W), time(T), T < timemax, not stuck(W,T).\n"
        f"stuck(W,T+1) :- lock(W,T), {COUNTED} = 0."
    )
    text = _wheel(JAM, lock)
    assert _feeds(read_domain_text(text, "wheel.lp"), SHIFTED) == {("at", 2), ("stuck", 1)}
    assert _differences(tmp_path, text, "wheel.macros") == 0


def test_an_aggregate_over_a_fluent_reads_the_intermediate_state(tmp_path: Path) -> None:
    """jam's count over at/3 after spin moved the seats: read on spin's result."""
    counted = f"{JAM[:-1]}, #count{{ S : at(S,0,T), seat(S,W) }} = 0."
    assert _differences(tmp_path, _wheel(JAM, counted), "wheel.macros") == 0
