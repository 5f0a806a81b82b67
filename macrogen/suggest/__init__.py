"""Suggest macros for an encoding: sequences that recur in solved plans, or chains of its
dependency graph, each composed, sized and ranked (``macrogen suggest``, docs/suggest.md).

In: the parsed :class:`~macrogen.model.Domain` and plans to mine (read from plan files, or
found by solving instances), or neither; an instance to estimate ground sizes on. Out: a
:class:`Suggestions` (the suggestions best first, each with its score and why, and the
candidates dropped with their reasons), rendered as a spec file that ``macrogen compose``
reads or as JSON.

From plans, every window of 2..K consecutive steps is a candidate. Its arguments are
canonicalised: each argument value becomes a variable, numbered by first occurrence, and two
arguments share a variable when they hold the same object. Objects are typed (argument types
are inferred from the encoding's rules), so that link 1 and joint 1 are not one object, and
actions whose schema is symmetric in some arguments (``release_links(L1,L2,J,G1,G2)`` is the
same action as ``release_links(L2,L1,J,G2,G1)``) are read in the orientation that shares most
with the rest of the window. So ``changeAngle ; release_links`` of the same two links is one
pattern, whichever link was turned.

From structure alone, candidates are the sequences whose steps are connected by causal links
in the dependency graph, composed with inferred bindings.

Every candidate is composed and emitted as ``macrogen compose`` would (a refused one is
dropped, with the composer's reason); its ground size is the number of parameter tuples that
satisfy its static conditions on an instance (what its choice rule grounds to at a step where
every fluent may hold). The ranking is a documented score (see :func:`suggest`).

The stages, one module each: :mod:`.plans` and :mod:`.instances` (the plans to mine),
:mod:`.arguments` (argument types and symmetries), :mod:`.patterns` (windows and their
argument sharing), :mod:`.occurrences` (where a candidate occurs), :mod:`.structure` (chains
and causal links), :mod:`.composing` (through the composer and emitter), :mod:`.ground`
(ground sizes, with clingo), :mod:`.ranking` (scores and order), :mod:`.explain` (a
suggestion and its reasons), :mod:`.rendering` (the spec file and JSON) and
:mod:`.pipeline` (the runs that chain them).

>>> domain = load_domain("encodings/base/saes.lp")                          # doctest: +SKIP
>>> plans, _ = read_plans(["plans/"], domain)                               # doctest: +SKIP
>>> result = suggest(domain, plans, ground_on="instance.lp")                # doctest: +SKIP
>>> print(render_spec(result))        # a spec file that macrogen compose reads  # doctest: +SKIP
"""

from macrogen.suggest.arguments import action_symmetries, argument_types
from macrogen.suggest.ground import static_matches
from macrogen.suggest.instances import INSTANCE_SUFFIXES, instance_files, solve_plans
from macrogen.suggest.pipeline import RANKINGS, evaluate, suggest
from macrogen.suggest.plans import PLAN_SUFFIXES, read_plans
from macrogen.suggest.rendering import render_spec, to_json
from macrogen.suggest.results import Dropped, PlanTrace, Suggestion, Suggestions

__all__ = [
    "INSTANCE_SUFFIXES",
    "PLAN_SUFFIXES",
    "RANKINGS",
    "Dropped",
    "PlanTrace",
    "Suggestion",
    "Suggestions",
    "action_symmetries",
    "argument_types",
    "evaluate",
    "instance_files",
    "read_plans",
    "render_spec",
    "solve_plans",
    "static_matches",
    "suggest",
    "to_json",
]
