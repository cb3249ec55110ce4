"""The output catalogue: every quantity a periodic orbit reports, declared once.

A declaration (`Output`) gives the quantity's name, its unit (SI, the unit it is shown
in, and the label of its summary keys), a description, how it is computed from an
orbit — the orbit observable `flapopt.analysis.orbit_observables` evaluates, e.g.
`mean:lift` = the mean of the model output `lift` over the period — and whether it has
exact sensitivities (the adjoint of the collocation equations). A family is one
declaration over every coordinate, hinge, limit ratio or drive output of a model
(`{coordinate}_pp`, `peak_bending_ratio.{hinge}`, `peak_ratio.{limit}`, `{drive}`), its
unit that of the member (`Model.output_units`, `Model.drive_output_units`: a model
declares the units of its outputs). `report_layout(model)` and `point_quantities(model)`
expand the catalogue for one model; `analysis.orbit_report` (the summaries and CSVs),
`analysis.orbit_observables` and `problems.orbit_point` (the sweep point's outputs and
sensitivities) read it.

Keys of summaries (summary.json) are made by one function, `column(name, unit)`:
`f"{name}_{label}"` (`mean_lift_uN`, `frequency_hz`), or the bare name for a
dimensionless ratio (`lift_to_weight`). CSV headings are `name [unit]` (`heading`):
`heading_of(key)` turns a key into its heading (`mean_lift [uN]`) by the unit labels
declared here (`UNITS`), the inverse of `column` for every one of them.

This module is below the analysis layer and imports nothing of flapopt."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal, Protocol


@dataclass(frozen=True)
class Unit:
    """A unit of an output: its SI unit, the unit it is shown in, the factor from SI to
    that (display = factor * SI), and the label of summary keys (`hz` for Hz,
    `V_per_um` for V/um; '' for none, as a dimensionless ratio is keyed)."""

    si: str
    display: str
    factor: float
    label: str

    def shown(self, value: float) -> float:
        """An SI value in the display unit (a unit shown in SI returns the value itself)."""
        return value if self.factor == 1.0 else value * self.factor

    def si_of(self, shown: float) -> float:
        """A value in the display unit, in SI."""
        return shown * (1.0 / self.factor)


DEG = math.degrees(1.0)
ANGLE = Unit("rad", "deg", DEG, "deg")
MICROMETRE = Unit("m", "um", 1e6, "um")
MICRONEWTON = Unit("N", "uN", 1e6, "uN")
MILLINEWTON = Unit("N", "mN", 1e3, "mN")
MICROWATT = Unit("W", "uW", 1e6, "uW")
MILLIWATT = Unit("W", "mW", 1e3, "mW")
MILLIVAR = Unit("var", "mvar", 1e3, "mvar")
VOLT = Unit("V", "V", 1.0, "V")
HERTZ = Unit("Hz", "Hz", 1.0, "hz")
FIELD = Unit("V/m", "V/um", 1e-6, "V_per_um")
MILLISECOND = Unit("s", "ms", 1e3, "ms")
MILLIMETRE = Unit("m", "mm", 1e3, "mm")
MICROJOULE = Unit("J", "uJ", 1e6, "uJ")
MICRONEWTON_METRE = Unit("N*m", "uN m", 1e6, "uNm")
DEGREE_PER_VOLT = Unit("rad/V", "deg/V", DEG, "deg_per_V")
MICROMETRE_PER_VOLT = Unit("m/V", "um/V", 1e6, "um_per_V")
#: SI units shown as they are (the wing structure's tip deflection and root moment)
METRE = Unit("m", "m", 1.0, "m")
NEWTON_METRE = Unit("N*m", "N m", 1.0, "N_m")
#: a dimensionless ratio, keyed by its bare name (`lift_to_weight`, `peak_ratio.<output>`)
RATIO = Unit("1", "1", 1.0, "")
#: a dimensionless model output; its time series column is labelled `_1`
DIMENSIONLESS = Unit("1", "1", 1.0, "1")


#: every unit a column key may carry, by its label (the suffix of `column`'s keys)
UNITS: dict[str, Unit] = {u.label: u for u in (
    ANGLE, MICROMETRE, MICRONEWTON, MILLINEWTON, MICROWATT, MILLIWATT, MILLIVAR, VOLT, HERTZ,
    FIELD, MILLISECOND, MILLIMETRE, MICROJOULE, MICRONEWTON_METRE, DEGREE_PER_VOLT,
    MICROMETRE_PER_VOLT, METRE, NEWTON_METRE, DIMENSIONLESS)}


def column(name: str, unit: Unit) -> str:
    """The key of a quantity in summaries: `<name>_<label>`, the bare name for a unit
    without a label (a dimensionless ratio)."""
    return f"{name}_{unit.label}" if unit.label else name


def heading(name: str, unit: Unit) -> str:
    """The CSV heading of a quantity: `name [unit]` in its display unit, the bare name for
    a dimensionless ratio (`lift_to_weight`)."""
    return f"{name} [{unit.display}]" if unit.label else name


def split_key(key: str) -> tuple[str, Unit | None]:
    """(name, unit) of a column key by its label (`UNITS`, the longest label that ends
    it): 'mean_lift_uN' -> ('mean_lift', MICRONEWTON); (key, None) for a bare key."""
    for label in sorted(UNITS, key=len, reverse=True):
        if key.endswith(f"_{label}") and len(key) > len(label) + 1:
            return key[:-len(label) - 1], UNITS[label]
    return key, None


def heading_of(key: str) -> str:
    """The CSV heading of a column key (`mean_lift_uN` -> `mean_lift [uN]`); a bare key
    (a ratio, a count, a flag, a label) or a heading already `name [unit]` as it is."""
    if key.endswith("]"):
        return key
    name, unit = split_key(key)
    return key if unit is None else heading(name, unit)


class OutputsOf(Protocol):
    """What the catalogue needs of a model (`flapopt.models.Model`)."""

    @property
    def coordinates(self) -> tuple[str, ...]: ...

    @property
    def output_names(self) -> tuple[str, ...]: ...

    @property
    def derived_names(self) -> tuple[str, ...]: ...

    @property
    def drive_output_names(self) -> tuple[str, ...]: ...

    @property
    def output_units(self) -> Mapping[str, Unit]: ...

    @property
    def drive_output_units(self) -> Mapping[str, Unit]: ...


Family = Literal["coordinate", "hinge", "limit", "drive"]


@dataclass(frozen=True)
class Output:
    """One reportable quantity of an orbit, or a family of them.

    Attributes:
        name: its name, with `{<family>}` for a family member (`{coordinate}_pp`).
        description: what it is (with the dissertation's symbol where it has one).
        computed: how it is computed from an orbit: an orbit observable
            (`mean:<output>`, `amplitude:<coordinate>`, `pp:`, `peak:`, `peak_abs:<output>`,
            `phase`, `drive:<name>`; `flapopt.analysis.orbit_observables`), with the
            family's placeholder; `lift_to_weight` and `largest_bending` combine
            observables; `drive_setting:<dc|ac|frequency>` is the drive itself,
            `electrical_power` the mean input power and the dielectric loss, '' what the
            orbit's solver reports (Floquet multipliers, closure error).
        unit: its unit; None for a family member's own (the model's unit of it).
        family: what a family ranges over: the model's coordinates, hinges (outputs
            `<hinge>.bending_ratio`), limit ratios (`limit_ratio`) or drive outputs.
        requires: model outputs (or `coordinate:<name>`, `derived:<name>`,
            `drive:<name>`, `hinge`) without which a model does not report it.
        exact: whether it has exact sensitivities (of its observable).
        point: whether a sweep point of an orbit reports it; a tuple: for these members.
        report: whether the orbit's report (summaries, CSV of points) has it.
        nested: for a family, the key under which the report holds it as one mapping of
            member to value (`peak_ratio`); `always`: the mapping even when empty.
    """

    name: str
    description: str
    computed: str
    unit: Unit | None = None
    family: Family | None = None
    requires: tuple[str, ...] = ()
    exact: bool = True
    point: bool | tuple[str, ...] = True
    report: bool = True
    nested: str = ""
    always: bool = False


@dataclass(frozen=True)
class Quantity:
    """A declaration expanded for one model: its name, column key, unit and observable."""

    name: str
    key: str
    unit: Unit
    observable: str
    declared: Output
    member: str = ""

    @property
    def exact(self) -> bool:
        return self.declared.exact and bool(self.observable)


@dataclass(frozen=True)
class Nested:
    """A family the report holds as one mapping (`Output.nested`)."""

    key: str
    members: list[Quantity]


#: the orbit's quantities, in the order of its report (consecutive declarations of one
#: family expand member by member: phi_pp, phi_amplitude, phi_mean, psi_pp, ...)
CATALOGUE: list[Output] = [
    Output("voltage_dc", "the drive's DC voltage V_DC", "drive_setting:dc", VOLT,
           exact=False, point=False),
    Output("voltage_ac", "the drive's AC amplitude V_AC", "drive_setting:ac", VOLT,
           exact=False, point=False),
    Output("frequency", "the drive frequency f", "drive_setting:frequency", HERTZ,
           exact=False, point=False),
    Output("{coordinate}_pp", "the coordinate's peak-to-peak over the period (max - min "
           "on the dense samples)", "pp:{coordinate}", family="coordinate",
           point=("phi", "psi")),
    Output("{coordinate}_amplitude", "the coordinate's first-harmonic amplitude |c_1|",
           "amplitude:{coordinate}", family="coordinate", point=False),
    Output("{coordinate}_mean", "the coordinate's mean over the period",
           "mean:{coordinate}", family="coordinate", point=False),
    Output("phase", "the relative phase angle(phi_1) - angle(-psi_1) of the first "
           "harmonics (the dissertation's sign of psi), in (-180, 180] deg", "phase", ANGLE,
           requires=("coordinate:phi", "coordinate:psi")),
    Output("mean_lift", "the mean over the period of the lift (4.32), L-bar", "mean:lift",
           MICRONEWTON, requires=("lift",)),
    Output("peak_lift", "the largest lift over the period", "peak:lift", MICRONEWTON,
           requires=("lift",)),
    Output("lift_to_weight", "the mean lift over the device's weight, L-bar / (m g)",
           "lift_to_weight", RATIO, requires=("lift", "derived:weight"), report=False),
    Output("mean_thrust", "the mean thrust over the period", "mean:thrust", MILLINEWTON,
           requires=("thrust",), point=False),
    Output("peak_thrust", "the largest thrust over the period", "peak:thrust", MILLINEWTON,
           requires=("thrust",), point=False),
    Output("mean_input_power", "the mean mechanical power the actuator puts in",
           "mean:input_power", MICROWATT, requires=("input_power",)),
    Output("{drive}", "a drive output of the model (`Model.drive_outputs`), a function of "
           "the drive and p: a piezo layer's field at an extreme of the drive, its ratio "
           "to the material's limit, the reactive power or dielectric loss",
           "drive:{drive}", family="drive"),
    Output("mean_electrical_power", "the mean electrical power the source supplies: the "
           "mechanical input power and the dielectric loss (an ideal drive returns the "
           "reactive energy)", "electrical_power", MICROWATT,
           requires=("input_power", "drive:electrical.dielectric_loss"), exact=False,
           point=False),
    Output("peak_bending_ratio", "the largest of the hinges' peak bending ratios (its "
           "sensitivity is that of the hinge attaining it)", "largest_bending", RATIO,
           requires=("hinge",), report=False),
    Output("peak_bending_ratio.{hinge}", "a hinge's peak |bending angle| over its allowed "
           "angle (3.1)", "peak_abs:{hinge}.bending_ratio", RATIO, family="hinge",
           nested="peak_bending_ratio", always=True),
    # the peaks of the actuator's root strain and of |psi| have no sensitivity: where the
    # dense sample that attains them switches within a step (as for the root strain of
    # LF1203 in frequency, 0.3 % off a central difference) the sampled peak's derivative
    # is not the peak's
    Output("peak_actuator_root_strain", "the largest |bending strain| at the actuator's "
           "root", "peak_abs:actuator.root_strain", RATIO,
           requires=("actuator.root_strain",), exact=False),
    Output("peak_abs_psi", "the largest |psi| over the period", "peak_abs:psi", ANGLE,
           requires=("coordinate:psi",), exact=False),
    Output("peak_ratio.{limit}", "a quantity over its limit (<= 1 in magnitude within "
           "it), its peak over the period: a frame's load, the wing's root stress or tip "
           "deflection over its span", "peak_abs:{limit}", RATIO, family="limit",
           nested="peak_ratio"),
    Output("floquet_max_abs", "the largest |Floquet multiplier| (< 1: stable)", "", RATIO,
           exact=False, report=False),
    Output("closure_error", "the re-integrated orbit's |z(T) - z(0)| over the largest "
           "swing of a scaled state", "", RATIO, exact=False, report=False),
]

#: the order of a sweep point's outputs (as the committed sweeps and tolerance studies
#: list them); a declaration not named here follows in the catalogue's order
POINT_ORDER = ("{coordinate}_pp", "phase", "mean_lift", "peak_lift", "lift_to_weight",
               "mean_input_power", "peak_bending_ratio", "peak_bending_ratio.{hinge}",
               "peak_ratio.{limit}", "peak_actuator_root_strain", "peak_abs_psi", "{drive}",
               "floquet_max_abs", "closure_error")


def limit_ratio(name: str) -> bool:
    """A model output that is a quantity over its limit (<= 1 in magnitude within it),
    other than a hinge's bending ratio: a frame's load, the wing's root stress or tip
    deflection over its span."""
    return name.endswith("_ratio") and not name.endswith(".bending_ratio")


def _members(family: Family, model: OutputsOf) -> list[tuple[str, Unit | None]]:
    """(member, its unit) of a family in a model."""
    if family == "coordinate":
        return [(name, model.output_units[name]) for name in model.coordinates]
    if family == "hinge":
        return [(name.removesuffix(".bending_ratio"), None) for name in model.output_names
                if name.endswith(".bending_ratio")]
    if family == "limit":
        return [(name, None) for name in model.output_names if limit_ratio(name)]
    return [(name, model.drive_output_units[name]) for name in model.drive_output_names]


def _has(model: OutputsOf, required: str) -> bool:
    if required == "hinge":
        return bool(_members("hinge", model))
    kind, _, name = required.rpartition(":")
    return name in {"coordinate": model.coordinates, "derived": model.derived_names,
                    "drive": model.drive_output_names, "": model.output_names}[kind]


def expand(declared: Output, model: OutputsOf) -> list[Quantity]:
    """A declaration's quantities for a model: none if the model lacks what it requires,
    one per member for a family."""
    if not all(_has(model, r) for r in declared.requires):
        return []
    if declared.family is None:
        assert declared.unit is not None, declared.name
        return [Quantity(declared.name, column(declared.name, declared.unit), declared.unit,
                         declared.computed, declared)]
    placeholder = f"{{{declared.family}}}"
    found = []
    for member, own in _members(declared.family, model):
        unit = declared.unit or own
        assert unit is not None, declared.name
        name = declared.name.replace(placeholder, member)
        found.append(Quantity(name, column(name, unit), unit,
                              declared.computed.replace(placeholder, member), declared,
                              member))
    return found


def report_layout(model: OutputsOf) -> list[Quantity | Nested]:
    """What an orbit's report holds for a model, in order: its quantities, and its nested
    families each as one mapping."""
    layout: list[Quantity | Nested] = []
    run: list[list[Quantity]] = []      # consecutive family declarations, member by member

    def flush() -> None:
        layout.extend(q for group in zip(*run, strict=True) for q in group)
        run.clear()

    for declared in CATALOGUE:
        if not declared.report:
            continue
        found = expand(declared, model)
        if declared.nested:
            flush()
            if found or declared.always:
                layout.append(Nested(declared.nested, found))
        elif declared.family is not None and (not run or run[-1][0].declared.family
                                              == declared.family) and found:
            run.append(found)
        else:
            flush()
            layout.extend(found)
    flush()
    return layout


def point_quantities(model: OutputsOf) -> list[Quantity]:
    """The quantities a sweep point of an orbit reports, in POINT_ORDER."""
    ranked = sorted(CATALOGUE, key=lambda d: (POINT_ORDER.index(d.name) if d.name in POINT_ORDER
                                            else len(POINT_ORDER)))
    return [q for declared in ranked if declared.point for q in expand(declared, model)
            if declared.point is True or q.member in declared.point]


def declared(name: str) -> Output:
    """The declaration of a quantity by name."""
    for entry in CATALOGUE:
        if entry.name == name:
            return entry
    raise KeyError(f"no output {name!r} in the catalogue")


def description(key: str) -> str | None:
    """What a quantity of the catalogue is, by its key or name (a family member's with
    the member first: `phi_pp_deg` -> 'phi: the coordinate's peak-to-peak ...'); None
    for one it does not declare (a drive output's is its model's). The `long_name` of
    NetCDF variables."""
    name, _ = split_key(key)
    for entry in CATALOGUE:
        if entry.family == "drive":
            continue
        pattern = re.escape(entry.name).replace(re.escape(f"{{{entry.family}}}"), "(.+)")
        found = re.fullmatch(pattern, name) or re.fullmatch(pattern, key)
        if found:
            return f"{found[1]}: {entry.description}" if entry.family else entry.description
    return None


def key(name: str) -> str:
    """The column key of a declared quantity: `key('mean_lift')` is 'mean_lift_uN'."""
    entry = declared(name)
    assert entry.unit is not None, f"{name}: a family's keys are its members'"
    return column(entry.name, entry.unit)


#: the key of an orbit's mean lift, 'mean_lift_uN'
MEAN_LIFT = key("mean_lift")


def lift_to_weight(mean_lift: Any, weight: Any) -> Any:
    """L-bar / (m g): the mean lift over the device's weight, both in newtons (floats,
    arrays or CasADi expressions)."""
    return mean_lift / weight
