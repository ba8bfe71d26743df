"""Road-holding measures from Gaussian statistics."""

import numpy as np
import pytest
from scipy import stats

import vehicle_ss as vs


def test_lift_off_probability_is_the_gaussian_tail():
    dlc = np.array([0.05, 0.1, 0.3, 1.0])
    np.testing.assert_allclose(vs.lift_off_probability(dlc), stats.norm.sf(1 / dlc), rtol=1e-12)
    # Far in the tail the probability underflows; its logarithm does not.
    assert vs.lift_off_probability(0.025) == 0.0
    assert vs.log_lift_off_probability(0.025) == pytest.approx(stats.norm.logsf(40.0), rel=1e-12)
    assert vs.lift_off_probability(0.0) == 0.0
    assert np.isnan(vs.lift_off_probability(np.inf))


def test_road_damage_factor_is_the_fourth_moment():
    rng = np.random.default_rng(3)
    dlc = 0.25
    samples = 1.0 + dlc * rng.standard_normal(2_000_000)
    # Monte Carlo standard error of the fourth moment is about 2e-3 here.
    assert vs.road_damage_factor(dlc) == pytest.approx(np.mean(samples**4), rel=1e-2)
    assert vs.road_damage_factor(0.0) == 1.0


def test_travel_exceedance():
    assert vs.travel_exceedance_probability(0.01, 0.02) == pytest.approx(2 * stats.norm.sf(2.0))
    with pytest.raises(ValueError, match="travel must be positive"):
        vs.travel_exceedance_probability(0.01, 0.0)
    r = vs.random_response(vs.tractor_semitrailer(), vs.paper_road(), 25.0)
    p = r.bump_stop_probability([0.05, 0.04, 0.04])
    assert p.shape == (3,) and np.all((p > 0) & (p < 1e-2))
    np.testing.assert_allclose(r.road_damage_factor, 1 + 6 * r.dlc**2 + 3 * r.dlc**4)


def test_rice_rate_and_duration():
    rate = vs.lift_off_rate(1.0, 2 * np.pi, 2.0)
    assert rate == pytest.approx(np.exp(-2.0))
    assert vs.mean_lift_off_duration(0.01, 0.5) == pytest.approx(0.02)
    assert np.isinf(vs.lift_off_rate(1.0, np.inf, 2.0))
