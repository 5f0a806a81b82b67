"""An instance file as clingo reads it: its statements, grounded, and their places.

In: the text of a file. Out: its ground atoms by signature, and the statement (place) of each.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import clingo
import clingo.ast

from macrogen.asp.solving import Messages, clingo_error, control
from macrogen.domains import Problem
from macrogen.domains.articulated.instance import _Args
from macrogen.domains.articulated.sizes import check_sizes
from macrogen.errors import InputError, SourceLocation

_CONSTANTS = ("granularity", "timemax")
_CONST_ATOM = "__macrogen_const"


@dataclass
class _Program:
    """The statements of an instance file, sorted by what the reader does with them."""

    file: str
    definitions: list[clingo.ast.AST] = field(default_factory=list)
    rules: list[clingo.ast.AST] = field(default_factory=list)
    goals: list[tuple[int, int, SourceLocation]] = field(default_factory=list)
    problems: list[Problem] = field(default_factory=list)

    @classmethod
    def parse(cls, text: str, file: str) -> _Program:
        """Parse the text; a statement that an instance cannot have becomes a problem and is
        left out. A syntax error raises :class:`InputError` (clingo reads no further)."""
        statements: list[clingo.ast.AST] = []
        messages = Messages()
        try:
            clingo.ast.parse_string(text, statements.append, logger=messages)
        except RuntimeError:
            raise _clingo_error(messages, file, "clingo cannot parse the file") from None
        program = cls(file)
        base = True
        for stm in statements:
            kind = stm.ast_type
            if kind == clingo.ast.ASTType.Program:
                base = stm.name == "base"
            elif not base:
                program.problem("an instance has no program parts but base", stm)
            elif kind == clingo.ast.ASTType.Definition:
                program.definitions.append(stm)
            elif kind == clingo.ast.ASTType.Rule:
                program._add_rule(stm)
            elif kind not in (
                clingo.ast.ASTType.ShowSignature,
                clingo.ast.ASTType.ShowTerm,
                clingo.ast.ASTType.Comment,
            ):
                program.problem(f"unexpected statement in an instance: {stm}", stm)
        return program

    def loc(self, node: clingo.ast.AST) -> SourceLocation:
        begin = node.location.begin
        return SourceLocation(self.file, begin.line, begin.column)

    def problem(self, message: str, stm: clingo.ast.AST) -> None:
        self.problems.append(Problem(self.loc(stm), message))

    def _add_rule(self, stm: clingo.ast.AST) -> None:
        if stm.head.ast_type != clingo.ast.ASTType.Literal or stm.head.atom.ast_type not in (
            clingo.ast.ASTType.BooleanConstant,
            clingo.ast.ASTType.SymbolicAtom,
        ):
            self.problem(f"an instance states facts, not {stm}", stm)
        elif stm.head.atom.ast_type == clingo.ast.ASTType.BooleanConstant:
            goal = self._goal_constraint(stm)
            if goal is not None:
                self.goals.append(goal)
        else:
            self.rules.append(stm)

    def _goal_constraint(self, stm: clingo.ast.AST) -> tuple[int, int, SourceLocation] | None:
        """``:- not hasAngle(L,A,T).`` with numbers ``L``, ``A`` (the published goal form)."""
        where = self.loc(stm)
        body = stm.body
        if len(body) == 1 and body[0].ast_type == clingo.ast.ASTType.Literal:
            lit = body[0]
            atom = lit.atom
            if (
                lit.sign == clingo.ast.Sign.Negation
                and atom.ast_type == clingo.ast.ASTType.SymbolicAtom
                and atom.symbol.ast_type == clingo.ast.ASTType.Function
                and atom.symbol.name == "hasAngle"
                and len(atom.symbol.arguments) == 3
            ):
                link, angle, _time = atom.symbol.arguments
                numbers = [_number_term(link), _number_term(angle)]
                if numbers[0] is not None and numbers[1] is not None:
                    return numbers[0], numbers[1], where
        self.problem(
            "the only constraints an instance may have are goals "
            f"':- not hasAngle(L,A,timemax).', not {str(stm).replace('#false :-', ':-')}",
            stm,
        )
        return None

    def ground(self) -> dict[tuple[str, int], list[tuple[clingo.Symbol, bool]]]:
        """Ground the facts and rules; return the atoms by signature, each with ``is_fact``."""
        check_sizes(self.rules, self.definitions, self.loc)
        messages = Messages()
        ctl = control(["--warn=none"], messages)
        try:
            with clingo.ast.ProgramBuilder(ctl) as builder:
                for stm in [*self.definitions, *self.rules]:
                    builder.add(stm)
            ctl.add("base", [], f"{_CONST_ATOM}({','.join(_CONSTANTS)}).")
            ctl.ground([("base", [])])
        except RuntimeError:
            raise _clingo_error(messages, self.file, "clingo cannot ground the file") from None
        atoms: dict[tuple[str, int], list[tuple[clingo.Symbol, bool]]] = {}
        for atom in ctl.symbolic_atoms:
            sym = atom.symbol
            atoms.setdefault((sym.name, len(sym.arguments)), []).append((sym, atom.is_fact))
        return atoms

    def locate(self, symbol: clingo.Symbol) -> SourceLocation:
        """The statement that gives ``symbol``: grounded alone, else the first of its name."""
        same_name = [
            stm
            for stm in self.rules
            if stm.head.atom.symbol.ast_type == clingo.ast.ASTType.Function
            and stm.head.atom.symbol.name == symbol.name
            and len(stm.head.atom.symbol.arguments) == len(symbol.arguments)
        ]
        for stm in same_name:
            ctl = control(["--warn=none"], Messages())
            try:
                with clingo.ast.ProgramBuilder(ctl) as builder:
                    for definition in self.definitions:
                        builder.add(definition)
                    builder.add(stm)
                ctl.ground([("base", [])])
            except RuntimeError:
                continue
            if ctl.symbolic_atoms[symbol] is not None:
                return self.loc(stm)
        if same_name:
            return self.loc(same_name[0])
        return SourceLocation(self.file)

    def definition(self, name: str) -> SourceLocation:
        for stm in self.definitions:
            if stm.name == name:
                return self.loc(stm)
        return SourceLocation(self.file)


def _clingo_error(messages: Messages, file: str, fallback: str) -> InputError:
    """clingo's first error, as the clingo edge reads it, at its line and column in ``file``
    (the text was given to clingo as a string)."""
    if not messages.errors:
        return InputError(fallback, SourceLocation(file))
    err = clingo_error(messages.errors[0])
    where = err.location
    at = SourceLocation(file, where.line, where.column) if where else SourceLocation(file)
    return InputError(err.message, at)


def _call(name: str, args: _Args) -> str:
    return f"{name}({','.join(map(str, args))})"


def _number_term(term: clingo.ast.AST) -> int | None:
    if term.ast_type == clingo.ast.ASTType.SymbolicTerm:
        sym = term.symbol
        if sym.type == clingo.SymbolType.Number:
            return int(sym.number)
    if (
        term.ast_type == clingo.ast.ASTType.UnaryOperation
        and term.operator_type == clingo.ast.UnaryOperator.Minus
    ):
        inner = _number_term(term.argument)
        return None if inner is None else -inner
    return None
