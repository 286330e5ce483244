"""The sensors in the users' guide sample flight, through the real ``finds run``.

Fig. 8 Table I gives the sample's sensor model parameters; its deterministic entries
(noise levels, stop limits, units, structure) must match exactly, its drawn ones (biases,
scale factors, misalignments) are random draws of our own streams and are checked against
those streams' numbers (not Fig. 8's). Fig. 9 / Fig. 8: the El-2 bias failure's onset,
75 s + U[0, 6] s.
"""

from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import duckdb
import numpy as np
import pytest

from finds import streams
from finds.cli import main
from finds.config import ProgramConfig, compose
from finds.engine import fly
from finds.environment import mls
from finds.events import Event
from finds.sensors import catalog
from finds.sensors import kernels as sk
from finds.sensors.model import build_suite, failure_rows, param_rows
from finds.units import DEG

# the users' guide sample flown on the truth (FILTER=F, IEST=0)
SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
]
FAMILIES = tuple(catalog.FAMILIES)

# Fig. 8 Table I: (sensor, unit, noise level, upper limit, lower limit); None = N/A.
# IAS noise is multiplicative: 2 % (the table prints 2.0000E+00 "in percent"); sensor_params
# stores the fraction 0.02 (docs/sensors.md, "Units in sensor_params"), the summary 2.0000E+00.
FIG8_TABLE_I = {
    "accel_x": ("m/s^2", 9.8066e-02, 4.9033e00, -4.9033e00),
    "accel_y": ("m/s^2", 9.8066e-02, 4.9033e00, -4.9033e00),
    "accel_z": ("m/s^2", 9.8066e-02, 1.9613e01, -1.9613e01),
    "rate_gyro_p": ("deg/s", 2.0e-02, 1.0e02, -1.0e02),
    "rate_gyro_q": ("deg/s", 2.0e-02, 1.0e02, -1.0e02),
    "rate_gyro_r": ("deg/s", 2.0e-02, 1.0e02, -1.0e02),
    "mls_azimuth": ("deg", 3.0e-02, None, None),
    "mls_elevation": ("deg", 3.0e-02, None, None),
    "mls_range": ("m", 3.0e00, None, None),
    "airspeed": ("m/s", 2.0e-02, 2.0578e02, 5.1444e01),
    "attitude_phi": ("deg", 2.3e-01, 8.0e01, -8.0e01),
    "attitude_theta": ("deg", 2.3e-01, 8.0e01, -8.0e01),
    "attitude_psi": ("deg", 2.3e-01, 6.0e02, -6.0e02),
    "radar_altimeter": ("m", 3.048e-01, None, None),
}
FIG8_ONSET_S = 80.571  # Fig. 8's El-2 onset after the jitter
# The sample's bias σ (SDBxx, the guide's defaults; SDBML(3) = 4 m from Fig. 7), scale-factor
# σ (SDSFxx, %) and misalignment σ (SDTMxx, deg), in the units of sensor_params
G = 9.80665
SAMPLE_SDB = {"accel_x": 0.01 * G, "accel_y": 0.01 * G, "accel_z": 0.01 * G}
SAMPLE_SDB |= {f"rate_gyro_{a}": 0.278e-4 for a in "pqr"}
SAMPLE_SDB |= {"mls_azimuth": 0.03, "mls_elevation": 0.03, "mls_range": 4.0}
SAMPLE_SDB |= {"airspeed": 1.0, "radar_altimeter": 0.3048}
SAMPLE_SDB |= {f"attitude_{a}": 0.1 for a in ("phi", "theta", "psi")}
SAMPLE_SDSF = {"accelerometer": 0.25, "rate_gyro": 0.01}
SAMPLE_SDTM = {"accelerometer": 0.36, "rate_gyro": 0.4}


@pytest.fixture(scope="module")
def sample_db(tmp_path_factory):
    root = tmp_path_factory.mktemp("sensors") / "db"
    # Fig. 4's default groups answer N to "Measurement ERROR histories?": add group 18
    groups = ",".join((*ProgramConfig().history_groups, "measurement_errors"))
    assert main(["run", *SAMPLE, f"store.root={root}", f"program.history_groups=[{groups}]"]) == 0
    return root


def _sql(root, table: str, query: str) -> list[tuple]:
    rel = f"read_parquet('{root}/{table}/**/*.parquet', hive_partitioning=false)"
    return duckdb.sql(query.replace("TABLE", rel)).fetchall()


def test_sample_sensor_params_is_fig8_table_i(sample_db):
    rows = _sql(
        sample_db,
        "sensor_params",
        "select sensor, sensor_type, family, replica, unit, noise_sd, noise_kind, bias,"
        " scale_factor, limit_upper, limit_lower, misalignment_11, misalignment_12 from TABLE"
        " order by sensor_type, replica",
    )
    assert len(rows) == 28  # 14 types x 2 replicas (Fig. 7: dual everything)
    for sensor, index, family, replica, unit, sd, kind, _bias, sf, hi, lo, m11, m12 in rows:
        s = catalog.BY_NAME[sensor]
        assert index == s.index and family == s.family and replica in (1, 2)
        want_unit, want_sd, want_hi, want_lo = FIG8_TABLE_I[sensor]
        assert unit == want_unit
        assert sd == pytest.approx(want_sd, rel=5e-5)  # Fig. 8 prints 5 digits
        assert kind == ("multiplicative" if sensor == "airspeed" else "additive")
        if want_hi is None:
            assert hi is None and lo is None
        else:
            assert hi == pytest.approx(want_hi, rel=5e-5)
            assert lo == pytest.approx(want_lo, rel=5e-5)
        misaligned = family in ("rate_gyro", "accelerometer")
        assert (sf is not None) == misaligned  # scale factors: RG and LA only (N/A else)
        assert (m11 == 1.0 and m12 is not None) if misaligned else (m11 is None)


def test_sample_sensor_params_are_the_documented_streams_draws(sample_db):
    """ID=2: bias = SDB × N(0,1) from ("sensor", <type>, <replica>, "bias"), scale factor =
    0.01 SDSF × N(0,1) from (..., "scale_factor"), and T_M is eq. (2) of SDTM × the six
    normals of ("sensor", <family>, <replica>, "misalignment"), recomputed from
    finds.streams with the run seed (docs/sensors.md, Random streams)."""
    seed = compose([*SAMPLE]).program.seed
    m_cols = ", ".join(f"misalignment_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3))
    rows = _sql(
        sample_db,
        "sensor_params",
        f"select sensor, family, replica, bias, scale_factor, {m_cols} from TABLE",
    )
    assert len(rows) == 28
    for sensor, family, replica, bias, sf, *tm in rows:
        z = streams.stream(seed, "sensor", sensor, replica, "bias").standard_normal()
        assert bias == pytest.approx(SAMPLE_SDB[sensor] * z, rel=1e-12, abs=1e-15), sensor
        if family in SAMPLE_SDSF:
            z = streams.stream(seed, "sensor", sensor, replica, "scale_factor").standard_normal()
            assert sf == pytest.approx(0.01 * SAMPLE_SDSF[family] * z, rel=1e-12)
            normals = streams.stream(seed, "sensor", family, replica, "misalignment")
            xy, xz, yx, yz, zx, zy = SAMPLE_SDTM[family] * DEG * normals.standard_normal(6)
            want = [1.0, -yz, zy, xz, 1.0, zx, -xy, yx, 1.0]
            np.testing.assert_allclose(tm, want, rtol=1e-12, atol=0.0)
        else:
            assert sf is None and all(v is None for v in tm)


def test_sample_failure_onset_event_and_failures_table(sample_db):
    events = _sql(
        sample_db,
        "events",
        "select t_s, detail, sensor, replica, failure_mode from TABLE where code = 14",
    )
    assert len(events) == 1
    t, detail, sensor, replica, mode = events[0]
    assert 75.0 <= t <= 81.0 + 0.05  # the first tick at or after the jittered onset
    assert (detail, sensor, replica, mode) == (2, "mls_elevation", 2, "bias")
    (row,) = _sql(
        sample_db,
        "failures",
        "select failure_index, sensor, sensor_type, replica, mode, level, level_sigma, unit,"
        " scheduled_onset_s, onset_s, end_s from TABLE",
    )
    index, sensor, sensor_type, replica, mode, level, sigma, unit, tf, onset, end = row
    assert (index, sensor, sensor_type, replica, mode) == (0, "mls_elevation", 8, 2, "bias")
    assert level == pytest.approx(0.30) and sigma == 10.0 and unit == "deg"  # FIBML x SDBML(2)
    assert tf == 75.0 and 75.0 <= onset <= 81.0 and end is None
    assert onset <= t < onset + 0.05 + 1e-9


def test_sample_history_has_the_measurement_errors_of_simulated_replicas(sample_db):
    names = {
        r[0]
        for r in _sql(
            sample_db, "history", "select distinct channel from TABLE where channel like '%_e%'"
        )
    }
    assert "mls_elevation_2_error_deg" in names and "radar_altimeter_1_error_m" in names
    assert not any(n.startswith("mls_elevation_3") for n in names)  # not simulated
    (bias,) = _sql(
        sample_db,
        "history",
        "select avg(value) from TABLE where channel = 'mls_elevation_2_error_deg' and t_s > 90",
    )[0]
    assert bias == pytest.approx(0.30, abs=0.05)  # the failed bias plus correlated noise


@pytest.fixture(scope="module")
def sample_cfg():
    return compose([*SAMPLE])


def test_the_truth_flight_does_not_change_with_the_sensors(sample_cfg):
    off = compose([*SAMPLE, "failures=none", *[f"sensors.{f}.replicas=0" for f in FAMILIES]])
    with_sensors, without = fly(sample_cfg), fly(off)
    np.testing.assert_array_equal(with_sensors.history, without.history)
    truth_events = [c for c in with_sensors.event_code if c != Event.FAILURE_ONSET]
    np.testing.assert_array_equal(truth_events, without.event_code)
    assert without.sensors.history.shape[1] == 0


# The users' guide MPMLS defaults (ft, runway frame), written out for the hand computations
FT = 0.3048
XAZ_FT = (8546.8, 0.0, 0.0)  # azimuth and DME antenna
XEL_FT = (1000.0, 254.78, 4.7)  # elevation antenna
# coverage (RNGmin ft, θaz deg, θel deg): BOUNAZ, BOUNEL, BOUNRN
BOUNAZ, BOUNEL, BOUNRN = (100.0, 60.0, 20.0), (50.0, 70.0, 20.0), (100.0, 60.0, 20.0)


def test_mls_angles_at_fig9_turn_on_by_hand():
    """Fig. 9's MLS turn-on position (x, y, z) = (-3116.3, -9311.7, -806.74) m with the
    default antennas, by hand:

    - from XAZ = (2605.06, 0, 0) m: 5721.36 m before the antenna, 9311.7 m left of it,
      806.74 m above: planar azimuth atan2(-9311.7, 5721.36) = -58.432 deg and DME range
      sqrt(5721.36² + 9311.7² + 806.74²) = 10958.68 m;
    - from XEL = (304.80, 77.657, 1.4326) m: 3421.10 m before, 9389.36 m left, 808.17 m
      above: elevation atan2(808.17, hypot(3421.10, 9389.36)) = 4.6236 deg.

    Fig. 9 prints 1.0959E+04 m and 4.6151 deg there (measured values: MLS errors of
    σ 0.03 deg and biases of a few 0.01 deg and metres); its azimuth 58.184 deg is not our
    planar one (docs/sensors.md)."""
    x, y, z = -3116.3, -9311.7, -806.74
    ax, ay, az0 = (v * FT for v in XAZ_FT)
    ex, ey, ez = (v * FT for v in XEL_FT)
    before, right, up = ax - x, y - ay, az0 - z
    assert (before, right, up) == pytest.approx((5721.36, -9311.7, 806.74), abs=0.01)
    azimuth = math.degrees(math.atan2(right, before))
    rng = math.sqrt(before**2 + right**2 + up**2)
    before_el, right_el, up_el = ex - x, y - ey, ez - z
    assert (before_el, right_el, up_el) == pytest.approx((3421.10, -9389.36, 808.17), abs=0.01)
    elevation = math.degrees(math.atan2(up_el, math.hypot(before_el, right_el)))
    assert azimuth == pytest.approx(-58.432, abs=5e-4)
    assert elevation == pytest.approx(4.6236, abs=5e-5)
    assert rng == pytest.approx(10958.68, abs=0.01)
    # the geometry the engine measures
    g = mls.default_geometry()
    a, _, r = mls.angles(g[mls.AZ_X], g[mls.AZ_Y], g[mls.AZ_Z], x, y, z)
    _, e, _ = mls.angles(g[mls.EL_X], g[mls.EL_Y], g[mls.EL_Z], x, y, z)
    assert a / DEG == pytest.approx(azimuth, rel=1e-13)
    assert e / DEG == pytest.approx(elevation, rel=1e-13)
    assert r == pytest.approx(rng, rel=1e-13)
    # Fig. 9 within the MLS errors (3 x (σ + n.o.b. σ): 0.18 deg, 3 x (3 m + 4 m) = 21 m)
    assert elevation == pytest.approx(4.6151, abs=0.18)
    assert rng == pytest.approx(1.0959e4, abs=21.0)


def _hand_mls(x, y, z, xaz_ft, xel_ft):
    """Planar azimuth, elevation (deg) and range (m) from each antenna, and the coverage of
    the three signals, computed from the definitions with numpy (not finds.environment)."""
    out = {}
    for name, antenna in (("az", xaz_ft), ("el", xel_ft)):
        ax, ay, az = (v * FT for v in antenna)
        before, right, up = ax - x, y - ay, az - z
        horizontal = np.hypot(before, right)
        out[name] = (
            before,
            np.degrees(np.arctan2(right, before)),
            np.degrees(np.arctan2(up, horizontal)),
            np.sqrt(horizontal**2 + up**2),
        )

    def covered(site, bounds):
        """Per tick: (RNGmin, θaz, θel) each satisfied."""
        before, azimuth, elevation, _ = out[site]
        rmin, th_az, th_el = bounds
        return before >= rmin * FT, np.abs(azimuth) <= th_az, elevation <= th_el

    return {
        "mls_azimuth": (out["az"][1], covered("az", BOUNAZ)),
        "mls_elevation": (out["el"][2], covered("el", BOUNEL)),
        "mls_range": (out["az"][3], covered("az", BOUNRN)),
    }


@pytest.mark.parametrize("xaz_ft", [XAZ_FT, (3000.0, 0.0, 0.0)], ids=["default", "xaz_3000ft"])
def test_mls_noise_free_flight_equals_the_geometry_by_hand(sample_cfg, xaz_ft):
    """Noise- and bias-free MLS in the sample flight, every tick (history_every = 1): each
    replica's measurement equals the hand-computed geometry to numerical precision while
    the hand-computed coverage holds, and is NULL otherwise. Each signal switches on once
    on the approach; in the flare, about 27 m before its antenna, the elevation switches OFF
    again for good: the antenna's 254.78 ft lateral offset puts the aircraft beyond BOUNEL's
    70 deg azimuth. With the default azimuth antenna (8546.8 ft) azimuth and range stay on
    to the stop; moved to 3000 ft, the rollout passes its RNGmin (2900 ft) and they switch
    off too."""
    mls_cfg = replace(
        sample_cfg.sensors.mls,
        noise_sd=(0.0,) * 6,
        bias_sd=(0.0,) * 6,
        azimuth_antenna_ft=xaz_ft,
    )
    assert mls_cfg.elevation_antenna_ft == XEL_FT
    assert (mls_cfg.azimuth_coverage, mls_cfg.elevation_coverage) == (BOUNAZ, BOUNEL)
    assert mls_cfg.range_coverage == BOUNRN
    cfg = replace(
        sample_cfg,
        program=replace(sample_cfg.program, history_every=1),
        sensors=replace(sample_cfg.sensors, mls=mls_cfg),
        failures=replace(sample_cfg.failures, schedule=()),
    )
    r = fly(cfg)
    t = r.history_t_s
    x, y, z = (r.channel(f"{a}_true_m") for a in "xyz")
    assert t[1] - t[0] == pytest.approx(cfg.program.dt_s)
    t_touchdown = r.event(Event.TOUCHDOWN)["t_s"]
    hand = _hand_mls(x, y, z, xaz_ft, XEL_FT)
    for name, (true, (range_ok, azimuth_ok, elevation_ok)) in hand.items():
        on = range_ok & azimuth_ok & elevation_ok
        unit = "m" if name == "mls_range" else "deg"
        for replica in (1, 2):
            m = r.channel(f"{name}_{replica}_{unit}")
            np.testing.assert_array_equal(~np.isnan(m), on, err_msg=name)
            np.testing.assert_allclose(m[on], true[on], rtol=1e-12, atol=1e-12)
            np.testing.assert_array_equal(r.channel(f"{name}_{replica}_error_{unit}")[on], 0.0)
        switches = np.flatnonzero(np.diff(on.astype(np.int8))) + 1
        leaves = name == "mls_elevation" or xaz_ft != XAZ_FT
        assert len(switches) == (2 if leaves else 1), (name, t[switches])
        k_on = switches[0]
        assert on[k_on:].all() if not leaves else on[k_on : switches[1]].all()
        assert not on[:k_on].any() and t[k_on] < (40.0 if xaz_ft == XAZ_FT else 60.0), name
        if leaves:
            k = switches[1]  # the first tick out of coverage again, for good
            assert not on[k:].any()
            if name == "mls_elevation":  # in the flare: below 10 m, < 3 s before touchdown
                assert t_touchdown - 3.0 < t[k] < t_touchdown and -10.0 < z[k] < 0.0
                if xaz_ft == XAZ_FT:  # docs/sensors.md (the MLS turn-on replans the path,
                    assert t[k] == pytest.approx(263.4)  # so XAZ changes the flight a little)
            else:
                assert t[k] > t_touchdown  # on the rollout
            # which limit: BOUNEL's azimuth for the elevation, RNGmin for the moved antenna
            cause = azimuth_ok if name == "mls_elevation" else range_ok
            assert cause[k - 1] and not cause[k:].any()
            if name != "mls_elevation":
                assert x[k - 1] <= (xaz_ft[0] - BOUNAZ[0]) * FT < x[k]


def test_coverage_switches_mls_and_radar_altimeter_on(sample_cfg):
    r = fly(sample_cfg)
    t = r.history_t_s
    t_mls = r.event(Event.MLS_TURN_ON)["t_s"]
    t_ra = r.event(Event.RA_TURN_ON)["t_s"]
    el = r.channel("mls_elevation_1_deg")
    assert np.all(np.isnan(el[t < t_mls - 1.0])) and not np.any(
        np.isnan(el[(t > t_mls) & (t < 240)])
    )
    ra = r.channel("radar_altimeter_1_m")
    assert np.all(np.isnan(ra[t < t_ra - 1.0])) and not np.any(np.isnan(ra[t > t_ra + 1.0]))
    # the altimeter reads the main-gear height: a few tenths of a metre at touchdown
    td = r.event(Event.TOUCHDOWN)["t_s"]
    assert abs(ra[np.searchsorted(t, td)]) < 2.0


def test_repair_raises_a_failure_end_event():
    cfg = compose(
        [
            *SAMPLE,
            "failures.schedule=[{sensor: rate_gyro_q, replica: 1, mode: bias, onset_s: 50,"
            " onset_jitter_s: 0, end_s: 60}]",
        ]
    )
    r = fly(cfg)
    onset = r.event(Event.FAILURE_ONSET)
    end = r.event(Event.FAILURE_END)
    assert onset["t_s"] == pytest.approx(50.0) and end["t_s"] == pytest.approx(60.0)
    normal = fly(compose([*SAMPLE, "failures=none"]))
    t = r.history_t_s
    diff = r.channel("rate_gyro_q_1_dps") - normal.channel("rate_gyro_q_1_dps")
    suite_bias = [p for p in r.sensors.params if p["sensor"] == "rate_gyro_q"][0]["bias"]
    level = 100 * 0.278e-4  # FIBRG(2) x SDBRG(2), deg/s, replacing the drawn bias
    sf = 1.0 + [p for p in r.sensors.params if p["sensor"] == "rate_gyro_q"][0]["scale_factor"]
    on = (t >= 50) & (t < 60)
    np.testing.assert_allclose(diff[on], (level - suite_bias) * sf, rtol=1e-6, atol=1e-12)
    np.testing.assert_array_equal(diff[~on], 0.0)  # before the onset and after the repair
    i = [int(c) for c in r.event_code].index(Event.FAILURE_END)
    assert tuple(r.event_ints[i]) == (2, 5, 1)


def test_summary_failure_magnitude_is_the_applied_level_whatever_the_seed():
    """Table I prints ``failures.level`` (the bias eq. 12 applies), not level − drawn
    bias: the El-2 drawn bias changes with the seed, the printed magnitude does not.
    A scale-factor failure's level, a fraction, prints in percent like the S.F. column."""
    from finds.summary import sensor_table

    printed, biases = set(), set()
    for seed in (1, 2, 3):
        cfg = compose(
            [
                *SAMPLE,
                f"program.seed={seed}",
                "failures.schedule=[{sensor: mls_elevation, replica: 2, mode: bias,"
                " onset_s: 75}, {sensor: rate_gyro_q, replica: 1, mode: scale_factor,"
                " onset_s: 50}]",
            ]
        )
        suite = build_suite(cfg)
        result = SimpleNamespace(
            sensors=SimpleNamespace(params=param_rows(suite), failures=failure_rows(suite))
        )
        lines = sensor_table(result)
        (el2,) = [line for line in lines if line.strip().startswith("El / 2")]
        (q1,) = [line for line in lines if line.strip().startswith("Q / 1")]
        printed.add(el2.split()[-2])
        biases.add(suite.ch_f[suite.channel_index("mls_elevation", 2), sk.CF_BIAS])
        # FSFRG(2) x SDSFRG(2) = 100 x 0.01 % = 1 %: the level is the fraction 0.01
        assert suite.failures[1].level == pytest.approx(0.01) and suite.failures[1].unit == "1"
        assert q1.split()[-3:-1] == ["S.F.", "1.0000E+00"]
    assert printed == {"3.0000E-01"} and len(biases) == 3


# --- bad input through the real CLI -----------------------------------------------------------

SCHED = "failures.schedule=[{{{}}}]"


@pytest.mark.parametrize(
    ("overrides", "expected"),
    [
        (
            [SCHED.format("sensor: mls_elevation, replica: 3, mode: bias")],
            ["failures.schedule[0].replica=3", "sensors.mls.replicas=2", "1..2"],
        ),
        (
            [SCHED.format("sensor: gps, mode: bias")],
            ["failures.schedule[0].sensor='gps'", "must be one of", "mls_elevation"],
        ),
        (
            [SCHED.format("sensor: mls_range, mode: wobble")],
            ["failures.schedule[0].mode='wobble'", "increased_noise"],
        ),
        (
            [SCHED.format("sensor: mls_range, mode: hardover")],
            ["mode='hardover'", "not allowed for mls_range (mls)", "increased_noise, bias"],
        ),
        (
            [SCHED.format("sensor: airspeed, mode: scale_factor")],
            ["mode='scale_factor'", "not allowed for airspeed"],
        ),
        (
            [SCHED.format("sensor: airspeed, mode: bias, onset_s: 80, end_s: 82")],
            ["failures.schedule[0].end_s=82.0", "> |onset_s| + the onset jitter = 86"],
        ),
        (
            [SCHED.format("sensor: airspeed, mode: bias, nonsense: 1")],
            ["failures.schedule", "nonsense: unknown key", "onset_jitter_s"],
        ),
        (
            ["sensors.rate_gyro.noise_sd_dps=[0.02,-0.02,0.02,0.02,0.02,0.02]"],
            ["sensors.rate_gyro.noise_sd_dps[1]=-0.02", ">= 0"],
        ),  # fmt: skip
        (
            ["sensors.mls.not_dropped_probability=[1.0,1.2,1.0]"],
            ["sensors.mls.not_dropped_probability[1]=1.2", "[0, 1]"],
        ),  # fmt: skip
        (["sensors.mls.replicas=4"], ["sensors.mls.replicas=4", "0..3"]),
        (["sensors.airspeed.replicas=-1"], ["sensors.airspeed.replicas=-1", "0..3"]),
        (["sensors.mls.noise_sd=[0.03,0.03]"], ["sensors.mls.noise_sd", "2 entries", "6..9"]),
        (["sensors.rate_gyro.misalignment_sd_deg=[0.4]"], ["misalignment_sd_deg", "must have 6"]),
        (["sensors.mls.init=sometimes"], ["sensors.mls.init='sometimes'", "'random'"]),
        (["sensors.accelerometer.sample_time_s=0.1"], ["sample_time_s=0.1", "disabled"]),
        (["sensors.airspeed.limits_kt=[100,400]"], ["sensors.airspeed.limits_kt", "upper > lower"]),
        (["failures.mls.bias_sigmas=[10,-1,10]"], ["failures.mls.bias_sigmas[1]=-1.0", ">= 0"]),
        (
            [SCHED.format("sensor: mls_range, mode: ramp, level: 0")],
            ["failures.schedule[0].level=0.0", "ramp slope must be non-zero"],
        ),
        (
            [SCHED.format("sensor: attitude_theta, mode: ramp")],  # FRAG's default 0.0
            ["failures.schedule[0].level=None", "failures.attitude_gyro.ramp_dps[1]=0.0"],
        ),
    ],
)
def test_bad_sensor_input_one_line_exit_2_nothing_written(tmp_path, capsys, overrides, expected):
    root = tmp_path / "db"
    status = main(["run", *SAMPLE, f"store.root={root}", *overrides])
    err = capsys.readouterr().err
    assert status == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    for fragment in expected:
        assert fragment in lines[0], (fragment, lines[0])
    assert not root.exists()


@pytest.mark.parametrize("seed", [1, 7, 32069])
def test_sample_onset_is_eq9_from_the_documented_jitter_stream(seed):
    """Eq. (9) with IDML = 2: onset = TF + 6 s × U, U the first uniform of the stream
    ("failure", 0, "jitter") of the run seed (docs/sensors.md), whatever the seed; Fig. 8's
    80.571 s is the value U = 5.571/6 would give."""
    cfg = compose([*SAMPLE, f"program.seed={seed}"])
    (row,) = build_suite(cfg).failures
    u = streams.stream(seed, "failure", 0, "jitter").random()
    assert row.onset_s == 75.0 + 6.0 * u
    assert row.scheduled_onset_s == 75.0 and 0.0 <= (FIG8_ONSET_S - 75.0) / 6.0 < 1.0


def test_summary_prints_table_i_with_the_failure_and_footnotes(sample_cfg):
    from finds.summary import sensor_table

    r = fly(sample_cfg)
    lines = sensor_table(r)
    assert lines[0] == "TABLE I : SENSOR MODEL PARAMETERS"
    el2 = [line for line in lines if line.strip().startswith("El / 2")]
    assert len(el2) == 1 and "INC. BIAS" in el2[0]
    # the applied level FIBML x SDBML(2) = 0.30 deg (Fig. 8 prints 2.4000E-01: docs/sensors.md)
    onset = r.sensors.failures[0]["onset_s"]
    assert el2[0].split()[-3:] == ["BIAS", "3.0000E-01", f"{onset:.3f}"]
    ias = [line for line in lines if line.strip().startswith("IAS / ")]
    assert len(ias) == 2 and all(line.split()[4] == "2.0000E+00" for line in ias)  # percent
    assert any("M.L.S. noise is TIME CORRELATED" in line for line in lines)
    assert sum("misaligned by T_M" in line for line in lines) == 4
    assert any("2.0578E+02/5.1444E+01" in line for line in lines)  # SLIMAS, 400/100 kt
