"""Benchmark: the design NLP's build, Hessian evaluation and solve against the mesh's
intervals and against the number of scenarios sharing one design — the NLP expanded to
one SX graph (`derivatives="expanded"`, the form before issue 29) beside the same NLP
with its derivatives assembled from per-interval kernels (`optimize.kernels`), on
CasADi's virtual machine and compiled (a warm cache), in one run.

The hover study's model, 27 design variables and limits (configs/studies/hover.yaml),
degree-4 Legendre meshes of 20-160 intervals; K = 4, 8, 16 scenarios on 40 intervals
(the 16-scenario target and IPOPT's linear-solver options: benchmarks/scenario_nlp.py),
scenario k the device with its air density, PZT modulus and d31 spread by up to +-3 %.
Every solve starts from the study's initial design (the best orbit of its start sweep;
each scenario's orbit by Newton at its own parameters). For each case: the build, one
Hessian evaluation (median of 9), the solve (seconds, iterations, objective) and the part
of it outside the NLP's Functions (IPOPT's own work, mostly MUMPS). The cold compile of
the kernels (an empty cache) is timed apart from the warm runs. Ratios are expanded over
compiled kernels. Run (about 30 minutes here; longer with --full):

    python benchmarks/design_nlp_scaling.py          # expanded form up to 80 intervals, K 4
    python benchmarks/design_nlp_scaling.py --full   # and at 160 intervals and K 8
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
from flapopt.problems import KINDS
from flapopt.problems.design_settings import design_variables, limits_of

from flapopt import compiled
from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.optimizer import DesignOptimizer
from flapopt.optimize.scenarios import ScenarioProblem
from flapopt.study import load_study

ROOT = Path(__file__).resolve().parents[1]
SPREAD = ("environment.air_density", "materials.PZT-5H.youngs_modulus", "actuator.d31")
#: each form: (derivatives, FLAPOPT_COMPILE)
FORMS = {"expanded": ("expanded", "off"), "kernels_vm": ("kernels", "off"),
         "kernels_compiled": ("kernels", "on")}


def problem_of(form: str, case, scenarios: int):
    derivatives, mode = FORMS[form]
    os.environ[compiled.MODE_ENV] = mode
    arguments = dict(solver=case.solver, providers=case.providers, derivatives=derivatives)
    if scenarios == 1:
        return DesignProblem(case.model, case.variables, "lift_per_weight", case.limits,
                             **arguments)
    return ScenarioProblem(case.model, case.variables, scenarios, "lift_per_weight",
                           case.limits, **arguments)


class Case:
    """The hover study on a mesh of `intervals`, and its start."""

    def __init__(self, intervals: int):
        study = load_study(ROOT / "configs" / "studies" / "hover.yaml", KINDS)
        s, device = study.settings, study.device
        self.variables = design_variables(s, device, str(study.path))
        self.limits = limits_of(s, device, self.variables)
        bound = s.bound(device)
        self.model, self.p = bound.model, bound.p
        self.providers = device.kind.constraints
        self.solver = PeriodicOrbitSolver(self.model, CollocationMesh(intervals, 4))
        self.drive = Drive(s.frequency, s.drive.dc, s.drive.ac)
        # the start sweep on the virtual machine, the caller's compile mode kept
        previous = os.environ.get(compiled.MODE_ENV)
        os.environ[compiled.MODE_ENV] = "off"
        optimizer = DesignOptimizer(DesignProblem(
            self.model, self.variables, "lift_per_weight", self.limits, solver=self.solver,
            providers=self.providers), self.p, self.drive)
        self.start = optimizer.start({v.name: v.initial for v in self.variables},
                                     (s.start.start, s.start.stop, s.start.points))
        if previous is None:
            del os.environ[compiled.MODE_ENV]
        else:
            os.environ[compiled.MODE_ENV] = previous

    def scenarios(self, K: int, values: dict[str, float] | None = None,
                  z: np.ndarray | None = None) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """The scenarios' parameters and their orbits at a design (the start design by
        default), each by Newton from the orbit `z` (the start's by default)."""
        names = self.model.parameter_names
        values = values or self.start.values
        z = self.start.orbit.z if z is None else z
        drive = Drive(values["drive.frequency"], values["drive.dc"], values["drive.ac"])
        p_start = self.p.copy()
        for v in self.variables:
            for path in ([] if v.is_drive else v.paths):
                p_start[names.index(path)] = values[v.name]
        bases, zs = [], []
        for k in range(K):
            factor = 1.0 + (0.03 * (2 * k / (K - 1) - 1) if K > 1 else 0.0)
            p, p_k = self.p.copy(), p_start.copy()
            for name in SPREAD:
                p[names.index(name)] *= factor
                p_k[names.index(name)] *= factor
            orbit = self.solver.solve(drive, p_k, z)
            if not orbit.converged:
                raise RuntimeError(f"scenario {k}: no orbit at the design ({orbit.status})")
            bases.append(p)
            zs.append(orbit.z)
        return bases, zs


def measure(problem, x0, parameters, solve) -> dict:
    hessian = problem.ipopt.nlp.get_function("nlp_hess_l")
    lam = np.ones(problem.lbg.size)
    times = []
    for _ in range(9):
        clock = time.perf_counter()
        hessian(x0, parameters, 1.0, lam)
        times.append(time.perf_counter() - clock)
    solution = solve()
    functions = sum(v for k, v in solution.stats.items() if k.startswith("t_wall_nlp"))
    return {"hessian_ms": 1e3 * statistics.median(times), "solve_s": solution.wall_time_s,
            "iterations": solution.iterations, "objective": solution.objective,
            "status": solution.status, "outside_functions_s": solution.wall_time_s - functions}


def run_case(case: Case, form: str, scenarios: int) -> dict:
    clock = time.perf_counter()
    problem = problem_of(form, case, scenarios)
    build = time.perf_counter() - clock
    if scenarios == 1:
        x0 = case.start.x0
        parameters = problem.parameters(case.p, case.drive, 1.0)
        row = measure(problem, x0, parameters,
                      lambda: problem.solve(x0, case.p, case.drive))
    else:
        bases, zs = case.scenarios(scenarios)
        drives = [case.drive] * scenarios
        x0 = problem.initial_x(case.start.values, zs)
        parameters = problem.parameters(bases, drives, 1.0)
        row = measure(problem, x0, parameters, lambda: problem.solve(x0, bases, drives))
    row["build_s"] = build
    print(f"  {form:17s} build {build:7.2f} s  Hessian {row['hessian_ms']:8.2f} ms  solve "
          f"{row['solve_s']:7.2f} s, {row['iterations']} iterations ("
          f"{row['outside_functions_s']:.2f} s outside the Functions)  {row['status']} "
          f"{row['objective']:.12g}", flush=True)
    return row


def cold_compile() -> float:
    """Seconds to compile the hover NLP's kernels into an empty cache."""
    previous = os.environ.get(compiled.CACHE_ENV)
    with tempfile.TemporaryDirectory() as empty:
        os.environ[compiled.CACHE_ENV] = empty
        case = Case(20)
        clock = time.perf_counter()
        problem_of("kernels_compiled", case, 1)
        seconds = time.perf_counter() - clock
    if previous is None:
        del os.environ[compiled.CACHE_ENV]
    else:
        os.environ[compiled.CACHE_ENV] = previous
    return seconds


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--full", action="store_true")
    full = parser.parse_args().full
    results: dict = {}
    cold = cold_compile()
    print(f"cold compile of the hover kernels (empty cache, both cores): {cold:.1f} s")
    problem_of("kernels_compiled", Case(20), 1)    # the user cache warm
    for intervals in (20, 40, 80, 160):
        print(f"== {intervals} intervals", flush=True)
        case = Case(intervals)
        forms = ["kernels_vm", "kernels_compiled"]
        if intervals <= 80 or full:
            forms.insert(0, "expanded")
        results[f"intervals_{intervals}"] = {form: run_case(case, form, 1) for form in forms}
    case = Case(40)
    for K in (4, 8, 16):
        print(f"== {K} scenarios, 40 intervals", flush=True)
        forms = ["kernels_compiled"]
        if K <= 4 or (full and K <= 8):
            forms.insert(0, "expanded")
        results[f"scenarios_{K}"] = {form: run_case(case, form, K) for form in forms}
    ratios, seconds = {}, {"compile_cold": cold}
    for name, rows in results.items():
        for form, row in rows.items():
            for key in ("build_s", "solve_s", "outside_functions_s"):
                seconds[f"{name}_{form}_{key.removesuffix('_s')}"] = row[key]
            seconds[f"{name}_{form}_hessian"] = row["hessian_ms"] / 1e3
        if "expanded" in rows:
            for key in ("build_s", "hessian_ms", "solve_s"):
                ratios[f"{name}_{key.rsplit('_', 1)[0]}_expanded_over_compiled"] = (
                    rows["expanded"][key] / rows["kernels_compiled"][key])
        if "kernels_vm" in rows:
            ratios[f"{name}_hessian_vm_over_compiled"] = (
                rows["kernels_vm"]["hessian_ms"] / rows["kernels_compiled"]["hessian_ms"])
    print(json.dumps({"benchmark": "design_nlp_scaling", "ratios": ratios,
                      "seconds": seconds}))


if __name__ == "__main__":
    main()
