"""The whole check: read the inputs once, check every instance (in worker processes with
``jobs`` > 1), gather the report."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path

from macrogen.check.inputs import Fluent, instance_paths, read_encoding
from macrogen.check.instance import check_instance
from macrogen.check.macromaps import macro_maps
from macrogen.check.programs import Setup
from macrogen.check.proof import ProofReport, prove
from macrogen.check.report import CheckOptions, EquivalenceReport, InstanceResult, MacroSummary
from macrogen.errors import InputError, MacrogenError, SourceLocation
from macrogen.model import Domain
from macrogen.processes import worker_pool

__all__ = ["check", "prepare"]


def check(
    base: str | Sequence[str],
    macro: str | Sequence[str],
    instances: Sequence[str],
    *,
    spec: str | None = None,
    depth: int | None = 2,
    max_states: int = 300,
    perturb: int = 0,
    targets: int = 20,
    plans: int = 10,
    max_horizon: int | None = None,
    timeout: float | None = None,
    jobs: int = 1,
    max_counterexamples: int = 3,
    fail_fast: bool = False,
    plan_level: bool = True,
    progress: Callable[[InstanceResult], None] | None = None,
) -> EquivalenceReport:
    """Check ``macro`` against ``base`` on ``instances`` (see :mod:`macrogen.check`)."""
    start = time.monotonic()
    counts = (0 if depth is None else depth, max_states, perturb, targets, plans)
    if min(counts) < 0 or jobs < 1:
        raise InputError(
            "--depth, --states, --perturb, --targets and --plans must be >= 0, --jobs >= 1"
        )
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
        targets,
    )
    base_files = (base,) if isinstance(base, str) else tuple(base)
    macro_files = (macro,) if isinstance(macro, str) else tuple(macro)
    files = instance_paths(instances)
    setup = prepare(base_files, macro_files, files[0], spec, options)
    results = _check_instances(setup, files, start, progress)
    summaries = _summaries(results)
    _refuse_nothing_compared(setup, summaries, results, macro_files[0], files[0])
    return EquivalenceReport(
        base_files,
        macro_files,
        setup.maps,
        results,
        list(summaries.values()),
        [cx for r in results for cx in r.counterexamples],
        options,
        time.monotonic() - start,
        setup.proof,
    )


def _check_instances(
    setup: Setup,
    files: list[str],
    start: float,
    progress: Callable[[InstanceResult], None] | None,
) -> list[InstanceResult]:
    """Every instance, one after the other or one per worker process."""
    jobs, timeout, fail_fast = setup.options.jobs, setup.options.timeout, setup.options.fail_fast
    results: list[InstanceResult] = []

    def left() -> float | None:
        return None if timeout is None else timeout - (time.monotonic() - start)

    if jobs == 1 or len(files) == 1:
        for f in files:
            r = check_instance(setup, f, left())
            results.append(r)
            if progress is not None:
                progress(r)
            if fail_fast and r.differences:
                break
    else:
        # workers that die with this process and are killed, not awaited, on an interrupt;
        # the time left is taken when an instance starts, not when it was queued
        with worker_pool(min(jobs, len(files))) as pool:
            t_left = left()
            end = None if t_left is None else time.time() + t_left
            futures = [pool.submit(_check_until, setup, f, end) for f in files]
            for fut in futures:
                r = fut.result()
                results.append(r)
                if progress is not None:
                    progress(r)
    return results


def _check_until(setup: Setup, instance: str, end: float | None) -> InstanceResult:
    """In a worker: the check of one instance, to end by the wall-clock time ``end``."""
    return check_instance(setup, instance, None if end is None else end - time.time())


def _summaries(results: list[InstanceResult]) -> dict[str, MacroSummary]:
    summaries: dict[str, MacroSummary] = {}
    for r in results:
        for name, s in r.summaries.items():
            total = summaries.setdefault(name, MacroSummary(name, s.sequence, s.source, s.kind))
            total.states += s.states
            total.transitions += s.transitions
            total.differences += s.differences
    return summaries


def _refuse_nothing_compared(
    setup: Setup,
    summaries: dict[str, MacroSummary],
    results: list[InstanceResult],
    macro_file: str,
    first_instance: str,
) -> None:
    if not setup.maps:
        raise InputError(
            "the macro encoding has no macros (no %@macro directive; give --spec for a "
            "hand-written one): there is nothing to check",
            SourceLocation(macro_file),
        )
    macro_states = sum(s.transitions for s in summaries.values() if s.kind == "macro")
    if any(r.status == "timeout" for r in results):
        return  # the time ran out before a macro could be compared: TIME OUT, not an error
    if macro_states == 0 and not any(r.differences for r in results):
        raise InputError(
            "no macro transition could be compared on these instances (no state met applies "
            "a macro or its sequence: instances of another domain?)",
            SourceLocation(first_instance),
        )


def prepare(
    base_files: tuple[str, ...],
    macro_files: tuple[str, ...],
    first_instance: str,
    spec: str | None,
    options: CheckOptions,
) -> Setup:
    """Read both encodings and the macros' sequences once, for every instance, and run the
    symbolic check."""
    from macrogen.parse import load_domain

    for f in (*base_files, *macro_files):
        if not Path(f).is_file():
            raise InputError("no such encoding", SourceLocation(f))
    domain = load_domain(list(base_files))
    fluents = tuple(Fluent(f.name, f.arity - 1, f.negated) for f in domain.fluents)
    if not fluents:
        raise InputError("the base encoding has no fluents", SourceLocation(base_files[0]))
    try:
        macro_domain: Domain | None = load_domain(list(macro_files))
        unread = ""
    except MacrogenError as err:
        macro_domain, unread = None, f"the parser cannot read the macro encoding: {err}"
    base = read_encoding(base_files, first_instance, domain)
    macro = read_encoding(macro_files, first_instance, macro_domain)
    maps = macro_maps(
        domain, base.actions, macro.actions, macro.macros, spec, macro_domain, allow_unused=True
    )
    if macro_domain is None:
        proof = ProofReport((), error=unread)
    else:
        kept = [a for a in base.actions if macro.actions.get(a) == base.actions[a]]
        proof = prove(domain, macro_domain, maps, kept)
    return Setup(
        base,
        macro,
        fluents,
        tuple(maps),
        tuple(domain.actions),
        options,
        proof,
        parallel=not domain.one_action_per_step,
    )
