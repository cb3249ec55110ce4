"""The quasi-steady blade-element aerodynamics of a flapping wing on a pitch hinge
(Mateti Sec. 4.2.3), for coordinates (phi, psi): the normal force (4.27) with C_N of
(4.30) ('sine') or (4.31) ('full'), acting at the spanwise centre of pressure r_cp,x (4.24)
and the chordwise one r_cp,y (4.25-4.26), and the rotational damping moment (4.33), which
is already dissipative (`components.aerodynamics.rotational_damping_moment`):

Q_phi = -F_N r_cp,x cos(psi) cos(phi),   Q_psi = -F_N r_cp,y + M_psi,   lift = F_N of (4.32).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from flapopt.components import aerodynamics as aero
from flapopt.components import wing as wing_geometry
from flapopt.devices.aerodynamics import AerodynamicLoads
from flapopt.devices.shared_schema import Aerodynamics


@dataclass(frozen=True)
class BladeElementAerodynamics:
    """The quasi-steady loads of a wing with the coefficients of `aerodynamics:`."""

    coefficients: Aerodynamics
    label: str = "quasi-steady blade element"

    def normal_force_coefficient(self, P: dict, alpha):
        """C_N(alpha) of (4.30): its sine approximation, or the exact form."""
        if self.coefficients.normal_force_model == "sine":
            return aero.normal_force_coefficient_sine(
                alpha, P["aerodynamics.normal_force_coefficient"])
        return aero.normal_force_coefficient(alpha)

    def loads(self, P: dict, D: dict, q: ca.SX, qd: ca.SX) -> AerodynamicLoads:
        phi, psi = q[0], q[1]
        phid, psid = qd[0], qd[1]
        alpha = aero.geometric_angle_of_attack(psi)
        coefficient = self.normal_force_coefficient(P, alpha)
        span, chord = D["wing.span"], D["wing.mean_chord"]
        rho = P["environment.air_density"]
        normal = aero.normal_force(phid, coefficient, rho, chord, span,
                                   D["wing.flap_second_moment"])
        moment = aero.rotational_damping_moment(
            psid, P["aerodynamics.rotational_damping_coefficient"], rho, chord, span,
            D["wing.rotational_damping_arm"])
        cp_y = wing_geometry.center_of_pressure_from_moments(
            chord, D["wing.chordwise_cp_offset"], D["wing.chordwise_cp_spread"], alpha)
        forces = ca.vertcat(-normal * D["wing.center_of_pressure_x"] * ca.cos(psi) * ca.cos(phi),
                            -normal * cp_y + moment)
        return AerodynamicLoads(forces, {"normal_force": normal,
                                         "lift": aero.lift_force(normal, psi)})
