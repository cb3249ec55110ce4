"""Linear dynamics against Sec. 3.4.2 and 4.3.1 and the closed forms (3.23-3.25, 4.21-4.23)."""

import math

import casadi as ca
import numpy as np
import pytest

from flapopt.analysis.linear import Linearizer
from flapopt.analysis.statics import StaticSolver, rest_guess
from flapopt.components import slider_rocker as sr
from flapopt.models import build_model


def _linear(device, environment, kinematics="exact", air_model="tuned_damping"):
    """The dissertation's linear model: in air, the tuned air damping and no aerodynamic
    forces (Sec. 4.3.1)."""
    model = build_model(device, environment, kinematics, air_model=air_model)
    p = model.parameter_vector(device.parameters)
    rest = StaticSolver(model).solve(0.0, p, rest_guess(model, device.parameters))
    assert rest.converged
    return Linearizer(model).at(rest.q, 0.0, p), model, p


def test_lf1203_modes_near_38_and_135_hz(lf1203):
    # Sec. 4.3.1: first mode near 38 Hz; second near 135 Hz, which the dissertation's model
    # slightly over-predicts. Ours: 37.8 / 143.7 Hz (vacuum), 36.6 / 140.8 Hz (air).
    vac, _, _ = _linear(lf1203, "vacuum")
    air, _, _ = _linear(lf1203, "air")
    f_vac, _ = vac.natural_frequencies()
    f_air, _ = air.natural_frequencies()
    assert f_vac[0] == pytest.approx(38.0, rel=0.05)
    assert f_air[0] == pytest.approx(38.0, rel=0.05)
    assert f_vac[1] == pytest.approx(135.0, rel=0.08)
    assert f_air[1] == pytest.approx(135.0, rel=0.08)
    assert f_air[0] < f_vac[0] and f_air[1] < f_vac[1]


@pytest.mark.xfail(strict=True, reason="known gap: LF07 flap mode 34-35 Hz vs 50 Hz measured")
def test_lf07_resonance_near_50_hz(lf07):
    air, _, _ = _linear(lf07, "air")
    f = np.linspace(10, 200, 1901)
    assert f[np.argmax(np.abs(air.frequency_response(f)[:, 0]))] == pytest.approx(50, rel=0.05)


@pytest.mark.xfail(strict=True, reason="known gap: LF07 X/V zero 45.6 Hz vs 53 Hz measured")
def test_lf07_actuator_zero_near_53_hz(lf07):
    air, _, _ = _linear(lf07, "air")
    assert air.zeros_hz("x")[0] == pytest.approx(53, rel=0.05)


def test_lf07_linearised_transmission_is_the_taylor_quadratic_about_the_flat_state(lf07):
    """kinematics 'linearised': U replaced by its second-order expansion about the
    as-fabricated flat state (phi = 0, x = 0), prestress included: equal value, gradient
    and Hessian there, a constant Hessian everywhere."""
    full, _, _ = _linear(lf07, "vacuum")
    nonlinear = build_model(lf07, "vacuum", "exact")
    linear = build_model(lf07, "vacuum", "linearised")
    p = nonlinear.parameter_vector(lf07.parameters)
    flat = np.zeros(2)
    assert float(linear.potential(flat, p)) == pytest.approx(
        float(nonlinear.potential(flat, p)), rel=1e-12)
    np.testing.assert_allclose(np.asarray(linear.potential_gradient(flat, p)).ravel(),
                               np.asarray(nonlinear.potential_gradient(flat, p)).ravel(),
                               rtol=1e-10)
    hessian = ca.Function("H", [linear.symbols["q"], linear.symbols["p"]],
                          [ca.jacobian(linear.potential_gradient(linear.symbols["q"],
                                                                 linear.symbols["p"]),
                                       linear.symbols["q"])])
    exact = ca.Function("H", [nonlinear.symbols["q"], nonlinear.symbols["p"]],
                        [ca.jacobian(nonlinear.potential_gradient(nonlinear.symbols["q"],
                                                                  nonlinear.symbols["p"]),
                                     nonlinear.symbols["q"])])
    np.testing.assert_allclose(np.asarray(hessian(flat, p)), np.asarray(exact(flat, p)),
                               rtol=1e-9)
    np.testing.assert_allclose(np.asarray(hessian([0.05, 2e-5], p)),
                               np.asarray(hessian(flat, p)), rtol=1e-12)
    # the linearised model is stiffer than the full one at its equilibrium (3.2 deg):
    # the preloaded linkage softens as it leaves the flat state
    linearised, _, _ = _linear(lf07, "vacuum", "linearised")
    assert linearised.natural_frequencies()[0][0] > full.natural_frequencies()[0][0]


def test_lf07_zero_near_53_hz_with_the_mechanism_linearised_about_the_flat_state(lf07):
    air, _, _ = _linear(lf07, "air", "linearised")
    assert air.zeros_hz("x")[0] == pytest.approx(53, rel=0.05)      # 54.3 Hz


@pytest.mark.xfail(strict=True, reason="known gap: linearised about the flat state the LF07 "
                                       "resonance is 53.1 Hz, 6 % above 50 Hz")
def test_lf07_resonance_near_50_hz_with_the_mechanism_linearised_about_the_flat_state(lf07):
    air, _, _ = _linear(lf07, "air", "linearised")
    f = np.linspace(10, 200, 1901)
    assert f[np.argmax(np.abs(air.frequency_response(f)[:, 0]))] == pytest.approx(50, rel=0.05)


def test_lf07_state_space_equals_closed_forms_3_23_to_3_25(lf07):
    system, _, _ = _linear(lf07, "air")
    J, m = system.M[0, 0], system.M[1, 1]
    c_O, c_act = system.C[0, 0], system.C[1, 1]
    k11, k12, k22 = system.K[0, 0], system.K[0, 1], system.K[1, 1]
    G = system.B[1]
    assert system.M[0, 1] == 0 and system.B[0] == 0
    f = np.array([12.0, 33.0, 47.0, 90.0, 180.0])
    s = 2j * np.pi * f
    D = (s**2 + c_O / J * s + k11 / J) * (s**2 + c_act / m * s + k22 / m) - k12**2 / (J * m)
    phi = (-k12 * G / (J * m)) / D
    x = (s**2 + c_O / J * s + k11 / J) * G / m / D
    H = system.frequency_response(f)
    np.testing.assert_allclose(H[:, 0], phi, rtol=1e-9)
    np.testing.assert_allclose(H[:, 1], x, rtol=1e-9)
    # the zero of X/V is the root of s^2 + (c_O/J) s + k11/J
    assert system.zeros_hz("x")[0] == pytest.approx(math.sqrt(k11 / J) / (2 * math.pi), rel=1e-8)


def test_lf1203_vacuum_state_space_equals_closed_forms_4_21_to_4_23(lf1203):
    system, _, _ = _linear(lf1203, "vacuum")
    (J_phi, J_pp), (_, J_psi) = system.M
    c_phi, c_psi = np.diag(system.C)
    k_phi, k_psi = np.diag(system.K)
    G_over_a = system.B[0]
    f = np.array([15.0, 37.0, 80.0, 140.0, 190.0])
    s = 2j * np.pi * f
    rot = s**2 + c_psi / J_psi * s + k_psi / J_psi
    D = rot * (s**2 + c_phi / J_phi * s + k_phi / J_phi) - J_pp**2 * s**4 / (J_phi * J_psi)
    H = system.frequency_response(f)
    # (4.21) with G_act a^-1 (the input of 4.19); (4.22) with the sign of this frame
    np.testing.assert_allclose(H[:, 0], G_over_a / J_phi * rot / D, rtol=1e-9)
    np.testing.assert_allclose(H[:, 1], -G_over_a * J_pp / (J_phi * J_psi) * s**2 / D, rtol=1e-9)


def test_lagrangian_equals_hand_written_4_16(lf1203):
    """The linear-transmission model derived from energies equals (4.16) typed by hand
    from the table values, with the reflected actuator mass m_eq / a^2 added to J_phi."""
    model = build_model(lf1203, "vacuum", "linearised")
    p = model.parameter_vector(lf1203.parameters)
    d, P = lf1203.derived(), lf1203.parameters
    a = d["transmission.amplification"]
    r1_0, r2, r3, r4 = (d[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4"))
    phi0 = P["transmission.initial_flap_angle"]

    def angles(phi):
        x = sr.actuator_position(phi, r1_0, r2, r3, r4)
        return sr.hinge_angles(phi, x, r1_0, r2, r4)

    h = 1e-6
    dA, dB = ((u - v) / (2 * h) for u, v in zip(angles(phi0 + h), angles(phi0 - h), strict=True))
    k_phi = (d["actuator.stiffness"] / a**2 + d["flexures.O.stiffness"]
             + d["flexures.A.stiffness"] * dA**2 + d["flexures.B.stiffness"] * dB**2)
    J = np.array([[P["wing.mass_properties.inertia_yy"] + P["wing.spar.inertia_yy"]
                   + d["actuator.equivalent_mass"] / a**2, P["wing.mass_properties.inertia_xy"]],
                  [P["wing.mass_properties.inertia_xy"], P["wing.mass_properties.inertia_xx"]]])
    C = np.diag([P["damping.flap.vacuum"], P["damping.pitch.vacuum"]])
    K = np.diag([k_phi, d["wing.pitch_hinge.stiffness"]])
    B = np.array([d["actuator.force_gain"] / a, 0.0])
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = np.array([phi0, 0.0]) + rng.normal(scale=0.3, size=2)
        qd = rng.normal(scale=200.0, size=2)
        V = rng.uniform(-150, 150)
        hand = np.linalg.solve(J, B * V - C @ qd - K @ (q - [phi0, 0.0]))
        derived = np.asarray(model.acceleration(q, qd, V, p)).ravel()
        np.testing.assert_allclose(derived, hand, rtol=1e-6)
