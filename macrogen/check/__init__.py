"""Check a macro encoding against its base encoding, on instances, with clingo.

>>> report = check("saes.lp", "maes.lp", ["inst.lp"], depth=2)   # doctest: +SKIP
>>> report.status, report.exit_status                             # doctest: +SKIP
('equivalent', 0)

**In**: the base encoding's files, the macro encoding's files (one-shot form), instance files
(or directories of them), optionally a macro spec saying which sequence each macro stands for
(by default the macro encoding's ``%@macro`` directives), and how much to explore.
**Out**: an :class:`EquivalenceReport`: per macro and kept simple action what was compared,
per instance what was explored and the plan level, every difference as a
:class:`TransitionCounterexample` or a :class:`PlanCounterexample`, a status and an exit
status. Bad input raises a :class:`~macrogen.errors.MacrogenError` before any work.

Two checks, both computed by clingo on the encodings themselves (no simulator of the domain):

*Transition equivalence*, per macro. A *state* is the set of fluent atoms at one time (the
base parser's fluents). From every state met (the instances' initial states, the states
along the plans found, a breadth-first walk of ``depth`` steps through the base encoding
capped at ``max_states`` states, and optionally ``perturb`` states one atom away from those),
the set of ``(arguments, successor)`` pairs of one macro step (macro encoding, horizon 1, the
state fixed as facts at time 0, the goal dropped) must equal the set of the macro's sequence
of simple steps executed in order with the matching arguments (base encoding, horizon n,
step k fixed to its simple action). Equal sets also mean that the macro applies exactly
where its sequence does. The simple actions that the macro encoding keeps are compared with
the base's the same way, and a step of the macro encoding must hold one action where the
base's steps do (a macro that escapes the one-action-per-step constraint is a difference).

*Plan level*, per instance: every optimal plan of the macro encoding (up to ``plans`` of
them), expanded into simple steps, is a plan of the base encoding (solved with those actions
fixed and no others); when the macro encoding keeps every simple action, the base's optimal
plan is a plan of the macro encoding too; both agree on solvability within the bound; the
optimal lengths (macro steps, expanded simple steps, base steps) are reported side by side.

The modules, in the order of the data: :mod:`~macrogen.check.inputs` (instances, encodings
split by role), :mod:`~macrogen.check.macromaps` (what each macro stands for),
:mod:`~macrogen.check.solver` and :mod:`~macrogen.check.programs` (clingo under a deadline,
the programs of one instance), :mod:`~macrogen.check.session`, :mod:`~macrogen.check.walk`,
:mod:`~macrogen.check.transitions`, :mod:`~macrogen.check.explain`,
:mod:`~macrogen.check.planlevel` and :mod:`~macrogen.check.instance` (one instance's check),
:mod:`~macrogen.check.report` (the results) and :mod:`~macrogen.check.run` (the entry point).
"""

from macrogen.check.inputs import instance_paths
from macrogen.check.macromaps import MacroMap
from macrogen.check.programs import Context as _Context  # noqa: F401 (tests of the old module)
from macrogen.check.report import (
    CheckOptions,
    Counterexample,
    EquivalenceReport,
    InstanceResult,
    MacroSummary,
    PlanCounterexample,
    TransitionCounterexample,
)
from macrogen.check.run import check
from macrogen.check.run import prepare as _prepare  # noqa: F401 (tests of the old module)

__all__ = [
    "CheckOptions",
    "Counterexample",
    "EquivalenceReport",
    "InstanceResult",
    "MacroMap",
    "MacroSummary",
    "PlanCounterexample",
    "TransitionCounterexample",
    "check",
    "instance_paths",
]
