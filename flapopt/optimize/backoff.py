"""Back-off of a design NLP's limits for fabrication tolerances: the spread of every
limit row to first order, and the iterative back-off that holds each row k sigma inside
its bound.

Tolerances enter as m standardised variates e (e.g. N(0, 1) for a normal tolerance,
U(-1, 1) for a uniform one) with covariance Sigma (m x m; a correlation group's block is
its correlation matrix, a uniform variate's variance 1/3), and move the model's
parameter vector by p = p_design + D e, D (n_p x m) in SI units per variate (the
tolerance's width at each path it sets). The design variables and the drive are held
at the design's: sigma_g is the spread of the devices built to one design and driven at
its drive.

First order: with the orbit's collocation equations c(w, p) = 0 the orbit follows the
parameters through the implicit function theorem, dw/de = -(dc/dw)^-1 (dc/dp) D, and the
flap bounds e = [phi_hi, phi_lo] follow the mesh points that attain them (the envelope
of the max and min), so that every row g_i of the limits has the exact sensitivity
s_i = dg_i/dw dw/de + dg_i/dp D and sigma_i^2 = s_i^T Sigma s_i.

The back-off (the standard iteration): solve; at the solution, b_i = k_i sigma_i; solve
again, warm from the last solution, with every upper bound ub_i lowered to ub_i - b_i
and every lower bound lb_i raised to lb_i + b_i; until the back-offs change by less
than `change` (of each group's largest back-off) from one solve to the next. With a
`relaxation` r < 1 the next solve takes b + r (k sigma - b) instead of k sigma (a damped
fixed-point iteration: the same fixed point, b = k sigma at the solution it gives): where
each solve moves the design far, the plain iteration can cycle — on the hover study at
k = 2.33 it alternated between L/W 0.30 and 0.45 for ten solves, while with r = 0.5 the
change halved each solve to 1.6-4 % and the design settled (L/W 0.3856-0.3866).

The objective's spread sigma_f comes from the same sensitivities (s_f = df/dw dw/de +
df/dp D, sigma_f^2 = s_f^T Sigma s_f), for the robust objective f - lambda sigma_f
(`optimize.objective_spread`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from flapopt.analysis.periodic import Drive
from flapopt.optimize.constraints import ConstraintProvider
from flapopt.optimize.nlp import DesignProblem, DesignSolution


class LimitSpread:
    """sigma of every row of a design NLP's limits at a design, to first order in the
    tolerances (see the module text). `directions` D (n_p x m, SI per variate),
    `covariance` Sigma (m x m) of the variates."""

    def __init__(self, problem: DesignProblem, providers: Sequence[ConstraintProvider],
                 directions: np.ndarray, covariance: np.ndarray):
        self.problem = problem
        self.directions = np.asarray(directions, dtype=float)
        self.covariance = np.asarray(covariance, dtype=float)
        m = self.directions.shape[1]
        # the same limits on a fixed device: no design variables, p and drive parameters
        self.fixed = fixed = DesignProblem(problem.model, [], problem.objective_name,
                                           problem.limits, solver=problem.solver,
                                           providers=providers)
        layout = [(g.name, g.size) for g in fixed.groups]
        if layout != [(g.name, g.size) for g in problem.groups]:
            raise ValueError("the limits of the fixed device differ from the design NLP's: "
                             f"{layout} against {[(g.name, g.size) for g in problem.groups]}")
        xs, ps, fs, gs = fixed.form.lagrangian_symbols()
        seeds = ca.MX.sym("D", ps.shape[0], m) if isinstance(xs, ca.MX) else \
            ca.SX.sym("D", ps.shape[0], m)
        n_p = len(problem.model.parameter_names)
        # the seeds move p only (not the drive, not the objective scale)
        padded = ca.vertcat(seeds[:n_p, :], ca.DM.zeros(ps.shape[0] - n_p, m))
        # f of the fixed device at scale 1 is minus its objective
        self._jacobians = ca.Function("limit_spread_jacobians", [xs, ps, seeds],
                                      [gs, ca.jacobian(gs, xs), ca.jtimes(gs, ps, padded),
                                       ca.jacobian(fs, xs), ca.jtimes(fs, ps, padded)])

    def sensitivities(self, p: np.ndarray, drive: Drive, z: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
        """(g, S): the rows of the limits at the device p driven at `drive` with its orbit
        z (scaled collocation unknowns), and S = dg/de (rows x m), the orbit re-solved."""
        g, S, _ = self._sensitivities(p, drive, z)
        return g, S

    def objective_sensitivity(self, p: np.ndarray, drive: Drive, z: np.ndarray
                              ) -> np.ndarray:
        """s_f = df/de (m): the objective's first-order move with the variates."""
        return self._sensitivities(p, drive, z)[2]

    def objective_sigma(self, p: np.ndarray, drive: Drive, z: np.ndarray) -> float:
        """sigma_f = sqrt(s_f^T Sigma s_f), the objective's first-order spread."""
        s = self.objective_sensitivity(p, drive, z)
        return float(np.sqrt(max(float(s @ self.covariance @ s), 0.0)))

    def _sensitivities(self, p: np.ndarray, drive: Drive, z: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """g, S = dg/de and s_f = df/de at the device p, drive and orbit z."""
        fixed = self.fixed
        x = fixed.initial_x({}, z)
        P = fixed.parameters(p, drive)
        n_p = len(fixed.model.parameter_names)
        seeds = np.zeros((P.size, self.directions.shape[1]))
        seeds[:n_p] = self.directions
        g, J, JP, Jf, JfP = self._jacobians(x, P, seeds)
        g = np.asarray(g).ravel()
        J = scipy.sparse.csc_matrix(J.sparse()) if hasattr(J, "sparse") else \
            scipy.sparse.csc_matrix(np.asarray(J))
        JP = np.asarray(JP, dtype=float)
        orbit = fixed.group("orbit")
        n = fixed.n_orbit
        rows = slice(orbit.start, orbit.stop)
        J_ww = J[rows][:, :n].tocsc()
        dz = -scipy.sparse.linalg.splu(J_ww).solve(JP[rows])
        model, flap = fixed.model, fixed.flap_index
        per_node = dz.reshape(-1, 2 * model.n, dz.shape[1])[:, flap, :] \
            * model.coordinate_scales[flap]
        phi = model.coordinate_scales[flap] * z.reshape(-1, 2 * model.n)[:, flap]
        de = np.vstack([per_node[int(np.argmax(phi))], per_node[int(np.argmin(phi))]])
        dx = np.vstack([dz, de])
        S = J @ dx + JP
        S[rows] = 0.0
        Jf = np.asarray(ca.DM(Jf).full()) if not isinstance(Jf, np.ndarray) else Jf
        s_f = -(Jf @ dx + np.asarray(JfP, dtype=float)).ravel()
        return g, S, s_f

    def sigma(self, p: np.ndarray, drive: Drive, z: np.ndarray) -> np.ndarray:
        """sigma_i = sqrt(s_i^T Sigma s_i) of every row (0 for the orbit equations)."""
        _, S = self.sensitivities(p, drive, z)
        return np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", S, self.covariance, S), 0.0))


@dataclass
class BackoffStep:
    """One solve of the iteration: with which back-offs, what it reached, and how much
    the back-offs at its solution differ from those it was solved with."""

    iteration: int
    status: str
    success: bool
    ipopt_iterations: int
    objective: float
    #: largest relative change of a group's back-offs (see `relative_change`)
    change: float
    #: the largest back-off k sigma of each group at this solution
    largest_backoff: dict[str, float] = field(default_factory=dict)
    #: with a mean - lambda sigma objective (`objective_spread`): sigma_f at this
    #: solution, f - lambda sigma_f, the trust-region solves it took and whether they
    #: settled (None without)
    objective_sigma: float | None = None
    robust_objective: float | None = None
    solves: int | None = None
    settled: bool | None = None


@dataclass
class BackoffResult:
    """The back-off iteration's last solution, the back-offs it holds (per row) and
    every step."""

    solution: DesignSolution
    backoff: np.ndarray
    sigma: np.ndarray
    steps: list[BackoffStep]
    converged: bool
    k: dict[str, float]
    #: lambda, and sigma_f and f - lambda sigma_f at the solution (0, None, None without)
    objective_weight: float = 0.0
    objective_sigma: float | None = None
    robust_objective: float | None = None


def relative_change(new: np.ndarray, old: np.ndarray, groups) -> float:
    """max over groups of ||b_new - b_old||_inf / ||b_new||_inf (groups without a
    back-off skipped): each group's back-offs are ratios of one limit."""
    worst = 0.0
    for g in groups:
        if g.name == "orbit":
            continue
        scale = float(np.max(np.abs(new[g.start:g.stop]), initial=0.0))
        if scale > 0:
            worst = max(worst, float(np.max(np.abs(new[g.start:g.stop]
                                                   - old[g.start:g.stop]))) / scale)
    return worst


def backed_off_bounds(problem: DesignProblem, backoff: np.ndarray
                      ) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The upper and lower bounds of each limit group moved inward by its rows'
    back-offs (infinite bounds stay infinite)."""
    upper, lower = {}, {}
    for g in problem.groups:
        if g.name == "orbit":
            continue
        b = backoff[g.start:g.stop]
        upper[g.name] = np.where(np.isfinite(g.upper), g.upper - b, g.upper)
        lower[g.name] = np.where(np.isfinite(g.lower), g.lower + b, g.lower)
    return upper, lower


def iterate_backoff(problem: DesignProblem, spread: LimitSpread, nominal: DesignSolution,
                    p_base: np.ndarray, drive: Drive, k: dict[str, float],
                    max_iterations: int = 10, change: float = 0.01,
                    say: Callable[[str], None] = lambda _: None,
                    relaxation: float = 1.0) -> BackoffResult:
    """The back-off iteration from a nominal optimum (see the module text); k[group] the
    multiple of sigma each group keeps (groups not named keep none); `relaxation` the
    fraction of the step to k sigma each solve takes (1: the plain iteration)."""
    factor = backoff_factors(problem, k)
    solution = nominal
    sigma = spread.sigma(solution.p, solution.drive, solution.z)
    backoff = factor * sigma
    steps = [BackoffStep(0, solution.status, solution.success, solution.iterations,
                         solution.objective, float("nan"), largest_backoff(problem, backoff))]
    converged = False
    for iteration in range(1, max_iterations + 1):
        upper, lower = backed_off_bounds(problem, backoff)
        solution = problem.solve(solution.x, p_base, drive, upper=upper, lower=lower)
        sigma = spread.sigma(solution.p, solution.drive, solution.z)
        new = factor * sigma
        moved = relative_change(new, backoff, problem.groups)
        steps.append(BackoffStep(iteration, solution.status, solution.success,
                                 solution.iterations, solution.objective, moved,
                                 largest_backoff(problem, new)))
        say(f"back-off {iteration}: IPOPT {solution.status} ({solution.iterations} "
            f"iterations), objective {solution.objective:.5g}, back-offs changed by "
            f"{100 * moved:.2f} %")
        if not solution.success:
            break
        if moved < change:
            converged = True
            break
        backoff = relaxed(backoff, new, relaxation)
    return BackoffResult(solution, backoff, sigma, steps, converged, dict(k))


def relaxed(backoff: np.ndarray, target: np.ndarray, relaxation: float) -> np.ndarray:
    """The next solve's back-offs: a fraction `relaxation` of the way to `target`."""
    return target if relaxation == 1.0 else backoff + relaxation * (target - backoff)


def backoff_factors(problem: DesignProblem, k: dict[str, float]) -> np.ndarray:
    """k of every row of the NLP's constraints (0 for the orbit and groups not named)."""
    factor = np.zeros(problem.lbg.size)
    for g in problem.groups:
        factor[g.start:g.stop] = k.get(g.name, 0.0)
    return factor


def largest_backoff(problem: DesignProblem, backoff: np.ndarray) -> dict[str, float]:
    """The largest back-off of each limit group."""
    return {g.name: float(np.max(backoff[g.start:g.stop], initial=0.0))
            for g in problem.groups if g.name != "orbit"}
