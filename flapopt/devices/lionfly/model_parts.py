"""Loads shared by the LionFly models: the bimorph's drive force, the viscous damping of
a coordinate under an air model, and each hinge's bending against its allowed angle."""

from __future__ import annotations

import casadi as ca

from flapopt.devices.lionfly.schema import LionFlyConfig
from flapopt.models.common import AirModel, D31Model, ModelError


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


def viscous_damping(P: dict, coordinate: str, air_model: AirModel | None) -> ca.SX:
    """Linear viscous damping of a coordinate ('flap' or 'pitch'): the tuned air value
    for the `tuned_damping` air model, the vacuum value otherwise (see AirModel)."""
    key = "tuned_air" if air_model == "tuned_damping" else "vacuum"
    name = f"damping.{coordinate}.{key}"
    if name not in P:
        raise ModelError(f"{name}: required by air_model 'tuned_damping' (the linear air "
                         "model's tuned damping)")
    return P[name]


def bending_ratios(D: dict, deflections: dict[str, ca.SX]) -> dict[str, ca.SX]:
    """Each hinge's bending over its allowed angle (3.1), `<name>_bending_ratio`; within
    yield while |ratio| <= 1. `deflections` maps 'flexure_<H>_angle' or
    'pitch_hinge_angle' to the hinge's deflection from its unstrained state."""
    allowed = {f"flexure_{h}_angle": f"flexure.{h}.max_angle" for h in "OAB"}
    allowed["pitch_hinge_angle"] = "wing.hinge_max_angle"
    return {f"{name.removesuffix('_angle')}_bending_ratio": angle / D[allowed[name]]
            for name, angle in deflections.items()}
