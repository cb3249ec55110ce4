"""Benchmark: the simultaneous design NLP against a nested optimisation, from the same start
to the same optimum, on the max_lift_per_weight studies (membrane, vein and pitch-hinge
thickness, crank length, frequency, V_AC).

  (a) flapopt: one IPOPT solve of design variables and collocation orbit together, exact
      derivatives by automatic differentiation;
  (b) nested: scipy.optimize.minimize (SLSQP, finite-difference gradients) over the same
      scaled design variables, bounds and inequality constraints, each evaluation solving
      the periodic orbit by Newton's method (warm-started from the previous orbit) and
      evaluating the same objective and constraint Function.

Two cases: the SUEX study from its initial design (only bounds active at the optimum), and
the redesign study (max_lift_per_weight.yaml) from one of its multi-start points, whose
optimum has path constraints active (hinge bending, buckling). Prints wall times,
iterations, orbit solves, the two optima and the ratio. A single start flatters one method
or the other (from some starts SLSQP stops at a worse optimum), so the redesign study is
also run from every start of its multi-start (0: the initial design, k: its k-th draw),
and so is the hover study (27 design variables):
each method's optimum and time per start (a nested end point counts as an optimum only
when SLSQP reports success there within the constraints, 1e-6 of the scaled rows; IPOPT's
only when it reports success), the ratio where both reach the same optimum,
the total time and the time per start that reaches the best optimum, with and without each
method's one-off builds (collocation; the NLP, its compiled kernels from the cache). Run
(several minutes: hover's nested solves are slow):

    python benchmarks/design_nlp.py
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import numpy as np
from flapopt.problems import KINDS
from flapopt.problems.design_settings import design_variables, limits_of, start_window
from scipy.optimize import minimize

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.optimizer import DesignOptimizer
from flapopt.study import load_study

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "configs" / "studies"
# the design NLP on its compiled kernels (a cold cache compiles them in its build time)
os.environ.setdefault("FLAPOPT_COMPILE", "on")


class Nested:
    """The nested formulation: design u -> orbit z(u) by Newton -> objective and the same
    inequality constraints as the NLP (its orbit rows are satisfied by the inner solve; the
    flap extremes are taken from the orbit). Evaluations at the same u are cached."""

    def __init__(self, problem, optimizer, p0, drive, z0, scale):
        self.problem, self.optimizer, self.p0, self.drive = problem, optimizer, p0, drive
        self.z, self.scale = z0, scale
        self.cache: dict[bytes, tuple[float, np.ndarray]] = {}
        self.orbit_solves = self.newton_steps = 0
        rows = [np.arange(g.start, g.stop) for g in problem.groups if g.name != "orbit"]
        self.rows = np.concatenate(rows)

    def evaluate(self, u: np.ndarray) -> tuple[float, np.ndarray]:
        key = u.tobytes()
        if key not in self.cache:
            values = self.problem.values_of(u)
            p, trial = self.optimizer.parameters_of(values), self.optimizer.drive_of(values)
            orbit = self.optimizer.solver.solve(trial, p, self.z)
            self.orbit_solves += 1
            self.newton_steps += orbit.iterations
            if orbit.converged:
                self.z = orbit.z
                x = self.problem.initial_x(values, orbit.z)
                out = self.problem.evaluate(x, self.problem.parameters(self.p0, self.drive))
                g = np.asarray(out[6]).ravel()[self.rows]
                self.cache[key] = (-float(out[0]) / self.scale, g)
            else:
                self.cache[key] = (1e3, np.full(self.rows.size, 1e3))
        return self.cache[key]

    def constraints(self) -> list[dict]:
        lower, upper = self.problem.lbg[self.rows], self.problem.ubg[self.rows]
        has_lower, has_upper = np.isfinite(lower), np.isfinite(upper)
        def below_upper(u: np.ndarray) -> np.ndarray:
            return upper[has_upper] - self.evaluate(u)[1][has_upper]

        def above_lower(u: np.ndarray) -> np.ndarray:
            return self.evaluate(u)[1][has_lower] - lower[has_lower]

        return [{"type": "ineq", "fun": below_upper}, {"type": "ineq", "fun": above_lower}]

    def violation(self, u: np.ndarray) -> float:
        """The largest violation of the constraint rows at u (the rows are O(1) scaled; an
        orbit that does not converge counts as a violation of 1e3)."""
        g = self.evaluate(u)[1]
        lower, upper = self.problem.lbg[self.rows], self.problem.ubg[self.rows]
        return float(max(np.max(lower - g, initial=0.0), np.max(g - upper, initial=0.0)))


def setup(study_path: Path):
    """The study's NLP and optimizer, and the seconds of the one-off builds."""
    study = load_study(study_path, KINDS)
    s, device = study.settings, study.device
    variables = design_variables(s, device, str(study_path))
    bound = s.bound(device)
    model, p0 = bound.model, bound.p
    drive = Drive(s.frequency, s.drive.dc, s.drive.ac)
    mesh = CollocationMesh(s.mesh.intervals, s.mesh.degree, s.mesh.scheme)
    clock = time.perf_counter()
    solver = PeriodicOrbitSolver(model, mesh)
    solver_build = time.perf_counter() - clock
    clock = time.perf_counter()
    problem = DesignProblem(model, variables, s.objective, limits_of(s, device, variables),
                            solver=solver, providers=device.kind.constraints,
                            ipopt={"ipopt.tol": s.tolerance})
    nlp_build = time.perf_counter() - clock
    optimizer = DesignOptimizer(problem, p0, drive)
    window = start_window(s, variables)
    return study, problem, optimizer, (window.start, window.stop, window.points), \
        solver_build, nlp_build


#: largest constraint violation of a nested optimum that counts as one (the NLP's rows are
#: O(1) scaled; IPOPT's own tolerance is 1e-8)
FEASIBLE = 1e-6


def both_methods(problem, optimizer, start) -> tuple:
    """The simultaneous solve and the nested SLSQP from one start: (solution, seconds,
    nested objective, nested seconds, SciPy result, the Nested evaluator). The nested
    objective is NaN unless SLSQP reports success at a point within the constraints
    (`FEASIBLE`): an end point SLSQP does not call an optimum is not counted as one."""
    clock = time.perf_counter()
    simultaneous = optimizer.solve(start)
    t_simultaneous = time.perf_counter() - clock
    nested = Nested(problem, optimizer, optimizer.p_base, optimizer.drive, start.orbit.z,
                    start.objective)
    clock = time.perf_counter()
    result = minimize(lambda u: nested.evaluate(u)[0], start.x0[:problem.n_design],
                      method="SLSQP", bounds=[v.nlp_bounds for v in problem.variables],
                      constraints=nested.constraints(),
                      options={"ftol": 1e-12, "maxiter": 500})
    t_nested = time.perf_counter() - clock
    counted = result.success and nested.violation(result.x) <= FEASIBLE
    return (simultaneous, t_simultaneous,
            -result.fun * start.objective if counted else float("nan"), t_nested, result,
            nested)


def compare(study_path: Path, timings: dict, start_index: int | None = None) -> None:
    """Both methods from the study's initial design (or from its multi-start point
    `start_index`, drawn as the study's multi-start draws it)."""
    study, problem, optimizer, window, solver_build, nlp_build = setup(study_path)
    s, variables = study.settings, problem.variables
    values = {v.name: v.initial for v in variables}
    if start_index is not None:
        values = optimizer.random_starts(start_index + 1, s.multistart.seed,
                                         s.multistart.sampling)[start_index]
    start = optimizer.start(values, window)
    label = "initial design" if start_index is None else f"multi-start point {start_index}"
    print(f"\n== {study.name}, from the {label}: lift/weight {start.objective:.6g} at "
          f"{start.values['drive.frequency']:.2f} Hz")
    print(f"   one-off builds: collocation {solver_build:.2f} s, NLP {nlp_build:.2f} s")
    simultaneous, t_simultaneous, nested_objective, t_nested, result, nested = both_methods(
        problem, optimizer, start)
    active = [a["constraint"] for a in simultaneous.active_constraints]
    print(f"(a) simultaneous IPOPT: {simultaneous.status}, {simultaneous.iterations} "
          f"iterations, {t_simultaneous:.2f} s, lift/weight {simultaneous.objective:.8g}")
    print(f"    active: {', '.join(active)}")
    print(f"(b) nested SLSQP: {result.message}, {result.nit} iterations, "
          f"{nested.orbit_solves} orbit solves ({nested.newton_steps} Newton steps), "
          f"{t_nested:.2f} s, lift/weight {-result.fun * start.objective:.8g}, largest "
          f"constraint violation {nested.violation(result.x):.1e}"
          + ("" if np.isfinite(nested_objective) else " (not counted as an optimum)"))
    nested_values = problem.values_of(result.x)
    print(f"    {'variable':42s} {'simultaneous':>14s} {'nested':>14s}")
    for v in variables:
        print(f"    {v.name:42s} {simultaneous.values[v.name]:14.6g} "
              f"{nested_values[v.name]:14.6g}")
    difference = abs(nested_objective - simultaneous.objective) / simultaneous.objective
    print(f"    relative difference of the optima: {difference:.2e}")
    timings[study.name] = {"simultaneous": t_simultaneous, "nested": t_nested,
                           "nlp_build": nlp_build, "collocation_build": solver_build,
                           "relative_difference": difference}
    print(f"    ratio nested / simultaneous: {t_nested / t_simultaneous:.1f}x (solve only), "
          f"{(t_nested + solver_build) / (t_simultaneous + nlp_build + solver_build):.1f}x "
          "(including each method's one-off builds)")


def multistart(study_path: Path) -> dict[str, float]:
    """Both methods from every start of the study's multi-start (its initial design and
    its draws): the optima each reaches, the total times, and the time per start that
    reaches the best optimum found."""
    study, problem, optimizer, window, solver_build, nlp_build = setup(study_path)
    s = study.settings
    draws = [{v.name: v.initial for v in problem.variables},
             *optimizer.random_starts(s.multistart.starts, s.multistart.seed,
                                      s.multistart.sampling)]
    rows = []
    for k, values in enumerate(draws):
        start = optimizer.start(values, window)
        if start is None or not np.isfinite(start.objective):
            continue
        simultaneous, t_a, nested_objective, t_b, _, _ = both_methods(problem, optimizer,
                                                                      start)
        rows.append((k, simultaneous.objective if simultaneous.success else np.nan, t_a,
                     nested_objective, t_b))
    best = np.nanmax([objective for r in rows for objective in (r[1], r[3])])
    print(f"\n== {study.name}: every start of its multi-start ({len(rows)} starts), best "
          f"optimum {best:.6g}")
    print(f"   {'start':>5s} {'simultaneous':>13s} {'[s]':>6s} {'nested':>10s} {'[s]':>6s} "
          f"{'same optimum':>13s} {'ratio':>7s}")
    ratios = []
    for k, a, t_a, b, t_b in rows:
        same = abs(a - b) <= 1e-6 * abs(a)
        if same:
            ratios.append(t_b / t_a)
        print(f"   {k:5d} {a:13.6g} {t_a:6.2f} {b:10.6g} {t_b:6.2f} {str(same):>13s} "
              f"{t_b / t_a:6.1f}x")
    at_best = [sum(abs(r[i] - best) <= 1e-6 * best for r in rows) for i in (1, 3)]
    totals = [sum(r[i] for r in rows) for i in (2, 4)]
    per_best = [t / max(n, 1) for t, n in zip(totals, at_best, strict=True)]
    print(f"   starts reaching the best optimum: simultaneous {at_best[0]}, nested "
          f"{at_best[1]}; total solve time {totals[0]:.2f} s vs {totals[1]:.2f} s "
          f"({totals[1] / totals[0]:.1f}x; with the one-off builds "
          f"{(totals[1] + solver_build) / (totals[0] + nlp_build + solver_build):.1f}x)")
    mean = float(np.exp(np.mean(np.log(ratios)))) if ratios else float("nan")
    same = (f"{min(ratios):.1f}x to {max(ratios):.1f}x (geometric mean {mean:.1f}x)"
            if ratios else "- (no start where both reach the same optimum)")
    print(f"   seconds per start reaching the best: {per_best[0]:.2f} vs {per_best[1]:.2f} "
          f"({per_best[1] / per_best[0]:.1f}x); where both reach the same optimum the "
          f"nested / simultaneous ratio is {same}")
    with_builds = [(totals[1] + solver_build) / max(at_best[1], 1),
                   (totals[0] + nlp_build + solver_build) / max(at_best[0], 1)]
    print(f"   with each method's one-off builds: {with_builds[1]:.2f} vs {with_builds[0]:.2f} "
          f"s per start reaching the best ({with_builds[0] / with_builds[1]:.1f}x)")
    return {"multistart_total": totals[1] / totals[0],
            "multistart_total_with_builds": (totals[1] + solver_build)
            / (totals[0] + nlp_build + solver_build),
            "multistart_per_best": per_best[1] / per_best[0],
            "multistart_per_best_with_builds": with_builds[0] / with_builds[1],
            "multistart_same_optimum_geometric_mean": mean}


def main() -> None:
    timings: dict[str, dict[str, float]] = {}
    compare(STUDIES / "max_lift_per_weight_suex.yaml", timings)
    compare(STUDIES / "max_lift_per_weight.yaml", timings, start_index=1)
    ratios = {}
    for name, t in timings.items():
        ratios[f"{name}_solve"] = t["nested"] / t["simultaneous"]
        ratios[f"{name}_with_builds"] = (t["nested"] + t["collocation_build"]) / (
            t["simultaneous"] + t["nlp_build"] + t["collocation_build"])
    for name in ("max_lift_per_weight", "hover"):
        ratios.update({f"{name}_{key}": value for key, value in
                       multistart(STUDIES / f"{name}.yaml").items()})
    print(json.dumps({"benchmark": "design_nlp", "ratios": ratios,
                      "seconds": {f"{name}_{key}": value for name, t in timings.items()
                                  for key, value in t.items() if key != "relative_difference"},
                      "relative_difference": {name: t["relative_difference"]
                                              for name, t in timings.items()}}))


if __name__ == "__main__":
    main()
