"""Nonlinear periodic steady states against frequency by collocation and continuation
(Figs. 4.3.6-4.3.8): amplitudes, relative phase, lift, Floquet stability, folds."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from flapopt.problems.inner import ExecutorSetting
from flapopt.problems.settings import (
    DriveSetting,
    Frequency,
    FrequencyRange,
    ModelOptions,
    check_drives,
    check_model_options,
    refuse_old_transmission_key,
)
from pydantic import Field, ValidationInfo, field_validator, model_validator

from flapopt import plots, publish
from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.continuation import Branch, FrequencyGrid, frequency_branch
from flapopt.analysis.orbit_report import orbit_samples, report, time_series
from flapopt.analysis.periodic import (
    CLOSURE_TOLERANCE,
    Drive,
    PeriodicOrbit,
    PeriodicOrbitSolver,
)
from flapopt.analysis.simulation import IntegrationError, PeriodIntegrator
from flapopt.console import progress, say
from flapopt.device import Device
from flapopt.limits import LimitError, check_memory
from flapopt.models import BoundModel
from flapopt.models.common import Kinematics, air_model_record
from flapopt.outputs import MEAN_LIFT, MICRONEWTON, lift_to_weight
from flapopt.outputs import key as catalogue_key
from flapopt.results import Result
from flapopt.schema import ConfigError, FieldError, StrictModel


class MeshSettings(StrictModel):
    intervals: Annotated[int, Field(ge=1, le=2000)] = 40
    degree: Annotated[int, Field(ge=1, le=9)] = 4
    scheme: Literal["legendre", "radau"] = "legendre"

    def mesh(self) -> CollocationMesh:
        return CollocationMesh(self.intervals, self.degree, self.scheme)


def check_mesh(mesh: MeshSettings, coordinates: int, field: str) -> None:
    """Refuse a mesh whose collocation equations for a model of that many coordinates
    would not fit in the memory available (estimated before building them)."""
    try:
        check_memory(mesh.mesh().estimated_memory(coordinates), field)
    except LimitError as err:
        raise ConfigError(str(err)) from None


class Variant(StrictModel):
    """A what-if of the study's device: config values replaced by dotted path (with units,
    as in the device file; a value may be a whole mapping) and, optionally, another
    kinematics. The study sweeps it with the same drives and reports its lift
    peak next to the device's own."""

    description: str = ""
    device: dict[str, Any] = {}
    kinematics: Kinematics | None = None
    _renamed = model_validator(mode="before")(refuse_old_transmission_key)


#: headline numbers a study may compare with quoted values (`reference:`)
REFERENCE_KEYS = ("peak_mean_lift_uN", "peak_frequency_hz", "flap_resonance_hz",
                  "lift_to_weight")


class Settings(ModelOptions):
    """`continuation: arclength` follows folds (points are where the continuation
    stepped, at most one grid spacing apart in frequency, at most `max_points` orbits per
    drive: by default ORBITS_PER_GRID_POINT per grid point); `natural` solves exactly at
    the grid frequencies, each warm-started from the last converged point. Every orbit is
    re-integrated in time over one period (a single `frequency: 37 Hz` solves the one
    orbit of each drive there, from the linear steady state with a homotopy in the AC
    amplitude if needed, and traces it); one whose closure error (|z(T) - z(0)| over the
    largest swing of a scaled state) exceeds `closure_tolerance` is not converged. `variants`
    name what-ifs of the device (see `Variant`); `reference` gives quoted values of the
    headline numbers (e.g. from the dissertation), which the summary sets beside the
    model's."""

    drives: Annotated[list[DriveSetting], Field(min_length=1, max_length=100)]
    frequency: FrequencyRange | Frequency
    continuation: Literal["arclength", "natural"] = "arclength"
    max_points: Annotated[int, Field(ge=2, le=100_000)] | None = None
    mesh: MeshSettings = MeshSettings()
    floquet: Literal["collocation", "variational"] = "collocation"
    tolerance: Annotated[float, Field(gt=0, lt=1e-3)] = 1e-10
    closure_tolerance: Annotated[float, Field(gt=0, lt=1.0)] = CLOSURE_TOLERANCE
    trace_frequency: Frequency | None = None
    variants: dict[str, Variant] = {}
    executor: ExecutorSetting = ExecutorSetting()
    reference: dict[Literal[REFERENCE_KEYS], float] = {}  # type: ignore[valid-type]

    @field_validator("trace_frequency")
    @classmethod
    def _trace_in_range(cls, f: float | None, info: ValidationInfo) -> float | None:
        span = info.data.get("frequency")
        if f is not None and isinstance(span, float):
            raise ValueError("a trace is for a frequency range; a single frequency's orbit "
                             "is traced anyway")
        if f is not None and span is not None and not span.start <= f <= span.stop:
            raise ValueError("expected a frequency within frequency.start..frequency.stop")
        return f

    @model_validator(mode="after")
    def _continuation_options(self) -> Settings:
        """`continuation` and `max_points` are for a frequency range, `max_points` for
        arclength continuation (natural continuation solves at the grid frequencies)."""
        given = self.model_fields_set
        for name in ("continuation", "max_points"):
            if name in given and isinstance(self.frequency, float):
                raise FieldError(name, "for a frequency range; a single frequency's orbit "
                                 "is solved there")
        if "max_points" in given and self.continuation != "arclength":
            raise FieldError("max_points", "bounds arclength continuation; natural "
                             "continuation solves at the grid frequencies")
        return self


NEEDS_DEVICE = True


def check(study) -> None:
    source = str(study.path)
    check_drives(study.settings.drives, study.device, source)
    model = check_model_options(study.settings, study.device, source)
    check_mesh(study.settings.mesh, model.n, f"{source}: settings.mesh")
    for name, variant_device in variant_devices(study).items():
        check_drives(study.settings.drives, variant_device, f"{source}: settings.variants.{name}")


def variant_devices(study) -> dict[str, Device]:
    """The validated device of each variant; errors name the variant's field."""
    return {name: study.device_with(variant.device,
                                    f"{study.path}: settings.variants.{name}.device")
            for name, variant in study.settings.variants.items()}


class OrbitEvaluator:
    """Everything a sweep point reports, from an orbit: report, Floquet multipliers,
    closure error of the re-integrated orbit, solver status. A point is `verified` when
    its re-integration closes within `closure_tolerance`, and `converged` only if Newton
    converged and the point is verified."""

    def __init__(self, solver: PeriodicOrbitSolver, floquet: str,
                 closure_tolerance: float = CLOSURE_TOLERANCE):
        self.solver = solver
        self.integrator = PeriodIntegrator(solver.model)
        self.floquet = floquet
        self.closure_tolerance = closure_tolerance

    def multipliers(self, orbit: PeriodicOrbit) -> np.ndarray:
        if self.floquet == "variational":
            return np.linalg.eigvals(self.integrator.monodromy(
                orbit.z[: 2 * orbit.model.n], orbit.drive, orbit.p))
        return np.linalg.eigvals(self.solver.monodromy(orbit))

    def point(self, orbit: PeriodicOrbit) -> dict:
        d = orbit.drive
        base = {"voltage_dc_V": d.dc, "voltage_ac_V": d.ac, "frequency_hz": d.frequency}
        status = {"solver_status": orbit.status, "converged": orbit.converged,
                  "verified": False, "iterations": orbit.iterations,
                  "residual": orbit.residual_norm}
        failed = {**base, "phi_pp_deg": None, "psi_pp_deg": None, "phase_deg": None,
                  MEAN_LIFT: None, catalogue_key("peak_lift"): None, "floquet_max_abs": None,
                  "stable": None, "closure_error": None}
        if not orbit.converged:
            return {**failed, **status}
        try:
            closure = self.integrator.closure_error(orbit)
        except IntegrationError as err:
            status.update(converged=False, solver_status=f"{orbit.status}, but {err}")
            return {**failed, **status}
        if not closure <= self.closure_tolerance:   # NaN too
            status.update(converged=False, solver_status=(
                f"{orbit.status}, but closure error {closure:.3g} exceeds "
                f"{self.closure_tolerance:g}"))
            return {**failed, **status, "closure_error": closure}
        status["verified"] = True
        multipliers = self.multipliers(orbit)
        largest = float(np.max(np.abs(multipliers)))
        return {**report(orbit.model, d, orbit.p, *orbit_samples(orbit)),
                "floquet_max_abs": largest, "stable": largest < 1.0,
                "floquet_multipliers": [[float(m.real), float(m.imag)] for m in multipliers],
                "closure_error": closure, **status}


def sweep_drive(solver: PeriodicOrbitSolver, bound: BoundModel, dc: float, ac: float,
                grid: FrequencyGrid) -> Branch:
    """One drive's branch of orbits over a frequency grid, with a progress bar."""
    fr = grid
    label = f"{dc:g} VDC / {ac:g} VAC"
    with progress(round(fr.stop - fr.start, 6), label, "Hz",
                  bar_format="{desc}: {bar} {n:.1f}/{total:.1f} Hz [{elapsed}]") as bar:
        reached = [fr.start]

        def advance(orbit: PeriodicOrbit) -> None:
            reached.append(min(max(reached[-1], orbit.drive.frequency), fr.stop))
            bar.update(reached[-1] - reached[-2])

        return frequency_branch(solver, bound, dc, ac, grid, advance)


def orbit_at(solver: PeriodicOrbitSolver, branch: Branch, frequency: float) -> PeriodicOrbit:
    """The orbit at a frequency, warm-started from the nearest converged branch point
    (on a folded branch, the first in continuation order)."""
    converged = [o for o in branch.orbits if o.converged]
    nearest = min(converged, key=lambda o: abs(o.drive.frequency - frequency))
    drive = Drive(frequency, nearest.drive.dc, nearest.drive.ac)
    guess = nearest.z + solver.drive_tangent(nearest) * (frequency - nearest.drive.frequency)
    return solver.solve(drive, nearest.p, guess)


@dataclass
class Trace:
    """One period of an orbit at the trace frequency: its report and its time series."""

    point: dict
    header: list[str]
    rows: list[list[float]]


def trace_of(orbit: PeriodicOrbit, evaluator: OrbitEvaluator) -> Trace:
    _, dense = orbit_samples(orbit, dense_per_interval=8)
    header, rows = time_series(orbit.model, dense, orbit.drive, orbit.p)
    return Trace(evaluator.point(orbit), header, rows.tolist())


@dataclass
class BranchResult:
    """What one drive's branch leaves (plain data: it may come from a worker)."""

    points: list[dict]
    folds: list[dict]
    record: dict
    trace: Trace | None


@dataclass
class Sweep:
    """The orbits of every drive of a study over its frequency range, for one device."""

    model_name: str
    points: list[dict]
    folds: list[dict]
    traces: dict[tuple[float, float], Trace]
    branches: list[dict]

    @property
    def complete(self) -> bool:
        return all(b["complete"] for b in self.branches)


@dataclass
class BranchTools:
    """A device's model, orbit solver and evaluator under the settings (built once per
    process for every branch of that device)."""

    bound: BoundModel
    solver: PeriodicOrbitSolver
    evaluator: OrbitEvaluator
    grid: FrequencyGrid


def branch_tools(spec: tuple) -> BranchTools:
    """(study, variant name or None, kinematics) -> the tools of that device."""
    study, variant, kinematics = spec
    s = study.settings
    device = study.device if variant is None else variant_devices(study)[variant]
    bound = s.bound(device, kinematics)
    solver = PeriodicOrbitSolver(bound.model, s.mesh.mesh(), tolerance=s.tolerance)
    grid = FrequencyGrid(s.frequency.start, s.frequency.stop, s.frequency.points,
                         s.continuation, s.max_points)
    return BranchTools(bound, solver, OrbitEvaluator(solver, s.floquet, s.closure_tolerance),
                       grid)


def drive_branch(context, drive: tuple[float, float]) -> BranchResult:
    """One drive's branch over the frequency range, in any process."""
    tools = context.build()
    dc, ac = drive
    branch = sweep_drive(tools.solver, tools.bound, dc, ac, tools.grid)
    points = [tools.evaluator.point(o) for o in branch.orbits]
    folds = [{"voltage_dc_V": dc, "voltage_ac_V": ac, "frequency_hz": f}
             for f in branch.folds_hz]
    record = {"voltage_dc_V": dc, "voltage_ac_V": ac, "complete": branch.complete,
              "reached_hz": branch.reached_hz, "stop_reason": branch.stop_reason,
              "orbits": len(points), "failed": sum(not pt["converged"] for pt in points)}
    trace = None
    frequency = context.study[0].settings.trace_frequency
    if frequency is not None and any(o.converged for o in branch.orbits):
        trace = trace_of(orbit_at(tools.solver, branch, frequency), tools.evaluator)
    return BranchResult(points, folds, record, trace)


def sweep_device(study, variant: str | None, kinematics: str, executor=None) -> Sweep:
    """Sweep every drive of the settings over frequency for the study's device (or one of
    its variants), a branch per drive on the executor (serial by default), printing a
    line per drive; the orbits at the trace frequency are traced."""
    from flapopt.optimize.executors import PointContext, SerialExecutor
    from flapopt.results import config_hash

    s = study.settings
    spec = (study, variant, kinematics)
    context = PointContext("flapopt.problems.periodic", "branch_tools", spec,
                           config_hash({**study.resolved(), "variant": variant,
                                        "kinematics": kinematics}))
    executor = executor or SerialExecutor()
    if executor.kind == "serial":
        tools = context.build()
        mesh = tools.solver.mesh
        say(f"building collocation equations ({mesh.intervals} x degree {mesh.degree} "
            f"{mesh.scheme}, {tools.solver.size} unknowns)")
    drives = [(d.dc, d.ac) for d in s.drives]
    results = executor.map(drive_branch, context, drives)
    points, folds, traces, branches = [], [], {}, []
    for (dc, ac), result in zip(drives, results, strict=True):
        points += result.points
        folds += result.folds
        branches.append(result.record)
        if not result.record["complete"]:
            publish.note(f"{dc:g} VDC / {ac:g} VAC: the sweep stopped before "
                         f"{s.frequency.stop:g} Hz: {result.record['stop_reason']}")
        fold_list = ", ".join(f"{f['frequency_hz']:.2f}" for f in result.folds)
        failed = result.record["failed"]
        say(f"{dc:g} VDC / {ac:g} VAC: {len(result.points)} orbits"
            f"{f', {failed} failed' if failed else ''}"
            f"{f', folds at {fold_list} Hz' if fold_list else ''}")
        if result.trace is not None:
            traces[(dc, ac)] = result.trace
    model_name = s.bound(study.device if variant is None else variant_devices(study)[variant],
                         kinematics).model.name
    return Sweep(model_name, points, folds, traces, branches)


def lift_peak(points: list[dict], weight: float) -> dict:
    """Headline numbers of a sweep with lift: the highest mean lift over all drives, its
    frequency and drive, the flap resonance of that drive (frequency of its largest flap
    peak-to-peak) and the lift-to-weight ratio there. Empty without lift."""
    good = [pt for pt in points if pt["converged"] and pt.get(MEAN_LIFT) is not None]
    if not good:
        return {}
    best = max(good, key=lambda pt: pt[MEAN_LIFT])
    same_drive = [pt for pt in good if (pt["voltage_dc_V"], pt["voltage_ac_V"])
                  == (best["voltage_dc_V"], best["voltage_ac_V"])]
    resonance = max(same_drive, key=lambda pt: pt["phi_pp_deg"])
    return {"peak_mean_lift_uN": best[MEAN_LIFT],
            "peak_frequency_hz": best["frequency_hz"],
            "flap_resonance_hz": resonance["frequency_hz"],
            "flap_pp_at_resonance_deg": resonance["phi_pp_deg"],
            "weight_uN": weight * 1e6,
            "lift_to_weight": lift_to_weight(MICRONEWTON.si_of(best[MEAN_LIFT]), weight),
            "peak_drive": {"voltage_dc_V": best["voltage_dc_V"],
                           "voltage_ac_V": best["voltage_ac_V"]},
            "at_peak": {k: best[k] for k in ("phi_pp_deg", "psi_pp_deg", "phase_deg",
                                            "peak_lift_uN", "mean_input_power_uW")}}


def _peak_line(label: str, peak: dict) -> str:
    drive = peak["peak_drive"]
    return (f"{label}: peak mean lift {peak['peak_mean_lift_uN']:.4g} uN at "
            f"{peak['peak_frequency_hz']:.2f} Hz ({drive['voltage_dc_V']:g} VDC / "
            f"{drive['voltage_ac_V']:g} VAC), flap resonance {peak['flap_resonance_hz']:.2f} Hz,"
            f" lift/weight {peak['lift_to_weight']:.3f}")


def single_frequency(study) -> Result:
    """The orbit of every drive at the study's one frequency, with its trace."""
    s, device = study.settings, study.device
    bound = s.bound(device)
    model = bound.model
    solver = PeriodicOrbitSolver(model, s.mesh.mesh(), tolerance=s.tolerance)
    evaluator = OrbitEvaluator(solver, s.floquet, s.closure_tolerance)
    weight = device.derived().get("weight")
    points, traces = [], {}
    for drive in s.drives:
        orbit = solver.solve_from_rest(Drive(s.frequency, drive.dc, drive.ac), bound.p,
                                       bound.reference)
        point = evaluator.point(orbit)
        if point["converged"] and weight and point.get(MEAN_LIFT) is not None:
            point["lift_to_weight"] = lift_to_weight(MICRONEWTON.si_of(point[MEAN_LIFT]), weight)
        points.append(point)
        say(f"{drive.dc:g} VDC / {drive.ac:g} VAC at {s.frequency:g} Hz: "
            + (f"flap {point['phi_pp_deg']:.2f} deg p-p" if point["converged"]
               else f"no orbit ({point['solver_status']})"))
        if point["converged"]:
            traces[(drive.dc, drive.ac)] = trace_of(orbit, evaluator)
    summary = {
        **_summary_head(study, model.name), "frequency_hz": s.frequency, "complete": True,
        "converged_points": sum(pt["converged"] for pt in points),
        "failed_points": sum(not pt["converged"] for pt in points),
        "phase_convention": PHASE_CONVENTION, "points": points}
    result = Result(summary)
    columns = list(dict.fromkeys(k for pt in points for k, v in pt.items()
                                 if not isinstance(v, dict | list)))
    result.table("points.csv", columns, [[pt.get(k) for k in columns] for pt in points])
    if not traces:
        return result.failed(f"no periodic orbit converged at {s.frequency:g} Hz (see "
                             "summary.json for each drive's status)")
    _add_traces(result, study, traces)
    return result


def _summary_head(study, model_name: str) -> dict:
    """What every periodic summary starts with: the study, the model, the mesh."""
    s = study.settings
    return {"study": study.name, "device": study.device.config.name, "problem": "periodic",
            "model": model_name, **air_model_record(s.environment, s.air_model),
            "mesh": {"intervals": s.mesh.intervals, "degree": s.mesh.degree,
                     "scheme": s.mesh.scheme},
            "closure_tolerance": s.closure_tolerance}


PHASE_CONVENTION = ("angle(phi) - angle(psi_d), psi_d = -psi (dissertation sign); "
                    "positive when pitch lags flap")


def _add_traces(result: Result, study, traces: dict[tuple[float, float], Trace]) -> None:
    for (dc, ac), trace in traces.items():
        result.table(f"trace_{dc:g}VDC_{ac:g}VAC.csv", trace.header, trace.rows)
    result.figure("trace.png", _trace_figure(study, traces))


def run(study) -> Result:
    s = study.settings
    if isinstance(s.frequency, float):
        return single_frequency(study)
    from flapopt.problems.inner import executor_of

    device = study.device
    executor = executor_of(s.executor, study.execution)
    if executor.kind == "dask" and len(s.drives) + len(s.variants) > 1:
        say(f"branches on {executor.workers} Dask workers, one per drive")
    base = sweep_device(study, None, s.kinematics, executor)
    points, folds, traces = base.points, base.folds, base.traces
    variants = {}
    for name, device_variant in variant_devices(study).items():
        variant = s.variants[name]
        kinematics = variant.kinematics or s.kinematics
        say(f"variant {name}: {variant.description}")
        swept = sweep_device(study, name, kinematics, executor)
        variants[name] = {"description": variant.description, "device": variant.device,
                          "kinematics": kinematics, "points": swept.points,
                          "complete": swept.complete, "branches": swept.branches,
                          **lift_peak(swept.points, device_variant.derived()["weight"])}

    summary = {
        **_summary_head(study, base.model_name), "continuation": s.continuation,
        "executor": {"kind": executor.kind, "workers": executor.workers,
                     "units": "one branch per drive and variant"},
        "complete": base.complete and all(v["complete"] for v in variants.values()),
        "branches": base.branches,
        "converged_points": sum(pt["converged"] for pt in points),
        "failed_points": sum(not pt["converged"] for pt in points),
        "phase_convention": PHASE_CONVENTION,
        **lift_peak(points, device.derived()["weight"]),
        "points": points, "folds": folds,
        "traces": [trace.point for trace in traces.values()],
    }
    if s.reference:
        summary["reference_comparison"] = {
            key: {"model": summary.get(key), "reference": value,
                  "model_over_reference": None if summary.get(key) is None
                  else summary[key] / value}
            for key, value in s.reference.items()}
    if variants:
        summary["variants"] = {name: {k: v for k, v in entry.items() if k != "points"}
                               for name, entry in variants.items()}
    result = Result(summary)
    columns = list(dict.fromkeys(k for pt in points for k, v in pt.items()
                                 if not isinstance(v, dict | list)))
    result.table("points.csv", columns, [[pt.get(k) for k in columns] for pt in points])
    if not summary["converged_points"]:
        return result.failed(f"no periodic orbit converged ({len(points)} tried; see "
                             "summary.json for each point's status)")
    result.figure("sweep.png", sweep_figure(study, points, folds))
    if traces:
        _add_traces(result, study, traces)
    if variants:
        rows = [[name, pt["voltage_dc_V"], pt["voltage_ac_V"], pt["frequency_hz"],
                 pt.get("phi_pp_deg"), pt.get("psi_pp_deg"), pt.get(MEAN_LIFT)]
                for name, entry in (("device", {"points": points}), *variants.items())
                for pt in entry["points"]]
        result.table("variants.csv", ["variant", "voltage_dc_V", "voltage_ac_V",
                                       "frequency_hz", "phi_pp_deg", "psi_pp_deg",
                                       MEAN_LIFT], rows)
        result.figure("variants.png", _variants_figure(study, summary, points, variants))
    return result


def headline(summary: dict) -> list[str]:
    """Lines for the terminal: the peak mean lift of each drive, and of each variant."""
    lines = [] if summary.get("complete", True) else [
        "INCOMPLETE: a sweep stopped before the end of its range (" + "; ".join(
            f"{b['voltage_dc_V']:g} VDC / {b['voltage_ac_V']:g} VAC reached "
            f"{b['reached_hz'] or float('nan'):.4g} Hz" for b in summary.get("branches", [])
            if not b["complete"]) + "); peaks and resonances are over what was reached"]
    if summary.get("failed_points"):
        lines.append(f"{summary['failed_points']} of {len(summary['points'])} points failed "
                     "(see their solver_status)")
    by_drive: dict[tuple, list[dict]] = {}
    for pt in summary["points"]:
        by_drive.setdefault((pt["voltage_dc_V"], pt["voltage_ac_V"]), []).append(pt)
    for (dc, ac), pts in by_drive.items():
        good = [pt for pt in pts if pt["converged"]]
        if not good:
            lines.append(f"{dc:g} VDC / {ac:g} VAC: no converged orbit")
            continue
        best = max(good, key=lambda pt: pt.get(MEAN_LIFT) or -math.inf)
        widest = max(good, key=lambda pt: pt["phi_pp_deg"])
        lift = best.get(MEAN_LIFT)
        lift_text = f", peak mean lift {lift:.3g} uN at {best['frequency_hz']:.2f} Hz" \
            if lift is not None else ""
        lines.append(f"{dc:g} VDC / {ac:g} VAC: largest flap {widest['phi_pp_deg']:.1f} deg "
                     f"p-p at {widest['frequency_hz']:.2f} Hz{lift_text}")
    if "peak_mean_lift_uN" in summary:
        lines.append(_peak_line("device", summary))
    for name, variant in summary.get("variants", {}).items():
        lines.append(_peak_line(f"variant {name}", variant) if "peak_mean_lift_uN" in variant
                     else f"variant {name}: no converged orbit with lift")
    for key, entry in summary.get("reference_comparison", {}).items():
        model = "n/a" if entry["model"] is None else f"{entry['model']:.4g}"
        ratio = "" if entry["model"] is None else f" (x{entry['model_over_reference']:.3f})"
        lines.append(f"{key}: model {model}, reference {entry['reference']:g}{ratio}")
    return lines


def drive_groups(points: list[dict]) -> dict[tuple, list[dict]]:
    """Converged points by drive (V_DC, V_AC)."""
    groups: dict[tuple, list[dict]] = {}
    for pt in points:
        if pt["converged"]:
            groups.setdefault((pt["voltage_dc_V"], pt["voltage_ac_V"]), []).append(pt)
    return groups


def sweep_figure(study, points: list[dict], folds: list[dict],
                 title: str = "nonlinear steady state by collocation"):
    """Amplitudes (half peak-to-peak), relative phase and mean lift against frequency."""
    has_lift = any(pt.get(MEAN_LIFT) is not None for pt in points)
    fig, axes = plots.figure(3 if has_lift else 2, height=2.4)
    colors = plots.cycle()
    for (dc, ac), pts in drive_groups(points).items():
        color = next(colors)
        f = np.array([pt["frequency_hz"] for pt in pts])
        label = f"{dc:g} VDC/{ac:g} VAC"
        axes[0].plot(f, [pt["phi_pp_deg"] / 2 for pt in pts], color=color, ls="-",
                     label=f"phi, {label}")
        if pts[0].get("psi_pp_deg") is not None:
            axes[0].plot(f, [pt["psi_pp_deg"] / 2 for pt in pts], color=color, ls="--",
                         label=f"psi, {label}")
            axes[1].plot(f, [pt["phase_deg"] for pt in pts], color=color, label=label)
        unstable = [pt for pt in pts if not pt["stable"]]
        if unstable:
            axes[0].plot([pt["frequency_hz"] for pt in unstable],
                         [pt["phi_pp_deg"] / 2 for pt in unstable], "x", color=color,
                         label=f"unstable, {label}")
        if has_lift:
            axes[2].plot(f, [pt[MEAN_LIFT] for pt in pts], color=color, label=label)
    for fold in folds:
        for ax in axes:
            ax.axvline(fold["frequency_hz"], color="0.6", lw=0.8, ls=":")
    axes[0].set_ylabel("amplitude, p-p/2 (deg)")
    axes[1].set_ylabel("phase phi - psi_d (deg)")
    if has_lift:
        axes[2].set_ylabel("mean lift (uN)")
    axes[-1].set_xlabel("frequency (Hz)")
    kinematics = study.settings.kinematics
    plots.finish(fig, f"{study.device.config.name}: {title}, {kinematics} kinematics"
                      f"{' (dotted: folds)' if folds else ''}")
    return fig


def _trace_figure(study, traces: dict[tuple[float, float], Trace]):
    fig, axes = plots.figure(2, height=2.6)
    colors = plots.cycle()
    for (dc, ac), trace in traces.items():
        color = next(colors)
        column = dict(zip(trace.header, np.array(trace.rows).T, strict=True))
        t = column["time_ms"]
        label = f"{dc:g} VDC/{ac:g} VAC"
        axes[0].plot(t, column["phi_deg"], color=color, label=f"phi, {label}")
        if "psi_deg" in column:
            axes[0].plot(t, -column["psi_deg"], color=color, ls="--",
                         label=f"psi_d = -psi, {label}")
        if "lift_uN" in column:
            axes[1].plot(t, column["lift_uN"], color=color, label=label)
    axes[0].set_ylabel("angle (deg)")
    axes[1].set_ylabel("lift (uN)")
    axes[1].set_xlabel("time (ms)")
    frequency = next(iter(traces.values())).point["frequency_hz"]
    plots.finish(fig, f"{study.device.config.name}: one period at {frequency:g} Hz")
    return fig


def _variants_figure(study, summary: dict, points: list[dict], variants: dict):
    """Flap amplitude and mean lift against frequency at the device's peak drive, for the
    device and each variant."""
    drive = summary.get("peak_drive") or {"voltage_dc_V": points[0]["voltage_dc_V"],
                                          "voltage_ac_V": points[0]["voltage_ac_V"]}
    key = (drive["voltage_dc_V"], drive["voltage_ac_V"])
    curves = {}
    for name, pts in (("device", points), *((n, v["points"]) for n, v in variants.items())):
        group = drive_groups(pts).get(key, [])
        if group:
            curves[name] = tuple([pt[k] for pt in group]
                                 for k in ("frequency_hz", "phi_pp_deg", MEAN_LIFT))
    return plots.flap_and_lift(curves, f"{study.device.config.name}: variants at "
                                       f"{key[0]:g} VDC / {key[1]:g} VAC")
