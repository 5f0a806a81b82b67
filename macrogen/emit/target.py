"""Where the macro encoding's rules go: the base encoding's convention and parts.

In: the parsed :class:`~macrogen.model.Domain` and the macros (:class:`Section`, one per
composition). Out: internal rules as the encoding's own convention writes them (for a
multi-shot program, placed into its ``base`` / ``step(t)`` / ``check(t)`` parts), and the
literals every macro's rules share (a literal at the step ``T``, the steps a macro may take).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

from macrogen.asp import SourceStatement
from macrogen.compose import Composition
from macrogen.errors import SourceLocation
from macrogen.incremental import PARAM, place_rule
from macrogen.model import (
    WILD,
    Atom,
    BinOp,
    BodyLit,
    Cmp,
    Domain,
    Lit,
    Num,
    Rule,
    Sym,
    Term,
    Var,
    map_rule,
    map_terms,
)
from macrogen.parse.dialects import Convention, MultiShot, writer_for
from macrogen.timing import ACTION, STATE, TimeModel
from macrogen.walk import map_atoms

__all__ = ["T1", "Section", "T", "Target"]

T = Var("T")
T1 = BinOp("+", T, Num(1))


@dataclass
class Section:
    """One macro of the encoding: its composition, and its atom at the step ``T``."""

    comp: Composition

    @property
    def name(self) -> str:
        return self.comp.macro.name

    @property
    def atom(self) -> Atom:
        return Atom(self.name, (*(Var(p) for p in self.comp.macro.schema.params), T))

    def pattern(self, fill: dict[int, Term]) -> Atom:
        """The macro's atom with ``fill`` at some parameter positions and ``_`` elsewhere."""
        n = len(self.comp.macro.schema.params)
        return Atom(self.name, (*(fill.get(i, WILD) for i in range(n)), T))


class Target:
    """The base encoding's convention, and the predicates the macro encoding adds (all of
    the step, written like actions; :mod:`.deletes` adds its auxiliaries to :attr:`new`
    before any rule is written)."""

    def __init__(self, domain: Domain, macros: list[Section]) -> None:
        self.d = domain
        self.macros = macros
        self.back = writer_for(domain)
        self._tm: TimeModel | None = None
        self.names = {sec.name for sec in macros}
        self.new: set[tuple[str, int]] = set()
        for sec in macros:
            self.new.add((sec.name, len(sec.comp.macro.schema.params) + 1))
            self.new.update((sig.name, sig.arity) for sig in sec.comp.aux)

    @property
    def multishot(self) -> MultiShot | None:
        conv = self.d.convention
        return conv.multishot if isinstance(conv, Convention) else None

    def text(self, rule: Rule) -> str:
        """An internal rule as the encoding's own convention writes it (for a multi-shot
        program: in the part it belongs to, without the part's header)."""
        if self.multishot is None:
            return str(self.back.rule(rule, self.new))
        return "\n".join(str(r) for _, r in self.placed(rule))

    def placed(self, rule: Rule) -> list[tuple[str, Rule]]:
        """An internal rule placed into the user's parts (base, step(t), check(t))."""
        ms = self.multishot
        assert ms is not None
        placed = place_rule(rule, "T", self._time_model(), _origin(rule))
        out = []
        for part, r in placed:
            r = map_atoms(r, lambda a: self.back.atom(a, self.new))
            param = ms.step_param if part == "step" else ms.check_param
            if param and param != PARAM:
                r = map_rule(r, partial(_renamed_param, param=param))
            out.append((part, r))
        return out

    def parts(self, placed: list[tuple[str, Rule]]) -> list[str]:
        """Placed rules under their parts' headers, in the user's parameter names."""
        ms = self.multishot
        assert ms is not None
        out: list[str] = []
        for part in ("base", "step", "check"):
            rules = [str(r) for p, r in placed if p == part]
            if not rules:
                continue
            param = ms.step_param if part == "step" else ms.check_param
            out.append(
                f"#program {part}." if part == "base" else f"#program {part}({param or PARAM})."
            )
            out.extend(rules)
        return out

    def _time_model(self) -> TimeModel:
        if self._tm is None:
            d = self.d
            positions = {(n, a): i for n, a, i in d.time_positions}
            positions.update({k: k[1] - 1 for k in self.new})
            state = {(f.name, f.arity) for f in (*d.fluents, *d.derived)}
            levels = {k: (STATE if k in state else ACTION) for k in positions}
            actions = {(a.name, a.arity + 1): SourceLocation("<macro>") for a in d.actions}
            actions.update({k: SourceLocation("<macro>") for k in self.new if k[0] in self.names})
            self._tm = TimeModel(
                horizon=d.horizon,
                time_pred=d.time_pred,
                positions=positions,
                actions=actions,
                levels=levels,
            )
        return self._tm

    def timed(self, b: BodyLit) -> BodyLit:
        """A schema-level literal at the macro's step ``T`` (atoms already timed stay)."""
        if isinstance(b, Lit):
            return Lit(self.d.timed(b.atom, T), b.sign)
        return b

    def scaffold(self, sec: Section | None = None) -> list[BodyLit]:
        """The steps at which a macro may occur: those of its first step."""
        if sec is not None:
            first = self.d.action(sec.comp.macro.steps[0].action)
            if first is not None and first.time_guard:
                return list(first.time_guard)
        out: list[BodyLit] = []
        if self.d.time_pred:
            out.append(Lit(Atom(self.d.time_pred, (T,))))
        if self.d.horizon:
            out.append(Cmp("<", T, Sym(self.d.horizon)))
        return out


def _origin(rule: Rule) -> SourceStatement:
    """A statement for :func:`place_rule`'s messages (the rule's own place, if it has one)."""
    where = rule.location or SourceLocation("<macro encoding>")
    return SourceStatement("rule", str(rule), where, ("base", ()), rule=rule)


def _renamed_param(t: Term, param: str) -> Term:
    """``t`` with the incremental parameter ``t`` named as the user's parts name it."""
    return map_terms(t, lambda x: Sym(param) if x == Sym(PARAM) else None)
