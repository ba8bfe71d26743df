"""Road profiles and time-domain simulation, linear and nonlinear."""

import numpy as np
import pytest
from scipy.signal import welch

import vehicle_ss as vs


@pytest.fixture(scope="module")
def paper_profile():
    return vs.road_profile(vs.paper_road(), 1500.0, 0.01, seed=11)


def test_profile_has_the_road_psd_and_is_reproducible(paper_profile):
    road = vs.paper_road()
    f, G = welch(paper_profile.elevation, fs=1.0 / paper_profile.spacing, nperseg=4096)
    band = (f > 0.05) & (f < 8.0)
    ratio = G[band] / road.spatial_psd(f[band])
    # About 70 averaged Welch segments: each bin scatters by ~12 %, the
    # median of ~330 bins by ~1 %; the band edges lose little to leakage.
    assert abs(np.median(ratio) - 1.0) < 0.05
    assert np.percentile(ratio, 5) > 0.6 and np.percentile(ratio, 95) < 1.4
    again = vs.road_profile(road, 100.0, 0.01, seed=11)
    np.testing.assert_array_equal(again.elevation, paper_profile.elevation[: again.elevation.size])
    # The exact slope (band-limited road: finite slope variance) has the
    # stationary variance c_du P c_du^T. Its correlation length is about
    # 1/(2 pi nh) = 1.6 cm, so 1500 m pin the sample variance to ~1 %.
    f1 = road.filter(1.0)
    import scipy.linalg

    P = scipy.linalg.solve_continuous_lyapunov(f1.A, -np.outer(f1.b, f1.b))
    assert np.var(paper_profile.slope) == pytest.approx(f1.c_du @ P @ f1.c_du, rel=0.05)


def test_linear_simulation_matches_the_lyapunov_rms(paper_profile):
    truck = vs.tractor_semitrailer()
    sim = vs.simulate(truck, paper_profile, 25.0)
    exact = vs.random_response(truck, vs.paper_road(), 25.0)
    for name in ("tyre_force_1", "tyre_force_2", "tyre_force_3", "driver_acc", "susp_defl_2"):
        # 59 s of record against correlation times of 0.05-0.5 s: the
        # sample RMS scatters by a few per cent (measured within 0.5 %).
        assert sim.rms(name, skip=5.0) == pytest.approx(exact.rms[name], rel=0.08), name
    assert np.all(sim.in_contact)


def test_runge_kutta_run_equals_lsim_when_nothing_is_nonlinear():
    truck = vs.tractor_semitrailer()
    profile = vs.road_profile(vs.BandLimitedRoad(vs.iso8608("A")), 60.0, 0.01, seed=3)
    linear = vs.simulate(truck, profile, 25.0)
    # Lift-off enabled but no wheel leaves a class A road: the same motion.
    stepped = vs.simulate(truck, profile, 25.0, lift_off=True, substeps=1)
    assert np.all(stepped.in_contact)
    for name, values in linear.outputs.items():
        scale = np.max(np.abs(values))
        if scale > 0:
            # RK4 at 0.4 ms against exact piecewise-linear input: measured 2e-8.
            assert np.max(np.abs(stepped.outputs[name] - values)) < 1e-6 * scale, name


def test_wheels_leave_the_road_and_never_pull_it():
    truck = vs.tractor_semitrailer("unloaded")
    profile = vs.road_profile(vs.BandLimitedRoad(vs.iso8608("C")), 120.0, 0.01, seed=5)
    linear = vs.simulate(truck, profile, 25.0)
    nonlinear = vs.simulate(truck, profile, 25.0, lift_off=True)
    loads = truck.static_tyre_loads
    for j in range(3):
        contact = nonlinear.outputs[f"tyre_force_{j + 1}"] + loads[j]
        assert contact.min() >= 0.0
        np.testing.assert_array_equal(nonlinear.in_contact[j], contact > 0.0)
    assert (linear.outputs["tyre_force_3"] + loads[2]).min() < 0.0  # the linear tyre pulls
    assert nonlinear.lift_off_fraction(skip=2.0)[2] > 0.05


def test_some_dry_friction_lowers_the_tyre_forces_too_much_raises_them():
    """The paper: some friction reduces the dynamic wheel load fluctuations.

    Same profile for every run (paired comparison): measured RMS ratios to
    no friction were 0.96-0.98 at 2 kN and 1.16 on axle 1 at 8 kN.
    """
    truck = vs.tractor_semitrailer()
    profile = vs.road_profile(vs.BandLimitedRoad(vs.iso8608("C")), 150.0, 0.01, seed=4)
    base = vs.simulate(truck, profile, 25.0)
    some = vs.simulate(truck, profile, 25.0, suspension_friction=2000.0)
    much = vs.simulate(truck, profile, 25.0, suspension_friction=8000.0)
    ratio = [some.rms(f"tyre_force_{j}", 2.0) / base.rms(f"tyre_force_{j}", 2.0) for j in (1, 2, 3)]
    assert all(r < 0.995 for r in ratio), ratio
    assert much.rms("tyre_force_1", 2.0) > 1.05 * base.rms("tyre_force_1", 2.0)
    assert much.rms("susp_defl_2", 2.0) < some.rms("susp_defl_2", 2.0) < base.rms("susp_defl_2", 2.0)


@pytest.mark.parametrize(
    "call, error, message",
    [
        (lambda p: vs.simulate(vs.tractor_semitrailer(), p, 0.0), ValueError, "speed must be positive"),
        (lambda p: vs.simulate(vs.tractor_semitrailer(), p, 20.0, suspension_friction=-1.0), ValueError, "suspension_friction"),
        (lambda p: vs.simulate(vs.tractor_semitrailer(), p, 20.0, lift_off=True, substeps=0), ValueError, "substeps"),
        (lambda p: vs.simulate(vs.tractor_semitrailer(), vs.road_profile(vs.paper_road(), 5.0), 20.0), ValueError, "shorter than the vehicle"),
        (lambda p: vs.simulate(vs.tractor_semitrailer(), p.elevation, 20.0), TypeError, "profile must be a RoadProfile"),
        (lambda p: vs.road_profile(vs.paper_road(), -1.0), ValueError, "length must be positive"),
        (lambda p: vs.road_profile("C", 10.0), TypeError, "road must be a road model"),
    ],
)
def test_bad_simulation_input(call, error, message):
    profile = vs.road_profile(vs.paper_road(), 30.0, 0.05, seed=0)
    with pytest.raises(error, match=message):
        call(profile)
