"""Option types shared by the commands: numbers that are refused when absurd.

Each is an argparse ``type``: a bad value is a usage error (one line naming the option, exit
status 2) before any work. Integers that reach clingo must fit its 32-bit numbers, which it
would otherwise wrap without a word (``-c n=4294967297`` is 1 to clingo).
"""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable

__all__ = [
    "CLINGO_MAX",
    "MAX_HORIZON",
    "MAX_SECONDS",
    "clingo_int",
    "integer",
    "memory_mb",
    "non_negative_seconds",
    "seconds",
]

CLINGO_MAX = 2**31 - 1  # clingo's numbers are 32-bit signed integers
CLINGO_MIN = -(2**31)
# The longest horizon the planner tries (steps); the plan of such a horizon would take far
# longer than any time limit a user gives, and a horizon constant above it is a typo.
MAX_HORIZON = 100_000
MAX_SECONDS = 10 * 365 * 86400.0  # ten years: past this, a "time limit" is no limit


def seconds(text: str) -> float:
    """A positive, finite number of seconds (``nan``, ``inf``, 0 and negatives refused)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, not {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(
            f"expected a positive, finite number of seconds, not {text!r}"
        )
    if value > MAX_SECONDS:
        raise argparse.ArgumentTypeError(
            f"{text} s is more than ten years: leave the option out for no limit"
        )
    return value


def non_negative_seconds(text: str) -> float:
    """A finite number of seconds, 0 allowed."""
    if text.strip() in ("0", "0.0", "0."):
        return 0.0
    return seconds(text)


def integer(low: int, high: int, what: str = "") -> Callable[[str], int]:
    """An integer from ``low`` to ``high`` (inclusive); ``what`` says why the bound."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, not {text!r}") from None
        if not low <= value <= high:
            why = f" ({what})" if what else ""
            raise argparse.ArgumentTypeError(
                f"expected an integer from {low} to {high}{why}, not {text}"
            )
        return value

    parse.__name__ = "integer"  # argparse names the type in some messages
    return parse


def clingo_int(text: str) -> int:
    """An integer that clingo represents exactly (32-bit)."""
    return integer(CLINGO_MIN, CLINGO_MAX, "clingo's integers are 32-bit")(text)


_MEMORY = re.compile(r"\s*(\d+)\s*(m|mb|mib|g|gb|gib)?\s*\Z", re.IGNORECASE)


def memory_mb(text: str) -> int | None:
    """Megabytes of address space (``512``, ``512MB``, ``16G``); 0 means no limit."""
    m = _MEMORY.match(text)
    if m is None:
        raise argparse.ArgumentTypeError(
            f"expected megabytes (e.g. 16384, 512MB or 16GB; 0 for no limit), not {text!r}"
        )
    value = int(m[1]) * (1024 if (m[2] or "m").lower().startswith("g") else 1)
    if value > 1 << 30:
        raise argparse.ArgumentTypeError(f"{text} is more memory than any machine has")
    return value or None


def add_dialect_option(p: argparse.ArgumentParser) -> None:
    """``--dialect``: the conventions an encoding is read in (docs/encoding-conventions.md)."""
    p.add_argument(
        "--dialect",
        default="auto",
        metavar="NAMES",
        help="the conventions to read the encoding in: auto (found from the program), "
        "internal (none), or a comma list of incmode, timearg, horizon, shift, samestep, inertia",
    )
