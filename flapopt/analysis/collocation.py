"""Piecewise polynomial collocation on the unit interval: points, differentiation,
continuity and quadrature coefficients.

The unit interval tau in [0, 1] is divided into `intervals` equal pieces of width h. On
each piece the state is the Lagrange polynomial through its start point and `degree`
collocation points (Legendre-Gauss or Gauss-Radau roots, `casadi.collocation_points`):

    x(tau_i + h s) = sum_r x_{i,r} l_r(s),   s in [0, 1], r = 0 (start), 1..d.

`derivative[r, j]` = l_r'(s_j), `continuity[r]` = l_r(1) (the state at the end of the
piece) and `quadrature[j]` = integral of l_j over [0, 1]. Legendre-Gauss points give
order 2d at the interval ends (superconvergence); Radau points 2d - 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import casadi as ca
import numpy as np

Scheme = Literal["legendre", "radau"]


@dataclass(frozen=True)
class CollocationMesh:
    """A uniform mesh of `intervals` pieces with `degree` collocation points each."""

    intervals: int = 40
    degree: int = 4
    scheme: Scheme = "legendre"

    def __post_init__(self) -> None:
        if self.intervals < 1 or not 1 <= self.degree <= 9:
            raise ValueError("collocation mesh: expected intervals >= 1 and 1 <= degree <= 9")

    def estimated_memory(self, coordinates: int) -> float:
        """Bytes that building and solving the collocation equations of a model with
        `coordinates` degrees of freedom takes beyond the interpreter: linear in the U
        unknowns, 25 kB each, with a margin of 1.5 (the peak memory measured on LF1203,
        about 100 MB for the interpreter plus 18 kB per unknown at degree 4 - 320 x 4:
        6400 unknowns, 214 MB - and 23 kB at degree 9 - 640 x 9: 25600, 680 MB)."""
        unknowns = 2 * coordinates * self.size
        return 1.5 * 2.5e4 * unknowns

    @property
    def width(self) -> float:
        return 1.0 / self.intervals

    @cached_property
    def nodes(self) -> np.ndarray:
        """Local abscissae s_0 = 0, s_1..s_d of one piece."""
        return np.array([0.0, *ca.collocation_points(self.degree, self.scheme)])

    @cached_property
    def _basis(self) -> list[np.poly1d]:
        basis = []
        for r, s_r in enumerate(self.nodes):
            poly = np.poly1d([1.0])
            for m, s_m in enumerate(self.nodes):
                if m != r:
                    poly *= np.poly1d([1.0, -s_m]) / (s_r - s_m)
            basis.append(poly)
        return basis

    @cached_property
    def derivative(self) -> np.ndarray:
        """(d+1, d): l_r'(s_j) at the collocation points, per unit s."""
        return np.array([[b.deriv()(s) for s in self.nodes[1:]] for b in self._basis])

    @cached_property
    def continuity(self) -> np.ndarray:
        """(d+1,): l_r(1), the end state of a piece from its d+1 values."""
        return np.array([b(1.0) for b in self._basis])

    @cached_property
    def quadrature(self) -> np.ndarray:
        """(d,): weights of the collocation points for integrals over one piece (per unit
        s); the start point's weight is zero for Legendre and Radau points."""
        return np.array([b.integ()(1.0) - b.integ()(0.0) for b in self._basis])[1:]

    @property
    def points_per_interval(self) -> int:
        return self.degree + 1

    @property
    def size(self) -> int:
        """Number of state columns: start point plus collocation points of every piece."""
        return self.intervals * self.points_per_interval

    @cached_property
    def times(self) -> np.ndarray:
        """tau of every column in order (piece start, its collocation points, next ...)."""
        starts = np.arange(self.intervals) * self.width
        return (starts[:, None] + self.width * self.nodes[None, :]).ravel()

    @cached_property
    def collocation_columns(self) -> np.ndarray:
        """Column indices of the collocation points (excluding the piece starts)."""
        index = np.arange(self.size).reshape(self.intervals, self.points_per_interval)
        return index[:, 1:].ravel()

    @cached_property
    def weights(self) -> np.ndarray:
        """Quadrature weights over [0, 1] of the collocation columns (they sum to 1)."""
        return np.tile(self.quadrature * self.width, self.intervals)

    def interpolation_matrix(self, samples_per_interval: int) -> np.ndarray:
        """(intervals * samples, size) matrix that evaluates the piecewise polynomial at
        `samples_per_interval` equally spaced points of every piece, s = k / samples."""
        s = np.arange(samples_per_interval) / samples_per_interval
        local = np.array([[b(si) for b in self._basis] for si in s])
        return np.kron(np.eye(self.intervals), local)

    def sample_times(self, samples_per_interval: int) -> np.ndarray:
        starts = np.arange(self.intervals) * self.width
        s = np.arange(samples_per_interval) / samples_per_interval
        return (starts[:, None] + self.width * s[None, :]).ravel()
