"""The shortcuts of issue 27 give the numbers of the long way."""

import pathlib
import warnings

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss import _engine
from vehicle_ss.friction import RateSystems, damped_arrays
from vehicle_ss.systems import linear_model


def _mechanics(truck, designs=None):
    mech = truck.mechanics
    if designs is None:
        return mech
    return mech.map(lambda v: np.repeat(np.asarray(v)[None], designs, axis=0))


@pytest.mark.parametrize("designs", [None, 3])
def test_rate_systems_match_the_full_assembly(designs):
    """The fixed point's state matrix and rate rows equal damped_arrays' (1e-12: rounding of one solve)."""
    truck = vs.tractor_semitrailer()
    mech = _mechanics(truck, designs)
    body_names = [body.name for body in truck.bodies]
    extra = (
        np.array([1500.0, 800.0, 0.0])
        if designs is None
        else np.array([[1500.0, 800.0, 0.0]] * designs) * [[1], [2], [3]]
    )
    fast = RateSystems(mech, body_names).arrays(extra)
    full = damped_arrays(mech, body_names, extra)
    rows = [full.output_names.index(name) for name in fast.output_names]
    scale = np.max(np.abs(full.A))
    assert np.max(np.abs(fast.A - full.A)) <= 1e-12 * scale
    for name in ("C", "D_u", "D_du"):
        np.testing.assert_array_equal(getattr(fast, name), np.asarray(getattr(full, name))[..., rows, :])
    np.testing.assert_array_equal(fast.B_u, full.B_u)
    np.testing.assert_array_equal(fast.B_du, full.B_du)


def test_repeated_calls_give_identical_results_and_keep_the_preparation():
    """A vehicle's second call reuses its preparation and gives bitwise the same response."""
    truck = vs.tractor_semitrailer()
    road = vs.paper_road()
    speed = vs.kmh(83.0)  # a speed no other test uses: the first call prepares
    before = _engine._prepared_vehicle.cache_info()
    first = vs.random_response(truck, road, speed)
    second = vs.random_response(truck, road, speed)
    after = _engine._prepared_vehicle.cache_info()
    assert after.misses == before.misses + 1 and after.hits >= before.hits + 1
    np.testing.assert_array_equal(first.covariance, second.covariance)
    assert dict(first.rms) == dict(second.rms)
    np.testing.assert_array_equal(first.dlc, second.dlc)
    assert first.covariance is not second.covariance


def test_a_system_is_not_kept_and_matches_its_vehicle():
    """A python-control system (new arrays each call) takes the uncached path, with the vehicle's numbers."""
    truck = vs.tractor_semitrailer()
    road = vs.paper_road()
    system = vs.vehicle_system(truck)
    before = _engine._prepared_vehicle.cache_info()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.InfiniteVarianceWarning)
        of_system = vs.random_response(
            system, road, 25.0, axle_positions=truck.axle_positions, static_tyre_loads=truck.static_tyre_loads
        )
        of_vehicle = vs.random_response(truck, road, 25.0)
    after = _engine._prepared_vehicle.cache_info()
    assert after.currsize - before.currsize <= 1  # only the vehicle's call may add an entry
    for name in ("tyre_force_1", "susp_defl_2", "driver_acc"):
        if name in of_system.rms:
            # 1e-12: the same arrays (a system built from the vehicle), the same solve.
            assert of_system.rms[name] == pytest.approx(of_vehicle.rms[name], rel=1e-12)


def test_the_kept_preparation_is_read_only():
    """What is kept between calls cannot be changed by a caller."""
    from vehicle_ss.systems import linear_model

    truck = vs.tractor_semitrailer()
    designs = _engine.single_design(linear_model(truck), with_mechanics=False)
    prepared = _engine._prepare_one(designs, vs.paper_road(), 24.0, False)
    assert not prepared.infinite.flags.writeable
    assert not prepared.finite.Cv.flags.writeable
    assert not prepared.eig[1].flags.writeable


@pytest.mark.parametrize("nonlinear", [False, True])
def test_simulate_with_outputs_gives_the_same_histories(nonlinear):
    """simulate(outputs=[...]) returns exactly those rows of the full run, and only them."""
    truck = vs.tractor_semitrailer("unloaded")
    profile = vs.road_profile(vs.paper_road(), 60.0, 0.02, seed=4)
    options = dict(lift_off=True, suspension_friction=2000.0) if nonlinear else {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        full = vs.simulate(truck, profile, 25.0, **options)
        few = vs.simulate(truck, profile, 25.0, outputs=["driver_acc", "susp_defl_2"], **options)
    assert list(few.outputs) == ["driver_acc", "susp_defl_2"]
    for name in few.outputs:
        # Bitwise: each output row is the same sum of products in either run.
        np.testing.assert_array_equal(few.outputs[name], full.outputs[name])
    np.testing.assert_array_equal(few.in_contact, full.in_contact)


def test_simulate_rejects_an_unknown_output():
    truck = vs.tractor_semitrailer()
    profile = vs.road_profile(vs.paper_road(), 60.0, 0.02, seed=4)
    with pytest.raises(ValueError, match="outputs: unknown output 'nothing'"):
        vs.simulate(truck, profile, 25.0, outputs=["nothing"])
    with pytest.raises(ValueError, match="at least one output"):
        vs.simulate(truck, profile, 25.0, outputs=[])


def test_a_kept_modal_basis_gives_the_same_covariance():
    """exact_covariance from a kept ModalBasis equals the solve from scratch, bitwise (the same operations)."""
    from vehicle_ss import _augmented
    from vehicle_ss.statespace import vehicle_matrices

    truck = vs.tractor_semitrailer()
    aug, _ = _engine.augmented_system(vehicle_matrices(truck), vs.paper_road(), 22.0, truck.axle_positions)
    finite = aug.select(np.flatnonzero(~_augmented.infinite_rows(aug)))
    basis = _augmented.modal_basis(finite)
    np.testing.assert_array_equal(_augmented.exact_covariance(finite, basis=basis), _augmented.exact_covariance(finite))
    np.testing.assert_array_equal(
        _augmented.exact_covariance(finite, diagonal_only=True, basis=basis),
        _augmented.exact_covariance(finite, diagonal_only=True),
    )


FILES = pathlib.Path(__file__).resolve().parents[1] / "examples" / "vehicles"


@pytest.mark.parametrize(
    "name", ["table1_loaded", "tractor_6x4_tridem_semitrailer", "b_double", "truck_drawbar_trailer"]
)
def test_the_damped_vehicle_arrays_match_a_new_assembly(name):
    """One vehicle's arrays plus the kept damping directions equal a new assembly (1e-12 of each array's size:
    the rounding of two assemblies' difference, scaled by the extra damping over the step)."""
    vehicle = vs.load_vehicle(FILES / f"{name}.toml")
    designs = _engine.single_design(linear_model(vehicle), with_mechanics=True)
    extra = np.linspace(800.0, 60e3, vehicle.n_axles)  # up to twice a heavy damper, as 8 kN friction gives
    fast = _engine._damped_vehicle_arrays(designs, extra)
    full = damped_arrays(designs.mechanics, list(designs.body_names), extra[None])
    assert fast.output_names == full.output_names
    for field in ("A", "C"):
        a, b = getattr(fast, field), getattr(full, field)
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b)), field
    for field in ("B_u", "B_du", "D_u", "D_du"):  # these do not depend on the damping at all
        np.testing.assert_array_equal(getattr(fast, field), getattr(full, field))


@pytest.mark.parametrize(("load", "most"), [("loaded", (5, 6, 7)), ("unloaded", (4, 5, 8))])
def test_the_accelerated_fixed_point_needs_few_solves(load, most):
    """The quasi-Newton fixed point's solves at 0.5, 2 and 8 kN on axles 1 and 2 (docs/model.md): before the
    acceleration they were 5, 7, 9 (loaded) and 5, 6, 10 (unloaded)."""
    truck = vs.tractor_semitrailer(load)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.FrictionLinearisationWarning)
        solves = [
            vs.random_response(truck, vs.paper_road(), 25.0, suspension_friction=[F, F, 0.0]).friction_iterations
            for F in (500.0, 2000.0, 8000.0)
        ]
    assert all(s <= m for s, m in zip(solves, most)), solves


def test_friction_with_the_ride_weighting_adds_only_the_weighted_outputs():
    """The kept damping directions feed the ride weighting too (a regression: the CLI's friction path)."""
    truck = vs.load_vehicle(FILES / "truck_drawbar_trailer.toml")
    road = vs.paper_road()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.FrictionLinearisationWarning)
        plain = vs.random_response(truck, road, 20.0, suspension_friction=1500.0)
        weighted = vs.random_response(truck, road, 20.0, suspension_friction=1500.0, ride_weighting=True)
    assert weighted.rms["driver_acc_wk"] > 0.0
    np.testing.assert_array_equal(weighted.equivalent_damping, plain.equivalent_damping)
    for name in plain.names:  # one modal solve with more output rows: rounding only
        assert weighted.rms[name] == pytest.approx(plain.rms[name], rel=1e-12, abs=1e-300), name
