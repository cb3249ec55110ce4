"""A design optimisation run: start the NLP from a continuation sweep at the initial
design, solve it (optionally from several random starts), and verify the optimum by
re-solving its orbit alone and re-integrating it in time."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flapopt.analysis.continuation import FrequencyGrid, frequency_branch
from flapopt.analysis.orbit_report import orbit_samples, report
from flapopt.analysis.periodic import Drive, PeriodicOrbit
from flapopt.analysis.simulation import IntegrationError, PeriodIntegrator
from flapopt.models import BoundModel
from flapopt.optimize.design import parameter_values
from flapopt.optimize.nlp import DesignProblem, DesignSolution
from flapopt.optimize.solve_limits import SolveLimits
from flapopt.outputs import MEAN_LIFT, MICRONEWTON

#: limits of the verification: relative change of the mean lift when the orbit is
#: re-solved alone, closure error of the re-integrated orbit (scaled state), and the
#: largest excess of a limit over its bound (its dimensionless ratio) at the mesh points
#: of the re-solved orbit
VERIFY_LIFT_CHANGE = 1e-6
VERIFY_CLOSURE = 1e-5
VERIFY_CONSTRAINT_EXCESS = 1e-6


@dataclass(frozen=True)
class Start:
    """An NLP starting point: the design values, the orbit (None for a start from a
    neighbour's solution) and its decision vector."""

    values: dict[str, float]
    orbit: PeriodicOrbit | None
    x0: np.ndarray
    objective: float
    sweep: list[tuple[float, float]]   # (frequency, objective) of the initial sweep


class DesignOptimizer:
    """Runs a DesignProblem from a base device (parameter vector and drive)."""

    def __init__(self, problem: DesignProblem, p_base: np.ndarray, drive: Drive):
        self.problem = problem
        self.solver = problem.solver
        self.model = problem.model
        self.p_base = np.asarray(p_base, dtype=float)
        self.drive = drive
        self.integrator = PeriodIntegrator(self.model)

    # -- designs ----------------------------------------------------------------------

    def parameters_of(self, values: dict[str, float]) -> np.ndarray:
        """The parameter vector of a design (values by variable name; tied parameters
        take their variable's value)."""
        p = self.p_base.copy()
        for path, value in parameter_values(self.problem.variables, values).items():
            p[self.model.parameter_names.index(path)] = value
        return p

    def undefined_quantities(self, values: dict[str, float]) -> list[str]:
        """The derived quantities that are not finite at a design (the model is not
        defined there, e.g. r1_0 of a slider-rocker that cannot assemble (4.1), (4.3))."""
        derived = np.asarray(self.model.derived_parameters(self.parameters_of(values))).ravel()
        return [name for name, value in zip(self.model.derived_names, derived, strict=True)
                if not np.isfinite(value)]

    def drive_of(self, values: dict[str, float]) -> Drive:
        return Drive(values.get("drive.frequency", self.drive.frequency),
                     values.get("drive.dc", self.drive.dc), values.get("drive.ac", self.drive.ac))

    def bound_of(self, p: np.ndarray) -> BoundModel:
        """The model with parameters p and its reference configuration."""
        return BoundModel(self.model, p,
                          np.asarray(self.model.reference_coordinates(p), dtype=float).ravel())

    # -- start ------------------------------------------------------------------------

    def start(self, values: dict[str, float], window: tuple[float, float, int] | None
              ) -> Start | None:
        """The starting point at a design: with the frequency free, the best orbit of an
        arclength sweep over `window` (start, stop, points); otherwise the orbit at the
        design's frequency. None if no orbit converges."""
        p, drive = self.parameters_of(values), self.drive_of(values)
        bound = self.bound_of(p)
        values = dict(values)
        if "drive.frequency" in values and window is not None:
            branch = frequency_branch(self.solver, bound, drive.dc, drive.ac,
                                      FrequencyGrid(*window))
            candidates = []
            for orbit in branch.orbits:
                if orbit.converged:
                    trial = {**values, "drive.frequency": orbit.drive.frequency}
                    x0 = self.problem.initial_x(trial, orbit.z)
                    candidates.append((self.problem.objective_at(x0, self.p_base, self.drive),
                                       orbit, x0, trial))
            if not candidates:
                return None
            objective, orbit, x0, values = max(candidates, key=lambda c: c[0])
            sweep = [(c[1].drive.frequency, c[0]) for c in candidates]
            return Start(values, orbit, x0, objective, sweep)
        orbit = self.solver.solve_from_rest(drive, p, bound.reference)
        if not orbit.converged:
            return None
        x0 = self.problem.initial_x(values, orbit.z)
        return Start(values, orbit, x0, self.problem.objective_at(x0, self.p_base, self.drive),
                     [])

    def solve(self, start: Start, limits: SolveLimits | None = None) -> DesignSolution:
        return self.problem.solve(start.x0, self.p_base, self.drive, limits=limits)

    def random_starts(self, starts: int, seed: int, sampling: str = "random"
                      ) -> list[dict[str, float]]:
        """Design values within the bounds (uniform in the NLP variable: log-uniform for
        log variables), reproducibly from the seed: independent draws (`random`), or a
        Latin hypercube (`latin_hypercube`: each variable's range cut into `starts` equal
        strata, one start in each)."""
        variables = self.problem.variables
        if sampling == "latin_hypercube":
            from scipy.stats import qmc

            unit = qmc.LatinHypercube(d=len(variables), seed=seed).random(starts)
        else:
            rng = np.random.default_rng(seed)
            unit = np.array([[rng.uniform() for _ in variables] for _ in range(starts)])
        draws = []
        for row in unit.reshape(starts, len(variables)):
            values = {}
            for v, fraction in zip(variables, row, strict=True):
                lo, hi = v.nlp_bounds
                values[v.name] = float(v.from_nlp(float(lo + fraction * (hi - lo))))
            draws.append(values)
        return draws

    def solve_from(self, values: dict[str, float], window: tuple[float, float, int] | None,
                   limits: SolveLimits | None = None) -> DesignSolution | None:
        """The optimum reached from a design (None if no orbit converges there), the
        solve stopped by `limits` (iterations, wall time) if given."""
        if self.undefined_quantities(values):
            return None   # e.g. a slider-rocker that does not assemble: no orbit to find
        start = self.start(values, window)
        if start is None:
            return None
        return self.solve(start, limits)

    def local_optima(self, runs: list[tuple[dict, DesignSolution | None]],
                     objective_tolerance: float = 1e-4, design_tolerance: float = 1e-3
                     ) -> list[dict]:
        """The distinct optima the successful runs reached, best first: runs are the same
        optimum when their objectives agree to `objective_tolerance` (relative) and their
        designs to `design_tolerance` of every variable's range (in the NLP variable).
        Each: objective, how many starts reached it and which, and its design (SI)."""
        spans = np.array([hi - lo for lo, hi in (v.nlp_bounds for v in self.problem.variables)])
        found: list[dict] = []
        successful = {k: r for k, (_, r) in enumerate(runs) if r is not None and r.success}
        order = sorted(successful, key=lambda k: -successful[k].objective)
        for k in order:
            solution = successful[k]
            u = solution.x[:len(spans)]
            for optimum in found:
                same_objective = abs(solution.objective - optimum["objective"]) <= \
                    objective_tolerance * abs(optimum["objective"])
                if same_objective and np.max(np.abs(u - optimum["_u"]) / spans) <= \
                        design_tolerance:
                    optimum["count"] += 1
                    optimum["starts"].append(k)
                    break
            else:
                found.append({"objective": solution.objective, "count": 1, "starts": [k],
                              "design": solution.values, "_u": u})
        return [{key: value for key, value in optimum.items() if key != "_u"}
                for optimum in found]

    # -- verification -----------------------------------------------------------------

    def orbit_of(self, solution: DesignSolution) -> PeriodicOrbit:
        """The optimal orbit re-solved on its own (Newton at the optimal design)."""
        return self.solver.solve(solution.drive, solution.p, solution.z)

    def verify(self, solution: DesignSolution) -> tuple[dict, PeriodicOrbit]:
        """Re-solve the orbit alone, check every limit at its mesh points (the NLP's
        rows at the optimal design and the re-solved orbit) and re-integrate it over one
        period (CVODES)."""
        orbit = self.orbit_of(solution)
        checks: dict = {"orbit_resolved": orbit.converged, "newton_steps": orbit.iterations,
                        "newton_status": orbit.status}
        if not orbit.converged:
            return {**checks, "verified": False}, orbit
        result = report(self.model, orbit.drive, orbit.p, *orbit_samples(orbit))
        lift = MICRONEWTON.si_of(result.get(MEAN_LIFT, 0.0))
        change = abs(lift - solution.mean_lift) / max(abs(solution.mean_lift), 1e-300)
        try:
            closure = self.integrator.closure_error(orbit)
        except IntegrationError as err:
            return {**checks, "reintegration": str(err), "verified": False}, orbit
        largest = float(np.max(np.abs(np.linalg.eigvals(self.solver.monodromy(orbit)))))
        violated = self.problem.violations(
            self.problem.initial_x(solution.values, orbit.z), self.p_base, self.drive,
            tolerance=VERIFY_CONSTRAINT_EXCESS)
        verified = (solution.success and change <= VERIFY_LIFT_CHANGE
                    and closure <= VERIFY_CLOSURE and largest < 1.0 and not violated)
        return {**checks, "mean_lift_relative_change": change, "closure_error": closure,
                "floquet_max_abs": largest, "stable": largest < 1.0,
                "constraint_violations": violated, "verified": bool(verified)}, orbit
