"""A candidate macro as it goes through the stages of ``macrogen suggest``.

In: the steps of a candidate and its spec (from plans: with the argument sharing seen, a
:class:`~macrogen.suggest.patterns.Pattern`). Out: the :class:`Candidate` record that the
later stages fill in (composition, occurrences, causal links, ground size, score), and
:func:`temp_spec` for the spec of a candidate named with :data:`TEMP`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from macrogen.compose import Composition
from macrogen.spec import MacroSpec, parse_spec

if TYPE_CHECKING:  # patterns makes candidates: a type only here
    from macrogen.suggest.patterns import Pattern

__all__ = ["TEMP", "Candidate", "Link", "temp_spec"]

# Prefix of the names candidates carry while they are composed and sized; the final names are
# given by their steps once they are ranked.
TEMP = "macrogen_suggest__"

Link = tuple[int, int, str]  # (earlier step, later step, what the earlier achieves)


@dataclass
class Candidate:
    actions: tuple[str, ...]
    spec: MacroSpec
    text: str
    pattern: Pattern | None = None
    names: list[str] | None = None
    comp: Composition | None = None
    ground: int | None = None
    links: list[Link] | None = None
    # plan index -> starts of the windows the candidate can replace
    starts: dict[int, set[int]] = field(default_factory=dict)
    occurrences: int = 0
    score: float = 0.0
    gain: int | None = None  # steps saved on top of the suggestions ranked above

    @property
    def arity(self) -> int:
        assert self.comp is not None
        return len(self.comp.macro.schema.params)

    @property
    def saved(self) -> int:
        return self.occurrences * (len(self.actions) - 1)

    @property
    def plans(self) -> int:
        return sum(1 for s in self.starts.values() if s)

    @property
    def shown(self) -> str:
        return self.text.replace(self.spec.name, "m", 1)


def temp_spec(text: str) -> MacroSpec:
    (spec,) = parse_spec(text, "<suggestion>")
    return spec
