"""Friction far above an element's lock threshold: locked, not refused as nearly rigid (docs/model.md section 40)."""

import warnings

import numpy as np
import pytest

import vehicle_ss as vs

SPEED = 25.0  # m/s, the speed of the lock checks of sections 27 and 29
ROAD = vs.paper_road()
TWO_PATHS = vs.TwoTrackRoad(ROAD, 0.5)
MOUNTS = ("mount_1", "mount_2", "mount_3", "mount_4")


def _same(a, b):
    # The locked model does not depend on the friction that holds it: the same solve, so rounding alone.
    for name in a.rms:
        assert a.rms[name] == pytest.approx(b.rms[name], rel=1e-12, abs=1e-300), name


@pytest.fixture(scope="module")
def truck():
    return vs.tractor_semitrailer("loaded")


@pytest.fixture(scope="module")
def cab():
    return vs.tractor_semitrailer("loaded", cab=True)


@pytest.mark.parametrize("friction", [3e5, 1e6, 1e7, 1e8, 3.2e9])
def test_a_suspension_far_above_its_threshold_is_locked(truck, friction):
    # Axle 1 locks above 18.8 kN here (section 27); from 300 kN an iterate used to pass the stability check's
    # nearly rigid limit before the lock test was reached (at 1e8 and 3.2e9 N its slow mode rounds to a tiny
    # positive rate: nearly rigid too).
    near = vs.random_response(truck, ROAD, SPEED, suspension_friction=[1e5, 0.0, 0.0])
    far = vs.random_response(truck, ROAD, SPEED, suspension_friction=[friction, 0.0, 0.0])
    assert far.locked.tolist() == [True, False, False] and near.locked.tolist() == [True, False, False]
    _same(far, near)


@pytest.mark.parametrize("friction", [5e4, 1e6])
def test_a_mount_far_above_its_threshold_is_locked(cab, friction):
    # The cab preset's mount 1 locks above 4.74 kN (section 29); 50 kN and more used to be refused.
    near = vs.random_response(cab.with_parameters({"mount_1.friction": 8000.0}), ROAD, SPEED)
    far = vs.random_response(cab.with_parameters({"mount_1.friction": friction}), ROAD, SPEED)
    assert far.element_locked.tolist() == [True, False, False]
    _same(far, near)


def test_a_sweep_locks_the_designs_far_above_the_threshold(truck):
    values = [1e3, 1e5, 1e7]
    swept = vs.sweep(truck, ROAD, SPEED, {"axle_1.suspension_friction": values})
    assert swept.locked[:, 0].tolist() == [False, True, True]
    for i, value in enumerate(values):
        one = vs.random_response(truck.with_parameters({"axle_1.suspension_friction": value}), ROAD, SPEED)
        assert swept.rms["tyre_force_1"][i] == pytest.approx(one.rms["tyre_force_1"], rel=1e-10)


def test_four_three_dimensional_mounts_far_above_their_thresholds_take_the_rigid_limit():
    cab = vs.tractor_semitrailer("loaded", cab=True, roll=True)
    results = [
        vs.random_response(cab.with_parameters({f"{m}.friction": f for m in MOUNTS}), TWO_PATHS, SPEED)
        for f in (5e3, 1e5)
    ]
    for r in results:
        assert r.element_locked.tolist() == [True, True, True, True, False]
    _same(results[0], results[1])
    # The locked cab is the limit of stiff mounts, converging as 1/k (section 36): measured 5.9e-4 at 1e9 N/m.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.PlausibilityWarning)
        stiff = vs.random_response(cab.with_parameters({f"{m}.stiffness": 1e9 for m in MOUNTS}), TWO_PATHS, SPEED)
    for name in ("cab_acc", "seat_acc", "cab_roll"):
        assert stiff.rms[name] == pytest.approx(results[0].rms[name], rel=3e-3), name


def test_a_friction_just_below_its_threshold_beyond_the_solvable_damping_says_so():
    # The front mount pair here locks between 2.00 and 2.04 kN once the rear pair is held: at 2.00 kN it slides
    # with a fixed point beyond ~1e8 N s/m, past what the stability check lets be solved.
    cab = vs.tractor_semitrailer("loaded", cab=True, roll=True)
    with pytest.raises(vs.UnstableDesignError, match="lock threshold"):
        vs.random_response(cab.with_parameters({f"{m}.friction": 2000.0 for m in MOUNTS}), TWO_PATHS, SPEED)


def test_coupled_sliding_elements_near_their_thresholds_converge(cab):
    # Mount 1 slides 2 % below its threshold (about 6.95 kN here) beside a sliding drive axle: the quasi-Newton
    # model wandered for 500 solves before its restart (section 40); now 208 solves, the sweep's design the same.
    vehicle = cab.with_parameters({"mount_2.friction": 8e3, "axle_2.suspension_friction": 2e4})
    one = vs.random_response(vehicle.with_parameters({"mount_1.friction": 6800.0}), ROAD, 10.0)
    assert one.element_locked.tolist() == [False, True, False] and not one.locked.any()
    swept = vs.sweep(vehicle, ROAD, 10.0, {"mount_1.friction": [6700.0, 6800.0]})
    # The batch and the one-design loops take the same steps on other arithmetic (numpy's against plain floats'):
    # the same solves, and fixed points that agree to the iteration's tolerance (1e-10 of the damping).
    assert swept.friction_iterations[1] == one.friction_iterations
    assert swept.rms["cab_acc"][1] == pytest.approx(one.rms["cab_acc"], rel=1e-8)


def test_the_smoothed_law_far_beyond_the_forces_says_it_never_locks(truck):
    with pytest.raises(vs.UnstableDesignError, match="smoothed law"):
        vs.random_response(truck, ROAD, SPEED, suspension_friction=[1e7, 0.0, 0.0], friction_velocity=0.01)


def test_the_smoothed_law_is_unchanged_far_above_the_threshold(truck):
    # The smoothed law never locks (section 9): a large equivalent damping, as before.
    r = vs.random_response(truck, ROAD, SPEED, suspension_friction=[1e6, 0.0, 0.0], friction_velocity=0.01)
    assert not r.locked.any() and np.isfinite(r.equivalent_damping).all() and r.equivalent_damping[0] > 1e7


@pytest.mark.parametrize("mount_2", [200.0, 1500.0])
def test_a_lock_test_beside_other_elements_left_stiff_by_the_diverging_iterate(cab, mount_2):
    # Mount 1 far above its threshold all but holds the cab still, so the diverging iterate gave mount 2 and the
    # seat equivalent dampings that left mount 1's rigid check nearly rigid: the others are taken at their start
    # there (section 40). The result is the one with mount 1 just above its threshold (8 kN), which never met it.
    others = {"mount_2.friction": mount_2, "seat.friction": 3697.0}
    far = vs.random_response(cab.with_parameters({"mount_1.friction": 59510.0, **others}), ROAD, 10.0)
    near = vs.random_response(cab.with_parameters({"mount_1.friction": 8000.0, **others}), ROAD, 10.0)
    assert far.element_locked.tolist() == near.element_locked.tolist()
    _same(far, near)


def test_an_iteration_at_its_maps_rounding_keeps_its_point():
    # A stiff 3-D design (axle 2's equivalent damping 6.3e6 N s/m) whose rates repeat to ~1e-11 only: the per-side
    # fixed point's 1e-12 was out of reach and it ran 500 solves into "please report"; it now stops at the map's
    # rounding (largest relative residual below 1e-8 for 50 solves without halving; measured 4e-11).
    cab = vs.tractor_semitrailer("loaded", cab=True, roll=True)
    changes = {f"mount_{j}.friction": 2974.5 for j in (1, 3)} | {f"mount_{j}.friction": 392012.0 for j in (2, 4)}
    changes |= {"seat.friction": 4123.0, "axle_1.suspension_friction": 2122.7}
    changes |= {"axle_2.suspension_friction": 61981.0, "axle_3.suspension_friction": 5671.5}
    road = vs.TwoTrackRoad(ROAD, vs.rational_coherence(3.0, 2, 1.903))
    r = vs.random_response(cab.with_parameters(changes), road, 35.0)
    assert r.element_locked.tolist() == [False, True, False, True, True]
    assert all(np.isfinite(r.rms[name]) for name in ("cab_acc", "seat_acc", "tyre_force_2_left", "trailer_roll"))
