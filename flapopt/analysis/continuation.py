"""Frequency sweeps of periodic orbits by continuation.

Natural-parameter continuation solves at given frequencies, each point warm-started from
the last converged orbit with the tangent predictor z + (dz/df) df. Pseudo-arclength
continuation (Keller) treats y = (z, f~), f~ = f / f_ref, as one unknown and adds the
condition <t, y - y_pred>_W = 0 with the unit tangent t of the branch, so it passes
folds of a hardening or softening resonance where natural continuation would jump. The
inner product weighs the orbit by 1 / len(z): <a, b>_W = a_z . b_z / len(z) + a_f b_f.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from flapopt.analysis.newton import newton
from flapopt.analysis.periodic import Drive, PeriodicOrbit, PeriodicOrbitSolver
from flapopt.models import BoundModel

Progress = Callable[[PeriodicOrbit], None]


@dataclass
class Branch:
    """Orbits along a sweep in continuation order (each with its Newton steps), the
    folds passed (frequencies at which df/ds changed sign), whether the sweep reached the
    end of its range (`complete`) and why not (`stop_reason`)."""

    orbits: list[PeriodicOrbit] = field(default_factory=list)
    folds_hz: list[float] = field(default_factory=list)
    complete: bool = True
    stop_reason: str = ""
    left_window: bool = False

    @property
    def reached_hz(self) -> float | None:
        """The last frequency of a converged orbit, in continuation order."""
        converged = [o.drive.frequency for o in self.orbits if o.converged]
        return converged[-1] if converged else None


#: default cap on the orbits of one arclength branch, per grid point of its range
ORBITS_PER_GRID_POINT = 10


def hermite_predictor(points: list[tuple[float, np.ndarray, np.ndarray]],
                      frequency: float) -> np.ndarray:
    """Predicted z at `frequency` from the last converged (f, z, dz/df): linear from one
    point, cubic Hermite through the last two."""
    f1, z1, d1 = points[-1]
    if len(points) == 1:
        return z1 + d1 * (frequency - f1)
    f0, z0, d0 = points[-2]
    h = f1 - f0
    t = (frequency - f0) / h
    return ((2 * t**3 - 3 * t**2 + 1) * z0 + (t**3 - 2 * t**2 + t) * h * d0
            + (-2 * t**3 + 3 * t**2) * z1 + (t**3 - t**2) * h * d1)


def natural_sweep(solver: PeriodicOrbitSolver, frequencies: Sequence[float] | np.ndarray,
                  dc: float, ac: float, p: np.ndarray, rest: np.ndarray,
                  progress: Progress | None = None) -> Branch:
    """Orbits at the given frequencies, each predicted from the last converged ones and
    their tangents dz/df (`hermite_predictor`); where Newton fails from the prediction
    (a fold or a jump of the branch) the point is solved afresh from the linear steady
    state (`solve_from_rest`). A point that fails both ways keeps its status and the sweep
    goes on from the last converged orbits."""
    branch = Branch()
    converged: list[tuple[float, np.ndarray, np.ndarray]] = []
    for frequency in frequencies:
        drive = Drive(float(frequency), dc, ac)
        if not converged:
            orbit = solver.solve_from_rest(drive, p, rest)
        else:
            orbit = solver.solve(drive, p, hermite_predictor(converged, drive.frequency))
            if not orbit.converged:
                # the branch folded or jumped: start afresh from the linear steady state
                fresh = solver.solve_from_rest(drive, p, rest)
                orbit = fresh if fresh.converged else orbit
        if orbit.converged:
            converged = [*converged[-1:], (drive.frequency, orbit.z,
                                           solver.drive_tangent(orbit))]
        branch.orbits.append(orbit)
        if progress:
            progress(orbit)
    return branch


class ArclengthContinuation:
    """Pseudo-arclength continuation of the orbits of one solver in frequency."""

    def __init__(self, solver: PeriodicOrbitSolver, reference_frequency: float,
                 max_iterations: int = 12):
        self.solver = solver
        self.f_ref = reference_frequency
        self.max_iterations = max_iterations
        self.weights = np.concatenate([np.full(solver.size, 1.0 / solver.size), [1.0]])

    def _bordered(self, orbit: PeriodicOrbit, row: np.ndarray) -> scipy.sparse.csc_matrix:
        """[[dr/dz, dr/df~], [row]]: the Jacobian of the extended system."""
        J, J_drive = self.solver.jacobians(orbit)
        return scipy.sparse.vstack([
            scipy.sparse.hstack([J, J_drive[:, :1] * self.f_ref]),
            scipy.sparse.csr_matrix(row)]).tocsc()

    def _corrector(self, current: PeriodicOrbit, predicted: np.ndarray,
                   t: np.ndarray) -> PeriodicOrbit:
        """Newton's method on r(z, f) = 0, <t, y - y_pred>_W = 0 from y_pred."""
        n = self.solver.size
        row = self.weights * t

        def drive_at(y: np.ndarray) -> Drive:
            return replace(current.drive, frequency=float(y[n] * self.f_ref))

        def residual(y: np.ndarray) -> np.ndarray:
            return np.concatenate([
                np.asarray(self.solver.residual(y[:n], drive_at(y).theta(current.p))).ravel(),
                [row @ (y - predicted)]])

        def evaluate(y: np.ndarray) -> tuple[np.ndarray, scipy.sparse.csc_matrix]:
            trial = replace(current, drive=drive_at(y), z=y[:n])
            return residual(y), self._bordered(trial, row)

        result = newton(evaluate, residual, predicted, self.solver.tolerance,
                        self.max_iterations)
        return self.solver.orbit(drive_at(result.y), current.p,
                                 replace(result, y=result.y[:n]))

    def _distance(self, orbit: PeriodicOrbit, point: np.ndarray) -> float:
        """W-norm distance of an orbit's (z, f~) from a point."""
        y = np.concatenate([orbit.z, [orbit.drive.frequency / self.f_ref]])
        return float(np.sqrt(np.sum(self.weights * (y - point) ** 2)))

    def tangent(self, orbit: PeriodicOrbit, previous: np.ndarray | None) -> np.ndarray:
        """Unit tangent (W-norm) of the branch at an orbit, oriented like `previous`
        (or towards increasing frequency)."""
        if previous is None:
            J, J_drive = self.solver.jacobians(orbit)
            t = np.concatenate([-scipy.sparse.linalg.spsolve(J, J_drive[:, 0] * self.f_ref),
                                [1.0]])
        else:
            # null vector of [dr/dz, dr/df~], normalised against the previous tangent
            rhs = np.zeros(self.solver.size + 1)
            rhs[-1] = 1.0
            t = scipy.sparse.linalg.spsolve(self._bordered(orbit, self.weights * previous),
                                            rhs)
        return t / np.sqrt(np.sum(self.weights * t * t))

    def sweep(self, start: PeriodicOrbit, stop_frequency: float, step: float = 0.02,
              max_step: float = 0.05, min_step: float = 1e-4, max_points: int = 500,
              progress: Progress | None = None,
              window: tuple[float, float] | None = None) -> Branch:
        """Follow the branch from a converged orbit until the frequency passes
        `stop_frequency` (either direction). Steps are in W-norm arclength; a failed
        step is halved, down to `min_step`, after which the sweep ends with that failure
        recorded. A branch that turns back at a fold and leaves the frequency `window`
        stops there (`left_window`). A branch that ends before `stop_frequency` (a
        failure, the window, or `max_points` orbits) is marked incomplete."""
        branch = Branch(orbits=[start], complete=False)
        direction = np.sign(stop_frequency - start.drive.frequency) or 1.0
        t = direction * self.tangent(start, None)
        current = start
        while len(branch.orbits) < max_points:
            y = np.concatenate([current.z, [current.drive.frequency / self.f_ref]])
            predicted = y + step * t
            orbit = self._corrector(current, predicted, t)
            if orbit.converged and self._distance(orbit, predicted) > step:
                # the corrector ran off to another part of the branch (near a fold, where
                # branches lie close): not the continuation of this one; a shorter step
                orbit = replace(orbit, converged=False,
                                status="corrector left the neighbourhood of the prediction")
            if not orbit.converged:
                if step > min_step:
                    step /= 2
                    continue
                branch.orbits.append(orbit)
                branch.stop_reason = (f"no converged step at {current.drive.frequency:.6g} "
                                      f"Hz ({orbit.status})")
                break
            t_new = self.tangent(orbit, t)
            if np.sign(t_new[-1]) != np.sign(t[-1]):
                branch.folds_hz.append(orbit.drive.frequency)
            branch.orbits.append(orbit)
            if progress:
                progress(orbit)
            if window is not None and not window[0] <= orbit.drive.frequency <= window[1]:
                branch.left_window = True
                branch.stop_reason = (f"the branch turned back and left the range at "
                                      f"{orbit.drive.frequency:.6g} Hz")
                break
            current, t = orbit, t_new
            if orbit.iterations <= 3:
                step = min(1.5 * step, max_step)
            elif orbit.iterations > 6:
                step /= 2
            if direction * (orbit.drive.frequency - stop_frequency) >= 0:
                # end exactly at the stop frequency (the branch is single-valued here)
                guess = orbit.z + self.solver.drive_tangent(orbit) * (
                    stop_frequency - orbit.drive.frequency)
                last = self.solver.solve(replace(orbit.drive, frequency=stop_frequency),
                                         orbit.p, guess)
                if last.converged:
                    branch.orbits[-1] = last
                branch.complete = True
                break
        else:
            branch.stop_reason = (f"stopped after max_points = {max_points} orbits at "
                                  f"{current.drive.frequency:.6g} Hz")
        return branch


@dataclass(frozen=True)
class FrequencyGrid:
    """A sweep from `start` to `stop` Hz on `points` grid points: natural continuation
    solves at them; arclength continuation steps at most one grid spacing in frequency and
    follows at most `max_points` orbits (default ORBITS_PER_GRID_POINT per grid point)."""

    start: float
    stop: float
    points: int
    method: str = "arclength"
    max_points: int | None = None


def frequency_branch(solver: PeriodicOrbitSolver, bound: BoundModel, dc: float, ac: float,
                     grid: FrequencyGrid, progress: Progress | None = None) -> Branch:
    """Orbits over a frequency grid for one drive (V_DC, V_AC) of a bound model (its
    parameter vector and reference configuration): natural continuation on the grid, or
    pseudo-arclength continuation from the orbit at `grid.start`. Where the branch from
    the start turns back at a fold and leaves the range (by more than half its width, or
    towards 0 Hz), a second branch is followed from the stop towards the start, and the
    range counts as covered."""
    start, stop, points, method = grid.start, grid.stop, grid.points, grid.method
    p, rest = bound.p, bound.reference
    if method == "natural":
        return natural_sweep(solver, np.linspace(start, stop, points), dc, ac, p, rest,
                             progress)
    first = solver.solve_from_rest(Drive(start, dc, ac), p, rest)
    if not first.converged:
        return Branch(orbits=[first], complete=False,
                      stop_reason=f"no orbit at the start frequency {start:g} Hz "
                                  f"({first.status})")
    continuation = ArclengthContinuation(solver, reference_frequency=(stop - start)
                                         / (points - 1))
    span = abs(stop - start)
    window = (max(min(start, stop) - 0.5 * span, 1e-3 * span), max(start, stop) + 0.5 * span)
    options: dict[str, Any] = {"step": 0.5, "max_step": 1.0, "min_step": 1e-3, "progress": progress,
               "max_points": grid.max_points or ORBITS_PER_GRID_POINT * points,
               "window": window}
    branch = continuation.sweep(first, stop, **options)
    if not branch.left_window:
        return branch
    last = solver.solve_from_rest(Drive(stop, dc, ac), p, rest)
    if not last.converged:
        branch.orbits.append(last)
        branch.stop_reason += f"; no orbit at the stop frequency {stop:g} Hz ({last.status})"
        return branch
    back = continuation.sweep(last, start, **options)
    covered = back.complete or back.left_window
    return Branch(orbits=branch.orbits + back.orbits, folds_hz=branch.folds_hz + back.folds_hz,
                  complete=covered, stop_reason="" if covered else
                  f"{branch.stop_reason}; from {stop:g} Hz: {back.stop_reason}")
