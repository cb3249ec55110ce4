"""Kinematics of the slider-rocker under a prescribed actuator displacement (App. B.1.1,
Figs B.1.1-B.1.2): "in the first step in the design optimization it is reasonable to
assume a certain actuator displacement, because flapping angle is based purely on
kinematics".

The actuator moves x = x_ref + stroke sin(2 pi tau) about the position x_ref at which
the rigid slider-rocker holds the flap angle `flap_center` (default: the device's
initial flap angle phi_0), and the flap angle follows (4.2). Reported: the flap
peak-to-peak `phi_pp_deg` (max - min over the stroke), its extremes, x_ref, the dead
point (the toggle, x = 0, where O lies on AB: phi = -arctan(r4 / r1_0)) and the margin of
the stroke's lowest angle above it, and `harmonic_distortion`, the rms of the harmonics
2..N/2 of phi(tau) over its first harmonic (zero for a pure sinusoid: "the higher the
ratio L_AB/L_OA, the closer to a pure sinusoid"). A stroke that reaches the dead point
(x_ref - stroke <= 0) is a failed point. Exact sensitivities by automatic
differentiation of (4.2)-(4.5) (extremes at the samples where they are attained).

As a study, `vary` draws phi(x) for several values of one device path (Fig. B.1.2)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Annotated, Any

import casadi as ca
import numpy as np
from pydantic import AfterValidator, Field

from flapopt import plots
from flapopt.components import slider_rocker as sr
from flapopt.console import say
from flapopt.device import Device, derive
from flapopt.optimize.sweep import PointOutcome, gradient_table
from flapopt.results import Result
from flapopt.schema import ConfigError, StrictModel, distinct, quantity

NEEDS_DEVICE = True
DEG = math.degrees(1.0)
Stroke = Annotated[float, quantity("m", "a length", "100 um", positive=True)]
Angle = Annotated[float, quantity("rad", "an angle", "45 deg")]


class Vary(StrictModel):
    path: str
    """The device parameter varied, by config path."""
    values: Annotated[list[str | float], Field(min_length=1, max_length=12),
                      AfterValidator(distinct)]
    """The parameter's values, with its unit, each drawn as its own curve phi(x)."""


class Settings(StrictModel):
    stroke: Stroke = 100e-6
    flap_center: Angle | None = None
    samples: Annotated[int, Field(ge=16, le=4096)] = 256
    """Samples of the stroke over one period, at which the flap angle and its harmonics are
    evaluated."""
    vary: Vary | None = None
    """Draw phi(x) for several values of one device parameter (Fig. B.1.2); none for the device
    alone."""


def check(study) -> None:
    if "transmission.r1_0" not in study.device.derived() or \
            study.device.config.model != "flap_pitch":
        raise ConfigError(f"{study.path}: device: the kinematics of (4.2) need a LionFly "
                          "with a rigid coupler (model flap_pitch)")
    if study.settings.flap_center is None and \
            study.device.config.transmission.initial_flap_angle is None:
        raise ConfigError(f"{study.path}: settings.flap_center: needed (the device has no "
                          "initial_flap_angle)")
    KinematicsPoint(study)   # the stroke fits the device
    if study.settings.vary is not None:
        _vary_devices(study)


class KinematicsPoint:
    """The PointAnalysis of a kinematics study."""

    UNUSED_SETTINGS = ("vary",)

    def __init__(self, study):
        self.settings = study.settings
        self._built: dict[str, ca.Function] = {}
        tau = np.arange(self.settings.samples) / self.settings.samples
        self.tau = tau

    def outputs(self) -> dict[str, str]:
        return {"phi_pp_deg": "deg", "phi_min_deg": "deg", "phi_max_deg": "deg",
                "x_ref_um": "um", "toggle_flap_angle_deg": "deg",
                "dead_point_margin_deg": "deg", "harmonic_distortion": "1"}

    def sensitivity_paths(self, device: Device) -> list[str]:
        return list(device.parameter_space.names)

    def drive_paths(self) -> list[str]:
        return []

    def designed_paths(self) -> list[str]:
        return []

    def center(self, device: Device) -> float:
        return self.settings.flap_center if self.settings.flap_center is not None else \
            device.parameters["transmission.initial_flap_angle"]

    def _function(self, device: Device) -> ca.Function:
        key = device.structure_key()
        if key not in self._built:
            names = device.parameter_space.names
            p = ca.SX.sym("p", len(names))
            d = derive(device.config, {n: p[i] for i, n in enumerate(names)})
            geometry = [d[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4")]
            center = ca.SX.sym("center")
            x_ref = sr.actuator_position(center, *geometry)
            x = x_ref + self.settings.stroke * np.sin(2 * np.pi * self.tau)
            phi = ca.vertcat(*[sr.flap_angle(xi, *geometry) for xi in ca.vertsplit(x)])
            n = self.tau.size
            harmonics = np.exp(-2j * np.pi * np.outer(np.arange(n // 2 + 1), np.arange(n)) / n)
            re = ca.mtimes(ca.DM(harmonics.real), phi) / n
            im = ca.mtimes(ca.DM(harmonics.imag), phi) / n
            power = re**2 + im**2
            distortion = ca.sqrt(ca.sum1(power[2:])) / ca.sqrt(power[1])
            toggle = sr.toggle_flap_angle(geometry[0], geometry[3])
            values = ca.vertcat(phi, x_ref, toggle, distortion)
            self._built[key] = ca.Function("kinematics", [p, center], [
                values, ca.jacobian(values, p)])
        return self._built[key]

    def curve(self, device: Device, offsets: np.ndarray) -> tuple[float, np.ndarray]:
        """x_ref and phi at x_ref + offsets (numerically, for figures)."""
        d = device.derived()
        geometry = [d[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4")]
        x_ref = float(sr.actuator_position(self.center(device), *geometry))
        return x_ref, np.array([float(sr.flap_angle(x_ref + dx, *geometry))
                                for dx in offsets])

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        values, jacobian = (np.asarray(v, dtype=float) for v in
                            self._function(device)(device.parameter_space.vector(),
                                                   self.center(device)))
        values = values.ravel()
        n = self.tau.size
        phi, x_ref, toggle, distortion = values[:n], values[n], values[n + 1], values[n + 2]
        if not np.all(np.isfinite(values)):
            return PointOutcome(False, "the mechanism does not reach the flap center or "
                                "the stroke (no real solution of (4.2))", {})
        if x_ref - self.settings.stroke <= 0:
            return PointOutcome(False, f"the stroke reaches the dead point (x_ref "
                                f"{x_ref * 1e6:.1f} um <= stroke "
                                f"{self.settings.stroke * 1e6:.1f} um)", {})
        hi, lo = int(np.argmax(phi)), int(np.argmin(phi))
        rows = {"phi_pp_deg": (phi[hi] - phi[lo], (jacobian[hi] - jacobian[lo]) * DEG, DEG),
                "phi_min_deg": (phi[lo], jacobian[lo] * DEG, DEG),
                "phi_max_deg": (phi[hi], jacobian[hi] * DEG, DEG),
                "x_ref_um": (x_ref, jacobian[n] * 1e6, 1e6),
                "toggle_flap_angle_deg": (toggle, jacobian[n + 1] * DEG, DEG),
                "dead_point_margin_deg": (phi[lo] - toggle,
                                          (jacobian[lo] - jacobian[n + 1]) * DEG, DEG),
                "harmonic_distortion": (distortion, jacobian[n + 2], 1.0)}
        names = device.parameter_space.names
        outputs: dict[str, float | None] = {k: float(v * f) for k, (v, _, f) in rows.items()}
        sensitivities = {k: gradient_table(g, names, wanted) for k, (_, g, _) in rows.items()
                         } if wanted else {}
        return PointOutcome(True, "kinematics", outputs, sensitivities)


def _vary_devices(study) -> dict[str, Device]:
    vary = study.settings.vary
    return {f"{vary.path} = {v}": study.device_with(
        {vary.path: v}, f"{study.path}: settings.vary.values.{k}")
        for k, v in enumerate(vary.values)}


@dataclass(frozen=True)
class KinematicsSolution:
    """What a kinematics study computed: each case's (the device, or one per value of
    `vary`) outcome and its curve phi(x), by label."""

    offsets: np.ndarray
    """The actuator displacements from x_ref of the curves [m]."""
    outcomes: dict[str, PointOutcome]
    """Each case's KinematicsPoint outcome (ok, status, outputs in display units)."""
    curves: dict[str, tuple[float, np.ndarray]]
    """Each case's x_ref [m] and phi [rad] at x_ref + offsets."""


def solve(study) -> KinematicsSolution:
    """Each case's kinematics and its curve phi(x)."""
    s = study.settings
    point = KinematicsPoint(study)
    devices = {"device": study.device} if s.vary is None else _vary_devices(study)
    offsets = np.linspace(-s.stroke, s.stroke, 81)
    outcomes, curves = {}, {}
    for label, device in devices.items():
        outcome = point.evaluate(device, {}, None, [])
        outcomes[label] = outcome
        curves[label] = point.curve(device, offsets)
        say(f"{label}: " + (f"flap {outcome.outputs['phi_pp_deg']:.1f} deg p-p about "
                            f"{math.degrees(point.center(device)):.1f} deg, dead point "
                            f"{outcome.outputs['toggle_flap_angle_deg']:.1f} deg"
                            if outcome.ok else outcome.status))
    return KinematicsSolution(offsets, outcomes, curves)


def report(study, solution: KinematicsSolution) -> Result:
    """The summary, kinematics.csv and kinematics.png (failed when no case reaches its
    stroke)."""
    s = study.settings
    offsets, curves = solution.offsets, solution.curves
    entries = {label: {"ok": outcome.ok, "status": outcome.status, **outcome.outputs}
               for label, outcome in solution.outcomes.items()}
    summary = {"study": study.name, "device": study.device.config.name,
               "problem": "kinematics", "stroke_um": s.stroke * 1e6,
               "flap_center_deg": math.degrees(KinematicsPoint(study).center(study.device)),
               "cases": entries}
    result = Result(summary)
    header = ["case", "x_minus_x_ref_um", "x_um", "phi_deg"]
    result.table("kinematics.csv", header, [
        [label, dx * 1e6, (x_ref + dx) * 1e6, math.degrees(value)]
        for label, (x_ref, phi) in curves.items() for dx, value in zip(offsets, phi,
                                                                      strict=True)])
    fig, axes = plots.figure(1, height=3.4)
    for (label, (x_ref, phi)), color in zip(curves.items(), plots.cycle(), strict=False):
        axes[0].plot(offsets * 1e6, np.degrees(phi), color=color,
                     label=f"{label} (x_ref {x_ref * 1e6:.0f} um)")
    axes[0].set_xlabel("actuator displacement from x_ref (um)")
    axes[0].set_ylabel("flap angle phi (deg)")
    plots.finish(fig, f"{study.device.config.name}: flapping with a prescribed actuator "
                      f"displacement (+-{s.stroke * 1e6:.0f} um)")
    result.figure("kinematics.png", fig)
    if not any(e["ok"] for e in entries.values()):
        return result.failed("no case reaches its stroke")
    return result


def headline(summary: dict) -> list[str]:
    return [f"{label}: " + (f"phi p-p {e['phi_pp_deg']:.2f} deg, distortion "
                            f"{e['harmonic_distortion']:.3f}, dead point margin "
                            f"{e['dead_point_margin_deg']:.1f} deg" if e["ok"]
                            else e["status"]) for label, e in summary["cases"].items()]
