"""Shared fixtures; each test builds what it needs, so tests stay independent."""

import os
import pathlib
import warnings

import matplotlib
import pytest

matplotlib.use("Agg")  # no screen on CI; plotting tests draw off-screen

import vehicle_ss as vs  # noqa: E402

SHARED = pathlib.Path(__file__).resolve().parents[1].parent / "shared"


@pytest.fixture(autouse=True)
def _isolated_warnings_and_figures():
    """Each test leaves the warning filters and the figure list as it found them."""
    with warnings.catch_warnings():
        yield
    import matplotlib.pyplot as plt

    plt.close("all")


@pytest.fixture
def loaded():
    return vs.tractor_semitrailer("loaded")


@pytest.fixture
def unloaded():
    return vs.tractor_semitrailer("unloaded")


@pytest.fixture
def shared_dir():
    """The project's shared/ folder when present (users do not have it)."""
    if not SHARED.is_dir() or os.environ.get("VEHICLE_SS_NO_SHARED"):
        pytest.skip("../shared is not available")
    return SHARED


def quiet_response(*args, **kwargs):
    """random_response without the infinite-variance warning (tested on its own)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.InfiniteVarianceWarning)
        return vs.random_response(*args, **kwargs)
