"""History channel catalog: names, units, Table 6 groups and FINDS mnemonics.

One source of truth for the ``history`` and ``channels`` tables. The truth kernel fills
every channel of :data:`TRUTH_CHANNELS` in this order; ``program.history_groups``
selects which groups are written.

Group 18 ("Measurement ERROR histories?") holds, for every simulated replica of every
sensor type, its measurement and its measurement error (measured minus true, Table 6's
AXE1 ... RAE1, which FINDS kept for the first replica only): :data:`SENSOR_CHANNELS`
lists all that can exist (three replicas of the fourteen types); a run writes only its
simulated replicas. Measurement mnemonics (``AXM1``) are new; error mnemonics follow
Table 6 with the replica number (``AXE2`` is replica 2).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Channel:
    name: str
    group: str  # Table 6 prompting-question group, as a key of HISTORY_GROUPS
    unit: str
    finds_mnemonic: str
    description: str


# Table 6 group number -> config name (program.history_groups).
HISTORY_GROUPS: dict[str, int] = {
    "ground_track": 10,
    "true_attitudes": 11,
    "true_body_accel": 12,
    "airspeed": 13,
    "performance": 14,
    "body_rates": 15,
    "controls": 16,
    "measurement_errors": 18,
    # the no-fail filter (written when program.navigator is on)
    "nf_state_error": 1,
    "nf_estimate": 2,
    "nf_uncertainty": 2,
    "nf_bias": 3,
    "nf_inputs": 4,
    "nf_outputs": 5,
    "nf_residuals": 6,
    "detectors": 7,
    "expanded_residuals": 8,
    "latitude_longitude": 9,
}

TRUTH_CHANNELS: tuple[Channel, ...] = (
    Channel("x_true_m", "ground_track", "m", "XPOS", "true X runway frame"),
    Channel("y_true_m", "ground_track", "m", "YPOS", "true Y runway frame"),
    Channel("z_true_m", "ground_track", "m", "ZPOS", "true Z runway frame (down)"),
    Channel("vx_true_mps", "ground_track", "m/s", "XVEL", "true X velocity, runway frame"),
    Channel("vy_true_mps", "ground_track", "m/s", "YVEL", "true Y velocity, runway frame"),
    Channel("vz_true_mps", "ground_track", "m/s", "ZVEL", "true Z velocity, runway frame"),
    Channel("roll_true_deg", "true_attitudes", "deg", "PHI-T", "true roll angle phi"),
    Channel("pitch_true_deg", "true_attitudes", "deg", "THE-T", "true pitch angle theta"),
    Channel(
        "yaw_true_deg", "true_attitudes", "deg", "PSI-T", "true yaw angle psi (from runway heading)"
    ),
    Channel("ax_true_mps2", "true_body_accel", "m/s^2", "Ax-T", "true specific force, body x"),
    Channel("ay_true_mps2", "true_body_accel", "m/s^2", "Ay-T", "true specific force, body y"),
    Channel("az_true_mps2", "true_body_accel", "m/s^2", "Az-T", "true specific force, body z"),
    Channel(
        "airspeed_error_true_mps",
        "airspeed",
        "m/s",
        "AIRST",
        "true airspeed minus desired airspeed",
    ),
    Channel(
        "cross_track_true_m",
        "performance",
        "m",
        "CTE-T",
        "true cross-track error from desired path (+ right)",
    ),
    Channel(
        "vertical_track_true_m", "performance", "m", "DH-T", "true height minus desired height"
    ),
    Channel(
        "cross_track_rate_true_mps", "performance", "m/s", "CTEDT", "true cross-track error rate"
    ),
    Channel("roll_rate_true_dps", "body_rates", "deg/s", "P-T", "true body roll rate p"),
    Channel("pitch_rate_true_dps", "body_rates", "deg/s", "Q-T", "true body pitch rate q"),
    Channel("yaw_rate_true_dps", "body_rates", "deg/s", "R-T", "true body yaw rate r"),
    Channel(
        "elevator_deg", "controls", "deg", "DELE", "elevator deflection (+ trailing edge down)"
    ),
    Channel(
        "aileron_deg", "controls", "deg", "DELA", "aileron deflection (+ right wing down roll)"
    ),
    Channel(
        "rudder_deg",
        "controls",
        "deg",
        "DELR",
        "rudder deflection (+ trailing edge left, nose left)",
    ),
    Channel("thrust_lb", "controls", "lb", "THRST", "total engine thrust"),
)
CH = {c.name: i for i, c in enumerate(TRUTH_CHANNELS)}
N_TRUTH_CHANNELS = len(TRUTH_CHANNELS)


_UNIT_SUFFIX = {"m/s^2": "mps2", "deg/s": "dps", "deg": "deg", "m": "m", "m/s": "mps"}


def sensor_channels(sensor: str, replica: int) -> tuple[Channel, Channel]:
    """The measurement and measurement-error channels of one sensor replica."""
    from finds.sensors.catalog import BY_NAME

    s = BY_NAME[sensor]
    suffix = _UNIT_SUFFIX[s.unit]
    return (
        Channel(
            f"{s.name}_{replica}_{suffix}",
            "measurement_errors",
            s.unit,
            f"{s.mnemonic}M{replica}",
            f"simulated {s.name.replace('_', ' ')} measurement, replica {replica}",
        ),
        Channel(
            f"{s.name}_{replica}_error_{suffix}",
            "measurement_errors",
            s.unit,
            f"{s.mnemonic}E{replica}",
            f"simulated {s.name.replace('_', ' ')} error (measured - true), replica {replica}",
        ),
    )


def _all_sensor_channels() -> tuple[Channel, ...]:
    from finds.sensors.catalog import MAX_REPLICAS, SENSORS

    return tuple(
        c
        for s in SENSORS
        for replica in range(1, MAX_REPLICAS + 1)
        for c in sensor_channels(s.name, replica)
    )


SENSOR_CHANNELS: tuple[Channel, ...] = _all_sensor_channels()

# --- the no-fail filter (Table 6 groups 1-6 and 9) ------------------------------------------
# (stem, unit, Table 6 error mnemonic, description) of the 11 states (Table 1 order)
_STATES = (
    ("x", "m", "EX", "X runway frame"),
    ("y", "m", "EY", "Y runway frame"),
    ("z", "m", "EZ", "Z runway frame (down)"),
    ("vx", "mps", "EXD", "X velocity"),
    ("vy", "mps", "EYD", "Y velocity"),
    ("vz", "mps", "EZD", "Z velocity"),
    ("roll", "deg", "EPHI", "roll angle phi"),
    ("pitch", "deg", "ETHE", "pitch angle theta"),
    ("yaw", "deg", "EPSI", "yaw angle psi"),
    ("wind_x", "mps", "EXW", "X wind"),
    ("wind_y", "mps", "EYW", "Y wind"),
)
_UNIT_OF = {"m": "m", "mps": "m/s", "deg": "deg", "dps": "deg/s", "mps2": "m/s^2"}
# (measurement stem, unit suffix, Table 6 output mnemonic stem) in Table 1 order
_OUTPUTS = (
    ("mls_azimuth", "deg", "AZ"),
    ("mls_elevation", "deg", "El"),
    ("mls_range", "m", "RNG"),
    ("airspeed", "mps", "IAS"),
    ("attitude_phi", "deg", "PHI"),
    ("attitude_theta", "deg", "THE"),
    ("attitude_psi", "deg", "PSI"),
    ("radar_altimeter", "m", "RA"),
)
_INPUTS = (
    ("accel_x", "mps2", "AX"),
    ("accel_y", "mps2", "AY"),
    ("accel_z", "mps2", "AZ"),
    ("rate_gyro_p", "dps", "P"),
    ("rate_gyro_q", "dps", "Q"),
    ("rate_gyro_r", "dps", "R"),
)


_BIAS_UNITS = ("mps2",) * 3 + ("dps",) * 3 + ("deg", "deg", "m", "mps") + ("deg",) * 3 + ("m",)


def _bias_unit(index: int) -> str:
    """Units of a sensor type's bias (Table 1 index 1..14)."""
    return _BIAS_UNITS[index - 1]


def _navigator_channels() -> tuple[Channel, ...]:
    from finds.sensors.catalog import SENSORS

    out: list[Channel] = []
    for stem, u, mnem, what in _STATES:
        out.append(
            Channel(
                f"{stem}_error_{u}",
                "nf_state_error",
                _UNIT_OF[u],
                mnem,
                f"{what} estimation error (true - estimated)",
            )
        )
    for i, (stem, u, _, what) in enumerate(_STATES):
        out.append(
            Channel(f"{stem}_est_{u}", "nf_estimate", _UNIT_OF[u], f"XH{i + 1}", f"{what} estimate")
        )
    for i, (stem, u, _, what) in enumerate(_STATES):
        out.append(
            Channel(
                f"{stem}_sd_{u}",
                "nf_uncertainty",
                _UNIT_OF[u],
                f"SDX{i + 1}",
                f"{what}: standard deviation of the estimation error",
            )
        )
    for s in SENSORS:
        u = _bias_unit(s.index)
        out.append(
            Channel(
                f"bias_{s.name}_est_{u}",
                "nf_bias",
                _UNIT_OF[u],
                f"B-{s.mnemonic}",
                f"{s.name.replace('_', ' ')} bias estimate",
            )
        )
        out.append(
            Channel(
                f"bias_{s.name}_sd_{u}",
                "nf_bias",
                _UNIT_OF[u],
                f"SDB{s.index}",
                f"{s.name.replace('_', ' ')} bias estimate standard deviation",
            )
        )
    for stem, u, mnem in _INPUTS:
        out.append(
            Channel(
                f"{stem}_input_{u}",
                "nf_inputs",
                _UNIT_OF[u],
                f"U-{mnem}",
                f"{stem.replace('_', ' ')} input to the filter (bias-corrected)",
            )
        )
    for stem, u, mnem in _OUTPUTS:
        out.append(
            Channel(
                f"{stem}_pred_{u}",
                "nf_outputs",
                _UNIT_OF[u],
                f"Y-{mnem}",
                f"{stem.replace('_', ' ')} output estimate (predicted measurement)",
            )
        )
    for stem, u, mnem in _OUTPUTS:
        out.append(
            Channel(
                f"{stem}_residual_{u}",
                "nf_residuals",
                _UNIT_OF[u],
                f"RB{mnem}",
                f"{stem.replace('_', ' ')} residual of the averaged measurement",
            )
        )
    out += [
        Channel(
            "nees",
            "nf_state_error",
            "1",
            "NEES",
            "normalised estimation error squared of the 11 states, e' P^-1 e (chi-square, 11)",
        ),
        Channel(
            "nis",
            "nf_residuals",
            "1",
            "NIS",
            "normalised innovation squared: sum of the sequential innovations' r^2/s",
        ),
        Channel(
            "nis_dof",
            "nf_residuals",
            "1",
            "NISDF",
            "measurements in this tick's update (the NIS degrees of freedom)",
        ),
        Channel("latitude_est_deg", "latitude_longitude", "deg", "ALAT", "latitude estimate"),
        Channel("longitude_est_deg", "latitude_longitude", "deg", "ALONG", "longitude estimate"),
        Channel(
            "latitude_rate_est_dps",
            "latitude_longitude",
            "deg/s",
            "ALATD",
            "latitude rate estimate",
        ),
        Channel(
            "longitude_rate_est_dps",
            "latitude_longitude",
            "deg/s",
            "ALOND",
            "longitude rate estimate",
        ),
    ]
    return tuple(out)


NAVIGATOR_CHANNELS: tuple[Channel, ...] = _navigator_channels()
NAV = {c.name: i for i, c in enumerate(NAVIGATOR_CHANNELS)}
# column offsets of the navigator history the kernel fills (lat/lon are added afterwards)
NAV_ERROR, NAV_EST, NAV_SD, NAV_BIAS, NAV_INPUT, NAV_OUTPUT, NAV_RESIDUAL = (
    0,
    11,
    22,
    33,
    61,
    67,
    75,
)
NAV_NEES, NAV_NIS, NAV_NIS_DOF = 83, 84, 85
NAV_LATLON = 86
N_NAV_KERNEL_CHANNELS = 86

# --- the detectors (Table 6 groups 7 and 8) --------------------------------------------------
MLS_SENSORS = ("mls_azimuth", "mls_elevation", "mls_range")


def detector_channels(sensor: str, replica: int) -> tuple[Channel, Channel, Channel]:
    """Group 7 of one failure hypothesis: its posterior probability L-q, failure level
    estimate F-q and the information I-q in it. ``replica`` 0 is the simultaneous failure
    of every replica of an MLS type (PRIORJ)."""
    from finds.sensors.catalog import BY_NAME

    s = BY_NAME[sensor]
    suffix = _UNIT_SUFFIX[s.unit]
    what = s.name.replace("_", " ")
    who = f"replica {replica}" if replica else "every replica at once"
    tag = f"{s.mnemonic}{replica}"
    return (
        Channel(
            f"{s.name}_{replica}_posterior",
            "detectors",
            "1",
            f"L-{tag}",
            f"a posteriori probability of a failure of {what}, {who}",
        ),
        Channel(
            f"{s.name}_{replica}_failure_level_{suffix}",
            "detectors",
            s.unit,
            f"F-{tag}",
            f"failure level estimate of {what}, {who} (its most likely onset)",
        ),
        Channel(
            f"{s.name}_{replica}_failure_information_per_{suffix}2",
            "detectors",
            f"1/({s.unit})^2",
            f"I-{tag}",
            f"information in the failure level estimate of {what}, {who} (1/variance)",
        ),
    )


DETECTOR_SUMMARY_CHANNELS: tuple[Channel, ...] = (
    Channel(
        "no_failure_posterior",
        "detectors",
        "1",
        "L-NF",
        "a posteriori probability that no failure has occurred",
    ),
    Channel(
        "hypothesis",
        "detectors",
        "1",
        "HYP-I",
        "the most probable hypothesis: 0 no failure, else 10 x Table 1 sensor index + "
        "replica (82 = MLS elevation replica 2; 80 = every elevation replica at once)",
    ),
)


def residual_channels(sensor: str, replica: int) -> tuple[Channel, Channel]:
    """Group 8 of one MLS replica: its own (non-averaged) residual RF-m and that residual
    through the Gauss-Markov whitening filter RN-m."""
    from finds.sensors.catalog import BY_NAME

    s = BY_NAME[sensor]
    suffix = _UNIT_SUFFIX[s.unit]
    what = s.name.replace("_", " ")
    tag = f"{s.mnemonic}{replica}"
    return (
        Channel(
            f"{s.name}_{replica}_residual_{suffix}",
            "expanded_residuals",
            s.unit,
            f"RF-{tag}",
            f"{what} replica {replica} residual: its measurement less the filter's noise-free "
            "prediction (before the update, less the bias estimate)",
        ),
        Channel(
            f"{s.name}_{replica}_whitened_residual_{suffix}",
            "expanded_residuals",
            s.unit,
            f"RN-{tag}",
            f"{what} replica {replica} residual through the colored-noise filter "
            "r_k - a r_(k-1), a = exp(-dt/tau) of the MLS noise",
        ),
    )


def _all_detector_channels() -> tuple[Channel, ...]:
    from finds.sensors.catalog import MAX_REPLICAS, SENSORS

    out = [
        c
        for s in SENSORS
        for replica in range(1, MAX_REPLICAS + 1)
        for c in detector_channels(s.name, replica)
    ]
    out += [c for s in MLS_SENSORS for c in detector_channels(s, 0)]
    out += DETECTOR_SUMMARY_CHANNELS
    out += [
        c for s in MLS_SENSORS for r in range(1, MAX_REPLICAS + 1) for c in residual_channels(s, r)
    ]
    return tuple(out)


DETECTOR_CHANNELS: tuple[Channel, ...] = _all_detector_channels()
ALL_CHANNELS: tuple[Channel, ...] = (
    TRUTH_CHANNELS + SENSOR_CHANNELS + NAVIGATOR_CHANNELS + DETECTOR_CHANNELS
)
