"""The time domain of a vehicle with a mounted cab and a suspended seat (docs/model.md section 19)."""

import dataclasses
import warnings

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss.profiles import ProfileBandwidthWarning


@pytest.fixture(scope="module")
def cab():
    return vs.tractor_semitrailer("loaded", cab=True)


@pytest.fixture(scope="module")
def profile():
    return vs.road_profile(vs.paper_road(), 400.0, 0.05, seed=11)


def _quiet(function, *args, **kwargs):
    # The paper's road at 0.05 m: its roll-off at 10 cycles/m lies above the
    # 10 cycles/m the profile resolves (road_profile warns; the vehicle does
    # not respond there).
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ProfileBandwidthWarning)
        return function(*args, **kwargs)


def test_the_bandwidth_warning_ignores_the_occupants_overdamped_pole(cab, profile):
    # The occupant's real eigenvalue (214 Hz) is no resonance: the cab
    # vehicle's highest mode is at 41 Hz, so a 250 Hz band (0.05 m at 25 m/s)
    # holds five times it and the run does not warn; 0.1 m (125 Hz) does.
    with warnings.catch_warnings():
        warnings.simplefilter("error", ProfileBandwidthWarning)
        vs.simulate(cab, profile, 25.0)
    coarse = _quiet(vs.road_profile, vs.paper_road(), 400.0, 0.1, seed=11)
    with pytest.warns(ProfileBandwidthWarning, match=r"highest natural frequency \(41.1 Hz\)"):
        vs.simulate(cab, coarse, 25.0)


def test_cab_and_seat_run_linear_and_stops_out_of_reach_change_nothing(cab, profile):
    free = _quiet(vs.simulate, cab, profile, 25.0)
    for name in ("seat_acc", "seat_defl", "mount_force_1", "mount_defl_2", "cab_pitch_acc", "occupant_head_neck_acc"):
        assert name in free.outputs and np.all(np.isfinite(free.outputs[name])), name
    # Stops at 0.25 m (never reached: the seat moves under 4 cm) run the Runge-Kutta
    # loop; they equal the exact linear run to the integrator's accuracy
    # (required_substeps keeps h |lambda| <= 0.25: measured 4.8e-10 of the peak).
    far = cab.with_parameters({"seat.travel": 0.25})
    stopped = _quiet(vs.simulate, far, profile, 25.0, seat_end_stops=True)
    for name in ("seat_acc", "seat_defl", "mount_force_1", "tyre_force_2", "driver_acc"):
        peak = np.max(np.abs(free.outputs[name]))
        assert np.max(np.abs(stopped.outputs[name] - free.outputs[name])) < 1e-6 * peak, name


def test_seat_end_stops_limit_the_seat_travel(cab, profile):
    free = _quiet(vs.simulate, cab, profile, 25.0)
    travel = 0.01  # m, 0.65 times the free seat's RMS deflection
    assert travel < free.rms["seat_defl"]
    tight = cab.with_parameters({"seat.travel": travel})
    stopped = _quiet(vs.simulate, tight, profile, 25.0, seat_end_stops=True)
    assert stopped.rms["seat_defl"] < 0.9 * free.rms["seat_defl"]
    # A stop of 10 k_s: the seat goes past its travel, but by far less than it would.
    beyond_free = np.max(np.abs(free.outputs["seat_defl"])) - travel
    beyond = np.max(np.abs(stopped.outputs["seat_defl"])) - travel
    assert 0.0 < beyond < 0.5 * beyond_free
    # Hitting the stops shakes the driver harder: seat_acc grows.
    assert stopped.rms["seat_acc"] > free.rms["seat_acc"]


def test_seat_friction_locks_the_seat_and_mount_friction_carries_the_cab(cab):
    profile = vs.road_profile(vs.paper_road(), 320.0, 0.05, seed=11)
    free = _quiet(vs.simulate, cab, profile, 25.0)
    # 1 kN of seat friction: far above the seat's dynamic force (k_s rms(defl)
    # ~ 100 N), so the seat sticks and moves with the floor.
    stuck = _quiet(vs.simulate, cab, profile, 25.0, seat_friction=1000.0)
    assert stuck.rms["seat_defl"] < 0.05 * free.rms["seat_defl"]
    floor = stuck.outputs["seat_floor_acc"]
    keep = stuck.time > stuck.transient
    assert np.sqrt(np.mean((stuck.outputs["seat_acc"] - floor)[keep] ** 2)) < 0.1 * stuck.rms["seat_floor_acc"]
    # 10 kN in each mount (the free mount force: 1.2 kN RMS): the cab sticks to the frame, and mount_force_j
    # (the actual force, its friction included) still carries the cab's
    # inertia, though the spring and damper hardly move.
    locked = _quiet(vs.simulate, cab, profile, 25.0, mount_friction=1e4)
    assert locked.rms["mount_defl_1"] < 0.05 * free.rms["mount_defl_1"]
    assert locked.rms["mount_force_1"] > 0.5 * free.rms["mount_force_1"]
    # Moderate friction: a nonlinear run between the two.
    some = _quiet(vs.simulate, cab, profile, 25.0, seat_friction=50.0, mount_friction=[200.0, 200.0])
    assert 0.05 * free.rms["seat_defl"] < some.rms["seat_defl"] < free.rms["seat_defl"]


def test_linear_ensemble_of_the_cab_vehicle_agrees_with_lyapunov(cab):
    road = vs.paper_road()
    e = _quiet(vs.simulate_ensemble, cab, road, 25.0, duration=20.0, realisations=16, seed=5, spacing=0.05)
    exact = vs.random_response(cab, road, 25.0)
    for name in ("seat_acc", "seat_defl", "mount_force_1", "mount_defl_2", "cab_acc", "tyre_force_2", "driver_acc"):
        # 16 realisations: the studentised error is t with 15 degrees of
        # freedom, beyond 4.07 with probability 1e-3 (a fixed seed: deterministic).
        z = (e.rms[name] - exact.rms[name]) / e.rms_standard_error[name]
        assert abs(z) < 4.07, (name, z)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        (dict(mount_friction=[1.0, 2.0, 3.0]), ValueError, "one per mount"),
        (dict(mount_friction=-1.0), ValueError, "mount_friction"),
        (dict(seat_friction=-5.0), ValueError, "seat_friction"),
        (dict(seat_end_stops="yes"), TypeError, "seat_end_stops"),
    ],
)
def test_bad_mount_and_seat_arguments(cab, profile, kwargs, error, message):
    with pytest.raises(error, match=message):
        vs.simulate(cab, profile, 25.0, **kwargs)


def test_a_vehicle_without_mounts_or_seat_refuses_their_arguments(profile):
    truck = vs.tractor_semitrailer()
    for kwargs, message in (
        (dict(mount_friction=10.0), "no mounts"),
        (dict(seat_friction=10.0), "no suspended seat"),
        (dict(seat_end_stops=True), "no seat"),
    ):
        with pytest.raises(ValueError, match=message):
            vs.simulate(truck, profile, 25.0, **kwargs)
    cab = vs.tractor_semitrailer("loaded", cab=True)
    seat = dataclasses.replace(cab.seat, travel=None)
    vehicle = vs.build_vehicle(cab.bodies, cab.axles, cab.hitches, cab.driver_seat, mounts=cab.mounts, seat=seat)
    with pytest.raises(ValueError, match="needs a suspended seat with a travel"):
        vs.simulate_ensemble(vehicle, vs.paper_road(), 25.0, 1.0, 2, seat_end_stops=True)
