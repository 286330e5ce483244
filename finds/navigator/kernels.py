"""No-fail filter step kernels: the extended Kalman filter in bias-separated form.

The estimate carried is the bias-compensated x̂ = x̃ + V b̂ (used for linearisation and
by guidance), with the bias-free covariance P̃, the coupling V and the bias filter
(b̂, P_b) of :mod:`finds.navigator.two_stage`. Biases are listed by sensor type (INOBPS):
input biases (accelerometers 1–3, rate gyros 4–6) enter the propagation as
∂f/∂b = −G (the measured inputs are corrected by b̂ before use), output biases (MLS, IAS,
attitude, RA: types 7–14) enter the measurements as ∂h/∂b = 1 on their own measurement.

Propagation over dt with the inputs held:

.. math::

    \\hat x^- = \\hat x + \\int f(x, u_m - \\hat b_u)\\,dt, \\quad
    \\Phi = I + F dt + F^2 dt^2/2, \\quad
    \\tilde P^- = \\Phi \\tilde P \\Phi^T + G \\Sigma_u G^T dt^2 + Q_w dt, \\quad
    V^- = \\Phi V - G_b dt,

where Σ_u holds the per-sample variances of the input noises (a sample held over dt moves
the velocity by C n dt) and Q_w the wind random walk. Updates are sequential scalar updates
(R diagonal), each the two-stage update of a single measurement with its innovation
computed about the current estimate from the linearisation at x̂⁻:

.. math::

    r = z - h(\\hat x^-) - H (\\hat x - \\hat x^-) - D \\hat b, \\quad
    s = H \\tilde P H^T + R, \\quad \\tilde K = \\tilde P H^T / s, \\quad S = H V + D,

    K_b = P_b S^T / (S P_b S^T + s), \\quad V \\leftarrow V - \\tilde K S, \\quad
    \\hat x \\leftarrow \\hat x + (\\tilde K + V K_b) r, \\quad \\hat b \\leftarrow \\hat b + K_b r,

    \\tilde P \\leftarrow \\tilde P - \\tilde K H \\tilde P, \\quad
    P_b \\leftarrow P_b - K_b S P_b.

No allocation: every buffer is passed in (``Workspace`` in model code).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from finds.navigator import model as nm

NX = nm.NX
# filter state: the 11 navigation states and three first-order Gauss-Markov states for the
# time-correlated MLS noise of the averaged azimuth, elevation and range
G_AZ, G_EL, G_RNG = NX, NX + 1, NX + 2
NF = NX + 3

# bias types beyond Table 1: the six off-diagonal misalignment coefficients m_ik of a triad,
# u_i,measured = u_i + m_ik u_k, in the pair order (x,y), (x,z), (y,x), (y,z), (z,x), (z,y)
# (15..20 rate gyros, 21..26 accelerometers), and the scale-factor errors s_i,
# u_i,measured = (1 + s_i) u_i (27..29 rate gyros p, q, r, 30..32 accelerometers x, y, z)
T_RG_MISALIGN = 15
T_LA_MISALIGN = 21
T_RG_SCALE = 27
T_LA_SCALE = 30
N_TYPES = 32
PAIR_I = np.array([0, 0, 1, 1, 2, 2], dtype=np.int64)
PAIR_K = np.array([1, 2, 0, 2, 0, 1], dtype=np.int64)


@njit(cache=True)
def input_coupling(t: int, u: np.ndarray) -> tuple[int, float]:
    """(input index, coefficient) of bias type ``t`` in the measured inputs: a bias of type
    1..6 adds 1·b to its own input; a misalignment coefficient adds u_k·b to input i, a
    scale-factor error u_i·b to input i."""
    if 1 <= t <= 6:
        return t - 1, 1.0
    if T_RG_MISALIGN <= t < T_RG_MISALIGN + 6:
        m = t - T_RG_MISALIGN
        return 3 + PAIR_I[m], u[3 + PAIR_K[m]]
    if T_LA_MISALIGN <= t < T_LA_MISALIGN + 6:
        m = t - T_LA_MISALIGN
        return PAIR_I[m], u[PAIR_K[m]]
    if T_RG_SCALE <= t < T_RG_SCALE + 3:
        return 3 + t - T_RG_SCALE, u[3 + t - T_RG_SCALE]
    if T_LA_SCALE <= t < T_LA_SCALE + 3:
        return t - T_LA_SCALE, u[t - T_LA_SCALE]
    return -1, 0.0


@njit(cache=True)
def correct_inputs(u_meas: np.ndarray, b: np.ndarray, bias_type: np.ndarray, u: np.ndarray) -> None:
    """u = the measured inputs corrected by the input bias and misalignment estimates."""
    for i in range(nm.NU):
        u[i] = u_meas[i]
    for j in range(b.shape[0]):
        i, c = input_coupling(bias_type[j], u_meas)
        if i >= 0:
            u[i] -= c * b[j]


@njit(cache=True)
def wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def update_scalar(
    xh: np.ndarray,
    Pt: np.ndarray,
    V: np.ndarray,
    b: np.ndarray,
    Pb: np.ndarray,
    r: float,
    h: np.ndarray,
    j_bias: int,
    R: float,
    Kt: np.ndarray,
    S: np.ndarray,
    Kb: np.ndarray,
    hP: np.ndarray,
    SPb: np.ndarray,
) -> float:
    """One scalar two-stage update in place; returns the innovation variance s + S P_b Sᵀ.

    ``h`` is the measurement's row of H, ``j_bias`` the index of its own bias in b (−1 if
    none); Kt, S, Kb, hP, SPb are scratch vectors (NX, nb, nb, NX, nb).
    """
    n = xh.shape[0]
    nb = b.shape[0]
    s = R
    for i in range(n):
        acc = 0.0
        for k in range(n):
            acc += h[k] * Pt[k, i]
        hP[i] = acc
        s += acc * h[i]
    for i in range(n):
        Kt[i] = hP[i] / s  # P̃ symmetric: P̃ hᵀ = (h P̃)ᵀ
    for j in range(nb):
        acc = 1.0 if j == j_bias else 0.0
        for k in range(n):
            acc += h[k] * V[k, j]
        S[j] = acc
    sb = s
    for j in range(nb):
        acc = 0.0
        for k in range(nb):
            acc += S[k] * Pb[k, j]
        SPb[j] = acc
        sb += acc * S[j]
    for j in range(nb):
        Kb[j] = SPb[j] / sb  # P_b Sᵀ = (S P_b)ᵀ
    for i in range(n):
        for j in range(nb):
            V[i, j] -= Kt[i] * S[j]
    for i in range(n):
        acc = Kt[i]
        for j in range(nb):
            acc += V[i, j] * Kb[j]
        xh[i] += acc * r
    for j in range(nb):
        b[j] += Kb[j] * r
    for i in range(n):
        for k in range(n):
            Pt[i, k] -= Kt[i] * hP[k]
    for i in range(nb):
        for k in range(nb):
            Pb[i, k] -= Kb[i] * SPb[k]
    return sb


@njit(cache=True)
def predicted_var(
    h: np.ndarray, j_bias: int, Pt: np.ndarray, V: np.ndarray, Pb: np.ndarray, S: np.ndarray
) -> float:
    """The variance of one output's prediction error, h P̃ hᵀ + S P_b Sᵀ with
    S = h V + e_jb (the two-stage P = P̃ + V P_b Vᵀ and the output's own bias): the
    innovation variance without the measurement's noise. ``S`` (nb) is scratch."""
    n = Pt.shape[0]
    nb = V.shape[1]
    var = 0.0
    for i in range(n):
        if h[i] == 0.0:
            continue
        acc = 0.0
        for k in range(n):
            acc += Pt[i, k] * h[k]
        var += h[i] * acc
    for j in range(nb):
        acc = 1.0 if j == j_bias else 0.0
        for k in range(n):
            acc += h[k] * V[k, j]
        S[j] = acc
    for j in range(nb):
        acc = 0.0
        for k in range(nb):
            acc += Pb[j, k] * S[k]
        var += S[j] * acc
    return var


@njit(cache=True)
def propagate_linear(
    xh: np.ndarray,
    Pt: np.ndarray,
    V: np.ndarray,
    Phi: np.ndarray,
    Qd: np.ndarray,
    Bd: np.ndarray,
    tmp: np.ndarray,
    tmpV: np.ndarray,
) -> None:
    """P̃ ← Φ P̃ Φᵀ + Q_d and V ← Φ V + B_d in place (x̂ is propagated by the caller);
    ``tmp`` (n×n) and ``tmpV`` (n×nb) are scratch."""
    n = Pt.shape[0]
    nb = V.shape[1]
    for i in range(n):
        for k in range(n):
            acc = 0.0
            for m in range(n):
                acc += Phi[i, m] * Pt[m, k]
            tmp[i, k] = acc
    for i in range(n):
        for k in range(n):
            acc = Qd[i, k]
            for m in range(n):
                acc += tmp[i, m] * Phi[k, m]
            Pt[i, k] = acc
    for i in range(n):
        for j in range(nb):
            acc = Bd[i, j]
            for m in range(n):
                acc += Phi[i, m] * V[m, j]
            tmpV[i, j] = acc
    for i in range(n):
        for j in range(nb):
            V[i, j] = tmpV[i, j]
    # symmetrise against round-off
    for i in range(n):
        for k in range(i + 1, n):
            a = 0.5 * (Pt[i, k] + Pt[k, i])
            Pt[i, k] = a
            Pt[k, i] = a


# wrap-around measurements (angles): azimuth, elevation, φ, θ, ψ
ANGLE = (True, True, False, False, True, True, True, False)


@njit(cache=True)
def nf_propagate(
    xh: np.ndarray,
    Pt: np.ndarray,
    V: np.ndarray,
    b: np.ndarray,
    u_meas: np.ndarray,
    dt: float,
    g: float,
    input_var: np.ndarray,
    wind_var_rate: np.ndarray,
    gm_a: np.ndarray,
    gm_q: np.ndarray,
    bias_type: np.ndarray,
    ws: np.ndarray,
    wsV: np.ndarray,
    C: np.ndarray,
) -> None:
    """Propagate x̂, P̃ and V over dt with the measured inputs corrected by b̂.

    ``input_var`` holds the per-sample variances of the 6 inputs (Σ_u), ``wind_var_rate``
    the wind random-walk variance rates (m²/s³), ``gm_a`` and ``gm_q`` the transition
    factors and driving variances per tick of the MLS noise states, ``bias_type`` the sensor
    type of each bias state. ``ws`` is scratch (9, NF, NF)-shaped storage, ``wsV``
    (2, NF, nb).
    """
    n = NF
    nb = b.shape[0]
    F = ws[0]
    Phi = ws[1]
    Qd = ws[2]
    tmp = ws[3]
    G = ws[4][:, : nm.NU]
    k1 = ws[5][0]
    xm = ws[5][1]
    u = ws[5][2][: nm.NU]
    Bd = wsV[0]
    correct_inputs(u_meas, b, bias_type, u)
    nm.jacobians(xh, u, F, G)
    # Φ = I + F dt + F² dt²/2
    for i in range(n):
        for k in range(n):
            acc = 0.0
            for m in range(n):
                acc += F[i, m] * F[m, k]
            Phi[i, k] = F[i, k] * dt + 0.5 * acc * dt * dt + (1.0 if i == k else 0.0)
    for i in range(n):
        for k in range(n):
            acc = 0.0
            for m in range(nm.NU):
                acc += G[i, m] * input_var[m] * G[k, m]
            Qd[i, k] = acc * dt * dt
    Qd[nm.WX, nm.WX] += wind_var_rate[0] * dt
    Qd[nm.WY, nm.WY] += wind_var_rate[1] * dt
    # the MLS noise states: exact first-order Gauss-Markov transition
    for i in range(3):
        Phi[G_AZ + i, G_AZ + i] = gm_a[i]
        Qd[G_AZ + i, G_AZ + i] = gm_q[i]
    for j in range(nb):
        ia, c = input_coupling(bias_type[j], u_meas)
        for i in range(n):
            Bd[i, j] = -G[i, ia] * c * dt if ia >= 0 else 0.0
    # x̂: midpoint (RK2) integration with the inputs held
    nm.dynamics(xh, u, g, k1, C)
    for i in range(NX):
        xm[i] = xh[i] + 0.5 * dt * k1[i]
    nm.dynamics(xm, u, g, k1, C)
    for i in range(NX):
        xh[i] += dt * k1[i]
    for i in range(3):
        xh[G_AZ + i] *= gm_a[i]
    propagate_linear(xh, Pt, V, Phi, Qd, Bd, tmp, wsV[1])


@njit(cache=True)
def nf_update(
    xh: np.ndarray,
    Pt: np.ndarray,
    V: np.ndarray,
    b: np.ndarray,
    Pb: np.ndarray,
    z: np.ndarray,
    valid: np.ndarray,
    r_var: np.ndarray,
    geo: np.ndarray,
    bias_of_meas: np.ndarray,
    residual: np.ndarray,
    residual_var: np.ndarray,
    ws: np.ndarray,
    wsb: np.ndarray,
    C: np.ndarray,
    gain_x: np.ndarray,
    gain_b: np.ndarray,
) -> None:
    """Sequential update with the valid averaged measurements ``z`` (Table 1 order).

    ``r_var`` are the measurement variances (σ²/n for an average of n replicas),
    ``bias_of_meas`` the index in b of each measurement's own bias (−1 if none). The
    sequential innovations (each about the estimate updated by the measurements before it)
    and their variances go to ``residual`` and ``residual_var`` (NaN where not valid): they
    are independent, so their normalised squares sum to the NIS; each update's gains on x̂
    and b̂ go to rows of ``gain_x`` (NY, NF) and ``gain_b`` (NY, nb). ``ws`` scratch
    (9, NF, NF), ``wsb`` (3, nb). The MLS measurements include the noise states.
    """
    n = NF
    H = ws[6][: nm.NY]
    x0 = ws[5][3]
    y0 = ws[5][4][: nm.NY]
    Kt = ws[5][5]
    hP = ws[5][6]
    S = wsb[0]
    Kb = wsb[1]
    SPb = wsb[2]
    nm.measure(xh, geo, y0, C)
    nm.measure_jacobian(xh, geo, H)
    for i in range(3):
        y0[nm.Y_AZ + i] += xh[G_AZ + i]
        H[nm.Y_AZ + i, G_AZ + i] = 1.0
    for i in range(n):
        x0[i] = xh[i]
    for i in range(nm.NY):
        if not valid[i]:
            residual[i] = np.nan
            residual_var[i] = np.nan
            continue
        jb = bias_of_meas[i]
        r = z[i] - y0[i]
        if ANGLE[i]:
            r = wrap(r)
        if jb >= 0:
            r -= b[jb]
        for k in range(n):
            r -= H[i, k] * (xh[k] - x0[k])
        residual[i] = r
        residual_var[i] = update_scalar(xh, Pt, V, b, Pb, r, H[i], jb, r_var[i], Kt, S, Kb, hP, SPb)
        # the update's gains on x̂ (K̃ + V K_b, V updated) and on b̂, for the detectors'
        # failure signatures
        for k in range(n):
            acc = Kt[k]
            for j in range(b.shape[0]):
                acc += V[k, j] * Kb[j]
            gain_x[i, k] = acc
        for j in range(b.shape[0]):
            gain_b[i, j] = Kb[j]


@njit(cache=True)
def gather(
    meas: np.ndarray,
    valid: np.ndarray,
    healthy: np.ndarray,
    ch_type: np.ndarray,
    ch_replica: np.ndarray,
    active_input: np.ndarray,
    u: np.ndarray,
    z: np.ndarray,
    z_valid: np.ndarray,
    n_used: np.ndarray,
) -> bool:
    """The filter's inputs and averaged measurements from this tick's channels.

    Inputs (types 1–6) come from the active replica (``active_input[type-1]``); each
    measurement (types 7–14, Table 1 order) is the mean of the valid healthy replicas,
    ``n_used`` of them. Returns False when an input channel is missing or invalid.
    """
    for i in range(nm.NU):
        u[i] = np.nan
    for i in range(nm.NY):
        z[i] = 0.0
        n_used[i] = 0
    for c in range(meas.shape[0]):
        t = ch_type[c]
        if t <= 6:
            if ch_replica[c] == active_input[t - 1] and valid[c]:
                u[t - 1] = meas[c]
        elif valid[c] and healthy[c]:
            z[t - 7] += meas[c]
            n_used[t - 7] += 1
    for i in range(nm.NY):
        z_valid[i] = n_used[i] > 0
        if n_used[i] > 0:
            z[i] /= n_used[i]
    for i in range(nm.NU):  # noqa: SIM110 (numba has no generator all())
        if not math.isfinite(u[i]):
            return False
    return True


@njit(cache=True)
def divergence(
    truth: np.ndarray, xh: np.ndarray, pos_bound: float, vel_bound: float, ang_bound: float
) -> int:
    """The users' guide divergence test on the estimation error (a simulation monitor, it
    reads the truth): 1 position, 2 velocity, 3 attitude (sums of absolute errors above
    POSBND, VELBND, ANGBND), 4 estimated height below the ground; 0 when none."""
    ep = abs(truth[0] - xh[0]) + abs(truth[1] - xh[1]) + abs(truth[2] - xh[2])
    if ep > pos_bound:
        return 1
    ev = abs(truth[3] - xh[3]) + abs(truth[4] - xh[4]) + abs(truth[5] - xh[5])
    if ev > vel_bound:
        return 2
    ea = abs(wrap(truth[6] - xh[6])) + abs(wrap(truth[7] - xh[7])) + abs(wrap(truth[8] - xh[8]))
    if ea > ang_bound:
        return 3
    if xh[2] > 0.0:
        return 4
    return 0
