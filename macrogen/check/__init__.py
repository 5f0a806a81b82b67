"""Check a macro encoding against its base encoding: a proof for all instances where one
exists, and on instances, with clingo.

>>> report = check("saes.lp", "maes.lp", ["inst.lp"], depth=2)   # doctest: +SKIP
>>> report.verdict, report.exit_status                            # doctest: +SKIP
(<Verdict.PROVED: 'PROVED'>, 0)

**In**: the base encoding's files, the macro encoding's files (one-shot form), instance files
(or directories of them), optionally a macro spec saying which sequence each macro stands for
(by default the macro encoding's ``%@macro`` directives, else the sequence a macro's name
says), and how much to explore. **Out**: an :class:`EquivalenceReport`: the symbolic check
of every macro and kept simple action (:class:`~macrogen.check.proof.ProofReport`), per
macro and kept action what was compared on the instances, per instance what was explored
(with its :class:`~macrogen.check.report.Coverage` of the reachable states) and the plan
level, every difference as a :class:`TransitionCounterexample` or a
:class:`PlanCounterexample`, a verdict and an exit status. Bad input raises a
:class:`~macrogen.errors.MacrogenError` before any work.

Three verdicts (:class:`~macrogen.check.report.Verdict`):

- **PROVED** (exit 0): every macro's rule, as the parser reads it, is the composition of its
  sequence over the base's schemas (:mod:`macrogen.check.proof`), every kept simple action
  is the base's, the rest of the program is the base's, and the instances agree;
- **EQUIVALENT ON REACHABLE STATES** (exit 4): not proved, and no difference on the
  reachable states compared: all of them when the walk met every reachable state within its
  budget (``exhaustive``), a sample otherwise; a state that is not reachable may show the
  difference that the symbolic check names;
- **NOT EQUIVALENT** (exit 1): a reachable state or the plan level shows a difference.

A time out before any of these is exit 3; bad input is exit 2.

*Transition equivalence*, per macro. A *state* is the set of fluent atoms at one time (the
base parser's fluents). From every state met (the instances' initial states, the states
along the plans found, a breadth-first walk of ``depth`` steps through the base encoding
capped at ``max_states`` states, optionally ``perturb`` states one atom away from those, and
states targeted at the literals that the symbolic check finds different), the set of
``(arguments, successor)`` pairs of one macro step (macro encoding, horizon 1, the state
fixed as facts at time 0, the goal dropped) must equal the set of the macro's sequence of
simple steps executed in order with the matching arguments (base encoding, horizon n, step
k fixed to its simple action). Equal sets also mean that the macro applies exactly where
its sequence does. The simple actions that the macro encoding keeps are compared with the
base's the same way, and a step of the macro encoding must hold one action where the base's
steps do (a macro that escapes the one-action-per-step constraint is a difference).

*Plan level*, per instance: every optimal plan of the macro encoding (up to ``plans`` of
them), expanded into simple steps, is a plan of the base encoding (solved with those actions
fixed and no others); when the macro encoding keeps every simple action, the base's optimal
plan is a plan of the macro encoding too; both agree on solvability within the bound; the
optimal lengths (macro steps, expanded simple steps, base steps) are reported side by side.

The modules, in the order of the data: :mod:`~macrogen.check.inputs` (instances, encodings
split by role), :mod:`~macrogen.check.macromaps` and :mod:`~macrogen.check.names` (what
each macro stands for), :mod:`~macrogen.check.proof` with :mod:`~macrogen.check.sides`,
:mod:`~macrogen.check.compare`, :mod:`~macrogen.check.match` and
:mod:`~macrogen.check.entail` (the symbolic check), :mod:`~macrogen.check.solver` and
:mod:`~macrogen.check.programs` (clingo under a deadline, the programs of one instance),
:mod:`~macrogen.check.session`, :mod:`~macrogen.check.walk`,
:mod:`~macrogen.check.transitions`, :mod:`~macrogen.check.explain`,
:mod:`~macrogen.check.planlevel` and :mod:`~macrogen.check.instance` (one instance's check),
:mod:`~macrogen.check.report` (the results) and :mod:`~macrogen.check.run` (the entry point).
"""

from macrogen._callable import make_callable
from macrogen.check.inputs import instance_paths
from macrogen.check.macromaps import MacroMap
from macrogen.check.proof import ProofReport, ProofStatus
from macrogen.check.report import (
    CheckOptions,
    Counterexample,
    Coverage,
    EquivalenceReport,
    InstanceResult,
    MacroSummary,
    PlanCounterexample,
    TransitionCounterexample,
    Verdict,
)
from macrogen.check.run import check

__all__ = [
    "CheckOptions",
    "Counterexample",
    "Coverage",
    "EquivalenceReport",
    "InstanceResult",
    "MacroMap",
    "MacroSummary",
    "PlanCounterexample",
    "ProofReport",
    "ProofStatus",
    "TransitionCounterexample",
    "Verdict",
    "check",
    "instance_paths",
]


make_callable(__name__, check)  # macrogen.check(...) is check(...) (macrogen/_callable.py)
