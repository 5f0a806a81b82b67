"""Plans both ways between PDDL plan files and macrogen's plans, and their replay.

A PDDL plan file (what Fast Downward writes: one ``(action obj ...)`` per line, ``;``
comments) over an exported domain maps back by the export's names (:class:`Export`): the
action and its first arguments, the encoding's parameters (the export's own parameters, a
wildcard's or a computed argument's, are left out), a macro step expanded by its ``%@macro``
comment. Either way, the plan is replayed on the encoding as written before it is reported:
a plan that does not replay is a :class:`~macrogen.errors.PlanError`.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import clingo

from macrogen.asp.solving import term_of
from macrogen.errors import InputError, PlanError, SourceLocation
from macrogen.fileio import read_text
from macrogen.model import Cmp, Domain, Expansion, Num, Str, Sym, Term, Var
from macrogen.pddl.export import Export
from macrogen.pddl.header import pddl_key
from macrogen.plan.program import Program
from macrogen.plan.reading import value, value_of
from macrogen.plan.replay import replay, replay_expansion
from macrogen.plan.result import PlanStep, Value

__all__ = [
    "first_step",
    "pddl_plan_text",
    "read_pddl_plan",
    "read_pddl_plan_text",
    "replay_steps",
    "steps_of",
]

_STEP = re.compile(r"\(\s*([^()\s]+)((?:\s+[^()\s]+)*)\s*\)")


def _symbol(t: Term) -> clingo.Symbol:
    return clingo.parse_term(str(t))


def read_pddl_plan(
    path: str, export: Export, program: Program, macros: dict[str, Expansion] | None = None
) -> list[PlanStep]:
    """The steps of the PDDL plan file ``path`` (``InputError`` at the place of a line
    that is not a step of the exported domain); a step of one of ``macros`` (the macros of
    a PDDL domain composed on the export, :func:`~macrogen.pddl.header.header_expansions`)
    is its steps over the export."""
    return read_pddl_plan_text(read_text(path, "PDDL plan"), path, export, program, macros)


def read_pddl_plan_text(
    text: str,
    path: str,
    export: Export,
    program: Program,
    macros: dict[str, Expansion] | None = None,
) -> list[PlanStep]:
    steps: list[PlanStep] = []
    for n, line in enumerate(text.splitlines(), 1):
        body = line.split(";", 1)[0]
        if not body.strip():
            continue
        col = len(body) - len(body.lstrip()) + 1
        where = SourceLocation(path, n, col)
        m = _STEP.fullmatch(body.strip())
        if m is None:
            raise InputError("expected a step '(action object ...)'", where)
        for name, words in _expand(macros or {}, m.group(1), m.group(2).split(), where):
            steps.append(_step(export, program, len(steps), name, words, where))
    return steps


def _expand(
    macros: dict[str, Expansion], name: str, words: list[str], where: SourceLocation
) -> list[tuple[str, list[str]]]:
    """A step of a macro of the composed PDDL domain as its steps (the action's objects are
    the macro's parameters, in its spec's order); another step as it is."""
    macro = macros.get(pddl_key(name))
    if macro is None:
        return [(name, words)]
    if len(words) != len(macro.params):
        raise InputError(
            f"{name} takes {len(macro.params)} objects, the step gives {len(words)}", where
        )
    steps = macro.map_back([Sym(w.lower()) for w in words])
    return [(s.action, [str(a) for a in s.args]) for s in steps]


def _step(
    export: Export, program: Program, k: int, name: str, words: list[str], where: SourceLocation
) -> PlanStep:
    action = export.action_of(name)
    if action is None:
        raise InputError(f"'{name}' is no action of the exported domain", where)
    if len(words) != len(action.params):
        raise InputError(
            f"{name} takes {len(action.params)} objects, the step gives {len(words)}", where
        )
    terms: list[Term] = []
    for w in words[: action.arity]:
        t = export.value_of(w)
        if t is None:
            raise InputError(f"'{w}' is no object of the exported problem", where)
        terms.append(t)
    args = tuple(value(_symbol(t)) for t in terms)
    return PlanStep(k, action.name, args, _expansion(program, action.name, terms))


def _expansion(
    program: Program, name: str, terms: Sequence[Term]
) -> tuple[tuple[str, tuple[Value, ...]], ...] | None:
    """A macro step's simple steps, by the encoding's ``%@macro`` comments (None for a
    simple action)."""
    macro = program.macros.get(name)
    if macro is None:
        return None
    return tuple((s.action, tuple(map(value_of, s.args))) for s in macro.map_back(terms))


def _value_symbol(v: Value) -> clingo.Symbol:
    """A plan's argument as clingo reads it (as the replay of macrogen plan does)."""
    if isinstance(v, int):
        return clingo.Number(v)
    try:
        return clingo.parse_term(v)
    except RuntimeError:
        return clingo.String(v)


def _term(v: Value, export: Export) -> Term:
    for t in (Num(v),) if isinstance(v, int) else (Sym(v), Str(v)):
        if t in export.objects.forward:
            return t
    return term_of(_value_symbol(v))


def pddl_plan_text(steps: Sequence[PlanStep], export: Export, *, expand: bool) -> str:
    """``steps`` as a PDDL plan over the export (macro steps as their simple steps when
    ``expand``). An action with parameters of the export's own (a wildcard or a computed
    argument in a precondition) gets values that meet its precondition along the plan
    (:mod:`macrogen.pddl.witness`)."""
    lines: list[tuple[str, list[str]]] = []
    own = False
    for s in steps:
        parts = s.expands_to if expand and s.expands_to is not None else ((s.action, s.args),)
        for name, args in parts:
            action = next((a for a in export.actions if a.name == name), None)
            if action is None:
                raise InputError(f"the plan's action {name} is no action of the encoding")
            own = own or len(action.params) != action.arity
            words = [export.objects.value(_term(v, export)) for v in args]
            lines.append((export.preds.forward[("action", name)], words))
    if own:
        from macrogen.pddl.witness import complete_steps

        lines = complete_steps(export, lines)
    text = [f"({' '.join([name, *words])})" for name, words in lines]
    text.append(f"; cost = {len(lines)} (unit cost)")
    return "\n".join(text) + "\n"


def first_step(domain: Domain) -> int:
    """The first step at which the actions may occur (``T > 0``: 1), for the replay."""
    low = 0
    for a in domain.actions:
        for b in a.time_guard:
            if not (isinstance(b, Cmp) and b.left == Var(domain.time_var)):
                continue
            if isinstance(b.right, Num) and b.op in (">", ">="):
                low = max(low, b.right.value + (1 if b.op == ">" else 0))
    return low


def replay_steps(program: Program, steps: Sequence[PlanStep], offset: int = 0) -> bool:
    """Replay ``steps`` (one action a step, from ``offset``) on the encoding as written;
    :class:`PlanError` when it does not. True when a macro plan's expansion replayed too."""
    atoms = [(s.action, tuple(map(_value_symbol, s.args)), offset + i) for i, s in enumerate(steps)]
    try:
        replay(program, atoms, offset + len(steps))
    except PlanError:
        n = len(steps)
        raise PlanError(
            f"the plan of {n} step{'s' * (n != 1)} does not replay on the encoding as written: "
            "with exactly its actions, one a step, the program has no answer set (macrogen "
            "validate --plan names the step that fails, on an instance of a domain it knows)"
        ) from None
    return bool(program.macros) and offset == 0 and replay_expansion(program, steps)


_INT_RANGE = range(-(2**31), 2**31)  # clingo's numbers


def steps_of(raw: Sequence[object], program: Program, file: str = "<plan>") -> list[PlanStep]:
    """Plan steps from the JSON steps of a plan file (macro steps expanded anew);
    :class:`InputError` at the file for a step that is not ``{"action": NAME, "args": [..]}``
    with numbers clingo can hold or strings."""
    out = []
    for k, s in enumerate(raw):
        if not isinstance(s, dict) or not isinstance(s.get("action"), str):
            raise InputError(
                f'step {k + 1} of the plan is not a step {{"action": NAME, "args": [...]}}',
                SourceLocation(file),
            )
        name = s["action"]
        args_raw = s.get("args", [])
        bad = not isinstance(args_raw, list) or any(
            isinstance(a, bool)
            or not isinstance(a, int | str)
            or (isinstance(a, int) and a not in _INT_RANGE)
            for a in args_raw
        )
        if bad:
            raise InputError(
                f"step {k + 1} of the plan ({name}): its args must be a list of numbers "
                "(32-bit, as clingo's) and strings",
                SourceLocation(file),
            )
        args = tuple(args_raw)
        terms = [term_of(_value_symbol(a)) for a in args]
        out.append(PlanStep(k, name, args, _expansion(program, name, terms)))
    return out
