"""Failure detection, isolation and healing for replicated output sensors (numba kernels).

For every output sensor type (MLS azimuth, elevation, range, IAS, attitude φ θ ψ, radar
altimeter) with at least two healthy replicas, each replica j gets a parity residual
against the mean of the other healthy replicas,

.. math::

    p_j = z_j - \\frac{1}{n-1} \\sum_{i \\ne j} z_i, \\qquad
    \\operatorname{var} p_j = \\sigma^2 \\frac{n}{n-1},

less its normal offset o_j (the replicas' normal operating biases differ): the mean of the
first ``WARM_UP_S`` (no decision before), then a running mean of p_j delayed by the
estimation window so that a new failure does not leak into it. The
MLS noise is first-order Gauss-Markov (a = exp(−dt/τ)); the parity is whitened,
w_k = (p_k − o) − a (p_{k−1} − o), white with variance q = (1 − a²) var p. A bias jump ν
at tick θ has the whitened signature g_θ = 1, g_k = 1 − a after it. The generalized
likelihood ratio (Willsky & Jones) maximised over ν and over every onset θ in the
estimation window (KMXEWH × WINDOW),

.. math::

    \\hat\\nu(\\theta) = \\frac{\\sum g_k w_k}{\\sum g_k^2}, \\qquad
    \\lambda(\\theta) = \\frac{(\\sum g_k w_k)^2}{q \\sum g_k^2},

is χ²(1) under no failure. The Bayesian decision with the prior P = PRIORI of the type
declares a failure when the posterior odds of the best hypothesis beat "no failure":
λ/2 > ln((1 − P)/P).

Isolation. With three or more replicas the replica with the largest λ is the failed one
(its parity moves by ν, the others' by ν/(n−1)). With two, p₁ = −p₂: the parity detects
but cannot say which. The filter's averaged innovation of the type then decides: it moves
by +ν/2 (less what the filter has absorbed) when replica 1 failed with p₁'s jump +ν and by
−ν/2 when replica 2 failed. Its step since θ, μ̂ = Σ(r/s)/Σ(1/s) with σ_μ = (Σ 1/s)^−½,
isolates when |μ̂|/σ_μ exceeds ``ISOLATION_Z``; until then the detection waits.

Healing. A failed replica keeps its parity against the healthy ones. At the end of each
healing window (KMXHLR × WINDOW) the window's mean level ν̂ is tested between "normal
bias ≤ BTHRSH" and "failure ≥ FTHRSH": the replica is readmitted when
|ν̂| < (BTHRSH + FTHRSH)/2.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

ISOLATION_Z = 3.0
OFFSET_TIME_S = 30.0  # time constant of the parity offsets' running mean
WARM_UP_S = 2.0  # the offsets' first estimate, before any decision

# per-channel float state columns
(
    D_OFFSET,  # normal parity offset o
    D_OFFSET_N,  # samples in the offset so far
    D_PREV,  # previous parity − offset (for whitening)
    D_HAS_PREV,  # 1 when D_PREV holds a sample
    D_LAMBDA,  # the last max λ
    D_NU,  # its ν̂
    D_NU_SD,  # its σ of ν̂
    D_THETA,  # its onset (ring index age, ticks back)
    D_HEAL_SUM,  # healing window: Σ (p − o)
    D_HEAL_N,  # samples in the healing window
    D_HEAL_T0,  # start of the healing window (s)
) = range(11)
N_DSTATE = 11

# per-channel integer layout of the rings: w (whitened parity), p (raw parity − offset)
# type-level rings of the averaged innovation: r/s and 1/s


@njit(cache=True)
def _ring_push(ring: np.ndarray, count: np.ndarray, head: np.ndarray, c: int, value: float):
    L = ring.shape[1]
    head[c] = (head[c] + 1) % L
    ring[c, head[c]] = value
    if count[c] < L:
        count[c] += 1


@njit(cache=True)
def _glr_scan(ring: np.ndarray, count: int, head: int, n_window: int, a: float, q: float):
    """max over onsets θ within the last ``n_window`` samples of λ(θ): (λ, ν̂, σ_ν, age)."""
    L = ring.shape[0]
    best_l = 0.0
    best_nu = 0.0
    best_sd = math.inf
    best_age = -1
    s = 0.0  # Σ w_k after θ (``age`` of them)
    g = 1.0 - a
    n = min(count, n_window)
    for age in range(n):
        w = ring[(head - age) % L]
        num = w + g * s
        den = 1.0 + g * g * age
        lam = num * num / (q * den)
        if lam > best_l:
            best_l = lam
            best_nu = num / den
            best_sd = math.sqrt(q / den)
            best_age = age
        s += w
    return best_l, best_nu, best_sd, best_age


@njit(cache=True)
def detect_tick(
    t: float,
    meas: np.ndarray,
    valid: np.ndarray,
    healthy: np.ndarray,
    ch_type: np.ndarray,
    ch_rep: np.ndarray,
    sigma2: np.ndarray,
    gm_a: np.ndarray,
    residual: np.ndarray,
    residual_var: np.ndarray,
    det_prm: np.ndarray,
    dstate: np.ndarray,
    wring: np.ndarray,
    wcount: np.ndarray,
    whead: np.ndarray,
    pring: np.ndarray,
    iring: np.ndarray,
    icount: np.ndarray,
    ihead: np.ndarray,
    dt: float,
    out: np.ndarray,
) -> int:
    """One tick of the output detectors after the filter's update.

    ``sigma2[m]`` is one replica's noise variance of output m (0..7, Table 1 order 7..14),
    ``gm_a[m]`` its Gauss-Markov factor (0: white), ``residual``/``residual_var`` the
    filter's sequential innovations. ``det_prm`` rows per output type: (window ticks,
    threshold λ, BTHRSH, FTHRSH, healing ticks) in SI. ``out`` receives at most one
    action: (kind, channel, ν̂, σ_ν) with kind 1 = isolated, 2 = healed; returns the
    number of actions (0 or 1) — one change per tick keeps the bookkeeping simple.
    """
    n_ch = meas.shape[0]
    n_out = 0
    for m in range(8):
        t_m = m + 7
        # the healthy, valid replicas of this type
        n = 0
        total = 0.0
        for c in range(n_ch):
            if ch_type[c] == t_m and valid[c] and healthy[c]:
                n += 1
                total += meas[c]
        a = gm_a[m]
        n_win = int(det_prm[m, 0])
        thr = det_prm[m, 1]
        # the averaged innovation ring of the type (for dual isolation)
        Li = iring.shape[1]
        if math.isfinite(residual[m]) and residual_var[m] > 0.0:
            ihead[m] = (ihead[m] + 1) % Li
            iring[m, ihead[m], 0] = residual[m] / residual_var[m]
            iring[m, ihead[m], 1] = 1.0 / residual_var[m]
            if icount[m] < Li:
                icount[m] += 1
        best_c = -1
        best_l = 0.0
        best_nu = 0.0
        best_sd = 0.0
        best_age = 0
        for c in range(n_ch):
            if ch_type[c] != t_m or not valid[c]:
                continue
            if healthy[c]:
                if n < 2:
                    continue
                others = (total - meas[c]) / (n - 1)
                var_p = sigma2[m] * n / (n - 1)
            else:
                if n < 1:
                    continue
                others = total / n
                var_p = sigma2[m] * (n + 1) / n
            p = meas[c] - others
            if t_m == 7 or t_m == 8 or 11 <= t_m <= 13:  # angles: wrap the parity
                p = (p + math.pi) % (2.0 * math.pi) - math.pi
            st = dstate[c]
            warm = WARM_UP_S / dt
            if st[D_OFFSET_N] < warm:
                # warm-up: the offset is the running mean of every sample so far, and no
                # decision is taken on this replica yet
                st[D_OFFSET] += (p - st[D_OFFSET]) / (st[D_OFFSET_N] + 1.0)
                st[D_OFFSET_N] += 1.0
                continue
            # then it follows the parity delayed by the estimation window
            L = pring.shape[1]
            if wcount[c] >= n_win and healthy[c]:
                old = pring[c, (whead[c] - n_win + 1) % L] + st[D_OFFSET]
                k = min(st[D_OFFSET_N], OFFSET_TIME_S / dt)
                st[D_OFFSET] += (old - st[D_OFFSET]) / (k + 1.0)
                st[D_OFFSET_N] += 1.0
            e = p - st[D_OFFSET]
            if not healthy[c]:
                # healing: the failed replica's mean level over the healing window
                if st[D_HEAL_N] == 0.0:
                    st[D_HEAL_T0] = t
                st[D_HEAL_SUM] += e
                st[D_HEAL_N] += 1.0
                if st[D_HEAL_N] >= det_prm[m, 4]:
                    level = st[D_HEAL_SUM] / st[D_HEAL_N]
                    st[D_HEAL_SUM] = 0.0
                    st[D_HEAL_N] = 0.0
                    if abs(level) < 0.5 * (det_prm[m, 2] + det_prm[m, 3]) and n_out == 0:
                        out[0] = 2.0
                        out[1] = c
                        out[2] = level
                        out[3] = math.sqrt(var_p / det_prm[m, 4])
                        n_out = 1
                continue
            w = e - a * st[D_PREV] if st[D_HAS_PREV] > 0.5 else e
            st[D_PREV] = e
            st[D_HAS_PREV] = 1.0
            q = (1.0 - a * a) * var_p if st[D_HAS_PREV] > 0.5 else var_p
            _ring_push(wring, wcount, whead, c, w)
            pring[c, whead[c]] = e
            lam, nu, sd, age = _glr_scan(wring[c], wcount[c], whead[c], n_win, a, q)
            st[D_LAMBDA] = lam
            st[D_NU] = nu
            st[D_NU_SD] = sd
            st[D_THETA] = age
            if lam > best_l:
                best_l = lam
                best_c = c
                best_nu = nu
                best_sd = sd
                best_age = age
        if best_c < 0 or best_l <= thr or n_out > 0:
            continue
        failed = best_c
        if n == 2:
            # p₁ = −p₂: the averaged innovation's step since θ says which replica moved
            sr = 0.0
            si = 0.0
            for age in range(min(best_age + 1, icount[m])):
                k = (ihead[m] - age) % Li
                sr += iring[m, k, 0]
                si += iring[m, k, 1]
            if si <= 0.0:
                continue
            mu = sr / si
            if abs(mu) * math.sqrt(si) < ISOLATION_Z:
                continue  # detected, not yet isolated: wait
            # the channel whose parity jump has the sign of the innovation's step
            if (mu > 0.0) != (best_nu > 0.0):
                for c in range(n_ch):
                    if ch_type[c] == t_m and valid[c] and healthy[c] and c != best_c:
                        failed = c
                best_nu = -best_nu
        out[0] = 1.0
        out[1] = failed
        out[2] = best_nu
        out[3] = best_sd
        n_out = 1
    return n_out
