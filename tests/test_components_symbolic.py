"""Every component gives the same value for float and CasADi SX input, and CasADi's
gradient matches a central finite difference."""

import casadi as ca
import numpy as np
import pytest

from flapopt.components import aerodynamics as aero
from flapopt.components import bimorph, flexure, tbeam, wing
from flapopt.components import slider_rocker as sr

PLANFORM, _, _ = wing.planform_from_table(
    np.array([0.0, 5e-3, 10e-3, 20e-3]), np.array([4e-3, 6e-3, 6.5e-3, 3e-3]),
    np.array([0.0, -0.3e-3, -0.8e-3, -2e-3]))

# (function, arguments at which to test) -- every argument is differentiated
CASES = {
    "flexure_stiffness": (flexure.flexure_stiffness, (2.3e-3, 24.7e-6, 1e-3, 2.8e9)),
    "flexure_width_for_stiffness": (flexure.flexure_width_for_stiffness,
                                    (44e-6, 25e-6, 1e-3, 2.8e9)),
    "max_bending_angle": (flexure.max_bending_angle, (1e-3, 25e-6, 2.8e9, 86e6)),
    "critical_buckling_load": (flexure.critical_buckling_load, (2.3e-3, 25e-6, 1e-3, 2.8e9)),
    "effective_bending_stiffness": (bimorph.effective_bending_stiffness,
                                    (2e-3, 135e-6, 115e-6, 63e9, 2e9)),
    "actuator_stiffness": (bimorph.actuator_stiffness, (5.8e-4, 13.84e-3)),
    "blocking_force_gain": (bimorph.blocking_force_gain,
                            (5.8e-4, 13.84e-3, 135e-6, 115e-6, 63e9, 2e9, -274e-12)),
    "free_tip_displacement": (bimorph.free_tip_displacement,
                              (100.0, 9.5e-3, 135e-6, 115e-6, 63e9, 2e9, -274e-12)),
    "blocking_force": (bimorph.blocking_force,
                       (100.0, 2e-3, 9.5e-3, 135e-6, 115e-6, 63e9, 2e9, -274e-12)),
    "field_dependent_d31": (lambda a, e: bimorph.field_dependent_d31(-274e-12, a, e),
                            (4.5e-22, 7e5)),
    "rocker_length": (sr.rocker_length, (0.75e-3, 1e-3, 1e-3, 0.8517)),
    "coupler_length": (sr.coupler_length, (3.25e-3, 1e-3, 0.25e-3, 0.8517)),
    "toggle_slider_position": (sr.toggle_slider_position, (1.4534e-3, 4.1388e-3, 0.77e-3)),
    "flap_angle": (sr.flap_angle, (53e-6, 2.5726e-3, 1.4534e-3, 4.1388e-3, 0.77e-3)),
    "actuator_position": (sr.actuator_position, (0.05, 2.5726e-3, 1.4534e-3, 4.1388e-3, 0.77e-3)),
    "amplification": (sr.amplification, (0.05, 53e-6, 2.5726e-3, 1.4534e-3, 0.77e-3)),
    "hinge_angle_A": (lambda *a: sr.hinge_angles(*a)[0], (0.05, 53e-6, 2.57e-3, 1.45e-3, 7.7e-4)),
    "hinge_angle_B": (lambda *a: sr.hinge_angles(*a)[1], (0.05, 53e-6, 2.57e-3, 1.45e-3, 7.7e-4)),
    "assembly_margin": (sr.assembly_margin, (3.25e-3, 0.75e-3, 0.77e-3, 1e-3, 1e-3, 0.25e-3, 0.85)),
    "toggle_flap_angle": (sr.toggle_flap_angle, (2.5726e-3, 0.77e-3)),
    "spanwise_center_of_pressure": (lambda R, xr: wing.spanwise_center_of_pressure(PLANFORM, R, xr),
                                    (20e-3, 3e-3)),
    "chordwise_center_of_pressure": (
        lambda R, c, xr, yr, a: wing.chordwise_center_of_pressure(PLANFORM, R, c, xr, yr, a),
        (20e-3, 5.8e-3, 3e-3, -0.21e-3, 0.7)),
    "rotational_damping_arm": (lambda c, yr: wing.rotational_damping_arm(PLANFORM, c, yr),
                               (5.8e-3, -0.21e-3)),
    "added_inertia_yy": (lambda *a: wing.added_inertias(PLANFORM, *a)[0],
                         (20e-3, 5.8e-3, 3e-3, -0.21e-3, 1.28)),
    "added_inertia_xy": (lambda *a: wing.added_inertias(PLANFORM, *a)[1],
                         (20e-3, 5.8e-3, 3e-3, -0.21e-3, 1.28)),
    "added_inertia_xx": (lambda *a: wing.added_inertias(PLANFORM, *a)[2],
                         (20e-3, 5.8e-3, 3e-3, -0.21e-3, 1.28)),
    "areal_density": (wing.areal_density, (1e-6, 1289.0, 30e-6, 1190.0, 0.25)),
    "wing_inertia_xx": (lambda *a: wing.wing_mass_properties(PLANFORM, *a)[3],
                        (20e-3, 5.8e-3, 3e-3, -0.21e-3, 0.05)),
    "wing_inertia_xy": (lambda *a: wing.wing_mass_properties(PLANFORM, *a)[2],
                        (20e-3, 5.8e-3, 3e-3, -0.21e-3, 0.05)),
    "lift_coefficient": (aero.lift_coefficient, (0.6,)),
    "drag_coefficient": (aero.drag_coefficient, (0.6,)),
    "normal_force_coefficient": (aero.normal_force_coefficient, (0.6,)),
    "normal_force_coefficient_sine": (aero.normal_force_coefficient_sine, (0.6, 3.4)),
    "normal_force": (aero.normal_force, (300.0, 3.0, 1.28, 5.8e-3, 20e-3, 0.45)),
    "lift_force": (aero.lift_force, (1e-3, 0.4)),
    "rotational_damping_moment": (aero.rotational_damping_moment,
                                  (-200.0, 5.0, 1.28, 5.8e-3, 20e-3, 0.6)),
    "tbeam_neutral_axis_depth": (tbeam.neutral_axis_depth, (1e-3, 1e-3, 245e-6, 331e-6)),
    "tbeam_effective_moment": (lambda *a: tbeam.effective_moment("web", *a),
                               (1e-3, 1e-3, 245e-6, 331e-6, 0.15)),
    "tbeam_moment_per_volt": (lambda *a: tbeam.moment_per_volt("web", *a),
                              (1e-3, 1e-3, 245e-6, 331e-6, 64e9, -265e-12)),
    "tbeam_dual_flange_moment_per_volt": (
        lambda *a: tbeam.moment_per_volt("dual_flange", *a),
        (1e-3, 1e-3, 245e-6, 331e-6, 64e9, -265e-12)),
    "tbeam_blocking_force": (tbeam.blocking_force, (7e-7, 1e3, 0.02, 2.3e-3, 50.0, 1e5)),
    "tbeam_mechanical_energy": (tbeam.mechanical_energy, (7e-7, 1e3, 0.02, 2.3e-3)),
    "tbeam_in_plane_free_displacement": (tbeam.in_plane_free_displacement,
                                         (1e-3, 1e-3, 245e-6, 331e-6, 0.02, -265e-12, 300.0)),
    "tbeam_field_enhanced_d31": (tbeam.field_enhanced_d31, (-265e-12, 1e6, 0.4, 0.25e6)),
    "tbeam_first_resonance": (tbeam.first_resonance_clamped, (2.3e-3, 3.7e-3, 0.02)),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_float_and_symbolic_agree_and_gradient_matches(name):
    fn, args = CASES[name]
    numeric = fn(*args)
    assert isinstance(numeric, float | np.floating)
    symbols = ca.SX.sym("a", len(args))
    expression = fn(*[symbols[i] for i in range(len(args))])
    assert isinstance(expression, ca.SX)
    evaluate = ca.Function("f", [symbols], [expression, ca.gradient(expression, symbols)])
    value, gradient = (np.asarray(v).ravel() for v in evaluate(np.array(args)))
    assert value[0] == pytest.approx(float(numeric), rel=1e-12, abs=1e-300)
    for i, a in enumerate(args):
        h = 1e-6 * abs(a)
        up, down = list(args), list(args)
        up[i], down[i] = a + h, a - h
        fd = (fn(*up) - fn(*down)) / (2 * h)
        assert gradient[i] == pytest.approx(fd, rel=1e-6, abs=1e-9 * abs(value[0]) / abs(a)), (
            f"d/d arg{i}")


def test_numpy_arrays_pass_through():
    widths = np.array([1e-3, 2e-3, 4e-3])
    k = flexure.flexure_stiffness(widths, 25e-6, 1e-3, 2.8e9)
    assert isinstance(k, np.ndarray) and k.shape == (3,)
    assert k[2] == pytest.approx(4 * k[0])
    assert isinstance(aero.lift_coefficient(np.linspace(0, 1, 5)), np.ndarray)


def test_bending_stiffness_of_a_uniform_section():
    # (3.7) with the shim as stiff as the PZT is the solid rectangle w h^3 / 12
    t_p, t_m, w, E = 100e-6, 50e-6, 2e-3, 60e9
    EI = bimorph.effective_bending_stiffness(w, t_p, t_m, E, E)
    assert EI == pytest.approx(E * w * (2 * t_p + t_m) ** 3 / 12, rel=1e-12)
