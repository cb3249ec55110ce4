import json
import math

import pytest
from typer.testing import CliRunner

from flapopt.cli import app

from .conftest import DEVICES

runner = CliRunner()

REQUIRED = ["actuator.stiffness", "actuator.force_gain", "transmission.r1_0", "transmission.r2",
            "transmission.r3", "transmission.x_eq", "transmission.amplification",
            "flexures.O.stiffness", "flexures.A.stiffness", "flexures.B.stiffness",
            "wing.pitch_hinge.stiffness", "mass.total", "weight"]


def test_show_json_has_the_required_si_keys():
    result = runner.invoke(app, ["show", str(DEVICES / "lf1203.yaml"), "--json"])
    assert result.exit_code == 0, result.output
    values = json.loads(result.output)
    for key in REQUIRED:
        assert isinstance(values[key], float), key
    assert values["transmission.x_eq"] < 1e-3  # SI metres, not micrometres


def test_show_text_names_units():
    result = runner.invoke(app, ["show", str(DEVICES / "lf07.yaml")])
    assert result.exit_code == 0
    assert "uN*m" in result.output and "LF07" in result.output


def test_static_writes_summary_csv_and_figure(tmp_path):
    out = tmp_path / "static"
    result = runner.invoke(app, ["static", str(DEVICES / "lf1203.yaml"), "--voltage",
                                 "-150:150:25", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert {p.name for p in out.iterdir()} == {"summary.json", "static.csv", "static.png",
                                               "config.resolved.json", "manifest.json"}
    summary = json.loads((out / "summary.json").read_text())
    assert summary["failed_points_linear_d31"] == 0
    assert abs(summary["rest_flap_angle_deg"] - 2.5) < 1e-9
    lines = (out / "static.csv").read_text().splitlines()
    assert lines[0].startswith("voltage [V],phi_linear [deg],x_linear [um]")
    assert len(lines) == 1 + 13


def test_static_of_a_clapping_device_reports_the_tbeam_tip(tmp_path):
    out = tmp_path / "psnav_static"
    result = runner.invoke(app, ["static", str(DEVICES / "psnav.yaml"), "--voltage",
                                 "-100:100:50", "--out", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert "failed_points_quadratic_d31" not in summary
    # the flap angle is the T-beam tip over the lever arm L_G (small angles)
    gain = summary["actuator_gain_um_per_kV"] * 1e-9 / 1.68e-3
    assert summary["flap_gain_deg_per_kV"] == pytest.approx(math.degrees(gain) * 1e3,
                                                            rel=1e-9)
