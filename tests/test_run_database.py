"""The real sample flight through ``finds run`` into the run database: determinism of the
tables, history decimation (NTICK) and channel groups."""

from __future__ import annotations

import shutil

import duckdb
import pyarrow.parquet as pq
import pytest

from finds.cli import main
from finds.config import compose
from finds.engine import fly

# the users' guide sample flown on the truth (FILTER=F, IEST=0)
SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
]
# wall-clock and provenance columns of the catalog; everything else must repeat exactly
VOLATILE_RUN_COLUMNS = {"wall_s", "created_at", "code_version"}


def _files(root):
    return {p.relative_to(root): p for p in root.rglob("*.parquet")}


def test_same_config_and_seed_give_bit_identical_tables(tmp_path, capsys):
    root = tmp_path / "db"
    args = ["run", *SAMPLE, "wind.gust=true", f"store.root={root}"]
    assert main(args) == 0
    first = {rel: (p.read_bytes(), pq.read_table(p)) for rel, p in _files(root).items()}
    shutil.rmtree(root)
    assert main(args) == 0
    capsys.readouterr()
    second = _files(root)
    assert first.keys() == second.keys()
    for rel, (data, table) in first.items():
        if rel.parts[0] == "runs":
            again = pq.read_table(second[rel])
            keep = [c for c in table.column_names if c not in VOLATILE_RUN_COLUMNS]
            assert table.select(keep).equals(again.select(keep))
        else:
            assert data == second[rel].read_bytes(), rel


def test_another_seed_gives_other_gusts(tmp_path, capsys):
    roots = [tmp_path / "s1", tmp_path / "s2"]
    for seed, root in zip((1, 2), roots, strict=True):
        assert (
            main(["run", *SAMPLE, "wind.gust=true", f"program.seed={seed}", f"store.root={root}"])
            == 0
        )
    capsys.readouterr()
    q = (
        "select value from read_parquet('{}/history/**/*.parquet') "
        "where channel = 'y_true_m' order by t_s"
    )
    y1 = duckdb.sql(q.format(roots[0])).fetchall()
    y2 = duckdb.sql(q.format(roots[1])).fetchall()
    assert y1 != y2


@pytest.mark.parametrize("ntick", [1, 20, 37])
def test_history_every_ntick_steps(ntick):
    cfg = compose([*SAMPLE, f"program.history_every={ntick}", "program.stop_time_s=30"])
    r = fly(cfg)
    dt = cfg.program.dt_s
    assert r.history_t_s[0] == 0.0
    assert r.history_t_s[1] - r.history_t_s[0] == pytest.approx(ntick * dt)
    assert len(r.history_t_s) == int(round(30.0 / dt)) // ntick + 1


def test_history_groups_select_the_channels(tmp_path, capsys):
    root = tmp_path / "db"
    groups = "program.history_groups=[controls,body_rates]"
    assert main(["run", *SAMPLE, groups, f"store.root={root}"]) == 0
    capsys.readouterr()
    rows = duckdb.sql(
        f"select distinct channel from read_parquet('{root}/history/**/*.parquet') order by 1"
    ).fetchall()
    assert [r[0] for r in rows] == sorted(
        [
            "aileron_deg",
            "elevator_deg",
            "rudder_deg",
            "thrust_lb",
            "pitch_rate_true_dps",
            "roll_rate_true_dps",
            "yaw_rate_true_dps",
        ]
    )
