"""The dynamic load-sharing coefficient estimated from simulated tyre forces, without linearising (section 21)."""

import pickle

import numpy as np
import pytest
from test_group_entry_points import rocker_truck
from test_linked_air import truck

import vehicle_ss as vs

SPEED = vs.kmh(60)
GD0 = vs.paper_road().gd0
RECORD = ["tyre_force_2", "tyre_force_3"]


def road(scale):
    """The paper's road scaled in PSD, without wavelengths beyond 10 m (the ensembles' errors then hold)."""
    return vs.BandLimitedRoad(GD0 * scale, 0.1, 10.0)


@pytest.mark.parametrize("make", [rocker_truck, lambda: truck(2)], ids=["rocker", "linked_air"])
def test_at_small_dlc_the_ensemble_estimate_is_the_linearised_coefficient(make):
    vehicle = make()
    smooth = road(0.01)  # DLC 0.05 on the group's axles
    response = vs.random_response(vehicle, smooth, SPEED)
    assert response.dlc[1] < 0.06
    estimate = vs.dynamic_load_sharing(
        vehicle, vs.simulate_ensemble(vehicle, smooth, SPEED, 20.0, 16, seed=5, record=RECORD)
    )
    assert estimate.realisations == 16 and estimate.off_road_fraction["group_1"] == 0.0
    for i in (2, 3):
        name = f"group_1_load_sharing_{i}"
        # 3 standard errors: the ratio's second-order terms are DLC^2 ~ 0.3 % here, well inside them (measured
        # within 0.6 and 1.2 of them).
        assert abs(estimate.rms[name] - response.rms[name]) < 3.0 * estimate.standard_error[name]
    # Two axles: LSC_2 + LSC_3 = 2 at every instant, so their deviations are equal.
    assert estimate.rms["group_1_load_sharing_2"] == pytest.approx(estimate.rms["group_1_load_sharing_3"], rel=1e-12)


@pytest.mark.filterwarnings("ignore::vehicle_ss.ProfileBandwidthWarning")  # the lift-off rate, not used here
def test_at_large_dlc_the_ratio_and_lift_off_part_from_the_linearisation():
    vehicle = rocker_truck()
    rough = road(1.0)  # DLC 0.45-0.47 on the group's axles: the wheels leave the road
    response = vs.random_response(vehicle, rough, SPEED)
    ensemble = vs.simulate_ensemble(vehicle, rough, SPEED, 20.0, 8, seed=5, record=RECORD, lift_off=True)
    estimate = vs.dynamic_load_sharing(vehicle, ensemble)
    # Measured +22 % with 16 runs, 1 % standard error (the linearisation leaves out the ratio's curvature, which a lighter group's total amplifies).
    assert estimate.rms["group_1_load_sharing_2"] > 1.1 * response.rms["group_1_load_sharing_2"]
    assert 0.0 < estimate.off_road_fraction["group_1"] < 0.01  # both tyres off together, rarely
    assert pickle.loads(pickle.dumps(estimate)) == estimate


def test_one_run_against_the_definition_and_bad_input():
    vehicle = truck(2)
    run = vs.simulate(vehicle, vs.road_profile(road(0.1), 300.0, seed=3), SPEED)
    estimate = vs.dynamic_load_sharing(vehicle, run)
    keep = run.time >= run.time[0] + run.transient
    P = vehicle.static_tyre_loads
    w2, w3 = (P[i - 1] + run.outputs[f"tyre_force_{i}"][keep] for i in (2, 3))
    static = 2.0 * P[1] / (P[1] + P[2])
    expected = np.sqrt(np.mean((2.0 * w2 / (w2 + w3) - static) ** 2))
    assert estimate.rms["group_1_load_sharing_2"] == pytest.approx(expected, rel=1e-12)  # the same sums
    assert estimate.standard_error["group_1_load_sharing_2"] is None and estimate.realisations == 1
    with pytest.raises(ValueError, match="record=\\['tyre_force_2', 'tyre_force_3'\\]"):
        vs.dynamic_load_sharing(vehicle, vs.simulate_ensemble(vehicle, road(0.1), SPEED, 2.0, 2, seed=1))
    with pytest.raises(ValueError, match="has no axle groups"):
        vs.dynamic_load_sharing(vs.tractor_semitrailer(), run)
