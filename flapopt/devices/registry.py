"""The registry of device kinds: each kind registers itself once (from its family's
package, imported by `flapopt.devices`), keyed by the value of the device file's
`model:` key; every other module asks the registry, never which kind a device is."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pydantic import BaseModel

    from flapopt.device import Device
    from flapopt.mathops import Scalar
    from flapopt.models.common import AirModel, D31Model, Environment, Kinematics
    from flapopt.models.lagrangian import Model
    from flapopt.optimize.constraints import ConstraintProvider


@dataclass(frozen=True)
class DeviceKind:
    """What flapopt knows of one kind of device.

    Attributes:
        name: the `model:` value of its device files (e.g. 'flap_pitch').
        family: the family package that provides it (e.g. 'lionfly').
        description: one line for messages and docs.
        schema: the pydantic schema of its device files.
        derive: derived quantities from (config, flat parameters), floats or CasADi symbols.
        derived_units: SI and display unit of each derived quantity.
        build_model: the model for (device, environment, kinematics, d31 model, air
            model); raises ModelError for options the kind cannot represent.
        capabilities: what its models can do, for the problem kinds to check:
            'lift' (a mean lift: optimisation of lift per weight), 'thrust',
            'bimorph_d31' (the quadratic d31 law of (3.26)).
        constraints: the design constraints its models can express
            (`flapopt.optimize.constraints`).
    """

    name: str
    family: str
    description: str
    schema: type[BaseModel]
    derive: Callable[[Any, Mapping[str, Scalar]], dict[str, Scalar]]
    derived_units: Mapping[str, tuple[str, str]]
    build_model: Callable[[Device, Environment, Kinematics, D31Model, AirModel | None], Model]
    capabilities: frozenset[str] = frozenset()
    constraints: tuple[ConstraintProvider, ...] = ()

    def can(self, capability: str) -> bool:
        return capability in self.capabilities


_KINDS: dict[str, DeviceKind] = {}


def register(kind: DeviceKind) -> DeviceKind:
    """Add a device kind (once per name)."""
    if kind.name in _KINDS:
        raise ValueError(f"device kind {kind.name!r} registered twice")
    _KINDS[kind.name] = kind
    return kind


def kinds() -> dict[str, DeviceKind]:
    """Every registered kind by name."""
    return dict(_KINDS)


def schema_for(data: Mapping[str, Any]) -> type[BaseModel]:
    """The schema of a device mapping, by its `model` key; KeyError with the known kinds."""
    name = data.get("model")
    if not isinstance(name, str) or name not in _KINDS:
        shown = repr(name) if isinstance(name, str) and len(name) <= 60 else "missing"
        raise KeyError(f"unknown device model {shown}; expected one of {sorted(_KINDS)}")
    return _KINDS[name].schema


def kind_of(config: Any) -> DeviceKind:
    """The kind of a validated device config."""
    return _KINDS[config.model]
