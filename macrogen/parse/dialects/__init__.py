"""Dialects: the conventions people write planning encodings in, read into one internal form.

In: a parsed program (encoding, and instance files when they are known). Out: the same
program in macrogen's **internal form** and a :class:`Convention` that says how the user's
program differs from it, so that what macrogen writes back (the macro encoding, a plan's
actions) comes out in the user's own convention.

The internal form: one-shot (one ``#program base``); every time-indexed predicate takes the
time step as its last argument; an action at ``T`` reads the state at ``T`` and writes
``T+1``; the horizon constant ``H`` counts the steps (states ``0..H``, actions at
``0..H-1``, the goal at ``H``); each choice rule chooses one action.

Each dialect is a rewrite of the program into the internal form and its inverse for what is
written back, applied in this order (see each module):

=================  ===========================================================================
``incmode``        ``#program base/step(t)/check(t)`` and ``query(t)``: the one-shot form
``timearg``        the time step as another argument than the last (``at(T,X)``)
``horizon``        the goal at ``timemax+1`` (the horizon constant one less than the steps)
``shift``          the action at ``t`` reads ``t-1`` and writes ``t``
``samestep``       effects written at the action's own step (``free(G,T) :- release(..,T)``),
                   read for what they mean under one action per step
``inertia``        inertia written as a choice rule, pinned by a constraint (read first, in
                   the user's own time convention, as the frame axiom it is)
=================  ===========================================================================

``names`` restricts the dialects tried (the command line's ``--dialect``); what no dialect
reads is refused later by the reader, with its place.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from dataclasses import dataclass, field

from macrogen.asp import Parsed
from macrogen.errors import ClassificationError, InputError, SourceLocation
from macrogen.model import Domain
from macrogen.parse.dialects import horizon, inertia, samestep, shift, timearg
from macrogen.parse.dialects.back import Back
from macrogen.parse.dialects.incmode import MultiShot, is_multishot, to_one_shot
from macrogen.timing import TimeModel
from macrogen.timing import analyse as analyse_time
from macrogen.walk import atoms_of

__all__ = ["DIALECTS", "Back", "Convention", "MultiShot", "apply", "normalize", "writer_for"]

DIALECTS = ("incmode", "timearg", "horizon", "shift", "samestep", "inertia")


@dataclass(frozen=True)
class Convention:
    """How a program differs from the internal form (empty: it is in the internal form)."""

    multishot: MultiShot | None = None
    # predicates whose time step is not the last argument: (name, arity, index)
    time_args: tuple[tuple[str, int, int], ...] = ()
    # the user's horizon constant is the internal one minus this (1 for a goal at timemax+1)
    horizon_offset: int = 0
    # the user's action at t is the internal action at t - action_shift (1: t reads t-1)
    action_shift: int = 0
    # effects that were written at the action's own step, moved to the next one
    same_step: tuple[str, ...] = ()
    # the time steps written as facts, and the horizon constant macrogen gave them
    time_facts: horizon.TimeFacts | None = None
    # the predicates moved by ``action_shift`` (internal keys)
    shifted: tuple[tuple[str, int], ...] = ()
    # the user's actions take the time step first (macros are written so too)
    actions_time_first: bool = False
    # fluents whose inertia is a choice rule, read as their frame axioms
    pinned: tuple[inertia.Pinned, ...] = ()
    notes: tuple[str, ...] = field(default=(), compare=False)

    @property
    def names(self) -> tuple[str, ...]:
        """The dialects this program is written in."""
        out = []
        if self.multishot is not None:
            out.append("incmode")
        if self.time_args:
            out.append("timearg")
        if self.horizon_offset:
            out.append("horizon")
        if self.action_shift:
            out.append("shift")
        if self.same_step:
            out.append("samestep")
        if self.pinned:
            out.append("inertia")
        return tuple(out)

    def __str__(self) -> str:
        return ", ".join(self.names) or "internal"


def _one_shot_and_pinned(
    parsed: Parsed, allowed: set[str], find: Callable[[Parsed], TimeModel]
) -> tuple[Parsed, MultiShot | None, tuple[inertia.Pinned, ...]]:
    """The first two readings: a multi-shot program as one shot (incmode), and inertia
    written as a choice rule as its frame axiom (inertia)."""
    multishot = None
    if is_multishot(parsed):
        if "incmode" not in allowed:
            raise ClassificationError(
                "a multi-shot program (#program step/check): read it with the incmode dialect",
                _first(parsed),
            )
        parsed, multishot = to_one_shot(parsed)
    pinned: tuple[inertia.Pinned, ...] = ()
    if "inertia" in allowed:
        parsed, pinned = inertia.read_choice_inertia(parsed, find(parsed))
    return parsed, multishot, pinned


def normalize(
    parsed: Parsed,
    names: Collection[str] | None = None,
    analyse: Callable[[Parsed], TimeModel] | None = None,
) -> tuple[Parsed, Convention]:
    """``parsed`` in the internal form, and the convention it was written in. ``analyse``
    finds time in a program (the reader's, with its directives)."""
    allowed = set(DIALECTS if names is None else names)
    unknown = allowed - set(DIALECTS)
    if unknown:
        raise InputError(f"unknown dialect {sorted(unknown)[0]!r} (known: {', '.join(DIALECTS)})")
    find = analyse or time_model
    parsed, multishot, pinned = _one_shot_and_pinned(parsed, allowed, find)
    tm = find(parsed)
    moved: timearg.Moved = ()
    if "timearg" in allowed:
        moved = timearg.moved_predicates(tm)
        if moved:
            parsed = timearg.to_last(parsed, moved)
            tm = find(parsed)
    parsed, facts = horizon.constant_for_facts(parsed, tm)
    if facts is not None:
        tm = find(parsed)
    offset = horizon.goal_offset(parsed, tm) if "horizon" in allowed else 0
    if offset and tm.horizon is not None:
        parsed = horizon.shifted(parsed, tm.horizon, offset)
        tm = find(parsed)
    action_shift = shift.detect(parsed, tm) if "shift" in allowed else 0
    shifted: tuple[tuple[str, int], ...] = ()
    if action_shift:
        shifted = shift.step_level_keys(parsed, tm)
        parsed = shift.shift_actions(parsed, tm, action_shift)
        tm = find(parsed)
    same: list[int] = []
    if "samestep" in allowed:
        _, fluents = shift.step_levels(parsed, tm)
        same = samestep.same_step_effects(parsed, tm, fluents)
        parsed = samestep.move_same_step(parsed, tm, fluents, same)
    if moved or facts is not None or offset or action_shift or same:
        _check_time_last(parsed, find(parsed), moved)
    convention = Convention(
        multishot=multishot,
        time_args=moved,
        horizon_offset=offset,
        action_shift=action_shift,
        same_step=tuple(str(parsed.statements[i].location) for i in same),
        time_facts=facts,
        shifted=shifted,
        actions_time_first=bool(tm.actions) and all((n, a, 0) in moved for n, a in tm.actions),
        pinned=pinned,
    )
    return parsed, convention


def _check_time_last(parsed: Parsed, tm: TimeModel, moved: timearg.Moved) -> None:
    """Once the time arguments found are moved last, time read again must find them last: a
    predicate whose time then seems to stand elsewhere means that what was taken for time
    is not (the Potassco guide's Hanoi, ``blocked(D-1,P,T)`` beside ``disk(1..3)``, read the
    disk as the step), and planning on that reading would count something else than steps."""
    odd = sorted((n, a, i) for (n, a), i in tm.positions.items() if i != a - 1)
    if not odd:
        return
    n, a, i = odd[0]
    were = ", ".join(f"{m}/{k} (argument {j + 1})" for m, k, j in moved)
    after = f" once the time steps of {were} are moved last" if moved else ""
    taken = f"with {tm.time_pred}/1 taken for the time steps, " if tm.time_pred else ""
    raise ClassificationError(
        f"cannot read the time steps consistently: {taken}{n}/{a} would take its step at "
        f"argument {i + 1}{after}; macrogen reads one time argument per predicate, found "
        "from a time predicate next to T+1 or a bound on the step (T < horizon), and here "
        "they disagree",
        _first_with(parsed, n, a),
    )


def _first_with(parsed: Parsed, name: str, arity: int) -> SourceLocation:
    for s in parsed.statements:
        if s.rule is not None and any(
            x.pred == name and len(x.args) == arity for x, _ in atoms_of(s.rule)
        ):
            return s.location
    return _first(parsed)


def writer_for(domain: Domain) -> Back:
    """How to write internal rules of ``domain`` in its encoding's own convention."""
    conv = domain.convention if isinstance(domain.convention, Convention) else Convention()
    return Back(
        time_args=conv.time_args,
        horizon_offset=conv.horizon_offset,
        action_shift=conv.action_shift,
        shifted=frozenset(conv.shifted),
        timed=frozenset((n, a) for n, a, _ in domain.time_positions),
        horizon=domain.horizon,
        new_time_first=conv.actions_time_first,
    )


def apply(parsed: Parsed, convention: Convention, tm: TimeModel) -> Parsed:
    """The rewrites of ``convention`` (found on an encoding, whose time model is ``tm``)
    applied to more of its program, such as an instance: facts with the time first moved,
    the horizon's constant counted as steps, time facts folded into the same constant."""
    if convention.time_args:
        parsed = timearg.to_last(parsed, convention.time_args)
    facts = convention.time_facts
    if facts is not None:
        from dataclasses import replace as _replace

        local = _replace(tm, horizon=None, time_pred=facts.pred)
        parsed, _ = horizon.constant_for_facts(parsed, local, facts.horizon)
    if convention.horizon_offset and tm.horizon is not None:
        parsed = horizon.shifted(parsed, tm.horizon, convention.horizon_offset)
    if convention.action_shift and convention.shifted:
        parsed = shift.shift_keys(parsed, tm, convention.shifted, convention.action_shift)
    return parsed


def time_model(parsed: Parsed) -> TimeModel:
    return analyse_time(parsed)


def _first(parsed: Parsed) -> SourceLocation:
    for s in parsed.statements:
        if s.kind != "program":
            return s.location
    return SourceLocation(parsed.files[0] if parsed.files else "<encoding>")
