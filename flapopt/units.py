"""Units at the edges: quantity strings such as '24.7 um' parsed to SI floats with pint.

A quantity is one number followed by one unit expression (`24.7 um`, `10.02 mN*um*s`,
`328.29 uN/V`, `4.5e-22 m^3/V^3`); the number is never evaluated as arithmetic and the
text is at most `MAX_QUANTITY_LENGTH` characters. Every value must be finite.

Angles. pint treats the radian as dimensionless, so dimension alone cannot tell `2.5`
from `2.5 rad`. Each unit expression therefore also has an *angle exponent* (the power of
radian in its root units: 1 for `deg`, `rad`, `rpm`; -1 for `uN m/rad`; 0 for `mm`):
- an angle field (SI unit `rad`) needs an angle unit (`deg`, `rad`, ...), exponent 1;
- a cycle frequency (SI unit `Hz`) takes `Hz` or `1/s` as written and an angular
  frequency (`rad/s`, `deg/s`, `rpm`) converted by f = omega / (2 pi): 30 rad/s is
  4.775 Hz, 30 rpm is 0.5 Hz — never read as Hz;
- every other field takes its unit with the radian written where it cancels
  (`uN m/rad`, `rad/m`) or left out (`uN m`), but no other power of an angle.
"""

from __future__ import annotations

import functools
import math
import re
import sys
from pathlib import Path

import pint
import platformdirs


def pint_cache() -> Path:
    """The folder of flapopt's copy of pint's parsed unit definitions, in the user's
    cache folder (`~/.cache/flapopt/pint` on Linux, or under $XDG_CACHE_HOME)."""
    return platformdirs.user_cache_path("flapopt", appauthor=False) / "pint"


def _registry() -> pint.UnitRegistry:
    """pint's registry, with its parsed definitions cached in `pint_cache()` (it then
    builds in 17 ms instead of 140 ms). A cache folder that cannot be written is done
    without; a cache that cannot be read back (a damaged, emptied or foreign file) is
    cleared — it is flapopt's own folder — and built again, with a note."""
    folder = pint_cache()
    try:
        return pint.UnitRegistry(cache_folder=folder)
    except OSError:
        return pint.UnitRegistry()
    except Exception as err:  # noqa: BLE001 - whatever is wrong with a cache, rebuild it
        print(f"note: the unit definitions cached in {folder} could not be read "
              f"({type(err).__name__}); rebuilding them", file=sys.stderr, flush=True)
    for entry in folder.glob("*"):
        if entry.suffix in (".json", ".pickle") and entry.is_file():
            entry.unlink(missing_ok=True)
    try:
        return pint.UnitRegistry(cache_folder=folder)
    except Exception:  # noqa: BLE001 - a cache that cannot be rebuilt is done without
        return pint.UnitRegistry()


ureg = _registry()

#: longest quantity text accepted
MAX_QUANTITY_LENGTH = 100
#: longest excerpt of a bad input quoted in a message
MAX_ECHO = 60

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|[+-]?(?:inf|infinity|nan)"
_UNIT_NAME = r"[A-Za-zµμΩ°%_]+"
_EXPONENT = r"(?:\^|\*\*)\s*\(?-?\d{1,2}\)?"
_UNIT_FACTOR = rf"(?:{_UNIT_NAME}|\(\s*{_UNIT_NAME}(?:\s*(?:\*|/|\s)\s*{_UNIT_NAME})*\s*\))(?:\s*{_EXPONENT})?"  # noqa: E501
_UNIT_EXPRESSION = (rf"(?:1?\s*/\s*)?{_UNIT_FACTOR}(?:\s*(?:\*|/|·|\s)\s*{_UNIT_FACTOR})*")
_QUANTITY = re.compile(rf"^\s*({_NUMBER})\s*({_UNIT_EXPRESSION})?\s*$", re.IGNORECASE)


class UnitError(ValueError):
    """A value whose unit is missing, unknown or of the wrong dimension."""


def excerpt(value: object) -> str:
    """A short, safe description of a bad input for messages (never the whole of a large
    or nested value)."""
    if isinstance(value, str):
        text = value if len(value) <= MAX_ECHO else value[:MAX_ECHO] + "..."
        return repr(text)
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**30:
        return "a huge integer"
    if isinstance(value, bool | int | float) or value is None:
        return repr(value)
    return f"a {type(value).__name__}"


@functools.cache
def _reference(si_unit: str) -> pint.Unit:
    return ureg.parse_units(si_unit)


def angle_exponent(unit: pint.Unit) -> int:
    """The power of the radian in the root units of `unit` (1 for deg, -1 for 1/rad)."""
    total = 0.0
    for name, power in unit._units.items():
        # pint types an exponent as any number (Decimal and complex too); a unit's are real
        total += ureg.get_root_units(name)[1]._units.get("radian", 0) * power  # type: ignore[operator, assignment]
    return round(total)


def parse_quantity(value: str) -> tuple[float, pint.Unit | None]:
    """(number, unit or None) of a quantity text; UnitError if it is not one number
    followed by one unit expression."""
    if len(value) > MAX_QUANTITY_LENGTH:
        raise UnitError(f"quantity text longer than {MAX_QUANTITY_LENGTH} characters")
    match = _QUANTITY.match(value)
    if match is None:
        raise UnitError(f"cannot read {excerpt(value)}: expected one number followed by "
                        "one unit, such as '24.7 um' (no arithmetic)")
    number_text, unit_text = match.groups()
    try:
        number = float(number_text)
    except OverflowError:  # pragma: no cover - float() of a decimal string gives inf
        number = math.inf
    if not unit_text:
        return number, None
    try:
        text = unit_text.replace("·", "*").strip()
        unit = ureg.parse_units("1" + text if text.startswith("/") else text)
    except (pint.errors.PintError, ValueError, SyntaxError, TypeError, AttributeError,
            KeyError) as err:
        raise UnitError(f"unknown unit {excerpt(unit_text)}: {str(err)[:MAX_ECHO]}") from None
    return number, unit


def to_si(value: object, si_unit: str, kind: str, example: str) -> float:
    """Parse a quantity string and return its finite magnitude in `si_unit`.

    `kind` names the expected dimension for messages ("a length") and `example` shows a
    valid value ("24.7 um"). A bare number is accepted only for dimensionless quantities;
    angles follow the rules of the module docstring.
    """
    reference = _reference(si_unit)
    dimensionless = ureg.Quantity(1.0, reference).dimensionless
    reference_angle = angle_exponent(reference)
    if isinstance(value, bool):
        raise UnitError(f"expected {kind} such as '{example}', got {value!r}")
    if isinstance(value, int | float):
        if dimensionless and reference_angle == 0:
            return _finite(float(value), kind, value)
        raise UnitError(f"expected {kind} with a unit, such as '{example}', "
                        f"got {excerpt(value)}")
    if not isinstance(value, str):
        raise UnitError(f"expected {kind} such as '{example}', got {excerpt(value)}")
    number, unit = parse_quantity(value)
    _finite(number, kind, value)
    if unit is None or unit.dimensionless and not unit._units:
        if dimensionless and reference_angle == 0:
            return number
        raise UnitError(f"expected {kind} with a unit, such as '{example}', "
                        f"got {excerpt(value)}")
    quantity = ureg.Quantity(number, unit)
    if quantity.dimensionality != ureg.Quantity(1.0, reference).dimensionality:
        raise UnitError(
            f"expected {kind} such as '{example}', got {excerpt(value)} "
            f"(dimension {quantity.dimensionality}, expected "
            f"{ureg.Quantity(1.0, reference).dimensionality})")
    given_angle = angle_exponent(unit)
    if reference_angle == 1:
        if given_angle != 1:
            raise UnitError(f"expected {kind} with an angle unit (deg or rad), such as "
                            f"'{example}', got {excerpt(value)}")
    elif str(reference) == "hertz" and given_angle == 1:
        # an angular frequency: f = omega / (2 pi)
        return _finite(float(quantity.to("rad/s").magnitude) / (2.0 * math.pi), kind, value)
    elif given_angle not in (0, reference_angle):
        raise UnitError(f"expected {kind} such as '{example}', got {excerpt(value)} "
                        "(an angle unit where none belongs)")
    try:
        magnitude = float(quantity.to(reference).magnitude)
    except OverflowError:
        magnitude = math.inf
    return _finite(magnitude, kind, value)


def _finite(number: float, kind: str, value: object) -> float:
    if not math.isfinite(number):
        raise UnitError(f"expected a finite {kind.removeprefix('a ').removeprefix('an ')}, "
                        f"got {excerpt(value)}")
    return number
