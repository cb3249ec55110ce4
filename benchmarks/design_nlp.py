"""Benchmark: the simultaneous design NLP against a nested optimisation, from the same start
to the same optimum, on configs/studies/max_lift_per_weight_suex.yaml (LF1203 under the
SUEX limits: membrane, vein and pitch-hinge thickness, crank length, frequency, V_AC).

  (a) flapopt: one IPOPT solve of design variables and collocation orbit together, exact
      derivatives by automatic differentiation;
  (b) nested: scipy.optimize.minimize (L-BFGS-B, finite-difference gradients) over the same
      scaled design variables and bounds, each evaluation solving the periodic orbit by
      Newton's method (warm-started from the previous orbit) and evaluating the same
      objective Function.

At this optimum only variable bounds are active (the V_AC bound and the voltage rating
coincide), so (b) with bounds alone solves the same problem; the script checks that.
Prints wall times, iterations, orbit solves, the two optima and the ratio. Run:

    python benchmarks/design_nlp.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from scipy.optimize import minimize

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.models import build_model
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.optimizer import DesignOptimizer
from flapopt.study import load_study
from problems import KINDS
from problems.optimize import _bounds_window, _limits, design_variables

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "configs" / "studies" / "max_lift_per_weight_suex.yaml"


def main() -> None:
    study = load_study(STUDY, KINDS)
    s, device = study.settings, study.device
    variables = design_variables(s, device, str(STUDY))
    model = build_model(device, s.environment, s.transmission, s.d31_model)
    p0 = model.parameter_vector(device.parameters)
    drive = Drive(s.frequency, s.drive.dc, s.drive.ac)
    mesh = CollocationMesh(s.mesh.intervals, s.mesh.degree, s.mesh.scheme)
    clock = time.perf_counter()
    solver = PeriodicOrbitSolver(model, mesh)
    solver_build = time.perf_counter() - clock
    clock = time.perf_counter()
    problem = DesignProblem(model, variables, s.objective, _limits(s, device), solver=solver,
                            ipopt={"ipopt.tol": s.tolerance})
    nlp_build = time.perf_counter() - clock
    optimizer = DesignOptimizer(problem, p0, drive)
    window = s.start or _bounds_window(s, device, str(STUDY))
    start = optimizer.start({v.name: v.initial for v in variables},
                            (window.start, window.stop, window.points))
    print(f"start: lift/weight {start.objective:.6g} at "
          f"{start.values['drive.frequency']:.2f} Hz "
          f"(collocation build {solver_build:.2f} s, NLP build {nlp_build:.2f} s)")

    clock = time.perf_counter()
    simultaneous = optimizer.solve(start)
    t_simultaneous = time.perf_counter() - clock
    bounds_only = all(a["constraint"].endswith("bound") or a["constraint"] == "voltage"
                      for a in simultaneous.active_constraints)
    print(f"(a) simultaneous: {simultaneous.status}, {simultaneous.iterations} IPOPT "
          f"iterations, {t_simultaneous:.2f} s, lift/weight {simultaneous.objective:.8g}")

    n = problem.n_design
    last_z = [start.orbit.z]
    counts = {"orbit solves": 0, "Newton steps": 0}

    def negative_objective(u: np.ndarray) -> float:
        values = problem.values_of(u)
        p, trial = optimizer.parameters_of(values), optimizer.drive_of(values)
        orbit = solver.solve(trial, p, last_z[0])
        counts["orbit solves"] += 1
        counts["Newton steps"] += orbit.iterations
        if not orbit.converged:
            return 1e3
        last_z[0] = orbit.z
        x = problem.initial_x(values, orbit.z)
        return -problem.objective_at(x, p0, drive) / start.objective

    clock = time.perf_counter()
    nested = minimize(negative_objective, start.x0[:n], method="L-BFGS-B",
                      bounds=[v.nlp_bounds for v in variables],
                      options={"ftol": 1e-12, "gtol": 1e-9, "maxiter": 500})
    t_nested = time.perf_counter() - clock
    nested_objective = -nested.fun * start.objective
    print(f"(b) nested L-BFGS-B: {nested.message}, {nested.nit} iterations, "
          f"{counts['orbit solves']} orbit solves ({counts['Newton steps']} Newton steps), "
          f"{t_nested:.2f} s, lift/weight {nested_objective:.8g}")

    nested_values = problem.values_of(nested.x)
    print("\noptimum            simultaneous        nested")
    for v in variables:
        print(f"  {v.name:42s} {simultaneous.values[v.name]:.6g}  {nested_values[v.name]:.6g}")
    difference = abs(nested_objective - simultaneous.objective) / simultaneous.objective
    print(f"\nsame problem (only bounds active at the optimum): {bounds_only}")
    print(f"relative difference of the optima: {difference:.2e}")
    print(f"ratio nested / simultaneous: {t_nested / t_simultaneous:.1f}x "
          f"(solve only), {(t_nested + solver_build) / (t_simultaneous + nlp_build + solver_build):.1f}x "  # noqa: E501
          "(including each method's one-off builds)")


if __name__ == "__main__":
    main()
