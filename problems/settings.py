"""Settings pieces shared by problem kinds (frequency ranges, drives, model options)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from flapopt.device import Device
from flapopt.models import BoundModel, Model, ModelError, bind, build_model
from flapopt.models.common import AirModel, Kinematics
from flapopt.optimize.design import DRIVE_VARIABLES
from flapopt.schema import ConfigError, FieldError, StrictModel, quantity

Frequency = Annotated[float, quantity("Hz", "a frequency", "10 Hz", positive=True)]
VoltageAny = Annotated[float, quantity("V", "a voltage", "0 V")]


class FrequencyRange(StrictModel):
    start: Frequency
    stop: Frequency
    points: Annotated[int, Field(ge=2, le=100000)] = 400
    """Frequencies analysed, evenly spaced from `start` to `stop` (both included)."""

    @model_validator(mode="after")
    def _ordered(self) -> FrequencyRange:
        if not self.stop > self.start:
            raise ValueError("frequency: expected stop > start")
        return self


def refuse_old_transmission_key(data: Any) -> Any:
    """A before-validator: the study option `transmission: nonlinear | linear` is now
    `kinematics: exact | linearised`; say so instead of 'unknown key'."""
    if isinstance(data, dict) and "transmission" in data:
        raise FieldError("transmission", "now 'kinematics': exact (was nonlinear) or "
                         "linearised (was linear)")
    return data


class ModelOptions(StrictModel):
    """Which model of the device: environment, kinematics of the transmission (see
    `flapopt.models.common.Kinematics`), d31 law, and how
    the air is modelled in air (`air_model`, see `flapopt.models.common.AirModel`): the
    nonlinear analyses take the quasi-steady aerodynamic forces with the vacuum damping
    by default."""

    environment: Literal["air", "vacuum"] = "air"
    """Analyse the device in `air` (with the added inertias and the air model `air_model`) or in
    `vacuum` (the vacuum damping alone, no aerodynamic forces)."""
    kinematics: Kinematics = "exact"
    """The transmission's kinematics: `exact`, or `linearised` about the operating point (the
    flap-pitch devices' (4.16); the LF07 slider-rocker's second-order expansion about its flat
    state)."""
    d31_model: Literal["linear", "quadratic"] = "linear"
    """The actuator's piezoelectric coefficient: `linear`, a constant d31, or `quadratic`, the
    field-dependent d31 of (3.26) (a device whose model supports it)."""
    air_model: AirModel = "quasi_steady"

    _renamed = model_validator(mode="before")(refuse_old_transmission_key)

    def bound(self, device: Device, kinematics: Kinematics | None = None) -> BoundModel:
        """The device's model under these options (another kinematics if given), with
        its parameter values."""
        return bind(device, self.environment, kinematics or self.kinematics, self.d31_model,
                    self.air_model)


class DriveSetting(StrictModel):
    """V(t) = dc + ac sin(2 pi f t)."""

    dc: VoltageAny = 0.0
    ac: VoltageAny


def check_model_options(options: ModelOptions, device: Device, source: str) -> Model:
    """The model the options ask for, if it can be built for the device; ConfigError
    naming the study's settings and what is missing otherwise."""
    try:
        return build_model(device, options.environment, options.kinematics,
                           options.d31_model, options.air_model)
    except ModelError as err:
        raise ConfigError(f"{source}: settings: {err}") from None


def check_rated_voltage(peak: float, device: Device, field: str) -> None:
    """A peak |voltage| within the actuator's rated voltage, if the device states one;
    ConfigError naming `field` otherwise."""
    # every device kind's actuator states rated_voltage (None if it gives none)
    rated = device.config.actuator.rated_voltage  # type: ignore[attr-defined]
    if rated is not None and peak > rated * (1 + 1e-12):
        raise ConfigError(f"{field}: {peak:g} V exceeds the actuator's rated voltage "
                          f"{rated:g} V")


def check_drives(drives: list[DriveSetting], device: Device, source: str) -> None:
    """Every drive within the actuator's rated voltage (|dc| + |ac|)."""
    for i, drive in enumerate(drives):
        check_rated_voltage(abs(drive.dc) + abs(drive.ac), device,
                            f"{source}: settings.drives.{i}: |dc| + |ac|")


class TunedDriveSetting(StrictModel):
    """A drive setting tuned per device, within its bounds (with units)."""

    path: Literal[DRIVE_VARIABLES]  # type: ignore[valid-type]
    """The drive setting tuned: `drive.frequency`, `drive.dc` or `drive.ac`."""
    lower: str | float | int
    """Lower bound of the tuned setting, with its unit (e.g. '80 Hz', '0 V'); the analysis's own
    drive setting must lie within the bounds."""
    upper: str | float | int
    """Upper bound of the tuned setting, with its unit, above `lower`."""
