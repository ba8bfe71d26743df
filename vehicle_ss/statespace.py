"""The vehicle as a state-space system with named road inputs and outputs.

State ``x = [q, q']``; inputs ``[u_1..u_n, du_1..du_n]`` (road displacement
under each axle, m, and its rate, m/s); outputs named as listed in
:func:`output_names`. :func:`vehicle_matrices` gives the plain arrays that the
numerical core uses; :func:`vehicle_system` wraps them in a
``control.StateSpace``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["VehicleMatrices", "vehicle_matrices", "vehicle_system", "output_names"]


@dataclass(frozen=True, eq=False)
class VehicleMatrices:
    """State-space arrays of a vehicle, split by input kind.

    ``x' = A x + B_u u + B_du du`` and ``y = C x + D_u u + D_du du``.

    Attributes
    ----------
    A : ndarray, (2 nq, 2 nq)
    B_u, B_du : ndarray, (2 nq, n_axles)
    C : ndarray, (n_outputs, 2 nq)
    D_u, D_du : ndarray, (n_outputs, n_axles)
    state_names, output_names : tuple of str
    """

    A: np.ndarray
    B_u: np.ndarray
    B_du: np.ndarray
    C: np.ndarray
    D_u: np.ndarray
    D_du: np.ndarray
    state_names: tuple
    output_names: tuple


def vehicle_matrices(vehicle):
    """Build the state-space arrays of a vehicle.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    VehicleMatrices
        Outputs, each in SI units: ``tyre_force_j`` (N, compression
        positive), ``tyre_defl_j`` (m, ``z_j - u_j``), ``susp_defl_j`` (m,
        extension positive) per axle; per body ``<body>_bounce`` (m),
        ``<body>_bounce_rate`` (m/s), ``<body>_acc`` (m/s^2) and, for a
        pitching body, ``<body>_pitch`` (rad), ``<body>_pitch_rate`` (rad/s),
        ``<body>_pitch_acc`` (rad/s^2); per axle ``axle_j`` (m),
        ``axle_j_rate``, ``axle_j_acc``; with a driver seat ``driver_acc``
        (vertical, m/s^2) and ``driver_fore_aft_acc`` (m/s^2).
    """
    nq = vehicle.n_coordinates
    n = vehicle.n_axles
    M = vehicle.mass_matrix
    K = vehicle.stiffness_matrix
    Cd = vehicle.damping_matrix
    # q'' = Minv (-K q - C q' + Kf u + Cf du)
    acc_x = np.linalg.solve(M, np.hstack([-K, -Cd]))
    acc_u = np.linalg.solve(M, vehicle.road_stiffness_matrix)
    acc_du = np.linalg.solve(M, vehicle.road_damping_matrix)

    A = np.zeros((2 * nq, 2 * nq))
    A[:nq, nq:] = np.eye(nq)
    A[nq:] = acc_x
    B_u = np.vstack([np.zeros((nq, n)), acc_u])
    B_du = np.vstack([np.zeros((nq, n)), acc_du])

    names, C_rows, Du_rows, Ddu_rows = [], [], [], []

    def add(name, c, du=None, ddu=None):
        names.append(name)
        C_rows.append(c)
        Du_rows.append(np.zeros(n) if du is None else du)
        Ddu_rows.append(np.zeros(n) if ddu is None else ddu)

    def add_kinematic(name, row, rate_name, acc_name):
        zeros = np.zeros(nq)
        add(name, np.concatenate([row, zeros]))
        add(rate_name, np.concatenate([zeros, row]))
        add(acc_name, row @ acc_x, row @ acc_u, row @ acc_du)

    rows = vehicle.point_rows
    for j, axle in enumerate(vehicle.axles):
        slot = vehicle.coordinate_names.index(f"axle_{j + 1}")
        e = np.zeros(2 * nq)
        e[slot] = 1.0
        e_rate = np.zeros(2 * nq)
        e_rate[nq + slot] = 1.0
        unit_u = np.zeros(n)
        unit_u[j] = 1.0
        add(
            f"tyre_force_{j + 1}",
            -axle.tyre_stiffness * e - axle.tyre_damping * e_rate,
            axle.tyre_stiffness * unit_u,
            axle.tyre_damping * unit_u,
        )
        add(f"tyre_defl_{j + 1}", e, -unit_u)
        add(f"susp_defl_{j + 1}", np.concatenate([rows[f"susp_defl_{j + 1}"], np.zeros(nq)]))
    for body in vehicle.bodies:
        add_kinematic(f"{body.name}_bounce", rows[f"{body.name}_bounce"], f"{body.name}_bounce_rate", f"{body.name}_acc")
        if body.pitches:
            add_kinematic(
                f"{body.name}_pitch", rows[f"{body.name}_pitch"], f"{body.name}_pitch_rate", f"{body.name}_pitch_acc"
            )
    for j in range(n):
        row = np.zeros(nq)
        row[vehicle.coordinate_names.index(f"axle_{j + 1}")] = 1.0
        add_kinematic(f"axle_{j + 1}", row, f"axle_{j + 1}_rate", f"axle_{j + 1}_acc")
    if vehicle.driver_seat is not None:
        for name, key in (("driver_acc", "driver_vertical"), ("driver_fore_aft_acc", "driver_fore_aft")):
            add(name, rows[key] @ acc_x, rows[key] @ acc_u, rows[key] @ acc_du)

    states = tuple(vehicle.coordinate_names) + tuple(f"{c}_rate" for c in vehicle.coordinate_names)
    return VehicleMatrices(
        A=A,
        B_u=B_u,
        B_du=B_du,
        C=np.array(C_rows),
        D_u=np.array(Du_rows),
        D_du=np.array(Ddu_rows),
        state_names=states,
        output_names=tuple(names),
    )


def output_names(vehicle):
    """Names of the outputs every analysis offers for ``vehicle``.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    tuple of str
    """
    return vehicle_matrices(vehicle).output_names


def vehicle_system(vehicle):
    """The vehicle as a ``control.StateSpace`` with named signals.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    control.StateSpace
        Inputs ``u1..un`` (road displacement under axle j, m) and
        ``du1..dun`` (its rate, m/s); states ``<coordinate>`` and
        ``<coordinate>_rate``; outputs as in :func:`vehicle_matrices`.
    """
    import control

    m = vehicle_matrices(vehicle)
    n = vehicle.n_axles
    inputs = [f"u{j + 1}" for j in range(n)] + [f"du{j + 1}" for j in range(n)]
    return control.ss(
        m.A,
        np.hstack([m.B_u, m.B_du]),
        m.C,
        np.hstack([m.D_u, m.D_du]),
        inputs=inputs,
        outputs=list(m.output_names),
        states=list(m.state_names),
        name=vehicle.name.replace(" ", "_").replace("-", "_"),
    )
