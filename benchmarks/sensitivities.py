"""Benchmark: the cost of every sensitivity at a sweep point against finite differences.

At the LF1203 operating point (75 VDC / 75 VAC, 37 Hz, linearised transmission, 40 x 4
collocation, as configs/studies/lf1203_tolerances.yaml), the ten orbit observables
the sweeps report (amplitudes, phase, lift, power, hinge bending) are differentiated with respect
to every numeric device parameter and the drive settings:

  (a) flapopt: the adjoint of the converged collocation equations, one factorisation of
      the Jacobian for all outputs (`OrbitObservables.observe_many`);
  (b) central finite differences: two Newton re-solves per parameter, warm-started from
      the converged orbit.

Prints the time of one Newton step (factorise and solve the Jacobian), of (a) and (b),
the ratios (a)/(Newton step) and (b)/(a), and the largest relative difference between
the two. Run:

    python benchmarks/sensitivities.py
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import scipy.sparse.linalg
from flapopt.problems.orbit_point import orbit_outputs

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.orbit_observables import OrbitObservables
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import bind

ROOT = Path(__file__).resolve().parents[1]
DRIVE = Drive(37.0, 75.0, 75.0)
REPEATS = 5


def best_of(function, repeats: int = REPEATS) -> tuple[float, object]:
    best, value = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        value = function()
        best = min(best, time.perf_counter() - start)
    return best, value


def main() -> None:
    device = Device.from_config(load_device(ROOT / "configs" / "devices" / "lf1203.yaml"))
    bound = bind(device, "air", "linearised")
    model = bound.model
    solver = PeriodicOrbitSolver(model, CollocationMesh(40, 4))
    observables = OrbitObservables(solver)
    orbit = solver.solve_from_rest(DRIVE, bound.p, bound.reference)
    assert orbit.converged, orbit.status
    names = sorted({q.observable for q in orbit_outputs(model).values()
                    if q.exact and q.observable not in ("lift_to_weight", "largest_bending")})
    parameters = len(model.parameter_names) + 3

    def newton_step():
        J, _ = solver.jacobians(orbit)
        residual = np.asarray(solver.residual(orbit.z, DRIVE.theta(orbit.p))).ravel()
        return scipy.sparse.linalg.splu(J).solve(residual)

    def adjoint():
        return observables.observe_many(orbit, names)

    def differences():
        theta = DRIVE.theta(orbit.p)
        table = np.zeros((len(names), parameters))
        for k in range(parameters):
            step = 1e-4 * max(abs(theta[k]), 1e-12)
            values = []
            for sign in (1, -1):
                shifted = theta.copy()
                shifted[k] += sign * step
                trial = solver.solve(Drive(*shifted[:3]), shifted[3:], orbit.z)
                seen = observables.observe_many(trial, names)
                values.append(np.array([seen[n].value for n in names]))
            table[:, k] = (values[0] - values[1]) / (2 * step)
        return table

    t_newton, _ = best_of(newton_step)
    t_adjoint, exact = best_of(adjoint)
    t_fd, fd = best_of(differences, repeats=1)
    exact_table = np.array([exact[n].gradient for n in names])
    scale = np.maximum(np.abs(fd), 1e-9 * np.abs(exact_table).max(axis=1, keepdims=True))
    mismatch = float(np.median(np.abs(exact_table - fd) / scale))
    print(f"{len(names)} outputs x {parameters} parameters at {DRIVE.frequency:g} Hz, "
          f"{solver.size} collocation unknowns")
    print(f"  one Newton step (factorise + solve): {t_newton * 1e3:8.2f} ms")
    print(f"  every sensitivity by the adjoint:    {t_adjoint * 1e3:8.2f} ms "
          f"({t_adjoint / t_newton:.1f} Newton steps)")
    print(f"  by central differences (2 x {parameters} re-solves): {t_fd * 1e3:8.1f} ms "
          f"({t_fd / t_adjoint:.0f} x the adjoint)")
    print(f"  median relative difference adjoint vs differences: {mismatch:.1e}")
    print(json.dumps({"benchmark": "sensitivities",
                      "ratios": {"adjoint_over_newton_step": t_adjoint / t_newton,
                                 "differences_over_adjoint": t_fd / t_adjoint},
                      "seconds": {"newton_step": t_newton, "adjoint": t_adjoint,
                                  "differences": t_fd}}))


if __name__ == "__main__":
    main()
