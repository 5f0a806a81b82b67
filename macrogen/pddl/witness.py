"""The values of an exported action's own parameters along a plan, for a PDDL plan file.

An action of the export may have parameters of its own after the encoding's
(:mod:`macrogen.pddl.lifted`): a wildcard in a positive precondition (``pre at_robby(_)`` is
``(at_robby ?v1)``) or a computed argument (``at(Y), X = Y+1`` is ``(at ?v1) (right_pre1 ?x
?v1)``). They occur in the precondition only (an effect's variables are its own ``forall``
variables), so any values that meet the precondition in the state give the same successor:
the encoding's plan does not say them, and any witness makes the PDDL step valid. The
witnesses are found by clingo on the exported task in the internal form
(:mod:`macrogen.pddl.asp`, what ``compose --to asp`` writes) with each step's action and
first arguments fixed and the rest left to choose.
"""

from __future__ import annotations

from collections.abc import Sequence

import clingo

from macrogen.asp.solving import Deadline, Messages, control, ground, solve
from macrogen.errors import PlanError
from macrogen.pddl.asp import domain_asp, problem_asp_text
from macrogen.pddl.export import Export
from macrogen.pddl.reader import read_pddl_text

__all__ = ["complete_steps"]

_P = "macrogen_witness__"
_SECONDS = 60.0


def complete_steps(
    export: Export, steps: Sequence[tuple[str, list[str]]]
) -> list[tuple[str, list[str]]]:
    """``steps`` (PDDL action names, the encoding's arguments as PDDL objects) with the
    values of every action's own parameters added; :class:`PlanError` when the exported task
    has none (the plan replayed on the encoding, so that is a defect of the export)."""
    assert export.problem_text is not None
    source = read_pddl_text(export.domain_text, "<exported domain>")
    internal = {pddl.lower(): mine for mine, pddl in source.names.items()}
    arity = {a.name: len(a.params) for a in source.domain.actions}
    program = domain_asp(source) + problem_asp_text(
        source, export.problem_text, "<exported problem>"
    )
    rules = []
    for k, (name, words) in enumerate(steps):
        mine = internal[name]
        rest = ["_"] * (arity[mine] - len(words))
        rules.append(f"{_P}did({k}) :- {mine}({','.join([*words, *rest, str(k)])}).")
        rules.append(f":- not {_P}did({k}).")
    messages = Messages()
    ctl = control(["--warn=none", "-c", f"timemax={len(steps)}"], messages)
    ctl.add("base", [], program + "\n".join(rules) + "\n")
    deadline = Deadline(_SECONDS)
    ground(ctl, [("base", [])], deadline, messages)
    outcome = solve(ctl, deadline)
    if outcome.status != "sat":
        raise PlanError(
            "the exported task gives no values to the export's own parameters of the plan's "
            f"steps ({outcome.status}): a defect of the export, please report it"
        )
    by_step = _actions(outcome.atoms, set(arity))
    out = []
    for k, (name, words) in enumerate(steps):
        args = by_step[k]
        out.append((name, [*words, *(str(a) for a in args[len(words) :])]))
    return out


def _actions(atoms: Sequence[clingo.Symbol], names: set[str]) -> dict[int, list[clingo.Symbol]]:
    """The arguments of the action at each step of the model."""
    out: dict[int, list[clingo.Symbol]] = {}
    for a in atoms:
        if a.type == clingo.SymbolType.Function and a.name in names and a.arguments:
            *args, t = a.arguments
            if t.type == clingo.SymbolType.Number:
                out[t.number] = args
    return out
