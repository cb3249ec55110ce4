"""Calibration by weighted least squares: data made by the model at known parameter values
are recovered within the reported standard errors; an unidentifiable pair is flagged."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from flapopt.analysis.observables import LinearObservables
from flapopt.config import load_device
from flapopt.device import Device
from flapopt.models import bind
from flapopt.optimize.calibration import Calibration, FitParameter, Measurement

from . import duffing  # noqa: F401 - registers the test kind

FITTED = ("transmission.actuator_reference_position", "wing.mass_properties.inertia_yy",
          "actuator.free_length")


def _observers(bound):
    observables = LinearObservables(bound.model)

    def at(p):
        return np.asarray(bound.model.reference_coordinates(p), dtype=float).ravel()

    return {"flap gain": lambda p: observables.static_gain("phi", p, at(p)),
            "actuator gain": lambda p: observables.static_gain("x", p, at(p)),
            "flap mode": lambda p: observables.natural_frequency("phi", p, at(p)),
            "actuator zero": lambda p: observables.zero_frequency("x", p, at(p), 45.0)}


def _measurements(observers, true, noise, rng):
    out = []
    for name, observe in observers.items():
        value = observe(true).value
        sigma = 0.01 * abs(value)
        out.append(Measurement(name, value + noise * sigma * rng.standard_normal(), sigma,
                               lambda p, f=observe: (f(p).value, f(p).gradient)))
    return out


@pytest.mark.parametrize("noise", [0.0, 1.0])
def test_model_made_data_are_recovered_within_the_standard_errors(lf07, noise):
    bound = bind(lf07, "air", air_model="tuned_damping")
    true = bound.p
    names = bound.model.parameter_names
    measurements = _measurements(_observers(bound), true, noise, np.random.default_rng(3))
    parameters = [FitParameter(n, names.index(n), 0.5 * true[names.index(n)],
                               1.5 * true[names.index(n)], 1.2 * true[names.index(n)],
                               log=True) for n in FITTED]
    fit = Calibration(parameters, measurements, true).fit()
    assert fit.success, fit.status
    assert fit.degrees_of_freedom == 1 and fit.scaled
    for name in FITTED:
        value, error = fit.values[name], fit.std_errors[name]
        if noise == 0.0:
            assert value == pytest.approx(true[names.index(name)], rel=1e-8)
        else:
            assert abs(value - true[names.index(name)]) < 3 * error
    assert fit.unidentifiable == []


def test_two_parameters_seen_only_through_their_ratio_are_flagged(tmp_path):
    """The static gain of the Duffing oscillator is b / k: fitted to it alone, b and k
    cannot be told apart — only their ratio — and the fit says so."""
    path = tmp_path / "duffing.yaml"
    path.write_text(yaml.safe_dump({
        "name": "Duffing", "model": "duffing", "inertia": "2e-9 kg*m^2",
        "stiffness": "5e-5 N*m/rad", "damping": "4e-9 N*m*s/rad", "gain": "3e-6 N*m/V",
        "mass": "10 mg"}))
    bound = bind(Device.from_config(load_device(path)), "vacuum")
    observables = LinearObservables(bound.model)
    names = bound.model.parameter_names
    observe = lambda p: observables.static_gain("phi", p, np.zeros(1))  # noqa: E731
    gain = observe(bound.p).value
    measurement = Measurement("static gain", 1.1 * gain, 0.01 * gain,
                              lambda p: (observe(p).value, observe(p).gradient))
    parameters = [FitParameter(n, names.index(n), 0.1 * bound.p[names.index(n)],
                               10 * bound.p[names.index(n)], bound.p[names.index(n)],
                               log=True) for n in ("gain", "stiffness")]
    fit = Calibration(parameters, [measurement], bound.p).fit()
    assert fit.predicted["static gain"] == pytest.approx(1.1 * gain, rel=1e-6)
    assert fit.degrees_of_freedom == -1 and not fit.scaled
    assert len(fit.unidentifiable) == 1
    combination = fit.unidentifiable[0]
    # the null direction in (ln b, ln k) is (1, 1)/sqrt(2): b and k up by the same factor
    assert abs(combination["gain"]) == pytest.approx(2**-0.5, rel=1e-6)
    assert combination["gain"] * combination["stiffness"] > 0
    assert fit.std_errors["gain"] == float("inf")
