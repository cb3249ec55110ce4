"""The robust objective of a back-off design (`robust: {objective: mean_minus_sigma}`):
maximise J = f - lambda sigma_f under the backed-off limits, f the design's objective at
its nominal device (the devices' mean objective to first order), sigma_f its
first-order spread over the tolerances (`backoff.LimitSpread.objective_sigma`: the exact
sensitivity s_f = df/dw dw/de + df/dp D, sigma_f^2 = s_f^T Sigma s_f), lambda >= 0
(`weight`).

sigma_f's gradient in the design is of second order in the orbit (the derivative of
dw/de); it is taken by central differences of sigma_f over each scaled design variable
u_j (step `SIGMA_STEP`, each orbit re-solved by Newton). With the back-offs held, J is
maximised by a trust-region sequential linearisation: each solve maximises the
surrogate f - c^T u, c = lambda d sigma_f/du at the current design u_k (the design NLP's
linear objective term, `DesignProblem(linear_objective=True)`), with the design kept in
|u - u_k| <= radius (scaled units; without the region the linear term sends the design
to its bounds and the iteration cycles); the step is taken if it raises J (the first
after the back-offs moved always, if the current design is outside them), the
radius doubled when the step reached it, and cut to a quarter of the step if it was not
taken,
until a taken step or the radius is below `STEP` (the design settled: no better J
within it). sigma_f = |s_f|_Sigma has a sharp valley where s_f nearly vanishes (a
design whose objective the tolerances hardly move), so the optimum of J may be a kink:
settled means that no design within `STEP` is better, not that a gradient vanishes.
The back-offs are then recomputed at the design (`backoff`) and J maximised again,
until they change by less than `change`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

import numpy as np

from flapopt.analysis.periodic import Drive
from flapopt.optimize.backoff import (
    BackoffResult,
    BackoffStep,
    LimitSpread,
    backed_off_bounds,
    backoff_factors,
    largest_backoff,
    relative_change,
    relaxed,
)
from flapopt.optimize.design import DRIVE_VARIABLES, DesignVariable
from flapopt.optimize.formulation import design_part, design_values
from flapopt.optimize.nlp import DesignProblem, DesignSolution

#: the step in each scaled design variable of sigma_f's central differences
SIGMA_STEP = 1e-6
#: the first trust region's radius, in scaled design variables (a log variable: ~25 %)
RADIUS = 0.25
#: a design step (scaled) below which the design has settled
STEP = 1e-5
#: the trust-region solves of one maximisation at the most
SOLVES = 60
#: a row's excess over its backed-off bound that puts a design outside the back-offs
OUTSIDE = 1e-7


def device_of(problem: DesignProblem, p_base: np.ndarray, drive: Drive,
              values: dict[str, float]) -> tuple[np.ndarray, Drive]:
    """The parameters and drive of a design (values by variable name, SI)."""
    names = problem.model.parameter_names
    p = p_base.copy()
    at = [drive.frequency, drive.dc, drive.ac]
    for v in problem.variables:
        if v.is_drive:
            at[DRIVE_VARIABLES.index(v.name)] = values[v.name]
        else:
            for path in v.paths:
                p[names.index(path)] = values[v.name]
    return p, Drive(*at)


def objective_sigma_gradient(problem: DesignProblem, spread: LimitSpread,
                             solution: DesignSolution, p_base: np.ndarray, drive: Drive,
                             step: float = SIGMA_STEP) -> np.ndarray:
    """d sigma_f / du at a design solution, per scaled design variable u_j, by central
    differences (u_j +- step, the device rebuilt from the design, its orbit re-solved by
    Newton from the solution's); ValueError if an orbit does not converge."""
    u = design_part(problem.variables, solution.values)
    gradient = np.zeros(u.size)
    for j in range(u.size):
        sides = []
        for sign in (1.0, -1.0):
            moved = u.copy()
            moved[j] += sign * step
            p, at = device_of(problem, p_base, drive, design_values(problem.variables, moved))
            orbit = problem.solver.solve(at, p, solution.z)
            if not orbit.converged:
                raise ValueError(f"sigma_f's gradient: no orbit at "
                                 f"{problem.variables[j].name} {sign * step:+g} (scaled; "
                                 f"{orbit.status})")
            sides.append(spread.objective_sigma(p, at, orbit.z))
        gradient[j] = (sides[0] - sides[1]) / (2 * step)
    return gradient


def trust_region(variables: Sequence[DesignVariable], values: dict[str, float],
                 radius: float) -> list[DesignVariable]:
    """The variables with their bounds narrowed to u +- radius (scaled) about the design
    `values`, within their own bounds."""
    region = []
    for v in variables:
        u = v.to_nlp(values[v.name])
        low = max(v.lower, v.from_nlp(u - radius))
        high = min(v.upper, v.from_nlp(u + radius))
        region.append(dataclasses.replace(v, lower=low, upper=high,
                                          initial=min(max(v.initial, low), high)))
    return region


def maximise(problem: DesignProblem, spread: LimitSpread, start: DesignSolution,
             p_base: np.ndarray, drive: Drive, backoff: np.ndarray, weight: float,
             say: Callable[[str], None] = lambda _: None
             ) -> tuple[DesignSolution, float, int, bool]:
    """J = f - weight sigma_f from `start` under the limits backed off by `backoff`, by
    the trust-region iteration of the module text: (the design, its sigma_f, the solves
    taken, whether the design settled)."""
    upper, lower = backed_off_bounds(problem, backoff)
    current = start
    sigma_f = spread.objective_sigma(current.p, current.drive, current.z)
    gradient = objective_sigma_gradient(problem, spread, current, p_base, drive)
    # the first step is taken in any case only if the start is outside the back-offs
    g = np.asarray(problem.evaluate(current.x, current.parameters)[6]).ravel()
    with np.errstate(invalid="ignore"):
        excess = np.maximum(g - (problem.ubg - backoff), problem.lbg + backoff - g)
    first = bool(np.max(excess) > OUTSIDE)
    radius = RADIUS
    for solves in range(1, SOLVES + 1):
        trial = problem.solve(current.x, p_base, drive, upper=upper, lower=lower,
                              objective_gradient=weight * gradient,
                              variables=trust_region(problem.variables, current.values,
                                                     radius))
        if not trial.success:
            say(f"robust objective: IPOPT {trial.status} in the trust region")
            return trial, sigma_f, solves, False
        step = float(np.max(np.abs(design_part(problem.variables, trial.values)
                                   - design_part(problem.variables, current.values)),
                            initial=0.0))
        sigma_trial = spread.objective_sigma(trial.p, trial.drive, trial.z)
        if first or trial.objective - weight * sigma_trial > \
                current.objective - weight * sigma_f:
            current, sigma_f, first = trial, sigma_trial, False
            if step < STEP:
                return current, sigma_f, solves, True
            gradient = objective_sigma_gradient(problem, spread, current, p_base, drive)
            radius = 2 * radius if step >= 0.99 * radius else radius
        else:
            radius = step / 4
            if radius < STEP:
                return current, sigma_f, solves, True
    return current, sigma_f, SOLVES, False


def iterate_robust_objective(problem: DesignProblem, spread: LimitSpread,
                             nominal: DesignSolution, p_base: np.ndarray, drive: Drive,
                             k: dict[str, float], weight: float, max_iterations: int = 10,
                             change: float = 0.01,
                             say: Callable[[str], None] = lambda _: None,
                             relaxation: float = 1.0) -> BackoffResult:
    """The back-off iteration with the objective f - weight sigma_f (the module text),
    from a nominal optimum; k[group] the multiple of sigma each limit group keeps. The
    problem must be built with `linear_objective`."""
    if not problem.form.layout.linear_objective:
        raise ValueError("f - lambda sigma_f needs the design NLP built with "
                         "linear_objective=True")
    factor = backoff_factors(problem, k)
    current = nominal
    sigma = spread.sigma(current.p, current.drive, current.z)
    backoff = factor * sigma
    sigma_f = spread.objective_sigma(current.p, current.drive, current.z)
    steps = [BackoffStep(0, current.status, current.success, current.iterations,
                         current.objective, float("nan"), largest_backoff(problem, backoff),
                         sigma_f, current.objective - weight * sigma_f)]
    converged = False
    for iteration in range(1, max_iterations + 1):
        current, sigma_f, solves, settled = maximise(problem, spread, current, p_base, drive,
                                                     backoff, weight, say)
        if not current.success:
            steps.append(BackoffStep(iteration, current.status, False, current.iterations,
                                     current.objective, float("nan"), {}, None, None, solves,
                                     False))
            break
        sigma = spread.sigma(current.p, current.drive, current.z)
        new = factor * sigma
        moved = relative_change(new, backoff, problem.groups)
        robust = current.objective - weight * sigma_f
        steps.append(BackoffStep(iteration, current.status, True, current.iterations,
                                 current.objective, moved, largest_backoff(problem, new),
                                 sigma_f, robust, solves, settled))
        say(f"robust objective {iteration}: {solves} trust-region solves"
            f"{'' if settled else ' (NOT settled)'}, f {current.objective:.5g}, sigma_f "
            f"{sigma_f:.4g}, f - {weight:g} sigma_f {robust:.5g}; back-offs changed by "
            f"{100 * moved:.2f} %")
        if settled and moved < change:
            converged = True
            break
        backoff = relaxed(backoff, new, relaxation)
    return BackoffResult(current, backoff, sigma, steps, converged, dict(k), weight, sigma_f,
                         current.objective - weight * sigma_f)
