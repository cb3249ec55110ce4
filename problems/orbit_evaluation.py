"""One device's periodic orbits as the problem kinds report them: the evaluator of an
orbit (report, Floquet multipliers, closure of the re-integrated orbit, status), one
drive's branch over a frequency grid, and the orbit at a frequency from a branch."""

from __future__ import annotations

import numpy as np

from flapopt.analysis.continuation import Branch, FrequencyGrid, frequency_branch
from flapopt.analysis.orbit_report import orbit_samples, report
from flapopt.analysis.periodic import (
    CLOSURE_TOLERANCE,
    Drive,
    PeriodicOrbit,
    PeriodicOrbitSolver,
)
from flapopt.analysis.simulation import IntegrationError, PeriodIntegrator
from flapopt.console import progress
from flapopt.models import BoundModel
from flapopt.outputs import MEAN_LIFT
from flapopt.outputs import key as catalogue_key


class OrbitEvaluator:
    """Everything a sweep point reports, from an orbit: report, Floquet multipliers,
    closure error of the re-integrated orbit, solver status. A point is `verified` when
    its re-integration closes within `closure_tolerance`, and `converged` only if Newton
    converged and the point is verified."""

    def __init__(self, solver: PeriodicOrbitSolver, floquet: str,
                 closure_tolerance: float = CLOSURE_TOLERANCE):
        self.solver = solver
        self.integrator = PeriodIntegrator(solver.model)
        self.floquet = floquet
        self.closure_tolerance = closure_tolerance

    def multipliers(self, orbit: PeriodicOrbit) -> np.ndarray:
        if self.floquet == "variational":
            return np.linalg.eigvals(self.integrator.monodromy(
                orbit.z[: 2 * orbit.model.n], orbit.drive, orbit.p))
        return np.linalg.eigvals(self.solver.monodromy(orbit))

    def point(self, orbit: PeriodicOrbit) -> dict:
        d = orbit.drive
        base = {"voltage_dc_V": d.dc, "voltage_ac_V": d.ac, "frequency_hz": d.frequency}
        status = {"solver_status": orbit.status, "converged": orbit.converged,
                  "verified": False, "iterations": orbit.iterations,
                  "residual": orbit.residual_norm}
        failed = {**base, "phi_pp_deg": None, "psi_pp_deg": None, "phase_deg": None,
                  MEAN_LIFT: None, catalogue_key("peak_lift"): None, "floquet_max_abs": None,
                  "stable": None, "closure_error": None}
        if not orbit.converged:
            return {**failed, **status}
        try:
            closure = self.integrator.closure_error(orbit)
        except IntegrationError as err:
            status.update(converged=False, solver_status=f"{orbit.status}, but {err}")
            return {**failed, **status}
        if not closure <= self.closure_tolerance:   # NaN too
            status.update(converged=False, solver_status=(
                f"{orbit.status}, but closure error {closure:.3g} exceeds "
                f"{self.closure_tolerance:g}"))
            return {**failed, **status, "closure_error": closure}
        status["verified"] = True
        multipliers = self.multipliers(orbit)
        largest = float(np.max(np.abs(multipliers)))
        return {**report(orbit.model, d, orbit.p, *orbit_samples(orbit)),
                "floquet_max_abs": largest, "stable": largest < 1.0,
                "floquet_multipliers": [[float(m.real), float(m.imag)] for m in multipliers],
                "closure_error": closure, **status}


def sweep_drive(solver: PeriodicOrbitSolver, bound: BoundModel, dc: float, ac: float,
                grid: FrequencyGrid) -> Branch:
    """One drive's branch of orbits over a frequency grid, with a progress bar."""
    fr = grid
    label = f"{dc:g} VDC / {ac:g} VAC"
    with progress(round(fr.stop - fr.start, 6), label, "Hz",
                  bar_format="{desc}: {bar} {n:.1f}/{total:.1f} Hz [{elapsed}]") as bar:
        reached = [fr.start]

        def advance(orbit: PeriodicOrbit) -> None:
            reached.append(min(max(reached[-1], orbit.drive.frequency), fr.stop))
            bar.update(reached[-1] - reached[-2])

        return frequency_branch(solver, bound, dc, ac, grid, advance)


def orbit_at(solver: PeriodicOrbitSolver, branch: Branch, frequency: float) -> PeriodicOrbit:
    """The orbit at a frequency, warm-started from the nearest converged branch point
    (on a folded branch, the first in continuation order)."""
    converged = [o for o in branch.orbits if o.converged]
    nearest = min(converged, key=lambda o: abs(o.drive.frequency - frequency))
    drive = Drive(frequency, nearest.drive.dc, nearest.drive.ac)
    guess = nearest.z + solver.drive_tangent(nearest) * (frequency - nearest.drive.frequency)
    return solver.solve(drive, nearest.p, guess)
