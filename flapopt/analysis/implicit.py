"""Exact derivatives of quantities defined through converged equations, by the implicit
function theorem.

With unknowns w solving r(w, theta) = 0 and quantities y(w, theta), the total derivative
is dy/dtheta = dy/dtheta|_w - dy/dw J^-1 dr/dtheta, J = dr/dw at the solution. It costs
one linear solve with J per quantity (adjoint: J^T lambda = (dy/dw)^T) or per parameter
(forward: J dw = -dr/dtheta); `implicit_gradients` takes whichever is fewer, with one
sparse LU factorisation for all of them."""

from __future__ import annotations

import numpy as np
import scipy.sparse
import scipy.sparse.linalg


def implicit_gradients(jacobian: scipy.sparse.spmatrix | np.ndarray,
                       residual_theta: scipy.sparse.spmatrix | np.ndarray,
                       y_w: np.ndarray, y_theta: np.ndarray,
                       columns: np.ndarray | None = None) -> np.ndarray:
    """dy/dtheta (quantities x len(columns)) for the parameters `columns` of theta (all
    by default).

    Args:
        jacobian: J = dr/dw at the solution (square, non-singular).
        residual_theta: dr/dtheta.
        y_w: dy/dw (quantities x unknowns).
        y_theta: dy/dtheta at fixed w (quantities x parameters).
        columns: the parameters wanted.
    """
    y_w = np.atleast_2d(np.asarray(y_w, dtype=float))
    y_theta = np.atleast_2d(np.asarray(y_theta, dtype=float))
    columns = np.arange(y_theta.shape[1]) if columns is None else np.asarray(columns)
    r_theta = np.asarray(residual_theta, dtype=float) if isinstance(residual_theta, np.ndarray) \
        else residual_theta.toarray()
    r_theta = r_theta[:, columns]
    lu = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(jacobian))
    if y_w.shape[0] <= len(columns):      # adjoint: one solve per quantity
        adjoint = lu.solve(np.ascontiguousarray(y_w.T), trans="T")
        return y_theta[:, columns] - adjoint.T @ r_theta
    tangent = lu.solve(np.ascontiguousarray(r_theta))      # forward: one per parameter
    return y_theta[:, columns] - y_w @ tangent
