"""Sequential planning with clingo: the least horizon with a plan, and the plan.

In: an encoding (any dialect :mod:`macrogen.parse.dialects` reads) and instance files. Out:
a :class:`Plan` (solved, no plan up to the bound, or time out), every solved plan replayed on
the encoding as written (:mod:`.replay`): a plan that does not replay is a
:class:`~macrogen.errors.PlanError`, never a result (planning in stages, :mod:`.stages`,
replays its whole plan instead of each stage's).

Two modes (:mod:`.engines`). ``restart`` is the published procedure: for h = 0, 1, 2, ...
solve the one-shot program with the horizon set to h, from scratch each time. ``incremental``
keeps one clingo ``Control`` and grounds one more step per horizon, the goal switched on by
the external ``query(h)``. Both solve macrogen's internal form of the encoding.

A plan found at horizon h is optimal when every smaller horizon from the start was refuted,
and the start horizon is 0 or an admissible lower bound (``start_horizon="auto"`` asks the
``lower_bound`` provider the caller passes, a domain plugin's; without one it starts at 0);
its length counts the steps that hold an action, so an encoding
whose first step is idle by design (``T > 0``) gets the number of its actions.
``satisficing`` returns the first plan of a growing horizon schedule instead (:mod:`.search`),
idle steps dropped. A multi-shot program's ``imax`` bounds the horizon and ``imin`` starts it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from macrogen._callable import make_callable
from macrogen.asp.solving import Deadline, Expired, clingo_error
from macrogen.errors import ClassificationError, InputError
from macrogen.incremental import to_multishot
from macrogen.memory import peak_rss_kib
from macrogen.plan.engines import Incremental, Restart
from macrogen.plan.knowledge import Knowledge, select
from macrogen.plan.program import Program, load_program
from macrogen.plan.reading import compress, read_plan
from macrogen.plan.replay import replay, replay_expansion
from macrogen.plan.result import EXIT_STATUS, Plan, PlanStatus, PlanStep, Value
from macrogen.plan.search import Found, optimal
from macrogen.plan.search import satisficing as satisficing_search
from macrogen.plan.underived import underived_reads

__all__ = [
    "EXIT_STATUS",
    "MODES",
    "LowerBound",
    "Plan",
    "PlanStatus",
    "PlanStep",
    "Program",
    "Value",
    "clingo_error",
    "load_program",
    "plan",
]

MODES = ("incremental", "restart")
PORTFOLIO = Path(__file__).resolve().parent.parent / "data" / "portfolio" / "guided.txt"
"""clingo's portfolio for the guided satisficing mode on several threads."""
DEFAULT_BOUND = 256

LowerBound = Callable[[str, int, Sequence[tuple[str, int]]], int | None]
"""A lower-bound provider: (instance file, the most simple actions a step performs, the
encoding's simple actions as (name, arguments without the step)) -> an admissible bound on
the number of steps, or None (see :func:`macrogen.domains.lower_bound`)."""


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
    dialects: Sequence[str] | None = None,
    lower_bound: LowerBound | None = None,
    replay_macros: bool = True,
    knowledge: bool | Knowledge = False,
    replay_plan: bool = True,
) -> Plan:
    """Plan with ``encoding`` (one file or several) on ``instance`` (one or several files).

    ``lower_bound`` gives the bound that ``start_horizon="auto"`` starts from (and that the
    plan reports); without it there is none and "auto" starts at 0. ``replay_macros``: also
    replay a macro plan's expansion (the checker compares expansions itself). ``knowledge``
    loads a shipped model's knowledge files beside it (:mod:`.knowledge`; a ``Knowledge`` is a
    selection made before); ``stats["knowledge"]`` says which and why. ``replay_plan=False``
    only for a caller that replays the plan itself before reporting it (:mod:`.stages`)."""
    _check_arguments(mode, threads, timeout)
    deadline = Deadline(timeout)
    known = _known(encoding, constants, knowledge, program)
    encoding, as_given = _with_knowledge(encoding, known, program)
    prog = program or load_program(encoding, instance, dialects, constants)
    lower = _lower_bound(prog, lower_bound)  # reported whatever the start: how far off
    start, bound = _horizons(prog, start_horizon, max_horizon, lower)
    options = _options(prog, threads, configuration, constants)
    guidance = _guidance(known, satisficing, configuration)
    if guidance:  # one-shot guidance: one fresh program per horizon
        mode = "restart"
    refused = _incremental_refusal(prog) if mode == "incremental" else None
    if refused is not None:  # the multi-shot form would not mean the program: solve it as is
        mode = "restart"
    try:
        if bound < start:  # an admissible lower bound above the maximum: no plan up to it
            found = Found("unsat")
        else:
            found = _search(
                prog, options, deadline, (mode, satisficing, guidance, threads), start, bound
            )
    except Expired:
        found = Found("timeout")
    stats = _stats(prog, found, (mode, satisficing, start), known, guidance, deadline)
    if refused is not None:
        stats["incremental_refused"] = str(refused)
    if found.status != "sat":
        return _unsolved(prog, found, options, stats, deadline, lower)
    optimal_ = not satisficing and (start == 0 or start_horizon == "auto")
    how = (satisficing, optimal_, lower, replay_macros and replay_plan)
    given = _as_given(as_given, prog, dialects) if replay_plan else None
    return _solved(prog, found, options, stats, deadline, how, replay_plan, given)


def _unsolved(
    prog: Program,
    found: Found,
    options: list[str],
    stats: dict[str, Any],
    deadline: Deadline,
    lower: int | None,
) -> Plan:
    """No plan up to the bound (with what is read and never derived, a likely cause), or a
    time out."""
    if found.status == "timeout":
        return Plan(PlanStatus.TIMEOUT, False, None, (), _finish(stats, deadline), lower, None)
    stats["underived"] = underived_reads(prog, options)
    return Plan(PlanStatus.NO_PLAN, False, None, (), _finish(stats, deadline), lower, None)


def _solved(
    prog: Program,
    found: Found,
    options: list[str],
    stats: dict[str, Any],
    deadline: Deadline,
    how: tuple[bool, bool, int | None, bool],
    replay_plan: bool = True,
    given: Program | None = None,
) -> Plan:
    """The plan found, replayed on the encoding (unless the caller replays it itself): on
    ``given`` when the program solved was another form of it (:data:`.knowledge.FORMULATIONS`);
    ``how`` is (satisficing, optimal if not satisficing, the lower bound, whether to replay
    the macros' expansion)."""
    satisficing, optimal_, lower, replay_macros = how
    h = found.horizon
    assert h is not None
    steps = read_plan(prog, found.atoms, h)
    values = [o for i, o in enumerate(options) if i and options[i - 1] == "-c"]
    set_constants = [x for c in values for x in ("-c", c)]
    if replay_plan:
        replay(given or prog, _atoms_of(prog, found, h), h, set_constants)
    stats["replayed"] = replay_plan
    stats["expansion_replayed"] = (
        replay_macros and bool(prog.macros) and replay_expansion(prog, steps, set_constants)
    )
    if satisficing:
        steps = compress(steps)
    length = len({s.step for s in steps})
    if satisficing and lower is not None and length == lower:
        optimal_ = True
    stats["expanded_length"] = sum(1 if s.expands_to is None else len(s.expands_to) for s in steps)
    # a misspelt precondition may leave a plan, one that never uses its action
    stats["underived"] = underived_reads(prog, options)
    return Plan(
        PlanStatus.SOLVED, optimal_, length, tuple(steps), _finish(stats, deadline), lower, h
    )


def _incremental_refusal(prog: Program) -> ClassificationError | None:
    """Why the incremental engine cannot solve ``prog`` (a rule with no multi-shot form of
    the same meaning, :mod:`macrogen.incremental`), or None. The restart engine solves the
    one-shot program itself, so it takes over; the plan's stats say why."""
    try:
        to_multishot(prog.parsed, prog.tm, passing=False)
    except ClassificationError as err:
        return err
    return None


def _check_arguments(mode: str, threads: int, timeout: float | None) -> None:
    if mode not in MODES:
        raise InputError(f"unknown mode '{mode}' (expected one of {', '.join(MODES)})")
    if threads < 1:
        raise InputError("threads must be at least 1")
    if timeout is not None and not timeout > 0:
        raise InputError(f"the timeout must be positive, not {timeout:g}")


def _stats(
    prog: Program,
    found: Found,
    how: tuple[str, bool, int],
    known: Knowledge | None,
    guidance: str,
    deadline: Deadline,
) -> dict[str, Any]:
    """What the search did: ``how`` is (the mode, satisficing, the start horizon)."""
    mode, satisficing, start = how
    stats: dict[str, Any] = {
        "ground_s": round(deadline.ground_s, 4),
        "solve_s": round(deadline.solve_s, 4),
        "horizons": len(found.trace),
        "trace": found.trace,
        "mode": mode,
        "satisficing": satisficing,
        "start_horizon": start,
        "dialects": list(prog.convention.names),
        "knowledge": (
            known.to_json()
            if known is not None
            else {"model": None, "added": [], "reason": "none added: not asked for"}
        ),
    }
    if guidance:
        assert known is not None and known.guidance is not None
        stats["knowledge"]["guidance"] = Path(known.guidance).name
    return stats


def _with_knowledge(
    encoding: str | Path | Sequence[str | Path], known: Knowledge | None, program: Program | None
) -> tuple[str | Path | Sequence[str | Path], list[str | Path] | None]:
    """The files to solve, and the files to replay the plan on when they are not those:
    the encoding as given with its knowledge files, solved as the model's other form when it
    has one (:data:`.knowledge.FORMULATIONS`)."""
    if known is None or not known.files:
        return encoding, None
    given = [*_files(encoding), *known.files]
    if known.formulation is not None and program is None:
        return [known.formulation, *known.files], given
    return given, None


def _as_given(
    files: list[str | Path] | None, solved: Program, dialects: Sequence[str] | None
) -> Program | None:
    """The program as given, to replay on, when another form of it was solved."""
    return None if files is None else load_program(files, solved.instance_files, dialects)


def _files(paths: str | Path | Sequence[str | Path]) -> list[str | Path]:
    return [paths] if isinstance(paths, str | Path) else list(paths)


def _known(
    encoding: str | Path | Sequence[str | Path],
    constants: dict[str, str] | None,
    knowledge: bool | Knowledge,
    program: Program | None,
) -> Knowledge | None:
    """The knowledge files to load: a selection given, or made here when asked for."""
    if isinstance(knowledge, Knowledge):
        return knowledge
    if not knowledge or program is not None:
        return None
    return select(_files(encoding), list(constants or {}))


def _search(
    prog: Program,
    options: list[str],
    deadline: Deadline,
    how: tuple[str, bool, str, int],
    start: int,
    bound: int,
) -> Found:
    """Solve from ``start`` to ``bound``; ``how`` is (mode, satisficing, guidance, threads)."""
    mode, satisficing, guidance, threads = how
    if guidance:
        # on several threads a portfolio: half follow the guidance, half clingo's own
        # heuristic, which finds some plans that the guidance leads away from
        portfolio = f"--configuration={PORTFOLIO}"
        extra = [portfolio] if threads > 1 else ["--heuristic=Domain"]
        engine: Incremental | Restart = Restart(prog, [*options, *extra], deadline, guidance)
        # a guided one-shot solve finds its plan in seconds when it does, and each horizon is
        # grounded afresh: two horizons open, the first with 4 s, every horizon up to a tenth
        # above the start tried in turn
        return satisficing_search(engine, start, bound, deadline, 4.0, 2, 0.1)
    if mode == "incremental":
        engine = Incremental(prog, options, deadline)
    else:
        engine = Restart(prog, options, deadline)
    if satisficing:
        return satisficing_search(engine, start, bound, deadline)
    return optimal(engine, start, bound, deadline)


def _guidance(known: Knowledge | None, satisficing: bool, configuration: str | None) -> str:
    """The shipped model's search guidance (one-shot #heuristic directives) for the
    satisficing mode, or ''. With it the planner solves each horizon afresh (``restart``):
    measured on generated objects, the same directives in multi-shot form did not guide the
    incremental engine to the plans that the one-shot program finds in seconds. Not with a
    --config of the caller's own choosing: the guidance asks for clingo's domain heuristic."""
    if known is None or known.guidance is None or not satisficing:
        return ""
    if configuration is not None:
        return ""
    return Path(known.guidance).read_text(encoding="utf-8")


def _finish(stats: dict[str, Any], deadline: Deadline) -> dict[str, Any]:
    return {"peak_rss_kib": peak_rss_kib(), **stats, "total_s": round(deadline.elapsed(), 4)}


def _horizons(
    prog: Program, start_horizon: int | str, max_horizon: int | None, lower: int | None
) -> tuple[int, int]:
    ms = prog.convention.multishot
    if start_horizon == "auto":
        start = lower or 0
    elif isinstance(start_horizon, int) and start_horizon >= 0:
        start = start_horizon
    else:
        raise InputError(f"start horizon must be a number >= 0 or 'auto', not {start_horizon!r}")
    if ms is not None and ms.imin is not None:
        start = max(start, ms.imin)
    bound = max_horizon
    if bound is None and ms is not None and ms.imax is not None:
        bound = ms.imax
    if bound is None:
        bound = DEFAULT_BOUND
    if bound < start and not (start_horizon == "auto" and start == lower):
        raise InputError(f"the maximum horizon {bound} is below the start horizon {start}")
    if ms is not None and ms.istop not in (None, "SAT"):
        raise InputError(
            f"istop={ms.istop}: clingo's incremental mode would go on until the program is "
            f"{ms.istop.lower()}; macrogen plans, stopping at the first horizon with a plan "
            "(leave istop out or set it to SAT)"
        )
    return start, bound


def _options(
    prog: Program, threads: int, configuration: str | None, constants: dict[str, str] | None
) -> list[str]:
    options: list[str] = []
    if threads > 1:
        options.append(f"--parallel-mode={threads}")
    if configuration:
        options.append(f"--configuration={configuration}")
    for name, value in (constants or {}).items():
        if name == prog.tm.horizon:
            raise InputError(
                f"the horizon constant {name} is the planner's own: use --max-horizon or "
                "--start-horizon"
            )
        if not name.isidentifier():
            raise InputError(f"'{name}' is not a constant's name")
        options += ["-c", f"{name}={value}"]
    return options


def _atoms_of(prog: Program, found: Found, h: int) -> list[tuple[str, tuple[Any, ...], int]]:
    """The action atoms of the plan as (name, arguments, step), clingo symbols kept."""
    out = []
    for sym in found.atoms:
        pos = prog.actions.get((sym.name, len(sym.arguments)))
        if pos is None or sym.negative:
            continue
        t = sym.arguments[pos]
        if t.type.name != "Number" or not 0 <= t.number < h:
            continue
        out.append((sym.name, tuple(a for i, a in enumerate(sym.arguments) if i != pos), t.number))
    return out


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


make_callable(__name__, plan)  # macrogen.plan(...) is plan(...) (macrogen/_callable.py)
