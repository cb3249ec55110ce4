"""The robust scenario NLP (`optimize.scenario_design`) with each scenario's own tuned
drive (recourse): at the scenario optimum every scenario's frequency is the one an
independent tuning of that device alone chooses (its design NLP with the shared design
fixed and only the frequency free), so each scenario's drive is stationary for its own
device; and the nominal device's tuned drive at the scenario design is its own tuning."""

import math

import numpy as np
import pytest

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DesignVariable, parameter_values
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.scenario_design import solve_scenarios, tuned_device_solution

from .design_solves import solve_design

DRIVE = Drive(37.0, 75.0, 75.0)
LIMITS = Limits(yield_safety_factor=1.5, max_pitch=math.radians(60), min_mean_lift=5e-6)


@pytest.fixture(scope="module")
def recourse_design(lf1203):
    """LF1203 (linearised, 16 x 4 mesh): the pitch-hinge thickness shared, the frequency
    (30-45 Hz) each scenario's own; three devices (flexure O width -40 um, nominal, the
    bonding angle +3 deg and pitch-hinge width +30 um); the nominal optimum and the
    scenario design."""
    variables = [DesignVariable("wing.pitch_hinge.thickness", 20e-6, 75e-6, 25.74e-6,
                                25e-6, log=True),
                 DesignVariable("drive.frequency", 30.0, 45.0, 37.0, 37.0)]
    optimizer, nominal, _ = solve_design(lf1203, variables, LIMITS, DRIVE, None,
                                         mesh=CollocationMesh(16, 4))
    problem, p = optimizer.problem, optimizer.p_base
    model, names = problem.model, problem.model.parameter_names
    assert nominal.success, nominal.status
    offsets = np.zeros((3, len(names)))
    offsets[0, names.index("flexures.O.width")] = -40e-6
    offsets[2, names.index("transmission.initial_flap_angle")] = math.radians(3)
    offsets[2, names.index("wing.pitch_hinge.width")] = 30e-6
    design = solve_scenarios(problem, lf1203.kind.constraints, p, DRIVE, nominal, offsets,
                             recourse=["drive.frequency"])
    assert design.solution.success, design.solution.status
    return model, problem, p, variables, nominal, offsets, design, lf1203.kind.constraints


def _tuned_alone(model, problem, providers, p_device, shared, start_frequency, z):
    """The device p_device with the shared design put in place, its frequency alone tuned
    by a design NLP of its own (built here, not the scenario NLP's)."""
    names = model.parameter_names
    p = p_device.copy()
    for path, value in shared.items():
        p[names.index(path)] = value
    frequency = [DesignVariable("drive.frequency", 30.0, 45.0, start_frequency, 37.0)]
    alone = DesignProblem(model, frequency, "lift_per_weight", LIMITS, solver=problem.solver,
                          providers=providers)
    solution = alone.solve(alone.initial_x({"drive.frequency": start_frequency}, z), p,
                           DRIVE)
    assert solution.success, solution.status
    return solution


def test_each_scenarios_drive_is_its_own_devices_tuning(recourse_design):
    model, problem, p, variables, nominal, offsets, design, providers = recourse_design
    sol = design.solution
    assert list(sol.values) == ["wing.pitch_hinge.thickness"]
    shared = parameter_values(variables, sol.values)
    frequencies = []
    for k in range(len(offsets)):
        own = sol.recourse_values[k]["drive.frequency"]
        # started away from the scenario's answer: the tuning finds it on its own
        alone = _tuned_alone(model, problem, providers, p + offsets[k], shared, 37.0, nominal.z)
        assert own == pytest.approx(alone.drive.frequency, rel=1e-6), k
        assert sol.drives[k].frequency == pytest.approx(alone.drive.frequency, rel=1e-6)
        assert sol.objectives[k] == pytest.approx(alone.objective, rel=1e-7)
        np.testing.assert_allclose(sol.z[k], alone.z, rtol=0, atol=1e-5)
        frequencies.append(own)
        # stationary: an interior frequency whose objective no nearby frequency beats
        # (the lift per weight of the device's own orbit at f +- 0.05 Hz, by Newton)
        if 30.01 < own < 44.99:
            for step in (-0.05, 0.05):
                at = Drive(own + step, DRIVE.dc, DRIVE.ac)
                orbit = problem.solver.solve(at, alone.p, alone.z)
                assert orbit.converged
                fixed = DesignProblem(model, [], "lift_per_weight", Limits(),
                                      solver=problem.solver)
                value = float(fixed.evaluate(fixed.initial_x({}, orbit.z),
                                             fixed.parameters(alone.p, at))[0])
                # a tuned interior drive with no active limit: first order flat
                if not alone.active_constraints:
                    assert value <= alone.objective * (1 + 1e-6)
    # the devices differ enough that a shared frequency could not serve them all
    assert np.ptp(frequencies) > 0.1


def test_the_nominal_devices_tuned_drive_at_the_scenario_design(recourse_design):
    model, problem, p, variables, nominal, _, design, providers = recourse_design
    sol = design.solution
    tuned = tuned_device_solution(problem, providers, p, DRIVE,
                                  {**nominal.values, **sol.values}, ["drive.frequency"],
                                  nominal.z)
    assert tuned is not None and tuned.success
    alone = _tuned_alone(model, problem, providers, p,
                         parameter_values(variables, sol.values), 41.0, nominal.z)
    assert tuned.values["wing.pitch_hinge.thickness"] == sol.values[
        "wing.pitch_hinge.thickness"]
    assert tuned.drive.frequency == pytest.approx(alone.drive.frequency, rel=1e-6)
    assert tuned.objective == pytest.approx(alone.objective, rel=1e-7)
    # the nominal scenario (offset 0) is this device: its recourse is this tuning too
    assert sol.recourse_values[1]["drive.frequency"] == pytest.approx(
        alone.drive.frequency, rel=1e-6)


def test_design_coordinates_keep_a_designed_drive_within_its_bounds():
    """IPOPT ends a bound-active frequency 4.5e-7 Hz above 45 Hz (seen in
    lf1203_robust_scenarios.yaml); the verification starts each device's tuning there, so
    the coordinates clip it as they clip the device parameters."""
    from types import SimpleNamespace

    from flapopt.problems.robust import design_coordinates

    variables = [DesignVariable("wing.pitch_hinge.thickness", 20e-6, 75e-6, 25e-6, 25e-6),
                 DesignVariable("drive.frequency", 30.0, 45.0, 37.0, 37.0)]
    solution = SimpleNamespace(values={"wing.pitch_hinge.thickness": 19.9999e-6,
                                       "drive.frequency": 45.00000045},
                               drive=Drive(45.00000045, 75.0, 70.0))
    coordinates = design_coordinates(variables, solution)
    assert coordinates == {"wing.pitch_hinge.thickness": 20e-6, "drive.frequency": 45.0,
                           "drive.dc": 75.0, "drive.ac": 70.0}
