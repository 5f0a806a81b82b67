"""The reader: encoding files in, a :class:`~macrogen.model.Domain` out (see
:mod:`macrogen.parse` for what it recognises), or a
:class:`~macrogen.errors.ClassificationError` at the first statement it cannot classify."""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import replace

from macrogen.asp import Parsed, check_safety, parse_program, parse_sources
from macrogen.errors import ClassificationError
from macrogen.model import ActionSchema, Choice, Domain, Role, Rule, Signature, Statement
from macrogen.parse.actions import action_schema
from macrogen.parse.dialects import Convention, normalize
from macrogen.parse.dialects.samestep import one_action_per_step
from macrogen.parse.directives import read_directives
from macrogen.parse.effects import with_effects
from macrogen.parse.frames import Frame, find_frames
from macrogen.parse.reading import TIME, Reading
from macrogen.parse.roles import classify_rest
from macrogen.parse.rules import collect_rules, head_text
from macrogen.parse.unfold import unfold_effects
from macrogen.timing import ACTION, Key, TimeModel, analyse
from macrogen.walk import atoms_of

__all__ = ["load_domain", "read_domain", "read_domain_text"]


def load_domain(paths: str | Sequence[str], dialects: Collection[str] | None = None) -> Domain:
    """Read encoding files into a :class:`Domain`; ``dialects`` restricts the conventions
    tried (:mod:`macrogen.parse.dialects`; all by default, none for ``[]``)."""
    files = [paths] if isinstance(paths, str) else list(paths)
    if any(f.lower().endswith(".pddl") for f in files):  # PDDL: one more front end
        from macrogen.pddl import load_pddl_files

        return load_pddl_files(files)
    parsed = parse_program(files)
    domain = read_domain(parsed, files, dialects)
    check_safety(parsed)  # after the reader, whose messages say more about what it cannot read
    return domain


def read_domain_text(text: str, name: str = "<encoding>") -> Domain:
    return read_domain(parse_sources([(name, text)]), [name])


def read_domain(
    parsed: Parsed, files: Sequence[str], dialects: Collection[str] | None = None
) -> Domain:
    declared, _ = read_directives(parsed)

    def find(p: Parsed) -> TimeModel:
        return analyse(
            p, declared["action"], fluents=declared["fluent"], statics=declared["static"]
        )

    internal, convention = normalize(parsed, dialects, find)
    rd = _start(internal, [*files, *(f for f in parsed.files if f not in files)])
    _check_time_found(rd)
    collect_rules(rd)
    _check_actions_found(rd)
    unfold_effects(rd)
    frames = find_frames(rd)
    rd.fluents = {f.fluent for f in frames} | rd.declared["fluent"]
    pulses = rd.declared["fluent"] - {f.fluent for f in frames}
    _check_time_argument_last(rd)
    actions = [a for k in rd.tm.actions if (a := _action(rd, k, frames)) is not None]
    classify_rest(rd)
    rd.problems.raise_found()
    domain = _domain(rd, actions, convention)
    # declared fluents without a frame rule: true only the step after an effect
    return replace(domain, pulse_fluents=tuple(Signature(n, a) for n, a in sorted(pulses)))


def _action(rd: Reading, k: Key, frames: list[Frame]) -> ActionSchema | None:
    """The schema of action ``k``, or None when its reading met problems (noted in ``rd``)."""
    before = len(rd.problems.found)
    with rd.problems.each():
        schema = with_effects(rd, action_schema(rd, k), k, frames)
        if len(rd.problems.found) == before:
            return schema
    rd.failed.add(k)
    return None


def _start(parsed: Parsed, files: list[str]) -> Reading:
    declared, declared_at = read_directives(parsed)
    tm = analyse(
        parsed,
        declared["action"],
        fluents=declared["fluent"],
        statics=declared["static"],
    )
    for k in declared["action"]:
        if k in tm.actions and tm.actions[k].file == "<directive>":
            tm.actions[k] = declared_at[k]
    return Reading(parsed, files, tm, declared, declared_at)


def _check_time_found(rd: Reading) -> None:
    if rd.tm.horizon is None and rd.tm.time_pred is None:
        # time(T) alone bounds time when the instance gives the time facts; without a time
        # predicate nothing does
        raise ClassificationError(
            "cannot find the time steps: expected a bound 'T < timemax' (or "
            "'T < horizon'), a time predicate 'time(T)' next to 'T+1', or time(0..C) facts",
            rd.first_location(),
        )


def _check_actions_found(rd: Reading) -> None:
    if rd.tm.actions:
        return
    for r in rd.rules:
        if isinstance(r.rule.head, Choice) and r.timed:
            raise ClassificationError(
                f"no actions: cannot find the time step of {head_text(r.rule)}, which "
                "this choice rule reads from time-indexed atoms (an action takes its "
                "step as the last argument, '{ a(..,T) } :- ..., time(T)')",
                r.location,
            )
    raise ClassificationError(
        "no actions: an action is the atom of a choice rule head whose last argument "
        "is the time step, e.g. '{ move(X,T) } :- ..., time(T), T < timemax.'",
        rd.first_location(),
    )


def _check_time_argument_last(rd: Reading) -> None:
    for k in (*rd.tm.actions, *rd.fluents):
        pos = rd.tm.positions.get(k)
        if pos is not None and pos != k[1] - 1:
            kind = "action" if k in rd.tm.actions else "fluent"
            raise ClassificationError(
                f"the time step of the {kind} {k[0]}/{k[1]} is argument {pos + 1}: "
                "actions and fluents take it as their last argument",
                rd.tm.actions.get(k) or rd.first_location(),
            )


def _statics(rd: Reading) -> set[Key]:
    out: set[Key] = set()
    for r in rd.rules:
        for a, _ in atoms_of(r.rule):
            if not rd.is_timed(a) and a.pred != rd.tm.time_pred:
                out.add((a.pred, len(a.args)))
    return out | rd.declared["static"]


def _domain(rd: Reading, actions: list[ActionSchema], convention: Convention) -> Domain:
    tm = rd.tm
    aux = sorted(k for k in tm.positions if k not in rd.fluents and k not in tm.actions)
    derived = sorted(k for k in aux if tm.levels.get(k) != ACTION)
    statements = []
    for i, s in enumerate(rd.parsed.statements):
        if s.location.file not in rd.files:
            continue
        r = rd.rule_at(i)
        extra = tuple(x.rule for x in rd.rules if x.index == i)[1:]
        statements.append(
            Statement(
                rd.roles.get(i, Role.OTHER),
                s.text,
                s.location,
                None if r is None else r.rule,
                rd.owner.get(i, ()),
                rd.fluent_of.get(i),
                s.internal_text,
                extra,
                _reads(s.rule),
            )
        )
    return Domain(
        files=tuple(rd.files),
        included=tuple(f for _, _, f in rd.parsed.includes),
        include_parts=tuple(
            (f, _program_directive(part)) for f, part in rd.parsed.include_parts.items()
        ),
        actions=tuple(actions),
        fluents=tuple(Signature(n, a) for n, a in sorted(rd.fluents)),
        statics=tuple(Signature(n, a) for n, a in sorted(_statics(rd))),
        auxiliaries=tuple(Signature(n, a) for n, a in aux),
        horizon=tm.horizon,
        statements=tuple(statements),
        time_var=TIME,
        time_positions=tuple(sorted((n, a, i) for (n, a), i in tm.positions.items())),
        derived=tuple(Signature(n, a) for n, a in derived),
        time_pred=tm.time_pred,
        convention=convention,
        one_action_per_step=one_action_per_step(rd.parsed, tm),
    )


def _reads(rule: Rule | None) -> tuple[Signature, ...]:
    """The predicates ``rule`` reads: its body's atoms (in aggregates and conditions too),
    never the terms inside their arguments (`p(affected(X))` reads ``p/1`` only)."""
    if rule is None:
        return ()
    return tuple(sorted({a.signature for a, in_head in atoms_of(rule) if not in_head}))


def _program_directive(part: tuple[str, tuple[str, ...]]) -> str:
    name, params = part
    return f"#program {name}({','.join(params)})." if params else f"#program {name}."
