"""Healing of repaired failures (README, docs/detection.md).

``python -m pipelines.healing [--seeds 1:21] [--jobs 2] [overrides]`` flies the users'
guide sample (dual sensors, IEST=1) with a 10σ bias failure on replica 1 of each output
type at a time drawn in [60, 200] s, once repaired 20 s after the onset and once
permanent, and prints per type the share of repaired failures healed (event 17) within
two healing windows (KMXHLR × WINDOW) of the repair, the median and largest delay after
the repair, and the permanent failures healed (there should be none).

``--sensors accel_x,accel_z`` picks the types; inputs are healed only when their detectors
run (``navigator=matched``, or ``navigator.detect_inputs=true``).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace

import numpy as np

from finds import streams
from finds.config import FailureSpec, FindsConfig, compose
from finds.engine import fly
from finds.events import Event
from finds.sensors.catalog import BY_NAME

SENSORS = ("mls_azimuth", "mls_elevation", "mls_range", "airspeed", "attitude_theta")
REPAIR_AFTER_S = 20.0


def one(base: FindsConfig, sensor: str, seed: int, repaired: bool) -> tuple:
    onset = 60.0 + 140.0 * float(streams.stream(seed, "healing-study", sensor).random())
    end = onset + REPAIR_AFTER_S if repaired else None
    spec = FailureSpec(
        sensor=sensor, replica=1, mode="bias", level=10.0, onset_s=onset,
        onset_jitter_s=0.0, end_s=end,
    )  # fmt: skip
    cfg = replace(
        base,
        program=replace(base.program, seed=seed),
        failures=replace(base.failures, schedule=(spec,)),
    )
    r = fly(cfg)
    # the failed replica's healings (a wrongly isolated healthy one may heal too)
    index = BY_NAME[sensor].index
    heals = [
        float(t)
        for t, c, ints in zip(r.event_t_s, r.event_code, r.event_ints, strict=True)
        if c == Event.SENSOR_HEALED and int(ints[1]) == index and int(ints[2]) == 1
    ]
    return sensor, repaired, end, heals


def _seeds(text: str) -> range:
    lo, _, hi = text.partition(":")
    return range(int(lo), int(hi))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pipelines.healing", description=__doc__)
    parser.add_argument("--seeds", type=_seeds, default=range(1, 21), help="lo:hi")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--sensors", default=",".join(SENSORS))
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args(argv)
    base = compose(
        ["+experiment=users_guide_sample", "failures=none", "program.history=false"]
        + args.overrides
    )
    windows_s = 2 * base.navigator.healing_windows * base.navigator.window_s
    sensors = args.sensors.split(",")
    cases = [(s, seed, rep) for s in sensors for seed in args.seeds for rep in (True, False)]
    fly(replace(base, program=replace(base.program, stop_time_s=1.0)))  # compile once
    if args.jobs <= 1:
        res = [one(base, *c) for c in cases]
    else:
        from joblib import Parallel, delayed

        res = Parallel(n_jobs=args.jobs)(delayed(one)(base, *c) for c in cases)
    print(
        f"| sensor | repaired failures healed within {windows_s:.0f} s of the repair "
        "| median / largest delay (s) | permanent failures healed |"
    )
    print("|---|---|---|---|")
    for s in sensors:
        rep = [x for x in res if x[0] == s and x[1]]
        perm = [x for x in res if x[0] == s and not x[1]]
        delays = np.array([x[3][0] - x[2] for x in rep if x[3] and x[3][0] >= x[2]])
        ok = int(np.sum(delays <= windows_s + 1e-9))
        med = f"{np.median(delays):.2f} / {delays.max():.2f}" if delays.size else "–"
        healed_perm = sum(1 for x in perm if x[3])
        print(f"| {s} | {ok}/{len(rep)} | {med} | {healed_perm}/{len(perm)} |")
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
