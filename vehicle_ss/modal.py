"""Modal analysis: natural frequencies, damping ratios and mode shapes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .systems import state_matrix

__all__ = ["Modes", "modes"]


@dataclass(frozen=True, eq=False)
class Modes:
    """Modes of a vehicle's state matrix and of its undamped ``(M, K)`` problem.

    Attributes
    ----------
    eigenvalues : ndarray of complex
        One eigenvalue of the state matrix per mode, 1/s: the one with
        positive imaginary part of each complex pair, and every real one
        (overdamped modes), in ascending natural frequency.
    natural_frequency : ndarray
        ``|lambda| / (2 pi)``, Hz (the ``control.damp`` convention).
    damped_frequency : ndarray
        ``Im(lambda) / (2 pi)``, Hz (0 for an overdamped mode).
    damping_ratio : ndarray
        ``-Re(lambda) / |lambda|``.
    shapes : ndarray of complex, (n_modes, n_coordinates), or None
        Coordinate part of each eigenvector, scaled so that its dominant
        coordinate is 1 (m or rad per unit of the dominant coordinate).
    names : tuple of str
        Each mode named from its dominant coordinate, weighted by mass
        ("tractor pitch", "axle 2 hop"); "(overdamped)" marks real modes.
        For a system: "mode 1", "mode 2", ...
    undamped_frequency : ndarray or None
        Natural frequencies of ``K phi = w^2 M phi``, Hz, ascending.
    undamped_shapes : ndarray, (n_coordinates, n_coordinates), or None
        Their mode shapes as rows, mass-normalised (``phi^T M phi = 1``).
    undamped_names : tuple of str
    coordinate_names : tuple of str

    Shapes, names by coordinate and the undamped problem need a vehicle: for
    a ``control.StateSpace`` they are None (and empty), the frequencies and
    damping ratios come from its state matrix.
    """

    eigenvalues: np.ndarray
    natural_frequency: np.ndarray
    damped_frequency: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray
    names: tuple
    undamped_frequency: np.ndarray
    undamped_shapes: np.ndarray
    undamped_names: tuple
    coordinate_names: tuple

    def __len__(self):
        return len(self.eigenvalues)


def coordinate_label(name):
    """Human name of a coordinate: ``"axle_2"`` -> ``"axle 2 hop"``."""
    if name.startswith("axle_"):
        return f"axle {name[5:]} hop"
    return name.replace("_", " ")


def _unique(names):
    """Number repeated names: two identical trailer axles give "axle 7 hop" and "axle 7 hop (2)"."""
    seen = {}
    out = []
    for name in names:
        seen[name] = seen.get(name, 0) + 1
        out.append(name if seen[name] == 1 else f"{name} ({seen[name]})")
    return tuple(out)


def _dominant(shape, mass_diagonal):
    weight = np.abs(shape) ** 2 * mass_diagonal
    return int(np.argmax(weight))


def modes(vehicle):
    """Modal analysis of a vehicle (or of a linear system's state matrix).

    Parameters
    ----------
    vehicle : Vehicle or control.StateSpace

    Returns
    -------
    Modes

    Examples
    --------
    >>> import vehicle_ss as vs
    >>> m = vs.modes(vs.tractor_semitrailer())
    >>> m.names[0], round(float(m.natural_frequency[0]), 2)
    ('tractor bounce', 1.15)
    """
    A, built_from = state_matrix(vehicle)
    eigenvalues, vectors = np.linalg.eig(A)
    scale = np.max(np.abs(eigenvalues))
    keep = eigenvalues.imag >= -1e-12 * scale
    eigenvalues, vectors = eigenvalues[keep], vectors[:, keep]
    real = np.abs(eigenvalues.imag) <= 1e-12 * scale
    eigenvalues = np.where(real, eigenvalues.real, eigenvalues)
    order = np.argsort(np.abs(eigenvalues), kind="stable")
    eigenvalues, vectors, real = eigenvalues[order], vectors[:, order], real[order]
    magnitude = np.abs(eigenvalues)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(magnitude > 0, -eigenvalues.real / magnitude, 0.0)
    if built_from is None:
        return Modes(
            eigenvalues=eigenvalues, natural_frequency=magnitude / (2 * np.pi),
            damped_frequency=np.abs(eigenvalues.imag) / (2 * np.pi), damping_ratio=zeta, shapes=None,
            names=tuple(f"mode {k + 1}" + (" (overdamped)" if real[k] else "") for k in range(eigenvalues.size)),
            undamped_frequency=None, undamped_shapes=None, undamped_names=(), coordinate_names=(),
        )
    nq = vehicle.n_coordinates
    mass_diagonal = np.diag(vehicle.mass_matrix)
    shapes = []
    names = []
    for k in range(eigenvalues.size):
        shape = vectors[:nq, k]
        dominant = _dominant(shape, mass_diagonal)
        shapes.append(shape / shape[dominant])
        label = coordinate_label(vehicle.coordinate_names[dominant])
        names.append(label + (" (overdamped)" if real[k] else ""))

    omega2, undamped = scipy.linalg.eigh(vehicle.stiffness_matrix, vehicle.mass_matrix)
    undamped_names = tuple(
        coordinate_label(vehicle.coordinate_names[_dominant(undamped[:, k], mass_diagonal)]) for k in range(nq)
    )
    return Modes(
        eigenvalues=eigenvalues,
        natural_frequency=magnitude / (2 * np.pi),
        damped_frequency=np.abs(eigenvalues.imag) / (2 * np.pi),
        damping_ratio=zeta,
        shapes=np.array(shapes),
        names=_unique(names),
        undamped_frequency=np.sqrt(np.maximum(omega2, 0.0)) / (2 * np.pi),
        undamped_shapes=undamped.T.copy(),
        undamped_names=_unique(undamped_names),
        coordinate_names=tuple(vehicle.coordinate_names),
    )
