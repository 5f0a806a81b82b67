"""The world a plan is executed in: the seam where a robot driver plugs in, and a simulated one.

In: an instance, and for :class:`SimulatedWorld` the faults to inject and a random stream.
Out: observed states, after each executed action. A real robot's driver implements
:class:`World` (``observe`` returns what perception reports, ``execute`` performs one simple
action of the model, raising :class:`~.states.IllegalAction` when it cannot).

The simulated world applies each action with the simulator and then, at the scheduled actions,
departs from it:

- ``slip``: a link that no gripper holds turns by one angle step, either way, alone (the
  links around it stay where they are);
- ``drop``: a gripper loses the link it holds. The model has no action that frees one gripper
  (``release_links`` lets go of two held links), so a state where one gripper alone holds a
  link is a dead end for every plan; the simulated world therefore opens the other gripper as
  well, as a driver's safety stop would, and both links are free. A drop waits for an action
  after which a gripper holds a link.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal, Protocol

from macrogen.domains.articulated.instance import Instance
from macrogen.domains.articulated.simulator import apply
from macrogen.domains.articulated.states import ExtendedState, SimpleState, State, initial_state

__all__ = ["FAULT_KINDS", "Fault", "FaultEvent", "SimulatedWorld", "World", "schedule"]

FaultKind = Literal["slip", "drop"]
FAULT_KINDS: tuple[FaultKind, ...] = ("slip", "drop")


class World(Protocol):
    """What an executor needs of the world: what it is like now, and doing one action."""

    def observe(self) -> State: ...

    def execute(self, action: str, args: tuple[int, ...]) -> None: ...


@dataclass(frozen=True, order=True)
class Fault:
    """A departure planned for after the ``after``-th executed action (counting from 0);
    ``kind`` None draws one of the kinds that can happen then."""

    after: int
    kind: FaultKind | None = None


@dataclass(frozen=True)
class FaultEvent:
    """A fault that happened: after which action, what, and the state it left."""

    after: int
    kind: FaultKind
    detail: str
    state: State


def schedule(count: int, actions: int, rng: random.Random) -> list[Fault]:
    """``count`` faults at actions drawn uniformly from the first ``actions`` (the plan's
    expected length), of kinds drawn when they happen."""
    return sorted(Fault(rng.randrange(max(1, actions))) for _ in range(count))  # kinds: None


@dataclass
class SimulatedWorld:
    """The simulator standing in for the robot, with faults injected as scheduled."""

    inst: Instance
    faults: Sequence[Fault]
    rng: random.Random
    state: State = field(init=False)
    executed: int = field(default=0, init=False)
    events: list[FaultEvent] = field(default_factory=list, init=False)
    pending: list[Fault] = field(init=False)

    def __post_init__(self) -> None:
        self.state = initial_state(self.inst)
        self.pending = sorted(self.faults, key=lambda f: f.after)

    def observe(self) -> State:
        return self.state

    def execute(self, action: str, args: tuple[int, ...]) -> None:
        self.state = apply(self.inst, self.state, action, args)
        index = self.executed
        self.executed += 1
        for fault in [f for f in self.pending if f.after <= index]:
            kinds = [k for k in FAULT_KINDS if self._possible(k)]
            if fault.kind is not None:
                kinds = [k for k in kinds if k == fault.kind]
            if not kinds:
                continue  # it waits for an action after which it can happen
            self.pending.remove(fault)
            kind = self.rng.choice(kinds)
            detail = self._slip() if kind == "slip" else self._drop()
            self.events.append(FaultEvent(index, kind, detail, self.state))

    def _possible(self, kind: FaultKind) -> bool:
        held = self.state.grasped if isinstance(self.state, ExtendedState) else frozenset()
        if kind == "drop":
            return bool(held)
        return len(held) < self.inst.links

    def _slip(self) -> str:
        state = self.state
        in_hand = state.in_hand if isinstance(state, ExtendedState) else frozenset()
        link = self.rng.choice([L for L in range(1, self.inst.links + 1) if L not in in_hand])
        turn = self.rng.choice((1, -1)) * self.inst.granularity
        old = state.angles[link - 1]
        angles = list(state.angles)
        angles[link - 1] = (old + turn) % 360
        if isinstance(state, SimpleState):
            self.state = SimpleState(tuple(angles))
        else:
            self.state = ExtendedState(
                tuple(angles), state.centre, state.free, state.grasped, state.in_hand
            )
        return f"link {link} slipped from {old} to {angles[link - 1]} degrees"

    def _drop(self) -> str:
        state = self.state
        assert isinstance(state, ExtendedState)
        gripper, link = self.rng.choice(sorted(state.grasped))
        others = [
            f"gripper {g} let go of link {L}" for g, L in sorted(state.grasped) if g != gripper
        ]
        self.state = ExtendedState(
            state.angles,
            state.centre,
            state.free | {g for g, _ in state.grasped},
            frozenset(),
            frozenset(),
        )
        also = f" ({', '.join(others)} too: no action frees one gripper alone)" if others else ""
        return f"gripper {gripper} lost link {link}{also}"
