"""T-beam actuator (Appendix A.1.3-A.1.4) and the energy optimum of Sec. 2.2.1."""


import numpy as np
import pytest
from flapopt.problems.tbeam_energy import EnergyProblem, Settings

from flapopt.components import tbeam

PZT5H_MODULUS, PZT5H_D31 = 64e9, -265e-12          # Table A.1.2
TABLE_2_3_1_MODULUS, TABLE_2_3_1_INERTIA = 63e9, 0.0371e-12   # E_PZT5H, I_T
OUTER = dict(s=1e-3, h=1e-3, b=245e-6, t=331e-6)    # Sec. 2.2.1 optimum, outer beams
LENGTH = 0.02


def test_table_2_3_1_stiffness_is_817_N_per_m():
    k = tbeam.pin_tip_stiffness(TABLE_2_3_1_MODULUS * TABLE_2_3_1_INERTIA, 20.2e-3, 1.63e-3)
    assert k == pytest.approx(817.0, rel=0.01)
    # without the pin the formula is the cantilever's 3 EI / L^3
    assert tbeam.pin_tip_stiffness(2.0, 0.02, 0.0) == pytest.approx(
        tbeam.tip_stiffness(2.0, 0.02), rel=1e-14)


def test_section_moment_of_the_optimal_outer_beam_is_near_table_2_3_1():
    """The purely elastic section of b = 245 um, t = 331 um gives 0.0365 mm^4, 1.5 % below
    the tabulated I_T = 0.0371 mm^4 (the table does not say how it was computed)."""
    inertia = tbeam.effective_moment("web", **OUTER, coupling=0.0)
    assert inertia == pytest.approx(TABLE_2_3_1_INERTIA, rel=0.02)


@pytest.mark.parametrize("s, h", [(1e-3, 1e-3), (2e-3, 0.5e-3)])
def test_section_identities(s, h):
    # a rectangle (the web fills the width): centroid at mid-height, I = s h^3 / 12
    assert tbeam.neutral_axis_depth(s, h, s, 0.3 * h) == pytest.approx(h / 2, rel=1e-14)
    assert sum(tbeam.out_of_plane_moments(s, h, s, 0.3 * h)) == pytest.approx(
        s * h**3 / 12, rel=1e-14)
    assert tbeam.in_plane_moment(s, h, s, 0.3 * h) == pytest.approx(s**3 * h / 12, rel=1e-14)
    # flanges as thick as the beam: a rectangle again
    assert tbeam.neutral_axis_depth(s, h, 0.4 * s, h) == pytest.approx(h / 2, rel=1e-14)
    # a symmetric section has no piezoelectric moment from its full-height web
    assert tbeam.moment_per_volt("web", s, h, s, 0.3 * h, 64e9, -265e-12) == pytest.approx(
        0.0, abs=1e-18)
    # parallel-axis theorem: the web's moment about the top equals I + A e^2
    b, t = 0.3 * s, 0.25 * h
    e = tbeam.neutral_axis_depth(s, h, b, t)
    area = tbeam.web_area(b, h) + tbeam.flange_area(s, b, t)
    about_top = b * h**3 / 3 + (s - b) * t**3 / 3
    assert sum(tbeam.out_of_plane_moments(s, h, b, t)) + area * e**2 == pytest.approx(
        about_top, rel=1e-12)


def test_compliant_base_blocking_force_tends_to_the_clamped_value():
    K, V, EI = tbeam.moment_per_volt("web", **OUTER, modulus=PZT5H_MODULUS, d31=PZT5H_D31), \
        1000.0, PZT5H_MODULUS * tbeam.effective_moment("web", **OUTER)
    clamped = 3 * K * V / (2 * LENGTH)                                   # (A.10) form
    assert tbeam.blocking_force(K, V, LENGTH, EI) == pytest.approx(clamped, rel=1e-14)
    assert tbeam.blocking_force(K, V, LENGTH, EI, 1e12, 1e15) == pytest.approx(clamped,
                                                                               rel=1e-6)
    soft = tbeam.blocking_force(K, V, LENGTH, EI, 50.0, 1e5)
    assert abs(soft) < abs(clamped)
    # F_b / w_f is the cantilever's tip stiffness 3 EI / L^3
    ratio = clamped / tbeam.free_tip_displacement(K, V, LENGTH, EI)
    assert ratio == pytest.approx(tbeam.tip_stiffness(EI, LENGTH), rel=1e-14)


def test_in_plane_blocking_force_over_free_displacement_is_the_in_plane_stiffness():
    g = dict(s=1e-3, h=1e-3, b=245e-6, t=331e-6)
    v = tbeam.in_plane_free_displacement(**g, length=LENGTH, d31=PZT5H_D31, voltage=300.0)
    F = tbeam.in_plane_blocking_force(g["s"], g["b"], g["t"], LENGTH, PZT5H_MODULUS,
                                      PZT5H_D31, 300.0)
    stiffness = 3 * PZT5H_MODULUS * tbeam.in_plane_moment(**g) / LENGTH**3
    assert F / v == pytest.approx(stiffness, rel=1e-12)


def test_field_enhanced_d31_rises_to_forty_percent():
    assert tbeam.field_enhanced_d31(PZT5H_D31, 0.0) == PZT5H_D31
    assert tbeam.field_enhanced_d31(PZT5H_D31, 5e6) == pytest.approx(1.4 * PZT5H_D31,
                                                                     rel=1e-6)


def test_dynamic_response_static_limit_and_first_resonance():
    EI = PZT5H_MODULUS * tbeam.effective_moment("web", **OUTER)
    rho_A = 7500 * (tbeam.web_area(OUTER["b"], OUTER["h"])
                    + tbeam.flange_area(OUTER["s"], OUTER["b"], OUTER["t"]))
    K = tbeam.moment_per_volt("web", **OUTER, modulus=PZT5H_MODULUS, d31=PZT5H_D31)
    static = tbeam.tip_frequency_response([0.01], EI, rho_A, LENGTH, K)[0]
    assert abs(static) == pytest.approx(abs(tbeam.free_tip_displacement(K, 1.0, LENGTH, EI)),
                                        rel=1e-8)
    f1 = tbeam.first_resonance_clamped(EI, rho_A, LENGTH)
    frequencies = np.linspace(0.8 * f1, 1.2 * f1, 4001)
    response = tbeam.tip_frequency_response(frequencies, EI, rho_A, LENGTH, K,
                                            strain_rate_damping=1e-7 * EI)   # loss factor ~1e-3
    peak = frequencies[np.argmax(np.abs(response))]
    assert peak == pytest.approx(f1, abs=2 * (frequencies[1] - frequencies[0]))
    soft_base = tbeam.tip_frequency_response(frequencies, EI, rho_A, LENGTH, K, 1e-7 * EI,
                                             rotational_base_stiffness=30.0,
                                             translational_base_stiffness=1e6)
    assert frequencies[np.argmax(np.abs(soft_base))] < f1 - 10 * (frequencies[1] - frequencies[0])


def _settings(coupling: bool) -> Settings:
    return Settings(length="2 cm", height="1 mm", field="1 V/um",
                    electromechanical_coupling=coupling,
                    beams={"outer": {"width": "1 mm"}, "centre": {"width": "2 mm"}})


@pytest.mark.parametrize("width, web, flange", [(1e-3, 245.0, 331.0), (2e-3, 490.0, 331.0)])
def test_energy_optimum_is_the_dissertations(width, web, flange):
    b, t, energy = EnergyProblem(_settings(True)).solve(width)
    assert b == pytest.approx(web, rel=0.03)
    assert t == pytest.approx(flange, rel=0.03)
    # no thickness pair on a grid around the optimum gives more energy
    problem = EnergyProblem(_settings(True))
    for db, dt in ((1.02, 1.0), (0.98, 1.0), (1.0, 1.02), (1.0, 0.98)):
        assert float(problem.energy(b * db, t * dt, width)) <= energy


def test_elastic_energy_optimum_is_a_quarter_width_and_a_third_height():
    """Without the k31^2 stiffening E ~ K_V^2 / I is largest at b = s / 4, t = h / 3."""
    b, t, _ = EnergyProblem(_settings(False)).solve(1e-3)
    assert b == pytest.approx(250.0, rel=1e-5)
    assert t == pytest.approx(1000.0 / 3, rel=1e-5)
