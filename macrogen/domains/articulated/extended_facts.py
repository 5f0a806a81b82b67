"""The extended model's own facts: joints, connections, grippers, the grasps and the centre.

In: the :class:`~.facts.Facts` of a file and its number of links (None when unknown). Out:
the centred joint and the grasps ``(gripper, link)`` at time 0; problems go to
``facts.problems``. The published format has both grippers free at time 0; a state observed in
the middle of a session (both grippers holding the links of the centred joint) is written with
``grasped(G,L,0)`` and ``in_hand(L,0)``, and ``free(G,0)`` for the grippers that hold nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

from macrogen.domains.articulated.facts import Facts, exact
from macrogen.domains.articulated.instance import GRIPPERS, _Args, grasp_problem


@dataclass
class Structure:
    """What :func:`extended_state` found; :meth:`finish` checks the centre (after the goals,
    as the reader always did) and the grasps against it."""

    facts: Facts
    links: int | None
    grasped: tuple[tuple[int, int], ...] | None

    def finish(self) -> tuple[int | None, tuple[tuple[int, int], ...]]:
        centre = _centre(self.facts, self.links)
        grasped = self.grasped or ()
        if self.links is not None and self.grasped is not None:
            reason = grasp_problem(self.links, centre, grasped)
            if reason is not None:
                first = ("grasped", (grasped[0][0], grasped[0][1], 0))
                self.facts.problem(reason, *first)
        return centre, grasped


def extended_state(facts: Facts, links: int | None) -> Structure:
    """Check joints, connections, grippers, grasps and free grippers (in this order)."""
    if links is not None:
        found = [j for (j,) in facts.get("joint", 1)]
        if found != list(range(1, links)):
            extra = [j for j in found if not 1 <= j < links]
            detail = "".join(
                f"; joint {j} would join links {j} and {j + 1}, but there are {links} links"
                for j in extra
            )
            message = f"joint/1 must be joint(1..{links - 1}) for {links} links{detail}"
            facts.problem(message, *(("joint", (extra[0],)) if extra else ()))
        pairs = {(j, j) for j in range(1, links)} | {(j, j + 1) for j in range(1, links)}
        exact(facts, "connected", pairs, "connected(J,J) and connected(J,J+1)")
    exact(facts, "gripper", {(g,) for g in GRIPPERS}, "the grippers 0 and 1, no more, no fewer")
    grasped = _grasps(facts, links)
    holding = {g for g, _ in grasped or ()}
    free = {(g, 0) for g in GRIPPERS if g not in holding}
    what = (
        "both grippers free at time 0" if not holding else "free(G,0) for a gripper holding nothing"
    )
    exact(facts, "free", free, what, arity=2)
    return Structure(facts, links, grasped)


def _at_zero(facts: Facts, name: str, fact: _Args) -> bool:
    if fact[-1] != 0:
        call = f"{name}({','.join(map(str, fact))})"
        facts.problem(f"{call}: an instance gives the state at time 0", name, fact)
        return False
    return True


def _grasps(facts: Facts, links: int | None) -> tuple[tuple[int, int], ...] | None:
    """The pairs of ``grasped(G,L,0)``, checked against ``in_hand(L,0)``; None on a problem."""
    before = len(facts.problems)
    pairs = []
    for fact in facts.get("grasped", 3):
        gripper, link, _time = fact
        if not _at_zero(facts, "grasped", fact):
            continue
        if gripper not in GRIPPERS:
            facts.problem(
                f"grasped({gripper},{link},0): {gripper} is not a gripper", "grasped", fact
            )
        elif links is not None and not 1 <= link <= links:
            facts.problem(
                f"grasped({gripper},{link},0): {link} is not a link 1..{links}", "grasped", fact
            )
        else:
            pairs.append((gripper, link))
    held = {link for _, link in pairs}
    in_hand = set()
    for fact in facts.get("in_hand", 2):
        if _at_zero(facts, "in_hand", fact):
            in_hand.add(fact[0])
            if fact[0] not in held:
                facts.problem(
                    f"in_hand({fact[0]},0), but no grasped(G,{fact[0]},0): link {fact[0]} "
                    "is in hand only when a gripper holds it",
                    "in_hand",
                    fact,
                )
    for gripper, link in pairs:
        if link not in in_hand:
            facts.problem(
                f"grasped({gripper},{link},0) without in_hand({link},0)",
                "grasped",
                (gripper, link, 0),
            )
    return tuple(sorted(pairs)) if len(facts.problems) == before else None


def _centre(facts: Facts, links: int | None) -> int | None:
    found = facts.get("in_centre", 2)
    valid = []
    for fact in found:
        joint, _time = fact
        if not _at_zero(facts, "in_centre", fact):
            continue
        if links is not None and not 1 <= joint < links:
            facts.problem(f"in_centre({joint},0): {joint} is not a joint", "in_centre", fact)
            continue
        valid.append(fact)
    if len(valid) > 1:
        first, *others = facts.in_file_order("in_centre", valid)
        for other in others:
            facts.problem(
                f"two joints in the centre at time 0, {first[0]} and {other[0]}",
                "in_centre",
                other,
            )
    return valid[0][0] if len(valid) == 1 else None
