"""Benchmarks of sweeps (``make bench``): reported, never asserted.

Every sweep runs as the real command (``finds sweep``, joblib workers, the users' guide
sample with gusts and its 1 Hz history) into a fresh database:

- the acceptance sweep, 1,000 flights (5 points x 200 seeds, 50 seeds a job) on 2
  workers: flights per second end to end, writes included, both for the whole command
  (process start, planning, compiling or loading the kernels, flying, writing) and for
  the launch alone (what a long sweep approaches), and bytes written per run;
- the speed-up of 2 workers over 1 on 400 flights (2 points x 200 seeds);
- one core in-process: :func:`finds.batch.fly_batch` + :func:`write_job` of 200 seeds;
- bytes per run with the seven truth history groups only (the default before the sensor
  measurement errors joined it), and how many cores two busy processes actually get, which
  bounds the speed-up when other jobs share the machine.

``--points`` replaces the acceptance sweep's points, e.g. ``--points failures=a,b,c,d,e``
once failure presets exist. Results go to stdout and ``bench-out/sweep.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))  # in-process figures measure this checkout, like the commands
# the truth flight (IEST=0), as the sweep acceptance was measured
BASE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
    "wind.gust=true",
    "run.batch_size=50",
]
# the acceptance sweep: 5 failure presets (x 200 seeds, dual sensors, 1 Hz history)
ACCEPTANCE_POINTS = [
    "failures=users_guide_el2_bias,mls_azimuth_1_bias,airspeed_1_bias,rate_gyro_q_1_ramp,"
    "accel_z_1_noise"
]
# The default history before the sensors added measurement_errors (55 noise-like channels).
TRUTH_GROUPS = (
    "program.history_groups=[ground_track,true_attitudes,true_body_accel,airspeed,"
    "performance,body_rates,controls]"
)
FLOWN = re.compile(r"this launch flew (\d+) runs in ([\d.]+) s")


def sweep(root: Path, workers: int, overrides: list[str]) -> dict:
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    started = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "finds.cli", "sweep", "--no-progress", "--workers", str(workers)]
        + [*overrides, f"store.root={root}"],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    wall = time.perf_counter() - started
    runs, launch_s = FLOWN.search(done.stdout).groups()
    size = sum(p.stat().st_size for p in root.rglob("*.parquet") if "channels" not in p.parts)
    return {
        "tables": table_bytes(root, int(runs)),
        "runs": int(runs),
        "command_s": wall,
        "launch_s": float(launch_s),
        "bytes": size,
        "report": done.stdout.strip().splitlines()[-1],
    }


_BUSY = """
import time
t = time.perf_counter()
while time.perf_counter() - t < 2:
    pass
print(time.process_time() / (time.perf_counter() - t))
"""


def cores_available() -> float:
    """CPU seconds per second two busy processes get together (2.0 on an idle 2-core
    machine): the ceiling of a 2-worker speed-up while other jobs share the machine."""
    procs = [
        subprocess.Popen([sys.executable, "-c", _BUSY], stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    return sum(float(p.communicate()[0]) for p in procs)


def table_bytes(root: Path, runs: int) -> dict[str, float]:
    sizes: dict[str, float] = {}
    for p in root.rglob("*.parquet"):
        table = p.relative_to(root).parts[0]
        sizes[table] = sizes.get(table, 0) + p.stat().st_size / runs
    return {k: round(v) for k, v in sorted(sizes.items()) if k != "channels"}


def in_process(root: Path, seeds: int) -> float:
    """Flights per second of one job on one core, writes included."""
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    from finds.batch import fly_batch, job_spec
    from finds.config import compose
    from finds.engine import fly
    from finds.store.writer import write_job

    cfg = compose([*BASE[:2], f"run.seeds={seeds}", f"store.root={root}", "store.sweep_id=b"])
    fly(cfg)  # compile or load the kernels first
    spec = job_spec(cfg)
    started = time.perf_counter()
    write_job(str(root), spec.sweep_id, spec.job_id, fly_batch(cfg, spec))
    return seeds / (time.perf_counter() - started)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", nargs="*", default=ACCEPTANCE_POINTS)
    parser.add_argument("--seeds", type=int, default=200)
    args = parser.parse_args(argv)
    acceptance = [*BASE, *args.points, f"run.seeds={args.seeds}"]
    pair = [*BASE, "wind.gust_sd_fps=1,2", "run.seeds=200"]
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        # compile (or load) the kernels once, so no measured sweep pays for it
        subprocess.run(
            [sys.executable, "-m", "finds.cli", "sweep", "--dry-run", *pair],
            cwd=REPO,
            capture_output=True,
            check=True,
        )
        core = in_process(tmp_path / "core", 200)
        cores = cores_available()
        one = sweep(tmp_path / "one", 1, pair)
        two = sweep(tmp_path / "two", 2, pair)
        big = sweep(tmp_path / "big", 2, acceptance)
        truth_only = sweep(tmp_path / "truth", 2, [*pair[:-1], "run.seeds=50", TRUTH_GROUPS])
        cores_after = cores_available()
    report = {
        "acceptance_command": "finds sweep --workers 2 " + " ".join(acceptance),
        "acceptance_runs": big["runs"],
        "acceptance_command_s": big["command_s"],
        "flights_per_s_command": big["runs"] / big["command_s"],
        "flights_per_s_launch": big["runs"] / big["launch_s"],
        "bytes_per_run": big["bytes"] / big["runs"],
        "bytes_per_run_by_table": big["tables"],
        "bytes_per_run_truth_history_groups": truth_only["bytes"] / truth_only["runs"],
        "cores_available": [cores, cores_after],
        "one_core_in_process_flights_per_s": core,
        "workers_1_launch_s": one["launch_s"],
        "workers_2_launch_s": two["launch_s"],
        "speedup_2_over_1": one["launch_s"] / two["launch_s"],
        "speedup_2_over_1_command": one["command_s"] / two["command_s"],
        "acceptance_report": big["report"],
    }
    print(f"acceptance sweep     : {report['acceptance_command']}")
    print(f"  {big['report']}")
    print(
        f"  {big['runs']} flights in {big['command_s']:.1f} s (whole command): "
        f"{report['flights_per_s_command']:.1f} flights/s; launch alone "
        f"{report['flights_per_s_launch']:.1f} flights/s"
    )
    print(f"  bytes per run      : {report['bytes_per_run']:,.0f} (all tables but channels)")
    print(f"    by table         : {big['tables']}")
    print(
        f"  bytes per run, the seven truth history groups only: "
        f"{report['bytes_per_run_truth_history_groups']:,.0f}"
    )
    print(f"one core in-process  : {core:.1f} flights/s (fly_batch + write_job, 200 seeds)")
    print(
        f"cores available      : {cores:.2f} before, {cores_after:.2f} after, of 2 "
        "(two busy processes, CPU s per wall s)"
    )
    print(
        f"2 workers over 1     : {report['speedup_2_over_1']:.2f}x on 400 flights "
        f"(launch {one['launch_s']:.1f} s -> {two['launch_s']:.1f} s; whole command "
        f"{report['speedup_2_over_1_command']:.2f}x)"
    )
    out = REPO / "bench-out"
    out.mkdir(exist_ok=True)
    (out / "sweep.json").write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
