"""Detection performance per sensor type, failure mode and replication (README, docs).

``python -m pipelines.detection [--seeds 1:21] [--jobs 2] [--replicas 1,2,3] [overrides]``
flies the users' guide sample (IEST=1, ``navigator=matched``: the input detectors need its
error model) with one failure on replica 1 of each sensor type the filter uses, for each
failure mode the type's family supports, at a time drawn uniformly in [60, 200] s per seed
(the radar altimeter, which the filter uses only below HRADAR, in [253, 262] s;
``--radar-window 60:200`` gives it the others' window, the issue's as written). Levels:
10σ for increased noise, bias and scale factor; the family's hardover and null; a ramp
whose slope reaches 10σ of the normal operating bias in 10 s. It prints a Markdown table:
per type, mode and replication, the share of runs detected with the right sensor and
replica, the median and 95th-percentile delay from the onset, and the false or wrong
declarations.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, replace

import numpy as np

from finds import streams
from finds.config import FailureSpec, FindsConfig, compose
from finds.engine import fly
from finds.events import Event
from finds.sensors.catalog import BY_NAME, allowed_modes

TYPES = (
    "accel_x", "accel_y", "accel_z", "rate_gyro_p", "rate_gyro_q", "rate_gyro_r",
    "mls_azimuth", "mls_elevation", "mls_range", "airspeed", "attitude_phi",
    "attitude_theta", "attitude_psi", "radar_altimeter",
)  # fmt: skip
_BIAS_KEY = {
    "accelerometer": "bias_sd_g",
    "rate_gyro": "bias_sd_dps",
    "mls": "bias_sd",
    "airspeed": "bias_sd_mps",
    "attitude_gyro": "bias_sd_deg",
    "radar_altimeter": "bias_sd_m",
}
WINDOW_S = (60.0, 200.0)
RA_WINDOW_S = (253.0, 262.0)


@dataclass(frozen=True)
class Outcome:
    sensor: str
    mode: str
    replicas: int
    seed: int
    onset_s: float
    status: str
    delay_s: float | None  # first correct declaration − onset; None: not detected
    wrong: int  # declarations of anything else


def failure_for(cfg: FindsConfig, sensor: str, mode: str, onset_s: float) -> FailureSpec:
    s = BY_NAME[sensor]
    level = None
    if mode in ("increased_noise", "bias", "scale_factor"):
        level = 10.0
    elif mode == "ramp":
        sd = getattr(getattr(cfg.sensors, s.family), _BIAS_KEY[s.family])[s.axis]
        level = float(sd)  # 10σ in 10 s: σ per second (config units)
    return FailureSpec(
        sensor=sensor, replica=1, mode=mode, level=level, onset_s=onset_s, onset_jitter_s=0.0
    )


def one(
    base: FindsConfig,
    sensor: str,
    mode: str,
    replicas: int,
    seed: int,
    ra_window: tuple[float, float] = RA_WINDOW_S,
) -> Outcome:
    lo, hi = ra_window if sensor == "radar_altimeter" else WINDOW_S
    onset = lo + (hi - lo) * float(streams.stream(seed, "detection-study", sensor).random())
    family = BY_NAME[sensor].family
    sensors = replace(
        base.sensors, **{family: replace(getattr(base.sensors, family), replicas=replicas)}
    )
    cfg = replace(base, sensors=sensors, program=replace(base.program, seed=seed))
    cfg = replace(
        cfg,
        failures=replace(cfg.failures, schedule=(failure_for(cfg, sensor, mode, onset),)),
    )
    r = fly(cfg)
    t_on = next(
        (float(t) for t, c in zip(r.event_t_s, r.event_code, strict=True) if c == 14), onset
    )
    delay, wrong = score(r.event_t_s, r.event_code, r.event_ints, sensor, t_on)
    return Outcome(sensor, mode, replicas, seed, t_on, r.status, delay, wrong)


def score(event_t, event_code, event_ints, sensor: str, t_on: float) -> tuple[float | None, int]:
    """(delay, wrong declarations) of one run whose replica 1 of ``sensor`` failed at
    ``t_on``. Detected and isolated: the first declaration at or after the onset names the
    failed sensor and replica 1 (or 0, every replica); a healthy replica isolated first,
    then the failed one declared as the only one left, is not an isolation. Wrong: every
    declaration of anything else, and any before the onset."""
    delay, wrong, first = None, 0, True
    for t, c, ints in zip(event_t, event_code, event_ints, strict=True):
        if c not in (Event.SINGULAR_DETECTION, Event.MULTIPLE_DETECTION):
            continue
        right = int(ints[1]) == BY_NAME[sensor].index and int(ints[2]) in (0, 1)
        if t >= t_on and first and right:
            delay = float(t) - t_on
        if not right or t < t_on:
            wrong += 1
        first = first and t < t_on
    return delay, wrong


def markdown(outcomes: list[Outcome]) -> str:
    lines = [
        "| sensor | mode | replicas | detected & isolated | median delay (s) "
        "| 95th pct delay (s) | wrong declarations | not landed |",
        "|---|---|---|---|---|---|---|---|",
    ]
    keys = sorted(
        {(o.sensor, o.mode, o.replicas) for o in outcomes},
        key=lambda k: (TYPES.index(k[0]), k[1], k[2]),
    )
    for key in keys:
        runs = [o for o in outcomes if (o.sensor, o.mode, o.replicas) == key]
        d = np.array([o.delay_s for o in runs if o.delay_s is not None])
        med = f"{np.median(d):.2f}" if d.size else "–"
        p95 = f"{np.percentile(d, 95):.2f}" if d.size else "–"
        lines.append(
            f"| {key[0]} | {key[1]} | {key[2]} | {d.size}/{len(runs)} | {med} | {p95} "
            f"| {sum(o.wrong for o in runs)} | {sum(o.status != 'landed' for o in runs)} |"
        )
    return "\n".join(lines)


def _seeds(text: str) -> range:
    lo, _, hi = text.partition(":")
    return range(int(lo), int(hi))


def _window(text: str) -> tuple[float, float]:
    lo, _, hi = text.partition(":")
    try:
        window = (float(lo), float(hi))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected lo:hi in seconds") from None
    if not 0.0 <= window[0] < window[1]:
        raise argparse.ArgumentTypeError(f"{text!r}: need 0 <= lo < hi")
    return window


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pipelines.detection", description=__doc__)
    parser.add_argument("--seeds", type=_seeds, default=range(1, 21), help="lo:hi")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--replicas", default="1,2,3")
    parser.add_argument("--sensors", default=",".join(TYPES))
    parser.add_argument(
        "--radar-window", type=_window, default=RA_WINDOW_S, help="lo:hi (s), the RA's onsets"
    )
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args(argv)
    base = compose(
        [
            "+experiment=users_guide_sample",
            "program.navigator=true",
            "program.guidance_source=estimate",
            "program.history=false",
            "navigator=matched",
            *args.overrides,
        ]
    )
    cases = [
        (sensor, mode, int(n), seed)
        for sensor in args.sensors.split(",")
        for mode in allowed_modes(sensor)
        for n in args.replicas.split(",")
        for seed in args.seeds
    ]
    fly(replace(base, program=replace(base.program, stop_time_s=1.0)))  # compile once
    if args.jobs <= 1:
        outcomes = [one(base, *c, args.radar_window) for c in cases]
    else:
        from joblib import Parallel, delayed

        outcomes = Parallel(n_jobs=args.jobs, verbose=5)(
            delayed(one)(base, *c, args.radar_window) for c in cases
        )
    print(markdown(outcomes))
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
