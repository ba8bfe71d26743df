"""Dry friction in the seat and the cab mounts in the time domain: the reference for a later linearisation.

The loaded tractor-semitrailer with its cab and seat
(``tractor_semitrailer("loaded", cab=True)``) on the paper's road at 90 km/h:
ensembles of nonlinear runs with seat friction 0, 50 and 100 N (and the cab
mounts' friction 0 and 200 N each), the ensemble RMS of ``seat_acc``,
``seat_defl`` and ``cab_acc`` with standard errors, against the frictionless
Lyapunov answer (the random response does not linearise mount or seat
friction yet). Prints a Markdown table (docs/model.md section 19). About 40
s of wall time on the shared 2-core machine.

Run: python benchmarks/validate_mount_seat_friction.py [--realisations R] [--duration S]
"""

import _common  # noqa: F401  (pins BLAS threads)

import argparse
import time
import warnings

import vehicle_ss as vs
from vehicle_ss.profiles import ProfileBandwidthWarning

SPEED = vs.kmh(90)
SPACING = 0.05  # m: a band of 125 Hz at 25 m/s, 25 times the seat's and cab's modes (1-5 Hz)
OUTPUTS = ("seat_acc", "seat_defl", "cab_acc")
CASES = ((0.0, 0.0), (50.0, 0.0), (100.0, 0.0), (0.0, 200.0))  # (seat friction N, each mount's N)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--realisations", type=int, default=16)
    parser.add_argument("--duration", type=float, default=60.0)
    args = parser.parse_args()
    vehicle = vs.tractor_semitrailer("loaded", cab=True)
    road = vs.paper_road()
    exact = vs.random_response(vehicle, road, SPEED)
    print(f"{args.realisations} realisations x {args.duration:g} s, {SPACING} m spacing, friction velocity 0.01 m/s\n")
    print(
        "| seat friction (N) | mount friction (N each) | " + " | ".join(f"rms {n}" for n in OUTPUTS) + " | time (s) |"
    )
    print("|---:|---:|" + "---:|" * len(OUTPUTS) + "---:|")
    print("| Lyapunov, none | | " + " | ".join(f"{exact.rms[n]:.4g}" for n in OUTPUTS) + " | |")
    for seat, mount in CASES:
        start = time.perf_counter()
        with warnings.catch_warnings():
            # 0.05 m resolves 10 cycles/m, the paper road's roll-off: road_profile says so; the cab and seat do not respond there.
            warnings.simplefilter("ignore", ProfileBandwidthWarning)
            e = vs.simulate_ensemble(
                vehicle,
                road,
                SPEED,
                args.duration,
                args.realisations,
                seed=2024,
                spacing=SPACING,
                progress=False,
                seat_friction=seat,
                mount_friction=mount,
                seat_end_stops=False,
            )
        took = time.perf_counter() - start
        cells = " | ".join(f"{e.rms[n]:.4g} +- {e.rms_standard_error[n]:.2g}" for n in OUTPUTS)
        print(f"| {seat:g} | {mount:g} | {cells} | {took:.1f} |")


if __name__ == "__main__":
    main()
