"""The aerodynamic damping is counted once: the quasi-steady model in air takes the vacuum
viscous damping, the tuned air damping belongs to the linear model without aerodynamic
forces (Sec. 4.3.1, (3.4), (B.6))."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from flapopt.analysis.linear import Linearizer
from flapopt.analysis.orbit_report import orbit_samples, report
from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
from flapopt.analysis.statics import StaticSolver, rest_guess
from flapopt.config import load_device, load_device_with_overrides
from flapopt.device import Device
from flapopt.models import ModelError, build_model
from flapopt.schema import ConfigError

from .conftest import DEVICES


def _response(device: Device, air_model: str, frequency: float) -> tuple[complex, complex]:
    """Flap and pitch per volt of the linearised air model at rest."""
    model = build_model(device, "air", "exact", air_model=air_model)
    p = model.parameter_vector(device.parameters)
    q0 = StaticSolver(model).solve(0.0, p, rest_guess(model, device.parameters)).q
    system = Linearizer(model).at(q0, 0.0, p)
    f = np.array([frequency])
    return system.output_response(f, "phi")[0], system.output_response(f, "psi")[0]


@pytest.fixture(scope="module")
def lf1203_vacuum_damped_linear_air() -> Device:
    """LF1203's linear air model (added inertias, no aerodynamic forces) built with the
    vacuum damping in place of the tuned air damping, through the device file: an
    independent route to the response the quasi-steady model must tend to."""
    data = yaml.safe_load((DEVICES / "lf1203.yaml").read_text())
    overrides = {f"damping.{c}.tuned_air": data["damping"][c]["vacuum"]
                 for c in ("flap", "pitch")}
    return Device.from_config(load_device_with_overrides(DEVICES / "lf1203.yaml", overrides,
                                                         "test"))


def test_small_orbits_tend_to_the_linear_response_with_the_vacuum_damping(
        lf1203, lf1203_vacuum_damped_linear_air):
    """The quasi-steady forces are quadratic in the rates, so as V_AC -> 0 the nonlinear
    air orbit per volt tends to the linear air response with the vacuum damping, with an
    error proportional to V_AC; it is measurably unlike the tuned-air linear response.
    At the resonance (36.55 Hz), where damping matters most."""
    frequency = 36.55
    phi_vac, psi_vac = _response(lf1203_vacuum_damped_linear_air, "tuned_damping", frequency)
    phi_tuned, _ = _response(lf1203, "tuned_damping", frequency)
    model = build_model(lf1203, "air", "exact", air_model="quasi_steady")
    p = model.parameter_vector(lf1203.parameters)
    rest = rest_guess(model, lf1203.parameters)
    solver = PeriodicOrbitSolver(model)
    errors = {}
    for ac in (0.1, 0.01, 0.001):
        drive = Drive(frequency, 0.0, ac)
        orbit = solver.solve_from_rest(drive, p, rest)
        assert orbit.converged, orbit.status
        result = report(model, drive, p, *orbit_samples(orbit))
        phi = math.radians(result["phi_amplitude_deg"]) / ac
        psi = math.radians(result["psi_amplitude_deg"]) / ac
        errors[ac] = (phi / abs(phi_vac) - 1, psi / abs(psi_vac) - 1)
        assert phi / abs(phi_tuned) - 1 > 0.5      # the tuned damping is 2 x the vacuum's
    assert abs(errors[0.001][0]) < 1e-3 and abs(errors[0.001][1]) < 1e-3
    for big, small in ((0.1, 0.01), (0.01, 0.001)):   # first order in the amplitude
        assert abs(errors[small][0]) == pytest.approx(abs(errors[big][0]) / 10, rel=0.2)


def test_the_old_air_key_is_refused_with_its_new_name(tmp_path):
    data = yaml.safe_load((DEVICES / "lf1203.yaml").read_text())
    data["damping"]["flap"] = {"vacuum": "10.02 mN*um*s", "air": "19.60 mN*um*s"}
    path = tmp_path / "old.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"damping\.flap: 'air' is now 'tuned_air'"):
        load_device(path)


def test_tuned_damping_without_its_value_is_a_model_error(tmp_path, lf1203):
    data = yaml.safe_load((DEVICES / "lf1203.yaml").read_text())
    for c in ("flap", "pitch"):
        del data["damping"][c]["tuned_air"]
    path = tmp_path / "no_tuned.yaml"
    path.write_text(yaml.safe_dump(data))
    device = Device.from_config(load_device(path))
    build_model(device, "air", air_model="quasi_steady")        # needs only the vacuum
    with pytest.raises(ModelError, match="damping.flap.tuned_air"):
        build_model(device, "air", air_model="tuned_damping")


def test_devices_without_a_quasi_steady_model_say_so(lf07):
    with pytest.raises(ModelError, match="tuned_damping"):
        build_model(lf07, "air", air_model="quasi_steady")
    build_model(lf07, "vacuum", air_model="quasi_steady")      # does not apply in vacuum
