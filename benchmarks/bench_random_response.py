"""Time one random_response on the tractor-semitrailer, by method.

Prints the time per call, where the time outside the covariance solve goes
(the warnings' checks, the argument checks, the kept preparation's look-up,
road holding, the result; timed in alternating rounds), and the ratio of a
direct implementation of the exact formula (one Sylvester solve and one
matrix exponential per axle pair, docs/model.md section 7) to the package's
exact method, timed in the same run.

Run: python benchmarks/bench_random_response.py
"""

import _common  # noqa: F401  (pins BLAS threads)

import warnings

import numpy as np

import vehicle_ss as vs
from vehicle_ss.statespace import vehicle_matrices
from vehicle_ss import _augmented, covariance, metrics
from vehicle_ss import _engine
from vehicle_ss import _validation as check
from vehicle_ss._arguments import check_vehicle_and_road
from vehicle_ss._engine import augmented_system
from vehicle_ss.systems import linear_model

warnings.simplefilter("ignore", vs.InfiniteVarianceWarning)


def _direct_batched(aug, diagonal_only=False, **_):
    """The direct formula over the designs of a batch (the engine batches even one design)."""
    batch = aug.Av.shape[:-2]
    ny = aug.Cv.shape[-2]
    out = np.empty(batch + ((ny,) if diagonal_only else (ny, ny)))
    for index in np.ndindex(*batch):
        cov = _augmented.direct_covariance(_augmented._take(aug, index))
        out[index] = np.diag(cov) if diagonal_only else cov
    return out


def _warnings(response, truck):
    """The checks random_response makes for its warnings (none is raised here)."""
    covariance.warn_infinite(response.infinite_variance, names=response.names)
    mech = truck.mechanics
    covariance.warn_friction_validity(response, mech.suspension_damping, mech.suspension_stiffness)


def _checks(truck, road, speed):
    """The argument checks and the linear model of quiet_response."""
    check_vehicle_and_road(road=road)
    model = linear_model(truck)
    check.speed(speed)
    covariance._friction_argument(model, None, None)


def main():
    truck = vs.tractor_semitrailer()
    road = vs.paper_road()
    speed = vs.kmh(90)
    aug, _ = augmented_system(vehicle_matrices(truck), road, speed, truck.axle_positions)
    finite = aug.select(np.flatnonzero(~_augmented.infinite_rows(aug)))
    # The solve as the call makes it: the sum over axle pairs from the modal
    # basis kept with the vehicle, road and speed (the basis is built once).
    model = linear_model(truck)
    designs = _engine.single_design(model, False)
    prepared = _engine._prepare_one(designs, road, speed, False)
    vs.random_response(truck, road, speed)  # the kept preparation, as a repeated call finds it
    response = vs.random_response(truck, road, speed)
    rms = response.rms
    force = np.array([rms[f"tyre_force_{j + 1}"] for j in range(truck.n_axles)])
    rate = np.array([rms[f"tyre_force_rate_{j + 1}"] for j in range(truck.n_axles)])
    # Alternating rounds: a burst of other work on the shared machine falls on
    # every part alike, so the split below is consistent within one run.
    times = _common.interleaved_best(
        {
            "exact": lambda: vs.random_response(truck, road, speed),
            "warnings": lambda: _warnings(response, truck),
            "checks": lambda: _checks(truck, road, speed),
            "called": lambda: _augmented.exact_covariance(prepared.finite, basis=prepared.basis),
            "kept": lambda: _engine.prepared_one(designs, road, speed, False),
            "holding": lambda: metrics.road_holding(force, rate, model.static_tyre_loads, speed),
        },
        rounds=9,
        budget=0.1,
    )
    exact, called = times["exact"], times["called"]
    core = _common.best_time(lambda: _augmented.exact_covariance(finite))
    basis = _common.best_time(lambda: _augmented.modal_basis(prepared.finite, prepared.eig, prepared.filter_eig))
    direct = _common.best_time(lambda: _augmented.direct_covariance(finite))
    # The same public call with the direct formula in place of the modal solver.
    modal_solver = _augmented.exact_covariance
    _augmented.exact_covariance = _direct_batched
    try:
        direct_call = _common.best_time(lambda: vs.random_response(truck, road, speed))
    finally:
        _augmented.exact_covariance = modal_solver
    pade = _common.best_time(lambda: vs.random_response(truck, road, speed, method="pade"), repeat=3)
    frequency = _common.best_time(lambda: vs.random_response(truck, road, speed, method="frequency"), repeat=3)

    us = 1e6
    outside = exact - called
    print("tractor-semitrailer, paper road, 90 km/h")
    print(f"  random_response(method='exact')      {exact * 1e3:8.3f} ms per call (a repeated call)")
    print(f"    its covariance solve alone         {core * 1e3:8.3f} ms (from the augmented system, basis included)")
    print(
        f"    the solve as the call makes it     {called * 1e3:8.3f} ms (the sum over axle pairs; its modal basis kept)"
    )
    print(f"    the modal basis, once per speed    {basis * 1e3:8.3f} ms")
    print(f"    outside the solve                  {outside * 1e3:8.3f} ms (target at most 0.1 ms), of which:")
    print(
        f"      the warnings' checks             {times['warnings'] * us:6.1f} us (infinite variance, friction validity)"
    )
    print(
        f"      argument checks, the model       {times['checks'] * us:6.1f} us "
        "(road, vehicle, speed, method, friction)"
    )
    print(f"      the kept preparation's look-up   {times['kept'] * us:6.1f} us (augmentation, checks, basis: kept)")
    print(
        f"      road holding                     {times['holding'] * us:6.1f} us (DLC, lift-off probability/rate/duration)"
    )
    rest = outside - times["warnings"] - times["checks"] - times["kept"] - times["holding"]
    print(f"      the rest                         {rest * us:6.1f} us (variances, rms mapping, RandomResponse, calls)")
    print(
        f"  direct formula (Sylvester+expm/pair) {direct * 1e3:8.3f} ms   ratio to the modal solve {direct / core:6.1f}x"
    )
    print(
        f"  random_response with the direct one  {direct_call * 1e3:8.3f} ms   ratio to the exact call  {direct_call / exact:6.1f}x"
    )
    print(
        f"  random_response(method='pade', {vs.covariance.DEFAULT_PADE_ORDER})  {pade * 1e3:8.3f} ms   ratio {pade / exact:6.1f}x"
    )
    print(f"  random_response(method='frequency')  {frequency * 1e3:8.3f} ms   ratio {frequency / exact:6.1f}x")


if __name__ == "__main__":
    main()
