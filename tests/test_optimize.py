"""Design optimisation: known optima of a forced oscillator, KKT conditions and a
perturbation grid at an LF1203 optimum, and studies with inconsistent bounds rejected."""

import itertools
import json
import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.orbit_report import orbit_samples, report
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.cli import app
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import build_model
from flapopt.optimize.constraints import (
    ConstraintError,
    CouplerBuckling,
    Limits,
    PitchAmplitude,
)
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.ipopt import OPTIONS
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.optimizer import DesignOptimizer

from .conftest import ROOT
from .oscillator import DAMPING, GAIN, MASS, STIFFNESS, oscillator

DRIVE = Drive(frequency=31.0, dc=0.0, ac=40.0)
NO_LIMITS = Limits(buckling_safety_factor=None)


def mean_dissipation(k: float, frequency: float) -> float:
    """Mean of the oscillator's 'lift' c q'^2, 1/2 c omega^2 |X|^2 with
    X = b V_AC / (k - m omega^2 + i c omega): largest at k = m omega^2 for a fixed omega,
    and at omega^2 = k / m for a fixed k."""
    omega = 2 * np.pi * frequency
    amplitude = GAIN * DRIVE.ac / abs(k - MASS * omega**2 + 1j * DAMPING * omega)
    return 0.5 * DAMPING * omega**2 * amplitude**2


@pytest.fixture(scope="module")
def oscillator_solver():
    model, p = oscillator()
    return PeriodicOrbitSolver(model, CollocationMesh(20, 4)), p


def _solve(solver, p, variable, limits=NO_LIMITS):
    problem = DesignProblem(solver.model, [variable], "lift", limits, solver=solver)
    orbit = solver.solve(DRIVE, p, np.zeros(solver.size))
    solution = problem.solve(problem.initial_x({variable.name: variable.initial}, orbit.z),
                             p, DRIVE)
    return problem, solution


def test_stiffness_optimum_of_a_forced_oscillator_is_m_omega_squared(oscillator_solver):
    solver, p = oscillator_solver
    variable = DesignVariable("k", 1e-5, 2e-4, STIFFNESS, 1e-4, log=True)
    problem, solution = _solve(solver, p, variable)
    assert solution.success, solution.status
    expected = MASS * (2 * np.pi * DRIVE.frequency) ** 2
    assert solution.values["k"] == pytest.approx(expected, rel=1e-6)
    assert solution.mean_lift == pytest.approx(mean_dissipation(expected, DRIVE.frequency),
                                               rel=1e-8)
    assert solution.active_constraints == []
    assert problem.stationarity(solution) < 1e-6


def test_free_frequency_optimum_is_the_natural_frequency(oscillator_solver):
    solver, p = oscillator_solver
    variable = DesignVariable("drive.frequency", 10.0, 60.0, DRIVE.frequency, 30.0)
    _, solution = _solve(solver, p, variable)
    assert solution.success, solution.status
    natural = math.sqrt(STIFFNESS / MASS) / (2 * math.pi)
    assert solution.drive.frequency == pytest.approx(natural, rel=1e-6)


def test_active_bound_reports_the_analytic_sensitivity(oscillator_solver):
    """With k capped below its optimum the bound is active, and its multiplier is
    d(mean dissipation)/dk at the bound."""
    solver, p = oscillator_solver
    cap = 0.6 * MASS * (2 * np.pi * DRIVE.frequency) ** 2
    variable = DesignVariable("k", 1e-5, cap, 0.5 * cap, 1e-4, log=True)
    _, solution = _solve(solver, p, variable)
    assert solution.values["k"] == pytest.approx(cap, rel=1e-6)
    [bound] = solution.active_constraints
    assert bound["constraint"] == "k upper bound"
    step = cap * 1e-6
    slope = (mean_dissipation(cap + step, DRIVE.frequency)
             - mean_dissipation(cap - step, DRIVE.frequency)) / (2 * step)
    assert bound["sensitivity_per_si"] == pytest.approx(slope, rel=1e-4)


@pytest.fixture(scope="module")
def lf1203_optimum():
    """LF1203 at 75/75 V: pitch-hinge thickness and drive frequency for lift per weight,
    pitch within 60 deg, hinges within yield."""
    device = Device.from_config(load_device(ROOT / "configs" / "devices" / "lf1203.yaml"))
    model = build_model(device, "air", "linearised")
    p = model.parameter_vector(device.parameters)
    variables = [DesignVariable("wing.pitch_hinge.thickness", 5e-6, 75e-6, 25.74e-6, 25e-6,
                                log=True),
                 DesignVariable("drive.frequency", 25.0, 50.0, 37.0, 37.0)]
    limits = Limits(yield_safety_factor=1.0, max_pitch=math.radians(60))
    # IPOPT's initial barrier parameter (0.1) on these ~1000 inequality rows outweighs the
    # scaled objective and throws the first iterates far from the start orbit; where they
    # land then depends on rounding (one summation order led to the bound corner 5 um,
    # 50 Hz at L/W 8e-4). Started at 1e-3 the path stays near the start and reaches the
    # interior optimum in both summation orders tried (benchmarks/ipopt_options.py).
    problem = DesignProblem(model, variables, "lift_per_weight", limits,
                            providers=device.kind.constraints, ipopt={"ipopt.mu_init": 1e-3})
    optimizer = DesignOptimizer(problem, p, Drive(37.0, 75.0, 75.0))
    start = optimizer.start({v.name: v.initial for v in variables}, (25.0, 50.0, 26))
    return problem, optimizer, optimizer.solve(start)


def test_lf1203_optimum_satisfies_kkt(lf1203_optimum):
    problem, _, solution = lf1203_optimum
    assert solution.success, solution.status
    assert problem.stationarity(solution) < 1e-6
    g = np.asarray(problem.evaluate(solution.x, solution.parameters)[6]).ravel()
    assert np.all(g >= problem.lbg - 1e-7) and np.all(g <= problem.ubg + 1e-7)
    # complementarity: a multiplier is nonzero only where its constraint is at a bound
    slack = np.minimum(np.abs(g - problem.lbg), np.abs(g - problem.ubg))
    orbit_rows = problem.groups[0].size
    assert np.max(np.abs(solution.lam_g[orbit_rows:] * slack[orbit_rows:])) < 1e-7


def test_no_feasible_neighbour_of_the_lf1203_optimum_is_better(lf1203_optimum):
    """Each neighbour on a 3 x 3 grid (+-1 % in each variable) within the design bounds is
    solved on its own by Newton; none that satisfies the pitch bound lifts more per
    weight."""
    problem, optimizer, solution = lf1203_optimum
    orbit = optimizer.orbit_of(solution)
    best = solution.objective
    weight = solution.weight
    checked = 0
    for factors in itertools.product((0.99, 1.0, 1.01), repeat=2):
        if factors == (1.0, 1.0):
            continue
        values = {name: value * f for (name, value), f in
                  zip(solution.values.items(), factors, strict=True)}
        if not all(v.lower <= values[v.name] <= v.upper for v in problem.variables):
            continue    # outside the design bounds: not a feasible neighbour
        p, drive = optimizer.parameters_of(values), optimizer.drive_of(values)
        neighbour = optimizer.solver.solve(drive, p, orbit.z)
        assert neighbour.converged, neighbour.status
        result = report(neighbour.model, drive, p, *orbit_samples(neighbour))
        if np.max(np.abs(neighbour.states[1])) > math.radians(60):
            continue
        checked += 1
        # the weight does not depend on the hinge thickness or the frequency
        assert result["mean_lift_uN"] * 1e-6 / weight <= best * (1 + 1e-9)
    assert checked >= 4


def _optimize_study(tmp_path: Path, edit) -> Path:
    data = yaml.safe_load((ROOT / "configs" / "studies" / "max_lift_per_weight_suex.yaml")
                          .read_text())
    data["device"] = str(ROOT / "configs" / "devices" / "lf1203.yaml")
    edit(data)
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _design(index: int, **changes):
    def edit(data):
        data["settings"]["design"][index].update(changes)
    return edit


@pytest.mark.parametrize("edit, field, words", [
    (_design(2, lower="60 um", upper="30 um"), "settings.design.2.upper", "upper > lower"),
    (_design(0, lower="5 um"), "settings.design.0.lower", "process limits"),
    (_design(2, upper="100 um"), "settings.design.2.upper", "process limits"),
    (_design(3, initial="3 mm"), "settings.design.3.initial", "outside"),
    (_design(3, lower="0.3 s"), "settings.design.3.lower", "length"),
    (_design(1, path="wing.mass_properties.vien_thickness"), "settings.design.1.path",
     "vein_thickness"),
    (lambda d: d["settings"].update(process="lithography"), "settings.process", ""),
])
def test_inconsistent_design_bounds_are_rejected(tmp_path, edit, field, words):
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", str(_optimize_study(tmp_path, edit)),
                                      "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert field in result.output and words in result.output
    assert not out.exists()


def test_optimize_study_writes_a_verified_optimum(tmp_path):
    def smaller(data):
        data["settings"].update(mesh={"intervals": 24, "degree": 4},
                                start={"start": "20 Hz", "stop": "120 Hz", "points": 21},
                                multistart={"starts": 2, "seed": 3, "max_iterations": 4})
    out = tmp_path / "opt"
    result = CliRunner().invoke(app, ["run", str(_optimize_study(tmp_path, smaller)),
                                      "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert {"summary.json", "design.csv", "orbit.csv", "orbit.png", "lift_vs_frequency.csv",
            "lift_vs_frequency.png", "config.resolved.json"} <= {p.name for p in out.iterdir()}
    summary = json.loads((out / "summary.json").read_text())
    for key in ("lift_to_weight", "mean_lift_uN", "weight_uN", "frequency_hz", "design",
                "active_constraints", "solver_status", "verified"):
        assert key in summary
    assert summary["verified"] and summary["solver_status"] == "Solve_Succeeded"
    assert summary["verification"]["constraint_violations"] == []
    assert summary["lift_to_weight"] > summary["initial"]["lift_to_weight"]
    assert summary["lift_to_weight"] == pytest.approx(
        summary["mean_lift_uN"] / summary["weight_uN"], rel=1e-12)
    assert set(summary["design"]) == {d["path"] for d in yaml.safe_load(
        (ROOT / "configs/studies/max_lift_per_weight_suex.yaml").read_text())["settings"]["design"]}
    assert summary["multistart"]["starts"] == 2
    assert summary["local_optima"] == summary["multistart"]["local_optima"]
    # four IPOPT iterations do not reach an optimum from a drawn start: its budget stops it
    assert summary["multistart"]["iteration_budget"] == 4
    for run in summary["multistart"]["runs"]:
        if run["iterations"] is not None:
            assert run["iterations"] <= 4
            assert (run["stopped_by"] == "iteration_budget") == (
                run["status"] == "Maximum_Iterations_Exceeded")
    budget = summary["mass_budget_mg"]
    assert budget["total"] * 9.81 == pytest.approx(summary["weight_uN"], rel=1e-9)
    assert budget["total"] == pytest.approx(sum(v for k, v in budget.items() if k != "total"))
    assert all(run["status"] for run in summary["multistart"]["runs"])


def test_a_limit_no_provider_serves_is_an_error_not_dropped(oscillator_solver):
    solver, p = oscillator_solver
    variable = DesignVariable("k", 1e-5, 2e-4, STIFFNESS, STIFFNESS)
    with pytest.raises(ConstraintError, match="toggle_margin"):
        DesignProblem(solver.model, [variable], "lift", Limits(toggle_margin=0.1),
                      solver=solver)
    with pytest.raises(ConstraintError, match="no coordinate 'psi'"):
        DesignProblem(solver.model, [variable], "lift", Limits(max_pitch=1.0), solver=solver,
                      providers=(PitchAmplitude(),))
    with pytest.raises(ConstraintError, match="no output .actuator_force."):
        DesignProblem(solver.model, [variable], "lift", Limits(buckling_safety_factor=1.0),
                      solver=solver, providers=(CouplerBuckling(),))


def test_latin_hypercube_starts_and_local_optima():
    """A Latin hypercube puts one start in each of the `starts` strata of every variable
    (in the NLP variable); runs that reached the same design and objective are one local
    optimum, counted, best first."""
    from types import SimpleNamespace

    from flapopt.optimize.optimizer import DesignOptimizer

    variables = [DesignVariable("a", 1.0, 3.0, 2.0, 1.0),
                 DesignVariable("b", 1e-6, 1e-4, 1e-5, 1e-5, log=True)]
    optimizer = DesignOptimizer.__new__(DesignOptimizer)
    optimizer.problem = SimpleNamespace(variables=variables)
    starts = optimizer.random_starts(8, seed=4, sampling="latin_hypercube")
    for v in variables:
        lo, hi = v.nlp_bounds
        strata = sorted(int((v.to_nlp(s[v.name]) - lo) / (hi - lo) * 8) for s in starts)
        assert strata == list(range(8))
    assert optimizer.random_starts(8, seed=4, sampling="latin_hypercube") == starts

    def run(objective, a, b, success=True):
        x = np.array([variables[0].to_nlp(a), variables[1].to_nlp(b), 0.0])
        return {}, SimpleNamespace(objective=objective, success=success, x=x,
                                   values={"a": a, "b": b})
    runs = [run(0.5, 2.0, 1e-5), run(0.9, 1.5, 3e-5), run(0.5 * (1 + 1e-6), 2.0, 1e-5),
            run(0.9, 2.5, 3e-5), run(0.95, 1.0, 1e-6, success=False), ({}, None)]
    optima = optimizer.local_optima(runs)
    # two designs with the same objective are two optima; the cluster reports its best
    assert [o["count"] for o in optima] == [1, 1, 2]
    assert [o["objective"] for o in optima] == pytest.approx([0.9, 0.9, 0.5], rel=1e-5)
    assert sorted(optima[2]["starts"]) == [0, 2] and optima[2]["starts"][0] == 2


def test_a_step_needing_a_hessian_perturbation_above_the_cap_fails():
    """The design NLP's IPOPT refuses a step that needs the Hessian perturbed by more than
    its cap (1e7) instead of refactorising at ever larger perturbations (what made hover's
    wandering starts take seconds per iteration): f = -1e8 (x0 - 0.3)^2 + x1^2 from
    x0 = 0.3 + 1e-8 needs about 2e8, which the previous cap of 1e10 still allowed."""
    x = ca.SX.sym("x", 2)
    nlp = {"x": x, "f": -1e8 * (x[0] - 0.3) ** 2 + x[1] ** 2, "g": x[0] + x[1]}
    inputs = {"x0": [0.3 + 1e-8, 0.0], "lbx": [0, -1], "ubx": [1, 1], "lbg": -10,
              "ubg": 10}

    def solve(options):
        solver = ca.nlpsol("cap", "ipopt", nlp, options)
        solver(**inputs)
        stats = solver.stats()
        return stats, max(stats["iterations"]["regularization_size"], default=0.0)

    capped, largest = solve(OPTIONS)
    assert OPTIONS["ipopt.max_hessian_perturbation"] == 1e7
    assert not capped["success"] and largest <= 1e7
    roomy, largest = solve({**OPTIONS, "ipopt.max_hessian_perturbation": 1e10})
    assert roomy["success"] and largest > 1e7
