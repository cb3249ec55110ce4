"""A lumped test device kind: a forced Duffing oscillator with linear and quadratic
damping, J phi'' + c phi' + c2 phi'|phi'| + k phi + k3 phi^3 = b V, described by a device
file and built through the same registry, energies and virtual work as every device:

T = 1/2 J phi'^2,  U = 1/2 k phi^2 + 1/4 k3 phi^4,  dW = (b V - c phi' - c2 phi'|phi'|) dphi.

Its 'lift' is the power the dampers dissipate, c phi'^2 + c2 |phi'|^3 (a lift-like output
with a closed-form mean in the linear limit)."""

from __future__ import annotations

from typing import Annotated, Literal

import casadi as ca

from flapopt.devices.registry import DeviceKind, kinds, register
from flapopt.models.common import symbolic_parameters
from flapopt.models.lagrangian import lagrangian_model
from flapopt.outputs import ANGLE, MICRONEWTON, MICROWATT
from flapopt.schema import DeviceBase, Inertia, Mass, quantity

Stiffness = Annotated[float, quantity("N*m/rad", "a rotational stiffness", "50 uN*m/rad",
                                      positive=True)]
CubicStiffness = Annotated[float, quantity("N*m/rad^3", "a cubic stiffness", "150 uN*m/rad^3")]
Damping = Annotated[float, quantity("N*m*s/rad", "a rotational damping", "4 nN*m*s", positive=True)]
QuadraticDamping = Annotated[float, quantity("N*m*s^2/rad^2", "a quadratic damping", "0 N*m*s^2")]
Gain = Annotated[float, quantity("N*m/V", "a torque per volt", "3 uN*m/V", positive=True)]


class DuffingConfig(DeviceBase):
    model: Literal["duffing"]
    inertia: Inertia
    stiffness: Stiffness
    cubic_stiffness: CubicStiffness = 0.0
    damping: Damping
    quadratic_damping: QuadraticDamping = 0.0
    gain: Gain
    mass: Mass


def derive(cfg: DuffingConfig, p) -> dict:
    return {"mass.total": p["mass"], "weight": p["mass"] * p["environment.gravity"]}


#: its outputs' units ('lift', the dissipated power, is reported as the lift is)
UNITS = {"phi": ANGLE, "lift": MICRONEWTON, "input_power": MICROWATT}


def build(device, environment, kinematics, d31_model, air_model):
    params = symbolic_parameters(device)
    P = params.P
    q, qd, V = ca.SX.sym("q", 1), ca.SX.sym("qd", 1), ca.SX.sym("V")
    phi, rate = q[0], qd[0]
    kinetic = 0.5 * P["inertia"] * rate**2
    potential = 0.5 * P["stiffness"] * phi**2 + 0.25 * P["cubic_stiffness"] * phi**4
    force = P["gain"] * V - P["damping"] * rate - P["quadratic_damping"] * rate * ca.fabs(rate)
    dissipated = P["damping"] * rate**2 + P["quadratic_damping"] * ca.fabs(rate) ** 3
    return lagrangian_model(
        "duffing", ("phi",), (0.1,), q, qd, V, params, kinetic=kinetic, potential=potential,
        generalized_force=force,
        outputs={"phi": phi, "lift": dissipated, "input_power": P["gain"] * V * rate},
        reference=ca.SX.zeros(1), output_units=UNITS)


DUFFING = kinds().get("duffing") or register(DeviceKind(
    name="duffing", family="tests", description="forced Duffing oscillator (tests)",
    schema=DuffingConfig, derive=derive, derived_units={}, build_model=build,
    capabilities=frozenset({"lift"})))
