"""Configuration schemas: one frozen dataclass per FINDS input namelist group.

Every GENERAL.INP variable of the users' guide (§3.2) maps to exactly one key here, with
the guide's default and its units in the key name where they are not SI
(``docs/glossary.md`` lists the mapping). :func:`compose` composes ``conf/`` with Hydra
against the ``base_config`` schema registered here (so unknown keys and wrong types fail
while composing), :func:`from_omegaconf` turns the composed tree into these dataclasses and
:func:`validate` rejects bad values. Every problem surfaces as a single-line
:class:`ConfigError` naming the key, the value and what is allowed, e.g.
``program.dt_s=0.0: must be > 0``. :func:`to_dict` and :func:`flat_items` give plain views
for the run catalog.
"""

from __future__ import annotations

import dataclasses
import math
import re
import types
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.core.config_store import ConfigStore
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import HydraException, MissingConfigException
from hydra.initialize import get_gh_backup, restore_gh_from_backup
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import (
    ConfigAttributeError,
    ConfigKeyError,
    MissingMandatoryValue,
    OmegaConfBaseException,
    ValidationError,
)

from finds.channels import HISTORY_GROUPS
from finds.sensors import catalog, validation

CONF_DIR = Path(__file__).resolve().parents[1] / "conf"
SCHEMA_NAME = "base_config"


@dataclass(frozen=True)
class ProgramConfig:
    """PROGCN and PRNTPL: program control, printing and history ("plot") options."""

    dt_s: float = 0.05  # DTIME
    navigator: bool = False  # FILTER
    guidance_source: str = "truth"  # IEST: truth (0) | estimate (1)
    stop_time_s: float = 400.0  # TSTOP
    rollout_stop_ft: float = 300.0  # YSTOP
    history: bool = False  # PLOTS
    echo_config: bool = True  # OUTPS
    print_header_every: int = 8  # IHEAD
    print_every: int = 20  # IPRNT
    debug_print: int = 0  # KPRINT
    history_every: int = 20  # NTICK
    cpu_check: bool = False  # CPUCHK
    # the groups the users' guide's interactive session (Fig. 4) answers "Y" to
    history_groups: tuple[str, ...] = (
        "nf_state_error",
        "nf_estimate",
        "ground_track",
        "true_attitudes",
        "performance",
        "controls",
    )
    seed: int = 32069  # the interactive seed; Fig. 8's run used 32069


@dataclass(frozen=True)
class AircraftConfig:
    """ACSTAT: initial conditions of the aircraft."""

    pitch_deg: float = 0.0  # PITCH
    roll_deg: float = 0.0  # ROLL
    yaw_deg: float = 0.0  # YAW (true heading)
    cg_mac_percent: float = 20.0  # CG (the guide prints "(feet)"; 20 is % of the MAC)
    longitude_deg: float = 0.0  # RINLO
    latitude_deg: float = 0.0  # RINLA
    airspeed_kt: float = 0.0  # AIRSPE
    height_ft: float = 0.0  # HIGHT (MSL height of the CG)
    weight_lb: float = 90000.0  # WEIGHT
    density_slug_ft3: float = 0.002308119  # RHO
    thrust_lb: float = 13900.0  # THRUST
    earth_radius_ft: float = 20925705.0  # RE
    roll_rate_dps: float = 0.0  # PDEG
    pitch_rate_dps: float = 0.0  # QDEG
    yaw_rate_dps: float = 0.0  # RDEG


@dataclass(frozen=True)
class WindConfig:
    """WINDAT: steady wind, Dryden gusts and low-level shear."""

    gust: bool = False  # GUST
    gust_kind: str = "clear_air"  # IGUST: clear_air (0) | thunderstorm (1)
    gust_scale_ft: float = 1400.0  # SCALEW
    gust_sd_fps: float = 4.0  # SDSUBW
    shear: bool = False  # SHEAR
    shear_gradient_upper_fps_per_ft: float = -0.0675  # SH1 (200 ft > h >= 100 ft)
    shear_gradient_lower_fps_per_ft: float = -0.135  # SH2 (100 ft > h >= 0)
    speed_kt: float = 0.0  # WINDSS
    direction_deg: float = 150.0  # PSIW


@dataclass(frozen=True)
class RunwayConfig:
    """GSLOC: glideslope and localizer geometry."""

    gpip_ft: float = 1000.0  # GPIPRN
    localizer_distance_ft: float = 10000.0  # LOCRAN
    heading_deg: float = 0.0  # PSIR
    glideslope_deg: float = 3.0  # THETAG


@dataclass(frozen=True)
class RouteConfig:
    """STARTER: the nominal route (waypoint path). The guide has no defaults here."""

    latitude_deg: tuple[float, ...] = ()  # WLA(NW)
    longitude_deg: tuple[float, ...] = ()  # WLO(NW)
    altitude_ft: tuple[float, ...] = ()  # HG(NW), MSL
    airspeed_kt: tuple[float, ...] = ()  # VGD(NW)
    turn_radius_ft: tuple[float, ...] = ()  # RT(NW-2)
    turn_center: tuple[int, ...] = ()  # IC(NW-2): 0 corner point, 1 centre of turn
    turn_sense: tuple[float, ...] = ()  # SNDP(NW-2): -1 left, +1 right
    vortac_latitude_deg: float = 0.0  # SLA(1), unused in FINDS 3.0 and here
    vortac_longitude_deg: float = 0.0  # SLO(1), unused in FINDS 3.0 and here
    vortac_msl_ft: float = 0.0  # SHZ(1), unused in FINDS 3.0 and here
    mls_latitude_deg: float = 0.0  # SLA(2)
    mls_longitude_deg: float = 0.0  # SLO(2)
    mls_msl_ft: float = 0.0  # SHZ(2)
    new_path_at_mls: bool = False  # NEWPTH
    path_method: str = (
        "continued_track"  # KPATH: zero_cross_track (0) | tangent (1) | continued_track (2)
    )
    tangent_limit_ft: float = 3000.0  # TANLIM


# --- SENSOR.INP (users' guide §3.3): MPxx namelists ------------------------------------
# Per-replica lists hold one value per replica (or per type and replica, replica-major:
# [P1, Q1, R1, P2, Q2, R2, P3, Q3, R3]) for up to three replicas; entries past
# ``replicas`` are unused. DTxx ("currently disabled in FINDS version 3.0") is
# ``sample_time_s``: null (the integration step) or program.dt_s; nothing else is
# accepted. docs/glossary.md and docs/sensors.md give every key's FINDS name.


@dataclass(frozen=True)
class RadarAltimeterConfig:
    """MPRA."""

    init: str = "random"  # IDRA: deterministic (1) | random (2)
    replicas: int = 1  # IREPRA
    sample_time_s: float | None = None  # DTRA (disabled in FINDS 3.0)
    noise_sd_m: tuple[float, ...] = (0.3048,) * 3  # SDNRA
    bias_sd_m: tuple[float, ...] = (0.3048,) * 3  # SDBRA
    limit_m: float = 10000.0  # SLIMRA: hardover level (the limiter is disabled)
    coverage_height_ft: float = 100.0  # not in SENSOR.INP: main-gear height of RA turn-on


@dataclass(frozen=True)
class AirspeedConfig:
    """MPAS (indicated airspeed; multiplicative noise, asymmetric limits)."""

    init: str = "random"  # IDAS
    replicas: int = 1  # IREPAS
    sample_time_s: float | None = None  # DTAS (disabled in FINDS 3.0)
    noise_sd_percent: tuple[float, ...] = (2.0,) * 3  # SDMNAS (multiplicative)
    bias_sd_mps: tuple[float, ...] = (1.0,) * 3  # SDBAS
    limits_kt: tuple[float, ...] = (400.0, 100.0)  # SLIMAS: upper, lower (printed as m/s)


@dataclass(frozen=True)
class RateGyroConfig:
    """MPRG (body-mounted rate gyros P, Q, R)."""

    init: str = "random"  # IDRG
    replicas: int = 1  # IREPRG
    sample_time_s: float | None = None  # DTRG (disabled in FINDS 3.0)
    noise_sd_dps: tuple[float, ...] = (0.02,) * 9  # SDNRG
    bias_sd_dps: tuple[float, ...] = (0.278e-4,) * 9  # SDBRG
    scale_factor_sd_percent: tuple[float, ...] = (0.01,) * 9  # SDSFRG
    limit_dps: tuple[float, ...] = (100.0,) * 3  # SLIMRG: P, Q, R
    misalignment_sd_deg: tuple[float, ...] = (0.4,) * 6  # SDTMRG: xy, xz, yx, yz, zx, zy


@dataclass(frozen=True)
class AccelerometerConfig:
    """MPLA (body-mounted linear accelerometers Ax, Ay, Az: specific force at the c.g.)."""

    init: str = "random"  # IDLA
    replicas: int = 1  # IREPLA
    sample_time_s: float | None = None  # DTLA (disabled in FINDS 3.0)
    noise_sd_g: tuple[float, ...] = (0.01,) * 9  # SDNLA
    bias_sd_g: tuple[float, ...] = (0.01,) * 9  # SDBLA
    scale_factor_sd_percent: tuple[float, ...] = (0.25,) * 9  # SDSFLA
    limit_g: tuple[float, ...] = (0.5, 0.5, 2.0)  # SLIMLA: Ax, Ay, Az
    misalignment_sd_deg: tuple[float, ...] = (0.36,) * 6  # SDTMLA: xy, xz, yx, yz, zx, zy


@dataclass(frozen=True)
class AttitudeGyroConfig:
    """MPAG (attitude gyros phi, theta, psi)."""

    init: str = "random"  # IDAG
    replicas: int = 1  # IREPAG
    sample_time_s: float | None = None  # DTAG (disabled in FINDS 3.0)
    noise_sd_deg: tuple[float, ...] = (0.23,) * 9  # SDNAG
    bias_sd_deg: tuple[float, ...] = (0.1,) * 9  # SDBAG
    limit_deg: tuple[float, ...] = (80.0, 80.0, 600.0)  # SLIMAG: phi, theta, psi


@dataclass(frozen=True)
class MlsConfig:
    """MPMLS (MLS azimuth, elevation and DME range receivers). Angles in deg, range in m."""

    init: str = "random"  # IDML
    replicas: int = 1  # IREPML
    white_noise: bool = False  # IWHMLS: 0 -> false (time-correlated), != 0 -> true
    sample_time_s: float | None = None  # DTML (disabled in FINDS 3.0)
    noise_sd: tuple[float, ...] = (0.03, 0.03, 3.0) * 3  # SDNML (deg, deg, m)
    bias_sd: tuple[float, ...] = (0.03, 0.03, 14.0) * 3  # SDBML (deg, deg, m)
    azimuth_antenna_ft: tuple[float, ...] = (8546.8, 0.0, 0.0)  # XAZ (runway frame)
    elevation_antenna_ft: tuple[float, ...] = (1000.0, 254.78, 4.7)  # XEL
    azimuth_coverage: tuple[float, ...] = (100.0, 60.0, 20.0)  # BOUNAZ: ft, deg, deg
    elevation_coverage: tuple[float, ...] = (50.0, 70.0, 20.0)  # BOUNEL: ft, deg, deg
    range_coverage: tuple[float, ...] = (100.0, 60.0, 20.0)  # BOUNRN: ft, deg, deg
    # AC, per az, el, rng; the guide prints the default as 1000.0, i.e. "never drop"
    not_dropped_probability: tuple[float, ...] = (1.0, 1.0, 1.0)
    outlier_bias_sigmas: tuple[float, ...] = (0.0, 0.0, 0.0)  # CA
    noise_correlation_time_s: float = 0.5  # not in SENSOR.INP (IWHMLS=0 noise)


@dataclass(frozen=True)
class SensorsConfig:
    """SENSOR.INP model parameters (MPxx), one section per sensor family."""

    radar_altimeter: RadarAltimeterConfig = field(default_factory=RadarAltimeterConfig)
    airspeed: AirspeedConfig = field(default_factory=AirspeedConfig)
    rate_gyro: RateGyroConfig = field(default_factory=RateGyroConfig)
    accelerometer: AccelerometerConfig = field(default_factory=AccelerometerConfig)
    attitude_gyro: AttitudeGyroConfig = field(default_factory=AttitudeGyroConfig)
    mls: MlsConfig = field(default_factory=MlsConfig)


# --- SENSOR.INP: FPxx namelists --------------------------------------------------------
# ``*_sigmas`` levels are multiples of the FIRST replica's standard deviation of that
# type (SDN, SDB or SDSF), or absolute values in the family's config unit where that
# standard deviation is 0 (users' guide FPxx). Triad families have one value per type.


@dataclass(frozen=True)
class FailureSpec:
    """One scheduled failure (replaces one entry of a TFxx matrix)."""

    sensor: str = ""  # catalog name, e.g. mls_elevation
    replica: int = 1  # 1-based
    mode: str = ""  # increased_noise | bias | scale_factor | hardover | null | ramp
    level: float | None = None  # null: the family default (FIN/FIB/FSF/FR) of the mode
    onset_s: float = 0.0  # TF; < 0 asks for the random jitter, as in FINDS
    onset_jitter_s: float | None = None  # null: 6 s when the family's init is random or TF < 0
    end_s: float | None = None  # repair time (beyond FINDS 3.0); null: permanent


@dataclass(frozen=True)
class RadarAltimeterFailures:
    """FPRA default levels."""

    noise_sigmas: float = 10.0  # FINRA
    bias_sigmas: float = 5.0  # FIBRA
    ramp_mps: float = 0.0  # FRRA


@dataclass(frozen=True)
class AirspeedFailures:
    """FPAS default levels."""

    noise_sigmas: float = 10.0  # FINAS
    bias_sigmas: float = 5.0  # FIBAS
    ramp_mps2: float = 0.0  # FRAS


@dataclass(frozen=True)
class RateGyroFailures:
    """FPRG default levels (P, Q, R)."""

    noise_sigmas: tuple[float, ...] = (10.0,) * 3  # FINRG
    bias_sigmas: tuple[float, ...] = (100.0,) * 3  # FIBRG
    ramp_dps2: tuple[float, ...] = (0.0,) * 3  # FRRG
    scale_factor_sigmas: tuple[float, ...] = (100.0,) * 3  # FSFRG


@dataclass(frozen=True)
class AccelerometerFailures:
    """FPLA default levels (Ax, Ay, Az)."""

    noise_sigmas: tuple[float, ...] = (10.0,) * 3  # FINLA
    bias_sigmas: tuple[float, ...] = (10.0,) * 3  # FIBLA
    ramp_g_per_s: tuple[float, ...] = (0.0,) * 3  # FRLA
    scale_factor_sigmas: tuple[float, ...] = (100.0,) * 3  # FSFLA


@dataclass(frozen=True)
class AttitudeGyroFailures:
    """FPAG default levels (phi, theta, psi)."""

    noise_sigmas: tuple[float, ...] = (10.0,) * 3  # FINAG
    bias_sigmas: tuple[float, ...] = (5.0,) * 3  # FIBAG
    ramp_dps: tuple[float, ...] = (0.0,) * 3  # FRAG


@dataclass(frozen=True)
class MlsFailures:
    """FPMLS default levels (azimuth, elevation, range)."""

    noise_sigmas: tuple[float, ...] = (10.0,) * 3  # FINML
    bias_sigmas: tuple[float, ...] = (10.0,) * 3  # FIBML
    ramp_per_s: tuple[float, ...] = (0.0,) * 3  # FRML: deg/s, deg/s, m/s


@dataclass(frozen=True)
class FailuresConfig:
    """FPxx: the failure schedule (TFxx) and the per-family default failure levels."""

    schedule: tuple[FailureSpec, ...] = ()
    radar_altimeter: RadarAltimeterFailures = field(default_factory=RadarAltimeterFailures)
    airspeed: AirspeedFailures = field(default_factory=AirspeedFailures)
    rate_gyro: RateGyroFailures = field(default_factory=RateGyroFailures)
    accelerometer: AccelerometerFailures = field(default_factory=AccelerometerFailures)
    attitude_gyro: AttitudeGyroFailures = field(default_factory=AttitudeGyroFailures)
    mls: MlsFailures = field(default_factory=MlsFailures)


# bias-state names beyond INOBPS' sensor types: the six off-diagonal misalignment
# coefficients (prior σ: SDTMRG, SDTMLA) or the three scale-factor errors (SDSFRG, SDSFLA)
# of the active rate-gyro or accelerometer triad
INPUT_ERROR_STATES = (
    "rate_gyro_misalignment",
    "accelerometer_misalignment",
    "rate_gyro_scale_factor",
    "accelerometer_scale_factor",
)


@dataclass(frozen=True)
class NavigatorConfig:
    """FILTIN: the no-fail filter (the fault-tolerant navigator).

    Vectors ordered by Table 1 use the guide's units per element. The detector parameters
    of FILTIN (ICNTRL, WINDOW, KMXEWH, KMXHLR, PBFIC, PRIORI, PRIORJ, BTHRSH, FTHRSH) come
    with the detection issue, IRSDF/IRSDFY and SIG's RSDIMU entries with the RSDIMU issue.
    """

    use_imu_attitude: bool = False  # IIMUF: update with the attitude gyros
    # ICNTRL = 0: the failure detectors run with the filter (1: the filter alone)
    detectors: bool = True
    # "glr": the likelihood-ratio bank (FINDS); "innovation_gate": the baseline, per-
    # measurement χ² innovation gating with replica voting (PX4 EKF2, ArduPilot EKF3)
    detector: str = "glr"
    gate_sigmas: float = 5.0  # the baseline's innovation gate (EKF2_*_GATE, EK3_*_I_GATE/100)
    # the input (accelerometer, rate-gyro) detectors read the filter's innovations; they
    # need a filter whose error model covers the triads' errors (docs/detection.md)
    detect_inputs: bool = False
    # a ramp hypothesis beside the step for single MLS and radar-altimeter replicas; it
    # reads the filter's innovations too and needs a consistent filter (docs/detection.md)
    detect_ramps: bool = False
    # replicas of each type the filter and the detectors use; 2 reproduces FINDS 3.0, 3 is
    # what the sensor suite can carry
    max_redundancy: int = 3
    # the simultaneous dual MLS failure hypotheses (PRIORJ, event 16): they read the
    # filter's MLS innovations; off by default (docs/detection.md gives their limits)
    simultaneous_mls: bool = False
    window_s: float = 1.0  # WINDOW: decision window
    # KMXEWH: detector estimation windows in WINDOWs (Table 1 order: 6 inputs, 8 outputs)
    estimation_windows: tuple[int, ...] = (3,) * 6 + (1,) * 8
    healing_windows: int = 3  # KMXHLR
    failure_prior: tuple[float, ...] = (1e-5 / 22,) * 14  # PRIORI
    dual_failure_prior: tuple[float, ...] = ((1e-5 / 22) ** 2,) * 3  # PRIORJ (MLS az, el, rng)
    # BTHRSH, FTHRSH: healing thresholds (guide units, Table 1 order)
    bias_threshold: tuple[float, ...] = (
        0.3, 0.3, 0.3, 8.34e-5, 8.34e-5, 8.34e-5, 0.09, 0.09, 9.0, 1.7, 0.3, 0.3, 0.3, 0.6,
    )  # fmt: skip
    failure_threshold: tuple[float, ...] = (
        0.5, 0.5, 0.5, 0.1, 0.1, 0.1, 0.1, 0.1, 30.0, 3.0, 0.5, 0.5, 0.5, 1.0,
    )  # fmt: skip
    # INOBPS, sensor names of the bias filter's states, and optionally the misalignment
    # coefficients of the input triads (INPUT_ERROR_STATES)
    bias_states: tuple[str, ...] = ()
    # SIG: process noises (inputs per sample, wind random walk) and measurement noises;
    # () = the defaults from the sensor suite (SDNLA, SDNRG, SDNML, SDMNAS·airspeed,
    # SDNAG, SDNRA)
    input_noise_sd_mps2: tuple[float, ...] = ()  # SIG(1..3)
    input_noise_sd_dps: tuple[float, ...] = ()  # SIG(4..6)
    wind_noise_sd_mps: tuple[float, ...] = (0.0, 0.0)  # SIG(7..8), per square-root second
    measurement_noise_sd: tuple[float, ...] = ()  # SIG(9..16): deg, deg, m, m/s, 3 deg, m
    bias_sd: tuple[float, ...] = (  # PBF0I (Table 1 order: 3 m/s², 3 deg/s, 2 deg, m,
        0.3048,  # m/s, 3 deg, m)
        0.3048,
        0.3048,
        0.256,
        0.256,
        0.256,
        0.09,
        0.09,
        90.0,
        1.5,
        0.8,
        0.8,
        2.4,
        1.0,
    )
    initial_error_sd: tuple[float, ...] = (  # SDXIC (3 m, 3 m/s, 3 deg, 2 m/s)
        15.0,
        15.0,
        5.0,
        1.5,
        1.5,
        1.5,
        0.1,
        0.1,
        0.2,
        0.5,
        0.5,
    )
    initial_sd: tuple[float, ...] = (  # SDPIC
        40.0,
        40.0,
        30.0,
        4.0,
        4.0,
        1.25,
        0.5,
        0.5,
        1.5,
        0.75,
        0.75,
    )
    position_bound_m: float = 200.0  # POSBND
    velocity_bound_mps: float = 30.0  # VELBND
    angle_bound_deg: float = 10.0  # ANGBND
    radar_height_m: float = 30.48  # HRADAR


@dataclass(frozen=True)
class StoreConfig:
    """Where the run database lives and which tables a run writes."""

    root: str = "finds-db"
    sweep_id: str = "single"
    tables: tuple[str, ...] = (
        "runs",
        "events",
        "history",
        "channels",
        "failures",
        "sensor_params",
        "navigator_params",
    )


@dataclass(frozen=True)
class RunConfig:
    """Monte Carlo runs of a sweep point (``finds sweep``); ``finds run`` flies one run.

    Each point flies ``seeds`` runs. Comparative (the default, FINDS' "same noise
    sequence"): the seeds are ``program.seed`` .. ``program.seed + seeds - 1`` at every
    point. Otherwise each point draws its own seeds from its point id (see
    :func:`finds.batch.point_seeds`). A job flies ``batch_size`` of a point's seeds
    in-process (0: all of them); ``batch`` is the job's index, which ``finds sweep``
    sweeps. The ``run`` group is not part of a run's identity (``finds.store.ids``).
    """

    seeds: int = 1
    comparative: bool = True
    batch_size: int = 0
    batch: int = 0


@dataclass(frozen=True)
class FindsConfig:
    program: ProgramConfig = field(default_factory=ProgramConfig)
    aircraft: AircraftConfig = field(default_factory=AircraftConfig)
    wind: WindConfig = field(default_factory=WindConfig)
    runway: RunwayConfig = field(default_factory=RunwayConfig)
    route: RouteConfig = field(default_factory=RouteConfig)
    sensors: SensorsConfig = field(default_factory=SensorsConfig)
    failures: FailuresConfig = field(default_factory=FailuresConfig)
    navigator: NavigatorConfig = field(default_factory=NavigatorConfig)
    store: StoreConfig = field(default_factory=StoreConfig)
    run: RunConfig = field(default_factory=RunConfig)


# --- ConfigStore schema -------------------------------------------------------------------


def register_schemas() -> None:
    """Store :class:`FindsConfig` in Hydra's ConfigStore as ``base_config``.

    ``conf/config.yaml`` lists ``base_config`` first in its defaults, so every option file
    and override is merged onto the typed schema: unknown keys (in files) and wrong types
    fail while composing. OmegaConf marks nodes of frozen dataclasses read-only, which
    would forbid those merges, so the flags are cleared; the frozen dataclasses are
    rebuilt by :func:`from_omegaconf`. Runs at import; calling it again is harmless.
    """
    node = OmegaConf.structured(FindsConfig)

    def writable(section: Any) -> None:
        section._set_flag("readonly", None)
        for name in section:
            child = section._get_node(name)
            if isinstance(child, DictConfig):
                writable(child)

    writable(node)
    ConfigStore.instance().store(name=SCHEMA_NAME, node=node)


register_schemas()


# --- compose and convert ------------------------------------------------------------------


class ConfigError(ValueError):
    """Bad configuration; the message is one line naming the key, the value and the rule."""


def compose(
    overrides: list[str] | None = None, config_dir: str | Path | None = None
) -> FindsConfig:
    """Compose ``conf/`` with Hydra, convert to :class:`FindsConfig` and :func:`validate` it.

    ``config_dir`` defaults to the repository's ``conf/``. Any Hydra or OmegaConf error
    (unknown key, wrong type, missing group option, bad override syntax) is re-raised as a
    single-line :class:`ConfigError`. An already initialised Hydra (e.g. inside a
    ``@hydra.main`` app) is set aside for the call and restored afterwards.
    """
    directory = Path(config_dir) if config_dir is not None else CONF_DIR
    if not (directory / "config.yaml").is_file():
        raise ConfigError(f"config_dir={str(directory)!r}: no config.yaml there")
    backup = get_gh_backup()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(directory.resolve()), version_base="1.3"):
            node = hydra_compose(config_name="config", overrides=list(overrides or []))
    except (HydraException, OmegaConfBaseException) as exc:
        raise ConfigError(_hydra_message(exc)) from exc
    except yaml.YAMLError as exc:
        raise ConfigError("invalid YAML: " + " ".join(str(exc).split())) from exc
    finally:
        restore_gh_from_backup(backup)
    cfg = from_omegaconf(node)
    validate(cfg)
    return cfg


def from_omegaconf(node: DictConfig | Mapping[str, Any]) -> FindsConfig:
    """Build the frozen dataclasses from a composed config or a plain (e.g. JSON) mapping.

    Interpolations are resolved; lists become tuples. Keys absent from a mapping take the
    dataclass defaults. Unknown keys, missing (``???``) values and wrong types raise a
    single-line :class:`ConfigError`. Ranges are not checked here: see :func:`validate`.
    """
    if isinstance(node, DictConfig):
        try:
            data = OmegaConf.to_container(node, resolve=True, throw_on_missing=True)
        except MissingMandatoryValue as exc:
            raise ConfigError(f"{exc.full_key}: missing value") from exc
        except OmegaConfBaseException as exc:
            raise ConfigError(_omegaconf_message(exc)) from exc
    else:
        data = node
    return _build(FindsConfig, data, "")


def _optional(hint: Any) -> Any:
    """``X`` of ``X | None``, or None when ``hint`` is not optional."""
    args = typing.get_args(hint)
    if isinstance(hint, types.UnionType) and len(args) == 2 and type(None) in args:
        return next(a for a in args if a is not type(None))
    return None


def _type_name(hint: Any) -> str:
    if (inner := _optional(hint)) is not None:
        return _type_name(inner) + " or null"
    if dataclasses.is_dataclass(hint):
        return "a mapping"
    if typing.get_origin(hint) is tuple:
        return "a list"
    return {float: "a number", int: "an integer", bool: "true or false", str: "a string"}[hint]


def _convert(hint: Any, value: Any, key: str) -> Any:
    if (inner := _optional(hint)) is not None:
        if value is None:
            return None
        try:
            return _convert(inner, value, key)
        except ConfigError:
            raise ConfigError(f"{key}={value!r}: must be {_type_name(hint)}") from None
    if dataclasses.is_dataclass(hint):
        if isinstance(value, Mapping):
            return _build(hint, value, key + ".")
    elif typing.get_origin(hint) is tuple:
        if isinstance(value, list | tuple):
            element = typing.get_args(hint)[0]
            return tuple(_convert(element, v, f"{key}[{i}]") for i, v in enumerate(value))
    elif hint is float:
        if isinstance(value, int | float) and not isinstance(value, bool):
            return float(value)
    elif hint is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value
    elif isinstance(value, hint):
        return value
    raise ConfigError(f"{key}={value!r}: must be {_type_name(hint)}")


def _build(cls: type, data: Mapping[str, Any], prefix: str) -> Any:
    """``cls`` from ``data``; ``prefix`` is the dotted path of ``data`` ("" or "wind.")."""
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    for key in data:
        if key not in hints:
            raise ConfigError(f"{prefix}{key}: unknown key (allowed: {', '.join(names)})")
    return cls(
        **{key: _convert(hints[key], value, prefix + str(key)) for key, value in data.items()}
    )


def _schema_at(path: str) -> Any:
    """The type hint of dotted ``path`` (``route.turn_center[1]`` included), or None."""
    hint: Any = FindsConfig
    for part in path.split("."):
        name, _, index = part.partition("[")
        if not (dataclasses.is_dataclass(hint) and name in typing.get_type_hints(hint)):
            return None
        hint = typing.get_type_hints(hint)[name]
        hint = _optional(hint) or hint
        if index:
            if typing.get_origin(hint) is not tuple:
                return None
            hint = typing.get_args(hint)[0]
    return hint


def _first_line(text: str) -> str:
    return next((line.strip() for line in text.splitlines() if line.strip()), text.strip())


def _omegaconf_message(exc: OmegaConfBaseException) -> str:
    key = exc.full_key or exc.key
    if isinstance(exc, ConfigAttributeError | ConfigKeyError) and key:
        parent, _, _ = str(key).rpartition(".")
        cls = _schema_at(parent) if parent else FindsConfig
        if dataclasses.is_dataclass(cls):
            allowed = ", ".join(f.name for f in dataclasses.fields(cls))
            return f"{key}: unknown key (allowed: {allowed})"
    if isinstance(exc, ValidationError) and key:
        hint = _schema_at(str(key))
        if hint is not None:
            return f"{key}={exc.value!r}: must be {_type_name(hint)}"
    message = _first_line(exc.msg or str(exc))
    return f"{key}: {message}" if key else message


def _hydra_message(exc: BaseException) -> str:
    if isinstance(exc, MissingConfigException) and exc.missing_cfg_file:
        group, _, option = exc.missing_cfg_file.rpartition("/")
        if group and exc.options is not None:
            return f"{group}={option!r}: no such option (available: {', '.join(exc.options)})"
        return f"config {exc.missing_cfg_file!r} not found"
    if isinstance(exc, OmegaConfBaseException):
        return _omegaconf_message(exc)
    cause = exc.__cause__ or exc.__context__
    override = re.match(r"Could not override '([^']+)'", str(exc))
    element = getattr(cause, "object_type", None)
    if override and isinstance(cause, ConfigKeyError) and dataclasses.is_dataclass(element):
        # an unknown key inside a list element, e.g. failures.schedule=[{nonsense: 1}]
        allowed = ", ".join(f.name for f in dataclasses.fields(element))
        return f"{override.group(1)}: {cause.key}: unknown key (allowed: {allowed})"
    if isinstance(cause, OmegaConfBaseException):
        message = _omegaconf_message(cause)
        where = re.match(r"In '([^']+)':", str(exc))
        return f"{message} (in {where.group(1)}.yaml)" if where else message
    return _first_line(str(exc))


# --- validation -----------------------------------------------------------------------------

GUIDANCE_SOURCES = ("truth", "estimate")
GUST_KINDS = ("clear_air", "thunderstorm")
PATH_METHODS = ("zero_cross_track", "tangent", "continued_track")
STORE_TABLES = (
    "runs",
    "events",
    "history",
    "channels",
    "failures",
    "sensor_params",
    "navigator_params",
)


def _interval(lo: float | None, hi: float | None, lo_open: bool, hi_open: bool) -> str:
    if hi is None:
        return f"must be {'>' if lo_open else '>='} {lo:g}"
    if lo is None:
        return f"must be {'<' if hi_open else '<='} {hi:g}"
    return f"must be in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


def _range(
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
) -> Callable[[float], str | None]:
    """A check that returns the rule text when a value falls outside the interval."""

    def check(value: float) -> str | None:
        if lo is not None and (value <= lo if lo_open else value < lo):
            return _interval(lo, hi, lo_open, hi_open)
        if hi is not None and (value >= hi if hi_open else value > hi):
            return _interval(lo, hi, lo_open, hi_open)
        return None

    return check


def _one_of(allowed: typing.Iterable[Any]) -> Callable[[Any], str | None]:
    options = tuple(allowed)

    def check(value: Any) -> str | None:
        if value in options:
            return None
        return "must be one of " + ", ".join(repr(o) for o in options)

    return check


POSITIVE = _range(0.0, lo_open=True)
NON_NEGATIVE = _range(0.0)
LATITUDE = _range(-90.0, 90.0)
LONGITUDE = _range(-180.0, 180.0)
AIRSPEED = _range(50.0, 400.0, lo_open=True)

# --- sensors and failures (SENSOR.INP) -------------------------------------------------

SENSOR_INITS = ("deterministic", "random")  # IDxx = 1 | 2


def _replica_count(value: int) -> str | None:
    return None if 0 <= value <= catalog.MAX_REPLICAS else f"must be 0..{catalog.MAX_REPLICAS}"


_SD = NON_NEGATIVE
# per family: keys with one value per type and replica (replica-major)
PER_REPLICA_KEYS: dict[str, tuple[str, ...]] = {
    "radar_altimeter": ("noise_sd_m", "bias_sd_m"),
    "airspeed": ("noise_sd_percent", "bias_sd_mps"),
    "rate_gyro": ("noise_sd_dps", "bias_sd_dps", "scale_factor_sd_percent"),
    "accelerometer": ("noise_sd_g", "bias_sd_g", "scale_factor_sd_percent"),
    "attitude_gyro": ("noise_sd_deg", "bias_sd_deg"),
    "mls": ("noise_sd", "bias_sd"),
}
# keys of a fixed length
FIXED_LENGTHS: dict[str, int] = {
    "sensors.airspeed.limits_kt": 2,
    "sensors.rate_gyro.limit_dps": 3,
    "sensors.rate_gyro.misalignment_sd_deg": 6,
    "sensors.accelerometer.limit_g": 3,
    "sensors.accelerometer.misalignment_sd_deg": 6,
    "sensors.attitude_gyro.limit_deg": 3,
    **{
        f"sensors.mls.{k}": 3
        for k in (
            "azimuth_antenna_ft",
            "elevation_antenna_ft",
            "azimuth_coverage",
            "elevation_coverage",
            "range_coverage",
            "not_dropped_probability",
            "outlier_bias_sigmas",
        )
    },
    **{
        f"failures.{family}.{k}": 3
        for family in ("rate_gyro", "accelerometer", "attitude_gyro", "mls")
        for k in ("noise_sigmas", "bias_sigmas", "scale_factor_sigmas")
    },
    "failures.rate_gyro.ramp_dps2": 3,
    "failures.accelerometer.ramp_g_per_s": 3,
    "failures.attitude_gyro.ramp_dps": 3,
    "failures.mls.ramp_per_s": 3,
}

SENSOR_RULES: dict[str, Callable[[Any], str | None]] = {
    **{f"sensors.{f}.init": _one_of(SENSOR_INITS) for f in catalog.FAMILIES},
    **{f"sensors.{f}.replicas": _replica_count for f in catalog.FAMILIES},
    **{f"sensors.{f}.{k}": _SD for f, keys in PER_REPLICA_KEYS.items() for k in keys},
    **{f"sensors.{f}.misalignment_sd_deg": _SD for f in ("rate_gyro", "accelerometer")},
    "sensors.radar_altimeter.limit_m": POSITIVE,
    "sensors.radar_altimeter.coverage_height_ft": POSITIVE,
    "sensors.airspeed.limits_kt": NON_NEGATIVE,
    "sensors.rate_gyro.limit_dps": POSITIVE,
    "sensors.accelerometer.limit_g": POSITIVE,
    "sensors.attitude_gyro.limit_deg": POSITIVE,
    "sensors.mls.not_dropped_probability": _range(0.0, 1.0),
    "sensors.mls.outlier_bias_sigmas": NON_NEGATIVE,
    "sensors.mls.noise_correlation_time_s": POSITIVE,
    **{
        f"failures.{f}.{k}": NON_NEGATIVE
        for f in catalog.FAMILIES
        for k in ("noise_sigmas", "bias_sigmas", "scale_factor_sigmas")
    },
}


def _coverage_problems(key: str, bounds: tuple[float, ...]) -> list[str]:
    if len(bounds) != 3:
        return []
    rmin, az, el = bounds
    problems = []
    if rmin < 0.0:
        problems.append(f"{key}[0]={rmin!r}: RNGmin must be >= 0 (ft)")
    if not 0.0 < az <= 180.0:
        problems.append(f"{key}[1]={az!r}: azimuth coverage must be in (0, 180] (deg)")
    if not 0.0 < el <= 90.0:
        problems.append(f"{key}[2]={el!r}: elevation coverage must be in (0, 90] (deg)")
    return problems


ONSET_INTERVAL_S = 6.0  # eq. (9)'s INTERVAL ("currently 6 seconds")


def onset_jitter_s(cfg: FindsConfig, spec: FailureSpec) -> float:
    """The width of a failure's uniform onset jitter, eq. (9): ``spec.onset_jitter_s``, or
    by default 6 s when the family's init is random (ID=2) or TF < 0, else 0."""
    if spec.onset_jitter_s is not None:
        return spec.onset_jitter_s
    family = catalog.BY_NAME[spec.sensor].family
    random_init = getattr(cfg.sensors, family).init == "random"
    return ONSET_INTERVAL_S if random_init or spec.onset_s < 0.0 else 0.0


def sensor_problems(cfg: FindsConfig) -> list[str]:
    """Cross-key rules of ``sensors`` and ``failures``: list lengths, DTxx, the schedule."""
    problems: list[str] = []
    items = flat_items(cfg)
    for key, n in FIXED_LENGTHS.items():
        if key in items and len(items[key]) != n:  # type: ignore[arg-type]
            problems.append(f"{key}: {len(items[key])} entries: must have {n}")  # type: ignore[arg-type]
    for family, keys in PER_REPLICA_KEYS.items():
        section = getattr(cfg.sensors, family)
        if _replica_count(section.replicas) is not None:
            continue
        k = len(catalog.family_sensors(family))
        lo, hi = k * section.replicas, k * catalog.MAX_REPLICAS
        for name in keys:
            n = len(getattr(section, name))
            if not (lo <= n <= hi and n % k == 0):
                per = f" ({k} per replica)" if k > 1 else ""
                problems.append(
                    f"sensors.{family}.{name}: {n} entries: must have {lo}..{hi}{per}"
                    f" for replicas={section.replicas}"
                )
        dt = section.sample_time_s
        if dt is not None and dt != cfg.program.dt_s:
            problems.append(
                f"sensors.{family}.sample_time_s={dt!r}: disabled in FINDS 3.0; only null or"
                f" the integration step program.dt_s={cfg.program.dt_s!r} is accepted"
            )
    limits = cfg.sensors.airspeed.limits_kt
    if len(limits) == 2 and not limits[0] > limits[1]:
        problems.append(
            f"sensors.airspeed.limits_kt={list(limits)}: must be [upper, lower] with upper > lower"
        )
    mls = cfg.sensors.mls
    for name in ("azimuth_coverage", "elevation_coverage", "range_coverage"):
        problems += _coverage_problems(f"sensors.mls.{name}", getattr(mls, name))

    for i, spec in enumerate(cfg.failures.schedule):
        key = f"failures.schedule[{i}]"
        if spec.sensor not in catalog.BY_NAME:
            problems.append(
                f"{key}.sensor={spec.sensor!r}: must be one of "
                + ", ".join(s.name for s in catalog.SENSORS)
            )
            continue
        family = catalog.BY_NAME[spec.sensor].family
        replicas = getattr(cfg.sensors, family).replicas
        if not 1 <= spec.replica <= replicas:
            allowed = f"1..{replicas}" if replicas else "none: the family has 0 replicas"
            problems.append(
                f"{key}.replica={spec.replica!r}: sensors.{family}.replicas={replicas},"
                f" allowed: {allowed}"
            )
        modes = catalog.FAMILIES[family].modes
        if spec.mode not in catalog.FAILURE_CODE:
            problems.append(
                f"{key}.mode={spec.mode!r}: must be one of "
                + ", ".join(repr(m) for m in catalog.FAILURE_TYPES[1:])
            )
        elif spec.mode not in modes:
            problems.append(
                f"{key}.mode={spec.mode!r}: not allowed for {spec.sensor} ({family});"
                f" allowed: {', '.join(modes)}"
            )
        elif spec.level is not None:
            if spec.mode in ("hardover", "null"):
                problems.append(
                    f"{key}.level={spec.level!r}: must be null for {spec.mode}"
                    " (hardover goes to the stop limit, null to 0)"
                )
            elif spec.mode != "ramp" and spec.level < 0.0:
                problems.append(f"{key}.level={spec.level!r}: must be >= 0 for {spec.mode}")
        for name in ("onset_s", "onset_jitter_s", "end_s", "level"):
            v = getattr(spec, name)
            if isinstance(v, float) and not math.isfinite(v):
                problems.append(f"{key}.{name}={v!r}: must be finite")
        jitter = spec.onset_jitter_s
        if jitter is not None and jitter < 0.0:
            problems.append(f"{key}.onset_jitter_s={jitter!r}: must be >= 0 or null")
        if spec.end_s is not None:
            earliest = abs(spec.onset_s) + max(onset_jitter_s(cfg, spec), 0.0)
            if not spec.end_s > earliest:
                problems.append(
                    f"{key}.end_s={spec.end_s!r}: must be > |onset_s| + the onset jitter"
                    f" = {earliest:g} (or null: permanent)"
                )
    problems += validation.schedule_problems(cfg)  # zero-slope ramps (finds/sensors)
    return problems


# Per-key rules, keyed by "section.field"; tuple fields are checked element by element.
RULES: dict[str, Callable[[Any], str | None]] = {
    # the autoland's touchdown converges to a few per cent from dt = 0.1 s down
    # (tests/test_engine.py); longer steps fly but land somewhere else
    "program.dt_s": _range(0.0, 0.1, lo_open=True),
    "program.stop_time_s": _range(0.0, 7200.0, lo_open=True),
    "program.rollout_stop_ft": POSITIVE,
    "program.history_every": _range(1),
    "program.print_every": _range(0),
    "program.print_header_every": _range(1),
    "program.debug_print": _one_of((0, 1)),
    "program.guidance_source": _one_of(GUIDANCE_SOURCES),
    "program.history_groups": _one_of(HISTORY_GROUPS),
    "program.seed": _range(0),
    "aircraft.pitch_deg": _range(-90.0, 90.0),
    "aircraft.roll_deg": _range(-90.0, 90.0),
    "aircraft.yaw_deg": _range(-360.0, 360.0),
    "aircraft.roll_rate_dps": _range(-30.0, 30.0),
    "aircraft.pitch_rate_dps": _range(-30.0, 30.0),
    "aircraft.yaw_rate_dps": _range(-30.0, 30.0),
    "aircraft.cg_mac_percent": _range(0.0, 50.0),
    "aircraft.latitude_deg": LATITUDE,
    "aircraft.longitude_deg": LONGITUDE,
    "aircraft.airspeed_kt": AIRSPEED,
    "aircraft.height_ft": NON_NEGATIVE,
    "aircraft.weight_lb": _range(50000.0, 130000.0),
    "aircraft.density_slug_ft3": POSITIVE,
    "aircraft.thrust_lb": _range(0.0, 40000.0),
    # the earth's radius (20.9e6 ft) within 5 %: the geometry is a local tangent plane
    "aircraft.earth_radius_ft": _range(19.9e6, 21.9e6),
    "wind.speed_kt": _range(0.0, 100.0),
    "wind.gust_kind": _one_of(GUST_KINDS),
    "wind.gust_scale_ft": POSITIVE,
    "wind.gust_sd_fps": _range(0.0, 50.0),
    "wind.direction_deg": _range(-360.0, 360.0),
    "runway.gpip_ft": NON_NEGATIVE,
    "runway.heading_deg": _range(-360.0, 360.0),
    "runway.glideslope_deg": _range(0.0, 10.0, lo_open=True),
    "route.latitude_deg": LATITUDE,
    "route.longitude_deg": LONGITUDE,
    "route.airspeed_kt": AIRSPEED,
    "route.turn_radius_ft": POSITIVE,
    "route.turn_center": _one_of((0, 1)),
    "route.turn_sense": _one_of((-1, 1)),
    "route.vortac_latitude_deg": LATITUDE,
    "route.vortac_longitude_deg": LONGITUDE,
    "route.mls_latitude_deg": LATITUDE,
    "route.mls_longitude_deg": LONGITUDE,
    "route.path_method": _one_of(PATH_METHODS),
    "route.tangent_limit_ft": NON_NEGATIVE,
    "store.tables": _one_of(STORE_TABLES),
    **SENSOR_RULES,
    "navigator.bias_states": _one_of(tuple(catalog.BY_NAME) + INPUT_ERROR_STATES),
    "navigator.input_noise_sd_mps2": NON_NEGATIVE,
    "navigator.input_noise_sd_dps": NON_NEGATIVE,
    "navigator.wind_noise_sd_mps": NON_NEGATIVE,
    "navigator.measurement_noise_sd": POSITIVE,
    "navigator.bias_sd": NON_NEGATIVE,
    "navigator.initial_error_sd": NON_NEGATIVE,
    "navigator.initial_sd": POSITIVE,
    "navigator.position_bound_m": POSITIVE,
    "navigator.velocity_bound_mps": POSITIVE,
    "navigator.angle_bound_deg": POSITIVE,
    "navigator.radar_height_m": POSITIVE,
    "navigator.window_s": _range(0.0, 10.0, lo_open=True),
    "navigator.detector": _one_of(("glr", "innovation_gate")),
    "navigator.gate_sigmas": _range(1.0, 100.0),
    "navigator.max_redundancy": _range(1, 3),
    "navigator.estimation_windows": _range(1, 20),
    "navigator.healing_windows": _range(1, 60),
    "navigator.failure_prior": _range(0.0, 1.0, lo_open=True, hi_open=True),
    "navigator.dual_failure_prior": _range(0.0, 1.0, lo_open=True, hi_open=True),
    "navigator.bias_threshold": NON_NEGATIVE,
    "navigator.failure_threshold": POSITIVE,
    "run.seeds": _range(1, 1_000_000),
    "run.batch_size": _range(0),
    "run.batch": _range(0),
}

MIN_WAYPOINTS, MAX_WAYPOINTS = 2, 10

# navigator vectors: (field, allowed lengths, what they are ordered by)
_NAVIGATOR_LENGTHS = (
    ("input_noise_sd_mps2", (0, 3), "accelerometers x, y, z"),
    ("input_noise_sd_dps", (0, 3), "rate gyros p, q, r"),
    ("wind_noise_sd_mps", (2,), "wind x, y"),
    ("measurement_noise_sd", (0, 8), "Table 1 measurements (NYMAX)"),
    ("bias_sd", (0, 14), "Table 1 sensor types (NFMAX)"),
    ("initial_error_sd", (11,), "Table 1 states (NX)"),
    ("estimation_windows", (14,), "Table 1 sensor types (NFMAX)"),
    ("failure_prior", (14,), "Table 1 sensor types (NFMAX)"),
    ("dual_failure_prior", (3,), "MLS azimuth, elevation, range"),
    ("bias_threshold", (14,), "Table 1 sensor types (NFMAX)"),
    ("failure_threshold", (14,), "Table 1 sensor types (NFMAX)"),
    ("initial_sd", (11,), "Table 1 states (NX)"),
)


def navigator_problems(cfg: FindsConfig) -> list[str]:
    """Lengths of the FILTIN vectors and the bias-state list."""
    nav = cfg.navigator
    problems = []
    for name, lengths, order in _NAVIGATOR_LENGTHS:
        n = len(getattr(nav, name))
        if n not in lengths:
            allowed = " or ".join(str(k) for k in lengths)
            problems.append(f"navigator.{name}: {n} entries: must have {allowed} ({order})")
    if len(set(nav.bias_states)) != len(nav.bias_states):
        problems.append(f"navigator.bias_states={list(nav.bias_states)!r}: must not repeat")
    return problems


def _problems(cfg: FindsConfig) -> list[str]:
    problems = []
    for key, value in flat_items(cfg).items():
        values = list(enumerate(value)) if isinstance(value, list) else [(None, value)]
        for index, v in values:
            name = key if index is None else f"{key}[{index}]"
            if isinstance(v, float) and not math.isfinite(v):
                problems.append(f"{name}={v!r}: must be finite")
            elif key in RULES and (rule := RULES[key](v)) is not None:
                problems.append(f"{name}={v!r}: {rule}")

    program, runway, route, store = cfg.program, cfg.runway, cfg.route, cfg.store
    if program.guidance_source == "estimate" and not program.navigator:
        problems.append(
            "program.guidance_source='estimate': needs program.navigator=true (IEST=1 needs FILTER)"
        )
    problems += navigator_problems(cfg)
    if runway.localizer_distance_ft <= runway.gpip_ft:
        problems.append(
            f"runway.localizer_distance_ft={runway.localizer_distance_ft!r}:"
            f" must be > runway.gpip_ft={runway.gpip_ft!r}"
        )

    nw = len(route.latitude_deg)
    if not MIN_WAYPOINTS <= nw <= MAX_WAYPOINTS:
        problems.append(
            f"route.latitude_deg: {nw} waypoints (NW): must be {MIN_WAYPOINTS}..{MAX_WAYPOINTS}"
        )
    else:
        for name, required, label in (
            ("longitude_deg", nw, "NW"),
            ("altitude_ft", nw, "NW"),
            ("airspeed_kt", nw, "NW"),
            ("turn_radius_ft", nw - 2, "NW-2"),
            ("turn_center", nw - 2, "NW-2"),
            ("turn_sense", nw - 2, "NW-2"),
        ):
            n = len(getattr(route, name))
            if n != required:
                problems.append(
                    f"route.{name}: {n} entries: must have {label}={required}"
                    f" (NW = len(route.latitude_deg) = {nw})"
                )

    problems += sensor_problems(cfg)
    if not store.root.strip():
        problems.append(f"store.root={store.root!r}: must not be empty")
    if not store.sweep_id.strip() or re.search(r"[/\\]", store.sweep_id):
        problems.append(f"store.sweep_id={store.sweep_id!r}: must be a non-empty name without '/'")
    return problems


def validate(cfg: FindsConfig) -> None:
    """Check every range and cross-key rule; raise one single-line :class:`ConfigError`.

    All problems are reported at once, joined by ``"; "``, each as
    ``key=value: rule`` (values in ``repr`` form), e.g. ``program.dt_s=0.0: must be > 0``.
    """
    problems = _problems(cfg)
    if problems:
        raise ConfigError("; ".join(problems))


# --- plain views ----------------------------------------------------------------------------


def _plain(value: Any) -> Any:
    if dataclasses.is_dataclass(value):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    return value


def to_dict(cfg: FindsConfig) -> dict[str, Any]:
    """The configuration as a plain JSON-able dict (tuples become lists)."""
    return _plain(cfg)


def flat_items(cfg: FindsConfig) -> dict[str, object]:
    """Dotted key → plain value (``{"program.dt_s": 0.05, ...}``) for the run catalog.

    Nested sections are flattened too (``sensors.mls.noise_sd``); lists stay values.
    """
    out: dict[str, object] = {}

    def walk(prefix: str, node: Mapping[str, Any]) -> None:
        for key, value in node.items():
            if isinstance(value, Mapping):
                walk(f"{prefix}{key}.", value)
            else:
                out[f"{prefix}{key}"] = value

    walk("", to_dict(cfg))
    return out
