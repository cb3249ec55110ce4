"""The paths a point's coordinates set (in a sweep, sensitivity or tolerance study): their
SI units, checked against the inner analysis and the device, their values in SI, and the
device and drive at a point's coordinates."""

from __future__ import annotations

from typing import Any

from flapopt.device import Device
from flapopt.documents import exact_text
from flapopt.optimize.sweep import PointAnalysis
from flapopt.parameters import DRIVE_UNITS
from flapopt.schema import ConfigError
from flapopt.units import UnitError, excerpt, to_si

Value = str | float | int


def path_unit(path: str, device: Device, field: str) -> str | None:
    """The SI unit of a path that can be set per point: a drive setting or a numeric
    device parameter; None for another config entry (values taken as written)."""
    if path in DRIVE_UNITS:
        return DRIVE_UNITS[path][0]
    if path in device.parameters:
        return device.parameter_units.get(path, ("", ""))[0]
    if path.startswith("drive."):
        raise ConfigError(f"{field}: unknown drive setting {excerpt(path)}; expected one of "
                          f"{sorted(DRIVE_UNITS)}")
    return None


def point_path_unit(study, analysis: PointAnalysis, path: str, field: str) -> str | None:
    """The SI unit of a path a point's coordinates set (`path_unit`), checked against the
    inner analysis: a drive setting it takes, a path it does not choose itself (an
    optimum's design variable), or an entry of the device config; ConfigError naming
    `field` otherwise."""
    if path in analysis.designed_paths():
        raise ConfigError(f"{field}: {excerpt(path)} is chosen by the inner analysis at every "
                          "point (an inner optimize's design variable or tied to one, or a "
                          "drive setting tuned per device); vary another path, or take it "
                          "out of the design or the tuning")
    unit = path_unit(path, study.device, field)
    if path in DRIVE_UNITS and path not in analysis.drive_paths():
        taken = analysis.drive_paths()
        raise ConfigError(f"{field}: the inner analysis takes no {path} from a point; "
                          + (f"expected one of {taken}" if taken else
                             "it has no drive (vary a device path)"))
    if unit is None and not config_entry(study.device, path):
        raise ConfigError(f"{field}: {excerpt(path)} is not an entry of the device "
                          f"config of {study.device.config.name}")
    return unit


def config_entry(device: Device, path: str) -> bool:
    """Whether a dotted path names an entry of the device's config (given or defaulted),
    inside mappings all the way."""
    node: Any = device.config.model_dump()
    *parents, last = path.split(".")
    for part in parents:
        node = node.get(part) if isinstance(node, dict) else None
    return isinstance(node, dict) and last in node


def si_value(value: Value, unit: str, field: str) -> float:
    """A value of a path with its unit, in SI."""
    try:
        return to_si(value, unit, f"a value in {unit or 'no unit'}", f"1 {unit}".strip())
    except UnitError as err:
        raise ConfigError(f"{field}: {err}") from None


def device_point(study, field: str):
    """The function from a point's coordinates to (device, drive settings): drive.*
    coordinates go to the drive, the rest replace device config entries (a numeric
    parameter in SI, with its unit) and the device is validated again, so a design the
    schema refuses is a failed point with the schema's reason."""
    units = study.device.parameter_units

    def device_at(coords: dict[str, Any]) -> tuple[Device, dict[str, float]]:
        drive = {k: v for k, v in coords.items() if k in DRIVE_UNITS}
        overrides = {}
        for path, value in coords.items():
            if path in DRIVE_UNITS:
                continue
            if path in study.device.parameters:
                overrides[path] = exact_text(value, units.get(path, ("", ""))[0])
            else:
                overrides[path] = value
        if not overrides:
            return study.device, drive
        try:
            return study.device_with(overrides, f"{study.path}: {field}"), drive
        except ConfigError as err:
            raise ValueError(str(err).split(": ", 1)[-1]) from None

    return device_at
