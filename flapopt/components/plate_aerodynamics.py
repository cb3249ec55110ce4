"""Quasi-steady forces on a flat plate in its own frame, after Andersen, Pesavento & Wang
(2005), as used for the PSNAV (Mateti eqs. 2.10-2.14).

Wing frame: x' along the chord from the leading edge to the trailing edge, y' normal to
the plate; (u, v) the velocity of the plate's reference point (its quarter chord, where
the dissertation applies the loads) in that frame, omega its rotation rate, span R (the
strip's length), chord c. With |V| = sqrt(u^2 + v^2) and the angle of attack alpha of the
velocity to the chord (sin 2 alpha = 2 u v / |V|^2, cos^2 alpha = u^2 / |V|^2):

  circulation  Gamma = -1/2 C_T R c |V| sin(2 alpha) + 1/2 C_R R c^2 omega
  forces       F_x' = -rho Gamma v - F^nu_x',   F_y' = rho Gamma u - F^nu_y'       (2.11-2.12)
  viscous drag F^nu = 1/2 rho R c (C_D(0) cos^2 alpha + C_D(pi/2) sin^2 alpha) |V| (u, v)
  viscous torque tau^nu = R rho C_D(pi/2) c^4 |omega| omega / 64.

The circulatory torque of (2.13), (R c / 4) rho Gamma |V|, is dimensionally inconsistent as
printed (N m^2); the loads act at the quarter chord, so their moment about the pitch
hinge follows from the virtual work of the forces there, and only tau^nu is added. |V| is
smoothed as sqrt(u^2 + v^2 + v_0^2) so that the loads are differentiable at rest.
"""

from __future__ import annotations

from flapopt.mathops import Scalar, fabs, sqrt


def plate_loads(u: Scalar, v: Scalar, omega: Scalar, span: Scalar, chord: Scalar,
                air_density: Scalar, translational_circulation: Scalar,
                rotational_circulation: Scalar, drag_at_zero: Scalar, drag_at_normal: Scalar,
                speed_floor: Scalar = 1e-4) -> tuple[Scalar, Scalar, Scalar]:
    """(F_x', F_y', tau^nu) on one plate [N, N, N m]; tau^nu opposes omega."""
    speed = sqrt(u**2 + v**2 + speed_floor**2)
    sin_2alpha = 2 * u * v / speed**2
    circulation = (-0.5 * translational_circulation * span * chord * speed * sin_2alpha
                   + 0.5 * rotational_circulation * span * chord**2 * omega)
    drag = 0.5 * air_density * span * chord * (drag_at_zero * u**2 + drag_at_normal * v**2) \
        / speed
    force_x = -air_density * circulation * v - drag * u
    force_y = air_density * circulation * u - drag * v
    torque = span * air_density * drag_at_normal * chord**4 * fabs(omega) * omega / 64
    return force_x, force_y, torque
