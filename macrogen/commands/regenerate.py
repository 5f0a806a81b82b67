"""``macrogen regenerate``: remake the committed encodings of ``encodings/generated/``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from macrogen.fileio import write_atomic
from macrogen.generated import generated_files


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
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


def run(args: argparse.Namespace) -> int:
    root = Path(args.root)
    files = generated_files(root)
    stale = []
    for rel, text in files.items():
        path = root / rel
        current = path.read_text(encoding="utf-8") if path.exists() else None
        if current != text:
            stale.append(rel)
            if not args.check:
                path.parent.mkdir(parents=True, exist_ok=True)
                write_atomic(path, text)
    if args.check:
        for rel in stale:
            print(f"{rel}: stale (run `make generated`)", file=sys.stderr)
        if not stale:
            print(f"{len(files)} generated files, all up to date")
        return 1 if stale else 0
    print(f"{len(files)} generated files, {len(stale)} rewritten")
    return 0
