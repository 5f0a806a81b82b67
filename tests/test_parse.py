"""Tests of the parser (:mod:`macrogen.parse`), its JSON and table (:mod:`macrogen.describe`),
the dependency graph (:mod:`macrogen.graph`) and ``macrogen parse``.

Pinned schemas: the two shipped encodings (SAES against the action table of the domain), the
corpus encodings of ``tests/data/corpus/`` alone and with their instances, and the multi-shot
form of each. Properties: random encodings built from the idioms read back into the schemas
that built them; random text and mutated encodings raise nothing but macrogen's own errors.
Bad input: one line ``file:line:col: message`` on stderr, exit status 2, no traceback.
"""

from __future__ import annotations

import json
import random
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import clingo
import networkx as nx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from macrogen.asp import parse_program
from macrogen.cli import main
from macrogen.describe import action_json, domain_json
from macrogen.errors import ClassificationError, EncodingSyntaxError, MacrogenError
from macrogen.graph import dependency_graph, to_dot
from macrogen.incremental import to_multishot
from macrogen.model import Domain, Role
from macrogen.parse import load_domain, read_domain_text
from macrogen.timing import analyse

REPO = Path(__file__).resolve().parent.parent
BASE = REPO / "encodings" / "base"
CORPUS = REPO / "tests" / "data" / "corpus"
SAES = str(BASE / "saes.lp")
STANDARD = str(BASE / "standard.lp")
ENCODINGS = [
    BASE / "saes.lp",
    BASE / "standard.lp",
    CORPUS / "gripper_exceptions.lp",
    CORPUS / "blocks_strongneg.lp",
    CORPUS / "lift_aggregate.lp",
]
INSTANCES = {
    "gripper_exceptions.lp": CORPUS / "gripper_instance.lp",
    "blocks_strongneg.lp": CORPUS / "blocks_instance.lp",
    "lift_aggregate.lp": CORPUS / "lift_instance.lp",
}
FAST = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])


def schemas(domain: Domain) -> dict[str, dict[str, Any]]:
    """Each action as ``macrogen parse --json`` writes it, without source locations."""
    out = {}
    for a in domain.actions:
        data = action_json(a, domain)
        data.pop("location")
        data.pop("steps")  # the time guard as written: the forms of one encoding differ in it
        for c in data["constraints"]:
            c.pop("location")
        out[a.name] = data
    return out


def schema(
    name: str,
    params: list[str],
    *,
    static: list[str] | None = None,
    pre: list[str] | None = None,
    pre_neg: list[str] | None = None,
    add: list[str] | None = None,
    dele: list[str] | None = None,
    conditional: list[str] | None = None,
    constraints: list[dict[str, Any]] | None = None,
    registry: list[str] | None = None,
) -> dict[str, Any]:
    return {
        "name": name,
        "params": params,
        "static": static or [],
        "pre": pre or [],
        "pre_neg": pre_neg or [],
        "pre_other": [],
        "add": add or [],
        "del": dele or [],
        "conditional": conditional or [],
        "constraints": constraints or [],
        "registry": registry or [],
    }


def cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["parse", *args])
    out, err = capsys.readouterr()
    return code, out, err


def multishot_text(path: Path) -> str:
    """The multi-shot form of a one-shot encoding, derived the way ``macrogen plan`` does."""
    parsed = parse_program([str(path)])
    return to_multishot(parsed, analyse(parsed)).text()


# ---------------------------------------------------------------------------------------------
# the shipped encodings

SAES_ACTIONS = {
    "move_link_to_central": schema(
        "move_link_to_central",
        ["L", "J", "G"],
        static=["connected(J,L)", "gripper(G)"],
        pre=["free(G)"],
        pre_neg=["in_hand(L)", "in_centre(J)"],
        add=["in_centre(J)"],
        dele=["in_centre(_)"],
        registry=["action(move_link_to_central(L,J,G)) :- move_link_to_central(L,J,G)."],
    ),
    "take_links_to_move": schema(
        "take_links_to_move",
        ["L1", "L2", "J", "G1", "G2"],
        static=[
            "connected(J,L1)",
            "connected(J,L2)",
            "L1 != L2",
            "gripper(G1)",
            "gripper(G2)",
            "G1 != G2",
        ],
        pre=["in_centre(J)", "free(G1)", "free(G2)"],
        pre_neg=["in_hand(L1)", "in_hand(L2)"],
        add=["grasped(G1,L1)", "grasped(G2,L2)", "in_hand(L1)", "in_hand(L2)"],
        dele=["free(G1)", "free(G2)"],
        registry=[
            "action(take_links_to_move(L1,L2,J,G1,G2)) :- take_links_to_move(L1,L2,J,G1,G2)."
        ],
    ),
    "changeAngle": schema(
        "changeAngle",
        ["L1", "L2", "J", "A1", "A2", "G1", "G2"],
        static=[
            "connected(J,L1)",
            "connected(J,L2)",
            "L1 != L2",
            "gripper(G1)",
            "gripper(G2)",
            "G1 != G2",
            "next_angle(A1,A2)",
        ],
        pre=["in_centre(J)", "grasped(G1,L1)", "grasped(G2,L2)", "hasAngle(L1,A2)"],
        add=["hasAngle(L1,A1)"],
        dele=["hasAngle(L1,_)", "hasAngle(L,_) : far_side(L,L1,L2)"],
        conditional=["hasAngle(L,(A+A1-A2+360)\\360) : far_side(L,L1,L2), hasAngle(L,A)"],
        registry=[
            "turned(L1) :- changeAngle(L1,L2,J,A1,A2,G1,G2).",
            "turned(L) :- changeAngle(L1,L2,J,A1,A2,G1,G2), far_side(L,L1,L2).",
            "action(changeAngle(L1,L2,J,A1,A2,G1,G2)) :- changeAngle(L1,L2,J,A1,A2,G1,G2).",
        ],
    ),
    "release_links": schema(
        "release_links",
        ["L1", "L2", "J", "G1", "G2"],
        static=[
            "connected(J,L1)",
            "connected(J,L2)",
            "L1 != L2",
            "gripper(G1)",
            "gripper(G2)",
            "G1 != G2",
        ],
        pre=["grasped(G1,L1)", "grasped(G2,L2)"],
        add=["free(G1)", "free(G2)"],
        dele=["grasped(G1,L1)", "grasped(G2,L2)", "in_hand(L1)", "in_hand(L2)"],
        registry=["action(release_links(L1,L2,J,G1,G2)) :- release_links(L1,L2,J,G1,G2)."],
    ),
}


def test_saes_reads_the_four_actions_of_the_domain_table() -> None:
    domain = load_domain(SAES)
    assert [a.name for a in domain.actions] == list(SAES_ACTIONS)
    assert schemas(domain) == SAES_ACTIONS
    assert [str(f) for f in domain.fluents] == [
        "free/2",
        "grasped/3",
        "hasAngle/3",
        "in_centre/2",
        "in_hand/2",
    ]
    assert [str(s) for s in domain.statics] == [
        "angles/1",
        "connected/2",
        "far_side/3",
        "goal/2",
        "gripper/1",
        "link/1",
        "next_angle/2",
    ]
    assert [str(x) for x in domain.auxiliaries] == ["action/2", "turned/2"]
    assert domain.horizon == "timemax"
    assert domain.time_pred == "time"


def test_frame_exceptions_are_deletes_in_the_actions_own_parameters() -> None:
    # `not take_links_to_move(_,_,_,_,G,T)` in the frame of free: take deletes free(G2)
    take = load_domain(SAES).action("take_links_to_move")
    assert take is not None
    deletes = {str(e.atom): e for e in take.delete}
    assert set(deletes) == {"free(G1)", "free(G2)"}
    assert all(e.via == "frame" and not e.condition for e in deletes.values())
    assert deletes["free(G2)"].location is not None
    lines = Path(SAES).read_text().splitlines()
    frame = next(i for i, ln in enumerate(lines, 1) if ln.startswith("free(G,T+1) :- free(G,T)"))
    assert deletes["free(G2)"].location.line == frame


def test_standard_reads_its_one_action() -> None:
    domain = load_domain(STANDARD)
    assert schemas(domain) == {
        "changeAngleF": schema(
            "changeAngleF",
            ["J1", "J2", "A", "Ai"],
            static=["linked(J2,J1)", "next_angle(A,Ai)"],
            pre=["hasAngle(J1,Ai)"],
            add=["hasAngle(J1,A)"],
            dele=["hasAngle(J1,_)", "hasAngle(J,_) : joint(J), J > J1"],
            conditional=["hasAngle(J,(B+A-Ai+360)\\360) : joint(J), J > J1, hasAngle(J,B)"],
            registry=[
                "moved(J1) :- changeAngleF(J1,J2,A,Ai).",
                "moved(J) :- changeAngleF(J1,J2,A,Ai), joint(J), J > J1.",
            ],
        )
    }
    assert [str(f) for f in domain.fluents] == ["hasAngle/3"]
    assert [str(x) for x in domain.auxiliaries] == ["moved/2"]


# ---------------------------------------------------------------------------------------------
# the corpus (other hands' idioms)

CORPUS_ACTIONS: dict[str, dict[str, dict[str, Any]]] = {
    "gripper_exceptions.lp": {
        "pick": schema(
            "pick",
            ["B", "R", "H"],
            static=["ball(B)", "room(R)", "hand(H)"],
            pre=["at_ball(B,R)", "at_robby(R)", "empty(H)"],
            add=["carry(B,H)"],
            dele=["at_ball(B,R)", "empty(H)"],
            registry=["occ :- pick(B,R,H)."],
        ),
        "drop": schema(
            "drop",
            ["B", "R", "H"],
            static=["ball(B)", "room(R)", "hand(H)"],
            pre=["carry(B,H)", "at_robby(R)"],
            add=["at_ball(B,R)", "empty(H)"],
            dele=["carry(B,H)"],
            registry=["occ :- drop(B,R,H)."],
        ),
        "go": schema(
            "go",
            ["R1", "R2"],
            static=["room(R1)", "room(R2)", "R1 != R2"],
            pre=["at_robby(R1)"],
            add=["at_robby(R2)"],
            dele=["at_robby(R1)"],
            registry=["occ :- go(R1,R2)."],
        ),
    },
    "blocks_strongneg.lp": {
        "move": schema(
            "move",
            ["B", "L"],
            static=["block(B)", "location(L)", "B != L", "L0 != L"],
            pre=["clear(B)", "on(B,L0)"],
            pre_neg=["blocked(L)"],
            add=["on(B,L)"],
            # -on(B,L0,T+1) :- move(B,L,T), on(B,L0,T): wherever B was, it is no more
            dele=["on(B,_)", "clear(L) : block(L)"],
            conditional=["clear(L0_1) : on(B,L0_1), block(L0_1)"],
        ),
    },
    "lift_aggregate.lp": {
        "up": schema(
            "up",
            ["F1", "F2"],
            static=["floor(F1)", "floor(F2)", "F1 < F2"],
            pre=["lift_at(F1)"],
            add=["lift_at(F2)"],
            dele=["lift_at(_)"],
            registry=["moving(up(F1,F2)) :- up(F1,F2)."],
        ),
        "down": schema(
            "down",
            ["F1", "F2"],
            static=["floor(F1)", "floor(F2)", "F2 < F1"],
            pre=["lift_at(F1)"],
            add=["lift_at(F2)"],
            dele=["lift_at(_)"],
            registry=["moving(down(F1,F2)) :- down(F1,F2)."],
        ),
        "board": schema(
            "board",
            ["P", "F"],
            static=["passenger(P)", "floor(F)"],
            pre=["waiting(P,F)", "lift_at(F)"],
            add=["inside(P)"],
            dele=["waiting(P,F)"],
            registry=["did(board(P,F)) :- board(P,F)."],
        ),
        "leave": schema(
            "leave",
            ["P", "F"],
            static=["passenger(P)", "floor(F)"],
            pre=["inside(P)", "lift_at(F)"],
            add=["served(P) : dest(P,F)"],
            dele=["inside(P)"],
            constraints=[
                {
                    "constraint": ":- leave(P,F), not fits(P,F).",
                    "helpers": ["fits(P,F) :- leave(P,F), dest(P,F)."],
                }
            ],
            registry=["did(leave(P,F)) :- leave(P,F)."],
        ),
    },
}

CORPUS_SIGNATURES = {
    "gripper_exceptions.lp": (
        ["at_ball/3", "at_robby/2", "carry/3", "empty/2"],
        ["ball/1", "goal_at/2", "hand/1", "room/1"],
        ["occ/1"],
        "timemax",
    ),
    "blocks_strongneg.lp": (
        ["clear/2", "on/3"],
        ["block/1", "goal_on/2", "location/1"],
        ["blocked/2"],
        "horizon",
    ),
    "lift_aggregate.lp": (
        ["inside/2", "lift_at/2", "served/2", "waiting/3"],
        ["dest/2", "floor/1", "passenger/1"],
        ["did/2", "fits/3", "moving/2"],
        "last",
    ),
}


@pytest.mark.parametrize("name", sorted(CORPUS_ACTIONS))
def test_corpus_encodings_read_into_their_schemas(name: str) -> None:
    domain = load_domain(str(CORPUS / name))
    assert schemas(domain) == CORPUS_ACTIONS[name]
    fluents, statics, aux, horizon = CORPUS_SIGNATURES[name]
    assert [str(f) for f in domain.fluents] == fluents
    assert [str(s) for s in domain.statics] == statics
    assert [str(x) for x in domain.auxiliaries] == aux
    assert domain.horizon == horizon


@pytest.mark.parametrize("name", sorted(CORPUS_ACTIONS))
def test_an_instance_changes_no_schema(name: str) -> None:
    alone = load_domain(str(CORPUS / name))
    with_instance = load_domain([str(CORPUS / name), str(INSTANCES[name])])
    assert schemas(with_instance) == schemas(alone)
    assert with_instance.fluents == alone.fluents
    assert with_instance.horizon == alone.horizon
    # every file given is read, as one program
    files = {s.location.file for s in with_instance.statements}
    assert files == {str(CORPUS / name), str(INSTANCES[name])}
    assert set(alone.statics) <= set(with_instance.statics)


def test_corpus_copies_are_documented() -> None:
    readme = (CORPUS / "README.md").read_text()
    for name in (*CORPUS_ACTIONS, *(p.name for p in INSTANCES.values())):
        assert name in readme


@pytest.mark.parametrize("path", ENCODINGS, ids=lambda p: p.name)
def test_multishot_form_reads_into_the_same_schemas(path: Path) -> None:
    one_shot = load_domain(str(path))
    multi = read_domain_text(multishot_text(path), f"{path.name}.incremental")
    assert schemas(multi) == schemas(one_shot)
    assert multi.fluents == one_shot.fluents
    assert multi.statics == one_shot.statics
    assert multi.auxiliaries == one_shot.auxiliaries


def test_multishot_file_through_the_command_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "saes_incremental.lp"
    path.write_text(multishot_text(BASE / "saes.lp"))
    code, out, err = cli(capsys, str(path), "--json")
    assert (code, err) == (0, "")
    data = json.loads(out)
    assert [a["name"] for a in data["actions"]] == list(SAES_ACTIONS)
    assert data["horizon"] == "horizon"


# ---------------------------------------------------------------------------------------------
# macrogen parse: table, JSON, graph

JSON_KEYS = {"name", "params", "static", "pre", "pre_neg", "add", "del", "conditional"}
JSON_KEYS |= {"constraints", "location"}


def test_json_output(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = cli(capsys, SAES, "--json")
    assert (code, err) == (0, "")
    data = json.loads(out)
    assert {"actions", "fluents", "statics", "auxiliaries"} <= set(data)
    assert data["fluents"] == ["free/2", "grasped/3", "hasAngle/3", "in_centre/2", "in_hand/2"]
    assert "action/2" in data["auxiliaries"]
    by_name = {a["name"]: a for a in data["actions"]}
    for a in data["actions"]:
        assert set(a) >= JSON_KEYS
        for key in ("static", "pre", "pre_neg", "add", "del", "conditional"):
            assert all(isinstance(x, str) for x in a[key])
        assert re.fullmatch(r".*saes\.lp:\d+:\d+", a["location"])
    move = by_name["move_link_to_central"]
    assert move["params"] == ["L", "J", "G"]
    assert move["pre"] == ["free(G)"]
    assert move["del"] == ["in_centre(_)"]  # quantified: every joint leaves the centre
    assert by_name["take_links_to_move"]["del"] == ["free(G1)", "free(G2)"]
    assert "graph" not in data


def test_json_literals_have_no_time_argument(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = cli(capsys, *(str(p) for p in ENCODINGS[2:3]), "--json")
    assert code == 0
    for a in json.loads(out)["actions"]:
        for key in ("pre", "pre_neg", "add", "del"):
            assert all("T" not in x for x in a[key]), a


def test_json_aggregate_preconditions_are_shown_without_time(tmp_path: Path) -> None:
    path = tmp_path / "agg.lp"
    path.write_text(
        "#const timemax = 2.\n"
        "{ a(X,T) } :- p(X), time(T), T < timemax, #count{ Y : h(X,Y,T) } < 2.\n"
        "h(X,X,T+1) :- a(X,T), #count{ Y : h(X,Y,T) } = 0.\n"
        "h(X,Y,T+1) :- h(X,Y,T), time(T), T < timemax, not a(X,T).\n"
    )
    domain = load_domain(str(path))
    data = action_json(domain.actions[0], domain)
    assert data["pre_other"] == ["2 > #count{ Y : h(X,Y) }"]
    assert data["conditional"] == ["h(X,X) : 0 = #count{ Y_1 : h(X,Y_1) }"]
    assert data["del"] == ["h(X,_)"]
    # the model keeps the time argument where the emitter needs it
    assert "h(X,Y,T)" in str(domain.actions[0].pre_other[0])


def test_table_output(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = cli(capsys, SAES)
    assert (code, err) == (0, "")
    blocks = out.split("\n\n")
    assert [b.split()[0] for b in blocks[:4]] == [
        "move_link_to_central(L,J,G)",
        "take_links_to_move(L1,L2,J,G1,G2)",
        "changeAngle(L1,L2,J,A1,A2,G1,G2)",
        "release_links(L1,L2,J,G1,G2)",
    ]
    take = blocks[1].splitlines()
    assert "  pre        in_centre(J); free(G1); free(G2)" in take
    assert "  pre not    in_hand(L1); in_hand(L2)" in take
    assert "  add        grasped(G1,L1); grasped(G2,L2); in_hand(L1); in_hand(L2)" in take
    assert "  del        free(G1); free(G2)" in take
    change = blocks[2]
    assert "cond add   hasAngle(L,(A+A1-A2+360)\\360) : far_side(L,L1,L2), hasAngle(L,A)" in (
        change
    )
    assert "fluents      free/2, grasped/3, hasAngle/3, in_centre/2, in_hand/2" in out


def test_table_shows_constraints(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = cli(capsys, str(CORPUS / "lift_aggregate.lp"))
    assert code == 0
    assert "  constraint :- leave(P,F), not fits(P,F)." in out


def test_reads_several_files_as_one_program(capsys: pytest.CaptureFixture[str]) -> None:
    enc, inst = CORPUS / "gripper_exceptions.lp", CORPUS / "gripper_instance.lp"
    code, out, err = cli(capsys, str(enc), str(inst), "--json")
    assert (code, err) == (0, "")
    assert [a["name"] for a in json.loads(out)["actions"]] == ["pick", "drop", "go"]


def _edges(domain: Domain) -> dict[tuple[str, str], dict[str, set[str]]]:
    g = dependency_graph(domain)
    return {
        (a, b): {k: {x for x, _ in d[k]} for k in ("achieves", "clobbers")}
        for a, b, d in g.edges(data=True)
    }


def test_dependency_graph_of_saes() -> None:
    edges = _edges(load_domain(SAES))
    move, take = "move_link_to_central", "take_links_to_move"
    change, release = "changeAngle", "release_links"
    assert edges[move, take]["achieves"] == {"in_centre(J)"}
    assert edges[take, move] == {"achieves": set(), "clobbers": {"free(G1)", "free(G2)"}}
    assert edges[take, change]["achieves"] == {"grasped(G1,L1)", "grasped(G2,L2)"}
    assert edges[change, change]["achieves"] == {
        "hasAngle(L1,A1)",
        "hasAngle(L,(A+A1-A2+360)\\360)",
    }
    assert edges[release, take]["achieves"] == {"free(G1)", "free(G2)"}
    assert edges[release, change]["clobbers"] == {"grasped(G1,L1)", "grasped(G2,L2)"}
    # nothing take or release does is needed or undone by moving a joint to the centre
    assert (change, move) not in edges
    assert (change, take) not in edges
    g = dependency_graph(load_domain(SAES))
    assert set(g.nodes) == {move, take, change, release}
    assert g.nodes[take]["params"] == ("L1", "L2", "J", "G1", "G2")
    # pairs: (what a adds, what b needs)
    assert ("in_centre(J)", "in_centre(J)") in g.edges[move, take]["achieves"]


def test_graph_through_the_command_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dot = tmp_path / "saes.dot"
    code, out, err = cli(capsys, SAES, "--graph", "--dot", str(dot))
    assert (code, err) == (0, "")
    assert "move_link_to_central -> take_links_to_move: adds in_centre(J)" in out
    assert "take_links_to_move -> move_link_to_central: deletes free(G1), deletes free(G2)" in out
    text = dot.read_text()
    assert text.startswith("digraph actions {")
    assert (
        '"move_link_to_central" -> "take_links_to_move" [color=darkgreen, label="in_centre(J)"];'
        in text
    )
    # clingo's modulo is a backslash, which DOT strings escape
    assert "hasAngle(L,(A+A1-A2+360)\\\\360)" in text
    code, out, _ = cli(capsys, SAES, "--json", "--graph")
    edges = {(e["from"], e["to"]): e for e in json.loads(out)["graph"]}
    assert ["in_centre(J)", "in_centre(J)"] in edges["move_link_to_central", "changeAngle"][
        "achieves"
    ]


def test_dot_escapes_quotes_and_backslashes() -> None:
    g = nx.DiGraph()
    g.add_edge('say"hi"', "b", achieves=[('f("x")', 'f("x")')], clobbers=[("g(X\\2)", "g(Y)")])
    text = to_dot(g)
    assert '"say\\"hi\\"" -> "b" [color=darkgreen, label="f(\\"x\\")"];' in text
    assert 'label="g(X\\\\2)"' in text


# ---------------------------------------------------------------------------------------------
# what each idiom reads into (one small encoding each)

HEAD = "#const timemax = 3.\ntime(0..timemax).\n"


def read(text: str) -> dict[str, dict[str, Any]]:
    return schemas(read_domain_text(HEAD + text, "idiom.lp"))


def test_exception_list_with_constants_gives_conditions() -> None:
    got = read(
        "{ a(X,Y,T) } :- p(X), p(Y), time(T), T < timemax.\n"
        "f(V,T+1) :- f(V,T), time(T), T < timemax, not a(c,V,T).\n"
    )
    assert got["a"]["del"] == ["f(Y) : X = c"]


def test_exception_through_an_auxiliary_with_a_static_condition() -> None:
    got = read(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "gone(Y,T) :- a(X,T), next(X,Y).\n"
        "f(V,T+1) :- f(V,T), time(T), T < timemax, not gone(V,T).\n"
    )
    assert got["a"]["del"] == ["f(Y) : next(X,Y)"]
    assert got["a"]["registry"] == ["gone(Y) :- a(X), next(X,Y)."]


def test_an_exception_through_nested_auxiliaries_keeps_each_rules_terms_and_conditions() -> None:
    """Found by a probe with reified fluents: the inner auxiliary ``moved`` was looked up with
    the frame's ``F`` unbound, and ``on(X,Y)`` and the condition of ``ab``'s rule were lost,
    so the schema deleted every fluent (``holds(_)``)."""
    body = "holds(F,T+1) :- holds(F,T), time(T), T < timemax, not ab(F,T).\n"
    got = read(
        "{ move(X,Y,T) } :- block(X), loc(Y), time(T), T < timemax.\n"
        "moved(X,T) :- move(X,_,T).\n"
        "ab(on(X,Y),T) :- moved(X,T), holds(on(X,Y),T).\n" + body
    )
    direct = read(
        "{ move(X,Y,T) } :- block(X), loc(Y), time(T), T < timemax.\n"
        "ab(on(X,Y),T) :- move(X,_,T), holds(on(X,Y),T).\n" + body
    )
    assert got["move"]["del"] == direct["move"]["del"] == ["holds(on(X,Y_1)) : holds(on(X,Y_1))"]
    # two levels, a static condition on the way: each rule's own condition is kept
    got = read(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "touched(Y,T) :- a(X,T), next(X,Y).\n"
        "moved(Y,T) :- touched(Y,T), movable(Y).\n"
        "gone(g(Y),T) :- moved(Y,T).\n"
        "f(V,T+1) :- f(V,T), time(T), T < timemax, not gone(V,T).\n"
    )
    assert got["a"]["del"] == ["f(g(Y)) : next(X,Y), movable(Y)"]


def test_strong_negation_looked_up_in_the_state_is_a_quantified_delete() -> None:
    got = read(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "-f(X,Y,T+1) :- a(X,T), f(X,Y,T).\n"
        "-g(Y,T+1) :- a(X,T), g(Y,T), q(X,Y).\n"
        "f(X,Y,T+1) :- f(X,Y,T), time(T), T < timemax, not -f(X,Y,T+1).\n"
        "g(Y,T+1) :- g(Y,T), time(T), T < timemax, not -g(Y,T+1).\n"
    )
    # f(X,Y) for every Y that holds is f(X,_); g(Y) tied to q(X,Y) stays conditional
    assert got["a"]["del"] == ["f(X,_)", "g(Y) : g(Y), q(X,Y)"]


def test_choice_with_condition_and_bound() -> None:
    domain = read_domain_text(
        HEAD + "{ a(X,T) : p(X), f(X,T), not g(X,T) } 1 :- time(T), T < timemax.\n"
        "g(X,T+1) :- a(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n"
        "g(X,T+1) :- g(X,T), time(T), T < timemax.\n"
    )
    a = domain.actions[0]
    assert (a.params, [str(s) for s in a.static]) == (("X",), ["p(X)"])
    assert ([str(p) for p in a.pre], [str(p) for p in a.pre_neg]) == (["f(X)"], ["g(X)"])
    # the bound counts every a of the step: a constraint that a macro of a counts against
    (choice,) = [s for s in domain.statements if s.role == Role.ACTION]
    assert a.choice_upper is None
    assert [str(r) for r in choice.extra] == [
        ":- #count{ a(X) : a(X,T), p(X), f(X,T), not g(X,T) } > 1, time(T), T < timemax."
    ]


def test_choice_head_constants_become_parameters() -> None:
    got = read(
        "{ a(X,c,T) } :- p(X), time(T), T < timemax.\n"
        "f(X,T+1) :- a(X,c,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax.\n"
    )
    assert got["a"]["params"] == ["X", "P2"]
    assert got["a"]["static"] == ["P2 = c", "p(X)"]


def test_an_unsafe_variable_is_refused_where_it_is(tmp_path: Path) -> None:
    # clingo would only say so when planning; the parser says it at once, with the place
    bad = tmp_path / "unsafe.lp"
    bad.write_text(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "f(X,T+1) :- a(X,T), Y < 3.\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax.\n"
    )
    with pytest.raises(EncodingSyntaxError) as err:
        load_domain(str(bad))
    assert str(err.value).startswith(f"{bad}:2:1: unsafe variables in the rule: Y")


def test_time_variable_of_any_name_and_a_variable_named_t() -> None:
    got = read(
        "{ a(T,S) } :- p(T), time(S), S < timemax.\n"
        "f(T,S+1) :- a(T,S).\n"
        "f(X,S+1) :- f(X,S), time(S), S < timemax, not a(X,S).\n"
    )
    # the model's time variable is T, so the parameter T is renamed
    assert got["a"]["params"] == ["T_1"]
    assert (got["a"]["add"], got["a"]["del"]) == (["f(T_1)"], ["f(T_1)"])


@pytest.mark.parametrize(
    "bound",
    ["time(T), T < timemax", "timemax > T, time(T)", "time(T), T+1 <= timemax", "time(T)"],
)
def test_time_bound_idioms(bound: str) -> None:
    domain = read_domain_text(
        "time(0..timemax).\n"
        f"{{ a(X,T) }} :- p(X), {bound}, f(X,T).\n"
        f"f(X,T+1) :- f(X,T), {bound}, not a(X,T).\n"
    )
    a = domain.actions[0]
    assert [str(s) for s in a.static] == ["p(X)"]
    assert [str(e) for e in a.delete] == ["f(X)"]
    assert domain.horizon == "timemax"


def test_rules_written_from_their_later_step() -> None:
    later = read(
        "{ a(X,T) } :- p(X), time(T), T < timemax, f(X,T).\n"
        "g(X,T) :- a(X,T-1), time(T).\n"
        "f(X,T) :- f(X,T-1), time(T), T <= timemax, not a(X,T-1).\n"
        "g(X,T) :- g(X,T-1), time(T), T <= timemax.\n"
    )
    earlier = read(
        "{ a(X,T) } :- p(X), time(T), T < timemax, f(X,T).\n"
        "g(X,T+1) :- a(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n"
        "g(X,T+1) :- g(X,T), time(T), T < timemax.\n"
    )
    assert later == earlier
    assert (later["a"]["add"], later["a"]["del"]) == (["g(X)"], ["f(X)"])


def text_with_lower_bound() -> str:
    return (
        "{ a(X,T) } :- p(X), time(T), T < timemax, T > 0.\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n"
    )


def test_bounds_of_the_step_are_the_actions_time_guard() -> None:
    got = read(text_with_lower_bound())
    domain = read_domain_text(HEAD + text_with_lower_bound(), "idiom.lp")
    assert got["a"]["static"] == ["p(X)"]
    assert [str(g) for g in domain.actions[0].time_guard] == ["time(T)", "T < timemax", "T > 0"]


def test_frame_rules_of_one_fluent_must_agree() -> None:
    rules = (
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "f(X,T+1) :- f(X,T), p(X), time(T), T < timemax, not a(X,T).\n"
    )
    # the same exceptions, another guard: still what a deletes
    same = read(rules + "f(Y,T+1) :- f(Y,T), q(Y), time(T), T < timemax, not a(Y,T).\n")
    assert same["a"]["del"] == ["f(X)"]
    with pytest.raises(ClassificationError, match="f/2 has a second frame rule with other"):
        read(rules + "f(X,T+1) :- f(X,T), q(X), time(T), T < timemax.\n")


def test_time_predicate_alone_bounds_time() -> None:
    # the time facts come with the instance; the encoding only says time(T)
    domain = read_domain_text(
        "{ a(X,T) } :- p(X), time(T), f(X,T).\n"
        "g(T+1) :- a(X,T).\n"
        "g(T+1) :- g(T), time(T).\n"
        "f(X,T+1) :- f(X,T), time(T), not a(X,T).\n"
    )
    assert (domain.horizon, domain.time_pred) == (None, "time")
    assert [str(e) for e in domain.actions[0].add] == ["g"]
    assert [str(f) for f in domain.fluents] == ["f/2", "g/1"]


def test_registry_and_local_constraint_with_helper() -> None:
    got = read(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "occurs(T, a(X)) :- a(X,T).\n"
        "ok(X,T) :- a(X,T), good(X).\n"
        ":- a(X,T), not ok(X,T).\n"
        ":- time(T), #count{ A : occurs(T,A) } > 1.\n"
        "f(X,T+1) :- a(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax.\n"
    )
    assert got["a"]["registry"] == ["occurs(a(X)) :- a(X)."]
    assert got["a"]["constraints"] == [
        {"constraint": ":- a(X), not ok(X).", "helpers": ["ok(X) :- a(X), good(X)."]}
    ]


def test_directives() -> None:
    domain = read_domain_text(
        HEAD + "%@fluent flash/2\n%@static cost/2\n%@action a/2\n"
        "{ a(X,T) } :- p(X), time(T), T < timemax, cost(X,T).\n"
        "flash(X,T+1) :- a(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n"
    )
    a = domain.actions[0]
    # flash holds one step after a, and no frame rule keeps it: declared a fluent
    assert [str(e) for e in a.add] == ["flash(X)"]
    assert "flash/2" in [str(f) for f in domain.fluents]
    # cost(X,T) would be read as time-indexed; declared static, T is only a number to it
    assert [str(s) for s in a.static] == ["p(X)", "cost(X,T)"]
    assert "cost/2" in [str(s) for s in domain.statics]


def test_without_the_fluent_directive_the_missing_frame_is_an_error() -> None:
    with pytest.raises(
        ClassificationError, match=re.escape("flash/2 is derived at T+1 from a but has no")
    ):
        read_domain_text(
            HEAD + "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
            "flash(X,T+1) :- a(X,T).\n"
            "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T), not flash(X,T).\n"
        )


def test_a_predicate_derived_from_an_action_and_never_read_is_unused() -> None:
    """The study's `has_angle(L1,A1,T+1) :- changeAngle(..)`: a misspelt effect that nothing
    reads changes nothing; it is kept as written and belongs to no action."""
    domain = read_domain_text(
        HEAD + "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "flash(X,T+1) :- a(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n",
        "unused.lp",
    )
    (a,) = domain.actions
    assert not a.add and [str(d.atom) for d in a.delete] == ["f(X)"]
    roles = {s.text: s.role for s in domain.statements}
    assert roles["flash(X,T+1) :- a(X,T)."] == Role.UNUSED


def test_a_choice_over_several_actions_is_one_choice_each_and_a_bound() -> None:
    domain = read_domain_text(
        HEAD + "{ a(X,T) : p(X); b(X,T) : p(X), f(X,T) } 1 :- time(T), T < timemax.\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T), not b(X,T).\n",
        "split.lp",
    )
    a, b = domain.actions
    assert (a.name, b.name) == ("a", "b")
    assert [str(p) for p in b.pre] == ["f(X)"] and not a.pre
    (choice,) = [s for s in domain.statements if s.role == Role.ACTION]
    assert choice.actions == ("a", "b")
    assert [str(r) for r in choice.extra][-1] == (
        ":- #count{ a(X) : a(X,T), p(X); b(X) : b(X,T), p(X), f(X,T) } > 1, time(T), T < timemax."
    )


def test_pooled_initial_state_and_goal() -> None:
    domain = read_domain_text(
        HEAD + "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n"
        "f((b;c),0).\n:- f((b;c),timemax).\n"
    )
    roles = [s.role for s in domain.statements if "(b;c)" in s.text]
    assert roles == ["initial", "goal"]


def test_statement_roles_of_saes() -> None:
    domain = load_domain(SAES)
    roles: dict[str, list[str]] = {}
    for s in domain.statements:
        roles.setdefault(s.role, []).append(s.text.split(":-")[0].strip())
    assert len(roles["action"]) == 4
    assert sorted(roles["frame"]) == [
        "free(G,T+1)",
        "grasped(G,L,T+1)",
        "hasAngle(L,A,T+1)",
        "in_centre(J,T+1)",
        "in_hand(L,T+1)",
    ]
    assert len(roles["effect"]) == 9
    assert len(roles["registry"]) == 6  # action/2 four times, turned/2 twice
    # one action per step, counted through the registry action/2
    assert roles["constraint"] == [""]
    assert roles["goal"] == [""]
    assert len(roles["static"]) == 4


# ---------------------------------------------------------------------------------------------
# bad input: one line, file:line:col, exit status 2

BAD = [
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax\nf(X,T+1) :- a(X,T).\n",
        EncodingSyntaxError,
        "bad.lp:4:1: syntax error, unexpected <IDENTIFIER>",
        id="syntax-error",
    ),
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax, f(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n"
        "h(X,T+1) :- f(X,T), time(T), T < timemax.\n",
        ClassificationError,
        "bad.lp:5:1: cannot classify this rule: it derives h/2 at T+1 without an action",
        id="unclassifiable-rule",
    ),
    pytest.param(
        "{ a(X,Y) } :- p(X), f(Y,T), time(T), T < timemax.\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax.\n",
        ClassificationError,
        "bad.lp:3:1: no actions: cannot find the time step of a(X,Y)",
        id="action-without-time",
    ),
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "g(X,T+1) :- a(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T), not g(X,T).\n",
        ClassificationError,
        "bad.lp:4:1: g/2 is derived at T+1 from a but has no frame rule",
        id="fluent-without-frame",
    ),
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, #count{ Y : a(Y,T) } > 2.\n",
        ClassificationError,
        "bad.lp:4:1: cannot read the frame exception 2 < #count{ Y : a(Y,T) }",
        id="frame-exception",
    ),
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "g(X,T+1) :- g(X,T), time(T), T < timemax.\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not g(X,T).\n",
        ClassificationError,
        "bad.lp:5:1: the frame of f waits on g(X,T), which is derived from the state",
        id="frame-waits-on-state",
    ),
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax, f(X,T-1).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n",
        ClassificationError,
        "bad.lp:3:1: this rule reads the state one step before the action (the action at t "
        "reads t-1), but the rule at bad.lp:4:1 reads it at the action's own step",
        id="two-time-conventions",
    ),
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "f(X,T+2) :- a(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax.\n",
        ClassificationError,
        "bad.lp:4:1: the effect f(X,T+2) of a must hold at T+1: an action at T reads",
        id="effect-two-steps-on",
    ),
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n"
        "g(T) ; h(T) :- a(_,T).\n",
        ClassificationError,
        "bad.lp:5:1: cannot read this rule: it uses a disjunctive head",
        id="disjunction-on-actions",
    ),
    pytest.param(
        "f(X,T+1) :- f(X,T), time(T), T < timemax.\n",
        ClassificationError,
        "bad.lp:2:1: no actions",
        id="no-actions",
    ),
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax.\n%@fluent g\n",
        ClassificationError,
        "bad.lp:4:2: %@fluent takes name/arity",
        id="directive-syntax",
    ),
    pytest.param(
        "%@frame f/2\n{ a(X,T) } :- p(X), time(T), T < timemax.\n",
        ClassificationError,
        "bad.lp:3:2: unknown directive %@frame",
        id="unknown-directive",
    ),
    pytest.param(
        "%@action go/2\n{ a(X,T) } :- p(X), time(T), T < timemax, f(X,T).\n"
        "f(X,T+1) :- f(X,T), time(T), T < timemax, not a(X,T).\n",
        ClassificationError,
        "bad.lp:3:2: %@action go/2: no choice rule chooses it",
        id="declared-action-without-choice",
    ),
    pytest.param(
        "{ a(X,T) } :- p(X), time(T), T < timemax, caf\u00e9(X).\n",
        EncodingSyntaxError,
        "bad.lp:3:46: unexpected character '\u00e9'",
        id="non-ascii",
    ),
]


def _bad_file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.lp"
    path.write_text(HEAD + text, encoding="utf-8")
    return path


@pytest.mark.parametrize(("text", "kind", "message"), BAD)
def test_bad_input_is_one_line_with_its_location(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    text: str,
    kind: type[MacrogenError],
    message: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    _bad_file(tmp_path, text)
    code, out, err = cli(capsys, "bad.lp")
    assert code == 2
    assert out == ""
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert re.match(r"bad\.lp:\d+:\d+: \S", lines[0]), err
    assert lines[0].startswith(message), err
    with pytest.raises(kind):
        load_domain("bad.lp")


def test_syntax_error_location_is_clingos(tmp_path: Path) -> None:
    path = _bad_file(tmp_path, "p(X) :- q(X) r(X).\n")
    with pytest.raises(EncodingSyntaxError) as info:
        load_domain(str(path))
    assert info.value.location is not None
    assert (info.value.location.line, info.value.location.column) == (3, 14)


def test_bad_input_through_the_installed_command(tmp_path: Path) -> None:
    path = _bad_file(
        tmp_path,
        "{ a(X,T) } :- p(X), time(T), T < timemax.\ng(X,T+1) :- a(X,T).\n:- g(X,T), p(X).\n",
    )
    done = subprocess.run(
        [sys.executable, "-m", "macrogen", "parse", str(path), "--json"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2
    # with --json the error is a JSON object on stdout too (tools that read stdout get one)
    assert json.loads(done.stdout)["status"] == "error"
    assert done.stderr.count("\n") == 1
    assert done.stderr.startswith(f"{path}:4:1: g/2 is derived at T+1 from a")


def test_missing_file_is_an_input_error(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = cli(capsys, "no/such/encoding.lp")
    assert code == 2
    assert len(err.splitlines()) == 1
    assert "no/such/encoding.lp" in err
    assert "Traceback" not in err


# ---------------------------------------------------------------------------------------------
# property: random encodings in the idioms read back into the schemas that built them

CONSTANTS = ("c0", "c1")
TYPES = ("t0", "t1", "t2")


@dataclass(frozen=True)
class GFluent:
    name: str
    arity: int  # without time
    # how its deletes are written: frame (exception list), aux (through an auxiliary), aux2
    # (through an auxiliary of an auxiliary), agg (#count{..} = 0), strongneg (-f(..,T+1)),
    # declared (%@fluent, no frame rule, never deleted)
    idiom: str
    tracked: tuple[int, ...]  # aux/agg/strongneg: the positions a delete binds


@dataclass(frozen=True)
class GAtom:
    pred: str
    args: tuple[str, ...]  # parameters, constants, "_" or local variables

    def text(self, *extra: str) -> str:
        args = (*self.args, *extra)
        return f"{self.pred}({','.join(args)})" if args else self.pred


@dataclass(frozen=True)
class GDelete:
    atom: GAtom  # parameters or "_"
    fixed: tuple[tuple[str, str], ...] = ()  # frame idiom: parameter = constant in the pattern
    guard: tuple[str, str] | None = None  # other idioms: a static type on a parameter

    def expected(self) -> str:
        cond = [f"{p} = {c}" for p, c in self.fixed]
        if self.guard is not None:
            cond.append(f"{self.guard[0]}({self.guard[1]})")
        return f"{self.atom.text()} : {', '.join(cond)}" if cond else self.atom.text()


@dataclass(frozen=True)
class GAction:
    name: str
    params: tuple[str, ...]
    types: tuple[str, ...]  # the static type of each parameter
    neq: tuple[tuple[str, str], ...]
    pre: tuple[GAtom, ...]  # may use the existential variable E1
    pre_neg: tuple[GAtom, ...]
    add: tuple[GAtom, ...]
    dels: tuple[GDelete, ...]
    cond: tuple[tuple[GAtom, GAtom], ...]  # (target, lookup) sharing the local variable
    local_var: str  # Y1, or E1 (clashing with the existential: renamed E1_1)
    blocked: tuple[str, GAtom] | None  # not blk(P,T) with blk(V1,T) :- lookup
    local: tuple[str, ...] | None  # the parameters an action-local constraint's helper checks
    local_type: str
    choice: str  # body, cond, bound


@dataclass(frozen=True)
class GDomain:
    fluents: tuple[GFluent, ...]
    actions: tuple[GAction, ...]
    bound: str  # lt (T < h), gt (h > T), le (T+1 <= h), time (time(T) only), time_facts
    horizon: str
    tvar: str
    registry: str | None
    concurrency: str  # none, registry, count, set
    directives: bool
    guard_effects: bool
    previous: bool  # effects and frames written from their later step: f(X,T) :- a(X,T-1)
    goal: bool
    initial: bool


def _term(params: tuple[str, ...]) -> st.SearchStrategy[str]:
    return st.sampled_from((*params, *CONSTANTS))


@st.composite
def _fluents(draw: st.DrawFn) -> tuple[GFluent, ...]:
    out = []
    for i in range(draw(st.integers(1, 4))):
        arity = draw(st.integers(0, 2))
        # the first fluent has a frame rule: something in the program says which step follows
        kinds = ("frame", "aux", "aux2", "agg", "strongneg", *(("declared",) if i else ()))
        idiom = draw(st.sampled_from(kinds))
        tracked = tuple(j for j in range(arity) if idiom in ("aux", "aux2") or draw(st.booleans()))
        out.append(GFluent(f"f{i}", arity, idiom, tracked))
    return tuple(out)


@st.composite
def _atom(draw: st.DrawFn, f: GFluent, params: tuple[str, ...]) -> GAtom:
    return GAtom(f.name, tuple(draw(_term(params)) for _ in range(f.arity)))


@st.composite
def _delete(draw: st.DrawFn, f: GFluent, params: tuple[str, ...]) -> GDelete | None:
    """A delete the fluent's idiom can state: distinct parameters or wildcards."""
    if f.idiom == "declared":
        return None
    if f.idiom == "frame":
        pool = list(params)
        args = []
        for _ in range(f.arity):
            if pool and draw(st.booleans()):
                p = draw(st.sampled_from(pool))
                pool.remove(p)
                args.append(p)
            else:
                args.append("_")
        fixed = tuple(
            (p, draw(st.sampled_from(CONSTANTS)))
            for p in params
            if p in pool and draw(st.booleans())
        )
        return GDelete(GAtom(f.name, tuple(args)), fixed=fixed)
    if len(f.tracked) > len(params):
        return None
    chosen = iter(draw(st.permutations(params))[: len(f.tracked)])
    atom = GAtom(f.name, tuple(next(chosen) if j in f.tracked else "_" for j in range(f.arity)))
    guard = None
    if params and draw(st.booleans()):
        guard = (draw(st.sampled_from(TYPES)), draw(st.sampled_from(params)))
    return GDelete(atom, guard=guard)


@st.composite
def _actions(draw: st.DrawFn, fl: tuple[GFluent, ...]) -> tuple[GAction, ...]:
    out = []
    with_args = [f for f in fl if f.arity >= 1]
    for i in range(draw(st.integers(1, 3))):
        k = draw(st.integers(0, 3))
        params = tuple(f"X{j + 1}" for j in range(k))
        atoms = st.sampled_from(fl).flatmap(lambda f, p=params: _atom(f, p))
        pre = draw(st.lists(atoms, max_size=3, unique=True))
        if pre and pre[0].args and draw(st.booleans()):  # an existential variable
            pre[0] = GAtom(pre[0].pred, ("E1", *pre[0].args[1:]))
        existential = any("E1" in p.args for p in pre)
        dels = draw(
            st.lists(st.sampled_from(fl).flatmap(lambda f, p=params: _delete(f, p)), max_size=3)
        )
        cond = []
        local_var = "E1" if existential and draw(st.booleans()) else "Y1"
        if with_args and draw(st.booleans()):
            target, lookup = draw(st.sampled_from(with_args)), draw(st.sampled_from(with_args))
            tpos = draw(st.integers(0, target.arity - 1))
            lpos = draw(st.integers(0, lookup.arity - 1))
            targs = tuple(
                local_var if j == tpos else draw(_term(params)) for j in range(target.arity)
            )
            largs = tuple(
                local_var if j == lpos else draw(_term(params)) for j in range(lookup.arity)
            )
            cond.append((GAtom(target.name, targs), GAtom(lookup.name, largs)))
        blocked = None
        if params and with_args and draw(st.booleans()):
            g = draw(st.sampled_from(with_args))
            rest = tuple(draw(st.sampled_from(CONSTANTS)) for _ in range(g.arity - 1))
            blocked = (draw(st.sampled_from(params)), GAtom(g.name, ("V1", *rest)))
        local = None
        if params and draw(st.booleans()):
            local = tuple(draw(st.lists(st.sampled_from(params), min_size=1, unique=True)))
        out.append(
            GAction(
                name=f"a{i}",
                params=params,
                types=tuple(draw(st.sampled_from(TYPES)) for _ in params),
                neq=((params[0], params[1]),) if k >= 2 and draw(st.booleans()) else (),
                pre=tuple(pre),
                pre_neg=tuple(draw(st.lists(atoms, max_size=2, unique=True))),
                add=tuple(draw(st.lists(atoms, max_size=3, unique=True))),
                dels=tuple(dict.fromkeys(d for d in dels if d is not None)),
                cond=tuple(cond),
                local_var=local_var,
                blocked=blocked,
                local=local,
                local_type=draw(st.sampled_from(TYPES)),
                choice=draw(st.sampled_from(("body", "cond", "bound"))),
            )
        )
    return tuple(out)


@st.composite
def domains(draw: st.DrawFn) -> GDomain:
    fl = draw(_fluents())
    return GDomain(
        fluents=fl,
        actions=draw(_actions(fl)),
        bound=draw(st.sampled_from(("lt", "gt", "le", "time", "time_facts"))),
        horizon=draw(st.sampled_from(("timemax", "horizon", "last"))),
        tvar=draw(st.sampled_from(("T", "S", "Step"))),
        registry=draw(st.sampled_from((None, "action", "did"))),
        concurrency=draw(st.sampled_from(("none", "registry", "count", "set"))),
        directives=draw(st.booleans()),
        guard_effects=draw(st.booleans()),
        previous=draw(st.booleans()),
        goal=draw(st.booleans()),
        initial=draw(st.booleans()),
    )


def _fluent(d: GDomain, name: str) -> GFluent:
    return next(f for f in d.fluents if f.name == name)


def _guard(d: GDomain, t: str) -> list[str]:
    h = d.horizon
    return {
        "lt": [f"time({t})", f"{t} < {h}"],
        "gt": [f"{h} > {t}", f"time({t})"],
        "le": [f"time({t})", f"{t}+1 <= {h}"],
    }.get(d.bound, [f"time({t})"])


def _steps(d: GDomain) -> tuple[str, str]:
    """How an effect or frame rule writes the step and the next one."""
    return (f"{d.tvar}-1", d.tvar) if d.previous else (d.tvar, f"{d.tvar}+1")


def _render_action(d: GDomain, a: GAction, rules: list[str]) -> None:
    t, _ = d.tvar, f"{d.tvar}+1"
    now, t1 = _steps(d)
    me = GAtom(a.name, a.params).text(t)
    at_now = GAtom(a.name, a.params).text(now)
    term = GAtom(a.name, a.params).text()
    types = [f"{ty}({p})" for p, ty in zip(a.params, a.types, strict=True)]
    neq = [f"{x} != {y}" for x, y in a.neq]
    pre = [p.text(t) for p in a.pre] + [f"not {p.text(t)}" for p in a.pre_neg]
    if a.blocked is not None:
        pre.append(f"not blk_{a.name}({a.blocked[0]},{t})")
        rules.append(f"blk_{a.name}(V1,{t}) :- {a.blocked[1].text(t)}.")
    if a.choice == "body":
        rules.append(f"{{ {me} }} :- {', '.join([*types, *_guard(d, t), *pre, *neq])}.")
    else:
        cond = [*types, *pre, *neq]
        element = f"{me} : {', '.join(cond)}" if cond else me
        upper = " 1" if a.choice == "bound" else ""
        rules.append(f"{{ {element} }}{upper} :- {', '.join(_guard(d, t))}.")
    extra = [f"{now} < {d.horizon}"] if d.guard_effects and d.bound in ("lt", "le") else []
    for x in a.add:
        rules.append(f"{x.text(t1)} :- {', '.join([at_now, *extra])}.")
    for target, lookup in a.cond:
        rules.append(f"{target.text(t1)} :- {at_now}, {lookup.text(now)}.")
    for x in a.dels:
        f = _fluent(d, x.atom.pred)
        kept = tuple(x.atom.args[j] for j in f.tracked)
        body = [me] + ([f"{x.guard[0]}({x.guard[1]})"] if x.guard else [])
        if f.idiom in ("aux", "aux2"):
            name = f"del_{f.name}" if f.idiom == "aux" else f"del0_{f.name}"
            rules.append(f"{GAtom(name, kept).text(t)} :- {', '.join(body)}.")
        elif f.idiom == "agg":
            rules.append(f"chg_{f.name}({','.join((t, *kept, term))}) :- {', '.join(body)}.")
        elif f.idiom == "strongneg":
            args = tuple(x.atom.args[j] if j in f.tracked else f"Q{j + 1}" for j in range(f.arity))
            body[0] = at_now
            if len(f.tracked) < f.arity:  # delete whatever holds
                body.insert(1, GAtom(f.name, args).text(now))
            rules.append(f"-{GAtom(f.name, args).text(t1)} :- {', '.join(body)}.")
    if a.local is not None:
        ok = GAtom(f"ok_{a.name}", a.local).text(t)
        rules.append(f"{ok} :- {me}, {a.local_type}({a.local[0]}).")
        rules.append(f":- {me}, not {ok}.")
    if d.registry:
        rules.append(f"{d.registry}({t}, {term}) :- {me}.")


def _render_fluent(d: GDomain, f: GFluent, rules: list[str]) -> None:
    t, t1 = _steps(d)
    vs = tuple(f"V{j + 1}" for j in range(f.arity))
    now, nxt = GAtom(f.name, vs).text(t), GAtom(f.name, vs).text(t1)
    body = [now, *_guard(d, t)]
    deleters = [(a, x) for a in d.actions for x in a.dels if x.atom.pred == f.name]
    kept = tuple(vs[j] for j in f.tracked)
    if f.idiom == "frame":
        for a, x in deleters:
            fixed = dict(x.fixed)
            pattern = [
                vs[x.atom.args.index(p)] if p in x.atom.args else fixed.get(p, "_")
                for p in a.params
            ]
            body.append(f"not {GAtom(a.name, tuple(pattern)).text(t)}")
    elif deleters and f.idiom in ("aux", "aux2"):
        body.append(f"not {GAtom(f'del_{f.name}', kept).text(t)}")
        if f.idiom == "aux2":
            ws = tuple(f"W{j + 1}" for j in range(len(kept)))
            nested = GAtom(f"del0_{f.name}", ws).text(t)
            rules.append(f"{GAtom(f'del_{f.name}', ws).text(t)} :- {nested}.")
    elif deleters and f.idiom == "agg":
        body.append(f"#count{{ Z : chg_{f.name}({','.join((t, *kept, 'Z'))}) }} = 0")
    elif deleters and f.idiom == "strongneg":
        body.append(f"not -{nxt}")
    if f.idiom != "declared":
        rules.append(f"{nxt} :- {', '.join(body)}.")
    if d.goal and d.bound != "time":
        rules.append(
            f":- {GAtom(f'goal_{f.name}', vs).text()}, not {GAtom(f.name, vs).text(d.horizon)}."
        )
    if d.initial:
        rules.append(f"{GAtom(f.name, CONSTANTS[: f.arity]).text('0')}.")


def render(d: GDomain, shuffle: random.Random | None = None) -> str:
    """The encoding as ASP text, rules in any order."""
    t = d.tvar
    head: list[str] = []
    rules: list[str] = []
    if d.bound != "time":
        head += [f"#const {d.horizon} = 3.", f"time(0..{d.horizon})."]
    for f in d.fluents:
        if f.idiom == "declared" or d.directives:
            head.append(f"%@fluent {f.name}/{f.arity + 1}")
    if d.directives:
        head += [f"%@action {a.name}/{len(a.params) + 1}" for a in d.actions]
        head.append(f"%@static {TYPES[0]}/1")
    for a in d.actions:
        _render_action(d, a, rules)
    for f in d.fluents:
        _render_fluent(d, f, rules)
    if d.concurrency == "registry" and d.registry:
        rules.append(f":- time({t}), #count{{ A : {d.registry}({t},A) }} > 1.")
    elif d.concurrency == "count":
        elems = "; ".join(
            f"{','.join((a.name, *a.params))} : {GAtom(a.name, a.params).text(t)}"
            for a in d.actions
        )
        rules.append(f":- time({t}), #count{{ {elems} }} > 1.")
    elif d.concurrency == "set":
        elems = "; ".join(GAtom(a.name, ("_",) * len(a.params)).text(t) for a in d.actions)
        rules.append(f":- time({t}), 2 {{ {elems} }}.")
    if shuffle is not None:
        shuffle.shuffle(rules)
    return "\n".join([*head, *rules]) + "\n"


def expected(d: GDomain) -> dict[str, Any]:
    """What ``macrogen parse --json`` should say (lists sorted, no locations)."""
    actions = []
    for a in d.actions:
        me = GAtom(a.name, a.params).text()
        static = [f"{ty}({p})" for p, ty in zip(a.params, a.types, strict=True)]
        static += [f"{x} != {y}" for x, y in a.neq]
        registry = []
        for x in a.dels:
            f = _fluent(d, x.atom.pred)
            kept = tuple(x.atom.args[j] for j in f.tracked)
            guard = [f"{x.guard[0]}({x.guard[1]})"] if x.guard else []
            body = ", ".join([me, *guard])
            if f.idiom in ("aux", "aux2"):
                name = f"del_{f.name}" if f.idiom == "aux" else f"del0_{f.name}"
                registry.append(f"{GAtom(name, kept).text()} :- {body}.")
            elif f.idiom == "agg":
                registry.append(f"chg_{f.name}({','.join((*kept, me))}) :- {body}.")
        if d.registry:
            registry.append(f"{d.registry}({me}) :- {me}.")
        constraints = []
        if a.local is not None:
            ok = GAtom(f"ok_{a.name}", a.local).text()
            constraints.append(
                {
                    "constraint": f":- {me}, not {ok}.",
                    "helpers": [f"{ok} :- {me}, {a.local_type}({a.local[0]})."],
                }
            )
        pre_neg = [x.text() for x in a.pre_neg]
        if a.blocked is not None:
            pre_neg.append(f"blk_{a.name}({a.blocked[0]})")
        renamed = "E1_1" if a.local_var == "E1" else a.local_var  # the choice rule's E1

        def local(atom: GAtom, renamed: str = renamed, var: str = a.local_var) -> str:
            return GAtom(atom.pred, tuple(renamed if x == var else x for x in atom.args)).text()

        actions.append(
            {
                "name": a.name,
                "params": list(a.params),
                "static": sorted(set(static)),
                "pre": sorted({x.text() for x in a.pre}),
                "pre_neg": sorted(set(pre_neg)),
                "add": sorted(x.text() for x in a.add),
                "del": sorted(x.expected() for x in a.dels),
                "conditional": sorted(f"{local(x)} : {local(y)}" for x, y in a.cond),
                "constraints": constraints,
                "registry": sorted(registry),
            }
        )
    statics = {ty for a in d.actions for ty in a.types}
    statics |= {a.local_type for a in d.actions if a.local is not None}
    statics |= {x.guard[0] for a in d.actions for x in a.dels if x.guard}
    if d.directives:
        statics.add(TYPES[0])
    signatures = {f"{s}/1" for s in statics}
    if d.goal and d.bound != "time":
        signatures |= {f"goal_{f.name}/{f.arity}" for f in d.fluents}
    aux = {f"{d.registry}/2"} if d.registry else set()
    for f in d.fluents:
        if any(x.atom.pred == f.name for a in d.actions for x in a.dels):
            n = len(f.tracked)
            aux |= {
                "aux": {f"del_{f.name}/{n + 1}"},
                "aux2": {f"del_{f.name}/{n + 1}", f"del0_{f.name}/{n + 1}"},
                "agg": {f"chg_{f.name}/{n + 2}"},
            }.get(f.idiom, set())
    for a in d.actions:
        if a.local is not None:
            aux.add(f"ok_{a.name}/{len(a.local) + 1}")
        if a.blocked is not None:
            aux.add(f"blk_{a.name}/2")
    return {
        "actions": sorted(actions, key=lambda x: x["name"]),
        "fluents": sorted(f"{f.name}/{f.arity + 1}" for f in d.fluents),
        "statics": sorted(signatures),
        "auxiliaries": sorted(aux),
        "horizon": None if d.bound == "time" else d.horizon,
    }


def normalised(data: dict[str, Any]) -> dict[str, Any]:
    """``macrogen parse --json`` output with its lists sorted, as :func:`expected` has them."""
    actions = [
        {
            "name": a["name"],
            "params": a["params"],
            **{k: sorted(set(a[k])) for k in ("static", "pre", "pre_neg")},
            **{k: sorted(a[k]) for k in ("add", "del", "conditional", "registry")},
            "constraints": [
                {"constraint": c["constraint"], "helpers": c["helpers"]} for c in a["constraints"]
            ],
        }
        for a in data["actions"]
    ]
    return {
        "actions": sorted(actions, key=lambda x: x["name"]),
        **{k: data[k] for k in ("fluents", "statics", "auxiliaries", "horizon")},
    }


@settings(FAST, max_examples=250)
@given(domains(), st.randoms(use_true_random=False))
def test_random_encodings_read_back_into_their_schemas(d: GDomain, rnd: random.Random) -> None:
    text = render(d, rnd)
    domain = read_domain_text(text, "generated.lp")
    assert normalised(domain_json(domain)) == expected(d), text


@settings(FAST, max_examples=25)
@given(domains())
def test_generated_encodings_are_clingo_programs(d: GDomain) -> None:
    """The generator writes real programs: safe rules that ground and solve."""
    ctl = clingo.Control(["--warn=none"])
    facts = "".join(f"{ty}(c0). {ty}(c1).\n" for ty in TYPES)
    consts = "" if d.bound != "time" else "time(0..2).\n"
    ctl.add("base", [], render(d) + facts + consts)
    ctl.ground([("base", [])])
    assert ctl.solve().satisfiable


# ---------------------------------------------------------------------------------------------
# property: nothing but macrogen's own errors, whatever the input

SOURCES = [p.read_text() for p in ENCODINGS] + [multishot_text(p) for p in ENCODINGS]
_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_']*|\d+|:-|\.\.|!=|<=|>=|#\w+|\S")
_INSERTS = [
    "T",
    "T+1",
    "not ",
    "-",
    ",",
    "_",
    "0",
    "timemax",
    "(",
    ")",
    "{",
    "}",
    ";",
    "#count{X:p(X)}",
    ":-",
    "\u00e9",
    '"\u00e9"',
    "%@action a/2\n",
    "%@fluent f/1\n",
    "%@static hasAngle/3\n",
    "%@action in_hand/2\n",
    "#program step(t).\n",
    "#external query(t).\n",
    "-hasAngle(L,A,T+1) :- changeAngle(L,L2,J,A,A2,G1,G2,T).\n",
    "{ x(T) ; y(T) } :- time(T).\n",
    "p(1;2,T) :- time(T).\n",
]


@st.composite
def mutated(draw: st.DrawFn) -> str:
    text = draw(st.sampled_from(SOURCES))
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["delete", "swap", "drop", "replace", "insert"]))
        tokens = list(_TOKEN.finditer(text))
        if kind == "delete" and text:
            i = draw(st.integers(0, len(text) - 1))
            text = text[:i] + text[i + draw(st.integers(1, 5)) :]
        elif kind == "swap" and len(tokens) > 2:
            a, b = sorted(
                draw(st.lists(st.sampled_from(tokens), min_size=2, max_size=2)),
                key=lambda m: m.start(),
            )
            if a.end() <= b.start():
                text = (
                    text[: a.start()]
                    + b.group()
                    + text[a.end() : b.start()]
                    + a.group()
                    + text[b.end() :]
                )
        elif kind == "drop":
            rules = text.split(".\n")
            if len(rules) > 1:
                del rules[draw(st.integers(0, len(rules) - 1))]
            text = ".\n".join(rules)
        elif kind == "replace" and tokens:
            a, b = draw(st.sampled_from(tokens)), draw(st.sampled_from(tokens))
            text = text[: a.start()] + b.group() + text[a.end() :]
        elif kind == "insert":
            i = draw(st.integers(0, len(text)))
            text = text[:i] + draw(st.sampled_from(_INSERTS)) + text[i:]
    return text


def _only_macrogen_errors(text: str) -> None:
    try:
        domain = read_domain_text(text, "mutant.lp")
    except MacrogenError as err:
        assert err.location is not None
        for problem in getattr(err, "problems", (err,)):  # several problems: a line each
            assert problem.location is not None and "\n" not in str(problem)
    else:
        domain_json(domain)
        dependency_graph(domain)


@settings(FAST, max_examples=300)
@given(mutated())
def test_mutated_encodings_raise_only_macrogen_errors(text: str) -> None:
    _only_macrogen_errors(text)


@settings(FAST, max_examples=150)
@given(st.text(max_size=200) | st.text(alphabet=":-(){},;.TXf_01+<= \n%@#notime", max_size=120))
def test_random_text_raises_only_macrogen_errors(text: str) -> None:
    _only_macrogen_errors(text)


@settings(FAST, max_examples=100)
@given(domains(), st.data())
def test_generated_encodings_without_a_rule_raise_only_macrogen_errors(
    d: GDomain, data: st.DataObject
) -> None:
    lines = render(d).splitlines()
    drop = data.draw(st.integers(0, len(lines) - 1))
    _only_macrogen_errors("\n".join(lines[:drop] + lines[drop + 1 :]))


@pytest.mark.parametrize(
    "encoding",
    [
        "encodings/base/saes.lp",
        "encodings/base/standard.lp",
        "encodings/generated/maes.lp",
        "encodings/generated/maes.incremental.lp",
    ],
)
def test_the_light_split_by_time_is_the_readers(encoding: str, tmp_path: Path) -> None:
    # the split the checker uses for an encoding the reader refuses (time model only) is the
    # one the reader's roles give, where the reader can read it
    from macrogen.domains import articulated as A
    from macrogen.parse.phases import domain_parts, program_parts
    from macrogen.plan import load_program

    ((_, inst),) = A.generate("extended", [3], [4], 1, 2)
    path = tmp_path / "i.lp"
    path.write_text(A.write_instance(inst))
    root = Path(__file__).resolve().parent.parent
    program = load_program(str(root / encoding), [str(path)])
    light = program_parts(program.parsed, program.tm, set(program.encoding_files))
    read = domain_parts(load_domain(str(root / encoding)))
    assert light == read
    assert ":-" in read.goal  # the goal is a constraint at the horizon


def test_constraints_of_no_single_action_are_listed(capsys: pytest.CaptureFixture[str]) -> None:
    """Found by a probe: a constraint over a registered auxiliary (asprilo's `move/3`)
    applied when planning but showed nowhere in `parse`."""
    from macrogen.cli import main

    saes = str(REPO / "encodings/base/saes.lp")
    assert main(["parse", saes, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    (c,) = data["constraints"]
    assert c["constraint"] == ":- time(T), #count{ X : action(T,X) } > 1."
    assert c["location"].endswith("saes.lp:86:1")
    assert main(["parse", saes]) == 0
    assert "constraints  :- time(T), #count{ X : action(T,X) } > 1." in capsys.readouterr().out


def test_a_constraint_of_an_action_on_the_next_state_is_refused_as_such() -> None:
    """Found by a probe: `:- g(T+1), a(X,T), not g(T).` was refused as "an effect's
    condition", though the rule is a constraint."""
    text = (
        "#const n=2.\ntime(0..n).\n{ a(X,T) } :- p(X), time(T), T < n.\n"
        "g(T+1) :- a(X,T).\ng(T+1) :- g(T), time(T), T < n.\n"
        ":- g(T+1), a(X,T), not g(T).\n"
    )
    with pytest.raises(ClassificationError, match=r"a constraint of the action reads g\(T\+1\)"):
        read_domain_text(text, "next.lp")
