"""How far is passive suspension design from the best any linear controller can do?

The loaded Table 1 truck on the paper's road at 90 km/h, every design held to
a suspension-travel budget (RMS deflection of every suspension at most
BUDGET). Comfort is the ISO 2631-1 Wk-weighted driver acceleration, road
holding the worst axle's DLC. Compared:

- the passive Pareto front over the three suspension dampers
  (``vs.pareto_front``);
- an ideal (active) skyhook on every suspension, ``f_j = -c (body point
  velocity)``, for a range of ``c``;
- an ideal groundhook on the trailer axle, ``f_3 = c_g (axle 3 velocity)``
  (a force that damps the axle's own motion), for a range of ``c_g``;
- the LQ optimum with road preview (``vs.lq_active_suspension``) over a range
  of weights on the tyre forces: the bound for linear control.

Ideal means the actuator makes any force asked of it (active, not clipped
semi-active control, which is nonlinear). Every design is evaluated with
the exact wheelbase delays. Prints the curves and the ratio of best-passive
to optimal-active weighted driver acceleration at equal worst-axle DLC.

Run: python examples/active_suspension.py [--plots DIR] [--quick]
"""

import argparse
import pathlib
import warnings

import control
import numpy as np

import vehicle_ss as vs

ROAD = vs.paper_road()
SPEED = vs.kmh(90)
BUDGET = 0.0135  # m, RMS suspension deflection allowed on every axle
TRAVEL = {f"susp_defl_{j}": BUDGET for j in (1, 2, 3)}


def measures(response):
    return response.rms["driver_acc_wk"], float(np.max(response.dlc)), max(response.rms[k] for k in TRAVEL)


def closed_loop(truck, gains, sensed):
    plant = vs.vehicle_system(truck, actuators=True)
    law = control.ss([], [], [], gains, inputs=sensed, outputs=[f"actuator_{j}" for j in (1, 2, 3)])
    return control.interconnect([plant, law], inputs=plant.input_labels[:6], outputs=plant.output_labels + law.output_labels)


def analyse(system, truck):
    return vs.random_response(system, ROAD, SPEED, axle_positions=truck.axle_positions,
                              static_tyre_loads=truck.static_tyre_loads, ride_weighting=True)


def skyhook(truck, values):
    sensed = [f"susp_defl_rate_{j}" for j in (1, 2, 3)] + [f"axle_{j}_rate" for j in (1, 2, 3)]
    return [(c, measures(analyse(closed_loop(truck, np.hstack([-c * np.eye(3)] * 2), sensed), truck))) for c in values]


def groundhook(truck, values):
    sensed = [f"axle_{j}_rate" for j in (1, 2, 3)]
    return [(c, measures(analyse(closed_loop(truck, np.diag([0.0, 0.0, c]), sensed), truck))) for c in values]


def lq_family(truck, tyre_weights, order):
    points = []
    for q in tyre_weights:
        weights = {"driver_acc_wk": 1.0, **{f"tyre_force_{j}": q for j in (1, 2, 3)}, **{k: 3e3 for k in TRAVEL}}
        lq = vs.lq_active_suspension(truck, ROAD, SPEED, weights, 1e-9, pade_order=order)
        response = analyse(lq.closed_loop, truck)
        force = max(response.rms[f"actuator_{j}"] for j in (1, 2, 3))
        points.append((q, measures(response), lq.cost, force))
    return points


def passive_front(truck, points):
    grid = {name: np.geomspace(6e3, 1.2e5, points) for name in ("c1", "c2", "c3")}
    return vs.pareto_front(truck, ROAD, SPEED, grid, comfort="driver_acc_wk", road_holding="max_dlc", limits=TRAVEL)


def ratio_at_equal_dlc(front, active):
    """Passive over active comfort where both curves reach the same worst DLC."""
    ok = [(dlc, acc) for acc, dlc, travel in active if travel <= BUDGET * (1 + 1e-9)]
    if len(ok) < 2:
        return np.array([]), np.array([])
    dlc, acc = np.array(sorted(ok)).T
    inside = (front.road_holding >= dlc.min()) & (front.road_holding <= dlc.max())
    return front.road_holding[inside], front.comfort[inside] / np.interp(front.road_holding[inside], dlc, acc)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plots", metavar="DIR", help="write the trade-off figure into DIR")
    parser.add_argument("--quick", action="store_true", help="coarse grids and a low Pade order (seconds)")
    args = parser.parse_args()
    truck = vs.tractor_semitrailer()
    order = 16 if args.quick else 64
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.InfiniteVarianceWarning)
        front = passive_front(truck, 5 if args.quick else 12)
        sky = skyhook(truck, np.geomspace(5e3, 8e4, 3 if args.quick else 8))
        ground = groundhook(truck, np.geomspace(5e3, 8e4, 3 if args.quick else 8))
        lq = lq_family(truck, np.geomspace(1e-10, 1e-6, 3 if args.quick else 9), order)
    base = measures(analyse(vs.vehicle_system(truck), truck))
    print(f"loaded truck, paper road, 90 km/h; suspension travel budget {BUDGET * 1e3:.1f} mm RMS on every axle")
    print(f"Table 1 design: a_wk {base[0]:.3f} m/s^2, worst DLC {base[1]:.3f}, travel {base[2] * 1e3:.1f} mm")
    print(f"\npassive Pareto front (c1, c2, c3 grid), {len(front.comfort)} points:")
    for acc, dlc, d in zip(front.comfort, front.road_holding, front.designs):
        print(f"  a_wk {acc:6.3f}  worst DLC {dlc:6.3f}  c = " + ", ".join(f"{d[k] / 1e3:5.1f}" for k in ("c1", "c2", "c3")) + " kN s/m")
    for title, rows, unit in (("skyhook on every suspension, c", sky, "kN s/m"), ("groundhook on the trailer axle, c_g", ground, "kN s/m")):
        print(f"\n{title}:")
        for c, (acc, dlc, travel) in rows:
            print(f"  {c / 1e3:6.1f} {unit}: a_wk {acc:6.3f}  worst DLC {dlc:6.3f}  travel {travel * 1e3:5.1f} mm")
    print(f"\nLQ optimum with preview (Pade order {order}), weight q on each tyre force variance:")
    for q, (acc, dlc, travel), predicted, force in lq:
        print(f"  q {q:7.1e}: a_wk {acc:6.3f}  worst DLC {dlc:6.3f}  travel {travel * 1e3:5.1f} mm  "
              f"largest actuator force {force / 1e3:5.1f} kN RMS  (Riccati cost {predicted:.4g})")
    dlc, ratio = ratio_at_equal_dlc(front, [m for _, m, _, _ in lq])
    if ratio.size:
        print(f"\nbest passive / optimal active a_wk at equal worst DLC: {ratio.min():.2f} to {ratio.max():.2f} "
              f"(DLC {dlc.min():.3f} to {dlc.max():.3f}), median {np.median(ratio):.2f}")
    if args.plots:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        vs.plot_pareto(front, ax=ax)
        for label, rows, style in (("skyhook", [m for _, m in sky], "s--"), ("groundhook (axle 3)", [m for _, m in ground], "^--"),
                                   ("LQ with preview", [m for _, m, _, _ in lq], "o-")):
            ax.plot([r[0] for r in rows], [r[1] for r in rows], style, label=label)
        ax.plot(base[0], base[1], "k*", markersize=10, label="Table 1")
        ax.set(xlabel="Wk-weighted driver acceleration [m/s^2]", ylabel="worst-axle DLC [-]",
               title=f"Passive front and active control, travel <= {BUDGET * 1e3:.1f} mm RMS")
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = pathlib.Path(args.plots) / "active_suspension.png"
        fig.savefig(path, dpi=120)
        print(f"\nfigure: {path}")


if __name__ == "__main__":
    main()
