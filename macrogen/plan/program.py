"""An encoding and its instances, read once for planning: as written, and in the internal
form the planner solves (:mod:`macrogen.parse.dialects`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from macrogen.asp import PASSING_KINDS, Parsed, check_safety, parse_program
from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import read_text
from macrogen.model import Atom, Expansion
from macrogen.parse.dialects import Back, Convention, normalize
from macrogen.parse.directives import read_directives
from macrogen.timing import Key, TimeModel, analyse

__all__ = ["Program", "internal_text", "load_program"]


@dataclass
class Program:
    """An encoding and its instance files: ``original`` as written, ``parsed`` in the
    internal form (actions at ``T`` read ``T``, time last, one shot), ``tm`` its time."""

    encoding_files: list[str]
    instance_files: list[str]
    parsed: Parsed
    tm: TimeModel
    actions: dict[Key, int]  # action -> position of its time argument (the last)
    convention: Convention
    original: Parsed
    macros: dict[str, Expansion] = field(default_factory=dict)  # from its %@macro comments

    @property
    def files(self) -> list[str]:
        return self.encoding_files + self.instance_files

    @property
    def max_macro_length(self) -> int:
        return max((len(m.steps) for m in self.macros.values()), default=1)

    @property
    def horizon(self) -> str:
        assert self.tm.horizon is not None
        return self.tm.horizon

    def back(self) -> Back:
        """How internal atoms are written in the encoding's own convention."""
        c = self.convention
        return Back(
            time_args=c.time_args,
            horizon_offset=c.horizon_offset,
            action_shift=c.action_shift,
            shifted=frozenset(c.shifted),
            timed=frozenset(self.tm.positions),
            horizon=self.tm.horizon,
            new_time_first=c.actions_time_first,
        )


def load_program(
    encoding: str | Path | Sequence[str | Path],
    instances: str | Path | Sequence[str | Path],
    dialects: Sequence[str] | None = None,
    constants: Mapping[str, str] | None = None,
) -> Program:
    """The program of the files; ``constants`` are the values set from outside (``--const``),
    which the check of the files' intervals evaluates them with."""
    enc = _paths(encoding)
    inst = _paths(instances)
    for f in inst:
        read_text(f, "instance")  # a missing instance is named as one
    original = parse_program(enc + inst)
    encoding_files = [f for f in original.files if f not in inst]
    # the rules may all be in files the encoding includes (`#include "saes.lp".`)
    if not any(
        s.kind != "program" for s in original.statements if s.location.file in encoding_files
    ):
        raise InputError("the encoding holds no rules", SourceLocation(enc[0]))
    check_safety(original, [f for f in encoding_files if f in original.raw])
    macros: dict[str, Expansion] = {}
    if any(d.kind == "macro" for d in original.directives):
        # the macro language (lark) only for a macro encoding: not a cost of every plan
        from macrogen.spec import macro_directives

        macros = macro_directives(original)
    extra = {(m.name, len(m.params) + 1) for m in macros.values()}
    declared, _ = read_directives(original)  # as the reader reads them (%@static time/1)

    def find(p: Parsed) -> TimeModel:
        return analyse(
            p, extra | declared["action"], fluents=declared["fluent"], statics=declared["static"]
        )

    parsed, convention = normalize(original, dialects, find)
    tm = find(parsed)
    if tm.horizon is None:
        raise InputError(
            "cannot find the horizon: no constant bounds the time steps ('T < timemax', "
            "time(0..n) facts, a goal at the horizon) and no time facts in the instance",
            SourceLocation(enc[0]),
        )
    if not tm.actions:
        raise InputError(
            "no actions: an action is the atom of a choice rule head whose last argument "
            "is the time step, e.g. '{ move(X,T) } :- ..., time(T), T < timemax.'",
            SourceLocation(enc[0]),
        )
    _refuse_choice_inertia(parsed, tm.positions, enc)
    _check_intervals(original, tm.horizon, constants or {})
    actions = {k: tm.positions[k] for k in tm.actions}
    program = Program(encoding_files, inst, parsed, tm, actions, convention, original, macros)
    if convention.pinned and inst:
        _check_pinned(program)
    return program


def _check_intervals(original: Parsed, horizon: str, constants: Mapping[str, str]) -> None:
    """A file whose intervals would make more atoms than clingo can ground in memory is
    refused before anything grounds it. The horizon is the planner's to set (each horizon
    bounds it): counted at 0."""
    from macrogen.asp.intervals import check_files

    values = [f"{k}={v}" for k, v in constants.items() if k != horizon] + [f"{horizon}=0"]
    check_files(original.raw, values)


def _check_pinned(program: Program) -> None:
    """Inertia read from a choice rule (dialect ``inertia``) holds for the keys its pin
    covers: an initial atom of another key, which the choice could drop, is refused."""
    from macrogen.asp.solving import Deadline, Messages, control, ground

    text, _ = internal_text(program.parsed)
    pinned = program.convention.pinned
    extra = [r for p in pinned for r in p.unpinned_rules(0)]
    messages = Messages()
    ctl = control(["-c", f"{program.horizon}=0"], messages)
    ctl.add("base", [], text + "\n".join(extra) + "\n")
    ground(ctl, [("base", [])], Deadline(None), messages)
    found = [a for a in ctl.symbolic_atoms if a.symbol.name == "chk__unpinned"]
    if found:
        p = pinned[0]
        raise InputError(
            f"the initial state has an atom of {p.fluent[0]}/{p.fluent[1]} whose key or value the "
            f"constraint that pins it does not cover ({', '.join(map(str, p.domain))})".replace(
                "CHK_KEY_", "K"
            )
            + ": "
            f"its inertia, the choice rule at {p.location}, could drop it, and macrogen reads "
            "that choice as a frame axiom only where the pin holds",
            SourceLocation(program.instance_files[0]),
        )


def _refuse_choice_inertia(parsed: Parsed, positions: dict[Key, int], enc: list[str]) -> None:
    """Inertia written as a choice rule would be planned as an action of its own: refused,
    as the parser does (a plan of that reading is not a plan of the encoding)."""
    from macrogen.parse.actions import inertia_choice, inertia_error

    derived = {
        (s.rule.head.pred, len(s.rule.head.args))
        for s in parsed.statements
        if s.rule is not None and isinstance(s.rule.head, Atom)
    }
    for s in parsed.statements:
        if s.rule is not None and s.location.file in enc:
            kept = inertia_choice(s.rule, positions)
            # a fluent that rules also derive: an action is never an effect's head
            if kept is not None and (kept.pred, len(kept.args)) in derived:
                raise inertia_error(s.rule, s.text, s.location)


def _paths(p: str | Path | Sequence[str | Path]) -> list[str]:
    if isinstance(p, str | Path):
        return [str(p)]
    return [str(x) for x in p]


def internal_text(parsed: Parsed) -> tuple[str, dict[int, SourceLocation]]:
    """The internal program as one text for clingo, and the source of each of its lines."""
    lines: list[str] = []
    origins: dict[int, SourceLocation] = {}
    for s in parsed.statements:
        if s.kind in ("program", "dropped") or s.kind in PASSING_KINDS:
            continue
        text = s.internal_text.strip()
        if not text:
            continue
        for part in text.split("\n"):
            lines.append(part)
            origins[len(lines)] = s.location
    return "\n".join(lines) + "\n", origins
