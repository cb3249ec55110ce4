"""Documents (the mappings a YAML file holds) from validated models and back: a device or
settings object as the document that validates to it again, with every quantity as an
exact text in its SI unit; and the values of a full SI dump (config.resolved.json) that a
study actually gave.

A schema's validators may depend on which fields a document gives, not only on their
values (a serial executor refuses a given `workers`; buckling limits apply by default
only to devices that provide them), so a document is never a full dump: `document_of`
keeps the fields the object was given (`model_fields_set`), `given_values` drops from a
dump every value equal to its field's default."""

from __future__ import annotations

import math
import typing
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel
from pydantic.fields import FieldInfo

from flapopt.schema import UnitTag


def unit_tag(info: FieldInfo) -> UnitTag | None:
    """The unit tag of a quantity field (`Annotated[float, quantity(...)]`, optional or
    not), None for any other field."""
    candidates = list(info.metadata)
    for arg in typing.get_args(info.annotation):
        candidates.extend(getattr(arg, "__metadata__", ()))
    return next((m for m in candidates if isinstance(m, UnitTag)), None)


def exact_text(value: float, si_unit: str) -> str | float:
    """A SI value as a quantity text that reads back to the same float (`repr`), or the
    number itself when it has no unit."""
    return f"{float(value)!r} {si_unit}" if si_unit else float(value)


def document_of(model: BaseModel) -> dict[str, Any]:
    """The document that validates to `model` again: the fields it was given, quantities
    as exact texts in their SI unit, nested models likewise."""
    out: dict[str, Any] = {}
    for name in type(model).model_fields:
        if name not in model.model_fields_set:
            continue
        info = type(model).model_fields[name]
        out[name] = _document_value(getattr(model, name), unit_tag(info))
    return out


def _document_value(value: Any, tag: UnitTag | None) -> Any:
    if isinstance(value, BaseModel):
        return document_of(value)
    if isinstance(value, Mapping):
        return {k: _document_value(v, tag) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_document_value(v, tag) for v in value]
    if tag is not None and isinstance(value, float) and math.isfinite(value):
        return exact_text(value, tag.si_unit)
    return value


def given_values(model: type[BaseModel], dump: Any) -> Any:
    """The values of a model's full dump (`model_dump()`, SI) that differ from their
    fields' defaults, nested models and lists and mappings of them likewise: the document
    a study gave, as far as a dump can tell (a value given equal to its default is
    dropped, which validates the same unless a validator refuses the field being given,
    and then the study could not have run)."""
    if not isinstance(dump, dict):
        return dump
    out: dict[str, Any] = {}
    for name, value in dump.items():
        info = model.model_fields.get(name)
        if info is None:
            out[name] = value
            continue
        if not info.is_required() and _dumped(info.get_default(call_default_factory=True)) \
                == value:
            continue
        out[name] = _given_in(info.annotation, value)
    return out


def _dumped(value: Any) -> Any:
    if isinstance(value, BaseModel):
        return value.model_dump()
    if isinstance(value, list | tuple):
        return [_dumped(v) for v in value]
    if isinstance(value, dict):
        return {k: _dumped(v) for k, v in value.items()}
    return value


def _given_in(annotation: Any, value: Any) -> Any:
    models = _models_in(annotation)
    if not models:
        return value
    if isinstance(value, dict):
        fitting = [m for m in models if set(value) <= set(m.model_fields)]
        if len(fitting) == 1:
            return given_values(fitting[0], value)
        if not fitting:    # a mapping of models (e.g. materials by name)
            return {k: _given_in(annotation, v) for k, v in value.items()}
        return value
    if isinstance(value, list):
        return [_given_in(annotation, v) for v in value]
    return value


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    found: list[type[BaseModel]] = []

    def walk(node: Any) -> None:
        if isinstance(node, type) and issubclass(node, BaseModel):
            found.append(node)
            return
        for arg in typing.get_args(node):
            walk(arg)

    walk(annotation)
    return found
