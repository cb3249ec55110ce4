"""The design NLP with its derivatives assembled from per-interval kernels (issue 29).

The NLP is the one of `optimize.formulation` (same variables, same rows); what changes
is how IPOPT gets its derivatives. The design parameters couple every collocation point
through the derived quantities c(p(u)), which makes the Hessian of the Lagrangian of the
whole NLP one expression of millions of nodes when expanded. Instead:

- a shared function of each scenario's design, s = [drive, p, c(p(u))], with its
  Jacobian D = ds/du, and the curvature d2(nu^T s)/du2 of a weighted sum of it;
- per-interval SX kernels of (the interval's d + 1 scaled states v, the next interval's
  start, s, the flap bounds e), returning the interval's rows r (collocation,
  continuity, every point row of the constraint providers) and its quadrature
  contributions Q_i to the means of the outputs, their Jacobian (dr/dv, and dr/ds D:
  the design contracted through D) and the Hessian of the interval's Lagrangian
  lam^T r + mu^T Q_i (mu = dL/dQ from the design-level function below);
- the kernels mapped over the intervals (and over the scenarios), with sums over the
  intervals where the design is concerned;
- a small function of the means Q = sum Q_i and s per scenario for the objective and the
  design rows;
- constant sparse scatter matrices that put the kernels' nonzeros into the global
  Jacobian and Hessian,

given to `nlpsol` as `grad_f`, `jac_g` and `hess_lag` (`expand: False`). With
L = sum_i l_i(v_i, s) + L_F(Q, s) the chain rule gives the exact Hessian

    H = sum_i [P_i; D]^T d2 l_i [P_i; D] + [G; D]^T d2 L_F [G; D] + d2(nu^T s)/du2,

G = dQ/dx, nu = sum_i dl_i/ds + dL_F/ds, P_i the selection of interval i's unknowns
(`tests/test_kernels.py` checks it, g and the Jacobian against the expanded SX NLP).
Build and evaluation costs are linear in intervals and scenarios.
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import casadi as ca
import numpy as np
import scipy.sparse

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import scaled_dynamics, sparse_dm, states_on_mesh
from flapopt.models import Model
from flapopt.optimize.constraints import (
    ConstraintError,
    ConstraintProvider,
    Limits,
    OrbitView,
    Rows,
    provided_rows,
)
from flapopt.optimize.design import DesignVariable
from flapopt.optimize.formulation import (
    EXTRAS,
    Layout,
    Objective,
    blocks_of,
    design_in_place,
    drive_and_performance_rows,
    drive_outputs_of,
    groups_of,
    lookup,
    objective_value,
    rating,
    source_power,
)


def flap_index(model: Model) -> int:
    """The flap coordinate, whose extremes the flap_pp and toggle limits bound."""
    return model.coordinates.index("phi") if "phi" in model.coordinates else 0


@dataclass(frozen=True)
class IntervalRows:
    """One interval's view of the NLP in SX: its symbols, the provider rows on it (checked
    for scope) and the means the design-level rows ask for."""

    v: ca.SX            # the interval's d + 1 scaled states (start and collocation points)
    z_next: ca.SX       # the next interval's start
    s: ca.SX            # [drive, p, c]
    e: ca.SX            # [phi_hi, phi_lo]
    tau: ca.SX          # the times of the d + 1 points
    width: ca.SX        # the interval's width (an input: one kernel serves every mesh)
    collocation: ca.SX  # collocation and continuity rows
    rows: list[Rows]    # the providers' rows, in order
    outputs: dict[str, ca.SX]
    means: dict[str, ca.SX]   # a symbol per mean asked for, by output name


def interval_rows(model: Model, mesh: CollocationMesh, limits: Limits,
                  providers: Sequence[ConstraintProvider]) -> IntervalRows:
    """The collocation rows and the providers' rows of one interval, each point row
    checked to depend on its own mesh point's state only and each design row on none:
    a row that couples mesh points is refused (ConstraintError)."""
    ns, points = 2 * model.n, mesh.points_per_interval
    n_p, n_c = len(model.parameter_names), model.derived_parameters.size1_out(0)
    v, z_next = ca.SX.sym("v", ns * points), ca.SX.sym("z_next", ns)
    s, e, tau = ca.SX.sym("s", 3 + n_p + n_c), ca.SX.sym("e", EXTRAS), ca.SX.sym("tau", points)
    width = ca.SX.sym("h")
    theta, c = s[:3 + n_p], s[3 + n_p:]
    Z = ca.reshape(v, ns, points)
    dynamics = scaled_dynamics(model)
    rates = ca.horzcat(*(dynamics(Z[:, j], tau[j], theta, c) for j in range(1, points)))
    collocation = ca.vertcat(ca.vec(ca.mtimes(Z, ca.DM(mesh.derivative)) / width - rates),
                             z_next - ca.mtimes(Z, ca.DM(mesh.continuity)))
    q, qd = states_on_mesh(model, v, s[0], list(range(points)))
    voltage = s[1] + s[2] * ca.sin(2 * np.pi * tau)
    Y = ca.horzcat(*(model.outputs_c(q[:, j], qd[:, j], voltage[j], theta[3:], c)
                     for j in range(points)))
    outputs = {name: Y[i, :] for i, name in enumerate(model.output_names)}
    means: dict[str, ca.SX] = {}

    def mean(name: str) -> ca.SX | None:
        if name not in outputs:
            return None
        return means.setdefault(name, ca.SX.sym(f"mean_{name}"))

    view = OrbitView(model.coordinates, q, outputs,
                     lookup(model.derived_names, c), flap_index(model), e[0], e[1], mean,
                     drive_outputs_of(model, s[:3], theta[3:]))
    rows = provided_rows(view, limits, providers)
    for r in rows:
        _check_scope(r, v, ns, points)
    return IntervalRows(v, z_next, s, e, tau, width, collocation, rows, outputs, means)


def _check_scope(rows: Rows, v: ca.SX, ns: int, points: int) -> None:
    """A point Rows has one row per point, each depending on that point's state only; a
    design Rows depends on no point's state."""
    expression = ca.SX(rows.expression)
    dependence = ca.jacobian(expression, v).sparsity()
    row, column = (np.asarray(a, dtype=int) for a in dependence.get_triplet())
    if rows.scope == "design":
        if row.size:
            raise ConstraintError(f"{rows.name}: a design row depends on the orbit's state "
                                  "(a limit is per mesh point or design-only)")
        return
    if expression.shape != (points, 1):
        raise ConstraintError(f"{rows.name}: a point row must give one value per mesh point "
                              f"(got {expression.shape[0]} rows for {points} points)")
    if np.any(column // ns != row):
        raise ConstraintError(f"{rows.name}: a point row depends on the state at other mesh "
                              "points (it couples mesh points or intervals; a limit is per "
                              "mesh point or design-only)")


def scatter(values: ca.MX, block: ca.Sparsity, rows: np.ndarray, columns: np.ndarray,
            shape: tuple[int, int], triangle: Literal["fold", "keep"] | None = None
            ) -> ca.MX:
    """The sparse matrix of `shape` that sums blocks into place: `values` holds B blocks
    side by side (r x c B, each with the sparsity `block`, as a map returns them); block b's
    row a goes to rows[b, a] and its column j to columns[b, j]. For the upper triangle of
    a symmetric matrix: `fold` puts every entry at (min, max) of its place (blocks that
    hold each pair once), `keep` drops the entries that land below the diagonal (blocks
    that hold both halves)."""
    block_rows, block_columns = (np.asarray(a, dtype=int) for a in block.get_triplet())
    R = rows[:, block_rows].ravel()
    C = columns[:, block_columns].ravel()
    if values.nnz() != R.size:
        raise AssertionError("scatter: the values do not have the blocks' sparsity")
    source = np.arange(R.size)
    if triangle == "fold":
        R, C = np.minimum(R, C), np.maximum(R, C)
    elif triangle == "keep":
        source = source[R <= C]
        R, C = R[source], C[source]
    keys = C.astype(np.int64) * shape[0] + R
    unique, position = np.unique(keys, return_inverse=True)
    summation = scipy.sparse.csr_matrix((np.ones(source.size), (position, source)),
                                        shape=(unique.size, values.nnz()))
    sparsity = ca.Sparsity.triplet(shape[0], shape[1], (unique % shape[0]).tolist(),
                                   (unique // shape[0]).tolist())
    nonzeros = ca.sparsity_cast(values, ca.Sparsity.dense(values.nnz(), 1))
    return ca.MX(sparsity, ca.mtimes(sparse_dm(summation), nonzeros))


@dataclass(frozen=True)
class Kernel:
    """One SX function of the NLP and how the graph maps it: over the intervals (then the
    scenarios) or over the scenarios, with the inputs every map shares and the outputs it
    sums (over the intervals); `hot`: compiled optimised (`flapopt.compiled`), the
    Lagrangian's Hessians, whose evaluations are a measurable part of a solve."""

    function: ca.Function
    over: Literal["intervals", "scenarios"]
    shared: tuple[int, ...] = ()
    summed: tuple[int, ...] = ()
    hot: bool = False


class KernelForm:
    """The design NLP of K scenarios sharing one design, its values and derivatives
    assembled from per-interval kernels (module docstring).

    Attributes: layout, groups, lbg, ubg, blocks (one scenario's), kernels (the SX
    functions by name), x and P (MX symbols), f and g (MX), evaluate (x, P) ->
    objective, mean_lift, weight, mean_power (1 x K), p (n_p x K), drive (3 x K), g; and
    grad_f, jac_g, hess_lag, the Functions given to nlpsol (`nlpsol_options`), from the
    kernels as built or as `graph` assembles them from compiled copies.
    """

    def __init__(self, model: Model, mesh: CollocationMesh,
                 variables: Sequence[DesignVariable], objective: Objective, limits: Limits,
                 providers: Sequence[ConstraintProvider], scenarios: int = 1,
                 recourse: Sequence[int] = (), offsets: bool = False,
                 linear_objective: bool = False):
        self.model, self.mesh, self.variables = model, mesh, list(variables)
        n_p = len(model.parameter_names)
        self.ns = 2 * model.n
        self.layout = layout = Layout(len(self.variables), self.ns * mesh.size, n_p, scenarios,
                                      tuple(recourse), offsets, linear_objective)
        interval = interval_rows(model, mesh, limits, providers)
        self.kernels: dict[str, Kernel] = {}
        self._design_level(interval, objective, limits)
        self._interval_kernels(interval)
        self._shared()
        self._place()
        self.identities = self._identities()
        self.x = ca.MX.sym("x", layout.size)
        self.P = ca.MX.sym("P", layout.parameter_size)
        self._vm = graph = self.graph()
        self.f, self.g, self.evaluate = graph.f, graph.g, graph.evaluate

    # the derivatives on the virtual machine, built when asked for (with compiled
    # kernels IPOPT takes those of the compiled graph, and these are never built)
    @property
    def grad_f(self) -> ca.Function:
        return self._vm.grad_f

    @property
    def jac_g(self) -> ca.Function:
        return self._vm.jac_g

    @property
    def hess_lag(self) -> ca.Function:
        return self._vm.hess_lag

    def graph(self, compiled: dict[str, ca.Function] | None = None) -> KernelGraph:
        """The NLP's graph with the kernels, compiled copies in place of those named."""
        functions = {name: (compiled or {}).get(name, kernel.function)
                     for name, kernel in self.kernels.items()}
        return KernelGraph(self, functions)

    def nlpsol_options(self, graph: KernelForm | KernelGraph | None = None) -> dict:
        """nlpsol's derivative options: this form's Functions, or a graph's."""
        graph = graph or self
        return {"expand": False, "grad_f": graph.grad_f, "jac_g": graph.jac_g,
                "hess_lag": graph.hess_lag}

    def lagrangian_symbols(self) -> tuple[ca.MX, ca.MX, ca.MX, ca.MX]:
        """x, P, f, g: the kernels' graph, which CasADi differentiates map by map."""
        return self.x, self.P, self.f, self.g

    # -- the SX functions -------------------------------------------------------------

    def _design_level(self, interval: IntervalRows, objective: Objective,
                      limits: Limits) -> None:
        """The rows' layout and the design-level functions of one scenario: of the means
        Q, s, e and the scenario's parameters, the objective and the design rows."""
        model, layout = self.model, self.layout
        n_p = layout.n_parameters
        s, e = interval.s, interval.e
        drive, p, c = s[:3], s[3:3 + n_p], s[3 + n_p:]
        Pk, scale = ca.SX.sym("P_k", layout.scenario_parameters), ca.SX.sym("scale")
        means = interval.means
        mean_lift = means.setdefault("lift", ca.SX.sym("mean_lift")) \
            if "lift" in interval.outputs else ca.SX(0)
        mean_power = source_power(
            means.setdefault("input_power", ca.SX.sym("mean_input_power"))
            if "input_power" in interval.outputs else ca.SX(1),
            drive_outputs_of(model, drive, p))
        weight = lookup(model.derived_names, c)("weight")
        weight = ca.SX(1) if weight is None else weight
        generic = drive_and_performance_rows(limits, drive, rating(model, limits, p, Pk[:n_p]),
                                             mean_lift, weight, mean_power)
        rows = [*interval.rows, *generic]
        self.mean_names = list(means)
        Q = ca.vertcat(*means.values()) if means else ca.SX(0, 1)
        orbit_rows = self.ns * self.mesh.size
        self.blocks = blocks_of(rows, self.mesh.size, orbit_rows,
                                lambda r: not ca.depends_on(ca.SX(r.expression),
                                                            ca.vertcat(Q, e)))
        self.groups, self.lbg, self.ubg = groups_of(self.blocks, layout.scenarios)
        design = [ca.SX(r.expression) for r in rows if r.scope == "design"]
        gF = ca.vertcat(*design) if design else ca.SX(0, 1)
        value = objective_value(objective, mean_lift, weight, mean_power)
        fk = -value / scale
        inputs, names = [Q, s, e, Pk, scale], ["Q", "s", "e", "P", "scale"]
        zext = ca.vertcat(s, e)
        sigma, lam = ca.SX.sym("sigma"), ca.SX.sym("lam", gF.shape[0])
        lagrangian = sigma * fk + ca.dot(lam, gF)
        hessian = ca.hessian(lagrangian, ca.vertcat(Q, zext))[0]
        nQ = Q.shape[0]
        self.nQ, self.nF = nQ, gF.shape[0]
        # the scale (input 4) and the objective's multiplier (5) are the same for all
        self.kernels.update(
            design_level=Kernel(ca.Function(
                "design_level", inputs, [value, mean_lift, weight, mean_power, gF], names,
                ["objective", "mean_lift", "weight", "mean_power", "g"]), "scenarios", (4,)),
            design_level_jacobian=Kernel(ca.Function(
                "design_level_jacobian", inputs,
                [ca.jacobian(fk, Q), ca.jacobian(fk, zext), ca.jacobian(gF, Q),
                 ca.jacobian(gF, zext)]), "scenarios", (4,)),
            design_level_lagrangian=Kernel(ca.Function(
                "design_level_lagrangian", [*inputs, sigma, lam],
                [ca.gradient(lagrangian, Q), ca.gradient(lagrangian, zext),
                 hessian[:nQ, :nQ], hessian[:nQ, nQ:], hessian[nQ:, nQ:]]), "scenarios",
                (4, 5)))

    def _interval_kernels(self, interval: IntervalRows) -> None:
        """The per-interval kernels: rows and means; means and their Jacobian; the rows'
        Jacobian; the Hessian of the interval's Lagrangian."""
        mesh = self.mesh
        v, z_next, s, e, tau, width = (interval.v, interval.z_next, interval.s, interval.e,
                                       interval.tau, interval.width)
        points = mesh.points_per_interval
        r = ca.vertcat(interval.collocation,
                       *(ca.SX(rows.expression) for rows in interval.rows
                         if rows.scope == "point"))
        Qi = ca.vertcat(*(width * ca.mtimes(interval.outputs[name][:, 1:points],
                                            ca.DM(mesh.quadrature))
                          for name in self.mean_names)) if self.mean_names else ca.SX(0, 1)
        loc, zext = ca.vertcat(v, z_next), ca.vertcat(s, e)
        self.n_local, self.n_rows = loc.shape[0], r.shape[0]
        self.D_sparsity = self._design_jacobian_sparsity()
        D = ca.SX.sym("D", self.D_sparsity)
        lam, mu = ca.SX.sym("lam", r.shape[0]), ca.SX.sym("mu", Qi.shape[0])
        n_s = s.shape[0]
        # inputs: the interval's states, the next start, s, e, its times, its width; the
        # intervals share s, e and the width (2, 3, 5)
        base = [v, z_next, s, e, tau, width]

        def kernel(name: str, inputs: list, outputs: list, shared: tuple[int, ...],
                   summed: tuple[int, ...], hot: bool = False) -> None:
            self.kernels[name] = Kernel(ca.Function(name, inputs, outputs), "intervals",
                                        shared, summed, hot)

        kernel("interval_values", base, [r, Qi], (2, 3, 5), (1,))
        kernel("interval_means", base, [Qi], (2, 3, 5), (0,))
        kernel("interval_quadrature", base,
               [Qi, ca.jacobian(Qi, loc), ca.jacobian(Qi, zext)], (2, 3, 5), (0, 2))
        kernel("interval_jacobian", [*base, D],
               [ca.jacobian(r, loc),
                ca.horzcat(ca.mtimes(ca.jacobian(r, s), D), ca.jacobian(r, e))], (2, 3, 5, 6),
               ())
        lagrangian = ca.dot(lam, r) + ca.dot(mu, Qi)
        H = ca.hessian(lagrangian, ca.vertcat(loc, zext))[0]
        nl = loc.shape[0]
        kernel("interval_hessian", [*base, D, lam, mu],
               [H[:nl, :nl], ca.horzcat(ca.mtimes(H[:nl, nl:nl + n_s], D), H[:nl, nl + n_s:]),
                H[nl:, nl:], ca.gradient(lagrangian, zext)], (2, 3, 5, 6, 8), (2, 3),
               hot=True)

    def _design_jacobian_sparsity(self) -> ca.Sparsity:
        layout = self.layout
        u, Pk = ca.SX.sym("u", layout.n_design), ca.SX.sym("P_k", layout.scenario_parameters)
        s = self._design_vector(u, Pk)
        self._s_symbols = (u, Pk, s)
        return ca.jacobian(s, u).sparsity()

    def _design_vector(self, u: ca.SX, Pk: ca.SX) -> ca.SX:
        """s = [drive, p, c(p)] of a scenario's base parameters with the design in place
        (and its designed parameters' offsets, `Layout.offsets`)."""
        n_p = self.layout.n_parameters
        p, drive = design_in_place(self.model, self.variables, u, Pk[:n_p],
                                   Pk[n_p:n_p + 3],
                                   Pk[n_p + 3:] if self.layout.offsets else None)
        return ca.vertcat(drive, p, self.model.derived_parameters(p))

    def _shared(self) -> None:
        """s and D of a scenario, and the design's curvature: D^T (the intervals' and the
        design level's d2L/dz2) D + d2(nu^T s)/du2."""
        u, Pk, s = self._s_symbols
        self.n_s = n_s = s.shape[0]
        Ds = ca.SX.sym("D", self.D_sparsity)
        H_zz = self.kernels["interval_hessian"].function.sparsity_out(2)
        Hs = ca.SX.sym("H", H_zz.unite(
            self.kernels["design_level_lagrangian"].function.sparsity_out(4)))
        nu = ca.SX.sym("nu", n_s)
        curvature = ca.hessian(ca.dot(nu, s), u)[0]
        D_ext = ca.diagcat(Ds, ca.SX.eye(EXTRAS))
        # u is each scenario's design vector u_k (the shared design and its recourse)
        self.kernels.update(
            design_shared=Kernel(ca.Function("design_shared", [u, Pk],
                                             [s, ca.jacobian(s, u)], ["u", "P_k"],
                                             ["s", "D"]), "scenarios"),
            design_hessian=Kernel(ca.Function(
                "design_hessian", [Hs, Ds, u, Pk, nu],
                [ca.triu(ca.mtimes([D_ext.T, Hs, D_ext])
                         + ca.diagcat(curvature, ca.SX(EXTRAS, EXTRAS)))]), "scenarios",
                hot=True))

    def _identities(self) -> dict[str, str]:
        """What determines each kernel's graph, for the compile cache's keys: this
        module's source (the recipes: which derivatives, contracted how) and the
        functions every kernel is derived from — the interval's rows and means, the design
        vector s(u, P_k) and the design-level function — serialised (a few hundredths of
        a second, against about 0.4 s for the derived kernels themselves)."""
        u, Pk, s = self._s_symbols
        sources = [Path(__file__).read_bytes(),
                   self.kernels["interval_values"].function.serialize().encode(),
                   ca.Function("design_vector", [u, Pk], [s]).serialize().encode(),
                   self.kernels["design_level"].function.serialize().encode()]
        digest = hashlib.sha256()
        for part in sources:
            digest.update(len(part).to_bytes(8, "little"))
            digest.update(part)
        return {name: digest.hexdigest() for name in self.kernels}

    # -- where the kernels' entries go -------------------------------------------------

    def _place(self) -> None:
        """Index maps: each kernel row's global row, each interval's unknowns' global
        columns, the design-level rows' global rows and the rows of g in the order the
        kernels and the design-level function produce them."""
        layout, mesh, ns = self.layout, self.mesh, self.ns
        N, K, d = mesh.intervals, layout.scenarios, mesh.degree
        points = mesh.points_per_interval
        per_scenario = self.lbg.size // K
        local_rows = []
        collocation = np.arange(d * ns)
        continuity = np.arange(ns)
        kernel_rows = np.empty((K, N, self.n_rows), dtype=int)
        design_rows: list[int] = []
        for block in self.blocks:
            if block.scope == "design":
                design_rows.extend(range(block.start, block.start + block.size))
        for i in range(N):
            row = [i * d * ns + collocation, N * d * ns + i * ns + continuity]
            row += [block.start + i * points + np.arange(points) for block in self.blocks
                    if block.scope == "point"]
            local_rows.append(np.concatenate(row))
        for k in range(K):
            kernel_rows[k] = np.asarray(local_rows) + k * per_scenario
        self.kernel_rows = kernel_rows.reshape(K * N, self.n_rows)
        self.design_rows = (np.asarray(design_rows, dtype=int)[None, :]
                            + per_scenario * np.arange(K)[:, None])   # (K, nF)
        nv = ns * points
        local_columns = np.empty((K, N, self.n_local), dtype=int)
        design_columns = np.empty((K, layout.n_design + EXTRAS), dtype=int)
        for k in range(K):
            base = layout.orbit(k).start
            for i in range(N):
                local_columns[k, i] = np.concatenate([
                    base + i * nv + np.arange(nv),
                    base + ((i + 1) % N) * nv + np.arange(ns)])
            design_columns[k] = np.r_[layout.design(k),
                                      np.arange(layout.extras(k).start,
                                                layout.extras(k).stop)]
        self.local_columns = local_columns.reshape(K * N, self.n_local)
        self.design_columns = design_columns
        self.interval_design_columns = np.repeat(design_columns, N, axis=0)
        order = np.concatenate([self.kernel_rows.ravel(), self.design_rows.ravel()])
        position = np.empty(order.size, dtype=int)
        position[order] = np.arange(order.size)
        self.g_order = position.tolist()
        self.tau = ca.DM(mesh.times.reshape(N, points).T)



class KernelGraph:
    """The MX graph of the NLP's values and derivatives from a set of the form's kernel
    functions (as built, or compiled copies): f, g, evaluate, grad_f, jac_g, hess_lag on
    the form's symbols x and P."""

    def __init__(self, form: KernelForm, functions: dict[str, ca.Function]):
        self.form = form
        layout, mesh = form.layout, form.mesh
        self._mapped = {}
        for name, kernel in form.kernels.items():
            function = functions[name]
            if kernel.over == "intervals":
                function = function.map(f"{name}_intervals", "serial", mesh.intervals,
                                        list(kernel.shared), list(kernel.summed))
                shared = [4, 5]   # every input is per scenario but the times and width
            else:
                shared = list(kernel.shared)
            self._mapped[name] = function.map(f"{name}_scenarios", "serial",
                                              layout.scenarios, shared, [])
        self._contractions: dict[str, ca.Function] = {}
        x, P = form.x, form.P
        self._inputs(x, P)
        self.f, self.g, self._outputs = self._values()

    # each Function built on first use: a graph serves either the values (the form's,
    # on the virtual machine) or the derivatives (the compiled graph's), rarely both

    @functools.cached_property
    def evaluate(self) -> ca.Function:
        return ca.Function(
            "design_evaluate", [self.form.x, self.form.P], self._outputs, ["x", "parameters"],
            ["objective", "mean_lift", "weight", "mean_power", "p", "drive", "g"])

    @functools.cached_property
    def _derivatives(self) -> tuple[ca.MX, ca.MX]:
        return self._first_derivatives()

    @functools.cached_property
    def grad_f(self) -> ca.Function:
        # IPOPT reads the gradient as a dense column
        return ca.Function("design_grad_f", [self.form.x, self.form.P],
                           [self.f, ca.densify(self._derivatives[1])], ["x", "p"],
                           ["f", "grad_f_x"])

    @functools.cached_property
    def jac_g(self) -> ca.Function:
        return ca.Function("design_jac_g", [self.form.x, self.form.P],
                           [self.g, self._derivatives[0]], ["x", "p"], ["g", "jac_g_x"])

    @functools.cached_property
    def hess_lag(self) -> ca.Function:
        lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", self.form.lbg.size)
        return ca.Function("design_hess_lag", [self.form.x, self.form.P, lam_f, lam_g],
                           [self._hessian(lam_f, lam_g)], ["x", "p", "lam_f", "lam_g"],
                           ["triu_hess_gamma_x_x"])

    def _contracted(self, A: ca.MX, block: ca.Sparsity) -> ca.MX:
        """[A_s D, A_e] of every scenario: derivatives in z = [s, e] (m x n_z blocks side by
        side, each with the sparsity `block`) turned into derivatives in y = [u, e]. The
        contraction is built for the blocks' sparsity, so that its result has no
        structural entries the expanded NLP would not have."""
        key = block.serialize()
        if key not in self._contractions:
            n_s, K = self.form.n_s, self.form.layout.scenarios
            As, Ds = ca.SX.sym("A", block), ca.SX.sym("D", self.form.D_sparsity)
            self._contractions[key] = ca.Function(
                "contract", [As, Ds], [ca.horzcat(ca.mtimes(As[:, :n_s], Ds), As[:, n_s:])]
            ).map("contract_scenarios", "serial", K, [], [])
        return self._contractions[key](A, self._D)

    # -- the MX graph ------------------------------------------------------------------

    def _inputs(self, x: ca.MX, P: ca.MX) -> None:
        form = self.form
        layout, mesh, ns = form.layout, form.mesh, form.ns
        K, N = layout.scenarios, mesh.intervals
        points = mesh.points_per_interval
        # every scenario's design vector u_k (n_design x K)
        u = ca.reshape(x[np.concatenate([layout.design(k) for k in range(K)]).tolist()],
                       layout.n_design, K)
        P_k = ca.reshape(P[:K * layout.scenario_parameters], layout.scenario_parameters, K)
        s, D = self._mapped["design_shared"](u, P_k)
        starts = (np.arange(N) * points).tolist()
        next_starts = starts[1:] + starts[:1]
        v, z_next = [], []
        for k in range(K):
            w = x[layout.orbit(k)]
            v.append(ca.reshape(w, ns * points, N))
            z_next.append(ca.reshape(w, ns, N * points)[:, next_starts])
        e = ca.horzcat(*(x[layout.extras(k)] for k in range(K)))
        self._u, self._P_k, self._scale = u, P_k, P[layout.scale_index]
        self._linear = P[layout.linear]
        self._args = [ca.horzcat(*v), ca.horzcat(*z_next), s, e, form.tau,
                      ca.DM(form.mesh.width)]
        self._D = D

    def _values(self) -> tuple[ca.MX, ca.MX, list[ca.MX]]:
        layout = self.form.layout
        mapped = self._mapped
        r, Q = mapped["interval_values"](*self._args)
        s, e = self._args[2], self._args[3]
        value, lift, weight, power, gF = mapped["design_level"](Q, s, e, self._P_k,
                                                                self._scale)
        g = ca.vertcat(ca.vec(r), ca.vec(gF))[self.form.g_order]
        objective = ca.sum2(value) / layout.scenarios
        # f from the means alone (IPOPT evaluates it on its own)
        means = mapped["interval_means"](*self._args)
        f = -ca.sum2(mapped["design_level"](means, s, e, self._P_k, self._scale)[0]) \
            / self._scale
        if layout.linear_objective:     # + c^T u / scale (`formulation.Layout`)
            f += ca.dot(self._linear, self.form.x[:layout.n_shared]) / self._scale
        n_p = layout.n_parameters
        return (f, g, [objective, lift, weight, power, s[3:3 + n_p, :], s[:3, :], g])

    def _first_derivatives(self) -> tuple[ca.MX, ca.MX]:
        """The Jacobian of g and the gradient of f."""
        form, mapped = self.form, self._mapped
        K, M = form.layout.scenarios, form.layout.scenarios * form.mesh.intervals
        nx, ng, nQ, nF = form.layout.size, form.lbg.size, form.nQ, form.nF
        J_local, J_design = mapped["interval_jacobian"](*self._args, self._D)
        Q, G = self._quadrature()
        s, e = self._args[2], self._args[3]
        df_dQ, df_dz, dg_dQ, dg_dz = mapped["design_level_jacobian"](Q, s, e, self._P_k,
                                                                     self._scale)
        kernel_sparsity = mapped["interval_jacobian"].sparsity_out
        J = scatter(J_local, _block(kernel_sparsity(0), M), form.kernel_rows,
                    form.local_columns, (ng, nx))
        J += scatter(J_design, _block(kernel_sparsity(1), M), form.kernel_rows,
                     form.interval_design_columns, (ng, nx))
        Q_rows = np.arange(K * nQ).reshape(K, nQ)
        if nF:
            F_rows = np.arange(K * nF).reshape(K, nF)
            dg_dQ_all = scatter(dg_dQ, _block(dg_dQ.sparsity(), K), F_rows, Q_rows,
                                (K * nF, K * nQ))
            dg_dy = self._contracted(dg_dz, _block(dg_dz.sparsity(), K))
            J_F = ca.mtimes(dg_dQ_all, G) + scatter(dg_dy, _block(dg_dy.sparsity(), K),
                                                    F_rows, form.design_columns, (K * nF, nx))
            place = scipy.sparse.csr_matrix(
                (np.ones(K * nF), (form.design_rows.ravel(), np.arange(K * nF))),
                shape=(ng, K * nF))
            J += ca.mtimes(sparse_dm(place), J_F)
        df_dy = self._contracted(df_dz, _block(df_dz.sparsity(), K))
        gradient = ca.mtimes(G.T, ca.vec(df_dQ.T) if nQ else ca.MX(0, 1)) + scatter(
            df_dy, _block(df_dy.sparsity(), K), np.zeros((K, 1), dtype=int),
            form.design_columns, (1, nx)).T
        if form.layout.linear_objective:
            n = form.layout.n_shared
            gradient += ca.vertcat(self._linear / self._scale, ca.MX(nx - n, 1))
        return J, gradient

    def _quadrature(self) -> tuple[ca.MX, ca.MX]:
        """The means Q (nQ x K) and G = dQ/dx (K nQ x nx): the intervals' contributions
        and the design's."""
        form, quadrature = self.form, self._mapped["interval_quadrature"]
        K, N, nQ = form.layout.scenarios, form.mesh.intervals, form.nQ
        Q, G_local, G_design = quadrature(*self._args)
        shape = (K * nQ, form.layout.size)
        if not nQ:
            return Q, ca.MX(*shape)
        Q_rows = np.arange(K * nQ).reshape(K, nQ)
        G = scatter(G_local, _block(quadrature.sparsity_out(1), K * N),
                    np.repeat(Q_rows, N, axis=0), form.local_columns, shape)
        G_y = self._contracted(G_design, _block(quadrature.sparsity_out(2), K))
        return Q, G + scatter(G_y, _block(G_y.sparsity(), K), Q_rows, form.design_columns,
                              shape)

    def _hessian(self, lam_f: ca.MX, lam_g: ca.MX) -> ca.MX:
        """The upper triangle of the Hessian of lam_f f + lam_g^T g (module docstring)."""
        form, mapped = self.form, self._mapped
        K, N = form.layout.scenarios, form.mesh.intervals
        nx, nQ = form.layout.size, form.nQ
        v, z_next, s, e, tau, width = self._args
        Q, G = self._quadrature()
        lam_kernel = ca.reshape(lam_g[form.kernel_rows.ravel().tolist()], form.n_rows, K * N)
        lam_F = ca.reshape(lam_g[form.design_rows.ravel().tolist()], form.nF, K)
        mu, dL_dz, H_QQ, H_Qz, H_zz_F = mapped["design_level_lagrangian"](
            Q, s, e, self._P_k, self._scale, lam_f, lam_F)
        H_local, H_mixed, H_zz, dl_dz = mapped["interval_hessian"](
            v, z_next, s, e, tau, width, self._D, lam_kernel, mu)
        nu = (dl_dz + dL_dz)[:form.n_s, :]
        H_design = mapped["design_hessian"](H_zz + H_zz_F, self._D, self._u, self._P_k, nu)
        sparsity = mapped["interval_hessian"].sparsity_out
        # with one interval the next start is the interval's own: hence the whole local
        # block, kept above the diagonal after placing
        H = scatter(H_local, _block(sparsity(0), K * N), form.local_columns,
                    form.local_columns, (nx, nx), "keep")
        H += scatter(H_mixed, _block(sparsity(1), K * N), form.local_columns,
                     form.interval_design_columns, (nx, nx), "fold")
        H += scatter(H_design, _block(H_design.sparsity(), K), form.design_columns,
                     form.design_columns, (nx, nx), "fold")
        if nQ:
            Q_rows = np.arange(K * nQ).reshape(K, nQ)
            H_Qy = self._contracted(H_Qz, _block(H_Qz.sparsity(), K))
            M = scatter(H_Qy, _block(H_Qy.sparsity(), K), Q_rows, form.design_columns,
                        (K * nQ, nx))
            X = ca.mtimes(G.T, M)
            H_QQ_all = scatter(H_QQ, _block(H_QQ.sparsity(), K), Q_rows, Q_rows,
                               (K * nQ, K * nQ))
            H += ca.triu(X + X.T + ca.mtimes([G.T, H_QQ_all, G]))
        return ca.triu(H)


def _block(sparsity: ca.Sparsity, count: int) -> ca.Sparsity:
    """The sparsity of the first of `count` equal blocks side by side."""
    columns = sparsity.size2() // count
    colind = sparsity.colind()[:columns + 1]
    return ca.Sparsity(sparsity.size1(), columns, colind, sparsity.row()[:colind[-1]])
