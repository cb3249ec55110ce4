"""Linearisation about a static equilibrium, modes and frequency response
(eqs. 3.22-3.25, 4.16-4.23).

The linear model M dq'' + C dq' + K dq = B dV comes from the nonlinear model's Functions
by automatic differentiation at (q_eq, q' = 0, V_eq): K = d(dU/dq - Q)/dq, C = -dQ/dq',
B = dQ/dV. The closed-form transfer functions of the dissertation are tests of this, not
the implementation.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np
import scipy.linalg

from flapopt.models import Model


@dataclass(frozen=True)
class LinearSystem:
    """Linearised model about an equilibrium; outputs y = Cy dq."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    B: np.ndarray
    q_eq: np.ndarray
    voltage: float
    output_names: tuple[str, ...]
    output_jacobian: np.ndarray

    def with_locked(self, indices: Sequence[int]) -> LinearSystem:
        """The system with the coordinates at `indices` held at their equilibrium (their
        rows and columns removed), e.g. the pitch of a flap-pitch device locked."""
        free = [i for i in range(self.M.shape[0]) if i not in set(indices)]
        block = np.ix_(free, free)
        return replace(self, M=self.M[block], C=self.C[block], K=self.K[block],
                       B=self.B[free], q_eq=self.q_eq[free],
                       output_jacobian=self.output_jacobian[:, free])

    def state_space(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, B) of x' = A x + B V with x = [dq, dq']."""
        n = self.M.shape[0]
        Minv = np.linalg.inv(self.M)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ self.K, -Minv @ self.C]])
        Bs = np.concatenate([np.zeros(n), Minv @ self.B])[:, None]
        return A, Bs

    def natural_frequencies(self) -> tuple[np.ndarray, np.ndarray]:
        """Undamped natural frequencies [Hz], ascending, and mass-normalised mode shapes
        (columns) from K v = w^2 M v."""
        eigenvalues, vectors = scipy.linalg.eigh(self.K, self.M)
        order = np.argsort(eigenvalues)
        omega = np.sqrt(np.clip(eigenvalues[order], 0.0, None))
        return omega / (2 * np.pi), vectors[:, order]

    def damped_poles(self) -> np.ndarray:
        """Eigenvalues of A [1/s], the poles of every transfer function."""
        A, _ = self.state_space()
        return np.linalg.eigvals(A)

    def frequency_response(self, frequencies_hz: np.ndarray) -> np.ndarray:
        """Transfer functions from V to every coordinate at s = j 2 pi f:
        H(s) = (M s^2 + C s + K)^-1 B, shape (len(f), n), SI per volt."""
        out = np.empty((len(frequencies_hz), self.M.shape[0]), dtype=complex)
        for i, f in enumerate(frequencies_hz):
            s = 2j * np.pi * f
            out[i] = np.linalg.solve(self.M * s**2 + self.C * s + self.K, self.B)
        return out

    def output_response(self, frequencies_hz: np.ndarray, name: str) -> np.ndarray:
        """Transfer function from V to a named output (e.g. 'x')."""
        row = self.output_jacobian[self.output_names.index(name)]
        return self.frequency_response(frequencies_hz) @ row

    def zeros_hz(self, name: str) -> np.ndarray:
        """Undamped frequencies |z| / 2 pi of the transmission zeros of V -> output [Hz],
        ascending (e.g. the anti-resonance of X(s)/V(s), Sec. 3.4.2)."""
        A, Bs = self.state_space()
        n = self.M.shape[0]
        row = self.output_jacobian[self.output_names.index(name)]
        Cs = np.concatenate([row, np.zeros(n)])[None, :]
        # finite generalised eigenvalues of the Rosenbrock pencil [[A, B], [C, 0]] - s E
        system = np.block([[A, Bs], [Cs, np.zeros((1, 1))]])
        pencil = np.zeros_like(system)
        pencil[: 2 * n, : 2 * n] = np.eye(2 * n)
        values = scipy.linalg.eigvals(system, pencil)
        zeros = values[np.isfinite(values) & (np.abs(values) < 1e12)]
        return np.sort(np.unique(np.round(np.abs(zeros) / (2 * np.pi), 9)))


class Linearizer:
    """Builds the Jacobian Functions of a model once and linearises it at any point."""

    def __init__(self, model: Model):
        self.model = model
        q, qd, V, p = (model.symbols[k] for k in ("q", "qd", "V", "p"))
        residual = model.potential_gradient(q, p) - model.generalized_force(q, qd, V, p)
        outputs = model.outputs(q, qd, V, p)
        #: (q, q', V, p) -> M, C, K, B, output Jacobian: callable on symbols too
        self.matrices = ca.Function(
            "linearise", [q, qd, V, p],
            [model.mass_matrix(q, p), ca.jacobian(residual, qd), ca.jacobian(residual, q),
             -ca.jacobian(residual, V), ca.jacobian(outputs, q)],
        )

    def at(self, q_eq: np.ndarray, voltage: float, p: np.ndarray) -> LinearSystem:
        zero = np.zeros(self.model.n)
        M, C, K, B, Y = (np.asarray(m) for m in self.matrices(q_eq, zero, voltage, p))
        return LinearSystem(M=M, C=C, K=K, B=B.ravel(), q_eq=np.asarray(q_eq, dtype=float),
                            voltage=float(voltage), output_names=self.model.output_names,
                            output_jacobian=Y)
