"""The whole chain on a lumped test device kind (a Duffing oscillator, `tests/duffing.py`)
against closed forms: statics, modes, orbits in the linear limit (exact), the quadratic
damping by its describing function, the hardening fold by harmonic balance, continuation
through both folds with the middle branch unstable, and the design NLP."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize
import yaml

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.continuation import FrequencyGrid, frequency_branch
from flapopt.analysis.linear import Linearizer
from flapopt.analysis.orbit_report import orbit_samples, report
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.analysis.statics import StaticSolver
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import BoundModel, build_model
from flapopt.optimize.constraints import Limits
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.nlp import DesignProblem

from . import duffing  # noqa: F401 - registers the test kind

J, K, C, B = 2e-9, 5e-5, 4e-9, 3e-6          # kg m^2, N m/rad, N m s/rad, N m/V
K3 = 1.5e-4                                   # N m/rad^3 (hardening)


def _device(tmp_path, cubic=0.0, quadratic=0.0) -> Device:
    path = tmp_path / f"duffing_{cubic}_{quadratic}.yaml"
    path.write_text(yaml.safe_dump({
        "name": "Duffing", "model": "duffing", "inertia": f"{J} kg*m^2",
        "stiffness": f"{K} N*m/rad", "cubic_stiffness": f"{cubic} N*m/rad^3",
        "damping": f"{C} N*m*s/rad", "quadratic_damping": f"{quadratic} N*m*s^2/rad^2",
        "gain": f"{B} N*m/V", "mass": "10 mg"}))
    return Device.from_config(load_device(path))


def _solver(device: Device, intervals: int = 30) -> tuple[PeriodicOrbitSolver, np.ndarray]:
    model = build_model(device, "vacuum")
    return PeriodicOrbitSolver(model, CollocationMesh(intervals, 5)), \
        model.parameter_vector(device.parameters)


def _amplitude(solver, p, drive) -> tuple[float, object]:
    orbit = solver.solve_from_rest(drive, p, np.zeros(1))
    assert orbit.converged, orbit.status
    return math.radians(report(solver.model, drive, p, *orbit_samples(orbit))
                        ["phi_amplitude_deg"]), orbit


def test_statics_and_modes_are_the_closed_forms(tmp_path):
    device = _device(tmp_path, cubic=K3)
    model = build_model(device, "vacuum")
    p = model.parameter_vector(device.parameters)
    static = StaticSolver(model).solve(2.0, p, np.zeros(1))
    root = [r.real for r in np.roots([K3, 0.0, K, -B * 2.0]) if abs(r.imag) < 1e-12][0]
    # k phi + k3 phi^3 = b V, to the solver's tolerance: 1e-14 on the residual scaled by
    # the coordinate scale 0.1 rad, i.e. |dphi| <= 1e-14 / (0.1 dU'/dphi)
    assert static.q[0] == pytest.approx(root, abs=1e-14 / (0.1 * (K + 3 * K3 * root**2)))
    system = Linearizer(model).at(np.zeros(1), 0.0, p)
    assert system.natural_frequencies()[0] == pytest.approx([math.sqrt(K / J) / (2 * math.pi)],
                                                            rel=1e-12)


@pytest.mark.parametrize("frequency", [15.0, 25.0, 40.0])
def test_linear_limit_is_exact(tmp_path, frequency):
    solver, p = _solver(_device(tmp_path))
    omega = 2 * math.pi * frequency
    amplitude, _ = _amplitude(solver, p, Drive(frequency, 0.0, 0.5))
    assert amplitude == pytest.approx(B * 0.5 / abs(K - J * omega**2 + 1j * C * omega),
                                      rel=1e-8)


def test_quadratic_damping_follows_its_describing_function(tmp_path):
    """At omega_0, A (c omega + 8/(3 pi) c2 omega^2 A) = b V (first harmonic); the
    describing function is accurate to about 1 % here."""
    c2 = 5e-9
    solver, p = _solver(_device(tmp_path, quadratic=c2))
    omega = math.sqrt(K / J)
    drive = Drive(omega / (2 * math.pi), 0.0, 0.05)
    a, b_, c_ = 8 / (3 * math.pi) * c2 * omega**2, C * omega, -B * drive.ac
    expected = (-b_ + math.sqrt(b_**2 - 4 * a * c_)) / (2 * a)
    amplitude, _ = _amplitude(solver, p, drive)
    assert amplitude == pytest.approx(expected, rel=0.01)
    assert amplitude < B * drive.ac / (C * omega)                 # below the linear peak


def _harmonic_balance_folds(ac: float) -> list[float]:
    """Folds of ((k - J w^2 + 3/4 k3 A^2)^2 + (c w)^2) A^2 = (b V)^2: where F = 0 and
    dF/dA = 0 (in A^2 = a and w^2 = s)."""

    def equations(x):
        a, s = x
        detune = K - J * s + 0.75 * K3 * a
        return [(detune**2 + C**2 * s) * a - (B * ac) ** 2,
                detune**2 + C**2 * s + 2 * a * detune * 0.75 * K3]

    folds = []
    peak = B * ac / (C * math.sqrt(K / J))
    for a0, s0 in ((peak**2, (K + 0.75 * K3 * peak**2) / J),        # the upper fold
                   ((0.4 * peak) ** 2, (K + 0.75 * K3 * peak**2) / J)):  # the lower one
        a, s = scipy.optimize.fsolve(equations, [a0, s0], xtol=1e-12)
        folds.append(math.sqrt(s) / (2 * math.pi))
    return sorted(folds)


def test_hardening_folds_by_harmonic_balance_and_the_unstable_middle_branch(tmp_path):
    ac = 0.07                         # peak about 0.32 rad: 3/4 k3 A^2 = 0.23 k
    solver, p = _solver(_device(tmp_path, cubic=K3))
    branch = frequency_branch(solver, BoundModel(solver.model, p, np.zeros(1)), 0.0, ac,
                              FrequencyGrid(22.0, 34.0, 61))
    assert branch.complete, branch.stop_reason
    assert len(branch.folds_hz) == 2
    expected = _harmonic_balance_folds(ac)
    assert sorted(branch.folds_hz) == pytest.approx(expected, rel=0.01)
    # Floquet: stable outside the folds, unstable on the middle branch between them
    first, second = (branch.orbits.index(next(o for o in branch.orbits
                                              if o.drive.frequency == f))
                     for f in branch.folds_hz)
    largest = [float(np.max(np.abs(np.linalg.eigvals(solver.monodromy(o)))))
               for o in branch.orbits]
    assert all(m < 1 for m in largest[:first - 1])
    assert all(m > 1 for m in largest[first + 2:second - 1])
    assert all(m < 1 for m in largest[second + 2:])


def test_design_nlp_finds_the_resonant_stiffness(tmp_path):
    """Max mean dissipated power over k at a fixed frequency: k* = J omega^2 (linear)."""
    device = _device(tmp_path)
    solver, p = _solver(device, intervals=20)
    drive = Drive(31.0, 0.0, 0.5)
    variable = DesignVariable("stiffness", 1e-5, 2e-4, K, 1e-4, log=True)
    problem = DesignProblem(solver.model, [variable], "lift", Limits(), solver=solver,
                            providers=device.kind.constraints)
    orbit = solver.solve(drive, p, np.zeros(solver.size))
    solution = problem.solve(problem.initial_x({"stiffness": K}, orbit.z), p, drive)
    assert solution.success, solution.status
    assert solution.values["stiffness"] == pytest.approx(J * (2 * math.pi * 31.0) ** 2,
                                                         rel=1e-6)


def test_a_branch_that_runs_out_of_the_range_is_followed_from_the_other_end(tmp_path):
    """Softening (k3 < 0) and driven hard, the upper branch bends towards 0 Hz as the
    amplitude nears the escape from the potential well: the sweep stops that branch once
    it leaves the range by half its width and follows a second one from the stop
    frequency back, so the range is covered with no orbit far outside it."""
    solver, p = _solver(_device(tmp_path, cubic=-1.5e-4))
    branch = frequency_branch(solver, BoundModel(solver.model, p, np.zeros(1)), 0.0, 0.1,
                              FrequencyGrid(22.0, 34.0, 61))
    frequencies = [o.drive.frequency for o in branch.orbits if o.converged]
    assert branch.complete, branch.stop_reason
    assert 22.0 - 6.0 - 0.5 <= min(frequencies) < 22.0 - 6.0      # left the range, stopped
    assert max(frequencies) == 34.0                                # from the far end
