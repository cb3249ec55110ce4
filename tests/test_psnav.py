"""PSNAV clapping-wing model (Sec. 2.3, Table 2.3.1): derived stiffnesses, the
Lagrangian equations against the hand-written (2.7), the quasi-steady plate loads, the
sign of thrust, and the steady state against time integration."""

import casadi as ca
import numpy as np
import pytest

from flapopt.analysis.linear import Linearizer
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.analysis.simulation import PeriodIntegrator
from flapopt.analysis.statics import rest_guess
from flapopt.components.plate_aerodynamics import plate_loads
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import build_model

from .conftest import DEVICES


@pytest.fixture(scope="module")
def psnav() -> Device:
    return Device.from_config(load_device(DEVICES / "psnav.yaml"))


def test_table_2_3_1_stiffnesses(psnav):
    d = psnav.derived()
    assert d["actuator.stiffness"] == pytest.approx(817.0, rel=0.01)          # k_T
    assert d["aerofoil.hinge_stiffness"] == pytest.approx(0.088e-3, rel=0.01)  # k_flex
    arm = psnav.parameters["lever.actuator_arm"]
    assert d["flap.stiffness"] == pytest.approx(d["actuator.stiffness"] * arm**2, rel=1e-14)
    g = psnav.parameters["environment.gravity"]
    assert d["aerofoil.pitch_stiffness"] == pytest.approx(
        d["aerofoil.hinge_stiffness"] + d["aerofoil.mass"] * g * 8.5e-3, rel=1e-14)  # (2.5)


def test_lagrangian_equations_are_those_of_2_7(psnav):
    """Linearised in vacuum the model is J q'' + C q' + K q = [0, F_T L_G, 0] with J, K, C
    of (2.2), (2.3), (2.8) written out by hand from the derived quantities."""
    d, par = psnav.derived(), psnav.parameters
    model = build_model(psnav, "vacuum")
    p = model.parameter_vector(par)
    system = Linearizer(model).at(np.zeros(3), 0.0, p)
    jpp = d["aerofoil.product_of_inertia"]
    J = np.array([[d["aerofoil.pitch_inertia"], jpp, 0],
                  [jpp, d["flap.inertia"], -jpp],
                  [0, -jpp, d["aerofoil.pitch_inertia"]]])
    K = np.diag([d["aerofoil.pitch_stiffness"], d["flap.stiffness"],
                 d["aerofoil.pitch_stiffness"]])
    C = np.diag([par["damping.pitch"], par["damping.flap"], par["damping.pitch"]])
    np.testing.assert_allclose(system.M, J, rtol=1e-12, atol=1e-20)
    np.testing.assert_allclose(system.K, K, rtol=1e-12)
    np.testing.assert_allclose(system.C, C, rtol=1e-12)
    gain = d["actuator.force_gain"] * par["lever.actuator_arm"]
    np.testing.assert_allclose(system.B, [0, gain, 0], rtol=1e-12)
    # the pitch mode with psi_A = psi_B does not move the rod: sqrt(k_psi / J_psi)
    modes, _ = system.natural_frequencies()
    pitch = np.sqrt(d["aerofoil.pitch_stiffness"] / d["aerofoil.pitch_inertia"]) / (2 * np.pi)
    assert np.min(np.abs(modes - pitch)) < 1e-9 * pitch


def test_plate_loads_limits():
    common = dict(span=0.0375, chord=0.017, air_density=1.2, translational_circulation=1.2,
                  rotational_circulation=np.pi, drag_at_zero=0.4, drag_at_normal=2.4,
                  speed_floor=1e-12)
    # moving normal to the plate: no circulation, drag 1/2 rho R c C_D(pi/2) v^2 against v
    fx, fy, _ = plate_loads(0.0, 2.0, 0.0, **common)
    assert fx == pytest.approx(0.0, abs=1e-15)
    assert fy == pytest.approx(-0.5 * 1.2 * 0.0375 * 0.017 * 2.4 * 4.0, rel=1e-9)
    # moving along the chord: drag with C_D(0)
    fx, fy, _ = plate_loads(2.0, 0.0, 0.0, **common)
    assert fx == pytest.approx(-0.5 * 1.2 * 0.0375 * 0.017 * 0.4 * 4.0, rel=1e-9)
    # reversing a translation reverses the forces (translational circulation and drag are
    # odd in the velocity); the viscous torque is odd in the rotation rate
    forward = np.array(plate_loads(1.3, -0.7, 0.0, **common))
    backward = np.array(plate_loads(-1.3, 0.7, 0.0, **common))
    np.testing.assert_allclose(backward, -forward, rtol=1e-12)
    spin = plate_loads(0.0, 0.0, 4.0, **common)[2]
    assert spin == pytest.approx(0.0375 * 1.2 * 2.4 * 0.017**4 * 16.0 / 64, rel=1e-12)
    assert plate_loads(0.0, 0.0, -4.0, **common)[2] == pytest.approx(-spin, rel=1e-12)


def test_thrust_points_to_the_leading_edge_for_a_lagging_pitch(psnav):
    """Flapping with each aerofoil's trailing edge lagging behind its leading edge (the
    passive, drag-driven pitch) pushes the wing set towards the leading edges."""
    model = build_model(psnav, "air")
    p = model.parameter_vector(psnav.parameters)
    names = model.output_names
    lagging = np.asarray(model.outputs([-0.3, 0.0, 0.3], [0.0, 1.0, 0.0], 0.0, p)).ravel()
    leading = np.asarray(model.outputs([0.3, 0.0, -0.3], [0.0, 1.0, 0.0], 0.0, p)).ravel()
    assert lagging[names.index("thrust")] > 0 > leading[names.index("thrust")]
    still = np.asarray(model.outputs([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.0, p)).ravel()
    assert still[names.index("thrust")] == pytest.approx(0.0, abs=1e-12)


def test_steady_state_at_9_5_Hz_matches_time_integration(psnav):
    model = build_model(psnav, "air")
    p = model.parameter_vector(psnav.parameters)
    solver = PeriodicOrbitSolver(model)
    orbit = solver.solve_from_rest(Drive(9.5, 100.0, 700.0), p,
                                   rest_guess(model, psnav.parameters))
    assert orbit.converged, orbit.status
    assert PeriodIntegrator(model).closure_error(orbit) < 1e-5
    assert np.max(np.abs(np.linalg.eigvals(solver.monodromy(orbit)))) < 1.0
    # the symmetric drive keeps the two aerofoils mirror images (psi_B = -psi_A)
    np.testing.assert_allclose(orbit.states[2], -orbit.states[0], atol=1e-9)


def test_casadi_symbols_flow_through_the_derived_quantities(psnav):
    from flapopt.device import derive

    symbol = ca.SX.sym("t")
    values = dict(psnav.parameters, **{"aerofoil.membrane_thickness": symbol})
    mass = derive(psnav.config, values)["aerofoil.mass"]
    assert isinstance(mass, ca.SX)
    dm_dt = float(ca.Function("g", [symbol], [ca.jacobian(mass, symbol)])(12.5e-6))
    assert dm_dt == pytest.approx(0.0375 * 0.017 * 1390.0, rel=1e-9)


def test_assumed_damping_is_five_percent_of_critical(psnav):
    """psnav.yaml states its damping as 5 % of critical for the uncoupled modes."""
    d, par = psnav.derived(), psnav.parameters
    flap = par["damping.flap"] / (2 * np.sqrt(d["flap.stiffness"] * d["flap.inertia"]))
    pitch = par["damping.pitch"] / (2 * np.sqrt(d["aerofoil.pitch_stiffness"]
                                                * d["aerofoil.pitch_inertia"]))
    assert flap == pytest.approx(0.05, rel=0.02)
    assert pitch == pytest.approx(0.05, rel=0.02)


def _plate_kinetic_energy(psnav, q, qd, nodes=24):
    """1/2 int |v|^2 dm of the rod and two uniform plates (span R centred at R_cg,x from
    O, chord c below the rod), by Gauss quadrature of the velocities of their points,
    the rod turned by phi about the vertical axis and each plate pitched by psi about its
    leading edge: an independent route to the model's T."""
    d, par = psnav.derived(), psnav.parameters
    span, chord = par["aerofoil.span"], par["aerofoil.chord"]
    x_cg, mass = par["aerofoil.center_of_mass_span"], d["aerofoil.mass"]
    x, w = np.polynomial.legendre.leggauss(nodes)

    def position(r, s, phi, psi):
        radial = np.array([np.cos(phi), np.sin(phi), 0.0])
        across = np.array([-np.sin(phi), np.cos(phi), 0.0])
        return r * radial + s * np.sin(psi) * across - s * np.cos(psi) * np.array([0, 0, 1])

    energy = 0.5 * par["lever.rod_mass"] * par["lever.rod_length"] ** 2 / 12 * qd[1] ** 2
    h = 1e-6
    for index, side in ((0, 1.0), (2, -1.0)):
        for xr, wr in zip(x, w, strict=True):
            r = side * (x_cg + xr * span / 2)
            for xs, ws in zip(x, w, strict=True):
                s = (xs + 1) * chord / 2
                dm = mass * wr * ws / 4
                ahead = position(r, s, q[1] + h * qd[1], q[index] + h * qd[index])
                behind = position(r, s, q[1] - h * qd[1], q[index] - h * qd[index])
                velocity = (ahead - behind) / (2 * h)
                energy += 0.5 * dm * velocity @ velocity
    return energy


@pytest.mark.parametrize("q", [(0.0, 0.0, 0.0), (0.4, 0.1, -0.3), (0.8, -0.2, 0.6)])
def test_kinetic_energy_is_that_of_the_aerofoils_point_velocities(psnav, q):
    """T of the model against quadrature of the plates' point velocities, at zero and
    at large pitch angles (the PSNAV pitches to about 45 deg peak to peak)."""
    model = build_model(psnav, "vacuum")
    p = model.parameter_vector(psnav.parameters)
    mass = np.asarray(model.mass_matrix(np.array(q), p))
    for qd in ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.3, -0.7, 0.5]):
        qd = np.array(qd)
        expected = _plate_kinetic_energy(psnav, np.array(q), qd)
        assert 0.5 * qd @ mass @ qd == pytest.approx(expected, rel=1e-7)


def test_small_angle_inertia_is_the_limit_of_the_exact_one(psnav):
    """M(q) -> the constant J of (2.2) as psi -> 0, the difference second order in psi."""
    model = build_model(psnav, "vacuum")
    p = model.parameter_vector(psnav.parameters)
    J = np.asarray(model.mass_matrix(np.zeros(3), p))
    gaps = [np.abs(np.asarray(model.mass_matrix(np.array([a, 0.2, -a]), p)) - J).max()
            for a in (1e-1, 1e-2)]
    assert gaps[1] == pytest.approx(gaps[0] / 100, rel=0.05)
