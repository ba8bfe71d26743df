"""Ride comfort: ISO 2631-1 frequency weightings as state-space filters.

The weightings (ISO 2631-1:1997, Annex A) are products of second-order
sections: band limiting (high pass ``f1 = 0.4`` Hz, low pass ``f2 = 100`` Hz,
Butterworth), the acceleration-velocity transition
``Ht = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)`` and, for ``Wk``, the upward
step ``Hs = (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) (w5/w6)^2``.
Both are strictly proper (relative degree 3), so a weighted acceleration has
a finite variance even where the unweighted one contains white noise.

Appended to the vehicle's driver accelerations, they make the weighted RMS a
Lyapunov result like any other output (:func:`ride_comfort`,
``random_response(..., ride_weighting=True)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._augmented import cascade
from .statespace import VehicleMatrices

__all__ = [
    "WK_PARAMETERS",
    "WD_PARAMETERS",
    "iso2631_wk",
    "iso2631_wd",
    "weighting_magnitude",
    "append_weighting",
    "RideComfort",
    "ride_comfort",
    "vibration_total_value",
]

WK_PARAMETERS = dict(f1=0.4, f2=100.0, f3=12.5, f4=12.5, Q4=0.63, f5=2.37, Q5=0.91, f6=3.35, Q6=0.91)
"""ISO 2631-1 Wk (vertical, seated): frequencies in Hz."""

WD_PARAMETERS = dict(f1=0.4, f2=100.0, f3=2.0, f4=2.0, Q4=0.63)
"""ISO 2631-1 Wd (horizontal, seated): frequencies in Hz."""


def _sections(f1, f2, f3, f4, Q4, f5=None, Q5=None, f6=None, Q6=None):
    """(numerator, denominator) polynomials in s, highest power first, per section."""
    w1, w2, w3, w4 = (2 * math.pi * f for f in (f1, f2, f3, f4))
    sections = [
        ([1.0, 0.0, 0.0], [1.0, math.sqrt(2) * w1, w1**2]),  # high pass
        ([w2**2], [1.0, math.sqrt(2) * w2, w2**2]),  # low pass
        ([w4**2 / w3, w4**2], [1.0, w4 / Q4, w4**2]),  # a-v transition
    ]
    if f5 is not None:
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        # (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2) times (w6/w5)^2 (w5/w6)^2 = 1
        sections.append(([1.0, w5 / Q5, w5**2], [1.0, w6 / Q6, w6**2]))
    return sections


def _section_arrays(numerator, denominator):
    """Observable-canonical arrays of a proper second-order section, scaled.

    The states are scaled by the section's natural frequency so that every
    entry of ``A`` is of that size (the cascade spans 0.4 Hz to 100 Hz).
    """
    a1, a0 = denominator[1], denominator[2]
    num = np.zeros(3)
    num[3 - len(numerator):] = numerator
    d = num[0]
    b1, b0 = num[1] - d * a1, num[2] - d * a0  # strictly proper remainder
    w = math.sqrt(a0)
    A = np.array([[0.0, w], [-a0 / w, -a1]])
    # Realise (b1 s + b0)/(s^2 + a1 s + a0) with x1' = w x2, x2' = -(a0/w) x1 - a1 x2 + u.
    B = np.array([0.0, 1.0])
    C = np.array([b0 / w, b1])
    return A, B, C, d


def weighting_arrays(parameters):
    """State-space arrays ``(A, B, C, D)`` of a weighting (cascade of sections)."""
    return cascade([_section_arrays(n, d) for n, d in _sections(**parameters)])


def _weighting_system(parameters, name):
    import control

    A, B, C, D = weighting_arrays(parameters)
    return control.ss(A, B[:, None], C[None, :], [[D]], inputs=["acc"], outputs=["acc_weighted"], name=name)


def iso2631_wk():
    """ISO 2631-1 weighting Wk (vertical whole-body vibration, seated).

    Returns
    -------
    control.StateSpace
        Input ``acc`` (m/s^2), output ``acc_weighted`` (m/s^2), 8 states.
    """
    return _weighting_system(WK_PARAMETERS, "iso2631_wk")


def iso2631_wd():
    """ISO 2631-1 weighting Wd (horizontal whole-body vibration, seated).

    Returns
    -------
    control.StateSpace
        Input ``acc`` (m/s^2), output ``acc_weighted`` (m/s^2), 6 states.
    """
    return _weighting_system(WD_PARAMETERS, "iso2631_wd")


def weighting_magnitude(f, kind="Wk"):
    """Magnitude of an ISO 2631-1 weighting at frequencies ``f`` (Hz), from its formula."""
    parameters = {"Wk": WK_PARAMETERS, "Wd": WD_PARAMETERS}[kind]
    s = 2j * np.pi * np.asarray(f, dtype=float)
    total = np.ones_like(s)
    for numerator, denominator in _sections(**parameters):
        total = total * np.polyval(numerator, s) / np.polyval(denominator, s)
    return np.abs(total)


def append_weighting(vm, output, weighting, name):
    """Add the output ``name``: output ``output`` passed through ``weighting``.

    Parameters
    ----------
    vm : VehicleMatrices
        Batched or not.
    output : str
        Existing output to weight.
    weighting : (A, B, C, D)
        Arrays from :func:`weighting_arrays` (single-input, single-output).
    name : str

    Returns
    -------
    VehicleMatrices
        With the weighting's states appended to the vehicle's.
    """
    Aw, Bw, Cw, Dw = weighting
    i = vm.output_names.index(output)
    batch = vm.A.shape[:-2]
    nx, nw = vm.A.shape[-1], Aw.shape[0]
    c, du, ddu = vm.C[..., i, :], vm.D_u[..., i, :], vm.D_du[..., i, :]
    A = np.zeros(batch + (nx + nw, nx + nw))
    A[..., :nx, :nx] = vm.A
    A[..., nx:, :nx] = Bw[:, None] * c[..., None, :]
    A[..., nx:, nx:] = Aw
    B_u = np.concatenate([vm.B_u, Bw[:, None] * du[..., None, :]], axis=-2)
    B_du = np.concatenate([vm.B_du, Bw[:, None] * ddu[..., None, :]], axis=-2)
    C = np.concatenate([vm.C, np.zeros(batch + (vm.C.shape[-2], nw))], axis=-1)
    new_row = np.concatenate([Dw * c, np.broadcast_to(Cw, batch + (nw,))], axis=-1)
    return VehicleMatrices(
        A=A,
        B_u=B_u,
        B_du=B_du,
        C=np.concatenate([C, new_row[..., None, :]], axis=-2),
        D_u=np.concatenate([vm.D_u, (Dw * du)[..., None, :]], axis=-2),
        D_du=np.concatenate([vm.D_du, (Dw * ddu)[..., None, :]], axis=-2),
        state_names=vm.state_names + tuple(f"{name}_filter_{k + 1}" for k in range(nw)),
        output_names=vm.output_names + (name,),
    )


def with_ride_weighting(vm):
    """``vm`` with ``driver_acc_wk`` (Wk on ``driver_acc``) and ``driver_fore_aft_acc_wd`` (Wd)."""
    if "driver_acc" not in vm.output_names:
        raise ValueError("ride weighting needs a driver seat: this vehicle has no driver_acc output")
    vm = append_weighting(vm, "driver_acc", weighting_arrays(WK_PARAMETERS), "driver_acc_wk")
    return append_weighting(vm, "driver_fore_aft_acc", weighting_arrays(WD_PARAMETERS), "driver_fore_aft_acc_wd")


def vibration_total_value(weighted_vertical, weighted_fore_aft, k_vertical=1.0, k_fore_aft=1.0):
    """ISO 2631-1 vibration total value ``sqrt((kx awx)^2 + (kz awz)^2)``, m/s^2.

    The lateral axis is absent from the pitch-plane model. Defaults are the
    comfort factors at the seat surface (ISO 2631-1 clause 8); for health
    (clause 7) use ``k_fore_aft=1.4``.
    """
    return np.hypot(k_fore_aft * np.asarray(weighted_fore_aft), k_vertical * np.asarray(weighted_vertical))


@dataclass(frozen=True)
class RideComfort:
    """Frequency-weighted driver accelerations (ISO 2631-1), m/s^2.

    Attributes
    ----------
    weighted_vertical : float
        RMS of Wk-weighted ``driver_acc``.
    weighted_fore_aft : float
        RMS of Wd-weighted ``driver_fore_aft_acc``.
    vibration_total_value : float
        ``sqrt(awx^2 + awz^2)`` (comfort factors k = 1).
    unweighted_vertical, unweighted_fore_aft : float
        RMS without weighting (``inf`` if infinite on the road).
    """

    weighted_vertical: float
    weighted_fore_aft: float
    vibration_total_value: float
    unweighted_vertical: float
    unweighted_fore_aft: float


def ride_comfort(vehicle, road, speed):
    """ISO 2631-1 weighted RMS driver accelerations on a random road.

    Parameters
    ----------
    vehicle : Vehicle
        With a driver seat.
    road : road model
    speed : float
        m/s.

    Returns
    -------
    RideComfort
    """
    import warnings

    from .covariance import InfiniteVarianceWarning, random_response

    with warnings.catch_warnings():
        # An infinite unweighted acceleration (first-order road) is reported
        # in the result; the weighted ones are always finite.
        warnings.simplefilter("ignore", InfiniteVarianceWarning)
        r = random_response(vehicle, road, speed, ride_weighting=True)
    awz, awx = r.rms["driver_acc_wk"], r.rms["driver_fore_aft_acc_wd"]
    return RideComfort(
        weighted_vertical=awz,
        weighted_fore_aft=awx,
        vibration_total_value=float(vibration_total_value(awz, awx)),
        unweighted_vertical=r.rms["driver_acc"],
        unweighted_fore_aft=r.rms["driver_fore_aft_acc"],
    )
