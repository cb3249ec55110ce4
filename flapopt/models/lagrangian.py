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

from collections.abc import Mapping
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from flapopt.models.common import DriveSymbols, SymbolicParameters
from flapopt.outputs import Unit


@dataclass(frozen=True)
class Model:
    """A mechanical model: symbolic energies and the Functions derived from them.

    Attributes:
        name: model name, e.g. 'LF1203 flap-pitch (vacuum, exact kinematics)'.
        coordinates: names of the generalised coordinates.
        coordinate_scales: typical magnitudes (SI) used to scale solver variables.
        parameter_names: keys of the parameter vector p, in order.
        mass_matrix: M(q, p).
        potential_gradient: dU/dq (q, p).
        generalized_force: Q(q, q', V, p).
        acceleration: q''(q, q', V, p).
        state_derivative: [q', q''](state = [q, q'], V, p), for integrators.
        outputs: named scalar outputs y(q, q', V, p) (e.g. 'x', 'theta_A', 'lift').
        derived_parameters: c(p), the derived quantities (stiffnesses, inertias, ...).
        derived_names: their names (`device.derive` keys), in the order of c.
        reference_coordinates: q_ref(p), the reference configuration (as fabricated, or
            the operating point the mechanism is unstrained at): where the search for the
            equilibrium at 0 V starts.
        state_derivative_c, outputs_c: the same as state_derivative and outputs with c
            supplied as a last input, so that c(p) can be evaluated once for many states.
        drive_output_names, drive_outputs: named scalars of the harmonic drive rather
            than of the state, ([f, V_DC, V_AC], p) -> y_d (e.g. the peak field in each
            piezo layer, the dielectric loss); none for a model that declares none.
        output_units, drive_output_units: the unit of each output and drive output
            (`flapopt.outputs.Unit`: SI, and the unit it is shown in), declared by the
            model with its outputs; the output catalogue reads them.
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
    derived_parameters: ca.Function
    derived_names: tuple[str, ...]
    state_derivative_c: ca.Function
    outputs_c: ca.Function
    reference_coordinates: ca.Function
    symbols: dict = field(repr=False, default_factory=dict)
    drive_output_names: tuple[str, ...] = ()
    drive_outputs: ca.Function | None = field(repr=False, default=None)
    output_units: Mapping[str, Unit] = field(repr=False, default_factory=dict)
    drive_output_units: Mapping[str, Unit] = field(repr=False, default_factory=dict)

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
    parameters: SymbolicParameters,
    kinetic: ca.SX,
    potential: ca.SX,
    generalized_force: ca.SX,
    outputs: dict[str, ca.SX],
    reference: ca.SX,
    output_units: Mapping[str, Unit],
    drive: DriveSymbols | None = None,
    drive_outputs: dict[str, ca.SX] | None = None,
    drive_output_units: Mapping[str, Unit] | None = None,
    acceleration: ca.SX | None = None,
) -> Model:
    """Derive the equations of motion of a model from its energies and virtual work,
    written in terms of the parameters p and the derived-parameter symbols c; `reference`
    is the reference configuration q_ref (an expression of p and c); `drive_outputs`
    are expressions of the `drive` symbols, p and c; outputs may use the symbol
    `acceleration` for q'', which is replaced by the q'' of the equations of motion.
    `output_units` (`drive_output_units`) give the unit of every output (drive output)."""
    for what, named, units in (("output", outputs, output_units),
                               ("drive output", drive_outputs or {}, drive_output_units or {})):
        missing = sorted(set(named) - set(units))
        if missing:
            raise ValueError(f"{name}: no unit declared for the {what}s {missing}")
    mass = ca.hessian(kinetic, qd)[0]
    momentum = ca.gradient(kinetic, qd)
    grad_U = ca.gradient(potential, q)
    grad_T = ca.gradient(kinetic, q)
    momentum_rate_q = ca.jacobian(momentum, q) @ qd
    rhs = generalized_force - grad_U + grad_T - momentum_rate_q
    qdd = ca.solve(mass, rhs)
    state = ca.vertcat(q, qd)
    y = ca.vertcat(*outputs.values()) if outputs else ca.SX(0, 1)
    if acceleration is not None:
        y = ca.substitute(y, acceleration, qdd)

    p, c, c_of_p = parameters.p, parameters.derived_symbols, parameters.derived_values

    def function(label, inputs, input_names, expression, output_name):
        """A Function of (inputs..., p) with c replaced by c(p)."""
        expression = ca.substitute(expression, c, c_of_p)
        return ca.Function(label, [*inputs, p], [expression], [*input_names, "p"],
                           [output_name])

    drive_function = None
    if drive_outputs:
        assert drive is not None, "drive outputs are expressions of the drive's symbols"
        drive_function = function("y_drive", [drive.vector], ["drive"],
                                  ca.vertcat(*drive_outputs.values()), "y_drive")
    args, names = [q, qd, voltage], ["q", "qd", "V"]
    return Model(
        name=name,
        coordinates=coordinates,
        coordinate_scales=np.asarray(coordinate_scales, dtype=float),
        parameter_names=parameters.names,
        kinetic=function("T", [q, qd], ["q", "qd"], kinetic, "T"),
        potential=function("U", [q], ["q"], potential, "U"),
        mass_matrix=function("M", [q], ["q"], mass, "M"),
        potential_gradient=function("dU", [q], ["q"], grad_U, "dU"),
        generalized_force=function("Q", args, names, generalized_force, "Q"),
        acceleration=function("qdd", args, names, qdd, "qdd"),
        state_derivative=function("f", [state, voltage], ["s", "V"], ca.vertcat(qd, qdd),
                                  "sd"),
        output_names=tuple(outputs),
        outputs=function("y", args, names, y, "y"),
        derived_parameters=ca.Function("c", [p], [c_of_p], ["p"], ["c"]),
        derived_names=tuple(parameters.D),
        state_derivative_c=ca.Function("f_c", [state, voltage, p, c],
                                       [ca.vertcat(qd, qdd)], ["s", "V", "p", "c"], ["sd"]),
        outputs_c=ca.Function("y_c", [*args, p, c], [y], [*names, "p", "c"], ["y"]),
        reference_coordinates=function("q_ref", [], [], ca.SX(reference), "q_ref"),
        symbols={"q": q, "qd": qd, "V": voltage, "p": p},
        drive_output_names=tuple(drive_outputs or ()),
        drive_outputs=drive_function,
        output_units={k: output_units[k] for k in outputs},
        drive_output_units={k: (drive_output_units or {})[k] for k in drive_outputs or ()},
    )
