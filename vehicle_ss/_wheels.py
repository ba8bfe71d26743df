"""A three-dimensional vehicle wheel by wheel, for the time domain.

docs/model.md, "Two wheel paths in the time domain", states the model.

The random response splits a symmetric vehicle into the pitch-plane system
(driven by the half-sum of the paths) and the roll system (driven by the
half-difference). Lift-off couples them: each wheel's contact force is
``max(0, P_j/2 + F_w)`` of its own deflection. :func:`wheel_system` joins the
two systems into one, in coordinates where every wheel's vertical motion is
one coordinate (the axle's ``z_j`` and ``phi_j`` become ``z_jL = z_j + t_j/2
phi_j`` and ``z_jR = z_j - t_j/2 phi_j``), so the compiled loops of
:mod:`vehicle_ss._kernels` run it unchanged, with one tyre per wheel of half
the axle's tyre stiffness and damping and half its static load.

Wheels are numbered ``2 j`` (left) and ``2 j + 1`` (right) for axle ``j``
(0-based); inputs are ``[u_w, du_w]`` over the wheels in that order.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .assembly import _roll_mechanics
from .covariance import _wheel_combinations
from .statespace import VehicleMatrices, kinematic_rows, vehicle_matrices
from .twotrack import roll_matrices

__all__ = []  # private


@dataclass(frozen=True, eq=False)
class WheelSystem:
    """The joined pitch-plane and roll systems of a three-dimensional vehicle, in wheel coordinates.

    Attributes
    ----------
    linear : VehicleMatrices
        ``x' = A x + B_u u + B_du du``, ``y = C x + D_u u + D_du du`` with
        ``x = [Q, Q']`` over the wheel coordinates and ``u`` per wheel.
    mass, suspension_stiffness, suspension_damping : ndarray, (N, N)
        The equations of motion without the tyres, over the wheel coordinates.
    slots : ndarray of int, (2 n,)
        The coordinate of each wheel's vertical motion.
    tyre_stiffness, tyre_damping, loads : ndarray, (2 n,)
        Per wheel: half the axle's (N/m, N s/m, N).
    static_shape : ndarray, (N, 2 n)
        ``Q0 = static_shape @ u(0)`` at rest on the road heights ``u(0)``.
    output_rows : tuple of ndarray
        ``(Cx, Cacc, Cf, Du, Ddu)``: every output as ``Cx x + Cacc Q'' + Cf F
        + Du u + Ddu du`` with ``F`` the wheels' dynamic contact forces (the
        nonlinear loop's form).
    """

    linear: VehicleMatrices
    mass: np.ndarray
    suspension_stiffness: np.ndarray
    suspension_damping: np.ndarray
    slots: np.ndarray
    tyre_stiffness: np.ndarray
    tyre_damping: np.ndarray
    loads: np.ndarray
    static_shape: np.ndarray
    output_rows: tuple


@functools.lru_cache(maxsize=64)
def wheel_system(vehicle):
    """The wheel-by-wheel system of a three-dimensional vehicle (see the module docstring)."""
    vm, rm = vehicle_matrices(vehicle), roll_matrices(vehicle)
    mech = vehicle.mechanics
    roll = _roll_mechanics(vehicle.bodies, vehicle.axles, vehicle.hitches, vehicle.driver_seat)
    n, nq, nr = vehicle.n_axles, vehicle.n_coordinates, len(roll["names"])
    N, W = nq + nr, 2 * vehicle.n_axles
    pitch = np.concatenate([np.arange(nq), N + np.arange(nq)])  # pitch-plane states in [Q, Q']
    rolls = np.concatenate([nq + np.arange(nr), N + nq + np.arange(nr)])
    half_sum, half_difference = np.zeros((n, W)), np.zeros((n, W))
    for j in range(n):
        half_sum[j, 2 * j : 2 * j + 2] = 0.5
        half_difference[j, 2 * j : 2 * j + 2] = (0.5, -0.5)

    # The joined linear system in the original coordinates Q = [q, r].
    A = np.zeros((2 * N, 2 * N))
    A[np.ix_(pitch, pitch)] = vm.A
    A[np.ix_(rolls, rolls)] = rm.A
    B = np.zeros((2 * N, 2 * W))
    B[pitch] = np.hstack([vm.B_u @ half_sum, vm.B_du @ half_sum])
    B[rolls] = np.hstack([rm.B_u @ half_difference, rm.B_du @ half_difference])
    combos = _wheel_combinations(vm.output_names, rm.output_names, n)
    names = tuple(combos)
    C, D = np.zeros((len(names), 2 * N)), np.zeros((len(names), 2 * W))
    Cacc, Cf = np.zeros((len(names), N)), np.zeros((len(names), W))

    # What each system's output owes to the accelerations (a row over its
    # coordinates) and to the tyre forces (a row over the wheels).
    sum_acc = {acc: row for _, _, acc, row in kinematic_rows(mech, [b.name for b in vehicle.bodies])}
    sum_force = {f"tyre_force_{j + 1}": np.repeat(np.eye(n)[j], 2) for j in range(n)}  # F_j = F_jL + F_jR
    diff_acc, diff_force = {}, {}
    index = {b.name: i for i, b in enumerate(vehicle.bodies)}
    for i, b in enumerate(vehicle.bodies):
        diff_acc[f"{b.name}_roll_acc"] = roll["body_row"][i]
    for j in range(n):
        diff_acc[f"axle_{j + 1}_roll_acc"] = roll["axle_row"][j]
        sides = np.zeros(W)
        sides[2 * j : 2 * j + 2] = (0.5, -0.5)
        diff_force[f"tyre_force_{j + 1}"] = sides  # F_jd = (F_jL - F_jR)/2
        diff_force[f"load_transfer_{j + 1}"] = 2.0 * sides / vehicle.static_tyre_loads[j]
    seat = vehicle.driver_seat
    if seat is not None:
        body = vehicle.bodies[index[seat.body]]
        row = roll["body_row"][index[seat.body]]
        arm = body.cg_above_roll_axis + seat.height
        diff_acc["driver_lat_acc"] = diff_acc["driver_lat_acc_kinematic"] = -arm * row
        diff_acc["driver_acc"] = seat.y * row
    sum_index = {name: k for k, name in enumerate(vm.output_names)}
    diff_index = {name: k for k, name in enumerate(rm.output_names)}
    for i, name in enumerate(names):
        term_sum, term_diff = combos[name]
        if term_sum is not None:
            k, w = sum_index[term_sum[0]], term_sum[1]
            C[i, pitch] += w * vm.C[k]
            D[i] += w * np.concatenate([vm.D_u[k] @ half_sum, vm.D_du[k] @ half_sum])
            if term_sum[0] in sum_acc:
                Cacc[i, :nq] += w * sum_acc[term_sum[0]]
            if term_sum[0] in sum_force:
                Cf[i] += w * sum_force[term_sum[0]]
        if term_diff is not None:
            k, w = diff_index[term_diff[0]], term_diff[1]
            C[i, rolls] += w * rm.C[k]
            D[i] += w * np.concatenate([rm.D_u[k] @ half_difference, rm.D_du[k] @ half_difference])
            if term_diff[0] in diff_acc:
                Cacc[i, nq:] += w * diff_acc[term_diff[0]]
            if term_diff[0] in diff_force:
                Cf[i] += w * diff_force[term_diff[0]]

    # Wheel coordinates: Q = T Q', the axle's (z_j, phi_j) -> (z_jL, z_jR).
    T = np.eye(N)
    slots = np.empty(W, dtype=np.int64)
    for j, axle in enumerate(vehicle.axles):
        s = mech.axle_slots[j]
        a = nq + int(np.flatnonzero(roll["axle_row"][j])[0])
        T[s, s] = T[s, a] = 0.5
        T[a, s], T[a, a] = 1.0 / axle.track, -1.0 / axle.track
        slots[2 * j], slots[2 * j + 1] = s, a
    Tx = np.zeros((2 * N, 2 * N))
    Tx[:N, :N] = Tx[N:, N:] = T
    Tx_inv = np.linalg.inv(Tx)
    A_w, B_w, C_w = Tx_inv @ A @ Tx, Tx_inv @ B, C @ Tx
    linear = VehicleMatrices(
        A=A_w,
        B_u=B_w[:, :W],
        B_du=B_w[:, W:],
        C=C_w,
        D_u=D[:, :W],
        D_du=D[:, W:],
        state_names=tuple(f"wheel_coordinate_{k + 1}" for k in range(N))
        + tuple(f"wheel_coordinate_{k + 1}_rate" for k in range(N)),
        output_names=names,
    )

    # The equations of motion without the tyres (added per wheel by the loop).
    kt = np.repeat(np.array(mech.tyre_stiffness) / 2.0, 2)
    ct = np.repeat(np.array(mech.tyre_damping) / 2.0, 2)
    M, K, Cd = np.zeros((N, N)), np.zeros((N, N)), np.zeros((N, N))
    M[:nq, :nq], M[nq:, nq:] = mech.mass, roll["M"]
    K[:nq, :nq], K[nq:, nq:] = mech.stiffness, roll["K"]
    Cd[:nq, :nq], Cd[nq:, nq:] = mech.damping, roll["C"]
    M, K, Cd = T.T @ M @ T, T.T @ K @ T, T.T @ Cd @ T
    K_s, C_s = K.copy(), Cd.copy()
    K_s[slots, slots] -= kt
    C_s[slots, slots] -= ct
    road_stiffness = np.zeros((N, W))
    road_stiffness[slots, np.arange(W)] = kt

    # Every output as Cx x + Cacc Q'' + Cf F + Du u + Ddu du: what the linear
    # form owes to the (linear) accelerations and tyre forces is taken out,
    # so that the loop puts in the nonlinear ones.
    Cacc_w = Cacc @ T
    Fx = np.zeros((W, 2 * N))
    Fx[np.arange(W), slots] = -kt
    Fx[np.arange(W), N + slots] = -ct
    Fin = np.hstack([np.diag(kt), np.diag(ct)])
    Cx = C_w - Cacc_w @ A_w[N:] - Cf @ Fx
    Din = D - Cacc_w @ B_w[N:] - Cf @ Fin
    # Rounding leaves ~1e-16 relative where the linear form was all
    # acceleration or tyre force: zero, as the pitch-plane loop's rows are,
    # so that a wheel off the road reads exactly -P_j/2.
    scale = np.maximum(np.max(np.abs(C_w), axis=1), np.max(np.abs(D), axis=1))
    for rows in (Cx, Din):
        rows[np.max(np.abs(rows), axis=1) <= 1e-12 * scale] = 0.0
    return WheelSystem(
        linear=linear,
        mass=M,
        suspension_stiffness=K_s,
        suspension_damping=C_s,
        slots=slots,
        tyre_stiffness=kt,
        tyre_damping=ct,
        loads=np.repeat(np.asarray(vehicle.static_tyre_loads, dtype=float) / 2.0, 2),
        static_shape=np.linalg.solve(K, road_stiffness),
        output_rows=tuple(np.ascontiguousarray(a) for a in (Cx, Cacc_w, Cf, Din[:, :W], Din[:, W:])),
    )
