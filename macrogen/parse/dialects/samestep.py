"""Effects written at the action's own step: ``free(G,T) :- release_links(..,G,T).``

The published study writes the grippers free at the step of the release, not the next one.
Under one action per step this means what ``free(G,T+1) :- release_links(..,G,T).`` means,
provided nothing else sees the difference, which this module checks before it moves the
effect to ``T+1``:

- the program allows at most one action per step (a bound on a choice over every action,
  or a ``#count`` constraint over them or over a registry of them);
- the fluent's frame rule carries it from ``T`` to ``T+1`` (the action does not delete it);
- no rule reads the fluent at that step except its frame rule and the rules of *other*
  actions, which cannot occur at the same step.

Otherwise the rule is refused with its place and the reader that sees the difference.
"""

from __future__ import annotations

from macrogen.asp import Parsed
from macrogen.errors import ClassificationError, Collector
from macrogen.model import POS, Agg, Atom, BinOp, Choice, Cmp, Lit, Num, Rule, simplify, term_vars
from macrogen.parse.dialects.common import rewritten
from macrogen.timing import Key, TimeModel, key, offset_in
from macrogen.walk import body_atoms

__all__ = ["move_same_step", "same_step_effects"]


def same_step_effects(parsed: Parsed, tm: TimeModel, fluents: set[Key]) -> list[int]:
    """Indices of the effect rules whose fluent is at the step of their (one) action."""
    out = []
    for i, s in enumerate(parsed.statements):
        rule = s.rule
        if rule is None or not isinstance(rule.head, Atom) or key(rule.head) not in fluents:
            continue
        var = tm.rule_var.get(i)
        acts = _actions_in(rule, tm)
        if len(acts) != 1:
            continue
        h = _offset(rule.head, var, tm)
        if h is not None and h == _offset(acts[0], var, tm):
            out.append(i)
    return out


def move_same_step(parsed: Parsed, tm: TimeModel, fluents: set[Key], indices: list[int]) -> Parsed:
    """The same-step effects at ``indices`` moved to the next step, each checked first."""
    if not indices:
        return parsed
    if not one_action_per_step(parsed, tm):
        s = parsed.statements[indices[0]]
        raise ClassificationError(
            "this effect holds at the step of its action, not the next one, and the program "
            "lets several actions share a step: write the effect at T+1",
            s.location,
        )
    problems = Collector()  # every same-step effect that cannot be moved, at once
    for i in indices:
        with problems.each():
            _check_readers(parsed, tm, fluents, i)
    problems.raise_found()

    def move(i: int, _s: object, rule: Rule) -> Rule:
        if i not in indices:
            return rule
        assert isinstance(rule.head, Atom)
        pos = tm.positions[key(rule.head)]
        args = list(rule.head.args)
        args[pos] = simplify(BinOp("+", args[pos], Num(1)))
        return Rule(rule.head.with_args(args), rule.body, rule.location)

    return rewritten(parsed, move)


def one_action_per_step(parsed: Parsed, tm: TimeModel) -> bool:
    """A choice bounded by 1 over every action, or a constraint that counts them (directly
    or through a registry ``r(T, a(..))``) and allows at most one."""
    actions = set(tm.actions)
    registries = _registries(parsed, tm)
    for i, s in enumerate(parsed.statements):
        rule = s.rule
        if rule is None:
            continue
        head = rule.head
        step_only = _global_vars(rule) - {tm.rule_var.get(i)}
        if isinstance(head, Choice) and head.upper is not None and head.upper == Num(1):
            if {key(e.lit.atom) for e in head.elements} >= actions and not any(
                set(e.lit.atom.vars()) & step_only for e in head.elements
            ):
                return True
        if head is None:
            for b in rule.body:
                # a count per agent (`#count{ D : move(R,D,T) } > 1, robot(R)`) is not one
                # per step: a variable of the counted atoms bound outside the aggregate
                per_agent = any(set(a.vars()) & step_only for a, _ in body_atoms(b))
                if isinstance(b, Agg) and b.sign == POS and _at_most_one(b) and not per_agent:
                    counted = {key(a) for a, _ in body_atoms(b)}
                    covered = {k for k in actions if k in counted}
                    for r, acts in registries.items():
                        if r in counted:
                            covered |= acts
                    if covered >= actions:
                        return True
    return False


def _global_vars(rule: Rule) -> set[str]:
    """Variables of the rule body outside its aggregates and choice elements."""
    out: set[str] = set()
    for b in rule.body:
        if isinstance(b, Lit):
            out.update(b.atom.vars())
        elif isinstance(b, Cmp):
            out.update(v for t in (b.left, b.right) for v in term_vars(t))
    return out


def _at_most_one(agg: Agg) -> bool:
    """``#count{..} > 1``, ``>= 2``, ``!= 1`` (exactly one), ``1 < #count{..}``..."""
    if agg.function not in ("#count", ""):
        return False
    if agg.right is not None and agg.left is None:
        op, t = agg.right
        return (op, t) in ((">", Num(1)), (">=", Num(2)), ("!=", Num(1)))
    if agg.left is not None and agg.right is None:
        t, op = agg.left
        return (t, op) in ((Num(1), "<"), (Num(2), "<="), (Num(1), "!="))
    return False


def _registries(parsed: Parsed, tm: TimeModel) -> dict[Key, set[Key]]:
    """Predicates derived from one action each (``action(T, a(X,T)) :- a(X,T).``), or from
    one such predicate (the lift's ``did(T,X) :- moving(T,X).``), with their actions."""
    out: dict[Key, set[Key]] = {}
    changed = True
    while changed:  # to the fixpoint: a registry of a registry is one too
        changed = False
        for s in parsed.statements:
            rule = s.rule
            if rule is None or not isinstance(rule.head, Atom):
                continue
            read = [
                b.atom
                for b in rule.body
                if isinstance(b, Lit)
                and b.sign == POS
                and (key(b.atom) in tm.actions or key(b.atom) in out)
            ]
            if len(read) != 1:
                continue
            r = key(read[0])
            acts = {r} if r in tm.actions else out[r]
            known = out.setdefault(key(rule.head), set())
            if not acts <= known:
                known |= acts
                changed = True
    return out


def _check_readers(parsed: Parsed, tm: TimeModel, fluents: set[Key], index: int) -> None:
    effect = parsed.statements[index]
    rule = effect.rule
    assert rule is not None and isinstance(rule.head, Atom)
    fluent = key(rule.head)
    action = key(_actions_in(rule, tm)[0])
    for i, s in enumerate(parsed.statements):
        r = s.rule
        if r is None or i == index:
            continue
        why = _sees_difference(r, tm.rule_var.get(i), tm, fluent, action)
        if why:
            raise ClassificationError(
                f"this effect makes {rule.head.pred}/{fluent[1]} true at the step of "
                f"{action[0]} instead of the next one, and the rule at {s.location} {why}: "
                "under one action per step it cannot be read as the next step's; write it "
                "at T+1",
                effect.location,
            )


def _sees_difference(
    r: Rule, var: str | None, tm: TimeModel, fluent: Key, action: Key
) -> str | None:
    head = r.head
    frame_of_fluent = isinstance(head, Atom) and key(head) == fluent
    for b in r.body:
        for a, _ in body_atoms(b):
            if key(a) != fluent:
                continue
            o = _offset(a, var, tm)
            if o is None:
                return f"reads {a} at a step macrogen cannot place"
            if frame_of_fluent and isinstance(b, Lit) and b.sign == POS:
                if _deletes(r, tm, action):
                    return f"is its frame rule, and {action[0]} deletes it there"
                continue
            others = [x for x in _actions_in(r, tm) if _offset(x, var, tm) == o]
            if isinstance(head, Choice):
                others += [e.lit.atom for e in head.elements if key(e.lit.atom) in tm.actions]
            if any(key(x) == action for x in others):
                return f"is a rule of {action[0]} that reads {a} at its step"
            if not any(key(x) != action for x in others):
                return f"reads {a} at that step"
    return None


def _deletes(frame: Rule, tm: TimeModel, action: Key) -> bool:
    return any(isinstance(b, Lit) and b.sign != POS and key(b.atom) == action for b in frame.body)


def _actions_in(rule: Rule, tm: TimeModel) -> list[Atom]:
    return [
        b.atom
        for b in rule.body
        if isinstance(b, Lit) and b.sign == POS and key(b.atom) in tm.actions
    ]


def _offset(a: Atom, var: str | None, tm: TimeModel) -> int | None:
    pos = tm.positions.get(key(a))
    if pos is None:
        return None
    ref = offset_in(a.args[pos], var, tm)
    return None if ref is None else ref.offset
