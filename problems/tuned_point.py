"""Per-device tuning of the drive: a built device is driven at its own best drive, not the
nominal one. With `tune:` in a tolerance or sweep study, every device of a periodic
analysis at one frequency has the drive settings named (any of drive.frequency, drive.dc,
drive.ac, within the bounds given) chosen by a small NLP with its orbit — the design NLP
(`DesignProblem`) with only those drive variables and the study's `limits:` (the
optimize kind's: hinge bending, buckling, pitch, stroke, actuator strain, piezo fields,
rating ...), maximising its objective — then the orbit at the tuned drive is re-solved
and verified, and every output is reported there: a tolerance study's yield is counted
with the tuned drive. `track: lift_peak` drives each device at its own lift peak: the
frequency alone, for the largest mean lift (with the limits, where they bind).

Each device starts from the nominal device's tuned drive and orbit (a tolerance study's
samples all do; a sweep's point from its neighbour's): Newton's orbit of the device at
that drive, then IPOPT from there, a few iterations. A device whose tuning fails from
there is tried again cold (the study's drive, its orbit from rest); one that fails then
too (e.g. no drive within the bounds meets the limits) is reported at the study's drive,
tuned: 0, with `limits_met` saying whether that drive meets them. `limits_met` is 1 when
every limit holds (to the optimize kind's verification tolerance) at the mesh points of
the re-solved orbit. A tuned setting IPOPT leaves past its bound (by its 1e-8 bound
relaxation) is put on the bound before the orbit is re-solved there."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Literal

from flapopt.problems.design_settings import LimitSettings, limits_from
from flapopt.problems.orbit_point import OrbitPoint
from flapopt.problems.point_coordinates import si_value
from flapopt.problems.settings import DriveSetting, TunedDriveSetting
from pydantic import Field, model_validator

from flapopt.analysis.periodic import Drive
from flapopt.device import Device
from flapopt.models import Model
from flapopt.optimize.constraints import ConstraintError, Limits, missing_providers
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.formulation import Objective
from flapopt.optimize.nlp import DesignProblem
from flapopt.optimize.optimizer import VERIFY_CONSTRAINT_EXCESS
from flapopt.optimize.sweep import PointOutcome
from flapopt.parameters import DRIVE_UNITS
from flapopt.schema import ConfigError, FieldError, StrictModel

#: the drive NLPs built in this process (models are built once per process too)
_PROBLEMS: dict[tuple, DesignProblem] = {}

#: output name of each tuned drive setting
TUNED_OUTPUTS = {"drive.frequency": ("tuned_frequency_hz", "Hz"),
                 "drive.dc": ("tuned_dc_V", "V"), "drive.ac": ("tuned_ac_V", "V")}


class TuneSetting(StrictModel):
    """`variables`: the drive settings each device's drive NLP chooses, with bounds;
    `objective` (that of the optimize kind) or `track: lift_peak` (the frequency alone,
    for the largest mean lift); `limits` the optimize kind's limits, held by every
    device's drive; `tolerance` IPOPT's."""

    variables: Annotated[list[TunedDriveSetting], Field(min_length=1, max_length=3)]
    track: Literal["lift_peak"] | None = None
    objective: Literal["lift_per_weight", "lift", "lift_per_power"] = "lift_per_weight"
    limits: LimitSettings = LimitSettings()
    tolerance: Annotated[float, Field(gt=0, lt=1e-2)] = 1e-8

    @model_validator(mode="after")
    def _consistent(self) -> TuneSetting:
        paths = [v.path for v in self.variables]
        if len(set(paths)) < len(paths):
            raise FieldError("variables", f"{paths} names a drive setting twice")
        if self.track is not None:
            if paths != ["drive.frequency"]:
                raise FieldError("variables", "tracking the lift peak tunes drive.frequency"
                                 f" alone, got {paths}")
            if "objective" in self.model_fields_set:
                raise FieldError("objective", "tracking the lift peak maximises the mean "
                                 "lift; give track or objective, not both")
        return self

    @property
    def goal(self) -> Objective:
        """What the drive NLP maximises."""
        return "lift" if self.track == "lift_peak" else self.objective


class TunedOrbitPoint:
    """The PointAnalysis of a periodic analysis at one frequency whose drive is tuned per
    device (see the module text). Its outputs are the orbit's at the tuned drive, the
    tuned drive settings and `limits_met`; it takes no sensitivities (the tuned drive
    moves with the parameters)."""

    UNUSED_SETTINGS = OrbitPoint.UNUSED_SETTINGS

    def __init__(self, orbit: OrbitPoint, tune: TuneSetting, study, field: str):
        if orbit.range:
            raise ConfigError(f"{study.path}: {field}: tunes the drive of a periodic "
                              "analysis at one frequency; this one covers a frequency range")
        self.orbit, self.tune, self.device = orbit, tune, study.device
        if not self.device.kind.can("lift"):
            raise ConfigError(f"{study.path}: {field}: tuning for lift needs a device whose "
                              f"model has a mean lift; model {self.device.kind.name!r} has "
                              "none")
        self.variables = []
        for k, v in enumerate(tune.variables):
            where = f"{study.path}: {field}.variables.{k}"
            unit = DRIVE_UNITS[v.path][0]
            lower, upper = (si_value(value, unit, f"{where}.{end}")
                            for end, value in (("lower", v.lower), ("upper", v.upper)))
            start = orbit.base_drive[v.path]
            if not lower < upper:
                raise ConfigError(f"{where}.upper: expected upper > lower")
            if v.path == "drive.frequency" and not lower > 0:
                raise ConfigError(f"{where}.lower: expected a positive frequency")
            if not lower <= start <= upper:
                raise ConfigError(f"{where}: the analysis's {v.path} ({start:g} {unit}), "
                                  "where every device's tuning starts, is outside "
                                  f"[{v.lower}, {v.upper}]")
            scale = max(abs(lower), abs(upper))
            self.variables.append(DesignVariable(v.path, lower, upper, start, scale))
        limits = self._limits(orbit.base_drive)
        missing = missing_providers(limits, self.device.kind.constraints)
        if missing:
            raise ConfigError(f"{study.path}: {field}.limits: {', '.join(missing)}: not a "
                              f"constraint that model {self.device.kind.name!r} provides")
        try:     # built now (once per process): a limit the model cannot express is refused
            self.problem(orbit.settings.bound(self.device).model, orbit.base_drive)
        except ConstraintError as err:
            raise ConfigError(f"{study.path}: {field}.limits: {err}") from None

    @property
    def tuned_paths(self) -> list[str]:
        return [v.name for v in self.variables]

    def outputs(self) -> dict[str, str]:
        tuned = dict(TUNED_OUTPUTS[path] for path in self.tuned_paths)
        return {**self.orbit.outputs(), **tuned, "limits_met": "1", "tuned": "1"}

    def sensitivity_paths(self, device: Device) -> list[str]:
        return []

    def drive_paths(self) -> list[str]:
        return [p for p in self.orbit.drive_paths() if p not in self.tuned_paths]

    def designed_paths(self) -> list[str]:
        return self.tuned_paths

    def _limits(self, fixed: Mapping[str, float]) -> Limits:
        """The limits at a point's fixed drive settings (the rating is a row of the NLP
        when the tuned bounds allow |V_DC| + V_AC beyond it)."""
        drive = DriveSetting.model_construct(dc=fixed["drive.dc"], ac=fixed["drive.ac"])
        return limits_from(self.tune.limits, drive, self.device, self.variables)

    def problem(self, model: Model, fixed: Mapping[str, float]) -> DesignProblem:
        """The drive NLP of a model at a point's fixed drive settings, built once per
        process for a model, mesh, set of drive variables, objective and limits."""
        limits = self._limits(fixed)
        mesh = self.orbit.settings.mesh
        key = (id(model), mesh.intervals, mesh.degree, mesh.scheme, tuple(self.variables),
               self.tune.goal, limits, self.tune.tolerance)
        if key not in _PROBLEMS:
            _PROBLEMS[key] = DesignProblem(model, self.variables, self.tune.goal, limits,
                                           mesh=mesh.mesh(),
                                           ipopt={"ipopt.tol": self.tune.tolerance},
                                           providers=self.device.kind.constraints)
        return _PROBLEMS[key]

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        bound = self.orbit.settings.bound(device)
        solver = self.orbit.tools(bound.model)[0]
        fixed = {**self.orbit.base_drive, **drive}
        values = {v.name: v.initial for v in self.variables}
        if warm is not None:
            values, z = warm
        start = {**fixed, **values}
        start_drive = Drive(start["drive.frequency"], start["drive.dc"], start["drive.ac"])
        orbit = (solver.solve(start_drive, bound.p, z) if warm is not None else
                 solver.solve_from_rest(start_drive, bound.p, bound.reference))
        if not orbit.converged:
            return PointOutcome(False, f"no orbit at the start drive: {orbit.status}", {})
        problem = self.problem(bound.model, fixed)
        base = Drive(fixed["drive.frequency"], fixed["drive.dc"], fixed["drive.ac"])
        solution = problem.solve(problem.initial_x(values, orbit.z), bound.p, base)
        details = {"tuning_status": solution.status, "tuning_iterations": solution.iterations,
                   "tuning_active": [a["constraint"] for a in solution.active_constraints]}
        if solution.success:   # within the bounds (IPOPT's relaxation leaves 1e-8 past)
            values = {v.name: min(max(solution.values[v.name], v.lower), v.upper)
                      for v in self.variables}
            z = solution.z
        elif warm is not None:     # the sweep engine tries again cold
            return PointOutcome(False, f"tuning from the neighbour: {solution.status}", {},
                                details=details)
        else:
            z = orbit.z
        outcome = self.orbit.evaluate(device, {**fixed, **values}, z, [])
        outcome.details.update(details)
        if not outcome.ok:
            return outcome
        limits_met = not problem.violations(problem.initial_x(values, outcome.warm), bound.p,
                                            base, tolerance=VERIFY_CONSTRAINT_EXCESS)
        outcome.outputs.update({TUNED_OUTPUTS[k][0]: value for k, value in values.items()},
                               limits_met=float(limits_met), tuned=float(solution.success))
        outcome.status = (f"tuned ({solution.status}, {solution.iterations} iterations); "
                          if solution.success else f"not tuned ({solution.status}): the "
                          "study's drive; ") + outcome.status
        outcome.warm = (values, outcome.warm)
        return outcome
