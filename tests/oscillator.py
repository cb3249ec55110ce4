"""A forced linear oscillator written as energies like the device models, with known
steady state: m q'' + c q' + k q = b V."""

import casadi as ca
import numpy as np

from flapopt.models.common import SymbolicParameters
from flapopt.models.lagrangian import lagrangian_model
from flapopt.outputs import ANGLE, MICRONEWTON, MICROWATT

MASS, STIFFNESS, DAMPING, GAIN = 2e-9, 5e-5, 4e-9, 3e-6  # a flap-like oscillator, SI


def oscillator():
    """The model and its parameter vector (m, k, c, b). Outputs: phi = q, the input power
    b V q', and 'lift' = c q'^2, the dissipated power (a lift-like output with a known
    mean, 1/2 c omega^2 |X|^2)."""
    p = ca.SX.sym("p", 4)
    params = SymbolicParameters(p, ("m", "k", "c", "b"), {}, {}, ca.SX.sym("c", 0),
                                ca.SX(0, 1))
    q, qd, V = ca.SX.sym("q", 1), ca.SX.sym("qd", 1), ca.SX.sym("V")
    model = lagrangian_model(
        "oscillator", ("phi",), (0.1,), q, qd, V, params,
        kinetic=0.5 * p[0] * qd[0] ** 2, potential=0.5 * p[1] * q[0] ** 2,
        generalized_force=p[3] * V - p[2] * qd,
        outputs={"phi": q[0], "lift": p[2] * qd[0] ** 2, "input_power": p[3] * V * qd[0]},
        reference=ca.SX.zeros(1),
        output_units={"phi": ANGLE, "lift": MICRONEWTON, "input_power": MICROWATT})
    return model, np.array([MASS, STIFFNESS, DAMPING, GAIN])
