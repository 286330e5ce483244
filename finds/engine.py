"""The tick loop: truth aircraft, winds, guidance and control, events and history.

:func:`fly` is the plumbing (config → arrays → kernel → :class:`~finds.result.RunResult`);
:func:`_fly_kernel` is the numba loop. Each tick of ``program.dt_s``:

1. winds at the aircraft (steady + shear + Dryden gusts),
2. where the aircraft is on the path, the autoland mode logic and its events,
3. the control laws (guidance reads the true state: FINDS IEST = 0),
4. the history sample every NTICK ticks,
5. one RK4 step of the six-degree-of-freedom equations with the controls held,
6. every sensor replica's measurement of the tick's state (users' guide eqs. 1-17,
   :mod:`finds.sensors`): the specific force is the RK4 step's first stage, so the
   sensors read exactly the state and controls of the tick; failure onsets (event 14)
   and repairs (event 24). Nothing here feeds back: guidance reads the truth.

Autoland sequence (heights are main-gear heights above the runway unless stated):
waypoint path → MLS turn-on (coverage; NEWPTH/KPATH path update) → glideslope capture
(beam deviation within :data:`GS_CAPTURE_DEG`) → GS capture + 10 s → LOC on course (on the
final leg, cross-track and its rate small) → begin decrab at :data:`DECRAB_HEIGHT_FT` →
RA turn-on (the radar altimeter's coverage height) → CAT II decision height (100 ft) →
exponential flare from :data:`FLARE_HEIGHT_FT` → touchdown (first main-gear load) →
rollout on the centreline with spoilers and brakes until :data:`ROLLOUT_EXIT_SPEED_KT`
(end run), or a lateral excursion beyond YSTOP.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

from finds.aircraft import kernels as ak
from finds.aircraft.model import (
    AUX_FX,
    AUX_FY,
    AUX_FZ,
    AUX_NNOSE,
    N_AUX,
    N_CONTROL,
    N_STATE,
    SP,
    SPHI,
    SPSI,
    SQ,
    SR,
    STHE,
    STHR,
    SU,
    SV,
    SW,
    SX,
    SY,
    SZ,
    UA,
    UBRK,
    UE,
    UNW,
    UR,
    USPL,
    UT,
    P,
    aircraft_params,
)
from finds.channels import (
    CH,
    N_NAV_KERNEL_CHANNELS,
    N_TRUTH_CHANNELS,
    NAV_BIAS,
    NAV_ERROR,
    NAV_EST,
    NAV_INPUT,
    NAV_NEES,
    NAV_NIS,
    NAV_NIS_DOF,
    NAV_OUTPUT,
    NAV_RESIDUAL,
    NAV_SD,
)
from finds.config import FindsConfig
from finds.environment import mls
from finds.environment import model as wind_model
from finds.environment.kernels import gust_step, steady_wind_at
from finds.events import DESC, MAX_EVENTS, N_DESCRIPTORS, Event, new_buffer
from finds.geo import height_above_sphere_nb, latlon_to_runway
from finds.guidance import autopilot as ap
from finds.guidance import path
from finds.guidance.autopilot import G
from finds.guidance.route import build_route
from finds.navigator import detect as dt_mod
from finds.navigator import kernels as nk
from finds.navigator import model as nm
from finds.navigator import setup as ns
from finds.result import NavigatorRecord, RunResult, SensorRecord
from finds.sensors import kernels as sk
from finds.sensors import model as sensor_model
from finds.units import DEG, FT, KT, LB

_P_GRAVITY = P["gravity"]
_P_MASS_KG = P["mass_kg"]
_P_RHO = P["rho"]
_P_THRUST_IDLE = P["thrust_idle"]
_P_THRUST_MAX = P["thrust_max"]
_P_X_MAIN = P["x_main"]
_P_Y_MAIN = P["y_main"]
_P_Z_GEAR = P["z_gear"]
_G_DE_MAX = G["de_max"]
_G_HDOT_MAX = G["hdot_max"]
_G_K_H = G["k_h"]
_G_K_V = G["k_v"]
_G_FLARE_K_HDOT = G["flare_k_hdot"]
_G_FLARE_KI_HDOT = G["flare_ki_hdot"]
_G_FLARE_K_HDDOT = G["flare_k_hddot"]
_G_FLARE_PITCH_FACTOR = G["flare_pitch_factor"]
_G_FLARE_K_GUST = G["flare_k_gust"]
_G_FLARE_V_REF_TAU = G["flare_v_ref_tau"]
_G_DECRAB_K_Y = G["decrab_k_y"]
_G_DECRAB_K_YDOT = G["decrab_k_ydot"]
_G_DECRAB_KI_Y = G["decrab_ki_y"]
_G_DECRAB_BANK_MAX = G["decrab_bank_max"]
_G_DECRAB_RATE = G["decrab_rate"]
_G_KI_PSI = G["ki_psi"]
_G_DR_MAX = G["dr_max"]
_G_K_VDOT = G["k_vdot"]
_G_KI_GAMMA = G["ki_gamma"]
_G_KI_THETA = G["ki_theta"]
_G_KI_V = G["ki_v"]
_G_QBAR_REF = G["qbar_ref"]
_G_THETA_MAX = G["theta_max"]
_G_THETA_MIN = G["theta_min"]
_DESC_AIRSPEED_ERROR_MPS = DESC["airspeed_error_mps"]
_DESC_AIRSPEED_MPS = DESC["airspeed_mps"]
_DESC_CRAB_DEG = DESC["crab_deg"]
_DESC_CROSS_TRACK_M = DESC["cross_track_m"]
_DESC_CROSS_TRACK_RATE_MPS = DESC["cross_track_rate_mps"]
_DESC_GPIP_DISTANCE_M = DESC["gpip_distance_m"]
_DESC_GROUND_SPEED_MPS = DESC["ground_speed_mps"]
_DESC_HEIGHT_M = DESC["height_m"]
_DESC_MLS_AZIMUTH_DEG = DESC["mls_azimuth_deg"]
_DESC_MLS_ELEVATION_DEG = DESC["mls_elevation_deg"]
_DESC_MLS_RANGE_M = DESC["mls_range_m"]
_DESC_PITCH_DEG = DESC["pitch_deg"]
_DESC_ROLL_DEG = DESC["roll_deg"]
_DESC_SINK_RATE_MPS = DESC["sink_rate_mps"]
_DESC_VERTICAL_TRACK_M = DESC["vertical_track_m"]
_DESC_WIND_X_MPS = DESC["wind_x_mps"]
_DESC_WIND_Y_MPS = DESC["wind_y_mps"]
_DESC_X_M = DESC["x_m"]
_DESC_Y_M = DESC["y_m"]
_DESC_YAW_DEG = DESC["yaw_deg"]
_DESC_Z_M = DESC["z_m"]

_EV_BEGIN_RUN = int(Event.BEGIN_RUN)
_EV_END_RUN = int(Event.END_RUN)
_EV_MLS_TURN_ON = int(Event.MLS_TURN_ON)
_EV_RA_TURN_ON = int(Event.RA_TURN_ON)
_EV_GS_CAPTURE = int(Event.GS_CAPTURE)
_EV_GS_CAPTURE_PLUS_10 = int(Event.GS_CAPTURE_PLUS_10)
_EV_LOC_ON_COURSE = int(Event.LOC_ON_COURSE)
_EV_BEGIN_DECRAB = int(Event.BEGIN_DECRAB)
_EV_BEGIN_FLARE = int(Event.BEGIN_FLARE)
_EV_CAT_II_DH = int(Event.CAT_II_DH)
_EV_LOCALIZER_CAPTURE = int(Event.LOCALIZER_CAPTURE)
_EV_TOUCHDOWN = int(Event.TOUCHDOWN)
_EV_FAILURE_ONSET = int(Event.FAILURE_ONSET)
_EV_FAILURE_END = int(Event.FAILURE_END)

NX_NAV = nm.NX
NF_NAV = nk.NF
# history units of the navigator's states and of Table 1's sensor types (SI → deg)
_NAV_STATE_OUT = np.array([1.0] * 6 + [1.0 / DEG] * 3 + [1.0] * 2)
_NAV_TYPE_OUT = np.array([1.0] * 3 + [1.0 / DEG] * 5 + [1.0, 1.0] + [1.0 / DEG] * 3 + [1.0])
_EV_FILTER_ON = int(Event.FILTER_DETECTOR_TURN_ON)
_EV_SINGULAR_DETECTION = int(Event.SINGULAR_DETECTION)
_EV_MULTIPLE_DETECTION = int(Event.MULTIPLE_DETECTION)
_EV_FILTER_COLLAPSED = int(Event.FILTER_COLLAPSED)
_EV_SENSOR_HEALED = int(Event.SENSOR_HEALED)
_EV_FILTER_EXPANDED = int(Event.FILTER_EXPANDED)
_DESC_FAILURE_LEVEL = DESC["failure_level"]
_DESC_FAILURE_LEVEL_SD = DESC["failure_level_sd"]
_EV_DIVERGENT = int(Event.FILTER_DIVERGENT)
_EV_ABORT = int(Event.MISSION_ABORT)

# --- autoland mode constants (TCV-style; docs/truth-flight.md) -------------------------
GS_CAPTURE_DEG = 0.2  # glideslope capture when the beam deviation is within this angle
LOC_ON_COURSE_M = 15.0  # |cross-track| on the final leg for "LOC on course"
LOC_ON_COURSE_RATE_MPS = 1.5  # |cross-track rate| for "LOC on course"
LOC_ALIGNED_DEG = 0.5  # a final leg within this of the runway heading ...
LOC_ALIGNED_M = 5.0  # ... and ending this close to the centreline is the localizer course
LOC_CAPTURE_DEG = 10.0  # otherwise capture the localizer inside its ±10° front-course sector
DECRAB_HEIGHT_FT = 150.0
CAT2_DH_FT = 100.0
FLARE_HEIGHT_FT = 50.0
FLARE_TOUCHDOWN_SINK_FPS = 2.0  # the exponential flare's asymptotic sink rate
RETARD_HEIGHT_FT = 30.0
RETARD_TIME_S = 4.0
ROLLOUT_EXIT_SPEED_KT = 20.0
BRAKE_LEVEL = 0.5
DEROTATION_RATE_DPS = 3.0  # nose lowering after main-gear touchdown

# status codes returned by the kernel
ST_RUNNING, ST_LANDED, ST_STOPPED, ST_EXCURSION, ST_DIVERGED, ST_ABORTED = 0, 1, 2, 3, 4, 5
STATUS_NAMES = {
    ST_LANDED: "landed",
    ST_STOPPED: "stopped",
    ST_EXCURSION: "excursion",
    ST_DIVERGED: "diverged",
    ST_ABORTED: "aborted",
}

# scalar inputs of the kernel
(
    I_DT,
    I_TSTOP,
    I_YSTOP,
    I_NTICK,
    I_ORIGIN_H,
    I_RADIUS,
    I_GPIP,
    I_LOCRAN,
    I_GS,
    I_METHOD,
    I_NEWPATH,
    I_TANLIM,
    I_THETA_TRIM,
    I_DE_TRIM,
    I_T_TRIM,
    I_RA_HEIGHT_FT,
) = range(16)
N_SCALARS = 16

# per-tick observation vector = the event descriptors (finds.events.DESCRIPTORS)
_X, _Y, _Z = _DESC_X_M, _DESC_Y_M, _DESC_Z_M


@njit(cache=True)
def _emit(
    n: int, t: float, code: int, i1: int, obs: np.ndarray, ev_t, ev_code, ev_ints, ev_f
) -> int:
    if n >= ev_t.shape[0]:
        return n
    ev_t[n] = t
    ev_code[n] = code
    ev_ints[n, 0] = i1
    ev_ints[n, 1] = 0
    ev_ints[n, 2] = 0
    for i in range(obs.shape[0]):
        ev_f[n, i] = obs[i]
    return n + 1


@njit(cache=True)
def _emit_sensor(
    n: int, t: float, code: int, i1: int, i2: int, i3: int, obs, ev_t, ev_code, ev_ints, ev_f
) -> int:
    n2 = _emit(n, t, code, i1, obs, ev_t, ev_code, ev_ints, ev_f)
    if n2 > n:
        ev_ints[n, 1] = i2
        ev_ints[n, 2] = i3
    return n2


@njit(cache=True)
def _sensor_tick(
    step: int,
    t: float,
    x: np.ndarray,
    aux: np.ndarray,
    vair: float,
    h_gear: float,
    az: float,
    el_at_az: float,
    az_at_el: float,
    el: float,
    rng: float,
    mls_geo: np.ndarray,
    ra_height_ft: float,
    truth: np.ndarray,
    covered: np.ndarray,
    ch_i: np.ndarray,
    ch_f: np.ndarray,
    ch_key: np.ndarray,
    gm_state: np.ndarray,
    fl_i: np.ndarray,
    fl_f: np.ndarray,
    fl_state: np.ndarray,
    meas: np.ndarray,
    valid: np.ndarray,
    to_unit: np.ndarray,
    hrow: int,
    sens_hist: np.ndarray,
    n_ev: int,
    obs: np.ndarray,
    ev_t: np.ndarray,
    ev_code: np.ndarray,
    ev_ints: np.ndarray,
    ev_f: np.ndarray,
) -> int:
    """Failure onsets/repairs as events, every channel's measurement of state ``x`` (with
    ``aux`` the specific force at x), and the measurement-error history row ``hrow``."""
    for f in range(fl_i.shape[0]):
        c = fl_i[f, sk.FI_CHANNEL]
        if fl_state[f] == 0 and t >= fl_f[f, sk.FF_ONSET]:
            fl_state[f] = 1
            n_ev = _emit_sensor(
                n_ev, t, _EV_FAILURE_ONSET, fl_i[f, sk.FI_MODE], ch_i[c, sk.CI_TYPE],
                ch_i[c, sk.CI_REPLICA], obs, ev_t, ev_code, ev_ints, ev_f,
            )  # fmt: skip
        if fl_state[f] == 1 and t >= fl_f[f, sk.FF_END]:
            fl_state[f] = 2
            n_ev = _emit_sensor(
                n_ev, t, _EV_FAILURE_END, fl_i[f, sk.FI_MODE], ch_i[c, sk.CI_TYPE],
                ch_i[c, sk.CI_REPLICA], obs, ev_t, ev_code, ev_ints, ev_f,
            )  # fmt: skip
    if ch_i.shape[0] == 0:
        return n_ev
    truth[1] = aux[AUX_FX]
    truth[2] = aux[AUX_FY]
    truth[3] = aux[AUX_FZ]
    truth[4] = x[SP]
    truth[5] = x[SQ]
    truth[6] = x[SR]
    truth[7] = az
    truth[8] = el
    truth[9] = rng
    truth[10] = vair
    truth[11] = x[SPHI]
    truth[12] = x[STHE]
    truth[13] = path.wrap_pi(x[SPSI])
    truth[14] = h_gear
    # coverage from the angles the tick already has (mls.in_coverage's tests)
    g = mls_geo
    covered[7] = mls.covered_at(g, mls.AZ_X, mls.AZ_RMIN, x[SX], az, el_at_az)
    covered[8] = mls.covered_at(g, mls.EL_X, mls.EL_RMIN, x[SX], az_at_el, el)
    covered[9] = mls.covered_at(g, mls.AZ_X, mls.RN_RMIN, x[SX], az, el_at_az)
    covered[14] = h_gear / 0.3048 <= ra_height_ft
    sk.sense(step, t, truth, covered, ch_i, ch_f, ch_key, gm_state, fl_i, fl_f, meas, valid)
    if hrow >= 0:
        for c in range(ch_i.shape[0]):
            if valid[c]:
                sens_hist[hrow, 2 * c] = meas[c] * to_unit[c]
                sens_hist[hrow, 2 * c + 1] = (meas[c] - truth[ch_i[c, sk.CI_TYPE]]) * to_unit[c]
            else:
                sens_hist[hrow, 2 * c] = np.nan
                sens_hist[hrow, 2 * c + 1] = np.nan
    return n_ev


@njit(cache=True)
def _guidance_view(xh, b, bias_type, u_meas, z, z_valid, prm, origin_h, radius_e, xg, C):
    """Guidance quantities from the filter (IEST=1): position, velocity, attitude, the
    bias-corrected body rates, heights (the radar altimeter's reading where it measures),
    air data from the estimated wind, and the lateral specific force."""
    xg[SX] = xh[nm.X]
    xg[SY] = xh[nm.Y]
    xg[SZ] = xh[nm.Z]
    xg[SPHI] = xh[nm.PHI]
    xg[STHE] = xh[nm.THE]
    xg[SPSI] = xh[nm.PSI]
    xg[SP] = u_meas[3]
    xg[SQ] = u_meas[4]
    xg[SR] = u_meas[5]
    f_y = u_meas[1]
    for j in range(b.shape[0]):
        i, c = nk.input_coupling(bias_type[j], u_meas)
        if i == 3:
            xg[SP] -= c * b[j]
        elif i == 4:
            xg[SQ] -= c * b[j]
        elif i == 5:
            xg[SR] -= c * b[j]
        elif i == 1:
            f_y -= c * b[j]
    vx, vy, vz = xh[nm.VX], xh[nm.VY], xh[nm.VZ]
    vg = math.sqrt(vx * vx + vy * vy)
    chi = math.atan2(vy, vx)
    h_cg = height_above_sphere_nb(xh[nm.X], xh[nm.Y], xh[nm.Z], origin_h, radius_e)
    ak.dcm_body_from_runway(xh[nm.PHI], xh[nm.THE], xh[nm.PSI], C)
    if z_valid[nm.Y_RA]:
        h_gear = z[nm.Y_RA]
    else:
        h_gear = -(xh[nm.Z] + C[0, 2] * prm[_P_X_MAIN] + C[2, 2] * prm[_P_Z_GEAR])
    ax, ay = vx - xh[nm.WX], vy - xh[nm.WY]
    vair = math.sqrt(ax * ax + ay * ay + vz * vz)
    v_body = C[1, 0] * ax + C[1, 1] * ay + C[1, 2] * vz
    beta = math.asin(max(-1.0, min(1.0, v_body / max(vair, 1.0))))
    return vx, vy, vz, vg, chi, h_cg, h_gear, vair, beta, f_y


@njit(cache=True)
def _navigator_tick(
    start: bool,
    dt: float,
    g0: float,
    truth_nav: np.ndarray,
    meas: np.ndarray,
    valid: np.ndarray,
    healthy: np.ndarray,
    ch_type: np.ndarray,
    ch_rep: np.ndarray,
    active_input: np.ndarray,
    nav_prm: np.ndarray,
    bias_type: np.ndarray,
    bias_var: np.ndarray,
    geo: np.ndarray,
    xh: np.ndarray,
    Pt: np.ndarray,
    V: np.ndarray,
    b: np.ndarray,
    Pb: np.ndarray,
    u_prev: np.ndarray,
    u_now: np.ndarray,
    u_mid: np.ndarray,
    z: np.ndarray,
    z_valid: np.ndarray,
    n_used: np.ndarray,
    r_var: np.ndarray,
    yhat: np.ndarray,
    gm_q: np.ndarray,
    ws: np.ndarray,
    wsV: np.ndarray,
    Cn: np.ndarray,
    input_comp: np.ndarray,
) -> int:
    """The no-fail filter's prediction for this tick: gather the inputs and the averaged
    measurements, propagate, predict the measurements and set their variances. Returns 0,
    or -1 when an input sample is missing (:func:`_navigator_correct` then does not run)."""
    ok = nk.gather(meas, valid, healthy, ch_type, ch_rep, active_input, u_now, z, z_valid, n_used)
    if not ok:
        return -1
    for i in range(6):  # an isolated input with no standby left, compensated as a bias
        u_now[i] -= input_comp[i]
    # the MLS noise states' driving variance for an average of n_used replicas
    for i in range(3):
        a = nav_prm[ns.N_GM_A + i]
        if n_used[i] > 0:
            gm_q[i] = (1.0 - a * a) * nav_prm[ns.N_GM_VAR + i] / n_used[i]
    if start:
        for i in range(NF_NAV):
            for k in range(NF_NAV):
                Pt[i, k] = 0.0
        for i in range(NX_NAV):
            xh[i] = truth_nav[i] + nav_prm[ns.N_INIT_ERR + i]
            Pt[i, i] = nav_prm[ns.N_P0 + i] ** 2
        for i in range(3):
            xh[NX_NAV + i] = 0.0
            Pt[NX_NAV + i, NX_NAV + i] = nav_prm[ns.N_GM_VAR + i] / max(n_used[i], 1)
        for j in range(b.shape[0]):
            b[j] = 0.0
            for k in range(b.shape[0]):
                Pb[j, k] = bias_var[j] if j == k else 0.0
            for i in range(NF_NAV):
                V[i, j] = 0.0
    else:
        # trapezoidal rule: the mean of the input samples at both ends of the tick
        for i in range(6):
            u_mid[i] = 0.5 * (u_prev[i] + u_now[i])
        nk.nf_propagate(
            xh, Pt, V, b, u_mid, dt, g0, nav_prm[ns.N_INPUT_VAR : ns.N_INPUT_VAR + 6],
            nav_prm[ns.N_WIND_VAR : ns.N_WIND_VAR + 2], nav_prm[ns.N_GM_A : ns.N_GM_A + 3], gm_q,
            bias_type, ws, wsV, Cn,
        )  # fmt: skip
    for i in range(6):
        u_prev[i] = u_now[i]
    nm.measure(xh, geo, yhat, Cn)
    for i in range(3):
        yhat[i] += xh[NX_NAV + i]
    _measurement_setup(z_valid, z, n_used, yhat, nav_prm, r_var)
    return 0


@njit(cache=True)
def _measurement_setup(z_valid, z, n_used, yhat, nav_prm, r_var):
    """The measurements' variances for averages of ``n_used`` replicas, attitude only with
    IIMUF, the radar altimeter only below HRADAR."""
    for i in range(8):
        if z_valid[i]:
            r_var[i] = nav_prm[ns.N_MEAS_VAR + i] / n_used[i]
    if nav_prm[ns.N_IMU] < 0.5:
        z_valid[4] = False
        z_valid[5] = False
        z_valid[6] = False
    if z_valid[7] and z[7] > nav_prm[ns.N_HRADAR]:
        z_valid[7] = False
    # the airspeed's noise is multiplicative (SDMNAS): its σ follows the predicted speed
    ias_rel = nav_prm[ns.N_IAS_REL]
    if ias_rel > 0.0 and z_valid[3]:
        r_var[3] = (ias_rel * yhat[3]) ** 2 / n_used[3]


@njit(cache=True)
def _navigator_correct(
    start, truth_nav, xh, Pt, V, b, Pb, bias_type, u_mid, u_now, z, z_valid, r_var, geo,
    bias_of_meas, residual, residual_var, yhat, ws, wsb, Cn, gain_x, gain_b, nav_prm, hrow,
    nav_hist,
) -> int:  # fmt: skip
    """The filter's update with this tick's averaged measurements, its history row, and the
    divergence code (0 none, 1..4 as Table 5's event 20)."""
    nk.nf_update(
        xh, Pt, V, b, Pb, z, z_valid, r_var, geo, bias_of_meas, residual, residual_var, ws,
        wsb, Cn, gain_x, gain_b,
    )  # fmt: skip
    if hrow >= 0:
        _navigator_history(
            truth_nav, xh, Pt, V, b, Pb, bias_type, u_mid if not start else u_now, yhat,
            residual, residual_var, ws, hrow, nav_hist,
        )  # fmt: skip
    return nk.divergence(
        truth_nav, xh, nav_prm[ns.N_POSBND], nav_prm[ns.N_VELBND], nav_prm[ns.N_ANGBND]
    )


@njit(cache=True)
def _remove_failure_effect(nu, sl, h, xh, bh, sig_dx, sig_db):
    """The estimate less the failure's effect so far: ν̂ times hypothesis h's signature of
    onset slot ``sl`` (none when the decision had no signature, sl < 0)."""
    if sl < 0:
        return
    for i in range(xh.shape[0]):
        xh[i] -= nu * sig_dx[h, sl, i]
    for j in range(bh.shape[0]):
        bh[j] -= nu * sig_db[h, sl, j]


@njit(cache=True)
def _turn_on_hold(det_valid, healthy, ch_type, dstate, dt, nav_valid):
    """A replicated output still in its detectors' warm-up is not used by the filter: the
    turn-on test at its end (finds.navigator.detect) finds a failure already present
    before it reaches the estimate. A single replica has no warm-up."""
    warm = dt_mod.WARM_UP_S / dt
    for t in range(7, 15):
        n = 0
        for c in range(ch_type.shape[0]):
            if ch_type[c] == t and det_valid[c] and healthy[c]:
                n += 1
        if n < 2:
            continue
        for c in range(ch_type.shape[0]):
            if ch_type[c] == t and healthy[c] and dstate[c, dt_mod.D_OFFSET_N] < warm:
                nav_valid[c] = False


@njit(cache=True)
def _restart_signatures(sig_age, h):
    """After a reconfiguration the signatures of type h and of the inputs restart at the
    next window boundary: what they accumulated carried the failure now removed, and the
    inputs' hypotheses are the ones that explain any output's failure."""
    ramp = dt_mod.N_RAMP_HYP + h - 6 if h >= 6 else -1
    in_driven = dt_mod.N_INPUT_DRIVEN + h if h < 6 else -1
    for k in range(dt_mod.N_HYP):
        if k < 6 or k in (h, ramp, in_driven):
            for sl in range(sig_age.shape[1]):
                sig_age[k, sl] = -1


@njit(cache=True)
def _apply_detection(
    t, out, healthy, valid, ch_type, ch_rep, active_input, input_comp, xh, bh, Pb, V,
    bias_type, bias_var, u_now, dstate, wcount, icount, sig_dx, sig_db, sig_age, n_ev, obs,
    ev_t, ev_code, ev_ints, ev_f,
):  # fmt: skip
    """Act on a detector decision ``out``: isolation removes an output replica from the
    filter's average or replaces an active input (a healthy standby, else its bias is
    compensated), corrects the estimate by the failure's signature when it has one, and
    restarts the type's detectors (events 15, 18); healing readmits (events 17, 19)."""
    c = int(out[1])
    st = ch_type[c]
    h = st - 1
    nu = out[2]
    for k in range(ch_type.shape[0]):
        if ch_type[k] == st:
            wcount[k] = 0
            dstate[k, dt_mod.D_HAS_PREV] = 0.0
            dstate[k, dt_mod.D_HEAL_N] = 0.0
            dstate[k, dt_mod.D_HEAL_SUM] = 0.0
            dstate[k, dt_mod.D_HEAL_SQ] = 0.0
            dstate[k, dt_mod.D_HEAL_DD] = 0.0
            dstate[k, dt_mod.D_LIMITED] = 0.0
            dstate[k, dt_mod.D_SINCE] = 0.0
            if out[0] == 1.0 and out[4] == dt_mod.TURN_ON_SLOT:
                # a failure present at the turn-on: the offsets it entered restart (the
                # healthy replicas warm up again, the failed one's stays zero for healing)
                dstate[k, dt_mod.D_OFFSET] = 0.0
                dstate[k, dt_mod.D_OFFSET_N] = 0.0
    icount[h] = 0
    obs[_DESC_FAILURE_LEVEL] = nu * _NAV_TYPE_OUT[h]
    obs[_DESC_FAILURE_LEVEL_SD] = out[3] * _NAV_TYPE_OUT[h]
    if out[0] == 3.0:
        # a simultaneous failure: every replica of the MLS type leaves the filter
        for k in range(ch_type.shape[0]):
            if ch_type[k] == st:
                healthy[k] = False
        _restart_signatures(sig_age, h)
        _remove_failure_effect(nu, int(out[4]), h, xh, bh, sig_dx, sig_db)
        n_ev = _emit_sensor(
            n_ev, t, _EV_MULTIPLE_DETECTION, 0, st, 0, obs, ev_t, ev_code, ev_ints, ev_f
        )
        n_ev = _emit_sensor(
            n_ev, t, _EV_FILTER_COLLAPSED, 0, st, 0, obs, ev_t, ev_code, ev_ints, ev_f
        )
    elif out[0] == 1.0:
        healthy[c] = False
        # the signature's row: the type's step, or a single output's ramp (amplitude out[7])
        row = int(out[6]) if out[6] >= 0.0 else h
        in_row = dt_mod.N_INPUT_DRIVEN + h if st <= 6 else -1
        if in_row >= 0 and ch_rep[c] == active_input[h] and sig_age[in_row, 0] > 0:
            # the active input, replaced by a standby: the estimate less what the active
            # replica put into it against the standbys, whatever the failure's shape (a
            # step's signature times ν̂ does not fit a ramp or a scale factor)
            if out[4] >= 0.0:
                _remove_failure_effect(1.0, 0, in_row, xh, bh, sig_dx, sig_db)
        else:
            _remove_failure_effect(out[7], int(out[4]), row, xh, bh, sig_dx, sig_db)
        if out[5] != 0.0:
            # a dual output replica: its half of the average, through the filter so far
            row = dt_mod.N_STEP_HYP + h - 6
            for i in range(xh.shape[0]):
                xh[i] -= out[5] * sig_dx[row, 1, i]
            for j in range(bh.shape[0]):
                bh[j] -= out[5] * sig_db[row, 0, j]
            sig_age[row, 0] = -1
        if st <= 6 and ch_rep[c] == active_input[h]:
            standby = -1
            for k in range(ch_type.shape[0]):
                if ch_type[k] == st and healthy[k] and valid[k]:
                    standby = ch_rep[k]
                    break
            if standby > 0:
                active_input[h] = standby
                # the bias states of the old replica's triad (its bias, misalignment and
                # scale factor) restart from their priors for the new one
                for j in range(bh.shape[0]):
                    tj = bias_type[j]
                    ia, _ = nk.input_coupling(tj, u_now)
                    if ia == h:
                        bh[j] = 0.0
                        for k in range(bh.shape[0]):
                            Pb[j, k] = 0.0
                            Pb[k, j] = 0.0
                        Pb[j, j] = bias_var[j]
                        for i in range(V.shape[0]):
                            V[i, j] = 0.0
            else:
                healthy[c] = True  # the only one left: compensated as a bias
                input_comp[h] += nu
        _restart_signatures(sig_age, h)
        n_ev = _emit_sensor(
            n_ev, t, _EV_SINGULAR_DETECTION, 0, st, ch_rep[c], obs, ev_t, ev_code, ev_ints, ev_f
        )
        n_ev = _emit_sensor(
            n_ev, t, _EV_FILTER_COLLAPSED, 0, st, ch_rep[c], obs, ev_t, ev_code, ev_ints, ev_f
        )
    else:
        healthy[c] = True
        n_ev = _emit_sensor(
            n_ev, t, _EV_SENSOR_HEALED, 0, st, ch_rep[c], obs, ev_t, ev_code, ev_ints, ev_f
        )
        n_ev = _emit_sensor(
            n_ev, t, _EV_FILTER_EXPANDED, 0, st, ch_rep[c], obs, ev_t, ev_code, ev_ints, ev_f
        )
    obs[_DESC_FAILURE_LEVEL] = np.nan
    obs[_DESC_FAILURE_LEVEL_SD] = np.nan
    return n_ev


@njit(cache=True)
def _mls_residuals(
    meas, valid, ch_type, yhat, xh, bh, bias_of_meas, nav_prm, rf_prev, hrow, out
):  # fmt: skip
    """History group 8: each MLS replica's own residual before the update against the
    predicted noise-free output, r = z − (ŷ − n̂) − b̂ with n̂ the filter's Gauss-Markov
    noise state (RF-m: the replica's correlated noise, bias and failure), and r through the
    Gauss-Markov whitening filter r_k − a r_(k−1) (RN-m, white without a failure).
    ``out`` columns: 4 (channels + 3) + c, and + channels for RN."""
    n_ch = meas.shape[0]
    base = 4 * (n_ch + 3)
    for c in range(n_ch):
        i = ch_type[c] - 7
        if i < 0 or i > 2:
            continue
        r = np.nan
        if valid[c]:
            r = meas[c] - (yhat[i] - xh[NX_NAV + i])
            if nk.ANGLE[i]:
                r = nk.wrap(r)
            if bias_of_meas[i] >= 0:
                r -= bh[bias_of_meas[i]]
        if hrow >= 0:
            out[hrow, base + c] = r
            out[hrow, base + n_ch + c] = r - nav_prm[ns.N_GM_A + i] * rf_prev[c]
        rf_prev[c] = r


@njit(cache=True)
def _detector_sigma2(det_sig, yhat, sigma2):
    for m in range(14):
        sigma2[m] = det_sig[0, m]
    if det_sig[0, 9] < 0.0:  # multiplicative airspeed noise: σ = SDMNAS × predicted speed
        sigma2[9] = -det_sig[0, 9] * yhat[3] * yhat[3]


@njit(cache=True)
def _screen(
    phase, t, dt, meas, det_valid, valid, healthy, ch_type, ch_rep, active_input, input_comp,
    nav_prm, det_prm, det_sig, z, z_valid, n_used, u_now, u_prev, yhat, bh, bias_of_meas,
    residual_var, r_pre, v_pre, y_pre, r_var, xh, Pt, Pb, V, bias_type, bias_var, sigma2, dstate,
    wring, wcount, whead, pring, iring, icount, ihead, sig_dx, sig_db, sig_acc, sig_age, u_avg,
    u_ema, gate_count, window_ticks, out, n_ev, obs, ev_t, ev_code, ev_ints, ev_f, stat, ws, wsV,
    drive,
):  # fmt: skip
    """The parity detectors and healers ahead of the filter: phase 0 the inputs' gross
    failures before the propagation, phase 1 the outputs before the update. A replica
    isolated (or healed) here leaves (or rejoins) this tick's inputs and averages. The parity reads
    the sensors' own validity ``det_valid`` (an output at its stop limit, which the filter
    skips, is a failure to detect), the averages the filter's ``valid``."""
    for i in range(8):
        r_pre[i] = np.nan
        # the predicted output with its bias estimate, whether the filter uses it or not
        y_pre[i] = yhat[i] + (bh[bias_of_meas[i]] if bias_of_meas[i] >= 0 else 0.0)
        if math.isfinite(residual_var[i]):
            v_pre[i] = residual_var[i]  # the last innovation variance the filter had
        if z_valid[i] and math.isfinite(v_pre[i]) and v_pre[i] > 0.0:
            r = z[i] - yhat[i]
            if nk.ANGLE[i]:
                r = nk.wrap(r)
            if bias_of_meas[i] >= 0:
                r -= bh[bias_of_meas[i]]
            r_pre[i] = r
    _detector_sigma2(det_sig, yhat, sigma2)
    if phase == 1:
        # an output the filter does not use this tick while its sensors read (a set in its
        # turn-on hold): the variance the average's innovation would have, P_yy + σ²/2
        for i in range(8):
            if z_valid[i]:
                continue
            for c in range(ch_type.shape[0]):
                if ch_type[c] == i + 7 and det_valid[c] and healthy[c]:
                    p_yy = nk.predicted_var(ws[6][i], bias_of_meas[i], Pt, V, Pb, wsV[1][0])
                    v_pre[i] = p_yy + 0.5 * sigma2[6 + i]
                    break
    if nav_prm[ns.N_GATE] > 0.0 and phase == 0:
        return n_ev  # the baseline gates the outputs only
    if phase == 1 and nav_prm[ns.N_GATE] > 0.0:
        n_act = dt_mod.gate_tick(
            meas, det_valid, healthy, ch_type, ch_rep, yhat, r_pre, v_pre, z_valid,
            nav_prm[ns.N_GATE], window_ticks, gate_count, out,
        )  # fmt: skip
    else:
        n_act = dt_mod.detect_tick(
            t, meas, det_valid, valid, healthy, ch_type, ch_rep, active_input, sigma2,
            det_sig[1], r_pre, v_pre, y_pre, det_prm, dstate, wring, wcount, whead, pring,
            iring, icount, ihead, sig_acc, sig_age, window_ticks, nav_prm[ns.N_DET_INPUTS] > 0.5,
            phase, det_sig[2], det_sig[3], det_sig[4], u_avg, u_ema, dt, out, stat, ws[1], wsV[0],
            ws[6][:8],
            bias_of_meas, sig_dx, sig_db, drive, ws[8][1],
        )  # fmt: skip
    if n_act == 0:
        return n_ev
    n_ev = _apply_detection(
        t, out, healthy, valid, ch_type, ch_rep, active_input, input_comp, xh, bh, Pb, V,
        bias_type, bias_var, u_now, dstate, wcount, icount, sig_dx, sig_db, sig_age, n_ev, obs,
        ev_t, ev_code, ev_ints, ev_f,
    )  # fmt: skip
    # this tick's inputs and averages without (or with) the replica
    nk.gather(meas, valid, healthy, ch_type, ch_rep, active_input, u_now, z, z_valid, n_used)
    for i in range(6):
        u_now[i] -= input_comp[i]
        u_prev[i] = u_now[i]  # the next tick's trapezoid starts from the new active replica
    _measurement_setup(z_valid, z, n_used, yhat, nav_prm, r_var)
    return n_ev


@njit(cache=True)
def _detect(
    t, dt, first, meas, valid, healthy, ch_type, ch_rep, active_input, input_comp, nav_prm, det_prm,
    det_sig, yhat, residual, residual_var, n_used, bias_of_meas, xh, bh, Pb, V, bias_type, bias_var,
    u_now, ws, wsV, gain_x, gain_b, sigma2, dstate, wring, wcount, whead, pring, iring, icount,
    ihead, sig_dx, sig_db, sig_acc, sig_age, sig_tick, sig_use, u_avg, u_ema, window_ticks, out,
    n_ev, obs, ev_t, ev_code, ev_ints, ev_f, stat, drive,
):  # fmt: skip
    """The signature detectors after the filter's update: the failure signatures' step,
    then the decision on the inputs and on single output replicas (not with the baseline)."""
    if nav_prm[ns.N_GATE] > 0.0:
        return n_ev
    # the signatures in use: the inputs when their detectors run, an output type seen by a
    # single replica (replicated outputs are watched by their parity)
    inputs_on = nav_prm[ns.N_DET_INPUTS] > 0.5
    ramps_on = nav_prm[ns.N_DET_RAMPS] > 0.5
    for h in range(14):
        # a replicated MLS type's signature only when its simultaneous failure is watched
        common = 6 <= h <= 8 and n_used[h - 6] >= 2 and math.isfinite(det_prm[h, 5])
        sig_use[h] = inputs_on if h < 6 else (n_used[h - 6] == 1 or common)
        if not sig_use[h]:
            for sl in range(sig_age.shape[1]):
                sig_age[h, sl] = -1
    # a single MLS or radar-altimeter replica's ramp (outputs the filter's position,
    # velocity and wind states follow)
    for i in range(8):
        h = dt_mod.N_RAMP_HYP + i
        sig_use[h] = n_used[i] == 1 and dt_mod.RAMP_OUTPUT[i] and ramps_on
        if not sig_use[h]:
            for sl in range(sig_age.shape[1]):
                sig_age[h, sl] = -1
    # a dual output's parity-driven signature (its isolation and its effect on the
    # estimate) runs while the filter averages exactly two of its replicas and their parity
    # is suspect (λ above WATCH_LAMBDA this tick): before that its drive is noise
    for i in range(8):
        h = dt_mod.N_STEP_HYP + i
        suspect = False
        for c in range(ch_type.shape[0]):
            if ch_type[c] == i + 7 and stat[c, 0] > dt_mod.WATCH_LAMBDA:
                suspect = True
        sig_use[h] = n_used[i] == 2 and suspect
        if not sig_use[h]:
            sig_age[h, 0] = -1
        elif sig_age[h, 0] < 0:
            sig_age[h, 0] = 0
            sig_dx[h, 0, :] = 0.0
            sig_db[h, 0, :] = 0.0
            sig_acc[h, 1, :] = 0.0
    # an input with a standby: the active replica's reading less the standbys' mean,
    # through the filter (the estimate's correction when the standby takes over)
    for h in range(6):
        row = dt_mod.N_INPUT_DRIVEN + h
        if not inputs_on:
            sig_use[row] = False
            sig_age[row, 0] = -1
            continue
        active = -1
        n_sb = 0
        sb = 0.0
        for c in range(ch_type.shape[0]):
            if ch_type[c] == h + 1 and valid[c] and healthy[c]:
                if ch_rep[c] == active_input[h]:
                    active = c
                else:
                    n_sb += 1
                    sb += meas[c]
        sig_use[row] = active >= 0 and n_sb > 0
        if not sig_use[row]:
            sig_age[row, 0] = -1
            continue
        drive[3, h] = meas[active] - sb / n_sb
        if sig_age[row, 0] < 0:
            sig_age[row, 0] = 0
            sig_dx[row, 0, :] = 0.0
            sig_db[row, 0, :] = 0.0
    n_cycle = sig_dx.shape[1] - 1  # the last slot is every output hypothesis' fresh onset
    if sig_tick[0] % window_ticks == 0:
        dt_mod.signature_restart(
            (sig_tick[0] // window_ticks) % n_cycle, sig_use, sig_dx, sig_db, sig_acc, sig_age
        )
    # an output step may start at any tick, not only at a window boundary: its hypotheses
    # also get the onset at this tick (an input's signature grows too slowly to need it)
    for h in range(6, dt_mod.N_STEP_HYP):
        if sig_use[h]:
            sig_dx[h, n_cycle, :] = 0.0
            sig_db[h, n_cycle, :] = 0.0
            sig_acc[h, n_cycle, :] = 0.0
            sig_age[h, n_cycle] = 0
    sig_tick[0] += 1
    if not first:
        dt_mod.signature_step(
            ws[1], wsV[0], ws[4][:, :6], ws[6][:8], gain_x, gain_b, bias_of_meas, residual,
            residual_var, n_used, dt, sig_dx, sig_db, sig_acc, sig_age, ws[8][1], drive,
        )  # fmt: skip
    _detector_sigma2(det_sig, yhat, sigma2)
    n_act = dt_mod.detect_tick(
        t, meas, valid, valid, healthy, ch_type, ch_rep, active_input, sigma2, det_sig[1], residual,
        residual_var, yhat, det_prm, dstate, wring, wcount, whead, pring, iring, icount, ihead,
        sig_acc, sig_age, window_ticks, nav_prm[ns.N_DET_INPUTS] > 0.5, 2, det_sig[2],
        det_sig[3], det_sig[4], u_avg, u_ema, dt, out, stat, ws[1], wsV[0], ws[6][:8],
        bias_of_meas, sig_dx, sig_db, drive, ws[8][1],
    )  # fmt: skip
    if n_act == 0:
        return n_ev
    return _apply_detection(
        t, out, healthy, valid, ch_type, ch_rep, active_input, input_comp, xh, bh, Pb, V,
        bias_type, bias_var, u_now, dstate, wcount, icount, sig_dx, sig_db, sig_age, n_ev, obs,
        ev_t, ev_code, ev_ints, ev_f,
    )  # fmt: skip


@njit(cache=True)
def _navigator_history(
    truth_nav, xh, Pt, V, b, Pb, bias_type, u, yhat, residual, residual_var, ws, row, out
):
    """Fill the navigator history row (finds.channels.NAVIGATOR_CHANNELS layout)."""
    for i in range(NX_NAV):
        f = _NAV_STATE_OUT[i]
        err = truth_nav[i] - xh[i]
        if 6 <= i <= 8:
            err = nk.wrap(err)
        out[row, NAV_ERROR + i] = err * f
        out[row, NAV_EST + i] = xh[i] * f
        # total covariance P = P̃ + V P_b Vᵀ (diagonal)
        p = Pt[i, i]
        for j in range(b.shape[0]):
            for k in range(b.shape[0]):
                p += V[i, j] * Pb[j, k] * V[i, k]
        out[row, NAV_SD + i] = math.sqrt(max(p, 0.0)) * f
    for j in range(b.shape[0]):
        t = bias_type[j]
        if t > 14:
            continue  # misalignment coefficients have no Table 6 channel
        f = _NAV_TYPE_OUT[t - 1]
        out[row, NAV_BIAS + 2 * (t - 1)] = b[j] * f
        out[row, NAV_BIAS + 2 * (t - 1) + 1] = math.sqrt(max(Pb[j, j], 0.0)) * f
    for i in range(6):
        corr = u[i]
        for j in range(b.shape[0]):
            ia, c = nk.input_coupling(bias_type[j], u)
            if ia == i:
                corr -= c * b[j]
        out[row, NAV_INPUT + i] = corr * _NAV_TYPE_OUT[i]
    nis = 0.0
    dof = 0
    for i in range(8):
        out[row, NAV_OUTPUT + i] = yhat[i] * _NAV_TYPE_OUT[6 + i]
        out[row, NAV_RESIDUAL + i] = residual[i] * _NAV_TYPE_OUT[6 + i]
        if math.isfinite(residual[i]):
            nis += residual[i] * residual[i] / residual_var[i]
            dof += 1
    out[row, NAV_NIS] = nis
    out[row, NAV_NIS_DOF] = dof
    out[row, NAV_NEES] = _nees(truth_nav, xh, Pt, V, Pb, ws)


@njit(cache=True)
def _nees(truth_nav, xh, Pt, V, Pb, ws) -> float:
    """eᵀ P⁻¹ e of the 11 navigation states, P = P̃ + V P_b Vᵀ marginalised over the MLS
    noise states (``ws`` scratch (9, NF, NF))."""
    n = NX_NAV
    nb = Pb.shape[0]
    P = ws[7]
    e = ws[8][0]
    for i in range(n):
        e[i] = truth_nav[i] - xh[i]
        if 6 <= i <= 8:
            e[i] = nk.wrap(e[i])
        for k in range(n):
            acc = Pt[i, k]
            for j in range(nb):
                vj = V[i, j]
                if vj != 0.0:
                    for m in range(nb):
                        acc += vj * Pb[j, m] * V[k, m]
            P[i, k] = acc
    # Cholesky in place (lower), then ‖L⁻¹ e‖²
    for j in range(n):
        d = P[j, j]
        for k in range(j):
            d -= P[j, k] * P[j, k]
        if d <= 0.0:
            return np.nan
        d = math.sqrt(d)
        P[j, j] = d
        for i in range(j + 1, n):
            acc = P[i, j]
            for k in range(j):
                acc -= P[i, k] * P[j, k]
            P[i, j] = acc / d
    out = 0.0
    for i in range(n):
        acc = e[i]
        for k in range(i):
            acc -= P[i, k] * e[k]
        e[i] = acc / P[i, i]
        out += e[i] * e[i]
    return out


@njit(cache=True)
def _contact_state(
    x_start, h_start, h_end, u, wind, alphadot, prm, dt, x_td, work, aux, C, F, M
) -> float:
    """State at the first main-gear contact within the last step, into ``x_td``; returns
    the time of contact after the step's start. The sub-step from the start state is
    gear-free (the gear is above the runway until contact), so a secant on the contact
    height converges to the contact itself, not to a state already braked by the struts."""
    lo, h_lo = 0.0, h_start
    hi, h_hi = dt, h_end
    tc = dt * h_lo / max(h_lo - h_hi, 1e-12)
    for _ in range(4):
        for i in range(N_STATE):
            x_td[i] = x_start[i]
        if tc > 0.0:
            ak.rk4_step(x_td, u, wind, alphadot, prm, tc, work, aux, C, F, M)
        ak.dcm_body_from_runway(x_td[SPHI], x_td[STHE], x_td[SPSI], C)
        h = ak.main_gear_height(x_td, C, prm)
        if abs(h) < 1e-4:
            break
        if h > 0.0:
            lo, h_lo = tc, h
        else:
            hi, h_hi = tc, h
        tc = lo + (hi - lo) * h_lo / max(h_lo - h_hi, 1e-12)
    return tc


@njit(cache=True)
def _touchdown_snapshot(x: np.ndarray, prm: np.ndarray, C: np.ndarray, obs: np.ndarray) -> None:
    """Overwrite the position, height and sink-rate descriptors with the contact state:
    the main-gear midpoint's position (distance past the threshold, lateral offset) and
    the c.g.'s sink rate (FINDS' HDOT)."""
    ak.dcm_body_from_runway(x[SPHI], x[STHE], x[SPSI], C)
    xb, zb = prm[_P_X_MAIN], prm[_P_Z_GEAR]
    obs[_X] = x[SX] + C[0, 0] * xb + C[2, 0] * zb
    obs[_Y] = x[SY] + C[0, 1] * xb + C[2, 1] * zb
    obs[_Z] = x[SZ]
    obs[_DESC_HEIGHT_M] = 0.0
    obs[_DESC_SINK_RATE_MPS] = C[0, 2] * x[SU] + C[1, 2] * x[SV] + C[2, 2] * x[SW]


@njit(cache=True)
def _fly_kernel(
    x: np.ndarray,
    prm: np.ndarray,
    gains: np.ndarray,
    sc: np.ndarray,
    seg: np.ndarray,
    n_seg: int,
    wx: np.ndarray,
    wy: np.ndarray,
    wh: np.ndarray,
    wv: np.ndarray,
    radius: np.ndarray,
    sense: np.ndarray,
    is_center: np.ndarray,
    wind_prm: np.ndarray,
    gust_noise: np.ndarray,
    gust_state: np.ndarray,
    mls_geo: np.ndarray,
    ch_i: np.ndarray,
    ch_f: np.ndarray,
    ch_key: np.ndarray,
    fl_i: np.ndarray,
    fl_f: np.ndarray,
    to_unit: np.ndarray,
    ev_t: np.ndarray,
    ev_code: np.ndarray,
    ev_ints: np.ndarray,
    ev_f: np.ndarray,
    hist_t: np.ndarray,
    hist: np.ndarray,
    sens_hist: np.ndarray,
    nav_prm: np.ndarray,
    nav_bias_type: np.ndarray,
    nav_bias_var: np.ndarray,
    nav_bias_of_meas: np.ndarray,
    nav_geo: np.ndarray,
    nav_hist: np.ndarray,
    det_prm: np.ndarray,
    det_sig: np.ndarray,
    det_hist: np.ndarray,
) -> tuple[int, int, int, float]:
    """Fly one run in place; returns (n_events, n_history, status, t_end)."""
    dt = sc[I_DT]
    n_steps = int(round(sc[I_TSTOP] / dt))
    n_noise = gust_noise.shape[0]
    ntick = int(sc[I_NTICK])
    g0 = prm[_P_GRAVITY]
    mass = prm[_P_MASS_KG]
    origin_h, radius_e = sc[I_ORIGIN_H], sc[I_RADIUS]
    gpip, gs_tan = sc[I_GPIP], math.tan(sc[I_GS])
    ft = 0.3048

    u = np.zeros(N_CONTROL)
    aux = np.zeros(N_AUX)
    work = np.zeros((6, N_STATE))
    C = np.zeros((3, 3))
    F = np.zeros(3)
    M = np.zeros(3)
    wind = np.zeros(3)
    obs = np.zeros(N_DESCRIPTORS)
    obs[_DESC_FAILURE_LEVEL] = np.nan
    obs[_DESC_FAILURE_LEVEL_SD] = np.nan
    x_start = np.zeros(N_STATE)
    x_td = np.zeros(N_STATE)
    aux_td = np.zeros(N_AUX)
    work_td = np.zeros((6, N_STATE))
    seg2 = np.zeros_like(seg)
    n_ch = ch_i.shape[0]
    truth = np.zeros(15)
    covered = np.ones(15, dtype=np.bool_)
    gm_state = np.zeros(n_ch)
    meas = np.zeros(n_ch)
    valid = np.zeros(n_ch, dtype=np.bool_)
    fl_state = np.zeros(fl_i.shape[0], dtype=np.int64)
    hrow = -1
    az = 0.0
    el = 0.0
    el_at_az = 0.0
    az_at_el = 0.0
    rng = 0.0

    # the no-fail filter (FILTER) and whether guidance reads it (IEST)
    nav_wanted = nav_prm[ns.N_ON] > 0.5
    guide_est = nav_prm[ns.N_GUIDE] > 0.5
    xg_buf = np.zeros(N_STATE)
    nav_on = False
    nav_start = False
    nb = nav_bias_type.shape[0]
    xh = np.zeros(NF_NAV)
    Pt = np.zeros((NF_NAV, NF_NAV))
    Vn = np.zeros((NF_NAV, nb))
    gm_q = np.zeros(3)
    bh = np.zeros(nb)
    Pb = np.zeros((nb, nb))
    u_prev = np.zeros(6)
    u_now = np.zeros(6)
    u_mid = np.zeros(6)
    z_nav = np.zeros(8)
    z_valid = np.zeros(8, dtype=np.bool_)
    n_used = np.zeros(8, dtype=np.int64)
    r_var = np.zeros(8)
    residual = np.zeros(8)
    residual_var = np.zeros(8)
    yhat = np.zeros(8)
    nav_ws = np.zeros((9, NF_NAV, NF_NAV))
    nav_wsV = np.zeros((2, NF_NAV, nb))
    nav_wsb = np.zeros((3, nb))
    Cn = np.zeros((3, 3))
    truth_nav = np.zeros(NX_NAV)
    healthy = np.ones(n_ch, dtype=np.bool_)
    nav_valid = np.zeros(n_ch, dtype=np.bool_)
    det_valid = np.zeros(n_ch, dtype=np.bool_)
    max_redundancy = int(nav_prm[ns.N_MAX_REDUNDANCY])
    # the output detectors (finds.navigator.detect)
    det_run = nav_prm[ns.N_DET_ON] > 0.5
    window_ticks = max(1, int(round(nav_prm[ns.N_WINDOW] / dt)))
    n_ring = 2
    for m in range(14):
        n_ring = max(n_ring, int(det_prm[m, 0]) + 2)
    n_slots = 1
    for m in range(14):
        n_slots = max(n_slots, int(det_prm[m, 0]) // max(window_ticks, 1) + 1)
    n_hyp = dt_mod.N_HYP
    # + the outputs' fresh-onset slot (the parity-driven rows use slots 0 and 1)
    n_slots += 1
    sig_dx = np.zeros((n_hyp, n_slots, NF_NAV))
    sig_db = np.zeros((n_hyp, n_slots, nb))
    sig_acc = np.zeros((n_hyp, n_slots, 2))
    sig_age = -np.ones((n_hyp, n_slots), dtype=np.int64)
    sig_tick = np.zeros(1, dtype=np.int64)
    sig_use = np.zeros(n_hyp, dtype=np.bool_)
    # dual outputs: e₁/2, the first replica's channel, 1 while detected and not isolated
    # row 3: an input's active replica less its standbys' mean
    drive = np.zeros((4, 8))
    gain_x = np.zeros((8, NF_NAV))
    gain_b = np.zeros((8, nb))
    input_comp = np.zeros(6)
    dstate = np.zeros((n_ch, dt_mod.N_DSTATE))
    wring = np.zeros((n_ch, n_ring))
    pring = np.zeros((n_ch, n_ring))
    wcount = np.zeros(n_ch, dtype=np.int64)
    whead = np.zeros(n_ch, dtype=np.int64)
    iring = np.zeros((n_hyp, n_ring, 2))
    icount = np.zeros(n_hyp, dtype=np.int64)
    ihead = np.zeros(n_hyp, dtype=np.int64)
    det_out = np.zeros(8)
    # history groups 7-8: every hypothesis' (λ, ν̂, σ) this tick (a channel's row, then the
    # three MLS types' simultaneous failures), the MLS replicas' previous residuals
    hyp_stat = np.full((n_ch + 3, 4), np.nan)
    rf_prev = np.full(n_ch, np.nan)
    r_pre = np.zeros(8)
    y_pre = np.zeros(8)
    v_pre = np.full(8, np.nan)
    u_avg = np.zeros(6)
    u_ema = np.zeros(12)  # running means of the inputs, then "initialised" flags
    gate_count = np.zeros(8, dtype=np.int64)  # the baseline's rejections in a row
    sigma2 = np.zeros(14)
    ch_type = np.zeros(n_ch, dtype=np.int64)
    ch_rep = np.zeros(n_ch, dtype=np.int64)
    for c in range(n_ch):
        ch_type[c] = ch_i[c, sk.CI_TYPE]
        ch_rep[c] = ch_i[c, sk.CI_REPLICA]
    active_input = np.ones(6, dtype=np.int64)

    # controller states
    theta_int = sc[I_THETA_TRIM]
    de_int = sc[I_DE_TRIM]
    t_int = sc[I_T_TRIM]
    u[UE] = de_int
    u[UT] = x[STHR]
    alpha_prev = 0.0
    dr_int = 0.0
    psi_ref = 0.0
    y_int = 0.0
    da_int = 0.0
    v_prev = -1.0
    vin_prev = -1.0
    hdot_prev = 0.0
    v_ref = 0.0
    k_seg = 0

    # mode flags and times
    mls_on = False
    gs_on = False
    t_gs = 0.0
    gs10 = False
    loc_on = False
    loc_cap = False
    # the final leg *is* the localizer course when it lies on the extended centreline
    final_aligned = (
        abs(path.wrap_pi(seg[n_seg - 1, path.CHI0])) < LOC_ALIGNED_DEG * DEG_
        and abs(seg[n_seg - 1, path.Y1]) < LOC_ALIGNED_M
    )
    decrab = False
    ra_on = False
    dh = False
    flare = False
    t_flare_tau = 5.0
    flare_h0 = 0.0
    retard = False
    t_retard = 0.0
    t_retard_thrust = 0.0
    on_ground = False
    t_td = 0.0
    nose_down = False
    landed_short = False
    status = ST_RUNNING
    n_ev = 0
    n_h = 0
    t = 0.0

    for step in range(n_steps + 1):
        t = step * dt
        ak.dcm_body_from_runway(x[SPHI], x[STHE], x[SPSI], C)
        # runway-frame velocity
        vxr = C[0, 0] * x[SU] + C[1, 0] * x[SV] + C[2, 0] * x[SW]
        vyr = C[0, 1] * x[SU] + C[1, 1] * x[SV] + C[2, 1] * x[SW]
        vzr = C[0, 2] * x[SU] + C[1, 2] * x[SV] + C[2, 2] * x[SW]
        vg = math.sqrt(vxr * vxr + vyr * vyr)
        chi = math.atan2(vyr, vxr)
        h_cg = height_above_sphere_nb(x[SX], x[SY], x[SZ], origin_h, radius_e)
        h_gear = ak.main_gear_height(x, C, prm)

        # winds (steady + shear + gusts) at the c.g.
        v_air_guess = v_prev if v_prev > 0.0 else 60.0
        chi_air = math.atan2(vyr - wind[1], vxr - wind[0])
        h_wind = max(h_cg, 0.0)
        swx, swy = steady_wind_at(wind_prm, h_wind)
        gx, gy, gz = gust_step(
            wind_prm,
            h_wind,
            v_air_guess,
            chi_air,
            dt,
            gust_state,
            gust_noise[min(step, n_noise - 1)],
        )
        wind[0] = swx + gx
        wind[1] = swy + gy
        wind[2] = gz
        ua = x[SU] - (C[0, 0] * wind[0] + C[0, 1] * wind[1] + C[0, 2] * wind[2])
        va = x[SV] - (C[1, 0] * wind[0] + C[1, 1] * wind[1] + C[1, 2] * wind[2])
        wa = x[SW] - (C[2, 0] * wind[0] + C[2, 1] * wind[1] + C[2, 2] * wind[2])
        vair = math.sqrt(ua * ua + va * va + wa * wa)
        alpha = math.atan2(wa, ua)
        beta = math.asin(max(-1.0, min(1.0, va / max(vair, 1.0))))
        alphadot = (alpha - alpha_prev) / dt if step > 0 else 0.0
        # acceleration damping from the inertial speed (smooth in gusts, like an
        # accelerometer-based autothrottle), not from the gusty airspeed
        vin_now = math.sqrt(vg * vg + vzr * vzr)
        vdot = (vin_now - vin_prev) / dt if vin_prev > 0.0 else 0.0
        vin_prev = vin_now
        alpha_prev = alpha
        v_prev = vair
        qbar = 0.5 * prm[_P_RHO] * vair * vair
        sq = min(max(gains[_G_QBAR_REF] / max(qbar, 1.0), 0.3), 3.0)

        # what guidance and control read: the truth (IEST=0), or from the filter's turn-on
        # the estimates, the bias-corrected gyros and accelerometers and, below the radar
        # altimeter's coverage, its measurement (IEST=1)
        if guide_est and nav_on:
            gvx, gvy, gvz, gvg, gchi, gh_cg, gh_gear, gvair, gbeta, g_fy = _guidance_view(
                xh, bh, nav_bias_type, u_now, z_nav, z_valid, prm, origin_h, radius_e, xg_buf,
                Cn,
            )  # fmt: skip
            xg_buf[STHR] = x[STHR]
            xg = xg_buf
        else:
            xg = x
            gvx, gvy, gvz, gvg, gchi = vxr, vyr, vzr, vg, chi
            gh_cg, gh_gear, gvair, gbeta = h_cg, h_gear, vair, beta
            g_fy = aux[AUX_FY]
        gh_gear_ft = gh_gear / ft

        # where are we on the path
        k_seg, s, e, chi_d, kappa, rem = path.locate(seg, n_seg, xg[SX], xg[SY], k_seg)
        h_des, v_des, dh_ds = path.desired_height_speed(seg, k_seg, s)
        edot = gvg * math.sin(gchi - chi_d)
        if loc_cap:
            # the localizer (the centreline) replaces a final leg that is not on it
            e = xg[SY]
            chi_d = 0.0
            kappa = 0.0
            edot = gvy
        v_along = gvg * math.cos(gchi - chi_d)
        hdot = -gvz
        # glideslope beam through the GPIP, in the tangent plane (height -z)
        dgx = gpip - xg[SX]
        d_gpip = math.sqrt(dgx * dgx + xg[SY] * xg[SY])
        h_beam = d_gpip * gs_tan
        eps_gs = math.atan2(-xg[SZ], d_gpip) - sc[I_GS]
        ddot = -(dgx * gvx - xg[SY] * gvy) / max(d_gpip, 1.0)

        # observation vector (event descriptors)
        obs[_X] = x[SX]
        obs[_Y] = x[SY]
        obs[_Z] = x[SZ]
        obs[_DESC_HEIGHT_M] = h_gear
        obs[_DESC_SINK_RATE_MPS] = vzr
        obs[_DESC_AIRSPEED_MPS] = vair
        obs[_DESC_GROUND_SPEED_MPS] = vg
        obs[_DESC_ROLL_DEG] = x[SPHI] / DEG_
        obs[_DESC_PITCH_DEG] = x[STHE] / DEG_
        obs[_DESC_YAW_DEG] = path.wrap_pi(x[SPSI]) / DEG_
        obs[_DESC_CRAB_DEG] = path.wrap_pi(x[SPSI] - chi) / DEG_
        obs[_DESC_AIRSPEED_ERROR_MPS] = vair - v_des
        obs[_DESC_CROSS_TRACK_M] = e
        obs[_DESC_VERTICAL_TRACK_M] = (-x[SZ] - h_beam) if gs_on else (h_cg - h_des)
        obs[_DESC_CROSS_TRACK_RATE_MPS] = edot
        obs[_DESC_GPIP_DISTANCE_M] = d_gpip
        obs[_DESC_WIND_X_MPS] = wind[0]
        obs[_DESC_WIND_Y_MPS] = wind[1]
        az, el_at_az, rng = mls.angles(
            mls_geo[mls.AZ_X], mls_geo[mls.AZ_Y], mls_geo[mls.AZ_Z], x[SX], x[SY], x[SZ]
        )
        az_at_el, el, _ = mls.angles(
            mls_geo[mls.EL_X], mls_geo[mls.EL_Y], mls_geo[mls.EL_Z], x[SX], x[SY], x[SZ]
        )
        obs[_DESC_MLS_AZIMUTH_DEG] = az / DEG_
        obs[_DESC_MLS_ELEVATION_DEG] = el / DEG_
        obs[_DESC_MLS_RANGE_M] = rng

        if step == 0:
            n_ev = _emit(n_ev, t, _EV_BEGIN_RUN, 0, obs, ev_t, ev_code, ev_ints, ev_f)

        # ---------------------------------------------------------------- mode logic
        if not mls_on and mls.in_coverage(mls_geo, x[SX], x[SY], x[SZ]):
            mls_on = True
            n_ev = _emit(n_ev, t, _EV_MLS_TURN_ON, 0, obs, ev_t, ev_code, ev_ints, ev_f)
            if nav_wanted:
                nav_start = True
                # I.D. 1-3: ICNTRL (1: filter without detectors), IIMUF, IRSDF
                icntrl = 0 if det_run else 1
                n_ev = _emit_sensor(
                    n_ev, t, _EV_FILTER_ON, icntrl, int(nav_prm[ns.N_IMU]), 0, obs, ev_t,
                    ev_code, ev_ints, ev_f,
                )  # fmt: skip
            if sc[I_NEWPATH] > 0.5:
                n2, _, k2 = path.replan_from(
                    seg,
                    n_seg,
                    k_seg,
                    xg[SX],
                    xg[SY],
                    gchi,
                    int(sc[I_METHOD]),
                    sc[I_TANLIM],
                    wx,
                    wy,
                    wh,
                    wv,
                    radius,
                    sense,
                    is_center,
                    seg2,
                )
                for i in range(n2):
                    for j in range(seg.shape[1]):
                        seg[i, j] = seg2[i, j]
                n_seg = n2
                k_seg = k2
        if (
            mls_on
            and not gs_on
            and not on_ground
            and abs(eps_gs) <= GS_CAPTURE_DEG * DEG_
            and dgx > 0.0
        ):
            gs_on = True
            t_gs = t
            n_ev = _emit(n_ev, t, _EV_GS_CAPTURE, 0, obs, ev_t, ev_code, ev_ints, ev_f)
        if gs_on and not gs10 and t >= t_gs + 10.0 - 1e-9:
            gs10 = True
            n_ev = _emit(n_ev, t, _EV_GS_CAPTURE_PLUS_10, 0, obs, ev_t, ev_code, ev_ints, ev_f)
        on_final = k_seg == n_seg - 1
        if (
            on_final
            and not final_aligned
            and not loc_cap
            and abs(math.atan2(xg[SY], sc[I_LOCRAN] - xg[SX])) <= LOC_CAPTURE_DEG * DEG_
        ):
            loc_cap = True
            n_ev = _emit(n_ev, t, _EV_LOCALIZER_CAPTURE, 0, obs, ev_t, ev_code, ev_ints, ev_f)
            e = xg[SY]
            chi_d = 0.0
            kappa = 0.0
            edot = gvy
        if (
            not loc_on
            and on_final
            and (final_aligned or loc_cap)
            and abs(e) < LOC_ON_COURSE_M
            and abs(edot) < LOC_ON_COURSE_RATE_MPS
        ):
            loc_on = True
            n_ev = _emit(n_ev, t, _EV_LOC_ON_COURSE, 0, obs, ev_t, ev_code, ev_ints, ev_f)
        if not decrab and gs_on and gh_gear_ft <= DECRAB_HEIGHT_FT:
            decrab = True
            psi_ref = xg[SPSI]
            y_int = 0.0
            n_ev = _emit(n_ev, t, _EV_BEGIN_DECRAB, 0, obs, ev_t, ev_code, ev_ints, ev_f)
        if not ra_on and h_gear <= sc[I_RA_HEIGHT_FT] * ft:  # the RA's own coverage (truth)
            ra_on = True
            n_ev = _emit(n_ev, t, _EV_RA_TURN_ON, 0, obs, ev_t, ev_code, ev_ints, ev_f)
        if not dh and gs_on and gh_gear_ft <= CAT2_DH_FT:
            dh = True
            n_ev = _emit(n_ev, t, _EV_CAT_II_DH, 0, obs, ev_t, ev_code, ev_ints, ev_f)
        if not flare and gs_on and gh_gear_ft <= FLARE_HEIGHT_FT:
            flare = True
            sink = max(hdot * -1.0, 0.5)
            td = FLARE_TOUCHDOWN_SINK_FPS * ft
            t_flare_tau = max(gh_gear / max(sink - td, 0.3), 2.0)
            flare_h0 = td * t_flare_tau
            # start the flare's pitch integrator at the current pitch command
            v_ref = gvair
            theta_int = ap.pitch_command(0.0, 0.0, theta_int, gains)
            n_ev = _emit(n_ev, t, _EV_BEGIN_FLARE, 0, obs, ev_t, ev_code, ev_ints, ev_f)
        if flare and not retard and gh_gear_ft <= RETARD_HEIGHT_FT:
            retard = True
            t_retard = t
            t_retard_thrust = x[STHR]

        # ------------------------------------------------------------- control laws
        if not on_ground:
            # vertical path
            if flare:
                hdot_c = -(max(gh_gear, 0.0) + flare_h0) / t_flare_tau
            elif gs_on:
                hdot_c = gs_tan * ddot + gains[_G_K_H] * (h_beam - (-xg[SZ]))
            else:
                hdot_c = dh_ds * v_along + gains[_G_K_H] * (h_des - gh_cg)
            hm = gains[_G_HDOT_MAX]
            hdot_c = min(max(hdot_c, -hm), hm)
            vin = math.sqrt(gvg * gvg + gvz * gvz)
            gamma = math.asin(max(-1.0, min(1.0, hdot / max(vin, 1.0))))
            gamma_c = math.asin(max(-1.0, min(1.0, hdot_c / max(vin, 1.0))))
            hddot = (hdot - hdot_prev) / dt if step > 0 else 0.0
            hdot_prev = hdot
            if flare:
                # sink-rate loop with vertical-acceleration damping, stiffer pitch loop
                err_h = hdot_c - hdot
                # gust compensation: hold the lift against airspeed gusts, dα = -(2 CL/CLα) dV/V
                v_ref += (gvair - v_ref) * dt / gains[_G_FLARE_V_REF_TAU]
                dv_rel = (v_ref - gvair) / max(v_ref, 1.0)
                theta_c = (
                    theta_int
                    + gains[_G_FLARE_K_HDOT] * err_h
                    - gains[_G_FLARE_K_HDDOT] * hddot
                    + gains[_G_FLARE_K_GUST] * dv_rel
                )
                theta_int += gains[_G_FLARE_KI_HDOT] * err_h * dt
                kp = gains[_G_FLARE_PITCH_FACTOR]
            else:
                theta_c = ap.pitch_command(gamma_c, gamma, theta_int, gains)
                theta_int += gains[_G_KI_GAMMA] * (gamma_c - gamma) * dt
                kp = 1.0
            theta_c = min(max(theta_c, gains[_G_THETA_MIN]), gains[_G_THETA_MAX])
            theta_int = min(max(theta_int, gains[_G_THETA_MIN]), gains[_G_THETA_MAX])
            de_int += gains[_G_KI_THETA] * sq * kp * (xg[STHE] - theta_c) * dt
            dm = gains[_G_DE_MAX]
            de_int = min(max(de_int, -dm), dm)
            u[UE] = ap.elevator(xg[STHE], theta_c, xg[SQ], de_int, sq * kp, gains)

            # speed
            if retard:
                frac = min((t - t_retard) / RETARD_TIME_S, 1.0)
                u[UT] = t_retard_thrust + frac * (prm[_P_THRUST_IDLE] - t_retard_thrust)
            else:
                err_v = v_des - gvair
                t_int += gains[_G_KI_V] * err_v * dt
                t_int = min(max(t_int, prm[_P_THRUST_IDLE]), prm[_P_THRUST_MAX])
                u[UT] = (
                    t_int
                    + gains[_G_K_V] * err_v
                    - gains[_G_K_VDOT] * vdot
                    + mass * g0 * (gamma_c - gamma) * 0.5
                )

            # lateral
            if decrab:
                # wing low into the wind: bank against the measured side force, plus the
                # centreline error; rudder aligns the heading with integral action
                slip_bank = -math.asin(max(-0.5, min(0.5, g_fy / (g0 * math.cos(xg[STHE])))))
                y_int = min(max(y_int + e * dt, -50.0), 50.0)
                phi_c = (
                    slip_bank
                    - gains[_G_DECRAB_K_Y] * e
                    - gains[_G_DECRAB_K_YDOT] * edot
                    - gains[_G_DECRAB_KI_Y] * y_int
                )
                phi_c = min(max(phi_c, -gains[_G_DECRAB_BANK_MAX]), gains[_G_DECRAB_BANK_MAX])
                # the heading reference ramps from the crab angle to the runway heading
                step_max = gains[_G_DECRAB_RATE] * dt
                psi_ref += min(max(path.wrap_pi(chi_d - psi_ref), -step_max), step_max)
                psi_err = path.wrap_pi(xg[SPSI] - psi_ref)
                dr_int += gains[_G_KI_PSI] * sq * psi_err * dt
                dr_int = min(max(dr_int, -gains[_G_DR_MAX]), gains[_G_DR_MAX])
            else:
                phi_c = ap.bank_command(e, edot, gvg, kappa, g0, gains)
            da_int = ap.aileron_trim(da_int, xg[SPHI], phi_c, sq, dt, gains)
            u[UA] = ap.aileron(xg[SPHI], phi_c, xg[SP], sq, gains) + da_int
            if decrab:
                u[UR] = ap.rudder_align(psi_err, xg[SR], dr_int, sq, gains)
            else:
                u[UR] = ap.rudder_coordinated(xg[SR], xg[SPHI], gbeta, gvair, g0, sq, gains)
            u[USPL] = 0.0
            u[UBRK] = 0.0
            u[UNW] = 0.0
        else:
            # rollout: spoilers, idle, derotate, brakes, steer on the centreline
            u[USPL] = 1.0
            u[UT] = prm[_P_THRUST_IDLE]
            if aux[AUX_NNOSE] > 0.0:
                nose_down = True
            if nose_down:
                u[UE] = 0.05
                u[UBRK] = BRAKE_LEVEL if t > t_td + 2.0 else 0.0
            else:
                theta_c = max(xg[STHE] - DEROTATION_RATE_DPS * DEG_ * dt, 0.0)
                u[UE] = ap.elevator(xg[STHE], theta_c, xg[SQ], 0.0, sq, gains)
            psi_c = -math.atan2(xg[SY], 150.0) - 0.05 * gvy
            psi_c = min(max(psi_c, -5.0 * DEG_), 5.0 * DEG_)
            dpsi = path.wrap_pi(psi_c - xg[SPSI])
            u[UNW] = min(max(3.0 * dpsi - 1.0 * xg[SR], -7.0 * DEG_), 7.0 * DEG_)
            u[UR] = ap.rudder_align(-dpsi, xg[SR], dr_int, sq, gains)
            da_int = ap.aileron_trim(da_int, xg[SPHI], 0.0, sq, dt, gains)
            u[UA] = ap.aileron(xg[SPHI], 0.0, xg[SP], sq, gains) + da_int

        # ---------------------------------------------------------------- history
        hrow = -1
        if step % ntick == 0 and n_h < hist.shape[0]:
            hrow = n_h
            # specific force at this state with these controls
            ak.derivatives(x, u, wind, alphadot, prm, work[0], aux, C, F, M)
            hist_t[n_h] = t
            hist[n_h, CH_X] = x[SX]
            hist[n_h, CH_Y] = x[SY]
            hist[n_h, CH_Z] = x[SZ]
            hist[n_h, CH_VX] = vxr
            hist[n_h, CH_VY] = vyr
            hist[n_h, CH_VZ] = vzr
            hist[n_h, CH_PHI] = x[SPHI] / DEG_
            hist[n_h, CH_THE] = x[STHE] / DEG_
            hist[n_h, CH_PSI] = path.wrap_pi(x[SPSI]) / DEG_
            hist[n_h, CH_AX] = aux[AUX_FX]
            hist[n_h, CH_AY] = aux[AUX_FY]
            hist[n_h, CH_AZ] = aux[AUX_FZ]
            hist[n_h, CH_AIRSPEED] = vair - v_des
            hist[n_h, CH_CTE] = e
            hist[n_h, CH_DH] = obs[_DESC_VERTICAL_TRACK_M]
            hist[n_h, CH_CTED] = edot
            hist[n_h, CH_P] = x[SP] / DEG_
            hist[n_h, CH_Q] = x[SQ] / DEG_
            hist[n_h, CH_R] = x[SR] / DEG_
            hist[n_h, CH_DE] = u[UE] / DEG_
            hist[n_h, CH_DA] = u[UA] / DEG_
            hist[n_h, CH_DR] = u[UR] / DEG_
            hist[n_h, CH_T] = x[STHR] / LB_
            n_h += 1

        # ------------------------------------------------------------- stop checks
        if on_ground:
            if abs(x[SY]) > sc[I_YSTOP]:
                status = ST_EXCURSION
            elif vg <= ROLLOUT_EXIT_SPEED_KT * KT_:
                status = ST_EXCURSION if landed_short else ST_LANDED
        if status == ST_RUNNING and step == n_steps:
            status = ST_STOPPED
        for i in range(N_STATE):
            x_start[i] = x[i]
        if status != ST_RUNNING:
            # the last tick's measurements: specific force at this state and controls
            ak.derivatives(x, u, wind, alphadot, prm, work[0], aux, C, F, M)
        else:
            # ------------------------------------------------------------- integrate
            ak.rk4_step(x, u, wind, alphadot, prm, dt, work, aux, C, F, M)
        # sensors at the tick's state: aux holds the step's first stage (x_start, u)
        n_ev = _sensor_tick(
            step,
            t,
            x_start,
            aux,
            vair,
            h_gear,
            az,
            el_at_az,
            az_at_el,
            el,
            rng,
            mls_geo,
            sc[I_RA_HEIGHT_FT],
            truth,
            covered,
            ch_i,
            ch_f,
            ch_key,
            gm_state,
            fl_i,
            fl_f,
            fl_state,
            meas,
            valid,
            to_unit,
            hrow,
            sens_hist,
            n_ev,
            obs,
            ev_t,
            ev_code,
            ev_ints,
            ev_f,
        )
        if status != ST_RUNNING:
            break

        # the no-fail filter with this tick's measurements (of the state at t)
        if nav_start or nav_on:
            truth_nav[0] = x_start[SX]
            truth_nav[1] = x_start[SY]
            truth_nav[2] = x_start[SZ]
            truth_nav[3] = vxr
            truth_nav[4] = vyr
            truth_nav[5] = vzr
            truth_nav[6] = x_start[SPHI]
            truth_nav[7] = x_start[STHE]
            truth_nav[8] = path.wrap_pi(x_start[SPSI])
            truth_nav[9] = wind[0]
            truth_nav[10] = wind[1]
            # an output at its stop limit (eq. 8) says only "beyond": the filter skips it
            # (the airspeed sits at SLIMAS' 100 kt floor in the rollout; the radar
            # altimeter has no limiter, but its hardover reads SLIMRA, never a height)
            # and replicas beyond navigator.max_redundancy are not the navigator's
            for c in range(n_ch):
                used = ch_rep[c] <= max_redundancy
                det_valid[c] = valid[c] and used
                nav_valid[c] = det_valid[c]
                limited = ch_type[c] >= 7
                if limited and (meas[c] <= ch_f[c, sk.CF_LO] or meas[c] >= ch_f[c, sk.CF_HI]):
                    nav_valid[c] = False
            if det_run and nav_on and not on_ground and nav_prm[ns.N_GATE] <= 0.0:
                _turn_on_hold(det_valid, healthy, ch_type, dstate, dt, nav_valid)
            first_nav = nav_start
            for k in range(hyp_stat.shape[0]):
                hyp_stat[k, 0] = np.nan
                hyp_stat[k, 3] = np.nan
            if det_run and not on_ground and nav_on:
                # the inputs' gross failures, before they enter the propagation
                n_ev = _screen(
                    0, t, dt, meas, det_valid, nav_valid, healthy, ch_type, ch_rep, active_input,
                    input_comp, nav_prm, det_prm, det_sig, z_nav, z_valid, n_used, u_now, u_prev,
                    yhat, bh, nav_bias_of_meas, residual_var, r_pre, v_pre, y_pre, r_var, xh, Pt,
                    Pb, Vn, nav_bias_type, nav_bias_var, sigma2, dstate, wring, wcount, whead,
                    pring, iring, icount, ihead, sig_dx, sig_db, sig_acc, sig_age, u_avg, u_ema,
                    gate_count, window_ticks, det_out, n_ev, obs, ev_t, ev_code, ev_ints, ev_f,
                    hyp_stat, nav_ws, nav_wsV, drive,
                )  # fmt: skip
            code = _navigator_tick(
                nav_start, dt, g0, truth_nav, meas, nav_valid, healthy, ch_type, ch_rep,
                active_input, nav_prm, nav_bias_type, nav_bias_var, nav_geo, xh, Pt, Vn, bh, Pb,
                u_prev, u_now, u_mid, z_nav, z_valid, n_used, r_var, yhat, gm_q, nav_ws,
                nav_wsV, Cn, input_comp,
            )  # fmt: skip
            # the detectors watch the approach and landing: they stop at touchdown
            detecting = det_run and not on_ground
            if code == 0:
                _mls_residuals(
                    meas, det_valid, ch_type, yhat, xh, bh, nav_bias_of_meas, nav_prm,
                    rf_prev, hrow, det_hist,
                )  # fmt: skip
                if detecting and not first_nav:
                    n_ev = _screen(
                        1, t, dt, meas, det_valid, nav_valid, healthy, ch_type, ch_rep,
                        active_input, input_comp, nav_prm, det_prm, det_sig, z_nav, z_valid, n_used,
                        u_now, u_prev, yhat, bh, nav_bias_of_meas, residual_var, r_pre, v_pre,
                        y_pre, r_var, xh, Pt, Pb, Vn, nav_bias_type, nav_bias_var, sigma2, dstate,
                        wring, wcount, whead, pring, iring, icount, ihead, sig_dx, sig_db, sig_acc,
                        sig_age, u_avg, u_ema, gate_count, window_ticks, det_out, n_ev, obs, ev_t,
                        ev_code, ev_ints, ev_f, hyp_stat, nav_ws, nav_wsV, drive,
                    )  # fmt: skip
                code = _navigator_correct(
                    first_nav, truth_nav, xh, Pt, Vn, bh, Pb, nav_bias_type, u_mid, u_now,
                    z_nav, z_valid, r_var, nav_geo, nav_bias_of_meas, residual, residual_var,
                    yhat, nav_ws, nav_wsb, Cn, gain_x, gain_b, nav_prm, hrow, nav_hist,
                )  # fmt: skip
            if code >= 0:
                nav_on = True
                nav_start = False
            if code == 0 and detecting:
                n_ev = _detect(
                    t, dt, first_nav, meas, nav_valid, healthy, ch_type, ch_rep, active_input,
                    input_comp, nav_prm, det_prm, det_sig, yhat, residual, residual_var, n_used,
                    nav_bias_of_meas, xh, bh, Pb, Vn, nav_bias_type, nav_bias_var, u_now, nav_ws,
                    nav_wsV, gain_x, gain_b, sigma2, dstate, wring, wcount, whead, pring, iring,
                    icount, ihead, sig_dx, sig_db, sig_acc, sig_age, sig_tick, sig_use, u_avg,
                    u_ema, window_ticks, det_out, n_ev, obs, ev_t, ev_code, ev_ints, ev_f,
                    hyp_stat, drive,
                )  # fmt: skip
            if hrow >= 0:
                for k in range(hyp_stat.shape[0]):
                    for j in range(4):
                        det_hist[hrow, 4 * k + j] = hyp_stat[k, j]
            if code > 0:
                n_ev = _emit(n_ev, t, _EV_DIVERGENT, code, obs, ev_t, ev_code, ev_ints, ev_f)
                n_ev = _emit(n_ev, t, _EV_ABORT, 0, obs, ev_t, ev_code, ev_ints, ev_f)
                status = ST_ABORTED
                break

        if not on_ground:
            ak.dcm_body_from_runway(x[SPHI], x[STHE], x[SPSI], C)
            hg_new = ak.main_gear_height(x, C, prm)
            if hg_new <= 0.0:
                on_ground = True
                t_td = t + _contact_state(
                    x_start,
                    h_gear,
                    hg_new,
                    u,
                    wind,
                    alphadot,
                    prm,
                    dt,
                    x_td,
                    work_td,
                    aux_td,
                    C,
                    F,
                    M,
                )
                _touchdown_snapshot(x_td, prm, C, obs)
                n_ev = _emit(n_ev, t_td, _EV_TOUCHDOWN, 0, obs, ev_t, ev_code, ev_ints, ev_f)
                if obs[_X] < 0.0:
                    landed_short = True
        if not (math.isfinite(x[SX]) and math.isfinite(x[SU]) and math.isfinite(x[SW])):
            status = ST_DIVERGED
            break

    n_ev = _emit(n_ev, t, _EV_END_RUN, 0, obs, ev_t, ev_code, ev_ints, ev_f)
    return n_ev, n_h, status, t


DEG_ = DEG
KT_ = KT
LB_ = LB
CH_X = CH["x_true_m"]
CH_Y = CH["y_true_m"]
CH_Z = CH["z_true_m"]
CH_VX = CH["vx_true_mps"]
CH_VY = CH["vy_true_mps"]
CH_VZ = CH["vz_true_mps"]
CH_PHI = CH["roll_true_deg"]
CH_THE = CH["pitch_true_deg"]
CH_PSI = CH["yaw_true_deg"]
CH_AX = CH["ax_true_mps2"]
CH_AY = CH["ay_true_mps2"]
CH_AZ = CH["az_true_mps2"]
CH_AIRSPEED = CH["airspeed_error_true_mps"]
CH_CTE = CH["cross_track_true_m"]
CH_DH = CH["vertical_track_true_m"]
CH_CTED = CH["cross_track_rate_true_mps"]
CH_P = CH["roll_rate_true_dps"]
CH_Q = CH["pitch_rate_true_dps"]
CH_R = CH["yaw_rate_true_dps"]
CH_DE = CH["elevator_deg"]
CH_DA = CH["aileron_deg"]
CH_DR = CH["rudder_deg"]
CH_T = CH["thrust_lb"]


# ----------------------------------------------------------------------------- plumbing


def initial_state(cfg: FindsConfig, route) -> np.ndarray:
    """ACSTAT → state vector: position from lat/lon/HIGHT, attitude, airspeed along the
    first leg's flight path (α = θ − γ, no sideslip), given thrust and body rates."""
    a = cfg.aircraft
    re_m = a.earth_radius_ft * FT
    x, y, z = latlon_to_runway(
        a.latitude_deg,
        a.longitude_deg,
        a.height_ft * FT,
        route.origin_lat_deg,
        route.origin_lon_deg,
        route.origin_h_m,
        cfg.runway.heading_deg,
        re_m,
    )
    seg = route.seg
    gamma0 = math.atan(
        (seg[0, path.H1] - seg[0, path.H0]) / seg[0, path.LEN] if seg[0, path.LEN] > 0 else 0.0
    )
    s = np.zeros(N_STATE)
    s[SX], s[SY], s[SZ] = float(x), float(y), float(z)
    s[SPHI] = a.roll_deg * DEG
    s[STHE] = a.pitch_deg * DEG
    s[SPSI] = math.remainder((a.yaw_deg - cfg.runway.heading_deg) * DEG, 2 * math.pi)
    alpha0 = s[STHE] - gamma0
    v_air = a.airspeed_kt * KT
    s[SU] = v_air * math.cos(alpha0)
    s[SW] = v_air * math.sin(alpha0)
    s[SP] = a.roll_rate_dps * DEG
    s[SQ] = a.pitch_rate_dps * DEG
    s[SR] = a.yaw_rate_dps * DEG
    s[STHR] = a.thrust_lb * LB
    return s


def _trim(x: np.ndarray, wind: np.ndarray, prm: np.ndarray) -> tuple[float, float]:
    """Elevator (q̇ = 0) and thrust (no acceleration along the flight path) at x."""
    u = np.zeros(N_CONTROL)
    dx = np.zeros(N_STATE)
    aux = np.zeros(N_AUX)
    C = np.zeros((3, 3))
    F = np.zeros(3)
    M = np.zeros(3)
    xs = x.copy()

    def res(de: float, thrust: float) -> tuple[float, float]:
        u[UE] = de
        u[UT] = thrust
        xs[STHR] = thrust
        ak.derivatives(xs, u, wind, 0.0, prm, dx, aux, C, F, M)
        v = math.hypot(xs[SU], xs[SW])
        along = (dx[SU] * xs[SU] + dx[SW] * xs[SW]) / v
        return dx[SQ], along

    de, thrust = 0.0, x[STHR]
    for _ in range(20):
        r0 = np.array(res(de, thrust))
        h = 1e-4
        ja = (np.array(res(de + h, thrust)) - r0) / h
        jb = (np.array(res(de, thrust + 10.0)) - r0) / 10.0
        J = np.column_stack([ja, jb])
        step = np.linalg.solve(J, -r0)
        de += step[0]
        thrust += step[1]
        if abs(step[0]) < 1e-9 and abs(step[1]) < 1e-3:
            break
    return de, thrust


def _warm_up(args: list) -> float:
    """Compile (or load from the cache) the kernel before the timed flight, so ``wall_s``
    measures the simulation alone; returns the seconds it took (0 once loaded)."""
    if _fly_kernel.signatures:
        return 0.0
    t0 = time.perf_counter()
    probe = [a.copy() if isinstance(a, np.ndarray) else a for a in args]
    probe[3][I_TSTOP] = 0.0  # the scalar array: a run of one tick
    _fly_kernel(*probe)
    return time.perf_counter() - t0


def fly(cfg: FindsConfig) -> RunResult:
    """Fly one run of ``cfg`` (truth-driven guidance) and return its arrays."""
    prog = cfg.program
    route = build_route(cfg.route, cfg.runway, cfg.aircraft.earth_radius_ft)
    prm = aircraft_params(cfg.aircraft)
    gains = ap.default_gains(prm[_P_MASS_KG])
    x = initial_state(cfg, route)

    wind_prm = wind_model.wind_params(cfg.wind, cfg.runway.heading_deg)
    n_steps = int(round(prog.stop_time_s / prog.dt_s))
    # one row a tick with gusts on; a single (unused) zero row otherwise
    noise = wind_model.gust_noise(cfg.wind, prog.seed, n_steps + 1 if cfg.wind.gust else 1)
    gust0 = wind_model.gust_initial_state(cfg.wind, prog.seed)
    h0 = float(height_above_sphere_nb(x[SX], x[SY], x[SZ], route.origin_h_m, route.earth_radius_m))
    wx0, wy0 = steady_wind_at(wind_prm, h0)
    wind0 = np.array([wx0, wy0, 0.0])
    # the given airspeed is air-relative: add the wind to the body-axis inertial velocity
    C = np.zeros((3, 3))
    ak.dcm_body_from_runway(x[SPHI], x[STHE], x[SPSI], C)
    x[SU : SW + 1] += C @ wind0
    de_trim, t_trim = _trim(x, wind0, prm)

    sc = np.zeros(N_SCALARS)
    sc[I_DT] = prog.dt_s
    sc[I_TSTOP] = prog.stop_time_s
    sc[I_YSTOP] = prog.rollout_stop_ft * FT
    sc[I_NTICK] = prog.history_every
    sc[I_ORIGIN_H] = route.origin_h_m
    sc[I_RADIUS] = route.earth_radius_m
    sc[I_GPIP] = cfg.runway.gpip_ft * FT
    sc[I_LOCRAN] = cfg.runway.localizer_distance_ft * FT
    sc[I_GS] = cfg.runway.glideslope_deg * DEG
    sc[I_METHOD] = route.path_method
    sc[I_NEWPATH] = 1.0 if route.new_path else 0.0
    sc[I_TANLIM] = route.tangent_limit_m
    sc[I_THETA_TRIM] = x[STHE]
    sc[I_DE_TRIM] = de_trim
    sc[I_T_TRIM] = t_trim
    sc[I_RA_HEIGHT_FT] = cfg.sensors.radar_altimeter.coverage_height_ft
    suite = sensor_model.build_suite(cfg)

    ev_t, ev_code, ev_ints, ev_f = new_buffer(MAX_EVENTS)
    n_hist = n_steps // prog.history_every + 2
    hist_t = np.zeros(n_hist)
    hist = np.zeros((n_hist, N_TRUTH_CHANNELS))
    sens_hist = np.full((n_hist, 2 * suite.n_channels), np.nan)
    nav_prm, nav_bias_type, nav_bias_var, nav_bias_of_meas = ns.navigator_arrays(cfg)
    det_prm, det_sig, det_on = ns.detector_arrays(cfg)
    nav_prm[ns.N_DET_ON] = det_on
    mls_geo = mls.geometry(cfg.sensors.mls)
    # the filter's antennas and the radar altimeter at the main gear (as the sensor reads)
    nav_geo = np.concatenate(
        [mls_geo[: mls.EL_Z + 1], [prm[_P_X_MAIN], prm[_P_Y_MAIN], prm[_P_Z_GEAR]]]
    )
    nav_hist = np.full((n_hist if prog.navigator else 1, N_NAV_KERNEL_CHANNELS + 4), np.nan)
    det_hist = np.full((n_hist if prog.navigator else 1, 6 * suite.n_channels + 12), np.nan)
    seg = route.seg.copy()

    args = [
        x,
        prm,
        gains,
        sc,
        seg,
        route.n_seg,
        route.wx,
        route.wy,
        route.wh,
        route.wv,
        route.radius,
        route.sense,
        route.is_center,
        wind_prm,
        noise,
        gust0,
        mls_geo,
        suite.ch_i,
        suite.ch_f,
        suite.ch_key,
        suite.fl_i,
        suite.fl_f,
        suite.to_unit(),
        ev_t,
        ev_code,
        ev_ints,
        ev_f,
        hist_t,
        hist,
        sens_hist,
        nav_prm,
        nav_bias_type,
        nav_bias_var,
        nav_bias_of_meas,
        nav_geo,
        nav_hist,
        det_prm,
        det_sig,
        det_hist,
    ]
    startup_s = _warm_up(args)
    t0 = time.perf_counter()
    n_ev, n_h, status, t_end = _fly_kernel(*args)
    wall = time.perf_counter() - t0
    if status == ST_DIVERGED:
        raise FloatingPointError(f"the aircraft state became non-finite at t={t_end:.2f} s")
    return RunResult(
        status=STATUS_NAMES.get(status, "stopped"),
        t_end_s=float(t_end),
        event_t_s=ev_t[:n_ev].copy(),
        event_code=ev_code[:n_ev].copy(),
        event_ints=ev_ints[:n_ev].copy(),
        event_floats=ev_f[:n_ev].copy(),
        history_t_s=hist_t[:n_h].copy(),
        history=hist[:n_h].copy(),
        wall_s=wall,
        startup_s=startup_s,
        sensors=SensorRecord(
            params=sensor_model.param_rows(suite),
            failures=sensor_model.failure_rows(suite),
            channels=sensor_model.history_channels(suite),
            history=sens_hist[:n_h].copy(),
        ),
        navigator=_navigator_record(
            cfg, route, nav_hist[:n_h], hist_t[:n_h], suite.channels, det_hist[:n_h]
        )
        if prog.navigator
        else None,
    )


def _navigator_record(
    cfg: FindsConfig, route, nav_hist: np.ndarray, t: np.ndarray, channels, det_hist: np.ndarray
) -> NavigatorRecord:
    """The filter's history with the latitude/longitude estimates (Table 6 group 9) and the
    detectors' (groups 7-8)."""
    from finds.geo import runway_to_latlon
    from finds.navigator.detector_history import detector_record

    h = nav_hist.copy()
    lat, lon, _ = runway_to_latlon(
        h[:, NAV_EST], h[:, NAV_EST + 1], h[:, NAV_EST + 2], route.origin_lat_deg,
        route.origin_lon_deg, route.origin_h_m, cfg.runway.heading_deg, route.earth_radius_m,
    )  # fmt: skip
    h[:, N_NAV_KERNEL_CHANNELS] = lat
    h[:, N_NAV_KERNEL_CHANNELS + 1] = lon
    if len(t) > 1:
        h[:, N_NAV_KERNEL_CHANNELS + 2] = np.gradient(lat, t)
        h[:, N_NAV_KERNEL_CHANNELS + 3] = np.gradient(lon, t)
    det_channels, det_data = detector_record(cfg, channels, det_hist)
    return NavigatorRecord(
        history=h,
        bias_states=tuple(cfg.navigator.bias_states),
        detector_channels=det_channels,
        detector_history=det_data,
    )
