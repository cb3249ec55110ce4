"""Static and linear analyses as sweep points, with exact sensitivities.

StaticPoint (a `static` study): the equilibria at the ends of its voltage range and at
0 V (continuation in the voltage, in vacuum, linear d31), reporting the flap angle at
both ends and its swing `phi_pp_deg` = phi(V_stop) - phi(V_start), the actuator's swing
`x_pp_um`, and the rest flap angle; sensitivities through the rootfinder, which CasADi
differentiates by the implicit function theorem (dq/dp = -(dr/dq)^-1 dr/dp). For a
slider-rocker with a rigid coupler also the swing the bimorph's free displacement would
give (App. B.1.2, dashed): x_free = x_eq + (free displacement per volt) V through the
kinematics (4.2), `phi_pp_free_deg` and `x_free_pp_um` (no flexure or actuator stiffness
resisting: the bound the solved swing approaches as the actuator gets stiffer).

FrequencyResponsePoint (a `freqresp` study, no locked coordinates): per environment the
undamped flap mode, the resonance of |Phi/V| near it and, once, the static flap gain,
from `analysis.observables` (exact eigenvalue and peak sensitivities)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import casadi as ca
import numpy as np

from flapopt.analysis.observables import LinearObservables
from flapopt.analysis.statics import StaticSolver
from flapopt.components import slider_rocker
from flapopt.device import Device
from flapopt.models import Model, bind
from flapopt.optimize.sweep import PointOutcome, gradient_table

DEG = math.degrees(1.0)
#: derived quantities of a rigid slider-rocker that the free-displacement swing needs
FREE_DISPLACEMENT = ("transmission.r1_0", "transmission.r2", "transmission.r3",
                     "transmission.r4", "transmission.x_eq", "actuator.free_displacement_gain")


class StaticPoint:
    """The PointAnalysis of a static study."""

    UNUSED_SETTINGS = ()

    def __init__(self, study):
        voltages = study.settings.voltage.values()
        self.start, self.stop = float(voltages[0]), float(voltages[-1])
        self.voltages = voltages
        self._built: dict[int, tuple] = {}
        model = bind(study.device, "vacuum", "exact", "linear").model
        self.actuator = "x" if "x" in model.output_names else "tbeam_tip"
        self.free_displacement = set(FREE_DISPLACEMENT) <= set(model.derived_names) \
            and "x" not in model.coordinates

    def outputs(self) -> dict[str, str]:
        out = {"phi_start_deg": "deg", "phi_stop_deg": "deg", "phi_pp_deg": "deg",
               "x_pp_um": "um", "rest_flap_angle_deg": "deg"}
        if self.free_displacement:
            out.update({"phi_pp_free_deg": "deg", "x_free_pp_um": "um"})
        return out

    def sensitivity_paths(self, device: Device) -> list[str]:
        return list(device.parameter_space.names)

    def drive_paths(self) -> list[str]:
        return []

    def designed_paths(self) -> list[str]:
        return []

    def _tools(self, model: Model) -> tuple[StaticSolver, ca.Function]:
        if id(model) not in self._built:
            solver = StaticSolver(model)
            q0 = ca.MX.sym("q0", model.n, 3)
            p = ca.MX.sym("p", len(model.parameter_names))
            scale = ca.DM(model.coordinate_scales)
            names = model.output_names
            rows = [names.index("phi"), names.index(self.actuator)]
            values = []
            for k, voltage in enumerate((self.start, self.stop, 0.0)):
                q = scale * solver.rootfinder(q0[:, k] / scale, ca.vertcat(voltage, p))
                y = model.outputs(q, ca.DM.zeros(model.n), voltage, p)
                values += [y[rows[0]], y[rows[1]]]
            phi_a, x_a, phi_b, x_b, phi_rest, _ = values
            outputs = ca.vertcat(phi_a * DEG, phi_b * DEG, (phi_b - phi_a) * DEG,
                                 (x_b - x_a) * 1e6, phi_rest * DEG)
            if self.free_displacement:
                outputs = ca.vertcat(outputs, self._free_swing(model, p))
            self._built[id(model)] = (model, solver, ca.Function(
                "static_point", [q0, p], [outputs, ca.jacobian(outputs, p)]))
        return self._built[id(model)][1:]

    def _free_swing(self, model: Model, p: ca.MX) -> ca.MX:
        """phi(V_stop) - phi(V_start) [deg] and the displacement swing [um] of the free
        bimorph through the rigid slider-rocker (4.2)."""
        derived = model.derived_parameters(p)
        c = {name: derived[model.derived_names.index(name)] for name in FREE_DISPLACEMENT}
        geometry = [c[f"transmission.{k}"] for k in ("r1_0", "r2", "r3", "r4")]
        gain, x_eq = c["actuator.free_displacement_gain"], c["transmission.x_eq"]
        phi_a, phi_b = (slider_rocker.flap_angle(x_eq + gain * v, *geometry)
                        for v in (self.start, self.stop))
        return ca.vertcat((phi_b - phi_a) * DEG, gain * (self.stop - self.start) * 1e6)

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        bound = bind(device, "vacuum", "exact", "linear")
        solver, point_function = self._tools(bound.model)
        rest = solver.solve(0.0, bound.p, bound.reference if warm is None else warm)
        if not rest.converged:
            return PointOutcome(False, f"equilibrium at 0 V: {rest.status}", {})
        points = solver.sweep(self.voltages, bound.p, rest.q)
        failed = [pt for pt in points if not pt.converged]
        if failed:
            return PointOutcome(False, f"equilibrium at {failed[0].voltage:g} V: "
                                       f"{failed[0].status}", {})
        q0 = np.column_stack([points[0].q, points[-1].q, rest.q])
        values, jacobian = point_function(q0, bound.p)
        values = np.asarray(values, dtype=float).ravel()
        jacobian = np.asarray(jacobian, dtype=float)
        names = list(self.outputs())
        outputs: dict[str, float | None] = dict(zip(names, values.tolist(), strict=True))
        sensitivities = {name: gradient_table(jacobian[k], device.parameter_space.names,
                                              wanted) for k, name in enumerate(names)
                         } if wanted else {}
        return PointOutcome(True, "converged", outputs, sensitivities, warm=rest.q)


class FrequencyResponsePoint:
    """The PointAnalysis of a freqresp study (modes and flap resonance per environment)."""

    UNUSED_SETTINGS = ("amplitude", "compare", "periodic", "reference")

    def __init__(self, study):
        s = study.settings
        if s.locked:
            raise ValueError("locked coordinates are not evaluated point by point; use the "
                             "unlocked device")
        self.settings = s
        self._built: dict[int, LinearObservables] = {}
        self._has_pitch = "psi" in bind(study.device, "vacuum", s.kinematics,
                                        air_model=s.air_model).model.coordinates

    def outputs(self) -> dict[str, str]:
        out = {"flap_gain_deg_per_V": "deg/V"}
        for env in self.settings.environments:
            out[f"{env}.flap_mode_hz"] = "Hz"
            if self._has_pitch:
                out[f"{env}.pitch_mode_hz"] = "Hz"
            out[f"{env}.flap_resonance_hz"] = "Hz"
        return out

    def sensitivity_paths(self, device: Device) -> list[str]:
        return list(device.parameter_space.names)

    def drive_paths(self) -> list[str]:
        return []

    def designed_paths(self) -> list[str]:
        return []

    def _observables(self, model: Model) -> LinearObservables:
        if id(model) not in self._built:
            self._built[id(model)] = LinearObservables(model, self.settings.dc_voltage)
        return self._built[id(model)]

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        s = self.settings
        observed = {}
        try:
            for env in s.environments:
                bound = bind(device, env, s.kinematics, air_model=s.air_model)
                observables = self._observables(bound.model)
                args = (bound.p, bound.reference)
                if "flap_gain_deg_per_V" not in observed:
                    gain = observables.static_gain("phi", *args)
                    observed["flap_gain_deg_per_V"] = (gain.value * DEG, gain.gradient * DEG)
                mode = observables.natural_frequency("phi", *args)
                observed[f"{env}.flap_mode_hz"] = (mode.value, mode.gradient)
                if self._has_pitch:
                    pitch = observables.natural_frequency("psi", *args)
                    observed[f"{env}.pitch_mode_hz"] = (pitch.value, pitch.gradient)
                peak = observables.resonance("phi", *args, near=mode.value)
                observed[f"{env}.flap_resonance_hz"] = (peak.value, peak.gradient)
        except (ValueError, RuntimeError) as err:
            return PointOutcome(False, f"linear analysis failed: {err}", {})
        names = device.parameter_space.names
        outputs: dict[str, float | None] = {name: value for name, (value, _) in observed.items()}
        sensitivities = {name: gradient_table(gradient, names, wanted)
                         for name, (_, gradient) in observed.items()} if wanted else {}
        return PointOutcome(True, "converged", outputs, sensitivities)
