"""How a field of the design NLP's `Limits` (`flapopt.optimize.constraints`) is declared:
the one declaration of a limit. The dataclass field gives its name and its SI value (None:
not imposed); its metadata says what serves it — a constraint provider of a device kind
(the provider names it, `ConstraintProvider.limit`), the NLP itself, or nothing because
it is a setting of other rows — and, for a limit a study states, how it is stated (`Stated`:
the quantity type with its unit and bounds, the study's default, the description of the
settings reference and `flapopt schema`). The study's `limits:` settings are generated
from these declarations (`flapopt.problems.design_settings.limit_settings_model`)."""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any, Literal

#: what serves a field of `Limits`: a device kind's constraint provider, the NLP itself
#: (drive and performance rows), or nothing (a setting of a limit's rows or of a row that
#: always applies; never requested itself)
Server = Literal["provider", "nlp", "setting"]

#: the key of a `Declaration` in a `Limits` field's metadata
DECLARATION = "flapopt.limit"


@dataclass(frozen=True)
class Stated:
    """How a study states a field of `Limits`: the `limits:` field of the same name, of
    type `annotation` (a type form: `Annotated[float, ...]` with a `flapopt.schema`
    quantity's unit or number bounds; the study's value is its SI value), with the study's
    `default` (when None, the field may be left out or null: not imposed) and the
    `description` its documentation shows (None: what the quantity is)."""

    annotation: Any
    description: str | None = None
    default: float | None = None


@dataclass(frozen=True)
class Declaration:
    """What serves a field of `Limits` and how a study states it (None: it does not by
    this name; `limits_from` resolves it)."""

    served_by: Server
    stated: Stated | None


def limit(stated: Stated | None = None, *,
          served_by: Literal["provider", "nlp"] = "provider") -> Any:
    """A `Limits` field that is a limit: None (not imposed) unless given, served by a
    constraint provider of the same `limit` name (or by the NLP itself)."""
    return field(default=None, metadata={DECLARATION: Declaration(served_by, stated)})


def setting(default: object, stated: Stated | None = None) -> Any:
    """A `Limits` field that is a setting of other rows, never a limit requested itself."""
    return field(default=default, metadata={DECLARATION: Declaration("setting", stated)})


def declarations(limits: type) -> dict[str, Declaration]:
    """Every field of a `Limits` dataclass (or a subclass) with its declaration, in order."""
    return {f.name: f.metadata[DECLARATION] for f in fields(limits)}


def fields_served_by(limits: type, server: Server) -> tuple[str, ...]:
    """The fields of a `Limits` dataclass that `server` serves."""
    return tuple(name for name, declared in declarations(limits).items()
                 if declared.served_by == server)


def stated_limits(limits: type) -> dict[str, Stated]:
    """The fields of a `Limits` dataclass a study states by name, in order."""
    return {name: declared.stated for name, declared in declarations(limits).items()
            if declared.stated is not None}
