"""JSON Schemas of the input files, for editor completion (`flapopt schema`): a problem
kind's study `settings`, or a device file of one device kind (its `model:`). Quantities
appear as strings with their unit (`flapopt.schema.quantity`)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from flapopt.schema import ConfigError
from flapopt.units import excerpt

#: the name that asks for a device file's schema rather than a problem kind's settings
DEVICE = "device"


def settings_schema(kind: str, problem_kinds: Mapping[str, Any]) -> dict[str, Any]:
    """The JSON Schema of the `settings` of problem kind `kind`; ConfigError listing the
    kinds if it is none."""
    if kind not in problem_kinds:
        raise ConfigError(f"KIND: unknown {excerpt(kind)}; expected a problem kind "
                          f"{sorted(problem_kinds)} or {DEVICE!r}")
    return problem_kinds[kind].Settings.model_json_schema()


def device_schema(model: str | None) -> dict[str, Any]:
    """The JSON Schema of a device file of device kind `model`; ConfigError listing the
    device kinds if it is none (or not given: each kind has its own schema)."""
    from flapopt.devices import kinds

    known = sorted(kinds())
    if model is None:
        raise ConfigError(f"--kind: required with {DEVICE!r} (each device kind has its own "
                          f"schema); expected one of {known}")
    if model not in known:
        raise ConfigError(f"--kind: unknown device kind {excerpt(model)}; expected one of {known}")
    return kinds()[model].schema.model_json_schema()
