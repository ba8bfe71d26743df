"""Stability of a design and the diagnosis of infinite variances.

Both :func:`~vehicle_ss.random_response` and :func:`~vehicle_ss.sweep` ask
the same two questions before and after a covariance solve: does a
stationary response exist (every mode damped), and which outputs have an
infinite variance on this road, and why. The answers live here.
"""

from __future__ import annotations

import numpy as np

__all__ = ["UnstableDesignError", "InfiniteVarianceWarning"]


class UnstableDesignError(ValueError):
    """A design with an unstable or undamped mode: no stationary response exists."""


class InfiniteVarianceWarning(UserWarning):
    """Some outputs have infinite variance on this road (named in the message)."""


def check_stable(Av, vehicle_name="design", design_name=None):
    """Raise :class:`UnstableDesignError` unless every vehicle mode is damped.

    Parameters
    ----------
    Av : ndarray, (..., nx, nx)
        Vehicle state matrices.
    vehicle_name : str
        Used in the message.
    design_name : callable, optional
        ``batch index tuple -> str`` naming the design of a batch in the
        message (default: the index).
    """
    eigenvalues, vectors = np.linalg.eig(Av)
    size = np.max(np.abs(eigenvalues), axis=-1, keepdims=True)
    margin = eigenvalues.real + 1e-9 * size
    if np.all(margin < 0.0):
        return eigenvalues, vectors
    index = np.unravel_index(np.argmax(margin), margin.shape)
    lam = eigenvalues[index]
    zeta = -lam.real / abs(lam) if abs(lam) > 0 else 0.0
    if margin.ndim == 1:
        what = vehicle_name
    else:
        what = design_name(index[:-1]) if design_name is not None else f"{vehicle_name} {index[:-1]}"
    raise UnstableDesignError(
        f"{what} is not asymptotically stable: the mode at {abs(lam) / (2 * np.pi):.4g} Hz "
        f"has real part {lam.real:.3g} 1/s (damping ratio {zeta:.3g}); an undamped or unstable design has "
        "no stationary random response (its variance would be infinite): add suspension or tyre damping"
    )


def infinite_variance_causes(names, infinite, D_u, D_du, d_u, d_du):
    """Explain each infinite-variance output.

    ``D_u``, ``D_du`` are the vehicle's feedthroughs (outputs x axles; for a
    batch, any nonzero entry counts) and ``d_u``, ``d_du`` the road filter's
    white-noise feedthroughs; rows past ``D_u`` are tyre force rates.
    """
    causes = {}
    for i in np.flatnonzero(infinite):
        name = names[i]
        if i < D_u.shape[0]:
            inputs = [f"du{j + 1}" for j in range(D_u.shape[1]) if D_du[i, j] != 0.0 and d_du != 0.0]
            inputs += [f"u{j + 1}" for j in range(D_u.shape[1]) if D_u[i, j] != 0.0 and d_u != 0.0]
            causes[name] = (
                f"{name} has infinite variance: it depends directly on the road input "
                f"{', '.join(inputs)}, which contains white noise on this road (the road filter's "
                "rate has a direct white-noise term, as for FirstOrderRoad); use a road that rolls off "
                "(BandLimitedRoad) or an output without tyre damping"
            )
        else:
            base = name.replace("_rate_", "_")
            causes[name] = (
                f"{name} (d/dt of {base}) has infinite variance: the road acceleration enters dF/dt "
                "through the tyre damping (the road rate does, without tyre damping) and has a white-noise "
                "term unless the road filter's relative degree is at least 3; the lift-off rate and "
                "duration are therefore not finite for this road"
            )
    return causes
