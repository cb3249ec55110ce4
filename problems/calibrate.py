"""Calibration of a device to measurements: the parameters a study names are fitted by
weighted least squares (`flapopt.optimize.calibration`) to measured static gains, modes,
resonances, anti-resonances and Bode values of the linear model
(`flapopt.analysis.observables`, exact gradients) and the amplitude, relative phase and
mean lift of periodic steady states (`flapopt.analysis.orbit_observables`, adjoint).
Writes the fitted values with their standard errors, the correlations, what the data
cannot identify, the residuals before and after, a figure, and the calibrated device as a
device file that every command loads.

A measurement with `role: check` is predicted and reported but not fitted (e.g. a number
that is nearly the ratio of two others, such as LF07's amplification)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from flapopt.problems.device_file import device_text, shown
from flapopt.problems.mesh_settings import MeshSettings, check_mesh
from flapopt.problems.settings import DriveSetting, VoltageAny, check_drives
from pydantic import Field, model_validator

from flapopt import plots
from flapopt.analysis.observables import LinearObservables, Observation
from flapopt.analysis.orbit_observables import OrbitObservables
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.console import say
from flapopt.models import bind
from flapopt.models.common import AirModel, Kinematics
from flapopt.optimize.calibration import Calibration, Fit, FitParameter, Measurement
from flapopt.results import Result, SolverError
from flapopt.schema import ConfigError, FieldError, Seed, StrictModel
from flapopt.units import UnitError, excerpt, parse_quantity, to_si, ureg

NEEDS_DEVICE = True

#: SI unit of what each measurement kind observes ('output' when it depends on the output)
KIND_UNITS = {"static_flap_gain": "rad/V", "static_actuator_gain": "m/V",
              "static_gain": "output/V", "amplification": "rad/m",
              "mode_frequency": "Hz", "resonance": "Hz", "antiresonance": "Hz",
              "bode_magnitude": "output/V", "bode_phase": "rad",
              "orbit_amplitude": "coordinate", "orbit_phase": "rad", "orbit_mean_lift": "N"}
ORBIT_KINDS = ("orbit_amplitude", "orbit_phase", "orbit_mean_lift")
#: the fields of a measurement each kind uses besides name, environment, value and sigma
USES = {"static_flap_gain": (), "static_actuator_gain": (), "static_gain": ("output",),
        "amplification": (), "mode_frequency": ("coordinate",), "resonance": ("output",),
        "antiresonance": ("output",), "bode_magnitude": ("output", "frequency"),
        "bode_phase": ("output", "frequency"),
        "orbit_amplitude": ("coordinate", "frequency", "drive"),
        "orbit_phase": ("frequency", "drive"), "orbit_mean_lift": ("frequency", "drive")}
#: kinds whose measured value is positive: frequencies, a magnitude, an amplitude
POSITIVE_KINDS = ("mode_frequency", "resonance", "antiresonance", "bode_magnitude",
                  "orbit_amplitude")
FREQUENCY_KINDS = ("mode_frequency", "resonance", "antiresonance")
#: the highest frequency a measurement may state [Hz]. flapopt's models are lumped (rigid
#: links, massless flexures, a quasi-steady wing): they describe the lowest modes of a
#: millimetre-scale mechanism, far below the first elastic modes of its parts, and a
#: cantilever of the stiffest library material (Si3N4, sqrt(E / rho) = 11.1 km/s) 1 mm
#: long and 100 um thick has its first at 0.16 (t / L^2) sqrt(E / rho) = 0.18 MHz. A
#: frequency above 1 MHz is outside anything the models describe (most likely a unit slip)
MAX_FREQUENCY = 1e6
OUTPUT_SI = {"phi": "rad", "psi": "rad", "psi_A": "rad", "psi_B": "rad", "x": "m",
             "tbeam_tip": "m"}


Value = str | float      # a quantity with its unit, or a number for a dimensionless one


class Prior(StrictModel):
    value: Value
    """The prior's value of the parameter, with the parameter's unit, within the bounds."""
    sigma: Value
    """The prior's standard deviation, with the parameter's unit: the residual
    (parameter - prior value) / sigma joins the fit."""


class FitSetting(StrictModel):
    """A parameter to fit: config path, bounds (with units), transform, optional start
    (default: the device's value) and prior."""

    path: str
    """The device parameter fitted, by config path (e.g. `flexures.A.width`)."""
    lower: Value
    """Lower bound of the parameter, with its unit."""
    upper: Value
    """Upper bound of the parameter, with its unit, above `lower`."""
    transform: Literal["linear", "log"] = "linear"
    """The fit variable: `linear`, the parameter over the width of its bounds, or `log`, its
    logarithm (needs a positive `lower`)."""
    initial: Value | None = None
    """Where the fit starts, with the parameter's unit, within the bounds."""
    prior: Prior | None = None
    """A prior value with its standard deviation, a residual of the fit; none for no prior."""


class MeasurementSetting(StrictModel):
    """A measured number: its kind, environment, value and standard deviation (with
    units), and what it observes (`output`, `coordinate`, `frequency`)."""

    name: str
    """The measurement's name in the residuals table and the summary; no two alike."""
    kind: Literal[tuple(KIND_UNITS)]  # type: ignore[valid-type]
    """What was measured: a static gain (of phi, of the actuator or of `output`), the amplification
    dphi/dx, the natural frequency of the mode `coordinate` dominates, a resonance or antiresonance
    of `output`, a Bode magnitude or phase at `frequency`, or an orbit's amplitude, relative phase
    or mean lift at a `drive` and `frequency`."""
    environment: Literal["air", "vacuum"] = "air"
    """Whether it was measured in `air` or in `vacuum`."""
    value: str
    """The measured value, with the unit of its kind."""
    sigma: str
    """The measurement's standard deviation, with the value's unit: its residual is (prediction -
    value) / sigma."""
    output: str = "phi"
    """The model output observed by a static gain, a resonance, an antiresonance or a Bode value."""
    coordinate: str = "phi"
    """The coordinate of a mode frequency or an orbit amplitude."""
    frequency: str | None = None
    """The frequency of a Bode value or an orbit, with its unit."""
    drive: DriveSetting | None = None
    """The drive of an orbit measurement."""
    role: Literal["fit", "check"] = "fit"
    """`fit`: the measurement is fitted; `check`: it is predicted and reported, but not fitted."""

    @model_validator(mode="after")
    def _fields_of_the_kind(self) -> MeasurementSetting:
        for name in ("output", "coordinate", "frequency", "drive"):
            if name in self.model_fields_set and name not in USES[self.kind]:
                raise FieldError(name, f"not used by kind {self.kind!r} (it uses "
                                 f"{', '.join(USES[self.kind]) or 'only its value'})")
        return self


class Multistart(StrictModel):
    starts: int = Field(0, ge=0, le=200)
    """Further fits, each from parameters drawn uniformly in the fit variables within the bounds;
    the best is kept."""
    seed: Seed = 0
    """Seed of the start draws: the same seed gives the same starts."""


class Settings(StrictModel):
    """The models the measurements are compared with: `kinematics`; for the linear kinds
    `air_model` (in air, by default the tuned damping of the linear model) and the DC
    voltage of the equilibrium they are linearised at; for the orbit kinds (periodic
    steady state at a `drive` and `frequency`, collocation on `mesh`) `orbit_air_model`
    (by default the quasi-steady aerodynamics with the vacuum damping)."""

    kinematics: Kinematics = "exact"
    """The transmission's kinematics in every model: `exact` or `linearised`."""
    air_model: AirModel = "tuned_damping"
    """How the linear kinds' models in air account for the air."""
    orbit_air_model: AirModel = "quasi_steady"
    """How the orbit kinds' models in air account for the air."""
    mesh: MeshSettings = MeshSettings()
    """The collocation mesh of the orbit kinds' periodic steady states."""
    dc_voltage: VoltageAny = 0.0
    parameters: list[FitSetting] = Field(min_length=1, max_length=50)
    """The device parameters fitted, no path twice."""
    measurements: list[MeasurementSetting] = Field(min_length=1, max_length=500)
    """The measurements, at least one fitted, no name twice."""
    multistart: Multistart = Multistart()
    """Further fits from random starts."""

    @model_validator(mode="after")
    def _unique(self) -> Settings:
        for label, names in (("parameters", [p.path for p in self.parameters]),
                             ("measurements", [m.name for m in self.measurements])):
            repeated = sorted({n for n in names if names.count(n) > 1})
            if repeated:
                raise FieldError(label, f"{repeated[0]!r} appears twice")
        if all(m.role == "check" for m in self.measurements):
            raise FieldError("measurements", "at least one needs role: fit")
        return self


# -- validation against the device -----------------------------------------------------

def _unit_of(measurement: MeasurementSetting) -> str:
    unit = KIND_UNITS[measurement.kind]
    if unit == "coordinate":
        return OUTPUT_SI.get(measurement.coordinate, "1")
    if unit.startswith("output"):
        unit = unit.replace("output", OUTPUT_SI.get(measurement.output, "1"))
    return unit


def _actuator_output(model_outputs) -> str:
    return "x" if "x" in model_outputs else "tbeam_tip"


def _si(text: Value, unit: str, field: str, positive: bool = False) -> float:
    try:
        value = to_si(text, unit, f"a value in {unit}", f"1 {unit}")
    except UnitError as err:
        raise ConfigError(f"{field}: {err}") from None
    if positive and not value > 0:
        raise ConfigError(f"{field}: expected a positive value, got {text!r}")
    return value


def fit_parameters(study) -> list[FitParameter]:
    """The SI fit parameters of the settings; errors name the field."""
    s, device, source = study.settings, study.device, str(study.path)
    space = device.parameter_space
    out = []
    for i, item in enumerate(s.parameters):
        field = f"{source}: settings.parameters.{i}"
        if item.path not in device.parameters:
            raise ConfigError(f"{field}.path: {item.path!r} is not a parameter of device "
                              f"{device.config.name}")
        unit = space.si_unit(item.path)
        lower = _si(item.lower, unit, f"{field}.lower")
        upper = _si(item.upper, unit, f"{field}.upper")
        initial = (device.parameters[item.path] if item.initial is None
                   else _si(item.initial, unit, f"{field}.initial"))
        if not lower < upper:
            raise ConfigError(f"{field}.upper: expected upper > lower")
        if not lower <= initial <= upper:
            raise ConfigError(f"{field}: the start {initial:g} lies outside the bounds")
        if item.transform == "log" and not lower > 0:
            raise ConfigError(f"{field}.lower: a log transform needs lower > 0")
        prior = None if item.prior is None else (
            _si(item.prior.value, unit, f"{field}.prior.value"),
            _si(item.prior.sigma, unit, f"{field}.prior.sigma", positive=True))
        if prior is not None and not lower <= prior[0] <= upper:
            raise ConfigError(f"{field}.prior.value: {prior[0]:g} {unit} lies outside the "
                              f"bounds [{lower:g}, {upper:g}] {unit}")
        out.append(FitParameter(item.path, device.parameter_space.index(item.path), lower,
                                upper, initial, item.transform == "log", prior))
    return out


def check(study) -> None:
    s, device, source = study.settings, study.device, str(study.path)
    fit_parameters(study)
    for i, m in enumerate(s.measurements):
        field = f"{source}: settings.measurements.{i}"
        try:
            model = bind(device, m.environment, s.kinematics, air_model=s.air_model).model
        except ConfigError as err:
            raise ConfigError(f"{field}.environment: {err}") from None
        unit = _unit_of(m)
        _si(m.value, unit, f"{field}.value", positive=m.kind in POSITIVE_KINDS)
        _si(m.sigma, unit, f"{field}.sigma", positive=True)
        if m.kind in FREQUENCY_KINDS:
            _plausible_frequency(_si(m.value, unit, m.name), m.value, f"{field}.value")
        if m.kind in ("static_gain", "resonance", "antiresonance", "bode_magnitude",
                      "bode_phase") and m.output not in model.output_names:
            raise ConfigError(f"{field}.output: model {device.kind.name!r} has no output "
                              f"{m.output!r}; it has {list(model.output_names)}")
        if m.kind == "mode_frequency" and m.coordinate not in model.coordinates:
            raise ConfigError(f"{field}.coordinate: model {device.kind.name!r} has no "
                              f"coordinate {m.coordinate!r}; it has {list(model.coordinates)}")
        if m.kind in ("bode_magnitude", "bode_phase", *ORBIT_KINDS) and m.frequency is None:
            raise ConfigError(f"{field}.frequency: required by kind {m.kind!r}")
        if m.kind in ORBIT_KINDS:
            if m.drive is None:
                raise ConfigError(f"{field}.drive: required by kind {m.kind!r}")
            check_drives([m.drive], device, field)
            try:
                orbit_model = bind(device, m.environment, s.kinematics,
                                   air_model=s.orbit_air_model).model
            except ConfigError as err:
                raise ConfigError(f"{field}: orbit_air_model: {err}") from None
            check_mesh(s.mesh, orbit_model.n, f"{source}: settings.mesh")
            needed = {"orbit_amplitude": m.coordinate, "orbit_phase": "psi",
                      "orbit_mean_lift": "lift"}[m.kind]
            if needed not in orbit_model.output_names:
                raise ConfigError(f"{field}.kind: model {device.kind.name!r} has no "
                                  f"{needed!r} for {m.kind!r}")
        if m.frequency is not None:
            _plausible_frequency(_si(m.frequency, "Hz", f"{field}.frequency", positive=True),
                                 m.frequency, f"{field}.frequency")


def _plausible_frequency(value: float, text: str, field: str) -> None:
    if value > MAX_FREQUENCY:
        raise ConfigError(f"{field}: {excerpt(text)} is above {MAX_FREQUENCY:g} Hz, beyond "
                          "the modes a lumped model of a millimetre-scale mechanism has")


# -- solve and report -----------------------------------------------------------------------

def _orbit_observer(study, m: MeasurementSetting, cache: dict):
    """observe(p) -> Observation of one orbit measurement: the periodic steady state at the
    measurement's drive and frequency, warm-started from its last solution."""
    s = study.settings
    key = ("orbit", m.environment)
    if key not in cache:
        bound = bind(study.device, m.environment, s.kinematics, air_model=s.orbit_air_model)
        solver = PeriodicOrbitSolver(bound.model, s.mesh.mesh())
        cache[key] = (bound.model, solver, OrbitObservables(solver))
    model, solver, observables = cache[key]
    assert m.frequency is not None and m.drive is not None   # check(): an orbit needs both
    drive = Drive(_si(m.frequency, "Hz", m.name), m.drive.dc, m.drive.ac)
    name = {"orbit_amplitude": f"amplitude:{m.coordinate}", "orbit_phase": "phase",
            "orbit_mean_lift": "mean:lift"}[m.kind]
    last: list = []

    def observe(p: np.ndarray) -> Observation:
        rest = np.asarray(model.reference_coordinates(p), dtype=float).ravel()
        orbit = solver.solve(drive, p, last[0]) if last else None
        if orbit is None or not orbit.converged:
            orbit = solver.solve_from_rest(drive, p, rest)
        if not orbit.converged:
            raise SolverError(f"{m.name}: no periodic orbit at {drive.frequency:g} Hz "
                              f"({orbit.status})")
        last[:] = [orbit.z]
        return observables.observe(orbit, name)

    return observe, model


def _observer(study, m: MeasurementSetting, cache: dict):
    """observe(p) -> Observation of one measurement."""
    s = study.settings
    if m.kind in ORBIT_KINDS:
        return _orbit_observer(study, m, cache)
    if m.environment not in cache:
        bound = bind(study.device, m.environment, s.kinematics, air_model=s.air_model)
        cache[m.environment] = (bound.model, LinearObservables(bound.model, s.dc_voltage))
    model, observables = cache[m.environment]
    measured = _si(m.value, _unit_of(m), m.name)

    def reference(p):
        return np.asarray(model.reference_coordinates(p), dtype=float).ravel()

    actuator = _actuator_output(model.output_names)
    frequency = None if m.frequency is None else _si(m.frequency, "Hz", m.name)
    kinds = {
        "static_flap_gain": lambda p: observables.static_gain("phi", p, reference(p)),
        "static_actuator_gain": lambda p: observables.static_gain(actuator, p, reference(p)),
        "static_gain": lambda p: observables.static_gain(m.output, p, reference(p)),
        "amplification": lambda p: observables.gain_ratio("phi", actuator, p, reference(p)),
        "mode_frequency": lambda p: observables.natural_frequency(m.coordinate, p,
                                                                  reference(p)),
        "resonance": lambda p: observables.resonance(m.output, p, reference(p), measured),
        "antiresonance": lambda p: observables.zero_frequency(m.output, p, reference(p),
                                                              measured),
        "bode_magnitude": lambda p: observables.response(m.output, frequency, p,
                                                         reference(p))[0],
        "bode_phase": lambda p: observables.response(m.output, frequency, p,
                                                     reference(p))[1],
    }
    return kinds[m.kind], model


def _in_unit(value: float, m: MeasurementSetting) -> tuple[float, str]:
    """A SI value in the unit the measurement was given in."""
    _, unit = parse_quantity(m.value)
    if unit is None:
        return value, ""
    return float(ureg.Quantity(value, _unit_of(m)).to(unit).magnitude), f"{unit:~}"


@dataclass(frozen=True)
class Observed:
    """One measurement and the model's value of it before and after the fit [SI]."""

    setting: MeasurementSetting
    measured: float
    sigma: float
    uncalibrated: float
    """The model's value at the initial parameters."""
    calibrated: float
    """The model's value at the fitted parameters."""


@dataclass(frozen=True)
class CalibrateSolution:
    """What a calibrate study computed: the least-squares fit and every measurement's
    model value before and after it."""

    model: str
    """The model's name."""
    parameters: list[FitParameter]
    """The fitted parameters."""
    fit: Fit
    """The least-squares fit (values, standard errors, chi-square, correlation, status)."""
    observed: list[Observed]
    """The fitted measurements, then the checks."""


def solve(study) -> CalibrateSolution:
    """The least-squares fit from every start; each measurement's model value at the
    initial and the fitted parameters."""
    s, device = study.settings, study.device
    parameters = fit_parameters(study)
    cache: dict = {}
    measurements: list[tuple[MeasurementSetting, Measurement]] = []
    checks: list[tuple[MeasurementSetting, Measurement]] = []
    for m in s.measurements:
        observe, model = _observer(study, m, cache)

        def predict(p: np.ndarray, f=observe) -> tuple[float, np.ndarray]:
            return _pair(f(p))

        record = Measurement(m.name, _si(m.value, _unit_of(m), m.name),
                             _si(m.sigma, _unit_of(m), m.name), predict)
        (measurements if m.role == "fit" else checks).append((m, record))
    say(f"fitting {len(parameters)} parameters to {len(measurements)} measurements"
        + (f" ({len(checks)} more as checks)" if checks else ""))
    p_base = model.parameter_vector(device.parameters)
    calibration = Calibration(parameters, [r for _, r in measurements], p_base)
    rng = np.random.default_rng(s.multistart.seed)
    starts = [{fp.name: fp.from_u(rng.uniform(fp.to_u(fp.lower), fp.to_u(fp.upper)))
               for fp in parameters} for _ in range(s.multistart.starts)]
    fit = calibration.fit(starts)
    say(f"least squares: {fit.status} chi-square {fit.chi_square:.4g} with "
        f"{fit.degrees_of_freedom} degrees of freedom")
    initial_p = p_base.copy()
    for fp in parameters:
        initial_p[fp.index] = fp.initial

    observed = [Observed(m, record.measured, record.sigma, record.observe(initial_p)[0],
                         record.observe(fit.p)[0]) for m, record in (*measurements, *checks)]
    return CalibrateSolution(model.name, parameters, fit, observed)


def report(study, solution: CalibrateSolution) -> Result:
    """The summary, measurements.csv, parameters.csv, calibrated_device.yaml and
    calibration.png (failed when the fit did not converge)."""
    s, device = study.settings, study.device
    parameters, fit = solution.parameters, solution.fit
    rows = []
    for o in solution.observed:
        m, before, after = o.setting, o.uncalibrated, o.calibrated
        measured, unit = _in_unit(o.measured, m)
        rows.append({"name": m.name, "kind": m.kind, "role": m.role,
                     "environment": m.environment, "unit": unit, "measured": measured,
                     "sigma": _in_unit(o.sigma, m)[0],
                     "uncalibrated": _in_unit(before, m)[0],
                     "calibrated": _in_unit(after, m)[0],
                     "normalised_residual_before": (before - o.measured) / o.sigma,
                     "normalised_residual": (after - o.measured) / o.sigma})
    names = [fp.name for fp in parameters]
    summary = {
        "study": study.name, "device": device.config.name, "problem": "calibrate",
        "model": solution.model, "kinematics": s.kinematics, "air_model": s.air_model,
        "parameters": {fp.name: {"value": fit.values[fp.name],
                                 "std_error": fit.std_errors[fp.name],
                                 "initial": fp.initial, "lower": fp.lower,
                                 "upper": fp.upper, "at_bound": fit.at_bound[fp.name],
                                 "unit": device.parameter_space.si_unit(fp.name)}
                       for fp in parameters},
        "measurements": rows,
        "chi_square": fit.chi_square,
        "degrees_of_freedom": fit.degrees_of_freedom,
        "reduced_chi_square": (fit.chi_square / fit.degrees_of_freedom
                               if fit.degrees_of_freedom > 0 else None),
        "standard_errors": ("scaled by the reduced chi-square" if fit.scaled else
                            "unscaled: no more measurements than parameters"),
        "correlation": {"parameters": names, "matrix": fit.correlation.tolist()},
        "singular_values": fit.singular_values.tolist(),
        "unidentifiable": fit.unidentifiable,
        "solver_status": fit.status, "success": fit.success,
        "calibrated_device": "calibrated_device.yaml",
    }
    result = Result(summary)
    result.table("measurements.csv", list(rows[0]), [list(r.values()) for r in rows])
    result.table("parameters.csv", ["path", "unit", "initial", "value", "std_error",
                                    "lower", "upper", "at_bound"],
                 [[fp.name, device.parameter_space.si_unit(fp.name), fp.initial,
                   fit.values[fp.name], fit.std_errors[fp.name], fp.lower, fp.upper,
                   fit.at_bound[fp.name]] for fp in parameters])
    result.text("calibrated_device.yaml", calibrated_device(study, fit))
    result.figure("calibration.png", _figure(study, rows))
    if not fit.success:
        return result.failed(f"the least-squares fit did not converge ({fit.status})")
    return result


def _pair(observation: Observation) -> tuple[float, np.ndarray]:
    return observation.value, observation.gradient


def calibrated_device(study, fit) -> str:
    """The device file with the fitted values in place (`device_file`: exact SI)."""
    device = study.device
    header = [f"{device.config.name} calibrated by flapopt study {study.name}:",
              "fitted values (standard error), everything else as in the original file",
              *(f"  {name} = {shown(device, name, fit.values[name])} "
                f"(+- {device.parameter_space.display(name, error)[0]:.3g})"
                for name, error in fit.std_errors.items()),
              f"chi-square {fit.chi_square:.4g}, {fit.degrees_of_freedom} degrees of "
              "freedom"]
    return device_text(study, fit.values, header, f"calibrated by study {study.name}")


def _figure(study, rows: list[dict]):
    fig, (ax,) = plots.figure(1, height=3.0)
    positions = np.arange(len(rows))
    ax.barh(positions + 0.2, [r["normalised_residual_before"] for r in rows], height=0.4,
            color="0.7", label="uncalibrated")
    ax.barh(positions - 0.2, [r["normalised_residual"] for r in rows], height=0.4,
            color="tab:blue", label="calibrated")
    ax.set_yticks(positions, [f"{r['name']}{' (check)' if r['role'] == 'check' else ''}"
                              for r in rows])
    ax.axvline(0.0, color="k", lw=0.8)
    for bound in (-1.0, 1.0):
        ax.axvline(bound, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel("(model - measured) / sigma")
    plots.finish(fig, f"{study.device.config.name}: measurements before and after "
                      "calibration")
    return fig


def headline(summary: dict) -> list[str]:
    lines = [f"chi-square {summary['chi_square']:.4g}, {summary['degrees_of_freedom']} "
             f"degrees of freedom ({summary['standard_errors']})"]
    for name, entry in summary["parameters"].items():
        bound = " AT BOUND" if entry["at_bound"] else ""
        lines.append(f"{name} = {entry['value']:.5g} +- {entry['std_error']:.2g} "
                     f"{entry['unit']}{bound}")
    for r in summary["measurements"]:
        role = ", check" if r["role"] == "check" else ""
        lines.append(f"{r['name']}: measured {r['measured']:.4g} {r['unit']}, model "
                     f"{r['uncalibrated']:.4g} -> {r['calibrated']:.4g} "
                     f"({r['normalised_residual']:+.2f} sigma{role})")
    for combination in summary["unidentifiable"]:
        text = " + ".join(f"{w:.2f} {n}" for n, w in combination.items() if abs(w) > 1e-3)
        lines.append(f"not identifiable from these data: {text}")
    return lines
