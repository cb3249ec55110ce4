"""A device that is not a LionFly: the RoboBee-class device (lumped actuator, constant-ratio
transmission), through show, freqresp, periodic and optimize, against closed forms; and
the polynomial transmission."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from flapopt.analysis.linear import Linearizer
from flapopt.analysis.statics import StaticSolver, rest_guess
from flapopt.cli import app
from flapopt.config import load_device, load_device_with_overrides
from flapopt.device import Device
from flapopt.devices.robobee.polynomial import flap_angle
from flapopt.models import build_model
from flapopt.schema import ConfigError

from .conftest import DEVICES, ROOT
from .studies import run_study

runner = CliRunner()
ROBOBEE = DEVICES / "robobee_like.yaml"
# Steinmeyer et al. 2019, Table I (SI)
K_A, M_A, T, J, K_T = 300.0, 25e-6, 2666.0, 51.1e-12, 28.2e-6


@pytest.fixture(scope="module")
def robobee() -> Device:
    return Device.from_config(load_device(ROBOBEE))


def _linear(device: Device, environment: str, locked=()):
    model = build_model(device, environment, air_model="quasi_steady")
    p = model.parameter_vector(device.parameters)
    rest = StaticSolver(model).solve(0.0, p, rest_guess(model, device.parameters))
    assert rest.converged
    system = Linearizer(model).at(rest.q, 0.0, p)
    return system.with_locked([model.coordinates.index(c) for c in locked]), model


def test_pitch_locked_vacuum_flap_mode_is_the_closed_form(robobee):
    expected = math.sqrt((K_A / T**2 + K_T) / (J + M_A / T**2)) / (2 * math.pi)
    assert expected == pytest.approx(180.7, abs=0.05)
    system, _ = _linear(robobee, "vacuum", locked=("psi",))
    modes, _ = system.natural_frequencies()
    assert modes == pytest.approx([expected], rel=1e-9)


def test_freqresp_study_with_pitch_locked_reports_the_closed_form(tmp_path):
    data = yaml.safe_load((ROOT / "configs/studies/robobee_freqresp.yaml").read_text())
    data["device"] = str(ROBOBEE)
    data["settings"].update(locked=["psi"], frequency={"start": "100 Hz", "stop": "250 Hz",
                                                       "points": 151})
    path = tmp_path / "fr.yaml"
    path.write_text(yaml.safe_dump(data))
    result = runner.invoke(app, ["run", str(path), "--out", str(tmp_path / "fr")])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "fr" / "summary.json").read_text())
    expected = math.sqrt((K_A / T**2 + K_T) / (J + M_A / T**2)) / (2 * math.pi)
    assert summary["vacuum"]["modes_hz"] == pytest.approx([expected], rel=1e-9)
    # in air the added flap inertia (computed from the planform) lowers it
    added = Device.from_config(load_device(ROBOBEE)).derived()["wing.added_inertia_yy"]
    in_air = math.sqrt((K_A / T**2 + K_T) / (J + added + M_A / T**2)) / (2 * math.pi)
    assert summary["air"]["modes_hz"] == pytest.approx([in_air], rel=1e-9)


def test_locking_a_coordinate_that_is_not_one_is_refused(tmp_path):
    data = yaml.safe_load((ROOT / "configs/studies/robobee_freqresp.yaml").read_text())
    data["device"] = str(ROBOBEE)
    data["settings"]["locked"] = ["theta"]
    path = tmp_path / "fr.yaml"
    path.write_text(yaml.safe_dump(data))
    result = runner.invoke(app, ["run", str(path), "--out", str(tmp_path / "fr")])
    assert result.exit_code == 2 and "settings.locked" in result.output


def test_lumped_parts_enter_the_model_as_their_closed_forms(robobee):
    """Unlocked, in vacuum: K = diag(k_a/T^2 + k_t, k_psi), M = J_wing + J_spar + m_a/T^2
    on the flap, B = G / T; the mass budget of the device file."""
    system, _ = _linear(robobee, "vacuum")
    d = robobee.derived()
    assert system.K == pytest.approx(np.diag([K_A / T**2 + K_T, d["wing.pitch_hinge.stiffness"]]),
                                     rel=1e-12)
    assert system.M[0, 0] == pytest.approx(J + M_A / T**2, rel=1e-12)
    assert system.M[0, 1] == pytest.approx(d["wing.inertia_xy"], rel=1e-12)
    assert system.B == pytest.approx([0.75e-3 / T, 0.0], rel=1e-12)
    assert d["mass.total"] == pytest.approx((40 + 5 + 0.55 + 40) * 1e-6, rel=1e-12)


def test_a_one_term_polynomial_is_the_constant_ratio(robobee):
    polynomial = Device.from_config(load_device_with_overrides(ROBOBEE, {
        "transmission": {"kind": "polynomial", "coefficients": ["2666 rad/m"],
                         "flap_stiffness": "28.2 uN*m/rad", "mass": "5 mg"}}, "test"))
    a, _ = _linear(robobee, "air")
    b, _ = _linear(polynomial, "air")
    assert b.natural_frequencies()[0] == pytest.approx(a.natural_frequencies()[0], rel=1e-12)


def test_a_nonlinear_polynomial_transmission_is_inverted_exactly():
    coefficients = ["2666 rad/m", "-2e5 rad/m^2", "3e8 rad/m^3"]
    device = Device.from_config(load_device_with_overrides(ROBOBEE, {
        "transmission": {"kind": "polynomial", "coefficients": coefficients,
                         "flap_stiffness": "28.2 uN*m/rad"}}, "test"))
    c = device.config.transmission.coefficients
    assert c == pytest.approx([2666.0, -2e5, 3e8])
    model = build_model(device, "vacuum", "exact")
    p = model.parameter_vector(device.parameters)
    x_index = model.output_names.index("x")
    for phi in np.linspace(-1.0, 1.0, 9):          # +-57 deg, beyond a RoboBee stroke
        x = float(np.asarray(model.outputs([phi, 0.0], [0.0, 0.0], 0.0, p))[x_index, 0])
        assert flap_angle(c, x) == pytest.approx(phi, abs=1e-12)
    linearised = build_model(device, "vacuum", "linearised")
    x_lin = np.asarray(linearised.outputs([0.5, 0.0], [0.0, 0.0], 0.0, p))[x_index, 0]
    assert x_lin == pytest.approx(0.5 / 2666.0, rel=1e-12)


@pytest.mark.parametrize("coefficients, field", [
    (["2666 rad/m", "5 rad/m"], "coefficient 2"),          # wrong unit for c_2
    (["-2666 rad/m"], "c_1"),
    ([], "coefficients"),
])
def test_bad_polynomials_name_the_coefficient(coefficients, field):
    with pytest.raises(ConfigError, match=field):
        load_device_with_overrides(ROBOBEE, {"transmission": {
            "kind": "polynomial", "coefficients": coefficients,
            "flap_stiffness": "28.2 uN*m/rad"}}, "test")


def test_show_periodic_and_optimize_run_on_the_robobee(tmp_path):
    assert runner.invoke(app, ["show", str(ROBOBEE)]).exit_code == 0
    result, summary = run_study(tmp_path, "robobee_periodic", ROBOBEE,
                                drives=[{"dc": "0 V", "ac": "50 V"}], trace_frequency="120 Hz",
                                frequency={"start": "100 Hz", "stop": "140 Hz", "points": 9})
    assert result.exit_code == 0, result.output
    assert summary["complete"] and summary["failed_points"] == 0
    # at 50 VAC the flap resonance stays near the linear air mode (124.7 Hz)
    system, _ = _linear(Device.from_config(load_device(ROBOBEE)), "air")
    first_mode = system.natural_frequencies()[0][0]
    assert summary["flap_resonance_hz"] == pytest.approx(first_mode, rel=0.05)
    assert summary["peak_mean_lift_uN"] > 0

    result, summary = run_study(tmp_path, "robobee_optimize", ROBOBEE,
                                multistart={"starts": 0},
                                design=[{"path": "drive.frequency", "lower": "60 Hz",
                                         "upper": "250 Hz"}],
                                start={"start": "100 Hz", "stop": "160 Hz", "points": 13})
    assert result.exit_code == 0, result.output
    assert summary["verified"]
    assert "flexures.A.buckling" not in {c["constraint"] for c in summary["active_constraints"]}


def test_a_constraint_the_robobee_cannot_provide_is_refused(tmp_path):
    limits = {"yield_safety_factor": 1.5, "toggle_margin": "5 deg"}
    result, summary = run_study(tmp_path, "robobee_optimize", ROBOBEE, limits=limits)
    assert result.exit_code == 2 and summary is None
    assert "toggle_margin" in result.output and "lumped_flap_pitch" in result.output
