"""The settings reference (`docs/settings.md`, `flapopt schema --markdown`), generated
from the pydantic models: for every problem kind's study `settings` and every device
kind's file, one table per model with each field's dotted path, type, unit (the SI unit
of its `flapopt.schema.quantity` metadata and an example of what a file holds), default
and description (the sentence of the model's docstring that names the field, else what
the quantity is). Nested models get their own table under their path."""

from __future__ import annotations

import re
import types
import typing
from collections.abc import Iterator, Mapping, Sequence
from typing import Any, Literal, Union

import annotated_types
from pydantic import BaseModel
from pydantic.fields import FieldInfo

from flapopt.schema import UnitTag

#: the command that writes the reference
REGENERATE = "flapopt schema --markdown > docs/settings.md"

#: bounds of a number or a length, in the order they are shown
_BOUNDS = ((annotated_types.Gt, "gt", "> {}"), (annotated_types.Ge, "ge", ">= {}"),
           (annotated_types.Lt, "lt", "< {}"), (annotated_types.Le, "le", "<= {}"),
           (annotated_types.MinLen, "min_length", "length >= {}"),
           (annotated_types.MaxLen, "max_length", "length <= {}"))


def _metadata(annotation: Any) -> tuple[Any, list[Any]]:
    """The type inside `Annotated[...]` and its metadata."""
    found: list[Any] = []
    while typing.get_origin(annotation) is typing.Annotated:
        annotation, *extra = typing.get_args(annotation)
        found.extend(extra)
    return annotation, found


def _is_union(annotation: Any) -> bool:
    return typing.get_origin(annotation) in (Union, types.UnionType)


def _unit(annotation: Any, metadata: list[Any]) -> UnitTag | None:
    """The unit of a field (or of the quantity inside its `X | None`): a `quantity(...)`,
    or the tag pydantic keeps of it on the field."""
    inner, more = _metadata(annotation)
    candidates = metadata + more
    if _is_union(inner):
        candidates += [m for arg in typing.get_args(inner) for m in _metadata(arg)[1]]
    return next((m for m in candidates if isinstance(m, UnitTag)), None)


def _bounds(metadata: list[Any]) -> list[str]:
    shown = []
    for cls, attribute, text in _BOUNDS:
        for item in metadata:
            if isinstance(item, cls):
                shown.append(text.format(getattr(item, attribute)))
    return shown


def _type_name(annotation: Any, metadata: Sequence[Any] = ()) -> str:
    """A type as a reader of a YAML file meets it (a quantity as 'quantity')."""
    annotation, more = _metadata(annotation)
    if any(isinstance(m, UnitTag) for m in [*metadata, *more]):
        return "quantity"
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if annotation is type(None):
        return "null"
    if origin is Literal:
        return " \\| ".join(repr(a) for a in args)
    if _is_union(annotation):
        return " \\| ".join(_type_name(a) for a in args)
    if origin is list:
        return f"list of {_type_name(args[0])}"
    if origin is dict:
        return f"mapping of {_type_name(args[0])} to {_type_name(args[1])}"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation.__name__
    if annotation is Any:
        return "any"
    return getattr(annotation, "__name__", str(annotation))


def _nested(annotation: Any, path: str) -> Iterator[tuple[str, type[BaseModel]]]:
    """The models a field holds, each with the path of its fields' parent."""
    annotation, _ = _metadata(annotation)
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if _is_union(annotation):
        for arg in args:
            yield from _nested(arg, path)
    elif origin is list:
        yield from _nested(args[0], f"{path}.<i>")
    elif origin is dict:
        yield from _nested(args[1], f"{path}.<{_key_name(args[0])}>")
    elif isinstance(annotation, type) and issubclass(annotation, BaseModel):
        yield path, annotation


def _key_name(annotation: Any) -> str:
    annotation, _ = _metadata(annotation)
    return "key" if typing.get_origin(annotation) is Literal else "name"


def _default(info: FieldInfo, unit: UnitTag | None) -> str:
    if info.is_required():
        return "required"
    value = info.get_default(call_default_factory=True)
    if isinstance(value, BaseModel):
        return "its defaults"
    if unit is not None and isinstance(value, float):
        return f"{value:g} {unit.si_unit}"
    if value in ({}, []):
        return "empty"
    return "none" if value is None else f"`{value!r}`"


def _docstring(model: type[BaseModel]) -> str:
    """The model's own docstring, on one line (none if it only inherits one)."""
    text = model.__dict__.get("__doc__") or ""
    return " ".join(text.split())


def _sentences(text: str) -> list[str]:
    return [s for s in re.split(r"(?<!e\.g\.)(?<!i\.e\.)(?<=[.;])\s+(?=[`A-Z(])", text) if s]


def _mentions(sentence: str, name: str) -> bool:
    return re.search(rf"`{re.escape(name)}(`|[:= .(\[])", sentence) is not None


def _description(model: type[BaseModel], name: str, info: FieldInfo,
                 unit: UnitTag | None) -> str:
    """The field's description, else the sentence of the docstring of the model that
    declares it naming it (unless that is all of the docstring shown above the table),
    else what the quantity is."""
    if info.description:
        return info.description
    owner = next((cls for cls in model.__mro__ if name in cls.__dict__.get(
        "__annotations__", {})), model)
    found = [s for s in _sentences(_docstring(owner)) if _mentions(s, name)]
    if found and found[0] != _docstring(model):
        return found[0]
    return unit.kind if unit else ""


def _cell(text: str) -> str:
    """A table cell: one line (a docstring's line breaks as spaces), pipes escaped."""
    return " ".join(text.split()).replace("|", "\\|").replace("\\\\|", "\\|")


def _table(model: type[BaseModel], path: str) -> list[str]:
    rows = ["| path | type | unit | default | description |",
            "| --- | --- | --- | --- | --- |"]
    described: dict[str, str] = {}  # a sentence already shown -> the field it was shown for
    for name, info in model.model_fields.items():
        unit = _unit(info.annotation, list(info.metadata))
        kind = _type_name(info.annotation, list(info.metadata))
        bounds = _bounds(list(info.metadata) + _metadata(info.annotation)[1])
        if bounds:
            kind += f" ({', '.join(bounds)})"
        shown_unit = f"{unit.si_unit} (e.g. `{unit.example}`)" if unit else ""
        text = _description(model, name, info, unit)
        if text and text in described and text != (unit.kind if unit else ""):
            text = f"as for `{path}{described[text]}`"
        else:
            described.setdefault(text, name)
        rows.append(f"| `{path}{name}` | {_cell(kind)} | {shown_unit} | "
                    f"{_cell(_default(info, unit))} | "
                    f"{_cell(text)} |")
    return rows


def model_sections(root: type[BaseModel], prefix: str, level: int) -> list[str]:
    """One table per model reachable from `root`, depth first, under headings of `level`
    naming each model's path (a model met again refers to its first table)."""
    lines: list[str] = []
    seen: dict[type[BaseModel], str] = {}

    def visit(model: type[BaseModel], path: str) -> None:
        shown = path.rstrip(".") or prefix
        if model in seen:
            lines.extend([f"{'#' * level} `{shown}`", "",
                          f"A `{model.__name__}`, as at `{seen[model]}`.", ""])
            return
        seen[model] = shown
        lines.extend([f"{'#' * level} `{shown}` ({model.__name__})", ""])
        doc = _docstring(model)
        if doc:
            lines.extend([doc, ""])
        lines.extend(_table(model, path))
        lines.append("")
        for name, info in model.model_fields.items():
            for inner, nested in _nested(info.annotation, f"{path}{name}"):
                visit(nested, f"{inner}.")

    visit(root, "")
    return lines


def markdown(problem_kinds: Mapping[str, Any],
             device_kinds: Mapping[str, Any] | None = None) -> str:
    """The settings reference: every problem kind's `settings` (`flapopt.problems.KINDS`,
    given by the caller: loading is below the problem kinds) and every device kind's file
    (by default flapopt's own kinds of the registry, not those a test registers)."""
    if device_kinds is None:
        from flapopt.devices import kinds

        device_kinds = {name: kind for name, kind in kinds().items()
                        if kind.schema.__module__.startswith("flapopt.")}
    lines = ["# Settings reference", "",
             f"Generated from the pydantic models (`{REGENERATE}`); do not edit by hand.",
             "Quantities are strings with a unit (`'35 Hz'`, `'2.5 deg'`), converted to the SI",
             "unit shown; a default of a quantity is given in SI. A path `a.<i>` is an item",
             "of the list `a`, `a.<name>` an entry of the mapping `a`.", "",
             "## Problem kinds (a study's `settings:`)", ""]
    for name in sorted(problem_kinds):
        lines.extend([f"### `problem: {name}`", ""])
        lines.extend(model_sections(problem_kinds[name].Settings, "settings", 4))
    lines.extend(["## Device kinds (a device file)", ""])
    for name in sorted(device_kinds):
        kind = device_kinds[name]
        lines.extend([f"### `model: {name}`", "", f"{kind.description}.", ""])
        lines.extend(model_sections(kind.schema, "device file", 4))
    return "\n".join(lines).rstrip("\n") + "\n"
