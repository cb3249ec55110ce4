"""Benchmark: the scenario NLP of the hover study against the number of scenarios K, and
issue 29's target for it — a 16-scenario hover NLP built in <= 2 s and solved in <= 60 s.

The hover study's model, 27 design variables and limits (configs/studies/hover.yaml) on
its 40 x 4 mesh, compiled kernels (FLAPOPT_COMPILE=on, the cache warmed first), scenario
k the device with its air density, PZT modulus and d31 spread by up to +-3 % (as in
design_nlp_scaling.py), every solve from the study's initial design. For K = 4, 8, 16
(--scenarios): the build and the solve of the full space (seconds, iterations, objective,
and the part of the solve outside the NLP's Functions: IPOPT's own work, mostly MUMPS),
the same with the drive (frequency and AC amplitude) as every scenario's recourse
(--recourse), each stopped at --seconds (at the end of the iteration that passes it).
Then, at the largest K, the linear-solver options IPOPT offers in this CasADi wheel
(MUMPS's permuting scaling, scaling and pivot order; SPRAL), each over the first
--iterations iterations, in seconds per iteration beside the default's. Run (about 30 minutes here):

    python benchmarks/scenario_nlp.py

Measured 2026-12-21 on this 2-core machine under load (load average 3-6: two other jobs),
so the seconds are not targets (hover.yaml with the credible-design limits, 40 x 4):

| K | build | solve | iterations | outside the Functions | status, L/W |
|---|---|---|---|---|---|
| 4 | 0.70 s | 67.0 s | 157 | 47.3 s | Solve_Succeeded, 0.67307 |
| 4, recourse | 0.80 s | 500.4 s | 255 | 454.4 s | Solve_Succeeded, 0.67667 |
| 8 | 1.91 s | 875 s | 99 | 837.6 s | stopped at 600 s (its iteration ended at 875 s), 3.4e-4 |
| 16 | 2.07 s | 600.2 s | 208 | 455.7 s | stopped at 600 s, 0.431 |

K = 16, the first 30 iterations: default MUMPS 52.2 s (1.74 s an iteration, 37.0 s
outside the Functions); mumps_permuting_scaling 0: 62.8 s (the same iterates); mumps_scaling
0: more than 7 minutes (stopped by hand); the other pivot orders and SPRAL not reached.
The removed reduced space (`optimize.reduced`, each orbit eliminated by Newton) at K = 4:
35 iterations in 306.5 s (8.8 s each, against the full space's 0.43 s), stopped at L/W
0.300. The 16-scenario target (built <= 2 s, solved <= 60 s) is not met: the build is at
it, the solve is MUMPS's (75 % of the seconds) and its iterations.
"""

from __future__ import annotations

import argparse
import json
import os
import time

from design_nlp_scaling import Case

from flapopt import compiled
from flapopt.optimize.scenarios import ScenarioProblem
from flapopt.optimize.solve_limits import SolveLimits

#: IPOPT options tried at the largest K beside the default (MUMPS, its permuting scaling
#: 7, scaling 77 and pivot order 7: automatic choices)
LINEAR_SOLVER_OPTIONS = {
    "mumps_permuting_scaling_0": {"ipopt.mumps_permuting_scaling": 0},
    "mumps_scaling_0": {"ipopt.mumps_scaling": 0},
    "mumps_scaling_8": {"ipopt.mumps_scaling": 8},
    "mumps_pivot_order_0_amd": {"ipopt.mumps_pivot_order": 0},
    "mumps_pivot_order_2_amf": {"ipopt.mumps_pivot_order": 2},
    "mumps_pivot_order_4_pord": {"ipopt.mumps_pivot_order": 4},
    "mumps_pivot_order_6_qamd": {"ipopt.mumps_pivot_order": 6},
    "spral": {"ipopt.linear_solver": "spral"},
}


def solve(case: Case, K: int, recourse: tuple[str, ...] = (),
          options: dict | None = None, limits: SolveLimits | None = None) -> dict:
    """Build and solve the K-scenario hover NLP; its seconds and outcome."""
    bases, zs = case.scenarios(K)
    clock = time.perf_counter()
    problem = ScenarioProblem(case.model, case.variables, K, "lift_per_weight", case.limits,
                              solver=case.solver, providers=case.providers, ipopt=options,
                              recourse=recourse)
    build = time.perf_counter() - clock
    x0 = problem.initial_x(case.start.values, zs)
    solution = problem.solve(x0, bases, [case.drive] * K, limits)
    functions = sum(v for k, v in solution.stats.items() if k.startswith("t_wall_nlp"))
    row = {"build_s": build, "solve_s": solution.wall_time_s,
           "iterations": solution.iterations, "status": solution.status,
           "objective": solution.objective,
           "outside_functions_s": solution.wall_time_s - functions,
           "per_iteration_s": solution.wall_time_s / max(solution.iterations, 1)}
    print(f"  K {K:2d} recourse {len(recourse)} {json.dumps(options or {}):44s} "
          f"build {build:5.2f} s  solve {row['solve_s']:7.2f} s, {row['iterations']:3d} "
          f"iterations ({row['outside_functions_s']:.2f} s outside the Functions)  "
          f"{row['status']} {row['objective']:.10g}", flush=True)
    return row


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenarios", type=int, nargs="+", default=[4, 8, 16])
    parser.add_argument("--recourse", type=int, nargs="*", default=[4, 8, 16])
    parser.add_argument("--iterations", type=int, default=30)
    parser.add_argument("--seconds", type=float, default=600.0)
    args = parser.parse_args()
    os.environ[compiled.MODE_ENV] = "on"
    case = Case(40)
    ScenarioProblem(case.model, case.variables, 1, "lift_per_weight", case.limits,
                    solver=case.solver, providers=case.providers)   # the cache warm
    rows: dict[str, dict] = {}
    drive = ("drive.frequency", "drive.ac")
    cap = SolveLimits(seconds=args.seconds)
    for K in args.scenarios:
        rows[f"full_{K}"] = solve(case, K, limits=cap)
    for K in args.recourse:
        rows[f"recourse_{K}"] = solve(case, K, recourse=drive, limits=cap)
    K = max(args.scenarios)
    first = SolveLimits(iterations=args.iterations)
    rows[f"default_{K}_first"] = solve(case, K, limits=first)
    for name, options in LINEAR_SOLVER_OPTIONS.items():
        rows[f"{name}_{K}_first"] = solve(case, K, options=options, limits=first)
    seconds = {f"{name}_{key.removesuffix('_s')}": row[key] for name, row in rows.items()
               for key in ("build_s", "solve_s", "outside_functions_s", "per_iteration_s")}
    default = rows[f"default_{K}_first"]["per_iteration_s"]
    ratios = {f"{name}_{K}_per_iteration_over_default":
              rows[f"{name}_{K}_first"]["per_iteration_s"] / default
              for name in LINEAR_SOLVER_OPTIONS}
    ratios[f"build_{K}_over_target_2s"] = rows[f"full_{K}"]["build_s"] / 2.0
    ratios[f"solve_{K}_over_target_60s"] = rows[f"full_{K}"]["solve_s"] / 60.0
    print(json.dumps({"benchmark": "scenario_nlp", "ratios": ratios, "seconds": seconds}))


if __name__ == "__main__":
    main()
