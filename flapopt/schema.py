"""The building blocks of every config schema: the error types, the strict base model,
quantities with units (parsed to SI floats by `flapopt.units`), and what every device
file has besides its parts (name, environment, materials, payload).

Device kinds build their schemas from these (`flapopt.devices.<family>.schema`); problem
kinds build their settings from them."""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterator
from typing import Annotated

from annotated_types import GroupedMetadata
from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationInfo,
    WithJsonSchema,
)

from flapopt.components.materials import LIBRARY
from flapopt.units import UnitError, to_si


class ConfigError(ValueError):
    """Invalid input; the message names the file, the field and what was expected."""


#: the validation context key under which a quantity's bare number is its SI value (the
#: settings and device of a config.resolved.json, which flapopt writes in SI)
SI_VALUES = "si_values"


class UnitTag:
    """Annotation marker: the SI unit of a field, the unit it is usually written in, and
    (for the settings reference) what it is and an example of it with its unit."""

    def __init__(self, si_unit: str, display_unit: str, kind: str = "",
                 example: str = "") -> None:
        self.si_unit = si_unit
        self.display_unit = display_unit
        self.kind = kind
        self.example = example or f"1 {display_unit}"


class Quantity(UnitTag, GroupedMetadata):
    """The metadata of a quantity field, `Annotated[float, quantity(...)]`: pydantic expands
    it into the parse to SI (before the float check), the sign check (after) and the unit
    tag."""

    def __init__(self, si_unit: str, kind: str, example: str, positive: bool,
                 nonnegative: bool) -> None:
        super().__init__(si_unit, example.split(" ", 1)[1], kind, example)
        self.positive, self.nonnegative = positive, nonnegative

    def parse(self, value: object, info: ValidationInfo) -> float:
        """The value in SI; under the validation context `SI_VALUES` (a document written
        by flapopt in SI, such as config.resolved.json) a bare number is taken as SI."""
        if (isinstance(info.context, dict) and info.context.get(SI_VALUES)
                and isinstance(value, int | float) and not isinstance(value, bool)
                and math.isfinite(value)):
            return float(value)
        try:
            return to_si(value, self.si_unit, self.kind, self.example)
        except UnitError as err:
            raise ValueError(str(err)) from None

    def check_sign(self, value: float) -> float:
        what = self.kind.removeprefix('a ').removeprefix('an ')
        if self.positive and not value > 0:
            raise ValueError(f"expected a positive {what}")
        if self.nonnegative and not value >= 0:
            raise ValueError(f"expected a {what} of zero or more")
        return value

    def __iter__(self) -> Iterator[object]:
        yield BeforeValidator(self.parse)
        yield AfterValidator(self.check_sign)
        yield UnitTag(self.si_unit, self.display_unit, self.kind, self.example)
        # what a file holds, for `flapopt schema`: a string with a unit (a bare number is
        # refused for a quantity with a dimension, `flapopt.units.to_si`)
        yield WithJsonSchema({"type": "string",
                              "description": f"{self.kind} with its unit, e.g. "
                                             f"'{self.example}'"})


def quantity(si_unit: str, kind: str, example: str, positive: bool = False,
             nonnegative: bool = False) -> Quantity:
    return Quantity(si_unit, kind, example, positive, nonnegative)


Length = Annotated[float, quantity("m", "a length", "24.7 um", positive=True)]
Offset = Annotated[float, quantity("m", "a length", "-0.21 mm")]
Angle = Annotated[float, quantity("rad", "an angle", "2.5 deg")]
Mass = Annotated[float, quantity("kg", "a mass", "81.69 mg", positive=True)]
MassOrZero = Annotated[float, quantity("kg", "a mass", "0 mg", nonnegative=True)]
LengthOrZero = Annotated[float, quantity("m", "a length", "0 mm", nonnegative=True)]
Inertia = Annotated[float, quantity("kg*m^2", "a moment of inertia", "1738.17 mg*mm^2",
                                    positive=True)]
ProductOfInertia = Annotated[float, quantity("kg*m^2", "a product of inertia", "-461.07 mg*mm^2")]
Modulus = Annotated[float, quantity("Pa", "a Young's modulus", "2.8 GPa", positive=True)]
Strength = Annotated[float, quantity("Pa", "a yield strength", "86 MPa", positive=True)]
Density = Annotated[float, quantity("kg/m^3", "a density", "1190 kg/m^3", positive=True)]
Acceleration = Annotated[float, quantity("m/s^2", "an acceleration", "9.81 m/s^2", positive=True)]
PiezoCoefficient = Annotated[float, quantity("m/V", "a piezoelectric coefficient", "-274 pm/V")]
FieldCoefficient = Annotated[float, quantity("m^3/V^3", "a field coefficient of d31",
                                             "4.5e-22 m^3/V^3")]
LinearStiffness = Annotated[float, quantity("N/m", "a linear stiffness", "17.5 N/mm",
                                            positive=True)]
LinearDamping = Annotated[float, quantity("N*s/m", "a linear damping", "0 N*s/m")]
RotaryDamping = Annotated[float, quantity("N*m*s/rad", "a rotational damping", "10.02 mN*um*s")]
Voltage = Annotated[float, quantity("V", "a voltage", "150 V", positive=True)]
ElectricField = Annotated[float, quantity("V/m", "an electric field", "0.25 V/um", positive=True)]
ArealDensity = Annotated[float, quantity("kg/m^2", "a mass per area", "0.34 mg/mm^2",
                                         nonnegative=True)]
MassPerLoad = Annotated[float, quantity("kg/N", "a mass per load", "0.17 mg/mN", nonnegative=True)]
Load = Annotated[float, quantity("N", "a force", "110 mN", positive=True)]
Duration = Annotated[float, quantity("s", "a duration", "60 s", positive=True)]
Force = Annotated[float, quantity("N", "a force", "100 uN", positive=True)]
PositiveAngle = Annotated[float, quantity("rad", "an angle", "60 deg", positive=True)]
Fraction = Annotated[float, Field(ge=0.0, le=1.0)]
def distinct(items: list) -> list:
    """An after-validator of a list: no item twice."""
    repeated = [item for k, item in enumerate(items) if item in items[:k]]
    if repeated:
        raise ValueError(f"{repeated[0]!r} appears twice")
    return items


#: a list of names (outputs, parameters) in which none appears twice
Names = Annotated[list[str], AfterValidator(distinct)]
#: the seed of a random design: what numpy's and SALib's generators accept (0 to 2^32 - 1)
Seed = Annotated[int, Field(ge=0, le=2**32 - 1)]
PositiveNumber = Annotated[float, Field(gt=0.0)]
#: a safety factor on a strength or a limit (1: none)
SafetyFactor = Annotated[float, Field(ge=1.0)]


class StrictModel(BaseModel):
    """Base of every schema: unknown keys are errors, values are frozen, a float is
    finite (NaN and infinity are refused), and values are taken as their YAML type
    (strict): `true` is not the count 1, `2.5` not an integer, `'3'` not a number. A
    field's docstring (the string after it) is its description (settings reference,
    JSON schema)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True,
                              use_attribute_docstrings=True)


class MaterialOverride(StrictModel):
    """Replaces the library values of one material (Table 3.2.1 / 3.4.1; the electrical
    data of a piezoceramic)."""

    youngs_modulus: Modulus | None = None
    density: Density | None = None
    yield_strength: Strength | None = None
    relative_permittivity: PositiveNumber | None = None
    """Relative permittivity eps_33^T / eps_0 of a piezoceramic: sets the capacitance of its
    layers, hence the drive's reactive power and dielectric loss."""
    loss_tangent: Annotated[float, Field(ge=0.0, lt=1.0)] | None = None
    """Dielectric loss tangent tan(delta) of a piezoceramic: the fraction of the reactive
    power of its drive lost as heat in the dielectric."""
    coercive_field: ElectricField | None = None
    max_field_along_poling: ElectricField | None = None
    against_poling_fraction: Annotated[float, Field(gt=0.0, le=1.0)] | None = None
    """The fraction of the coercive field allowed against the poling direction of a
    piezoceramic: the largest field against poling is this times `coercive_field`."""


class FieldError(ValueError):
    """Raised inside validators to report a specific field path."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field


class Environment(StrictModel):
    air_density: Density = 1.28
    gravity: Acceleration = 9.81


class DeviceBase(StrictModel):
    """What every device file has besides its parts: name, environment, material
    overrides, payload."""

    name: str
    """The device's name, shown in the names of its models and in study summaries."""
    description: str = ""
    """A line about the device, printed by `flapopt show`."""
    environment: Environment = Environment()
    """The density of the air of analyses in air, and the gravity of the device's weight."""
    materials: dict[str, MaterialOverride] = {}
    """Library values replaced, by material name; each name must be a material that a part
    of this device uses."""
    payload_mass: MassOrZero = 0.0

    def check_materials(self, used: dict[str, str]) -> None:
        """Every material a field names (field path -> name) is in the library or
        overridden in `materials:`, and every override names a material in use (a
        misspelt override would otherwise change nothing)."""
        known = set(LIBRARY) | set(self.materials)
        for field, name in used.items():
            if name not in known:
                raise FieldError(field, f"unknown material {name!r}; known: {sorted(known)}")
        for name in self.materials:
            if name not in used.values():
                close = difflib.get_close_matches(name, sorted(set(used.values())), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise FieldError(f"materials.{name}", "overrides a material that no part of "
                                 f"this device uses (it uses {sorted(set(used.values()))})"
                                 f"{hint}")
