"""The sequence of a hand-written macro, inferred from its name.

A macro named after its steps (``take_changeAngle_release``, ``linkToCentralTake``) is split
into words (at ``_`` and at capitals); consecutive words stand for one action of the base
when they are its words (``changeAngle``) or a run of them (``take`` of
``take_links_to_move``, ``linkToCentral`` of ``move_link_to_central``), and for no other
action. The split with the fewest steps (then the fewest partial matches) is the sequence;
the composer infers the bindings, and the macro's own parameters are matched to the
composition's by where they occur (which predicates, which argument).

>>> infer_sequence("take_changeAngle_release",
...                ["move_link_to_central", "take_links_to_move", "changeAngle", "release_links"])
['take_links_to_move', 'changeAngle', 'release_links']
"""

from __future__ import annotations

import itertools
import re
from collections import Counter
from collections.abc import Sequence

from macrogen.check.macromaps import MacroMap
from macrogen.errors import MacrogenError, SourceLocation, SpecError
from macrogen.model import ActionSchema, Cmp, Domain, Lit, Term, Var, term_vars
from macrogen.spec import MacroSpec, SpecStep

__all__ = ["infer_map", "infer_sequence"]

_WORD = re.compile(r"[A-Z]+(?![a-z])|[A-Z]?[a-z]+|[0-9]+")


def _words(name: str) -> list[str]:
    return [w.lower() for part in name.split("_") for w in _WORD.findall(part)]


def _matches(words: list[str], actions: dict[str, list[str]]) -> list[tuple[str, bool]]:
    """The actions that ``words`` stand for, each with whether the match is exact."""
    exact = [a for a, ws in actions.items() if ws == words]
    if exact:
        return [(a, True) for a in exact]
    n = len(words)
    return [
        (a, False)
        for a, ws in actions.items()
        if any(ws[i : i + n] == words for i in range(len(ws) - n + 1))
    ]


def infer_sequence(name: str, actions: Sequence[str]) -> list[str]:
    """The base actions that the words of ``name`` stand for, in order; a
    :class:`~macrogen.errors.SpecError` that says which words match nothing (or more than
    one action) when there is no such split."""
    table = {a: _words(a) for a in actions}
    words = _words(name)
    n = len(words)
    # best[i]: the best split of words[:i] as (steps, partial matches, actions)
    best: list[tuple[int, int, list[str]] | None] = [None] * (n + 1)
    best[0] = (0, 0, [])
    for i in range(n):
        here = best[i]
        if here is None:
            continue
        for j in range(i + 1, n + 1):
            found = _matches(words[i:j], table)
            if len(found) != 1:
                continue
            action, exact = found[0]
            trial = (here[0] + 1, here[1] + (not exact), [*here[2], action])
            if best[j] is None or trial[:2] < best[j][:2]:  # type: ignore[index]
                best[j] = trial
    final = best[n]
    if final is not None and len(final[2]) >= 2:
        return final[2]
    reached = max(i for i in range(n + 1) if best[i] is not None)
    if reached == n:
        why = "it names one action only"
    else:
        word = words[reached]
        found = _matches([word], table)
        why = (
            f"'{word}' matches no action of the base"
            if not found
            else f"'{word}' matches several actions ({', '.join(a for a, _ in found)})"
        )
    raise SpecError(f"its name does not say its sequence either: {why}")


def _profile(schema: ActionSchema, p: str) -> Counter[tuple[str, str, int]]:
    """Where parameter ``p`` occurs: (field, predicate or operator, argument position)."""
    out: Counter[tuple[str, str, int]] = Counter()
    fields = [
        ("static", schema.static),
        ("pre", [Lit(a) for a in schema.pre]),
        ("pre_neg", [Lit(a) for a in schema.pre_neg]),
        ("add", [Lit(e.atom) for e in schema.add]),
        ("delete", [Lit(e.atom) for e in schema.delete]),
        ("conditional", [Lit(e.atom) for e in schema.conditional]),
    ]
    for field, lits in fields:
        for b in lits:
            if isinstance(b, Lit):
                args: Sequence[Term] = b.atom.args
                where = b.atom.pred
            elif isinstance(b, Cmp):
                args, where = (b.left, b.right), b.op
            else:
                continue
            for i, t in enumerate(args):
                if p in term_vars(t):
                    out[(field, where, i)] += 1
    return out


def _param_map(mine: ActionSchema, theirs: ActionSchema) -> dict[str, str]:
    """The macro's parameters onto the composition's: the bijection whose occurrences agree
    most (ties: the order of the parameters)."""
    prof_m = {p: _profile(mine, p) for p in mine.params}
    prof_t = {q: _profile(theirs, q) for q in theirs.params}

    def score(p: str, q: str) -> int:
        a, b = prof_m[p], prof_t[q]
        return sum((a & b).values()) - sum(((a - b) + (b - a)).values())

    def closest(p: str) -> list[str]:
        scores = {q: score(p, q) for q in theirs.params}
        return sorted(theirs.params, key=lambda q: -scores[q])[:3]

    ranked = {p: closest(p) for p in mine.params}
    best: tuple[int, dict[str, str]] = (-(10**9), {})
    for choice in itertools.islice(itertools.product(*ranked.values()), 5000):
        if len(set(choice)) != len(choice):
            continue
        total = sum(score(p, q) for p, q in zip(mine.params, choice, strict=True))
        if total > best[0]:
            best = (total, dict(zip(mine.params, choice, strict=True)))
    if not best[1]:
        raise SpecError("its parameters cannot be matched with the composition's")
    return best[1]


def infer_map(
    name: str, schema: ActionSchema, base: Domain, location: SourceLocation | None
) -> MacroMap:
    """The macro ``name`` (its rule read as ``schema``) as the composition of the actions its
    name says, its parameters in its own order."""
    from macrogen.compose import compose

    seq = infer_sequence(name, [a.name for a in base.actions])
    where = location or SourceLocation("<check>")
    spec = MacroSpec(name, None, tuple(SpecStep(a, None, where) for a in seq), where)
    try:
        comp = compose(base, spec).macro
    except MacrogenError as err:
        raise SpecError(
            f"its name says {' ; '.join(seq)}, whose composition is refused: {err.message}"
        ) from None
    if len(comp.schema.params) != len(schema.params):
        raise SpecError(
            f"its name says {' ; '.join(seq)}, whose composition has "
            f"{len(comp.schema.params)} parameters, not its {len(schema.params)}"
        )
    onto = {q: Var(p) for p, q in _param_map(schema, comp.schema).items()}
    steps = tuple(
        (st.action, tuple(onto.get(str(a), a) if isinstance(a, Var) else a for a in st.args))
        for st in comp.steps
    )
    source = f"inferred from its name: {' ; '.join(seq)} (bindings inferred)"
    return MacroMap.of(name, tuple(schema.params), steps, source, location)
