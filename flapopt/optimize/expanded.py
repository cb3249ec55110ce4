"""The design NLP as one graph: the orbit residual over the whole mesh and the model's
outputs mapped over every mesh point, expanded to SX by nlpsol (`expand: True`), so
CasADi differentiates the whole NLP at once. The design parameters couple every mesh
point through c(p(u)), so its Lagrangian Hessian is one large expression (2.5 M nodes for
the hover study) that takes seconds to build: IPOPT gets its derivatives from
`optimize.kernels` instead, and this form stays as their exact reference (tests) and as
the baseline of the benchmarks. Same variables, rows and layout (`optimize.formulation`).
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np

from flapopt.analysis.collocation import CollocationMesh
from flapopt.analysis.periodic import states_on_mesh
from flapopt.models import Model
from flapopt.optimize.constraints import (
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
from flapopt.optimize.kernels import flap_index, interval_rows


class ExpandedForm:
    """The design NLP of K scenarios as one MX graph, expanded by nlpsol (module
    docstring); the same attributes as `kernels.KernelForm`. `residual` is the orbit
    solver's (w, theta) -> collocation residual."""

    def __init__(self, model: Model, mesh: CollocationMesh,
                 variables: Sequence[DesignVariable], objective: Objective, limits: Limits,
                 providers: Sequence[ConstraintProvider], residual: ca.Function,
                 scenarios: int = 1, recourse: Sequence[int] = (), offsets: bool = False,
                 linear_objective: bool = False):
        interval_rows(model, mesh, limits, providers)   # the rows' scopes checked alike
        n_p = len(model.parameter_names)
        self.layout = layout = Layout(len(variables), 2 * model.n * mesh.size, n_p, scenarios,
                                      tuple(recourse), offsets, linear_objective)
        u = ca.MX.sym("u", layout.n_shared)
        P = ca.MX.sym("P", layout.parameter_size)
        parts, g, results = [u], [], []
        for k in range(scenarios):
            w, e = ca.MX.sym(f"w_{k}", layout.n_orbit), ca.MX.sym(f"e_{k}", EXTRAS)
            own = ca.MX.sym(f"r_{k}", len(layout.recourse))
            parts += [w, e, own]
            # scenario k's design vector: the shared entries and its own recourse
            shared, mine = iter(range(layout.n_shared)), iter(range(len(layout.recourse)))
            u_k = ca.vertcat(*(own[next(mine)] if j in layout.recourse else u[next(shared)]
                               for j in range(layout.n_design)))
            P_k = P[layout.parameters(k)]
            p, drive = design_in_place(model, variables, u_k, P_k[:n_p], P_k[n_p:n_p + 3],
                                       P_k[n_p + 3:] if offsets else None)
            derived = model.derived_parameters(p)
            size = mesh.size
            q, qd = states_on_mesh(model, w, drive[0], list(range(size)))
            voltage = drive[1] + drive[2] * ca.sin(2 * np.pi * ca.DM(mesh.times).T)
            Y = model.outputs_c.map(size)(q, qd, voltage, p, derived)
            outputs = {name: Y[i, :] for i, name in enumerate(model.output_names)}
            quadrature = mesh.collocation_columns.tolist()

            def mean(name: str, outputs=outputs, quadrature=quadrature) -> ca.MX | None:
                if name not in outputs:
                    return None
                return ca.mtimes(outputs[name][quadrature], ca.DM(mesh.weights))

            derived_of = lookup(model.derived_names, derived)
            drive_outputs = drive_outputs_of(model, drive, p)
            view = OrbitView(model.coordinates, q, outputs, derived_of, flap_index(model),
                             e[0], e[1], mean, drive_outputs)
            mean_lift = mean("lift") if "lift" in outputs else ca.MX(0)
            mean_power = source_power(
                mean("input_power") if "input_power" in outputs else ca.MX(1), drive_outputs)
            weight = derived_of("weight") if derived_of("weight") is not None else ca.MX(1)
            rows = [*provided_rows(view, limits, providers),
                    *drive_and_performance_rows(limits, drive,
                                                rating(model, limits, p, P_k[:n_p]),
                                                mean_lift, weight, mean_power)]
            if k == 0:
                unknowns = ca.vertcat(w, e)

                def orbit_free(r: Rows, x: ca.MX = unknowns) -> bool:
                    return not ca.depends_on(ca.MX(r.expression), x)

                self.blocks = blocks_of(rows, size, layout.n_orbit, orbit_free)
            g += [residual(w, ca.vertcat(drive, p)), *(ca.MX(r.expression) for r in rows)]
            results.append((objective_value(objective, mean_lift, weight, mean_power),
                            mean_lift, weight, mean_power, p, drive))
        self.groups, self.lbg, self.ubg = groups_of(self.blocks, scenarios)
        self.x, self.P = ca.vertcat(*parts), P
        value, lift, weight, power, p, drive = (ca.horzcat(*column)
                                               for column in zip(*results, strict=True))
        mean_value = ca.sum2(value) / scenarios
        self.g = ca.vertcat(*g)
        self.f = -ca.sum2(value) / P[layout.scale_index]
        if linear_objective:
            self.f += ca.dot(P[layout.linear], u) / P[layout.scale_index]
        self.evaluate = ca.Function(
            "design_evaluate", [self.x, P], [mean_value, lift, weight, power, p, drive, self.g],
            ["x", "parameters"],
            ["objective", "mean_lift", "weight", "mean_power", "p", "drive", "g"])
        self._expanded: tuple[ca.SX, ca.SX, ca.SX, ca.SX] | None = None

    def nlpsol_options(self, graph: ExpandedForm | None = None) -> dict:
        """nlpsol expands the graph and differentiates it itself."""
        return {"expand": True}

    def lagrangian_symbols(self) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
        """x, P, f, g of the NLP as SX expressions (built on first use)."""
        if self._expanded is None:
            expanded = ca.Function("design_fg", [self.x, self.P], [self.f, self.g]).expand()
            xs = ca.SX.sym("x", self.x.shape[0])
            ps = ca.SX.sym("P", self.P.shape[0])
            self._expanded = (xs, ps, *expanded(xs, ps))
        return self._expanded
