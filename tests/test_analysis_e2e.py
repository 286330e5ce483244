"""End to end (DESIGN §9): real flights through the CLI into a fresh database, then
``finds metrics``, ``finds print``, ``finds plot`` and ``finds report`` on it."""

from __future__ import annotations

from pathlib import Path

import pytest

from analysis import plots, report
from analysis.db import connect
from finds.cli import main

# the users' guide sample flown on the truth (FILTER=F, IEST=0)
SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
]


@pytest.fixture(scope="module")
def flown(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("e2e") / "db"
    for seed in (1, 2):
        argv = ["run", *SAMPLE, "wind.gust=true", f"program.seed={seed}", f"store.root={root}"]
        assert main(argv) == 0
    return root


def test_metrics_report_print_plot_on_real_runs(flown, tmp_path, capsys):
    assert main(["metrics", "--db", str(flown), "--metric", "touchdown_dispersion"]) == 0
    out = capsys.readouterr().out
    assert "touchdown_dispersion" in out
    con = connect(flown)
    (n_runs,) = con.sql("SELECT count(*) FROM runs").fetchall()[0]
    assert n_runs == 2
    built = report.sweep_report(con)
    assert built.figures() and all(plots.check_figure(f) == [] for f in built.figures())
    html = tmp_path / "sweep.html"
    assert main(["report", "--db", str(flown), "-o", str(html)]) == 0
    assert html.stat().st_size > 10_000
    (run_id,) = con.sql("SELECT run_id FROM runs ORDER BY seed LIMIT 1").fetchall()[0]
    assert (
        main(["report", "--db", str(flown), "--run", run_id[:6], "-o", str(tmp_path / "r.pdf")])
        == 0
    )
    capsys.readouterr()
    assert main(["print", run_id, "z_true_m", "--db", str(flown), "--stats"]) == 0
    assert "whiteness test" in capsys.readouterr().out
    png = tmp_path / "profile.png"
    assert (
        main(["plot", run_id, "z_true_m", "--vs", "x_true_m", "--db", str(flown), "-o", str(png)])
        == 0
    )
    assert png.stat().st_size > 1000
