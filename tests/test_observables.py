"""Linear observables and their exact gradients: values against the linear analysis,
gradients against central finite differences of the same model."""

from __future__ import annotations

import numpy as np
import pytest

from flapopt.analysis.linear import Linearizer
from flapopt.analysis.observables import LinearObservables
from flapopt.analysis.statics import StaticSolver
from flapopt.models import bind

PARAMETERS = ("transmission.actuator_reference_position", "wing.mass_properties.inertia_yy",
              "flexures.A.thickness", "actuator.free_length", "damping.flap.tuned_air")


@pytest.fixture(scope="module")
def lf07_air(lf07):
    bound = bind(lf07, "air", air_model="tuned_damping")
    return bound, LinearObservables(bound.model)


def _central_difference(fun, p, i, relative=1e-4):
    step = relative * abs(p[i])
    up, down = p.copy(), p.copy()
    up[i] += step
    down[i] -= step
    return (fun(up) - fun(down)) / (2 * step)


OBSERVABLES = {
    "flap gain": lambda o, p, q: o.static_gain("phi", p, q),
    "actuator gain": lambda o, p, q: o.static_gain("x", p, q),
    "amplification": lambda o, p, q: o.gain_ratio("phi", "x", p, q),
    "flap mode": lambda o, p, q: o.natural_frequency("phi", p, q),
    "actuator zero": lambda o, p, q: o.zero_frequency("x", p, q, 45.0),
    "resonance": lambda o, p, q: o.resonance("phi", p, q, 34.0),
    "magnitude at 40 Hz": lambda o, p, q: o.response("phi", 40.0, p, q)[0],
    "phase at 40 Hz": lambda o, p, q: o.response("phi", 40.0, p, q)[1],
}


@pytest.mark.parametrize("name", sorted(OBSERVABLES))
def test_gradients_equal_central_differences(lf07_air, name):
    bound, observables = lf07_air
    p, q0 = bound.p, bound.reference
    observe = OBSERVABLES[name]
    gradient = observe(observables, p, q0).gradient
    for parameter in PARAMETERS:
        i = bound.model.parameter_names.index(parameter)
        expected = _central_difference(lambda v: observe(observables, v, q0).value, p, i)
        if expected == 0.0:        # e.g. a static gain does not depend on an inertia
            assert gradient[i] == 0.0, parameter
        else:
            assert gradient[i] == pytest.approx(expected, rel=1e-5), parameter


def test_values_equal_the_linear_analysis(lf07_air):
    bound, observables = lf07_air
    model, p, q0 = bound.model, bound.p, bound.reference
    rest = StaticSolver(model).solve(0.0, p, q0)
    system = Linearizer(model).at(rest.q, 0.0, p)
    gains = np.linalg.solve(system.K, system.B)
    assert observables.static_gain("phi", p, q0).value == pytest.approx(gains[0], rel=1e-12)
    modes, _ = system.natural_frequencies()
    assert observables.natural_frequency("phi", p, q0).value == pytest.approx(modes[0],
                                                                              rel=1e-10)
    assert observables.zero_frequency("x", p, q0, 45.0).value == pytest.approx(
        system.zeros_hz("x")[0], rel=1e-8)
    f = np.linspace(30, 38, 8001)
    peak = f[np.argmax(np.abs(system.output_response(f, "phi")))]
    assert observables.resonance("phi", p, q0, 34.0).value == pytest.approx(peak, abs=1e-3)
    h = system.output_response(np.array([40.0]), "phi")[0]
    magnitude, phase = observables.response("phi", 40.0, p, q0)
    assert magnitude.value == pytest.approx(abs(h), rel=1e-10)
    assert phase.value == pytest.approx(np.angle(h), rel=1e-10)


def test_a_mode_is_picked_by_its_shape_not_its_index(lf1203):
    """LF1203's pitch mode is its second; asking for the mode of psi finds it."""
    bound = bind(lf1203, "vacuum")
    observables = LinearObservables(bound.model)
    rest = StaticSolver(bound.model).solve(0.0, bound.p, bound.reference)
    modes, _ = Linearizer(bound.model).at(rest.q, 0.0, bound.p).natural_frequencies()
    assert observables.natural_frequency("phi", bound.p, bound.reference).value == \
        pytest.approx(modes[0], rel=1e-10)
    assert observables.natural_frequency("psi", bound.p, bound.reference).value == \
        pytest.approx(modes[1], rel=1e-10)


@pytest.fixture(scope="module")
def lf1203_orbit(lf1203):
    from flapopt.analysis.collocation import CollocationMesh
    from flapopt.analysis.orbit_observables import OrbitObservables
    from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver

    bound = bind(lf1203, "air", "linearised")
    solver = PeriodicOrbitSolver(bound.model, CollocationMesh(30, 4))
    drive = Drive(37.0, 75.0, 75.0)
    orbit = solver.solve_from_rest(drive, bound.p, bound.reference)
    assert orbit.converged
    return bound, solver, OrbitObservables(solver), orbit


@pytest.mark.parametrize("name", ["amplitude:phi", "amplitude:psi", "phase", "mean:lift"])
def test_orbit_observables_equal_the_report_and_their_gradients_central_differences(
        lf1203_orbit, name):
    from flapopt.analysis.orbit_report import orbit_samples, report

    bound, solver, observables, orbit = lf1203_orbit
    result = report(bound.model, orbit.drive, bound.p, *orbit_samples(orbit))
    expected = {"amplitude:phi": np.radians(result["phi_amplitude_deg"]),
                "amplitude:psi": np.radians(result["psi_amplitude_deg"]),
                "phase": np.radians(result["phase_deg"]),
                "mean:lift": result["mean_lift_uN"] * 1e-6}[name]
    observed = observables.observe(orbit, name)
    assert observed.value == pytest.approx(expected, rel=1e-12)
    for parameter in ("wing.pitch_hinge.thickness", "damping.flap.vacuum",
                      "aerodynamics.normal_force_coefficient"):
        i = bound.model.parameter_names.index(parameter)

        def value(p):
            return observables.observe(solver.solve(orbit.drive, p, orbit.z), name).value

        assert observed.gradient[i] == pytest.approx(
            _central_difference(value, bound.p, i, relative=1e-5), rel=1e-5), parameter
