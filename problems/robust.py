"""Robust design in the optimize kind (`robust:`): the optimum's limits held for the devices
that get built, under the fabrication tolerances of the tolerance kind, and verified by
an independent Monte-Carlo.

`method: backoff` (`optimize.backoff`): every limit row g <= ub (and g >= lb) is held k
sigma_g inside its bound, sigma_g the first-order spread of the row over the tolerances
(exact sensitivities, the orbit through the implicit function theorem, the design and
the drive held at the design's: the spread of the devices built to the design and driven
at its drive), k = Phi^-1(confidence) per limit (`confidence`: one value, or one per
limit group by name with `default` for the rest); solved, the back-offs recomputed at
the solution and solved again, warm, until they change by less than `change` (1 %) of
each group's largest.

`method: scenarios` (`optimize.scenario_design`): K devices of a Sobol' draw or the
sigma points share the design in one scenario NLP (a toleranced designed parameter
enters as each scenario's additive offset about the designed value), each driven at the
design's drive but for the `recourse` drive settings (designed drive variables that each scenario
tunes for itself: a built device driven at its own frequency or amplitude), every limit
held in every scenario, the objective their mean; the design reported is the nominal
device's at the scenario design (with recourse, its own drive tuned for it by a design
NLP of that device with only the recourse free). With recourse the verification must
tune the same settings (`verify.tune`), or it would judge the devices at a drive the
design never meant them to run at.

Verification (`verify`): `devices` Monte-Carlo devices drawn from the tolerances with
their own `seed` (a draw of its own: the methods draw nothing from it), built to the
robust design and, beside it under the same draws, to the nominal optimum and to the
study's initial design; each device's orbit solved by Newton at the design's drive (from
the design's orbit), or, with `verify.tune`, at the drive its own drive NLP chooses
(`tuned_point`); then every design limit checked at its mesh points (the NLP's rows, to
the optimize kind's verification tolerance) and its orbit's stability (Floquet
multipliers inside the unit circle). A device whose orbit does not converge, or whose
design the device schema refuses, meets no limit and is counted. The yield is given with
its 95 % Wilson score interval (scipy.stats.binomtest(...).proportion_ci(method=
'wilson')), every limit's too. The devices run on the study's executor (serial or Dask)
as a tolerance study's do."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping, Sequence
from typing import Any, cast

import numpy as np
from flapopt.problems import tolerance_draws as draws
from flapopt.problems import tolerance_values
from flapopt.problems.design_settings import design_variables, limits_of
from flapopt.problems.execution import executor_of, run_plan
from flapopt.problems.inner import InnerAnalysis, inner_study, point_analysis
from flapopt.problems.orbit_point import OrbitPoint
from flapopt.problems.point_coordinates import device_point
from flapopt.problems.robust_settings import INTERVAL_LEVEL, INTERVAL_METHOD, MIN_DEVICES
from flapopt.problems.tuned_point import TunedOrbitPoint, TuneSetting

from flapopt.analysis.periodic import Drive
from flapopt.console import say
from flapopt.device import Device
from flapopt.optimize.backoff import BackoffResult, LimitSpread, iterate_backoff
from flapopt.optimize.design import DRIVE_VARIABLES, DesignVariable, parameter_values
from flapopt.optimize.nlp import DesignProblem, DesignSolution
from flapopt.optimize.objective_spread import iterate_robust_objective
from flapopt.optimize.optimizer import VERIFY_CONSTRAINT_EXCESS
from flapopt.optimize.scenario_design import (
    binding_scenarios,
    nominal_device_solution,
    sigma_points,
    sobol_variates,
    solve_scenarios,
    tuned_device_solution,
)
from flapopt.optimize.sweep import PointOutcome, sample_plan
from flapopt.optimize.sweep_output import tidy_table
from flapopt.outputs import MEAN_LIFT, MICRONEWTON, lift_to_weight
from flapopt.results import SolverError
from flapopt.schema import ConfigError


class _DevicePaths:
    """What a toleranced path of a robust design may be: any numeric device parameter
    (a designed one too: the device is built to the design, then off it)."""

    @staticmethod
    def designed_paths() -> list[str]:
        return []

    @staticmethod
    def drive_paths() -> list[str]:
        return []


def tolerances_of(study) -> tuple[list[draws.Tolerance], list[draws.Correlation]]:
    """The robust block's tolerances and correlation groups in SI, checked as a
    tolerance study's (errors name the field under settings.robust)."""
    robust = study.settings.robust
    field = f"{study.path}: settings.robust.tolerances"
    for k, t in enumerate(robust.tolerances):
        for j, path in enumerate(t.targets):
            if path in DRIVE_VARIABLES or path.startswith("drive."):
                where = f"{field}.{k}.path" if t.path else f"{field}.{k}.paths.{j}"
                raise ConfigError(f"{where}: {path} is a drive setting; a tolerance is of "
                                  "a device parameter (the drive is the design's)")
    tolerances = [tolerance_values.tolerance_of(study, _DevicePaths, t, f"{field}.{k}")
                  for k, t in enumerate(robust.tolerances)]
    tolerance_values.check_distinct(tolerances, field)
    correlations = tolerance_values.correlations_of(study, tolerances, robust.correlations,
                                                    "settings.robust.correlations")
    return tolerances, correlations


def check(study, model) -> None:
    """The robust block against the study and the model; errors name the field."""
    s = study.settings
    for name in ("pareto", "sensitivities"):
        if getattr(s, name):
            raise ConfigError(f"{study.path}: settings.{name}: not computed for a robust "
                              "design (its multipliers are those of the backed-off NLP); "
                              "run it in a study of the nominal optimum")
    if s.robust.verify.tune:
        tuned_point(study)      # its bounds and limits checked (the drive NLP built)
    check_recourse(study)
    tolerances, _ = tolerances_of(study)
    for k, t in enumerate(tolerances):
        for path in t.paths:
            if path not in model.parameter_names:
                raise ConfigError(f"{study.path}: settings.robust.tolerances.{k}: {path} is "
                                  f"not a parameter of model {model.name}")


def check_recourse(study) -> None:
    """Each recourse setting a designed drive variable (its bounds the scenarios' copies'),
    and tuned in the verification too: the devices the scenarios stand for are driven at
    their own drive, so the Monte-Carlo devices must be (`verify.tune` naming it)."""
    robust = study.settings.robust
    designed = [item.path for item in study.settings.design]
    tuned = [t.path for t in robust.verify.tune or []]
    for j, path in enumerate(robust.recourse):
        if path not in designed:
            raise ConfigError(f"{study.path}: settings.robust.recourse.{j}: {path} is not a "
                              "design variable; a scenario's own drive is a copy of a "
                              "designed drive setting (add it to settings.design with its "
                              "bounds)")
        if path not in tuned:
            raise ConfigError(f"{study.path}: settings.robust.verify.tune: {path} is "
                              "recourse (each scenario's own), so each verification device "
                              f"must tune it too: expected tune to name {path}")


def covariance(tolerances: Sequence[draws.Tolerance],
               correlations: Sequence[draws.Correlation]) -> np.ndarray:
    """Covariance of the standardised variates: 1 for a normal one, 1/3 for U(-1, 1), a
    correlation group's block its matrix."""
    sigma = np.diag([1.0 if t.distribution == "normal" else 1.0 / 3.0 for t in tolerances])
    for group in correlations:
        idx = np.array(group.members)
        sigma[np.ix_(idx, idx)] = group.matrix
    return sigma


def directions(model, tolerances: Sequence[draws.Tolerance]) -> np.ndarray:
    """D (n_p x m): each variate's move of the model's parameters, SI per unit variate."""
    names = model.parameter_names
    out = np.zeros((len(names), len(tolerances)))
    for j, t in enumerate(tolerances):
        for path, width in zip(t.paths, t.width, strict=True):
            out[names.index(path), j] = width
    return out


def confidence_factors(study, problem: DesignProblem) -> tuple[dict[str, float],
                                                                dict[str, float]]:
    """(confidence, k = Phi^-1(confidence)) of each limit group; a group named in
    `confidence` that the NLP does not have is refused."""
    from scipy.stats import norm

    given = study.settings.robust.confidence
    names = [g.name for g in problem.groups if g.name != "orbit"]
    if isinstance(given, dict):
        unknown = [n for n in given if n != "default" and n not in names]
        if unknown:
            raise ConfigError(f"{study.path}: settings.robust.confidence.{unknown[0]}: not a "
                              f"limit of this NLP; expected one of {names} or default")
        default = given.get("default")
        asked = {n: given.get(n, default) for n in names}
        levels = {n: c for n, c in asked.items() if c is not None}
    else:
        levels = dict.fromkeys(names, given)
    return levels, {n: float(norm.ppf(c)) for n, c in levels.items()}


def tolerance_record(tolerances, correlations) -> dict:
    """The tolerances (and correlation groups) in the summary, as a tolerance study's."""
    return {"tolerances": [tolerance_values.tolerance_entry(t) for t in tolerances],
            **({"correlations": [{"name": c.name, "tolerances": [tolerances[j].name
                                                                 for j in c.members],
                                  "matrix": c.matrix.tolist()} for c in correlations]}
               if correlations else {})}


def backoff_design(study, built, nominal: DesignSolution
                   ) -> tuple[BackoffResult, dict]:
    """The back-off iteration from the nominal optimum, and its summary entry."""
    s, device = study.settings, study.device
    problem, optimizer = built.problem, built.optimizer
    tolerances, correlations = tolerances_of(study)
    levels, k = confidence_factors(study, problem)
    clock = time.perf_counter()
    spread = LimitSpread(problem, device.kind.constraints,
                         directions(problem.model, tolerances),
                         covariance(tolerances, correlations))
    say(f"robust design (back-off): {len(tolerances)} tolerances, k = "
        + ", ".join(f"{v:.3g}" for v in sorted(set(k.values()))))
    weight = (s.robust.sigma_weight or 1.0) if s.robust.objective == "mean_minus_sigma" \
        else 0.0
    if weight:      # f - lambda sigma_f by its trust-region surrogate
        result = iterate_robust_objective(problem, spread, nominal, optimizer.p_base,
                                          optimizer.drive, k, weight,
                                          s.robust.max_iterations, s.robust.change, say,
                                          s.robust.relaxation)
    else:
        result = iterate_backoff(problem, spread, nominal, optimizer.p_base,
                                 optimizer.drive, k, s.robust.max_iterations,
                                 s.robust.change, say, s.robust.relaxation)
    wall = time.perf_counter() - clock
    solution = result.solution
    g = np.asarray(problem.evaluate(solution.x, solution.parameters)[6]).ravel()
    limits = []
    for grp in problem.groups:
        if grp.name == "orbit":
            continue
        rows = slice(grp.start, grp.stop)
        b, sig = result.backoff[rows], result.sigma[rows]
        slack = np.minimum(grp.upper - b - g[rows], g[rows] - (grp.lower + b))
        lam = np.abs(solution.lam_g[rows])
        worst = int(np.argmin(slack))
        limits.append({"limit": grp.name, "confidence": levels.get(grp.name),
                       "k": k.get(grp.name, 0.0),
                       "largest_sigma": float(np.max(sig)),
                       "largest_backoff": float(np.max(b)),
                       "least_slack": float(slack[worst]),
                       "sigma_at_least_slack": float(sig[worst]),
                       "binding": bool(np.any((slack <= 1e-5) & (lam > 1e-9)))})
    entry = {
        "method": "backoff",
        "drive": "fixed at the design's drive (no per-device tuning in sigma)",
        **tolerance_record(tolerances, correlations),
        "iterations": len(result.steps) - 1, "converged": result.converged,
        "change_tolerance": s.robust.change, "max_iterations": s.robust.max_iterations,
        "relaxation": s.robust.relaxation,
        "wall_time_s": round(wall, 3),
        "steps": [step.__dict__ for step in result.steps],
        "limits": limits,
        "binding": [e["limit"] for e in limits if e["binding"]],
        "nominal": {"objective": nominal.objective,
                    "lift_to_weight": nominal.mean_lift / nominal.weight,
                    MEAN_LIFT: MICRONEWTON.shown(nominal.mean_lift), "design": nominal.values,
                    "status": nominal.status,
                    "active_constraints": [a["constraint"] for a in
                                           nominal.active_constraints]},
        "robust": {"objective": solution.objective,
                   "lift_to_weight": solution.mean_lift / solution.weight,
                   MEAN_LIFT: MICRONEWTON.shown(solution.mean_lift), "design": solution.values,
                   "status": solution.status},
        "objective": "nominal (the objective of the design's nominal device)",
    }
    if weight:      # both designs judged by f - lambda sigma_f
        entry["objective"] = (f"mean_minus_sigma: f - {weight:g} sigma_f, sigma_f the "
                              "objective's first-order spread over the tolerances")
        for name, at in (("nominal", nominal), ("robust", solution)):
            sigma_f = spread.objective_sigma(at.p, at.drive, at.z)
            entry[name].update(objective=at.objective - weight * sigma_f,
                               nominal_device_objective=at.objective,
                               objective_sigma=sigma_f, sigma_weight=weight)
    if not result.converged:
        entry["note"] = (f"the back-offs did not settle within {s.robust.max_iterations} "
                         "solves" if solution.success else
                         f"a backed-off solve failed ({solution.status})")
    return result, entry


def robust_design(study, built, nominal: DesignSolution) -> tuple[DesignSolution, dict]:
    """The robust design of the study's method from the nominal optimum: (the nominal
    device at the robust design, as a design solution; the summary entry)."""
    if study.settings.robust.method == "backoff":
        result, entry = backoff_design(study, built, nominal)
        return result.solution, entry
    return scenario_design(study, built, nominal)


def _design_entry(solution: DesignSolution) -> dict:
    return {"objective": solution.objective,
            "lift_to_weight": solution.mean_lift / solution.weight,
            MEAN_LIFT: MICRONEWTON.shown(solution.mean_lift), "design": solution.values,
            "status": solution.status,
            "active_constraints": [a["constraint"] for a in solution.active_constraints]}


def scenario_variates(study, tolerances, correlations) -> np.ndarray:
    """The scenarios' standardised variates (`scenario_design`)."""
    from scipy.stats import norm

    setting = study.settings.robust.scenarios
    if setting.sampling == "sigma_points":
        return sigma_points(covariance(tolerances, correlations),
                            float(norm.ppf(study.settings.robust.confidence)))
    independent = sobol_variates(setting.devices, [t.distribution for t in tolerances],
                                 setting.seed)
    return draws.correlated(independent, correlations)


def scenario_design(study, built, nominal: DesignSolution) -> tuple[DesignSolution, dict]:
    """The scenario NLP from the nominal optimum, and its summary entry; the design
    solution returned is the nominal device's at the scenario design."""
    s, device = study.settings, study.device
    problem, optimizer = built.problem, built.optimizer
    tolerances, correlations = tolerances_of(study)
    variates = scenario_variates(study, tolerances, correlations)
    offsets = variates @ directions(problem.model, tolerances).T
    say(f"robust design (scenarios): {len(offsets)} devices "
        f"({s.robust.scenarios.sampling}) sharing the design")
    recourse = list(s.robust.recourse)
    ipopt = {"ipopt.tol": s.tolerance}
    design = solve_scenarios(problem, device.kind.constraints, optimizer.p_base,
                             optimizer.drive, nominal, offsets, ipopt=ipopt,
                             recourse=recourse)
    sol = design.solution
    say(f"scenario NLP: IPOPT {sol.status} after {sol.iterations} iterations "
        f"({sol.wall_time_s:.1f} s), mean objective {sol.objective:.5g}")
    if recourse:    # the nominal device at the scenario design, its own drive tuned
        solution = tuned_device_solution(problem, device.kind.constraints, optimizer.p_base,
                                         optimizer.drive, {**nominal.values, **sol.values},
                                         recourse, nominal.z, ipopt)
    else:
        solution = nominal_device_solution(problem, optimizer.p_base, optimizer.drive,
                                           sol.values, nominal.z, sol.status, sol.success,
                                           sol.iterations, sol.wall_time_s)
    if solution is None:
        raise SolverError("the nominal device has no orbit (or no tuned drive) at the "
                          "scenario design")
    entry = {
        "method": "scenarios",
        "drive": (f"each scenario's own {', '.join(recourse)} (recourse), the nominal "
                  "device's tuned for it at the scenario design" if recourse else
                  "the design's drive in every scenario (no recourse)"),
        "recourse": recourse,
        "scenario_drives": [{"frequency_hz": d.frequency, "voltage_dc_V": d.dc,
                             "voltage_ac_V": d.ac} for d in sol.drives],
        **tolerance_record(tolerances, correlations),
        "scenarios": {**s.robust.scenarios.model_dump(), "devices": len(offsets),
                      "variates": variates.tolist()},
        "objective_of_scenarios": "mean of the scenarios' objectives",
        "solver": {"status": sol.status, "success": sol.success,
                   "iterations": sol.iterations, "wall_time_s": sol.wall_time_s,
                   "build_time_s": design.build_time_s,
                   "start_time_s": design.start_time_s,
                   "nlp_variables": int(sol.x.size),
                   "nlp_constraints": int(design.problem.lbg.size)},
        "scenario_objectives": sol.objectives.tolist(),
        "scenario_mean_lift_uN": (sol.mean_lift * 1e6).tolist(),
        "binding_in_scenarios": binding_scenarios(design),
        "iterations": sol.iterations, "converged": sol.success,
        "binding": sorted(binding_scenarios(design)),
        "nominal": _design_entry(nominal),
        "robust": {**_design_entry(solution), "scenario_mean_objective": sol.objective},
        "limits": [],
    }
    if not sol.success:
        entry["note"] = f"the scenario NLP did not converge ({sol.status})"
    return solution, entry


# -- independent Monte-Carlo verification ---------------------------------------------

class LimitsPoint:
    """A device built to a design, at a drive: its orbit (Newton) and every limit of the
    design NLP at its mesh points, and its orbit's stability. Outputs: `meets_all` and
    `meets.<limit>` (1 or 0), `excess.<limit>` (the largest excess over the bound, in
    the limit's ratio; <= 0 met), `stable`, lift_to_weight and mean_lift_uN."""

    UNUSED_SETTINGS: tuple[str, ...] = ()

    def __init__(self, study, limits):
        self.study, self.settings, self.limits = study, study.settings, limits
        self._problems: dict[int, DesignProblem] = {}
        problem = self.problem(self.settings.bound(study.device).model)
        self.groups = [g.name for g in problem.groups if g.name != "orbit"]
        self.tuned = tuned_point(study) if self.settings.robust.verify.tune else None

    def outputs(self) -> dict[str, str]:
        tuned = {} if self.tuned is None else {
            name: unit for name, unit in self.tuned.outputs().items()
            if name.startswith("tuned")}
        return {"meets_all": "1", "stable": "1", "lift_to_weight": "1",
                MEAN_LIFT: MICRONEWTON.label,
                **{f"meets.{g}": "1" for g in self.groups},
                **{f"excess.{g}": "1" for g in self.groups}, **tuned}

    def sensitivity_paths(self, device: Device) -> list[str]:
        return []

    def drive_paths(self) -> list[str]:
        return list(DRIVE_VARIABLES)

    def designed_paths(self) -> list[str]:
        return []

    def problem(self, model) -> DesignProblem:
        """The limits of a fixed device of this model (built once per process)."""
        if id(model) not in self._problems:
            mesh = self.settings.mesh
            from flapopt.analysis.collocation import CollocationMesh

            self._problems[id(model)] = DesignProblem(
                model, [], self.settings.objective, self.limits,
                mesh=CollocationMesh(mesh.intervals, mesh.degree, mesh.scheme),
                providers=self.study.device.kind.constraints)
        return self._problems[id(model)]

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        bound = self.settings.bound(device)
        solver = self.problem(bound.model).solver
        if self.tuned is not None:      # the drive NLP of the device, then its limits
            tuned = self.tuned.evaluate(device, drive, warm, [])
            if not tuned.ok:
                return tuned
            values, z = tuned.warm
            tuned_drive = {**drive, **values}
            outcome = self._limits(bound, Drive(tuned_drive["drive.frequency"],
                                                tuned_drive["drive.dc"],
                                                tuned_drive["drive.ac"]), z)
            outcome.outputs.update({k: v for k, v in tuned.outputs.items()
                                    if k.startswith("tuned")})
            outcome.status = tuned.status
            outcome.warm = tuned.warm
            return outcome
        at = Drive(drive["drive.frequency"], drive["drive.dc"], drive["drive.ac"])
        orbit = (solver.solve(at, bound.p, warm) if warm is not None else
                 solver.solve_from_rest(at, bound.p, bound.reference))
        if not orbit.converged:
            return PointOutcome(False, f"no orbit: {orbit.status}", {})
        return self._limits(bound, at, orbit.z)

    def _limits(self, bound, at: Drive, z: np.ndarray) -> PointOutcome:
        """Every limit of the device `bound` at the drive `at` with its orbit z, and the
        orbit's stability."""
        problem = self.problem(bound.model)
        x = problem.initial_x({}, z)
        P = problem.parameters(bound.p, at)
        _, lift, weight, *_, g = (np.asarray(v).ravel()
                                  for v in problem.evaluate(x, P))
        outputs: dict[str, float | None] = {
            "lift_to_weight": float(lift_to_weight(lift[0], weight[0])),
            MEAN_LIFT: MICRONEWTON.shown(float(lift[0]))}
        met = True
        for grp in problem.groups:
            if grp.name == "orbit":
                continue
            values = g[grp.start:grp.stop]
            excess = float(np.max(np.maximum(values - grp.upper, grp.lower - values)))
            ok = bool(np.isfinite(excess) and excess <= VERIFY_CONSTRAINT_EXCESS)
            outputs[f"excess.{grp.name}"] = excess if np.isfinite(excess) else None
            outputs[f"meets.{grp.name}"] = float(ok)
            met &= ok
        orbit = problem.solver.solve(at, bound.p, z)    # z solves it: no Newton step
        if not orbit.converged:
            return PointOutcome(False, f"no orbit: {orbit.status}", {})
        largest = float(np.max(np.abs(np.linalg.eigvals(problem.solver.monodromy(orbit)))))
        outputs["stable"] = float(largest < 1.0)
        outputs["meets_all"] = float(met and largest < 1.0)
        return PointOutcome(True, str(orbit.status), outputs, warm=z)


def tuned_point(study, field: str = "settings.robust.verify.tune"):
    """The per-device drive tuning of the verification (`tuned_point.TunedOrbitPoint`):
    a periodic analysis of the study's model and mesh at its drive, the drive settings
    named tuned within their bounds under the study's limits and objective."""
    s = study.settings
    periodic = {"environment": s.environment, "kinematics": s.kinematics,
                "d31_model": s.d31_model, "air_model": s.air_model,
                "drives": [{"dc": f"{s.drive.dc!r} V", "ac": f"{s.drive.ac!r} V"}],
                "frequency": f"{s.frequency!r} Hz",
                "mesh": {"intervals": s.mesh.intervals, "degree": s.mesh.degree,
                         "scheme": s.mesh.scheme}}
    inner = inner_study(study, InnerAnalysis(problem="periodic", settings=periodic), field)
    tune = TuneSetting(variables=s.robust.verify.tune, objective=s.objective,
                       limits=s.limits, tolerance=s.tolerance)
    orbit = cast("OrbitPoint", point_analysis(inner, field))   # a periodic study's point
    return TunedOrbitPoint(orbit, tune, inner, field)


def verification_context(study) -> tuple:
    """What evaluates the verification devices, built from the study alone (any
    process): (LimitsPoint, device at coordinates, no sensitivities)."""
    s = study.settings
    limits = limits_of(s, study.device, design_variables(s, study.device, str(study.path)))
    return LimitsPoint(study, limits), device_point(study, "settings.robust.verify"), []


def design_coordinates(variables: Sequence[DesignVariable], solution: DesignSolution
                       ) -> dict[str, float]:
    """A design's device parameters (tied ones included) and its drive, by path, each
    design variable within its bounds (IPOPT may end a hair outside one, and a tuning
    started there would be refused)."""
    values = {v.name: min(max(solution.values[v.name], v.lower), v.upper) for v in variables}
    return {**parameter_values(list(variables), values),
            "drive.frequency": solution.drive.frequency, "drive.dc": solution.drive.dc,
            "drive.ac": solution.drive.ac,
            **{v.name: values[v.name] for v in variables if v.is_drive}}


def initial_coordinates(variables: Sequence[DesignVariable], drive: Drive
                        ) -> dict[str, float]:
    """The study's initial design (its device, each variable at its initial value) and
    drive, by path."""
    values = {v.name: v.initial for v in variables}
    return {**parameter_values(list(variables), values),
            "drive.frequency": values.get("drive.frequency", drive.frequency),
            "drive.dc": values.get("drive.dc", drive.dc),
            "drive.ac": values.get("drive.ac", drive.ac)}


def device_draws(study, design: Mapping[str, float], variates: np.ndarray
                 ) -> list[dict[str, float]]:
    """Each row of variates as the coordinates of a device built to `design`: each
    toleranced path at the design's value (or the device's, when not designed) plus
    width x variate, the rest of the design as it is."""
    tolerances, _ = tolerances_of(study)
    shifted = [draws.Tolerance(t.name, t.distribution, t.paths,
                               tuple(design.get(p, n) for p, n in zip(t.paths, t.nominal,
                                                                      strict=True)),
                               t.width, t.units, t.why) for t in tolerances]
    return [{**design, **row} for row in draws.parameter_values(shifted, variates)]


def yield_entry(met: np.ndarray) -> dict:
    """A yield of `met` (booleans) with its binomial interval."""
    from scipy.stats import binomtest

    n, k = int(met.size), int(np.sum(met))
    if n == 0:
        return {"devices": 0, "met": 0, "yield": None, "interval_95": None}
    ci = binomtest(k, n).proportion_ci(confidence_level=INTERVAL_LEVEL,
                                       method=INTERVAL_METHOD)
    return {"devices": n, "met": k, "yield": k / n,
            "interval_95": [float(ci.low), float(ci.high)]}


def monte_carlo(study, designs: dict[str, dict[str, float]]) -> dict:
    """The independent Monte-Carlo of each design (name -> coordinates) over the same
    draws (see the module text)."""
    s = study.settings
    tolerances, correlations = tolerances_of(study)
    verify = s.robust.verify
    variates = draws.monte_carlo(tolerances, correlations, verify.devices, verify.seed)
    executor = executor_of(s.executor, study.execution)
    tuned = [t.path for t in verify.tune or []]
    entry: dict = {"devices": verify.devices, "seed": verify.seed,
                   "drive": (f"each device's {', '.join(tuned)} tuned by its drive NLP "
                             "under the study's limits (tuned_point), from the design's"
                             if tuned else "each device at its design's drive (not tuned)"),
                   "interval": f"{int(100 * INTERVAL_LEVEL)} % binomial, "
                               f"{INTERVAL_METHOD} score",
                   "limit_tolerance": VERIFY_CONSTRAINT_EXCESS,
                   "executor": {"kind": executor.kind, "workers": executor.workers}}
    if verify.devices < MIN_DEVICES:
        entry["note"] = f"{verify.devices} devices: fewer than the {MIN_DEVICES} a " \
                        "verification takes (allow_fewer)"
    tables = []
    for name, design in designs.items():
        say(f"verification of the {name} design: {verify.devices} devices")
        plan = sample_plan(design, device_draws(study, design, variates),
                           s.executor.chunk_size or 16)
        clock = time.perf_counter()
        # each design's devices are a plan of their own, the design's drive the study's
        # (where a tuning starts); no checkpoint: an optimize study runs whole (the CLI
        # says so to --resume), and one store per destination would have each design's
        # plan discard the one before it
        settings = s.model_copy(update={
            "frequency": design["drive.frequency"],
            "drive": s.drive.model_copy(update={"dc": design["drive.dc"],
                                                "ac": design["drive.ac"]})})
        devices = dataclasses.replace(
            study, name=f"{study.name}:{name}", settings=settings,
            execution=dataclasses.replace(study.execution, checkpoint=None))
        records, _ = run_plan(devices, plan, "flapopt.problems.robust.verification_context",
                              executor, "devices")
        wall = time.perf_counter() - clock
        entry[name] = _tally(records[0], records[1:], wall)
        tables.append((name, records[1:]))
    entry["_devices"] = devices_table(tolerances, tables)
    return entry


def devices_table(tolerances, tables) -> tuple[list[str], list[list]]:
    """robust_devices.csv: every verification device of each design: its toleranced
    parameters, outputs (every limit met or not, its excess), ok and status."""
    units = {p: u for t in tolerances for p, u in zip(t.paths, t.units, strict=True)}
    names: dict[str, str] = {}
    for _, records in tables:
        for r in records:
            names.update({k: (MICRONEWTON.label if k == MEAN_LIFT else "Hz" if k.endswith("_hz")
                              else "V" if k.endswith("_V") else "1")
                          for k in r.outcome.outputs})
    header: list[str] = []
    rows: list[list] = []
    for design, records in tables:
        header, table = tidy_table(records, list(units), names, [], units)
        rows += [[design, *row] for row in table]
    return ["design", *header], rows


def _tally(nominal_record, records, wall: float) -> dict:
    """Yields of one design's devices: every limit's and all of them, failures counted
    as not met."""
    ok = np.array([r.outcome.ok for r in records], dtype=bool)
    outputs = [r.outcome.outputs for r in records]
    names = [k for k in (nominal_record.outcome.outputs or {}) if k.startswith("meets.")]

    def met(key: str) -> np.ndarray:
        return np.array([bool(o.get(key)) if r_ok else False
                         for o, r_ok in zip(outputs, ok, strict=True)], dtype=bool)

    lw = np.array([o.get("lift_to_weight") for o, r_ok in zip(outputs, ok, strict=True)
                   if r_ok], dtype=float)
    return {
        "design_device": {k: v for k, v in nominal_record.outcome.outputs.items()
                          if k.startswith(("meets", "stable", "lift"))}
        if nominal_record.outcome.ok else {"failed": nominal_record.outcome.status},
        "failed": int((~ok).sum()),
        "yield": yield_entry(met("meets_all")),
        "stable": yield_entry(met("stable")),
        "limits": {n.removeprefix("meets."): yield_entry(met(n)) for n in names},
        "lift_to_weight": None if not lw.size else {
            "mean": float(lw.mean()), "std": float(lw.std(ddof=1)) if lw.size > 1 else None,
            "p5": float(np.quantile(lw, 0.05)), "p95": float(np.quantile(lw, 0.95))},
        **({"tuned": int(sum(bool(o.get("tuned")) for o, r_ok in zip(outputs, ok,
                                                                      strict=True) if r_ok))}
           if any("tuned" in o for o in outputs) else {}),
        "wall_time_s": round(wall, 3),
    }


def headline(entry: dict) -> list[str]:
    """The robust design's lines of the optimize headline."""
    rounds = ("back-off rounds of f - lambda sigma_f"
              if str(entry.get("objective", "")).startswith("mean_minus_sigma")
              else "back-off solves")
    done = (f"{entry['iterations']} {rounds}, "
            f"{'converged' if entry['converged'] else 'NOT converged'}"
            if entry["method"] == "backoff" else
            f"{entry['scenarios']['devices']} scenarios ({entry['scenarios']['sampling']}),"
            f" IPOPT {entry['solver']['status']}")
    lines = [f"robust ({entry['method']}): {done}; objective "
             f"{entry['robust']['objective']:.4g} against the nominal "
             f"{entry['nominal']['objective']:.4g}; binding: "
             f"{', '.join(entry['binding']) or 'none'}"]
    mc = entry.get("verification", {})
    for name in ("robust", "nominal", "initial"):
        if name in mc:
            y = mc[name]["yield"]
            if y["yield"] is not None:
                lo, hi = y["interval_95"]
                lines.append(f"  {name} design: yield {100 * y['yield']:.1f} % of "
                             f"{y['devices']} devices (95 % {100 * lo:.1f}-{100 * hi:.1f} %), "
                             f"{mc[name]['failed']} failed")
    return lines




def limits_table(entry: dict) -> tuple[list[str], list[list]]:
    """robust_limits.csv: per limit, its confidence, k, largest sigma and back-off at the
    robust design, whether it binds, and the verified yields of the robust design, the
    nominal optimum and the study's initial design."""
    mc = entry.get("verification", {})
    header = ["limit", "confidence", "k", "largest_sigma", "largest_backoff", "binding",
              "robust_yield", "robust_yield_low", "robust_yield_high", "nominal_yield",
              "nominal_yield_low", "nominal_yield_high", "initial_yield",
              "initial_yield_low", "initial_yield_high"]
    rows = []
    limits = entry["limits"] or [
        {"limit": name, "binding": name in entry.get("binding", [])}
        for name in mc.get("robust", {}).get("limits", {})]
    for e in limits:
        row = [e["limit"], e.get("confidence"), e.get("k"), e.get("largest_sigma"),
               e.get("largest_backoff"), int(e["binding"])]
        for name in ("robust", "nominal", "initial"):
            y = mc.get(name, {}).get("limits", {}).get(e["limit"], {})
            row += [y.get("yield"), *(y.get("interval_95") or [None, None])]
        rows.append(row)
    for key in ("stable", "yield"):
        row = ["all limits" if key == "yield" else "stable orbit", None, None, None, None,
               None]
        for name in ("robust", "nominal", "initial"):
            y = mc.get(name, {}).get(key, {})
            row += [y.get("yield"), *(y.get("interval_95") or [None, None])]
        rows.append(row)
    return header, rows
