"""The flexure lengths of a LionFly designed for a given flapping stroke (App. B.1.1).

"The device [is] designed to flap at a maximum of 90 deg at resonance, which sets the
flexure lengths L_A, L_B, L_O for a given flexure thickness t_f": each hinge is made just
long enough that its largest bending over the stroke reaches the yield angle of (3.1),
theta_max = 2 sigma_y L / (E t), i.e. L_h = max|theta_h| E t / (2 sigma_y). The hinges are
unstrained at the initial flap angle phi_0 (reference 'operating'), so hinge O bends by
phi - phi_0 and hinges A and B by the change of their angles (3.9)-(3.10) along the rigid
slider-rocker's path (4.2). Since r2 and r3 (4.4)-(4.5) contain the lengths, the rule is
solved as a fixed point (it converges in a few iterations: the lengths change the
geometry little)."""

from __future__ import annotations

import numpy as np

from flapopt.components import slider_rocker as sr


def hinge_deflections(phi: np.ndarray, link_length: float, crank_length: float, r4: float,
                      lengths: dict[str, float], radius_factor: float, phi_ref: float
                      ) -> dict[str, np.ndarray]:
    """Bending of hinges O, A, B at flap angles phi from their unstrained state at phi_ref
    (rigid coupler) [rad]."""
    r2 = sr.rocker_length(crank_length, lengths["O"], lengths["A"], radius_factor)
    r3 = sr.coupler_length(link_length, lengths["A"], lengths["B"], radius_factor)
    r1_0 = sr.toggle_slider_position(r2, r3, r4)

    def angles(angle):
        x = sr.actuator_position(angle, r1_0, r2, r3, r4)
        return sr.hinge_angles(angle, x, r1_0, r2, r4)

    theta_a, theta_b = angles(np.asarray(phi, dtype=float))
    ref_a, ref_b = angles(phi_ref)
    return {"O": np.asarray(phi) - phi_ref, "A": theta_a - ref_a, "B": theta_b - ref_b}


def flexure_lengths_for_stroke(link_length: float, crank_length: float, r4: float,
                               thickness: float, youngs_modulus: float,
                               yield_strength: float, radius_factor: float,
                               phi_ref: float, half_stroke: float,
                               tolerance: float = 1e-12) -> dict[str, float]:
    """L_O, L_A, L_B [m] whose yield angle (3.1) equals their largest bending over the
    stroke phi_ref +- half_stroke."""
    phi = np.linspace(phi_ref - half_stroke, phi_ref + half_stroke, 2001)
    per_radian = youngs_modulus * thickness / (2 * yield_strength)
    lengths = {"O": half_stroke * per_radian, "A": half_stroke * per_radian,
               "B": half_stroke * per_radian}
    for _ in range(100):
        bending = hinge_deflections(phi, link_length, crank_length, r4, lengths,
                                    radius_factor, phi_ref)
        updated = {h: float(np.max(np.abs(bending[h]))) * per_radian for h in "OAB"}
        change = max(abs(updated[h] - lengths[h]) / lengths[h] for h in "OAB")
        lengths = updated
        if change < tolerance:
            return lengths
    raise ValueError("the flexure-length rule did not converge (the mechanism may not "
                     "reach the stroke)")
