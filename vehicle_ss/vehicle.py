"""Pitch-plane vehicle description and the builder of its equations of motion.

A vehicle is a set of rigid bodies (bounce and pitch, or bounce only), axles
hung from the bodies, and hitches between the bodies. :func:`build_vehicle`
turns such a description into the linear equations of motion (MODEL.md
section 3)::

    M q'' + C q' + K q = Cf u' + Kf u

with ``u`` the road displacement under each axle, and into the static tyre
loads from static equilibrium ``K q0 = Q_gravity`` (MODEL.md section 4).

Conventions: displacements positive up from static equilibrium, pitch
positive nose-up, longitudinal positions ``x`` positive ahead of a body's
centre of gravity (CG), heights positive above it. SI units throughout.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

import numpy as np

from . import _validation as check

__all__ = [
    "GRAVITY",
    "Body",
    "Axle",
    "Hitch",
    "DriverSeat",
    "Vehicle",
    "build_vehicle",
]

GRAVITY = 9.81
"""Acceleration due to gravity, m/s^2 (MODEL.md section 2)."""


@dataclass(frozen=True)
class Body:
    """A rigid sprung body moving in bounce and, optionally, pitch.

    Parameters
    ----------
    name : str
        Name used in coordinate and output names (``"tractor"``,
        ``"trailer"``, ``"body"``).
    mass : float
        Sprung mass, kg.
    pitch_inertia : float or None
        Pitch moment of inertia about the CG, kg m^2. ``None`` makes the body
        bounce-only (a quarter car's body).
    """

    name: str
    mass: float
    pitch_inertia: float | None = None

    def __post_init__(self):
        _check_name("Body.name", self.name)
        object.__setattr__(self, "mass", check.positive(f"mass of body {self.name!r}", self.mass, "kg"))
        if self.pitch_inertia is not None:
            object.__setattr__(
                self,
                "pitch_inertia",
                check.positive(f"pitch_inertia of body {self.name!r}", self.pitch_inertia, "kg m^2"),
            )

    @property
    def pitches(self):
        """True when the body has a pitch degree of freedom."""
        return self.pitch_inertia is not None


@dataclass(frozen=True)
class Axle:
    """An axle hung from a body: suspension, unsprung mass and tyre.

    Parameters
    ----------
    body : str
        Name of the body the suspension is attached to.
    x : float
        Position of the axle ahead of that body's CG, m (negative behind).
    unsprung_mass : float
        Axle (unsprung) mass, kg.
    suspension_stiffness, suspension_damping : float
        Linear spring, N/m, and viscous damper, N s/m, between the body point
        above the axle and the axle.
    tyre_stiffness, tyre_damping : float
        Linear spring, N/m, and damper, N s/m, between the axle and the road
        (point contact).
    """

    body: str
    x: float
    unsprung_mass: float
    suspension_stiffness: float
    suspension_damping: float
    tyre_stiffness: float
    tyre_damping: float = 0.0

    def __post_init__(self):
        what = f"axle on {self.body!r} at x={self.x!r}"
        object.__setattr__(self, "x", check.finite(f"x of {what}", self.x))
        for attribute, unit, rule in (
            ("unsprung_mass", "kg", check.positive),
            ("suspension_stiffness", "N/m", check.positive),
            ("suspension_damping", "N s/m", check.non_negative),
            ("tyre_stiffness", "N/m", check.positive),
            ("tyre_damping", "N s/m", check.non_negative),
        ):
            value = rule(f"{attribute} of {what}", getattr(self, attribute), unit)
            object.__setattr__(self, attribute, value)


@dataclass(frozen=True)
class Hitch:
    """A coupling between a towing (front) body and a towed (rear) body.

    Parameters
    ----------
    kind : {"pin", "drawbar"}
        ``"pin"``: a fifth wheel; the two points move together vertically and
        the towed body's bounce becomes a dependent coordinate. ``"drawbar"``:
        a link pinned at both ends; to first order it carries no vertical
        force, so it only couples the units' longitudinal motion.
    front, rear : str
        Names of the towing and the towed body.
    front_x, rear_x : float
        Position of the coupling point ahead of each body's CG, m (the fifth
        wheel behind the tractor CG is negative; the kingpin ahead of the
        trailer CG is positive). For a drawbar, its two ends.
    front_height, rear_height : float
        Height of the coupling point above each body's CG, m. Used only by the
        longitudinal hitch coupling (MODEL.md section 3).
    """

    kind: str
    front: str
    rear: str
    front_x: float
    rear_x: float
    front_height: float = 0.0
    rear_height: float = 0.0

    def __post_init__(self):
        if self.kind not in ("pin", "drawbar"):
            raise ValueError(f"Hitch.kind must be 'pin' or 'drawbar', got {self.kind!r}")
        if self.front == self.rear:
            raise ValueError(f"Hitch joins body {self.front!r} to itself")
        for attribute in ("front_x", "rear_x", "front_height", "rear_height"):
            value = check.finite(f"{attribute} of the {self.kind} hitch {self.front!r}-{self.rear!r}", getattr(self, attribute))
            object.__setattr__(self, attribute, value)


@dataclass(frozen=True)
class DriverSeat:
    """Where the driver sits: a point on a body (the cab floor under the seat).

    Parameters
    ----------
    body : str
        Body carrying the cab.
    x : float
        Seat position ahead of the body's CG, m.
    height : float
        Seat height above the body's CG, m.
    """

    body: str
    x: float
    height: float

    def __post_init__(self):
        object.__setattr__(self, "x", check.finite("DriverSeat.x", self.x))
        object.__setattr__(self, "height", check.finite("DriverSeat.height", self.height))


@dataclass(frozen=True, eq=False)
class Vehicle:
    """The linear equations of motion of a pitch-plane vehicle.

    Build it with :func:`build_vehicle` or a preset
    (:func:`~vehicle_ss.tractor_semitrailer`, :func:`~vehicle_ss.quarter_car`,
    :func:`~vehicle_ss.half_car`); the arrays are read-only.

    Attributes
    ----------
    name : str
    bodies, axles, hitches : tuple
        The description it was built from.
    driver_seat : DriverSeat or None
    longitudinal_coupling : bool
        Whether the hitch longitudinal coupling term is in the mass matrix.
    coordinate_names : tuple of str
        Names of the generalised coordinates ``q`` (m or rad).
    mass_matrix, damping_matrix, stiffness_matrix : ndarray
        ``M`` (kg, kg m^2), ``C`` (N s/m), ``K`` (N/m), each ``nq x nq``.
    road_damping_matrix, road_stiffness_matrix : ndarray
        ``Cf`` (N s/m) and ``Kf`` (N/m), ``nq x n_axles``.
    axle_positions : ndarray
        Distance of each axle behind the leading axle, m (the wheelbase
        offsets ``L_j`` that become the delays ``L_j / v``).
    static_tyre_loads : ndarray
        Static tyre force on the road at each axle, N (compression positive).
    point_rows : Mapping[str, ndarray]
        Rows over ``q`` giving named physical displacements: each body's
        bounce (``"<body>_bounce"``) and pitch (``"<body>_pitch"``), the
        suspension deflections (``"susp_defl_j"``, extension positive), and
        for a vehicle with a driver seat ``"driver_vertical"`` and
        ``"driver_fore_aft"``.
    parameters : object or None
        The preset's parameter set, when built by a preset.
    """

    name: str
    bodies: tuple
    axles: tuple
    hitches: tuple
    driver_seat: DriverSeat | None
    longitudinal_coupling: bool
    coordinate_names: tuple
    mass_matrix: np.ndarray
    damping_matrix: np.ndarray
    stiffness_matrix: np.ndarray
    road_damping_matrix: np.ndarray
    road_stiffness_matrix: np.ndarray
    axle_positions: np.ndarray
    static_tyre_loads: np.ndarray
    point_rows: Mapping[str, np.ndarray] = field(repr=False)
    parameters: object = None

    @property
    def n_axles(self):
        """Number of axles."""
        return len(self.axles)

    @property
    def n_coordinates(self):
        """Number of generalised coordinates (degrees of freedom)."""
        return len(self.coordinate_names)

    def with_parameters(self, **changes):
        """Return the same preset vehicle with some parameters changed.

        Parameters
        ----------
        **changes
            Preset parameter names (e.g. ``c2=45e3``) and their new values,
            SI units.

        Returns
        -------
        Vehicle
        """
        if self.parameters is None:
            raise TypeError(
                f"vehicle {self.name!r} was built from a description, not a preset; "
                "change the description and call build_vehicle instead"
            )
        return self.parameters.replace(**changes).build()

    def __repr__(self):
        return (
            f"Vehicle({self.name!r}, bodies={[b.name for b in self.bodies]}, "
            f"axles={self.n_axles}, coordinates={list(self.coordinate_names)})"
        )


def build_vehicle(bodies, axles, hitches=(), driver_seat=None, longitudinal_coupling=False, name="vehicle", parameters=None):
    """Derive the equations of motion of a pitch-plane vehicle.

    Parameters
    ----------
    bodies : sequence of Body
        The first body leads; every other body must be towed by exactly one
        hitch whose towing body comes earlier in the sequence.
    axles : sequence of Axle
        In the order their signals are numbered (1-based in output names).
    hitches : sequence of Hitch
    driver_seat : DriverSeat, optional
        Adds the ``driver_acc`` and ``driver_fore_aft_acc`` outputs.
    longitudinal_coupling : bool
        Add the kinetic energy of the units' common longitudinal motion,
        driven through the hitches by pitch (MODEL.md section 3).
    name : str
    parameters : object, optional
        A preset parameter set to keep with the vehicle (see
        :meth:`Vehicle.with_parameters`).

    Returns
    -------
    Vehicle

    Raises
    ------
    ValueError
        If the description is inconsistent (unknown body names, a body towed
        twice or not at all), not statically supported, or gives a static
        tyre load <= 0.
    """
    bodies = tuple(bodies)
    axles = tuple(axles)
    hitches = tuple(hitches)
    _check_description(bodies, axles, hitches, driver_seat)

    index = {body.name: i for i, body in enumerate(bodies)}
    towing_hitch = {index[h.rear]: h for h in hitches}

    # Independent coordinates: bodies in order (bounce unless pinned, then
    # pitch), then the axles; MODEL.md's q = [z_t, th_t, th_s, z_1, z_2, z_3].
    names = []
    bounce_slot, pitch_slot = {}, {}
    for i, body in enumerate(bodies):
        pinned = i in towing_hitch and towing_hitch[i].kind == "pin"
        if not pinned:
            bounce_slot[i] = len(names)
            names.append(f"{body.name}_bounce")
        if body.pitches:
            pitch_slot[i] = len(names)
            names.append(f"{body.name}_pitch")
    axle_slot = []
    for j in range(len(axles)):
        axle_slot.append(len(names))
        names.append(f"axle_{j + 1}")
    nq = len(names)

    def unit(slot):
        row = np.zeros(nq)
        row[slot] = 1.0
        return row

    # Rows over q of each body's bounce and pitch, and of each body CG's
    # longitudinal position relative to the leading body's (rigid rotation:
    # a point at height h above the CG moves back by h*theta).
    bounce = [None] * len(bodies)
    pitch = [unit(pitch_slot[i]) if i in pitch_slot else np.zeros(nq) for i in range(len(bodies))]
    longitudinal = [None] * len(bodies)
    cg_position = np.zeros(len(bodies))
    for i in range(len(bodies)):
        if i not in towing_hitch:
            bounce[i] = unit(bounce_slot[i])
            longitudinal[i] = np.zeros(nq)
            continue
        hitch = towing_hitch[i]
        front = index[hitch.front]
        if hitch.kind == "pin":
            hitch_point = bounce[front] + hitch.front_x * pitch[front]
            bounce[i] = hitch_point - hitch.rear_x * pitch[i]
        else:
            bounce[i] = unit(bounce_slot[i])
        longitudinal[i] = (
            longitudinal[front] - hitch.front_height * pitch[front] + hitch.rear_height * pitch[i]
        )
        cg_position[i] = cg_position[front] + hitch.front_x - hitch.rear_x

    mass = np.zeros((nq, nq))
    stiffness = np.zeros((nq, nq))
    damping = np.zeros((nq, nq))
    road_stiffness = np.zeros((nq, len(axles)))
    road_damping = np.zeros((nq, len(axles)))
    gravity_force = np.zeros(nq)
    point_rows = {}

    for i, body in enumerate(bodies):
        mass += body.mass * np.outer(bounce[i], bounce[i])
        gravity_force -= GRAVITY * body.mass * bounce[i]
        if body.pitches:
            mass += body.pitch_inertia * np.outer(pitch[i], pitch[i])
        point_rows[f"{body.name}_bounce"] = bounce[i]
        if body.pitches:
            point_rows[f"{body.name}_pitch"] = pitch[i]

    axle_position_along = np.empty(len(axles))
    for j, axle in enumerate(axles):
        b = index[axle.body]
        axle_row = unit(axle_slot[j])
        deflection = bounce[b] + axle.x * pitch[b] - axle_row
        point_rows[f"susp_defl_{j + 1}"] = deflection
        stiffness += axle.suspension_stiffness * np.outer(deflection, deflection)
        damping += axle.suspension_damping * np.outer(deflection, deflection)
        stiffness += axle.tyre_stiffness * np.outer(axle_row, axle_row)
        damping += axle.tyre_damping * np.outer(axle_row, axle_row)
        road_stiffness[:, j] = axle.tyre_stiffness * axle_row
        road_damping[:, j] = axle.tyre_damping * axle_row
        mass += axle.unsprung_mass * np.outer(axle_row, axle_row)
        gravity_force -= GRAVITY * axle.unsprung_mass * axle_row
        axle_position_along[j] = cg_position[b] + axle.x

    if longitudinal_coupling and hitches:
        # Eliminating the free common longitudinal coordinate (zero total
        # longitudinal momentum) leaves R^T (diag(m) - m m^T / sum(m)) R.
        unit_mass = np.array([body.mass for body in bodies])
        for axle in axles:
            unit_mass[index[axle.body]] += axle.unsprung_mass
        rows = np.array(longitudinal)
        momentum = unit_mass @ rows
        mass += rows.T @ (unit_mass[:, None] * rows) - np.outer(momentum, momentum) / unit_mass.sum()
        # Longitudinal displacement of each CG in the zero-momentum frame.
        longitudinal = list(rows - momentum / unit_mass.sum())
    else:
        longitudinal = [np.zeros(nq) for _ in bodies]

    if driver_seat is not None:
        b = index[driver_seat.body]
        point_rows["driver_vertical"] = bounce[b] + driver_seat.x * pitch[b]
        point_rows["driver_fore_aft"] = longitudinal[b] - driver_seat.height * pitch[b]

    static_deflection = _static_equilibrium(stiffness, gravity_force, names)
    static_tyre_loads = np.array(
        [-axle.tyre_stiffness * static_deflection[axle_slot[j]] for j, axle in enumerate(axles)]
    )
    for j, load in enumerate(static_tyre_loads):
        if not load > 0.0:
            raise ValueError(
                f"static tyre load of axle {j + 1} is {load:.6g} N; it must be positive "
                "(the vehicle would not rest on that axle: check the axle positions and masses)"
            )

    return Vehicle(
        name=name,
        bodies=bodies,
        axles=axles,
        hitches=hitches,
        driver_seat=driver_seat,
        longitudinal_coupling=bool(longitudinal_coupling and hitches),
        coordinate_names=tuple(names),
        mass_matrix=_frozen(mass),
        damping_matrix=_frozen(damping),
        stiffness_matrix=_frozen(stiffness),
        road_damping_matrix=_frozen(road_damping),
        road_stiffness_matrix=_frozen(road_stiffness),
        axle_positions=_frozen(axle_position_along.max() - axle_position_along),
        static_tyre_loads=_frozen(static_tyre_loads),
        point_rows=MappingProxyType({key: _frozen(row) for key, row in point_rows.items()}),
        parameters=parameters,
    )


def _static_equilibrium(stiffness, gravity_force, names):
    """Solve ``K q0 = Q_gravity``, refusing a vehicle that is not supported."""
    try:
        np.linalg.cholesky(stiffness)
    except np.linalg.LinAlgError:
        eigenvalues, vectors = np.linalg.eigh(stiffness)
        free = names[int(np.argmax(np.abs(vectors[:, 0])))]
        raise ValueError(
            "vehicle is not statically supported: the stiffness matrix is singular "
            f"(coordinate {free!r} can move without deflecting any spring)"
        ) from None
    return np.linalg.solve(stiffness, gravity_force)


def _check_description(bodies, axles, hitches, driver_seat):
    if not bodies:
        raise ValueError("a vehicle needs at least one body")
    if not axles:
        raise ValueError("a vehicle needs at least one axle")
    for item, kind in [(b, Body) for b in bodies] + [(a, Axle) for a in axles] + [(h, Hitch) for h in hitches]:
        if not isinstance(item, kind):
            raise TypeError(f"expected a {kind.__name__}, got {item!r}")
    index = {}
    for i, body in enumerate(bodies):
        if body.name in index:
            raise ValueError(f"two bodies are named {body.name!r}")
        index[body.name] = i
    for j, axle in enumerate(axles):
        if axle.body not in index:
            raise ValueError(f"axle {j + 1} hangs from unknown body {axle.body!r}")
    towed = {}
    for hitch in hitches:
        for end in (hitch.front, hitch.rear):
            if end not in index:
                raise ValueError(f"hitch names unknown body {end!r}")
        if hitch.rear in towed:
            raise ValueError(f"body {hitch.rear!r} is towed by more than one hitch")
        if index[hitch.front] >= index[hitch.rear]:
            raise ValueError(
                f"hitch {hitch.front!r}-{hitch.rear!r}: the towing body must come before the towed body"
            )
        towed[hitch.rear] = hitch
    if bodies[0].name in towed:
        raise ValueError(f"the leading body {bodies[0].name!r} cannot be towed")
    for body in bodies[1:]:
        if body.name not in towed:
            raise ValueError(f"body {body.name!r} is not connected: give it a hitch to a body ahead of it")
    if driver_seat is not None:
        if not isinstance(driver_seat, DriverSeat):
            raise TypeError(f"driver_seat must be a DriverSeat, got {driver_seat!r}")
        if driver_seat.body not in index:
            raise ValueError(f"driver seat is on unknown body {driver_seat.body!r}")


def _check_name(what, name):
    if not isinstance(name, str) or not name.isidentifier():
        raise ValueError(f"{what} must be an identifier-like string (used in signal names), got {name!r}")


def _frozen(array):
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array


def replace_checked(instance, changes, what):
    """``dataclasses.replace`` that names an unknown parameter in a ValueError."""
    known = {f.name for f in dataclasses.fields(instance)}
    unknown = sorted(set(changes) - known)
    if unknown:
        raise ValueError(f"unknown {what} parameter(s) {unknown}; known: {sorted(known)}")
    return dataclasses.replace(instance, **changes)
