"""Benchmark: the LF1203 75 VDC / 75 VAC sweep at 16 frequencies (30-45 Hz, linearised
transmission, as configs/studies/lf1203_periodic.yaml) by

  (a) flapopt: collocation orbits with natural continuation (tangent predictor), and
  (b) scipy solve_ivp (DOP853) from rest to steady state, the dissertation's method,

both to the same accuracy on mean lift (0.1 %). Prints both wall times, their ratio,
Newton iterations per point and the largest mean-lift difference. Run:

    python benchmarks/periodic_sweep.py
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from flapopt.analysis.continuation import natural_sweep
from flapopt.analysis.orbit_report import orbit_samples, report
from flapopt.analysis.periodic import PeriodicOrbitSolver
from flapopt.analysis.statics import StaticSolver
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import bind

ROOT = Path(__file__).resolve().parents[1]
FREQUENCIES = np.linspace(30.0, 45.0, 16)
DC, AC = 75.0, 75.0
LIFT_CHANGE = 1e-5      # per-period relative change of mean lift that counts as steady


def time_stepping(model, p, q_rest, frequency: float) -> tuple[float, int]:
    """Mean lift of the steady state reached from rest, and the periods it took. The lift
    integral is an extra state, so each period's mean lift is exact to the tolerance."""
    s = ca.SX.sym("s", 2 * model.n)
    t = ca.SX.sym("t")
    voltage = DC + AC * ca.sin(2 * np.pi * frequency * t)
    lift = model.outputs(s[: model.n], s[model.n:], voltage, p)[
        model.output_names.index("lift")]
    rhs = ca.Function("rhs", [t, s], [ca.vertcat(model.state_derivative(s, voltage, p), lift)])

    def f(time_s, y):
        return np.asarray(rhs(time_s, y[:-1])).ravel()

    period = 1.0 / frequency
    y = np.concatenate([q_rest, np.zeros(model.n), [0.0]])
    scale = np.concatenate([model.coordinate_scales, 2 * np.pi * frequency
                            * model.coordinate_scales, [1e-6 * period]])
    history = []
    for k in range(5000):
        sol = solve_ivp(f, (k * period, (k + 1) * period), y, method="DOP853",
                        rtol=1e-9, atol=1e-9 * scale)
        y_end = sol.y[:, -1]
        history.append((y_end[-1] - y[-1]) / period)
        y = y_end
        if len(history) > 3 and all(
                abs(history[-1 - i] - history[-2 - i]) < LIFT_CHANGE * abs(history[-1])
                for i in range(3)):
            return history[-1], k + 1
    return history[-1], 5000


def main() -> None:
    device = Device.from_config(load_device(ROOT / "configs/devices/lf1203.yaml"))
    bound = bind(device, "air", "linearised")
    model, p, rest = bound.model, bound.p, bound.reference
    q_rest = StaticSolver(model).solve(DC, p, rest).q

    start = time.perf_counter()
    solver = PeriodicOrbitSolver(model)
    build = time.perf_counter() - start
    start = time.perf_counter()
    branch = natural_sweep(solver, FREQUENCIES, DC, AC, p, rest)
    lift_a = [report(model, o.drive, p, *orbit_samples(o))["mean_lift_uN"] * 1e-6
              for o in branch.orbits]
    wall_a = time.perf_counter() - start
    iterations = [o.iterations for o in branch.orbits]
    assert all(o.converged for o in branch.orbits)

    start = time.perf_counter()
    results_b = [time_stepping(model, p, q_rest, f) for f in FREQUENCIES]
    wall_b = time.perf_counter() - start
    lift_b = np.array([r[0] for r in results_b])

    difference = np.abs(lift_b - np.array(lift_a)) / np.abs(lift_b)
    print(f"LF1203 {DC:g} VDC / {AC:g} VAC, {len(FREQUENCIES)} frequencies "
          f"{FREQUENCIES[0]:g}-{FREQUENCIES[-1]:g} Hz")
    print(f"(a) collocation + continuation: {wall_a:.3f} s "
          f"(+ {build:.2f} s to build the equations once)")
    print(f"    Newton iterations per point: first {iterations[0]} (from rest, amplitude "
          f"homotopy), warm-started {iterations[1:]} (max {max(iterations[1:])})")
    print(f"(b) solve_ivp from rest:        {wall_b:.3f} s "
          f"({min(r[1] for r in results_b)}-{max(r[1] for r in results_b)} periods)")
    print(f"ratio (b)/(a): {wall_b / wall_a:.0f}x sweep only, "
          f"{wall_b / (wall_a + build):.0f}x including the build")
    print(f"largest mean-lift difference: {100 * difference.max():.4f} %")
    print(json.dumps({"benchmark": "periodic_sweep",
                      "ratios": {"solve_ivp_over_collocation": wall_b / wall_a,
                                 "solve_ivp_over_collocation_with_build":
                                     wall_b / (wall_a + build)},
                      "seconds": {"collocation": wall_a, "collocation_build": build,
                                  "solve_ivp": wall_b}}))


if __name__ == "__main__":
    main()
