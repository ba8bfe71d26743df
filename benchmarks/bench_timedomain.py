"""Time the time-domain runs against the ways one would write them by hand.

Ratios measured in one run (BLAS pinned to one thread, best of several):

- the nonlinear run (lift-off and friction, RK4 with 2 substeps) per step:
  the compiled kernel against the obvious numpy RK4 loop on the same inputs;
- the linear run of the tractor-semitrailer, 600 s at 1 kHz (600 001
  steps): ``simulate`` (reading the road from the profile) against
  ``scipy.signal.lsim`` on the same inputs precomputed (the same
  first-order-hold discretisation), all outputs and three, with the
  agreement; timed in alternating rounds by CPU time (best of 3);
- ``road_profile`` against a Python loop per sample;
- the peak memory of ``simulate_ensemble`` for a short and a ten times
  longer run (it does not grow with duration), by ``tracemalloc``; with
  ``--full`` also 100 realisations of 600 s (about two minutes).

Run: python benchmarks/bench_timedomain.py [--full | --linear]  (--linear: the linear run only)
"""

import _common  # noqa: F401  (pins BLAS threads)

import pathlib
import sys
import time
import tracemalloc

import numpy as np
import scipy.linalg
import scipy.signal

import vehicle_ss as vs
from vehicle_ss.statespace import vehicle_matrices

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
from reference_rk4 import reference_nonlinear_run  # noqa: E402


def python_loop_profile(road, count, spacing, seed):
    """The profile recursion one sample at a time (the obvious loop)."""
    rng = np.random.default_rng(seed)
    f = road.filter_arrays(1.0)
    P = scipy.linalg.solve_continuous_lyapunov(f.A, -np.outer(f.b, f.b))
    Phi = scipy.linalg.expm(f.A * spacing)
    root = np.linalg.cholesky(P - Phi @ P @ Phi.T + 1e-30 * np.eye(f.order))
    x = np.linalg.cholesky(P) @ rng.standard_normal(f.order)
    noise = rng.standard_normal((count, f.order)) @ root.T
    out = np.empty(count)
    for k in range(count):
        x = Phi @ x + noise[k]
        out[k] = f.c_u @ x
    return out


def linear_against_lsim(truck, road, speed, duration=600.0, rate=1000.0):
    """The linear run of ``duration`` s at ``rate`` Hz against ``scipy.signal.lsim`` on the same inputs.

    ``lsim`` gets the inputs ``simulate`` reads from the profile, precomputed
    (its time is the recursion alone); both use the same first-order-hold
    discretisation, so they differ by rounding only.
    """
    spacing = speed / rate
    profile = vs.road_profile(road, duration * speed + truck.axle_positions.max() + spacing, spacing, seed=1)
    sim = vs.simulate(truck, profile, speed)
    vm = vehicle_matrices(truck)
    B, D = np.hstack([vm.B_u, vm.B_du]), np.hstack([vm.D_u, vm.D_du])
    offsets = truck.axle_positions / spacing  # as simulate rounds them
    lags = offsets.max() - offsets
    index = np.arange(sim.time.size) + lags[:, None]
    rates = speed * np.interp(index, np.arange(profile.slope.size), profile.slope)
    inputs = np.vstack([sim.road, rates]).T
    x_start = np.concatenate(
        [
            np.linalg.solve(truck.stiffness_matrix, truck.road_stiffness_matrix @ sim.road[:, 0]),
            np.zeros(truck.n_coordinates),
        ]
    )
    few = ["driver_acc", "tyre_force_2", "susp_defl_2"]
    rows = [vm.output_names.index(name) for name in few]
    # Timed in alternating rounds (a burst of the machine's other work falls
    # on all alike), by this process's CPU time (both run on one thread),
    # best of the rounds.
    times = _common.interleaved_best(
        {
            "ours": lambda: vs.simulate(truck, profile, speed),
            "theirs": lambda: scipy.signal.lsim((vm.A, B, vm.C, D), inputs, sim.time, X0=x_start),
            "ours_few": lambda: vs.simulate(truck, profile, speed, outputs=few),
            "theirs_few": lambda: scipy.signal.lsim((vm.A, B, vm.C[rows], D[rows]), inputs, sim.time, X0=x_start),
        },
        rounds=3,
        numbers={"ours": 3, "theirs": 1, "ours_few": 3, "theirs_few": 1},
        clock=time.process_time,
    )
    ours, theirs, ours_few, theirs_few = (times[k] for k in ("ours", "theirs", "ours_few", "theirs_few"))
    _, y, _ = scipy.signal.lsim((vm.A, B, vm.C, D), inputs, sim.time, X0=x_start)
    agreement = max(
        np.max(np.abs(sim.outputs[name] - y[:, i])) / np.max(np.abs(y[:, i]))
        for i, name in enumerate(vm.output_names)
        if np.max(np.abs(y[:, i])) > 0
    )
    print(
        f"linear simulate, {duration:.0f} s at {rate:.0f} Hz ({sim.time.size} steps, {len(vm.output_names)} outputs): "
        f"{ours * 1e3:.0f} ms, scipy.signal.lsim {theirs * 1e3:.0f} ms; ratio {theirs / ours:.1f}x; "
        f"largest difference {agreement:.1e} of each output's peak"
    )
    print(
        f"  with outputs={few}: {ours_few * 1e3:.0f} ms; ratio to lsim of the same 3 outputs "
        f"{theirs_few / ours_few:.1f}x, to lsim of all {theirs / ours_few:.1f}x, to the full simulate "
        f"{ours / ours_few:.1f}x"
    )


def main():
    truck = vs.tractor_semitrailer("unloaded")
    road = vs.paper_road()
    speed = 25.0
    if "--linear" in sys.argv:
        linear_against_lsim(truck, road, speed)
        return
    profile = vs.road_profile(road, 250.0, 0.01, seed=1)

    # Compile (or load the cache) before timing.
    start = time.perf_counter()
    vs.simulate(truck, profile, speed, lift_off=True, suspension_friction=2000.0)
    first = time.perf_counter() - start

    steps = int((250.0 - truck.axle_positions.max()) / 0.01)
    compiled = (
        _common.best_time(
            lambda: vs.simulate(truck, profile, speed, lift_off=True, suspension_friction=2000.0), repeat=5
        )
        / steps
    )
    sim = vs.simulate(truck, profile, speed)
    short = 2000  # the numpy loop is slow: time it on the first 2000 steps
    time_short, u = sim.time[:short], sim.road[:, :short]
    x0 = np.concatenate(
        [np.linalg.solve(truck.stiffness_matrix, truck.road_stiffness_matrix @ u[:, 0]), np.zeros(truck.n_coordinates)]
    )
    rates = np.vstack(
        [
            speed
            * np.interp(
                np.arange(short) + (truck.axle_positions.max() - p) / 0.01, np.arange(profile.slope.size), profile.slope
            )
            for p in truck.axle_positions
        ]
    )
    loop = (
        _common.best_time(
            lambda: reference_nonlinear_run(truck, time_short, u, rates, x0, True, np.full(3, 2000.0), 0.01, 2),
            repeat=3,
            number=1,
        )
        / short
    )
    print(f"first call of the nonlinear simulate (compile or cache load) {first:.2f} s")
    print(
        f"nonlinear run (lift-off + friction), per step: compiled {compiled * 1e6:.2f} us, "
        f"numpy RK4 loop {loop * 1e6:.1f} us; ratio {loop / compiled:.0f}x"
    )

    linear_against_lsim(truck, road, speed)

    count = 200_000
    ours = _common.best_time(lambda: vs.road_profile(road, count * 0.01, 0.01, seed=3), repeat=5)
    theirs = _common.best_time(lambda: python_loop_profile(road, 20_000, 0.01, 3), repeat=3) * count / 20_000
    print(
        f"road_profile, {count} samples: {ours * 1e3:.1f} ms, Python loop per sample {theirs * 1e3:.0f} ms; ratio {theirs / ours:.0f}x"
    )

    cases = [(4, 30.0), (4, 300.0)] + ([(100, 600.0)] if "--full" in sys.argv else [])
    for realisations, duration in cases:
        tracemalloc.start()
        start = time.perf_counter()
        vs.simulate_ensemble(
            truck, road, speed, duration, realisations, seed=1, lift_off=True, suspension_friction=2000.0
        )
        seconds = time.perf_counter() - start
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        steps = realisations * (duration + vs.timedomain._transient(truck)) * speed / 0.01
        print(
            f"simulate_ensemble, {realisations} x {duration:.0f} s nonlinear: {seconds:.1f} s "
            f"({seconds / steps * 1e6:.2f} us per vehicle-step, 2 threads), peak traced memory {peak / 2**20:.0f} MiB"
        )


if __name__ == "__main__":
    main()
