"""Reading and writing instance files (the published layout).

In: a path or a text (and, to check it as one model, the model). Out: an
:data:`~.instance.Instance`, or every problem of the file; and back, the text of an instance.
"""

from __future__ import annotations

from pathlib import Path

from macrogen.domains import Problem
from macrogen.domains.articulated.facts import Facts
from macrogen.domains.articulated.instance import Instance, Model, SimpleInstance
from macrogen.domains.articulated.program import _Program
from macrogen.domains.articulated.reader import read_facts
from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import read_text


def read_instance(path: str | Path) -> Instance:
    """Read an instance file of either model; raise :class:`InputError` with a location.

    The file is grounded by clingo, so it may use anything clingo reads in facts (intervals,
    pools, ``#const``). Goals may be ``goal(L,A).`` facts or, as in some published files,
    constraints ``:- not hasAngle(L,A,timemax).``. The error is the first of
    :func:`check_text`'s problems.
    """
    text = read_text(path, "instance file")
    return parse_instance(text, str(path))


def parse_instance(text: str, file: str = "<string>") -> Instance:
    """Read the text of an instance; ``file`` names it in error messages."""
    inst, problems = check_text(text, file)
    if problems:
        raise InputError(problems[0].message, problems[0].location)
    assert inst is not None
    return inst


def check_text(
    text: str, file: str = "<string>", model: Model | None = None
) -> tuple[Instance | None, list[Problem]]:
    """Every problem of an instance's text, in the order of the checks, and the instance when
    there is none. A syntax or grounding error is the only problem reported (clingo stops
    there); everything else is checked as far as what it needs is known."""
    try:
        program = _Program.parse(text, file)
        atoms = program.ground()
    except InputError as err:
        return None, [Problem(err.location or SourceLocation(file), err.message, unreadable=True)]
    problems = list(program.problems)
    inst = read_facts(Facts(program, atoms, problems), model)
    return (None if problems else inst), problems


def write_instance(inst: Instance) -> str:
    """The instance in the published layout (the fact order and spelling of docs/domain.md).

    A state held in the middle of a session (``grasped``) is written with ``grasped(G,L,0)``
    and ``in_hand(L,0)`` after the centre, and ``free(G,0)`` only for a gripper holding nothing.
    """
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
        holding = {gripper for gripper, _ in inst.grasped}
        free = " ".join(f"free({g},0)." for g in (0, 1) if g not in holding)
        lines += [
            "gripper(0). gripper(1).",
            f"link(1..{inst.links}).",
            f"joint(1..{inst.links - 1}).",
        ]
        lines += [free] if free else []
        if inst.centre is not None:
            lines.append(f"in_centre({inst.centre},0).")
        lines += [f"grasped({g},{link},0). in_hand({link},0)." for g, link in inst.grasped]
        lines += initial
        lines += [f"connected({j},{j}). connected({j},{j + 1})." for j in inst.joints]
    lines += goals
    return "\n".join(lines) + "\n"
