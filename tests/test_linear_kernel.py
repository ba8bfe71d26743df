"""The linear time domain's blocked kernel and ``simulate(outputs=...)`` on every path (issue 27, item 4)."""

import warnings

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss import _kernels
from vehicle_ss import timedomain as td


def _system(nx, ni, ny, seed):
    """A stable discrete system (spectral radius 0.95) with random input and output rows."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((nx, nx))
    Ad = 0.95 * A / np.max(np.abs(np.linalg.eigvals(A)))
    B0, B1 = rng.standard_normal((nx, ni)), rng.standard_normal((nx, ni))
    C, D = rng.standard_normal((ny, nx)), rng.standard_normal((ny, ni))
    return tuple(np.ascontiguousarray(a) for a in (Ad, B0, B1, C, D)), rng


@pytest.mark.parametrize(
    "nx, ni, ny",
    [
        (12, 6, 35),  # the tractor-semitrailer's sizes
        (5, 3, 3),  # odd: the single rows after the pairs, fewer than four columns
        (4, 1, 1),  # the road-roughness index's quarter car: one input, one output
    ],
)
def test_the_blocked_kernel_is_the_first_order_hold_recursion(nx, ni, ny):
    (Ad, B0, B1, C, D), rng = _system(nx, ni, ny, seed=nx)
    K = 700  # two full blocks of 256 samples and a partial one
    inputs = np.ascontiguousarray(rng.standard_normal((ni, K)))
    x0 = rng.standard_normal(nx)
    out = np.empty((ny, K))
    last = _kernels.linear_steps(x0, inputs, Ad, B0, B1, C, D, out)
    x, expected = x0.copy(), np.empty((ny, K))
    for k in range(K):
        if k > 0:
            x = Ad @ x + B0 @ inputs[:, k - 1] + B1 @ inputs[:, k]
        expected[:, k] = C @ x + D @ inputs[:, k]
    # Rounding only (the sums in another order): measured 6e-16 to 9e-16 of the peak;
    # 1e-13 leaves room for other machines' vector widths.
    scale = np.max(np.abs(expected))
    assert np.max(np.abs(out - expected)) <= 1e-13 * scale
    np.testing.assert_allclose(last, x, rtol=0, atol=1e-13 * np.max(np.abs(x)))
    # The inputs split into u and du rows give the same numbers, bitwise.
    split = np.empty((ny, K))
    _kernels.linear_run(x0, inputs[: ni // 2 + 1].copy(), inputs[ni // 2 + 1 :].copy(), Ad, B0, B1, C, D, split)
    np.testing.assert_array_equal(split, out)
    # In two chunks (the second starting at the first's last sample, as the
    # ensembles stream): the same histories, bitwise.
    first, second = np.empty((ny, 300)), np.empty((ny, K - 299))
    middle = _kernels.linear_steps(x0, np.ascontiguousarray(inputs[:, :300]), Ad, B0, B1, C, D, first)
    _kernels.linear_steps(middle, np.ascontiguousarray(inputs[:, 299:]), Ad, B0, B1, C, D, second)
    np.testing.assert_array_equal(np.hstack([first, second[:, 1:]]), out)


def test_the_road_read_inside_the_loop_is_the_interpolated_road():
    """The linear run reads the profile in its loop: the heights and outputs of the array path, bitwise."""
    truck = vs.tractor_semitrailer("unloaded")
    profile = vs.road_profile(vs.paper_road(), 40.0, 0.01, seed=2)
    speed = 20.0
    sim = vs.simulate(truck, profile, speed)
    offsets = np.asarray(truck.axle_positions) / profile.spacing  # as simulate rounds them
    lags = np.max(offsets) - offsets
    index = np.arange(sim.time.size)[None, :] + lags[:, None]
    u = np.interp(index, np.arange(profile.elevation.size), profile.elevation)
    du = speed * np.interp(index, np.arange(profile.slope.size), profile.slope)
    np.testing.assert_array_equal(sim.road, u)
    dynamics = td._dynamics(truck, profile.spacing / speed, False, np.zeros(3), 0.01, np.full(3, np.inf), 1)
    values = np.empty((len(dynamics.names), sim.time.size))
    dynamics.run(dynamics.start(u[:, 0]), np.ascontiguousarray(u), np.ascontiguousarray(du), values)
    for i, name in enumerate(dynamics.names):
        np.testing.assert_array_equal(sim.outputs[name], values[i], err_msg=name)


def _cab():
    return vs.tractor_semitrailer("loaded", cab=True)


def _truck3d():
    return vs.tractor_semitrailer("unloaded", roll=True)


# Each path of simulate, with the output rows its kernel must compute for
# outputs=["driver_acc", "susp_defl_2"]: those two, and with lift-off the
# tyre (pitch plane) or wheel (3-D) forces the contact record needs.
PATHS = {
    "pitch-plane linear": (lambda: vs.tractor_semitrailer("unloaded"), {}, "linear_profile_run", 2),
    "pitch-plane nonlinear": (lambda: vs.tractor_semitrailer("unloaded"), {"lift_off": True}, "nonlinear_steps", 5),
    "3-D linear": (_truck3d, {}, "linear_run", 2),
    "3-D wheel by wheel": (_truck3d, {"lift_off": True}, "nonlinear_steps", 8),
    "mounts and seat linear": (_cab, {}, "linear_profile_run", 2),
    "mounts and seat nonlinear": (_cab, {"seat_friction": 50.0, "mount_friction": 200.0}, "nonlinear_steps", 2),
}


@pytest.mark.parametrize("path", list(PATHS))
def test_outputs_computes_only_the_rows_asked_for(path, monkeypatch):
    build, options, kernel, rows = PATHS[path]
    vehicle = build()
    profile = vs.road_profile(vs.paper_road(), 30.0, 0.02, seed=5)
    computed = []
    original = getattr(_kernels, kernel)

    def recording(*args):
        computed.append(args[-1].shape[0])  # the outputs array: one row per output computed
        return original(*args)

    wanted = ["driver_acc", "susp_defl_2"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a coarse profile for the cab's highest mode: no matter here
        full = vs.simulate(vehicle, profile, 25.0, **options)
        monkeypatch.setattr(_kernels, kernel, recording)
        few = vs.simulate(vehicle, profile, 25.0, outputs=wanted, **options)
    assert computed == [rows]
    assert len(full.outputs) > 20 and list(few.outputs) == wanted
    for name in wanted:
        # Bitwise: each output row is the same sum of products in either run.
        np.testing.assert_array_equal(few.outputs[name], full.outputs[name], err_msg=name)
    np.testing.assert_array_equal(few.in_contact, full.in_contact)
