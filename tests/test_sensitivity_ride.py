"""The ISO 2631 rows of a sensitivity: the vibration total value and the daily exposure A(8)."""

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss.covariance import quiet_response
from vehicle_ss.twotrack import TwoTrackRoad

SPEED = 25.0
ROAD = vs.paper_road()
TWO_TRACK = TwoTrackRoad(vs.paper_road(), 0.6)


def ride_values(vehicle, road, speed):
    """``(vibration_total_value, a8)`` from one random_response, by the package's comfort and exposure functions."""
    r = quiet_response(vehicle, road, speed, ride_weighting=True)
    lateral = r.rms.get("driver_lat_acc_wd", 0.0)
    total = vs.vibration_total_value(r.rms["driver_acc_wk"], r.rms["driver_fore_aft_acc_wd"], weighted_lateral=lateral)
    return np.array([float(total), vs.daily_exposure(r).a8])


def richardson(vehicle, road, speed, parameter, value, step=1e-3):
    """Central differences at h and h/2 extrapolated (truncation ~1e-12, rounding ~1e-12 / 1e-3)."""

    def at(x):
        if parameter == "speed":
            return ride_values(vehicle, road, x)
        return ride_values(vehicle.with_parameters({parameter: x}), road, speed)

    h = step * max(abs(value), 1.0 if parameter.endswith((".x", ".y")) else 0.0)
    wide = (at(value + h) - at(value - h)) / (2 * h)
    narrow = (at(value + h / 2) - at(value - h / 2)) / h
    return (4 * narrow - wide) / 3


@pytest.mark.parametrize(
    "vehicle, road, parameters",
    [
        (vs.tractor_semitrailer(), ROAD, ("tractor.mass", "axle_2.suspension_damping", "driver_seat.x", "speed")),
        (
            vs.tractor_semitrailer(roll=True),
            TWO_TRACK,
            ("driver_seat.y", "axle_1.anti_roll_stiffness", "tractor.roll_inertia", "axle_1.suspension_stiffness"),
        ),
    ],
    ids=["pitch plane", "three dimensions"],
)
def test_ride_rows_agree_with_exposure_and_comfort_and_with_richardson(vehicle, road, parameters):
    s = vs.sensitivity(vehicle, road, SPEED, parameters=parameters)
    rows = [s.outputs.index("vibration_total_value"), s.outputs.index("a8")]
    # The same values as ride_comfort's total value and daily_exposure's A(8) (one solve, the same sums).
    assert np.allclose(s.values[rows], ride_values(vehicle, road, SPEED), rtol=1e-12, atol=0.0)
    for q, p in enumerate(s.parameters):
        expected = richardson(vehicle, road, SPEED, p, s.parameter_values[q])
        # 1e-6 relative, or an elasticity of 1e-9 (the reference's rounding, 1e-12 / 1e-3).
        noise = 1e-9 * s.values[rows] / max(abs(s.parameter_values[q]), 1.0)
        assert np.all(np.abs(s.derivative[rows, q] - expected) <= 1e-6 * np.abs(expected) + noise), (p, expected)


def test_ride_rows_are_kinematic_and_proportional_to_the_roughness():
    s = vs.sensitivity(vs.tractor_semitrailer(), ROAD, SPEED)
    scaled = ("mass", "pitch_inertia", "unsprung_mass", "suspension_stiffness", "suspension_damping")
    scaled += ("tyre_stiffness", "tyre_damping", "suspension_friction")
    columns = [q for q, p in enumerate(s.parameters) if p.partition(".")[2] in scaled]
    for name in ("vibration_total_value", "a8"):
        i = s.outputs.index(name)
        terms = np.nan_to_num(s.elasticity[i, columns])  # a friction at zero has no elasticity: its term is 0
        # Scaling every mass, stiffness and damping leaves the motion unchanged (to 1e-9 of the largest term).
        assert abs(terms.sum()) <= 1e-9 * max(np.abs(terms).max(), 1.0)
        # Both are RMS values (or their highest), proportional to sqrt(gd0) (the arrays' differences: ~1e-10).
        assert s.elasticity[i, s.parameters.index("gd0")] == pytest.approx(0.5, abs=1e-9)


def test_no_ride_rows_without_a_driver_seat():
    s = vs.sensitivity(vs.QuarterCarParameters(4000.0, 450.0, 3e5, 1e4, 2e6, 0.0).build(), ROAD, SPEED)
    assert "a8" not in s.outputs and "vibration_total_value" not in s.outputs


def test_ride_rows_of_a_locked_suspension_have_values_and_no_derivatives():
    # 64 kN on the loaded tractor's front axle locks it (tests/test_friction.py).
    truck = vs.tractor_semitrailer("loaded", fs1=64e3)
    s = vs.sensitivity(truck, ROAD, SPEED, parameters=["trailer.mass", "speed"])
    i = s.outputs.index("a8")
    assert s.values[i] == pytest.approx(vs.daily_exposure(quiet_response(truck, ROAD, SPEED, ride_weighting=True)).a8)
    assert np.isnan(s.derivative[i]).all() and "locks the suspension" in s.reasons[("a8", "speed")]
