"""Time integration of the harmonically driven model (CVODES through CasADi): the period
map used to verify orbits, variational monodromy, and the dissertation's method of
simulating from rest to steady state (Sec. 4.3.1).

The integrated equations are the same scaled, tau-time equations as the collocation
(`periodic.scaled_dynamics`), so an orbit and a simulation differ only by the
discretisation. Where a compiled copy of them is in the cache (`flapopt.compiled`,
FLAPOPT_COMPILE), the period map and the closure check integrate it with its compiled
Jacobian: the same right-hand side to the last bit, CVODES's steps then differ only by
the rounding of its Newton matrix, far below the integration tolerance (about 2x faster
on LF1203, benchmarks/closure_check.py); the variational monodromy keeps the virtual
machine (it needs the right-hand side's forward derivatives).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from flapopt import interrupts
from flapopt.analysis.periodic import Drive, PeriodicOrbit, scaled_dynamics
from flapopt.compiled import Compiler
from flapopt.models import Model


class IntegrationError(RuntimeError):
    """CVODES could not integrate over the period; the message gives its status."""


def _cvodes_status(err: RuntimeError) -> str:
    text = str(err)
    start = text.rfind('returned "')
    return text[start + 10:text.index('"', start + 10)] if start >= 0 else text[-80:]


@dataclass(frozen=True)
class SimulatedCycle:
    """The last period of a simulation: scaled states at tau = k / samples, k = 0..samples
    (the last column is the state one period later), the number of periods simulated,
    whether it reached a steady state and the last period-to-period change."""

    drive: Drive
    p: np.ndarray
    tau: np.ndarray
    z: np.ndarray
    periods: int
    steady: bool
    status: str
    change: float


class PeriodIntegrator:
    """z(tau) over one period from z(0), for any drive and parameters (built once).

    Args:
        model: the device model.
        samples: output points per period (uniform in tau).
        tolerance: CVODES relative tolerance (absolute: tolerance x 1e-2 on the scaled
            state, whose entries are O(amplitude / coordinate scale)).
        closure_tolerance: the relative tolerance of the closure check, looser: its
            integration error (~1e-7 of the swing at 1e-8) must only sit far below the
            collocation's own (~1e-6) and the 1e-4 threshold; 1e-10 costs 1.5x as much.
    """

    def __init__(self, model: Model, samples: int = 128, tolerance: float = 1e-10,
                 closure_tolerance: float = 1e-8):
        self.model = model
        self.samples = samples
        z = ca.SX.sym("z", 2 * model.n)
        tau = ca.SX.sym("tau")
        theta = ca.SX.sym("theta", 3 + len(model.parameter_names))
        rate = scaled_dynamics(model)(z, tau, theta, model.derived_parameters(theta[3:]))
        self.tau = np.linspace(0.0, 1.0, samples + 1)
        unused, empty = ca.SX.sym("unused", 0), ca.SX(0, 1)
        dynamics = ca.Function("period_dynamics", [tau, z, unused, theta, unused],
                               [rate, empty, empty, empty], ca.dyn_in(), ca.dyn_out())
        #: the compiled right-hand side and Jacobian, when the cache has them
        self.compiled = Compiler({"period_dynamics": dynamics},
                                 frozenset({"period_dynamics"})).ready().get("period_dynamics")
        stepped = self.compiled or dynamics

        def options(relative: float) -> dict:
            return {"abstol": 1e-2 * relative, "reltol": relative, "max_num_steps": 100000,
                    "disable_internal_warnings": True}   # failures are reported by status
        self._integrator = ca.integrator("period", "cvodes", stepped, 0.0, self.tau[1:],
                                         options(tolerance))
        final = ca.integrator("period_end", "cvodes", dynamics, 0.0, 1.0, options(tolerance))
        self._monodromy = final.factory("monodromy", ["x0", "p"], ["jac:xf:x0"])
        self._final = ca.integrator("period_closure", "cvodes", stepped, 0.0, 1.0,
                                    options(max(tolerance, closure_tolerance)))

    def run(self, z0: np.ndarray, drive: Drive, p: np.ndarray) -> np.ndarray:
        """Scaled states (2n, samples + 1) at self.tau, starting from z0."""
        out = self._integrator(x0=z0, p=drive.theta(p))["xf"]
        interrupts.check()
        return np.column_stack([np.asarray(z0, dtype=float), np.asarray(out)])

    def monodromy(self, z0: np.ndarray, drive: Drive, p: np.ndarray) -> np.ndarray:
        """d z(1) / d z(0) by variational (forward-sensitivity) integration."""
        monodromy = np.asarray(self._monodromy(z0, drive.theta(p)))
        interrupts.check()
        return monodromy

    def closure_error(self, orbit: PeriodicOrbit) -> float:
        """|z(T) - z(0)|_inf of the orbit's initial state integrated over one period,
        relative to the largest peak-to-peak swing of a scaled state; IntegrationError
        if CVODES cannot integrate it."""
        z = orbit.z.reshape(-1, 2 * self.model.n).T
        try:
            end = np.asarray(self._final(x0=z[:, 0],
                                         p=orbit.drive.theta(orbit.p))["xf"]).ravel()
        except RuntimeError as err:
            interrupts.check()
            raise IntegrationError(f"re-integration failed (CVODES {_cvodes_status(err)})"
                                   ) from None
        interrupts.check()
        swing = np.max(np.ptp(z, axis=1))
        return float(np.max(np.abs(end - z[:, 0])) / swing)

    def to_steady_state(self, z0: np.ndarray, drive: Drive, p: np.ndarray,
                        tolerance: float = 1e-6, max_periods: int = 2000) -> SimulatedCycle:
        """Integrate period after period from z0 until the state changes by less than
        `tolerance` (relative to the largest swing) over one period."""
        z_start = np.asarray(z0, dtype=float)
        change = np.inf
        for period in range(1, max_periods + 1):
            z = self.run(z_start, drive, p)
            swing = max(float(np.max(np.ptp(z, axis=1))), 1e-300)
            change = float(np.max(np.abs(z[:, -1] - z[:, 0])) / swing)
            if not np.isfinite(change):
                return SimulatedCycle(drive, p, self.tau, z, period, False,
                                      "non-finite state", change)
            if change < tolerance:
                return SimulatedCycle(drive, p, self.tau, z, period, True, "steady", change)
            z_start = z[:, -1]
        return SimulatedCycle(drive, p, self.tau, z, max_periods, False,
                              f"not steady after {max_periods} periods", change)
