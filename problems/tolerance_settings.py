"""The schema of fabrication tolerances, shared by the tolerance kind and the robust
design of the optimize kind: one tolerance (`ToleranceSetting`) and a correlation group
(`CorrelationSetting`)."""

from __future__ import annotations

from typing import Annotated, Literal

from flapopt.problems.point_coordinates import Value
from flapopt.problems.tolerance_draws import matrix_problem
from pydantic import Field, model_validator

from flapopt.schema import FieldError, StrictModel


class ToleranceSetting(StrictModel):
    """A tolerance of one `path`, or one draw applied to several `paths` (the hinges of
    one exposure dose: one film, one thickness error); `name` (default: the path, or the
    paths joined by '+') names it in correlations and in the Sobol and Morris indices."""

    path: str | None = None
    paths: Annotated[list[str], Field(min_length=2, max_length=40)] | None = None
    name: str | None = None
    distribution: Literal["normal", "uniform"] = "normal"
    """The spread of the draw about the device's value: `normal`, with standard deviation `sigma`,
    or `uniform`, within +- `half_width`."""
    sigma: Value | None = None
    """Standard deviation of a `normal` tolerance: a quantity with the parameter's unit, or a
    percentage of the nominal value ('5 %')."""
    half_width: Value | None = None
    """Half-width of a `uniform` tolerance: a quantity with the parameter's unit, or a percentage of
    the nominal value ('5 %')."""
    why: str = ""
    """Where the tolerance comes from (e.g. 'photolithography'), recorded with it in the summary."""

    @model_validator(mode="after")
    def _width(self) -> ToleranceSetting:
        if (self.path is None) == (self.paths is None):
            raise ValueError("expected `path` or `paths` (one draw applied to several), "
                             "not both" if self.path else "expected `path` or `paths`")
        needed = "sigma" if self.distribution == "normal" else "half_width"
        other = "half_width" if needed == "sigma" else "sigma"
        if getattr(self, needed) is None:
            raise ValueError(f"a {self.distribution} tolerance needs `{needed}`")
        if getattr(self, other) is not None:
            raise ValueError(f"a {self.distribution} tolerance takes `{needed}`, not `{other}`")
        return self

    @property
    def targets(self) -> list[str]:
        """The paths the tolerance's draw sets."""
        return [self.path] if self.path is not None else list(self.paths or [])

    @property
    def label(self) -> str:
        return self.name or "+".join(self.targets)


class CorrelationSetting(StrictModel):
    """Normal tolerances (by name) whose draws are correlated, with their correlation
    matrix (symmetric, unit diagonal, positive semi-definite); `name` (default: the names
    joined by ' & ') names the group, one factor of the Sobol and Morris indices."""

    tolerances: Annotated[list[str], Field(min_length=2, max_length=40)]
    """The correlated tolerances, by name, each a `normal` one."""
    matrix: list[list[float]]
    """Their correlation matrix, in the order of `tolerances`: symmetric, with a unit diagonal,
    positive semi-definite."""
    name: str | None = None
    why: str = ""
    """Why the draws are correlated (e.g. 'one mask exposure'), a note for the reader; the analysis
    does not use it."""

    @model_validator(mode="after")
    def _a_correlation_matrix(self) -> CorrelationSetting:
        problem = matrix_problem(self.matrix, len(self.tolerances))
        if problem:
            raise FieldError("matrix", problem)
        return self

    @property
    def label(self) -> str:
        return self.name or " & ".join(self.tolerances)
