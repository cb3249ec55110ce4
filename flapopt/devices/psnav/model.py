"""PSNAV: one clapping wing set, coordinates (psi_A, phi, psi_B) (Mateti Sec. 2.3).

T = 1/2 J_rod phi'^2 + sum_i 1/2 int |v|^2 dm over aerofoil i, from the point velocities:
  the rod turns by phi about the vertical axis at O (the stroke is in the xy plane, Sec.
  2.3); a point of aerofoil i at span r (sigma_i r from O, sigma_A,B = +1, -1) and at s
  behind its leading edge hangs at s sin(psi_i) across and s cos(psi_i) below the rod, so
  |v|^2 = r^2 phi'^2 + 2 sigma_i r s cos(psi_i) phi' psi_i' + s^2 psi_i'^2
          + s^2 sin^2(psi_i) phi'^2
  (the last term: the chordwise offset swung round by the flap). With the moments of the
  aerofoil's mass, int r^2 dm = J_phi,a, int r s dm = J_pp, int s^2 dm = J_psi:
    T = 1/2 q'^T M(q) q',  M = [[J_psi, J_pp cos psi_A, 0],
                                [J_pp cos psi_A, J_phi + J_psi (sin^2 psi_A + sin^2 psi_B),
                                 -J_pp cos psi_B],
                                [0, -J_pp cos psi_B, J_psi]],
  which is the dissertation's small-angle J of (2.1)-(2.2) at psi = 0 (tested).
U (2.1, 2.3-2.5) = 1/2 (k_psi psi_A^2 + k_phi phi^2 + k_psi psi_B^2)
  (small-angle, as the dissertation: the gravity part m g R_cg,y (1 - cos psi) of k_psi
  differs from its quadratic by 1.3 % at 22.5 deg)
dW (2.15-2.17) = F_T L_G dphi - c q' . dq + sum_i (F_i . dr_i - tau^nu_i dpsi_i). The
aerofoils A and B hang from the wing rod on either side of the fulcrum O (see
`derived`), so J_phi_psi,B = -J_phi_psi,A. The aerodynamic loads of each
aerofoil (`plate_aerodynamics`, 2.10-2.14) act at its quarter chord, at the span
r_cp from O: in the cross-section plane (y along the flap motion, z up, the chord hanging
down at psi = 0) that point is at
    y = sigma_i r_cp phi + (c/4) sin(psi_i),   z = -(c/4) cos(psi_i),   sigma_A,B = +1, -1,
and its generalised force is (d r / d q)^T F, which gives (2.16) including the moment
F_y' c/4 about the hinge. Thrust is the z component of the summed aerodynamic force
(positive towards the leading edges). The T-beam force F_T = G V, with |d31| rising with
the field (`tbeam.field_enhanced_d31`) when the device asks for it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import casadi as ca

from flapopt.components import tbeam
from flapopt.devices import piezo_outputs
from flapopt.devices.psnav.plate import AndersenPlateAerodynamics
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
from flapopt.outputs import ANGLE, MICROMETRE, MICROWATT, MILLINEWTON

if TYPE_CHECKING:
    from flapopt.device import Device


def kinetic_energy(D: dict, q: ca.SX, qd: ca.SX) -> ca.SX:
    """T of the rod and both aerofoils from their point velocities (module docstring)."""
    psi_a, psi_b = q[0], q[2]
    psid_a, phid, psid_b = qd[0], qd[1], qd[2]
    j_psi, j_pp = D["aerofoil.pitch_inertia"], D["aerofoil.product_of_inertia"]
    flap = D["flap.inertia"] + j_psi * (ca.sin(psi_a) ** 2 + ca.sin(psi_b) ** 2)
    return 0.5 * (flap * phid**2 + j_psi * (psid_a**2 + psid_b**2)) + j_pp * phid * (
        ca.cos(psi_a) * psid_a - ca.cos(psi_b) * psid_b)


def build(device: Device, environment: Environment, kinematics: Kinematics,
          d31_model: D31Model, air_model: AirModel | None) -> Model:
    if kinematics != "exact" or d31_model != "linear":
        raise ModelError("model 'clapping' has no transmission to linearise and takes "
                         "its d31 law from the device (actuator.d31_increase)")
    if air_model == "tuned_damping":
        raise ModelError("model 'clapping' has no tuned air damping; in air use air_model: "
                         "quasi_steady (Andersen's plate loads with the structural damping)")
    params = symbolic_parameters(device)
    P, D = params.P, params.D
    q, qd, V = ca.SX.sym("q", 3), ca.SX.sym("qd", 3), ca.SX.sym("V")
    psi_a, phi, psi_b = q[0], q[1], q[2]

    kinetic = kinetic_energy(D, q, qd)
    k_psi = D["aerofoil.pitch_stiffness"]
    potential = 0.5 * (k_psi * psi_a**2 + D["flap.stiffness"] * phi**2 + k_psi * psi_b**2)

    field = V / P["actuator.height"]
    increase = tbeam.field_enhanced_d31(1.0, field, P["actuator.d31_increase"],
                                        P["actuator.d31_saturation_field"])
    actuator_force = D["actuator.force_gain"] * V * increase
    arm = P["lever.actuator_arm"]
    c_flap, c_pitch = P["damping.flap"], P["damping.pitch"]
    Q = ca.vertcat(-c_pitch * qd[0], actuator_force * arm - c_flap * qd[1], -c_pitch * qd[2])

    thrust = ca.SX(0)
    if air_model == "quasi_steady":
        air = AndersenPlateAerodynamics().loads(P, D, q, qd)
        Q = Q + air.generalized_forces
        thrust = air.outputs["thrust"]

    outputs = {"phi": phi, "psi_A": psi_a, "psi_B": psi_b, "thrust": thrust,
               "actuator_force": actuator_force, "tbeam_tip": arm * phi,
               "input_power": actuator_force * arm * qd[1]}
    return lagrangian_model(
        name=f"{device.config.name} clapping wing set ({environment})",
        coordinates=("psi_A", "phi", "psi_B"),
        coordinate_scales=(math.radians(10.0), math.radians(5.0), math.radians(10.0)),
        q=q, qd=qd, voltage=V, parameters=params,
        kinetic=kinetic, potential=potential, generalized_force=Q, outputs=outputs,
        reference=ca.SX.zeros(3),
        output_units={"phi": ANGLE, "psi_A": ANGLE, "psi_B": ANGLE, "thrust": MILLINEWTON,
                      "actuator_force": MILLINEWTON, "tbeam_tip": MICROMETRE,
                      "input_power": MICROWATT},
        drive=(drive := DriveSymbols.make()),
        drive_outputs=(on_drive := piezo_outputs.field_outputs(
            D, drive, lambda voltage: {"web": voltage / P["actuator.height"]})),
        drive_output_units=piezo_outputs.units(on_drive))
