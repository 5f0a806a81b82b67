"""A hand-written macro's own helper predicates read as the composition's.

A macro written by hand checks its move through a helper of its own (the study's
``ok(L1,L2,A,Ai,T)``) where the composition of its sequence has a renamed copy of the step's
helper with the macro's parameters in front (``changeAngle_release__ok_1(L1,..,A2,L1,L2,A1,A2,T)``).
:func:`match_helpers` finds a *helper map*: each argument of the macro's helper ``h`` is an
argument of the composition's ``g``, and every other argument of ``g`` holds one term (a
parameter of the macro or a constant) wherever ``g`` occurs. The macro's schema is rewritten
with ``h(u,T)`` as ``g(u placed, fillers, T)`` and the map is kept only when, so rewritten,
every rule and constraint of the macro that names the helper is one of the composition's that
names ``g`` and back (equal up to renaming, static conditions up to entailment: the unit
comparison of :mod:`macrogen.check.compare`). Names are never taken as evidence.

Why the rewrite keeps the macro's meaning for one macro step: the helper is read only where
it is safe to read it so (:func:`_readable`), that is every rule of the macro encoding that
names ``h`` has a positive action atom at the helper's own time, so in a step where the macro
alone occurs only the macro's own rules derive ``h``, all with the macro's parameters bound;
the map from ``h``'s arguments to ``g``'s is injective and its fillers are those bound
parameters or constants. A helper that any other rule (a static rule, a frame rule, another
arity) names, or that the choice rule reads, is left as it is, and differs.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace

from macrogen.check.compare import unit_equal
from macrogen.check.match import match_scope, rename_lit
from macrogen.check.sides import Side, Unit
from macrogen.model import (
    POS,
    ActionSchema,
    Agg,
    AggElem,
    Atom,
    BodyLit,
    Choice,
    Cmp,
    CondLit,
    Domain,
    Effect,
    Lit,
    LocalConstraint,
    Num,
    Rule,
    Signature,
    Str,
    Sym,
    Term,
    Var,
)

__all__ = ["HelperMap", "match_helpers"]

_TRIES = 256  # placements tried per pair of helpers; beyond it the pair stays unmatched


@dataclass(frozen=True)
class HelperMap:
    """``mine`` (the macro's helper) read as ``theirs`` (the composition's): argument ``i``
    of ``mine`` is argument ``places[i]`` of ``theirs``; ``fillers`` give the others (time,
    the last argument of both, is kept last)."""

    mine: Signature
    theirs: Signature
    places: tuple[int, ...]
    fillers: tuple[tuple[int, Term], ...]

    def atom(self, a: Atom) -> Atom:
        if a.pred != self.mine.name or a.neg:
            return a
        timed = len(a.args) == self.mine.arity
        if not timed and len(a.args) != self.mine.arity - 1:
            return a
        args: list[Term] = [Var("_")] * (self.theirs.arity - 1)
        for i, j in enumerate(self.places):
            args[j] = a.args[i]
        for j, t in self.fillers:
            args[j] = t
        if timed:
            args.append(a.args[-1])
        return Atom(self.theirs.name, tuple(args))

    def __str__(self) -> str:
        xs = [Var(f"X{i + 1}") for i in range(self.mine.arity - 1)]
        mine = Atom(self.mine.name, (*xs, Var("T")))
        return f"{mine} as {self.atom(mine)}"


# ---------------------------------------------------------------------------------------------
# atoms inside rules


def _body_atoms(b: BodyLit) -> Iterator[Atom]:
    if isinstance(b, Lit):
        yield b.atom
    elif isinstance(b, CondLit):
        yield b.lit.atom
        for c in b.condition:
            yield from _body_atoms(c)
    elif isinstance(b, Agg):
        for e in b.elements:
            yield from _body_atoms(e) if isinstance(e, CondLit) else _elem_atoms(e)


def _elem_atoms(e: AggElem) -> Iterator[Atom]:
    for c in e.condition:
        yield from _body_atoms(c)


def _rule_atoms(r: Rule) -> Iterator[Atom]:
    if isinstance(r.head, Atom):
        yield r.head
    elif isinstance(r.head, Choice):
        for e in r.head.elements:
            yield from _body_atoms(e)
    for b in r.body:
        yield from _body_atoms(b)


AtomMap = Callable[[Atom], Atom]


def _map_lit(x: Lit | Cmp, f: AtomMap) -> Lit | Cmp:
    return Lit(f(x.atom), x.sign) if isinstance(x, Lit) else x


def _map_cond(c: CondLit, f: AtomMap) -> CondLit:
    return CondLit(Lit(f(c.lit.atom), c.lit.sign), tuple(_map_lit(y, f) for y in c.condition))


def _map_body(b: BodyLit, f: AtomMap) -> BodyLit:
    if isinstance(b, Lit | Cmp):
        return _map_lit(b, f)
    if isinstance(b, CondLit):
        return _map_cond(b, f)
    elements = tuple(
        _map_cond(e, f)
        if isinstance(e, CondLit)
        else AggElem(e.terms, tuple(_map_lit(y, f) for y in e.condition))
        for e in b.elements
    )
    return replace(b, elements=elements)


def _map_rule(r: Rule, f: AtomMap) -> Rule:
    head = f(r.head) if isinstance(r.head, Atom) else r.head
    return Rule(head, tuple(_map_body(b, f) for b in r.body), r.location)


def translate(a: ActionSchema, hm: HelperMap) -> ActionSchema:
    """``a`` with every atom of ``hm.mine`` written as ``hm.theirs``."""
    f = hm.atom

    def eff(e: Effect) -> Effect:
        return replace(e, atom=f(e.atom), condition=tuple(_map_body(c, f) for c in e.condition))

    return replace(
        a,
        add=tuple(eff(e) for e in a.add),
        delete=tuple(eff(e) for e in a.delete),
        conditional=tuple(eff(e) for e in a.conditional),
        constraints=tuple(
            LocalConstraint(
                tuple(_map_body(b, f) for b in c.body), tuple(_map_rule(h, f) for h in c.helpers)
            )
            for c in a.constraints
        ),
        registry=tuple(_map_rule(r, f) for r in a.registry),
    )


# ---------------------------------------------------------------------------------------------
# which helpers may be read so


def _heads(side: Side) -> set[Signature]:
    out = set()
    for u in side.units:
        if u.kind == "rule" and u.items and u.items[0][0] == "head":
            lit = u.items[0][1]
            if isinstance(lit, Lit):
                out.add(Signature(lit.atom.pred, len(lit.atom.args)))
    return out


def _named(side: Side) -> set[str]:
    return {a.pred for u in side.units for _, b in u.items for a in _body_atoms(b)} | {
        a.pred for _, b in side.choice for a in _body_atoms(b)
    }


def _guarded(r: Rule, h: Signature, macro: Domain) -> bool:
    """Every atom of ``h`` in ``r`` has ``h``'s arity and the time of a positive action atom
    of ``r``'s body."""
    atoms = [a for a in _rule_atoms(r) if a.pred == h.name]
    if not atoms:
        return True
    if any(len(a.args) != h.arity or a.neg for a in atoms):
        return False
    names = {x.name: x.arity for x in macro.actions}
    times = set()
    for b in r.body:
        if isinstance(b, Lit) and b.sign == POS and names.get(b.atom.pred) == len(b.atom.args) - 1:
            i = macro.time_index(b.atom.pred, len(b.atom.args))
            if i is not None:
                times.add(b.atom.args[i])
    return all(a.args[-1] in times for a in atoms)


def _readable(h: Signature, schema: ActionSchema, base: Domain, macro: Domain) -> bool:
    """Whether the macro encoding's ``h`` may be read as a helper of one step (module doc)."""
    kinds = (*base.fluents, *base.statics, *base.derived, *macro.fluents, *macro.statics)
    if any(s.name == h.name for s in (*kinds, *macro.derived)):
        return False
    if macro.time_index(h.name, h.arity) != h.arity - 1:
        return False
    choice = (*schema.static, *schema.pre_other, *map(Lit, (*schema.pre, *schema.pre_neg)))
    if any(a.pred == h.name for b in choice for a in _body_atoms(b)):
        return False
    if not all(s.rule is None or _guarded(s.rule, h, macro) for s in macro.statements):
        return False
    return _defined_here(h, schema, macro)


def _defined_here(h: Signature, schema: ActionSchema, macro: Domain) -> bool:
    """Every rule of the encoding that derives ``h`` from the macro's atom is one of the
    schema's (the rewrite sees them all)."""
    theirs = 0
    for s in macro.statements:
        for r in (s.rule, *s.extra) if s.rule is not None else ():
            head = r.head
            if isinstance(head, Atom) and head.signature == h:
                named = any(
                    isinstance(b, Lit) and b.sign == POS and b.atom.pred == schema.name
                    for b in r.body
                )
                theirs += named
    helpers = [x for c in schema.constraints for x in c.helpers]
    ours = {
        str(r)
        for r in (*helpers, *schema.registry)
        if isinstance(r.head, Atom) and r.head.signature == h
    }
    return theirs == len(ours)


# ---------------------------------------------------------------------------------------------
# where each argument goes


def _fixed_term(t: Term, fixed: frozenset[str]) -> bool:
    if isinstance(t, Var):
        return t.name in fixed
    return isinstance(t, Num | Sym | Str)


def _determined(side: Side, g: Signature, fixed: frozenset[str]) -> dict[int, Term]:
    """The arguments of ``g`` (time excluded) that hold one fixed term wherever it occurs."""
    seen: dict[int, set[Term]] = {}
    for u in side.units:
        for _, b in u.items:
            for a in _body_atoms(b):
                if a.pred == g.name and len(a.args) in (g.arity, g.arity - 1):
                    for j in range(g.arity - 1):
                        seen.setdefault(j, set()).add(a.args[j])
    return {
        j: next(iter(ts))
        for j, ts in seen.items()
        if len(ts) == 1 and _fixed_term(next(iter(ts)), fixed)
    }


def _defining(side: Side, s: Signature) -> list[Unit]:
    out = []
    for u in side.units:
        if u.kind == "rule" and u.items and u.items[0][0] == "head":
            lit = u.items[0][1]
            if isinstance(lit, Lit) and lit.atom.signature == s:
                out.append(u)
    return out


def _allowed(
    mine: Side, theirs: Side, h: Signature, g: Signature, fixed: frozenset[str]
) -> list[set[int]]:
    """For each argument of ``h``, the arguments of ``g`` it may be: those that, in some
    rule of ``g`` whose body matches one of ``h``'s, hold the same term, for every rule of
    ``h``."""
    allowed: list[set[int]] = [set(range(g.arity - 1)) for _ in range(h.arity - 1)]
    defs_t = _defining(theirs, g)
    for u in _defining(mine, h):
        here: list[set[int]] = [set() for _ in range(h.arity - 1)]
        for v in defs_t:
            sigma = match_scope(u.items[1:], v.items[1:], fixed).sigma
            head = rename_lit(u.items[0][1], sigma)
            assert isinstance(head, Lit)
            other = v.items[0][1]
            assert isinstance(other, Lit)
            for i, t in enumerate(head.atom.args[:-1]):
                here[i].update(j for j, s in enumerate(other.atom.args[:-1]) if str(s) == str(t))
        allowed = [a & b for a, b in zip(allowed, here, strict=True)]
    return allowed


def _placements(
    allowed: Sequence[set[int]], determined: dict[int, Term], width: int
) -> Iterator[tuple[tuple[int, ...], tuple[tuple[int, Term], ...]]]:
    """Injective placements whose arguments left over are all determined."""
    for places in itertools.islice(itertools.product(*map(sorted, allowed)), _TRIES * 16):
        if len(set(places)) != len(places):
            continue
        rest = [j for j in range(width) if j not in places]
        if all(j in determined for j in rest):
            yield tuple(places), tuple((j, determined[j]) for j in rest)


# ---------------------------------------------------------------------------------------------
# the search


@dataclass
class HelperMatch:
    """The macro's schema with its helpers rewritten, the maps used and notes on them."""

    schema: ActionSchema
    maps: list[HelperMap] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def _units_of(side: Side, pred: str) -> list[Unit]:
    return [
        u for u in side.units if any(a.pred == pred for _, b in u.items for a in _body_atoms(b))
    ]


def _all_equal(mine: list[Unit], theirs: list[Unit], fixed: frozenset[str], rules: str) -> bool:
    if len(mine) != len(theirs):
        return False
    used: set[int] = set()
    for m in mine:
        j = next(
            (
                j
                for j, t in enumerate(theirs)
                if j not in used and unit_equal(m, t, fixed, rules) is not None
            ),
            None,
        )
        if j is None:
            return False
        used.add(j)
    return True


def match_helpers(
    schema: ActionSchema,
    base: Domain,
    macro: Domain,
    theirs: Side,
    side: Callable[[ActionSchema], Side],
    fixed: frozenset[str],
    rules: str,
) -> HelperMatch:
    """The macro's ``schema`` with each of its own helpers that is shown to be one of the
    composition's (``theirs``) rewritten as that one; ``side`` makes a schema comparable."""
    out = HelperMatch(schema)
    mine = side(schema)
    names_t, names_m = _named(theirs), _named(mine)
    free_t = sorted(g for g in _heads(theirs) - _heads(mine) if g.name not in names_m)
    for h in sorted(_heads(mine) - _heads(theirs)):
        if h.name in names_t or not _readable(h, schema, base, macro):
            continue
        for g in free_t:
            hm = _pair(out.schema, mine, theirs, h, g, side, fixed, rules)
            if hm is not None:
                out.schema, mine = translate(out.schema, hm), side(translate(out.schema, hm))
                out.maps.append(hm)
                out.notes.append(f"helper {h} read as {g}: {hm}, their rules equal")
                free_t.remove(g)
                break
    return out


def _pair(
    schema: ActionSchema,
    mine: Side,
    theirs: Side,
    h: Signature,
    g: Signature,
    side: Callable[[ActionSchema], Side],
    fixed: frozenset[str],
    rules: str,
) -> HelperMap | None:
    """The first placement of ``h`` in ``g`` under which the units naming them are equal."""
    if h.arity > g.arity:
        return None
    allowed = _allowed(mine, theirs, h, g, fixed)
    determined = _determined(theirs, g, fixed)
    want = _units_of(theirs, g.name)
    for places, fillers in itertools.islice(_placements(allowed, determined, g.arity - 1), _TRIES):
        hm = HelperMap(h, g, places, fillers)
        if _all_equal(_units_of(side(translate(schema, hm)), g.name), want, fixed, rules):
            return hm
    return None
