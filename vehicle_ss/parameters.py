"""Design parameters evaluated for many designs at once, and the presets' short names.

Parameter names (see :func:`~vehicle_ss.parameter_names`): a preset's short
names (``c2``, ``kt1``, ``b2``), each of which stands for one or more part
fields (:data:`~vehicle_ss.PRESET_NAMES`), and ``<part>.<field>`` for any vehicle.
:func:`design_parts` turns a grid of values into one batched description
for :func:`~vehicle_ss.sweep`.
"""

from __future__ import annotations

import dataclasses

from . import mounts as _mounts
from .groups import raw_group
from .naming import part_fields, split_names
from .parts import RAW_PARTS, Axle, Body, DriverSeat, Hitch

__all__ = []  # the sweeps' internals; PRESET_NAMES lives with the presets


def design_parts(vehicle, values):
    """The vehicle's description with some parameters replaced by arrays.

    Parameters
    ----------
    vehicle : Vehicle
    values : Mapping[str, ndarray]
        Parameter name -> one value per design (1-D arrays of one length),
        already checked.

    Returns
    -------
    dict
        Keyword arguments of :func:`~vehicle_ss.assembly.mechanics`, the
        parts as unchecked named tuples whose numbers may be arrays.
    """
    short, fields = split_names(vehicle, values)
    if vehicle.parameters is not None:
        preset = {f.name: getattr(vehicle.parameters, f.name) for f in dataclasses.fields(vehicle.parameters)}
        preset.update({name: values[name] for name in short})
        parts = type(vehicle.parameters).describe(_Namespace(preset), RAW_PARTS)
        parts.setdefault("hitches", ())
        parts.setdefault("driver_seat", None)
        parts.setdefault("longitudinal_coupling", False)
        parts.setdefault("mounts", ())
        parts.setdefault("seat", None)
        parts.setdefault("groups", ())
    else:
        parts = dict(
            bodies=tuple(_raw(b) for b in vehicle.bodies),
            axles=tuple(_raw(a) for a in vehicle.axles),
            hitches=tuple(_raw(h) for h in vehicle.hitches),
            driver_seat=None if vehicle.driver_seat is None else _raw(vehicle.driver_seat),
            longitudinal_coupling=vehicle.longitudinal_coupling,
            # Section 19: the mounts, the suspended seat and the load-sharing groups.
            mounts=tuple(_mounts.raw(m) for m in vehicle.mounts),
            seat=None if vehicle.seat is None else _mounts.raw(vehicle.seat),
            groups=tuple(raw_group(g) for g in vehicle.groups),
        )
    for kind in ("bodies", "axles", "hitches", "mounts", "groups"):
        parts[kind] = list(parts[kind])
    where = part_fields(vehicle)
    for name, part, field in fields:
        kind, index, _, _ = where[part]
        if index is None:
            parts[kind] = parts[kind]._replace(**{field: values[name]})
        else:
            parts[kind][index] = parts[kind][index]._replace(**{field: values[name]})
    for kind in ("bodies", "axles", "hitches", "mounts", "groups"):
        parts[kind] = tuple(parts[kind])
    return parts


class _Namespace:
    def __init__(self, values):
        self.__dict__.update(values)


def _raw(part):
    kind = {Body: RAW_PARTS.Body, Axle: RAW_PARTS.Axle, Hitch: RAW_PARTS.Hitch, DriverSeat: RAW_PARTS.DriverSeat}[
        type(part)
    ]
    return kind(*(getattr(part, f.name) for f in dataclasses.fields(part)))
