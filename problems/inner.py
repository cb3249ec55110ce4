"""The inner analysis of a sweep, sensitivity or tolerance study: any problem kind that
can evaluate one design point (`POINT_KINDS`), with that kind's own settings, and the
device and drive at a point's coordinates."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Literal

from flapopt.problems import orbit_point
from pydantic import AfterValidator, Field, model_validator

from flapopt.config import validate
from flapopt.device import Device
from flapopt.documents import exact_text
from flapopt.limits import check_workers
from flapopt.optimize.executors import scheduler_address
from flapopt.optimize.sweep import PointAnalysis, PointOutcome
from flapopt.parameters import DRIVE_UNITS
from flapopt.schema import ConfigError, FieldError, StrictModel
from flapopt.units import UnitError, excerpt, to_si

Value = str | float | int


class InnerAnalysis(StrictModel):
    """`problem:` one of POINT_KINDS and its `settings:` as in a study of that kind."""

    problem: str
    settings: dict[str, Any] = {}


Analyses = InnerAnalysis | Annotated[list[InnerAnalysis], Field(min_length=1, max_length=8)]
"""`analysis:` one inner analysis, or a list evaluated side by side at every point."""


def point_kinds() -> dict[str, Any]:
    """Problem kinds that evaluate one design point -> their PointAnalysis class."""
    from flapopt.problems import describing, kinematics, linear_point, optimum_point

    return {"describing": describing.DescribingPoint, "periodic": orbit_point.OrbitPoint,
            "static": linear_point.StaticPoint,
            "kinematics": kinematics.KinematicsPoint,
            "freqresp": linear_point.FrequencyResponsePoint,
            "optimize": optimum_point.OptimumPoint}


def inner_study(study, analysis: InnerAnalysis, field: str):
    """The study of the inner analysis (same device and path), its settings validated by
    its kind and checked against the device; errors name `field`."""
    from flapopt.problems import KINDS

    kinds = point_kinds()
    if analysis.problem not in kinds:
        raise ConfigError(f"{study.path}: {field}.problem: {excerpt(analysis.problem)} cannot "
                          f"be evaluated point by point; expected one of {sorted(kinds)}")
    kind = KINDS[analysis.problem]
    try:
        settings = validate(kind.Settings, analysis.settings, str(study.path))
    except ConfigError as err:
        prefix = f"{study.path}: "
        raise ConfigError(f"{prefix}{field}.settings.{str(err).removeprefix(prefix)}") from None
    inner = dataclasses.replace(study, problem=analysis.problem, settings=settings)
    try:
        kind.check(inner)
    except ConfigError as err:
        message = str(err).replace("settings.", f"{field}.settings.", 1)
        raise ConfigError(message) from None
    return inner


def point_analysis(inner, field: str) -> PointAnalysis:
    """The PointAnalysis of an inner study; ConfigError naming `field` if its settings
    describe more than one point or give a setting a point does not use."""
    kind = point_kinds()[inner.problem]
    unused = [name for name in kind.UNUSED_SETTINGS if name in inner.settings.model_fields_set]
    if unused:
        raise ConfigError(f"{inner.path}: {field}.settings.{unused[0]}: not used point by "
                          "point (each point evaluates the design and drive at its "
                          "coordinates only); run it as a study of its own")
    try:
        return kind(inner)
    except ValueError as err:
        raise ConfigError(f"{inner.path}: {field}.settings: {err}") from None


class CombinedAnalysis:
    """Several inner analyses of the same design point (e.g. a periodic orbit and the
    linear modes) as one PointAnalysis: their outputs side by side (names must differ),
    ok when every one is, each warm-started from its own previous solution, each
    reporting the sensitivities it can take."""

    UNUSED_SETTINGS: tuple[str, ...] = ()   # not a kind: its analyses' kinds refuse theirs

    def __init__(self, analyses: Sequence[PointAnalysis], kinds: Sequence[str]):
        self.analyses = list(analyses)
        self.kinds = list(kinds)

    def outputs(self) -> dict[str, str]:
        merged: dict[str, str] = {}
        for analysis in self.analyses:
            merged.update(analysis.outputs())
        return merged

    def sensitivity_paths(self, device: Device) -> list[str]:
        """The paths any of the analyses differentiates by (each reports its own)."""
        return list(dict.fromkeys(p for a in self.analyses
                                  for p in a.sensitivity_paths(device)))

    def drive_paths(self) -> list[str]:
        """The drive settings any of the analyses takes."""
        return list(dict.fromkeys(p for a in self.analyses for p in a.drive_paths()))

    def designed_paths(self) -> list[str]:
        """The paths any of the analyses chooses itself."""
        return list(dict.fromkeys(p for a in self.analyses for p in a.designed_paths()))

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        warm = warm or [None] * len(self.analyses)
        outcomes = []
        for analysis, start in zip(self.analyses, warm, strict=True):
            paths = set(analysis.sensitivity_paths(device))
            outcomes.append(analysis.evaluate(device, drive, start,
                                              [p for p in wanted if p in paths]))
        failed = [(kind, o) for kind, o in zip(self.kinds, outcomes, strict=True) if not o.ok]
        merged = PointOutcome(not failed, "; ".join(f"{k}: {o.status}" for k, o in
                                                    zip(self.kinds, outcomes, strict=True)),
                              {}, warm=[o.warm for o in outcomes])
        for o in outcomes:
            merged.outputs.update(o.outputs)
            merged.sensitivities.update(o.sensitivities)
            merged.flags += [f for f in o.flags if f not in merged.flags]
            merged.details.update(o.details)
        return merged


def analysis_of(study, analyses: InnerAnalysis | list[InnerAnalysis], field: str,
                tune=None, tune_field: str = "settings.tune") -> tuple[list, PointAnalysis]:
    """(inner studies, their PointAnalysis) of `analysis:` (one) or a list of them;
    output names shared by two analyses are refused. With `tune` (a
    `tuned_point.TuneSetting`) every periodic analysis has its drive tuned per device."""
    if isinstance(analyses, InnerAnalysis):
        inner = inner_study(study, analyses, field)
        [point] = _tuned([point_analysis(inner, field)], study, tune, tune_field)
        return [inner], point
    inners = [inner_study(study, a, f"{field}.{k}") for k, a in enumerate(analyses)]
    points = _tuned([point_analysis(inner, f"{field}.{k}") for k, inner in enumerate(inners)],
                    study, tune, tune_field)
    seen: dict[str, int] = {}
    for k, point in enumerate(points):
        for name in point.outputs():
            if name in seen:
                raise ConfigError(f"{study.path}: {field}.{k}: output {name!r} is also "
                                  f"reported by {field}.{seen[name]}; analyse them in "
                                  "separate studies")
            seen[name] = k
    return inners, CombinedAnalysis(points, [inner.problem for inner in inners])


def _tuned(points: list[PointAnalysis], study, tune, field: str) -> list[PointAnalysis]:
    """The periodic analyses among `points` with their drive tuned per device (`tune`);
    ConfigError naming `field` when there is none to tune."""
    if tune is None:
        return points
    from flapopt.problems.tuned_point import TunedOrbitPoint

    if not any(isinstance(p, orbit_point.OrbitPoint) for p in points):
        raise ConfigError(f"{study.path}: {field}: tunes the drive of a periodic analysis; "
                          "the study has none")
    return [TunedOrbitPoint(p, tune, study, field) if isinstance(p, orbit_point.OrbitPoint)
            else p for p in points]


class ExecutorSetting(StrictModel):
    """`serial` (this process), or `dask`: a local cluster of `workers` processes started
    for the run (at most 4 per CPU, and never more than there are tasks), or the cluster
    at `scheduler` (an address such as tcp://10.0.0.5:8786, e.g. one started by
    dask-jobqueue, which must answer within a few seconds). `chunk_size`: points per
    task, each task continuing along its points (default: a grid line; 16 samples)."""

    kind: Literal["serial", "dask"] = "serial"
    workers: Annotated[int, Field(ge=1, strict=True), AfterValidator(check_workers)] = 2
    scheduler: Annotated[str, AfterValidator(scheduler_address)] | None = None
    chunk_size: Annotated[int, Field(ge=1, le=100_000)] | None = None

    @model_validator(mode="after")
    def _fields_of_the_kind(self) -> ExecutorSetting:
        given = self.model_fields_set
        if self.kind == "serial":
            for name in ("workers", "scheduler"):
                if name in given:
                    raise FieldError(name, "belongs to kind: dask; a serial executor runs "
                                     "every point in this process")
        elif "workers" in given and self.scheduler is not None:
            raise FieldError("workers", "a cluster at `scheduler` has its own workers; give "
                             "`workers` (a local cluster) or `scheduler`, not both")
        return self


def executor_of(setting: ExecutorSetting, execution):
    """The executor of a study's setting, `--workers` overriding it; a scheduler that
    does not answer is refused here, before anything is computed or written."""
    from flapopt.optimize.executors import DaskExecutor, SerialExecutor

    if execution.workers is not None:
        return SerialExecutor() if execution.workers == 1 else DaskExecutor(
            execution.workers, field="--workers")
    if setting.kind == "serial":
        return SerialExecutor()
    executor = DaskExecutor(setting.workers, setting.scheduler)
    executor.reach()
    return executor


def plan_key(study) -> str:
    """The hash that names a study's points (in a checkpoint, in each process's cache):
    its resolved config without where the points run, which does not change them."""
    from flapopt.results import config_hash

    resolved = study.resolved()     # where the points run does not change them: not hashed
    resolved.pop("inputs", None)    # nor a file's bytes (a comment): its content is there
    if "executor" in resolved["settings"]:
        resolved["settings"]["executor"] = {
            "chunk_size": resolved["settings"]["executor"].get("chunk_size")}
    return config_hash(resolved)


def run_plan(study, plan, builder: str, executor, desc: str):
    """Run a plan of a study's points on its executor with its checkpoint (resumed when
    asked); (records in plan order, how many were resumed)."""
    from flapopt.checkpoints import open_checkpoint
    from flapopt.console import say
    from flapopt.optimize.executors import PointContext, execute

    module, function = builder.rsplit(".", 1)
    context = PointContext(module, function, study, plan_key(study))
    checkpoint = None
    if study.execution.checkpoint is not None:
        checkpoint, message = open_checkpoint(study.execution.checkpoint,
                                              context.key, study.execution.resume,
                                              len(plan))
        if message:
            say(message)
    try:
        return execute(plan, context, executor, checkpoint, study.execution.retry_failed,
                       desc)
    finally:
        if checkpoint is not None:
            checkpoint.close()


def path_unit(path: str, device: Device, field: str) -> str | None:
    """The SI unit of a path that can be set per point: a drive setting or a numeric
    device parameter; None for another config entry (values taken as written)."""
    if path in DRIVE_UNITS:
        return DRIVE_UNITS[path][0]
    if path in device.parameters:
        return device.parameter_units.get(path, ("", ""))[0]
    if path.startswith("drive."):
        raise ConfigError(f"{field}: unknown drive setting {excerpt(path)}; expected one of "
                          f"{sorted(DRIVE_UNITS)}")
    return None


def point_path_unit(study, analysis: PointAnalysis, path: str, field: str) -> str | None:
    """The SI unit of a path a point's coordinates set (`path_unit`), checked against the
    inner analysis: a drive setting it takes, a path it does not choose itself (an
    optimum's design variable), or an entry of the device config; ConfigError naming
    `field` otherwise."""
    if path in analysis.designed_paths():
        raise ConfigError(f"{field}: {excerpt(path)} is chosen by the inner analysis at every "
                          "point (an inner optimize's design variable or tied to one, or a "
                          "drive setting tuned per device); vary another path, or take it "
                          "out of the design or the tuning")
    unit = path_unit(path, study.device, field)
    if path in DRIVE_UNITS and path not in analysis.drive_paths():
        taken = analysis.drive_paths()
        raise ConfigError(f"{field}: the inner analysis takes no {path} from a point; "
                          + (f"expected one of {taken}" if taken else
                             "it has no drive (vary a device path)"))
    if unit is None and not config_entry(study.device, path):
        raise ConfigError(f"{field}: {excerpt(path)} is not an entry of the device "
                          f"config of {study.device.config.name}")
    return unit


def config_entry(device: Device, path: str) -> bool:
    """Whether a dotted path names an entry of the device's config (given or defaulted),
    inside mappings all the way."""
    node: Any = device.config.model_dump()
    *parents, last = path.split(".")
    for part in parents:
        node = node.get(part) if isinstance(node, dict) else None
    return isinstance(node, dict) and last in node


def si_value(value: Value, unit: str, field: str) -> float:
    """A value of a path with its unit, in SI."""
    try:
        return to_si(value, unit, f"a value in {unit or 'no unit'}", f"1 {unit}".strip())
    except UnitError as err:
        raise ConfigError(f"{field}: {err}") from None


def device_point(study, field: str):
    """The function from a point's coordinates to (device, drive settings): drive.*
    coordinates go to the drive, the rest replace device config entries (a numeric
    parameter in SI, with its unit) and the device is validated again, so a design the
    schema refuses is a failed point with the schema's reason."""
    units = study.device.parameter_units

    def device_at(coords: dict[str, Any]) -> tuple[Device, dict[str, float]]:
        drive = {k: v for k, v in coords.items() if k in DRIVE_UNITS}
        overrides = {}
        for path, value in coords.items():
            if path in DRIVE_UNITS:
                continue
            if path in study.device.parameters:
                overrides[path] = exact_text(value, units.get(path, ("", ""))[0])
            else:
                overrides[path] = value
        if not overrides:
            return study.device, drive
        try:
            return study.device_with(overrides, f"{study.path}: {field}"), drive
        except ConfigError as err:
            raise ValueError(str(err).split(": ", 1)[-1]) from None

    return device_at
