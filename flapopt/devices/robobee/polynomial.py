"""A transmission given by its kinematics as a polynomial, phi(x) = sum_k c_k x^k, k = 1..n
(how the four-bar transmissions of the RoboBee family are usually reported), with the
flap stiffness k_t of its hinges. phi and x are measured from the rest position, where
actuator and transmission are unstrained; c_1 is the small-motion ratio dphi/dx.

U_train(phi) = 1/2 k_t phi^2 + 1/2 k_a x(phi)^2, with x(phi) the inverse of phi(x):
- exact: Newton's method on phi(x) - phi = 0 from x = phi / c_1, unrolled into the
  expression (INVERSION_STEPS steps: quadratic convergence makes the inverse exact to
  rounding for the mildly nonlinear polynomials of such transmissions; tested), so it is
  differentiable like any other expression;
- linearised: x = phi / c_1.
The polynomial must be monotonic over the stroke (dphi/dx > 0): where it is not, the
transmission has a dead point and the inverse is not defined.
The coefficients are data of the transmission's description, not device parameters (they
cannot be design variables; its flap stiffness and mass can)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Literal

import casadi as ca
from pydantic import Field, field_validator

from flapopt.devices.robobee.ratio import FlapStiffness
from flapopt.mathops import Scalar
from flapopt.schema import MassOrZero, StrictModel
from flapopt.units import UnitError, to_si

INVERSION_STEPS = 8
MAX_DEGREE = 7


class PolynomialTransmission(StrictModel):
    """phi(x) = c_1 x + c_2 x^2 + ..., each c_k with its unit rad/m^k (SI after loading)."""

    kind: Literal["polynomial"]
    """Selects the polynomial transmission."""
    coefficients: list[float] = Field(min_length=1, max_length=MAX_DEGREE)
    """The coefficients c_1, c_2, ... of phi(x), each with its unit rad/m^k (e.g. ['2666 rad/m',
    '-1e5 rad/m^2']); c_1, the small-motion ratio, positive. Not device parameters: they cannot be
    designed."""
    flap_stiffness: FlapStiffness
    mass: MassOrZero = 0.0

    @field_validator("coefficients", mode="before")
    @classmethod
    def _with_units(cls, values: object) -> list[float]:
        if not isinstance(values, list) or not values:
            raise ValueError("expected a list of coefficients such as ['2666 rad/m', "
                             "'-1e5 rad/m^2']")
        if len(values) > MAX_DEGREE:
            raise ValueError(f"at most {MAX_DEGREE} coefficients")
        out = []
        for k, value in enumerate(values, start=1):
            try:
                out.append(to_si(value, f"rad/m^{k}", f"c_{k}, a coefficient in rad/m^{k}",
                                 f"1 rad/m^{k}"))
            except UnitError as err:
                raise ValueError(f"coefficient {k}: {err}") from None
        if not out[0] > 0:
            raise ValueError("c_1 (the small-motion ratio) must be positive")
        return out


def derive(transmission: PolynomialTransmission, p: Mapping[str, Scalar]
           ) -> dict[str, Scalar]:
    """The amplification dphi/dx at rest (= c_1)."""
    return {"transmission.amplification": transmission.coefficients[0]}


def flap_angle(coefficients: Sequence[float], x: Scalar) -> Scalar:
    """phi(x) = sum_k c_k x^k."""
    return sum(c * x**k for k, c in enumerate(coefficients, start=1))


def position(transmission: PolynomialTransmission, P: dict, phi: ca.SX, kinematics: str
             ) -> ca.SX:
    """x(phi): the inverse of phi(x) (exact), or phi / c_1 (linearised)."""
    coefficients = transmission.coefficients
    x = phi / coefficients[0]
    if kinematics == "linearised":
        return x
    xs = ca.SX.sym("x")
    residual = flap_angle(coefficients, xs)
    slope = ca.jacobian(residual, xs)
    for _ in range(INVERSION_STEPS):
        x = x - ca.substitute(residual - phi, xs, x) / ca.substitute(slope, xs, x)
    return x
