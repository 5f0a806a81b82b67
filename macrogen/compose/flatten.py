"""The simple actions of a macro spec, macros used as steps expanded in place.

In: the domain, one macro spec and the table of the specification's macros. Out: the
sequence of (action schema, spec step) pairs, or a :class:`SpecError` at the spec's place
(unknown action, wrong arity, arguments on a macro step, a cycle, no steps).
"""

from __future__ import annotations

import difflib
from dataclasses import replace

from macrogen.errors import SpecError
from macrogen.model import ActionSchema, Domain
from macrogen.spec import MacroSpec, SpecStep

Steps = list[tuple[ActionSchema, SpecStep]]


def flatten(
    domain: Domain, spec: MacroSpec, macros: dict[str, MacroSpec], stack: list[str]
) -> Steps:
    """The simple actions of ``spec``; ``stack`` is the chain of macros being expanded."""
    if spec.name in stack:
        chain = " -> ".join([*stack, spec.name])
        raise SpecError(f"the macro '{spec.name}' is cyclic ({chain})", spec.location)
    out: Steps = []
    for step in spec.steps:
        action = _action(domain, step)
        if action is not None:
            step = replace(step, action=action.name)
            _check_arity(action, step)
            out.append((action, step))
            continue
        inner = macros.get(step.action)
        if inner is None:
            known = [a.name for a in domain.actions] + list(macros)
            close = difflib.get_close_matches(step.action, known, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise SpecError(f"unknown action '{step.action}'{hint}", step.location)
        if step.args is not None:
            raise SpecError(
                f"the macro '{step.action}' is used as a step: write it without arguments",
                step.location,
            )
        out.extend(flatten(domain, inner, macros, [*stack, spec.name]))
    if not out:
        raise SpecError(f"the macro '{spec.name}' has no steps", spec.location)
    return out


def _action(domain: Domain, step: SpecStep) -> ActionSchema | None:
    """The action a step names; in a PDDL domain, whose names are case-insensitive, the one
    action of that name in any case (``changeAngle`` for ``changeangle``), refused when
    several differ only in case."""
    action = domain.action(step.action)
    if action is not None or domain.convention != "pddl":
        return action
    found = [a for a in domain.actions if a.name.lower() == step.action.lower()]
    if len(found) > 1:
        names = ", ".join(sorted(a.name for a in found))
        raise SpecError(
            f"'{step.action}' names several actions of the PDDL domain ({names}), whose names "
            "are case-insensitive: rename one of them",
            step.location,
        )
    return found[0] if found else None


def _check_arity(action: ActionSchema, step: SpecStep) -> None:
    if step.args is not None and len(step.args) != action.arity:
        raise SpecError(
            f"{step.action} takes {action.arity} argument"
            f"{'s' if action.arity != 1 else ''} ({','.join(action.params)}), "
            f"not {len(step.args)}",
            step.location,
        )
