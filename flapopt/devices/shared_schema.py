"""Config schema of the parts that device families share: flexure hinges and their
pseudo-rigid-body model, the wing (planform, mass properties, added inertia, spar, pitch
hinge), the quasi-steady aerodynamic coefficients, and the viscous damping of the flap
and pitch coordinates."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, model_validator

from flapopt.schema import (
    Fraction,
    Inertia,
    Length,
    Mass,
    MassOrZero,
    Offset,
    PositiveNumber,
    ProductOfInertia,
    RotaryDamping,
    StrictModel,
)


class FlexureModel(StrictModel):
    """Pseudo-rigid-body constants (Tables 3.4.2, 4.3.1)."""

    characteristic_radius_factor: Fraction = 0.8517
    """Characteristic radius factor gamma of the pseudo-rigid-body model: scales every hinge's
    stiffness (4.7) and, in a slider-rocker, places each hinge's pivot along its length (4.4)."""
    stiffness_coefficient: PositiveNumber = 2.6762
    """Stiffness coefficient K_Theta of the pseudo-rigid-body model: scales every hinge's
    torsional stiffness (4.7)."""


class Flexure(StrictModel):
    """A flexure hinge: length L_f (bending direction), thickness t_f, width w_f."""

    length: Length
    thickness: Length
    width: Length
    material: str = "SUEX"
    """Library material (or one overridden under `materials:`) the hinge is made of: its Young's
    modulus gives the stiffness, its yield strength the allowed angle (3.1), its density the hinge's
    mass."""


class TablePlanform(StrictModel):
    """Chord c(r) and leading-edge offset y_LE(r) at stations r from the wing root O',
    optionally rescaled: the span by `span_scale` (stations r -> s_R r) and the chord and
    leading edge by `chord_scale` (c -> s_c c), so a wing's size can be a design variable
    with its shape kept. Every planform integral (area, mass, inertias, centre of pressure,
    aerodynamic and computed added inertias) follows from the scaled R and c_bar; tabulated
    mass properties and added inertias are rescaled by the planform's own ratios
    (`shared_derived.wing_quantities`)."""

    kind: Literal["table"]
    """Selects the tabulated planform."""
    radius: list[Offset]
    """Stations r from the wing root O', starting at 0 and increasing; the last is the span R."""
    chord: list[Length]
    """Chord c at each station, as many as `radius`."""
    leading_edge: list[Offset]
    """Leading-edge offset y_LE at each station, as many as `radius`."""
    span_scale: PositiveNumber = 1.0
    chord_scale: PositiveNumber = 1.0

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
    """The simplified rectangular wing of Sec. 5.1.2 (Fig. 5.1.2): span R and either the
    mean chord c_bar or the aspect ratio AR (c_bar = R / AR, so that at a constant AR the
    inertias scale as t R^4 (5.1) and the aerodynamic moments as R^5 (5.3)-(5.4)); its
    leading edge lies on the pitch axis."""

    kind: Literal["rectangle"]
    """Selects the rectangular planform."""
    span: Length
    mean_chord: Length | None = None
    aspect_ratio: PositiveNumber | None = None
    """Aspect ratio AR = R / c_bar, instead of `mean_chord`: the chord then follows the span."""

    @model_validator(mode="after")
    def _one_chord(self) -> RectangularPlanform:
        if (self.mean_chord is None) == (self.aspect_ratio is None):
            raise ValueError("give either mean_chord or aspect_ratio")
        return self


class GivenWingMass(StrictModel):
    """Mass and inertias of the wing as measured or from CAD (Table 4.3.4)."""

    kind: Literal["given"]
    """Selects a wing mass as measured or from CAD."""
    mass: Mass
    inertia_yy: Inertia
    inertia_xy: ProductOfInertia = 0.0
    inertia_xx: Inertia | None = None


class LayeredWingMass(StrictModel):
    """Wing mass from a membrane and veins of given thickness over the planform. With
    `structural_veins` the veins are the wing's structure: they run spanwise and share the
    bending as one cantilever from the root, of the vein thickness and, at every section,
    the vein area fraction of the mean chord in total width (a stated simplification of
    the veins' layout, which the reference does not give), carrying the normal load; the
    model reports its root stress and tip deflection (`components.wing_structure`)."""

    kind: Literal["layers"]
    """Selects a wing mass built from a membrane and veins."""
    membrane_thickness: Length
    vein_thickness: Length
    vein_area_fraction: Fraction
    """The fraction of the planform's area that the veins cover (the membrane covers the rest); with
    `structural_veins`, the veins' total width as a fraction of the mean chord."""
    membrane_material: str = "SUEX"
    """Library material of the membrane; its density gives the membrane's mass."""
    vein_material: str = "SUEX"
    """Library material of the veins; its density gives their mass, and with `structural_veins` its
    Young's modulus and strength those of the wing's structure."""
    structural_veins: bool = False


class UniformWingMass(StrictModel):
    """A wing of one average thickness t_avg of one material over its planform
    (Sec. 5.1.2): mass rho t_avg A, inertias from the planform."""

    kind: Literal["uniform"]
    """Selects a wing of one average thickness of one material."""
    thickness: Length
    material: str = "SUEX"
    """Library material of the wing; its density gives the wing's mass."""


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


class LeadingEdgeSpar(StrictModel):
    """A spar along the wing's leading edge over its whole span, of its own width and
    thickness: its mass and inertias add to the wing's, and it is the wing's structure —
    a cantilever from the root carrying the normal load (`components.wing_structure`)."""

    width: Length
    thickness: Length
    material: str = "SUEX"
    """Library material of the spar: its density gives the spar's mass, its Young's modulus and
    strength those of the wing's structure."""


class Wing(StrictModel):
    """Wing, its spar and its pitch hinge (Fig. 4.2.2); optionally a spar along the
    leading edge (`leading_edge_spar`), the wing's structure."""

    planform: TablePlanform | RectangularPlanform | None = Field(None, discriminator="kind")
    """The wing's shape, a table of stations or a rectangle; needed by computed added inertias, by
    a layered or uniform wing mass and by the flap-pitch models."""
    root_offset_x: Offset = 0.0
    root_offset_y: Offset = 0.0
    mass_properties: GivenWingMass | LayeredWingMass | UniformWingMass = Field(
        discriminator="kind")
    """How the wing's mass and inertias are found: given as measured, or from layers or a uniform
    thickness over the planform."""
    added_inertia: GivenAddedInertia | Literal["computed"] = "computed"
    """The wing's added (apparent-mass) inertias: as tabulated, or `computed` from the planform and
    the air density."""
    pitch_hinge: Flexure | None = None
    """The flexure hinge the wing pitches about (required by the flap-pitch models); its mass is
    added unless the wing's mass is given (a measured mass includes its hinge)."""
    spar: Spar | None = None
    """A spar of given mass and inertia about the flap axis, added to the wing's."""
    leading_edge_spar: LeadingEdgeSpar | None = None
    """A spar along the leading edge that is the wing's structure; none for a rigid wing (or one
    whose veins are its structure)."""

    @model_validator(mode="after")
    def _planform_needed(self) -> Wing:
        if self.planform is None and self.added_inertia == "computed":
            raise ValueError("added_inertia: 'computed' needs a planform")
        if self.planform is None and isinstance(self.mass_properties, LayeredWingMass
                                                | UniformWingMass):
            raise ValueError(f"mass_properties of kind '{self.mass_properties.kind}' needs "
                             "a planform")
        if self.leading_edge_spar is not None and self.planform is None:
            raise ValueError("leading_edge_spar needs a planform (it runs along its span)")
        if self.leading_edge_spar is not None and getattr(
                self.mass_properties, "structural_veins", False):
            raise ValueError("give the wing one structure: leading_edge_spar or "
                             "mass_properties.structural_veins, not both")
        return self


def wing_materials(spec: Wing) -> dict[str, str]:
    """The materials a wing refers to, by the field that names them."""
    used = {}
    if spec.pitch_hinge is not None:
        used["wing.pitch_hinge.material"] = spec.pitch_hinge.material
    if spec.leading_edge_spar is not None:
        used["wing.leading_edge_spar.material"] = spec.leading_edge_spar.material
    mp = spec.mass_properties
    if isinstance(mp, LayeredWingMass):
        used["wing.mass_properties.membrane_material"] = mp.membrane_material
        used["wing.mass_properties.vein_material"] = mp.vein_material
    elif isinstance(mp, UniformWingMass):
        used["wing.mass_properties.material"] = mp.material
    return used


class Aerodynamics(StrictModel):
    """Quasi-steady coefficients (Table 4.3.1)."""

    normal_force_model: Literal["sine", "full"] = "sine"
    """The normal-force coefficient C_N(alpha) of (4.30): `sine`, its approximation C_N,max
    sin(alpha), or `full`, the exact form from the lift and drag coefficients."""
    normal_force_coefficient: PositiveNumber = 3.4
    """Amplitude C_N,max of the `sine` normal-force coefficient; unused by `full`."""
    rotational_damping_coefficient: PositiveNumber = 5.0
    """Rotational damping coefficient C_rd of the pitch moment (4.33), which opposes the pitch
    rate."""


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
    """Viscous damping of the flap coordinate phi."""
    pitch: EnvironmentDamping | None = None
    """Viscous damping of the pitch coordinate psi; required by the flap-pitch models."""
