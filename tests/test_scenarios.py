"""The scenario NLP (K devices sharing one design) against K independent solves: with the
design fixed the scenarios decouple, so each scenario's orbit and objective are those of
its own design NLP; with the design free, identical scenarios reach the one device's
optimum; with the drive as recourse each scenario's equals its own tuning."""

import dataclasses
import math

import numpy as np
import pytest

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.models import build_model
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.scenarios import ScenarioProblem

from .oscillator import MASS, oscillator


def solved_alone(model, solver, single, values, p_bases, drives, orbit_drives=None):
    """Each device's own design NLP (`single`), from its orbit solved from rest at its
    `orbit_drives` (its drive by default): (the solutions, the orbits)."""
    solutions, zs = [], []
    for p, drive, at in zip(p_bases, drives, orbit_drives or drives, strict=True):
        orbit = solver.solve_from_rest(at, p, model.reference_coordinates(p).full().ravel())
        assert orbit.converged
        solution = single.solve(single.initial_x(values, orbit.z), p, drive)
        assert solution.success, solution.status
        solutions.append(solution)
        zs.append(orbit.z)
    return solutions, zs


def spread(model, base: np.ndarray, factors: list[dict[str, float]]) -> list[np.ndarray]:
    """A device's parameters per scenario, each with the named ones multiplied."""
    names, bases = model.parameter_names, []
    for scenario in factors:
        p = base.copy()
        for name, factor in scenario.items():
            p[names.index(name)] *= factor
        bases.append(p)
    return bases


def test_with_the_design_fixed_each_scenario_is_its_own_design_nlp(lf1203):
    """Three LF1203 devices (pitch-hinge width and air density spread, three drives) with
    the pitch-hinge thickness and the frequency fixed: each scenario's orbit, mean lift
    and objective equal an independent solve of its design NLP; the objective is their
    mean."""
    model = build_model(lf1203, "air", "linearised")
    names = model.parameter_names
    p_bases = spread(model, model.parameter_vector(lf1203.parameters),
                     [{"wing.pitch_hinge.width": 0.95}, {}, {"environment.air_density": 1.04}])
    drives = [Drive(37.0, 75.0, 70.0), Drive(37.0, 75.0, 75.0), Drive(37.0, 70.0, 75.0)]
    fixed = [DesignVariable("wing.pitch_hinge.thickness", 25.74e-6, 25.74e-6, 25.74e-6,
                            25e-6, log=True),
             DesignVariable("drive.frequency", 36.5, 36.5, 36.5, 37.0)]
    values = {v.name: v.initial for v in fixed}
    limits = Limits(yield_safety_factor=1.0, max_pitch=math.radians(60))
    solver = PeriodicOrbitSolver(model, CollocationMesh(20, 4))
    single = DesignProblem(model, fixed, "lift_per_weight", limits, solver=solver,
                           providers=lf1203.kind.constraints)
    independent, zs = solved_alone(model, solver, single, values, p_bases, drives,
                                   [Drive(36.5, d.dc, d.ac) for d in drives])
    problem = ScenarioProblem(model, fixed, 3, "lift_per_weight", limits, solver=solver,
                              providers=lf1203.kind.constraints)
    result = problem.solve(problem.initial_x(values, zs), p_bases, drives)
    assert result.success, result.status
    for k, alone in enumerate(independent):
        np.testing.assert_allclose(result.z[k], alone.z, rtol=0, atol=1e-9)
        assert result.mean_lift[k] == pytest.approx(alone.mean_lift, rel=1e-9)
        assert result.objectives[k] == pytest.approx(alone.objective, rel=1e-9)
        assert result.drives[k] == Drive(36.5, drives[k].dc, drives[k].ac)
        assert result.p[k][names.index("wing.pitch_hinge.thickness")] == pytest.approx(
            25.74e-6, rel=1e-14)
    assert result.objective == pytest.approx(np.mean([a.objective for a in independent]),
                                             rel=1e-12)
    # the scenarios differ, so the test would see a mix-up of their rows or parameters
    assert len({round(a.objective, 9) for a in independent}) == 3


def test_identical_scenarios_reach_the_one_devices_optimum():
    model, p = oscillator()
    solver = PeriodicOrbitSolver(model, CollocationMesh(20, 4))
    # the stiffness for most mean 'lift' at a fixed frequency: k = m omega^2, inside
    variables = [DesignVariable("k", 1e-5, 2e-4, 5e-5, 1e-4, log=True)]
    drive = Drive(31.0, 0.0, 40.0)
    orbit = solver.solve(drive, p, np.zeros(solver.size))
    values = {"k": 5e-5}
    one = DesignProblem(model, variables, "lift", Limits(), solver=solver)
    alone = one.solve(one.initial_x(values, orbit.z), p, drive)
    two = ScenarioProblem(model, variables, 2, "lift", Limits(), solver=solver)
    both = two.solve(two.initial_x(values, [orbit.z, orbit.z]), [p, p], [drive, drive])
    assert alone.success and both.success
    assert both.values["k"] == pytest.approx(alone.values["k"], rel=1e-8)
    assert both.values["k"] == pytest.approx(MASS * (2 * np.pi * drive.frequency) ** 2,
                                             rel=1e-6)
    assert both.objective == pytest.approx(alone.objective, rel=1e-10)
    np.testing.assert_allclose(both.objectives, alone.objective, rtol=1e-10)


def _drive_tuning(lf1203):
    """LF1203 (linearised, 20 x 4 mesh) with its pitch-hinge thickness fixed and its
    frequency (30-45 Hz) and AC amplitude (10-75 V) free: the model, base parameters,
    variables, their start, the drive, limits, orbit solver and the one device's NLP."""
    model = build_model(lf1203, "air", "linearised")
    variables = [DesignVariable("wing.pitch_hinge.thickness", 25.74e-6, 25.74e-6, 25.74e-6,
                                25e-6, log=True),
                 DesignVariable("drive.frequency", 30.0, 45.0, 37.0, 37.0),
                 DesignVariable("drive.ac", 10.0, 75.0, 60.0, 75.0)]
    limits = Limits(yield_safety_factor=1.0, max_pitch=math.radians(60))
    solver = PeriodicOrbitSolver(model, CollocationMesh(20, 4))
    single = DesignProblem(model, variables, "lift_per_weight", limits, solver=solver,
                           providers=lf1203.kind.constraints)
    return (model, model.parameter_vector(lf1203.parameters), variables,
            {v.name: v.initial for v in variables}, Drive(37.0, 75.0, 60.0), limits, solver,
            single)


def test_with_the_design_fixed_each_scenarios_recourse_is_its_own_tuned_drive(lf1203):
    """Three LF1203 devices (pitch-hinge width, air density and flexure thickness spread)
    sharing a fixed pitch-hinge thickness, each with its own frequency and AC amplitude
    (recourse): each scenario's drive, orbit and objective equal its own drive tuning (a
    design NLP of that device with only the drive free), and the tuned frequencies differ
    (a shared frequency could not give them)."""
    model, base, variables, values, drive, limits, solver, single = _drive_tuning(lf1203)
    p_bases = spread(model, base, [{"wing.pitch_hinge.width": 0.9}, {},
                                   {"environment.air_density": 1.05,
                                    "flexures.O.thickness": 1.04}])
    tuned, zs = solved_alone(model, solver, single, values, p_bases, [drive] * 3)
    problem = ScenarioProblem(model, variables, 3, "lift_per_weight", limits, solver=solver,
                              providers=lf1203.kind.constraints,
                              recourse=("drive.frequency", "drive.ac"))
    result = problem.solve(problem.initial_x(values, zs), p_bases, [drive] * 3)
    assert result.success, result.status
    assert list(result.values) == ["wing.pitch_hinge.thickness"]
    for k, alone in enumerate(tuned):
        assert result.recourse_values[k] == pytest.approx(
            {"drive.frequency": alone.drive.frequency, "drive.ac": alone.drive.ac}, rel=1e-7)
        assert dataclasses.astuple(result.drives[k]) == pytest.approx(
            dataclasses.astuple(alone.drive), rel=1e-7)
        np.testing.assert_allclose(result.z[k], alone.z, rtol=0, atol=1e-6)
        assert result.objectives[k] == pytest.approx(alone.objective, rel=1e-9)
    assert result.objective == pytest.approx(np.mean([a.objective for a in tuned]), rel=1e-9)
    frequencies = sorted(a.drive.frequency for a in tuned)
    assert np.min(np.diff(frequencies)) > 0.1 and 30 < frequencies[0] < frequencies[-1] < 45


@pytest.mark.parametrize("scenarios", [2, 5])
def test_identical_scenarios_weigh_as_one_device_in_ipopts_barrier(lf1203, scenarios):
    """K identical LF1203 devices with the shared design fixed and the drive as recourse
    are K decoupled copies of one device's drive tuning; IPOPT minimises the sum of their
    objectives over the mean's magnitude at the start, so each copy weighs against its
    rows' log-barrier terms as the one device does and IPOPT takes the one device's path:
    the same iterations to the same drive. (With the mean in its place the K-fold barrier
    outweighed the objective: 24 and 10 iterations here, and the hover study's scenarios
    in the since removed reduced space ended at a design without flapping, L/W 6e-10, reported as
    Solve_Succeeded.)"""
    model, p, variables, values, drive, limits, solver, single = _drive_tuning(lf1203)
    orbit = solver.solve_from_rest(drive, p, model.reference_coordinates(p).full().ravel())
    alone = single.solve(single.initial_x(values, orbit.z), p, drive)
    problem = ScenarioProblem(model, variables, scenarios, "lift_per_weight", limits,
                              solver=solver, providers=lf1203.kind.constraints,
                              recourse=("drive.frequency", "drive.ac"))
    copies = problem.solve(problem.initial_x(values, [orbit.z] * scenarios),
                           [p] * scenarios, [drive] * scenarios)
    assert alone.success and copies.success, copies.status
    assert copies.iterations == alone.iterations
    for own in copies.recourse_values:
        assert own == pytest.approx({"drive.frequency": alone.drive.frequency,
                                     "drive.ac": alone.drive.ac}, rel=1e-12)
    np.testing.assert_allclose(copies.objectives, alone.objective, rtol=1e-12)


def test_recourse_is_a_drive_variable():
    model, _ = oscillator()
    variables = [DesignVariable("k", 1e-5, 2e-4, 5e-5, 1e-4, log=True)]
    with pytest.raises(ValueError, match="recourse 'k': not a drive variable"):
        ScenarioProblem(model, variables, 2, "lift", recourse=("k",),
                        solver=PeriodicOrbitSolver(model, CollocationMesh(4, 3)))


def test_a_scenario_off_the_design_is_the_device_at_design_plus_its_offset(lf1203):
    """Offsets of designed parameters (issue 27's tolerances of designed parameters): three
    LF1203 devices sharing a fixed pitch-hinge thickness (a log variable) and a fixed
    flexure-O thickness tied to A and B; scenario 0 has the pitch hinge 1 um thicker,
    scenario 2 flexure A (a tied path) 0.8 um thinner and the pitch hinge 0.5 um
    thinner. Each scenario's parameters, orbit and every limit row equal an independent
    periodic solve of the device whose parameters are design + offset, put in place here
    by name (no design variables, Newton from rest)."""
    model = build_model(lf1203, "air", "linearised")
    names = model.parameter_names
    base = model.parameter_vector(lf1203.parameters)
    design = {"wing.pitch_hinge.thickness": 25.74e-6, "flexures.O.thickness": 24.0e-6}
    fixed = [DesignVariable("wing.pitch_hinge.thickness", 25.74e-6, 25.74e-6, 25.74e-6,
                            25e-6, log=True),
             DesignVariable("flexures.O.thickness", 24.0e-6, 24.0e-6, 24.0e-6, 25e-6,
                            tied=("flexures.A.thickness", "flexures.B.thickness"))]
    deltas = [np.zeros(len(names)) for _ in range(3)]
    deltas[0][names.index("wing.pitch_hinge.thickness")] = 1e-6
    deltas[2][names.index("flexures.A.thickness")] = -0.8e-6
    deltas[2][names.index("wing.pitch_hinge.thickness")] = -0.5e-6
    drive = Drive(37.0, 75.0, 75.0)
    limits = Limits(yield_safety_factor=1.5, max_pitch=math.radians(60))
    solver = PeriodicOrbitSolver(model, CollocationMesh(20, 4))
    alone = DesignProblem(model, [], "lift_per_weight", limits, solver=solver,
                          providers=lf1203.kind.constraints)
    devices, zs, rows = [], [], []
    for delta in deltas:
        p = base.copy()
        for path in ("wing.pitch_hinge.thickness", "flexures.O.thickness",
                     "flexures.A.thickness", "flexures.B.thickness"):
            source = "flexures.O.thickness" if path.startswith("flexures") else path
            p[names.index(path)] = design[source] + delta[names.index(path)]
        orbit = solver.solve_from_rest(drive, p, model.reference_coordinates(p).full().ravel())
        assert orbit.converged, orbit.status
        devices.append(p)
        zs.append(orbit.z)
        rows.append(np.asarray(alone.evaluate(alone.initial_x({}, orbit.z),
                                              alone.parameters(p, drive))[6]).ravel())
    problem = ScenarioProblem(model, fixed, 3, "lift_per_weight", limits, solver=solver,
                              providers=lf1203.kind.constraints)
    # the scenarios started at the nominal orbit: the offsets must move them
    result = problem.solve(problem.initial_x(design, [zs[1]] * 3), [base] * 3, [drive] * 3,
                           offsets=deltas)
    assert result.success, result.status
    parameters = problem.parameters([base] * 3, [drive] * 3, offsets=deltas)
    g = np.asarray(problem.form.evaluate(result.x, parameters)[6]).ravel()
    per = g.size // 3
    for k in range(3):
        np.testing.assert_allclose(result.p[k], devices[k], rtol=1e-14, atol=0)
        np.testing.assert_allclose(result.z[k], zs[k], rtol=0, atol=1e-8)
        np.testing.assert_allclose(g[k * per:(k + 1) * per], rows[k], rtol=0, atol=1e-8)
    # the offsets matter: the three devices' orbits differ
    assert np.max(np.abs(zs[0] - zs[1])) > 1e-3 and np.max(np.abs(zs[2] - zs[1])) > 1e-3
