"""The typed parameter space of a device: every named quantity a study can refer to — the
device's parameters (by config path), its derived quantities and the drive settings —
with its SI unit and the unit it is usually written in, and the parameters' order in a
model's parameter vector. One table, instead of parallel ones."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from flapopt.units import ureg

#: the drive settings that are design variables besides the device's parameters
DRIVE_UNITS: dict[str, tuple[str, str]] = {"drive.frequency": ("Hz", "Hz"),
                                           "drive.dc": ("V", "V"), "drive.ac": ("V", "V")}


@dataclass(frozen=True)
class ParameterSpace:
    """Names (the parameters in parameter-vector order), values and units of a device."""

    names: tuple[str, ...]
    values: Mapping[str, float]
    units: Mapping[str, tuple[str, str]]

    def index(self, name: str) -> int:
        """The position of a parameter in the parameter vector."""
        return self.names.index(name)

    def vector(self, replaced: Mapping[str, float] | None = None) -> np.ndarray:
        """The parameter vector, with some values replaced by name."""
        values = {**self.values, **(replaced or {})}
        return np.array([float(values[name]) for name in self.names])

    def si_unit(self, name: str) -> str:
        """The SI unit of a named quantity ('' when dimensionless)."""
        return self.units.get(name, ("", ""))[0]

    def display(self, name: str, value: float) -> tuple[float, str]:
        """A SI value in the unit the quantity is usually written in (value, unit),
        unchanged (with its SI unit, or '') when it has no other."""
        si, shown = self.units.get(name, ("", ""))
        if not si or not shown or si == shown:
            return value, si
        return float(ureg.Quantity(value, si).to(shown).magnitude), shown
