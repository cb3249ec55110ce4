"""Units at the edges: quantity strings such as '24.7 um' parsed to SI floats with pint."""

from __future__ import annotations

import functools

import pint

ureg = pint.UnitRegistry()


class UnitError(ValueError):
    """A value whose unit is missing, unknown or of the wrong dimension."""


@functools.cache
def _reference(si_unit: str) -> pint.Quantity:
    return ureg.Quantity(1.0, si_unit)


def to_si(value: object, si_unit: str, kind: str, example: str) -> float:
    """Parse a quantity string and return its magnitude in `si_unit`.

    `kind` names the expected dimension for messages ("a length") and `example` shows a
    valid value ("24.7 um"). A bare number is accepted only for dimensionless quantities.
    """
    reference = _reference(si_unit)
    if isinstance(value, bool):
        raise UnitError(f"expected {kind} such as '{example}', got {value!r}")
    if isinstance(value, int | float):
        if reference.dimensionless:
            return float(value)
        raise UnitError(f"expected {kind} with a unit, such as '{example}', got {value!r}")
    if not isinstance(value, str):
        raise UnitError(f"expected {kind} such as '{example}', got {value!r}")
    try:
        quantity = ureg.Quantity(value)
    except (pint.errors.PintError, ValueError, SyntaxError, TypeError, AttributeError) as err:
        raise UnitError(f"cannot read {value!r} as {kind} (such as '{example}'): {err}") from None
    if not isinstance(quantity, pint.Quantity):
        quantity = ureg.Quantity(float(quantity), "dimensionless")
    if quantity.unitless and not reference.dimensionless:
        raise UnitError(f"expected {kind} with a unit, such as '{example}', got {value!r}")
    if quantity.dimensionality != reference.dimensionality:
        raise UnitError(
            f"expected {kind} such as '{example}', got {value!r} "
            f"(dimension {quantity.dimensionality}, expected {reference.dimensionality})"
        )
    return float(quantity.to(si_unit).magnitude)
