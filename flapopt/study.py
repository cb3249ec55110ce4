"""Study files: which device, which problem kind, and its settings.

    name: lf1203_freqresp
    device: ../devices/lf1203.yaml      # relative to the study file
    device_overrides: {...}             # optional: device values replaced by dotted path
    problem: freqresp
    settings: {...}                     # validated by the problem kind's own schema
    extends: hover.yaml                 # optional: another study file this one varies

A study that `extends` another takes its fields, with its own fields replacing them and
its `settings` and `device_overrides` merged into the other's key by key (a key given
here replaces the whole value there); the other's `device` stays relative to its file.
A chain of `extends` holds at most `MAX_EXTENDS` files and no cycle; the file that
would make it longer, or close the cycle, is the one named.

A relative path in a study file (`device`, `extends`) is relative to the folder of the
real file it is written in, with symbolic links resolved — the folder a link to the file
or to its folder points to, not the folder of the link — so a study means the same
whichever link it is reached through (as `..` already does in a path through a linked
folder).
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel

from flapopt.config import Inputs, load_device_with_overrides, validate, validate_device
from flapopt.device import Device
from flapopt.devices import schema_for
from flapopt.documents import document_of, given_values
from flapopt.overrides import apply_sets
from flapopt.schema import ConfigError, StrictModel
from flapopt.units import excerpt


def plain_name(name: str) -> str:
    """A study name is the name of its result folder under results/: letters, digits,
    '_', '-' and '.', starting with a letter or digit, at most 100 characters (no path
    separators, not empty, not '.' or '..')."""
    if not _PLAIN_NAME.fullmatch(name):
        raise ValueError("expected a plain name of letters, digits, '_', '-' and '.', "
                         f"starting with a letter or digit (at most 100), got {excerpt(name)}")
    return name


_PLAIN_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,99}")
#: most study files in one chain of `extends`, the study itself included
MAX_EXTENDS = 32


class StudyFile(StrictModel):

    name: Annotated[str, AfterValidator(plain_name)]
    extends: str | None = None
    description: str = ""
    device: str | None = None
    device_overrides: dict[str, Any] = {}
    problem: str
    settings: dict[str, Any] = {}


@dataclass(frozen=True)
class Execution:
    """How this run executes, from the command line: `workers` (overrides the study's
    executor: 1 serial, more a local Dask cluster), `resume` / `retry_failed` (continue
    from the checkpoint, recomputing failed points too) and where the checkpoint lives."""

    workers: int | None = None
    resume: bool = False
    retry_failed: bool = False
    checkpoint: Path | None = None


@dataclass(frozen=True)
class Study:
    name: str
    description: str
    path: Path
    device_path: Path | None
    device_file: str | None
    device: Device | None
    problem: str
    settings: BaseModel
    device_overrides: dict[str, Any] = field(default_factory=dict)
    execution: Execution = Execution()
    #: the files read to load it, each once: every device of the run is built from these
    inputs: Inputs = field(default_factory=Inputs)

    def device_with(self, overrides: dict[str, Any], source: str) -> Device:
        """The study's device with further values replaced (e.g. a what-if variant), from
        the device file as read when the study was loaded."""
        assert self.device_path is not None, "a study without a device has no variants"
        return _device(self.device_path, {**self.device_overrides, **overrides}, source,
                       self.inputs)

    def resolved(self) -> dict[str, Any]:
        """Everything the study ran with, in SI: for config.resolved.json (`inputs`: the
        SHA-256 of every file read, by path relative to the study file's folder)."""
        return {"study": self.name, "problem": self.problem,
                "device_file": self.device_file,
                "device_overrides": self.device_overrides,
                "settings": self.settings.model_dump(),
                "device": None if self.device is None else self.device.config.model_dump(),
                "inputs": self.inputs.record(self.path.parent)}


def load_study(path: str | Path, problem_kinds: Mapping[str, Any],
               sets: Sequence[tuple[str, Any]] = ()) -> Study:
    """Load and validate a study and its device; errors name the field. `sets` are
    (dotted path, value) overrides of the study document (`flapopt run --set`), applied
    after its `extends` are merged and before anything is validated."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: " + ("is a folder, expected a YAML file" if path.is_dir()
                                         else "file not found"))
    inputs = Inputs()
    return study_of(apply_sets(_study_mapping(path, (), inputs), list(sets)), path,
                    problem_kinds, inputs)


def study_of(document: dict[str, Any], path: Path, problem_kinds: Mapping[str, Any],
             inputs: Inputs, si_values: bool = False) -> Study:
    """A study document (a study file's mapping with its `extends` merged) validated as
    the study at `path`: relative paths in it are relative to `path`'s folder, errors
    name `path`, and its device is read into `inputs` unless they hold it already (a
    document given in Python). `si_values`: the settings' quantities may be bare SI
    numbers (a config.resolved.json)."""
    spec = validate(StudyFile, document, str(path))
    if spec.problem not in problem_kinds:
        raise ConfigError(f"{path}: problem: unknown problem kind {excerpt(spec.problem)}; "
                          f"expected one of {sorted(problem_kinds)}")
    kind = problem_kinds[spec.problem]
    device_path = device = None
    if spec.device is not None:
        device_path = (path.resolve().parent / spec.device).resolve()
        if not (inputs.holds(device_path) or device_path.is_file()):
            raise ConfigError(f"{path}: device: device file not found: {device_path}")
        device = _device(device_path, spec.device_overrides, f"{path}: device_overrides",
                         inputs)
    elif kind.NEEDS_DEVICE:
        raise ConfigError(f"{path}: device: required by problem kind {spec.problem!r}")
    elif spec.device_overrides:
        raise ConfigError(f"{path}: device_overrides: given without a device")
    try:
        settings = validate(kind.Settings, spec.settings, str(path), si_values)
    except ConfigError as err:
        prefix = f"{path}: "
        raise ConfigError(f"{prefix}settings.{str(err).removeprefix(prefix)}") from None
    study = Study(spec.name, spec.description, path, device_path, spec.device, device,
                  spec.problem, settings, spec.device_overrides, inputs=inputs)
    kind.check(study)
    return study


def _study_mapping(path: Path, chain: tuple[Path, ...], inputs: Inputs) -> dict[str, Any]:
    """A study file's mapping with what it `extends` merged in (see the module text);
    `chain` the real paths of the files that extend it."""
    data = inputs.mapping(path)
    base_name = data.get("extends") if isinstance(data, dict) else None
    if base_name is None:
        return data
    if not isinstance(base_name, str):
        raise ConfigError(f"{path}: extends: expected the path of a study file, got "
                          f"{excerpt(str(base_name))}")
    if "name" not in data:
        raise ConfigError(f"{path}: name: required in a study that extends another (it "
                          "names the results folder, which must not be the other's)")
    real = path.resolve()
    if len(chain) + 1 >= MAX_EXTENDS:
        raise ConfigError(f"{path}: extends: {excerpt(base_name)} would make a chain of "
                          f"more than {MAX_EXTENDS} study files (this is file "
                          f"{len(chain) + 1} of the chain); at most {MAX_EXTENDS}")
    base_path = (real.parent / base_name).resolve()
    if base_path in (*chain, real):
        raise ConfigError(f"{path}: extends: {excerpt(base_name)} extends this file again "
                          "(a cycle)")
    if not base_path.is_file():
        raise ConfigError(f"{path}: extends: study file not found: {base_path}")
    base = _study_mapping(base_path, (*chain, real), inputs)
    if isinstance(base.get("device"), str):   # relative to this file from now on
        base["device"] = os.path.relpath(base_path.parent / base["device"], real.parent)
    merged = {**base, **data}
    for key in ("settings", "device_overrides"):
        if isinstance(base.get(key), dict) and isinstance(data.get(key), dict):
            merged[key] = {**base[key], **data[key]}
    merged.pop("extends")
    return merged


def device_study(device_path: Path, device: Device, problem: str, settings: BaseModel,
                 name: str, inputs: Inputs) -> Study:
    """A study of one device file (read into `inputs`) with validated settings, as a
    command line builds it (e.g. `flapopt static`)."""
    return Study(name, "", Path(device_path), Path(device_path).resolve(), str(device_path),
                 device, problem, settings, inputs=inputs)


def _device(path: Path, overrides: dict[str, Any], source: str, inputs: Inputs) -> Device:
    return Device.from_config(load_device_with_overrides(
        path, overrides, source if overrides else str(path), inputs))


#: the file of a result folder that records the study it ran
RESOLVED_FILE = "config.resolved.json"


def load_resolved(path: str | Path, problem_kinds: Mapping[str, Any],
                  study_folder: str | Path | None = None) -> Study:
    """The study a result folder ran (its config.resolved.json, or that file), to run
    again: its settings as given (`given_values` of the SI dump, read with bare numbers
    as SI), its device from its device file when that file, relative to `study_folder`
    (the folder of the study file that ran; default the result folder), is still the
    one the run read (same SHA-256), and otherwise from the device recorded in SI (the
    same device, read from this run's record instead of a file). Other files a study
    names (a freqresp study's `compare` devices) are relative to `study_folder` too."""
    path = Path(path)
    file = path / RESOLVED_FILE if path.is_dir() else path
    source = str(file)
    try:
        config = json.loads(file.read_text())["config"]
        name, problem = config["study"], config["problem"]
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise ConfigError(f"{source}: expected the config.resolved.json of a flapopt result "
                          f"({type(err).__name__}: {excerpt(str(err))})") from None
    if problem not in problem_kinds:
        raise ConfigError(f"{source}: problem: unknown problem kind {excerpt(problem)}")
    folder = Path(study_folder) if study_folder is not None else file.parent
    study_path = folder / f"{name}.yaml"
    inputs = Inputs()
    document: dict[str, Any] = {
        "name": name, "problem": problem,
        "settings": given_values(problem_kinds[problem].Settings, config["settings"])}
    device_file = config.get("device_file")
    if device_file is not None:
        recorded = config.get("inputs", {}).get(os.path.normpath(device_file))
        device_path = (folder / device_file).resolve()
        if recorded is not None and device_path.is_file():
            inputs.mapping(device_path)      # read once, into this run's inputs
        if recorded is not None and inputs.digest(device_path) == recorded:
            document.update(device=device_file,
                            device_overrides=config.get("device_overrides", {}))
        else:
            dump = config["device"]
            recorded_device = validate_device(given_values(schema_for(dump), dump),
                                              f"{source}: device", si_values=True)
            stand_in = folder / f"<{name} device>"
            inputs = Inputs()                # not the changed file it may have read
            inputs.provide(stand_in, document_of(recorded_device))
            document["device"] = str(stand_in.resolve())
    return study_of(document, study_path, problem_kinds, inputs, si_values=True)
