"""PDDL to ASP: a PDDL domain as an encoding in macrogen's internal form, a problem as facts.

The encoding is the plain time-indexed style (docs/encoding-conventions.md): one choice rule
per action (types and static conditions, preconditions at ``T``), one rule per add effect
(``f(..,T+1) :- a(..,T), condition``), deletes through an auxiliary ``del_f`` that is the
exception of the fluent's frame rule, at most one action per step, the horizon ``timemax``.
Types are unary statics (``room(X)``), subtypes rules ``thing(X) :- portable(X).``, every
object also an ``object``. PDDL names are case-insensitive: the ASP names are in lower case,
``-`` written ``_``.

>>> text = domain_asp(load_pddl_domain("gripper.pddl"))     # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Iterable

from pddl.core import Problem
from pddl.logic.base import And, Not
from pddl.logic.predicates import EqualTo, Predicate

from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import read_text
from macrogen.model import NOT, ActionSchema, Atom, BodyLit, Cmp, Effect, Lit, Sym, Term, Var
from macrogen.pddl.parsers import problem_parser
from macrogen.pddl.reader import PddlSource, clingo_name, parse_guarded

__all__ = ["domain_asp", "problem_asp", "problem_asp_text"]


def _term(t: Term) -> str:
    if isinstance(t, Sym):
        return t.name.lower()
    return str(t)


def _atom(a: Atom, time: str | None = None) -> str:
    args = [_term(x) for x in a.args]
    if time is not None:
        args.append(time)
    return f"{a.pred}({','.join(args)})" if args else a.pred


def _lit(b: BodyLit, fluents: set[str], time: str = "T") -> str:
    if isinstance(b, Lit):
        t = time if b.atom.pred in fluents else None
        return ("not " if b.sign == NOT else "") + _atom(b.atom, t)
    if isinstance(b, Cmp):
        return f"{_term(b.left)} {b.op} {_term(b.right)}"
    raise InputError(f"'{b}' has no ASP form here")


def _head(a: ActionSchema, time: str = "T") -> str:
    return _atom(Atom(a.name, tuple(Var(p) for p in a.params)), time)


def _untyped(a: ActionSchema) -> list[str]:
    typed = {
        b.atom.args[0].name
        for b in a.static
        if isinstance(b, Lit) and b.sign != NOT and len(b.atom.args) == 1
        if isinstance(b.atom.args[0], Var)
    }
    bound = typed | {v for p in a.pre for v in p.vars()}
    return [p for p in a.params if p not in bound]


def domain_asp(source: PddlSource) -> str:
    """The encoding of ``source``'s actions (no instance: see :func:`problem_asp`)."""
    d = source.domain
    fluents = {f.name for f in d.fluents}
    names = {s.name for s in (*d.fluents, *d.statics)} | {a.name for a in d.actions}
    for n in sorted(names):
        if n in ("time", "object", "timemax") or n in {f"del_{f}" for f in fluents}:
            raise InputError(
                f"the name '{source.names.get(n, n)}' is one the ASP translation uses itself "
                "(time, object, timemax, del_FLUENT): rename it",
                d.actions[0].location if d.actions else None,
            )
    lines = [
        f"% The PDDL domain {source.pddl.name} ({d.files[0]}) in macrogen's internal form.",
        "#const timemax = 10.",
        "time(0..timemax).",
        "",
    ]
    for st in d.statements:
        lines.append(st.text)
    if d.statements:
        lines.append("")
    deletes: dict[str, list[str]] = {}
    for a in d.actions:
        body = [f"object({p})" for p in _untyped(a)]
        body += [_lit(b, fluents) for b in a.static]
        body += [_atom(p, "T") for p in a.pre]
        body += [f"not {_atom(p, 'T')}" for p in a.pre_neg]
        body += ["time(T)", "T < timemax"]
        lines.append(f"{{ {_head(a)} }} :- {', '.join(body)}.")
        for e in (*a.add, *a.conditional):
            lines.append(f"{_atom(e.atom, 'T+1')} :- {', '.join(_effect_body(a, e, fluents))}.")
        for e in a.delete:
            head = f"del_{e.atom.pred}({','.join([*map(_term, e.atom.args), 'T'])})"
            deletes.setdefault(e.atom.pred, []).append(
                f"{head} :- {', '.join(_effect_body(a, e, fluents))}."
            )
        lines.append("")
    for f in d.fluents:
        k = f.arity - 1
        vs = [f"V{i + 1}" for i in range(k)]
        frame = f"{_atom(Atom(f.name, tuple(Var(v) for v in vs)), 'T+1')} :- "
        frame += f"{_atom(Atom(f.name, tuple(Var(v) for v in vs)), 'T')}, time(T), T < timemax"
        if f.name in deletes:
            lines.extend(deletes[f.name])
            frame += f", not del_{f.name}({','.join([*vs, 'T'])})"
        lines.append(frame + ".")
    lines.append("")
    choices = "; ".join(f"{_atom(Atom(a.name, (Var('_'),) * a.arity), 'T')}" for a in d.actions)
    lines.append(f":- time(T), T < timemax, 2 {{ {choices} }}.")
    return "\n".join(lines) + "\n"


def _effect_body(a: ActionSchema, e: Effect, fluents: set[str]) -> list[str]:
    body = [_head(a)] + [_lit(c, fluents) for c in e.condition]
    local = {v for v in e.atom.vars() if v not in a.params}
    bound = {
        v for c in e.condition if isinstance(c, Lit) and c.sign != NOT for v in c.vars()
    } | set(a.params)
    body += [f"object({v})" for v in sorted(local - bound)]
    return [*body, "T < timemax"]


def problem_asp(source: PddlSource, path: str) -> str:
    """The facts of the PDDL problem ``path`` over ``source``'s domain: objects with their
    types, the initial state at time 0, the goal as constraints at ``timemax``."""
    return problem_asp_text(source, read_text(path, "PDDL problem"), path)


def problem_asp_text(source: PddlSource, text: str, path: str) -> str:
    """:func:`problem_asp` of the problem's text."""
    problem: Problem = parse_guarded(problem_parser(), text, path)
    where = SourceLocation(path, 1, 1)
    d = source.domain
    fluents = {f.name for f in d.fluents}
    lines = [f"% The PDDL problem {problem.name} ({path})."]
    objects = [*source.pddl.constants, *problem.objects]
    for o in sorted(objects, key=lambda c: str(c.name)):
        name = str(o.name).lower()
        lines.append(f"object({name}).")
        for t in sorted(str(t) for t in o.type_tags):
            if t != "object":
                lines.append(f"{_name(source, str(t))}({name}).")
    for f in sorted(problem.init, key=str):
        if not isinstance(f, Predicate):
            raise InputError(f"the initial fact '{f}' is not read (atoms are)", where)
        a = _ground(source, f)
        lines.append(f"{_atom(a, '0' if a.pred in fluents else None)}.")
    for g in _conjuncts(problem.goal, where):
        if isinstance(g, Predicate):
            a = _ground(source, g)
            lines.append(f":- not {_atom(a, 'timemax' if a.pred in fluents else None)}.")
        elif isinstance(g, Not) and isinstance(g.argument, Predicate):
            a = _ground(source, g.argument)
            lines.append(f":- {_atom(a, 'timemax' if a.pred in fluents else None)}.")
        else:
            raise InputError(f"the goal '{g}' is not read (a conjunction of literals is)", where)
    return "\n".join(lines) + "\n"


def _ground(source: PddlSource, p: Predicate) -> Atom:
    return Atom(_name(source, str(p.name)), tuple(Sym(str(t.name)) for t in p.terms))


def _name(source: PddlSource, pddl_name: str) -> str:
    """The domain's name for a predicate or type of a problem: PDDL names are
    case-insensitive, the translation spells them as the domain does."""
    for mine, theirs in source.names.items():
        if theirs.lower() == pddl_name.lower():
            return mine
    return clingo_name(pddl_name)


def _conjuncts(f: object, where: SourceLocation) -> Iterable[object]:
    if isinstance(f, And):
        for x in f.operands:
            yield from _conjuncts(x, where)
    elif isinstance(f, EqualTo):
        raise InputError("an equality in a goal is not read", where)
    elif f is not None:
        yield f
