"""Reading inputs with clear errors, writing outputs atomically, and never writing an output
over an input.

:func:`refuse_overwriting` is what every command calls before it does any work: an output
path that is one of the command's inputs (the same path once resolved, or the same file by
device and inode: a symbolic or hard link to it), or that two outputs share, is refused with
one line at the output's place.
"""

from __future__ import annotations

import contextlib
import os
import signal
import stat
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from macrogen.errors import InputError, MacrogenError, SourceLocation
from macrogen.processes import at_hard_stop

__all__ = [
    "Named",
    "atomic_output",
    "files_under",
    "read_text",
    "refuse_duplicates",
    "refuse_overwriting",
    "store_files",
    "writable",
    "write_atomic",
]


@dataclass(frozen=True)
class Named:
    """A path and what it is to the command (``--out``, ``the macro spec``), for messages."""

    role: str
    path: Path

    @classmethod
    def of(cls, role: str, path: str | os.PathLike[str]) -> Named:
        return cls(role, Path(path))


def _identity(p: Path) -> tuple[int, int] | None:
    try:
        st = p.stat()
    except (OSError, ValueError):
        return None
    return (st.st_dev, st.st_ino)


def _resolved(p: Path) -> Path:
    try:
        return p.resolve()
    except (OSError, RuntimeError, ValueError):
        return p.absolute()


def refuse_overwriting(outputs: Iterable[Named], inputs: Iterable[Named]) -> None:
    """Raise :class:`InputError` (at the output) when an output would replace an input.

    An output is refused when its resolved path or its (device, inode) is an input's, and
    when two outputs are one file. Inputs are the files the command reads (a directory of
    inputs is given as the files in it that the command reads, see :func:`files_under`);
    inputs that do not exist are compared by path only (the command refuses them itself).
    """
    ins = [(n, _resolved(n.path), _identity(n.path)) for n in _with_includes(inputs)]
    seen: list[tuple[Named, Path, tuple[int, int] | None]] = []
    for out in outputs:
        where = SourceLocation(str(out.path))
        writable(out.path)  # a read-only file or a device: said before any work is done
        resolved, identity = _resolved(out.path), _identity(out.path)
        for n, path, ident in ins:
            if path == resolved or (identity is not None and identity == ident):
                raise InputError(
                    f"the output ({out.role}) is {n.role}, {n.path}: refusing to overwrite an "
                    "input; give another path",
                    where,
                )
        for other, path, ident in seen:
            if path == resolved or (identity is not None and identity == ident):
                raise InputError(
                    f"two outputs are one file: {out.role} and {other.role} ({other.path})", where
                )
        seen.append((out, resolved, identity))


def _with_includes(inputs: Iterable[Named]) -> list[Named]:
    """``inputs`` and the files their ``#include "file".`` directives read, to any depth:
    clingo reads those too, so an output must not replace one either."""
    out = list(inputs)
    seen = {_resolved(n.path) for n in out}
    todo = list(out)
    while todo:
        n = todo.pop()
        for path in _included(n.path):
            if _resolved(path) not in seen:
                seen.add(_resolved(path))
                included = Named(f"a file that {n.path} includes", path)
                out.append(included)
                todo.append(included)
    return out


def _included(path: Path) -> list[Path]:
    """The files ``path`` includes; none for a file that cannot be read as a program (the
    command says what is wrong with it when it reads it)."""
    try:
        text = path.read_text(encoding="utf-8") if path.is_file() else ""
    except (OSError, UnicodeDecodeError):
        return []
    if "#include" not in text:
        return []
    from macrogen.asp.parsing import file_includes  # the program lexer (clingo's edge)

    try:
        return [Path(p) for _, _, p in file_includes(str(path), text)]
    except MacrogenError:
        return []


def files_under(
    role: str, paths: Iterable[str | os.PathLike[str]], suffixes: tuple[str, ...]
) -> list[Named]:
    """The inputs named by ``paths``: each file as given, each directory as the files under it
    (recursively) whose suffix is one of ``suffixes``."""
    out: list[Named] = []
    for p in map(Path, paths):
        if p.is_dir():
            with contextlib.suppress(OSError):
                out += [Named(role, f) for f in p.rglob("*") if f.suffix in suffixes]
        else:
            out.append(Named(role, p))
    return out


def store_files(role: str, path: str | os.PathLike[str]) -> list[Named]:
    """A SQLite file and the journal files beside it, which are part of it."""
    p = Path(path)
    return [Named(role, p)] + [
        Named(role, p.with_name(p.name + suffix)) for suffix in ("-wal", "-shm", "-journal")
    ]


def refuse_duplicates(files: Sequence[Named]) -> None:
    """Raise :class:`InputError` (at the second) when one file is given twice: clingo would
    read it twice (and refuse its constants as redefined)."""
    seen: list[tuple[Named, Path, tuple[int, int] | None]] = []
    for n in files:
        resolved, identity = _resolved(n.path), _identity(n.path)
        for other, path, ident in seen:
            if path == resolved or (identity is not None and identity == ident):
                raise InputError(
                    f"this file is given twice ({other.role} and {n.role}): give each file once",
                    SourceLocation(str(n.path)),
                )
        seen.append((n, resolved, identity))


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
        raise InputError(f"not a text file ({exc.reason} at byte {exc.start})", _loc(p)) from None
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror}", _loc(p)) from None


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike[str], binary: bool = False) -> Iterator[IO[Any]]:
    """A handle whose content replaces ``path`` only when the block ends without an error:
    readers see the old file or the new one, never half.

    The content goes to a temporary file in the same directory, which then replaces ``path``
    with the mode a plain ``open()`` would give it.
    """
    p = writable(Path(path))
    directory = p.parent if str(p.parent) else Path(".")
    if not directory.is_dir():
        raise InputError("the output directory does not exist", _loc(directory))
    # Ctrl-C and SIGTERM raise exceptions (see macrogen.processes): held back while the
    # temporary file is made, so that the clean-up below always knows it.
    tmp: str | None = None
    try:
        with _signals_held():
            try:
                fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=directory)
            except OSError as exc:
                raise InputError(f"cannot write here: {exc.strerror}", _loc(p)) from None
            _LIVE.add(tmp)
        with os.fdopen(fd, "wb" if binary else "w", encoding=None if binary else "utf-8") as h:
            yield h
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes the file private
        os.replace(tmp, p)
    except BaseException:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        _LIVE.discard(tmp or "")


def writable(p: Path) -> Path:
    """The file to replace for output ``p``: its target when it is a symbolic link (the link
    stays a link). A directory, a device, a pipe or a read-only file is refused: replacing
    it with a regular file would destroy what it is."""
    given = p
    if p.is_symlink():
        p = _resolved(p)
    try:
        st = given.stat()  # through a link: what it points to
    except FileNotFoundError:
        return p
    except OSError as exc:
        raise InputError(f"cannot write here: {exc.strerror}", _loc(given)) from None
    if stat.S_ISDIR(st.st_mode):
        raise InputError("is a directory: give a file to write", _loc(given))
    if not stat.S_ISREG(st.st_mode):
        raise InputError(
            "is not a regular file (a device, a pipe or a socket): give a file to write",
            _loc(given),
        )
    if not st.st_mode & 0o222:
        raise InputError("is read-only: make it writable or give another path", _loc(given))
    return p


_LIVE: set[str] = set()  # temporary files being written, removed by a hard stop too


def _remove_live() -> None:
    for tmp in list(_LIVE):
        with contextlib.suppress(OSError):
            os.unlink(tmp)


at_hard_stop(_remove_live)


_HELD = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, _HELD)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def write_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically (see :func:`atomic_output`)."""
    with atomic_output(path) as handle:
        handle.write(text)


def _loc(p: Path) -> SourceLocation:
    return SourceLocation(str(p))
