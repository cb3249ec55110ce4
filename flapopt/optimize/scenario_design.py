"""Robust design by scenarios: K devices drawn from the tolerances share the design
variables in one scenario NLP (`optimize.scenarios.ScenarioProblem`), each with its own
periodic orbit and every limit at its own mesh points, the objective the scenarios'
mean. Each scenario's device is the design's base device moved by a fixed offset of its
parameters, delta_k = D e_k: at a parameter the design does not set, p_k = p_base +
delta_k; at a designed one (a variable's path or a path tied to it) the device takes the
design's value + delta_k, an additive error about the designed value (the offsets of the
scenario NLP, `ScenarioProblem.parameters`), as the back-off's sigma and the
Monte-Carlo's devices take it: a relative tolerance's width is of the study device's
value, applied about the designed value. The drive is the design's in every scenario,
but for the `recourse` drive variables: each scenario has its own copy of those (a built
device driven at its own tuned frequency or amplitude, within the variable's bounds),
the rest of the designed drive shared.

The scenario variates e_k: a scrambled Sobol' draw of K points (scipy.stats.qmc, seeded,
K a power of two), turned into N(0, 1) or U(-1, 1) variates and correlated groups as a
Monte-Carlo draw is (`problems.tolerance_draws.correlated`); or the 2m + 1 sigma points,
the nominal and +- k L_j for each column L_j of the covariance's factor (L L^T = Sigma),
k the chosen multiple of sigma.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from flapopt.analysis.periodic import Drive
from flapopt.optimize.constraints import ConstraintProvider
from flapopt.optimize.nlp import DesignProblem, DesignSolution
from flapopt.optimize.scenarios import ScenarioProblem, ScenarioSolution


def sobol_variates(count: int, distributions: Sequence[str], seed: int) -> np.ndarray:
    """count x m independent standardised variates of a scrambled Sobol' draw: N(0, 1)
    for 'normal', U(-1, 1) for 'uniform'."""
    from scipy.stats import norm, qmc

    unit = qmc.Sobol(d=len(distributions), scramble=True, seed=seed).random(count)
    return np.column_stack([norm.ppf(unit[:, j]) if d == "normal" else 2 * unit[:, j] - 1
                            for j, d in enumerate(distributions)])


def sigma_points(covariance: np.ndarray, k: float) -> np.ndarray:
    """(2m + 1) x m variates: the nominal, then +- k L_j for each column of L."""
    values, vectors = np.linalg.eigh(covariance)
    factor = vectors * np.sqrt(np.clip(values, 0.0, None))
    m = covariance.shape[0]
    points = [np.zeros(m)]
    for j in range(m):
        points += [k * factor[:, j], -k * factor[:, j]]
    return np.array(points)


@dataclass
class ScenarioDesign:
    """The scenario NLP of a robust design, its solution, its start and timings."""

    problem: ScenarioProblem
    solution: ScenarioSolution
    p_bases: list[np.ndarray]
    drives: list[Drive]
    build_time_s: float
    start_time_s: float
    #: each scenario's offsets of its designed parameters (n_p, zero elsewhere)
    designed_offsets: list[np.ndarray] | None = None


def solve_scenarios(problem: DesignProblem, providers: Sequence[ConstraintProvider],
                    p_base: np.ndarray, drive: Drive, nominal: DesignSolution,
                    offsets: np.ndarray, ipopt: dict | None = None,
                    recourse: Sequence[str] = ()) -> ScenarioDesign:
    """The scenario NLP of the design NLP `problem` for devices p_base + offsets[k] at the
    fixed `drive` (its `recourse` drive variables each scenario's own), started from the
    nominal optimum (each scenario's orbit by Newton at the nominal design, from the
    nominal orbit, or from rest if that fails; every recourse copy at the nominal's)."""
    clock = time.perf_counter()
    K = offsets.shape[0]
    scenarios = ScenarioProblem(problem.model, problem.variables, K, problem.objective_name,
                                problem.limits, solver=problem.solver, ipopt=ipopt,
                                providers=providers, recourse=tuple(recourse))
    built = time.perf_counter() - clock
    clock = time.perf_counter()
    names = problem.model.parameter_names
    designed = np.zeros(len(names), dtype=bool)
    designed[[names.index(path) for v in problem.variables if not v.is_drive
              for path in v.paths]] = True
    p_bases, deltas, zs = [], [], []
    solver, model = problem.solver, problem.model
    for k in range(K):
        p_k = p_base + np.where(designed, 0.0, offsets[k])
        p_bases.append(p_k)
        deltas.append(np.where(designed, offsets[k], 0.0))
        at_design = np.where(designed, nominal.p + offsets[k], p_k)
        orbit = solver.solve(nominal.drive, at_design, nominal.z)
        if not orbit.converged:
            orbit = solver.solve_from_rest(nominal.drive, at_design, np.asarray(
                model.reference_coordinates(at_design), dtype=float).ravel())
        if not orbit.converged:
            raise ValueError(f"scenario {k}: no orbit at the nominal optimum "
                             f"({orbit.status})")
        zs.append(orbit.z)
    start = time.perf_counter() - clock
    drives = [drive] * K
    solution = scenarios.solve(scenarios.initial_x(nominal.values, zs), p_bases, drives,
                               offsets=deltas)
    return ScenarioDesign(scenarios, solution, p_bases, drives, built, start, deltas)


def binding_scenarios(design: ScenarioDesign, tolerance: float = 1e-5,
                      multiplier: float = 1e-9) -> dict[str, list[int]]:
    """Which scenarios each limit binds in (rows at a bound with a non-zero multiplier)."""
    sol, problem = design.solution, design.problem
    parameters = problem.parameters(design.p_bases, design.drives,
                                    offsets=design.designed_offsets)
    g = np.asarray(problem.form.evaluate(sol.x, parameters)[6]).ravel()
    found: dict[str, list[int]] = {}
    for grp in problem.groups:
        if grp.name == "orbit":
            continue
        rows = slice(grp.start, grp.stop)
        near = (np.abs(g[rows] - grp.upper) <= tolerance) | (np.abs(g[rows] - grp.lower)
                                                              <= tolerance)
        if np.any(near & (np.abs(sol.lam_g[rows]) > multiplier)):
            found.setdefault(grp.name, []).append(grp.scenario)
    return found


def tuned_device_solution(problem: DesignProblem, providers: Sequence[ConstraintProvider],
                          p_base: np.ndarray, drive: Drive, values: dict[str, float],
                          recourse: Sequence[str], z_start: np.ndarray,
                          ipopt: dict | None = None) -> DesignSolution | None:
    """The nominal device at a design chosen elsewhere with its `recourse` drive tuned for
    it: the design NLP of that one device with the rest of the design fixed (put in
    place) and only the recourse variables free within their bounds, from their values
    in `values`; as a solution of `problem` (`nominal_device_solution`: its multipliers
    zero). None if its orbit or its tuning fails."""
    from flapopt.optimize.optimizer import DesignOptimizer

    optimizer = DesignOptimizer(problem, p_base, drive)
    p, at = optimizer.parameters_of(values), optimizer.drive_of(values)
    own = [v for v in problem.variables if v.name in recourse]
    tuning = DesignProblem(problem.model, own, problem.objective_name, problem.limits,
                           solver=problem.solver, ipopt=ipopt, providers=providers)
    orbit = problem.solver.solve(at, p, z_start)
    if not orbit.converged:
        return None
    tuned = tuning.solve(tuning.initial_x({v.name: values[v.name] for v in own}, orbit.z),
                         p, at)
    if not tuned.success:
        return None
    return nominal_device_solution(problem, p_base, drive, {**values, **tuned.values},
                                   tuned.z, tuned.status, tuned.success, tuned.iterations,
                                   tuned.wall_time_s)


def nominal_device_solution(problem: DesignProblem, p_base: np.ndarray, drive: Drive,
                            values: dict[str, float], z_start: np.ndarray,
                            status: str, success: bool, iterations: int, wall: float
                            ) -> DesignSolution | None:
    """The nominal device at a design chosen elsewhere (the scenario NLP's), as a design
    solution: its orbit by Newton, its objective and limits (the multipliers those of no
    NLP: zero); None if its orbit does not converge."""
    from flapopt.optimize.optimizer import DesignOptimizer

    optimizer = DesignOptimizer(problem, p_base, drive)
    p, at = optimizer.parameters_of(values), optimizer.drive_of(values)
    orbit = problem.solver.solve(at, p, z_start)
    if not orbit.converged:
        return None
    x = problem.initial_x(values, orbit.z)
    parameters = problem.parameters(p_base, drive)
    objective, lift, weight, power, p_out, drive_values, g = (
        np.asarray(v).ravel() for v in problem.evaluate(x, parameters))
    active = []
    for grp in problem.groups:
        if grp.name == "orbit":
            continue
        rows = g[grp.start:grp.stop]
        near = (np.abs(rows - grp.upper) <= 1e-5) | (np.abs(rows - grp.lower) <= 1e-5)
        if np.any(near):
            active.append({"constraint": grp.name, "active_rows": int(near.sum()),
                           "rows": grp.size, "value": float(rows[int(np.argmax(near))]),
                           "side": "upper", "multiplier": None})
    zeros = np.zeros
    return DesignSolution(
        values=dict(values), p=p_out, drive=Drive(*(float(d) for d in drive_values)),
        z=orbit.z, objective=float(objective[0]), mean_lift=float(lift[0]),
        weight=float(weight[0]), mean_input_power=float(power[0]), status=status,
        success=success, iterations=iterations, wall_time_s=wall, stopped_by=None,
        active_constraints=active, x=x, lam_g=zeros(g.size), lam_x=zeros(x.size),
        parameters=parameters)
