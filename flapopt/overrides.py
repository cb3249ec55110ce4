"""Command-line overrides of a study document: `--set path=value`.

`path` is a dotted path into the study's mapping (after its `extends` are merged), e.g.
`settings.mesh.intervals`; `value` is read as YAML (`60`, `"120 V"`, `[a, b]`, `{k: v}`).
The keys of `device_overrides` are dotted paths into the device file themselves, so
`device_overrides.wing.pitch_hinge.width` sets its key `wing.pitch_hinge.width`.
The overridden mapping is then validated exactly as the file would be: the schema, not
this module, decides whether a value or a new key is allowed."""

from __future__ import annotations

import copy
from typing import Any

import yaml

from flapopt.schema import ConfigError
from flapopt.units import excerpt

#: the key that names another study file: resolved before the overrides apply
_RESOLVED_FIRST = "extends"
#: the mapping whose keys are dotted paths (into the device file)
_DOTTED_KEYS = "device_overrides"


def parse_set(text: str) -> tuple[str, Any]:
    """One `--set path=value` as (path, value); ConfigError naming --set otherwise."""
    path, sep, raw = text.partition("=")
    path = path.strip()
    if not sep:
        raise ConfigError(f"--set: expected path=value such as settings.mesh.intervals=60, "
                          f"got {excerpt(text)}")
    parts = path.split(".")
    if not path or not all(part.strip() for part in parts):
        raise ConfigError(f"--set: expected a dotted path before '=' such as "
                          f"settings.mesh.intervals, got {excerpt(path)}")
    if parts[0] == _RESOLVED_FIRST:
        raise ConfigError(f"--set {path}: `extends` is resolved before the overrides; "
                          "override the fields it supplies instead")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError as err:
        problem = getattr(err, "problem", None) or "not valid YAML"
        raise ConfigError(f"--set {path}: the value is not a YAML value ({problem}): "
                          f"{excerpt(raw)}") from None
    return path, value


def apply_sets(data: dict[str, Any], sets: list[tuple[str, Any]]) -> dict[str, Any]:
    """A copy of a study mapping with each (path, value) set in turn; a missing mapping
    on the way is created; ConfigError naming the path if it runs through a value that is
    not a mapping."""
    result = copy.deepcopy(data)
    for path, value in sets:
        node = result
        *parents, last = _keys(path)
        for depth, part in enumerate(parents):
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                through = ".".join(parents[:depth + 1])
                raise ConfigError(f"--set {path}: {through} is {excerpt(child)}, not a "
                                  "mapping; cannot set a key inside it")
            node = child
        node[last] = copy.deepcopy(value)
    return result


def _keys(path: str) -> list[str]:
    """The keys a dotted path goes through: each part, but the rest of the path as one
    key inside `device_overrides`."""
    first, _, rest = path.partition(".")
    return [first, rest] if first == _DOTTED_KEYS and rest else path.split(".")
