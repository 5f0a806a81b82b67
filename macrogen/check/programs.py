"""The programs of one instance's check and the calls that solve them.

Each program is an encoding's core (goal, ``#show`` and initial-state rules left out), the
instance without its fluent facts, a state fixed at time 0 and a few rules of the checker:

- one step (:meth:`Context.one_step`): the encoding at horizon 1, at least one action at step
  0 and none elsewhere, every model projected on the actions and the fluents at time 1;
- the sequences of one length ``n`` (:meth:`Context.sequences`): the base at horizon ``n``,
  exactly one action per step, ``chk__seq(m(P)) :- a1(..,0), ..., an(..,n-1).`` per macro;
- replays (:meth:`Context.run`) and plans (:meth:`Context.plans`) for the plan level and the
  explanations.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import clingo

from macrogen.asp.solving import Deadline
from macrogen.check.inputs import Encoding, Fluent, read_instance
from macrogen.check.macromaps import MacroMap, call
from macrogen.check.proof import Difference, ProofReport
from macrogen.check.report import CheckOptions
from macrogen.check.solver import (
    Key2,
    P,
    Reusable,
    Solver,
    State,
    dedup,
    out_state,
    timed,
    trajectory,
)
from macrogen.model import ActionSchema

__all__ = ["Context", "Setup"]


@dataclass(frozen=True)
class Setup:
    """What every instance's check shares (picklable, for worker processes)."""

    base: Encoding
    macro: Encoding
    fluents: tuple[Fluent, ...]
    maps: tuple[MacroMap, ...]
    schemas: tuple[ActionSchema, ...]
    options: CheckOptions
    proof: ProofReport = field(default_factory=lambda: ProofReport((), error="not run"))
    parallel: bool = False  # the base lets several actions share a step

    @property
    def targets(self) -> list[Difference]:
        """The literals of fluents that the symbolic check finds different, once each."""
        out: list[Difference] = []
        for d in self.proof.differences():
            if d.fluent is None or d.want is None:
                continue
            if all((x.fluent, x.want) != (d.fluent, d.want) for x in out):
                out.append(d)
        return out


def _vs(n: int, prefix: str = "X") -> list[str]:
    return [f"{prefix}{i + 1}" for i in range(n)]


def occ_rules(actions: dict[str, int]) -> str:
    rules = []
    for name, arity in sorted(actions.items()):
        xs = _vs(arity)
        rules.append(f"{P}occ(K,{call(name, xs)}) :- {call(name, [*xs, 'K'])}.")
    rules.append(f"{P}some(K) :- {P}occ(K,_).")
    return "\n".join(rules) + "\n"


def steps_exactly(n: int, sizes: Sequence[int] | None = None) -> str:
    """Exactly one action at each step 0..n-1 (or ``sizes[k]`` at step k), none elsewhere."""
    if n == 0:
        return f":- {P}occ(_,_).\n"
    if sizes is None or all(x == 1 for x in sizes):
        return (
            f"{P}step(0..{n - 1}).\n"
            f":- {P}step(K), #count{{ X : {P}occ(K,X) }} != 1.\n"
            f":- {P}occ(K,_), not {P}step(K).\n"
        )
    facts = " ".join(f"{P}size({k},{x})." for k, x in enumerate(sizes))
    return (
        f"{facts}\n"
        f":- {P}size(K,N), #count{{ X : {P}occ(K,X) }} != N.\n"
        f":- {P}occ(K,_), not {P}size(K,_).\n"
    )


def out_rules(fluents: Sequence[Fluent], n: int) -> str:
    """Show the fluents at time ``n`` as ``chk__out/1`` (``chk__nout/1`` when negated)."""
    rules = []
    for f in fluents:
        xs = _vs(f.arity)
        neg = "-" if f.negated else ""
        head = "nout" if f.negated else "out"
        rules.append(f"{P}{head}({call(f.name, xs)}) :- {neg}{call(f.name, [*xs, str(n)])}.")
    return (
        "\n".join(rules)
        + f"\n#show {P}out/1.\n#project {P}out/1.\n"
        + (f"#show {P}nout/1.\n#project {P}nout/1.\n" if any(f.negated for f in fluents) else "")
    )


def at_rules(fluents: Sequence[Fluent]) -> str:
    """Show the fluents at every time as ``chk__at/2`` (``chk__nat/2`` when negated)."""
    rules = []
    for f in fluents:
        xs = _vs(f.arity)
        neg = "-" if f.negated else ""
        head = "nat" if f.negated else "at"
        rules.append(f"{P}{head}(K,{call(f.name, xs)}) :- {neg}{call(f.name, [*xs, 'K'])}.")
    shows = f"#show {P}at/2.\n#project {P}at/2.\n"
    if any(f.negated for f in fluents):
        shows += f"#show {P}nat/2.\n#project {P}nat/2.\n"
    return "\n".join(rules) + "\n" + shows


def seq_rules(maps: Sequence[MacroMap]) -> str:
    """``chk__seq(m(P)) :- a1(args1,0), ..., an(argsn,n-1).`` for every macro."""
    seq = []
    for m in maps:
        body = ", ".join(
            f"{call(a, [str(t) for t in args] + [str(k)])}" for k, (a, args) in enumerate(m.steps)
        )
        free = set(m.unused)
        head = [ANY if i in free else p for i, p in enumerate(m.params)]
        seq.append(f"{P}seq({call(m.name, head)}) :- {body}.")
    return "\n".join(seq)


ANY = f"{P}any"  # stands for every value of a parameter that no step of its macro uses


class Context:
    """Everything one instance's checks need: both encodings, the macros, the fluents."""

    def __init__(self, setup: Setup, instance: str, deadline: Deadline | None) -> None:
        self.setup = setup
        fluent_keys = {(f.name, f.arity + 1) for f in setup.fluents}
        self.base = setup.base
        self.macro = setup.macro
        self.inst = read_instance(
            instance, fluent_keys, self.base.horizon, self.base.convention, self.base.tm
        )
        self.fluents = setup.fluents
        self.maps = setup.maps
        self.stats: dict[str, float] = {}
        self.solver = Solver(deadline, self.stats)
        self.kept = [
            a for a in self.base.actions if self.macro.actions.get(a) == self.base.actions[a]
        ]
        self.by_length: dict[int, list[MacroMap]] = {}
        for m in self.maps:
            self.by_length.setdefault(len(m.steps), []).append(m)
        self._occ = {id(e): occ_rules(e.actions) for e in (self.base, self.macro)}
        self._reusable: dict[str, Reusable] = {}

    def facts(self, state: State, t: int = 0) -> str:
        return "".join(f"{timed(a, t)}.\n" for a in sorted(state))

    def occ(self, enc: Encoding) -> str:
        return self._occ[id(enc)]

    def initial_states(self) -> list[State]:
        b = self.base
        text = b.core + b.initial + self.inst.full + at_rules(self.fluents)
        out = []
        for syms in self.solver.models(text, b.horizon, 0, "initial"):
            states = trajectory(syms, 0)
            out.append(states[0])
        return dedup(out)

    def prepare(self, states: Iterable[State], only: str | None = None) -> None:
        """Let the reusable programs (or just ``only``) know every atom of ``states``."""
        atoms = frozenset().union(*states)
        for name, program in self._programs().items():
            if only is None or name == only:
                program.prepare(atoms)

    def _programs(self) -> dict[str, Reusable]:
        if not self._reusable:
            for name, enc in (("base", self.base), ("macro", self.macro)):
                text = (
                    enc.core
                    + self.inst.static
                    + self.occ(enc)
                    + f":- not {P}some(0).\n:- {P}occ(K,_), K != 0.\n"
                    + f"#show {P}occ/2.\n#project {P}occ/2.\n"
                    + out_rules(self.fluents, 1)
                )
                self._reusable[name] = Reusable(self.solver, text, enc.horizon, 1, "step")
            b = self.base
            for n, maps in sorted(self.by_length.items()):
                text = (
                    b.core
                    + self.inst.static
                    + self.occ(b)
                    + steps_exactly(n)
                    + seq_rules(maps)
                    + f"\n{P}anyseq :- {P}seq(_).\n:- not {P}anyseq.\n"
                    + f"#show {P}seq/1.\n#project {P}seq/1.\n"
                    + out_rules(self.fluents, n)
                )
                self._reusable[f"seq{n}"] = Reusable(self.solver, text, b.horizon, n, "sequence")
        return self._reusable

    def one_step(self, enc: Encoding, state: State) -> tuple[dict[Key2, set[State]], list[Any]]:
        """Successors by one step with at least one action: single actions, and the
        (action set, successor) pairs of steps with several."""
        program = self._programs()["base" if enc is self.base else "macro"]
        single: dict[Key2, set[State]] = {}
        multi: list[Any] = []
        for syms in program.models(state):
            occ = [s.arguments[1] for s in syms if s.name == f"{P}occ"]
            succ = out_state(syms)
            if len(occ) == 1:
                a = occ[0]
                single.setdefault((a.name, tuple(a.arguments)), set()).add(succ)
            else:
                multi.append((tuple(sorted(occ)), succ))
        return single, multi

    def sequences(self, n: int, state: State) -> dict[Key2, set[State]]:
        """Successors of every macro of length n by its simple steps."""
        out: dict[Key2, set[State]] = {}
        for syms in self._programs()[f"seq{n}"].models(state):
            succ = out_state(syms)
            for s in syms:
                if s.name == f"{P}seq":
                    m = s.arguments[0]
                    out.setdefault((m.name, tuple(m.arguments)), set()).add(succ)
        return out

    def run(
        self,
        enc: Encoding,
        steps: Sequence[tuple[str, Sequence[str]]],
        *,
        state: State | None = None,
        goal: bool = False,
        kind: str = "replay",
        limit: int = 1,
    ) -> list[list[State]]:
        """Trajectories (states at 0..n) of the steps ``(action, argument texts)`` executed
        from ``state`` (or the instance's initial state), with no other action; with ``goal``,
        the goal must hold at the end."""
        return self.run_steps(
            enc, [[s] for s in steps], state=state, goal=goal, kind=kind, limit=limit
        )

    def run_steps(
        self,
        enc: Encoding,
        steps: Sequence[Sequence[tuple[str, Sequence[str]]]],
        *,
        state: State | None = None,
        goal: bool = False,
        kind: str = "replay",
        limit: int = 1,
    ) -> list[list[State]]:
        """:meth:`run` with each step a set of actions taken together (a parallel base)."""
        n = len(steps)
        if state is None:
            start = enc.initial + self.inst.full
        else:
            start = self.inst.static + self.facts(state)
        rules = []
        for k, group in enumerate(steps):
            for i, (a, args) in enumerate(group):
                rules.append(f"{P}did({k},{i}) :- {call(a, [*args, str(k)])}.")
                rules.append(f":- not {P}did({k},{i}).")
        text = (
            enc.core
            + (enc.goal + self.inst.goal if goal else "")
            + start
            + self.occ(enc)
            + steps_exactly(n, [len(g) for g in steps])
            + "\n".join(rules)
            + "\n"
            + at_rules(self.fluents)
        )
        return [
            trajectory(syms, n) for syms in self.solver.models(text, enc.horizon, n, kind, limit)
        ]

    def plans(self, enc: Encoding, h: int, limit: int) -> list[list[tuple[int, clingo.Symbol]]]:
        """Up to ``limit`` plans of horizon ``h`` (projected on the actions)."""
        text = (
            enc.core
            + enc.goal
            + self.inst.goal
            + enc.initial
            + self.inst.full
            + self.occ(enc)
            + f"#show {P}occ/2.\n#project {P}occ/2.\n"
        )
        out: list[list[tuple[int, clingo.Symbol]]] = []
        for syms in self.solver.models(text, enc.horizon, h, "plans", limit):
            # an action at the horizon (a choice rule without `T < n`) changes only the
            # state past it: no step of the plan, as the planner reads plans
            steps = sorted(
                (s.arguments[0].number, s.arguments[1])
                for s in syms
                if s.name == f"{P}occ" and s.arguments[0].number < h
            )
            if steps not in out:
                out.append(steps)
        return out
