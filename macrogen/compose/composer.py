"""The public entry points: compose the macros of a specification.

In: a parsed domain and macro specs (or a spec file or text, :func:`compose_specs`). Out: one
:class:`Composition` per macro, in order. The stages run in this order for each macro, and
the rules they write follow it: bindings, head and type checks, conditions step by step
(regression, local constraints, the intermediate states they need), effects fluent by
fluent, registries.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from macrogen.compose.aux_reads import carry_aux_reads
from macrogen.compose.bindings import Binder
from macrogen.compose.checks import (
    check_cases,
    check_consistent,
    check_frameless,
    check_static,
    check_types,
    head,
)
from macrogen.compose.effects import Effects
from macrogen.compose.flatten import flatten
from macrogen.compose.macro import Composition, Frame
from macrogen.compose.param_domains import param_domains
from macrogen.compose.preconditions import Preconditions
from macrogen.compose.registry import registry
from macrogen.compose.regression import Disequalities, Regression
from macrogen.compose.stages import Stages
from macrogen.compose.state_constraints import state_constraints
from macrogen.compose.states import Changes, StateModel
from macrogen.errors import SpecError
from macrogen.model import ActionSchema, Cmp, Domain, MacroSchema, Step
from macrogen.spec import MacroSpec, parse_spec, read_spec
from macrogen.walk import dedup


def compose_all(domain: Domain, specs: Sequence[MacroSpec]) -> list[Composition]:
    """Compose every macro of a specification (macros may use macros defined in it)."""
    table = {s.name: s for s in specs}
    for s in specs:
        if domain.action(s.name) is not None:
            raise SpecError(f"the macro '{s.name}' has the name of an action", s.location)
    return [compose(domain, s, table) for s in specs]


def compose_specs(
    domain: Domain, spec: str | Path | MacroSpec | Sequence[MacroSpec]
) -> list[Composition]:
    """Compose macros over ``domain``: ``spec`` is a spec file's path, spec text (anything
    with a ``macro`` keyword and a newline or a full stop at its end), one parsed
    :class:`MacroSpec` or several. Returns one :class:`Composition` per macro, in order.
    (``macrogen.compose(domain, spec)`` calls this.)"""
    if isinstance(spec, MacroSpec):
        specs: Sequence[MacroSpec] = [spec]
    elif isinstance(spec, Path):
        specs = read_spec(str(spec))
    elif isinstance(spec, str):
        looks_like_text = "macro " in spec and ("\n" in spec or spec.rstrip().endswith("."))
        specs = parse_spec(spec, "<spec>") if looks_like_text else read_spec(spec)
    else:
        specs = list(spec)
    return compose_all(domain, specs)


def compose(
    domain: Domain, spec: MacroSpec, macros: dict[str, MacroSpec] | None = None
) -> Composition:
    """Compose one macro of ``domain`` as ``spec`` says (``macros``: those it may use)."""
    raw = flatten(domain, spec, macros or {spec.name: spec}, [])
    model = StateModel(domain)
    binder = Binder(raw, model)
    steps = binder.bind_all()
    frame = Frame(spec.name, spec.location, head(spec, steps), steps)
    check_types(spec.name, domain, steps)
    check_cases(spec.name, steps)
    check_frameless(spec, domain, steps)
    carry_aux_reads(domain, frame)
    stages = Stages(frame, model, Changes(model, steps))
    diseq = Disequalities()
    diseq.add(s for b in steps for s in b.schema.static)
    conditions = Preconditions(frame, stages, Regression(frame, stages.changes, diseq), diseq)
    for b in steps:
        conditions.step(b)
    found = conditions.out
    found.constraints.extend(state_constraints(domain, frame, stages, len(steps), spec.location))
    check_consistent(spec, found.pre, found.pre_neg)
    check_static(spec, found.static + found.extra)
    adds, conditional, deletes = Effects(stages, diseq, spec.location).compose(steps)
    conds = [*found.static, *found.extra]
    conds += param_domains(domain, frame, conds, found.pre, found.constraints, spec.location)
    schema = ActionSchema(
        name=spec.name,
        params=frame.params,
        static=tuple(dedup(conds)),
        pre=tuple(found.pre),
        pre_neg=tuple(found.pre_neg),
        add=tuple(adds),
        delete=tuple(deletes),
        conditional=tuple(conditional),
        constraints=tuple(found.constraints),
        location=spec.location,
        registry=tuple(registry(steps, frame, stages, domain)),
    )
    macro = MacroSchema(
        schema=schema,
        steps=tuple(Step(b.action.name, b.args) for b in steps),
        equalities=tuple(c for c in found.extra if isinstance(c, Cmp)),
        notes=tuple(binder.notes),
    )
    return Composition(macro, tuple(frame.rules), tuple(frame.aux.values()), spec.location)
