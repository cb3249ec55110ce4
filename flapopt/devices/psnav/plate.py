"""The quasi-steady flat-plate aerodynamics of Andersen, Pesavento & Wang (2005) on the
PSNAV's two aerofoils (Mateti Sec. 2.3, (2.10)-(2.14)), for coordinates (psi_A, phi,
psi_B). The loads of each aerofoil (`components.plate_aerodynamics`) act at its quarter
chord, at the span r_cp from O: in the cross-section plane (y along the flap motion, z
up, the chord hanging down at psi = 0) that point is at

    y = sigma_i r_cp phi + (c/4) sin(psi_i),   z = -(c/4) cos(psi_i),   sigma_A,B = +1, -1,

and its generalised force is (d r / d q)^T F, which gives (2.16) including the moment
F_y' c/4 about the hinge. Thrust is the z component of the summed aerodynamic force
(positive towards the leading edges)."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from flapopt.components import plate_aerodynamics
from flapopt.devices.aerodynamics import AerodynamicLoads


@dataclass(frozen=True)
class AndersenPlateAerodynamics:
    """The plate loads of both aerofoils of a clapping wing set."""

    label: str = "quasi-steady flat plate (Andersen et al.)"

    def loads(self, P: dict, D: dict, q: ca.SX, qd: ca.SX) -> AerodynamicLoads:
        phi = q[1]
        chord, span = P["aerofoil.chord"], P["aerofoil.span"]
        r_cp = D["aerofoil.center_of_pressure_span"]
        forces, thrust = ca.SX.zeros(3), ca.SX(0)
        for index, side in ((0, 1.0), (2, -1.0)):
            psi = q[index]
            point = ca.vertcat(side * r_cp * phi + chord / 4 * ca.sin(psi),
                               -chord / 4 * ca.cos(psi))
            jacobian = ca.jacobian(point, q)
            velocity = ca.mtimes(jacobian, qd)
            along = ca.vertcat(ca.sin(psi), -ca.cos(psi))     # leading to trailing edge
            normal = ca.vertcat(ca.cos(psi), ca.sin(psi))
            fx, fy, torque = plate_aerodynamics.plate_loads(
                ca.dot(velocity, along), ca.dot(velocity, normal), qd[index], span, chord,
                P["environment.air_density"], P["aerodynamics.translational_circulation"],
                P["aerodynamics.rotational_circulation"], P["aerodynamics.drag_at_zero"],
                P["aerodynamics.drag_at_normal"], P["aerodynamics.speed_floor"])
            force = fx * along + fy * normal
            forces = forces + ca.mtimes(jacobian.T, force)
            forces[index] = forces[index] - torque
            thrust = thrust + force[1]
        return AerodynamicLoads(forces, {"thrust": thrust})
