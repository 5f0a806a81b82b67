"""The results store: one SQLite file, one row per finished run, and the claims of the runs
in progress.

Each row is written in one transaction when its run ends (WAL journal), so an interrupted
benchmark keeps every finished run and a new one resumes where it stopped. Several benchmark
processes may share one store (on one machine, or on a file system whose locks SQLite can
trust, see docs/cli-bench.md): before a process runs a pair it *claims* it, in a transaction
that also checks that no row and no live claim of another process is there; it writes the
row and drops the claim in one transaction, and drops its remaining claims when it exits. A
claim whose process is gone (same host, pid no longer alive) or that is older than the run's
time limit plus its grace (``stale_after``) is taken over. So concurrent or resumed runs share
the work and no pair runs twice.

A ``meta`` table marks the file as a macrogen store. The schema is created in one
transaction, so a second process never sees tables without their ``meta`` rows.

Tables (schema version 2)::

    meta(key TEXT PRIMARY KEY, value TEXT)        -- application, schema_version, created
    encoding_order(name TEXT PRIMARY KEY, position INTEGER)   -- report column order
    runs(id INTEGER PRIMARY KEY, <one column per field of Record>,
         UNIQUE(encoding, encoding_hash, instance, instance_hash, mode, timeout_s,
                planner_args))
    claims(<the run key>, claimed_by TEXT, pid, host, token, claimed_at TEXT, stale_at REAL)

Version 1 had ``links`` and ``angles`` NOT NULL and no ``family`` nor ``claims``: it is
read as it is (``family`` is the instance's directory), and migrated in one transaction when
it is opened for writing.
"""

from __future__ import annotations

import contextlib
import os
import socket
import sqlite3
import time
import uuid
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import astuple, dataclass, fields
from datetime import UTC, datetime
from pathlib import Path
from types import TracebackType
from typing import Any
from urllib.parse import quote

from macrogen.bench.tasks import RunKey, family_of
from macrogen.errors import InputError, SourceLocation

__all__ = ["APPLICATION", "SCHEMA_VERSION", "STATUSES", "Record", "Store"]

APPLICATION = "macrogen-bench"
SCHEMA_VERSION = 2
READABLE_VERSIONS = ("1", "2")
STATUSES = ("solved", "no_plan", "timeout", "memout", "error")

_KEY_COLUMNS = (
    "encoding",
    "encoding_hash",
    "instance",
    "instance_hash",
    "mode",
    "timeout_s",
    "planner_args",
)

_RUNS = """
CREATE TABLE {name} (
    id INTEGER PRIMARY KEY,
    encoding TEXT NOT NULL,
    encoding_hash TEXT NOT NULL,
    encoding_files TEXT NOT NULL,
    instance TEXT NOT NULL,
    instance_path TEXT NOT NULL,
    instance_hash TEXT NOT NULL,
    family TEXT NOT NULL,
    links INTEGER,
    angles INTEGER,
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
    peak_rss_kib INTEGER,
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
)"""

_SCHEMA = (
    "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    "CREATE TABLE encoding_order (name TEXT PRIMARY KEY, position INTEGER NOT NULL)",
    _RUNS.format(name="runs"),
    "CREATE INDEX runs_by_family ON runs (encoding, family)",
    """CREATE TABLE claims (
    encoding TEXT NOT NULL,
    encoding_hash TEXT NOT NULL,
    instance TEXT NOT NULL,
    instance_hash TEXT NOT NULL,
    mode TEXT NOT NULL,
    timeout_s REAL NOT NULL,
    planner_args TEXT NOT NULL,
    claimed_by TEXT NOT NULL,
    pid INTEGER NOT NULL,
    host TEXT NOT NULL,
    token TEXT NOT NULL,
    claimed_at TEXT NOT NULL,
    stale_at REAL NOT NULL,
    PRIMARY KEY (encoding, encoding_hash, instance, instance_hash, mode, timeout_s, planner_args)
)""",
)


@dataclass(frozen=True)
class Record:
    """One finished run, as stored (one field per column of ``runs`` but ``id``).

    Times are seconds; ``wall_s`` is the wall-clock time of the whole planner process as the
    runner measured it (what PAR10 counts), ``planner_total_s`` the planner's own figure.
    ``family`` is the instance's class (its directory); ``links`` and ``angles`` are that
    class's parameters when it is named ``<links>_<angles>`` (the articulated-object layout),
    else None. ``peak_rss_kib`` is the planner's own peak (``VmHWM``, see
    :mod:`macrogen.memory`), None when the planner ended before it could be measured.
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
    family: str
    links: int | None
    angles: int | None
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
    peak_rss_kib: int | None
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
        """A record from a JSON object (a Slurm result file), checking its fields.

        A result written by a macrogen of store version 1 has no ``family``: it is the
        instance's directory, as when a version-1 store is read."""
        names = [f.name for f in fields(cls)]
        if "family" not in data and isinstance(data.get("instance"), str):
            data = {**data, "family": family_of(data["instance"])}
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
# how a version-1 store gives the columns that version 2 added
_V1_COLUMNS = {"family": "substr(instance, 1, instr(instance, '/') - 1) AS family"}
_INSERT = (
    f"INSERT OR IGNORE INTO runs ({', '.join(_COLUMNS)}) VALUES ({', '.join('?' * len(_COLUMNS))})"
)
_WHERE_KEY = " AND ".join(f"{c} = ?" for c in _KEY_COLUMNS)
# the columns that version 1 and 2 share, for the migration
_V1_SHARED = tuple(c for c in _COLUMNS if c != "family")


@dataclass(frozen=True)
class Claim:
    """Who holds a pair: ``claimed_by`` is ``pid@host``."""

    claimed_by: str
    pid: int
    host: str
    token: str
    claimed_at: str
    stale_at: float


def _writable(p: Path) -> Path:
    """``p``, when a store may be created or written there."""
    if p.exists() and p.is_dir():
        raise InputError("expected a results store, found a directory", SourceLocation(str(p)))
    if not p.parent.is_dir():
        raise InputError("the directory of the store does not exist", SourceLocation(str(p)))
    if p.exists() and not os.access(p, os.R_OK | os.W_OK):
        raise InputError("cannot write the results store (permission denied)", _at(p))
    return p


def _claim_of(db: sqlite3.Connection, key: RunKey) -> Claim | None:
    row = db.execute(
        f"SELECT claimed_by, pid, host, token, claimed_at, stale_at FROM claims WHERE {_WHERE_KEY}",
        key,
    ).fetchone()
    return None if row is None else Claim(*row)


def _stale(claim: Claim, now: float, host: str) -> bool:
    """Whether ``claim`` may be taken over: too old, or its process (on ``host``) gone."""
    if now >= claim.stale_at:
        return True
    return claim.host == host and not _pid_alive(claim.pid)


def _pid_alive(pid: int) -> bool:
    """Whether process ``pid`` (on this host) still runs: a zombie, killed but not yet
    reaped by its parent, has stopped and holds its claims no more."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return True  # no /proc: signal 0 is all there is to ask
    return stat.rpartition(")")[2].split()[:1] != ["Z"]


class Store:
    """An open results store; use :meth:`create_or_open` or :meth:`open_existing`."""

    def __init__(self, connection: sqlite3.Connection, path: Path) -> None:
        self._db = connection
        self.path = path
        self.version = SCHEMA_VERSION
        self.host = socket.gethostname()
        self.pid = os.getpid()
        self.token = uuid.uuid4().hex  # this process's claims

    # -- opening ---------------------------------------------------------------------------

    @classmethod
    def create_or_open(cls, path: str | os.PathLike[str]) -> Store:
        """Open the store at ``path`` for writing, creating it (or migrating a version-1
        store) if needed, in one transaction."""
        p = _writable(Path(path))
        store = cls(_connect(p, f"file:{_uri_path(p)}?mode=rwc"), p)
        try:
            store._initialise()
        except BaseException:
            store.close()
            raise
        return store

    @classmethod
    def open_existing(cls, path: str | os.PathLike[str]) -> Store:
        """Open an existing store read-only; :class:`InputError` if it is not one.

        A store in a directory this process cannot write is read as an immutable file
        (SQLite cannot make its shared-memory file there)."""
        p = Path(path)
        if not p.is_file():
            what = "not a file" if p.exists() else "no such results store"
            raise InputError(what, SourceLocation(str(p)))
        if not os.access(p, os.R_OK):
            raise InputError("cannot read the results store (permission denied)", _at(p))
        uri = f"file:{_uri_path(p)}?mode=ro"
        if not os.access(p.parent, os.W_OK | os.X_OK):
            uri += "&immutable=1"
        store = cls(_connect(p, uri), p)
        try:
            store._check()
        except BaseException:
            store.close()
            raise
        return store

    def _initialise(self) -> None:
        if _tables(self._db, self.path):
            self._check()  # refuse what is not a store before touching it
        with contextlib.suppress(sqlite3.OperationalError):  # busy: it stays as it is
            self._db.execute("PRAGMA journal_mode=WAL")
        with self._write():
            tables = _tables(self._db, self.path)
            if not tables:
                _create(self._db)
            elif _meta(self._db, self.path).get("schema_version") == "1":
                _migrate(self._db)
        self._check()

    def _check(self) -> None:
        self.version = _check_schema(self._db, self.path)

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

    @contextlib.contextmanager
    def _write(self) -> Iterator[sqlite3.Connection]:
        """One write transaction, taken at its start (BEGIN IMMEDIATE): what it reads, no
        other process changes before it commits."""
        try:
            self._db.execute("BEGIN IMMEDIATE")
        except sqlite3.OperationalError as exc:
            raise InputError(f"cannot write the results store: {exc}", _at(self.path)) from None
        except sqlite3.DatabaseError as exc:
            raise InputError(f"not a macrogen results store ({exc})", _at(self.path)) from None
        try:
            yield self._db
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        try:
            self._db.execute("COMMIT")
        except sqlite3.OperationalError as exc:
            with contextlib.suppress(sqlite3.Error):
                self._db.execute("ROLLBACK")
            raise InputError(f"cannot write the results store: {exc}", _at(self.path)) from None

    # -- writing ---------------------------------------------------------------------------

    def register_encodings(self, names: Iterable[str]) -> None:
        """Remember the order in which encodings were first given (the report's columns)."""
        with self._write() as db:
            for name in names:
                db.execute(
                    "INSERT OR IGNORE INTO encoding_order (name, position) "
                    "VALUES (?, (SELECT COUNT(*) FROM encoding_order))",
                    (name,),
                )

    def put(self, record: Record, *, replace: bool = False) -> bool:
        """Store ``record`` in one transaction, dropping this process's claim of its pair;
        False if its key is stored and not replaced."""
        with self._write() as db:
            if replace:
                db.execute(f"DELETE FROM runs WHERE {_WHERE_KEY}", record.key)
            cursor = db.execute(_INSERT, _row(record))
            if self.version >= 2:
                db.execute(
                    f"DELETE FROM claims WHERE {_WHERE_KEY} AND token = ?",
                    (*record.key, self.token),
                )
            return cursor.rowcount == 1

    def claim(self, key: RunKey, *, stale_after: float, replaceable: int | None = None) -> bool:
        """Claim the pair ``key`` for this process; False if another process did it or is doing
        it.

        The pair is free when it has no row (or only the row of id ``replaceable``, which a
        ``--retry`` replaces) and no claim of a live process. A claim is stale, and taken over,
        when its process is gone (same host) or it is older than ``stale_after`` seconds.
        """
        now = time.time()
        with self._write() as db:
            row = db.execute(f"SELECT id FROM runs WHERE {_WHERE_KEY}", key).fetchone()
            if row is not None and row[0] != replaceable:
                return False
            held = _claim_of(db, key)
            if held is not None and held.token != self.token and not _stale(held, now, self.host):
                return False
            db.execute(
                f"INSERT OR REPLACE INTO claims ({', '.join(_KEY_COLUMNS)}, claimed_by, pid, "
                "host, token, claimed_at, stale_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    *key,
                    f"{self.pid}@{self.host}",
                    self.pid,
                    self.host,
                    self.token,
                    datetime.fromtimestamp(now, UTC).isoformat(timespec="milliseconds"),
                    now + stale_after,
                ),
            )
        return True

    def release_claims(self) -> int:
        """Drop every claim of this process (its runs that did not finish); how many."""
        if self.version < 2:
            return 0
        with self._write() as db:
            return db.execute("DELETE FROM claims WHERE token = ?", (self.token,)).rowcount

    # -- reading ---------------------------------------------------------------------------

    def statuses(self) -> dict[RunKey, str]:
        """The status stored for each run key."""
        return {key: status for key, (status, _) in self.stored().items()}

    def stored(self) -> dict[RunKey, tuple[str, int]]:
        """The status and row id stored for each run key."""
        rows = self._db.execute(
            f"SELECT {', '.join(_KEY_COLUMNS)}, status, id FROM runs"
        ).fetchall()
        return {(r[0], r[1], r[2], r[3], r[4], float(r[5]), r[6]): (r[7], r[8]) for r in rows}

    def claims(self) -> dict[RunKey, Claim]:
        """The claims of pairs being run (by this process or others)."""
        if self.version < 2:
            return {}
        rows = self._db.execute(
            f"SELECT {', '.join(_KEY_COLUMNS)}, claimed_by, pid, host, token, claimed_at, "
            "stale_at FROM claims"
        ).fetchall()
        return {(r[0], r[1], r[2], r[3], r[4], float(r[5]), r[6]): Claim(*r[7:]) for r in rows}

    def records(self) -> list[Record]:
        """Every stored run, in the order of writing."""
        columns = _COLUMNS if self.version >= 2 else [_V1_COLUMNS.get(c, c) for c in _COLUMNS]
        rows = self._db.execute(f"SELECT {', '.join(columns)} FROM runs ORDER BY id").fetchall()
        return [Record._from_row(r) for r in rows]

    def encoding_order(self) -> list[str]:
        rows = self._db.execute("SELECT name FROM encoding_order ORDER BY position, name")
        return [r[0] for r in rows]


def _create(db: sqlite3.Connection) -> None:
    created = datetime.now(UTC).isoformat(timespec="seconds")
    for statement in _SCHEMA:
        db.execute(statement)
    db.executemany(
        "INSERT INTO meta (key, value) VALUES (?, ?)",
        [
            ("application", APPLICATION),
            ("schema_version", str(SCHEMA_VERSION)),
            ("created", created),
        ],
    )


def _migrate(db: sqlite3.Connection) -> None:
    """Version 1 to 2, inside the caller's transaction: ``family`` from the instance's
    directory, ``links``/``angles``/``peak_rss_kib`` nullable, the ``claims`` table."""
    shared = ", ".join(_V1_SHARED)
    db.execute(_RUNS.format(name="runs_v2"))
    db.execute(
        f"INSERT INTO runs_v2 (id, {shared}, family) "
        f"SELECT id, {shared}, {_V1_COLUMNS['family'].split(' AS ')[0]} FROM runs"
    )
    db.execute("DROP TABLE runs")
    db.execute("ALTER TABLE runs_v2 RENAME TO runs")
    for statement in _SCHEMA[3:]:  # the index and the claims
        db.execute(statement)
    migrated = datetime.now(UTC).isoformat(timespec="seconds")
    db.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", ("2",))
    db.execute(
        "INSERT OR REPLACE INTO meta (key, value) VALUES ('migrated_from_1', ?)", (migrated,)
    )


def _meta(db: sqlite3.Connection, path: Path) -> dict[str, str]:
    try:
        return dict(db.execute("SELECT key, value FROM meta").fetchall())
    except sqlite3.DatabaseError as exc:
        raise InputError(f"not a macrogen results store ({exc})", _at(path)) from None


def _check_schema(db: sqlite3.Connection, path: Path) -> int:
    """The schema version of the store ``db``, when it is a macrogen store this reads."""
    where = _at(path)
    tables = _tables(db, path)
    if "meta" not in tables:
        raise InputError("not a macrogen results store (no meta table)", where)
    meta = _meta(db, path)
    if meta.get("application") != APPLICATION:
        raise InputError("not a macrogen results store", where)
    version = meta.get("schema_version")
    if version not in READABLE_VERSIONS:
        raise InputError(
            f"results store of schema version {version}, this macrogen reads versions "
            f"{' and '.join(READABLE_VERSIONS)}",
            where,
        )
    needed = {"runs", "encoding_order"} | ({"claims"} if int(version) >= 2 else set())
    if not needed <= tables:
        raise InputError("damaged macrogen results store (tables missing)", where)
    return int(version)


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
    if isinstance(value, bool) and "bool" not in kinds:
        return False
    return any(isinstance(value, _TYPES[k]) for k in kinds if k in _TYPES)


def _row(record: Record) -> tuple[Any, ...]:
    values = list(astuple(record))
    index = _COLUMNS.index("optimal")
    if values[index] is not None:
        values[index] = int(values[index])
    return tuple(values)


def _at(p: Path) -> SourceLocation:
    return SourceLocation(str(p))


def _uri_path(p: Path) -> str:
    return quote(str(p.absolute()))


def _connect(p: Path, uri: str) -> sqlite3.Connection:
    try:
        # autocommit: transactions are explicit (Store._write), BEGIN IMMEDIATE where needed
        db = sqlite3.connect(uri, uri=True, timeout=30.0, isolation_level=None)
    except sqlite3.Error as exc:
        raise InputError(f"cannot open results store: {exc}", SourceLocation(str(p))) from None
    db.row_factory = sqlite3.Row
    return db


def _tables(db: sqlite3.Connection, p: Path) -> set[str]:
    try:
        rows = db.execute("SELECT name FROM sqlite_master WHERE type = 'table'").fetchall()
    except sqlite3.DatabaseError as exc:
        message = str(exc)
        if "not a database" in message or "malformed" in message:
            raise InputError(f"not a macrogen results store ({exc})", _at(p)) from None
        raise InputError(f"cannot read the results store: {exc}", _at(p)) from None
    return {r[0] for r in rows}
