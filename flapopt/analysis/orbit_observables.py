"""What a measurement observes of a periodic orbit, with its exact gradient with respect to
the parameter vector p, by the adjoint of the collocation equations.

The observables are those of `orbit_report` on the collocation quadrature: the first-
harmonic amplitude |c_1| of a coordinate, c_1 = 2 sum_j w_j y(tau_j) e^(-2 pi i tau_j);
the relative phase angle(c_1,phi) - angle(-c_1,psi) (the dissertation's convention); the
mean of an output (e.g. lift), sum_j w_j y(tau_j).

With the orbit's unknowns w solving r(w, theta) = 0 (theta = [f, V_DC, V_AC, p]), an
observable y(w, theta) has dy/dp = dy/dp|_w - lambda^T dr/dp with J^T lambda = (dy/dw)^T,
J = dr/dw the converged (sparse) Jacobian: one linear solve per observable (adjoint),
whatever the number of parameters."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from flapopt.analysis.observables import Observation
from flapopt.analysis.periodic import PeriodicOrbit, PeriodicOrbitSolver, states_on_mesh


class OrbitObservables:
    """The orbit observables of one orbit solver (model and mesh), built once."""

    def __init__(self, solver: PeriodicOrbitSolver):
        self.solver = solver
        model, mesh = solver.model, solver.mesh
        w = ca.SX.sym("w", solver.size)
        theta = ca.SX.sym("theta", 3 + len(model.parameter_names))
        frequency, dc, ac, p = theta[0], theta[1], theta[2], theta[3:]
        columns = mesh.collocation_columns.tolist()
        tau = ca.DM(mesh.times[columns]).T
        q, qd = states_on_mesh(model, w, frequency, columns)
        voltage = dc + ac * ca.sin(2 * math.pi * tau)
        outputs = model.outputs_c.map(len(columns))(q, qd, voltage, p,
                                                    model.derived_parameters(p))
        weights = ca.DM(mesh.weights)
        cosine, sine = ca.cos(2 * math.pi * tau).T, ca.sin(2 * math.pi * tau).T
        values, self.names = [], []
        for i, name in enumerate(model.output_names):
            y = outputs[i, :]
            values.append(ca.mtimes(y, weights))
            self.names.append(f"mean:{name}")
            if name in model.coordinates:
                re = 2 * ca.mtimes(y, weights * cosine)
                im = -2 * ca.mtimes(y, weights * sine)
                values.append(ca.sqrt(re**2 + im**2))
                self.names.append(f"amplitude:{name}")
                values += [re, im]
                self.names += [f"re:{name}", f"im:{name}"]
        if "phi" in model.coordinates and "psi" in model.coordinates:
            re_phi, im_phi = values[self.names.index("re:phi")], values[self.names.index("im:phi")]
            re_psi, im_psi = values[self.names.index("re:psi")], values[self.names.index("im:psi")]
            # angle(c_phi) - angle(-c_psi) = angle(c_phi conj(-c_psi)), in (-pi, pi]
            values.append(ca.atan2(im_phi * (-re_psi) - re_phi * (-im_psi),
                                   re_phi * (-re_psi) + im_phi * (-im_psi)))
            self.names.append("phase")
        quantities = ca.vertcat(*values)
        residual = solver.residual(w, theta)
        self._evaluate = ca.Function("orbit_observables", [w, theta], [
            quantities, ca.jacobian(quantities, w), ca.jacobian(quantities, theta)])
        self._residual_theta = ca.Function("orbit_residual_theta", [w, theta],
                                           [ca.jacobian(residual, theta)])

    def observe(self, orbit: PeriodicOrbit, name: str) -> Observation:
        """An observable by name ('amplitude:phi', 'phase', 'mean:lift') at a converged
        orbit, with its gradient with respect to p."""
        if name not in self.names:
            raise KeyError(f"no orbit observable {name!r}; the model has {self.names}")
        k = self.names.index(name)
        theta = orbit.drive.theta(orbit.p)
        values, d_w, d_theta = self._evaluate(orbit.z, theta)
        J, _ = self.solver.jacobians(orbit)
        row = np.asarray(d_w[k, :].full(), dtype=float).ravel()
        adjoint = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(J.T)).solve(row)
        r_theta = self._residual_theta(orbit.z, theta)
        r_theta = scipy.sparse.csc_matrix(r_theta.tocsc()) if hasattr(r_theta, "tocsc") \
            else np.asarray(r_theta)
        gradient = np.asarray(d_theta[k, :].full(), dtype=float).ravel() - r_theta.T @ adjoint
        return Observation(float(values[k]), np.asarray(gradient, dtype=float).ravel()[3:])
