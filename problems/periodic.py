"""Nonlinear periodic steady states against frequency by collocation and continuation
(Figs. 4.3.6-4.3.8): amplitudes, relative phase, lift, Floquet stability, folds."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from flapopt.problems.execution import executor_of
from flapopt.problems.mesh_settings import check_mesh
from flapopt.problems.orbit_evaluation import OrbitEvaluator
from flapopt.problems.orbit_sweeps import (
    Sweep,
    Trace,
    drive_groups,
    sweep_device,
    sweep_figure,
    sweep_headline,
    trace_of,
    variant_devices,
)
from flapopt.problems.periodic_settings import Settings as Settings
from flapopt.problems.settings import (
    check_drives,
    check_model_options,
)

from flapopt import plots
from flapopt.analysis.periodic import (
    Drive,
    PeriodicOrbitSolver,
)
from flapopt.console import say
from flapopt.models.common import air_model_record
from flapopt.outputs import MEAN_LIFT, MICRONEWTON, lift_to_weight
from flapopt.results import Result

if TYPE_CHECKING:
    from flapopt.optimize.executors import DaskExecutor, SerialExecutor

NEEDS_DEVICE = True

#: the lines of a sweep's summary (a simulate study's too)
headline = sweep_headline


def check(study) -> None:
    source = str(study.path)
    check_drives(study.settings.drives, study.device, source)
    model = check_model_options(study.settings, study.device, source)
    check_mesh(study.settings.mesh, model.n, f"{source}: settings.mesh")
    for name, variant_device in variant_devices(study).items():
        check_drives(study.settings.drives, variant_device, f"{source}: settings.variants.{name}")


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


def _solve_single_frequency(study) -> Sweep:
    """The orbit of every drive at the study's one frequency, with its trace: a sweep of
    one frequency, without folds or branches."""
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
    return Sweep(model.name, points, [], traces, [])


def _report_single_frequency(study, orbits: Sweep) -> Result:
    """The summary, points.csv and the traces of the orbits at one frequency."""
    s = study.settings
    points, traces = orbits.points, orbits.traces
    summary = {
        **_summary_head(study, orbits.model_name), "frequency_hz": s.frequency,
        "complete": True,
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


@dataclass(frozen=True)
class PeriodicSolution:
    """What a periodic study computed: the orbits of the device (a sweep over frequency,
    or every drive at the one frequency) and of each variant."""

    device: Sweep
    """The device's orbits: points, folds, traces (at the trace frequency) and branch
    records (none at a single frequency)."""
    variants: dict[str, tuple[str, Sweep]]
    """Each variant's kinematics and orbits, by name (none at a single frequency)."""
    executor: SerialExecutor | DaskExecutor | None
    """What ran the branches (None at a single frequency)."""


def solve(study) -> PeriodicSolution:
    """The orbits of every drive: at the one frequency, or each drive's branch over the
    frequency range for the device and each variant."""
    s = study.settings
    if isinstance(s.frequency, float):
        return PeriodicSolution(_solve_single_frequency(study), {}, None)
    executor = executor_of(s.executor, study.execution)
    if executor.kind == "dask" and len(s.drives) + len(s.variants) > 1:
        say(f"branches on {executor.workers} Dask workers, one per drive")
    base = sweep_device(study, None, s.kinematics, executor)
    variants = {}
    for name in variant_devices(study):
        variant = s.variants[name]
        kinematics = variant.kinematics or s.kinematics
        say(f"variant {name}: {variant.description}")
        variants[name] = (kinematics, sweep_device(study, name, kinematics, executor))
    return PeriodicSolution(base, variants, executor)


def report(study, solution: PeriodicSolution) -> Result:
    """The summary, points.csv, sweep.png, the traces and the variants' table and figure
    (a single frequency: the summary, points.csv and the traces)."""
    s = study.settings
    if solution.executor is None:
        return _report_single_frequency(study, solution.device)
    device, executor, base = study.device, solution.executor, solution.device
    points, folds, traces = base.points, base.folds, base.traces
    variants = {}
    for name, device_variant in variant_devices(study).items():
        variant = s.variants[name]
        kinematics, swept = solution.variants[name]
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
