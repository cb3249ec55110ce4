"""The three examples run from a fresh checkout using only `import flapopt as fo`, and say
what they claim."""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))


def test_three_examples():
    assert [p.name for p in EXAMPLES] == ["optimize_with_sensitivities.py",
                                          "orbit_and_bode.py", "sweep_to_xarray.py"]


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_an_example_imports_only_the_public_api(script):
    tree = ast.parse(script.read_text())
    flapopt_imports = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            flapopt_imports += [(a.name, a.asname) for a in node.names
                                if a.name.split(".")[0] == "flapopt"]
            assert all(a.name.split(".")[0] in ("flapopt", "sys", "pathlib")
                       for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            assert node.module in ("pathlib",), f"from {node.module} import ..."
    assert flapopt_imports == [("flapopt", "fo")]


def run(script: str, out: Path) -> str:
    env = {**os.environ, "FLAPOPT_COMPILE": "off", "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, str(ROOT / "examples" / script), str(out)],
                          capture_output=True, text=True, env=env, cwd=out.parent,
                          timeout=600)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return done.stdout


def test_orbit_and_bode(tmp_path):
    out = run("orbit_and_bode.py", tmp_path / "out")
    assert re.search(r"mean lift \d+\.\d+ uN, pitch lags flap by \d+\.\d deg, stable: True",
                     out)
    assert re.search(r"flap resonance near \d+\.\d Hz", out)
    assert (tmp_path / "out" / "orbit_trace.png").stat().st_size > 10_000
    assert (tmp_path / "out" / "bode.png").stat().st_size > 10_000


def test_optimize_with_sensitivities(tmp_path):
    out = run("optimize_with_sensitivities.py", tmp_path / "out")
    found = re.search(r"lift/weight (\d\.\d+) \(initially (\d\.\d+)\)", out)
    assert found and float(found[1]) > float(found[2])
    assert "elasticity" in out and "verified: True" in out
    # the optimal device, solved again at the optimal drive, gives the optimum's lift
    optimum = re.search(r"mean lift (\d+\.\d+) uN, weight", out)
    again = re.search(r"re-solved: mean lift (\d+\.\d+) uN", out)
    assert optimum and again and abs(float(again[1]) - float(optimum[1])) < 0.01
    assert (tmp_path / "out" / "lf1203_pitch_hinge" / "optimal_device.yaml").is_file()


def test_sweep_to_xarray(tmp_path):
    out = run("sweep_to_xarray.py", tmp_path / "out")
    assert "6 of 6 points converged" in out
    assert "Dimensions:" in out and "d_mean_lift_uN_d_wing.pitch_hinge.width" in out
    assert re.search(r"most lift at a \d\.\d\d mm hinge: \d+\.\d+ uN", out)
    assert (tmp_path / "out" / "sweep.png").is_file()
