"""``finds sweep``: seeds and batches, error runs, batch files, validation before any job,
resuming, the sweeps catalog, ``finds db ls``; on a fake engine with Hydra's in-process
(basic) launcher. The real engine, joblib workers and kill -9 are in test_sweep_e2e.py."""

from __future__ import annotations

import io
import os
import sys
import types
from dataclasses import replace

import duckdb
import pyarrow.parquet as pq
import pytest
from conftest import make_config, make_result

from finds.batch import JobSpec, fly_batch, job_seeds, job_spec, n_batches, point_seeds
from finds.cli import main
from finds.config import RunConfig, compose
from finds.progress import ProgressFile, ProgressMonitor
from finds.store import SCHEMAS
from finds.store import writer as writer_module
from finds.store.catalog import Database
from finds.store.ids import job_id, point_id
from finds.store.writer import tables_to_write, write_job

# the users' guide sample flown on the truth (FILTER=F, IEST=0)
SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
]
BASIC = "hydra/launcher=basic"


@pytest.fixture
def fake_engine(monkeypatch):
    """A stand-in ``finds.engine``: ``fly`` returns the fake result, and raises for the
    seeds in ``module.failing`` (seed -> exception)."""
    module = types.ModuleType("finds.engine")
    module.flown = []
    module.failing = {}

    def fly(cfg):
        module.flown.append(cfg)
        if cfg.program.seed in module.failing:
            raise module.failing[cfg.program.seed]
        return make_result()

    module.fly = fly
    monkeypatch.setitem(sys.modules, "finds.engine", module)
    return module


def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("finds: error: ")
    return lines[0]


def with_run(cfg, **run):
    return replace(cfg, run=replace(cfg.run, **run))


def runs_of(root) -> list[dict]:
    return Database(root).read("runs").to_pylist()


# --- seeds and batches ---------------------------------------------------------------------


def test_comparative_seeds_are_the_same_at_every_point(db_root):
    a = with_run(make_config(db_root, seed=10), seeds=4)
    b = replace(a, aircraft=replace(a.aircraft, weight_lb=85000.0))
    assert point_id(a) != point_id(b)
    assert point_seeds(a) == point_seeds(b) == [10, 11, 12, 13]


def test_independent_seeds_differ_between_points_and_repeat(db_root):
    a = with_run(make_config(db_root, seed=10), seeds=50, comparative=False)
    b = replace(a, aircraft=replace(a.aircraft, weight_lb=85000.0))
    sa, sb = point_seeds(a), point_seeds(b)
    assert len(set(sa)) == 50 and not set(sa) & set(sb)
    assert sa == point_seeds(a) and all(0 <= s < 2**48 for s in sa)


@pytest.mark.parametrize(("seeds", "size", "jobs"), [(10, 0, 1), (10, 3, 4), (10, 5, 2), (1, 7, 1)])
def test_batches_partition_the_seeds(db_root, seeds, size, jobs):
    cfg = with_run(make_config(db_root, seed=1), seeds=seeds, batch_size=size)
    assert n_batches(cfg) == jobs
    flown = [s for b in range(jobs) for s in job_seeds(with_run(cfg, batch=b))]
    assert flown == point_seeds(cfg)
    assert job_spec(with_run(cfg, batch=jobs)) is None  # past the last batch: nothing
    spec = job_spec(cfg)
    assert spec.job_id == job_id(point_id(cfg), spec.seeds)


# --- one job -----------------------------------------------------------------------------


def test_failed_runs_are_error_rows_and_the_batch_goes_on(db_root, fake_engine):
    fake_engine.failing = {
        2: FloatingPointError("the aircraft state became non-finite at t=12.30 s"),
        4: ValueError("boom\nsecond line"),
    }
    cfg = with_run(make_config(db_root, seed=1), seeds=5)
    statuses = []
    tables = fly_batch(cfg, job_spec(cfg), on_run=statuses.append)
    assert statuses == ["landed", "error", "landed", "error", "landed"]
    runs = tables["runs"].to_pylist()
    assert [r["seed"] for r in runs] == [1, 2, 3, 4, 5]
    bad = {r["seed"]: r for r in runs if r["status"] == "error"}
    message = "FloatingPointError: the aircraft state became non-finite at t=12.30 s"
    assert bad[2]["error"] == message
    assert bad[4]["error"] == "ValueError: boom second line"
    assert bad[2]["t_end_s"] is None and bad[2]["touchdown_x_ft"] is None
    assert all(r["error"] is None for r in runs if r["status"] != "error")
    good = {r["run_id"] for r in runs if r["status"] != "error"}
    assert set(tables["events"].column("run_id").to_pylist()) == good
    assert set(tables["history"].column("run_id").to_pylist()) == good
    for name, table in tables.items():
        assert table.schema.equals(SCHEMAS[name], check_metadata=True), name


def test_a_non_finite_end_time_is_an_error(db_root, fake_engine):
    fake_engine.fly = lambda cfg: replace(make_result(), t_end_s=float("nan"))
    cfg = make_config(db_root)
    (row,) = fly_batch(cfg, job_spec(cfg))["runs"].to_pylist()
    assert row["status"] == "error" and "nan" in row["error"]


def test_a_job_writes_one_file_per_table(db_root, fake_engine):
    cfg = with_run(make_config(db_root, seed=1), seeds=3)
    spec = job_spec(cfg)
    paths = write_job(str(db_root), spec.sweep_id, spec.job_id, fly_batch(cfg, spec))
    assert paths["runs"] == db_root / "runs" / "sweep_id=test" / f"{spec.job_id}.parquet"
    assert pq.read_table(paths["runs"]).num_rows == 3
    written = sorted(p.relative_to(db_root).parts[0] for p in db_root.rglob("*.parquet"))
    assert written == sorted(tables_to_write(cfg)) and "history" in written
    assert Database(db_root).job_landed(spec)
    assert not Database(db_root).job_landed(JobSpec("test", spec.point_id, "0" * 16, (9,)))


def test_a_failed_job_write_leaves_no_file(monkeypatch, db_root, fake_engine):
    cfg = with_run(make_config(db_root, seed=1), seeds=3)
    spec = job_spec(cfg)
    tables = fly_batch(cfg, spec)
    calls = {"n": 0}
    real = os.replace

    def fail_on_runs(src, dst):
        calls["n"] += 1
        if "runs" in str(dst):
            raise OSError("disk full")
        real(src, dst)

    monkeypatch.setattr(os, "replace", fail_on_runs)
    with pytest.raises(OSError, match="disk full"):
        write_job(str(db_root), spec.sweep_id, spec.job_id, tables)
    left = sorted(p.relative_to(db_root).as_posix() for p in db_root.rglob("*") if p.is_file())
    assert left == ["channels/channels.parquet"]  # complete and shared; nothing of the job


def test_temporaries_of_dead_writers_are_removed(db_root, fake_engine):
    cfg = make_config(db_root)
    spec = job_spec(cfg)
    write_job(str(db_root), spec.sweep_id, spec.job_id, fly_batch(cfg, spec))
    partition = db_root / "runs" / "sweep_id=test"
    dead = partition / f".x.parquet.{writer_module.HOST}.999999999.abcd1234.tmp"
    alive = partition / f".y.parquet.{writer_module.HOST}.{os.getpid()}.abcd1234.tmp"
    other_host = partition / ".z.parquet.elsewhere.999999999.abcd1234.tmp"
    for p in (dead, alive, other_host):
        p.write_bytes(b"partial")
    assert Database(db_root).remove_stale_temporaries() == 1
    assert not dead.exists() and alive.exists() and other_host.exists()


# --- progress ----------------------------------------------------------------------------


def test_progress_counts_runs_and_failures(tmp_path):
    out = io.StringIO()
    monitor = ProgressMonitor(tmp_path, total=5, label="s", stream=out, already_done=2)
    writer = ProgressFile(tmp_path, "job1")
    for status in ("landed", "error", "landed"):
        writer(status)
    monitor.poll()
    writer("landed")
    writer.close()
    monitor.poll()
    monitor.render(final=True)
    assert (monitor.done, monitor.failed) == (4, 1)
    line = out.getvalue().splitlines()[-1]
    assert line.startswith("s: 4/5 runs, 1 failed, ") and "runs/s" in line and "ETA" in line
    assert line.endswith("(2 done before)")


def test_progress_in_a_log_is_not_spammed(tmp_path):
    out = io.StringIO()
    monitor = ProgressMonitor(tmp_path, total=100, stream=out, log_every_s=3600)
    for _ in range(50):
        monitor.render()
    monitor.render(final=True)
    assert len(out.getvalue().splitlines()) == 2  # the first line and the final one


# --- the command --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("program.dt_s=0.05,-1", "finds: error: program.dt_s=-1.0: must be in (0, 0.1]"),
        ("wind.nope=1,2", "finds: error: wind.nope: unknown key"),
        ("failures=none,nope", "finds: error: failures='nope': no such option"),
        ("run.seeds=0", "finds: error: run.seeds=0: must be in [1, 1e+06]"),
        ("run.batch=1", "finds: error: run.batch: finds sweep sets it"),
        ("hydra/launcher=slurm", "finds: error: hydra/launcher='slurm': must be one of"),
        ("program.dt_s=[", "finds: error: "),
    ],
)
def test_bad_sweep_fails_before_any_job(fake_engine, db_root, capsys, override, message):
    assert main(["sweep", BASIC, *SAMPLE, f"store.root={db_root}", override]) == 2
    assert one_error_line(capsys.readouterr().err).startswith(message)
    assert not db_root.exists()
    assert fake_engine.flown == []


def test_sweep_resume_catalog_and_ls(fake_engine, db_root, capsys):
    args = [
        "sweep",
        BASIC,
        *SAMPLE,
        f"store.root={db_root}",
        "aircraft.weight_lb=80000,85000",
        "failures=none,users_guide_el2_bias",
        "run.seeds=3",
        "run.batch_size=2",
    ]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "4 points, 12 runs in 8 jobs" in out
    runs = runs_of(db_root)
    assert len(runs) == 12 and len({r["run_id"] for r in runs}) == 12
    (sweep_id,) = {r["sweep_id"] for r in runs}
    assert sweep_id.startswith("sweep-")
    by_point: dict[str, list[int]] = {}
    for r in runs:
        by_point.setdefault(r["point_id"], []).append(r["seed"])
    assert len(by_point) == 4
    assert all(sorted(s) == [32069, 32070, 32071] for s in by_point.values())  # comparative
    files = sorted((db_root / "runs" / f"sweep_id={sweep_id}").glob("*.parquet"))
    assert len(files) == 8  # one file per job, not per run
    n_flown = len(fake_engine.flown)

    assert main(args) == 0  # the same command again: every job is skipped
    assert "skipped 8 completed jobs" in capsys.readouterr().out
    ticks = fake_engine.flown[n_flown:]  # preflight ticks only, no run flew again
    assert len(ticks) == 4 and all(c.program.stop_time_s == c.program.dt_s for c in ticks)
    assert len(runs_of(db_root)) == 12

    (row,) = Database(db_root).read("sweeps").to_pylist()
    assert row["sweep_id"] == sweep_id and row["launches"] == 2
    assert row["swept_keys"] == ["aircraft.weight_lb", "failures"]
    assert row["points"] == 4 and row["jobs"] == 8 and row["runs_planned"] == 12
    assert row["command_line"].startswith("finds sweep hydra/launcher=basic")
    assert row["launcher"] == "basic" and row["created_at"] < row["launched_at"]

    assert main(["db", "ls", "--db", str(db_root)]) == 0
    listing = capsys.readouterr().out.splitlines()
    assert listing[0].split() == [
        "sweep",
        "created",
        "(UTC)",
        "launches",
        "points",
        "runs",
        "planned",
        "landed",
        "stopped",
        "excursion",
        "error",
    ]
    assert listing[1].split()[0] == sweep_id
    assert listing[1].split()[3:] == ["2", "4", "12", "12", "12", "0", "0", "0"]
    assert main(["db", "ls", "--db", str(db_root), sweep_id]) == 0
    detail = capsys.readouterr().out
    assert detail.startswith("command: finds sweep")
    assert detail.count("32069") == 4


def test_error_runs_are_listed(fake_engine, db_root, capsys):
    fake_engine.failing = {32070: FloatingPointError("state went NaN")}
    args = ["sweep", BASIC, *SAMPLE, f"store.root={db_root}", "run.seeds=3"]
    assert main(args) == 0
    assert "(error 1, landed 2)" in capsys.readouterr().out
    (sweep_id,) = {r["sweep_id"] for r in runs_of(db_root)}
    assert main(["db", "ls", "--db", str(db_root), sweep_id]) == 0
    assert "32070  FloatingPointError: state went NaN" in capsys.readouterr().out


def test_explicit_sweep_id_and_dry_run(fake_engine, db_root, capsys):
    base = ["sweep", BASIC, *SAMPLE, f"store.root={db_root}", "store.sweep_id=mine"]
    assert main([*base, "--dry-run", "run.seeds=4"]) == 2  # options go before overrides
    capsys.readouterr()
    assert main(["sweep", "--dry-run", *base[1:], "run.seeds=4"]) == 0
    assert "sweep mine: 1 points, 4 runs in 1 jobs" in capsys.readouterr().out
    assert not db_root.exists()
    assert main([*base, "run.seeds=4"]) == 0
    assert {r["sweep_id"] for r in runs_of(db_root)} == {"mine"}


def test_db_ls_without_a_database(tmp_path, capsys):
    assert main(["db", "ls", "--db", str(tmp_path / "none")]) == 2
    one_error_line(capsys.readouterr().err)


def test_run_group_defaults():
    assert compose([*SAMPLE]).run == RunConfig(seeds=1, comparative=True, batch_size=0, batch=0)


def test_single_runs_have_their_run_id_as_job_id(fake_engine, db_root, capsys):
    assert main(["run", *SAMPLE, f"store.root={db_root}"]) == 0
    capsys.readouterr()
    (row,) = runs_of(db_root)
    assert row["job_id"] == row["run_id"] and row["error"] is None
    q = f"select count(*) from read_parquet('{db_root}/runs/**/*.parquet', hive_partitioning=1)"
    assert duckdb.sql(q).fetchall() == [(1,)]


def test_sweep_into_a_filesystem_uri(fake_engine, tmp_path, capsys):
    uri = f"file://{tmp_path}/db"
    args = ["sweep", BASIC, *SAMPLE, f"store.root={uri}", "run.seeds=3", "run.batch_size=2"]
    assert main(args) == 0
    assert "3/3 runs in the database" in capsys.readouterr().out
    assert len(runs_of(uri)) == 3
    assert len(list((tmp_path / "db" / "runs").rglob("*.parquet"))) == 2
    assert main(args) == 0
    assert "skipped 2 completed jobs" in capsys.readouterr().out
    assert main(["db", "ls", "--db", uri]) == 0
    assert "sweep-" in capsys.readouterr().out
