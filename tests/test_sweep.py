"""Sweeps and exact sensitivities: every sensitivity against central finite differences
of the same model (Richardson-extrapolated, so that the difference itself is accurate to
well below the 1e-5 asked of the sensitivity), a closed form for the re-optimised design,
and the sweep kind end to end (summary, NetCDF, CSV, failed points, warm starts)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from flapopt.problems import KINDS
from flapopt.problems.point_coordinates import device_point
from flapopt.problems.sweep import prepared

from flapopt.parameters import DRIVE_UNITS
from flapopt.study import load_study


def run_study(path: Path, out: Path) -> dict:
    from typer.testing import CliRunner

    from flapopt.cli import app

    result = CliRunner().invoke(app, ["run", str(path), "--out", str(out)])
    assert result.exit_code == 0, result.output
    return json.loads((out / "summary.json").read_text())

DEVICES = Path(__file__).resolve().parents[1] / "configs" / "devices"
ORBIT = {"environment": "air", "kinematics": "linearised",
         "drives": [{"dc": "75 V", "ac": "75 V"}], "frequency": "37 Hz",
         "mesh": {"intervals": 40, "degree": 4}}


def write_study(folder: Path, name: str, settings: dict, device: str = "lf1203.yaml",
                problem: str = "sweep", device_overrides: dict | None = None) -> Path:
    path = folder / f"{name}.yaml"
    study = {"name": name, "device": str(DEVICES / device), "problem": problem,
             "settings": settings}
    if device_overrides:
        study["device_overrides"] = device_overrides
    path.write_text(yaml.safe_dump(study))
    return path


def point_setup(path: Path):
    study = load_study(path, KINDS)
    _, analysis, axes, outputs, wanted = prepared(study)
    return study, analysis, axes, outputs, wanted


def check_against_differences(study, analysis, coords: dict, wanted: list[str],
                              base_drive: dict[str, float], relative: float = 1e-5,
                              step: float = 1e-4) -> int:
    """Compare every reported sensitivity with a Richardson-extrapolated central
    difference (steps h and h/2), each perturbed point re-solved from the base solution.
    Returns how many were compared."""
    device_at = device_point(study, "test")
    device, drive = device_at(coords)
    base = analysis.evaluate(device, drive, None, wanted)
    assert base.ok, base.status
    compared = 0
    for path in wanted:
        value = base_drive[path] if path in DRIVE_UNITS else device.parameters[path]
        differences = []
        for h in (step * abs(value), step * abs(value) / 2):
            pair = []
            for sign in (1, -1):
                if path in DRIVE_UNITS:
                    d, dr = device_at(coords)
                    dr = {**dr, path: value + sign * h}
                else:
                    d, dr = device_at({**coords, path: value + sign * h})
                outcome = analysis.evaluate(d, dr, base.warm, [])
                assert outcome.ok, outcome.status
                pair.append(outcome.outputs)
            differences.append({name: (pair[0][name] - pair[1][name]) / (2 * h)
                                for name in base.sensitivities})
        for name, table in base.sensitivities.items():
            coarse, fine = differences[0][name], differences[1][name]
            extrapolated = (4 * fine - coarse) / 3
            # a floor for derivatives that vanish: 1e-9 of the output per relative change
            floor = 1e-9 * abs(base.outputs[name]) / abs(value)
            assert table[path] == pytest.approx(extrapolated, rel=relative, abs=floor), \
                (name, path, table[path], extrapolated)
            compared += 1
    return compared


def test_orbit_sensitivities_match_finite_differences(tmp_path):
    wanted = ["wing.pitch_hinge.thickness", "transmission.crank_length",
              "actuator.free_length", "drive.frequency", "drive.ac"]
    path = write_study(tmp_path, "orbit", {
        "over": [{"path": "wing.pitch_hinge.width", "values": ["4.857 mm"]}],
        "analysis": {"problem": "periodic", "settings": ORBIT}, "sensitivities": wanted})
    study, analysis, axes, outputs, _ = point_setup(path)
    compared = check_against_differences(
        study, analysis, {"wing.pitch_hinge.width": axes[0].values[0]}, wanted,
        {"drive.frequency": 37.0, "drive.ac": 75.0})
    # phi/psi p-p, phase, mean and peak lift, L/W, power, 4 peak bending ratios + largest,
    # and the drive's: 4 layer fields, their 2 ratios to the limits, reactive power, loss
    assert compared == len(wanted) * 20


def test_orbit_outputs_are_those_of_the_periodic_report(tmp_path):
    """The differentiated observables (collocation quadrature, dense extremes) give the
    same numbers as the periodic kind's report of the same orbit."""
    from flapopt.analysis.orbit_observables import OrbitObservables
    from flapopt.analysis.orbit_report import orbit_samples, report
    from flapopt.analysis.periodic import Drive

    path = write_study(tmp_path, "same", {
        "over": [{"path": "drive.ac", "values": ["75 V"]}],
        "analysis": {"problem": "periodic", "settings": ORBIT}})
    study, analysis, axes, _, _ = point_setup(path)
    outcome = analysis.evaluate(study.device, {}, None, [])
    model, solver, _, observables = next(iter(analysis._built.values()))
    assert isinstance(observables, OrbitObservables)
    p = analysis.settings.bound(study.device).p
    orbit = solver.solve(Drive(37.0, 75.0, 75.0), p, outcome.warm)
    reported = report(model, orbit.drive, p, *orbit_samples(orbit))
    seen = observables.observe_many(orbit, ["pp:phi", "pp:psi", "mean:lift", "peak:lift"])
    assert np.degrees(seen["pp:phi"].value) == pytest.approx(reported["phi_pp_deg"], rel=1e-12)
    assert np.degrees(seen["pp:psi"].value) == pytest.approx(reported["psi_pp_deg"], rel=1e-12)
    assert seen["mean:lift"].value * 1e6 == pytest.approx(reported["mean_lift_uN"], rel=1e-12)
    assert seen["peak:lift"].value * 1e6 == pytest.approx(reported["peak_lift_uN"], rel=1e-12)
    assert outcome.outputs["mean_lift_uN"] == pytest.approx(reported["mean_lift_uN"],
                                                            rel=1e-9)


def test_static_and_linear_sensitivities_match_finite_differences(tmp_path):
    wanted = ["transmission.crank_length", "flexures.A.thickness", "actuator.free_length"]
    static = write_study(tmp_path, "static", {
        "over": [{"path": "wing.pitch_hinge.width", "values": ["4.857 mm"]}],
        "analysis": {"problem": "static",
                     "settings": {"voltage": {"start": "-100 V", "stop": "100 V",
                                              "step": "50 V"}}},
        "sensitivities": wanted})
    linear = write_study(tmp_path, "linear", {
        "over": [{"path": "wing.pitch_hinge.width", "values": ["4.857 mm"]}],
        "analysis": {"problem": "freqresp", "settings": {
            "frequency": {"start": "10 Hz", "stop": "200 Hz"}, "kinematics": "linearised"}},
        "sensitivities": [*wanted, "wing.pitch_hinge.thickness"]})
    for path in (static, linear):
        study, analysis, axes, _, wanted_here = point_setup(path)
        assert check_against_differences(study, analysis, {
            "wing.pitch_hinge.width": axes[0].values[0]}, wanted_here, {}) > 0


OPTIMUM = {
    "environment": "air", "kinematics": "linearised", "drive": {"dc": "0 V", "ac": "200 V"},
    "frequency": "123 Hz", "process": "parylene_membrane",
    "design": [{"path": "wing.pitch_hinge.thickness", "lower": "7.5 um", "upper": "75 um",
                "transform": "log"},
               {"path": "drive.frequency", "lower": "40 Hz", "upper": "400 Hz"}],
    "limits": {"yield_safety_factor": 1.5,
               "buckling": {"safety_factor": 1.5, "end_condition": "fixed-fixed"},
               "max_flap_pp": "90 deg", "max_pitch": "60 deg", "toggle_margin": "5 deg"},
    "mesh": {"intervals": 30, "degree": 4},
    "start": {"start": "40 Hz", "stop": "400 Hz", "points": 37}}


@pytest.mark.parametrize("binding", [None, "max_pitch"])
def test_optimum_sensitivities(tmp_path, binding):
    """The re-optimised design's sensitivities (KKT system at the active set) against
    finite differences of re-solved optima, with and without a binding limit; and a
    closed form: the pitch hinge's stiffness goes as width x thickness^3 (3.1), so when
    the optimiser is free to restore it, the optimal thickness moves with the width as
    dt/dw = -t / (3 w) and the optimum's lift does not move at all. That holds while only
    the hinge's stiffness enters: the redesign's wing is built from layers, so its hinge's
    own mass counts, and the hinge is cut here from a film of negligible density (its
    stiffness and allowed angle those of SUEX) to make the closed form exact."""
    settings = json.loads(json.dumps(OPTIMUM))
    # differences of re-solved optima need solves well below the step (at the default
    # tolerance 1e-8 the 35 deg pitch limit of before left flap_pp within 1e-5 of its
    # bound with a vanishing multiplier, a near-degenerate active set whose differences
    # agreed to 1e-5 or not depending on IPOPT's path; at 30 deg |psi| binds clearly)
    settings["tolerance"] = 1e-11
    if binding:
        settings["limits"]["max_pitch"] = "30 deg"
    wanted = ["wing.pitch_hinge.width", "transmission.crank_length", "drive.ac"]
    path = write_study(tmp_path, "optimum", {
        "over": [{"path": "actuator.width", "values": ["2.0 mm"]}],
        "analysis": {"problem": "optimize", "settings": settings},
        "sensitivities": wanted}, device="lf1203_redesign.yaml", device_overrides={
            "wing.pitch_hinge.material": "weightless SUEX",
            "materials.weightless SUEX": {"youngs_modulus": "2.8 GPa",
                                          "density": "1e-6 kg/m^3",
                                          "yield_strength": "86 MPa"}})
    study, analysis, axes, _, _ = point_setup(path)
    coords = {"actuator.width": axes[0].values[0]}
    device, drive = device_point(study, "test")(coords)
    outcome = analysis.evaluate(device, drive, None, wanted)
    assert outcome.ok, outcome.status
    active = outcome.details["active_constraints"]
    assert bool(active) == bool(binding), active     # a tighter pitch limit makes a limit bind
    table = outcome.sensitivities
    t = outcome.outputs["design.wing.pitch_hinge.thickness"]
    w = device.parameters["wing.pitch_hinge.width"]
    if not binding:
        assert table["design.wing.pitch_hinge.thickness"]["wing.pitch_hinge.width"] == \
            pytest.approx(-t / (3 * w), rel=1e-8)
    check_against_differences(study, analysis, coords, wanted[1:], {"drive.ac": 200.0},
                              relative=1e-5)


def test_sweep_study_writes_grid_with_failed_point(tmp_path):
    """A 2 x 3 sweep over the AC amplitude and the pitch-hinge thickness, one of whose
    thicknesses the schema refuses: that column fails with the schema's reason, the rest
    converge (along each line from the last good neighbour), and the NetCDF grid, the
    tidy CSV and the figure are written."""
    import xarray as xr

    path = write_study(tmp_path, "grid", {
        "over": [{"path": "drive.ac", "values": ["60 V", "75 V"]},
                 {"path": "wing.pitch_hinge.thickness",
                  "values": ["24 um", "-5 um", "27 um"]}],
        "analysis": {"problem": "periodic", "settings": ORBIT},
        "outputs": ["mean_lift_uN", "phi_pp_deg"],
        "sensitivities": ["wing.pitch_hinge.thickness"]})
    out = tmp_path / "out"
    summary = run_study(path, out)
    assert summary["points_total"] == 6 and summary["failed_points"] == 2
    assert summary["complete"] is True
    failed = [pt for pt in summary["points"] if not pt["ok"]]
    assert all("invalid design" in pt["status"] and "thickness" in pt["status"]
               for pt in failed)
    good = [pt for pt in summary["points"] if pt["ok"]]
    # each grid line is a chunk: it starts cold and continues from the last good point
    assert [pt["start"] for pt in good] == ["cold", "neighbour", "cold", "neighbour"]
    for pt in good:
        assert set(pt["sensitivities"]) == {"mean_lift_uN", "phi_pp_deg"}
    data = xr.open_dataset(out / "sweep.nc")
    assert data["mean_lift_uN"].dims == ("drive.ac", "wing.pitch_hinge.thickness")
    assert data["mean_lift_uN"].attrs["units"] == "uN"
    assert data["drive.ac"].attrs["units"] == "V"
    assert np.isnan(data["mean_lift_uN"].values[:, 1]).all()
    assert np.isfinite(data["mean_lift_uN"].values[:, [0, 2]]).all()
    # more drive, more lift; and the grid's values are the summary's
    assert (data["mean_lift_uN"].values[1, [0, 2]] > data["mean_lift_uN"].values[0, [0, 2]]
            ).all()
    by_coords = {(pt["coords"]["drive.ac"], pt["coords"]["wing.pitch_hinge.thickness"]):
                 pt for pt in good}
    value = by_coords[(75.0, data["wing.pitch_hinge.thickness"].values[2])]
    assert value["outputs"]["mean_lift_uN"] == pytest.approx(
        float(data["mean_lift_uN"].values[1, 2]))
    assert data["d_mean_lift_uN_d_wing.pitch_hinge.thickness"].attrs["units"] == "uN/m"
    header = (out / "sweep.csv").read_text().splitlines()[0]
    assert "drive.ac [V]" in header and "mean_lift [uN]" in header
    assert "d(mean_lift)/d(wing.pitch_hinge.thickness) [uN/m]" in header
    assert (out / "sweep.png").stat().st_size > 10_000


@pytest.mark.parametrize("settings, field", [
    ({"over": [{"path": "wing.pitch_hinge.thickness", "values": ["25 um"], "num": 3}]},
     "over.0"),
    ({"over": [{"path": "wing.no_such", "start": "1 mm", "stop": "2 mm", "num": 2}]},
     "over.0"),
    ({"over": [{"path": "wing.pitch_hinge.thickness", "values": ["25 V"]}]},
     "over.0.values.0"),
    ({"outputs": ["mean_thrust"]}, "outputs.0"),
    ({"sensitivities": ["drive.phase"]}, "sensitivities.0"),
    ({"analysis": {"problem": "simulate", "settings": {}}}, "analysis.problem"),
    ({"analysis": {"problem": "periodic", "settings": {**ORBIT, "frequency": {
        "start": "30 Hz", "stop": "40 Hz"}}}, "sensitivities": ["drive.frequency"]},
     "sensitivities.0"),      # over a range the frequency is the branch's own
    ({"analysis": {"problem": "periodic", "settings": {**ORBIT, "drives": [
        {"ac": "10 V"}, {"ac": "20 V"}]}}}, "analysis.settings"),
    ({"analysis": {"problem": "periodic", "settings": {**ORBIT, "mesh": {"intervals": 0}}}},
     "analysis.settings.mesh.intervals"),
    ({"over": [{"path": "drive.ac", "values": ["400 V"]}]}, "over"),
    ({"over": [{"path": "drive.frequency", "values": ["37 Hz"]}],
      "analysis": {"problem": "periodic", "settings": {**ORBIT, "frequency": {
          "start": "30 Hz", "stop": "40 Hz"}}}}, "over"),
])
def test_bad_sweep_settings_exit_2_naming_the_field(tmp_path, settings, field):
    from typer.testing import CliRunner

    from flapopt.cli import app

    base = {"over": [{"path": "wing.pitch_hinge.thickness", "values": ["25 um"]}],
            "analysis": {"problem": "periodic", "settings": ORBIT}}
    path = write_study(tmp_path, "bad", {**base, **settings})
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    assert f"settings.{field}" in result.output, result.output
    assert not (tmp_path / "out").exists()


def test_sensitivity_study_ranks_every_parameter(tmp_path):
    """Every numeric parameter is ranked by |elasticity| = |dy/dp p / y|; a zero-valued
    parameter is normalised by its stated scale, or left unnormalised without one; an
    `absolute` output is dy/d ln p."""
    path = write_study(tmp_path, "sens", {
        "analysis": {"problem": "periodic", "settings": ORBIT},
        "outputs": ["mean_lift_uN", "phi_pp_deg", "phase_deg"], "absolute": ["phase_deg"],
        "scales": {"payload_mass": "10 mg"}}, problem="sensitivity")
    out = tmp_path / "out"
    summary = run_study(path, out)
    study = load_study(path, KINDS)
    parameters = study.device.parameters
    assert summary["ok"]
    for name, entries in summary["ranking"].items():
        assert {e["path"] for e in entries} == set(parameters)
        normalised = [abs(e["normalised"]) for e in entries if e["normalised"] is not None]
        assert normalised == sorted(normalised, reverse=True)
        y = summary["outputs"][name]
        for e in entries:
            p = e["value"]
            if e["path"] == "payload_mass":
                scaled = e["derivative"] * 10e-6
                assert e["normalised"] == pytest.approx(
                    scaled if name == "phase_deg" else scaled / y, rel=1e-12)
            elif p == 0.0:
                assert e["normalised"] is None
            elif name == "phase_deg":
                assert e["normalised"] == pytest.approx(e["derivative"] * p, rel=1e-12)
            else:
                assert e["normalised"] == pytest.approx(e["derivative"] * p / y, rel=1e-12)
    # a payload adds weight but no inertia at the wing: it leaves the orbit alone
    payload = next(e for e in summary["ranking"]["mean_lift_uN"]
                   if e["path"] == "payload_mass")
    assert payload["derivative"] == 0.0
    rows = (out / "sensitivity.csv").read_text().splitlines()
    assert len(rows) == 1 + 3 * len(parameters)
    assert (out / "tornado.png").stat().st_size > 10_000


def test_tolerance_study_statistics_yield_and_sobol(tmp_path):
    """Monte-Carlo statistics and yield recounted from samples.csv; and the Sobol plumbing
    against an independent estimate: for tolerances this small the static flap swing is
    linear in the parameters, so S_i = (dy/dp_i sigma_i)^2 / sum_j (dy/dp_j sigma_j)^2
    with the exact sensitivities."""
    import csv

    static = {"problem": "static", "settings": {"voltage": {"start": "-100 V",
                                                            "stop": "100 V", "step": "100 V"}}}
    tolerances = [{"path": "flexures.A.thickness", "sigma": "0.5 um"},
                  {"path": "actuator.free_length", "sigma": "0.05 mm"},
                  {"path": "transmission.crank_length", "sigma": "1 %"}]
    path = write_study(tmp_path, "tol", {
        "analysis": static, "outputs": ["phi_pp_deg", "x_pp_um"], "tolerances": tolerances,
        "samples": 40, "seed": 3, "sobol": {"samples": 64}, "morris": {"trajectories": 5},
        "spec": [{"output": "phi_pp_deg", "min": 20.0}]}, problem="tolerance")
    out = tmp_path / "out"
    summary = run_study(path, out)
    with (out / "samples.csv").open() as handle:
        rows = [row for row in csv.DictReader(handle) if row["design"] == "monte_carlo"]
    assert len(rows) == 40
    swing = np.array([float(r["phi_pp [deg]"]) for r in rows])
    stats = summary["monte_carlo"]["statistics"]["phi_pp_deg"]
    assert stats["mean"] == pytest.approx(swing.mean(), rel=1e-8)
    assert stats["std"] == pytest.approx(swing.std(ddof=1), rel=1e-6)
    assert summary["yield"]["of_evaluated"] == pytest.approx(np.mean(swing >= 20.0))

    sens_path = write_study(tmp_path, "lin", {
        "analysis": static, "outputs": ["phi_pp_deg"],
        "parameters": [t["path"] for t in tolerances]}, problem="sensitivity")
    ranking = run_study(sens_path, tmp_path / "lin")["ranking"]["phi_pp_deg"]
    derivative = {e["path"]: e["derivative"] for e in ranking}
    sigmas = {t["path"]: s[t["path"]]["sigma"] for t in tolerances
              for s in [{e["path"]: e for e in summary["tolerances"]}]}
    variance = {p: (derivative[p] * sigmas[p]) ** 2 for p in derivative}
    total = sum(variance.values())
    for p, entry in summary["sobol"]["indices"]["phi_pp_deg"].items():
        expected = variance[p] / total
        assert abs(entry["S1"] - expected) <= 2 * entry["S1_conf"] + 0.03, (p, entry, expected)
        assert abs(entry["ST"] - expected) <= 2 * entry["ST_conf"] + 0.03, (p, entry, expected)
    assert set(summary["morris"]["indices"]["phi_pp_deg"]) == set(derivative)
    assert (out / "distributions.png").exists() and (out / "sobol.png").exists()
    import xarray as xr

    data = xr.open_dataset(out / "samples.nc")
    assert data.sizes["sample"] == 40 + 64 * 5 + 5 * 4
    assert data["phi_pp_deg"].attrs["units"] == "deg"


def test_periodic_study_at_one_frequency(tmp_path):
    """`frequency: 37 Hz` solves and traces the one orbit of each drive there; the same
    orbit as the frequency sweep's point at 37 Hz."""
    path = write_study(tmp_path, "one", {**ORBIT, "drives": [{"dc": "75 V", "ac": "75 V"},
                                                            {"dc": "75 V", "ac": "25 V"}]},
                       problem="periodic")
    summary = run_study(path, tmp_path / "out")
    assert summary["frequency_hz"] == 37.0 and summary["converged_points"] == 2
    assert all(pt["verified"] for pt in summary["points"])
    big, small = summary["points"]
    assert big["phi_pp_deg"] > small["phi_pp_deg"]
    # the same orbit reached the other way: continuation in frequency from 36 Hz, traced
    ranged = write_study(tmp_path, "ranged", {
        **ORBIT, "frequency": {"start": "36 Hz", "stop": "38 Hz", "points": 9},
        "trace_frequency": "37 Hz"}, problem="periodic")
    traced = run_study(ranged, tmp_path / "ranged_out")["traces"][0]
    for key in ("phi_pp_deg", "psi_pp_deg", "mean_lift_uN", "phase_deg"):
        assert big[key] == pytest.approx(traced[key], rel=1e-7), key
    assert (tmp_path / "out" / "trace_75VDC_75VAC.csv").exists()
    assert (tmp_path / "out" / "trace.png").exists()


def test_points_near_a_fold_withhold_their_sensitivities(tmp_path, monkeypatch):
    """With the fold margin widened so that the orbit counts as near a fold, its
    sensitivities are withheld and the point says why."""
    from flapopt.problems import orbit_point

    path = write_study(tmp_path, "fold", {
        "over": [{"path": "drive.ac", "values": ["75 V"]}],
        "analysis": {"problem": "periodic", "settings": ORBIT},
        "sensitivities": ["wing.pitch_hinge.thickness"]})
    study, analysis, _, _, wanted = point_setup(path)
    assert analysis.evaluate(study.device, {}, None, wanted).sensitivities
    monkeypatch.setattr(orbit_point, "FOLD_MARGIN", 10.0)
    outcome = analysis.evaluate(study.device, {}, None, wanted)
    assert outcome.ok and outcome.flags == ["near_fold"] and outcome.sensitivities == {}


def test_branch_peak_sensitivities_by_the_envelope_theorem(tmp_path):
    """Over a frequency range a point reports the peaks of its branch, located where the
    exact d/df vanishes; their values' sensitivities (d max_f y / dp = dy/dp at the
    maximising f) against differences of whole re-computed branches."""
    wanted = ["wing.pitch_hinge.thickness", "drive.ac"]
    path = write_study(tmp_path, "branch", {
        "over": [{"path": "wing.pitch_hinge.width", "values": ["4.857 mm"]}],
        "analysis": {"problem": "periodic", "settings": {
            **ORBIT, "frequency": {"start": "33 Hz", "stop": "40 Hz", "points": 15}}},
        "sensitivities": wanted})
    study, analysis, axes, _, _ = point_setup(path)
    compared = check_against_differences(
        study, analysis, {"wing.pitch_hinge.width": axes[0].values[0]}, wanted,
        {"drive.ac": 75.0}, relative=1e-5)
    assert compared == len(wanted) * 4    # flap p-p and amplitude, peak lift, L/W
