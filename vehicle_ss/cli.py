"""The ``vehicle-ss`` command: the paper's analysis of the tractor-semitrailer.

With no arguments it analyses Table 1 (loaded and unloaded) at 90 km/h on
the paper's road and prints natural frequencies, RMS tyre forces, DLC and
lift-off probability per axle, driver acceleration and deflections.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings

from . import __version__
from .covariance import DEFAULT_PADE_ORDER, METHODS, kmh, random_response
from .stability import InfiniteVarianceWarning
from .modal import modes
from .presets import LOAD_CASES, tractor_semitrailer
from .report import format_response
from .road import BandLimitedRoad, FirstOrderRoad, ISO8608_CLASSES, iso8608, paper_road

__all__ = ["main"]


def _parser():
    parser = argparse.ArgumentParser(
        prog="vehicle-ss",
        description="Random-road response of the paper's tractor-semitrailer (Table 1): "
        "RMS dynamic tyre loads, dynamic load coefficients, wheel lift-off probability, driver acceleration.",
    )
    parser.add_argument("--load", type=str.lower, choices=LOAD_CASES + ("both",), default="both", help="Table 1 load case (default both)")
    parser.add_argument("--speed", type=float, default=90.0, metavar="KMH", help="speed in km/h (default 90)")
    rough = parser.add_mutually_exclusive_group()
    rough.add_argument("--road-class", choices=list(ISO8608_CLASSES), help="ISO 8608 class (geometric-mean roughness)")
    rough.add_argument("--roughness", type=float, metavar="GD0", help="roughness Gd(n0) in m^3 at n0 = 0.1 cycles/m")
    parser.add_argument(
        "--road-model", choices=("band-limited", "first-order"), default="band-limited",
        help="road shaping filter (default band-limited, the paper's road)",
    )
    parser.add_argument("--nc", type=float, default=0.01, help="low cut-off, cycles/m (default 0.01)")
    parser.add_argument("--nh", type=float, default=10.0, help="high cut-off of the band-limited road, cycles/m (default 10)")
    parser.add_argument("--method", choices=METHODS, default="exact", help="covariance method (default exact)")
    parser.add_argument("--pade-order", type=int, default=DEFAULT_PADE_ORDER, help="states per delay for --method pade")
    parser.add_argument("--coupling", action="store_true", help="include the longitudinal hitch coupling")
    parser.add_argument("--json", action="store_true", help="print machine-readable JSON")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    return parser


def _road(args):
    # With no road options this is paper_road() itself (roads compare by value).
    gd0 = iso8608(args.road_class) if args.road_class else (args.roughness if args.roughness is not None else paper_road().gd0)
    if args.road_model == "first-order":
        return FirstOrderRoad(gd0, nc=args.nc)
    return BandLimitedRoad(gd0, nc=args.nc, nh=args.nh)


def main(argv=None):
    """Run the command line; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        road = _road(args)
        speed = kmh(args.speed)
        loads = LOAD_CASES if args.load == "both" else (args.load,)
        results = []
        for load in loads:
            vehicle = tractor_semitrailer(load, longitudinal_coupling=args.coupling)
            with warnings.catch_warnings():
                # The report states each infinite variance and its cause.
                warnings.simplefilter("ignore", InfiniteVarianceWarning)
                response = random_response(
                    vehicle, road, speed, method=args.method, pade_order=args.pade_order, ride_weighting=True
                )
            results.append((load, vehicle, response))
    except (ValueError, TypeError) as error:
        print(f"vehicle-ss: error: {error}", file=sys.stderr)
        return 2

    if args.json:
        payload = []
        for load, vehicle, response in results:
            entry = response.to_dict()
            m = modes(vehicle)
            entry["load"] = load
            entry["modes"] = [
                {"name": name, "natural_frequency_hz": float(fn), "damping_ratio": float(z)}
                for name, fn, z in zip(m.names, m.natural_frequency, m.damping_ratio)
            ]
            payload.append(entry)
        print(json.dumps(payload, indent=2))
        return 0
    for load, vehicle, response in results:
        print(format_response(response, f"Tractor-semitrailer, {load}", modes(vehicle)))
        print()
    return 0
