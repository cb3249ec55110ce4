"""The install lists every package, and the problem kinds exist under one name only; the
distribution carries its licence, citation, version and type marker."""

import subprocess
import sys
import zipfile
from email.parser import Parser
from importlib.metadata import version

import tomllib
import yaml

import flapopt

from .conftest import ROOT


def test_every_package_folder_is_installed():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    folders = {".".join(p.parent.relative_to(ROOT).parts) for p in
               (ROOT / "flapopt").rglob("__init__.py")}
    assert folders | {"flapopt.problems"} == listed


def test_problems_import_only_as_flapopt_problems():
    """With the repository root on sys.path (as under pytest) the folder problems/ must
    not load a second copy of the problem kinds."""
    run = subprocess.run([sys.executable, "-c", "import problems"], cwd=ROOT,
                         capture_output=True, text=True)
    assert run.returncode != 0 and "flapopt.problems" in run.stderr
    import flapopt.problems

    assert flapopt.problems.__name__ == "flapopt.problems"
    assert "problems" not in sys.modules


def test_every_problem_kind_is_a_problem_kind():
    from flapopt.problems import KINDS, ProblemKind

    for name, kind in KINDS.items():
        assert isinstance(kind, ProblemKind), name


def test_a_static_study_runs_like_the_static_command(tmp_path):
    import json

    import yaml
    from typer.testing import CliRunner

    from flapopt.cli import app

    study = tmp_path / "static.yaml"
    study.write_text(yaml.safe_dump({
        "name": "lf1203_static", "device": str(ROOT / "configs/devices/lf1203.yaml"),
        "problem": "static", "settings": {"voltage": {"start": "-50 V", "stop": "50 V",
                                                      "step": "25 V"}}}))
    runner = CliRunner()
    by_study = runner.invoke(app, ["run", str(study), "--out", str(tmp_path / "a")])
    by_command = runner.invoke(app, ["static", str(ROOT / "configs/devices/lf1203.yaml"),
                                     "--voltage", "-50:50:25", "--out", str(tmp_path / "b")])
    assert by_study.exit_code == 0 and by_command.exit_code == 0, by_study.output
    a, b = (json.loads((tmp_path / d / "summary.json").read_text()) for d in "ab")
    assert {k: v for k, v in a.items() if k != "provenance"} == \
        {k: v for k, v in b.items() if k != "provenance"}
    assert (tmp_path / "a" / "static.csv").read_text() == (tmp_path / "b" / "static.csv"
                                                           ).read_text()


def test_the_version_has_one_source():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" not in project["project"] and project["project"]["dynamic"] == ["version"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {
        "attr": "flapopt.__version__"}
    assert version("flapopt") == flapopt.__version__


def test_python_m_flapopt_is_the_command_line():
    run = subprocess.run([sys.executable, "-m", "flapopt", "--help"], capture_output=True,
                         text=True)
    assert run.returncode == 0, run.stderr
    assert "Usage: flapopt " in run.stdout and "show" in run.stdout
    run = subprocess.run([sys.executable, "-m", "flapopt", "--version"], capture_output=True,
                         text=True)
    assert run.returncode == 0 and run.stdout == f"flapopt {flapopt.__version__}\n"


def test_citation_names_the_software_and_the_dissertation():
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert citation["cff-version"] == "1.2.0"
    assert {"message", "title", "authors"} <= citation.keys()
    assert citation["version"] == flapopt.__version__
    assert citation["license"] == tomllib.loads((ROOT / "pyproject.toml").read_text())[
        "project"]["license"]
    (thesis,) = citation["references"]
    assert thesis["type"] == "thesis"
    assert {"authors", "title", "institution", "year"} <= thesis.keys()
    assert thesis["authors"] == [{"family-names": "Mateti", "given-names": "Kiron"}]
    assert thesis["year"] == 2012


def test_the_wheel_carries_the_licence_the_type_marker_and_the_problem_kinds(tmp_path):
    """Built as pip builds it for an install: the MIT licence file, py.typed, the problem
    kinds under flapopt/problems/ and the version of flapopt.__version__."""
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q",
                            "-w", str(tmp_path), str(ROOT)], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    (wheel,) = tmp_path.glob("flapopt-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
        info = f"flapopt-{flapopt.__version__}.dist-info"
        metadata = Parser().parsestr(archive.read(f"{info}/METADATA").decode())
        licence = archive.read(f"{info}/licenses/LICENSE").decode()
    assert {"flapopt/py.typed", "flapopt/__main__.py", "flapopt/problems/__init__.py"} <= names
    assert not any(name.startswith("problems/") for name in names)
    assert metadata["Version"] == flapopt.__version__
    assert metadata["License-Expression"] == "MIT"
    assert licence.startswith("MIT License") and "The flapopt developers" in licence
    assert licence == (ROOT / "LICENSE").read_text()


def test_the_type_check_reads_problems_as_flapopt_problems_on_the_oldest_python():
    """mypy sees problems/ through the link .typecheck/flapopt/problems (the editable
    install's import hook is invisible to it), for the oldest Python the package takes."""
    link = ROOT / ".typecheck" / "flapopt" / "problems"
    assert link.is_symlink() and link.resolve() == (ROOT / "problems").resolve()
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    oldest = project["project"]["requires-python"].removeprefix(">=")
    assert project["tool"]["mypy"]["python_version"] == oldest
    assert f"Programming Language :: Python :: {oldest}" in project["project"]["classifiers"]
    assert ".typecheck/flapopt/problems" in project["tool"]["mypy"]["files"]
