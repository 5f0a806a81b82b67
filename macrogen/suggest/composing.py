"""Candidates through the composer and the emitter, as ``macrogen compose`` would take them.

In: the :class:`~macrogen.model.Domain` and candidates with their specs. Out: the candidates
that compose (their ``comp`` set; from structure, their ``text`` with the bindings written
out), have at most ``max_arity`` parameters and can be emitted, together or else each alone;
the others dropped with the composer's or the emitter's reason.
"""

from __future__ import annotations

import re

from macrogen.compose import Composition, compose
from macrogen.emit import emit
from macrogen.errors import MacrogenError
from macrogen.model import Domain, Num, Str, Sym, Term, Var
from macrogen.suggest.candidates import TEMP, Candidate
from macrogen.suggest.results import Dropped

__all__ = ["composed"]


def _message(err: MacrogenError) -> str:
    """The error's message with the candidate's temporary name said as ``m``."""
    return re.sub(rf"'?{TEMP}\d+'?", "'m'", err.message)


def composed(
    domain: Domain,
    candidates: list[Candidate],
    max_arity: int | None,
    dropped: list[Dropped],
) -> list[Candidate]:
    """Compose each candidate and emit them as ``macrogen compose`` would; drop the refused."""
    kept: list[Candidate] = []
    for c in candidates:
        try:
            c.comp = compose(domain, c.spec)
        except MacrogenError as err:
            dropped.append(Dropped(c.actions, c.shown, f"refused by the composer: {_message(err)}"))
            continue
        if c.pattern is None:
            c.text = _explicit(c.comp)
        if max_arity is not None and c.arity > max_arity:
            reason = f"arity {c.arity}, above --max-arity {max_arity}"
            dropped.append(Dropped(c.actions, c.shown, reason))
            continue
        kept.append(c)
    return _emitted(domain, kept, dropped)


def _emitted(domain: Domain, kept: list[Candidate], dropped: list[Dropped]) -> list[Candidate]:
    """``kept`` when they can be emitted together, else those that can be emitted alone."""
    try:
        emit(domain, [c.comp for c in kept if c.comp is not None])
        return kept
    except MacrogenError:
        pass
    alone: list[Candidate] = []
    for c in kept:
        assert c.comp is not None
        try:
            emit(domain, [c.comp])
        except MacrogenError as err:
            dropped.append(Dropped(c.actions, c.shown, f"cannot be emitted: {_message(err)}"))
            continue
        alone.append(c)
    return alone


def _spec_arg(t: Term) -> bool:
    return isinstance(t, Var | Num | Str) or (isinstance(t, Sym) and t.name[:1].islower())


def _explicit(comp: Composition) -> str:
    """The composed macro as a spec with its bindings written out (when the macro language can
    write its arguments), else with the steps alone, whose bindings compose infers again."""
    macro = comp.macro
    if all(_spec_arg(a) for s in macro.steps for a in s.args):
        return macro.spec_text()
    return f"macro {macro.name} = {' ; '.join(s.action for s in macro.steps)}."
