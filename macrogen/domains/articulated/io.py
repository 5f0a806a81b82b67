"""Reading and writing instance files (the published layout).

In: a path or a text. Out: an :data:`~.instance.Instance`; and back, the text of one.
"""

from __future__ import annotations

from pathlib import Path

from macrogen.domains.articulated.instance import Instance, SimpleInstance
from macrogen.domains.articulated.program import _Program
from macrogen.domains.articulated.reader import _Reader
from macrogen.fileio import read_text


def read_instance(path: str | Path) -> Instance:
    """Read an instance file of either model; raise :class:`InputError` with a location.

    The file is grounded by clingo, so it may use anything clingo reads in facts (intervals,
    pools, ``#const``). Goals may be ``goal(L,A).`` facts or, as in some published files,
    constraints ``:- not hasAngle(L,A,timemax).``.
    """
    text = read_text(path, "instance file")
    return parse_instance(text, str(path))


def parse_instance(text: str, file: str = "<string>") -> Instance:
    """Read the text of an instance; ``file`` names it in error messages."""
    program = _Program.parse(text, file)
    facts = program.ground()
    return _Reader(program, facts).instance()


def write_instance(inst: Instance) -> str:
    """The instance in the published layout (the fact order and spelling of docs/domain.md)."""
    lines = [
        " ".join(f"angles({a})." for a in inst.angles),
        f"#const granularity = {inst.granularity} .",
        f"#const timemax = {inst.timemax} .",
        "time(0..timemax).",
    ]
    initial = [f"hasAngle({link},{a},0)." for link, a in enumerate(inst.initial, start=1)]
    goals = [f"goal({link},{a})." for link, a in enumerate(inst.goal, start=1) if a is not None]
    if isinstance(inst, SimpleInstance):
        lines.append(f"joint(1..{inst.links}).")
        lines += initial
        lines += [f"isLinked({j},{j + 1})." for j in range(1, inst.links)]
    else:
        lines += [
            "gripper(0). gripper(1).",
            f"link(1..{inst.links}).",
            f"joint(1..{inst.links - 1}).",
            "free(0,0). free(1,0).",
        ]
        if inst.centre is not None:
            lines.append(f"in_centre({inst.centre},0).")
        lines += initial
        lines += [f"connected({j},{j}). connected({j},{j + 1})." for j in inst.joints]
    lines += goals
    return "\n".join(lines) + "\n"
