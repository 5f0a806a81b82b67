"""Which step an action is indexed by: the state it reads, or the state it leads to.

The internal form indexes an action by the state it reads: ``a(X,T)`` reads ``T`` and writes
``T+1``. Most published encodings (clingo's and the guide's incremental examples, plasp,
asprilo, the ASP Competition domains) index it by the state it leads to: ``a(X,t)`` reads
``t-1`` and writes ``t``. So do the helpers of a step (``moved(D,t) :- move(D,_,t)``, or
``blocked(D,t)`` read from the state at ``t-1``).

Each time-indexed predicate gets a level: *state* (fluents, which persist by a frame rule,
and what is derived from the state at the same index), *step* (actions and what is derived
from them at the same index) or *previous* (derived from the state at the index before only:
a helper of the step in the ``t-1``/``t`` convention). The convention is read from the rules
that relate both levels: a precondition or a frame exception at the action's index (``T``
reads ``T``) or one before (``t`` reads ``t-1``); effects, which are also what the study
writes at the action's own step, only decide when nothing else does. A program that writes
both is refused, naming a rule of each.

The rewrite puts ``tau - 1`` for the time term ``tau`` of every step-level atom; the inverse
puts ``tau + 1``. Both rename atoms one to one, so the answer sets correspond.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from macrogen.asp import Parsed
from macrogen.errors import ClassificationError, SourceLocation
from macrogen.model import POS, Atom, BinOp, Choice, Lit, Num, Rule, Term, simplify
from macrogen.parse.dialects.common import rewritten
from macrogen.timing import Key, TimeModel, key, offset_in
from macrogen.walk import atoms_of, body_atoms, map_atoms

STATE, STEP, PREVIOUS = "state", "step", "previous"


@dataclass
class _Votes:
    """Evidence for each convention: shift 0 (``T`` reads ``T``) or 1 (``t`` reads ``t-1``)."""

    strong: dict[int, list[SourceLocation]] = field(default_factory=lambda: {0: [], 1: []})
    weak: dict[int, list[SourceLocation]] = field(default_factory=lambda: {0: [], 1: []})


def step_levels(parsed: Parsed, tm: TimeModel) -> tuple[dict[Key, str], set[Key]]:
    """The level of every time-indexed predicate, and the fluents."""
    fluents = _fluents(parsed, tm) | tm.declared_fluents
    levels: dict[Key, str] = {k: STEP for k in tm.actions}
    levels.update({k: STATE for k in fluents if k not in levels})
    changed = True
    while changed:
        changed = False
        for k, level in _derived_levels(parsed, tm, levels, fluents).items():
            if levels.get(k) != level:
                levels[k] = level
                changed = True
    for k in tm.positions:
        levels.setdefault(k, STATE)
    return levels, fluents


def detect(parsed: Parsed, tm: TimeModel) -> int:
    """The shift of the program's actions: 0 or 1 (see the module's docstring)."""
    levels, fluents = step_levels(parsed, tm)
    votes = _Votes()
    for i, s in enumerate(parsed.statements):
        if s.rule is not None:
            _vote(s.rule, tm.rule_var.get(i), tm, levels, fluents, votes, s.location)
    strong = votes.strong
    if strong[0] and strong[1]:
        a, b = strong[1][0], strong[0][0]
        # when the steps were read from the wrong predicate (rings beside ring(1..2)), the
        # two conventions are a symptom of it: say which one was taken
        taken = f", with {tm.time_pred}/1 taken for the time steps" if tm.time_pred else ""
        raise ClassificationError(
            "this rule reads the state one step before the action (the action at t reads "
            f"t-1), but the rule at {b} reads it at the action's own step (the action at T "
            f"reads T){taken}: an encoding writes one convention",
            a,
        )
    if strong[1]:
        return 1
    if strong[0]:
        return 0
    weak = votes.weak
    return 1 if len(weak[1]) > len(weak[0]) else 0


def step_level_keys(parsed: Parsed, tm: TimeModel) -> tuple[Key, ...]:
    """The predicates indexed by the step an action leads to (moved by the shift)."""
    levels, _ = step_levels(parsed, tm)
    return tuple(sorted(k for k, v in levels.items() if v in (STEP, PREVIOUS)))


def shift_actions(parsed: Parsed, tm: TimeModel, shift: int) -> Parsed:
    """Every step-level atom one step earlier (``shift`` is 1), so that actions read ``T``."""
    return shift_keys(parsed, tm, step_level_keys(parsed, tm), shift)


def shift_keys(parsed: Parsed, tm: TimeModel, keys: Iterable[Key], shift: int) -> Parsed:
    """The atoms of the predicates ``keys`` ``shift`` steps earlier."""
    moved = set(keys)

    def atom(x: Atom) -> Atom:
        k = key(x)
        if k not in moved:
            return x
        pos = tm.positions[k]
        args = list(x.args)
        args[pos] = _minus(args[pos], shift)
        return x.with_args(args)

    return rewritten(parsed, lambda _i, _s, r: map_atoms(r, atom))


def back(x: Atom, tm: TimeModel, shift: int, step_level: set[Key]) -> Atom:
    """The inverse for one atom of the internal form."""
    k = key(x)
    if not shift or k not in step_level:
        return x
    pos = tm.positions[k]
    args = list(x.args)
    args[pos] = _minus(args[pos], -shift)
    return x.with_args(args)


def _minus(t: Term, k: int) -> Term:
    if isinstance(t, Num):
        return Num(t.value - k)
    return simplify(BinOp("-", t, Num(k)) if k > 0 else BinOp("+", t, Num(-k)))


# ---------------------------------------------------------------------------------------------


def _offset(a: Atom, var: str | None, tm: TimeModel) -> int | None:
    pos = tm.positions.get(key(a))
    if pos is None or pos >= len(a.args):
        return None
    ref = offset_in(a.args[pos], var, tm)
    return None if ref is None else ref.offset


def _fluents(parsed: Parsed, tm: TimeModel) -> set[Key]:
    """Predicates that persist by a frame rule ``f(X,T+1) :- f(X,T), ...``."""
    out: set[Key] = set()
    for i, s in enumerate(parsed.statements):
        rule = s.rule
        if rule is None or not isinstance(rule.head, Atom) or rule.head.neg:
            continue
        head, var = rule.head, tm.rule_var.get(i)
        k = key(head)
        if k not in tm.positions or k in tm.actions:
            continue
        h = _offset(head, var, tm)
        if h is None:
            continue
        pos = tm.positions[k]
        rest = head.args[:pos] + head.args[pos + 1 :]
        for b in rule.body:
            if isinstance(b, Lit) and b.sign == POS and key(b.atom) == k and not b.atom.neg:
                if _offset(b.atom, var, tm) == h - 1:
                    if b.atom.args[:pos] + b.atom.args[pos + 1 :] == rest:
                        out.add(k)
    return out


def _derived_levels(
    parsed: Parsed, tm: TimeModel, levels: dict[Key, str], fluents: set[Key]
) -> dict[Key, str]:
    """One round of levels for the predicates derived within a step."""
    found: dict[Key, set[str]] = {}
    for i, s in enumerate(parsed.statements):
        rule = s.rule
        if rule is None or not isinstance(rule.head, Atom):
            continue
        k = key(rule.head)
        if k not in tm.positions or k in tm.actions or k in fluents:
            continue
        var = tm.rule_var.get(i)
        h = _offset(rule.head, var, tm)
        if h is None:
            continue
        kinds = found.setdefault(k, set())
        for a, in_head in atoms_of(rule):
            o = _offset(a, var, tm)
            lv = levels.get(key(a))
            if in_head or o is None or lv is None:
                continue
            if lv in (STEP, PREVIOUS) and o == h:
                kinds.add(STEP)
            elif lv == STATE and o == h:
                kinds.add(STATE)
            elif lv == STATE and o == h - 1:
                kinds.add(PREVIOUS)
    out: dict[Key, str] = {}
    for k, kinds in found.items():
        for level in (STEP, STATE, PREVIOUS):
            if level in kinds:
                out[k] = level
                break
    return out


def _vote(
    rule: Rule,
    var: str | None,
    tm: TimeModel,
    levels: dict[Key, str],
    fluents: set[Key],
    votes: _Votes,
    where: SourceLocation,
) -> None:
    steps: list[int] = []
    head = rule.head
    if isinstance(head, Choice):
        for e in head.elements:
            if levels.get(key(e.lit.atom)) == STEP:
                o = _offset(e.lit.atom, var, tm)
                if o is not None:
                    steps.append(o)
    body = [a for b in rule.body for a, _ in body_atoms(b)]
    if isinstance(head, Choice):
        body += [c.atom for e in head.elements for c in e.condition if isinstance(c, Lit)]
    for a in body:
        if levels.get(key(a)) == STEP:
            o = _offset(a, var, tm)
            if o is not None:
                steps.append(o)
    if not steps:
        return
    step = min(steps)
    frame = _frame_fluent(rule, var, tm, fluents)
    effect = frame is None and isinstance(head, Atom) and key(head) in fluents
    # an effect's condition may read the state it produces (a ramification): weak evidence
    pool = votes.weak if effect else votes.strong
    for a in body:
        lv, o = levels.get(key(a)), _offset(a, var, tm)
        if o is None or lv is None:
            continue
        if frame is not None:
            if key(a) == frame[0] and step - o in (0, 1):
                votes.strong[step - o].append(where)  # the exception against the fluent
        elif lv == STATE and step - o in (0, 1):
            pool[step - o].append(where)  # how far before the action the state is read
        elif lv == PREVIOUS and o == step:
            pool[1].append(where)
    if effect:
        assert isinstance(head, Atom)
        o = _offset(head, var, tm)
        if o is not None and o - step in (0, 1):
            votes.weak[1 - (o - step)].append(where)


def _frame_fluent(
    rule: Rule, var: str | None, tm: TimeModel, fluents: set[Key]
) -> tuple[Key, int] | None:
    """``(f, index)`` of the persisting body atom when ``rule`` is the frame rule of ``f``."""
    head = rule.head
    if not isinstance(head, Atom) or key(head) not in fluents:
        return None
    h = _offset(head, var, tm)
    for b in rule.body:
        if isinstance(b, Lit) and b.sign == POS and key(b.atom) == key(head) and h is not None:
            o = _offset(b.atom, var, tm)
            if o == h - 1:
                return key(head), o
    return None
