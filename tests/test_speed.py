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


def _engine_response(truck, road, speed, ride_weighting):
    """What response_of_model built before its exact shortcut: the engine's general one-design solve."""
    model = linear_model(truck)
    return _engine.solve(
        _engine.single_design(model, with_mechanics=False),
        road,
        np.array([speed]),
        ride_weighting=ride_weighting,
        full_covariance=True,
    )


@pytest.mark.parametrize(
    "build, road, ride_weighting",
    [
        (lambda: vs.tractor_semitrailer(), vs.paper_road(), False),
        (lambda: vs.tractor_semitrailer("unloaded"), vs.FirstOrderRoad(vs.iso8608("B"), 0.05), True),
        (lambda: vs.tractor_semitrailer(cab=True), vs.paper_road(), True),
    ],
)
def test_the_exact_shortcut_gives_the_engines_numbers(build, road, ride_weighting):
    """random_response's exact path is the engine's general solve, bitwise, with read-only picklable parts."""
    import pickle

    truck = build()
    speed = vs.kmh(77.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.InfiniteVarianceWarning)
        response = vs.random_response(truck, road, speed, ride_weighting=ride_weighting)
    solution = _engine_response(truck, road, speed, ride_weighting)
    assert response.names == tuple(solution.names)
    np.testing.assert_array_equal([response.rms[name] for name in response.names], np.sqrt(solution.variance[0, 0]))
    np.testing.assert_array_equal(response.covariance, solution.covariance)
    assert response.covariance_names == tuple(solution.names[i] for i in solution.finite_rows)
    assert dict(response.infinite_variance) == solution.causes
    np.testing.assert_array_equal(response.equivalent_damping, solution.equivalent_damping[0, 0])
    assert response.friction_iterations == 0 and type(response.friction_iterations) is int
    assert all(type(response.rms[name]) is float for name in response.names)
    for array in (response.covariance, response.dlc, response.equivalent_damping, response.locked):
        assert not array.flags.writeable
    copy = pickle.loads(pickle.dumps(response))
    np.testing.assert_array_equal(copy.covariance, response.covariance)
    assert dict(copy.rms) == dict(response.rms)


@pytest.mark.parametrize("build", [lambda: vs.tractor_semitrailer(cab=True), lambda: _linked_air_truck()])
def test_a_batch_assembles_as_its_designs_do(build):
    """The vectorised assembly of a batch of designs equals each design's own assembly, bitwise."""
    from vehicle_ss.statespace import state_space_arrays

    truck = build()
    body_names = [body.name for body in truck.bodies]
    mech = _mechanics(truck, 3)
    scale = np.array([1.0, 0.5, 2.0])
    mech = mech._replace(
        damping=mech.damping * scale[:, None, None],
        tyre_stiffness=mech.tyre_stiffness * scale[:, None],
        tyre_damping=mech.tyre_damping + 100.0 * scale[:, None],
    )
    batch = state_space_arrays(mech, body_names)
    for k in range(3):
        one = state_space_arrays(mech.map(lambda v, k=k: np.asarray(v)[k]), body_names)
        assert one.output_names == batch.output_names
        for name in ("A", "B_u", "B_du", "C", "D_u", "D_du"):
            np.testing.assert_array_equal(getattr(batch, name)[k], getattr(one, name))


def _linked_air_truck():
    """A steer axle and a linked-air tandem: internal states, grouped outputs (docs/model.md sections 21, 25)."""
    from tests.test_linked_air import truck

    return truck(2)
