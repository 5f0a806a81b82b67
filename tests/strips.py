"""Random STRIPS-like domains for the composition tests, and the tests' own interpreter.

The interpreter here is independent of macrogen's composer: it grounds actions over a small
set of objects and applies them one after the other with ASP's reading of effects (a delete
stops a fluent from persisting, an add makes it true, so an atom both added and deleted ends
true). Domains are rendered as clingo encodings in the plain time-indexed style, with the
idioms of deletes chosen at random, so that the parser and the emitter are exercised too.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

from hypothesis import strategies as st

OBJECTS = (1, 2, 3)
FLUENTS = {"p": 1, "q": 2, "r": 1}

Arg = str | int  # a parameter name or an object
GroundAtom = tuple[str, tuple[int, ...]]


@dataclass(frozen=True)
class Act:
    """A lifted action: parameters, `X != Y` pairs, and literals over parameters/objects.

    A delete argument ``"_"`` stands for every object."""

    name: str
    params: tuple[str, ...]
    differ: tuple[tuple[str, str], ...]
    pre: tuple[tuple[str, tuple[Arg, ...]], ...]
    pre_neg: tuple[tuple[str, tuple[Arg, ...]], ...]
    add: tuple[tuple[str, tuple[Arg, ...]], ...]
    delete: tuple[tuple[str, tuple[Arg, ...]], ...]


@dataclass(frozen=True)
class Dom:
    actions: tuple[Act, ...]
    idioms: tuple[str, ...]  # per fluent, in FLUENTS order: how its deletes are written

    def action(self, name: str) -> Act:
        return next(a for a in self.actions if a.name == name)


# ---------------------------------------------------------------------------------------------
# the interpreter


def ground(args: Iterable[Arg], binding: dict[str, int]) -> tuple[int | str, ...]:
    return tuple(binding[a] if isinstance(a, str) and a != "_" else a for a in args)


def applicable(act: Act, binding: dict[str, int], state: frozenset[GroundAtom]) -> bool:
    if any(binding[x] == binding[y] for x, y in act.differ):
        return False
    if any((f, ground(args, binding)) not in state for f, args in act.pre):
        return False
    # a negative precondition with "_" needs no atom of its pattern at all: not on(_,X)
    return not any(
        atom[0] == f and _matches(ground(args, binding), atom[1])
        for f, args in act.pre_neg
        for atom in state
    )


def _matches(pattern: tuple[int | str, ...], values: tuple[int | str, ...]) -> bool:
    return all(p == "_" or p == v for p, v in zip(pattern, values, strict=True))


def apply(act: Act, binding: dict[str, int], state: frozenset[GroundAtom]) -> frozenset[GroundAtom]:
    deleted = set()
    for f, args in act.delete:
        pattern = ground(args, binding)
        for atom in state:
            if atom[0] == f and all(
                p == "_" or p == v for p, v in zip(pattern, atom[1], strict=True)
            ):
                deleted.add(atom)
    added = {(f, ground(args, binding)) for f, args in act.add}
    return frozenset((state - deleted) | added)  # type: ignore[arg-type]


def clashes(
    act: Act, binding: dict[str, int], state: frozenset[GroundAtom], strong: set[str]
) -> bool:
    """clingo's reading of strong negation: an action that derives f and -f for one atom has
    no answer set. Its deletes of a strongly negated fluent are written -f(..) for the atoms
    named, and for the atoms that hold where the delete has a wildcard."""
    added = {(f, ground(args, binding)) for f, args in act.add if f in strong}
    for f, args in act.delete:
        if f not in strong:
            continue
        pattern = ground(args, binding)
        if "_" not in pattern:
            if (f, pattern) in added:
                return True
            continue
        for atom in state:
            if atom[0] == f and atom in added:
                if all(p == "_" or p == v for p, v in zip(pattern, atom[1], strict=True)):
                    return True
    return False


def run_sequence(
    dom: Dom,
    steps: list[tuple[str, tuple[Arg, ...]]],
    binding: dict[str, int],
    state: frozenset[GroundAtom],
) -> frozenset[GroundAtom] | None:
    """The state after the steps (arguments in the macro's variables), or None if one fails."""
    strong = {f for f, i in zip(FLUENTS, dom.idioms, strict=True) if i == "strongneg"}
    for name, args in steps:
        act = dom.action(name)
        local = {
            p: (binding[a] if isinstance(a, str) else a)
            for p, a in zip(act.params, args, strict=True)
        }
        if not applicable(act, local, state) or clashes(act, local, state, strong):
            return None
        state = apply(act, local, state)
    return state


def all_atoms() -> list[GroundAtom]:
    out = []
    for f, n in FLUENTS.items():
        for args in itertools.product(OBJECTS, repeat=n):
            out.append((f, args))
    return out


def bindings(names: Iterable[str]) -> Iterator[dict[str, int]]:
    names = list(names)
    for values in itertools.product(OBJECTS, repeat=len(names)):
        yield dict(zip(names, values, strict=True))


# ---------------------------------------------------------------------------------------------
# strategies

PARAMS = ("X", "Y")


@st.composite
def literal(
    draw: st.DrawFn, params: tuple[str, ...], wild: bool = False, constants: bool = True
) -> tuple[str, tuple[Arg, ...]]:
    f = draw(st.sampled_from(sorted(FLUENTS)))
    choices: list[Arg] = [*params, *(OBJECTS[:2] if constants else ())]
    if wild:
        choices.append("_")
    args = tuple(draw(st.sampled_from(choices)) for _ in range(FLUENTS[f]))
    return f, args


@st.composite
def action(draw: st.DrawFn, name: str, plain: bool = False) -> Act:
    n = draw(st.integers(1, 2))
    params = PARAMS[:n]
    differ = (("X", "Y"),) if n == 2 and draw(st.booleans()) else ()
    # every parameter occurs in a positive precondition, so that the action is safe
    pre: list[tuple[str, tuple[Arg, ...]]] = [("p", (params[0],))]
    if n == 2:
        pre.append(("r", (params[1],)))
    pre += draw(st.lists(literal(params), max_size=1))
    # "_" in a negative precondition: no atom of the pattern (PDDL's reading has none)
    pre_neg = draw(st.lists(literal(params, wild=not plain), max_size=1))
    add = draw(st.lists(literal(params), min_size=1, max_size=2))
    delete = draw(st.lists(literal(params, wild=True, constants=not plain), max_size=2))
    if plain:  # deletes a frame exception can say: no parameter twice
        delete = [
            d
            for d in delete
            if len([a for a in d[1] if a != "_"]) == len({a for a in d[1] if a != "_"})
        ]
    return Act(
        name,
        params,
        differ,
        tuple(_uniq(pre)),
        tuple(_uniq(pre_neg)),
        tuple(_uniq(add)),
        tuple(_uniq(delete)),
    )


def _distinct(items: list[Arg]) -> bool:
    return len(items) == len(set(items))


def _uniq(items: list) -> list:  # type: ignore[type-arg]
    out: list = []  # type: ignore[type-arg]
    for x in items:
        if x not in out:
            out.append(x)
    return out


def may_meet(x: tuple[Arg, ...], y: tuple[Arg, ...]) -> bool:
    return all(
        a == "_" or b == "_" or a == b or isinstance(a, str) or isinstance(b, str)
        for a, b in zip(x, y, strict=True)
    )


@st.composite
def domain(draw: st.DrawFn, plain: bool = False) -> Dom:
    """A random domain; ``plain`` keeps to deletes that frame exceptions state directly (no
    conditions), which the published formulas decide without intermediate states."""
    acts = [draw(action(name, plain)) for name in ("a", "b", "c")]
    kinds = ("frame",) if plain else ("frame", "aux", "strongneg")
    idioms = tuple(draw(st.sampled_from(kinds)) for _ in FLUENTS)
    return Dom(tuple(acts), idioms)


@st.composite
def macro_steps(draw: st.DrawFn, dom: Dom, length: int) -> list[tuple[str, tuple[Arg, ...]]]:
    """A sequence of steps with arguments over a small pool of macro variables (shared
    variables are one value) and objects."""
    pool: list[Arg] = ["A", "B", "C", 1]
    steps = []
    for _ in range(length):
        act = draw(st.sampled_from(dom.actions))
        args = tuple(draw(st.sampled_from(pool)) for _ in act.params)
        steps.append((act.name, args))
    return steps


@st.composite
def state(draw: st.DrawFn) -> frozenset[GroundAtom]:
    atoms = all_atoms()
    chosen = draw(st.lists(st.sampled_from(atoms), max_size=len(atoms), unique=True))
    return frozenset(chosen)


# ---------------------------------------------------------------------------------------------
# rendering as a clingo encoding


def _term(a: Arg) -> str:
    return str(a)


def _atom(f: str, args: Iterable[str], time: str) -> str:
    return f"{f}({','.join([*args, time])})"


def render(dom: Dom) -> str:
    """The domain as a one-shot time-indexed encoding (horizon `timemax`)."""
    lines = ["obj(1..3).", ""]
    for act in dom.actions:
        body = [f"obj({p})" for p in act.params]
        body += [f"{x} != {y}" for x, y in act.differ]
        body += ["time(T)", "T < timemax"]
        body += [_atom(f, map(_term, args), "T") for f, args in act.pre]
        body += ["not " + _atom(f, map(_term, args), "T") for f, args in act.pre_neg]
        head = _atom(act.name, act.params, "T")
        lines.append(f"{{ {head} }} :- {', '.join(body)}.")
        for f, args in act.add:
            lines.append(f"{_atom(f, map(_term, args), 'T+1')} :- {head}.")
    for (f, n), idiom in zip(FLUENTS.items(), dom.idioms, strict=True):
        vs = [f"V{i + 1}" for i in range(n)]
        exceptions: list[str] = []
        via_aux = False
        for act in dom.actions:
            head = _atom(act.name, act.params, "T")
            for g, args in act.delete:
                if g != f:
                    continue
                bound = [a if a != "_" else f"W{i}" for i, a in enumerate(map(_term, args))]
                direct = _direct_pattern(act, args, vs)
                if idiom == "frame" and direct is not None:
                    if f"not {direct}" not in exceptions:
                        exceptions.append(f"not {direct}")
                elif idiom == "strongneg":
                    guard = [_atom(f, bound, "T")] if "_" in args else []
                    lines.append(f"-{_atom(f, bound, 'T+1')} :- {', '.join([head, *guard])}.")
                else:
                    # through an auxiliary (also where a frame exception cannot say it:
                    # a constant or a repeated parameter)
                    via_aux = True
                    guard = [f"obj({b})" for b in bound if b.startswith("W")]
                    lines.append(
                        f"del_{f}({','.join([*bound, 'T'])}) :- {', '.join([head, *guard])}."
                    )
        if via_aux:
            exceptions.append(f"not del_{f}({','.join([*vs, 'T'])})")
        if idiom == "strongneg":
            exceptions.append(f"not -{_atom(f, vs, 'T+1')}")
        frame = f"{_atom(f, vs, 'T+1')} :- {_atom(f, vs, 'T')}, time(T), T < timemax"
        lines.append(frame + "".join(f", {e}" for e in exceptions) + ".")
    lines.append("")
    return "\n".join(lines)


def _direct_pattern(act: Act, args: tuple[Arg, ...], vs: list[str]) -> str | None:
    """``a(V1,_,T)`` for a delete written as a frame exception, None when it cannot be."""
    fill: dict[str, str] = {}
    for a, v in zip(args, vs, strict=True):
        if a == "_":
            continue
        if not isinstance(a, str) or a in fill:
            return None
        fill[a] = v
    return _atom(act.name, [fill.get(p, "_") for p in act.params], "T")
