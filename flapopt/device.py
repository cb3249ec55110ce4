"""A device: its validated config, its numeric inputs as a flat parameter mapping, and the
quantities derived from them by the components.

Parameters are keyed by their config path ("flexures.A.thickness", "materials.SUEX.
youngs_modulus"). `derive` takes any mapping of those keys to floats or CasADi symbols, so
a design variable is a symbol put in place of one parameter and everything derived from
it follows symbolically.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from flapopt.components.materials import LIBRARY, PARAMETER_PROPERTIES
from flapopt.config import validate_device, with_overrides
from flapopt.devices.registry import DeviceKind, kind_of
from flapopt.documents import unit_tag
from flapopt.mathops import Scalar
from flapopt.parameters import DRIVE_UNITS, ParameterSpace
from flapopt.schema import DeviceBase


def used_materials(cfg: BaseModel) -> set[str]:
    """Names of the materials a device refers to (every `material` or `*_material`
    field), plus those it overrides."""
    names = set(getattr(cfg, "materials", {}))

    def walk(node: BaseModel) -> None:
        for name in type(node).model_fields:
            value = getattr(node, name)
            if isinstance(value, BaseModel):
                walk(value)
            elif isinstance(value, str) and (name == "material" or name.endswith("_material")):
                names.add(value)

    walk(cfg)
    return names


def _flatten(model: BaseModel, prefix: str, values: dict, units: dict) -> None:
    for name, info in type(model).model_fields.items():
        value = getattr(model, name)
        key = f"{prefix}{name}"
        if isinstance(value, BaseModel):
            _flatten(value, key + ".", values, units)
        elif isinstance(value, float) and not isinstance(value, bool):
            tag = unit_tag(info)
            values[key] = value
            units[key] = (tag.si_unit, tag.display_unit) if tag else ("", "")


def _material_parameters(cfg: DeviceBase, values: dict, units: dict) -> None:
    for name in sorted(used_materials(cfg)):
        base = LIBRARY.get(name)
        override = cfg.materials.get(name)
        for prop, unit in PARAMETER_PROPERTIES.items():
            value = getattr(override, prop, None) if override else None
            if value is None and base is not None:
                value = getattr(base, prop)
            if value is not None:
                values[f"materials.{name}.{prop}"] = float(value)
                units[f"materials.{name}.{prop}"] = unit


@dataclass(frozen=True)
class DeviceOrigin:
    """Where a device loaded through the Python API came from: its device file (None for
    a document given in Python), the document as read and the values replaced in it by
    dotted path; a study of the device is built from these (`flapopt.api.study`)."""

    path: Path | None
    document: dict[str, Any]
    overrides: dict[str, Any]


@dataclass(frozen=True)
class Device:
    """A validated device config with its flat SI parameters."""

    config: DeviceBase  # the schema of its kind
    parameters: dict[str, float] = field(default_factory=dict)
    parameter_units: dict[str, tuple[str, str]] = field(default_factory=dict)
    origin: DeviceOrigin | None = field(default=None, compare=False, repr=False)

    @classmethod
    def from_document(cls, document: dict[str, Any], path: Path | None = None,
                      overrides: dict[str, Any] | None = None) -> Device:
        """A device from its document (the mapping its file holds; `path` the file it was
        read from, if any) with values replaced by dotted path, validated (ConfigError
        naming the field); it remembers where it came from (`origin`)."""
        replaced = dict(overrides or {})
        label = str(path) if path is not None else "device"
        config = validate_device(with_overrides(document, replaced),
                                 f"{label}: overrides" if replaced else label)
        return cls.from_config(config, DeviceOrigin(path, document, replaced))

    @classmethod
    def from_config(cls, cfg: DeviceBase, origin: DeviceOrigin | None = None) -> Device:
        values: dict[str, float] = {}
        units: dict[str, tuple[str, str]] = {}
        _flatten(cfg, "", values, units)
        _material_parameters(cfg, values, units)
        return cls(cfg, values, units, origin)

    def structure_key(self) -> str:
        """The config with every parameter value blanked: devices with equal keys have the
        same model structure and differ only in parameter values."""
        dump = self.config.model_dump()
        for key in self.parameters:
            node = dump
            *path, last = key.split(".")
            if path and path[0] == "materials":
                continue
            for part in path:
                node = node[part]
            node[last] = "<parameter>"   # present, value irrelevant (None = absent)
        return json.dumps(dump, sort_keys=True)

    def derived(self) -> dict[str, float]:
        """Derived quantities at the device's own parameter values."""
        return {k: float(v) for k, v in self.kind.derive(self.config, self.parameters).items()}

    @property
    def parameter_space(self) -> ParameterSpace:
        """The device's parameters in parameter-vector order with the units of every
        parameter, derived quantity and drive setting."""
        return ParameterSpace(tuple(self.parameters), self.parameters,
                              {**self.parameter_units, **self.kind.derived_units,
                               **DRIVE_UNITS})

    @property
    def kind(self) -> DeviceKind:
        """The device kind of the config (its `model` key)."""
        return kind_of(self.config)


def derive(cfg: BaseModel, p: Mapping[str, Scalar]) -> dict[str, Scalar]:
    """Derived quantities of a device config from its parameters (floats or CasADi
    symbols), by its kind."""
    return kind_of(cfg).derive(cfg, p)
