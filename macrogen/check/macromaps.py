"""What each macro of the macro encoding stands for: its parameters and its simple steps.

One :class:`MacroMap` per macro, decoded once from the encoding's ``%@macro`` directives
(:func:`macrogen.spec.macro_directives`) or from a spec; :meth:`MacroMap.expand` is the one
way the checker turns a macro's arguments into its simple steps (the sequence programs, the
expansion of macro plans and the explanations all use it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import clingo

from macrogen.asp.solving import term_of
from macrogen.errors import SourceLocation, SpecError
from macrogen.model import Domain, Expansion, Step, Term, Var, term_vars
from macrogen.spec import MacroSpec, read_spec

__all__ = ["MacroMap", "call", "macro_maps"]


def call(name: str, args: Sequence[str]) -> str:
    """``name(a1,..,an)``, or ``name`` without arguments."""
    return f"{name}({','.join(args)})" if args else name


@dataclass(frozen=True)
class MacroMap:
    """A macro of the macro encoding with what it stands for (its
    :class:`~macrogen.model.Expansion`) and where that was said (``source``)."""

    expansion: Expansion
    source: str

    @staticmethod
    def of(
        name: str,
        params: Sequence[str],
        steps: Sequence[tuple[str, Sequence[Term]]],
        source: str,
        location: SourceLocation | None = None,
    ) -> MacroMap:
        walk = tuple(Step(a, tuple(ts)) for a, ts in steps)
        return MacroMap(Expansion(name, tuple(params), walk, location), source)

    @staticmethod
    def of_expansion(m: Expansion) -> MacroMap:
        return MacroMap(m, f"%@macro {m.location}")

    @property
    def name(self) -> str:
        return self.expansion.name

    @property
    def params(self) -> tuple[str, ...]:
        return self.expansion.params

    @property
    def location(self) -> SourceLocation | None:
        return self.expansion.location

    @property
    def steps(self) -> tuple[tuple[str, tuple[Term, ...]], ...]:
        return tuple((s.action, s.args) for s in self.expansion.steps)

    @property
    def unused(self) -> tuple[int, ...]:
        """Positions of the parameters that no step uses: the sequence leaves them free, so
        the macro is compared for all of their values at once (the study's
        ``linkToCentral_Grasp`` tests a joint ``J1`` that its steps never mention)."""
        return self.expansion.unused

    def text(self) -> str:
        head = f"{self.name}({','.join(self.params)})" if self.params else self.name
        body = " ; ".join(call(a, [str(t) for t in args]) for a, args in self.steps)
        return f"{head} = {body}"

    def expand(self, args: Sequence[clingo.Symbol]) -> list[tuple[str, list[str]]]:
        """The simple steps of the macro with arguments ``args``, as clingo texts (an
        existential argument stays a variable): the expansion's map back."""
        back = self.expansion.map_back([term_of(a) for a in args])
        return [(s.action, [str(t) for t in s.args]) for s in back]


def macro_maps(
    base_domain: Domain,
    base_actions: dict[str, int],
    macro_actions: dict[str, int],
    directives: dict[str, Expansion],
    spec: str | None,
    macro_domain: Domain | None = None,
    allow_unused: bool = False,
) -> list[MacroMap]:
    """The macros of the macro encoding and their sequences: from its ``%@macro`` directives,
    overridden by the spec when one is given; a macro without either gets the sequence its
    name says (:mod:`macrogen.check.names`), read from ``macro_domain``. With
    ``allow_unused``, a parameter may occur in no step (an argument the sequence ignores:
    the symbolic check can compare such a macro, the instances cannot)."""
    maps = {name: MacroMap.of_expansion(m) for name, m in directives.items()}
    if spec is not None:
        specs = read_spec(spec)
        table = {s.name: s for s in specs}
        for s in specs:
            if s.name not in macro_actions:
                raise SpecError(
                    f"the macro '{s.name}' of the spec is not an action of the macro encoding "
                    f"({', '.join(sorted(macro_actions)) or 'none'})",
                    s.location,
                )
            maps[s.name] = _from_spec(s, table, base_domain)
    for name in macro_actions:
        if name not in base_actions and name not in maps:
            maps[name] = _by_name(name, base_domain, macro_domain)
    for m in maps.values():
        _validate(m, base_actions, macro_actions, allow_unused)
    for name in maps:
        if name in base_actions:
            raise SpecError(
                f"the macro '{name}' has the name of an action of the base", maps[name].location
            )
    return [maps[n] for n in macro_actions if n in maps]


def _by_name(name: str, base: Domain, macro: Domain | None) -> MacroMap:
    from macrogen.check.names import infer_map

    schema = macro.action(name) if macro is not None else None
    refusal = (
        f"the macro encoding's action '{name}' is not an action of the base and no "
        "%@macro directive or --spec says which sequence it stands for"
    )
    if schema is None:
        raise SpecError(refusal)
    try:
        return infer_map(name, schema, base, schema.location)
    except SpecError as err:
        raise SpecError(f"{refusal}; {err.message}: give it with --spec", schema.location) from None


def _validate(
    m: MacroMap, base_actions: dict[str, int], macro_actions: dict[str, int], allow_unused: bool
) -> None:
    """The macro is an action of the macro encoding with as many arguments as its head, its
    steps are actions of the base with their numbers of arguments, every parameter is used."""
    name = m.name
    if name not in macro_actions:
        raise SpecError(f"the macro '{name}' is not an action of the macro encoding", m.location)
    if macro_actions[name] != len(m.params):
        raise SpecError(
            f"the macro '{name}' has {macro_actions[name]} arguments in the macro encoding "
            f"(time excluded), its sequence gives {len(m.params)}: {m.text()}",
            m.location,
        )
    seen: set[str] = set()
    for action, args in m.steps:
        if action not in base_actions:
            raise SpecError(
                f"the step '{action}' of macro '{name}' is not an action of the base "
                f"encoding ({', '.join(sorted(base_actions))})",
                m.location,
            )
        if base_actions[action] != len(args):
            raise SpecError(
                f"the step {call(action, [str(a) for a in args])} of macro '{name}' has "
                f"{len(args)} arguments, the base's {action} has {base_actions[action]}",
                m.location,
            )
        for a in args:
            seen.update(term_vars(a))
    missing = [p for p in m.params if p not in seen]
    if missing and not allow_unused:
        raise SpecError(
            f"the parameter {missing[0]} of macro '{name}' occurs in none of its steps",
            m.location,
        )


def _from_spec(spec: MacroSpec, table: dict[str, MacroSpec], domain: Domain) -> MacroMap:
    where = f"spec {spec.location}"
    if spec.params is not None and all(s.args is not None for s in spec.steps):
        steps = _flatten(spec, table, {}, [])
        return MacroMap.of(spec.name, spec.params, steps, where, spec.location)
    # bindings left to infer: the spec means what the composer infers from it
    from macrogen.compose import compose

    m = compose(domain, spec, table).macro
    inferred = tuple((st.action, tuple(st.args)) for st in m.steps)
    return MacroMap.of(
        spec.name, tuple(m.schema.params), inferred, f"{where} (bindings inferred)", spec.location
    )


def _flatten(
    spec: MacroSpec, table: dict[str, MacroSpec], sub: dict[str, Term], stack: list[str]
) -> list[tuple[str, tuple[Term, ...]]]:
    """The simple steps of an explicit spec; steps that are macros of the spec expand."""
    if spec.name in stack:
        raise SpecError(f"the macro '{spec.name}' is defined through itself", spec.location)
    out: list[tuple[str, tuple[Term, ...]]] = []
    fresh = [0]

    def subst(t: Term) -> Term:
        if isinstance(t, Var):
            if t.is_wild:
                fresh[0] += 1
                return Var(f"W{len(stack)}_{fresh[0]}_")
            return sub.get(t.name, t)
        return t

    for step in spec.steps:
        args = tuple(subst(a) for a in step.args or ())
        inner = table.get(step.action)
        if inner is not None and step.action != spec.name:
            if inner.params is None or any(s.args is None for s in inner.steps):
                raise SpecError(
                    f"the macro '{step.action}' used in '{spec.name}' must give its bindings",
                    step.location,
                )
            if len(inner.params) != len(args):
                raise SpecError(
                    f"'{step.action}' takes {len(inner.params)} arguments", step.location
                )
            local = dict(zip(inner.params, args, strict=True))
            out.extend(_flatten(inner, table, local, [*stack, spec.name]))
        else:
            out.append((step.action, args))
    return out
