"""The no-fail filter's process and measurement models (numba kernels).

State (users' guide Table 1, NX = 11), runway frame: position r = (x, y, z), velocity
v = (ẋ, ẏ, ż), Euler angles (φ, θ, ψ) and the horizontal wind (w_x, w_y). Inputs (NU1 = 6):
the specific force f and the body rates ω measured by the accelerometers and rate gyros.

.. math::

    \\dot r = v, \\qquad \\dot v = C_{nb}(\\phi, \\theta, \\psi)\\, f + g\\, e_z, \\qquad
    \\dot{(\\phi, \\theta, \\psi)} = E(\\phi, \\theta)\\, \\omega, \\qquad \\dot w = 0,

the strapdown navigation equations on the flat runway tangent plane (the truth aircraft
uses the same frame, finds/aircraft/kernels.py). Measurements (NYMAX = 8, Table 1 order):
MLS azimuth, elevation (planar angles seen from their antennas, as
:func:`finds.environment.mls.angles`), DME range (slant range from the azimuth antenna),
true airspeed |v − w| with the vertical wind taken as zero, the Euler angles, and the
height above the runway of the lower of the body points (x_b, ±y_b, z_b) in ``geo[G_RA:]``
(the radar altimeter reads the main gear, as the truth's sensor does).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from finds.aircraft.kernels import dcm_body_from_runway

NX = 11
NU = 6
NY = 8
# state indices
X, Y, Z, VX, VY, VZ, PHI, THE, PSI, WX, WY = range(NX)
# measurement indices (Table 1, "NF filter measurements")
Y_AZ, Y_EL, Y_RNG, Y_IAS, Y_PHI, Y_THE, Y_PSI, Y_RA = range(NY)

# geometry array: azimuth/DME antenna (3), elevation antenna (3), RA antenna in body axes (3)
G_AZ, G_EL, G_RA = 0, 3, 6
N_GEO = 9


@njit(cache=True)
def dcm_runway_from_body(phi: float, theta: float, psi: float, C: np.ndarray) -> None:
    """C (3x3, in place) with v_runway = C @ v_body: the transpose of the aircraft's
    3-2-1 direction-cosine matrix (:func:`finds.aircraft.kernels.dcm_body_from_runway`)."""
    dcm_body_from_runway(phi, theta, psi, C)
    for i in range(3):
        for k in range(i + 1, 3):
            C[i, k], C[k, i] = C[k, i], C[i, k]


@njit(cache=True)
def dynamics(x: np.ndarray, u: np.ndarray, g: float, xdot: np.ndarray, C: np.ndarray) -> None:
    """ẋ = f(x, u) in place; u = (f_x, f_y, f_z, p, q, r)."""
    dcm_runway_from_body(x[PHI], x[THE], x[PSI], C)
    xdot[X] = x[VX]
    xdot[Y] = x[VY]
    xdot[Z] = x[VZ]
    for i in range(3):
        xdot[VX + i] = C[i, 0] * u[0] + C[i, 1] * u[1] + C[i, 2] * u[2]
    xdot[VZ] += g
    sf, cf = math.sin(x[PHI]), math.cos(x[PHI])
    tt, ct = math.tan(x[THE]), math.cos(x[THE])
    p, q, r = u[3], u[4], u[5]
    xdot[PHI] = p + (q * sf + r * cf) * tt
    xdot[THE] = q * cf - r * sf
    xdot[PSI] = (q * sf + r * cf) / ct
    xdot[WX] = 0.0
    xdot[WY] = 0.0


@njit(cache=True)
def jacobians(x: np.ndarray, u: np.ndarray, F: np.ndarray, G: np.ndarray) -> None:
    """F = ∂f/∂x (NX×NX) and G = ∂f/∂u (NX×NU), in place (analytic)."""
    F[:, :] = 0.0
    G[:, :] = 0.0
    phi, theta, psi = x[PHI], x[THE], x[PSI]
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    fx, fy, fz = u[0], u[1], u[2]
    q, r = u[4], u[5]  # the roll rate p enters only through G
    F[X, VX] = 1.0
    F[Y, VY] = 1.0
    F[Z, VZ] = 1.0
    # C columns: c0 = (ct cp, ct sp, -st); c1 = (sf st cp - cf sp, sf st sp + cf cp, sf ct);
    # c2 = (cf st cp + sf sp, cf st sp - sf cp, cf ct); v̇ = c0 fx + c1 fy + c2 fz
    # ∂/∂φ: c1' = (cf st cp + sf sp, cf st sp - sf cp, cf ct) = c2; c2' = -c1
    c1 = (sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct)
    c2 = (cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct)
    for i in range(3):
        F[VX + i, PHI] = c2[i] * fy - c1[i] * fz
    # ∂/∂θ: c0' = (-st cp, -st sp, -ct); c1' = sf (ct cp, ct sp, -st); c2' = cf (ct cp, ct sp, -st)
    d0 = (-st * cp, -st * sp, -ct)
    e = (ct * cp, ct * sp, -st)
    for i in range(3):
        F[VX + i, THE] = d0[i] * fx + sf * e[i] * fy + cf * e[i] * fz
    # ∂/∂ψ: each column (a, b, c) → (-b, a, 0)
    c0 = (ct * cp, ct * sp, -st)
    F[VX, PSI] = -(c0[1] * fx + c1[1] * fy + c2[1] * fz)
    F[VY, PSI] = c0[0] * fx + c1[0] * fy + c2[0] * fz
    F[VZ, PSI] = 0.0
    for i in range(3):
        G[VX + i, 0] = c0[i]
        G[VX + i, 1] = c1[i]
        G[VX + i, 2] = c2[i]
    tt = st / ct
    sec2 = 1.0 / (ct * ct)
    F[PHI, PHI] = (q * cf - r * sf) * tt
    F[PHI, THE] = (q * sf + r * cf) * sec2
    F[THE, PHI] = -q * sf - r * cf
    F[PSI, PHI] = (q * cf - r * sf) / ct
    F[PSI, THE] = (q * sf + r * cf) * st * sec2
    G[PHI, 3] = 1.0
    G[PHI, 4] = sf * tt
    G[PHI, 5] = cf * tt
    G[THE, 4] = cf
    G[THE, 5] = -sf
    G[PSI, 4] = sf / ct
    G[PSI, 5] = cf / ct


@njit(cache=True)
def measure(x: np.ndarray, geo: np.ndarray, y: np.ndarray, C: np.ndarray) -> None:
    """y = h(x) in place (Table 1 order; angles in rad, lengths in m)."""
    ax, ay, az = geo[G_AZ], geo[G_AZ + 1], geo[G_AZ + 2]
    dx, dy, dz = ax - x[X], x[Y] - ay, az - x[Z]
    horiz = math.sqrt(dx * dx + dy * dy)
    y[Y_AZ] = math.atan2(dy, dx)
    y[Y_RNG] = math.sqrt(horiz * horiz + dz * dz)
    ex, ey, ez = geo[G_EL] - x[X], x[Y] - geo[G_EL + 1], geo[G_EL + 2] - x[Z]
    y[Y_EL] = math.atan2(ez, math.sqrt(ex * ex + ey * ey))
    ux, uy = x[VX] - x[WX], x[VY] - x[WY]
    y[Y_IAS] = math.sqrt(ux * ux + uy * uy + x[VZ] * x[VZ])
    y[Y_PHI] = x[PHI]
    y[Y_THE] = x[THE]
    y[Y_PSI] = x[PSI]
    dcm_runway_from_body(x[PHI], x[THE], x[PSI], C)
    # the lower of the two points (xb, ±yb, zb): the radar altimeter reads the main gear
    zr = x[Z] + C[2, 0] * geo[G_RA] + abs(C[2, 1]) * geo[G_RA + 1] + C[2, 2] * geo[G_RA + 2]
    y[Y_RA] = -zr


@njit(cache=True)
def measure_jacobian(x: np.ndarray, geo: np.ndarray, H: np.ndarray) -> None:
    """H = ∂h/∂x (NY×NX) in place (analytic)."""
    H[:, :] = 0.0
    ax, ay, az = geo[G_AZ], geo[G_AZ + 1], geo[G_AZ + 2]
    dx, dy, dz = ax - x[X], x[Y] - ay, az - x[Z]
    h2 = dx * dx + dy * dy
    # azimuth = atan2(dy, dx), d(dx)/dX = -1, d(dy)/dY = +1
    H[Y_AZ, X] = dy / h2
    H[Y_AZ, Y] = dx / h2
    rng = math.sqrt(h2 + dz * dz)
    H[Y_RNG, X] = -dx / rng
    H[Y_RNG, Y] = dy / rng
    H[Y_RNG, Z] = -dz / rng
    ex, ey, ez = geo[G_EL] - x[X], x[Y] - geo[G_EL + 1], geo[G_EL + 2] - x[Z]
    e2 = ex * ex + ey * ey
    eh = math.sqrt(e2)
    s2 = e2 + ez * ez
    # el = atan2(ez, eh): d/d(ez) = eh/s2, d/d(eh) = -ez/s2; eh depends on X (−ex/eh), Y (ey/eh)
    H[Y_EL, X] = (-ez / s2) * (-ex / eh)
    H[Y_EL, Y] = (-ez / s2) * (ey / eh)
    H[Y_EL, Z] = -eh / s2
    ux, uy, uz = x[VX] - x[WX], x[VY] - x[WY], x[VZ]
    V = math.sqrt(ux * ux + uy * uy + uz * uz)
    H[Y_IAS, VX] = ux / V
    H[Y_IAS, VY] = uy / V
    H[Y_IAS, VZ] = uz / V
    H[Y_IAS, WX] = -ux / V
    H[Y_IAS, WY] = -uy / V
    H[Y_PHI, PHI] = 1.0
    H[Y_THE, THE] = 1.0
    H[Y_PSI, PSI] = 1.0
    # RA: -(z + row 2 of C_runway<-body · r_ra)
    phi, theta = x[PHI], x[THE]
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    rx, ry, rz = geo[G_RA], geo[G_RA + 1], geo[G_RA + 2]
    if sf < 0.0:  # the lower point is at -yb
        ry = -ry
    H[Y_RA, Z] = -1.0
    # row 2: (-st, sf ct, cf ct)
    H[Y_RA, PHI] = -(cf * ct * ry - sf * ct * rz)
    H[Y_RA, THE] = -(-ct * rx - sf * st * ry - cf * st * rz)
