"""Reading inputs with clear errors, and writing outputs atomically."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from macrogen.errors import InputError, SourceLocation

__all__ = ["atomic_output", "read_text", "write_atomic"]


def read_text(path: str | os.PathLike[str], what: str = "file") -> str:
    """Return the text of ``path`` or raise :class:`InputError` naming it."""
    p = Path(path)
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"no such {what}", _loc(p)) from None
    except IsADirectoryError:
        raise InputError(f"expected a file ({what}), found a directory", _loc(p)) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not a text file ({exc.reason})", _loc(p)) from None
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror}", _loc(p)) from None


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike[str], binary: bool = False) -> Iterator[IO[Any]]:
    """A handle whose content replaces ``path`` only when the block ends without an error:
    readers see the old file or the new one, never half.

    The content goes to a temporary file in the same directory, which then replaces ``path``
    with the mode a plain ``open()`` would give it.
    """
    p = Path(path)
    directory = p.parent if str(p.parent) else Path(".")
    if p.is_dir():
        raise InputError("is a directory: give a file to write", _loc(p))
    if not directory.is_dir():
        raise InputError("the output directory does not exist", _loc(directory))
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=directory)
    except OSError as exc:
        raise InputError(f"cannot write here: {exc.strerror}", _loc(p)) from None
    try:
        with os.fdopen(fd, "wb" if binary else "w", encoding=None if binary else "utf-8") as h:
            yield h
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes the file private
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically (see :func:`atomic_output`)."""
    with atomic_output(path) as handle:
        handle.write(text)


def _loc(p: Path) -> SourceLocation:
    return SourceLocation(str(p))
