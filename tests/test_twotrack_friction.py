"""The friction-validity warning judged per side on three-dimensional vehicles (docs/model.md section 27)."""

import warnings

import numpy as np
import pytest
from test_twotrack import three_dimensional

import vehicle_ss as vs
from vehicle_ss._friction_validity import FORCE_RATIO_LIMIT, friction_force_ratio
from vehicle_ss.twotrack import TwoTrackRoad

SPEED = 25.0


@pytest.fixture(scope="module")
def truck3d():
    return three_dimensional()


def ratios(truck, r, suffix):
    m = truck.mechanics
    return friction_force_ratio(
        r.suspension_friction,
        m.suspension_stiffness,
        r.equivalent_damping,
        [r.rms[f"susp_defl_{j}{suffix}"] for j in (1, 2, 3)],
        [r.rms[f"susp_defl_rate_{j}{suffix}"] for j in (1, 2, 3)],
    )


def test_each_side_is_judged_on_its_own_deflection_and_rate(truck3d):
    road = TwoTrackRoad(vs.paper_road(), 0.0)
    with warnings.catch_warnings():
        # No warning at all: each side's suspension force includes its roll part.
        warnings.simplefilter("error", vs.FrictionLinearisationWarning)
        r = vs.random_response(truck3d, road, SPEED, suspension_friction=[0.0, 3000.0, 0.0])
    # The axle totals (the half-sum part alone) would have been outside the range (0.26 measured), each
    # side, whose force has the roll part too, is inside it (0.19 measured).
    assert ratios(truck3d, r, "")[1] > FORCE_RATIO_LIMIT > ratios(truck3d, r, "_left")[1]


def test_a_side_outside_the_range_is_named(truck3d):
    with pytest.warns(vs.FrictionLinearisationWarning, match=r"axle_2 left \(friction 2500 N.*axle_2 right"):
        r = vs.random_response(truck3d, vs.paper_road(), SPEED, suspension_friction=[0.0, 5000.0, 0.0])
    # On identical paths a side's deflection is its axle's: the side's ratio is the axle's.
    np.testing.assert_allclose(ratios(truck3d, r, "_left"), ratios(truck3d, r, ""), rtol=1e-12)
