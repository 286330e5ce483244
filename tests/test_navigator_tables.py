"""Users' guide Fig. 8 Tables II-III: the no-fail filter's initial conditions, noise and
initial bias levels, as rows, as the ``navigator_params`` table and in the summary."""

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
    assert rows == initial_conditions(cfg, result) + noise_levels_table(cfg, result)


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
