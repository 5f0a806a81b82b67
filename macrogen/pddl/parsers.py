"""The ``pddl`` package's parsers, their grammar built once per process.

In: PDDL text. Out: the ``pddl`` package's Domain or Problem. The package's
``DomainParser()``/``ProblemParser()`` compile its lark grammar at every construction (about
0.3 s, most of a small file's reading), and their transformers keep state from one parse to the
next (the requirements, constants and types seen), so a parser object cannot be reused. Here the
LALR parser is built once per start symbol, without a transformer, and each parse transforms its
tree with a fresh transformer of the package: the same callbacks in the same order (lark applies
an inline transformer bottom-up, left to right, as ``Transformer.transform`` does).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import Any

from lark import Lark
from pddl.parser import GRAMMAR_FILE, PARSERS_DIRECTORY
from pddl.parser.domain import DomainTransformer
from pddl.parser.problem import ProblemTransformer

__all__ = ["domain_parser", "problem_parser"]


@cache
def _lark(start: str) -> Lark:
    return Lark(
        GRAMMAR_FILE.read_text(), parser="lalr", import_paths=[PARSERS_DIRECTORY], start=start
    )


def domain_parser() -> Callable[[str], Any]:
    """A parser of domain texts (each call with a fresh transformer)."""
    return lambda text: DomainTransformer().transform(_lark("domain").parse(text))


def problem_parser() -> Callable[[str], Any]:
    """A parser of problem texts (each call with a fresh transformer)."""
    return lambda text: ProblemTransformer().transform(_lark("problem").parse(text))
