"""What a measurement or a study observes of a periodic orbit, with its exact gradient
with respect to the drive and the parameter vector p, by the implicit function theorem on
the collocation equations (`analysis.implicit`).

The observables are those of `orbit_report`, on the same samples:
- on the collocation quadrature: `mean:<output>` = sum_j w_j y(tau_j); the first-harmonic
  amplitude `amplitude:<coordinate>` = |c_1|, c_1 = 2 sum_j w_j y(tau_j) e^(-2 pi i tau_j);
  the relative `phase` angle(c_1,phi) - angle(-c_1,psi) (the dissertation's convention);
- on the dense samples of the collocation polynomials (8 per piece): `pp:<output>` the
  peak-to-peak max - min, `peak:<output>` the maximum and `peak_abs:<output>` the largest
  |y|. An extreme is differentiated at the sample where it is attained (the derivative
  of the sampled extreme, exact wherever the extreme sample does not switch);
- `derived:<name>`, a derived quantity of p (e.g. `derived:weight`);
- `drive:<name>`, a drive output of the model (`Model.drive_outputs`, e.g. a piezo
  layer's field at the peak of the drive), a function of the drive and p.

With the orbit's unknowns w solving r(w, theta) = 0 (theta = [f, V_DC, V_AC, p]), all
requested observables of an orbit share one factorisation of the converged Jacobian.

The output catalogue (`flapopt.outputs`) names, for each reported quantity, the
observable it is (`Output.computed`); `observe_quantities` evaluates the catalogue's
quantities of a model with their gradients, with its two combinations: `lift_to_weight`
(mean lift over the derived weight, by the quotient rule) and `largest_bending` (the
peak bending ratio of the hinge attaining the largest)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from flapopt.analysis.implicit import implicit_gradients
from flapopt.analysis.observables import Observation
from flapopt.analysis.periodic import PeriodicOrbit, PeriodicOrbitSolver, states_on_mesh
from flapopt.outputs import Quantity, lift_to_weight

#: dense samples per collocation piece, as `orbit_report.orbit_samples`
DENSE_PER_INTERVAL = 8
EXTREMES = ("pp", "peak", "peak_abs")


class OrbitObservables:
    """The orbit observables of one orbit solver (model and mesh), built once."""

    def __init__(self, solver: PeriodicOrbitSolver):
        self.solver = solver
        model = solver.model
        w = ca.SX.sym("w", solver.size)
        theta = ca.SX.sym("theta", 3 + len(model.parameter_names))
        quantities, self._smooth = self._quadrature_observables(w, theta)
        self._evaluate = ca.Function("orbit_observables", [w, theta], [
            quantities, ca.jacobian(quantities, w), ca.jacobian(quantities, theta)])
        dense = self._dense_outputs(w, theta)
        selection = ca.SX.sym("selection", *dense.shape)
        selected = ca.sum1(ca.sum2(selection * dense))
        self._dense = ca.Function("orbit_dense_outputs", [w, theta], [dense])
        self._selected = ca.Function("orbit_selected", [w, theta, selection], [
            selected, ca.jacobian(selected, w), ca.jacobian(selected, theta)])
        residual = solver.residual(w, theta)
        self._residual_theta = ca.Function("orbit_residual_theta", [w, theta],
                                           [ca.jacobian(residual, theta)])
        self.names = self._smooth + [f"{kind}:{name}" for name in model.output_names
                                     for kind in EXTREMES]

    def _quadrature_observables(self, w: ca.SX, theta: ca.SX) -> tuple[ca.SX, list[str]]:
        model, mesh = self.solver.model, self.solver.mesh
        frequency, dc, ac, p = theta[0], theta[1], theta[2], theta[3:]
        columns = mesh.collocation_columns.tolist()
        tau = ca.DM(mesh.times[columns]).T
        q, qd = states_on_mesh(model, w, frequency, columns)
        voltage = dc + ac * ca.sin(2 * math.pi * tau)
        outputs = model.outputs_c.map(len(columns))(q, qd, voltage, p,
                                                    model.derived_parameters(p))
        weights = ca.DM(mesh.weights)
        cosine, sine = ca.cos(2 * math.pi * tau).T, ca.sin(2 * math.pi * tau).T
        values, names = [], []
        for i, name in enumerate(model.output_names):
            y = outputs[i, :]
            values.append(ca.mtimes(y, weights))
            names.append(f"mean:{name}")
            if name in model.coordinates:
                re = 2 * ca.mtimes(y, weights * cosine)
                im = -2 * ca.mtimes(y, weights * sine)
                values.append(ca.sqrt(re**2 + im**2))
                names.append(f"amplitude:{name}")
                values += [re, im]
                names += [f"re:{name}", f"im:{name}"]
        if "phi" in model.coordinates and "psi" in model.coordinates:
            re_phi, im_phi = values[names.index("re:phi")], values[names.index("im:phi")]
            re_psi, im_psi = values[names.index("re:psi")], values[names.index("im:psi")]
            # angle(c_phi) - angle(-c_psi) = angle(c_phi conj(-c_psi)), in (-pi, pi]
            values.append(ca.atan2(im_phi * (-re_psi) - re_phi * (-im_psi),
                                   re_phi * (-re_psi) + im_phi * (-im_psi)))
            names.append("phase")
        derived = model.derived_parameters(p)
        for i, name in enumerate(model.derived_names):
            values.append(derived[i])
            names.append(f"derived:{name}")
        if model.drive_outputs is not None:
            drive_values = model.drive_outputs(theta[:3], p)
            for i, name in enumerate(model.drive_output_names):
                values.append(drive_values[i])
                names.append(f"drive:{name}")
        return ca.vertcat(*values), names

    def _dense_outputs(self, w: ca.SX, theta: ca.SX) -> ca.SX:
        """Every output (rows) at the dense samples (columns)."""
        model, mesh = self.solver.model, self.solver.mesh
        n = model.n
        frequency, dc, ac, p = theta[0], theta[1], theta[2], theta[3:]
        q_all, qd_all = states_on_mesh(model, w, frequency, list(range(mesh.size)))
        interpolation = ca.sparsify(ca.DM(mesh.interpolation_matrix(DENSE_PER_INTERVAL).T))
        states = ca.mtimes(ca.vertcat(q_all, qd_all), interpolation)
        tau = ca.DM(mesh.sample_times(DENSE_PER_INTERVAL)).T
        voltage = dc + ac * ca.sin(2 * math.pi * tau)
        return model.outputs_c.map(tau.shape[1])(states[:n, :], states[n:, :], voltage, p,
                                                 model.derived_parameters(p))

    def observe_many(self, orbit: PeriodicOrbit, names: list[str]) -> dict[str, Observation]:
        """Observables by name at a converged orbit, each with its gradient with respect
        to theta = [f, V_DC, V_AC, p] (one factorisation for all)."""
        unknown = [name for name in names if name not in self.names]
        if unknown:
            raise KeyError(f"no orbit observable {unknown[0]!r}; the model has {self.names}")
        theta = orbit.drive.theta(orbit.p)
        values, rows_w, rows_theta = [], [], []
        smooth = [name for name in names if name in self._smooth]
        if smooth:
            q, q_w, q_theta = self._evaluate(orbit.z, theta)
            index = [self._smooth.index(name) for name in smooth]
            values += [float(q[k]) for k in index]
            rows_w.append(np.asarray(q_w[index, :].full()))
            rows_theta.append(np.asarray(q_theta[index, :].full()))
        extremes = [name for name in names if name not in self._smooth]
        if extremes:
            dense = np.asarray(self._dense(orbit.z, theta).full())
            for name in extremes:
                value, y_w, y_theta = self._selected(orbit.z, theta,
                                                     self._selection(dense, name))
                values.append(float(value))
                rows_w.append(np.asarray(y_w.full()))
                rows_theta.append(np.asarray(y_theta.full()))
        J, _ = self.solver.jacobians(orbit)
        residual_theta = self._residual_theta(orbit.z, theta).sparse()
        gradients = implicit_gradients(J, residual_theta, np.vstack(rows_w),
                                       np.vstack(rows_theta))
        order = smooth + extremes
        return {name: Observation(values[order.index(name)], gradients[order.index(name)])
                for name in names}

    def _selection(self, dense: np.ndarray, name: str) -> np.ndarray:
        """The weights on the dense outputs whose sum is the extreme `name`."""
        kind, output = name.split(":", 1)
        row = self.solver.model.output_names.index(output)
        values = dense[row]
        weights = np.zeros_like(dense)
        if kind == "pp":
            weights[row, int(np.argmax(values))] += 1.0
            weights[row, int(np.argmin(values))] -= 1.0
        elif kind == "peak":
            weights[row, int(np.argmax(values))] = 1.0
        else:
            k = int(np.argmax(np.abs(values)))
            weights[row, k] = math.copysign(1.0, values[k])
        return weights

    def observe_quantities(self, orbit: PeriodicOrbit, quantities: list[Quantity]
                           ) -> dict[str, Observation]:
        """The catalogue's quantities that have exact sensitivities (`Quantity.exact`), SI,
        by key, each with its gradient with respect to theta (one factorisation for all)."""
        exact = [q for q in quantities if q.exact]
        hinges = sorted(name for name in self.names if name.startswith("peak_abs:")
                        and name.endswith(".bending_ratio"))
        combined = {"lift_to_weight": ["mean:lift", "derived:weight"],
                    "largest_bending": hinges}
        names = sorted({name for q in exact for name in combined.get(q.observable,
                                                                     [q.observable])})
        observed = self.observe_many(orbit, names)
        found = {}
        for q in exact:
            if q.observable == "lift_to_weight":
                found[q.key] = lift_to_weight_observation(observed["mean:lift"],
                                                          observed["derived:weight"])
            elif q.observable == "largest_bending":
                found[q.key] = observed[max(hinges, key=lambda o: observed[o].value)]
            else:
                found[q.key] = observed[q.observable]
        return found

    def observe(self, orbit: PeriodicOrbit, name: str) -> Observation:
        """An observable by name ('amplitude:phi', 'phase', 'mean:lift') at a converged
        orbit, with its gradient with respect to p."""
        observed = self.observe_many(orbit, [name])[name]
        return Observation(observed.value, observed.gradient[3:])


def lift_to_weight_observation(lift: Observation, weight: Observation) -> Observation:
    """L-bar / (m g) and its gradient (the quotient rule) from the mean lift's and the
    weight's observations."""
    return Observation(lift_to_weight(lift.value, weight.value),
                       (lift.gradient * weight.value - lift.value * weight.gradient)
                       / weight.value**2)
