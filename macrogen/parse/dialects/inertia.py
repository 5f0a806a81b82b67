"""Inertia written as a choice rule (the Potassco guide's style), read as a frame axiom.

::

    { on(B,X,T) } :- on(B,X,T-1), time(T).                    % may keep what held
    on(B,X,T) :- move(B,X,T).                                 % an effect forces the new place
    :- block(B), time(T), not 1 { on(B,X,T) : place(X) } 1.   % exactly one place per block

The choice may keep a fluent that held the step before, and nothing else; the constraint (the
*pin*) says that each key (``B``) has exactly one value (``X``) at every step. From a state
where the pin holds, a key that no effect changes must keep its one value, and a key that an
effect gives a new value must drop the old one: the frame axiom
``on(B,X,T) :- on(B,X,T-1), time(T), not on__moved(B,T).`` with ``on__moved(B,T) :-
move(B,X,T).`` for each effect. The rewrite writes exactly that (in the user's own time
convention, before the other dialects), and keeps the pin. It is read so only when:

- the choice rule has one element, no condition, and reads only the kept atom and the time
  scaffolding (the time predicate, comparisons of the time variable);
- one constraint pins the fluent: ``not 1 { f(K,V,T) : d(V) } 1`` or ``#count{ V : f(K,V,T),
  d(V) } != 1`` (distinct variables, the values counted under static conditions), its other
  literals static atoms over the key and the time predicate only (no comparison: it holds at
  every step, time 0 included, so every state the instance starts from satisfies it); or two
  such constraints over the same key do, one for at most one value (``2 { .. }``,
  ``#count{..} > 1``, or ``:- f(K,V,T), f(K,W,T), V != W.``) and one for at least one
  (``not 1 { .. }``, ``#count{..} = 0``), see :mod:`~macrogen.parse.dialects.pins`: their
  static atoms are then the pin's (every atom of the fluent satisfies both, so at most one
  and at least one is exactly one);
- no other choice rule chooses the fluent at a step;
- every other rule for the fluent is an effect (it names an action) or holds at a constant
  time (the initial state), and every effect's key and value satisfy the pin's static atoms
  where its action's choice rule or the effect itself says so literally.

Otherwise it is refused with its place and the condition that fails. What the pin's static
atoms do not cover (an initial atom of a key or value outside them, which the choice could
drop) can only be seen with the instance: :meth:`Pinned.unpinned_rules` gives the rules that
find such an atom, and :func:`macrogen.plan.program.load_program` refuses the instance.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from macrogen.asp import Parsed, SourceStatement
from macrogen.errors import ClassificationError, SourceLocation
from macrogen.model import (
    NOT,
    POS,
    Agg,
    Atom,
    BodyLit,
    Choice,
    Cmp,
    CondLit,
    Lit,
    Rule,
    Term,
    Var,
    plus,
    simplify,
    term_vars,
)
from macrogen.parse.dialects.common import with_rule, without_statements
from macrogen.parse.dialects.pins import AT_LEAST, AT_MOST, EXACTLY, pairwise, pin_aggregate
from macrogen.timing import Key, TimeModel, key

__all__ = ["Pinned", "read_choice_inertia"]

_Pin = tuple[tuple[int, ...], list[Atom]]  # the key positions and the pin's static atoms


@dataclass(frozen=True)
class _Half:
    """A constraint that says at most one or at least one value per key: its pin, or why
    it is none."""

    kind: str
    atom: Atom
    where: SourceLocation
    pin: _Pin | None
    error: ClassificationError | None = None


@dataclass(frozen=True)
class Pinned:
    """A fluent whose inertia was a choice rule: its key positions, the pin's static atoms
    over the key (its variables ``CHK_KEY_j`` for position ``j``) and where the choice is."""

    fluent: Key
    keys: tuple[int, ...]
    domain: tuple[Atom, ...]
    location: str

    def unpinned_rules(self, time: int) -> list[str]:
        """Rules that derive ``chk__unpinned`` from an atom of the fluent at ``time`` (time
        last, as in the internal form) whose key or value the pin does not cover."""
        args = [f"{_KEY}_{j}" for j in range(self.fluent[1] - 1)]
        atom = f"{self.fluent[0]}({','.join([*args, str(time)])})"
        return [f"chk__unpinned :- {atom}, not {d}." for d in self.domain]


def _kept(rule: Rule, positions: dict[Key, int]) -> tuple[Atom, Atom] | None:
    """(head, kept atom) when ``rule`` is ``{ f(X,t) } :- f(X,t-1), ..``."""
    head = rule.head
    if not isinstance(head, Choice) or len(head.elements) != 1:
        return None
    h = head.elements[0].lit.atom
    i = positions.get(key(h))
    if i is None:
        return None
    for b in rule.body:
        if isinstance(b, Lit) and b.sign == POS and key(b.atom) == key(h):
            a = b.atom
            same = a.args[:i] + a.args[i + 1 :] == h.args[:i] + h.args[i + 1 :]
            if same and simplify(plus(a.args[i], 1)) == simplify(h.args[i]):
                return h, a
    return None


def _scaffolding(b: BodyLit, tm: TimeModel, var: str) -> bool:
    if isinstance(b, Lit) and b.sign == POS and b.atom.pred == tm.time_pred:
        return True
    if isinstance(b, Cmp):
        names = {*term_vars(b.left), *term_vars(b.right)}
        return names <= {var}
    return False


@dataclass
class _Reader:
    parsed: Parsed
    tm: TimeModel

    def fail(self, why: str, where: SourceLocation) -> ClassificationError:
        return ClassificationError(f"inertia written as a choice rule is not read: {why}", where)

    def pin(self, f: Key, where: SourceLocation) -> _Pin:
        """The key positions of ``f`` and the pin's static atoms (its body's and its
        element's, their variables named by the positions of ``f``): one constraint that says
        exactly one value per key, else one that says at most one and one that says at least
        one over the same key (:mod:`~macrogen.parse.dialects.pins`)."""
        i = self.tm.positions[f]
        halves: list[_Half] = []
        for s in self.parsed.statements:
            r = s.rule
            if r is None or r.head is not None:
                continue
            aggs = [(b, p) for b in r.body if (p := pin_aggregate(b, f)) is not None]
            if len(aggs) == 1:
                b, (atom, cond, kind) = aggs[0]
                if kind == EXACTLY:
                    return self._pin_of(r, b, atom, cond, f, s.location)
                halves.append(self._half(kind, atom, s.location, self._pin_of, r, b, atom, cond, f))
            elif not aggs and (pw := pairwise(r, f, i)) is not None:
                halves.append(self._half(AT_MOST, pw[0], s.location, self._pairwise_pin, r, *pw, f))
        return self._pair(f, halves, where)

    def _half(
        self, kind: str, atom: Atom, where: SourceLocation, read: Callable[..., _Pin], *args: Any
    ) -> _Half:
        """A half of a pin, or why it is none (said only when no pair is found)."""
        try:
            return _Half(kind, atom, where, read(*args, where))
        except ClassificationError as e:
            return _Half(kind, atom, where, None, e)

    def _pair(self, f: Key, halves: list[_Half], where: SourceLocation) -> _Pin:
        most = [h for h in halves if h.kind == AT_MOST and h.pin is not None]
        least = [h for h in halves if h.kind == AT_LEAST and h.pin is not None]
        for m in most:
            for lo in least:
                assert m.pin is not None and lo.pin is not None
                if m.pin[0] == lo.pin[0]:  # the same key positions
                    return m.pin[0], list(dict.fromkeys((*m.pin[1], *lo.pin[1])))
        bad = next((h.error for h in halves if h.error is not None), None)
        if bad is not None:
            raise bad
        if most and least:
            m, lo = most[0], least[0]
            raise self.fail(
                f"the constraint at {m.where} says {AT_MOST} value of {f[0]}/{f[1]} "
                f"{_per(m)} and this one {AT_LEAST} {_per(lo)}: a pin needs both over the "
                f"same key, else the choice rule at {where} is no frame axiom",
                lo.where,
            )
        if most or least:
            h = (most or least)[0]
            other = AT_LEAST if h.kind == AT_MOST else AT_MOST
            may = (
                "drop a key's value in any step"
                if h.kind == AT_MOST
                else "keep a key's old value beside the new one an effect gives"
            )
            raise self.fail(
                f"this constraint says {h.kind} value of {f[0]}/{f[1]} {_per(h)}, but no "
                f"constraint says {other} over the same key: the choice rule at {where} "
                f"may {may}",
                h.where,
            )
        raise self.fail(
            f"no constraint pins {f[0]}/{f[1]} (':- k(K), time(T), not 1 {{ {f[0]}(K,V,T) : "
            "d(V) } 1.', or one constraint for at most one value per key and one for at "
            "least one): the choice may drop it in any step",
            where,
        )

    def _static(self, b: BodyLit) -> bool:
        return (
            isinstance(b, Lit)
            and b.sign == POS
            and not self.tm.is_timed(b.atom)
            and b.atom.pred != self.tm.time_pred
        )

    def _pin_of(
        self,
        r: Rule,
        agg: BodyLit,
        atom: Atom,
        cond: tuple[BodyLit, ...],
        f: Key,
        where: SourceLocation,
    ) -> _Pin:
        i = self.tm.positions[f]
        statics = self._every_step([b for b in r.body if b is not agg], atom, f, True, where)
        outside = {v for b in statics for v in term_vars_of(b)}
        keys = tuple(j for j, t in enumerate(atom.args) if j != i and str(t) in outside)
        values = {str(atom.args[j]) for j in range(len(atom.args)) if j != i and j not in keys}
        if outside - {str(atom.args[j]) for j in keys}:
            raise self.fail("the pin's static atoms must range over the fluent's key", where)
        if not all(self._static(c) for c in cond) or not _counts(agg, values):
            raise self.fail(
                "the pin must count the fluent's values under static conditions only", where
            )
        return keys, self._domain(atom, i, (*statics, *cond))

    def _pairwise_pin(self, r: Rule, atom: Atom, cmp: Cmp, f: Key, where: SourceLocation) -> _Pin:
        """`:- f(K,V,T), f(K,W,T), V != W.`: the key is every argument the two atoms share."""
        i = self.tm.positions[f]
        rest = [b for b in r.body if b is not cmp and not (isinstance(b, Lit) and key(b.atom) == f)]
        statics = self._every_step(rest, atom, f, False, where)
        value = {*term_vars(cmp.left), *term_vars(cmp.right)}
        keys = tuple(j for j, t in enumerate(atom.args) if j != i and str(t) not in value)
        if {v for b in statics for v in term_vars_of(b)} - {str(atom.args[j]) for j in keys}:
            raise self.fail("the pin's static atoms must range over the fluent's key", where)
        return keys, self._domain(atom, i, statics)

    def _every_step(
        self, rest: list[BodyLit], atom: Atom, f: Key, bound: bool, where: SourceLocation
    ) -> list[BodyLit]:
        """The static literals of a pin's body besides its atom, once its other literals are
        the time predicate of the atom's step (needed when ``bound``: to bind the step) and
        the atom's arguments distinct variables."""
        i = self.tm.positions[f]
        statics = [b for b in rest if self._static(b)]
        timing = [b for b in rest if b not in statics]
        time = atom.args[i]
        at_every_step = (bool(timing) or not bound) and all(
            isinstance(b, Lit)
            and b.sign == POS
            and b.atom.pred == self.tm.time_pred
            and b.atom.args == (time,)
            for b in timing
        )
        if not isinstance(time, Var) or not at_every_step:
            raise self.fail(
                f"the constraint that pins {f[0]}/{f[1]} must hold at every step (its body: "
                "static atoms and the time predicate of the pinned atom's step, no comparison)",
                where,
            )
        args = [t for j, t in enumerate(atom.args) if j != i]
        if not all(isinstance(t, Var) and not t.is_wild for t in args) or len(
            set(map(str, args))
        ) != len(args):
            raise self.fail("the pin's atom must have distinct variables only", where)
        return statics

    @staticmethod
    def _domain(atom: Atom, i: int, lits: tuple[BodyLit, ...] | list[BodyLit]) -> list[Atom]:
        names = {str(t): j for j, t in enumerate(atom.args) if j != i}
        return [_rename(b.atom, names) for b in lits if isinstance(b, Lit)]


def _per(h: _Half) -> str:
    """Over which key a half pins, in its own atom's words: ``per B (on(B,X,T))``."""
    assert h.pin is not None
    names = ",".join(str(h.atom.args[j]) for j in h.pin[0])
    return f"per {names} ({h.atom})" if names else f"in a step ({h.atom})"


def _counts(agg: BodyLit, values: set[str]) -> bool:
    """A ``#count`` element's terms are the fluent's values (a set aggregate counts atoms)."""
    assert isinstance(agg, Agg)
    e = agg.elements[0]
    if isinstance(e, CondLit):
        return True
    return len(e.terms) == len(values) and {str(t) for t in e.terms} == values


def term_vars_of(b: BodyLit) -> set[str]:
    return set(b.vars()) if isinstance(b, Lit | Cmp) else set()


_KEY = "CHK_KEY"


def _rename(a: Atom, keys: dict[str, int]) -> Atom:
    """``a`` with the key variables named by their positions (``CHK_KEY_0``)."""
    return Atom(
        a.pred,
        tuple(
            Var(f"{_KEY}_{keys[t.name]}") if isinstance(t, Var) and t.name in keys else t
            for t in a.args
        ),
    )


def _filled(a: Atom, args: tuple[Term, ...]) -> str:
    sub = {f"{_KEY}_{j}": t for j, t in enumerate(args)}
    return str(Atom(a.pred, tuple(sub.get(str(t), t) for t in a.args)))


def _chosen(parsed: Parsed, inertia: set[Key]) -> dict[Key, list[Rule]]:
    """The actions (predicates chosen by the other choice rules) and their choice rules."""
    out: dict[Key, list[Rule]] = {}
    for s in parsed.statements:
        if s.rule is not None and isinstance(s.rule.head, Choice):
            for e in s.rule.head.elements:
                k = key(e.lit.atom)
                if k not in inertia:
                    out.setdefault(k, []).append(s.rule)
    return out


def _said(action: Atom, rules: list[Rule]) -> set[str]:
    """The static atoms that the choice rule of ``action`` states, in ``action``'s terms."""
    from macrogen.walk import subst_rule

    out: set[str] = set()
    for r in rules:
        assert isinstance(r.head, Choice)
        for e in r.head.elements:
            h = e.lit.atom
            if key(h) != key(action) or not all(isinstance(t, Var) for t in h.args):
                continue
            sub = {
                t.name: a for t, a in zip(h.args, action.args, strict=True) if isinstance(t, Var)
            }
            body = subst_rule(Rule(None, (*e.condition, *r.body)), sub).body
            out.update(str(b.atom) for b in body if isinstance(b, Lit) and b.sign == POS)
    return out


def read_choice_inertia(parsed: Parsed, tm: TimeModel) -> tuple[Parsed, tuple[Pinned, ...]]:
    """``parsed`` with each choice rule of inertia written as its frame axiom and the
    auxiliaries of its effects (module doc); the fluents so read."""
    found: dict[int, tuple[Atom, Atom]] = {}
    for i, s in enumerate(parsed.statements):
        pair = _kept(s.rule, tm.positions) if s.rule is not None else None
        if pair is not None:
            found[i] = pair
    if not found:
        return parsed, ()
    rd = _Reader(parsed, tm)
    fluents = {key(h): i for i, (h, _) in found.items()}
    actions = _chosen(parsed, set(fluents))
    pins: dict[Key, _Pin] = {}
    for i, (h, old) in found.items():
        s = parsed.statements[i]
        rule = s.rule
        assert rule is not None and isinstance(rule.head, Choice)
        time = h.args[tm.positions[key(h)]]
        var = next(iter(term_vars(time)), "")
        element = rule.head.elements[0]
        others = [b for b in rule.body if b != Lit(old)]
        if element.condition or not all(_scaffolding(b, tm, var) for b in others):
            raise rd.fail(
                "its choice rule must read only the atom it keeps and the time steps",
                s.location,
            )
        pins[key(h)] = rd.pin(key(h), s.location)
    for i, s in enumerate(parsed.statements):
        head = s.rule.head if s.rule is not None else None
        if i not in found and isinstance(head, Choice):
            for e in head.elements:
                t = tm.time_arg(e.lit.atom)
                if key(e.lit.atom) in pins and t is not None and list(term_vars(t)):
                    raise rd.fail(
                        f"another choice rule chooses {e.lit.atom.pred} at a step", s.location
                    )
    taken = _taken(parsed, tm, actions, pins)
    out = without_statements(parsed)
    seen = {str(s.rule) for s in parsed.statements if s.rule is not None}
    for i, s in enumerate(parsed.statements):
        if i in found:
            out.statements.append(with_rule(s, _frame(s, found[i], pins, tm, taken)))
            continue
        out.statements.append(s)
        aux = _moved(rd, s, pins, actions, tm, taken)
        if aux is not None and str(aux) not in seen:
            seen.add(str(aux))
            out.statements.append(SourceStatement("rule", str(aux), s.location, s.program, aux))
    pinned = tuple(
        Pinned(k, pins[k][0], tuple(pins[k][1]), str(parsed.statements[i].location))
        for k, i in fluents.items()
    )
    return out, pinned


def _taken(
    parsed: Parsed,
    tm: TimeModel,
    actions: dict[Key, list[Rule]],
    pins: dict[Key, tuple[tuple[int, ...], list[Atom]]],
) -> set[str]:
    """The predicate names the auxiliaries may not take: every name of the program, except
    an auxiliary's own name where each of its rules is the auxiliary of an effect (a macro
    encoding macrogen wrote has them)."""
    names = {p for p, _ in tm.positions} | {p for p, _ in actions}
    names |= {a.pred for s in parsed.statements if s.rule for a in _heads_and_body(s.rule)}
    for f in pins:
        own = f"{f[0]}__moved"
        rules = [s.rule for s in parsed.statements if s.rule and _head_pred(s.rule) == own]
        effects = {str(s.rule.body) for s in parsed.statements if s.rule and _head_key(s.rule) == f}
        if rules and all(str(r.body) in effects for r in rules):
            names.discard(own)
    return names


def _heads_and_body(r: Rule) -> list[Atom]:
    out = [r.head] if isinstance(r.head, Atom) else []
    return out + [b.atom for b in r.body if isinstance(b, Lit)]


def _head_pred(r: Rule) -> str | None:
    return r.head.pred if isinstance(r.head, Atom) else None


def _head_key(r: Rule) -> Key | None:
    return key(r.head) if isinstance(r.head, Atom) else None


def _moved_name(f: Key, taken: set[str]) -> str:
    name = f"{f[0]}__moved"
    while name in taken:
        name += "_"
    return name


def _frame(
    s: SourceStatement,
    kept: tuple[Atom, Atom],
    pins: dict[Key, tuple[tuple[int, ...], list[Atom]]],
    tm: TimeModel,
    taken: set[str],
) -> Rule:
    h, _ = kept
    assert s.rule is not None
    keys, _ = pins[key(h)]
    i = tm.positions[key(h)]
    moved = Atom(_moved_name(key(h), taken), (*(h.args[j] for j in keys), h.args[i]))
    return Rule(h, (*s.rule.body, Lit(moved, NOT)), s.rule.location)


def _moved(
    rd: _Reader,
    s: SourceStatement,
    pins: dict[Key, tuple[tuple[int, ...], list[Atom]]],
    actions: dict[Key, list[Rule]],
    tm: TimeModel,
    taken: set[str],
) -> Rule | None:
    """For an effect on a pinned fluent, the rule that says its key changes."""
    r = s.rule
    if r is None or not isinstance(r.head, Atom) or key(r.head) not in pins:
        return None
    h = r.head
    i = tm.positions[key(h)]
    if not list(term_vars(h.args[i])):
        return None  # the initial state
    acts = [
        b.atom for b in r.body if isinstance(b, Lit) and b.sign == POS and key(b.atom) in actions
    ]
    if len(acts) != 1:
        raise rd.fail(
            f"this rule derives {h.pred}/{len(h.args)}, whose inertia is a choice rule, but "
            "names no action (one): which steps change it cannot be told",
            s.location,
        )
    keys, domain = pins[key(h)]
    args = h.args
    said = _said(acts[0], actions[key(acts[0])]) | {
        str(b.atom) for b in r.body if isinstance(b, Lit) and b.sign == POS
    }
    for d in domain:
        if _filled(d, args) not in said:
            raise rd.fail(
                f"this effect gives {h.pred}/{len(h.args)} a key or value that the constraint "
                f"pinning it may not cover: {_filled(d, args)} is not stated by it or by its "
                "action's choice rule",
                s.location,
            )
    return Rule(Atom(_moved_name(key(h), taken), (*(h.args[j] for j in keys), h.args[i])), r.body)
