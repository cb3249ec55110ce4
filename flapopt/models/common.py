"""Pieces shared by the device models: symbolic parameters and the actuator drive."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import casadi as ca

from flapopt.config import DeviceConfig
from flapopt.device import Device, derive

Environment = Literal["air", "vacuum"]
Transmission = Literal["nonlinear", "linear"]
D31Model = Literal["linear", "quadratic"]


class ModelError(ValueError):
    """A device that the requested model cannot represent."""


@dataclass(frozen=True)
class SymbolicParameters:
    """The parameter vector p of a device, its entries by name (P), and the derived
    quantities (stiffnesses, inertias, masses, ...) as free symbols c (D) together with
    their expressions c(p). Models are written in terms of P and D; keeping c free lets
    collocation evaluate c(p) once per orbit instead of once per collocation point."""

    p: ca.SX
    names: tuple[str, ...]
    P: dict
    D: dict
    derived_symbols: ca.SX
    derived_values: ca.SX


def symbolic_parameters(device: Device) -> SymbolicParameters:
    names = tuple(device.parameters)
    p = ca.SX.sym("p", len(names))
    P = {name: p[i] for i, name in enumerate(names)}
    values = derive(device.config, P)
    c = ca.SX.sym("c", len(values))
    D = {name: c[i] for i, name in enumerate(values)}
    return SymbolicParameters(p, names, P, D, c, ca.vertcat(*values.values()))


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


def bending_ratios(D: dict, deflections: dict[str, ca.SX]) -> dict[str, ca.SX]:
    """Each hinge's bending over its allowed angle (3.1), `<name>_bending_ratio`; within
    yield while |ratio| <= 1. `deflections` maps 'flexure_<H>_angle' or
    'pitch_hinge_angle' to the hinge's deflection from its unstrained state."""
    allowed = {f"flexure_{h}_angle": f"flexure.{h}.max_angle" for h in "OAB"}
    allowed["pitch_hinge_angle"] = "wing.hinge_max_angle"
    return {f"{name.removesuffix('_angle')}_bending_ratio": angle / D[allowed[name]]
            for name, angle in deflections.items()}
