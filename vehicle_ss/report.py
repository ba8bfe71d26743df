"""Plain-text tables of a random response, for the terminal."""

from __future__ import annotations

import math

import numpy as np

from .comfort import vibration_total_value
from .metrics import DLC_VALIDITY_LIMIT
from .road import iso8608_class

__all__ = ["format_modes", "format_response", "describe_road"]


def describe_road(road):
    """One line naming a road model, its roughness and ISO 8608 class."""
    parts = [f"Gd(n0)={road.gd0:.3g} m^3", f"ISO 8608 class {iso8608_class(road.gd0)}"]
    parts += [f"{name}={getattr(road, name):g} cycles/m" for name in ("nc", "nh") if hasattr(road, name)]
    if hasattr(road, "relative_degree"):
        parts.append(f"{len(road.poles)} poles, relative degree {road.relative_degree}")
    return f"{type(road).__name__}({', '.join(parts)})"


def format_modes(modes):
    """Table of the state-matrix modes: name, natural and damped frequency, damping."""
    lines = ["  mode                       f_n [Hz]   f_d [Hz]   damping ratio"]
    for name, fn, fd, zeta in zip(modes.names, modes.natural_frequency, modes.damped_frequency, modes.damping_ratio):
        lines.append(f"  {name:<25s} {fn:9.3f}  {fd:9.3f}   {zeta:8.3f}")
    return "\n".join(lines)


def _probability(p, log_p):
    if not np.isfinite(log_p):
        return "n/a"
    if p > 0:
        return f"{p:.3e}"
    return f"1e{log_p / math.log(10):.1f}"


def format_response(response, title, modes=None):
    """Readable table of a :class:`~vehicle_ss.RandomResponse`.

    Parameters
    ----------
    response : RandomResponse
    title : str
        First line.
    modes : Modes, optional
        Adds the natural frequencies.

    Returns
    -------
    str
    """
    r = response
    n = len(r.static_tyre_loads)
    out = [title, "=" * len(title)]
    out.append(f"road: {describe_road(r.road)}; speed {r.speed * 3.6:g} km/h; method {r.method}")
    if modes is not None:
        out += ["", "Natural frequencies (state matrix)", format_modes(modes)]
    header = "  " + " " * 34 + "".join(f"{'axle ' + str(j + 1):>12s}" for j in range(n))

    def row(label, values):
        return f"  {label:<34s}" + "".join(f"{v:>12s}" for v in values)

    rms = r.rms

    def fmt(value, scale, spec):
        return "inf" if not np.isfinite(value) else format(value * scale, spec)

    out += ["", "Per axle", header]
    out.append(row("static tyre load [kN]", [f"{v / 1e3:.2f}" for v in r.static_tyre_loads]))
    out.append(row("RMS dynamic tyre force [kN]", [fmt(rms[f"tyre_force_{j + 1}"], 1e-3, ".3f") for j in range(n)]))
    out.append(row("dynamic load coefficient", [fmt(v, 1, ".4f") for v in r.dlc]))
    out.append(row("lift-off probability", [_probability(p, lp) for p, lp in zip(r.lift_off_probability, r.log_lift_off_probability)]))
    out.append(row("linear model valid (DLC<=0.3)", ["yes" if ok else "NO" for ok in r.linear_model_valid]))
    out.append(row("lift-offs per km (Rice)", [("not finite" if np.isinf(v) else format(v, ".3g")) for v in r.lift_off_rate_per_km]))
    out.append(row("RMS suspension deflection [mm]", [fmt(rms[f"susp_defl_{j + 1}"], 1e3, ".2f") for j in range(n)]))
    out.append(row("RMS tyre deflection [mm]", [fmt(rms[f"tyre_defl_{j + 1}"], 1e3, ".2f") for j in range(n)]))
    out.append("")
    if "driver_acc" in rms:
        out.append(f"  RMS driver vertical acceleration   {fmt(rms['driver_acc'], 1, '.3f')} m/s^2")
        out.append(f"  RMS driver fore-aft acceleration   {fmt(rms['driver_fore_aft_acc'], 1, '.3f')} m/s^2")
    if "driver_acc_wk" in rms:
        awz, awx = rms["driver_acc_wk"], rms["driver_fore_aft_acc_wd"]
        out.append(
            f"  ISO 2631-1 weighted: a_wz (Wk) {awz:.3f}, a_wx (Wd) {awx:.3f}, "
            f"vibration total value {float(vibration_total_value(awz, awx)):.3f} m/s^2"
        )
    stretched = [str(j + 1) for j in range(n) if np.isfinite(r.dlc[j]) and r.dlc[j] > DLC_VALIDITY_LIMIT]
    if stretched:
        out.append(
            f"  note: DLC above {DLC_VALIDITY_LIMIT} on axle(s) {', '.join(stretched)}: the linear always-in-contact "
            "model is stretched there: wheel lift-off makes the tyre force non-Gaussian, so treat these numbers as indicative; "
            "vs.simulate_ensemble(vehicle, road, speed, duration, realisations, lift_off=True) gives the nonlinear answer with standard errors"
        )
    unbounded = [str(j + 1) for j in range(n) if np.isinf(r.dlc[j])]
    if unbounded:
        out.append(
            f"  note: DLC is infinite on axle(s) {', '.join(unbounded)} (their tyre force has infinite variance on this "
            "road, see below), so the Gaussian lift-off probability says nothing there (n/a)"
        )
    rates = [name for name in r.infinite_variance if name.startswith("tyre_force_rate_")]
    for name, cause in r.infinite_variance.items():
        if name not in rates:
            out.append(f"  note: {cause}")
    if rates:
        reason = r.infinite_variance[rates[0]].split("infinite variance: ", 1)[1]
        out.append(f"  note: lift-offs per km are not finite on this road: {', '.join(rates)} have infinite variance: {reason}")
    return "\n".join(out)
