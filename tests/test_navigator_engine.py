"""The no-fail filter in the engine (FILTER=T): turn-on with the MLS, its history, the
divergence monitor and mission abort."""

from __future__ import annotations

import numpy as np
import pytest

from finds.channels import NAV
from finds.config import compose
from finds.engine import fly
from finds.events import Event

SAMPLE = "+experiment=users_guide_sample"
INPUT_BIASES = "navigator.bias_states=[accel_x,accel_y,accel_z,rate_gyro_p,rate_gyro_q,rate_gyro_r]"


@pytest.fixture(scope="module")
def nav_run():
    return fly(compose([SAMPLE, "program.navigator=true", INPUT_BIASES]))


def test_filter_turns_on_with_the_mls(nav_run):
    codes = [int(c) for c in nav_run.event_code]
    i_mls = codes.index(Event.MLS_TURN_ON)
    i_nav = codes.index(Event.FILTER_DETECTOR_TURN_ON)
    assert i_nav == i_mls + 1
    assert nav_run.event_t_s[i_nav] == nav_run.event_t_s[i_mls]
    # I.D. 1-3: ICNTRL = 0 (detectors on), IIMUF (Fig. 7: 1, attitude used), IRSDF = 0
    assert list(nav_run.event_ints[i_nav]) == [0, 1, 0]


def test_history_before_turn_on_is_empty_and_after_is_filled(nav_run):
    t = nav_run.history_t_s
    t_on = nav_run.event(Event.FILTER_DETECTOR_TURN_ON)["t_s"]
    x_err = nav_run.channel("x_error_m")
    assert np.all(np.isnan(x_err[t < t_on - 1e-9]))
    after = x_err[(t > t_on + 1.0) & (t < 250.0)]
    assert np.all(np.isfinite(after))
    # an MLS-aided filter on the approach: position error of metres, not hundreds
    assert np.sqrt(np.mean(after**2)) < 30.0
    sd = nav_run.channel("x_sd_m")[(t > t_on + 1.0) & (t < 250.0)]
    assert np.all(sd > 0.0)


def test_truth_flight_unchanged_by_the_filter():
    """Guidance reads the truth (IEST=0): running the filter must not move the aircraft."""
    a = fly(compose([SAMPLE, "program.navigator=false", "program.guidance_source=truth"]))
    b = fly(compose([SAMPLE, "program.navigator=true", "program.guidance_source=truth"]))
    np.testing.assert_array_equal(a.history, b.history)


def test_latitude_longitude_estimates_follow_the_position(nav_run):
    lat = nav_run.channel("latitude_est_deg")
    m = np.isfinite(lat)
    assert m.sum() > 100
    assert np.all((lat[m] > 40.1) & (lat[m] < 40.4))
    assert NAV["longitude_est_deg"] == NAV["latitude_est_deg"] + 1


def test_broken_filter_trips_the_divergence_monitor_and_aborts():
    """Zero process noise, a large initial error and an overconfident prior: the filter
    cannot follow; the run ends with events 20 and 21 and status 'aborted', no exception."""
    r = fly(
        compose(
            [
                SAMPLE,
                "program.navigator=true",
                "navigator.input_noise_sd_mps2=[0,0,0]",
                "navigator.input_noise_sd_dps=[0,0,0]",
                "navigator.initial_error_sd=[300,300,100,20,20,10,5,5,10,5,5]",
                "navigator.initial_sd=[1,1,1,0.1,0.1,0.1,0.01,0.01,0.01,0.1,0.1]",
            ]
        )
    )
    codes = [int(c) for c in r.event_code]
    assert Event.FILTER_DIVERGENT in codes
    i = codes.index(Event.FILTER_DIVERGENT)
    assert codes[i + 1] == Event.MISSION_ABORT
    assert codes[-1] == Event.END_RUN
    assert r.status == "aborted"
    assert 1 <= int(r.event_ints[i, 0]) <= 4


IEST1 = [
    SAMPLE,
    "program.navigator=true",
    "program.guidance_source=estimate",
    INPUT_BIASES,
    "navigator.use_imu_attitude=true",
    "program.stop_time_s=400",
]


@pytest.mark.parametrize("overrides", [["wind.speed_kt=0"], []], ids=["calm", "sample_wind"])
def test_guidance_from_the_estimates_lands_in_the_box(overrides):
    r = fly(compose([*IEST1, *overrides]))
    td = r.event(Event.TOUCHDOWN)
    assert td is not None and r.status == "landed"
    assert 200.0 <= td["x_m"] / 0.3048 <= 2700.0
    assert abs(td["y_m"] / 0.3048) <= 27.0
    assert 0.0 < td["sink_rate_mps"] / 0.3048 <= 6.0


def test_guidance_from_the_estimates_differs_from_truth_guidance():
    truth = fly(compose([SAMPLE, "program.navigator=true", "program.guidance_source=truth"]))
    est = fly(compose(IEST1[:-1]))
    assert not np.array_equal(truth.channel("y_true_m"), est.channel("y_true_m"))
