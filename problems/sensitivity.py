"""Local sensitivity at one design: which parameter matters most.

The inner analyses (e.g. a periodic orbit at the operating point and the linear modes)
are evaluated once with the exact sensitivities of their outputs to every numeric device
parameter (or those named). Each is reported as the normalised elasticity
e = (dy/dp) p / y, the relative change of the output per relative change of the
parameter. A parameter whose value is zero is normalised by the scale the study states
for it (`scales:`), and one without a stated scale is reported unnormalised; an output
listed in `absolute:` (or exactly zero) is reported as dy/d(ln p) = (dy/dp) p, in its
own unit per relative change of the parameter (for outputs that can be near zero, such
as a phase).

Writes summary.json (`ranking` per output), sensitivity.csv (every parameter: value,
unit, dy/dp in output unit per SI unit, elasticity) and tornado.png (the largest
`top` of each output)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Literal

from flapopt.problems.inner import Analyses, analysis_of
from flapopt.problems.point_coordinates import Value, path_unit, si_value
from pydantic import Field

from flapopt import plots, sweep_figures
from flapopt.console import say
from flapopt.optimize.sweep import PointRecord, evaluate_point
from flapopt.outputs import MEAN_LIFT
from flapopt.results import Result
from flapopt.schema import ConfigError, Names, StrictModel
from flapopt.units import excerpt

NEEDS_DEVICE = True

#: the headline outputs, where the inner analyses report them
HEADLINE = (MEAN_LIFT, "lift_to_weight", "air.flap_resonance_hz", "phi_pp_deg",
            "peak_bending_ratio")


class Settings(StrictModel):
    """`scales`: the scale of a zero-valued parameter (one the study ranks), positive;
    `absolute`: outputs (of `outputs`) reported as dy/d ln p."""

    analysis: Analyses
    """The inner analysis evaluated at the design, or a list of them evaluated side by side."""
    outputs: Names | None = None
    parameters: Annotated[Names, Field(min_length=1)] | Literal["all"] = "all"
    """The parameters the outputs are differentiated by, by config path (device parameters or drive
    settings); `all`: every numeric device parameter."""
    scales: dict[str, Value] = {}
    absolute: Names = []
    top: Annotated[int, Field(ge=1, le=200)] = 12
    """How many parameters of largest elasticity the tornado figure shows for each output."""


def prepared(study):
    s = study.settings
    inners, analysis = analysis_of(study, s.analysis, "settings.analysis")
    available = analysis.outputs()
    names = s.outputs or [name for name in HEADLINE if name in available]
    if not names:
        raise ConfigError(f"{study.path}: settings.outputs: the analyses report none of the "
                          f"headline outputs {list(HEADLINE)}; name the outputs")
    for k, name in enumerate(names):
        if name not in available:
            raise ConfigError(f"{study.path}: settings.outputs.{k}: the analyses report no "
                              f"{excerpt(name)}; expected one of {list(available)}")
    for k, name in enumerate(s.absolute):
        if name not in names:
            raise ConfigError(f"{study.path}: settings.absolute.{k}: {excerpt(name)} is not "
                              f"one of the outputs {names}")
    paths = analysis.sensitivity_paths(study.device)
    if s.parameters != "all":
        for k, path in enumerate(s.parameters):
            if path not in paths:
                raise ConfigError(f"{study.path}: settings.parameters.{k}: no sensitivity "
                                  f"to {excerpt(path)}; expected a numeric device parameter "
                                  "or drive setting")
        paths = list(s.parameters)
    else:
        paths = [p for p in paths if p in study.device.parameters]
    scales = {}
    base_drive = _base_drive(inners)
    for path, value in s.scales.items():
        field = f"{study.path}: settings.scales.{path if len(path) <= 60 else path[:60]}"
        if path not in paths:
            raise ConfigError(f"{field}: not a parameter the study ranks; expected one of "
                              "its zero-valued parameters")
        if parameter_value(study, base_drive, path) != 0.0:
            raise ConfigError(f"{field}: {path} is not zero: its elasticity is normalised "
                              "by its own value; a scale is for a zero-valued parameter")
        scales[path] = si_value(value, path_unit(path, study.device, field) or "", field)
        if not scales[path] > 0:
            raise ConfigError(f"{field}: expected a positive scale, got {excerpt(value)}")
    return inners, analysis, {n: available[n] for n in names}, paths, scales


def check(study) -> None:
    prepared(study)


def parameter_value(study, base_drive: dict[str, float], path: str) -> float:
    return study.device.parameters[path] if path in study.device.parameters \
        else base_drive[path]


@dataclass(frozen=True)
class SensitivitySolution:
    """What a sensitivity study computed: the device's design point, evaluated with its
    exact sensitivities."""

    inners: list
    """The inner analyses (their problem kinds and settings)."""
    outputs: dict[str, str]
    """The outputs ranked, with their units."""
    paths: list[str]
    """The parameters differentiated by."""
    scales: dict[str, float]
    """The stated scales of zero-valued parameters."""
    record: PointRecord
    """The design point's record: its outcome (outputs, sensitivities, status, flags) and
    seconds."""


def solve(study) -> SensitivitySolution:
    """The design point's outputs and their sensitivities."""
    inners, analysis, outputs, paths, scales = prepared(study)
    say(f"sensitivities of {len(outputs)} outputs to {len(paths)} parameters at the "
        f"device's design ({'+'.join(i.problem for i in inners)})")
    record = evaluate_point(analysis, lambda coords: (study.device, {}), {}, None, paths, 0)
    return SensitivitySolution(inners, outputs, paths, scales, record)


def report(study, solution: SensitivitySolution) -> Result:
    """The summary, sensitivity.csv and tornado.png (failed when the point could not be
    differentiated)."""
    s = study.settings
    inners, outputs, paths = solution.inners, solution.outputs, solution.paths
    scales, record = solution.scales, solution.record
    outcome = record.outcome
    base_drive = _base_drive(inners)
    summary = {"study": study.name, "device": study.device.config.name,
               "problem": "sensitivity", "analysis": "+".join(i.problem for i in inners),
               "ok": outcome.ok, "status": outcome.status, "flags": outcome.flags,
               "outputs": {n: outcome.outputs.get(n) for n in outputs},
               "units": outputs, "seconds": round(record.seconds, 3),
               "elasticity": "d ln y / d ln p (see `normalisation` per entry)"}
    result = Result(summary)
    if not outcome.ok or not outcome.sensitivities:
        reason = outcome.status if not outcome.ok else "sensitivities not available (" + \
            ", ".join(outcome.flags) + ")"
        return result.failed(f"the design point could not be differentiated: {reason}")
    ranking, rows = {}, []
    for name in outputs:
        y = outcome.outputs[name]
        entries = []
        for path in paths:
            gradient = outcome.sensitivities[name][path]
            assert y is not None and gradient is not None, f"{name}: not computed"
            value = parameter_value(study, base_drive, path)
            entries.append(_entry(path, value, gradient, y, scales.get(path),
                                  name in s.absolute or y == 0.0, study))
        entries.sort(key=lambda e: -abs(e["normalised"]) if e["normalised"] is not None
                     else 0.0)
        ranking[name] = entries
        rows += [[name, outputs[name], y, e["path"], e["value"], e["unit"], e["derivative"],
                  e["normalised"], e["normalisation"]] for e in entries]
    summary["ranking"] = ranking
    summary["most_influential"] = {name: entries[0]["path"] for name, entries in
                                   ranking.items()}
    result.table("sensitivity.csv", ["output", "output_unit", "output_value", "parameter",
                                     "parameter_value_si", "parameter_unit",
                                     "derivative_per_si", "normalised", "normalisation"], rows)
    result.figure("tornado.png", _tornado(study, ranking, outputs, s.top))
    return result


def _base_drive(inners) -> dict[str, float]:
    """The drive settings of the first inner analysis with a drive (its frequency when it
    has one frequency): the values of the drive parameters."""
    for inner in inners:
        settings = inner.settings
        drive = getattr(settings, "drive", None) or (getattr(settings, "drives", None)
                                                     or [None])[0]
        if drive is not None:
            frequency = getattr(settings, "frequency", None)
            return {"drive.dc": drive.dc, "drive.ac": drive.ac,
                    **({"drive.frequency": frequency} if isinstance(frequency, float) else {})}
    return {}


def _entry(path: str, value: float, gradient: float, y: float, scale: float | None,
           absolute: bool, study) -> dict:
    unit = study.device.parameter_units.get(path, ("", ""))[0] if path in \
        study.device.parameters else path_unit(path, study.device, path)
    reference = value if value != 0.0 else scale
    if reference is None:
        normalised, how = None, "zero-valued parameter without a stated scale"
    elif absolute:
        normalised, how = gradient * reference, "absolute: dy/dp x p (output unit)"
    else:
        normalised, how = gradient * reference / y, "elasticity d ln y / d ln p"
    if value == 0.0 and scale is not None:
        how += f" (p scaled by the stated {scale:g} {unit})"
    return {"path": path, "value": value, "unit": unit or "1", "derivative": gradient,
            "normalised": normalised, "normalisation": how}


def _tornado(study, ranking: dict[str, list[dict]], outputs: dict[str, str], top: int):
    figures = []
    for name, entries in ranking.items():
        shown = [e for e in entries if e["normalised"] is not None][:top]
        figures.append((name, [e["path"] for e in shown], [e["normalised"] for e in shown]))
    fig, axes = plots.figure(len(figures), height=max(2.0, 0.22 * top + 0.9), width=7.5,
                             sharex=False)
    for ax, (name, labels, values) in zip(axes, figures, strict=True):
        sweep_figures.tornado_on(ax, labels, values)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("d ln y / d ln p" if name not in study.settings.absolute
                      else f"dy / d ln p ({outputs[name]})", fontsize=8)
    plots.finish(fig, f"{study.device.config.name}: which parameter matters most")
    return fig


def headline(summary: dict) -> list[str]:
    lines = []
    for name, entries in summary.get("ranking", {}).items():
        top = [e for e in entries if e["normalised"] is not None][:3]
        value = summary["outputs"].get(name)
        lines.append(f"{name} = {value:.4g}: " + ", ".join(
            f"{e['path']} {e['normalised']:+.3g}" for e in top))
    return lines or [f"status: {summary.get('status')}"]

