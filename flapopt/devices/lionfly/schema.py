"""Config schema of the LionFly family (Mateti Chapters 3-4): a PZT bimorph, an offset
slider-rocker of flexure hinges, and a wing on a compliant pitch hinge. `model:
slider_rocker` (flap and actuator coordinates, compliant coupler: LF07) or `flap_pitch`
(flap and pitch, rigid coupler: LF1203 and its redesign)."""

from __future__ import annotations

from typing import Literal

from pydantic import model_validator

from flapopt.components import slider_rocker
from flapopt.components.piezo_drive import DriveScheme
from flapopt.devices.shared_schema import (
    Aerodynamics,
    Damping,
    Flexure,
    FlexureModel,
    Wing,
    wing_materials,
)
from flapopt.schema import (
    Angle,
    ArealDensity,
    DeviceBase,
    FieldCoefficient,
    FieldError,
    Length,
    LengthOrZero,
    LinearDamping,
    LinearStiffness,
    Load,
    Mass,
    MassOrZero,
    MassPerLoad,
    Offset,
    PiezoCoefficient,
    StrictModel,
    Voltage,
)


class Flexures(StrictModel):
    """The three hinges of the slider-rocker: O (wing), A (rocker-coupler), B (slider)."""

    O: Flexure  # noqa: E741 - the hinge is called O in the dissertation
    """The wing hinge O, about which the rocker OA turns."""
    A: Flexure
    """The hinge A joining the rocker OA and the coupler AB."""
    B: Flexure
    """The hinge B joining the coupler AB to the actuator's tip, the slider."""


def _one_mass_form(given: float | None, given_label: str, parts: dict[str, object],
                   built_label: str) -> bool:
    """Whether a part's mass is built from its `parts` (any of them set); ValueError if it
    is also given."""
    built = [name for name, value in parts.items() if value is not None]
    if given is not None and built:
        raise ValueError(f"give either {given_label} or the {built_label} ({', '.join(parts)}),"
                         f" not both (both given: {given_label.split()[0]} and "
                         f"{', '.join(built)})")
    return bool(built)


class Actuator(StrictModel):
    """PZT bimorph with centre shim (Table 3.4.1), clamped at its base. Its mass is
    either given (`mass`, as measured) or follows from its layers over its whole length
    (`clamped_length` beyond the free length) plus `extra_mass` for what the layers do
    not account for (electrodes, bond, leads), so that it changes with the actuator's
    size and thicknesses as a design does."""

    piezo_material: str = "PZT-5H"
    """Library material of the two piezo layers: its Young's modulus and, for a layered mass, its
    density; where it has the electrical data, also the capacitance, dielectric loss and field
    limits."""
    shim_material: str = "shim"
    """Library material of the centre shim: its Young's modulus and, for a layered mass, its
    density."""
    piezo_thickness: Length
    shim_thickness: Length
    width: Length
    free_length: Length
    mass: Mass | None = None
    clamped_length: LengthOrZero | None = None
    extra_mass: MassOrZero | None = None
    extra_mass_per_area: ArealDensity | None = None
    """What the layers do not account for and grows with the part (electrodes, bond),
    per area of the part (w times its free and clamped length)."""
    d31: PiezoCoefficient
    d31_field_coefficient: FieldCoefficient = 0.0
    damping: LinearDamping = 0.0
    rated_voltage: Voltage | None = None
    drive_scheme: DriveScheme = "series"
    """How the bending voltage reaches the layers (`components.piezo_drive`): `series`
    (the reading of (3.5)), `parallel`, or `biased` with the rail `bias_voltage`
    (default: the rail that allows the widest swing within the material's field
    limits)."""
    bias_voltage: Voltage | None = None

    @model_validator(mode="after")
    def _bias_with_biased_drive(self) -> Actuator:
        if self.bias_voltage is not None and self.drive_scheme != "biased":
            raise FieldError("actuator.bias_voltage", "a bias rail needs drive_scheme "
                             f"'biased' (this actuator is driven '{self.drive_scheme}')")
        return self

    @model_validator(mode="after")
    def _one_mass(self) -> Actuator:
        layered = _one_mass_form(self.mass, "mass (measured)", {
            "clamped_length": self.clamped_length, "extra_mass": self.extra_mass,
            "extra_mass_per_area": self.extra_mass_per_area}, "mass from the layers")
        if self.mass is None and not layered:
            raise ValueError("needs its mass: `mass`, or `clamped_length` (and "
                             "`extra_mass`) for the mass of its layers")
        return self


class Transmission(StrictModel):
    """Offset slider-rocker (Fig. 3.3.1 / 4.2.1).

    Its mass is either given (`mass`, m_mech of Table 4.3.3; 0 when neither form is
    given) or follows from the monolithic film it is cut from: the rigid links (crank
    L_OA and coupler L_AB) of `link_thickness` (the 250 um film), the flexures O, A, B,
    both of `link_material`, plus `frame_mass` for the parts the design does not change
    (frame, clamp, wing mount), so that flexure and link sizes change the weight, and the
    moving links add their inertia (`slider_rocker.link_inertias`).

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
    crank_length: LengthOrZero        # L_OA: 0 is allowed, r2 > 0 through the flexures
    vertical_offset: LengthOrZero     # r4
    mass: MassOrZero | None = None
    link_thickness: Length | None = None
    frame_mass: MassOrZero | None = None
    frame_mass_per_load: MassPerLoad | None = None
    """A frame sized by the peak load it reacts: `frame_mass_per_load` times the
    `frame_rated_load` (a design variable), with the actuator's force held within
    that rating at every point of the orbit (`constraints.FrameLoad`)."""
    frame_rated_load: Load | None = None
    link_material: str = "SUEX"
    coupler_stiffness: LinearStiffness | None = None
    reference: Literal["operating", "flat"] = "operating"
    """Where the mechanism is unstrained: `operating`, at the initial flap angle (LF1203), or
    `flat`, at the flat reference positions of Table 3.4.2 (LF07); see above."""
    initial_flap_angle: Angle | None = None
    linearisation_angle: Angle | None = None
    actuator_reference_position: Offset | None = None

    @model_validator(mode="after")
    def _one_mass(self) -> Transmission:
        layered = _one_mass_form(self.mass, "mass (m_mech)", {
            "link_thickness": self.link_thickness, "frame_mass": self.frame_mass,
            "frame_mass_per_load": self.frame_mass_per_load,
            "frame_rated_load": self.frame_rated_load}, "mass from the film")
        if layered and self.link_thickness is None:
            raise ValueError("a frame mass needs link_thickness (the rigid links' film)")
        if (self.frame_mass_per_load is None) != (self.frame_rated_load is None):
            raise ValueError("a frame sized by its load needs both frame_mass_per_load and "
                             "frame_rated_load")
        return self

    @property
    def mass_from_film(self) -> bool:
        return self.link_thickness is not None

    @model_validator(mode="after")
    def _reference_inputs(self) -> Transmission:
        if self.reference == "operating" and self.initial_flap_angle is None:
            raise ValueError("reference 'operating' needs initial_flap_angle, e.g. '2.5 deg'")
        if self.reference == "flat" and self.actuator_reference_position is None:
            raise ValueError("reference 'flat' needs actuator_reference_position, e.g. '98 um'")
        if self.reference == "flat" and self.linearisation_angle is not None:
            raise ValueError("linearisation_angle needs reference 'operating'")
        return self


class LionFlyConfig(DeviceBase):
    """A LionFly-type device: bimorph, slider-rocker, wing on a pitch hinge."""

    model: Literal["slider_rocker", "flap_pitch"]
    """The model: `slider_rocker` (flap and actuator coordinates, compliant coupler: LF07) or
    `flap_pitch` (flap and pitch, rigid coupler: LF1203 and its redesign)."""
    flexure_model: FlexureModel = FlexureModel()
    """The pseudo-rigid-body constants of every flexure hinge."""
    actuator: Actuator
    """The PZT bimorph that drives the slider."""
    transmission: Transmission
    """The offset slider-rocker that turns the actuator's stroke into the flap angle."""
    flexures: Flexures
    """The slider-rocker's three flexure hinges."""
    wing: Wing
    """The wing, on its pitch hinge (the pitch hinge, planform and pitch damping are required by
    `flap_pitch`)."""
    aerodynamics: Aerodynamics = Aerodynamics()
    """The quasi-steady aerodynamic coefficients of the wing."""
    damping: Damping
    """Viscous damping of the flap and pitch coordinates."""

    @model_validator(mode="after")
    def _device_checks(self) -> LionFlyConfig:
        used = {
            "actuator.piezo_material": self.actuator.piezo_material,
            "actuator.shim_material": self.actuator.shim_material,
            **{f"flexures.{h}.material": getattr(self.flexures, h).material for h in "OAB"},
            **({"transmission.link_material": self.transmission.link_material}
               if self.transmission.mass_from_film else {}),
            **wing_materials(self.wing),
        }
        self.check_materials(used)
        gamma = self.flexure_model.characteristic_radius_factor
        t, f = self.transmission, self.flexures
        margin = slider_rocker.assembly_margin(
            t.coupler_link_length, t.crank_length, t.vertical_offset,
            f.O.length, f.A.length, f.B.length, gamma,
        )
        rocker = slider_rocker.rocker_length(t.crank_length, f.O.length, f.A.length, gamma)
        if rocker <= 0:
            raise FieldError(
                "transmission.crank_length",
                "the rocker has no length: r2 = L_OA + gamma L_O - (1-gamma) L_A (4.4) = "
                f"{rocker * 1e6:.1f} um; expected > 0")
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
