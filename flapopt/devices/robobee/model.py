"""The drive train of a lumped flap-pitch device, for the flap-pitch model
(`flapopt.devices.flap_pitch`): the lumped actuator through a lumped transmission,

U_train(phi) = 1/2 k_t phi^2 + 1/2 k_a x(phi)^2,   x(phi) of the transmission,
T_train = 1/2 m_a (dx/dphi phi')^2,   drive torque G V dx/dphi,

with phi and x from the rest position (so k_a x^2 / 2 reflects the actuator stiffness
as k_a / T^2 on the flap, and m_a as m_a / T^2). No transmission hinge is modelled, so
the only hinge whose bending is bounded is the wing's pitch hinge."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import casadi as ca

from flapopt.devices.flap_pitch import TrainState, build_flap_pitch
from flapopt.devices.robobee import lumped_actuator
from flapopt.devices.robobee.schema import LumpedFlapPitchConfig
from flapopt.devices.robobee.transmissions import TRANSMISSIONS
from flapopt.models.common import AirModel, D31Model, DriveSymbols, Environment, Kinematics
from flapopt.models.lagrangian import Model

if TYPE_CHECKING:
    from flapopt.device import Device


@dataclass(frozen=True)
class LumpedTrain:
    """A lumped actuator and a lumped transmission (a DriveTrain)."""

    config: LumpedFlapPitchConfig

    @property
    def label(self) -> str:
        return f"lumped actuator and {self.config.transmission.kind} transmission"

    def rest_angle(self, P: dict) -> ca.SX:
        return ca.SX(0.0)

    def blocking_force(self, P: dict, D: dict, voltage: ca.SX, d31_model: D31Model) -> ca.SX:
        return lumped_actuator.blocking_force(D, voltage, d31_model)

    def drive_outputs(self, P: dict, D: dict, drive: DriveSymbols) -> dict[str, ca.SX]:
        """None: a lumped actuator has no layers or capacitance in its data."""
        return {}

    def state(self, P: dict, D: dict, phi: ca.SX, kinematics: Kinematics) -> TrainState:
        transmission = self.config.transmission
        x = TRANSMISSIONS[transmission.kind].position(transmission, P, phi, kinematics)
        energy = (0.5 * P["transmission.flap_stiffness"] * phi**2
                  + 0.5 * D["actuator.stiffness"] * x**2)
        return TrainState(x, energy, {}, ca.SX(0.0))


def build(device: Device, environment: Environment, kinematics: Kinematics,
          d31_model: D31Model, air_model: AirModel | None) -> Model:
    """The flap-pitch model of a lumped device (`model: lumped_flap_pitch`)."""
    config = cast(LumpedFlapPitchConfig, device.config)   # the registry's own schema
    return build_flap_pitch(device, environment, kinematics, d31_model, air_model,
                            LumpedTrain(config))
