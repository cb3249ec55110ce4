"""A design optimisation as a sweep point: the remaining design variables re-optimised at
each point (e.g. the best lift-to-weight as a function of wing span), verified as in the
optimize kind, with the parametric sensitivities of the optimum. Each point is solved
from the neighbour's optimum and, when the frequency is free, also from the start sweep
over the frequency window (the best orbit of a continuation sweep at the point's design),
and keeps the better verified optimum: a warm start alone follows one local optimum and
can miss a resonance that overtakes it (the summary's `optimum_from` says which won).

The sensitivity of an output h(x*, P) of the optimum to an NLP parameter P (the device's
parameters that are not design variables, and the fixed drive settings) is
dh/dP = dh/dP|_x + dh/dx dx*/dP, where dx*/dP solves the KKT system at the optimum with
its active set (CasADi's derivative of the IPOPT solution,
`DesignProblem.parametric_sensitivities`). For the objective this equals the envelope
theorem's dL/dP at the multipliers."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import casadi as ca
import numpy as np
from flapopt.problems.design_settings import design_variables, limits_of, start_window

from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.device import Device
from flapopt.models import Model
from flapopt.optimize.design import DRIVE_VARIABLES
from flapopt.optimize.nlp import DesignProblem, DesignSolution
from flapopt.optimize.optimizer import DesignOptimizer, Start
from flapopt.optimize.sweep import PointOutcome, gradient_table
from flapopt.outputs import MEAN_LIFT, MICRONEWTON, lift_to_weight
from flapopt.parameters import DRIVE_UNITS


class OptimumPoint:
    """The PointAnalysis of an optimize study."""

    UNUSED_SETTINGS = ("executor", "compare", "pareto", "check_exact_kinematics",
                       "sensitivities", "solve_time_limit")

    def __init__(self, study):
        s = study.settings
        if s.multistart.starts:
            raise ValueError("multistart is not run point by point (each point starts from "
                             "its neighbour's optimum); set multistart.starts: 0")
        self.settings = s
        self.variables = design_variables(s, study.device, str(study.path))
        self.limits = limits_of(s, study.device, self.variables)
        window = start_window(s, self.variables)
        self.window = None if window is None else (window.start, window.stop, window.points)
        self._units = study.device.parameter_units
        self._built: dict[int, tuple] = {}

    def outputs(self) -> dict[str, str]:
        out = {"lift_to_weight": "1", MEAN_LIFT: MICRONEWTON.label, "weight_uN": "uN",
               "frequency_hz": "Hz", "mean_input_power_uW": "uW"}
        for v in self.variables:
            out[f"design.{v.name}"] = self._unit(v.name)
        return out

    def _unit(self, name: str) -> str:
        return (DRIVE_UNITS.get(name) or self._units.get(name, ("1", "")))[0] or "1"

    def sensitivity_paths(self, device: Device) -> list[str]:
        chosen = set(self.designed_paths())
        return [name for name in (*device.parameter_space.names, *DRIVE_VARIABLES)
                if name not in chosen]

    def drive_paths(self) -> list[str]:
        """The drive settings that are not design variables."""
        return [name for name in DRIVE_VARIABLES if name not in self.designed_paths()]

    def designed_paths(self) -> list[str]:
        """The design variables and the parameters tied to them."""
        return [path for v in self.variables for path in v.paths]

    def _tools(self, device: Device, model: Model) -> tuple[DesignProblem, ca.Function]:
        if id(model) not in self._built:
            solver = PeriodicOrbitSolver(model, self.settings.mesh.mesh())
            problem = DesignProblem(model, self.variables, self.settings.objective,
                                    self.limits, solver=solver,
                                    ipopt={"ipopt.tol": self.settings.tolerance},
                                    providers=device.kind.constraints)
            x = ca.MX.sym("x", problem.n_design + problem.n_orbit + 2)
            parameters = ca.MX.sym("P", len(model.parameter_names) + 4)
            _, lift, weight, power, _, drive, _ = problem.evaluate(x, parameters)
            h = ca.vertcat(lift_to_weight(lift, weight), MICRONEWTON.shown(lift), weight * 1e6,
                           drive[0], power * 1e6,
                           *(v.from_nlp(x[k]) for k, v in enumerate(self.variables)))
            outputs = ca.Function("optimum_outputs", [x, parameters], [
                h, ca.jacobian(h, x), ca.jacobian(h, parameters)])
            self._built[id(model)] = (model, problem, outputs)
        return self._built[id(model)][1:]

    @staticmethod
    def _solved(optimizer: DesignOptimizer, start: Start) -> tuple[DesignSolution, dict]:
        solution = optimizer.solve(start)
        return solution, optimizer.verify(solution)[0]

    def evaluate(self, device: Device, drive: Mapping[str, float], warm: Any,
                 wanted: Sequence[str]) -> PointOutcome:
        s = self.settings
        bound = s.bound(device)
        problem, outputs_function = self._tools(device, bound.model)
        base = {"drive.frequency": s.frequency, "drive.dc": s.drive.dc,
                "drive.ac": s.drive.ac, **drive}
        optimizer = DesignOptimizer(problem, bound.p, Drive(base["drive.frequency"],
                                                            base["drive.dc"], base["drive.ac"]))
        runs: list[tuple[str, DesignSolution, dict]] = []   # (label, solution, verification)
        if warm is not None and len(warm) == problem.n_design + problem.n_orbit + 2:
            start = Start(problem.values_of(warm), None, np.asarray(warm), float("nan"), [])
            runs.append(("neighbour", *self._solved(optimizer, start)))
        if warm is None or self.window is not None:
            initial = {v.name: base.get(v.name, v.initial) if v.is_drive else v.initial
                       for v in self.variables}
            initial = {k: min(max(value, v.lower), v.upper)
                       for (k, value), v in zip(initial.items(), self.variables, strict=True)}
            swept = optimizer.start(initial, self.window)
            if swept is not None:
                runs.append(("start sweep", *self._solved(optimizer, swept)))
        if not runs:
            return PointOutcome(False, "no periodic orbit converged at the start design", {})
        good = [r for r in runs if r[1].success and r[2]["verified"]]
        label, solution, verification = max(good, key=lambda r: r[1].objective) if good \
            else runs[-1]
        details = {"solver_status": solution.status, "iterations": solution.iterations,
                   "verified": verification["verified"], "optimum_from": label,
                   "starts": {lab: (sol.objective if sol.success and ver["verified"]
                                    else sol.status) for lab, sol, ver in runs},
                   "active_constraints": [a["constraint"] for a in solution.active_constraints]}
        if not good:
            return PointOutcome(False, f"IPOPT: {solution.status}; verification "
                                f"{'passed' if verification['verified'] else 'failed'}", {},
                                details=details)
        values, h_x, h_p = (np.asarray(v, dtype=float) for v in
                            outputs_function(solution.x, solution.parameters))
        names = list(self.outputs())
        outputs = dict(zip(names, values.ravel().tolist(), strict=True))
        sensitivities = {}
        if wanted:
            total = h_p + problem.parametric_sensitivities(solution, h_x)
            parameter_names = [*bound.model.parameter_names, *DRIVE_VARIABLES, "scale"]
            sensitivities = {name: gradient_table(total[k], parameter_names, wanted)
                             for k, name in enumerate(names)}
        return PointOutcome(True, solution.status, outputs, sensitivities, details=details,
                            warm=solution.x)
