"""Failure detection, isolation and healing for replicated output sensors (numba kernels).

For every output sensor type (MLS azimuth, elevation, range, IAS, attitude φ θ ψ, radar
altimeter) with at least two healthy replicas, each replica j gets a parity residual
against the mean of the other healthy replicas,

.. math::

    p_j = z_j - \\frac{1}{n-1} \\sum_{i \\ne j} z_i, \\qquad
    \\operatorname{var} p_j = \\sigma^2 \\frac{n}{n-1},

less its normal offset o_j (the replicas' normal operating biases differ): the mean of the
first ``WARM_UP_S`` (no decision before), then the mean of every p_j since, delayed by
the estimation window so that a new failure does not leak into it (the output replicas'
relative biases are constant: a running mean would absorb a slow ramp). The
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
but cannot say which. The filter's innovations then decide: if replica 1 failed its
average carried e₁/2 (half the parity less its offset, whatever the failure's shape), if
replica 2 failed −e₁/2. The filter's response to that drive (``signature_step``) gives the
innovations' signature g under "replica 1"; z = Σ g r/s / (Σ g²/s)^½ since θ is the
normalised log-likelihood ratio of the two, and isolates when |z| exceeds
``ISOLATION_Z`` (until then the detection waits, and so do the signature decisions of
phase 2, whose innovations carry the pending failure). The estimate is then corrected by
∓ the signature: the failed replica's half of the average, through the filter. A gross
jump is isolated before it reaches the estimate by the filter's prediction: the replica
whose deviation alone is a detection while the other's is nominal (``_gross_output``;
a radar-altimeter hardover, above HRADAR, never reaches the filter's innovations).

A single output replica has two hypotheses through the filter: a bias step (onsets at the
window boundaries and at the current tick) and a ramp of unit slope (onsets at the
boundaries, over every onset slot: a slow ramp's evidence grows as the cube of its age).
The filter follows a ramp, with velocity or wind states, so a step fitted to it carries
little evidence; the larger λ of the two decides. A ramp's reported level is its value at
the declaration since its fitted onset; the estimate is corrected by slope × signature.

An input's signature declaration for the active replica is denied when its parity with
the standbys is nominal while the level is large (``_parity_denies``): the innovations
then carry another sensor's failure, a slow output ramp the filter follows for one.

Healing. A failed replica keeps its parity against the healthy ones. At the end of each
healing window (KMXHLR × WINDOW) the window's mean level ν̂ is tested between "normal
bias ≤ BTHRSH" and "failure ≥ FTHRSH": the replica is readmitted when
|ν̂| < (BTHRSH + FTHRSH)/2 and the window's parity variance is below
``HEAL_VARIANCE_RATIO`` times the normal one (an increased-noise failure keeps its mean).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from finds.navigator.kernels import ANGLE, wrap

ISOLATION_Z = 3.0
WATCH_LAMBDA = 9.0  # a dual output's parity-driven signature runs while its λ is above this
N_STEP_HYP = 14  # signature rows 0..13: a unit step of input h / output h − 6
# rows N_STEP_HYP + i: output i's average driven by a dual set's measured parity, e₁/2
N_RAMP_HYP = N_STEP_HYP + 8  # rows N_RAMP_HYP + i: a unit-slope ramp of single output i
# rows N_INPUT_DRIVEN + h: input h's active replica less its standbys' mean, through the
# filter (the correction when the active replica is replaced)
N_INPUT_DRIVEN = N_RAMP_HYP + 8
N_HYP = N_INPUT_DRIVEN + 6
# the single outputs with a ramp hypothesis: MLS azimuth, elevation, range and the radar
# altimeter, which the filter's position, velocity and wind states follow. The airspeed's
# and attitudes' ramps are found by the step; with Fig. 7's filter, whose attitude and
# airspeed innovations are not white, a ramp hypothesis on them raised false alarms.
RAMP_OUTPUT = (True, True, True, False, False, False, False, True)
WARM_UP_S = 2.0  # the offsets' first estimate, before any decision
HEAL_VARIANCE_RATIO = 4.0  # a healed replica's parity variance is below this × normal
# a healed replica moves: the mean square of its tick-to-tick change is at least this × a
# healthy one's noise part, 2σ²(1 − a) (a null or a hardover is frozen, and may read like
# a healthy replica while the true value is near zero or near the stop)
FROZEN_RATIO = 0.1
MOVE_S = 0.25  # running-mean time of an input replica's movement (frozen: a null, hardover)
FROZEN_TICKS = 2  # or an input replica whose reading repeats exactly this many ticks in a row
# a dual input replica moving this many times more than the other (and than its normal
# noise) is the failed one: its noise increased (a jump moves it too, for MOVE_S)
NOISY_RATIO = 4.0
GROSS_OFFSET_S = 2.0  # running-mean time of the input parity offsets (gross failures)
GROSS_NOMINAL = 9.0  # an input parity with λ₁ below this (3σ) is nominal
DENY_SIGMAS = 3.0  # an input's parity within this many σ of nominal denies a large level
PARITY_S = 0.5  # running-mean time of an input replica's parity, for that denial
LIMITED_SCORE = 1.0e6  # a single output at its stop limit for a WINDOW: a certain failure
TURN_ON_SLOT = -2.0  # a decision's slot for a failure found by the turn-on test
# the turn-on test declares a replica only when the replicas disagree beyond this λ of
# their normal relative bias (3σ): a common deviation from the prediction is its error
TURN_ON_NOMINAL = 9.0

# per-channel float state columns
(
    D_OFFSET,  # normal parity offset o
    D_OFFSET_N,  # samples in the offset so far
    D_PREV,  # previous parity − offset (for whitening)
    D_HAS_PREV,  # 1 when D_PREV holds a sample
    D_HEAL_SUM,  # healing window: Σ (p − o)
    D_HEAL_N,  # samples in the healing window
    D_HEAL_SQ,  # healing window: Σ (p − o)²
    D_SLOW,  # an input's parity: the mean of every sample while healthy (its healing offset)
    D_SLOW_N,  # samples in it
    D_RAW_PREV,  # healing: the failed replica's previous sample
    D_HEAL_DD,  # healing window: Σ (z − z₋₁)², the replica's own movement
    D_MOVE,  # an input replica's movement: running mean of (z − z₋₁)² over MOVE_S
    D_LIMITED,  # a single output replica: ticks in a row at its stop limit
    D_SINCE,  # an output replica: ticks since its type's last reconfiguration
    D_PAR,  # an input replica: running mean of its parity over PARITY_S
    D_DEV,  # an output replica in its warm-up: its mean deviation from the filter's prediction
    D_SAME,  # an input replica: ticks in a row its reading has not changed at all
    D_SLOPE,  # an input replica: its nominal samples' change per tick, over MOVE_S
    D_PREV_AGE,  # an input replica: ticks since D_PREV
) = range(19)
N_DSTATE = 19

# per-channel integer layout of the rings: w (whitened parity), p (raw parity − offset)
# type-level rings of the averaged innovation: r/s and 1/s


@njit(cache=True)
def _decide(out: np.ndarray, kind: float, c: int, nu: float, sd: float, slot: float) -> None:
    """Write a decision: (kind, channel, ν̂, σ_ν, signature slot or −1); ``out[6]`` the
    signature's row (−1: the type's step), ``out[7]`` its amplitude (a ramp's slope)."""
    out[0] = kind
    out[1] = c
    out[2] = nu
    out[3] = sd
    out[4] = slot
    out[6] = -1.0
    out[7] = nu


@njit(cache=True)
def _record(stat: np.ndarray, row: int, lam: float, nu: float, sd: float) -> None:
    """A hypothesis' statistics this tick (history group 7): (λ, ν̂, σ_ν), the larger λ
    when two tests watch it (an input's gross and signature tests)."""
    if math.isnan(stat[row, 0]) or lam >= stat[row, 0]:
        stat[row, 0] = lam
        stat[row, 1] = nu
        stat[row, 2] = sd


@njit(cache=True)
def _innovation_step(iring, count: int, head: int, m: int, age_max: int):
    """(Σ r/s, Σ 1/s) of output type m's averaged innovations over the last
    ``age_max`` + 1 ticks: the step μ̂ = Σ(r/s)/Σ(1/s), σ_μ = (Σ 1/s)^−½."""
    L = iring.shape[1]
    sr = 0.0
    si = 0.0
    for age in range(min(age_max + 1, count)):
        k = (head - age) % L
        sr += iring[m, k, 0]
        si += iring[m, k, 1]
    return sr, si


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
def signature_restart(slot: int, use, sig_dx, sig_db, sig_acc, sig_age) -> None:
    """Start the signature of onset slot ``slot`` afresh (a window boundary) for every
    hypothesis in use, steps and ramps; the others stay inactive."""
    for h in range(N_HYP):
        if N_STEP_HYP <= h < N_RAMP_HYP or h >= N_INPUT_DRIVEN:
            continue  # the parity-driven rows have their own start
        if not use[h]:
            for sl in range(sig_age.shape[1]):
                sig_age[h, sl] = -1
            continue
        for i in range(sig_dx.shape[2]):
            sig_dx[h, slot, i] = 0.0
        for j in range(sig_db.shape[2]):
            sig_db[h, slot, j] = 0.0
        sig_acc[h, slot, 0] = 0.0
        sig_acc[h, slot, 1] = 0.0
        sig_age[h, slot] = 0


@njit(cache=True)
def signature_step(
    Phi, Bd, G, H, gain_x, gain_b, bias_of_meas, residual, residual_var, n_used, dt,
    sig_dx, sig_db, sig_acc, sig_age, tmp, drive,
) -> None:  # fmt: skip
    """Propagate every active failure signature through this tick's filter step.

    Hypothesis h < 6: a unit bias on the active input h; 6 ≤ h < 14: a unit shift of output
    h − 6's average (a single replica's failure, or all replicas' at once); h = 14 + i: the
    shift of dual output i's average by ``drive[0, i]`` = e₁/2, half the first replica's
    measured parity (slot 0 only: its failure's effect whatever its shape); h = 22 + i: a
    ramp of unit slope (per second) on single output i, (k + 1)·dt on the k-th tick after
    its onset. Δx̂, Δb̂ are
    the estimate's response: Δx̂ ← Φ Δx̂ + B_d Δb̂ (+ G_h dt for an input), then for each
    scalar update i the innovation's signature g = D − H_i Δx̂ − Δb̂_own and
    Δx̂ += K_x g, Δb̂ += K_b g. The accumulators are Σ g r/s and Σ g²/s; the parity-driven
    rows hold this tick's in slot 0 and their sums since the start in slot 1.
    """
    for h in range(sig_dx.shape[0]):
        driven = N_STEP_HYP <= h < N_RAMP_HYP
        ramp = N_RAMP_HYP <= h < N_INPUT_DRIVEN
        in_driven = h >= N_INPUT_DRIVEN
        own = h - N_STEP_HYP if driven else (h - N_RAMP_HYP if ramp else h - 6)
        if in_driven:
            own = h - N_INPUT_DRIVEN
        for sl in range(sig_dx.shape[1]):
            if sig_age[h, sl] < 0 or ((driven or in_driven) and sl > 0):
                continue
            if in_driven:
                # the filter's response to the input's measured parity: no test (its
                # accumulators are scratch), only the effect to remove when the standby
                # takes over
                _signature_tick(
                    Phi, Bd, G, own, drive[3, own] * dt, H, gain_x, gain_b, bias_of_meas,
                    residual, residual_var, -1, 0.0, sig_dx[h, 0], sig_db[h, 0], tmp,
                    sig_acc[h, 0],
                )  # fmt: skip
                sig_age[h, 0] += 1
                continue
            if driven:
                sig_acc[h, 0, 0] = 0.0
                sig_acc[h, 0, 1] = 0.0
            d_own = drive[0, own] if driven else 1.0
            if ramp:
                d_own = (sig_age[h, sl] + 1) * dt
            _signature_tick(
                Phi, Bd, G, h if h < 6 else -1, dt, H, gain_x, gain_b, bias_of_meas, residual,
                residual_var, own if h >= 6 else -1, d_own, sig_dx[h, sl], sig_db[h, sl], tmp,
                sig_acc[h, sl],
            )  # fmt: skip
            sig_age[h, sl] += 1
            if driven:
                # slot 1 of the accumulators: the sums since the signature started
                sig_acc[h, 1, 0] += sig_acc[h, 0, 0]
                sig_acc[h, 1, 1] += sig_acc[h, 0, 1]


@njit(cache=True, inline="always")
def _signature_tick(
    Phi, Bd, G, h_in, u, H, gain_x, gain_b, bias_of_meas, residual, residual_var, own, d_own,
    dx, db, tmp, acc,
) -> None:  # fmt: skip
    """One tick of a failure signature through the filter: Δx̂ ← Φ Δx̂ + B_d Δb̂ + G_h u
    (input h_in driven by u; none when h_in < 0), then for each scalar update i
    g = D_i − H_i Δx̂ − Δb̂_own with D_i = ``d_own`` for output ``own`` (0 otherwise),
    Δx̂ += K_x g, Δb̂ += K_b g, and ``acc`` += (g r/s, g²/s)."""
    nf = Phi.shape[0]
    nb = Bd.shape[1]
    for i in range(nf):
        acc_i = G[i, h_in] * u if h_in >= 0 else 0.0
        for k in range(nf):
            acc_i += Phi[i, k] * dx[k]
        for j in range(nb):
            acc_i += Bd[i, j] * db[j]
        tmp[i] = acc_i
    for i in range(nf):
        dx[i] = tmp[i]
    for i in range(8):
        if not math.isfinite(residual[i]) or residual_var[i] <= 0.0:
            continue
        g = d_own if i == own else 0.0
        for k in range(nf):
            g -= H[i, k] * dx[k]
        jb = bias_of_meas[i]
        if jb >= 0:
            g -= db[jb]
        for k in range(nf):
            dx[k] += gain_x[i, k] * g
        for j in range(nb):
            db[j] += gain_b[i, j] * g
        acc[0] += g * residual[i] / residual_var[i]
        acc[1] += g * g / residual_var[i]


@njit(cache=True)
def _best_signature(h: int, max_age: int, sig_acc, sig_age):
    """(λ, ν̂, σ_ν, slot) of hypothesis h over its onsets no older than ``max_age``."""
    best_l, best_nu, best_sd, best_sl = 0.0, 0.0, math.inf, -1
    for sl in range(sig_acc.shape[1]):
        age = sig_age[h, sl]
        if age <= 0 or age > max_age:
            continue
        gg = sig_acc[h, sl, 1]
        if gg <= 0.0:
            continue
        gr = sig_acc[h, sl, 0]
        lam = gr * gr / gg
        if lam > best_l:
            best_l, best_nu, best_sd, best_sl = lam, gr / gg, 1.0 / math.sqrt(gg), sl
    return best_l, best_nu, best_sd, best_sl


@njit(cache=True)
def _gross_input(
    t_m, n, total, meas, valid, healthy, ch_type, sigma2, noise2, thr, dstate, dt, stat
):  # fmt: skip
    """Single-sample parity test of an input type's replicas for gross failures (hardover,
    null, large jumps), before they corrupt the filter. The parity's offset (the replicas'
    relative bias, misalignment times the body rates, scale factors) is tracked by a
    running mean of ``GROSS_OFFSET_S``; the test is λ₁ = (p − o)²/var p against the Bayes
    threshold. Isolation: with three or more replicas the largest λ₁; with two (p₁ = −p₂)
    the replica whose sample jumped most from the extrapolation of its samples with a
    nominal parity, λ₁ ≤ ``GROSS_NOMINAL`` (the last one and their running mean change
    per tick), unless exactly one of them is frozen (its movement below
    ``FROZEN_RATIO`` × 2σ² of its white noise ``noise2``, or its reading repeated exactly
    for ``FROZEN_TICKS``: a null or a hardover, which jumps only once and may cross the
    threshold only later, when the true value moves), or exactly one moves more than
    ``NOISY_RATIO`` times the other and its own normal noise (an increased noise, whose
    spike may jump less than the true value moved in a manoeuvre).
    Returns (score λ₁ − thr, channel, ν̂, σ) with score ≤ 0 when there is no decision;
    ``stat`` receives each tested replica's (λ₁, ν̂, σ)."""
    best_s, best_c, best_nu, best_sd, best_jump = 0.0, -1, 0.0, 0.0, -1.0
    var_p = sigma2 * n / (n - 1)
    k = GROSS_OFFSET_S / dt
    n_frozen = 0
    frozen = -1
    c_pair = np.full(2, -1)
    n_pair = 0
    for c in range(meas.shape[0]):
        if ch_type[c] != t_m or not valid[c] or not healthy[c]:
            continue
        if n_pair < 2:
            c_pair[n_pair] = c
            n_pair += 1
        p = meas[c] - (total - meas[c]) / (n - 1)
        st = dstate[c]
        d = meas[c] - st[D_RAW_PREV]
        st[D_RAW_PREV] = meas[c]
        st[D_MOVE] += (d * d - st[D_MOVE]) * min(1.0, dt / MOVE_S)
        # a null or a hardover reads the same value exactly, tick after tick: frozen at
        # once, before the running mean of its movement forgets the jump
        st[D_SAME] = st[D_SAME] + 1.0 if d == 0.0 else 0.0
        still = st[D_MOVE] < FROZEN_RATIO * 2.0 * noise2 or st[D_SAME] >= FROZEN_TICKS
        if st[D_OFFSET_N] >= WARM_UP_S / dt and still:
            n_frozen += 1
            frozen = c
        st[D_SLOW] += (p - st[D_SLOW]) / (st[D_SLOW_N] + 1.0)
        st[D_SLOW_N] += 1.0
        st[D_PAR] += (p - st[D_PAR]) * min(1.0, dt / PARITY_S) if st[D_SLOW_N] > 1.0 else p
        # the jump since the replica's last samples with a nominal parity, from their
        # extrapolation (the true rate or specific force moves in a manoeuvre, smoothly):
        # a failure that crosses the threshold only some ticks after its onset is still a
        # jump
        st[D_PREV_AGE] += 1.0
        jump = 0.0
        if st[D_HAS_PREV] > 0.5:
            jump = abs(meas[c] - st[D_PREV] - st[D_SLOPE] * st[D_PREV_AGE])
        if st[D_OFFSET_N] < WARM_UP_S / dt:
            _nominal_sample(st, meas[c], dt)
            st[D_OFFSET] += (p - st[D_OFFSET]) / (st[D_OFFSET_N] + 1.0)
            st[D_OFFSET_N] += 1.0
            continue
        e = p - st[D_OFFSET]
        lam = e * e / var_p
        if lam <= GROSS_NOMINAL:
            _nominal_sample(st, meas[c], dt)
        _record(stat, c, lam, e, math.sqrt(var_p))
        if lam <= thr:
            st[D_OFFSET] += e / (k + 1.0)
            continue
        if n == 2:
            if jump > best_jump:
                best_jump = jump
                best_s, best_c, best_nu, best_sd = lam - thr, c, e, math.sqrt(var_p)
        elif lam - thr > best_s:
            best_s, best_c, best_nu, best_sd = lam - thr, c, e, math.sqrt(var_p)
    if n == 2 and best_c >= 0 and n_frozen == 1:
        best_c = frozen
    elif n == 2 and best_c >= 0 and n_pair == 2:
        m1, m2 = dstate[c_pair[0], D_MOVE], dstate[c_pair[1], D_MOVE]
        floor = NOISY_RATIO * 2.0 * noise2
        if m1 > NOISY_RATIO * m2 and m1 > floor:
            best_c = c_pair[0]
        elif m2 > NOISY_RATIO * m1 and m2 > floor:
            best_c = c_pair[1]
    if n == 2 and best_c >= 0:
        # the level of the jumped replica: its parity's sign as seen from it
        best_nu = meas[best_c] - (total - meas[best_c]) - dstate[best_c, D_OFFSET]
    return best_s, best_c, best_nu, best_sd


@njit(cache=True)
def _nominal_sample(st, z: float, dt: float) -> None:
    """An input replica's sample with a nominal parity: the last one and the running mean
    of their change per tick (over ``MOVE_S``, on consecutive ticks) extrapolate its next
    samples for the dual isolation's jump."""
    if st[D_HAS_PREV] > 0.5 and st[D_PREV_AGE] == 1.0:
        st[D_SLOPE] += (z - st[D_PREV] - st[D_SLOPE]) * min(1.0, dt / MOVE_S)
    st[D_PREV] = z
    st[D_HAS_PREV] = 1.0
    st[D_PREV_AGE] = 0.0


@njit(cache=True)
def _input_dev(m, u_avg, u_ema, mis_sd, sf_sd) -> float:
    """The part of input type m's parity variance from the replicas' relative misalignment
    and scale factor times the inputs' departure from their running means."""
    base = 0 if m < 3 else 3
    dev = 0.0
    for k in range(3):
        d = u_avg[base + k] - u_ema[base + k]
        dev += d * d * (sf_sd[m] ** 2 if base + k == m else mis_sd[m] ** 2)
    return dev


@njit(cache=True)
def _parity_denies(c, nu, var_white, var_dev, dt, dstate) -> bool:
    """An input signature's level ν̂ for the active replica c, against that replica's parity
    e with its standbys: its running mean over ``PARITY_S`` less its mean while healthy
    (``D_SLOW``). A failure in c moves the parity. The parity denies the failure when it
    is nominal, |e| ≤ ``DENY_SIGMAS`` σ_e (``var_white`` one sample's noise, averaged;
    ``var_dev`` the misalignment's part, not averaged), while ν̂ is at least twice that:
    the innovations then carry something else's failure (an output's, a slow ramp the
    filter follows), and the replicas agree that it is not this input's. The parity is
    not asked to match ν̂: a step fitted to a ramp's effect overshoots its current value
    (by 2× at an accelerometer ramp's declaration). A level within twice the margin is the
    signature test's to decide; a step younger than ``PARITY_S`` shows in e by less than
    its level, but a step that large is the gross test's, at its onset."""
    st = dstate[c]
    if st[D_SLOW_N] < PARITY_S / dt:
        return False
    e = st[D_PAR] - st[D_SLOW]
    var = var_white * dt / (2.0 * PARITY_S) + var_dev
    margin = DENY_SIGMAS * math.sqrt(var)
    return abs(e) <= margin and abs(nu) >= 2.0 * margin


@njit(cache=True)
def _heal_window(st, e: float, z: float, n_window: float):
    """Accumulate a failed replica's healing window: its parity e less offset and its own
    sample z. At the window's end returns (True, level, spread, movement) and restarts:
    the mean and variance of e, and the mean square of z's tick-to-tick change."""
    if st[D_HEAL_N] > 0.0:
        d = z - st[D_RAW_PREV]
        st[D_HEAL_DD] += d * d
    st[D_RAW_PREV] = z
    st[D_HEAL_SUM] += e
    st[D_HEAL_SQ] += e * e
    st[D_HEAL_N] += 1.0
    if st[D_HEAL_N] < n_window:
        return False, 0.0, 0.0, 0.0
    level = st[D_HEAL_SUM] / st[D_HEAL_N]
    spread = st[D_HEAL_SQ] / st[D_HEAL_N] - level * level
    movement = st[D_HEAL_DD] / max(st[D_HEAL_N] - 1.0, 1.0)
    st[D_HEAL_SUM] = 0.0
    st[D_HEAL_SQ] = 0.0
    st[D_HEAL_N] = 0.0
    st[D_HEAL_DD] = 0.0
    return True, level, spread, movement


@njit(cache=True)
def _heal_input(t_m, n, total, meas, valid, healthy, ch_type, sigma2, noise2, prm, dstate):
    """Healing of an isolated input replica (phase 0): its parity against the mean of the
    healthy replicas, less its mean while it was healthy (the gross test's 2-s offset may
    have absorbed a failure the signature test declared later), averaged over the healing
    window (``prm[4]`` ticks). At the window's end it is readmitted, as a standby, when the
    mean is a normal bias (below (BTHRSH + FTHRSH)/2) and the spread is below
    ``HEAL_VARIANCE_RATIO`` times the parity's variance (which carries the relative
    misalignment and scale factor, ``sigma2``), and the replica is not frozen (its own
    movement at least ``FROZEN_RATIO`` × 2σ² of its white noise ``noise2``: a nulled gyro
    reads like a healthy one in straight flight). Returns (channel or −1, level, σ)."""
    var_p = sigma2 * (n + 1) / n
    for c in range(meas.shape[0]):
        if ch_type[c] != t_m or healthy[c] or not valid[c]:
            continue
        st = dstate[c]
        e = meas[c] - total / n - st[D_SLOW]
        done, level, spread, movement = _heal_window(st, e, meas[c], prm[4])
        if not done:
            continue
        small = abs(level) < 0.5 * (prm[2] + prm[3])
        moving = movement >= FROZEN_RATIO * 2.0 * noise2
        if small and spread < HEAL_VARIANCE_RATIO * var_p and moving:
            return c, level, math.sqrt(var_p / prm[4])
    return -1, 0.0, 0.0


@njit(cache=True)
def detect_tick(
    t: float,
    meas: np.ndarray,
    valid: np.ndarray,
    filter_valid: np.ndarray,
    healthy: np.ndarray,
    ch_type: np.ndarray,
    ch_rep: np.ndarray,
    active_input: np.ndarray,
    sigma2: np.ndarray,
    gm_a: np.ndarray,
    residual: np.ndarray,
    residual_var: np.ndarray,
    y_pre: np.ndarray,
    det_prm: np.ndarray,
    dstate: np.ndarray,
    wring: np.ndarray,
    wcount: np.ndarray,
    whead: np.ndarray,
    pring: np.ndarray,
    iring: np.ndarray,
    icount: np.ndarray,
    ihead: np.ndarray,
    sig_acc: np.ndarray,
    sig_age: np.ndarray,
    window_ticks: int,
    inputs_on: bool,
    phase: int,
    mis_sd: np.ndarray,
    sf_sd: np.ndarray,
    bias2: np.ndarray,
    u_avg: np.ndarray,
    u_ema: np.ndarray,
    dt: float,
    out: np.ndarray,
    stat: np.ndarray,
    Phi: np.ndarray,
    Bd: np.ndarray,
    H: np.ndarray,
    bias_of_meas: np.ndarray,
    sig_dx: np.ndarray,
    sig_db: np.ndarray,
    drive: np.ndarray,
    tmp: np.ndarray,
) -> int:
    """One tick of the detectors.

    ``phase`` 0: before the filter's propagation, the inputs' single-sample parity tests for
    gross failures. 1: before the filter's update, the output parity detectors and healers
    (a replica isolated here leaves this tick's average); ``residual``/``residual_var`` are
    then the predicted innovations of the averaged outputs (z̄ − ŷ) and their variances.
    2: after the update and the signatures' step, the signature detectors of the inputs and
    of single output replicas.

    ``y_pre`` (phase 1) holds each output's prediction with its bias estimate, whether
    the filter uses the output this tick or not (the gross isolation of a dual set).

    Per sensor type (Table 1 index t = 1..14, row t − 1): ``sigma2`` one replica's noise
    variance, ``gm_a`` its Gauss-Markov factor (0: white), ``det_prm`` (window ticks,
    threshold λ, BTHRSH, FTHRSH, healing ticks) in SI. ``out`` receives at most one action:
    (kind, channel, ν̂, σ_ν, signature slot or −1) with kind 1 = isolated, 2 = healed,
    3 = every replica of the channel's MLS type isolated (a simultaneous failure, PRIORJ);
    returns the number of actions (0 or 1): one change per tick. ``stat`` (channels + 3, 4)
    receives every watched hypothesis' (λ, ν̂, σ_ν, isolation λ): a replica's in its
    channel's row, the simultaneous failure of MLS type k (0 azimuth .. 2 range) in row
    channels + k; the isolation λ is a dual output replica's one-sided z² of the isolation
    test (NaN otherwise).

    Dual isolation (phase 1) tests "replica 1 failed" against "replica 2 failed" on the
    filter's innovations along the parity-driven signature (``signature_step`` rows 14 + i,
    ``drive`` row 0 e₁/2, row 1 the first replica's channel): D = Σ g r/s since θ, with
    this tick's term from the propagated signature and the pre-update innovation;
    z = D/(Σ g²/s)^½ > ``ISOLATION_Z`` names the first replica, < −``ISOLATION_Z`` the
    second. ``out[5]`` is then ±1, the sign of the signature to remove from the estimate
    (``sig_dx[14 + i, 1]`` holds it propagated to this tick; slot 0 is its state).
    Without that signature (its first tick) the averaged innovation's step since θ
    decides.
    """
    n_ch = meas.shape[0]
    n_out = 0
    out[4] = -1.0
    out[5] = 0.0
    pre = phase == 1
    gross = phase == 0
    # the decision: the most probable failure hypothesis, if it beats "no failure"
    # (log posterior odds λ/2 − ln((1 − P)/P) > 0); a healing takes precedence
    best_score = 0.0
    healing = False
    # phase 2 takes no decision while a dual output failure waits for its isolation: the
    # innovations the signature tests read carry it
    held = False
    # and no input with standbys is declared while a dual output is only suspect (its
    # parity-driven signature runs, λ > WATCH_LAMBDA): a slow output failure below the
    # threshold moves the filter as an input's would (an attitude ramp as a rate-gyro
    # bias), while the input's own replicas agree
    suspect = False
    if phase == 2:
        for i in range(8):
            if drive[2, i] > 0.0:
                held = True
            if sig_age[N_STEP_HYP + i, 0] >= 0:
                suspect = True
    if gross:
        # the inputs' means over the healthy replicas and their running means
        for m in range(6):
            n = 0
            total = 0.0
            for c in range(n_ch):
                if ch_type[c] == m + 1 and valid[c] and healthy[c]:
                    n += 1
                    total += meas[c]
            if n > 0:
                u_avg[m] = total / n
                if u_ema[6 + m] == 0.0:
                    u_ema[m] = u_avg[m]
                    u_ema[6 + m] = 1.0
                u_ema[m] += (u_avg[m] - u_ema[m]) * dt / GROSS_OFFSET_S
    for m in range(14):
        t_m = m + 1
        # the healthy, valid replicas of this type
        n = 0
        total = 0.0
        for c in range(n_ch):
            if ch_type[c] == t_m and valid[c] and healthy[c]:
                n += 1
                total += meas[c]
        if gross:
            if t_m > 6 or not inputs_on or n < 1:
                continue
            dev = _input_dev(m, u_avg, u_ema, mis_sd, sf_sd)
            c_h, level, sd_h = _heal_input(
                t_m, n, total, meas, valid, healthy, ch_type, sigma2[m] + 2.0 * dev, sigma2[m],
                det_prm[m], dstate,
            )  # fmt: skip
            if c_h >= 0 and not healing:
                healing = True
                _decide(out, 2.0, c_h, level, sd_h, -1.0)
                n_out = 1
            if n >= 2:
                sc, c_f, nu_f, sd_f = _gross_input(
                    t_m, n, total, meas, valid, healthy, ch_type, sigma2[m] + 2.0 * dev,
                    sigma2[m], det_prm[m, 1], dstate, dt, stat,
                )  # fmt: skip
                if sc > best_score and not healing:
                    best_score = sc
                    _decide(out, 1.0, c_f, nu_f, sd_f, -1.0)
                    n_out = 1
            continue
        a = gm_a[m]
        n_win = int(det_prm[m, 0])
        thr = det_prm[m, 1]
        max_age = n_win + window_ticks
        # the averaged innovation ring of an output type (for dual isolation)
        Li = iring.shape[1]
        if pre and math.isfinite(residual[m - 6]) and residual_var[m - 6] > 0.0:
            ihead[m] = (ihead[m] + 1) % Li
            iring[m, ihead[m], 0] = residual[m - 6] / residual_var[m - 6]
            iring[m, ihead[m], 1] = 1.0 / residual_var[m - 6]
            if icount[m] < Li:
                icount[m] += 1
        # a single output replica left by a reconfiguration of its type is tested on onsets
        # a WINDOW or more after it: the estimate's correction leaves an error that the
        # filter absorbs meanwhile, and that reads as a step at the reconfiguration
        since = np.inf
        if t_m > 6:
            for c in range(n_ch):
                if ch_type[c] == t_m and valid[c] and healthy[c]:
                    if pre:
                        dstate[c, D_SINCE] += 1.0
                    since = min(since, dstate[c, D_SINCE])
        settled = since >= window_ticks
        if phase == 2 and ((n == 1 and t_m > 6 and settled) or (t_m <= 6 and inputs_on)):
            # a single replica, or the active input: the filter's innovations, along the
            # failure signature (input parity is not used: the replicas' relative
            # misalignment moves it by SDTM·√2 times the body rates in every manoeuvre)
            age_lim = int(min(max_age, since - window_ticks))
            lam, nu, sd, sl = _best_signature(m, age_lim, sig_acc, sig_age)
            row = m
            slope = nu
            level, level_sd = nu, sd
            if t_m > 6 and RAMP_OUTPUT[m - 6]:
                # a single output's ramp: its slope corrects the estimate, its value at
                # this tick is the level reported
                rr = N_RAMP_HYP + m - 6
                # over every onset slot: a slow ramp's evidence grows as its cube
                ramp_lim = (sig_acc.shape[1] - 1) * window_ticks
                ramp_lim = int(min(ramp_lim, since - window_ticks))
                lam_r, nu_r, sd_r, sl_r = _best_signature(rr, ramp_lim, sig_acc, sig_age)
                if lam_r > lam:
                    span = sig_age[rr, sl_r] * dt
                    lam, sl, row, slope = lam_r, sl_r, rr, nu_r
                    level, level_sd = nu_r * span, sd_r * span
            for c in range(n_ch):
                is_active = t_m > 6 or ch_rep[c] == active_input[m]
                if ch_type[c] == t_m and valid[c] and healthy[c] and is_active and sl >= 0:
                    _record(stat, c, lam, level, level_sd)
            waits = held or (suspect and t_m <= 6 and n >= 2)
            if lam - thr > best_score and not healing and not waits:
                for c in range(n_ch):
                    is_active = t_m > 6 or ch_rep[c] == active_input[m]
                    if ch_type[c] == t_m and valid[c] and healthy[c] and is_active:
                        if t_m <= 6 and n >= 2:
                            var_w = sigma2[m] * n / (n - 1)
                            var_d = 2.0 * _input_dev(m, u_avg, u_ema, mis_sd, sf_sd)
                            if _parity_denies(c, nu, var_w, var_d, dt, dstate):
                                continue
                        best_score = lam - thr
                        _decide(out, 1.0, c, level, level_sd, sl)
                        out[6] = row
                        out[7] = slope
                        n_out = 1
        elif phase == 2 and 7 <= t_m <= 9 and n >= 2:
            # a simultaneous failure of every MLS replica of this type moves the average
            # and not the parity: the type's signature against PRIORJ
            lam, nu, sd, sl = _best_signature(m, max_age, sig_acc, sig_age)
            if sl >= 0 and math.isfinite(det_prm[m, 5]):
                _record(stat, n_ch + m - 6, lam, nu, sd)
            if lam - det_prm[m, 5] > best_score and not healing and not held:
                for c in range(n_ch):
                    if ch_type[c] == t_m and valid[c] and healthy[c]:
                        best_score = lam - det_prm[m, 5]
                        _decide(out, 3.0, c, nu, sd, sl)
                        n_out = 1
                        break
        if not pre or t_m <= 6:
            continue
        best_c = -1
        best_l = 0.0
        best_nu = 0.0
        best_sd = 0.0
        best_age = 0
        turn_on = False  # a replica's warm-up ended this tick
        drive[0, m - 6] = 0.0
        drive[1, m - 6] = -1.0
        drive[2, m - 6] = 0.0
        for c in range(n_ch):
            if ch_type[c] != t_m or not valid[c]:
                continue
            if healthy[c]:
                if n < 2:
                    # a single replica at its stop limit for a whole window (a hardover, or
                    # a null below the range): the filter skips it and there is no parity
                    if filter_valid[c]:
                        dstate[c, D_LIMITED] = 0.0
                        # a gross jump, on its first sample, before it reaches the estimate:
                        # the predicted innovation alone (phase 2's current-tick onset, ahead)
                        r, v = residual[m - 6], residual_var[m - 6]
                        if math.isfinite(r) and v > 0.0 and not healing and settled:
                            lam1 = r * r / v
                            if lam1 - thr > best_score:
                                best_score = lam1 - thr
                                _decide(out, 1.0, c, r, math.sqrt(v), -1.0)
                                out[5] = 0.0
                                n_out = 1
                        continue
                    dstate[c, D_LIMITED] += 1.0
                    at_limit = dstate[c, D_LIMITED] >= window_ticks
                    if at_limit and not healing and best_score < LIMITED_SCORE:
                        best_score = LIMITED_SCORE
                        _decide(out, 1.0, c, np.nan, np.nan, -1.0)
                        out[5] = 0.0
                        n_out = 1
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
                p = wrap(p)
            st = dstate[c]
            warm = WARM_UP_S / dt
            if st[D_OFFSET_N] < warm and healthy[c]:
                # warm-up: the offset is the running mean of every sample so far, and no
                # decision is taken on this replica yet; the filter holds the set out
                # meanwhile, and its prediction is a reference independent of it
                d = meas[c] - y_pre[m - 6]
                if ANGLE[m - 6]:
                    d = wrap(d)
                st[D_DEV] += (d - st[D_DEV]) / (st[D_OFFSET_N] + 1.0)
                st[D_OFFSET] += (p - st[D_OFFSET]) / (st[D_OFFSET_N] + 1.0)
                st[D_OFFSET_N] += 1.0
                turn_on = turn_on or st[D_OFFSET_N] >= warm
                continue
            # then the mean of every parity sample, delayed by the estimation window
            L = pring.shape[1]
            if wcount[c] >= n_win and healthy[c]:
                old = pring[c, (whead[c] - n_win + 1) % L] + st[D_OFFSET]
                st[D_OFFSET] += (old - st[D_OFFSET]) / (st[D_OFFSET_N] + 1.0)
                st[D_OFFSET_N] += 1.0
            e = p - st[D_OFFSET]
            if not healthy[c]:
                # healing: the failed replica's mean level over the healing window
                done, level, spread, movement = _heal_window(st, e, meas[c], det_prm[m, 4])
                if done:
                    # readmitted when its level is a normal bias, its noise normal and it is
                    # not frozen (a null, a hardover)
                    normal = spread < HEAL_VARIANCE_RATIO * var_p
                    small = abs(level) < 0.5 * (det_prm[m, 2] + det_prm[m, 3])
                    moving = movement >= FROZEN_RATIO * 2.0 * (1.0 - a) * sigma2[m]
                    if small and normal and moving and not healing:
                        healing = True
                        _decide(out, 2.0, c, level, math.sqrt(var_p / det_prm[m, 4]), -1.0)
                        n_out = 1
                continue
            if n == 2 and drive[1, m - 6] < 0.0:
                # the first replica's parity: half of it is in the average if it failed
                drive[0, m - 6] = 0.5 * e
                drive[1, m - 6] = c
            w = e - a * st[D_PREV] if st[D_HAS_PREV] > 0.5 else e
            st[D_PREV] = e
            st[D_HAS_PREV] = 1.0
            q = (1.0 - a * a) * var_p if st[D_HAS_PREV] > 0.5 else var_p
            _ring_push(wring, wcount, whead, c, w)
            pring[c, whead[c]] = e
            lam, nu, sd, age = _glr_scan(wring[c], wcount[c], whead[c], n_win, a, q)
            if age >= 0:
                _record(stat, c, lam, nu, sd)
            if lam > best_l:
                best_l = lam
                best_c = c
                best_nu = nu
                best_sd = sd
                best_age = age
        if turn_on and not healing and best_score < LIMITED_SCORE:
            # the turn-on test: a failure present when the type's detectors started
            var_mean = sigma2[m] * min(1.0, (1.0 + a) / ((1.0 - a) * WARM_UP_S / dt))
            c_t, nu_t, sd_t = _turn_on_test(
                m, n_ch, valid, healthy, ch_type, bias2[m] + var_mean, residual_var[m - 6],
                sigma2[m], thr, dstate,
            )  # fmt: skip
            if 0 <= c_t < n_ch:
                best_score = LIMITED_SCORE
                _decide(out, 1.0, c_t, nu_t, sd_t, TURN_ON_SLOT)
                out[5] = 0.0
                n_out = 1
            elif c_t == n_ch:
                # a dual set the prediction cannot split: its offsets take the normal
                # relative bias' mean, zero, as if known from ever so many samples (they no
                # longer move), so that the parity carries the failure and the filter's
                # innovations isolate it
                for c in range(n_ch):
                    if ch_type[c] == t_m and valid[c] and healthy[c]:
                        dstate[c, D_OFFSET] = 0.0
                        dstate[c, D_OFFSET_N] = np.inf
        z = np.nan
        first = -1
        if n == 2 and t_m >= 7 and best_c >= 0:
            # the isolation test (the decision below and the history): the filter's
            # innovations, independent of the parity (z₁ + z₂ against z₁ − z₂); the replica
            # its sign names gets the one-sided λ z², the other 0
            z = _isolation_z(
                m, best_age, residual, residual_var, iring, icount, ihead, Phi, Bd, H,
                bias_of_meas, sig_dx, sig_db, sig_acc, sig_age, drive, tmp,
            )  # fmt: skip
            first = int(drive[1, m - 6])
            if math.isfinite(z) and first >= 0:
                for c in range(n_ch):
                    if ch_type[c] == t_m and valid[c] and healthy[c] and stat[c, 0] >= 0.0:
                        stat[c, 3] = z * z if (c == first) == (z > 0.0) else 0.0
        if best_c < 0 or best_l - thr <= best_score or healing:
            continue
        failed = best_c
        sl_out = -1.0
        sign = 0.0  # a dual output's parity-driven signature to remove: ±1
        limited = -1  # a replica at its stop limit (the filter already skips it)
        n_limited = 0
        for c in range(n_ch):
            if ch_type[c] == t_m and valid[c] and healthy[c] and not filter_valid[c]:
                limited = c
                n_limited += 1
        gross_c = -1
        if n == 2 and t_m >= 7 and n_limited != 1:
            gross_c = _gross_output(
                m, n_ch, meas, valid, healthy, ch_type, y_pre, residual_var, sigma2[m], thr
            )  # fmt: skip
        if n == 2 and n_limited == 1:
            # a hardover: the replica at its stop limit is the failed one
            if limited != best_c:
                best_nu = -best_nu
            failed = limited
        elif n == 2 and t_m >= 7 and gross_c >= 0:
            # a gross jump, seen before it reaches the estimate: the replica off the prediction
            if gross_c != best_c:
                best_nu = -best_nu
            failed = gross_c
        elif n == 2 and t_m >= 7:
            # p₁ = −p₂: the filter's innovations along the failure's effect say which (z
            # above; ``tmp`` still holds the signature it propagated)
            if not math.isfinite(z) or first < 0 or abs(z) < ISOLATION_Z:
                drive[2, m - 6] = 1.0
                continue  # detected, not yet isolated: wait
            failed = first
            if z < 0.0:
                for c in range(n_ch):
                    if ch_type[c] == t_m and valid[c] and healthy[c] and c != first:
                        failed = c
            if failed != best_c:
                best_nu = -best_nu
            row = N_STEP_HYP + m - 6
            if sig_age[row, 0] >= 0:
                # the estimate carries ±(the signature propagated to this tick, in slot 1)
                sign = 1.0 if z > 0.0 else -1.0
                for k in range(sig_dx.shape[2]):
                    sig_dx[row, 1, k] = tmp[k]
        best_score = best_l - thr
        _decide(out, 1.0, failed, best_nu, best_sd, sl_out)
        out[5] = sign
        n_out = 1
    return n_out


@njit(cache=True)
def _replica_var(v_avg: float, sigma2: float, unused: float) -> float:
    """One dual replica's deviation variance from the prediction, P_yy + σ², from the
    average's innovation variance v = P_yy + σ²/2; ``unused`` when the filter has not used
    the type yet (v NaN)."""
    if not math.isfinite(v_avg):
        return unused
    return sigma2 + max(v_avg - 0.5 * sigma2, 0.0)


@njit(cache=True)
def _gross_output(m, n_ch, meas, valid, healthy, ch_type, y_pre, v_pre, sigma2, thr) -> int:
    """Isolation of a gross failure in a dual output set by the filter's prediction y_pre
    (with its bias estimate), before the failure reaches the estimate: each replica's
    deviation d = z − y_pre has the variance s = P_yy + σ² of one replica (``v_pre`` is
    the average's, P_yy + σ²/2). Replica c is the failed one when its deviation alone is a
    detection (d_c² > thr·s) and the other's is nominal (d² ≤ ``GROSS_NOMINAL``·s); once
    the filter has taken half of the failure in, both deviate and this test says nothing
    (the parity-driven signature decides then). Returns the channel, or −1."""
    s = _replica_var(v_pre[m - 6], sigma2, sigma2)
    if not (s > 0.0 and math.isfinite(y_pre[m - 6])):
        return -1
    c_bad = -1
    n_nominal = 0
    for c in range(n_ch):
        if ch_type[c] != m + 1 or not valid[c] or not healthy[c]:
            continue
        d = meas[c] - y_pre[m - 6]
        if ANGLE[m - 6]:
            d = wrap(d)
        if d * d > thr * s:
            c_bad = c if c_bad < 0 else n_ch  # two deviate: no isolation
        elif d * d <= GROSS_NOMINAL * s:
            n_nominal += 1
    if c_bad < 0 or c_bad == n_ch or n_nominal != 1:
        return -1
    return c_bad


@njit(cache=True)
def _turn_on_test(m, n_ch, valid, healthy, ch_type, var_own, v_pre, sigma2, thr, dstate):
    """The turn-on test of output type m at the end of its warm-up, on the replicas' mean
    deviations x_j from the filter's prediction (``D_DEV``; the set was out of the filter).
    Under "no failure" x_j = b_j + ε̄_j + η: ``var_own`` A = the normal bias' variance and
    the warm-up mean's noise, B = P_yy the prediction's (``v_pre`` − σ²/2, the average's
    innovation variance with the prediction's error, infinite when unknown) common to all.
    "Replica j failed by ν" has the GLR, with C = A I + B 11ᵀ and r = B/(A + nB),

    .. math::

        \\lambda_j = \\frac{(x_j - r \\sum x)^2}{A (1 - r)}, \\qquad
        \\hat\\nu_j = \\frac{x_j - r \\sum x}{1 - r}, \\qquad
        \\sigma_\\nu^2 = \\frac{A}{1 - r}

    (B → ∞: the replica's parity against the others' mean, with their relative bias). The
    largest λ above ``thr`` is the failure, when the replicas themselves disagree: its
    parity against the others' mean (B → ∞) has λ above ``TURN_ON_NOMINAL`` (replicas that
    agree and all deviate from the prediction say that the prediction is off); in a dual
    set only when it beats the other's by ``ISOLATION_Z``² (λ₁ − λ₂ = (x₁² − x₂²)/(A + B):
    the prediction says which). Returns (channel, ν̂, σ_ν): the channel −1 for no failure,
    ``n_ch`` for a dual set's failure the prediction cannot isolate (its parity alone above
    ``thr``)."""
    n = 0
    total = 0.0
    for c in range(n_ch):
        if ch_type[c] == m + 1 and valid[c] and healthy[c]:
            n += 1
            total += dstate[c, D_DEV]
    if n < 2:
        return -1, 0.0, 0.0
    b = v_pre - 0.5 * sigma2 if math.isfinite(v_pre) else math.inf
    r = 1.0 / n if math.isinf(b) else max(b, 0.0) / (var_own + n * max(b, 0.0))
    c1, l1, l2, nu1, par1 = -1, -1.0, -1.0, 0.0, 0.0
    for c in range(n_ch):
        if ch_type[c] == m + 1 and valid[c] and healthy[c]:
            num = dstate[c, D_DEV] - r * total
            lam = num * num / (var_own * (1.0 - r))
            if lam > l1:
                l2 = l1
                c1, l1, nu1 = c, lam, num / (1.0 - r)
                par = dstate[c, D_DEV] - total / n
                par1 = par * par / (var_own * (1.0 - 1.0 / n))
            elif lam > l2:
                l2 = lam
    sd = math.sqrt(var_own / (1.0 - r))
    if l1 <= thr or par1 <= TURN_ON_NOMINAL:
        return -1, 0.0, 0.0
    if n == 2 and l1 - l2 < ISOLATION_Z**2:
        if par1 > thr:
            return n_ch, nu1, sd
        return -1, 0.0, 0.0
    return c1, nu1, sd


@njit(cache=True)
def _isolation_z(
    m, best_age, r_pre, v_pre, iring, icount, ihead, Phi, Bd, H, bias_of_meas, sig_dx, sig_db,
    sig_acc, sig_age, drive, tmp,
) -> float:  # fmt: skip
    """z of "the first replica of dual output type m failed" against "the second" since
    the onset ``best_age`` ticks ago: D/√S, D = Σ g r/s, S = Σ g²/s along the parity-driven
    signature (ticks before this one from ``iring`` row 14 + i, this one from the signature
    propagated to it, Δx̂⁻ = Φ Δx̂ + B_d Δb̂ left in ``tmp``, and the pre-update innovation).
    Without that signature (its first tick), the averaged innovation's step since θ,
    Σ(r/s)/√Σ(1/s), signed for the first replica. NaN when there is nothing to test."""
    i0 = m - 6
    row = N_STEP_HYP + i0
    if sig_age[row, 0] < 0:
        sr, si = _innovation_step(iring, icount[m], ihead[m], m, best_age)
        if si <= 0.0:
            return np.nan
        return sr / math.sqrt(si) * (1.0 if drive[0, i0] >= 0.0 else -1.0)
    nf = sig_dx.shape[2]
    # every tick since the signature started: the test compares "the filter fed with
    # replica 2" with "fed with replica 1", whatever the failure's shape and age
    sr, si = sig_acc[row, 1, 0], sig_acc[row, 1, 1]
    dx = sig_dx[row, 0]
    db = sig_db[row, 0]
    for i in range(nf):
        acc = 0.0
        for k in range(nf):
            acc += Phi[i, k] * dx[k]
        for j in range(db.shape[0]):
            acc += Bd[i, j] * db[j]
        tmp[i] = acc
    if math.isfinite(r_pre[i0]) and v_pre[i0] > 0.0:
        g = drive[0, i0]
        for k in range(nf):
            g -= H[i0, k] * tmp[k]
        jb = bias_of_meas[i0]
        if jb >= 0:
            g -= db[jb]
        sr += g * r_pre[i0] / v_pre[i0]
        si += g * g / v_pre[i0]
    if si <= 0.0:
        return np.nan
    return sr / math.sqrt(si)


@njit(cache=True)
def gate_tick(
    meas, valid, healthy, ch_type, ch_rep, yhat, r_pre, v_pre, z_valid, gate, hold, count, out
) -> int:
    """The baseline detector before the filter's update: per-measurement innovation gating
    as PX4 EKF2 and ArduPilot EKF3 do it. The test ratio of each averaged output is
    r²/(gate² s); above 1 the measurement is not fused this tick (``z_valid`` cleared).
    A type rejected ``hold`` ticks in a row is declared failed and the replica farthest
    from the prediction is isolated (replica voting). ``count[m]`` holds the run of
    rejections per output type. ``out``: (1, channel, level, NaN, −1); returns 0 or 1."""
    n_out = 0
    worst = 0.0
    for m in range(8):
        if not math.isfinite(r_pre[m]) or not (v_pre[m] > 0.0):
            continue
        ratio = r_pre[m] * r_pre[m] / (gate * gate * v_pre[m])
        if ratio <= 1.0:
            count[m] = 0
            continue
        z_valid[m] = False
        count[m] += 1
        if count[m] < hold or ratio <= worst:
            continue
        # the replica farthest from the prediction (angles are already wrapped in r_pre)
        far, far_c = -1.0, -1
        for c in range(meas.shape[0]):
            if ch_type[c] == m + 7 and valid[c] and healthy[c]:
                d = abs(meas[c] - yhat[m])
                if ANGLE[m]:
                    d = abs(wrap(meas[c] - yhat[m]))
                if d > far:
                    far, far_c = d, c
        if far_c >= 0:
            worst = ratio
            _decide(out, 1.0, far_c, r_pre[m], math.nan, -1.0)
            n_out = 1
    if n_out:
        count[int(ch_type[int(out[1])]) - 7] = 0
    return n_out
