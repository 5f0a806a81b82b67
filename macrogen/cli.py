"""The ``macrogen`` command: one sub-command per module of :mod:`macrogen.commands`.

Each command module offers ``register(subparsers)``, which adds its parser and sets
``run(args) -> int`` as the handler. Only the module of the command given is imported (so that
``macrogen plan`` does not load the checker or the benchmark runner); the others appear in
``macrogen --help`` by their one-line help of :data:`HELP`. Errors of macrogen's own kind
are printed as one line on stderr with exit status 2 (and, for a command given ``--json``,
as a JSON object ``{"status": "error", "message", "location"}`` on stdout too); nothing
else is caught, so
that a bug still shows its traceback. Ctrl-C exits with 130 and SIGTERM with 143, after the
command's clean-up has run (SIGTERM raises :class:`macrogen.processes.Terminated`, a
KeyboardInterrupt).
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import pkgutil
import sys
import unicodedata
from collections.abc import Sequence

from macrogen import commands
from macrogen.errors import MacrogenError
from macrogen.processes import ChildError, exit_status, signals_interrupt

__all__ = ["HELP", "build_parser", "main"]

# The order of `macrogen --help`; any other module of macrogen.commands follows these.
INTERNAL_ERROR = 70  # sysexits' EX_SOFTWARE: a defect of macrogen, not of the input
_ORDER = (
    "demo",
    "generate",
    "parse",
    "compose",
    "export",
    "regenerate",
    "plan",
    "check",
    "bench",
    "report",
    "suggest",
)


HELP = {
    "demo": "the pipeline on the shipped encodings and a generated instance",
    "generate": "write random articulated-object instances",
    "parse": "read an encoding into action schemas",
    "compose": "compose macros and write the macro encoding",
    "regenerate": "remake encodings/generated/ from the shipped encodings and macros",
    "plan": "find a plan of least length (fewest steps)",
    "check": "check a macro encoding against its base encoding on instances",
    "bench": "benchmark encodings on instances (time and memory limits, SQLite store)",
    "report": "coverage, PAR10 and median tables, and a cactus plot, from a results store",
    "suggest": "suggest macros from solved plans or from the dependency graph",
    "execute": "plan, execute in a simulated world with faults, observe and re-plan",
    "show": "draw an instance, or a plan on it (svg, png: a grid of frames; gif: an animation)",
    "export": "write the PDDL domain (and problem) of an encoding",
    "planfile": "map a plan between macrogen's JSON and a PDDL plan file (either way)",
    "validate": "check instances (every inconsistency, with its place), or replay a plan on one",
}
"""Each command's help line in ``macrogen --help``, the same as its ``register()`` gives (a
test checks it), so that listing the commands imports none of them. A command module missing
here is imported to be listed."""


def _command_modules() -> list[str]:
    found = {m.name for m in pkgutil.iter_modules(commands.__path__) if not m.name.startswith("_")}
    return [n for n in _ORDER if n in found] + sorted(found - set(_ORDER))


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (argparse prints the usage first), and also a
    JSON object on stdout when ``--json`` was given."""

    json_errors = False  # set by main() for the command line it parses

    def error(self, message: str) -> None:  # type: ignore[override]
        line = f"{message} (see {self.prog} --help)"
        if _Parser.json_errors:
            _print_json(MacrogenError(f"{self.prog}: error: {line}").to_json())
        self.exit(2, f"{self.prog}: error: {line}\n")


def _one_line(text: str) -> str:
    """``text`` with control characters and line separators escaped (``\\x1e``): an error
    quoting a stray character of a file stays one line on any terminal."""
    return "".join(
        c.encode("unicode_escape").decode("ascii")
        if c != "\t" and unicodedata.category(c) in ("Cc", "Zl", "Zp")
        else c
        for c in text
    )


def _print_json(data: dict[str, object]) -> None:
    try:
        sys.stdout.write(json.dumps(data) + "\n")
        sys.stdout.flush()
    except BrokenPipeError:
        pass


def _chosen(argv: Sequence[str] | None) -> str | None:
    """The command named on the command line (the first word that is not an option)."""
    args = sys.argv[1:] if argv is None else argv
    return next((a for a in args if not a.startswith("-")), None)


def build_parser(
    argv: Sequence[str] | None = None, *, everything: bool = True
) -> argparse.ArgumentParser:
    """The parser of every command; with ``everything=False``, only the command that ``argv``
    names is imported and registered, the others listed by their help line."""
    chosen = _chosen(argv)
    parser = _Parser(
        prog="macrogen",
        description="Macro actions for clingo planning encodings: parse, compose, emit, "
        "check, plan and benchmark.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in _command_modules():
        if everything or name == chosen or name not in HELP:
            importlib.import_module(f"macrogen.commands.{name}").register(sub)
        else:
            sub.add_parser(name, help=HELP[name])
    for command in sub.choices.values():
        # so that an error found after parsing can name the command it belongs to
        command.set_defaults(command_parser=command)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:
        return _main(argv)
    except KeyboardInterrupt:
        # Ctrl-C while the command's modules load, before its own handling is in place
        print("macrogen: interrupted", file=sys.stderr)
        return 130


def _main(argv: Sequence[str] | None) -> int:
    words = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(words, everything=False)
    _Parser.json_errors = (
        "--json" in words[: words.index("--")] if "--" in words else "--json" in words
    )
    try:
        args, extra = parser.parse_known_args(words)
        if extra:
            # argparse would blame the top-level command; name the one that was given
            args.command_parser.error(f"unrecognized arguments: {' '.join(extra)}")
    finally:
        _Parser.json_errors = False
    with signals_interrupt():
        try:
            return int(args.run(args))
        except MacrogenError as err:
            # An error with a location prints as `file:line:col: message`, as compilers do.
            prefix = "" if err.location is not None else f"macrogen {args.command}: "
            if getattr(args, "json", False):
                _print_json(err.to_json())
            for problem in getattr(err, "problems", (err,)):  # several: a line each
                print(_one_line(f"{prefix}{problem}"), file=sys.stderr)
            return int(getattr(err, "exit_status", 2))
        except ChildError as err:
            # a defect of macrogen in a child process: one line here (the whole traceback
            # with MACROGEN_DEBUG=1), never a Python traceback for the user to decode
            if os.environ.get("MACROGEN_DEBUG"):
                print(err, file=sys.stderr)
            last = str(err).strip().splitlines()[-1] if str(err).strip() else "no detail"
            print(
                f"macrogen {args.command}: internal error, a defect of macrogen (please report "
                f"it with the command line; MACROGEN_DEBUG=1 shows where): {_one_line(last)}",
                file=sys.stderr,
            )
            return INTERNAL_ERROR
        except KeyboardInterrupt as stop:
            what = "terminated" if exit_status(stop) == 143 else "interrupted"
            print(f"macrogen {args.command}: {what}", file=sys.stderr)
            return exit_status(stop)
        except BrokenPipeError:
            return 0


if __name__ == "__main__":
    sys.exit(main())
