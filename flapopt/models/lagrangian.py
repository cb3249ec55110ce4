"""Equations of motion from energies: Lagrange's equations by automatic differentiation.

A model declares generalised coordinates q, the kinetic energy T(q, q'), the potential
energy U(q) and the generalised forces Q(q, q', V) of its virtual work, all as CasADi SX
expressions of q, q', the drive voltage V and a parameter vector p. From these

    d/dt (dT/dq') - dT/dq + dU/dq = Q
    M(q) q'' = Q - dU/dq + dT/dq - (d/dq (dT/dq')) q'

is built once as CasADi Functions with p as an input, so one model serves statics,
linearisation, time simulation and collocation without being rebuilt per parameter value.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class Model:
    """A mechanical model: symbolic energies and the Functions derived from them.

    Attributes:
        name: model name, e.g. 'flap_pitch (air, nonlinear transmission)'.
        coordinates: names of the generalised coordinates.
        coordinate_scales: typical magnitudes (SI) used to scale solver variables.
        parameter_names: keys of the parameter vector p, in order.
        mass_matrix: M(q, p).
        potential_gradient: dU/dq (q, p).
        generalized_force: Q(q, q', V, p).
        acceleration: q''(q, q', V, p).
        state_derivative: [q', q''](state = [q, q'], V, p), for integrators.
        outputs: named scalar outputs y(q, q', V, p) (e.g. 'x', 'theta_A', 'lift').
    """

    name: str
    coordinates: tuple[str, ...]
    coordinate_scales: np.ndarray
    parameter_names: tuple[str, ...]
    kinetic: ca.Function
    potential: ca.Function
    mass_matrix: ca.Function
    potential_gradient: ca.Function
    generalized_force: ca.Function
    acceleration: ca.Function
    state_derivative: ca.Function
    output_names: tuple[str, ...]
    outputs: ca.Function
    symbols: dict = field(repr=False, default_factory=dict)

    @property
    def n(self) -> int:
        return len(self.coordinates)

    def parameter_vector(self, values: dict[str, float]) -> np.ndarray:
        """The parameter vector p in this model's order from a mapping of values."""
        return np.array([float(values[name]) for name in self.parameter_names])


def lagrangian_model(
    name: str,
    coordinates: tuple[str, ...],
    coordinate_scales: tuple[float, ...],
    q: ca.SX,
    qd: ca.SX,
    voltage: ca.SX,
    parameters: ca.SX,
    parameter_names: tuple[str, ...],
    kinetic: ca.SX,
    potential: ca.SX,
    generalized_force: ca.SX,
    outputs: dict[str, ca.SX],
) -> Model:
    """Derive the equations of motion of a model from its energies and virtual work."""
    mass = ca.hessian(kinetic, qd)[0]
    momentum = ca.gradient(kinetic, qd)
    grad_U = ca.gradient(potential, q)
    grad_T = ca.gradient(kinetic, q)
    momentum_rate_q = ca.jacobian(momentum, q) @ qd
    rhs = generalized_force - grad_U + grad_T - momentum_rate_q
    qdd = ca.solve(mass, rhs)
    state = ca.vertcat(q, qd)
    args, names = [q, qd, voltage, parameters], ["q", "qd", "V", "p"]
    output_names = tuple(outputs)
    return Model(
        name=name,
        coordinates=coordinates,
        coordinate_scales=np.asarray(coordinate_scales, dtype=float),
        parameter_names=parameter_names,
        kinetic=ca.Function("T", [q, qd, parameters], [kinetic], ["q", "qd", "p"], ["T"]),
        potential=ca.Function("U", [q, parameters], [potential], ["q", "p"], ["U"]),
        mass_matrix=ca.Function("M", [q, parameters], [mass], ["q", "p"], ["M"]),
        potential_gradient=ca.Function("dU", [q, parameters], [grad_U], ["q", "p"], ["dU"]),
        generalized_force=ca.Function("Q", args, [generalized_force], names, ["Q"]),
        acceleration=ca.Function("qdd", args, [qdd], names, ["qdd"]),
        state_derivative=ca.Function(
            "f", [state, voltage, parameters], [ca.vertcat(qd, qdd)], ["s", "V", "p"], ["sd"]
        ),
        output_names=output_names,
        outputs=ca.Function(
            "y", args, [ca.vertcat(*outputs.values()) if outputs else ca.SX(0, 1)], names, ["y"]
        ),
        symbols={"q": q, "qd": qd, "V": voltage, "p": parameters},
    )
