"""`flapopt run --set`, `flapopt check` and `flapopt schema`: overrides validated like the
file (and recorded in config.resolved.json), validation with an estimate of the work and
nothing written, and the JSON Schemas of the inputs."""

from __future__ import annotations

import json
import math
import re
import shutil

import pytest
import yaml
from flapopt.problems import KINDS
from flapopt.problems.estimates import ESTIMATES
from typer.testing import CliRunner

from flapopt.cli import app
from flapopt.study import load_study

from .conftest import DEVICES
from .refusals import assert_refused, tree

runner = CliRunner()
STUDIES = DEVICES.parent / "studies"


def _yaml(name: str) -> dict:
    return yaml.safe_load((STUDIES / name).read_text())


@pytest.fixture
def study_copy(tmp_path, monkeypatch):
    """lf1203_periodic.yaml and its device in a fresh folder, which is the working
    directory (where `results/` would be written)."""
    (tmp_path / "devices").mkdir()
    (tmp_path / "studies").mkdir()
    shutil.copy(DEVICES / "lf1203.yaml", tmp_path / "devices")
    shutil.copy(STUDIES / "lf1203_periodic.yaml", tmp_path / "studies")
    monkeypatch.chdir(tmp_path)
    return tmp_path / "studies" / "lf1203_periodic.yaml"


# -- run --set ----------------------------------------------------------------------------

def test_run_set_overrides_are_recorded_in_the_resolved_config(tmp_path):
    out = tmp_path / "orbits"
    result = runner.invoke(app, [
        "run", str(STUDIES / "lf1203_periodic.yaml"), "--out", str(out),
        "--set", "settings.frequency={start: 35 Hz, stop: 37 Hz, points: 3}",
        "--set", "settings.mesh.intervals=12",
        "--set", "settings.drives=[{dc: 75 V, ac: 25 V}]",
        "--set", "settings.trace_frequency=null"])
    assert result.exit_code == 0, result.output
    assert "12 x degree 4" in result.output
    settings = json.loads((out / "config.resolved.json").read_text())["config"]["settings"]
    assert settings["mesh"] == {"intervals": 12, "degree": 4, "scheme": "legendre"}
    assert settings["drives"] == [{"dc": 75.0, "ac": 25.0}]     # unit strings, in SI
    assert settings["frequency"] == {"start": 35.0, "stop": 37.0, "points": 3}
    assert settings["trace_frequency"] is None
    assert settings["kinematics"] == "linearised"               # the file's, untouched


def test_set_applies_to_the_merged_document_of_an_extends_study():
    spec = _yaml("hover_global.yaml")
    assert spec["extends"] == "hover.yaml"
    study = load_study(STUDIES / "hover_global.yaml", KINDS,
                       [("settings.multistart.starts", 3), ("settings.drive.dc", "10 V")])
    multistart = study.settings.multistart
    assert multistart.starts == 3
    # the rest of hover_global's own multistart, and hover.yaml's settings beneath it
    assert multistart.seed == spec["settings"]["multistart"]["seed"]
    assert multistart.sampling == "latin_hypercube"
    base = _yaml("hover.yaml")["settings"]
    # hover.yaml's drive with one value replaced: set after the merge, not before it
    assert base["drive"] == {"dc": "0 V", "ac": "150 V"}
    assert (study.settings.drive.dc, study.settings.drive.ac) == (10.0, 150.0)
    assert len(study.settings.design) == len(base["design"])


@pytest.mark.parametrize(("sets", "named"), [
    (["settings.mesh.intervals"], "--set: expected path=value"),
    (["=3"], "--set: expected a dotted path"),
    (["settings..mesh=3"], "--set: expected a dotted path"),
    (["settings.mesh={intervals: 3"], "--set settings.mesh: the value is not a YAML value"),
    (["extends=hover.yaml"], "--set extends: `extends` is resolved before"),
    (["settings.mesh.intervals.x=3"], "settings.mesh.intervals is 40, not a mapping"),
    (["settings.kinematics.a.b=1"], "settings.kinematics is 'linearised', not a mapping"),
    (["settings.mesh.intervals=0"], "settings.mesh.intervals: Input should be greater"),
    (["settings.mesh.intervals=many"], "settings.mesh.intervals:"),
    (["settings.drives=[{dc: 75 V, ac: 25 mm}]"], "settings.drives.0.ac: expected a voltage"),
    (["settings.mesh.intervls=10"], "settings.mesh.intervls: unknown key"),
    (["settings.mesh.intervals=10", "name=../elsewhere"], "name:"),
])
@pytest.mark.parametrize("command", ["run", "check"])
def test_bad_set_is_refused_naming_it_and_nothing_is_written(command, sets, named,
                                                            study_copy):
    root = study_copy.parent.parent
    before = tree(root)
    args = [command, str(study_copy)]
    for text in sets:
        args += ["--set", text]
    result = runner.invoke(app, args)
    assert_refused(result.exit_code, result.output, named, before, root, result.exception)


# -- check --------------------------------------------------------------------------------

def _check(*args: str) -> list[str]:
    result = runner.invoke(app, ["check", *args])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0].startswith("valid: "), result.output
    return lines


def _count(lines: list[str], label: str) -> int:
    [line] = [line for line in lines if line.strip().startswith(f"{label}:")]
    return int(re.search(r":\s*(\d+)", line).group(1))


def test_check_of_a_periodic_study_counts_drives_frequencies_and_orbit_unknowns(study_copy):
    root = study_copy.parent.parent
    before = tree(root)
    settings = yaml.safe_load(study_copy.read_text())["settings"]
    lines = _check(str(study_copy))
    assert lines[0] == "valid: lf1203_periodic: periodic of LF1203"
    assert _count(lines, "drives") == len(settings["drives"])
    assert _count(lines, "frequencies") == settings["frequency"]["points"]
    mesh = settings["mesh"]
    points = mesh["intervals"] * (mesh["degree"] + 1)   # the start point of each piece too
    [orbit] = [line for line in lines if "orbit unknowns" in line]
    coordinates = int(re.search(r"x (\d+) coordinates", orbit).group(1))
    assert coordinates == 2                             # flap and pitch of LF1203
    assert orbit.strip() == (f"orbit unknowns: {2 * coordinates * points} "
                             f"(2 x {coordinates} coordinates x {points} mesh points)")
    assert tree(root) == before, "a check writes nothing"


def test_check_counts_follow_set():
    lines = _check(str(STUDIES / "lf1203_periodic.yaml"), "--set",
                   "settings.mesh={intervals: 10, degree: 3}", "--set",
                   "settings.frequency={start: 30 Hz, stop: 40 Hz, points: 5}")
    assert _count(lines, "orbit unknowns") == 2 * 2 * 10 * 4
    assert _count(lines, "frequencies") == 5


def test_check_of_an_optimisation_counts_variables_starts_and_pareto_points():
    settings = _yaml("hover.yaml")["settings"]
    lines = _check(str(STUDIES / "hover.yaml"))
    assert lines[0].startswith("valid: hover: optimize of ")
    assert _count(lines, "design variables") == len(settings["design"])
    assert _count(lines, "multistart starts") == settings["multistart"]["starts"]
    assert _count(lines, "pareto points") == settings["pareto"]["points"]


def test_check_of_a_robust_optimisation_counts_its_verification_devices():
    lines = _check(str(STUDIES / "hover_robust.yaml"), "--set",
                   "settings.robust.verify.devices=1234")
    assert _count(lines, "robust verification devices") == 1234


def test_check_of_a_tolerance_study_counts_its_devices():
    settings = _yaml("lf1203_tolerances.yaml")["settings"]
    factors = len(settings["tolerances"]) - sum(
        len(group["tolerances"]) - 1 for group in settings.get("correlations", []))
    devices = 1 + settings["samples"] + settings["sobol"]["samples"] * (factors + 2)
    lines = _check(str(STUDIES / "lf1203_tolerances.yaml"))
    assert _count(lines, "factors") == factors
    assert _count(lines, "devices") == devices


def test_check_of_a_sweep_counts_its_points():
    axes = _yaml("wing_span_scaling.yaml")["settings"]["over"]
    sizes = [len(axis["values"]) if "values" in axis else axis["num"] for axis in axes]
    lines = _check(str(STUDIES / "wing_span_scaling.yaml"))
    assert _count(lines, "points") == math.prod(sizes)


def test_check_of_a_frequency_response_counts_environments_and_frequencies():
    settings = _yaml("lf1203_freqresp.yaml")["settings"]
    lines = _check(str(STUDIES / "lf1203_freqresp.yaml"))
    assert lines[0] == "valid: lf1203_freqresp: freqresp of LF1203"
    assert _count(lines, "environments") == len(settings["environments"])
    assert _count(lines, "frequencies") == settings["frequency"]["points"]


def test_check_of_a_static_study_counts_its_voltages(tmp_path):
    study = tmp_path / "s.yaml"
    study.write_text(yaml.safe_dump({
        "name": "s", "device": str(DEVICES / "lf1203.yaml"), "problem": "static",
        "settings": {"voltage": {"start": "-100 V", "stop": "100 V", "step": "25 V"}}}))
    assert _count(_check(str(study)), "voltages") == 9


def test_check_of_a_kind_without_an_estimate_names_the_kind_and_the_device():
    assert "simulate" not in ESTIMATES
    assert _yaml("lf1203_simulate.yaml")["problem"] == "simulate"
    assert _check(str(STUDIES / "lf1203_simulate.yaml")) == [
        "valid: lf1203_simulate: simulate of LF1203"]


def test_every_estimate_is_for_a_problem_kind():
    assert set(ESTIMATES) <= set(KINDS)


def test_check_of_an_invalid_study_exits_2_naming_the_field(study_copy):
    root = study_copy.parent.parent
    study_copy.write_text(study_copy.read_text().replace("points: 61", "points: 1"))
    before = tree(root)
    result = runner.invoke(app, ["check", str(study_copy)])
    assert_refused(result.exit_code, result.output, "settings.frequency.points", before,
                   root, result.exception)
    assert not (root / "results").exists()


# -- schema -------------------------------------------------------------------------------

def _schema(*args: str) -> dict:
    result = runner.invoke(app, ["schema", *args])
    assert result.exit_code == 0, result.output
    return json.loads(result.output)


def test_schema_of_a_problem_kind_is_its_settings_with_quantities_as_strings():
    schema = _schema("optimize")
    assert schema["additionalProperties"] is False
    assert {"design", "drive", "mesh", "multistart"} <= set(schema["properties"])
    assert "design" in schema["required"]
    drive = schema["$defs"]["DriveSetting"]["properties"]
    assert drive["ac"]["type"] == "string"            # '120 V', not a bare number
    assert "'0 V'" in drive["ac"]["description"]
    mesh = schema["$defs"]["MeshSettings"]["properties"]
    assert mesh["intervals"]["type"] == "integer"


def test_schema_of_every_problem_kind_lists_what_its_committed_studies_set():
    for path in sorted(STUDIES.glob("*.yaml")):
        spec = yaml.safe_load(path.read_text())
        if "problem" not in spec:
            continue
        properties = _schema(spec["problem"])["properties"]
        assert set(spec.get("settings", {})) <= set(properties), path.name


def test_schema_of_a_device_kind_lists_the_keys_of_its_device_files():
    models = set()
    for path in sorted(DEVICES.glob("*.yaml")):
        device = yaml.safe_load(path.read_text())
        models.add(device["model"])
        schema = _schema("device", "--kind", device["model"])
        model = schema["properties"]["model"]
        assert device["model"] in model.get("enum", [model.get("const")]), path.name
        assert set(device) <= set(schema["properties"]), path.name
    assert len(models) >= 3, "the committed devices are of several kinds"


@pytest.mark.parametrize(("args", "named"), [
    (["optimise"], "KIND: unknown 'optimise'; expected a problem kind ["),
    (["device"], "--kind: required with 'device'"),
    (["device", "--kind", "ornithopter"], "--kind: unknown device kind 'ornithopter'"),
    (["static", "--kind", "clapping"], "--kind: a device kind, given only with 'device'"),
])
def test_schema_of_an_unknown_kind_exits_2_listing_the_kinds(args, named, tmp_path,
                                                             monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["schema", *args])
    assert_refused(result.exit_code, result.output, named, {}, tmp_path, result.exception)
    if args == ["optimise"]:
        assert all(kind in result.output for kind in KINDS)


@pytest.mark.parametrize("args", [["static", "--markdown"], ["device", "--kind", "clapping",
                                                             "--markdown"], []])
def test_schema_markdown_takes_no_kind_and_a_kind_needs_no_markdown(args, tmp_path,
                                                                    monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["schema", *args])
    named = "KIND: required" if not args else "--markdown: the reference of every kind"
    assert_refused(result.exit_code, result.output, named, {}, tmp_path, result.exception)


def test_settings_reference_is_generated_from_the_models():
    """docs/settings.md is `flapopt schema --markdown`; after changing a schema,
    regenerate it with `flapopt schema --markdown > docs/settings.md`."""
    from flapopt.settings_reference import REGENERATE

    result = runner.invoke(app, ["schema", "--markdown"])
    assert result.exit_code == 0, result.output
    committed = (DEVICES.parents[1] / "docs" / "settings.md").read_text()
    assert result.output == committed, f"docs/settings.md is out of date: run `{REGENERATE}`"


def test_settings_reference_lists_every_kind_with_units_and_defaults():
    text = (DEVICES.parents[1] / "docs" / "settings.md").read_text()
    for kind in KINDS:
        assert f"### `problem: {kind}`" in text
    from flapopt.devices import kinds

    for name, kind in kinds().items():
        assert (f"### `model: {name}`" in text) == (kind.family != "tests"), name
    # a nested quantity: its path, SI unit with an example, and its default in SI
    assert ("| `drives.<i>.dc` | quantity | V (e.g. `0 V`) | 0 V | a voltage |") in text
    assert "| `mesh.intervals` | int (>= 1, <= 2000) |  | `40` |" in text


def test_set_of_a_device_override_is_one_dotted_key():
    study = load_study(STUDIES / "lf1203_periodic.yaml", KINDS, [
        ("device_overrides.transmission.initial_flap_angle", "5 deg")])
    assert study.device_overrides == {"transmission.initial_flap_angle": "5 deg"}
    transmission = study.device.config.transmission
    assert transmission.initial_flap_angle == pytest.approx(math.radians(5), rel=1e-12)
    plain = load_study(STUDIES / "lf1203_periodic.yaml", KINDS).device.config.transmission
    assert transmission.model_dump() == {**plain.model_dump(),
                                         "initial_flap_angle": transmission.initial_flap_angle}


def test_check_leaves_no_kernel_to_compile(tmp_path, monkeypatch):
    """A study whose check builds CasADi kernels (the scenario NLP's): under the default
    compile mode a run would hand them to a background compiler; a check starts none."""
    import flapopt.compiled

    started = []

    def popen(*args, **kwargs):
        started.append(args)
        raise OSError("not in this test")

    monkeypatch.setenv("FLAPOPT_COMPILE", "auto")
    monkeypatch.setenv("FLAPOPT_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(flapopt.compiled.subprocess, "Popen", popen)
    lines = _check(str(STUDIES / "lf1203_robust_scenarios.yaml"))
    assert _count(lines, "robust scenarios") == (
        _yaml("lf1203_robust_scenarios.yaml")["settings"]["robust"]["scenarios"]["devices"])
    assert started == []
    assert list(tmp_path.iterdir()) == []
    assert flapopt.compiled.mode() == "auto", "the mode is the user's again"
