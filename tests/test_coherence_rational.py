"""The rational coherence and its exact half filters (docs/model.md section 37)."""

import dataclasses
import json
import math
import pickle

import numpy as np
import pytest
from helpers import quiet_response

import vehicle_ss as vs
from vehicle_ss.cli import main

SPACING = 1.83
N = np.geomspace(1e-3, 100.0, 600)
ROADS = {
    "band-limited": vs.paper_road(),
    "first-order": vs.FirstOrderRoad(vs.iso8608("C")),
    "rational": vs.RationalRoad(1e-3, (0.02, 0.5, 20.0), (1.0,)),
}


def targets(road, p, omega_p=3.0):
    """``S (1 + gamma)/2`` and ``S (1 - gamma)/2``, the latter without the cancellation of 1 - gamma at low n."""
    x = (2.0 * math.pi * N * SPACING / omega_p) ** 2
    gamma = (1.0 + x) ** -p
    one_minus = -np.expm1(-p * np.log1p(x))
    return road.spatial_psd(N) * (1.0 + gamma) / 2.0, road.spatial_psd(N) * one_minus / 2.0


@pytest.mark.parametrize("name", sorted(ROADS))
@pytest.mark.parametrize("p", range(1, 13))  # every p rational_coherence takes (RATIONAL_COHERENCE_MAX_P)
def test_the_factorised_halves_are_the_target_psds(name, p):
    road = ROADS[name]
    two = vs.TwoTrackRoad(road, vs.rational_coherence(3.0, p, SPACING))
    assert two.coherence_fit_error == 0.0
    for half, target in zip((two.half_sum, two.half_difference), targets(road, p)):
        # Products of a few dozen exact factors: rounding only (measured 1e-14 up to p = 12).
        np.testing.assert_allclose(half.spatial_psd(N), target, rtol=1e-12)
        for speed in (1.0, 25.0):
            # The filter's own PSD, 2 |H(i 2 pi f)|^2 = Gd(f / v) / v, from its state-space arrays.
            f = half.filter_arrays(speed)
            h_u, _ = f.transfer(2j * math.pi * N * speed)
            np.testing.assert_allclose(2.0 * np.abs(h_u) ** 2, target / speed, rtol=1e-12)
            # The road's relative degree is kept: a white road rate only where the road has one.
            assert (f.d_du != 0.0) == (name == "first-order")
            assert f.order == len(half.poles)


def test_the_half_difference_has_the_zero_at_zero_frequency():
    two = vs.TwoTrackRoad(vs.paper_road(), vs.rational_coherence(3.0, 2, SPACING))
    assert 0j in two.half_difference.zeros and 0j not in two.half_sum.zeros
    assert all(np.real(root) <= 0.0 for root in two.half_difference.zeros + two.half_difference.poles)


def test_the_rational_form_is_the_coherence():
    gamma = vs.rational_coherence(2.5, 3, SPACING)
    x = (2.0 * math.pi * N) ** 2
    value = np.polynomial.polynomial.polyval(x, gamma.numerator) / np.polynomial.polynomial.polyval(
        x, gamma.denominator
    )
    np.testing.assert_allclose(gamma(N), value, rtol=1e-13)  # two polynomials of degree <= 3: rounding
    assert gamma(0.0) == 1.0
    assert gamma(2.5 / SPACING / (2.0 * math.pi)) == pytest.approx(2.0**-3, rel=1e-14)


def test_exact_agrees_with_the_coherence_applied_in_frequency():
    truck = vs.tractor_semitrailer("loaded", roll=True)
    for p in (1, 2):
        road = vs.TwoTrackRoad(vs.paper_road(), vs.rational_coherence(3.0, p, SPACING), path_spacing=SPACING)
        exact = quiet_response(truck, road, 25.0, method="exact")
        frequency = quiet_response(truck, road, 25.0, method="frequency")
        assert exact.coherence_fit_error == 0.0
        names = [k for k in exact.rms if np.isfinite(exact.rms[k])]
        assert len(names) > 50 and "tractor_roll" in names and "tyre_force_1_left" in names
        # method="frequency" integrates the coherence's part numerically: 1.5e-9 at p = 1, 2e-14 at p = 2
        # (benchmarks/validate_rational_coherence.py); the fitted filters were 1e-4 off.
        np.testing.assert_allclose(
            [exact.rms[k] for k in names], [frequency.rms[k] for k in names], rtol=1e-8, atol=0.0
        )


def test_a_coherence_or_road_not_known_rational_is_still_fitted():
    gamma = vs.rational_coherence(3.0, 1, SPACING)
    wrapped = vs.TwoTrackRoad(vs.paper_road(), lambda n: gamma(n))
    assert 0.0 < wrapped.coherence_fit_error < 1e-3  # the fit of section 15
    assert isinstance(wrapped.half_sum, vs.RationalRoad)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"p": 0}, ValueError, "p must be a whole number from 1 to 12"),
        ({"p": 1.5}, ValueError, "p must be a whole number from 1 to 12"),
        ({"p": 13}, ValueError, "exact half filters are verified up to 12"),
        ({"p": True}, ValueError, "p must be a whole number"),
        ({"omega_p": 0.0}, ValueError, "omega_p must be positive"),
        ({"omega_p": -3.0}, ValueError, "omega_p must be positive"),
        ({"omega_p": float("nan")}, ValueError, "omega_p must be finite"),
        ({"path_spacing": 0.0}, ValueError, "path_spacing must be positive (in m)"),
        ({"path_spacing": -1.8}, ValueError, "path_spacing must be positive (in m)"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, error, message):
    arguments = {"omega_p": 3.0, "p": 2, "path_spacing": SPACING, **kwargs}
    with pytest.raises(error) as raised:
        vs.rational_coherence(**arguments)
    assert message in str(raised.value)


def test_a_whole_float_p_is_taken():
    assert vs.rational_coherence(3.0, 2.0, SPACING) == vs.rational_coherence(3.0, 2, SPACING)


def test_pickling_round_trip():
    gamma = vs.rational_coherence(3.0, 2, SPACING)
    assert pickle.loads(pickle.dumps(gamma)) == gamma
    road = vs.TwoTrackRoad(vs.paper_road(), gamma, path_spacing=SPACING)
    back = pickle.loads(pickle.dumps(road))
    assert back.coherence == gamma and back.coherence_fit_error == 0.0
    np.testing.assert_array_equal(back.half_difference.spatial_psd(N), road.half_difference.spatial_psd(N))
    np.testing.assert_array_equal(back.half_sum.filter_arrays(20.0).A, road.half_sum.filter_arrays(20.0).A)


def test_two_track_profiles_are_drawn():
    road = vs.TwoTrackRoad(vs.paper_road(), vs.rational_coherence(3.0, 2, SPACING))
    profile = vs.road_profile(road, 20.0, spacing=0.05, seed=3)
    assert isinstance(profile, vs.TwoTrackProfile)
    assert profile.left.elevation.shape == profile.right.elevation.shape == (401,)
    assert np.all(np.isfinite(profile.left.slope)) and not np.allclose(profile.left.elevation, profile.right.elevation)


def test_the_cli_takes_the_rational_coherence(capsys):
    argv = ["--roll", "--load", "unloaded", "--coherence", "rational:3.0:2", "--path-spacing", "1.9", "--json"]
    assert main(argv) == 0
    record = json.loads(capsys.readouterr().out)[0]
    truck = vs.tractor_semitrailer("unloaded", roll=True)
    road = vs.TwoTrackRoad(vs.paper_road(), vs.rational_coherence(3.0, 2, 1.9), 1.9)
    r = quiet_response(truck, road, 90 / 3.6)
    np.testing.assert_allclose(record["wheels"]["dlc"], r.wheel_dlc, rtol=1e-10)  # the JSON's rounding
    assert main(["--roll", "--load", "unloaded", "--coherence", "rational:3:1"]) == 0
    out = capsys.readouterr().out
    assert "RationalCoherence(omega_p=3, p=1, spacing=" in out and "fitted" not in out


@pytest.mark.parametrize(
    "value, message",
    [
        ("rational:3.0", "takes the form rational:OMEGA_P:P"),
        ("rational:3.0:1:2", "takes the form rational:OMEGA_P:P"),
        ("rational:x:1", "takes the form rational:OMEGA_P:P"),
        ("rationally:3.0:1", "takes the form rational:OMEGA_P:P"),
        ("rational:0:1", "OMEGA_P must be positive and finite"),
        ("rational:3.0:1.5", "P must be a whole number from 1 to 12"),
        ("rational:3.0:0", "P must be a whole number from 1 to 12"),
    ],
)
def test_cli_mistakes_in_the_rational_coherence_are_one_line(capsys, value, message):
    assert main(["--roll", "--coherence", value]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


@pytest.mark.parametrize("arguments", [(1e-200, 2, 1.9), (1e300, 2, 1.9), (3.0, 2, 1e-300), (1e4, 2, 1.9)])
def test_a_corner_far_outside_road_wavelengths_is_refused(arguments):
    # Outside 1e-3 to 1e3 rad/m the factors' roots overflow or vanish (and no road has such a coherence).
    with pytest.raises(ValueError, match="omega_p / path_spacing"):
        vs.rational_coherence(*arguments)


def test_the_frequency_method_integrates_past_a_high_corner():
    # A corner of 1e3 rad/m (160 cycles/m) lies above the frequency method's default top (100 cycles/m): it now
    # integrates to 10 times the corner. Measured 1.5e-6 against the exact filters (12 % before).
    truck = vs.tractor_semitrailer("loaded", roll=True)
    road = vs.TwoTrackRoad(vs.paper_road(), vs.rational_coherence(1.9e3, 2, 1.9))
    exact = vs.random_response(truck, road, 25.0)
    frequency = vs.random_response(truck, road, 25.0, method="frequency")
    for name in ("load_transfer_1", "trailer_roll", "tyre_force_2_left"):
        assert frequency.rms[name] == pytest.approx(exact.rms[name], rel=1e-5), name


def test_the_roads_parameters_are_columns_of_the_sensitivity_on_exact_factors():
    # Each half is an exact spectral factor, formed again at a moved gd0, nc or nh (no fit to differentiate).
    truck = vs.tractor_semitrailer("loaded", roll=True)
    path, coherence = vs.paper_road(), vs.rational_coherence(3.0, 2, 1.9)
    s = vs.sensitivity(truck, vs.TwoTrackRoad(path, coherence), 25.0)
    outputs = ["load_transfer_1", "trailer_roll", "tyre_force_2_left", "driver_lat_acc"]
    rows = [s.outputs.index(o) for o in outputs]
    for name in ("gd0", "nc", "nh"):
        q = s.parameters.index(name)
        value = s.parameter_values[q]

        def rms(step, name=name, value=value):
            road = vs.TwoTrackRoad(dataclasses.replace(path, **{name: value + step}), coherence)
            response = vs.random_response(truck, road, 25.0)
            return np.array([response.rms[o] for o in outputs])

        h = 1e-4 * value
        # Richardson on central differences: truncation ~h^4, rounding ~1e-12 / 1e-4 (measured 3e-7 at worst, nh).
        reference = (8.0 * (rms(h) - rms(-h)) - (rms(2 * h) - rms(-2 * h))) / (12.0 * h)
        np.testing.assert_allclose(s.derivative[rows, q], reference, rtol=1e-6)
    # The RMS is proportional to sqrt(gd0) (no friction): elasticity 1/2.
    np.testing.assert_allclose(s.elasticity[rows, s.parameters.index("gd0")], 0.5, atol=1e-9)
