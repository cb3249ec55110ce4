"""Device files a study writes: the study's device file, as read when the study was loaded,
with the study's `device_overrides` merged and chosen parameter values put in place — a
calibration's fitted values (`calibrated_device.yaml`) or an optimum's design
(`optimal_device.yaml`), loadable by every command and as any study's `device:`.

Values are written in SI with their SI unit (`2.4712e-05 m`; a dimensionless one as a
bare number), the float's shortest repr, so that loading the file gives back exactly the
same parameter values: a study of the written device reproduces the writer's numbers to
the last bit of its inputs. The header comment says where the file came from and gives
the values again in the units they are usually written in."""

from __future__ import annotations

from collections.abc import Mapping

import yaml

from flapopt.config import with_overrides
from flapopt.device import Device
from flapopt.documents import exact_text


def device_text(study, values: Mapping[str, float], header: list[str],
                describe: str) -> str:
    """The study's device file with `values` (SI, by parameter path) in place, the
    description amended with `describe` and `header` as its leading comment lines."""
    units = study.device.parameter_units
    data = with_overrides(study.inputs.mapping(study.device_path), study.device_overrides)
    data = with_overrides(data, {path: exact_text(value, units.get(path, ("", ""))[0])
                                 for path, value in values.items()})
    data["description"] = f"{data.get('description', '')} ({describe})".strip()
    return "\n".join(f"# {line}".rstrip() for line in header) + "\n" + yaml.safe_dump(
        data, sort_keys=False)


def shown(device: Device, path: str, value: float) -> str:
    """A value in the unit its quantity is usually written in, for a header line."""
    number, unit = device.parameter_space.display(path, value)
    return f"{number:.10g} {unit}".strip()


def optimal_drive(frequency: float, dc: float, ac: float) -> dict[str, str]:
    """An optimum's drive as quantity texts a study takes (`frequency:`, `drives:`),
    exact."""
    return {name: str(exact_text(value, unit)) for name, value, unit in
            (("frequency", frequency, "Hz"), ("dc", dc, "V"), ("ac", ac, "V"))}


def optimal_device(study, designed: Mapping[str, float], tied: Mapping[str, str],
                   derived: Mapping[str, str], record: Mapping[str, str],
                   provenance: list[str]) -> str:
    """The optimum of an optimize study as a device file: `designed` every parameter the
    design sets and every rating that follows from it (SI, by path), `tied` the tied
    parameters (path -> its variable), `derived` why a rating changed (path -> reason),
    `record` the drive and `provenance` the lines saying where it came from."""
    device = study.device
    lines = []
    for path, value in designed.items():
        why = (f" (tied to {tied[path]})" if path in tied
               else f" ({derived[path]})" if path in derived else "")
        lines.append(f"  {path} = {shown(device, path, value)}{why}")
    header = [f"{device.config.name}: the optimum of flapopt study {study.name} "
              "(problem optimize)", *provenance,
              "the optimal drive (a study's, not a device value): "
              + ", ".join(f"{key} {value}" for key, value in record.items()),
              "designed values (written below in SI, to round-trip exactly):", *lines,
              f"everything else as in {study.device_path.name} with the study's "
              "device_overrides"]
    return device_text(study, designed, header, f"the optimum of study {study.name}")
