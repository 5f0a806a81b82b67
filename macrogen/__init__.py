"""macrogen: macro actions for clingo planning encodings.

Parse an action encoding into schemas, compose action sequences into macros with the
published formulas, emit the macro encoding, check it against its base, plan and benchmark.

>>> import macrogen                                                     # doctest: +SKIP
>>> domain = macrogen.load_domain("encodings/base/saes.lp")             # doctest: +SKIP
>>> macros = macrogen.compose(domain, "encodings/macros/paper.macros")  # doctest: +SKIP
>>> text = macrogen.emit(domain, macros)                                # doctest: +SKIP
>>> result = macrogen.plan("maes.lp", "instance.lp", start_horizon="auto")  # doctest: +SKIP
>>> [str(s) for s in result.steps], result.expanded                     # doctest: +SKIP

The functions of this page shadow the modules of the same names (``macrogen.plan`` is the
function); the modules stay importable as ``from macrogen.plan import ...``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from macrogen._version import __version__
from macrogen.check import check
from macrogen.compose import Composition, compose_all
from macrogen.emit import emit
from macrogen.errors import MacrogenError
from macrogen.model import ActionSchema, Domain, MacroSchema
from macrogen.parse import load_domain
from macrogen.plan import Plan, PlanStep, plan
from macrogen.spec import MacroSpec, parse_spec, read_spec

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


def compose(
    domain: Domain, spec: str | Path | MacroSpec | Sequence[MacroSpec]
) -> list[Composition]:
    """Compose macros over ``domain``: ``spec`` is a spec file's path, spec text (anything
    with a ``macro`` keyword and a newline or a full stop at its end), one parsed
    :class:`MacroSpec` or several. Returns one :class:`Composition` per macro, in order."""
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
