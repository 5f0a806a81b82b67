"""Planning domains that macrogen knows in plain Python (oracles for its encodings).

The one domain so far is the articulated object of ``encodings/base/``
(:mod:`macrogen.domains.articulated`). :func:`lower_bound` is what the planner's
``--start-horizon auto`` asks: a horizon below which no plan can exist.

>>> from macrogen.domains.articulated import SimpleInstance
>>> lower_bound(SimpleInstance(links=2, angle_count=4, initial=(0, 0), goal=(90, 180)))
2
"""

from __future__ import annotations

import os
from collections.abc import Collection
from pathlib import Path

from macrogen.domains.articulated import (
    EXTENDED_ACTIONS,
    SIMPLE_ACTIONS,
    ExtendedInstance,
    Instance,
    SimpleInstance,
    instance_lower_bound,
    parse_instance,
)
from macrogen.errors import InputError

__all__ = ["lower_bound"]


def lower_bound(
    source: str | os.PathLike[str] | Instance,
    macro_length: int = 1,
    actions: Collection[tuple[str, int]] | None = None,
) -> int | None:
    """An admissible lower bound of the optimal horizon, or None when it does not apply.

    Parameters
    ----------
    source:
        An instance, or the path of an instance file. A file that is not an articulated-object
        instance (another domain, or not readable) gives None; the planner then starts low.
    macro_length:
        The most simple actions one step of the encoding can perform (1 for the base
        encodings; the length of the longest macro for a macro encoding). A plan of ``h``
        steps performs at most ``h * macro_length`` actions, so the bound on actions is
        divided by it, rounding up.
    actions:
        The encoding's simple actions as (name, number of arguments without the step), macros
        left out. When given, the bound holds only if they are the model's own actions: an
        encoding with other actions (a macro that is not declared as one, say) gets None,
        since a step of it may do more than one of the model's actions.

    Returns
    -------
    int or None
        Simple model: the exact optimum (the closed form). Extended model: the cheap
        admissible bound :func:`~macrogen.domains.articulated.extended_lower_bound`.
    """
    if macro_length < 1:
        raise ValueError(f"a step performs at least one action, not {macro_length}")
    if isinstance(source, SimpleInstance | ExtendedInstance):
        inst: Instance = source
    else:
        try:
            text = Path(source).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            return None
        if "hasAngle" not in text:
            return None
        try:
            inst = parse_instance(text, os.fspath(source))
        except InputError:
            return None
    if actions is not None:
        known = SIMPLE_ACTIONS if isinstance(inst, SimpleInstance) else EXTENDED_ACTIONS
        if any(known.get(name) != arity for name, arity in actions):
            return None
    return -(-instance_lower_bound(inst) // macro_length)
