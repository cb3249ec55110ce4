"""The Python interface (`import flapopt as fo`): loading and building with the YAML
loader's validation, the same NLP as the CLI's, runs in memory and into folders, typed
results, every committed result read back and its study loaded again."""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import threading
from pathlib import Path

import numpy as np
import pytest
import yaml
from flapopt.problems import KINDS
from typer.testing import CliRunner

import flapopt as fo
from flapopt.cli import app
from flapopt.documents import given_values
from flapopt.results import config_hash, to_json
from flapopt.typed_results import RESULT_TYPES, StudyResult, unit_of

ROOT = Path(__file__).resolve().parents[1]
DEVICES = ROOT / "configs" / "devices"
STUDIES = ROOT / "configs" / "studies"
RESULTS = sorted(p.parent for p in (ROOT / "results").glob("*/summary.json"))


def _plain(value):
    return json.loads(to_json(value))


# -- loading -------------------------------------------------------------------------------

def test_import_flapopt_is_light_and_names_the_api():
    """The API is imported when first used: `import flapopt` alone pulls in no CasADi
    (the command line's --version starts at once)."""
    import subprocess
    import sys

    code = "import sys, flapopt; print('casadi' in sys.modules, 'flapopt.api' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "False"]
    assert sorted(fo.__all__) == sorted(["__version__", *fo._PUBLIC])
    for name in fo._PUBLIC:
        assert getattr(fo, name) is not None


def test_a_pint_quantity_a_unit_string_and_a_keyword_override_give_the_same_device():
    path = DEVICES / "lf1203.yaml"
    by_text = fo.load_device(path, {"wing.pitch_hinge.width": "2 mm"})
    by_quantity = fo.load_device(path, {"wing.pitch_hinge.width": fo.ureg.Quantity(2, "mm")})
    by_keyword = fo.load_device(path, wing__pitch_hinge__width="2000 um")
    assert by_text.parameters["wing.pitch_hinge.width"] == 2e-3
    assert by_quantity.parameters == by_text.parameters == by_keyword.parameters


def test_a_quantity_of_another_pint_registry_is_read_by_its_unit():
    import pint

    other = pint.UnitRegistry()
    device = fo.load_device(DEVICES / "lf1203.yaml",
                            {"wing.pitch_hinge.width": other.Quantity(0.08, "inch")})
    assert device.parameters["wing.pitch_hinge.width"] == pytest.approx(0.08 * 0.0254,
                                                                        rel=1e-15)


def test_bad_values_are_refused_as_the_yaml_loader_refuses_them():
    with pytest.raises(fo.ConfigError, match=r"wing\.pitch_hinge\.width.*with a unit"):
        fo.load_device(DEVICES / "lf1203.yaml", {"wing.pitch_hinge.width": 0.002})
    with pytest.raises(fo.ConfigError, match=r"wing\.pitch_hinge\.width.*a length"):
        fo.load_device(DEVICES / "lf1203.yaml", {"wing.pitch_hinge.width": "2 Hz"})
    device = fo.load_device(DEVICES / "lf1203.yaml")
    with pytest.raises(fo.ConfigError, match=r"^<periodic>: settings\.frequency: "):
        fo.build_study("periodic", {"drives": [{"ac": "50 V"}], "frequency": "36 V"},
                 device=device)
    with pytest.raises(fo.ConfigError, match=r"settings\.typo: unknown key"):
        fo.build_study("periodic", {"drives": [{"ac": "50 V"}], "frequency": "36 Hz",
                              "typo": 1}, device=device)


def test_a_device_document_gives_the_device_of_its_file():
    path = DEVICES / "lf1203.yaml"
    from_file = fo.load_device(path)
    from_document = fo.load_device(yaml.safe_load(path.read_text()))
    assert from_document.parameters == from_file.parameters
    again = fo.load_device(from_file, {"wing.pitch_hinge.width": "2 mm"})
    assert again.origin.path == path.resolve()
    assert again.parameters["wing.pitch_hinge.width"] == 2e-3


def test_a_study_built_in_python_is_the_study_file_it_states():
    """The study of lf1203_periodic.yaml built from its settings and device in Python
    resolves to what the file resolves to (settings, device, overrides)."""
    from_file = fo.load_study(STUDIES / "lf1203_periodic.yaml")
    document = yaml.safe_load((STUDIES / "lf1203_periodic.yaml").read_text())
    built = fo.build_study("periodic", document["settings"], name="lf1203_periodic",
                     device=fo.load_device(DEVICES / "lf1203.yaml"))
    a, b = _plain(from_file.resolved()), _plain(built.resolved())
    for key in ("study", "problem", "settings", "device", "device_overrides"):
        assert a[key] == b[key], key
    assert b["inputs"] == {os.path.relpath(DEVICES / "lf1203.yaml", Path.cwd()):
                           a["inputs"]["../devices/lf1203.yaml"]}


def test_a_device_given_in_python_is_recorded_as_the_document_it_is():
    document = yaml.safe_load((DEVICES / "lf1203.yaml").read_text())
    built = fo.build_study("periodic", {"drives": [{"ac": "50 V"}], "frequency": "36 Hz"},
                     device=document, name="memory")
    assert built.device.parameters == fo.load_device(DEVICES / "lf1203.yaml").parameters
    # each sweep point's device is built from the study's copy of that document
    variant = built.device_with({"wing.pitch_hinge.width": "2 mm"}, "test")
    assert variant.parameters["wing.pitch_hinge.width"] == 2e-3


def test_study_overrides_are_the_set_option():
    """`fo.load_study(path, {path: value})` is `flapopt run --set path=value`."""
    api = fo.load_study(STUDIES / "lf1203_periodic.yaml",
                        {"settings.mesh.intervals": 20,
                         "settings.drives": [{"dc": "75 V", "ac": "50 V"}]})
    from flapopt.study import load_study

    cli = load_study(STUDIES / "lf1203_periodic.yaml", KINDS,
                     [("settings.mesh.intervals", 20),
                      ("settings.drives", [{"dc": "75 V", "ac": "50 V"}])])
    assert _plain(api.resolved()) == _plain(cli.resolved())


def test_the_api_and_the_cli_build_the_same_design_nlp():
    """One builder of limits and process rules: hover.yaml's design NLP built from the
    file and from a study built in Python from the same settings has the same variables,
    the same rows with the same bounds, and the same values at the initial design."""
    from_file = fo.load_study(STUDIES / "hover.yaml")
    document = yaml.safe_load((STUDIES / "hover.yaml").read_text())
    built = fo.build_study("optimize", document["settings"], name="hover",
                     device=fo.load_device(STUDIES / document["device"],
                                           document.get("device_overrides", {})))
    a, b = fo.design_problem(from_file), fo.design_problem(built)
    assert [(v.name, v.lower, v.upper) for v in a.variables] == \
        [(v.name, v.lower, v.upper) for v in b.variables]
    assert [(g.name, g.start, g.stop) for g in a.problem.groups] == \
        [(g.name, g.start, g.stop) for g in b.problem.groups]
    assert len(a.problem.groups) > 10
    np.testing.assert_array_equal(a.problem.lbg, b.problem.lbg)
    np.testing.assert_array_equal(a.problem.ubg, b.problem.ubg)
    assert a.limits == b.limits
    with pytest.raises(fo.ConfigError, match="an optimize study"):
        fo.design_problem(fo.load_study(STUDIES / "lf1203_periodic.yaml"))


# -- running ---------------------------------------------------------------------------

SMALL = {"kinematics": "linearised", "drives": [{"dc": "75 V", "ac": "75 V"}],
         "frequency": "36.5 Hz", "mesh": {"intervals": 20}}


def small_periodic() -> fo.Study:
    return fo.build_study("periodic", SMALL, device=DEVICES / "lf1203.yaml",
                          name="api_periodic")


def test_a_run_in_memory_equals_the_cli_run_of_the_same_study(tmp_path):
    """The typed result of `fo.run` holds what `flapopt run` writes: the same summary and
    the same table values (to the CSV's 10 digits)."""
    result = fo.run(small_periodic())
    assert isinstance(result, fo.OrbitResult) and result.folder is None
    study_file = tmp_path / "api_periodic.yaml"
    study_file.write_text(yaml.safe_dump({"name": "api_periodic", "problem": "periodic",
                                          "device": str(DEVICES / "lf1203.yaml"),
                                          "settings": SMALL}))
    out = tmp_path / "cli"
    cli = CliRunner().invoke(app, ["run", str(study_file), "--out", str(out)])
    assert cli.exit_code == 0, cli.output
    written = fo.load_result(out)
    assert {k: v for k, v in written.summary.items() if k != "provenance"} == \
        {k: v for k, v in result.summary.items() if k != "provenance"}
    memory, disk = result.points, written.points
    assert list(memory.columns) == list(disk.columns)
    numeric = [c for c in memory.columns if memory[c].dtype.kind == "f"]
    assert len(numeric) > 10
    np.testing.assert_allclose(memory[numeric].to_numpy(), disk[numeric].to_numpy(),
                               rtol=1e-9, atol=1e-300)
    for key in ("settings", "device"):
        assert written.config[key] == result.config[key]


def test_a_run_with_out_writes_the_folder_that_load_result_reads(tmp_path):
    result = fo.run(small_periodic(), out=tmp_path / "run")
    assert result.folder == tmp_path / "run"
    again = fo.load_result(tmp_path / "run")
    assert {k: v for k, v in again.summary.items() if k != "provenance"} == \
        {k: v for k, v in result.summary.items() if k != "provenance"}
    assert config_hash(again.config) == config_hash(result.config)
    assert set(again.tables) == set(result.tables)
    for name in result.tables:      # the folder and the typed result hold the same rows
        assert len(result.table(name)) == len(again.table(name)) > 0


def test_units_out_and_a_missing_name():
    result = fo.run(small_periodic())
    lift_un = result.get("mean_lift", units="uN")
    assert lift_un.shape == (1,)
    np.testing.assert_allclose(result.get("mean_lift"), lift_un * 1e-6, rtol=1e-15)
    np.testing.assert_allclose(result.get("phi_pp", units="rad"),
                               np.radians(result.points["phi_pp [deg]"].to_numpy()), rtol=1e-15)
    with pytest.raises(KeyError, match="no_such"):
        result.get("no_such")
    assert result.get("points") == result.summary["points"]     # records, as they are
    with pytest.raises(fo.ConfigError, match="has no unit"):
        result.get("converged_points", units="Hz")


def test_ctrl_c_stops_a_run_and_nothing_is_written(tmp_path):
    """A SIGINT during `fo.run` (a notebook's interrupt) leaves as Interrupted, a
    KeyboardInterrupt, and no result folder is written."""
    study = fo.load_study(STUDIES / "lf1203_periodic.yaml", {"name": "api_interrupted"})
    timer = threading.Timer(1.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as caught:
            fo.run(study, out=tmp_path / "interrupted")
    finally:
        timer.cancel()
    assert isinstance(caught.value, fo.Interrupted)
    assert not (tmp_path / "interrupted").exists()


def test_progress_bars_show_in_a_notebook(monkeypatch):
    """On a terminal a bar shows only on a TTY; in a notebook (tqdm.auto's widget) always."""
    import tqdm.auto
    import tqdm.notebook

    from flapopt import console

    assert console._bar()[1] is None
    monkeypatch.setattr(tqdm.auto, "tqdm", tqdm.notebook.tqdm)
    assert console._bar() == (tqdm.notebook.tqdm, False)


# -- committed results -----------------------------------------------------------------

@pytest.mark.parametrize("folder", RESULTS, ids=[p.name for p in RESULTS])
def test_every_committed_result_loads_typed(folder):
    result = fo.load_result(folder)
    problem = json.loads((folder / "config.resolved.json").read_text())["config"]["problem"]
    assert type(result) is RESULT_TYPES.get(problem, StudyResult)
    assert result.name == folder.name
    assert repr(result).startswith(f"<{type(result).__name__} {folder.name!r}")
    assert result.headline() and folder.name in result._repr_html_()
    manifest = json.loads((folder / "manifest.json").read_text())["files"]
    assert sorted(result.tables) == sorted(n for n in manifest if n.endswith(".csv"))
    for name in result.tables:
        with (folder / name).open(newline="") as handle:
            header = next(csv.reader(handle))
        frame = result.table(name)
        assert list(frame.columns) == header
        assert set(frame.attrs["units"]) == set(header)
    # every number of the summary with a unit reads back in SI, independently converted
    from flapopt.typed_results import flatten

    for key, value in flatten(result.summary).items():
        stem, unit = unit_of(key)
        if unit in ("uN", "Hz", "deg") and isinstance(value, int | float) \
                and not isinstance(value, bool):
            factor = {"uN": 1e-6, "Hz": 1.0, "deg": math.pi / 180}[unit]
            assert result.get(key) == pytest.approx(value * factor, rel=1e-14), key
            assert result.get(key, units=unit) == pytest.approx(value, rel=1e-14), key


def test_typed_results_give_what_their_kind_holds():
    hover = fo.load_result(ROOT / "results" / "hover")
    optimum = hover.optimum
    table = hover.design.set_index("variable")
    assert optimum["drive.frequency"] == float(table.loc["drive.frequency", "optimal"])
    assert optimum["flexures.O.thickness"] == pytest.approx(
        float(table.loc["flexures.O.thickness", "optimal"]) * 1e-6, rel=1e-14)
    device = hover.device()
    assert device.parameters["flexures.O.thickness"] == pytest.approx(
        optimum["flexures.O.thickness"], rel=1e-9)
    sweep = fo.load_result(ROOT / "results" / "appendix_b4_pitch_hinge")
    grid = sweep.to_xarray()
    assert grid.sizes["wing.pitch_hinge.width"] == len(sweep.table())
    with pytest.raises(TypeError, match="no gridded data"):
        hover.to_xarray()
    bode = fo.load_result(ROOT / "results" / "lf1203_freqresp").bode("phi", "air")
    assert list(bode.columns) == ["frequency [Hz]", "air_phi_magnitude [deg/V]",
                                  "air_phi_phase [deg]"]
    calibrated = fo.load_result(ROOT / "results" / "lf07_calibration").device()
    assert isinstance(calibrated, fo.Device)
    fig = hover.plot()
    assert fig.axes and fig.get_figwidth() > 1


def _compare_recorded(loaded, recorded, path=""):
    """Every recorded value equal; a key the record lacks (a setting added to the schema
    after it was written) only at its default."""
    if isinstance(recorded, dict):
        for key, value in loaded.items():
            if key in recorded:
                _compare_recorded(value, recorded[key], f"{path}.{key}")
            else:
                assert value in (None, [], {}, 1.0), f"{path}.{key} = {value!r} not recorded"
        assert set(recorded) <= set(loaded), f"{path}: {set(recorded) - set(loaded)}"
    else:
        assert loaded == recorded, f"{path}: {loaded!r} != {recorded!r}"


@pytest.mark.parametrize("folder", RESULTS, ids=[p.name for p in RESULTS])
def test_every_committed_result_loads_as_the_study_that_wrote_it(folder):
    """A result's config.resolved.json loads as its study: from the study folder, the
    same device file (same SHA-256), overrides and settings as recorded; from the result
    folder alone, the device recorded in SI, the same device."""
    recorded = json.loads((folder / "config.resolved.json").read_text())["config"]
    study = fo.load_study(folder, relative_to=STUDIES)
    loaded = _plain(study.resolved())
    _compare_recorded(loaded["settings"], recorded["settings"])
    for key in ("study", "problem", "device", "device_file", "device_overrides"):
        assert loaded[key] == recorded[key], key
    assert set(loaded["inputs"].items()) <= set(recorded["inputs"].items())
    if recorded["device"] is not None:
        alone = fo.load_study(folder)
        assert _plain(alone.resolved())["device"] == recorded["device"]


def test_a_committed_result_runs_again_from_its_record():
    """lf07_freqresp_linear's config.resolved.json, run as a study, gives its committed
    summary and table (to the CSV's 10 digits)."""
    folder = ROOT / "results" / "lf07_freqresp_linear"
    committed = fo.load_result(folder)
    again = fo.run(fo.load_study(folder, relative_to=STUDIES))
    assert {k: v for k, v in again.summary.items() if k != "provenance"} == \
        {k: v for k, v in committed.summary.items() if k != "provenance"}
    np.testing.assert_allclose(again.table().to_numpy(dtype=float),
                               committed.table().to_numpy(dtype=float), rtol=1e-9)


def test_given_values_drop_what_equals_a_default():
    settings = KINDS["periodic"].Settings
    dump = fo.load_study(STUDIES / "lf1203_periodic.yaml").settings.model_dump()
    given = given_values(settings, _plain(dump))
    assert "tolerance" not in given and "executor" not in given      # defaults
    assert given["kinematics"] == "linearised"
    assert "mesh" not in given                 # the study's mesh is the default one
    assert given["drives"] == [{"dc": 75.0, "ac": 25.0}, {"dc": 75.0, "ac": 75.0}]
    assert given["frequency"] == {"start": 30.0, "stop": 45.0, "points": 61}


def test_no_public_name_is_a_module_of_flapopt():
    """A module `flapopt.X` is bound as the package's attribute X when imported, which
    would hide a public function X."""
    import pkgutil

    modules = {m.name for m in pkgutil.iter_modules(fo.__path__)}
    assert not modules & set(fo._PUBLIC), modules & set(fo._PUBLIC)


def test_importing_the_problem_kinds_leaves_matplotlib_alone():
    """No global backend switch and no pyplot: a notebook keeps its inline figures."""
    import subprocess
    import sys

    code = ("import sys, matplotlib\n"
            "before = dict.__getitem__(matplotlib.rcParams, 'backend')\n"
            "from flapopt.problems import KINDS\n"
            "for name in KINDS: KINDS[name]\n"
            "import flapopt as fo; fo.run\n"
            "after = dict.__getitem__(matplotlib.rcParams, 'backend')\n"
            "print(before == after, 'matplotlib.pyplot' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={**os.environ, "MPLBACKEND": ""}).stdout.split()
    assert out == ["True", "False"]


@pytest.mark.parametrize("key, expected", [
    ("mean_lift_uN", ("mean_lift", "uN")), ("frequency_hz", ("frequency", "Hz")),
    ("mean_lift_uN [uN]", ("mean_lift", "uN")), ("wing.span [m]", ("wing.span", "m")),
    ("d(psi_pp_deg)/d(wing.pitch_hinge.width) [deg/m]",
     ("d(psi_pp_deg)/d(wing.pitch_hinge.width)", "deg/m")),
    ("d(psi_pp)/d(wing.pitch_hinge.width) [deg/m]",
     ("d(psi_pp)/d(wing.pitch_hinge.width)", "deg/m")),
    ("actuator.layer_a.field_high_V_per_um", ("actuator.layer_a.field_high", "V/um")),
    ("pitch_hinge_stiffness_uNm", ("pitch_hinge_stiffness", "uN m")),
    ("closure_error", ("closure_error", None)), ("stable", ("stable", None)),
    ("lift_to_weight", ("lift_to_weight", None))])
def test_unit_of_reads_both_header_conventions(key, expected):
    assert unit_of(key) == expected


def test_a_sweep_run_with_out_resumes_its_checkpoint(tmp_path):
    """`resume` continues the checkpoint of the folder given as `out` (as `--resume`):
    a finished sweep's folder is published and its checkpoint dropped; without `out`
    there is nothing to resume."""
    sweep = fo.build_study("sweep", {
        "over": [{"path": "wing.pitch_hinge.width", "values": ["2 mm", "3 mm"]}],
        "analysis": [{"problem": "periodic", "settings": {
            "kinematics": "linearised", "drives": [{"dc": "75 V", "ac": "75 V"}],
            "frequency": "37 Hz", "mesh": {"intervals": 20}}}],
        "outputs": ["mean_lift_uN"]}, device=DEVICES / "lf1203.yaml", name="api_sweep")
    with pytest.raises(fo.ConfigError, match="give out="):
        fo.run(sweep, resume=True)
    result = fo.run(sweep, out=tmp_path / "sweep", resume=True)
    assert result.summary["converged_points"] == 2
    assert [p for p in tmp_path.glob(".*checkpoint*") if p.suffix != ".lock"] == []
    np.testing.assert_allclose(fo.load_result(tmp_path / "sweep").get("mean_lift"),
                               result.get("mean_lift"), rtol=1e-9)   # the CSV's 10 digits


def test_a_run_that_cannot_produce_its_result_raises_with_its_status(tmp_path):
    """One interval of degree 2 cannot represent the orbit (the re-integrated orbit does
    not close): SolverError naming why; with `out`, the diagnostics are published into
    `<out>.failed/` and `out` is not written, as `flapopt run` does."""
    study = fo.build_study("periodic", {
        "kinematics": "linearised", "drives": [{"dc": "75 V", "ac": "75 V"}],
        "frequency": {"start": "30 Hz", "stop": "31 Hz", "points": 3},
        "continuation": "natural", "mesh": {"intervals": 1, "degree": 2}},
        device=DEVICES / "lf1203.yaml", name="coarse")
    with pytest.raises(fo.SolverError, match="no orbit converged|converged"):
        fo.run(study)
    with pytest.raises(fo.SolverError, match="coarse.failed"):
        fo.run(study, out=tmp_path / "coarse")
    assert not (tmp_path / "coarse").exists()
    manifest = json.loads((tmp_path / "coarse.failed" / "manifest.json").read_text())
    assert manifest["status"] == "failed"
