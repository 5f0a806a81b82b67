"""``macrogen regenerate``: remake the committed encodings of ``encodings/generated/``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from macrogen.errors import InputError, SourceLocation
from macrogen.fileio import Named, refuse_overwriting, write_atomic
from macrogen.generated import BASES, MACRO_SETS, generated_files


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "regenerate",
        help="remake encodings/generated/ from the shipped encodings and macros",
        description="Remake the generated encodings (MAES, MAES macros-only, the multi-shot "
        "forms) from encodings/base/ and encodings/macros/. With --check, write nothing and "
        "exit 1 when a committed file is stale.",
    )
    p.add_argument("--root", default=".", help="the checkout (default: the current directory)")
    p.add_argument("--check", action="store_true", help="only report stale files")
    p.set_defaults(run=run)


def _sources(root: Path) -> list[Named]:
    """The files that the generated ones are made from."""
    rels = dict.fromkeys([*BASES, *(b for bases, _, _, _ in MACRO_SETS for b in bases)])
    named = [Named("a source", root / rel) for rel in rels]
    return named + [Named("a macro specification", root / spec) for _, spec, _, _ in MACRO_SETS]


def _current(path: Path) -> str | None:
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError):
        return ""  # unreadable or not text: stale, and rewritten


def run(args: argparse.Namespace) -> int:
    root = Path(args.root)
    if not root.is_dir():
        what = "not a directory" if root.exists() else "no such directory"
        raise InputError(f"{what} (--root: the checkout)", SourceLocation(str(root)))
    files = generated_files(root)
    # names relative to the root are the files' own (their headers); paths shown are real
    refuse_overwriting([Named("a generated file", root / rel) for rel in files], _sources(root))
    stale = []
    for rel, text in files.items():
        path = root / rel
        if _current(path) != text:
            stale.append(path)
            if not args.check:
                try:
                    path.parent.mkdir(parents=True, exist_ok=True)
                except OSError as exc:
                    raise InputError(
                        f"cannot create the directory: {exc.strerror}",
                        SourceLocation(str(path.parent)),
                    ) from None
                write_atomic(path, text)
    if args.check:
        for path in stale:
            print(f"{path}: stale (run `make generated`)", file=sys.stderr)
        if not stale:
            print(f"{len(files)} generated files, all up to date")
        return 1 if stale else 0
    print(f"{len(files)} generated files, {len(stale)} rewritten")
    return 0
