"""Read-only values that pickle: every result, vehicle and constant is built from these."""

from __future__ import annotations

import functools
from collections.abc import Mapping

import numpy as np

__all__ = []  # private


class FrozenMapping(Mapping):
    """A read-only mapping that pickles (``types.MappingProxyType`` does not).

    Parameters
    ----------
    items : Mapping or iterable of pairs
        Copied on construction; later changes to the source do not show.
    """

    __slots__ = ("_items",)

    def __init__(self, items=()):
        object.__setattr__(self, "_items", dict(items))

    def __getitem__(self, key):
        return self._items[key]

    def __iter__(self):
        return iter(self._items)

    def __len__(self):
        return len(self._items)

    def __repr__(self):
        return f"{type(self).__name__}({self._items!r})"

    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __reduce__(self):
        return (type(self), (self._items,))

    def __eq__(self, other):
        if not isinstance(other, Mapping) or set(self) != set(other):
            return False
        return all(_equal(self[key], other[key]) for key in self)

    __hash__ = None


def _equal(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(a, b, equal_nan=np.asarray(a).dtype.kind == "f")
    return a == b or (a != a and b != b)  # NaN equals NaN for values


def read_only(array, dtype=None):
    """A read-only array: ``array`` itself where it is read-only already, else a read-only copy.

    Parameters
    ----------
    array : array_like
    dtype : numpy dtype, optional
        Convert to this type (a copy).

    Returns
    -------
    ndarray
        With ``flags.writeable`` False.
    """
    array = np.array(array, dtype=dtype) if dtype is not None else np.asarray(array)
    if array.flags.writeable:
        # Always a copy: an array handed in may be the caller's, which must stay writable.
        array = array.copy()
        array.setflags(write=False)
    return array


class ReadOnlyArrays:
    """Base of a frozen result dataclass: its array fields (and the arrays in its dict fields) become read-only.

    Arrays a result is made from may be the caller's (a frequency grid, say),
    so the result keeps read-only copies (:func:`read_only`) rather than
    freezing them.
    """

    def __post_init__(self):
        for name in _field_names(type(self)):
            value = getattr(self, name)
            if isinstance(value, np.ndarray) and value.flags.writeable:
                object.__setattr__(self, name, read_only(value))
            elif isinstance(value, dict) and any(
                isinstance(v, np.ndarray) and v.flags.writeable for v in value.values()
            ):
                object.__setattr__(
                    self, name, {k: read_only(v) if isinstance(v, np.ndarray) else v for k, v in value.items()}
                )


@functools.cache
def _field_names(cls):
    """A dataclass's field names (kept per class: ``dataclasses.fields`` costs microseconds per result)."""
    import dataclasses

    return tuple(item.name for item in dataclasses.fields(cls))
