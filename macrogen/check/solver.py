"""clingo for the check: programs grounded and solved under the check's deadline, programs
grounded once and solved from many states, and the symbols that go in and come out.

A *state* is a set of fluent atoms without their time argument; the programs read it at
time 0 and show what they found under the prefix :data:`P` (``chk__out/1`` for the
successor, ``chk__at/2`` for trajectories, ``chk__occ/2`` for the actions taken).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from typing import Any

import clingo

from macrogen.asp.solving import Deadline, Expired, Messages, control, ground, models
from macrogen.errors import EncodingSyntaxError, InputError
from macrogen.model import Atom, Num, Str, Sym, Var

__all__ = [
    "Key2",
    "P",
    "Reusable",
    "Solver",
    "State",
    "Stop",
    "Timeout",
    "change",
    "dedup",
    "facts_of",
    "ground_atom",
    "out_state",
    "state_key",
    "symbol_of_text",
    "timed",
    "trajectory",
    "value",
]

State = frozenset[clingo.Symbol]  # fluent atoms without their time argument
Key2 = tuple[str, tuple[clingo.Symbol, ...]]  # an action or macro and its arguments

# Names of the rules the checker adds; no encoding is expected to use the prefix.
P = "chk__"


Timeout = Expired  # one deadline, one exception, for every stage (macrogen.asp.solving)


class Stop(Exception):
    """fail_fast: a difference was found."""


class Solver:
    """clingo calls through the one clingo edge, under the check's :class:`Deadline`,
    counted and timed by kind."""

    def __init__(self, deadline: Deadline, stats: dict[str, float]) -> None:
        self.deadline = deadline
        self.stats = stats

    def left(self) -> float | None:
        return self.deadline.left()

    def control(self, text: str, horizon: str, n: int, limit: int = 0) -> clingo.Control:
        """A grounded Control for ``text`` at horizon ``n``."""
        messages = Messages()
        options = ["-c", f"{horizon}={n}", "--project=project", f"--models={limit}"]
        ctl = control(options, messages)
        try:
            ctl.add("base", [], text)
            ground(ctl, [("base", [])], self.deadline, messages)
        except (RuntimeError, EncodingSyntaxError) as err:
            why = err.message if isinstance(err, EncodingSyntaxError) else str(err)
            raise InputError(f"clingo cannot ground a program of the check: {why}") from None
        return ctl

    def solve(self, ctl: clingo.Control) -> list[list[clingo.Symbol]]:
        """The shown atoms of every model, within the deadline."""
        return models(ctl, self.deadline)

    def count(self, kind: str, t0: float) -> None:
        self.stats[f"{kind}_calls"] = self.stats.get(f"{kind}_calls", 0) + 1
        self.stats[f"{kind}_s"] = self.stats.get(f"{kind}_s", 0.0) + time.monotonic() - t0

    def models(
        self, text: str, horizon: str, n: int, kind: str, limit: int = 0
    ) -> list[list[clingo.Symbol]]:
        """The shown atoms of every model (projected on the ``#project`` atoms) of a program
        grounded for this call alone."""
        self.check_time()
        t0 = time.monotonic()
        out = self.solve(self.control(text, horizon, n, limit))
        self.count(kind, t0)
        return out

    def check_time(self) -> None:
        self.deadline.check()


class Reusable:
    """One program solved from many states: the state's atoms at time 0 are externals, so
    that the program is grounded once for all the states whose atoms it knows (and again,
    with more externals, when a state brings atoms it does not know)."""

    def __init__(self, solver: Solver, text: str, horizon: str, n: int, kind: str) -> None:
        self.solver = solver
        self.text = text
        self.horizon = horizon
        self.n = n
        self.kind = kind
        self.universe: frozenset[clingo.Symbol] = frozenset()
        self.ctl: clingo.Control | None = None
        self.assigned: dict[clingo.Symbol, bool] = {}

    def prepare(self, atoms: Iterable[clingo.Symbol]) -> None:
        """Make sure the program knows ``atoms`` (ground again if it does not)."""
        wanted = frozenset(atoms)
        if self.ctl is not None and wanted <= self.universe:
            return
        self.universe = self.universe | wanted
        externals = "".join(f"#external {timed(a, 0)}.\n" for a in sorted(self.universe))
        t0 = time.monotonic()
        self.ctl = self.solver.control(self.text + externals, self.horizon, self.n)
        self.solver.stats["ground_calls"] = self.solver.stats.get("ground_calls", 0) + 1
        self.solver.stats["ground_s"] = self.solver.stats.get("ground_s", 0.0) + (
            time.monotonic() - t0
        )
        self.assigned = {}

    def models(self, state: State) -> list[list[clingo.Symbol]]:
        self.solver.check_time()
        self.prepare(state)
        assert self.ctl is not None
        t0 = time.monotonic()
        for atom in self.universe:
            value = atom in state
            if self.assigned.get(atom) != value:
                self.ctl.assign_external(timed(atom, 0), value)
                self.assigned[atom] = value
        out = self.solver.solve(self.ctl)
        self.solver.count(self.kind, t0)
        return out


# ---------------------------------------------------------------------------------------------
# symbols


def value(sym: clingo.Symbol) -> int | str:
    if sym.type == clingo.SymbolType.Number:
        return int(sym.number)
    if sym.type == clingo.SymbolType.String:
        return str(sym.string)
    return str(sym)


def timed(atom: clingo.Symbol, t: int) -> clingo.Symbol:
    return clingo.Function(atom.name, [*atom.arguments, clingo.Number(t)], atom.positive)


def out_state(syms: Sequence[clingo.Symbol]) -> State:
    out = []
    for s in syms:
        if s.name == f"{P}out":
            out.append(s.arguments[0])
        elif s.name == f"{P}nout":
            a = s.arguments[0]
            out.append(clingo.Function(a.name, a.arguments, False))
    return frozenset(out)


def trajectory(syms: Sequence[clingo.Symbol], n: int) -> list[State]:
    by_time: list[list[clingo.Symbol]] = [[] for _ in range(n + 1)]
    for s in syms:
        if s.name == f"{P}at" or s.name == f"{P}nat":
            k = s.arguments[0].number
            a = s.arguments[1]
            if s.name == f"{P}nat":
                a = clingo.Function(a.name, a.arguments, False)
            if 0 <= k <= n:
                by_time[k].append(a)
    return [frozenset(x) for x in by_time]


def dedup(states: Iterable[State]) -> list[State]:
    return list(dict.fromkeys(states))


def facts_of(state: State) -> tuple[str, ...]:
    return tuple(f"{timed(a, 0)}." for a in sorted(state))


def change(state: State, succ: State) -> dict[str, Any]:
    return {
        "added": [str(a) for a in sorted(succ - state)],
        "removed": [str(a) for a in sorted(state - succ)],
        "state": [str(a) for a in sorted(succ)],
    }


def state_key(s: State) -> list[str]:
    return sorted(str(a) for a in s)


def symbol_of_text(text: str) -> clingo.Symbol | None:
    """The value written as ``text``; ``None`` for a variable (an existential argument)."""
    if not text or text[0].isupper() or text[0] == "_":
        return None
    try:
        return clingo.parse_term(text)
    except RuntimeError:
        return None


def ground_atom(atom: Atom, binding: dict[str, clingo.Symbol]) -> clingo.Symbol | None:
    """``atom`` (a model atom) with its variables bound; ``None`` when one is not."""
    args: list[clingo.Symbol] = []
    for t in atom.args:
        if isinstance(t, Var) and t.name in binding:
            args.append(binding[t.name])
        elif isinstance(t, Num):
            args.append(clingo.Number(t.value))
        elif isinstance(t, Sym):
            args.append(clingo.Function(t.name))
        elif isinstance(t, Str):
            args.append(clingo.String(t.value))
        else:
            return None
    return clingo.Function(atom.pred, args, not atom.neg)
