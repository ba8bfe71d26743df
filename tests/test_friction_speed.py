"""The friction fixed point's one-case map (issue 27): the same numbers as the batched map, for less."""

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss import _engine
from vehicle_ss.friction import OneCaseRateVariances, RateSystems, RateVariances
from vehicle_ss.systems import linear_model

ROAD = vs.paper_road()


def _maps(vehicle, speed):
    """The batched and the one-case map of ``vehicle`` at ``speed`` (exact method), as _solve_with_friction builds them."""
    designs = _engine.single_design(linear_model(vehicle))
    filters, filter_eig = _engine.road_filter(ROAD, speed)
    tau = designs.axle_positions / speed
    systems = RateSystems(designs.mechanics, list(designs.body_names))

    def variances(aug, eig):
        return _engine._method_covariance(aug, "exact", 0, eig)

    general = RateVariances(systems, filters, tau, variances, designs.name)
    return general, OneCaseRateVariances(general, filter_eig)


@pytest.mark.parametrize("load", ["loaded", "unloaded"])
def test_the_one_case_map_gives_the_batched_maps_rates(load):
    general, fast = _maps(vs.tractor_semitrailer(load), 25.0)
    for extra in ([0.0, 0.0, 0.0], [3e3, 8e3, 0.0], [40e3, 1e3, 20e3]):
        extra = np.array([extra])
        # The same modal solve without the batch's broadcasting: rounding only (measured 2.6e-15).
        np.testing.assert_allclose(fast(extra), general(extra), rtol=1e-13)


def test_the_one_case_map_takes_mounts_and_the_seat():
    vehicle = vs.tractor_semitrailer(cab=True)
    general, fast = _maps(vehicle, 25.0)
    count = general.systems.rows.shape[-2]
    assert count > 3  # the cab mounts' and the seat's rates follow the suspensions'
    extra = np.linspace(1e3, 5e3, count)[None]
    np.testing.assert_allclose(fast(extra), general(extra), rtol=1e-12)  # rounding (measured below 1e-14)


def test_the_one_case_map_refuses_an_unstable_design_as_the_batched_one_does():
    general, fast = _maps(vs.tractor_semitrailer(), 25.0)
    extra = np.array([[-1e7, 0.0, 0.0]])  # a negative damping far beyond the damper: an unstable mode
    with pytest.raises(vs.UnstableDesignError):
        general(extra)
    with pytest.raises(vs.UnstableDesignError):
        fast(extra)
