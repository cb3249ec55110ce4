"""Pieces shared by the device models: symbolic parameters and the actuator drive."""

from __future__ import annotations

from typing import Literal

import casadi as ca

from flapopt.config import DeviceConfig
from flapopt.device import Device, derive

Environment = Literal["air", "vacuum"]
Transmission = Literal["nonlinear", "linear"]
D31Model = Literal["linear", "quadratic"]


class ModelError(ValueError):
    """A device that the requested model cannot represent."""


def symbolic_parameters(device: Device) -> tuple[ca.SX, tuple[str, ...], dict, dict]:
    """An SX parameter vector for every device parameter, the mapping name -> symbol, and
    the derived quantities as expressions of it."""
    names = tuple(device.parameters)
    p = ca.SX.sym("p", len(names))
    symbols = {name: p[i] for i, name in enumerate(names)}
    return p, names, symbols, derive(device.config, symbols)


def actuator_force(
    cfg: DeviceConfig, P: dict, D: dict, voltage: ca.SX, d31_model: D31Model
) -> ca.SX:
    """Blocking force G_act V of (3.5)/(4.8), with the field-dependent d31 of (3.26) when
    `d31_model` is 'quadratic': |d31(E)| = |d31| + alpha E^2, E = V / t_p."""
    force = D["actuator.force_gain"] * voltage
    if d31_model == "quadratic":
        field = voltage / P["actuator.piezo_thickness"]
        force = force * (1 + P["actuator.d31_field_coefficient"] * field**2 / ca.fabs(
            P["actuator.d31"]))
    return force


def damping(P: dict, coordinate: str, environment: Environment) -> ca.SX:
    """Linear viscous damping of a coordinate ('flap' or 'pitch') in an environment."""
    return P[f"damping.{coordinate}.{environment}"]
