"""Sweeps: any inner analysis that evaluates one design point (periodic at one frequency,
static, freqresp, optimize) over a full grid of config paths and drive settings, each
point warm-started from its grid neighbour, with the exact sensitivities of the outputs
to the parameters named at every point (`flapopt.optimize.sweep`).

Writes summary.json (`points`: coords in SI, outputs, sensitivities in the output's unit
per SI unit of the parameter, status), sweep.csv (tidy, one row per point), sweep.nc (an
xarray Dataset with one dimension per axis, units as attributes) and sweep.png (lines
over one axis; filled contours over two, failed points hatched, the best point marked)."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Annotated, Literal

import numpy as np
from flapopt.problems.design_settings import design_variables, limits_of
from flapopt.problems.execution import ExecutorSetting, executor_of, run_plan
from flapopt.problems.inner import Analyses, analysis_of
from flapopt.problems.point_coordinates import Value, device_point, point_path_unit, si_value
from flapopt.problems.tuned_point import TuneSetting
from pydantic import Field, model_validator

from flapopt import publish, sweep_figures
from flapopt.console import say
from flapopt.optimize.executors import DaskExecutor, SerialExecutor
from flapopt.optimize.sweep import MAX_POINTS, Axis, Plan, PointRecord, grid_plan, spaced
from flapopt.optimize.sweep_output import grid_dataset, point_entry, tidy_table
from flapopt.parameters import DRIVE_UNITS
from flapopt.results import Result
from flapopt.schema import ConfigError, FieldError, Names, StrictModel
from flapopt.units import excerpt

NEEDS_DEVICE = True
CHECKPOINTS = True     # every finished point is kept; --resume continues


class AxisSetting(StrictModel):
    """One axis: a path and either its `values` (with units) or `start`, `stop`, `num`
    and `spacing` (linear or log)."""

    path: str
    """What the axis varies: a device path (e.g. `flexures.A.width`) or a drive setting the inner
    analysis takes (`drive.frequency`, `drive.dc`, `drive.ac`); not one the inner analysis chooses
    itself."""
    values: Annotated[list[Value], Field(min_length=1, max_length=MAX_POINTS)] | None = None
    """The axis's values, with the path's unit (or any values the device file takes, for a path that
    is not a number), each once."""
    start: Value | None = None
    """First value of a ranged axis, with the path's unit."""
    stop: Value | None = None
    """Last value of a ranged axis, with the path's unit (equal to `start` only for `num: 1`)."""
    num: Annotated[int, Field(ge=1, le=MAX_POINTS)] | None = None
    """Values of a ranged axis, from `start` to `stop` inclusive."""
    spacing: Literal["linear", "log"] = "linear"
    """The spacing of a ranged axis: `linear`, or `log` (geometric; needs positive `start` and
    `stop`)."""

    @model_validator(mode="after")
    def _one_form(self) -> AxisSetting:
        ranged = (self.start, self.stop, self.num)
        if self.values is None and None in ranged:
            raise ValueError("expected `values`, or `start`, `stop` and `num`")
        if self.values is not None and any(v is not None for v in ranged):
            raise ValueError("expected either `values` or `start`/`stop`/`num`, not both")
        return self


class BestSetting(StrictModel):
    """Which output ranks the points (default: the first output), and in which sense."""

    output: str | None = None
    """The output that ranks the points, one of the sweep's outputs."""
    sense: Literal["max", "min"] = "max"
    """`max`: the best point has the largest value of the output; `min`: the smallest."""


class TargetSetting(StrictModel):
    """An output value to locate along a one-axis sweep (e.g. the hinge width that gives
    40 deg of pitch): where the output crosses it between converged neighbours."""

    output: str
    """The output located, one of the sweep's outputs."""
    value: float
    """The output's value to locate, in the unit its name carries; every crossing between converged
    neighbours is reported, by linear interpolation."""


class Settings(StrictModel):
    over: Annotated[list[AxisSetting], Field(min_length=1, max_length=6)]
    """The axes of the grid, each path once; every combination of their values is a point."""
    analysis: Analyses
    """The inner analysis evaluated at every point, or a list of them evaluated side by side."""
    tune: TuneSetting | None = None
    """Each device's drive tuned by its own drive NLP (`tuned_point`)."""
    outputs: Names | None = None
    """The outputs of the inner analysis reported; none for all of them."""
    sensitivities: Names | Literal["all"] = []
    """The parameters the outputs are differentiated by at every point (numeric device parameters or
    drive settings); `all`: every one the inner analysis can."""
    executor: ExecutorSetting = ExecutorSetting()
    """Where the points run."""
    best: BestSetting = BestSetting()
    """The point marked best, by one output."""
    targets: list[TargetSetting] = []
    """Output values located along a sweep of one axis."""

    @model_validator(mode="after")
    def _distinct_axes(self) -> Settings:
        paths = [axis.path for axis in self.over]
        repeated = sorted({p for p in paths if paths.count(p) > 1})
        if repeated:
            raise FieldError("over", f"{repeated[0]!r} appears twice")
        return self


def axes_of(study, analysis) -> list[Axis]:
    """The axes with their values in SI, each a path the inner analysis takes from a
    point (`point_path_unit`) with distinct values; errors name the axis."""
    axes, total = [], 1
    for i, setting in enumerate(study.settings.over):
        field = f"{study.path}: settings.over.{i}"
        unit = point_path_unit(study, analysis, setting.path, f"{field}.path")
        if unit is None:
            if setting.values is None:
                raise ConfigError(f"{field}: {setting.path!r} is not a numeric parameter of "
                                  "the device; give its `values`")
            values = tuple(setting.values)
            for k, value in enumerate(values):   # a name the schema refuses is a typo
                study.device_with({setting.path: value}, f"{field}.values.{k}")
        elif setting.values is not None:
            values = tuple(si_value(v, unit, f"{field}.values.{k}")
                           for k, v in enumerate(setting.values))
        else:
            values = _range(setting, unit, field)
        _distinct(values, setting.values is not None, field)
        if setting.path == "drive.frequency" and not min(values) > 0:
            k = values.index(min(values))
            which = f"values.{k}" if setting.values else "start" if k == 0 else "stop"
            raise ConfigError(f"{field}.{which}: expected a positive frequency")
        total *= len(values)
        axes.append(Axis(setting.path, values, unit or ""))
    if total > MAX_POINTS:
        raise ConfigError(f"{study.path}: settings.over: {total} points; at most {MAX_POINTS}")
    return axes


def _range(setting: AxisSetting, unit: str, field: str) -> tuple[float, ...]:
    """The values of `start`, `stop`, `num`: one point only when start equals stop, more
    only when they differ (else every point is the same design)."""
    # the schema's _one_form: no values, so start, stop and num are given
    assert setting.start is not None and setting.stop is not None and setting.num is not None
    start = si_value(setting.start, unit, f"{field}.start")
    stop = si_value(setting.stop, unit, f"{field}.stop")
    same = math.isclose(start, stop, rel_tol=1e-12, abs_tol=0.0)   # in SI, as values are
    if setting.num == 1 and not same:
        raise ConfigError(f"{field}.num: 1 point cannot span start to stop; expected num "
                          ">= 2, or stop equal to start")
    if setting.num > 1 and same:
        raise ConfigError(f"{field}.stop: equals start, so all {setting.num} points would "
                          "be the same design; expected stop != start, or num: 1")
    if setting.spacing == "log" and not (start > 0 and stop > 0):
        raise ConfigError(f"{field}: log spacing needs positive start and stop")
    return spaced(start, stop, setting.num, setting.spacing)


def _distinct(values: tuple, listed: bool, field: str) -> None:
    """Refuse an axis with a value twice (in SI, to 1e-12 relative: '25 um' and
    '0.025 mm' are one value), which would repeat a point and its grid index."""
    numeric = all(isinstance(v, float) for v in values)
    order = sorted(range(len(values)), key=lambda k: values[k] if numeric else repr(values[k]))
    for a, b in zip(order, order[1:], strict=False):
        same = math.isclose(values[a], values[b], rel_tol=1e-12, abs_tol=0.0) if numeric \
            else repr(values[a]) == repr(values[b])
        if not same:
            continue
        if listed:
            raise ConfigError(f"{field}.values.{max(a, b)}: the same value as "
                              f"values.{min(a, b)}; expected distinct values")
        raise ConfigError(f"{field}.num: {len(values)} points between start and stop repeat "
                          "values; expected fewer points or a wider range")


def wanted_sensitivities(study, analysis, field: str) -> list[str]:
    """The parameters to take sensitivities to: the named ones (each must be one the
    inner analysis can differentiate by), or every one for `all`."""
    available = analysis.sensitivity_paths(study.device)
    requested = study.settings.sensitivities
    if requested == "all":
        return list(available)
    for k, path in enumerate(requested):
        if not available:
            raise ConfigError(f"{study.path}: {field}.{k}: the inner analysis reports no "
                              "sensitivities (a drive tuned per device moves with every "
                              "parameter)")
        if path not in available:
            raise ConfigError(f"{study.path}: {field}.{k}: no sensitivity to {excerpt(path)}: "
                              "expected a numeric device parameter or drive setting that "
                              "the inner analysis does not choose itself")
    return list(requested)


def chosen_outputs(study, analysis, field: str) -> dict[str, str]:
    available = analysis.outputs()
    names = study.settings.outputs or list(available)
    for k, name in enumerate(names):
        if name not in available:
            raise ConfigError(f"{study.path}: {field}.{k}: the inner analysis reports no "
                              f"{excerpt(name)}; expected one of {list(available)}")
    return {name: available[name] for name in names}


def check_drive_axes(study, axes: list[Axis], inners: list) -> None:
    """A swept AC or DC voltage stays within the rating with the other drive setting of
    each inner analysis that has a drive: an optimum's designed voltage at its widest
    bound, unless its NLP holds the rating itself."""
    from flapopt.problems.settings import check_rated_voltage

    swept = {a.path: max(abs(v) for v in a.values) for a in axes
             if a.path in ("drive.dc", "drive.ac")}
    for inner in inners if swept else ():
        drive = getattr(inner.settings, "drive", None) or \
            (getattr(inner.settings, "drives", None) or [None])[0]
        if drive is None:
            continue
        peak = {"drive.dc": abs(drive.dc), "drive.ac": abs(drive.ac)}
        if inner.problem == "optimize":
            variables = design_variables(inner.settings, study.device, str(study.path))
            if limits_of(inner.settings, study.device, variables).rated_voltage is not None:
                peak = dict.fromkeys(peak, 0.0)     # |dc| + |ac| is a constraint of its NLP
            else:
                peak.update({v.name: max(abs(v.lower), abs(v.upper)) for v in variables
                             if v.name in peak})
        check_rated_voltage(sum(swept.get(path, value) for path, value in peak.items()),
                            study.device, f"{study.path}: settings.over: |dc| + |ac|")


def prepared(study):
    """(inner studies, point analysis, axes, outputs, sensitivities), checked."""
    inners, analysis = analysis_of(study, study.settings.analysis, "settings.analysis",
                                   study.settings.tune)
    axes = axes_of(study, analysis)
    check_drive_axes(study, axes, inners)
    ranged = [i for i in inners if i.problem == "periodic"
              and not isinstance(i.settings.frequency, float)]
    if ranged and any(a.path == "drive.frequency" for a in axes):
        raise ConfigError(f"{study.path}: settings.over: drive.frequency cannot be swept "
                          "when the periodic analysis covers a frequency range itself")
    outputs = chosen_outputs(study, analysis, "settings.outputs")
    wanted = wanted_sensitivities(study, analysis, "settings.sensitivities")
    for k, target in enumerate(study.settings.targets):
        if target.output not in outputs:
            raise ConfigError(f"{study.path}: settings.targets.{k}.output: "
                              f"{excerpt(target.output)} is not one of the outputs "
                              f"{list(outputs)}")
        if len(axes) != 1:
            raise ConfigError(f"{study.path}: settings.targets: targets are located along "
                              "a sweep of one axis")
    best = study.settings.best.output
    if best is not None and best not in outputs:
        raise ConfigError(f"{study.path}: settings.best.output: {excerpt(best)} is not one "
                          f"of the outputs {list(outputs)}")
    return inners, analysis, axes, outputs, wanted


def check(study) -> None:
    prepared(study)


def point_context(study) -> tuple:
    """What evaluates the sweep's points, built from the study alone (in any process):
    (point analysis, device at coordinates, sensitivities wanted)."""
    _, analysis, _, _, wanted = prepared(study)
    return analysis, device_point(study, "settings.over"), wanted


@dataclass(frozen=True)
class SweepSolution:
    """What a sweep computed: every point of its grid, evaluated by its point
    analysis."""

    analysis: str
    """The inner problem kinds, joined by '+'."""
    axes: list[Axis]
    """The grid's axes."""
    outputs: dict[str, str]
    """The outputs reported, with their units."""
    wanted: list[str]
    """The parameters the outputs are differentiated by."""
    plan: Plan
    """The grid plan (points in evaluation order, in chunks)."""
    executor: SerialExecutor | DaskExecutor
    """What evaluated the chunks."""
    records: list[PointRecord]
    """Each point's record (coordinates, outcome, seconds), resumed ones included."""
    resumed: int
    """How many records came from the checkpoint."""
    wall_time: float
    """Seconds the plan took [s]."""


def solve(study) -> SweepSolution:
    """Evaluate every point of the grid (resuming from the checkpoint if asked)."""
    s = study.settings
    inners, analysis, axes, outputs, wanted = prepared(study)
    problems = "+".join(inner.problem for inner in inners)
    plan = grid_plan(axes, s.executor.chunk_size)
    executor = executor_of(s.executor, study.execution)
    shape = " x ".join(f"{len(a.values)} {a.path}" for a in axes)
    where = executor.kind if executor.kind == "serial" else \
        f"dask, {executor.workers} workers" if executor.scheduler is None else \
        f"dask at {executor.scheduler}"
    say(f"sweep of {problems} over {shape} ({len(plan)} points in {len(plan.chunks)} "
        f"chunks, {where})"
        + (f", sensitivities to {len(wanted)} parameters" if wanted else ""))
    clock = time.perf_counter()
    records, resumed = run_plan(study, plan, "flapopt.problems.sweep.point_context",
                                executor, "sweep")
    wall = time.perf_counter() - clock
    failed = [r for r in records if not r.outcome.ok]
    near_fold = sum("near_fold" in r.outcome.flags for r in records)
    say(f"{len(records) - len(failed)} of {len(records)} points converged"
        + (f", {near_fold} near a fold (no sensitivities)" if near_fold else ""))
    return SweepSolution(problems, axes, outputs, wanted, plan, executor, records, resumed,
                         wall)


def report(study, solution: SweepSolution) -> Result:
    """The summary, sweep.csv, sweep.nc and sweep.png (failed when no point
    converged)."""
    s = study.settings
    problems, axes, outputs = solution.analysis, solution.axes, solution.outputs
    wanted, plan, executor = solution.wanted, solution.plan, solution.executor
    records, resumed, wall = solution.records, solution.resumed, solution.wall_time
    failed = [r for r in records if not r.outcome.ok]
    near_fold = sum("near_fold" in r.outcome.flags for r in records)
    units = {a.path: a.unit for a in axes} | {p: _si_unit(study, p) for p in wanted}
    best_output = s.best.output or next(iter(outputs))
    best = best_point(records, best_output, s.best.sense)
    summary = {
        "study": study.name, "device": study.device.config.name, "problem": "sweep",
        "analysis": problems,
        "axes": [{"path": a.path, "unit": a.unit, "values": list(a.values)} for a in axes],
        "outputs": outputs, "sensitivities_to": wanted,
        "sensitivity_units": "output unit per SI unit of the parameter",
        "executor": {"kind": executor.kind, "workers": executor.workers,
                     "chunks": len(plan.chunks), "wall_time_s": round(wall, 3),
                     "startup_s": round(getattr(executor, "startup_s", 0.0), 3),
                     "seconds_per_point": round(sum(r.seconds for r in records)
                                                / max(len(records), 1), 4),
                     "resumed_points": resumed, "computed_points": len(records) - resumed},
        "complete": len(records) == len(plan),
        "points_total": len(plan), "converged_points": len(records) - len(failed),
        "failed_points": len(failed), "near_fold_points": near_fold,
        "best": None if best is None else {"output": best_output, "sense": s.best.sense,
                                           "coords": best.coords,
                                           "value": best.outcome.outputs[best_output]},
        "seconds_total": round(sum(r.seconds for r in records), 3),
        **({"targets": [crossings(records, axes[0], t.output, t.value) for t in s.targets]}
           if s.targets else {}),
        "points": [point_entry(r, list(outputs)) for r in records],
    }
    if failed:
        publish.note(f"{len(failed)} of {len(records)} sweep points failed (see their "
                     "status in summary.json)")
    result = Result(summary)
    paths = [a.path for a in axes]
    result.table("sweep.csv", *tidy_table(records, paths, outputs, wanted, units))
    result.dataset("sweep.nc", grid_dataset(plan, records, outputs, wanted, units, {
        "study": study.name, "device": study.device.config.name, "analysis": problems,
        "sensitivity_units": "output unit per SI unit of the parameter"}))
    if len(failed) == len(records):
        return result.failed(f"no sweep point converged ({len(records)} tried; see "
                             "summary.json for each point's status)")
    result.figure("sweep.png", sweep_figure(study, plan, records, axes, outputs, best,
                                            best_output))
    return result


def _si_unit(study, path: str) -> str:
    return DRIVE_UNITS[path][0] if path in DRIVE_UNITS else \
        study.device.parameter_units.get(path, ("", ""))[0]


def crossings(records, axis: Axis, output: str, value: float) -> dict:
    """The axis values at which `output` crosses `value`, by linear interpolation between
    neighbouring converged points (records in axis order)."""
    found = []
    points = sorted((r for r in records if r.outcome.ok), key=lambda r: r.coords[axis.path])
    for a, b in zip(points, points[1:], strict=False):
        ya, yb = a.outcome.outputs.get(output), b.outcome.outputs.get(output)
        if ya is None or yb is None or (ya - value) * (yb - value) > 0 or ya == yb:
            continue
        xa, xb = a.coords[axis.path], b.coords[axis.path]
        found.append(xa + (value - ya) * (xb - xa) / (yb - ya))
    return {"output": output, "value": value, "path": axis.path, "unit": axis.unit,
            "crossings": found}


def best_point(records, output: str, sense: str):
    """The converged point with the largest (or smallest) value of an output."""
    good = [r for r in records if r.outcome.ok and r.outcome.outputs.get(output) is not None]
    if not good:
        return None
    key = (lambda r: r.outcome.outputs[output]) if sense == "max" else \
        (lambda r: -r.outcome.outputs[output])
    return max(good, key=key)


def _display_axis(study, axis: Axis) -> tuple[np.ndarray, str]:
    """An axis's values in the unit its parameter is usually written in."""
    if not axis.numeric:
        return np.arange(len(axis.values), dtype=float), axis.path
    space = study.device.parameter_space
    shown = [space.display(axis.path, v) for v in axis.values]
    unit = shown[0][1]
    return np.array([v for v, _ in shown]), f"{axis.path} ({unit})" if unit else axis.path


def sweep_figure(study, plan, records, axes: list[Axis], outputs: dict[str, str], best,
                 best_output: str):
    """Lines over the first axis (one series per value of the second, if any) for one or
    two axes with few series; filled contours over the first two axes otherwise (further
    axes at their first value)."""
    shown = dict(list(outputs.items())[:4])
    by_index = {plan.grid_index[r.index]: r for r in records}
    shape = tuple(len(a.values) for a in axes)
    fields = {name: np.full(shape, np.nan) for name in shown}
    ok = np.zeros(shape, dtype=bool)
    for index, r in by_index.items():
        ok[index] = r.outcome.ok
        for name in shown:
            value = r.outcome.outputs.get(name)
            if value is not None:
                fields[name][index] = value
    first = tuple(0 for _ in axes[2:])
    fields = {k: v[(slice(None), slice(None)) + first] if v.ndim > 1 else v
              for k, v in fields.items()}
    ok = ok[(slice(None), slice(None)) + first] if ok.ndim > 1 else ok
    x, x_label = _display_axis(study, axes[0])
    title = f"{study.device.config.name}: {study.name}"
    if len(axes) > 2:
        title += " (" + ", ".join(f"{a.path} = {_shown(a.values[0])}" for a in axes[2:]) + ")"
    best_x = None if best is None else x[list(axes[0].values).index(best.coords[axes[0].path])]
    if len(axes) == 1:
        return sweep_figures.sweep_lines(x, x_label, {"": fields}, outputs, title,
                                         None if best_x is None else (best_x, best_output))
    y, y_label = _display_axis(study, axes[1])
    if len(axes[1].values) <= 6 or len(axes[0].values) < 3:
        curves = {f"{axes[1].path} = {_label(y[j], y_label)}": {k: v[:, j] for k, v in
                                                                fields.items()}
                  for j in range(len(y))}
        return sweep_figures.sweep_lines(x, x_label, curves, outputs, title)
    marks = {}     # the best point of each output, in the study's sense
    for name in shown:
        values = fields[name]
        if np.isfinite(values).any():
            pick = np.nanargmax if study.settings.best.sense == "max" else np.nanargmin
            i, j = np.unravel_index(pick(values), values.shape)
            marks[name] = (x[i], y[j])
    return sweep_figures.sweep_contours(x, y, x_label, y_label, fields, ok, outputs, title,
                                        marks)


def _shown(value) -> str:
    """An axis value in a title: a number compactly, another config value as written."""
    return f"{value:g}" if isinstance(value, float) else str(value)


def _label(value: float, axis_label: str) -> str:
    unit = axis_label.rsplit("(", 1)[-1].rstrip(")") if "(" in axis_label else ""
    return f"{value:.4g} {unit}".strip()


def headline(summary: dict) -> list[str]:
    lines = [f"{summary['converged_points']} of {summary['points_total']} points converged"
             + (f" ({summary['failed_points']} failed)" if summary["failed_points"] else "")]
    for target in summary.get("targets", []):
        where = ", ".join(f"{x:.4g}" for x in target["crossings"]) or "nowhere in the range"
        lines.append(f"{target['output']} = {target['value']:g} at {target['path']} = "
                     f"{where} {target['unit']}".rstrip())
    best = summary.get("best")
    if best:
        where = ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                          for k, v in best["coords"].items())
        value = best["value"]
        lines.append(f"best {best['output']} ({best['sense']}): "
                     f"{value:.4g} at {where}" if isinstance(value, float) and
                     math.isfinite(value) else f"best {best['output']}: n/a")
    return lines
