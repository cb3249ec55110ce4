"""Modes and linear frequency response from V to every coordinate, air and vacuum
(Figs. 3.4.4-3.4.5, 4.3.4-4.3.5)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Annotated, Literal

import numpy as np
from flapopt.problems import orbit_sweeps
from flapopt.problems.mesh_settings import check_mesh
from flapopt.problems.periodic_settings import Settings as PeriodicSettings
from flapopt.problems.settings import (
    Frequency,
    FrequencyRange,
    VoltageAny,
    check_drives,
    check_rated_voltage,
    refuse_old_transmission_key,
)
from pydantic import AfterValidator, Field, model_validator

from flapopt import plots
from flapopt.analysis.linear import Linearizer, LinearSystem
from flapopt.analysis.statics import StaticSolver
from flapopt.config import load_device
from flapopt.console import say
from flapopt.device import Device
from flapopt.models import ModelError, bind, build_model
from flapopt.models.common import AirModel, Environment, Kinematics, air_model_record
from flapopt.outputs import MEAN_LIFT
from flapopt.results import Result, SolverError
from flapopt.schema import ConfigError, Force, Names, StrictModel, distinct


class ThrustPoint(StrictModel):
    frequency: Frequency
    thrust: Force


class Reference(StrictModel):
    """Measured values to set beside the model's: resonances, and mean thrust at given
    frequencies (for the `periodic` sweep)."""

    resonances_hz: list[Frequency] = []
    """Measured resonance frequencies, each set beside the model's nearest mode."""
    thrust: list[ThrustPoint] = []
    """Measured mean thrusts at given frequencies, each set beside the `periodic` sweep's thrust
    interpolated there (for every drive)."""


class Settings(StrictModel):
    """The linear responses are per volt; `amplitude` records the drive of the experiment
    being compared with (it matters for the nonlinear studies, not for these). `periodic`
    adds nonlinear steady states over frequency (the settings of a `periodic` study) to
    the same study, e.g. the thrust of a clapping wing against frequency. `locked` holds
    coordinates at their equilibrium in the linear analysis (e.g. `[psi]`: the flap mode
    of a flap-pitch device with its pitch locked). `compare` names other device files
    (relative to the study file, e.g. a calibrated device) analysed with the same settings
    and set beside the device's results and the measured values."""

    environments: Annotated[list[Literal["air", "vacuum"]], Field(min_length=1),
                            AfterValidator(distinct)] = ["air", "vacuum"]
    """The environments analysed, each once."""
    frequency: FrequencyRange
    """The frequencies of the responses."""
    amplitude: VoltageAny = 1.0
    dc_voltage: VoltageAny = 0.0
    kinematics: Kinematics = "exact"
    """The transmission's kinematics of the linearised models: `exact` or `linearised`."""
    air_model: AirModel = "tuned_damping"
    """How the models in air account for the air."""
    locked: Names = []
    compare: dict[str, str] = {}
    _renamed = model_validator(mode="before")(refuse_old_transmission_key)
    periodic: PeriodicSettings | None = None
    reference: Reference = Reference()
    """Measured values set beside the model's."""


NEEDS_DEVICE = True


def check(study) -> None:
    s = study.settings
    compared_devices(study)
    for env in s.environments:
        try:
            model = build_model(study.device, env, s.kinematics, air_model=s.air_model)
        except ModelError as err:
            raise ConfigError(f"{study.path}: settings: {err}") from None
        for name in s.locked:
            if name not in model.coordinates or name == "phi":
                raise ConfigError(f"{study.path}: settings.locked: {name!r} is not a "
                                  f"coordinate that can be locked; expected one of "
                                  f"{[c for c in model.coordinates if c != 'phi']}")
    check_rated_voltage(abs(s.dc_voltage) + abs(s.amplitude), study.device,
                        f"{study.path}: settings.dc_voltage + amplitude")
    if study.settings.periodic is not None:
        check_drives(study.settings.periodic.drives, study.device, str(study.path))
        check_mesh(study.settings.periodic.mesh, model.n,
                   f"{study.path}: settings.periodic.mesh")


_UNITS = {"phi": ("deg/V", math.degrees(1.0)), "psi": ("deg/V", math.degrees(1.0)),
          "psi_A": ("deg/V", math.degrees(1.0)), "psi_B": ("deg/V", math.degrees(1.0)),
          "x": ("um/V", 1e6)}
_LABELS = {"phi": "flap Phi/V", "psi": "pitch Psi/V", "psi_A": "pitch Psi_A/V",
           "psi_B": "pitch Psi_B/V", "x": "actuator X/V"}


def compared_devices(study) -> dict[str, Device]:
    """The devices of `compare`, loaded; errors name the entry."""
    out = {}
    for name, path in study.settings.compare.items():
        try:
            out[name] = Device.from_config(load_device(study.path.parent / path,
                                                       study.inputs))
        except ConfigError as err:
            raise ConfigError(f"{study.path}: settings.compare.{name}: {err}") from None
    return out


def analyse(study, device: Device, environment: Environment
            ) -> tuple[LinearSystem, np.ndarray]:
    """Linear system at the static equilibrium for one environment, and frequencies."""
    s = study.settings
    bound = bind(device, environment, s.kinematics, air_model=s.air_model)
    model, p = bound.model, bound.p
    solver = StaticSolver(model)
    rest = solver.solve(0.0, p, bound.reference)
    point = solver.solve(s.dc_voltage, p, rest.q) if s.dc_voltage else rest
    if not point.converged:
        raise SolverError(f"static equilibrium at {s.dc_voltage} V failed: {point.status}")
    frequencies = np.linspace(s.frequency.start, s.frequency.stop, s.frequency.points)
    system = Linearizer(model).at(point.q, s.dc_voltage, p)
    return system.with_locked([model.coordinates.index(c) for c in s.locked]), frequencies


@dataclass(frozen=True)
class LinearAnalysis:
    """One device's linear system in one environment."""

    system: LinearSystem
    """Linearised at the static equilibrium at the DC voltage, `locked` coordinates held."""
    coordinates: list[str]
    """The model's coordinates (locked ones included)."""


@dataclass(frozen=True)
class FreqrespSolution:
    """What a freqresp study computed: the linear systems of the device and of each
    compared device in every environment, and the `periodic` steady states."""

    frequencies: np.ndarray
    """The frequencies of the responses [Hz]."""
    analyses: dict[str, dict[Environment, LinearAnalysis]]
    """By device ("" the study's, else the name in `compare`), then environment."""
    compared_devices: dict[str, str]
    """Each compared device's name, by its name in `compare`."""
    steady_states: orbit_sweeps.Sweep | None
    """The nonlinear steady states of the `periodic` settings (None without them)."""


def _linear_analyses(study, device: Device) -> tuple[dict[Environment, LinearAnalysis], np.ndarray]:
    """The device's linear system in each environment; the frequencies."""
    s = study.settings
    analyses, frequencies = {}, None
    for env in s.environments:
        system, frequencies = analyse(study, device, env)
        coordinates = build_model(device, env, s.kinematics, air_model=s.air_model).coordinates
        analyses[env] = LinearAnalysis(system, list(coordinates))
    assert frequencies is not None   # at least one environment
    return analyses, frequencies


def solve(study) -> FreqrespSolution:
    """The linear systems of the device and the compared devices; the `periodic` sweep."""
    s = study.settings
    own, frequencies = _linear_analyses(study, study.device)
    analyses, names = {"": own}, {}
    for name, device in compared_devices(study).items():
        say(f"compared device {name}: {device.config.name}")
        analyses[name], _ = _linear_analyses(study, device)
        names[name] = device.config.name
    swept = None
    if s.periodic is not None:
        swept = orbit_sweeps.sweep_device(dataclasses.replace(study, settings=s.periodic),
                                          None, s.periodic.kinematics)
    return FreqrespSolution(frequencies, analyses, names, swept)


def _analysis(study, analyses: dict[Environment, LinearAnalysis], frequencies: np.ndarray
              ) -> tuple[dict, dict]:
    """Per environment: the summary entry (modes, resonance, zero, damping, measured
    values beside) and the responses by output."""
    s = study.settings
    entries, responses = {}, {}
    for env, analysis in analyses.items():
        system = analysis.system
        modes, shapes = system.natural_frequencies()
        names = sorted((c for c in analysis.coordinates if c not in s.locked),
                       key=lambda n: n != "phi")
        responses[env] = {n: system.output_response(frequencies, n) for n in names}
        entry = {
            **air_model_record(env, s.air_model),
            "modes_hz": modes.tolist(),
            "mode_shapes": shapes.T.tolist(),
            "resonance_hz": float(frequencies[np.argmax(np.abs(responses[env]["phi"]))]),
            "damping_ratios": _damping_ratios(system),
        }
        if "x" in names:
            zeros = system.zeros_hz("x")
            entry["actuator_zero_hz"] = float(zeros[0]) if len(zeros) else None
        if s.reference.resonances_hz:
            entry["reference_resonances"] = _nearest_modes(entry["modes_hz"],
                                                           s.reference.resonances_hz)
        entries[env] = entry
    return entries, responses


def report(study, solution: FreqrespSolution) -> Result:
    """The summary, freqresp.csv, the Bode plots and the steady states' table and
    figure."""
    s = study.settings
    frequencies = solution.frequencies
    summary: dict = {"study": study.name, "device": study.device.config.name,
                     "problem": "freqresp", "amplitude_V": s.amplitude,
                     "dc_voltage_V": s.dc_voltage, "kinematics": s.kinematics,
                     "locked": s.locked}
    responses = {}
    for name, analyses in solution.analyses.items():
        entries, responses[name] = _analysis(study, analyses, frequencies)
        if name:
            summary.setdefault("compare", {})[name] = {
                "device": solution.compared_devices[name], "file": s.compare[name], **entries}
        else:
            summary.update(entries)
    own = responses[""]
    swept = solution.steady_states
    if swept is not None:
        summary["periodic"] = _steady_state_block(study, swept)

    result = Result(summary)
    header, columns = ["frequency_hz"], [frequencies]
    for device_name, by_env in responses.items():
        prefix = f"{device_name}_" if device_name else ""
        for env, by_name in by_env.items():
            for name, h in by_name.items():
                unit, factor = _UNITS[name]
                header += [f"{prefix}{env}_{name}_magnitude_{unit.replace('/', '_per_')}",
                           f"{prefix}{env}_{name}_phase_deg"]
                columns += [np.abs(h) * factor, np.degrees(np.unwrap(np.angle(h)))]
    result.table("freqresp.csv", header, np.column_stack(columns).tolist())
    for name in next(iter(own.values())):
        result.figure(f"bode_{name}.png", _bode(study, frequencies, responses, name))
    if swept is not None:
        points = swept.points
        fields = list(dict.fromkeys(k for pt in points for k, v in pt.items()
                                    if not isinstance(v, dict | list)))
        result.table("periodic.csv", fields, [[pt.get(k) for k in fields] for pt in points])
        result.figure("periodic.png", _steady_state_figure(study, points))
    return result


def _nearest_modes(modes: list[float], references: list[float]) -> list[dict]:
    """Each measured resonance with the nearest model mode and their ratio."""
    return [{"reference_hz": f, "model_hz": (m := min(modes, key=lambda x: abs(x - f))),
             "model_over_reference": m / f} for f in references]


def _force_key(points: list[dict]) -> tuple[str, str]:
    """The mean aerodynamic force a sweep reports: thrust (mN) or lift (uN)."""
    return (("mean_thrust_mN", "mean thrust (mN)")
            if any(pt.get("mean_thrust_mN") is not None for pt in points)
            else (MEAN_LIFT, "mean lift (uN)"))


def _steady_state_block(study, swept: orbit_sweeps.Sweep) -> dict:
    """The summary of the nonlinear steady states of the `periodic` settings, with the
    largest mean force per drive and the model's value at each reference frequency."""
    settings = study.settings.periodic
    key, _ = _force_key(swept.points)
    block: dict = {"drives": [d.model_dump() for d in settings.drives],
                   "complete": swept.complete, "branches": swept.branches,
                   "points": swept.points, "peaks": []}
    groups = orbit_sweeps.drive_groups(swept.points)
    for (dc, ac), pts in groups.items():
        best = max(pts, key=lambda pt: pt.get(key) or -math.inf)
        block["peaks"].append({"voltage_dc_V": dc, "voltage_ac_V": ac, key: best.get(key),
                               "frequency_hz": best["frequency_hz"]})
    comparison = []
    for ref in study.settings.reference.thrust:
        for (dc, ac), pts in groups.items():
            f = np.array([pt["frequency_hz"] for pt in pts])
            thrust = np.array([pt.get("mean_thrust_mN") or np.nan for pt in pts])
            model = float(np.interp(ref.frequency, f, thrust)) if f.min() <= ref.frequency \
                <= f.max() else None
            comparison.append({"frequency_hz": ref.frequency, "voltage_dc_V": dc,
                               "voltage_ac_V": ac, "reference_mN": ref.thrust * 1e3,
                               "model_mN": model,
                               "model_over_reference": None if model is None
                               else model / (ref.thrust * 1e3)})
    if comparison:
        block["reference_thrust"] = comparison
    return block


def _steady_state_figure(study, points: list[dict]):
    key, label = _force_key(points)
    curves = {f"{dc:g} VDC / {ac:g} VAC": tuple([pt[k] for pt in pts] for k in
                                               ("frequency_hz", "phi_pp_deg", key))
              for (dc, ac), pts in orbit_sweeps.drive_groups(points).items()}
    return plots.flap_and_lift(curves, f"{study.device.config.name}: nonlinear steady "
                                       "state by collocation", force_label=label)


def _damping_ratios(system: LinearSystem) -> list[float]:
    poles = system.damped_poles()
    poles = poles[np.imag(poles) > 0]
    poles = poles[np.argsort(np.abs(poles))]
    return [float(-np.real(z) / np.abs(z)) for z in poles]


def _bode(study, frequencies, responses, name):
    """Magnitude and phase of one output per environment, for the device (its colours)
    and each compared device (one colour each, the environments' line styles)."""
    unit, factor = _UNITS[name]
    label = _LABELS[name]
    fig, (ax_mag, ax_phase) = plots.figure(2)
    others = iter(("tab:red", "tab:purple", "tab:brown", "tab:olive"))
    for device_name, by_env in responses.items():
        color = next(others) if device_name else None
        for env, by_name in by_env.items():
            h = by_name[name]
            style = {"color": color or plots.COLORS[env], "ls": plots.LINESTYLES[env],
                     "label": f"{device_name + ', ' if device_name else ''}{env}"}
            ax_mag.semilogy(frequencies, np.abs(h) * factor, **style)
            ax_phase.plot(frequencies, np.degrees(np.unwrap(np.angle(h))), **style)
    for reference in study.settings.reference.resonances_hz:
        ax_mag.axvline(reference, color="0.5", lw=0.8, ls=":")
    ax_mag.set_ylabel(f"|{label}| ({unit})")
    ax_phase.set_ylabel("phase (deg)")
    ax_phase.set_xlabel("frequency (Hz)")
    plots.finish(fig, f"{study.device.config.name}: {label}, linear model")
    return fig


def headline(summary: dict) -> list[str]:
    """Lines for the terminal: modes and resonance per environment, steady-state peaks
    and the comparison with measured values."""
    lines = []
    devices = [("", summary), *((f"{name}: ", entry)
                                for name, entry in summary.get("compare", {}).items())]
    for label, entries in devices:
        for env in ("air", "vacuum"):
            if env not in entries:
                continue
            entry = entries[env]
            modes = ", ".join(f"{f:.2f}" for f in entry["modes_hz"])
            zero = entry.get("actuator_zero_hz")
            lines.append(f"{label}{env}: modes {modes} Hz, resonance "
                         f"{entry['resonance_hz']:.2f} Hz"
                         + (f", actuator zero {zero:.2f} Hz" if zero else ""))
            for ref in entry.get("reference_resonances", []):
                lines.append(f"  measured {ref['reference_hz']:g} Hz: nearest mode "
                             f"{ref['model_hz']:.2f} Hz (x{ref['model_over_reference']:.2f})")
    block = summary.get("periodic")
    if block:
        for peak in block["peaks"]:
            key = next(k for k in peak if k.startswith("mean_"))
            lines.append(f"{peak['voltage_dc_V']:g} VDC / {peak['voltage_ac_V']:g} VAC: "
                         f"peak {key} {peak[key]:.4g} at {peak['frequency_hz']:.2f} Hz")
        for ref in block.get("reference_thrust", []):
            model = "n/a" if ref["model_mN"] is None else f"{ref['model_mN']:.3g} mN"
            lines.append(f"thrust at {ref['frequency_hz']:g} Hz: model {model}, measured "
                         f"{ref['reference_mN']:g} mN")
    return lines
