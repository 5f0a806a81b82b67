"""Parse the macro language (``macro.lark``) into :class:`MacroSpec` values.

Iteration (``step^K``, ``(step ; step)^K``) and groups are expanded here, as the file is
read: a :class:`MacroSpec` holds the plain sequence, so the composer composes an iterated
macro by the same formulas as the sequence written out (each copy of a step written without
arguments has its bindings inferred anew, from the copies before it).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache
from typing import Any

from lark import Lark, Token, Transformer, UnexpectedInput, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedToken, VisitError

from macrogen.errors import SourceLocation, SpecError
from macrogen.fileio import read_text
from macrogen.model import WILD, BinOp, Expansion, Fn, Num, Step, Str, Sym, Term, Var

__all__ = ["MacroSpec", "SpecStep", "macro_directives", "parse_spec", "read_spec"]


@dataclass(frozen=True)
class SpecStep:
    """A step of a macro as written: ``args`` is None when its bindings are to be inferred."""

    action: str
    args: tuple[Term, ...] | None
    location: SourceLocation

    def __str__(self) -> str:
        if self.args is None:
            return self.action
        return f"{self.action}({','.join(str(a) for a in self.args)})"


@dataclass(frozen=True)
class MacroSpec:
    name: str
    params: tuple[str, ...] | None  # None: the head is inferred
    steps: tuple[SpecStep, ...]
    location: SourceLocation

    def __str__(self) -> str:
        head = self.name if self.params is None else f"{self.name}({','.join(self.params)})"
        return f"macro {head} = {' ; '.join(str(s) for s in self.steps)}."


@cache
def _parser() -> Lark:
    return Lark.open("macro.lark", rel_to=__file__, parser="lalr", propagate_positions=True)


_WORDS = {
    "NAME": "a name",
    "VARIABLE": "a variable",
    "WILD": "'_'",
    "NUMBER": "a number",
    "STRING": "a string",
    "EQUAL": "'='",
    "SEMICOLON": "';'",
    "DOT": "'.'",
    "COMMA": "','",
    "LPAR": "'('",
    "RPAR": "')'",
    "MACRO": "'macro'",
    "CIRCUMFLEX": "'^'",
    "$END": "end of file",
}


def _expected(names: Iterable[str]) -> str:
    words = sorted({_WORDS.get(n, n) for n in names})
    return " or ".join(words) if words else "something else"


class _ToSpec(Transformer[Token, Any]):
    def __init__(self, filename: str) -> None:
        super().__init__()
        self.filename = filename

    def _loc(self, meta: Any) -> SourceLocation:
        return SourceLocation(self.filename, getattr(meta, "line", 0), getattr(meta, "column", 0))

    def start(self, items: list[MacroSpec]) -> list[MacroSpec]:
        return items

    @v_args(meta=True)
    def macro(self, meta: Any, items: list[Any]) -> MacroSpec:
        name = str(items[0])
        params = items[1] if len(items) == 3 else None
        steps: list[SpecStep] = items[-1]
        if len(steps) > MAX_STEPS:
            raise SpecError(
                f"macro '{name}' has {len(steps)} steps once its iterations are expanded; "
                f"at most {MAX_STEPS} are composed",
                self._loc(meta),
            )
        return MacroSpec(name, params, tuple(steps), self._loc(meta))

    def sequence(self, items: list[list[SpecStep]]) -> list[SpecStep]:
        return [step for item in items for step in item]

    @v_args(meta=True)
    def item(self, meta: Any, items: list[Any]) -> list[SpecStep]:
        unit = items[0]
        steps = [unit] if isinstance(unit, SpecStep) else list(unit)
        times = items[1] if len(items) > 1 else 1
        # bound the copies before making them: `a^100000000` is refused, not built
        if len(steps) * times > MAX_STEPS:
            raise SpecError(
                f"this iteration makes {len(steps) * times} steps; a macro has at most {MAX_STEPS}",
                self._loc(meta),
            )
        return steps * times

    @v_args(meta=True)
    def power(self, meta: Any, items: list[Token]) -> int:
        times = int(items[0])
        if times < 1:
            raise SpecError(
                f"an iteration repeats at least once, not {times} times", self._loc(meta)
            )
        return times

    def params(self, items: list[Token | None]) -> tuple[str, ...]:
        return tuple(str(t) for t in items if t is not None)

    @v_args(meta=True)
    def step(self, meta: Any, items: list[Any]) -> SpecStep:
        args = items[1] if len(items) > 1 else None
        return SpecStep(str(items[0]), args, self._loc(meta))

    def args(self, items: list[Term | None]) -> list[Term]:
        return [t for t in items if t is not None]

    def var(self, items: list[Token]) -> Term:
        return Var(str(items[0]))

    def wild(self, _items: list[Token]) -> Term:
        return WILD

    def number(self, items: list[Token]) -> Term:
        return Num(int(items[0]))

    def constant(self, items: list[Token]) -> Term:
        return Sym(str(items[0]))

    def function(self, items: list[Any]) -> Term:
        return Fn(str(items[0]), tuple(items[1:]))

    def shifted(self, items: list[Token]) -> Term:
        return BinOp(str(items[1]), Var(str(items[0])), Num(int(items[2])))

    def tuple(self, items: list[Any]) -> Term:
        return Fn("", tuple(items))

    def string(self, items: list[Token]) -> Term:
        return Str(str(items[0])[1:-1].encode().decode("unicode_escape"))


MAX_STEPS = 100
"""The most simple steps a macro may have once iterations are expanded (composing is
quadratic in them, and a longer macro would not fit one step of a plan anyway)."""


def parse_spec(text: str, filename: str = "<spec>") -> list[MacroSpec]:
    """Parse a macro specification; errors are :class:`SpecError` with line and column."""
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as err:
        raise _syntax_error(err, filename) from None
    try:
        specs: list[MacroSpec] = _ToSpec(filename).transform(tree)
    except VisitError as err:  # an exception inside a callback arrives wrapped
        raise err.orig_exc from None
    for spec in specs:
        for step in spec.steps:
            if step.args is not None:
                object.__setattr__(step, "args", tuple(step.args))
    seen: dict[str, MacroSpec] = {}
    for spec in specs:
        if spec.name in seen:
            first = seen[spec.name].location.line
            raise SpecError(
                f"macro '{spec.name}' is defined twice (first at line {first})", spec.location
            )
        seen[spec.name] = spec
        if spec.params is not None and len(set(spec.params)) != len(spec.params):
            raise SpecError(f"macro '{spec.name}' names a parameter twice", spec.location)
    return specs


def _syntax_error(err: UnexpectedInput, filename: str) -> SpecError:
    loc = SourceLocation(
        filename, err.line if err.line > 0 else 1, err.column if err.column > 0 else 1
    )
    if isinstance(err, UnexpectedToken):
        got = "end of file" if err.token.type == "$END" else f"'{err.token}'"
        return SpecError(f"syntax error: unexpected {got}, expected {_expected(err.expected)}", loc)
    if isinstance(err, UnexpectedCharacters):
        return SpecError(f"syntax error: unexpected character '{err.char}'", loc)
    if isinstance(err, UnexpectedEOF):
        return SpecError(
            f"syntax error: unexpected end of file, expected {_expected(err.expected)}", loc
        )
    return SpecError("syntax error", loc)


def read_spec(path: str) -> list[MacroSpec]:
    return parse_spec(read_text(path, "macro specification"), str(path))


# ---------------------------------------------------------------------------------------------
# the %@macro directives of emitted encodings: how a macro step expands into simple steps


def macro_directives(parsed: Any) -> dict[str, Expansion]:
    """The ``%@macro`` directives of a parsed program (see :mod:`macrogen.asp`): each the
    serialised :class:`~macrogen.model.Expansion` of a macro of the encoding."""
    out: dict[str, Expansion] = {}
    for d in parsed.directives:
        if d.kind != "macro":
            continue
        try:
            (spec,) = parse_spec("macro " + d.body, d.location.file)
        except SpecError as err:
            raise SpecError(f"in a %@macro directive: {err.message}", d.location) from None
        if spec.params is None or any(s.args is None for s in spec.steps):
            raise SpecError("a %@macro directive gives every binding explicitly", d.location)
        known = set(spec.params)
        for s in spec.steps:
            assert s.args is not None
            for a in s.args:
                if isinstance(a, Var) and (a.is_wild or a.name not in known):
                    raise SpecError(
                        f"%@macro {spec.name}: the argument {a} of {s.action} is not a "
                        "parameter of the macro",
                        d.location,
                    )
        out[spec.name] = Expansion(
            spec.name,
            spec.params,
            tuple(Step(s.action, tuple(s.args or ())) for s in spec.steps),
            d.location,
        )
    return out
