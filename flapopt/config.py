"""Device configurations: YAML with units, validated into SI floats.

A device file describes the parts of one device (actuator, transmission, flexures, wing,
aerodynamics, damping). Every dimensional value carries its unit as a string; values are
converted to SI on load. Anything wrong (a missing or wrong unit, a non-positive length,
an unknown key, a YAML syntax error, a mechanism that cannot assemble) raises one
:class:`ConfigError` that names the field and what was expected.
"""

from __future__ import annotations

import copy
import difflib
import functools
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    model_validator,
)

from flapopt.components import slider_rocker
from flapopt.components.materials import LIBRARY
from flapopt.units import UnitError, to_si
from flapopt.yaml_input import YamlInputError, read_yaml_mapping


class ConfigError(ValueError):
    """Invalid input; the message names the file, the field and what was expected."""


class UnitTag:
    """Annotation marker: the SI unit of a field and the unit it is usually written in."""

    def __init__(self, si_unit: str, display_unit: str) -> None:
        self.si_unit = si_unit
        self.display_unit = display_unit


def quantity(si_unit: str, kind: str, example: str, positive: bool = False) -> Any:
    def parse(value: object) -> float:
        try:
            return to_si(value, si_unit, kind, example)
        except UnitError as err:
            raise ValueError(str(err)) from None

    def check_positive(value: float) -> float:
        if positive and not value > 0:
            raise ValueError(f"expected a positive {kind.removeprefix('a ').removeprefix('an ')}")
        return value

    display_unit = example.split(" ", 1)[1]
    return Annotated[
        float,
        BeforeValidator(parse),
        AfterValidator(check_positive),
        UnitTag(si_unit, display_unit),
    ]


Length = quantity("m", "a length", "24.7 um", positive=True)
Offset = quantity("m", "a length", "-0.21 mm")
Angle = quantity("rad", "an angle", "2.5 deg")
Mass = quantity("kg", "a mass", "81.69 mg", positive=True)
MassOrZero = quantity("kg", "a mass", "0 mg")
Inertia = quantity("kg*m^2", "a moment of inertia", "1738.17 mg*mm^2", positive=True)
ProductOfInertia = quantity("kg*m^2", "a product of inertia", "-461.07 mg*mm^2")
Modulus = quantity("Pa", "a Young's modulus", "2.8 GPa", positive=True)
Strength = quantity("Pa", "a yield strength", "86 MPa", positive=True)
Density = quantity("kg/m^3", "a density", "1190 kg/m^3", positive=True)
Acceleration = quantity("m/s^2", "an acceleration", "9.81 m/s^2", positive=True)
PiezoCoefficient = quantity("m/V", "a piezoelectric coefficient", "-274 pm/V")
FieldCoefficient = quantity("m^3/V^3", "a field coefficient of d31", "4.5e-22 m^3/V^3")
LinearStiffness = quantity("N/m", "a linear stiffness", "17.5 N/mm", positive=True)
LinearDamping = quantity("N*s/m", "a linear damping", "0 N*s/m")
RotaryDamping = quantity("N*m*s/rad", "a rotational damping", "10.02 mN*um*s")
Voltage = quantity("V", "a voltage", "150 V", positive=True)
Fraction = Annotated[float, Field(ge=0.0, le=1.0)]
PositiveNumber = Annotated[float, Field(gt=0.0)]


class StrictModel(BaseModel):
    """Base of every schema: unknown keys are errors, values are frozen, and a float is
    finite (NaN and infinity are refused)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class MaterialOverride(StrictModel):
    """Replaces the library values of one material (Table 3.2.1 / 3.4.1)."""

    youngs_modulus: Modulus | None = None
    density: Density | None = None
    yield_strength: Strength | None = None


class FlexureModel(StrictModel):
    """Pseudo-rigid-body constants (Tables 3.4.2, 4.3.1)."""

    characteristic_radius_factor: Fraction = 0.8517
    stiffness_coefficient: PositiveNumber = 2.6762


class Flexure(StrictModel):
    """A flexure hinge: length L_f (bending direction), thickness t_f, width w_f."""

    length: Length
    thickness: Length
    width: Length
    material: str = "SUEX"


class Flexures(StrictModel):
    """The three hinges of the slider-rocker: O (wing), A (rocker-coupler), B (slider)."""

    O: Flexure  # noqa: E741 - the hinge is called O in the dissertation
    A: Flexure
    B: Flexure


class Actuator(StrictModel):
    """PZT bimorph with centre shim (Table 3.4.1), clamped at its base."""

    piezo_material: str = "PZT-5H"
    shim_material: str = "shim"
    piezo_thickness: Length
    shim_thickness: Length
    width: Length
    free_length: Length
    mass: Mass
    d31: PiezoCoefficient
    d31_field_coefficient: FieldCoefficient = 0.0
    damping: LinearDamping = 0.0
    rated_voltage: Voltage | None = None


class Transmission(StrictModel):
    """Offset slider-rocker (Fig. 3.3.1 / 4.2.1).

    reference 'operating': the actuator and all flexures are unstrained at the initial flap
    angle phi_0 (the LF1203 reading of Sec. 4.2.1; reproduces x_ref = 53.40 um).
    `linearisation_angle` (reference 'operating' only, used by the linearised transmission
    of (4.16)): the flap angle at which the flap stiffness k_phi and the amplification a are
    evaluated, with the mechanism unstrained there; by default the initial angle phi_0.
    It expresses a device whose rest angle phi_0 differs from the angle its transmission
    was characterised at (e.g. the redesign of Sec. 4.4 without recomputing k_phi and a).
    reference 'flat': the reference positions of Table 3.4.2 (LF07): flexures relaxed with
    the links flat (phi_ref = 0, theta_A,ref = 0, theta_B,ref = pi), the coupler relaxed
    at r3,ref = r3 of (4.5), x measured from the toggle position r1_0 of (4.3), and the
    actuator undeformed at `actuator_reference_position` (x_ref = 98 um).
    """

    coupler_link_length: Length
    crank_length: Length
    vertical_offset: Length
    mass: MassOrZero = 0.0
    coupler_stiffness: LinearStiffness | None = None
    reference: Literal["operating", "flat"] = "operating"
    initial_flap_angle: Angle | None = None
    linearisation_angle: Angle | None = None
    actuator_reference_position: Offset | None = None

    @model_validator(mode="after")
    def _reference_inputs(self) -> Transmission:
        if self.reference == "operating" and self.initial_flap_angle is None:
            raise ValueError("reference 'operating' needs initial_flap_angle, e.g. '2.5 deg'")
        if self.reference == "flat" and self.actuator_reference_position is None:
            raise ValueError("reference 'flat' needs actuator_reference_position, e.g. '98 um'")
        if self.reference == "flat" and self.linearisation_angle is not None:
            raise ValueError("linearisation_angle needs reference 'operating'")
        return self


class TablePlanform(StrictModel):
    """Chord c(r) and leading-edge offset y_LE(r) at stations r from the wing root O'."""

    kind: Literal["table"]
    radius: list[Offset]
    chord: list[Length]
    leading_edge: list[Offset]

    @model_validator(mode="after")
    def _consistent(self) -> TablePlanform:
        n = len(self.radius)
        if n < 2 or len(self.chord) != n or len(self.leading_edge) != n:
            raise ValueError("radius, chord and leading_edge need the same length (>= 2)")
        steps = zip(self.radius, self.radius[1:], strict=False)
        if self.radius[0] != 0.0 or any(b <= a for a, b in steps):
            raise ValueError("radius must start at 0 and increase")
        return self


class RectangularPlanform(StrictModel):
    """Rectangle of span R and mean chord c_bar (Sec. 5.1.2)."""

    kind: Literal["rectangle"]
    span: Length
    mean_chord: Length


class GivenWingMass(StrictModel):
    """Mass and inertias of the wing as measured or from CAD (Table 4.3.4)."""

    kind: Literal["given"]
    mass: Mass
    inertia_yy: Inertia
    inertia_xy: ProductOfInertia = 0.0
    inertia_xx: Inertia | None = None


class LayeredWingMass(StrictModel):
    """Wing mass from a membrane and veins of given thickness over the planform."""

    kind: Literal["layers"]
    membrane_thickness: Length
    vein_thickness: Length
    vein_area_fraction: Fraction
    membrane_material: str = "SUEX"
    vein_material: str = "SUEX"


class GivenAddedInertia(StrictModel):
    """Added (apparent-mass) inertias as tabulated (Table 3.4.2 / 4.3.4)."""

    inertia_yy: Inertia
    inertia_xy: ProductOfInertia = 0.0
    inertia_xx: Inertia | None = None


class Spar(StrictModel):
    """The wing spar: mass, inertia about the flap axis and its added inertia."""

    mass: MassOrZero = 0.0
    inertia_yy: Inertia
    added_inertia_yy: Inertia | None = None


class Wing(StrictModel):
    """Wing, its spar and its pitch hinge (Fig. 4.2.2)."""

    planform: TablePlanform | RectangularPlanform | None = Field(None, discriminator="kind")
    root_offset_x: Offset = 0.0
    root_offset_y: Offset = 0.0
    mass_properties: GivenWingMass | LayeredWingMass = Field(discriminator="kind")
    added_inertia: GivenAddedInertia | Literal["computed"] = "computed"
    pitch_hinge: Flexure | None = None
    spar: Spar | None = None

    @model_validator(mode="after")
    def _planform_needed(self) -> Wing:
        if self.planform is None and self.added_inertia == "computed":
            raise ValueError("added_inertia: 'computed' needs a planform")
        if self.planform is None and isinstance(self.mass_properties, LayeredWingMass):
            raise ValueError("mass_properties of kind 'layers' needs a planform")
        return self


class Aerodynamics(StrictModel):
    """Quasi-steady coefficients (Table 4.3.1)."""

    normal_force_model: Literal["sine", "full"] = "sine"
    normal_force_coefficient: PositiveNumber = 3.4
    rotational_damping_coefficient: PositiveNumber = 5.0


class EnvironmentDamping(StrictModel):
    """Linear viscous damping of one coordinate, for its two uses (models.common.AirModel):

    - `vacuum`: the damping measured in vacuum (structural). It is the damping of every
      analysis in vacuum and of every analysis in air with the quasi-steady aerodynamic
      forces, which supply the aerodynamic damping themselves (Sec. 4.3.1, (B.6));
    - `tuned_air`: the damping tuned to the measured air frequency response of the
      linear model (Table 4.3.4's 'air' column; c_O,f + c_O,air of (3.4)). It contains a
      linearised aerodynamic damping, so it is used only with the aerodynamic forces off
      (air_model: tuned_damping), never added to them.
    """

    vacuum: RotaryDamping
    tuned_air: RotaryDamping | None = None

    @model_validator(mode="before")
    @classmethod
    def _renamed_air(cls, data: Any) -> Any:
        if isinstance(data, dict) and "air" in data:
            raise ValueError("'air' is now 'tuned_air': the damping tuned for the linear air "
                             "model, used only without the aerodynamic forces (the "
                             "quasi-steady model in air takes the vacuum damping)")
        return data


class Damping(StrictModel):
    flap: EnvironmentDamping
    pitch: EnvironmentDamping | None = None


class Environment(StrictModel):
    air_density: Density = 1.28
    gravity: Acceleration = 9.81


class DeviceBase(StrictModel):
    """What every device file has besides its parts: name, environment, material
    overrides, payload."""

    name: str
    description: str = ""
    environment: Environment = Environment()
    materials: dict[str, MaterialOverride] = {}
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


class DeviceConfig(DeviceBase):
    """A LionFly-type device: bimorph, slider-rocker, wing on a pitch hinge."""

    model: Literal["slider_rocker", "flap_pitch"]
    flexure_model: FlexureModel = FlexureModel()
    actuator: Actuator
    transmission: Transmission
    flexures: Flexures
    wing: Wing
    aerodynamics: Aerodynamics = Aerodynamics()
    damping: Damping

    @model_validator(mode="after")
    def _device_checks(self) -> DeviceConfig:
        used = {
            "actuator.piezo_material": self.actuator.piezo_material,
            "actuator.shim_material": self.actuator.shim_material,
            **{f"flexures.{h}.material": getattr(self.flexures, h).material for h in "OAB"},
        }
        if self.wing.pitch_hinge is not None:
            used["wing.pitch_hinge.material"] = self.wing.pitch_hinge.material
        if isinstance(self.wing.mass_properties, LayeredWingMass):
            used["wing.mass_properties.membrane_material"] = (
                self.wing.mass_properties.membrane_material
            )
            used["wing.mass_properties.vein_material"] = self.wing.mass_properties.vein_material
        self.check_materials(used)
        gamma = self.flexure_model.characteristic_radius_factor
        t, f = self.transmission, self.flexures
        margin = slider_rocker.assembly_margin(
            t.coupler_link_length, t.crank_length, t.vertical_offset,
            f.O.length, f.A.length, f.B.length, gamma,
        )
        if margin <= 0:
            raise FieldError(
                "transmission",
                "the slider-rocker cannot assemble: condition (4.1) "
                "L_AB - L_OA - |r4| + L_A + (1-gamma) L_B - gamma L_O > 0 fails "
                f"({margin * 1e6:.1f} um)",
            )
        if self.model == "flap_pitch":
            missing = [
                name
                for name, value in (
                    ("wing.pitch_hinge", self.wing.pitch_hinge),
                    ("wing.planform", self.wing.planform),
                    ("damping.pitch", self.damping.pitch),
                )
                if value is None
            ]
            if missing:
                raise FieldError(missing[0], "required by model 'flap_pitch'")
        return self


class FieldError(ValueError):
    """Raised inside validators to report a specific field path."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field


def _format_location(loc: tuple[Any, ...]) -> str:
    parts = [str(p) for p in loc if not (isinstance(p, str) and p in {"table", "rectangle",
                                                                        "given", "layers"})]
    parts = [p if len(p) <= 60 else p[:60] + "..." for p in parts
             if not p.startswith(("function-", "literal["))]
    return ".".join(parts) or "(top level)"


def _explain(error: dict[str, Any]) -> str:
    message = error["msg"].removeprefix("Value error, ")
    if error["type"] == "extra_forbidden":
        message = "unknown key"
    elif error["type"] == "missing":
        message = "required field is missing"
    return message


def read_yaml(path: Path) -> dict[str, Any]:
    """Read a YAML mapping safely (see `yaml_input`); errors name the file."""
    try:
        return read_yaml_mapping(Path(path))
    except YamlInputError as err:
        raise ConfigError(f"{path}: {err}") from None


def validate(model: type[BaseModel], data: dict[str, Any], source: str) -> Any:
    """Validate `data` against a schema; raise one ConfigError naming the first bad field."""
    try:
        return model.model_validate(data)
    except FieldError as err:
        raise ConfigError(f"{source}: {err.field}: {err}") from None
    except ValidationError as err:
        first = err.errors()[0]
        cause = first.get("ctx", {}).get("error")
        if isinstance(cause, FieldError):
            raise ConfigError(f"{source}: {cause.field}: {cause}") from None
        where = _format_location(first["loc"])
        raise ConfigError(f"{source}: {where}: {_explain(first)}") from None


def device_schema(data: dict[str, Any]) -> type[BaseModel]:
    """The schema of a device file, by its `model` key: the LionFly schema (slider_rocker,
    flap_pitch) or the clapping-wing schema (clapping)."""
    if data.get("model") == "clapping":
        from flapopt.clapping_config import ClappingDeviceConfig

        return ClappingDeviceConfig
    return DeviceConfig


def validate_device(data: dict[str, Any], source: str) -> Any:
    return validate(device_schema(data), data, source)


@functools.lru_cache(maxsize=64)
def _load_device_cached(path: str, mtime: float) -> Any:
    return validate_device(read_yaml(Path(path)), path)


def with_overrides(data: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """A copy of a YAML mapping with values replaced by dotted path
    ('wing.pitch_hinge.width': '2 mm'); a value may be a whole mapping."""
    result = copy.deepcopy(data)
    for path, value in overrides.items():
        node = result
        *parents, last = path.split(".")
        for part in parents:
            child = node.get(part)
            if not isinstance(child, dict):
                child = node[part] = {}
            node = child
        node[last] = copy.deepcopy(value)
    return result


def load_device_with_overrides(path: str | Path, overrides: dict[str, Any],
                               source: str) -> DeviceConfig:
    """A device YAML file with values replaced by dotted path, validated; errors name
    `source` and the field."""
    return validate_device(with_overrides(read_yaml(Path(path)), overrides), source)


def load_device(path: str | Path) -> DeviceConfig:
    """Load and validate a device YAML file."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"{path}: " + ("is a folder, expected a YAML file" if p.is_dir()
                                         else "file not found"))
    return _load_device_cached(str(p), p.stat().st_mtime)
