"""What a periodic steady state reports: amplitudes, first harmonics and relative phase,
mean and peak lift, input power, hinge bending against its allowed angle (3.1), what the
drive imposes on the actuator (layer fields against their limits, reactive power,
dielectric loss, electrical input power), and the output time series, from a collocation
orbit or a simulated cycle alike.

Integrals over the period (means, Fourier coefficients) use quadrature weights: the
collocation weights for an orbit (exact for polynomials of degree 2d - 1 on each piece),
the rectangle rule on uniform samples of a simulated cycle (spectrally accurate for
periodic functions). Extremes use dense samples of the collocation polynomials.

Phase convention: `phase_deg` = angle(phi_1) - angle(psi_1) of the first harmonics, with
psi in the dissertation's sign, which is opposite to the sign-consistent psi of the
flap-pitch model (Sec. 4.3.1 calls that model's first mode, psi in anti-phase with phi,
"zero degree relative phase"); positive when psi lags phi, wrapped to (-180, 180].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flapopt.analysis.periodic import Drive, PeriodicOrbit, unscale
from flapopt.analysis.simulation import SimulatedCycle
from flapopt.models import Model
from flapopt.outputs import Nested, Quantity, column, key, report_layout


@dataclass(frozen=True)
class Samples:
    """Physical states [q; q'] (2n, k) at tau (k,), and quadrature weights over one
    period (sum 1) when the samples serve for integrals."""

    tau: np.ndarray
    states: np.ndarray
    weights: np.ndarray | None = None


def orbit_samples(orbit: PeriodicOrbit, dense_per_interval: int = 8) -> tuple[Samples,
                                                                              Samples]:
    """(collocation-point samples with their weights, dense samples) of an orbit."""
    mesh, states = orbit.mesh, orbit.states
    columns = mesh.collocation_columns
    quadrature = Samples(mesh.times[columns], states[:, columns], mesh.weights)
    dense = Samples(mesh.sample_times(dense_per_interval),
                    states @ mesh.interpolation_matrix(dense_per_interval).T)
    return quadrature, dense


def cycle_samples(model: Model, cycle: SimulatedCycle) -> tuple[Samples, Samples]:
    """Uniform samples of a simulated cycle (the duplicated end point dropped)."""
    states = unscale(model, cycle.z[:, :-1], 1.0 / cycle.drive.frequency)
    k = states.shape[1]
    uniform = Samples(cycle.tau[:-1], states, np.full(k, 1.0 / k))
    return uniform, uniform


def evaluate_outputs(model: Model, samples: Samples, drive: Drive,
                     p: np.ndarray) -> dict[str, np.ndarray]:
    """Every model output (SI) at the samples."""
    n = model.n
    voltage = drive.dc + drive.ac * np.sin(2 * np.pi * samples.tau)
    # a CasADi Function called with k columns evaluates column by column
    y = np.asarray(model.outputs(samples.states[:n], samples.states[n:], voltage[None, :], p))
    return dict(zip(model.output_names, y, strict=True))


def first_harmonic(values: np.ndarray, samples: Samples) -> complex:
    """c_1 with values ~ mean + Re(c_1 e^{2 pi i tau}) = mean + |c_1| cos(2 pi tau + arg)."""
    return complex(2 * np.sum(samples.weights * values * np.exp(-2j * np.pi * samples.tau)))


def wrap_degrees(angle: float) -> float:
    """Angle in (-180, 180]."""
    wrapped = (angle + 180.0) % 360.0 - 180.0
    return 180.0 if wrapped == -180.0 else wrapped


def drive_values(model: Model, drive: Drive, p: np.ndarray) -> dict[str, float]:
    """The model's drive outputs (`Model.drive_outputs`) at a drive, SI."""
    if model.drive_outputs is None:
        return {}
    values = np.asarray(model.drive_outputs([drive.frequency, drive.dc, drive.ac], p)).ravel()
    return dict(zip(model.drive_output_names, values, strict=True))


class _OrbitValues:
    """The values of the catalogue's observables (`flapopt.outputs.Output.computed`) on
    the samples of one steady state."""

    def __init__(self, model: Model, drive: Drive, p: np.ndarray, quadrature: Samples,
                 dense: Samples):
        self.drive = drive
        self.on_quadrature = evaluate_outputs(model, quadrature, drive, p)
        self.mean = {k: float(np.sum(quadrature.weights * v))
                     for k, v in self.on_quadrature.items()}
        self.on_dense = evaluate_outputs(model, dense, drive, p)
        self.harmonics = {name: first_harmonic(self.on_quadrature[name], quadrature)
                          for name in model.coordinates}
        self.on_drive = drive_values(model, drive, p)
        self.drive_units = model.drive_output_units

    def si(self, observable: str) -> float:
        """An observable's value, SI."""
        kind, _, name = observable.partition(":")
        if kind == "drive_setting":
            return getattr(self.drive, name)
        if kind == "mean":
            return self.mean[name]
        if kind == "amplitude":
            return abs(self.harmonics[name])
        if kind == "phase":
            return np.angle(self.harmonics["phi"]) - np.angle(-self.harmonics["psi"])
        if kind == "drive":
            return self.on_drive[name]
        values = self.on_dense[name]
        if kind == "pp":
            return np.ptp(values)
        if kind == "peak":
            return np.max(values)
        if kind == "peak_abs":
            return np.max(np.abs(values))
        raise KeyError(f"an orbit's report computes no {observable!r}")

    def shown(self, quantity: Quantity, out: dict) -> float:
        """A quantity in its display unit."""
        if quantity.observable == "phase":
            return wrap_degrees(quantity.unit.shown(self.si("phase")))
        if quantity.observable == "electrical_power":
            # summed in the display units, as the committed results were
            loss = self.drive_units["electrical.dielectric_loss"]
            return out[key("mean_input_power")] + (quantity.unit.factor / loss.factor) * out[
                column("electrical.dielectric_loss", loss)]
        return float(quantity.unit.shown(self.si(quantity.observable)))


def report(model: Model, drive: Drive, p: np.ndarray, quadrature: Samples,
           dense: Samples) -> dict:
    """The scalar results of one steady state: the quantities of the output catalogue
    (`flapopt.outputs.CATALOGUE`) in their display units, keyed by
    `flapopt.outputs.column`; a nested family as one mapping."""
    values = _OrbitValues(model, drive, p, quadrature, dense)
    out: dict = {}
    for item in report_layout(model):
        if isinstance(item, Nested):
            out[item.key] = {q.member: values.shown(q, out) for q in item.members}
        else:
            out[item.key] = values.shown(item, out)
    return out


def time_series(model: Model, samples: Samples, drive: Drive, p: np.ndarray
                ) -> tuple[list[str], np.ndarray]:
    """CSV header and rows of every output over one period, units in the header."""
    outputs = evaluate_outputs(model, samples, drive, p)
    header = ["tau", "time_ms", "voltage_V"]
    columns = [samples.tau, samples.tau / drive.frequency * 1e3,
               drive.dc + drive.ac * np.sin(2 * np.pi * samples.tau)]
    for name, values in outputs.items():
        unit = model.output_units[name]
        header.append(column(name, unit))
        columns.append(values * unit.factor)
    return header, np.column_stack(columns)
