"""Benchmark: the scenario NLP of the hover study against the number of scenarios K, and
issue 29's target for it — a 16-scenario hover NLP built in <= 2 s and solved in <= 60 s.

The hover study's model, 27 design variables and limits (configs/studies/hover.yaml) on
its 40 x 4 mesh, compiled kernels (FLAPOPT_COMPILE=on, the cache warmed by the first
build), scenario k the device with its air density, PZT modulus and d31 spread by up to
+-3 % (as in design_nlp_scaling.py). First the nominal optimum (K = 1, from the study's
initial design); then K = 4, 8, 16 scenarios started from it — each scenario's orbit by
Newton at the nominal design, the start robust design uses (`optimize.scenario_design`)
— with and without the drive (frequency and AC amplitude) as every scenario's recourse
(--recourse); then the same K from the study's initial design (--cold), each solve
stopped at --seconds (at the end of the iteration that passes it). Last, at the largest
K from the nominal optimum, the linear-solver options IPOPT offers in this CasADi wheel
(MUMPS's permuting scaling, scaling and pivot order; SPRAL) over the first --iterations
iterations, in seconds per iteration against the default's. Run (about 45 minutes here;
--no-options leaves out the last part):

    python benchmarks/scenario_nlp.py

Measured 2026-12-21 on this 2-core machine beside two other jobs (load average 3-4.5):
the seconds are not targets, and the later rows ran under more load than the first.

| K | start | build | solve | iterations | outside the Functions | status, L/W |
|---|---|---|---|---|---|---|
| 1 | initial design | 0.52 s | 2.95 s | 105 | 2.56 s | Solve_Succeeded, 0.68766 |
| 4 | nominal optimum | 0.69 s | 3.85 s | 31 | 3.46 s | Solve_Succeeded, 0.67307 |
| 8 | nominal optimum | 0.91 s | 52.4 s | 198 | 48.0 s | Solve_Succeeded, 0.67295 |
| 16 | nominal optimum | 1.36 s | 24.8 s | 44 | 22.8 s | Solve_Succeeded, 0.67290 |
| 16, recourse | nominal optimum | 2.67 s | 128.6 s | 169 | 120.1 s | Solve_Succeeded, 0.67824 |
| 4 | initial design | 0.61 s | 23.3 s | 157 | 21.4 s | Solve_Succeeded, 0.67307 |
| 8 | initial design | 0.89 s | 742 s | 100 | 739 s | stopped at 600 s, 3.5e-4 |
| 16 | initial design | 4.71 s | 601.5 s | 239 | 571.5 s | stopped at 600 s, 0.491 |

The 16-scenario target holds from the nominal optimum (built in 1.4 s, solved in 25 s);
from the study's initial design it does not: IPOPT's path there passes through
iterates at which the Hessian must be perturbed heavily, and every such iteration
refactorises the KKT matrix several times (at K = 8 the path leads to a design that does
not flap, 7 s an iteration, as it did on the virtual machine). Per iteration at K = 16
against the default MUMPS (first 30 iterations, the load changing between rows):
pivot order QAMD 0.58, AMD 0.62, AMF 0.72, PORD 0.78, permuting scaling off 0.89,
scaling off 0.97, scaling 8 1.26, SPRAL 2.25 — each row reached the same objective to
1e-3, none changes the picture; kept the default. (Until 2026-12-21 this benchmark
ran every scenario NLP on the virtual machine — the start sweep set FLAPOPT_COMPILE
off for the rest of the run — which made each iteration 2-3x slower than stated.)
"""

from __future__ import annotations

import argparse
import json
import os
import time

from design_nlp_scaling import Case

from flapopt import compiled
from flapopt.analysis.periodic import Drive
from flapopt.optimize.scenarios import ScenarioProblem, ScenarioSolution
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
          options: dict | None = None, limits: SolveLimits | None = None,
          nominal: ScenarioSolution | None = None) -> tuple[dict, ScenarioSolution]:
    """Build and solve the K-scenario hover NLP from the study's initial design, or from
    a nominal optimum (each scenario's orbit by Newton at that design); its seconds and
    outcome, and the solution."""
    if nominal is None:
        values = case.start.values
        bases, zs = case.scenarios(K)
    else:
        values = nominal.values
        bases, zs = case.scenarios(K, values, nominal.z[0])
    drive = Drive(values["drive.frequency"], values["drive.dc"], values["drive.ac"])
    clock = time.perf_counter()
    problem = ScenarioProblem(case.model, case.variables, K, "lift_per_weight", case.limits,
                              solver=case.solver, providers=case.providers, ipopt=options,
                              recourse=recourse)
    build = time.perf_counter() - clock
    solution = problem.solve(problem.initial_x(values, zs), bases, [drive] * K, limits)
    functions = sum(v for k, v in solution.stats.items() if k.startswith("t_wall_nlp"))
    row = {"build_s": build, "solve_s": solution.wall_time_s,
           "iterations": solution.iterations, "status": solution.status,
           "objective": solution.objective,
           "outside_functions_s": solution.wall_time_s - functions,
           "per_iteration_s": solution.wall_time_s / max(solution.iterations, 1)}
    origin = "initial" if nominal is None else "nominal"
    print(f"  K {K:2d} from the {origin:7s} recourse {len(recourse)} "
          f"{json.dumps(options or {}):36s} build {build:5.2f} s  solve "
          f"{row['solve_s']:7.2f} s, {row['iterations']:3d} iterations "
          f"({row['outside_functions_s']:.2f} s outside the Functions)  {row['status']} "
          f"{row['objective']:.10g}", flush=True)
    return row, solution


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenarios", type=int, nargs="+", default=[4, 8, 16])
    parser.add_argument("--recourse", type=int, nargs="*", default=[16])
    parser.add_argument("--cold", type=int, nargs="*", default=[4, 8, 16])
    parser.add_argument("--iterations", type=int, default=30)
    parser.add_argument("--seconds", type=float, default=600.0)
    parser.add_argument("--no-options", dest="options", action="store_false")
    args = parser.parse_args()
    case = Case(40)
    os.environ[compiled.MODE_ENV] = "on"    # after the start sweep, which runs on the VM
    rows: dict[str, dict] = {}
    drive = ("drive.frequency", "drive.ac")
    cap = SolveLimits(seconds=args.seconds)
    rows["nominal_1"], nominal = solve(case, 1, limits=cap)    # the cache warmed too
    for K in args.scenarios:
        rows[f"from_nominal_{K}"] = solve(case, K, limits=cap, nominal=nominal)[0]
    for K in args.recourse:
        rows[f"from_nominal_recourse_{K}"] = solve(case, K, recourse=drive, limits=cap,
                                                   nominal=nominal)[0]
    for K in args.cold:
        rows[f"from_initial_{K}"] = solve(case, K, limits=cap)[0]
    K = max(args.scenarios)
    first = SolveLimits(iterations=args.iterations)
    options = LINEAR_SOLVER_OPTIONS if args.options else {}
    if options:
        rows[f"default_{K}_first"] = solve(case, K, limits=first, nominal=nominal)[0]
    for name, option in options.items():
        rows[f"{name}_{K}_first"] = solve(case, K, options=option, limits=first,
                                          nominal=nominal)[0]
    seconds = {f"{name}_{key.removesuffix('_s')}": row[key] for name, row in rows.items()
               for key in ("build_s", "solve_s", "outside_functions_s", "per_iteration_s")}
    ratios = {f"{name}_{K}_per_iteration_over_default":
              rows[f"{name}_{K}_first"]["per_iteration_s"]
              / rows[f"default_{K}_first"]["per_iteration_s"] for name in options}
    ratios[f"build_{K}_over_target_2s"] = rows[f"from_nominal_{K}"]["build_s"] / 2.0
    ratios[f"solve_{K}_from_nominal_over_target_60s"] = (
        rows[f"from_nominal_{K}"]["solve_s"] / 60.0)
    if K in args.cold:
        ratios[f"solve_{K}_from_initial_over_target_60s"] = (
            rows[f"from_initial_{K}"]["solve_s"] / 60.0)
    print(json.dumps({"benchmark": "scenario_nlp", "ratios": ratios, "seconds": seconds}))


if __name__ == "__main__":
    main()
