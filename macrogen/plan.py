"""Sequential planning with clingo: the least horizon with a plan, and the plan.

Two modes. ``restart`` is the published procedure: for h = 0, 1, 2, ... solve the one-shot
program with the horizon constant set to h (``-c timemax=h``), from scratch each time.
``incremental`` keeps one clingo ``Control`` and grounds one more step per horizon, with the goal
switched on by the external ``query(h)``; an encoding written in one-shot form is turned into
that form by :mod:`macrogen.incremental`, one already in multi-shot form is used as written.

A plan found at horizon h is optimal when every smaller horizon from the start was refuted,
and the start horizon is 0 or an admissible lower bound (``start_horizon="auto"`` asks the
``lower_bound`` provider the caller passes, a domain plugin's; without one it starts at 0).
``satisficing`` returns the first plan of a growing horizon schedule instead; idle steps are
then dropped from the plan.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import clingo

from macrogen.asp import Parsed, check_safety, parse_program
from macrogen.errors import EncodingSyntaxError, InputError, SourceLocation
from macrogen.fileio import read_text
from macrogen.incremental import QUERY, to_multishot
from macrogen.memory import peak_rss_kib
from macrogen.timing import Key, TimeModel, analyse, offset_in

__all__ = ["MODES", "Plan", "PlanStep", "Program", "clingo_error", "load_program", "plan"]

MODES = ("incremental", "restart")
Value = int | str

LowerBound = Callable[[str, int, Sequence[tuple[str, int]]], int | None]
"""A lower-bound provider: (instance file, the most simple actions a step performs, the
encoding's simple actions as (name, arguments without the step)) -> an admissible bound on
the number of steps, or None (see :func:`macrogen.domains.lower_bound`)."""


@dataclass(frozen=True)
class PlanStep:
    step: int
    action: str
    args: tuple[Value, ...]
    expands_to: tuple[tuple[str, tuple[Value, ...]], ...] | None = None

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"step": self.step, "action": self.action, "args": list(self.args)}
        if self.expands_to is not None:
            out["expands_to"] = [{"action": a, "args": list(args)} for a, args in self.expands_to]
        return out

    def __str__(self) -> str:
        return f"{self.action}({','.join(str(a) for a in self.args)})"


@dataclass(frozen=True)
class Plan:
    """The planner's answer. ``length`` is the number of steps of the plan (the horizon for an
    optimal plan); ``status`` is ``solved``, ``no_plan`` (none up to the bound) or ``timeout``."""

    status: str
    optimal: bool
    length: int | None
    steps: tuple[PlanStep, ...]
    stats: dict[str, Any]
    lower_bound: int | None = None
    horizon: int | None = None

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    @property
    def expanded(self) -> list[tuple[str, tuple[Value, ...]]]:
        """The plan in simple actions: macro steps replaced by their expansion."""
        out: list[tuple[str, tuple[Value, ...]]] = []
        for s in self.steps:
            if s.expands_to is None:
                out.append((s.action, s.args))
            else:
                out.extend(s.expands_to)
        return out

    def to_json(self) -> dict[str, Any]:
        return {
            "status": self.status,
            "optimal": self.optimal,
            "length": self.length,
            "plan": [s.to_json() for s in self.steps],
            "stats": self.stats,
            "lower_bound": self.lower_bound,
            "horizon": self.horizon,
        }

    @property
    def exit_status(self) -> int:
        return {"solved": 0, "no_plan": 1, "timeout": 3}[self.status]


# ---------------------------------------------------------------------------------------------
# the program


@dataclass
class Program:
    """An encoding and its instance files, read and analysed once."""

    encoding_files: list[str]
    instance_files: list[str]
    parsed: Parsed
    tm: TimeModel
    actions: dict[Key, int]  # action -> position of its time argument
    action_offset: dict[Key, int]  # multi-shot: the action of step t stands at t + offset
    macros: dict[str, Any] = field(default_factory=dict)  # name -> macrogen.spec.MacroExpansion

    @property
    def files(self) -> list[str]:
        return self.encoding_files + self.instance_files

    @property
    def max_macro_length(self) -> int:
        return max((len(m.steps) for m in self.macros.values()), default=1)


def load_program(
    encoding: str | Path | Sequence[str | Path], instances: str | Path | Sequence[str | Path]
) -> Program:
    enc = _paths(encoding)
    inst = _paths(instances)
    for f in inst:
        read_text(f, "instance")  # a missing instance is named as one
    parsed = parse_program(enc + inst)
    if not any(s.kind != "program" for s in parsed.statements if s.location.file in enc):
        raise InputError("the encoding holds no rules", SourceLocation(enc[0]))
    check_safety(parsed, enc)
    from macrogen.spec import macro_directives  # the macro language is only needed here

    macros = macro_directives(parsed)
    extra = {(m.name, m.arity + 1) for m in macros.values()}
    tm = analyse(parsed, extra)
    if not tm.multishot and tm.horizon is None:
        raise InputError(
            "cannot find the horizon constant: no 'T < timemax'-like bound, no time(0..C) "
            "facts and no atom at the horizon",
            SourceLocation(enc[0]),
        )
    if not tm.actions:
        raise InputError(
            "no actions found: an action is a choice rule head whose last argument is the "
            "time step",
            SourceLocation(enc[0]),
        )
    actions = {k: tm.positions[k] for k in tm.actions}
    offsets: dict[Key, int] = {}
    if tm.multishot:
        offsets = _multishot_action_offsets(parsed, tm)
    return Program(enc, inst, parsed, tm, actions, offsets, macros)


def _paths(p: str | Path | Sequence[str | Path]) -> list[str]:
    if isinstance(p, str | Path):
        return [str(p)]
    return [str(x) for x in p]


def _multishot_action_offsets(parsed: Parsed, tm: TimeModel) -> dict[Key, int]:
    from macrogen.model import Choice

    out: dict[Key, int] = {}
    for s in parsed.statements:
        if s.rule is None or not isinstance(s.rule.head, Choice):
            continue
        for e in s.rule.head.elements:
            a = e.lit.atom
            k = (a.pred, len(a.args))
            if k in tm.actions:
                ref = offset_in(a.args[tm.positions[k]], tm.step_param, tm)
                if ref is not None and ref.offset is not None:
                    out[k] = ref.offset
    return out


# ---------------------------------------------------------------------------------------------
# solving


class _Clock:
    def __init__(self, timeout: float | None) -> None:
        self.start = time.monotonic()
        self.deadline = None if timeout is None else self.start + timeout
        self.ground_s = 0.0
        self.solve_s = 0.0

    def left(self) -> float | None:
        return None if self.deadline is None else self.deadline - time.monotonic()

    def expired(self) -> bool:
        left = self.left()
        return left is not None and left <= 0


class _Timeout(Exception):
    pass


class _Messages:
    """clingo's messages, so that errors name the file and line as clingo reports them."""

    def __init__(self) -> None:
        self.errors: list[str] = []
        self.undefined: list[str] = []
        self.origins: dict[int, SourceLocation] = {}

    def __call__(self, code: clingo.MessageCode, message: str) -> None:
        if code == clingo.MessageCode.AtomUndefined:
            if "does not occur in any rule head" in message:
                self.undefined.append(message)
        elif code == clingo.MessageCode.RuntimeError or "error:" in message:
            self.errors.append(message)

    def raise_error(self) -> None:
        if not self.errors:
            raise EncodingSyntaxError("clingo failed to ground the program")
        raise clingo_error(self.errors[0], self.origins)


def clingo_error(
    message: str, origins: dict[int, SourceLocation] | None = None
) -> EncodingSyntaxError:
    """One line from a clingo error message: its location, its text and its notes."""
    lines = message.strip().splitlines()
    loc, _, text = lines[0].partition(": error: ")
    notes = [ln.split("note: ", 1)[1] for ln in lines[1:] if "note: " in ln]
    if text.endswith(":") and notes:
        text = text[:-1].removesuffix(" in")
        text = f"{text}: {'; '.join(notes)}"
    elif not text:
        text = lines[0]
    parts = loc.split(":")
    if len(parts) >= 3 and parts[1].isdigit() and parts[2].split("-")[0].isdigit():
        where = SourceLocation(parts[0], int(parts[1]), int(parts[2].split("-")[0]))
        if parts[0] == "<block>" and origins and int(parts[1]) in origins:
            where = origins[int(parts[1])]  # a derived rule: report the rule it came from
        return EncodingSyntaxError(text.strip(), where)
    return EncodingSyntaxError(text.strip())


def _control(options: list[str], messages: _Messages) -> clingo.Control:
    try:
        return clingo.Control(options, logger=messages, message_limit=50)
    except RuntimeError as exc:
        raise InputError(f"clingo rejected the options {' '.join(options)}: {exc}") from None


def _ground(
    ctl: clingo.Control,
    parts: list[tuple[str, list[clingo.Symbol]]],
    clock: _Clock,
    messages: _Messages,
) -> None:
    t0 = time.monotonic()
    try:
        ctl.ground(parts)
    except RuntimeError:
        messages.raise_error()
    clock.ground_s += time.monotonic() - t0


def _solve(ctl: clingo.Control, clock: _Clock, budget: float | None) -> tuple[str, list]:
    """Solve; ``sat`` with the model's atoms, ``unsat``, or ``timeout`` when the budget ends."""
    found: list[list[clingo.Symbol]] = []

    def on_model(m: clingo.Model) -> bool:
        found.append(m.symbols(atoms=True))
        return False  # the first model is all a plan needs

    left = clock.left()
    if budget is not None:
        left = budget if left is None else min(left, budget)
    if left is not None and left <= 0:
        return "timeout", []  # clingo would read a negative wait as "wait for ever"
    t0 = time.monotonic()
    with ctl.solve(on_model=on_model, async_=True) as handle:  # type: ignore[union-attr]
        done = handle.wait(left) if left is not None else handle.wait()
        if not done:
            handle.cancel()
            clock.solve_s += time.monotonic() - t0
            return "timeout", []
        result = handle.get()
    clock.solve_s += time.monotonic() - t0
    if result.satisfiable:
        return "sat", found[-1] if found else []
    if result.unsatisfiable:
        return "unsat", []
    return "timeout", []


def _base_options(threads: int, configuration: str | None) -> list[str]:
    opts: list[str] = []
    if threads > 1:
        opts.append(f"--parallel-mode={threads}")
    if configuration:
        opts.append(f"--configuration={configuration}")
    return opts


class _Incremental:
    """One Control; each horizon grounds one more step and switches the goal on."""

    def __init__(self, program: Program, options: list[str], clock: _Clock) -> None:
        self.program = program
        self.clock = clock
        self.messages = _Messages()
        self.ctl = _control(options, self.messages)
        self.grounded = 0
        self.checked: set[int] = set()  # a program part grounded twice would redefine atoms
        if program.tm.multishot:
            for f in program.files:
                self.ctl.load(f)
        else:
            derived = to_multishot(program.parsed, program.tm, program.encoding_files)
            text, self.messages.origins = derived.text_with_origins()
            self.ctl.add("base", [], text)
            for f in program.instance_files:
                self.ctl.load(f)
        _ground(self.ctl, [("base", [])], clock, self.messages)
        _check_defined(self.messages, program)

    def solve(self, h: int, budget: float | None) -> tuple[str, list]:
        parts: list[tuple[str, list[clingo.Symbol]]] = []
        while self.grounded < h:
            self.grounded += 1
            parts.append(("step", [clingo.Number(self.grounded)]))
        if h not in self.checked:
            self.checked.add(h)
            parts.append(("check", [clingo.Number(h)]))
        _ground(self.ctl, parts, self.clock, self.messages)
        _check_defined(self.messages, self.program)  # the steps read statics too
        if self.clock.expired():
            raise _Timeout  # grounding cannot be interrupted; do not start to solve
        query = clingo.Function(QUERY, [clingo.Number(h)])
        self.ctl.assign_external(query, True)
        outcome = _solve(self.ctl, self.clock, budget)
        if outcome[0] == "timeout":
            # the satisficing mode may come back to this horizon: keep its goal switchable
            self.ctl.assign_external(query, False)
        else:
            self.ctl.release_external(query)  # for good: a released external stays false
        return outcome


class _Restart:
    """A fresh Control per horizon: the study's procedure."""

    def __init__(self, program: Program, options: list[str], clock: _Clock) -> None:
        self.program = program
        self.options = options
        self.clock = clock

    def solve(self, h: int, budget: float | None) -> tuple[str, list]:
        p = self.program
        messages = _Messages()
        if p.tm.multishot:
            ctl = _control(self.options, messages)
            for f in p.files:
                ctl.load(f)
            parts = [("base", [])] + [("step", [clingo.Number(k)]) for k in range(1, h + 1)]
            parts.append(("check", [clingo.Number(h)]))
            _ground(ctl, parts, self.clock, messages)
            ctl.assign_external(clingo.Function(QUERY, [clingo.Number(h)]), True)
        else:
            ctl = _control([*self.options, "-c", f"{p.tm.horizon}={h}"], messages)
            for f in p.files:
                ctl.load(f)
            _ground(ctl, [("base", [])], self.clock, messages)
        _check_defined(messages, p)
        if self.clock.expired():
            raise _Timeout
        return _solve(ctl, self.clock, budget)


def _check_defined(messages: _Messages, program: Program) -> None:
    """A static predicate read by the encoding but defined nowhere means a wrong instance."""
    missing: list[str] = []
    for msg in messages.undefined:
        atom = msg.rsplit(":", 1)[-1].strip()
        name, arity = _signature_of(atom)
        if (name, arity) not in program.tm.positions and f"{name}/{arity}" not in missing:
            missing.append(f"{name}/{arity}")
    messages.undefined.clear()
    if missing:
        where = program.instance_files[0] if program.instance_files else program.files[0]
        raise InputError(
            f"the encoding reads {', '.join(missing)}, defined neither by it nor by the "
            f"instance (an instance of another format? declare '#defined {missing[0]}.' if "
            "it may be empty)",
            SourceLocation(where),
        )


def _signature_of(atom: str) -> tuple[str, int]:
    """Name and arity of an atom as clingo prints it (commas inside terms do not count)."""
    name, paren, rest = atom.lstrip("-").partition("(")
    if not paren:
        return name, 0
    depth, arity = 0, 1
    for ch in rest:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == "," and depth == 0:
            arity += 1
    return name, arity


# ---------------------------------------------------------------------------------------------


def plan(
    encoding: str | Path | Sequence[str | Path],
    instance: str | Path | Sequence[str | Path],
    *,
    mode: str = "incremental",
    timeout: float | None = None,
    max_horizon: int | None = None,
    start_horizon: int | str = 0,
    satisficing: bool = False,
    threads: int = 1,
    configuration: str | None = None,
    constants: dict[str, str] | None = None,
    program: Program | None = None,
    lower_bound: LowerBound | None = None,
) -> Plan:
    """Plan with ``encoding`` (one file or several) on ``instance`` (one or several files).

    ``lower_bound`` gives the bound that ``start_horizon="auto"`` starts from (and that the
    plan reports); without it there is none and "auto" starts at 0."""
    if mode not in MODES:
        raise InputError(f"unknown mode '{mode}' (expected one of {', '.join(MODES)})")
    if threads < 1:
        raise InputError("threads must be at least 1")
    if timeout is not None and timeout <= 0:
        raise InputError(f"the timeout must be positive, not {timeout:g}")
    clock = _Clock(timeout)
    prog = program or load_program(encoding, instance)
    # reported whatever the start, so that a satisficing plan says how far it may be off
    lower = _lower_bound(prog, lower_bound)
    if start_horizon == "auto":
        start = lower or 0
    elif isinstance(start_horizon, int) and start_horizon >= 0:
        start = start_horizon
    else:
        raise InputError(f"start horizon must be a number >= 0 or 'auto', not {start_horizon!r}")
    bound = max_horizon if max_horizon is not None else 256
    if bound < start:
        raise InputError(f"the maximum horizon {bound} is below the start horizon {start}")
    options = _base_options(threads, configuration)
    for name, value in (constants or {}).items():
        if name == prog.tm.horizon:
            raise InputError(
                f"the horizon constant {name} is the planner's own: use --max-horizon or "
                "--start-horizon"
            )
        if not name.isidentifier():
            raise InputError(f"'{name}' is not a constant's name")
        options += ["-c", f"{name}={value}"]
    trace: list[list[Any]] = []
    try:
        engine = (_Incremental if mode == "incremental" else _Restart)(prog, options, clock)
        if satisficing:
            result = _satisficing(engine, start, bound, clock, trace)
        else:
            result = _optimal(engine, start, bound, clock, trace)
    except _Timeout:
        result = ("timeout", None, [])
    status, h, atoms = result
    stats = {
        "peak_rss_kib": peak_rss_kib(),
        "ground_s": round(clock.ground_s, 4),
        "solve_s": round(clock.solve_s, 4),
        "total_s": round(time.monotonic() - clock.start, 4),
        "horizons": len(trace),
        "trace": trace,
        "mode": mode,
        "start_horizon": start,
    }
    if status != "sat":
        return Plan(status, False, None, (), stats, lower, None)
    assert h is not None
    # steps grounded past the horizon (for a longer open horizon) are not part of this plan
    steps = [s for s in _read_plan(prog, atoms) if s.step < h]
    if satisficing:
        steps = _compress(steps)
        length = len({s.step for s in steps})
    else:
        length = h
    optimal = not satisficing and (start == 0 or start_horizon == "auto")
    if satisficing and lower is not None and length == lower:
        optimal = True
    stats["expanded_length"] = sum(1 if s.expands_to is None else len(s.expands_to) for s in steps)
    return Plan("solved", optimal, length, tuple(steps), stats, lower, h)


def _optimal(engine: Any, start: int, bound: int, clock: _Clock, trace: list) -> tuple:
    for h in range(start, bound + 1):
        if clock.expired():
            return ("timeout", None, [])
        t0 = time.monotonic()
        outcome, atoms = engine.solve(h, None)
        trace.append([h, outcome, round(time.monotonic() - t0, 4)])
        if outcome == "sat":
            return ("sat", h, atoms)
        if outcome == "timeout":
            return ("timeout", None, [])
    return ("no_plan", None, [])


def _satisficing(engine: Any, start: int, bound: int, clock: _Clock, trace: list) -> tuple:
    """Rintanen's algorithm B, in rounds: up to ``_OPEN`` horizons of a geometric schedule are
    open at once; in each round the i-th open horizon gets a slice ``gamma**i`` of the first's,
    and the slices grow from round to round. So the horizon just above the refuted ones keeps
    most of the time (as the optimal procedure would), while longer horizons, often easier,
    get a chance early. A timed-out horizon is resumed in the next round (in incremental mode
    its learnt nogoods are kept); a refuted one is dropped and the next of the schedule opens.
    """
    schedule = _geometric(start, bound)
    open_: list[int] = []
    first_slice = _FIRST_SLICE
    while True:
        while len(open_) < _OPEN and (h := next(schedule, None)) is not None:
            open_.append(h)
        if not open_:
            return ("no_plan", None, [])  # every horizon of the schedule refuted
        for i, h in enumerate(list(open_)):
            if clock.expired():
                return ("timeout", None, [])
            t0 = time.monotonic()
            outcome, atoms = engine.solve(h, first_slice * _GAMMA**i)
            trace.append([h, outcome, round(time.monotonic() - t0, 4)])
            if outcome == "sat":
                return ("sat", h, atoms)
            if outcome == "unsat":
                open_.remove(h)
        first_slice *= 1.5


_FIRST_SLICE = 0.5  # seconds, for the first open horizon in the first round
_OPEN = 4  # horizons open at once in the satisficing mode
_GAMMA = 0.5  # the share of each open horizon relative to the one before it


def _geometric(start: int, bound: int) -> Iterator[int]:
    """start, then each horizon a quarter longer (at least one more), ending with the bound."""
    h = start
    while h < bound:
        yield h
        h = min(bound, max(h + 1, math.ceil(h * 1.25)))
    yield bound


def _lower_bound(program: Program, provider: LowerBound | None) -> int | None:
    if provider is None:
        return None
    # the bound counts the model's own actions: macros (declared by the emitter's %@macro
    # comments) are left out here and divide it; any other action voids it
    simple = [(name, arity - 1) for name, arity in program.actions if name not in program.macros]
    for f in program.instance_files:
        lb = provider(f, program.max_macro_length, simple)
        if lb is not None:
            return lb
    return None


def _value(sym: clingo.Symbol) -> Value:
    if sym.type == clingo.SymbolType.Number:
        return sym.number
    if sym.type == clingo.SymbolType.String:
        return sym.string
    if sym.type == clingo.SymbolType.Function and not sym.arguments and not sym.negative:
        return sym.name
    return str(sym)


def _read_plan(program: Program, atoms: list[clingo.Symbol]) -> list[PlanStep]:
    steps: list[PlanStep] = []
    for sym in atoms:
        if sym.type != clingo.SymbolType.Function or sym.negative:
            continue
        k = (sym.name, len(sym.arguments))
        pos = program.actions.get(k)
        if pos is None:
            continue
        t = sym.arguments[pos]
        if t.type != clingo.SymbolType.Number:
            continue
        when = t.number
        if program.tm.multishot:
            when = when - program.action_offset.get(k, -1) - 1
        args = tuple(_value(a) for i, a in enumerate(sym.arguments) if i != pos)
        macro = program.macros.get(sym.name)
        expands = macro.expand(args, atoms, when) if macro is not None else None
        steps.append(PlanStep(when, sym.name, args, expands))
    steps.sort(key=lambda s: (s.step, s.action, s.args))
    return steps


def _compress(steps: list[PlanStep]) -> list[PlanStep]:
    """Drop idle steps: renumber the steps that hold actions 0, 1, 2, ..."""
    times = sorted({s.step for s in steps})
    index = {t: i for i, t in enumerate(times)}
    return [PlanStep(index[s.step], s.action, s.args, s.expands_to) for s in steps]
