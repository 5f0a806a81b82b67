"""clingo's incremental mode: ``#program base/step(t)/check(t)`` read as one-shot.

clingo's incmode grounds ``base`` and ``check(0)``, then for ``t = 1, 2, ...`` ``step(t)``
and ``check(t)``, and solves with the external ``query(t)`` true for the current ``t`` only
(the ``<incmode>`` library declares it). So the one-shot program of horizon ``H`` is::

    base rules                                  as written
    step(t) rules       r[t := T+1]  with  T = 0..H-1 in the body
    check(t) rules      r[t := H]  without query(t)   (query(t) holds only at the horizon)
    check(t) rules without query(t)   r[t := T]  with  T = 0..H   (they accumulate)

which is exact: the same answer sets, atom for atom. ``imax`` (the largest horizon), ``imin``
and ``istop`` are read from the ``#const`` statements for the planner. The inverse (placing
one-shot rules back into the parts) is :mod:`macrogen.incremental`.
"""

from __future__ import annotations

from dataclasses import dataclass

from macrogen.asp import PASSING_KINDS, Parsed, SourceStatement
from macrogen.errors import ClassificationError, SourceLocation
from macrogen.model import (
    POS,
    BinOp,
    Cmp,
    Interval,
    Lit,
    Num,
    Rule,
    Str,
    Sym,
    Term,
    Var,
    map_rule,
    map_terms,
    simplify,
)
from macrogen.parse.dialects.common import without_statements
from macrogen.walk import fresh_name, rule_vars

QUERY = "query"
PARTS = ("base", "step", "check")


@dataclass(frozen=True)
class MultiShot:
    """How a multi-shot program was written: its parts' parameters, the horizon constant its
    one-shot form uses, whether it declares ``query(t)`` itself, and incmode's constants."""

    step_param: str | None
    check_param: str | None
    horizon: str  # the constant of the one-shot form (fresh: the program has no such name)
    incmode: SourceLocation | None  # `#include <incmode>.`
    query_declared: bool
    imax: int | None = None
    imin: int | None = None
    istop: str | None = None


def is_multishot(parsed: Parsed) -> bool:
    return (
        any(s.kind == "program" and (s.name != "base" or s.params) for s in parsed.statements)
        or parsed.incmode is not None
    )


def to_one_shot(parsed: Parsed) -> tuple[Parsed, MultiShot]:
    """The one-shot form of a multi-shot program (see the module's docstring)."""
    params = _part_params(parsed)
    horizon = fresh_name("horizon", _names(parsed), plain=True)
    out = without_statements(parsed)
    first = next((s for s in parsed.statements if s.kind != "program"), None)
    where = first.location if first is not None else SourceLocation(parsed.files[0])
    out.statements.append(
        SourceStatement(
            "const",
            "",
            where,
            ("base", ()),
            name=horizon,
            value=Num(0),
            internal=f"#const {horizon} = 0.",
        )
    )
    declared = False
    for s in parsed.statements:
        part, ps = s.program
        if s.kind == "program":
            continue
        if part == "check" and s.kind == "external" and _is_query_external(s, ps):
            declared = True
            continue
        out.statements.append(_one_shot(s, part, ps[0] if ps else None, horizon))
    ms = MultiShot(
        params.get("step"),
        params.get("check"),
        horizon,
        parsed.incmode,
        declared,
        _const_int(parsed, "imax"),
        _const_int(parsed, "imin"),
        _const_str(parsed, "istop"),
    )
    return out, ms


def _part_params(parsed: Parsed) -> dict[str, str]:
    out: dict[str, str] = {}
    for s in parsed.statements:
        if s.kind != "program":
            continue
        if s.name not in PARTS:
            raise ClassificationError(
                f"'#program {s.name}': macrogen reads clingo's incremental parts base, "
                "step(t) and check(t)",
                s.location,
            )
        want = 0 if s.name == "base" else 1
        if len(s.params) != want:
            takes = "one parameter, the step" if want else "no parameter"
            raise ClassificationError(
                f"the part {s.name} takes {takes}, not {len(s.params)}", s.location
            )
        if want:
            out.setdefault(s.name, s.params[0])
    return out


def _names(parsed: Parsed) -> set[str]:
    names: set[str] = set()
    for s in parsed.statements:
        if s.name:
            names.add(s.name)
        names.update(n for n, _ in s.predicates)
        if s.rule is not None:

            def visit(t: Term) -> Term | None:
                if isinstance(t, Sym):
                    names.add(t.name)
                return None

            map_rule(s.rule, lambda t: map_terms(t, visit))
    return names


def _is_query_external(s: SourceStatement, params: tuple[str, ...]) -> bool:
    a = s.external
    return (
        a is not None
        and a.pred == QUERY
        and len(a.args) == 1
        and bool(params)
        and a.args[0] == Sym(params[0])
    )


def _one_shot(s: SourceStatement, part: str, param: str | None, horizon: str) -> SourceStatement:
    if s.kind in PASSING_KINDS:
        return _moved(s, s.rule)  # not part of the internal program anyway
    if part == "base" or param is None:
        return _moved(s, s.rule)
    if s.kind != "rule" or s.raw or s.rule is None:
        if _mentions_param(s, param):
            raise ClassificationError(
                f"this statement of the part {part}({param}) uses its parameter but is not a "
                "rule macrogen reads (write it as a rule of plain atoms)",
                s.location,
            )
        return _moved(s, s.rule)
    rule = s.rule
    if part == "step":
        if _reads_query(rule, param):
            raise ClassificationError(
                f"query({param}) belongs to the check part, not to step({param})", s.location
            )
        # step(t) for t = 1..H is T+1 for T = 0..H-1: the step's earlier state is T, as in
        # the internal form
        var = fresh_name("T", rule_vars(rule), plain=True)
        new = map_rule(_subst(rule, param, BinOp("+", Var(var), Num(1))), simplify)
        last = BinOp("-", Sym(horizon), Num(1))
        body = (*new.body, Cmp("=", Var(var), Interval(Num(0), last)))
        return _moved(s, Rule(new.head, body, rule.location))
    # check(t): with query(t), only at the horizon; without, at every step so far
    if _reads_query(rule, param):
        kept = tuple(b for b in rule.body if not _is_query(b, param))
        return _moved(s, _subst(Rule(rule.head, kept, rule.location), param, Sym(horizon)))
    var = fresh_name("T", rule_vars(rule), plain=True)
    new = _subst(rule, param, Var(var))
    body = (*new.body, Cmp("=", Var(var), Interval(Num(0), Sym(horizon))))
    return _moved(s, Rule(new.head, body, rule.location))


def _moved(s: SourceStatement, rule: Rule | None) -> SourceStatement:
    changed = rule is not s.rule
    return SourceStatement(
        s.kind,
        s.text,
        s.location,
        ("base", ()),
        rule=rule,
        raw=s.raw,
        name=s.name,
        value=s.value,
        params=s.params,
        external=s.external,
        unsupported=s.unsupported,
        predicates=s.predicates,
        alternatives=s.alternatives,
        internal=str(rule) if changed and rule is not None else s.internal,
    )


def _subst(rule: Rule, param: str, by: Term) -> Rule:
    return map_rule(rule, lambda t: map_terms(t, lambda x: by if x == Sym(param) else None))


def _is_query(b: object, param: str) -> bool:
    return (
        isinstance(b, Lit)
        and b.sign == POS
        and b.atom.pred == QUERY
        and b.atom.args == (Sym(param),)
    )


def _reads_query(rule: Rule, param: str) -> bool:
    return any(_is_query(b, param) for b in rule.body)


def _mentions_param(s: SourceStatement, param: str) -> bool:
    return param in s.text.replace("(", " ").replace(")", " ").replace(",", " ").split()


def _const_int(parsed: Parsed, name: str) -> int | None:
    for s in parsed.statements:
        if s.kind == "const" and s.name == name and isinstance(s.value, Num):
            return s.value.value
    return None


def _const_str(parsed: Parsed, name: str) -> str | None:
    for s in parsed.statements:
        if s.kind == "const" and s.name == name:
            if isinstance(s.value, Str):
                return s.value.value
            if isinstance(s.value, Sym):
                return s.value.name
    return None
