"""The friction fixed point's one-case map (issue 27): the same numbers as the batched map, for less."""

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss import _engine
from vehicle_ss.friction import OneCaseRateVariances, RateSystems, RateVariances, solve_fixed_point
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


_DAMPING = np.array([9000.0, 30000.0, 0.0])


def _coupled_rates(extra, damping=_DAMPING):
    """A stand-in map with the fixed point's shape: ``sigma_i = A_i / (c_i + b_i)^p``, each rate raised by the others' damping."""
    total = damping + extra
    own = np.array([0.05, 0.08, 0.3]) * (2.0e4 / (total + 2.0e3)) ** 0.45
    return own * (1.0 + 0.05 * np.log1p(np.flip(total, axis=-1) / 1e4))


@pytest.mark.parametrize("friction_velocity", [None, 0.01])
@pytest.mark.parametrize("force", [500.0, 8000.0, 60000.0])
def test_the_one_design_fixed_point_takes_the_batched_steps(force, friction_velocity):
    # The plain-float path of one design against the batched arithmetic of the same design twice.
    damping = np.array([9000.0, 30000.0, 0.0])
    friction = np.array([force, force, 0.0])
    one = solve_fixed_point(_coupled_rates, damping[None], friction[None], friction_velocity)
    two = solve_fixed_point(
        _coupled_rates, np.stack([damping, damping]), np.stack([friction, friction]), friction_velocity
    )
    assert one[1][0] == two[1][0] == two[1][1] and one[1][0] > 1
    np.testing.assert_array_equal(one[2][0], two[2][0])
    # The same steps on the same numbers: only the summation order of the 3 x 3 products differs (rounding).
    np.testing.assert_allclose(one[0][0], two[0][0], rtol=1e-12, atol=0.0)


@pytest.mark.parametrize(
    ("ride_weighting", "contact"), [(False, None), (True, None), (False, {"axle_2.contact_length": 0.2})]
)
def test_the_one_case_final_solve_gives_the_batched_paths_variances(ride_weighting, contact):
    # random_response's full solve on unbatched arrays against the batched final solve of the same fixed point.
    truck = (
        vs.tractor_semitrailer("loaded")
        if contact is None
        else vs.tractor_semitrailer("loaded").with_parameters(contact)
    )
    designs = _engine.single_design(linear_model(truck))
    friction = np.array([[2000.0, 2000.0, 0.0]])
    speeds = np.array([25.0])
    full = _engine.solve(designs, ROAD, speeds, ride_weighting=ride_weighting, friction=friction, full_covariance=True)
    batched = _engine.solve(designs, ROAD, speeds, ride_weighting=ride_weighting, friction=friction)
    assert full.names == batched.names
    assert full.friction_iterations[0, 0] == batched.friction_iterations[0, 0] > 1
    np.testing.assert_array_equal(full.infinite, batched.infinite)
    np.testing.assert_array_equal(full.equivalent_damping, batched.equivalent_damping)
    # The same modal solve on the same numbers, batched or not: rounding of the matrix products only.
    np.testing.assert_allclose(full.variance, batched.variance, rtol=1e-10)
    np.testing.assert_allclose(np.diag(full.covariance), full.variance[0, 0, list(full.finite_rows)], rtol=1e-12)
