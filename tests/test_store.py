"""The run database: schemas, ids, atomic deterministic writes, DuckDB readability."""

from __future__ import annotations

import math
import os
from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path

import duckdb
import pyarrow.parquet as pq
import pytest
from conftest import (
    HISTORY_T_S,
    TOUCHDOWN_AIRSPEED_KT,
    TOUCHDOWN_SINK_FPS,
    TOUCHDOWN_T_S,
    TOUCHDOWN_X_FT,
    TOUCHDOWN_Y_FT,
    make_config,
    make_result,
)

from finds.channels import ALL_CHANNELS, HISTORY_GROUPS, TRUTH_CHANNELS
from finds.config import ConfigError, StoreConfig
from finds.events import DESCRIPTORS
from finds.store import SCHEMAS, point_id, run_id, run_ids, write_run
from finds.store import writer as writer_module
from finds.store.schemas import (
    channels_table,
    events_table,
    history_table,
    runs_table,
)

CREATED_AT = datetime(2024, 1, 2, 3, 4, 5, tzinfo=UTC)
RUN_TABLES = ("runs", "events", "history")


def files_under(root: Path) -> list[Path]:
    """Every file (temporaries included) below ``root``."""
    return sorted(p for p in root.rglob("*") if p.is_file()) if root.exists() else []


def build_all(cfg, result):
    ids = run_ids(cfg)
    return {
        "runs": runs_table(cfg, result, ids, created_at=CREATED_AT, code_version="test"),
        "events": events_table(cfg, result, ids),
        "history": history_table(cfg, result, ids),
        "channels": channels_table(),
    }


# --- schemas ---------------------------------------------------------------------------------


@pytest.mark.parametrize("with_events", [True, False])
def test_every_table_has_exactly_its_schema(fake_config, with_events):
    tables = build_all(fake_config, make_result(with_events=with_events))
    for name, table in tables.items():
        assert table.schema.equals(SCHEMAS[name], check_metadata=True), name
    assert tables["runs"].num_rows == 1
    assert tables["events"].num_rows == (5 if with_events else 0)


def test_schema_column_lists():
    assert SCHEMAS["events"].names[:9] == [
        "run_id",
        "sweep_id",
        "t_s",
        "code",
        "name",
        "detail",
        "sensor",
        "replica",
        "failure_mode",
    ]
    assert SCHEMAS["events"].names[9:] == list(DESCRIPTORS)
    assert SCHEMAS["history"].names == ["run_id", "sweep_id", "t_s", "channel", "value"]
    assert SCHEMAS["channels"].names == [
        "channel",
        "group",
        "group_number",
        "unit",
        "finds_mnemonic",
        "description",
    ]
    runs = SCHEMAS["runs"]
    assert runs.names[:12] == [
        "run_id",
        "sweep_id",
        "point_id",
        "job_id",
        "seed",
        "status",
        "error",
        "t_end_s",
        "wall_s",
        "created_at",
        "code_version",
        "config_json",
    ]
    assert str(runs.field("created_at").type) == "timestamp[us, tz=UTC]"
    assert str(runs.field("wind_gust").type) == "bool"
    assert runs.names[-5:] == [
        "touchdown_t_s",
        "touchdown_x_ft",
        "touchdown_y_ft",
        "touchdown_sink_fps",
        "touchdown_airspeed_kt",
    ]


def test_events_rows(fake_config, fake_result):
    rows = events_table(fake_config, fake_result, run_ids(fake_config)).to_pylist()
    onset, detection = rows[1], rows[2]
    assert onset["name"] == "failure onset"
    assert (onset["sensor"], onset["replica"], onset["failure_mode"]) == (
        "mls_elevation",
        2,
        "bias",
    )
    assert (detection["sensor"], detection["replica"], detection["failure_mode"]) == (
        "mls_elevation",
        2,
        None,
    )
    begin = rows[0]
    assert begin["sensor"] is None and begin["replica"] is None
    # NaN descriptors are NULL, so SQL aggregates skip them.
    assert begin["x_m"] == -3116.0 and begin["y_m"] is None


def test_runs_row_has_touchdown_dispersion_in_feet(fake_config, fake_result):
    (row,) = runs_table(fake_config, fake_result, run_ids(fake_config)).to_pylist()
    assert row["touchdown_t_s"] == TOUCHDOWN_T_S
    assert row["touchdown_x_ft"] == pytest.approx(TOUCHDOWN_X_FT)
    assert row["touchdown_y_ft"] == pytest.approx(TOUCHDOWN_Y_FT)
    assert row["touchdown_sink_fps"] == pytest.approx(TOUCHDOWN_SINK_FPS)
    assert row["touchdown_airspeed_kt"] == pytest.approx(TOUCHDOWN_AIRSPEED_KT)
    assert row["seed"] == fake_config.program.seed
    assert row["aircraft_weight_lb"] == fake_config.aircraft.weight_lb
    assert row["route_path_method"] == "continued_track"
    assert '"dt_s":0.05' in row["config_json"]


def test_runs_row_without_touchdown_is_null(fake_config):
    (row,) = runs_table(
        fake_config, make_result(with_events=False), run_ids(fake_config)
    ).to_pylist()
    assert all(row[k] is None for k in row if k.startswith("touchdown_"))


def test_history_is_long_and_keeps_only_selected_groups(db_root, fake_result):
    cfg = make_config(db_root, history_groups=("ground_track", "controls"))
    table = history_table(cfg, fake_result, run_ids(cfg))
    kept = [c.name for c in TRUTH_CHANNELS if c.group in ("ground_track", "controls")]
    assert table.num_rows == len(kept) * len(HISTORY_T_S)
    assert table.column("channel").unique().to_pylist() == kept
    rows = table.to_pylist()
    j = [c.name for c in TRUTH_CHANNELS].index("thrust_lb")
    thrust = [r for r in rows if r["channel"] == "thrust_lb"]
    assert [r["t_s"] for r in thrust] == list(HISTORY_T_S)
    assert thrust[3]["value"] == pytest.approx(j + HISTORY_T_S[3] / 100)


def test_channels_table_is_the_catalog():
    rows = channels_table().to_pylist()
    assert [r["channel"] for r in rows] == [c.name for c in ALL_CHANNELS]
    assert all(r["group_number"] == HISTORY_GROUPS[r["group"]] for r in rows)


# --- ids -----------------------------------------------------------------------------------


def test_run_id_is_deterministic_and_depends_on_seed_not_store(db_root):
    cfg = make_config(db_root)
    assert run_id(cfg) == run_id(make_config(db_root))
    assert len(run_id(cfg)) == 16 and int(run_id(cfg), 16) >= 0
    other_seed = make_config(db_root, seed=7)
    assert run_id(other_seed) != run_id(cfg)
    assert point_id(other_seed) == point_id(cfg)
    moved = replace(cfg, store=StoreConfig(root="elsewhere", sweep_id="other"))
    assert (run_id(moved), point_id(moved)) == (run_id(cfg), point_id(cfg))
    faster = make_config(db_root, dt_s=0.02)
    assert point_id(faster) != point_id(cfg)


def test_integral_floats_hash_like_integers(db_root):
    assert run_id(make_config(db_root, stop_time_s=300)) == run_id(
        make_config(db_root, stop_time_s=300.0)
    )


# --- writer --------------------------------------------------------------------------------


def test_layout(fake_config, fake_result, db_root):
    paths = write_run(fake_config, fake_result)
    rid = run_id(fake_config)
    assert paths == {
        "channels": db_root / "channels" / "channels.parquet",
        "events": db_root / "events" / "sweep_id=test" / f"{rid}.parquet",
        "history": db_root / "history" / "sweep_id=test" / f"{rid}.parquet",
        "failures": db_root / "failures" / "sweep_id=test" / f"{rid}.parquet",
        "sensor_params": db_root / "sensor_params" / "sweep_id=test" / f"{rid}.parquet",
        "navigator_params": db_root / "navigator_params" / "sweep_id=test" / f"{rid}.parquet",
        "runs": db_root / "runs" / "sweep_id=test" / f"{rid}.parquet",
    }
    assert files_under(db_root) == sorted(paths.values())
    for name, path in paths.items():
        assert pq.read_schema(path).equals(SCHEMAS[name], check_metadata=True)


def test_history_needs_program_history(db_root, fake_result):
    paths = write_run(make_config(db_root, history=False), fake_result)
    assert set(paths) == {
        "channels",
        "events",
        "failures",
        "sensor_params",
        "navigator_params",
        "runs",
    }


def test_only_configured_tables(db_root, fake_result):
    cfg = make_config(db_root)
    cfg = replace(cfg, store=replace(cfg.store, tables=("runs",)))
    assert set(write_run(cfg, fake_result)) == {"runs"}


def test_unknown_table_is_a_config_error(fake_config, fake_result, db_root):
    cfg = replace(fake_config, store=replace(fake_config.store, tables=("runs", "nope")))
    with pytest.raises(ConfigError, match="store.tables"):
        write_run(cfg, fake_result)
    assert not db_root.exists()


def test_rewrite_is_byte_identical(fake_config, fake_result):
    first = {k: v.read_bytes() for k, v in write_run(fake_config, fake_result).items()}
    again = make_result(wall_s=9.0)
    second = {k: v.read_bytes() for k, v in write_run(fake_config, again).items()}
    for name in ("events", "history", "channels"):
        assert first[name] == second[name], name
    # Even runs is, once its two volatile cells are equal.
    kwargs = {"created_at": CREATED_AT, "code_version": "x"}
    third = write_run(fake_config, fake_result, **kwargs)["runs"].read_bytes()
    assert write_run(fake_config, fake_result, **kwargs)["runs"].read_bytes() == third


def _failing_after(n_ok: int, real):
    calls = {"n": 0}

    def fake(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] > n_ok:
            raise OSError("disk full")
        return real(*args, **kwargs)

    return fake


@pytest.mark.parametrize("n_ok", [0, 1, 2, 3])
def test_failed_rename_leaves_no_file(monkeypatch, fake_config, fake_result, db_root, n_ok):
    monkeypatch.setattr(os, "replace", _failing_after(n_ok, os.replace))
    with pytest.raises(OSError, match="disk full"):
        write_run(fake_config, fake_result)
    # Renames go channels, events, history, runs; only the shared, complete channels
    # catalog may stay once it is in place.
    channels = [db_root / "channels" / "channels.parquet"]
    assert files_under(db_root) == (channels if n_ok >= 1 else [])


def test_failed_serialisation_creates_nothing(monkeypatch, fake_config, fake_result, db_root):
    monkeypatch.setattr(writer_module.pq, "write_table", _failing_after(2, pq.write_table))
    with pytest.raises(OSError):
        write_run(fake_config, fake_result)
    assert not db_root.exists()


def test_failed_temp_write_leaves_no_file(monkeypatch, fake_config, fake_result, db_root):
    real = writer_module._write_synced

    def half_then_fail(path, data):
        if "history" in str(path.parent):
            path.write_bytes(data[:10])
            raise OSError("device gone")
        real(path, data)

    monkeypatch.setattr(writer_module, "_write_synced", half_then_fail)
    with pytest.raises(OSError, match="device gone"):
        write_run(fake_config, fake_result)
    assert files_under(db_root) == []  # temporaries are all written before any rename


def test_failed_rewrite_keeps_previous_files(monkeypatch, fake_config, fake_result, db_root):
    paths = write_run(fake_config, fake_result)
    before = {p: p.read_bytes() for p in paths.values()}
    monkeypatch.setattr(os, "replace", _failing_after(1, os.replace))
    with pytest.raises(OSError):
        write_run(fake_config, make_result(wall_s=5.0))
    assert {p: p.read_bytes() for p in files_under(db_root)} == before


def test_uri_root(tmp_path, fake_result):
    cfg = make_config(f"file://{tmp_path}/db")
    paths = write_run(cfg, fake_result)
    assert paths["runs"] == f"file://{tmp_path}/db/runs/sweep_id=test/{run_id(cfg)}.parquet"
    assert files_under(tmp_path / "db") == sorted(
        Path(str(p).removeprefix("file://")) for p in paths.values()
    )


# --- DuckDB --------------------------------------------------------------------------------


def read(root: Path, table: str, select: str = "*", tail: str = "") -> list[tuple]:
    source = f"read_parquet('{root}/{table}/**/*.parquet', hive_partitioning=true)"
    return duckdb.sql(f"select {select} from {source} {tail}").fetchall()


def test_duckdb_reads_every_table(db_root, fake_result):
    for seed in (1, 2):
        write_run(make_config(db_root, seed=seed), fake_result)
    other = make_config(db_root, seed=3)
    write_run(replace(other, store=replace(other.store, sweep_id="b")), fake_result)

    assert read(db_root, "runs", "sweep_id, count(*)", "group by 1 order by 1") == [
        ("b", 1),
        ("test", 2),
    ]
    assert read(db_root, "runs", "count(distinct point_id)") == [(1,)]
    x_ft, y_ft = read(db_root, "runs", "avg(touchdown_x_ft), avg(touchdown_y_ft)")[0]
    assert (x_ft, y_ft) == (pytest.approx(TOUCHDOWN_X_FT), pytest.approx(TOUCHDOWN_Y_FT))
    assert read(db_root, "events", "count(*)", "where sensor = 'mls_elevation'") == [(6,)]
    assert read(db_root, "events", "count(y_m)") == [(3,)]  # NULL, not NaN
    n = read(db_root, "history", "count(*)", "where channel = 'thrust_lb'")
    assert n == [(3 * len(HISTORY_T_S),)]
    catalog = duckdb.sql(f"select * from read_parquet('{db_root}/channels/channels.parquet')")
    assert catalog.to_arrow_table().num_rows == len(ALL_CHANNELS)
    joined = duckdb.sql(
        f"""
        select r.seed, e.t_s - r.touchdown_t_s
        from read_parquet('{db_root}/runs/**/*.parquet', hive_partitioning=true) r
        join read_parquet('{db_root}/events/**/*.parquet', hive_partitioning=true) e
          using (run_id)
        where e.name = 'end run' order by r.seed
        """
    ).fetchall()
    assert [s for s, _ in joined] == [1, 2, 3]
    assert all(math.isclose(dt, 270.0 - TOUCHDOWN_T_S) for _, dt in joined)


def test_uri_root_failed_move_leaves_no_file(monkeypatch, tmp_path, fake_result):
    class NoMove:
        def __init__(self, inner):
            self.inner = inner

        def __getattr__(self, name):
            return getattr(self.inner, name)

        def move(self, src, dest):
            raise OSError("move refused")

    real_init = writer_module._UriTarget.__init__

    def init(self, uri):
        real_init(self, uri)
        self.fs = NoMove(self.fs)

    monkeypatch.setattr(writer_module._UriTarget, "__init__", init)
    with pytest.raises(OSError, match="move refused"):
        write_run(make_config(f"file://{tmp_path}/db"), fake_result)
    assert files_under(tmp_path / "db") == []
