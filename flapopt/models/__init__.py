"""Assembled dynamic models of devices, derived from energies (see `lagrangian`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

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

__all__ = ["BoundModel", "Model", "ModelError", "bind", "build_model"]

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


@dataclass(frozen=True)
class BoundModel:
    """A model with one device's parameter values bound: the model, its parameter vector
    p, and its reference configuration q_ref(p), where the search for the equilibrium at
    0 V starts."""

    model: Model
    p: np.ndarray
    reference: np.ndarray


def bind(
    device: Device,
    environment: Environment = "air",
    kinematics: Kinematics = "exact",
    d31_model: D31Model = "linear",
    air_model: AirModel = "quasi_steady",
) -> BoundModel:
    """The device's model (`build_model`) with its parameter values."""
    model = build_model(device, environment, kinematics, d31_model, air_model)
    p = model.parameter_vector(device.parameters)
    return BoundModel(model, p, np.asarray(model.reference_coordinates(p), dtype=float).ravel())
