"""Plots take data and return figures; computing never imports pyplot."""

import subprocess
import sys

import numpy as np
import pytest

import vehicle_ss as vs


def test_importing_the_package_does_not_import_pyplot():
    code = "import sys, vehicle_ss; r = vehicle_ss.random_response(vehicle_ss.tractor_semitrailer(), vehicle_ss.paper_road(), 25.0); print('matplotlib.pyplot' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_frequency_response_plot_overlays_designs(loaded, unloaded):
    f = np.geomspace(0.5, 20.0, 100)
    responses = [vs.frequency_response(loaded, f, 25.0, label="loaded"), vs.frequency_response(unloaded, f, 25.0, label="unloaded")]
    figure = vs.plot_frequency_response(responses, ["tyre_force_3", "driver_acc"])
    axes = figure.axes
    assert len(axes) == 4
    assert len(axes[0].get_lines()) >= 2 + 12  # two designs and their natural frequencies
    np.testing.assert_allclose(axes[0].get_lines()[0].get_ydata(), responses[0].magnitude("tyre_force_3"))


def test_mode_shape_panels(loaded):
    figure = vs.plot_mode_shapes(loaded)
    visible = [ax for ax in figure.axes if ax.get_visible()]
    assert len(visible) == 6
    assert "Hz" in visible[0].get_title()


def test_pareto_psd_and_sweep_plots(loaded):
    import matplotlib.pyplot as plt

    front = vs.pareto_front(loaded, vs.paper_road(), 25.0, {"c2": [15e3, 30e3, 60e3], "c3": [15e3, 30e3]})
    _, ax = plt.subplots()
    assert vs.plot_pareto(front, ax=ax) is ax.figure
    f = np.geomspace(0.5, 20, 50)
    spectrum = vs.psd(loaded, vs.paper_road(), 25.0, ["driver_acc", "tractor_acc"], f)
    figure = vs.plot_psd(spectrum, labels={"driver_acc": "driver"})
    ax = figure.axes[0]
    assert [line.get_label() for line in ax.get_lines()] == ["driver", "tractor_acc"]
    for line, name in zip(ax.get_lines(), spectrum.names):
        np.testing.assert_array_equal(line.get_xdata(), f)
        np.testing.assert_array_equal(line.get_ydata(), spectrum[name])
    assert ax.get_xlabel() == "frequency [Hz]" and "m/s^2^2/Hz" not in ax.get_ylabel() and "(m/s^2)^2/Hz" in ax.get_ylabel()
    result = vs.sweep(loaded, vs.paper_road(), 25.0, c2=[15e3, 30e3, 60e3])
    figure = vs.plot_sweep(result, result.rms["tyre_force_2"], label="axle 2")
    np.testing.assert_allclose(figure.axes[0].get_lines()[0].get_ydata(), result.rms["tyre_force_2"])


def test_tyre_force_histogram_draws_simulation_and_gaussian():
    e = vs.simulate_ensemble(vs.tractor_semitrailer("unloaded"), vs.paper_road(), 25.0, duration=2.0, realisations=2, seed=1, lift_off=True)
    figure = vs.plot_tyre_force_histogram(e, 3)
    ax = figure.axes[0]
    heights = [patch.get_height() for patch in ax.patches]
    np.testing.assert_allclose(heights, e.tyre_force_density[2])
    np.testing.assert_allclose(ax.lines[0].get_ydata(), e.gaussian_density[2])
    assert "axle 3" in ax.get_xlabel()
    with pytest.raises(ValueError, match="axle must be an axle number from 1 to 3"):
        vs.plot_tyre_force_histogram(e, 0)
