"""Literals, aggregates and conditional literals of a step that read a step auxiliary:
carried exactly or refused.

In: the domain and the macro's frame (its bound steps). Out: the steps' schemas with each such
literal as its step sees it, or a :class:`CompositionError` at the rule that reads it.

A step auxiliary (``shifted(S,Q,T)``, the study's ``affected``) is defined by an action at its
own step: in the sequence step ``k`` sees only the atoms of its own action (one action a
step), read on its own state. The parser unfolds a plain read of it into a rule of the action
that defines it; in another action's rule, and inside an aggregate or a conditional literal,
it keeps the atom, which the macro would read at its own step, where it holds the copies that
the macro keeps (:mod:`macrogen.compose.registry`). So, for a literal of step ``k`` over
auxiliary ``X``:

* step ``k``'s action does not define ``X``: step ``k`` sees no atom of it, and the literal
  is rewritten so: an aggregate element that needs ``X`` goes, ``not X(..)`` is true,
  ``X(..)`` false, and an effect or a constraint that needs it goes (jam's ``#count{ S :
  shifted(S,Q,T) } = 0`` after spin is ``0 = #count{ }``);
* step ``k`` defines ``X``, no other step does and the macro keeps step ``k``'s copy (read on
  step ``k``'s state): the macro's ``X`` is step ``k``'s, the literal stays;
* anything else is refused (it would need step ``k``'s definition put into the literal).
"""

from __future__ import annotations

from contextlib import suppress
from dataclasses import replace

from macrogen.compose.macro import Bound, Frame
from macrogen.compose.registry import copy_dropped, shared
from macrogen.errors import CompositionError, SourceLocation
from macrogen.model import (
    NOT,
    ActionSchema,
    Agg,
    AggElem,
    Atom,
    BodyLit,
    Cmp,
    CondLit,
    Domain,
    Effect,
    Lit,
    LocalConstraint,
    Rule,
    Signature,
)
from macrogen.walk import body_atoms


def carry_aux_reads(domain: Domain, frame: Frame) -> None:
    """Rewrite (or refuse) each step's literals, aggregates and conditional literals over a
    step auxiliary (a registry rule's or a constraint helper's head) so that the macro reads
    them as the step sees them."""
    aux = {
        r.head.signature
        for a in domain.actions
        for r in (*a.registry, *(h for c in a.constraints for h in c.helpers))
        if isinstance(r.head, Atom)
    }
    if aux:
        for b in frame.steps:
            b.schema = _Carrier(domain, frame, b, aux).schema()


class _Carrier:
    """One step's schema with its reads of step auxiliaries carried to the macro's step."""

    def __init__(self, domain: Domain, frame: Frame, b: Bound, aux: set[Signature]) -> None:
        self.domain = domain
        self.frame = frame
        self.b = b
        self.aux = aux

    def schema(self) -> ActionSchema:
        s = self.b.schema
        copies = shared(self.domain, self.b)
        constraints = [self._constraint(c) for c in s.constraints]
        # a constraint that never fires goes, its helpers that other rules read stay copies
        kept = [
            h
            for c, new in zip(s.constraints, constraints, strict=True)
            if new is None
            for h in c.helpers
            if h in copies and h not in s.registry
        ]
        return replace(
            s,
            add=self._effects(s.add),
            conditional=self._effects(s.conditional),
            delete=self._effects(s.delete),
            constraints=tuple(c for c in constraints if c is not None),
            registry=(*s.registry, *kept),
            pre_other=self._choice(s.pre_other),
        )

    def _effects(self, effects: tuple[Effect, ...]) -> tuple[Effect, ...]:
        out = []
        for e in effects:
            with suppress(_Never):  # raised: the effect's rule never fires at this step
                out.append(replace(e, condition=self._lits(e.condition, e.location, "effect rule")))
        return tuple(out)

    def _constraint(self, c: LocalConstraint) -> LocalConstraint | None:
        # a plain literal of the constraint's own helper is renamed to the macro's copy on
        # the step's state (macrogen.compose.constraints): exact as it is
        own = {h.head.signature for h in c.helpers if isinstance(h.head, Atom)}
        try:
            body = self._lits(c.body, c.location, "constraint", own)
        except _Never:
            return None  # the constraint never fires at this step
        return replace(c, body=body)

    def _choice(self, lits: tuple[BodyLit, ...]) -> tuple[BodyLit, ...]:
        where = self.b.action.location
        try:
            return self._lits(lits, where, "choice rule")
        except _Never:
            lit = next(x for x in lits if self._aux_read(x))
            cause = "the step does not define it, so the step could never occur"
            raise self._refusal(lit, self._aux_read(lit)[0], "choice rule", cause, where) from None

    def _aux_read(self, lit: BodyLit) -> list[Signature]:
        """The step auxiliaries ``lit`` reads (a plain literal of a schema has no time)."""
        if isinstance(lit, Lit):
            a = lit.atom
            sig = Signature(a.pred, len(a.args) + 1, a.neg)
            static = Signature(a.pred, len(a.args)) in self.domain.statics
            return [sig] if sig in self.aux and not static else []
        if isinstance(lit, Agg | CondLit):
            return sorted({a.signature for a, _ in body_atoms(lit)} & self.aux)
        return []

    def _lits(
        self,
        lits: tuple[BodyLit, ...],
        where: SourceLocation | None,
        what: str,
        own: frozenset[Signature] | set[Signature] = frozenset(),
    ) -> tuple[BodyLit, ...]:
        out: list[BodyLit] = []
        for lit in lits:
            carried: BodyLit | None = lit
            for sig in self._aux_read(lit):
                if isinstance(lit, Lit) and sig in own:
                    continue
                if carried is not None:
                    carried = self._carry(carried, sig, where, what)
            if carried is not None:
                out.append(carried)
        return tuple(out)

    def _carry(
        self, lit: BodyLit, sig: Signature, where: SourceLocation | None, what: str
    ) -> BodyLit | None:
        """``lit`` as step ``b`` reads ``sig``; None where it is true whatever the state."""
        b = self.b
        if _defines(b, sig):
            for other in self.frame.steps:
                if other.index != b.index and _defines(other, sig):
                    cause = f"step {other.index} ({other.action.name}) defines it too"
                    raise self._refusal(lit, sig, what, cause, where)
            copies = shared(self.domain, b)
            if any(
                r not in copies or copy_dropped(self.domain, r, b, self.frame.steps)
                for r in _defines(b, sig)
            ):
                cause = "the macro leaves out the step's copy (a later step changes what it feeds)"
                raise self._refusal(lit, sig, what, cause, where)
            return lit
        if not self.domain.one_action_per_step:
            cause = "the encoding lets other actions share the step, which may define it"
            raise self._refusal(lit, sig, what, cause, where)
        try:
            return _without(lit, sig)
        except _Shape:
            cause = "the step does not define it, but the literal is of a shape not rewritten"
            raise self._refusal(lit, sig, what, cause, where) from None

    def _refusal(
        self, lit: BodyLit, sig: Signature, what: str, cause: str, where: SourceLocation | None
    ) -> CompositionError:
        kind, a_kind = (
            ("conditional literal", "a conditional literal")
            if isinstance(lit, CondLit)
            else ("aggregate", "an aggregate")
            if isinstance(lit, Agg)
            else ("literal", "a literal")
        )
        b, frame = self.b, self.frame
        return CompositionError(
            f"macro '{frame.name}' ({frame.location}): the {kind} in this {what} of step "
            f"{b.index} ({b.action.name}) reads the auxiliary {sig.name}/{sig.arity} of an "
            f"action step, and {cause}: a macro cannot yet carry {a_kind} over a step "
            "auxiliary (at the macro's step it would read the copies the macro keeps, not the "
            f"atoms step {b.index} sees)",
            where or frame.location,
        )


def _defines(b: Bound, sig: Signature) -> list[Rule]:
    """Step ``b``'s rules for ``sig``: registry rules and helpers of its constraints."""
    rules = (*b.schema.registry, *(h for c in b.schema.constraints for h in c.helpers))
    return [r for r in rules if isinstance(r.head, Atom) and r.head.signature == sig]


def _reads(c: Lit | Cmp, sig: Signature) -> bool:
    return isinstance(c, Lit) and c.atom.signature == sig


def _condition_without(cond: tuple[Lit | Cmp, ...], sig: Signature) -> tuple[Lit | Cmp, ...] | None:
    """A condition where ``sig`` has no atom: None when it needs one (it never holds), else
    the condition less its ``not sig(..)`` (which hold)."""
    if any(_reads(c, sig) and isinstance(c, Lit) and c.sign != NOT for c in cond):
        return None
    return tuple(c for c in cond if not _reads(c, sig))


class _Never(Exception):
    """A literal that never holds at the step: its rule never fires there."""


class _Shape(Exception):
    """A literal this does not rewrite: a set aggregate, ``sig`` as a conditional literal's
    head."""


def _without(lit: BodyLit, sig: Signature) -> BodyLit | None:
    """``lit`` where ``sig`` has no atom; None when that makes it true whatever the state,
    :class:`_Never` when it makes it false."""
    if isinstance(lit, Lit):
        if lit.sign != NOT:
            raise _Never
        return None
    if isinstance(lit, CondLit):
        if lit.lit.atom.signature == sig:
            raise _Shape
        cond = _condition_without(lit.condition, sig)
        # `h : c` with c never holding is true
        return None if cond is None else replace(lit, condition=cond)
    if not isinstance(lit, Agg):
        return lit
    elements: list[AggElem | CondLit] = []
    for e in lit.elements:
        if isinstance(e, CondLit):
            raise _Shape
        cond = _condition_without(e.condition, sig)
        if cond is not None:  # an element whose condition never holds counts nothing
            elements.append(replace(e, condition=cond))
    return replace(lit, elements=tuple(elements))
