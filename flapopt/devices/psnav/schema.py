"""Config schema of a clapping-wing device driven by PZT T-beams (the PSNAV of Mateti
Chapter 2, Table 2.3.1): `model: clapping`. Values carry units as in every device file."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from flapopt.schema import (
    DeviceBase,
    ElectricField,
    Length,
    Mass,
    MassOrZero,
    PiezoCoefficient,
    RotaryDamping,
    StrictModel,
    Voltage,
    quantity,
)

SecondMoment = Annotated[float, quantity("m^4", "a second moment of area", "0.0371 mm^4",
                                         positive=True)]
PositiveNumber = Annotated[float, Field(gt=0.0)]



class TBeamActuator(StrictModel):
    """A cantilevered PZT T-beam driven through its web (Sec. 2.2.1, Appendix A.1.3):
    length L_act, tungsten pin L_pin at its tip, width s, height h, web b, flange t.
    `second_moment` replaces the section's computed I (e.g. Table 2.3.1's I_T);
    `d31_increase` is the high-field increase of |d31| (Sec. A.1.4.2, up to 0.4)."""

    material: str = "PZT-5H"
    """Library material of the T-beam: its Young's modulus, and its field limits where it has
    them."""
    length: Length
    pin_length: Length = 0.0
    width: Length
    height: Length
    web_thickness: Length
    flange_thickness: Length
    second_moment: SecondMoment | None = None
    d31: PiezoCoefficient
    relative_permittivity: PositiveNumber = 3400.0
    """Relative permittivity eps_33 / eps_0 of the beam, which with its modulus and d31 gives the
    coupling k31^2."""
    electromechanical_coupling: bool = True
    """Add the k31^2 stiffening of the web to the section's second moment (Table A.1.1's I_3,eff);
    unused when `second_moment` is given."""
    d31_increase: Annotated[float, Field(ge=0.0, le=1.0)] = 0.0
    d31_saturation_field: ElectricField = 0.25e6
    rated_voltage: Voltage | None = None


class Lever(StrictModel):
    """The wing rod pivoting at the fulcrum O, pushed by the T-beam at L_G (Fig. 2.3.1)."""

    actuator_arm: Length                 # L_G
    rod_mass: MassOrZero = 0.0            # m_R
    rod_length: Length                   # pivoting about its middle


class Hinge(StrictModel):
    """The membrane flexure between the leading edge and the aerofoil frame: a plain
    beam of length L_flex, thickness t_w and width w_flex, k = E w t^3 / (12 L)."""

    length: Length
    thickness: Length
    width: Length
    material: str = "Mylar"
    """Library material of the hinge; its Young's modulus gives the hinge's stiffness."""


class Aerofoil(StrictModel):
    """One of the two aerofoils of a wing set (A and B, on either side of O): span R,
    chord c, frame mass m_F, a membrane of the planform, the centre of mass (R_cg,x from
    the root along the span, R_cg,y from the leading edge along the chord)."""

    span: Length
    chord: Length
    frame_mass: Mass
    membrane_thickness: Length
    membrane_material: str = "Mylar"
    """Library material of the membrane; its density gives the membrane's mass."""
    center_of_mass_span: Length
    center_of_mass_chord: Length
    center_of_pressure_span: Length | None = None
    hinge: Hinge
    """The membrane flexure the aerofoil pitches about."""


class QuasiSteadyCoefficients(StrictModel):
    """Andersen, Pesavento & Wang (2005) coefficients of (2.11)-(2.13): circulation C_T,
    C_R; drag C_D(0) = A - B, C_D(pi/2) = A + B with A = 1.4, B = 1.0."""

    translational_circulation: PositiveNumber = 1.2
    """Translational circulation coefficient C_T of (2.11)-(2.13)."""
    rotational_circulation: PositiveNumber = math.pi
    """Rotational circulation coefficient C_R of (2.11)-(2.13)."""
    drag_at_zero: PositiveNumber = 0.4
    """Drag coefficient C_D(0) at zero angle of attack."""
    drag_at_normal: PositiveNumber = 2.4
    """Drag coefficient C_D(pi/2) with the plate normal to the flow; it also sets the rotational
    damping torque."""
    speed_floor: Annotated[float, Field(gt=0.0)] = 1e-4   # m/s, smooths |v| at v = 0
    """A speed in m/s added in quadrature to the plate's speed, which keeps the loads smooth where
    the plate is at rest."""


class ClappingDamping(StrictModel):
    """Viscous damping of (2.8): flap at O, pitch at each aerofoil hinge."""

    flap: RotaryDamping
    pitch: RotaryDamping


class InertiaScale(StrictModel):
    """Factors on the estimated inertias (the dissertation's CAD values are not given):
    `flap` on J_phi (rod and aerofoils about O), `pitch` on J_psi; the product of inertia
    J_phi_psi scales with sqrt(flap x pitch), keeping the coupling coefficient
    J_phi_psi / sqrt(J_phi J_psi) of the estimate."""

    flap: PositiveNumber = 1.0
    """Factor on the estimated flap inertia J_phi (rod and aerofoils about O)."""
    pitch: PositiveNumber = 1.0
    """Factor on the estimated pitch inertia J_psi of each aerofoil."""


class ClappingDeviceConfig(DeviceBase):
    """A clapping-wing device: T-beam, lever, two aerofoils on membrane hinges."""

    model: Literal["clapping"]
    """The model: `clapping`, the two aerofoils of a wing set (psi_A, phi, psi_B)."""
    actuator: TBeamActuator
    """The PZT T-beam that drives the lever."""
    lever: Lever
    """The wing rod, which pivots at the fulcrum O."""
    aerofoil: Aerofoil
    """Each of the two aerofoils of the wing set (both alike)."""
    aerodynamics: QuasiSteadyCoefficients = QuasiSteadyCoefficients()
    """The quasi-steady flat-plate coefficients of the aerofoils."""
    damping: ClappingDamping
    """Viscous damping of the flap and pitch coordinates."""
    inertia_scale: InertiaScale = InertiaScale()
    """Factors on the estimated inertias, e.g. as fitted to measured resonances."""

    @model_validator(mode="after")
    def _known_materials(self) -> ClappingDeviceConfig:
        self.check_materials({"actuator.material": self.actuator.material,
                              "aerofoil.membrane_material": self.aerofoil.membrane_material,
                              "aerofoil.hinge.material": self.aerofoil.hinge.material})
        return self
