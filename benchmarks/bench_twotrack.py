"""Issue 23's speed targets: the three-dimensional tractor-semitrailer against the pitch-plane one.

Measured in one run, BLAS on one thread, the best of several rounds, each
round timing both in turn (so that other work on the machine slows both
alike and the ratios move far less than the times):

1. the exact ``random_response`` of ``tractor_semitrailer("loaded",
   roll=True)`` on a two-track road (coherence 0.5) against the pitch-plane
   call of ``tractor_semitrailer("loaded")`` on the same road's path
   (target: at most 3x);
2. ``sweep`` over 400 designs (two suspension dampers) of each (target: the
   3-D sweep at least 1/5 of the pitch-plane sweep's designs per second).

Run: python benchmarks/bench_twotrack.py
"""

import _common  # noqa: F401  (pins BLAS threads)

import time
import warnings

import numpy as np

import vehicle_ss as vs

warnings.simplefilter("ignore", vs.InfiniteVarianceWarning)


def best_pair(first, second, rounds, number):
    """The best time per call of each of two functions, timed in turn in each round, s."""
    best = [float("inf"), float("inf")]
    for _ in range(rounds):
        for k, function in enumerate((first, second)):
            start = time.perf_counter()
            for _ in range(number):
                function()
            best[k] = min(best[k], (time.perf_counter() - start) / number)
    return best


def main():
    pitch = vs.tractor_semitrailer("loaded")
    roll = vs.tractor_semitrailer("loaded", roll=True)
    path = vs.paper_road()
    road = vs.TwoTrackRoad(path, 0.5)
    speed = 25.0
    for _ in range(3):  # warm up (the kept preparations, numba-free)
        vs.random_response(pitch, path, speed)
        vs.random_response(roll, road, speed)
    t_pitch, t_roll = best_pair(
        lambda: vs.random_response(pitch, path, speed), lambda: vs.random_response(roll, road, speed), 7, 50
    )
    print(f"random_response, exact: pitch plane {t_pitch * 1e3:.3f} ms, three-dimensional {t_roll * 1e3:.3f} ms")
    print(f"  ratio 3-D / pitch plane: {t_roll / t_pitch:.2f} (target <= 3)")

    grid = dict(c2=np.linspace(10e3, 60e3, 20), c3=np.linspace(10e3, 60e3, 20))
    size = 20 * 20
    vs.sweep(pitch, path, speed, c2=[15e3, 20e3])
    vs.sweep(roll, road, speed, c2=[15e3, 20e3])
    s_pitch, s_roll = best_pair(
        lambda: vs.sweep(pitch, path, speed, workers=1, **grid),
        lambda: vs.sweep(roll, road, speed, workers=1, **grid),
        3,
        1,
    )
    print(
        f"sweep of {size} designs, one thread: pitch plane {size / s_pitch:.0f} designs/s, "
        f"three-dimensional {size / s_roll:.0f} designs/s"
    )
    print(f"  ratio 3-D / pitch plane designs per second: {s_pitch / s_roll:.3f} (target >= 0.2)")


if __name__ == "__main__":
    main()
