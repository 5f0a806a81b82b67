"""macrogen: macro actions for clingo planning encodings.

Parse an action encoding into schemas, compose action sequences into macros with the
published formulas, emit the macro encoding, check it against its base, plan and benchmark.

>>> import macrogen                                                     # doctest: +SKIP
>>> domain = macrogen.load_domain("encodings/base/saes.lp")             # doctest: +SKIP
>>> macros = macrogen.compose(domain, "encodings/macros/paper.macros")  # doctest: +SKIP
>>> text = macrogen.emit(domain, macros)                                # doctest: +SKIP
>>> result = macrogen.plan("maes.lp", "instance.lp", start_horizon="auto")  # doctest: +SKIP
>>> [str(s) for s in result.steps], result.expanded                     # doctest: +SKIP

The names of this page are imported on first use (PEP 562), so that ``import macrogen`` and
``macrogen plan`` load only what they use: planning does not load the checker, the composer
or the macro language's grammar. ``macrogen.check``, ``compose``, ``emit`` and ``plan`` are
the modules themselves, callable as their functions (``macrogen.plan(...)`` plans, and
``import macrogen.plan.search`` or ``macrogen.plan.load_program`` work whatever was imported
first): the facade shadows no module (:mod:`macrogen._callable`).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from macrogen._version import __version__
from macrogen.errors import MacrogenError

if TYPE_CHECKING:  # what the names are, for type checkers; imported on first use otherwise
    from macrogen import check as check
    from macrogen import compose as compose
    from macrogen import emit as emit
    from macrogen import plan as plan
    from macrogen.compose import Composition as Composition
    from macrogen.model import ActionSchema as ActionSchema
    from macrogen.model import Domain as Domain
    from macrogen.model import MacroSchema as MacroSchema
    from macrogen.parse import load_domain as load_domain
    from macrogen.plan import Plan as Plan
    from macrogen.plan import PlanStep as PlanStep
    from macrogen.spec import MacroSpec as MacroSpec
    from macrogen.spec import parse_spec as parse_spec
    from macrogen.spec import read_spec as read_spec

__all__ = [
    "ActionSchema",
    "Composition",
    "Domain",
    "MacroSchema",
    "MacroSpec",
    "MacrogenError",
    "Plan",
    "PlanStep",
    "__version__",
    "check",
    "compose",
    "emit",
    "load_domain",
    "parse_spec",
    "plan",
    "read_spec",
]

# name -> the module that defines it, imported on first use
_LAZY = {
    "ActionSchema": "macrogen.model",
    "Composition": "macrogen.compose",
    "Domain": "macrogen.model",
    "MacroSchema": "macrogen.model",
    "MacroSpec": "macrogen.spec",
    "Plan": "macrogen.plan",
    "PlanStep": "macrogen.plan",
    "load_domain": "macrogen.parse",
    "parse_spec": "macrogen.spec",
    "read_spec": "macrogen.spec",
}
# the modules that are also the facade's functions (callable modules), imported on first use
_PACKAGES = frozenset({"check", "compose", "emit", "plan"})


def __getattr__(name: str) -> Any:
    if name in _PACKAGES:
        value: Any = importlib.import_module(f"{__name__}.{name}")
        globals()[name] = value
        return value
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'macrogen' has no attribute '{name}'")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
