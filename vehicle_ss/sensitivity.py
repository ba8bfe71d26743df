"""Exact sensitivities: the derivative of every RMS, DLC and lift-off probability with respect to every parameter.

:func:`sensitivity` differentiates the random response of
:func:`~vehicle_ss.random_response` (docs/model.md section 18): the arrays of
the filter-augmented system are differentiated with respect to each
parameter (central differences with Richardson extrapolation on the
*assembly*, exact to rounding for these low-order rational arrays), and the
covariance is differentiated exactly from them (:mod:`vehicle_ss._derivatives`:
a second Sylvester equation with the same matrix, and the Frechet derivative
of each delay's exponential).
"""

from __future__ import annotations

import dataclasses
import math
import types
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from . import _augmented, _engine, plausibility
from . import _validation as check
from ._derivatives import covariance_derivatives
from ._immutable import FrozenMapping, ReadOnlyArrays, read_only
from ._lti import with_ride_weighting
from ._results import json_value
from .assembly import mechanics, static_tyre_loads
from .covariance import DEFAULT_PADE_ORDER, quiet_response
from .friction import COULOMB_GAIN, _expected_sech_squared
from .naming import part_fields
from .parameters import design_parts
from .parts import pitches
from .statespace import state_space_arrays
from .systems import linear_model
from .twotrack import TwoTrackRoad
from .vehicle import Vehicle

__all__ = ["Sensitivity", "sensitivity"]

SENSITIVITY_METHODS = ("exact", "pade", "frequency")
"""Covariance methods :func:`sensitivity` differentiates (docs/model.md section 18)."""

ROAD_PARAMETERS = ("gd0", "nc", "nh")
"""The road's parameters :func:`sensitivity` differentiates, where the road model has them."""

# Fields that are positions (m): their step and ranking scale are at least 1 m,
# since a position of zero (a seat at CG height) is an ordinary value.
_POSITION_FIELDS = frozenset({"x", "front_x", "rear_x", "front_height", "rear_height", "height"})
# Fields not differentiated yet: a contact length needs the windowed
# (integrator) solver's derivative.
_NOT_YET = {
    "contact_length": "tyre contact length (the contact-window solver is not differentiated yet)",
}
# Relative step of the differences on the arrays. The arrays are rational in
# each parameter of low degree: Richardson's error ~ h^4 ~ 1e-16, and the
# rounding of a difference ~ eps / h ~ 1e-12 of the array's size.
_STEP = 1e-4


@dataclass(frozen=True, eq=False)
class Sensitivity(ReadOnlyArrays):
    """Derivatives of a random response's statistics with respect to parameters.

    Attributes
    ----------
    outputs : tuple of str
        Rows: the RMS outputs (as in ``RandomResponse.rms``), then ``dlc_j``
        and ``lift_off_probability_j``.
    parameters : tuple of str
        Columns: ``<part>.<field>``, the road's ``gd0``, ``nc``, ``nh`` and
        ``speed``.
    values : ndarray, (outputs,)
        Each output's value (SI units; DLC and probability dimensionless).
    parameter_values : ndarray, (parameters,)
        Each parameter's value, SI units (``speed`` in m/s).
    derivative : ndarray, (outputs, parameters)
        ``d value / d parameter``, SI units per SI unit; NaN where undefined
        (see ``reasons``).
    elasticity : ndarray, (outputs, parameters)
        ``d ln(value) / d ln(parameter)``; NaN where the value or the
        parameter is zero or the value infinite.
    scale : ndarray, (parameters,)
        The parameter scale :meth:`ranked` multiplies derivatives by: its
        magnitude, or 1 SI unit (1 m for a position) where it is zero.
    reasons : Mapping[(str, str), str]
        ``(output, parameter) -> why`` for every NaN derivative or elasticity.
    method : str
        The covariance method differentiated.
    """

    outputs: tuple
    parameters: tuple
    values: np.ndarray
    parameter_values: np.ndarray
    derivative: np.ndarray
    elasticity: np.ndarray
    scale: np.ndarray
    reasons: FrozenMapping
    method: str

    def ranked(self, output):
        """The parameters by the size of their effect on ``output``, largest first.

        Parameters
        ----------
        output : str
            One of :attr:`outputs`.

        Returns
        -------
        tuple of (str, float)
            ``(parameter, derivative * scale)`` pairs, in the output's unit;
            undefined (NaN) effects last.
        """
        if output not in self.outputs:
            raise ValueError(f"output {output!r} is not among the outputs: {', '.join(self.outputs)}")
        effect = self.derivative[self.outputs.index(output)] * self.scale
        order = sorted(range(len(self.parameters)), key=lambda k: (np.isnan(effect[k]), -abs(np.nan_to_num(effect[k]))))
        return tuple((self.parameters[k], float(effect[k])) for k in order)

    def scatter(self, std=None, relative_std=None):
        """First-order standard deviation of every output when parameters scatter independently.

        ``sigma_i = sqrt(sum_q (d value_i / d p_q)^2 sigma_q^2)``, the
        linearised propagation of independent parameter scatter
        (docs/model.md section 18): valid while the scatter is small
        enough for each output to be linear in it (checked against a Monte
        Carlo at 1 % in tests/test_sensitivity_scatter.py).

        Parameters
        ----------
        std : Mapping[str, float], optional
            Standard deviation of each scattering parameter, in its SI unit
            (``speed`` in m/s); the others do not scatter.
        relative_std : float or Mapping[str, float], optional
            Standard deviation as a fraction of each parameter's value (0.1
            for a 10 % tolerance): one number for every parameter, or a
            mapping per parameter. A parameter whose value is zero has no
            relative scatter (give it in ``std``). Exactly one of ``std`` and
            ``relative_std``.

        Returns
        -------
        Mapping[str, float]
            Output name -> first-order standard deviation, in the output's
            unit (N, m, m/s^2, ...; DLC and probability dimensionless); NaN
            where a scattering parameter's derivative is undefined (see
            :attr:`reasons`).

        Raises
        ------
        ValueError
            For neither or both arguments, an unknown parameter name, or a
            negative or non-finite standard deviation.
        """
        if (std is None) == (relative_std is None):
            raise ValueError("give exactly one of std (SI units) and relative_std (fractions of the values)")
        given = relative_std if std is None else std
        if std is None and not isinstance(given, Mapping):
            given = dict.fromkeys(self.parameters, given)
        if not isinstance(given, Mapping):
            raise ValueError(f"std must be a mapping of parameter names to standard deviations, got {given!r}")
        sigma = np.zeros(len(self.parameters))
        for name, value in given.items():
            if name not in self.parameters:
                raise ValueError(
                    f"unknown parameter {name!r} in the scatter; valid names: {', '.join(self.parameters)}"
                )
            value = float(value)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"the standard deviation of {name!r} must be finite and >= 0, got {value!r}")
            q = self.parameters.index(name)
            sigma[q] = value if std is not None else value * abs(self.parameter_values[q])
        moving = sigma > 0.0
        # Only the scattering parameters count: an undefined derivative elsewhere does not matter.
        terms = (self.derivative[:, moving] * sigma[moving]) ** 2
        return FrozenMapping(dict(zip(self.outputs, (float(x) for x in np.sqrt(terms.sum(axis=1))))))

    def to_dict(self):
        """Every number as JSON-ready data (``None`` for undefined values, their reasons beside them).

        Returns
        -------
        dict
        """
        return {
            "method": self.method,
            "outputs": list(self.outputs),
            "parameters": list(self.parameters),
            "values": json_value(self.values),
            "parameter_values": json_value(self.parameter_values),
            "derivative": json_value(self.derivative),
            "elasticity": json_value(self.elasticity),
            "scale": json_value(self.scale),
            "reasons": {f"{o} / {p}": why for (o, p), why in self.reasons.items()},
        }


def default_parameters(vehicle, road):
    """The parameters :func:`sensitivity` differentiates by default.

    Parameters
    ----------
    vehicle : Vehicle
    road : RoadModel

    Returns
    -------
    tuple of str
        Every ``<part>.<field>`` of the vehicle (part names only: a preset's
        short names alias the same fields) but contact length, the road's ``gd0``, ``nc``, ``nh`` where it has
        them, and ``speed``.
    """
    # A bounce-only body's points must sit at its CG (x = 0): no x to move.
    fixed = {body.name for body in vehicle.bodies if not pitches(body)}
    names = []
    for part, (_, _, item, fields) in part_fields(vehicle).items():
        still = getattr(item, "body", None) in fixed
        names += [
            f"{part}.{field}"
            for field in fields
            if field not in _NOT_YET and not (still and field in _POSITION_FIELDS and field != "height")
        ]
    return tuple(names) + _road_parameters(road) + ("speed",)


def _road_parameters(road):
    if not dataclasses.is_dataclass(road):
        return ()
    fields = {f.name for f in dataclasses.fields(road)}
    return tuple(name for name in ROAD_PARAMETERS if name in fields)


def sensitivity(
    vehicle,
    road,
    speed,
    outputs=None,
    parameters=None,
    method="exact",
    friction_velocity=None,
    *,
    axle_positions=None,
    static_tyre_loads=None,
    road_inputs=None,
):
    """Exact derivatives of every RMS, DLC and lift-off probability with respect to parameters.

    Parameters
    ----------
    vehicle : Vehicle or control.StateSpace
        A pitch-plane vehicle without contact lengths (those are not
        differentiated yet: NotImplementedError). Suspension friction is
        differentiated through the friction fixed point by the implicit
        function theorem (docs/model.md section 18). Or a linear system
        with road inputs, as :func:`~vehicle_ss.random_response` takes it,
        with ``parameters`` its arrays' derivatives.
    road : RoadModel
        One track.
    speed : float
        Vehicle speed, m/s.
    outputs : sequence of str, optional
        Rows: names of ``RandomResponse.rms``, ``dlc_j`` or
        ``lift_off_probability_j``; default all of them. With a driver seat
        the ISO 2631-1 weighted accelerations ``driver_acc_wk`` and
        ``driver_fore_aft_acc_wd`` are among them.
    parameters : sequence of str or Mapping, optional
        Columns: ``<part>.<field>`` names, the road's ``gd0``, ``nc``,
        ``nh`` and ``speed``; default :func:`default_parameters`. For a
        system (required): a mapping ``name -> (dA, dB, dC, dD)``, the
        derivatives of the system's four arrays (its own shapes and input
        order) with respect to that parameter, in the arrays' units per
        unit of the parameter; the road's parameters and ``speed`` are
        columns too. A system's parameter has no value, so no elasticity
        (NaN with its reason); :meth:`Sensitivity.ranked` takes its
        derivative per unit.
    method : {"exact", "pade", "frequency"}
        The covariance method differentiated (docs/model.md section 7).
        ``"frequency"`` evaluates the exact method's integral by quadrature
        (to about 1e-13): its values are the quadrature's, its derivatives
        the integral's, by the exact method's formulas.
    friction_velocity : float, optional
        ``eps`` of the smoothed friction law ``F tanh(v / eps)``, m/s, as in
        :func:`~vehicle_ss.random_response`; None (default) for ideal
        Coulomb friction.
    axle_positions : array_like, optional
        For a system only (required there): each axle's distance behind the
        leading one, m, as for :func:`~vehicle_ss.random_response`.
    static_tyre_loads : array_like, optional
        For a system only: static tyre load per axle, N; with them the
        system's ``tyre_force_j`` give the ``dlc_j`` and
        ``lift_off_probability_j`` rows (the loads do not move with its
        parameters).
    road_inputs : sequence of str or int, optional
        For a system only: its road inputs' order, as for
        :func:`~vehicle_ss.random_response`.

    Returns
    -------
    Sensitivity

    Raises
    ------
    ValueError
        For an unknown output, parameter or method.
    NotImplementedError
        For contact lengths, a three-dimensional vehicle or a two-track
        road.
    """
    if method not in SENSITIVITY_METHODS:
        raise ValueError(f"method must be one of {SENSITIVITY_METHODS}, got {method!r}")
    if isinstance(vehicle, Vehicle) and isinstance(parameters, Mapping):
        # A mapping's values are a system's array derivatives: on a Vehicle only its keys were read.
        raise TypeError(
            "parameters of a Vehicle is a sequence of names (<part>.<field>, gd0, nc, nh, speed); a mapping "
            "name -> (dA, dB, dC, dD) is for a control.StateSpace"
        )
    if parameters is not None and not isinstance(parameters, str) and len(parameters) == 0:
        raise ValueError("parameters is empty: name at least one parameter, or leave it None for every one")
    if not isinstance(vehicle, Vehicle):
        if friction_velocity is not None:
            raise ValueError("friction_velocity needs a Vehicle; a control.StateSpace has no suspension friction")
        return _system_sensitivity(
            vehicle, road, speed, outputs, parameters, method, axle_positions, static_tyre_loads, road_inputs
        )
    if any(value is not None for value in (axle_positions, static_tyre_loads, road_inputs)):
        raise ValueError("axle_positions, static_tyre_loads and road_inputs are for a control.StateSpace")
    if vehicle.three_dimensional:
        raise NotImplementedError("sensitivity of a three-dimensional vehicle is not supported yet")
    if isinstance(road, TwoTrackRoad):
        raise NotImplementedError("sensitivity on a two-track road is not supported yet")
    mech = vehicle.mechanics
    for field, what in _NOT_YET.items():
        if np.any(np.asarray(getattr(mech, field)) != 0.0):
            raise NotImplementedError(f"sensitivity of a vehicle with {what}")
    speed = check.speed(speed)
    if friction_velocity is not None:
        friction_velocity = check.positive("friction_velocity", friction_velocity, "m/s")
    ride = vehicle.driver_seat is not None
    response = quiet_response(vehicle, road, speed, method, ride_weighting=ride, friction_velocity=friction_velocity)
    names = tuple(response.rms)
    n = vehicle.n_axles
    rows = names + tuple(f"dlc_{j + 1}" for j in range(n)) + tuple(f"lift_off_probability_{j + 1}" for j in range(n))
    outputs = rows if outputs is None else tuple(outputs)
    for name in outputs:
        if name not in rows:
            raise ValueError(f"unknown output {name!r}; valid outputs: {', '.join(rows)}")
    road_names = _road_parameters(road)
    parameters = default_parameters(vehicle, road) if parameters is None else tuple(parameters)
    fields = part_fields(vehicle)
    vehicle_params = []
    for name in parameters:
        if name == "speed" or name in road_names:
            continue
        part, _, field = name.partition(".")
        if part not in fields or field not in fields[part][3]:
            valid = default_parameters(vehicle, road)
            raise ValueError(f"unknown parameter {name!r}; valid names: {', '.join(valid)}")
        if field in _NOT_YET:
            raise NotImplementedError(f"the derivative with respect to {name}: {_NOT_YET[field]}")
        vehicle_params.append(name)
    if len(set(parameters)) != len(parameters):
        raise ValueError("parameters must not repeat a name")

    values = {}
    for name in parameters:
        if name == "speed":
            values[name] = speed
        elif name in road_names:
            values[name] = float(getattr(road, name))
        else:
            part, _, field = name.partition(".")
            values[name] = float(getattr(fields[part][2], field))
    pade_order = DEFAULT_PADE_ORDER
    friction = np.asarray(mech.suspension_friction, dtype=float)
    through_friction = np.any(friction > 0.0) or any(p.endswith(".suspension_friction") for p in vehicle_params)
    if not through_friction:
        arrays = _array_derivatives(vehicle, road, speed, parameters, vehicle_params, values, ride, method, pade_order)
        variance, dvariance = _variance_derivatives(arrays, method)
        return _assemble(response, names, rows, outputs, parameters, values, arrays, variance, dvariance, method)
    locked = np.asarray(response.friction.locked)
    if np.any(locked):
        return _locked(response, names, rows, outputs, parameters, values, method, np.flatnonzero(locked))
    arrays, variance, dvariance = _friction_derivatives(
        vehicle,
        road,
        speed,
        parameters,
        vehicle_params,
        values,
        ride,
        method,
        pade_order,
        response,
        names,
        friction_velocity,
    )
    return _assemble(response, names, rows, outputs, parameters, values, arrays, variance, dvariance, method)


def _system_sensitivity(system, road, speed, outputs, parameters, method, axle_positions, loads, road_inputs):
    """:func:`sensitivity` of a ``control.StateSpace`` whose arrays' derivatives are given."""
    import control  # as systems.py: only where a system is given

    if isinstance(road, TwoTrackRoad):
        raise NotImplementedError("sensitivity on a two-track road is not supported yet")
    model = linear_model(system, axle_positions, loads, road_inputs)
    if not isinstance(parameters, Mapping) or not parameters:
        raise ValueError(
            "parameters must be a non-empty mapping name -> (dA, dB, dC, dD) for a control.StateSpace "
            "(the derivatives of its arrays with respect to each parameter)"
        )
    speed = check.speed(speed)
    road_names = _road_parameters(road)
    shapes = [np.shape(getattr(system, name)) for name in "ABCD"]
    directions = {}
    for name, arrays in parameters.items():
        if not isinstance(name, str) or name in road_names or name == "speed":
            raise ValueError(
                f"a system's parameter name must be a string other than the road's and speed, got {name!r}"
            )
        if not isinstance(arrays, (tuple, list)) or len(arrays) != 4:
            raise ValueError(f"parameters[{name!r}] must be the four arrays (dA, dB, dC, dD)")
        given = []
        for label, array, shape in zip("ABCD", arrays, shapes):
            array = np.asarray(array, dtype=float)
            if array.shape != shape:
                raise ValueError(
                    f"parameters[{name!r}]: d{label} must have the shape of {label}, {shape}, got {array.shape}"
                )
            if not np.all(np.isfinite(array)):
                raise ValueError(f"parameters[{name!r}]: d{label} must be finite")
            given.append(array)
        directions[name] = given
    response = quiet_response(
        system, road, speed, method, axle_positions=axle_positions, static_tyre_loads=loads, road_inputs=road_inputs
    )
    names = tuple(response.rms)
    n = model.n_axles if model.static_tyre_loads is not None else 0
    rows = names + tuple(f"dlc_{j + 1}" for j in range(n)) + tuple(f"lift_off_probability_{j + 1}" for j in range(n))
    outputs = rows if outputs is None else tuple(outputs)
    for name in outputs:
        if name not in rows:
            raise ValueError(f"unknown output {name!r}; valid outputs: {', '.join(rows)}")
    moving = tuple(directions)
    columns = moving + road_names + ("speed",)
    values = {name: np.nan for name in moving}
    values.update({name: float(getattr(road, name)) for name in road_names})
    values["speed"] = speed
    labels = {
        "inputs": list(system.input_labels),
        "outputs": list(system.output_labels),
        "states": list(system.state_labels),
    }
    base = model.arrays
    array_fields = ("A", "B_u", "B_du", "C", "D_u", "D_du")
    # The system's arrays along each direction, in the engine's split (u, du) of the inputs.
    split = [
        linear_model(control.ss(*arrays, **labels), axle_positions, loads, road_inputs).arrays
        for arrays in directions.values()
    ]
    steps = []
    stacked = {field: [] for field in array_fields}
    for name, d in zip(moving, split):
        # The augmented arrays are at most quadratic along a direction (the tyre force
        # rates multiply C by A), so the central differences are exact but for rounding:
        # a step moving the arrays by 1e-3 of their size keeps that ~1e-13.
        size = max(np.max(np.abs(getattr(base, f))) for f in array_fields)
        moved = max(np.max(np.abs(getattr(d, f)), initial=0.0) for f in array_fields)
        if moved == 0.0:
            raise ValueError(f"parameters[{name!r}]: every array derivative is zero")
        step = 1e-3 * size / moved
        steps.append(step)
        for offset in _OFFSETS:
            for f in array_fields:
                stacked[f].append(getattr(base, f) + step * offset * getattr(d, f))
    for f in array_fields:
        stacked[f].append(getattr(base, f))
    vm = dataclasses.replace(base, **{f: np.stack(v) for f, v in stacked.items()})
    count = 4 * len(moving) + 1
    positions = np.broadcast_to(model.axle_positions, (count, model.n_axles))
    static = np.broadcast_to(model.static_tyre_loads if n else np.zeros(0), (count, n))
    arrays = _derived(vm, static, positions, road, speed, columns, moving, steps, values, method, DEFAULT_PADE_ORDER)
    variance, dvariance = _variance_derivatives(arrays, method)
    return _assemble(response, names, rows, outputs, columns, values, arrays, variance, dvariance, method)


def _friction_derivatives(
    vehicle, road, speed, parameters, vehicle_params, values, ride, method, pade_order, response, names, eps
):
    """Arrays and variance derivatives through the friction fixed point (implicit function theorem).

    The response is that of the linear model with the equivalent damping
    ``c_eq = c + k(F, sigma(c_eq, p))`` in place of the friction
    (docs/model.md section 9). That model is differentiated as any other,
    at fixed ``c_eq`` and with respect to each ``c_eq_j`` too; then
    ``(I - K_sigma S_c) dc_eq = dc + K_F dF + K_sigma S_p`` gives the fixed
    point's derivative, ``S = d sigma`` of the deflection-rate RMS values,
    ``K_sigma = dk/dsigma`` and ``K_F = dk/dF`` of the friction law.
    """
    n = vehicle.n_axles
    friction = np.asarray(vehicle.mechanics.suspension_friction, dtype=float)
    c_eq = np.asarray(response.friction.equivalent_damping, dtype=float).reshape(-1)[:n]
    damping_names = [f"axle_{j + 1}.suspension_damping" for j in range(n)]
    friction_names = [f"axle_{j + 1}.suspension_friction" for j in range(n)]
    if np.any(friction > 0.0):
        with plausibility.quiet():  # the equivalent damping is a damping the model already judged
            linear = vehicle.with_parameters(
                {**dict(zip(damping_names, c_eq.tolist())), **dict.fromkeys(friction_names, 0.0)}
            )
    else:
        # Friction-free, differentiated in a friction: the vehicle is its own linear model.
        linear, c_eq = vehicle, np.asarray(vehicle.mechanics.suspension_damping, dtype=float)
    # The linear model's columns: every parameter but the frictions, and each c_eq_j.
    lin_parameters = [p for p in parameters if p not in friction_names]
    lin_parameters += [p for p in damping_names if p not in lin_parameters]
    lin_vehicle = [p for p in lin_parameters if p != "speed" and p not in ROAD_PARAMETERS]
    lin_values = {p: values[p] for p in lin_parameters if p in values}
    lin_values.update(zip(damping_names, c_eq.tolist()))
    arrays = _array_derivatives(linear, road, speed, lin_parameters, lin_vehicle, lin_values, ride, method, pade_order)
    variance, dlin = _variance_derivatives(arrays, method)
    rate = [names.index(f"susp_defl_rate_{j + 1}") for j in range(n)]
    sigma = np.sqrt(variance[rate])
    gain, gain_sigma = _friction_law_slopes(friction, sigma, eps)
    columns = [lin_parameters.index(p) for p in damping_names]
    S_c = dlin[columns][:, rate].T / (2.0 * sigma[:, None])  # d sigma_j / d c_eq_i
    system = np.identity(n) - gain_sigma[:, None] * S_c
    # T maps the linear model's columns to the vehicle's: d/dp = sum_q T[p, q] d/dq_lin.
    T = np.zeros((len(parameters), len(lin_parameters)))
    for i, p in enumerate(parameters):
        rhs = np.zeros(n)
        if p in friction_names:
            rhs[friction_names.index(p)] = gain[friction_names.index(p)]
        elif p in damping_names:
            rhs[damping_names.index(p)] = 1.0
        else:
            q = lin_parameters.index(p)
            T[i, q] = 1.0
            rhs = gain_sigma * dlin[q, rate] / (2.0 * sigma)
        T[i, columns] += np.linalg.solve(system, rhs)
    total = dict(arrays)
    for key in ("dDw", "dloads"):
        total[key] = np.tensordot(T, arrays[key], axes=1)
    return total, variance, T @ dlin


def _friction_law_slopes(friction, sigma, eps):
    """``dk/dF`` (s/m) and ``dk/dsigma`` (N s^2/m^2) of the equivalent friction damping ``k(F, sigma)``."""
    if eps is None:
        # k = sqrt(2/pi) F / sigma (docs/model.md section 9).
        return COULOMB_GAIN / sigma, -COULOMB_GAIN * friction / sigma**2
    # k = (F / eps) E(sigma / eps), E(r) = E[sech^2(z / r)]: E' by Richardson-extrapolated
    # central differences at a relative step of 1e-3 (E is smooth and its quadrature exact
    # to ~1e-15, so the error is ~1e-12 relative).
    r = sigma / eps
    h = 1e-3 * r
    wide = (_expected_sech_squared(r + h) - _expected_sech_squared(r - h)) / (2.0 * h)
    narrow = (_expected_sech_squared(r + h / 2) - _expected_sech_squared(r - h / 2)) / h
    slope = (4.0 * narrow - wide) / 3.0
    return _expected_sech_squared(r) / eps, friction / eps**2 * slope


def _locked(response, names, rows, outputs, parameters, values, method, axles):
    """A locked suspension: the values, and every derivative NaN with its reason."""
    value = np.concatenate(
        [
            [response.rms[name] for name in names],
            np.asarray(response.dlc, dtype=float),
            np.asarray(response.lift_off_probability, dtype=float),
        ]
    )
    where = ", ".join(f"axle_{j + 1}" for j in axles)
    why = f"friction locks the suspension of {where}: the response is the rigid limit, not differentiable in it"
    pick = [rows.index(o) for o in outputs]
    nan = np.full((len(outputs), len(parameters)), np.nan)
    return Sensitivity(
        outputs=tuple(outputs),
        parameters=tuple(parameters),
        values=read_only(value[pick]),
        parameter_values=read_only(np.array([values[p] for p in parameters])),
        derivative=read_only(nan),
        elasticity=read_only(nan.copy()),
        scale=read_only(np.array([_scale(p, values[p]) for p in parameters])),
        reasons=FrozenMapping({(o, p): why for o in outputs for p in parameters}),
        method=method,
    )


def _step(name, value):
    field = name.partition(".")[2]
    floor = 1.0 if field in _POSITION_FIELDS else 0.0
    size = max(abs(value), floor)
    return _STEP * (size if size > 0.0 else 1.0)


def _scale(name, value):
    # 1 SI unit for a parameter at zero (1 m for a position, 1 N s/m for a damping)
    # or without a value (a system's direction: per unit of its parameter).
    return abs(value) if value != 0.0 and np.isfinite(value) else 1.0


_OFFSETS = np.array([1.0, -1.0, 0.5, -0.5])


def _richardson(f, h):
    """``df/dp`` from values at ``p + h * _OFFSETS`` (leading axis), to fourth order."""
    wide = (f[0] - f[1]) / (2.0 * h)
    narrow = (f[2] - f[3]) / h
    return (4.0 * narrow - wide) / 3.0


def _augmented_of(vm, filters, positions, speed):
    aug = _augmented.augment(vm, filters, np.asarray(positions, dtype=float) / speed)
    aug, _ = _engine.with_tyre_force_rates(aug, vm.output_names, np.shape(positions)[-1])
    return aug


def _plain_batch(aug, count, method, pade_order):
    """``(A, B, C, Dw, tau)`` of ``count`` designs, each stacked on a leading axis."""
    if method == "pade":
        designs = [_plain(_augmented._take(aug, (k,)), method, pade_order) for k in range(count)]
        return tuple(np.stack([d[i] for d in designs]) for i in range(5))
    # The full arrays of every design at once (as _augmented.full_arrays for one).

    def batch(array, core_ndim):
        array = np.asarray(array, dtype=float)
        array = array.reshape((1,) * max(0, core_ndim + 1 - array.ndim) + array.shape)
        return np.broadcast_to(array, (count,) + array.shape[array.ndim - core_ndim :])

    Av, F, bv, Af, bf = batch(aug.Av, 2), batch(aug.F, 3), batch(aug.bv, 2), batch(aug.Af, 2), batch(aug.bf, 1)
    Cv, Cf, Dw, tau = batch(aug.Cv, 2), batch(aug.Cf, 3), batch(aug.Dw, 2), batch(aug.tau, 1)
    nx, n, m = Av.shape[-1], F.shape[1], Af.shape[-1]
    N = nx + n * m
    A = np.zeros((count, N, N))
    B = np.zeros((count, N, n))
    A[:, :nx, :nx] = Av
    for j in range(n):
        block = slice(nx + j * m, nx + (j + 1) * m)
        A[:, :nx, block] = F[:, j]
        A[:, block, block] = Af
        B[:, :nx, j] = bv[:, j]
        B[:, block, j] = bf
    C = np.concatenate([Cv, Cf.reshape(count, Cf.shape[1], n * m)], axis=-1)
    return A, B, C, np.array(Dw), np.array(tau)


def _plain(aug, method, pade_order):
    """``(A, B, C, Dw, tau)`` of one design: the full augmented arrays, or the Pade system's."""
    if method == "pade":
        A, b, C, d = _augmented.pade_arrays(aug, pade_order)
        return A, b[:, None], C, d[:, None], np.zeros(1)
    A, B, C = _augmented.full_arrays(aug)
    return A, B, C, aug.Dw, np.asarray(aug.tau, dtype=float)


def _array_derivatives(vehicle, road, speed, parameters, vehicle_params, values, ride, method, pade_order):
    """The base arrays and their derivatives with respect to each parameter (in ``parameters`` order)."""
    count = len(vehicle_params)
    # One batch: 4 perturbed designs per vehicle parameter, then the base design.
    batch = {}
    for i, name in enumerate(vehicle_params):
        column = np.full(4 * count + 1, values[name])
        column[4 * i : 4 * i + 4] += _step(name, values[name]) * _OFFSETS
        batch[name] = column
    parts = design_parts(vehicle, batch) if batch else design_parts(vehicle, {})
    mech = mechanics(**parts)
    if mech.mass.ndim == 2:
        mech = mech.map(lambda v: v[None])
    loads = static_tyre_loads(mech)
    vm = state_space_arrays(mech, [b.name for b in parts["bodies"]])
    vm = with_ride_weighting(vm) if ride else vm
    positions = np.asarray(mech.axle_positions, dtype=float)
    steps = [_step(name, values[name]) for name in vehicle_params]
    return _derived(vm, loads, positions, road, speed, parameters, vehicle_params, steps, values, method, pade_order)


def _derived(vm, loads, positions, road, speed, parameters, moving, steps, values, method, pade_order):
    """The arrays' derivatives from a batch of ``4 len(moving) + 1`` designs' state-space arrays (the base last).

    ``moving[i]`` is moved by ``steps[i] * _OFFSETS`` in designs ``4 i .. 4 i + 3``;
    the road's parameters and the speed among ``parameters`` move the filter and delays.
    """
    with plausibility.quiet():  # perturbed values are checked values moved by 1e-4
        base_filter = road.filter_arrays(speed)
    P = len(parameters)
    count = len(moving)
    designs = 4 * count + 1
    aug = _augmented_of(vm, base_filter, positions, speed)
    stacked = _plain_batch(aug, designs, method, pade_order)
    A, B, C, Dw, tau = (x[-1] for x in stacked)
    shapes = [x.shape for x in (A, B, C, Dw, tau)]
    dA, dB, dC, dDw, dtau = (np.zeros((P,) + s) for s in shapes)
    dloads = np.zeros((P, loads.shape[-1]))
    if count:
        # Every vehicle parameter's four perturbed designs at once: (count, 4, ...).
        q = [parameters.index(name) for name in moving]
        h = np.asarray(steps, dtype=float)
        for target, x in zip((dA, dB, dC, dDw, dtau, dloads), stacked + (loads,)):
            four = np.moveaxis(x[:-1].reshape((count, 4) + x.shape[1:]), 1, 0)
            target[q] = _richardson(four, h.reshape((-1,) + (1,) * (x.ndim - 1)))
    # The road's parameters and the speed: the same vehicle, other filters and delays.
    vm_base = _single(vm, designs - 1)
    moved = [name for name in parameters if name in ROAD_PARAMETERS or name == "speed"]
    if moved:
        # Every road parameter's and the speed's four perturbed filters as one batch.
        filters, delays = [], []
        for name in moved:
            h = _step(name, values[name])
            for offset in _OFFSETS:
                value = values[name] + h * offset
                with plausibility.quiet():
                    if name == "speed":
                        filters.append(road.filter_arrays(value))
                        delays.append(positions[-1] / value)
                    else:
                        filters.append(dataclasses.replace(road, **{name: value}).filter_arrays(speed))
                        delays.append(positions[-1] / speed)
        stack = types.SimpleNamespace(
            **{k: np.stack([np.asarray(getattr(f, k), dtype=float) for f in filters]) for k in _FILTER_ARRAYS}
        )
        vm_many = _broadcast_design(vm_base, len(filters))
        aug_many = _augmented.augment(vm_many, stack, np.stack(delays))
        aug_many, _ = _engine.with_tyre_force_rates(aug_many, vm.output_names, positions.shape[-1])
        many = _plain_batch(aug_many, len(filters), method, pade_order)
        q = [parameters.index(name) for name in moved]
        h = np.array([_step(name, values[name]) for name in moved])
        for target, x in zip((dA, dB, dC, dDw, dtau), many):
            four = np.moveaxis(x.reshape((len(moved), 4) + x.shape[1:]), 1, 0)
            target[q] = _richardson(four, h.reshape((-1,) + (1,) * (x.ndim - 1)))
    return {
        "A": A,
        "B": B,
        "C": C,
        "Dw": Dw,
        "tau": tau,
        "dA": dA,
        "dB": dB,
        "dC": dC,
        "dDw": dDw,
        "dtau": dtau,
        "loads": loads[-1],
        "dloads": dloads,
    }


_FILTER_ARRAYS = ("A", "b", "c_u", "d_u", "c_du", "d_du")


def _broadcast_design(vm, count):
    """One design's state-space arrays with a leading batch axis of ``count`` (views)."""
    arrays = {f.name: getattr(vm, f.name) for f in dataclasses.fields(vm)}
    return type(vm)(
        **{k: (np.broadcast_to(v, (count,) + v.shape) if isinstance(v, np.ndarray) else v) for k, v in arrays.items()}
    )


def _single(vm, index):
    """Design ``index`` of batched state-space arrays."""
    arrays = {f.name: getattr(vm, f.name) for f in dataclasses.fields(vm)}
    return type(vm)(**{k: (v[index] if isinstance(v, np.ndarray) else v) for k, v in arrays.items()})


def _variance_derivatives(arrays, method):
    """Variances of every output row and their derivatives (P, rows); infinite rows are left to the caller."""
    a = arrays
    finite = ~np.any(a["Dw"] != 0.0, axis=-1)
    C = np.where(finite[:, None], a["C"], 0.0)
    dC = np.where(finite[None, :, None], a["dC"], 0.0)
    return covariance_derivatives(a["A"], a["B"], C, a["tau"], a["dA"], a["dB"], dC, a["dtau"])


def _assemble(response, names, rows, outputs, parameters, values, arrays, variance, dvariance, method):
    """The :class:`Sensitivity` of the chosen rows from the variance derivatives."""
    P = len(parameters)
    n = arrays["loads"].shape[-1]
    rms = np.array([response.rms[name] for name in names])
    reasons = {}
    value = np.empty(len(rows))
    derivative = np.empty((len(rows), P))
    value[: len(names)] = rms
    with np.errstate(divide="ignore", invalid="ignore"):
        drms = dvariance.T / (2.0 * rms[:, None])
    # The Pade and exact rows agree on names; the engine's rows are the arrays' rows.
    infinite = np.any(arrays["Dw"] != 0.0, axis=-1)
    becomes_infinite = np.any(arrays["dDw"] != 0.0, axis=-1).T  # (rows, P)
    for i, name in enumerate(names):
        if infinite[i]:
            drms[i] = np.nan
            for p in parameters:
                reasons[(name, p)] = "the output's variance is infinite on this road"
        elif rms[i] == 0.0:
            drms[i] = np.nan
            for p in parameters:
                reasons[(name, p)] = "the RMS is zero here, where it is not differentiable"
        else:
            for q in np.flatnonzero(becomes_infinite[i]):
                drms[i, q] = np.nan
                reasons[(name, parameters[q])] = (
                    "the output becomes infinite as the parameter moves (a noise feedthrough)"
                )
    derivative[: len(names)] = drms
    force_rows = [names.index(f"tyre_force_{j + 1}") for j in range(n)]
    loads, dloads = arrays["loads"], arrays["dloads"]
    dlc = rms[force_rows] / loads
    with np.errstate(invalid="ignore"):  # an infinite force: its rows are NaN already
        ddlc = drms[force_rows] / loads[:, None] - (rms[force_rows] / loads**2)[:, None] * dloads.T
    # P = Phi(-1/DLC): dP/dDLC = phi(1/DLC) / DLC^2 (0 at DLC = 0, NaN where infinite).
    density = np.array(
        [
            math.exp(-0.5 / d**2) / math.sqrt(2.0 * math.pi) if 0 < d < np.inf else (0.0 if d == 0 else np.nan)
            for d in dlc
        ]
    )
    dprob = (density / np.where((dlc > 0) & np.isfinite(dlc), dlc, 1.0) ** 2)[:, None] * ddlc
    value[len(names) : len(names) + n] = dlc
    value[len(names) + n :] = np.asarray(response.lift_off_probability if n else [], dtype=float)
    derivative[len(names) : len(names) + n] = ddlc
    derivative[len(names) + n :] = dprob
    for j in range(n):
        for p in parameters:
            why = reasons.get((names[force_rows[j]], p))
            if why is not None:
                reasons[(f"dlc_{j + 1}", p)] = why
                reasons[(f"lift_off_probability_{j + 1}", p)] = why
    pvalues = np.array([values[p] for p in parameters])
    with np.errstate(divide="ignore", invalid="ignore"):
        elasticity = derivative * pvalues[None, :] / value[:, None]
    # The reasons in the same precedence as the derivative's: NaN derivative, zero parameter, bad value.
    defined = ~np.isnan(derivative)
    zero_parameter = defined & (pvalues == 0.0)[None, :]
    bad_value = defined & ~zero_parameter & (~np.isfinite(value) | (value == 0.0))[:, None]
    elasticity[~defined | zero_parameter | bad_value] = np.nan
    for i, q in zip(*np.nonzero(zero_parameter)):
        reasons[(rows[i], parameters[q])] = "the parameter is zero: no elasticity (the derivative is defined)"
    for i, q in zip(*np.nonzero(defined & np.isnan(pvalues)[None, :])):
        reasons[(rows[i], parameters[q])] = "a system's parameter has no value given: no elasticity"
    for i, q in zip(*np.nonzero(bad_value)):
        reasons[(rows[i], parameters[q])] = "the value is zero or infinite: no elasticity"
    pick = [rows.index(o) for o in outputs]
    picked = {(o, p): why for (o, p), why in reasons.items() if o in outputs}
    scale = np.array([_scale(p, values[p]) for p in parameters])
    return Sensitivity(
        outputs=tuple(outputs),
        parameters=tuple(parameters),
        values=read_only(value[pick]),
        parameter_values=read_only(pvalues),
        derivative=read_only(derivative[pick]),
        elasticity=read_only(elasticity[pick]),
        scale=read_only(scale),
        reasons=FrozenMapping(picked),
        method=method,
    )
