"""Exact sensitivities: against Richardson-extrapolated central differences, and the scaling identities."""

import dataclasses
import os
import pathlib
import pickle
import warnings

import numpy as np
import pytest
from helpers import quiet_response
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import vehicle_ss as vs
from vehicle_ss import friction as friction_module
from vehicle_ss.sensitivity import sensitivity

ROAD = vs.paper_road()

# Fields whose common scaling scales the equations of motion (and the static
# loads) by one factor and leaves the motion unchanged (tests 2 and 3).
SCALED_FIELDS = (
    "mass",
    "pitch_inertia",
    "unsprung_mass",
    "suspension_stiffness",
    "suspension_damping",
    "tyre_stiffness",
    "tyre_damping",
)
FORCES = ("tyre_force_",)
POSITIONS = ("x", "front_x", "rear_x", "front_height", "rear_height", "height")


def values_of(vehicle, road, speed, outputs, method="exact", friction_velocity=None):
    """Rows of a Sensitivity from one random_response (the reference)."""
    r = quiet_response(
        vehicle,
        road,
        speed,
        method=method,
        ride_weighting=vehicle.driver_seat is not None,
        friction_velocity=friction_velocity,
    )
    values = []
    for output in outputs:
        for kind, array in (("dlc_", r.dlc), ("lift_off_probability_", r.lift_off_probability)):
            if output.startswith(kind):
                values.append(float(array[int(output[len(kind) :]) - 1]))
                break
        else:
            values.append(r.rms[output])
    return np.array(values)


def reference(vehicle, road, speed, parameter, value, outputs, method="exact", friction_velocity=None, step=1e-3):
    """Central differences at h and h/2 with Richardson extrapolation on the whole random response.

    The relative step 1e-3 makes the truncation error ~ (1e-3)^4 and the
    rounding ~ 1e-16 / 1e-3: both far below the 1e-6 the tests ask.
    """

    def at(x):
        if parameter == "speed":
            return values_of(vehicle, road, x, outputs, method, friction_velocity)
        if parameter in ("gd0", "nc", "nh"):
            moved = dataclasses.replace(road, **{parameter: x})
            return values_of(vehicle, moved, speed, outputs, method, friction_velocity)
        return values_of(vehicle.with_parameters({parameter: x}), road, speed, outputs, method, friction_velocity)

    if value == 0.0 and parameter.partition(".")[2] not in POSITIONS:
        # A damping at zero cannot go negative: one-sided differences at h and
        # h/2, extrapolated (error ~ h^2 = 1e-8 of the derivative at h = 1e-4).
        h = 1e-4
        base = at(0.0)
        return 2 * (at(h / 2) - base) / (h / 2) - (at(h) - base) / h
    h = step * (abs(value) if value != 0.0 else 1.0)
    wide = (at(value + h) - at(value - h)) / (2 * h)
    narrow = (at(value + h / 2) - at(value - h / 2)) / h
    return (4 * narrow - wide) / 3


def assert_agrees(
    s, vehicle, road, speed, parameters, outputs, method="exact", rtol=1e-6, friction_velocity=None, step=1e-3
):
    for p in parameters:
        q = s.parameters.index(p)
        if s.parameter_values[q] == 0.0 and p.partition(".")[2] not in POSITIONS:
            continue  # a damping at zero: see test_zero_tyre_damping
        value = s.parameter_values[q]
        expected = reference(vehicle, road, speed, p, value, outputs, method, friction_velocity, step)
        got = np.array([s.derivative[s.outputs.index(o), q] for o in outputs])
        # Relative to the largest derivative of the row set (a derivative that is
        # zero by symmetry has no relative scale of its own).
        scale = np.max(np.abs(expected)) + 1e-300
        # The reference's own rounding: random_response repeats to ~1e-12 of
        # each value, divided by its step (a zero derivative reads ~1e-6 N/m).
        noise = (
            1e-11
            * np.array([abs(s.values[s.outputs.index(o)]) for o in outputs])
            / (step * (abs(s.parameter_values[q]) or 1.0))
        )
        error = np.abs(got - expected)
        assert np.all(error <= rtol * np.abs(expected) + rtol * scale + noise), (p, got, expected)


def quarter(ms, ks, cs):
    return vs.QuarterCarParameters(ms, 45.0, ks, cs, 2e5, 0.0).build()


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    ms=st.floats(250.0, 600.0),
    ks=st.floats(1.5e4, 4e4),
    cs=st.floats(800.0, 3000.0),
    speed=st.floats(10.0, 30.0),
)
def test_quarter_car_derivatives_agree_with_richardson(ms, ks, cs, speed):
    car = quarter(ms, ks, cs)
    s = sensitivity(car, ROAD, speed)
    outputs = ["tyre_force_1", "body_acc", "susp_defl_1", "dlc_1", "lift_off_probability_1"]
    assert_agrees(s, car, ROAD, speed, s.parameters, outputs)


def half():
    return vs.half_car(1200.0, 2100.0, 1.1, 1.5, 40.0, 45.0, 2.2e4, 2.0e4, 1500.0, 1400.0, 2e5, 2e5, seat_x=0.3)


@pytest.mark.slow
def test_half_car_derivatives_agree_with_richardson_exact_and_pade():
    car = half()
    outputs = ["tyre_force_2", "driver_acc", "driver_acc_wk", "susp_defl_1", "dlc_1", "lift_off_probability_2"]
    for method in ("exact", "pade"):
        s = sensitivity(car, ROAD, 20.0, method=method)
        # The Pade reference solves a dense Lyapunov equation of about 200 states: its
        # rounding (~1e-12 of a value on one BLAS thread) over the step 1e-3 left up to
        # 2e-6 (nc, nh); a step of 1e-2 leaves at most 3e-7 (measured), its truncation
        # (1e-2)^4 below that. Threaded BLAS changes that rounding to 2.7e-8 of a value
        # (measured against one thread), 3e-6 over the step: 1e-4 there.
        one_thread = os.environ.get("OPENBLAS_NUM_THREADS") == "1"
        rtol = 1e-6 if method == "exact" or one_thread else 1e-4
        step = 1e-3 if method == "exact" else 1e-2
        assert_agrees(s, car, ROAD, 20.0, s.parameters, outputs, method=method, rtol=rtol, step=step)


def test_half_car_a_few_derivatives_agree():
    car = half()
    s = sensitivity(car, ROAD, 20.0)
    assert_agrees(
        s, car, ROAD, 20.0, ["body.mass", "axle_1.x", "driver_seat.x", "speed", "nc"], ["tyre_force_2", "driver_acc_wk"]
    )


@pytest.mark.slow
def test_tractor_semitrailer_derivatives_agree_for_a_few_parameters():
    truck = vs.tractor_semitrailer("unloaded")
    parameters = ["axle_2.suspension_damping", "trailer.mass", "axle_3.x", "hitch_1.rear_height", "speed", "nh"]
    s = sensitivity(truck, ROAD, 25.0, parameters=parameters)
    assert_agrees(s, truck, ROAD, 25.0, parameters, ["tyre_force_3", "driver_acc", "dlc_2", "trailer_pitch"])


def elasticity_sum(s, output, fields=SCALED_FIELDS):
    """Sum over the scaled fields of d ln(value) / d ln(p), zero-valued parameters included (they add 0)."""
    i = s.outputs.index(output)
    total, largest = 0.0, 0.0
    for q, p in enumerate(s.parameters):
        if p.partition(".")[2] in fields:
            term = s.derivative[i, q] * s.parameter_values[q] / s.values[i]
            total += term
            largest = max(largest, abs(term))
    return total, largest


@pytest.mark.parametrize("vehicle", [half(), vs.tractor_semitrailer("loaded")], ids=["half car", "truck"])
def test_scaling_identity_of_elasticities(vehicle):
    s = sensitivity(vehicle, ROAD, 22.0)
    checked = 0
    for output in s.outputs:
        i = s.outputs.index(output)
        if not (np.isfinite(s.values[i]) and s.values[i] > 0.0) or np.isnan(s.derivative[i]).any():
            continue
        total, largest = elasticity_sum(s, output)
        expected = 1.0 if output.startswith(FORCES) else 0.0
        # The identity, to 1e-9 of the largest term (exact arithmetic gives it to rounding).
        assert abs(total - expected) <= 1e-9 * max(largest, 1.0), (output, total)
        checked += 1
    assert checked > 20


def test_elasticity_with_respect_to_gd0_is_one_half():
    s = sensitivity(vs.tractor_semitrailer(), ROAD, 25.0, parameters=["gd0", "axle_1.tyre_stiffness"])
    q = s.parameters.index("gd0")
    rms_rows = [i for i, o in enumerate(s.outputs) if not o.startswith(("dlc_", "lift_off"))]
    finite = [i for i in rms_rows if np.isfinite(s.values[i]) and s.values[i] > 0.0]
    # RMS is proportional to sqrt(gd0): the elasticity is 1/2 to rounding.
    # The arrays' derivative in gd0 (B ~ sqrt(gd0)) is a difference: 1e-9, the issue's tolerance.
    np.testing.assert_allclose(s.elasticity[finite, q], 0.5, rtol=1e-9)
    dlc = [s.outputs.index(f"dlc_{j}") for j in (1, 2, 3)]
    np.testing.assert_allclose(s.elasticity[dlc, q], 0.5, rtol=1e-9)


def test_seat_position_does_not_move_a_tyre_force():
    s = sensitivity(vs.tractor_semitrailer(), ROAD, 25.0, parameters=["driver_seat.x", "driver_seat.height"])
    for j in (1, 2, 3):
        i = s.outputs.index(f"tyre_force_{j}")
        # Zero in exact arithmetic; the Schur basis mixes the seat's weighting
        # states with the vehicle's, so rounding leaves ~1e-15 of the RMS per m.
        assert np.all(np.abs(s.derivative[i]) <= 1e-11 * s.values[i])
    i = s.outputs.index("driver_acc")
    assert abs(s.derivative[i, 0]) > 1e-3 * s.values[i]


def test_result_pickles_ranks_and_serialises():
    s = sensitivity(half(), ROAD, 20.0)
    again = pickle.loads(pickle.dumps(s))
    assert again.parameters == s.parameters and np.array_equal(again.derivative, s.derivative, equal_nan=True)
    assert not s.derivative.flags.writeable
    ranked = s.ranked("dlc_1")
    effects = [abs(e) for _, e in ranked if not np.isnan(e)]
    assert effects == sorted(effects, reverse=True) and len(ranked) == len(s.parameters)
    record = s.to_dict()
    assert record["parameters"] == list(s.parameters)
    # A zero parameter (tyre damping) has a derivative but no elasticity, with its reason.
    q = s.parameters.index("axle_1.tyre_damping")
    assert np.isfinite(s.derivative[0, q]) and np.isnan(s.elasticity[0, q])
    assert "zero" in s.reasons[(s.outputs[0], "axle_1.tyre_damping")]
    assert record["elasticity"][0][q] is None


def test_infinite_output_has_nan_with_reason():
    car = vs.QuarterCarParameters(400.0, 45.0, 2e4, 1500.0, 2e5, 100.0).build()
    road = vs.FirstOrderRoad(vs.iso8608("B"), nc=0.02)
    s = sensitivity(car, road, 20.0, parameters=["body.mass", "gd0", "nc", "speed"])
    i = s.outputs.index("tyre_force_1")
    assert np.all(np.isnan(s.derivative[i])) and "infinite" in s.reasons[("tyre_force_1", "gd0")]
    assert "nh" not in s.parameters


def test_bad_and_unsupported_inputs():
    car = half()
    with pytest.raises(ValueError, match="unknown parameter 'body.masss'"):
        sensitivity(car, ROAD, 20.0, parameters=["body.masss"])
    with pytest.raises(ValueError, match="unknown output"):
        sensitivity(car, ROAD, 20.0, outputs=["nothing"])
    with pytest.raises(ValueError, match="method must be one of"):
        sensitivity(car, ROAD, 20.0, method="magic")
    with pytest.raises(NotImplementedError, match="contact length"):
        sensitivity(car, ROAD, 20.0, parameters=["axle_1.contact_length"])
    with pytest.raises(ValueError, match="friction_velocity"):
        sensitivity(car, ROAD, 20.0, friction_velocity=-1.0)
    with pytest.raises(ValueError, match="speed"):
        sensitivity(car, ROAD, -1.0)


@pytest.fixture
def tight_fixed_point(monkeypatch):
    """The friction fixed point iterated to a relative change of 1e-14 (the issue's reference), not 1e-10."""
    solve = friction_module.solve_fixed_point
    tolerance = {"value": 1e-14}  # a test may loosen it (the Pade solve's own rounding)
    monkeypatch.setattr(
        friction_module,
        "solve_fixed_point",
        lambda *args, **kwargs: solve(*args, **{**kwargs, "tolerance": tolerance["value"]}),
    )
    return tolerance


FRICTION_PARAMETERS = [
    "axle_1.suspension_friction",
    "axle_2.suspension_friction",
    "axle_1.suspension_damping",
    "axle_2.suspension_damping",
    "axle_2.suspension_stiffness",
    "body.mass",
    "axle_1.x",
    "speed",
    "gd0",
]
FRICTION_OUTPUTS = ["tyre_force_1", "driver_acc_wk", "susp_defl_rate_2", "dlc_2", "lift_off_probability_1"]


def half_with_friction():
    return half().with_parameters({"axle_1.suspension_friction": 150.0, "axle_2.suspension_friction": 250.0})


# The friction is large here on purpose (42 % of the equivalent damping), beyond the linearisation's
# measured range: the derivative of the linearised response is checked, not its accuracy.
@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::vehicle_ss.FrictionLinearisationWarning")
@pytest.mark.parametrize("friction_velocity", [None, 0.02], ids=["coulomb", "smoothed"])
def test_derivatives_through_the_friction_fixed_point_agree_with_richardson(tight_fixed_point, friction_velocity):
    car = half_with_friction()
    s = sensitivity(car, ROAD, 20.0, parameters=FRICTION_PARAMETERS, friction_velocity=friction_velocity)
    r = quiet_response(car, ROAD, 20.0, ride_weighting=True, friction_velocity=friction_velocity)
    # The friction takes a real share of the damping here (so the fixed point matters).
    assert np.all(r.friction.equivalent_damping > 1.1 * np.array([1500.0, 1400.0]))
    assert_agrees(
        s, car, ROAD, 20.0, FRICTION_PARAMETERS, FRICTION_OUTPUTS, friction_velocity=friction_velocity, rtol=1e-6
    )


def test_derivative_with_respect_to_friction_at_zero_is_the_one_sided_one(tight_fixed_point):
    car = half_with_friction().with_parameters({"axle_2.suspension_friction": 0.0})
    s = sensitivity(car, ROAD, 20.0, parameters=["axle_2.suspension_friction"])
    rows = ["tyre_force_2", "driver_acc", "dlc_2"]

    def at(force):
        with warnings.catch_warnings():  # a few newtons: deliberately below any real friction
            warnings.simplefilter("ignore", vs.PlausibilityWarning)
            return values_of(car.with_parameters({"axle_2.suspension_friction": force}), ROAD, 20.0, rows)

    # Friction cannot go negative: one-sided differences at h, h/2, h/4 extrapolated
    # twice (error ~ h^3: measured 1.5e-8 at h = 5 N, 1e-6 at 20 N, 8e-6 at 40 N).
    h, base = 5.0, at(0.0)
    slopes = [(at(h / k) - base) / (h / k) for k in (1, 2, 4)]
    expected = (8 * slopes[2] - 6 * slopes[1] + slopes[0]) / 3
    got = s.derivative[[s.outputs.index(o) for o in rows], 0]
    np.testing.assert_allclose(got, expected, rtol=1e-6)
    assert np.all(np.isnan(s.elasticity[:, 0]))  # the parameter is zero


def test_scaling_identity_with_friction():
    s = sensitivity(half_with_friction(), ROAD, 22.0)
    checked = 0
    # An output the half car cannot excite (driver_fore_aft_acc_wd) is zero up to the eigendecomposition's
    # rounding (1.2e-9 m/s^2 against RMS of order 1): its elasticities are rounding, not an identity to check.
    # Every excited output's RMS is far above 1e-7 in SI units (the smallest here 2.6e-3).
    floor = 1e-7
    for i, output in enumerate(s.outputs):
        if not (np.isfinite(s.values[i]) and s.values[i] > floor) or np.isnan(s.derivative[i]).any():
            continue
        total, largest = elasticity_sum(s, output, SCALED_FIELDS + ("suspension_friction",))
        expected = 1.0 if output.startswith(FORCES) else 0.0
        # Scaling every mass, stiffness, damping and friction force scales the
        # equivalent damping with them; the fixed point is converged to 1e-10,
        # which is the error left in the identity (the issue asks 1e-9).
        assert abs(total - expected) <= 1e-9 * max(largest, 1.0), (output, total)
        checked += 1
    assert checked > 15


def test_a_locked_suspension_gives_nan_with_its_reason():
    # 64 kN on the loaded tractor's front axle locks it (tests/test_friction.py).
    truck = vs.tractor_semitrailer("loaded", fs1=64e3)
    s = sensitivity(truck, ROAD, 25.0, parameters=["trailer.mass", "speed"])
    assert np.all(np.isnan(s.derivative)) and np.all(np.isfinite(s.values[:3]))
    assert "locks the suspension of axle_1" in s.reasons[("tyre_force_2", "speed")]


@pytest.mark.slow
def test_frequency_method_derivatives_agree_with_its_own_richardson():
    car = half()
    s = sensitivity(car, ROAD, 20.0, method="frequency")
    exact = sensitivity(car, ROAD, 20.0)
    # The values are the quadrature's: within 1e-12 of the exact method's (measured 8e-14);
    # a lift-off probability Phi(-1/DLC) multiplies a DLC's relative error by 1/DLC^2 (~70 here).
    rms = np.array([not o.startswith("lift_off") for o in s.outputs])
    finite = np.isfinite(exact.values) & (exact.values > 0.0) & rms
    np.testing.assert_allclose(s.values[finite], exact.values[finite], rtol=1e-12)
    # The reference differentiates the frequency method's own random_response
    # (measured 7e-11 to 2e-10 from these derivatives).
    parameters = ["axle_1.suspension_damping", "body.pitch_inertia", "axle_2.x", "speed", "nh"]
    assert_agrees(s, car, ROAD, 20.0, parameters, ["tyre_force_1", "driver_acc_wk", "dlc_2"], method="frequency")


def system_arrays(vehicle):
    system = vs.vehicle_system(vehicle)
    return [np.asarray(getattr(system, name), dtype=float) for name in "ABCD"]


def test_a_system_with_its_array_derivatives_matches_the_vehicle():
    car = half()
    m, h = 1200.0, 1.2
    # The system's arrays' derivative in the body mass: they are rational in it, so
    # Richardson at a relative step of 1e-3 leaves ~1e-12 of them.
    at = [system_arrays(car.with_parameters({"body.mass": x})) for x in (m + h, m - h, m + h / 2, m - h / 2)]
    d = tuple((4 * (a2 - b2) / h - (a1 - b1) / (2 * h)) / 3 for a1, b1, a2, b2 in zip(*at))
    kwargs = {"axle_positions": car.axle_positions, "static_tyre_loads": car.static_tyre_loads}
    s = sensitivity(vs.vehicle_system(car), ROAD, 20.0, parameters={"body mass": d}, **kwargs)
    assert s.parameters == ("body mass", "gd0", "nc", "nh", "speed")
    v = sensitivity(car, ROAD, 20.0, parameters=["body.mass", "speed", "gd0"])
    for output in ("tyre_force_1", "driver_acc", "susp_defl_2", "axle_1_acc"):
        got = s.derivative[s.outputs.index(output), [0, 4, 1]]
        # The same linear model: the same derivatives but for the arrays' differences (~1e-10).
        np.testing.assert_allclose(got, v.derivative[v.outputs.index(output)], rtol=1e-8)
    # The system's static loads stay as given: its DLC moves by the force alone.
    i = s.outputs.index("dlc_1")
    assert s.derivative[i, 0] == pytest.approx(
        s.derivative[s.outputs.index("tyre_force_1"), 0] / car.static_tyre_loads[0]
    )
    assert np.isnan(s.elasticity[0, 0]) and "no value" in s.reasons[("tyre_force_1", "body mass")]
    assert s.elasticity[0, 1] == pytest.approx(0.5, rel=1e-9)


def test_a_system_direction_agrees_with_richardson_on_the_moved_system():
    import control

    car = half()
    system = vs.vehicle_system(car)
    A, B, C, D = system_arrays(car)
    rng = np.random.default_rng(26)
    # A direction of the arrays that no vehicle parameter gives: each entry of the
    # dampings' block and of the first input column moved by its own random share.
    k = A.shape[0] // 2
    dA = np.zeros_like(A)
    dA[k:, k:] = A[k:, k:] * rng.normal(size=(k, k))
    dB = np.zeros_like(B)
    dB[:, 0] = B[:, 0] * rng.normal(size=B.shape[0])
    dC, dD = np.zeros_like(C), np.zeros_like(D)
    labels = {"inputs": system.input_labels, "outputs": system.output_labels, "states": system.state_labels}
    kwargs = {"axle_positions": car.axle_positions}
    s = sensitivity(system, ROAD, 20.0, parameters={"q": (dA, dB, dC, dD)}, method="pade", **kwargs)
    rows = ["tyre_force_1", "driver_acc", "susp_defl_rate_2"]

    def at(t):
        moved = control.ss(A + t * dA, B + t * dB, C, D, **labels)
        r = quiet_response(moved, ROAD, 20.0, method="pade", **kwargs)
        return np.array([r.rms[o] for o in rows])

    # Each entry moves by ~1e-3 of itself at h: truncation ~1e-12, rounding ~1e-12 / 1e-3.
    h = 1e-3
    expected = (4 * (at(h / 2) - at(-h / 2)) / h - (at(h) - at(-h)) / (2 * h)) / 3
    got = s.derivative[[s.outputs.index(o) for o in rows], 0]
    np.testing.assert_allclose(got, expected, rtol=1e-6)
    assert "dlc_1" not in s.outputs  # no static loads given


def test_bad_system_parameters():
    car = half()
    system = vs.vehicle_system(car)
    kwargs = {"axle_positions": car.axle_positions}
    zeros = tuple(np.zeros_like(a) for a in system_arrays(car))
    with pytest.raises(ValueError, match="non-empty mapping"):
        sensitivity(system, ROAD, 20.0, parameters=["body.mass"], **kwargs)
    with pytest.raises(ValueError, match="dB must have the shape"):
        sensitivity(system, ROAD, 20.0, parameters={"p": (zeros[0], zeros[0], zeros[2], zeros[3])}, **kwargs)
    with pytest.raises(ValueError, match="every array derivative is zero"):
        sensitivity(system, ROAD, 20.0, parameters={"p": zeros}, **kwargs)
    with pytest.raises(ValueError, match="other than the road's"):
        sensitivity(system, ROAD, 20.0, parameters={"speed": zeros}, **kwargs)
    with pytest.raises(ValueError, match="axle_positions is required"):
        sensitivity(system, ROAD, 20.0, parameters={"p": zeros})
    with pytest.raises(ValueError, match="for a control.StateSpace"):
        sensitivity(car, ROAD, 20.0, axle_positions=[0.0, 2.6])


def built_b_double(front_friction=0.0):
    """examples/vehicles/b_double.toml, built here: a tractor with a tandem drive and two tridem trailers."""
    bodies = (
        vs.Body("tractor", 7800.0, 25000.0),
        vs.Body("lead_trailer", 16000.0, 160000.0),
        vs.Body("rear_trailer", 17000.0, 200000.0),
    )
    axles = [
        vs.Axle("tractor", 1.6, 600.0, 400e3, 14e3, 1.9e6, 800.0, suspension_friction=front_friction),
        vs.Axle("tractor", -2.4, 1000.0, 450e3, 18e3, 3.6e6, 1000.0),
        vs.Axle("tractor", -3.7, 1000.0, 450e3, 18e3, 3.6e6, 1000.0),
    ]
    axles += [vs.Axle("lead_trailer", x, 750.0, 350e3, 15e3, 3.4e6, 800.0) for x in (-3.0, -4.3, -5.6)]
    axles += [vs.Axle("rear_trailer", x, 750.0, 350e3, 15e3, 3.4e6, 800.0) for x in (-3.6, -4.9, -6.2)]
    hitches = (
        vs.Hitch("pin", "tractor", "lead_trailer", -2.75, 4.0, 0.3, -1.0),
        vs.Hitch("pin", "lead_trailer", "rear_trailer", -4.6, 5.0, 0.1, -1.0),
    )
    return vs.build_vehicle(bodies, axles, hitches, vs.DriverSeat("tractor", 0.9, 1.0), name="B-double")


def test_built_b_double_matches_its_file():
    built = built_b_double()
    shipped = vs.load_vehicle(pathlib.Path(__file__).parents[1] / "examples" / "vehicles" / "b_double.toml")
    assert vs.parameter_names(built) == vs.parameter_names(shipped)
    r, s = (quiet_response(v, ROAD, 25.0) for v in (built, shipped))
    assert r.rms == s.rms


@pytest.mark.slow
def test_built_b_double_with_friction_derivatives_agree_with_richardson(tight_fixed_point):
    truck = built_b_double(front_friction=800.0)
    parameters = [
        "axle_1.suspension_friction",
        "axle_5.suspension_damping",
        "axle_8.tyre_stiffness",
        "lead_trailer.pitch_inertia",
        "rear_trailer.mass",
        "axle_4.x",
        "hitch_2.front_height",
        "driver_seat.x",
        "speed",
        "nc",
    ]
    outputs = ["tyre_force_5", "tyre_force_9", "driver_acc_wk", "lead_trailer_pitch", "dlc_2", "susp_defl_1"]
    s = sensitivity(truck, ROAD, 25.0, parameters=parameters)
    assert_agrees(s, truck, ROAD, 25.0, parameters, outputs)


@pytest.mark.slow
def test_scaling_identity_on_a_built_b_double_with_friction():
    s = sensitivity(built_b_double(front_friction=800.0), ROAD, 25.0)
    checked = 0
    for i, output in enumerate(s.outputs):
        if not (np.isfinite(s.values[i]) and s.values[i] > 0.0) or np.isnan(s.derivative[i]).any():
            continue
        total, largest = elasticity_sum(s, output, SCALED_FIELDS + ("suspension_friction",))
        expected = 1.0 if output.startswith(FORCES) else 0.0
        assert abs(total - expected) <= 1e-9 * max(largest, 1.0), (output, total)
        checked += 1
    # Every kinematic output, weighted acceleration, tyre force, DLC and lift-off probability.
    assert checked > 80 and any(o.startswith("lift_off") for o in s.outputs)


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::vehicle_ss.FrictionLinearisationWarning")
@pytest.mark.parametrize("method", ["exact", "pade", "frequency"])
@settings(
    max_examples=2, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture]
)
@given(
    mass=st.floats(900.0, 1500.0),
    damping=st.floats(1000.0, 2500.0),
    friction=st.floats(20.0, 200.0),
    speed=st.floats(12.0, 30.0),
)
def test_random_half_cars_with_friction_agree_with_richardson(
    tight_fixed_point, mass, damping, friction, speed, method
):
    # The Pade system's dense solve repeats to ~1e-13, so its fixed point stops at 1e-12
    # (an error of 1e-12 over the reference's step 1e-2: 1e-10).
    tight_fixed_point["value"] = 1e-12 if method == "pade" else 1e-14
    car = half().with_parameters(
        {"body.mass": mass, "axle_1.suspension_damping": damping, "axle_2.suspension_friction": friction}
    )
    parameters = ["axle_2.suspension_friction", "axle_1.suspension_damping", "body.mass", "axle_1.x", "speed", "nh"]
    s = sensitivity(car, ROAD, speed, parameters=parameters, method=method)
    # The Pade reference's step as in the half-car test (its dense solve's rounding), on one BLAS thread.
    one_thread = os.environ.get("OPENBLAS_NUM_THREADS") == "1"
    rtol = 1e-6 if method != "pade" or one_thread else 1e-4
    step = 1e-2 if method == "pade" else 1e-3
    outputs = ["tyre_force_1", "driver_acc_wk", "susp_defl_rate_2", "dlc_2"]
    assert_agrees(s, car, ROAD, speed, parameters, outputs, method=method, rtol=rtol, step=step)
