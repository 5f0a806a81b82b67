"""Suggest macros for an encoding: sequences that recur in solved plans, or chains of its
dependency graph, each composed, sized and ranked (``macrogen suggest``, docs/suggest.md).

From plans, every window of 2..K consecutive steps is a candidate. Its arguments are
canonicalised: each argument value becomes a variable, numbered by first occurrence, and two
arguments share a variable when they hold the same object. Objects are typed (argument types
are inferred from the encoding's rules), so that link 1 and joint 1 are not one object, and
actions whose schema is symmetric in some arguments (``release_links(L1,L2,J,G1,G2)`` is the
same action as ``release_links(L2,L1,J,G2,G1)``) are read in the orientation that shares most
with the rest of the window. So ``changeAngle ; release_links`` of the same two links is one
pattern, whichever link was turned.

From structure alone, candidates are the sequences whose steps are connected by causal links
in the dependency graph, composed with inferred bindings.

Every candidate is composed and emitted as ``macrogen compose`` would (a refused one is
dropped, with the composer's reason); its ground size is the number of parameter tuples that
satisfy its static conditions on an instance (what its choice rule grounds to at a step where
every fluent may hold). The ranking is a documented score (see :func:`suggest`).

>>> domain = load_domain("encodings/base/saes.lp")                          # doctest: +SKIP
>>> plans, _ = read_plans(["plans/"], domain)                               # doctest: +SKIP
>>> result = suggest(domain, plans, ground_on="instance.lp")                # doctest: +SKIP
>>> print(render_spec(result))        # a spec file that macrogen compose reads  # doctest: +SKIP
"""

from __future__ import annotations

import difflib
import itertools
import json
import math
import re
from collections import defaultdict
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import clingo

from macrogen.asp import parse_program
from macrogen.compose import Composition, compose
from macrogen.emit import emit
from macrogen.errors import InputError, MacrogenError, SourceLocation
from macrogen.fileio import read_text, write_atomic
from macrogen.graph import dependency_graph
from macrogen.model import (
    POS,
    WILD,
    ActionSchema,
    Agg,
    Atom,
    BodyLit,
    Choice,
    Cmp,
    CondLit,
    Domain,
    Effect,
    Lit,
    Num,
    Rule,
    Str,
    Sym,
    Term,
    Var,
    map_rule,
    map_terms,
    term_vars,
)
from macrogen.plan import LowerBound, clingo_error, plan
from macrogen.spec import MacroSpec, parse_spec

__all__ = [
    "PLAN_SUFFIXES",
    "RANKINGS",
    "Dropped",
    "PlanTrace",
    "Suggestion",
    "Suggestions",
    "action_symmetries",
    "argument_types",
    "evaluate",
    "instance_files",
    "read_plans",
    "render_spec",
    "solve_plans",
    "static_matches",
    "suggest",
    "to_json",
]

Value = int | str
SimpleStep = tuple[str, tuple[Value, ...]]
PLAN_SUFFIXES = (".json", ".jsonl")
RANKINGS = ("alone", "together")
INSTANCE_SUFFIXES = (".lp", ".asp")
# Prefix of the names candidates carry while they are composed and sized; the final names are
# given by their steps once they are ranked.
_TEMP = "macrogen_suggest__"


# ---------------------------------------------------------------------------------------------
# results


@dataclass(frozen=True)
class PlanTrace:
    """One plan in simple actions (macro steps expanded), and where it came from."""

    source: str
    steps: tuple[SimpleStep, ...]


@dataclass(frozen=True)
class Suggestion:
    """A suggested macro. ``spec`` is one ``macro ... .`` statement of the macro language.

    From plans, ``occurrences`` counts the non-overlapping windows of the plans that the macro
    can replace, ``plans`` the plans holding one, and ``saved`` the steps that replacing them
    would save. From structure, ``links`` counts the preconditions that earlier steps achieve.
    ``ground`` is the estimated number of ground atoms of the macro per time step.
    """

    name: str
    steps: tuple[str, ...]
    spec: str
    score: float
    why: str
    arity: int
    ground: int | None
    occurrences: int | None = None
    plans: int | None = None
    saved: int | None = None
    gain: int | None = None
    links: int | None = None
    bindings: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "steps": list(self.steps),
            "spec": self.spec,
            "score": self.score,
            "why": self.why,
            "name": self.name,
            "arity": self.arity,
            "ground": self.ground,
        }
        for key in ("occurrences", "plans", "saved", "gain", "links"):
            value = getattr(self, key)
            if value is not None:
                out[key] = value
        if self.bindings:
            out["bindings"] = list(self.bindings)
        return out


@dataclass(frozen=True)
class Dropped:
    """A candidate that is not suggested, and why."""

    steps: tuple[str, ...]
    spec: str
    reason: str


@dataclass(frozen=True)
class Suggestions:
    """What :func:`suggest` found: the suggestions best first, and what it dropped.

    ``mode`` is ``plans``, ``structure`` or ``evaluate`` (the macros of a specification scored,
    :func:`evaluate`); ``plans`` and ``steps`` count the plans read and
    their steps; ``base_ground`` is the simple actions' ground size on ``ground_on``.
    """

    mode: str
    encoding: str
    suggestions: tuple[Suggestion, ...]
    dropped: tuple[Dropped, ...]
    max_length: int
    plans: int = 0
    steps: int = 0
    base_ground: int | None = None
    ground_on: str | None = None
    candidates: int = 0
    rank: str = "alone"
    # the steps of the plans rewritten with the suggestions (all of them at once)
    rewritten: int | None = None


# ---------------------------------------------------------------------------------------------
# argument types and symmetries


class _UnionFind:
    def __init__(self) -> None:
        self.parent: dict[Any, Any] = {}

    def find(self, x: Any) -> Any:
        self.parent.setdefault(x, x)
        root = x
        while self.parent[root] != root:
            root = self.parent[root]
        while self.parent[x] != root:
            self.parent[x], x = root, self.parent[x]
        return root

    def union(self, a: Any, b: Any) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[max(ra, rb)] = min(ra, rb)


def _lit_atoms(b: BodyLit | Lit | Cmp) -> Iterator[Atom]:
    if isinstance(b, Lit):
        yield b.atom
    elif isinstance(b, CondLit):
        yield b.lit.atom
        for c in b.condition:
            yield from _lit_atoms(c)
    elif isinstance(b, Agg):
        for e in b.elements:
            if isinstance(e, CondLit):
                yield from _lit_atoms(e)
            else:
                for c in e.condition:
                    yield from _lit_atoms(c)


def _rule_atoms(rule: Rule) -> Iterator[Atom]:
    head = rule.head
    if isinstance(head, Atom):
        yield head
    elif isinstance(head, Choice):
        for e in head.elements:
            yield from _lit_atoms(e)
    for b in rule.body:
        yield from _lit_atoms(b)


def _action_positions(domain: Domain, action: ActionSchema) -> list[tuple[str, int, int]]:
    """The argument position (predicate, arity, index) of each parameter of ``action`` in its
    time-indexed atom."""
    arity = action.arity + 1
    t = domain.time_index(action.name, arity)
    t = action.arity if t is None else t
    return [(action.name, arity, j) for j in range(arity) if j != t]


def argument_types(domain: Domain) -> dict[tuple[str, int], int]:
    """The type of each action argument ``(action, index)``, as a small integer.

    Argument positions of predicates (``connected/2`` first, ``hasAngle/3`` second, ...) are
    joined whenever one rule has one variable at both; two action arguments have one type when
    their positions end up joined. Comparisons and arithmetic join nothing, so that link 1 and
    joint 1 stay apart in the articulated domain.
    """
    uf = _UnionFind()
    for stm in parse_program(domain.files).statements:
        rules = [stm.rule] if stm.rule is not None else list(stm.alternatives)
        for rule in rules:
            at: dict[str, list[tuple[str, int, int]]] = defaultdict(list)
            for atom in _rule_atoms(rule):
                for j, arg in enumerate(atom.args):
                    if isinstance(arg, Var) and not arg.is_wild:
                        at[arg.name].append((atom.pred, len(atom.args), j))
            for positions in at.values():
                for p in positions[1:]:
                    uf.union(positions[0], p)
    roots: dict[Any, int] = {}
    out: dict[tuple[str, int], int] = {}
    for action in domain.actions:
        for i, pos in enumerate(_action_positions(domain, action)):
            out[(action.name, i)] = roots.setdefault(uf.find(pos), len(roots))
    return out


def _schema_key(action: ActionSchema, names: dict[str, Term]) -> frozenset[str]:
    """What ``action`` requires and does, with its parameters renamed by ``names``."""

    def term(t: Term) -> Term:
        return map_terms(t, lambda x: names.get(x.name) if isinstance(x, Var) else None)

    def text(head: Atom | None, body: Iterable[BodyLit]) -> str:
        rule = map_rule(Rule(head, tuple(body)), term)
        return str(Rule(rule.head, tuple(_oriented(b) for b in rule.body)))

    items: set[str] = set()
    items.update("s " + text(None, (s,)) for s in action.static)
    items.update("p " + text(p, ()) for p in action.pre)
    items.update("n " + text(p, ()) for p in action.pre_neg)
    items.update("o " + text(None, (b,)) for b in action.pre_other)
    for tag, effects in (("a", action.add), ("d", action.delete), ("c", action.conditional)):
        items.update(f"{tag} " + text(e.atom, e.condition) for e in effects)
    for c in action.constraints:
        items.add("k " + text(None, c.body))
        items.update("h " + str(map_rule(h, term)) for h in c.helpers)
    return frozenset(items)


_FLIPPED = {">": "<", ">=": "<="}


def _oriented(b: BodyLit) -> BodyLit:
    """A comparison written one way: ``X != Y`` and ``Y != X`` alike, ``>`` as ``<``."""
    if not isinstance(b, Cmp):
        return b
    if b.op in _FLIPPED:
        return Cmp(_FLIPPED[b.op], b.right, b.left)
    if b.op in ("=", "!=") and str(b.right) < str(b.left):
        return Cmp(b.op, b.right, b.left)
    return b


def action_symmetries(
    action: ActionSchema, types: dict[tuple[str, int], int] | None = None
) -> tuple[tuple[int, ...], ...]:
    """The permutations of ``action``'s arguments that leave it the same action.

    A permutation ``s`` is a symmetry when renaming parameter ``i`` to parameter ``s[i]``
    gives the same static conditions, preconditions, effects and constraints (registries
    aside); then ``a(v)`` and ``a(w)`` with ``w[i] = v[s[i]]`` are one transition. Only
    permutations within argument types are tried; the identity comes first.
    """
    n = action.arity
    identity = tuple(range(n))
    classes: dict[int, list[int]] = defaultdict(list)
    for i in range(n):
        classes[types.get((action.name, i), i) if types else 0].append(i)
    groups = [c for c in classes.values() if len(c) > 1]
    if not groups or math.prod(math.factorial(len(c)) for c in groups) > 5040:
        return (identity,)
    # names no encoding can use, so that they never meet an effect's own variables
    base = {p: Var(f"@{i}") for i, p in enumerate(action.params)}
    reference = _schema_key(action, base)
    found = [identity]
    for choice in itertools.product(*(itertools.permutations(c) for c in groups)):
        perm = list(identity)
        for cls, image in zip(groups, choice, strict=True):
            for src, dst in zip(cls, image, strict=True):
                perm[src] = dst
        if tuple(perm) == identity:
            continue
        names = {p: Var(f"@{perm[i]}") for i, p in enumerate(action.params)}
        if _schema_key(action, names) == reference:
            found.append(tuple(perm))
    return tuple(found)


# ---------------------------------------------------------------------------------------------
# reading plans


def _natural(text: str) -> list[tuple[int, int | str]]:
    return [(0, int(tok)) if tok.isdigit() else (1, tok) for tok in re.split(r"(\d+)", text) if tok]


def _files_under(paths: Sequence[str | Path], suffixes: tuple[str, ...], what: str) -> list[Path]:
    out: list[Path] = []
    for p in paths:
        path = Path(p)
        if path.is_dir():
            found = [f for f in path.rglob("*") if f.suffix in suffixes and f.is_file()]
            if not found:
                kinds = ", ".join(f"*{s}" for s in suffixes)
                raise InputError(f"no {what} files ({kinds}) in this directory", _loc(path))
            out.extend(sorted(found, key=lambda f: _natural(str(f.relative_to(path)))))
        elif path.is_file():
            out.append(path)
        else:
            raise InputError("no such file or directory", _loc(path))
    return out


def _loc(p: Path | str, line: int = 0, column: int = 0) -> SourceLocation:
    return SourceLocation(str(p), line, column)


def read_plans(paths: Sequence[str | Path], domain: Domain) -> tuple[list[PlanTrace], list[str]]:
    """The plans of plan files (or directories of them), and notes on what was skipped.

    A file holds ``macrogen plan --json`` output (an object with ``plan``; one that is not
    ``solved`` is skipped), or a plan as a list of steps ``{"step", "action", "args"}``, or a
    list of either; a ``.jsonl`` file holds one per line. Macro steps are replaced by their
    ``expands_to``. Every action must be one of ``domain``'s, with its arity.
    """
    plans: list[PlanTrace] = []
    notes: list[str] = []
    for path in _files_under(paths, PLAN_SUFFIXES, "plan"):
        text = read_text(path, "plan file")
        docs: list[tuple[str, int, Any]] = []
        if path.suffix == ".jsonl":
            for n, line in enumerate(text.splitlines(), start=1):
                if line.strip():
                    docs.append((f"{path}:{n}", n, _json(line, path, n)))
        else:
            docs.append((str(path), 0, _json(text, path, 0)))
        for source, line, data in docs:
            for name, items in _plan_documents(data, source, _loc(path, line), notes):
                plans.append(PlanTrace(name, _read_steps(items, domain, _loc(path, line))))
    return plans, notes


def _json(text: str, path: Path, line: int) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        where = _loc(path, line or err.lineno, err.colno)
        raise InputError(f"not JSON: {err.msg}", where) from None


def _plan_documents(
    data: Any, source: str, where: SourceLocation, notes: list[str]
) -> list[tuple[str, list[Any]]]:
    """The plans of one JSON document, as (name, list of steps)."""

    def one(item: Any, name: str) -> list[tuple[str, list[Any]]]:
        if isinstance(item, dict) and "plan" in item:
            status = item.get("status", "solved")
            if status != "solved":
                notes.append(f"{name}: skipped, its status is {status}")
                return []
            if not isinstance(item["plan"], list):
                raise InputError(f"{name}: 'plan' is not a list of steps", where)
            return [(name, item["plan"])]
        if isinstance(item, list) and all(isinstance(x, dict) and "plan" not in x for x in item):
            return [(name, item)]
        raise InputError(
            'expected a plan: a list of steps {"step", "action", "args"}, or an object '
            'with "plan" (macrogen plan --json)',
            where,
        )

    if (
        isinstance(data, list)
        and data
        and all(isinstance(x, list) or (isinstance(x, dict) and "plan" in x) for x in data)
    ):
        out: list[tuple[str, list[Any]]] = []
        for i, item in enumerate(data):
            out.extend(one(item, f"{source}[{i}]"))
        return out
    return one(data, source)


def _read_steps(items: list[Any], domain: Domain, where: SourceLocation) -> tuple[SimpleStep, ...]:
    rows: list[tuple[int, int, list[SimpleStep]]] = []
    for i, item in enumerate(items, start=1):
        if not isinstance(item, dict) or not isinstance(item.get("action"), str):
            raise InputError(f'step {i}: expected {{"action": NAME, "args": [...]}}', where)
        when = item.get("step", i - 1)
        if not isinstance(when, int) or isinstance(when, bool):
            raise InputError(f"step {i}: 'step' is not an integer", where)
        expands = item.get("expands_to")
        if expands is None:
            simple = [_simple(item, domain, where, f"step {i}")]
        else:
            if not isinstance(expands, list) or not expands:
                raise InputError(f"step {i}: 'expands_to' is not a list of steps", where)
            simple = [
                _simple(x, domain, where, f"step {i} ({item['action']}), part {j}")
                for j, x in enumerate(expands, start=1)
            ]
        rows.append((when, i, simple))
    rows.sort(key=lambda r: (r[0], r[1]))
    return tuple(s for _, _, simple in rows for s in simple)


def _simple(item: Any, domain: Domain, where: SourceLocation, label: str) -> SimpleStep:
    if not isinstance(item, dict) or not isinstance(item.get("action"), str):
        raise InputError(f'{label}: expected {{"action": NAME, "args": [...]}}', where)
    name = item["action"]
    args = item.get("args", [])
    if not isinstance(args, list) or not all(
        isinstance(a, int | str) and not isinstance(a, bool) for a in args
    ):
        raise InputError(f"{label}: 'args' is not a list of numbers and strings", where)
    action = domain.action(name)
    if action is None:
        known = [a.name for a in domain.actions]
        close = difflib.get_close_matches(name, known, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else f" (its actions: {', '.join(known)})"
        raise InputError(f"{label}: unknown action '{name}'{hint}", where)
    if len(args) != action.arity:
        raise InputError(
            f"{label}: {name} takes {action.arity} argument{'s' if action.arity != 1 else ''} "
            f"({','.join(action.params)}), not {len(args)}",
            where,
        )
    return name, tuple(args)


# ---------------------------------------------------------------------------------------------
# solving instances


def instance_files(paths: Sequence[str | Path]) -> list[Path]:
    """Instance files: each path a file, or a directory searched for ``*.lp`` and ``*.asp``."""
    return _files_under(paths, INSTANCE_SUFFIXES, "instance")


def solve_plans(
    encoding_files: Sequence[str],
    instances: Sequence[str | Path],
    *,
    timeout: float | None = 60.0,
    start_horizon: int | str = "auto",
    mode: str = "incremental",
    save_dir: str | Path | None = None,
    on_result: Callable[[str, str], None] | None = None,
    lower_bound: LowerBound | None = None,
) -> tuple[list[PlanTrace], list[str]]:
    """Plan every instance with the encoding (its files read as one program); the solved plans
    and notes on the others. ``save_dir`` keeps each plan as ``macrogen plan --json`` output
    (with the instance and encoding added), named like the instance, for ``--plans`` later."""
    plans: list[PlanTrace] = []
    notes: list[str] = []
    roots = [Path(p) for p in instances]
    for inst in instance_files(instances):
        result = plan(
            list(encoding_files),
            [str(inst)],
            mode=mode,
            timeout=timeout,
            start_horizon=start_horizon,
            lower_bound=lower_bound,
        )
        if on_result is not None:
            on_result(str(inst), result.status)
        if not result.solved:
            why = "no plan up to the bound" if result.status == "no_plan" else "time out"
            notes.append(f"{inst}: not solved ({why})")
            continue
        plans.append(PlanTrace(str(inst), tuple(result.expanded)))
        if save_dir is not None:
            out = Path(save_dir) / _relative(inst, roots).with_suffix(".json")
            try:
                out.parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise InputError(
                    f"cannot create the directory: {exc.strerror}", _loc(out.parent)
                ) from None
            data = {"instance": str(inst), "encoding": list(encoding_files), **result.to_json()}
            write_atomic(out, _plan_json(data))
    return plans, notes


def _plan_json(data: dict[str, Any]) -> str:
    """A plan object as JSON with one step per line."""
    lines = []
    for key, value in data.items():
        if key == "plan":
            steps = ",\n".join(f"  {json.dumps(step)}" for step in value)
            lines.append(f' "plan": [\n{steps}\n ]' if value else ' "plan": []')
        else:
            lines.append(f" {json.dumps(key)}: {json.dumps(value)}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


def _relative(inst: Path, roots: list[Path]) -> Path:
    for root in roots:
        if root.is_dir() and inst.is_relative_to(root):
            return inst.relative_to(root)
    return Path(inst.name)


# ---------------------------------------------------------------------------------------------
# ground size


def _bound_vars(items: Sequence[BodyLit]) -> tuple[list[BodyLit], set[str]]:
    """The literals of ``items`` that a rule body may hold safely, and the variables bound."""
    bound: set[str] = set()
    for b in items:
        if isinstance(b, Lit) and b.sign == POS:
            bound.update(b.vars())
    keep: list[BodyLit] = [b for b in items if isinstance(b, Lit) and b.sign == POS]
    rest = [b for b in items if not (isinstance(b, Lit) and b.sign == POS)]
    changed = True
    while changed:
        changed = False
        for b in list(rest):
            if isinstance(b, Cmp) and b.op == "=":
                sides = ((b.left, b.right), (b.right, b.left))
                for var, other in sides:
                    if isinstance(var, Var) and set(term_vars(other)) <= bound:
                        bound.add(var.name)
                        keep.append(b)
                        rest.remove(b)
                        changed = True
                        break
    for b in rest:
        if isinstance(b, CondLit):
            continue  # dropped: the count is then an upper bound
        if set(b.vars()) <= bound:
            keep.append(b)
    return keep, bound


def static_matches(
    domain: Domain, schemas: Sequence[ActionSchema], instance: str | Path
) -> dict[str, int | None]:
    """Per schema, the number of its parameter tuples that satisfy its static conditions on
    ``instance``: what its choice rule grounds to at a time step where every fluent may hold.

    ``None`` for a schema with a parameter that no static atom bounds. The program grounded is
    the encoding and the instance (its time-indexed part at horizon 1) and one counting rule
    per schema.
    """
    rules: list[str] = []
    counted: dict[str, tuple[str, int]] = {}
    out: dict[str, int | None] = {}
    for k, schema in enumerate(schemas):
        keep, bound = _bound_vars(list(schema.static))
        if not set(schema.params) <= bound:
            out[schema.name] = None
            continue
        pred = f"{_TEMP}count_{k}"
        head = Atom(pred, tuple(Var(p) for p in schema.params))
        rules.append(str(Rule(head, tuple(keep))))
        counted[schema.name] = (pred, len(schema.params))
    if not counted:
        return out
    errors: list[str] = []

    def logger(code: clingo.MessageCode, message: str) -> None:
        if code == clingo.MessageCode.RuntimeError or "error:" in message:
            errors.append(message)

    options = ["-c", f"{domain.horizon}=1"] if domain.horizon else []
    ctl = clingo.Control(options, logger=logger, message_limit=20)
    try:
        for f in domain.files:
            ctl.load(f)
        ctl.load(str(instance))
        ctl.add("base", [], "\n".join(rules))
        ctl.ground([("base", [])])
    except RuntimeError:
        if errors:
            raise clingo_error(errors[0]) from None
        raise InputError("clingo failed to ground the instance", _loc(instance)) from None
    for name, (pred, arity) in counted.items():
        out[name] = sum(1 for _ in ctl.symbolic_atoms.by_signature(pred, arity))
    return out


# ---------------------------------------------------------------------------------------------
# candidates from plans


@dataclass(frozen=True, order=True)
class _Pattern:
    """Steps with the variables of their arguments, numbered by first occurrence."""

    actions: tuple[str, ...]
    args: tuple[tuple[int, ...], ...]

    @property
    def variables(self) -> int:
        return 1 + max((v for a in self.args for v in a), default=-1)

    def positions(self) -> list[list[tuple[int, int]]]:
        out: list[list[tuple[int, int]]] = [[] for _ in range(self.variables)]
        for s, args in enumerate(self.args):
            for j, v in enumerate(args):
                out[v].append((s, j))
        return out


@dataclass(frozen=True)
class _Window:
    plan: int
    start: int
    orientations: tuple[tuple[tuple[Value, ...], ...], ...]
    pattern: _Pattern


def _orientations(
    steps: Sequence[SimpleStep], groups: dict[str, tuple[tuple[int, ...], ...]]
) -> tuple[tuple[tuple[Value, ...], ...], ...]:
    per_step = []
    for action, values in steps:
        seen: dict[tuple[Value, ...], None] = {}
        for perm in groups.get(action, (tuple(range(len(values))),)):
            seen[tuple(values[perm[i]] for i in range(len(values)))] = None
        per_step.append(list(seen))
    return tuple(itertools.product(*per_step))


def _canonical(
    actions: tuple[str, ...],
    orientations: Sequence[tuple[tuple[Value, ...], ...]],
    types: dict[tuple[str, int], int],
) -> _Pattern:
    best: tuple[tuple[int, ...], ...] | None = None
    for o in orientations:
        ids: dict[tuple[int, Value], int] = {}
        args = tuple(
            tuple(ids.setdefault((types[(actions[s], j)], v), len(ids)) for j, v in enumerate(vals))
            for s, vals in enumerate(o)
        )
        if best is None or args < best:
            best = args
    assert best is not None
    return _Pattern(actions, best)


def _meet(patterns: Sequence[_Pattern]) -> _Pattern:
    """The pattern sharing only what every one of ``patterns`` shares."""
    first = patterns[0]
    ids: dict[tuple[int, ...], int] = {}
    args = tuple(
        tuple(
            ids.setdefault(tuple(p.args[s][j] for p in patterns), len(ids))
            for j in range(len(first.args[s]))
        )
        for s in range(len(first.args))
    )
    return _Pattern(first.actions, args)


def _variable_names(pattern: _Pattern, domain: Domain) -> list[str]:
    """A name per variable: the parameter name where it first occurs, made unique."""
    names: list[str] = []
    taken: set[str] = set()
    for positions in pattern.positions():
        s, j = positions[0]
        action = domain.action(pattern.actions[s])
        assert action is not None
        base = action.params[j]
        name = base
        if name in taken:
            name = f"{base}_{s + 1}"
        k = 2
        while name in taken:
            name = f"{base}_{s + 1}_{k}"
            k += 1
        taken.add(name)
        names.append(name)
    return names


def _pattern_spec(name: str, pattern: _Pattern, names: list[str]) -> str:
    steps = " ; ".join(
        f"{a}({','.join(names[v] for v in args)})" if args else a
        for a, args in zip(pattern.actions, pattern.args, strict=True)
    )
    head = f"{name}({','.join(names)})" if names else name
    return f"macro {head} = {steps}."


def _order_key(v: Value) -> tuple[int, int | str]:
    return (0, v) if isinstance(v, int) else (1, v)


def _term_value(t: Term, binding: dict[str, Value]) -> Value | None:
    if isinstance(t, Var):
        return binding.get(t.name)
    if isinstance(t, Num):
        return t.value
    if isinstance(t, Sym):
        return t.name
    if isinstance(t, Str):
        return t.value
    return None


def _holds(c: Cmp, binding: dict[str, Value]) -> bool:
    """Whether comparison ``c`` holds under ``binding`` (True when it cannot be evaluated)."""
    x, y = _term_value(c.left, binding), _term_value(c.right, binding)
    if x is None or y is None:
        return True
    kx, ky = _order_key(x), _order_key(y)
    return {
        "=": kx == ky,
        "!=": kx != ky,
        "<": kx < ky,
        "<=": kx <= ky,
        ">": kx > ky,
        ">=": kx >= ky,
    }[c.op]


class _Matcher:
    """Which windows a candidate can replace: its sharing holds in some orientation, and so do
    the comparisons of the composed macro (``take ; take`` needs other grippers)."""

    def __init__(self, pattern: _Pattern, names: list[str], checks: Sequence[Cmp]) -> None:
        self.positions = pattern.positions()
        self.names = names
        self.checks = list(checks)

    def __call__(self, window: _Window) -> bool:
        for o in window.orientations:
            binding: dict[str, Value] = {}
            ok = True
            for name, positions in zip(self.names, self.positions, strict=True):
                s, j = positions[0]
                value = o[s][j]
                if any(o[s2][j2] != value for s2, j2 in positions[1:]):
                    ok = False
                    break
                binding[name] = value
            if ok and all(_holds(c, binding) for c in self.checks):
                return True
        return False


# ---------------------------------------------------------------------------------------------
# candidates from structure


def _subst_atom(atom: Atom, sub: dict[str, Term]) -> Atom:
    return atom.with_args(
        map_terms(a, lambda x: sub.get(x.name) if isinstance(x, Var) else None) for a in atom.args
    )


@dataclass(frozen=True)
class _BoundStep:
    action: str
    pre: tuple[Atom, ...]
    pre_neg: tuple[Atom, ...]
    add: tuple[Atom, ...]
    delete: tuple[Atom, ...]


def _bind_step(action: ActionSchema, args: Sequence[Term], index: int) -> _BoundStep:
    sub: dict[str, Term] = dict(zip(action.params, args, strict=True))

    def local(a: Atom) -> Atom:
        inner: dict[str, Term] = {v: Var(f"{v}_s{index}") for v in a.vars() if v not in sub}
        return _subst_atom(a, {**sub, **inner})

    def plain(effects: Iterable[Effect]) -> tuple[Atom, ...]:
        return tuple(local(e.atom) for e in effects if not e.condition)

    return _BoundStep(
        action.name,
        tuple(local(a) for a in action.pre),
        tuple(local(a) for a in action.pre_neg),
        plain(action.add),
        tuple(local(e.atom) for e in action.delete if not e.condition),
    )


def _covers(general: Atom, atom: Atom) -> bool:
    """``general`` is certainly ``atom`` (or stands for it with wildcards)."""
    if (general.pred, len(general.args), general.neg) != (atom.pred, len(atom.args), atom.neg):
        return False
    return all(x == y or WILD in (x, y) for x, y in zip(general.args, atom.args, strict=True))


def _causal_links(steps: Sequence[_BoundStep]) -> list[tuple[int, int, str]]:
    """(earlier, later, text): a precondition of a later step that an earlier one achieves
    (adds it, or deletes what it needs absent) and no step in between undoes."""
    links: list[tuple[int, int, str]] = []
    for k, step in enumerate(steps):
        for p in step.pre:
            for j in range(k - 1, -1, -1):
                if p in steps[j].add:
                    links.append((j, k, f"{steps[j].action} adds {p} for {step.action}"))
                    break
                if any(_covers(d, p) for d in steps[j].delete):
                    break
        for p in step.pre_neg:
            for j in range(k - 1, -1, -1):
                if p in steps[j].add:
                    break
                if any(_covers(d, p) for d in steps[j].delete):
                    text = f"{steps[j].action} deletes {p} for {step.action}"
                    links.append((j, k, text))
                    break
    return links


def _undoes(first: _BoundStep, second: _BoundStep) -> bool:
    """``second`` restores the state before ``first``: it adds back every precondition that
    ``first`` deletes and deletes every atom ``first`` adds."""
    consumed = [p for p in first.pre if any(_covers(d, p) for d in first.delete)]
    if not consumed and not first.add:
        return False
    return all(p in second.add for p in consumed) and all(
        any(_covers(d, a) for d in second.delete) for a in first.add
    )


def _connected(n: int, links: Iterable[tuple[int, int, str]]) -> bool:
    uf = _UnionFind()
    for j, k, _ in links:
        uf.union(j, k)
    return len({uf.find(i) for i in range(n)}) == 1


def _graph_chains(domain: Domain, max_length: int) -> list[tuple[str, ...]]:
    """Sequences of 2..max_length actions whose steps the dependency graph connects: joined
    into one by the pairs of steps where the earlier one adds what the later one needs."""
    graph = dependency_graph(domain)
    names = [a.name for a in domain.actions]

    def achieves(a: str, b: str) -> bool:
        return graph.has_edge(a, b) and bool(graph.edges[a, b].get("achieves"))

    out: list[tuple[str, ...]] = []

    def components(seq: list[str]) -> int:
        uf = _UnionFind()
        for j, k in itertools.combinations(range(len(seq)), 2):
            if achieves(seq[j], seq[k]):
                uf.union(j, k)
        return len({uf.find(i) for i in range(len(seq))})

    def extend(seq: list[str]) -> None:
        if len(seq) >= 2 and components(seq) == 1:
            out.append(tuple(seq))
        if len(seq) == max_length:
            return
        for n in names:
            nxt = [*seq, n]
            # each step left to add can join at most one component to the rest
            if components(nxt) - 1 <= max_length - len(nxt):
                extend(nxt)

    extend([])
    return out


def _spec_arg(t: Term) -> bool:
    return isinstance(t, Var | Num | Str) or (isinstance(t, Sym) and t.name[:1].islower())


# ---------------------------------------------------------------------------------------------
# suggest


@dataclass
class _Candidate:
    actions: tuple[str, ...]
    spec: MacroSpec
    text: str
    pattern: _Pattern | None = None
    names: list[str] | None = None
    comp: Composition | None = None
    ground: int | None = None
    links: list[tuple[int, int, str]] | None = None
    # plan index -> starts of the windows the candidate can replace
    starts: dict[int, set[int]] = field(default_factory=dict)
    occurrences: int = 0
    score: float = 0.0
    gain: int | None = None  # steps saved on top of the suggestions ranked above

    @property
    def arity(self) -> int:
        assert self.comp is not None
        return len(self.comp.macro.schema.params)

    @property
    def saved(self) -> int:
        return self.occurrences * (len(self.actions) - 1)

    @property
    def plans(self) -> int:
        return sum(1 for s in self.starts.values() if s)

    @property
    def shown(self) -> str:
        return self.text.replace(self.spec.name, "m", 1)


def suggest(
    domain: Domain,
    plans: Sequence[PlanTrace] | None,
    *,
    max_length: int = 3,
    max_arity: int | None = None,
    min_count: int = 2,
    top: int | None = 10,
    ground_on: str | Path | None = None,
    rank: str = "alone",
) -> Suggestions:
    """Suggest macros for ``domain``: from ``plans`` when given, else from its structure.

    From plans, ``score = 100 * saved / steps / log2(2 + ground / base)``: ``saved`` is what
    replacing the candidate's non-overlapping occurrences by one step each saves, ``steps``
    all steps of the plans, ``ground`` the candidate's static matches and ``base`` those of
    all simple actions together on ``ground_on`` (without an instance the divisor is 1).
    With ``rank="together"``, ``saved`` is what the candidate saves on top of the
    suggestions ranked above it (plans rewritten with the fewest steps), so that the top N
    form a set. Candidates occurring fewer than ``min_count`` times are left out.

    From structure, ``score = links / log2(2 + ground / base)``, ``links`` the preconditions
    of its steps that earlier steps achieve; a chain whose steps are not all connected by
    such links after binding, or with a step undone by the next one, is left out.

    Either way a candidate with more than ``max_arity`` parameters, refused by the composer,
    or dominated (same steps, no more occurrences or links, no smaller ground size or arity
    than another) is dropped, with the reason in :attr:`Suggestions.dropped`.
    """
    if max_length < 2:
        raise InputError(f"--max-length must be at least 2, not {max_length}")
    if max_arity is not None and max_arity < 0:
        raise InputError(f"--max-arity must not be negative, not {max_arity}")
    if min_count < 1:
        raise InputError(f"--min-count must be at least 1, not {min_count}")
    if top is not None and top < 1:
        raise InputError(f"--top must be at least 1, not {top}")
    if rank not in RANKINGS:
        raise InputError(f"unknown ranking '{rank}' (expected one of {', '.join(RANKINGS)})")
    if plans is not None and not plans:
        raise InputError("no plans to learn from")
    dropped: list[Dropped] = []
    if plans is None:
        candidates = _structure_candidates(domain, max_length)
        n_candidates = len(candidates)
        candidates = _composed(domain, candidates, max_arity, dropped)
        candidates = _linked(domain, candidates, dropped)
    else:
        windows = _windows(domain, plans, max_length)
        candidates = _plan_candidates(domain, windows)
        n_candidates = len(candidates)
        candidates = _frequent(candidates, windows, min_count, [], dropped)
        candidates = _composed(domain, candidates, max_arity, dropped)
        # again with the comparisons of the composed macros (take ; take: other grippers)
        candidates = _frequent(candidates, windows, min_count, None, dropped)
    base_ground = _ground_sizes(domain, candidates, ground_on)
    if ground_on is not None:
        if plans is None:
            # a chain that grounds to nothing never applies there; a pattern seen in plans
            # does apply, only on other instances
            for c in candidates:
                if c.ground == 0:
                    reason = f"grounds to nothing on {ground_on} (its static conditions never hold)"
                    dropped.append(Dropped(c.actions, c.shown, reason))
            candidates = [c for c in candidates if c.ground != 0]
    steps_total = sum(len(p.steps) for p in plans) if plans is not None else 0
    for c in candidates:
        c.score = _score(c, c.saved if plans is not None else 0, steps_total, base_ground)
    candidates = _undominated(candidates, plans is not None, dropped)
    candidates.sort(key=_order)
    if plans is not None and rank == "together":
        chosen = _together(candidates, plans, steps_total, base_ground, top, dropped)
    else:
        chosen = candidates if top is None else candidates[:top]
    rewritten = _rewritten(plans, chosen) if plans is not None else None
    taken: set[str] = {a.name for a in domain.actions}
    out = [
        _suggestion(c, _unique_name("_".join(c.actions), taken), steps_total, base_ground, plans)
        for c in chosen
    ]
    return Suggestions(
        mode="structure" if plans is None else "plans",
        encoding=", ".join(domain.files),
        suggestions=tuple(out),
        dropped=tuple(dropped),
        max_length=max_length,
        plans=len(plans) if plans is not None else 0,
        steps=steps_total,
        base_ground=base_ground,
        ground_on=None if ground_on is None else str(ground_on),
        candidates=n_candidates,
        rank=rank if plans is not None else "alone",
        rewritten=rewritten,
    )


def evaluate(
    domain: Domain,
    plans: Sequence[PlanTrace],
    specs: Sequence[MacroSpec],
    *,
    ground_on: str | Path | None = None,
) -> Suggestions:
    """Score the macros of a specification on ``plans`` as :func:`suggest` scores its
    candidates (``rank="alone"``), in the specification's order, with the plans' rewritten
    length when all of them are used. A macro whose steps have arguments other than variables
    is not matched against plans, and is left out."""
    if not plans:
        raise InputError("no plans to learn from")
    table = {s.name: s for s in specs}
    dropped: list[Dropped] = []
    candidates: list[_Candidate] = []
    for spec in specs:
        comp = compose(domain, spec, table)
        steps = comp.macro.steps
        text = comp.macro.spec_text()
        actions = tuple(s.action for s in steps)
        if not all(isinstance(a, Var) for s in steps for a in s.args):
            reason = "its steps have constant arguments, which are not matched against plans"
            dropped.append(Dropped(actions, text, reason))
            continue
        ids: dict[str, int] = {}
        args = tuple(
            tuple(ids.setdefault(a.name, len(ids)) for a in s.args if isinstance(a, Var))
            for s in steps
        )
        c = _Candidate(actions, spec, text, _Pattern(actions, args), list(ids), comp)
        candidates.append(c)
    longest = max((len(c.actions) for c in candidates), default=2)
    windows = _windows(domain, plans, max(2, longest))
    candidates = _frequent(candidates, windows, 0, None, dropped)
    base_ground = _ground_sizes(domain, candidates, ground_on)
    steps_total = sum(len(p.steps) for p in plans)
    for c in candidates:
        c.score = _score(c, c.saved, steps_total, base_ground)
    out = [_suggestion(c, c.spec.name, steps_total, base_ground, plans) for c in candidates]
    return Suggestions(
        mode="evaluate",
        encoding=", ".join(domain.files),
        suggestions=tuple(out),
        dropped=tuple(dropped),
        max_length=max(2, longest),
        plans=len(plans),
        steps=steps_total,
        base_ground=base_ground,
        ground_on=None if ground_on is None else str(ground_on),
        candidates=len(specs),
        rewritten=_rewritten(plans, candidates),
    )


def _ground_sizes(
    domain: Domain, candidates: list[_Candidate], ground_on: str | Path | None
) -> int | None:
    """Set each candidate's ground size on ``ground_on``; the simple actions' total."""
    if ground_on is None:
        return None
    schemas = [c.comp.macro.schema for c in candidates if c.comp is not None]
    sizes = static_matches(domain, [*domain.actions, *schemas], ground_on)
    for c in candidates:
        assert c.comp is not None
        c.ground = sizes.get(c.comp.macro.name)
    simple = [sizes.get(a.name) for a in domain.actions]
    if any(s is None for s in simple):
        return None
    return sum(s for s in simple if s is not None)


def _rewritten(plans: Sequence[PlanTrace], chosen: Sequence[_Candidate]) -> int:
    """The steps of ``plans`` rewritten in the fewest steps with every one of ``chosen``."""
    return sum(
        _compressed(len(p.steps), [(len(c.actions), c.starts.get(pi, set())) for c in chosen])
        for pi, p in enumerate(plans)
    )


def _order(c: _Candidate) -> tuple[float, int, int, str]:
    return (-c.score, len(c.actions), c.arity, c.text)


def _unique_name(base: str, taken: set[str]) -> str:
    name = base
    k = 2
    while name in taken:
        name = f"{base}_{k}"
        k += 1
    taken.add(name)
    return name


def _temp_spec(text: str) -> MacroSpec:
    (spec,) = parse_spec(text, "<suggestion>")
    return spec


def _windows(
    domain: Domain, plans: Sequence[PlanTrace], max_length: int
) -> dict[tuple[str, ...], list[_Window]]:
    """Every window of 2..max_length steps of the plans, by its actions, in plan order."""
    types = argument_types(domain)
    groups = {a.name: action_symmetries(a, types) for a in domain.actions}
    out: dict[tuple[str, ...], list[_Window]] = defaultdict(list)
    for pi, p in enumerate(plans):
        for k in range(2, max_length + 1):
            for i in range(len(p.steps) - k + 1):
                steps = p.steps[i : i + k]
                actions = tuple(a for a, _ in steps)
                orientations = _orientations(steps, groups)
                pattern = _canonical(actions, orientations, types)
                out[actions].append(_Window(pi, i, orientations, pattern))
    return out


def _plan_candidates(
    domain: Domain, windows: dict[tuple[str, ...], list[_Window]]
) -> list[_Candidate]:
    """A candidate per argument-sharing pattern seen, and per sequence of actions seen with
    several patterns, the pattern sharing only what all of them share."""
    out: list[_Candidate] = []
    for actions, ws in windows.items():
        patterns = sorted({w.pattern for w in ws})
        if len(patterns) > 1:
            meet = _meet(patterns)
            if meet not in patterns:
                patterns.append(meet)
        for pattern in patterns:
            names = _variable_names(pattern, domain)
            text = _pattern_spec(f"{_TEMP}{len(out)}", pattern, names)
            out.append(_Candidate(actions, _temp_spec(text), text, pattern, names))
    return out


def _frequent(
    candidates: list[_Candidate],
    windows: dict[tuple[str, ...], list[_Window]],
    min_count: int,
    checks: list[Cmp] | None,
    dropped: list[Dropped],
) -> list[_Candidate]:
    """Find where each candidate occurs (with ``checks``, or the comparisons of its composed
    macro when None); keep those occurring at least ``min_count`` times."""
    kept: list[_Candidate] = []
    for c in candidates:
        assert c.pattern is not None and c.names is not None
        if checks is None:
            assert c.comp is not None
            mine = [s for s in c.comp.macro.schema.static if isinstance(s, Cmp)]
        else:
            mine = checks
        match = _Matcher(c.pattern, c.names, mine)
        starts: dict[int, set[int]] = defaultdict(set)
        for w in windows[c.actions]:
            if match(w):
                starts[w.plan].add(w.start)
        c.starts = dict(starts)
        c.occurrences = sum(_non_overlapping(s, len(c.actions)) for s in c.starts.values())
        if c.occurrences < min_count:
            n = c.occurrences
            reason = f"{n} occurrence{'s' if n != 1 else ''}, fewer than --min-count {min_count}"
            dropped.append(Dropped(c.actions, c.shown, reason))
            continue
        kept.append(c)
    return kept


def _non_overlapping(starts: set[int], k: int) -> int:
    """Windows of ``k`` steps at ``starts`` that can be replaced at once (greedily from the
    left, which is optimal for windows of one length)."""
    n, end = 0, -1
    for s in sorted(starts):
        if s >= end:
            n, end = n + 1, s + k
    return n


def _structure_candidates(domain: Domain, max_length: int) -> list[_Candidate]:
    out: list[_Candidate] = []
    for actions in _graph_chains(domain, max_length):
        text = f"macro {_TEMP}{len(out)} = {' ; '.join(actions)}."
        out.append(_Candidate(actions, _temp_spec(text), text))
    return out


def _composed(
    domain: Domain,
    candidates: list[_Candidate],
    max_arity: int | None,
    dropped: list[Dropped],
) -> list[_Candidate]:
    """Compose each candidate and emit them as ``macrogen compose`` would; drop the refused."""
    kept: list[_Candidate] = []
    for c in candidates:
        try:
            c.comp = compose(domain, c.spec)
        except MacrogenError as err:
            message = re.sub(rf"'?{_TEMP}\d+'?", "'m'", err.message)
            dropped.append(Dropped(c.actions, c.shown, f"refused by the composer: {message}"))
            continue
        if c.pattern is None:
            c.text = _explicit(c.comp)
        if max_arity is not None and c.arity > max_arity:
            reason = f"arity {c.arity}, above --max-arity {max_arity}"
            dropped.append(Dropped(c.actions, c.shown, reason))
            continue
        kept.append(c)
    try:
        emit(domain, [c.comp for c in kept if c.comp is not None])
        return kept
    except MacrogenError:
        pass
    alone: list[_Candidate] = []
    for c in kept:
        assert c.comp is not None
        try:
            emit(domain, [c.comp])
        except MacrogenError as err:
            message = re.sub(rf"'?{_TEMP}\d+'?", "'m'", err.message)
            dropped.append(Dropped(c.actions, c.shown, f"cannot be emitted: {message}"))
            continue
        alone.append(c)
    return alone


def _explicit(comp: Composition) -> str:
    """The composed macro as a spec with its bindings written out (when the macro language can
    write its arguments), else with the steps alone, whose bindings compose infers again."""
    macro = comp.macro
    if all(_spec_arg(a) for s in macro.steps for a in s.args):
        return macro.spec_text()
    return f"macro {macro.name} = {' ; '.join(s.action for s in macro.steps)}."


def _linked(
    domain: Domain, candidates: list[_Candidate], dropped: list[Dropped]
) -> list[_Candidate]:
    kept: list[_Candidate] = []
    for c in candidates:
        assert c.comp is not None
        bound = []
        for i, s in enumerate(c.comp.macro.steps, start=1):
            action = domain.action(s.action)
            assert action is not None
            bound.append(_bind_step(action, s.args, i))
        undo = next(((a, b) for a, b in itertools.pairwise(bound) if _undoes(a, b)), None)
        if undo is not None:
            reason = f"{undo[1].action} undoes {undo[0].action} (it restores what that changes)"
            dropped.append(Dropped(c.actions, c.shown, reason))
            continue
        links = _causal_links(bound)
        if not _connected(len(bound), links):
            reason = "after binding, its steps are not all connected by causal links"
            dropped.append(Dropped(c.actions, c.shown, reason))
            continue
        c.links = links
        kept.append(c)
    return kept


def _divisor(ground: int | None, base: int | None) -> float:
    if ground is None or not base:
        return 1.0
    return math.log2(2 + ground / base)


def _link_weight(c: _Candidate) -> float:
    """Causal links, those between two steps of one action (``go ; go``) counting half: a
    repetition often does what one step could, or is better left to the planner's search."""
    assert c.comp is not None
    actions = [s.action for s in c.comp.macro.steps]
    return sum(1.0 if actions[j] != actions[k] else 0.5 for j, k, _ in c.links or ())


def _score(c: _Candidate, saved: int, steps_total: int, base: int | None) -> float:
    if c.links is not None:
        return round(_link_weight(c) / _divisor(c.ground, base), 3)
    if not steps_total:
        return 0.0
    return round(100 * saved / steps_total / _divisor(c.ground, base), 3)


def _undominated(
    candidates: list[_Candidate], from_plans: bool, dropped: list[Dropped]
) -> list[_Candidate]:
    def merit(c: _Candidate) -> tuple[float, float, float]:
        gain = c.occurrences if from_plans else len(c.links or ())
        ground = math.inf if c.ground is None else c.ground
        return (gain, -ground, -c.arity)

    by_actions: dict[tuple[str, ...], list[_Candidate]] = defaultdict(list)
    for c in candidates:
        by_actions[c.actions].append(c)
    kept: list[_Candidate] = []
    for c in candidates:
        mine = merit(c)
        better = next(
            (
                d
                for d in by_actions[c.actions]
                if d is not c
                and merit(d) != mine
                and all(x >= y for x, y in zip(merit(d), mine, strict=True))
            ),
            None,
        )
        if better is not None:
            dropped.append(Dropped(c.actions, c.shown, f"dominated by {better.shown}"))
            continue
        kept.append(c)
    return kept


def _compressed(n: int, macros: Sequence[tuple[int, set[int]]]) -> int:
    """The fewest steps of a plan of ``n`` steps with macros ``(length, starts)`` replacing
    the windows where they occur."""
    f = [0] * (n + 1)
    for i in range(n - 1, -1, -1):
        best = f[i + 1] + 1
        for k, starts in macros:
            if i in starts and f[i + k] + 1 < best:
                best = f[i + k] + 1
        f[i] = best
    return f[0]


def _together(
    candidates: list[_Candidate],
    plans: Sequence[PlanTrace],
    steps_total: int,
    base: int | None,
    top: int | None,
    dropped: list[Dropped],
) -> list[_Candidate]:
    """Rank greedily by what each candidate saves on top of those ranked above it."""
    chosen: list[_Candidate] = []
    current = [len(p.steps) for p in plans]
    remaining = list(candidates)
    while remaining and (top is None or len(chosen) < top):
        best: tuple[tuple[float, int, int, str], _Candidate, dict[int, int]] | None = None
        for c in remaining:
            lengths: dict[int, int] = {}
            for pi, starts in c.starts.items():
                macros = [(len(d.actions), d.starts.get(pi, set())) for d in chosen]
                macros.append((len(c.actions), starts))
                lengths[pi] = _compressed(len(plans[pi].steps), macros)
            c.gain = sum(current[pi] - n for pi, n in lengths.items())
            key = (-_score(c, c.gain, steps_total, base), len(c.actions), c.arity, c.text)
            if best is None or key < best[0]:
                best = (key, c, lengths)
        assert best is not None
        _, pick, lengths = best
        if pick.gain is None or pick.gain <= 0:
            break
        remaining.remove(pick)
        pick.score = _score(pick, pick.gain, steps_total, base)
        for pi, n in lengths.items():
            current[pi] = n
        chosen.append(pick)
    for c in remaining:
        if c.gain is not None and c.gain <= 0:
            reason = "saves no step on top of the suggestions ranked above it"
            dropped.append(Dropped(c.actions, c.shown, reason))
    return chosen


def _suggestion(
    c: _Candidate,
    name: str,
    steps_total: int,
    base: int | None,
    plans: Sequence[PlanTrace] | None,
) -> Suggestion:
    assert c.comp is not None
    spec = c.text.replace(c.spec.name, name, 1)
    parts: list[str] = []
    if plans is not None:
        share = 100 * c.saved / steps_total if steps_total else 0.0
        part = (
            f"{c.occurrences} occurrences in {c.plans} of {len(plans)} plans, saving {c.saved} "
            f"of {steps_total} steps ({share:.1f}%)"
        )
        if c.gain is not None:
            part += f", {c.gain} on top of the suggestions above"
        parts.append(part)
    else:
        links = c.links or []
        shown = "; ".join(t for _, _, t in links)
        n = len(links)
        parts.append(f"{n} precondition{'s' if n != 1 else ''} achieved within ({shown})")
    parts.append(f"arity {c.arity}")
    if c.ground is None:
        parts.append("ground size not estimated")
    elif base:
        parts.append(f"ground {c.ground} per step ({c.ground / base:.2f}x the simple actions')")
    else:
        parts.append(f"ground {c.ground} per step")
    return Suggestion(
        name=name,
        steps=c.actions,
        spec=spec,
        score=c.score,
        why="; ".join(parts),
        arity=c.arity,
        ground=c.ground,
        occurrences=c.occurrences if plans is not None else None,
        plans=c.plans if plans is not None else None,
        saved=c.saved if plans is not None else None,
        gain=c.gain,
        links=len(c.links or []) if plans is None else None,
        bindings=c.comp.macro.notes if plans is None else (),
    )


# ---------------------------------------------------------------------------------------------
# output


def _wrapped(spec: str, width: int = 100) -> str:
    if len(spec) <= width:
        return spec
    head, _, body = spec.partition(" = ")
    steps = body.split(" ; ")
    lines = [f"{head} ="]
    for i, s in enumerate(steps):
        lines.append(f"    {s}{' ;' if i < len(steps) - 1 else ''}")
    return "\n".join(lines)


def render_spec(result: Suggestions) -> str:
    """The suggestions as a spec file: a comment per suggestion saying why, then its macro."""
    if result.mode == "evaluate":
        lines = [f"% Macros scored by `macrogen suggest --evaluate` for {result.encoding}"]
    else:
        lines = [f"% Macros suggested by `macrogen suggest` for {result.encoding}"]
    if result.mode in ("plans", "evaluate"):
        what = "on top of the suggestions above" if result.rank == "together" else "alone"
        lines.append(
            f"% from {result.plans} plan{'s' if result.plans != 1 else ''} ({result.steps} "
            f"steps): windows of 2 to {result.max_length} steps, counted with their argument "
            "sharing"
        )
        lines.append(
            f"% score = 100 * steps saved ({what}) / all steps / log2(2 + ground / simple ground)"
        )
    else:
        lines.append(
            f"% from the dependency graph: chains of 2 to {result.max_length} steps connected "
            "by causal links, bindings inferred"
        )
        lines.append("% score = preconditions achieved within / log2(2 + ground / simple ground)")
    if result.ground_on is not None and result.base_ground is not None:
        lines.append(
            f"% ground: parameter tuples meeting the static conditions on {result.ground_on} "
            f"(the simple actions: {result.base_ground})"
        )
    elif result.ground_on is not None:
        lines.append(
            f"% ground size not estimated on {result.ground_on}: a simple action has a "
            "parameter that no static atom bounds"
        )
    else:
        lines.append("% ground size not estimated (no instance to ground on: --ground-on)")
    if result.mode == "evaluate":
        lines.append(f"% {len(result.suggestions)} of {result.candidates} macros scored")
    else:
        lines.append(
            f"% {len(result.suggestions)} suggested of {result.candidates} candidates "
            f"({len(result.dropped)} dropped)"
        )
    if result.rewritten is not None and result.steps:
        n = len(result.suggestions)
        lines.append(
            f"% with {'these' if n != 1 else 'this'} {n} macro{'s' if n != 1 else ''} the plans "
            f"take {result.rewritten} steps instead of {result.steps} "
            f"({100 * result.rewritten / result.steps:.1f}%)"
        )
    for i, s in enumerate(result.suggestions, start=1):
        lines.append("")
        lines.append(f"% {i}. score {s.score:g}: {s.why}")
        lines.extend(_wrapped(s.spec).splitlines())
    return "\n".join(lines) + "\n"


def to_json(result: Suggestions) -> list[dict[str, Any]]:
    """The suggestions, best first, as JSON values."""
    return [s.to_json() for s in result.suggestions]
