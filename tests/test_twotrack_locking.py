"""The rigid limit of a side locked by friction on a three-dimensional vehicle (docs/model.md section 27)."""

import dataclasses
import math
import warnings

import numpy as np
import pytest
from test_twotrack import three_dimensional

import vehicle_ss as vs
from vehicle_ss.covariance import two_track_response
from vehicle_ss.twotrack import TwoTrackRoad, roll_matrices

SPEED = 25.0
COULOMB_GAIN = math.sqrt(2.0 / math.pi)  # section 9: the equivalent force of Coulomb friction F is sqrt(2/pi) F
LOCKING = [64e3, 0.0, 0.0]  # locks axle 1 of the loaded Table 1 truck at 25 m/s (tests/test_friction.py)


@pytest.fixture(scope="module")
def trucks():
    truck = vs.tractor_semitrailer()
    return truck, three_dimensional(truck)


def quiet_response(*args, **kwargs):
    with warnings.catch_warnings():
        # The friction-validity warning is not what these tests look at.
        warnings.simplefilter("ignore", vs.FrictionLinearisationWarning)
        return vs.random_response(*args, **kwargs)


def side_lock_rms(vehicle, road, j):
    """RMS force of each side's rigid link of axle j (0-based): sqrt(F_lock^2/4 + M_lock^2/s^2)."""
    held = two_track_response(vehicle, road, SPEED, locked=(j,))
    s = vehicle.axles[j].effective_spring_track
    return math.hypot(held.rms[f"lock_force_{j + 1}"] / 2.0, held.rms[f"lock_moment_{j + 1}"] / s)


def test_on_coherence_one_the_locked_vehicle_is_the_pitch_planes_locked_vehicle(trucks):
    truck, truck3d = trucks
    plane = quiet_response(truck, vs.paper_road(), SPEED, suspension_friction=LOCKING)
    r = quiet_response(truck3d, TwoTrackRoad(vs.paper_road(), 1.0), SPEED, suspension_friction=LOCKING)
    np.testing.assert_array_equal(plane.locked, [True, False, False])
    np.testing.assert_array_equal(r.locked, plane.locked)
    np.testing.assert_array_equal(r.equivalent_damping, plane.equivalent_damping)
    names = [name for name in plane.names if name in r.rms]
    assert len(names) == len(plane.names)  # lock_force_1 among them
    # 1e-10 relative (issue 23's check; measured 0); the absolute 1e-12 is for the locked deflections, which
    # are rounding (1e-18 m) in both.
    np.testing.assert_allclose(
        [r.rms[name] for name in names], [plane.rms[name] for name in names], rtol=1e-10, atol=1e-12
    )
    # No roll input on identical paths: the rigid link carries no roll moment, each wheel half its axle.
    assert r.rms["lock_moment_1"] == 0.0 and r.rms["tractor_roll"] == 0.0
    assert r.rms["tyre_force_1_left"] == pytest.approx(plane.rms["tyre_force_1"] / 2.0, rel=1e-10)


# How far below the threshold the fixed point still converges within the stability check: the equivalent
# damping grows without bound at the threshold (measured 3.1e7 N s/m at 0.9 on independent paths, 3.4e8 at
# 0.99 on coherence 0.5; closer, it passes ~1e9 N s/m and the check refuses the nearly rigid suspension).
@pytest.mark.parametrize("coherence, below_fraction", [(0.0, 0.9), (0.5, 0.99)])
def test_both_sides_lock_just_above_the_threshold_and_slide_just_below(trucks, coherence, below_fraction):
    _, truck3d = trucks
    road = TwoTrackRoad(vs.paper_road(), coherence)
    # Section 27's lock test: each side's sqrt(2/pi) F/2 against its link's RMS force.
    threshold = 2.0 * side_lock_rms(truck3d, road, 0) / COULOMB_GAIN
    above = quiet_response(truck3d, road, SPEED, suspension_friction=[1.001 * threshold, 0.0, 0.0])
    np.testing.assert_array_equal(above.locked, [True, False, False])
    assert above.equivalent_damping[0] == np.inf
    for side in ("left", "right"):
        # Held rigid on both sides: deflection and rate are rounding (their RMS is ~1e-17 m and m/s).
        assert above.rms[f"susp_defl_1_{side}"] < 1e-12 and above.rms[f"susp_defl_rate_1_{side}"] < 1e-12
    assert above.rms["axle_1_roll"] == pytest.approx(above.rms["tractor_roll"], rel=1e-12)  # phi_1 = phi_b
    # Below the threshold the friction does not hold: the axle slides with a large finite damping.
    below = quiet_response(truck3d, road, SPEED, suspension_friction=[below_fraction * threshold, 0.0, 0.0])
    assert not below.locked.any()
    assert 1e6 < below.equivalent_damping[0] < np.inf
    assert below.rms["susp_defl_rate_1_left"] > 0.0


def test_the_locked_roll_system_holds_the_axle_to_its_body(trucks):
    _, truck3d = trucks
    free, held = roll_matrices(truck3d), roll_matrices(truck3d, (0,))
    assert "axle_1_roll" in free.state_names and "axle_1_roll" not in held.state_names
    assert held.A.shape[0] == free.A.shape[0] - 2
    assert "lock_moment_1" in held.output_names and "lock_moment_1" not in free.output_names
    rows = {name: held.C[k] for k, name in enumerate(held.output_names)}
    np.testing.assert_array_equal(rows["axle_1_roll"], rows["tractor_roll"])
    np.testing.assert_array_equal(rows["susp_defl_1"], 0.0)


def test_a_very_stiff_roll_suspension_approaches_the_locked_one(trucks):
    _, truck3d = trucks
    road = TwoTrackRoad(vs.paper_road(), 0.0)  # independent paths: the roll moment at its largest
    held = two_track_response(truck3d, road, SPEED, locked=(0,))
    axles = list(truck3d.axles)
    # Deliberately beyond any suspension: 1e7 N s/m and a 1e9 N m/rad anti-roll bar on axle 1.
    with pytest.warns(vs.PlausibilityWarning, match=r"1e\+07 N s/m"):
        axles[0] = dataclasses.replace(axles[0], suspension_damping=1e7, anti_roll_stiffness=1e9)
    stiff = vs.build_vehicle(truck3d.bodies, axles, truck3d.hitches, truck3d.driver_seat, name="stiff")
    near = two_track_response(stiff, road, SPEED)
    # The free motion approaches the rigid one as 1/c: measured 2.9e-3 at most at these values (the pitch
    # plane's check in tests/test_friction.py: 2e-3 at 1e8 N s/m).
    for name in ("tyre_force_1_left", "tyre_force_2_left", "axle_1_roll", "tractor_roll", "driver_lat_acc"):
        assert near.rms[name] == pytest.approx(held.rms[name], rel=5e-3), name


def test_a_locked_axle_with_ride_weighting(trucks):
    _, truck3d = trucks
    road = TwoTrackRoad(vs.paper_road(), 0.5)
    r = quiet_response(truck3d, road, SPEED, ride_weighting=True, suspension_friction=LOCKING)
    assert r.locked[0]
    for name in ("driver_acc_wk", "driver_lat_acc_wd", "tractor_roll_acc_we"):
        assert 0.0 < r.rms[name] < np.inf, name


def test_the_friction_fixed_point_keeps_the_cab_mounts_and_the_seat():
    # The fixed point's iterates once dropped the mounts and the seat ("body 'cab' is not connected").
    three_d = vs.tractor_semitrailer(roll=True, cab=True)
    plane = vs.tractor_semitrailer(cab=True)
    friction = [0.0, 3000.0, 0.0]
    r = quiet_response(three_d, vs.paper_road(), SPEED, suspension_friction=friction)
    p = quiet_response(plane, vs.paper_road(), SPEED, suspension_friction=friction)
    # A one-track road is coherence 1: the pitch plane's friction result (measured 2e-13 relative; the two
    # fixed points stop at 1e-12 and 1e-10 relative change, so 1e-9 leaves room for where they stop).
    for name in ("seat_acc", "tyre_force_2", "susp_defl_rate_2"):
        assert r.rms[name] == pytest.approx(p.rms[name], rel=1e-9), name
    np.testing.assert_allclose(r.equivalent_damping, p.equivalent_damping, rtol=1e-9)
