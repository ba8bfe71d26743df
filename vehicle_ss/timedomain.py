"""Time-domain runs: sample road profiles, linear and nonlinear simulation.

:func:`road_profile` draws a stationary Gaussian profile with a road model's
spatial PSD exactly at the sample points (the shaping filter discretised in
space). :func:`simulate` drives a vehicle over it at a constant speed, every
axle on the same wheel path with its exact wheelbase offset. The linear run
is the state-space model with piecewise-linear road input
(``scipy.signal.lsim``). The nonlinear run adds what the linear model
cannot: wheel lift-off (a tyre only pushes: the contact force is
``max(0, Ps + F)``) and dry (Coulomb) friction in the suspensions, smoothed
as ``f tanh(d'/v_eps)``, integrated with fixed-step Runge-Kutta.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

import numpy as np
import scipy.linalg
import scipy.signal

from . import _validation as check
from ._arguments import check_vehicle_and_road
from .statespace import kinematic_rows, vehicle_matrices

__all__ = ["RoadProfile", "road_profile", "SimulationResult", "simulate"]


@dataclass(frozen=True, eq=False)
class RoadProfile:
    """A sampled road profile on one wheel path.

    Attributes
    ----------
    position : ndarray
        Distance along the road, m (equally spaced).
    elevation : ndarray
        Road height, m.
    slope : ndarray
        ``du/dx`` (dimensionless), exact at the samples where the road's slope
        has finite variance, else the profile's finite-difference slope.
    """

    position: np.ndarray
    elevation: np.ndarray
    slope: np.ndarray

    @property
    def spacing(self):
        """Sample spacing, m."""
        return float(self.position[1] - self.position[0])


def road_profile(road, length, spacing=0.01, seed=None):
    """Draw a road profile with the road model's spatial PSD.

    The road's shaping filter at 1 m/s is a filter in distance; its exact
    discretisation over ``spacing`` (``x_{k+1} = expm(A h) x_k + e_k`` with
    ``cov(e) = P - Phi P Phi^T``, ``P`` the stationary covariance) gives
    samples with exactly the right joint statistics, starting in the
    stationary state.

    Parameters
    ----------
    road : road model
    length : float
        Profile length, m.
    spacing : float
        Sample spacing, m (resolve the shortest wavelength that matters: the
        paper's road reaches ``nh = 10`` cycles/m, so 0.01 m by default).
    seed : int or numpy.random.Generator, optional
        For a reproducible profile.

    Returns
    -------
    RoadProfile
    """
    check_vehicle_and_road(road=road)
    length = check.positive("length", length, "m")
    spacing = check.positive("spacing", spacing, "m")
    count = int(np.floor(length / spacing)) + 1
    if count < 2:
        raise ValueError(f"length ({length} m) must hold at least two samples of spacing {spacing} m")
    rng = np.random.default_rng(seed)
    f = road.filter(1.0)  # time at 1 m/s is distance
    P = scipy.linalg.solve_continuous_lyapunov(f.A, -np.outer(f.b, f.b))
    P = 0.5 * (P + P.T)
    Phi = scipy.linalg.expm(f.A * spacing)
    Q = P - Phi @ P @ Phi.T
    Q = 0.5 * (Q + Q.T)

    def root(S):
        values, vectors = np.linalg.eigh(S)
        return vectors * np.sqrt(np.clip(values, 0.0, None))

    # Initial state first, then the noise row by row: a longer profile from
    # the same seed starts with the shorter one.
    states = np.empty((count, f.order))
    states[0] = root(P) @ rng.standard_normal(f.order)
    noise = rng.standard_normal((count, f.order)) @ root(Q).T
    for k in range(1, count):
        states[k] = Phi @ states[k - 1] + noise[k]
    elevation = states @ f.c_u
    position = spacing * np.arange(count)
    if f.d_du == 0.0:
        slope = states @ f.c_du
    else:
        slope = np.gradient(elevation, spacing)
    return RoadProfile(position=position, elevation=elevation, slope=slope)


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Time histories of a simulation.

    Attributes
    ----------
    time : ndarray
        s.
    outputs : Mapping[str, ndarray]
        Every output of :func:`~vehicle_ss.vehicle_matrices` (SI units);
        in a nonlinear run ``tyre_force_j`` is the actual dynamic contact
        force (``>= -Ps_j``) and the accelerations are the nonlinear ones.
    road : ndarray, (n_axles, n_times)
        Road height under each axle, m.
    in_contact : ndarray of bool, (n_axles, n_times)
        False while a wheel is off the road.
    """

    time: np.ndarray
    outputs: Mapping[str, np.ndarray]
    road: np.ndarray
    in_contact: np.ndarray

    def rms(self, name, skip=0.0):
        """RMS of output ``name`` after discarding the first ``skip`` seconds."""
        keep = self.time >= self.time[0] + skip
        return float(np.sqrt(np.mean(self.outputs[name][keep] ** 2)))

    def lift_off_fraction(self, skip=0.0):
        """Fraction of the time each wheel is off the road."""
        keep = self.time >= self.time[0] + skip
        return 1.0 - self.in_contact[:, keep].mean(axis=1)


def _axle_inputs(vehicle, profile, speed, count):
    """Road height and rate under each axle at each time step."""
    dt = profile.spacing / speed
    time = dt * np.arange(count)
    lead = profile.position[0] + np.max(vehicle.axle_positions)
    positions = lead - np.asarray(vehicle.axle_positions)[:, None] + speed * time[None, :]
    u = np.interp(positions, profile.position, profile.elevation)
    du = speed * np.interp(positions, profile.position, profile.slope)
    return time, u, du


def simulate(vehicle, profile, speed, lift_off=False, suspension_friction=None, friction_velocity=0.01, substeps=2):
    """Drive a vehicle over a road profile at constant speed.

    The last axle starts at the profile's start; the run ends when the
    leading axle reaches its end. The vehicle starts at rest in its static
    position on the initial road heights, so discard the first seconds
    (``SimulationResult.rms(name, skip=...)``) for stationary statistics.

    Parameters
    ----------
    vehicle : Vehicle
    profile : RoadProfile
    speed : float
        m/s; the time step is ``profile.spacing / speed``.
    lift_off : bool
        Let wheels leave the road (tyres carry no tension).
    suspension_friction : float or sequence of float, optional
        Coulomb friction force of each suspension, N (one value for all, or
        one per axle); default: the axles' ``suspension_friction``.
    friction_velocity : float
        Suspension velocity (m/s) over which the friction force builds up
        (``tanh`` smoothing); smaller is closer to ideal dry friction and
        needs more ``substeps``.
    substeps : int
        Runge-Kutta steps per time step in a nonlinear run.

    Returns
    -------
    SimulationResult
    """
    check_vehicle_and_road(vehicle)
    if not isinstance(profile, RoadProfile):
        raise TypeError(f"profile must be a RoadProfile (see road_profile), got {type(profile).__name__}")
    speed = check.speed(speed)
    n = vehicle.n_axles
    friction = np.array(vehicle.mechanics.suspension_friction) if suspension_friction is None else check.per_axle("suspension_friction", suspension_friction, n, "N")
    friction_velocity = check.positive("friction_velocity", friction_velocity, "m/s")
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) or substeps < 1:
        raise ValueError(f"substeps must be a whole number >= 1, got {substeps!r}")
    travel = profile.position[-1] - profile.position[0] - np.max(vehicle.axle_positions)
    count = int(np.floor(travel / profile.spacing + 1e-9)) + 1
    if count < 2:
        raise ValueError(
            f"the profile ({profile.position[-1] - profile.position[0]:.3g} m) is shorter than the vehicle's "
            f"wheelbase ({np.max(vehicle.axle_positions):.3g} m) plus one step"
        )
    time, u, du = _axle_inputs(vehicle, profile, speed, count)
    vm = vehicle_matrices(vehicle)
    mech = vehicle.mechanics
    nq = vehicle.n_coordinates
    # Start at rest in the static shape on the initial road: K q0 = Kf u(0).
    x0 = np.concatenate([np.linalg.solve(mech.stiffness, mech.road_stiffness @ u[:, 0]), np.zeros(nq)])
    inputs = np.vstack([u, du])
    nonlinear = lift_off or np.any(friction > 0.0)
    if not nonlinear:
        _, y, _ = scipy.signal.lsim((vm.A, np.hstack([vm.B_u, vm.B_du]), vm.C, np.hstack([vm.D_u, vm.D_du])), inputs.T, time, X0=x0)
        y = np.atleast_2d(y.T) if y.ndim > 1 else y[None, :]
        outputs = dict(zip(vm.output_names, y))
        return SimulationResult(time, MappingProxyType(outputs), u, np.ones((n, count), dtype=bool))
    return _simulate_nonlinear(vehicle, vm, time, u, du, x0, lift_off, friction, friction_velocity, int(substeps))


def _simulate_nonlinear(vehicle, vm, time, u, du, x0, lift_off, friction, friction_velocity, substeps):
    mech = vehicle.mechanics
    nq = vehicle.n_coordinates
    n = vehicle.n_axles
    slots = list(mech.axle_slots)
    kt, ct = np.asarray(mech.tyre_stiffness), np.asarray(mech.tyre_damping)
    loads = np.asarray(vehicle.static_tyre_loads)
    # Suspension-only K and C: the tyre forces are applied separately.
    K = np.array(mech.stiffness)
    C = np.array(mech.damping)
    K[slots, slots] -= kt
    C[slots, slots] -= ct
    M_inv = np.linalg.inv(mech.mass)
    deflection = np.array([mech.point_rows[f"susp_defl_{j + 1}"] for j in range(n)])  # (n, nq)
    # q'' = -MK q - MC q' + MT F_tyre - MD (f tanh(d'/v_eps)), all arrays over
    # time as well (columns), so the post-processing below is vectorised too.
    MK, MC = M_inv @ K, M_inv @ C
    MT, MD = M_inv[:, slots], M_inv @ deflection.T
    has_friction = bool(np.any(friction > 0.0))

    def tyre_forces(q, qd, uj, duj):
        force = -(kt[:, None] * (q[slots] - uj) + ct[:, None] * (qd[slots] - duj))
        return np.maximum(force, -loads[:, None]) if lift_off else force

    def accelerations(q, qd, uj, duj):
        qdd = -MK @ q - MC @ qd + MT @ tyre_forces(q, qd, uj, duj)
        if has_friction:
            qdd -= MD @ (friction[:, None] * np.tanh((deflection @ qd) / friction_velocity))
        return qdd

    def derivative(state, uj, duj):
        return np.concatenate([state[nq:], accelerations(state[:nq], state[nq:], uj, duj)])

    count = time.size
    states = np.empty((count, 2 * nq))
    states[0] = x0
    state = x0[:, None].copy()
    h = (time[1] - time[0]) / substeps
    for k in range(count - 1):
        for s in range(substeps):
            # Road input linear in time within the step, as in the linear run.
            u0, u1, u2 = (u[:, k, None] + a * (u[:, k + 1, None] - u[:, k, None]) for a in ((s / substeps), (s + 0.5) / substeps, (s + 1) / substeps))
            d0, d1, d2 = (du[:, k, None] + a * (du[:, k + 1, None] - du[:, k, None]) for a in ((s / substeps), (s + 0.5) / substeps, (s + 1) / substeps))
            k1 = derivative(state, u0, d0)
            k2 = derivative(state + 0.5 * h * k1, u1, d1)
            k3 = derivative(state + 0.5 * h * k2, u1, d1)
            k4 = derivative(state + h * k3, u2, d2)
            state = state + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        states[k + 1] = state[:, 0]

    q, qd = states[:, :nq].T, states[:, nq:].T
    outputs = dict(zip(vm.output_names, vm.C @ states.T + vm.D_u @ u + vm.D_du @ du))
    forces = tyre_forces(q, qd, u, du)
    qdd = accelerations(q, qd, u, du)
    for j in range(n):
        outputs[f"tyre_force_{j + 1}"] = forces[j]
    for _, _, acc_name, row in kinematic_rows(mech, [body.name for body in vehicle.bodies]):
        outputs[acc_name] = row @ qdd
    in_contact = forces > -loads[:, None] if lift_off else np.ones((n, count), dtype=bool)
    return SimulationResult(time, MappingProxyType(outputs), u, in_contact)
