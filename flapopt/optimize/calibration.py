"""Calibration of model parameters to measurements: weighted least squares with exact
derivatives, and what the data can and cannot tell.

The residuals are r_i = (y_i(p) - m_i) / sigma_i for every measurement and
r_j = (theta_j - prior_j) / sigma_j for every parameter with a prior. The fit variables
are u_j = ln(theta_j) for a log-transformed parameter, else theta_j / s_j with s_j the
width of its bounds; the Jacobian dr/du comes from the observables' exact gradients
(`analysis.observables`). Solved by scipy's trust-region reflective least squares (a
Gauss-Newton method that keeps the bounds), from the initial values and optional
further starts.

At the fit, with J the weighted Jacobian in u and dof = (residuals) - (parameters):
- covariance of u: (J^T J)^-1, scaled by the reduced chi-square chi^2 / dof when dof > 0
  (unscaled otherwise, and said so); standard errors of theta by the transform's slope;
- correlations from that covariance;
- singular values s_k of J and the parameter combinations (right singular vectors) the data
  cannot identify: those with s_k below IDENTIFIABLE x the largest (numerically
  degenerate), or with 1 / s_k > 1, a standard deviation along the combination wider than
  one unit of u (a factor e for a log parameter, the whole bound width otherwise).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.optimize

#: a singular value below this fraction of the largest marks an unidentifiable direction
IDENTIFIABLE = 1e-6
#: a fitted value within this fraction of its bound range of a bound is "at the bound"
AT_BOUND = 1e-6


@dataclass(frozen=True)
class FitParameter:
    """A parameter to fit: its index in p, bounds (SI), transform and optional prior."""

    name: str
    index: int
    lower: float
    upper: float
    initial: float
    log: bool = False
    prior: tuple[float, float] | None = None      # (value, standard deviation), SI

    def to_u(self, value: float) -> float:
        return math.log(value) if self.log else value / (self.upper - self.lower)

    def from_u(self, u: float) -> float:
        return math.exp(u) if self.log else u * (self.upper - self.lower)

    def slope(self, value: float) -> float:
        """d theta / d u at a value."""
        return value if self.log else self.upper - self.lower


@dataclass(frozen=True)
class Measurement:
    """A measured value with its standard deviation (SI) and what the model predicts for
    it: `observe(p)` -> (value, d value / dp)."""

    name: str
    measured: float
    sigma: float
    observe: Callable[[np.ndarray], tuple[float, np.ndarray]]


@dataclass
class Fit:
    """The result of a calibration, SI."""

    values: dict[str, float]
    std_errors: dict[str, float]
    at_bound: dict[str, bool]
    predicted: dict[str, float]
    initial_predicted: dict[str, float]
    chi_square: float
    degrees_of_freedom: int
    scaled: bool
    correlation: np.ndarray
    singular_values: np.ndarray
    unidentifiable: list[dict[str, float]]
    status: str
    success: bool
    p: np.ndarray


class Calibration:
    """A weighted least-squares fit of some of a model's parameters to measurements."""

    def __init__(self, parameters: Sequence[FitParameter],
                 measurements: Sequence[Measurement], p_base: np.ndarray):
        self.parameters = list(parameters)
        self.measurements = list(measurements)
        self.p_base = np.asarray(p_base, dtype=float)

    def p_of(self, u: np.ndarray) -> np.ndarray:
        p = self.p_base.copy()
        for k, parameter in enumerate(self.parameters):
            p[parameter.index] = parameter.from_u(u[k])
        return p

    def predictions(self, p: np.ndarray) -> list[tuple[float, np.ndarray]]:
        return [m.observe(p) for m in self.measurements]

    def residuals(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Weighted residuals and their Jacobian with respect to u."""
        p = self.p_of(u)
        slopes = np.array([fp.slope(p[fp.index]) for fp in self.parameters])
        columns = [fp.index for fp in self.parameters]
        rows, jacobian = [], []
        for m, (value, gradient) in zip(self.measurements, self.predictions(p), strict=True):
            rows.append((value - m.measured) / m.sigma)
            jacobian.append(gradient[columns] * slopes / m.sigma)
        for k, fp in enumerate(self.parameters):
            if fp.prior is not None:
                prior, sigma = fp.prior
                rows.append((p[fp.index] - prior) / sigma)
                row = np.zeros(len(self.parameters))
                row[k] = slopes[k] / sigma
                jacobian.append(row)
        return np.array(rows), np.array(jacobian).reshape(len(rows), len(self.parameters))

    def fit(self, starts: Sequence[dict[str, float]] = ()) -> Fit:
        """The best fit from the initial values and each further start."""
        lower = np.array([fp.to_u(fp.lower) for fp in self.parameters])
        upper = np.array([fp.to_u(fp.upper) for fp in self.parameters])
        initial = {fp.name: fp.initial for fp in self.parameters}
        best = None
        for start in (initial, *starts):
            u0 = np.clip([fp.to_u(start[fp.name]) for fp in self.parameters], lower, upper)
            result = scipy.optimize.least_squares(
                lambda u: self.residuals(u)[0], u0, jac=lambda u: self.residuals(u)[1],
                bounds=(lower, upper), method="trf", x_scale="jac", xtol=1e-12,
                ftol=1e-12, gtol=1e-12, max_nfev=1000)
            if best is None or result.cost < best.cost:
                best = result
        return self._report(best, initial)

    def _report(self, result, initial: dict[str, float]) -> Fit:
        u = result.x
        p = self.p_of(u)
        residual, jacobian = self.residuals(u)
        chi_square = float(residual @ residual)
        dof = len(residual) - len(self.parameters)
        singular_values = np.linalg.svd(jacobian, compute_uv=False) if jacobian.size else \
            np.zeros(0)
        _, _, vt = np.linalg.svd(jacobian)
        largest = max(singular_values.max(initial=0.0), 1e-300)
        degenerate = np.r_[singular_values < IDENTIFIABLE * largest,
                           np.ones(len(self.parameters) - len(singular_values), dtype=bool)]
        wide = np.r_[singular_values < 1.0,
                     np.ones(len(self.parameters) - len(singular_values), dtype=bool)]
        names = [fp.name for fp in self.parameters]
        weak = [dict(zip(names, map(float, vt[k]), strict=True)) for k in np.flatnonzero(wide)]
        covariance = np.linalg.pinv(jacobian.T @ jacobian)
        scaled = dof > 0
        if scaled:
            covariance = covariance * chi_square / dof
        slopes = np.array([fp.slope(p[fp.index]) for fp in self.parameters])
        std = np.sqrt(np.clip(np.diag(covariance), 0.0, None)) * np.abs(slopes)
        for k in np.flatnonzero(degenerate):  # a direction the data do not see at all
            std[np.abs(vt[k]) > 1e-3] = math.inf
        diagonal = np.sqrt(np.clip(np.diag(covariance), 1e-300, None))
        correlation = covariance / np.outer(diagonal, diagonal)
        values = {fp.name: float(p[fp.index]) for fp in self.parameters}
        at_bound = {fp.name: bool(min(values[fp.name] - fp.lower, fp.upper - values[fp.name])
                                  <= AT_BOUND * (fp.upper - fp.lower))
                    for fp in self.parameters}
        initial_p = self.p_base.copy()
        for fp in self.parameters:
            initial_p[fp.index] = initial[fp.name]
        return Fit(values=values,
                   std_errors={fp.name: float(s) for fp, s in zip(self.parameters, std,
                                                                  strict=True)},
                   at_bound=at_bound,
                   predicted={m.name: v for m, (v, _) in zip(
                       self.measurements, self.predictions(p), strict=True)},
                   initial_predicted={m.name: v for m, (v, _) in zip(
                       self.measurements, self.predictions(initial_p), strict=True)},
                   chi_square=chi_square, degrees_of_freedom=dof, scaled=scaled,
                   correlation=correlation, singular_values=singular_values,
                   unidentifiable=weak, status=str(result.message),
                   success=bool(result.success), p=p)
