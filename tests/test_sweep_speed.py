"""The sweep's shortcuts (issue 27 item 3) give the numbers and the refusals of the long way."""

import pathlib

import numpy as np
import pytest

import vehicle_ss as vs
from vehicle_ss import _augmented, _engine

FILES = pathlib.Path(__file__).resolve().parents[1] / "examples" / "vehicles"


def _batched(mech, designs):
    return mech.map(lambda v: np.repeat(np.asarray(v)[None], designs, axis=0))


def test_the_cholesky_test_passes_exactly_where_every_mode_is_stiff():
    """Every mode stiffer than the sag limit: the shortcut says so; a soft or asymmetric design falls back."""
    mech = _batched(vs.tractor_semitrailer().mechanics, 3)
    limit = 9.81 / _engine.MEANINGLESS_SAG
    assert np.min(_engine.undamped_modes(mech)) ** 2 > limit
    assert _engine._all_modes_stiff(mech)
    with pytest.warns(vs.PlausibilityWarning):
        soft = _batched(vs.tractor_semitrailer(k1=300.0).mechanics, 2)  # kN/m given as N/m
    assert np.min(_engine.undamped_modes(soft)) ** 2 < limit
    assert not _engine._all_modes_stiff(soft)
    skew = np.zeros_like(mech.stiffness)
    skew[..., 0, 1] = 1.0  # an asymmetric stiffness: the Rayleigh bound does not hold, so no shortcut
    assert not _engine._all_modes_stiff(mech._replace(stiffness=mech.stiffness + skew))


def test_a_sweep_still_refuses_a_soft_design():
    """The chunk's shortcut fails on the soft design and the modes found name it, as before."""
    with pytest.warns(vs.PlausibilityWarning), pytest.raises(ValueError, match="slowest undamped mode"):
        vs.sweep(vs.tractor_semitrailer(), vs.paper_road(), 25.0, k1=[300.0, 3e5], workers=1)


def test_the_column_reductions_equal_numpys():
    """_last_axis gives numpy's max and any exactly (both operations are exact)."""
    rng = np.random.default_rng(3)
    values = rng.standard_normal((4, 2, 7, 5))
    np.testing.assert_array_equal(_augmented._last_axis(np.maximum, values), np.max(values, axis=-1))
    mask = values > 1.5
    np.testing.assert_array_equal(_augmented._last_axis(np.logical_or, mask), np.any(mask, axis=-1))


def test_a_refused_grid_value_names_its_parameter():
    """check_values: the part's own rule, the parameter named, as check_value per value did."""
    truck = vs.load_vehicle(FILES / "table1_loaded.toml")
    with pytest.raises(ValueError, match="axle_2.suspension_damping"):
        vs.sweep(truck, vs.paper_road(), 25.0, {"axle_2.suspension_damping": [20e3, -1.0]}, workers=1)


def test_a_five_axle_sweep_gives_each_designs_random_response():
    """The sweep's batched modal solve against one call per design: 1e-12 relative (rounding of two
    differently shaped sums over 26 modes whose basis has a condition estimate near 1e6: measured 1e-15)."""
    truck = vs.load_vehicle(FILES / "tractor_6x4_tridem_semitrailer.toml")
    road = vs.paper_road()
    values = [12e3, 45e3]
    swept = vs.sweep(truck, road, 25.0, {"axle_2.suspension_damping": values}, workers=1)
    for k, value in enumerate(values):
        one = vs.random_response(truck.with_parameters({"axle_2.suspension_damping": value}), road, 25.0)
        for name, rms in one.rms.items():
            if np.isfinite(rms):
                assert abs(swept.rms[name][k] / rms - 1.0) <= 1e-12, name
