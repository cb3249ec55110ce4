"""Elementary functions that keep the kind of their argument.

Components are written once and evaluated on Python floats, NumPy arrays and CasADi
SX/MX symbols alike. CasADi symbols go to CasADi's functions, everything else to NumPy's,
so a float stays a float, an array an array and a symbol a symbol.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

Scalar = Any  # float | np.ndarray | ca.SX | ca.MX
_SYMBOLIC = (ca.SX, ca.MX, ca.DM)


def is_symbolic(*values: Any) -> bool:
    """True when any value is a CasADi matrix (SX, MX or DM)."""
    return any(isinstance(v, _SYMBOLIC) for v in values)


def _unary(np_fn, ca_fn):
    def fn(x: Scalar) -> Scalar:
        return ca_fn(x) if is_symbolic(x) else np_fn(x)

    fn.__name__ = np_fn.__name__
    return fn


sqrt = _unary(np.sqrt, ca.sqrt)
sin = _unary(np.sin, ca.sin)
cos = _unary(np.cos, ca.cos)
tan = _unary(np.tan, ca.tan)
arccos = _unary(np.arccos, ca.acos)
arcsin = _unary(np.arcsin, ca.asin)
arctan = _unary(np.arctan, ca.atan)
fabs = _unary(np.abs, ca.fabs)
exp = _unary(np.exp, ca.exp)
log = _unary(np.log, ca.log)


def arctan2(y: Scalar, x: Scalar) -> Scalar:
    """Four-quadrant arctangent of y/x."""
    return ca.atan2(y, x) if is_symbolic(y, x) else np.arctan2(y, x)


def weighted_sum(weights: np.ndarray, values: list[Scalar]) -> Scalar:
    """sum_i weights[i] * values[i], symbolic if any value is (quadrature helper)."""
    if is_symbolic(*values):
        total = 0
        for w, v in zip(weights, values, strict=True):
            total = total + float(w) * v
        return total
    product = np.tensordot(np.asarray(weights), np.asarray(values), axes=(0, 0))
    return product.item() if np.ndim(product) == 0 else product
