"""The inputs of a check: the instance files, each encoding split by role (core, initial
state, goal: the parser's classification, :mod:`macrogen.parse.phases`), each instance
without the rules that give fluents."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import clingo
import clingo.ast as A

from macrogen.asp import PASSING_KINDS, SourceStatement, parse_program
from macrogen.errors import InputError, SourceLocation
from macrogen.model import Atom, Domain, Expansion, Num
from macrogen.parse.dialects import Convention, apply
from macrogen.parse.phases import domain_parts, program_parts
from macrogen.plan import load_program
from macrogen.timing import TimeModel, atoms_of, key, offset_in

__all__ = ["Encoding", "Fluent", "Instance", "instance_paths", "read_encoding", "read_instance"]


INSTANCE_SUFFIXES = (".lp", ".asp")  # the study writes its instances as .asp


def instance_paths(paths: Sequence[str | os.PathLike[str]]) -> list[str]:
    """The instance files: files as given, directories searched for ``*.lp`` and ``*.asp``
    (sorted)."""
    out: list[str] = []
    for p in paths:
        path = Path(p)
        if path.is_dir():
            found = sorted(
                str(f) for f in path.rglob("*") if f.is_file() and f.suffix in INSTANCE_SUFFIXES
            )
            if not found:
                raise InputError(
                    "no *.lp or *.asp instance files in this directory", SourceLocation(str(p))
                )
            out.extend(found)
        elif path.is_file():
            out.append(str(path))
        else:
            raise InputError("no such instance file", SourceLocation(str(p)))
    if not out:
        raise InputError("no instances given (--instances PATH...)")
    return out


@dataclass(frozen=True)
class Fluent:
    name: str
    arity: int  # without time
    negated: bool = False


@dataclass
class Encoding:
    """An encoding read for checking: its text split by role, its actions, its horizon."""

    files: tuple[str, ...]
    horizon: str
    actions: dict[str, int]  # name -> arity without time
    core: str  # everything but goal, #show and initial-state rules
    initial: str
    goal: str
    macros: dict[str, Expansion]  # its %@macro directives
    # how it is written (instances are read in the same convention) and its time model
    convention: Convention = field(default_factory=Convention)
    tm: TimeModel | None = None


def _head_key(stm: SourceStatement) -> tuple[str, int] | None:
    """Name and arity of the head atom of a rule (raw rules read again with clingo)."""
    if stm.rule is not None:
        head = stm.rule.head
        return key(head) if isinstance(head, Atom) else None
    found: list[tuple[str, int]] = []

    def visit(node: A.AST) -> None:
        if node.ast_type != A.ASTType.Rule or node.head.ast_type != A.ASTType.Literal:
            return
        atom = node.head.atom
        if atom.ast_type != A.ASTType.SymbolicAtom:
            return
        sym = atom.symbol
        if sym.ast_type == A.ASTType.Pool:
            sym = sym.arguments[0]
        if sym.ast_type == A.ASTType.UnaryOperation:
            sym = sym.argument
        if sym.ast_type == A.ASTType.Function:
            found.append((sym.name, len(sym.arguments)))
        elif (
            sym.ast_type == A.ASTType.SymbolicTerm and sym.symbol.type == clingo.SymbolType.Function
        ):
            found.append((sym.symbol.name, len(sym.symbol.arguments)))

    try:
        A.parse_string(stm.text, visit)
    except RuntimeError:
        return None
    return found[0] if found else None


def read_encoding(files: Sequence[str], instance: str, domain: Domain | None) -> Encoding:
    """An encoding for checking: its time model and convention read with ``instance`` (which
    may hold its horizon), its text split by the roles of ``domain`` (its reading by the
    parser), or, for an encoding the parser cannot read (``None``), by the parser's light
    classification from the time model alone (:mod:`macrogen.parse.phases`)."""
    program = load_program(list(files), [instance])
    tm = program.tm
    assert tm.horizon is not None
    actions: dict[str, int] = {}
    for (name, arity), pos in program.actions.items():
        if pos != arity - 1:
            raise InputError(
                f"the time step of the action {name}/{arity} is not its last argument",
                SourceLocation(files[0]),
            )
        actions[name] = arity - 1
    if domain is not None:
        parts = domain_parts(domain)
    else:
        parts = program_parts(program.parsed, tm, set(program.encoding_files))
    return Encoding(
        tuple(files),
        tm.horizon,
        actions,
        parts.core,
        parts.initial,
        parts.goal,
        dict(program.macros),
        program.convention,
        tm,
    )


@dataclass
class Instance:
    path: str
    full: str  # without its goal constraints
    static: str  # without the rules that give fluents (nor the goal)
    bound: int | None
    # constraints on the fluents at the horizon only: a PDDL problem's goal, translated
    goal: str = ""


def read_instance(
    path: str,
    fluents: set[tuple[str, int]],
    horizon: str,
    convention: Convention | None = None,
    tm: TimeModel | None = None,
) -> Instance:
    """An instance in the internal form of the encoding's ``convention`` (its facts with the
    time first moved last, its horizon counted in steps)."""
    parsed = parse_program([path])
    if convention is not None and tm is not None:
        parsed = apply(parsed, convention, tm)
    keep: list[str] = []
    full: list[str] = []
    goal: list[str] = []
    bound = None
    for s in parsed.statements:
        if s.kind in ("program", "dropped") or s.kind in PASSING_KINDS:
            continue
        text = s.internal_text.rstrip()
        if not text:
            continue
        if tm is not None and _is_goal(s, fluents, tm):
            goal.append(text)
            continue
        full.append(text)
        if s.kind == "const" and s.name == horizon and s.value is not None:
            if isinstance(s.value, Num):
                bound = s.value.value
        if s.kind == "rule" and _head_key(s) in fluents:
            continue
        keep.append(text)
    return Instance(
        path, "\n".join(full) + "\n", "\n".join(keep) + "\n", bound, "\n".join(goal) + "\n"
    )


def _is_goal(s: SourceStatement, fluents: set[tuple[str, int]], tm: TimeModel) -> bool:
    """``s`` is a constraint of the instance on fluents at the horizon only (``:- not
    at(b1,roomb,timemax).``): the goal, which the checks of single steps leave out as they
    leave out the encoding's."""
    rule = s.rule
    if s.kind != "rule" or rule is None or rule.head is not None or tm.multishot:
        return False
    refs = []
    for atom, _ in atoms_of(rule):
        if key(atom) not in fluents:
            continue
        pos = tm.positions.get(key(atom), len(atom.args) - 1)
        refs.append(offset_in(atom.args[pos], None, tm))
    return bool(refs) and all(r is not None and r.horizon for r in refs)
