"""Failure detection, isolation and healing of replicated output sensors
(finds.navigator.detect): the GLR scan against a brute-force computation, the users' guide
sample's elevation failure, nominal flights without false alarms, triple-set isolation,
healing of a repaired failure, and ICNTRL=1."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from finds.channels import NAV
from finds.config import compose
from finds.engine import fly
from finds.events import DESC, Event
from finds.navigator import detect

SAMPLE = [
    "+experiment=users_guide_sample",
    "program.navigator=true",
    "program.guidance_source=estimate",
    "program.history=false",
]


def _detections(r):
    return [
        (float(t), int(i[1]), int(i[2]), float(f[DESC["failure_level"]]))
        for t, c, i, f in zip(r.event_t_s, r.event_code, r.event_ints, r.event_floats, strict=True)
        if c in (Event.SINGULAR_DETECTION, Event.MULTIPLE_DETECTION)
    ]


def _codes(r, code):
    return [float(t) for t, c in zip(r.event_t_s, r.event_code, strict=True) if c == code]


@pytest.mark.parametrize("a", [0.0, 0.9])
def test_glr_scan_matches_brute_force(a):
    """max over θ of (Σ g w)²/(q Σ g²), g = 1 at θ and 1 − a after, by direct summation."""
    rng = np.random.default_rng(7)
    L, q, n_window = 30, 0.4, 20
    ring = np.zeros(L)
    count, head = np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64)
    samples = rng.normal(0.0, np.sqrt(q), 25)
    samples[-6:] += 3.0  # a step six samples ago
    r2 = ring.reshape(1, L)
    for w in samples:
        detect._ring_push(r2, count, head, 0, w)
    lam, nu, sd, age = detect._glr_scan(r2[0], int(count[0]), int(head[0]), n_window, a, q)
    recent = samples[::-1][:n_window]  # newest first
    best = (0.0, 0.0, 0)
    for th in range(n_window):
        g = np.r_[1.0, np.full(th, 1.0 - a)]  # oldest (θ) … newest
        w = recent[: th + 1][::-1]
        num, den = g @ w, g @ g
        if num**2 / (q * den) > best[0]:
            best = (num**2 / (q * den), num / den, th)
    assert lam == pytest.approx(best[0], rel=1e-12)
    assert nu == pytest.approx(best[1], rel=1e-12)
    assert age == best[2]
    assert sd == pytest.approx(np.sqrt(q / (1.0 + (1.0 - a) ** 2 * age)), rel=1e-12)


@pytest.fixture(scope="module")
def sample():
    return fly(compose(SAMPLE))


def test_sample_elevation_2_is_detected_and_isolated_within_one_second(sample):
    onset = _codes(sample, Event.FAILURE_ONSET)
    assert len(onset) == 1
    dets = _detections(sample)
    # exactly one detection: MLS elevation (type 8), replica 2, ≤ 1.0 s after the onset
    assert len(dets) == 1, dets
    t, sensor_type, replica, level = dets[0]
    assert (sensor_type, replica) == (8, 2)
    assert 0.0 <= t - onset[0] <= 1.0
    # the estimated failure level (deg) against the injected 10σ = 0.30 deg
    assert level == pytest.approx(0.30, abs=0.1)
    # the replica leaves the filter (event 18 at the detection); the aircraft lands
    assert _codes(sample, Event.FILTER_COLLAPSED) == [t]
    assert sample.status == "landed"
    i = [int(c) for c in sample.event_code].index(Event.FILTER_DETECTOR_TURN_ON)
    assert int(sample.event_ints[i, 0]) == 0  # ICNTRL = 0: detectors on


def test_no_false_alarm_in_nominal_flights():
    """20 nominal flights (README: 0 in 200, and 0 in 200 with thunderstorm gusts)."""
    base = compose([*SAMPLE, "failures=none"])
    for seed in range(1, 21):
        r = fly(replace(base, program=replace(base.program, seed=seed)))
        assert _detections(r) == [], seed
        assert r.status == "landed"


def test_triple_set_isolates_by_parity():
    r = fly(
        compose(
            [
                *SAMPLE,
                "failures=none",
                "sensors.airspeed.replicas=3",
                "+failures.schedule=[{sensor: airspeed, replica: 3, mode: bias, onset_s: 120,"
                " onset_jitter_s: 0}]",
            ]
        )
    )
    dets = _detections(r)
    assert [(d[1], d[2]) for d in dets] == [(10, 3)], dets
    assert 0.0 <= dets[0][0] - 120.0 <= 1.0


def _repaired(end_s):
    sched = "{sensor: mls_azimuth, replica: 1, mode: bias, onset_s: 100, onset_jitter_s: 0"
    sched += f", end_s: {end_s}}}" if end_s is not None else "}"
    return compose([*SAMPLE, "failures=none", f"+failures.schedule=[{sched}]"])


def test_a_repaired_failure_heals_and_a_permanent_one_does_not():
    healed = fly(_repaired(120.0))
    dets = _detections(healed)
    assert [(d[1], d[2]) for d in dets] == [(7, 1)]
    heal = _codes(healed, Event.SENSOR_HEALED)
    assert len(heal) == 1
    # within two healing windows (KMXHLR × WINDOW = 3 s) of the repair
    assert 120.0 <= heal[0] <= 126.0 + 1e-9
    assert _codes(healed, Event.FILTER_EXPANDED) == heal
    permanent = fly(_repaired(None))
    assert _codes(permanent, Event.SENSOR_HEALED) == []


def test_icntrl_1_runs_the_filter_without_detectors(sample):
    r = fly(compose([*SAMPLE, "navigator.detectors=false"]))
    assert _detections(r) == []
    i = [int(c) for c in r.event_code].index(Event.FILTER_DETECTOR_TURN_ON)
    assert int(r.event_ints[i, 0]) == 1


def test_simultaneous_mls_failure_is_declared_for_the_type():
    """Both elevation replicas fail together: the parity cannot see it, the PRIORJ
    hypothesis on the filter's innovations declares the type (event 16, replica 0)."""
    both = (
        "+failures.schedule=["
        "{sensor: mls_elevation, replica: 1, mode: bias, onset_s: 120, onset_jitter_s: 0},"
        "{sensor: mls_elevation, replica: 2, mode: bias, onset_s: 120, onset_jitter_s: 0}]"
    )
    r = fly(compose([*SAMPLE, "failures=none", "navigator.simultaneous_mls=true", both]))
    dets = [
        (float(t), int(c), int(i[1]), int(i[2]))
        for t, c, i in zip(r.event_t_s, r.event_code, r.event_ints, strict=True)
        if c in (Event.SINGULAR_DETECTION, Event.MULTIPLE_DETECTION)
    ]
    assert len(dets) == 1, dets
    t, code, sensor_type, replica = dets[0]
    assert (code, sensor_type, replica) == (Event.MULTIPLE_DETECTION, 8, 0)
    assert 0.0 <= t - 120.0 <= 1.0
    # without the hypotheses the common failure goes unseen
    off = fly(compose([*SAMPLE, "failures=none", both]))
    assert _detections(off) == []


def test_max_redundancy_2_ignores_the_third_replica():
    """navigator.max_redundancy=2 (FINDS 3.0): a failure of replica 3 is simulated but
    neither averaged nor watched; with 3 it is detected."""
    fail3 = (
        "+failures.schedule=[{sensor: airspeed, replica: 3, mode: bias, onset_s: 120,"
        " onset_jitter_s: 0}]"
    )
    base = [*SAMPLE, "failures=none", "sensors.airspeed.replicas=3", fail3]
    two = fly(compose([*base, "navigator.max_redundancy=2"]))
    assert _detections(two) == []
    assert two.status == "landed"
    three = fly(compose(base))
    assert [(d[1], d[2]) for d in _detections(three)] == [(10, 3)]


@pytest.mark.parametrize("seed", [3, 11])
def test_dual_elevation_ramp_is_isolated_by_its_effect_and_removed(seed):
    """A ramp reaching 10σ of the normal bias (0.03°) in 10 s on El-1 of a dual set, with
    the matched filter (input detectors on). The parity cannot say which replica drifts;
    the parity-driven signature test does, El-1 and nothing else is declared (no input
    while the isolation waits), the estimate is corrected by the ramp's half of the average,
    and the aircraft lands. Fixed seeds; tolerance: the correction removes more than 5 m of
    the height error the ramp caused (measured: seed 3, 7.3 -> 0.3 m at 109.4 s; seed 11,
    18.2 -> 10.8 m at 111.0 s: the filter had taken the rest in before the parity was
    suspect and the signature started; with the isolation evidence of the 1-s estimation
    window only, seed 11 was isolated at 121.2 s, 38.5 -> 9.3 m)."""
    ramp = (
        "+failures.schedule=[{sensor: mls_elevation, replica: 1, mode: ramp, level: 0.03,"
        " onset_s: 100, onset_jitter_s: 0}]"
    )
    r = fly(
        compose(
            [*SAMPLE, "navigator=matched", "failures=none", ramp, f"program.seed={seed}",
             "program.history_every=1"]
        )
    )  # fmt: skip
    dets = _detections(r)
    assert [(d[1], d[2]) for d in dets] == [(8, 1)], dets
    assert r.status == "landed"
    t_iso = dets[0][0]
    t = r.history_t_s
    ez = r.navigator.history[:, NAV["z_error_m"]]
    before = abs(ez[np.argmin(abs(t - (t_iso - 0.05)))])
    after = abs(ez[np.argmin(abs(t - t_iso))])
    assert before > 5.0  # the ramp reached the estimate while the isolation waited
    assert after < before - 5.0, (before, after)


@pytest.mark.parametrize("end_s", [120.0, None])
def test_a_repaired_input_heals_as_a_standby_and_a_permanent_one_does_not(end_s):
    """A 10σ bias on accelerometer x replica 1 (dual set, matched filter with the input
    detectors) at 100 s: isolated at once, the standby takes over; repaired at 120 s it
    is readmitted within two healing windows (KMXHLR × WINDOW = 3 s), as a standby (the
    active replica stays 2); a permanent one never is."""
    end = f", end_s: {end_s}" if end_s is not None else ""
    sched = (
        "+failures.schedule=[{sensor: accel_x, replica: 1, mode: bias, level: 10,"
        f" onset_s: 100, onset_jitter_s: 0{end}}}]"
    )
    r = fly(compose([*SAMPLE, "navigator=matched", "failures=none", sched]))
    dets = _detections(r)
    assert [(d[1], d[2]) for d in dets] == [(1, 1)], dets
    assert 0.0 <= dets[0][0] - 100.0 <= 0.2
    heal = [
        (float(t), int(i[1]), int(i[2]))
        for t, c, i in zip(r.event_t_s, r.event_code, r.event_ints, strict=True)
        if c == Event.SENSOR_HEALED
    ]
    if end_s is None:
        assert heal == []
    else:
        assert [(h[1], h[2]) for h in heal] == [(1, 1)]
        assert 120.0 <= heal[0][0] <= 126.0 + 1e-9
    assert r.status == "landed"


def test_single_elevation_step_is_declared_on_its_onset_tick():
    """One elevation replica (no parity), matched filter with the input detectors: a 10σ
    bias (0.30°) at 100.02 s, between two window boundaries. The output hypothesis with its
    onset at the current tick explains it; an accelerometer bias from the last boundary
    does not. Fixed seed; tolerance: declared within 0.1 s, level within 0.1° of 0.30°."""
    sched = (
        "+failures.schedule=[{sensor: mls_elevation, replica: 1, mode: bias, level: 10,"
        " onset_s: 100.02, onset_jitter_s: 0}]"
    )
    r = fly(
        compose([*SAMPLE, "navigator=matched", "failures=none", "sensors.mls.replicas=1", sched])
    )
    dets = _detections(r)
    assert dets, "not detected"
    t, sensor_type, replica, level = dets[0]
    assert (sensor_type, replica) == (8, 1), dets
    assert 0.0 <= t - 100.0 <= 0.1
    assert level == pytest.approx(0.30, abs=0.1)
    assert [(d[1], d[2]) for d in dets] == [(8, 1)], dets


def _heals(r):
    return [
        (float(t), int(i[1]), int(i[2]))
        for t, c, i in zip(r.event_t_s, r.event_code, r.event_ints, strict=True)
        if c == Event.SENSOR_HEALED
    ]


def test_a_frozen_replica_is_not_readmitted_until_it_moves_again():
    """A null reads like a healthy replica while the true value is near zero (the yaw rate
    in straight flight): a nulled r gyro is never readmitted, and a nulled azimuth replica
    (the azimuth is near zero on the final approach) heals only after its repair."""
    null_r = (
        "+failures.schedule=[{sensor: rate_gyro_r, replica: 1, mode: 'null', onset_s: 100,"
        " onset_jitter_s: 0}]"
    )
    r = fly(compose([*SAMPLE, "navigator=matched", "failures=none", null_r]))
    assert [(d[1], d[2]) for d in _detections(r)] == [(6, 1)]
    assert _heals(r) == []
    assert r.status == "landed"
    null_az = (
        "+failures.schedule=[{sensor: mls_azimuth, replica: 1, mode: 'null', onset_s: 100,"
        " onset_jitter_s: 0, end_s: 150}]"
    )
    r = fly(compose([*SAMPLE, "failures=none", null_az]))
    assert [(d[1], d[2]) for d in _detections(r)] == [(7, 1)]
    heals = _heals(r)
    assert [(h[1], h[2]) for h in heals] == [(7, 1)]
    assert 150.0 <= heals[0][0] <= 156.0 + 1e-9


def test_parity_denies_an_input_level_its_replicas_do_not_show():
    """The active input's signature level ν̂ against its parity's running mean e (less the
    mean while healthy): denied when the parity is nominal, |e| ≤ 3σ_e, while |ν̂| ≥ 6σ_e.
    Hand values: one sample's variance 0.02 (m/s²)², averaged by 20 (PARITY_S = 0.5 s at
    20 Hz), so σ_e = 0.0316 without misalignment."""
    dt = 0.05
    dstate = np.zeros((1, detect.N_DSTATE))
    dstate[0, detect.D_SLOW_N] = 100.0
    dstate[0, detect.D_SLOW] = 0.2
    var_w = 0.02

    def denies(e, nu, var_dev=0.0):
        dstate[0, detect.D_PAR] = 0.2 + e
        return detect._parity_denies(0, nu, var_w, var_dev, dt, dstate)

    sd = np.sqrt(var_w * dt / (2 * detect.PARITY_S))
    assert sd == pytest.approx(0.0316, abs=1e-4)
    assert denies(0.0, 1.0)  # the replicas agree: not this input
    assert denies(0.02, -1.0)
    assert not denies(1.0, 1.0)  # the parity shows the failure
    assert not denies(-1.0, -1.0)
    assert not denies(0.5, 1.0)  # a step fit overshooting a ramp's current value
    assert not denies(-0.5, 1.0)  # the parity moved: the signature test decides
    # the margins: |e| = 3σ and |ν̂| = 6σ
    assert denies(3 * sd - 1e-6, 1.0)
    assert not denies(3 * sd + 1e-6, 1.0)
    assert denies(0.0, 6 * sd + 1e-6)
    assert not denies(0.0, 6 * sd - 1e-6)  # a small level is the signature test's
    # the misalignment's part widens the margin, unaveraged
    assert not denies(0.0, 1.0, var_dev=0.1)
    # no decision before the running means exist
    dstate[0, detect.D_SLOW_N] = 5.0
    assert not denies(0.0, 1.0)


def test_gross_output_isolation_names_the_replica_off_the_prediction():
    """A dual output set: replica c is isolated by the prediction when its deviation alone
    is a detection (d² > thr·s) and the other's is nominal (d² ≤ 9 s), s = v + σ²/2 (v the
    average's innovation variance). Hand values on the radar altimeter (type 14): σ² =
    0.09 m², v = 0.145 m², so s = 0.19 m²; thr = 20."""
    ch_type = np.array([14, 14], dtype=np.int64)
    valid = np.ones(2, dtype=np.bool_)
    healthy = np.ones(2, dtype=np.bool_)
    y_pre = np.zeros(8)
    y_pre[7] = 10.0
    v_pre = np.full(8, np.nan)
    v_pre[7] = 0.145
    s = 0.145 + 0.5 * 0.09

    def iso(z1, z2, v=v_pre):
        meas = np.array([z1, z2])
        return detect._gross_output(13, 2, meas, valid, healthy, ch_type, y_pre, v, 0.09, 20.0)

    assert iso(10000.0, 10.1) == 0  # a hardover on replica 1
    assert iso(9.9, 10000.0) == 1
    assert iso(10.0 + np.sqrt(20 * s) + 1e-6, 10.0) == 0  # just a detection
    assert iso(10.0 + np.sqrt(20 * s) - 1e-6, 10.0) == -1  # just not
    assert iso(13.0, 7.0) == -1  # both off: the filter took half of it in
    assert iso(13.0, 10.0 + np.sqrt(9 * s) + 1e-6) == -1  # the other is not nominal
    healthy[1] = False
    assert iso(10000.0, 10.0) == -1  # one replica left: nothing to compare
    healthy[1] = True
    # never used by the filter yet (v NaN): one replica's σ² alone
    assert iso(10.0 + np.sqrt(20 * 0.09) + 1e-6, 10.0, np.full(8, np.nan)) == 0


def _study(sensor, mode, replicas, seed, *overrides):
    from pipelines import detection as pdet

    base = compose([*SAMPLE, "navigator=matched", *overrides])
    return pdet.one(base, sensor, mode, replicas, seed)


@pytest.mark.parametrize("seed", [2, 13])
def test_dual_range_ramp_is_not_taken_for_an_accelerometer(seed):
    """pipelines.detection's dual MLS range ramp (10σ of the normal bias in 10 s), seeds
    whose filter was pulled enough for the accel y signature test to declare the active
    accelerometer (ν̂ ≈ −2 m/s²) while its replicas agreed to 0.14 m/s²; the flights then
    aborted. The parity denies that level: range replica 1 is isolated, nothing else is
    declared, and the aircraft lands. Tolerance: within 15 s of the onset."""
    o = _study("mls_range", "ramp", 2, seed)
    assert o.delay_s is not None and o.delay_s < 15.0, o
    assert o.wrong == 0, o
    assert o.status == "landed", o


def test_dual_range_ramp_leaves_the_other_replica_alone_after_the_correction():
    """Seed 12 of the same case: on the tick range replica 1 was isolated and the estimate
    corrected, the single-replica test of the one left read the correction's residual
    error as a step (−8 m) and declared it too. Onsets within a WINDOW after a
    reconfiguration are not tested: only replica 1 is declared."""
    o = _study("mls_range", "ramp", 2, 12)
    assert o.delay_s is not None and o.wrong == 0, o
    assert o.status == "landed", o


@pytest.mark.parametrize("replicas", [1, 2])
def test_radar_altimeter_hardover_is_caught_at_its_stop(replicas):
    """A radar-altimeter hardover reads SLIMRA (10 000 m). That is above HRADAR, so the
    filter ignores it and its innovations never see it. Seed 19 of pipelines.detection
    was missed in both sets. A dual set now isolates it by the prediction on its onset
    tick; a single replica sits at its stop for a WINDOW (1 s) and is declared then."""
    o = _study("radar_altimeter", "hardover", replicas, 19)
    assert o.delay_s is not None, o
    assert o.wrong == 0, o
    if replicas == 2:
        assert o.delay_s <= 0.05, o
        assert o.status == "landed", o
    else:
        assert 0.9 <= o.delay_s <= 1.1, o


@pytest.mark.parametrize(("sensor", "seed"), [("mls_range", 2), ("mls_azimuth", 11)])
def test_single_mls_ramp_is_declared_as_a_ramp(sensor, seed):
    """pipelines.detection's single MLS ramps (10σ of the normal bias in 10 s). The filter
    follows a ramp with its velocity and wind states, so the step hypothesis found the
    range ramp in 11 of 20 seeds and the azimuth ramp in 15; these two seeds not at all:
    they aborted 31–36 s after the onset. With the ramp hypothesis the failed replica is
    the first and only declaration, and the aircraft lands. Tolerance: declared within
    10 s (the ramp then reaches 10σ; measured 8.5 s and 6.0 s)."""
    o = _study(sensor, "ramp", 1, seed)
    assert o.delay_s is not None and o.delay_s < 10.0, o
    assert o.wrong == 0, o
    assert o.status == "landed", o


def test_the_ramp_hypothesis_is_what_finds_the_single_range_ramp():
    """The same single range ramp (seed 2) with ``navigator.detect_ramps=false``: the step
    hypothesis alone does not declare it within 10 s (it aborted undeclared before)."""
    o = _study("mls_range", "ramp", 1, 2, "navigator.detect_ramps=false")
    assert o.delay_s is None or o.delay_s > 10.0, o


def _glr_matrix(x, var_own, p_yy, j):
    """The turn-on GLR of "replica j failed" by the covariance matrix, C = A I + B 11ᵀ:
    (gᵀC⁻¹x)² / gᵀC⁻¹g, ν̂ = gᵀC⁻¹x / gᵀC⁻¹g with g the unit vector of j."""
    n = len(x)
    C = var_own * np.eye(n) + p_yy * np.ones((n, n))
    g = np.eye(n)[j]
    ci = np.linalg.inv(C)
    num, den = g @ ci @ np.asarray(x), g @ ci @ g
    return num * num / den, num / den, 1.0 / np.sqrt(den)


def test_turn_on_test_matches_the_glr_of_the_deviations_from_the_prediction():
    """The turn-on test on the replicas' mean deviations x_j from the prediction, with the
    normal bias and noise A private to each and the prediction's error B common: the
    closed form against the matrix GLR, the dual set's isolation margin λ₁ − λ₂ =
    (x₁² − x₂²)/(A + B) > 9, B unknown (the parity with the relative bias alone), and no
    declaration when the replicas agree (their parity's λ ≤ 9) however far the prediction."""
    sigma2 = 0.09
    A = 0.1
    thr = 30.0

    def run(x, v_pre, thr=thr):
        n = len(x)
        ch_type = np.full(n, 14, dtype=np.int64)
        valid = np.ones(n, dtype=np.bool_)
        dstate = np.zeros((n, detect.N_DSTATE))
        dstate[:, detect.D_DEV] = x
        return detect._turn_on_test(13, n, valid, valid.copy(), ch_type, A, v_pre, sigma2, thr,
                                    dstate)  # fmt: skip

    # the filter predicted the RA with P_yy = 0.5 m² (v = P_yy + σ²/2)
    v_pre = 0.5 + 0.5 * sigma2
    c, nu, sd = run([3.0, 0.1], v_pre)
    lam1, nu1, sd1 = _glr_matrix([3.0, 0.1], A, 0.5, 0)
    lam2, _, _ = _glr_matrix([3.0, 0.1], A, 0.5, 1)
    assert lam1 > thr and lam1 - lam2 == pytest.approx((9.0 - 0.01) / (A + 0.5))
    assert c == 0 and nu == pytest.approx(nu1) and sd == pytest.approx(sd1)
    # replica 2 nulled 27 m below: the prediction names it
    assert run([-0.2, -27.0], v_pre)[0] == 1
    # the margin, x₁² = 9 (A + B) just above and below (λ₁ = 29.5: a threshold of 20)
    edge = np.sqrt(9.0 * (A + 0.5))
    assert _glr_matrix([edge, 0.0], A, 0.5, 0)[0] > 20.0
    assert run([edge + 1e-6, 0.0], v_pre, 20.0)[0] == 0
    assert run([edge - 1e-6, 0.0], v_pre, 20.0)[0] == 2  # failed, but undecided
    assert run([1.5, -1.5], v_pre)[0] == 2  # the prediction halfway between them
    # B unknown: the pair's parity alone, λ = (x₁ − x₂)²/(2A), never isolated
    c, nu, sd = run([3.0, 0.1], np.nan)
    assert c == 2 and nu == pytest.approx(2.9) and sd == pytest.approx(np.sqrt(2 * A))
    assert run([0.8, -0.8], np.nan)[0] == -1  # (1.6)²/0.2 = 12.8 < thr: no failure
    # the RA bias of seed 1 at its turn-on: the pair's offset alone, 2.7 m, is below the
    # threshold against the relative bias (λ = 36.5 < 40); the prediction names replica 1
    v_close = 0.05 + 0.5 * sigma2
    assert run([2.63, -0.07], np.nan, 40.0)[0] == -1
    assert run([2.63, -0.07], v_close, 40.0)[0] == 0
    # replicas that agree and both deviate from the prediction: the prediction is off
    # (λ₁ = 78 and the margin 11 > 9, but the parity's λ is 0.2)
    v_tight = 0.01 + 0.5 * sigma2
    assert _glr_matrix([-3.2, -3.0], A, 0.01, 0)[0] > thr
    assert run([-3.2, -3.0], v_tight)[0] == -1
    # three replicas, B unknown: the largest parity against the others' mean
    c, nu, sd = run([3.0, 0.0, 0.1], np.nan)
    assert c == 0 and nu == pytest.approx(2.95) and sd == pytest.approx(np.sqrt(1.5 * A))
    # three replicas with the prediction
    c, nu, sd = run([3.0, 0.0, 0.1], v_pre)
    lam, nu_m, sd_m = _glr_matrix([3.0, 0.0, 0.1], A, 0.5, 0)
    assert c == 0 and nu == pytest.approx(nu_m) and sd == pytest.approx(sd_m)


@pytest.mark.parametrize(("mode", "seed"), [("bias", 3), ("bias", 1), ("null", 1)])
def test_a_failure_present_when_the_radar_altimeter_comes_into_coverage(mode, seed):
    """The issue's onset window as written, [60, 200] s, for a dual radar altimeter: the
    failure is there before the RA's coverage (about 252 s). The warm-up took it for the
    replicas' normal offset (bias: 0 of 20 detected; null: the filter took the average in,
    31 wrong declarations and every flight aborted). Now the filter holds the pair during
    the 2-s warm-up, whose end tests each replica's deviation from the prediction: replica
    1 is declared then, nothing else, and the aircraft lands. Bias seed 1 was missed by the
    pair's offset alone against the normal relative bias (λ = 38.8, threshold 43.5)."""
    from pipelines import detection as pdet

    base = compose([*SAMPLE, "navigator=matched"])
    o = pdet.one(base, "radar_altimeter", mode, 2, seed, (60.0, 200.0))
    assert o.delay_s is not None, o
    assert 250.0 <= o.onset_s + o.delay_s <= 256.0, o
    assert o.wrong == 0, o
    assert o.status == "landed", o


def test_dual_radar_altimeter_ramp_is_isolated_before_touchdown():
    """A dual RA ramp with its onset 4.9 s before touchdown (seed 4): the parity detects
    it, and the isolation needs the filter's evidence of more than the 1-s estimation
    window (summed over the estimation window it was still undecided at touchdown).
    Replica 1 is isolated, nothing else is declared, and the aircraft lands."""
    o = _study("radar_altimeter", "ramp", 2, 4)
    assert o.delay_s is not None and o.delay_s < 4.9, o
    assert o.wrong == 0, o
    assert o.status == "landed", o


def test_signature_tick_integrates_an_input_drive_through_the_filter():
    """An input's parity-driven signature (one tick of any signature, driven through an
    input and with no output's own term): a double integrator (Φ = [[1, dt], [0, 1]], the
    input on the rate) driven by e = 2 gives Δv_k = k e dt and Δx_k = e dt² k(k − 1)/2
    with no measurement (closed form); with a measurement of x (gain ½ on x, ¼ on its
    output bias), g = −Δx − Δb̂ at each update, against the same recursion written out."""
    dt, e = 0.1, 2.0
    Phi = np.array([[1.0, dt], [0.0, 1.0]])
    Bd = np.zeros((2, 1))
    G = np.array([[0.0], [1.0]])
    H = np.zeros((8, 2))
    gain_x = np.zeros((8, 2))
    gain_b = np.zeros((8, 1))
    bias_of_meas = -np.ones(8, dtype=np.int64)
    residual = np.full(8, np.nan)
    residual_var = np.full(8, np.nan)
    dx, db, tmp, acc = np.zeros(2), np.zeros(1), np.zeros(2), np.zeros(2)
    for _ in range(5):
        detect._signature_tick(Phi, Bd, G, 0, e * dt, H, gain_x, gain_b, bias_of_meas,
                               residual, residual_var, -1, 0.0, dx, db, tmp, acc)  # fmt: skip
    assert dx[1] == pytest.approx(5 * e * dt)
    assert dx[0] == pytest.approx(e * dt * dt * 5 * 4 / 2)
    # one measurement of x (output 0) with gain ½ on x, and an output bias with gain ¼
    H[0, 0] = 1.0
    gain_x[0, 0] = 0.5
    gain_b[0, 0] = 0.25
    bias_of_meas[0] = 0
    residual[0], residual_var[0] = 0.0, 1.0
    dx[:], db[:] = 0.0, 0.0
    x, v, b = 0.0, 0.0, 0.0
    for _ in range(5):
        detect._signature_tick(Phi, Bd, G, 0, e * dt, H, gain_x, gain_b, bias_of_meas,
                               residual, residual_var, -1, 0.0, dx, db, tmp, acc)  # fmt: skip
        x, v = x + dt * v, v + e * dt
        g = -x - b
        x, b = x + 0.5 * g, b + 0.25 * g
        assert dx[0] == pytest.approx(x) and dx[1] == pytest.approx(v) and db[0] == pytest.approx(b)


@pytest.mark.parametrize(("sensor", "mode", "seed"),
                         [("accel_y", "ramp", 1), ("accel_y", "ramp", 3),
                          ("accel_z", "scale_factor", 3)])  # fmt: skip
def test_an_input_replaced_by_its_standby_leaves_the_estimate(sensor, mode, seed):
    """Dual accelerometer ramp and scale-factor failures, declared by the signature test
    some 10-25 s after their onset. The estimate was corrected by ν̂ times a step's
    signature, a poor fit: the standby was declared next and these flights aborted
    (2-3 wrong declarations each). The correction is now the filter's response to the
    active replica's reading less the standby's: the failed replica is declared, nothing
    else, and the aircraft lands."""
    o = _study(sensor, mode, 2, seed)
    assert o.delay_s is not None, o
    assert o.wrong == 0, o
    assert o.status == "landed", o


def test_the_study_counts_an_isolation_only_when_the_first_declaration_is_right():
    """pipelines.detection.score on hand-made event lists (rate gyro p, Table 1 type 4):
    the failed replica 1 declared first is an isolation; the healthy replica 2 isolated
    first and replica 1 declared after, as the only one left, is not (it used to count);
    a declaration before the onset is wrong and does not stop the count."""
    from pipelines.detection import score

    det = int(Event.SINGULAR_DETECTION)
    other = int(Event.SENSOR_HEALED)

    def run(events):
        t = np.array([e[0] for e in events])
        code = np.array([e[1] for e in events])
        ints = np.array([[0, e[2], e[3]] for e in events])
        return score(t, code, ints, "rate_gyro_p", 100.0)

    assert run([(99.0, other, 4, 1), (100.5, det, 4, 1)]) == (0.5, 0)
    assert run([(100.3, det, 4, 2), (101.2, det, 4, 1)]) == (None, 1)
    assert run([(90.0, det, 8, 1), (100.5, det, 4, 1)]) == (0.5, 1)
    assert run([(100.2, det, 5, 1), (100.5, det, 4, 1)]) == (None, 1)
    assert run([]) == (None, 0)


@pytest.mark.parametrize(
    ("mode", "seed"), [("null", 7), ("increased_noise", 2), ("increased_noise", 13)]
)
def test_dual_gyro_gross_failure_isolates_the_failed_replica_first(mode, seed):
    """Dual roll-rate gyro, replica 1 nulled or ten times noisier, seeds whose healthy
    replica 2 was isolated first (and the failed one then declared as the last left; the
    flights aborted). A null reads 0 exactly from tick to tick: it is frozen at once,
    before the running mean of its movement forgets its jump. A noise spike is judged from
    each replica's extrapolated rate, not its last sample: in a roll manoeuvre the true
    rate moves by as much as the spike in one tick."""
    o = _study("rate_gyro_p", mode, 2, seed)
    assert o.delay_s is not None and o.delay_s < 2.0, o
    assert o.wrong == 0, o
    assert o.status == "landed", o


@pytest.mark.parametrize("seed", [6, 12])
def test_a_suspect_attitude_parity_holds_a_rate_gyro_whose_replicas_agree(seed):
    """A dual θ-attitude ramp (0.1 deg/s) reaches the θ innovations as a q-gyro bias of
    −0.1 deg/s would. Before the ramp crossed the parity's threshold, the q gyro's
    signature test declared replica 1 at −0.08 deg/s in these seeds, 0.1–0.5 s before the
    θ replica (the two q gyros agreed). While a dual output's parity is suspect, an input
    with standbys is not declared: θ replica 1 is the first declaration."""
    o = _study("attitude_theta", "ramp", 2, seed)
    assert o.delay_s is not None and o.delay_s < 10.0, o
    assert o.status == "landed", o
