"""The macro under construction and what composing it gives.

In: nothing but the data model. Out: :class:`Bound` (one step with the macro's terms),
:class:`Frame` (the macro's name, head and steps, and the rules and auxiliaries written for it
so far, in the order they are written) and :class:`Composition` (the public result).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from macrogen.compose.terms import TIME
from macrogen.errors import SourceLocation
from macrogen.model import ActionSchema, Atom, MacroSchema, Rule, Signature, Term, Var


@dataclass(frozen=True)
class Composition:
    """A composed macro and the rules it needs beyond its schema.

    ``macro.schema`` holds the macro as one action (schema-level literals, no time);
    ``rules`` are complete rules (time variable ``T``) for what the schema cannot say: the
    intermediate states, the renamed helpers of local constraints, checks on intermediate
    states; ``aux`` names the predicates those rules define (their time is the last argument).
    """

    macro: MacroSchema
    rules: tuple[Rule, ...] = ()
    aux: tuple[Signature, ...] = ()
    location: SourceLocation | None = None


@dataclass
class Bound:
    """One step: the action's schema with its variables replaced by the macro's terms."""

    index: int  # 1-based
    action: ActionSchema
    args: tuple[Term, ...]
    schema: ActionSchema  # renamed
    location: SourceLocation


@dataclass
class Frame:
    """The macro being composed: its name, head variables and bound steps, and the rules and
    auxiliaries written for it (the emitted text follows their order)."""

    name: str
    location: SourceLocation | None
    params: tuple[str, ...]
    steps: list[Bound]
    rules: list[Rule] = field(default_factory=list)
    aux: dict[str, Signature] = field(default_factory=dict)

    def param_vars(self) -> tuple[Var, ...]:
        return tuple(Var(p) for p in self.params)

    def macro_atom(self) -> Atom:
        """``m(P1,..,Pn,T)``: the macro occurs at ``T``."""
        return Atom(self.name, (*self.param_vars(), TIME))

    def declare(self, name: str, arity: int) -> None:
        """``name/arity`` is an auxiliary of the macro (its time is the last argument)."""
        self.aux[name] = Signature(name, arity)

    def write(self, rule: Rule) -> None:
        self.rules.append(rule)
