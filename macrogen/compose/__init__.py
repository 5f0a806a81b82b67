"""Compose a sequence of actions into one macro action, with the published formulas.

In: a parsed :class:`~macrogen.model.Domain` and macro specs (:mod:`macrogen.spec`). Out: one
:class:`Composition` per macro (:func:`compose_all`, :func:`compose` for one, or
:func:`compose_specs` from a spec file or text; calling the package, ``macrogen.compose(domain,
spec)``, is :func:`compose_specs`): the macro as an action schema and the rules it needs.

For a macro ``ri ; rj`` (folded left for longer sequences)::

    pre(ri,j) = pre(ri) ∪ (pre(rj) \\ add(ri))
    del(ri,j) = (del(ri) \\ add(rj)) ∪ del(rj)
    add(ri,j) = (add(ri) \\ del(rj)) ∪ add(rj)
    pre⁻(ri,j) = pre⁻(ri) ∪ (pre⁻(rj) \\ del(ri))

The sets hold lifted literals, so ``\\`` works modulo the bindings: two literals of one fluent
*meet* exactly when their arguments are equal. Where that is decided by the terms (identical, or
distinct constants), the formula applies as written; where it is not, it becomes a condition
of the macro: a precondition of a later step that an earlier step may delete adds a
disequality (``take ; take`` needs its second pair of grippers to differ from the first), an add
that a later step may delete survives only where the two differ. ASP semantics decide the rest:
a delete only stops a fluent from persisting and an effect makes it true, so an atom that one
step both adds and deletes ends true.

What is not STRIPS is carried over exactly. Conditional effects, deletes with conditions, local
constraints, auxiliaries and preconditions that no formula can decide read the state *at their
step*: on the macro's start state when no earlier step changes what they read, otherwise on
the intermediate state, computed by rules of the macro's own (``m__f_k`` is fluent ``f``
before step ``k`` of macro ``m``). Auxiliaries of local constraints are renamed per macro.

A macro that can never apply (a step needs what an earlier one deletes, or needs absent what
an earlier one adds, under every binding) is refused with the reason.

The modules, in the order they run: :mod:`~macrogen.compose.flatten` (macros used as steps),
:mod:`~macrogen.compose.bindings` (the macro's terms for each step's parameters),
:mod:`~macrogen.compose.checks` (head, types, impossible conditions),
:mod:`~macrogen.compose.preconditions` with :mod:`~macrogen.compose.regression` and
:mod:`~macrogen.compose.constraints`, :mod:`~macrogen.compose.stages` (intermediate states),
:mod:`~macrogen.compose.effects`, :mod:`~macrogen.compose.registry`; the shared pieces are
:mod:`~macrogen.compose.terms`, :mod:`~macrogen.compose.states` and
:mod:`~macrogen.compose.macro`; :mod:`~macrogen.compose.composer` runs them.
"""

from __future__ import annotations

import sys
import types
from collections.abc import Sequence
from pathlib import Path

from macrogen.compose.composer import compose, compose_all, compose_specs
from macrogen.compose.macro import Composition
from macrogen.model import Domain
from macrogen.spec import MacroSpec

__all__ = ["Composition", "compose", "compose_all", "compose_specs"]


class _Package(types.ModuleType):
    """This package, callable: ``macrogen.compose(domain, spec)`` is the package facade's
    function (:func:`compose_specs`), and ``macrogen.compose.compose_all`` its module's, so
    that the facade's name does not shadow the package."""

    def __call__(
        self, domain: Domain, spec: str | Path | MacroSpec | Sequence[MacroSpec]
    ) -> list[Composition]:
        return compose_specs(domain, spec)


sys.modules[__name__].__class__ = _Package
