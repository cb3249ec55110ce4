"""Piezoelectric T-beam actuator: a cantilever with a T-shaped cross-section diced from one
PZT chip (Mateti Appendix A.1.3-A.1.4, Sec. 2.2.1; Table A.1.1, A.1.3).

Cross-section: total width s, total height h; the web, of width b, runs the full height;
the two flanges, of thickness t, stand out on either side at the top (area t (s - b)).
Depths are measured down from the top of the flange. Electrodes on the top and bottom of
a region put the field V / (its height) across it:
  'web'            the web (A_p = b h, field V / h) is active, the flanges passive;
  'dual_flange'    both flanges (A_p = t (s - b), field V / t) are active;
  'single_flange'  one flange (A_p = t (s - b) / 2) is active: it bends the beam out of
                   plane and, being off the symmetry axis, in plane.
An active region of area A_p whose centroid lies a distance a below the neutral axis
exerts the bending moment M = E d31 (V / h_p) A_p a = K_V V (K_V of Table A.1.3).

Reading of the printed equations, checked against their own consistency:
  - (A.11) as printed, e = (t^2 s - t^2 b + 2 t b h - b h^2) / (2 (t s - t b + b h)), does
    not give h / 2 for a rectangle (b = s); the centroid of this section is
    e = (t^2 (s - b) + b h^2) / (2 (t (s - b) + b h)), used here.
  - (A.7)-(A.8) lack the 1/2 of a cantilever under a uniform moment; with it they agree
    with the blocking forces (A.9)-(A.10) through F = (3 EI / L^3) u and with (A.23).
  - (A.19) acts on w'(0); a translational base spring acts on w(0).
  - K_V of Table A.1.3 carries d31^2; a moment per volt needs d31.
Energy optimum (Sec. 2.2.1): for web actuation E = u F = 3 K_V^2 L V^2 / (4 EI) is largest
at b = s / 4, t = h / 3 (b* = 0.25, t* = 0.33 of Sec. A.1.3).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from flapopt.mathops import Scalar, exp, fabs

Actuation = Literal["web", "dual_flange", "single_flange"]

#: electric constant eps_0 [F/m], for permittivities given relative to it
VACUUM_PERMITTIVITY = 8.8541878128e-12

#: first root of 1 + cos(x) cosh(x) = 0: a clamped-free beam's first mode, beta_1 L
CLAMPED_FREE_ROOT = 1.8751040687119611


def flange_area(s: Scalar, b: Scalar, t: Scalar) -> Scalar:
    """Area of both flanges, A_b = t (s - b) (Table A.1.3)."""
    return t * (s - b)


def web_area(b: Scalar, h: Scalar) -> Scalar:
    """Area of the full-height web, A_p = b h (Table A.1.3)."""
    return b * h


def neutral_axis_depth(s: Scalar, h: Scalar, b: Scalar, t: Scalar) -> Scalar:
    """Depth e of the centroid below the top of the flange, eq. (A.11) (corrected, see the
    module docstring): e = (t^2 (s - b) + b h^2) / (2 (t (s - b) + b h))."""
    return (t**2 * (s - b) + b * h**2) / (2 * (flange_area(s, b, t) + web_area(b, h)))


def out_of_plane_moments(s: Scalar, h: Scalar, b: Scalar, t: Scalar
                         ) -> tuple[Scalar, Scalar]:
    """Second moments of area (I_b of the flanges, I_p of the web) about the neutral axis,
    for out-of-plane bending (Table A.1.3)."""
    e = neutral_axis_depth(s, h, b, t)
    flanges = (s - b) * t**3 / 12 + flange_area(s, b, t) * (e - t / 2) ** 2
    web = b * h**3 / 12 + web_area(b, h) * (e - h / 2) ** 2
    return flanges, web


def in_plane_moment(s: Scalar, h: Scalar, b: Scalar, t: Scalar) -> Scalar:
    """Second moment of area about the vertical symmetry axis, I_2 = b^3 h / 12 +
    t (s^3 - b^3) / 12 (I_b2 + I_p2 of Table A.1.1)."""
    return b**3 * h / 12 + t * (s**3 - b**3) / 12


def coupling_factor(modulus: Scalar, d31: Scalar, permittivity: Scalar) -> Scalar:
    """Electromechanical coupling k31^2 = E d31^2 / eps33 (Sec. A.1.3)."""
    return modulus * d31**2 / permittivity


def _active_region(actuation: Actuation, s: Scalar, h: Scalar, b: Scalar, t: Scalar
                   ) -> tuple[Scalar, Scalar, Scalar, Scalar]:
    """(area, height across which the field acts, centroid depth, own second moment)."""
    if actuation == "web":
        return web_area(b, h), h, h / 2, b * h**3 / 12
    fraction = 1.0 if actuation == "dual_flange" else 0.5
    return fraction * flange_area(s, b, t), t, t / 2, fraction * (s - b) * t**3 / 12


def effective_moment(actuation: Actuation, s: Scalar, h: Scalar, b: Scalar, t: Scalar,
                     coupling: Scalar = 0.0) -> Scalar:
    """Effective out-of-plane second moment I_3,eff (Table A.1.1): I_b + I_p plus k31^2
    times the active region's own centroidal moment (the stiffening of a piezoelectric
    layer bent between its electrodes); coupling = 0 gives the purely elastic section."""
    flanges, web = out_of_plane_moments(s, h, b, t)
    *_, own = _active_region(actuation, s, h, b, t)
    return flanges + web + coupling * own


def moment_per_volt(actuation: Actuation, s: Scalar, h: Scalar, b: Scalar, t: Scalar,
                    modulus: Scalar, d31: Scalar) -> Scalar:
    """K_V [N m / V]: the out-of-plane bending moment per volt of the active region,
    E d31 A_p a / h_p with a its centroid's distance below the neutral axis (Table A.1.3).
    Its sign gives the direction of bending; the energy uses its square."""
    area, field_height, depth, _ = _active_region(actuation, s, h, b, t)
    return modulus * d31 * area * (depth - neutral_axis_depth(s, h, b, t)) / field_height


def free_tip_displacement(moment_coefficient: Scalar, voltage: Scalar, length: Scalar,
                          bending_stiffness: Scalar) -> Scalar:
    """Free tip displacement of the cantilever, eq. (A.23): w_f = K_V L^2 V / (2 EI_eff)."""
    return moment_coefficient * length**2 * voltage / (2 * bending_stiffness)


def blocking_force(moment_coefficient: Scalar, voltage: Scalar, length: Scalar,
                   bending_stiffness: Scalar, rotational_base_stiffness: Scalar = math.inf,
                   translational_base_stiffness: Scalar = math.inf) -> Scalar:
    """Blocking force at the tip on a compliant base, eq. (A.24):
    F_b = 3 K_V L^2 V / (2 L^3 + 6 EI_eff (L^2 / k_R + 1 / k_T)); a rigid base (k_R, k_T
    -> inf) gives the clamped F_b = 3 K_V V / (2 L) of (A.10)."""
    compliance = length**2 / rotational_base_stiffness + 1 / translational_base_stiffness
    return 3 * moment_coefficient * length**2 * voltage / (
        2 * length**3 + 6 * bending_stiffness * compliance)


def tip_stiffness(bending_stiffness: Scalar, length: Scalar) -> Scalar:
    """Tip stiffness of the clamped cantilever, 3 EI / L^3 (= F_b / w_f of A.23-A.24)."""
    return 3 * bending_stiffness / length**3


def pin_tip_stiffness(bending_stiffness: Scalar, length: Scalar, pin_length: Scalar
                      ) -> Scalar:
    """Stiffness of the T-beam with its tungsten pin as printed in Table 2.3.1,
    k_T = 6 E I_T / (L_act^2 (2 L_act + L_pin)); 3 EI / L^3 without a pin."""
    return 6 * bending_stiffness / (length**2 * (2 * length + pin_length))


def mechanical_energy(moment_coefficient: Scalar, voltage: Scalar, length: Scalar,
                      bending_stiffness: Scalar) -> Scalar:
    """E_MECH = u F of a clamped T-beam (Sec. 2.2.1): free displacement (A.23) times
    blocking force (A.10), 3 K_V^2 L V^2 / (4 EI_eff) [J]."""
    return (free_tip_displacement(moment_coefficient, voltage, length, bending_stiffness)
            * blocking_force(moment_coefficient, voltage, length, bending_stiffness))


def in_plane_first_moment(s: Scalar, b: Scalar, t: Scalar) -> Scalar:
    """First moment of one flange about the symmetry axis, A_p2 = t (s^2 - b^2) / 8
    (Table A.1.1, single flange)."""
    return t * (s**2 - b**2) / 8


def in_plane_free_displacement(s: Scalar, h: Scalar, b: Scalar, t: Scalar, length: Scalar,
                               d31: Scalar, voltage: Scalar) -> Scalar:
    """In-plane free tip displacement under single-flange actuation, eq. (A.7) with the 1/2
    of a uniform moment: v_f = A_p2 d31 L^2 V / (2 I_2 t)."""
    return in_plane_first_moment(s, b, t) * d31 * length**2 * voltage / (
        2 * in_plane_moment(s, h, b, t) * t)


def in_plane_blocking_force(s: Scalar, b: Scalar, t: Scalar, length: Scalar,
                            modulus: Scalar, d31: Scalar, voltage: Scalar) -> Scalar:
    """In-plane blocking force under single-flange actuation, eq. (A.9):
    F_2b = 3 E A_p2 d31 V / (2 L t) (sign: the direction of the free displacement)."""
    return 3 * modulus * in_plane_first_moment(s, b, t) * d31 * voltage / (2 * length * t)


def field_enhanced_d31(d31: Scalar, field: Scalar, max_increase: Scalar = 0.4,
                       saturation_field: Scalar = 0.25e6) -> Scalar:
    """|d31| rising with the field towards (1 + max_increase) |d31| (Sec. A.1.4.2: up to
    +40 % at high field; Fig. A.1.5 uses +40 %): d31 (1 + max_increase (1 -
    exp(-|E| / E_sat))). The law's shape and E_sat [V/m] are assumptions; the text gives
    only the high-field increase."""
    return d31 * (1 + max_increase * (1 - exp(-fabs(field) / saturation_field)))


def first_resonance_clamped(bending_stiffness: Scalar, mass_per_length: Scalar,
                            length: Scalar) -> Scalar:
    """First natural frequency [Hz] of the undamped clamped-free T-beam (A.26):
    (beta_1 L)^2 / (2 pi L^2) sqrt(EI / (rho A)), beta_1 L = 1.8751."""
    return (CLAMPED_FREE_ROOT**2 / (2 * math.pi * length**2)
            * (bending_stiffness / mass_per_length) ** 0.5)


def _mode_functions(beta: complex, x: float, order: int) -> np.ndarray:
    """d^order/dx^order of (cos, sin, cosh, sinh)(beta x), order 0-3."""
    c, sn = np.cos(beta * x), np.sin(beta * x)
    ch, sh = np.cosh(beta * x), np.sinh(beta * x)
    rows = {0: [c, sn, ch, sh], 1: [-sn, c, sh, ch], 2: [-c, -sn, ch, sh],
            3: [sn, -c, sh, ch]}
    return np.array(rows[order]) * beta**order


def tip_frequency_response(frequencies_hz: np.ndarray, bending_stiffness: float,
                           mass_per_length: float, length: float, moment_coefficient: float,
                           strain_rate_damping: float = 0.0,
                           rotational_base_stiffness: float = math.inf,
                           translational_base_stiffness: float = math.inf) -> np.ndarray:
    """Tip displacement per volt w(L, j omega) / V [m/V] of the T-beam with strain-rate
    damping on a compliant base, eqs. (A.27)-(A.31).

    With EI* = EI_eff + c_s s, beta^4 = -s^2 rho A / EI* (A.30) and
    w = C1 cos(beta x) + C2 sin(beta x) + C3 cosh(beta x) + C4 sinh(beta x) (A.29), the
    boundary conditions (A.18)-(A.21) with a free tip (primes: d/dx),
      EI* w2(0) + K_V V - k_R w1(0) = 0,   EI* w3(0) + k_T w(0) = 0,
      EI* w2(L) + K_V V = 0,               EI* w3(L) = 0,
    (w1, w2, w3 the first three derivatives) are solved as a 4 x 4 linear system at each
    frequency (the closed form (A.32)-(A.40) is printed garbled); the base rows are divided
    by k_R and k_T so that a rigid base (1/k = 0) reads w1(0) = 0, w(0) = 0. Numeric only:
    the response is complex."""
    inv_kr = 1 / rotational_base_stiffness
    inv_kt = 1 / translational_base_stiffness
    K, L = moment_coefficient, length
    out = np.empty(len(frequencies_hz), dtype=complex)
    for i, f in enumerate(np.asarray(frequencies_hz, dtype=float)):
        s = 2j * np.pi * f
        stiffness = bending_stiffness + strain_rate_damping * s
        beta = (-(s**2) * mass_per_length / stiffness) ** 0.25
        A = np.array([
            stiffness * inv_kr * _mode_functions(beta, 0.0, 2) - _mode_functions(beta, 0.0, 1),
            stiffness * inv_kt * _mode_functions(beta, 0.0, 3) + _mode_functions(beta, 0.0, 0),
            stiffness * _mode_functions(beta, L, 2),
            stiffness * _mode_functions(beta, L, 3),
        ])
        rhs = np.array([-K * inv_kr, 0.0, -K, 0.0], dtype=complex)
        out[i] = _mode_functions(beta, L, 0) @ np.linalg.solve(A, rhs)
    return out
