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
