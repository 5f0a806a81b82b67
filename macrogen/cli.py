"""The ``macrogen`` command: one sub-command per module of :mod:`macrogen.commands`.

Each command module offers ``register(subparsers)``, which adds its parser and sets
``run(args) -> int`` as the handler. Errors of macrogen's own kind are printed as one line on
stderr with exit status 2; nothing else is caught, so that a bug still shows its traceback.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence

from macrogen import commands
from macrogen.errors import MacrogenError

__all__ = ["main"]

# The order of `macrogen --help`; any other module of macrogen.commands follows these.
_ORDER = (
    "demo",
    "generate",
    "parse",
    "compose",
    "regenerate",
    "plan",
    "check",
    "bench",
    "report",
    "suggest",
)


def _command_modules() -> list[str]:
    found = {m.name for m in pkgutil.iter_modules(commands.__path__) if not m.name.startswith("_")}
    return [n for n in _ORDER if n in found] + sorted(found - set(_ORDER))


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (argparse prints the usage first)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="macrogen",
        description="Macro actions for clingo planning encodings: parse, compose, emit, "
        "check, plan and benchmark.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in _command_modules():
        module = importlib.import_module(f"macrogen.commands.{name}")
        module.register(sub)
    for command in sub.choices.values():
        # so that an error found after parsing can name the command it belongs to
        command.set_defaults(command_parser=command)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if extra:
        # argparse would blame the top-level command; name the one that was given
        args.command_parser.error(f"unrecognized arguments: {' '.join(extra)}")
    try:
        return int(args.run(args))
    except MacrogenError as err:
        # An error with a location prints as `file:line:col: message`, as compilers do.
        prefix = "" if err.location is not None else f"macrogen {args.command}: "
        print(f"{prefix}{err}", file=sys.stderr)
        return int(getattr(err, "exit_status", 2))
    except KeyboardInterrupt:
        print(f"macrogen {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
