"""Modes and linear frequency response from V to every coordinate, air and vacuum
(Figs. 3.4.4-3.4.5, 4.3.4-4.3.5)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict

from flapopt import plots
from flapopt.analysis.linear import Linearizer, LinearSystem
from flapopt.analysis.statics import StaticSolver, rest_guess
from flapopt.models import build_model
from flapopt.results import ResultWriter
from problems.settings import FrequencyRange, VoltageAny


class Settings(BaseModel):
    """The linear responses are per volt; `amplitude` records the drive of the experiment
    being compared with (it matters for the nonlinear studies, not for these)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    environments: list[Literal["air", "vacuum"]] = ["air", "vacuum"]
    frequency: FrequencyRange
    amplitude: VoltageAny = 1.0
    dc_voltage: VoltageAny = 0.0
    transmission: Literal["nonlinear", "linear"] = "nonlinear"


_UNITS = {"phi": ("deg/V", math.degrees(1.0)), "psi": ("deg/V", math.degrees(1.0)),
          "x": ("um/V", 1e6)}


def analyse(study, environment: str) -> tuple[LinearSystem, np.ndarray]:
    """Linear system at the static equilibrium for one environment, and frequencies."""
    s = study.settings
    device = study.device
    model = build_model(device, environment, s.transmission)
    p = model.parameter_vector(device.parameters)
    solver = StaticSolver(model)
    rest = solver.solve(0.0, p, rest_guess(model, device.parameters))
    point = solver.solve(s.dc_voltage, p, rest.q) if s.dc_voltage else rest
    if not point.converged:
        raise RuntimeError(f"static equilibrium at {s.dc_voltage} V failed: {point.status}")
    frequencies = np.linspace(s.frequency.start, s.frequency.stop, s.frequency.points)
    return Linearizer(model).at(point.q, s.dc_voltage, p), frequencies


def run(study, destination: Path) -> dict:
    s = study.settings
    summary: dict = {"study": study.name, "device": study.device.config.name,
                     "problem": "freqresp", "amplitude_V": s.amplitude,
                     "dc_voltage_V": s.dc_voltage, "transmission": s.transmission}
    responses: dict[str, dict[str, np.ndarray]] = {}
    frequencies = None
    for env in s.environments:
        system, frequencies = analyse(study, env)
        modes, shapes = system.natural_frequencies()
        names = ["phi", "psi"] if "psi" in system.output_names else ["phi", "x"]
        responses[env] = {n: system.output_response(frequencies, n) for n in names}
        entry = {
            "modes_hz": modes.tolist(),
            "mode_shapes": shapes.T.tolist(),
            "resonance_hz": float(frequencies[np.argmax(np.abs(responses[env]["phi"]))]),
            "damping_ratios": _damping_ratios(system),
        }
        if "x" in names:
            zeros = system.zeros_hz("x")
            entry["actuator_zero_hz"] = float(zeros[0]) if len(zeros) else None
        summary[env] = entry

    with ResultWriter(destination, study.resolved()) as out:
        out.write_summary(summary)
        header, columns = ["frequency_hz"], [frequencies]
        for env, by_name in responses.items():
            for name, h in by_name.items():
                unit, factor = _UNITS[name]
                header += [f"{env}_{name}_magnitude_{unit.replace('/', '_per_')}",
                           f"{env}_{name}_phase_deg"]
                columns += [np.abs(h) * factor, np.degrees(np.unwrap(np.angle(h)))]
        out.write_csv("freqresp.csv", header, np.column_stack(columns).tolist())
        for name in next(iter(responses.values())):
            fig = _bode(study, frequencies, responses, name)
            out.save_figure(f"bode_{name}.png", fig)
            plots.close(fig)
    return summary


def _damping_ratios(system: LinearSystem) -> list[float]:
    poles = system.damped_poles()
    poles = poles[np.imag(poles) > 0]
    poles = poles[np.argsort(np.abs(poles))]
    return [float(-np.real(z) / np.abs(z)) for z in poles]


def _bode(study, frequencies, responses, name):
    unit, factor = _UNITS[name]
    label = {"phi": "flap Phi/V", "psi": "pitch Psi/V", "x": "actuator X/V"}[name]
    fig, (ax_mag, ax_phase) = plots.figure(2)
    for env, by_name in responses.items():
        h = by_name[name]
        style = {"color": plots.COLORS[env], "ls": plots.LINESTYLES[env], "label": env}
        ax_mag.semilogy(frequencies, np.abs(h) * factor, **style)
        ax_phase.plot(frequencies, np.degrees(np.unwrap(np.angle(h))), **style)
    ax_mag.set_ylabel(f"|{label}| ({unit})")
    ax_phase.set_ylabel("phase (deg)")
    ax_phase.set_xlabel("frequency (Hz)")
    plots.finish(fig, f"{study.device.config.name}: {label}, linear model")
    return fig


def headline(summary: dict) -> list[str]:
    """Lines for the terminal: modes and resonance per environment."""
    lines = []
    for env in ("air", "vacuum"):
        if env in summary:
            modes = ", ".join(f"{f:.2f}" for f in summary[env]["modes_hz"])
            lines.append(f"{env}: modes {modes} Hz, resonance "
                         f"{summary[env]['resonance_hz']:.2f} Hz")
    return lines
