"""Benchmarks of the truth flight (``make bench``): speed and size, reported, never asserted.

Reports, for the users' guide sample flown truth-only (guidance from the true state, no
sensors simulated):

- real-time factor: simulated seconds per wall-clock second of the compiled kernel,
  median of repeated flights on one core after compilation;
- the same kernel with Fig. 7's dual sensor suite and its El-2 failure, and the ratio of
  its kernel time to the truth-only kernel's (the sensors' budget is 1.30). Flights of
  the two cases alternate, so both see the same machine load; the ratio is given for the
  medians and for the minima (the least disturbed flights);
- cold compile time: a fresh process with an empty numba cache, import to first result;
- cached start time: a fresh process with a warm cache, import to first result;
- bytes written per run: the Parquet files one run adds to the database.

Results go to stdout and to ``bench-out/truth.json``.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# the sample flown on the truth (IEST=0): the truth and sensor cases
SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
]
FAMILIES = ("accelerometer", "rate_gyro", "mls", "airspeed", "attitude_gyro", "radar_altimeter")
# the sample with Fig. 7's FILTRT.INP as the guide's Table II shows it: the six input biases
# estimated, the attitude gyros used, guidance from the estimates (IEST=1)
NAVIGATOR = [
    *SAMPLE,
    "program.navigator=true",
    "program.guidance_source=estimate",
    "navigator.detectors=false",
]
TRUTH_ONLY = [*SAMPLE, "failures=none", *(f"sensors.{f}.replicas=0" for f in FAMILIES)]

_FIRST_FLIGHT = """
import time
t0 = time.perf_counter()
from finds.config import compose
from finds.engine import fly
fly(compose({overrides!r}))
print(time.perf_counter() - t0)
"""


def _fresh_process_seconds(cache_dir: str) -> float:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir, NUMBA_NUM_THREADS="1")
    code = _FIRST_FLIGHT.format(overrides=TRUTH_ONLY)
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    return float(out.stdout.strip().splitlines()[-1])


def main() -> int:
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    with tempfile.TemporaryDirectory() as cold_cache:
        cold_s = _fresh_process_seconds(cold_cache)
        cached_s = _fresh_process_seconds(cold_cache)

    from finds.config import compose
    from finds.engine import fly
    from finds.store.writer import write_run

    cfg = compose(TRUTH_ONLY)
    cfg_sensors = compose(SAMPLE)
    cfg_nav = compose(NAVIGATOR)
    fly(cfg)  # compile (or load) before timing
    walls, sims, walls_sensors, nav_rtf = [], [], [], []
    for _ in range(40):
        r = fly(cfg)
        walls.append(r.wall_s)
        sims.append(r.t_end_s)
        walls_sensors.append(fly(cfg_sensors).wall_s)
        rn = fly(cfg_nav)
        nav_rtf.append(rn.t_end_s / rn.wall_s)
    wall = statistics.median(walls)
    rtf = statistics.median(s / w for s, w in zip(sims, walls, strict=True))
    wall_sensors = statistics.median(walls_sensors)
    ratio_median = wall_sensors / wall
    ratio_min = min(walls_sensors) / min(walls)

    end_to_end = []
    for _ in range(10):
        t1 = time.perf_counter()
        fly(cfg)
        end_to_end.append(time.perf_counter() - t1)
    python_overhead_s = statistics.median(end_to_end) - wall

    with tempfile.TemporaryDirectory() as root:
        cfg_db = replace(cfg, store=replace(cfg.store, root=root))
        paths = write_run(cfg_db, fly(cfg_db))
        sizes = {name: Path(p).stat().st_size for name, p in paths.items()}

    report = {
        "case": "users_guide_sample, truth only (IEST=0), dt=0.05 s",
        "simulated_s": sims[0],
        "kernel_wall_s_median": wall,
        "real_time_factor": rtf,
        "sensors_case": "users_guide_sample with Fig. 7's SENSOR.INP (28 channels, 1 failure)",
        "sensors_kernel_wall_s_median": wall_sensors,
        "sensors_ratio_median": ratio_median,
        "sensors_ratio_min": ratio_min,
        "navigator_case": "users_guide_sample, FILTER=T, IEST=1, ICNTRL=1 (no detectors)",
        "navigator_real_time_factor": statistics.median(nav_rtf),
        "fly_overhead_s": python_overhead_s,
        "cold_compile_s": cold_s,
        "cached_start_s": cached_s,
        "bytes_per_run": sum(sizes.values()),
        "bytes_per_table": sizes,
    }
    print(f"case                 : {report['case']}")
    print(f"simulated time       : {sims[0]:.2f} s")
    print(f"kernel wall (median) : {wall * 1e3:.2f} ms on one core")
    print(f"real-time factor     : {rtf:,.0f}x")
    print(f"with Fig. 7 sensors  : {wall_sensors * 1e3:.2f} ms (median)")
    print(f"sensors / truth-only : {ratio_median:.3f} (medians), {ratio_min:.3f} (minima)")
    print(f"truth+sensors+filter : {statistics.median(nav_rtf):,.0f}x real time (IEST=1, dual)")
    print(f"fly() overhead       : {python_overhead_s * 1e3:.1f} ms (plumbing around the kernel)")
    print(f"cold compile         : {cold_s:.1f} s (fresh process, empty numba cache)")
    print(f"cached start         : {cached_s:.2f} s (fresh process, warm cache)")
    print(f"bytes written per run: {report['bytes_per_run']:,} ({sizes})")
    out = REPO / "bench-out"
    out.mkdir(exist_ok=True)
    (out / "truth.json").write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
