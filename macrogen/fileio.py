"""Reading inputs with clear errors, and writing outputs atomically."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from macrogen.errors import InputError, SourceLocation

__all__ = ["read_text", "write_atomic"]


def read_text(path: str | os.PathLike[str], what: str = "file") -> str:
    """Return the text of ``path`` or raise :class:`InputError` naming it."""
    p = Path(path)
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"no such {what}", _loc(p)) from None
    except IsADirectoryError:
        raise InputError(f"expected a {what}, found a directory", _loc(p)) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not a text file ({exc.reason})", _loc(p)) from None
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror}", _loc(p)) from None


def write_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` so that readers see the old file or the new one, never half.

    The text goes to a temporary file in the same directory, which then replaces ``path``.
    """
    p = Path(path)
    directory = p.parent if str(p.parent) else Path(".")
    if not directory.is_dir():
        raise InputError("the output directory does not exist", _loc(directory))
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        # mkstemp makes the file private; give it the mode a plain open() would
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _loc(p: Path) -> SourceLocation:
    return SourceLocation(str(p))
