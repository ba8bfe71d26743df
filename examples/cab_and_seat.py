"""The driver's ride in a tractor-semitrailer with a suspended cab and a suspended seat (issue 24, item 5).

Three questions on Table 1's loaded tractor-semitrailer with the cab preset
(``vs.tractor_semitrailer("loaded", cab=True)``, docs/model.md section 19):

1. Where does the driver's vibration come from? The Wk-weighted vertical
   acceleration (ISO 2631-1) at three stages of the path: the frame point
   under the seat, the cab floor under the seat (after the cab mounts) and
   the seat surface (after the seat suspension), with the fore-aft (Wd) and
   cab pitch (We) axes and the comfort total value at the seat.
2. How do a softer cab suspension and a softer seat change the daily
   exposure (Directive 2002/44/EC) over a working day of three legs?
3. Which seat damping minimises the seat's Wk-weighted acceleration while
   the end-stop probability ``2 Phi(-travel / sigma_defl)`` stays below 1 %
   on the roughest leg?

Run ``python examples/cab_and_seat.py``.
"""

import numpy as np

import vehicle_ss as vs
from vehicle_ss.parts import PARTS
from vehicle_ss.presets import TractorSemitrailerCabParameters

# A working day: motorway, main road, a poor access road (ISO 8608 classes A, B, C).
MISSION = vs.Mission(
    [
        vs.Leg(vs.BandLimitedRoad(vs.iso8608("A")), vs.kmh(85), duration=5.0 * 3600),
        vs.Leg(vs.BandLimitedRoad(vs.iso8608("B")), vs.kmh(70), duration=2.0 * 3600),
        vs.Leg(vs.BandLimitedRoad(vs.iso8608("C")), vs.kmh(50), duration=1.0 * 3600),
    ]
)
ROUGHEST = MISSION.legs[-1]
END_STOP_LIMIT = 0.01  # the end-stop probability the seat damping must keep below


def with_frame_point(parameters):
    """The cab vehicle with its DriverSeat point moved to the frame directly under the seat.

    Then ``driver_acc`` is the frame's vertical acceleration under the seat,
    ``seat_floor_acc`` the cab floor's and ``seat_acc`` the seat surface's:
    the three stages in one response.
    """
    parts = parameters.describe(parameters, PARTS)
    frame = next(b for b in parts["bodies"] if b.name == "tractor")
    # The seat's position along the tractor: the cab body's CG (found from the
    # mounts, which give the same point in both bodies' coordinates) plus its x.
    mount = parts["mounts"][0]
    x_on_frame = mount.lower_x - mount.upper_x + parts["seat"].x
    parts["driver_seat"] = vs.DriverSeat(frame.name, x_on_frame, parts["seat"].height)
    return vs.build_vehicle(**parts, name="cab preset, frame point")


def stages(vehicle, leg):
    """Wk at the frame point, the cab floor and the seat surface, and the seat's comfort, on one leg."""
    r = vs.random_response(vehicle, leg.road, leg.speed, ride_weighting=True)
    return r, vs.seat_comfort(r)


def main():
    parameters = TractorSemitrailerCabParameters.load_case("loaded")
    vehicle = with_frame_point(parameters)

    print("1. Where the driver's vibration comes from (Wk-weighted RMS vertical acceleration, m/s^2)")
    print(f"{'leg':<24}{'frame':>8}{'cab floor':>11}{'seat':>8}{'SEAT':>7}{'a_wx':>8}{'pitch We':>10}{'total':>8}")
    for leg, name in zip(MISSION.legs, ("class A, 85 km/h", "class B, 70 km/h", "class C, 50 km/h")):
        r, comfort = stages(vehicle, leg)
        rms = r.rms
        print(
            f"{name:<24}{rms['driver_acc_wk']:>8.3f}{rms['seat_floor_acc_wk']:>11.3f}{rms['seat_acc_wk']:>8.3f}"
            f"{r.seat_value:>7.2f}{comfort.weighted_fore_aft:>8.3f}{comfort.weighted_pitch:>10.3f}"
            f"{comfort.vibration_total_value:>8.3f}"
        )
    print("   (pitch We in rad/s^2; total: ISO 2631-1 comfort total value, k = 1, 1, 0.4 m/rad; SEAT = seat/floor)")

    print("\n2. Daily exposure over the mission (5 h class A, 2 h class B, 1 h class C)")
    base = parameters.build()
    variants = {
        "as built": base,
        "softer cab (mounts / 2)": base.with_parameters(
            kmf=parameters.kmf / 2,
            kmr=parameters.kmr / 2,
            cmf=parameters.cmf / np.sqrt(2),
            cmr=parameters.cmr / np.sqrt(2),
        ),
        "softer seat (ks / 2)": base.with_parameters(ks=parameters.ks / 2, cs=parameters.cs / np.sqrt(2)),
        "both": base.with_parameters(
            kmf=parameters.kmf / 2,
            kmr=parameters.kmr / 2,
            cmf=parameters.cmf / np.sqrt(2),
            cmr=parameters.cmr / np.sqrt(2),
            ks=parameters.ks / 2,
            cs=parameters.cs / np.sqrt(2),
        ),
    }
    print(f"{'variant':<26}{'A(8) m/s^2':>11}{'axis':>6}{'VDV m/s^1.75':>14}{'h to action':>13}{'end stop C':>12}")
    for name, v in variants.items():
        exposure = vs.daily_exposure(MISSION, vehicle=v)
        r = vs.random_response(v, ROUGHEST.road, ROUGHEST.speed)
        end_stop = vs.travel_exceedance_probability(r.rms["seat_defl"], v.seat.travel)
        print(
            f"{name:<26}{exposure.a8:>11.3f}{exposure.governing_axis:>6}{exposure.vdv:>14.2f}"
            f"{exposure.hours_to_a8_action:>13.1f}{end_stop:>12.2e}"
        )
    print("   (damping scaled by 1/sqrt(2) with the stiffness halved: the same damping ratio)")

    print(f"\n3. Seat damping against seat_acc_wk on the roughest leg, end stops below {END_STOP_LIMIT:.0%}")
    dampings = np.linspace(150.0, 2400.0, 16)
    sweep = vs.sweep(base, ROUGHEST.road, ROUGHEST.speed, ride_weighting=True, cs=list(dampings))
    awz = np.asarray(sweep.rms["seat_acc_wk"])
    probability = vs.travel_exceedance_probability(np.asarray(sweep.rms["seat_defl"]), base.seat.travel)
    allowed = probability < END_STOP_LIMIT
    print(f"{'cs N s/m':>10}{'seat_acc_wk':>13}{'P(end stop)':>13}")
    for c, a, p in zip(dampings, awz, probability):
        print(f"{c:>10.0f}{a:>13.4f}{p:>13.2e}{'' if p < END_STOP_LIMIT else '  over the limit'}")
    if not np.any(allowed):
        print("   no damping in the sweep keeps the end stops below the limit")
        return
    best = int(np.flatnonzero(allowed)[np.argmin(awz[allowed])])
    print(
        f"   best: cs = {dampings[best]:.0f} N s/m, seat_acc_wk = {awz[best]:.4f} m/s^2, "
        f"P(end stop) = {probability[best]:.2e} (as built: cs = {parameters.cs:.0f} N s/m)"
    )
    if best in (0, dampings.size - 1):
        print("   (at the end of the sweep: the optimum may lie beyond it)")
    binding = not allowed[best - 1] if best > 0 else False
    print(
        "   the end-stop limit "
        + ("binds: less damping would lower seat_acc_wk" if binding else "does not bind: the optimum is interior")
    )


if __name__ == "__main__":
    main()
