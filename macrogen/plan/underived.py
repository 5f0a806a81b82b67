"""Why there may be no plan: time-indexed atoms that the program reads and nothing derives.

A precondition ``claer(B,T)`` where the encoding derives ``clear/2`` is read as a fluent, is
never true, and leaves the planner searching every horizon up to the bound for nothing: the
answer, "no plan", is right for the program as written but says nothing of the cause. clingo
knows it while grounding ("atom does not occur in any rule head"); the planner asks it once,
at horizon 0, when no plan was found, and says which predicates and where they are read.
Static predicates defined nowhere are refused before planning (:func:`.engines.check_defined`).
"""

from __future__ import annotations

from macrogen.asp.solving import Messages, control, message_location
from macrogen.plan.engines import signature_of
from macrogen.plan.program import Program, internal_text

__all__ = ["underived_reads"]


def underived_reads(program: Program, options: list[str]) -> list[str]:
    """``name/arity (file:line:col)`` of each time-indexed predicate that a rule of
    ``program`` reads and that no rule or fact derives, in the order clingo met them."""
    text, origins = internal_text(program.parsed)
    messages = Messages(origins)
    keep = [o for i, o in enumerate(options) if o == "-c" or (i and options[i - 1] == "-c")]
    ctl = control([*keep, "-c", f"{program.horizon}=0"], messages)
    ctl.add("base", [], text)
    try:
        ctl.ground([("base", [])])
    except RuntimeError:
        return []  # the search grounded this program: an error here says nothing of the cause
    out: list[str] = []
    for msg in messages.undefined:
        name, arity = signature_of(msg.rsplit(":", 1)[-1].strip())
        if (name, arity) not in program.tm.positions:
            continue  # a static: refused before planning
        where = message_location(msg.splitlines()[0], origins)
        item = f"{name}/{arity}" + ("" if where is None else f" ({where})")
        if item not in out:
            out.append(item)
    return out
