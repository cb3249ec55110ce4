"""Steady states by time-stepping from rest, the dissertation's method (Sec. 4.3.1): at
each frequency the model is integrated period after period (CVODES) until the state
repeats, then the last period is reported like a collocation orbit, for comparison with
`periodic` studies on the same device.

"From rest" is the static equilibrium at V_DC with zero velocity; the AC drive starts at
t = 0."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

import numpy as np
from flapopt.problems.orbit_sweeps import sweep_figure, sweep_headline
from flapopt.problems.settings import (
    DriveSetting,
    FrequencyRange,
    ModelOptions,
    check_drives,
    check_model_options,
)
from pydantic import Field

from flapopt.analysis.orbit_report import cycle_samples
from flapopt.analysis.orbit_report import report as report_orbit
from flapopt.analysis.periodic import Drive, rest_state
from flapopt.analysis.simulation import PeriodIntegrator
from flapopt.analysis.statics import StaticSolver
from flapopt.console import progress_over
from flapopt.models.common import air_model_record
from flapopt.results import Result


class Settings(ModelOptions):
    drives: Annotated[list[DriveSetting], Field(min_length=1)]
    """The drives simulated, each at every frequency."""
    frequency: FrequencyRange
    """The frequencies simulated."""
    steady_tolerance: Annotated[float, Field(gt=0, lt=1e-2)] = 1e-8
    """The state is steady when it changes by less than this over one period, relative to its
    largest swing."""
    max_periods: Annotated[int, Field(ge=1, le=100000)] = 3000
    """Periods integrated at most; a state not steady by then is reported as not converged."""
    samples_per_period: Annotated[int, Field(ge=16, le=4096)] = 128
    """Output points per period (uniform in time) of the reported cycle."""
    integrator_tolerance: Annotated[float, Field(gt=0, lt=1e-3)] = 1e-10
    """CVODES's relative tolerance (its absolute tolerance is this times 1e-2 on the scaled
    state)."""


NEEDS_DEVICE = True


def check(study) -> None:
    check_drives(study.settings.drives, study.device, str(study.path))
    check_model_options(study.settings, study.device, str(study.path))


@dataclass(frozen=True)
class SimulateSolution:
    """What a simulate study computed: the steady state of every drive at every frequency,
    by time-stepping from rest."""

    model: str
    """The model's name."""
    points: list[dict]
    """Each steady state's reported cycle (as a periodic orbit's), its periods, steadiness,
    last period's change and integrator status, in drive-then-frequency order."""


def solve(study) -> SimulateSolution:
    """Integrate every drive at every frequency from rest to its steady state."""
    s = study.settings
    bound = s.bound(study.device)
    model, p = bound.model, bound.p
    integrator = PeriodIntegrator(model, s.samples_per_period, s.integrator_tolerance)
    statics = StaticSolver(model)
    rest = bound.reference
    frequencies = np.linspace(s.frequency.start, s.frequency.stop, s.frequency.points)
    points = []
    jobs = [(d, f) for d in s.drives for f in frequencies]
    for drive_setting, frequency in progress_over(jobs, "simulating"):
        drive = Drive(float(frequency), drive_setting.dc, drive_setting.ac)
        q0 = statics.solve(drive.dc, p, rest).q
        z0 = rest_state(model, q0, drive.frequency)
        cycle = integrator.to_steady_state(z0, drive, p, s.steady_tolerance, s.max_periods)
        reported = report_orbit(model, drive, p, *cycle_samples(model, cycle))
        points.append({**reported, "periods": cycle.periods, "steady": cycle.steady,
                       "period_change": cycle.change, "solver_status": cycle.status,
                       "converged": cycle.steady, "stable": True})
    return SimulateSolution(model.name, points)


def report(study, solution: SimulateSolution) -> Result:
    """The summary, points.csv and sweep.png."""
    s = study.settings
    points = solution.points
    summary = {"study": study.name, "device": study.device.config.name, "problem": "simulate",
               "model": solution.model, **air_model_record(s.environment, s.air_model),
               "start": "static equilibrium at V_DC, at rest",
               "phase_convention": "as in periodic studies", "points": points}
    result = Result(summary)
    columns = list(dict.fromkeys(k for pt in points for k, v in pt.items()
                                 if not isinstance(v, dict | list)))
    result.table("points.csv", columns, [[pt.get(k) for k in columns] for pt in points])
    result.figure("sweep.png", sweep_figure(study, points, [],
                                            "time-stepped steady state"))
    return result


def headline(summary: dict) -> list[str]:
    periods = [pt["periods"] for pt in summary["points"]]
    unsteady = sum(not pt["steady"] for pt in summary["points"])
    return [f"{len(periods)} points, {min(periods)}-{max(periods)} periods to steady state"
            f"{f', {unsteady} not steady' if unsteady else ''}",
            *sweep_headline(summary)]
