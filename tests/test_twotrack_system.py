"""A three-dimensional vehicle as a control.StateSpace with per-wheel road inputs (docs/model.md section 15)."""

import numpy as np
import pytest

import vehicle_ss as vs
from tests.test_twotrack import SPEED, finite, three_dimensional
from vehicle_ss.twotrack import TwoTrackRoad


@pytest.fixture(scope="module")
def truck3d():
    return three_dimensional()


def system_response(system, vehicle, road, **options):
    return vs.random_response(
        system,
        road,
        SPEED,
        axle_positions=vehicle.axle_positions,
        static_tyre_loads=vehicle.static_tyre_loads,
        **options,
    )


def test_pitch_plane_vehicle_system_keeps_its_inputs():
    system = vs.vehicle_system(vs.tractor_semitrailer())
    assert list(system.input_labels) == ["u1", "u2", "u3", "du1", "du2", "du3"]


def test_three_dimensional_vehicle_system_has_per_wheel_inputs(truck3d):
    system = vs.vehicle_system(truck3d)
    wheels = [f"u{j}_{side}" for j in (1, 2, 3) for side in ("left", "right")]
    assert list(system.input_labels) == wheels + ["d" + name for name in wheels]
    assert system.nstates == 12 + 8  # the pitch-plane state and the roll state (one roll group, three axles)
    assert {"tyre_force_2_left", "trailer_roll", "load_transfer_3", "driver_lat_acc"} <= set(system.output_labels)
    with pytest.raises(NotImplementedError, match="actuators"):
        vs.vehicle_system(truck3d, actuators=True)


@pytest.mark.parametrize("road", [TwoTrackRoad(vs.paper_road(), 0.4), vs.paper_road()], ids=["gamma=0.4", "one track"])
@pytest.mark.parametrize("method", ["exact", "frequency"])
def test_system_agrees_with_the_vehicle(truck3d, road, method):
    own = vs.random_response(truck3d, road, SPEED, method=method)
    system = system_response(vs.vehicle_system(truck3d), truck3d, road, method=method)
    assert isinstance(system, vs.TwoTrackResponse)
    assert set(system.names) == set(own.names)
    assert set(system.infinite_variance) == set(own.infinite_variance)
    for name in finite(own):
        # The same systems solved with the other one's states alongside (uncontrollable there): rounding only.
        assert system.variance(name) == pytest.approx(own.variance(name), rel=1e-10, abs=1e-300), name
    np.testing.assert_allclose(system.wheel_dlc, own.wheel_dlc, rtol=1e-10)
    np.testing.assert_allclose(system.dlc, own.dlc, rtol=1e-10)


def test_system_with_half_its_wheel_inputs_is_refused(truck3d):
    import control

    system = vs.vehicle_system(truck3d)
    keep = [k for k, name in enumerate(system.input_labels) if not name.endswith("right")]
    part = control.ss(
        system.A, system.B[:, keep], system.C, system.D[:, keep], inputs=[system.input_labels[k] for k in keep]
    )
    with pytest.raises(ValueError, match="u1_right"):
        vs.random_response(part, vs.paper_road(), SPEED, axle_positions=truck3d.axle_positions)


def test_frequency_response_from_each_wheel_path(truck3d):
    f = np.linspace(0.2, 20.0, 40)
    both = vs.frequency_response(truck3d, f, SPEED)
    plane = vs.frequency_response(vs.tractor_semitrailer(), f, SPEED)
    # Identical paths: the pitch-plane responses, no roll (rounding only).
    np.testing.assert_allclose(both["tyre_force_2"], plane["tyre_force_2"], rtol=1e-12)
    assert np.all(both["trailer_roll"] == 0.0)
    left = vs.frequency_response(truck3d, f, SPEED, input="left")
    right = vs.frequency_response(truck3d, f, SPEED, input="right")
    # Linearity: the two paths add up to the road; a symmetric vehicle rolls oppositely on each.
    np.testing.assert_allclose(left["tyre_force_2_left"] + right["tyre_force_2_left"], both["tyre_force_2_left"])
    np.testing.assert_allclose(left["trailer_roll"], -right["trailer_roll"], rtol=1e-12)
    assert np.abs(left["trailer_roll"]).max() > 0.0
    np.testing.assert_allclose(left["tyre_force_2_left"], right["tyre_force_2_right"], rtol=1e-12)
    system = vs.frequency_response(
        vs.vehicle_system(truck3d), f, SPEED, input="left", axle_positions=truck3d.axle_positions
    )
    np.testing.assert_allclose(system["load_transfer_1"], left["load_transfer_1"], rtol=1e-12)


def test_frequency_response_from_one_wheel_input(truck3d):
    f = np.array([0.0, 1.0, 10.0])
    one = vs.frequency_response(truck3d, f, SPEED, input="u2_left")
    # A steady rise under one wheel compresses its tyre (compression positive) and lifts the left side.
    assert one["tyre_force_2_left"][0].real > 0.0
    assert one["trailer_roll"][0].real > 0.0  # the left side rises: positive roll
    with pytest.raises(ValueError, match="u2_left"):
        vs.frequency_response(truck3d, f, SPEED, input="u2")
    with pytest.raises(ValueError, match="two wheel paths"):
        vs.frequency_response(vs.tractor_semitrailer(), f, SPEED, input="left")


@pytest.mark.slow  # ten panels drawn: over 0.25 s
def test_mode_shapes_of_a_three_dimensional_vehicle():
    import matplotlib

    matplotlib.use("Agg")
    truck = vs.tractor_semitrailer("loaded", roll=True)
    mode_set = vs.modes(truck)
    figure = vs.plot_mode_shapes(truck, mode_set, scale=0.5)
    texts = [t.get_text() for legend in figure.legends for t in legend.get_texts()]
    assert "bodies, left side, in the mode" in texts and "axles, right side, in the mode" in texts
    panels = [ax for ax in figure.axes if ax.get_visible()]
    assert len(panels) == len(mode_set)
    k = mode_set.names.index("trailer roll")
    assert "roll" in panels[k].get_title() and "[m]" in panels[k].get_ylabel()
    lines = {line.get_label(): line for line in panels[k].get_lines()}
    left = np.asarray(lines["bodies, left side, in the mode"].get_ydata()) - 1.0
    right = np.asarray(lines["bodies, right side, in the mode"].get_ydata()) - 1.0
    # The body roll mode's largest drawn displacement is a body's edge: exactly the scale, the sides opposite.
    assert np.max(np.abs(left)) == pytest.approx(0.5, rel=1e-12)
    np.testing.assert_array_equal(left, -right)
    pitch = mode_set.names.index("trailer pitch")
    assert "roll" not in panels[pitch].get_title()


@pytest.mark.parametrize("friction_velocity", [None, 0.01], ids=["Coulomb", "tanh"])
def test_friction_per_side_on_identical_paths_is_the_pitch_plane_friction(truck3d, friction_velocity):
    plane = vs.random_response(
        vs.tractor_semitrailer(),
        vs.paper_road(),
        SPEED,
        suspension_friction=1500.0,
        friction_velocity=friction_velocity,
    )
    both = vs.random_response(
        truck3d,
        TwoTrackRoad(vs.paper_road(), 1.0),
        SPEED,
        suspension_friction=1500.0,
        friction_velocity=friction_velocity,
    )
    # The same fixed point of the same rates, the 3-D one converged to 1e-12 (the pitch plane's to 1e-10, whose
    # RMS move far less than the damping): measured 4e-13.
    np.testing.assert_allclose(both.equivalent_damping, plane.equivalent_damping, rtol=1e-10)
    for name in finite(plane):
        assert both.variance(name) == pytest.approx(plane.variance(name), rel=1e-10, abs=1e-300), name
    assert both.rms["trailer_roll"] == 0.0
    assert np.all(both.suspension_friction == 1500.0) and both.friction_iterations > 1


def test_friction_per_side_takes_the_roll_part_of_each_side_s_rate(truck3d):
    road = TwoTrackRoad(vs.paper_road(), 0.3)
    r = vs.random_response(truck3d, road, SPEED, suspension_friction=1500.0)
    # The fixed point: k_j = sqrt(2/pi) F_j / sigma_side, sigma_side the side's deflection rate (both parts).
    extra = r.equivalent_damping - np.array([a.suspension_damping for a in truck3d.axles])
    side = np.array([r.rms[f"susp_defl_rate_{j}_left"] for j in (1, 2, 3)])
    np.testing.assert_allclose(extra, np.sqrt(2 / np.pi) * 1500.0 / side, rtol=1e-11)  # the 1e-12 stop, with margin
    # Roll adds to each side's rate: the side's rate exceeds the axle's pitch-plane one.
    assert np.all(side > np.array([r.rms[f"susp_defl_rate_{j}"] for j in (1, 2, 3)]))
    # The result's vehicle is the one analysed, with its friction.
    assert r.vehicle is truck3d


@pytest.mark.slow  # over 0.25 s (0.9 s): two frequency integrations with the coherence applied at every node
def test_exact_on_fitted_filters_against_the_frequency_method_with_the_coherence_applied_directly():
    from vehicle_ss import _augmented, _engine
    from vehicle_ss.systems import LinearModel, linear_model
    from vehicle_ss.twotrack import DIRECT_COHERENCE_LIMIT, chrono_coherence, coherence_remainder_covariance

    truck = vs.tractor_semitrailer("loaded", roll=True)
    road = TwoTrackRoad(vs.paper_road(), chrono_coherence("C", 1.83), path_spacing=1.83)
    exact = vs.random_response(truck, road, SPEED)
    direct = vs.random_response(truck, road, SPEED, method="frequency")
    # The bound: frequency integration of |H|^2 |S_fitted - S_target| over the band the direct method applies
    # the coherence in, each half on its own system (the pitch-plane one for the half-sum).
    n_top = DIRECT_COHERENCE_LIMIT * road.n_range[1]
    path = road.path_road
    bound = {}
    for model, half, sign in (
        (linear_model(truck), road.half_sum, 1.0),
        (LinearModel(*_roll_model_fields(truck)), road.half_difference, -1.0),
    ):

        def gap(n, half=half, sign=sign):
            target = (1.0 + sign * road.coherence_at(n)) / 2.0
            return np.where(n < n_top, np.abs(half.spatial_psd(n) / path.spatial_psd(n) - target), 0.0)

        aug, names = _engine.augmented_system(model.arrays, path, SPEED, model.axle_positions)
        finite_rows = [k for k, bad in enumerate(_augmented.infinite_rows(aug)) if not bad]
        cov = coherence_remainder_covariance(aug.select(finite_rows), SPEED, gap, n_top)
        bound[sign] = dict(zip([names[k] for k in finite_rows], np.diag(cov)))
    for name in ("trailer_roll", "driver_lat_acc", "load_transfer_3", "tyre_force_2", "trailer_acc"):
        assert abs(exact.rms[name] / direct.rms[name] - 1.0) < 0.03, name
        allowed = bound[1.0].get(name, 0.0) + bound[-1.0].get(name, 0.0)
        # Bound plus the integration's own accuracy (1e-8 of the variance, as for a constant coherence).
        assert abs(exact.variance(name) - direct.variance(name)) <= allowed + 1e-8 * direct.variance(name), name


def _roll_model_fields(truck):
    from vehicle_ss.twotrack import roll_matrices

    return roll_matrices(truck), np.asarray(truck.axle_positions), None, "roll", None, truck
