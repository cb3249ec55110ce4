"""The inner analysis of a sweep, sensitivity or tolerance study: any problem kind that
can evaluate one design point (`registry.POINT_KINDS`), with that kind's own settings."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Annotated, Any

from flapopt.problems import orbit_point
from flapopt.problems.registry import KINDS, POINT_KINDS
from flapopt.problems.tuned_point import TunedOrbitPoint
from pydantic import Field

from flapopt.config import validate
from flapopt.device import Device
from flapopt.optimize.sweep import PointAnalysis, PointOutcome
from flapopt.schema import ConfigError, StrictModel
from flapopt.units import excerpt


class InnerAnalysis(StrictModel):
    """`problem:` one of POINT_KINDS and its `settings:` as in a study of that kind."""

    problem: str
    """The problem kind evaluated at every point: `describing`, `freqresp`, `kinematics`,
    `optimize`, `periodic` or `static`."""
    settings: dict[str, Any] = {}
    """The settings of that kind, as in a study of it (without those that describe more than one
    point)."""


Analyses = InnerAnalysis | Annotated[list[InnerAnalysis], Field(min_length=1, max_length=8)]
"""`analysis:` one inner analysis, or a list evaluated side by side at every point."""


def inner_study(study, analysis: InnerAnalysis, field: str):
    """The study of the inner analysis (same device and path), its settings validated by
    its kind and checked against the device; errors name `field`."""
    if analysis.problem not in POINT_KINDS:
        raise ConfigError(f"{study.path}: {field}.problem: {excerpt(analysis.problem)} cannot "
                          f"be evaluated point by point; expected one of {sorted(POINT_KINDS)}")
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
    kind = POINT_KINDS[inner.problem]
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
    if not any(isinstance(p, orbit_point.OrbitPoint) for p in points):
        raise ConfigError(f"{study.path}: {field}: tunes the drive of a periodic analysis; "
                          "the study has none")
    return [TunedOrbitPoint(p, tune, study, field) if isinstance(p, orbit_point.OrbitPoint)
            else p for p in points]


