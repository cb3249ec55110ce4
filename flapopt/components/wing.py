"""Wing geometry: planform, mass, inertias, added inertias and centre of pressure
(Mateti Sec. 3.3.2 and 4.2.3; Ellington 1984).

Frames and signs (Fig. 4.2.2). O is the intersection of the flap axis and the pitch
(rotation) axis x. The wing root O' sits at (x_r, y_r) from O; r runs along the span from
O' and y' across the chord. The leading edge is at y = y_r + y_LE(r) and the trailing edge
at y = y_r + y_LE(r) - c(r) (eqs. 4.34-4.35), so a wing behind its pitch axis has y < 0.
A point's velocity normal to the wing is  phi' (x_r + r) cos(psi) + psi' y , which makes
the product of inertia J_xy = int (x_r + r) y dm negative for such a wing (Table 4.3.4:
J_xy = -461.07 mg mm^2, J_xy,am = -37.29 mg mm^2).

Spanwise coordinates are made non-dimensional by the span R and chordwise ones by the
mean chord c_bar = A / R (hats). A planform is numeric data; span, chord, offsets and
densities may be CasADi symbols.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from flapopt.mathops import Scalar, fabs, is_symbolic, sqrt, weighted_sum

_GAUSS_POINTS = 4


@dataclass(frozen=True)
class Planform:
    """Non-dimensional planform: chord c_hat(r_hat) and leading-edge offset y_LE_hat(r_hat),
    piecewise linear between stations, with a composite Gauss-Legendre rule on [0, 1].

    The stations are normalised so that int_0^1 c_hat dr_hat = 1 (c_bar = A / R).
    """

    stations: np.ndarray
    chord: np.ndarray
    leading_edge: np.ndarray
    nodes: np.ndarray
    weights: np.ndarray
    chord_at_nodes: np.ndarray
    leading_edge_at_nodes: np.ndarray

    def integrate(self, integrand) -> Scalar:
        """int_0^1 integrand(r_hat, c_hat, y_LE_hat) dr_hat by the planform's quadrature.

        When the integrand is symbolic (its closure holds CasADi symbols, as when a model
        is built: the parameters are symbols) it is evaluated once on the column of all
        nodes, which CasADi does in C++ rather than node by node in Python (an LF1203
        model then builds in about 20 ms instead of 250 ms, to the same expression
        graph); otherwise node by node, so that NumPy arrays broadcast as before."""
        first = integrand(float(self.nodes[0]), float(self.chord_at_nodes[0]),
                          float(self.leading_edge_at_nodes[0]))
        if is_symbolic(first):
            values = integrand(ca.DM(self.nodes), ca.DM(self.chord_at_nodes),
                               ca.DM(self.leading_edge_at_nodes))
            return ca.dot(ca.DM(self.weights), values)
        values = [
            integrand(float(r), float(c), float(y))
            for r, c, y in zip(
                self.nodes, self.chord_at_nodes, self.leading_edge_at_nodes, strict=True
            )
        ]
        return weighted_sum(self.weights, values)


def planform_from_table(
    radius: np.ndarray, chord: np.ndarray, leading_edge: np.ndarray
) -> tuple[Planform, float, float]:
    """Planform from stations r (from the wing root O'), chord c(r) and leading-edge
    offset y_LE(r), all in metres. Returns the planform, the span R and the mean chord."""
    radius, chord, leading_edge = (
        np.asarray(a, dtype=float) for a in (radius, chord, leading_edge)
    )
    if radius[0] != 0.0:
        raise ValueError("the first planform station must be at the wing root, r = 0")
    span = float(radius[-1])
    area = float(np.trapezoid(chord, radius))
    mean_chord = area / span
    stations = radius / span
    gauss_x, gauss_w = np.polynomial.legendre.leggauss(_GAUSS_POINTS)
    lo, hi = stations[:-1, None], stations[1:, None]
    nodes = (lo + (hi - lo) * (gauss_x + 1) / 2).ravel()
    weights = ((hi - lo) * gauss_w / 2).ravel()
    c_hat = chord / mean_chord
    y_hat = leading_edge / mean_chord
    planform = Planform(
        stations=stations,
        chord=c_hat,
        leading_edge=y_hat,
        nodes=nodes,
        weights=weights,
        chord_at_nodes=np.interp(nodes, stations, c_hat),
        leading_edge_at_nodes=np.interp(nodes, stations, y_hat),
    )
    return planform, span, mean_chord


def rectangular_planform() -> Planform:
    """The simplified rectangular wing of Sec. 5.1.2 (Fig. 5.1.2): c_hat = 1, y_LE = 0."""
    planform, _, _ = planform_from_table(np.array([0.0, 1.0]), np.ones(2), np.zeros(2))
    return planform


def flap_second_moment(planform: Planform, root_offset_x: Scalar, span: Scalar) -> Scalar:
    """int_0^1 (r_hat + x_r_hat)^2 c_hat dr_hat, the integral of (4.27) and (4.24) about O."""
    a = root_offset_x / span
    return planform.integrate(lambda r, c, y: (r + a) ** 2 * c)


def spanwise_center_of_pressure(
    planform: Planform, span: Scalar, root_offset_x: Scalar
) -> Scalar:
    """Spanwise centre of pressure r_cp,x measured from O [m], eq. (4.24) with the second
    moment taken about the flap axis: r_cp,x = R sqrt(int (r_hat + x_r_hat)^2 c_hat dr_hat),
    consistent with the force integral of (4.27). Table 4.3.4 gives 13.43 mm for LF1203."""
    return span * sqrt(flap_second_moment(planform, root_offset_x, span))


def chordwise_pressure_moments(
    planform: Planform,
    span: Scalar,
    mean_chord: Scalar,
    root_offset_x: Scalar,
    root_offset_y: Scalar,
) -> tuple[Scalar, Scalar]:
    """The two force-weighted planform integrals of the chordwise centre of pressure
    (4.25)-(4.26), non-dimensional: (offset, spread) with

        offset = int (y_r_hat + y_LE_hat) (r_hat + x_r_hat)^2 c_hat / int (r_hat + x_r_hat)^2 c_hat
        spread = int (r_hat + x_r_hat)^2 c_hat^2 / int (r_hat + x_r_hat)^2 c_hat,

    constant for a wing, so that r_cp,y(alpha) costs two multiplications per time step."""
    a = root_offset_x / span
    b = root_offset_y / mean_chord
    denominator = planform.integrate(lambda r, c, y: (r + a) ** 2 * c)
    offset = planform.integrate(lambda r, c, y: (b + y) * (r + a) ** 2 * c) / denominator
    spread = planform.integrate(lambda r, c, y: (r + a) ** 2 * c * c) / denominator
    return offset, spread


def center_of_pressure_from_moments(
    mean_chord: Scalar, offset: Scalar, spread: Scalar, angle_of_attack: Scalar
) -> Scalar:
    """r_cp,y [m] from the moments of `chordwise_pressure_moments`:
    y'_cp_hat(r, alpha) = -c_hat (0.82 |alpha| / pi + 0.05) (Dickson et al. 2006), so
    r_cp,y = c_bar (offset - (0.82 |alpha| / pi + 0.05) spread)."""
    return mean_chord * (offset - (0.82 * fabs(angle_of_attack) / math.pi + 0.05) * spread)


def chordwise_center_of_pressure(
    planform: Planform,
    span: Scalar,
    mean_chord: Scalar,
    root_offset_x: Scalar,
    root_offset_y: Scalar,
    angle_of_attack: Scalar,
) -> Scalar:
    """Chordwise centre of pressure r_cp,y in the xy frame [m], eqs. (4.25)-(4.26): the
    chordwise position y'_cp_hat(r, alpha) averaged with the force weight
    (r_hat + x_r_hat)^2 c_hat over the span."""
    offset, spread = chordwise_pressure_moments(planform, span, mean_chord, root_offset_x,
                                                root_offset_y)
    return center_of_pressure_from_moments(mean_chord, offset, spread, angle_of_attack)


def rotational_damping_arm(planform: Planform, mean_chord: Scalar, root_offset_y: Scalar) -> Scalar:
    """Non-dimensional moment arm y_rd_hat of the rotational damping, eqs. (4.34)-(4.36).

    y1 = y_r + y_LE (leading edge), y0 = y1 - c (trailing edge),
    y_rd = 1/4 int (|y1| y1^3 - |y0| y0^3) dr_hat.
    """
    b = root_offset_y / mean_chord

    def integrand(r, c, y):
        y1 = b + y
        y0 = y1 - c
        return (fabs(y1) * y1**3 - fabs(y0) * y0**3) / 4

    return planform.integrate(integrand)


def added_inertias(
    planform: Planform,
    span: Scalar,
    mean_chord: Scalar,
    root_offset_x: Scalar,
    root_offset_y: Scalar,
    air_density: Scalar,
) -> tuple[Scalar, Scalar, Scalar]:
    """Added (apparent-mass) inertias (J_yy,am, J_xy,am, J_xx,am) of a thin flat wing
    [kg m^2], eqs. (3.13)-(3.14) and (4.37)-(4.40).

    dm_am = pi/4 rho c^2 dr per strip, centred at mid-chord y_mid = y_r + y_LE - c/2
    (y_h = -y_mid of 4.40):
      J_yy,am = pi/4 rho c_bar^2 R^3 int (r_hat + x_r_hat)^2 c_hat^2 dr_hat
      J_xy,am = pi/4 rho c_bar^3 R^2 int (r_hat + x_r_hat) y_mid_hat c_hat^2 dr_hat
      J_xx,am = pi/4 rho c_bar^4 R int (y_mid_hat^2 + c_hat^2/32) c_hat^2 dr_hat
    The printed prefactors of (4.38)-(4.39) lack powers of c_bar; these are the
    dimensionally consistent ones. J_xx,am keeps the c^2/32 term of the middle expression of
    (4.39), the strip's own pitch added inertia; the sign of J_xy,am follows the module's
    frame (negative for a wing behind its pitch axis, as in Table 4.3.4).
    """
    a = root_offset_x / span
    b = root_offset_y / mean_chord
    factor = math.pi / 4 * air_density

    def y_mid(c, y):
        return b + y - c / 2

    i_yy = planform.integrate(lambda r, c, y: (r + a) ** 2 * c**2)
    i_xy = planform.integrate(lambda r, c, y: (r + a) * y_mid(c, y) * c**2)
    i_xx = planform.integrate(lambda r, c, y: (y_mid(c, y) ** 2 + c**2 / 32) * c**2)
    return (
        factor * mean_chord**2 * span**3 * i_yy,
        factor * mean_chord**3 * span**2 * i_xy,
        factor * mean_chord**4 * span * i_xx,
    )


def areal_density(
    membrane_thickness: Scalar,
    membrane_density: Scalar,
    vein_thickness: Scalar,
    vein_density: Scalar,
    vein_area_fraction: Scalar,
) -> Scalar:
    """Mass per unit area of a veined wing [kg/m^2]: the veins, at their own thickness, take
    a fraction of the planform and the membrane the rest."""
    return (1 - vein_area_fraction) * membrane_density * membrane_thickness + (
        vein_area_fraction * vein_density * vein_thickness
    )


def wing_mass_properties(
    planform: Planform,
    span: Scalar,
    mean_chord: Scalar,
    root_offset_x: Scalar,
    root_offset_y: Scalar,
    mass_per_area: Scalar,
) -> tuple[Scalar, Scalar, Scalar, Scalar]:
    """Mass and inertias (m_w, J_yy, J_xy, J_xx) of a wing of uniform areal density
    [kg, kg m^2], in the frame of this module (J_yy about the flap axis, J_xx about the
    pitch axis, J_xy = int (x_r + r) y dm)."""
    a = root_offset_x / span
    b = root_offset_y / mean_chord
    area = span * mean_chord
    i_yy = planform.integrate(lambda r, c, y: (r + a) ** 2 * c)
    i_xy = planform.integrate(lambda r, c, y: (r + a) * (b + y - c / 2) * c)
    i_xx = planform.integrate(lambda r, c, y: ((b + y) ** 3 - (b + y - c) ** 3) / 3)
    return (
        mass_per_area * area,
        mass_per_area * mean_chord * span**3 * i_yy,
        mass_per_area * mean_chord**2 * span**2 * i_xy,
        mass_per_area * mean_chord**3 * span * i_xx,
    )
