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

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from flapopt.problems.orbit_evaluation import OrbitEvaluator, orbit_at

from flapopt.analysis.orbit_observables import OrbitObservables, lift_to_weight_observation
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.device import Device
from flapopt.models import Model
from flapopt.optimize.sweep import PointOutcome, finite_or_none, gradient_table
from flapopt.outputs import MEAN_LIFT, MICRONEWTON, Quantity, lift_to_weight, point_quantities
from flapopt.parameters import DRIVE_UNITS

#: a Floquet multiplier closer than this to +1 marks a point near a fold
FOLD_MARGIN = 1e-3


def orbit_outputs(model: Model) -> dict[str, Quantity]:
    """The quantities of the output catalogue a sweep point of an orbit reports
    (`flapopt.outputs.point_quantities`), by key."""
    return {q.key: q for q in point_quantities(model)}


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
        return {name: q.unit.label or "1" for name, q in self._outputs.items()}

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
        outputs = {name: self._reported(point, q, device) for name, q in self._outputs.items()}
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
        flap = next(q for q in self._outputs.values() if q.name == "phi_pp")
        lift = self._outputs.get(MEAN_LIFT)
        peaks = [(flap, "flap_resonance_hz", "flap_pp_at_resonance_deg")]
        if lift is not None:
            peaks.append((lift, "peak_frequency_hz", "peak_mean_lift_uN"))
        outputs: dict[str, float | None] = {name: None for name in RANGE_OUTPUTS}
        sensitivities: dict[str, dict[str, float | None]] = {}
        names = [*DRIVE_UNITS, *device.parameter_space.names]
        weight = device.derived().get("weight")
        for quantity, where, value_name in peaks:
            try:
                orbit, observed = self._stationary(solver, observables, branch,
                                                   quantity.observable,
                                                   self._peak_bracket(points, quantity.key))
            except ValueError as err:
                return PointOutcome(False, f"the orbit at the {quantity.key} peak did not "
                                    f"converge: {err}", {})
            outputs[where] = orbit.drive.frequency
            factor = quantity.unit.factor
            value = observed.value * factor
            outputs[value_name] = value
            gradient = observed.gradient * factor
            if wanted:   # envelope theorem: d max_f y / dp = dy/dp at the maximising f
                sensitivities[value_name] = gradient_table(gradient, names, wanted)
            if quantity is flap:
                outputs["flap_amplitude_at_resonance_deg"] = value / 2
                if wanted:   # halved exactly, as the amplitude
                    sensitivities["flap_amplitude_at_resonance_deg"] = gradient_table(
                        gradient, names, wanted, 0.5)
            elif weight:
                at_peak = observables.observe_many(orbit, ["mean:lift", "derived:weight"])
                ratio = lift_to_weight_observation(at_peak["mean:lift"],
                                                   at_peak["derived:weight"])
                outputs["lift_to_weight"] = ratio.value
                if wanted:
                    sensitivities["lift_to_weight"] = gradient_table(ratio.gradient, names,
                                                                     wanted)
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

    @staticmethod
    def _reported(point: dict, quantity: Quantity, device: Device) -> float | None:
        """A quantity of a converged point (its report, Floquet multipliers and closure
        error), in its display unit."""
        if quantity.observable == "largest_bending":
            return max(point["peak_bending_ratio"].values())
        if quantity.observable == "lift_to_weight":
            return lift_to_weight(MICRONEWTON.si_of(point[MEAN_LIFT]),
                                  device.derived()["weight"])
        if quantity.declared.nested:
            return finite_or_none(point.get(quantity.declared.nested, {}).get(
                quantity.member))
        return finite_or_none(point.get(quantity.key))

    def _sensitivities(self, observables: OrbitObservables, orbit, device: Device,
                       wanted: Sequence[str]) -> dict[str, dict[str, float | None]]:
        names = [*DRIVE_UNITS, *device.parameter_space.names]   # theta = [f, dc, ac, p]
        observed = observables.observe_quantities(orbit, list(self._outputs.values()))
        return {name: gradient_table(observed[name].gradient, names, wanted,
                                     self._outputs[name].unit.factor)
                for name in self._outputs if name in observed}
