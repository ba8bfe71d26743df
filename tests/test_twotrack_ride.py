"""ISO 2631-1 ride weighting of three-dimensional vehicles, and their sweeps with weighting and friction."""

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss import TwoTrackRoad

SPEED = 25.0
WEIGHTED = ("driver_acc_wk", "driver_fore_aft_acc_wd", "driver_lat_acc_wd", "tractor_roll_acc_we")


@pytest.fixture(scope="module")
def truck():
    return vs.tractor_semitrailer("loaded", roll=True)


def test_weighted_outputs_exact_against_frequency_integration(truck):
    road = TwoTrackRoad(vs.paper_road(), 0.5)
    exact = vs.random_response(truck, road, SPEED, ride_weighting=True)
    freq = vs.random_response(truck, road, SPEED, ride_weighting=True, method="frequency")
    for name in WEIGHTED:
        # Constant coherence: both exact for the same filters; the quadrature's error is below 1e-12 (1.7e-13 seen).
        assert exact.rms[name] == pytest.approx(freq.rms[name], rel=1e-8), name
        assert exact.rms[name] > 0.0
    # The unweighted outputs are those of the call without weighting (rounding of a larger system: 1e-10).
    plain = vs.random_response(truck, road, SPEED)
    for name in plain.names:
        assert exact.rms[name] == pytest.approx(plain.rms[name], rel=1e-10), name
    # The ISO 2631-1 comfort total value with the roll axis (0.63 m/rad, clause 8.2.2) exceeds the translational one.
    total = vs.vibration_total_value(
        exact.rms["driver_acc_wk"],
        exact.rms["driver_fore_aft_acc_wd"],
        weighted_lateral=exact.rms["driver_lat_acc_wd"],
        weighted_roll=exact.rms["tractor_roll_acc_we"],
    )
    assert total > np.hypot(exact.rms["driver_acc_wk"], exact.rms["driver_fore_aft_acc_wd"])


def test_weighted_outputs_on_a_frequency_dependent_coherence(truck):
    road = TwoTrackRoad(vs.paper_road(), vs.chrono_coherence("C", 1.8))
    exact = vs.random_response(truck, road, SPEED, ride_weighting=True)
    freq = vs.random_response(truck, road, SPEED, ride_weighting=True, method="frequency")
    for name in WEIGHTED:
        # Fitted filters against the coherence applied directly: 2.3e-5 measured; the bound is 3 %.
        assert exact.rms[name] == pytest.approx(freq.rms[name], rel=1e-3), name


def test_weighting_on_identical_paths_is_the_pitch_plane(truck):
    pitch = vs.random_response(vs.tractor_semitrailer("loaded"), vs.paper_road(), SPEED, ride_weighting=True)
    three = vs.random_response(truck, vs.paper_road(), SPEED, ride_weighting=True)
    for name in ("driver_acc_wk", "driver_fore_aft_acc_wd"):
        assert three.rms[name] == pytest.approx(pitch.rms[name], rel=1e-10), name
    # No roll on identical paths: the lateral and roll weighted values vanish.
    assert three.rms["driver_lat_acc_wd"] == 0.0 and three.rms["tractor_roll_acc_we"] == 0.0


def test_sweep_with_ride_weighting_and_with_suspension_friction_is_the_loop(truck):
    road = TwoTrackRoad(vs.paper_road(), 0.5)
    s = vs.sweep(truck, road, SPEED, c2=[20e3, 30e3], ride_weighting=True)
    r = vs.random_response(truck.with_parameters(c2=30e3), road, SPEED, ride_weighting=True)
    for name in WEIGHTED:
        assert s.rms[name][1] == pytest.approx(r.rms[name], rel=1e-12), name
    s = vs.sweep(truck, road, SPEED, c2=[20e3, 30e3], suspension_friction=500.0)
    r = vs.random_response(truck.with_parameters(c2=30e3), road, SPEED, suspension_friction=500.0)
    assert s.rms["tyre_force_2_left"][1] == pytest.approx(r.rms["tyre_force_2_left"], rel=1e-12)
    assert s.friction.equivalent_damping[1] == pytest.approx(r.friction.equivalent_damping, rel=1e-12)
    assert np.all(s.friction.suspension_friction == 500.0)
