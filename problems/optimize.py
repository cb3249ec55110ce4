"""Design optimisation: maximise lift per weight (or lift, or lift per power) over named
device parameters and drive settings, with the periodic orbit inside one NLP (IPOPT),
under fabrication, strength, validity and voltage limits; verified at the optimum."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from flapopt.problems import device_file, robust
from flapopt.problems.design_settings import (
    RATED_FIELD_PARAMETER,
    Settings,
    design_variables,
    limits_of,
    rated_field_parameter,
    start_window,
)
from flapopt.problems.execution import executor_of
from flapopt.problems.mesh_settings import check_mesh
from flapopt.problems.orbit_evaluation import sweep_drive
from flapopt.problems.settings import (
    FrequencyRange,
    check_drives,
    check_model_options,
)

from flapopt import plots
from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.continuation import FrequencyGrid
from flapopt.analysis.orbit_report import orbit_samples, time_series
from flapopt.analysis.orbit_report import report as report_orbit
from flapopt.analysis.periodic import Drive, PeriodicOrbit, PeriodicOrbitSolver
from flapopt.console import progress, say
from flapopt.device import Device
from flapopt.models.common import air_model_record
from flapopt.optimize.constraints import Limits, missing_providers
from flapopt.optimize.design import DesignVariable, parameter_values
from flapopt.optimize.executors import DaskExecutor, PointContext, SerialExecutor
from flapopt.optimize.nlp import DesignProblem, DesignSolution
from flapopt.optimize.optimizer import VERIFY_CONSTRAINT_EXCESS, DesignOptimizer, Start
from flapopt.optimize.solve_limits import SolveLimits
from flapopt.outputs import MEAN_LIFT, MICRONEWTON, lift_to_weight
from flapopt.results import Result, SolverError, config_hash
from flapopt.schema import ConfigError

# -- validation against the device -----------------------------------------------------

NEEDS_DEVICE = True


def check(study) -> None:
    settings, device, source = study.settings, study.device, str(study.path)
    variables = design_variables(settings, device, source)
    check_drives([settings.drive], device, source)
    if not device.kind.can("lift"):
        raise ConfigError(f"{source}: device: optimisation of lift needs a device whose "
                          f"model has a mean lift; model {device.kind.name!r} has none")
    model = check_model_options(settings, device, source)
    check_mesh(settings.mesh, model.n, f"{source}: settings.mesh")
    missing = missing_providers(limits_of(settings, device, variables), device.kind.constraints)
    if missing:
        raise ConfigError(f"{source}: settings.limits: {', '.join(missing)}: not a constraint "
                          f"that model {device.kind.name!r} provides")
    if settings.check_exact_kinematics and settings.kinematics == "exact":
        raise ConfigError(f"{source}: settings.check_exact_kinematics: the study's "
                          "kinematics are exact already; it checks a linearised optimum")
    if settings.robust is not None:
        if limits_of(settings, device, variables).rated_voltage_per is not None:
            raise ConfigError(f"{source}: settings.robust: a rated field (the voltage rating "
                              f"following a designed {RATED_FIELD_PARAMETER}) is not "
                              "supported by robust design; limit the layer fields "
                              "(limits.piezo_field_safety_factor) instead")
        robust.check(study, model)
    if settings.start is not None and start_window(settings, variables) is None:
        raise ConfigError(f"{source}: settings.start: a start sweep needs drive.frequency "
                          "among the design variables")


# -- solve and report -------------------------------------------------------------------

def _display(device: Device, name: str, value: float) -> tuple[float, str]:
    return device.parameter_space.display(name, value)


def _orbit_report(orbit: PeriodicOrbit) -> dict:
    return report_orbit(orbit.model, orbit.drive, orbit.p, *orbit_samples(orbit))


@dataclass
class Optimization:
    """The NLP of a study and what runs it, built once per process."""

    variables: list[DesignVariable]
    problem: DesignProblem
    optimizer: DesignOptimizer
    limits: Limits
    window_range: FrequencyRange | None
    window: tuple[float, float, int] | None
    build_time: float


def build_optimization(study, ipopt: dict | None = None) -> Optimization:
    """The study's design NLP (collocation, constraints, IPOPT with extra `ipopt`
    options if given) and its optimizer."""
    s, device = study.settings, study.device
    variables = design_variables(s, device, str(study.path))
    bound = s.bound(device)
    model = bound.model
    mesh = CollocationMesh(s.mesh.intervals, s.mesh.degree, s.mesh.scheme)
    clock = time.perf_counter()
    solver = PeriodicOrbitSolver(model, mesh)
    limits = limits_of(s, device, variables)
    # a robust mean - lambda sigma objective: its surrogate's linear term (`backoff`)
    linear = s.robust is not None and s.robust.objective == "mean_minus_sigma"
    problem = DesignProblem(model, variables, s.objective, limits, solver=solver,
                            ipopt={"ipopt.tol": s.tolerance, **(ipopt or {})},
                            providers=device.kind.constraints, linear_objective=linear)
    build_time = time.perf_counter() - clock
    optimizer = DesignOptimizer(problem, bound.p, Drive(s.frequency, s.drive.dc, s.drive.ac))
    window_range = start_window(s, variables)
    window = None if window_range is None else (window_range.start, window_range.stop,
                                                window_range.points)
    return Optimization(variables, problem, optimizer, limits, window_range, window,
                        build_time)


def start_limits(settings: Settings) -> SolveLimits:
    """What one multi-start start may take: its iteration budget, and the wall-clock
    safety net."""
    return SolveLimits(settings.multistart.max_iterations, settings.solve_time_limit)


def solve_start(context, values: dict[str, float]):
    """One start of a multistart, in any process (the NLP built once per process)."""
    built = context.build()
    return values, built.optimizer.solve_from(values, built.window,
                                              start_limits(context.study.settings))


@dataclass(frozen=True)
class OptimizeSolution:
    """What an optimize study computed: the NLP, its start, every IPOPT solve (the
    optimum, the multi-start's, robust design's), the optimum's verification and the
    analyses of the optimum (hover, exact kinematics, sensitivities, Pareto front, robust
    verification by Monte Carlo, lift against frequency)."""

    built: Optimization
    """The NLP and its optimizer (the variables, the limits, the start window, the build
    time)."""
    executor: SerialExecutor | DaskExecutor
    """What ran the multi-start."""
    start: Start
    """The start at the initial design (its values, NLP point and orbit)."""
    initial: dict
    """The initial design point (objective, lift, weight, power, design, the constraints
    it violates)."""
    runs: list[tuple[dict, DesignSolution | None]]
    """The multi-start's starts and their solutions (None: no start orbit); empty
    without a multi-start."""
    nominal: DesignSolution
    """The best (nominal) optimum, before robust design."""
    optimum: DesignSolution
    """The optimum reported: the robust one with robust design, else the nominal."""
    verification: dict
    """The optimum's verification (the orbit re-solved, every limit, CVODES)."""
    orbit: PeriodicOrbit
    """The verification's re-solved orbit at the optimum."""
    extras: dict
    """The analyses of the optimum (`_optimum_extras`): hover, and as the study asks the
    exact-kinematics check, sensitivities (and `_sensitivity_table`) and Pareto front."""
    robust: dict | None
    """Robust design's summary entry, its Monte Carlo verification included (None without
    robust design)."""
    robust_devices: tuple[list[str], list[list]] | None
    """The Monte Carlo devices' table (header, rows), with robust design."""
    comparison: dict[str, list[list[float]]]
    """Mean lift against frequency of the initial and optimal design, by design: rows of
    frequency [Hz], flap p-p [deg], mean lift [uN] (empty without a range)."""


def solve(study) -> OptimizeSolution:
    """Build the NLP, start, solve (multi-start, robust design), verify and analyse the
    optimum."""
    s = study.settings
    executor = executor_of(s.executor, study.execution)   # a cluster that is not there
    device = study.device                                  # is refused before any solve
    model = s.bound(device).model
    mesh = CollocationMesh(s.mesh.intervals, s.mesh.degree, s.mesh.scheme)
    say(f"building the NLP: {len(design_variables(s, device, str(study.path)))} design "
        f"variables + {2 * model.n * mesh.size} orbit unknowns ({mesh.intervals} x degree "
        f"{mesh.degree} {mesh.scheme})")
    built = build_optimization(study)
    variables, problem, optimizer = built.variables, built.problem, built.optimizer
    window_range, window = built.window_range, built.window
    p0, base_drive = optimizer.p_base, optimizer.drive
    initial_values = {v.name: v.initial for v in variables}
    start = optimizer.start(initial_values, window)
    if start is None:
        raise SolverError("no periodic orbit converged at the initial design "
                            f"({optimizer.solver.max_iterations} Newton iterations at each "
                            "frequency of the start sweep); cannot start the optimisation")
    initial = _design_point(problem, optimizer, start.x0, device)
    initial["violations"] = problem.violations(start.x0, p0, base_drive)
    start_frequency = start.values.get("drive.frequency", s.frequency)
    violated = ", ".join(v["constraint"] for v in initial["violations"])
    say(f"initial design: lift/weight {initial['lift_to_weight']:.4g} "
        f"({initial[MEAN_LIFT]:.4g} uN) at {start_frequency:.2f} Hz"
        + (f"; violates {violated}" if violated else ""))

    solution = optimizer.solve(start)
    say(f"IPOPT: {solution.status} after {solution.iterations} iterations "
          f"({solution.wall_time_s:.2f} s)")
    runs = []
    if s.multistart.starts:
        starts = optimizer.random_starts(s.multistart.starts, s.multistart.seed,
                                         s.multistart.sampling)
        say(f"multi-start: {len(starts)} starts ({executor.kind}"
            + (f", {executor.workers} workers)" if executor.kind == "dask" else ")"))
        context = PointContext("flapopt.problems.optimize", "build_optimization", study,
                               config_hash(study.resolved())).primed(built)
        with progress(len(starts), "multi-start", "start") as bar:
            runs = executor.map(solve_start, context, starts, on_result=lambda _: bar.update(1))
        better = [r for _, r in runs if r is not None and r.success
                  and r.objective > solution.objective * (1 + 1e-9)]
        if better:
            solution = max(better, key=lambda r: r.objective)
    nominal, robust_entry, robust_devices = solution, None, None
    if s.robust is not None:
        solution, robust_entry = robust.robust_design(study, built, solution)
    verification, orbit = optimizer.verify(solution)
    say(f"verification: {'passed' if verification['verified'] else 'FAILED'} "
          f"(re-solve {verification['newton_status']}, closure "
          f"{verification.get('closure_error', float('nan')):.2g}, Floquet "
          f"{verification.get('floquet_max_abs', float('nan')):.3f})")
    extras = _optimum_extras(study, built, solution)
    if robust_entry is not None:
        monte_carlo = robust.monte_carlo(study, {
            "robust": robust.design_coordinates(variables, solution),
            "nominal": robust.design_coordinates(variables, nominal),
            "initial": robust.initial_coordinates(variables, base_drive)})
        robust_devices = monte_carlo.pop("_devices")
        robust_entry["verification"] = monte_carlo
    compare_range = s.compare or window_range
    comparison = _compare(compare_range, optimizer, start.values,
                          solution) if compare_range else {}
    return OptimizeSolution(built, executor, start, initial, runs, nominal, solution,
                            verification, orbit, extras, robust_entry, robust_devices,
                            comparison)


def report(study, solution: OptimizeSolution) -> Result:
    """The summary, design.csv, optimal_device.yaml, the orbit, and as computed the
    robust, multi-start, sensitivity, Pareto and lift-against-frequency tables and
    figures (failed without a verified optimum)."""
    s = study.settings
    built, executor, runs = solution.built, solution.executor, solution.runs
    variables, problem, optimizer = built.variables, built.problem, built.optimizer
    limits, build_time = built.limits, built.build_time
    device, start, initial = study.device, solution.start, solution.initial
    verification, orbit, robust_entry = solution.verification, solution.orbit, solution.robust
    comparison = solution.comparison
    extras = dict(solution.extras)
    model = problem.model
    best = solution.optimum
    optimum = _design_point(problem, optimizer, best.x, device)
    optimal_drive, optimal_device = _optimal_export(study, variables, best,
                                                    verification["verified"])
    summary = {
        "study": study.name, "device": device.config.name, "problem": "optimize",
        "model": model.name, **air_model_record(s.environment, s.air_model),
        "objective": s.objective, "process": s.process,
        "lift_to_weight": best.mean_lift / best.weight,
        "reaches_hover": best.mean_lift >= best.weight,
        "hover": extras.pop("hover"),
        "improvement_over_initial": best.objective / initial["objective"],
        MEAN_LIFT: MICRONEWTON.shown(best.mean_lift), "weight_uN": best.weight * 1e6,
        "frequency_hz": best.drive.frequency,
        "design": best.values,
        "design_display": optimum["design_display"],
        #: parameters set to a variable's value (`tied:` in the design settings)
        "tied": {v.name: list(v.tied) for v in variables if v.tied},
        "mass_budget_mg": _mass_budget(problem.model, best.p),
        "active_constraints": best.active_constraints,
        "solver_status": best.status, "success": best.success,
        "verified": verification["verified"], "verification": verification,
        "solver": {"iterations": best.iterations, "wall_time_s": best.wall_time_s,
                   "build_time_s": build_time, "nlp_variables": int(best.x.size),
                   "nlp_constraints": int(problem.lbg.size)},
        "drive": {"frequency_hz": best.drive.frequency, "voltage_dc_V": best.drive.dc,
                  "voltage_ac_V": best.drive.ac},
        #: the drive as a study writes it, and the optimum as a device file
        "optimal_drive": optimal_drive, "optimal_device": "optimal_device.yaml",
        "orbit": _orbit_report(orbit) if orbit.converged else None,
        "initial": initial,
        "limits": {**limits.__dict__, "process": s.process},
        **{key: value for key, value in extras.items() if not key.startswith("_")},
    }
    if runs:
        objectives = [r.objective for _, r in runs if r is not None and r.success]
        optima = optimizer.local_optima(runs)
        summary["local_optima"] = optima
        summary["multistart"] = {
            "starts": len(runs), "succeeded": len(objectives),
            "sampling": s.multistart.sampling, "local_optima": optima,
            "iteration_budget": s.multistart.max_iterations,
            "time_limit_s": s.solve_time_limit,
            "executor": {"kind": executor.kind, "workers": executor.workers},
            "objective_min": min(objectives, default=None),
            "objective_max": max(objectives, default=None),
            # a start that never reached IPOPT says why
            "runs": [{"start": values, "status": _start_status(optimizer, values, r),
                      "iterations": None if r is None else r.iterations,
                      # which limit stopped the start: its iteration budget or the
                      # wall-clock safety net (None: IPOPT finished)
                      "stopped_by": None if r is None else r.stopped_by,
                      "objective": None if r is None else r.objective,
                      "design": None if r is None else r.values} for values, r in runs]}

    if robust_entry is not None:
        summary["robust"] = robust_entry
    result = Result(summary)
    result.table("design.csv", ["variable", "unit", "lower", "initial", "optimal",
                                 "upper"], _design_rows(device, variables, best))
    result.text("optimal_device.yaml", optimal_device)
    if orbit.converged:
        header, rows = time_series(model, orbit_samples(orbit)[1], orbit.drive, orbit.p)
        result.table("orbit.csv", header, rows.tolist())
        assert start.orbit is not None   # the start sweep's orbit
        result.figure("orbit.png", _orbit_figure(study, start.orbit, orbit))
    if robust_entry is not None:
        result.table("robust_limits.csv", *robust.limits_table(robust_entry))
        assert solution.robust_devices is not None   # with the robust entry
        result.table("robust_devices.csv", *solution.robust_devices)
    if runs and summary["multistart"]["local_optima"]:
        result.figure("local_optima.png", _optima_figure(study, summary["multistart"]))
    if "_sensitivity_table" in extras:
        result.table("sensitivities.csv", ["parameter", "unit", "value", "derivative_per_si",
                                           "elasticity"], extras["_sensitivity_table"])
    if extras.get("pareto"):
        result.table("pareto.csv", ["power_fraction", "mean_input_power_uW",
                                    "lift_to_weight", MEAN_LIFT, "weight_uN",
                                    "frequency_hz", "status"],
                     [[p["power_fraction"], p["mean_input_power_uW"], p["lift_to_weight"],
                       p[MEAN_LIFT], p["weight_uN"], p["frequency_hz"], p["status"]]
                      for p in extras["pareto"]])
        result.figure("pareto.png", _pareto_figure(study, extras["pareto"]))
    if comparison:
        result.table("lift_vs_frequency.csv",
                      ["design", "frequency_hz", "phi_pp_deg", MEAN_LIFT],
                      [[name, *row] for name, rows in comparison.items() for row in rows])
        result.figure("lift_vs_frequency.png", _comparison_figure(study, comparison, best))
    if not (best.success and verification["verified"]):
        return result.failed(f"the optimisation did not produce a verified optimum (IPOPT: "
                             f"{best.status}; verification "
                             f"{'passed' if verification['verified'] else 'failed'})")
    return result


def _optimal_export(study, variables: list[DesignVariable], solution: DesignSolution,
                    verified: bool) -> tuple[dict[str, str], str]:
    """The optimum's drive (quantity texts) and the optimum as a device file: every
    designed parameter (tied ones included) and, for a rated field, the voltage rating at
    the designed piezo thickness (the rating the NLP held), with where it came from.

    IPOPT relaxes every bound by its `bound_relax_factor` (1e-8 relative), so a value at
    a bound may lie past it by as much: it is written at the bound, and a drive at a
    binding voltage rating is scaled onto the rating (by less than
    VERIFY_CONSTRAINT_EXCESS), so that a study of the device (an optimize study from it
    with the same bounds, a study at that drive) is not refused for it; the summary's
    `design` and `drive` keep IPOPT's values."""
    device = study.device
    values = {v.name: min(max(solution.values[v.name], v.lower), v.upper) for v in variables}
    designed = parameter_values(variables, values)
    tied = {path: v.name for v in variables for path in v.tied}
    derived = {}
    rating = device.config.actuator.rated_voltage
    per = rated_field_parameter(study.settings.limits, list(designed))
    if per is not None and rating is not None:
        rating = rating * designed[per] / device.parameters[per]
        designed["actuator.rated_voltage"] = rating
        derived["actuator.rated_voltage"] = f"a rated field: the rating scaled with {per}"
    frequency, dc, ac = (values.get(f"drive.{name}", getattr(solution.drive, name))
                         for name in ("frequency", "dc", "ac"))
    peak = abs(dc) + abs(ac)
    if rating is not None and rating < peak <= rating * (1 + VERIFY_CONSTRAINT_EXCESS):
        dc, ac = dc * rating / peak, ac * rating / peak
    drive = device_file.optimal_drive(frequency, dc, ac)
    provenance = [
        f"objective {study.settings.objective} = {solution.objective!r}, lift-to-weight "
        f"{solution.mean_lift / solution.weight!r}; IPOPT {solution.status}; verified: "
        f"{'yes' if verified else 'NO (see the study summary)'}",
        f"study config sha256 {config_hash(study.resolved())}",
        *(f"input {path} sha256 {digest}" for path, digest in
          study.inputs.record(study.path.parent).items())]
    return drive, device_file.optimal_device(study, designed, tied, derived, drive,
                                             provenance)


def _optimum_extras(study, built: Optimization, solution: DesignSolution) -> dict:
    """Hover statement, and as the study asks: exact-kinematics check, sensitivities at
    the optimum, Pareto front (`optimum_analysis`). Keys starting with _ are not for the
    summary."""
    from flapopt.problems import optimum_analysis as analysis
    s, optimizer = study.settings, built.optimizer
    extras: dict = {"hover": analysis.hover_statement(optimizer, solution)}
    if s.check_exact_kinematics and s.kinematics != "exact":
        say("checking the optimum with the exact slider-rocker kinematics")
        extras["exact_kinematics"] = analysis.exact_kinematics_check(
            s, study.device, built.problem, solution)
    if s.sensitivities:
        extras["sensitivities"], extras["_sensitivity_table"] = \
            analysis.optimum_sensitivities(built.problem, study.device, solution)
    if s.pareto is not None:
        say(f"Pareto front: {s.pareto.points} points, mean input power down to "
            f"{s.pareto.lowest:g} x the optimum's")
        extras["pareto"] = analysis.pareto_front(optimizer, solution, s.pareto.points,
                                                 s.pareto.lowest, say)
    return extras


def _design_point(problem: DesignProblem, optimizer: DesignOptimizer, x: np.ndarray,
                  device: Device) -> dict:
    objective, lift, weight, power, *_ = (
        float(np.asarray(v).ravel()[0]) for v in problem.evaluate(
            x, problem.parameters(optimizer.p_base, optimizer.drive)))
    values = problem.values_of(x)
    return {"lift_to_weight": lift_to_weight(lift, weight), MEAN_LIFT: MICRONEWTON.shown(lift),
            "weight_uN": weight * 1e6, "mean_input_power_uW": power * 1e6,
            "objective": objective, "design": values,
            "design_display": {name: dict(zip(("value", "unit"), _display(device, name, v),
                                              strict=True)) for name, v in values.items()}}


def _mass_budget(model, p: np.ndarray) -> dict[str, float]:
    """The device's masses at a design [mg] (`mass.*` derived quantities: actuator,
    mechanism, wing, spar, payload, total)."""
    derived = np.asarray(model.derived_parameters(p)).ravel()
    return {name.removeprefix("mass."): float(value) * 1e6
            for name, value in zip(model.derived_names, derived, strict=True)
            if name.startswith("mass.")}


def _start_status(optimizer: DesignOptimizer, values: dict[str, float],
                  solution: DesignSolution | None) -> str:
    """IPOPT's status of a multi-start run, or why it never reached IPOPT: the model is not
    defined at the start design (`undefined_start: ...`, with the design-only constraints
    it violates, e.g. the assembly (4.1)), or no orbit converges there (`no_start_orbit`)."""
    if solution is not None:
        return solution.status
    undefined = optimizer.undefined_quantities(values)
    if not undefined:
        return "no_start_orbit"
    violated = optimizer.problem.design_violations(values, optimizer.p_base, optimizer.drive)
    return (f"undefined_start: {', '.join(undefined[:3])} not finite"
            + (f"; violates {', '.join(violated)}" if violated else ""))


def _design_rows(device: Device, variables: list[DesignVariable],
                 solution: DesignSolution) -> list[list]:
    """A row per designed parameter, tied ones (same values as their variable) included."""
    rows: list[list] = []
    for v in variables:
        converted = [_display(device, v.name, value) for value in
                     (v.lower, v.initial, solution.values[v.name], v.upper)]
        rows.extend([path, converted[0][1], *(c[0] for c in converted)] for path in v.paths)
    return rows


def _compare(window: FrequencyRange, optimizer: DesignOptimizer, initial_values: dict,
             solution: DesignSolution) -> dict[str, list[list[float]]]:
    """Mean lift against frequency of the initial and the optimal design."""
    curves = {}
    for name, values in (("initial", initial_values), ("optimal", solution.values)):
        p, drive = optimizer.parameters_of(values), optimizer.drive_of(values)
        grid = FrequencyGrid(window.start, window.stop, window.points)
        branch = sweep_drive(optimizer.solver, optimizer.bound_of(p), drive.dc, drive.ac, grid)
        curves[name] = [[o.drive.frequency, r["phi_pp_deg"], r[MEAN_LIFT]]
                        for o in branch.orbits if o.converged
                        for r in (_orbit_report(o),)]
    return curves


def _orbit_figure(study, initial: PeriodicOrbit, optimal: PeriodicOrbit):
    fig, axes = plots.figure(2, height=2.6, sharex=True)
    for label, orbit, style in (("initial", initial, "--"), ("optimal", optimal, "-")):
        header, rows = time_series(orbit.model, orbit_samples(orbit)[1], orbit.drive, orbit.p)
        column = dict(zip(header, rows.T, strict=True))
        tau = column["tau"]
        axes[0].plot(tau, column["phi_deg"], "tab:blue", ls=style, label=f"phi, {label} "
                     f"({orbit.drive.frequency:.1f} Hz)")
        axes[0].plot(tau, -column["psi_deg"], "tab:green", ls=style,
                     label=f"psi_d = -psi, {label}")
        axes[1].plot(tau, column["lift_uN"], "tab:red", ls=style, label=label)
    axes[0].set_ylabel("angle (deg)")
    axes[1].set_ylabel("lift (uN)")
    axes[1].set_xlabel("time / period")
    plots.finish(fig, f"{study.device.config.name}: orbit over one period, initial and "
                      "optimal design")
    return fig


def _comparison_figure(study, curves: dict, solution: DesignSolution):
    lines = {name: tuple(np.array(rows, dtype=float).T) for name, rows in curves.items()
             if rows}
    return plots.flap_and_lift(lines, f"{study.device.config.name}: lift against frequency,"
                               " initial and optimal design (dotted: optimum)",
                               solution.drive.frequency)


def _pareto_figure(study, front: list[dict]):
    fig, (ax,) = plots.figure(1, height=4.0)
    ok = [p for p in front if p["success"]]
    ax.plot([p["mean_input_power_uW"] for p in ok], [p["lift_to_weight"] for p in ok],
            "o-", label="optimum at each power bound")
    failed = [p for p in front if not p["success"]]
    if failed:
        ax.plot([p["max_mean_power_uW"] for p in failed], [p["lift_to_weight"]
                                                            for p in failed],
                "x", color="C3", label="not converged")
    ax.axhline(1.0, color="0.5", lw=0.8, ls="--", label="hover")
    ax.set_xlabel("mean input power [uW]")
    ax.set_ylabel("lift / weight")
    ax.set_title(f"{study.name}: lift-to-weight against input power")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _optima_figure(study, multistart: dict):
    """The distinct local optima of a multistart: objective, and how many starts reached
    each."""
    optima = multistart["local_optima"]
    fig, axes = plots.figure(1, height=2.8)
    positions = np.arange(len(optima))
    axes[0].bar(positions, [o["objective"] for o in optima], color="tab:blue")
    for x, o in zip(positions, optima, strict=True):
        axes[0].annotate(f"{o['count']} start{'s' if o['count'] > 1 else ''}",
                         (x, o["objective"]), ha="center", va="bottom", fontsize=8)
    axes[0].set_xticks(positions, [f"#{k + 1}" for k in positions])
    axes[0].set_ylabel(f"objective ({study.settings.objective})")
    axes[0].set_xlabel(f"local optimum ({multistart['succeeded']} of {multistart['starts']} "
                       f"starts succeeded, {multistart['sampling']})")
    plots.finish(fig, f"{study.device.config.name}: local optima of the multi-start")
    return fig


def _hover_line(hover: dict) -> str:
    if hover["reaches_hover"]:
        return (f"hover: reached with a margin of {100 * hover['margin']:.1f} % of the "
                f"weight; binding: {', '.join(hover['binding']) or 'none'}")
    text = f"hover: short by {-100 * hover['margin']:.1f} % of the weight"
    for r in hover.get("relaxations", []):
        text += f"; {r['constraint']} {r['first_order_relaxation']:+.3g} (first order)"
        if "resolved_lift_to_weight" in r:
            text += f" -> re-solved {r['resolved_lift_to_weight']:.3g}"
    return text


def headline(summary: dict) -> list[str]:
    design = ", ".join(f"{name} = {entry['value']:.4g} {entry['unit']}"
                       for name, entry in summary["design_display"].items())
    active = ", ".join(a["constraint"] for a in summary["active_constraints"]) or "none"
    return [
        f"optimum ({summary['solver_status']}, verified: {summary['verified']}): "
        f"lift/weight {summary['lift_to_weight']:.4g}, mean lift "
        f"{summary[MEAN_LIFT]:.4g} uN, weight {summary['weight_uN']:.4g} uN at "
        f"{summary['frequency_hz']:.2f} Hz",
        f"initial: lift/weight {summary['initial']['lift_to_weight']:.4g} (objective x"
        f"{summary['improvement_over_initial']:.2f}); hover "
        f"{'reached' if summary['reaches_hover'] else 'not reached'}",
        f"design: {design}",
        f"active constraints: {active}",
        *([_hover_line(summary["hover"])] if summary.get("hover") else []),
        *([f"exact kinematics: lift/weight {summary['exact_kinematics']['lift_to_weight']:.4g}"
           f" ({100 * summary['exact_kinematics']['relative_difference']:+.2f} % against the "
           "linearised transmission)"] if summary.get("exact_kinematics", {}).get(
               "converged") else []),
        *(["most sensitive parameters (elasticity of the optimum): " + ", ".join(
            f"{r['parameter']} {r['elasticity']:+.3g}"
            for r in summary["sensitivities"][:5] if r["elasticity"] is not None)]
          if summary.get("sensitivities") else []),
        *(["Pareto (lift/weight at mean input power): " + ", ".join(
            f"{p['lift_to_weight']:.3g} at {p['mean_input_power_uW']:.4g} uW"
            + ("" if p["success"] else " (not converged)") for p in summary["pareto"])]
          if summary.get("pareto") else []),
        *(robust.headline(summary["robust"]) if summary.get("robust") else []),
        *([f"multi-start ({summary['multistart']['sampling']}): "
           f"{summary['multistart']['succeeded']} of {summary['multistart']['starts']} "
           "starts succeeded; local optima (objective x starts): " + ", ".join(
               f"{o['objective']:.4g} x {o['count']}"
               for o in summary["multistart"]["local_optima"])]
          if summary.get("multistart") else []),
    ]

