"""The state of one reading: the program, its time model, and what is decided so far.

Every module of the reader takes a :class:`Reading` and fills in its part (frames, actions,
roles); the small questions they all ask (at which step is this atom, is this literal time
scaffolding, does it read the state) are answered here, once.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from macrogen.asp import Parsed
from macrogen.errors import Collector, SourceLocation
from macrogen.model import (
    POS,
    Atom,
    BodyLit,
    Cmp,
    Lit,
    Role,
    Rule,
    Signature,
    Sym,
    Term,
    map_terms,
    term_vars,
)
from macrogen.timing import (
    ACTION,
    Key,
    TimeModel,
    TimeRef,
    interval_var,
    key,
    offset_in,
    time_ref,
)
from macrogen.walk import atoms_of, cmp_free

TIME = "T"  # the time variable of every rule stored in the model


@dataclass
class Rul:
    """A rule of the encoding, with its time variable renamed to ``T``."""

    index: int
    rule: Rule
    location: SourceLocation
    timed: bool  # mentions a time-indexed predicate


@dataclass
class Reading:
    parsed: Parsed
    files: list[str]
    tm: TimeModel
    declared: dict[str, set[Key]]
    declared_at: dict[Key, SourceLocation]
    rules: list[Rul] = field(default_factory=list)
    roles: dict[int, Role] = field(default_factory=dict)
    owner: dict[int, tuple[str, ...]] = field(default_factory=dict)
    fluent_of: dict[int, Signature] = field(default_factory=dict)
    fluents: set[Key] = field(default_factory=set)
    # the problems found so far: the reader goes on past one to report every one at once
    problems: Collector = field(default_factory=Collector)
    failed: set[Key] = field(default_factory=set)  # actions whose reading met a problem
    _read: set[Key] | None = None

    # -- places ---------------------------------------------------------------------------------

    def first_location(self) -> SourceLocation:
        for s in self.parsed.statements:
            if s.kind == "rule":
                return s.location
        return SourceLocation(self.files[0] if self.files else "<encoding>", 1, 1)

    def rule_at(self, index: int) -> Rul | None:
        for r in self.rules:
            if r.index == index:
                return r
        return None

    def set_role(self, r: Rul, role: Role, *owners: str, fluent: Key | None = None) -> None:
        """``r``'s statement has ``role`` for ``owners`` (a split choice: for each)."""
        if self.roles.get(r.index) == role and owners:
            owners = tuple(dict.fromkeys((*self.owner.get(r.index, ()), *owners)))
        self.roles[r.index] = role
        if owners:
            self.owner[r.index] = owners
        if fluent is not None:
            self.fluent_of[r.index] = Signature(*fluent)

    # -- time -----------------------------------------------------------------------------------

    def ref(self, atom: Atom) -> TimeRef | None:
        pos = self.tm.positions.get(key(atom))
        if pos is None:
            return None
        return offset_in(atom.args[pos], TIME, self.tm)

    def offset(self, atom: Atom) -> int | None:
        ref = self.ref(atom)
        return None if ref is None else ref.offset

    def untime(self, atom: Atom) -> Atom:
        return self.tm.untimed(atom)

    def is_timed(self, atom: Atom) -> bool:
        return key(atom) in self.tm.positions

    def is_action(self, atom: Atom) -> bool:
        return key(atom) in self.tm.actions

    def horizon_only(self, rule: Rule) -> bool:
        """Every time-indexed atom of ``rule`` (time variable ``T``) is at a fixed time."""
        for a, _ in atoms_of(rule):
            if self.is_timed(a):
                ref = self.ref(a)
                if ref is None or not (ref.horizon or ref.absolute is not None):
                    return False
        return True

    def is_scaffolding(self, b: BodyLit) -> bool:
        """``time(T)``, ``T = 0..timemax-1`` and bounds of the step (``T < timemax``,
        ``T+1 <= timemax``, ``timemax > T``, ``T > 0``): time, not domain. An action keeps
        its own as :attr:`~macrogen.model.ActionSchema.time_guard`."""
        if isinstance(b, Lit) and b.atom.pred == self.tm.time_pred and len(b.atom.args) == 1:
            return b.sign == POS
        if isinstance(b, Cmp) and interval_var(b) is not None:
            var, iv = interval_var(b)  # type: ignore[misc]
            names = _constants(iv.lo) | _constants(iv.hi)
            return (
                var == TIME
                and not any(term_vars(iv.lo))
                and not any(term_vars(iv.hi))
                and names <= {self.tm.horizon}
            )
        if isinstance(b, Cmp):
            op, left, right = b.op, b.left, b.right
            if op not in ("<", "<=", ">", ">="):
                return False
            for side, other in ((left, right), (right, left)):
                ref = time_ref(side, TIME, None)
                if ref is None or ref.offset is None or any(term_vars(other)):
                    continue
                return _constants(other) <= {self.tm.horizon}
        return False

    def literal_kind(self, b: BodyLit) -> str:
        """static, state (reads the state at some time), action (reads actions), or mixed."""
        kinds = set()
        for a, _ in cmp_free(b):
            k = key(a)
            if k not in self.tm.positions or a.pred == self.tm.time_pred:
                kinds.add("static")
            elif self.tm.levels.get(k) == ACTION:
                kinds.add("action")
            else:
                kinds.add("state")
        if isinstance(b, Cmp):
            kinds.add("static")
        if "action" in kinds:
            return "action"
        if "state" in kinds:
            return "state" if isinstance(b, Lit) else "mixed"
        return "static"

    def reads_state(self, b: BodyLit) -> bool:
        """``b`` (still with its time argument) reads fluents or auxiliaries of the step."""
        return not self.is_scaffolding(b) and self.literal_kind(b) != "static"

    def is_read(self, k: Key) -> bool:
        """Some rule reads ``k`` (in its body), or a statement macrogen does not read may."""
        if self._read is None:
            found: set[Key] = set()
            for r in self.rules:
                found.update(key(a) for a, in_head in atoms_of(r.rule) if not in_head)
            for s in self.parsed.statements:
                if s.kind not in ("show", "minimize", "heuristic", "project") and s.rule is None:
                    found.update(s.predicates)
            self._read = found
        return k in self._read

    def action_lits(self, rule: Rule) -> list[Lit]:
        """The positive action atoms of ``rule``'s body."""
        return [
            b for b in rule.body if isinstance(b, Lit) and b.sign == POS and self.is_action(b.atom)
        ]


def _constants(t: Term) -> set[str]:
    names: set[str] = set()
    map_terms(t, lambda x: names.add(x.name) if isinstance(x, Sym) else None)
    return names
