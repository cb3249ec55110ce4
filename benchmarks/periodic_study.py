"""Benchmark: the whole periodic study end to end against time stepping to the same accuracy.

  (a) `flapopt run configs/studies/lf1203_periodic.yaml` in a fresh process (imports,
      build, arclength continuation of both drives over 30-45 Hz, Floquet, re-integration
      of every point, CSV, figures), wall time of the whole command;
  (b) the dissertation's method (Sec. 4.3.1): simulate period after period until the mean
      lift is steady, at every stable point the study reports, each frequency started
      from the previous frequency's last state (the cheapest honest ordering). CVODES with
      the lift integral as a quadrature, the same equations as flapopt. Its tolerances are
      the fastest of a ladder that reaches 0.1 % on mean lift at every point against the
      study's orbits (error relative to the point's lift, floored at 1 % of the drive's
      largest lift so that the near-zero lifts far below resonance do not dominate).
      Only the integrations are timed (no imports, no output): generous to (b).

Prints the ladder, both times and the ratio. Run:

    python benchmarks/periodic_study.py
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

from flapopt.analysis.periodic import Drive, rest_state, scaled_dynamics
from flapopt.analysis.statics import StaticSolver
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import bind

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "configs" / "studies" / "lf1203_periodic.yaml"
ACCURACY = 1e-3
#: (CVODES relative tolerance, steady when the mean lift changes by less than this
#: fraction per period), tightest first; loosened while the accuracy still holds (looser
#: ones are slower as well as less accurate: the lift never settles within the noise)
LADDER = [(1e-8, 1e-5), (1e-7, 3e-5), (3e-7, 5e-5), (1e-6, 1e-4)]


def run_study(out: Path) -> float:
    """Wall time of the study's command in a fresh interpreter."""
    start = time.perf_counter()
    command = Path(sys.executable).with_name("flapopt")   # the installed console script
    subprocess.run([str(command), "run", str(STUDY), "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def study_points(out: Path) -> list[dict]:
    with open(out / "points.csv", newline="") as handle:
        return [row for row in csv.DictReader(handle) if row["stable"] == "True"]


class TimeStepping:
    """Period-by-period CVODES integration of the scaled equations with mean lift."""

    def __init__(self, model, p, reltol: float):
        self.model, self.p = model, p
        z = ca.SX.sym("z", 2 * model.n)
        tau = ca.SX.sym("tau")
        theta = ca.SX.sym("theta", 3 + len(model.parameter_names))
        derived = model.derived_parameters(theta[3:])
        rate = scaled_dynamics(model)(z, tau, theta, derived)
        s = np.concatenate([model.coordinate_scales, 2 * np.pi * model.coordinate_scales])
        q = s[:model.n] * z[:model.n]
        qd = s[model.n:] * z[model.n:] * theta[0]
        voltage = theta[1] + theta[2] * ca.sin(2 * np.pi * tau)
        lift = model.outputs_c(q, qd, voltage, theta[3:], derived)[
            model.output_names.index("lift")]
        self.integrator = ca.integrator(
            "period", "cvodes", {"x": z, "t": tau, "p": theta, "ode": rate, "quad": lift},
            0.0, 1.0, {"reltol": reltol, "abstol": 1e-2 * reltol, "max_num_steps": 100000})

    def steady_lift(self, z0: np.ndarray, drive: Drive, steady: float,
                    max_periods: int = 5000) -> tuple[float, np.ndarray, int]:
        """Mean lift once it changes by less than `steady` (relative) for three periods."""
        theta = drive.theta(self.p)
        z, history = z0, []
        for period in range(1, max_periods + 1):
            out = self.integrator(x0=z, p=theta)
            z = np.asarray(out["xf"]).ravel()
            history.append(float(out["qf"]))
            if len(history) > 3 and all(
                    abs(history[-1 - i] - history[-2 - i]) < steady * abs(history[-1])
                    for i in range(3)):
                return history[-1], z, period
        return history[-1], z, max_periods


def time_stepping(model, p, rest, points: list[dict], reltol: float, steady: float
                  ) -> tuple[float, np.ndarray, int]:
    """Seconds, mean lifts [N] and periods of the whole set of points."""
    start = time.perf_counter()
    stepper = TimeStepping(model, p, reltol)
    statics = StaticSolver(model)
    lifts, periods, z, previous_drive = [], 0, None, None
    for row in points:
        drive = Drive(float(row["frequency [Hz]"]), float(row["voltage_dc [V]"]),
                      float(row["voltage_ac [V]"]))
        if previous_drive is None or (drive.dc, drive.ac) != (previous_drive.dc,
                                                              previous_drive.ac):
            z = rest_state(model, statics.solve(drive.dc, p, rest).q, drive.frequency)
        else:   # same physical state, rescaled to the new period
            z = z.copy()
            z[model.n:] *= previous_drive.frequency / drive.frequency
        lift, z, taken = stepper.steady_lift(z, drive, steady)
        lifts.append(lift)
        periods += taken
        previous_drive = drive
    return time.perf_counter() - start, np.array(lifts), periods


def main() -> None:
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "lf1203_periodic"
        wall_a = run_study(out)
        points = study_points(out)
    reference = np.array([float(row["mean_lift [uN]"]) * 1e-6 for row in points])
    drives = [(row["voltage_dc [V]"], row["voltage_ac [V]"]) for row in points]
    floor = np.array([0.01 * max(abs(r) for r, d in zip(reference, drives, strict=True)
                                 if d == drive)
                      for drive in drives])
    device = Device.from_config(load_device(ROOT / "configs/devices/lf1203.yaml"))
    bound = bind(device, "air", "linearised")
    print(f"(a) flapopt run {STUDY.name}: {wall_a:.2f} s end to end "
          f"({len(points)} stable points)")
    print(f"(b) time stepping, {len(points)} points; tolerance ladder:")
    print(f"    {'reltol':>8s} {'steady':>8s} {'seconds':>8s} {'periods':>8s} "
          f"{'worst error':>12s}")
    wall_b = None
    for reltol, steady in LADDER:
        seconds, lifts, periods = time_stepping(bound.model, bound.p, bound.reference,
                                                points, reltol, steady)
        error = float(np.max(np.abs(lifts - reference) / np.maximum(np.abs(reference),
                                                                    floor)))
        print(f"    {reltol:8.0e} {steady:8.0e} {seconds:8.2f} {periods:8d} "
              f"{100 * error:11.3f}%")
        if error > ACCURACY:
            break
        if wall_b is None or seconds < wall_b:
            wall_b, chosen = seconds, (reltol, steady)
    if wall_b is None:
        raise SystemExit("no tolerance of the ladder reached 0.1 %")
    print(f"    fastest reaching {100 * ACCURACY:g} %: reltol {chosen[0]:g}, "
          f"steady {chosen[1]:g} -> {wall_b:.2f} s")
    print(f"ratio (b)/(a): {wall_b / wall_a:.1f}x (time stepping's integrations only, "
          f"against flapopt's whole command)")
    print(json.dumps({"benchmark": "periodic_study",
                      "ratios": {"time_stepping_over_flapopt_run": wall_b / wall_a},
                      "seconds": {"flapopt_run": wall_a, "time_stepping": wall_b}}))


if __name__ == "__main__":
    main()
