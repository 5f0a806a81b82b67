"""A multi-shot program (``#program base/step(t)/check(t)``) read as the one-shot program it
stands for: ``step(t)`` rules with ``T+1`` for ``t``, ``check(t)`` rules at the horizon."""

from __future__ import annotations

from macrogen.asp import Parsed, SourceStatement
from macrogen.incremental import QUERY
from macrogen.model import BinOp, Lit, Num, Rule, Sym, Term, Var, map_rule, map_terms, simplify
from macrogen.parse.reading import TIME

MULTISHOT_HORIZON = "horizon"  # how a multi-shot program's check(t) parameter is read


def from_multishot(parsed: Parsed) -> Parsed:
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
