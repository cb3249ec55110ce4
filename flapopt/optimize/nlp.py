"""The simultaneous design NLP: design variables and the periodic orbit in one program.

Decision vector x = [u, w, phi_hi, phi_lo] (`optimize.formulation`):
  u       the design variables, scaled (`design.DesignVariable`);
  w       the collocation unknowns of the orbit, scaled as in `analysis.periodic`;
  phi_hi, phi_lo  bounds on the flap angle over the orbit (exact peak-to-peak bound).
The parameter vector p of the model is the base design with the design variables put in
place, p(u); every derived quantity (stiffnesses, inertias, added mass, amplification,
weight) follows from p(u) through the model's derived-parameter Function, so IPOPT gets
exact first and second derivatives by automatic differentiation — assembled from
per-interval kernels (`optimize.kernels`; `derivatives="expanded"` differentiates the
whole NLP as one SX graph instead, the reference the kernels are tested against).

Constraints (each a named group, so active ones can be reported with their multipliers):
  orbit            collocation and periodicity equations = 0 (scaled residual);
and those the device kind provides (`optimize.constraints`), for the LionFly:
  <hinge>.bending SF_y |theta| / theta_max (3.1) <= 1 at every mesh point, e.g.
                   flexures.A.bending, wing.pitch_hinge.bending;
  flexures.<H>.buckling  SF_b (compressive actuator force) / F_crit (3.2, times the end-condition
                   factor) <= 1 at every mesh point, for the coupler hinges;
  assembly         condition (4.1): assembly margin >= 0;
  flap_pp          phi_lo <= phi <= phi_hi, phi_hi - phi_lo <= bound;
  pitch            |psi| <= bound;
  toggle           phi >= toggle angle (dead point of the slider-rocker) + margin, which
                   keeps the linearised transmission of (4.16) meaningful;
and, for every device, voltage: (|V_DC| + V_AC) / rated voltage <= 1 (a rated field when
`limits.rated_voltage_per` names the piezo thickness: the rating scales with it from its
base value), and the optional
floors min_lift, min_lift_to_weight, and max_mean_power (present when
`limits.power_scale` is set, unbounded unless a solve gives its epsilon: the Pareto front).
The objective (maximised) is mean lift over weight, mean lift, or mean lift per mean input
power (the mechanical input power plus the actuator's dielectric loss where its material
has electrical data: what an ideal, energy-returning drive supplies); IPOPT minimises
its negative divided by its value at the start, so it sees O(1).
Mean values use the collocation quadrature; bounds hold at the mesh points.

The NLP is built once per model, mesh, variable set and limits; the base parameters, the
fixed drive settings and the objective scale are NLP parameters, so multi-start and
re-solves reuse it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

import casadi as ca
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.models import Model
from flapopt.optimize.constraints import ConstraintProvider, Limits
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.expanded import ExpandedForm
from flapopt.optimize.formulation import (
    ConstraintGroup,
    Objective,
    design_part,
    design_values,
    orbit_part,
    scenario_parameters,
)
from flapopt.optimize.ipopt import Ipopt
from flapopt.optimize.kernels import KernelForm, flap_index
from flapopt.optimize.solve_limits import SolveLimits

Derivatives = Literal["kernels", "expanded"]


@dataclass
class DesignSolution:
    """The result of one NLP solve, in SI."""

    values: dict[str, float]
    p: np.ndarray
    drive: Drive
    z: np.ndarray = field(repr=False)
    objective: float
    mean_lift: float
    weight: float
    mean_input_power: float
    status: str
    success: bool
    iterations: int
    wall_time_s: float
    #: which limit of the solve stopped it (`solve_limits.SolveLimits`), None if none did
    stopped_by: str | None
    active_constraints: list[dict]
    x: np.ndarray = field(repr=False)
    lam_g: np.ndarray = field(repr=False)
    lam_x: np.ndarray = field(repr=False)
    parameters: np.ndarray = field(repr=False)
    nlp_result: dict[str, np.ndarray] = field(default_factory=dict, repr=False)
    nlp_inputs: dict[str, np.ndarray] = field(default_factory=dict, repr=False)
    #: IPOPT's statistics of the solve (calls and seconds of each Function)
    stats: dict = field(default_factory=dict, repr=False)


class DesignProblem:
    """The simultaneous NLP of one model, mesh, set of design variables and limits.

    Args:
        model: the device model (its outputs must include 'lift' unless the objective is
            evaluated otherwise; 'phi', 'psi', '<hinge>.bending_ratio', 'actuator_force'
            and 'input_power' are used when present).
        variables: the design variables (device parameters by name, or drive settings).
        objective: what to maximise.
        limits: the constraints' settings.
        mesh: collocation mesh of the orbit.
        solver: an orbit solver of the same model and mesh to reuse (its residual).
        ipopt: extra IPOPT options.
        providers: the device kind's constraint providers (`optimize.constraints`); a
            limit that none of them serves raises ConstraintError.
        linear_objective: IPOPT's f takes a linear term c^T u / scale, c given per solve
            (`objective_gradient`; `formulation.Layout`), for a surrogate of a term the
            NLP does not hold (the first-order spread of the objective, `backoff`).
    """

    def __init__(self, model: Model, variables: list[DesignVariable],
                 objective: Objective = "lift_per_weight", limits: Limits | None = None,
                 mesh: CollocationMesh | None = None,
                 solver: PeriodicOrbitSolver | None = None, ipopt: dict | None = None,
                 providers: Sequence[ConstraintProvider] = (),
                 derivatives: Derivatives = "kernels", linear_objective: bool = False):
        self.model = model
        self.variables = list(variables)
        self.objective_name = objective
        self.limits = limits = limits or Limits()
        self.solver = solver or PeriodicOrbitSolver(model, mesh)
        self.mesh = self.solver.mesh
        names = model.parameter_names
        for v in self.variables:
            missing = [path for path in v.paths if not v.is_drive and path not in names]
            if missing:
                raise ValueError(f"{missing[0]}: not a parameter of the model")
        self.flap_index = flap_index(model)
        self.n_design, self.n_orbit = len(self.variables), self.solver.size
        self.form = form = (
            KernelForm(model, self.mesh, self.variables, objective, limits, providers,
                       linear_objective=linear_objective)
            if derivatives == "kernels" else
            ExpandedForm(model, self.mesh, self.variables, objective, limits, providers,
                         self.solver.residual, linear_objective=linear_objective))
        self.groups, self.lbg, self.ubg = form.groups, form.lbg, form.ubg
        self.evaluate = form.evaluate
        self.ipopt = Ipopt(form, ipopt)
        self._contraction: ca.Function | None = None
        self._lagrangian_gradient: ca.Function | None = None

    @property
    def nlp(self) -> ca.Function:
        """IPOPT on the NLP (its derivative Functions: `get_function`)."""
        return self.ipopt.nlp

    def group(self, name: str) -> ConstraintGroup:
        """The constraint group of that name (KeyError naming the known ones)."""
        for grp in self.groups:
            if grp.name == name:
                return grp
        raise KeyError(f"no constraint group {name!r}: {[g.name for g in self.groups]}")

    # -- decision vectors -------------------------------------------------------------

    def initial_x(self, values: dict[str, float], z: np.ndarray) -> np.ndarray:
        """Decision vector from design values (SI) and an orbit's scaled unknowns."""
        return np.concatenate([design_part(self.variables, values),
                               orbit_part(self.model, self.flap_index, z)])

    def parameters(self, p_base: np.ndarray, drive: Drive, objective_scale: float = 1.0,
                   objective_gradient: np.ndarray | None = None) -> np.ndarray:
        """The NLP's parameter vector: base design, fixed drive settings, (with a linear
        objective term, its gradient c in the scaled design variables: zero unless
        given), objective scale."""
        c = np.zeros(self.form.layout.linear.stop - self.form.layout.linear.start) \
            if objective_gradient is None else np.asarray(objective_gradient, dtype=float)
        return np.concatenate([scenario_parameters(p_base, drive.frequency, drive.dc,
                                                   drive.ac), c, [objective_scale]])

    def values_of(self, x: np.ndarray) -> dict[str, float]:
        """SI values of the design variables in a decision vector (or its first entries)."""
        return design_values(self.variables, x)

    def objective_at(self, x: np.ndarray, p_base: np.ndarray, drive: Drive) -> float:
        """The (unscaled) objective at a decision vector."""
        return float(self.evaluate(x, self.parameters(p_base, drive))[0])

    def violations(self, x: np.ndarray, p_base: np.ndarray, drive: Drive,
                   tolerance: float = 1e-6, design_only: bool = False) -> list[dict]:
        """Inequality constraints violated at x (e.g. by the initial design): the largest
        excess of each group over its bound, in the group's dimensionless ratio; with
        `design_only` only the groups that do not depend on the orbit."""
        with np.errstate(invalid="ignore"):
            g = np.asarray(self.evaluate(x, self.parameters(p_base, drive))[6]).ravel()
        found = []
        for grp in self.groups:
            if grp.name == "orbit" or (design_only and not grp.design_only):
                continue
            values = g[grp.start:grp.stop]
            excess = np.maximum(values - grp.upper, grp.lower - values)
            if np.max(excess) > tolerance:
                found.append({"constraint": grp.name, "excess": float(np.max(excess))})
        return found

    def design_violations(self, values: dict[str, float], p_base: np.ndarray,
                          drive: Drive) -> list[str]:
        """The design-only constraint groups (no orbit needed, e.g. the assembly of the
        slider-rocker) a design violates: such a design has no orbit to start from."""
        x = self.initial_x(values, np.zeros(self.n_orbit))
        return [v["constraint"] for v in self.violations(x, p_base, drive, design_only=True)]

    # -- solving ----------------------------------------------------------------------

    def solve(self, x0: np.ndarray, p_base: np.ndarray, drive: Drive,
              upper: Mapping[str, float | np.ndarray] | None = None,
              limits: SolveLimits | None = None,
              lower: Mapping[str, float | np.ndarray] | None = None,
              objective_gradient: np.ndarray | None = None,
              variables: Sequence[DesignVariable] | None = None) -> DesignSolution:
        """Solve from x0; `drive` gives the drive settings that are not design variables;
        `upper` replaces the upper bound of named constraint groups for this solve (e.g.
        the epsilon of `max_mean_power`; a value, or one per row of the group), `lower`
        their lower bound (a robust design's back-off); `limits` stop this solve after a number of
        IPOPT iterations (status Maximum_Iterations_Exceeded) or at a wall time
        (Maximum_WallTime_Exceeded), `stopped_by` saying which. The objective is scaled by
        its magnitude at x0; `objective_gradient` the c of a linear objective term
        (`linear_objective`; f + c^T u / scale); `variables` the design variables with
        the bounds of this solve (the same variables, e.g. a trust region's bounds)."""
        scale = abs(self.objective_at(x0, p_base, drive)) or 1.0
        parameters = self.parameters(p_base, drive, scale, objective_gradient)
        ubg = self.ubg.copy()
        lbg = self.lbg.copy()
        for bounds, new in ((ubg, upper), (lbg, lower)):
            for name, bound in (new or {}).items():
                group = self.group(name)
                bounds[group.start:group.stop] = bound
        run = self.ipopt.run(x0, parameters, list(variables or self.variables), lbg, ubg,
                             limits)
        result, stats = run.result, run.stats
        x, lam_g, lam_x = result["x"], result["lam_g"], result["lam_x"]
        objective, lift, weight, power, p, drive_values, g = (
            np.asarray(v).ravel() for v in self.evaluate(x, parameters))
        solved_drive = Drive(*(float(d) for d in drive_values))
        return DesignSolution(
            values=self.values_of(x), p=p, drive=solved_drive,
            z=x[self.n_design:self.n_design + self.n_orbit],
            objective=float(objective[0]), mean_lift=float(lift[0]), weight=float(weight[0]),
            mean_input_power=float(power[0]), status=str(stats["return_status"]),
            success=bool(stats["success"]), iterations=int(stats["iter_count"]),
            wall_time_s=run.wall_time_s, stopped_by=run.stopped_by,
            active_constraints=self._active(x, g, lam_g, lam_x, scale),
            x=x, lam_g=lam_g, lam_x=lam_x, parameters=parameters,
            nlp_result=result, nlp_inputs=run.inputs, stats=stats)

    def parametric_sensitivities(self, solution: DesignSolution, seeds: np.ndarray
                                 ) -> np.ndarray:
        """seeds @ dx*/dP: the derivative of the optimal decision vector x* with respect to
        the NLP parameters P = [p_base, drive, objective scale], contracted with the rows
        of `seeds` (k x len(x)).

        At a strict local optimum with its active set A (the equality rows, and the
        inequality rows and variable bounds at their bound with a non-zero multiplier),
        the KKT conditions grad_x L = 0, g_A = bound define x*(P); differentiating,
            [H  A^T] [dx ]     [L_xP ]
            [A   0 ] [dnu] = - [g_A,P],   H = d2L/dx2, L = f + lam_g^T g,
        and, K being symmetric, seeds @ dx/dP = -d/dP (y_x^T grad_x L + y_nu^T g_A) with
        K y = [seeds^T; 0]: one sparse factorisation for all seeds, and a reverse sweep per
        seed for the P-part. Decision variables that neither the Hessian nor an active
        constraint touches (the flap bounds phi_hi, phi_lo when no stroke limit binds:
        any value between the extremes is optimal) are held fixed."""
        seeds = np.atleast_2d(np.asarray(seeds, dtype=float))
        x, lam = solution.x, solution.lam_g
        triu = self.nlp.get_function("nlp_hess_l")(x, solution.parameters, 1.0, lam)
        triu = scipy.sparse.csc_matrix(triu.sparse())
        H = (triu + triu.T - scipy.sparse.diags(triu.diagonal())).tocsc()
        J = scipy.sparse.csr_matrix(
            self.nlp.get_function("nlp_jac_g")(x, solution.parameters)[1].sparse())
        active_rows, active_bounds = self._active_set(solution)
        A = scipy.sparse.vstack([J[active_rows], scipy.sparse.eye(
            x.size, format="csr")[active_bounds]]).tocsc()
        touched = np.flatnonzero(np.asarray(abs(H).sum(axis=0) + abs(A).sum(axis=0))
                                 .ravel() > 0)
        H, A = H[touched][:, touched], A[:, touched]
        K = scipy.sparse.bmat([[H, A.T], [A, None]], format="csc")
        rhs = np.vstack([seeds[:, touched].T, np.zeros((A.shape[0], seeds.shape[0]))])
        y = scipy.sparse.linalg.splu(K).solve(rhs)
        y_x = np.zeros((x.size, seeds.shape[0]))
        y_x[touched] = y[:touched.size]
        y_g = np.zeros((lam.size, seeds.shape[0]))   # bounds on x do not depend on P
        y_g[active_rows] = y[touched.size:touched.size + active_rows.size]
        contraction = self._parameter_contraction()
        return -np.array([np.asarray(contraction(x, solution.parameters, lam, y_x[:, k],
                                                 y_g[:, k])).ravel()
                          for k in range(seeds.shape[0])])

    def objective_parameter_gradient(self, solution: DesignSolution) -> np.ndarray:
        """d objective* / d p_base: how the optimal (unscaled) objective moves with each
        base parameter of the model, the design variables re-optimised. By the envelope
        theorem it is the partial derivative of the Lagrangian L = f + lam_g^T g at the
        optimum (fixed active set; IPOPT's sign convention), times -scale since
        f = -objective / scale. Entries of parameters that are design variables are 0
        (the variable replaces them); a bound's effect is its multiplier."""
        if self._lagrangian_gradient is None:
            xs, ps, fs, gs = self.form.lagrangian_symbols()
            lam = type(xs).sym("lam", gs.shape[0])
            self._lagrangian_gradient = ca.Function(
                "design_lagrangian_parameter_gradient", [xs, ps, lam],
                [ca.gradient(fs + ca.dot(lam, gs), ps)])
        gradient = np.asarray(self._lagrangian_gradient(
            solution.x, solution.parameters, solution.lam_g)).ravel()
        scale = float(solution.parameters[len(self.model.parameter_names) + 3])
        return -scale * gradient[:len(self.model.parameter_names)]

    def _parameter_contraction(self) -> ca.Function:
        """(x, P, lam_g, y_x, y_g) -> d/dP (y_x^T grad_x L + y_g^T g), built on first use:
        the directional derivative of L along y_x (forward), then its gradient in P."""
        if self._contraction is None:
            xs, ps, fs, gs = self.form.lagrangian_symbols()
            symbol = type(xs).sym
            lam, y_x, y_g = (symbol(n, k) for n, k in (("lam", gs.shape[0]),
                                                       ("y_x", xs.shape[0]),
                                                       ("y_g", gs.shape[0])))
            directional = ca.jtimes(fs + ca.dot(lam, gs), xs, y_x)
            self._contraction = ca.Function("design_parameter_contraction",
                                            [xs, ps, lam, y_x, y_g],
                                            [ca.gradient(directional + ca.dot(y_g, gs), ps)])
        return self._contraction

    def _active_set(self, solution: DesignSolution, tolerance: float = 1e-6,
                    multiplier: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
        """Rows of g that are equalities or at a bound with a non-zero multiplier, and
        the decision variables at a bound with a non-zero multiplier."""
        g = solution.nlp_result["g"]
        at_bound = (np.abs(g - self.lbg) <= tolerance) | (np.abs(g - self.ubg) <= tolerance)
        rows = np.flatnonzero((self.lbg == self.ubg)
                              | (at_bound & (np.abs(solution.lam_g) > multiplier)))
        lower, upper = solution.nlp_inputs["lbx"], solution.nlp_inputs["ubx"]
        x = solution.x
        bound = (np.abs(x - lower) <= tolerance) | (np.abs(x - upper) <= tolerance)
        return rows, np.flatnonzero(bound & (np.abs(solution.lam_x) > multiplier))

    def stationarity(self, solution: DesignSolution) -> float:
        """inf-norm of the gradient of the Lagrangian of the scaled NLP at a solution,
        grad f + J_g^T lam_g + lam_x (first KKT condition)."""
        grad_f = self.nlp.get_function("nlp_grad_f")
        jac_g = self.nlp.get_function("nlp_jac_g")
        gradient = np.asarray(grad_f(solution.x, solution.parameters)[1]).ravel()
        jacobian = jac_g(solution.x, solution.parameters)[1]
        residual = gradient + np.asarray(ca.mtimes(jacobian.T, solution.lam_g)).ravel() \
            + solution.lam_x
        return float(np.max(np.abs(residual)))

    def _active(self, x: np.ndarray, g: np.ndarray, lam_g: np.ndarray, lam_x: np.ndarray,
                scale: float, tolerance: float = 1e-5) -> list[dict]:
        """Active inequality constraints and variable bounds with their multipliers.

        `multiplier` is d(objective)/d(bound) in objective units per unit of the
        constraint's (dimensionless) ratio; for a design-variable bound it is per SI unit
        of the variable (`sensitivity_per_si`)."""
        active = []
        for grp in self.groups:
            if grp.name == "orbit":
                continue
            values, lam = g[grp.start:grp.stop], lam_g[grp.start:grp.stop]
            near = ((np.abs(values - grp.upper) <= tolerance)
                    | (np.abs(values - grp.lower) <= tolerance))
            if np.any(near):
                index = int(np.argmax(np.abs(lam) * near))
                active.append({
                    "constraint": grp.name, "active_rows": int(near.sum()),
                    "rows": grp.size, "value": float(values[index]),
                    "side": "upper" if abs(values[index] - grp.upper[index]) <= tolerance
                    else "lower",
                    "multiplier": float(np.abs(lam[near]).max() * scale)})
        for k, v in enumerate(self.variables):
            lower, upper = v.nlp_bounds
            at = "lower" if abs(x[k] - lower) <= tolerance else (
                "upper" if abs(x[k] - upper) <= tolerance else None)
            if at is not None:
                value = float(v.from_nlp(float(x[k])))
                multiplier = float(abs(lam_x[k]) * scale)
                active.append({"constraint": f"{v.name} {at} bound", "value": value,
                               "side": at, "multiplier": multiplier,
                               "sensitivity_per_si": multiplier / v.si_per_nlp_unit(value)})
        return active
