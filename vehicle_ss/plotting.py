"""Figures from results. Each function takes data (and optional axes) and
returns the figure; nothing here computes a response, and the numerical
modules never import matplotlib."""

from __future__ import annotations

import numpy as np

from .modal import modes as compute_modes

__all__ = [
    "plot_frequency_response", "plot_psd", "plot_mode_shapes", "plot_pareto", "plot_sweep", "plot_tyre_force_histogram",
    "plot_road_comparison", "plot_lines", "plot_profile", "plot_amplitude_histogram", "plot_lift_off_probability",
]


def _figure(axes, rows=1, columns=1, **kwargs):
    import matplotlib.pyplot as plt

    if axes is not None:
        axes = np.atleast_1d(axes)
        return axes.flat[0].figure, axes
    figure, axes = plt.subplots(rows, columns, squeeze=False, **kwargs)
    return figure, axes


def plot_frequency_response(responses, outputs, phase=True, mark_modes=True, axes=None, labels=None):
    """Bode-style plot of road-to-output responses, designs overlaid.

    Parameters
    ----------
    responses : FrequencyResponse or sequence of them
        One per design (e.g. loaded and unloaded, or a stiffness sweep).
    outputs : str or sequence of str
        One column per output.
    phase : bool
        Add a phase row under the magnitudes.
    mark_modes : bool
        Dotted vertical lines at each design's natural frequencies.
    axes : array of matplotlib Axes, optional
        ``(2 if phase else 1) x len(outputs)``.
    labels : sequence of str, optional
        Legend text per response (default each response's ``label``), to
        tell designs of one vehicle apart ("loaded", "unloaded").

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not isinstance(responses, (list, tuple)):
        responses = [responses]
    outputs = [outputs] if isinstance(outputs, str) else list(outputs)
    rows = 2 if phase else 1
    figure, axes = _figure(axes, rows, len(outputs), sharex=True, figsize=(4.5 * len(outputs), 3.2 * rows))
    axes = np.asarray(axes).reshape(rows, len(outputs))
    for column, name in enumerate(outputs):
        for k, response in enumerate(responses):
            color = f"C{k}"
            label = response.label if labels is None else labels[k]
            axes[0, column].loglog(response.frequency, response.magnitude(name), color=color, label=label)
            if phase:
                axes[1, column].semilogx(response.frequency, response.phase(name), color=color)
            if mark_modes:
                for fn in response.natural_frequencies:
                    for row in range(rows):
                        axes[row, column].axvline(fn, color=color, linestyle=":", linewidth=0.8)
        axes[0, column].set_title(name)
        axes[0, column].set_ylabel("|H| per m of road")
        if phase:
            axes[1, column].set_ylabel("phase [deg]")
        axes[-1, column].set_xlabel("frequency [Hz]")
        axes[0, column].grid(True, which="both", alpha=0.3)
    axes[0, 0].legend()
    figure.tight_layout()
    return figure


def plot_psd(spectrum, ax=None, labels=None, names=None):
    """Log-log plot of one-sided PSDs.

    Parameters
    ----------
    spectrum : Spectrum
        From :func:`~vehicle_ss.psd` (its frequency axis and units label the
        axes).
    ax : matplotlib Axes, optional
    labels : Mapping[str, str], optional
        Legend text per name.
    names : sequence of str, optional
        The signals to draw (default all). Signals of different units go on
        one axis only if the caller asks: the y label names every unit.

    Returns
    -------
    matplotlib.figure.Figure
    """
    names = list(spectrum.names if names is None else names)
    figure, axes = _figure(ax)
    ax = axes.flat[0]
    for name in names:
        ax.loglog(spectrum.frequency, spectrum[name], label=(labels or {}).get(name, name))
    ax.set_xlabel(f"frequency [{spectrum.frequency_unit}]")
    units = sorted({spectrum.units[name] for name in names})
    ax.set_ylabel(f"one-sided PSD [{', '.join(units)}]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return figure


def _side_view(vehicle):
    """Beam end points of each body and axle positions, m from the leading CG."""
    mech = vehicle.mechanics
    index = {body.name: i for i, body in enumerate(vehicle.bodies)}
    points = {body.name: [0.0] for body in vehicle.bodies}
    for axle in vehicle.axles:
        points[axle.body].append(axle.x)
    for hitch in vehicle.hitches:
        points[hitch.front].append(hitch.front_x)
        points[hitch.rear].append(hitch.rear_x)
    if vehicle.driver_seat is not None:
        points[vehicle.driver_seat.body].append(vehicle.driver_seat.x)
    beams = {name: (min(xs), max(xs)) for name, xs in points.items()}
    return mech, index, beams


def plot_mode_shapes(vehicle, mode_set=None, scale=0.6, axes=None):
    """The vehicle's side view deformed in each mode, one panel per mode.

    Bodies are drawn as beams from their foremost to their rearmost point
    (axles, hitch, seat), axles as points below them; the static shape is
    grey. Each shape is the real part of the state-matrix eigenvector, scaled
    so that the largest displacement drawn (a beam end or an axle) is
    ``scale`` metres, so every shape stays inside its panel.

    Parameters
    ----------
    vehicle : Vehicle
    mode_set : Modes, optional
        From :func:`~vehicle_ss.modes` (computed if omitted).
    scale : float
        Drawing amplitude, m.
    axes : array of matplotlib Axes, optional
        One per mode.

    Returns
    -------
    matplotlib.figure.Figure
    """
    mode_set = compute_modes(vehicle) if mode_set is None else mode_set
    count = len(mode_set)
    columns = min(3, count)
    rows = int(np.ceil(count / columns))
    figure, axes = _figure(axes, rows, columns, figsize=(5 * columns, 2.6 * rows))
    axes = np.asarray(axes).ravel()
    mech, index, beams = _side_view(vehicle)
    body_height, axle_height = 1.0, 0.0
    def drawn(q):
        """Vertical displacement of every beam end and axle for coordinates q."""
        out = []
        for body in vehicle.bodies:
            xs = np.array(beams[body.name])
            rise = mech.point_rows[f"{body.name}_bounce"] @ q
            if f"{body.name}_pitch" in mech.point_rows:
                rise = rise + xs * (mech.point_rows[f"{body.name}_pitch"] @ q)
            out.extend(np.broadcast_to(rise, xs.shape))
        out.extend(q[list(mech.axle_slots)])
        return np.abs(np.array(out))

    for k in range(count):
        ax = axes[k]
        shape = mode_set.shapes[k].real
        largest = np.max(drawn(shape))
        q = scale * shape / (largest if largest > 0 else 1.0)
        for body in vehicle.bodies:
            i = index[body.name]
            x0 = mech.body_positions[i]
            front, rear = beams[body.name]
            xs = np.array([rear, front])
            rise = mech.point_rows[f"{body.name}_bounce"] @ q
            if f"{body.name}_pitch" in mech.point_rows:
                rise = rise + xs * (mech.point_rows[f"{body.name}_pitch"] @ q)
            ax.plot(x0 + xs, [body_height, body_height], color="0.8", linewidth=3)
            ax.plot(x0 + xs, body_height + rise * np.ones(2), color="C0", linewidth=3)
        for j, axle in enumerate(vehicle.axles):
            x = mech.body_positions[index[axle.body]] + axle.x
            z = q[mech.axle_slots[j]]
            ax.plot([x], [axle_height], "o", color="0.8")
            ax.plot([x], [axle_height + z], "o", color="C3")
        ax.set_title(f"{mode_set.names[k]}: {mode_set.natural_frequency[k]:.2f} Hz, zeta {mode_set.damping_ratio[k]:.2f}", fontsize=9)
        ax.set_yticks([])
        ax.set_xlabel("position ahead of the leading CG [m]")
        ax.set_ylim(axle_height - 1.5 * scale, body_height + 1.5 * scale)
    for ax in axes[count:]:
        ax.set_visible(False)
    figure.tight_layout()
    return figure


def plot_pareto(front, ax=None):
    """Comfort against road holding: every feasible design and the Pareto front.

    Parameters
    ----------
    front : ParetoFront
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    figure, axes = _figure(ax)
    ax = axes.flat[0]
    ax.plot(front.all_comfort, front.all_road_holding, ".", color="0.75", markersize=3, label="designs")
    ax.plot(front.comfort, front.road_holding, "o-", color="C3", markersize=4, label="Pareto front")
    ax.set_xlabel(front.comfort_name)
    ax.set_ylabel(front.road_holding_name)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return figure


def plot_sweep(result, values, axis=None, ax=None, label=None, unit=None, ylabel=None):
    """Line plot of grid values along one axis of a sweep (others at index 0).

    Parameters
    ----------
    result : SweepResult
    values : ndarray
        Grid-shaped values (``result.rms[name]``, ``result.dlc[..., j]``).
    axis : str, optional
        Axis to plot along (default the first).
    ax : matplotlib Axes, optional
    label : str, optional
    unit : str, optional
        Unit of the swept parameter, for the x label (``"speed"`` is m/s).
    ylabel : str, optional
        The y label, with its unit.

    Returns
    -------
    matplotlib.figure.Figure
    """
    names = list(result.axes)
    axis = names[0] if axis is None else axis
    k = names.index(axis)
    index = tuple(slice(None) if i == k else 0 for i in range(len(names)))
    figure, axes = _figure(ax)
    ax = axes.flat[0]
    ax.plot(result.axes[axis], np.asarray(values)[index], label=label)
    unit = "m/s" if unit is None and axis == "speed" else unit
    ax.set_xlabel(f"{axis} [{unit}]" if unit else axis)
    if ylabel:
        ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if label:
        ax.legend()
    return figure


def plot_tyre_force_histogram(ensemble, axle, ax=None, label=None):
    """Histogram of one axle's tyre force from an ensemble, against linear theory.

    Parameters
    ----------
    ensemble : EnsembleResult
        From :func:`~vehicle_ss.simulate_ensemble`.
    axle : int
        Axle number, 1-based.
    ax : matplotlib Axes, optional
    label : str, optional
        Legend text of the simulated histogram.

    Returns
    -------
    matplotlib.figure.Figure
        Densities of ``F / Ps`` (dynamic tyre force over the static load):
        bars from the simulation, the Gaussian of linear theory as a line,
        the lift-off level ``F = -Ps`` dashed.
    """
    n = ensemble.tyre_force_density.shape[0]
    if isinstance(axle, bool) or not isinstance(axle, (int, np.integer)) or not 1 <= axle <= n:
        raise ValueError(f"axle must be an axle number from 1 to {n}, got {axle!r}")
    edges = ensemble.histogram_edges
    centres = 0.5 * (edges[1:] + edges[:-1])
    figure, axes = _figure(ax)
    ax = axes.flat[0]
    ax.bar(centres, ensemble.tyre_force_density[axle - 1], width=np.diff(edges), color="C0", alpha=0.6,
           label=label or f"simulated ({ensemble.realisations} x {ensemble.duration:g} s)")
    ax.plot(centres, ensemble.gaussian_density[axle - 1], "C3-", label=f"Gaussian, DLC {ensemble.linear.dlc[axle - 1]:.2f}")
    ax.axvline(-1.0, color="0.3", linestyle="--", linewidth=1.0, label="lift-off, F = -Ps")
    ax.set_xlabel(f"dynamic tyre force / static load, axle {axle} [-]")
    ax.set_ylabel("probability density [-]")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return figure


def plot_road_comparison(comparison, axes=None):
    """Road models against their reference: spatial PSDs overlaid, and RMS errors per output.

    Parameters
    ----------
    comparison : RoadComparison
        From :func:`~vehicle_ss.compare_roads`.
    axes : two matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
        Left: ``Gd(n)`` of each model and of the target or measured profile
        (m^3 over cycles/m); right: each model's RMS error against the
        reference per output, per cent.
    """
    figure, axes = _figure(axes, 1, 2, figsize=(11, 4))
    psd_ax, error_ax = np.asarray(axes).flat[0], np.asarray(axes).flat[1]
    for label, (n, G) in comparison.spectra.items():
        reference = label not in comparison.names
        psd_ax.loglog(n, G, "k-" if reference else "-", linewidth=2.0 if reference else 1.2, label=label)
    psd_ax.set(xlabel="spatial frequency [cycles/m]", ylabel="Gd(n) [m^3]", title="Road spectra")
    psd_ax.grid(True, which="both", alpha=0.3)
    psd_ax.legend(fontsize=8)
    width = 0.8 / max(len(comparison.names), 1)
    positions = np.arange(len(comparison.outputs))
    for k, name in enumerate(comparison.names):
        errors = np.array([100.0 * comparison.relative_error[name][o] for o in comparison.outputs])
        where = positions + (k - (len(comparison.names) - 1) / 2) * width
        finite = np.isfinite(errors)
        error_ax.bar(where[finite], errors[finite], width, label=name, color=f"C{k}")
        for x in where[~finite]:
            # An infinite variance on that road model: no bar, said in words.
            error_ax.annotate("inf", (x, 0.0), ha="center", va="bottom", fontsize=7, color=f"C{k}")
    error_ax.axhline(0.0, color="0.3", linewidth=0.8)
    error_ax.set_xticks(positions, comparison.outputs)
    error_ax.set(ylabel="RMS error against the reference [%]", title=f"Against {comparison.reference_name}")
    error_ax.grid(True, axis="y", alpha=0.3)
    error_ax.legend(fontsize=8)
    figure.tight_layout()
    return figure


def plot_lines(x, series, xlabel, ylabel, title=None, ax=None, log_x=False, log_y=False, styles=None, legend=None):
    """Curves of one or more named series against one axis.

    Parameters
    ----------
    x : array_like
        Shared abscissa.
    series : Mapping[str, array_like]
        Legend label -> values on ``x``.
    xlabel, ylabel : str
        Axis labels, with units (``"friction [kN]"``).
    title : str, optional
    ax : matplotlib Axes, optional
    log_x, log_y : bool
    styles : Mapping[str, str], optional
        Label -> matplotlib format string.
    legend : bool, optional
        Draw the legend (default: where there is more than one series).

    Returns
    -------
    matplotlib.figure.Figure
    """
    figure, axes = _figure(ax)
    ax = axes.flat[0]
    for label, values in series.items():
        ax.plot(x, values, (styles or {}).get(label, "-"), label=label)
    ax.set(xlabel=xlabel, ylabel=ylabel)
    if title:
        ax.set_title(title)
    if log_x:
        ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    if legend or (legend is None and len(series) > 1):
        ax.legend(fontsize=8)
    return figure


def plot_profile(profile, speed, duration=None, ax=None):
    """A road profile's elevation against time at a speed, as the front axle meets it.

    Parameters
    ----------
    profile : RoadProfile
    speed : float
        m/s.
    duration : float, optional
        Seconds to draw (default the whole profile).
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    time = (profile.position - profile.position[0]) / speed
    keep = time <= (duration if duration is not None else time[-1])
    figure, axes = _figure(ax)
    ax = axes.flat[0]
    ax.plot(time[keep], 1e3 * profile.elevation[keep], linewidth=0.7)
    ax.set(xlabel="time [s]", ylabel="road elevation [mm]", title=f"Road input at {speed * 3.6:g} km/h")
    ax.grid(True, alpha=0.3)
    return figure


def plot_amplitude_histogram(values, unit, ax=None, bins=60, label=None):
    """Histogram of a signal's amplitudes against the Gaussian of the same mean and RMS.

    Parameters
    ----------
    values : array_like
    unit : str
        The values' unit, for the x label.
    ax : matplotlib Axes, optional
    bins : int
    label : str, optional
        What the values are (x label).

    Returns
    -------
    matplotlib.figure.Figure
    """
    values = np.asarray(values, dtype=float)
    mean, sigma = values.mean(), values.std()
    figure, axes = _figure(ax)
    ax = axes.flat[0]
    counts, edges, _ = ax.hist(values, bins=bins, density=True, alpha=0.6, label="samples")
    x = np.linspace(edges[0], edges[-1], 200)
    ax.plot(x, np.exp(-0.5 * ((x - mean) / sigma) ** 2) / (sigma * np.sqrt(2 * np.pi)), "C3-", label=f"Gaussian, RMS {sigma:.3g} {unit}")
    ax.set(xlabel=f"{label or 'amplitude'} [{unit}]", ylabel=f"probability density [1/{unit}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return figure


def plot_lift_off_probability(result, label=None, ax=None, simulated=None):
    """Lift-off probability per axle against speed, log scale, the stretched range marked.

    Parameters
    ----------
    result : SweepResult
        A sweep over speed alone (``vs.sweep(vehicle, road, speeds)``).
    label : str, optional
        Name of the design in the legend (``"loaded"``).
    ax : matplotlib Axes, optional
    simulated : Mapping[int, (ndarray, ndarray, ndarray)], optional
        Axle number -> (speeds m/s, lift-off fractions, standard errors)
        from :func:`~vehicle_ss.simulate_ensemble`, drawn as points with
        two-standard-error bars.

    Returns
    -------
    matplotlib.figure.Figure
        Speed in km/h; where an axle's DLC exceeds the linear model's limit
        (0.3) its line is dashed and the speeds are shaded.
    """
    from .metrics import DLC_VALIDITY_LIMIT

    speeds = np.asarray(result.axes["speed"]) * 3.6
    figure, axes = _figure(ax)
    ax = axes.flat[0]
    prefix = f"{label}, " if label else ""
    for j in range(result.dlc.shape[-1]):
        p = result.lift_off_probability[..., j]
        stretched = result.dlc[..., j] > DLC_VALIDITY_LIMIT
        line, = ax.semilogy(speeds, np.where(stretched, np.nan, p), "-", label=f"{prefix}axle {j + 1}")
        if np.any(stretched):
            # The dashed part starts at the last valid point, so the curve has no gap.
            dashed = stretched.copy()
            dashed[:-1] |= stretched[1:]
            ax.semilogy(speeds, np.where(dashed, p, np.nan), "--", color=line.get_color())
            ax.axvspan(speeds[stretched].min(), speeds[stretched].max(), color=line.get_color(), alpha=0.05)
        if simulated and (j + 1) in simulated:
            v, fraction, error = simulated[j + 1]
            ax.errorbar(np.asarray(v) * 3.6, fraction, yerr=2 * np.asarray(error), fmt="o", color=line.get_color(), capsize=3)
    ax.set(xlabel="speed [km/h]", ylabel="lift-off probability [-]",
           title=f"Wheel lift-off (dashed, shaded: DLC > {DLC_VALIDITY_LIMIT}, the linear model stretched)")
    # Below 1e-12 a wheel does not leave the road in any vehicle's life.
    ax.set_ylim(1e-12, 1.0)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    return figure
