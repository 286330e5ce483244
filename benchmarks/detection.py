"""Benchmark of a full FINDS run (``make bench``): the filter with its detectors, reported,
never asserted.

For the users' guide sample guided by the estimates (IEST=1) with every sensor family at
1, 2 and 3 replicas, the real-time factor on one core (simulated seconds per kernel
wall-clock second, median of repeated flights) of:

- the filter alone (ICNTRL=1),
- the filter with the output detectors of Fig. 7's FILTIN (the sample),
- ``navigator=matched`` with every detector, inputs included (32 bias states).

The cases alternate flight by flight so that all see the same machine load. Results go to
stdout and to ``bench-out/detection.json``.
"""

from __future__ import annotations

import json
import os
import statistics
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
FAMILIES = ("accelerometer", "rate_gyro", "mls", "airspeed", "attitude_gyro", "radar_altimeter")
BASE = [
    "+experiment=users_guide_sample",
    "program.navigator=true",
    "program.guidance_source=estimate",
    "program.history=false",
]
CASES = {
    "filter alone (ICNTRL=1)": ["navigator.detectors=false"],
    "filter + output detectors (Fig. 7)": [],
    "navigator=matched, all detectors": ["navigator=matched"],
}
REPEATS = 15


def main() -> int:
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    from finds.config import compose
    from finds.engine import fly

    report: dict[str, dict[str, float]] = {}
    for n in (1, 2, 3):
        reps = [f"sensors.{f}.replicas={n}" for f in FAMILIES]
        # one replica cannot carry the sample's El-2 failure: fly it failure-free
        fail = ["failures=none"] if n == 1 else []
        cfgs = {name: compose([*BASE, *reps, *fail, *extra]) for name, extra in CASES.items()}
        for cfg in cfgs.values():
            fly(cfg)  # compile (or load) before timing
        rtf: dict[str, list[float]] = {name: [] for name in cfgs}
        for _ in range(REPEATS):
            for name, cfg in cfgs.items():
                r = fly(cfg)
                rtf[name].append(r.t_end_s / r.wall_s)
        report[f"{n} replica(s)"] = {name: statistics.median(v) for name, v in rtf.items()}
    print(f"{'real-time factor (median, one core)':<40}" + "".join(f"{k:>16}" for k in report))
    for name in CASES:
        row = "".join(f"{report[k][name]:>15,.0f}x" for k in report)
        print(f"{name:<40}{row}")
    out = REPO / "bench-out"
    out.mkdir(exist_ok=True)
    (out / "detection.json").write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
