"""Assembled dynamic models of devices, derived from energies (see `lagrangian`)."""

from __future__ import annotations

from flapopt.device import Device
from flapopt.models.common import (
    AirModel,
    D31Model,
    Environment,
    ModelError,
    Transmission,
    air_model_in,
)
from flapopt.models.lagrangian import Model

__all__ = ["Model", "ModelError", "build_model"]

_MODELS: dict[tuple, Model] = {}


def _build(device: Device, environment: str, transmission: str, d31_model: str,
           air_model: str | None) -> Model:
    from flapopt.models import clapping, flap_pitch, slider_rocker

    if device.config.model == "clapping":
        if transmission != "nonlinear" or d31_model != "linear":
            raise ModelError("model 'clapping' has no slider-rocker transmission and takes "
                             "its d31 law from the device (actuator.d31_increase)")
        return clapping.build(device, environment, air_model)
    if device.config.model == "slider_rocker":
        return slider_rocker.build(device, environment, transmission, d31_model, air_model)
    return flap_pitch.build(device, environment, transmission, d31_model, air_model)


def build_model(
    device: Device,
    environment: Environment = "air",
    transmission: Transmission = "nonlinear",
    d31_model: D31Model = "linear",
    air_model: AirModel = "quasi_steady",
) -> Model:
    """The model of a device, built once per device structure and options. `air_model`
    (see `AirModel`) says how the air is modelled in air; it does not apply in vacuum.

    Parameter values are not part of the model: they enter its Functions as the input p,
    so devices that differ only in parameter values share one model (sweeps, design
    variables)."""
    applied = air_model_in(environment, air_model)
    key = (device.structure_key(), environment, transmission, d31_model, applied)
    if key not in _MODELS:
        _MODELS[key] = _build(device, environment, transmission, d31_model, applied)
    return _MODELS[key]
