"""LF1203: flap and pitch of a wing on a compliant pitch hinge, coordinates (phi, psi)
(Sec. 4.2.2-4.2.3).

The coupler is rigid, so the actuator position is a function of the flap angle,
x(phi) = phi^-1 of (4.2) (closed form in `components.slider_rocker.actuator_position`).

U (4.12) = 1/2 k_O (phi - phi_0)^2 + 1/2 sum_{A,B} k_i (theta_i(phi) - theta_i0)^2
           + 1/2 k_act (x(phi) - x_ref)^2 + 1/2 k_psi psi^2
  with the actuator and the flexures unstrained at the operating angle phi_0
  (x_ref = x_eq, Sec. 4.2.1). With kinematics 'linearised' the mechanism part is replaced
  by 1/2 k_phi (phi - phi_0)^2, k_phi = d^2U/dphi^2 at phi_0 = (1/a^2) d^2U/dx^2 (4.16), and
  x(phi) by x_eq + (phi - phi_0)/a (4.11); k_phi and a may instead be taken at another
  angle (transmission.linearisation_angle, see `linearised_transmission`).
T (4.14-4.15) = 1/2 q'^T J q' + 1/2 m_eq (dx/dphi phi')^2, J with the added inertias in air.
  The reflected actuator mass is small (Sec. 4.2.2) but kept: it comes from the energies.
dW (4.13) = (G_act V dx/dphi - F_N r_cp,x cos(psi) cos(phi) - c_phi phi') dphi
          + (-F_N r_cp,y + M_psi - c_psi psi') dpsi
  with M_psi of (4.33), which is already dissipative (see
  `components.aerodynamics.rotational_damping_moment`). The aerodynamic loads act only
  in air with air_model 'quasi_steady', and then c_phi, c_psi are the vacuum values
  (B.6: "c_phi is the linear viscous damping in vacuum"); with 'tuned_damping' F_N =
  M_psi = 0 and c_phi, c_psi are Table 4.3.4's tuned air values (the linear model,
  Sec. 4.3.1). See `models.common.AirModel`.

Phase: in these sign-consistent equations pure inertial coupling (J_xy < 0) puts psi in
anti-phase with phi; the dissertation calls that "zero degree relative phase".
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import casadi as ca

from flapopt.components import aerodynamics as aero
from flapopt.components import slider_rocker as sr
from flapopt.components import wing as wing_geometry
from flapopt.devices.lionfly.model_parts import actuator_force, bending_ratios, viscous_damping
from flapopt.models.common import (
    AirModel,
    D31Model,
    Environment,
    Kinematics,
    ModelError,
    symbolic_parameters,
)
from flapopt.models.lagrangian import Model, lagrangian_model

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
        "flexure_O_angle": phi - phi_ref,
        "flexure_A_angle": theta_A - theta_A0,
        "flexure_B_angle": theta_B - theta_B0,
    }
    energy = 0.5 * (
        D["flexure.O.stiffness"] * deflections["flexure_O_angle"] ** 2
        + D["flexure.A.stiffness"] * deflections["flexure_A_angle"] ** 2
        + D["flexure.B.stiffness"] * deflections["flexure_B_angle"] ** 2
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


def build(
    device: Device, environment: Environment, kinematics: Kinematics, d31_model: D31Model,
    air_model: AirModel | None,
) -> Model:
    cfg = device.config
    if cfg.transmission.reference != "operating":
        raise ModelError("model 'flap_pitch' needs transmission.reference: operating")
    if cfg.transmission.coupler_stiffness is not None:
        raise ModelError("model 'flap_pitch' has a rigid coupler; remove coupler_stiffness")
    params = symbolic_parameters(device)
    P, D = params.P, params.D
    q = ca.SX.sym("q", 2)
    qd = ca.SX.sym("qd", 2)
    V = ca.SX.sym("V")
    phi, psi = q[0], q[1]
    phid, psid = qd[0], qd[1]
    phi0 = P["transmission.initial_flap_angle"]

    mech_energy, x_of_phi, deflections = mechanism_potential(
        D, phi, phi0, D["transmission.x_eq"])
    if kinematics == "linearised":
        flap_stiffness, amplification = linearised_transmission(D, P)
        mech_energy = 0.5 * flap_stiffness * (phi - phi0) ** 2
        x_of_phi = D["transmission.x_eq"] + (phi - phi0) / amplification
    dx_dphi = ca.jacobian(x_of_phi, phi)
    potential = mech_energy + 0.5 * D["wing.hinge_stiffness"] * psi**2

    in_air = environment == "air"
    J_phi = D["wing.inertia_yy"] + P["wing.spar.inertia_yy"]
    J_phipsi = D["wing.inertia_xy"]
    J_psi = D["wing.inertia_xx"]
    if in_air:
        J_phi = J_phi + D["wing.added_inertia_yy"] + P.get("wing.spar.added_inertia_yy", 0.0)
        J_phipsi = J_phipsi + D["wing.added_inertia_xy"]
        J_psi = J_psi + D["wing.added_inertia_xx"]
    kinetic = 0.5 * (J_phi * phid**2 + 2 * J_phipsi * phid * psid + J_psi * psid**2)
    kinetic = kinetic + 0.5 * D["actuator.equivalent_mass"] * (dx_dphi * phid) ** 2

    piezo_force = actuator_force(cfg, P, D, V, d31_model)
    drive_torque = piezo_force * dx_dphi
    Q_phi = drive_torque - viscous_damping(P, "flap", air_model) * phid
    Q_psi = -viscous_damping(P, "pitch", air_model) * psid
    normal = lift = ca.SX(0)
    if air_model == "quasi_steady":
        normal, moment_psi, cp_y = _aerodynamic_loads(device, P, D, phid, psi, psid)
        Q_phi = Q_phi - normal * D["wing.center_of_pressure_x"] * ca.cos(psi) * ca.cos(phi)
        Q_psi = Q_psi - normal * cp_y + moment_psi
        lift = aero.lift_force(normal, psi)
    outputs = {
        "phi": phi,
        "psi": psi,
        "x": x_of_phi,
        **deflections,
        "pitch_hinge_angle": psi,
        **bending_ratios(D, {**deflections, "pitch_hinge_angle": psi}),
        "normal_force": normal,
        "lift": lift,
        "input_power": drive_torque * phid,
        # force of the bimorph tip on the slider, positive away from O (negative:
        # the coupler is in compression)
        "actuator_force": piezo_force
        - D["actuator.stiffness"] * (x_of_phi - D["transmission.x_eq"]),
    }
    return lagrangian_model(
        name=f"{cfg.name} flap-pitch ({environment}{_air_label(air_model)}, {kinematics} "
             "kinematics)",
        coordinates=("phi", "psi"),
        coordinate_scales=(math.radians(10.0), math.radians(10.0)),
        q=q, qd=qd, voltage=V, parameters=params,
        kinetic=kinetic, potential=potential, generalized_force=ca.vertcat(Q_phi, Q_psi),
        outputs=outputs, reference=ca.vertcat(phi0, 0.0),
    )


def _air_label(air_model: AirModel | None) -> str:
    return {None: "", "quasi_steady": ": quasi-steady aerodynamics, vacuum damping",
            "tuned_damping": ": tuned air damping, no aerodynamic forces"}[air_model]


def _aerodynamic_loads(device: Device, P: dict, D: dict, phid, psi, psid):
    """Normal force (4.27), rotational damping moment (4.33) and chordwise centre of
    pressure (4.25-4.26) of the quasi-steady model."""
    cfg = device.config
    alpha = aero.geometric_angle_of_attack(psi)
    if cfg.aerodynamics.normal_force_model == "sine":
        coefficient = aero.normal_force_coefficient_sine(
            alpha, P["aerodynamics.normal_force_coefficient"])
    else:
        coefficient = aero.normal_force_coefficient(alpha)
    span, chord = D["wing.span"], D["wing.mean_chord"]
    rho = P["environment.air_density"]
    normal = aero.normal_force(phid, coefficient, rho, chord, span, D["wing.flap_second_moment"])
    moment = aero.rotational_damping_moment(
        psid, P["aerodynamics.rotational_damping_coefficient"], rho, chord, span,
        D["wing.rotational_damping_arm"],
    )
    cp_y = wing_geometry.center_of_pressure_from_moments(
        chord, D["wing.chordwise_cp_offset"], D["wing.chordwise_cp_spread"], alpha)
    return normal, moment, cp_y
