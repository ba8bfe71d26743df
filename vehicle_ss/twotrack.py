"""Vehicles in three dimensions on two-track roads (docs/model.md section 15).

A symmetric three-dimensional vehicle splits exactly into the pitch-plane
system driven by the half-sum of the two wheel paths and a roll system driven
by their half-difference; for a real coherence the two inputs are
uncorrelated, so every variance is the sum of the two systems' parts.
:func:`roll_model` assembles the roll system, :class:`TwoTrackRoad` gives the
two profiles' filters, :func:`~vehicle_ss.covariance.two_track_response` combines the two exact (or
Pade, or frequency) covariances.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np

from . import _validation as check
from . import mounts as _mounts
from .assembly import batched_roll_mechanics
from .parts import GRAVITY
from .road import RationalRoad, RoadFilter, RoadModel, fit_road
from .statespace import VehicleMatrices

__all__ = ["TwoTrackRoad", "chrono_coherence", "CHRONO_COHERENCE"]

CHRONO_COHERENCE = {"A": (8.5, 3.5), "B": (5.3, 2.2), "C": (3.0, 1.3), "D": (1.6, 0.8), "E": (0.8, 0.5)}
"""ISO 8608 class -> ``(Omega_p, p)`` of Project Chrono's RandomSurfaceTerrain (its presets ``ISO8608_*_CORR``)."""


@functools.lru_cache(maxsize=256)
def roll_matrices(vehicle, locked=()):
    """The roll system of a three-dimensional vehicle as state-space arrays.

    Inputs are the half-difference ``u_jd = (u_jL - u_jR)/2`` under each
    axle (m) and its rate; the outputs are the roll system's parts of the
    per-wheel quantities (named as the axle quantities they add to) and the
    roll outputs (docs/model.md section 15). One design of
    :func:`batched_roll_matrices`, so a sweep's designs and a single
    vehicle share one implementation.

    Parameters
    ----------
    vehicle : Vehicle
        A three-dimensional vehicle.
    locked : tuple of int
        Axles (0-based) held rigid to their bodies by friction (docs/model.md section 27).

    Returns
    -------
    VehicleMatrices
    """
    parts = {
        "bodies": vehicle.bodies,
        "axles": vehicle.axles,
        "hitches": vehicle.hitches,
        "driver_seat": vehicle.driver_seat,
        "mounts": vehicle.mounts,
        "seat": vehicle.seat,
        "groups": vehicle.groups,
    }
    roll = batched_roll_matrices(parts, np.asarray(vehicle.static_tyre_loads, dtype=float)[None], locked=locked)
    coordinates = roll.coordinates
    return VehicleMatrices(
        A=roll.A[0],
        B_u=roll.B_u[0],
        B_du=roll.B_du[0],
        C=roll.C[0],
        D_u=roll.D_u[0],
        D_du=roll.D_du[0],
        state_names=coordinates + tuple(f"{c}_rate" for c in coordinates),
        output_names=roll.output_names,
    )


def _wheel_combinations(sum_names, diff_names, n_axles):
    combos = {}
    for name in sum_names:
        combos[name] = ((name, 1.0), None)
    for both in diff_names:
        # An output of both halves (driver_acc, seat_acc, mount_force_j, ...; not the per-wheel ones below) is
        # the sum of its two parts.
        if both in combos and not both.startswith(("tyre_", "susp_")):
            combos[both] = ((both, 1.0), (both, 1.0))
    for j in range(1, n_axles + 1):
        for base, half in (
            (f"tyre_force_{j}", 0.5),
            (f"tyre_force_rate_{j}", 0.5),
            (f"tyre_defl_{j}", 1.0),
            (f"susp_defl_{j}", 1.0),
            (f"susp_defl_rate_{j}", 1.0),
        ):
            if base not in sum_names or base not in diff_names:
                continue
            stem, _, number = base.rpartition("_")
            for side, sign in (("left", 1.0), ("right", -1.0)):
                combos[f"{stem}_{number}_{side}"] = ((base, half), (base, sign))
    for name in diff_names:
        if name not in combos and not name.startswith(("tyre_", "susp_")):
            combos[name] = (None, (name, 1.0))
    return combos


@functools.lru_cache(maxsize=256)
def weighted_roll_matrices(vehicle, locked=()):
    """The roll system with the ISO 2631-1 weightings of its driver outputs (docs/model.md, three dimensions).

    Appended as state-space filters (as the pitch plane's
    :func:`~vehicle_ss._lti.with_ride_weighting`), in this order:
    ``driver_acc_wk`` (Wk on the roll part of ``driver_acc``, ``y phi''``;
    the weighting is linear, so the half-sum's and this part add as the
    unweighted ones do), ``driver_lat_acc_wd`` (Wd on ``driver_lat_acc``,
    the lateral axis y) and ``<body>_roll_acc_we`` (We on the roll
    acceleration of the body carrying the driver seat, rad/s^2).

    Parameters
    ----------
    vehicle : Vehicle
        A three-dimensional vehicle with a driver seat.
    locked : tuple of int
        Axles (0-based) held rigid to their bodies by friction (docs/model.md section 27).

    Returns
    -------
    VehicleMatrices
    """
    from ._lti import WD_PARAMETERS, WE_PARAMETERS, WK_PARAMETERS, append_weighting, weighting_arrays

    if vehicle.driver_seat is None and vehicle.seat is None:
        raise ValueError("ride weighting needs a driver seat: this vehicle has no driver_acc output")
    vm = roll_matrices(vehicle, locked)
    if vehicle.driver_seat is not None:
        vm = append_weighting(vm, "driver_acc", weighting_arrays(WK_PARAMETERS), "driver_acc_wk")
        vm = append_weighting(vm, "driver_lat_acc", weighting_arrays(WD_PARAMETERS), "driver_lat_acc_wd")
    if vehicle.seat is not None:  # section 19: the suspended seat's parts (seat_acc's only off the centre line)
        if "seat_acc" in vm.output_names:
            vm = append_weighting(vm, "seat_acc", weighting_arrays(WK_PARAMETERS), "seat_acc_wk")
            vm = append_weighting(vm, "seat_floor_acc", weighting_arrays(WK_PARAMETERS), "seat_floor_acc_wk")
        vm = append_weighting(vm, "seat_lat_acc", weighting_arrays(WD_PARAMETERS), "seat_lat_acc_wd")
    # We on the roll of the body carrying the seat (the suspended seat's where there is one, as the pitch plane).
    body = vehicle.seat.body if vehicle.seat is not None else vehicle.driver_seat.body
    roll = f"{body}_roll_acc"
    return append_weighting(vm, roll, weighting_arrays(WE_PARAMETERS), f"{roll}_we")


@functools.lru_cache(maxsize=256)
def roll_model(vehicle, ride_weighting=False, locked=()):
    """The roll system of a three-dimensional vehicle as a linear model, and its engine designs (kept).

    Vehicles are immutable and hash by identity, so the roll system (and
    with it the engine's preparation of it on a road at a speed) is built
    once per vehicle rather than once per call: the cost of a repeated
    ``random_response`` is then the covariance solves alone (issue 23's
    speed target). The roll system's tyres see the half-difference profile
    averaged over their contact lengths, as the pitch plane's see the
    half-sum (the window is linear: the half-difference of the two wheels'
    averages is the average of the half-difference).

    Parameters
    ----------
    vehicle : Vehicle
        A three-dimensional vehicle.
    ride_weighting : bool
        With the ISO 2631-1 weightings (:func:`weighted_roll_matrices`).
    locked : tuple of int
        Axles (0-based) held rigid to their bodies by friction (docs/model.md section 27).

    Returns
    -------
    (LinearModel, Designs)
    """
    from ._engine import Designs, FixedName
    from .systems import LinearModel

    locked = tuple(sorted(int(j) for j in locked))
    arrays = weighted_roll_matrices(vehicle, locked) if ride_weighting else roll_matrices(vehicle, locked)
    positions = np.array(vehicle.axle_positions, dtype=float)
    model = LinearModel(
        arrays=arrays,
        axle_positions=positions,
        static_tyre_loads=None,
        name=f"{vehicle.name} (roll)",
        vehicle=None,
        source=vehicle,
    )
    damping = np.array(vehicle.mechanics.suspension_damping, dtype=float)[None]
    contact = np.array(vehicle.mechanics.contact_length, dtype=float)[None]
    designs = Designs(
        count=1,
        mechanics=None,
        body_names=(),
        arrays=arrays,
        axle_positions=positions[None],
        static_tyre_loads=None,
        name=model.name,
        design_name=FixedName(model.name),
        # Given (a vehicle's arrays, the same object each call): the engine keeps the preparation.
        damping=damping,
        undamped=None,
        contact=contact,
    )
    for array in (positions, damping, contact):
        array.setflags(write=False)
    return model, designs


def half_solution(designs, road, speed, method, pade_order):
    """One half's output covariance on its profile, as much of a response as the combination reads.

    Parameters
    ----------
    designs : Designs
        One design (see :func:`roll_model`).
    road : RoadModel
        The half's profile.
    speed : float
        m/s.
    method : {"exact", "pade", "frequency"}
    pade_order : int

    Returns
    -------
    SimpleNamespace
        ``names``, ``covariance``, ``covariance_names``, ``infinite_variance``.
    """

    from ._engine import solve

    solution = solve(designs, road, np.array([float(speed)]), method, pade_order, full_covariance=True)
    return SimpleNamespace(
        names=solution.names,
        covariance=solution.covariance,
        covariance_names=tuple(solution.names[i] for i in solution.finite_rows),
        infinite_variance=solution.causes,
    )


@functools.lru_cache(maxsize=1024)
def combination_matrices(names, sum_rows, difference_rows, combos):
    """How the two halves' covariances make the combined one: ``cov = T_s cov_s T_s^T + T_d cov_d T_d^T``.

    Kept per set of names, so a repeated call pays two small products only.

    Parameters
    ----------
    names : tuple of str
        The combined outputs.
    sum_rows, difference_rows : tuple of str
        The finite rows of each half's covariance.
    combos : tuple
        ``(name, (sum term, difference term))`` pairs (see :func:`wheel_combinations`).

    Returns
    -------
    SimpleNamespace
        ``T_sum``, ``T_difference`` (rows: the finite combined outputs),
        ``finite`` (their indices in ``names``), ``finite_names``,
        ``infinite`` (``(name, half, source output)`` of every output with
        an infinite part; half 0 is the half-sum's), every array read-only.
    """

    matrices, infinite = [], []
    for which, rows in ((0, sum_rows), (1, difference_rows)):
        index = {name: k for k, name in enumerate(rows)}
        T = np.zeros((len(names), len(index)))
        for i, (name, terms) in enumerate(combos):
            term = terms[which]
            if term is None:
                continue
            if term[0] in index:
                T[i, index[term[0]]] = term[1]
            elif term[1] != 0.0:
                infinite.append((name, which, term[0]))
        matrices.append(T)
    unbounded = {name for name, _, _ in infinite}
    finite = np.array([i for i, name in enumerate(names) if name not in unbounded], dtype=int)
    out = SimpleNamespace(
        T_sum=np.ascontiguousarray(matrices[0][finite]),
        T_difference=np.ascontiguousarray(matrices[1][finite]),
        finite=finite,
        finite_names=tuple(names[i] for i in finite),
        infinite=tuple(infinite),
    )
    for array in (out.T_sum, out.T_difference, out.finite):
        array.setflags(write=False)
    return out


@functools.lru_cache(maxsize=1024)
def _combinations(sum_names, difference_names, n_axles):
    return tuple(_wheel_combinations(sum_names, difference_names, n_axles).items())


def wheel_combinations(sum_names, diff_names, n_axles):
    """``name -> ((sum name, weight), (difference name, weight))`` of every output of a 3-D vehicle.

    An output is ``weight_s y_s + weight_d y_d`` of the pitch-plane system's
    output ``y_s`` (driven by the half-sum) and the roll system's ``y_d``
    (driven by the half-difference); None where a system has no part.
    """
    return dict(_combinations(tuple(sum_names), tuple(diff_names), int(n_axles)))


SIDES = ("left", "right")
"""The wheel sides, in the order of every per-wheel array and input pair."""


def wheel_input_names(n_axles):
    """The road inputs of a three-dimensional vehicle's system, in order.

    Parameters
    ----------
    n_axles : int

    Returns
    -------
    (tuple of str, tuple of str)
        ``u1_left, u1_right, ..., un_right`` (road displacement under each
        wheel, m) and ``du1_left, ..., dun_right`` (its rate, m/s).
    """
    u = tuple(f"u{j + 1}_{side}" for j in range(n_axles) for side in SIDES)
    return u, tuple("d" + name for name in u)


@functools.lru_cache(maxsize=256)
def two_track_matrices(vehicle):
    """The whole three-dimensional vehicle as state-space arrays driven by each wheel's road input.

    The pitch-plane system (driven by the half-sum ``(u_jL + u_jR)/2``)
    and the roll system (driven by the half-difference ``(u_jL - u_jR)/2``)
    side by side: state ``[x_pitch, x_roll]``, input columns ``u1_left,
    u1_right, u2_left, ...`` (see :func:`wheel_input_names`), outputs every
    output of the vehicle's random response except the tyre force rates:
    the pitch-plane ones (axle totals), the per-wheel ones and the roll
    ones (docs/model.md section 15).

    Parameters
    ----------
    vehicle : Vehicle
        A three-dimensional vehicle.

    Returns
    -------
    VehicleMatrices
        ``B_u``, ``B_du``, ``D_u``, ``D_du`` with ``2 n_axles`` columns, one
        per wheel, left before right for each axle.
    """
    from .statespace import vehicle_matrices

    pitch, roll = vehicle_matrices(vehicle), roll_matrices(vehicle)
    n = vehicle.n_axles
    nxp, nxr = pitch.A.shape[0], roll.A.shape[0]
    A = np.zeros((nxp + nxr, nxp + nxr))
    A[:nxp, :nxp], A[nxp:, nxp:] = pitch.A, roll.A

    B_u = per_wheel_columns(np.vstack([pitch.B_u, np.zeros((nxr, n))]), np.vstack([np.zeros((nxp, n)), roll.B_u]))
    B_du = per_wheel_columns(np.vstack([pitch.B_du, np.zeros((nxr, n))]), np.vstack([np.zeros((nxp, n)), roll.B_du]))
    combos = wheel_combinations(pitch.output_names, roll.output_names, n)

    def rows(system, before, after, matrix):
        return {name: np.concatenate([np.zeros(before), row, np.zeros(after)]) for name, row in zip(system, matrix)}

    none = {}
    return VehicleMatrices(
        A=A,
        B_u=B_u,
        B_du=B_du,
        C=combined_rows(
            combos, rows(pitch.output_names, 0, nxr, pitch.C), rows(roll.output_names, nxp, 0, roll.C), nxp + nxr
        ),
        D_u=per_wheel_columns(
            combined_rows(combos, rows(pitch.output_names, 0, 0, pitch.D_u), none, n),
            combined_rows(combos, none, rows(roll.output_names, 0, 0, roll.D_u), n),
        ),
        D_du=per_wheel_columns(
            combined_rows(combos, rows(pitch.output_names, 0, 0, pitch.D_du), none, n),
            combined_rows(combos, none, rows(roll.output_names, 0, 0, roll.D_du), n),
        ),
        state_names=pitch.state_names + roll.state_names,
        output_names=tuple(combos),
    )


def per_wheel_columns(half_sum, half_difference):
    """Input columns per wheel from the columns per axle of the half-sum and the half-difference.

    ``u_s = (u_L + u_R)/2`` and ``u_d = (u_L - u_R)/2``, so a term ``S u_s +
    D u_d`` is ``(S + D)/2 u_L + (S - D)/2 u_R``.

    Parameters
    ----------
    half_sum, half_difference : ndarray, (..., n_axles)
        The columns of the half-sum's and the half-difference's inputs.

    Returns
    -------
    ndarray, (..., 2 n_axles)
        Left before right for each axle.
    """
    out = np.empty(half_sum.shape[:-1] + (2 * half_sum.shape[-1],))
    out[..., 0::2], out[..., 1::2] = (half_sum + half_difference) / 2.0, (half_sum - half_difference) / 2.0
    return out


def combined_rows(combos, sum_rows, difference_rows, width):
    """Rows of the combined outputs from rows of the two systems' outputs.

    Row ``i`` is ``w_s sum_rows[y_s] + w_d difference_rows[y_d]`` for the
    output's terms ``((y_s, w_s), (y_d, w_d))`` of :func:`wheel_combinations`;
    a term that is None, or whose output has no row in its mapping, adds
    nothing.

    Parameters
    ----------
    combos : dict
        Output name -> its two terms (:func:`wheel_combinations`).
    sum_rows, difference_rows : Mapping[str, ndarray]
        A row (all of one width) per output of the pitch-plane system and
        of the roll system.
    width : int
        The rows' width.

    Returns
    -------
    ndarray, (len(combos), width)
    """
    out = np.zeros((len(combos), width))
    for i, terms in enumerate(combos.values()):
        for term, rows in zip(terms, (sum_rows, difference_rows)):
            if term is not None and term[0] in rows:
                out[i] += term[1] * rows[term[0]]
    return out


def half_sum_and_difference(arrays):
    """A per-wheel system's arrays driven by the half-sum and by the half-difference of each axle's inputs.

    With ``u_L = u_s + u_d`` and ``u_R = u_s - u_d``, the columns ``B_L u_L
    + B_R u_R`` become ``(B_L + B_R) u_s + (B_L - B_R) u_d``.

    Parameters
    ----------
    arrays : VehicleMatrices
        Input columns per wheel, left before right for each axle.

    Returns
    -------
    (VehicleMatrices, VehicleMatrices)
        One road input per axle each: the half-sum's, the half-difference's.
    """

    def pair(sign):
        def fold(matrix):
            return matrix[:, 0::2] + sign * matrix[:, 1::2]

        return VehicleMatrices(
            A=arrays.A,
            B_u=fold(arrays.B_u),
            B_du=fold(arrays.B_du),
            C=arrays.C,
            D_u=fold(arrays.D_u),
            D_du=fold(arrays.D_du),
            state_names=arrays.state_names,
            output_names=arrays.output_names,
        )

    return pair(1.0), pair(-1.0)


def per_wheel_arrays(half_sum, half_difference):
    """The inverse of :func:`half_sum_and_difference`: input columns per wheel, left before right.

    Parameters
    ----------
    half_sum, half_difference : VehicleMatrices
        One road input per axle each.

    Returns
    -------
    VehicleMatrices
    """

    unfold = per_wheel_columns
    return VehicleMatrices(
        A=half_sum.A,
        B_u=unfold(half_sum.B_u, half_difference.B_u),
        B_du=unfold(half_sum.B_du, half_difference.B_du),
        C=half_sum.C,
        D_u=unfold(half_sum.D_u, half_difference.D_u),
        D_du=unfold(half_sum.D_du, half_difference.D_du),
        state_names=half_sum.state_names,
        output_names=half_sum.output_names,
    )


def side_friction_fixed_point(vehicle, friction, friction_velocity, respond, tolerance=1e-12):
    """Equivalent damping of dry friction split between each axle's two sides (docs/model.md, three dimensions).

    Each side of axle ``j`` carries half the axle's friction force ``F_j``
    at its spring (lateral ``+-s_j/2``); its relative velocity is the
    side's suspension deflection rate, whose variance is the half-sum
    part's plus the half-difference part's (uncorrelated for a real
    coherence), ``sigma_side^2 = sigma(susp_defl_rate_j)^2 + sigma(s_j/2
    (phi_b - phi_j)')^2``, the same on both sides of a symmetric vehicle.
    The Gaussian equivalent damping of a side is ``k_F(F_j/2,
    sigma_side)``; both laws are proportional to the force, so the axle's
    two sides together add ``k_F(F_j, sigma_side)`` to its total damping,
    which keeps the vehicle symmetric (both systems take it). The fixed
    point ``k = k_F(F, sigma_side(c + k))`` is solved as the pitch plane's
    (:func:`~vehicle_ss.friction.solve_fixed_point`); on identical paths
    ``sigma_side`` is the pitch-plane rate and the result is the
    pitch-plane one.

    Parameters
    ----------
    vehicle : Vehicle
        A three-dimensional vehicle.
    friction : ndarray, (n_axles,)
        Coulomb friction force of each axle's suspension (both sides), N.
    friction_velocity : float or None
        ``eps`` of the smoothed law, m/s; None for ideal Coulomb.
    respond : callable
        ``(friction-free Vehicle, locked axles) -> TwoTrackResponse`` on the
        road and at the speed analysed, the locked axles (a tuple of 0-based
        indices, empty by default) held rigid to their bodies
        (docs/model.md section 27).
    tolerance : float
        Relative change of the total damping at which to stop (tighter than
        the pitch plane's 1e-10, so that the two fixed points meet to
        rounding where they must).

    Returns
    -------
    (Vehicle, TwoTrackResponse, ndarray, int, ndarray of bool)
        The friction-free vehicle with the equivalent damping, its
        response, the equivalent friction damping per axle (N s/m; 0 where
        locked), the covariance solves taken and the axles whose sides are
        locked.

    """
    from dataclasses import replace

    from .friction import COULOMB_GAIN, solve_fixed_point, starting_damping
    from .plausibility import PlausibilityWarning
    from .vehicle import build_vehicle

    damping = np.array([a.suspension_damping for a in vehicle.axles], dtype=float)
    friction = np.asarray(friction, dtype=float)
    n = vehicle.n_axles
    kept = {}
    held = ()

    def design(extra):
        with warnings.catch_warnings():
            # The equivalent damping is the linearisation's, not a value the user gave: near a lock it passes
            # any damper's range, which the plausibility check would report for every iterate.
            warnings.simplefilter("ignore", PlausibilityWarning)
            axles = [
                replace(a, suspension_damping=float(c + k), suspension_friction=0.0)
                for a, c, k in zip(vehicle.axles, damping, extra)
            ]
            return build_vehicle(
                vehicle.bodies,
                axles,
                vehicle.hitches,
                vehicle.driver_seat,
                vehicle.longitudinal_coupling,
                vehicle.name,
                mounts=vehicle.mounts,  # section 19: a cab on its mounts and the suspended seat stay
                seat=vehicle.seat,
            )

    def side_rate_rms(extra):
        damped = design(extra)
        response = respond(damped, held)
        kept[(tuple(np.asarray(extra).tolist()), held)] = (damped, response)
        # Both sides alike (a symmetric vehicle): the left side's rate is the side's (0 where locked).
        return np.array([response.rms[f"susp_defl_rate_{j + 1}_left"] for j in range(n)])

    extra, iterations, diverging = solve_fixed_point(
        side_rate_rms,
        damping,
        friction,
        friction_velocity,
        tolerance=tolerance,
        start=starting_damping(damping, friction),
    )
    may_lock = np.ones(n, dtype=bool)
    while np.any(diverging):
        # Section 27: both sides of a diverging axle lock together when each side's friction covers the RMS
        # force its rigid link carries, F_lock/2 +- M_lock/s (uncorrelated halves); tested once per axle.
        for j in np.flatnonzero(diverging):
            trial = tuple(sorted(set(held) | {int(j)}))
            rigid = respond(design(extra), trial)
            spring_track = vehicle.axles[j].effective_spring_track
            side = math.sqrt(
                rigid.rms[f"lock_force_{j + 1}"] ** 2 / 4.0 + rigid.rms[f"lock_moment_{j + 1}"] ** 2 / spring_track**2
            )
            if COULOMB_GAIN * friction[j] / 2.0 >= side:
                held = trial
            # Tested once: an axle whose friction does not hold it is solved on as sliding (section 9's rule).
            may_lock[j] = False
        active = np.where(np.isin(np.arange(n), held), 0.0, friction)
        extra, count, diverging = solve_fixed_point(
            side_rate_rms,
            damping,
            active,
            friction_velocity,
            may_lock=may_lock,
            tolerance=tolerance,
            start=starting_damping(damping, active),
        )
        iterations += int(count)
    key = (tuple(np.asarray(extra).tolist()), held)
    damped, response = kept[key] if key in kept else (design(extra), respond(design(extra), held))
    return damped, response, extra, int(iterations), np.isin(np.arange(n), held)


DIRECT_COHERENCE_LIMIT = 10.0
"""``method="frequency"`` applies a frequency-dependent coherence up to this many times the fit band's upper end."""


def coherence_remainder_covariance(aug, speed, weight, n_top):
    """``(1/pi) int_0^{w_top} Re H(iw) (g(n) - g(n_top)) H(iw)^* dw``: the coherence's part beyond a constant.

    With ``H`` the delayed transfer from the unit-intensity noise of one
    wheel path's road filter (its PSD ``S``) to the outputs, the covariance
    on the profile of PSD ``g(n) S(n)`` is that of ``g(n_top) S`` (the
    frequency method on the scaled filter, tails included) plus this
    integral, with ``n = w / (2 pi v)`` and ``w_top = 2 pi v n_top``.

    Parameters
    ----------
    aug : Augmented
        One design on one path's road filter, finite-variance outputs only.
    speed : float
        m/s.
    weight : callable
        ``g(n)``, the PSD factor at spatial frequency ``n`` (cycles/m).
    n_top : float
        Spatial frequency above which ``g`` is held at ``g(n_top)``, cycles/m.

    Returns
    -------
    ndarray, (ny, ny)
    """
    from . import _augmented

    poles = _augmented.panel_poles(aug)
    d = np.asarray(aug.tau)[:, None] - np.asarray(aug.tau)[None, :]
    longest = float(np.max(np.abs(d)))
    oscillation_width = 4.0 * math.pi / longest if longest > 0 else np.inf
    omega_top = 2.0 * math.pi * speed * n_top
    edges = _augmented._panel_edges(poles, omega_top, oscillation_width)
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * (edges[1:] - edges[:-1])
    omega = (mid[:, None] + half[:, None] * _augmented._GAUSS_NODES[None, :]).ravel()
    n = omega / (2.0 * math.pi * speed)
    factor = (half[:, None] * _augmented._GAUSS_WEIGHTS[None, :]).ravel() * (
        np.asarray(weight(n), dtype=float) - float(weight(np.array([n_top]))[0])
    )
    ny = aug.Cv.shape[0]
    total = np.zeros((ny, ny), dtype=complex)
    chunk = 4096
    for start in range(0, omega.size, chunk):
        H = _augmented.delayed_transfer(aug, omega[start : start + chunk])
        total += (H * factor[start : start + chunk, None]).T @ H.conj()
    cov = total.real / math.pi
    return 0.5 * (cov + cov.T)


class _ScaledRoad(RoadModel):
    """A road model whose profile is ``scale`` times another's (PSD times ``scale^2``)."""

    def __init__(self, road, scale):
        self.road, self.scale = road, float(scale)

    def __reduce__(self):
        return (_ScaledRoad, (self.road, self.scale))

    def __repr__(self):
        return f"{self.scale:.6g} x {self.road!r}"

    def _spatial_psd(self, n):
        return self.scale**2 * self.road._spatial_psd(n)

    def _filter(self, speed):
        f = self.road._filter(speed)
        return RoadFilter(
            A=f.A,
            b=f.b,
            c_u=self.scale * f.c_u,
            d_u=self.scale * f.d_u,
            c_du=self.scale * f.c_du,
            d_du=self.scale * f.d_du,
            state_names=f.state_names,
        )


def chrono_coherence(road_class, path_spacing, waviness=2.0, a=1.0):
    """The coherence form of Project Chrono's two-track random terrain, as a callable of ``n``.

    ``gamma(Omega) = (1 + (Omega B^a / Omega_p)^w)^(-p)`` with ``Omega = 2 pi n``
    (rad/m) and ``B`` the path spacing (docs/model.md section 15; Chrono's
    ``RandomSurfaceTerrain::Coherence``, whose header cites Loehe and
    Zehelein 2005 and Quarz 2004). The value is read as ``gamma``, not
    ``gamma^2``, as Chrono uses it.

    Parameters
    ----------
    road_class : {"A", "B", "C", "D", "E"}
        ISO 8608 class, which picks ``(Omega_p, p)`` from :data:`CHRONO_COHERENCE`.
    path_spacing : float
        ``B``, the lateral distance between the wheel paths, m.
    waviness : float
        ``w``: Chrono passes the road's waviness (2 in its presets).
    a : float
        The exponent of ``B`` (1 in Chrono's presets).

    Returns
    -------
    callable
        ``gamma(n)`` for spatial frequencies ``n`` in cycles/m, values in (0, 1].
    """
    if road_class not in CHRONO_COHERENCE:
        raise ValueError(f"road_class must be one of {sorted(CHRONO_COHERENCE)}, got {road_class!r}")
    omega_p, p = CHRONO_COHERENCE[road_class]
    spacing = check.positive("path_spacing", path_spacing, "m")
    return _ChronoCoherence(omega_p, p, float(waviness), float(a), spacing)


@dataclass(frozen=True)
class _ChronoCoherence:
    omega_p: float
    p: float
    w: float
    a: float
    spacing: float

    def __call__(self, n):
        omega = 2.0 * math.pi * np.asarray(n, dtype=float)
        return (1.0 + (omega * self.spacing**self.a / self.omega_p) ** self.w) ** (-self.p)


@dataclass(frozen=True, eq=False)
class TwoTrackRoad(RoadModel):
    """Two wheel paths with the same PSD and a real coherence (docs/model.md section 15).

    As a :class:`RoadModel` (for a pitch-plane vehicle) it is the half-sum
    profile, PSD ``S (1 + gamma)/2``; :attr:`path_road` is one path.

    Parameters
    ----------
    road : RoadModel
        Each path's road model, PSD ``S(n)``.
    coherence : float or callable
        ``gamma(n) = S_LR(n) / S(n)``: a number in [0, 1] (1: identical paths,
        0: independent) or a callable of the spatial frequency ``n``
        (cycles/m) with values in [0, 1] (e.g. :func:`chrono_coherence`).
    path_spacing : float, optional
        Distance between the wheel paths, m (> 0), for coherence models that
        depend on it.
    n_range : (float, float)
        Spatial band of the fit, cycles/m, for a frequency-dependent
        coherence.
    poles : int
        Poles of each fitted filter, for a frequency-dependent coherence.
    relative_degree : int
        Relative degree of each fitted filter (2: a finite road rate, so a
        damped tyre's force has a finite variance).
    """

    road: RoadModel
    coherence: object
    path_spacing: float | None = None
    n_range: tuple = (0.01, 10.0)
    poles: int = 6
    relative_degree: int = 2
    _halves: tuple = field(default=None, repr=False)

    def __post_init__(self):
        if not isinstance(self.road, RoadModel):
            raise TypeError(f"road must be a RoadModel, got {self.road!r}")
        if self.path_spacing is not None:
            object.__setattr__(self, "path_spacing", check.positive("path_spacing", self.path_spacing, "m"))
        if callable(self.coherence):
            n = np.geomspace(*self.n_range, 400)
            values = np.asarray(self.coherence(n), dtype=float)
            if not np.all((values >= 0.0) & (values <= 1.0)):
                bad = float(values[~((values >= 0.0) & (values <= 1.0))][0])
                raise ValueError(f"coherence(n) must lie in [0, 1] (a real coherence), got {bad!r}")
            halves = tuple(self._fit(sign) for sign in (1.0, -1.0))
        else:
            gamma = float(self.coherence)
            if not 0.0 <= gamma <= 1.0:  # also refuses NaN
                raise ValueError(f"coherence must lie in [0, 1] (1: identical paths, 0: independent), got {gamma!r}")
            object.__setattr__(self, "coherence", gamma)
            halves = (
                (_ScaledRoad(self.road, math.sqrt((1 + gamma) / 2)), 0.0),
                (_ScaledRoad(self.road, math.sqrt((1 - gamma) / 2)), 0.0),
            )
        object.__setattr__(self, "_halves", halves)

    def _fit(self, sign):
        def target(n):
            return self.road.spatial_psd(n) * (1.0 + sign * np.asarray(self.coherence(n), dtype=float)) / 2.0

        fitted = fit_road(target, self.n_range, poles=self.poles, relative_degree=self.relative_degree)
        n = np.geomspace(*self.n_range, 400)
        goal = target(n)
        keep = goal > 1e-12 * goal.max()
        error = float(np.sqrt(np.mean((fitted.spatial_psd(n)[keep] / goal[keep] - 1.0) ** 2)))
        return fitted, error

    @property
    def half_sum(self):
        """The half-sum profile ``(u_L + u_R)/2`` as a road model, PSD ``S (1 + gamma)/2``."""
        return self._halves[0][0]

    @property
    def half_difference(self):
        """The half-difference profile ``(u_L - u_R)/2`` as a road model, PSD ``S (1 - gamma)/2``."""
        return self._halves[1][0]

    @property
    def coherence_fit_error(self):
        """RMS relative error of the fitted half-sum and half-difference PSDs over ``n_range`` (0: exact)."""
        return max(self._halves[0][1], self._halves[1][1])

    @property
    def path_road(self):
        """One wheel path's road model."""
        return self.road

    def coherence_at(self, n):
        """The coherence ``gamma(n)`` at spatial frequencies ``n`` (cycles/m).

        Parameters
        ----------
        n : array_like
            Spatial frequency, cycles/m.

        Returns
        -------
        ndarray
        """
        n = np.asarray(n, dtype=float)
        if callable(self.coherence):
            return np.asarray(self.coherence(n), dtype=float)
        return np.full(n.shape, self.coherence)

    def _spatial_psd(self, n):
        return self.half_sum._spatial_psd(n)

    def _filter(self, speed):
        return self.half_sum._filter(speed)


def _is_rational(road):
    return isinstance(road, RationalRoad)


# Sweeps of three-dimensional vehicles: the roll system of every design at once.
def batched_roll_matrices(parts, static_tyre_loads, design_name=None, locked=()):
    """The roll systems of a batch of designs as state-space arrays with a leading design axis.

    The one implementation of the roll system's arrays (docs/model.md
    section 15; :func:`roll_matrices` is its one-design case), assembled
    for ``D`` designs at once from the batched parts of
    :func:`~vehicle_ss.parameters.design_parts`, whose numbers may be arrays
    of one value per design.

    Parameters
    ----------
    parts : dict
        ``bodies``, ``axles``, ``hitches``, ``driver_seat`` as unchecked
        named tuples.
    static_tyre_loads : ndarray, (D, n_axles)
        Each design's static axle loads, N.
    design_name : callable, optional
        ``design index -> str`` for the message of a design whose net roll
        stiffness is at or below zero.
    locked : tuple of int
        Axles (0-based) whose suspensions friction holds rigid: their roll
        coordinates are eliminated (``phi_j = phi_b``) and the outputs
        ``lock_moment_j`` (N m) added (docs/model.md section 27).

    Returns
    -------
    SimpleNamespace
        ``A`` (D, 2 nr, 2 nr), ``B_u``, ``B_du`` (D, 2 nr, n), ``C`` (D, ny,
        2 nr), ``D_u``, ``D_du`` (D, ny, n), ``output_names`` and
        ``coordinates`` (the roll coordinates, the states' first half).

    Raises
    ------
    ValueError
        If a design's net roll stiffness is at or below zero (the body and
        the design named).
    """

    bodies, axles, hitches, seat = parts["bodies"], parts["axles"], parts["hitches"], parts["driver_seat"]
    mounts, suspended = parts.get("mounts", ()), parts.get("seat")
    loads = np.asarray(static_tyre_loads, dtype=float)
    D, n = loads.shape
    design_name = design_name or (lambda index: f"design {index}")

    def value(x):
        return np.broadcast_to(np.asarray(x, dtype=float), (D,))

    index = {b.name: i for i, b in enumerate(bodies)}
    mech = batched_roll_mechanics(bodies, axles, hitches, D, mounts, suspended, parts.get("groups", ()))
    M, K, C, Kf, Cf = (mech[key] for key in ("M", "K", "C", "Kf", "Cf"))
    body_row, axle_row, seat_rows = mech["body_row"], mech["axle_row"], mech["seat_rows"]
    group_rows = mech["group_rows"]  # section 21: the walking beams' half-difference motion, (D, nr)
    net, gravity, nr = mech["net"], mech["gravity"], len(mech["names"])
    bad = np.argwhere(~(net > gravity))
    if bad.size:
        k, g = bad[0]
        members = " and ".join(repr(name) for name in mech["members"][g])
        raise ValueError(
            f"body {members}: the net roll stiffness is at or below zero at {design_name(k)}: its suspensions, "
            f"anti-roll bars and tyres give {net[k, g]:.6g} N m/rad, gravity takes m g h = {gravity[k, g]:.6g} N m/rad "
            "(lower cg_above_roll_axis or stiffen the roll)"
        )
    coordinates = mech["names"]
    full = None
    if locked:
        # Section 27: an axle locked by its friction rolls with its body, phi_j = phi_b: r = T r' drops its
        # coordinate; every row over r becomes one over r' (row T), the equations T^T (.) T.
        full = SimpleNamespace(M=M, K=K, C=C, Kf=Kf, Cf=Cf, axle_row=axle_row)
        T = np.eye(nr)
        for j in locked:
            T[axle_row[j].argmax()] = body_row[index[axles[j].body]]  # the axle's roll is its body's
        kept = [k for k in range(nr) if k not in {int(axle_row[j].argmax()) for j in locked}]
        T = T[:, kept]
        M, K, C = (T.T @ X @ T for X in (M, K, C))
        Kf, Cf = T.T @ Kf, T.T @ Cf
        body_row, axle_row = [row @ T for row in body_row], [row @ T for row in axle_row]
        seat_rows = {name: row @ T for name, row in seat_rows.items()}
        group_rows = {name: row @ T for name, row in group_rows.items()}
        coordinates, nr = tuple(coordinates[k] for k in kept), len(kept)
    acc = np.linalg.solve(M, np.concatenate([-K, -C, Kf, Cf], axis=-1))
    acc_x, acc_u, acc_du = acc[..., : 2 * nr], acc[..., 2 * nr : 2 * nr + n], acc[..., 2 * nr + n :]
    A = np.zeros((D, 2 * nr, 2 * nr))
    A[:, :nr, nr:] = np.eye(nr)
    A[:, nr:] = acc_x
    B_u = np.concatenate([np.zeros((D, nr, n)), acc_u], axis=1)
    B_du = np.concatenate([np.zeros((D, nr, n)), acc_du], axis=1)
    out_names, C_rows, Du_rows, Ddu_rows = [], [], [], []
    zero = np.zeros((D, n))

    def add(name, c, du=zero, ddu=zero):
        out_names.append(name)
        C_rows.append(np.broadcast_to(c, (D, 2 * nr)))
        Du_rows.append(np.broadcast_to(du, (D, n)))
        Ddu_rows.append(np.broadcast_to(ddu, (D, n)))

    def position(row, scale=1.0):
        return np.asarray(scale)[..., None] * np.concatenate([row, np.zeros(nr)])[None]

    def rate(row, scale=1.0):
        return np.asarray(scale)[..., None] * np.concatenate([np.zeros(nr), row])[None]

    def acceleration(row, scale=1.0):
        scale = np.asarray(scale)[..., None]
        return scale * (row @ acc_x), scale * (row @ acc_u), scale * (row @ acc_du)

    for j, a in enumerate(axles):
        e = axle_row[j]
        t = value(a.track)
        s = t if a.spring_track is None else value(a.spring_track)
        unit = np.zeros((D, n))
        unit[:, j] = 1.0
        kt, ct = value(a.tyre_stiffness), value(a.tyre_damping)
        # F_jd = kt/2 (u_d - t/2 phi_j) + ct/2 (u_d' - t/2 phi_j'), as roll_matrices.
        add(
            f"tyre_force_{j + 1}",
            position(e, -kt * t / 4) + rate(e, -ct * t / 4),
            (kt / 2)[:, None] * unit,
            (ct / 2)[:, None] * unit,
        )
        add(f"tyre_defl_{j + 1}", position(e, t / 2), -unit)
        d = body_row[index[a.body]] - e
        add(f"susp_defl_{j + 1}", position(d, s / 2))
        add(f"susp_defl_rate_{j + 1}", rate(d, s / 2))
    for i, b in enumerate(bodies):
        row = body_row[i]
        add(f"{b.name}_roll", position(row))
        add(f"{b.name}_roll_rate", rate(row))
        add(f"{b.name}_roll_acc", *acceleration(row))
    for j in range(n):
        row = axle_row[j]
        add(f"axle_{j + 1}_roll", position(row))
        add(f"axle_{j + 1}_roll_rate", rate(row))
        add(f"axle_{j + 1}_roll_acc", *acceleration(row))
    for name, row in group_rows.items():  # section 21: group_g_roll, group_g_pitch_difference and their rates
        add(name, np.concatenate([row, np.zeros_like(row)], axis=-1))
        add(f"{name}_rate", np.concatenate([np.zeros_like(row), row], axis=-1))
    for j in range(n):
        k = out_names.index(f"tyre_force_{j + 1}")
        scale = (2.0 / loads[:, j])[:, None]
        add(f"load_transfer_{j + 1}", *(scale * r[k] for r in (C_rows, Du_rows, Ddu_rows)))
    if seat is not None:
        b = index[seat.body]
        row = body_row[b]
        arm = value(bodies[b].cg_above_roll_axis) + value(seat.height)
        c, du, ddu = acceleration(row, -arm)
        add("driver_lat_acc", c + GRAVITY * position(row), du, ddu)
        add("driver_lat_acc_kinematic", c, du, ddu)
        add("driver_acc", *acceleration(row, value(seat.y)))
    if mounts or suspended is not None:  # section 19: the mounts' and the seat's roll parts, as roll_matrices
        _mounts.add_roll_outputs(
            add,
            position,
            rate,
            acceleration,
            bodies,
            body_row,
            mounts,
            suspended,
            seat_rows,
            value,
            None if suspended is None else bodies[index[suspended.body]].cg_above_roll_axis,
        )
    for j in locked:
        # Section 27: the roll moment the rigid link carries is what the free equations leave over on the
        # axle's row, M_lock,j = e_j^T (M T r'' + C T r' + K T r' - Kf u_d - Cf u_d').
        a = int(full.axle_row[j].argmax())
        inertia = full.M[:, a] @ T
        rows = (np.einsum("dk,dkm->dm", inertia, part) for part in (acc_x, acc_u, acc_du))
        c, du, ddu = rows
        add(
            f"lock_moment_{j + 1}",
            c + np.concatenate([full.K[:, a] @ T, full.C[:, a] @ T], axis=-1),
            du - full.Kf[:, a],
            ddu - full.Cf[:, a],
        )
    return SimpleNamespace(
        A=A,
        B_u=B_u,
        B_du=B_du,
        C=np.stack(C_rows, axis=1),
        D_u=np.stack(Du_rows, axis=1),
        D_du=np.stack(Ddu_rows, axis=1),
        output_names=tuple(out_names),
        coordinates=coordinates,
    )


def _roll_variances(roll, road, speeds, positions, name, design_name, contact=None):
    """Variances ``(D, S, ny)`` of batched roll systems on the half-difference profile, exact, and their names.

    ``contact``: ``(D, n)`` tyre contact lengths, m (None: point contact).
    """
    from . import _augmented, _engine
    from .stability import check_stable, infinite_variance_causes

    filters, filter_eig = _engine._stacked_filters(road, speeds)
    filters = _engine.with_windows(filters, None if contact is None else contact[:, None, :], speeds[None, :])
    vm = SimpleNamespace(**{k: (v[:, None] if isinstance(v, np.ndarray) else v) for k, v in vars(roll).items()})
    tau = positions[:, None, :] / speeds[None, :, None]
    aug, names = _engine.with_tyre_force_rates(
        _augmented.augment(vm, filters, tau), roll.output_names, positions.shape[1]
    )
    eig = check_stable(vm.A, name, design_name=lambda index: design_name(index[0]))
    infinite = _augmented.infinite_rows(aug)
    values = np.maximum(
        _augmented.exact_covariance(aug, diagonal_only=True, vehicle_eig=eig, filter_eig=filter_eig), 0.0
    )
    values = np.broadcast_to(values, infinite.shape).copy()
    values[infinite] = np.inf
    causes = {}
    if infinite.any():
        white = [_engine.road_filter(road, float(v))[0] for v in speeds]
        causes = infinite_variance_causes(
            names,
            infinite.any(axis=(0, 1)),
            np.abs(roll.D_u).max(axis=0),
            np.abs(roll.D_du).max(axis=0),
            max(abs(f.d_u) for f in white),
            max(abs(f.d_du) for f in white),
        )
    return names, values, causes


def three_dimensional_sweep(
    vehicle, road, speeds, speed_axis, grids, friction=None, progress=None, workers=None, executor=None
):
    """The exact sweep of a three-dimensional vehicle, batched over the designs (docs/model.md section 15).

    The half-sum part of every design is the pitch-plane sweep's (the
    batched engine on the half-sum profile); the roll systems of all
    designs are assembled at once (:func:`batched_roll_matrices`) and solved
    batched on the half-difference profile; every output's variance is
    the sum of its two parts' (the halves are uncorrelated for a real
    coherence). The same numbers as a loop of
    :func:`~vehicle_ss.random_response` at each grid point.

    Parameters
    ----------
    vehicle : Vehicle
        A three-dimensional vehicle.
    road : RoadModel or TwoTrackRoad
        A one-track road is a two-track road of coherence 1.
    speeds : ndarray
        m/s.
    speed_axis : bool
        Whether the speeds form the last axis of the grid.
    grids : Mapping[str, array_like]
        Parameter name -> values, as :func:`~vehicle_ss.sweep`.
    friction : None
        Suspension friction is not batched here (the caller loops).
    progress : bool, optional
    workers : int, optional
    executor : concurrent.futures.Executor, optional
        For the half-sum part, as :func:`~vehicle_ss.sweep`.

    Returns
    -------
    SweepResult
    """
    from . import _engine
    from ._immutable import FrozenMapping
    from ._progress import Progress
    from ._results import FrictionState, read_only
    from ._workers import check_workers, executor_for
    from .covariance import road_holding_of
    from .sweeps import GridDesignName, SweepResult, _parameter_designs, designs_of_parts

    if not isinstance(road, TwoTrackRoad):
        road = TwoTrackRoad(road, 1.0)
    one_mount = [name for name in grids if name.startswith("mount_") and "." in name]
    if one_mount:
        # Section 19: one mount of a symmetric pair changed alone makes the set asymmetric, which the split refuses.
        raise ValueError(
            f"sweep of a three-dimensional vehicle over {', '.join(one_mount)}: changing one mount of a symmetric "
            "pair alone makes the mounts asymmetric, which the exact split into pitch-plane and roll systems cannot "
            "take (docs/model.md section 19); build each design with both mounts of the pair changed instead"
        )
    axes, shape, parts = _parameter_designs(vehicle, grids)
    design_name = GridDesignName(tuple(axes), tuple(axes.values()), shape)
    check_workers(workers, executor)
    designs = designs_of_parts(vehicle, parts, design_name=design_name)
    roll = batched_roll_matrices(parts, designs.static_tyre_loads, design_name)
    D, S, n = designs.count, speeds.size, designs.n_axles
    contact = designs.contact_length
    pieces = _engine.chunk_count(D, S)
    with (
        Progress(2 * D * S, "sweep: designs x speeds", progress) as meter,
        executor_for(workers, executor, pieces) as runner,
    ):
        total = _engine.solve(designs, road.half_sum, speeds, meter=meter, executor=runner)
        chunk = max(1, _engine.CHUNK // S)
        pieces = []
        for start in range(0, D, chunk):
            stop = min(start + chunk, D)
            part = SimpleNamespace(
                **{k: (v[start:stop] if isinstance(v, np.ndarray) else v) for k, v in vars(roll).items()}
            )
            pieces.append(
                _roll_variances(
                    part,
                    road.half_difference,
                    speeds,
                    designs.axle_positions[start:stop],
                    f"{vehicle.name} (roll)",
                    lambda k, start=start: design_name(start + k),
                    None if contact is None else contact[start:stop],
                )
            )
            meter.advance((stop - start) * S)
    roll_names = pieces[0][0]
    roll_variance = np.concatenate([p[1] for p in pieces])
    roll_causes = {}
    for p in pieces:
        roll_causes.update(p[2])
    combos = wheel_combinations(total.names, roll_names, n)
    full_shape = tuple(shape) + ((S,) if speed_axis else ())
    if speed_axis:
        axes = {**axes, "speed": speeds}
    rms, causes = {}, {}
    for name, terms in combos.items():
        variance = np.zeros((D, S))
        for (source_names, values, source_causes), term in zip(
            ((total.names, total.variance, total.causes), (roll_names, roll_variance, roll_causes)), terms
        ):
            if term is None:
                continue
            k = source_names.index(term[0])
            variance = variance + term[1] ** 2 * values[:, :, k]
            if source_names[k] in source_causes:
                causes[name] = source_causes[source_names[k]]
        rms[name] = read_only(np.sqrt(variance).reshape(full_shape))
    speed_grid = np.broadcast_to(speeds[None, :], (D, S)).reshape(full_shape)
    loads = np.broadcast_to(designs.static_tyre_loads[:, None, :], (D, S, n)).reshape(full_shape + (n,))
    holding, _ = road_holding_of(loads, rms, n, speed_grid)

    def grid(array):
        return array.reshape(full_shape + array.shape[2:])

    state = FrictionState(
        suspension_friction=grid(total.suspension_friction),
        friction_velocity=None,
        equivalent_damping=grid(total.equivalent_damping),
        locked=grid(total.locked),
        friction_iterations=grid(total.friction_iterations),
    )
    return SweepResult(
        axes=FrozenMapping({name: read_only(axis) for name, axis in axes.items()}),
        shape=full_shape,
        names=tuple(combos),
        rms=FrozenMapping(rms),
        infinite_variance=FrozenMapping(causes),
        road_holding=holding,
        friction=state,
    )
