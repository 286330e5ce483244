"""Atomic Parquet writer of the run database (DESIGN §7).

Layout under ``store.root``::

    <table>/sweep_id=<sweep_id>/<run_id>.parquet   one file per table per run (finds run)
    <table>/sweep_id=<sweep_id>/<job_id>.parquet   one file per table per sweep job
    sweeps/sweep_id=<sweep_id>/sweep.parquet       the sweep's catalog row
    channels/channels.parquet                      the channel catalog, shared

How a run lands, so that a reader never sees a partial file and a failure writes nothing:

1. every table is built and serialised to Parquet bytes in memory;
2. each file is written to a hidden temporary name in its final directory
   (``.<run_id>.parquet.<host>.<pid>.<token>.tmp``) and fsynced;
3. the temporaries are renamed into place (``os.replace``), ``runs`` last: a run has
   landed when its ``runs`` file exists, which is what a resuming sweep looks for.

If anything fails, the temporaries are removed, and so are the run's files this call had
already renamed into place unless an earlier version of them existed before the call. The
shared ``channels`` file is never removed: it is complete, the same for every run, and
another job may have just written it.

Parquet output is deterministic: the same tables give byte-identical files (only the
``runs`` table's ``wall_s`` and ``created_at`` differ between two flights of one run).

``store.root`` is a local directory, or a pyarrow filesystem URI (``s3://bucket/db``,
anything :func:`pyarrow.fs.FileSystem.from_uri` takes) when it contains ``://``. On such
filesystems the rename is the filesystem's ``move`` and no fsync is available.
"""

from __future__ import annotations

import os
import re
import secrets
import socket
from datetime import datetime
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from finds.config import ConfigError, FindsConfig
from finds.result import RunResult
from finds.store.ids import RunIds, run_ids
from finds.store.schemas import BUILDERS, SCHEMAS, runs_table

# ``runs`` last: its file is the commit marker of a run.
WRITE_ORDER: tuple[str, ...] = (
    "channels",
    "events",
    "history",
    "failures",
    "sensor_params",
    "navigator_params",
    "runs",
)
SHARED_TABLES = frozenset({"channels"})
TABLES = frozenset(SCHEMAS)
_SWEEP_ID = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.+-]*")
HOST = re.sub(r"[^A-Za-z0-9-]", "-", socket.gethostname().split(".")[0]) or "host"
BYTE_STREAM_SPLIT = ("value",)
_PARQUET_OPTIONS = {"compression": "zstd", "use_dictionary": True, "write_statistics": True}


def check_store(cfg: FindsConfig) -> None:
    """Raise :class:`ConfigError` if ``cfg.store`` cannot be written."""
    unknown = [t for t in cfg.store.tables if t not in TABLES]
    if unknown:
        raise ConfigError(
            f"store.tables={list(cfg.store.tables)}: unknown table {unknown[0]!r}, "
            f"allowed: {', '.join(sorted(TABLES))}"
        )
    if not _SWEEP_ID.fullmatch(cfg.store.sweep_id):
        raise ConfigError(
            f"store.sweep_id={cfg.store.sweep_id!r}: must be letters, digits and _ . + - "
            "(not starting with . + -)"
        )
    if not cfg.store.root:
        raise ConfigError("store.root='': must name a directory or a filesystem URI")


def tables_to_write(cfg: FindsConfig) -> tuple[str, ...]:
    """``store.tables`` in write order; ``history`` only when ``program.history`` (PLOTS)."""
    wanted = set(cfg.store.tables)
    if not cfg.program.history:
        wanted.discard("history")
    return tuple(t for t in WRITE_ORDER if t in wanted)


def relative_path(table: str, ids: RunIds) -> str:
    """Where a table's file of this run lives, relative to the database root."""
    return job_relative_path(table, ids.sweep_id, ids.run_id)


def build_tables(
    cfg: FindsConfig,
    result: RunResult,
    ids: RunIds,
    *,
    created_at: datetime | None = None,
    code_version: str | None = None,
) -> dict[str, pa.Table]:
    """Every table this run writes, built in memory, in write order."""
    tables = {}
    for name in tables_to_write(cfg):
        if name == "runs":
            tables[name] = runs_table(
                cfg, result, ids, created_at=created_at, code_version=code_version
            )
        else:
            tables[name] = BUILDERS[name](cfg, result, ids)
        if not tables[name].schema.equals(SCHEMAS[name], check_metadata=True):
            raise AssertionError(f"table {name} does not match its schema")
    return tables


def parquet_bytes(table: pa.Table) -> bytes:
    """Serialise a table to Parquet, deterministically.

    Float columns named in :data:`BYTE_STREAM_SPLIT` (history samples) are written with
    Parquet's BYTE_STREAM_SPLIT encoding: noise-like float64 samples hardly compress as
    they are, split into byte streams they compress about 14 % better, losslessly.
    """
    options: dict = dict(_PARQUET_OPTIONS)
    split = [
        c
        for c in BYTE_STREAM_SPLIT
        if c in table.column_names and pa.types.is_floating(table.schema.field(c).type)
    ]
    if split:
        options["use_dictionary"] = [c for c in table.column_names if c not in split]
        options["column_encoding"] = {c: "BYTE_STREAM_SPLIT" for c in split}
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink, **options)
    return sink.getvalue().to_pybytes()


def write_run(
    cfg: FindsConfig,
    result: RunResult,
    *,
    created_at: datetime | None = None,
    code_version: str | None = None,
) -> dict[str, Path | str]:
    """Write one run's tables under ``cfg.store.root``; return table -> file written.

    Files are local :class:`~pathlib.Path`\\ s, or ``scheme://...`` strings for a URI root.
    """
    check_store(cfg)
    ids = run_ids(cfg)
    tables = build_tables(cfg, result, ids, created_at=created_at, code_version=code_version)
    files = {name: (relative_path(name, ids), parquet_bytes(t)) for name, t in tables.items()}
    return write_files(cfg.store.root, files)


def write_files(root: str, files: dict[str, tuple[str, bytes]]) -> dict[str, Path | str]:
    """Land ``name -> (path relative to root, Parquet bytes)`` atomically, in dict order."""
    target = _UriTarget(root) if "://" in root else _LocalTarget(Path(root))
    return target.put(files)


def job_relative_path(table: str, sweep_id: str, job_id: str) -> str:
    """Where a sweep job's file of ``table`` lives, relative to the database root."""
    if table == "channels":
        return "channels/channels.parquet"
    return f"{table}/sweep_id={sweep_id}/{job_id}.parquet"


def write_job(
    root: str, sweep_id: str, job_id: str, tables: dict[str, pa.Table]
) -> dict[str, Path | str]:
    """Write one sweep job's tables (all its runs in one table each), one file per table.

    Same schemas, same atomicity as :func:`write_run`: temporaries first, then renames in
    :data:`WRITE_ORDER`, ``runs`` last, so a job has landed when its ``runs`` file exists.
    """
    unknown = [name for name in tables if name not in WRITE_ORDER]
    if unknown:
        raise ValueError(f"write_job: not a per-run table: {unknown[0]!r}")
    files = {}
    for name in WRITE_ORDER:
        if name not in tables:
            continue
        if not tables[name].schema.equals(SCHEMAS[name], check_metadata=True):
            raise AssertionError(f"table {name} does not match its schema")
        files[name] = (job_relative_path(name, sweep_id, job_id), parquet_bytes(tables[name]))
    return write_files(root, files)


class _LocalTarget:
    def __init__(self, root: Path) -> None:
        self.root = root

    def put(self, files: dict[str, tuple[str, bytes]]) -> dict[str, Path | str]:
        final = {name: self.root / rel for name, (rel, _) in files.items()}
        temps: dict[str, Path] = {}
        placed: list[Path] = []
        existed = {name: path.exists() for name, path in final.items()}
        try:
            for name, (_, data) in files.items():
                final[name].parent.mkdir(parents=True, exist_ok=True)
                temps[name] = _temp_name(final[name])
                _write_synced(temps[name], data)
            for name in files:
                os.replace(temps[name], final[name])
                del temps[name]
                if not existed[name] and name not in SHARED_TABLES:
                    placed.append(final[name])
            for directory in {p.parent for p in final.values()}:
                _fsync_dir(directory)
        except BaseException:
            for path in [*temps.values(), *placed]:
                path.unlink(missing_ok=True)
            raise
        return dict(final)


class _UriTarget:
    def __init__(self, uri: str) -> None:
        from pyarrow import fs

        self.uri = uri.rstrip("/")
        self.fs, self.base = fs.FileSystem.from_uri(self.uri)

    def put(self, files: dict[str, tuple[str, bytes]]) -> dict[str, Path | str]:
        from pyarrow import fs

        def info(path: str) -> fs.FileInfo:
            return self.fs.get_file_info(path)

        final = {name: f"{self.base}/{rel}" for name, (rel, _) in files.items()}
        existed = {n: info(p).type != fs.FileType.NotFound for n, p in final.items()}
        temps: dict[str, str] = {}
        placed: list[str] = []
        try:
            for name, (_, data) in files.items():
                parent, leaf = final[name].rsplit("/", 1)
                self.fs.create_dir(parent, recursive=True)
                temps[name] = f"{parent}/{_temp_leaf(leaf)}"
                with self.fs.open_output_stream(temps[name]) as out:
                    out.write(data)
            for name in files:
                self.fs.move(temps[name], final[name])
                del temps[name]
                if not existed[name] and name not in SHARED_TABLES:
                    placed.append(final[name])
        except BaseException:
            for path in [*temps.values(), *placed]:
                if info(path).type != fs.FileType.NotFound:
                    self.fs.delete_file(path)
            raise
        return {name: f"{self.uri}/{rel}" for name, (rel, _) in files.items()}


def _temp_leaf(leaf: str) -> str:
    # Hidden, and not ending in .parquet, so no reader's glob picks it up. The host and pid
    # let a later sweep tell a killed writer's debris from a live writer's file.
    return f".{leaf}.{HOST}.{os.getpid()}.{secrets.token_hex(4)}.tmp"


def temp_owner(name: str) -> tuple[str, int] | None:
    """(host, pid) of the writer of temporary ``name``, or None if it is not one of ours."""
    match = re.fullmatch(r"\..+\.parquet\.([A-Za-z0-9-]+)\.(\d+)\.[0-9a-f]+\.tmp", name)
    return (match.group(1), int(match.group(2))) if match else None


def _temp_name(path: Path) -> Path:
    return path.with_name(_temp_leaf(path.name))


def _write_synced(path: Path, data: bytes) -> None:
    with open(path, "xb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())


def _fsync_dir(directory: Path) -> None:
    # Makes the renames durable; not every platform can open a directory.
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
