"""A constant-ratio transmission: phi = T x (a RoboBee-class four-bar described by its
lumped transmission ratio T and flap stiffness k_t, e.g. Steinmeyer et al. 2019,
Table I). The flap angle and the actuator displacement are measured from the rest
position, where actuator and transmission are unstrained.

U_train(phi) = 1/2 k_t phi^2 + 1/2 k_a x(phi)^2,   x(phi) = phi / T.
The kinematics are linear, so 'exact' and 'linearised' are the same."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Literal

import casadi as ca

from flapopt.mathops import Scalar
from flapopt.schema import MassOrZero, StrictModel, quantity

TransmissionRatio = Annotated[float, quantity("rad/m", "a transmission ratio", "2666 rad/m",
                                              positive=True)]
FlapStiffness = Annotated[float, quantity("N*m/rad", "a rotational stiffness", "28.2 uN*m/rad",
                                          positive=True)]


class RatioTransmission(StrictModel):
    """phi = T x, with the flap stiffness k_t of the transmission's own hinges."""

    kind: Literal["ratio"]
    """Selects the constant-ratio transmission."""
    ratio: TransmissionRatio
    flap_stiffness: FlapStiffness
    mass: MassOrZero = 0.0


def derive(transmission: RatioTransmission, p: Mapping[str, Scalar]) -> dict[str, Scalar]:
    """The amplification dphi/dx (= T)."""
    return {"transmission.amplification": p["transmission.ratio"]}


def position(transmission: RatioTransmission, P: dict, phi: ca.SX, kinematics: str) -> ca.SX:
    """x(phi) = phi / T, whatever the kinematics."""
    return phi / P["transmission.ratio"]
