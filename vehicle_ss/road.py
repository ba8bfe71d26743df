"""Road roughness: spatial PSDs, ISO 8608 classes and shaping filters.

Conventions (MODEL.md section 5): one-sided displacement PSD ``Gd(n)`` over
spatial frequency ``n`` in cycles/m, reference ``n0 = 0.1`` cycles/m,
waviness ``w = 2``. At speed ``v`` (m/s) the one-sided temporal PSD is
``Gu(f) = Gd(f / v) / v`` (m^2/Hz). Every road's shaping filter is driven by
a white noise of unit intensity (``E[w(t) w(t+s)] = delta(s)``); the road
velocity's white-noise intensity ``q = 2 pi^2 Gd(n0) n0^2 v`` is built into
the filter's input matrix.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _validation as check

__all__ = [
    "N0",
    "ISO8608_CLASSES",
    "PAPER_S0",
    "iso8608",
    "iso8608_class",
    "RoadFilter",
    "FirstOrderRoad",
    "BandLimitedRoad",
    "paper_road",
    "white_noise_intensity",
]

N0 = 0.1
"""ISO 8608 reference spatial frequency, cycles/m."""

ISO8608_CLASSES = {
    letter: 16e-6 * 4.0**k for k, letter in enumerate("ABCDEFGH")
}
"""ISO 8608 class geometric-mean roughness ``Gd(n0)``, m^3, by class letter."""

PAPER_S0 = 15e-6
"""The paper's roughness ``S0``: ``Gd(Omega0)`` at ``Omega0 = 1`` rad/m, m^3."""


def iso8608(road_class):
    """Geometric-mean roughness ``Gd(n0)`` of an ISO 8608 road class.

    Parameters
    ----------
    road_class : str
        One of ``"A"`` .. ``"H"`` (case-insensitive).

    Returns
    -------
    float
        ``Gd(n0)`` in m^3 (``n0 = 0.1`` cycles/m): A 16e-6, B 64e-6,
        C 256e-6, ... H 262144e-6.
    """
    key = str(road_class).strip().upper()
    if key not in ISO8608_CLASSES:
        raise ValueError(f"road_class must be one of {''.join(ISO8608_CLASSES)}, got {road_class!r}")
    return ISO8608_CLASSES[key]


def iso8608_class(gd0):
    """The ISO 8608 class a roughness ``Gd(n0)`` (m^3) falls in.

    Class limits are the geometric midpoints between the class means
    (32e-6, 128e-6, ...); a value on a limit belongs to the smoother class.

    Parameters
    ----------
    gd0 : float
        Roughness ``Gd(n0)``, m^3.

    Returns
    -------
    str
        Class letter; ``"A"`` below 32e-6 and ``"H"`` above 131072e-6.
    """
    gd0 = check.positive("gd0", gd0, "m^3")
    for letter, mean in ISO8608_CLASSES.items():
        if gd0 <= 2.0 * mean:
            return letter
    return "H"


def white_noise_intensity(gd0, speed):
    """Intensity of the white road velocity for ``w = 2`` roughness.

    Parameters
    ----------
    gd0 : float
        Roughness ``Gd(n0)``, m^3.
    speed : float
        Vehicle speed, m/s.

    Returns
    -------
    float
        ``q = 2 pi^2 Gd(n0) n0^2 v`` in m^2/s (so ``E[w(t) w(t+s)] = q
        delta(s)``; the one-sided PSD of the road velocity is ``2 q``).
    """
    return 2.0 * math.pi**2 * gd0 * N0**2 * speed


@dataclass(frozen=True, eq=False)
class RoadFilter:
    """A road shaping filter at one speed, as arrays.

    ``x' = A x + b w``, ``u = c_u x + d_u w``, ``du = c_du x + d_du w``,
    driven by white noise ``w`` of unit intensity.

    Attributes
    ----------
    A : ndarray, (m, m)
    b, c_u, c_du : ndarray, (m,)
    d_u, d_du : float
    state_names : tuple of str
    """

    A: np.ndarray
    b: np.ndarray
    c_u: np.ndarray
    d_u: float
    c_du: np.ndarray
    d_du: float
    state_names: tuple

    @property
    def order(self):
        """Number of filter states."""
        return self.A.shape[0]

    def transfer(self, s):
        """Filter transfer functions from ``w`` to ``u`` and to ``du``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable, rad/s.

        Returns
        -------
        (ndarray, ndarray)
            ``H_u(s)`` (m per unit noise) and ``H_du(s)``, shaped like ``s``.
        """
        s = np.asarray(s, dtype=complex)
        m = self.order
        shifted = s[..., None, None] * np.eye(m) - self.A
        x = np.linalg.solve(shifted, np.broadcast_to(self.b[:, None], shifted.shape[:-1] + (1,)))[..., 0]
        return x @ self.c_u + self.d_u, x @ self.c_du + self.d_du


class _Road:
    """Methods shared by the road models (each a frozen dataclass)."""

    def spatial_psd(self, n):
        """One-sided spatial displacement PSD ``Gd(n)``, m^3.

        Parameters
        ----------
        n : array_like
            Spatial frequency, cycles/m.
        """
        return self._spatial_psd(check.frequencies("n", n))

    def temporal_psd(self, f, speed):
        """One-sided temporal displacement PSD ``Gu(f) = Gd(f/v)/v``, m^2/Hz.

        Parameters
        ----------
        f : array_like
            Frequency, Hz.
        speed : float
            Vehicle speed, m/s.
        """
        v = check.speed(speed)
        return self._spatial_psd(check.frequencies("f", f) / v) / v

    def noise_intensity(self, speed):
        """White-noise intensity ``q`` of the road velocity at ``speed`` (m/s), m^2/s."""
        return white_noise_intensity(self.gd0, check.speed(speed))

    def shaping_filter(self, speed):
        """The shaping filter at ``speed`` (m/s) as a named ``control.StateSpace``.

        Input ``w`` (unit-intensity white noise); outputs ``u`` (road
        displacement, m) and ``du`` (its rate, m/s).
        """
        import control

        f = self.filter(speed)
        return control.ss(
            f.A,
            f.b[:, None],
            np.vstack([f.c_u, f.c_du]),
            np.array([[f.d_u], [f.d_du]]),
            inputs=["w"],
            outputs=["u", "du"],
            states=list(f.state_names),
            name="road",
        )

    def filter(self, speed):
        """The shaping filter at ``speed`` (m/s) as plain arrays (:class:`RoadFilter`)."""
        return self._filter(check.speed(speed))


@dataclass(frozen=True)
class FirstOrderRoad(_Road):
    """A ``w = 2`` road with a low cut: ``Gd(n) = Gd(n0) n0^2 / (n^2 + nc^2)``.

    Shaping filter ``u' = -2 pi nc v u + w``. The road velocity contains the
    white noise itself, so any output with a road-rate feedthrough (a tyre
    force with tyre damping) has infinite variance on this road.

    Parameters
    ----------
    gd0 : float
        Roughness ``Gd(n0)``, m^3 (for instance ``iso8608("C")``).
    nc : float
        Low cut-off spatial frequency, cycles/m.
    """

    gd0: float
    nc: float = 0.01

    def __post_init__(self):
        object.__setattr__(self, "gd0", check.positive("gd0", self.gd0, "m^3"))
        object.__setattr__(self, "nc", check.positive("nc", self.nc, "cycles/m"))

    def _spatial_psd(self, n):
        return self.gd0 * N0**2 / (n**2 + self.nc**2)

    def _filter(self, v):
        a = 2.0 * math.pi * self.nc * v
        sq = math.sqrt(white_noise_intensity(self.gd0, v))
        return RoadFilter(
            A=np.array([[-a]]), b=np.array([sq]), c_u=np.array([1.0]), d_u=0.0,
            c_du=np.array([-a]), d_du=sq, state_names=("road_u",),
        )


@dataclass(frozen=True)
class BandLimitedRoad(_Road):
    """A ``w = 2`` road with a low cut and a high roll-off.

    ``Gd(n) = Gd(n0) n0^2 / ((n^2 + nc^2) (1 + n^2/nh^2))``: the high cut
    ``nh`` is a simple tyre-enveloping roll-off. The road velocity is then
    finite, so tyre forces with tyre damping have finite variance.

    Parameters
    ----------
    gd0 : float
        Roughness ``Gd(n0)``, m^3.
    nc : float
        Low cut-off spatial frequency, cycles/m (default 0.01).
    nh : float
        High cut-off spatial frequency, cycles/m (default 10).
    """

    gd0: float
    nc: float = 0.01
    nh: float = 10.0

    def __post_init__(self):
        object.__setattr__(self, "gd0", check.positive("gd0", self.gd0, "m^3"))
        object.__setattr__(self, "nc", check.positive("nc", self.nc, "cycles/m"))
        object.__setattr__(self, "nh", check.positive("nh", self.nh, "cycles/m"))

    def _spatial_psd(self, n):
        return self.gd0 * N0**2 / ((n**2 + self.nc**2) * (1.0 + (n / self.nh) ** 2))

    def _filter(self, v):
        a = 2.0 * math.pi * self.nc * v
        h = 2.0 * math.pi * self.nh * v
        sq = math.sqrt(white_noise_intensity(self.gd0, v))
        # u = sq * h / ((s + a)(s + h)) w, states [u, u'].
        return RoadFilter(
            A=np.array([[0.0, 1.0], [-a * h, -(a + h)]]), b=np.array([0.0, sq * h]),
            c_u=np.array([1.0, 0.0]), d_u=0.0, c_du=np.array([0.0, 1.0]), d_du=0.0,
            state_names=("road_u", "road_du"),
        )


def paper_road():
    """The paper's road: a :class:`BandLimitedRoad` of roughness ``S0 = 15e-6``.

    The paper's ``S0`` is ``Gd(Omega0)`` at ``Omega0 = 1`` rad/m, which is
    ``Gd(n0) = S0 / (2 pi n0^2) = 2.39e-4`` m^3 (MODEL.md section 5): an ISO
    8608 class C road. Default cut-offs ``nc = 0.01``, ``nh = 10`` cycles/m.

    Returns
    -------
    BandLimitedRoad
    """
    return BandLimitedRoad(gd0=PAPER_S0 / (2.0 * math.pi * N0**2))
