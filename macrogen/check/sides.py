"""An action schema as the symbolic check compares it: the literals of its choice rule, and
one *unit* per effect, local constraint and auxiliary rule, each with the variables that are
its own (every variable of a rule that is not an argument of the action is local to it).

Both sides are normalised the same way: atoms of time-indexed predicates written with the
time variable ``T`` in a schema-level literal lose it (the parser writes them without, the
composer with), comparisons are oriented (``X > Y`` is ``Y < X``; the sides of ``=`` and
``!=`` are sorted), and effects that change nothing under one action per step are left out
(a delete of an atom the action needs false; an add of an atom the action needs true and
never deletes), since an encoding may or may not write them.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from macrogen.check.match import Item
from macrogen.model import (
    NOT,
    POS,
    ActionSchema,
    Atom,
    BodyLit,
    Cmp,
    Effect,
    Lit,
    Rule,
    Var,
    term_vars,
)

__all__ = ["Side", "Unit", "side_of"]

TIME = Var("T")
Origin = Callable[[str, BodyLit | Effect], str]


@dataclass(frozen=True)
class Unit:
    """One effect, local constraint or auxiliary rule: its items (``head`` first for effects
    and rules; ``static`` items may differ by entailment), its text in clingo syntax, the
    fluent atom it writes (for effects) and the step it comes from."""

    kind: str  # add, delete, conditional, constraint, rule
    items: tuple[Item, ...]
    text: str
    fluent: Atom | None = None
    origin: str = ""


@dataclass
class Side:
    """The macro (or the composition) as compared: the choice rule's items with their
    texts and origins, its upper bound, its units."""

    choice: list[Item] = field(default_factory=list)
    origins: list[str] = field(default_factory=list)
    upper: str | None = None
    units: list[Unit] = field(default_factory=list)


def _canon(b: BodyLit) -> BodyLit:
    if isinstance(b, Cmp):
        if b.op in (">", ">="):
            return Cmp("<" if b.op == ">" else "<=", b.right, b.left)
        if b.op in ("=", "!=") and str(b.right) < str(b.left):
            return Cmp(b.op, b.right, b.left)
    return b


def _untime(b: BodyLit, timed: set[tuple[str, int]]) -> BodyLit:
    """A schema-level literal without the time argument ``T`` of a time-indexed atom."""
    if isinstance(b, Lit):
        a = b.atom
        if a.args and a.args[-1] == TIME and (a.pred, len(a.args)) in timed:
            return Lit(Atom(a.pred, a.args[:-1], a.neg), b.sign)
    return _canon(b)


def _is_macro_atom(b: BodyLit, name: str, params: Sequence[str]) -> bool:
    want = Atom(name, (*(Var(p) for p in params), TIME))
    return isinstance(b, Lit) and b.sign == POS and b.atom == want


def _tag(b: BodyLit, state: set[tuple[str, int]]) -> str:
    """``static`` for a static atom or a comparison, ``cond`` for what reads the state."""
    if isinstance(b, Cmp):
        return "static"
    if isinstance(b, Lit) and (b.atom.pred, len(b.atom.args)) not in state:
        return "static"
    return "cond"


def _noop(e: Effect, kind: str, schema: ActionSchema) -> bool:
    """An effect that changes nothing where the action applies (one action per step)."""
    if kind == "delete":
        return e.via != "strongneg" and e.atom in schema.pre_neg
    if kind != "add" or e.condition or e.atom not in schema.pre:
        return False
    return not any(
        d.atom.pred == e.atom.pred and len(d.atom.args) == len(e.atom.args) for d in schema.delete
    )


@dataclass(frozen=True)
class _Norm:
    name: str
    params: tuple[str, ...]
    timed: set[tuple[str, int]]  # (pred, arity with time) of time-indexed predicates
    state: set[tuple[str, int]]  # (pred, arity without time) of state-reading predicates
    origin: Origin

    def lit(self, b: BodyLit) -> BodyLit:
        return _untime(b, self.timed)

    def rule_items(self, r: Rule) -> list[Item] | None:
        """A rule's items without the macro's own atom; ``None`` for a head that is not an
        atom (the checker does not compare choice heads of helpers)."""
        items: list[Item] = []
        if r.head is not None:
            if not isinstance(r.head, Atom):
                return None
            items.append(("head", Lit(r.head)))
        for b in r.body:
            if not _is_macro_atom(b, self.name, self.params):
                items.append((_tag(_canon(b), self.state), _canon(b)))
        return items


def _covers(general: Effect, e: Effect, params: Sequence[str]) -> bool:
    """``general`` deletes every atom that ``e`` deletes, wherever the action applies: it
    has no condition, and each of its arguments is ``_``, a variable of its own that occurs
    once, or ``e``'s argument there over the action's parameters only."""
    g, a = general.atom, e.atom
    if general.condition or g.signature != a.signature:
        return False
    once = Counter(v for t in g.args for v in term_vars(t))
    for x, y in zip(g.args, a.args, strict=True):
        if isinstance(x, Var) and (x.is_wild or (x.name not in params and once[x.name] == 1)):
            continue
        if x != y or set(term_vars(x)) - set(params):
            return False
    return True


def _subsumed(schema: ActionSchema) -> set[int]:
    """The deletes that another of the action's deletes covers (:func:`_covers`; of two that
    cover each other, the later): the atoms deleted are the same without them, as a frame
    exception and as a strong negation alike. The composer writes `move(B,X) ; move(B,Y)`'s
    first delete as `on(B,D) : D != Y` beside the second's `on(B,_)`."""
    ds, params = schema.delete, schema.params
    return {
        i
        for i, e in enumerate(ds)
        if any(
            j != i and _covers(g, e, params) and (j < i or not _covers(e, g, params))
            for j, g in enumerate(ds)
        )
    }


def _effects(n: _Norm, schema: ActionSchema) -> Iterable[Unit]:
    subsumed = _subsumed(schema)
    for kind, effects in (
        ("add", schema.add),
        ("delete", schema.delete),
        ("conditional", schema.conditional),
    ):
        for i, e in enumerate(effects):
            if _noop(e, kind, schema) or (kind == "delete" and i in subsumed):
                continue
            cond = [n.lit(c) for c in e.condition]
            items = [("head", Lit(e.atom)), *((_tag(c, n.state), c) for c in cond)]
            shown = Effect(e.atom, tuple(cond))
            yield Unit(kind, tuple(items), str(shown), e.atom, n.origin(kind, e))


def side_of(
    schema: ActionSchema,
    timed: set[tuple[str, int]],
    origin: Origin,
    rules: Sequence[Rule] = (),
) -> Side:
    """The comparable form of ``schema``; ``rules`` are rules of the composer's own (with
    the macro atom in their bodies), read as auxiliary rules and local constraints."""
    state = {(n, a - 1) for n, a in timed}
    n = _Norm(schema.name, schema.params, timed, state, origin)
    side = Side(upper=None if schema.choice_upper is None else str(schema.choice_upper))
    for tag, lits in (
        ("static", schema.static),
        ("pre", [Lit(a) for a in schema.pre]),
        ("pre_neg", [Lit(a, NOT) for a in schema.pre_neg]),
        ("pre_other", schema.pre_other),
    ):
        for b in lits:
            item = (tag, n.lit(b))
            if item not in side.choice:
                side.choice.append(item)
                side.origins.append(origin(tag, b))
    units = list(_effects(n, schema))
    for c in schema.constraints:
        body = [n.lit(b) for b in c.body]
        items = tuple((_tag(b, state), b) for b in body)
        units.append(Unit("constraint", items, str(Rule(None, (_macro_lit(n), *body)))))
        units.extend(_rule_unit(n, h) for h in c.helpers)
    units.extend(_rule_unit(n, r) for r in schema.registry)
    for r in rules:
        if r.head is None:
            body = [n.lit(b) for b in r.body if not _is_macro_atom(b, n.name, n.params)]
            items = tuple((_tag(b, state), b) for b in body)
            units.append(Unit("constraint", items, str(Rule(None, (_macro_lit(n), *body)))))
        else:
            units.append(_rule_unit(n, r))
    for u in units:
        if u not in side.units:
            side.units.append(u)
    return side


def _macro_lit(n: _Norm) -> Lit:
    return Lit(Atom(n.name, (*(Var(p) for p in n.params), TIME)))


def _rule_unit(n: _Norm, r: Rule) -> Unit:
    items = n.rule_items(r)
    body = [b for b in r.body if not _is_macro_atom(b, n.name, n.params)]
    text = str(Rule(r.head, (_macro_lit(n), *body)))
    if items is None:
        return Unit("rule", (("text", Lit(Atom(text))),), text)
    return Unit("rule", tuple(items), text)
