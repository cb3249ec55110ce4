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
