"""Quasi-steady blade-element aerodynamics of a flapping, pitching wing (Sec. 4.2.3;
Dickinson et al. 1999 coefficients)."""

from __future__ import annotations

import math

from flapopt.mathops import Scalar, cos, fabs, sin


def lift_coefficient(angle_of_attack: Scalar) -> Scalar:
    """C_L(alpha) = 1.8 sin(2 alpha), eq. (4.28)."""
    return 1.8 * sin(2 * angle_of_attack)


def drag_coefficient(angle_of_attack: Scalar) -> Scalar:
    """C_D(alpha) = 1.9 - 1.5 cos(2 alpha), eq. (4.29)."""
    return 1.9 - 1.5 * cos(2 * angle_of_attack)


def normal_force_coefficient(angle_of_attack: Scalar) -> Scalar:
    """C_N(alpha) = C_L cos(alpha) + C_D sin(alpha), eq. (4.30), exact form."""
    return lift_coefficient(angle_of_attack) * cos(angle_of_attack) + drag_coefficient(
        angle_of_attack
    ) * sin(angle_of_attack)


def normal_force_coefficient_sine(angle_of_attack: Scalar, amplitude: Scalar = 3.4) -> Scalar:
    """C_N(alpha) ~ C_N,max sin(alpha), the approximation of eq. (4.30) (C_N = 3.4, Table 4.3.1)."""
    return amplitude * sin(angle_of_attack)


def geometric_angle_of_attack(pitch_angle: Scalar) -> Scalar:
    """alpha = pi/2 - psi for a horizontal stroke in still air, eq. (4.31)."""
    return math.pi / 2 - pitch_angle


def normal_force(
    flap_rate: Scalar,
    coefficient: Scalar,
    air_density: Scalar,
    mean_chord: Scalar,
    span: Scalar,
    flap_second_moment: Scalar,
) -> Scalar:
    """Aerodynamic force normal to the wing, eq. (4.27) [N]:
    F_N = 1/2 rho phi' |phi'| C_N c_bar R^3 int (r_hat + x_r_hat)^2 c_hat dr_hat.
    It has the sign of phi'; its generalised forces oppose the motion."""
    return 0.5 * air_density * flap_rate * fabs(flap_rate) * coefficient * mean_chord * span**3 * (
        flap_second_moment
    )


def lift_force(normal: Scalar, pitch_angle: Scalar) -> Scalar:
    """Lift, the vertical component of the normal force, eq. (4.32) [N]: F_L = F_N sin(psi)."""
    return normal * sin(pitch_angle)


def rotational_damping_moment(
    pitch_rate: Scalar,
    coefficient: Scalar,
    air_density: Scalar,
    mean_chord: Scalar,
    span: Scalar,
    damping_arm: Scalar,
) -> Scalar:
    """Rotational damping moment, eq. (4.33) [N m]:
    M_psi = -1/2 rho psi' |psi'| C_rd c_bar^4 R y_rd_hat.

    It is already the dissipative moment on psi (it opposes psi'); the generalised force on
    psi is +M_psi. (4.13) prints -M_psi, which would feed energy into the pitch motion.
    """
    return -0.5 * air_density * pitch_rate * fabs(pitch_rate) * coefficient * mean_chord**4 * (
        span * damping_arm
    )
