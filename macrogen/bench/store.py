"""The results store: one SQLite file, one row per finished run.

The parent process of a benchmark is the only writer; each row is written in one transaction
when its run ends (WAL journal), so an interrupted benchmark keeps every finished run and a
new one resumes where it stopped. A ``meta`` table marks the file as a macrogen store.

Tables::

    meta(key TEXT PRIMARY KEY, value TEXT)        -- application, schema_version, created
    encoding_order(name TEXT PRIMARY KEY, position INTEGER)   -- report column order
    runs(id INTEGER PRIMARY KEY, <one column per field of Record>,
         UNIQUE(encoding, encoding_hash, instance, instance_hash, mode, timeout_s,
                planner_args))
"""

from __future__ import annotations

import os
import sqlite3
from collections.abc import Iterable, Mapping
from dataclasses import astuple, dataclass, fields
from datetime import UTC, datetime
from pathlib import Path
from types import TracebackType
from typing import Any
from urllib.parse import quote

from macrogen.bench.tasks import RunKey
from macrogen.errors import InputError, SourceLocation

__all__ = ["APPLICATION", "SCHEMA_VERSION", "STATUSES", "Record", "Store"]

APPLICATION = "macrogen-bench"
SCHEMA_VERSION = 1
STATUSES = ("solved", "no_plan", "timeout", "memout", "error")

_SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE encoding_order (name TEXT PRIMARY KEY, position INTEGER NOT NULL);
CREATE TABLE runs (
    id INTEGER PRIMARY KEY,
    encoding TEXT NOT NULL,
    encoding_hash TEXT NOT NULL,
    encoding_files TEXT NOT NULL,
    instance TEXT NOT NULL,
    instance_path TEXT NOT NULL,
    instance_hash TEXT NOT NULL,
    links INTEGER NOT NULL,
    angles INTEGER NOT NULL,
    mode TEXT NOT NULL,
    timeout_s REAL NOT NULL,
    memory_limit_mb INTEGER,
    grace_s REAL NOT NULL,
    planner_args TEXT NOT NULL,
    status TEXT NOT NULL
        CHECK (status IN ('solved', 'no_plan', 'timeout', 'memout', 'error')),
    planner_status TEXT,
    optimal INTEGER,
    length INTEGER,
    wall_s REAL NOT NULL,
    user_s REAL NOT NULL,
    sys_s REAL NOT NULL,
    peak_rss_kib INTEGER NOT NULL,
    ground_s REAL,
    solve_s REAL,
    planner_total_s REAL,
    horizons INTEGER,
    exit_code INTEGER,
    message TEXT NOT NULL,
    stderr_tail TEXT NOT NULL,
    plan TEXT,
    solver_version TEXT NOT NULL,
    machine TEXT NOT NULL,
    cpus INTEGER NOT NULL,
    platform TEXT NOT NULL,
    python TEXT NOT NULL,
    started_at TEXT NOT NULL,
    finished_at TEXT NOT NULL,
    UNIQUE (encoding, encoding_hash, instance, instance_hash, mode, timeout_s, planner_args)
);
CREATE INDEX runs_by_encoding ON runs (encoding, links, angles);
"""


@dataclass(frozen=True)
class Record:
    """One finished run, as stored (one field per column of ``runs`` but ``id``).

    Times are seconds; ``wall_s`` is the wall-clock time of the whole planner process as the
    runner measured it (what PAR10 counts), ``planner_total_s`` the planner's own figure.
    ``peak_rss_kib`` is the planner's own peak (``VmHWM``, see :mod:`macrogen.memory`).
    ``exit_code`` is negative for a signal.
    JSON columns: ``encoding_files`` (``[{"path", "sha256"}]``), ``planner_args`` (a list),
    ``plan`` (the planner's plan). Timestamps are ISO 8601 in UTC.
    """

    encoding: str
    encoding_hash: str
    encoding_files: str
    instance: str
    instance_path: str
    instance_hash: str
    links: int
    angles: int
    mode: str
    timeout_s: float
    memory_limit_mb: int | None
    grace_s: float
    planner_args: str
    status: str
    planner_status: str | None
    optimal: bool | None
    length: int | None
    wall_s: float
    user_s: float
    sys_s: float
    peak_rss_kib: int
    ground_s: float | None
    solve_s: float | None
    planner_total_s: float | None
    horizons: int | None
    exit_code: int | None
    message: str
    stderr_tail: str
    plan: str | None
    solver_version: str
    machine: str
    cpus: int
    platform: str
    python: str
    started_at: str
    finished_at: str

    @property
    def key(self) -> RunKey:
        return (
            self.encoding,
            self.encoding_hash,
            self.instance,
            self.instance_hash,
            self.mode,
            float(self.timeout_s),
            self.planner_args,
        )

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    def to_json(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str) -> Record:
        """A record from a JSON object (a Slurm result file), checking its fields."""
        names = [f.name for f in fields(cls)]
        missing = [n for n in names if n not in data]
        extra = sorted(set(data) - set(names))
        if missing or extra:
            detail = f"missing {', '.join(missing)}" if missing else f"unknown {', '.join(extra)}"
            raise InputError(f"not a macrogen result ({detail})", SourceLocation(where))
        for f in fields(cls):
            if not _fits(data[f.name], str(f.type)):
                raise InputError(f"bad value for {f.name}: {data[f.name]!r}", SourceLocation(where))
        record = cls(**{n: data[n] for n in names})
        if record.status not in STATUSES:
            raise InputError(f"unknown status {record.status!r}", SourceLocation(where))
        return record

    @classmethod
    def _from_row(cls, row: sqlite3.Row) -> Record:
        values = {f.name: row[f.name] for f in fields(cls)}
        if values["optimal"] is not None:
            values["optimal"] = bool(values["optimal"])
        return cls(**values)


_COLUMNS = tuple(f.name for f in fields(Record))
_INSERT = (
    f"INSERT OR IGNORE INTO runs ({', '.join(_COLUMNS)}) VALUES ({', '.join('?' * len(_COLUMNS))})"
)
_DELETE_KEY = (
    "DELETE FROM runs WHERE encoding = ? AND encoding_hash = ? AND instance = ? "
    "AND instance_hash = ? AND mode = ? AND timeout_s = ? AND planner_args = ?"
)


class Store:
    """An open results store; use :meth:`create_or_open` or :meth:`open_existing`."""

    def __init__(self, connection: sqlite3.Connection, path: Path) -> None:
        self._db = connection
        self.path = path

    # -- opening ---------------------------------------------------------------------------

    @classmethod
    def create_or_open(cls, path: str | os.PathLike[str]) -> Store:
        """Open the store at ``path`` for writing, creating it if there is none."""
        p = Path(path)
        if p.exists() and p.is_dir():
            raise InputError("expected a results store, found a directory", SourceLocation(str(p)))
        if not p.parent.is_dir():
            raise InputError("the directory of the store does not exist", SourceLocation(str(p)))
        store = cls(_connect(p, f"file:{_uri_path(p)}?mode=rwc"), p)
        try:
            if not _tables(store._db, p):
                store._create()
            store._check()
            store._db.execute("PRAGMA journal_mode=WAL")
        except BaseException:
            store.close()
            raise
        return store

    @classmethod
    def open_existing(cls, path: str | os.PathLike[str]) -> Store:
        """Open an existing store read-only; :class:`InputError` if it is not one."""
        p = Path(path)
        if not p.is_file():
            what = "not a file" if p.exists() else "no such results store"
            raise InputError(what, SourceLocation(str(p)))
        store = cls(_connect(p, f"file:{_uri_path(p)}?mode=ro"), p)
        try:
            store._check()
        except BaseException:
            store.close()
            raise
        return store

    def _create(self) -> None:
        created = datetime.now(UTC).isoformat(timespec="seconds")
        with self._db:
            self._db.executescript(_SCHEMA)
            self._db.executemany(
                "INSERT INTO meta (key, value) VALUES (?, ?)",
                [
                    ("application", APPLICATION),
                    ("schema_version", str(SCHEMA_VERSION)),
                    ("created", created),
                ],
            )

    def _check(self) -> None:
        where = SourceLocation(str(self.path))
        tables = _tables(self._db, self.path)
        if "meta" not in tables:
            raise InputError("not a macrogen results store (no meta table)", where)
        meta = dict(self._db.execute("SELECT key, value FROM meta").fetchall())
        if meta.get("application") != APPLICATION:
            raise InputError("not a macrogen results store", where)
        if meta.get("schema_version") != str(SCHEMA_VERSION):
            raise InputError(
                f"results store of schema version {meta.get('schema_version')}, "
                f"this macrogen reads version {SCHEMA_VERSION}",
                where,
            )
        if not {"runs", "encoding_order"} <= tables:
            raise InputError("damaged macrogen results store (tables missing)", where)

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    # -- writing ---------------------------------------------------------------------------

    def register_encodings(self, names: Iterable[str]) -> None:
        """Remember the order in which encodings were first given (the report's columns)."""
        with self._db:
            for name in names:
                self._db.execute(
                    "INSERT OR IGNORE INTO encoding_order (name, position) "
                    "VALUES (?, (SELECT COUNT(*) FROM encoding_order))",
                    (name,),
                )

    def put(self, record: Record, *, replace: bool = False) -> bool:
        """Store ``record`` in one transaction; False if its key is stored and not replaced."""
        with self._db:
            if replace:
                self._db.execute(_DELETE_KEY, record.key)
            cursor = self._db.execute(_INSERT, _row(record))
            return cursor.rowcount == 1

    # -- reading ---------------------------------------------------------------------------

    def statuses(self) -> dict[RunKey, str]:
        """The status stored for each run key."""
        rows = self._db.execute(
            "SELECT encoding, encoding_hash, instance, instance_hash, mode, timeout_s, "
            "planner_args, status FROM runs"
        ).fetchall()
        return {(r[0], r[1], r[2], r[3], r[4], float(r[5]), r[6]): r[7] for r in rows}

    def records(self) -> list[Record]:
        """Every stored run, in the order of writing."""
        rows = self._db.execute(f"SELECT {', '.join(_COLUMNS)} FROM runs ORDER BY id").fetchall()
        return [Record._from_row(r) for r in rows]

    def encoding_order(self) -> list[str]:
        rows = self._db.execute("SELECT name FROM encoding_order ORDER BY position, name")
        return [r[0] for r in rows]


_TYPES: dict[str, tuple[type, ...]] = {
    "str": (str,),
    "int": (int,),
    "float": (int, float),
    "bool": (bool,),
}


def _fits(value: object, annotation: str) -> bool:
    """Whether a JSON value fits a field annotated ``annotation`` (``int | None``, ...)."""
    kinds = [k.strip() for k in annotation.split("|")]
    if value is None:
        return "None" in kinds
    return any(isinstance(value, _TYPES[k]) for k in kinds if k in _TYPES)


def _row(record: Record) -> tuple[Any, ...]:
    values = list(astuple(record))
    index = _COLUMNS.index("optimal")
    if values[index] is not None:
        values[index] = int(values[index])
    return tuple(values)


def _uri_path(p: Path) -> str:
    return quote(str(p.absolute()))


def _connect(p: Path, uri: str) -> sqlite3.Connection:
    try:
        db = sqlite3.connect(uri, uri=True, timeout=30.0)
    except sqlite3.Error as exc:
        raise InputError(f"cannot open results store: {exc}", SourceLocation(str(p))) from None
    db.row_factory = sqlite3.Row
    return db


def _tables(db: sqlite3.Connection, p: Path) -> set[str]:
    try:
        rows = db.execute("SELECT name FROM sqlite_master WHERE type = 'table'").fetchall()
    except sqlite3.DatabaseError as exc:
        raise InputError(f"not a macrogen results store ({exc})", SourceLocation(str(p))) from None
    return {r[0] for r in rows}
