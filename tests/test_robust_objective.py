"""The back-off's robust objective f - lambda sigma_f (`objective: mean_minus_sigma`):
the trust-region surrogate reaches a design whose reported objective is f - lambda
sigma_f there, sigma_f recomputed here from central differences of independent Newton
solves; no design near it is better for f - lambda sigma_f (no limit binds in this
case), while the nominal optimum is worse (the robust design trades f for spread)."""

import math

import numpy as np
import pytest

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive
from flapopt.optimize.backoff import LimitSpread
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.objective_spread import iterate_robust_objective

from .design_solves import solve_design

DRIVE = Drive(37.0, 75.0, 75.0)
LIMITS = Limits(yield_safety_factor=1.5, max_pitch=math.radians(60), min_mean_lift=5e-6)
#: (path, sigma): flexure O's width, the pitch hinge's width, the bonding angle
TOLERANCES = [("flexures.O.width", 40e-6), ("wing.pitch_hinge.width", 40e-6),
              ("transmission.initial_flap_angle", math.radians(3))]
LAMBDA = 2.0


@pytest.fixture(scope="module")
def robust_objective(lf1203):
    """LF1203 (linearised, 16 x 4 mesh) with its pitch-hinge thickness and frequency
    free, three independent normal tolerances and no back-off (k = 0 for every limit):
    the nominal optimum (interior) and the f - 2 sigma_f iteration from it."""
    variables = [DesignVariable("wing.pitch_hinge.thickness", 15e-6, 75e-6, 25.74e-6,
                                25e-6, log=True),
                 DesignVariable("drive.frequency", 25.0, 50.0, 37.0, 37.0)]
    optimizer, nominal, _ = solve_design(lf1203, variables, LIMITS, DRIVE, None,
                                         mesh=CollocationMesh(16, 4), linear_objective=True)
    problem, p = optimizer.problem, optimizer.p_base
    model, names = problem.model, problem.model.parameter_names
    assert nominal.success and not nominal.active_constraints, nominal.active_constraints
    D = np.zeros((len(names), len(TOLERANCES)))
    for j, (path, sigma) in enumerate(TOLERANCES):
        D[names.index(path), j] = sigma
    spread = LimitSpread(problem, lf1203.kind.constraints, D, np.eye(len(TOLERANCES)))
    result = iterate_robust_objective(problem, spread, nominal, p, DRIVE, {}, LAMBDA,
                                      max_iterations=30, change=1e-3)
    return model, problem, optimizer, spread, D, nominal, result


def _robust_objective(problem, optimizer, spread, D, u, z):
    """f - lambda sigma_f at the scaled design u: f by a Newton solve of the device, sigma_f
    from central differences of its objective over each (independent, unit) variate."""
    values = {v.name: v.from_nlp(float(u[j])) for j, v in enumerate(problem.variables)}
    p, at = optimizer.parameters_of(values), optimizer.drive_of(values)
    fixed = spread.fixed

    def objective(q):
        orbit = fixed.solver.solve(at, q, z)
        assert orbit.converged, orbit.status
        return float(fixed.evaluate(fixed.initial_x({}, orbit.z), fixed.parameters(q, at))[0])

    step = 1e-3
    s = np.array([(objective(p + step * D[:, j]) - objective(p - step * D[:, j])) / (2 * step)
                  for j in range(D.shape[1])])
    return objective(p), float(np.linalg.norm(s))


def test_the_reported_objective_is_f_minus_lambda_sigma_f(robust_objective):
    _, problem, optimizer, spread, D, nominal, result = robust_objective
    assert result.converged and result.solution.success
    solution = result.solution
    u = np.array([v.to_nlp(solution.values[v.name]) for v in problem.variables])
    f, sigma_f = _robust_objective(problem, optimizer, spread, D, u, solution.z)
    assert f == pytest.approx(solution.objective, rel=1e-8)
    assert result.objective_sigma == pytest.approx(sigma_f, rel=1e-5)
    assert result.robust_objective == pytest.approx(f - LAMBDA * sigma_f, rel=1e-6)
    assert result.steps[-1].robust_objective == result.robust_objective
    # the robust design gives up nominal objective for less spread
    u0 = np.array([v.to_nlp(nominal.values[v.name]) for v in problem.variables])
    f0, sigma0 = _robust_objective(problem, optimizer, spread, D, u0, nominal.z)
    assert f < f0 and sigma_f < sigma0 and f - LAMBDA * sigma_f > f0 - LAMBDA * sigma0


def test_no_nearby_design_is_better_for_f_minus_lambda_sigma_f(robust_objective):
    """sigma_f has a sharp valley here (at the robust design the objective's sensitivity
    to the three tolerances nearly vanishes: sigma_f falls 25-fold), so the optimum is
    checked as a local maximum of J over a ring of designs about it, not by a gradient."""
    _, problem, optimizer, spread, D, _, result = robust_objective
    solution = result.solution
    assert not solution.active_constraints and result.steps[-1].settled
    u = np.array([v.to_nlp(solution.values[v.name]) for v in problem.variables])
    f, sigma_f = _robust_objective(problem, optimizer, spread, D, u, solution.z)
    best = f - LAMBDA * sigma_f
    for h in (1e-4, 1e-3, 1e-2):
        for angle in np.linspace(0, 2 * np.pi, 8, endpoint=False):
            near = u + h * np.array([np.cos(angle), np.sin(angle)])
            f_near, sigma_near = _robust_objective(problem, optimizer, spread, D, near,
                                                   solution.z)
            assert f_near - LAMBDA * sigma_near <= best + 1e-9 * abs(best), (h, angle)


def test_the_study_reports_f_minus_lambda_sigma_f_for_both_designs(tmp_path):
    """lf1203_robust.yaml with `objective: mean_minus_sigma, sigma_weight: 0.5` (coarse
    mesh, 20 verification devices): the summary's objective of the robust design and of
    the nominal optimum is f - 0.5 sigma_f of each, and the robust one is the larger."""
    import json

    import yaml
    from typer.testing import CliRunner

    from flapopt.cli import app

    from .conftest import ROOT

    data = yaml.safe_load((ROOT / "configs" / "studies" / "lf1203_robust.yaml").read_text())
    data["device"] = str(ROOT / "configs" / "devices" / "lf1203.yaml")
    data["settings"]["mesh"] = {"intervals": 16, "degree": 4}
    data["settings"]["robust"].update(
        objective="mean_minus_sigma", sigma_weight=0.5,
        verify={"devices": 20, "seed": 7, "allow_fewer": True})
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(out)])
    assert result.exit_code == 0, result.output
    entry = json.loads((out / "summary.json").read_text())["robust"]
    assert entry["converged"] and "mean_minus_sigma" in entry["objective"]
    for name in ("robust", "nominal"):
        design = entry[name]
        assert design["sigma_weight"] == 0.5 and design["objective_sigma"] > 0
        assert design["objective"] == pytest.approx(
            design["nominal_device_objective"] - 0.5 * design["objective_sigma"], rel=1e-12)
    assert entry["robust"]["objective"] > entry["nominal"]["objective"]
    assert entry["steps"][-1]["robust_objective"] == pytest.approx(
        entry["robust"]["objective"], rel=1e-12)
