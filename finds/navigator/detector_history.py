"""History groups 7 and 8 from the detectors' per-tick statistics (Table 6).

The kernel records, at every history tick, each watched hypothesis' generalized likelihood
ratio λ (maximised over its onsets), failure level ν̂ and its σ; this module turns them into
the users' guide's L-q, F-q, I-q, L-NF and HYP-I, and passes the MLS replicas' own and
whitened residuals (RF-m, RN-m) through.

Posteriors. Hypothesis q (a replica's failure, prior P_q = PRIORI of its type, or the
simultaneous failure of an MLS type, PRIORJ) has the likelihood ratio e^{λ_q/2} against
"no failure", whose prior is P_NF = 1 − Σ P_q over the watched hypotheses:

.. math::

    L_q = \\frac{P_q e^{\\lambda_q/2}}{P_{NF} + \\sum_j P_j e^{\\lambda_j/2}}, \\qquad
    L_{NF} = \\frac{P_{NF}}{P_{NF} + \\sum_j P_j e^{\\lambda_j/2}},

computed in logarithms (λ reaches thousands). In a dual output set the parity cannot
tell the replicas apart (p₁ = −p₂, equal λ); the isolation evidence, the averaged
innovation's step (independent of the parity), splits their joint probability: replica c
gets the weight w_c = e^{ζ_c/2}/(e^{ζ_1/2} + e^{ζ_2/2}) of 2 P e^{λ/2}, ζ_c being its
one-sided z² (``ISOLATION_Z`` tests the same z). The pair's sum, and so L-NF, is the
parity's. The detectors declare q when
P_q e^{λ_q/2} > 1 − P_q; that is L_q > L_NF up to the factor (1 − P_q)/P_NF, within
Σ P_q (about 1e-7 with Fig. 8's priors) of one. A hypothesis not watched this tick (its
replica isolated, the detectors not yet on or stopped at touchdown) is left out; when none
is watched every channel is NaN.
"""

from __future__ import annotations

import math

import numpy as np

from finds.channels import (
    DETECTOR_SUMMARY_CHANNELS,
    MLS_SENSORS,
    Channel,
    detector_channels,
    residual_channels,
)
from finds.config import FindsConfig
from finds.sensors.catalog import BY_NAME


def detector_record(
    cfg: FindsConfig, channels, det_hist: np.ndarray
) -> tuple[tuple[Channel, ...], np.ndarray]:
    """(channels, data (samples, channels)) of groups 7 and 8 from the kernel's
    ``det_hist`` (``finds.engine``: per channel c columns 4c..4c+3 = λ, ν̂, σ in SI and the
    isolation λ, then the three MLS types' simultaneous hypotheses, then RF and RN per
    channel)."""
    nav = cfg.navigator
    n_ch = len(channels)
    n = det_hist.shape[0]
    # (channel row in det_hist, sensor type, replica (0: every replica), prior)
    hyps: list[tuple[int, str, int, float]] = []
    for c, ch in enumerate(channels):
        hyps.append((c, ch.sensor.name, ch.replica, nav.failure_prior[ch.sensor.index - 1]))
    for k, name in enumerate(MLS_SENSORS):
        hyps.append((n_ch + k, name, 0, nav.dual_failure_prior[k]))
    lam = np.stack([det_hist[:, 4 * row] for row, *_ in hyps], axis=1) if hyps else None
    watched = [i for i in range(len(hyps)) if np.isfinite(lam[:, i]).any()] if hyps else []
    out_channels: list[Channel] = []
    columns: list[np.ndarray] = []
    if watched:
        lam_w = lam[:, watched]
        prior = np.array([hyps[i][3] for i in watched])
        p_nf = 1.0 - prior.sum()
        log_w = np.where(np.isfinite(lam_w), np.log(prior) + 0.5 * lam_w, -np.inf)
        log_w += _isolation_split(det_hist, [hyps[i] for i in watched])
        log_all = np.concatenate([np.full((n, 1), math.log(p_nf)), log_w], axis=1)
        top = log_all.max(axis=1, keepdims=True)
        log_z = top + np.log(np.exp(log_all - top).sum(axis=1, keepdims=True))
        post = np.exp(log_all - log_z)
        any_watched = np.isfinite(lam_w).any(axis=1)
        post[~any_watched] = np.nan
        codes = np.array([0.0] + [10.0 * BY_NAME[hyps[i][1]].index + hyps[i][2] for i in watched])
        best = np.where(
            any_watched, codes[np.argmax(np.nan_to_num(post, nan=-1.0), axis=1)], np.nan
        )
        for j, i in enumerate(watched):
            row, name, replica, _ = hyps[i]
            to_unit = 1.0 / BY_NAME[name].si
            ok = np.isfinite(lam_w[:, j])
            level = np.where(ok, det_hist[:, 4 * row + 1] * to_unit, np.nan)
            sd = det_hist[:, 4 * row + 2] * to_unit
            with np.errstate(divide="ignore"):
                info = np.where(ok & (sd > 0.0), 1.0 / (sd * sd), np.nan)
            out_channels += detector_channels(name, replica)
            columns += [np.where(ok, post[:, 1 + j], np.nan), level, info]
        out_channels += DETECTOR_SUMMARY_CHANNELS
        columns += [post[:, 0], best]
    base = 4 * (n_ch + 3)
    for c, ch in enumerate(channels):
        if ch.sensor.name not in MLS_SENSORS:
            continue
        rf = det_hist[:, base + c]
        if not np.isfinite(rf).any():
            continue
        to_unit = 1.0 / ch.sensor.si
        out_channels += residual_channels(ch.sensor.name, ch.replica)
        columns += [rf * to_unit, det_hist[:, base + n_ch + c] * to_unit]
    data = np.stack(columns, axis=1) if columns else np.zeros((n, 0))
    return tuple(out_channels), data


def _isolation_split(det_hist: np.ndarray, hyps) -> np.ndarray:
    """ln(2 w_c) per tick and hypothesis: a dual output replica's share of its pair's
    probability from the isolation evidence ζ (0 where there is none)."""
    out = np.zeros((det_hist.shape[0], len(hyps)))
    by_type: dict[str, list[int]] = {}
    for j, (_, name, replica, _) in enumerate(hyps):
        if replica > 0:
            by_type.setdefault(name, []).append(j)
    for cols in by_type.values():
        if len(cols) < 2:
            continue
        zeta = np.stack([det_hist[:, 4 * hyps[j][0] + 3] for j in cols], axis=1)
        pair = np.isfinite(zeta).sum(axis=1) == 2
        if not pair.any():
            continue
        z = np.where(pair[:, None], 0.5 * zeta, 0.0)
        top = z.max(axis=1, keepdims=True)
        log_share = z - top - np.log(np.exp(z - top).sum(axis=1, keepdims=True))
        for k, j in enumerate(cols):
            out[:, j] = np.where(pair, math.log(2.0) + log_share[:, k], 0.0)
    return out
