"""The calibrate problem kind: bad settings exit 2 naming the field; a run on data made by
the model writes its summary, figure and a calibrated device file every command loads."""

from __future__ import annotations

import json

import pytest
import yaml
from typer.testing import CliRunner

from flapopt.cli import app

from .conftest import DEVICES
from .studies import LF07_INERTIA_FIT

runner = CliRunner()


def _study(tmp_path, **changes):
    study = {"name": "cal", "device": str(DEVICES / "lf07.yaml"), "problem": "calibrate",
             "settings": dict(LF07_INERTIA_FIT)}
    for key, value in changes.items():
        study["settings"][key] = value
    path = tmp_path / "cal.yaml"
    path.write_text(yaml.safe_dump(study))
    return path


BAD = {
    "unknown_path": ({"parameters": [{"path": "wing.colour", "lower": "1", "upper": "2"}]},
                     "settings.parameters.0.path"),
    "no_such_output": ({"measurements": [{"name": "pitch", "kind": "static_gain",
                                          "output": "psi", "value": "1 deg/kV",
                                          "sigma": "1 deg/kV"}]},
                       "settings.measurements.0.output"),
    "sigma_not_positive": ({"measurements": [{"name": "m", "kind": "mode_frequency",
                                              "value": "35 Hz", "sigma": "0 Hz"}]},
                           "settings.measurements.0.sigma"),
    "wrong_unit": ({"measurements": [{"name": "m", "kind": "mode_frequency",
                                      "value": "35 um", "sigma": "1 Hz"}]},
                   "settings.measurements.0.value"),
    "unknown_kind": ({"measurements": [{"name": "m", "kind": "colour", "value": "1",
                                        "sigma": "1"}]}, "settings.measurements.0.kind"),
    "only_checks": ({"measurements": [{"name": "m", "kind": "mode_frequency",
                                       "value": "35 Hz", "sigma": "1 Hz", "role": "check"}]},
                    "settings.measurements"),
    "bounds_reversed": ({"parameters": [{"path": "wing.mass_properties.inertia_yy",
                                         "lower": "3 g*mm^2", "upper": "1 g*mm^2"}]},
                        "settings.parameters.0.upper"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_settings_exit_2_naming_the_field(tmp_path, case):
    changes, field = BAD[case]
    result = runner.invoke(app, ["run", str(_study(tmp_path, **changes)), "--out",
                                 str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    assert field in result.output
    assert not (tmp_path / "out").exists()


def test_a_run_recovers_the_inertia_and_writes_a_loadable_device(tmp_path):
    """The vacuum flap mode of the nominal LF07 (34.987 Hz) fixes J_w: started at 2.4 g
    mm^2, the fit returns 1.80 g mm^2; the static gain (independent of J_w) is a second
    measurement, so there is one degree of freedom."""
    out = tmp_path / "out"
    result = runner.invoke(app, ["run", str(_study(tmp_path)), "--out", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    fitted = summary["parameters"]["wing.mass_properties.inertia_yy"]
    assert fitted["value"] == pytest.approx(1.80e-9, rel=1e-4)
    assert fitted["std_error"] > 0 and not fitted["at_bound"]
    assert summary["degrees_of_freedom"] == 1
    mode = next(m for m in summary["measurements"] if m["name"] == "flap mode")
    assert mode["calibrated"] == pytest.approx(34.98707925, rel=1e-6)
    assert mode["uncalibrated"] < mode["measured"]         # heavier wing at the start
    assert {"calibration.png", "measurements.csv", "parameters.csv",
            "calibrated_device.yaml"} <= {p.name for p in out.iterdir()}
    device = out / "calibrated_device.yaml"
    shown = runner.invoke(app, ["show", str(device), "--json"])
    assert shown.exit_code == 0, shown.output
    assert json.loads(shown.output)["wing.mass_properties.inertia_yy"] == pytest.approx(
        1.80e-9, rel=1e-4)


def test_freqresp_compares_other_devices_side_by_side(tmp_path):
    """A compared device that is the device itself reproduces its results exactly."""
    study = tmp_path / "fr.yaml"
    study.write_text(yaml.safe_dump({
        "name": "fr", "device": str(DEVICES / "lf07.yaml"), "problem": "freqresp",
        "settings": {"frequency": {"start": "10 Hz", "stop": "100 Hz", "points": 91},
                     "compare": {"same": str(DEVICES / "lf07.yaml")}}}))
    result = runner.invoke(app, ["run", str(study), "--out", str(tmp_path / "fr")])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "fr" / "summary.json").read_text())
    for env in ("air", "vacuum"):
        assert summary["compare"]["same"][env] == summary[env]
    header = (tmp_path / "fr" / "freqresp.csv").read_text().splitlines()[0]
    assert "same_air_phi_magnitude [deg/V]" in header
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({
        "name": "fr", "device": str(DEVICES / "lf07.yaml"), "problem": "freqresp",
        "settings": {"frequency": {"start": "10 Hz", "stop": "100 Hz"},
                     "compare": {"missing": "nowhere.yaml"}}}))
    result = runner.invoke(app, ["run", str(bad), "--out", str(tmp_path / "bad")])
    assert result.exit_code == 2 and "settings.compare.missing" in result.output


def test_orbit_measurements_recover_the_pitch_hinge_and_the_force_coefficient(tmp_path):
    """Flap and pitch amplitudes, phase and mean lift of the LF1203 orbit at 75/75 V,
    37 Hz, computed here by the model at t_psi = 25.74 um and C_N = 3.4, are fitted from a
    start at 30 um and 4.0."""
    from flapopt.analysis.collocation import CollocationMesh
    from flapopt.analysis.orbit_observables import OrbitObservables
    from flapopt.analysis.periodic import Drive, PeriodicOrbitSolver
    from flapopt.config import load_device
    from flapopt.device import Device
    from flapopt.models import bind

    bound = bind(Device.from_config(load_device(DEVICES / "lf1203.yaml")), "air",
                 "linearised")
    solver = PeriodicOrbitSolver(bound.model, CollocationMesh(30, 4))
    orbit = solver.solve_from_rest(Drive(37.0, 75.0, 75.0), bound.p, bound.reference)
    observe = OrbitObservables(solver).observe
    deg = 180 / 3.141592653589793
    drive = {"dc": "75 V", "ac": "75 V"}
    measured = [
        {"name": "flap", "kind": "orbit_amplitude", "coordinate": "phi",
         "value": f"{observe(orbit, 'amplitude:phi').value * deg!r} deg", "sigma": "0.5 deg"},
        {"name": "pitch", "kind": "orbit_amplitude", "coordinate": "psi",
         "value": f"{observe(orbit, 'amplitude:psi').value * deg!r} deg", "sigma": "0.5 deg"},
        {"name": "phase", "kind": "orbit_phase",
         "value": f"{observe(orbit, 'phase').value * deg!r} deg", "sigma": "1 deg"},
        {"name": "lift", "kind": "orbit_mean_lift",
         "value": f"{observe(orbit, 'mean:lift').value!r} N", "sigma": "1 uN"}]
    study = tmp_path / "orbit.yaml"
    study.write_text(yaml.safe_dump({
        "name": "orbit", "device": str(DEVICES / "lf1203.yaml"), "problem": "calibrate",
        "settings": {"kinematics": "linearised", "mesh": {"intervals": 30, "degree": 4},
                     "parameters": [
                         {"path": "wing.pitch_hinge.thickness", "lower": "15 um",
                          "upper": "40 um", "initial": "30 um"},
                         {"path": "aerodynamics.normal_force_coefficient", "lower": 2,
                          "upper": 5, "initial": 4}],
                     "measurements": [{**m, "drive": drive, "frequency": "37 Hz"}
                                      for m in measured]}}))
    out = tmp_path / "out"
    result = runner.invoke(app, ["run", str(study), "--out", str(out)])
    assert result.exit_code == 0, result.output
    parameters = json.loads((out / "summary.json").read_text())["parameters"]
    assert parameters["wing.pitch_hinge.thickness"]["value"] == pytest.approx(25.74e-6,
                                                                             rel=1e-6)
    assert parameters["aerodynamics.normal_force_coefficient"]["value"] == pytest.approx(
        3.4, rel=1e-6)
