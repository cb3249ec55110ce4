"""The settings of a periodic study (`problem: periodic`, and the `periodic:` block of a
freqresp study): drives, frequency or frequency range, continuation, mesh, Floquet
method, variants of the device and quoted reference values."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from flapopt.problems.execution import ExecutorSetting
from flapopt.problems.mesh_settings import MeshSettings
from flapopt.problems.settings import (
    DriveSetting,
    Frequency,
    FrequencyRange,
    ModelOptions,
    refuse_old_transmission_key,
)
from pydantic import Field, ValidationInfo, field_validator, model_validator

from flapopt.analysis.periodic import CLOSURE_TOLERANCE
from flapopt.models.common import Kinematics
from flapopt.schema import FieldError, StrictModel


class Variant(StrictModel):
    """A what-if of the study's device: config values replaced by dotted path (with units,
    as in the device file; a value may be a whole mapping) and, optionally, another
    kinematics. The study sweeps it with the same drives and reports its lift
    peak next to the device's own."""

    description: str = ""
    """What the variant is, printed when it is swept and kept in the summary."""
    device: dict[str, Any] = {}
    """Device values replaced, by dotted path (e.g. `wing.pitch_hinge.width: 2 mm`)."""
    kinematics: Kinematics | None = None
    """The variant's transmission kinematics, instead of the study's `kinematics`."""
    _renamed = model_validator(mode="before")(refuse_old_transmission_key)


#: headline numbers a study may compare with quoted values (`reference:`)
REFERENCE_KEYS = ("peak_mean_lift_uN", "peak_frequency_hz", "flap_resonance_hz",
                  "lift_to_weight")


class Settings(ModelOptions):
    """`continuation: arclength` follows folds (points are where the continuation
    stepped, at most one grid spacing apart in frequency, at most `max_points` orbits per
    drive: by default ORBITS_PER_GRID_POINT per grid point); `natural` solves exactly at
    the grid frequencies, each warm-started from the last converged point. Every orbit is
    re-integrated in time over one period (a single `frequency: 37 Hz` solves the one
    orbit of each drive there, from the linear steady state with a homotopy in the AC
    amplitude if needed, and traces it); one whose closure error (|z(T) - z(0)| over the
    largest swing of a scaled state) exceeds `closure_tolerance` is not converged. `variants`
    name what-ifs of the device (see `Variant`); `reference` gives quoted values of the
    headline numbers (e.g. from the dissertation), which the summary sets beside the
    model's."""

    drives: Annotated[list[DriveSetting], Field(min_length=1, max_length=100)]
    """The drives swept, each over the frequency or frequency range."""
    frequency: FrequencyRange | Frequency
    continuation: Literal["arclength", "natural"] = "arclength"
    max_points: Annotated[int, Field(ge=2, le=100_000)] | None = None
    mesh: MeshSettings = MeshSettings()
    """The collocation mesh of every orbit."""
    floquet: Literal["collocation", "variational"] = "collocation"
    """How the Floquet multipliers (an orbit's stability) are found: `collocation`, from the
    monodromy matrix of the collocation equations, or `variational`, by integrating the variational
    equations over one period."""
    tolerance: Annotated[float, Field(gt=0, lt=1e-3)] = 1e-10
    """Newton tolerance on an orbit's scaled residual (infinity norm)."""
    closure_tolerance: Annotated[float, Field(gt=0, lt=1.0)] = CLOSURE_TOLERANCE
    trace_frequency: Frequency | None = None
    variants: dict[str, Variant] = {}
    executor: ExecutorSetting = ExecutorSetting()
    """Where the drives' branches run (one task per drive)."""
    reference: dict[Literal[REFERENCE_KEYS], float] = {}  # type: ignore[valid-type]

    @field_validator("trace_frequency")
    @classmethod
    def _trace_in_range(cls, f: float | None, info: ValidationInfo) -> float | None:
        span = info.data.get("frequency")
        if f is not None and isinstance(span, float):
            raise ValueError("a trace is for a frequency range; a single frequency's orbit "
                             "is traced anyway")
        if f is not None and span is not None and not span.start <= f <= span.stop:
            raise ValueError("expected a frequency within frequency.start..frequency.stop")
        return f

    @model_validator(mode="after")
    def _continuation_options(self) -> Settings:
        """`continuation` and `max_points` are for a frequency range, `max_points` for
        arclength continuation (natural continuation solves at the grid frequencies)."""
        given = self.model_fields_set
        for name in ("continuation", "max_points"):
            if name in given and isinstance(self.frequency, float):
                raise FieldError(name, "for a frequency range; a single frequency's orbit "
                                 "is solved there")
        if "max_points" in given and self.continuation != "arclength":
            raise FieldError("max_points", "bounds arclength continuation; natural "
                             "continuation solves at the grid frequencies")
        return self
