"""The LionFly bimorph's drive force, shared by its models."""

from __future__ import annotations

import casadi as ca

from flapopt.devices.lionfly.schema import LionFlyConfig
from flapopt.models.common import D31Model


def actuator_force(
    cfg: LionFlyConfig, P: dict, D: dict, voltage: ca.SX, d31_model: D31Model
) -> ca.SX:
    """Blocking force G_act V of (3.5)/(4.8), with the field-dependent d31 of (3.26) when
    `d31_model` is 'quadratic': |d31(E)| = |d31| + alpha E^2, E = V / t_p."""
    force = D["actuator.force_gain"] * voltage
    if d31_model == "quadratic":
        field = voltage / P["actuator.piezo_thickness"]
        force = force * (1 + P["actuator.d31_field_coefficient"] * field**2 / ca.fabs(
            P["actuator.d31"]))
    return force
