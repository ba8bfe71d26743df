"""LQ active suspension with preview: the Riccati cost, the closed loop, the bound."""

import warnings

import control
import numpy as np
import pytest

import vehicle_ss as vs

ROAD = vs.paper_road()
SPEED = vs.kmh(90)
WEIGHTS = {"driver_acc_wk": 1.0, "tyre_force_2": 1e-8, "tyre_force_3": 1e-8, "susp_defl_1": 100.0, "susp_defl_2": 100.0, "susp_defl_3": 100.0}
RHO = 1e-8
ORDER = 16


def cost(response, weights=WEIGHTS, rho=RHO):
    return sum(w * response.rms[name] ** 2 for name, w in weights.items()) + rho * sum(
        response.rms[f"actuator_{j}"] ** 2 for j in (1, 2, 3)
    )


def analyse(system, truck, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vs.PadeAccuracyWarning)  # the design model's own order, on purpose
        return vs.random_response(system, ROAD, SPEED, axle_positions=truck.axle_positions,
                                  static_tyre_loads=truck.static_tyre_loads, **kwargs)


@pytest.fixture(scope="module")
def design():
    truck = vs.tractor_semitrailer()
    return truck, vs.lq_active_suspension(truck, ROAD, SPEED, WEIGHTS, RHO, pade_order=ORDER)


def test_the_closed_loop_realises_the_riccati_cost(design):
    truck, lq = design
    # The package's Pade path at the design's order is the design model
    # itself (Pade lines and filters commute): the same cost to rounding
    # of a 100-state Riccati equation (measured 2e-9).
    r = analyse(lq.closed_loop, truck, method="pade", pade_order=ORDER)
    assert cost(r) == pytest.approx(lq.cost, rel=1e-6)
    assert lq.closed_loop.input_labels == ["u1", "u2", "u3", "du1", "du2", "du3"]
    assert {"driver_acc_wk", "actuator_1", "tyre_force_3"} <= set(lq.closed_loop.output_labels)
    assert lq.controller.input_labels[-2:] == ["u1", "du1"]
    assert lq.controller.output_labels == ["actuator_1", "actuator_2", "actuator_3"]


def test_exact_delays_cost_only_the_pade_error(design):
    truck, lq = design
    exact = analyse(lq.closed_loop, truck)
    # The controller's Pade copies of the delays miss the true delays: the
    # real cost is above the design's by the Pade error (measured: +13 % at
    # order 32, +1.6 % at 64, +0.2 % at 128; order 16 here).
    assert lq.cost < cost(exact) < 1.5 * lq.cost
    higher = vs.lq_active_suspension(truck, ROAD, SPEED, WEIGHTS, RHO, pade_order=48)
    assert cost(analyse(higher.closed_loop, truck)) / higher.cost - 1 < cost(exact) / lq.cost - 1


def test_the_optimum_beats_doing_nothing_and_every_passive_change(design):
    truck, lq = design
    passive = analyse(vs.vehicle_system(truck, actuators=False), truck, method="pade", pade_order=ORDER, ride_weighting=True)
    assert lq.cost < 0.6 * sum(w * passive.rms[name] ** 2 for name, w in WEIGHTS.items())
    # A passive change dk, dc of suspension j is the actuator force
    # f_j = -(dk_j d_j + dc_j d_j'): on the same (Pade) model, with that force
    # charged the same control weight, it is one more linear controller, so
    # it cannot beat the optimum.
    plant = vs.vehicle_system(truck, actuators=True)
    rng = np.random.default_rng(7)
    measured = [f"susp_defl_{j}" for j in (1, 2, 3)] + [f"susp_defl_rate_{j}" for j in (1, 2, 3)]
    for _ in range(4):
        dk = rng.uniform(-2e5, 4e5, 3)
        dc = rng.uniform(-8e3, 5e4, 3)
        gain = control.ss([], [], [], -np.hstack([np.diag(dk), np.diag(dc)]), inputs=measured,
                          outputs=[f"actuator_{j}" for j in (1, 2, 3)])
        loop = control.interconnect([plant, gain], inputs=plant.input_labels[:6], outputs=plant.output_labels + gain.output_labels)
        changed = analyse(loop, truck, method="pade", pade_order=ORDER, ride_weighting=True)
        # The Riccati optimum is exact to ~1e-9: a margin of 1e-6.
        assert lq.cost <= cost(changed) * (1 + 1e-6), (dk, dc)


def test_bad_designs_are_named():
    truck = vs.tractor_semitrailer()
    with pytest.raises(ValueError, match="FirstOrderRoad's road velocity has a white-noise term"):
        vs.lq_active_suspension(truck, vs.FirstOrderRoad(vs.iso8608("C")), SPEED, WEIGHTS, RHO)
    with pytest.raises(ValueError, match="control_weight must be positive"):
        vs.lq_active_suspension(truck, ROAD, SPEED, WEIGHTS, 0.0)
    with pytest.raises(ValueError, match="weights names unknown output 'comfort'"):
        vs.lq_active_suspension(truck, ROAD, SPEED, {"comfort": 1.0}, RHO)
    with pytest.raises(ValueError, match=r"weights\['driver_acc_wk'\] must be positive"):
        vs.lq_active_suspension(truck, ROAD, SPEED, {"driver_acc_wk": -1.0}, RHO)
    with pytest.raises(ValueError, match="pade_order must be a whole number >= 1"):
        vs.lq_active_suspension(truck, ROAD, SPEED, WEIGHTS, RHO, pade_order=0)


def test_a_rational_road_gets_a_controller_on_its_filter_states():
    truck = vs.tractor_semitrailer()
    road = vs.fit_road(vs.paper_road(), poles=3, relative_degree=2)
    lq = vs.lq_active_suspension(truck, road, SPEED, {"driver_acc_wk": 1.0, "susp_defl_2": 100.0}, RHO, pade_order=8)
    assert lq.closed_loop is None and lq.cost > 0
    assert lq.controller.input_labels[-3:] == ["road_1", "road_2", "road_3"]
