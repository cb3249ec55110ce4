"""LF1203's drive train: the bimorph and the slider-rocker with a rigid coupler, for the
flap-pitch model (`flapopt.devices.flap_pitch`, Sec. 4.2.2-4.2.3).

The coupler is rigid, so the actuator position is a function of the flap angle,
x(phi) = phi^-1 of (4.2) (closed form in `components.slider_rocker.actuator_position`).

U_train (4.12) = 1/2 k_O (phi - phi_0)^2 + 1/2 sum_{A,B} k_i (theta_i(phi) - theta_i0)^2
                 + 1/2 k_act (x(phi) - x_ref)^2
  with the actuator and the flexures unstrained at the operating angle phi_0
  (x_ref = x_eq, Sec. 4.2.1). With kinematics 'linearised' it is replaced by
  1/2 k_phi (phi - phi_0)^2, k_phi = d^2U/dphi^2 at phi_0 = (1/a^2) d^2U/dx^2 (4.16), and
  x(phi) by x_eq + (phi - phi_0)/a (4.11); k_phi and a may instead be taken at another
  angle (transmission.linearisation_angle, see `linearised_transmission`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import casadi as ca

from flapopt.components import slider_rocker as sr
from flapopt.devices.flap_pitch import TrainState, build_flap_pitch
from flapopt.devices.lionfly.model_parts import actuator_force, drive_outputs
from flapopt.devices.lionfly.schema import LionFlyConfig
from flapopt.models.common import (
    AirModel,
    D31Model,
    DriveSymbols,
    Environment,
    Kinematics,
    ModelError,
)
from flapopt.models.lagrangian import Model

if TYPE_CHECKING:
    from flapopt.device import Device


def mechanism_potential(D: dict, phi: ca.SX, phi_ref: ca.SX, x_ref: ca.SX
                        ) -> tuple[ca.SX, ca.SX, dict]:
    """Strain energy of actuator and slider-rocker as a function of phi, the actuator
    position x(phi) and the hinge deflections, for a rigid coupler with the actuator and
    the flexures unstrained at flap angle phi_ref and actuator position x_ref."""
    r1_0, r2, r3, r4 = (D[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4"))
    x = sr.actuator_position(phi, r1_0, r2, r3, r4)
    theta_A, theta_B = sr.hinge_angles(phi, x, r1_0, r2, r4)
    theta_A0, theta_B0 = sr.hinge_angles(phi_ref, x_ref, r1_0, r2, r4)
    deflections = {
        "flexures.O.angle": phi - phi_ref,
        "flexures.A.angle": theta_A - theta_A0,
        "flexures.B.angle": theta_B - theta_B0,
    }
    energy = 0.5 * (
        D["flexures.O.stiffness"] * deflections["flexures.O.angle"] ** 2
        + D["flexures.A.stiffness"] * deflections["flexures.A.angle"] ** 2
        + D["flexures.B.stiffness"] * deflections["flexures.B.angle"] ** 2
        + D["actuator.stiffness"] * (x - x_ref) ** 2
    )
    return energy, x, deflections


def linearised_transmission(D: dict, P: dict) -> tuple[ca.SX, ca.SX]:
    """Flap stiffness k_phi = d^2U/dphi^2 (4.16) and amplification a (4.11) at the
    linearisation angle (transmission.linearisation_angle, by default phi_0), with the
    mechanism unstrained there."""
    r1_0, r2, r3, r4 = (D[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4"))
    phi_lin = P.get("transmission.linearisation_angle", P["transmission.initial_flap_angle"])
    x_lin = sr.actuator_position(phi_lin, r1_0, r2, r3, r4)
    phi_s = ca.SX.sym("phi_s")
    energy, _, _ = mechanism_potential(D, phi_s, phi_lin, x_lin)
    stiffness = ca.substitute(ca.hessian(energy, phi_s)[0], phi_s, phi_lin)
    return stiffness, sr.amplification(phi_lin, x_lin, r1_0, r2, r4)


@dataclass(frozen=True)
class SliderRockerTrain:
    """The LionFly bimorph driving the slider-rocker (a DriveTrain)."""

    config: LionFlyConfig
    label: str = "bimorph and slider-rocker"

    def rest_angle(self, P: dict) -> ca.SX:
        return P["transmission.initial_flap_angle"]

    def blocking_force(self, P: dict, D: dict, voltage: ca.SX, d31_model: D31Model) -> ca.SX:
        return actuator_force(self.config, P, D, voltage, d31_model)

    def drive_outputs(self, P: dict, D: dict, drive: DriveSymbols) -> dict[str, ca.SX]:
        return drive_outputs(self.config, P, D, drive)

    def state(self, P: dict, D: dict, phi: ca.SX, kinematics: Kinematics) -> TrainState:
        phi0, x_eq = self.rest_angle(P), D["transmission.x_eq"]
        energy, x_of_phi, deflections = mechanism_potential(D, phi, phi0, x_eq)
        if kinematics == "linearised":
            flap_stiffness, amplification = linearised_transmission(D, P)
            energy = 0.5 * flap_stiffness * (phi - phi0) ** 2
            x_of_phi = x_eq + (phi - phi0) / amplification
        return TrainState(x_of_phi, energy, deflections, x_eq)


def build(device: Device, environment: Environment, kinematics: Kinematics,
          d31_model: D31Model, air_model: AirModel | None) -> Model:
    """The flap-pitch model of a LionFly (`model: flap_pitch`)."""
    cfg = cast(LionFlyConfig, device.config)   # the registry builds a kind from its schema
    if cfg.transmission.reference != "operating":
        raise ModelError("model 'flap_pitch' needs transmission.reference: operating")
    if cfg.transmission.coupler_stiffness is not None:
        raise ModelError("model 'flap_pitch' has a rigid coupler; remove coupler_stiffness")
    return build_flap_pitch(device, environment, kinematics, d31_model, air_model,
                            SliderRockerTrain(cfg))
