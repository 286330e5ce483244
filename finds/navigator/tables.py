"""The navigator's start-up values and detector parameters: users' guide Fig. 8 Tables
II-V.

**Table II** (no-fail filter state initial conditions), one row per filter state and per
bias-filter state: the initial estimation error (true − estimated) and the initial
uncertainty σ. The navigation estimate starts at the truth plus the error drawn from SDXIC
(:func:`finds.navigator.setup.navigator_arrays`), so its error is minus that draw; its σ is
SDPIC. The bias filter starts at b̂ = 0, so a bias state's error is the actual bias the
filter sees: the active replica 1's drawn bias for an input (accelerometers, rate gyros),
the mean of the replicas' drawn biases for an output (the bias of the averaged
measurement); its σ is the prior (PBF0I, or the sensor models' with ``bias_sd: []``). A
misalignment coefficient's error is replica 1's T_M element, a scale-factor error's the
drawn scale factor of replica 1 (both fractions, unit "1").

**Table III** (no-fail filter noise and initial bias levels), one row per process noise
(the six input samples, the two wind random walks) and per measurement: the noise σ of
one replica the filter uses (SIG or its sensor-suite defaults), the average bias of the
replicas used (as in Table II) and the number of replications used (1 for the inputs, the
active replica; the family's replicas for the outputs, 0 for the attitudes without
IIMUF). The IAS noise is multiplicative: ``noise_sd`` is SDMNAS × the configured airspeed
(AIRSPE), as FINDS printed it, and ``noise_sd_relative`` holds SDMNAS; the filter scales
it by the predicted airspeed at each update. Time-correlated MLS noise (IWHMLS=0) gives
its σ and ``noise_correlation_time_s``. The wind random walks are per square-root second.

**Table IV** (detector parameters, when the detectors run: ICNTRL = 0), two header rows
(the decision window WINDOW; whether the detectors assume white or coloured MLS noise) and
one row per Table 1 sensor type: the a-priori failure probability PRIORI, the estimation
window KMXEWH × WINDOW, the decision threshold λ* = 2 ln((1 − P)/P) of the GLR statistic
(χ²(1) under no failure; a failure is declared when λ > λ*, i.e. λ/2 > ln((1 − P)/P)) and
the "estimation information" as the σ of the failure level estimated from one full
estimation window of a replica's parity (:func:`_estimate_sd`; None for the inputs, whose
detectors follow the filter's innovations, and for a type with one replica). FINDS' PBFIC
(initial information of the level estimators) has no counterpart: the estimators start
with none. Three "simultaneous multiple failures" rows give PRIORJ for the MLS types; the
detectors have no such hypothesis, so PRIORJ is echoed but not used.

**Table V** (sensor healer parameters), a header row (the healer window KMXHLR × WINDOW)
and per type BTHRSH, FTHRSH and the healer's decision threshold: a failed replica is
readmitted when its parity's mean level over a healing window is below (BTHRSH +
FTHRSH)/2, in the sensor's unit (FINDS printed a likelihood threshold in square units).
The inputs are not healed.

Values are in the guide's units (m, m/s, deg, m/s^2, deg/s), the units of
``sensor_params``; "not applicable" is None. The rows are the ``navigator_params`` table
(:mod:`finds.store.schemas`) and the summary's Tables II-V (:mod:`finds.summary`).
"""

from __future__ import annotations

import math

import numpy as np

from finds.config import FindsConfig
from finds.navigator import kernels as nk
from finds.navigator import setup as ns
from finds.result import RunResult
from finds.sensors.catalog import BY_NAME, SENSORS
from finds.units import KT

# (variable, label as in Fig. 8, unit) of the 11 filter states
STATES: tuple[tuple[str, str, str], ...] = (
    ("x", "x-rw", "m"),
    ("y", "y-rw", "m"),
    ("z", "z-rw", "m"),
    ("vx", "x-dot-rw", "m/s"),
    ("vy", "y-dot-rw", "m/s"),
    ("vz", "z-dot-rw", "m/s"),
    ("roll", "phi", "deg"),
    ("pitch", "theta", "deg"),
    ("yaw", "psi", "deg"),
    ("wind_x", "x-wind-rw", "m/s"),
    ("wind_y", "y-wind-rw", "m/s"),
)
# Fig. 8's label of each Table 1 sensor type
LABELS: dict[str, str] = {
    "accel_x": "x-accel",
    "accel_y": "y-accel",
    "accel_z": "z-accel",
    "rate_gyro_p": "P-gyro",
    "rate_gyro_q": "Q-gyro",
    "rate_gyro_r": "R-gyro",
    "mls_azimuth": "MLS azim",
    "mls_elevation": "MLS el",
    "mls_range": "MLS rng",
    "airspeed": "IAS",
    "attitude_phi": "IMU phi",
    "attitude_theta": "IMU theta",
    "attitude_psi": "IMU psi",
    "radar_altimeter": "Radar alt",
}
WIND_UNIT = "m/s/sqrt(s)"  # SIG(7..8): the wind random walk per square-root second
INPUTS: tuple[str, ...] = tuple(s.name for s in SENSORS[:6])
OUTPUTS: tuple[str, ...] = tuple(s.name for s in SENSORS[6:])

# the columns of every row, in the order of the navigator_params table
COLUMNS: tuple[str, ...] = (
    "summary_table",  # "II" .. "V" (not "table": a reserved word in SQL)
    # II: state | bias; III: process_noise | measurement_noise; IV: header | single_failure
    # | dual_failure; V: header | healer
    "section",
    "row_index",  # position within its table (Fig. 8's order)
    "variable",  # state name, sensor name, wind_x/wind_y or an input-error state name
    "label",  # Fig. 8's label
    "sensor",  # the sensor type the row concerns (catalog name), None for states and wind
    "bias_type",  # II bias rows: the bias-filter state's type (Table 1 1..14, 15..32)
    "unit",
    "initial_error",  # II: true − estimated at turn-on
    "initial_sd",  # II: initial σ (SDPIC, PBF0I)
    "noise_sd",  # III: noise σ of one replica (SIG); IV: the detectors' (the sensor model's)
    "noise_sd_relative",  # III, IV: IAS σ as a fraction of the (predicted) airspeed
    "noise_correlation_time_s",  # III, IV: τ of time-correlated MLS noise
    "average_bias",  # III: actual bias of the replicas used
    "replicas_used",  # III: replications used (None for the wind); IV: replicas configured
    "prior",  # IV: a-priori failure probability (PRIORI; PRIORJ for dual failures)
    "window_s",  # IV: estimation window KMXEWH x WINDOW (header: WINDOW); V: KMXHLR x WINDOW
    "estimate_sd",  # IV: σ of a failure-level estimate from one estimation window
    "chi2_threshold",  # IV: λ* = 2 ln((1 − P)/P), the GLR statistic's decision threshold
    "bias_threshold",  # V: BTHRSH
    "failure_threshold",  # V: FTHRSH
    "heal_threshold",  # V: the healer's decision threshold (BTHRSH + FTHRSH)/2
    "note",
)

_PAIR_AXES = {"rate_gyro": "pqr", "accelerometer": "xyz"}


def _row(**values: object) -> dict:
    unknown = set(values) - set(COLUMNS)
    if unknown:
        raise KeyError(f"not a navigator_params column: {sorted(unknown)}")
    row = {c: values.get(c) for c in COLUMNS}
    for c, v in row.items():
        if isinstance(v, np.floating):
            row[c] = float(v)
    return row


class _Drawn:
    """The drawn sensor parameters of a run (``result.sensors.params``) by sensor and
    replica."""

    def __init__(self, result: RunResult) -> None:
        self.rows = {(p["sensor"], p["replica"]): p for p in result.sensors.params}

    def bias(self, sensor: str, replicas: int) -> float | None:
        """Mean drawn bias of replicas 1..replicas (the unit of ``sensor_params``)."""
        values = [
            self.rows[(sensor, r)]["bias"]
            for r in range(1, replicas + 1)
            if (sensor, r) in self.rows
        ]
        return float(np.mean(values)) if values else None

    def value(self, sensor: str, column: str) -> float | None:
        """Replica 1's ``column`` (scale factor, misalignment element)."""
        row = self.rows.get((sensor, 1))
        return None if row is None or row[column] is None else float(row[column])


def replicas_used(cfg: FindsConfig, sensor: str) -> int:
    """Replications of ``sensor`` the filter uses: the active replica of an input, every
    replica of an output (none of the attitudes without IIMUF)."""
    s = BY_NAME[sensor]
    n = int(getattr(cfg.sensors, s.family).replicas)
    if s.index <= 6:
        return min(n, 1)
    if s.family == "attitude_gyro" and not cfg.navigator.use_imu_attitude:
        return 0
    return n


def _seen_bias(cfg: FindsConfig, drawn: _Drawn, sensor: str) -> float | None:
    """The bias the filter sees: an input's active replica's, an output's averaged one."""
    s = BY_NAME[sensor]
    n = 1 if s.index <= 6 else int(getattr(cfg.sensors, s.family).replicas)
    return drawn.bias(sensor, n)


def _bias_state(cfg: FindsConfig, drawn: _Drawn, t: int, var: float) -> dict:
    """Table II row of a bias-filter state of type ``t`` with prior variance ``var`` (SI)."""
    if t <= len(SENSORS):
        s = SENSORS[t - 1]
        return _row(
            variable=s.name,
            label=LABELS[s.name],
            sensor=s.name,
            unit=s.unit,
            initial_error=_seen_bias(cfg, drawn, s.name),
            initial_sd=math.sqrt(var) / s.si,
        )
    if t >= nk.T_RG_SCALE:
        gyro = t < nk.T_LA_SCALE
        i = t - (nk.T_RG_SCALE if gyro else nk.T_LA_SCALE)
        sensor = INPUTS[i + 3 if gyro else i]
        family = "rate_gyro" if gyro else "accelerometer"
        return _row(
            variable=f"{family}_scale_factor_{_PAIR_AXES[family][i]}",
            label=f"{LABELS[sensor]} s.f.",
            sensor=sensor,
            unit="1",
            initial_error=drawn.value(sensor, "scale_factor"),
            initial_sd=math.sqrt(var),
        )
    gyro = t < nk.T_LA_MISALIGN
    m = t - (nk.T_RG_MISALIGN if gyro else nk.T_LA_MISALIGN)
    i, k = int(nk.PAIR_I[m]), int(nk.PAIR_K[m])
    family = "rate_gyro" if gyro else "accelerometer"
    axes = _PAIR_AXES[family]
    sensor = INPUTS[i + 3 if gyro else i]
    return _row(
        variable=f"{family}_misalignment_{axes[i]}{axes[k]}",
        label=f"{'gyro' if gyro else 'accel'} mis. {axes[i]}{axes[k]}",
        sensor=sensor,
        unit="1",
        # u_i,measured = u_i + m_ik u_k: the (i, k) element of replica 1's T_M (eq. 2)
        initial_error=drawn.value(sensor, f"misalignment_{i + 1}{k + 1}"),
        initial_sd=math.sqrt(var),
    )


def navigator_param_rows(cfg: FindsConfig, result: RunResult) -> list[dict]:
    """Fig. 8 Tables II and III, and IV and V when the detectors run (ICNTRL = 0), as rows
    (:data:`COLUMNS`); [] when the navigator did not run."""
    if result.navigator is None:
        return []
    p, bias_type, bias_var, _ = ns.navigator_arrays(cfg)
    drawn = _Drawn(result)
    table_ii: list[dict] = []
    for i, (name, label, unit) in enumerate(STATES):
        f = ns.STATE_TO_SI[i]
        table_ii.append(
            _row(
                section="state",
                variable=name,
                label=label,
                unit=unit,
                initial_error=-float(p[ns.N_INIT_ERR + i]) / f,
                initial_sd=float(p[ns.N_P0 + i]) / f,
            )
        )
    for t, var in zip(bias_type, bias_var, strict=True):
        row = _bias_state(cfg, drawn, int(t), float(var))
        row.update(section="bias", bias_type=int(t))
        table_ii.append(row)

    table_iii: list[dict] = []
    for i, name in enumerate(INPUTS):
        s = BY_NAME[name]
        n = replicas_used(cfg, name)
        table_iii.append(
            _row(
                section="process_noise",
                variable=name,
                label=LABELS[name],
                sensor=name,
                unit=s.unit,
                noise_sd=math.sqrt(p[ns.N_INPUT_VAR + i]) / s.si,
                average_bias=drawn.bias(name, n) if n else None,
                replicas_used=n,
            )
        )
    for i, (name, label) in enumerate((("wind_x", "x-wind-rw"), ("wind_y", "y-wind-rw"))):
        table_iii.append(
            _row(
                section="process_noise",
                variable=name,
                label=label,
                unit=WIND_UNIT,
                noise_sd=math.sqrt(p[ns.N_WIND_VAR + i]),
            )
        )
    correlated = p[ns.N_GM_A] > 0.0
    for i, name in enumerate(OUTPUTS):
        s = BY_NAME[name]
        n = replicas_used(cfg, name)
        var = p[ns.N_GM_VAR + i] if correlated and i < 3 else p[ns.N_MEAS_VAR + i]
        relative = float(p[ns.N_IAS_REL]) if name == "airspeed" and p[ns.N_IAS_REL] > 0 else None
        sd = math.sqrt(var) / s.si
        if relative is not None:
            sd = relative * cfg.aircraft.airspeed_kt * KT
        table_iii.append(
            _row(
                section="measurement_noise",
                variable=name,
                label=LABELS[name],
                sensor=name,
                unit=s.unit,
                noise_sd=sd,
                noise_sd_relative=relative,
                noise_correlation_time_s=(
                    float(cfg.sensors.mls.noise_correlation_time_s)
                    if correlated and i < 3
                    else None
                ),
                average_bias=drawn.bias(name, n) if n else None,
                replicas_used=n,
            )
        )
    parts = [("II", table_ii), ("III", table_iii)]
    # Tables IV-V describe the likelihood-ratio bank (the baseline has neither)
    if cfg.navigator.detectors and cfg.navigator.detector == "glr":
        table_iv, table_v = detector_rows(cfg)
        parts += [("IV", table_iv), ("V", table_v)]
    rows = []
    for table, part in parts:
        for j, row in enumerate(part):
            row.update(summary_table=table, row_index=j)
            rows.append(row)
    return rows


_DUAL = ("mls_azimuth", "mls_elevation", "mls_range")  # PRIORJ's order
INPUTS_OFF = "input detectors off"
NOT_HEALED = "inputs are not healed"
PRIORJ_UNUSED = "not used: no simultaneous-failure hypothesis"


def chi2_threshold(prior: float) -> float:
    """λ* = 2 ln((1 − P)/P): a failure of prior P is declared when the GLR statistic λ
    (χ²(1) under no failure) exceeds it, i.e. when its posterior odds beat "no failure"."""
    return 2.0 * math.log((1.0 - prior) / prior)


def _estimate_sd(var: float, a: float, n: int, ticks: int) -> float:
    """σ of the failure level ν̂ a replica's parity detector estimates from one full
    estimation window of ``ticks`` samples, for an onset at the window's start: the parity
    against the mean of the n − 1 others has variance σ² n/(n − 1); the whitened parity
    w_k = p_k − a p_{k−1} has variance q = (1 − a²) var p and the signature 1 then 1 − a
    (:func:`finds.navigator.detect._glr_scan`). White noise (a = 0): σ √(n/(n−1)) / √N."""
    q = (1.0 - a * a) * var * n / (n - 1)
    return math.sqrt(q / (1.0 + (ticks - 1) * (1.0 - a) ** 2))


def detector_rows(cfg: FindsConfig) -> tuple[list[dict], list[dict]]:
    """Fig. 8 Tables IV (detector parameters) and V (sensor healer parameters), without
    their ``summary_table`` and ``row_index``; values in the guide's units."""
    nav = cfg.navigator
    det, sig, _ = ns.detector_arrays(cfg)
    white = bool(cfg.sensors.mls.white_noise)
    tau = None if white else float(cfg.sensors.mls.noise_correlation_time_s)
    table_iv = [
        _row(
            section="header",
            variable="decision_window",
            label="Detector Window Length",
            unit="s",
            window_s=float(nav.window_s),
        ),
        _row(
            section="header",
            variable="mls_noise",
            label="Detectors assume MLS noise is",
            unit="s",
            noise_correlation_time_s=tau,
            note="WHITE" if white else "COLORED",
        ),
    ]
    heal_s = float(nav.healing_windows * nav.window_s)
    table_v = [
        _row(
            section="header",
            variable="healer_window",
            label="Healer Window Length",
            unit="s",
            window_s=heal_s,
        )
    ]
    for m, s in enumerate(SENSORS):
        n = int(getattr(cfg.sensors, s.family).replicas)
        var, a = float(sig[0, m]), float(sig[1, m])
        relative = None
        if var < 0.0:  # multiplicative airspeed noise: shown at AIRSPE, as in Table III
            relative = math.sqrt(-var)
            var = (relative * cfg.aircraft.airspeed_kt * KT) ** 2
        else:
            var /= s.si**2
        est_sd, note = None, None
        if s.index <= 6:
            note = None if nav.detect_inputs else INPUTS_OFF
        elif n >= 2:
            est_sd = _estimate_sd(var, a, n, int(det[m, 0]))
        else:
            note = "one replica: the filter's innovations"
        table_iv.append(
            _row(
                section="single_failure",
                variable=s.name,
                label=LABELS[s.name],
                sensor=s.name,
                unit=s.unit,
                noise_sd=math.sqrt(var),
                noise_sd_relative=relative,
                noise_correlation_time_s=tau if 7 <= s.index <= 9 else None,
                replicas_used=n,
                prior=float(nav.failure_prior[m]),
                window_s=float(nav.estimation_windows[m] * nav.window_s),
                estimate_sd=est_sd,
                chi2_threshold=chi2_threshold(nav.failure_prior[m]),
                note=note,
            )
        )
        bth, fth = float(nav.bias_threshold[m]), float(nav.failure_threshold[m])
        heal_note = None
        if s.index <= 6:
            heal_note = NOT_HEALED if nav.detect_inputs else f"{INPUTS_OFF}; {NOT_HEALED}"
        table_v.append(
            _row(
                section="healer",
                variable=s.name,
                label=LABELS[s.name],
                sensor=s.name,
                unit=s.unit,
                window_s=heal_s,
                bias_threshold=bth,
                failure_threshold=fth,
                heal_threshold=0.5 * (bth + fth),
                note=heal_note,
            )
        )
    for name, prior in zip(_DUAL, nav.dual_failure_prior, strict=True):
        s = BY_NAME[name]
        table_iv.append(
            _row(
                section="dual_failure",
                variable=name,
                label=LABELS[name],
                sensor=name,
                unit=s.unit,
                prior=float(prior),
                note=PRIORJ_UNUSED,
            )
        )
    return table_iv, table_v


def initial_conditions(cfg: FindsConfig, result: RunResult) -> list[dict]:
    """Fig. 8 Table II: the no-fail filter state initial conditions."""
    return [r for r in navigator_param_rows(cfg, result) if r["summary_table"] == "II"]


def noise_levels_table(cfg: FindsConfig, result: RunResult) -> list[dict]:
    """Fig. 8 Table III: the no-fail filter noise and initial bias levels."""
    return [r for r in navigator_param_rows(cfg, result) if r["summary_table"] == "III"]


def detector_table(cfg: FindsConfig, result: RunResult) -> list[dict]:
    """Fig. 8 Table IV: the detector parameters ([] without the detectors)."""
    return [r for r in navigator_param_rows(cfg, result) if r["summary_table"] == "IV"]


def healer_table(cfg: FindsConfig, result: RunResult) -> list[dict]:
    """Fig. 8 Table V: the sensor healer parameters ([] without the detectors)."""
    return [r for r in navigator_param_rows(cfg, result) if r["summary_table"] == "V"]
