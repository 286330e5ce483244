"""Sensor and failure models (users' guide eqs. 1-17) with fixed seeds and stated tolerances.

Most tests drive the kernel with a synthetic truth history through
:func:`finds.sensors.model.simulate` (the per-tick kernel the engine runs); the flight
tests use the users' guide sample.
"""

from __future__ import annotations

import functools
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy import stats

from finds.config import ConfigError, FailureSpec, compose, validate
from finds.environment import mls
from finds.sensors import catalog
from finds.sensors import kernels as sk
from finds.sensors.model import build_suite, config_si, simulate
from finds.sensors.validation import RAMP_KEY, schedule_problems
from finds.store import schemas
from finds.units import DEG, G0, KT

# the users' guide sample flown on the truth (FILTER=F, IEST=0)
SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
]
DT = 0.05
FAMILIES = tuple(catalog.FAMILIES)
ALL_OFF = [f"sensors.{f}.replicas=0" for f in FAMILIES] + ["failures=none"]
# Users' guide defaults (§3.3), in each family's config unit, first replica
SDN = {"radar_altimeter": 0.3048, "airspeed": 2.0, "rate_gyro": 0.02}
SDN |= {"accelerometer": 0.01, "attitude_gyro": 0.23, "mls": 0.03}
N_TICKS = 20000
# std of a sample std over n normals is sigma / sqrt(2 n): 0.5 % here; allow 5 of those
SD_TOL = 5.0 / math.sqrt(2 * N_TICKS)


def only(family: str, *overrides: str) -> list[str]:
    """Compose overrides simulating just ``family``."""
    off = [o for o in ALL_OFF if not o.startswith(f"sensors.{family}.")]
    if not any(o.startswith(f"sensors.{family}.replicas=") for o in overrides):
        off.append(f"sensors.{family}.replicas=1")
    return [*SAMPLE, *off, *overrides]


def suite_of(*overrides: str):
    return build_suite(compose(list(overrides)))


@functools.cache
def cached_suite(*overrides: str):
    """:func:`suite_of`, composed once per override list (the suites are not mutated)."""
    return suite_of(*overrides)


def truth_history(n: int = N_TICKS, **values: float) -> np.ndarray:
    """A constant truth: ``values`` maps sensor names to their true value (SI)."""
    truth = np.zeros((n, 15))
    for name, v in values.items():
        truth[:, catalog.BY_NAME[name].index] = v
    return truth


TRUE_VALUES = {"airspeed": 65.0, "radar_altimeter": 20.0, "mls_range": 3000.0}


# --- catalog ---------------------------------------------------------------------------------


def test_catalog_is_table_1_and_the_store_uses_it():
    assert [s.index for s in catalog.SENSORS] == list(range(1, 15))
    assert schemas.SENSOR_TYPES is catalog.SENSOR_TYPES
    assert schemas.FAILURE_TYPES is catalog.FAILURE_TYPES
    assert catalog.SENSOR_TYPES[8] == "mls_elevation" and catalog.FAILURE_TYPES[2] == "bias"


@pytest.mark.parametrize(
    ("family", "modes"),
    [
        ("radar_altimeter", {"increased_noise", "bias", "hardover", "null", "ramp"}),
        ("airspeed", {"increased_noise", "bias", "hardover", "null", "ramp"}),
        ("rate_gyro", {"increased_noise", "bias", "scale_factor", "hardover", "null", "ramp"}),
        ("accelerometer", {"increased_noise", "bias", "scale_factor", "hardover", "null", "ramp"}),
        ("attitude_gyro", {"increased_noise", "bias", "hardover", "null", "ramp"}),
        ("mls", {"increased_noise", "bias", "null", "ramp"}),
    ],
)
def test_allowed_failure_modes_are_the_guides(family, modes):
    assert set(catalog.FAMILIES[family].modes) == modes


# --- random numbers --------------------------------------------------------------------------


def test_counter_based_normals_are_standard_normal_and_independent():
    keys = [np.uint64(k) for k in (1, 2, 0xDEADBEEF)]
    n = 200_000
    z = np.array([[sk.normal(k, i) for i in range(n)] for k in keys])
    for row in z:
        assert abs(row.mean()) < 4.0 / math.sqrt(n)
        assert abs(row.std() - 1.0) < 4.0 / math.sqrt(2 * n)
        assert stats.kstest(row, "norm").pvalue > 1e-3
        assert abs(np.corrcoef(row[:-1], row[1:])[0, 1]) < 4.0 / math.sqrt(n)  # lag 1
    for a, b in ((0, 1), (0, 2), (1, 2)):
        assert abs(np.corrcoef(z[a], z[b])[0, 1]) < 4.0 / math.sqrt(n)
    # tail mass beyond the ziggurat's base strip r = 3.4426
    tail = (np.abs(z) > 3.442619855899).mean()
    expected = 2.0 * stats.norm.sf(3.442619855899)
    assert abs(tail - expected) < 5.0 * math.sqrt(expected / z.size)


def test_uniforms_are_uniform_and_the_python_path_agrees():
    key = np.uint64(12345)
    u = np.array([sk.uniform(key, i) for i in range(100_000)])
    assert u.min() > 0.0 and u.max() < 1.0
    assert stats.kstest(u, "uniform").pvalue > 1e-3
    with np.errstate(over="ignore"):  # uint64 arithmetic wraps by design
        assert sk.uniform.py_func(key, 17) == sk.uniform(key, 17)
        assert sk.normal.py_func(key, 17) == sk.normal(key, 17)
    p = np.linspace(1e-12, 1 - 1e-12, 1001)
    ref = stats.norm.ppf(p)
    ours = np.array([sk.inverse_normal_cdf(x) for x in p])
    np.testing.assert_allclose(ours, ref, rtol=1e-13, atol=1e-13)


# --- generic model, eqs. (1)-(8) -------------------------------------------------------------


@pytest.mark.parametrize("family", FAMILIES)
def test_noise_sigma_per_family(family):
    """Measured minus (biased) truth has the configured σ, for every replica."""
    suite = suite_of(*only(family, f"sensors.{family}.replicas=3", "sensors.mls.white_noise=true"))
    meas, _ = simulate(suite, truth_history(**TRUE_VALUES), DT)
    for c, ch in enumerate(suite.channels):
        s = ch.sensor
        x = TRUE_VALUES.get(s.name, 0.0)
        if s.family in ("rate_gyro", "accelerometer"):
            x = 0.0  # zero truth: misalignment has nothing to mix
        sd = SDN[family] * (0.01 * x if family == "airspeed" else config_si(s))
        if s.name == "mls_range":
            sd = 3.0
        std = meas[:, c].std()
        assert abs(std / ((1.0 + suite.ch_f[c, sk.CF_SF]) * sd) - 1.0) < SD_TOL, (s.name, std)


def test_multiplicative_noise_scales_with_the_truth_additive_does_not():
    suite = suite_of(*only("airspeed", "sensors.radar_altimeter.replicas=1"))
    (ias,) = [c for c, ch in enumerate(suite.channels) if ch.sensor.name == "airspeed"]
    (ra,) = [c for c, ch in enumerate(suite.channels) if ch.sensor.name == "radar_altimeter"]
    stds = []
    for v in (60.0, 120.0):  # inside SLIMAS (51.4, 205.8 m/s)
        meas, _ = simulate(suite, truth_history(airspeed=v, radar_altimeter=v), DT)
        stds.append((meas[:, ias].std(), meas[:, ra].std()))
    (ias60, ra60), (ias120, ra120) = stds
    assert ias120 / ias60 == pytest.approx(2.0, rel=1e-9)  # the same noise draws, doubled
    assert ra120 == pytest.approx(ra60, rel=1e-9)
    assert ias60 == pytest.approx(0.02 * 60.0, rel=SD_TOL)


@pytest.mark.parametrize(
    ("family", "bias_key", "sf"),
    [
        ("rate_gyro", "bias_sd_dps", True),
        ("accelerometer", "bias_sd_g", True),
        ("attitude_gyro", "bias_sd_deg", False),
        ("mls", "bias_sd", False),
        ("airspeed", "bias_sd_mps", False),
        ("radar_altimeter", "bias_sd_m", False),
    ],
)
def test_bias_and_scale_factor_draws_have_their_sigma(family, bias_key, sf):
    """ID=2: biases are σ_b N(0,1) and scale factors 0.01 SDSF N(0,1), over 300 seeds x
    3 replicas; the sample std of n normals is within 4/sqrt(2n) (6 %) of σ."""
    base = compose(only(family, f"sensors.{family}.replicas=3"))
    section = getattr(base.sensors, family)
    biases, sfs, sds, sf_sds = [], [], [], []
    for seed in range(300):
        suite = build_suite(replace(base, program=replace(base.program, seed=seed)))
        for c, ch in enumerate(suite.channels):
            i = (ch.replica - 1) * len(catalog.family_sensors(family)) + ch.sensor.axis
            biases.append(suite.ch_f[c, sk.CF_BIAS])
            sds.append(getattr(section, bias_key)[i] * config_si(ch.sensor))
            if sf:
                sfs.append(suite.ch_f[c, sk.CF_SF])
                sf_sds.append(0.01 * section.scale_factor_sd_percent[i])
    z = np.array(biases) / np.array(sds)
    assert abs(z.std() - 1.0) < 4.0 / math.sqrt(2 * z.size)
    assert abs(z.mean()) < 4.0 / math.sqrt(z.size)
    if sf:
        zs = np.array(sfs) / np.array(sf_sds)
        assert abs(zs.std() - 1.0) < 4.0 / math.sqrt(2 * zs.size)
    else:
        assert np.all(suite.ch_f[:, sk.CF_SF] == 0.0)


@pytest.mark.parametrize("family", ["rate_gyro", "accelerometer"])
def test_misalignment_matrix_has_the_form_of_eq_2(family):
    theta = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]) * 1e-3  # xy, xz, yx, yz, zx, zy
    tm = np.zeros((3, 3))
    sk.misalignment_matrix(theta, tm)
    xy, xz, yx, yz, zx, zy = theta
    np.testing.assert_array_equal(tm, [[1, -yz, zy], [xz, 1, zx], [-xy, yx, 1]])
    tm_py = np.zeros((3, 3))
    sk.misalignment_matrix.py_func(theta, tm_py)
    np.testing.assert_array_equal(tm, tm_py)
    # ID=1: the angles are SDTM itself; measuring unit truths reads T_M's columns
    suite = suite_of(
        *only(family, f"sensors.{family}.init=deterministic"),
        f"sensors.{family}.noise_sd_{'dps' if family == 'rate_gyro' else 'g'}=[0,0,0]",
        f"sensors.{family}.bias_sd_{'dps' if family == 'rate_gyro' else 'g'}=[0,0,0]",
        f"sensors.{family}.scale_factor_sd_percent=[0,0,0]",
        f"sensors.{family}.misalignment_sd_deg=[0.1,0.2,0.3,0.4,0.5,0.6]",
    )
    expected = np.zeros((3, 3))
    sk.misalignment_matrix(np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]) * DEG, expected)
    np.testing.assert_allclose(suite.misalignment[(family, 1)], expected, rtol=0, atol=1e-15)
    first = catalog.family_sensors(family)[0].index
    for j in range(3):
        truth = np.zeros((1, 15))
        truth[0, first + j] = 1.0
        meas, _ = simulate(suite, truth, DT)
        np.testing.assert_allclose(meas[0], expected[:, j], rtol=0, atol=1e-15)


def test_random_misalignment_angles_have_sdtm_sigma():
    base = compose(only("rate_gyro", "sensors.rate_gyro.replicas=3"))
    angles = []
    for seed in range(200):
        suite = build_suite(replace(base, program=replace(base.program, seed=seed)))
        for r in (1, 2, 3):
            tm = suite.misalignment[("rate_gyro", r)]
            angles += [-tm[2, 0], tm[1, 0], tm[2, 1], -tm[0, 1], tm[1, 2], tm[0, 2]]
    z = np.array(angles) / (0.4 * DEG)
    assert np.all(np.diag(tm) == 1.0)
    assert abs(z.std() - 1.0) < 4.0 / math.sqrt(2 * z.size)


def test_deterministic_init_is_eqs_1_to_8_in_closed_form():
    """ID=1: bias = SDB, SF = 0.01 SDSF, angles = SDTM and the noise term is SDN (eq. 6)."""
    suite = suite_of(*only("rate_gyro", "sensors.rate_gyro.init=deterministic"))
    truth = truth_history(3, rate_gyro_p=0.1, rate_gyro_q=-0.05, rate_gyro_r=0.02)
    meas, _ = simulate(suite, truth, DT)
    tm = suite.misalignment[("rate_gyro", 1)]
    x = tm @ np.array([0.1, -0.05, 0.02])
    expected = (x + 0.02 * DEG + 0.278e-4 * DEG) * (1.0 + 0.01 * 0.01)
    np.testing.assert_allclose(meas[0], expected, rtol=1e-15)


@pytest.mark.parametrize(
    ("family", "sensor", "true", "lo", "hi"),
    [
        ("rate_gyro", "rate_gyro_q", 3.0, -100.0 * DEG, 100.0 * DEG),
        ("accelerometer", "accel_z", -40.0, -2.0 * G0, 2.0 * G0),
        ("attitude_gyro", "attitude_psi", 20.0, -600.0 * DEG, 600.0 * DEG),
        ("airspeed", "airspeed", 300.0, 100.0 * KT, 400.0 * KT),
        ("airspeed", "airspeed", 20.0, 100.0 * KT, 400.0 * KT),
    ],
)
def test_limiter_symmetric_and_asymmetric(family, sensor, true, lo, hi):
    suite = suite_of(*only(family))
    meas, _ = simulate(suite, truth_history(200, **{sensor: true}), DT)
    c = [c for c, ch in enumerate(suite.channels) if ch.sensor.name == sensor][0]
    assert np.all(meas[:, c] == (hi if true > 0 and true > hi else lo))


def test_radar_altimeter_and_mls_have_no_limiter():
    suite = suite_of(*only("radar_altimeter", "sensors.mls.replicas=1"))
    meas, _ = simulate(suite, truth_history(50, radar_altimeter=20000.0, mls_range=50000.0), DT)
    assert np.all(meas[:, suite.channel_index("radar_altimeter", 1)] > 15000.0)  # SLIMRA 10 km
    assert np.all(meas[:, suite.channel_index("mls_range", 1)] > 45000.0)


# --- failures, eqs. (9)-(17) -----------------------------------------------------------------

ONSET, END = 1.0, 2.0
CASES = [
    (f, s.name, m)
    for f in FAMILIES
    for s in catalog.family_sensors(f)[:1]
    for m in catalog.FAMILIES[f].modes
]
CASES += [("mls", "mls_range", m) for m in catalog.FAMILIES["mls"].modes]


def _deterministic(family: str, sensor: str, mode: str, level: str = "") -> list[str]:
    # YAML reads a bare null as None: the mode name is quoted
    spec = (
        f"{{sensor: {sensor}, replica: 1, mode: '{mode}', onset_s: {ONSET}, end_s: {END}{level}}}"
    )
    return [
        *only(family, f"sensors.{family}.init=deterministic", f"sensors.{family}.replicas=2"),
        f"failures.schedule=[{spec}]",
    ]


@pytest.mark.parametrize("sign", [1.0, -1.0], ids=["positive", "negative"])
@pytest.mark.parametrize(("family", "sensor", "mode"), CASES)
def test_every_allowed_mode_acts_from_onset_to_end(family, sensor, mode, sign):
    """ID=1 (no jitter, noise term = σ): the failed channel equals the closed form of eqs.
    (10)-(17) for ONSET <= t < END and its normal value before and after; the second
    replica is untouched. A positive and a negative truth: hardover goes to the upper stop
    limit for x_m >= 0 (eq. 15) and to the lower one for x_m < 0 (eq. 16)."""
    level = ", level: 0.5" if mode == "ramp" else ""
    suite = cached_suite(*_deterministic(family, sensor, mode, level))
    normal = cached_suite(
        *only(family, f"sensors.{family}.init=deterministic", f"sensors.{family}.replicas=2")
    )
    s = catalog.BY_NAME[sensor]
    x = sign * TRUE_VALUES.get(sensor, 0.3 if family != "airspeed" else 65.0)
    truth = truth_history(int(3.0 / DT), **{sensor: x})
    meas, _ = simulate(suite, truth, DT)
    ref, _ = simulate(normal, truth, DT)
    t = np.arange(truth.shape[0]) * DT
    c = suite.channel_index(sensor, 1)
    on = (t >= ONSET) & (t < END)
    np.testing.assert_array_equal(meas[~on, c], ref[~on, c])
    other = suite.channel_index(sensor, 2)
    np.testing.assert_array_equal(meas[:, other], ref[:, other])
    f = suite.ch_f[c]
    row = suite.failures[0]
    level_si = suite.fl_f[0, sk.FF_LEVEL]
    xt = x if f[sk.CF_TM0] == 0.0 or s.family not in ("rate_gyro", "accelerometer") else None
    if xt is None:  # misaligned triad: the channel's row of T_M times the truth
        first = catalog.family_sensors(family)[0].index
        xt = float(f[sk.CF_TM0 + s.index - first] * x)
    sd, b, sf = f[sk.CF_SD], f[sk.CF_BIAS], f[sk.CF_SF]
    mult = catalog.FAMILIES[family].multiplicative
    tt = t[on]
    if mode == "increased_noise":
        sd = level_si
    elif mode == "bias":
        b = level_si
    elif mode == "scale_factor":
        sf = level_si
    if mode == "ramp":
        b = b + 0.5 * s.si / s.si * config_si(s) * (tt - ONSET)
    expected = ((1.0 + sd) * xt if mult else xt + sd) + b
    expected = expected * (1.0 + sf)
    if catalog.FAMILIES[family].limiter != "none":
        expected = np.clip(expected, f[sk.CF_LO], f[sk.CF_HI])
    if mode == "hardover":
        expected = np.where(expected >= 0.0, f[sk.CF_HI], f[sk.CF_LO])
    if mode == "null":
        expected = 0.0
    np.testing.assert_allclose(meas[on, c], expected * np.ones(on.sum()), rtol=1e-12, atol=1e-15)
    assert row.onset_s == ONSET and row.end_s == END
    if mode == "hardover":  # eqs. (15)-(16) spelled out: the sign of the truth decides
        lo, hi = f[sk.CF_LO], f[sk.CF_HI]
        if family == "airspeed":  # SLIMAS' lower limit 100 kt > 0: always the upper one
            assert np.all(meas[on, c] == hi) and hi == pytest.approx(400.0 * KT)
        else:
            assert lo == -hi and hi > 0.0  # symmetric SLIMxx (RA: SLIMRA)
            assert np.all(meas[on, c] == (hi if sign > 0 else lo))


def test_failure_levels_follow_the_guides_convention():
    """Multiples of the FIRST replica's σ of that type; absolute where that σ is 0."""
    cfg = compose(
        [
            *only("mls", "sensors.mls.replicas=2"),
            "sensors.mls.bias_sd=[0.03,0.0,4.0,0.05,0.05,4.0]",
            "failures.schedule=[{sensor: mls_azimuth, replica: 2, mode: bias, onset_s: 10},"
            " {sensor: mls_elevation, replica: 2, mode: bias, onset_s: 10},"
            " {sensor: mls_range, replica: 1, mode: increased_noise, level: 2, onset_s: 10}]",
        ]
    )
    az, el, rng = build_suite(cfg).failures
    assert az.level == pytest.approx(10 * 0.03) and az.level_sigma == 10.0  # FIBML, SDBML(1)
    assert el.level == 10.0 and el.level_sigma is None  # SDBML(2) = 0: absolute
    assert rng.level == pytest.approx(2 * 3.0) and rng.level_sigma == 2.0  # FINML=2 x SDNML(3)
    assert az.unit == "deg" and rng.unit == "m"


@pytest.mark.parametrize(
    ("family", "sensor", "noise", "x", "sd1", "sd2"),
    [
        # additive (eq. 4): rate gyro Q, zero truth; σ in rad/s
        (
            "rate_gyro",
            "rate_gyro_q",
            "sensors.rate_gyro.noise_sd_dps=[0.02,0.02,0.02,0.05,0.05,0.05]",
            0.0,
            0.02 * DEG,
            0.05 * DEG,
        ),
        # multiplicative (eq. 3): IAS at 120 m/s, σ = σ_MN × x (SLIMAS 51.4..205.8 m/s is
        # 5.8 failed σ away)
        ("airspeed", "airspeed", "sensors.airspeed.noise_sd_percent=[1.0,3.0]", 120.0, 1.2, 3.6),
    ],
)
def test_increased_noise_under_random_init_is_fin_times_the_first_replicas_sigma(
    family, sensor, noise, x, sd1, sd2
):
    """ID=2, white noise, fixed seed: replica 2 fails with increased noise at the default
    FIN = 10 (FINRG, FINAS). Before the jittered onset its noise σ is its own (sd2); from the
    onset it is FIN × σ of the FIRST replica (sd1), eqs. (10)-(11), not FIN × sd2. Tolerance:
    5 standard errors of a sample standard deviation, 5/sqrt(2n) relative (2.5 % after the
    onset, n = 20000; 3.5 % before, n = 10000)."""
    n_before, n_after = 10_000, 20_000
    onset = n_before * DT
    suite = suite_of(
        *only(family, f"sensors.{family}.replicas=2", noise),
        f"failures.schedule=[{{sensor: {sensor}, replica: 2, mode: increased_noise,"
        f" onset_s: {onset - 6.0}}}]",
    )
    assert suite.init[family] == "random"
    row = suite.failures[0]
    assert onset - 6.0 <= row.onset_s <= onset  # eq. (9)'s jitter over 6 s
    assert row.level_sigma == 10.0
    n = int(round((row.onset_s + n_after * DT) / DT)) + 1
    meas, _ = simulate(suite, truth_history(n, **{sensor: x}), DT)
    t = np.arange(n) * DT
    c = suite.channel_index(sensor, 2)
    sf = 1.0 + suite.ch_f[c, sk.CF_SF]  # RG scale factor (IAS: 0)
    before, after = meas[t < row.onset_s, c], meas[t >= row.onset_s, c]
    assert before.size >= n_before - 120 and after.size >= n_after
    tol_before = 5.0 / math.sqrt(2 * before.size)
    tol_after = 5.0 / math.sqrt(2 * after.size)
    assert abs(before.std() / (sf * sd2) - 1.0) < tol_before, before.std()
    assert abs(after.std() / (sf * 10.0 * sd1) - 1.0) < tol_after, after.std()
    # and replica 1, not failed, keeps its own σ
    other = meas[:, suite.channel_index(sensor, 1)]
    sf1 = 1.0 + suite.ch_f[suite.channel_index(sensor, 1), sk.CF_SF]
    assert abs(other.std() / (sf1 * sd1) - 1.0) < 5.0 / math.sqrt(2 * n)


def _with_schedule(cfg, *specs: FailureSpec, **ramp_defaults):
    """``cfg`` with ``failures.schedule`` = specs and some FRxx defaults replaced."""
    failures = replace(cfg.failures, schedule=specs)
    for family, value in ramp_defaults.items():
        section = getattr(failures, family)
        failures = replace(failures, **{family: replace(section, **{RAMP_KEY[family]: value})})
    return replace(cfg, failures=failures)


def test_a_ramp_needs_a_non_zero_slope():
    """FRxx defaults to 0.0: a ramp with that slope (or an explicit level 0) would be
    scheduled, raise its onset event and change nothing. It is a config error naming the
    key and value; a non-zero slope of either sign, or a non-zero default, is fine."""
    base = compose([*SAMPLE, "failures=none"])
    ramp = FailureSpec(sensor="mls_elevation", replica=2, mode="ramp", onset_s=75.0)
    zero = _with_schedule(base, replace(ramp, level=0.0))
    (problem,) = schedule_problems(zero)
    assert problem == "failures.schedule[0].level=0.0: the ramp slope must be non-zero"
    default = _with_schedule(base, ramp)
    (problem,) = schedule_problems(default)
    assert problem.startswith("failures.schedule[0].level=None: the ramp slope must be non-zero")
    assert "failures.mls.ramp_per_s[1]=0.0" in problem  # FRML(2), elevation
    radar = _with_schedule(base, FailureSpec(sensor="radar_altimeter", mode="ramp", onset_s=9.0))
    (problem,) = schedule_problems(radar)
    assert "failures.radar_altimeter.ramp_mps=0.0" in problem  # a scalar default (FRRA)
    for ok in (
        _with_schedule(base, replace(ramp, level=-0.01)),
        _with_schedule(base, ramp, mls=(0.0, 0.02, 0.0)),
        _with_schedule(base, replace(ramp, mode="bias")),
    ):
        assert schedule_problems(ok) == []
        validate(ok)
    # validate() (so compose and the CLI) reports it, on one line
    with pytest.raises(ConfigError, match=r"^failures\.schedule\[0\]\.level=0\.0: the ramp"):
        validate(zero)
    # a zero-slope ramp really is a no-op: what the rule prevents
    suite = build_suite(zero)
    normal = build_suite(_with_schedule(base))
    truth = truth_history(int(90 / DT), **TRUE_VALUES)
    np.testing.assert_array_equal(simulate(suite, truth, DT)[0], simulate(normal, truth, DT)[0])


def test_random_init_jitters_the_onset_within_tf_tf_plus_6():
    base = compose([*SAMPLE])
    onsets = []
    for seed in range(400):
        suite = build_suite(replace(base, program=replace(base.program, seed=seed)))
        onsets.append(suite.failures[0].onset_s)
    onsets = np.array(onsets)
    assert onsets.min() >= 75.0 and onsets.max() <= 81.0
    assert stats.kstest((onsets - 75.0) / 6.0, "uniform").pvalue > 1e-3
    det = compose([*SAMPLE, "sensors.mls.init=deterministic"])
    assert build_suite(det).failures[0].onset_s == 75.0
    neg = compose(
        [
            *SAMPLE,
            "sensors.mls.init=deterministic",
            "failures.schedule=[{sensor: mls_elevation, replica: 2, mode: bias, onset_s: -75}]",
        ]
    )
    assert 75.0 <= build_suite(neg).failures[0].onset_s <= 81.0  # TF < 0 jitters too


def test_simultaneous_failures_and_repair():
    """Two failures on one channel at once (bias then ramp adds to it) and one on another
    type; after end_s each channel is back to normal."""
    cfg = compose(
        [
            *only("attitude_gyro", "sensors.attitude_gyro.init=deterministic"),
            "failures.schedule=[{sensor: attitude_theta, mode: bias, level: 2, onset_s: 1,"
            " end_s: 3},"
            " {sensor: attitude_theta, mode: ramp, level: 1, onset_s: 2, end_s: 3},"
            " {sensor: attitude_phi, mode: 'null', onset_s: 1}]",
        ]
    )
    suite = build_suite(cfg)
    meas, _ = simulate(suite, truth_history(int(4 / DT)), DT)
    t = np.arange(meas.shape[0]) * DT
    th = suite.channel_index("attitude_theta", 1)
    phi = suite.channel_index("attitude_phi", 1)
    sd, b = 0.23 * DEG, 0.1 * DEG
    level = 2 * 0.1 * DEG  # FIB multiple of SDBAG(2)
    np.testing.assert_allclose(meas[t < 1, th], sd + b)
    np.testing.assert_allclose(meas[(t >= 1) & (t < 2), th], sd + level)
    w = (t >= 2) & (t < 3)
    np.testing.assert_allclose(meas[w, th], sd + level + 1.0 * DEG * (t[w] - 2.0))
    np.testing.assert_allclose(meas[t >= 3, th], sd + b)
    assert np.all(meas[t >= 1, phi] == 0.0) and np.all(meas[t < 1, phi] != 0.0)


# --- MLS -------------------------------------------------------------------------------------


def test_mls_correlated_noise_has_its_correlation_time():
    """IWHMLS=0: the lag-τ autocorrelation gives τ̂ = -τ/ln ρ̂(τ) within 10 % of τ."""
    tau = 0.5
    suite = suite_of(*only("mls"), f"sensors.mls.noise_correlation_time_s={tau}")
    meas, _ = simulate(suite, truth_history(200_000, mls_range=3000.0), DT)
    lag = round(tau / DT)
    for c in range(3):
        e = meas[:, c] - meas[:, c].mean()
        rho = np.dot(e[:-lag], e[lag:]) / np.dot(e, e)
        tau_hat = -lag * DT / math.log(rho)
        assert abs(tau_hat / tau - 1.0) < 0.10, (c, tau_hat)
        assert abs(e.std() / suite.ch_f[c, sk.CF_SD] - 1.0) < 0.05  # stationary σ


def test_mls_white_noise_is_white():
    suite = suite_of(*only("mls"), "sensors.mls.white_noise=true")
    meas, _ = simulate(suite, truth_history(100_000), DT)
    e = meas[:, 0] - meas[:, 0].mean()
    assert abs(np.dot(e[:-1], e[1:]) / np.dot(e, e)) < 4.0 / math.sqrt(e.size)


def test_mls_dropout_and_outlier_rates_match_ac_and_ca():
    """AC = 0.9: 10 % of samples dropped and 10 % outliers of CA σ_b, within 4 binomial
    standard deviations."""
    n = 50_000
    suite = suite_of(
        *only("mls"),
        "sensors.mls.noise_sd=[0,0,0]",
        "sensors.mls.not_dropped_probability=[0.9,0.95,0.8]",
        "sensors.mls.outlier_bias_sigmas=[5,5,5]",
    )
    meas, valid = simulate(suite, truth_history(n), DT)
    for c, ac in enumerate((0.9, 0.95, 0.8)):
        p = 1.0 - ac
        tol = 4.0 * math.sqrt(p * ac / n)
        assert abs((~valid[:, c]).mean() - p) < tol
        b = suite.ch_f[c, sk.CF_BIAS]
        outlier = np.abs(meas[:, c] - b - suite.ch_f[c, sk.CF_OUTLIER]) < 1e-12
        assert abs(outlier.mean() - p) < tol
        assert suite.ch_f[c, sk.CF_OUTLIER] == pytest.approx(
            5 * (0.03 * DEG if c < 2 else 4.0)
        )  # Fig. 7
        # dropouts and outliers are independent draws
        assert abs((outlier & ~valid[:, c]).mean() - p * p) < 4.0 * math.sqrt(p * p / n)


@pytest.mark.parametrize(
    ("antenna", "limits", "axis_fn"),
    [
        (mls.AZ_X, mls.AZ_RMIN, mls.azimuth_covered),
        (mls.EL_X, mls.EL_RMIN, mls.elevation_covered),
        (mls.AZ_X, mls.RN_RMIN, mls.range_covered),
    ],
)
def test_coverage_boundaries(antenna, limits, axis_fn):
    """Just inside / outside each of RNGmin, θaz and θel of each signal."""
    g = mls.default_geometry()
    ax, ay, az = g[antenna], g[antenna + 1], g[antenna + 2]
    rmin, th_az, th_el = g[limits], g[limits + 1], g[limits + 2]
    eps = 1e-6
    d = 3000.0
    # RNGmin: x = antenna - rmin (+/-)
    assert axis_fn(g, ax - rmin - 1e-3, ay, az - 0.01)
    assert not axis_fn(g, ax - rmin + 1e-3, ay, az - 0.01)
    # azimuth edge
    for sign in (1.0, -1.0):
        x = ax - d * math.cos(th_az - eps)
        assert axis_fn(g, x, ay + sign * d * math.sin(th_az - eps), az - 1.0)
        x = ax - d * math.cos(th_az + eps)
        assert not axis_fn(g, x, ay + sign * d * math.sin(th_az + eps), az - 1.0)
    # elevation edge
    assert axis_fn(g, ax - d, ay, az - d * math.tan(th_el - eps))
    assert not axis_fn(g, ax - d, ay, az - d * math.tan(th_el + eps))
    assert mls.covered_at(g, antenna, limits, ax - d, 0.0, th_el) == axis_fn(
        g, ax - d, ay, az - d * math.tan(th_el)
    )


def test_coverage_switches_measurements_off_and_on():
    suite = suite_of(*only("mls"))
    covered = np.ones((40, 15), dtype=bool)
    covered[10:20, 8] = False  # elevation out of coverage for 0.5 s
    _, valid = simulate(suite, truth_history(40), DT, covered)
    el = suite.channel_index("mls_elevation", 1)
    assert valid[:10, el].all() and not valid[10:20, el].any() and valid[20:, el].all()
    assert valid[:, suite.channel_index("mls_azimuth", 1)].all()


# --- stream independence ---------------------------------------------------------------------


def test_adding_a_replica_or_a_failure_leaves_other_streams_bit_identical():
    two = suite_of(*SAMPLE, "failures=none")
    three = suite_of(*SAMPLE, "failures=none", *[f"sensors.{f}.replicas=3" for f in FAMILIES])
    failed = suite_of(*SAMPLE)  # + the El-2 bias failure
    truth = truth_history(2000, **TRUE_VALUES)
    m2, _ = simulate(two, truth, DT)
    m3, _ = simulate(three, truth, DT)
    mf, _ = simulate(failed, truth, DT)
    for c, ch in enumerate(two.channels):
        c3 = three.channel_index(ch.sensor.name, ch.replica)
        np.testing.assert_array_equal(m2[:, c], m3[:, c3])
        np.testing.assert_array_equal(two.ch_f[c], three.ch_f[c3])
        if (ch.sensor.name, ch.replica) != ("mls_elevation", 2):
            np.testing.assert_array_equal(m2[:, c], mf[:, c])
    # the failed channel itself is unchanged until its onset
    c = two.channel_index("mls_elevation", 2)
    before = np.arange(2000) * DT < failed.failures[0].onset_s
    np.testing.assert_array_equal(m2[before, c], mf[before, c])
    assert len(three.channels) == 42


def test_sense_py_func_equals_the_compiled_kernel():
    suite = suite_of(*SAMPLE)
    truth = truth_history(1, **TRUE_VALUES)[0]
    out = []
    for fn in (sk.sense, sk.sense.py_func):  # numpy warns of the wrapping uint64 hash
        meas = np.zeros(suite.n_channels)
        valid = np.zeros(suite.n_channels, dtype=bool)
        gm = np.zeros(suite.n_channels)
        fn(3, 0.15, truth, np.ones(15, dtype=bool), suite.ch_i, suite.ch_f, suite.ch_key, gm,
           suite.fl_i, suite.fl_f, meas, valid)  # fmt: skip
        out.append(meas)
    np.testing.assert_array_equal(out[0], out[1])
