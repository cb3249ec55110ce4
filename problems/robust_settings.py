"""The schema of the optimize kind's `robust:` block (robust design under fabrication
tolerances, `robust`): the tolerances as a tolerance study gives them, the method, the
confidence of each limit and the independent Monte-Carlo verification."""

from __future__ import annotations

from typing import Annotated, Literal

from flapopt.problems.tolerance_settings import CorrelationSetting, ToleranceSetting
from pydantic import Field, model_validator

from flapopt.schema import FieldError, Seed, StrictModel

#: the least number of verification devices (the issue's independent Monte-Carlo)
MIN_DEVICES = 1000
#: the binomial interval of a yield: its level and method
INTERVAL_LEVEL, INTERVAL_METHOD = 0.95, "wilson"

Confidence = Annotated[float, Field(gt=0.5, lt=1.0)]


class VerifySetting(StrictModel):
    """The independent Monte-Carlo: `devices` (at least MIN_DEVICES; fewer only with
    `allow_fewer`, for tests and quick looks, and the summary says so) drawn with `seed`."""

    devices: Annotated[int, Field(ge=2, le=100_000)] = MIN_DEVICES
    seed: Seed = 1
    allow_fewer: bool = False

    @model_validator(mode="after")
    def _enough(self) -> VerifySetting:
        if self.devices < MIN_DEVICES and not self.allow_fewer:
            raise FieldError("devices", f"expected at least {MIN_DEVICES} devices (a yield "
                             "of fewer has a wide interval); `allow_fewer: true` permits "
                             f"fewer, got {self.devices}")
        return self


class RobustSetting(StrictModel):
    """`tolerances` and `correlations` as in a tolerance study; `method`; `confidence` of
    each limit (one value, or by limit group with `default`); `objective` nominal (the
    objective at the design's nominal device); the iteration's `max_iterations` and
    `change`; `verify`."""

    tolerances: Annotated[list[ToleranceSetting], Field(min_length=1, max_length=40)]
    correlations: list[CorrelationSetting] = []
    method: Literal["backoff", "scenarios"] = "backoff"
    confidence: Confidence | dict[str, Confidence] = 0.9
    objective: Literal["nominal", "mean_minus_sigma"] = "nominal"
    max_iterations: Annotated[int, Field(ge=1, le=50)] = 10
    change: Annotated[float, Field(gt=0, lt=1)] = 0.01
    verify: VerifySetting = VerifySetting()

    @model_validator(mode="after")
    def _available(self) -> RobustSetting:
        if self.method == "scenarios":
            raise FieldError("method", "the scenario NLP of robust design is not built yet; "
                             "use method: backoff")
        if self.objective == "mean_minus_sigma":
            raise FieldError("objective", "mean_minus_sigma is not built yet; use nominal")
        if isinstance(self.confidence, dict) and not self.confidence:
            raise FieldError("confidence", "expected a confidence or a mapping of limit "
                             "groups to confidences")
        return self
