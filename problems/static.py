"""Static response over a DC voltage range (Fig. 3.4.3 style): flap angle and actuator
displacement, with the linear and (for bimorph devices) the quadratic d31 of (3.26).
Run by `flapopt static DEVICE --voltage START:STOP:STEP` or a study with `problem:
static`."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from flapopt.problems.settings import VoltageAny, check_rated_voltage
from pydantic import model_validator

from flapopt import plots
from flapopt.analysis.linear import Linearizer
from flapopt.analysis.statics import StaticSolver
from flapopt.models import bind
from flapopt.models.common import D31Model
from flapopt.results import Result
from flapopt.schema import StrictModel


def low_voltage_gains(solver: StaticSolver, p: np.ndarray, q_rest: np.ndarray) -> np.ndarray:
    """d q / d V at 0 V by a central difference of +-1 V equilibria [SI per volt]."""
    plus = solver.solve(1.0, p, q_rest).q
    minus = solver.solve(-1.0, p, q_rest).q
    return (plus - minus) / 2.0


#: most voltages of one range
MAX_VOLTAGES = 10_001


class VoltageRange(StrictModel):
    """DC voltages from start to stop (inclusive) in steps."""

    start: VoltageAny
    stop: VoltageAny
    step: VoltageAny

    @model_validator(mode="after")
    def _ordered(self) -> VoltageRange:
        if not self.step > 0:
            raise ValueError("expected step > 0")
        if not self.stop >= self.start:
            raise ValueError("expected stop >= start")
        if self.count > MAX_VOLTAGES:
            raise ValueError(f"{self.count} voltages; at most {MAX_VOLTAGES} (use a larger "
                             "step)")
        return self

    @property
    def count(self) -> int:
        return math.floor((self.stop - self.start) / self.step + 1e-9) + 1

    def values(self) -> np.ndarray:
        return self.start + self.step * np.arange(self.count)


class Settings(StrictModel):
    voltage: VoltageRange
    """The DC voltages at which the static equilibrium is solved."""


NEEDS_DEVICE = True


def check(study) -> None:
    voltages = study.settings.voltage.values()
    check_rated_voltage(float(np.max(np.abs(voltages))), study.device,
                        f"{study.path}: settings.voltage")


@dataclass(frozen=True)
class StaticCurve:
    """The equilibria of one d31 law at every voltage of the range."""

    flap_angle: np.ndarray
    """phi at each voltage [rad]."""
    actuator_position: np.ndarray
    """The actuator's output (x, or a T-beam's tip) at each voltage [m]."""
    converged: list[bool]
    """Whether each equilibrium converged."""


@dataclass(frozen=True)
class StaticSolution:
    """What a static study computed: the equilibria over the voltage range for each d31
    law, and the rest state and low-voltage gains of the linear law."""

    voltages: np.ndarray
    """The DC voltages [V]."""
    curves: dict[str, StaticCurve]
    """The equilibria by d31 law ("linear", and "quadratic" for a bimorph)."""
    rest_flap_angle: float
    """phi at 0 V [rad]."""
    rest_actuator_position: float
    """The actuator's output at 0 V [m]."""
    flap_gain: float
    """d phi / d V at 0 V [rad/V]."""
    actuator_gain: float
    """d (actuator output) / d V at 0 V [m/V]."""


def solve(study) -> StaticSolution:
    """The equilibria over the range for each d31 law; the linear law's rest state and
    gains."""
    device = study.device
    voltages = study.settings.voltage.values()
    curves: dict[str, StaticCurve] = {}
    rest: dict[str, float] = {}
    # bimorph devices compare the linear and quadratic d31 of (3.26); others (the T-beam)
    # carry their own d31 law
    d31_models: tuple[D31Model, ...] = ("linear", "quadratic") if device.kind.can(
        "bimorph_d31") else ("linear",)
    for d31_model in d31_models:
        bound = bind(device, "vacuum", "exact", d31_model)
        model, p = bound.model, bound.p
        solver = StaticSolver(model)
        q_rest = solver.solve(0.0, p, bound.reference).q
        points = solver.sweep(voltages, p, q_rest)
        outputs = np.array([np.asarray(model.outputs(pt.q, np.zeros(model.n), pt.voltage, p))
                            .ravel() for pt in points])
        names = model.output_names
        actuator = "x" if "x" in names else "tbeam_tip"
        curves[d31_model] = StaticCurve(outputs[:, names.index("phi")],
                                        outputs[:, names.index(actuator)],
                                        [pt.converged for pt in points])
        if d31_model == "linear":
            gains = low_voltage_gains(solver, p, q_rest)
            rest_out = np.asarray(model.outputs(q_rest, np.zeros(model.n), 0.0, p)).ravel()
            output_jacobian = Linearizer(model).at(q_rest, 0.0, p).output_jacobian
            rest = {"rest_flap_angle": rest_out[names.index("phi")],
                    "rest_actuator_position": rest_out[names.index(actuator)],
                    "flap_gain": gains[model.coordinates.index("phi")],
                    "actuator_gain": float(output_jacobian[names.index(actuator)] @ gains)}
    return StaticSolution(voltages, curves, **rest)


def report(study, solution: StaticSolution) -> Result:
    """The summary, static.csv and static.png."""
    device = study.device
    voltages = solution.voltages
    flap_gain, jac_x = solution.flap_gain, solution.actuator_gain
    summary: dict = {"study": study.name, "device": device.config.name, "problem": "static",
                     "voltage_range_V": [float(voltages[0]), float(voltages[-1])],
                     "rest_flap_angle_deg": math.degrees(solution.rest_flap_angle),
                     "rest_actuator_position_um": solution.rest_actuator_position * 1e6,
                     "flap_gain_deg_per_kV": math.degrees(flap_gain) * 1e3,
                     "actuator_gain_um_per_kV": jac_x * 1e9,
                     "static_amplification_deg_per_um": math.degrees(flap_gain) / (jac_x * 1e6)}
    curves = {name: (curve.flap_angle, curve.actuator_position, curve.converged)
              for name, curve in solution.curves.items()}
    for name, (_, _, converged) in curves.items():
        summary[f"failed_points_{name}_d31"] = int(sum(not c for c in converged))

    result = Result(summary)
    header = ["voltage_V"]
    for name in curves:
        header += [f"phi_{name}_deg", f"x_{name}_um", f"converged_{name}"]
    result.table("static.csv", header, [
        [v, *(value for phi, x, ok in curves.values()
              for value in (math.degrees(phi[i]), x[i] * 1e6, ok[i]))]
        for i, v in enumerate(voltages)])
    fig, (ax_phi, ax_x) = plots.figure(2)
    for name, (phi, x, _) in curves.items():
        style = {"color": plots.COLORS[name], "ls": plots.LINESTYLES[name],
                 "label": f"{name} d31"}
        ax_phi.plot(voltages, np.degrees(phi), **style)
        ax_x.plot(voltages, x * 1e6, **style)
    ax_phi.set_ylabel("flap angle phi (deg)")
    ax_x.set_ylabel("actuator position x (um)")
    ax_x.set_xlabel("DC voltage (V)")
    plots.finish(fig, f"{device.config.name}: quasi-static response")
    result.figure("static.png", fig)
    return result



def headline(summary: dict) -> list[str]:
    return [f"{key}: {value:.4g}" for key, value in summary.items() if isinstance(value, float)]
