"""Check a macro encoding against its base encoding, on instances, with clingo.

>>> report = check("saes.lp", "maes.lp", ["inst.lp"], depth=2)   # doctest: +SKIP
>>> report.status, report.exit_status                             # doctest: +SKIP
('equivalent', 0)

Two checks, both computed by clingo on the encodings themselves (no simulator of the domain):

*Transition equivalence*, per macro. A *state* is the set of fluent atoms at one time (the
base parser's fluents). From every state met (the instances' initial states, the states
along the plans found, a breadth-first walk of ``depth`` steps through the base encoding
capped at ``max_states`` states, and optionally ``perturb`` states one atom away from those),
the set of ``(arguments, successor)`` pairs of one macro step (macro encoding, horizon 1, the
state fixed as facts at time 0, the goal dropped) must equal the set of the macro's sequence
of simple steps executed in order with the matching arguments (base encoding, horizon n,
step k fixed to its simple action). Equal sets also mean that the macro applies exactly
where its sequence does. The simple actions that the macro encoding keeps are compared with
the base's the same way, and a step of the macro encoding must hold one action where the
base's steps do (a macro that escapes the one-action-per-step constraint is a difference).

*Plan level*, per instance: every optimal plan of the macro encoding (up to ``plans`` of
them), expanded into simple steps, is a plan of the base encoding (solved with those actions
fixed and no others); when the macro encoding keeps every simple action, the base's optimal
plan is a plan of the macro encoding too; both agree on solvability within the bound; the
optimal lengths (macro steps, expanded simple steps, base steps) are reported side by side.

A difference is a :class:`Counterexample`: the state as facts, the macro and its arguments,
the successors found on one side only, and where the sequence parts from the macro.
"""

from __future__ import annotations

import os
import random
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import clingo
import clingo.ast as A

from macrogen.asp import SourceStatement, parse_program
from macrogen.errors import InputError, SourceLocation, SpecError
from macrogen.model import ActionSchema, Atom, Domain, Num, Str, Sym, Term, Var, term_vars
from macrogen.plan import Program, load_program
from macrogen.plan import plan as find_plan
from macrogen.processes import worker_pool
from macrogen.spec import MacroExpansion, MacroSpec, read_spec
from macrogen.timing import atoms_of, key, offset_in

__all__ = [
    "CheckOptions",
    "Counterexample",
    "EquivalenceReport",
    "InstanceResult",
    "MacroMap",
    "MacroSummary",
    "check",
    "instance_paths",
]

Value = int | str
State = frozenset[clingo.Symbol]  # fluent atoms without their time argument
Key2 = tuple[str, tuple[clingo.Symbol, ...]]  # an action or macro and its arguments

# Names of the rules the checker adds; no encoding is expected to use the prefix.
_P = "chk__"


# ---------------------------------------------------------------------------------------------
# options and results


@dataclass(frozen=True)
class CheckOptions:
    """What to explore and how long to try.

    ``depth``/``max_states``: the breadth-first walk through the base encoding from each
    initial state. ``perturb``: states one fluent atom away from the explored ones, per
    instance. ``plans``: how many optimal plans of the macro encoding are validated.
    ``max_horizon``: the bound of the plan level (default: the instance's horizon constant,
    else 16). ``timeout``: seconds for the whole check. ``max_counterexamples``: how many are
    explained in full per macro (all differences are counted). ``fail_fast``: stop at the
    first difference. ``plan_level``: run the plan-level check at all.
    """

    depth: int = 2
    max_states: int = 300
    perturb: int = 0
    plans: int = 10
    max_horizon: int | None = None
    timeout: float | None = None
    jobs: int = 1
    max_counterexamples: int = 3
    fail_fast: bool = False
    plan_level: bool = True


@dataclass(frozen=True)
class MacroMap:
    """What a macro action stands for: its parameters (the macro atom's argument order,
    time excluded) and its simple steps, whose arguments are written in those parameters
    (other variables are existential; ``_`` is a fresh one)."""

    name: str
    params: tuple[str, ...]
    steps: tuple[tuple[str, tuple[Term, ...]], ...]
    source: str
    location: SourceLocation | None = None

    def text(self) -> str:
        head = f"{self.name}({','.join(self.params)})" if self.params else self.name
        body = " ; ".join(_call(a, [str(t) for t in args]) for a, args in self.steps)
        return f"{head} = {body}"


@dataclass(frozen=True)
class Counterexample:
    """One difference. ``kind``: ``transition`` (a macro or a kept action against its
    sequence), ``concurrency`` (a step of the macro encoding with two actions where the base
    allows one), ``plan`` (a plan-level difference). ``state`` is the start state as facts at
    time 0; successors are dicts with ``added``/``removed`` atoms relative to it (and the full
    ``state``); ``parted`` says in words where the sequence parts from the macro, at step
    ``parted_step`` (1-based) when there is one."""

    kind: str
    instance: str
    macro: str
    args: tuple[Value, ...] = ()
    state: tuple[str, ...] = ()
    origin: str = ""
    only_macro: tuple[dict[str, Any], ...] = ()
    only_sequence: tuple[dict[str, Any], ...] = ()
    parted: str = ""
    parted_step: int | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "instance": self.instance,
            "macro": self.macro,
            "args": list(self.args),
            "state": list(self.state),
            "origin": self.origin,
            "only_macro": list(self.only_macro),
            "only_sequence": list(self.only_sequence),
            "parted": self.parted,
            "parted_step": self.parted_step,
        }


@dataclass
class MacroSummary:
    """Per macro (or kept simple action): states compared, pairs compared, differences."""

    name: str
    sequence: str
    source: str
    kind: str = "macro"  # or "kept" (a simple action the macro encoding keeps)
    states: int = 0
    transitions: int = 0
    differences: int = 0

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "kind": self.kind,
            "sequence": self.sequence,
            "source": self.source,
            "states": self.states,
            "transitions": self.transitions,
            "differences": self.differences,
        }


@dataclass
class InstanceResult:
    """What was checked on one instance; ``status`` is ``ok``, ``different`` or ``timeout``."""

    file: str
    status: str = "ok"
    states: dict[str, int] = field(default_factory=dict)
    plan: dict[str, Any] = field(default_factory=dict)
    summaries: dict[str, MacroSummary] = field(default_factory=dict)
    counterexamples: list[Counterexample] = field(default_factory=list)
    differences: int = 0
    stats: dict[str, float] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "file": self.file,
            "status": self.status,
            "states": self.states,
            "plan": self.plan,
            "differences": self.differences,
            "stats": {k: round(v, 3) if isinstance(v, float) else v for k, v in self.stats.items()},
        }


@dataclass
class EquivalenceReport:
    """The answer of :func:`check`. ``status`` is ``equivalent``, ``different`` or
    ``timeout`` (no difference found before the time ran out)."""

    base: tuple[str, ...]
    macro: tuple[str, ...]
    macros: tuple[MacroMap, ...]
    instances: list[InstanceResult]
    summaries: list[MacroSummary]
    counterexamples: list[Counterexample]
    options: CheckOptions
    seconds: float

    @property
    def differences(self) -> int:
        return sum(r.differences for r in self.instances)

    @property
    def status(self) -> str:
        if self.differences:
            return "different"
        if any(r.status == "timeout" for r in self.instances):
            return "timeout"
        return "equivalent"

    @property
    def exit_status(self) -> int:
        return {"equivalent": 0, "different": 1, "timeout": 3}[self.status]

    def stats(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for r in self.instances:
            for k, v in r.stats.items():
                out[k] = out.get(k, 0) + v
        return out

    def to_json(self) -> dict[str, Any]:
        o = self.options
        return {
            "status": self.status,
            "exit_status": self.exit_status,
            "base": list(self.base),
            "macro": list(self.macro),
            "options": {
                "depth": o.depth,
                "states": o.max_states,
                "perturb": o.perturb,
                "plans": o.plans,
                "max_horizon": o.max_horizon,
                "timeout": o.timeout,
                "plan_level": o.plan_level,
            },
            "macros": [s.to_json() for s in self.summaries],
            "instances": [r.to_json() for r in self.instances],
            "differences": self.differences,
            "counterexamples": [c.to_json() for c in self.counterexamples],
            "seconds": round(self.seconds, 3),
            "stats": {k: round(v, 3) for k, v in self.stats().items()},
        }


class _Timeout(Exception):
    pass


class _Stop(Exception):
    """fail_fast: a difference was found."""


# ---------------------------------------------------------------------------------------------
# reading the inputs


def instance_paths(paths: Sequence[str | os.PathLike[str]]) -> list[str]:
    """The instance files: files as given, directories searched for ``*.lp`` (sorted)."""
    out: list[str] = []
    for p in paths:
        path = Path(p)
        if path.is_dir():
            found = sorted(str(f) for f in path.rglob("*.lp") if f.is_file())
            if not found:
                raise InputError("no *.lp instance files in this directory", SourceLocation(str(p)))
            out.extend(found)
        elif path.is_file():
            out.append(str(path))
        else:
            raise InputError("no such instance file", SourceLocation(str(p)))
    if not out:
        raise InputError("no instances given (--instances PATH...)")
    return out


@dataclass(frozen=True)
class _Fluent:
    name: str
    arity: int  # without time
    negated: bool = False


@dataclass
class _Encoding:
    """An encoding read for checking: its text split by role, its actions, its horizon."""

    files: tuple[str, ...]
    horizon: str
    actions: dict[str, int]  # name -> arity without time
    core: str  # everything but goal, #show and initial-state rules
    initial: str
    goal: str
    macros: dict[str, MacroExpansion]  # its %@macro directives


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


def _read_encoding(files: Sequence[str], instance: str, fluents: set[tuple[str, int]]) -> _Encoding:
    program = load_program(list(files), [instance])
    tm = program.tm
    if tm.multishot:
        raise InputError(
            "check reads one-shot encodings (#const horizon, T < horizon); give the one-shot "
            "form, from which the multi-shot one is derived",
            SourceLocation(files[0]),
        )
    assert tm.horizon is not None
    actions: dict[str, int] = {}
    for (name, arity), pos in program.actions.items():
        if pos != arity - 1:
            raise InputError(
                f"the time step of the action {name}/{arity} is not its last argument",
                SourceLocation(files[0]),
            )
        actions[name] = arity - 1
    core: list[str] = []
    initial: list[str] = []
    goal: list[str] = []
    for i, s in enumerate(program.parsed.statements):
        if s.location.file not in files or s.kind == "program":
            continue
        if s.kind == "show":
            continue
        text = s.text.rstrip()
        role = _role(s, i, program, fluents)
        {"goal": goal, "initial": initial}.get(role, core).append(text)
    return _Encoding(
        tuple(files),
        tm.horizon,
        actions,
        "\n".join(core) + "\n",
        "\n".join(initial) + "\n",
        "\n".join(goal) + "\n",
        dict(program.macros),
    )


def _role(s: SourceStatement, i: int, program: Program, fluents: set[tuple[str, int]]) -> str:
    """``goal`` (a constraint on the horizon only), ``initial`` (a fluent at a fixed time) or
    ``core``."""
    rule = s.rule
    if rule is None:
        return "core"
    tm = program.tm
    var = tm.rule_var.get(i)
    refs = []
    for atom, _ in atoms_of(rule):
        pos = tm.positions.get(key(atom))
        if pos is None or pos >= len(atom.args):
            continue
        refs.append((atom, offset_in(atom.args[pos], var, tm)))
    if rule.head is None:
        if refs and all(r is not None and (r.horizon or r.absolute is not None) for _, r in refs):
            return "goal"
        return "core"
    if isinstance(rule.head, Atom) and key(rule.head) in fluents:
        head_ref = next((r for a, r in refs if a is rule.head), None)
        if head_ref is not None and head_ref.absolute is not None:
            return "initial"
    return "core"


@dataclass
class _Instance:
    path: str
    full: str
    static: str  # without the rules that give fluents
    bound: int | None


def _read_instance(path: str, fluents: set[tuple[str, int]], horizon: str) -> _Instance:
    parsed = parse_program([path])
    keep: list[str] = []
    bound = None
    for s in parsed.statements:
        if s.kind == "program":
            continue
        if s.kind == "const" and s.name == horizon and s.value is not None:
            if isinstance(s.value, Num):
                bound = s.value.value
        if s.kind == "rule" and _head_key(s) in fluents:
            continue
        keep.append(s.text.rstrip())
    return _Instance(path, parsed.texts[path], "\n".join(keep) + "\n", bound)


# ---------------------------------------------------------------------------------------------
# what each macro stands for


def _macro_maps(
    base_domain: Domain,
    base_actions: dict[str, int],
    macro: _Encoding,
    spec: str | None,
) -> list[MacroMap]:
    """The macros of the macro encoding and their sequences: from its ``%@macro`` directives,
    overridden by the spec when one is given."""
    maps: dict[str, MacroMap] = {}
    for name, m in macro.macros.items():
        maps[name] = MacroMap(
            name, tuple(m.params), tuple(m.steps), f"%@macro {m.location}", m.location
        )
    if spec is not None:
        specs = read_spec(spec)
        table = {s.name: s for s in specs}
        for s in specs:
            if s.name not in macro.actions:
                raise SpecError(
                    f"the macro '{s.name}' of the spec is not an action of the macro encoding "
                    f"({', '.join(sorted(macro.actions)) or 'none'})",
                    s.location,
                )
            maps[s.name] = _from_spec(s, table, base_domain)
    for name, m in maps.items():
        if name not in macro.actions:
            raise SpecError(
                f"the macro '{name}' is not an action of the macro encoding", m.location
            )
        if macro.actions[name] != len(m.params):
            raise SpecError(
                f"the macro '{name}' has {macro.actions[name]} arguments in the macro encoding "
                f"(time excluded), its sequence gives {len(m.params)}: {m.text()}",
                m.location,
            )
        seen: set[str] = set()
        for action, args in m.steps:
            if action not in base_actions:
                raise SpecError(
                    f"the step '{action}' of macro '{name}' is not an action of the base "
                    f"encoding ({', '.join(sorted(base_actions))})",
                    m.location,
                )
            if base_actions[action] != len(args):
                raise SpecError(
                    f"the step {_call(action, [str(a) for a in args])} of macro '{name}' has "
                    f"{len(args)} arguments, the base's {action} has {base_actions[action]}",
                    m.location,
                )
            for a in args:
                seen.update(term_vars(a))
        missing = [p for p in m.params if p not in seen]
        if missing:
            raise SpecError(
                f"the parameter {missing[0]} of macro '{name}' occurs in none of its steps",
                m.location,
            )
    for name in macro.actions:
        if name not in base_actions and name not in maps:
            raise SpecError(
                f"the macro encoding's action '{name}' is not an action of the base and no "
                "%@macro directive or --spec says which sequence it stands for"
            )
    for name in maps:
        if name in base_actions:
            raise SpecError(
                f"the macro '{name}' has the name of an action of the base", maps[name].location
            )
    return [maps[n] for n in macro.actions if n in maps]


def _from_spec(spec: MacroSpec, table: dict[str, MacroSpec], domain: Domain) -> MacroMap:
    where = f"spec {spec.location}"
    if spec.params is not None and all(s.args is not None for s in spec.steps):
        steps = _flatten(spec, table, {}, [])
        return MacroMap(spec.name, tuple(spec.params), tuple(steps), where, spec.location)
    # bindings left to infer: the spec means what the composer infers from it
    from macrogen.compose import compose

    m = compose(domain, spec, table).macro
    steps = tuple((st.action, tuple(st.args)) for st in m.steps)
    return MacroMap(
        spec.name, tuple(m.schema.params), steps, f"{where} (bindings inferred)", spec.location
    )


def _flatten(
    spec: MacroSpec, table: dict[str, MacroSpec], sub: dict[str, Term], stack: list[str]
) -> list[tuple[str, tuple[Term, ...]]]:
    """The simple steps of an explicit spec; steps that are macros of the spec expand."""
    if spec.name in stack:
        raise SpecError(f"the macro '{spec.name}' is defined through itself", spec.location)
    out: list[tuple[str, tuple[Term, ...]]] = []
    fresh = [0]

    def subst(t: Term) -> Term:
        if isinstance(t, Var):
            if t.is_wild:
                fresh[0] += 1
                return Var(f"W{len(stack)}_{fresh[0]}_")
            return sub.get(t.name, t)
        return t

    for step in spec.steps:
        args = tuple(subst(a) for a in step.args or ())
        inner = table.get(step.action)
        if inner is not None and step.action != spec.name:
            if inner.params is None or any(s.args is None for s in inner.steps):
                raise SpecError(
                    f"the macro '{step.action}' used in '{spec.name}' must give its bindings",
                    step.location,
                )
            if len(inner.params) != len(args):
                raise SpecError(
                    f"'{step.action}' takes {len(inner.params)} arguments", step.location
                )
            local = dict(zip(inner.params, args, strict=True))
            out.extend(_flatten(inner, table, local, [*stack, spec.name]))
        else:
            out.append((step.action, args))
    return out


# ---------------------------------------------------------------------------------------------
# programs and solving


def _call(name: str, args: Sequence[str]) -> str:
    return f"{name}({','.join(args)})" if args else name


def _vs(n: int, prefix: str = "X") -> list[str]:
    return [f"{prefix}{i + 1}" for i in range(n)]


class _Solver:
    """clingo calls with a deadline, counted and timed by kind."""

    def __init__(self, deadline: float | None, stats: dict[str, float]) -> None:
        self.deadline = deadline
        self.stats = stats

    def left(self) -> float | None:
        return None if self.deadline is None else self.deadline - time.monotonic()

    def control(self, text: str, horizon: str, n: int, limit: int = 0) -> clingo.Control:
        """A grounded Control for ``text`` at horizon ``n``."""
        messages: list[str] = []
        ctl = clingo.Control(
            ["-c", f"{horizon}={n}", "--project=project", f"--models={limit}"],
            logger=lambda _c, m: messages.append(m),
            message_limit=20,
        )
        try:
            ctl.add("base", [], text)
            ctl.ground([("base", [])])
        except RuntimeError:
            error = next((m for m in messages if "error" in m), messages[0] if messages else "")
            raise InputError(
                f"clingo cannot ground a program of the check: {error.strip()}"
            ) from None
        return ctl

    def solve(self, ctl: clingo.Control) -> list[list[clingo.Symbol]]:
        """The shown atoms of every model, within the deadline."""
        out: list[list[clingo.Symbol]] = []
        with ctl.solve(yield_=True, async_=True) as handle:  # type: ignore[union-attr]
            while True:
                handle.resume()
                left = self.left()
                if not (handle.wait(left) if left is not None else handle.wait()):
                    handle.cancel()
                    raise _Timeout
                model = handle.model()
                if model is None:
                    break
                out.append(model.symbols(shown=True))
        return out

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
        left = self.left()
        if left is not None and left <= 0:
            raise _Timeout


class _Reusable:
    """One program solved from many states: the state's atoms at time 0 are externals, so
    that the program is grounded once for all the states whose atoms it knows (and again,
    with more externals, when a state brings atoms it does not know)."""

    def __init__(self, solver: _Solver, text: str, horizon: str, n: int, kind: str) -> None:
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
        externals = "".join(f"#external {_timed(a, 0)}.\n" for a in sorted(self.universe))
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
                self.ctl.assign_external(_timed(atom, 0), value)
                self.assigned[atom] = value
        out = self.solver.solve(self.ctl)
        self.solver.count(self.kind, t0)
        return out


def _value(sym: clingo.Symbol) -> Value:
    if sym.type == clingo.SymbolType.Number:
        return sym.number
    if sym.type == clingo.SymbolType.String:
        return sym.string
    return str(sym)


class _Context:
    """Everything one instance's checks need: both encodings, the macros, the fluents."""

    def __init__(self, setup: _Setup, instance: str, deadline: float | None) -> None:
        self.setup = setup
        fluent_keys = {(f.name, f.arity + 1) for f in setup.fluents}
        self.base = setup.base
        self.macro = setup.macro
        self.inst = _read_instance(instance, fluent_keys, self.base.horizon)
        self.fluents = setup.fluents
        self.maps = setup.maps
        self.stats: dict[str, float] = {}
        self.solver = _Solver(deadline, self.stats)
        self.kept = [
            a for a in self.base.actions if self.macro.actions.get(a) == self.base.actions[a]
        ]
        self.by_length: dict[int, list[MacroMap]] = {}
        for m in self.maps:
            self.by_length.setdefault(len(m.steps), []).append(m)
        self._occ = {id(e): _occ_rules(e.actions) for e in (self.base, self.macro)}
        self._reusable: dict[str, _Reusable] = {}

    # -- program pieces -----------------------------------------------------------------------

    def facts(self, state: State, t: int = 0) -> str:
        return "".join(f"{_timed(a, t)}.\n" for a in sorted(state))

    def occ(self, enc: _Encoding) -> str:
        return self._occ[id(enc)]

    def out_rules(self, n: int) -> str:
        rules = []
        for f in self.fluents:
            xs = _vs(f.arity)
            neg = "-" if f.negated else ""
            head = "nout" if f.negated else "out"
            rules.append(f"{_P}{head}({_call(f.name, xs)}) :- {neg}{_call(f.name, [*xs, str(n)])}.")
        return (
            "\n".join(rules)
            + f"\n#show {_P}out/1.\n#project {_P}out/1.\n"
            + (
                f"#show {_P}nout/1.\n#project {_P}nout/1.\n"
                if any(f.negated for f in self.fluents)
                else ""
            )
        )

    def at_rules(self) -> str:
        rules = []
        for f in self.fluents:
            xs = _vs(f.arity)
            neg = "-" if f.negated else ""
            head = "nat" if f.negated else "at"
            rules.append(f"{_P}{head}(K,{_call(f.name, xs)}) :- {neg}{_call(f.name, [*xs, 'K'])}.")
        shows = f"#show {_P}at/2.\n#project {_P}at/2.\n"
        if any(f.negated for f in self.fluents):
            shows += f"#show {_P}nat/2.\n#project {_P}nat/2.\n"
        return "\n".join(rules) + "\n" + shows

    # -- calls ----------------------------------------------------------------------------------

    def initial_states(self) -> list[State]:
        b = self.base
        text = b.core + b.initial + self.inst.full + self.at_rules()
        out = []
        for syms in self.solver.models(text, b.horizon, 0, "initial"):
            states = _trajectory(syms, 0)
            out.append(states[0])
        return _dedup(out)

    def prepare(self, states: Iterable[State], only: str | None = None) -> None:
        """Let the reusable programs (or just ``only``) know every atom of ``states``."""
        atoms = frozenset().union(*states)
        for name, program in self._programs().items():
            if only is None or name == only:
                program.prepare(atoms)

    def _programs(self) -> dict[str, _Reusable]:
        if not self._reusable:
            for name, enc in (("base", self.base), ("macro", self.macro)):
                text = (
                    enc.core
                    + self.inst.static
                    + self.occ(enc)
                    + f":- not {_P}some(0).\n:- {_P}occ(K,_), K != 0.\n"
                    + f"#show {_P}occ/2.\n#project {_P}occ/2.\n"
                    + self.out_rules(1)
                )
                self._reusable[name] = _Reusable(self.solver, text, enc.horizon, 1, "step")
            b = self.base
            for n, maps in sorted(self.by_length.items()):
                seq = []
                for m in maps:
                    body = ", ".join(
                        f"{_call(a, [str(t) for t in args] + [str(k)])}"
                        for k, (a, args) in enumerate(m.steps)
                    )
                    seq.append(f"{_P}seq({_call(m.name, list(m.params))}) :- {body}.")
                text = (
                    b.core
                    + self.inst.static
                    + self.occ(b)
                    + _steps_exactly(n)
                    + "\n".join(seq)
                    + f"\n{_P}anyseq :- {_P}seq(_).\n:- not {_P}anyseq.\n"
                    + f"#show {_P}seq/1.\n#project {_P}seq/1.\n"
                    + self.out_rules(n)
                )
                self._reusable[f"seq{n}"] = _Reusable(self.solver, text, b.horizon, n, "sequence")
        return self._reusable

    def one_step(self, enc: _Encoding, state: State) -> tuple[dict[Key2, set[State]], list[Any]]:
        """Successors by one step with at least one action: single actions, and the
        (action set, successor) pairs of steps with several."""
        program = self._programs()["base" if enc is self.base else "macro"]
        single: dict[Key2, set[State]] = {}
        multi: list[Any] = []
        for syms in program.models(state):
            occ = [s.arguments[1] for s in syms if s.name == f"{_P}occ"]
            succ = _out_state(syms)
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
            succ = _out_state(syms)
            for s in syms:
                if s.name == f"{_P}seq":
                    m = s.arguments[0]
                    out.setdefault((m.name, tuple(m.arguments)), set()).add(succ)
        return out

    def run(
        self,
        enc: _Encoding,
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
        n = len(steps)
        if state is None:
            start = enc.initial + self.inst.full
        else:
            start = self.inst.static + self.facts(state)
        rules = []
        for k, (a, args) in enumerate(steps):
            rules.append(f"{_P}did({k}) :- {_call(a, [*args, str(k)])}.")
            rules.append(f":- not {_P}did({k}).")
        text = (
            enc.core
            + (enc.goal if goal else "")
            + start
            + self.occ(enc)
            + _steps_exactly(n)
            + "\n".join(rules)
            + "\n"
            + self.at_rules()
        )
        return [
            _trajectory(syms, n) for syms in self.solver.models(text, enc.horizon, n, kind, limit)
        ]

    def plans(self, enc: _Encoding, h: int, limit: int) -> list[list[tuple[int, clingo.Symbol]]]:
        """Up to ``limit`` plans of horizon ``h`` (projected on the actions)."""
        text = (
            enc.core
            + enc.goal
            + enc.initial
            + self.inst.full
            + self.occ(enc)
            + f"#show {_P}occ/2.\n#project {_P}occ/2.\n"
        )
        out = []
        for syms in self.solver.models(text, enc.horizon, h, "plans", limit):
            steps = sorted(
                (s.arguments[0].number, s.arguments[1]) for s in syms if s.name == f"{_P}occ"
            )
            out.append(steps)
        return out


def _occ_rules(actions: dict[str, int]) -> str:
    rules = []
    for name, arity in sorted(actions.items()):
        xs = _vs(arity)
        rules.append(f"{_P}occ(K,{_call(name, xs)}) :- {_call(name, [*xs, 'K'])}.")
    rules.append(f"{_P}some(K) :- {_P}occ(K,_).")
    return "\n".join(rules) + "\n"


def _steps_exactly(n: int) -> str:
    """Exactly one action at each step 0..n-1, none elsewhere."""
    if n == 0:
        return f":- {_P}occ(_,_).\n"
    return (
        f"{_P}step(0..{n - 1}).\n"
        f":- {_P}step(K), #count{{ X : {_P}occ(K,X) }} != 1.\n"
        f":- {_P}occ(K,_), not {_P}step(K).\n"
    )


def _timed(atom: clingo.Symbol, t: int) -> clingo.Symbol:
    return clingo.Function(atom.name, [*atom.arguments, clingo.Number(t)], atom.positive)


def _out_state(syms: Sequence[clingo.Symbol]) -> State:
    out = []
    for s in syms:
        if s.name == f"{_P}out":
            out.append(s.arguments[0])
        elif s.name == f"{_P}nout":
            a = s.arguments[0]
            out.append(clingo.Function(a.name, a.arguments, False))
    return frozenset(out)


def _trajectory(syms: Sequence[clingo.Symbol], n: int) -> list[State]:
    by_time: list[list[clingo.Symbol]] = [[] for _ in range(n + 1)]
    for s in syms:
        if s.name == f"{_P}at" or s.name == f"{_P}nat":
            k = s.arguments[0].number
            a = s.arguments[1]
            if s.name == f"{_P}nat":
                a = clingo.Function(a.name, a.arguments, False)
            if 0 <= k <= n:
                by_time[k].append(a)
    return [frozenset(x) for x in by_time]


def _dedup(states: Iterable[State]) -> list[State]:
    return list(dict.fromkeys(states))


def _facts_of(state: State) -> tuple[str, ...]:
    return tuple(f"{_timed(a, 0)}." for a in sorted(state))


def _change(state: State, succ: State) -> dict[str, Any]:
    return {
        "added": [str(a) for a in sorted(succ - state)],
        "removed": [str(a) for a in sorted(state - succ)],
        "state": [str(a) for a in sorted(succ)],
    }


# ---------------------------------------------------------------------------------------------
# argument texts


def _term_text(t: Term, binding: dict[str, clingo.Symbol]) -> str:
    if isinstance(t, Var) and not t.is_wild and t.name in binding:
        return str(binding[t.name])
    return str(t)


def _bind(m: MacroMap, args: Sequence[clingo.Symbol]) -> list[tuple[str, list[str]]]:
    binding = dict(zip(m.params, args, strict=True))
    return [(a, [_term_text(t, binding) for t in ts]) for a, ts in m.steps]


def _symbol(text: str) -> clingo.Symbol | None:
    """The value written as ``text``; ``None`` for a variable (an existential argument)."""
    if not text or text[0].isupper() or text[0] == "_":
        return None
    try:
        return clingo.parse_term(text)
    except RuntimeError:
        return None


# ---------------------------------------------------------------------------------------------
# one instance


@dataclass(frozen=True)
class _Setup:
    """What every instance's check shares (picklable, for worker processes)."""

    base: _Encoding
    macro: _Encoding
    fluents: tuple[_Fluent, ...]
    maps: tuple[MacroMap, ...]
    schemas: tuple[ActionSchema, ...]
    options: CheckOptions


class _InstanceCheck:
    def __init__(self, setup: _Setup, instance: str, deadline: float | None) -> None:
        self.c = _Context(setup, instance, deadline)
        self.o = setup.options
        self.result = InstanceResult(instance)
        self.origin: dict[State, str] = {}
        self.compared: set[State] = set()
        self.base_step: dict[State, tuple[dict[Key2, set[State]], list[Any]]] = {}
        self.detailed: dict[tuple[str, str], int] = {}
        self.schemas = {a.name: a for a in setup.schemas}
        for m in self.c.maps:
            self.result.summaries[m.name] = MacroSummary(m.name, m.text(), m.source)
        for a in self.c.kept:
            self.result.summaries[a] = MacroSummary(
                a, f"{a} of the base encoding", "kept simple action", kind="kept"
            )

    # -- states --------------------------------------------------------------------------------

    def add_state(self, s: State, origin: str) -> bool:
        if s in self.origin:
            return False
        self.origin[s] = origin
        return True

    def base_successors(self, s: State) -> tuple[dict[Key2, set[State]], list[Any]]:
        if s not in self.base_step:
            self.base_step[s] = self.c.one_step(self.c.base, s)
        return self.base_step[s]

    def explore(self, initial: list[State]) -> None:
        """The breadth-first walk through the base encoding, ``depth`` steps from the initial
        states, at most ``max_states`` states besides them."""
        t0 = time.monotonic()
        seen = set(initial)
        frontier = list(initial)
        count = 0
        for d in range(1, self.o.depth + 1):
            nxt: list[State] = []
            self.c.prepare(frontier, only="base")
            for s in frontier:
                if count >= self.o.max_states:
                    break
                single, _ = self.base_successors(s)
                for args in sorted(single, key=_key_order):
                    for s2 in sorted(single[args], key=_state_key):
                        if s2 in seen or count >= self.o.max_states:
                            continue
                        seen.add(s2)
                        nxt.append(s2)
                        count += 1
                        self.add_state(s2, f"breadth-first walk, depth {d}")
            frontier = nxt
        self.result.states["bfs"] = count
        self.c.stats["explore_s"] = self.c.stats.get("explore_s", 0.0) + time.monotonic() - t0

    def perturb(self) -> None:
        """``perturb`` states one fluent atom away from the explored ones, drawn with a seed
        made from the instance's name: an atom removed, an atom of another explored state
        added, or an atom added whose one argument is replaced by another value met. The
        fluent is drawn first (uniformly), then the atom, so that rare fluents are perturbed
        as often as frequent ones."""
        m = self.o.perturb
        explored = list(self.origin)
        if m <= 0 or not explored:
            self.result.states["perturbed"] = 0
            return
        universe: dict[str, list[clingo.Symbol]] = {}
        for atom in sorted(set().union(*explored), key=str):
            universe.setdefault(atom.name, []).append(atom)
        values: dict[int, list[clingo.Symbol]] = {}
        for atoms in universe.values():
            for atom in atoms:
                for i, v in enumerate(atom.arguments):
                    values.setdefault(i, []).append(v)
        pool = sorted({v for vs in values.values() for v in vs}, key=str)
        preds = sorted(universe)
        rng = random.Random(f"{Path(self.c.inst.path).name}:{m}")
        made = 0
        for _ in range(m * 20):
            if made >= m:
                break
            s = rng.choice(explored)
            kind = rng.choice(("remove", "add", "replace", "replace"))
            pred = rng.choice(preds)
            if kind == "remove":
                held = sorted((a for a in s if a.name == pred), key=str)
                if not held:
                    continue
                atom = rng.choice(held)
                new, what = s - {atom}, f"without {atom}"
            else:
                atom = rng.choice(universe[pred])
                if kind == "replace" and atom.arguments:
                    args = list(atom.arguments)
                    i = rng.randrange(len(args))
                    args[i] = rng.choice(pool)
                    atom = clingo.Function(atom.name, args, atom.positive)
                if atom in s:
                    continue
                new, what = s | {atom}, f"with {atom}"
            if self.add_state(frozenset(new), f"perturbed ({what}) from: {self.origin[s]}"):
                made += 1
        self.result.states["perturbed"] = made

    # -- transitions ---------------------------------------------------------------------------

    def transitions(self) -> None:
        """Compare the transitions at every state met and not compared yet."""
        t0 = time.monotonic()
        try:
            self.c.prepare(s for s in self.origin if s not in self.compared)
            for s in list(self.origin):
                if s not in self.compared:
                    self.compared.add(s)
                    self.compare_at(s)
        finally:
            self.c.stats["transitions_s"] = (
                self.c.stats.get("transitions_s", 0.0) + time.monotonic() - t0
            )

    def compare_at(self, s: State) -> None:
        c = self.c
        base_single, base_multi = self.base_successors(s)
        mac_single, mac_multi = c.one_step(c.macro, s)
        seqs: dict[Key2, set[State]] = {}
        for n in sorted(c.by_length):
            seqs.update(c.sequences(n, s))
        for m in c.maps:
            summary = self.result.summaries[m.name]
            summary.states += 1
            self.compare(s, m.name, _only(mac_single, m.name), _only(seqs, m.name), m, summary)
        for a in c.kept:
            summary = self.result.summaries[a]
            summary.states += 1
            self.compare(s, a, _only(mac_single, a), _only(base_single, a), None, summary)
        if mac_multi and not base_multi:
            # the culprit is the action in every step with several (it escapes the count)
            macros = {m.name for m in c.maps}
            common = set.intersection(*({x.name for x in occ} for occ, _ in mac_multi))
            for occ, succ in mac_multi[:1]:
                names = [str(x) for x in occ]
                ranked = sorted(occ, key=lambda x: (x.name not in common, x.name not in macros))
                first = ranked[0]
                self.difference(
                    Counterexample(
                        "concurrency",
                        c.inst.path,
                        first.name,
                        tuple(_value(x) for x in first.arguments),
                        _facts_of(s),
                        self.origin[s],
                        only_macro=(_change(s, succ),),
                        parted=f"the macro encoding takes {' and '.join(names)} in one step; "
                        "the base never takes two actions in one step from this state",
                    ),
                    first.name,
                )

    def compare(
        self,
        s: State,
        name: str,
        mine: dict[tuple[clingo.Symbol, ...], set[State]],
        theirs: dict[tuple[clingo.Symbol, ...], set[State]],
        m: MacroMap | None,
        summary: MacroSummary,
    ) -> None:
        for args in sorted(set(mine) | set(theirs), key=lambda a: [str(x) for x in a]):
            a_set = mine.get(args, set())
            b_set = theirs.get(args, set())
            summary.transitions += len(a_set | b_set)
            if a_set == b_set:
                continue
            summary.differences += 1
            self.result.differences += 1
            quota = ("transition", name)
            if self.detailed.get(quota, 0) >= self.o.max_counterexamples:
                if self.o.fail_fast:
                    raise _Stop
                continue
            self.detailed[quota] = self.detailed.get(quota, 0) + 1
            self.result.counterexamples.append(self.explain(s, name, args, a_set, b_set, m))
            if self.o.fail_fast:
                raise _Stop

    def difference(self, cx: Counterexample, name: str) -> None:
        self.result.differences += 1
        if cx.kind != "plan" and name in self.result.summaries:
            self.result.summaries[name].differences += 1
        quota = (cx.kind, name)
        if self.detailed.get(quota, 0) < self.o.max_counterexamples:
            self.detailed[quota] = self.detailed.get(quota, 0) + 1
            self.result.counterexamples.append(cx)
        if self.o.fail_fast:
            raise _Stop

    def explain(
        self,
        s: State,
        name: str,
        args: tuple[clingo.Symbol, ...],
        mine: set[State],
        theirs: set[State],
        m: MacroMap | None,
    ) -> Counterexample:
        c = self.c
        only_m = sorted(mine - theirs, key=_state_key)
        only_s = sorted(theirs - mine, key=_state_key)
        values = tuple(_value(a) for a in args)
        what = "macro" if m is not None else "kept action"
        if m is None:
            # a simple action that the macro encoding keeps, compared with the base's
            if not theirs:
                parted = f"the base's {name} does not apply with these arguments"
            elif not mine:
                parted = f"the macro encoding's {name} does not apply with these arguments"
            else:
                parted = "both apply with these arguments and reach different states"
            step = 1
        else:
            parted, step = self.part(s, m, args, mine, theirs)
        return Counterexample(
            "transition",
            c.inst.path,
            name if m is not None else f"{name} ({what})",
            values,
            _facts_of(s),
            self.origin[s],
            tuple(_change(s, x) for x in only_m),
            tuple(_change(s, x) for x in only_s),
            parted,
            step,
        )

    def part(
        self,
        s: State,
        m: MacroMap,
        args: tuple[clingo.Symbol, ...],
        mine: set[State],
        theirs: set[State],
    ) -> tuple[str, int | None]:
        """Where the sequence parts from the macro, in words, and the step (1-based)."""
        c = self.c
        steps = _bind(m, args)
        shown = [_call(a, vs) for a, vs in steps]
        if not mine:
            return (
                f"the sequence applies ({' ; '.join(shown)}), the macro does not apply with "
                "these arguments",
                None,
            )
        if not theirs:
            prev = [s]
            for k in range(1, len(steps) + 1):
                runs = c.run(c.base, steps[:k], state=s, limit=0)
                if not runs:
                    reason = self.why_not(steps[k - 1], prev)
                    return (
                        f"step {k} of the sequence, {shown[k - 1]}, does not apply"
                        + (f" after {' ; '.join(shown[: k - 1])}" if k > 1 else "")
                        + (f": {reason}" if reason else ""),
                        k,
                    )
                prev = [r[-1] for r in runs]
            return ("the sequence applies but reaches no state", None)
        # both apply with these arguments: which step made the states differ
        runs = c.run(c.base, steps, state=s, limit=0)
        diff_atoms: set[clingo.Symbol] = set()
        for x in mine:
            for y in theirs:
                diff_atoms |= x ^ y
        if not runs:
            return ("both apply with these arguments and reach different states", None)
        traj = runs[0]
        last: dict[clingo.Symbol, int] = {}
        for atom in diff_atoms:
            for k in range(1, len(traj)):
                if (atom in traj[k]) != (atom in traj[k - 1]):
                    last[atom] = k
        if not last:
            listing = ", ".join(str(a) for a in sorted(diff_atoms, key=str))
            return (
                f"the macro changes {listing}, which no step of the sequence changes",
                None,
            )
        k = min(last.values())
        atoms = ", ".join(
            str(a) for a, v in sorted(last.items(), key=lambda x: str(x[0])) if v == k
        )
        return (
            f"the states part at step {k}, {shown[k - 1]}: it sets {atoms} as the macro does not",
            k,
        )

    def why_not(self, step: tuple[str, Sequence[str]], before: list[State]) -> str:
        """The fluent preconditions of a simple step (its arguments as clingo text) that fail
        in the state before it."""
        schema = self.schemas.get(step[0])
        if schema is None or len(before) != 1:
            return ""
        state = before[0]
        binding = {p: v for p, v in zip(schema.params, map(_symbol, step[1]), strict=False) if v}
        failed = []
        checks = [(a, True) for a in schema.pre] + [(a, False) for a in schema.pre_neg]
        for atom, positive in checks:
            sym = _ground_atom(atom, binding)
            if sym is None:
                continue
            held = sym in state
            if positive and not held:
                failed.append(f"{sym} does not hold")
            elif not positive and held:
                failed.append(f"{sym} holds")
        if not failed:
            return (
                "its fluent preconditions hold: a static condition, a constraint or "
                "contradicting effects (f and -f) forbid it"
            )
        return "; ".join(failed)

    # -- the plan level ------------------------------------------------------------------------

    def plan_level(self) -> None:
        c = self.c
        t0 = time.monotonic()
        bound = self.o.max_horizon
        if bound is None:
            bound = c.inst.bound if c.inst.bound is not None else 16
        info: dict[str, Any] = {"bound": bound}
        self.result.plan = info
        try:
            left = c.solver.left()
            if left is not None and left <= 0:
                raise _Timeout
            t1 = time.monotonic()
            base = find_plan(list(c.base.files), [c.inst.path], max_horizon=bound, timeout=left)
            c.stats["plan_base_s"] = time.monotonic() - t1
            info["base"] = _plan_info(base.status, base.length, base.length)
            if base.status == "timeout":
                raise _Timeout
            left = c.solver.left()
            t1 = time.monotonic()
            mac = find_plan(list(c.macro.files), [c.inst.path], max_horizon=bound, timeout=left)
            c.stats["plan_macro_s"] = time.monotonic() - t1
            if mac.status == "timeout":
                info["macro"] = _plan_info("timeout", None, None)
                raise _Timeout
            if base.solved:
                assert base.length is not None
                for found in c.plans(c.base, base.length, 1):
                    steps = [(a.name, [str(x) for x in a.arguments]) for _, a in found]
                    for traj in c.run(c.base, steps, goal=True, kind="validate", limit=1):
                        for st in traj:
                            self.add_state(st, "state along the base's plan")
                    if set(c.kept) == set(c.base.actions):
                        ok = c.run(c.macro, steps, goal=True, kind="validate", limit=1)
                        info["base_plan_in_macro_encoding"] = bool(ok)
                        if not ok:
                            self.plan_difference(
                                "the macro encoding rejects the base's optimal plan, although "
                                "it keeps every simple action",
                                found,
                            )
            if not mac.solved:
                info["macro"] = _plan_info(mac.status, None, None)
                if base.solved:
                    self.plan_difference(
                        f"the base has a plan of {base.length} steps, the macro encoding none "
                        f"of at most {bound} steps",
                        [],
                    )
                return
            assert mac.length is not None
            plans = c.plans(c.macro, mac.length, self.o.plans)
            expanded_lengths = []
            for p in plans:
                expanded = self.expand(p)
                if expanded is None:
                    continue
                expanded_lengths.append(len(expanded))
                steps = [(a, args) for a, args, _ in expanded]
                runs = c.run(c.base, steps, goal=True, kind="validate", limit=1)
                if runs:
                    for st in runs[0]:
                        self.add_state(st, "state along an expanded macro plan")
                    continue
                self.plan_failure(expanded, p)
            info["macro"] = _plan_info("solved", mac.length, min(expanded_lengths, default=None))
            info["plans_validated"] = len(plans)
            info["expanded_lengths"] = sorted(set(expanded_lengths))
            if not base.solved and expanded_lengths and min(expanded_lengths) <= bound:
                self.plan_difference(
                    f"the macro encoding has a plan of {min(expanded_lengths)} simple steps, "
                    f"the base none of at most {bound} steps",
                    [],
                )
            info["agree"] = not any(cx.kind == "plan" for cx in self.result.counterexamples)
        finally:
            c.stats["plan_s"] = c.stats.get("plan_s", 0.0) + time.monotonic() - t0

    def expand(self, p: list[tuple[int, clingo.Symbol]]) -> list[tuple[str, list[str], str]] | None:
        """The plan in simple steps, each with the plan step it comes from."""
        maps = {m.name: m for m in self.c.maps}
        times = [k for k, _ in p]
        if len(set(times)) != len(times):
            clash = next(k for k in times if times.count(k) > 1)
            self.plan_difference(
                f"the macro encoding's plan takes two actions at step {clash}", p, "(plan)"
            )
            return None
        out: list[tuple[str, list[str], str]] = []
        for k, a in p:
            m = maps.get(a.name)
            origin = f"step {k}, {a}"
            if m is None:
                out.append((a.name, [str(x) for x in a.arguments], origin))
            else:
                out.extend((b, args, origin) for b, args in _bind(m, a.arguments))
        return out

    def plan_failure(
        self, expanded: list[tuple[str, list[str], str]], p: list[tuple[int, clingo.Symbol]]
    ) -> None:
        """Find the first simple step that the base rejects and report it."""
        c = self.c
        steps = [(a, args) for a, args, _ in expanded]
        before = [r[0] for r in c.run(c.base, [], kind="validate", limit=1)]
        for k in range(1, len(steps) + 1):
            runs = c.run(c.base, steps[:k], kind="validate", limit=1)
            if not runs:
                a, args, origin = expanded[k - 1]
                macro = origin.split(", ", 1)[1].split("(", 1)[0]
                reason = self.why_not((a, args), before[-1:]) if before else ""
                self.plan_difference(
                    f"the base rejects the expanded macro plan at simple step {k}, "
                    f"{_call(a, args)} (from plan {origin})" + (f": {reason}" if reason else ""),
                    p,
                    macro,
                    before[-1] if before else None,
                    k,
                )
                return
            before = [runs[0][-1]]
        self.plan_difference(
            "the expanded macro plan does not reach the goal in the base encoding",
            p,
            "(plan)",
            before[-1] if before else None,
        )

    def plan_difference(
        self,
        reason: str,
        p: list[tuple[int, clingo.Symbol]] | list[dict[str, Any]],
        macro: str = "(plan)",
        state: State | None = None,
        step: int | None = None,
    ) -> None:
        plan = [x if isinstance(x, dict) else _plan_step(x) for x in p]
        cx = Counterexample(
            "plan",
            self.c.inst.path,
            macro,
            (),
            _facts_of(state) if state is not None else (),
            "plan level" + (", the state before the rejected step" if state is not None else ""),
            only_macro=tuple(plan),
            parted=reason,
            parted_step=step,
        )
        self.difference(cx, macro)

    # -- all -----------------------------------------------------------------------------------

    def run(self) -> InstanceResult:
        """Initial states and the walk first (cheap), then the plan level and the states
        along its plans, then the perturbed states."""
        r = self.result
        try:
            initial = self.c.initial_states()
            r.states["initial"] = len(initial)
            for s in initial:
                self.add_state(s, "initial state")
            self.explore(initial)
            self.transitions()
            if self.o.plan_level:
                before = len(self.origin)
                self.plan_level()
                r.states["plans"] = len(self.origin) - before
                self.transitions()
            self.perturb()
            self.transitions()
        except _Timeout:
            r.status = "timeout"
        except _Stop:
            pass
        r.states["total"] = len(self.origin)
        r.states["compared"] = len(self.compared)
        if r.differences:
            r.status = "different"
        r.stats = dict(self.c.stats)
        return r


def _only(table: dict[Key2, set[State]], name: str) -> dict[tuple[clingo.Symbol, ...], set[State]]:
    return {args: v for (n, args), v in table.items() if n == name}


def _key_order(k: Key2) -> tuple[str, list[str]]:
    return (k[0], [str(a) for a in k[1]])


def _state_key(s: State) -> list[str]:
    return sorted(str(a) for a in s)


def _ground_atom(atom: Atom, binding: dict[str, clingo.Symbol]) -> clingo.Symbol | None:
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


def _plan_info(status: str, length: int | None, expanded: int | None) -> dict[str, Any]:
    return {"status": status, "length": length, "expanded": expanded}


def _plan_step(x: tuple[int, clingo.Symbol]) -> dict[str, Any]:
    k, a = x
    return {"step": k, "action": a.name, "args": [_value(v) for v in a.arguments]}


def _check_one(setup: _Setup, instance: str, deadline_left: float | None) -> InstanceResult:
    deadline = None if deadline_left is None else time.monotonic() + deadline_left
    return _InstanceCheck(setup, instance, deadline).run()


def _check_until(setup: _Setup, instance: str, end: float | None) -> InstanceResult:
    """In a worker: the check of one instance, to end by the wall-clock time ``end`` (the
    time left is taken when the instance starts, not when it was queued)."""
    return _check_one(setup, instance, None if end is None else end - time.time())


# ---------------------------------------------------------------------------------------------
# the whole check


def check(
    base: str | Sequence[str],
    macro: str | Sequence[str],
    instances: Sequence[str],
    *,
    spec: str | None = None,
    depth: int = 2,
    max_states: int = 300,
    perturb: int = 0,
    plans: int = 10,
    max_horizon: int | None = None,
    timeout: float | None = None,
    jobs: int = 1,
    max_counterexamples: int = 3,
    fail_fast: bool = False,
    plan_level: bool = True,
    progress: Callable[[InstanceResult], None] | None = None,
) -> EquivalenceReport:
    """Check ``macro`` against ``base`` on ``instances`` (see the module's docstring)."""
    start = time.monotonic()
    if depth < 0 or max_states < 0 or perturb < 0 or plans < 0 or jobs < 1:
        raise InputError("--depth, --states, --perturb and --plans must be >= 0, --jobs >= 1")
    if max_counterexamples < 1:
        raise InputError("--max-counterexamples must be at least 1")
    options = CheckOptions(
        depth,
        max_states,
        perturb,
        plans,
        max_horizon,
        timeout,
        jobs,
        max_counterexamples,
        fail_fast,
        plan_level,
    )
    base_files = (base,) if isinstance(base, str) else tuple(base)
    macro_files = (macro,) if isinstance(macro, str) else tuple(macro)
    files = instance_paths(instances)
    setup = _prepare(base_files, macro_files, files[0], spec, options)
    results: list[InstanceResult] = []

    def left() -> float | None:
        return None if timeout is None else timeout - (time.monotonic() - start)

    if jobs == 1 or len(files) == 1:
        for f in files:
            r = _check_one(setup, f, left())
            results.append(r)
            if progress is not None:
                progress(r)
            if fail_fast and r.differences:
                break
    else:
        # workers that die with this process and are killed, not awaited, on an interrupt
        with worker_pool(min(jobs, len(files))) as pool:
            end = None if timeout is None else time.time() - (time.monotonic() - start) + timeout
            futures = [pool.submit(_check_until, setup, f, end) for f in files]
            for fut in futures:
                r = fut.result()
                results.append(r)
                if progress is not None:
                    progress(r)
    summaries: dict[str, MacroSummary] = {}
    for r in results:
        for name, s in r.summaries.items():
            total = summaries.setdefault(name, MacroSummary(name, s.sequence, s.source, s.kind))
            total.states += s.states
            total.transitions += s.transitions
            total.differences += s.differences
    if not setup.maps:
        raise InputError(
            "the macro encoding has no macros (no %@macro directive; give --spec for a "
            "hand-written one): there is nothing to check",
            SourceLocation(macro_files[0]),
        )
    macro_states = sum(s.transitions for s in summaries.values() if s.kind == "macro")
    if macro_states == 0 and not any(r.differences for r in results):
        raise InputError(
            "no macro transition could be compared on these instances (no state met applies "
            "a macro or its sequence: instances of another domain?)",
            SourceLocation(files[0]),
        )
    counterexamples = [cx for r in results for cx in r.counterexamples]
    return EquivalenceReport(
        base_files,
        macro_files,
        setup.maps,
        results,
        list(summaries.values()),
        counterexamples,
        options,
        time.monotonic() - start,
    )


def _prepare(
    base_files: tuple[str, ...],
    macro_files: tuple[str, ...],
    first_instance: str,
    spec: str | None,
    options: CheckOptions,
) -> _Setup:
    from macrogen.parse import load_domain

    for f in (*base_files, *macro_files):
        if not Path(f).is_file():
            raise InputError("no such encoding", SourceLocation(f))
    domain = load_domain(list(base_files))
    fluents = tuple(_Fluent(f.name, f.arity - 1, f.negated) for f in domain.fluents)
    if not fluents:
        raise InputError("the base encoding has no fluents", SourceLocation(base_files[0]))
    keys = {(f.name, f.arity + 1) for f in fluents}
    base = _read_encoding(base_files, first_instance, keys)
    macro = _read_encoding(macro_files, first_instance, keys)
    maps = _macro_maps(domain, base.actions, macro, spec)
    return _Setup(base, macro, fluents, tuple(maps), tuple(domain.actions), options)
