"""Users' guide Fig. 8 Tables II-V: the no-fail filter's initial conditions, noise and
initial bias levels, the detector and healer parameters, as rows, as the
``navigator_params`` table and in the summary."""

from __future__ import annotations

import math
from dataclasses import replace

import duckdb
import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import make_config

from finds.config import compose
from finds.engine import fly
from finds.navigator import setup as ns
from finds.navigator.tables import (
    COLUMNS,
    INPUTS_OFF,
    NOT_HEALED,
    PRIORJ_UNUSED,
    chi2_threshold,
    detector_rows,
    detector_table,
    healer_table,
    initial_conditions,
    navigator_param_rows,
    noise_levels_table,
)
from finds.sensors.catalog import SENSORS
from finds.store import SCHEMAS, write_run
from finds.store.ids import run_ids
from finds.store.schemas import navigator_params_table
from finds.summary import format_summary
from finds.units import KT

SAMPLE = "+experiment=users_guide_sample"
# Fig. 8 Table III: SDMNAS = 2 % of AIRSPE = 145 kt, printed 1.4919E+00 m/s
IAS_NOISE_MPS = 0.02 * 145.0 * KT
FIG8_IAS_NOISE = 1.4919
# SDNAG = 0.23 deg with SDBAG = 0.1 deg added in quadrature (no attitude bias state);
# Fig. 8 prints 2.5100E-01
ATTITUDE_NOISE_DEG = math.hypot(0.23, 0.1)
FIG8_ATTITUDE_NOISE = 0.2508
SAMPLE_REPLICAS = 2  # Fig. 7: IREPxx = 2 for every family
# Fig. 8 Tables IV-V of the sample (FILTIN of conf/navigator/users_guide_sample.yaml)
MLS_PRIOR = 3.5e-9  # PRIORI(7..9)
MLS_DUAL_PRIOR = 1.225e-14  # PRIORJ
# λ* = 2 ln((1 − P)/P) ≈ 2 (ln(1/3.5) + 9 ln 10) = 38.94 for P = 3.5e-9
MLS_CHI2 = 2.0 * (math.log1p(-3.5e-9) + math.log(1.0 / 3.5) + 9.0 * math.log(10.0))
EL_BTHRSH, EL_FTHRSH = 0.06, 0.15  # deg
HEALER_WINDOW_S = 3.0  # KMXHLR = 3 x WINDOW = 1 s
SDNML_DEG = 0.03  # the sensor model's MLS angle noise
TABLES = ("runs", "sensor_params", "navigator_params")


@pytest.fixture(scope="module")
def sample():
    """The sample deck with the filter on (it turns on with the MLS, ~35 s), cut at 40 s."""
    cfg = compose([SAMPLE, "program.navigator=true", "program.stop_time_s=40"])
    return cfg, fly(cfg)


def _by_variable(rows: list[dict]) -> dict[str, dict]:
    return {r["variable"]: r for r in rows}


def _drawn(result, sensor: str) -> list[float]:
    """The drawn bias of each replica of ``sensor`` (sensor_params, replica order)."""
    rows = sorted(
        (p for p in result.sensors.params if p["sensor"] == sensor), key=lambda p: p["replica"]
    )
    return [p["bias"] for p in rows]


def test_rows_have_the_table_columns(sample):
    cfg, result = sample
    rows = navigator_param_rows(cfg, result)
    assert tuple(SCHEMAS["navigator_params"].names[2:]) == COLUMNS
    assert all(tuple(r) == COLUMNS for r in rows)
    assert [r["row_index"] for r in rows if r["summary_table"] == "II"] == list(range(11 + 6))
    # IV: 2 header rows, 14 sensor types, 3 dual MLS; V: 1 header row, 14 types
    assert [r["row_index"] for r in rows if r["summary_table"] == "IV"] == list(range(19))
    assert [r["row_index"] for r in rows if r["summary_table"] == "V"] == list(range(15))
    assert rows == (
        initial_conditions(cfg, result)
        + noise_levels_table(cfg, result)
        + detector_table(cfg, result)
        + healer_table(cfg, result)
    )


def test_table_ii_states_are_minus_the_drawn_error_and_sdpic(sample):
    cfg, result = sample
    states = [r for r in initial_conditions(cfg, result) if r["section"] == "state"]
    assert [r["label"] for r in states] == [
        "x-rw", "y-rw", "z-rw", "x-dot-rw", "y-dot-rw", "z-dot-rw",
        "phi", "theta", "psi", "x-wind-rw", "y-wind-rw",
    ]  # fmt: skip
    assert [r["unit"] for r in states] == ["m"] * 3 + ["m/s"] * 3 + ["deg"] * 3 + ["m/s"] * 2
    np.testing.assert_allclose([r["initial_sd"] for r in states], cfg.navigator.initial_sd)
    p = ns.navigator_arrays(cfg)[0]
    drawn = p[ns.N_INIT_ERR : ns.N_INIT_ERR + 11] / ns.STATE_TO_SI  # estimate = truth + drawn
    np.testing.assert_allclose([r["initial_error"] for r in states], -drawn, rtol=1e-12)
    # the draw is SDXIC-sized: |error| < 5 SDXIC
    assert np.all(np.abs(drawn) < 5 * np.asarray(cfg.navigator.initial_error_sd))


def test_table_ii_input_biases_are_replica_1s_draws_with_pbf0i(sample):
    cfg, result = sample
    biases = [r for r in initial_conditions(cfg, result) if r["section"] == "bias"]
    names = ["accel_x", "accel_y", "accel_z", "rate_gyro_p", "rate_gyro_q", "rate_gyro_r"]
    assert [r["variable"] for r in biases] == list(cfg.navigator.bias_states) == names
    assert [r["bias_type"] for r in biases] == [1, 2, 3, 4, 5, 6]
    assert [r["label"] for r in biases] == [
        "x-accel",
        "y-accel",
        "z-accel",
        "P-gyro",
        "Q-gyro",
        "R-gyro",
    ]
    np.testing.assert_allclose([r["initial_sd"] for r in biases], cfg.navigator.bias_sd[:6])
    # b̂ starts at 0: the error is the active replica's (1) drawn bias
    assert [r["initial_error"] for r in biases] == [_drawn(result, n)[0] for n in names]
    assert [r["unit"] for r in biases] == ["m/s^2"] * 3 + ["deg/s"] * 3


def test_table_iii_sample_values(sample):
    cfg, result = sample
    rows = _by_variable(noise_levels_table(cfg, result))
    ias = rows["airspeed"]
    assert ias["noise_sd"] == pytest.approx(IAS_NOISE_MPS, rel=1e-12)
    assert round(ias["noise_sd"], 4) == FIG8_IAS_NOISE
    assert ias["noise_sd_relative"] == pytest.approx(0.02) and ias["unit"] == "m/s"
    for name in ("attitude_phi", "attitude_theta", "attitude_psi"):
        assert rows[name]["noise_sd"] == pytest.approx(ATTITUDE_NOISE_DEG, rel=1e-12)
        assert round(rows[name]["noise_sd"], 4) == FIG8_ATTITUDE_NOISE
    assert rows["radar_altimeter"]["noise_sd"] == pytest.approx(0.3048)
    # time-correlated MLS noise: σ = SDNML (not Fig. 8's doubled 6E-02), with its τ
    for name, sd in (("mls_azimuth", 0.03), ("mls_elevation", 0.03), ("mls_range", 3.0)):
        assert rows[name]["noise_sd"] == pytest.approx(sd)
        assert rows[name]["noise_correlation_time_s"] == cfg.sensors.mls.noise_correlation_time_s
    # inputs: per-sample SDNLA = 0.01 g, SDNRG = 0.02 deg/s, the active replica's bias
    for s in SENSORS[:6]:
        row = rows[s.name]
        assert row["section"] == "process_noise" and row["replicas_used"] == 1
        assert row["average_bias"] == _drawn(result, s.name)[0]
    assert rows["accel_x"]["noise_sd"] == pytest.approx(0.0980665)
    assert rows["rate_gyro_q"]["noise_sd"] == pytest.approx(0.02)
    for name in ("wind_x", "wind_y"):
        assert rows[name]["noise_sd"] == 0.0
        assert rows[name]["replicas_used"] is None and rows[name]["average_bias"] is None
    # outputs: both replicas are used, the bias is the mean of their draws
    for s in SENSORS[6:]:
        row = rows[s.name]
        assert row["section"] == "measurement_noise"
        assert row["replicas_used"] == SAMPLE_REPLICAS
        drawn = _drawn(result, s.name)
        assert len(drawn) == SAMPLE_REPLICAS
        assert row["average_bias"] == pytest.approx(sum(drawn) / 2, rel=1e-12, abs=1e-15)


def test_attitude_without_iimuf_is_not_used(sample):
    cfg, result = sample
    off = replace(cfg, navigator=replace(cfg.navigator, use_imu_attitude=False))
    rows = _by_variable(noise_levels_table(off, result))
    for name in ("attitude_phi", "attitude_theta", "attitude_psi"):
        assert rows[name]["replicas_used"] == 0 and rows[name]["average_bias"] is None
    assert rows["radar_altimeter"]["replicas_used"] == SAMPLE_REPLICAS


def test_output_and_input_error_states(sample):
    """An output bias state sees the averaged bias; misalignment and scale-factor states
    start at replica 1's T_M element and scale factor."""
    cfg, result = sample
    states = ("mls_range", "attitude_theta", "rate_gyro_misalignment", "accelerometer_scale_factor")
    cfg = replace(cfg, navigator=replace(cfg.navigator, bias_states=states))
    table = initial_conditions(cfg, result)
    rows = _by_variable(table)
    assert rows["mls_range"]["initial_error"] == pytest.approx(np.mean(_drawn(result, "mls_range")))
    assert rows["mls_range"]["initial_sd"] == pytest.approx(cfg.navigator.bias_sd[8])
    assert rows["attitude_theta"]["initial_sd"] == pytest.approx(cfg.navigator.bias_sd[11])
    # attitude theta is a bias state now: its noise is SDNAG alone
    theta = _by_variable(noise_levels_table(cfg, result))["attitude_theta"]
    assert theta["noise_sd"] == pytest.approx(0.23)
    params = {(p["sensor"], p["replica"]): p for p in result.sensors.params}
    # m_pq: u_p,measured = u_p + m_pq u_q, T_M element (1, 2)
    m_pq = rows["rate_gyro_misalignment_pq"]
    assert m_pq["bias_type"] == 15 and m_pq["unit"] == "1" and m_pq["sensor"] == "rate_gyro_p"
    assert m_pq["initial_error"] == params[("rate_gyro_p", 1)]["misalignment_12"]
    m_rq = rows["rate_gyro_misalignment_rq"]
    assert m_rq["initial_error"] == params[("rate_gyro_r", 1)]["misalignment_32"]
    sf_z = rows["accelerometer_scale_factor_z"]
    assert sf_z["bias_type"] == 32 and sf_z["label"] == "z-accel s.f."
    assert sf_z["initial_error"] == params[("accel_z", 1)]["scale_factor"]
    assert sum(r["section"] == "bias" for r in table) == 2 + 6 + 3


def test_no_navigator_no_rows(sample):
    cfg, result = sample
    without = replace(result, navigator=None)
    assert navigator_param_rows(cfg, without) == []
    table = navigator_params_table(cfg, without, run_ids(cfg))
    assert table.num_rows == 0
    assert table.schema.equals(SCHEMAS["navigator_params"], check_metadata=True)


def test_store_round_trip(sample, tmp_path):
    cfg, result = sample
    cfg = replace(cfg, store=replace(cfg.store, root=str(tmp_path / "db"), tables=TABLES))
    paths = write_run(cfg, result)
    assert set(paths) == set(TABLES)
    path = paths["navigator_params"]
    assert path.parent.name == f"sweep_id={cfg.store.sweep_id}"
    table = pq.read_table(path)
    assert table.schema.equals(SCHEMAS["navigator_params"], check_metadata=True)
    ids = run_ids(cfg)
    expected = [
        {"run_id": ids.run_id, "sweep_id": ids.sweep_id, **r}
        for r in navigator_param_rows(cfg, result)
    ]
    assert table.to_pylist() == expected
    ias = duckdb.sql(
        f"select noise_sd, replicas_used from read_parquet('{path}') "
        "where summary_table = 'III' and variable = 'airspeed'"
    ).fetchall()
    assert ias == [(pytest.approx(IAS_NOISE_MPS), SAMPLE_REPLICAS)]
    el = duckdb.sql(
        f"select prior, window_s, chi2_threshold from read_parquet('{path}') "
        "where summary_table = 'IV' and section = 'single_failure' and sensor = 'mls_elevation'"
    ).fetchall()
    assert el == [(MLS_PRIOR, 1.0, pytest.approx(MLS_CHI2))]
    heal = duckdb.sql(
        f"select bias_threshold, failure_threshold, heal_threshold from read_parquet('{path}') "
        "where summary_table = 'V' and sensor = 'mls_elevation'"
    ).fetchall()
    assert heal == [(EL_BTHRSH, EL_FTHRSH, pytest.approx(0.105))]


def test_store_writes_an_empty_table_without_the_navigator(db_root, fake_result):
    cfg = make_config(db_root)
    cfg = replace(cfg, store=replace(cfg.store, tables=("runs", "navigator_params")))
    paths = write_run(cfg, fake_result)
    table = pq.read_table(paths["navigator_params"])
    assert table.num_rows == 0
    assert table.schema.equals(SCHEMAS["navigator_params"], check_metadata=True)


def test_summary_prints_tables_ii_and_iii(sample):
    cfg, result = sample
    text = format_summary(cfg, result, "run-x", {})
    lines = text.splitlines()
    i2 = lines.index("no-fail filter initial conditions (Fig. 8 Table II)")
    i3 = lines.index("no-fail filter noise and initial bias levels (Fig. 8 Table III)")
    assert lines.index("TABLE I : SENSOR MODEL PARAMETERS") < i2 < i3 < lines.index("time line")
    table_ii = lines[i2 + 1 : i3 - 1]
    assert table_ii[1] == "  States:" and table_ii[13] == "  Ave. Biases:"
    sd = cfg.navigator.initial_sd[0]
    assert table_ii[2].split() == [
        "x-rw",
        f"{initial_conditions(cfg, result)[0]['initial_error']:.4E}",
        f"{sd:.4E}",
        "m",
    ]
    ias = next(line for line in lines[i3:] if line.strip().startswith("IAS "))
    assert ias.split()[1:4] == ["1.4919E+00", f"{np.mean(_drawn(result, 'airspeed')):.4E}", "2"]
    assert "x predicted airspeed" in ias
    phi = next(line for line in lines[i3:] if line.strip().startswith("IMU phi"))
    assert phi.split()[2] == "2.5080E-01"
    wind = next(line for line in lines[i3:] if line.strip().startswith("x-wind-rw"))
    assert wind.split()[1:4] == ["0.0000E+00", "N/A", "N/A"]


def test_summary_without_navigator_has_no_tables_ii_iii(sample):
    cfg, result = sample
    text = format_summary(cfg, replace(result, navigator=None), "run-x", {})
    assert "Fig. 8 Table II" not in text and "Fig. 8 Table III" not in text


def test_table_iv_sample_values(sample):
    cfg, result = sample
    rows = detector_table(cfg, result)
    header = {r["variable"]: r for r in rows if r["section"] == "header"}
    assert header["decision_window"]["window_s"] == 1.0 and header["decision_window"]["unit"] == "s"
    mls_noise = header["mls_noise"]  # IWHMLS = 0: time-correlated
    assert mls_noise["note"] == "COLORED"
    assert mls_noise["noise_correlation_time_s"] == cfg.sensors.mls.noise_correlation_time_s
    single = [r for r in rows if r["section"] == "single_failure"]
    assert [r["sensor"] for r in single] == [s.name for s in SENSORS]
    assert [r["label"] for r in single] == [
        "x-accel", "y-accel", "z-accel", "P-gyro", "Q-gyro", "R-gyro",
        "MLS azim", "MLS el", "MLS rng", "IAS", "IMU phi", "IMU theta", "IMU psi", "Radar alt",
    ]  # fmt: skip
    assert [r["unit"] for r in single] == [
        "m/s^2", "m/s^2", "m/s^2", "deg/s", "deg/s", "deg/s",
        "deg", "deg", "m", "m/s", "deg", "deg", "deg", "m",
    ]  # fmt: skip
    assert [r["prior"] for r in single] == list(cfg.navigator.failure_prior)
    # KMXEWH x WINDOW: 3 s for the inputs, 1 s for the outputs
    assert [r["window_s"] for r in single] == [3.0] * 6 + [1.0] * 8
    el = _by_variable(single)["mls_elevation"]
    assert el["prior"] == MLS_PRIOR
    assert el["chi2_threshold"] == pytest.approx(MLS_CHI2, rel=1e-12)
    assert round(el["chi2_threshold"], 2) == 38.94
    assert [r["chi2_threshold"] for r in single] == pytest.approx(
        [2.0 * math.log((1.0 - p) / p) for p in cfg.navigator.failure_prior], rel=1e-12
    )
    # the implementation's threshold (finds.navigator.setup.detector_arrays)
    det = ns.detector_arrays(cfg)[0]
    np.testing.assert_allclose([r["chi2_threshold"] for r in single], det[:, 1], rtol=1e-12)
    # estimation information: σ of ν̂ from one window of N = 1 s / dt ticks of the parity
    # of n = 2 replicas, with Gauss-Markov MLS noise (a = exp(−dt/τ)) whitened
    dt = cfg.program.dt_s
    n_ticks = round(1.0 / dt)
    a = math.exp(-dt / cfg.sensors.mls.noise_correlation_time_s)
    var_p = SDNML_DEG**2 * 2.0  # σ² n/(n − 1)
    sd = math.sqrt((1.0 - a * a) * var_p / (1.0 + (n_ticks - 1) * (1.0 - a) ** 2))
    assert el["estimate_sd"] == pytest.approx(sd, rel=1e-12)
    assert el["noise_sd"] == pytest.approx(SDNML_DEG) and el["replicas_used"] == SAMPLE_REPLICAS
    # white noise elsewhere: σ √(n/(n−1)) / √N, e.g. SDNAG = 0.23 deg
    phi = _by_variable(single)["attitude_phi"]
    assert phi["estimate_sd"] == pytest.approx(0.23 * math.sqrt(2.0 / n_ticks), rel=1e-12)
    assert phi["noise_correlation_time_s"] is None
    # the multiplicative IAS noise shown at AIRSPE, as in Table III
    ias = _by_variable(single)["airspeed"]
    assert ias["noise_sd"] == pytest.approx(IAS_NOISE_MPS, rel=1e-12)
    assert ias["noise_sd_relative"] == pytest.approx(0.02)
    assert ias["estimate_sd"] == pytest.approx(IAS_NOISE_MPS * math.sqrt(2.0 / n_ticks))
    # the sample's input detectors are off; inputs have no closed-form information
    for r in single[:6]:
        assert r["note"] == INPUTS_OFF and r["estimate_sd"] is None
    assert all(r["note"] is None for r in single[6:])
    dual = [r for r in rows if r["section"] == "dual_failure"]
    assert [r["sensor"] for r in dual] == ["mls_azimuth", "mls_elevation", "mls_range"]
    assert [r["prior"] for r in dual] == [MLS_DUAL_PRIOR] * 3
    assert all(r["note"] == PRIORJ_UNUSED and r["chi2_threshold"] is None for r in dual)


def test_table_iv_white_mls_and_input_detectors(sample):
    cfg, _ = sample
    sensors = replace(cfg.sensors, mls=replace(cfg.sensors.mls, white_noise=True))
    cfg = replace(cfg, sensors=sensors, navigator=replace(cfg.navigator, detect_inputs=True))
    table_iv, table_v = detector_rows(cfg)
    header = {r["variable"]: r for r in table_iv if r["section"] == "header"}
    assert header["mls_noise"]["note"] == "WHITE"
    assert header["mls_noise"]["noise_correlation_time_s"] is None
    el = _by_variable([r for r in table_iv if r["section"] == "single_failure"])["mls_elevation"]
    n_ticks = round(1.0 / cfg.program.dt_s)
    assert el["estimate_sd"] == pytest.approx(SDNML_DEG * math.sqrt(2.0 / n_ticks), rel=1e-12)
    assert el["noise_correlation_time_s"] is None
    assert all(r["note"] is None for r in table_iv[2:8])  # the inputs' detectors run
    assert [r["note"] for r in table_v[1:7]] == [NOT_HEALED] * 6
    # one MLS replica: no parity, the filter's innovations
    one = replace(cfg, sensors=replace(sensors, mls=replace(sensors.mls, replicas=1)))
    el = _by_variable(detector_rows(one)[0][2:16])["mls_elevation"]
    assert el["estimate_sd"] is None and el["replicas_used"] == 1


def test_table_v_sample_values(sample):
    cfg, result = sample
    rows = healer_table(cfg, result)
    header = rows[0]
    assert header["section"] == "header" and header["variable"] == "healer_window"
    assert header["window_s"] == HEALER_WINDOW_S
    healer = rows[1:]
    assert [r["sensor"] for r in healer] == [s.name for s in SENSORS]
    assert all(r["section"] == "healer" and r["window_s"] == HEALER_WINDOW_S for r in healer)
    assert [r["bias_threshold"] for r in healer] == list(cfg.navigator.bias_threshold)
    assert [r["failure_threshold"] for r in healer] == list(cfg.navigator.failure_threshold)
    el = _by_variable(healer)["mls_elevation"]
    assert (el["bias_threshold"], el["failure_threshold"]) == (EL_BTHRSH, EL_FTHRSH)
    assert el["heal_threshold"] == pytest.approx(0.105) and el["unit"] == "deg"
    # the implementation's readmission test: |level| < (BTHRSH + FTHRSH)/2, in SI
    det = ns.detector_arrays(cfg)[0]
    np.testing.assert_allclose(
        [r["heal_threshold"] * ns.TYPE_TO_SI[m] for m, r in enumerate(healer)],
        0.5 * (det[:, 2] + det[:, 3]),
        rtol=1e-12,
    )
    assert [r["note"] for r in healer[:6]] == [f"{INPUTS_OFF}; {NOT_HEALED}"] * 6
    assert all(r["note"] is None for r in healer[6:])


def test_no_detectors_no_tables_iv_v(sample):
    cfg, result = sample
    off = replace(cfg, navigator=replace(cfg.navigator, detectors=False))
    tables = {r["summary_table"] for r in navigator_param_rows(off, result)}
    assert tables == {"II", "III"}
    text = format_summary(off, result, "run-x", {})
    assert "Fig. 8 Table III" in text
    assert "Fig. 8 Table IV" not in text and "Fig. 8 Table V" not in text


def test_chi2_threshold():
    assert chi2_threshold(MLS_PRIOR) == pytest.approx(MLS_CHI2, rel=1e-12)
    assert chi2_threshold(0.5) == 0.0


def test_summary_prints_tables_iv_and_v(sample):
    cfg, result = sample
    lines = format_summary(cfg, result, "run-x", {}).splitlines()
    i3 = lines.index("no-fail filter noise and initial bias levels (Fig. 8 Table III)")
    i4 = lines.index("detectors (Fig. 8 Table IV)")
    i5 = lines.index("sensor healer (Fig. 8 Table V)")
    assert i3 < i4 < i5 < lines.index("time line")
    assert lines[i4 + 1] == "  Detectors assume M.L.S. noise is COLORED (tau = 0.5 s)"
    assert lines[i4 + 2] == "  Detector Window Length = 1.00000 Seconds"
    table_iv = lines[i4 + 1 : i5 - 1]
    assert "  Singular Failures:" in table_iv and "  Simultaneous Multiple Failures:" in table_iv
    el = next(line for line in table_iv if line.strip().startswith("MLS el "))
    single = [r for r in detector_table(cfg, result) if r["section"] == "single_failure"]
    sd = _by_variable(single)["mls_elevation"]["estimate_sd"]
    assert el.split()[2:7] == ["3.5000E-09", "1.00000", f"{sd:.4E}", "3.8941E+01", "deg"]
    x = next(line for line in table_iv if line.strip().startswith("x-accel"))
    assert x.split()[1:5] == ["4.6000E-09", "3.00000", "N/A", "3.8394E+01"]
    assert x.endswith(INPUTS_OFF)
    dual = table_iv[table_iv.index("  Simultaneous Multiple Failures:") + 1 :]
    assert [line.split()[2] for line in dual] == ["1.2250E-14"] * 3
    table_v = lines[i5 + 1 : lines.index("time line") - 1]
    assert table_v[0] == "  Healer Window Length = 3.00000 Seconds"
    el = next(line for line in table_v if line.strip().startswith("MLS el "))
    assert el.split()[2:6] == ["6.0000E-02", "1.5000E-01", "1.0500E-01", "deg"]
    assert len(table_v) == 2 + 14
