"""The truth flight of the users' guide sample: time line, touchdown, determinism.

Published numbers are the users' guide Fig. 9 time line and Fig. 10 endpoint dispersion
(FINDS 3.0 flew the sample with the navigator in the loop, IEST=1; here guidance reads the
true state, IEST=0, so the comparison is a tolerance, not an identity).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from finds.config import compose
from finds.engine import fly
from finds.events import Event
from finds.units import FT

# the users' guide sample flown on the truth (FILTER=F, IEST=0)
SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=false",
    "program.guidance_source=truth",
]

# Fig. 9 / Fig. 10 times (s)
PUBLISHED_TIMES_S = {
    Event.MLS_TURN_ON: 35.25,
    Event.GS_CAPTURE: 157.4,
    Event.GS_CAPTURE_PLUS_10: 167.35,
    Event.LOC_ON_COURSE: 192.25,
    Event.BEGIN_DECRAB: 245.05,
    Event.RA_TURN_ON: 251.7,
    Event.CAT_II_DH: 251.75,
    Event.BEGIN_FLARE: 257.15,
    Event.TOUCHDOWN: 264.95,
}
PUBLISHED_TOUCHDOWN_X_FT = 1324.8
PUBLISHED_TOUCHDOWN_Y_FT = -0.54
PUBLISHED_TOUCHDOWN_SINK_FPS = 3.04
TIME_TOLERANCE = 0.10

EXPECTED_ORDER = [
    Event.BEGIN_RUN,
    Event.MLS_TURN_ON,
    Event.FAILURE_ONSET,  # Fig. 7's El-2 bias failure, 75 s + jitter (tests/test_sensor_flight.py)
    Event.GS_CAPTURE,
    Event.GS_CAPTURE_PLUS_10,
    Event.LOC_ON_COURSE,
    Event.BEGIN_DECRAB,
    Event.RA_TURN_ON,
    Event.CAT_II_DH,
    Event.BEGIN_FLARE,
    Event.TOUCHDOWN,
    Event.END_RUN,
]

# Touchdown acceptance box (issue 2)
X_MIN_FT, X_MAX_FT = 200.0, 2700.0
Y_MAX_FT = 27.0
SINK_MAX_FPS = 6.0


@pytest.fixture(scope="module")
def sample_cfg():
    return compose([*SAMPLE])


@pytest.fixture(scope="module")
def sample_run(sample_cfg):
    return fly(sample_cfg)


def _touchdown(result) -> tuple[float, float, float]:
    td = result.event(Event.TOUCHDOWN)
    assert td is not None, f"no touchdown (status {result.status})"
    return td["x_m"] / FT, td["y_m"] / FT, td["sink_rate_mps"] / FT


def test_sample_time_line_order(sample_run):
    assert [int(c) for c in sample_run.event_code] == [int(c) for c in EXPECTED_ORDER]
    assert np.all(np.diff(sample_run.event_t_s) >= 0.0)


@pytest.mark.parametrize("code", list(PUBLISHED_TIMES_S), ids=lambda c: Event(c).name)
def test_sample_event_times_within_ten_percent(sample_run, code):
    published = PUBLISHED_TIMES_S[code]
    ours = sample_run.event(code)["t_s"]
    assert abs(ours - published) <= TIME_TOLERANCE * published, (ours, published)


def test_sample_lands_on_the_runway_and_rolls_out(sample_run):
    x, y, sink = _touchdown(sample_run)
    assert X_MIN_FT <= x <= X_MAX_FT
    assert abs(y) <= Y_MAX_FT
    assert 0.0 < sink <= SINK_MAX_FPS
    assert sample_run.status == "landed"
    end = sample_run.event(Event.END_RUN)
    assert abs(end["y_m"]) < 10.0  # rolled out along the centreline


@pytest.mark.parametrize("dt", [0.01, 0.025, 0.1])
def test_touchdown_converges_with_the_time_step(sample_run, dt):
    """The contact is found within the step (gear-free sub-steps), so the dispersion does
    not hinge on dt: within 0.3 ft/s of sink and 10 ft along the runway of dt = 0.05 s."""
    x0, y0, s0 = _touchdown(sample_run)
    x, y, s = _touchdown(fly(compose([*SAMPLE, f"program.dt_s={dt}"])))
    assert abs(s - s0) < 0.3 and abs(x - x0) < 10.0 and abs(y - y0) < 1.0


def test_mls_turn_on_is_the_elevation_antenna_coverage_edge(sample_run):
    """Fig. 9: turn-on at x=-3116 m, y=-9311 m; the limit is BOUNEL's 70° azimuth."""
    ev = sample_run.event(Event.MLS_TURN_ON)
    assert ev["x_m"] == pytest.approx(-3116.0, abs=60.0)
    assert ev["y_m"] == pytest.approx(-9311.0, abs=60.0)
    assert ev["mls_range_m"] == pytest.approx(10959.0, rel=0.01)
    assert ev["mls_elevation_deg"] == pytest.approx(4.6151, abs=0.15)


@pytest.mark.parametrize(
    "overrides",
    [["wind.speed_kt=0"], [], ["wind.shear=true"], ["aircraft.weight_lb=95000"]],
    ids=["calm", "sample_wind", "sample_wind_shear", "heavy"],
)
def test_touchdown_box(overrides):
    cfg = compose([*SAMPLE, "program.stop_time_s=400", *overrides])
    x, y, sink = _touchdown(fly(cfg))
    assert X_MIN_FT <= x <= X_MAX_FT
    assert abs(y) <= Y_MAX_FT
    assert 0.0 < sink <= SINK_MAX_FPS


def test_thunderstorm_gusts_100_seeds(sample_cfg):
    """100 seeds of thunderstorm gusts (IGUST=1, SDSUBW=2 ft/s) with the 30 kt wind.

    Seeds 1001-1100: the flare gains were chosen on seeds 1-60, so these are fresh.
    """
    wind = replace(sample_cfg.wind, gust=True, gust_kind="thunderstorm")
    xs, ys, sinks = [], [], []
    for seed in range(1001, 1101):
        cfg = replace(
            sample_cfg,
            wind=wind,
            program=replace(sample_cfg.program, seed=seed, history=False),
        )
        x, y, sink = _touchdown(fly(cfg))
        xs.append(x)
        ys.append(y)
        sinks.append(sink)
    xs, ys, sinks = map(np.asarray, (xs, ys, sinks))
    assert xs.min() >= X_MIN_FT and xs.max() <= X_MAX_FT, (xs.min(), xs.max())
    assert np.abs(ys).max() <= Y_MAX_FT, np.abs(ys).max()
    assert sinks.max() <= SINK_MAX_FPS, sinks.max()


def test_same_seed_is_bit_identical_and_another_seed_differs(sample_cfg):
    cfg = replace(sample_cfg, wind=replace(sample_cfg.wind, gust=True))
    a = fly(cfg)
    b = fly(cfg)
    np.testing.assert_array_equal(a.history, b.history)
    np.testing.assert_array_equal(a.event_floats, b.event_floats)
    np.testing.assert_array_equal(a.event_t_s, b.event_t_s)
    other = fly(replace(cfg, program=replace(cfg.program, seed=cfg.program.seed + 1)))
    assert not np.array_equal(a.history, other.history)


def test_gusts_off_means_seed_independent(sample_cfg):
    a = fly(sample_cfg)
    b = fly(replace(sample_cfg, program=replace(sample_cfg.program, seed=7)))
    np.testing.assert_array_equal(a.history, b.history)


def test_stop_time_stops_the_run(sample_cfg):
    cfg = replace(sample_cfg, program=replace(sample_cfg.program, stop_time_s=100.0))
    r = fly(cfg)
    assert r.status == "stopped"
    assert r.t_end_s == pytest.approx(100.0)
    assert int(r.event_code[-1]) == Event.END_RUN
    assert Event.TOUCHDOWN not in set(int(c) for c in r.event_code)


# The sample route with its last two waypoints moved 100 m right of the centreline: the
# final leg is parallel to the runway but not on it, so the localizer must be captured.
OFFSET_FINAL_LEG = [
    "route.latitude_deg=[40.29759451,40.23788553,40.20529444,40.25192314]",
    "route.longitude_deg=[-77.14538380,-77.13148869,-77.05743204,-77.02218501]",
]


def test_offset_final_leg_captures_the_localizer_and_lands_on_the_centreline():
    r = fly(compose([*SAMPLE, *OFFSET_FINAL_LEG]))
    codes = [int(c) for c in r.event_code]
    assert Event.LOCALIZER_CAPTURE in codes
    assert codes.index(Event.LOCALIZER_CAPTURE) < codes.index(Event.LOC_ON_COURSE)
    capture = r.event(Event.LOCALIZER_CAPTURE)
    assert capture["y_m"] == pytest.approx(100.0, abs=10.0)
    on_course = r.event(Event.LOC_ON_COURSE)
    assert abs(on_course["y_m"]) < 15.0
    _, y, sink = _touchdown(r)
    assert abs(y) <= Y_MAX_FT and sink <= SINK_MAX_FPS


def test_aligned_final_leg_has_no_separate_localizer_capture(sample_run):
    assert Event.LOCALIZER_CAPTURE not in set(int(c) for c in sample_run.event_code)


@pytest.mark.parametrize("method", ["zero_cross_track", "tangent", "continued_track"])
def test_path_methods_at_mls_transition_land(method):
    """Started 850 m east of the first leg, the aircraft is off the path at MLS turn-on,
    so the KPATH methods build different paths; every one lands."""
    off_path = ["aircraft.longitude_deg=-77.135", "aircraft.yaw_deg=150"]
    r = fly(compose([*SAMPLE, f"route.path_method={method}", *off_path]))
    x, y, sink = _touchdown(r)
    assert X_MIN_FT <= x <= X_MAX_FT and abs(y) <= Y_MAX_FT and sink <= SINK_MAX_FPS


def test_path_methods_differ_when_off_the_path():
    off_path = ["aircraft.longitude_deg=-77.135", "aircraft.yaw_deg=150"]
    runs = {
        m: fly(compose([*SAMPLE, f"route.path_method={m}", *off_path]))
        for m in ("zero_cross_track", "tangent", "continued_track")
    }
    y = {m: r.channel("y_true_m") for m, r in runs.items()}
    n = min(len(v) for v in y.values())
    assert not np.allclose(y["zero_cross_track"][:n], y["continued_track"][:n])
    assert not np.allclose(y["tangent"][:n], y["continued_track"][:n])
