"""Derived quantities against the dissertation's tables, computed from the config inputs."""

import math

import pytest

from flapopt.components import slider_rocker as sr
from flapopt.devices.shared_derived import planform_of

rel = pytest.approx


def test_lf1203_flexure_stiffnesses_table_4_3_3(lf1203):
    d = lf1203.derived()
    assert d["flexures.A.stiffness"] == rel(18.43e-6, rel=5e-3)
    assert d["flexures.B.stiffness"] == rel(73.73e-6, rel=5e-3)
    assert d["flexures.O.stiffness"] == rel(44.88e-6, rel=5e-3)


def test_lf1203_pitch_hinge_stiffness_table_4_3_4(lf1203):
    # width chosen by (B.21) for an assumed 1 mm hinge length; k_psi = 44.05 uN m
    assert lf1203.derived()["wing.pitch_hinge.stiffness"] == rel(44.05e-6, rel=5e-3)


def test_actuator_of_table_4_3_2_from_table_3_4_1_bimorph(lf1203):
    # free length 13.84 mm of the 16 mm bimorph (Sec. 4.3)
    d = lf1203.derived()
    assert lf1203.parameters["actuator.free_length"] == 13.84e-3
    assert d["actuator.stiffness"] == rel(658.83, rel=1e-2)
    assert d["actuator.force_gain"] == rel(328.29e-6, rel=1e-2)


def test_lf1203_operating_point(lf1203):
    d = lf1203.derived()
    assert d["transmission.x_eq"] == rel(53.40e-6, rel=1e-2)
    assert d["transmission.amplification"] == rel(3.2e3, rel=5e-2)


def test_lf1203_toggle_angle_design_note(lf1203):
    # DESIGN.md: the toggle position sits at x = 0, phi ~ -16.7 deg absolute
    d = lf1203.derived()
    assert math.degrees(d["transmission.toggle_flap_angle"]) == rel(-16.7, abs=0.05)


def test_lf07_link_lengths_table_3_4_2(lf07):
    d = lf07.derived()
    assert d["transmission.r2"] == rel(0.99e-3, abs=0.005e-3)
    assert d["transmission.r1_0"] == rel(2.87e-3, abs=0.005e-3)
    assert d["transmission.r3"] == rel(3.86e-3, abs=0.005e-3)


def test_lf1203_mass_budget(lf1203):
    d = lf1203.derived()
    assert d["mass.total"] == rel(122.37e-6, rel=1e-3)  # 81.69 + 21.62 + 10.44 + 8.62 mg
    assert d["weight"] == rel(1.2e-3, rel=1e-2)
    assert d["weight"] == rel(1195e-6, rel=1e-2)  # Sec. 4.4


def test_lf1203_planform_reproduces_table_4_3_4(lf1203):
    from flapopt.components import wing

    d = lf1203.derived()
    assert d["wing.center_of_pressure_x"] == rel(13.43e-3, rel=1e-2)
    assert d["wing.area"] == rel(116.89e-6, rel=1e-2)
    assert d["wing.mean_chord"] == rel(5.82e-3, rel=1e-2)
    p = lf1203.parameters
    added = wing.added_inertias(planform_of(lf1203.config), d["wing.span"], d["wing.mean_chord"],
                                p["wing.root_offset_x"], p["wing.root_offset_y"],
                                p["environment.air_density"])
    assert added[0] == rel(117.84e-12, rel=1e-2)
    assert added[1] == rel(-37.29e-12, rel=1e-2)
    assert added[2] == rel(14.14e-12, rel=1e-2)


def test_flap_angle_and_its_inverse(lf1203):
    d = lf1203.derived()
    args = [d[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4")]
    for phi in (-0.2, 0.0, 0.05, 0.4, 0.8):
        x = sr.actuator_position(phi, *args)
        assert sr.flap_angle(x, *args) == rel(phi, abs=1e-12)


def test_amplification_equals_derivative_of_4_2(lf1203):
    d = lf1203.derived()
    r1_0, r2, r3, r4 = (d[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4"))
    x, h = 53.4e-6, 1e-9
    numeric = (sr.flap_angle(x + h, r1_0, r2, r3, r4) - sr.flap_angle(x - h, r1_0, r2, r3, r4)) / (
        2 * h)
    phi = sr.flap_angle(x, r1_0, r2, r3, r4)
    assert sr.amplification(phi, x, r1_0, r2, r4) == rel(numeric, rel=1e-6)


def test_hinge_angles_follow_rigid_kinematics(lf1203):
    # theta_A = theta_B + phi - pi: d theta_A/d phi - d theta_B/d phi = 1 on the rigid path
    d = lf1203.derived()
    r1_0, r2, r3, r4 = (d[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4"))

    def angles(phi):
        x = sr.actuator_position(phi, r1_0, r2, r3, r4)
        return sr.hinge_angles(phi, x, r1_0, r2, r4)

    h = 1e-6
    (a_plus, b_plus), (a_minus, b_minus) = angles(0.1 + h), angles(0.1 - h)
    assert (a_plus - a_minus) / (2 * h) - (b_plus - b_minus) / (2 * h) == rel(1.0, rel=1e-6)
    length, _ = sr.coupler_extent(0.1, sr.actuator_position(0.1, r1_0, r2, r3, r4), r1_0, r2, r4)
    assert length == rel(r3, rel=1e-12)
