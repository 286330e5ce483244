"""The no-fail filter's consistency on the full sensor models (pipelines.consistency):
nominal sample flights guided by the estimates, with the error model of
``navigator=matched``. The README's table comes from 50 seeds; here 10 seeds (1-10) keep the
suite quick, with the χ² bounds of a 10-run ensemble average."""

from __future__ import annotations

import pytest

from pipelines import consistency as pc


@pytest.fixture(scope="module")
def matched():
    runs = pc.run(pc.base_config([]), range(1, 11))
    return pc.summarise(runs)


def test_every_nominal_flight_lands(matched):
    assert matched["runs"] == matched["flown"] == 10


def test_nees_and_nis_inside_their_chi2_bounds(matched):
    lo, hi = matched["nees_bounds"]
    # measured over seeds 1-10: NEES 10.2, NIS 1.00; over 1-50: 10.75 in 9.74-12.34
    assert lo < matched["nees_mean"] < hi, (matched["nees_mean"], lo, hi)
    nlo, nhi = matched["nis_bounds"]
    assert nlo < matched["nis_mean"] < nhi, (matched["nis_mean"], nlo, nhi)
    assert matched["nees_inside"] > 0.8
    assert matched["nis_inside"] > 0.8


def test_residuals_pass_the_pooled_whiteness_test(matched):
    """Averaged over the runs, each measurement's residual SACF(1..20) stays within 2 band
    widths (±1.96/√ΣN): the Gauss-Markov MLS states whiten the MLS residuals."""
    for name, m in matched["measurements"].items():
        assert m["runs"] == 10, name
        assert m["pooled_worst"] < 2.0, (name, m)


def test_bias_estimates_are_within_two_sigma(matched):
    """Each bias state's estimate at touchdown within 2σ of the bias the filter sees in
    ≥ 80 % of 10 runs (the acceptance's 90 % is over 50 runs: 92-100 %, README)."""
    for name, b in matched["biases"].items():
        assert b["within_2sd"] >= 0.8, (name, b)


def test_the_fig7_filter_is_overconfident():
    """Fig. 7's INOBPS (input biases only) leaves the attitude gyro, MLS, airspeed
    biases and the triads' misalignments outside the error model: the NEES is far above
    its bounds (measured over 50 seeds: 961)."""
    cfg = pc.base_config(["navigator=default", "navigator.use_imu_attitude=true", pc.FIG7_INOBPS])
    s = pc.summarise(pc.run(cfg, range(1, 4)))
    assert s["nees_mean"] > 5 * s["nees_bounds"][1]
