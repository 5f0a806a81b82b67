"""The macro language: specification files and the ``%@macro`` directives of emitted encodings.

>>> [m.name for m in parse_spec("macro m = a ; b(X,_).", "s.macros")]
['m']
"""

from macrogen.spec.transform import (
    MacroSpec,
    SpecStep,
    macro_directives,
    parse_spec,
    read_spec,
)

__all__ = [
    "MacroSpec",
    "SpecStep",
    "macro_directives",
    "parse_spec",
    "read_spec",
]
