"""Where time is in a time-indexed encoding: the time variable of each rule, the time argument
of each predicate, the horizon constant, the actions, and the level of every predicate.

Found by structure, not by name: a rule's time variable is the ``V`` of ``time(V)`` (the time
predicate is the unary predicate whose variable also appears as ``V+1``), or a ``V`` written as
``V+1``/``V-1``, or compared with the horizon, or standing at a known time argument; the
horizon is the constant that bounds the time variable (``T < timemax``), stands at a time
argument (``hasAngle(L,A,timemax)``) or ends the time facts (``time(0..timemax)``). Multi-shot
programs (``#program step(t)``) use the part's parameter instead.

Levels place every time-indexed predicate on a time line where the state at ``T`` is point
``T`` and an action at ``T`` (between states ``T`` and ``T+1``) is point ``T + 1/2``: actions
and what is derived from them within a step are at the action level, fluents and what is
derived from them at the state level.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field

from macrogen.asp import Parsed, SourceStatement
from macrogen.errors import ClassificationError, SourceLocation
from macrogen.model import (
    POS,
    Agg,
    AggElem,
    Atom,
    BinOp,
    Choice,
    Cmp,
    CondLit,
    Interval,
    Lit,
    Num,
    Rule,
    Sym,
    Term,
    Var,
    term_vars,
)
from macrogen.walk import atoms_of, body_atoms

__all__ = [
    "Key",
    "TimeModel",
    "TimeRef",
    "analyse",
    "atoms_of",
    "body_atoms",
    "offset_in",
    "time_ref",
]

Key = tuple[str, int]  # predicate name and arity, strong negation folded in
ACTION, STATE = "action", "state"


@dataclass(frozen=True)
class TimeRef:
    """What stands at a time argument: ``var + offset``, a number, or the horizon (``H``, or
    ``H + horizon_offset`` as in the goal ``f(X,timemax+1)``)."""

    offset: int | None = None  # relative to the rule's time variable
    absolute: int | None = None
    horizon: bool = False
    horizon_offset: int = 0

    @property
    def at_horizon(self) -> bool:
        return self.horizon and self.horizon_offset == 0


@dataclass
class TimeModel:
    horizon: str | None = None
    time_pred: str | None = None
    positions: dict[Key, int] = field(default_factory=dict)
    actions: dict[Key, SourceLocation] = field(default_factory=dict)
    levels: dict[Key, str] = field(default_factory=dict)
    rule_var: dict[int, str | None] = field(default_factory=dict)  # statement index -> var
    multishot: bool = False
    step_param: str | None = None
    statics: set[Key] = field(default_factory=set)  # declared static: never time-indexed
    declared_fluents: set[Key] = field(default_factory=set)  # %@fluent, arity with time
    # unary predicates given by facts alone (num(0..9)): a V bound by one ranges over it
    domains: set[str] = field(default_factory=set)
    # predicates that facts and rules over such predicates alone define (adjacency on a
    # grid of cells): no time argument, whatever V+1 they hold
    derived_statics: set[Key] = field(default_factory=set)

    def is_timed(self, atom: Atom) -> bool:
        return (atom.pred, len(atom.args)) in self.positions

    def time_arg(self, atom: Atom) -> Term | None:
        pos = self.positions.get((atom.pred, len(atom.args)))
        return None if pos is None else atom.args[pos]

    def untimed(self, atom: Atom) -> Atom:
        """``atom`` without its time argument (unchanged when it has none)."""
        pos = self.positions.get((atom.pred, len(atom.args)))
        if pos is None:
            return atom
        return Atom(atom.pred, atom.args[:pos] + atom.args[pos + 1 :], atom.neg)

    def level(self, atom: Atom) -> str | None:
        return self.levels.get((atom.pred, len(atom.args)))


def key(atom: Atom) -> Key:
    return (atom.pred, len(atom.args))


def _comparisons(rule: Rule) -> Iterator[Cmp]:
    for b in rule.body:
        if isinstance(b, Cmp):
            yield b
        elif isinstance(b, CondLit | Agg):
            conds: list[Lit | Cmp] = []
            if isinstance(b, CondLit):
                conds.extend(b.condition)
            else:
                for e in b.elements:
                    conds.extend(e.condition if isinstance(e, AggElem | CondLit) else ())
            yield from (c for c in conds if isinstance(c, Cmp))


def time_ref(term: Term, var: str | None, horizon: str | None) -> TimeRef | None:
    """Read a time argument relative to ``var``; ``None`` when it is none of the forms."""
    if isinstance(term, Num):
        return TimeRef(absolute=term.value)
    if horizon is not None:
        k = _horizon_offset(term, horizon)
        if k is not None:
            return TimeRef(horizon=True, horizon_offset=k)
    if var is None:
        return None
    off = _offset(term, var)
    return None if off is None else TimeRef(offset=off)


def _offset(term: Term, var: str) -> int | None:
    if isinstance(term, Var) and term.name == var:
        return 0
    if isinstance(term, BinOp) and term.op in "+-":
        left, right = term.left, term.right
        if isinstance(left, Var) and left.name == var and isinstance(right, Num):
            return right.value if term.op == "+" else -right.value
        if term.op == "+" and isinstance(right, Var) and right.name == var:
            if isinstance(left, Num):
                return left.value
    return None


def _horizon_offset(term: Term, horizon: str) -> int | None:
    """``k`` when ``term`` is the horizon constant plus ``k`` (``H``, ``H+1``, ``H-1``)."""
    if isinstance(term, Sym):
        return 0 if term.name == horizon else None
    if isinstance(term, BinOp) and term.op in "+-" and isinstance(term.right, Num):
        inner = _horizon_offset(term.left, horizon)
        if inner is not None:
            return inner + (term.right.value if term.op == "+" else -term.right.value)
    if isinstance(term, BinOp) and term.op == "+" and isinstance(term.left, Num):
        inner = _horizon_offset(term.right, horizon)
        if inner is not None:
            return inner + term.left.value
    return None


def constant_of(term: Term) -> str | None:
    """The constant of an expression ``c``, ``c+k``, ``c-k`` (``timemax+1``), if it is one."""
    if isinstance(term, Sym):
        return term.name
    if isinstance(term, BinOp) and term.op in "+-":
        if isinstance(term.right, Num):
            return constant_of(term.left)
        if term.op == "+" and isinstance(term.left, Num):
            return constant_of(term.right)
    return None


def interval_var(c: Cmp) -> tuple[str, Interval] | None:
    """``(V, lo..hi)`` for the assignment ``V = lo..hi`` (either side)."""
    if c.op != "=":
        return None
    for a, b in ((c.left, c.right), (c.right, c.left)):
        if isinstance(a, Var) and not a.is_wild and isinstance(b, Interval):
            return a.name, b
    return None


def _shifted_var(term: Term) -> str | None:
    """``V`` when ``term`` is ``V+k`` or ``V-k`` with ``k != 0``."""
    if isinstance(term, BinOp) and term.op in "+-":
        if isinstance(term.left, Var) and not term.left.is_wild and isinstance(term.right, Num):
            return term.left.name if term.right.value != 0 else None
        if term.op == "+" and isinstance(term.right, Var) and isinstance(term.left, Num):
            return term.right.name if term.left.value != 0 else None
    return None


# ---------------------------------------------------------------------------------------------


def analyse(
    parsed: Parsed,
    extra_actions: set[Key] | None = None,
    horizon: str | None = None,
    *,
    fluents: set[Key] | None = None,
    statics: set[Key] | None = None,
) -> TimeModel:
    """Find time in ``parsed`` (encoding and instance statements together); ``horizon``
    names the horizon constant when the caller knows it. ``extra_actions`` and ``fluents``
    (declared by directives, arity with time) take the time step as their last argument;
    ``statics`` have none."""
    tm = TimeModel()
    for k in (extra_actions or set()) | (fluents or set()):
        if k[1] >= 1 and k not in (statics or set()):
            tm.positions[k] = k[1] - 1
    tm.statics = set(statics or ())
    tm.declared_fluents = set(fluents or ())
    rules = [(i, s) for i, s in enumerate(parsed.statements) if s.rule is not None]
    step_parts = [s for s in parsed.statements if s.kind == "program" and s.name == "step"]
    if step_parts:
        tm.multishot = True
        if len(step_parts[0].params) != 1:
            raise ClassificationError(
                "a multi-shot step part takes one parameter, the time step",
                step_parts[0].location,
            )
        tm.step_param = step_parts[0].params[0]
    else:
        tm.time_pred = _find_time_pred(rules, tm.positions, tm.statics)
        tm.horizon = horizon or _find_horizon(rules, tm.time_pred, parsed)
    tm.domains = _fact_domains(rules) - {tm.time_pred}
    tm.derived_statics = _derived_statics(rules, tm.time_pred)
    _find_positions(tm, rules)
    if not tm.multishot and tm.time_pred is None:
        # time(T) only beside atoms whose time argument is known from other rules
        tm.time_pred = _time_pred_of_vars(rules, tm)
        if tm.time_pred is not None:
            tm.domains.discard(tm.time_pred)
            tm.positions = {k: v for k, v in tm.positions.items() if k != (tm.time_pred, 1)}
            tm.positions.update({k: k[1] - 1 for k in extra_actions or set()})
            _find_positions(tm, rules)
    _find_actions(tm, rules, extra_actions or set())
    _find_levels(tm, rules)
    return tm


def _find_time_pred(
    rules: list[tuple[int, SourceStatement]],
    declared: dict[Key, int] | None = None,
    statics: set[Key] | None = None,
) -> str | None:
    """The unary predicate of the time steps: read as ``time(V)`` next to ``V+1`` (or next to
    ``V`` at the time argument of a ``declared`` predicate) in rules, preferably one given by
    interval facts ``time(0..H)``. A unary predicate that is itself time-indexed (chosen,
    derived at ``V+1`` like a 0-ary fluent ``f(T+1)``, or derived from those at the same step
    like ``occ(T) :- a(X,T)``) is not it, unless declared static: ``%@static time/1`` with
    ``time(T+1) :- time(T), T < n``."""
    declared = declared or {}
    votes: Counter[str] = Counter()
    facts: Counter[str] = Counter()
    symbolic: Counter[str] = Counter()
    timed: set[str] = set()
    for _, s in rules:
        rule = s.rule
        assert rule is not None
        shifted = {v for a, _ in atoms_of(rule) for t in a.args if (v := _shifted_var(t))}
        timed.update(_timed_heads(rule, shifted))
        for a, _ in atoms_of(rule):
            pos = declared.get(key(a))
            if pos is not None and isinstance(a.args[pos], Var):
                shifted.add(a.args[pos].name)  # type: ignore[union-attr]
        votes.update(_time_votes(rule, shifted, declared))
        # facts time(0..H)
        head = rule.head
        if isinstance(head, Atom) and not rule.body and len(head.args) == 1:
            if isinstance(head.args[0], Interval):
                facts[head.pred] += 1
                if isinstance(head.args[0].hi, Sym):
                    symbolic[head.pred] += 1
    _timed_at_same_step(rules, timed)
    timed -= {n for n, a in statics or () if a == 1}
    ranked = sorted(
        (n for n in votes if n not in timed),
        key=lambda n: (n not in facts, -votes[n], n not in symbolic, n),
    )
    if ranked:
        return ranked[0]
    fallback = [n for n, _ in symbolic.most_common() if n not in timed]
    return fallback[0] if fallback else None


def _fact_domains(rules: list[tuple[int, SourceStatement]]) -> set[str]:
    """The unary predicates that only facts give (``num(0..9).``, ``num(1;2).``)."""
    facts: set[str] = set()
    derived: set[str] = set()
    for _, s in rules:
        rule = s.rule
        assert rule is not None
        for h in (rule.head,) if isinstance(rule.head, Atom) else ():
            if len(h.args) == 1:
                (derived if rule.body else facts).add(h.pred)
        if isinstance(rule.head, Choice):
            derived.update(e.lit.atom.pred for e in rule.head.elements)
    return facts - derived


def _timed_heads(rule: Rule, shifted: set[str]) -> set[str]:
    """The predicates ``rule`` shows to be time-indexed: chosen, derived at ``V+1``, or
    unary and derived a step after the body (``f(T) :- f(T-1)``)."""
    head = rule.head
    out: set[str] = set()
    if isinstance(head, Choice):
        out.update(e.lit.atom.pred for e in head.elements)
    elif isinstance(head, Atom) and any(_shifted_var(t) for t in head.args):
        out.add(head.pred)
    if isinstance(head, Atom) and len(head.args) == 1:
        arg = head.args[0]
        if isinstance(arg, Var) and arg.name in shifted:
            out.add(head.pred)
    return out


def _time_votes(rule: Rule, shifted: set[str], declared: dict[Key, int]) -> list[str]:
    """The unary body predicates of ``rule`` over a time variable (``time(T)`` or
    ``time(T-1)``): a vote each for the time predicate, one per rule (``succ(V,V+1) :-
    num(V), num(V+1).`` is one sign, not two); one more for binding the step of a choice."""
    unary = list(_unary_body(rule, declared))
    # the shift must stand in another atom: time(T) beside f(X,T+1), not cell(X+2) alone
    by_atom = [(a.pred, v) for a, _ in atoms_of(rule) for t in a.args if (v := _shifted_var(t))]
    given = shifted - {v for _, v in by_atom}  # plain variables at a declared time argument
    out = {p for p, var in unary if var in given or any(v == var and q != p for q, v in by_atom)}
    # num(V), num(V+1): both ends of a step in one domain, a successor relation over it
    # (time rules bind the step once: time(T) beside f(X,T+1))
    out -= {p for p, var in unary if sum(1 for q, w in unary if (q, w) == (p, var)) > 1}
    head = rule.head
    if isinstance(head, Choice) and head.elements:
        # `{ move(X,Y,T) : .. } 1 :- time(T).`: what binds the step (the last argument, as
        # in every style read: not the G that gripper(G) binds) of each chosen atom
        common = set.intersection(*(_last_var(e.lit.atom) for e in head.elements))
        return [*out, *{p for p, var in _unary_body(rule, declared) if var in common}]
    return list(out)


def _unary_body(rule: Rule, declared: dict[Key, int]) -> Iterator[tuple[str, str | None]]:
    """The positive unary body atoms ``p(V)`` or ``p(V+k)`` of ``rule``: ``p`` and ``V``."""
    for b in rule.body:
        if isinstance(b, Lit) and b.sign == POS and len(b.atom.args) == 1:
            if key(b.atom) not in declared:
                arg = b.atom.args[0]
                yield b.atom.pred, arg.name if isinstance(arg, Var) else _shifted_var(arg)


def _last_var(atom: Atom) -> set[str]:
    last = atom.args[-1] if atom.args else None
    return {last.name} if isinstance(last, Var) and not last.is_wild else set()


def _timed_at_same_step(rules: list[tuple[int, SourceStatement]], timed: set[str]) -> None:
    """Add to ``timed`` the unary predicates derived at the step of a timed body atom
    (``occ(T) :- a(X,T)``)."""
    for _, s in rules:
        rule = s.rule
        assert rule is not None
        head = rule.head
        if isinstance(head, Atom) and len(head.args) == 1 and isinstance(head.args[0], Var):
            reads = {
                b.atom.pred
                for b in rule.body
                if isinstance(b, Lit) and b.atom.args and b.atom.args[-1] == head.args[0]
            }
            if reads & timed:
                timed.add(head.pred)


def _time_pred_of_vars(rules: list[tuple[int, SourceStatement]], tm: TimeModel) -> str | None:
    """The unary predicate that most often holds the time variable of a rule (``time(T)``
    in ``{ a(X,T) } :- f(X,T), time(T).`` once ``f``'s time argument is known)."""
    votes: Counter[str] = Counter()
    for idx, s in rules:
        rule = s.rule
        assert rule is not None
        var = tm.rule_var.get(idx)
        if var is None:
            continue
        for b in rule.body:
            if not (isinstance(b, Lit) and b.sign == POS and len(b.atom.args) == 1):
                continue
            if key(b.atom) in tm.statics or key(b.atom) in tm.actions:
                continue
            arg = b.atom.args[0]
            if isinstance(arg, Var) and arg.name == var:
                votes[b.atom.pred] += 1
    # a unary predicate derived from time-indexed atoms is a 0-ary fluent, not the steps
    derived: set[str] = set()
    for _, s in rules:
        rule = s.rule
        assert rule is not None
        head = rule.head
        if isinstance(head, Atom) and len(head.args) == 1 and rule.body:
            if _shifted_var(head.args[0]) or any(
                key(a) in tm.positions and key(a) != key(head) for a, _ in atoms_of(rule)
            ):
                derived.add(head.pred)
        elif isinstance(head, Choice):
            derived.update(e.lit.atom.pred for e in head.elements)
    ranked = [n for n, _ in votes.most_common() if n not in derived]
    return ranked[0] if ranked else None


def _time_vars(rule: Rule, tm: TimeModel, weak: bool = True) -> set[str]:
    """The candidates for ``rule``'s time variable; ``weak``: also ``V`` of a ``V+k`` in an
    atom whose time argument is not known yet (a shift, or arithmetic: ``cell(X+1)``)."""
    found: set[str] = set()
    if tm.multishot:
        return found
    for b in rule.body:
        if isinstance(b, Lit) and b.sign == POS and b.atom.pred == tm.time_pred:
            if len(b.atom.args) == 1 and isinstance(b.atom.args[0], Var):
                found.add(b.atom.args[0].name)
    maybe: set[str] = set()  # V of V+k in atoms whose time argument is not known yet
    values: set[str] = set()  # variables at the other arguments of time-indexed atoms
    for a, _ in atoms_of(rule):
        pos = tm.positions.get(key(a))
        # a predicate of facts and statics alone (num/1 of num(0..9), adj/2) has no time
        if pos is None and key(a) not in tm.statics and key(a) not in tm.derived_statics:
            # the time argument not known yet: any V+k may be it, unless V ranges over a
            # domain given by facts (succ(V,V+1) :- num(V), num(V+1).)
            maybe.update(
                v for t in a.args if (v := _shifted_var(t)) and v not in _domain_bound(rule, tm)
            )
        if pos is None or pos >= len(a.args):
            continue
        values.update(t.name for i, t in enumerate(a.args) if i != pos and isinstance(t, Var))
        # known: only that argument is time, V+1 elsewhere is arithmetic (val(V+1,T))
        arg = a.args[pos]
        if isinstance(arg, Var) and not arg.is_wild:
            found.add(arg.name)
        elif (v := _shifted_var(arg)) is not None:
            found.add(v)
    # X of at(X,T) is a value, so cell(X+1) beside it is arithmetic, not a time shift
    if weak:
        found.update(maybe - values - _successor_vars(rule, tm))
    if tm.horizon is not None:
        for c in _comparisons(rule):
            iv = interval_var(c)
            if iv is not None:
                if tm.horizon in {constant_of(iv[1].lo), constant_of(iv[1].hi)}:
                    found.add(iv[0])
                continue
            for side, other in ((c.left, c.right), (c.right, c.left)):
                if constant_of(other) == tm.horizon and not any(term_vars(other)):
                    found.update(term_vars(side))
    return found


def _derived_statics(rules: list[tuple[int, SourceStatement]], time_pred: str | None) -> set[Key]:
    """The predicates whose every rule is a fact or reads only such predicates (and
    comparisons): ``cell(X,Y) :- col(X), row(Y).``, ``adj(X,Y,X+1,Y) :- cell(X,Y),
    col(X+1).`` beside the instance's ``col/1`` and ``row/1`` facts. A predicate no rule
    defines is not among them (the instance may not be there), nor the time predicate."""
    bodies: dict[Key, list[list[Key]]] = {}
    for _, s in rules:
        rule = s.rule
        assert rule is not None
        if not isinstance(rule.head, Atom):
            for a, in_head in atoms_of(rule):
                if in_head:
                    bodies.setdefault(key(a), []).append([("", -1)])  # chosen: never static
            continue
        reads = [key(a) for b in rule.body for a, _ in body_atoms(b)]
        if any(not isinstance(b, Lit | Cmp) for b in rule.body):
            reads.append(("", -1))  # an aggregate or a conditional literal: not read here
        bodies.setdefault(key(rule.head), []).append(reads)
    static: set[Key] = set()
    changed = True
    while changed:
        changed = False
        for k, defs in bodies.items():
            if k in static or k[0] == time_pred:
                continue
            if all(all(r in static for r in reads) for reads in defs):
                static.add(k)
                changed = True
    return static


def _successor_vars(rule: Rule, tm: TimeModel) -> set[str]:
    """``L`` of ``cell(L), cell(L+1)`` (or ``cell(X,Y), cell(X+1,Y)``) in the body: both ends
    of a step over one domain, a successor relation (grid adjacency), not two time points.
    (A frame rule has ``f(T)`` in the body and ``f(T+1)`` in the head.)"""
    plain: set[tuple[str, int, str]] = set()
    shifted: set[tuple[str, int, str]] = set()
    for b in rule.body:
        if not (isinstance(b, Lit) and b.sign == POS) or key(b.atom) in tm.positions:
            continue
        for i, t in enumerate(b.atom.args):
            if isinstance(t, Var) and not t.is_wild:
                plain.add((b.atom.pred, i, t.name))
            elif (v := _shifted_var(t)) is not None:
                shifted.add((b.atom.pred, i, v))
    return {v for (p, i, v) in shifted if (p, i, v) in plain}


def _domain_bound(rule: Rule, tm: TimeModel) -> set[str]:
    """The variables of ``rule`` bound by a unary predicate of facts that is not time."""
    return {
        b.atom.args[0].name
        for b in rule.body
        if isinstance(b, Lit)
        and b.sign == POS
        and b.atom.pred in tm.domains
        and len(b.atom.args) == 1
        and isinstance(b.atom.args[0], Var)
    }


def _find_horizon(
    rules: list[tuple[int, SourceStatement]], time_pred: str | None, parsed: Parsed
) -> str | None:
    compared: Counter[str] = Counter()
    facts: Counter[str] = Counter()
    for _, s in rules:
        rule = s.rule
        assert rule is not None
        head = rule.head
        if time_pred and isinstance(head, Atom) and head.pred == time_pred and len(head.args) == 1:
            arg = head.args[0]
            if isinstance(arg, Interval) and (name := constant_of(arg.hi)) is not None:
                facts[name] += 1  # step(0..n) or step(0..n-1): the steps end at n
        tvars: set[str] = set()
        for b in rule.body:
            if isinstance(b, Lit) and b.atom.pred == time_pred and len(b.atom.args) == 1:
                tvars.update(term_vars(b.atom.args[0]))
        for a, _ in atoms_of(rule):
            tvars.update(v for t in a.args if (v := _shifted_var(t)))
        for c in _comparisons(rule):
            iv = interval_var(c)
            if iv is not None:
                name = constant_of(iv[1].hi)
                if name is not None:
                    compared[name] += 1  # T = 1..n: the time steps, bounded by n
                continue
            for side, other in ((c.left, c.right), (c.right, c.left)):
                name = constant_of(other)
                if name is not None and set(term_vars(side)) & tvars:
                    compared[name] += 1
    consts = {s.name for s in parsed.statements if s.kind == "const"}
    for pool in (compared, facts):
        if pool:
            names = [n for n, _ in pool.most_common()]
            declared = [n for n in names if n in consts] or names
            return declared[0]
    return None


def _find_positions(tm: TimeModel, rules: list[tuple[int, SourceStatement]]) -> None:
    """Fixpoint: time arguments of predicates, and each rule's time variable. First from
    what marks time for sure (``time(T)``, a bound by the horizon, a known time argument),
    then with the shifts ``V+k`` too: a rule that reads ``lane(X+1,z)`` before any rule
    has shown where ``at/3`` keeps its time would otherwise take ``X`` for the step."""
    for weak in (False, True):
        _positions_fixpoint(tm, rules, weak)


def _positions_fixpoint(
    tm: TimeModel, rules: list[tuple[int, SourceStatement]], weak: bool
) -> None:
    changed = True
    while changed:
        changed = False
        for idx, s in rules:
            rule = s.rule
            assert rule is not None
            if tm.multishot:
                tvar = tm.step_param
                cands = {tvar} if tvar else set()
            else:
                cands = _time_vars(rule, tm, weak)
            if len(cands) > 1:
                tm.rule_var[idx] = None  # several time points: a multi-time rule
                continue
            tvar = next(iter(cands)) if cands else None
            tm.rule_var[idx] = tvar
            for a, _ in atoms_of(rule):
                if a.pred == tm.time_pred and len(a.args) == 1:
                    continue  # the time domain itself is not a time-indexed predicate
                if key(a) in tm.statics:
                    continue
                for i, t in enumerate(a.args):
                    if _is_time_term(t, tvar, tm):
                        k = key(a)
                        if k not in tm.positions:
                            tm.positions[k] = i
                            changed = True
                        break


def _is_time_term(t: Term, tvar: str | None, tm: TimeModel) -> bool:
    if tm.multishot:
        return _param_offset(t, tm.step_param) is not None
    if tvar is not None and _offset(t, tvar) is not None:
        return True
    return tm.horizon is not None and _horizon_offset(t, tm.horizon) is not None


def _param_offset(t: Term, param: str | None) -> int | None:
    if param is None:
        return None
    if isinstance(t, Sym) and t.name == param:
        return 0
    if isinstance(t, BinOp) and t.op in "+-" and isinstance(t.left, Sym):
        if t.left.name == param and isinstance(t.right, Num):
            return t.right.value if t.op == "+" else -t.right.value
    return None


def _find_actions(tm: TimeModel, rules: list[tuple[int, SourceStatement]], extra: set[Key]) -> None:
    for idx, s in rules:
        rule = s.rule
        assert rule is not None
        if isinstance(rule.head, Choice):
            for e in rule.head.elements:
                k = key(e.lit.atom)
                if k not in tm.positions or k in tm.actions:
                    continue
                ref = offset_in(e.lit.atom.args[tm.positions[k]], tm.rule_var.get(idx), tm)
                if ref is not None and ref.offset is None:
                    continue  # a choice at a fixed time: the initial state, not an action
                tm.actions[k] = s.location
    for k in extra:
        if k in tm.positions:
            tm.actions.setdefault(k, SourceLocation("<directive>"))


def offset_in(term: Term, tvar: str | None, tm: TimeModel) -> TimeRef | None:
    """The time reference of a time argument in a rule whose time variable is ``tvar``."""
    if tm.multishot:
        off = _param_offset(term, tm.step_param)
        if off is not None:
            return TimeRef(offset=off)
        return TimeRef(absolute=term.value) if isinstance(term, Num) else None
    return time_ref(term, tvar, tm.horizon)


def _find_levels(tm: TimeModel, rules: list[tuple[int, SourceStatement]]) -> None:
    for k in tm.positions:
        tm.levels[k] = ACTION if k in tm.actions else STATE
    changed = True
    while changed:
        changed = False
        for idx, s in rules:
            rule = s.rule
            assert rule is not None
            head = rule.head
            if not isinstance(head, Atom) or key(head) not in tm.positions:
                continue
            hk = key(head)
            if tm.levels[hk] == ACTION:
                continue
            tvar = tm.rule_var.get(idx)
            href = offset_in(head.args[tm.positions[hk]], tvar, tm)
            if href is None or href.offset is None:
                continue
            for a, in_head in atoms_of(rule):
                if in_head or key(a) not in tm.positions:
                    continue
                if tm.levels[key(a)] != ACTION:
                    continue
                ref = offset_in(a.args[tm.positions[key(a)]], tvar, tm)
                if ref is not None and ref.offset == href.offset:
                    tm.levels[hk] = ACTION
                    changed = True
                    break
