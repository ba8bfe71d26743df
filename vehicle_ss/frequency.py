"""Road-to-output frequency responses with the wheelbase filter.

The road profile met by the leading axle reaches axle ``j`` delayed by
``tau_j = L_j / v``; a response per unit road displacement therefore
combines every axle's input with its exact delay ``exp(-i w tau_j)`` (the
wheelbase filter), which makes bounce blind where the axles are in
anti-phase and pitch blind where they are in phase.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validation as check
from .modal import modes
from .systems import linear_model

__all__ = ["FrequencyResponse", "frequency_response"]


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Complex road-to-output responses of one design.

    Attributes
    ----------
    frequency : ndarray
        Hz.
    names : tuple of str
    response : ndarray of complex, (n_outputs, n_frequencies)
        Output per unit road displacement at the leading axle (N/m for
        tyre forces, m/m for displacements, 1/s^2 for accelerations: the
        transmissibility when taken in magnitude).
    natural_frequencies : ndarray
        The design's natural frequencies, Hz (for marking plots).
    speed : float
        m/s (sets the wheelbase delays).
    label : str
    """

    frequency: np.ndarray
    names: tuple
    response: np.ndarray
    natural_frequencies: np.ndarray
    speed: float
    label: str

    def __getitem__(self, name):
        if name not in self.names:
            raise KeyError(f"no response of output {name!r}; this one has {list(self.names)}")
        return self.response[self.names.index(name)]

    def magnitude(self, name):
        """``|H|`` of output ``name``."""
        return np.abs(self[name])

    def phase(self, name):
        """Unwrapped phase of output ``name``, degrees."""
        return np.degrees(np.unwrap(np.angle(self[name])))


def frequency_response(vehicle, f, speed, outputs=None, label=None, *, axle_positions=None, road_inputs=None):
    """Frequency responses per unit road displacement, wheelbase filter included.

    Parameters
    ----------
    vehicle : Vehicle or control.StateSpace
        A vehicle or a linear system with road inputs (see
        :func:`~vehicle_ss.linear_model`).
    f : array_like
        Frequencies, Hz (non-negative).
    speed : float
        m/s; sets the delays between the axles.
    outputs : sequence of str, optional
        Output names (default all).
    label : str, optional
        Name of the design in plots (default the vehicle's name).
    axle_positions, road_inputs
        For a system (see :func:`~vehicle_ss.linear_model`).

    Returns
    -------
    FrequencyResponse
    """
    model = linear_model(vehicle, axle_positions, None, road_inputs)
    f = check.frequencies("f", f)
    speed = check.speed(speed)
    vm = model.arrays
    names = vm.output_names if outputs is None else tuple([outputs] if isinstance(outputs, str) else outputs)
    for name in names:
        if name not in vm.output_names:
            raise ValueError(f"unknown output {name!r}; known outputs: {list(vm.output_names)}")
    rows = [vm.output_names.index(name) for name in names]
    s = 2j * np.pi * f
    delay = np.exp(-s[:, None] * (model.axle_positions / speed)[None, :])  # (K, n)
    # Road displacement u_j and its rate s u_j at every axle, per unit u_1.
    drive = np.einsum("xj,kj->kx", vm.B_u, delay) + s[:, None] * np.einsum("xj,kj->kx", vm.B_du, delay)
    nx = vm.A.shape[0]
    x = np.linalg.solve(s[:, None, None] * np.eye(nx) - vm.A, drive[..., None])[..., 0]
    direct = np.einsum("ij,kj->ki", vm.D_u[rows], delay) + s[:, None] * np.einsum("ij,kj->ki", vm.D_du[rows], delay)
    response = (x @ vm.C[rows].T + direct).T
    return FrequencyResponse(
        frequency=f,
        names=names,
        response=response,
        natural_frequencies=modes(vehicle).natural_frequency,
        speed=speed,
        label=model.name if label is None else str(label),
    )
