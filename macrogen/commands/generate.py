"""``macrogen generate``: write random articulated-object instances, one directory per class.

The defaults give the study's benchmark: links 4, 5, 6, 7, 8, 10, 11, 12 and 4, 6, 8, 12
angles, 10 instances per class (320 per model), in ``OUT/<links>_<angles>/instance_NN.lp``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from macrogen.domains.articulated import generate, write_instance
from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import Named, refuse_overwriting, write_atomic

__all__ = ["angle_count", "register", "run"]

DEFAULT_LINKS = "4,5,6,7,8,10,11,12"
DEFAULT_ANGLES = "4,6,8,12"
# Bounds that no benchmark needs to pass and that keep a typo from filling the disk: a link
# is about 80 bytes of instance text.
MAX_LINKS = 100_000
MAX_PER_CLASS = 10_000
MAX_TOTAL_LINKS = 2_000_000  # over all instances written by one command


def register(subparsers: Any) -> None:
    """Add the ``generate`` sub-command to ``subparsers``."""
    parser = subparsers.add_parser(
        "generate",
        help="write random articulated-object instances",
        description="Write random instances of the articulated-object domain in the published "
        "format, OUT/<links>_<angles>/instance_NN.lp. Deterministic for a seed; a class's "
        "instances do not depend on the other classes asked for.",
    )
    parser.add_argument("--model", required=True, choices=("simple", "extended"))
    parser.add_argument(
        "--links",
        type=_link_counts,
        default=_link_counts(DEFAULT_LINKS),
        metavar="N,N,...",
        help=f"numbers of links, each at least 2 (default {DEFAULT_LINKS})",
    )
    parser.add_argument(
        "--angles",
        type=_angle_counts,
        default=_angle_counts(DEFAULT_ANGLES),
        metavar="N,N,...",
        help=f"numbers of angles, each dividing 360 (default {DEFAULT_ANGLES})",
    )
    parser.add_argument(
        "--per-class",
        type=_positive,
        default=10,
        metavar="K",
        help="instances per class (links, angles) (default 10)",
    )
    parser.add_argument("--seed", type=_seed, default=0, help="the random seed (default 0)")
    parser.add_argument(
        "-o", "--out", required=True, type=Path, metavar="DIR", help="where to write"
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Generate and write the instances; print one line saying how many and where."""
    out: Path = args.out
    if out.exists() and not out.is_dir():
        raise InputError("--out is a file: instances are written into a directory", _at(out))
    total = sum(args.links) * len(args.angles) * args.per_class
    if total > MAX_TOTAL_LINKS:
        raise InputError(
            f"{total} links in all ({len(args.links) * len(args.angles)} classes of "
            f"{args.per_class}): more than {MAX_TOTAL_LINKS}; generate fewer or smaller "
            "instances at a time"
        )
    instances = generate(args.model, args.links, args.angles, args.per_class, args.seed)
    refuse_overwriting([Named("--out", out / rel) for rel, _ in instances], [])
    for relative, inst in instances:
        path = out / relative
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(
                f"cannot create the directory: {exc.strerror}", SourceLocation(str(path.parent))
            ) from None
        write_atomic(path, write_instance(inst))
    classes = len(instances) // args.per_class
    print(
        f"wrote {len(instances)} {args.model} "
        f"instance{'' if len(instances) == 1 else 's'} to {out} "
        f"({classes} {'class' if classes == 1 else 'classes'} of {args.per_class}, "
        f"seed {args.seed})"
    )
    return 0


def _at(p: Path) -> SourceLocation:
    return SourceLocation(str(p))


def _int_list(text: str) -> list[int]:
    try:
        values = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected integers separated by commas, not {text!r}"
        ) from None
    if not values:
        raise argparse.ArgumentTypeError("expected at least one integer")
    return list(dict.fromkeys(values))


def _link_counts(text: str) -> list[int]:
    values = _int_list(text)
    for count in values:
        if count < 2:
            raise argparse.ArgumentTypeError(f"a chain needs at least 2 links, not {count}")
        if count > MAX_LINKS:
            raise argparse.ArgumentTypeError(f"at most {MAX_LINKS} links, not {count}")
    return values


def angle_count(text: str) -> int:
    """A number of angles: at least 2 and a divisor of 360."""
    values = _angle_counts(text)
    if len(values) != 1:
        raise argparse.ArgumentTypeError(f"expected one number of angles, not {text!r}")
    return values[0]


def _angle_counts(text: str) -> list[int]:
    values = _int_list(text)
    for count in values:
        if count < 2 or 360 % count:
            raise argparse.ArgumentTypeError(
                f"{count} is not a number of angles: it must be at least 2 and divide 360"
            )
    return values


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, not {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1, not {value}")
    if value > MAX_PER_CLASS:
        raise argparse.ArgumentTypeError(f"at most {MAX_PER_CLASS} per class, not {value}")
    return value


def _seed(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, not {text!r}") from None
