"""Tyre contact lengths (enveloping) on three-dimensional vehicles (docs/model.md section 27)."""

import math

import numpy as np
import pytest
from test_twotrack import three_dimensional

import vehicle_ss as vs
from vehicle_ss.twotrack import TwoTrackRoad, chrono_coherence

SPEED = 25.0
LENGTHS = {"axle_1.contact_length": 0.15, "axle_2.contact_length": 0.2, "axle_3.contact_length": 0.3}


@pytest.fixture(scope="module")
def truck3d():
    return three_dimensional().with_parameters(LENGTHS)


def finite(result):
    return [n for n in result.names if np.isfinite(result.rms[n])]


def test_coherence_one_with_contact_lengths_gives_the_pitch_plane_results(truck3d):
    plane = vs.random_response(vs.tractor_semitrailer().with_parameters(LENGTHS), vs.paper_road(), SPEED)
    both = vs.random_response(truck3d, TwoTrackRoad(vs.paper_road(), 1.0), SPEED)
    # The windows make the tyre force rates finite (they are infinite with point contact on this road).
    assert all(math.isfinite(plane.rms[f"tyre_force_rate_{j}"]) for j in (1, 2, 3))
    for name in finite(plane):
        # The same pitch-plane system on the same windowed filter: rounding only.
        assert both.rms[name] == pytest.approx(plane.rms[name], rel=1e-10, abs=1e-300), name
    for j in (1, 2, 3):
        for side in ("left", "right"):
            for stem in ("tyre_force", "tyre_force_rate"):
                half = plane.rms[f"{stem}_{j}"] / 2
                assert both.rms[f"{stem}_{j}_{side}"] == pytest.approx(half, rel=1e-10), (stem, j, side)
    assert both.rms["tractor_roll"] == 0.0 and both.rms["load_transfer_3"] == 0.0


def test_constant_coherence_superposes_identical_and_antisymmetric_paths_with_contact_lengths(truck3d):
    road = vs.paper_road()
    identical = vs.random_response(truck3d, TwoTrackRoad(road, 1.0), SPEED)
    independent = vs.random_response(truck3d, TwoTrackRoad(road, 0.0), SPEED)
    gamma = 0.4
    mixed = vs.random_response(truck3d, TwoTrackRoad(road, gamma), SPEED)
    assert math.isfinite(mixed.rms["tyre_force_rate_2_left"])
    for name in finite(mixed):
        # gamma = 0 is the mean of identical and antisymmetric paths: antisymmetric = 2 V(0) - V(1).
        antisymmetric = 2 * independent.variance(name) - identical.variance(name)
        expected = (1 + gamma) / 2 * identical.variance(name) + (1 - gamma) / 2 * antisymmetric
        scale = max(identical.variance(name), antisymmetric, 1e-300)
        assert abs(mixed.variance(name) - expected) <= 1e-10 * scale, name


def test_the_roll_half_sees_the_contact_window(truck3d):
    road = TwoTrackRoad(vs.paper_road(), 0.0)
    point = vs.random_response(three_dimensional(), road, SPEED)
    window = vs.random_response(truck3d, road, SPEED)
    # Antisymmetric wheel inputs reach the tyres averaged: the roll part of each wheel's force falls (the
    # window is a low-pass), and the wheel's force rate is finite with the window, infinite without.
    assert math.isinf(point.rms["tyre_force_rate_3_left"]) and math.isfinite(window.rms["tyre_force_rate_3_left"])
    for j in (1, 2, 3):
        assert window.rms[f"load_transfer_{j}"] < point.rms[f"load_transfer_{j}"], j


def test_exact_against_frequency_and_pade_with_contact_lengths(truck3d):
    road = TwoTrackRoad(vs.paper_road(), 0.6)
    exact = vs.random_response(truck3d, road, SPEED)
    frequency = vs.random_response(truck3d, road, SPEED, method="frequency")
    for name in finite(exact):
        # The frequency integration is converged far below 1e-8 (docs/model.md section 7).
        assert frequency.rms[name] == pytest.approx(exact.rms[name], rel=1e-8, abs=1e-300), name
    pade = vs.random_response(truck3d, road, SPEED, method="pade")
    # Pade order 64 with windows: 3.3e-4 on the pitch plane (docs/model.md section 7); 1e-3 leaves room.
    for name in ("tyre_force_2_left", "load_transfer_3", "trailer_roll", "tyre_force_rate_1_right"):
        assert pade.rms[name] == pytest.approx(exact.rms[name], rel=1e-3), name


def test_batched_sweep_with_contact_lengths_is_the_loop():
    truck = vs.tractor_semitrailer("loaded", roll=True)
    road = TwoTrackRoad(vs.paper_road(), 0.3)
    # The batch mixes point contact (0) and windows: one code path for both.
    grid = {"axle_2.contact_length": [0.0, 0.25], "axle_3.track": [1.8, 2.0]}
    s = vs.sweep(truck, road, [20.0, 25.0], grid)
    for i, length in enumerate(grid["axle_2.contact_length"]):
        for k, track in enumerate(grid["axle_3.track"]):
            design = truck.with_parameters({"axle_2.contact_length": length, "axle_3.track": track})
            for m, speed in enumerate([20.0, 25.0]):
                r = vs.random_response(design, road, speed)
                for name in r.names:
                    # Batched against single solves: rounding only (4e-16 measured without windows), 1e-12.
                    assert s.rms[name][i, k, m] == pytest.approx(r.rms[name], rel=1e-12), name


@pytest.mark.slow  # about 1 s: two frequency integrations with the coherence applied at every node
def test_fitted_filters_against_the_direct_coherence_with_contact_lengths():
    truck = vs.tractor_semitrailer("loaded", roll=True).with_parameters(LENGTHS)
    road = TwoTrackRoad(vs.paper_road(), chrono_coherence("C", 1.83), path_spacing=1.83)
    exact = vs.random_response(truck, road, SPEED)
    direct = vs.random_response(truck, road, SPEED, method="frequency")
    for name in ("trailer_roll", "driver_lat_acc", "load_transfer_3", "tyre_force_2_left", "tyre_force_rate_2_left"):
        # Issue 23: within 3 %; the fit errors (1e-4 RMS relative) give about 1e-4 (docs/model.md section 20).
        assert exact.rms[name] == pytest.approx(direct.rms[name], rel=1e-3), name
