"""PSDs of three-dimensional vehicles and per-wheel systems (docs/model.md section 27)."""

import numpy as np
import pytest
from test_twotrack import three_dimensional

import vehicle_ss as vs
from vehicle_ss.twotrack import TwoTrackRoad, chrono_coherence

SPEED = 25.0
LENGTHS = {"axle_1.contact_length": 0.15, "axle_2.contact_length": 0.2, "axle_3.contact_length": 0.3}


def gauss_grid(panels_below_40_hz=200, tail_panels=60, nodes=16):
    """Frequencies (Hz) and weights of Gauss-Legendre panels on [0, 4 kHz]: fine below 40 Hz, geometric above."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    edges = np.concatenate([np.linspace(0.0, 40.0, panels_below_40_hz + 1), np.geomspace(40.0, 4e3, tail_panels)[1:]])
    mid, half = (edges[1:] + edges[:-1]) / 2, (edges[1:] - edges[:-1]) / 2
    return (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * w).ravel()


@pytest.fixture(scope="module")
def truck3d():
    return three_dimensional().with_parameters(LENGTHS)


@pytest.mark.parametrize("coherence", [0.4, chrono_coherence("C", 1.83)], ids=["constant", "chrono C"])
def test_integral_of_the_psd_is_the_variance(truck3d, coherence):
    road = TwoTrackRoad(vs.paper_road(), coherence, path_spacing=1.83)
    f, weight = gauss_grid()
    spectrum = vs.psd(truck3d, road, SPEED, f=f)
    # The frequency method applies the same coherence at its nodes (directly where it depends on n).
    response = vs.random_response(truck3d, road, SPEED, method="frequency")
    assert set(spectrum.psd) == set(response.names)
    checked = 0
    for name in response.names:
        if not np.isfinite(response.rms[name]) or response.rms[name] == 0.0 or name.startswith("tyre_force_rate"):
            continue  # the force rates' PSDs fall as f^-2 only: their share above 4 kHz is 2e-3 (measured)
        # Panels fitted to the modes and the wheelbase oscillation; the share above 4 kHz of every other
        # output is below 1e-8 (measured 2e-15 at most with 32 nodes): 1e-7.
        assert np.sum(weight * spectrum[name]) == pytest.approx(response.variance(name), rel=1e-7), name
        checked += 1
    assert checked > 60
    assert spectrum.units["tyre_force_2_left"] == "N^2/Hz" and spectrum.units["load_transfer_1"] == "1/Hz"


def test_psd_on_identical_paths_is_the_pitch_plane_one(truck3d):
    f = np.linspace(0.0, 30.0, 301)
    plane = vs.psd(vs.tractor_semitrailer().with_parameters(LENGTHS), vs.paper_road(), SPEED, f=f)
    both = vs.psd(truck3d, vs.paper_road(), SPEED, f=f, outputs=["tyre_force_2", "tyre_force_2_left", "trailer_roll"])
    # The same pitch-plane transfer on the same filter: rounding only.
    np.testing.assert_allclose(both["tyre_force_2"], plane["tyre_force_2"], rtol=1e-12)
    np.testing.assert_allclose(both["tyre_force_2_left"], plane["tyre_force_2"] / 4, rtol=1e-12)
    assert np.all(both["trailer_roll"] == 0.0)


def test_psd_of_a_per_wheel_system_is_the_vehicle_s():
    truck = three_dimensional()
    system = vs.vehicle_system(truck)
    road = TwoTrackRoad(vs.paper_road(), 0.3)
    f = np.linspace(0.0, 20.0, 201)
    names = ["tyre_force_1_left", "tyre_force_rate_3_right", "load_transfer_2", "driver_lat_acc", "tractor_roll"]
    of_system = vs.psd(system, road, SPEED, outputs=names, f=f, axle_positions=truck.axle_positions)
    of_vehicle = vs.psd(truck, road, SPEED, outputs=names, f=f)
    for name in names:
        # The same two halves folded from the per-wheel columns: rounding only (1.7e-14 measured).
        np.testing.assert_allclose(of_system[name], of_vehicle[name], rtol=1e-10, atol=1e-12 * of_vehicle[name].max())
    assert of_vehicle["tractor_roll"].max() > 0.0


def test_unknown_output_of_a_three_dimensional_vehicle_is_named(truck3d):
    with pytest.raises(ValueError, match="unknown output 'tyre_force_9_left'"):
        vs.psd(truck3d, vs.paper_road(), SPEED, outputs="tyre_force_9_left", f=[1.0])
