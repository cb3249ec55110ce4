"""What a drive imposes on a piezo actuator, as drive outputs of a model
(`Model.drive_outputs`), for any actuator that can say what field each of its layers
carries at a bending voltage V:

- `actuator.<layer>.field_<high|low>`: the layer's field along its poling at the two
  extremes V_DC +- V_AC (negative: against it); the fields are linear in V, so the two
  extremes bound the whole cycle exactly;
- `actuator.field_along_ratio`, `actuator.field_against_ratio`: the largest field along
  and against poling over the material's limits (derived `actuator.max_field_along_poling`
  and `actuator.max_field_against_poling`; <= 1 within them);
- `electrical.reactive_power`, `electrical.dielectric_loss` of the drive capacitance
  (derived `actuator.capacitance`; `components.piezo_drive`).

Only what the actuator's data allow is declared."""

from __future__ import annotations

from collections.abc import Callable, Iterable

import casadi as ca

from flapopt.components import piezo_drive
from flapopt.models.common import DriveSymbols
from flapopt.outputs import FIELD, MILLIVAR, MILLIWATT, RATIO, Unit

EXTREMES = ("high", "low")


def field_outputs(D: dict, drive: DriveSymbols,
                  fields: Callable[[ca.SX], dict[str, ca.SX]]) -> dict[str, ca.SX]:
    """Layer fields at the drive's extremes and their ratios to the limits; `fields(V)`
    gives each layer's field along its poling by layer name."""
    if "actuator.max_field_along_poling" not in D:
        return {}
    out: dict[str, ca.SX] = {}
    for extreme, voltage in zip(EXTREMES, (drive.dc + drive.ac, drive.dc - drive.ac),
                                strict=True):
        for layer, field in fields(voltage).items():
            out[f"actuator.{layer}.field_{extreme}"] = field
    values = list(out.values())
    along = ca.mmax(ca.vertcat(0, *values))
    against = ca.mmax(ca.vertcat(0, *(-v for v in values)))
    out["actuator.field_along_ratio"] = along / D["actuator.max_field_along_poling"]
    out["actuator.field_against_ratio"] = against / D["actuator.max_field_against_poling"]
    return out


def units(names: Iterable[str]) -> dict[str, Unit]:
    """The units of the drive outputs of this module (`Model.drive_output_units`): layer
    fields in V/um, their ratios to the limits dimensionless, the reactive power in mvar
    and the dielectric loss in mW."""
    electrical = {"electrical.reactive_power": MILLIVAR, "electrical.dielectric_loss": MILLIWATT}
    return {name: electrical.get(name) or (FIELD if ".field_" in name and not name.endswith(
        "_ratio") else RATIO) for name in names}


def electrical_outputs(D: dict, drive: DriveSymbols,
                       loss_tangent: ca.SX | None) -> dict[str, ca.SX]:
    """Reactive power and dielectric loss of the drive capacitance, where known."""
    if "actuator.capacitance" not in D or loss_tangent is None:
        return {}
    capacitance = D["actuator.capacitance"]
    return {"electrical.reactive_power": piezo_drive.reactive_power(
                capacitance, drive.frequency, drive.ac),
            "electrical.dielectric_loss": piezo_drive.dielectric_loss(
                capacitance, drive.frequency, drive.ac, loss_tangent)}
