"""The problem's facts, ground by clingo from the instance: statics, the export's relations,
the initial state and the goal.

One program: the encoding's static rules and initial state with the instance, then
``macrogen_x_`` rules: the objects (every value of a static or of the initial state, and the
actions' constants); the fluents' relaxed reachable values (effects applied without deletes
or negative conditions, a computed value kept only when it is an object, and refused when
it is not: a PDDL task has finitely many objects); each relation of
:mod:`macrogen.pddl.lifted`, its fluent atoms read in the relaxed reachable state (which
holds every reachable state, so the relation holds wherever the action could apply); each
goal constraint's literal, over its static part. Its one answer set is the facts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import clingo

from macrogen.asp import PASSING_KINDS
from macrogen.asp.solving import term_of
from macrogen.errors import InputError, SourceLocation
from macrogen.model import (
    NOT,
    POS,
    ActionSchema,
    Atom,
    BodyLit,
    Cmp,
    Domain,
    Lit,
    Role,
    Rule,
    Term,
    Var,
)
from macrogen.pddl.lifted import LiftedAction, Relation, is_simple
from macrogen.plan.program import Program

__all__ = ["Facts", "ground_facts"]

P = "macrogen_x_"
_FACT_ROLES = (Role.STATIC, Role.CONST, Role.INITIAL, Role.DEFINED)

Tuple = tuple[Term, ...]


@dataclass
class Facts:
    statics: dict[tuple[str, int], set[Tuple]] = field(default_factory=dict)
    relations: dict[str, set[Tuple]] = field(default_factory=dict)
    init: set[tuple[str, Tuple]] = field(default_factory=set)
    goals: list[tuple[str, Tuple, bool]] = field(default_factory=list)
    objects: set[Term] = field(default_factory=set)


class _Program:
    """The text of the grounding program, built rule by rule."""

    def __init__(self, domain: Domain, consts: frozenset[str]) -> None:
        self.domain = domain
        self.consts = consts
        self.lines: list[str] = []
        self.count = 0

    def lit(self, b: BodyLit) -> str | None:
        """``b`` in the relaxed state (a negated fluent dropped)."""
        if isinstance(b, Lit) and self.domain.is_fluent(b.atom):
            if b.sign != POS:
                return None
            return f"{P}r_{b.atom}"
        return str(b)

    def body(self, parts: Sequence[BodyLit]) -> list[str]:
        return [t for t in (self.lit(b) for b in parts) if t is not None]

    def head_args(
        self, atom: Atom, body: list[str], bound: set[str]
    ) -> tuple[list[str], list[str]]:
        """The head's arguments (a computed one as a variable), and the checks of those: a
        value is computed unless it is a constant or a variable of a positive atom
        (``bound``), which holds only values of the instance."""
        args: list[str] = []
        computed: list[str] = []
        for t in atom.args:
            if is_simple(t, self.consts) and (not isinstance(t, Var) or t.name in bound):
                args.append(str(t))
            else:
                self.count += 1
                v = f"MACROGEN_X{self.count}"
                body.append(f"{v} = {t}")
                computed.append(v)
                args.append(v)
        return args, computed

    def reach(self, a: ActionSchema) -> None:
        top = [*a.static, *(Lit(p) for p in a.pre)]
        for e in (*a.add, *a.conditional):
            parts = [*top, *e.condition]
            body = self.body(parts)
            bound = {
                x.name
                for b in parts
                if isinstance(b, Lit) and b.sign == POS
                for x in b.atom.args
                if isinstance(x, Var)
            }
            args, computed = self.head_args(e.atom, body, bound)
            head = f"{P}r_{e.atom.pred}({','.join(args)})" if args else f"{P}r_{e.atom.pred}"
            guard = [f"{P}obj({v})" for v in computed]
            self.lines.append(f"{head} :- {', '.join([*body, *guard])}.")
            loc = e.location or a.location
            for v in computed:
                self.lines.append(
                    f"{P}escape({_quote(loc)},{v}) :- {', '.join(body)}, not {P}obj({v})."
                )


def _quote(loc: SourceLocation | None) -> str:
    text = str(loc) if loc is not None else "?"
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _universe(prog: _Program, constants: Sequence[Term]) -> None:
    d = prog.domain
    for sig in d.statics:
        for i in range(sig.arity):
            args = ["_"] * sig.arity
            args[i] = "X"
            prog.lines.append(f"{P}obj(X) :- {sig.name}({','.join(args)}).")
    for f in d.fluents:
        k = f.arity - 1
        names = [f"X{i}" for i in range(k)]
        atom = f"{f.name}({','.join([*names, '0'])})"
        prog.lines.append(
            f"{P}r_{f.name}({','.join(names)}) :- {atom}." if k else f"{P}r_{f.name} :- {atom}."
        )
        for v in names:
            prog.lines.append(f"{P}obj({v}) :- {atom}.")
    for c in constants:
        prog.lines.append(f"{P}obj({c}).")


def _relation_rule(prog: _Program, r: Relation) -> str:
    head = f"{P}rel_{r.name}" + (f"({','.join(r.variables)})" if r.variables else "")
    body = [*prog.body(r.binding), *(str(c) for c in r.conditions)]
    return f"{head} :- {', '.join(body)}."


def _goal_rules(
    domain: Domain, goals: Sequence[tuple[Rule | None, SourceLocation]]
) -> list[tuple[str, SourceLocation]]:
    """One rule per goal constraint: ``macrogen_x_goal(K,sign,f(args)) :- static part``."""
    out = []
    for k, (rule, where) in enumerate(goals):
        if rule is None:
            raise InputError("this goal has no PDDL form (macrogen cannot read it)", where)
        fluent = [
            b
            for b in rule.body
            if isinstance(b, Lit) and domain.time_index(b.atom.pred, len(b.atom.args)) is not None
        ]
        rest = [b for b in rule.body if b not in fluent]
        if len(fluent) != 1 or not all(isinstance(b, Lit | Cmp) for b in rest):
            raise InputError(
                "this goal constraint has no PDDL form: a PDDL goal is a conjunction of "
                "literals, a constraint forbids one fluent literal (over statics) at the horizon",
                where,
            )
        (g,) = fluent
        assert isinstance(g, Lit)
        atom = Atom(g.atom.pred, g.atom.args[:-1])
        if not domain.is_fluent(atom) or g.atom.neg:
            raise InputError(f"the goal reads {g.atom.pred}, which is no fluent", where)
        sign = "pos" if g.sign == NOT else "neg"
        term = f"{atom.pred}({','.join(map(str, atom.args))})" if atom.args else atom.pred
        body = ", ".join(str(b) for b in rest) or "#true"
        out.append((f"{P}goal({k},{sign},{term}) :- {body}.", where))
    return out


def ground_facts(
    domain: Domain,
    program: Program,
    actions: Sequence[LiftedAction],
    consts: frozenset[str],
    constants: Sequence[Term],
) -> Facts:
    """The facts of the instance of ``program`` for the lifted ``actions``."""
    prog = _Program(domain, consts)
    base = [s.internal_text for s in domain.statements if s.role in _FACT_ROLES]
    goals = [(s.rule, s.location) for s in domain.statements if s.role == Role.GOAL]
    for s in program.parsed.statements:
        if s.location.file not in program.instance_files or s.kind == "program":
            continue
        if s.kind in PASSING_KINDS:
            continue
        if s.rule is not None and s.rule.head is None and _reads_time(domain, s.rule):
            goals.append((s.rule, s.location))  # a goal given by the instance
        else:
            base.append(s.internal_text)
    _universe(prog, constants)
    for a in domain.actions:
        prog.reach(a)
    parts = [
        ("base", "\n".join(base), _where(program)),
        (P + "reach", "\n".join(prog.lines), _first_action(domain)),
    ]
    for la in actions:
        for r in la.relations:
            parts.append((f"{P}p{len(parts)}", _relation_rule(prog, r), r.location))
    for text, loc in _goal_rules(domain, goals):
        parts.append((f"{P}p{len(parts)}", text, loc))
    model = _solve(parts)
    return _read(domain, actions, model)


def _reads_time(domain: Domain, rule: Rule) -> bool:
    return any(
        isinstance(b, Lit) and domain.time_index(b.atom.pred, len(b.atom.args)) is not None
        for b in rule.body
    )


def _first_action(domain: Domain) -> SourceLocation | None:
    return domain.actions[0].location if domain.actions else None


def _where(program: Program) -> SourceLocation:
    return SourceLocation((program.instance_files or program.encoding_files)[0])


def _solve(parts: list[tuple[str, str, SourceLocation | None]]) -> list[clingo.Symbol]:
    messages: list[str] = []
    ctl = clingo.Control(
        ["--warn=none", "--models=2"], logger=lambda _c, m: messages.append(m), message_limit=5
    )
    for name, text, where in parts:
        try:
            ctl.add(name, [], text)
            ctl.ground([(name, [])])
        except RuntimeError:
            why = messages[-1].strip().splitlines()[0] if messages else "clingo refused it"
            raise InputError(
                f"clingo cannot enumerate this from the instance ({why.split(': ', 2)[-1]})",
                where,
            ) from None
    models: list[list[clingo.Symbol]] = []
    ctl.solve(on_model=lambda m: models.append(list(m.symbols(atoms=True))))
    if len(models) != 1:
        raise InputError(
            "the instance does not decide the statics and the initial state "
            f"({'no answer set' if not models else 'several answer sets'}): a PDDL problem "
            "states them",
            parts[0][2],
        )
    return models[0]


def _read(domain: Domain, actions: Sequence[LiftedAction], model: list[clingo.Symbol]) -> Facts:
    facts = Facts()
    relations = {r.name for a in actions for r in a.relations}
    used = {
        (p.pred, len(p.args))
        for a in actions
        for p in (*a.pre, *(c for e in a.effects for c in e.condition))
        if p.pred != "=" and p.pred not in relations and not domain.is_fluent(Atom(p.pred, p.args))
    }
    fluents = {(f.name, f.arity) for f in domain.fluents}
    escaped: list[clingo.Symbol] = []
    for sym in model:
        name, args = sym.name, sym.arguments
        if name == P + "obj":
            facts.objects.add(term_of(args[0]))
        elif name == P + "escape":
            escaped.append(sym)
        elif name.startswith(P + "rel_") and name[len(P) + 4 :] in relations:
            facts.relations.setdefault(name[len(P) + 4 :], set()).add(tuple(map(term_of, args)))
        elif name == P + "goal":
            g = args[2]
            facts.goals.append((g.name, tuple(map(term_of, g.arguments)), args[1].name == "pos"))
        elif (name, len(args)) in used:
            facts.statics.setdefault((name, len(args)), set()).add(tuple(map(term_of, args)))
        elif (name, len(args)) in fluents and args[-1] == clingo.Number(0):
            facts.init.add((name, tuple(map(term_of, args[:-1]))))
    if escaped:
        where, value = escaped[0].arguments
        raise InputError(
            f"this effect computes the value {value}, which is no value of the instance (no "
            "static or initial fact holds it): a PDDL problem has finitely many objects",
            _parse_location(where.string),
        )
    for r in relations:
        facts.relations.setdefault(r, set())
        facts.relations[r] = {t for t in facts.relations[r] if set(t) <= facts.objects}
    for key in used:
        facts.statics.setdefault(key, set())
    facts.goals.sort(key=str)
    return facts


def _parse_location(text: str) -> SourceLocation:
    file, _, rest = text.rpartition(":")
    file2, _, line = file.rpartition(":")
    if line.isdigit() and rest.isdigit():
        return SourceLocation(file2, int(line), int(rest))
    return SourceLocation(text)
