"""The settings of an optimize study (`problem: optimize`) and what they give in SI: the
design variables, checked against the device and the fabrication process, the limits of
the design NLP, and the frequency window of its start sweep. The optimize kind, its
point analysis (`optimum_point`), robust design, a tuned drive (`tuned_point`) and a
sweep over optimums all read them here."""

from __future__ import annotations

import difflib
from typing import TYPE_CHECKING, Annotated, Any, Literal, TypeAlias

from flapopt.problems.execution import ExecutorSetting
from flapopt.problems.mesh_settings import MeshSettings
from flapopt.problems.robust_settings import RobustSetting
from flapopt.problems.settings import DriveSetting, Frequency, FrequencyRange, ModelOptions
from pydantic import Field, create_model

from flapopt.device import Device
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DRIVE_VARIABLES, DesignVariable
from flapopt.optimize.ipopt import MAX_ITERATIONS
from flapopt.optimize.limit_declarations import declarations, stated_limits
from flapopt.optimize.processes import PROCESSES, thickness_limit
from flapopt.schema import ConfigError, Duration, SafetyFactor, Seed, StrictModel
from flapopt.units import UnitError, to_si

Value = str | float


class DesignSetting(StrictModel):
    """One design variable: a device parameter by config path, or drive.frequency /
    drive.dc / drive.ac; values carry the parameter's unit. `initial` defaults to the
    device's (or drive's) value, `scale` to the initial value's magnitude."""

    path: str
    """The parameter designed: a device parameter's config path (e.g. `flexures.A.thickness`) or
    `drive.frequency`, `drive.dc`, `drive.ac`."""
    lower: Value
    """Lower bound of the variable, with the parameter's unit (e.g. '20 um'); within the process's
    thickness limits for a thickness."""
    upper: Value
    """Upper bound of the variable, with the parameter's unit, above `lower`."""
    initial: Value | None = None
    scale: Value | None = None
    transform: Literal["linear", "log"] = "linear"
    """How the NLP sees the variable: `linear`, value / scale, or `log`, ln(value / scale) (for
    quantities spanning decades or entering as powers, such as thicknesses; needs a positive
    `lower`)."""
    tied: list[str] = []
    """Further device parameters set to this variable's value (one exposure dose makes
    every hinge of a film one thickness), each with the same unit."""


class BucklingSetting(StrictModel):
    """Buckling of the coupler hinges (3.2) under the compressive actuator force."""

    safety_factor: SafetyFactor = 1.0
    """Safety factor on the compressive actuator force against each hinge's critical load."""
    end_condition: Literal["fixed-free", "pinned-pinned", "fixed-fixed"] = "fixed-free"
    """The hinges' end condition under axial load: the critical load is that of the fixed-free
    column (3.2) times 1 (`fixed-free`), 4 (`pinned-pinned`) or 16 (`fixed-fixed`)."""
    hinges: list[Literal["O", "A", "B"]] = ["A", "B"]
    """The coupler hinges held against buckling."""


#: the limit a study states as its nested `buckling` (with the end condition and the
#: hinges, the `Limits` fields after it), in this field's place
BUCKLING_LIMIT = "buckling_safety_factor"


def limit_settings_model(limits: type[Limits] = Limits) -> type[StrictModel]:
    """The `limits:` settings of a study, generated from the declaration of `limits`: a
    field of the same name, type (unit, bounds), default and description for each field
    a study states (`Stated`), in the declaration's order, and the nested `buckling` in
    place of the buckling fields."""
    fields: dict[str, Any] = {}
    for name, declared in declarations(limits).items():
        if name == BUCKLING_LIMIT:
            fields["buckling"] = (BucklingSetting | None, Field(
                BucklingSetting(), description="Buckling of the coupler hinges under the "
                "actuator force; on by default for devices that have them, none to leave "
                "it out."))
        statement = declared.stated
        if statement is not None:
            annotation = statement.annotation if statement.default is not None else (
                statement.annotation | None)
            fields[name] = (annotation, Field(statement.default,
                                              description=statement.description))
    return create_model("LimitSettings", __base__=StrictModel, __module__=__name__,
                        **fields)


if TYPE_CHECKING:
    #: what mypy sees of the generated model (its fields are read by `stated_values`)
    LimitSettings: TypeAlias = StrictModel
else:
    LimitSettings = limit_settings_model()


def stated_values(lim: LimitSettings) -> dict[str, Any]:
    """A study's `limits:` by field name: the typed accessor of the generated model."""
    return dict(lim)


class MultistartSetting(StrictModel):
    """`starts` more solves from designs spread over the bounds (`random` draws or a
    `latin_hypercube`), each from its start sweep; the best verified optimum is kept and
    the distinct local optima are reported. Each start's IPOPT solve takes at most
    `max_iterations` iterations (one that reaches them is reported as
    Maximum_Iterations_Exceeded, never as an optimum), so which starts finish does not
    depend on the machine's speed."""

    starts: Annotated[int, Field(ge=0, le=1000)] = 0
    seed: Seed = 0
    """Seed of the start designs' draws: the same seed gives the same starts."""
    sampling: Literal["random", "latin_hypercube"] = "random"
    """How the start designs are spread over the bounds (uniformly in each NLP variable):
    independent `random` draws, or a `latin_hypercube` (each variable's range cut into `starts`
    equal strata, one start in each)."""
    max_iterations: Annotated[int, Field(ge=1, le=MAX_ITERATIONS)] = MAX_ITERATIONS


class ParetoSetting(StrictModel):
    """The objective against mean input power by epsilon-constraint: `points` designs
    (the optimum included) with the mean input power held at most a fraction of the
    optimum's, from 1 down to `lowest`."""

    points: Annotated[int, Field(ge=2, le=50)] = 5
    """Designs on the front, the optimum included."""
    lowest: Annotated[float, Field(gt=0, lt=1)] = 0.2
    """The smallest fraction of the optimum's mean input power that a design of the front is held
    to."""


class Settings(ModelOptions):
    """`drive` and `frequency` are the fixed drive, or the initial values of the drive
    settings that are design variables. `start` is the frequency window of the sweep that
    initialises the NLP (default: the frequency bounds); `compare` the window of the lift
    against frequency of the initial and optimal designs (default: `start`)."""

    drive: DriveSetting
    frequency: Frequency
    design: Annotated[list[DesignSetting], Field(min_length=1)]
    """The design variables."""
    objective: Literal["lift_per_weight", "lift", "lift_per_power"] = "lift_per_weight"
    """What the design maximises: the mean lift over the weight (`lift_per_weight`), the mean lift
    (`lift`), or the mean lift per mean input power (`lift_per_power`)."""
    process: Literal[tuple(PROCESSES)] = "suex"  # type: ignore[valid-type]
    """The fabrication process, whose thickness limits bound the designed thicknesses
    (`flapopt.optimize.processes`)."""
    limits: LimitSettings = LimitSettings()
    """Strength, validity and performance limits the design keeps; a limit left out is not
    imposed."""
    mesh: MeshSettings = MeshSettings()
    """The collocation mesh of the orbit in the design NLP."""
    start: FrequencyRange | None = None
    compare: FrequencyRange | None = None
    multistart: MultistartSetting = MultistartSetting()
    """Further solves from start designs spread over the bounds."""
    tolerance: Annotated[float, Field(gt=0, lt=1e-2)] = 1e-8
    """IPOPT's convergence tolerance of the design NLP."""
    solve_time_limit: Duration | None = None
    """Wall-clock limit of the IPOPT solve of each multi-start start, a safety net far
    above a normal solve (one that reaches it is reported as
    Maximum_WallTime_Exceeded, never as an optimum; what a start may do is its
    `multistart.max_iterations`); the main solve, the Pareto points and the re-solves
    have none."""
    executor: ExecutorSetting = ExecutorSetting()
    """Where the multi-start starts run."""
    check_exact_kinematics: bool = False
    """Verify the optimum with the exact slider-rocker kinematics as well."""
    sensitivities: bool = False
    """Exact sensitivities of the optimal objective to every device parameter."""
    pareto: ParetoSetting | None = None
    """The objective against the mean input power (a Pareto front); none for the optimum alone."""
    robust: RobustSetting | None = None
    """Robust design under fabrication tolerances, verified by Monte-Carlo (`robust`)."""


def _parse(value: Value, unit: str, field: str) -> float:
    try:
        return to_si(value, unit, f"a value in {unit}" if unit else "a number",
                     f"1 {unit}".strip())
    except UnitError as err:
        raise ConfigError(f"{field}: {err}") from None


def design_variables(settings: Settings, device: Device, source: str) -> list[DesignVariable]:
    """The SI design variables of the settings, checked against the device and the
    fabrication process; errors name the field."""
    drive_values = {"drive.frequency": settings.frequency, "drive.dc": settings.drive.dc,
                    "drive.ac": settings.drive.ac}
    variables, seen = [], set()
    for i, item in enumerate(settings.design):
        field = f"{source}: settings.design.{i}"
        for k, path in enumerate([item.path, *item.tied]):
            where = f"{field}.path" if k == 0 else f"{field}.tied.{k - 1}"
            if path in seen:
                raise ConfigError(f"{where}: {path!r} is designed twice")
            seen.add(path)
        _check_tied(item, device, field)
        if item.path in DRIVE_VARIABLES:
            default = drive_values[item.path]
        elif item.path in device.parameters:
            default = device.parameters[item.path]
        else:
            close = difflib.get_close_matches(item.path, [*device.parameters, *DRIVE_VARIABLES])
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ConfigError(f"{field}.path: {item.path!r} is not a parameter of device "
                              f"{device.config.name} nor a drive setting{hint}")
        unit = device.parameter_space.si_unit(item.path)
        lower = _parse(item.lower, unit, f"{field}.lower")
        upper = _parse(item.upper, unit, f"{field}.upper")
        if not lower < upper:
            raise ConfigError(f"{field}.upper: expected upper > lower "
                              f"(got {item.lower} and {item.upper})")
        initial = default if item.initial is None else _parse(item.initial, unit,
                                                              f"{field}.initial")
        if not lower <= initial <= upper:
            raise ConfigError(f"{field}.initial: {initial:g} {unit} is outside "
                              f"[{item.lower}, {item.upper}]")
        if item.transform == "log" and lower <= 0:
            raise ConfigError(f"{field}.lower: a log transform needs lower > 0")
        limit = thickness_limit(settings.process, item.path)
        if limit is not None:
            for name, value in (("lower", lower), ("upper", upper)):
                if not limit.lower * (1 - 1e-9) <= value <= limit.upper * (1 + 1e-9):
                    raise ConfigError(
                        f"{field}.{name}: {value * 1e6:g} um is outside the {settings.process}"
                        f" process limits {limit.lower * 1e6:g}-{limit.upper * 1e6:g} um "
                        f"({limit.reason})")
        scale = (abs(initial) or abs(upper)) if item.scale is None else _parse(
            item.scale, unit, f"{field}.scale")
        if scale <= 0:
            raise ConfigError(f"{field}.scale: expected a positive scale")
        for k, path in enumerate(item.tied):
            tied_limit = thickness_limit(settings.process, path)
            if tied_limit is not None and not (
                    tied_limit.lower * (1 - 1e-9) <= lower
                    and upper <= tied_limit.upper * (1 + 1e-9)):
                raise ConfigError(
                    f"{field}.tied.{k}: {path} is limited to {tied_limit.lower * 1e6:g}-"
                    f"{tied_limit.upper * 1e6:g} um by the {settings.process} process "
                    f"({tied_limit.reason}); the bounds {lower * 1e6:g}-{upper * 1e6:g} um "
                    "exceed it")
        variables.append(DesignVariable(item.path, lower, upper, initial, scale,
                                        item.transform == "log", tuple(item.tied)))
    return variables


def _check_tied(item: DesignSetting, device: Device, field: str) -> None:
    """Tied parameters are device parameters with the variable's unit."""
    if item.tied and item.path in DRIVE_VARIABLES:
        raise ConfigError(f"{field}.tied: a drive setting cannot be tied to parameters")
    space = device.parameter_space
    for k, path in enumerate(item.tied):
        if path not in device.parameters:
            close = difflib.get_close_matches(path, list(device.parameters))
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ConfigError(f"{field}.tied.{k}: {path!r} is not a parameter of device "
                              f"{device.config.name}{hint}")
        if space.si_unit(path) != space.si_unit(item.path):
            raise ConfigError(f"{field}.tied.{k}: {path} is in {space.si_unit(path) or '1'},"
                              f" {item.path} in {space.si_unit(item.path) or '1'}; expected "
                              "the same unit")


def start_window(settings: Settings, variables: list[DesignVariable]) -> FrequencyRange | None:
    """Frequency window of the sweep that starts the NLP: `start`, or the bounds of
    drive.frequency; None when the frequency is fixed."""
    for v in variables:
        if v.name == "drive.frequency":
            # the bounds are validated SI floats already: no round trip through text
            return settings.start or FrequencyRange.model_construct(start=v.lower,
                                                                    stop=v.upper, points=41)
    return None


#: scale [W] of the mean-input-power row of the Pareto front (insect-scale devices draw
#: 1e-5 to 1e-3 W)
POWER_SCALE = 1e-4


#: the limits a study states as the NLP takes them (the field of `LimitSettings` is the
#: `Limits` field of the same name, in SI); `buckling` and the voltage rating are
#: resolved against the device by `limits_from`, the power row is the Pareto front's
PASSED_LIMITS = tuple(stated_limits(Limits))


def limits_of(settings: Settings, device: Device, variables: list[DesignVariable]) -> Limits:
    """The NLP limits of the settings (`limits_from`)."""
    return limits_from(settings.limits, settings.drive, device, variables,
                       settings.pareto is not None)


#: the parameter whose value a rated field multiplies into the actuator's voltage rating
RATED_FIELD_PARAMETER = "actuator.piezo_thickness"


def rated_field_parameter(lim: LimitSettings, designed: list[str]) -> str | None:
    """The parameter the voltage rating is proportional to when it is designed (a rated
    field: the rating follows the piezo-layer thickness), unless the layer fields are
    limited themselves and the rating is the amplifier's; None otherwise."""
    if (RATED_FIELD_PARAMETER in designed
            and stated_values(lim)["piezo_field_safety_factor"] is None):
        return RATED_FIELD_PARAMETER
    return None


def limits_from(lim: LimitSettings, drive: DriveSetting, device: Device,
                variables: list[DesignVariable], pareto: bool = False) -> Limits:
    """The NLP limits of `limits:` settings, for design variables around a drive (the
    fixed drive settings, or the initial values of the designed ones). Buckling is on by
    default for devices that provide it, and a study that asks for it on one that does
    not is refused. The voltage rating becomes a constraint only when the bounds of the
    drive voltages allow |V_DC| + V_AC above it (otherwise the bounds, or the fixed drive
    checked at load, already keep it, and a duplicate constraint would share the
    multiplier of the bound); `pareto` keeps the mean-input-power row."""
    stated = stated_values(lim)
    buckling = stated["buckling"]
    if "buckling" not in lim.model_fields_set and not any(
            c.limit == BUCKLING_LIMIT for c in device.kind.constraints):
        buckling = None      # the default applies only to devices with coupler hinges
    bounds = {v.name: (v.lower, v.upper) for v in variables}
    dc_lo, dc_hi = bounds.get("drive.dc", (drive.dc, drive.dc))
    ac_hi = bounds.get("drive.ac", (drive.ac, drive.ac))[1]
    # every device kind's actuator states rated_voltage (None if it gives none)
    rated = device.config.actuator.rated_voltage  # type: ignore[attr-defined]
    per = rated_field_parameter(lim, list(bounds))
    lowest = bounds[per][0] / device.parameters[per] if per else 1.0   # thinnest layers
    if rated is not None and max(abs(dc_lo), abs(dc_hi)) + abs(ac_hi) <= (
            rated * min(lowest, 1.0) * (1 + 1e-12)):
        rated = None
    return Limits(
        **{name: stated[name] for name in PASSED_LIMITS},
        buckling_safety_factor=None if buckling is None else buckling.safety_factor,
        buckling_end_condition="fixed-free" if buckling is None else buckling.end_condition,
        buckling_hinges=() if buckling is None else tuple(buckling.hinges),
        rated_voltage=rated, rated_voltage_per=per if rated is not None else None,
        power_scale=POWER_SCALE if pareto else None)
