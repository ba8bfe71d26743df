"""The sweep's per-design cost against its floors, for bench_sweep.py and bench_workers.py.

Issue 27 item 3: the sweep on one worker against a batched
eigendecomposition (values and vectors) of the same designs' augmented
state matrices, and against a loop of ``random_response`` calls; both timed
in the same run, on one thread.
"""

import _common  # noqa: F401  (pins BLAS threads)

import itertools
import time

import numpy as np

import vehicle_ss as vs
from vehicle_ss import _augmented, _engine
from vehicle_ss.statespace import vehicle_matrices


def grid_designs(vehicle, grid, count=None):
    """The grid's designs as vehicles (the first ``count`` of them), built by ``with_parameters``."""
    names = list(grid)
    points = itertools.product(*(grid[name] for name in names))
    if count is not None:
        points = itertools.islice(points, count)
    return [vehicle.with_parameters(dict(zip(names, map(float, point)))) for point in points]


def augmented_state_matrices(designs, road, speed):
    """The designs' augmented state matrices (vehicle, one road filter per axle), stacked."""
    return np.stack(
        [
            _augmented.full_arrays(_engine.augmented_system(vehicle_matrices(d), road, speed, d.axle_positions)[0])[0]
            for d in designs
        ]
    )


def floor_ratios(vehicle, road, speed, grid, small_grid, sample=100):
    """Per design: the sweep on one worker, the batched eig of its augmented matrices, a loop of calls; s.

    Parameters
    ----------
    vehicle : Vehicle
    road : road model
    speed : float
        m/s.
    grid : dict
        Parameter name -> values: the sweep timed against the eigendecomposition.
    small_grid : dict
        A smaller grid (60 designs for issue 27): its sweep against a loop of
        ``random_response`` over the same designs.
    sample : int
        Designs of ``grid`` whose augmented matrices are decomposed (built outside the timing).

    Returns
    -------
    dict
        ``sweep``, ``eig``, ``vehicle_eig`` (the vehicle blocks' own, the
        sweep's share that no rearrangement removes), ``small_sweep`` and
        ``loop`` (s per design),
        ``size`` and ``small_size`` (designs), ``states`` (the augmented
        state dimension).
    """
    size = int(np.prod([len(v) for v in grid.values()]))
    small_size = int(np.prod([len(v) for v in small_grid.values()]))
    vs.sweep(vehicle, road, speed, {k: v[:2] for k, v in grid.items()}, workers=1)  # warm up
    sampled = grid_designs(vehicle, grid, sample)
    stacked = augmented_state_matrices(sampled, road, speed)
    # The vehicle blocks alone: the sweep's one eigendecomposition per design (stability check and modal basis).
    vehicle_blocks = np.stack([vehicle_matrices(d).A for d in sampled])
    # New vehicles for every run of the loop (built outside the timing): a
    # vehicle analysed before would find its arrays and preparation kept.
    fresh = [grid_designs(vehicle, small_grid) for _ in range(3)]

    def loop():
        for design in fresh.pop():
            vs.random_response(design, road, speed)

    # Alternating rounds: a burst of other users' work falls on all alike.
    times = _common.interleaved_best(
        {
            "sweep": lambda: vs.sweep(vehicle, road, speed, grid, workers=1),
            "eig": lambda: np.linalg.eig(stacked),
            "vehicle_eig": lambda: np.linalg.eig(vehicle_blocks),
            "small_sweep": lambda: vs.sweep(vehicle, road, speed, small_grid, workers=1),
            # Each call analyses a new vehicle (with_parameters), as a user's loop would.
            "loop": loop,
        },
        rounds=3,
        numbers={"loop": 1},
        # CPU time of this process (everything here runs on one thread):
        # what other users of a shared machine change least.
        clock=time.process_time,
    )
    sweep, eig = times["sweep"] / size, times["eig"] / stacked.shape[0]
    small_sweep, looped = times["small_sweep"] / small_size, times["loop"] / small_size
    return {
        "sweep": sweep,
        "eig": eig,
        "vehicle_eig": times["vehicle_eig"] / vehicle_blocks.shape[0],
        "loop": looped,
        "small_sweep": small_sweep,
        "size": size,
        "small_size": small_size,
        "states": stacked.shape[-1],
    }
