"""Sensitivities of three-dimensional vehicles on two-track roads (docs/model.md section 18)."""

import dataclasses
import pickle
import warnings

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss import friction as friction_module
from vehicle_ss.covariance import quiet_response
from vehicle_ss.twotrack import TwoTrackRoad, chrono_coherence

SPEED = 25.0
ROAD = TwoTrackRoad(vs.paper_road(), 0.6)
SIDES = ("left", "right")
# Fields whose common scaling scales the equations of motion (pitch plane and
# roll) and the static loads by one factor, leaving the motion unchanged.
SCALED_FIELDS = (
    "mass",
    "pitch_inertia",
    "roll_inertia",
    "unsprung_mass",
    "suspension_stiffness",
    "suspension_damping",
    "tyre_stiffness",
    "tyre_damping",
    "anti_roll_stiffness",
)


@pytest.fixture(scope="module")
def truck():
    return vs.tractor_semitrailer(roll=True)


@pytest.fixture(scope="module")
def table(truck):
    return vs.sensitivity(truck, ROAD, SPEED)


def values_of(vehicle, road, speed, outputs, method="exact"):
    """Rows of a Sensitivity from one random_response (the reference), per-wheel rows included."""
    r = quiet_response(vehicle, road, speed, method=method, ride_weighting=True)
    values = []
    for output in outputs:
        for kind, axle, wheel in (
            ("dlc_", r.dlc, r.wheel_dlc),
            ("lift_off_probability_", r.lift_off_probability, r.wheel_lift_off_probability),
        ):
            if output.startswith(kind):
                number, _, side = output[len(kind) :].partition("_")
                j = int(number) - 1
                values.append(float(wheel[j, SIDES.index(side)] if side else axle[j]))
                break
        else:
            if output == "vibration_total_value":
                awz, awx, awy = (r.rms[k] for k in ("driver_acc_wk", "driver_fore_aft_acc_wd", "driver_lat_acc_wd"))
                values.append(float(vs.vibration_total_value(awz, awx, weighted_lateral=awy)))
            elif output == "a8":
                values.append(vs.daily_exposure(r).a8)
            else:
                values.append(r.rms[output])
    return np.array(values)


def reference(vehicle, road, speed, parameter, value, outputs, method="exact", step=1e-3):
    """Central differences at h and h/2 with Richardson extrapolation on the whole random response.

    The relative step 1e-3 (at least 1e-3 m for a position) makes the
    truncation error ~ (1e-3)^4 and the rounding ~ 1e-12 / 1e-3 of each
    value: both far below the 1e-6 asked.
    """

    def at(x):
        if parameter == "speed":
            return values_of(vehicle, road, x, outputs, method)
        if parameter in ("gd0", "nc", "nh"):
            moved = dataclasses.replace(road, road=dataclasses.replace(road.road, **{parameter: x}))
            return values_of(vehicle, moved, speed, outputs, method)
        return values_of(vehicle.with_parameters({parameter: x}), road, speed, outputs, method)

    h = step * max(abs(value), 1.0 if parameter.endswith((".x", ".y")) else 0.0)
    wide = (at(value + h) - at(value - h)) / (2 * h)
    narrow = (at(value + h / 2) - at(value - h / 2)) / h
    return (4 * narrow - wide) / 3


def assert_agrees(s, vehicle, road, speed, parameters, method="exact", rtol=1e-6, repeats=1e-12, step=1e-3):
    outputs = [o for o in s.outputs if np.all(np.isfinite(s.derivative[s.outputs.index(o)]))]
    rows = [s.outputs.index(o) for o in outputs]
    # A lift-off probability Phi(-1/DLC) moves by d DLC / DLC^3 relative: its rounding is the DLC's so amplified.
    amplify = np.ones(len(outputs))
    for k, o in enumerate(outputs):
        if o.startswith("lift_off_probability_"):
            amplify[k] = 1.0 + s.values[s.outputs.index("dlc_" + o[len("lift_off_probability_") :])] ** -2
    for p in parameters:
        q = s.parameters.index(p)
        value = s.parameter_values[q]
        expected = reference(vehicle, road, speed, p, value, outputs, method, step)
        got = s.derivative[rows, q]
        # The reference's rounding: random_response repeats each value to
        # `repeats` (~1e-12 exact; ~1e-9 for the Pade system's Lyapunov
        # equation of ~200 states, measured from the spread of its references
        # over steps 3e-4 to 1e-2), divided by the step.
        noise = repeats / step * amplify * np.abs(s.values[rows]) / max(abs(value), 1.0)
        error = np.abs(got - expected)
        bad = error > rtol * np.abs(expected) + noise
        assert not bad.any(), (p, [(outputs[i], got[i], expected[i]) for i in np.flatnonzero(bad)][:5])


@pytest.mark.slow
def test_three_dimensional_preset_agrees_with_richardson(truck, table):
    # Roll-only, shared and per-wheel parameters, a position on the side, the road and the speed.
    parameters = (
        "tractor.roll_inertia",
        "trailer.cg_above_roll_axis",
        "axle_1.track",
        "axle_2.spring_track",
        "axle_3.anti_roll_stiffness",
        "axle_2.roll_inertia",
        "trailer.mass",
        "axle_1.tyre_stiffness",
        "hitch_1.rear_x",
        "driver_seat.y",
        "gd0",
        "nh",
        "speed",
    )
    assert_agrees(table, truck, ROAD, SPEED, parameters)


@pytest.mark.slow
@pytest.mark.parametrize("method", ["pade", "frequency"])
def test_three_dimensional_pade_and_frequency_agree_with_their_own_richardson(truck, method):
    parameters = ("axle_2.anti_roll_stiffness", "tractor.roll_inertia", "axle_1.track", "speed")
    s = vs.sensitivity(truck, ROAD, SPEED, method=method, parameters=parameters)
    # The Pade values repeat to ~1e-9 (the Lyapunov equation of ~200 states):
    # a larger step would lower that noise but not the truncation (at 1e-2 the
    # track's reached 1.6e-5, at 3e-3 a lift-off probability's 2e-6).
    assert_agrees(s, truck, ROAD, SPEED, parameters, method=method, repeats=1e-9 if method == "pade" else 1e-12)


def test_rows_are_the_responses_and_the_wheels(truck, table):
    r = vs.random_response(truck, ROAD, SPEED, ride_weighting=True)
    n = truck.n_axles
    assert table.outputs[: len(r.rms)] == tuple(r.rms)
    for j in range(n):
        for k, side in enumerate(SIDES):
            i = table.outputs.index(f"dlc_{j + 1}_{side}")
            assert table.values[i] == pytest.approx(r.wheel_dlc[j, k], rel=1e-12)
            i = table.outputs.index(f"lift_off_probability_{j + 1}_{side}")
            assert table.values[i] == pytest.approx(r.wheel_lift_off_probability[j, k], rel=1e-12)
    for name in ("load_transfer_1", "tractor_roll_acc_we", "driver_lat_acc_wd", "driver_acc_wk"):
        assert name in table.outputs
    # Friction per side is differentiated through its fixed point: a default column of every axle.
    assert all(f"axle_{j + 1}.suspension_friction" in table.parameters for j in range(n))


def test_scaling_identity_on_the_three_dimensional_preset(table):
    # Scaling every mass, inertia, stiffness and damping (pitch plane and roll)
    # scales the equations and leaves the motion unchanged: the elasticities sum
    # to 0 for every kinematic output, DLC, probability and load transfer, to 1
    # for every force; to 1e-9 of the largest term (the arrays' central
    # differences are exact to ~1e-10 of each term).
    columns = [q for q, p in enumerate(table.parameters) if p.partition(".")[2] in SCALED_FIELDS]
    checked = []
    for i, output in enumerate(table.outputs):
        if not (np.isfinite(table.values[i]) and table.values[i] > 0.0) or np.isnan(table.derivative[i]).any():
            continue
        terms = table.elasticity[i, columns]
        expected = 1.0 if output.startswith("tyre_force_") else 0.0
        assert abs(terms.sum() - expected) <= 1e-9 * max(np.abs(terms).max(), 1.0), output
        checked.append(output)
    assert len(checked) > 80
    # The load transfer (a ratio of forces), per-wheel DLC and lift-off and the ride rows among them.
    for name in ("load_transfer_1", "dlc_2_left", "lift_off_probability_3_right", "a8", "vibration_total_value"):
        assert name in checked


def test_gd0_elasticity_is_one_half_for_every_rms(table):
    q = table.parameters.index("gd0")
    rms_rows = [i for i, o in enumerate(table.outputs) if not o.startswith(("dlc_", "lift_off_"))]
    finite = [i for i in rms_rows if np.isfinite(table.elasticity[i, q])]
    assert len(finite) > 80
    # The RMS is proportional to sqrt(gd0) on both halves; the arrays' differences leave ~1e-10.
    assert np.allclose(table.elasticity[finite, q], 0.5, rtol=0.0, atol=1e-9)


def test_the_seat_side_position_cannot_move_a_tyre_force(table):
    q = table.parameters.index("driver_seat.y")
    for i, output in enumerate(table.outputs):
        if output.startswith("tyre_force_") and np.isfinite(table.values[i]):
            # Massless seat: zero but for the rounding of the arrays' differences
            # (~1e-13 of the force per metre).
            assert abs(table.derivative[i, q]) <= 1e-11 * table.values[i], output


def test_a_pitch_plane_vehicle_on_a_two_track_road_sees_the_half_sum():
    truck = vs.tractor_semitrailer()
    one = vs.sensitivity(truck, vs.paper_road(), SPEED)
    both = vs.sensitivity(truck, TwoTrackRoad(vs.paper_road(), 1.0), SPEED)
    assert both.parameters == one.parameters and both.outputs == one.outputs
    # Coherence 1: the half-sum profile is the road itself (the same filter arrays).
    assert np.allclose(both.derivative, one.derivative, rtol=1e-12, atol=0.0, equal_nan=True)


def test_a_one_track_road_is_coherence_one(truck):
    parameters = ("axle_1.track", "trailer.mass", "speed")
    one = vs.sensitivity(truck, vs.paper_road(), SPEED, parameters=parameters)
    both = vs.sensitivity(truck, TwoTrackRoad(vs.paper_road(), 1.0), SPEED, parameters=parameters)
    assert np.array_equal(np.isnan(one.derivative), np.isnan(both.derivative))
    assert np.allclose(both.derivative, one.derivative, rtol=1e-12, atol=0.0, equal_nan=True)


def test_fitted_coherence_differentiates_the_fitted_filters_and_not_the_frequency_method(truck):
    road = TwoTrackRoad(vs.paper_road(), chrono_coherence("C", 1.9))
    s = vs.sensitivity(truck, road, SPEED, parameters=("axle_1.track", "speed"))
    # The fitted filters' relative degree 2: the tyre force rates are infinite, the rest finite.
    finite = [o for i, o in enumerate(s.outputs) if np.isfinite(s.derivative[i]).all()]
    assert "tyre_force_1_left" in finite and not any(o.startswith("tyre_force_rate") for o in finite)
    # A fitted coherence's road parameters would differentiate the fit: only the speed is a column.
    assert "gd0" not in vs.sensitivity(truck, road, SPEED, outputs=("dlc_1",)).parameters
    with pytest.raises(NotImplementedError, match="frequency-dependent coherence"):
        vs.sensitivity(truck, road, SPEED, method="frequency")


@pytest.fixture
def tight_fixed_point(monkeypatch):
    """The per-side friction fixed point iterated to a relative change of 1e-14 (the issue's reference)."""
    solve = friction_module.solve_fixed_point
    # side_friction_fixed_point imports solve_fixed_point when called: the patched one.
    monkeypatch.setattr(
        friction_module, "solve_fixed_point", lambda *args, **kwargs: solve(*args, **{**kwargs, "tolerance": 1e-14})
    )


def rubbing(truck):
    """The 3-D preset with friction on two axles (the middle one friction-free)."""
    return truck.with_parameters({"axle_1.suspension_friction": 400.0, "axle_3.suspension_friction": 600.0})


FRICTION_PARAMETERS = (
    "axle_1.suspension_friction",
    "axle_3.suspension_friction",
    "axle_3.suspension_damping",
    "axle_1.suspension_stiffness",
    "trailer.roll_inertia",
    "axle_2.track",
    "axle_3.anti_roll_stiffness",
    "gd0",
    "speed",
)


@pytest.mark.slow
def test_derivatives_through_the_per_side_friction_fixed_point_agree_with_richardson(truck, tight_fixed_point):
    vehicle = rubbing(truck)
    r = quiet_response(vehicle, ROAD, SPEED, ride_weighting=True)
    # The friction takes a real share of the damping (so the fixed point matters): measured +10 % and +5 %.
    assert np.all(r.friction.equivalent_damping[[0, 2]] > 1.04 * np.array([12400.0, 30000.0]))
    s = vs.sensitivity(vehicle, ROAD, SPEED, parameters=FRICTION_PARAMETERS)
    assert_agrees(s, vehicle, ROAD, SPEED, FRICTION_PARAMETERS)


def test_friction_at_zero_on_a_three_dimensional_vehicle_is_the_one_sided_derivative(truck, tight_fixed_point):
    vehicle = rubbing(truck)
    rows = ["tyre_force_2_left", "susp_defl_rate_2_left", "driver_acc_wk"]
    s = vs.sensitivity(vehicle, ROAD, SPEED, outputs=rows, parameters=("axle_2.suspension_friction",))

    def at(force):
        with warnings.catch_warnings():  # a few newtons: deliberately below any real friction
            warnings.simplefilter("ignore", vs.PlausibilityWarning)
            return values_of(vehicle.with_parameters({"axle_2.suspension_friction": force}), ROAD, SPEED, rows)

    # Friction cannot go negative: one-sided differences at h, h/2, h/4 extrapolated
    # twice (error ~ h^3; h = 5 N is 0.02 % of the axle's equivalent damping times its rate).
    h, base = 5.0, at(0.0)
    slopes = [(at(h / k) - base) / (h / k) for k in (1, 2, 4)]
    expected = (8 * slopes[2] - 6 * slopes[1] + slopes[0]) / 3
    np.testing.assert_allclose(s.derivative[:, 0], expected, rtol=1e-6)
    assert np.all(np.isnan(s.elasticity[:, 0]))  # the parameter is zero


def test_scaling_identity_with_friction_per_side(truck):
    # Scaling every mass, inertia, stiffness, damping and friction force scales the
    # equivalent damping with them: the identity of the friction-free vehicle holds,
    # to 1e-9 of the largest term (the fixed point stops at 1e-12, the arrays'
    # differences leave ~1e-10: measured 1.7e-10).
    s = vs.sensitivity(rubbing(truck), ROAD, SPEED)
    fields = SCALED_FIELDS + ("suspension_friction",)
    # The friction-free axle's friction has no elasticity (its value is zero): it scales to zero anyway.
    columns = [q for q, p in enumerate(s.parameters) if p.partition(".")[2] in fields and s.parameter_values[q] != 0]
    checked = 0
    for i, output in enumerate(s.outputs):
        if not (np.isfinite(s.values[i]) and s.values[i] > 0.0) or np.isnan(s.derivative[i]).any():
            continue
        terms = s.elasticity[i, columns]
        expected = 1.0 if output.startswith("tyre_force_") else 0.0
        assert abs(terms.sum() - expected) <= 1e-9 * max(np.abs(terms).max(), 1.0), output
        checked += 1
    assert checked > 80


def test_result_pickles_and_ranks(table):
    again = pickle.loads(pickle.dumps(table))
    assert np.array_equal(again.derivative, table.derivative, equal_nan=True)
    ranked = table.ranked("load_transfer_2")
    assert {p for p, _ in ranked} == set(table.parameters)
    effects = np.abs([e for _, e in ranked])
    assert np.all(np.diff(effects) <= 0.0) and effects[0] > 0.0


def test_parameters_that_leave_the_state_matrices_alone(truck):
    # The track moves only the roll system, gd0 only the input: no Frechet derivative to form.
    s = vs.sensitivity(truck, ROAD, SPEED, parameters=("axle_1.track",))
    assert np.isfinite(s.derivative[s.outputs.index("tractor_roll_acc")]).all()
    assert s.derivative[s.outputs.index("tractor_pitch"), 0] == 0.0
    plane = vs.sensitivity(vs.tractor_semitrailer(), vs.paper_road(), SPEED, parameters=("gd0",))
    assert np.nanmax(np.abs(plane.elasticity - 0.5)[: len(plane.outputs) - 6]) < 1e-9


def test_a_locked_side_gives_nan_with_its_reason():
    # Both sides of axle 1 lock at 80 kN (docs/model.md section 27): the rigid limit has no derivative in what
    # holds it, so every derivative is NaN with the reason, as in the pitch plane (not an error from inside).
    road = vs.TwoTrackRoad(vs.paper_road(), 0.5, path_spacing=1.8)
    vehicle = vs.tractor_semitrailer("loaded", roll=True).with_parameters({"axle_1.suspension_friction": 80e3})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sens = vs.sensitivity(vehicle, road, 25.0, outputs=["tyre_force_1"])
    assert np.all(np.isnan(sens.derivative))
    assert any("locks the suspension of axle_1" in str(why) for why in sens.reasons.values())
