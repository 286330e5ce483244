"""The no-fail filter on a real truth flight with simple synthetic sensors (white noise,
constant biases): consistent errors (NEES), consistent innovations (NIS), and the input
biases identified. The real sensor models are tested in their own module; this isolates
the filter."""

from __future__ import annotations

import math

import numpy as np
import pytest

from finds.config import compose
from finds.engine import fly
from finds.environment import mls
from finds.navigator import kernels as nk
from finds.navigator import model as nm
from finds.units import DEG, FT, G0

DT = 0.05
# per-sample noise σ (users' guide defaults: SDNLA, SDNRG, SDNML, SDMNAS, SDNAG, SDNRA)
SIG_ACC = 0.01 * G0
SIG_GYRO = 0.02 * DEG
SIG_Y = np.array([0.03 * DEG, 0.03 * DEG, 3.0, 1.3, 0.23 * DEG, 0.23 * DEG, 0.23 * DEG, 0.3048])
BIAS_TYPES = np.array([1, 2, 3, 4, 5, 6], dtype=np.int64)  # INOBPS of the sample: inputs
BIAS_SD = np.array([0.01 * G0] * 3 + [0.003 * DEG] * 3)
HRADAR_M = 30.48


@pytest.fixture(scope="module")
def truth():
    cfg = compose(["+experiment=users_guide_sample", "wind.speed_kt=0", "program.history_every=1"])
    r = fly(cfg)
    ch = {
        name: r.channel(name)
        for name in (
            "x_true_m",
            "y_true_m",
            "z_true_m",
            "vx_true_mps",
            "vy_true_mps",
            "vz_true_mps",
            "roll_true_deg",
            "pitch_true_deg",
            "yaw_true_deg",
            "ax_true_mps2",
            "ay_true_mps2",
            "az_true_mps2",
            "roll_rate_true_dps",
            "pitch_rate_true_dps",
            "yaw_rate_true_dps",
        )
    }
    x = np.column_stack(
        [
            ch["x_true_m"],
            ch["y_true_m"],
            ch["z_true_m"],
            ch["vx_true_mps"],
            ch["vy_true_mps"],
            ch["vz_true_mps"],
            ch["roll_true_deg"] * DEG,
            ch["pitch_true_deg"] * DEG,
            ch["yaw_true_deg"] * DEG,
            np.zeros(len(r.history_t_s)),
            np.zeros(len(r.history_t_s)),
        ]
    )
    u = np.column_stack(
        [
            ch["ax_true_mps2"],
            ch["ay_true_mps2"],
            ch["az_true_mps2"],
            ch["roll_rate_true_dps"] * DEG,
            ch["pitch_rate_true_dps"] * DEG,
            ch["yaw_rate_true_dps"] * DEG,
        ]
    )
    return r.history_t_s, x, u


def _run_filter(truth, seed, t0=40.0, t1=240.0):
    t, xt, ut = truth
    rng = np.random.default_rng(seed)
    geo = np.concatenate([mls.default_geometry()[:6], [-2.0 * FT, 0.0, 9.5 * FT]])
    b_true = BIAS_SD * rng.standard_normal(6)
    k0, k1 = np.searchsorted(t, t0), np.searchsorted(t, t1)
    sdx = np.array([15.0, 15.0, 5.0, 1.5, 1.5, 1.5, 0.1 * DEG, 0.1 * DEG, 0.2 * DEG, 0.5, 0.5])
    sdp = np.array([40.0, 40.0, 30.0, 4.0, 4.0, 1.25, 0.5 * DEG, 0.5 * DEG, 1.5 * DEG, 0.75, 0.75])
    # the 14-state filter: the synthetic MLS noise is white, so its noise states stay zero
    xh = np.zeros(nk.NF)
    xh[: nm.NX] = xt[k0] + sdx * rng.standard_normal(nm.NX)
    Pt = np.zeros((nk.NF, nk.NF))
    Pt[: nm.NX, : nm.NX] = np.diag(sdp**2)
    gm_a, gm_q = np.zeros(3), np.zeros(3)
    gain_x, gain_b = np.zeros((nm.NY, nk.NF)), np.zeros((nm.NY, len(BIAS_TYPES)))
    nb = len(BIAS_TYPES)
    V = np.zeros((nk.NF, nb))
    b = np.zeros(nb)
    Pb = np.diag((1.5 * BIAS_SD) ** 2)
    ws = np.zeros((9, nk.NF, nk.NF))
    wsV = np.zeros((2, nk.NF, nb))
    wsb = np.zeros((3, nb))
    C = np.zeros((3, 3))
    input_var = np.array([SIG_ACC**2] * 3 + [SIG_GYRO**2] * 3)
    wind_rate = np.array([1e-4, 1e-4])
    r_var = SIG_Y**2
    bias_of_meas = -np.ones(nm.NY, dtype=np.int64)
    residual, residual_var = np.zeros(nm.NY), np.zeros(nm.NY)
    z = np.zeros(nm.NY)
    y = np.zeros(nm.NY)
    nees, nis, dof = [], [], []
    for k in range(k0, k1):
        # the filter propagates from tick k to k+1 with the mean of the input samples at
        # both ends (trapezoidal rule); holding the tick-k sample instead leaves a
        # systematic roll error of ½ ṗ dt² a tick in the turns (NEES of φ ≈ 8)
        u_meas = (
            0.5 * (ut[k] + ut[k + 1])
            + b_true
            + np.concatenate([SIG_ACC * rng.standard_normal(3), SIG_GYRO * rng.standard_normal(3)])
        )
        nk.nf_propagate(
            xh, Pt, V, b, u_meas, DT, G0, input_var, wind_rate, gm_a, gm_q, BIAS_TYPES, ws, wsV, C
        )
        nm.measure(xt[k + 1], geo, y, C)
        z[:] = y + SIG_Y * rng.standard_normal(nm.NY)
        valid = np.ones(nm.NY, dtype=np.bool_)
        valid[nm.Y_RA] = y[nm.Y_RA] < HRADAR_M
        nk.nf_update(
            xh, Pt, V, b, Pb, z, valid, r_var, geo, bias_of_meas, residual, residual_var, ws,
            wsb, C, gain_x, gain_b,
        )  # fmt: skip
        xc = xh[: nm.NX]  # x̂ is the bias-compensated estimate
        P = (Pt + V @ Pb @ V.T)[: nm.NX, : nm.NX]
        e = xt[k + 1] - xc
        e[nm.PSI] = nk.wrap(e[nm.PSI])
        nees.append(e @ np.linalg.solve(P, e))
        m = ~np.isnan(residual)
        nis.append(np.sum(residual[m] ** 2 / residual_var[m]))
        dof.append(m.sum())
    return np.array(nees), np.array(nis), np.array(dof), b, Pb, b_true


def test_filter_is_consistent_on_a_truth_flight(truth):
    nees, nis, dof, b, Pb, b_true = _run_filter(truth, seed=3)
    settle = 200  # 10 s after start-up
    mean_nees = nees[settle:].mean()
    mean_nis = (nis / dof)[settle:].mean()
    # time-averaged NEES of the 11-state filter (expected 11; the samples are correlated in
    # time, so the bounds are wider than the χ² bounds of independent samples). Measured
    # over seeds 1-5: 7.3-12.2; NIS per measurement 0.99-1.00.
    assert 5.0 < mean_nees < 16.0, mean_nees
    assert 0.85 < mean_nis < 1.15, mean_nis


def test_input_biases_are_identified(truth):
    _, _, _, b, Pb, b_true = _run_filter(truth, seed=5)
    sd = np.sqrt(np.diag(Pb))
    z = np.abs(b - b_true) / sd
    assert np.all(z < 3.0), (b, b_true, sd)
    # the accelerometer biases are observable well below their prior σ (0.01 g)
    assert np.all(sd[:3] < 0.5 * BIAS_SD[:3]), sd
    assert math.isfinite(float(np.sum(b)))
