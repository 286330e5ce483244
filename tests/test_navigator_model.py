"""The no-fail filter's models: analytic Jacobians against finite differences, and the
strapdown equations against the truth aircraft's own kinematics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from finds.aircraft import kernels as ak
from finds.aircraft.model import (
    AUX_FX,
    N_AUX,
    N_CONTROL,
    N_STATE,
    SP,
    SPHI,
    SPSI,
    SQ,
    SR,
    STHE,
    SU,
    SW,
    SX,
    SZ,
    UE,
    UT,
    aircraft_params,
)
from finds.config import AircraftConfig
from finds.environment import mls
from finds.navigator import model as nm
from finds.units import DEG, G0, KT

GEO = np.concatenate([mls.default_geometry()[:6], [-0.6, 2.6, 2.9]])  # antennas + main gear


def _fd_jacobian(fun, x, eps=1e-4):
    y0 = fun(x)
    J = np.zeros((y0.size, x.size))
    for j in range(x.size):
        dx = np.zeros_like(x)
        dx[j] = eps
        J[:, j] = (fun(x + dx) - fun(x - dx)) / (2 * dx[j])
    return J


states = st.tuples(
    st.floats(-8000, -500),
    st.floats(-3000, 3000),
    st.floats(-900, -20),
    st.floats(40, 80),
    st.floats(-20, 20),
    st.floats(-5, 5),
    st.floats(-0.5, 0.5),
    st.floats(-0.3, 0.3),
    st.floats(-math.pi, math.pi),
    st.floats(-15, 15),
    st.floats(-15, 15),
).map(np.array)
inputs = st.tuples(
    st.floats(-3, 3),
    st.floats(-3, 3),
    st.floats(-12, -7),
    st.floats(-0.3, 0.3),
    st.floats(-0.3, 0.3),
    st.floats(-0.3, 0.3),
).map(np.array)


@settings(deadline=None, max_examples=100)
@given(states, inputs)
def test_process_jacobians(x, u):
    C = np.zeros((3, 3))

    def f_of_x(xx):
        out = np.zeros(nm.NX)
        nm.dynamics(xx, u, G0, out, C)
        return out

    def f_of_u(uu):
        out = np.zeros(nm.NX)
        nm.dynamics(x, uu, G0, out, C)
        return out

    F = np.zeros((nm.NX, nm.NX))
    G = np.zeros((nm.NX, nm.NU))
    nm.jacobians(x, u, F, G)
    np.testing.assert_allclose(F, _fd_jacobian(f_of_x, x), atol=1e-5)
    np.testing.assert_allclose(G, _fd_jacobian(f_of_u, u), atol=1e-6)


@settings(deadline=None, max_examples=100)
@given(states)
def test_measurement_jacobian(x):
    # the radar altimeter reads the lower main gear: h has a kink at φ = 0
    assume(abs(x[nm.PHI]) > 1e-4)
    C = np.zeros((3, 3))

    def h(xx):
        y = np.zeros(nm.NY)
        nm.measure(xx, GEO, y, C)
        return y

    H = np.zeros((nm.NY, nm.NX))
    nm.measure_jacobian(x, GEO, H)
    np.testing.assert_allclose(H, _fd_jacobian(h, x), atol=1e-6, rtol=1e-5)


def test_measurements_equal_the_mls_geometry():
    x = np.zeros(nm.NX)
    x[:3] = (-3116.0, -9311.0, -807.0)
    y = np.zeros(nm.NY)
    nm.measure(x, GEO, y, np.zeros((3, 3)))
    g = mls.default_geometry()
    az, _, rng = mls.angles(g[0], g[1], g[2], *x[:3])
    _, el, _ = mls.angles(g[3], g[4], g[5], *x[:3])
    assert y[nm.Y_AZ] == pytest.approx(az, abs=1e-15)
    assert y[nm.Y_EL] == pytest.approx(el, abs=1e-15)
    assert y[nm.Y_RNG] == pytest.approx(rng, rel=1e-15)


def test_strapdown_equations_follow_the_truth_aircraft():
    """Integrating the navigator's dynamics with the truth aircraft's specific force and
    body rates reproduces its trajectory (RK4 on both, no wind): the two models agree."""
    prm = aircraft_params(AircraftConfig(weight_lb=80000.0))
    xt = np.zeros(N_STATE)
    v, alpha = 125.0 * KT, math.radians(5.0)
    xt[SZ] = -300.0
    xt[STHE] = alpha - math.radians(3.0)
    xt[SU], xt[SW] = v * math.cos(alpha), v * math.sin(alpha)
    xt[SP], xt[SQ], xt[SR] = 0.05, 0.02, -0.03  # a rolling, pitching, yawing start
    u = np.zeros(N_CONTROL)
    u[UE], u[UT] = 0.02, 30000.0
    work = np.zeros((6, N_STATE))
    aux = np.zeros(N_AUX)
    C3 = np.zeros((3, 3))
    F3, M3 = np.zeros(3), np.zeros(3)
    dt, n = 0.01, 1000

    def nav_state(s):
        C = np.zeros((3, 3))
        ak.dcm_body_from_runway(s[SPHI], s[STHE], s[SPSI], C)
        vr = C.T @ s[SU : SW + 1]
        return np.array([*s[SX : SZ + 1], *vr, s[SPHI], s[STHE], s[SPSI], 0.0, 0.0])

    xn = nav_state(xt)
    C = np.zeros((3, 3))
    for _ in range(n):
        # inputs held over the step at their values at the step start (both models see them)
        dx = np.zeros(N_STATE)
        ak.derivatives(xt, u, np.zeros(3), 0.0, prm, dx, aux, C3, F3, M3)
        inp = np.array([aux[AUX_FX], aux[AUX_FX + 1], aux[AUX_FX + 2], xt[SP], xt[SQ], xt[SR]])
        ak.rk4_step(xt, u, np.zeros(3), 0.0, prm, dt, work, aux, C3, F3, M3)
        k = []
        for c in (0.0, 0.5, 0.5, 1.0):
            xs = xn + (c * dt * k[-1] if k else 0.0)
            out = np.zeros(nm.NX)
            nm.dynamics(xs, inp, G0, out, C)
            k.append(out)
        xn = xn + dt / 6 * (k[0] + 2 * k[1] + 2 * k[2] + k[3])
    truth = nav_state(xt)
    # inputs held constant over each step differ from the truth's continuous ones by O(dt)
    np.testing.assert_allclose(xn[:3], truth[:3], atol=0.5)  # metres after 10 s
    np.testing.assert_allclose(xn[3:6], truth[3:6], atol=0.1)  # m/s
    np.testing.assert_allclose(xn[6:9], truth[6:9], atol=2e-3)  # rad


@pytest.mark.parametrize("roll_deg", [-7.0, 0.0, 4.0])
def test_radar_altimeter_reads_the_lower_main_gear(roll_deg):
    """The filter's RA model is the truth sensor's: the lower of the two main-gear points."""
    from finds.aircraft.model import P

    prm = aircraft_params(AircraftConfig())
    geo = np.concatenate(
        [mls.default_geometry()[:6], [prm[P["x_main"]], prm[P["y_main"]], prm[P["z_gear"]]]]
    )
    x = np.zeros(nm.NX)
    x[nm.Z], x[nm.PHI], x[nm.THE], x[nm.PSI] = -12.0, roll_deg * DEG, 3.0 * DEG, 0.4
    y = np.zeros(nm.NY)
    C = np.zeros((3, 3))
    nm.measure(x, geo, y, C)
    xs = np.zeros(N_STATE)
    xs[SZ], xs[SPHI], xs[STHE], xs[SPSI] = x[nm.Z], x[nm.PHI], x[nm.THE], x[nm.PSI]
    Cb = np.zeros((3, 3))
    ak.dcm_body_from_runway(xs[SPHI], xs[STHE], xs[SPSI], Cb)
    assert y[nm.Y_RA] == pytest.approx(ak.main_gear_height(xs, Cb, prm), abs=1e-12)
