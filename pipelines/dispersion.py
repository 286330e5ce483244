"""Touchdown dispersion of the users' guide sample over many seeds (README table).

``python -m pipelines.dispersion [--seeds 1001:1101] [overrides ...]`` flies the sample
once per seed for each case (calm air, the sample wind, thunderstorm and clear-air gusts)
and prints a Markdown table of the distance past the threshold, the lateral offset and the
sink rate at touchdown: mean, standard deviation and worst case. Extra Hydra overrides
apply to every case.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace

import numpy as np

from finds.config import FindsConfig, compose
from finds.engine import fly
from finds.events import Event
from finds.units import FT

CASES: dict[str, dict[str, object]] = {
    "calm air (no wind)": {"speed_kt": 0.0},
    "sample wind, no gusts": {},
    "thunderstorm gusts, SDSUBW = 2 ft/s": {"gust": True, "gust_kind": "thunderstorm"},
    "clear-air gusts, SDSUBW = 2 ft/s": {"gust": True, "gust_kind": "clear_air"},
    "clear-air gusts, SDSUBW = 4 ft/s": {
        "gust": True,
        "gust_kind": "clear_air",
        "gust_sd_fps": 4.0,
    },
}


def touchdowns(cfg: FindsConfig, seeds: range) -> np.ndarray:
    """(n, 3): distance past the threshold (ft), lateral (ft, + right), sink (ft/s)."""
    rows = []
    for seed in seeds:
        r = fly(replace(cfg, program=replace(cfg.program, seed=seed)))
        td = r.event(Event.TOUCHDOWN)
        if td is None:
            rows.append((np.nan, np.nan, np.nan))
        else:
            rows.append((td["x_m"] / FT, td["y_m"] / FT, td["sink_rate_mps"] / FT))
    return np.asarray(rows)


def _seeds(text: str) -> range:
    lo, _, hi = text.partition(":")
    return range(int(lo), int(hi))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pipelines.dispersion", description=__doc__)
    parser.add_argument("--seeds", type=_seeds, default=range(1001, 1101), help="lo:hi")
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args(argv)
    # the truth flight (IEST=0) unless the overrides say otherwise
    truth = ["program.navigator=false", "program.guidance_source=truth"]
    base = compose(
        ["+experiment=users_guide_sample", *truth, "program.history=false", *args.overrides]
    )
    base = replace(
        base, program=replace(base.program, stop_time_s=max(base.program.stop_time_s, 400.0))
    )
    print(
        "| case | runs | past threshold (ft) mean / σ / min–max | lateral (ft) mean / σ / worst "
        "| sink (ft/s) mean / σ / worst |"
    )
    print("|---|---|---|---|---|")
    for name, wind in CASES.items():
        cfg = replace(base, wind=replace(base.wind, **wind))
        seeds = args.seeds if cfg.wind.gust else range(base.program.seed, base.program.seed + 1)
        a = touchdowns(cfg, seeds)
        landed = ~np.isnan(a[:, 0])
        x, y, s = a[landed, 0], a[landed, 1], a[landed, 2]
        worst_y = y[np.argmax(np.abs(y))]
        sd = (lambda v: f"{v.std(ddof=1):.2f}") if len(x) > 1 else (lambda v: "–")
        print(
            f"| {name} | {landed.sum()}/{len(a)} "
            f"| {x.mean():.0f} / {sd(x)} / {x.min():.0f}–{x.max():.0f} "
            f"| {y.mean():.2f} / {sd(y)} / {worst_y:.2f} "
            f"| {s.mean():.2f} / {sd(s)} / {s.max():.2f} |"
        )
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
