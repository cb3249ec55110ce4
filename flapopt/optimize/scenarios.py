"""K devices built to one design — the scenarios of a robust design (fabrication spread,
drives, environments): each scenario has its own base parameters and fixed drive, its
own periodic orbit and every limit at its own mesh points, and the design variables are
shared — but for the recourse variables: drive settings that each scenario sets for
itself (a built device driven at its own tuned frequency and amplitude, issue 27), each
scenario's copy within the variable's bounds. A scenario's device may also be off the
design in a designed parameter: its offsets delta_k (SI, additive: the device takes the
design's value + delta_k at each designed path, `formulation.Layout.offsets`), a
fabrication error about the designed value. The NLP maximises the mean of the
scenarios' objectives. It is the design NLP of
`optimize.formulation` with K scenarios, its derivatives from the kernels mapped over the
intervals and the scenarios (`optimize.kernels`), so its build and evaluation grow
linearly in K.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.models import Model
from flapopt.optimize.constraints import ConstraintProvider, Limits
from flapopt.optimize.design import DRIVE_VARIABLES, DesignVariable
from flapopt.optimize.expanded import ExpandedForm
from flapopt.optimize.formulation import (
    Objective,
    design_part,
    design_values,
    objective_value,
    orbit_part,
    scenario_parameters,
)
from flapopt.optimize.ipopt import Ipopt
from flapopt.optimize.kernels import KernelForm, flap_index
from flapopt.optimize.solve_limits import SolveLimits


@dataclass
class ScenarioSolution:
    """One solve of the scenario NLP, in SI: the shared design (`values`, every design
    variable but the recourse ones), and per scenario its objective, mean lift, weight,
    mean input power, parameters, drive (with its recourse settings), orbit and recourse
    values (`recourse_values`, empty dicts without recourse)."""

    values: dict[str, float]
    objective: float            # the mean of the scenarios'
    objectives: np.ndarray
    mean_lift: np.ndarray
    weight: np.ndarray
    mean_input_power: np.ndarray
    p: np.ndarray               # (K, n_p)
    drives: list[Drive]
    z: list[np.ndarray] = field(repr=False)
    status: str = ""
    success: bool = False
    iterations: int = 0
    wall_time_s: float = 0.0
    stopped_by: str | None = None
    x: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    lam_g: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    #: IPOPT's statistics of the solve (calls and seconds of each Function)
    stats: dict = field(default_factory=dict, repr=False)
    recourse_values: list[dict[str, float]] = field(default_factory=list)


class ScenarioProblem:
    """The design NLP of `scenarios` devices sharing the design variables (the arguments
    as `nlp.DesignProblem`'s); `recourse` names the drive variables among them that each
    scenario has its own copy of (its tuned drive)."""

    def __init__(self, model: Model, variables: list[DesignVariable], scenarios: int,
                 objective: Objective = "lift_per_weight", limits: Limits | None = None,
                 mesh: CollocationMesh | None = None,
                 solver: PeriodicOrbitSolver | None = None, ipopt: dict | None = None,
                 providers: Sequence[ConstraintProvider] = (),
                 derivatives: str = "kernels", recourse: Sequence[str] = ()):
        self.model, self.variables, self.scenarios = model, list(variables), scenarios
        names = [v.name for v in self.variables]
        for name in recourse:
            if name not in names or name not in DRIVE_VARIABLES:
                raise ValueError(f"recourse {name!r}: not a drive variable among the design "
                                 f"variables (recourse is a scenario's own drive: "
                                 f"{[n for n in names if n in DRIVE_VARIABLES]})")
        own = tuple(j for j, name in enumerate(names) if name in recourse)
        self.objective = objective
        limits = limits or Limits()
        solver = solver or PeriodicOrbitSolver(model, mesh)
        self.mesh = solver.mesh
        self.flap_index = flap_index(model)
        self.form = form = (
            KernelForm(model, self.mesh, self.variables, objective, limits, providers,
                       scenarios, own, offsets=True) if derivatives == "kernels" else
            ExpandedForm(model, self.mesh, self.variables, objective, limits, providers,
                         solver.residual, scenarios, own, offsets=True))
        self.layout, self.groups = form.layout, form.groups
        self.lbg, self.ubg = form.lbg, form.ubg
        self.ipopt = Ipopt(form, ipopt)
        self.solver = solver

    def initial_x(self, values: dict[str, float], zs: Sequence[np.ndarray],
                  recourse_values: Sequence[dict[str, float]] | None = None) -> np.ndarray:
        """Decision vector from the design (SI), each scenario's orbit (scaled) and its
        recourse values (SI; by default those in `values`)."""
        layout = self.layout
        own = recourse_values or [{}] * len(zs)
        x = np.empty(layout.size)
        for k, z in enumerate(zs):
            x[layout.design(k)] = design_part(self.variables, {**values, **own[k]})
            x[layout.orbit(k).start:layout.extras(k).stop] = orbit_part(
                self.model, self.flap_index, z)
        return x

    def values_of(self, x: np.ndarray) -> dict[str, float]:
        """The shared design (SI) in a decision vector."""
        values = design_values(self.variables, x[self.layout.design(0)])
        return {v.name: values[v.name] for j, v in enumerate(self.variables)
                if j not in self.layout.recourse}

    def recourse_values_of(self, x: np.ndarray) -> list[dict[str, float]]:
        """Each scenario's recourse values (SI) in a decision vector."""
        recourse = [self.variables[j].name for j in self.layout.recourse]
        return [{name: value for name, value in
                 design_values(self.variables, x[self.layout.design(k)]).items()
                 if name in recourse} for k in range(self.scenarios)]

    def parameters(self, p_bases: Sequence[np.ndarray], drives: Sequence[Drive],
                   objective_scale: float = 1.0,
                   offsets: Sequence[np.ndarray] | None = None) -> np.ndarray:
        """Every scenario's base parameters, fixed drive and offsets of its designed
        parameters (n_p each, SI, added to the design's value at the designed paths and
        unused elsewhere; none by default), and the objective scale."""
        n_p = len(self.model.parameter_names)
        deltas = offsets if offsets is not None else [np.zeros(n_p)] * len(p_bases)
        return np.concatenate([*(scenario_parameters(p, d.frequency, d.dc, d.ac,
                                                     np.asarray(delta, dtype=float))
                                 for p, d, delta in zip(p_bases, drives, deltas,
                                                        strict=True)),
                               [objective_scale]])

    def solve(self, x0: np.ndarray, p_bases: Sequence[np.ndarray], drives: Sequence[Drive],
              limits: SolveLimits | None = None,
              offsets: Sequence[np.ndarray] | None = None) -> ScenarioSolution:
        """IPOPT on the whole NLP from x0, minimising minus the sum of the scenarios'
        objectives over the magnitude of their mean there (`optimize.formulation`);
        `offsets` those of each scenario's designed parameters (`parameters`)."""
        scale = abs(float(self.form.evaluate(
            x0, self.parameters(p_bases, drives, offsets=offsets))[0])) or 1.0
        parameters = self.parameters(p_bases, drives, scale, offsets)
        run = self.ipopt.run(x0, parameters, self.variables, self.lbg, self.ubg, limits)
        return self._solution(run.result["x"], run.result["lam_g"], parameters, run.stats,
                              run.stopped_by, run.wall_time_s)

    def _solution(self, x: np.ndarray, lam_g: np.ndarray, parameters: np.ndarray,
                  stats: dict, stopped_by: str | None, wall: float) -> ScenarioSolution:
        objective, lift, weight, power, p, drive, _ = (
            np.asarray(v, dtype=float) for v in self.form.evaluate(x, parameters))
        K, layout = self.scenarios, self.layout
        lift, weight, power = lift.ravel(), weight.ravel(), power.ravel()
        return ScenarioSolution(
            values=self.values_of(x), objective=float(objective.ravel()[0]),
            objectives=objective_value(self.objective, lift, weight, power),
            mean_lift=lift, weight=weight, mean_input_power=power, p=p.T,
            drives=[Drive(*(float(v) for v in drive[:, k])) for k in range(K)],
            z=[x[layout.orbit(k)] for k in range(K)], status=str(stats["return_status"]),
            success=bool(stats["success"]), iterations=int(stats["iter_count"]),
            wall_time_s=wall, stopped_by=stopped_by, x=x, lam_g=lam_g, stats=stats,
            recourse_values=self.recourse_values_of(x))
