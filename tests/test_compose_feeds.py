"""Which fluents' effect rules read an auxiliary of a step (the study's `affected`): the
composer keeps a step's copy of the auxiliary at the macro's step unless a later step changes
a fluent that the auxiliary feeds. The reading is structural (the body's predicates, name and
arity, as the parser read them), never the rule's text: a name inside a string, a comment or
a function term is no read, `shifted (S,Q,T)` with a space is one.

The encodings are tests/data/check/aux_effects/wheel.lp with one rule rewritten; each macro is
checked against its sequence by clingo on both encodings, on every reachable state."""

from __future__ import annotations

from pathlib import Path

import pytest

from macrogen.check import check
from macrogen.check.report import Verdict
from macrogen.compose.registry import _feeds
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
