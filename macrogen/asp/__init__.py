"""The clingo edge: clingo's parser into the model (:mod:`.parsing`), and grounding and
solving under a deadline (:mod:`.solving`). Every other module reaches clingo through here."""

from macrogen.asp.parsing import (
    PASSING_KINDS,
    Directive,
    Parsed,
    SourceStatement,
    Unsupported,
    check_safety,
    location_of,
    parse_program,
    parse_sources,
    rule_from_ast,
    term_from_ast,
)

__all__ = [
    "PASSING_KINDS",
    "Directive",
    "Parsed",
    "SourceStatement",
    "Unsupported",
    "check_safety",
    "location_of",
    "parse_program",
    "parse_sources",
    "rule_from_ast",
    "term_from_ast",
]
