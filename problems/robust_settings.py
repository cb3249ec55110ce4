"""The schema of the optimize kind's `robust:` block (robust design under fabrication
tolerances, `robust`): the tolerances as a tolerance study gives them, the method, the
confidence of each limit and the independent Monte-Carlo verification."""

from __future__ import annotations

from typing import Annotated, Literal

from flapopt.problems.settings import TunedDriveSetting
from flapopt.problems.tolerance_settings import CorrelationSetting, ToleranceSetting
from pydantic import Field, model_validator

from flapopt.optimize.design import DRIVE_VARIABLES
from flapopt.schema import FieldError, Seed, StrictModel

#: the least number of verification devices (the issue's independent Monte-Carlo)
MIN_DEVICES = 1000
#: the binomial interval of a yield: its level and method
INTERVAL_LEVEL, INTERVAL_METHOD = 0.95, "wilson"

Confidence = Annotated[float, Field(gt=0.5, lt=1.0)]


class VerifySetting(StrictModel):
    """The independent Monte-Carlo: `devices` (at least MIN_DEVICES; fewer only with
    `allow_fewer`, for tests and quick looks, and the summary says so) drawn with `seed`;
    with `tune` each device's drive settings named are tuned within their bounds by its
    own drive NLP under the study's limits and objective (`tuned_point`) before its
    limits are checked."""

    devices: Annotated[int, Field(ge=2, le=100_000)] = MIN_DEVICES
    """Devices of the verification, drawn from the tolerances; the yields and their intervals are
    over them."""
    seed: Seed = 1
    """Seed of the verification draws: the same seed gives the same devices."""
    allow_fewer: bool = False
    """Permit fewer than the least number of devices (for tests and quick looks); the summary says
    so."""
    tune: Annotated[list[TunedDriveSetting], Field(min_length=1, max_length=3)] | None = None
    """The drive settings each verification device tunes for itself, within their bounds, before its
    limits are checked; none to keep the design's drive."""

    @model_validator(mode="after")
    def _enough(self) -> VerifySetting:
        if self.devices < MIN_DEVICES and not self.allow_fewer:
            raise FieldError("devices", f"expected at least {MIN_DEVICES} devices (a yield "
                             "of fewer has a wide interval); `allow_fewer: true` permits "
                             f"fewer, got {self.devices}")
        return self


class ScenarioSetting(StrictModel):
    """The scenarios of `method: scenarios`: `devices` K drawn by `sampling` — a
    scrambled Sobol' draw (`seed`; K a power of two) or the 2m + 1 `sigma_points` (the
    nominal and +- k sigma along each of the m variates' covariance factor, k from the
    confidence; `devices` not given)."""

    sampling: Literal["sobol", "sigma_points"] = "sobol"
    devices: Annotated[int, Field(ge=2, le=256)] | None = None
    seed: Seed = 0

    @model_validator(mode="after")
    def _count(self) -> ScenarioSetting:
        if self.sampling == "sigma_points":
            if self.devices is not None:
                raise FieldError("devices", "sigma points are 2m + 1 for m tolerances; "
                                 "give devices only with sampling: sobol")
        elif self.devices is None:
            raise FieldError("devices", "expected the number of Sobol' scenarios (a power "
                             "of two, e.g. 8)")
        elif self.devices & (self.devices - 1):
            raise FieldError("devices", f"expected a power of two (the balance of Sobol' "
                             f"points needs one), got {self.devices}")
        return self


class RobustSetting(StrictModel):
    """`tolerances` and `correlations` as in a tolerance study; `method`; `confidence` of
    each limit (one value, or by limit group with `default`; for the sigma points their
    k); `objective` nominal (the objective at the design's nominal device; the scenario
    mean for method scenarios) or, for method backoff, mean_minus_sigma (f - lambda
    sigma_f to first order, lambda `sigma_weight`, 1 unless given; `optimize.backoff`);
    the back-off iteration's `max_iterations`, `change` and `relaxation` (the fraction of
    each step to k sigma a solve takes, 1 the plain iteration; `optimize.backoff`); the
    `scenarios`;
    `recourse` (method scenarios: the designed drive settings each scenario tunes for
    itself, its own copy of the design variable within its bounds); `verify`."""

    tolerances: Annotated[list[ToleranceSetting], Field(min_length=1, max_length=40)]
    correlations: list[CorrelationSetting] = []
    method: Literal["backoff", "scenarios"] = "backoff"
    confidence: Confidence | dict[str, Confidence] = 0.9
    objective: Literal["nominal", "mean_minus_sigma"] = "nominal"
    sigma_weight: Annotated[float, Field(gt=0, le=10)] | None = None
    max_iterations: Annotated[int, Field(ge=1, le=50)] = 10
    change: Annotated[float, Field(gt=0, lt=1)] = 0.01
    relaxation: Annotated[float, Field(gt=0, le=1)] = 1.0
    verify: VerifySetting = VerifySetting()
    scenarios: ScenarioSetting | None = None
    recourse: Annotated[list[Literal[DRIVE_VARIABLES]],  # type: ignore[valid-type]
                        Field(max_length=3)] = []

    @model_validator(mode="after")
    def _available(self) -> RobustSetting:
        if self.method == "scenarios":
            if self.scenarios is None:
                raise FieldError("scenarios", "method: scenarios needs `scenarios: "
                                 "{sampling: sobol, devices: K}` or `{sampling: "
                                 "sigma_points}`")
            if isinstance(self.confidence, dict):
                raise FieldError("confidence", "the scenarios hold every limit in every "
                                 "scenario; a confidence per limit is for method: backoff")
        elif self.scenarios is not None:
            raise FieldError("scenarios", "belongs to method: scenarios")
        elif self.recourse:
            raise FieldError("recourse", "a scenario's own tuned drive belongs to method: "
                             "scenarios (the back-off holds the design's drive)")
        if len(set(self.recourse)) < len(self.recourse):
            raise FieldError("recourse", f"a drive setting named twice: {self.recourse}")
        if self.objective == "mean_minus_sigma" and self.method != "backoff":
            raise FieldError("objective", "mean_minus_sigma is of method: backoff (the "
                             "scenarios' objective is their mean); use nominal")
        if self.sigma_weight is not None and self.objective != "mean_minus_sigma":
            raise FieldError("sigma_weight", "the lambda of objective: mean_minus_sigma; "
                             f"the objective is {self.objective}")
        if isinstance(self.confidence, dict) and not self.confidence:
            raise FieldError("confidence", "expected a confidence or a mapping of limit "
                             "groups to confidences")
        return self
