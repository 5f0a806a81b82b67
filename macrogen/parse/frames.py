"""Frame rules: ``f(X,T+1) :- f(X,T), <exceptions>``, one per fluent.

A fluent is a predicate that persists by such a rule; the rule's exceptions are where its
deletes are written (:mod:`macrogen.parse.deletes` reads them per action).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from macrogen.errors import ClassificationError
from macrogen.model import POS, Atom, BodyLit, Lit, Role, Rule, Term, Var
from macrogen.parse.reading import Reading, Rul
from macrogen.timing import Key, key
from macrogen.walk import rename_rule


@dataclass
class Frame:
    fluent: Key
    rule: Rul
    args: tuple[Term, ...]  # the fluent's arguments (without time) in the frame rule
    exceptions: list[BodyLit] = field(default_factory=list)


def find_frames(rd: Reading) -> list[Frame]:
    frames: list[Frame] = []
    for r in rd.rules:
        frame = _frame_of(rd, r)
        if frame is None:
            continue
        for other in frames:
            if other.fluent == frame.fluent and _exceptions(other) != _exceptions(frame):
                raise ClassificationError(
                    f"{frame.fluent[0]}/{frame.fluent[1]} has a second frame rule with other "
                    f"exceptions (the first is at {other.rule.location}): what one of them "
                    "stops, the other carries over; write one frame rule per fluent",
                    r.location,
                )
        frames.append(frame)
        rd.set_role(r, Role.FRAME, fluent=frame.fluent)
    return frames


def _frame_of(rd: Reading, r: Rul) -> Frame | None:
    head = r.rule.head
    if not isinstance(head, Atom) or head.neg or not rd.is_timed(head):
        return None
    if rd.offset(head) != 1 or rd.is_action(head):
        return None
    inert = [
        b
        for b in r.rule.body
        if isinstance(b, Lit)
        and b.sign == POS
        and b.atom.pred == head.pred
        and len(b.atom.args) == len(head.args)
        and not b.atom.neg
        and rd.offset(b.atom) == 0
        and rd.untime(b.atom).args == rd.untime(head).args
    ]
    if not inert:
        return None
    if any(isinstance(b, Lit) and b.sign == POS and rd.is_action(b.atom) for b in r.rule.body):
        return None  # an effect that reads its own fluent, not a frame
    frame = Frame(key(head), r, rd.untime(head).args)
    for b in r.rule.body:
        if b is inert[0] or rd.is_scaffolding(b):
            continue
        if isinstance(b, Lit) and b.sign == POS and not rd.is_timed(b.atom):
            continue  # a static guard such as ball(B)
        frame.exceptions.append(b)
    return frame


def _exceptions(frame: Frame) -> set[str]:
    """A frame's exceptions, written in the variables of its fluent's arguments."""
    names = {
        a.name: f"V{i}" for i, a in enumerate(frame.args) if isinstance(a, Var) and not a.is_wild
    }
    rule = rename_rule(Rule(None, tuple(frame.exceptions)), names)
    return {str(b) for b in rule.body}
