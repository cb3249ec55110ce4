"""Study inputs refused before anything is computed: sweep, tolerance, sensitivity,
calibrate and optimize settings that can be checked against the device and the inner
analysis are refused when the study is loaded, with exit 2 and one `error:` line naming
the field by its config path; no traceback, nothing written, nothing deleted, no process
started, and the problem kind's `run` never reached."""

from __future__ import annotations

import json
import multiprocessing

import pytest
import yaml
from flapopt.problems import KINDS
from typer.testing import CliRunner

from flapopt.cli import app

from .conftest import DEVICES
from .refusals import assert_refused, tree, write_inputs
from .studies import LF07_INERTIA_FIT

runner = CliRunner()
LF1203 = DEVICES / "lf1203.yaml"
LF07 = DEVICES / "lf07.yaml"
RECTANGULAR = DEVICES / "lf1203_rectangular.yaml"

STATIC = {"problem": "static", "settings": {"voltage": {"start": "-10 V", "stop": "10 V",
                                                        "step": "10 V"}}}
ORBIT = {"problem": "periodic", "settings": {
    "environment": "air", "kinematics": "linearised", "drives": [{"dc": "75 V", "ac": "75 V"}],
    "frequency": "37 Hz", "mesh": {"intervals": 10, "degree": 3}}}
FREQRESP = {"problem": "freqresp", "settings": {"environments": ["air"],
                                                "frequency": {"start": "10 Hz",
                                                              "stop": "200 Hz"}}}
DESCRIBING = {"problem": "describing", "settings": {"drive": {"dc": "75 V", "ac": "75 V"}}}
#: an optimum re-found at every point: the frequency and a hinge thickness (with a tied
#: one) designed
OPTIMUM = {"problem": "optimize", "settings": {
    "environment": "air", "kinematics": "linearised", "drive": {"dc": "0 V", "ac": "50 V"},
    "frequency": "40 Hz", "mesh": {"intervals": 10, "degree": 3},
    "design": [{"path": "drive.frequency", "lower": "10 Hz", "upper": "200 Hz"},
               {"path": "flexures.A.thickness", "lower": "20 um", "upper": "40 um",
                "tied": ["flexures.B.thickness"]}]}}
#: the optimum with its AC amplitude designed up to 100 V: with the study's 0 V DC the
#: bounds keep |dc| + |ac| within the 150 V rating, so its NLP has no rating constraint
OPTIMUM_AC = {"problem": "optimize", "settings": {
    **OPTIMUM["settings"], "design": [{"path": "drive.ac", "lower": "10 V", "upper": "100 V"}]}}
THICKNESS = {"path": "flexures.A.thickness", "values": ["22 um", "24 um"]}
TOLERANCES = [{"path": "flexures.A.thickness", "sigma": "0.5 um"},
              {"path": "actuator.free_length", "sigma": "0.05 mm"}]
#: eleven numeric parameters of LF1203, for a Saltelli design of 13 devices per sample
ELEVEN = ["flexures.O.thickness", "flexures.A.thickness", "flexures.B.thickness",
          "flexures.O.width", "flexures.A.width", "flexures.B.width", "flexures.O.length",
          "flexures.A.length", "actuator.free_length", "actuator.width",
          "transmission.crank_length"]
FIT = LF07_INERTIA_FIT["parameters"]
MODE, GAIN = LF07_INERTIA_FIT["measurements"]
DESIGN = {"environment": "air", "kinematics": "linearised", "drive": {"dc": "0 V", "ac": "100 V"},
          "frequency": "120 Hz", "mesh": {"intervals": 10, "degree": 3},
          "design": [{"path": "drive.frequency", "lower": "40 Hz", "upper": "400 Hz"}]}


def sweep(over=None, analysis=None, device=LF1203, **more) -> tuple:
    return device, "sweep", {"over": over or [THICKNESS], "analysis": analysis or STATIC,
                             **more}


def tolerance(device=LF1203, **more) -> tuple:
    settings = {"analysis": STATIC, "tolerances": TOLERANCES, "outputs": ["phi_pp_deg"],
                "samples": 4}
    return device, "tolerance", {**settings, **more}


#: the frequency tuned per device about the orbit's 37 Hz
TUNE = {"variables": [{"path": "drive.frequency", "lower": "30 Hz", "upper": "45 Hz"}]}
#: the hinges of one SUEX film
FILM = ["flexures.O.thickness", "flexures.A.thickness", "flexures.B.thickness"]
TOLERANCE_PATHS = [t["path"] for t in TOLERANCES]


def correlated(names=None, matrix=None, **more) -> tuple:
    """The tolerances of TOLERANCES and a crank length, the first two correlated."""
    return tolerance(tolerances=[*TOLERANCES, {"path": "transmission.crank_length",
                                               "sigma": "1 %"}],
                     correlations=[{"tolerances": names or TOLERANCE_PATHS,
                                    "matrix": matrix or [[1, 0.5], [0.5, 1]]}], **more)


def sensitivity(**more) -> tuple:
    return LF1203, "sensitivity", {"analysis": STATIC, "outputs": ["phi_pp_deg"], **more}


def calibrate(parameters=None, measurements=None, **more) -> tuple:
    return LF07, "calibrate", {"parameters": parameters or FIT,
                               "measurements": measurements or [MODE, GAIN], **more}


def mode(**changes) -> list[dict]:
    return [{**MODE, **changes}, GAIN]


def optimize(**more) -> tuple:
    return DEVICES / "lf1203_redesign.yaml", "optimize", {**DESIGN, **more}


#: case -> ((device, problem kind, settings), the config path the message names)
CASES: dict[str, tuple[tuple, str]] = {
    # sweep axes: paths
    "axis_path_not_in_the_device": (sweep([{"path": "wing.no_such", "values": ["1 mm"]}]),
                                    "settings.over.0.path"),
    "axis_path_into_a_list": (sweep([{"path": "wing.planform.radius.3",
                                      "values": ["1 mm", "2 mm"]}]), "settings.over.0.path"),
    "axis_over_a_designed_frequency": (
        sweep([{"path": "drive.frequency", "values": ["30 Hz", "40 Hz"]}], OPTIMUM),
        "settings.over.0.path"),
    "axis_over_a_designed_parameter": (
        sweep([{"path": "flexures.A.thickness", "values": ["25 um", "30 um"]}], OPTIMUM),
        "settings.over.0.path"),
    "axis_over_a_tied_parameter": (
        sweep([{"path": "flexures.B.thickness", "values": ["25 um", "30 um"]}], OPTIMUM),
        "settings.over.0.path"),
    "drive_axis_on_static": (sweep([{"path": "drive.ac", "values": ["10000 V", "20000 V"]}]),
                             "settings.over.0.path"),
    "drive_axis_on_freqresp": (sweep([{"path": "drive.dc", "values": ["10 V", "20 V"]}],
                                     FREQRESP), "settings.over.0.path"),
    "frequency_axis_on_describing": (
        sweep([{"path": "drive.frequency", "values": ["30 Hz", "40 Hz"]}], DESCRIBING),
        "settings.over.0.path"),
    "drive_axis_beyond_the_rating": (
        sweep([{"path": "drive.ac", "values": ["10000 V", "20000 V"]}], ORBIT),
        "settings.over"),
    "drive_axis_beyond_the_rating_with_a_designed_ac": (
        sweep([{"path": "drive.dc", "values": ["50 V", "100 V"]}], OPTIMUM_AC),
        "settings.over"),
    # sweep axes: values
    "non_numeric_value": (sweep([{"path": "flexures.A.thickness", "values": ["abc"]}]),
                          "settings.over.0.values.0"),
    "boolean_value": (sweep([{"path": "flexures.A.thickness", "values": [True]}]),
                      "settings.over.0.values.0"),
    "list_as_value": (sweep([{"path": "flexures.A.thickness", "values": [[1, 2]]}]),
                      "settings.over.0.values.0"),
    "num_true": (sweep([{"path": "flexures.A.thickness", "start": "20 um", "stop": "30 um",
                         "num": True}]), "settings.over.0.num"),
    "num_not_an_integer": (sweep([{"path": "flexures.A.thickness", "start": "20 um",
                                   "stop": "30 um", "num": 2.5}]), "settings.over.0.num"),
    "num_one_dropping_stop": (sweep([{"path": "flexures.A.thickness", "start": "20 um",
                                      "stop": "30 um", "num": 1}]), "settings.over.0.num"),
    "start_equal_to_stop": (sweep([{"path": "flexures.A.thickness", "start": "20 um",
                                    "stop": "0.02 mm", "num": 3}]), "settings.over.0.stop"),
    "value_twice_in_si": (sweep([{"path": "flexures.A.thickness",
                                  "values": ["25 um", "0.025 mm"]}]),
                          "settings.over.0.values.1"),
    "config_value_twice": (sweep([{"path": "actuator.piezo_material",
                                   "values": ["PZT-5H", "PZT-5H"]}]),
                           "settings.over.0.values.1"),
    "config_value_the_schema_refuses": (sweep([{"path": "actuator.piezo_material",
                                                "values": ["PZT-5H", "PZT-8"]}]),
                                        "settings.over.0.values.1"),
    "zero_drive_frequency": (sweep([{"path": "drive.frequency", "values": ["0 Hz", "30 Hz"]}],
                                   ORBIT), "settings.over.0.values.0"),
    # sweep: executor and inner settings
    "serial_with_workers": (sweep(executor={"kind": "serial", "workers": 4}),
                            "settings.executor.workers"),
    "serial_with_scheduler": (sweep(executor={"scheduler": "tcp://127.0.0.1:8786"}),
                              "settings.executor.scheduler"),
    "scheduler_and_workers": (sweep(executor={"kind": "dask", "workers": 3,
                                              "scheduler": "tcp://127.0.0.1:8786"}),
                              "settings.executor.workers"),
    "inner_executor": (sweep(analysis={**ORBIT, "settings": {**ORBIT["settings"],
                                                             "executor": {"kind": "dask"}}}),
                       "settings.analysis.settings.executor"),
    "inner_pareto": (sweep([{"path": "flexures.O.thickness", "values": ["25 um"]}],
                           {**OPTIMUM, "settings": {**OPTIMUM["settings"],
                                                    "pareto": {"points": 3}}}),
                     "settings.analysis.settings.pareto"),
    "inner_compare": (sweep(analysis={**FREQRESP, "settings": {
        **FREQRESP["settings"], "compare": {"other": str(LF1203)}}}),
        "settings.analysis.settings.compare"),
    "outputs_twice": (sweep(outputs=["phi_pp_deg", "phi_pp_deg"]), "settings.outputs"),
    "sensitivities_twice": (sweep(sensitivities=["payload_mass", "payload_mass"]),
                            "settings.sensitivities"),
    # tolerance
    "seed_negative": (tolerance(seed=-1), "settings.seed"),
    "seed_beyond_32_bits": (tolerance(seed=2**32), "settings.seed"),
    "seed_boolean": (tolerance(seed=True), "settings.seed"),
    "sobol_one_sample": (tolerance(sobol={"samples": 1}), "settings.sobol.samples"),
    "sobol_not_a_power_of_two": (tolerance(sobol={"samples": 12}), "settings.sobol.samples"),
    "sobol_too_few_to_bootstrap": (tolerance(sobol={"samples": 4}), "settings.sobol.samples"),
    "morris_one_trajectory": (tolerance(morris={"trajectories": 1}),
                              "settings.morris.trajectories"),
    "morris_odd_levels": (tolerance(morris={"trajectories": 6, "levels": 5}),
                          "settings.morris.levels"),
    "monte_carlo_beyond_the_bound": (tolerance(samples=100_000, sobol={"samples": 64}),
                                     "settings.samples"),
    "sobol_beyond_the_bound": (tolerance(samples=2, sobol={"samples": 8192}, tolerances=[
        {"path": path, "sigma": "1 %"} for path in ELEVEN]), "settings.sobol.samples"),
    "nothing_to_evaluate": (tolerance(samples=0), "settings.samples"),
    "one_sample": (tolerance(samples=1), "settings.samples"),
    "spec_min_above_max": (tolerance(spec=[{"output": "phi_pp_deg", "min": 2.0, "max": 1.0}]),
                           "settings.spec.0.max"),
    "spec_without_a_bound": (tolerance(spec=[{"output": "phi_pp_deg"}]), "settings.spec.0"),
    "spec_without_monte_carlo": (tolerance(samples=0, sobol={"samples": 8}, spec=[
        {"output": "phi_pp_deg", "min": 1.0}]), "settings.spec"),
    "tolerance_on_a_designed_parameter": (tolerance(
        analysis=OPTIMUM, outputs=["lift_to_weight"],
        tolerances=[{"path": "flexures.B.thickness", "sigma": "1 um"}]),
        "settings.tolerances.0.path"),
    # tolerance: one draw over several paths, correlation groups
    "tolerance_path_and_paths": (tolerance(tolerances=[{
        "path": "flexures.A.thickness", "paths": FILM, "sigma": "0.5 um"}]),
        "settings.tolerances.0"),
    "tolerance_paths_of_one": (tolerance(tolerances=[{"paths": FILM[:1], "sigma": "0.5 um"}]),
                               "settings.tolerances.0.paths"),
    "tolerance_paths_not_in_the_device": (tolerance(tolerances=[{
        "paths": [*FILM[:2], "flexures.C.thickness"], "sigma": "0.5 um"}]),
        "settings.tolerances.0.paths.2"),
    "tolerance_paths_of_other_units": (tolerance(tolerances=[{
        "paths": [FILM[0], "transmission.initial_flap_angle"], "sigma": "0.5 um"}]),
        "settings.tolerances.0.sigma"),
    "tolerance_path_twice_over_paths": (tolerance(tolerances=[
        {"paths": FILM, "sigma": "0.5 um"}, {"path": FILM[1], "sigma": "0.5 um"}]),
        "settings.tolerances"),
    "tolerance_name_twice": (tolerance(tolerances=[
        {"path": FILM[0], "sigma": "0.5 um", "name": "film"},
        {"path": FILM[1], "sigma": "0.5 um", "name": "film"}]), "settings.tolerances.1.name"),
    "correlation_of_an_unknown_tolerance": (correlated(["flexures.A.thickness", "film"]),
                                            "settings.correlations.0.tolerances.1"),
    "correlation_not_symmetric": (correlated(matrix=[[1, 0.5], [0.4, 1]]),
                                  "settings.correlations.0.matrix"),
    "correlation_diagonal_not_one": (correlated(matrix=[[1, 0.5], [0.5, 0.9]]),
                                     "settings.correlations.0.matrix"),
    "correlation_beyond_one": (correlated(matrix=[[1, 1.5], [1.5, 1]]),
                               "settings.correlations.0.matrix"),
    "correlation_not_semi_definite": (correlated(
        [*TOLERANCE_PATHS, "transmission.crank_length"],
        [[1, 0.9, -0.9], [0.9, 1, 0.9], [-0.9, 0.9, 1]]), "settings.correlations.0.matrix"),
    "correlation_of_the_wrong_size": (correlated(matrix=[[1, 0.5, 0], [0.5, 1, 0], [0, 0, 1]]),
                                      "settings.correlations.0.matrix"),
    "correlation_of_a_uniform_tolerance": (tolerance(
        tolerances=[TOLERANCES[0], {**TOLERANCES[1], "distribution": "uniform", "sigma": None,
                                    "half_width": "0.05 mm"}],
        correlations=[{"tolerances": TOLERANCE_PATHS, "matrix": [[1, 0.5], [0.5, 1]]}]),
        "settings.correlations.0.tolerances.1"),
    "correlation_of_a_tolerance_twice": (correlated(
        [TOLERANCE_PATHS[0], TOLERANCE_PATHS[0]]), "settings.correlations.0.tolerances.1"),
    "tolerance_in_two_correlations": (tolerance(
        tolerances=[*TOLERANCES, {"path": "transmission.crank_length", "sigma": "1 %"}],
        correlations=[{"tolerances": TOLERANCE_PATHS, "matrix": [[1, 0.5], [0.5, 1]]},
                      {"tolerances": [TOLERANCE_PATHS[1], "transmission.crank_length"],
                       "matrix": [[1, 0.5], [0.5, 1]]}]),
        "settings.correlations.1.tolerances.0"),
    # per-device tuning of the drive
    "tune_a_frequency_range": (tolerance(analysis={**ORBIT, "settings": {
        **ORBIT["settings"], "frequency": {"start": "30 Hz", "stop": "40 Hz"}}},
        tune=TUNE), "settings.tune"),
    "tune_without_a_periodic_analysis": (tolerance(tune=TUNE), "settings.tune"),
    "tune_start_outside_the_bounds": (tolerance(analysis=ORBIT, tune={"variables": [
        {"path": "drive.frequency", "lower": "40 Hz", "upper": "45 Hz"}]}),
        "settings.tune.variables.0"),
    "tune_bounds_reversed": (tolerance(analysis=ORBIT, tune={"variables": [
        {"path": "drive.ac", "lower": "75 V", "upper": "10 V"}]}),
        "settings.tune.variables.0.upper"),
    "tune_frequency_not_positive": (tolerance(analysis=ORBIT, tune={"variables": [
        {"path": "drive.frequency", "lower": "-5 Hz", "upper": "45 Hz"}]}),
        "settings.tune.variables.0.lower"),
    "tune_bound_without_a_unit": (tolerance(analysis=ORBIT, tune={"variables": [
        {"path": "drive.ac", "lower": 10, "upper": "75 V"}]}),
        "settings.tune.variables.0.lower"),
    "tune_not_a_drive_setting": (tolerance(analysis=ORBIT, tune={"variables": [
        {"path": "drive.phase", "lower": "0 deg", "upper": "10 deg"}]}),
        "settings.tune.variables.0.path"),
    "tune_a_setting_twice": (tolerance(analysis=ORBIT, tune={"variables": [
        TUNE["variables"][0], TUNE["variables"][0]]}), "settings.tune.variables"),
    "track_with_the_amplitude": (tolerance(analysis=ORBIT, tune={"track": "lift_peak",
        "variables": [*TUNE["variables"], {"path": "drive.ac", "lower": "10 V",
                                           "upper": "75 V"}]}), "settings.tune.variables"),
    "track_and_an_objective": (tolerance(analysis=ORBIT, tune={
        **TUNE, "track": "lift_peak", "objective": "lift"}), "settings.tune.objective"),
    "tune_a_limit_no_provider_serves": (tolerance(analysis=ORBIT, tune={
        **TUNE, "limits": {"max_wing_tip_deflection": 0.1}}), "settings.tune.limits"),
    "sweep_over_a_tuned_setting": (sweep([{"path": "drive.frequency",
                                           "values": ["35 Hz", "36 Hz"]}], ORBIT, tune=TUNE),
                                   "settings.over.0.path"),
    "sensitivities_of_a_tuned_point": (sweep(analysis=ORBIT, tune=TUNE,
                                             sensitivities=["flexures.A.thickness"]),
                                       "settings.sensitivities.0"),
    "tolerance_serial_with_workers": (tolerance(executor={"workers": 2}),
                                      "settings.executor.workers"),
    # sensitivity
    "scale_of_an_unknown_path": (sensitivity(scales={"wing.no_such": "1 mm"}),
                                 "settings.scales.wing.no_such"),
    "scale_zero": (sensitivity(scales={"payload_mass": "0 mg"}), "settings.scales.payload_mass"),
    "scale_negative": (sensitivity(scales={"payload_mass": "-2 mg"}),
                       "settings.scales.payload_mass"),
    "scale_of_a_nonzero_parameter": (sensitivity(scales={"flexures.A.thickness": "1 um"}),
                                     "settings.scales.flexures.A.thickness"),
    "absolute_not_an_output": (sensitivity(absolute=["x_pp_um"]), "settings.absolute.0"),
    "no_parameters": (sensitivity(parameters=[]), "settings.parameters"),
    "parameter_twice": (sensitivity(parameters=["payload_mass", "payload_mass"]),
                        "settings.parameters"),
    # calibrate
    "prior_outside_the_bounds": (calibrate([{**FIT[0], "prior": {"value": "5 g*mm^2",
                                                                  "sigma": "1 g*mm^2"}}]),
                                 "settings.parameters.0.prior.value"),
    "mode_at_zero_hz": (calibrate(measurements=mode(value="0 Hz")),
                        "settings.measurements.0.value"),
    "mode_at_negative_hz": (calibrate(measurements=mode(value="-35 Hz")),
                            "settings.measurements.0.value"),
    "mode_at_a_gigahertz": (calibrate(measurements=mode(value="1e9 Hz")),
                            "settings.measurements.0.value"),
    "resonance_at_a_gigahertz": (calibrate(measurements=mode(
        kind="resonance", output="phi", value="1e9 Hz")), "settings.measurements.0.value"),
    "bode_at_a_gigahertz": (calibrate(measurements=mode(
        kind="bode_magnitude", output="phi", value="0.2 deg/V", sigma="0.01 deg/V",
        frequency="1e9 Hz")), "settings.measurements.0.frequency"),
    "negative_magnitude": (calibrate(measurements=mode(
        kind="bode_magnitude", output="phi", value="-0.2 deg/V", sigma="0.01 deg/V",
        frequency="30 Hz")), "settings.measurements.0.value"),
    "frequency_the_kind_ignores": (calibrate(measurements=mode(frequency="35 Hz")),
                                   "settings.measurements.0.frequency"),
    "drive_the_kind_ignores": (calibrate(measurements=mode(drive={"dc": "0 V", "ac": "10 V"})),
                               "settings.measurements.0.drive"),
    "calibration_seed_negative": (calibrate(multistart={"starts": 2, "seed": -1}),
                                  "settings.multistart.seed"),
    "calibration_starts_boolean": (calibrate(multistart={"starts": True}),
                                   "settings.multistart.starts"),
    # optimize: refused before the main solve
    "optimize_seed_negative": (optimize(multistart={"starts": 2, "seed": -1}),
                               "settings.multistart.seed"),
    "optimize_seed_boolean": (optimize(multistart={"starts": 2, "seed": False}),
                              "settings.multistart.seed"),
    "optimize_starts_not_an_integer": (optimize(multistart={"starts": 2.0}),
                                       "settings.multistart.starts"),
    "optimize_serial_with_workers": (optimize(executor={"kind": "serial", "workers": 2}),
                                     "settings.executor.workers"),
    "exact_kinematics_checked_again": (optimize(kinematics="exact",
                                                check_exact_kinematics=True),
                                       "settings.check_exact_kinematics"),
    # the inner kinds' own lists
    "environment_twice": (sweep(analysis={**FREQRESP, "settings": {
        **FREQRESP["settings"], "environments": ["air", "air"]}}),
        "settings.analysis.settings.environments"),
    "max_points_at_one_frequency": (sweep(analysis={**ORBIT, "settings": {
        **ORBIT["settings"], "max_points": 50}}), "settings.analysis.settings.max_points"),
    "max_points_of_natural_continuation": (sweep(analysis={**ORBIT, "settings": {
        **ORBIT["settings"], "frequency": {"start": "30 Hz", "stop": "40 Hz"},
        "continuation": "natural", "max_points": 50}}),
        "settings.analysis.settings.max_points"),
    "no_environment": (sweep(analysis={**FREQRESP, "settings": {
        **FREQRESP["settings"], "environments": []}}),
        "settings.analysis.settings.environments"),
}


def test_at_least_sixty_cases():
    assert len(CASES) >= 60


@pytest.mark.parametrize("case", sorted(CASES))
def test_refused_before_anything_is_computed(case, tmp_path, monkeypatch):
    (device, problem, settings), named = CASES[case]
    study = {"name": "probe", "device": str(device), "problem": problem, "settings": settings}
    write_inputs(tmp_path, {"s.yaml": yaml.safe_dump(study)})
    monkeypatch.chdir(tmp_path)

    def computing(study):
        raise AssertionError(f"{problem}.solve reached: the input was not refused at load")

    monkeypatch.setattr(KINDS[problem], "solve", computing)
    before = tree(tmp_path)
    result = runner.invoke(app, ["run", "s.yaml"])
    assert_refused(result.exit_code, result.output, named, before, tmp_path, result.exception)
    assert not multiprocessing.active_children()


def _run(tmp_path, name: str, problem: str, settings: dict, **study) -> dict:
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump({"name": name, "device": str(LF1203), "problem": problem,
                                    "settings": settings, **study}))
    result = runner.invoke(app, ["run", str(path), "--out", str(tmp_path / name)])
    assert result.exit_code == 0, result.output
    return json.loads((tmp_path / name / "summary.json").read_text())


def test_a_third_axis_of_config_values_is_drawn(tmp_path):
    """An axis over a config entry that is not a number (a material) is swept as written:
    grid, table and figure, whichever axis it is."""
    summary = _run(tmp_path, "materials", "sweep", {
        "over": [THICKNESS, {"path": "flexures.B.thickness", "values": ["22 um", "26 um"]},
                 {"path": "actuator.piezo_material", "values": ["PZT-5H", "Si"]}],
        "analysis": STATIC})
    assert summary["converged_points"] == 8
    assert (tmp_path / "materials" / "sweep.png").stat().st_size > 10_000


def test_morris_effects_are_taken_on_the_grid_that_was_sampled(tmp_path):
    """For tolerances this small the static swing is linear in the parameters, so every
    elementary effect of parameter i over its screening range (+- 2 sigma) is
    dy/dp_i x 4 sigma_i, with dy/dp_i the exact sensitivity: mu* must be that on a
    6-level grid (an analysis on SALib's default 4 levels would give 0.9 of it)."""
    tolerances = [{"path": "flexures.A.thickness", "sigma": "0.05 um"},
                  {"path": "actuator.free_length", "sigma": "0.005 mm"}]
    summary = _run(tmp_path, "morris", "tolerance", {
        "analysis": STATIC, "tolerances": tolerances, "outputs": ["phi_pp_deg"],
        "samples": 2, "morris": {"trajectories": 5, "levels": 6}})
    ranking = _run(tmp_path, "slopes", "sensitivity", {
        "analysis": STATIC, "outputs": ["phi_pp_deg"],
        "parameters": [t["path"] for t in tolerances]})["ranking"]["phi_pp_deg"]
    slope = {e["path"]: e["derivative"] for e in ranking}
    sigma = {t["path"]: t["sigma"] for t in summary["tolerances"]}
    for path, entry in summary["morris"]["indices"]["phi_pp_deg"].items():
        expected = abs(slope[path]) * 4 * sigma[path]
        assert entry["mu_star"] == pytest.approx(expected, rel=1e-2), path
        assert entry["sigma"] == pytest.approx(0.0, abs=1e-2 * expected)


def test_indices_of_an_output_constant_over_the_samples_are_not_reported(tmp_path):
    """A payload adds weight, not stiffness: the static swing does not change with it, so
    there is no variance to apportion and no Sobol index to report (not 0 +- 0)."""
    summary = _run(tmp_path, "constant", "tolerance", {
        "analysis": STATIC, "outputs": ["phi_pp_deg", "x_pp_um"], "samples": 0,
        "tolerances": [{"path": "payload_mass", "distribution": "uniform",
                        "half_width": "1 mg"}], "sobol": {"samples": 8}},
        device_overrides={"payload_mass": "5 mg"})
    sobol = summary["sobol"]
    assert sobol["failed"] == 0
    assert sobol["indices"] == {"phi_pp_deg": None, "x_pp_um": None}
    assert set(sobol["notes"]) == {"phi_pp_deg", "x_pp_um"}
    assert all("the same at every sample" in note for note in sobol["notes"].values())
