"""Road models: ISO 8608, PSDs, shaping filters (MODEL.md section 5)."""

import math

import numpy as np
import pytest

import vehicle_ss as vs


def test_iso8608_class_means_and_limits():
    assert vs.iso8608("A") == 16e-6
    assert vs.iso8608("c") == 256e-6
    assert vs.iso8608("H") == pytest.approx(262144e-6)
    # Limits are the geometric midpoints: 32e-6 belongs to A, just above to B.
    assert vs.iso8608_class(32e-6) == "A"
    assert vs.iso8608_class(32.001e-6) == "B"
    assert vs.iso8608_class(100e-6) == "B"
    assert vs.iso8608_class(1e-3) == "D"
    assert vs.iso8608_class(1.0) == "H"
    with pytest.raises(ValueError, match="road_class must be one of ABCDEFGH"):
        vs.iso8608("Z")


def test_paper_road_is_class_c():
    road = vs.paper_road()
    assert road.gd0 == pytest.approx(15e-6 / (2 * math.pi * 0.01), rel=1e-12)
    assert road.gd0 == pytest.approx(2.39e-4, rel=2e-3)
    assert vs.iso8608_class(road.gd0) == "C"
    assert (road.nc, road.nh) == (0.01, 10.0)


@pytest.mark.parametrize("road", [vs.FirstOrderRoad(vs.iso8608("B"), nc=0.02), vs.BandLimitedRoad(vs.iso8608("D"), nc=0.005, nh=5.0), vs.paper_road()])
@pytest.mark.parametrize("speed", [5.0, 25.0, 33.3])
def test_shaping_filter_reproduces_the_temporal_psd(road, speed):
    f = np.logspace(-3, 3, 61)
    filt = road.filter(speed)
    Hu, Hdu = filt.transfer(2j * np.pi * f)
    # Unit-intensity noise: one-sided PSD of the filter output is 2 |H|^2.
    np.testing.assert_allclose(2 * np.abs(Hu) ** 2, road.temporal_psd(f, speed), rtol=1e-10)
    np.testing.assert_allclose(Hdu, 2j * np.pi * f * Hu, rtol=1e-10)
    # Gu(f) = Gd(f/v)/v
    np.testing.assert_allclose(road.temporal_psd(f, speed), road.spatial_psd(f / speed) / speed, rtol=1e-14)
    system = road.shaping_filter(speed)
    assert system.input_labels == ["w"] and system.output_labels == ["u", "du"]
    np.testing.assert_allclose(system(2j * np.pi * f[10])[:, 0], [Hu[10], Hdu[10]], rtol=1e-10)


def test_white_velocity_intensity():
    road = vs.FirstOrderRoad(vs.iso8608("C"))
    v = 20.0
    q = road.noise_intensity(v)
    assert q == pytest.approx(2 * math.pi**2 * 256e-6 * 0.01 * v)
    # Far above the low cut the road velocity PSD is white at 2 q = 4 pi^2 Gd(n0) n0^2 v.
    f = 50.0
    assert (2 * math.pi * f) ** 2 * road.temporal_psd(f, v) == pytest.approx(2 * q, rel=1e-4)


def test_first_order_displacement_variance():
    """var(u) = int Gd dn = Gd(n0) n0^2 pi / (2 nc), at any speed."""
    road = vs.FirstOrderRoad(vs.iso8608("C"), nc=0.03)
    filt = road.filter(17.0)
    a = -filt.A[0, 0]
    assert filt.b[0] ** 2 / (2 * a) == pytest.approx(256e-6 * 0.01 * math.pi / (2 * 0.03), rel=1e-12)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: vs.FirstOrderRoad(-1e-6), "gd0 must be positive"),
        (lambda: vs.FirstOrderRoad(1e-6, nc=0.0), "nc must be positive"),
        (lambda: vs.BandLimitedRoad(float("nan")), "gd0 must be finite"),
        (lambda: vs.BandLimitedRoad(1e-6, nh=-2.0), "nh must be positive"),
        (lambda: vs.paper_road().temporal_psd([1.0], 0.0), "speed must be positive"),
        (lambda: vs.paper_road().spatial_psd([-1.0]), "non-negative"),
    ],
)
def test_bad_road_input(make, message):
    with pytest.raises(ValueError, match=message):
        make()
