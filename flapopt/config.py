"""Loading configs: YAML files read safely (`flapopt.yaml_input`), validated against the
schema of their device kind (`flapopt.devices`), values replaced by dotted path. Anything
wrong (a missing or wrong unit, a non-positive length, an unknown key, a YAML syntax
error, a mechanism that cannot assemble) raises one :class:`ConfigError` that names the
field and what was expected.

A run reads each input file once, into its `Inputs`, and builds everything from that copy
(every sweep point's device, on any worker), so a file edited or deleted during the run
changes nothing.
"""

from __future__ import annotations

import copy
import hashlib
import json
import os
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from flapopt.devices import schema_for
from flapopt.schema import SI_VALUES, ConfigError, DeviceBase, FieldError
from flapopt.yaml_input import YamlInputError, parse_yaml_mapping, read_input_bytes


def _format_location(loc: tuple[Any, ...]) -> str:
    parts = [str(p) for p in loc if not (isinstance(p, str) and p in {"table", "rectangle",
                                                                        "given", "layers"})]
    parts = [p if len(p) <= 60 else p[:60] + "..." for p in parts
             if not p.startswith(("function-", "literal["))]
    return ".".join(parts) or "(top level)"


def _explain(error: ErrorDetails) -> str:
    message = error["msg"].removeprefix("Value error, ")
    if error["type"] == "extra_forbidden":
        message = "unknown key"
    elif error["type"] == "missing":
        message = "required field is missing"
    return message


def validate(model: type[BaseModel], data: dict[str, Any], source: str,
             si_values: bool = False) -> Any:
    """Validate `data` against a schema; raise one ConfigError naming the first bad field.
    `si_values`: a quantity given as a bare number is its SI value (a document flapopt
    wrote in SI, such as config.resolved.json; see `flapopt.schema.SI_VALUES`)."""
    try:
        return model.model_validate(data, context={SI_VALUES: True} if si_values else None)
    except FieldError as err:
        raise ConfigError(f"{source}: {err.field}: {err}") from None
    except ValidationError as err:
        first = err.errors()[0]
        cause = first.get("ctx", {}).get("error")
        where = _format_location(first["loc"])
        if isinstance(cause, FieldError):    # a field of the model at `loc`
            field = cause.field if where == "(top level)" else f"{where}.{cause.field}"
            raise ConfigError(f"{source}: {field}: {cause}") from None
        raise ConfigError(f"{source}: {where}: {_explain(first)}") from None


def validate_device(data: dict[str, Any], source: str, si_values: bool = False) -> DeviceBase:
    """A device mapping validated against the schema of its kind (its `model` key);
    `si_values` as for `validate`."""
    try:
        schema = schema_for(data)
    except KeyError as err:
        raise ConfigError(f"{source}: model: {err.args[0]}") from None
    return validate(schema, data, source, si_values)


def with_overrides(data: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """A copy of a YAML mapping with values replaced by dotted path
    ('wing.pitch_hinge.width': '2 mm'); a value may be a whole mapping."""
    result = copy.deepcopy(data)
    for path, value in overrides.items():
        node = result
        *parents, last = path.split(".")
        for part in parents:
            child = node.get(part)
            if not isinstance(child, dict):
                child = node[part] = {}
            node = child
        node[last] = copy.deepcopy(value)
    return result


class Inputs:
    """The input files of one run, each read once and kept: its YAML mapping and the
    SHA-256 of the bytes read, by absolute path. Every later use takes a copy of that
    mapping (a sweep point's device, a Dask worker's, the calibrated device file), so
    editing or deleting a file during the run changes nothing; it travels with the study
    to the workers."""

    def __init__(self) -> None:
        self._files: dict[str, tuple[str, dict[str, Any]]] = {}

    def mapping(self, path: str | Path) -> dict[str, Any]:
        """A copy of the mapping of a YAML file, read now if this run has not read it
        yet; errors name the file as given."""
        key = os.path.abspath(path)
        if key not in self._files:
            try:
                raw = read_input_bytes(Path(key))
                self._files[key] = (hashlib.sha256(raw).hexdigest(), parse_yaml_mapping(raw))
            except YamlInputError as err:
                raise ConfigError(f"{path}: {err}") from None
        return copy.deepcopy(self._files[key][1])

    def provide(self, path: str | Path, mapping: dict[str, Any]) -> None:
        """Hold a document given in Python as if read from `path` (which need not exist),
        with the SHA-256 of its canonical JSON."""
        text = json.dumps(mapping, sort_keys=True, default=str).encode()
        self._files[os.path.abspath(path)] = (hashlib.sha256(text).hexdigest(),
                                              copy.deepcopy(mapping))

    def holds(self, path: str | Path) -> bool:
        """Whether this run has read, or been given, the document of `path`."""
        return os.path.abspath(path) in self._files

    def digest(self, path: str | Path) -> str | None:
        """The SHA-256 of the document of `path` as this run read it, None if it did not."""
        entry = self._files.get(os.path.abspath(path))
        return None if entry is None else entry[0]

    def record(self, folder: Path) -> dict[str, str]:
        """What was read: each file's path relative to `folder` -> SHA-256 of its bytes."""
        return {os.path.relpath(key, os.path.abspath(folder)): digest
                for key, (digest, _) in self._files.items()}


def load_device_with_overrides(path: str | Path, overrides: dict[str, Any],
                               source: str, inputs: Inputs | None = None) -> DeviceBase:
    """A device YAML file with values replaced by dotted path, validated; errors name
    `source` and the field. The file is read once per `inputs` (once per run)."""
    data = (inputs or Inputs()).mapping(path)
    return validate_device(with_overrides(data, overrides), source)


def load_device(path: str | Path, inputs: Inputs | None = None) -> DeviceBase:
    """Load and validate a device YAML file (read once per `inputs`)."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"{path}: " + ("is a folder, expected a YAML file" if p.is_dir()
                                         else "file not found"))
    return validate_device((inputs or Inputs()).mapping(p), str(path))
