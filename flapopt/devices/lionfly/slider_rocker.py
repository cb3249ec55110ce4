"""LF07: the slider-rocker with a compliant coupler, coordinates (phi, x) (Sec. 3.3.2).

U (3.11) = 1/2 k_O (phi - phi_ref)^2 + 1/2 sum_{A,B} k_i (theta_i - theta_i,ref)^2
           + 1/2 k_L (r3(phi, x) - r3,ref)^2 + 1/2 k_act (x - x_ref)^2
  With kinematics 'linearised', U is replaced by its second-order Taylor expansion about
  the initial configuration q_0 (the flat, as-fabricated state phi = 0, x = 0 for
  reference 'flat'; (phi_0, x_eq) for 'operating'), prestress (the gradient at q_0)
  included: the compliant-coupler counterpart of the linearised transmission of (4.16).
T (3.12) = 1/2 (J_w + J_am) phi'^2 + 1/2 m_eq x'^2      (J_am only in air; plus the
  moving links' lumped inertia when the transmission's mass follows from its film)
dW (3.15) = -c_O phi' dphi + (G_act V - c_act x') dx
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, cast

import casadi as ca

from flapopt.components import slider_rocker as sr
from flapopt.devices import piezo_outputs
from flapopt.devices.flap_pitch import bending_ratios, viscous_damping
from flapopt.devices.lionfly.model_parts import actuator_force, drive_outputs
from flapopt.models.common import (
    AirModel,
    D31Model,
    DriveSymbols,
    Environment,
    Kinematics,
    ModelError,
    symbolic_parameters,
)
from flapopt.models.lagrangian import Model, lagrangian_model
from flapopt.outputs import ANGLE, DIMENSIONLESS, MICROMETRE, MICROWATT

if TYPE_CHECKING:
    from flapopt.device import Device
    from flapopt.devices.lionfly.schema import LionFlyConfig


def build(device: Device, environment: Environment, kinematics: Kinematics,
          d31_model: D31Model, air_model: AirModel | None) -> Model:
    cfg = cast("LionFlyConfig", device.config)   # the registry builds a kind from its schema
    if air_model == "quasi_steady":
        raise ModelError("model 'slider_rocker' has no quasi-steady aerodynamic forces; in "
                         "air use air_model: tuned_damping (the tuned air damping of (3.4))")
    if cfg.transmission.coupler_stiffness is None:
        raise ModelError("model 'slider_rocker' needs transmission.coupler_stiffness (k_L)")
    params = symbolic_parameters(device)
    P, D = params.P, params.D
    q = ca.SX.sym("q", 2)
    qd = ca.SX.sym("qd", 2)
    V = ca.SX.sym("V")
    phi, x = q[0], q[1]
    r1_0, r2, r3, r4 = (D[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4"))

    if cfg.transmission.reference == "flat":
        # Table 3.4.2: phi_ref = 0, theta_A,ref = 0, theta_B,ref = pi (links flat),
        # r3,ref = r3 of (4.5), x_ref = the actuator's undeformed position.
        phi_ref, theta_A_ref, theta_B_ref = 0.0, 0.0, math.pi
        x_ref = P["transmission.actuator_reference_position"]
    else:
        phi_ref = P["transmission.initial_flap_angle"]
        x_ref = D["transmission.x_eq"]
        theta_A_ref, theta_B_ref = sr.hinge_angles(phi_ref, x_ref, r1_0, r2, r4)
    initial = ca.vertcat(0.0, 0.0) if cfg.transmission.reference == "flat" else ca.vertcat(
        phi_ref, x_ref)
    coupler, _ = sr.coupler_extent(phi, x, r1_0, r2, r4)
    theta_A, theta_B = sr.hinge_angles(phi, x, r1_0, r2, r4)

    k = {h: D[f"flexures.{h}.stiffness"] for h in "OAB"}
    potential = 0.5 * (
        k["O"] * (phi - phi_ref) ** 2
        + k["A"] * (theta_A - theta_A_ref) ** 2
        + k["B"] * (theta_B - theta_B_ref) ** 2
        + P["transmission.coupler_stiffness"] * (coupler - r3) ** 2
        + D["actuator.stiffness"] * (x - x_ref) ** 2
    )
    if kinematics == "linearised":
        potential = _taylor_quadratic(potential, q, initial)
    inertia = D["wing.inertia_yy"] + (D["wing.added_inertia_yy"] if environment == "air"
                                      else 0) + D["transmission.link_inertia"]
    slider_mass = D["actuator.equivalent_mass"] + D["transmission.slider_link_mass"]
    kinetic = 0.5 * inertia * qd[0] ** 2 + 0.5 * slider_mass * qd[1] ** 2
    drive = actuator_force(cfg, P, D, V, d31_model)
    force = ca.vertcat(
        -viscous_damping(P, "flap", air_model) * qd[0],
        drive - P["actuator.damping"] * qd[1],
    )
    deflections = {
        "flexures.O.angle": phi - phi_ref,
        "flexures.A.angle": theta_A - theta_A_ref,
        "flexures.B.angle": theta_B - theta_B_ref,
    }
    ratios = bending_ratios(D, deflections)
    outputs = {
        "phi": phi,
        "x": x,
        **deflections,
        **ratios,
        "coupler_stretch": coupler - r3,
        "input_power": drive * qd[1],
    }
    units = {"phi": ANGLE, "x": MICROMETRE, **dict.fromkeys(deflections, ANGLE),
             **dict.fromkeys(ratios, DIMENSIONLESS), "coupler_stretch": MICROMETRE,
             "input_power": MICROWATT}
    return lagrangian_model(
        name=f"{cfg.name} slider-rocker ({environment}"
             f"{', tuned air damping' if air_model else ''}, {kinematics} kinematics)",
        coordinates=("phi", "x"),
        coordinate_scales=(math.radians(10.0), 1e-4),
        q=q, qd=qd, voltage=V, parameters=params,
        kinetic=kinetic, potential=potential, generalized_force=force, outputs=outputs,
        reference=initial,   # the flat state (x from the toggle) or the operating point
        output_units=units, drive=(drive_symbols := DriveSymbols.make()),
        drive_outputs=(on_drive := drive_outputs(cfg, P, D, drive_symbols)),
        drive_output_units=piezo_outputs.units(on_drive),
    )


def _taylor_quadratic(expression: ca.SX, q: ca.SX, q0: ca.SX) -> ca.SX:
    """Second-order Taylor expansion of a scalar expression of q about q0."""
    gradient, hessian = ca.gradient(expression, q), ca.hessian(expression, q)[0]
    value, gradient, hessian = (ca.substitute(e, q, q0) for e in (expression, gradient,
                                                                    hessian))
    dq = q - q0
    return value + ca.dot(gradient, dq) + 0.5 * ca.mtimes(ca.mtimes(dq.T, hessian), dq)
