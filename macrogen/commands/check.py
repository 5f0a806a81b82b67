"""``macrogen check``: is a macro encoding equivalent to its base encoding?

Exit status: 0 PROVED (the symbolic check proves every macro, for all instances, and the
instances show no difference), 1 NOT EQUIVALENT (a difference on a reachable state or at the
plan level), 2 bad input, 3 time out (not proved, no difference found before the time ran
out), 4 EQUIVALENT ON REACHABLE STATES (not proved; no difference on the reachable states
compared, all of them or a sample, as the text says). With ``--mutants``: 0 when the
unmutated encoding is not NOT EQUIVALENT and every valid mutant is killed or proved
equivalent, 1 otherwise, 3 when a run timed out.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any

from macrogen.asp.intervals import TooManyAtoms
from macrogen.check import (
    Counterexample,
    EquivalenceReport,
    InstanceResult,
    PlanCounterexample,
    check,
    instance_paths,
)
from macrogen.check.proof import ProofReport, ProofStatus
from macrogen.check.report import Verdict
from macrogen.commands._limits import (
    refuse_huge_horizon,
    refuse_huge_intervals,
    refuse_wrapped_integers,
)
from macrogen.commands._options import MAX_HORIZON, integer, seconds
from macrogen.compose import compose_all
from macrogen.errors import InputError, MacrogenError, SourceLocation, SpecError
from macrogen.model import term_vars
from macrogen.mutants import OPERATORS, MutantResult, SweepResult, sweep
from macrogen.parse import load_domain
from macrogen.plan import load_program
from macrogen.spec import MacroSpec, read_spec

__all__ = ["register", "render", "render_sweep", "run"]

_COUNT = integer(0, 10**9)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "check",
        help="check a macro encoding against its base encoding on instances",
        description="A symbolic check per macro (its rule against the composition of its "
        "sequence, for all instances), transition equivalence per macro on instances (from "
        "every state met: initial states, states along plans, a breadth-first walk of the base "
        "encoding, optionally perturbed states and states targeted at the literals that differ, "
        "one macro step has the successors of its sequence of simple steps, argument for "
        "argument) and plan level per instance (expanded macro plans are base plans, both "
        "agree on solvability within the bound, optimal lengths side by side). Exit status: "
        "0 PROVED, 1 NOT EQUIVALENT, 2 bad input, 3 time out, 4 EQUIVALENT ON REACHABLE "
        "STATES (not proved).",
    )
    p.add_argument("base", help="the base encoding (one-shot), or a PDDL domain (docs/pddl.md)")
    p.add_argument(
        "macro", help="the macro encoding (one-shot), or a PDDL macro domain that compose wrote"
    )
    p.add_argument(
        "--instances",
        nargs="+",
        required=True,
        metavar="PATH",
        help="instance files, or directories searched for *.lp (PDDL problem files, or "
        "directories of them, with a PDDL base domain)",
    )
    p.add_argument(
        "--spec",
        metavar="SPEC",
        help="the macro spec saying which sequence each macro stands for (a spec macro's name "
        "is the macro action's, its head gives the argument order); default: the macro "
        "encoding's %%@macro directives, else the sequence a macro's name says",
    )
    _exploration(p)
    _limits_and_output(p)
    p.set_defaults(run=run)


def _exploration(p: argparse.ArgumentParser) -> None:
    """What the instance checks explore."""
    p.add_argument(
        "--depth",
        default="2",
        metavar="K|all",
        help="walk depth (default 2); 'all': walk until no state is new or --states are met, "
        "which compares every reachable state when there are at most that many",
    )
    p.add_argument(
        "--states",
        type=_COUNT,
        default=300,
        metavar="N",
        help="at most N states from the walk per instance (default 300)",
    )
    p.add_argument(
        "--perturb",
        type=_COUNT,
        default=0,
        metavar="M",
        help="also M states one fluent atom away from the explored ones, per instance (default 0)",
    )
    p.add_argument(
        "--targets",
        type=int,
        default=20,
        metavar="N",
        help="also up to N states per literal that the symbolic check finds different, made "
        "from the explored ones so that the literal differs (default 20)",
    )
    p.add_argument(
        "--plans",
        type=_COUNT,
        default=10,
        metavar="P",
        help="validate up to P optimal plans of the macro encoding per instance (default 10)",
    )
    p.add_argument(
        "--max-horizon",
        type=integer(0, MAX_HORIZON, "the longest horizon the planner tries"),
        default=None,
        metavar="H",
        help="the plan level's bound (default: the instance's horizon constant, else 16)",
    )
    p.add_argument("--no-plan-level", action="store_true", help="transitions only")


def _limits_and_output(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--timeout", type=seconds, default=None, metavar="S", help="seconds for the whole check"
    )
    p.add_argument("--jobs", type=integer(1, 1024), default=1, metavar="J", help="worker processes")
    p.add_argument(
        "--max-counterexamples",
        type=integer(1, 10**6),
        default=3,
        metavar="C",
        help="counterexamples explained per macro and kind (all are counted; default 3)",
    )
    p.add_argument("--fail-fast", action="store_true", help="stop at the first difference")
    p.add_argument(
        "--mutants",
        action="store_true",
        help="mutation analysis: check the macro encoding and every mutant of it, print the "
        "kill table (--timeout applies to each run)",
    )
    p.add_argument(
        "--operators",
        default=",".join(OPERATORS),
        metavar="OP,...",
        help=f"mutation operators with --mutants (default {','.join(OPERATORS)})",
    )
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")


def _depth(text: str) -> int | None:
    if text == "all":
        return None
    try:
        depth = int(text)
    except ValueError:
        raise InputError(f"--depth takes a number or 'all', not '{text}'") from None
    if depth < 0:
        raise InputError("--depth must not be negative")
    return depth


def _options(args: argparse.Namespace) -> dict[str, Any]:
    depth = _depth(args.depth)
    for name in ("states", "perturb", "targets", "plans"):
        if getattr(args, name) < 0:
            raise InputError(f"--{name} must not be negative")
    if args.jobs < 1:
        raise InputError("--jobs must be at least 1")
    if args.max_horizon is not None and args.max_horizon < 0:
        raise InputError("--max-horizon must not be negative")
    if args.timeout is not None and args.timeout <= 0:
        raise InputError("--timeout must be positive")
    return {
        "spec": args.spec,
        "depth": depth,
        "max_states": args.states,
        "perturb": args.perturb,
        "targets": args.targets,
        "plans": args.plans,
        "max_horizon": args.max_horizon,
        "timeout": args.timeout,
        "max_counterexamples": args.max_counterexamples,
        "plan_level": not args.no_plan_level,
    }


def _encoding(path: str, what: str) -> None:
    p = Path(path)
    if p.is_dir():
        raise InputError(f"expected a file ({what}), found a directory", SourceLocation(path))
    if not p.exists():
        raise InputError(f"no such encoding file ({what})", SourceLocation(path))


def _refuse_misread(args: argparse.Namespace) -> None:
    """Before the check: inputs that are not files, numbers clingo would wrap, a horizon
    constant that would ground without end, and a --spec that compose would refuse."""
    _encoding(args.base, "the base encoding")
    _encoding(args.macro, "the macro encoding")
    instances = instance_paths(args.instances)
    refuse_wrapped_integers([args.base, args.macro, *instances])
    try:
        horizon = load_program([args.base], [instances[0]]).tm.horizon
    except TooManyAtoms:
        raise
    except MacrogenError:
        horizon = None  # the check reads them itself and says what is wrong
    if horizon is not None:
        refuse_huge_horizon(instances, [horizon])
        refuse_huge_intervals([args.base, *instances], horizon)
    if args.spec is not None:
        if Path(args.spec).is_dir():
            raise InputError(
                "expected a file (--spec), found a directory", SourceLocation(args.spec)
            )
        # the spec's macros must compose over the base: say what compose says, at its place
        _compose_spec(args.base, args.spec)


def _compose_spec(base: str, spec: str) -> None:
    """Compose the spec's macros over the base, each without the parameters that no step
    uses: the checker compares such a parameter over all of its values (the study's
    hand-written ``linkToCentral_Grasp`` tests a joint its steps never mention), where
    ``compose`` would refuse it."""
    specs = read_spec(spec)
    if not specs:
        raise SpecError("the specification defines no macro", SourceLocation(spec))
    compose_all(load_domain(base), [_used_params_only(m) for m in specs])


def _used_params_only(m: MacroSpec) -> MacroSpec:
    if m.params is None or any(s.args is None for s in m.steps):
        return m
    used = {v for s in m.steps for a in s.args or () for v in term_vars(a)}
    return replace(m, params=tuple(p for p in m.params if p in used))


def run(args: argparse.Namespace) -> int:
    from macrogen.pddl import is_pddl

    options = _options(args)
    if not any(is_pddl(f) for f in [args.base, args.macro, *args.instances]):
        return _run(args, options, {})
    # across the bridge: the PDDL files as the ASP the checker reads (macrogen.pddl.bridge)
    from macrogen.pddl.bridge import bridge

    for path, what in ((args.base, "the base domain"), (args.macro, "the macro domain")):
        _encoding(path, what)
    with tempfile.TemporaryDirectory(prefix="macrogen-check-") as tmp:
        b = bridge(args.base, args.macro, args.instances, Path(tmp))
        bridged = argparse.Namespace(
            **{**vars(args), "base": b.base, "macro": b.macro, "instances": b.instances}
        )
        try:
            return _run(bridged, options, b.names)
        except MacrogenError as err:
            raise b.original_place(err) from None


def _run(args: argparse.Namespace, options: dict[str, Any], names: dict[str, str]) -> int:
    from macrogen.pddl.bridge import original_names

    _refuse_misread(args)
    if args.mutants:
        operators = [op.strip() for op in args.operators.split(",") if op.strip()]
        result = sweep(
            args.base, args.macro, args.instances, operators=operators, jobs=args.jobs, **options
        )
        if args.json:
            json.dump(result.to_json(), sys.stdout)
            sys.stdout.write("\n")
        else:
            sys.stdout.write(render_sweep(result))
        return result.exit_status
    report = check(
        args.base,
        args.macro,
        args.instances,
        jobs=args.jobs,
        fail_fast=args.fail_fast,
        **options,
    )
    report = original_names(report, names)
    if args.json:
        json.dump(report.to_json(), sys.stdout)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(render(report))
    return report.exit_status


# ---------------------------------------------------------------------------------------------
# text


def _table(rows: list[list[str]], right: set[int]) -> list[str]:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    out = []
    for r in rows:
        cells = [
            c.rjust(w) if i in right else c.ljust(w)
            for i, (c, w) in enumerate(zip(r, widths, strict=True))
        ]
        out.append("  " + "  ".join(cells).rstrip())
    return out


def _length(info: dict[str, Any] | None, bound: int, key: str = "length") -> str:
    if not info:
        return "-"
    if info.get("status") == "solved":
        return str(info.get(key))
    if info.get("status") == "no_plan":
        return f"none<={bound}"
    return str(info.get("status"))


def _short(path: str) -> str:
    p = Path(path)
    return str(Path(p.parent.name) / p.name) if p.parent.name else p.name


def render(report: EquivalenceReport) -> str:
    lines = [
        f"macrogen check: {', '.join(report.macro)} against {', '.join(report.base)}, "
        f"{len(report.instances)} instance{'s' if len(report.instances) != 1 else ''}",
        "",
        "macros:",
    ]
    for m in report.macros:
        lines.append(f"  {m.text()}   [{m.source}]")
    lines += _proof_lines(report.proof)
    lines += _transition_lines(report)
    if report.options.plan_level:
        lines += ["", "plan level (optimal lengths; macro steps, their expansion, base steps):"]
        rows = [["instance", "bound", "macro", "expanded", "base", "plans checked", "agree"]]
        for r in report.instances:
            rows.append(_plan_row(r))
        lines += _table(rows, {1, 2, 3, 4, 5})
    if report.counterexamples:
        lines += ["", f"counterexamples ({report.differences} differences in all):"]
        for i, cx in enumerate(report.counterexamples, start=1):
            lines += _counterexample(i, cx)
    lines += ["", *_verdict(report), _cost(report)]
    return "\n".join(lines) + "\n"


def _proof_lines(proof: ProofReport) -> list[str]:
    head = "symbolic check (each macro's rule against the composition of its sequence):"
    if proof.error is not None:
        return ["", head, f"  not made: {proof.error}"]
    rows = [["action", "kind", "result"]]
    for m in proof.macros:
        rows.append([m.name, m.kind, m.status.value.upper()])
    lines = ["", head, *_table(rows, set())]
    for m in proof.macros:
        for d in m.differences:
            lines.append(f"  {m.name}: {d.text}")
        for note in m.notes:
            lines.append(f"  {m.name}: {note}")
    if proof.program:
        lines.append(f"  the rest of the program: {len(proof.program)} statements differ")
        lines += [f"    {d.text}" for d in proof.program]
    else:
        lines.append("  the rest of the program: the base's")
    return lines


def _transition_lines(report: EquivalenceReport) -> list[str]:
    o = report.options
    depth = "unbounded depth" if o.depth is None else f"depth {o.depth}"
    lines = [
        "",
        f"transition equivalence (states: initial, along plans, walk of {depth} "
        f"(at most {o.max_states}), {o.perturb} perturbed, targeted at differing literals):",
    ]
    rows = [["action", "kind", "states", "transitions", "differences"]]
    for s in report.summaries:
        rows.append([s.name, s.kind, str(s.states), str(s.transitions), str(s.differences)])
    lines += _table(rows, {2, 3, 4})
    lines += ["", "states per instance (reachable: compared / all, when the walk met them all):"]
    rows = [
        ["instance", "initial", "walk", "plans", "perturbed", "targeted", "reachable", "status"]
    ]
    for r in report.instances:
        st, cov = r.states, r.coverage
        total = "?" if cov.reachable is None else str(cov.reachable)
        rows.append(
            [
                _short(r.file),
                *(str(st.get(k, 0)) for k in ("initial", "bfs", "plans", "perturbed", "targeted")),
                f"{cov.visited}/{total}",
                r.status,
            ]
        )
    return lines + _table(rows, {1, 2, 3, 4, 5, 6})


def _plan_row(r: InstanceResult) -> list[str]:
    p = r.plan
    if not p:
        return [_short(r.file), "-", "-", "-", "-", "-", r.status]
    bound = p.get("bound", 0)
    mac = p.get("macro")
    plans = p.get("plans_validated")
    agree = p.get("agree")
    return [
        _short(r.file),
        str(bound),
        _length(mac, bound),
        _length(mac, bound, "expanded") if mac and mac.get("status") == "solved" else "-",
        _length(p.get("base"), bound),
        "-" if plans is None else str(plans),
        "yes" if agree else ("no" if agree is False else r.status),
    ]


def _atoms(change: dict[str, Any]) -> str:
    items = [f"+{a}" for a in change.get("added", [])] + [
        f"-{a}" for a in change.get("removed", [])
    ]
    return " ".join(items) if items else "(no change)"


def _counterexample(i: int, cx: Counterexample) -> list[str]:
    if isinstance(cx, PlanCounterexample):
        out = [f"  {i}. plan: {cx.macro} on {_short(cx.instance)} ({cx.origin})"]
        if cx.state:
            out.append(f"     state: {' '.join(cx.state)}")
        if cx.plan:
            steps = " ; ".join(
                f"{s['action']}({','.join(str(a) for a in s['args'])})" for s in cx.plan
            )
            out.append(f"     plan: {steps}")
        out.append(f"     {cx.reason}")
        return out
    args = ",".join(str(a) for a in cx.args)
    head = f"{cx.macro}({args})" if args else cx.macro
    out = [f"  {i}. {cx.kind}: {head} on {_short(cx.instance)} ({cx.origin})"]
    if cx.state:
        out.append(f"     state: {' '.join(cx.state)}")
    if cx.reachable is not True:
        known = "not reachable" if cx.reachable is False else "not known to be reachable"
        out.append(f"     (a state {known} from the initial states)")
    if cx.only_macro:
        for c in cx.only_macro:
            out.append(f"     only the macro reaches:    {_atoms(c)}")
    else:
        out.append("     only the macro reaches:    (nothing)")
    if cx.only_sequence:
        for c in cx.only_sequence:
            out.append(f"     only the sequence reaches: {_atoms(c)}")
    else:
        out.append("     only the sequence reaches: (nothing)")
    out.append(f"     where they part: {cx.parted}")
    return out


def _coverage(report: EquivalenceReport) -> str:
    visited = sum(r.coverage.visited for r in report.instances)
    n = len(report.instances)
    of = f"{n} instance{'s' if n != 1 else ''}"
    if report.exhaustive:
        return f"exhaustive: every one of the {visited} reachable states of {of}"
    stops = sorted({r.coverage.stopped for r in report.instances if not r.coverage.exhaustive})
    return (
        f"sampled: {visited} reachable states of {of}, not all of them (the walk "
        f"{' / '.join(_STOPS.get(s, 'stopped at its ' + s) for s in stops)})"
    )


_STOPS = {
    "closed": "stopped at a difference",
    "no-initial": "had no initial state to start from: none could be computed",
    "open": "closed, yet missed a state that a plan reached: its successors are incomplete",
}


def _verdict(report: EquivalenceReport) -> list[str]:
    v, proof = report.verdict, report.proof
    diffs, far = report.differences, report.unreachable
    if v is Verdict.NOT_EQUIVALENT:
        near = diffs - far
        out = [f"NOT EQUIVALENT: {near} difference{'s' if near != 1 else ''} on reachable states"]
        if far:
            out[0] += f" or plans, {far} more on states not known to be reachable"
    elif v is Verdict.PROVED:
        out = [
            "PROVED: every macro is the composition of its sequence, on every state of every "
            f"instance (symbolic check); the instances agree ({_coverage(report)})"
        ]
    elif v is Verdict.TIMEOUT:
        found = (
            f"{far} difference{'s' * (far != 1)} found so far on states not known to be reachable"
            if far
            else "no difference found so far"
        )
        out = [f"TIME OUT before every check ran ({found}; not proved)"]
    else:
        out = [f"EQUIVALENT ON REACHABLE STATES ({_coverage(report)}): no difference there"]
    if v is not Verdict.PROVED:
        out += _not_proved(proof, far, report)
    if report.contradiction:
        out.append(
            "warning: the symbolic check proves what a state shows false: the parser's or "
            "the composer's reading of an encoding is wrong (please report it)"
        )
    return out


def _not_proved(proof: ProofReport, far: int, report: EquivalenceReport) -> list[str]:
    if proof.status is ProofStatus.PROVED:
        return []
    if proof.status is ProofStatus.UNDECIDED:
        why = proof.error or "; ".join(n for m in proof.macros for n in m.notes)
        return [f"not proved: the symbolic check could not decide ({why})"]
    n = len(proof.differences())
    line = f"not proved: the rules differ from the composition ({n} literal{'s' if n != 1 else ''}"
    line += " above)"
    if far:
        first = next(
            (i for i, cx in enumerate(report.counterexamples, 1) if cx.reachable is not True), 0
        )
        example = f", e.g. counterexample {first}" if first else ""
        which = "not reachable" if report.exhaustive else "not known to be reachable"
        line += f"; states {which} show it ({far} differences{example})"
    return [line]


def _cost(report: EquivalenceReport) -> str:
    st = report.stats()
    parts = [f"{report.seconds:.1f} s wall"]
    for label, key in (
        ("plan level", "plan_s"),
        ("of which planning with the base", "plan_base_s"),
        ("with the macro encoding", "plan_macro_s"),
        ("transitions", "transitions_s"),
        ("walk", "explore_s"),
    ):
        if key in st:
            parts.append(f"{label} {st[key]:.1f} s")
    calls = int(sum(v for k, v in st.items() if k.endswith("_calls")))
    parts.append(f"{calls} clingo calls")
    return "time: " + ", ".join(parts) + " (summed over instances)"


def render_sweep(result: SweepResult) -> str:
    o = result.original
    lines = [
        f"unmutated encoding: {o.verdict.value} ({o.differences} differences)",
        "",
    ]
    rows = [["#", "operator", "macro", "site", "result", "symbolic", "killed by"]]
    for r in result.results:
        rows.append(_mutant_row(r))
    lines += _table(rows, {0})
    lines += [
        "",
        "by operator (killed by the symbolic check / by the instances / by either; proved: "
        "equivalent, so no check can kill it; stillborn mutants do not ground):",
    ]
    rows = [["operator", "valid", "symbolic", "instances", "killed", "proved", "surviving"]]
    rows[0].append("stillborn")
    for op, c in result.by_operator().items():
        counts = (c.valid, c.symbolic, c.instances, c.killed, c.proved, c.survived, c.stillborn)
        rows.append([op, *map(str, counts)])
    lines += _table(rows, {1, 2, 3, 4, 5, 6, 7})
    proved = [r for r in result.results if r.status == "proved"]
    if proved:
        lines += ["", "proved equivalent by the symbolic check (survivors that no check can kill):"]
        lines += [f"  {r.mutant.index}. {r.mutant.macro}: {r.mutant.site}" for r in proved]
    survivors = [str(r.mutant.index) for r in result.results if r.status == "survived"]
    killable = len(result.valid) - len(proved)
    rate = (
        f"kill rate: {len(result.killed)}/{killable} = {100 * result.kill_rate:.1f}% of the "
        f"valid mutants not proved equivalent"
    )
    if survivors:
        rate += f"; survivors: {', '.join(survivors)}"
    lines += ["", rate]
    return "\n".join(lines) + "\n"


def _mutant_row(r: MutantResult) -> list[str]:
    m = r.mutant
    by = r.killed_by if r.by_instances else r.by_symbolic if r.status == "killed" else ""
    if r.status == "stillborn":
        by = r.killed_by.splitlines()[0][:60]
    return [str(m.index), m.operator, m.macro, m.site, r.status, r.symbolic, by]
