"""The Pade accuracy of a three-dimensional response takes the roll system's error too (docs/model.md section 20)."""

import numpy as np
import pytest

import vehicle_ss as vs


def test_the_roll_systems_pade_error_is_reported():
    truck = vs.tractor_semitrailer("loaded", roll=True)
    road = vs.TwoTrackRoad(vs.paper_road(), 0.5)
    # At 1 m/s the delays are 5-7 s: 64 states per delay miss the roll rates by 38 % (the pitch plane's worst is
    # 3.8 %); the warning used to name the pitch plane's alone.
    with pytest.warns(vs.PadeAccuracyWarning, match="roll_rate"):
        pade = vs.random_response(truck, road, 1.0, method="pade")
    exact = vs.random_response(truck, road, 1.0)
    worst = max(abs(pade.rms[k] / exact.rms[k] - 1.0) for k in exact.rms if np.isfinite(exact.rms[k]) and exact.rms[k])
    error, name = pade.pade_error
    assert name in pade.names and "roll" in name
    # The half's own error, of its own RMS: the combined outputs' worst is of the same size (measured 0.383 both).
    assert error == pytest.approx(worst, rel=0.05)
