"""The scenario NLP (K devices sharing one design) against K independent solves: with the
design fixed the scenarios decouple, so each scenario's orbit and objective are those of
its own design NLP; with the design free, identical scenarios reach the one device's
optimum."""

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


def test_with_the_design_fixed_each_scenario_is_its_own_design_nlp(lf1203):
    """Three LF1203 devices (pitch-hinge width and air density spread, three drives) with
    the pitch-hinge thickness and the frequency fixed: each scenario's orbit, mean lift
    and objective equal an independent solve of its design NLP; the objective is their
    mean."""
    model = build_model(lf1203, "air", "linearised")
    base = model.parameter_vector(lf1203.parameters)
    names = model.parameter_names
    spreads = [{"wing.pitch_hinge.width": 0.95}, {}, {"environment.air_density": 1.04}]
    p_bases = []
    for spread in spreads:
        p = base.copy()
        for name, factor in spread.items():
            p[names.index(name)] *= factor
        p_bases.append(p)
    drives = [Drive(37.0, 75.0, 70.0), Drive(37.0, 75.0, 75.0), Drive(37.0, 70.0, 75.0)]
    fixed = [DesignVariable("wing.pitch_hinge.thickness", 25.74e-6, 25.74e-6, 25.74e-6,
                            25e-6, log=True),
             DesignVariable("drive.frequency", 36.5, 36.5, 36.5, 37.0)]
    values = {v.name: v.initial for v in fixed}
    limits = Limits(yield_safety_factor=1.0, max_pitch=math.radians(60))
    solver = PeriodicOrbitSolver(model, CollocationMesh(20, 4))
    single = DesignProblem(model, fixed, "lift_per_weight", limits, solver=solver,
                           providers=lf1203.kind.constraints)
    independent, zs = [], []
    for p, drive in zip(p_bases, drives, strict=True):
        d = Drive(36.5, drive.dc, drive.ac)
        orbit = solver.solve_from_rest(d, p, model.reference_coordinates(p).full().ravel())
        assert orbit.converged
        solution = single.solve(single.initial_x(values, orbit.z), p, drive)
        assert solution.success, solution.status
        independent.append(solution)
        zs.append(orbit.z)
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
