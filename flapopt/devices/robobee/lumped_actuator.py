"""A lumped actuator: stiffness k_a, effective moving mass m_a and blocking force per volt
G at its tip, the part's mass for the weight, as published for RoboBee-class bimorphs
(e.g. Steinmeyer et al. 2019, Table I) instead of the layer stack of (3.5)-(3.7)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Literal

import casadi as ca

from flapopt.mathops import Scalar
from flapopt.models.common import D31Model, ModelError
from flapopt.schema import (
    LinearDamping,
    LinearStiffness,
    Mass,
    StrictModel,
    Voltage,
    quantity,
)

ForceGain = Annotated[float, quantity("N/V", "a blocking force per volt", "61 uN/V", positive=True)]


class LumpedActuator(StrictModel):
    """k_a, m_a and G at the actuator tip; the part's mass; its rated voltage."""

    kind: Literal["lumped"] = "lumped"
    """Selects the lumped actuator (the only kind)."""
    stiffness: LinearStiffness
    effective_mass: Mass
    force_gain: ForceGain
    mass: Mass
    damping: LinearDamping = 0.0
    rated_voltage: Voltage | None = None


def derive(p: Mapping[str, Scalar]) -> dict[str, Scalar]:
    """The actuator quantities the models use, under the names of the bimorph's."""
    return {"actuator.stiffness": p["actuator.stiffness"],
            "actuator.force_gain": p["actuator.force_gain"],
            "actuator.free_displacement_gain": p["actuator.force_gain"]
            / p["actuator.stiffness"],
            "actuator.equivalent_mass": p["actuator.effective_mass"]}


def blocking_force(D: dict, voltage: ca.SX, d31_model: D31Model) -> ca.SX:
    """G V; the field-dependent d31 of (3.26) needs the layer stack, which a lumped
    actuator does not describe."""
    if d31_model != "linear":
        raise ModelError("a lumped actuator has a linear gain: use d31_model: linear")
    return D["actuator.force_gain"] * voltage
