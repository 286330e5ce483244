"""History groups 7 and 8 (Table 6): the detectors' posteriors L-q, failure levels F-q,
information I-q, L-NF and HYP-I against hand-computed values, and on the users' guide
sample; the MLS replicas' own and whitened residuals RF-m, RN-m."""

from __future__ import annotations

import math

import numpy as np
import pytest

from finds.channels import ALL_CHANNELS, DETECTOR_CHANNELS, HISTORY_GROUPS
from finds.config import compose
from finds.engine import fly
from finds.events import DESC, Event
from finds.navigator.detector_history import detector_record
from finds.sensors.catalog import BY_NAME
from finds.sensors.model import Channel as SensorChannel
from finds.store import run_ids
from finds.store.schemas import history_table

DEG = math.pi / 180.0
SAMPLE = ["+experiment=users_guide_sample", "program.history_every=1"]


def _channels(*pairs):
    return tuple(SensorChannel(BY_NAME[s], r) for s, r in pairs)


def _det_hist(n_ch, rows):
    """A kernel ``det_hist`` of len(rows) ticks: rows[k] maps a hypothesis row to its
    (λ, ν̂ SI, σ SI, isolation λ)."""
    h = np.full((len(rows), 6 * n_ch + 12), np.nan)
    for k, row in enumerate(rows):
        for r, values in row.items():
            h[k, 4 * r : 4 * r + 4] = values
    return h


def _col(channels, data, name):
    return data[:, [c.name for c in channels].index(name)]


def test_posteriors_match_bayes_by_hand():
    """Two elevation replicas and one azimuth: L-q = P_q e^{λ_q/2} / Z with
    Z = P_NF + Σ P_j e^{λ_j/2}, the pair split by the isolation evidence."""
    cfg = compose(["+experiment=users_guide_sample"])
    chans = _channels(("mls_azimuth", 1), ("mls_elevation", 1), ("mls_elevation", 2))
    p_az, p_el = cfg.navigator.failure_prior[6], cfg.navigator.failure_prior[7]
    # tick 0: nothing watched; tick 1: small λ, no isolation evidence; tick 2: El-2 jumps
    # by 0.3° with the averaged innovation's step on its side (ζ = 16)
    rows = [
        {},
        {0: (1.0, 0.01 * DEG, 0.02 * DEG, np.nan), 1: (2.0, 0.02 * DEG, 0.02 * DEG, np.nan),
         2: (2.0, -0.02 * DEG, 0.02 * DEG, np.nan)},
        {0: (1.0, 0.01 * DEG, 0.02 * DEG, np.nan), 1: (60.0, -0.3 * DEG, 0.02 * DEG, 0.0),
         2: (60.0, 0.3 * DEG, 0.02 * DEG, 16.0)},
    ]  # fmt: skip
    out, data = detector_record(cfg, chans, _det_hist(3, rows))
    names = [c.name for c in out]
    assert names[:3] == [
        "mls_azimuth_1_posterior",
        "mls_azimuth_1_failure_level_deg",
        "mls_azimuth_1_failure_information_per_deg2",
    ]
    assert "no_failure_posterior" in names and "hypothesis" in names
    assert not any("_0_" in n for n in names)  # simultaneous hypotheses were not watched
    p_nf = 1.0 - p_az - 2 * p_el
    # tick 1: plain Bayes
    w = np.array([p_nf, p_az * math.exp(0.5), p_el * math.e, p_el * math.e])
    post = w / w.sum()
    assert _col(out, data, "no_failure_posterior")[1] == pytest.approx(post[0], rel=1e-12)
    assert _col(out, data, "mls_azimuth_1_posterior")[1] == pytest.approx(post[1], rel=1e-9)
    assert _col(out, data, "mls_elevation_2_posterior")[1] == pytest.approx(post[3], rel=1e-9)
    assert _col(out, data, "hypothesis")[1] == 0.0
    # tick 2: the pair's 2 P e^{30} split e^{8} : e^{0}
    share2 = math.exp(8.0) / (math.exp(8.0) + 1.0)
    w = np.array([p_nf, p_az * math.exp(0.5), 2 * p_el * math.exp(30) * (1 - share2),
                  2 * p_el * math.exp(30) * share2])  # fmt: skip
    post = w / w.sum()
    for name, expect in (
        ("no_failure_posterior", post[0]),
        ("mls_elevation_1_posterior", post[2]),
        ("mls_elevation_2_posterior", post[3]),
    ):
        assert _col(out, data, name)[2] == pytest.approx(expect, rel=1e-9), name
    assert _col(out, data, "hypothesis")[2] == 82.0  # 10 × Table 1 index 8 + replica 2
    assert _col(out, data, "mls_elevation_2_failure_level_deg")[2] == pytest.approx(0.3)
    info = _col(out, data, "mls_elevation_2_failure_information_per_deg2")[2]
    assert info == pytest.approx(1.0 / 0.02**2)
    # tick 0: nothing watched, every group 7 channel NaN
    group7 = [i for i, c in enumerate(out) if c.group == "detectors"]
    assert np.isnan(data[0, group7]).all()
    # no MLS residual was recorded: group 8 has no channel
    assert not any(c.group == "expanded_residuals" for c in out)


def test_posteriors_survive_huge_likelihood_ratios():
    """λ in the thousands (a hardover) must not overflow e^{λ/2}."""
    cfg = compose(["+experiment=users_guide_sample"])
    chans = _channels(("radar_altimeter", 1))
    out, data = detector_record(cfg, chans, _det_hist(1, [{0: (5000.0, 30.0, 0.5, np.nan)}]))
    assert _col(out, data, "radar_altimeter_1_posterior")[0] == 1.0
    assert _col(out, data, "no_failure_posterior")[0] == 0.0
    assert _col(out, data, "hypothesis")[0] == 141.0


def test_catalog_lists_every_detector_channel_once():
    names = [c.name for c in ALL_CHANNELS]
    assert len(names) == len(set(names))
    # 14 types × 3 replicas + 3 simultaneous MLS hypotheses, 3 channels each; L-NF, HYP-I;
    # 3 MLS types × 3 replicas × (RF, RN)
    assert len(DETECTOR_CHANNELS) == (14 * 3 + 3) * 3 + 2 + 3 * 3 * 2
    mnemonics = {c.finds_mnemonic for c in DETECTOR_CHANNELS}
    assert {"L-EL2", "F-EL2", "I-EL2", "L-NF", "HYP-I", "RF-EL2", "RN-AM1"} <= mnemonics
    assert HISTORY_GROUPS["detectors"] == 7 and HISTORY_GROUPS["expanded_residuals"] == 8


@pytest.fixture(scope="module")
def sample_run():
    return fly(compose(SAMPLE))


def test_sample_posterior_peaks_on_the_detection_tick(sample_run):
    """The users' guide sample, every tick: HYP-I names El-2 on the tick it is declared,
    with F-EL2 the level event 15 reports; afterwards El-2 is no longer a hypothesis, and
    no other tick prefers a failure."""
    r = sample_run
    nav = r.navigator
    out, data, t = nav.detector_channels, nav.detector_history, r.history_t_s
    (k15,) = np.flatnonzero(r.event_code == Event.SINGULAR_DETECTION)
    t_det = r.event_t_s[k15]
    k = int(np.argmin(abs(t - t_det)))
    assert abs(t[k] - t_det) < 1e-9
    hyp = _col(out, data, "hypothesis")
    assert hyp[k] == 82.0
    assert _col(out, data, "mls_elevation_2_posterior")[k] > 0.999
    assert _col(out, data, "mls_elevation_1_posterior")[k] < 1e-6
    assert _col(out, data, "no_failure_posterior")[k] < 1e-6
    level = _col(out, data, "mls_elevation_2_failure_level_deg")[k]
    assert level == pytest.approx(r.event_floats[k15, DESC["failure_level"]], rel=1e-9)
    # isolated: no longer a hypothesis; the other replica is watched alone by the signature
    # test on onsets a WINDOW (20 ticks) or more after the reconfiguration
    assert np.isnan(_col(out, data, "mls_elevation_2_posterior")[k + 1 :]).all()
    el1 = _col(out, data, "mls_elevation_1_posterior")
    assert np.isnan(el1[k + 1 : k + 21]).all()
    assert np.isfinite(el1[k + 22 : k + 120]).all()
    others = np.isfinite(hyp) & (np.arange(len(t)) != k)
    assert (hyp[others] == 0.0).all()
    assert (_col(out, data, "no_failure_posterior")[others] > 0.5).all()
    # the detectors stop at touchdown
    (k_td,) = np.flatnonzero(r.event_code == Event.TOUCHDOWN)
    assert np.isnan(hyp[t > r.event_t_s[k_td] + 0.1]).all()


def test_sample_whitened_mls_residuals_are_white(sample_run):
    """RF-m carries the replica's Gauss-Markov noise (lag-1 autocorrelation near
    a = e^{-dt/τ}); RN-m = RF_k − a RF_(k−1) removes it. Fixed seed, 30-80 s (before the
    failure); tolerance: |ρ₁(RN)| < 0.2 against ρ₁(RF) > 0.7."""
    r = sample_run
    nav = r.navigator
    out, data, t = nav.detector_channels, nav.detector_history, r.history_t_s
    span = (t > 30.0) & (t < 80.0)

    def rho1(x):
        x = x[np.isfinite(x)]
        x = x - x.mean()
        return float((x[1:] * x[:-1]).sum() / (x * x).sum())

    for sensor, unit in (("mls_azimuth", "deg"), ("mls_elevation", "deg"), ("mls_range", "m")):
        for replica in (1, 2):
            rf = _col(out, data, f"{sensor}_{replica}_residual_{unit}")[span]
            rn = _col(out, data, f"{sensor}_{replica}_whitened_residual_{unit}")[span]
            assert rho1(rf) > 0.7, (sensor, replica)
            assert abs(rho1(rn)) < 0.2, (sensor, replica)
    # El-2's residual carries its 0.3° failure after the onset
    (k15,) = np.flatnonzero(r.event_code == Event.SINGULAR_DETECTION)
    after = (t > r.event_t_s[k15] + 5.0) & (t < r.event_t_s[k15] + 30.0)
    el2 = _col(out, data, "mls_elevation_2_residual_deg")
    el1 = _col(out, data, "mls_elevation_1_residual_deg")
    assert np.nanmean(el2[after]) - np.nanmean(el1[after]) == pytest.approx(0.3, abs=0.05)


def test_groups_7_8_reach_the_history_table_only_when_asked(sample_run, tmp_path):
    groups = "program.history_groups=[nf_residuals,detectors,expanded_residuals]"
    cfg = compose([*SAMPLE, groups, f"store.root={tmp_path}"])
    table = history_table(cfg, sample_run, run_ids(cfg))
    names = set(table.column("channel").unique().to_pylist())
    assert {"mls_elevation_2_posterior", "hypothesis", "mls_range_1_whitened_residual_m"} <= names
    cfg = compose([*SAMPLE, "program.history_groups=[nf_residuals]", f"store.root={tmp_path}"])
    names = set(history_table(cfg, sample_run, run_ids(cfg)).column("channel").to_pylist())
    assert not any(n.endswith(("_posterior", "_whitened_residual_m")) for n in names)


def test_baseline_and_icntrl1_write_no_likelihoods_but_keep_the_residuals():
    for extra in ("navigator.detector=innovation_gate", "navigator.detectors=false"):
        r = fly(compose(["+experiment=users_guide_sample", extra]))
        groups = {c.group for c in r.navigator.detector_channels}
        assert groups == {"expanded_residuals"}, extra
