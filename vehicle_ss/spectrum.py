"""One-sided power spectral densities with their frequency axis and units."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

import numpy as np

__all__ = ["Spectrum"]


def psd_unit(unit, frequency_unit="Hz"):
    """Unit of a PSD of a signal in ``unit``: ``"N^2/Hz"``, ``"(m/s^2)^2/Hz"``, ``"m^2/(cycles/m)"``."""
    squared = f"({unit})^2" if any(c in unit for c in "/^ ") else f"{unit}^2"
    per = f"({frequency_unit})" if "/" in frequency_unit else frequency_unit
    return f"{squared}/{per}"


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Named one-sided PSDs on a common frequency axis.

    Indexing by name gives the PSD array (``spectrum["driver_acc"]``), and
    ``keys``, ``items`` and iteration work as for a dict of them, so code
    written for a plain mapping of PSDs keeps working.

    Attributes
    ----------
    frequency : ndarray
        The frequency axis, in ``frequency_unit``.
    psd : Mapping[str, ndarray]
        One-sided PSD of each signal on ``frequency``: its integral over the
        axis is the signal's variance.
    units : Mapping[str, str]
        Unit of each PSD (the signal's unit squared per frequency unit, e.g.
        ``"N^2/Hz"``).
    frequency_unit : str
        ``"Hz"`` for temporal spectra, ``"cycles/m"`` for spatial ones.
    """

    frequency: np.ndarray
    psd: Mapping[str, np.ndarray]
    units: Mapping[str, str]
    frequency_unit: str = "Hz"

    def __post_init__(self):
        object.__setattr__(self, "psd", MappingProxyType(dict(self.psd)))
        object.__setattr__(self, "units", MappingProxyType(dict(self.units)))

    @property
    def names(self):
        """Signal names, in order."""
        return tuple(self.psd)

    def __getitem__(self, name):
        if name not in self.psd:
            raise KeyError(f"no spectrum of {name!r}; this one has {list(self.psd)}")
        return self.psd[name]

    def __iter__(self):
        return iter(self.psd)

    def __len__(self):
        return len(self.psd)

    def __contains__(self, name):
        return name in self.psd

    def keys(self):
        """Signal names."""
        return self.psd.keys()

    def items(self):
        """``(name, PSD array)`` pairs."""
        return self.psd.items()


# ISO 8608's band centres: octaves sqrt(2) 2^k cycles/m from 0.011 to 2.83,
# third octaves in between.
_ISO_OCTAVES = np.sqrt(2.0) * 2.0 ** np.arange(-7, 2)
_ISO_THIRDS = np.sqrt(2.0) * 2.0 ** (np.arange(-21, 4) / 3.0)


def detrend(position, elevation):
    """``elevation`` with its mean and linear trend (least squares) removed.

    Measured profiles carry grade and offsets that are no roughness; every
    spectral analysis of a profile removes them first.
    """
    x = np.asarray(position, dtype=float)
    z = np.asarray(elevation, dtype=float)
    slope, intercept = np.polyfit(x - x.mean(), z, 1)
    return z - (intercept + slope * (x - x.mean()))


def spatial_psd_estimate(position, elevation, bands=None, segment_length=None):
    """Welch estimate of a profile's one-sided displacement PSD ``Gd(n)``.

    Parameters
    ----------
    position, elevation : ndarray
        Equally spaced samples, m.
    bands : {None, "octave", "third-octave"}
        Average the Welch estimate over ISO 8608's octave or third-octave
        bands (centres 0.011 to 2.83 cycles/m), keeping the bands the
        profile resolves (at least two Welch bins inside, below the
        Nyquist wavenumber).
    segment_length : float, optional
        Welch segment length, m (default: an eighth of the profile, at most
        2^16 samples; longer segments resolve lower wavenumbers, shorter
        ones average more).

    Returns
    -------
    (ndarray, ndarray)
        Spatial frequency (cycles/m; band centres when banded) and ``Gd``
        (m^3), after removing the mean and the linear trend.
    """
    import scipy.signal

    spacing = float(position[1] - position[0])
    z = detrend(position, elevation)
    count = z.size
    if segment_length is None:
        per = int(min(2**16, max(64, count // 8)))
    else:
        per = int(min(count, max(8, round(segment_length / spacing))))
    n, G = scipy.signal.welch(z, fs=1.0 / spacing, nperseg=per, detrend=False)
    n, G = n[1:], G[1:]  # the zero wavenumber carries the removed mean
    if bands is None:
        return n, G
    centres = {"octave": _ISO_OCTAVES, "third-octave": _ISO_THIRDS}.get(bands)
    if centres is None:
        raise ValueError(f"bands must be None, 'octave' or 'third-octave', got {bands!r}")
    half = 2.0 ** (0.5 if bands == "octave" else 1.0 / 6.0)
    kept_n, kept_G = [], []
    for centre in centres:
        inside = (n >= centre / half) & (n < centre * half)
        if np.count_nonzero(inside) >= 2:
            kept_n.append(centre)
            kept_G.append(G[inside].mean())  # a linear mean: unbiased for the band's average PSD
    return np.array(kept_n), np.array(kept_G)
