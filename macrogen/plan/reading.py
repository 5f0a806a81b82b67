"""The plan in a model: the action atoms of the internal program, macro steps expanded."""

from __future__ import annotations

from collections.abc import Sequence

import clingo

from macrogen.asp.solving import term_of
from macrogen.model import Num, Str, Sym, Term
from macrogen.plan.program import Program
from macrogen.plan.result import PlanStep, Value

__all__ = ["compress", "read_plan", "value", "value_of"]


def value(sym: clingo.Symbol) -> Value:
    if sym.type == clingo.SymbolType.Number:
        return sym.number
    if sym.type == clingo.SymbolType.String:
        return sym.string
    if sym.type == clingo.SymbolType.Function and not sym.arguments and not sym.negative:
        return sym.name
    return str(sym)


def value_of(t: Term) -> Value:
    """A ground term as a plan's value, spelled as :func:`value` spells its symbol."""
    if isinstance(t, Num):
        return t.value
    if isinstance(t, Str):
        return t.value
    if isinstance(t, Sym):
        return t.name
    return str(t)


def read_plan(program: Program, atoms: Sequence[clingo.Symbol], horizon: int) -> list[PlanStep]:
    """The actions at the steps ``0 .. horizon-1`` (an action chosen outside them, where an
    encoding lets one, is not part of the plan: it changes no state up to the horizon)."""
    steps: list[PlanStep] = []
    for sym in atoms:
        if sym.type != clingo.SymbolType.Function or sym.negative:
            continue
        pos = program.actions.get((sym.name, len(sym.arguments)))
        if pos is None:
            continue
        t = sym.arguments[pos]
        if t.type != clingo.SymbolType.Number or not 0 <= t.number < horizon:
            continue
        rest = [a for i, a in enumerate(sym.arguments) if i != pos]
        args = tuple(value(a) for a in rest)
        macro = program.macros.get(sym.name)
        expands = None
        if macro is not None:
            steps_back = macro.map_back([term_of(a) for a in rest])
            expands = tuple((s.action, tuple(map(value_of, s.args))) for s in steps_back)
        steps.append(PlanStep(t.number, sym.name, args, expands))
    steps.sort(key=lambda s: (s.step, s.action, s.args))
    return steps


def compress(steps: list[PlanStep]) -> list[PlanStep]:
    """Drop idle steps: renumber the steps that hold actions 0, 1, 2, ..."""
    times = sorted({s.step for s in steps})
    index = {t: i for i, t in enumerate(times)}
    return [PlanStep(index[s.step], s.action, s.args, s.expands_to) for s in steps]
