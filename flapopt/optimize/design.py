"""Design variables: device parameters (by config path) or drive settings chosen by the
optimiser, with bounds and the transform to the scaled NLP variable.

A variable is named by its config path ('wing.pitch_hinge.thickness',
'transmission.crank_length') or by a drive setting ('drive.frequency', 'drive.ac',
'drive.dc'). Its NLP variable u is O(1): value = scale * u (linear) or value = scale * e^u
(log, for quantities spanning decades or entering as powers, e.g. thicknesses).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from flapopt.mathops import Scalar

DRIVE_VARIABLES = ("drive.frequency", "drive.dc", "drive.ac")


@dataclass(frozen=True)
class DesignVariable:
    """One design variable in SI units.

    Attributes:
        name: config path of a device parameter, or one of DRIVE_VARIABLES.
        lower, upper: bounds (SI).
        initial: starting value (SI), within the bounds.
        scale: SI value of one NLP unit (linear) or the reference of the log.
        log: optimise ln(value / scale) instead of value / scale.
        tied: further device parameters that take the same value (e.g. the thicknesses
            of hinges made by one exposure dose), so one variable sets them all.
    """

    name: str
    lower: float
    upper: float
    initial: float
    scale: float
    log: bool = False
    tied: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.lower <= self.initial <= self.upper:
            raise ValueError(f"{self.name}: initial value outside [lower, upper]")
        if self.log and self.lower <= 0:
            raise ValueError(f"{self.name}: a log variable needs a positive lower bound")
        if self.scale <= 0:
            raise ValueError(f"{self.name}: scale must be positive")
        if self.tied and self.is_drive:
            raise ValueError(f"{self.name}: a drive setting cannot be tied to parameters")

    @property
    def is_drive(self) -> bool:
        return self.name in DRIVE_VARIABLES

    @property
    def paths(self) -> tuple[str, ...]:
        """Every device parameter this variable sets (its own and the tied ones)."""
        return (self.name, *self.tied)

    def to_nlp(self, value: float) -> float:
        """NLP variable u of an SI value."""
        return math.log(value / self.scale) if self.log else value / self.scale

    def from_nlp(self, u: Scalar) -> Scalar:
        """SI value of an NLP variable (float or CasADi expression)."""
        if not self.log:
            return self.scale * u
        return self.scale * (math.exp(u) if isinstance(u, float | int) else ca.exp(u))

    def si_per_nlp_unit(self, value: float) -> float:
        """d value / d u at a value (for turning multipliers into SI sensitivities)."""
        return value if self.log else self.scale

    @property
    def nlp_bounds(self) -> tuple[float, float]:
        return self.to_nlp(self.lower), self.to_nlp(self.upper)


def parameter_values(variables: list[DesignVariable], values: dict[str, float]
                     ) -> dict[str, float]:
    """The device parameters a design sets, by path: each variable's value at its own
    path and at the paths tied to it; drive settings are not device parameters."""
    return {path: values[v.name] for v in variables if not v.is_drive and v.name in values
            for path in v.paths}
