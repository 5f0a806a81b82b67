"""The checks of an instance's facts, and the instance they describe.

In: the :class:`~.facts.Facts` of a file, and the model to check it as (None: the model its
facts show). Out: the :data:`~.instance.Instance`, or None; every problem found goes to
``facts.problems``, each at the place of the fact or definition at fault (the file alone for
something missing), in the order of the checks: the checks go on after a problem wherever
what they need is known, so that one pass finds all of them.
"""

from __future__ import annotations

import clingo

from macrogen.domains.articulated.extended_facts import extended_state
from macrogen.domains.articulated.facts import Facts, exact
from macrogen.domains.articulated.instance import (
    ExtendedInstance,
    Instance,
    Model,
    SimpleInstance,
    _Args,
)
from macrogen.domains.articulated.program import _call

_SIMPLE_PREDICATES = {
    ("angles", 1),
    ("time", 1),
    ("joint", 1),
    ("hasAngle", 3),
    ("isLinked", 2),
    ("goal", 2),
}
_EXTENDED_PREDICATES = {
    ("angles", 1),
    ("time", 1),
    ("gripper", 1),
    ("link", 1),
    ("joint", 1),
    ("free", 2),
    ("in_centre", 2),
    ("grasped", 3),
    ("in_hand", 2),
    ("hasAngle", 3),
    ("connected", 2),
    ("goal", 2),
}


def read_facts(facts: Facts, model: Model | None = None) -> Instance | None:
    """Check the facts as an instance of ``model``; the instance when no problem was found."""
    before = len(facts.problems)
    chosen = _model(facts, model)
    if chosen is None:
        return None
    known = _SIMPLE_PREDICATES if chosen == "simple" else _EXTENDED_PREDICATES
    for (name, arity), found in sorted(facts.facts.items()):
        if (name, arity) not in known:
            facts.problem(
                f"unexpected fact {name}/{arity} in an instance of the {chosen} model",
                name,
                sorted(found)[0],
            )
    angles = _angles(facts)
    timemax = _timemax(facts)
    if chosen == "simple":
        links = numbered(facts, "joint", "links")
        if links is not None:
            exact(
                facts, "isLinked", {(j, j + 1) for j in range(1, links)}, "isLinked(J,J+1), J < N"
            )
        initial, goal = _initial(facts, links, angles), _goal(facts, links, angles)
        if len(facts.problems) > before or links is None or angles is None:
            return None
        assert initial is not None and timemax is not None
        return SimpleInstance(links, len(angles), initial, goal, timemax)
    links = numbered(facts, "link", "links")
    state = extended_state(facts, links)
    initial, goal = _initial(facts, links, angles), _goal(facts, links, angles)
    centre, grasped = state.finish()
    if len(facts.problems) > before or links is None or angles is None:
        return None
    assert initial is not None and timemax is not None
    return ExtendedInstance(links, len(angles), initial, goal, centre, timemax, grasped)


def _model(facts: Facts, model: Model | None) -> Model | None:
    simple = bool(facts.get("isLinked", 2))
    extended = bool(facts.get("gripper", 1) or facts.get("connected", 2))
    if model is not None:
        if (model == "simple" and extended and not simple) or (
            model == "extended" and simple and not extended
        ):
            other = "extended" if model == "simple" else "simple"
            facts.problem(f"the file is an instance of the {other} model, not of the {model} one")
        return model
    if simple and extended:
        facts.problem(
            "the file mixes the simple model (isLinked/2) and the extended one "
            "(gripper/1, connected/2)"
        )
        return None
    if not simple and not extended:
        facts.problem(
            "not an articulated-object instance: no isLinked/2 facts (simple model) and "
            "no gripper/1 or connected/2 facts (extended model)"
        )
        return None
    return "simple" if simple else "extended"


def _constant(facts: Facts, name: str) -> int | None:
    sym = facts.constants.get(name)
    if sym is None or (sym.type == clingo.SymbolType.Function and sym.name == name):
        facts.problem(f"no #const {name} (the published format has '#const {name} = ...')")
        return None
    if sym.type != clingo.SymbolType.Number:
        facts.problem_at(f"#const {name} must be an integer, not {sym}", facts.definition(name))
        return None
    return int(sym.number)


def _angles(facts: Facts) -> list[int] | None:
    """The angles of angles/1 when they and the granularity agree (else None)."""
    found = [a for (a,) in facts.get("angles", 1)]
    if not found:
        facts.problem("no angles/1 facts")
        return None
    granularity = _constant(facts, "granularity")
    if granularity is None:
        return None
    where = facts.definition("granularity")
    if granularity <= 0 or 360 % granularity or granularity > 180:
        facts.problem_at(
            f"granularity {granularity} is not 360/n for a number of angles n >= 2", where
        )
        return None
    n = len(found)
    if n >= 2 and 360 % n == 0 and found == list(range(0, 360, 360 // n)):
        if granularity != 360 // n:
            facts.problem_at(
                f"granularity {granularity} is not 360/n = {360 // n} for the {n} angles "
                "of angles/1",
                where,
            )
            return None
    expected = list(range(0, 360, granularity))
    wrong = [a for a in found if a not in expected]
    for angle in wrong:
        facts.problem(
            f"angle {angle} is not one of 0, {granularity}, ..., {360 - granularity} "
            f"(granularity {granularity})",
            "angles",
            (angle,),
        )
    missing = [a for a in expected if a not in found]
    if missing:
        facts.problem_at(
            f"granularity {granularity} is not 360/n for the {len(found)} angles given "
            f"(angles/1 lacks {', '.join(map(str, missing))})",
            where,
        )
    return None if wrong or missing else found


def _timemax(facts: Facts) -> int | None:
    times = [t for (t,) in facts.get("time", 1)]
    if not times:
        facts.problem("no time/1 facts (the published format has 'time(0..timemax).')")
        return None
    if times != list(range(len(times))):
        facts.problem(
            f"time/1 must be 0..T, found {', '.join(str(t) for t in times)}", "time", (times[0],)
        )
        return None
    return times[-1]


def numbered(facts: Facts, name: str, what: str) -> int | None:
    """The number ``N`` of facts ``name(1..N)``, ``N >= 2``; None (and a problem) otherwise."""
    found = [x for (x,) in facts.get(name, 1)]
    if not found or found != list(range(1, len(found) + 1)):
        listing = ", ".join(str(x) for x in found) or "none"
        facts.problem(f"{name}/1 must number the {what} 1..N, found {listing}")
        return None
    if len(found) < 2:
        facts.problem(f"a chain needs at least 2 {what}, found {len(found)}")
        return None
    return len(found)


def _checked(
    facts: Facts, name: str, fact: _Args, link: int, links: int | None, angles: list[int] | None
) -> bool:
    """Whether ``fact`` names a link and an angle (a problem for each that it does not)."""
    ok = True
    if links is not None and not 1 <= link <= links:
        facts.problem(f"{_call(name, fact)}: {link} is not a link 1..{links}", name, fact)
        ok = False
    angle = fact[1]
    if angles is not None and angle not in angles:
        granularity = angles[1] - angles[0]
        why = (
            f"not a multiple of the granularity {granularity}"
            if angle % granularity
            else f"angles/1 are 0..{angles[-1]}"
        )
        facts.problem(f"{_call(name, fact)}: {angle} is not an angle ({why})", name, fact)
        ok = False
    return ok


def _initial(facts: Facts, links: int | None, angles: list[int] | None) -> tuple[int, ...] | None:
    per_link: dict[int, list[_Args]] = {}
    rejected: set[int] = set()
    for fact in facts.get("hasAngle", 3):
        link, angle, time = fact
        if time != 0:
            facts.problem(
                f"hasAngle({link},{angle},{time}): an instance gives the angles at time 0",
                "hasAngle",
                fact,
            )
            rejected.add(link)
        elif _checked(facts, "hasAngle", fact, link, links, angles):
            per_link.setdefault(link, []).append(fact)
        else:
            rejected.add(link)
    if links is None:
        return None
    for link in range(1, links + 1):
        if link not in per_link:
            if link in rejected:
                continue  # its only facts are wrong, and said so
            facts.problem(f"link {link} has no initial angle (hasAngle({link},A,0))")
        elif len(per_link[link]) > 1:
            first, *others = facts.in_file_order("hasAngle", per_link[link])
            for other in others:
                facts.problem(
                    f"link {link} has two initial angles, {first[1]} and {other[1]}",
                    "hasAngle",
                    other,
                )
    if any(len(per_link.get(link, ())) != 1 for link in range(1, links + 1)):
        return None
    return tuple(per_link[link][0][1] for link in range(1, links + 1))


def _goal(facts: Facts, links: int | None, angles: list[int] | None) -> tuple[int | None, ...]:
    per_link: dict[int, list[_Args]] = {}
    for fact in facts.get("goal", 2):
        if _checked(facts, "goal", fact, fact[0], links, angles):
            per_link.setdefault(fact[0], []).append(fact)
    for link, found in sorted(per_link.items()):
        if len(found) > 1:
            first, *others = facts.in_file_order("goal", found)
            for other in others:
                facts.problem(
                    f"link {link} has two goals, {first[1]} and {other[1]}", "goal", other
                )
    return tuple(
        per_link[link][0][1] if link in per_link else None for link in range(1, (links or 0) + 1)
    )
