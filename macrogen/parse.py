"""Read a time-indexed clingo action encoding into action schemas (:class:`~macrogen.model.Domain`).

>>> domain = load_domain(["encodings/base/saes.lp"])        # doctest: +SKIP
>>> [str(a) for a in domain.actions]                          # doctest: +SKIP
['move_link_to_central(L,J,G)', 'take_links_to_move(L1,L2,J,G1,G2)', ...]

Classification is by structure (see docs/encoding-conventions.md):

- an *action* is the atom of a choice rule head whose last argument is the time step;
- a *fluent* is a predicate that persists by a frame rule ``f(X,T+1) :- f(X,T), ...``;
- an *effect* rule derives a fluent at ``T+1`` from one action at ``T``;
- a *delete* is an exception of a frame rule (``not a(..)``; ``not aux(..)`` or an aggregate
  over an auxiliary derived from actions; ``not -f(X,T+1)`` with rules for ``-f``);
- an *auxiliary* is a time-indexed predicate derived within a step (from actions: registries,
  delete auxiliaries, helpers of constraints; from the state: derived predicates);
- a *static* predicate has no time argument.

Comment directives ``%@action name/arity``, ``%@fluent name/arity``, ``%@static name/arity``
settle what structure cannot. What the reader cannot classify it reports as
``file:line:col: message`` (:class:`~macrogen.errors.ClassificationError`).
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field

from macrogen.asp import Parsed, SourceStatement, check_safety, parse_program, parse_sources
from macrogen.errors import ClassificationError, SourceLocation
from macrogen.incremental import QUERY
from macrogen.model import (
    NOT,
    POS,
    WILD,
    ActionSchema,
    Agg,
    AggElem,
    Atom,
    BinOp,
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
    Statement,
    Sym,
    Term,
    Var,
    map_rule,
    map_terms,
    plus,
    simplify,
    term_vars,
)
from macrogen.timing import (
    ACTION,
    Key,
    TimeModel,
    analyse,
    atoms_of,
    body_atoms,
    key,
    offset_in,
    time_ref,
)

__all__ = ["load_domain", "read_domain", "read_domain_text"]

TIME = "T"  # the time variable of every rule stored in the model
MULTISHOT_HORIZON = "horizon"  # how a multi-shot program's check(t) parameter is read


def load_domain(paths: str | Sequence[str]) -> Domain:
    """Read encoding files into a :class:`Domain`."""
    files = [paths] if isinstance(paths, str) else list(paths)
    parsed = parse_program(files)
    domain = read_domain(parsed, files)
    check_safety(parsed)  # after the reader, whose messages say more about what it cannot read
    return domain


def read_domain_text(text: str, name: str = "<encoding>") -> Domain:
    return read_domain(parse_sources([(name, text)]), [name])


def read_domain(parsed: Parsed, files: Sequence[str]) -> Domain:
    return _Reader(parsed, list(files)).read()


# ---------------------------------------------------------------------------------------------


@dataclass
class _R:
    """A rule of the encoding, with the time variable renamed to ``T``."""

    index: int
    stm: SourceStatement
    rule: Rule
    timed: bool  # mentions a time-indexed predicate

    @property
    def loc(self) -> SourceLocation:
        return self.stm.location


@dataclass
class _Frame:
    fluent: Key
    r: _R
    args: tuple[Term, ...]  # the fluent's arguments (without time) in the frame rule
    exceptions: list[BodyLit] = field(default_factory=list)


class _Reader:
    def __init__(self, parsed: Parsed, files: list[str]) -> None:
        self.parsed = parsed
        self.files = files
        self.declared: dict[str, set[Key]] = {"action": set(), "fluent": set(), "static": set()}
        self.declared_at: dict[Key, SourceLocation] = {}
        self._read_directives()
        horizon = None
        if any(s.kind == "program" and s.name == "step" for s in parsed.statements):
            self.parsed = _from_multishot(parsed)
            horizon = MULTISHOT_HORIZON
        self.tm: TimeModel = analyse(
            self.parsed,
            self.declared["action"],
            horizon,
            fluents=self.declared["fluent"],
            statics=self.declared["static"],
        )
        for k in self.declared["action"]:
            if k in self.tm.actions and self.tm.actions[k].file == "<directive>":
                self.tm.actions[k] = self.declared_at[k]
        self.rules: list[_R] = []
        self.roles: dict[int, str] = {}
        self.owner: dict[int, tuple[str, ...]] = {}
        self.fluent_of: dict[int, Signature] = {}

    # -- directives ---------------------------------------------------------------------------

    def _read_directives(self) -> None:
        for d in self.parsed.directives:
            if d.kind in ("action", "fluent", "static"):
                for item in re.split(r"[,\s]+", d.body.strip()):
                    m = re.fullmatch(r"(-?[a-z_][A-Za-z0-9_']*)/(\d+)", item)
                    if not m:
                        raise ClassificationError(
                            f"%@{d.kind} takes name/arity (the arity with the time argument), "
                            f"not '{item}'",
                            d.location,
                        )
                    k = (m.group(1).lstrip("-"), int(m.group(2)))
                    for other, keys in self.declared.items():
                        if other != d.kind and k in keys:
                            raise ClassificationError(
                                f"%@{d.kind} {k[0]}/{k[1]}: it is declared %@{other} already",
                                d.location,
                            )
                    if d.kind in ("action", "fluent") and k[1] == 0:
                        raise ClassificationError(
                            f"%@{d.kind} {k[0]}/0: an {d.kind} has a time argument, so its "
                            "arity is at least 1 (the arity counts the time argument)",
                            d.location,
                        )
                    self.declared[d.kind].add(k)
                    self.declared_at.setdefault(k, d.location)
            elif d.kind not in ("macro",):
                raise ClassificationError(
                    f"unknown directive %@{d.kind} (expected %@action, %@fluent or %@static)",
                    d.location,
                )

    # -- the whole encoding -------------------------------------------------------------------

    def read(self) -> Domain:
        tm = self.tm
        if tm.horizon is None and tm.time_pred is None:
            # time(T) alone bounds time when the instance gives the time facts; without a time
            # predicate nothing does
            raise ClassificationError(
                "cannot find the time steps: expected a bound 'T < timemax' (or "
                "'T < horizon'), a time predicate 'time(T)' next to 'T+1', or time(0..C) facts",
                self._first_location(),
            )
        self._collect_rules()
        if not tm.actions:
            for r in self.rules:
                if isinstance(r.rule.head, Choice) and r.timed:
                    raise ClassificationError(
                        f"no actions: cannot find the time step of {_head_text(r.rule)}, which "
                        "this choice rule reads from time-indexed atoms (an action takes its "
                        "step as the last argument, '{ a(..,T) } :- ..., time(T)')",
                        r.loc,
                    )
            raise ClassificationError(
                "no actions: an action is the atom of a choice rule head whose last argument "
                "is the time step, e.g. '{ move(X,T) } :- ..., time(T), T < timemax.'",
                self._first_location(),
            )
        frames = self._frames()
        fluents = {f.fluent for f in frames} | self.declared["fluent"]
        self.fluents = fluents
        self._check_time_argument_last()
        actions = [self._action(k, frames) for k in tm.actions]
        self._classify_rest(frames)
        statics = sorted(self._statics())
        aux = sorted(k for k in tm.positions if k not in fluents and k not in tm.actions)
        derived = sorted(k for k in aux if tm.levels.get(k) != ACTION)
        statements = tuple(
            Statement(
                self.roles.get(i, "other"),
                s.text,
                s.location,
                self._rule_of(i),
                self.owner.get(i, ()),
                self.fluent_of.get(i),
            )
            for i, s in enumerate(self.parsed.statements)
            if s.location.file in self.files
        )
        return Domain(
            files=tuple(self.files),
            actions=tuple(actions),
            fluents=tuple(Signature(n, a) for n, a in sorted(fluents)),
            statics=tuple(Signature(n, a) for n, a in statics),
            auxiliaries=tuple(Signature(n, a) for n, a in aux),
            horizon=tm.horizon,
            statements=statements,
            time_var=TIME,
            time_positions=tuple(sorted((n, a, i) for (n, a), i in tm.positions.items())),
            derived=tuple(Signature(n, a) for n, a in derived),
            time_pred=tm.time_pred,
        )

    def _first_location(self) -> SourceLocation:
        for s in self.parsed.statements:
            if s.kind == "rule":
                return s.location
        return SourceLocation(self.files[0] if self.files else "<encoding>", 1, 1)

    def _rule_of(self, i: int) -> Rule | None:
        for r in self.rules:
            if r.index == i:
                return r.rule
        return None

    def _collect_rules(self) -> None:
        for i, s in enumerate(self.parsed.statements):
            if s.kind == "program":
                self.roles[i] = "program"
                continue
            if s.kind != "rule":
                self.roles[i] = s.kind
                continue
            if s.raw or s.rule is None:
                timed = [k for k in s.predicates if k in self.tm.positions]
                if timed and s.alternatives and all(map(self._fixed_time, s.alternatives)):
                    # pooled facts of the initial state or the goal: `at((a;b),0).`
                    self.roles[i] = "initial" if s.alternatives[0].head else "goal"
                    continue
                if timed:
                    raise ClassificationError(
                        f"cannot read this rule: it uses {s.unsupported or 'a construct'}, "
                        f"which is not part of the action-encoding style, on the time-indexed "
                        f"{timed[0][0]}/{timed[0][1]} (write it with plain atoms, one head "
                        "atom or one choice per rule)",
                        s.location,
                    )
                self.roles[i] = "static"
                continue
            tvar = self.tm.rule_var.get(i)
            timed = any(key(a) in self.tm.positions for a, _ in atoms_of(s.rule))
            rule = s.rule
            if timed and tvar is None and not self._horizon_only(rule):
                if rule.head is not None:
                    raise ClassificationError(
                        f"cannot find the time step of the rule for {_head_text(rule)}: it "
                        "mixes time-indexed atoms without one time variable (expected T, T+1 "
                        "and time(T))",
                        s.location,
                    )
                self.roles[i] = "constraint"  # spans several time points
                continue
            if tvar is not None and tvar != TIME:
                rule = _rename_vars(rule, {tvar: TIME, **self._clashes(rule, tvar)})
            if tvar is not None:
                rule = self._earliest_at_t(rule)
            self.rules.append(_R(i, s, rule, timed))

    def _fixed_time(self, rule: Rule) -> bool:
        """Every time-indexed atom of ``rule`` is at a fixed time (a number or the horizon)."""
        for a, _ in atoms_of(rule):
            pos = self.tm.positions.get(key(a))
            if pos is None:
                continue
            ref = offset_in(a.args[pos], None, self.tm)
            if ref is None or not (ref.horizon or ref.absolute is not None):
                return False
        return True

    def _earliest_at_t(self, rule: Rule) -> Rule:
        """``rule`` with its step renamed so that its earliest time point is ``T``: the frame
        ``f(X,T) :- f(X,T-1), not a(X,T-1), time(T)`` is read as
        ``f(X,T+1) :- f(X,T), not a(X,T), time(T+1)``, the same rule."""
        offsets = [
            off
            for a, _ in atoms_of(rule)
            if key(a) in self.tm.positions and (off := self._offset(a)) is not None
        ]
        if not offsets or min(offsets) >= 0:
            return rule
        shifted = plus(Var(TIME), -min(offsets))
        return map_rule(rule, lambda t: simplify(_subst_term(t, {TIME: shifted})))

    def _clashes(self, rule: Rule, tvar: str) -> dict[str, str]:
        names = _rule_vars(rule)
        if TIME in names and tvar != TIME:
            return {TIME: self._fresh_name(TIME, names)}
        return {}

    def _fresh_name(self, base: str, taken: set[str], plain: bool = False) -> str:
        """``base`` itself (when ``plain``) or ``base_1``, ``base_2``, ...: the first not in
        ``taken``. Numbering per name keeps the names of one rule independent of the others."""
        if plain and base not in taken:
            return base
        for k in itertools.count(1):
            name = f"{base}_{k}"
            if name not in taken:
                return name
        raise AssertionError("unreachable")

    def _horizon_only(self, rule: Rule) -> bool:
        for a, _ in atoms_of(rule):
            if key(a) in self.tm.positions:
                ref = self._ref(a)
                if ref is None or not (ref.horizon or ref.absolute is not None):
                    return False
        return True

    def _ref(self, atom: Atom):  # type: ignore[no-untyped-def]
        pos = self.tm.positions.get(key(atom))
        if pos is None:
            return None
        return offset_in(atom.args[pos], TIME, self.tm)

    def _offset(self, atom: Atom) -> int | None:
        ref = self._ref(atom)
        return None if ref is None else ref.offset

    def _untime(self, atom: Atom) -> Atom:
        return self.tm.untimed(atom)

    def _statics(self) -> set[Key]:
        out: set[Key] = set()
        for r in self.rules:
            for a, _ in atoms_of(r.rule):
                if key(a) not in self.tm.positions and a.pred != self.tm.time_pred:
                    out.add(key(a))
        return out | self.declared["static"]

    def _check_time_argument_last(self) -> None:
        for k in (*self.tm.actions, *self.fluents):
            pos = self.tm.positions.get(k)
            if pos is not None and pos != k[1] - 1:
                kind = "action" if k in self.tm.actions else "fluent"
                raise ClassificationError(
                    f"the time step of the {kind} {k[0]}/{k[1]} is argument {pos + 1}: "
                    "actions and fluents take it as their last argument",
                    self.tm.actions.get(k) or self._first_location(),
                )

    # -- frames -------------------------------------------------------------------------------

    def _frames(self) -> list[_Frame]:
        frames: list[_Frame] = []
        for r in self.rules:
            head = r.rule.head
            if not isinstance(head, Atom) or head.neg or key(head) not in self.tm.positions:
                continue
            if self._offset(head) != 1 or key(head) in self.tm.actions:
                continue
            inert = [
                b
                for b in r.rule.body
                if isinstance(b, Lit)
                and b.sign == POS
                and b.atom.pred == head.pred
                and len(b.atom.args) == len(head.args)
                and not b.atom.neg
                and self._offset(b.atom) == 0
                and self._untime(b.atom).args == self._untime(head).args
            ]
            if not inert:
                continue
            if any(
                isinstance(b, Lit) and b.sign == POS and key(b.atom) in self.tm.actions
                for b in r.rule.body
            ):
                continue  # an effect that reads its own fluent, not a frame
            frame = _Frame(key(head), r, self._untime(head).args)
            for b in r.rule.body:
                if b is inert[0] or self._is_scaffolding(b):
                    continue
                if isinstance(b, Lit) and b.sign == POS and key(b.atom) not in self.tm.positions:
                    continue  # a static guard such as ball(B)
                frame.exceptions.append(b)
            for other in frames:
                if other.fluent == frame.fluent and _exceptions(other) != _exceptions(frame):
                    raise ClassificationError(
                        f"{head.pred}/{len(head.args)} has a second frame rule with other "
                        f"exceptions (the first is at {other.r.loc}): what one of them stops, "
                        "the other carries over; write one frame rule per fluent",
                        r.loc,
                    )
            frames.append(frame)
            self.roles[r.index] = "frame"
            self.fluent_of[r.index] = Signature(*key(head))
        return frames

    def _is_scaffolding(self, b: BodyLit) -> bool:
        """``time(T)`` and upper bounds of the step (``T < timemax``, ``T+1 <= timemax``,
        ``timemax > T``, ``T < 5``): time, not domain. Other comparisons of the step, such as
        ``T > 0``, are conditions of the rule."""
        if isinstance(b, Lit) and b.atom.pred == self.tm.time_pred and len(b.atom.args) == 1:
            return b.sign == POS
        if isinstance(b, Cmp):
            op, left, right = b.op, b.left, b.right
            if op in (">", ">="):
                op, left, right = ("<" if op == ">" else "<="), right, left
            if op not in ("<", "<="):
                return False
            ref = time_ref(left, TIME, None)
            if ref is None or ref.offset is None or any(term_vars(right)):
                return False
            names: set[str] = set()
            map_terms(right, lambda x: names.add(x.name) if isinstance(x, Sym) else None)
            return names <= {self.tm.horizon}
        return False

    # -- one action ---------------------------------------------------------------------------

    def _choice_rules(self, k: Key) -> list[tuple[_R, CondLit]]:
        out = []
        for r in self.rules:
            if isinstance(r.rule.head, Choice):
                for e in r.rule.head.elements:
                    if key(e.lit.atom) == k:
                        out.append((r, e))
        return out

    def _action(self, k: Key, frames: list[_Frame]) -> ActionSchema:
        choices = self._choice_rules(k)
        if not choices:
            raise ClassificationError(
                f"%@action {k[0]}/{k[1]}: no choice rule chooses it (an action is chosen by "
                f"'{{ {k[0]}(..,T) }} :- ...')",
                self.declared_at.get(k) or self._first_location(),
            )
        if len(choices) > 1:
            raise ClassificationError(
                f"the action {k[0]}/{k[1]} is chosen by more than one choice rule (first at "
                f"{choices[0][0].loc}): write one choice rule per action",
                choices[1][0].loc,
            )
        r, element = choices[0]
        head = element.lit.atom
        if self._offset(head) != 0:
            raise ClassificationError(
                f"the action {head} is chosen at another step than the state its choice rule "
                "reads: macrogen reads an action at T from the state at T, with its effects "
                "at T+1",
                r.loc,
            )
        if len(r.rule.head.elements) > 1:  # type: ignore[union-attr]
            raise ClassificationError(
                f"the choice rule of {k[0]} chooses several atoms ({_head_text(r.rule)}): "
                "write one choice rule per action, and a constraint for how many may occur",
                r.loc,
            )
        self.roles[r.index] = "action"
        self.owner[r.index] = (k[0],)
        params, eqs = self._params(head, r)
        rule = Rule(None, (*element.condition, *r.rule.body), r.rule.location)
        static: list[BodyLit] = list(eqs)
        pre: list[Atom] = []
        pre_neg: list[Atom] = []
        other: list[BodyLit] = []
        for b in rule.body:
            if self._is_scaffolding(b):
                continue
            kind = self._literal_kind(b)
            if kind == "static":
                static.append(b)
            elif kind == "state" and isinstance(b, Lit):
                if self._offset(b.atom) != 0:
                    raise ClassificationError(
                        f"the precondition {b} of {head.pred} must read the state at T", r.loc
                    )
                (pre if b.sign == POS else pre_neg).append(self._untime(b.atom))
            elif kind in ("state", "mixed"):
                other.append(b)
            else:
                raise ClassificationError(
                    f"the choice rule of {head.pred} reads {b}, which depends on actions of "
                    "the same step: write it as a constraint",
                    r.loc,
                )
        upper = r.rule.head.upper if isinstance(r.rule.head, Choice) else None
        schema = ActionSchema(
            name=k[0],
            params=params,
            static=tuple(_dedup(static)),
            pre=tuple(_dedup(pre)),
            pre_neg=tuple(_dedup(pre_neg)),
            location=r.loc,
            pre_other=tuple(other),
            choice_upper=upper,
        )
        return self._effects(schema, k, frames)

    def _params(self, head: Atom, r: _R) -> tuple[tuple[str, ...], list[Cmp]]:
        """Parameter names from the choice head: its variables, fresh names for other terms."""
        args = self._untime(head).args
        names: list[str] = []
        eqs: list[Cmp] = []
        taken = _rule_vars(r.rule)
        for i, a in enumerate(args):
            if isinstance(a, Var) and not a.is_wild and a.name not in names:
                names.append(a.name)
            else:
                fresh = self._fresh_name(f"P{i + 1}", taken | set(names), plain=True)
                names.append(fresh)
                if not (isinstance(a, Var) and a.is_wild):
                    eqs.append(Cmp("=", Var(fresh), a))
        return tuple(names), eqs

    def _literal_kind(self, b: BodyLit) -> str:
        """static, state (reads the state at some time), action (reads actions), or mixed."""
        kinds = set()
        for a, _ in _body_atoms_of(b):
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

    # -- effects ------------------------------------------------------------------------------

    def _bind(self, atom: Atom, schema: ActionSchema, rule: Rule) -> tuple[Rule, list[Cmp]]:
        """Rename ``rule`` so that ``atom`` (an occurrence of the action) uses its parameters."""
        args = self._untime(atom).args
        subst: dict[str, str] = {}
        eqs: list[Cmp] = []
        pending: list[tuple[str, Term]] = []
        for p, a in zip(schema.params, args, strict=True):
            if isinstance(a, Var) and a.is_wild:
                continue
            if isinstance(a, Var):
                if a.name in subst:
                    eqs.append(Cmp("=", Var(p), Var(subst[a.name])))
                else:
                    subst[a.name] = p
            else:
                pending.append((p, a))
        names = _rule_vars(rule)
        used = set(subst.values())
        # the action's own variables: its parameters and the choice rule's existential ones
        own = set(schema.params) | _vars_of(schema)
        for v in sorted(names - set(subst)):
            if v == TIME:
                continue
            if v in own:
                subst[v] = self._fresh_name(v, names | own | used)
                used.add(subst[v])
        renamed = _rename_vars(rule, subst)
        for p, a in pending:
            eqs.append(Cmp("=", Var(p), _rename_term(a, subst)))
        return renamed, eqs

    def _action_atoms(self, rule: Rule) -> list[Lit]:
        return [
            b
            for b in rule.body
            if isinstance(b, Lit) and key(b.atom) in self.tm.actions and b.sign == POS
        ]

    def _effects(self, schema: ActionSchema, k: Key, frames: list[_Frame]) -> ActionSchema:
        add: list[Effect] = []
        delete: list[Effect] = []
        conditional: list[Effect] = []
        registry: list[Rule] = []
        constraints: list[LocalConstraint] = []
        for r in self.rules:
            if self.roles.get(r.index) in ("action", "frame"):
                continue
            acts = [a for a in self._action_atoms(r.rule) if key(a.atom) == k]
            if not acts:
                continue
            others = [a for a in self._action_atoms(r.rule) if a not in acts]
            if len(acts) > 1 or others:
                if r.rule.head is None:
                    continue  # a constraint between actions: global
                read = ", ".join(str(a) for a in acts + others)
                raise ClassificationError(
                    f"this rule reads several actions at once ({read}): an effect or "
                    "auxiliary belongs to one action",
                    r.loc,
                )
            if any(self._offset(a.atom) != 0 for a in acts):
                continue  # reads the action at another step: a global rule
            rule, eqs = self._bind(acts[0].atom, schema, r.rule)
            body = [b for b in rule.body if not self._action_lit(b, k)]
            head = rule.head
            if head is None:
                self.roles[r.index] = "local"
                self.owner[r.index] = (k[0],)
                constraints.append(self._local_constraint(schema, body, eqs, r))
                continue
            if not isinstance(head, Atom):
                raise ClassificationError("an effect must have a single atom as head", r.loc)
            hk = key(head)
            off = self._offset(head)
            if hk in self.fluents or (head.neg and hk in self.tm.positions and off == 1):
                if off != 1:
                    raise ClassificationError(
                        f"the effect {head} of {k[0]} must hold at T+1: an action at T reads "
                        "the state at T and changes it at T+1",
                        r.loc,
                    )
                if hk not in self.fluents:
                    raise ClassificationError(
                        f"{head.pred}/{hk[1]} is changed by {k[0]} but never persists: a "
                        "fluent needs a frame rule 'f(X,T+1) :- f(X,T), not ...'",
                        r.loc,
                    )
                reads_state = any(self._reads_state(b) for b in body)
                cond = tuple(eqs) + tuple(self._condition(body, r))
                eff = Effect(self._untime(head), cond, r.loc)
                if head.neg:
                    eff = _quantified(
                        Effect(
                            Atom(head.pred, self._untime(head).args),
                            cond,
                            r.loc,
                            via="strongneg",
                        ),
                        schema.params,
                    )
                    delete.append(eff)
                    self.roles[r.index] = "delete"
                elif reads_state:
                    conditional.append(eff)
                    self.roles[r.index] = "effect"
                else:
                    add.append(eff)
                    self.roles[r.index] = "effect"
                self.owner[r.index] = (k[0],)
                self.fluent_of[r.index] = Signature(*hk)
                continue
            if hk in self.tm.positions:
                if off is None:
                    raise ClassificationError(
                        f"cannot read the time step of {head} in a rule of {k[0]}", r.loc
                    )
                if off == 1 and self.tm.levels.get(hk) != ACTION:
                    raise ClassificationError(
                        f"{head.pred}/{hk[1]} is derived at T+1 from {k[0]} but has no frame "
                        "rule: a fluent needs 'f(X,T+1) :- f(X,T), not ...', or declare "
                        f"it with %@fluent {head.pred}/{hk[1]} (true only the step after an "
                        "effect)",
                        r.loc,
                    )
                if off != 0:
                    raise ClassificationError(
                        f"the auxiliary {head} of {k[0]} must be derived at T", r.loc
                    )
                self.roles[r.index] = "registry"
                self.owner[r.index] = (k[0],)
                registry.append(Rule(head, tuple(eqs) + tuple(body), r.loc))
                continue
            raise ClassificationError(
                f"the rule derives {head}, which has no time step, from the action {k[0]}: "
                "a static predicate cannot depend on actions",
                r.loc,
            )
        for f in frames:
            delete.extend(self._frame_deletes(schema, k, f))
        constraints, registry = self._attach_helpers(constraints, registry)
        return ActionSchema(
            name=schema.name,
            params=schema.params,
            static=schema.static,
            pre=schema.pre,
            pre_neg=schema.pre_neg,
            add=tuple(add),
            delete=tuple(_dedup(delete)),
            conditional=tuple(conditional),
            constraints=tuple(constraints),
            location=schema.location,
            registry=tuple(registry),
            pre_other=schema.pre_other,
            choice_upper=schema.choice_upper,
        )

    def _action_lit(self, b: BodyLit, k: Key) -> bool:
        return isinstance(b, Lit) and b.sign == POS and key(b.atom) == k

    def _reads_state(self, b: BodyLit) -> bool:
        """``b`` (still with its time argument) reads fluents or auxiliaries of the step."""
        return not self._is_scaffolding(b) and self._literal_kind(b) != "static"

    def _condition(self, body: Iterable[BodyLit], r: _R) -> list[BodyLit]:
        """An effect's condition: the body without time scaffolding, atoms without time."""
        out: list[BodyLit] = []
        for b in body:
            if self._is_scaffolding(b):
                continue
            if isinstance(b, Lit) and key(b.atom) in self.tm.positions:
                if self._offset(b.atom) != 0:
                    raise ClassificationError(
                        f"an effect's condition reads {b}: conditions read the state at T",
                        r.loc,
                    )
                out.append(Lit(self._untime(b.atom), b.sign))
            else:
                out.append(b)  # statics, comparisons; aggregates keep their time arguments
        return out

    def _local_constraint(
        self, schema: ActionSchema, body: list[BodyLit], eqs: list[Cmp], r: _R
    ) -> LocalConstraint:
        cond = tuple(eqs) + tuple(self._condition(body, r))
        return LocalConstraint(cond, (), r.loc)

    def _attach_helpers(
        self, constraints: list[LocalConstraint], registry: list[Rule]
    ) -> tuple[list[LocalConstraint], list[Rule]]:
        """Registry rules whose auxiliary a local constraint reads are that constraint's
        helpers (a macro renames them); the others stay registries (a macro shares them)."""
        out: list[LocalConstraint] = []
        used: set[int] = set()
        for c in constraints:
            read = {
                a.pred
                for b in c.body
                for a, _ in _body_atoms_of(b)
                if self.tm.levels.get((a.pred, len(a.args) + 1)) == ACTION
                or self.tm.levels.get(key(a)) == ACTION
            }
            helpers = [
                (i, h)
                for i, h in enumerate(registry)
                if isinstance(h.head, Atom) and h.head.pred in read
            ]
            used.update(i for i, _ in helpers)
            out.append(LocalConstraint(c.body, tuple(h for _, h in helpers), c.location))
        return out, [h for i, h in enumerate(registry) if i not in used]

    # -- deletes through frames ---------------------------------------------------------------

    def _frame_deletes(self, schema: ActionSchema, k: Key, frame: _Frame) -> list[Effect]:
        out: list[Effect] = []
        fvars = [a.name if isinstance(a, Var) else None for a in frame.args]
        for exc in frame.exceptions:
            if isinstance(exc, Lit) and exc.sign == NOT and key(exc.atom) == k:
                out.append(self._direct_delete(schema, frame, fvars, exc.atom))
            elif isinstance(exc, Lit) and exc.sign == NOT and exc.atom.neg:
                continue  # strong negation: deletes come from the rules for -f
            elif isinstance(exc, Lit) and exc.sign == NOT and key(exc.atom) in self.tm.positions:
                out.extend(self._aux_deletes(schema, k, frame, fvars, exc.atom, frame.r, 0))
            elif isinstance(exc, Agg):
                pattern = _empty_aggregate_pattern(exc)
                if pattern is None:
                    raise ClassificationError(
                        f"cannot read the frame exception {exc}: expected an aggregate that "
                        "says no element holds (#count{...} = 0)",
                        frame.r.loc,
                    )
                if key(pattern) == k:
                    out.append(self._direct_delete(schema, frame, fvars, pattern))
                elif key(pattern) in self.tm.positions:
                    out.extend(self._aux_deletes(schema, k, frame, fvars, pattern, frame.r, 0))
            elif isinstance(exc, Lit) and exc.sign == NOT and key(exc.atom) in self.tm.actions:
                continue
            else:
                if self._literal_kind(exc) == "static":
                    continue
                raise ClassificationError(
                    f"cannot read the frame condition {exc}: a frame rule's exceptions are "
                    "'not a(..)' for actions, 'not aux(..)' for auxiliaries derived from actions, "
                    "an aggregate over those, or 'not -f(..,T+1)'",
                    frame.r.loc,
                )
        return out

    def _direct_delete(
        self, schema: ActionSchema, frame: _Frame, fvars: list[str | None], pattern: Atom
    ) -> Effect:
        if self._offset(pattern) != 0:
            raise ClassificationError(
                f"the frame of {frame.fluent[0]} waits on {pattern}: its exceptions are the "
                "actions of the step T, which change the state at T+1",
                frame.r.loc,
            )
        args = self._untime(pattern).args
        fmap: dict[str, str] = {}
        cond: list[BodyLit] = []
        for p, a in zip(schema.params, args, strict=True):
            if isinstance(a, Var) and not a.is_wild and a.name in fvars:
                if a.name in fmap:
                    cond.append(Cmp("=", Var(p), Var(fmap[a.name])))
                else:
                    fmap[a.name] = p
            elif not isinstance(a, Var):
                cond.append(Cmp("=", Var(p), a))
        atom_args = tuple(
            Var(fmap[v]) if v is not None and v in fmap else self._frame_const(frame, i)
            for i, v in enumerate(fvars)
        )
        return Effect(Atom(frame.fluent[0], atom_args), tuple(cond), frame.r.loc, via="frame")

    def _frame_const(self, frame: _Frame, i: int) -> Term:
        a = frame.args[i]
        return a if not isinstance(a, Var) else WILD

    def _aux_deletes(
        self,
        schema: ActionSchema,
        k: Key,
        frame: _Frame,
        fvars: list[str | None],
        pattern: Atom,
        where: _R,
        depth: int,
    ) -> list[Effect]:
        if self.tm.levels.get(key(pattern)) != ACTION:
            raise ClassificationError(
                f"the frame of {frame.fluent[0]} waits on {pattern}, which is derived from the "
                "state, not from actions: cannot tell which actions delete it",
                where.loc,
            )
        if depth > 8:
            raise ClassificationError("auxiliaries nest too deeply", where.loc)
        out: list[Effect] = []
        for r in self.rules:
            head = r.rule.head
            if not isinstance(head, Atom) or key(head) != key(pattern) or head.neg:
                continue
            acts = [a for a in self._action_atoms(r.rule) if key(a.atom) == k]
            nested = [
                b
                for b in r.rule.body
                if isinstance(b, Lit)
                and b.sign == POS
                and self.tm.levels.get(key(b.atom)) == ACTION
                and key(b.atom) not in self.tm.actions
            ]
            if not acts and not nested:
                continue
            if not acts:
                for n in nested:
                    sub = self._unify_into(pattern, head, n.atom)
                    if sub is not None:
                        out.extend(self._aux_deletes(schema, k, frame, fvars, sub, r, depth + 1))
                continue
            rule, eqs = self._bind(acts[0].atom, schema, r.rule)
            rhead = rule.head
            assert isinstance(rhead, Atom)
            fmap: dict[str, Term] = {}
            cond: list[BodyLit] = list(eqs)
            for pa, ra in zip(pattern.args, rhead.args, strict=True):
                if isinstance(pa, Var) and not pa.is_wild and pa.name in fvars:
                    if pa.name in fmap:
                        cond.append(Cmp("=", fmap[pa.name], ra))
                    else:
                        fmap[pa.name] = ra
                elif isinstance(pa, Var):
                    continue
                else:
                    if pa != ra:
                        cond.append(Cmp("=", ra, pa))
            body = [
                b
                for b in rule.body
                if not (isinstance(b, Lit) and b.sign == POS and key(b.atom) == k)
            ]
            cond.extend(self._condition(body, r))
            args = tuple(fmap[v] if v is not None and v in fmap else WILD for v in fvars)
            eff = Effect(Atom(frame.fluent[0], args), tuple(cond), r.loc, via="aux")
            out.append(_quantified(eff, schema.params))
        return out

    def _unify_into(self, pattern: Atom, head: Atom, inner: Atom) -> Atom | None:
        """``inner`` with the head's variables replaced by the pattern's terms."""
        sub: dict[str, Term] = {}
        for pa, ha in zip(pattern.args, head.args, strict=True):
            if isinstance(ha, Var) and not ha.is_wild:
                sub[ha.name] = pa
            elif ha != pa and not isinstance(pa, Var):
                return None
        return Atom(inner.pred, tuple(_subst_term(a, sub) for a in inner.args), inner.neg)

    # -- everything else ----------------------------------------------------------------------

    def _classify_rest(self, frames: list[_Frame]) -> None:
        helper_preds: set[Key] = set()
        for r in self.rules:
            if self.roles.get(r.index) == "local":
                for a, _ in atoms_of(r.rule):
                    if self.tm.levels.get(key(a)) == ACTION and key(a) not in self.tm.actions:
                        helper_preds.add(key(a))
        for r in self.rules:
            if r.index in self.roles:
                if self.roles[r.index] == "registry" and isinstance(r.rule.head, Atom):
                    if key(r.rule.head) in helper_preds:
                        self.roles[r.index] = "helper"
                continue
            rule = r.rule
            if not r.timed:
                self.roles[r.index] = "static"
                continue
            head = rule.head
            if head is None:
                if self._horizon_only(rule):
                    self.roles[r.index] = "goal"
                elif self._lists_actions(rule):
                    self.roles[r.index] = "concurrency"
                else:
                    self.roles[r.index] = "constraint"
                continue
            if isinstance(head, Choice):
                raise ClassificationError(
                    f"cannot find the time step of the action {_head_text(rule)}: this choice "
                    "rule reads time-indexed atoms, but an action takes its step as the last "
                    "argument, '{ a(..,T) } :- ..., time(T)'",
                    r.loc,
                )
            hk = key(head)
            if hk not in self.tm.positions:
                raise ClassificationError(
                    f"{head} has no time step but is derived from time-indexed atoms", r.loc
                )
            off = self._offset(head)
            ref = self._ref(head)
            if ref is not None and ref.absolute == 0:
                self.roles[r.index] = "initial"
                continue
            if off == 1:
                if self.tm.levels.get(hk) == ACTION:
                    self.roles[r.index] = "aux"
                    continue
                raise ClassificationError(
                    f"cannot classify this rule: it derives {head.pred}/{hk[1]} at T+1 without "
                    "an action (neither an effect 'f(..,T+1) :- a(..,T)' nor a frame rule "
                    "'f(X,T+1) :- f(X,T), ...')",
                    r.loc,
                )
            if off == 0:
                self.roles[r.index] = "aux" if self.tm.levels.get(hk) == ACTION else "derived"
                continue
            raise ClassificationError(
                f"cannot classify this rule: {head} is neither at T nor at T+1", r.loc
            )

    def _lists_actions(self, rule: Rule) -> bool:
        for b in rule.body:
            if isinstance(b, Agg):
                acts = {key(a) for a, _ in _body_atoms_of(b) if key(a) in self.tm.actions}
                if acts:
                    return True
        return False


# ---------------------------------------------------------------------------------------------
# helpers


def _exceptions(frame: _Frame) -> set[str]:
    """A frame's exceptions, written in the variables of its fluent's arguments."""
    names = {
        a.name: f"V{i}" for i, a in enumerate(frame.args) if isinstance(a, Var) and not a.is_wild
    }
    rule = _rename_vars(Rule(None, tuple(frame.exceptions)), names)
    return {str(b) for b in rule.body}


def _head_text(rule: Rule) -> str:
    """The head of ``rule`` as written (the atoms of a choice), to name the rule in errors."""
    head = rule.head
    if isinstance(head, Choice):
        return "; ".join(str(e.lit) for e in head.elements)
    return "the constraint" if head is None else str(head)


def _dedup(items: Iterable) -> list:  # type: ignore[type-arg]
    seen: list = []  # type: ignore[type-arg]
    for x in items:
        if x not in seen:
            seen.append(x)
    return seen


def _body_atoms_of(b: BodyLit) -> Iterator[tuple[Atom, bool]]:
    if isinstance(b, Cmp):
        return iter(())
    return body_atoms(b)


def _vars_of(schema: ActionSchema) -> set[str]:
    out: set[str] = set()
    for a in (*schema.pre, *schema.pre_neg):
        out.update(a.vars())
    for b in (*schema.static, *schema.pre_other):
        out.update(b.all_vars() if isinstance(b, Agg) else b.vars())
    return out


def _rule_vars(rule: Rule) -> set[str]:
    out: set[str] = set()
    for a, _ in atoms_of(rule):
        out.update(a.vars())
    for b in rule.body:
        if isinstance(b, Cmp):
            out.update(b.vars())
        elif isinstance(b, Agg):
            out.update(b.all_vars())
        elif isinstance(b, CondLit):
            out.update(b.vars())
    if isinstance(rule.head, Choice):
        for e in rule.head.elements:
            out.update(e.vars())
    return out


def _subst_term(t: Term, sub: dict[str, Term]) -> Term:
    def f(x: Term) -> Term | None:
        if isinstance(x, Var) and x.name in sub:
            return sub[x.name]
        return None

    return map_terms(t, f)


def _rename_term(t: Term, names: dict[str, str]) -> Term:
    return _subst_term(t, {k: Var(v) for k, v in names.items()})


def _rename_vars(rule: Rule, names: dict[str, str]) -> Rule:
    if not names:
        return rule
    return map_rule(rule, lambda t: _rename_term(t, names))


def _quantified(eff: Effect, params: Sequence[str]) -> Effect:
    """A delete that only applies where its atom holds is a quantified delete.

    ``-on(B,L0,T+1) :- move(B,L,T), on(B,L0,T).`` deletes ``on(B,L0)`` for the ``L0`` with
    ``on(B,L0)`` true; deleting an atom that is false changes nothing, so this is the delete
    ``on(B,_)``. The variables that become wildcards are the effect's own (not parameters)
    that occur once in the atom and nowhere else in the condition.
    """
    for i, c in enumerate(eff.condition):
        if not (isinstance(c, Lit) and c.sign == POS and c.atom == eff.atom):
            continue
        rest = [b for j, b in enumerate(eff.condition) if j != i]
        elsewhere: set[str] = set()
        for b in rest:
            elsewhere.update(b.all_vars() if isinstance(b, Agg) else b.vars())
        counts: dict[str, int] = {}
        for a in eff.atom.args:
            for v in term_vars(a):
                counts[v] = counts.get(v, 0) + 1
        local = {
            a.name
            for a in eff.atom.args
            if isinstance(a, Var)
            and not a.is_wild
            and a.name not in params
            and counts[a.name] == 1
            and a.name not in elsewhere
        }
        if not local:
            continue
        bound = {v for v in counts if v not in local}
        if not bound <= set(params) | elsewhere:
            continue  # a variable of the atom inside a term: keep the condition
        args = tuple(WILD if isinstance(a, Var) and a.name in local else a for a in eff.atom.args)
        return Effect(eff.atom.with_args(args), tuple(rest), eff.location, eff.via)
    return eff


def _empty_aggregate_pattern(agg: Agg) -> Atom | None:
    """For ``#count{ X : p(..X..) } = 0`` (and spellings), the atom ``p(..)`` with the
    element's own variables as wildcards."""
    if agg.sign != POS or len(agg.elements) != 1:
        return None
    zero = False
    if agg.left is not None and agg.right is None:
        t, op = agg.left  # t op AGG
        zero = (
            (op == "=" and t == Num(0))
            or (op == ">" and t == Num(1))
            or (op == ">=" and t == Num(0))
        )
    elif agg.right is not None and agg.left is None:
        op, t = agg.right
        zero = (
            (op == "=" and t == Num(0))
            or (op == "<" and t == Num(1))
            or (op == "<=" and t == Num(0))
        )
    if not zero:
        return None
    e = agg.elements[0]
    cond = e.condition if isinstance(e, AggElem) else (e.lit, *e.condition)
    lits = [c for c in cond if isinstance(c, Lit)]
    if len(lits) != 1 or lits[0].sign != POS or len(cond) != 1:
        return None
    local = {v for t in (e.terms if isinstance(e, AggElem) else ()) for v in term_vars(t)}
    atom = lits[0].atom
    return Atom(
        atom.pred,
        tuple(WILD if isinstance(a, Var) and a.name in local else a for a in atom.args),
        atom.neg,
    )


# ---------------------------------------------------------------------------------------------
# multi-shot programs are read as the one-shot program they stand for


def _from_multishot(parsed: Parsed) -> Parsed:
    """Rewrite ``step(t)`` rules with ``T+1`` for ``t`` and ``check(t)`` rules with the
    horizon, so that a multi-shot encoding is read like its one-shot form."""
    horizon = Sym(MULTISHOT_HORIZON)
    out = Parsed(directives=parsed.directives, texts=parsed.texts)
    t_var = BinOp("+", Var(TIME), Num(1))
    for s in parsed.statements:
        part, params = s.program
        if s.kind == "program":
            continue  # read as one program
        if s.kind == "external" and part == "check":
            continue
        if s.rule is None or part not in ("step", "check") or not params:
            out.statements.append(s)
            continue
        param = params[0]
        if part == "step":
            # step(t) goes from state t-1 (read as T) to state t (T+1); a rule that reads
            # only one time point is a rule of that state, read at T.
            repl: Term = t_var if _mentions_previous(s.rule, param) else Var(TIME)
        else:
            repl = horizon

        def f(t: Term, param: str = param, repl: Term = repl) -> Term:
            return simplify(
                map_terms(t, lambda x: repl if isinstance(x, Sym) and x.name == param else None)
            )

        rule = map_rule(s.rule, f)
        if part == "check":
            rule = Rule(
                rule.head,
                tuple(b for b in rule.body if not (isinstance(b, Lit) and b.atom.pred == QUERY)),
                rule.location,
            )
        out.statements.append(
            SourceStatement(s.kind, s.text, s.location, ("base", ()), rule=rule, raw=s.raw)
        )
    return out


def _mentions_previous(rule: Rule, param: str) -> bool:
    """``rule`` reads ``param-1`` somewhere."""
    found = False

    def visit(t: Term) -> None:
        nonlocal found
        if isinstance(t, BinOp) and t.op == "-" and t.left == Sym(param):
            found = True

    map_rule(rule, lambda t: map_terms(t, lambda x: visit(x)) or t)
    return found
