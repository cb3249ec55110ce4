"""What the optimize kind reports about a verified optimum beyond the solve itself:

- the optimum under the exact slider-rocker kinematics (the NLP uses the linearised
  transmission of Sec. 4.2.2 when the study says so): the same design and drive, the orbit
  solved again with the full phi(x) of (4.1)-(4.5), and the difference in lift-to-weight;
- the exact sensitivities of the optimal objective to every parameter of the device
  (design variables re-optimised: the envelope theorem, `DesignProblem.
  objective_parameter_gradient`), ranked by elasticity: which tolerance of the built
  device matters most;
- the Pareto front of the objective against mean input power by epsilon-constraint: the
  NLP solved again with the mean input power held below fractions of the optimum's,
  each warm-started from the previous point.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from flapopt.analysis.orbit_report import orbit_samples, report
from flapopt.analysis.periodic import PeriodicOrbitSolver
from flapopt.device import Device
from flapopt.optimize.design import parameter_values
from flapopt.optimize.nlp import DesignProblem, DesignSolution
from flapopt.optimize.optimizer import DesignOptimizer
from flapopt.outputs import MEAN_LIFT, MICRONEWTON, lift_to_weight


def exact_kinematics_check(settings, device: Device, problem: DesignProblem,
                           solution: DesignSolution) -> dict:
    """The optimal design and drive with the exact slider-rocker kinematics: its orbit
    from rest (amplitude homotopy if needed), mean lift, lift-to-weight and flap swing,
    and the relative difference from the linearised model's optimum."""
    bound = settings.bound(device, "exact")
    model = bound.model
    p = np.array(bound.p, dtype=float)
    for path, value in parameter_values(problem.variables, solution.values).items():
        if path in model.parameter_names:
            p[model.parameter_names.index(path)] = value
    reference = np.asarray(model.reference_coordinates(p), dtype=float).ravel()
    orbit = PeriodicOrbitSolver(model, problem.mesh).solve_from_rest(solution.drive, p,
                                                                    reference)
    if not orbit.converged:
        return {"kinematics": "exact", "converged": False, "status": orbit.status}
    result = report(model, orbit.drive, orbit.p, *orbit_samples(orbit))
    lift = MICRONEWTON.si_of(result[MEAN_LIFT])
    ratio = lift_to_weight(lift, solution.weight)
    linearised = lift_to_weight(solution.mean_lift, solution.weight)
    return {"kinematics": "exact", "converged": True, "status": orbit.status,
            "lift_to_weight": ratio, MEAN_LIFT: MICRONEWTON.shown(lift),
            "phi_pp_deg": result.get("phi_pp_deg"), "psi_pp_deg": result.get("psi_pp_deg"),
            "relative_difference": (ratio - linearised) / linearised,
            "reaches_hover": ratio >= 1.0}


def optimum_sensitivities(problem: DesignProblem, device: Device, solution: DesignSolution,
                          top: int = 15) -> tuple[list[dict], list[list]]:
    """d objective*/d p for every model parameter that is not a design variable: the
    ranked `top` entries for the summary and every row for a CSV. Elasticity
    (p / J dJ/dp) where p is non-zero; for zero-valued parameters only the derivative."""
    gradient = problem.objective_parameter_gradient(solution)
    names = problem.model.parameter_names
    designed = {path for v in problem.variables for path in v.paths}
    space = device.parameter_space
    rows: list[dict[str, Any]] = []
    for i, name in enumerate(names):
        if name in designed:
            continue
        value = float(solution.p[i])
        elasticity = gradient[i] * value / solution.objective if value != 0 else None
        rows.append({"parameter": name, "value_si": value, "unit": space.si_unit(name),
                     "derivative_per_si": float(gradient[i]),
                     "elasticity": None if elasticity is None else float(elasticity)})
    rows.sort(key=lambda r: -abs(r["elasticity"] or 0.0))
    table = [[r["parameter"], r["unit"], r["value_si"], r["derivative_per_si"],
              "" if r["elasticity"] is None else r["elasticity"]] for r in rows]
    return rows[:top], table


def pareto_front(optimizer: DesignOptimizer, solution: DesignSolution, points: int,
                 lowest: float, say) -> list[dict]:
    """The objective against mean input power: the optimum, then the NLP again with the
    mean input power at most f P* for f from 1 down to `lowest` (`points` values in
    all, the optimum included), each from the previous point. Every point says whether
    IPOPT converged and whether its power bound binds."""
    problem = optimizer.problem
    scale = problem.limits.power_scale
    assert scale is not None   # limits_of sets it when a Pareto front is asked for
    front = [_pareto_point(solution, 1.0, solution.mean_input_power)]
    previous = solution
    for fraction in np.linspace(1.0, lowest, points)[1:]:
        bound = float(fraction * solution.mean_input_power)
        trial = problem.solve(previous.x, optimizer.p_base, optimizer.drive,
                              upper={"max_mean_power": bound / scale})
        front.append(_pareto_point(trial, float(fraction), bound))
        say(f"  Pareto: mean input power <= {bound * 1e6:.4g} uW: objective "
            f"{trial.objective:.4g} ({trial.status})")
        if trial.success:
            previous = trial
    return front


def _pareto_point(solution: DesignSolution, fraction: float, bound: float) -> dict:
    return {"power_fraction": fraction, "max_mean_power_uW": bound * 1e6,
            "mean_input_power_uW": solution.mean_input_power * 1e6,
            "objective": solution.objective,
            "lift_to_weight": solution.mean_lift / solution.weight,
            MEAN_LIFT: MICRONEWTON.shown(solution.mean_lift), "weight_uN": solution.weight * 1e6,
            "frequency_hz": solution.drive.frequency, "status": solution.status,
            "success": solution.success, "design": solution.values}


def hover_statement(optimizer: DesignOptimizer, solution: DesignSolution) -> dict:
    """Whether the optimum hovers (lift-to-weight >= 1) and by what margin. If it does not,
    for each active constraint the relaxation that would reach hover to first order
    (multiplier: d objective / d bound, so delta = (1 - L/W) / multiplier), and, for an
    upper-bounded constraint group, the lift-to-weight of a re-solve with its bound raised
    by that much (confirming or correcting the estimate)."""
    ratio = solution.mean_lift / solution.weight
    statement: dict = {"reaches_hover": ratio >= 1.0, "margin": ratio - 1.0,
                       "binding": [a["constraint"] for a in solution.active_constraints]}
    if ratio >= 1.0 or optimizer.problem.objective_name != "lift_per_weight":
        return statement
    relaxations = []
    for active in solution.active_constraints:
        multiplier = active["multiplier"]
        if multiplier <= 0:
            continue
        entry = {"constraint": active["constraint"], "side": active["side"],
                 "first_order_relaxation": (1.0 - ratio) / multiplier}
        if "sensitivity_per_si" in active:     # a design-variable bound, per SI unit
            entry["first_order_relaxation_si"] = (1.0 - ratio) / active["sensitivity_per_si"]
        elif active["side"] == "upper":
            group = optimizer.problem.group(active["constraint"])
            relaxed = float(group.upper[0] + entry["first_order_relaxation"])
            trial = optimizer.problem.solve(solution.x, optimizer.p_base, optimizer.drive,
                                            upper={group.name: relaxed})
            entry["resolved_upper_bound"] = relaxed
            entry["resolved_lift_to_weight"] = lift_to_weight(trial.mean_lift, trial.weight)
            entry["resolved_status"] = trial.status
        relaxations.append(entry)
    statement["relaxations"] = relaxations
    return statement
