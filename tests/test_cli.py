"""The ``finds`` command and the ``pipelines.run`` Hydra app, end to end on a fake engine
(and on the real one once ``finds.engine`` exists)."""

from __future__ import annotations

import os
import subprocess
import sys
import types
from pathlib import Path

import duckdb
import pytest
from conftest import HISTORY_T_S, TOUCHDOWN_X_FT, make_config, make_result

import finds.config
from finds.cli import main
from finds.config import ConfigError
from finds.events import DESC
from finds.summary import format_summary
from finds.units import FT

REPO = Path(__file__).resolve().parents[1]
# the users' guide sample flown on the truth (FILTER=F, IEST=0)
SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
]


@pytest.fixture
def fake_engine(monkeypatch):
    """Install a stand-in ``finds.engine`` whose ``fly`` returns the fake result."""
    module = types.ModuleType("finds.engine")
    module.flown = []

    def fly(cfg):
        module.flown.append(cfg)
        return make_result()

    module.fly = fly
    monkeypatch.setitem(sys.modules, "finds.engine", module)
    return module


def one_error_line(err: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("finds: error: ")
    return lines[0]


# --- summary -------------------------------------------------------------------------------


def summary(result=None, **program) -> str:
    cfg = make_config("db", **program)
    paths = {"runs": Path("db/runs/sweep_id=test/abc.parquet")}
    return format_summary(cfg, result or make_result(), "abc", paths, write_s=0.25)


def test_summary_time_line_and_endpoint_dispersion():
    text = summary(echo_config=False, print_every=0, cpu_check=False)
    lines = text.splitlines()
    assert lines[0] == "FINDS run abc  (sweep test, seed 32069)"
    assert "status landed, t_end 270.00 s" in lines
    assert "     80.60    14  failure onset: mls_elevation #2, bias" in lines
    assert "     81.00    15  singular failure detection: mls_elevation #2" in lines
    touchdown = next(line for line in lines if "   23  touchdown" in line)
    assert "1324.81 ft" in touchdown and "0.54 ft left" in touchdown
    i = lines.index("endpoint dispersion")
    assert lines[i + 1 : i + 6] == [
        "  distance past threshold  1324.81 ft",
        "  lateral offset           0.54 ft left",
        "  sink rate                3.04 ft/s",
        "  airspeed                 125.00 kt",
        "  time                     264.95 s",
    ]
    assert "  runs      db/runs/sweep_id=test/abc.parquet" in lines
    for absent in ("configuration", "time history", "cpu summary", "x_m="):
        assert absent not in text


def test_summary_right_of_centreline_and_no_touchdown():
    result = make_result()
    result.event_floats[3, DESC["y_m"]] = 2.0 * FT
    assert "  lateral offset           2.00 ft right" in summary(result).splitlines()
    assert "  no touchdown" in summary(make_result(with_events=False)).splitlines()


def test_summary_prints_history_samples_every_iprnt_steps():
    # Samples every NTICK=20 steps (1 s); IPRNT=40 prints every other one, IHEAD=4 repeats
    # the header after four rows.
    text = summary(print_every=40, print_header_every=4, history_every=20)
    block = text.split("time history\n")[1].split("\n\n")[0].splitlines()
    headers = [line for line in block if "height ft" in line]
    rows = [line for line in block if "height ft" not in line]
    assert len(headers) == 2 and block[0] == block[5] == headers[0]
    assert [float(r.split()[0]) for r in rows] == [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
    assert rows[0].split()[3] == "100.00"  # height = -z, in ft
    # IPRNT below NTICK prints every sample.
    text = summary(print_every=5, print_header_every=0)
    block = text.split("time history\n")[1].split("\n\n")[0].splitlines()
    assert len(block) == 1 + len(HISTORY_T_S)


def test_summary_echo_cpu_and_debug():
    text = summary(echo_config=True, cpu_check=True, debug_print=1)
    lines = text.splitlines()
    program = next(line for line in lines if line.startswith("  program: "))
    assert "dt_s=0.05" in program and "stop_time_s=400 " in program
    assert any(line.startswith("  store: root=db sweep_id=test") for line in lines)
    assert "  simulation kernel  1.500 s wall" in lines
    assert "  writing tables     0.250 s wall" in lines
    assert "  real-time factor   180.0 (simulated s per wall s)" in lines
    assert "            x_m=-3116" in lines  # KPRINT=1: every descriptor that applies


# --- command line --------------------------------------------------------------------------


def test_version(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0
    assert capsys.readouterr().out.startswith("finds ")


def test_help_does_not_import_heavy_modules():
    code = (
        "import sys\n"
        "from finds.cli import main\n"
        "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
        "heavy = [m for m in ('numba', 'hydra', 'pyarrow', 'finds.engine') if m in sys.modules]\n"
        "assert not heavy, heavy\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=REPO, capture_output=True)


def test_no_command_prints_help(capsys):
    assert main([]) == 2
    assert "run" in capsys.readouterr().out


def test_run_writes_tables_and_prints_summary(fake_engine, db_root, capsys):
    assert main(["run", *SAMPLE, f"store.root={db_root}", "program.seed=5"]) == 0
    out = capsys.readouterr().out
    (cfg,) = fake_engine.flown
    assert cfg.program.seed == 5 and cfg.runway.heading_deg == 30.0
    assert "touchdown" in out and f"{TOUCHDOWN_X_FT:.2f} ft" in out
    assert "cpu summary" in out  # CPUCHK=T in the sample deck
    assert "program: dt_s=0.05" in out  # OUTPS=T
    runs = duckdb.sql(
        f"select seed, status from read_parquet('{db_root}/runs/**/*.parquet', "
        "hive_partitioning=true)"
    ).fetchall()
    assert runs == [(5, "landed")]
    tables = {"runs", "events", "history", "channels", "failures", "sensor_params"}
    tables.add("navigator_params")  # empty: the fake engine runs no navigator
    assert {p.name for p in db_root.iterdir()} == tables


@pytest.mark.parametrize(
    "override",
    [
        "program.dt_s=-1",
        "no_such_group.key=1",
        "program.seed=abc",
        "program.dt_s=[",
        "store.sweep_id=a/b",
    ],
)
def test_bad_override_exits_2_and_writes_nothing(fake_engine, db_root, capsys, override):
    assert main(["run", f"store.root={db_root}", override]) == 2
    one_error_line(capsys.readouterr().err)
    assert not db_root.exists()
    assert fake_engine.flown == []


def test_config_error_from_compose(monkeypatch, fake_engine, db_root, capsys):
    def compose(overrides):
        raise ConfigError("program.dt_s=0.0: must be > 0")

    monkeypatch.setattr(finds.config, "compose", compose)
    assert main(["run", f"store.root={db_root}"]) == 2
    err = one_error_line(capsys.readouterr().err)
    assert err == "finds: error: program.dt_s=0.0: must be > 0"
    assert not db_root.exists()


def test_simulation_failure_exits_1_and_writes_nothing(fake_engine, db_root, capsys):
    def fly(cfg):
        raise FloatingPointError("state went NaN\nat t=12.3 s")

    fake_engine.fly = fly
    assert main(["run", *SAMPLE, f"store.root={db_root}"]) == 1
    err = one_error_line(capsys.readouterr().err)
    assert "simulation failed" in err and "t=12.3 s" in err
    assert not db_root.exists()


def test_write_failure_exits_1_and_leaves_no_file(monkeypatch, fake_engine, db_root, capsys):
    def refuse(*args):
        raise PermissionError("read-only file system")

    monkeypatch.setattr(os, "replace", refuse)
    assert main(["run", *SAMPLE, f"store.root={db_root}"]) == 1
    assert "read-only" in one_error_line(capsys.readouterr().err)
    assert [p for p in db_root.rglob("*") if p.is_file()] == []


def test_hydra_app(monkeypatch, fake_engine, tmp_path, capsys):
    import pipelines.run

    db = tmp_path / "db"
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(
        sys, "argv", ["run", *SAMPLE, f"store.root={db}", f"hydra.run.dir={tmp_path}/out"]
    )
    pipelines.run.main()
    assert "FINDS run" in capsys.readouterr().out
    assert len(list((db / "runs").rglob("*.parquet"))) == 1


def test_hydra_app_bad_config_exits_2(tmp_path):
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pipelines.run",
            f"store.root={tmp_path}/db",
            "program.dt_s=-1",
            f"hydra.run.dir={tmp_path}/out",
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        env={**os.environ, "HYDRA_FULL_ERROR": "0"},
    )
    assert done.returncode == 2, done.stderr
    assert "finds: error: program.dt_s=" in done.stderr
    assert not (tmp_path / "db").exists()


def test_real_engine_users_guide_sample(db_root, capsys):
    assert main(["run", *SAMPLE, f"store.root={db_root}"]) == 0
    out = capsys.readouterr().out
    assert "endpoint dispersion" in out
    assert "CAT II DH: height" in out and "from the GPIP" in out
    status = duckdb.sql(
        f"select status, t_end_s from read_parquet('{db_root}/runs/**/*.parquet')"
    ).fetchall()
    assert len(status) == 1
    events = duckdb.sql(
        f"select code from read_parquet('{db_root}/events/**/*.parquet') order by t_s"
    ).fetchall()
    assert events[0] == (1,)
    n_history = duckdb.sql(
        f"select count(*) from read_parquet('{db_root}/history/**/*.parquet')"
    ).fetchall()
    assert n_history[0][0] > 0
