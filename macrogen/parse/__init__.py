"""Read a time-indexed clingo action encoding into action schemas (:class:`~macrogen.model.Domain`).

In: encoding files (clingo text). Out: a :class:`~macrogen.model.Domain` (action schemas,
fluents, statics, auxiliaries, and every statement with its role), or a
:class:`~macrogen.errors.ClassificationError` ``file:line:col: message`` for what the reader
cannot classify.

>>> domain = load_domain(["encodings/base/saes.lp"])        # doctest: +SKIP
>>> [str(a) for a in domain.actions]                          # doctest: +SKIP
['move_link_to_central(L,J,G)', 'take_links_to_move(L1,L2,J,G1,G2)', ...]

Classification is by structure (see docs/encoding-conventions.md):

- an *action* is the atom of a choice rule head whose last argument is the time step
  (:mod:`.actions`);
- a *fluent* is a predicate that persists by a frame rule ``f(X,T+1) :- f(X,T), ...``
  (:mod:`.frames`);
- an *effect* rule derives a fluent at ``T+1`` from one action at ``T`` (:mod:`.effects`);
- a *delete* is an exception of a frame rule (``not a(..)``; ``not aux(..)`` or an aggregate
  over an auxiliary derived from actions; ``not -f(X,T+1)`` with rules for ``-f``)
  (:mod:`.deletes`);
- an *auxiliary* is a time-indexed predicate derived within a step (from actions: registries,
  delete auxiliaries, helpers of constraints; from the state: derived predicates);
- a *static* predicate has no time argument (:mod:`.roles` for the rest).

Comment directives ``%@action name/arity``, ``%@fluent name/arity``, ``%@static name/arity``
settle what structure cannot (:mod:`.directives`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # what the names are; imported on first use otherwise (below)
    from macrogen.parse.domain import load_domain as load_domain
    from macrogen.parse.domain import read_domain as read_domain
    from macrogen.parse.domain import read_domain_text as read_domain_text

__all__ = ["dialect_names", "load_domain", "read_domain", "read_domain_text"]

# The reader is imported on first use (PEP 562): planning needs only the dialects
# (:mod:`.dialects`), not the reader of action schemas.
_READER = frozenset({"load_domain", "read_domain", "read_domain_text"})


def __getattr__(name: str) -> Any:
    if name not in _READER:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from macrogen.parse import domain

    value = getattr(domain, name)
    globals()[name] = value
    return value


def dialect_names(text: str) -> list[str] | None:
    """``--dialect``'s value: ``auto`` (every dialect), ``internal`` (none), or names."""
    from macrogen.errors import InputError
    from macrogen.parse.dialects import DIALECTS

    if text == "auto":
        return None
    if text == "internal":
        return []
    names = [n.strip() for n in text.split(",") if n.strip()]
    for n in names:
        if n not in DIALECTS:
            raise InputError(
                f"unknown dialect {n!r} (--dialect takes auto, internal, or some of "
                f"{', '.join(DIALECTS)})"
            )
    return names
