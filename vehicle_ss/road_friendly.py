"""Is the suspension road friendly? Directive 96/53/EC Annex II and VSB 11 (2004) against the bounce test.

:func:`road_friendliness` runs the virtual bounce test (:func:`~vehicle_ss.bounce_test`)
on every axle, with and without its dampers, and holds the results against
two rule sets, each criterion a row with its limit, value and verdict:

* Directive 96/53/EC Annex II (as amended), for the driving axles of motor
  vehicles ("as we read it", docs/model.md section 17): hydraulic dampers
  on each axle (point 2.2), mean damping ratio ``D`` more than 20 % of
  critical (point 2.3), ``D_r`` with the dampers removed at most 50 % of
  ``D`` (point 2.4), the sprung mass's frequency at most 2.0 Hz (point 2.5).
* Vehicle Standards Bulletin 11, Certification of Road-Friendly Suspension
  Systems (Australia, Department of Transport and Regional Services, Revision
  2, July 2004), Appendix 1 (Performance Standard for Road-Friendly
  Suspensions), for any axle or axle group: static load sharing within 5 %
  between any two axles of a group, the sprung mass's frequency at most 2.0
  Hz, damping at least 20 % of critical, friction at most 50 % of the total
  damping.

On a stated road and speed the verdict also gives each axle's DLC, lift-off
probability and fourth-power road damage (:func:`~vehicle_ss.random_response`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._arguments import check_vehicle_and_road
from ._immutable import FrozenMapping, ReadOnlyArrays, read_only
from .bounce import PROCEDURES, bounce_test
from .groups import hydraulic_damping, static_load_sharing_spread

__all__ = ["EU_RULE", "VSB11_RULE", "Criterion", "RoadFriendliness", "road_friendliness"]

EU_RULE = "96/53/EC Annex II"
"""The EU rule's name in :attr:`Criterion.rule` (point numbers follow it)."""

VSB11_RULE = "VSB 11 (2004) App. 1"
"""The Australian rule's name in :attr:`Criterion.rule`."""

FREQUENCY_LIMIT = 2.0
"""Hz: the sprung mass's free-oscillation frequency may not exceed it (Annex II point 2.5; VSB 11 Appendix 1)."""

DAMPING_LIMIT = 0.20
"""Fraction of critical damping the damping ratio must exceed (Annex II point 2.3: "more than 20 %") or reach
(VSB 11 Appendix 1: "no less than 20 %")."""

UNDAMPED_SHARE_LIMIT = 0.50
"""``D_r / D`` at most this (Annex II point 2.4); VSB 11 Appendix 1's friction share of the total damping too."""

LOAD_SHARING_LIMIT = 0.05
"""VSB 11 Appendix 1: static loads of any two axles of a group within 5 % of each other."""


@dataclass(frozen=True)
class Criterion:
    """One row of the verdict.

    Attributes
    ----------
    rule : str
        :data:`EU_RULE` or :data:`VSB11_RULE` with its point.
    part : str
        ``"axle_j"``, ``"group_g"`` for a rule about a load-sharing group
        (``"vehicle"`` where the vehicle has none).
    quantity : str
        What is judged.
    unit : str
        Its unit ("" for a ratio).
    relation : str
        ``"<="``, ``"<"``, ``">"`` or ``">="``: ``value relation limit`` passes.
    limit : float
    value : float or None
        None where it could not be measured or the rule has nothing to judge.
    passed : bool or None
        None where the rule does not apply (the EU rule on an axle that is not
        driven, load sharing without groups).
    note : str
        Why a value is None or a rule does not apply.
    """

    rule: str
    part: str
    quantity: str
    unit: str
    relation: str
    limit: float
    value: float | None
    passed: bool | None
    note: str = ""


_RELATIONS = {
    "<=": lambda a, b: a <= b,
    "<": lambda a, b: a < b,
    ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b,
}


def _row(rule, part, quantity, unit, relation, limit, value, applies=True, note=""):
    if not applies:
        return Criterion(rule, part, quantity, unit, relation, limit, value, None, note)
    if value is None:
        # A decay that cannot be evaluated has not shown compliance.
        return Criterion(rule, part, quantity, unit, relation, limit, None, False, note)
    return Criterion(
        rule, part, quantity, unit, relation, limit, float(value), bool(_RELATIONS[relation](value, limit))
    )


@dataclass(frozen=True, eq=False)
class RoadFriendliness(ReadOnlyArrays):
    """The road-friendliness verdict of a vehicle (:func:`road_friendliness`).

    Attributes
    ----------
    procedure : str
        The bounce-test procedure used.
    tests : tuple of BounceTest
        One per axle.
    frequency, damping_ratio, damping_ratio_without_dampers : tuple of float or None
        Per axle, from the bounce test (Hz; fractions of critical).
    friction_share : tuple of float or None
        Per axle, ``D_r / D``: the share of the damping left with the
        dampers removed (friction, and the tyres' small damping), from the
        bounce test with and without dampers.
    driven : tuple of bool
        Which axles are driving axles.
    speed : float or None
        m/s of the road statistics.
    dlc, lift_off_probability, road_damage : ndarray or None
        Per axle on the stated road and speed (road damage: the fourth-power
        ``E[max(P + F, 0)^4] / P^4``); None without a road.
    criteria : tuple of Criterion
    passed : bool
        True when every row that applies passed.
    load_sharing : Mapping[str, ndarray]
        ``group_g`` -> the static load-sharing coefficient of each of its
        axles, ``n P_i / sum_j P_j`` (docs/model.md section 19; empty
        without groups).
    dynamic_load_sharing : Mapping[str, ndarray] or None
        ``group_g`` -> the RMS deviation of each axle's dynamic
        load-sharing coefficient from the static one on the stated road and
        speed (linearised, docs/model.md section 19); None without a road.
    """

    procedure: str
    tests: tuple
    frequency: tuple
    damping_ratio: tuple
    damping_ratio_without_dampers: tuple
    friction_share: tuple
    driven: tuple
    speed: float | None
    dlc: np.ndarray | None
    lift_off_probability: np.ndarray | None
    road_damage: np.ndarray | None
    criteria: tuple
    load_sharing: object = None
    dynamic_load_sharing: object = None

    @property
    def passed(self):
        """True when every criterion that applies passed."""
        return all(row.passed for row in self.criteria if row.passed is not None)

    def table(self):
        """The criteria as a text table, one row each.

        Returns
        -------
        str
        """
        lines = [f"{'rule':<26} {'part':<8} {'quantity':<34} {'limit':>12} {'value':>10}  verdict"]
        for row in self.criteria:
            value = "-" if row.value is None else f"{row.value:.4g}"
            verdict = "n/a" if row.passed is None else ("pass" if row.passed else "FAIL")
            unit = f" {row.unit}" if row.unit else ""
            limit = f"{row.relation} {row.limit:g}{unit}"
            note = f"  ({row.note})" if row.note else ""
            lines.append(f"{row.rule:<26} {row.part:<8} {row.quantity:<34} {limit:>12} {value:>10}  {verdict}{note}")
        lines.append(f"road friendly: {'yes' if self.passed else 'no'}")
        return "\n".join(lines)


def _ratio(numerator, denominator):
    if numerator is None or denominator is None or not denominator > 0.0:
        return None
    return numerator / denominator


def _criteria(vehicle, tests):
    rows = []
    for j, (axle, test) in enumerate(zip(vehicle.axles, tests)):
        part = f"axle_{j + 1}"
        share = _ratio(test.damping_ratio_without_dampers, test.damping_ratio)
        eu = axle.driven
        eu_note = "" if eu else "not a driving axle"
        unmeasured = test.decay.note or test.decay_without_dampers.note
        rows += [
            _row(
                f"{EU_RULE} 2.2",
                part,
                "hydraulic damper fitted",
                "N s/m",
                ">",
                0.0,
                hydraulic_damping(vehicle, j),  # a walking beam's damper counts for its axles
                eu,
                eu_note,
            ),
            _row(
                f"{EU_RULE} 2.3",
                part,
                "mean damping ratio D",
                "",
                ">",
                DAMPING_LIMIT,
                test.damping_ratio,
                eu,
                eu_note or test.decay.note,
            ),
            _row(
                f"{EU_RULE} 2.4",
                part,
                "D_r / D (dampers removed)",
                "",
                "<=",
                UNDAMPED_SHARE_LIMIT,
                share,
                eu,
                eu_note or unmeasured,
            ),
            _row(
                f"{EU_RULE} 2.5",
                part,
                "frequency F",
                "Hz",
                "<=",
                FREQUENCY_LIMIT,
                test.frequency,
                eu,
                eu_note or test.decay.note,
            ),
            _row(
                f"{VSB11_RULE}", part, "frequency f", "Hz", "<=", FREQUENCY_LIMIT, test.frequency, note=test.decay.note
            ),
            _row(
                f"{VSB11_RULE}",
                part,
                "damping ratio",
                "",
                ">=",
                DAMPING_LIMIT,
                test.damping_ratio,
                note=test.decay.note,
            ),
            _row(
                f"{VSB11_RULE}",
                part,
                "friction share of damping",
                "",
                "<=",
                UNDAMPED_SHARE_LIMIT,
                share,
                note=unmeasured,
            ),
        ]
    spreads = static_load_sharing_spread(vehicle)  # docs/model.md section 21: one row per group
    for group, spread in spreads.items():
        rows.append(
            _row(f"{VSB11_RULE}", group, "static load sharing, any two axles", "", "<=", LOAD_SHARING_LIMIT, spread)
        )
    if not spreads:
        rows.append(
            _row(
                f"{VSB11_RULE}",
                "vehicle",
                "static load sharing, any two axles",
                "",
                "<=",
                LOAD_SHARING_LIMIT,
                None,
                applies=False,
                note="no load-sharing axle groups (independent axles)",
            )
        )
    return tuple(rows)


def road_friendliness(
    vehicle, road=None, speed=None, procedure="step", suspension_friction=None, friction_velocity=0.01, bump_stop=None
):
    """The road-friendliness verdict: the bounce test of every axle against Annex II and VSB 11.

    The vehicle as given is taken to be at its maximum load (Annex II point
    2.1).

    Parameters
    ----------
    vehicle : Vehicle
    road : road model, optional
        With ``speed``: the road for each axle's DLC, lift-off probability and
        road damage.
    speed : float, optional
        m/s, with ``road``.
    procedure : {"step", "pull_down", "drop"}
        The bounce test (Annex II point 4(a)-(c)).
    suspension_friction : float or sequence of float, optional
        Coulomb friction force of each suspension, N (default: the axles').
    friction_velocity : float
        m/s, the friction's smoothing in the bounce test.
    bump_stop : float or sequence of float, optional
        Suspension travel each way before the stops, m.

    Returns
    -------
    RoadFriendliness
    """
    check_vehicle_and_road(vehicle)
    if procedure not in PROCEDURES:
        raise ValueError(f"procedure must be one of {PROCEDURES} (Annex II point 4(a)-(c)), got {procedure!r}")
    if (road is None) != (speed is None):
        raise ValueError("road and speed go together: give both (the road statistics at that speed, m/s) or neither")
    tests = tuple(
        bounce_test(vehicle, f"axle_{j + 1}", procedure, suspension_friction, friction_velocity, bump_stop)
        for j in range(vehicle.n_axles)
    )
    dlc = lift_off = damage = dynamic = None
    if road is not None:
        from .covariance import quiet_response  # the verdict states what is infinite; it does not warn

        response = quiet_response(vehicle, road, speed, suspension_friction=suspension_friction)
        dlc = read_only(np.asarray(response.dlc, dtype=float))
        lift_off = read_only(np.asarray(response.lift_off_probability, dtype=float))
        damage = read_only(response.road_damage(4.0))
        speed = float(speed)
        dynamic = FrozenMapping(
            {
                name: read_only(np.array([response.rms[f"{name}_load_sharing_{i + 1}"] for i in members]))
                for name, _, members in vehicle.mechanics.groups
            }
        )
    return RoadFriendliness(
        procedure=procedure,
        tests=tests,
        frequency=tuple(t.frequency for t in tests),
        damping_ratio=tuple(t.damping_ratio for t in tests),
        damping_ratio_without_dampers=tuple(t.damping_ratio_without_dampers for t in tests),
        friction_share=tuple(_ratio(t.damping_ratio_without_dampers, t.damping_ratio) for t in tests),
        driven=tuple(axle.driven for axle in vehicle.axles),
        speed=speed,
        dlc=dlc,
        lift_off_probability=lift_off,
        road_damage=damage,
        criteria=_criteria(vehicle, tests),
        load_sharing=vehicle.load_sharing,
        dynamic_load_sharing=dynamic,
    )
