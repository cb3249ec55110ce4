"""The scenario NLP in the reduced space: each scenario's orbit eliminated by Newton's
method, IPOPT left with the design u and the flap bounds e_k and the limit rows alone.

With K scenarios sharing the design, the full-space KKT matrix is K banded blocks (each
scenario's orbit, cyclic through the periodicity) bordered by the design's dense columns;
MUMPS factorises it slowly (16 scenarios: 61 k rows, 6.4 M factor entries, three trial
factorisations an iteration, about a second each on two cores). Here the orbit equations
r_k(w_k, u) = 0 define w_k(u) (`PeriodicOrbitSolver.solve`, warm-started with the
implicit-function-theorem predictor), and with y = [u, e_1 .. e_K] and the limit rows
g(y, w(y)) everything IPOPT needs follows exactly from the full NLP's derivatives (the
kernel form's, compiled when ready):

    dw_k/du = -(dr_k/dw_k)^-1 dr_k/du                     (one factorisation a scenario)
    J_red = g_y + g_w dw/dy,   grad f_red = f_y + (dw/dy)^T f_w,
    H_red = Z^T H(sigma, [mu; lam]) Z,  Z = [I; dw/dy],
    (dr_k/dw_k)^T mu_k = -(sigma f_w + g_w^T lam)_k       (the orbit rows' multipliers),

H the Hessian of the full Lagrangian: the reduced Hessian of sigma f + lam^T g is exact.
IPOPT's KKT matrix is then the limit rows against 24 + 2K columns, which factorises at
once; the cost moves to K Newton solves per trial point, linear in K.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import casadi as ca
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from flapopt import interrupts
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.optimize.formulation import EXTRAS
from flapopt.optimize.ipopt import OPTIONS
from flapopt.optimize.kernels import KernelForm
from flapopt.optimize.solve_limits import SolveDeadline, SolveLimits, stopped_by


class _Point:
    """The full-space state at one y: the orbits, and once asked for, the derivatives."""

    def __init__(self, y: np.ndarray, x: np.ndarray | None):
        self.y, self.x = y.copy(), x
        self.jacobian: np.ndarray | None = None     # the full Jacobian's nonzeros
        self.gradient: np.ndarray | None = None
        self.factors: list = []
        self.dw_du: list[np.ndarray] = []
        self.values: tuple[float, np.ndarray] | None = None   # the mean objective, g


class _Evaluation:
    """A Function evaluated into NumPy arrays through CasADi's buffers (no DM in
    between): the nonzeros of each output."""

    def __init__(self, function: ca.Function):
        self.function = function
        self._buffer, self._run = function.buffer()
        self.outputs = [np.zeros(function.nnz_out(i)) for i in range(function.n_out())]
        for i, out in enumerate(self.outputs):
            self._buffer.set_res(i, memoryview(out))

    def __call__(self, *args: np.ndarray) -> list[np.ndarray]:
        inputs = [np.ascontiguousarray(np.atleast_1d(np.asarray(a, dtype=float)).ravel())
                  for a in args]
        for i, a in enumerate(inputs):
            self._buffer.set_arg(i, memoryview(a))
        self._run()
        return self.outputs


def _pattern(sparsity: ca.Sparsity) -> scipy.sparse.csc_matrix:
    """A SciPy matrix of the sparsity whose entries are 1 + the index of each nonzero."""
    return scipy.sparse.csc_matrix(
        (np.arange(1, sparsity.nnz() + 1, dtype=float), np.asarray(sparsity.row()),
         np.asarray(sparsity.colind())), shape=sparsity.shape)


class _Block:
    """A fixed block of a sparse matrix of fixed sparsity, gathered from its nonzeros."""

    def __init__(self, pattern: scipy.sparse.csc_matrix, rows: np.ndarray,
                 columns: np.ndarray):
        block = pattern[rows][:, columns].tocsc()
        block.sort_indices()
        self._gather = block.data.astype(np.int64) - 1
        self._template = block

    def __call__(self, nonzeros: np.ndarray) -> scipy.sparse.csc_matrix:
        block = self._template.copy()
        block.data = nonzeros[self._gather]
        return block


class ReducedSpace:
    """The reduced-space NLP of a scenario form and its orbit solver."""

    def __init__(self, form: KernelForm, solver: PeriodicOrbitSolver, variables: list,
                 derivatives):
        self.form, self.solver, self.variables = form, solver, variables
        layout = self.layout = form.layout
        #: the full NLP's derivative Functions (grad_f, jac_g, hess_lag): a form or graph
        self.derivatives_of = derivatives
        self._derivatives = (derivatives.grad_f, derivatives.jac_g, derivatives.hess_lag)
        K, nd = layout.scenarios, layout.n_design
        per_scenario = form.lbg.size // K
        orbit = next(g for g in form.groups if g.name == "orbit" and g.scenario == 0)
        self.orbit_rows = [np.arange(k * per_scenario + orbit.start,
                                     k * per_scenario + orbit.stop) for k in range(K)]
        is_orbit = np.zeros(form.lbg.size, dtype=bool)
        for rows in self.orbit_rows:
            is_orbit[rows] = True
        self.limit_rows = np.flatnonzero(~is_orbit)
        self.limit_scenario = self.limit_rows // per_scenario
        self.w = [np.arange(layout.orbit(k).start, layout.orbit(k).stop) for k in range(K)]
        self.e = [np.arange(layout.extras(k).start, layout.extras(k).stop) for k in range(K)]
        self.n_y = nd + EXTRAS * K
        # y = [u, e_1 .. e_K] in x
        self.y_in_x = np.concatenate([np.arange(nd), *self.e])
        rows, cols = [], []
        for i, k in enumerate(self.limit_scenario):
            rows += [i] * (nd + EXTRAS)
            cols += [*range(nd), *(nd + EXTRAS * k + np.arange(EXTRAS))]
        self.jacobian_sparsity = ca.Sparsity.triplet(self.limit_rows.size, self.n_y, rows,
                                                     cols)
        # the sparsity's nonzeros (CSC) in the row-by-row values of `jacobian`
        r, c = (np.asarray(a) for a in self.jacobian_sparsity.get_triplet())
        self.jacobian_order = r * (nd + EXTRAS) + np.where(c < nd, c, nd + (c - nd) % EXTRAS)
        grad_f, jac_g, hess_lag = (_Evaluation(f) for f in self._derivatives)
        self._grad_f, self._jac_g, self._hess_lag = grad_f, jac_g, hess_lag
        J = _pattern(jac_g.function.sparsity_out(1))
        u = np.arange(nd)
        mine = [self.limit_rows[self.limit_scenario == k] for k in range(K)]
        self._scenario_rows = [np.flatnonzero(self.limit_scenario == k) for k in range(K)]
        self._blocks = {
            "r_w": [_Block(J, self.orbit_rows[k], self.w[k]) for k in range(K)],
            "r_u": [_Block(J, self.orbit_rows[k], u) for k in range(K)],
            "g_u": _Block(J, self.limit_rows, u),
            "g_w": [_Block(J, mine[k], self.w[k]) for k in range(K)],
            "g_e": [_Block(J, mine[k], self.e[k]) for k in range(K)]}
        triu = hess_lag.function.sparsity_out(0)
        self._hessian_pattern = (np.asarray(triu.row()), np.asarray(triu.colind()),
                                 triu.shape)
        self._parameters = np.zeros(layout.parameter_size)
        self._point: _Point | None = None
        self._good: _Point | None = None
        self.newton_solves = 0

    # -- the full space at y ----------------------------------------------------------

    def _x(self, y: np.ndarray) -> np.ndarray | None:
        """The full decision vector at y: every scenario's orbit by Newton (None if one
        does not converge)."""
        layout, nd = self.layout, self.layout.n_design
        x = np.zeros(layout.size)
        x[self.y_in_x] = y
        good = self._good
        for k in range(layout.scenarios):
            drive, p = self._scenario(y[:nd], k)
            guess = good.x[self.w[k]] if good is not None else self._start_w[k]
            if good is not None and good.dw_du:
                guess = guess + good.dw_du[k] @ (y[:nd] - good.y[:nd])
            orbit = self.solver.solve(drive, p, guess)
            self.newton_solves += 1
            if not orbit.converged:
                return None
            x[self.w[k]] = orbit.z
        return x

    def _scenario(self, u: np.ndarray, k: int) -> tuple[Drive, np.ndarray]:
        """The drive and parameters of scenario k at the design u."""
        layout = self.layout
        s = np.asarray(self.form.kernels["design_shared"].function(
            u, self._parameters[layout.parameters(k)])[0]).ravel()
        n_p = layout.n_parameters
        return Drive(float(s[0]), float(s[1]), float(s[2])), s[3:3 + n_p]

    def _at(self, y: np.ndarray) -> _Point:
        if self._point is None or not np.array_equal(self._point.y, y):
            self._point = _Point(y, self._x(y))
        return self._point

    def _derived(self, point: _Point) -> _Point:
        """The full Jacobian and gradient at a point, the orbit blocks factorised and
        dw/du (the point becomes the next solves' warm start)."""
        if point.jacobian is None:
            P, blocks = self._parameters, self._blocks
            point.jacobian = self._jac_g(point.x, P)[1].copy()
            point.gradient = self._grad_f(point.x, P)[1].copy()
            for k in range(self.layout.scenarios):
                lu = scipy.sparse.linalg.splu(blocks["r_w"][k](point.jacobian))
                point.factors.append(lu)
                point.dw_du.append(-lu.solve(blocks["r_u"][k](point.jacobian).toarray()))
            self._good = point
        return point

    # -- what IPOPT asks for ----------------------------------------------------------

    def _values(self, y: np.ndarray) -> tuple[float, np.ndarray]:
        """The mean objective and g at y (NaN where an orbit does not converge: IPOPT then
        shortens its step), evaluated once a point."""
        point = self._at(y)
        if point.values is None:
            if point.x is None:
                point.values = (float("nan"), np.full(self.form.lbg.size, np.nan))
            else:
                out = self.derivatives_of.evaluate(point.x, self._parameters)
                point.values = (float(out[0]), np.asarray(out[6]).ravel())
        return point.values

    def objective(self, y: np.ndarray) -> float:
        """f = -(the sum of the scenarios' objectives) / scale."""
        return -self.layout.scenarios * self._values(y)[0] / self._parameters[-1]

    def constraints(self, y: np.ndarray) -> np.ndarray:
        return self._values(y)[1][self.limit_rows]

    def gradient(self, y: np.ndarray) -> np.ndarray:
        point = self._derived(self._at(y))
        nd, g = self.layout.n_design, point.gradient
        reduced = g[self.y_in_x].copy()
        for k in range(self.layout.scenarios):
            reduced[:nd] += point.dw_du[k].T @ g[self.w[k]]
        return reduced

    def jacobian(self, y: np.ndarray) -> np.ndarray:
        """The nonzeros of J_red in the order of `jacobian_sparsity` (row by row: the
        design's columns, then the scenario's flap bounds)."""
        point = self._derived(self._at(y))
        J, blocks, nd = point.jacobian, self._blocks, self.layout.n_design
        values = np.empty((self.limit_rows.size, nd + EXTRAS))
        values[:, :nd] = blocks["g_u"](J).toarray()
        for k, rows in enumerate(self._scenario_rows):
            values[rows, :nd] += blocks["g_w"][k](J) @ point.dw_du[k]
            values[rows, nd:] = blocks["g_e"][k](J).toarray()
        return values

    def hessian(self, y: np.ndarray, sigma: float, lam: np.ndarray) -> np.ndarray:
        """The reduced Hessian of sigma f + lam^T g (dense, n_y x n_y)."""
        point = self._derived(self._at(y))
        layout, nd, blocks = self.layout, self.layout.n_design, self._blocks
        full = np.zeros(self.form.lbg.size)
        full[self.limit_rows] = lam
        for k, rows in enumerate(self._scenario_rows):
            rhs = sigma * point.gradient[self.w[k]] + blocks["g_w"][k](point.jacobian).T \
                @ lam[rows]
            full[self.orbit_rows[k]] = -point.factors[k].solve(rhs, trans="T")
        row, colind, shape = self._hessian_pattern
        triu = scipy.sparse.csc_matrix(
            (self._hess_lag(point.x, self._parameters, sigma, full)[0], row, colind),
            shape=shape)
        H = (triu + triu.T - scipy.sparse.diags(triu.diagonal())).tocsr()
        Z = np.zeros((layout.size, self.n_y))
        Z[self.y_in_x, np.arange(self.n_y)] = 1.0
        for k in range(layout.scenarios):
            Z[self.w[k], :nd] = point.dw_du[k]
        return Z.T @ (H @ Z)

    # -- solving ----------------------------------------------------------------------

    def solve(self, y0: np.ndarray, zs: Sequence[np.ndarray], parameters: np.ndarray,
              lbg: np.ndarray, ubg: np.ndarray, limits: SolveLimits | None = None,
              options: dict | None = None) -> tuple[dict, dict, str | None, float]:
        """IPOPT on the reduced NLP from y0, the orbits warm-started from zs; the full x
        at the solution, IPOPT's statistics, which limit stopped it and the wall time."""
        self._parameters = np.asarray(parameters, dtype=float)
        self._start_w = [np.asarray(z, dtype=float) for z in zs]
        self._point = self._good = None
        limits = limits or SolveLimits()
        deadline = SolveDeadline(self.n_y, self.limit_rows.size, 0)
        nlp = _reduced_nlpsol(self, {**OPTIONS, **(options or {}),
                                     "iteration_callback": deadline,
                                     **({"ipopt.max_iter": limits.iterations}
                                        if limits.iterations else {})})
        lbx, ubx = np.full(self.n_y, -np.inf), np.full(self.n_y, np.inf)
        for k, v in enumerate(self.variables):
            lbx[k], ubx[k] = v.nlp_bounds
        start = time.perf_counter()
        deadline.start(limits.seconds)
        result = nlp(x0=y0, lbx=lbx, ubx=ubx, lbg=lbg[self.limit_rows],
                     ubg=ubg[self.limit_rows])
        interrupts.check()
        wall = time.perf_counter() - start
        stats = dict(nlp.stats())
        stop = stopped_by(stats, deadline)
        y = np.asarray(result["x"]).ravel()
        point = self._at(y)
        x = point.x if point.x is not None else np.full(self.layout.size, np.nan)
        lam_g = np.zeros(self.form.lbg.size)
        lam_g[self.limit_rows] = np.asarray(result["lam_g"]).ravel()
        return {"x": x, "lam_g": lam_g}, stats, stop, wall


class _Callback(ca.Callback):
    """A numerical function of the reduced NLP for nlpsol."""

    def __init__(self, name: str, inputs: list[ca.Sparsity], outputs: list[ca.Sparsity],
                 evaluate, names: tuple[list[str], list[str]],
                 jacobian: ca.Function | None = None):
        ca.Callback.__init__(self)
        self._inputs, self._outputs, self._evaluate = inputs, outputs, evaluate
        self._names, self._jacobian = names, jacobian
        self.construct(name, {})

    def has_jacobian(self) -> bool:
        return self._jacobian is not None

    def get_jacobian(self, name, inames, onames, opts) -> ca.Function:
        """(x, p, out) -> d out/dx, d out/dp from the Jacobian callback (nlpsol asks for
        it once, for the final multipliers)."""
        x, p = ca.MX.sym("x", self._inputs[0]), ca.MX.sym("p", self._inputs[1])
        out = ca.MX.sym("out", self._outputs[0])
        d_dx = self._jacobian(x, p)[1]
        d_dx = d_dx if d_dx.shape[0] == out.shape[0] else d_dx.T
        return ca.Function(name, [x, p, out], [d_dx, ca.MX(out.shape[0], 0)], inames,
                           onames, opts)

    def get_n_in(self) -> int:
        return len(self._inputs)

    def get_n_out(self) -> int:
        return len(self._outputs)

    def get_name_in(self, i: int) -> str:
        return self._names[0][i]

    def get_name_out(self, i: int) -> str:
        return self._names[1][i]

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return self._inputs[i]

    def get_sparsity_out(self, i: int) -> ca.Sparsity:
        return self._outputs[i]

    def has_eval_buffer(self) -> bool:
        return True

    def eval_buffer(self, arg: list, res: list) -> int:
        """Read the inputs' nonzeros and write each output's (NumPy, no DM between)."""
        inputs = [np.zeros(0) if a is None else np.frombuffer(a, dtype=float) for a in arg]
        for out, values in zip(res, self._evaluate(*inputs), strict=True):
            if out is not None and len(out):
                np.frombuffer(out, dtype=float)[:] = values
        return 0


def _reduced_nlpsol(space: ReducedSpace, options: dict) -> ca.Function:
    """nlpsol on the reduced NLP's callbacks (which `space` keeps alive)."""
    n, m = space.n_y, space.limit_rows.size
    dense = ca.Sparsity.dense
    empty = ca.Sparsity.dense(0, 1)
    triu = ca.Sparsity.upper(n)

    def f(y, p):
        return [space.objective(y)]

    def g(y, p):
        return [space.constraints(y)]

    def grad_f(y, p):
        return [space.objective(y), space.gradient(y)]

    def jac_g(y, p):
        return [space.constraints(y), space.jacobian(y).ravel()[space.jacobian_order]]

    def hess(y, p, sigma, lam):
        H = space.hessian(y.copy(), float(sigma[0]), lam.copy())
        # the upper triangle column by column: H[i, j], i <= j, = H[j, i] row by row
        return [(0.5 * (H + H.T))[np.tril_indices(n)]]

    gradient = _Callback("reduced_grad_f", [dense(n, 1), empty], [dense(1, 1), dense(n, 1)],
                         grad_f, (["x", "p"], ["f", "grad_f_x"]))
    jacobian = _Callback("reduced_jac_g", [dense(n, 1), empty],
                         [dense(m, 1), space.jacobian_sparsity], jac_g,
                         (["x", "p"], ["g", "jac_g_x"]))
    hessian = _Callback("reduced_hess_lag", [dense(n, 1), empty, dense(1, 1), dense(m, 1)],
                        [triu], hess, (["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]))
    objective = _Callback("reduced_f", [dense(n, 1), empty], [dense(1, 1)], f,
                          (["x", "p"], ["f"]), gradient)
    constraints = _Callback("reduced_g", [dense(n, 1), empty], [dense(m, 1)], g,
                            (["x", "p"], ["g"]), jacobian)
    space.callbacks = (objective, constraints, gradient, jacobian, hessian)
    y = ca.MX.sym("y", n)
    p = ca.MX.sym("p", 0)
    return ca.nlpsol("reduced_scenarios", "ipopt",
                     {"x": y, "p": p, "f": objective(y, p), "g": constraints(y, p)},
                     {**options, "grad_f": gradient, "jac_g": jacobian, "hess_lag": hessian})
