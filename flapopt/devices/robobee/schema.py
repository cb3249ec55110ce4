"""Config schema of the RoboBee-class family: `model: lumped_flap_pitch`, a flap-pitch
device whose actuator and transmission are given by lumped values (a lumped actuator;
a constant-ratio or polynomial transmission) rather than by their geometry."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from flapopt.devices.robobee.lumped_actuator import LumpedActuator
from flapopt.devices.robobee.polynomial import PolynomialTransmission
from flapopt.devices.robobee.ratio import RatioTransmission
from flapopt.devices.shared_schema import (
    Aerodynamics,
    Damping,
    FlexureModel,
    Wing,
    wing_materials,
)
from flapopt.schema import DeviceBase, FieldError


class LumpedFlapPitchConfig(DeviceBase):
    """A flap-pitch device with a lumped actuator and a lumped transmission."""

    model: Literal["lumped_flap_pitch"]
    """The model: `lumped_flap_pitch`, flap and pitch coordinates."""
    flexure_model: FlexureModel = FlexureModel()
    """The pseudo-rigid-body constants of the pitch hinge."""
    actuator: LumpedActuator
    """The actuator, by its lumped values at the tip."""
    transmission: RatioTransmission | PolynomialTransmission = Field(discriminator="kind")
    """The transmission from actuator displacement to flap angle: a constant `ratio` or a
    `polynomial`."""
    wing: Wing
    """The wing; its pitch hinge and planform are required."""
    aerodynamics: Aerodynamics = Aerodynamics()
    """The quasi-steady aerodynamic coefficients of the wing."""
    damping: Damping
    """Viscous damping of the flap and pitch coordinates (both required)."""

    @model_validator(mode="after")
    def _parts_needed(self) -> LumpedFlapPitchConfig:
        for name, value in (("wing.pitch_hinge", self.wing.pitch_hinge),
                            ("wing.planform", self.wing.planform),
                            ("damping.pitch", self.damping.pitch)):
            if value is None:
                raise FieldError(name, "required by model 'lumped_flap_pitch'")
        used = wing_materials(self.wing)
        self.check_materials(used)
        return self
