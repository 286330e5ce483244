"""The bias-separated (two-stage) filter equals the augmented-state Kalman filter on a
linear-Gaussian problem with constant biases (DESIGN §5, Friedland 1969)."""

from __future__ import annotations

import numpy as np
import pytest

from finds.navigator import two_stage as ts


def _problem(seed: int, n: int = 4, m: int = 2, p: int = 3, steps: int = 60):
    rng = np.random.default_rng(seed)
    A = np.eye(n) + 0.05 * rng.standard_normal((n, n))
    A *= 0.95 / max(abs(np.linalg.eigvals(A)))  # stable: the state stays bounded
    B = 0.1 * rng.standard_normal((n, m))
    H = rng.standard_normal((p, n))
    D = 0.5 * rng.standard_normal((p, m))
    Q = np.diag(rng.uniform(0.01, 0.1, n))
    R = np.diag(rng.uniform(0.1, 0.5, p))
    b_true = rng.standard_normal(m)
    x = rng.standard_normal(n)
    us, zs = [], []
    for _ in range(steps):
        u = 0.1 * rng.standard_normal(n)
        x = A @ x + B @ b_true + u + rng.multivariate_normal(np.zeros(n), Q)
        z = H @ x + D @ b_true + rng.multivariate_normal(np.zeros(p), R)
        us.append(u)
        zs.append(z)
    return A, B, H, D, Q, R, us, zs, b_true


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("kernels", ["numba", "python"])
def test_two_stage_equals_augmented_filter(seed, kernels):
    A, B, H, D, Q, R, us, zs, _ = _problem(seed)
    n, m = B.shape
    f = (lambda k: k) if kernels == "numba" else (lambda k: k.py_func)
    x, P, V = np.zeros(n), np.eye(n) * 2.0, np.zeros((n, m))
    b, Pb = np.zeros(m), np.eye(m) * 3.0
    xa = np.zeros(n + m)
    Pa = np.zeros((n + m, n + m))
    Pa[:n, :n] = P
    Pa[n:, n:] = Pb
    for u, z in zip(us, zs, strict=True):
        f(ts.propagate)(x, P, V, A, B, u, Q)
        f(ts.update)(x, P, V, b, Pb, z, H, D, R)
        f(ts.augmented_step)(xa, Pa, A, B, u, Q, z, H, D, R)
        xh, Px = f(ts.combined)(x, P, V, b, Pb)
        np.testing.assert_allclose(xh, xa[:n], rtol=1e-9, atol=1e-10)
        np.testing.assert_allclose(b, xa[n:], rtol=1e-9, atol=1e-10)
        np.testing.assert_allclose(Px, Pa[:n, :n], rtol=1e-9, atol=1e-10)
        np.testing.assert_allclose(Pb, Pa[n:, n:], rtol=1e-9, atol=1e-10)
        # the cross covariance of the augmented filter is V P_b
        np.testing.assert_allclose(V @ Pb, Pa[:n, n:], rtol=1e-9, atol=1e-10)


def test_bias_estimate_converges_to_the_truth():
    """2000 updates of a well-observed problem: b̂ within 4σ of b with a small σ."""
    A, B, H, D, Q, R, us, zs, b_true = _problem(7, steps=2000)
    n, m = B.shape
    x, P, V = np.zeros(n), np.eye(n) * 2.0, np.zeros((n, m))
    b, Pb = np.zeros(m), np.eye(m) * 3.0
    for u, z in zip(us, zs, strict=True):
        ts.propagate(x, P, V, A, B, u, Q)
        ts.update(x, P, V, b, Pb, z, H, D, R)
    sd = np.sqrt(np.diag(Pb))
    assert np.all(np.abs(b - b_true) < 4.0 * sd), (b, b_true, sd)
    assert np.all(sd < 0.2), sd


@pytest.mark.parametrize("seed", [4, 5])
def test_sequential_in_place_kernels_equal_the_augmented_filter(seed):
    """The navigator's allocation-free kernels (scalar updates, diagonal R) on a problem
    with both kinds of bias: input biases (B) and output biases, each on its own
    measurement (D a selection matrix), as in the no-fail filter; and each output's
    prediction variance (the detectors' turn-on test)."""
    from finds.navigator import kernels as nk

    A, B, H, _, Q, R, _, _, _ = _problem(seed, m=3)
    n, m = B.shape
    p = H.shape[0]
    B[:, 2] = 0.0  # bias 2 is an output bias (of measurement 1); 0 and 1 are input biases
    j_of_meas = np.array([-1, 2, -1])
    D = np.zeros((p, m))
    D[1, 2] = 1.0
    rng = np.random.default_rng(seed + 100)
    b_true = rng.standard_normal(m)
    x_true = rng.standard_normal(n)
    xh, Pt, V = np.zeros(n), np.eye(n) * 2.0, np.zeros((n, m))
    b, Pb = np.zeros(m), np.eye(m) * 3.0
    xa = np.zeros(n + m)
    Pa = np.zeros((n + m, n + m))
    Pa[:n, :n] = Pt
    Pa[n:, n:] = Pb
    tmp, tmpV = np.zeros((n, n)), np.zeros((n, m))
    Kt, S, Kb, hP, SPb = np.zeros(n), np.zeros(m), np.zeros(m), np.zeros(n), np.zeros(m)
    for _ in range(50):
        u = 0.1 * rng.standard_normal(n)
        x_true = A @ x_true + B @ b_true + u + rng.multivariate_normal(np.zeros(n), Q)
        z = H @ x_true + D @ b_true + rng.multivariate_normal(np.zeros(p), R)
        xh[:] = A @ xh + B @ b + u
        nk.propagate_linear(xh, Pt, V, A, Q, B, tmp, tmpV)
        for i in range(p):
            r = z[i] - H[i] @ xh - D[i] @ b
            nk.update_scalar(xh, Pt, V, b, Pb, r, H[i], j_of_meas[i], R[i, i], Kt, S, Kb, hP, SPb)
        ts.augmented_step(xa, Pa, A, B, u, Q, z, H, D, R)
        np.testing.assert_allclose(xh, xa[:n], rtol=1e-8, atol=1e-9)
        np.testing.assert_allclose(b, xa[n:], rtol=1e-8, atol=1e-9)
        np.testing.assert_allclose(Pt + V @ Pb @ V.T, Pa[:n, :n], rtol=1e-8, atol=1e-9)
        np.testing.assert_allclose(Pb, Pa[n:, n:], rtol=1e-8, atol=1e-9)
        # each output's prediction variance, h P̃ hᵀ + S P_b Sᵀ, is [H D] P_a [H D]ᵀ
        for i in range(p):
            hd = np.concatenate([H[i], D[i]])
            p_yy = nk.predicted_var(H[i], j_of_meas[i], Pt, V, Pb, S)
            assert p_yy == pytest.approx(hd @ Pa @ hd, rel=1e-8)
