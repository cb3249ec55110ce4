"""A device's periodic orbits over a frequency range (the periodic kind's sweep, and the
`periodic:` block of a freqresp study): one branch per drive on an executor, each orbit
evaluated, the orbits at the trace frequency traced; the variants' devices, the figure
of a sweep and the lines of its summary."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from flapopt.problems.orbit_evaluation import OrbitEvaluator, orbit_at, sweep_drive

from flapopt import plots, publish
from flapopt.analysis.continuation import FrequencyGrid
from flapopt.analysis.orbit_report import orbit_samples, time_series
from flapopt.analysis.periodic import PeriodicOrbit, PeriodicOrbitSolver
from flapopt.console import say
from flapopt.device import Device
from flapopt.models import BoundModel
from flapopt.outputs import MEAN_LIFT


def variant_devices(study) -> dict[str, Device]:
    """The validated device of each variant; errors name the variant's field."""
    return {name: study.device_with(variant.device,
                                    f"{study.path}: settings.variants.{name}.device")
            for name, variant in study.settings.variants.items()}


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
    context = PointContext("flapopt.problems.orbit_sweeps", "branch_tools", spec,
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


def _peak_line(label: str, peak: dict) -> str:
    drive = peak["peak_drive"]
    return (f"{label}: peak mean lift {peak['peak_mean_lift_uN']:.4g} uN at "
            f"{peak['peak_frequency_hz']:.2f} Hz ({drive['voltage_dc_V']:g} VDC / "
            f"{drive['voltage_ac_V']:g} VAC), flap resonance {peak['flap_resonance_hz']:.2f} Hz,"
            f" lift/weight {peak['lift_to_weight']:.3f}")


def sweep_headline(summary: dict) -> list[str]:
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
