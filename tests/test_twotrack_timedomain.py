"""The time domain of three-dimensional vehicles on two wheel paths: per-wheel lift-off, ensembles against Lyapunov."""

import warnings

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss.timedomain import wheel_system

SPEED = 25.0


@pytest.fixture(scope="module")
def truck3d():
    # Unloaded: its body roll (2.9 Hz, damping 0.04) decays in a 9.5 s
    # transient; the loaded one's (0.99 Hz, 0.02) needs 74 s.
    return vs.tractor_semitrailer("unloaded", roll=True)


@pytest.fixture(scope="module")
def two_track():
    road = vs.TwoTrackRoad(vs.paper_road(), 0.5, path_spacing=1.8)
    return road, vs.road_profile(road, 300.0, 0.01, seed=4)


def test_the_wheel_system_is_the_joined_equations_of_motion(truck3d):
    system = wheel_system(truck3d)
    N = system.mass.shape[0]
    K, C = system.suspension_stiffness.copy(), system.suspension_damping.copy()
    K[system.slots, system.slots] += system.tyre_stiffness
    C[system.slots, system.slots] += system.tyre_damping
    A = np.block([[np.zeros((N, N)), np.eye(N)], [-np.linalg.solve(system.mass, K), -np.linalg.solve(system.mass, C)]])
    # The same matrix from the pitch-plane and roll state spaces, transformed
    # (measured 1e-16 relative: rounding).
    np.testing.assert_allclose(system.linear.A, A, atol=1e-12 * np.max(np.abs(A)))
    assert np.all(system.loads == np.repeat(np.array(truck3d.static_tyre_loads) / 2, 2))


def test_on_one_path_a_three_dimensional_vehicle_runs_as_the_pitch_plane_one(truck3d):
    profile = vs.road_profile(vs.paper_road(), 60.0, 0.01, seed=3)
    flat = vs.simulate(vs.tractor_semitrailer("unloaded"), profile, SPEED)
    rolling = vs.simulate(truck3d, profile, SPEED)
    for name, values in flat.outputs.items():
        # One similarity transform of the same system: measured 2e-14 of the peak.
        np.testing.assert_allclose(rolling.outputs[name], values, atol=1e-12 * np.max(np.abs(values)), err_msg=name)
    for j in (1, 2, 3):
        half = 0.5 * rolling.outputs[f"tyre_force_{j}"]
        np.testing.assert_allclose(rolling.outputs[f"tyre_force_{j}_left"], half, atol=1e-9 * np.max(np.abs(half)))
    assert np.max(np.abs(rolling.outputs["trailer_roll"])) < 1e-15  # rad: no roll excitation
    np.testing.assert_array_equal(rolling.wheel_road[:, 0], rolling.wheel_road[:, 1])


def test_on_two_paths_the_wheels_add_to_the_axle(truck3d, two_track):
    _, profile = two_track
    sim = vs.simulate(truck3d, profile, SPEED)
    loads = truck3d.static_tyre_loads
    for j in (1, 2, 3):
        left, right = sim.outputs[f"tyre_force_{j}_left"], sim.outputs[f"tyre_force_{j}_right"]
        scale = np.max(np.abs(left))
        np.testing.assert_allclose(left + right, sim.outputs[f"tyre_force_{j}"], atol=1e-9 * scale)
        np.testing.assert_allclose((left - right) / loads[j - 1], sim.outputs[f"load_transfer_{j}"], atol=1e-12)
    assert np.max(np.abs(sim.outputs["trailer_roll"])) > 1e-3  # rad: the paths differ, the vehicle rolls
    assert sim.wheel_road.shape == (3, 2, sim.time.size)
    np.testing.assert_allclose(sim.road, sim.wheel_road.mean(axis=1))
    # The leading axle's left wheel starts where the left path does, the wheelbase in.
    start = int(round(np.max(truck3d.axle_positions) / profile.spacing))
    # (The offsets are wheelbases over the spacing, whole to rounding: 1e-9 relative.)
    assert sim.wheel_road[0, 0, 0] == pytest.approx(profile.left.elevation[start], rel=1e-9)
    assert sim.wheel_road[2, 1, 0] == pytest.approx(profile.right.elevation[0], rel=1e-9)


def test_pitch_plane_vehicle_on_two_paths_runs_on_the_half_sum(two_track):
    road, profile = two_track
    flat = vs.tractor_semitrailer("unloaded")
    a = vs.simulate(flat, profile, SPEED)
    b = vs.simulate(flat, profile.half_sum, SPEED)
    for name in a.outputs:
        np.testing.assert_array_equal(a.outputs[name], b.outputs[name])


def test_each_wheel_leaves_the_road_by_itself_and_never_pulls_it(truck3d, two_track):
    _, profile = two_track
    sim = vs.simulate(truck3d, profile, SPEED, lift_off=True)
    loads = truck3d.static_tyre_loads
    off_alone = 0
    for j in range(3):
        for side, name in enumerate(("left", "right")):
            contact = sim.outputs[f"tyre_force_{j + 1}_{name}"] + loads[j] / 2.0
            assert contact.min() >= 0.0
            np.testing.assert_array_equal(sim.wheel_in_contact[j, side], contact > 0.0)
        off_alone += np.sum(sim.wheel_in_contact[j, 0] != sim.wheel_in_contact[j, 1])
        np.testing.assert_array_equal(sim.in_contact[j], sim.wheel_in_contact[j].any(axis=0))
    assert off_alone > 0  # one wheel of an axle off while the other is on
    fraction = sim.wheel_lift_off_fraction_after(2.0)
    assert fraction.shape == (3, 2) and fraction[2].min() > 0.02


def test_lift_off_that_never_happens_is_the_linear_run(truck3d):
    profile = vs.road_profile(vs.TwoTrackRoad(vs.BandLimitedRoad(vs.iso8608("A")), 0.5), 60.0, 0.01, seed=3)
    linear = vs.simulate(truck3d, profile, SPEED)
    stepped = vs.simulate(truck3d, profile, SPEED, lift_off=True)
    assert np.all(stepped.wheel_in_contact)
    for name, values in linear.outputs.items():
        scale = np.max(np.abs(values))
        # RK4 (required_substeps) against the exact first-order hold: as the
        # pitch-plane test measures (2e-8 there), 1e-6 of the peak.
        assert np.max(np.abs(stepped.outputs[name] - values)) < 1e-6 * scale, name


def test_outputs_subset_keeps_the_wheel_contact(truck3d, two_track):
    _, profile = two_track
    full = vs.simulate(truck3d, profile, SPEED, lift_off=True)
    some = vs.simulate(truck3d, profile, SPEED, lift_off=True, outputs=["trailer_roll", "tyre_force_2_left"])
    assert set(some.outputs) == {"trailer_roll", "tyre_force_2_left"}
    np.testing.assert_array_equal(some.wheel_in_contact, full.wheel_in_contact)
    np.testing.assert_array_equal(some.outputs["trailer_roll"], full.outputs["trailer_roll"])


def test_the_ensemble_of_a_three_dimensional_vehicle_agrees_with_lyapunov(truck3d):
    road = vs.TwoTrackRoad(vs.BandLimitedRoad(vs.iso8608("B")), 0.5, path_spacing=1.8)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.ProfileBandwidthWarning)  # 0.05 m resolves the 10 cycles/m roll-off
        e = vs.simulate_ensemble(truck3d, road, SPEED, duration=20.0, realisations=12, seed=2, spacing=0.05, workers=1)
    exact = vs.random_response(truck3d, road, SPEED)
    for name in (
        "tyre_force_1_left",
        "tyre_force_2_right",
        "tyre_force_3_left",
        "trailer_roll",
        "axle_2_roll",
        "load_transfer_3",
        "driver_lat_acc",
        "driver_acc",
        "susp_defl_3_right",
    ):
        # 12 realisations: the studentised error is t with 11 degrees of
        # freedom, beyond 4.44 with probability 1e-3 (a fixed seed: the test is
        # deterministic); the road's linear interpolation at 0.05 m biases the
        # RMS far less than the standard errors of 1-3 %.
        z = (e.rms[name] - exact.rms[name]) / e.rms_standard_error[name]
        assert abs(z) < 4.44, (name, z)
        assert e.rms_standard_error[name] < 0.05 * e.rms[name], name
    assert e.wheel_lift_off_fraction.shape == (3, 2) and np.all(e.wheel_lift_off_fraction == 0.0)


def test_the_ensemble_counts_lift_off_per_wheel(truck3d):
    road = vs.TwoTrackRoad(vs.paper_road(), 0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.ProfileBandwidthWarning)
        e = vs.simulate_ensemble(
            truck3d, road, SPEED, duration=10.0, realisations=4, seed=1, spacing=0.05, lift_off=True, workers=1
        )
    # The trailer axle's wheels leave the road ~24 % of the time each, the
    # whole axle (both at once) less often; the steer axle never.
    assert np.all(e.wheel_lift_off_fraction[2] > 0.1) and np.all(e.wheel_lift_off_fraction[0] == 0.0)
    assert e.lift_off_fraction[2] < e.wheel_lift_off_fraction[2].min()
    assert np.all(e.wheel_lift_off_rate_per_km[2] > 50.0)
    assert np.all(e.wheel_lift_off_fraction_standard_error[2] > 0.0)
    # Bitwise the same in threads (each realisation its own spawned stream).
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.ProfileBandwidthWarning)
        again = vs.simulate_ensemble(
            truck3d, road, SPEED, duration=10.0, realisations=4, seed=1, spacing=0.05, lift_off=True, workers=2
        )
    assert dict(again.rms) == dict(e.rms)
    np.testing.assert_array_equal(again.wheel_lift_off_rate_per_km, e.wheel_lift_off_rate_per_km)


def test_on_a_one_track_road_the_ensemble_does_not_roll(truck3d):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.ProfileBandwidthWarning)
        e = vs.simulate_ensemble(truck3d, vs.paper_road(), SPEED, duration=2.0, realisations=2, seed=3, spacing=0.05)
    assert e.rms["trailer_roll"] < 1e-15 and e.rms["load_transfer_3"] < 1e-12  # coherence 1: no roll input
    assert e.rms["tyre_force_3_left"] == pytest.approx(0.5 * e.rms["tyre_force_3"], rel=1e-9)


def test_pitch_plane_time_domain_is_bitwise_what_it_was():
    # Numbers of the version before two tracks (same calls, same seeds).
    truck = vs.tractor_semitrailer("unloaded")
    profile = vs.road_profile(vs.paper_road(), 60.0, 0.01, seed=3)
    assert vs.simulate(truck, profile, SPEED).outputs["tyre_force_2"][2000] == 69836.69280949708
    nonlinear = vs.simulate(truck, profile, SPEED, lift_off=True)
    assert nonlinear.outputs["tyre_force_3"][2000] == 34569.145780558676
    assert nonlinear.outputs["driver_acc"][1500] == -0.8487062521835169
    assert nonlinear.wheel_road is None and nonlinear.wheel_lift_off_fraction is None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        e = vs.simulate_ensemble(
            truck, vs.paper_road(), SPEED, duration=2.0, realisations=2, seed=5, spacing=0.05, lift_off=True, workers=1
        )
        assert e.rms["tyre_force_3"] == 26995.12361705629 and e.lift_off_fraction[2] == 0.1935
        assert e.wheel_lift_off_fraction is None
        # On a TwoTrackRoad a pitch-plane vehicle runs on the half-sum, as before.
        on_two = vs.simulate_ensemble(
            truck, vs.TwoTrackRoad(vs.paper_road(), 0.5), SPEED, duration=2.0, realisations=2, seed=5, spacing=0.05
        )
        # The linear run's blocked kernel (issue 27) sums each output in another order: to rounding, not bitwise
        # (measured: 1 ulp); 1e-12 is the bound the project keeps for every existing number.
        assert on_two.rms["tyre_force_3"] == pytest.approx(33009.832745111926, rel=1e-12)


def test_friction_and_bump_stops_per_side_on_one_path_are_the_axles(truck3d):
    """Half the axle's friction and stop on each side: on one path both sides move alike, as the axle."""
    profile = vs.road_profile(vs.paper_road(), 40.0, 0.01, seed=6)
    flat = vs.tractor_semitrailer("unloaded")
    options = dict(suspension_friction=2000.0, bump_stop=0.01, lift_off=True, substeps=4)
    a = vs.simulate(flat, profile, SPEED, **options)
    b = vs.simulate(truck3d, profile, SPEED, **options)
    for name in ("tyre_force_1", "tyre_force_3", "susp_defl_2", "driver_acc", "trailer_pitch_acc"):
        scale = np.max(np.abs(a.outputs[name]))
        # The same equations in other coordinates (RK4, same steps): measured 1e-12 of the peak.
        np.testing.assert_allclose(b.outputs[name], a.outputs[name], atol=1e-9 * scale, err_msg=name)
    assert np.max(np.abs(b.outputs["trailer_roll"])) < 1e-12
    assert np.max(np.abs(a.outputs["susp_defl_2"])) > 0.01  # the stops were reached


def test_friction_on_two_paths_lowers_the_roll(truck3d, two_track):
    _, profile = two_track
    free = vs.simulate(truck3d, profile, SPEED)
    rubbing = vs.simulate(truck3d, profile, SPEED, suspension_friction=2000.0)
    # Friction damps the lightly damped body roll (paired: the same profile).
    assert rubbing.rms_after("trailer_roll", 2.0) < 0.95 * free.rms_after("trailer_roll", 2.0)


def test_ensembles_take_friction_and_bump_stops_per_side(truck3d):
    road = vs.TwoTrackRoad(vs.paper_road(), 0.5, path_spacing=1.8)
    options = dict(duration=2.0, realisations=2, seed=8, spacing=0.05, progress=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.ProfileBandwidthWarning)  # a coarse, quick run
        free = vs.simulate_ensemble(truck3d, road, SPEED, **options)
        stopped = vs.simulate_ensemble(truck3d, road, SPEED, bump_stop=0.003, **options)
        rubbing = vs.simulate_ensemble(truck3d, road, SPEED, suspension_friction=[0.0, 4000.0, 4000.0], **options)
    # The same roads (same seed): stops at 3 mm (under half the free RMS) hold the travel.
    assert stopped.rms["susp_defl_2_left"] < 0.9 * free.rms["susp_defl_2_left"]
    assert stopped.wheel_lift_off_fraction.shape == (3, 2)
    # The linear reference linearises the friction per side: damping added on axles 2 and 3 only
    # (tens of kN s/m: far above the 1 kN s/m margin).
    damping = np.asarray(rubbing.linear.equivalent_damping)  # the axles' total, N s/m
    dampers = np.array([axle.suspension_damping for axle in truck3d.axles])
    assert damping[0] == dampers[0] and np.all(damping[1:] > dampers[1:] + 1e3)
    assert rubbing.rms["susp_defl_rate_3_right"] < free.rms["susp_defl_rate_3_right"]


@pytest.mark.slow  # 5 s: eight realisations with friction
def test_friction_per_side_ensemble_agrees_with_the_per_side_linearisation(truck3d):
    road = vs.TwoTrackRoad(vs.paper_road(), 0.5, path_spacing=1.8)
    friction = [0.0, 6000.0, 6000.0]  # N per axle, half each side
    e = vs.simulate_ensemble(
        truck3d, road, SPEED, 20.0, 8, seed=7, spacing=0.02, suspension_friction=friction, progress=False
    )
    free = vs.random_response(truck3d, road, SPEED)
    # The friction's force ratio is 0.35 on axles 2 and 3, its share of the
    # damping 0.37 (benchmark (d) of docs/two-track-time-domain.md): in that
    # band docs/friction-validity.md measured the pitch-plane linearisation
    # within 5.0 % on tyre forces and 12.4 % on suspension rates; two
    # standard errors on top (8 realisations: about 1 % each).
    for name, bound in (
        ("tyre_force_2_left", 0.05),
        ("tyre_force_3_right", 0.05),
        ("susp_defl_rate_2_left", 0.124),
        ("susp_defl_rate_3_right", 0.124),
    ):
        error = abs(e.rms[name] / e.linear.rms[name] - 1.0)
        assert error < bound + 2.0 * e.rms_standard_error[name] / e.rms[name], (name, error)
    # ... and the friction matters: the rates are 19 % below the frictionless ones.
    for name in ("susp_defl_rate_2_left", "susp_defl_rate_3_right"):
        assert e.rms[name] < 0.9 * free.rms[name], name


def test_the_lift_off_rate_warning_judges_each_wheel(truck3d):
    # Three real poles: the tyre-force rate has a finite variance on this road
    # (point contacts), so the share of it inside the band is a number.
    road = vs.RationalRoad(1e-3, (0.01, 1.0, 5.0))
    flat = vs.tractor_semitrailer("unloaded")
    axle_share, axle_needed = vs.timedomain.rate_content_share(flat, road, SPEED, 0.3)
    share, needed = vs.timedomain.rate_content_share(truck3d, road, SPEED, 0.3)
    # One path: each wheel's rate is half its axle's, so its share is the
    # axle's (the same integrals: rounding, 1e-12).
    assert share.shape == needed.shape == (3, 2)
    np.testing.assert_allclose(share, np.repeat(axle_share[:, None], 2, axis=1), rtol=1e-12)
    np.testing.assert_allclose(needed, np.repeat(axle_needed[:, None], 2, axis=1), rtol=1e-12)
    # Two paths of coherence 0.5: the roll half's rate lies lower in
    # frequency, so each wheel's share differs from its axle's total's; the
    # sides are alike (a symmetric vehicle).
    two = vs.TwoTrackRoad(road, 0.5, path_spacing=1.8)
    share, _ = vs.timedomain.rate_content_share(truck3d, two, SPEED, 0.3)
    np.testing.assert_allclose(share[:, 0], share[:, 1], rtol=1e-12)
    assert np.all((0.0 < share) & (share < vs.timedomain.RATE_CONTENT_SHARE))
    assert np.all(np.abs(share[:, 0] - axle_share) > 1e-3)
    with pytest.warns(vs.ProfileBandwidthWarning, match=r"of wheel 1 left's tyre-force rate RMS"):
        vs.simulate_ensemble(truck3d, two, SPEED, 1.0, 2, seed=1, spacing=0.3, lift_off=True, progress=False)


def test_contact_windows_apply_in_each_path_as_in_the_pitch_plane():
    # A three-dimensional vehicle takes tyre contact lengths (docs/model.md section 27); the time domain averages
    # each path over each tyre's window as the pitch plane does. On one path it must then run as the pitch-plane
    # vehicle with the same windows (the same similarity transform as above: 1e-12 of the peak), and on two
    # paths each wheel's road is its own path's running mean.
    lengths = {"axle_1.contact_length": 0.2, "axle_2.contact_length": 0.3, "axle_3.contact_length": 0.3}
    flat = vs.tractor_semitrailer("unloaded").with_parameters(lengths)
    rolling = vs.tractor_semitrailer("unloaded", roll=True).with_parameters(lengths)
    profile = vs.road_profile(vs.paper_road(), 60.0, 0.01, seed=3)
    plain, windowed = vs.simulate(flat, profile, SPEED), vs.simulate(rolling, profile, SPEED)
    for name, values in plain.outputs.items():
        np.testing.assert_allclose(windowed.outputs[name], values, atol=1e-12 * np.max(np.abs(values)), err_msg=name)
    np.testing.assert_allclose(windowed.wheel_road[:, 0], plain.road, atol=1e-15)
    road = vs.TwoTrackRoad(vs.paper_road(), 0.5, path_spacing=1.8)
    paths = vs.road_profile(road, 60.0, 0.01, seed=5)
    left = vs.simulate(flat, paths.left, SPEED)
    both = vs.simulate(rolling, paths, SPEED)
    np.testing.assert_allclose(both.wheel_road[:, 0], left.road, atol=1e-15)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.ProfileBandwidthWarning)
        e = vs.simulate_ensemble(rolling, road, SPEED, duration=2.0, realisations=2, seed=3, spacing=0.05)
    assert np.all(np.isfinite(list(e.rms.values())))
