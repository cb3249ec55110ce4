"""The install lists every package, and the problem kinds exist under one name only."""

import subprocess
import sys

import tomllib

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
