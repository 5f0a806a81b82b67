"""The base encoding's text, with the edits that name the macros.

In: the :class:`~.target.Target`, the :class:`~.deletes.Deletes` and each base file's text.
Out: the files' texts concatenated, comments and layout kept, where only these statements
are rewritten: frame rules that get the macros' exceptions, cardinality constraints over the
actions that count the macros too, and (macros only) the simple actions' choice rules.
"""

from __future__ import annotations

from macrogen.asp.parsing import file_includes
from macrogen.emit.deletes import Deletes
from macrogen.emit.target import T, Target
from macrogen.errors import CompositionError
from macrogen.model import (
    POS,
    WILD,
    Agg,
    AggElem,
    Atom,
    BodyLit,
    Choice,
    CondLit,
    Lit,
    Rule,
    Statement,
    Sym,
    Term,
    Var,
)

__all__ = ["extend_concurrency", "rewrite_base"]

_BASE = "#program base."


def rewrite_base(target: Target, deletes: Deletes, texts: dict[str, str], only: bool) -> str:
    d = target.d
    by_file: dict[str, list[tuple[int, Statement]]] = {}
    for i, s in enumerate(d.statements):
        by_file.setdefault(s.location.file, []).append((i, s))
    out: list[str] = []
    parts = dict(d.include_parts)
    # a program in parts: each file written out below goes in the part of its #include
    in_parts = any("#program" in t for t in texts.values())
    for f in d.files:
        text = texts[f]
        edits: list[tuple[int, int, str]] = []
        for i, s in by_file.get(f, []):
            new = _rewrite(target, deletes, only, i, s)
            if new is None:
                continue
            start = _offset(text, s)
            edits.append((start, start + len(s.text), new))
        # the included files are written out below, rewritten like the others: their
        # `#include` would read them a second time (their `#const` twice: an error)
        for start, end, path in file_includes(f, text):
            # clingo goes on in the base part after an #include (macrogen's reader too)
            after = f"\n{_BASE}" if parts.get(path, _BASE) != _BASE else ""
            edits.append((start, end, f"% {text[start:end]} (written out below){after}"))
        for start, end, new in sorted(edits, reverse=True):
            text = text[:start] + new + text[end:]
        if len(d.files) > 1:
            out.append(f"% ---- {f}\n")
        if in_parts and f in parts:
            out.append(f"{parts[f]}\n")
        out.append(text if text.endswith("\n") else text + "\n")
    if only:
        out.append(
            "\n% Macros only: the simple actions are never chosen; their names stay in "
            "the\n% frame rules above.\n"
        )
        out.extend(f"#defined {a.name}/{a.arity + 1}.\n" for a in d.actions)
    return "".join(out)


def _rewrite(target: Target, deletes: Deletes, only: bool, i: int, s: Statement) -> str | None:
    if s.role == "action" and s.extra and s.rule is not None:
        return _split_choice(target, only, s)
    if s.role == "action" and only:
        return f"% (macros only: the choice rule of {', '.join(s.actions)} is not used)"
    if s.role == "frame" and i in deletes.frame_extra and s.rule is not None:
        rule = s.rule
        return target.text(Rule(rule.head, (*rule.body, *deletes.frame_extra[i]), rule.location))
    if s.role == "concurrency" and s.rule is not None:
        extended = extend_concurrency(target, s.rule)
        return None if extended is None else target.text(extended)
    return None


def _split_choice(target: Target, only: bool, s: Statement) -> str | None:
    """A choice over several actions, written as the parser reads it (one choice rule
    per action, a constraint for the bounds) with the macros counted too."""
    assert s.rule is not None
    rules = [s.rule, *s.extra]
    choices = [r for r in rules if isinstance(r.head, Choice)]
    bounds = [r for r in rules if r.head is None]
    extended = [extend_concurrency(target, r) or r for r in bounds]
    if not only and extended == bounds:
        return None  # no macro is made of these actions: the statement stays as written
    lines = [f"% (the choice of {', '.join(s.actions)}, one rule per action)"]
    for r in choices:
        text = target.text(r)
        lines.append(f"% (macros only) {text}" if only else text)
    lines.extend(target.text(r) for r in extended)
    return "\n".join(lines)


def extend_concurrency(target: Target, rule: Rule) -> Rule | None:
    """An aggregate that lists actions lists the macros made of them too (``None``: the
    rule lists none of the macros' actions)."""
    changed = False
    body: list[BodyLit] = []
    for b in rule.body:
        if not isinstance(b, Agg):
            body.append(b)
            continue
        elements = _with_macros(target, b)
        changed = changed or len(elements) > len(b.elements)
        body.append(Agg(b.function, tuple(elements), b.left, b.right, b.sign))
    return Rule(rule.head, tuple(body), rule.location) if changed else None


def _with_macros(target: Target, b: Agg) -> list[CondLit | AggElem]:
    """The elements of ``b``, and one per macro made of an action that ``b`` lists."""
    listed = set()
    time: Term = T
    for e in b.elements:
        atom = e.lit.atom if isinstance(e, CondLit) else _first_atom(e)
        if atom is not None and target.d.action(atom.pred) is not None and atom.args:
            listed.add(atom.pred)
            time = atom.args[-1]
    elements: list[CondLit | AggElem] = list(b.elements)
    for sec in target.macros:
        if not any(st.action in listed for st in sec.comp.macro.steps):
            continue
        n = len(sec.comp.macro.schema.params)
        if isinstance(b.elements[0], CondLit):
            elements.append(CondLit(Lit(Atom(sec.name, (*([WILD] * n), time)))))
        else:
            vs = tuple(Var(f"M{j + 1}_") for j in range(n))
            elements.append(AggElem((Sym(sec.name), *vs), (Lit(Atom(sec.name, (*vs, time))),)))
    return elements


def _first_atom(e: AggElem) -> Atom | None:
    for c in e.condition:
        if isinstance(c, Lit) and c.sign == POS:
            return c.atom
    return None


def _offset(text: str, s: Statement) -> int:
    """Where statement ``s`` starts in its file's text (clingo counts columns in bytes)."""
    lines = text.split("\n")
    line = lines[s.location.line - 1]
    column = len(line.encode("utf-8")[: s.location.column - 1].decode("utf-8", "ignore"))
    start = sum(len(ln) + 1 for ln in lines[: s.location.line - 1]) + column
    if text[start : start + len(s.text)] != s.text:
        raise CompositionError("cannot find the statement in its file", s.location)
    return start
