"""How much work a validated study asks for, from its settings alone (no NLP is built,
nothing is solved): the lines `flapopt check` prints under its "valid" line.

One function per problem kind in `ESTIMATES`, keyed by the kind's name; a kind without
one is described by its kind and device only (`estimate`)."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, cast

from flapopt.study import Study

if TYPE_CHECKING:   # each estimator reads its own kind's settings
    from flapopt.problems import (
        design_settings,
        freqresp,
        periodic_settings,
        static,
        sweep,
        tolerance,
    )

Estimator = Callable[[Study], list[str]]


def estimate(study: Study) -> list[str]:
    """The study's kind and device, then the counts its kind's estimator gives."""
    device = f" of {study.device.config.name}" if study.device is not None else ""
    lines = [f"{study.name}: {study.problem}{device}"]
    return lines + [f"  {line}" for line in ESTIMATES.get(study.problem, _none)(study)]


def _none(study: Study) -> list[str]:
    return []


def _coordinates(study: Study) -> int:
    """Degrees of freedom of the study's model (the symbolic model, not an NLP)."""
    from flapopt.problems.settings import ModelOptions, check_model_options

    # only the kinds with an orbit ask, and they have model options and a device
    assert isinstance(study.settings, ModelOptions) and study.device is not None
    return check_model_options(study.settings, study.device, str(study.path)).n


def _orbit_unknowns(study: Study, mesh) -> str:
    n, points = _coordinates(study), mesh.mesh().size
    return f"orbit unknowns: {2 * n * points} (2 x {n} coordinates x {points} mesh points)"


def _optimize(study: Study) -> list[str]:
    s = cast("design_settings.Settings", study.settings)
    lines = [f"design variables: {len(s.design)}", _orbit_unknowns(study, s.mesh),
             f"multistart starts: {s.multistart.starts}"]
    if s.pareto is not None:
        lines.append(f"pareto points: {s.pareto.points}")
    if s.robust is not None:
        if s.robust.method == "scenarios" and s.robust.scenarios is not None:
            shown = s.robust.scenarios.devices or (
                f"2 x {len(s.robust.tolerances)} + 1 sigma points")
            lines.append(f"robust scenarios: {shown}")
        lines.append(f"robust verification devices: {s.robust.verify.devices}")
    return lines


def _periodic(study: Study) -> list[str]:
    s = cast("periodic_settings.Settings", study.settings)
    if isinstance(s.frequency, float):
        frequencies = "frequencies: 1 per drive"
    else:
        frequencies = f"frequencies: {s.frequency.points} per drive ({s.continuation})"
    lines = [f"drives: {len(s.drives)}", frequencies, _orbit_unknowns(study, s.mesh)]
    if s.variants:
        lines.append(f"variants: {len(s.variants)}")
    return lines


def _static(study: Study) -> list[str]:
    s = cast("static.Settings", study.settings)
    return [f"voltages: {len(s.voltage.values())}"]


def _freqresp(study: Study) -> list[str]:
    s = cast("freqresp.Settings", study.settings)
    lines = [f"environments: {len(s.environments)}",
             f"frequencies: {s.frequency.points} per environment"]
    if s.compare:
        lines.append(f"compared devices: {len(s.compare)}")
    if s.periodic is not None:
        lines.append(f"periodic drives: {len(s.periodic.drives)}")
    return lines


def _sweep(study: Study) -> list[str]:
    s = cast("sweep.Settings", study.settings)
    sizes = [_axis_points(axis) for axis in s.over]
    return [f"points: {math.prod(sizes)} ({' x '.join(map(str, sizes))} over "
            f"{', '.join(axis.path for axis in s.over)})"]


def _axis_points(axis: sweep.AxisSetting) -> int:
    """An axis's points: its values, or `num` (the schema asks for one or the other)."""
    if axis.values is not None:
        return len(axis.values)
    assert axis.num is not None
    return axis.num


def _tolerance(study: Study) -> list[str]:
    from flapopt.problems.tolerance_draws import factor_count

    s = cast("tolerance.Settings", study.settings)
    factors = factor_count(len(s.tolerances), [len(c.tolerances) for c in s.correlations])
    designs = {"monte carlo": s.samples, "sobol": s.sobol.samples * (factors + 2),
               "morris": s.morris.trajectories * (factors + 1)}
    parts = ", ".join(f"{count} {name}" for name, count in designs.items() if count)
    return [f"factors: {factors}", f"devices: {1 + sum(designs.values())} (1 nominal, "
            f"{parts})"]


ESTIMATES: dict[str, Estimator] = {
    "static": _static,
    "freqresp": _freqresp,
    "optimize": _optimize,
    "periodic": _periodic,
    "sweep": _sweep,
    "tolerance": _tolerance,
}
