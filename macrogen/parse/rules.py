"""The rules of the program, each with its time variable renamed to ``T`` and its earliest
time point at ``T`` (so that ``f(X,T) :- f(X,T-1)`` reads as ``f(X,T+1) :- f(X,T)``).

Statements that are not rules get their kind as role; rules the model cannot represent are
refused when they touch the time-indexed part (their place and what they use), and kept as
static text otherwise.
"""

from __future__ import annotations

from macrogen.asp import PASSING_KINDS
from macrogen.errors import ClassificationError
from macrogen.model import (
    Agg,
    AggElem,
    BinOp,
    BodyLit,
    Choice,
    Cmp,
    Fn,
    Interval,
    Num,
    Role,
    Rule,
    Var,
    map_rule,
    plus,
    simplify,
)
from macrogen.parse.phases import Phase, pooled_phase
from macrogen.parse.reading import TIME, Reading, Rul
from macrogen.timing import key
from macrogen.walk import atoms_of, fresh_name, lit_vars, rename_rule, rule_vars, subst_term

_KIND_ROLE = {
    "program": Role.PROGRAM,
    "const": Role.CONST,
    "show": Role.SHOW,
    "external": Role.EXTERNAL,
    "defined": Role.DEFINED,
    **{kind: Role.PASSING for kind in PASSING_KINDS - {"show"}},
}


def head_text(rule: Rule) -> str:
    """The head of ``rule`` as written (the atoms of a choice), to name the rule in errors."""
    head = rule.head
    if isinstance(head, Choice):
        return "; ".join(str(e.lit) for e in head.elements)
    return "the constraint" if head is None else str(head)


def collect_rules(rd: Reading) -> None:
    for i, s in enumerate(rd.parsed.statements):
        if s.kind != "rule":
            rd.roles[i] = _KIND_ROLE.get(s.kind, Role.OTHER)
            continue
        if s.raw or s.rule is None:
            timed = [k for k in s.predicates if k in rd.tm.positions]
            pooled = pooled_phase(s, rd.tm)
            if pooled is not None:
                # pooled facts of the initial state or the goal: `at((a;b),0).`
                rd.roles[i] = Role.INITIAL if pooled == Phase.INITIAL else Role.GOAL
                continue
            if timed:
                raise ClassificationError(
                    f"cannot read this rule: it uses {s.unsupported or 'a construct'}, "
                    f"which is not part of the action-encoding style, on the time-indexed "
                    f"{timed[0][0]}/{timed[0][1]} (write it with plain atoms, one head "
                    "atom or one choice per rule)",
                    s.location,
                )
            rd.roles[i] = Role.STATIC
            continue
        tvar = rd.tm.rule_var.get(i)
        timed_rule = any(key(a) in rd.tm.positions for a, _ in atoms_of(s.rule))
        rule = s.rule
        if timed_rule and tvar is None and not rd.horizon_only(rule):
            if rule.head is not None:
                raise ClassificationError(
                    f"cannot find the time step of the rule for {head_text(rule)}: it "
                    "mixes time-indexed atoms without one time variable (expected T, T+1 "
                    "and time(T))",
                    s.location,
                )
            rd.roles[i] = Role.CONSTRAINT  # spans several time points
            continue
        if tvar is not None and tvar != TIME:
            rule = rename_rule(rule, {tvar: TIME, **_clashes(rule, tvar)})
        if tvar is not None:
            rule = earliest_at_t(rd, rule)
        for part in split_choice(rd, rule):
            rd.rules.append(Rul(i, part, s.location, timed_rule))


def _bounds_the_step(head: Choice, rule: Rule) -> bool:
    """``1 { move(D,P,T) : disk(D), peg(P) } 1 :- time(T).``: a bound on one action's
    atoms of a step (every variable but the step's is the element's own), which a macro of
    the step must count against too."""
    if head.lower is None and head.upper is None:
        return False
    body_vars = {v for b in rule.body for v in lit_vars(b)} - {TIME}
    element = head.elements[0]
    return not (set(element.lit.vars()) & body_vars) and bool(set(element.lit.vars()) - {TIME})


def split_choice(rd: Reading, rule: Rule) -> list[Rule]:
    """A choice over several actions as one choice rule per action and a constraint for the
    bounds: ``{ a(X,T) : p(X); b(X,T) : q(X) } 1 :- B.`` stands for ``{ a(X,T) : p(X) } :-
    B.``, ``{ b(X,T) : q(X) } :- B.`` and ``:- #count{ a(X) : a(X,T), p(X); b(X) : b(X,T),
    q(X) } > 1, B.`` (the same answer sets)."""
    head = rule.head
    if not isinstance(head, Choice) or not any(rd.is_action(e.lit.atom) for e in head.elements):
        return [rule]
    actions = sum(1 for e in head.elements if rd.is_action(e.lit.atom))
    if actions < 2 and not _bounds_the_step(head, rule):
        return [rule]
    out = [Rule(Choice((e,)), rule.body, rule.location) for e in head.elements]
    elements = tuple(
        AggElem(
            (Fn(e.lit.atom.pred, tuple(rd.untime(e.lit.atom).args)),),
            (e.lit, *e.condition),
        )
        for e in head.elements
    )
    if head.upper is not None:
        out.append(
            Rule(
                None, (Agg("#count", elements, None, (">", head.upper)), *rule.body), rule.location
            )
        )
    if head.lower is not None:
        out.append(
            Rule(
                None, (Agg("#count", elements, None, ("<", head.lower)), *rule.body), rule.location
            )
        )
    return out


def earliest_at_t(rd: Reading, rule: Rule) -> Rule:
    """``rule`` with its step renamed so that its earliest time point is ``T``: the frame
    ``f(X,T) :- f(X,T-1), not a(X,T-1), time(T)`` is read as
    ``f(X,T+1) :- f(X,T), not a(X,T), time(T+1)``, the same rule."""
    offsets = [
        off for a, _ in atoms_of(rule) if rd.is_timed(a) and (off := rd.offset(a)) is not None
    ]
    if not offsets or min(offsets) == 0:
        return rule
    shifted = plus(Var(TIME), -min(offsets))
    moved = map_rule(rule, lambda t: simplify(subst_term(t, {TIME: shifted})))
    return Rule(moved.head, tuple(map(_solved_interval, moved.body)), moved.location)


def _solved_interval(b: BodyLit) -> BodyLit:
    """``T+k = lo..hi`` as ``T = lo-k..hi-k`` (clingo assigns a variable, not a sum)."""
    if not (isinstance(b, Cmp) and b.op == "=" and isinstance(b.right, Interval)):
        return b
    left = b.left
    if isinstance(left, BinOp) and left.op in "+-" and isinstance(left.right, Num):
        k = left.right.value if left.op == "+" else -left.right.value
        iv = b.right
        lo = simplify(plus(iv.lo, -k))
        hi = simplify(plus(iv.hi, -k))
        return Cmp("=", left.left, Interval(lo, hi))
    return b


def _clashes(rule: Rule, tvar: str) -> dict[str, str]:
    names = rule_vars(rule)
    if TIME in names and tvar != TIME:
        return {TIME: fresh_name(TIME, names)}
    return {}
