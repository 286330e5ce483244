"""Consistency of the no-fail filter over many nominal flights (README, docs/navigator.md).

``python -m pipelines.consistency [--seeds 1:51] [--jobs 2] [overrides ...]`` flies the
users' guide sample without failures, guided by the estimates (IEST=1), once per seed,
and prints Markdown tables of

- the NEES of the 11 navigation states and the NIS per measurement, averaged over the
  runs at every tick and then over time, with the 95 % χ² bounds of a per-tick ensemble
  average (Bar-Shalom, Li & Kirubarajan §5.4: N·ε̄ₖ ~ χ²(N·n)) and the share of ticks
  inside them;
- per measurement type, the users' guide whiteness test (Appendix A) of its averaged
  residual, as the share of runs that pass;
- per bias state, the share of runs whose estimate at touchdown is within 2σ (its own
  reported σ) of the bias the filter actually sees: the active input replica's drawn bias,
  or the mean of the output replicas' drawn biases.

The default navigator is ``navigator=matched`` (conf/navigator/matched.yaml); pass
``navigator=default`` with Fig. 7's INOBPS to measure the sample's own filter.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, replace

import numpy as np

from analysis.stats import BAND_Z, MAX_LAGS, WHITE_FRACTION, channel_stats
from finds.config import FindsConfig, compose
from finds.engine import fly
from finds.events import Event
from finds.sensors.catalog import BY_NAME

WINDOW_S = (50.0, 240.0)  # 15 s after the filter's turn-on to before the flare
MEASUREMENTS = (
    "mls_azimuth",
    "mls_elevation",
    "mls_range",
    "airspeed",
    "attitude_phi",
    "attitude_theta",
    "attitude_psi",
    "radar_altimeter",
)
FIG7_INOBPS = "navigator.bias_states=[accel_x,accel_y,accel_z,rate_gyro_p,rate_gyro_q,rate_gyro_r]"


@dataclass(frozen=True)
class RunConsistency:
    """One flight: per-tick NEES, NIS and its degrees of freedom over the window, each
    measurement's sequential NIS terms and averaged residual, and per Table 1 bias state
    (estimate, σ, actual bias) at touchdown, in SI units."""

    seed: int
    status: str
    t_s: np.ndarray
    nees: np.ndarray
    nis: np.ndarray
    nis_dof: np.ndarray
    residuals: dict[str, np.ndarray]
    biases: dict[str, tuple[float, float, float]]


_TRUE_INPUT = {
    "accel_x": ("ax_true_mps2", 1.0),
    "accel_y": ("ay_true_mps2", 1.0),
    "accel_z": ("az_true_mps2", 1.0),
    "rate_gyro_p": ("roll_rate_true_dps", math.pi / 180.0),
    "rate_gyro_q": ("pitch_rate_true_dps", math.pi / 180.0),
    "rate_gyro_r": ("yaw_rate_true_dps", math.pi / 180.0),
}


def actual_biases(
    r, t_end: float, scale_estimated: frozenset = frozenset(), span_s: float = 30.0
) -> dict[str, float]:
    """The bias each filter input or measurement carries (SI) before ``t_end``: the active
    (first) input replica's drawn bias, plus, for a family whose scale factors the filter
    does not estimate (``scale_estimated``), the scale factor times the mean true input over
    ``span_s`` (on the z accelerometer SDSFLA·g is a bias the filter cannot tell apart);
    and the mean of the output replicas' drawn biases."""
    t = r.history_t_s
    m = (t > t_end - span_s) & (t <= t_end)
    by_sensor: dict[str, list[tuple[int, float]]] = {}
    for row in r.sensors.params:
        name = row["sensor"]
        b = row["bias"] * BY_NAME[name].si
        estimated = row["family"] in scale_estimated
        if name in _TRUE_INPUT and row["scale_factor"] is not None and not estimated:
            channel, f = _TRUE_INPUT[name]
            b += row["scale_factor"] * float(np.mean(r.channel(channel)[m])) * f
        by_sensor.setdefault(name, []).append((row["replica"], b))
    out = {}
    for name, reps in by_sensor.items():
        if BY_NAME[name].index <= 6:
            out[name] = dict(reps)[1]
        else:
            out[name] = float(np.mean([b for _, b in reps]))
    return out


def measure_run(cfg: FindsConfig, seed: int) -> RunConsistency:
    cfg = replace(cfg, program=replace(cfg.program, seed=seed))
    r = fly(cfg)
    t = r.history_t_s
    m = (t >= WINDOW_S[0]) & (t <= WINDOW_S[1])
    td = r.event(Event.TOUCHDOWN)
    # residuals from the window's start to touchdown (the radar altimeter's come late)
    mr = (t >= WINDOW_S[0]) & (t < (td["t_s"] if td is not None else t[-1]))
    residuals = {}
    for name in MEASUREMENTS:
        unit = "m" if name in ("mls_range", "radar_altimeter") else "deg"
        unit = "mps" if name == "airspeed" else unit
        residuals[name] = r.channel(f"{name}_residual_{unit}")[mr]
    biases = {}
    if td is not None:
        k = int(np.searchsorted(t, td["t_s"])) - 1
        states = cfg.navigator.bias_states
        scale = frozenset(
            fam for fam in ("rate_gyro", "accelerometer") if f"{fam}_scale_factor" in states
        )
        truth = actual_biases(r, td["t_s"], scale)
        for name in cfg.navigator.bias_states:
            if name not in BY_NAME:
                continue
            s = BY_NAME[name]
            unit = {"m/s^2": "mps2", "deg/s": "dps", "m/s": "mps"}.get(s.unit, s.unit)
            est = r.channel(f"bias_{name}_est_{unit}")[k] * s.si
            sd = r.channel(f"bias_{name}_sd_{unit}")[k] * s.si
            biases[name] = (float(est), float(sd), truth[name])
    return RunConsistency(
        seed=seed,
        status=r.status,
        t_s=t[m],
        nees=r.channel("nees")[m],
        nis=r.channel("nis")[m],
        nis_dof=r.channel("nis_dof")[m],
        residuals=residuals,
        biases=biases,
    )


def chi2_bounds(dof: float, runs: int, p: float = 0.95) -> tuple[float, float]:
    """95 % bounds of an average of ``runs`` χ²(dof) samples: χ²(runs·dof) / runs."""
    from scipy.stats import chi2

    a = (1.0 - p) / 2.0
    n = runs * dof
    return float(chi2.ppf(a, n) / runs), float(chi2.ppf(1.0 - a, n) / runs)


def summarise(runs: list[RunConsistency], nx: int = 11) -> dict:
    """The tables' numbers: ensemble NEES/NIS per tick, their time averages, bounds and
    shares of ticks inside; per-measurement NIS and whiteness; per-bias 2σ shares."""
    ok = [r for r in runs if r.status == "landed"]
    n_t = min(len(r.t_s) for r in ok)
    nees = np.vstack([r.nees[:n_t] for r in ok])
    nis = np.vstack([r.nis[:n_t] for r in ok])
    dof = np.vstack([r.nis_dof[:n_t] for r in ok])
    n = len(ok)
    nees_k = nees.mean(axis=0)
    lo, hi = chi2_bounds(nx, n)
    nis_k = nis.sum(axis=0) / dof.sum(axis=0)  # per measurement
    d_mean = float(dof.mean())
    nlo, nhi = chi2_bounds(d_mean, n)
    out = {
        "runs": n,
        "flown": len(runs),
        "nees_mean": float(nees_k.mean()),
        "nees_bounds": (lo, hi),
        "nees_inside": float(np.mean((nees_k >= lo) & (nees_k <= hi))),
        "nis_mean": float(nis_k.mean()),
        "nis_bounds": (nlo / d_mean, nhi / d_mean),
        "nis_inside": float(np.mean((nis_k >= nlo / d_mean) & (nis_k <= nhi / d_mean))),
        "measurements": {},
        "biases": {},
    }
    for name in MEASUREMENTS:
        white, sacfs, samples = [], [], 0
        for r in ok:
            x = r.residuals[name]
            x = x[np.isfinite(x)]
            if x.size >= 8:
                st = channel_stats(x, max_lag=MAX_LAGS)
                white.append(st.white)
                sacfs.append(st.sacf)
                samples += x.size
        pooled = np.nanmean(np.vstack(sacfs), axis=0) if sacfs else np.full(MAX_LAGS, np.nan)
        band = BAND_Z / math.sqrt(samples) if samples else math.nan
        out["measurements"][name] = {
            "runs": len(white),
            "white": float(np.mean(white)) if white else math.nan,
            "samples": samples,
            "pooled_inside": float(np.mean(np.abs(pooled) <= band)) if sacfs else math.nan,
            "pooled_worst": float(np.nanmax(np.abs(pooled)) / band) if sacfs else math.nan,
        }
    for name in ok[0].biases:
        z = [abs(r.biases[name][0] - r.biases[name][2]) / r.biases[name][1] for r in ok]
        out["biases"][name] = {"runs": len(z), "within_2sd": float(np.mean(np.array(z) <= 2.0))}
    return out


def white_pass_probability(lags: int = MAX_LAGS) -> float:
    """P(≥ 95 % of ``lags`` independent N(0, 1/N) SACF inside ±1.96/√N): binomial."""
    from scipy.stats import binom

    allowed = lags - math.ceil(WHITE_FRACTION * lags)
    return float(binom.cdf(allowed, lags, 0.05))


def markdown(s: dict, label: str) -> str:
    lines = [
        f"**{label}**: {s['runs']} of {s['flown']} flights landed and were averaged "
        f"(window {WINDOW_S[0]:.0f}–{WINDOW_S[1]:.0f} s).",
        "",
        "| statistic | time average | 95 % bounds of a per-tick ensemble average | ticks inside |",
        "|---|---|---|---|",
        f"| NEES (11 states) | {s['nees_mean']:.2f} | {s['nees_bounds'][0]:.2f}–"
        f"{s['nees_bounds'][1]:.2f} | {100 * s['nees_inside']:.0f} % |",
        f"| NIS per measurement | {s['nis_mean']:.3f} | {s['nis_bounds'][0]:.3f}–"
        f"{s['nis_bounds'][1]:.3f} | {100 * s['nis_inside']:.0f} % |",
        "",
        f"Whiteness (users' guide Appendix A, lags 1–{MAX_LAGS}): a run passes when ≥ 95 % of "
        f"its SACF lie inside ±1.96/√N, which a white sequence does with probability "
        f"{100 * white_pass_probability():.0f} %. The pooled test averages the runs' SACF "
        "(band ±1.96/√ΣN).",
        "",
        "| measurement | runs with data | runs white | pooled SACF inside the band "
        "| pooled worst lag / band |",
        "|---|---|---|---|---|",
    ]
    for name, m in s["measurements"].items():
        if m["runs"] == 0:
            lines.append(f"| {name} | 0 | – | – | – |")
            continue
        lines.append(
            f"| {name} | {m['runs']} | {100 * m['white']:.0f} % "
            f"| {100 * m['pooled_inside']:.0f} % | {m['pooled_worst']:.2f} |"
        )
    if s["biases"]:
        lines += ["", "| bias state | runs | estimate within 2σ at touchdown |", "|---|---|---|"]
        for name, b in s["biases"].items():
            lines.append(f"| {name} | {b['runs']} | {100 * b['within_2sd']:.0f} % |")
    return "\n".join(lines)


def _seeds(text: str) -> range:
    lo, _, hi = text.partition(":")
    return range(int(lo), int(hi))


def base_config(overrides: list[str]) -> FindsConfig:
    return compose(
        [
            "+experiment=users_guide_sample",
            "failures=none",
            "program.navigator=true",
            "program.guidance_source=estimate",
            "program.history_every=1",
            "navigator=matched",
            *overrides,
        ]
    )


def run(cfg: FindsConfig, seeds: range, jobs: int = 1) -> list[RunConsistency]:
    """Fly every seed (compiled once here before any worker starts)."""
    fly(replace(cfg, program=replace(cfg.program, stop_time_s=1.0)))
    if jobs <= 1:
        return [measure_run(cfg, s) for s in seeds]
    from joblib import Parallel, delayed

    return Parallel(n_jobs=jobs)(delayed(measure_run)(cfg, s) for s in seeds)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pipelines.consistency", description=__doc__)
    parser.add_argument("--seeds", type=_seeds, default=range(1, 51), help="lo:hi")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args(argv)
    cfg = base_config(args.overrides)
    runs = run(cfg, args.seeds, args.jobs)
    label = " ".join(args.overrides) or "navigator=matched"
    print(markdown(summarise(runs), label))
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
