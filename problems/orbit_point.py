"""One periodic steady state as a sweep point: the orbit of a periodic study at its single
frequency and drive, its report, and the exact sensitivities of its outputs to the device
parameters and drive settings (adjoint of the collocation equations,
`analysis.orbit_observables`).

A point is ok when Newton converged and the orbit re-integrated in time closes within the
study's closure tolerance. Near a fold of the branch the collocation Jacobian is nearly
singular (it is singular exactly when a Floquet multiplier equals 1, the saddle-node);
a point with a multiplier within FOLD_MARGIN of +1 is flagged `near_fold` and its
sensitivities are not reported."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from flapopt.problems.orbit_evaluation import OrbitEvaluator, orbit_at

from flapopt.analysis.orbit_observables import OrbitObservables
from flapopt.analysis.orbit_report import drive_output_unit, limit_ratio
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.device import Device
from flapopt.models import Model
from flapopt.optimize.sweep import PointOutcome, finite_or_none, gradient_table
from flapopt.parameters import DRIVE_UNITS

#: a Floquet multiplier closer than this to +1 marks a point near a fold
FOLD_MARGIN = 1e-3

DEG = math.degrees(1.0)


def orbit_outputs(model: Model) -> dict[str, tuple[str, str | None, float]]:
    """Output name -> (unit, orbit observable it is, factor from SI); an observable of
    None has no sensitivity (Floquet, closure). lift_to_weight is mean lift over the
    derived weight; peak_bending_ratio the largest of the hinges' peak bending ratios
    (its sensitivity is that of the hinge attaining it)."""
    outputs: dict[str, tuple[str, str | None, float]] = {}
    for name in model.coordinates:
        if name in ("phi", "psi"):
            outputs[f"{name}_pp_deg"] = ("deg", f"pp:{name}", DEG)
    if "psi" in model.coordinates and "phi" in model.coordinates:
        outputs["phase_deg"] = ("deg", "phase", DEG)
    if "lift" in model.output_names:
        outputs["mean_lift_uN"] = ("uN", "mean:lift", 1e6)
        outputs["peak_lift_uN"] = ("uN", "peak:lift", 1e6)
        if "weight" in model.derived_names:
            outputs["lift_to_weight"] = ("1", "lift_to_weight", 1.0)
    outputs["mean_input_power_uW"] = ("uW", "mean:input_power", 1e6)
    hinges = [name for name in model.output_names if name.endswith(".bending_ratio")]
    if hinges:
        outputs["peak_bending_ratio"] = ("1", "largest_bending", 1.0)
    for name in hinges:
        hinge = name.removesuffix(".bending_ratio")
        outputs[f"peak_bending_ratio.{hinge}"] = ("1", f"peak_abs:{name}", 1.0)
    for name in model.output_names:
        if limit_ratio(name):
            outputs[f"peak_ratio.{name}"] = ("1", f"peak_abs:{name}", 1.0)
    # the peaks of the actuator's root strain and of |psi| have no sensitivity: where the
    # dense sample that attains them switches within a step (as for the root strain of
    # LF1203 in frequency, 0.3 % off a central difference) the sampled peak's derivative is
    # not the peak's
    if "actuator.root_strain" in model.output_names:
        outputs["peak_actuator_root_strain"] = ("1", None, 1.0)
    if "psi" in model.coordinates:
        outputs["peak_abs_psi_deg"] = ("deg", None, DEG)
    for name in model.drive_output_names:
        unit, factor = drive_output_unit(name)
        outputs[f"{name}_{unit}" if unit else name] = (unit or "1", f"drive:{name}", factor)
    outputs["floquet_max_abs"] = ("1", None, 1.0)
    outputs["closure_error"] = ("1", None, 1.0)
    return outputs


#: what a frequency-range point reports (the periodic kind's headline of one branch): the
#: peaks are refined to where the exact d/df of the quantity vanishes, and their values'
#: sensitivities follow from the envelope theorem (the peak frequencies have none)
RANGE_OUTPUTS = {"peak_mean_lift_uN": "uN", "peak_frequency_hz": "Hz",
                 "flap_resonance_hz": "Hz", "flap_pp_at_resonance_deg": "deg",
                 "flap_amplitude_at_resonance_deg": "deg", "lift_to_weight": "1"}


class OrbitPoint:
    """The PointAnalysis of a periodic study with one drive: at one frequency, its orbit
    with exact sensitivities; over a frequency range, the headline numbers of its branch
    (peak mean lift and its frequency, the flap resonance and its amplitude), each peak
    located where the exact frequency derivative vanishes, with the sensitivities of
    the peak values (envelope theorem); failed if the branch is incomplete."""

    UNUSED_SETTINGS = ("executor", "reference", "trace_frequency")

    def __init__(self, study):
        self.settings = s = study.settings
        self.range = not isinstance(s.frequency, float)
        if len(s.drives) != 1:
            raise ValueError("drives: a sweep point is one orbit; give one drive and sweep "
                             "drive.ac / drive.dc to vary it")
        if s.variants:
            raise ValueError("variants: not evaluated point by point; sweep the paths "
                             "instead")
        self.device = study.device
        self.base_drive = {"drive.frequency": None if self.range else s.frequency,
                           "drive.dc": s.drives[0].dc, "drive.ac": s.drives[0].ac}
        self._built: dict[int, tuple] = {}
        self._outputs = orbit_outputs(s.bound(self.device).model)

    def outputs(self) -> dict[str, str]:
        if self.range:
            return dict(RANGE_OUTPUTS)
        return {name: unit for name, (unit, _, _) in self._outputs.items()}

    def sensitivity_paths(self, device: Device) -> list[str]:
        if self.range:      # the frequency is the branch's own: it is maximised over
            return [*device.parameter_space.names, "drive.dc", "drive.ac"]
        return [*device.parameter_space.names, *DRIVE_UNITS]

    def drive_paths(self) -> list[str]:
        """Over a frequency range the frequency is the branch's own."""
        return ["drive.dc", "drive.ac"] if self.range else list(DRIVE_UNITS)

    def designed_paths(self) -> list[str]:
        return []

    def tools(self, model: Model) -> tuple:
        """(orbit solver, evaluator, observables) of a model, built once per model."""
        if id(model) not in self._built:
            s = self.settings
            solver = PeriodicOrbitSolver(model, s.mesh.mesh(), tolerance=s.tolerance)
            self._built[id(model)] = (model, solver, OrbitEvaluator(
                solver, s.floquet, s.closure_tolerance), OrbitObservables(solver))
        return self._built[id(model)][1:]

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        bound = self.settings.bound(device)
        solver, evaluator, observables = self.tools(bound.model)
        values = {**self.base_drive, **drive}
        if self.range:
            return self._branch(device, bound, solver, evaluator, observables, values,
                                wanted)
        orbit_drive = Drive(values["drive.frequency"], values["drive.dc"], values["drive.ac"])
        if warm is not None and len(warm) == solver.size:
            orbit = solver.solve(orbit_drive, bound.p, warm)
        else:
            orbit = solver.solve_from_rest(orbit_drive, bound.p, bound.reference)
        point = evaluator.point(orbit)
        details = {k: point.get(k) for k in ("solver_status", "iterations", "residual",
                                              "verified", "stable")}
        if not (point["converged"] and point["verified"]):
            return PointOutcome(False, str(point["solver_status"]), {}, details=details)
        outputs = {name: self._reported(point, name) for name in self._outputs}
        if "peak_bending_ratio" in outputs:
            outputs["peak_bending_ratio"] = max(point["peak_bending_ratio"].values())
        if "lift_to_weight" in outputs:
            outputs["lift_to_weight"] = point["mean_lift_uN"] * 1e-6 / device.derived()["weight"]
        multipliers = np.array([complex(*m) for m in point["floquet_multipliers"]])
        flags = []
        if np.min(np.abs(multipliers - 1.0)) < FOLD_MARGIN:
            flags.append("near_fold")
        sensitivities = {}
        if wanted and not flags:
            sensitivities = self._sensitivities(observables, orbit, device, wanted)
        return PointOutcome(True, str(point["solver_status"]), outputs, sensitivities, flags,
                            details, warm=orbit.z)

    def _branch(self, device: Device, bound, solver, evaluator, observables, values,
                wanted: Sequence[str]) -> PointOutcome:

        from flapopt.analysis.continuation import FrequencyGrid, frequency_branch

        s = self.settings
        grid = FrequencyGrid(s.frequency.start, s.frequency.stop, s.frequency.points,
                             s.continuation, s.max_points)
        branch = frequency_branch(solver, bound, values["drive.dc"], values["drive.ac"], grid)
        points = [evaluator.point(o) for o in branch.orbits]
        if not branch.complete:
            return PointOutcome(False, f"the branch stopped at {branch.reached_hz} Hz: "
                                f"{branch.stop_reason}", {})
        converged = [pt for pt in points if pt["converged"]]
        if not converged:
            return PointOutcome(False, "no orbit of the branch converged", {})
        peaks = [("phi_pp_deg", "pp:phi", DEG, "flap_resonance_hz", "flap_pp_at_resonance_deg")]
        if "mean_lift_uN" in self._outputs:
            peaks.append(("mean_lift_uN", "mean:lift", 1e6, "peak_frequency_hz",
                          "peak_mean_lift_uN"))
        outputs: dict[str, float | None] = {name: None for name in RANGE_OUTPUTS}
        sensitivities: dict[str, dict[str, float | None]] = {}
        names = [*DRIVE_UNITS, *device.parameter_space.names]
        weight = device.derived().get("weight")
        for key, observable, factor, where, value_name in peaks:
            try:
                orbit, observed = self._stationary(solver, observables, branch, observable,
                                                   self._peak_bracket(points, key))
            except ValueError as err:
                return PointOutcome(False, f"the orbit at the {key} peak did not converge: "
                                    f"{err}", {})
            outputs[where] = orbit.drive.frequency
            value = observed.value * factor
            outputs[value_name] = value
            gradient = observed.gradient * factor
            if wanted:   # envelope theorem: d max_f y / dp = dy/dp at the maximising f
                sensitivities[value_name] = gradient_table(gradient, names, wanted)
            if key == "phi_pp_deg":
                outputs["flap_amplitude_at_resonance_deg"] = value / 2
                if wanted:   # halved exactly, as the amplitude
                    sensitivities["flap_amplitude_at_resonance_deg"] = gradient_table(
                        gradient, names, wanted, 0.5)
            elif weight:
                lift = observables.observe_many(orbit, ["mean:lift", "derived:weight"])
                outputs["lift_to_weight"] = lift["mean:lift"].value / lift[
                    "derived:weight"].value
                if wanted:
                    ratio = (lift["mean:lift"].gradient * lift["derived:weight"].value
                             - lift["mean:lift"].value * lift["derived:weight"].gradient) \
                        / lift["derived:weight"].value ** 2
                    sensitivities["lift_to_weight"] = gradient_table(ratio, names, wanted)
        failed = len(points) - len(converged)
        return PointOutcome(True, f"branch of {len(points)} orbits"
                            + (f", {failed} failed" if failed else ""), outputs,
                            sensitivities, details={"folds_hz": branch.folds_hz})

    @staticmethod
    def _peak_bracket(points: list[dict], key: str) -> tuple[float, float, float]:
        """(lower, best, upper) grid frequencies around the largest `key` of the branch
        (lower = upper = best at an end of the range)."""
        good = sorted((pt for pt in points if pt["converged"]), key=lambda pt: pt[
            "frequency_hz"])
        k = max(range(len(good)), key=lambda i: good[i][key])
        f = [pt["frequency_hz"] for pt in good]
        return (f[k - 1] if k > 0 else f[k]), f[k], (f[k + 1] if k < len(f) - 1 else f[k])

    @staticmethod
    def _stationary(solver, observables, branch, observable: str,
                    bracket: tuple[float, float, float]):
        """The orbit where d(observable)/df = 0 between the grid neighbours of the best
        grid point (Brent's method on the exact frequency derivative of the adjoint,
        which changes sign there), and the observable at it; the best grid point itself
        when the derivative does not bracket a maximum (a peak at an end of the range)."""
        import scipy.optimize

        seen: dict[float, tuple] = {}

        def slope(f: float) -> float:
            orbit = orbit_at(solver, branch, f)
            if not orbit.converged:
                raise ValueError(orbit.status)
            seen[f] = (orbit, observables.observe_many(orbit, [observable])[observable])
            return float(seen[f][1].gradient[0])

        lower, best, upper = bracket
        try:
            if lower < best < upper and slope(lower) > 0 > slope(upper):
                best = scipy.optimize.brentq(slope, lower, upper, xtol=1e-10 * best,
                                             rtol=1e-12)
            if best not in seen:
                slope(best)
        except ValueError:
            if best not in seen:
                slope(best)
        return seen[best]

    def _reported(self, point: dict, name: str) -> float | None:
        if name.startswith("peak_bending_ratio"):
            hinge = name.partition(".")[2]
            return finite_or_none(point["peak_bending_ratio"][hinge]) if hinge else None
        if name.startswith("peak_ratio."):
            return finite_or_none(point.get("peak_ratio", {}).get(name.partition(".")[2]))
        return finite_or_none(point.get(name))

    def _sensitivities(self, observables: OrbitObservables, orbit, device: Device,
                       wanted: Sequence[str]) -> dict[str, dict[str, float | None]]:
        names = [*DRIVE_UNITS, *device.parameter_space.names]   # theta = [f, dc, ac, p]
        special = ("lift_to_weight", "largest_bending")
        observed_names = sorted({obs for _, obs, _ in self._outputs.values()
                                 if obs is not None and obs not in special}
                                | ({"mean:lift", "derived:weight"}
                                   if "lift_to_weight" in self._outputs else set()))
        observed = observables.observe_many(orbit, observed_names)
        table: dict[str, dict[str, float | None]] = {}
        for name, (_, obs, factor) in self._outputs.items():
            if obs is None:
                continue
            if obs == "largest_bending":
                hinges = [o for o in observed if o.startswith("peak_abs:")
                          and o.endswith(".bending_ratio")]
                gradient = observed[max(hinges, key=lambda o: observed[o].value)].gradient
            elif obs == "lift_to_weight":
                lift, weight = observed["mean:lift"], observed["derived:weight"]
                gradient = (lift.gradient * weight.value - lift.value * weight.gradient) \
                    / weight.value**2
            else:
                gradient = observed[obs].gradient
            table[name] = gradient_table(gradient, names, wanted, factor)
        return table
