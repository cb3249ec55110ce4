"""Assembled dynamic models of devices, derived from energies (see `lagrangian`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from flapopt.models.common import (
    AirModel,
    D31Model,
    Environment,
    Kinematics,
    ModelError,
    air_model_in,
)
from flapopt.models.lagrangian import Model

if TYPE_CHECKING:
    from flapopt.device import Device

__all__ = ["Model", "ModelError", "build_model"]

_MODELS: dict[tuple, Model] = {}


def build_model(
    device: Device,
    environment: Environment = "air",
    kinematics: Kinematics = "exact",
    d31_model: D31Model = "linear",
    air_model: AirModel = "quasi_steady",
) -> Model:
    """The model of a device, built once per device structure and options by its kind
    (`flapopt.devices`). `air_model` (see `AirModel`) says how the air is modelled in
    air; it does not apply in vacuum.

    Parameter values are not part of the model: they enter its Functions as the input p,
    so devices that differ only in parameter values share one model (sweeps, design
    variables)."""
    applied = air_model_in(environment, air_model)
    key = (device.structure_key(), environment, kinematics, d31_model, applied)
    if key not in _MODELS:
        _MODELS[key] = device.kind.build_model(device, environment, kinematics,
                                               d31_model, applied)
    return _MODELS[key]
