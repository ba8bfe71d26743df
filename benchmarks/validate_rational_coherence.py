"""The exact half filters of a rational coherence (docs/model.md section 37), checked and timed.

Prints, BLAS on one thread:

1. the largest relative error, over n = 1e-3 to 100 cycles/m, of the
   factorised half-sum and half-difference PSDs against ``S (1 +- gamma)/2``
   computed directly (the model's ``spatial_psd`` and its filter's
   ``2 |H(i 2 pi f)|^2`` at 1 and 25 m/s), for ``p`` = 1 to 12 on three
   rational roads;
2. ``random_response`` of ``tractor_semitrailer("loaded", roll=True)`` at
   25 m/s on the paper's road with ``rational_coherence(3.0, p, B)`` (``B``
   the mean track): ``method="exact"`` (the factors) against
   ``method="frequency"`` (the coherence applied in the integrand), the
   largest relative RMS difference over every finite output, each call's
   best time (of 5, a repeated call) and the two-track road's construction
   time;
3. the same with the half filters fitted (the coherence wrapped so that it
   is not recognised as rational): ``coherence_fit_error`` and the largest
   relative RMS difference from the exact factors;
4. the largest ``|gamma_rational - gamma_chrono|`` over all ``Omega`` for
   Chrono's presets with ``p`` rounded down and up to whole numbers.

Run: python benchmarks/validate_rational_coherence.py
"""

import _common  # noqa: F401  (pins BLAS threads)

import math
import time
import warnings

import numpy as np

import vehicle_ss as vs
from vehicle_ss.wheelpaths import CHRONO_COHERENCE, RATIONAL_COHERENCE_MAX_P

warnings.simplefilter("ignore", vs.InfiniteVarianceWarning)


def best(function, rounds=5):
    """Best wall time of one call, s."""
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def filter_errors():
    n = np.geomspace(1e-3, 100.0, 2000)
    roads = {
        "paper_road (BandLimitedRoad)": vs.paper_road(),
        "FirstOrderRoad class C": vs.FirstOrderRoad(vs.iso8608("C")),
        "RationalRoad 3 poles 1 zero": vs.RationalRoad(1e-3, (0.02, 0.5, 20.0), (1.0,)),
    }
    spacing, omega_p = 1.83, 3.0
    print("1. factorised half PSDs against S (1 +- gamma)/2, largest relative error, n = 1e-3..100 cycles/m")
    for label, road in roads.items():
        row = []
        for p in range(1, RATIONAL_COHERENCE_MAX_P + 1):
            gamma = vs.rational_coherence(omega_p, p, spacing)
            two = vs.TwoTrackRoad(road, gamma)
            assert two.coherence_fit_error == 0.0
            x = (2.0 * math.pi * n * spacing / omega_p) ** 2
            factors = (1.0 + gamma(n), -np.expm1(-p * np.log1p(x)))  # 1 - gamma without cancellation
            worst = 0.0
            for half, factor in zip((two.half_sum, two.half_difference), factors):
                target = road.spatial_psd(n) * factor / 2.0
                worst = max(worst, float(np.max(np.abs(half.spatial_psd(n) / target - 1.0))))
                for speed in (1.0, 25.0):
                    h_u, _ = half.filter_arrays(speed).transfer(2j * math.pi * n * speed)
                    worst = max(worst, float(np.max(np.abs(2.0 * np.abs(h_u) ** 2 / (target / speed) - 1.0))))
            row.append(f"p={p}: {worst:.0e}")
        print(f"   {label}: " + ", ".join(row))


def responses():
    truck = vs.tractor_semitrailer("loaded", roll=True)
    spacing = float(np.mean([axle.track for axle in truck.axles]))
    speed = 25.0
    print(f"2./3. tractor_semitrailer('loaded', roll=True), paper_road, 25 m/s, B = {spacing:.4g} m, Omega_p = 3.0")
    print("   p | exact vs frequency | exact s | frequency s | fit error | fitted vs exact | road s: exact, fitted")
    for p in (1, 2, 3, 4, 8, 12):
        gamma = vs.rational_coherence(3.0, p, spacing)
        road = vs.TwoTrackRoad(vs.paper_road(), gamma, path_spacing=spacing)
        t_road = best(lambda gamma=gamma: vs.TwoTrackRoad(vs.paper_road(), gamma, path_spacing=spacing))
        exact = vs.random_response(truck, road, speed, method="exact")
        frequency = vs.random_response(truck, road, speed, method="frequency")
        names = [k for k in exact.rms if math.isfinite(exact.rms[k]) and frequency.rms[k] > 0.0]
        difference = max(abs(exact.rms[k] / frequency.rms[k] - 1.0) for k in names)
        t_exact = best(lambda road=road: vs.random_response(truck, road, speed, method="exact"))
        t_frequency = best(lambda road=road: vs.random_response(truck, road, speed, method="frequency"), rounds=3)

        def wrapped(n, gamma=gamma):
            return gamma(n)

        start = time.perf_counter()
        fitted_road = vs.TwoTrackRoad(vs.paper_road(), wrapped, path_spacing=spacing)
        t_fit = time.perf_counter() - start
        fitted = vs.random_response(truck, fitted_road, speed, method="exact")
        fitted_difference = max(abs(fitted.rms[k] / exact.rms[k] - 1.0) for k in names)
        print(
            f"  {p:2d} | {difference:18.1e} | {t_exact:7.3f} | {t_frequency:11.3f} | "
            f"{fitted_road.coherence_fit_error:9.1e} | {fitted_difference:15.1e} | {t_road:.1e}, {t_fit:.2f}"
        )


def chrono_rounding():
    u = np.concatenate([[0.0], np.geomspace(1e-4, 1e4, 20001)])  # u = Omega B / Omega_p: B drops out (a = 1)
    print("4. Chrono's presets (w = 2, a = 1) with p rounded: max over Omega of |gamma_rational - gamma_chrono|")
    for road_class, (omega_p, p) in CHRONO_COHERENCE.items():
        cells = []
        for whole in sorted({math.floor(p), math.ceil(p)}):
            if whole < 1:
                continue
            gap = float(np.max(np.abs((1.0 + u**2) ** (-whole) - (1.0 + u**2) ** (-p))))
            cells.append(f"p={whole}: {gap:.3f}")
        print(f"   {road_class} (Omega_p {omega_p}, p {p}): " + ", ".join(cells))


if __name__ == "__main__":
    filter_errors()
    responses()
    chrono_rounding()
