"""What a benchmark runs: encodings, instances, settings, and the (encoding, instance) pairs.

Encodings come from ``NAME=PATH,...`` where a path may join several files with ``+`` (the
first is the encoding, the others are added to it). Instances come from a directory of
families, ``DIR/<family>/*.lp`` (or ``*.asp``): the family (the class of the instance) is the
name of its directory. The articulated-object domain names its classes ``<links>_<angles>``
(the published layout); for those, :func:`class_parameters` reads the two numbers, which the
store keeps in columns of their own and the report lays its tables out by.

>>> Settings(timeout=300, memory_mb=16384, mode="restart").planner_args_json
'[]'
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from macrogen.errors import InputError, SourceLocation

__all__ = [
    "INSTANCE_SUFFIXES",
    "MODES",
    "Encoding",
    "Instance",
    "RunKey",
    "Settings",
    "Task",
    "class_parameters",
    "discover_instances",
    "family_of",
    "load_encoding",
    "load_instance",
    "make_tasks",
    "parse_encodings",
    "sha256_file",
]

INSTANCE_SUFFIXES = (".lp", ".asp")
MODES = ("restart", "incremental")

_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*\Z")
_ARTICULATED = re.compile(r"([1-9][0-9]*)_([1-9][0-9]*)\Z")

# (encoding name, encoding hash, instance name, instance hash, mode, timeout, planner args)
RunKey = tuple[str, str, str, str, str, float, str]


def sha256_file(path: Path, what: str = "file") -> str:
    """The hex sha256 of the bytes of ``path``; :class:`InputError` if it cannot be read."""
    where = SourceLocation(str(path))
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except FileNotFoundError:
        raise InputError(f"no such {what}", where) from None
    except IsADirectoryError:
        raise InputError(f"expected a {what}, found a directory", where) from None
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror}", where) from None


@dataclass(frozen=True)
class Encoding:
    """A named encoding: its files (the first is the main one) and their digests; with a
    ``backend``, a Fast Downward configuration (``hmax``), planned by ``plan --backend fd``."""

    name: str
    files: tuple[Path, ...]
    file_hashes: tuple[str, ...]
    backend: str | None = None

    @property
    def sha256(self) -> str:
        """sha256 over the parts' hex digests, one per line, in order (and the Fast Downward
        configuration: another planner is another run)."""
        lines = [*self.file_hashes, *([f"fd:{self.backend}"] if self.backend else [])]
        return hashlib.sha256("\n".join(lines).encode()).hexdigest()

    def files_json(self) -> str:
        """The parts as JSON: ``[{"path": ..., "sha256": ...}, ...]``."""
        parts = [
            {"path": str(p), "sha256": h} for p, h in zip(self.files, self.file_hashes, strict=True)
        ]
        return json.dumps(parts)


def class_parameters(family: str) -> tuple[int | None, int | None]:
    """``(links, angles)`` of an articulated-object class named ``<links>_<angles>``;
    ``(None, None)`` for a family of any other name.

    >>> class_parameters("12_8"), class_parameters("blocks")
    ((12, 8), (None, None))
    """
    m = _ARTICULATED.match(family)
    return (int(m[1]), int(m[2])) if m else (None, None)


def family_of(instance_name: str) -> str:
    """The family of an instance named ``<family>/<file>``."""
    return instance_name.partition("/")[0] if "/" in instance_name else ""


@dataclass(frozen=True)
class Instance:
    """One instance file; ``name`` is ``<family>/<file>``, its identity in the store."""

    path: Path
    name: str
    family: str
    sha256: str

    @property
    def links(self) -> int | None:
        return class_parameters(self.family)[0]

    @property
    def angles(self) -> int | None:
        return class_parameters(self.family)[1]


@dataclass(frozen=True)
class Settings:
    """How every pair of a benchmark is run."""

    timeout: float
    memory_mb: int | None
    mode: str
    planner_args: tuple[str, ...] = ()
    grace: float = 10.0

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise InputError(f"unknown mode {self.mode!r} (expected one of {', '.join(MODES)})")
        if not self.timeout > 0:
            raise InputError(f"the timeout must be positive, not {self.timeout}")
        if self.memory_mb is not None and self.memory_mb <= 0:
            raise InputError(f"the memory limit must be positive, not {self.memory_mb}")
        if self.grace < 0:
            raise InputError(f"the grace period must not be negative, not {self.grace}")

    @property
    def planner_args_json(self) -> str:
        return json.dumps(list(self.planner_args))


@dataclass(frozen=True)
class Task:
    """One (encoding, instance) pair under its settings."""

    encoding: Encoding
    instance: Instance
    settings: Settings

    @property
    def mode(self) -> str:
        """The planner's mode, ``fd:CONFIG`` for an encoding planned by Fast Downward."""
        backend = self.encoding.backend
        return f"fd:{backend}" if backend else self.settings.mode

    @property
    def planner_args(self) -> tuple[str, ...]:
        """The extra planner options: the clingo planner's, none for Fast Downward (which
        refuses the clingo planner's options)."""
        return () if self.encoding.backend else self.settings.planner_args

    @property
    def key(self) -> RunKey:
        """What makes two runs the same run: a stored row with this key is not run again."""
        return (
            self.encoding.name,
            self.encoding.sha256,
            self.instance.name,
            self.instance.sha256,
            self.mode,
            float(self.settings.timeout),
            json.dumps(list(self.planner_args)),
        )

    @property
    def label(self) -> str:
        return f"{self.encoding.name}:{self.instance.name}"

    def to_json(self) -> dict[str, Any]:
        """Everything needed to run this task elsewhere (a Slurm array task)."""
        return {
            "encoding": self.encoding.name,
            "encoding_files": [str(p) for p in self.encoding.files],
            "encoding_file_hashes": list(self.encoding.file_hashes),
            "backend": self.encoding.backend,
            "instance": self.instance.name,
            "instance_path": str(self.instance.path),
            "instance_hash": self.instance.sha256,
            "family": self.instance.family,
            "timeout_s": self.settings.timeout,
            "memory_limit_mb": self.settings.memory_mb,
            "grace_s": self.settings.grace,
            "mode": self.settings.mode,
            "planner_args": list(self.settings.planner_args),
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any], where: str) -> Task:
        """Rebuild a task from :meth:`to_json`, checking that no file changed since."""
        try:
            files = [Path(p) for p in data["encoding_files"]]
            encoding = load_encoding(data["encoding"], files, data.get("backend"))
            name = str(data["instance"])
            family = str(data["family"]) if "family" in data else family_of(name)
            instance = load_instance(Path(data["instance_path"]), name, family)
            settings = Settings(
                timeout=float(data["timeout_s"]),
                memory_mb=data["memory_limit_mb"],
                mode=data["mode"],
                planner_args=tuple(data["planner_args"]),
                grace=float(data["grace_s"]),
            )
            hashes = (tuple(data["encoding_file_hashes"]), data["instance_hash"])
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"malformed task ({exc})", SourceLocation(where)) from None
        if hashes != (encoding.file_hashes, instance.sha256):
            raise InputError(
                f"the files of {encoding.name} on {instance.name} changed since the task was "
                "written; emit the job again",
                SourceLocation(where),
            )
        return cls(encoding, instance, settings)


def load_encoding(name: str, files: Sequence[Path], backend: str | None = None) -> Encoding:
    """An :class:`Encoding` from its name and files, hashing each file."""
    if backend is not None:
        from macrogen.pddl.fd import CONFIGS

        if backend not in CONFIGS:
            raise InputError(
                f"encoding {name}: unknown Fast Downward configuration 'fd:{backend}' "
                f"(expected one of {', '.join(f'fd:{c}' for c in CONFIGS)})"
            )
    if not _NAME.match(name):
        raise InputError(
            f"bad encoding name {name!r} (letters, digits, '_', '.', '-'; not first '_.-')"
        )
    if not files:
        raise InputError(f"encoding {name} has no file")
    hashes = tuple(sha256_file(p, "encoding file") for p in files)
    return Encoding(name, tuple(files), hashes, backend)


def parse_encodings(specs: Iterable[str]) -> tuple[Encoding, ...]:
    """Read ``NAME=PATH[+PATH...][@fd:CONFIG],...`` (several specs are joined), in the order
    given; ``@fd:CONFIG`` plans the encoding with Fast Downward in that configuration.

    Paths are made absolute, so that the store and Slurm tasks do not depend on the working
    directory.
    """
    encodings: list[Encoding] = []
    for spec in specs:
        for item in spec.split(","):
            item = item.strip()
            if not item:
                continue
            name, sep, paths = item.partition("=")
            if not sep or not name.strip() or not paths.strip():
                raise InputError(f"malformed --encodings item {item!r} (expected NAME=PATH)")
            paths, at, planner = paths.rpartition("@") if "@" in paths else (paths, "", "")
            backend = None
            if at:
                kind, colon, backend = planner.strip().partition(":")
                if kind != "fd" or not colon or not backend:
                    raise InputError(
                        f"malformed --encodings item {item!r} (expected NAME=PATH@fd:CONFIG)"
                    )
            parts = [p.strip() for p in paths.split("+")]
            if not all(parts):
                raise InputError(f"malformed --encodings item {item!r} (an empty file name)")
            files = [Path(p).absolute() for p in parts]
            twice = [f for k, f in enumerate(files) if f in files[:k]]
            if twice:
                # clingo would read it twice (its #const redefined): every run an error
                raise InputError(f"--encodings item {item!r} names {twice[0]} twice")
            encodings.append(load_encoding(name.strip(), files, backend))
    if not encodings:
        raise InputError("no encoding given (--encodings NAME=PATH,...)")
    seen: set[str] = set()
    for enc in encodings:
        if enc.name in seen:
            raise InputError(f"encoding name {enc.name} given twice")
        seen.add(enc.name)
    return tuple(encodings)


def load_instance(path: Path, name: str, family: str) -> Instance:
    return Instance(path, name, family, sha256_file(path, "instance"))


def _natural(text: str) -> list[tuple[int, int | str]]:
    """Sort key that puts ``i2`` before ``i10``."""
    return [(0, int(tok)) if tok.isdigit() else (1, tok) for tok in re.split(r"(\d+)", text) if tok]


def _family_order(family: str) -> tuple[int, int, int, list[tuple[int, int | str]]]:
    """Articulated classes by (links, angles) first, then the other families by name."""
    links, angles = class_parameters(family)
    if links is not None and angles is not None:
        return (0, links, angles, [])
    return (1, 0, 0, _natural(family))


def _family_dirs(directory: Path) -> list[Path]:
    found = [
        sub
        for sub in directory.iterdir()
        if sub.is_dir() and _NAME.match(sub.name) and _instance_files(sub)
    ]
    if not found and _NAME.match(directory.name) and _instance_files(directory):
        return [directory]  # DIR is one family itself
    return sorted(found, key=lambda d: _family_order(d.name))


def _instance_files(directory: Path) -> list[Path]:
    try:
        entries = list(directory.iterdir())
    except OSError:
        return []
    files = [p for p in entries if p.suffix in INSTANCE_SUFFIXES and p.is_file()]
    return sorted(files, key=lambda p: _natural(p.name))


def discover_instances(directory: str | Path) -> tuple[Instance, ...]:
    """Every instance of ``DIR/<family>/*.lp|*.asp``, by family then file name.

    ``DIR`` may also be one family directory itself (when no directory in it holds
    instances). Families are named like encodings (letters, digits, ``_.-``).
    """
    root = Path(directory).absolute()
    if not root.is_dir():
        what = "not a directory" if root.exists() else "no such instance directory"
        raise InputError(what, SourceLocation(str(directory)))
    try:
        families = _family_dirs(root)
    except OSError as exc:
        raise InputError(
            f"cannot read the directory: {exc.strerror}", SourceLocation(str(directory))
        ) from None
    instances = [
        load_instance(path, f"{family.name}/{path.name}", family.name)
        for family in families
        for path in _instance_files(family)
    ]
    if not instances:
        raise InputError(
            "no instances found (expected <family>/*.lp or *.asp, e.g. <links>_<angles>/*.lp)",
            SourceLocation(str(directory)),
        )
    return tuple(instances)


def make_tasks(
    encodings: Sequence[Encoding], instances: Sequence[Instance], settings: Settings
) -> list[Task]:
    """Every pair, instance by instance, so that a partial run covers all encodings evenly."""
    return [Task(enc, inst, settings) for inst in instances for enc in encodings]
