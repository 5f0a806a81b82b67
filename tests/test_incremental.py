"""The one-shot to multi-shot derivation: placement of each kind of rule, exactness on the
shipped and corpus encodings (same optimal lengths as one-shot solving), refusals."""

from __future__ import annotations

from pathlib import Path

import clingo
import pytest

from macrogen.asp import parse_sources
from macrogen.errors import ClassificationError
from macrogen.incremental import to_multishot
from macrogen.timing import analyse

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "tests/data/corpus"


def derive(text: str) -> str:
    parsed = parse_sources([("enc.lp", text)])
    return to_multishot(parsed, analyse(parsed)).text()


def parts(text: str) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    current = ""
    for line in text.splitlines():
        if line.startswith("#program"):
            current = line.split()[1].split("(")[0].rstrip(".")
            out[current] = []
        elif line.strip() and current:
            out[current].append(line.strip())
    return out


def test_each_rule_goes_to_its_part() -> None:
    text = derive(
        """
        obj(1..2).
        { a(X,T) } :- obj(X), time(T), T < timemax, f(X,T).
        f(X,T+1) :- a(X,T).
        f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).
        busy(T) :- a(_,T).
        blocked(X,T) :- obj(X), time(T), not f(X,T).
        :- obj(X), blocked(X,T), time(T), T > 0, f(X,T-1), not busy(T-1).
        :- goal(X), not f(X,timemax).
        :- time(T), #count{ X : f(X,T) } > timemax - T.
        """
    )
    p = parts(text)
    assert "obj(1..2)." in p["base"]
    assert "blocked(X,0) :- obj(X), not f(X,0)." in p["base"]
    assert "{ a(X,t-1) } :- obj(X), f(X,t-1)." in p["step"]
    assert "f(X,t) :- f(X,t-1), not a(X,t-1)." in p["step"]
    assert "busy(t-1) :- a(_,t-1)." in p["step"]
    assert "blocked(X,t) :- obj(X), not f(X,t)." in p["step"]
    assert ":- goal(X), not f(X,t), query(t)." in p["check"]
    assert any(r.startswith(":- T = 0..t") and "query(t)" in r for r in p["check"])


@pytest.mark.parametrize(
    ("encoding", "instance"),
    [
        (ROOT / "encodings/base/saes.lp", None),
        (CORPUS / "gripper_exceptions.lp", CORPUS / "gripper_instance.lp"),
        (CORPUS / "blocks_strongneg.lp", CORPUS / "blocks_instance.lp"),
        (CORPUS / "lift_aggregate.lp", CORPUS / "lift_instance.lp"),
    ],
)
def test_the_derived_form_has_the_same_optimum(
    encoding: Path, instance: Path | None, tmp_path: Path
) -> None:
    if instance is None:
        from macrogen.domains import articulated as A

        ((_, inst),) = A.generate("extended", [4], [4], 1, 3)
        instance = tmp_path / "inst.lp"
        instance.write_text(A.write_instance(inst))
    parsed = parse_sources(
        [(str(encoding), encoding.read_text()), (str(instance), instance.read_text())]
    )
    tm = analyse(parsed)
    derived = to_multishot(parsed, tm, [str(encoding)]).text()

    def one_shot(h: int) -> bool:
        ctl = clingo.Control(["-c", f"{tm.horizon}={h}", "--warn=none"])
        ctl.load(str(encoding))
        ctl.load(str(instance))
        ctl.ground([("base", [])])
        return bool(ctl.solve().satisfiable)

    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], derived)
    ctl.load(str(instance))
    ctl.ground([("base", [])])
    for h in range(16):
        if h:
            ctl.ground([("step", [clingo.Number(h)])])
        ctl.ground([("check", [clingo.Number(h)])])
        query = clingo.Function("query", [clingo.Number(h)])
        ctl.assign_external(query, True)
        incremental = bool(ctl.solve().satisfiable)
        ctl.release_external(query)
        assert incremental == one_shot(h), h
        if incremental:
            return
    raise AssertionError("no plan within 15 steps")


@pytest.mark.parametrize(
    ("rule", "message"),
    [
        ("seen(T) :- f(T), time(T), T = timemax.", "derives an atom"),
        (":- f(T), time(T), T < timemax, a(T+2).", "reads a time point after T+1"),
        ("g(3) :- f(3).", "names the time step 3"),
    ],
)
def test_what_cannot_be_placed_is_refused(rule: str, message: str) -> None:
    text = (
        "{ a(T) } :- time(T), T < timemax.\nf(T+1) :- a(T).\n"
        f"f(T+1) :- f(T), time(T), T < timemax.\n{rule}\n"
    )
    with pytest.raises(ClassificationError) as err:
        derive(text)
    assert message in str(err.value)


HANOI_MAIN = """#include <incmode>.
#program base.
#include "towers.lp".
on(D,P,0) :- init_on(D,P).
#program step(t).
1 { move(D,P,t) : disk(D), peg(P) } 1.
#include "inertia.lp".
#program step(t).
on(D,P,t) :- move(D,P,t).
:- move(D,P,t), on(E,P,t-1), E < D.
:- move(D,P,t), on(E,Q,t-1), on(D,Q,t-1), E < D.
:- move(D,P,t), on(D,P,t-1).
#program check(t).
:- query(t), goal_on(D,P), not on(D,P,t).
"""
HANOI_INERTIA = "moved(D,t) :- move(D,_,t).\non(D,P,t) :- on(D,P,t-1), not moved(D,t).\n"
HANOI_TOWERS = "peg(a;b;c). disk(1..3).\ninit_on(D,a) :- disk(D).\ngoal_on(D,c) :- disk(D).\n"


def test_included_files_are_written_in_the_part_of_their_include(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: the macro encoding wrote an included file after the includer's
    last part (`#program check(t).`), so an instance included in base was read in check.
    clingo reads an included file in the part of its #include and goes on in base."""
    from macrogen.cli import main

    (tmp_path / "hanoi.lp").write_text(HANOI_MAIN)
    (tmp_path / "inertia.lp").write_text(HANOI_INERTIA)
    (tmp_path / "towers.lp").write_text(HANOI_TOWERS)
    (tmp_path / "m.macros").write_text("macro tower2(P,Q) = move(1,P) ; move(2,Q) ; move(1,Q).\n")
    empty = tmp_path / "empty.lp"
    empty.write_text("")
    out = tmp_path / "out.lp"
    enc = str(tmp_path / "hanoi.lp")
    assert main(["compose", enc, str(tmp_path / "m.macros"), "--out", str(out)]) == 0
    text = out.read_text()
    for name, part in (("inertia.lp", "#program step(t)."), ("towers.lp", "#program base.")):
        section = text.split(f"% ---- {tmp_path / name}\n", 1)[1]
        assert section.startswith(part + "\n"), section[:80]
    capsys.readouterr()
    assert main(["plan", enc, str(empty)]) == 0
    assert "optimal plan of 7 steps" in capsys.readouterr().out
    assert main(["plan", str(out), str(empty)]) == 0
    result = capsys.readouterr().out
    assert "optimal plan of 3 steps" in result and "tower2" in result, result


def test_arithmetic_over_a_domain_is_not_time_in_an_incmode_program(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found by a probe: `cell(X+2)` beside `at(X,t-1)` (and `cell(1..4)` facts) made cell/1
    the time predicate of the incmode program's internal form, which was then refused as
    read two ways. Oracle: one hop from 1 reaches 3, two moves reach 3 otherwise."""
    from macrogen.cli import main

    enc = tmp_path / "hop.lp"
    enc.write_text(
        "#include <incmode>.\n#program base.\ncell(1..4). at(1,0).\n"
        "adj(L,L+1) :- cell(L), cell(L+1).\n#program step(t).\n"
        "{ go(X,Y,t) } :- at(X,t-1), adj(X,Y).\n{ hop(X,t) } :- at(X,t-1), cell(X+2).\n"
        "at(Y,t) :- go(X,Y,t).\nat(X+2,t) :- hop(X,t).\n"
        ":- #count{ X,Y : go(X,Y,t); X : hop(X,t) } > 1.\n"
        "at(X,t) :- at(X,t-1), not go(X,_,t), not hop(X,t).\n"
        "#program check(t).\n#external query(t).\n:- not at(3,t), query(t).\n"
    )
    assert main(["plan", str(enc)]) == 0
    out = capsys.readouterr().out
    assert "optimal plan of 1 step" in out and "hop(1)" in out, out
