"""Plumbing of the no-fail filter: ``navigator`` (FILTIN) and ``sensors`` config → arrays.

The filter turns on with the MLS (users' guide Fig. 9: MLS turn-on and filter-detector
turn-on at 35.25 s). Its initial estimate is the true state plus an error drawn from
SDXIC (stream ``("navigator", "initial_error")``), with the covariance diag(SDPIC²); the
bias filter starts at b̂ = 0 with diag(PBF0I²). Noise levels follow SIG, whose guide
defaults come from the sensor suite: SDNLA and SDNRG per input sample, SDNML for the MLS,
SDMNAS of the predicted airspeed for the IAS (its noise is multiplicative), SDNAG for the
attitude, SDNRA for the radar altimeter. An attitude gyro's normal operating bias that is
not a bias state is added in quadrature to its noise. An output at its stop limit is not
used (the engine skips it).

The MLS noise is time-correlated (IWHMLS=0: first-order Gauss-Markov, correlation time
τ): the filter carries it as three Gauss-Markov states of the averaged azimuth, elevation
and range noise, with a = exp(−dt/τ), σ² = SIG²/n per average of n replicas, and a white
floor of (0.01 σ)² on the measurement. FINDS 3.0 instead doubled σ (Fig. 8 Table III);
docs/navigator.md shows the over-confidence that leaves. With white MLS noise (IWHMLS=1)
the noise states stay at zero and σ is the measurement's white noise.
"""

from __future__ import annotations

import math

import numpy as np

from finds import streams
from finds.config import FindsConfig
from finds.navigator import kernels as nk
from finds.navigator import model as nm
from finds.sensors.catalog import BY_NAME
from finds.units import DEG, G0, KT

# parameter array layout
(
    N_ON,  # 1: the filter runs (FILTER)
    N_GUIDE,  # 1: guidance reads the estimates (IEST=1)
    N_IMU,  # 1: attitude measurements are used (IIMUF)
    N_HRADAR,  # m
    N_POSBND,  # m
    N_VELBND,  # m/s
    N_ANGBND,  # rad
) = range(7)
N_INPUT_VAR = 7  # 6 per-sample input variances
N_WIND_VAR = 13  # 2 wind random-walk variance rates
N_MEAS_VAR = 15  # 8 per-replica measurement variances (Table 1 order)
N_INIT_ERR = 23  # 11 initial estimation errors (drawn)
N_P0 = 34  # 11 initial standard deviations
N_GM_A = 45  # 3 MLS noise-state transition factors a = exp(-dt/τ) (0: white MLS noise)
N_GM_VAR = 48  # 3 MLS noise variances of one replica (σ²)
N_IAS_REL = 51  # SDMNAS as a fraction: the IAS σ is this times the predicted airspeed
N_DET_ON = 52  # 1: the failure detectors run (ICNTRL = 0)
N_WINDOW = 53  # WINDOW (s)
N_DET_INPUTS = 54  # 1: the input detectors run
N_GATE = 55  # the baseline's innovation gate (σ); 0: the likelihood-ratio bank
N_MAX_REDUNDANCY = 56  # replicas of a type the filter and detectors use (1..3)
N_DET_RAMPS = 57  # 1: single MLS and radar-altimeter replicas have a ramp hypothesis
N_NAV_PRM = 58
MLS_WHITE_FLOOR = 1e-4  # white measurement variance of correlated MLS, in units of σ²

# Table 1 sensor type of each filter measurement (az, el, rng, IAS, φ, θ, ψ, RA)
MEAS_TYPE = np.array([7, 8, 9, 10, 11, 12, 13, 14], dtype=np.int64)
# SI factor of each element of Table-1-ordered vectors in the guide's units (PBF0I):
# 3 m/s², 3 deg/s, 2 deg, m, m/s, 3 deg, m
TYPE_TO_SI = np.array([1.0] * 3 + [DEG] * 3 + [DEG] * 2 + [1.0, 1.0] + [DEG] * 3 + [1.0])
# the same for the states (SDXIC, SDPIC: 3 m, 3 m/s, 3 deg, 2 m/s)
STATE_TO_SI = np.array([1.0] * 6 + [DEG] * 3 + [1.0] * 2)
# the same for the measurements (SIG 9..16: deg, deg, m, m/s, 3 deg, m)
MEAS_TO_SI = np.array([DEG, DEG, 1.0, 1.0, DEG, DEG, DEG, 1.0])


def noise_levels(cfg: FindsConfig) -> tuple[np.ndarray, np.ndarray]:
    """(per-sample input σ (6, SI), per-replica measurement σ (8, SI)) from SIG or its
    guide defaults."""
    nav, s = cfg.navigator, cfg.sensors
    acc = (
        np.asarray(nav.input_noise_sd_mps2)
        if nav.input_noise_sd_mps2
        else np.asarray(s.accelerometer.noise_sd_g[:3]) * G0
    )
    gyro = (
        np.asarray(nav.input_noise_sd_dps) * DEG
        if nav.input_noise_sd_dps
        else np.asarray(s.rate_gyro.noise_sd_dps[:3]) * DEG
    )
    if nav.measurement_noise_sd:
        meas = np.asarray(nav.measurement_noise_sd) * MEAS_TO_SI
    else:
        mls_sd = np.asarray(s.mls.noise_sd[:3]) * np.array([DEG, DEG, 1.0])
        att = np.asarray(s.attitude_gyro.noise_sd_deg[:3]) * DEG
        biased = {BY_NAME[n].index for n in nav.bias_states if n in BY_NAME}
        att_bias = np.asarray(s.attitude_gyro.bias_sd_deg[:3]) * DEG
        for i in range(3):
            if 11 + i not in biased:
                att[i] = math.hypot(att[i], att_bias[i])
        ias = s.airspeed.noise_sd_percent[0] / 100.0 * cfg.aircraft.airspeed_kt * KT
        meas = np.concatenate([mls_sd, [ias], att, [s.radar_altimeter.noise_sd_m[0]]])
    return np.concatenate([acc, gyro]), meas


# misalignment angle (SDTM order xy, xz, yx, yz, zx, zy) behind each off-diagonal
# coefficient m_ik in the pair order of finds.navigator.kernels.PAIR_I/PAIR_K: eq. (2)'s
# T_M has m_01 = -θyz, m_02 = θzy, m_10 = θxz, m_12 = θzx, m_20 = -θxy, m_21 = θyx
_PAIR_ANGLE = (3, 5, 1, 4, 0, 2)


def matched_bias_sd(cfg: FindsConfig) -> np.ndarray:
    """Prior σ (SI, Table 1 order) of the biases the filter sees, from the sensor models:
    an input's bias is the active replica's (replica 1: SDBLA, SDBRG), an output's the
    bias of the average of its replicas (SDBML, SDBAS, SDBAG, SDBRA: √(Σ σ_r²)/n)."""
    s = cfg.sensors

    def averaged(values, n_axes: int, axis: int, replicas: int) -> float:
        v = np.asarray(values, dtype=np.float64)
        n = max(replicas, 1)
        return float(np.sqrt(np.sum(v[axis : n * n_axes : n_axes][:n] ** 2)) / n)

    out = np.zeros(14)
    out[0:3] = np.asarray(s.accelerometer.bias_sd_g[:3]) * G0
    out[3:6] = np.asarray(s.rate_gyro.bias_sd_dps[:3]) * DEG
    for i, f in enumerate((DEG, DEG, 1.0)):
        out[6 + i] = averaged(s.mls.bias_sd, 3, i, s.mls.replicas) * f
    out[9] = averaged(s.airspeed.bias_sd_mps, 1, 0, s.airspeed.replicas)
    for i in range(3):
        out[10 + i] = averaged(s.attitude_gyro.bias_sd_deg, 3, i, s.attitude_gyro.replicas) * DEG
    out[13] = averaged(s.radar_altimeter.bias_sd_m, 1, 0, s.radar_altimeter.replicas)
    return out


def bias_layout(cfg: FindsConfig) -> tuple[np.ndarray, np.ndarray]:
    """(bias type of each bias-filter state, prior variances (SI)) from INOBPS and PBF0I
    (PBF0I = [] takes them from the sensor models, :func:`matched_bias_sd`); a misalignment
    entry expands to its triad's six coefficients with SDTM priors, a scale-factor entry to
    its three errors with SDSF priors."""
    nav, s = cfg.navigator, cfg.sensors
    bias_sd = np.asarray(nav.bias_sd) * TYPE_TO_SI if nav.bias_sd else matched_bias_sd(cfg)
    types: list[int] = []
    var: list[float] = []
    for name in nav.bias_states:
        if name in ("rate_gyro_scale_factor", "accelerometer_scale_factor"):
            gyro = name == "rate_gyro_scale_factor"
            section = s.rate_gyro if gyro else s.accelerometer
            base = nk.T_RG_SCALE if gyro else nk.T_LA_SCALE
            for i in range(3):
                types.append(base + i)
                var.append((0.01 * float(section.scale_factor_sd_percent[i])) ** 2)
        elif name in ("rate_gyro_misalignment", "accelerometer_misalignment"):
            gyro = name == "rate_gyro_misalignment"
            section = s.rate_gyro if gyro else s.accelerometer
            base = nk.T_RG_MISALIGN if gyro else nk.T_LA_MISALIGN
            sd = np.asarray(section.misalignment_sd_deg, dtype=np.float64) * DEG
            for m in range(6):
                types.append(base + m)
                var.append(float(sd[_PAIR_ANGLE[m]]) ** 2)
        else:
            t = BY_NAME[name].index
            types.append(t)
            var.append(float(bias_sd[t - 1]) ** 2)
    return np.array(types, dtype=np.int64), np.array(var, dtype=np.float64)


def navigator_arrays(cfg: FindsConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(parameters, bias types, bias prior variances, measurement → bias index)."""
    nav, prog = cfg.navigator, cfg.program
    p = np.zeros(N_NAV_PRM)
    p[N_ON] = 1.0 if prog.navigator else 0.0
    p[N_GUIDE] = 1.0 if prog.guidance_source == "estimate" else 0.0
    p[N_IMU] = 1.0 if nav.use_imu_attitude else 0.0
    p[N_HRADAR] = nav.radar_height_m
    p[N_WINDOW] = nav.window_s
    p[N_DET_INPUTS] = 1.0 if nav.detect_inputs else 0.0
    p[N_DET_RAMPS] = 1.0 if nav.detect_ramps else 0.0
    p[N_GATE] = nav.gate_sigmas if nav.detector == "innovation_gate" else 0.0
    p[N_MAX_REDUNDANCY] = nav.max_redundancy
    p[N_POSBND] = nav.position_bound_m
    p[N_VELBND] = nav.velocity_bound_mps
    p[N_ANGBND] = nav.angle_bound_deg * DEG
    inputs, meas = noise_levels(cfg)
    p[N_INPUT_VAR : N_INPUT_VAR + 6] = inputs**2
    p[N_WIND_VAR : N_WIND_VAR + 2] = np.asarray(nav.wind_noise_sd_mps) ** 2
    p[N_MEAS_VAR : N_MEAS_VAR + 8] = meas**2
    s = cfg.sensors
    if not nav.measurement_noise_sd:
        p[N_IAS_REL] = s.airspeed.noise_sd_percent[0] / 100.0
    if not s.mls.white_noise:
        dt_mls = s.mls.sample_time_s or prog.dt_s
        p[N_GM_A : N_GM_A + 3] = math.exp(-dt_mls / s.mls.noise_correlation_time_s)
        p[N_GM_VAR : N_GM_VAR + 3] = meas[:3] ** 2
        p[N_MEAS_VAR : N_MEAS_VAR + 3] = MLS_WHITE_FLOOR * meas[:3] ** 2
    sdx = np.asarray(nav.initial_error_sd) * STATE_TO_SI
    draw = streams.stream(prog.seed, "navigator", "initial_error").standard_normal(nm.NX)
    p[N_INIT_ERR : N_INIT_ERR + nm.NX] = sdx * draw
    p[N_P0 : N_P0 + nm.NX] = np.asarray(nav.initial_sd) * STATE_TO_SI
    bias_type, bias_var = bias_layout(cfg)
    bias_of_meas = -np.ones(nm.NY, dtype=np.int64)
    for j, t in enumerate(bias_type):
        if 7 <= t <= 14:
            bias_of_meas[t - 7] = j
    return p, bias_type, bias_var.reshape(-1), bias_of_meas


def detector_arrays(cfg: FindsConfig) -> tuple[np.ndarray, np.ndarray, float]:
    """(per sensor type (Table 1 row t − 1) the detector row (window ticks, λ threshold,
    BTHRSH, FTHRSH, healing ticks, λ threshold of a simultaneous MLS failure) in SI; per
    type one replica's noise variance (row 0; the airspeed's relative to the speed when its
    noise is multiplicative, flagged negative), Gauss-Markov factor (row 1, 0 for white
    noise), for the inputs misalignment and scale-factor σ (rows 2-3), for the outputs one
    replica's normal-bias variance σ_b² (row 4, the turn-on test); 1 if the detectors
    run).

    The threshold is the Bayes decision against "no failure" with prior P = PRIORI:
    λ/2 > ln((1 − P)/P)."""
    nav, s, dt = cfg.navigator, cfg.sensors, cfg.program.dt_s
    det = np.zeros((14, 6))
    for m in range(14):
        p = nav.failure_prior[m]
        # column 5: the simultaneous-failure threshold of the MLS types (PRIORJ)
        pj = nav.dual_failure_prior[m - 6] if 6 <= m <= 8 and nav.simultaneous_mls else 0.0
        det[m, 5] = 2.0 * math.log((1.0 - pj) / pj) if pj > 0.0 else math.inf
        det[m, 0] = max(1, round(nav.estimation_windows[m] * nav.window_s / dt))
        det[m, 1] = 2.0 * math.log((1.0 - p) / p)
        det[m, 2] = nav.bias_threshold[m] * TYPE_TO_SI[m]
        det[m, 3] = nav.failure_threshold[m] * TYPE_TO_SI[m]
        det[m, 4] = max(1, round(nav.healing_windows * nav.window_s / dt))
    # row 0: variance, row 1: Gauss-Markov factor a, rows 2-3 (inputs): misalignment σ (rad)
    # and scale-factor σ (fraction) of one replica
    sig = np.zeros((5, 14))
    for base, section in ((0, s.accelerometer), (3, s.rate_gyro)):
        sig[2, base : base + 3] = max(section.misalignment_sd_deg) * DEG
        sig[3, base : base + 3] = np.asarray(section.scale_factor_sd_percent[:3]) / 100.0
    sig[0, 0:3] = (np.asarray(s.accelerometer.noise_sd_g[:3]) * G0) ** 2
    sig[0, 3:6] = (np.asarray(s.rate_gyro.noise_sd_dps[:3]) * DEG) ** 2
    sig[0, 6:9] = (np.asarray(s.mls.noise_sd[:3]) * np.array([DEG, DEG, 1.0])) ** 2
    sig[0, 9] = -((s.airspeed.noise_sd_percent[0] / 100.0) ** 2)
    sig[0, 10:13] = (np.asarray(s.attitude_gyro.noise_sd_deg[:3]) * DEG) ** 2
    sig[0, 13] = s.radar_altimeter.noise_sd_m[0] ** 2
    sig[4, 6:9] = (np.asarray(s.mls.bias_sd[:3]) * np.array([DEG, DEG, 1.0])) ** 2
    sig[4, 9] = s.airspeed.bias_sd_mps[0] ** 2
    sig[4, 10:13] = (np.asarray(s.attitude_gyro.bias_sd_deg[:3]) * DEG) ** 2
    sig[4, 13] = s.radar_altimeter.bias_sd_m[0] ** 2
    if not s.mls.white_noise:
        sig[1, 6:9] = math.exp(-(s.mls.sample_time_s or dt) / s.mls.noise_correlation_time_s)
    on = 1.0 if (cfg.program.navigator and nav.detectors) else 0.0
    return det, sig, on
